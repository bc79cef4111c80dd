//! A frequency response per unit road displacement as `truckride frf` asks for it: of
//! the half truck (its coordinates and element groups) or of the linearised 3D truck (any
//! channel, any plates), by input, output and quantity; the CLI and the Python package
//! share it.

use crate::excitation::{KMH_TO_M_S, behind_per_plate};
use crate::linear::{FrfOutput, HalfTruck, HalfTruckDof, LinearError, Quantity, RoadInput};
use crate::multibody::{self, FrfInput, MultibodyError, MultibodyModel, NonlinearEffects};
use crate::series::names;
use crate::vehicle::{MAX_PLATES, PerPlate, Plates, Truck};

/// Which model answers.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FrfModel {
    /// The 7-DOF half truck.
    Linear,
    /// The 3D truck linearised about its static equilibrium.
    Multibody,
}

/// What is asked.
#[derive(Debug, Clone)]
pub struct FrfRequest<'a> {
    /// The model.
    pub model: FrfModel,
    /// `front`, `rear`, `both`, or (3D) plates by name, comma-separated.
    pub input: &'a str,
    /// A half-truck coordinate (`seat`), a group (`seat.deflection`, `seat.force`) or (3D)
    /// a channel.
    pub output: &'a str,
    /// Displacement, velocity or acceleration of the output.
    pub quantity: Quantity,
    /// The speed that delays the rear input by the wheelbase, km/h (`both` only).
    pub speed_kmh: Option<f64>,
    /// The frequencies, Hz.
    pub frequency_hz: &'a [f64],
}

/// The answer: magnitude and phase per frequency, the unit, the output's name.
#[derive(Debug, Clone, PartialEq)]
pub struct FrfAnswer {
    /// |H|.
    pub magnitude: Vec<f64>,
    /// arg H, degrees.
    pub phase_deg: Vec<f64>,
    /// The unit of H (`m/m`, `m/s^2 per m`).
    pub unit: String,
    /// The output as named (the 3D channel for the 3D truck).
    pub output: String,
}

