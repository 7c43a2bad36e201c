//! How a run ends: completed, or a fall with the physical event that ended it.

use core::fmt;

use crate::robot::plant::JointState;

/// The edge of the footprint a robot tips over.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Edge {
    /// The rear edge (x_min).
    Heel,
    /// The front edge (x_max).
    Toe,
}

/// Why a run ended before its duration.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Fall {
    /// The vertical ground reaction is not positive: the stance foot would lift off.
    LiftOff {
        /// The smallest vertical ground reaction of the plant over the tick, N.
        vertical: f64,
    },
    /// The ZMP left the footprint: the robot would tip over an edge of the stance foot.
    Tipping {
        /// The edge.
        edge: Edge,
        /// The ZMP x, m relative to the stance ankle.
        zmp: f64,
        /// The footprint [x_min, x_max], m.
        footprint: [f64; 2],
    },
    /// The pelvis came down below 0.4 of the leg length.
    Collapse {
        /// Pelvis height, m.
        pelvis_height: f64,
    },
    /// The controller produced torques that are not finite.
    NonFiniteTorques,
    /// The contact Jacobian or mass matrix at touch-down is singular (no impact map).
    SingularContact,
    /// The simulation diverged: the plant's mass matrix is not positive definite or its state
    /// not finite.
    Diverged,
}

impl Fall {
    /// A short name of the variant, as in summary.json and sweep tables.
    pub fn kind(&self) -> &'static str {
        match self {
            Fall::LiftOff { .. } => "lift-off",
            Fall::Tipping { .. } => "tipping",
            Fall::Collapse { .. } => "collapse",
            Fall::NonFiniteTorques => "non-finite",
            Fall::SingularContact => "singular-contact",
            Fall::Diverged => "diverged",
        }
    }
}

impl fmt::Display for Fall {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Fall::LiftOff { vertical } => write!(
                f,
                "lift-off: the vertical ground reaction is {vertical:.1} N ≤ 0"
            ),
            Fall::Tipping {
                edge,
                zmp,
                footprint,
            } => write!(
                f,
                "tipping over the {}: the ZMP is at x = {zmp:.4} m, outside the footprint [{}, {}]",
                match edge {
                    Edge::Heel => "heel",
                    Edge::Toe => "toe",
                },
                footprint[0],
                footprint[1]
            ),
            Fall::Collapse { pelvis_height } => {
                write!(f, "collapse: the pelvis is down to {pelvis_height:.3} m")
            }
            Fall::NonFiniteTorques => write!(f, "the controller produced non-finite torques"),
            Fall::SingularContact => write!(f, "touch-down: singular contact"),
            Fall::Diverged => write!(
                f,
                "the simulation diverged (mass matrix not positive definite or non-finite state)"
            ),
        }
    }
}

/// How a run ended.
#[derive(Debug, Clone, PartialEq)]
pub enum Outcome {
    /// The scenario's duration was reached.
    Completed,
    /// The robot fell (or would have).
    Fell {
        /// Time, s.
        t: f64,
        /// What happened.
        fall: Fall,
        /// The joint state then.
        state: JointState,
    },
}
