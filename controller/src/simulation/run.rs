//! The closed loop of Fig. 2 in simulation: the controller at its rate, the torques held over
//! the tick, the plant integrated by the Runge–Kutta–Nyström method in `substeps` steps per tick, the legs exchanged at the
//! end of every step, and the run ended as a fall when the robot would tip, lift off, collapse or
//! the numbers stop being finite.

use crate::blocks::nonlinear_ctrl::Projection;
use crate::controller::Controller;
use crate::model::{BipedModel, DOF, Trig};
use crate::robot::ldlt::Ldlt;
use crate::robot::plant::{JointState, rkn_step, rkn_step_from};
use crate::robot::touch_down::{TouchDown, touch_down};

use super::scenario::{Scenario, TouchDownRule};

/// One row of the trajectory: the state at a controller tick and what the controller did.
/// Positions are relative to the current stance ankle unless named absolute.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Record {
    /// Time, s.
    pub t: f64,
    /// Step number, from 0.
    pub step: usize,
    /// Index of the phase whose task parameters this step uses.
    pub phase: usize,
    /// Which foot stands: 0 the foot that stood first, 1 the other.
    pub stance: u8,
    /// Absolute floor x of the stance ankle, m.
    pub stance_x: f64,
    /// Joint angles, rad.
    pub q: [f64; DOF],
    /// Joint rates, rad/s.
    pub w: [f64; DOF],
    /// Applied joint torques, N m.
    pub torques: [f64; DOF],
    /// x of the ZMP of the robot (plant) under these torques, m.
    pub zmp_x: f64,
    /// Vertical ground reaction of the plant, N.
    pub fy: f64,
    /// Centre of mass (x, y), m, and its horizontal velocity, m/s.
    pub cm: [f64; 3],
    /// Pelvis (hip) x, y (m) and vx (m/s).
    pub pelvis: [f64; 3],
    /// Trunk absolute angle θ3, rad.
    pub trunk_angle: f64,
    /// Swing ankle x, y, m.
    pub foot: [f64; 2],
    /// 0 when the ZMP check passed, else the code of the operator that acted (1 scale,
    /// 2 perpendicular, 3 single).
    pub projection: u8,
    /// Whether the acceleration inverse kinematics was damped.
    pub ik_damped: bool,
    /// Smallest singular values of the stance-leg and swing-leg Jacobian blocks, m.
    pub sigma_min: [f64; 2],
    /// Total energy of the plant, J.
    pub energy: f64,
}

/// A touch-down, with its time and step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TouchDownEvent {
    /// Time, s.
    pub t: f64,
    /// The step that ended.
    pub step: usize,
    /// What happened.
    pub touch_down: TouchDown,
}

/// How a run ended.
#[derive(Debug, Clone, PartialEq)]
pub enum Outcome {
    /// The scenario's duration was reached.
    Completed,
    /// The robot fell (or would have): time, reason and the state then.
    Fell {
        /// Time, s.
        t: f64,
        /// What happened, in words.
        reason: String,
        /// The joint state at that time.
        state: JointState,
    },
}

/// A simulated run.
#[derive(Debug, Clone)]
pub struct Run {
    /// One record per controller tick.
    pub records: Vec<Record>,
    /// Every touch-down.
    pub touch_downs: Vec<TouchDownEvent>,
    /// How it ended.
    pub outcome: Outcome,
    /// Absolute floor x of the stance ankle for every step.
    pub stance_positions: Vec<f64>,
}

