//! Independent numeric reference of the biped's geometry, written plainly from the conventions
//! (no generated code): used as an oracle by the tests.
#![allow(dead_code)]

use controller::{BipedModel, DOF, FLOATING_DOF, ModelParameters};

/// Unit vector of a segment at absolute angle `a`: from its lower to its upper joint at a = 0.
fn e(a: f64) -> [f64; 2] {
    [-a.sin(), a.cos()]
}

/// Per body: (mass, inertia, centre of mass [x, y], absolute angle or None) at joint angles q.
pub fn bodies(p: &ModelParameters, q: &[f64; DOF]) -> Vec<(f64, f64, [f64; 2], Option<f64>)> {
    let mut th = [0.0; DOF];
    let mut s = 0.0;
    for k in 0..DOF {
        s += q[k];
        th[k] = s;
    }
    let add = |a: [f64; 2], b: [f64; 2], k: f64| [a[0] + k * b[0], a[1] + k * b[1]];
    let (sh, tg, tr, ft) = (p.shank, p.thigh, p.trunk, p.foot);
    let knee = add([0.0, 0.0], e(th[0]), sh.length);
    let hip = add(knee, e(th[1]), tg.length);
    let knee2 = add(hip, e(th[3]), -tg.length);
    let ankle2 = add(knee2, e(th[4]), -sh.length);
    let (c6, s6) = (th[5].cos(), th[5].sin());
    let foot2 = [
        ankle2[0] + ft.com_x * c6 - ft.com_y * s6,
        ankle2[1] + ft.com_x * s6 + ft.com_y * c6,
    ];
    vec![
        (ft.mass, ft.inertia, [ft.com_x, ft.com_y], None),
        (
            sh.mass,
            sh.inertia,
            add([0.0, 0.0], e(th[0]), sh.com),
            Some(th[0]),
        ),
        (
            tg.mass,
            tg.inertia,
            add(knee, e(th[1]), tg.com),
            Some(th[1]),
        ),
        (tr.mass, tr.inertia, add(hip, e(th[2]), tr.com), Some(th[2])),
        (
            tg.mass,
            tg.inertia,
            add(hip, e(th[3]), -(tg.length - tg.com)),
            Some(th[3]),
        ),
        (
            sh.mass,
            sh.inertia,
            add(knee2, e(th[4]), -(sh.length - sh.com)),
            Some(th[4]),
        ),
        (ft.mass, ft.inertia, foot2, Some(th[5])),
    ]
}

/// Task coordinates: hip x, y, trunk angle, swing ankle x, y, swing foot angle.
pub fn task(p: &ModelParameters, q: &[f64; DOF]) -> [f64; DOF] {
    let th: Vec<f64> = (0..DOF).map(|k| q[..=k].iter().sum()).collect();
    let hip = [
        -p.shank.length * th[0].sin() - p.thigh.length * th[1].sin(),
        p.shank.length * th[0].cos() + p.thigh.length * th[1].cos(),
    ];
    let ankle = [
        hip[0] + p.thigh.length * th[3].sin() + p.shank.length * th[4].sin(),
        hip[1] - p.thigh.length * th[3].cos() - p.shank.length * th[4].cos(),
    ];
    [hip[0], hip[1], th[2], ankle[0], ankle[1], th[5]]
}

/// Kinetic energy by finite differences of positions in time (central, step h), body by body.
pub fn kinetic(p: &ModelParameters, q: &[f64; DOF], w: &[f64; DOF]) -> f64 {
    let h = 1e-6;
    let qp: [f64; DOF] = std::array::from_fn(|i| q[i] + h * w[i]);
    let qm: [f64; DOF] = std::array::from_fn(|i| q[i] - h * w[i]);
    let (bp, bm) = (bodies(p, &qp), bodies(p, &qm));
    let mut ke = 0.0;
    for (a, b) in bp.iter().zip(&bm) {
        let v = [(a.2[0] - b.2[0]) / (2.0 * h), (a.2[1] - b.2[1]) / (2.0 * h)];
        ke += 0.5 * a.0 * (v[0] * v[0] + v[1] * v[1]);
        if let (Some(x), Some(y)) = (a.3, b.3) {
            let r = (x - y) / (2.0 * h);
            ke += 0.5 * a.1 * r * r;
        }
    }
    ke
}

/// Potential energy Σ m g y, body by body.
pub fn potential(p: &ModelParameters, q: &[f64; DOF]) -> f64 {
    bodies(p, q).iter().map(|b| b.0 * p.gravity * b.2[1]).sum()
}

/// The floating coordinates (x_O, y_O, θ0, θ1..θ6) → per body (mass, inertia, centre of mass
/// in the floor frame, absolute angle), from the fixed-stance reference geometry shifted by O
/// and with the stance foot turned by θ0.
pub fn floating_bodies(
    p: &ModelParameters,
    x: &[f64; FLOATING_DOF],
) -> Vec<(f64, f64, [f64; 2], f64)> {
    let theta: [f64; DOF] = core::array::from_fn(|k| x[3 + k]);
    let mut out: Vec<_> = bodies(p, &controller::relative(&theta))
        .into_iter()
        .map(|(m, i, c, a)| (m, i, [x[0] + c[0], x[1] + c[1]], a.unwrap_or(x[2])))
        .collect();
    let (s0, c0) = x[2].sin_cos();
    let (fx, fy) = (p.foot.com_x, p.foot.com_y);
    out[0].2 = [x[0] + c0 * fx - s0 * fy, x[1] + s0 * fx + c0 * fy];
    out
}

