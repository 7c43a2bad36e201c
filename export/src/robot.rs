//! The robot of a model file as a planar kinematic tree for other tools: links with their
//! inertial data, revolute joints with their limits, the feet's contact points — in the
//! conventions of URDF and MJCF (z up, x forward, the sagittal plane x–z), derived from the
//! generated model's parameters. The emitters (`urdf.rs`, `mjcf.rs`) write this and nothing
//! else, so both files describe the same bodies.
//!
//! Frames: every link frame sits at its proximal joint, its axes parallel to the floor frame's
//! at q = 0 (all bodies upright, both feet flat). A positive joint angle is this project's
//! counter-clockwise positive (seen with +x to the right and up upwards, x toward up): a
//! rotation about −y, so every joint's axis is (0, −1, 0). The stance leg points up from its
//! ankle, the swing leg down from the hip; each segment's centre of mass lies on its axis at the
//! model's distance from its ankle (shanks), knee (thighs) or hip (trunk), and the feet's at
//! (com_x, 0, com_y) of the ankle.
//!
//! Inertia: only the transverse component I_yy (about the y axis through the centre of mass)
//! enters the planar dynamics; the out-of-plane components are set equal to it
//! (ixx = iyy = izz, a valid inertia whatever the body: every triangle inequality holds).

use crate::{ANATOMICAL_SIGN, Parameters};

const DOF: usize = 6;

/// A rigid body.
#[derive(Debug, Clone, PartialEq)]
pub struct Link {
    /// Its name.
    pub name: &'static str,
    /// kg.
    pub mass: f64,
    /// Centre of mass in the link frame, [x, z], m.
    pub com: [f64; 2],
    /// I_yy about the centre of mass, kg m².
    pub inertia: f64,
    /// The segment's ends in the link frame, [[x, z]; 2], m (for drawing: a leg or trunk from
    /// joint to joint or top, a foot from heel to toe).
    pub segment: [[f64; 2]; 2],
}

/// A revolute joint about −y between two links.
#[derive(Debug, Clone, PartialEq)]
pub struct Joint {
    /// Its name (q1..q6).
    pub name: &'static str,
    /// Index of the parent link in [`Robot::links`].
    pub parent: usize,
    /// Index of the child link.
    pub child: usize,
    /// The joint's position in the parent's frame, [x, z], m.
    pub origin: [f64; 2],
    /// Range of q, rad (the model's anatomical range mapped to q by the joint's sign).
    pub range: [f64; 2],
    /// Largest |torque|, N m.
    pub effort: f64,
}

/// A contact point of a foot.
#[derive(Debug, Clone, PartialEq)]
pub struct ContactPoint {
    /// Its name.
    pub name: &'static str,
    /// Index of its foot in [`Robot::links`].
    pub link: usize,
    /// Position in the foot's frame, [x, z], m.
    pub position: [f64; 2],
}

/// The biped as a tree rooted at the stance foot.
#[derive(Debug, Clone, PartialEq)]
pub struct Robot {
    /// The model's name.
    pub name: String,
    /// g, m/s² (downwards, −z).
    pub gravity: f64,
    /// The links, root (stance foot) first.
    pub links: Vec<Link>,
    /// The joints q1..q6 in order.
    pub joints: Vec<Joint>,
    /// Heel and toe of both feet.
    pub contacts: Vec<ContactPoint>,
    /// The foot–floor friction coefficient μ.
    pub friction: f64,
}

/// Link names in tree order.
pub const LINKS: [&str; 7] = [
    "stance_foot",
    "stance_shank",
    "stance_thigh",
    "trunk",
    "swing_thigh",
    "swing_shank",
    "swing_foot",
];

/// Joint names, q1..q6.
pub const JOINTS: [&str; DOF] = ["q1", "q2", "q3", "q4", "q5", "q6"];

impl Robot {
    /// The robot of model parameters `p` on a floor of friction coefficient `friction`.
    pub fn new(p: &Parameters, friction: f64) -> Robot {
        let (shank, thigh, trunk, foot) = (&p.shank, &p.thigh, &p.trunk, &p.foot);
        let link = |i: usize, mass: f64, com: [f64; 2], inertia: f64, to: [f64; 2]| Link {
            name: LINKS[i],
            mass,
            com,
            inertia,
            segment: [[0.0, 0.0], to],
        };
        let [heel, toe] = p.footprint;
        let sole = [[heel, 0.0], [toe, 0.0]];
        let foot_link = |i: usize| Link {
            segment: sole,
            ..link(
                i,
                foot.mass,
                [foot.com_x, foot.com_y],
                foot.inertia,
                [0.0; 2],
            )
        };
        let links = vec![
            foot_link(0),
            link(
                1,
                shank.mass,
                [0.0, shank.com],
                shank.inertia,
                [0.0, shank.length],
            ),
            link(
                2,
                thigh.mass,
                [0.0, thigh.com],
                thigh.inertia,
                [0.0, thigh.length],
            ),
            link(
                3,
                trunk.mass,
                [0.0, trunk.com],
                trunk.inertia,
                [0.0, trunk.length],
            ),
            // the swing leg hangs from the hip: its thigh's centre of mass lies `com` from its
            // knee, its shank's `com` from its ankle
            link(
                4,
                thigh.mass,
                [0.0, -(thigh.length - thigh.com)],
                thigh.inertia,
                [0.0, -thigh.length],
            ),
            link(
                5,
                shank.mass,
                [0.0, -(shank.length - shank.com)],
                shank.inertia,
                [0.0, -shank.length],
            ),
            foot_link(6),
        ];
        let origins = [
            [0.0, 0.0],
            [0.0, shank.length],
            [0.0, thigh.length],
            [0.0, 0.0],
            [0.0, -thigh.length],
            [0.0, -shank.length],
        ];
        let joints = (0..DOF)
            .map(|k| {
                let limit = p.joint(k);
                let sign = ANATOMICAL_SIGN[k];
                let [lo, hi] = limit.angle.map(|a| sign * a);
                Joint {
                    name: JOINTS[k],
                    parent: k,
                    child: k + 1,
                    origin: origins[k],
                    range: [lo.min(hi), lo.max(hi)],
                    effort: limit.torque,
                }
            })
            .collect();
        let point = |name, link, x| ContactPoint {
            name,
            link,
            position: [x, 0.0],
        };
        let contacts = vec![
            point("stance_heel", 0, heel),
            point("stance_toe", 0, toe),
            point("swing_heel", 6, heel),
            point("swing_toe", 6, toe),
        ];
        Robot {
            name: p.name.clone(),
            gravity: p.gravity,
            links,
            joints,
            contacts,
            friction,
        }
    }
}
