//! The scenario file as written (TOML), before validation.

use serde::Deserialize;

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct ScenarioFile {
    pub model: String,
    pub plant: Option<String>,
    pub duration: f64,
    pub rate: f64,
    pub substeps: Option<u32>,
    pub projection: Option<String>,
    pub dt_min: Option<f64>,
    pub zmp_margin: Option<f64>,
    pub ik_epsilon: Option<f64>,
    pub trunk: Option<toml::Value>,
    pub task_ramp: Option<f64>,
    pub zmp_drift_guard: Option<bool>,
    pub exchange_speed: Option<bool>,
    pub leg_reach: Option<f64>,
    pub dwell: Option<bool>,
    pub posture_horizon: Option<f64>,
    pub model_observer: Option<f64>,
    pub mass_estimate: Option<f64>,
    pub mass_distribution: Option<String>,
    pub landing_speed: Option<f64>,
    pub reach_speed: Option<f64>,
    pub reach_depth: Option<f64>,
    pub push_off_handover: Option<bool>,
    pub dt_min_ticks: Option<f64>,
    pub capture_step: Option<toml::Value>,
    pub standing_horizon: Option<f64>,
    pub assume_no_tipping: Option<bool>,
    pub touch_down_speed: Option<f64>,
    pub touch_down_max_delay: Option<f64>,
    pub touch_down_height: Option<f64>,
    pub plant_type: Option<String>,
    pub initial: InitialFile,
    pub phase: Vec<PhaseFile>,
    pub constraints: Option<ConstraintsFile>,
    pub contact: Option<ContactFile>,
    pub sensor: Option<SensorFile>,
    pub plant_error: Option<PlantErrorFile>,
    #[serde(default)]
    pub push: Vec<PushFile>,
    pub saturate_torques: Option<bool>,
}

/// A push: a force on a body for a while.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct PushFile {
    pub start: f64,
    pub duration: f64,
    pub force: [f64; 2],
    pub body: Option<String>,
}

/// The simulated robot's mass error against its model file: factors per body kind.
#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct PlantErrorFile {
    pub foot_mass: Option<f64>,
    pub foot_inertia: Option<f64>,
    pub shank_mass: Option<f64>,
    pub shank_inertia: Option<f64>,
    pub thigh_mass: Option<f64>,
    pub thigh_inertia: Option<f64>,
    pub trunk_mass: Option<f64>,
    pub trunk_inertia: Option<f64>,
}

/// The sensors' imperfections.
#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct SensorFile {
    pub angle_noise: Option<f64>,
    pub rate_noise: Option<f64>,
    pub delay: Option<f64>,
    pub seed: Option<u64>,
    pub foot_force: Option<bool>,
    pub angle_filter: Option<f64>,
    pub delay_prediction: Option<f64>,
    pub rate_filter: Option<f64>,
}

/// The contact plant's floor and its fall thresholds (`plant_type = "contact"`).
#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct ContactFile {
    pub stiffness: Option<f64>,
    pub exponent: Option<f64>,
    pub dissipation: Option<f64>,
    pub friction: Option<f64>,
    pub friction_law: Option<String>,
    pub slip_velocity: Option<f64>,
    pub tangential_stiffness: Option<f64>,
    pub tangential_damping: Option<f64>,
    pub step: Option<f64>,
    pub touch_down_force: Option<f64>,
    pub tip_angle: Option<f64>,
    pub slip: Option<f64>,
    pub flight: Option<f64>,
    pub floor: Option<Vec<[f64; 2]>>,
}

/// The constraint block's settings (`projection = "constrained"`).
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct ConstraintsFile {
    pub friction: Option<f64>,
    pub min_vertical: Option<f64>,
    pub barrier_rate: Option<f64>,
    pub sampled_barriers: Option<bool>,
    pub angle_margin: Option<f64>,
    pub torques: Option<bool>,
    pub joint_angles: Option<bool>,
    pub floor_clearance: Option<bool>,
    pub weights: Option<toml::Value>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct InitialFile {
    pub pelvis_x: f64,
    pub pelvis_y: f64,
    pub trunk: f64,
    pub swing_x: Option<f64>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct PhaseFile {
    pub start: f64,
    pub step: f64,
    pub speed: f64,
    pub pelvis_height: f64,
    pub swing_height: Option<f64>,
}
