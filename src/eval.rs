//! `biped eval`: the generated model terms at one state, as JSON, to compare with other tools.

use std::path::PathBuf;

use clap::Args;
use controller::{DOF, Trig, inverse_dynamics};
use serde::Deserialize;
use serde_json::json;

use crate::error::CliError;

/// Arguments of `biped eval`.
#[derive(Args, Debug)]
pub struct EvalArgs {
    /// The model's name (a file of models/: paper, heavy, ...).
    #[arg(long)]
    model: String,
    /// A JSON file with "q", "w" (six numbers each) and optionally "dw".
    #[arg(long, conflicts_with_all = ["q", "w", "dw"])]
    state: Option<PathBuf>,
    /// Joint angles q1..q6, rad (comma-separated).
    #[arg(long, value_delimiter = ',', allow_hyphen_values = true)]
    q: Option<Vec<f64>>,
    /// Joint rates ω1..ω6, rad/s (comma-separated).
    #[arg(long, value_delimiter = ',', allow_hyphen_values = true)]
    w: Option<Vec<f64>>,
    /// Joint accelerations ω̇1..ω̇6, rad/s² (comma-separated): adds x_zmp and the torques.
    #[arg(long, value_delimiter = ',', allow_hyphen_values = true)]
    dw: Option<Vec<f64>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct StateFile {
    q: [f64; DOF],
    w: [f64; DOF],
    dw: Option<[f64; DOF]>,
}

/// Six finite values of `flag`.
fn six(flag: &'static str, v: &[f64]) -> Result<[f64; DOF], CliError> {
    let value = || {
        v.iter()
            .map(|x| x.to_string())
            .collect::<Vec<_>>()
            .join(",")
    };
    let a: [f64; DOF] = v.try_into().map_err(|_| CliError::Flag {
        flag,
        value: value(),
        reason: format!("needs 6 values, got {}", v.len()),
    })?;
    match a.iter().position(|x| !x.is_finite()) {
        Some(i) => Err(CliError::Flag {
            flag,
            value: value(),
            reason: format!("value {} ({}) is not finite", i + 1, a[i]),
        }),
        None => Ok(a),
    }
}

/// Runs `biped eval`.
pub fn run(args: &EvalArgs) -> Result<(), CliError> {
    let model = controller::models::by_name(&args.model).ok_or_else(|| CliError::Flag {
        flag: "--model",
        value: format!("{:?}", args.model),
        reason: format!(
            "no such model; the generated models are: {}",
            controller::models::names().collect::<Vec<_>>().join(", ")
        ),
    })?;
    let (q, w, dw) = match &args.state {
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
                .as_deref()
                .ok_or(CliError::Usage("give --state FILE or --q and --w"))?;
            let w = args
                .w
                .as_deref()
                .ok_or(CliError::Usage("give --w together with --q"))?;
            let dw = args.dw.as_deref().map(|d| six("--dw", d)).transpose()?;
            (six("--q", q)?, six("--w", w)?, dw)
        }
    };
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
    let text = serde_json::to_string_pretty(&out).map_err(|e| CliError::Write {
        path: "<stdout>".into(),
        message: e.to_string(),
    })?;
    crate::say(&(text + "\n"));
    Ok(())
}
