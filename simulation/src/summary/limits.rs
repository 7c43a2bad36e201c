//! How close a run came to the robot's limits, judged on the plant's bodies and ground reaction
//! (the `limits` of `summary.json`): running extremes over every record, bounded memory.

use controller::{DOF, JointLimits, ModelParameters, RowClass};
use serde::Serialize;

use crate::run::Record;

/// Extremes of the limit quantities over a run.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct LimitSummary {
    /// Smallest distance of each knee in front of its ankle–hip line, m (stance, swing leg);
    /// negative: a knee bent backwards, past straight.
    pub min_knee_offset: [f64; 2],
    /// Smallest anatomical knee flexion, rad (stance, swing); the model's limit is
    /// `knee_limit`.
    pub min_knee_flexion: [f64; 2],
    /// The model's smallest allowed knee flexion, rad.
    pub knee_limit: f64,
    /// Largest |T_i| / T_max,i over the joints (1: a torque at its limit).
    pub max_torque_ratio: f64,
    /// Smallest vertical ground reaction at a tick, N.
    pub min_vertical: f64,
    /// Largest |F_x| / F_y at a tick (compare with the floor's μ).
    pub max_friction_ratio: f64,
    /// Lowest point of the swing foot's sole, m (negative: below the floor).
    pub lowest_swing_sole: f64,
    /// Ticks with an active row of the constraint block, per class: contact (ZMP, F_min),
    /// friction, torques, kinematics (joint ranges, swing sole).
    pub ticks_at_limit: LimitTicks,
    /// Ticks at which rows had to be given up.
    pub relaxed_ticks: usize,
}

/// Ticks with an active row, per class of the constraint block.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize)]
pub struct LimitTicks {
    /// ZMP inside the footprint, F_y ≥ F_min.
    pub contact: usize,
    /// Friction cone.
    pub friction: usize,
    /// Torque limits.
    pub torques: usize,
    /// Joint ranges and the swing sole above the floor.
    pub kinematics: usize,
}

impl LimitSummary {
    /// Nothing observed yet, for a plant with parameters `plant`.
    pub fn new(plant: &ModelParameters) -> LimitSummary {
        LimitSummary {
            min_knee_offset: [f64::INFINITY; 2],
            min_knee_flexion: [f64::INFINITY; 2],
            knee_limit: plant.limits.knee.angle[0],
            max_torque_ratio: 0.0,
            min_vertical: f64::INFINITY,
            max_friction_ratio: 0.0,
            lowest_swing_sole: f64::INFINITY,
            ticks_at_limit: LimitTicks::default(),
            relaxed_ticks: 0,
        }
    }

    /// Adds one record; `plant` gives the torque limits.
    pub fn observe(&mut self, r: &Record, plant: &ModelParameters) {
        for leg in 0..2 {
            self.min_knee_offset[leg] = self.min_knee_offset[leg].min(r.knee_offset[leg]);
        }
        // knees: q2 (stance) and q5 (swing)
        for (leg, k) in [(0, 1), (1, 4)] {
            let flexion = JointLimits::anatomical_sign(k) * r.q[k];
            self.min_knee_flexion[leg] = self.min_knee_flexion[leg].min(flexion);
        }
        for k in 0..DOF {
            let ratio = r.torques[k].abs() / plant.limits.joint(k).torque;
            self.max_torque_ratio = self.max_torque_ratio.max(ratio);
        }
        self.min_vertical = self.min_vertical.min(r.fy);
        if r.fy > 0.0 {
            self.max_friction_ratio = self.max_friction_ratio.max(r.fx.abs() / r.fy);
        }
        self.lowest_swing_sole = self.lowest_swing_sole.min(r.swing_sole);
        let t = &mut self.ticks_at_limit;
        for (class, count) in [
            (RowClass::Contact, &mut t.contact),
            (RowClass::Friction, &mut t.friction),
            (RowClass::Torques, &mut t.torques),
            (RowClass::Kinematics, &mut t.kinematics),
        ] {
            let mask = class.rows().fold(0u32, |m, i| m | (1 << i));
            *count += usize::from(r.active_rows & mask != 0);
        }
        self.relaxed_ticks += usize::from(r.relaxed != 0);
    }
}
