//! Building a co-simulation's truck from what the FMU carries: its variables (the
//! truck as exported), its simulation on the rig with the parameters as set, and the
//! communication step in whole physics steps.

use std::sync::Arc;

use super::CoSimError;
use super::config::CoSimConfig;
use super::variables::Variables;
use crate::multibody::{MultibodyModel, NonlinearEffects, Simulation};
use crate::rig::{Rig, RigFile};
use crate::vehicle::{Description, Override, Truck, settable};

/// A configuration's truck built to run: its simulation, the truck and rig, what the rig
/// warns of.
pub struct Built {
    /// The simulation at rest.
    pub sim: Simulation,
    /// The truck.
    pub truck: Truck,
    /// Its rig.
    pub rig: Rig,
    /// The rig's warnings.
    pub warnings: Vec<String>,
}

/// The simulation of a configuration's truck with `overrides`, `effects` and step `dt_s`
/// on its rig.
pub fn simulation(
    config: &CoSimConfig,
    description: &Description,
    overrides: Vec<Override>,
    effects: NonlinearEffects,
    dt_s: f64,
) -> Result<Built, CoSimError> {
    if !(dt_s.is_finite() && dt_s >= crate::limits::MIN_TIME_STEP_S) {
        return Err(CoSimError::Use(format!(
            "time_step_s = {dt_s:e} s: the physics step must be at least {:e} s (as a run's)",
            crate::limits::MIN_TIME_STEP_S
        )));
    }
    let truck: Truck = config.truck(description, overrides)?;
    let rig_file = description.rig_file().map(RigFile::load).transpose()?;
    let rig = Rig::build(&truck, rig_file.as_ref(), &config.rig_spec())?;
    let warnings = rig.warnings.iter().map(|w| format!("rig: {w}")).collect();
    let model = Arc::new(MultibodyModel::from_truck(&truck, effects)?);
    let sim = Simulation::on_rig_shared(model, &rig, dt_s).map_err(|e| {
        if e.is_about_the_step() {
            CoSimError::Use(format!("time_step_s = {dt_s} s: {e}"))
        } else {
            CoSimError::Multibody(e)
        }
    })?;
    Ok(Built {
        sim,
        truck,
        rig,
        warnings,
    })
}

/// The variables of a configuration's truck, and the truck as exported; a truck that
/// cannot run at its step on its rig (the stability bound, the servo loop) is refused.
pub fn layout(
    config: &CoSimConfig,
    description: &Description,
) -> Result<(Variables, Truck), CoSimError> {
    let built = simulation(
        config,
        description,
        Vec::new(),
        config.multibody,
        config.time_step_s,
    )?;
    let variables = Variables::new(
        config.rig,
        &settable(&built.truck),
        &built.sim.channels(),
        config.time_step_s,
        &config.multibody,
    );
    Ok((variables, built.truck))
}

/// The number of physics steps of `dt_s` in a communication step of `step_s`, refused
/// when it is not whole (to 1e-6 of a step) or not positive.
pub fn whole_steps(step_s: f64, dt_s: f64) -> Result<u64, CoSimError> {
    let n = step_s / dt_s;
    let whole = n.round();
    if !(step_s.is_finite() && step_s > 0.0) || whole < 1.0 || (n - whole).abs() > 1e-6 {
        return Err(CoSimError::Use(format!(
            "communication step {step_s} s is not a whole number of internal steps of time_step_s = {dt_s} s"
        )));
    }
    Ok(whole as u64)
}
