//! The model description: the body parameters of the planar 7-body biped, read from a TOML file.
//!
//! A model file names the model and gives, for each segment kind (shank, thigh, trunk, foot),
//! its mass and geometry, plus the footprint and gravity. Both legs share the shank, thigh and
//! foot parameters. Units are SI: kg, m, kg m², m/s². Every number is checked here, so that a bad
//! file ends in a message naming the file, the field and the value, never in an error deep inside
//! Symbolica or in generated code.

use std::path::{Path, PathBuf};

use serde::Deserialize;

use crate::error::ModelError;

/// A straight segment of the chain: shank, thigh or trunk, as written in the model file.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
struct SegmentFile {
    mass: f64,
    length: f64,
    radius: Option<f64>,
    com: Option<f64>,
    inertia: Option<f64>,
}

/// The foot, as written in the model file.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
struct FootFile {
    mass: f64,
    com_x: f64,
    com_y: f64,
    inertia: f64,
}

/// The footprint, as written in the model file.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
struct FootprintFile {
    x_min: f64,
    x_max: f64,
}

/// The joint limits, as written in the model file.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
struct LimitsFile {
    ankle: [f64; 2],
    knee: [f64; 2],
    hip: [f64; 2],
    ankle_torque: f64,
    knee_torque: f64,
    hip_torque: f64,
}

/// The whole model file.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
struct ModelFile {
    name: String,
    gravity: f64,
    shank: SegmentFile,
    thigh: SegmentFile,
    trunk: SegmentFile,
    foot: FootFile,
    footprint: FootprintFile,
    limits: LimitsFile,
}

/// A straight segment (shank, thigh or trunk) with all derived quantities filled in.
///
/// The segment runs from its proximal joint (the ankle for a shank, the knee for a thigh, the
/// hip for the trunk) along its axis; `com` is measured from that joint along the axis.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Segment {
    /// Mass, kg.
    pub mass: f64,
    /// Joint-to-joint length (for the trunk: hip to top), m.
    pub length: f64,
    /// Distance of the centre of mass from the proximal joint along the axis, m.
    pub com: f64,
    /// Moment of inertia about the centre of mass, about the axis normal to the sagittal plane, kg m².
    pub inertia: f64,
}

/// The foot: a rigid body hinged at the ankle; its sole lies on the floor when it is level.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Foot {
    /// Mass, kg.
    pub mass: f64,
    /// Centre of mass in the foot frame (x forward, y up when level), from the ankle, m.
    pub com_x: f64,
    /// See `com_x`, m.
    pub com_y: f64,
    /// Moment of inertia about the centre of mass, kg m².
    pub inertia: f64,
}

/// The limits of one joint kind (both legs), in anatomical angles (see [`Limits`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JointLimit {
    /// Smallest and largest angle, rad.
    pub angle: [f64; 2],
    /// Largest |torque|, N m.
    pub torque: f64,
}

/// The joint limits of both legs. Angles are anatomical, the same for either leg: ankle
/// dorsiflexion (foot angle minus shank angle; + toes up), knee flexion (thigh angle minus shank
/// angle; 0 straight, + the knee in front of the ankle–hip line), hip flexion (thigh angle minus
/// trunk angle, the thigh taken from hip to knee; + the thigh forward).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Limits {
    /// Ankle dorsiflexion.
    pub ankle: JointLimit,
    /// Knee flexion.
    pub knee: JointLimit,
    /// Hip flexion.
    pub hip: JointLimit,
}

