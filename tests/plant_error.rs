//! `[plant_error]`: the simulated robot's masses and inertias scaled against the model file
//! the controller keeps (simulation::PerturbedModel; its dynamics are checked against the
//! independent oracles of tests/dynamics.rs and tests/floating.rs).

use simulation::{Outcome, Recorded, Scenario, simulate};

/// The scenario `file` with its `[plant_error]` replaced by the TOML lines `error`.
fn scenario(file: &str, error: &str) -> Result<Scenario, simulation::ScenarioError> {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(file);
    let mut doc: toml::Table = std::fs::read_to_string(&path).unwrap().parse().unwrap();
    let section: toml::Table = error.parse().unwrap();
    doc.insert("plant_error".into(), toml::Value::Table(section));
    Scenario::from_toml(&toml::to_string(&doc).unwrap(), &path)
}

fn records(s: &Scenario, until: f64) -> Vec<simulation::Record> {
    let mut rec = Recorded::all();
    let mut s = s.clone();
    s.duration = until;
    let run = simulate(&s, &mut rec);
    assert_eq!(run.outcome, Outcome::Completed, "{:?}", run.outcome);
    rec.records
}

/// Factors of 1 are the plain run, tick for tick, on both plants; a heavier trunk changes the
/// plant (its total mass, and the motion) but not the controller's model.
#[test]
fn a_plant_error_changes_the_robot_not_the_controller() {
    for file in ["scenarios/paper.toml", "scenarios/contact.toml"] {
        let plain =
            Scenario::from_path(&std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(file))
                .unwrap();
        let unit = scenario(file, "trunk_mass = 1.0\nfoot_inertia = 1.0").unwrap();
        assert_eq!(records(&plain, 1.0), records(&unit, 1.0), "{file}");
        let heavy = scenario(file, "trunk_mass = 1.05").unwrap();
        let (m, p) = (heavy.model.parameters(), heavy.plant.parameters());
        assert_eq!(
            m,
            plain.model.parameters(),
            "{file}: the controller keeps the file"
        );
        assert!((p.trunk.mass - 1.05 * m.trunk.mass).abs() < 1e-12);
        assert!(
            (p.trunk.inertia - 1.05 * m.trunk.inertia).abs() < 1e-12,
            "inertia follows"
        );
        assert!((p.total_mass - m.total_mass - 0.05 * m.trunk.mass).abs() < 1e-9);
        let (a, b) = (records(&plain, 1.0), records(&heavy, 1.0));
        let apart = a
            .iter()
            .zip(&b)
            .flat_map(|(x, y)| (0..6).map(move |k| (x.q[k] - y.q[k]).abs()))
            .fold(0.0, f64::max);
        assert!(
            apart > 1e-4,
            "{file}: the heavier trunk moves differently ({apart} rad)"
        );
    }
}

/// Bad factors are refused with the field.
#[test]
fn bad_plant_errors_are_refused_with_the_field() {
    for (error, field) in [
        ("trunk_mass = 3.0", "plant_error.trunk_mass"),
        ("thigh_inertia = 0.1", "plant_error.thigh_inertia"),
        ("foot_mass = nan", "plant_error.foot_mass"),
        ("trunk = 1.2", "trunk"),
    ] {
        let e = scenario("scenarios/paper.toml", error)
            .expect_err(error)
            .to_string();
        assert!(e.contains(field), "{error}: {e}");
    }
}
