//! The feet on the floor over a run (the `feet` of `summary.json`): how far the stance foot
//! turned and slid, how low each foot went, running extremes over every record, bounded memory.
//! On the rigid-foot plant the stance foot neither turns nor slides by construction.

use serde::Serialize;

use crate::run::Record;

/// Extremes of the feet's contact over a run.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct FeetSummary {
    /// Largest |angle| of the stance foot to the floor, rad.
    pub max_foot_rotation: f64,
    /// The same over the ticks of single support only (the swing foot carrying nothing), rad:
    /// without the landing foot settling onto the floor at a touch-down.
    pub max_foot_rotation_single_support: f64,
    /// Largest slide of the stance foot since it landed, m.
    pub max_slip: f64,
    /// Lowest point of the swing foot while it carries nothing, m (it swings).
    pub lowest_swinging: f64,
    /// Lowest point of either foot, m (negative: pressed into the compliant floor).
    pub lowest_point: f64,
    /// Largest total floor force on both feet at a tick, N.
    pub max_floor_force: f64,
}

impl Default for FeetSummary {
    fn default() -> Self {
        FeetSummary {
            max_foot_rotation: 0.0,
            max_foot_rotation_single_support: 0.0,
            max_slip: 0.0,
            lowest_swinging: f64::INFINITY,
            lowest_point: f64::INFINITY,
            max_floor_force: 0.0,
        }
    }
}

impl FeetSummary {
    /// Adds one record.
    pub fn observe(&mut self, r: &Record) {
        let f = &r.feet;
        let angle = f.foot_angle.abs();
        self.max_foot_rotation = self.max_foot_rotation.max(angle);
        let swing_load = f.force[2][1] + f.force[3][1];
        let lowest = f.lowest();
        if swing_load == 0.0 {
            self.max_foot_rotation_single_support =
                self.max_foot_rotation_single_support.max(angle);
            self.lowest_swinging = self.lowest_swinging.min(lowest[1]);
        }
        self.max_slip = self.max_slip.max(f.slip);
        self.lowest_point = self.lowest_point.min(lowest[0].min(lowest[1]));
        let total: f64 = f.force.iter().map(|p| p[1]).sum();
        self.max_floor_force = self.max_floor_force.max(total);
    }
}
