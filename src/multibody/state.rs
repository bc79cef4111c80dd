//! The state of a simulation: what changes as the truck is simulated, apart from rapier's
//! sets (the mjData of the tool). The integrator advances it; the sensors, the monitors,
//! the recorder and a co-simulation read it.

use rapier3d_f64::prelude::Vector;

use super::kinematics::BodyNow;
use crate::excitation::PlateMotion;
use crate::rig::ServoState;
use crate::vehicle::{MAX_PLATES, PerPlate};

/// What one element does at one instant.
#[derive(Debug, Clone, Copy, Default)]
pub(crate) struct ElementNow {
    /// Extension from the design length, m (twist, rad).
    pub extension_m: f64,
    /// Total force along the element (compression positive), N (torque, N m).
    pub compression_n: f64,
    /// Its static part, N.
    pub static_n: f64,
    /// Whether it carries load (a tyre on its plate).
    pub contact: bool,
    /// Elastic energy of the deflection from the static state (without the preload's
    /// part), J.
    pub elastic_j: f64,
    /// Stored energy with the preload's part, J.
    pub stored_j: f64,
    /// Deflection in its own axes (law axes).
    pub delta: Vector,
    /// The deflection the preload works through, own axes.
    pub preload_delta: Vector,
    /// Its law's force less the preload, own axes.
    pub working_force: Vector,
    /// Vertical force on the truck from a plate through it, N (0 unless on a plate).
    pub plate_force_n: f64,
    /// The plate's displacement, m.
    pub plate_z_m: f64,
}

impl ElementNow {
    /// Energy dissipated from `was` to `self` (see `forces.rs`), J.
    pub fn dissipated_since(&self, was: &ElementNow, preload: Vector) -> f64 {
        -0.5 * (self.working_force + was.working_force).dot(self.delta - was.delta)
            - preload.dot(self.preload_delta - was.preload_delta)
            - (self.stored_j - was.stored_j)
    }

    /// Work the plate did through this element from `was` to `self`, J.
    pub fn plate_work_since(&self, was: &ElementNow) -> f64 {
        0.5 * (self.plate_force_n + was.plate_force_n) * (self.plate_z_m - was.plate_z_m)
    }
}

/// What one plate and its actuator did over a step, from its start.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub(crate) struct PlateState {
    /// Displacement at the step's start, m.
    pub displacement_m: f64,
    /// Velocity, m/s.
    pub velocity_m_s: f64,
    /// Acceleration, m/s^2.
    pub acceleration_m_s2: f64,
    /// The actuator's force, N.
    pub actuator_force_n: f64,
    /// The load cell's force (the wheel's load on the plate), N.
    pub load_cell_n: f64,
}

/// The changing state of a multibody simulation, beside rapier's world.
#[derive(Debug, Clone)]
pub struct State {
    /// Physics steps taken.
    pub steps: u64,
    /// Each body at the start of the last step (plates where the command put them).
    pub(crate) now: Vec<BodyNow>,
    /// Each moving body's velocity (linear, angular) after the step before the last one,
    /// and after the one before that: the dampers' velocity estimate and the sensors'
    /// mean over a step are made from them.
    pub(crate) previous_velocity: Vec<(Vector, Vector)>,
    pub(crate) older_velocity: Vec<(Vector, Vector)>,
    /// The elements' forces and torques on each body over the last step (world axes,
    /// torques about the CGs).
    pub(crate) force: Vec<Vector>,
    pub(crate) torque: Vec<Vector>,
    /// Every element at the start of the last step, and at the start of the one before.
    pub(crate) elements: Vec<ElementNow>,
    pub(crate) previous_elements: Vec<ElementNow>,
    /// Each law's internal state (a friction's).
    pub(crate) law_state: Vec<Vec<f64>>,
    /// Work done on the truck by the plates, J.
    pub input_work_j: f64,
    /// Energy dissipated by the elements, J.
    pub dissipated_j: f64,
    /// Kinetic energy given by initial velocities, J.
    pub initial_energy_j: f64,
    /// Each servo's state (servo mode).
    pub(crate) servo: PerPlate<Option<ServoState>>,
    /// The plates' command of the last step, and of the one before it.
    pub(crate) command: PerPlate<PlateMotion>,
    pub(crate) previous_command: PerPlate<PlateMotion>,
    /// The plates' motion at the start of the last step (the command in ideal mode).
    pub(crate) achieved: PerPlate<PlateMotion>,
    /// What each plate did over the last step.
    pub(crate) plates: PerPlate<PlateState>,
    /// When each tyre first left its plate, s.
    pub(crate) lift_off: Vec<Option<f64>>,
}

impl State {
    /// A truck at rest in its design pose.
    pub(crate) fn at_rest(now: Vec<BodyNow>, elements: usize, law_state: Vec<Vec<f64>>) -> Self {
        let n = now.len();
        State {
            steps: 0,
            now,
            previous_velocity: vec![(Vector::ZERO, Vector::ZERO); n],
            older_velocity: vec![(Vector::ZERO, Vector::ZERO); n],
            force: vec![Vector::ZERO; n],
            torque: vec![Vector::ZERO; n],
            elements: vec![ElementNow::default(); elements],
            previous_elements: vec![ElementNow::default(); elements],
            law_state,
            input_work_j: 0.0,
            dissipated_j: 0.0,
            initial_energy_j: 0.0,
            servo: [None; MAX_PLATES],
            command: [PlateMotion::default(); MAX_PLATES],
            previous_command: [PlateMotion::default(); MAX_PLATES],
            achieved: [PlateMotion::default(); MAX_PLATES],
            plates: [PlateState::default(); MAX_PLATES],
            lift_off: vec![None; elements],
        }
    }
}
