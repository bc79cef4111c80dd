//! The shaker rig as a lab has it (one post per wheel station): under each plate an actuator with its limits
//! (stroke, velocity, acceleration, force), either `ideal` (the plate moves exactly as
//! commanded, as the thesis' motion-driven joints did) or `servo` (a displacement-
//! controlled servo-hydraulic actuator, [`servo`]), and its load cell.
//!
//! The rig is a model of its own beside the truck's: the stroke, the velocity and the force
//! of each actuator are its plate joint's `<limit>` in the URDF (`lower`/`upper`,
//! `velocity`, `effort`), the moving mass its plate link's; the servo's parameters and the
//! acceleration limit are in the rig file (`models/rig.toml`, named by the truck file's
//! `rig` key); a scene chooses the mode and may override the servo's parameters in its
//! `[rig]` table.

pub mod limits;
pub mod servo;

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

pub use limits::{
    ActuatorLimits, LimitExceeded, LimitMonitor, LimitQuantity, LimitSource, check_command,
};
pub use servo::{LoopTerms, ServoActuator, ServoError, ServoParameters, ServoState};

use crate::vehicle::{BodyRole, JointKind, MAX_PLATES, PerPlate, Plate, Plates, Truck};

/// How the plates move.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Deserialize, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum RigMode {
    /// Exactly as commanded (an infinitely stiff actuator): the thesis' rig.
    #[default]
    Ideal,
    /// As a servo-hydraulic actuator under a position loop makes them.
    Servo,
}

impl RigMode {
    /// The name as written in a scene.
    pub fn as_str(self) -> &'static str {
        match self {
            RigMode::Ideal => "ideal",
            RigMode::Servo => "servo",
        }
    }
}

/// What to do when a limit is exceeded.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Deserialize, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum OnLimit {
    /// Say so (stderr and JSON `warnings[]`) and go on.
    #[default]
    Warn,
    /// Refuse the command before the run, or stop the run.
    Abort,
}

/// A scene's `[rig]` table.
#[derive(Debug, Clone, Default, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RigSpec {
    /// `ideal` (default) or `servo`.
    #[serde(default)]
    pub mode: RigMode,
    /// `warn` (default) or `abort`.
    #[serde(default)]
    pub on_limit: OnLimit,
    /// Another rig file than the truck file's, relative to the scene.
    pub file: Option<PathBuf>,
    /// Servo parameters that replace the rig file's.
    #[serde(default)]
    pub servo: toml::Table,
}

/// A rig file: the servo's parameters and the limits the URDF cannot hold.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RigFile {
    /// What rig it is.
    #[serde(default)]
    pub description: String,
    /// The servo-hydraulic actuators' parameters (all four alike).
    pub servo: ServoParameters,
    /// Limits beyond the URDF's.
    pub limits: RigFileLimits,
    /// The file.
    #[serde(skip)]
    pub path: PathBuf,
}

/// The limits a rig file holds.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RigFileLimits {
    /// Largest plate acceleration the controller allows, m/s^2.
    pub max_acceleration_m_s2: f64,
}

/// Errors of the rig.
#[derive(Debug, thiserror::Error)]
pub enum RigError {
    /// The rig file cannot be read.
    #[error(transparent)]
    Read(#[from] crate::source::SourceError),
    /// Not valid TOML, or a missing or unknown key.
    #[error("{}: {message}", path.display())]
    Syntax {
        /// The file.
        path: PathBuf,
        /// The parser's message, with the line.
        message: String,
    },
    /// A value is out of range.
    #[error("{}: {key}: {problem}", path.display())]
    Invalid {
        /// The file.
        path: PathBuf,
        /// The key.
        key: String,
        /// What is wrong.
        problem: String,
    },
    /// A scene's servo override is wrong.
    #[error("servo.{key}: {problem}")]
    Override {
        /// The parameter.
        key: String,
        /// What is wrong.
        problem: String,
    },
    /// The URDF lacks what the rig needs of a plate.
    #[error("{}: plate '{plate}': {problem}", urdf.display())]
    Plate {
        /// The URDF.
        urdf: PathBuf,
        /// The plate.
        plate: String,
        /// What is missing.
        problem: String,
    },
    /// The truck file names no rig file, and the servo needs one.
    #[error(
        "{}: the servo rig needs the rig file's parameters: name one with the truck file's `rig` key or the scene's [rig] file",
        truck.display()
    )]
    NoRigFile {
        /// The truck file.
        truck: PathBuf,
    },
}

