//! Local control along an existing trajectory (`biped track`, the paper's second use of its
//! algorithm): following the default walk reproduces it; noisy, time-scaled and infeasible
//! references are followed as far as balance allows; bad reference files are refused with
//! the file, line and column named.

mod common;
#[path = "support/scratch.rs"]
mod scratch;

use std::path::Path;
use std::sync::Arc;

use common::biped;
use controller::DOF;
use scratch::Scratch;
use simulation::{
    Outcome, Record, Recorded, Reference, ReferenceError, Scenario, Statistics, Summary, simulate,
};

/// The footprint [-0.05, 0.2] m of both models.
const FOOTPRINT: [f64; 2] = [-0.05, 0.2];

/// The columns of a CSV file by name.
fn columns(text: &str) -> (Vec<String>, Vec<Vec<String>>) {
    let mut lines = text.lines();
    let header = lines.next().unwrap().split(',').map(String::from).collect();
    let rows = lines
        .map(|l| l.split(',').map(String::from).collect())
        .collect();
    (header, rows)
}

fn column(header: &[String], rows: &[Vec<String>], name: &str) -> Vec<f64> {
    let c = header.iter().position(|h| h == name).expect(name);
    rows.iter().map(|r| r[c].parse().unwrap()).collect()
}

fn walk_records(scenario: &Scenario) -> Vec<Record> {
    let mut rec = Recorded::all();
    let run = simulate(scenario, &mut rec);
    assert_eq!(run.outcome, Outcome::Completed);
    rec.records
}

/// A reference file written by the test from a run's joint states: the task coordinates by
/// the test's own kinematics (tests/common), their rates by central differences along ω,
/// the run's commanded task accelerations, the stance changes where the step changes; each
/// row passed through `edit` (t, position, rate, acceleration) first.
fn reference_csv(
    scenario: &Scenario,
    records: &[Record],
    mut edit: impl FnMut(&mut f64, &mut [f64; DOF], &mut [f64; DOF], &mut [f64; DOF]),
) -> String {
    let p = scenario.model.parameters();
    let mut s = String::from("t,step,stance_x");
    for c in simulation::POSITION_COLUMNS
        .iter()
        .chain(&simulation::VELOCITY_COLUMNS)
        .chain(&simulation::ACCELERATION_COLUMNS)
    {
        s += &format!(",{c}");
    }
    s += "\n";
    let h = 1e-6;
    for r in records {
        let mut t = r.t;
        let mut x = common::task(p, &r.q);
        let plus = common::task(p, &std::array::from_fn(|i| r.q[i] + h * r.w[i]));
        let minus = common::task(p, &std::array::from_fn(|i| r.q[i] - h * r.w[i]));
        let mut v: [f64; DOF] = std::array::from_fn(|i| (plus[i] - minus[i]) / (2.0 * h));
        let mut a = r.task.acceleration;
        edit(&mut t, &mut x, &mut v, &mut a);
        s += &format!("{t:e},{},{:e}", r.step, r.stance_x);
        for value in x.iter().chain(&v).chain(&a) {
            s += &format!(",{value:e}");
        }
        s += "\n";
    }
    s
}

/// The plant's ZMP inside the footprint at every tick of `records` and between ticks.
fn assert_balanced(name: &str, records: &[Record]) {
    for r in records {
        assert!(
            r.zmp_x >= FOOTPRINT[0] && r.zmp_x <= FOOTPRINT[1],
            "{name}: ZMP {} at t = {}",
            r.zmp_x,
            r.t
        );
        assert!(
            r.zmp_range[0] >= FOOTPRINT[0] - 1e-6 && r.zmp_range[1] <= FOOTPRINT[1] + 1e-6,
            "{name}: ZMP between ticks {:?} at t = {}",
            r.zmp_range,
            r.t
        );
    }
}

