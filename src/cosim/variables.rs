//! The variables an FMU of the truck declares, with the names the rest of the tool uses
//! (masters wire by name): the plates' inputs, every channel `run --csv` writes for the
//! 3D truck (without its `multibody.` prefix), every field `--set` accepts, the physics
//! step, the nonlinear effects and the recording's path. Each has one value reference,
//! unique over all types, its index in [`Variables::all`].

use super::units::{self, Unit};
use crate::multibody::{Channels, NonlinearEffects};
use crate::rig::RigMode;
use crate::vehicle::{Plates, Settable};

/// What a variable is to the master (FMI's causality).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Causality {
    /// Set by the master at every communication point.
    Input,
    /// Computed by the truck.
    Output,
    /// Set before initialisation, fixed after.
    Parameter,
    /// The independent variable, time.
    Independent,
}

/// A variable's type and start value.
#[derive(Debug, Clone, PartialEq)]
pub enum Kind {
    /// A real (FMI 2 `Real`, FMI 3 `Float64`) with its unit and start value (outputs have
    /// none).
    Real {
        /// Unit (`None`: dimensionless).
        unit: Option<Unit>,
        /// Start value.
        start: Option<f64>,
    },
    /// A boolean with its start value.
    Boolean {
        /// Start value.
        start: bool,
    },
    /// A string with its start value.
    String {
        /// Start value.
        start: String,
    },
}

/// What a variable stands for inside the truck.
#[derive(Debug, Clone, PartialEq)]
pub enum Role {
    /// Time, s (the start time and the communication steps taken).
    Time,
    /// A plate's input: its command's displacement (m) or velocity (m/s).
    Plate {
        /// The plate's place in the rig's order.
        plate: usize,
        /// The velocity (else the displacement).
        velocity: bool,
    },
    /// A channel of the 3D run: its column in [`Channels`].
    Channel(usize),
    /// A field `--set` accepts (`NAME.FIELD`).
    Setting(String),
    /// The internal physics step, s.
    TimeStep,
    /// A nonlinear effect by its name.
    Effect(&'static str),
    /// Where to write a rerun recording on termination (empty: none).
    RecordingPath,
}

/// One variable.
#[derive(Debug, Clone, PartialEq)]
pub struct Variable {
    /// Its name.
    pub name: String,
    /// Input, output or parameter.
    pub causality: Causality,
    /// Its type and start.
    pub kind: Kind,
    /// What it is.
    pub description: String,
    /// What it stands for.
    pub role: Role,
}

/// Every variable of one exported truck.
#[derive(Debug, Clone, PartialEq)]
pub struct Variables {
    all: Vec<Variable>,
    /// Where the plates' inputs are in `all` (what every communication step reads).
    inputs: std::ops::Range<usize>,
}

impl Variables {
    /// The variables of a truck on `rig`, with its `settable` fields, its `channels`, the
    /// physics step's and the effects' start values.
    pub fn new(
        rig: RigMode,
        settable: &[Settable],
        channels: &Channels,
        time_step_s: f64,
        effects: &NonlinearEffects,
    ) -> Self {
        let mut all = vec![Variable {
            name: "time".into(),
            causality: Causality::Independent,
            kind: Kind::Real {
                unit: units::of_parameter("s"),
                start: None,
            },
            description: "time".into(),
            role: Role::Time,
        }];
        let first = all.len();
        all.extend(plate_inputs(rig, channels.plates()));
        let inputs = first..all.len();
        let input_names: Vec<String> = all[inputs.clone()].iter().map(|v| v.name.clone()).collect();
        for (k, name) in channels.names().iter().enumerate() {
            if input_names.contains(name) {
                continue;
            }
            all.push(Variable {
                name: name.clone(),
                causality: Causality::Output,
                kind: Kind::Real {
                    unit: units::of_channel(name),
                    start: None,
                },
                description: format!("the 3D run's channel multibody.{name}"),
                role: Role::Channel(k),
            });
        }
        for s in settable {
            all.push(Variable {
                name: s.key.clone(),
                causality: Causality::Parameter,
                kind: Kind::Real {
                    unit: units::of_parameter(s.unit),
                    start: Some(s.value),
                },
                description: s.meaning.clone(),
                role: Role::Setting(s.key.clone()),
            });
        }
        all.push(Variable {
            name: "time_step_s".into(),
            causality: Causality::Parameter,
            kind: Kind::Real {
                unit: units::of_parameter("s"),
                start: Some(time_step_s),
            },
            description:
                "the internal physics step; a communication step is a whole number of them".into(),
            role: Role::TimeStep,
        });
        for name in NonlinearEffects::ALL {
            all.push(Variable {
                name: format!("multibody.{name}"),
                causality: Causality::Parameter,
                kind: Kind::Boolean {
                    start: effects.get(name) == Some(true),
                },
                description: format!("the nonlinear effect {name} (on or off)"),
                role: Role::Effect(name),
            });
        }
        all.push(Variable {
            name: "recording_path".into(),
            causality: Causality::Parameter,
            kind: Kind::String {
                start: String::new(),
            },
            description: "a rerun recording (.rrd) of the run, written on termination; empty: none"
                .into(),
            role: Role::RecordingPath,
        });
        Variables { all, inputs }
    }

    /// Every variable; a value reference is an index.
    pub fn all(&self) -> &[Variable] {
        &self.all
    }

    /// The plates' inputs, with their value references.
    pub fn plate_inputs(&self) -> impl Iterator<Item = (usize, &Variable)> {
        self.inputs.clone().map(|i| (i, &self.all[i]))
    }

    /// The variable of a value reference.
    pub fn get(&self, value_reference: u32) -> Option<&Variable> {
        self.all.get(value_reference as usize)
    }

    /// The value reference of a name.
    pub fn reference(&self, name: &str) -> Option<u32> {
        self.all
            .iter()
            .position(|v| v.name == name)
            .map(|i| i as u32)
    }
}

/// The plates' inputs: on an ideal rig the plates' displacement and velocity, on the servo
/// rig the command's (the servo's feedforward takes its velocity).
fn plate_inputs(rig: RigMode, plates: &Plates) -> Vec<Variable> {
    let (d, v) = match rig {
        RigMode::Ideal => (
            (
                "displacement_m",
                "the plate's displacement from its design height (up positive)",
            ),
            ("velocity_m_s", "the plate's velocity (up positive)"),
        ),
        RigMode::Servo => (
            (
                "command_m",
                "the servo's displacement command (up positive)",
            ),
            (
                "command_velocity_m_s",
                "the servo's command velocity, for its feedforward (up positive)",
            ),
        ),
    };
    let mut out = Vec::new();
    for p in plates.iter() {
        let k = p.index();
        for (velocity, (suffix, meaning)) in [(false, d), (true, v)] {
            let name = format!("plate.{}.{suffix}", plates.name(p));
            out.push(Variable {
                kind: Kind::Real {
                    unit: units::of_channel(&name),
                    start: Some(0.0),
                },
                name,
                causality: Causality::Input,
                description: meaning.into(),
                role: Role::Plate { plate: k, velocity },
            });
        }
    }
    out
}
