//! A simulation of a model: rapier's world and the [`State`] beside it, and what a run
//! gives. It is built, advanced one physics step at a time and read at the output rate in
//! `driver.rs`; the step itself is `integrator.rs`, the rig under it `rig_coupling.rs`,
//! its watches `monitor.rs`.

use std::collections::BTreeMap;

use rapier3d_f64::prelude::*;

use super::energy::{DivergenceMonitor, EnergyAccount};
use super::kinematics::{Design, ElementGeometry};
use super::model::MultibodyModel;
use super::recorder::PlateSample;
use super::state::State;
use super::world::World;
use crate::rig::{LimitMonitor, Rig};
use crate::series::Series;
use crate::vehicle::PerPlate;

/// Whether and when a tyre first left its plate.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct LiftOff {
    /// Whether the tyre lost contact at some time.
    pub lifted: bool,
    /// First time it did, s.
    pub first_s: Option<f64>,
}

/// The result of a multibody run.
#[derive(Debug, Clone)]
pub struct MultibodyRun {
    /// Series at the output rate: one channel per sensor, and the element groups' means.
    pub series: Series,
    /// Per tyre element.
    pub lift_off: BTreeMap<String, LiftOff>,
    /// Physics steps taken.
    pub steps: u64,
    /// Poses of every body at the animation rate.
    pub frames: Vec<Frame>,
    /// What the rig did.
    pub rig: RigRun,
}

/// What the rig did in a run.
#[derive(Debug, Clone)]
pub struct RigRun {
    /// Per plate of the truck (in the rig's order), the largest absolute displacement
    /// (m), velocity (m/s), acceleration (m/s^2) and actuator force (N) in the run.
    pub peaks: Vec<[f64; 4]>,
    /// The limits the plates exceeded in the run.
    pub limits_exceeded: Vec<crate::rig::LimitExceeded>,
    /// The plate motion achieved, at the output rate (the command in ideal mode).
    pub achieved: crate::excitation::PlateSamples,
}

/// The pose of one body: where its link frame is.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BodyPose {
    /// Translation of the link frame in the vehicle frame, m.
    pub translation_m: [f64; 3],
    /// Rotation of the link frame, unit quaternion (x, y, z, w).
    pub rotation_xyzw: [f64; 4],
}

/// Every body's pose at one instant, in [`MultibodyModel::body_names`] order.
#[derive(Debug, Clone, PartialEq)]
pub struct Frame {
    /// Time, s.
    pub time_s: f64,
    /// Poses.
    pub poses: Vec<BodyPose>,
}

/// What [`Simulation::observe`] reads at one instant: the bodies' velocities and
/// accelerations over the last step, the energy account, and each plate's sample.
#[derive(Debug, Clone)]
pub struct Observation {
    /// Time of the last step's start, s.
    pub time_s: f64,
    pub(crate) velocity: Vec<(Vector, Vector)>,
    pub(crate) acceleration: Vec<(Vector, Vector)>,
    /// The energy account.
    pub energy: EnergyAccount,
    /// Each plate, in [`Plate::ALL`] order.
    pub plates: PerPlate<PlateSample>,
}

/// The watches of a run: the rig's limits and the energy balance.
#[derive(Debug, Clone)]
pub(crate) struct Monitors {
    pub limits: LimitMonitor,
    pub divergence: DivergenceMonitor,
}

/// A simulation of a model: rapier's world and the state that changes as it runs.
pub struct Simulation {
    /// The model it simulates (shared: a study's runs, an FMU's instances and their
    /// snapshots read one model).
    pub(crate) model: std::sync::Arc<MultibodyModel>,
    pub(crate) world: World,
    pub(crate) geometry: Vec<ElementGeometry>,
    pub(crate) designs: Vec<Design>,
    pub(crate) state: State,
    pub(crate) monitors: Monitors,
    pub(crate) dt_s: f64,
    /// Whether the Euler equations' gyroscopic term is applied (with large rotations).
    pub(crate) gyroscopic: bool,
    /// The rig under the plates.
    pub(crate) rig: Rig,
    /// The model's body of each plate, in [`Plate::ALL`] order.
    pub(crate) plate_body: PerPlate<Option<usize>>,
    /// The plate bodies a servo moves (servo mode; none on an ideal rig).
    pub(crate) servo_plates: Vec<usize>,
    /// The bodies rapier moves: the truck's and, in servo mode, the plates.
    pub(crate) moving: Vec<usize>,
    /// The FMU instances of its `fmu` elements.
    pub(crate) controlled: super::controlled::Controlled,
}

impl std::fmt::Debug for Simulation {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Simulation")
            .field("dt_s", &self.dt_s)
            .field("steps", &self.state.steps)
            .field("bodies", &self.model.body_names())
            .finish()
    }
}
