//! The mass estimate (`mass_estimate`, `mass_distribution`; controller::MassEstimate): a robot
//! heavier or lighter than its model file, read from the feet's measured vertical force.
//!
//! The corrected terms are checked against simulation::PerturbedModel, the simulated robot of
//! `[plant_error]`, whose dynamics tests/dynamics.rs and tests/floating.rs check against a
//! body-by-body Newton–Euler, the Lagrangian and conservation laws; the walks are judged on
//! the plant (outcome, mean speeds, the plant's ZMP, the knees, the floor's force).

mod common;

use std::path::Path;

use controller::{BipedModel, DOF, MassDistribution, TickTerms, Trig, models::paper::Paper};
use simulation::{
    BodyFactors, MassError, Outcome, PerturbedModel, Record, Recorded, Scenario, Statistics,
    Summary, simulate,
};

/// `a` and `b` agree to 1e-9 of the larger magnitude of each term.
fn assert_terms_equal(a: &TickTerms, b: &TickTerms, what: &str) {
    let z = |t: &TickTerms| {
        let z = &t.zmp;
        let mut v: Vec<f64> = z
            .moment
            .iter()
            .chain(&z.vertical)
            .chain(&z.horizontal)
            .copied()
            .collect();
        v.extend([z.moment0, z.vertical0, z.horizontal0]);
        v
    };
    let flat = |t: &TickTerms| -> Vec<f64> {
        let mut v: Vec<f64> = t.mass.iter().flatten().chain(&t.forces).copied().collect();
        v.extend(z(t));
        v.extend(
            t.task
                .iter()
                .chain(t.jacobian.iter().flatten())
                .chain(&t.task_bias),
        );
        v
    };
    let (a, b) = (flat(a), flat(b));
    let scale = a.iter().chain(&b).fold(1.0f64, |m, x| m.max(x.abs()));
    for (k, (x, y)) in a.iter().zip(&b).enumerate() {
        assert!(
            (x - y).abs() <= 1e-9 * scale,
            "{what}: term {k}: {x} against {y}"
        );
    }
}

/// Random walking states of the paper model: joint angles about its standing pose, rates.
fn states() -> Vec<([f64; DOF], [f64; DOF])> {
    let mut rng = common::Rng(0x5eed_1234);
    let pose = controller::standing_pose(&Paper, [0.1, 0.85], -0.2, 0.2).unwrap();
    (0..50)
        .map(|_| {
            let d = rng.six(-0.4, 0.4);
            (core::array::from_fn(|k| pose[k] + d[k]), rng.six(-3.0, 3.0))
        })
        .collect()
}

/// The model's terms corrected by `distribution` for a robot `scale` times its total mass.
fn corrected(
    distribution: MassDistribution,
    q: &[f64; DOF],
    w: &[f64; DOF],
    scale: f64,
) -> TickTerms {
    let mut terms = Paper.tick_terms(&Trig::new(q), w);
    distribution.apply(&mut terms, w, scale, Paper.parameters());
    terms
}

fn plant_terms(error: MassError, q: &[f64; DOF], w: &[f64; DOF]) -> TickTerms {
    PerturbedModel::get(&Paper, &error)
        .unwrap()
        .tick_terms(&Trig::new(q), w)
}

#[test]
fn the_uniform_distribution_is_the_robot_with_every_body_scaled_by_one_factor() {
    for scale in [0.6, 1.0, 1.35, 1.8] {
        let f = BodyFactors {
            mass: scale,
            inertia: scale,
        };
        let error = MassError {
            foot: f,
            shank: f,
            thigh: f,
            trunk: f,
        };
        for (q, w) in states() {
            let what = format!("×{scale} at q {q:?}");
            assert_terms_equal(
                &corrected(MassDistribution::Uniform, &q, &w, scale),
                &plant_terms(error, &q, &w),
                &what,
            );
        }
    }
}

#[test]
fn the_trunk_distribution_is_a_point_mass_at_the_trunks_centre_of_mass() {
    let p = Paper.parameters();
    for scale in [0.7, 1.0, 1.2, 1.6] {
        // the trunk's mass, its inertia about its own centre of mass unchanged
        let trunk = 1.0 + (scale - 1.0) * p.total_mass / p.trunk.mass;
        let error = MassError {
            trunk: BodyFactors {
                mass: trunk,
                inertia: 1.0,
            },
            ..MassError::default()
        };
        for (q, w) in states() {
            let what = format!("×{scale} at q {q:?}");
            assert_terms_equal(
                &corrected(MassDistribution::Trunk, &q, &w, scale),
                &plant_terms(error, &q, &w),
                &what,
            );
        }
    }
}

