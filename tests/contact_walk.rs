//! The experiment of sec. 6 on the contact plant (`plant_type = "contact"`,
//! scenarios/contact.toml): the free biped whose heels and toes touch a compliant floor, judged
//! on the contact forces and the feet's geometry, not on the controller's bookkeeping.

use std::path::Path;

use simulation::{
    ContactModel, Fall, Outcome, PlantType, Record, Recorded, Run, Scenario, simulate,
};

/// scenarios/contact.toml, with `edits` (find, replace) applied to its text.
fn contact_scenario(edits: &[(&str, &str)]) -> Scenario {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/contact.toml");
    let mut text = std::fs::read_to_string(&path).expect("scenarios/contact.toml");
    for (find, replace) in edits {
        assert!(text.contains(find), "{find:?} not in the scenario");
        text = text.replace(find, replace);
    }
    Scenario::from_toml(&text, &path).expect("valid scenario")
}

fn recorded(s: &Scenario) -> (Run, Vec<Record>) {
    let mut rec = Recorded::all();
    let run = simulate(s, &mut rec);
    (run, rec.records)
}

fn law(s: &Scenario) -> (ContactModel, f64) {
    match s.plant_type {
        PlantType::Contact(c) => (c.law, c.touch_down_force),
        PlantType::RigidFoot => panic!("not the contact plant"),
    }
}

/// The zero-moment point of the floor's forces in `r` on the floor plane y = 0, m relative to
/// the stance ankle: where their moment vanishes, (Σ x F_y − Σ y F_x) / Σ F_y. The points sink
/// under load, so the friction forces act below the plane; the centre of pressure
/// Σ x F_y / Σ F_y leaves their moment out (at rest with the stick points' friction holding
/// the foot's heel and toe against each other, ±40 N, 1 mm deep: 25 µm).
fn floor_zmp(r: &Record) -> f64 {
    let f = &r.feet;
    let (mut moment, mut load) = (0.0, 0.0);
    for p in 0..simulation::CONTACT_POINTS {
        moment += f.position[p][0] * f.force[p][1] - f.position[p][1] * f.force[p][0];
        load += f.force[p][1];
    }
    moment / load - r.stance_x
}

/// Whether the swing foot carries nothing (single support).
fn single_support(r: &Record) -> bool {
    r.feet.force[2][1] == 0.0 && r.feet.force[3][1] == 0.0
}

/// Records of the steps walked in phase `phase` after its first (settling) step, excluding the
/// run's last, unfinished step.
fn settled_steps(rec: &[Record], phase: usize) -> impl Iterator<Item = &Record> {
    let first = rec.iter().find(|r| r.phase == phase).map(|r| r.step);
    let last = rec.last().map(|r| r.step);
    rec.iter()
        .filter(move |r| r.phase == phase && Some(r.step) != first && Some(r.step) != last)
}

