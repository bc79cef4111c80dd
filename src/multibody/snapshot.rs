//! A simulation's snapshot: everything that changes as it runs (rapier's bodies, joints
//! and islands, the [`State`] beside them, the monitors, and its FMU elements' own
//! states), so that a co-simulation master can roll back to it (FMI's get and set FMU
//! state). The model is shared, not copied.
//!
//! A preview ([`Simulation::preview_snapshot`]) leaves the FMU elements out: a step taken
//! and undone to read a co-simulation's outputs is taken again with the same inputs, and
//! an FMU already stepped from that point gives its answer again (`controlled.rs`).

use std::sync::Arc;

use rapier3d_f64::prelude::*;

use super::MultibodyError;
use super::controlled::ControlledSaved;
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
    /// The FMU elements' states (`None` in a preview).
    controlled: Option<ControlledSaved>,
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
    /// The simulation as it is now, its FMU elements' states included; refused, naming
    /// the element and its FMU, when an FMU element's FMU cannot give its state.
    pub fn snapshot(&mut self) -> Result<Snapshot, MultibodyError> {
        let controlled = if self.controlled.any() {
            Some(self.controlled.save()?)
        } else {
            None
        };
        Ok(self.snapshot_with(controlled))
    }

    /// The simulation as it is now, without its FMU elements' states: to undo a step that
    /// is then taken again with the same inputs (a co-simulation's outputs read ahead).
    pub(crate) fn preview_snapshot(&self) -> Snapshot {
        self.snapshot_with(None)
    }

    fn snapshot_with(&self, controlled: Option<ControlledSaved>) -> Snapshot {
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
            controlled,
        }
    }

    /// Puts the simulation back where `snapshot` was taken: of this simulation, or of
    /// another of the same model and step (without FMU elements, whose instances are each
    /// simulation's own). A snapshot of another model or another step is refused: its
    /// bodies would not be this simulation's.
    pub fn restore(&mut self, snapshot: &Snapshot) -> Result<(), MultibodyError> {
        if snapshot.dt_s != self.dt_s {
            return Err(MultibodyError::BadArgument(format!(
                "the snapshot was taken at another physics step ({} s; this simulation's is {} s)",
                snapshot.dt_s, self.dt_s
            )));
        }
        if !Arc::ptr_eq(&self.model, &snapshot.model)
            && self.model.fingerprint() != snapshot.model.fingerprint()
        {
            return Err(MultibodyError::BadArgument(
                "the snapshot was taken of another truck (other bodies, elements or values)".into(),
            ));
        }
        if let Some(saved) = &snapshot.controlled {
            self.controlled.restore(saved)?;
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