/// The validated biped model: everything the derivation needs.
#[derive(Debug, Clone, PartialEq)]
pub struct Model {
    /// The model's name: a lowercase Rust identifier, used for the generated module and type.
    pub name: String,
    /// Gravitational acceleration, m/s², acting along -y.
    pub gravity: f64,
    /// Lower leg, ankle to knee (both legs).
    pub shank: Segment,
    /// Upper leg, knee to hip (both legs).
    pub thigh: Segment,
    /// Trunk, hip (bottom) to top.
    pub trunk: Segment,
    /// Foot (both feet).
    pub foot: Foot,
    /// Rear edge of the footprint, x in the foot frame, m (the paper's x_min, eq. 6).
    pub footprint_min: f64,
    /// Front edge of the footprint, x in the foot frame, m (the paper's x_max, eq. 6).
    pub footprint_max: f64,
    /// Joint angle and torque limits.
    pub limits: Limits,
    /// The file this model was read from (for messages), if any.
    pub source: Option<PathBuf>,
    /// SHA-256 of the file's bytes, lowercase hex (empty when built in memory).
    pub source_hash: String,
}

impl Model {
    /// Reads and validates a model file.
    pub fn from_path(path: &Path) -> Result<Model, ModelError> {
        let text = std::fs::read_to_string(path).map_err(|e| ModelError::Read {
            file: path.to_path_buf(),
            message: e.to_string(),
        })?;
        Model::from_toml(&text, Some(path))
    }

    /// Parses and validates a model from TOML text; `path` is used only in messages.
    pub fn from_toml(text: &str, path: Option<&Path>) -> Result<Model, ModelError> {
        let file = path
            .map(Path::to_path_buf)
            .unwrap_or_else(|| PathBuf::from("<model>"));
        let raw: ModelFile = toml::from_str(text).map_err(|e| ModelError::Syntax {
            file: file.clone(),
            message: e.to_string().trim_end().to_string(), // toml names line and column
        })?;
        let check = Checker { file: &file };
        if !is_identifier(&raw.name) {
            return Err(ModelError::Invalid {
                file,
                field: "name".into(),
                value: format!("{:?}", raw.name),
                reason:
                    "must be a lowercase Rust identifier (a-z, 0-9, _; not starting with a digit)"
                        .into(),
            });
        }
        check.positive("gravity", raw.gravity)?;
        let shank = check.segment("shank", &raw.shank)?;
        let thigh = check.segment("thigh", &raw.thigh)?;
        let trunk = check.segment("trunk", &raw.trunk)?;
        check.positive("foot.mass", raw.foot.mass)?;
        check.positive("foot.inertia", raw.foot.inertia)?;
        check.finite("foot.com_x", raw.foot.com_x)?;
        check.finite("foot.com_y", raw.foot.com_y)?;
        check.finite("footprint.x_min", raw.footprint.x_min)?;
        check.finite("footprint.x_max", raw.footprint.x_max)?;
        if raw.footprint.x_min >= raw.footprint.x_max {
            return Err(ModelError::Invalid {
                file,
                field: "footprint".into(),
                value: format!(
                    "x_min = {}, x_max = {}",
                    raw.footprint.x_min, raw.footprint.x_max
                ),
                reason: "x_min must be smaller than x_max (the rear edge behind the front edge)"
                    .into(),
            });
        }
        if raw.footprint.x_min > 0.0 || raw.footprint.x_max < 0.0 {
            return Err(ModelError::Invalid {
                file,
                field: "footprint".into(),
                value: format!(
                    "x_min = {}, x_max = {}",
                    raw.footprint.x_min, raw.footprint.x_max
                ),
                reason: "the footprint must contain the ankle (x_min <= 0 <= x_max)".into(),
            });
        }
        let limits = check.limits(&raw.limits)?;
        Ok(Model {
            limits,
            name: raw.name,
            gravity: raw.gravity,
            shank,
            thigh,
            trunk,
            foot: Foot {
                mass: raw.foot.mass,
                com_x: raw.foot.com_x,
                com_y: raw.foot.com_y,
                inertia: raw.foot.inertia,
            },
            footprint_min: raw.footprint.x_min,
            footprint_max: raw.footprint.x_max,
            source: path.map(Path::to_path_buf),
            source_hash: biped_codegen_header::sha256_hex(text.as_bytes()),
        })
    }

    /// Total mass of the seven bodies, kg.
    pub fn total_mass(&self) -> f64 {
        2.0 * (self.shank.mass + self.thigh.mass + self.foot.mass) + self.trunk.mass
    }