/// The run along the reference `csv` (horizon: the default), its records and summary.
fn track(scenario: &Scenario, csv: &str, name: &str) -> (Outcome, Vec<Record>, Summary) {
    let reference = Reference::from_csv(csv, Path::new(name)).expect("a valid reference");
    let s = scenario
        .clone()
        .tracking(Arc::new(reference), controller::TRACKING_HORIZON)
        .expect("a reference the scenario can follow");
    let (mut rec, mut stats) = (Recorded::all(), Statistics::new(&s));
    let run = simulate(&s, &mut (&mut rec, &mut stats));
    let summary = Summary::new(&s, &run, &stats);
    (run.outcome, rec.records, summary)
}

/// The test: `biped walk`'s trajectory.csv, as written, is a reference, and `biped
/// track` on it reproduces the walk: the joint angles within 1e-6 rad at every tick of the
/// 13 s (the CSV keeps nine decimals).
#[test]
fn tracking_the_walks_trajectory_csv_reproduces_the_walk() {
    let dir = Scratch::new("track");
    let (walk, tracked) = (dir.join("walk"), dir.join("track"));
    let (ok, _, err) = biped(&["walk", "--out", walk.to_str().unwrap(), "--no-figures"]);
    assert!(ok, "{err}");
    let reference = walk.join("trajectory.csv");
    let (ok, out, err) = biped(&[
        "track",
        "--reference",
        reference.to_str().unwrap(),
        "--out",
        tracked.to_str().unwrap(),
        "--no-figures",
    ]);
    assert!(ok, "{err}");
    assert!(out.contains("did not fall"), "{out}");
    let (ha, ra) = columns(&std::fs::read_to_string(&reference).unwrap());
    let (hb, rb) = columns(&std::fs::read_to_string(tracked.join("trajectory.csv")).unwrap());
    assert_eq!(ra.len(), rb.len());
    assert_eq!(column(&ha, &ra, "step"), column(&hb, &rb, "step"));
    let mut worst: f64 = 0.0;
    for i in 1..=DOF {
        let (a, b) = (
            column(&ha, &ra, &format!("q{i}")),
            column(&hb, &rb, &format!("q{i}")),
        );
        for (x, y) in a.iter().zip(&b) {
            worst = worst.max((x - y).abs());
        }
    }
    eprintln!("through trajectory.csv: largest joint-angle difference {worst:e} rad");
    assert!(
        worst <= 1e-6,
        "largest joint-angle difference {worst:e} rad"
    );
    // the summary reports the tracking errors, and the reference rides along in the CSV
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(tracked.join("summary.json")).unwrap())
            .unwrap();
    let max = summary["tracking"]["max"].as_array().expect("tracking.max");
    assert!(max.iter().all(|e| e.as_f64().unwrap() < 1e-6), "{max:?}");
    assert!(hb.iter().any(|h| h == "ref_pelvis_x"));
}

/// The same in memory on a reference the test writes with its own kinematics: the columns
/// mean what README says (positions, rates by differences, the walk's commanded
/// accelerations), and following it takes the walk's path to 1e-6 rad.
#[test]
fn a_reference_from_the_tests_kinematics_reproduces_the_walk() {
    let scenario = Scenario::paper();
    let walk = walk_records(&scenario);
    let csv = reference_csv(&scenario, &walk, |_, _, _, _| {});
    let (outcome, tracked, summary) = track(&scenario, &csv, "walk.csv");
    assert_eq!(outcome, Outcome::Completed, "{outcome:?}");
    assert_eq!(tracked.len(), walk.len());
    let worst = walk
        .iter()
        .zip(&tracked)
        .flat_map(|(a, b)| (0..DOF).map(move |i| (a.q[i] - b.q[i]).abs()))
        .fold(0.0, f64::max);
    eprintln!("in memory: largest joint-angle difference {worst:e} rad");
    assert!(
        worst <= 1e-6,
        "largest joint-angle difference {worst:e} rad"
    );
    let t = summary.tracking.expect("a tracking summary");
    assert_eq!(t.stance_changes, [11, 11]);
    assert!(t.max_placement_error < 1e-6, "{}", t.max_placement_error);
}