/// `file` with the TOML lines `top` put before its first section and `[plant_error]` set to
/// the lines `error`.
fn scenario(file: &str, top: &str, error: &str) -> Scenario {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join(file);
    let text = std::fs::read_to_string(&path).unwrap();
    let mut doc: toml::Table = text.parse().unwrap();
    for (key, value) in top.parse::<toml::Table>().unwrap() {
        doc.insert(key, value);
    }
    doc.insert(
        "plant_error".into(),
        toml::Value::Table(error.parse().unwrap()),
    );
    Scenario::from_toml(&toml::to_string(&doc).unwrap(), &path).unwrap()
}

/// Every body kind by `factor`, mass and inertia.
fn whole(factor: f64) -> String {
    ["foot", "shank", "thigh", "trunk"]
        .iter()
        .map(|b| format!("{b}_mass = {factor}\n{b}_inertia = {factor}\n"))
        .collect()
}

/// The run's outcome and records.
fn run(s: &Scenario) -> (Outcome, Vec<Record>) {
    common::run(s)
}

/// The estimate's bounds on the compliant floor (mean, any tick): its bounce at the landings,
/// a millimetre at tens of Hz, is missed by the model's ẏ_cm, relative to the stance ankle
/// (measured: about 0.5 % on average, 9–11 % for some ms after a landing).
const CONTACT_BOUNDS: (f64, f64) = (1e-2, 0.15);

/// After the first second the estimate's mean is within `mean` and every tick's within
/// `worst` of the plant's total mass over the model's (shares of it).
fn estimate_holds(rec: &[Record], s: &Scenario, (mean, worst): (f64, f64), what: &str) {
    let truth = s.plant.parameters().total_mass / s.model.parameters().total_mass;
    let late: Vec<f64> = rec
        .iter()
        .filter(|r| r.t > 1.0)
        .map(|r| r.mass_scale / truth - 1.0)
        .collect();
    let average = late.iter().sum::<f64>() / late.len() as f64;
    let largest = late.iter().fold(0.0f64, |m, e| m.max(e.abs()));
    assert!(
        average.abs() <= mean && largest <= worst,
        "{what}: the estimate is off by {average} on average and {largest} at most (truth {truth})"
    );
}

/// The run of `s`, the robot ×`factor`, falls.
fn falls(s: &Scenario, factor: f64) {
    let (outcome, _) = run(s);
    assert!(
        matches!(outcome, Outcome::Fell { .. }),
        "×{factor}: {outcome:?}"
    );
}

/// The paper's experiment on a robot 40 % lighter and 80 % heavier than its model as a whole:
/// without the estimate it tips over, with it it walks sec. 6's experiment — mean speeds within
/// 3 % of 0.4 and 0.8 m/s, every tick physical on the plant, at rest at the end — and the
/// estimate is within 0.1 % of the truth after the first second.
#[test]
fn a_robot_lighter_or_heavier_as_a_whole_walks_the_experiment_with_the_mass_estimate() {
    for factor in [0.6, 1.8] {
        let error = whole(factor);
        falls(
            &scenario("scenarios/paper.toml", "mass_estimate = 0.0", &error),
            factor,
        );
        let s = scenario("scenarios/paper.toml", "", &error);
        let (mut rec, mut stats) = (Recorded::all(), Statistics::new(&s));
        let run = simulate(&s, &mut (&mut rec, &mut stats));
        let rec = rec.records;
        assert_eq!(run.outcome, Outcome::Completed, "×{factor}");
        let summary = Summary::new(&s, &run, &stats);
        for (phase, speed) in summary.phases.iter().zip([0.4, 0.8]) {
            for v in [phase.mean_pelvis_vx, phase.mean_cm_vx] {
                let v = v.expect("whole steps after the first");
                assert!(
                    (v - speed).abs() < 0.03 * speed,
                    "×{factor}: {v} m/s against {speed}"
                );
            }
        }
        common::physical(&rec);
        common::at_rest(&rec, &format!("×{factor}"));
        estimate_holds(&rec, &s, (1e-4, 1e-3), &format!("×{factor}"));
    }
}