/// The walk completes; after each phase's settling step the pelvis and CM speeds are within
/// 3 % of the commanded 0.4 and 0.8 m/s (the gait keeps its clock when a foot lands early on
/// the compliant floor); in single support the centre of pressure of the contact forces lies
/// between the stance foot's heel and toe at every integrator step (the heel and toe of the
/// tick and the next, between which the steps lie — a foot rolling on its toe moves them
/// relative to the ankle by micrometres — to 0.1 µm); and the stance foot stays
/// put: it slides at most 1 mm in every step of the run (measured 0.84 mm; the stick-point
/// friction holds a loaded foot, the regularised law crept 1.6 mm in the 0.8 m/s steps and
/// 2.0 mm in the stop), and it turns at most 0.5° at every tick of the run, landings included
/// (measured 8.6 mrad; without the foot force sensors each landing foot turned up to 21 mrad).
/// After the stop it stands at rest.
#[test]
fn the_experiment_walks_on_the_contact_plant() {
    let s = contact_scenario(&[]);
    let (run, rec) = recorded(&s);
    assert_eq!(run.outcome, Outcome::Completed, "{:?}", run.outcome);
    let mut stats = simulation::Statistics::new(&s);
    for r in &rec {
        stats.observe(r);
    }
    let summary = simulation::Summary::new(&s, &run, &stats);
    for (phase, speed) in [(0, 0.4), (1, 0.8)] {
        let p = &summary.phases[phase];
        for v in [p.mean_pelvis_vx, p.mean_cm_vx] {
            let v = v.expect("settled steps");
            assert!((v - speed).abs() < 0.03 * speed, "phase {phase}: {v} m/s");
        }
    }
    for w in rec.windows(2) {
        let (r, next) = (&w[0], &w[1]);
        if !single_support(r) || next.step != r.step {
            continue;
        }
        let at = |x: &Record, p: usize| x.feet.position[p][0] - x.stance_x;
        let heel = at(r, 0).min(at(next, 0));
        let toe = at(r, 1).max(at(next, 1));
        assert!(
            r.zmp_range[0] >= heel - 1e-7 && r.zmp_range[1] <= toe + 1e-7,
            "t = {}: CoP {:?} outside [{heel}, {toe}]",
            r.t,
            r.zmp_range
        );
    }
    let start = |step: usize| rec.iter().find(|r| r.step == step).map_or(0.0, |r| r.t);
    // the settled steps of both phases once a step is 50 ms old: measured 4.3 mrad at 0.4 m/s
    // and 8.6 mrad at 0.8 m/s
    let bound = 0.5f64.to_radians();
    for phase in [0, 1] {
        let steps: Vec<&Record> = settled_steps(&rec, phase).collect();
        assert!(steps.len() > 2000, "phase {phase}: {} records", steps.len());
        let mut turned = 0.0f64;
        for r in steps {
            if single_support(r) && r.t - start(r.step) >= 0.05 {
                turned = turned.max(r.feet.foot_angle.abs());
            }
            assert!(r.feet.slip <= 1e-3, "t = {}: slid {} m", r.t, r.feet.slip);
        }
        eprintln!("phase {phase}: the stance foot turned up to {turned} rad");
        assert!(
            turned <= bound,
            "phase {phase}: the stance foot turned {turned} rad"
        );
    }
    let (mut turned, mut slid) = ([0.0f64; 3], 0.0f64);
    for r in &rec {
        turned[r.phase] = turned[r.phase].max(r.feet.foot_angle.abs());
        slid = slid.max(r.feet.slip);
    }
    eprintln!("the whole run: turned up to {turned:?} rad per phase, slid up to {slid} m");
    assert!(slid <= 1e-3, "the stance foot slid {slid} m");
    assert!(
        turned.iter().all(|&a| a <= bound),
        "the stance foot turned {turned:?} rad"
    );
    // at rest after the stop (sec. 6): the floor forces' zero-moment point under the centre of
    // mass, ω = 0 — measured 4.1e-11 m and 1.2e-12 rad/s (a capture step at the stop, then
    // standing, eq. (5) aimed 0.1 s ahead; without the capture step the biped topples forwards
    // over its toe from 12 s)
    let last = rec.last().unwrap();
    let rate = last.w.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let zmp = floor_zmp(last);
    eprintln!(
        "at the end: ZMP − CM {} m, max |ω| {rate} rad/s",
        zmp - last.cm[0]
    );
    assert!(
        (zmp - last.cm[0]).abs() < 1e-6 && rate < 1e-5,
        "at the end ZMP − CM {} m, max |ω| {rate} rad/s",
        zmp - last.cm[0]
    );
}

/// The cause of the landings' rotation, kept as a regression test: without the foot force
/// sensors (`sensor.foot_force = false`) the single-support model hands the landing foot the
/// whole stance-ankle torque while it carries a fraction of the weight, and every landing foot
/// of the walking steps turns by more than 10 mrad (measured 11 to 21 mrad); with them, by less
/// than 0.5° (measured 4.9 to 5.7 mrad).
#[test]
fn a_landing_foot_is_not_handed_more_ankle_torque_than_its_load_carries() {
    let landings = |s: &Scenario| {
        let (run, rec) = recorded(s);
        assert_eq!(run.outcome, Outcome::Completed, "{:?}", run.outcome);
        // the largest rotation in the first 30 ms of each walking step after the first
        let mut worst = Vec::new();
        for step in 1..=9 {
            let t0 = rec.iter().find(|r| r.step == step).unwrap().t;
            let m = rec
                .iter()
                .filter(|r| r.step == step && r.t < t0 + 0.03)
                .fold(0.0f64, |m, r| m.max(r.feet.foot_angle.abs()));
            worst.push(m);
        }
        worst
    };
    let without = landings(&contact_scenario(&[(
        "foot_force = true",
        "foot_force = false",
    )]));
    let with = landings(&contact_scenario(&[]));
    eprintln!("landing rotations without {without:?}, with {with:?}");
    assert!(without.iter().all(|&a| a > 0.010), "{without:?}");
    assert!(with.iter().all(|&a| a < 0.5f64.to_radians()), "{with:?}");
}

