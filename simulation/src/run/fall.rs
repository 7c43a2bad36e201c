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

/// A point of the stick figure that must not reach the floor.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BodyPoint {
    /// The stance leg's knee.
    StanceKnee,
    /// The hip (pelvis).
    Hip,
    /// The top of the trunk.
    TrunkTop,
    /// The swing leg's knee.
    SwingKnee,
}

impl BodyPoint {
    /// The points in the order of [`controller::BipedModel::body_points`].
    pub const ALL: [BodyPoint; 4] = [
        BodyPoint::StanceKnee,
        BodyPoint::Hip,
        BodyPoint::TrunkTop,
        BodyPoint::SwingKnee,
    ];

    /// Its name.
    pub fn name(self) -> &'static str {
        match self {
            BodyPoint::StanceKnee => "stance knee",
            BodyPoint::Hip => "hip",
            BodyPoint::TrunkTop => "trunk top",
            BodyPoint::SwingKnee => "swing knee",
        }
    }
}

impl Edge {
    /// Its name.
    pub fn name(self) -> &'static str {
        match self {
            Edge::Heel => "heel",
            Edge::Toe => "toe",
        }
    }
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
    /// The contact plant's stance foot turned about its heel or toe further than the
    /// scenario's `contact.tip_angle`.
    FootTipped {
        /// The edge it turned about (heel: toes up, θ0 > 0).
        edge: Edge,
        /// The foot's angle to the floor, rad.
        angle: f64,
    },
    /// The contact plant's stance foot slid further than `contact.slip` since it landed.
    FootSlipped {
        /// The distance, m.
        slip: f64,
    },
    /// No point of either foot touched the floor for longer than `contact.flight`: the
    /// vertical reaction vanished.
    Airborne {
        /// The time without contact, s.
        duration: f64,
    },
    /// The capture point of the centre of mass (x + ẋ/ω₀, ω₀ = √(g/y): where a foot would
    /// have to be put to stop it) is further than a leg's length beyond the feet's loaded
    /// points: no step can catch the robot, whatever its feet still do.
    Toppled {
        /// How far beyond, m (positive; ahead or behind).
        overhang: f64,
    },
    /// A point of the body other than a foot reached the floor.
    BodyOnFloor {
        /// Which.
        body: BodyPoint,
        /// Its height, m (≤ 0).
        height: f64,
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
            Fall::FootTipped { .. } => "foot-tipped",
            Fall::FootSlipped { .. } => "foot-slipped",
            Fall::Airborne { .. } => "airborne",
            Fall::Toppled { .. } => "toppled",
            Fall::BodyOnFloor { .. } => "body-on-floor",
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
                edge.name(),
                footprint[0],
                footprint[1]
            ),
            Fall::Collapse { pelvis_height } => {
                write!(f, "collapse: the pelvis is down to {pelvis_height:.3} m")
            }
            Fall::FootTipped { edge, angle } => write!(
                f,
                "the stance foot tipped over its {}: it is at {angle:.4} rad to the floor",
                edge.name()
            ),
            Fall::FootSlipped { slip } => write!(
                f,
                "the stance foot slipped {:.1} mm since it landed",
                slip * 1e3
            ),
            Fall::Airborne { duration } => write!(
                f,
                "airborne: no foot has touched the floor for {:.1} ms",
                duration * 1e3
            ),
            Fall::Toppled { overhang } => write!(
                f,
                "toppled: the capture point is {overhang:.3} m beyond the feet's loaded points"
            ),
            Fall::BodyOnFloor { body, height } => write!(
                f,
                "the {} reached the floor (height {height:.4} m)",
                body.name()
            ),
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