/// Simulates `scenario` from its initial state. `progress` is called with the fraction done.
pub fn simulate(scenario: &Scenario, mut progress: impl FnMut(f64)) -> Run {
    let model = scenario.model;
    let plant = scenario.plant;
    let dt = 1.0 / scenario.rate;
    let h = dt / scenario.substeps as f64;
    let ticks = (scenario.duration * scenario.rate).round() as usize;
    let mut controller = Controller::new(model, scenario.controller, scenario.task_at(0.0), 0.0);
    let mut state = JointState {
        q: scenario.initial,
        w: [0.0; DOF],
    };
    let mut records = Vec::with_capacity(ticks + 1);
    let mut touch_downs = Vec::new();
    let mut stance: u8 = 0;
    let mut stance_x = 0.0;
    let mut stance_positions = vec![0.0];
    let mut phase = 0;
    let fp = plant.parameters();
    // models generated from the same file have the same functions
    let same_model = model.parameters().source_sha256 == fp.source_sha256;
    let mut outcome = Outcome::Completed;
    let fell = |t: f64, reason: String, state: JointState| Outcome::Fell { t, reason, state };
    for k in 0..=ticks {
        let t = k as f64 * dt;
        if k % 500 == 0 {
            progress(k as f64 / ticks.max(1) as f64);
        }
        controller.set_task(scenario.task_at(t));
        if controller.step_due(t)
            && landing(
                plant,
                &state,
                t - controller.plan().end,
                &scenario.touch_down,
            )
        {
            let Some(td) = touch_down(plant, &state) else {
                outcome = fell(t, "touch-down: singular contact".into(), state);
                break;
            };
            touch_downs.push(TouchDownEvent {
                t,
                step: controller.plan().index,
                touch_down: td,
            });
            state = td.state;
            stance ^= 1;
            stance_x += td.ankle[0];
            stance_positions.push(stance_x);
            phase = scenario.phase_at(t);
            controller.begin_step(t);
        }
        // sin/cos of q do not depend on the model: one Trig for the controller and the plant;
        // the plant's terms serve the controller too when both are the same model
        let trig = Trig::new(&state.q);
        let plant_terms = plant.tick_terms(&trig, &state.w);
        // factorised before the controller runs: independent of the torques, so the processor
        // overlaps the two
        let plant_mass = Ldlt::new(&plant_terms.mass);
        let tick = if same_model {
            controller.tick_with_terms(t, &plant_terms, &state.w)
        } else {
            controller.tick_with_terms(t, &model.tick_terms(&trig, &state.w), &state.w)
        };
        if !tick.torques.iter().all(|x| x.is_finite()) {
            outcome = fell(
                t,
                "the controller produced non-finite torques".into(),
                state,
            );
            break;
        }
        // the robot's own ZMP under these torques (the plant may differ from the model)
        let force: [f64; DOF] = core::array::from_fn(|i| plant_terms.forces[i] + tick.torques[i]);
        let Some(dw) = plant_mass.as_ref().and_then(|m| m.solve(&force)) else {
            outcome = fell(
                t,
                "the plant's mass matrix is not positive definite".into(),
                state,
            );
            break;
        };
        let fy = plant_terms.zmp.vertical_at(&dw);
        let zmp_x = if fy > 0.0 {
            plant_terms.zmp.moment_at(&dw) / fy
        } else {
            f64::NAN
        };
        let com = plant.centre_of_mass(&trig, &state.w);
        let task = &tick.task;
        // ½ ωᵀ M ω + g m y_cm: the generated `energy`, from terms already at hand (the identity
        // is tested in tests/dynamics.rs)
        let energy = 0.5 * quadratic_form(&plant_terms.mass, &state.w)
            + fp.gravity * fp.total_mass * com.position[1];
        records.push(Record {
            t,
            step: controller.plan().index,
            phase,
            stance,
            stance_x,
            q: state.q,
            w: state.w,
            torques: tick.torques,
            zmp_x,
            fy,
            cm: [com.position[0], com.position[1], com.velocity[0]],
            pelvis: [task.position[0], task.position[1], task.velocity[0]],
            trunk_angle: task.position[2],
            foot: [task.position[3], task.position[4]],
            projection: tick.zmp.active.map_or(0, Projection::code),
            ik_damped: tick.ik_damped,
            sigma_min: crate::blocks::inverse_kinematics::sigma_min(&tick.leg_blocks),
            energy,
        });
        if !(fy > 0.0) {
            outcome = fell(
                t,
                format!("lift-off: the vertical ground reaction is {fy:.1} N ≤ 0"),
                state,
            );
            break;
        }
        if !scenario.assume_no_tipping {
            let tol = 1e-6;
            if zmp_x < fp.footprint_min - tol || zmp_x > fp.footprint_max + tol {
                let edge = if zmp_x > fp.footprint_max {
                    "toe"
                } else {
                    "heel"
                };
                outcome = fell(
                    t,
                    format!(
                        "tipping over the {edge}: the ZMP is at x = {zmp_x:.4} m, outside the \
                         footprint [{}, {}]",
                        fp.footprint_min, fp.footprint_max
                    ),
                    state,
                );
                break;
            }
        }
        if task.position[1] < 0.4 * fp.leg_length() {
            outcome = fell(
                t,
                format!("collapse: the pelvis is down to {:.3} m", task.position[1]),
                state,
            );
            break;
        }
        if k == ticks {
            break;
        }
        let mut next = state;
        for sub in 0..scenario.substeps {
            // the first substep starts from this tick's state, whose accelerations are known
            let step = if sub == 0 {
                rkn_step_from(plant, &next, &trig, &tick.torques, h, &dw)
            } else {
                rkn_step(plant, &next, &tick.torques, h)
            };
            match step {
                Some(s) => next = s,
                None => {
                    outcome = fell(
                        t,
                        "the simulation diverged (non-finite state)".into(),
                        state,
                    );
                    break;
                }
            }
        }
        if outcome != Outcome::Completed {
            break;
        }
        state = next;
    }
    progress(1.0);
    Run {
        records,
        touch_downs,
        outcome,
        stance_positions,
    }
}

/// Whether the swing foot lands now, `late` s after the planned end of its step (see
/// [`TouchDownRule`]).
fn landing(
    model: &(impl BipedModel + ?Sized),
    state: &JointState,
    late: f64,
    rule: &TouchDownRule,
) -> bool {
    if late >= rule.max_delay {
        return true;
    }
    let trig = Trig::new(&state.q);
    let j = model.task_jacobian(&trig);
    let vx = crate::model::dot(&j[3], &state.w);
    let vy = crate::model::dot(&j[4], &state.w);
    vx.hypot(vy) < rule.speed
}

/// ωᵀ M ω for the symmetric M.
#[inline]
fn quadratic_form(m: &[[f64; DOF]; DOF], w: &[f64; DOF]) -> f64 {
    let mut s = 0.0;
    for i in 0..DOF {
        let mut row = 0.5 * m[i][i] * w[i];
        for j in i + 1..DOF {
            row += m[i][j] * w[j];
        }
        s += 2.0 * row * w[i];
    }
    s
}