/// On the compliant floor (where the estimate is off by default) a robot 20 % lighter or
/// heavier as a whole slips or tips without the estimate and completes the experiment with it.
#[test]
fn on_the_contact_plant_a_robot_lighter_or_heavier_as_a_whole_completes_with_the_estimate() {
    for factor in [0.8, 1.2] {
        let error = whole(factor);
        falls(
            &scenario("scenarios/contact.toml", "mass_estimate = 0.0", &error),
            factor,
        );
        let s = scenario("scenarios/contact.toml", "mass_estimate = 0.5", &error);
        let (outcome, rec) = run(&s);
        assert_eq!(outcome, Outcome::Completed, "×{factor}");
        estimate_holds(&rec, &s, CONTACT_BOUNDS, &format!("×{factor}"));
    }
}

/// A payload on the trunk (its mass 20 % lower here) is the trunk distribution's case: on the
/// compliant floor it completes the experiment with it, where the uniform one falls.
#[test]
fn a_lighter_trunk_on_the_contact_plant_completes_with_the_trunk_distribution() {
    let error = "trunk_mass = 0.8";
    let trunk = scenario(
        "scenarios/contact.toml",
        "mass_estimate = 0.5\nmass_distribution = \"trunk\"",
        error,
    );
    assert_eq!(trunk.controller.mass_distribution, MassDistribution::Trunk);
    let (outcome, rec) = run(&trunk);
    assert_eq!(outcome, Outcome::Completed);
    estimate_holds(&rec, &trunk, CONTACT_BOUNDS, "trunk ×0.8");
    let uniform = scenario("scenarios/contact.toml", "mass_estimate = 0.5", error);
    let (outcome, _) = run(&uniform);
    assert!(
        matches!(outcome, Outcome::Fell { .. }),
        "uniform: {outcome:?}"
    );
}

/// The model's own robot: the estimate stays at 1 — within 1e-3 on the rigid foot (on by
/// default in paper.toml); on the compliant floor (off by default in contact.toml), whose bounce
/// at the landings the model's ẏ_cm (relative to the stance ankle) misses, within 1 % on
/// average and 15 % at any tick.
#[test]
fn on_the_models_own_robot_the_estimate_stays_at_one() {
    let paper = Scenario::paper();
    assert!(paper.controller.mass_estimate > 0.0, "on in paper.toml");
    let contact = scenario("scenarios/contact.toml", "", "");
    assert_eq!(contact.controller.mass_estimate, 0.0, "off in contact.toml");
    let contact = scenario("scenarios/contact.toml", "mass_estimate = 0.5", "");
    for (s, bounds) in [(paper, (1e-4, 1e-3)), (contact, CONTACT_BOUNDS)] {
        let (outcome, rec) = run(&s);
        assert_eq!(outcome, Outcome::Completed, "{:?}", s.plant_type);
        estimate_holds(&rec, &s, bounds, "the model's robot");
    }
}

/// Within its dead band the estimate changes nothing: the paper's experiment on the model's
/// own robot is, tick for tick, the run without the estimate (its torques, angles and rates to
/// the bit), while the estimate does run (it reads 1 to 1e-3, not exactly 1).
#[test]
fn on_the_models_own_robot_the_run_is_the_run_without_the_estimate() {
    let with = Scenario::paper();
    let without = common::paper_with(&[("mass_estimate", 0.0)], "without.toml");
    let ((_, a), (_, b)) = (run(&with), run(&without));
    assert_eq!(a.len(), b.len());
    assert!(a.iter().any(|r| r.mass_scale != 1.0), "the estimate ran");
    for (x, y) in a.iter().zip(&b) {
        assert!(
            x.t == y.t && x.q == y.q && x.w == y.w && x.torques == y.torques,
            "t = {}: the runs differ",
            x.t
        );
    }
    assert!(b.iter().all(|r| r.mass_scale == 1.0), "off: 1");
}

#[test]
fn bad_mass_estimate_settings_are_refused_with_the_field() {
    common::refused("mass_estimate", "0.5", &["-0.1", "61.0", "nan"]);
    let text = simulation::PAPER.replacen(
        "mass_distribution = \"uniform\" ",
        "mass_distribution = \"legs\" ",
        1,
    );
    let e = Scenario::from_toml(&text, Path::new("bad.toml"))
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("mass_distribution") && e.contains("legs") && e.contains("bad.toml"),
        "{e}"
    );
    let text = simulation::PAPER.replacen("model_observer = 0.2 ", "model_observer = 0.0 ", 1);
    common::refused_without_foot_force(&text, "mass_estimate");
}