impl RigFile {
    /// Reads and checks a rig file.
    pub fn load(path: &Path) -> Result<Self, RigError> {
        let text = crate::source::read_text(path)?;
        let mut f: RigFile = toml::from_str(&text).map_err(|e| RigError::Syntax {
            path: path.to_path_buf(),
            message: e.to_string(),
        })?;
        f.path = path.to_path_buf();
        f.servo.check().map_err(|e| RigError::Invalid {
            path: path.to_path_buf(),
            key: format!("servo.{}", e.field),
            problem: format!("{} {}", e.value, e.problem),
        })?;
        let a = f.limits.max_acceleration_m_s2;
        if !(a.is_finite() && a > 0.0) {
            return Err(RigError::Invalid {
                path: path.to_path_buf(),
                key: "limits.max_acceleration_m_s2".into(),
                problem: format!("{a} must be a positive number"),
            });
        }
        Ok(f)
    }
}

/// One plate's actuator.
#[derive(Debug, Clone, PartialEq)]
pub struct Actuator {
    /// The plate it drives.
    pub plate: Plate,
    /// The URDF joint of the plate.
    pub joint: String,
    /// Its moving mass (the plate link's), kg.
    pub moving_mass_kg: f64,
    /// Its limits.
    pub limits: ActuatorLimits,
    /// The servo-hydraulic actuator (in servo mode).
    pub servo: Option<ServoActuator>,
}

/// The rig: the mode and an actuator per plate, in the rig's order.
#[derive(Debug, Clone, PartialEq)]
pub struct Rig {
    /// How the plates move.
    pub mode: RigMode,
    /// What a limit exceeded does.
    pub on_limit: OnLimit,
    /// The plates (their names).
    pub plates: Plates,
    /// The actuators, one per plate.
    pub actuators: Vec<Actuator>,
    /// What is legal but implausible in the rig's description (its file, the scene's
    /// overrides).
    pub warnings: Vec<String>,
}

/// The highest supply pressure of hydraulic test rigs, Pa (they run at 21 to 35 MPa).
pub const PLAUSIBLE_SUPPLY_PRESSURE_PA: f64 = 50.0e6;

/// Warnings on the rig as described: overrides that the mode ignores, parameters beyond
/// what any rig has.
fn rig_warnings(spec: &RigSpec, servo: Option<&ServoParameters>) -> Vec<String> {
    let mut out = Vec::new();
    if spec.mode == RigMode::Ideal && !spec.servo.is_empty() {
        out.push(format!(
            "[rig.servo] ({}) is ignored: the rig is ideal (mode = \"servo\" uses it)",
            spec.servo.keys().cloned().collect::<Vec<_>>().join(", ")
        ));
    }
    if let Some(p) = servo
        && p.supply_pressure_pa > PLAUSIBLE_SUPPLY_PRESSURE_PA
    {
        out.push(format!(
            "servo.supply_pressure_pa = {:e} Pa is beyond any hydraulic rig's (21 to 35 MPa, at most {:e}): is it in Pa?",
            p.supply_pressure_pa, PLAUSIBLE_SUPPLY_PRESSURE_PA
        ));
    }
    out
}

