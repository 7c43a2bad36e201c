//! The `biped` command line: outputs and error messages.

mod common;
#[path = "support/scratch.rs"]
mod scratch;

use common::biped;
use scratch::Scratch;

/// The JSON file at `path`, parsed.
fn json_file(path: &std::path::Path) -> serde_json::Value {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    serde_json::from_str(&text).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// The longest run of decimal digits in `s`: a number in a message is at most the 17
/// significant digits of an f64 and a few zeros, never the hundreds of 1e300 spelt out.
fn digit_run(s: &str) -> usize {
    s.split(|c: char| !c.is_ascii_digit())
        .map(str::len)
        .max()
        .unwrap_or(0)
}

#[test]
fn eval_prints_the_model_terms_of_both_models() {
    for model in ["paper", "heavy"] {
        let (ok, out, err) = biped(&[
            "eval",
            "--model",
            model,
            "--q",
            "0.1,0.3,-0.2,0.4,-0.5,0.1",
            "--w",
            "0.2,0,0,0,0,0",
            "--dw",
            "0,0,0,0,0,0",
        ]);
        assert!(ok, "{err}");
        let v: serde_json::Value = serde_json::from_str(&out).unwrap();
        assert_eq!(v["model"], model);
        assert_eq!(v["mass_matrix"].as_array().unwrap().len(), 6);
        assert!(v["zmp_x"].as_f64().unwrap().is_finite());
        assert_eq!(v["torques"].as_array().unwrap().len(), 6);
    }
}

/// `--base floating`: the free biped's 9×9 M and f (checked against the body-by-body
/// kinematics in tests/floating.rs); here the command's contract: shapes, symmetry, the
/// translation block m_total · I, Q = M u̇ − f, and a wrong count named.
#[test]
fn eval_prints_the_floating_base_equations() {
    let (ok, out, err) = biped(&[
        "eval",
        "--model",
        "paper",
        "--base",
        "floating",
        "--q",
        "0.3,-0.1,0.05,0.1,0.3,-0.2,0.4,-0.5,0.1",
        "--w",
        "0.5,-0.2,0.1,0.2,0,0,0,0,0",
        "--dw",
        "1,0,0,0,0,0,0,0,0",
    ]);
    assert!(ok, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    let m: Vec<Vec<f64>> = serde_json::from_value(v["mass_matrix"].clone()).unwrap();
    let f: Vec<f64> = serde_json::from_value(v["forces"].clone()).unwrap();
    let q: Vec<f64> = serde_json::from_value(v["generalized_forces"].clone()).unwrap();
    assert_eq!((m.len(), f.len(), q.len()), (9, 9, 9));
    let total = controller::models::paper::PARAMETERS.total_mass;
    assert!((m[0][0] - total).abs() < 1e-12 && (m[1][1] - total).abs() < 1e-12);
    assert_eq!(m[0][1], 0.0);
    for i in 0..9 {
        assert_eq!(m[i].len(), 9);
        assert!((q[i] - (m[i][0] - f[i])).abs() < 1e-9, "Q_{i}");
        assert!((0..9).all(|k| m[i][k] == m[k][i]), "row {i} not symmetric");
    }
    let (ok, _, err) = biped(&[
        "eval",
        "--model",
        "paper",
        "--base",
        "floating",
        "--q",
        "0,0,0,0,0,0",
        "--w",
        "0,0,0,0,0,0",
    ]);
    assert!(
        !ok && err.contains("--q") && err.contains("needs 9 values"),
        "{err}"
    );
}

/// `biped sweep` on a small grid: one row per combination, a combination the scenario check
/// refuses named with its reason, the paper's first operating point walking (as `walk` judges
/// it), the stability map written as SVG and PNG; bad ranges refused naming the flag.
#[test]
fn sweep_writes_a_row_per_run_and_the_stability_map() {
    let scratch = Scratch::new("sweep");
    let dir = scratch.join("out");
    let (ok, out, err) = biped(&[
        "sweep",
        "--step",
        "0.4:2.0:1.6",
        "--speed",
        "0.2:0.4:0.2",
        "--walk",
        "3",
        "--stop",
        "2",
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert!(ok, "{err}");
    assert!(out.contains("4 runs"), "{out}");
    let csv = std::fs::read_to_string(dir.join("sweep.csv")).unwrap();
    let rows: Vec<&str> = csv.lines().collect();
    assert_eq!(rows.len(), 5, "{csv}");
    assert!(rows[0].starts_with("step_m,speed_mps,outcome,fall,fall_t_s"));
    let row = |step: &str, speed: &str| {
        rows.iter()
            .find(|r| r.starts_with(&format!("{step},{speed},")))
            .unwrap_or_else(|| panic!("no row {step}, {speed}: {csv}"))
            .to_string()
    };
    assert!(row("0.4", "0.4").contains(",walks,"), "{csv}");
    let far = row("2", "0.4");
    assert!(
        far.contains(",refused,") && far.contains("cannot reach"),
        "{far}"
    );
    let svg = std::fs::read_to_string(dir.join("stability_map.svg")).unwrap();
    assert!(svg.contains("<svg") && svg.contains("Stability map"));
    let png = std::fs::read(dir.join("stability_map.png")).unwrap();
    assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n");
    for (flag, value) in [
        ("--step", "0.8:0.1:0.1"),
        ("--speed", "0.1:1:0.001"),
        ("--step", "a:b"),
    ] {
        let (ok, _, err) = biped(&["sweep", flag, value, "--out", dir.to_str().unwrap()]);
        assert!(!ok && err.contains(flag) && err.contains(value), "{err}");
    }
}

/// `biped sweep --x NAME=… --y NAME=…`: the map over other quantities — controller rate ×
/// push at the trunk here, each run the base scenario's experiment — with their columns and
/// labels; unknown and repeated axes are refused naming the flag.
#[test]
fn sweep_over_rate_and_push_writes_their_map() {
    let scratch = Scratch::new("sweep-axes");
    let dir = scratch.join("out");
    let (ok, out, err) = biped(&[
        "sweep",
        "--x",
        "rate=500:1000:500",
        "--y",
        "push=-10:50:30",
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert!(ok, "{err}");
    assert!(out.contains("6 runs"), "{out}");
    let csv = std::fs::read_to_string(dir.join("sweep.csv")).unwrap();
    let rows: Vec<&str> = csv.lines().collect();
    assert_eq!(rows.len(), 7, "{csv}");
    assert!(
        rows[0].starts_with("push_ns,rate_hz,outcome,"),
        "{}",
        rows[0]
    );
    let row = |push: &str, rate: &str| {
        rows.iter()
            .find(|r| r.starts_with(&format!("{push},{rate},")))
            .unwrap_or_else(|| panic!("no row {push}, {rate}: {csv}"))
            .to_string()
    };
    // the experiment itself walks at both rates; 20 N s forwards it walks on after a capture
    // step (its mean speed then more than 3 % off), 50 N s tips it over
    assert!(
        row("20", "1000").contains(",\"walks, off speed\","),
        "{csv}"
    );
    assert!(row("50", "1000").contains(",falls,tipping,"), "{csv}");
    assert!(row("-10", "1000").contains(",walks,"), "{csv}");
    assert!(row("-10", "500").contains(",walks,"), "{csv}");
    let svg = std::fs::read_to_string(dir.join("stability_map.svg")).unwrap();
    assert!(svg.contains("controller rate (Hz)") && svg.contains("push at the trunk"));
    assert!(
        !svg.contains("operating points"),
        "only the step × speed map has them"
    );
    for (args, want) in [
        (vec!["--x", "bogus=1:2:1"], "no axis \"bogus\""),
        (vec!["--x", "rate"], "NAME=LO:HI:STEP"),
        (vec!["--x", "step=0.1:0.2:0.1"], "the two axes must differ"),
    ] {
        let mut all = vec!["sweep", "--out", dir.to_str().unwrap()];
        all.extend(args.iter().copied());
        let (ok, _, err) = biped(&all);
        assert!(!ok && err.contains(want), "{args:?}: {err}");
    }
}

/// The sensors on the map's axes: angle noise × speed, one walking phase from standing each.
/// At 0.4 m/s 2 mrad walks (through the controller's angle filter: tests/sensor.rs), a
/// negative noise is a row the scenario check refused, naming the field; and the delay's and
/// the rate noise's axes write their columns.
#[test]
fn sweep_over_the_sensors_writes_their_map() {
    let scratch = Scratch::new("sweep-sensors");
    let dir = scratch.join("out");
    let (ok, out, err) = biped(&[
        "sweep",
        "--x",
        "angle_noise=-0.002:0.002:0.002",
        "--y",
        "speed=0.4:0.4:0.1",
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert!(ok, "{err}");
    assert!(out.contains("3 runs"), "{out}");
    let csv = std::fs::read_to_string(dir.join("sweep.csv")).unwrap();
    assert!(
        csv.starts_with("speed_mps,angle_noise_rad,outcome,"),
        "{csv}"
    );
    let row = |noise: &str| {
        csv.lines()
            .find(|r| r.starts_with(&format!("0.4,{noise},")))
            .unwrap_or_else(|| panic!("no row {noise}: {csv}"))
            .to_string()
    };
    assert!(row("0").contains(",walks,"), "{csv}");
    // noise keeps a standing robot jittering: it walks, not at rest to the exact run's 1e-6
    assert!(row("0.002").contains(",\"walks"), "{csv}");
    assert!(
        row("-0.002").contains(",refused,") && row("-0.002").contains("sensor.angle_noise"),
        "{csv}"
    );
    let svg = std::fs::read_to_string(dir.join("stability_map.svg")).unwrap();
    assert!(svg.contains("angle noise"), "the axis label");
    for (axis, column) in [
        ("delay=0:0.001:0.001", "delay_s"),
        ("rate_noise=0:0.01:0.01", "rate_noise_radps"),
    ] {
        let (ok, _, err) = biped(&[
            "sweep",
            "--x",
            axis,
            "--y",
            "speed=0.4:0.4:0.1",
            "--out",
            dir.to_str().unwrap(),
        ]);
        assert!(ok, "{axis}: {err}");
        let csv = std::fs::read_to_string(dir.join("sweep.csv")).unwrap();
        assert!(csv.starts_with(&format!("speed_mps,{column},")), "{csv}");
        assert_eq!(csv.lines().count(), 3, "{csv}");
    }
}

/// The floor on the map's axes (the contact plant): a step of floor_step beyond floor_at, the
/// base experiment each. On contact.toml a floor 1 cm lower beyond 1.45 m completes (the late
/// landing) and the level floor walks; the axes are refused on the rigid foot, naming the file.
#[test]
fn sweep_over_the_floor_writes_its_map_and_needs_the_contact_plant() {
    let scratch = Scratch::new("sweep-floor");
    let dir = scratch.join("out");
    let contact = concat!(env!("CARGO_MANIFEST_DIR"), "/scenarios/contact.toml");
    let (ok, out, err) = biped(&[
        "sweep",
        "--scenario",
        contact,
        "--x",
        "floor_step=-0.01:0:0.01",
        "--y",
        "floor_at=1.45:1.45:0.1",
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert!(ok, "{err}");
    assert!(out.contains("2 runs"), "{out}");
    let csv = std::fs::read_to_string(dir.join("sweep.csv")).unwrap();
    assert!(csv.starts_with("floor_at_m,floor_step_m,outcome,"), "{csv}");
    for h in ["-0.01", "0"] {
        let row = csv
            .lines()
            .find(|r| r.starts_with(&format!("1.45,{h},")))
            .unwrap_or_else(|| panic!("no row {h}: {csv}"));
        assert!(row.contains(",walks,"), "{row}");
    }
    let svg = std::fs::read_to_string(dir.join("stability_map.svg")).unwrap();
    assert!(svg.contains("floor step"), "the axis label");
    let (ok, _, err) = biped(&[
        "sweep",
        "--x",
        "floor_step=0:0.01:0.01",
        "--y",
        "speed=0.4:0.4:0.1",
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert!(
        !ok && err.contains("floor_step") && err.contains("rigid-foot"),
        "{err}"
    );
}

/// `biped sweep --starts N --seed S`: the base experiment from random standing starts, one row
/// each with its four values, the same rows for the same seed, the scatter map written.
#[test]
fn sweep_over_random_starts_writes_a_row_per_start() {
    let scratch = Scratch::new("sweep-starts");
    let dir = scratch.join("out");
    let run = |seed: &str| {
        let (ok, out, err) = biped(&[
            "sweep",
            "--starts",
            "6",
            "--seed",
            seed,
            "--out",
            dir.to_str().unwrap(),
        ]);
        assert!(ok, "{err}");
        (out, std::fs::read_to_string(dir.join("sweep.csv")).unwrap())
    };
    let (out, csv) = run("3");
    let rows: Vec<&str> = csv.lines().collect();
    assert!(
        rows[0].starts_with("pelvis_x_m,pelvis_y_m,trunk_rad,swing_x_m,outcome,"),
        "{}",
        rows[0]
    );
    // the starts with the centre of mass in the footprint, at most the six drawn
    assert!(rows.len() >= 2 && rows.len() <= 7, "{csv}");
    assert!(out.contains(&format!("{} runs", rows.len() - 1)), "{out}");
    for r in &rows[1..] {
        let v: Vec<f64> = r.split(',').take(4).map(|x| x.parse().unwrap()).collect();
        assert!(
            (-0.1..=0.2).contains(&v[0]) && (-0.3..=0.3).contains(&v[3]),
            "{r}"
        );
    }
    assert_eq!(run("3").1, csv, "a seed repeats");
    assert_ne!(run("4").1, csv, "another seed draws other starts");
    let svg = std::fs::read_to_string(dir.join("stability_map.svg")).unwrap();
    assert!(svg.contains("Random standing starts") && svg.contains("swing ankle x"));
}

#[test]
fn the_default_scenario_printed_is_a_valid_scenario() {
    let (ok, out, _) = biped(&["scenario", "--print-default"]);
    assert!(ok);
    simulation::Scenario::from_toml(&out, std::path::Path::new("printed.toml")).unwrap();
}

#[test]
fn bad_input_ends_in_a_message_naming_the_problem() {
    let dir = Scratch::new("cli");
    let paper = simulation::PAPER;
    let cases: Vec<(&str, String, Vec<&str>)> = vec![
        (
            "unknown-model",
            paper.replace("model = \"paper\"", "model = \"robot\""),
            vec!["model", "robot", "paper"],
        ),
        (
            "long-steps",
            paper.replace("step = 0.8", "step = 1.5"),
            vec!["phase[1].step", "cannot reach"],
        ),
        (
            "negative-speed",
            paper.replace("speed = 0.4", "speed = -0.4"),
            vec!["phase[0].speed"],
        ),
        (
            "typo",
            paper.replace("duration = 13.0", "duraton = 13.0"),
            vec!["duraton"],
        ),
        (
            "order",
            paper.replace("start = 5.0", "start = 12.0"),
            vec!["phase[2].start", "increasing"],
        ),
        (
            "rate",
            paper.replace("rate = 1000.0", "rate = 0.0"),
            vec!["rate"],
        ),
        (
            "syntax",
            paper.replace("duration = 13.0", "duration = = 13"),
            vec!["line", "column"],
        ),
        (
            "height",
            paper.replace("pelvis_height = 0.9", "pelvis_height = 1.2"),
            vec!["pelvis_height"],
        ),
        (
            "friction-law",
            paper.replace("friction_law = \"stiction\"", "friction_law = \"sticky\""),
            vec!["contact.friction_law", "sticky", "regularised"],
        ),
        (
            "other-laws-parameter",
            paper.replace("# slip_velocity = 0.01", "slip_velocity = 0.01"),
            vec!["contact.slip_velocity", "\"regularised\" only"],
        ),
        (
            // a number checked for its law only, not its range: shown as 1e300, not 301 digits
            "other-laws-parameter-huge",
            paper.replace("# slip_velocity = 0.01", "slip_velocity = 1e300"),
            vec!["field `contact.slip_velocity` = 1e300 is invalid"],
        ),
        (
            "stiction-parameter",
            paper.replace(
                "friction_law = \"stiction\"",
                "friction_law = \"regularised\"",
            ),
            vec!["contact.tangential_stiffness", "\"stiction\" only"],
        ),
        (
            "tangential-stiffness",
            paper.replace("tangential_stiffness = 1e6", "tangential_stiffness = -1e6"),
            vec!["contact.tangential_stiffness", "-1000000", "N/m"],
        ),
    ];
    for (name, text, expect) in cases {
        let path = dir.join(format!("{name}.toml"));
        std::fs::write(&path, text).unwrap();
        let (ok, _, err) = biped(&[
            "walk",
            "--scenario",
            path.to_str().unwrap(),
            "--out",
            dir.join("o").to_str().unwrap(),
        ]);
        assert!(!ok, "{name}: should fail");
        assert!(digit_run(&err) < 24, "{name}: a number spelt out in {err}");
        assert!(err.contains(path.to_str().unwrap()), "{name}: {err}");
        for e in expect {
            assert!(err.contains(e), "{name}: {err:?} should mention {e:?}");
        }
    }
    let (ok, _, err) = biped(&["walk", "--scenario", "/nonexistent/s.toml"]);
    assert!(!ok && err.contains("/nonexistent/s.toml"), "{err}");
    let (ok, _, err) = biped(&[
        "eval",
        "--model",
        "nope",
        "--q",
        "0,0,0,0,0,0",
        "--w",
        "0,0,0,0,0,0",
    ]);
    assert!(!ok && err.contains("nope"), "{err}");
    let (ok, _, err) = biped(&["walk", "--bogus"]);
    assert!(!ok && err.contains("--bogus"), "{err}");
}

#[test]
fn walk_writes_trajectory_summary_figures_and_page() {
    let scratch = Scratch::new("walk");
    let dir = scratch.join("out");
    let (ok, out, err) = biped(&["walk", "--out", dir.to_str().unwrap()]);
    assert!(ok, "{err}");
    assert!(out.contains("did not fall"), "{out}");
    for f in ["trajectory.csv", "summary.json", "walk.html"] {
        assert!(dir.join(f).is_file(), "{f}");
    }
    for fig in [
        "fig4_walk",
        "fig5_zmp_cm",
        "fig6_velocities",
        "fig7_torques",
        "fig8_limits",
    ] {
        for ext in ["svg", "png"] {
            let p = dir.join(format!("{fig}.{ext}"));
            assert!(
                std::fs::metadata(&p)
                    .map(|m| m.len() > 10_000)
                    .unwrap_or(false),
                "{}",
                p.display()
            );
        }
        let svg = std::fs::read_to_string(dir.join(format!("{fig}.svg"))).unwrap();
        assert!(svg.contains("Fig. "), "{fig}: the title is drawn");
    }
    let csv = std::fs::read_to_string(dir.join("trajectory.csv")).unwrap();
    let header = csv.lines().next().unwrap();
    for col in [
        "t",
        "step",
        "stance",
        "stance_x",
        "q1",
        "w6",
        "T3",
        "zmp_x",
        "cm_vx",
        "pelvis_vx",
        "trunk_angle",
        "foot_y",
        "projection",
        "fx",
        "active_rows",
        "knee_swing",
    ] {
        assert!(header.split(',').any(|c| c == col), "column {col}");
    }
    assert_eq!(
        csv.lines().count(),
        13_002,
        "a header and one row per tick of 13 s at 1 kHz"
    );
    let summary = json_file(&dir.join("summary.json"));
    assert_eq!(summary["fell"]["fell"], false);
}

#[test]
fn an_unwritable_output_folder_is_named() {
    // a folder inside a regular file cannot be created, even by root
    let scratch = Scratch::new("file");
    let file = scratch.join("file");
    std::fs::write(&file, "x").unwrap();
    let out = file.join("out");
    let (ok, _, err) = biped(&["walk", "--out", out.to_str().unwrap(), "--no-figures"]);
    assert!(!ok, "must fail");
    assert!(
        err.contains(out.to_str().unwrap()) && err.contains("cannot create"),
        "{err}"
    );
}

/// Resources stay bounded: an output that would be too large, and a run that would take too
/// long, are refused before the run with the numbers and the way out; command-line overrides
/// pass the file's validation.
#[test]
fn oversized_runs_and_bad_overrides_are_refused_before_the_run() {
    let dir = Scratch::new("bounds");
    let hour = simulation::PAPER.replace("duration = 13.0", "duration = 3600.0");
    let cases = [
        (
            "hour",
            hour.clone(),
            vec![],
            vec!["GB", "--record-every", "N ≥ 5"],
        ),
        (
            "megahertz",
            hour.replace("rate = 1000.0", "rate = 1e6"),
            vec![],
            vec!["rate", "3.600e9", "integrator steps"],
        ),
        (
            "rate-50",
            simulation::PAPER.to_string(),
            vec!["--rate", "50"],
            vec!["substeps", "20.000 ms", "substeps ≥ 10"],
        ),
        (
            "rate-0",
            simulation::PAPER.to_string(),
            vec!["--rate", "0"],
            vec!["--rate 0", "field `rate`", "between 50 and 1e6"],
        ),
        (
            "projection",
            simulation::PAPER.to_string(),
            vec!["--projection", "sideways"],
            vec!["--projection", "sideways", "perpendicular"],
        ),
        (
            "task-ramp",
            simulation::PAPER.to_string(),
            vec!["--task-ramp=-0.1"],
            vec![
                "--task-ramp -0.1",
                "field `task_ramp`",
                "between 0.001 and 2",
            ],
        ),
        (
            "task-ramp-file",
            simulation::PAPER.replace("task_ramp = 0.0 ", "task_ramp = 5.0 "),
            vec![],
            vec![
                "field `task_ramp` = 5.0 is invalid",
                "speed change per step",
            ],
        ),
        (
            // a huge number is shown as 1e300, not as its 301 digits
            "duration-huge",
            simulation::PAPER.replace("duration = 13.0 ", "duration = 1e300 "),
            vec![],
            vec![
                "field `duration` = 1e300 is invalid",
                "between 0.001 and 3600",
            ],
        ),
        (
            "rate-huge",
            simulation::PAPER.to_string(),
            vec!["--rate", "1e300"],
            vec!["--rate 1e300: invalid", "field `rate`"],
        ),
    ];
    for (name, text, extra, expect) in cases {
        let path = dir.join(format!("{name}.toml"));
        std::fs::write(&path, text).unwrap();
        let out = dir.join(format!("out-{name}"));
        let mut args = vec![
            "walk",
            "--scenario",
            path.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ];
        args.extend(extra);
        let started = std::time::Instant::now();
        let (ok, _, err) = biped(&args);
        assert!(!ok, "{name}: should fail");
        assert!(digit_run(&err) < 24, "{name}: a number spelt out in {err}");
        assert!(
            started.elapsed().as_secs_f64() < 5.0,
            "{name}: refused before the run"
        );
        for e in expect {
            assert!(err.contains(e), "{name}: {err:?} should mention {e:?}");
        }
        assert!(
            !out.join("trajectory.csv").exists(),
            "{name}: nothing written"
        );
    }
}

/// `--record-every N` writes one row in N ticks; the summary still sees every tick.
#[test]
fn record_every_decimates_the_trajectory_only() {
    let scratch = Scratch::new("every");
    let dir = scratch.join("out");
    let (ok, _, err) = biped(&[
        "walk",
        "--out",
        dir.to_str().unwrap(),
        "--record-every",
        "10",
        "--no-figures",
    ]);
    assert!(ok, "{err}");
    let csv = std::fs::read_to_string(dir.join("trajectory.csv")).unwrap();
    assert_eq!(
        csv.lines().count(),
        1 + 1301,
        "header + ticks 0, 10, …, 13000"
    );
    let summary = json_file(&dir.join("summary.json"));
    assert_eq!(summary["touch_downs"], 11);
    assert_eq!(summary["fell"]["fell"], false);
}

/// `biped walk` on a floor that is not level draws it: walk.html carries the floor's outline
/// (its vertices between the run's ends) and the stance foot's floor height per frame.
#[test]
fn walk_draws_the_floors_profile() {
    let scratch = Scratch::new("walk-floor");
    let contact = concat!(env!("CARGO_MANIFEST_DIR"), "/scenarios/contact.toml");
    let text = std::fs::read_to_string(contact).unwrap();
    let text = text.replacen(
        "\n[contact]",
        "\n[contact]\nfloor = [[1.45, 0.0], [1.47, -0.01]]\n#",
        1,
    );
    let file = scratch.join("uneven.toml");
    std::fs::write(&file, text).unwrap();
    let dir = scratch.join("out");
    let (ok, _, err) = biped(&[
        "walk",
        "--scenario",
        file.to_str().unwrap(),
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert!(ok, "{err}");
    let html = std::fs::read_to_string(dir.join("walk.html")).unwrap();
    assert!(
        html.contains("[1.4500,0.0000],[1.4700,-0.0100]"),
        "the floor's vertices in walk.html"
    );
    assert!(html.contains("\"g\":-0.0100"), "a frame on the lower floor");
}

/// `biped robustness` on the contact plant also tries steps in the floor: with the late
/// landing (contact_landing.toml) a floor at least 1 cm lower beyond either edge walks
/// (measured: −2 cm … +5 mm).
#[test]
fn robustness_tries_floor_steps_on_the_contact_plant() {
    let scratch = Scratch::new("robustness-floor");
    let dir = scratch.join("out");
    let scenario = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/scenarios/contact_landing.toml"
    );
    let (ok, out, err) = biped(&[
        "robustness",
        "--scenario",
        scenario,
        "--samples",
        "2",
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert!(ok, "{err}");
    assert!(out.contains("floor step"), "{out}");
    let json = json_file(&dir.join("robustness.json"));
    let tried = json["floor_step"].as_array().expect("floor steps tried");
    assert_eq!(tried.len(), 9, "{tried:?}");
    let range = &json["floor_step_range"];
    assert!(
        range[0].as_f64().is_some_and(|down| down <= -0.01),
        "{range}"
    );
    assert!(range[1].as_f64().is_some_and(|up| up >= 0.0), "{range}");
}

/// `biped robustness` measures the table on the default scenario and writes it as JSON: the
/// pushes survived both ways (at least 10 N s — measured 14.8 and 33.5), 1000 Hz walks, the
/// random starts counted (all inside the footprint, some completing), the sensor limits (noise
/// through the angle and rate filters, delay through the delay predictor), the whole-body mass
/// factors (through the mass estimate); a bad flag is refused with its name and value.
#[test]
fn robustness_measures_the_table() {
    let scratch = Scratch::new("robustness");
    let dir = scratch.join("out");
    let (ok, out, err) = biped(&[
        "robustness",
        "--samples",
        "6",
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert!(ok, "{err}");
    assert!(out.contains("largest push"), "{out}");
    let json = json_file(&dir.join("robustness.json"));
    for way in ["push_forwards", "push_backwards"] {
        assert!(
            json[way].as_f64().is_some_and(|v| v >= 10.0),
            "{way}: {}",
            json[way]
        );
    }
    assert_eq!(json["rates"][0], serde_json::json!([1000.0, true]));
    let (inside, done) = (
        json["starts_inside"].as_u64(),
        json["starts_completed"].as_u64(),
    );
    assert!(inside.is_some_and(|n| n <= 6) && done <= inside, "{json}");
    // through the controller's angle filter the rigid foot walks with an IMU's noise
    assert!(
        json["angle_noise"].as_f64().is_some_and(|v| v >= 2e-3),
        "{}",
        json["angle_noise"]
    );
    // and through the rate filter with differenced encoders' rate noise
    assert!(
        json["rate_noise"].as_f64().is_some_and(|v| v >= 0.02),
        "{}",
        json["rate_noise"]
    );
    // through the controller's delay predictor it walks with 10 ms of sensor delay
    assert!(
        json["delay_ticks"].as_u64().is_some_and(|d| d >= 10),
        "{}",
        json["delay_ticks"]
    );
    // through the mass estimate a robot 40 % lighter to 80 % heavier as a whole walks
    let range = &json["mass_range"];
    assert!(
        range[0].as_f64().is_some_and(|lo| lo <= 0.6)
            && range[1].as_f64().is_some_and(|hi| hi >= 1.8),
        "{range}"
    );
    // the rigid foot stands on the model's floor: no floor steps tried
    assert!(json["floor_step"].is_null(), "{}", json["floor_step"]);
    let (ok, _, err) = biped(&[
        "robustness",
        "--push-duration",
        "9",
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert!(
        !ok && err.contains("--push-duration") && err.contains('9'),
        "{err}"
    );
}