/// While it swings — in a walking step, from the first tick it leaves the floor to its
/// touch-down — every point of the swing foot is at or above the floor minus the model's
/// static sink (the depth at which each of the four points carries a quarter of the weight, as
/// the biped stands at the start: 0.63 mm): a foot scuffing through the floor would go deeper.
/// Measured: 0.16 mm, the lifted foot's toe bouncing back onto the floor with 22 N for about
/// 1 ms, 8 ms after its lift-off (the leg exchange kicks it; README, "Two plants"). (Standing
/// after the stop, both feet are meant to be on the floor.)
#[test]
fn the_swinging_foot_stays_on_top_of_the_floor() {
    let s = contact_scenario(&[]);
    let (law, _) = law(&s);
    let (_, rec) = recorded(&s);
    let p = s.plant.parameters();
    let depth = law.static_depth(0.25 * p.total_mass * p.gravity);
    let mut lifted = false;
    let mut step = usize::MAX;
    let mut checked = 0;
    let mut deepest = 0.0f64;
    for r in &rec {
        if r.step != step {
            (step, lifted) = (r.step, false);
        }
        lifted |= single_support(r);
        if lifted && s.phases[r.phase].task.step_size > 0.0 {
            let lowest = r.feet.lowest()[1];
            deepest = deepest.min(lowest);
            assert!(lowest >= -depth, "t = {}: swing foot at {lowest} m", r.t);
            checked += 1;
        }
    }
    eprintln!("deepest swinging point {deepest} m (bound {depth} m)");
    assert!(checked > 8000, "{checked} records of swinging");
}

/// Why contact.toml keeps 3 cm from the footprint's edges: with the paper's 4 mm the model's ZMP
/// sits where the compliant foot already rolls, and the stance foot turns and slides far beyond
/// the 0.5° and 1 mm, or gives way — measured: it completes, the foot turning 44 mrad
/// and sliding 2.6 mm (before the foot force sensors it slid 2 cm at 5.9 s, a fall). A fall
/// would be a physical variant, and the numbers stay finite.
#[test]
fn the_papers_margin_turns_and_slides_the_foot_on_the_compliant_floor() {
    let s = contact_scenario(&[("zmp_margin = 0.03", "zmp_margin = 0.004")]);
    let (run, rec) = recorded(&s);
    let turned = rec
        .iter()
        .fold(0.0f64, |m, r| m.max(r.feet.foot_angle.abs()));
    let slid = rec.iter().fold(0.0f64, |m, r| m.max(r.feet.slip));
    eprintln!("{:?}: turned {turned} rad, slid {slid} m", run.outcome);
    let fell = matches!(
        run.outcome,
        Outcome::Fell {
            fall: Fall::FootTipped { .. } | Fall::FootSlipped { .. },
            ..
        }
    );
    assert!(
        fell || (turned > 0.5f64.to_radians() && slid > 1e-3),
        "{:?}: turned {turned} rad, slid {slid} m",
        run.outcome
    );
    assert!(rec.iter().all(|r| r.q.iter().all(|q| q.is_finite())));
}

/// The plant heavier than the controller's model either walks or ends in a physical fall —
/// never with feet through the floor: every point of either foot stays within the static
/// depth of the run's largest floor force on one point.
#[test]
fn a_heavier_plant_walks_or_falls_physically() {
    let s = contact_scenario(&[("model = \"paper\"", "model = \"paper\"\nplant = \"heavy\"")]);
    let (law, _) = law(&s);
    let (run, rec) = recorded(&s);
    if let Outcome::Fell { fall, .. } = &run.outcome {
        assert!(
            !matches!(fall, Fall::Diverged | Fall::NonFiniteTorques),
            "not a physical end: {fall}"
        );
    }
    let largest = rec
        .iter()
        .flat_map(|r| r.feet.force.iter().map(|f| f[1]))
        .fold(0.0, f64::max);
    let bound = law.static_depth(largest);
    for r in &rec {
        for p in r.feet.position {
            assert!(p[1] >= -bound, "t = {}: a foot point at {} m", r.t, p[1]);
        }
    }
}

