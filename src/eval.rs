//! `biped eval`: the generated model terms at one state, as JSON, to compare with other tools.

use std::path::PathBuf;

use clap::{Args, ValueEnum};
use controller::{BipedModel, DOF, FLOATING_DOF, Trig, inverse_dynamics};
use serde::Deserialize;
use serde_json::json;

use crate::error::CliError;

/// Arguments of `biped eval`.
#[derive(Args, Debug)]
pub struct EvalArgs {
    /// The model's name (a file of models/: paper, heavy, ...).
    #[arg(long)]
    model: String,
    /// Which equations: `fixed` (the stance foot welded, joint angles q1..q6) or `floating`
    /// (the free biped: q = x_O, y_O, θ0, θ1..θ6 — stance ankle position in m, stance foot and
    /// body absolute angles in rad — and w their rates).
    #[arg(long, value_enum, default_value_t = Base::Fixed)]
    base: Base,
    /// A JSON file with "q", "w" (six numbers each; nine with --base floating) and optionally
    /// "dw".
    #[arg(long, conflicts_with_all = ["q", "w", "dw"])]
    state: Option<PathBuf>,
    /// Joint angles q1..q6, rad (comma-separated; with --base floating the nine coordinates).
    #[arg(long, value_delimiter = ',', allow_hyphen_values = true)]
    q: Option<Vec<f64>>,
    /// Joint rates ω1..ω6, rad/s (comma-separated; with --base floating the nine rates).
    #[arg(long, value_delimiter = ',', allow_hyphen_values = true)]
    w: Option<Vec<f64>>,
    /// Joint accelerations ω̇1..ω̇6, rad/s² (comma-separated): adds x_zmp and the torques
    /// (with --base floating: the nine accelerations u̇; adds the generalized forces
    /// Q = M u̇ − f).
    #[arg(long, value_delimiter = ',', allow_hyphen_values = true)]
    dw: Option<Vec<f64>>,
}