    /// Length of a straight leg, ankle to hip, m.
    pub fn leg_length(&self) -> f64 {
        self.shank.length + self.thigh.length
    }
}

/// Checks numbers of one model file, naming the file in every error.
struct Checker<'a> {
    file: &'a Path,
}

impl Checker<'_> {
    fn invalid(&self, field: &str, value: f64, reason: &str) -> ModelError {
        ModelError::Invalid {
            file: self.file.to_path_buf(),
            field: field.to_string(),
            // Debug: exponent form (1e300) where Display's decimal would be hundreds of digits
            value: format!("{value:?}"),
            reason: reason.to_string(),
        }
    }

    fn finite(&self, field: &str, value: f64) -> Result<f64, ModelError> {
        if value.is_finite() && value.abs() < 1e6 {
            Ok(value)
        } else {
            Err(self.invalid(
                field,
                value,
                "must be a finite number of magnitude below 1e6",
            ))
        }
    }

    fn positive(&self, field: &str, value: f64) -> Result<f64, ModelError> {
        self.finite(field, value)?;
        if value > 0.0 {
            Ok(value)
        } else {
            Err(self.invalid(field, value, "must be greater than zero"))
        }
    }

    fn limits(&self, raw: &LimitsFile) -> Result<Limits, ModelError> {
        let joint = |name: &str, angle: [f64; 2], torque: f64| -> Result<JointLimit, ModelError> {
            let field = format!("limits.{name}");
            self.finite(&field, angle[0])?;
            self.finite(&field, angle[1])?;
            if angle[0] >= angle[1] || angle[0].abs() > 3.2 || angle[1].abs() > 3.2 {
                return Err(ModelError::Invalid {
                    file: self.file.to_path_buf(),
                    field,
                    value: format!("[{}, {}]", angle[0], angle[1]),
                    reason:
                        "must be [smallest, largest] in rad, smallest < largest, both within ±3.2"
                            .into(),
                });
            }
            let torque = self.positive(&format!("limits.{name}_torque"), torque)?;
            Ok(JointLimit { angle, torque })
        };
        Ok(Limits {
            ankle: joint("ankle", raw.ankle, raw.ankle_torque)?,
            knee: joint("knee", raw.knee, raw.knee_torque)?,
            hip: joint("hip", raw.hip, raw.hip_torque)?,
        })
    }

    fn segment(&self, name: &str, s: &SegmentFile) -> Result<Segment, ModelError> {
        let mass = self.positive(&format!("{name}.mass"), s.mass)?;
        let length = self.positive(&format!("{name}.length"), s.length)?;
        let com = match s.com {
            Some(c) => {
                self.finite(&format!("{name}.com"), c)?;
                if !(0.0..=length).contains(&c) {
                    return Err(self.invalid(
                        &format!("{name}.com"),
                        c,
                        &format!("must lie on the segment, between 0 and its length {length}"),
                    ));
                }
                c
            }
            None => length / 2.0,
        };
        let inertia = match (s.inertia, s.radius) {
            (Some(i), _) => self.positive(&format!("{name}.inertia"), i)?,
            (None, Some(r)) => {
                let r = self.positive(&format!("{name}.radius"), r)?;
                mass * (3.0 * r * r + length * length) / 12.0
            }
            (None, None) => {
                return Err(ModelError::Missing {
                    file: self.file.to_path_buf(),
                    field: format!("{name}.radius"),
                    reason: "give either `radius` (solid uniform cylinder) or `inertia`".into(),
                });
            }
        };
        Ok(Segment {
            mass,
            length,
            com,
            inertia,
        })
    }
}

fn is_identifier(s: &str) -> bool {
    let mut chars = s.chars();
    matches!(chars.next(), Some(c) if c.is_ascii_lowercase() || c == '_')
        && chars.all(|c| c.is_ascii_lowercase() || c.is_ascii_digit() || c == '_')
        && !matches!(
            s,
            "self" | "super" | "crate" | "mod" | "fn" | "type" | "impl"
        )
}