/// The integrator step (0.5 ms) is justified by halving it: over the first 2 s (two touch-downs)
/// the pelvis's floor position, the trunk angle and the centre of mass follow the same paths at
/// 0.5, 0.25 and 0.125 ms, the differences shrinking (measured 0.72 and 0.13 mm, m and rad) and
/// below 1 mm. At 1 ms the foot tips at the start. (Touch-down force peaks do not converge as
/// fast: README.)
#[test]
fn halving_the_contact_step_converges() {
    let run = |h: &str| {
        let s = contact_scenario(&[
            ("step = 0.0005", &format!("step = {h}")),
            ("duration = 13.0", "duration = 2.0"),
            ("start = 5.0", "start = 1.9"),
            ("start = 10.0", "start = 1.95"),
        ]);
        recorded(&s).1
    };
    let paths: Vec<Vec<[f64; 4]>> = ["0.0005", "0.00025", "0.000125"]
        .iter()
        .map(|h| {
            run(h)
                .iter()
                .map(|r| {
                    [
                        r.stance_x + r.pelvis[0],
                        r.pelvis[1] + r.feet.ankle_height,
                        r.trunk_angle,
                        r.stance_x + r.cm[0],
                    ]
                })
                .collect()
        })
        .collect();
    let diff = |a: &[[f64; 4]], b: &[[f64; 4]]| {
        a.iter()
            .zip(b)
            .flat_map(|(x, y)| (0..4).map(move |i| (x[i] - y[i]).abs()))
            .fold(0.0, f64::max)
    };
    let (d1, d2) = (diff(&paths[0], &paths[1]), diff(&paths[1], &paths[2]));
    eprintln!("0.5 vs 0.25 ms: {d1:e}, 0.25 vs 0.125 ms: {d2:e}");
    assert!(d2 < d1 && d1 < 1e-3, "{d1} → {d2}");
}

/// The contact plant's integrator step is `contact.step`, whatever the rate: at 100 Hz the
/// rigid-foot plant's `substeps` rule does not apply and each tick takes 20 steps of 0.5 ms.
#[test]
fn the_contact_step_divides_any_controller_period() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/contact.toml");
    let overrides = simulation::Overrides {
        rate: Some(100.0),
        ..simulation::Overrides::default()
    };
    let s = Scenario::from_path_with(&path, &overrides).expect("valid at 100 Hz");
    let PlantType::Contact(c) = s.plant_type else {
        panic!("contact plant")
    };
    assert_eq!(c.substeps(s.rate), 20);
}

/// Standing still on the contact floor with the controller's torques (contact.toml with one
/// phase of step 0 for 10 s): after the first stop step sets the free foot down (the stance
/// foot slides 2.8 mm then, measured), the biped stands — from 3 s on the stance foot moves
/// less than 1 µm and turns less than 1 µrad, and at the end ω = 0 and the centre of pressure
/// is under the centre of mass. (Before the capture step and the standing horizon this run
/// slid 3.6 mm by 2 s and fell, slipped 2.4 cm, at 3.55 s.)
#[test]
fn standing_still_on_the_contact_floor_does_not_drift() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/contact.toml");
    let text = std::fs::read_to_string(&path).unwrap();
    let (phases, contact) = (
        text.find("[[phase]]").unwrap(),
        text.find("[contact]").unwrap(),
    );
    let text = format!(
        "{}[[phase]]\nstart = 0.0\nstep = 0.0\nspeed = 0.0\npelvis_height = 0.9\n\
         swing_height = 0.0\n\n{}",
        &text[..phases],
        &text[contact..]
    )
    .replace("duration = 13.0", "duration = 10.0");
    let s = Scenario::from_toml(&text, &path).expect("valid scenario");
    let (run, rec) = recorded(&s);
    assert_eq!(run.outcome, Outcome::Completed, "{:?}", run.outcome);
    let settled: Vec<&Record> = rec.iter().filter(|r| r.t >= 3.0).collect();
    let (first, last) = (settled[0], settled[settled.len() - 1]);
    let moved = |r: &Record| {
        (
            (r.feet.position[0][0] - first.feet.position[0][0]).abs(),
            (r.feet.foot_angle - first.feet.foot_angle).abs(),
        )
    };
    for r in &settled {
        let (slide, turn) = moved(r);
        assert!(
            slide < 1e-6 && turn < 1e-6,
            "t = {}: {slide} m, {turn} rad",
            r.t
        );
    }
    let rate = last.w.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let zmp = floor_zmp(last);
    assert!(
        (zmp - last.cm[0]).abs() < 1e-6 && rate < 1e-6,
        "ZMP − CM {} m, max |ω| {rate} rad/s",
        zmp - last.cm[0]
    );
}