/// The equations `biped eval` prints.
#[derive(ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
enum Base {
    /// The stance foot welded to the floor (the paper's model, eq. 1).
    Fixed,
    /// The free biped (floating base rooted at the stance ankle).
    Floating,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct StateFile {
    q: Vec<f64>,
    w: Vec<f64>,
    dw: Option<Vec<f64>>,
}

/// `N` finite values (the error's flag is filled in by the caller).
fn values<const N: usize>(v: &[f64]) -> Result<[f64; N], CliError> {
    let value = || {
        v.iter()
            .map(|x| x.to_string())
            .collect::<Vec<_>>()
            .join(",")
    };
    let a: [f64; N] = v.try_into().map_err(|_| CliError::Flag {
        flag: "",
        value: value(),
        reason: format!("needs {N} values, got {}", v.len()),
    })?;
    match a.iter().position(|x| !x.is_finite()) {
        Some(i) => Err(CliError::Flag {
            flag: "",
            value: value(),
            reason: format!("value {} ({}) is not finite", i + 1, a[i]),
        }),
        None => Ok(a),
    }
}

/// Runs `biped eval`.
pub fn run(args: &EvalArgs) -> Result<(), CliError> {
    let model = crate::model_named(&args.model)?;
    let (q, w, dw): (Vec<f64>, Vec<f64>, Option<Vec<f64>>) = match &args.state {
        Some(path) => {
            let text = std::fs::read_to_string(path).map_err(|source| CliError::Read {
                path: path.clone(),
                source,
            })?;
            // JSON has no NaN or infinity: every number read is finite
            let s: StateFile = serde_json::from_str(&text).map_err(|e| CliError::StateFile {
                path: path.clone(),
                message: e.to_string(),
            })?;
            (s.q, s.w, s.dw)
        }
        None => {
            let q = args
                .q
                .clone()
                .ok_or(CliError::Usage("give --state FILE or --q and --w"))?;
            let w = args
                .w
                .clone()
                .ok_or(CliError::Usage("give --w together with --q"))?;
            (q, w, args.dw.clone())
        }
    };
    // a wrong count or a non-finite value names the flag, or the state file and its field
    let named = |field: &'static str, flag: &'static str| {
        let path = args.state.clone();
        move |e: CliError| match (path, e) {
            (Some(path), CliError::Flag { value, reason, .. }) => CliError::StateFile {
                path,
                message: format!("field \"{field}\" = [{value}]: {reason}"),
            },
            (_, CliError::Flag { value, reason, .. }) => CliError::Flag {
                flag,
                value,
                reason,
            },
            (_, e) => e,
        }
    };
    if args.base == Base::Floating {
        let du = dw
            .as_deref()
            .map(|d| values(d).map_err(named("dw", "--dw")));
        let x = values(&q).map_err(named("q", "--q"))?;
        let u = values(&w).map_err(named("w", "--w"))?;
        return floating(model, &x, &u, du.transpose()?);
    }
    let dw = dw
        .as_deref()
        .map(|d| values(d).map_err(named("dw", "--dw")));
    let dw = dw.transpose()?;
    let q: [f64; DOF] = values(&q).map_err(named("q", "--q"))?;
    let w: [f64; DOF] = values(&w).map_err(named("w", "--w"))?;
    let trig = Trig::new(&q);
    let t = model.tick_terms(&trig, &w);
    let z = model.zmp_coefficients(&trig, &w);
    let com = model.centre_of_mass(&trig, &w);
    let mut out = json!({
        "model": model.parameters().name,
        "q": q, "w": w,
        "task_coordinates": t.task,
        "jacobian": t.jacobian,
        "task_bias": t.task_bias,
        "mass_matrix": t.mass,
        "forces": t.forces,
        "zmp_coefficients": {
            "moment": z.moment, "moment0": z.moment0,
            "vertical": z.vertical, "vertical0": z.vertical0,
            "horizontal": z.horizontal, "horizontal0": z.horizontal0,
        },
        "centre_of_mass": { "position": com.position, "velocity": com.velocity },
        "energy": { "kinetic": model.energy(&trig, &w).kinetic, "potential": model.energy(&trig, &w).potential },
    });
    if let Some(dw) = dw {
        out["dw"] = json!(dw);
        out["zmp_x"] = json!(z.zmp_at(&dw));
        out["vertical_reaction"] = json!(z.vertical_at(&dw));
        out["torques"] = json!(inverse_dynamics(&t.mass, &t.forces, &dw));
    }
    print(&out)
}

/// Prints `out` as pretty JSON on standard output.
fn print(out: &serde_json::Value) -> Result<(), CliError> {
    let text = serde_json::to_string_pretty(out).map_err(|e| CliError::Write {
        path: "<stdout>".into(),
        message: e.to_string(),
    })?;
    crate::say(&(text + "\n"));
    Ok(())
}

/// `biped eval --base floating`: M and f of the free biped at coordinates `x` and rates `u`
/// (and Q = M u̇ − f for accelerations `du`).
fn floating(
    model: &dyn BipedModel,
    x: &[f64; FLOATING_DOF],
    u: &[f64; FLOATING_DOF],
    du: Option<[f64; FLOATING_DOF]>,
) -> Result<(), CliError> {
    let angle: [f64; DOF] = core::array::from_fn(|k| x[3 + k]);
    let (sin, cos) = controller::sin_cos_n(&angle);
    let trig = Trig { sin, cos, angle };
    let (s0, c0) = controller::sin_cos(x[2]);
    let rates: [f64; 7] = core::array::from_fn(|k| u[2 + k]);
    let m = model.floating_mass_matrix(&trig, &[s0, c0]);
    let f = model.floating_forces(&trig, &[s0, c0], &rates);
    let mut out = json!({
        "model": model.parameters().name,
        "base": "floating",
        "coordinates": ["x_O", "y_O", "theta0", "theta1", "theta2", "theta3", "theta4", "theta5", "theta6"],
        "q": x, "w": u,
        "mass_matrix": m,
        "forces": f,
    });
    if let Some(du) = du {
        let q: Vec<f64> = (0..FLOATING_DOF)
            .map(|i| (0..FLOATING_DOF).map(|k| m[i][k] * du[k]).sum::<f64>() - f[i])
            .collect();
        out["dw"] = json!(du);
        out["generalized_forces"] = json!(q);
    }
    print(&out)
}