impl Rig {
    /// The rig of a truck: its plates' joints and masses from the URDF, the rig file's
    /// servo parameters and acceleration limit (`None`: no rig file; ideal mode only, with
    /// no acceleration limit), and a scene's choices.
    pub fn build(truck: &Truck, file: Option<&RigFile>, spec: &RigSpec) -> Result<Self, RigError> {
        let servo = match (spec.mode, file) {
            (RigMode::Ideal, _) => None,
            (RigMode::Servo, None) => {
                return Err(RigError::NoRigFile {
                    truck: truck.truck_file.clone(),
                });
            }
            (RigMode::Servo, Some(f)) => {
                let mut p = f.servo;
                for (key, value) in &spec.servo {
                    let bad = |problem: String| RigError::Override {
                        key: key.clone(),
                        problem,
                    };
                    let v = value
                        .as_float()
                        .or_else(|| value.as_integer().map(|i| i as f64))
                        .ok_or_else(|| bad(format!("{value} is not a number")))?;
                    p.set(key, v).map_err(bad)?;
                }
                p.check().map_err(|e| RigError::Override {
                    key: e.field.to_string(),
                    problem: format!("{} {}", e.value, e.problem),
                })?;
                Some(p)
            }
        };
        let max_acceleration = file
            .map(|f| f.limits.max_acceleration_m_s2)
            .unwrap_or(f64::INFINITY);
        let actuator = |plate: Plate| -> Result<Actuator, RigError> {
            let missing = |problem: String| RigError::Plate {
                urdf: truck.urdf_file.clone(),
                plate: truck.plate_name(plate),
                problem,
            };
            let link = truck
                .bodies
                .iter()
                .find(|b| b.role == BodyRole::Plate(plate))
                .ok_or_else(|| missing(format!("no link '{}'", truck.plates.link(plate))))?;
            let joint = truck
                .joints
                .iter()
                .find(|j| j.child == link.name)
                .ok_or_else(|| missing(format!("no joint holds link '{}'", link.name)))?;
            if joint.kind != JointKind::Prismatic || joint.axis.z.abs() < 1.0 - 1e-9 {
                return Err(missing(format!(
                    "joint '{}' must be a vertical prismatic joint (an actuator)",
                    joint.name
                )));
            }
            let (lower, upper) = joint.limits.unwrap_or((f64::NEG_INFINITY, f64::INFINITY));
            // The joint's axis may point down: its limits are along it.
            let (lower, upper) = if joint.axis.z > 0.0 {
                (lower, upper)
            } else {
                (-upper, -lower)
            };
            // The design height (0) within a stroke of some length: a plate of zero
            // stroke, or one whose design height is outside its stroke, cannot move.
            if !(lower < 0.0 && upper > 0.0) {
                return Err(missing(format!(
                    "joint '{}': its <limit> lower = {lower} m, upper = {upper} m leaves the plate no stroke about its design height (lower < 0 < upper, e.g. -0.125 and 0.125)",
                    joint.name
                )));
            }
            let limits = ActuatorLimits {
                lower_m: lower,
                upper_m: upper,
                max_velocity_m_s: joint.velocity_limit.unwrap_or(f64::INFINITY),
                max_acceleration_m_s2: max_acceleration,
                max_force_n: joint.effort_limit.unwrap_or(f64::INFINITY),
            };
            let servo = match servo {
                None => None,
                Some(p) => {
                    let need = |what: &str, v: f64| {
                        if v.is_finite() {
                            Ok(v)
                        } else {
                            Err(missing(format!(
                                "joint '{}' gives no {what} in its <limit>: the servo needs it",
                                joint.name
                            )))
                        }
                    };
                    let force = need("effort (force, N)", limits.max_force_n)?;
                    let velocity = need("velocity (m/s)", limits.max_velocity_m_s)?;
                    let stroke = need("lower and upper (stroke, m)", limits.stroke_m())?;
                    if link.mass_kg <= 0.0 {
                        return Err(missing(format!(
                            "link '{}' has no mass: the servo needs the moving mass",
                            link.name
                        )));
                    }
                    Some(ServoActuator::new(p, link.mass_kg, force, velocity, stroke))
                }
            };
            Ok(Actuator {
                plate,
                joint: joint.name.clone(),
                moving_mass_kg: link.mass_kg,
                limits,
                servo,
            })
        };
        Ok(Rig {
            mode: spec.mode,
            on_limit: spec.on_limit,
            warnings: rig_warnings(spec, servo.as_ref()),
            plates: truck.plates.clone(),
            actuators: truck
                .plates
                .iter()
                .map(actuator)
                .collect::<Result<_, _>>()?,
        })
    }

    /// An ideal rig without limits under `plates`, with their moving masses (kg) in the
    /// rig's order (for tests and studies that drive plates of no rig in particular).
    pub fn ideal_unlimited(plates: &Plates, moving_mass_kg: &[f64]) -> Self {
        let actuator = |plate: Plate| Actuator {
            plate,
            joint: String::new(),
            moving_mass_kg: moving_mass_kg.get(plate.index()).copied().unwrap_or(0.0),
            limits: ActuatorLimits::unlimited(),
            servo: None,
        };
        Rig {
            mode: RigMode::Ideal,
            on_limit: OnLimit::Warn,
            plates: plates.clone(),
            actuators: plates.iter().map(actuator).collect(),
            warnings: Vec::new(),
        }
    }

    /// Each actuator's limits, in the rig's order (the entries past its plates
    /// unlimited).
    pub fn limits(&self) -> PerPlate<ActuatorLimits> {
        let mut out = [ActuatorLimits::unlimited(); MAX_PLATES];
        for (o, a) in out.iter_mut().zip(&self.actuators) {
            *o = a.limits;
        }
        out
    }
}

/// What the rig did in a run, for the summary.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RigSummary {
    /// `ideal` or `servo`.
    pub mode: RigMode,
    /// Per plate, the largest of each quantity.
    pub plates: std::collections::BTreeMap<String, PlatePeaks>,
    /// Every limit exceeded, by the command (before the run) or in the run.
    pub limits_exceeded: Vec<LimitExceeded>,
}

/// The largest displacement, velocity, acceleration and actuator force of one plate.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct PlatePeaks {
    /// m.
    pub max_displacement_m: f64,
    /// m/s.
    pub max_velocity_m_s: f64,
    /// m/s^2.
    pub max_acceleration_m_s2: f64,
    /// N.
    pub max_force_n: f64,
}
