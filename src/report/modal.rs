//! The modes of either model as `truckride modes --json` prints them (and the Python
//! package returns them): a contract other tools read.

use serde_json::{Value, json};

use crate::linear::{HalfTruck, LinearError};
use crate::multibody::{LinearisedModes, MultibodyError, MultibodyModel, NonlinearEffects};
use crate::vehicle::Truck;

/// Why the modes cannot be had.
#[derive(Debug, thiserror::Error)]
pub enum ModesError {
    /// The half truck.
    #[error(transparent)]
    Linear(#[from] LinearError),
    /// The 3D truck.
    #[error(transparent)]
    Multibody(#[from] MultibodyError),
    /// The linearised 3D truck's mass matrix is singular.
    #[error("the linearised 3D truck has a singular mass matrix")]
    Singular,
}

/// The linearised 3D truck's modes (every effect that is linear at rest on, the preloads'
/// geometric stiffness when `preload_geometry`).
pub fn multibody_modes(
    truck: &Truck,
    preload_geometry: bool,
) -> Result<LinearisedModes, ModesError> {
    let effects = NonlinearEffects {
        preload_geometry,
        ..NonlinearEffects::default()
    };
    let model = MultibodyModel::from_truck(truck, effects)?;
    model.modes().ok_or(ModesError::Singular)
}

/// The half truck's modes: frequencies, damping, time constants, the seat's share and
/// the shapes over Table 4.2's coordinates.
pub fn linear_modes_json(truck: &Truck) -> Result<Value, ModesError> {
    let model = HalfTruck::from_truck(truck)?;
    let modes = model.modes()?;
    let seat_hz = modes.seat_damped_hz();
    let list: Vec<_> = modes
        .modes
        .iter()
        .map(|m| {
            json!({
                "damped_hz": m.damped_hz,
                "undamped_hz": m.undamped_hz,
                "damping_ratio": m.damping_ratio,
                "overdamped": m.overdamped,
                "time_constant_s": m.time_constant_s,
                "seat_energy_fraction": m.seat_energy_fraction,
                "shape": m.shape.iter().map(|z| z.re).collect::<Vec<_>>(),
                "shape_phase_deg": m.shape.iter().map(|z| z.arg().to_degrees()).collect::<Vec<_>>(),
            })
        })
        .collect();
    Ok(json!({
        "preset": truck.variant.preset,
        "scenario": truck.variant.scenario,
        "seat_damped_hz": seat_hz,
        "seat_mode": modes.seat,
        "dofs": model.dofs().into_iter().map(|d| model.dof_symbol(d)).collect::<Vec<_>>(),
        "modes": list,
        "warnings": truck.warnings,
    }))
}

/// The linearised 3D truck's modes, each named by its dominant motion.
pub fn multibody_modes_json(truck: &Truck, preload_geometry: bool) -> Result<Value, ModesError> {
    let modes = multibody_modes(truck, preload_geometry)?;
    let names = super::mode_names::names(&modes);
    let list: Vec<_> = modes
        .modes
        .iter()
        .zip(&names)
        .map(|(m, name)| {
            json!({
                "name": name,
                "damped_hz": m.damped_hz,
                "undamped_hz": m.undamped_hz,
                "damping_ratio": m.damping_ratio,
                "overdamped": m.overdamped,
                "time_constant_s": m.time_constant_s,
                "seat_energy_fraction": m.seat_facts.seat_energy_fraction,
            })
        })
        .collect();
    Ok(json!({
        "model": "multibody",
        "preset": truck.variant.preset,
        "scenario": truck.variant.scenario,
        "seat_damped_hz": modes.seat_damped_hz(),
        "seat_mode": modes.seat,
        "modes": list,
        "warnings": truck.warnings,
    }))
}
