#![allow(clippy::needless_range_loop)]
//! `biped export` checked by the tools it is for: Pinocchio loads the URDF, MuJoCo the MJCF,
//! and on 20 random states each engine's mass matrix, bias forces and frame positions equal
//! the generated model's (`tests/engines/check.py`), to a relative 1e-10 — a sign or axis
//! error, a centre of mass on the wrong side or a misplaced joint fails it. And the round trip:
//! the exported documents parsed back give every number of the model.
//!
//! The engines come from PyPI (`pin`, `mujoco`); `.ci/run` installs them in a virtual
//! environment and sets `BIPED_ENGINES_PYTHON` and `BIPED_ENGINES_REQUIRED`. Elsewhere the
//! check skips with a message when they are missing (set `BIPED_ENGINES_PYTHON` to a Python
//! that has them).

mod common;
#[path = "support/scratch.rs"]
mod scratch;

use std::path::{Path, PathBuf};
use std::process::Command;

use common::{Rng, models};
use controller::{BipedModel, DOF, ModelParameters, Trig, sin_cos, sin_cos_n};
use scratch::Scratch;
use serde_json::{Value, json};

/// Writes `format`/`base` of `model` to `path` with the `biped` command.
fn export(model: &str, format: &str, base: &str, path: &Path) {
    let out = Command::new(env!("CARGO_BIN_EXE_biped"))
        .args([
            "export", "--model", model, "--format", format, "--base", base,
        ])
        .arg("--out")
        .arg(path)
        .output()
        .expect("biped runs");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

fn folder(name: &str) -> Scratch {
    Scratch::new(&format!("engines-{name}"))
}

/// The Python with Pinocchio and MuJoCo, or `None` (skip) where they are not installed and not
/// required.
fn engines_python() -> Option<PathBuf> {
    let required = std::env::var_os("BIPED_ENGINES_REQUIRED").is_some();
    let candidates: Vec<PathBuf> = match std::env::var_os("BIPED_ENGINES_PYTHON") {
        Some(p) => vec![p.into()],
        None => vec![
            Path::new(env!("CARGO_MANIFEST_DIR")).join(".venv-engines/bin/python"),
            "python3".into(),
        ],
    };
    for python in candidates {
        let ok = Command::new(&python)
            .args(["-c", "import pinocchio, mujoco"])
            .output()
            .is_ok_and(|o| o.status.success());
        if ok {
            return Some(python);
        }
    }
    assert!(
        !required,
        "BIPED_ENGINES_REQUIRED is set but no Python with pinocchio and mujoco was found \
         (BIPED_ENGINES_PYTHON, .venv-engines): .ci/run installs them"
    );
    eprintln!(
        "skipped: no Python with the `pin` and `mujoco` packages (pip install pin mujoco, and \
         set BIPED_ENGINES_PYTHON)"
    );
    None
}

/// 20 random fixed-stance states of `model` with its M, f and the knees', hip's and swing
/// ankle's positions.
fn fixed_states(model: &dyn BipedModel, rng: &mut Rng) -> Vec<Value> {
    (0..20)
        .map(|_| {
            let q: [f64; DOF] = core::array::from_fn(|_| rng.uniform(-0.8, 0.8));
            let w: [f64; DOF] = core::array::from_fn(|_| rng.uniform(-2.0, 2.0));
            let trig = Trig::new(&q);
            let p = model.body_points(&trig);
            json!({
                "q": q, "w": w,
                "M": model.mass_matrix(&trig),
                "f": model.forces(&trig, &w),
                "points": [p[0], p[1], p[3], p[4]],
            })
        })
        .collect()
}

/// 20 random floating-base states (x_O, y_O, θ0..θ6 and rates) with the free biped's M and f.
fn floating_states(model: &dyn BipedModel, rng: &mut Rng) -> Vec<Value> {
    (0..20)
        .map(|_| {
            let mut x: [f64; 9] = core::array::from_fn(|_| rng.uniform(-0.8, 0.8));
            x[1] += 1.5;
            let u: [f64; 9] = core::array::from_fn(|_| rng.uniform(-2.0, 2.0));
            let angle: [f64; DOF] = core::array::from_fn(|k| x[3 + k]);
            let (sin, cos) = sin_cos_n(&angle);
            let trig = Trig { sin, cos, angle };
            let (s0, c0) = sin_cos(x[2]);
            let rates: [f64; 7] = core::array::from_fn(|k| u[2 + k]);
            json!({
                "x": x, "u": u,
                "M": model.floating_mass_matrix(&trig, &[s0, c0]),
                "f": model.floating_forces(&trig, &[s0, c0], &rates),
            })
        })
        .collect()
}

/// Pinocchio's crba, nonLinearEffects and frame positions on the URDF of the fixed-stance
/// chain, Pinocchio and MuJoCo's mass matrix and bias forces on the floating-base URDF and
/// MJCF, for every model: the same numbers as the generated model's, to 1e-10 relative.
#[test]
fn pinocchio_and_mujoco_agree_with_the_generated_model() {
    let Some(python) = engines_python() else {
        return;
    };
    let dir = folder("check");
    let mut rng = Rng(11);
    let mut spec = Vec::new();
    for model in models() {
        let name = model.parameters().name;
        let files = ["fixed.urdf", "floating.urdf", "floating.xml"]
            .map(|f| dir.join(format!("{name}-{f}")));
        export(name, "urdf", "fixed", &files[0]);
        export(name, "urdf", "floating", &files[1]);
        export(name, "mjcf", "floating", &files[2]);
        spec.push(json!({
            "name": name,
            "gravity": model.parameters().gravity,
            "fixed": {"urdf": files[0], "states": fixed_states(model, &mut rng)},
            "floating": {"urdf": files[1], "mjcf": files[2], "states": floating_states(model, &mut rng)},
        }));
    }
    let input = dir.join("states.json");
    std::fs::write(&input, json!({ "models": spec }).to_string()).unwrap();
    let script = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/engines/check.py");
    let out = Command::new(&python)
        .arg(&script)
        .arg(&input)
        .output()
        .expect("python runs");
    assert!(
        out.status.success(),
        "check.py failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let errors: Value = serde_json::from_slice(&out.stdout).expect("check.py prints JSON");
    eprintln!("largest relative differences: {errors}");
    let mut checked = 0;
    for (model, e) in errors.as_object().expect("per model") {
        for (what, v) in e.as_object().expect("per quantity") {
            let v = v.as_f64().expect("a number");
            assert!(v <= 1e-10, "{model}: {what} differs by {v:e}");
            checked += 1;
        }
    }
    assert_eq!(checked, 7 * models().len());
}

/// The numbers of `text` in attribute `attr` of the elements named `tag` whose attribute
/// `key` is `value` (the first such element).
fn attr(doc: &roxmltree::Document, tag: &str, key: &str, value: &str, attr: &str) -> Vec<f64> {
    let node = doc
        .descendants()
        .find(|n| n.has_tag_name(tag) && n.attribute(key) == Some(value))
        .unwrap_or_else(|| panic!("no <{tag} {key}=\"{value}\">"));
    numbers(
        node.attribute(attr)
            .unwrap_or_else(|| panic!("<{tag}> has no {attr}")),
    )
}

fn numbers(text: &str) -> Vec<f64> {
    text.split_whitespace()
        .map(|v| v.parse().expect("a number"))
        .collect()
}

/// The URDF parsed back: every link's mass, centre of mass and inertia, every joint's origin
/// (the segment lengths), range (the anatomical limits through the joint's sign) and torque
/// limit, and the heel and toe (the footprint) are the model file's numbers, bit for bit.
#[test]
fn the_urdf_gives_back_every_number_of_the_model() {
    let dir = folder("urdf");
    for model in models() {
        let p = model.parameters();
        let path = dir.join(format!("{}.urdf", p.name));
        export(p.name, "urdf", "fixed", &path);
        let text = std::fs::read_to_string(&path).unwrap();
        let doc = roxmltree::Document::parse(&text).expect("well-formed XML");
        let link = |name: &str| {
            let node = doc
                .descendants()
                .find(|n| n.has_tag_name("link") && n.attribute("name") == Some(name))
                .unwrap_or_else(|| panic!("no link {name}"));
            let child = |tag: &str, a: &str| {
                numbers(
                    node.descendants()
                        .find(|n| n.has_tag_name(tag))
                        .and_then(|n| n.attribute(a))
                        .unwrap_or_else(|| panic!("{name}: no {tag} {a}")),
                )
            };
            (
                child("mass", "value")[0],
                child("origin", "xyz"),
                child("inertia", "iyy")[0],
            )
        };
        let segments = segments(p);
        for (name, mass, com, inertia) in segments {
            let (m, origin, i) = link(name);
            assert_eq!((m, i), (mass, inertia), "{}: {name}", p.name);
            assert_eq!(origin, vec![com[0], 0.0, com[1]], "{}: {name}", p.name);
        }
        let lengths = [
            0.0,
            p.shank.length,
            p.thigh.length,
            0.0,
            -p.thigh.length,
            -p.shank.length,
        ];
        for k in 0..DOF {
            let joint = format!("q{}", k + 1);
            let node = doc
                .descendants()
                .find(|n| n.has_tag_name("joint") && n.attribute("name") == Some(joint.as_str()))
                .expect("joint");
            let child = |tag: &str, a: &str| {
                numbers(
                    node.children()
                        .find(|n| n.has_tag_name(tag))
                        .and_then(|n| n.attribute(a))
                        .unwrap(),
                )
            };
            assert_eq!(child("origin", "xyz"), vec![0.0, 0.0, lengths[k]]);
            assert_eq!(child("axis", "xyz"), vec![0.0, -1.0, 0.0]);
            let limit = p.limits.joint(k);
            let sign = controller::JointLimits::anatomical_sign(k);
            let mut range = limit.angle.map(|a| sign * a);
            range.sort_by(f64::total_cmp);
            assert_eq!(
                [child("limit", "lower")[0], child("limit", "upper")[0]],
                range
            );
            assert_eq!(child("limit", "effort")[0], limit.torque);
        }
        let sphere = |name: &str| {
            let node = doc
                .descendants()
                .find(|n| n.has_tag_name("collision") && n.attribute("name") == Some(name))
                .expect("contact");
            numbers(
                node.children()
                    .find(|n| n.has_tag_name("origin"))
                    .unwrap()
                    .attribute("xyz")
                    .unwrap(),
            )[0]
        };
        assert_eq!(sphere("stance_heel"), p.footprint_min);
        assert_eq!(sphere("swing_toe"), p.footprint_max);
    }
}

/// The MJCF parsed back: gravity, every body's inertial data and joint range, the heels' and
/// toes' positions and friction, the motors' torque limits.
#[test]
fn the_mjcf_gives_back_every_number_of_the_model() {
    let dir = folder("mjcf");
    for model in models() {
        let p = model.parameters();
        let path = dir.join(format!("{}.xml", p.name));
        export(p.name, "mjcf", "floating", &path);
        let text = std::fs::read_to_string(&path).unwrap();
        let doc = roxmltree::Document::parse(&text).expect("well-formed XML");
        let option = doc
            .descendants()
            .find(|n| n.has_tag_name("option"))
            .unwrap();
        assert_eq!(
            numbers(option.attribute("gravity").unwrap()),
            vec![0.0, 0.0, -p.gravity]
        );
        for (name, mass, com, inertia) in segments(p) {
            let body = doc
                .descendants()
                .find(|n| n.has_tag_name("body") && n.attribute("name") == Some(name))
                .expect("body");
            let inertial = body
                .children()
                .find(|n| n.has_tag_name("inertial"))
                .unwrap();
            assert_eq!(numbers(inertial.attribute("mass").unwrap()), vec![mass]);
            assert_eq!(
                numbers(inertial.attribute("pos").unwrap()),
                vec![com[0], 0.0, com[1]]
            );
            assert_eq!(
                numbers(inertial.attribute("diaginertia").unwrap()),
                vec![inertia; 3]
            );
        }
        for k in 0..DOF {
            let joint = format!("q{}", k + 1);
            let range = attr(&doc, "joint", "name", &joint, "range");
            let limit = p.limits.joint(k);
            let sign = controller::JointLimits::anatomical_sign(k);
            let mut want = limit.angle.map(|a| sign * a);
            want.sort_by(f64::total_cmp);
            assert_eq!(range, want.to_vec());
            let motor = attr(&doc, "motor", "joint", &joint, "ctrlrange");
            assert_eq!(motor, vec![-limit.torque, limit.torque]);
        }
        let heel = attr(&doc, "geom", "name", "stance_heel", "pos");
        let toe = attr(&doc, "geom", "name", "swing_toe", "pos");
        assert_eq!((heel[0], toe[0]), (p.footprint_min, p.footprint_max));
        assert_eq!(attr(&doc, "geom", "name", "floor", "friction")[0], 0.6);
    }
}

/// (link, mass, centre of mass [x, z] in the link frame, I_yy) of the model's seven bodies, as
/// this test reads the model: segments upright from their ankle, knee or hip; the swing leg
/// hanging from the hip with its centre of mass `com` from its knee and ankle.
fn segments(p: &ModelParameters) -> [(&'static str, f64, [f64; 2], f64); 7] {
    let (s, t, tr, f) = (&p.shank, &p.thigh, &p.trunk, &p.foot);
    [
        ("stance_foot", f.mass, [f.com_x, f.com_y], f.inertia),
        ("stance_shank", s.mass, [0.0, s.com], s.inertia),
        ("stance_thigh", t.mass, [0.0, t.com], t.inertia),
        ("trunk", tr.mass, [0.0, tr.com], tr.inertia),
        ("swing_thigh", t.mass, [0.0, t.com - t.length], t.inertia),
        ("swing_shank", s.mass, [0.0, s.com - s.length], s.inertia),
        ("swing_foot", f.mass, [f.com_x, f.com_y], f.inertia),
    ]
}

/// The export's joint signs are the controller's (the anatomical angle s_k q_k of `[limits]`).
#[test]
fn the_export_uses_the_controllers_joint_signs() {
    assert_eq!(
        biped_export::ANATOMICAL_SIGN,
        controller::JointLimits::ANATOMICAL_SIGN
    );
}

/// An unknown model or a bad friction coefficient is refused with the flag and the value, and
/// nothing is written.
#[test]
fn export_refuses_bad_flags() {
    let dir = folder("flags");
    let out = dir.join("x.urdf");
    for (args, expect) in [
        (
            vec!["--model", "nope", "--format", "urdf"],
            vec!["--model", "nope", "paper"],
        ),
        (
            vec!["--model", "paper", "--format", "mjcf", "--friction=-2"],
            vec!["--friction", "-2"],
        ),
    ] {
        let run = Command::new(env!("CARGO_BIN_EXE_biped"))
            .arg("export")
            .args(&args)
            .arg("--out")
            .arg(&out)
            .output()
            .unwrap();
        let stderr = String::from_utf8_lossy(&run.stderr);
        assert!(!run.status.success(), "{args:?}");
        for e in expect {
            assert!(stderr.contains(e), "{stderr} should name {e}");
        }
        assert!(!out.exists());
    }
}