/// The walk with seeded noise of 3 mm on the pelvis and swing-ankle positions, and the walk
/// slowed down by 1.2 (t × 1.2, rates / 1.2, accelerations / 1.44): no longer motions the
/// robot can make exactly, they are followed with the ZMP inside the footprint at every
/// tick and between ticks, to the end, with bounded errors in the summary (the slowed walk's
/// largest, the pelvis x in its 0.8 m steps: measured 3.13 cm; 2.93 cm before the sampled
/// barrier gains and the 0.2 m g floor, each of which adds 0.1 cm, when the bound was 3 cm).
#[test]
fn noisy_and_time_scaled_references_are_followed_in_balance() {
    let scenario = Scenario::paper();
    let walk = walk_records(&scenario);
    let mut rng = common::Rng(0x5eed);
    let noisy = reference_csv(&scenario, &walk, |_, x, _, _| {
        for i in [0, 1, 3, 4] {
            // Box–Muller: a normal deviate of σ = 3 mm
            let (u, v) = (rng.uniform(1e-12, 1.0), rng.uniform(0.0, 1.0));
            x[i] += 0.003 * (-2.0 * u.ln()).sqrt() * (2.0 * std::f64::consts::PI * v).cos();
        }
    });
    let scale = 1.2;
    let slow = reference_csv(&scenario, &walk, |t, _, v, a| {
        *t *= scale;
        for i in 0..DOF {
            v[i] /= scale;
            a[i] /= scale * scale;
        }
    });
    for (name, csv, bound) in [("noisy.csv", noisy, 0.02), ("slow.csv", slow, 0.04)] {
        let (outcome, records, summary) = track(&scenario, &csv, name);
        assert_eq!(outcome, Outcome::Completed, "{name}: {outcome:?}");
        assert_balanced(name, &records);
        let t = summary.tracking.expect("a tracking summary");
        eprintln!("{name}: largest errors {:?}, RMS {:?}", t.max, t.rms);
        let worst = t.max.iter().fold(0.0f64, |m, e| m.max(*e));
        assert!(worst > 0.0 && worst < bound, "{name}: errors {:?}", t.max);
        assert!(
            t.rms.iter().all(|e| e.is_finite() && *e > 0.0),
            "{:?}",
            t.rms
        );
        assert_eq!(t.stance_changes, [11, 11], "{name}");
        let last = records.last().unwrap();
        let expected = walk.last().unwrap().t * if name == "slow.csv" { scale } else { 1.0 };
        assert!(
            (last.t - expected).abs() < 1e-9,
            "{name}: ends at {}",
            last.t
        );
    }
}