/// Why not.
#[derive(Debug, thiserror::Error)]
pub enum FrfError {
    /// The request names what the model does not have.
    #[error("{0}")]
    Request(String),
    /// The half truck failed.
    #[error(transparent)]
    Linear(#[from] LinearError),
    /// The 3D truck failed.
    #[error(transparent)]
    Multibody(#[from] MultibodyError),
}

fn bad(text: String) -> FrfError {
    FrfError::Request(text)
}

/// The frequency response a request asks for.
pub fn frf(truck: &Truck, r: &FrfRequest) -> Result<FrfAnswer, FrfError> {
    let (h, unit, output) = match r.model {
        FrfModel::Linear => linear(truck, r)?,
        FrfModel::Multibody => three_d(truck, r)?,
    };
    let unit = match r.quantity {
        Quantity::Displacement => format!("{unit}/m"),
        Quantity::Velocity => format!("{unit}/s per m"),
        Quantity::Acceleration => format!("{unit}/s^2 per m"),
    };
    Ok(FrfAnswer {
        magnitude: h.iter().map(|z| z.norm()).collect(),
        phase_deg: h.iter().map(|z| z.arg().to_degrees()).collect(),
        unit,
        output,
    })
}

type Response = (Vec<nalgebra::Complex<f64>>, String, String);

fn linear(truck: &Truck, r: &FrfRequest) -> Result<Response, FrfError> {
    let model = HalfTruck::from_truck(truck)?;
    let (output, unit) = half_truck_output(r.output, &model)?;
    let axle = model.axles.iter().position(|a| a.name == r.input);
    let input = match (r.input, axle, r.speed_kmh) {
        (_, Some(i), None) => RoadInput::Axle(i),
        ("both", _, None) => RoadInput::InPhase,
        ("both", _, Some(v)) => RoadInput::at_speed(v * KMH_TO_M_S)?,
        (_, Some(_), Some(_)) => {
            return Err(bad("--speed-kmh applies to --input both".into()));
        }
        (other, None, _) => {
            return Err(bad(format!(
                "--input '{other}': the half truck's inputs are its axles ({}) or both (the 3D truck's, with --model multibody, also each plate)",
                model
                    .axles
                    .iter()
                    .map(|a| a.name.as_str())
                    .collect::<Vec<_>>()
                    .join(", ")
            )));
        }
    };
    let h = model.frequency_response(input, output, r.quantity, r.frequency_hz)?;
    Ok((h, unit.to_string(), r.output.to_string()))
}

fn three_d(truck: &Truck, r: &FrfRequest) -> Result<Response, FrfError> {
    let model = MultibodyModel::from_truck(truck, NonlinearEffects::default())?;
    let plates = plates_of(r.input, &truck.plates)?;
    let input = match r.speed_kmh {
        None => FrfInput::in_phase(plates),
        Some(v) if v.is_finite() && v > 0.0 => FrfInput::at_speed(
            plates,
            &behind_per_plate(&truck.axles_behind_front_m()),
            v * KMH_TO_M_S,
        ),
        Some(v) => return Err(bad(format!("--speed-kmh {v}: must be positive"))),
    };
    let channel = channel_of(r.output, truck);
    let mq = match r.quantity {
        Quantity::Displacement => multibody::Quantity::Displacement,
        Quantity::Velocity => multibody::Quantity::Velocity,
        Quantity::Acceleration => multibody::Quantity::Acceleration,
    };
    if mq != multibody::Quantity::Displacement
        && !(channel.ends_with(".displacement_m")
            || channel.ends_with(".angle_rad")
            || channel.ends_with(".deflection_m")
            || channel.ends_with(".twist_rad"))
    {
        return Err(bad(format!(
            "--quantity {:?} needs a displacement or angle output, not '{channel}'",
            r.quantity
        )));
    }
    let h = model.frequency_response(input, &channel, mq, r.frequency_hz)?;
    Ok((h, crate::series::unit_of(&channel).to_string(), channel))
}

/// A half-truck output by name, with its unit.
fn half_truck_output(text: &str, model: &HalfTruck) -> Result<(FrfOutput, &'static str), FrfError> {
    if let Some(d) = model.dof_of(text) {
        return Ok((FrfOutput::Dof(d), if d.is_rotation() { "rad" } else { "m" }));
    }
    let (group, what) = text.split_once('.').unwrap_or((text, "deflection"));
    let Some(i) = model.element_index(group) else {
        return Err(bad(format!(
            "--output '{text}': not a coordinate ({}) or an element group ({})",
            model
                .dofs()
                .into_iter()
                .map(|d| model.dof_name(d))
                .collect::<Vec<_>>()
                .join(", "),
            model
                .elements
                .iter()
                .map(|e| e.name.as_str())
                .collect::<Vec<_>>()
                .join(", ")
        )));
    };
    match what {
        "deflection" => Ok((FrfOutput::Deflection(i), "m")),
        "force" => Ok((FrfOutput::Force(i), "N")),
        other => Err(bad(format!(
            "--output '{text}': '{other}' is not deflection or force"
        ))),
    }
}

/// The 3D truck's input: the plates that move, by `both` (every plate), an axle's name
/// (its two plates) or a list of plates' names.
pub fn plates_of(text: &str, plates: &Plates) -> Result<PerPlate<bool>, FrfError> {
    let mut mask = [false; MAX_PLATES];
    if text == "both" {
        for p in plates.iter() {
            mask[p.index()] = true;
        }
    } else if let Some(a) = plates.axles().iter().position(|a| a == text) {
        for p in plates.iter().filter(|p| p.axle() == a) {
            mask[p.index()] = true;
        }
    } else {
        for name in text.split(',') {
            let p = plates.by_name(name.trim()).ok_or_else(|| {
                bad(format!(
                    "--input '{name}': not both, an axle ({}) or a plate ({})",
                    plates.axles().join(", "),
                    plates.names().join(", ")
                ))
            })?;
            mask[p.index()] = true;
        }
    }
    Ok(mask)
}

/// The half truck's coordinate of a name, for the 3D truck's channel of the same name
/// (the thesis truck's names: each axle `NAME_axle`, `chassis`, `chassis_pitch`, `cabin`,
/// `cabin_pitch`, `seat`).
fn thesis_dof(text: &str) -> Option<HalfTruckDof> {
    Some(match text {
        "chassis" => HalfTruckDof::ChassisBounce,
        "chassis_pitch" => HalfTruckDof::ChassisPitch,
        "cabin" => HalfTruckDof::CabinBounce,
        "cabin_pitch" => HalfTruckDof::CabinPitch,
        "seat" => HalfTruckDof::Seat,
        t if t.ends_with("_axle") => HalfTruckDof::Axle(0),
        _ => return None,
    })
}

/// The 3D channel of an output name: the half truck's names, or a channel itself.
pub fn channel_of(text: &str, truck: &Truck) -> String {
    if let Some(d) = thesis_dof(text) {
        return names::dof(text, d.is_rotation())[0].clone();
    }
    let (group, what) = text.split_once('.').unwrap_or((text, "deflection"));
    if let Some(e) = truck.group(group).next() {
        return match what {
            "force" => names::force(&e.name),
            _ => names::deflection(&e.name),
        };
    }
    text.to_string()
}
