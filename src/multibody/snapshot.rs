//! A simulation's snapshot: everything that changes as it runs (rapier's bodies, joints
//! and islands, the [`State`] beside them, the monitors), so that a co-simulation master
//! can roll back to it (FMI's get and set FMU state). The model is shared, not copied.

use std::sync::Arc;

use rapier3d_f64::prelude::*;

use super::MultibodyError;
use super::model::MultibodyModel;
use super::simulation::{Monitors, Simulation};
use super::state::State;

/// What a simulation was at one step.
#[derive(Clone)]
pub struct Snapshot {
    model: Arc<MultibodyModel>,
    dt_s: f64,
    bodies: RigidBodySet,
    impulse_joints: ImpulseJointSet,
    multibody_joints: MultibodyJointSet,
    islands: IslandManager,
    state: State,
    monitors: Monitors,
}

impl std::fmt::Debug for Snapshot {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Snapshot")
            .field("steps", &self.state.steps)
            .field("dt_s", &self.dt_s)
            .finish()
    }
}

impl Snapshot {
    /// Physics steps taken when it was made.
    pub fn steps(&self) -> u64 {
        self.state.steps
    }
}

impl Simulation {
    /// The simulation as it is now.
    pub fn snapshot(&self) -> Snapshot {
        let w = &self.world.physics;
        Snapshot {
            model: self.model.clone(),
            dt_s: self.dt_s,
            bodies: w.bodies.clone(),
            impulse_joints: w.impulse_joints.clone(),
            multibody_joints: w.multibody_joints.clone(),
            islands: w.islands.clone(),
            state: self.state.clone(),
            monitors: self.monitors.clone(),
        }
    }

    /// Puts the simulation back where `snapshot` was taken. A snapshot of another model
    /// or another step is refused: its bodies would not be this simulation's.
    pub fn restore(&mut self, snapshot: &Snapshot) -> Result<(), MultibodyError> {
        if self.controlled.any() {
            return Err(MultibodyError::BadArgument(
                "a simulation with fmu elements cannot be rolled back: their FMUs' states are not part of a snapshot".into(),
            ));
        }
        if !Arc::ptr_eq(&self.model, &snapshot.model) || snapshot.dt_s != self.dt_s {
            return Err(MultibodyError::BadArgument(
                "the snapshot was taken of another simulation (another model or step)".into(),
            ));
        }
        let w = &mut self.world.physics;
        w.bodies.clone_from(&snapshot.bodies);
        w.impulse_joints.clone_from(&snapshot.impulse_joints);
        w.multibody_joints.clone_from(&snapshot.multibody_joints);
        w.islands.clone_from(&snapshot.islands);
        // The pipeline is rapier's workspace: a fresh one holds nothing the step reads
        // (its joint selection is primed again).
        w.physics_pipeline = PhysicsPipeline::new();
        self.state.clone_from(&snapshot.state);
        self.monitors.clone_from(&snapshot.monitors);
        Ok(())
    }
}