/// A reference whose accelerations need the ZMP outside the footprint — the pelvis swayed
/// 3 cm forward and back at 1 Hz (1.2 m/s²: x_zmp ≈ x − ẍ h / g moves ±0.11 m) from the
/// standing start — is followed as the projection allows: the ZMP stays on the footprint at
/// every tick and between ticks, every tick whose request would have put it outside records
/// the change the block made, the summary says how often and from when, the robot sways
/// with the reference without falling and without drifting off.
#[test]
fn an_infeasible_reference_is_followed_as_the_projection_allows() {
    let scenario = Scenario::paper();
    let p = scenario.model.parameters();
    let x0 = common::task(p, &scenario.initial);
    let (amplitude, omega) = (0.03, std::f64::consts::TAU);
    let mut csv = String::from("t");
    for c in simulation::POSITION_COLUMNS
        .iter()
        .chain(&simulation::VELOCITY_COLUMNS)
    {
        csv += &format!(",{c}");
    }
    csv += "\n";
    for k in 0..=4000 {
        let t = k as f64 * 1e-3;
        let mut x = x0;
        let mut v = [0.0; DOF];
        x[0] += amplitude * (1.0 - (omega * t).cos());
        v[0] = amplitude * omega * (omega * t).sin();
        csv += &format!("{t}");
        for value in x.iter().chain(&v) {
            csv += &format!(",{value}");
        }
        csv += "\n";
    }
    let (outcome, records, summary) = track(&scenario, &csv, "sway.csv");
    assert_eq!(outcome, Outcome::Completed, "{outcome:?}");
    assert_balanced("sway.csv", &records);
    let outside: Vec<&Record> = records
        .iter()
        .filter(|r| {
            !r.requested_zmp
                .is_some_and(|x| (FOOTPRINT[0]..=FOOTPRINT[1]).contains(&x))
        })
        .collect();
    assert!(
        outside.len() > records.len() / 10,
        "{} of {}",
        outside.len(),
        records.len()
    );
    for r in &outside {
        assert!(
            r.deviation > simulation::DEVIATION,
            "t = {}: requested ZMP {:?} but the motion changed by {}",
            r.t,
            r.requested_zmp,
            r.deviation
        );
    }
    let t = summary.tracking.expect("a tracking summary");
    assert!(t.zmp_outside > 0.1 && t.deviated >= t.zmp_outside, "{t:?}");
    assert!(
        !t.deviations.is_empty() && t.max_deviation[0] > 0.1,
        "{t:?}"
    );
    // it sways with the reference (the pelvis covers at least half of the 6 cm) and stays
    // within one sway of it
    let px: Vec<f64> = records.iter().map(|r| r.task.position[0]).collect();
    let range = px.iter().fold(f64::NEG_INFINITY, |m, x| m.max(*x))
        - px.iter().fold(f64::INFINITY, |m, x| m.min(*x));
    assert!(range > amplitude, "pelvis range {range} m");
    assert!(t.max[0] < 2.0 * amplitude, "{:?}", t.max);
}

