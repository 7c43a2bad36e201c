//! The 7-body chain of the paper's Fig. 1 as symbolic positions, relative to the stance ankle O.
//!
//! Frame: origin at the stance ankle O on the floor, +x forward, +y up, angles counter-clockwise
//! positive, an absolute angle of 0 meaning the segment is vertical (a foot: level).
//! The unit vector along segment k, pointing from its lower to its upper joint when θ_k = 0, is
//! e_k = (-sin θ_k, cos θ_k). The stance leg is walked upwards (ankle → knee → hip), the swing
//! leg downwards (hip → knee → ankle), so q = 0 is the upright biped with straight legs.
//!
//! Bodies (index: absolute angle):
//! 0 stance foot (fixed, level) · 1 stance shank θ1 · 2 stance thigh θ2 · 3 trunk θ3 ·
//! 4 swing thigh θ4 · 5 swing shank θ5 · 6 swing foot θ6.

use symbolica::atom::Atom;

use super::symbols::{Symbols, number};
use crate::model::Model;

/// A point or vector in the sagittal plane: (x, y).
pub type Vec2 = [Atom; 2];

/// One rigid body of the chain.
pub struct Body {
    /// Human-readable name, for documentation.
    pub name: &'static str,
    /// Mass, kg.
    pub mass: f64,
    /// Inertia about the centre of mass, kg m².
    pub inertia: f64,
    /// Centre of mass, m, relative to O.
    pub com: Vec2,
    /// Index (0-based) of the body's absolute angle θ_k, or `None` for the fixed stance foot.
    pub angle: Option<usize>,
}

/// The chain: the bodies and the joint points of the stick figure.
pub struct Chain {
    /// The seven bodies, stance foot first.
    pub bodies: Vec<Body>,
    /// Stance knee.
    pub stance_knee: Vec2,
    /// Hip (the pelvis point of the task coordinates).
    pub hip: Vec2,
    /// Top of the trunk.
    pub trunk_top: Vec2,
    /// Swing knee.
    pub swing_knee: Vec2,
    /// Swing ankle.
    pub swing_ankle: Vec2,
    /// Swing-foot heel (rear edge of its footprint at the sole).
    pub swing_heel: Vec2,
    /// Swing-foot toe (front edge of its footprint at the sole).
    pub swing_toe: Vec2,
}

fn add(a: &Vec2, b: &Vec2) -> Vec2 {
    [&a[0] + &b[0], &a[1] + &b[1]]
}

fn scale(k: f64, v: &Vec2) -> Vec2 {
    let k = number(k);
    [&v[0] * &k, &v[1] * &k]
}

impl Chain {
    /// Builds the chain of `model` in terms of the symbols `sym`.
    pub fn new(model: &Model, sym: &Symbols) -> Chain {
        // e_k = (-sin θ_k, cos θ_k)
        let e = |k: usize| -> Vec2 { [-sym.sin(k), sym.cos(k)] };
        // The foot frame of body 6 rotated by θ6: x-axis (cos θ6, sin θ6), y-axis (-sin θ6, cos θ6).
        let foot_point = |ankle: &Vec2, x: f64, y: f64| -> Vec2 {
            let fx = [sym.cos(5), sym.sin(5)];
            let fy = [-sym.sin(5), sym.cos(5)];
            add(ankle, &add(&scale(x, &fx), &scale(y, &fy)))
        };
        let (sh, th, tr, ft) = (model.shank, model.thigh, model.trunk, model.foot);
        let origin: Vec2 = [Atom::num(0), Atom::num(0)];

        let stance_knee = scale(sh.length, &e(0));
        let hip = add(&stance_knee, &scale(th.length, &e(1)));
        let trunk_top = add(&hip, &scale(tr.length, &e(2)));
        let swing_knee = add(&hip, &scale(-th.length, &e(3)));
        let swing_ankle = add(&swing_knee, &scale(-sh.length, &e(4)));

        let bodies = vec![
            Body {
                name: "stance foot",
                mass: ft.mass,
                inertia: ft.inertia,
                com: [number(ft.com_x), number(ft.com_y)],
                angle: None,
            },
            Body {
                name: "stance shank",
                mass: sh.mass,
                inertia: sh.inertia,
                com: add(&origin, &scale(sh.com, &e(0))),
                angle: Some(0),
            },
            Body {
                name: "stance thigh",
                mass: th.mass,
                inertia: th.inertia,
                com: add(&stance_knee, &scale(th.com, &e(1))),
                angle: Some(1),
            },
            Body {
                name: "trunk",
                mass: tr.mass,
                inertia: tr.inertia,
                com: add(&hip, &scale(tr.com, &e(2))),
                angle: Some(2),
            },
            Body {
                // the thigh's com is measured from the knee
                name: "swing thigh",
                mass: th.mass,
                inertia: th.inertia,
                com: add(&hip, &scale(-(th.length - th.com), &e(3))),
                angle: Some(3),
            },
            Body {
                // the shank's com is measured from the ankle
                name: "swing shank",
                mass: sh.mass,
                inertia: sh.inertia,
                com: add(&swing_knee, &scale(-(sh.length - sh.com), &e(4))),
                angle: Some(4),
            },
            Body {
                name: "swing foot",
                mass: ft.mass,
                inertia: ft.inertia,
                com: foot_point(&swing_ankle, ft.com_x, ft.com_y),
                angle: Some(5),
            },
        ];
        let swing_heel = foot_point(&swing_ankle, model.footprint_min, 0.0);
        let swing_toe = foot_point(&swing_ankle, model.footprint_max, 0.0);
        Chain {
            bodies,
            stance_knee,
            hip,
            trunk_top,
            swing_knee,
            swing_ankle,
            swing_heel,
            swing_toe,
        }
    }
}