/// Per body: velocity of the centre of mass and angular rate, by central differences along u.
pub fn velocities(
    p: &ModelParameters,
    x: &[f64; FLOATING_DOF],
    u: &[f64; FLOATING_DOF],
) -> Vec<([f64; 2], f64)> {
    let h = 1e-6;
    let a = floating_bodies(p, &core::array::from_fn(|i| x[i] + h * u[i]));
    let b = floating_bodies(p, &core::array::from_fn(|i| x[i] - h * u[i]));
    a.iter()
        .zip(&b)
        .map(|(a, b)| {
            (
                [(a.2[0] - b.2[0]) / (2.0 * h), (a.2[1] - b.2[1]) / (2.0 * h)],
                (a.3 - b.3) / (2.0 * h),
            )
        })
        .collect()
}

/// A deterministic pseudo-random generator (xorshift), for reproducible random states.
pub struct Rng(pub u64);

impl Rng {
    /// Uniform in [lo, hi).
    pub fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        lo + (hi - lo) * ((self.0 >> 11) as f64 / (1u64 << 53) as f64)
    }

    /// Six values uniform in [lo, hi).
    pub fn six(&mut self, lo: f64, hi: f64) -> [f64; DOF] {
        std::array::from_fn(|_| self.uniform(lo, hi))
    }
}

/// Both generated models.
pub fn models() -> Vec<&'static dyn BipedModel> {
    controller::models::ALL.to_vec()
}

/// Both generated models with mass errors on every body kind (simulation::PerturbedModel):
/// the simulated robots of `[plant_error]`.
pub fn perturbed_models() -> Vec<&'static dyn BipedModel> {
    use simulation::{BodyFactors, MassError, PerturbedModel};
    let f = |mass, inertia| BodyFactors { mass, inertia };
    let errors = [
        MassError {
            foot: f(1.5, 1.0),
            shank: f(0.9, 1.1),
            thigh: f(0.8, 0.7),
            trunk: f(1.2, 1.3),
        },
        MassError {
            trunk: f(0.8, 0.8),
            ..MassError::default()
        },
    ];
    models()
        .into_iter()
        .zip(errors)
        .map(|(m, e)| PerturbedModel::get(m, &e).unwrap() as &'static dyn BipedModel)
        .collect()
}

/// The generated models and the perturbed ones.
pub fn all_models() -> Vec<&'static dyn BipedModel> {
    let mut all = models();
    all.extend(perturbed_models());
    all
}