/// Bad references end with a message naming the file, line and column.
#[test]
fn bad_references_name_the_file_line_and_column() {
    let header = "t,step,stance_x,pelvis_x,pelvis_y,trunk_angle,foot_x,foot_y,swing_angle,\
                  pelvis_vx,pelvis_vy,trunk_rate,foot_vx,foot_vy,swing_rate";
    let row = |t: &str, step: &str, x: &str, foot: &str| {
        format!("{t},{step},{x},0,0.88,0.05,{foot},0,0,0,0,0,0,0,0\n")
    };
    let file = |rows: &[String]| format!("{header}\n{}", rows.concat());
    let cases: Vec<(String, &str)> = vec![
        (
            header.replace(",pelvis_vy", "") + "\n",
            "line 1: column `pelvis_vy` is missing",
        ),
        (
            file(&[
                row("0", "0", "0", "0"),
                row("0.1", "0", "0", "0"),
                row("0.1", "0", "0", "0"),
            ]),
            "line 4, column `t`: `0.1` is invalid: times must increase strictly",
        ),
        (
            file(&[row("0", "0", "0", "0"), row("0.1", "0", "0", "NaN")]),
            "line 3, column `foot_x`: `NaN` is invalid",
        ),
        (
            file(&[row("0", "0", "0", "0"), row("0.1", "0", "0", "inf")]),
            "line 3, column `foot_x`: `inf` is invalid",
        ),
        (
            file(&[row("0", "0", "0", "0"), row("0.1", "1", "", "0")]),
            "line 3, column `stance_x`: `` is invalid: the field is empty; this row changes \
             the stance",
        ),
        (
            file(&[row("0", "0", "0", "0"), row("0.1", "2", "0.4", "0")]),
            "line 3, column `step`: `2` is invalid: the step may only stay or grow by one",
        ),
        (
            file(&[row("0", "0", "0", "0"), "0.1,0,0\n".into()]),
            "line 3: 3 fields, the header has 15",
        ),
        (
            file(&[row("0", "0", "0", "0")]),
            "1 data rows; a reference needs at least 2",
        ),
        (
            file(&[row("0", "0", "0", "0"), row("0.1", "0", "0", "x")]),
            "line 3, column `foot_x`: `x` is invalid: not a number",
        ),
    ];
    for (text, want) in cases {
        let e = Reference::from_csv(&text, Path::new("ref.csv")).unwrap_err();
        let message = e.to_string();
        assert!(message.starts_with("ref.csv: "), "{message}");
        assert!(message.contains(want), "{message}\n  wanted: {want}");
    }
    // a stance that begins before the row before, or after its own row, is refused
    for since in ["-0.5", "0.2"] {
        let text = format!(
            "t,step,stance_x,stance_since,{}\n0,0,0,0,{}\n0.1,1,0.4,{since},{}\n",
            header.strip_prefix("t,step,stance_x,").unwrap(),
            "0,0.88,0.05,0,0,0,0,0,0,0,0,0",
            "0,0.88,0.05,0,0,0,0,0,0,0,0,0"
        );
        let e = Reference::from_csv(&text, Path::new("ref.csv")).unwrap_err();
        assert!(
            e.to_string().contains("line 3, column `stance_since`: `"),
            "{e}"
        );
    }
    // a stance change in a file without stance_x names the column and the line
    let text = "t,step,pelvis_x,pelvis_y,trunk_angle,foot_x,foot_y,swing_angle,pelvis_vx,\
                pelvis_vy,trunk_rate,foot_vx,foot_vy,swing_rate\n\
                0,0,0,0.88,0.05,0,0,0,0,0,0,0,0,0\n0.1,1,0,0.88,0.05,0,0,0,0,0,0,0,0,0\n";
    let e = Reference::from_csv(text, Path::new("ref.csv")).unwrap_err();
    assert!(
        matches!(&e, ReferenceError::MissingColumn { column, .. } if column == "stance_x"),
        "{e}"
    );
    assert!(e.to_string().contains("line 3 changes the stance"), "{e}");
    // a first state the legs cannot reach, and a horizon below Δt_min, are refused too
    let far = file(&[row("0", "0", "0", "3"), row("0.1", "0", "0", "3")]);
    let r = Arc::new(Reference::from_csv(&far, Path::new("far.csv")).unwrap());
    let e = Scenario::paper().tracking(r, 0.2).unwrap_err();
    assert!(
        e.to_string().contains("far.csv: line 2: the first state"),
        "{e}"
    );
    let ok = file(&[row("0", "0", "0", "0"), row("0.1", "0", "0", "0")]);
    let r = Arc::new(Reference::from_csv(&ok, Path::new("ok.csv")).unwrap());
    let e = Scenario::paper().tracking(r, 0.001).unwrap_err();
    assert!(
        e.to_string().contains("horizon = 0.001 s is invalid"),
        "{e}"
    );
    // and through the command line, with the file's path
    let scratch = Scratch::new("bad-ref");
    let path = scratch.join("reference.csv");
    std::fs::write(
        &path,
        file(&[row("0", "0", "0", "0"), row("-1", "0", "0", "0")]),
    )
    .unwrap();
    let (ok, _, err) = biped(&[
        "track",
        "--reference",
        path.to_str().unwrap(),
        "--no-figures",
    ]);
    assert!(!ok);
    assert!(
        err.contains(&format!("{}: line 3, column `t`", path.display())),
        "{err}"
    );
}

