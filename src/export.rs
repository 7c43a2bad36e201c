//! `biped export`: a generated model as URDF or MJCF (the `biped-export` crate), so the same
//! robot can be loaded in Pinocchio, ROS tools or MuJoCo; for a model file that is not compiled
//! in, `biped-codegen --export`.

use std::path::PathBuf;

use biped_export::{Base, Format, JointLimit, Parameters, Robot, Segment};
use clap::{Args, ValueEnum};
use controller::ModelParameters;

use crate::error::CliError;

/// Output formats.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum FormatArg {
    /// URDF (ROS, Pinocchio).
    Urdf,
    /// MJCF (MuJoCo).
    Mjcf,
}

/// How the robot is attached to the world.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum BaseArg {
    /// The stance foot fixed: the fixed-stance model (q1..q6).
    Fixed,
    /// The stance foot free in the sagittal plane: x_O, y_O, θ0, then q1..q6.
    Floating,
}

/// Arguments of `biped export`.
#[derive(Args, Debug)]
pub struct ExportArgs {
    /// The generated model's name (as in models/NAME.toml).
    #[arg(long)]
    model: String,
    /// urdf or mjcf.
    #[arg(long, value_enum)]
    format: FormatArg,
    /// fixed (default for URDF) or floating (default for MJCF).
    #[arg(long, value_enum)]
    base: Option<BaseArg>,
    /// The foot–floor friction coefficient μ written for the contacts.
    #[arg(long, default_value_t = 0.6)]
    friction: f64,
    /// The file to write.
    #[arg(long)]
    out: PathBuf,
}

/// The export's description of generated model parameters `p`.
pub fn parameters(p: &ModelParameters) -> Parameters {
    let segment = |s: &controller::SegmentParameters| Segment {
        mass: s.mass,
        length: s.length,
        com: s.com,
        inertia: s.inertia,
    };
    let limit = |l: &controller::JointLimit| JointLimit {
        angle: l.angle,
        torque: l.torque,
    };
    let l = &p.limits;
    Parameters {
        name: p.name.into(),
        gravity: p.gravity,
        shank: segment(&p.shank),
        thigh: segment(&p.thigh),
        trunk: segment(&p.trunk),
        foot: biped_export::Foot {
            mass: p.foot.mass,
            com_x: p.foot.com_x,
            com_y: p.foot.com_y,
            inertia: p.foot.inertia,
        },
        footprint: [p.footprint_min, p.footprint_max],
        limits: [limit(&l.ankle), limit(&l.knee), limit(&l.hip)],
    }
}

/// Runs `biped export`.
pub fn run(args: &ExportArgs) -> Result<(), CliError> {
    let model = crate::model_named(&args.model)?;
    if !(args.friction.is_finite() && (0.0..=10.0).contains(&args.friction)) {
        return Err(CliError::Flag {
            flag: "--friction",
            value: args.friction.to_string(),
            reason: "must be a friction coefficient between 0 and 10".into(),
        });
    }
    let format = match args.format {
        FormatArg::Urdf => Format::Urdf,
        FormatArg::Mjcf => Format::Mjcf,
    };
    let base = match (args.base, format) {
        (Some(BaseArg::Fixed), _) | (None, Format::Urdf) => Base::Fixed,
        (Some(BaseArg::Floating), _) | (None, Format::Mjcf) => Base::Floating,
    };
    let robot = Robot::new(&parameters(model.parameters()), args.friction);
    let text = biped_export::document(&robot, format, base);
    std::fs::write(&args.out, text).map_err(|e| CliError::Write {
        path: args.out.clone(),
        message: e.to_string(),
    })?;
    crate::say(&format!("wrote {}\n", args.out.display()));
    Ok(())
}