/// Runs the `biped` command of this build with `args`: (success, stdout, stderr).
pub fn biped(args: &[&str]) -> (bool, String, String) {
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_biped"))
        .args(args)
        .output()
        .expect("run biped");
    (
        out.status.success(),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// The text of scenarios/paper.toml with its phases replaced by one walking phase of `step` m
/// at `speed` m/s from t = 0 and a stop from `walk` s, the run lasting `walk + stop` s.
pub fn one_phase_text(step: f64, speed: f64, walk: f64, stop: f64) -> String {
    let text = simulation::PAPER;
    let phases = text.find("[[phase]]").unwrap();
    let rest = text.find("\n[constraints]").unwrap() + 1;
    format!(
        "{}[[phase]]\nstart = 0.0\nstep = {step}\nspeed = {speed}\npelvis_height = 0.9\n\
         swing_height = 0.02\n\n[[phase]]\nstart = {walk}\nstep = 0.0\nspeed = 0.0\n\
         pelvis_height = 0.9\nswing_height = 0.0\n\n{}",
        &text[..phases],
        &text[rest..]
    )
    .replace("duration = 13.0", &format!("duration = {}", walk + stop))
}

/// The run's end is at rest in the paper's sense (sec. 6): the plant's ZMP (on the contact
/// plant the centre of pressure of the floor forces) under the centre of mass and ω = 0.
pub fn at_rest(rec: &[simulation::Record], what: &str) {
    let last = rec.last().expect("records");
    let rate = last.w.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    assert!(
        (last.zmp_x - last.cm[0]).abs() < 1e-6 && rate < 1e-5,
        "{what}: at {} s ZMP − CM {} m, max |ω| {rate} rad/s",
        last.t,
        last.zmp_x - last.cm[0]
    );
}

/// [`one_phase_text`] with its text edited by (find, replace) pairs, parsed.
pub fn one_phase(
    step: f64,
    speed: f64,
    walk: f64,
    stop: f64,
    edits: &[(&str, &str)],
) -> simulation::Scenario {
    let mut text = one_phase_text(step, speed, walk, stop);
    for (find, replace) in edits {
        assert!(text.contains(find), "{find:?}");
        text = text.replacen(find, replace, 1);
    }
    simulation::Scenario::from_toml(&text, std::path::Path::new("one_phase.toml")).unwrap()
}

/// The run (its outcome, touch-downs, …) and every tick's record.
pub fn recorded(s: &simulation::Scenario) -> (simulation::Run, Vec<simulation::Record>) {
    let mut rec = simulation::Recorded::all();
    let run = simulation::simulate(s, &mut rec);
    (run, rec.records)
}

/// The run's outcome and every tick's record.
pub fn run(s: &simulation::Scenario) -> (simulation::Outcome, Vec<simulation::Record>) {
    let (run, records) = recorded(s);
    (run.outcome, records)
}

/// The scenario file `file` (relative to the crate) with one `[[push]]` entry of the fields
/// `push` (TOML lines) appended.
pub fn with_push(
    file: &str,
    push: &str,
) -> Result<simulation::Scenario, simulation::ScenarioError> {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(file);
    let text = std::fs::read_to_string(&path).unwrap();
    simulation::Scenario::from_toml(&format!("{text}\n[[push]]\n{push}\n"), &path)
}

/// Every tick judged on the plant: both knees in front of their ankle–hip lines, the floor
/// pushing from tick to tick (F_y > 0), the plant's ZMP inside the footprint between ticks.
pub fn physical(rec: &[simulation::Record]) {
    for r in rec {
        assert!(r.knee_offset.iter().all(|k| *k > 0.0), "t = {}: knees", r.t);
        assert!(r.fy_min > 0.0, "t = {}: F_y {}", r.t, r.fy_min);
        let [lo, hi] = r.zmp_range;
        assert!(lo >= -0.05 && hi <= 0.2, "t = {}: ZMP [{lo}, {hi}]", r.t);
    }
}

/// The CM (x, y) of the paper model's pose with the task coordinates `position`, m: the
/// bodies' centres of mass from the test's own geometry ([`bodies`]), not the generated centre
/// of mass; `None` when a leg cannot reach.
pub fn pose_cm(position: &[f64; DOF]) -> Option<[f64; 2]> {
    use controller::models::paper::Paper;
    let q = controller::task_pose(&Paper, position)?;
    let bodies = bodies(Paper.parameters(), &q);
    let mass: f64 = bodies.iter().map(|b| b.0).sum();
    let moment = |i: usize| bodies.iter().map(|b| b.0 * b.2[i]).sum::<f64>() / mass;
    Some([moment(0), moment(1)])
}

/// paper.toml with its line `field = default ` set to each of `values` is refused, the error
/// naming the field and the file.
pub fn refused(field: &str, default: &str, values: &[&str]) {
    let line = format!("{field} = {default} ");
    assert!(
        simulation::PAPER.contains(&line),
        "{line:?} not in paper.toml"
    );
    for value in values {
        let text = simulation::PAPER.replacen(&line, &format!("{field} = {value} "), 1);
        let e = simulation::Scenario::from_toml(&text, std::path::Path::new("bad.toml"))
            .expect_err(value)
            .to_string();
        assert!(e.contains(field) && e.contains("bad.toml"), "{value}: {e}");
    }
}

/// paper.toml with each `(field, value)` written over its line `field = …` (the first one),
/// parsed as `file`; a field paper.toml does not have fails the test.
pub fn paper_with(fields: &[(&str, f64)], file: &str) -> simulation::Scenario {
    let fields: Vec<(&str, String)> = fields.iter().map(|(f, v)| (*f, v.to_string())).collect();
    let fields: Vec<(&str, &str)> = fields.iter().map(|(f, v)| (*f, v.as_str())).collect();
    paper_set(&fields, file)
}

/// `text` (paper.toml with a setting that reads the soles' force sensors) with the sensors
/// off is refused, the error naming `field`, `foot_force` and the file.
pub fn refused_without_foot_force(text: &str, field: &str) {
    let text = text.replacen("foot_force = true ", "foot_force = false ", 1);
    assert!(text.contains("foot_force = false "), "no foot_force line");
    let e = simulation::Scenario::from_toml(&text, std::path::Path::new("nosensor.toml"))
        .unwrap_err()
        .to_string();
    assert!(
        e.contains(field) && e.contains("foot_force") && e.contains("nosensor.toml"),
        "{e}"
    );
}

/// [`paper_with`] for values written as TOML text (`"false"`, `"\"joint\""`).
pub fn paper_set(fields: &[(&str, &str)], file: &str) -> simulation::Scenario {
    let mut text = simulation::PAPER.to_string();
    for (field, value) in fields {
        let start = text
            .find(&format!("\n{field} = "))
            .unwrap_or_else(|| panic!("{field} not in paper.toml"))
            + 1;
        let value_start = start + field.len() + 3;
        let end = value_start
            + text[value_start..]
                .find(' ')
                .expect("a comment after the value");
        text.replace_range(value_start..end, value);
    }
    simulation::Scenario::from_toml(&text, std::path::Path::new(file)).unwrap()
}