/// A reference sampled at 100 Hz (`walk --record-every 10`: the stance changes between its
/// rows, at their `stance_since`) is followed to the end: every stance change taken, the
/// errors of the quintic between samples a few millimetres. The walk at the paper's pelvis
/// height (`leg_reach = 0`): with the leg reach the long steps end with the ZMP block changing
/// the motion most, and the errors there are larger (README, "Local control").
#[test]
fn a_reference_sampled_at_100_hz_is_followed() {
    let dir = Scratch::new("track-100hz");
    let (walk, tracked) = (dir.join("walk"), dir.join("track"));
    let paper_height = dir.join("paper_height.toml");
    assert!(simulation::PAPER.contains("leg_reach = 0.96 "));
    std::fs::write(
        &paper_height,
        simulation::PAPER.replacen("leg_reach = 0.96 ", "leg_reach = 0.0 ", 1),
    )
    .unwrap();
    let (ok, _, err) = biped(&[
        "walk",
        "--scenario",
        paper_height.to_str().unwrap(),
        "--record-every",
        "10",
        "--out",
        walk.to_str().unwrap(),
        "--no-figures",
    ]);
    assert!(ok, "{err}");
    let (ok, out, err) = biped(&[
        "track",
        "--reference",
        walk.join("trajectory.csv").to_str().unwrap(),
        "--out",
        tracked.to_str().unwrap(),
        "--no-figures",
    ]);
    assert!(ok, "{err}");
    assert!(out.contains("did not fall"), "{out}");
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(tracked.join("summary.json")).unwrap())
            .unwrap();
    let t = &summary["tracking"];
    assert_eq!(t["samples"], 1301);
    assert_eq!(t["stance_changes"], serde_json::json!([11, 11]));
    for (k, (max, rms)) in t["max"]
        .as_array()
        .unwrap()
        .iter()
        .zip(t["rms"].as_array().unwrap())
        .enumerate()
    {
        let (max, rms) = (max.as_f64().unwrap(), rms.as_f64().unwrap());
        assert!(
            max < 0.02 && rms < 0.002,
            "coordinate {k}: max {max}, RMS {rms}"
        );
    }
}

/// `biped track` writes walk's figures and fig10_tracking (SVG, PNG) with the reference in
/// them, and refuses a bad `--time-scale` and an output that would overwrite the reference.
#[test]
fn track_writes_its_figures_and_refuses_bad_flags() {
    let dir = Scratch::new("track-figures");
    let short = dir.join("short.toml");
    std::fs::write(
        &short,
        simulation::PAPER
            .replace("duration = 13.0", "duration = 2.0")
            .replace("start = 5.0", "start = 1.0")
            .replace("start = 10.0", "start = 1.5"),
    )
    .unwrap();
    let walk = dir.join("walk");
    let (ok, _, err) = biped(&[
        "walk",
        "--scenario",
        short.to_str().unwrap(),
        "--out",
        walk.to_str().unwrap(),
        "--no-figures",
    ]);
    assert!(ok, "{err}");
    let reference = walk.join("trajectory.csv");
    let out = dir.join("track");
    let (ok, stdout, err) = biped(&[
        "track",
        "--reference",
        reference.to_str().unwrap(),
        "--time-scale",
        "1.1",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(ok, "{err}");
    assert!(stdout.contains("fig4..fig10"), "{stdout}");
    assert!(
        stdout.contains("tracking ") && stdout.contains("pelvis_x"),
        "{stdout}"
    );
    for f in [
        "fig10_tracking.svg",
        "fig10_tracking.png",
        "fig5_zmp_cm.png",
        "walk.html",
    ] {
        let meta = std::fs::metadata(out.join(f)).unwrap_or_else(|e| panic!("{f}: {e}"));
        assert!(meta.len() > 1000, "{f}: {} bytes", meta.len());
    }
    let svg = std::fs::read_to_string(out.join("fig10_tracking.svg")).unwrap();
    assert!(svg.contains("reference") && svg.contains("swing_angle"));
    // 2 s played 1.1 times slower
    let (h, rows) = columns(&std::fs::read_to_string(out.join("trajectory.csv")).unwrap());
    assert!((column(&h, &rows, "t").last().unwrap() - 2.2).abs() < 1e-9);
    for (args, want) in [
        (
            vec!["--time-scale", "0"],
            "--time-scale 0: must be from 0.25 to 4",
        ),
        (vec!["--horizon=-1"], "horizon = -1 s is invalid"),
        (
            vec!["--out", walk.to_str().unwrap()],
            "would overwrite the reference",
        ),
    ] {
        let mut all = vec![
            "track",
            "--reference",
            reference.to_str().unwrap(),
            "--no-figures",
        ];
        if !args.contains(&"--out") {
            all.extend(["--out", out.to_str().unwrap()]);
        }
        all.extend(args.iter().copied());
        let (ok, _, err) = biped(&all);
        assert!(!ok && err.contains(want), "{args:?}: {err}");
    }
}
