//! # biped-export
//!
//! The planar 7-body biped of a model file as URDF (ROS, Pinocchio) or MJCF (MuJoCo), so the
//! same robot can be loaded, simulated and compared in those tools. [`Parameters`] is the model
//! file's content (the `biped` command fills it from a generated model, `biped-codegen` from a
//! model file); `robot.rs` turns it into one kinematic tree in the tools' conventions (z up, x
//! forward, the sagittal plane x–z, every joint about −y so that a positive angle is this
//! project's counter-clockwise one); `urdf.rs` and `mjcf.rs` write that tree through
//! quick-xml's writer.
//!
//! Units SI (kg, m, kg m², N m, rad); frames and conventions in `robot.rs`.

#![deny(missing_docs)]

mod mjcf;
mod robot;
mod urdf;
mod xml;

pub use robot::{ContactPoint, JOINTS, Joint, LINKS, Link, Robot};

/// The radius of the spheres at the heels and toes, m: their lowest point is the model's
/// contact point (on the sole).
pub const CONTACT_RADIUS: f64 = 0.005;

/// The range of the floating base's coordinates (m, rad): no limit in practice.
pub const SLIDE_RANGE: f64 = 1000.0;

/// The joints' velocity limit URDF requires, rad/s: the model file has none.
pub const VELOCITY_LIMIT: f64 = 100.0;

/// The sign s_k of joint q_k (stance ankle, knee, hip, swing hip, knee, ankle) in the
/// anatomical angle s_k q_k of the model file's `[limits]`: the two legs' chains run in opposite
/// directions (the `controller` crate's `JointLimits::ANATOMICAL_SIGN`; the export's tests
/// compare the two).
pub const ANATOMICAL_SIGN: [f64; 6] = [-1.0, 1.0, -1.0, 1.0, -1.0, 1.0];

/// A straight segment: shank, thigh or trunk.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Segment {
    /// kg.
    pub mass: f64,
    /// Joint to joint (trunk: hip to top), m.
    pub length: f64,
    /// Centre of mass from the proximal joint (ankle, knee, hip) along the axis, m.
    pub com: f64,
    /// About the centre of mass, normal to the sagittal plane, kg m².
    pub inertia: f64,
}

/// A foot.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Foot {
    /// kg.
    pub mass: f64,
    /// Centre of mass in the foot frame from the ankle (x forward), m.
    pub com_x: f64,
    /// The same, y up, m.
    pub com_y: f64,
    /// About the centre of mass, kg m².
    pub inertia: f64,
}

/// The limits of one joint kind of both legs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JointLimit {
    /// Smallest and largest anatomical angle, rad.
    pub angle: [f64; 2],
    /// Largest |torque|, N m.
    pub torque: f64,
}

/// What a model file says: the bodies, the footprint, the limits.
#[derive(Debug, Clone, PartialEq)]
pub struct Parameters {
    /// The model's name.
    pub name: String,
    /// g, m/s².
    pub gravity: f64,
    /// Both shanks.
    pub shank: Segment,
    /// Both thighs.
    pub thigh: Segment,
    /// The trunk.
    pub trunk: Segment,
    /// Both feet.
    pub foot: Foot,
    /// The sole's heel and toe in the foot frame, x (m).
    pub footprint: [f64; 2],
    /// Ankle, knee and hip limits.
    pub limits: [JointLimit; 3],
}

impl Parameters {
    /// The limit of joint q_(k+1), k = 0..5.
    pub fn joint(&self, k: usize) -> &JointLimit {
        match k {
            0 | 5 => &self.limits[0],
            1 | 4 => &self.limits[1],
            _ => &self.limits[2],
        }
    }
}

/// Output formats.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Format {
    /// URDF (ROS, Pinocchio).
    Urdf,
    /// MJCF (MuJoCo).
    Mjcf,
}

/// How the robot is attached to the world.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Base {
    /// The stance foot fixed: the fixed-stance model of Fig. 1 (q1..q6).
    Fixed,
    /// The stance foot free in the sagittal plane: x_O, y_O, θ0, then q1..q6.
    Floating,
}

/// The document of `robot` in `format` with `base`.
pub fn document(robot: &Robot, format: Format, base: Base) -> String {
    let text = match format {
        Format::Urdf => urdf::write(robot, base),
        Format::Mjcf => mjcf::write(robot, base),
    };
    text.expect("writing into memory does not fail")
}
