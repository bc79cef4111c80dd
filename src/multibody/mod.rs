//! The 3D multibody truck on its shaker rig, simulated with rapier: chassis, cabin on
//! four mounts and an anti-roll bar, two seats sliding in the cabin, two to four axles
//! heaving and rolling under the chassis, one kinematic plate per wheel station. Built from the same
//! [`Truck`](crate::vehicle::Truck) as the half truck and driven by the same
//! [`Excitation`](crate::excitation::Excitation).
//!
//! Force elements are user forces computed here, not rapier's springs (whose backward
//! Euler adds numerical damping of about `omega h / 2`, see
//! `shared/notes/rapier-for-suspensions.md`): rapier integrates with one substep
//! (symplectic Euler), and each damper is fed an estimate of the velocity at the start of
//! the step. Every element is preloaded so that the truck starts in static equilibrium
//! at its design geometry.
//!
//! [`MultibodyModel`] is the immutable model; [`Simulation`] owns the changing state
//! (rapier's sets), as MuJoCo keeps its model apart from its data. Nothing rapier-specific
//! leaves this module.

mod controlled;
mod driver;
mod energy;
mod forces;
mod gyroscopic;
mod integrator;
mod kinematics;
mod linearised;
mod mechanism;
mod model;
mod monitor;
mod parts;
mod recorder;
mod response;
mod rig_coupling;
mod sensor_layout;
mod sensors;
mod simulation;
mod snapshot;
mod state;
pub mod step_stability;
mod world;

pub use controlled::check_controllers;
pub use energy::{DivergenceMonitor, EnergyAccount};
pub use linearised::{Linearised, LinearisedMode, LinearisedModes, ModeBody};
pub use mechanism::{GuideSpec, Mechanism, MechanismBody, MechanismElement};
pub use model::MultibodyModel;
pub use monitor::{check_plates, stable_step_s};
pub use recorder::{Channels, PlateSample, Recorder};
pub use response::{FrfInput, LinearisedRun};
pub use sensors::{Angle, Quantity, Sensor};
pub use simulation::{BodyPose, Frame, LiftOff, MultibodyRun, Observation, RigRun, Simulation};
pub use snapshot::Snapshot;
pub use state::State;

/// The effects of the 3D truck that the 7-DOF model lacks, each switchable (all on by
/// default). With all off (or at small amplitude with `preload_geometry` off) and
/// identical left and right inputs, the 3D model reduces to the linear half truck.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Deserialize, serde::Serialize)]
#[serde(deny_unknown_fields, default)]
pub struct NonlinearEffects {
    /// Exact kinematics of rotated bodies for the elastic and damping forces and the
    /// sensors, and the gyroscopic term of the Euler equations (off: deflections and lever
    /// arms by small-angle kinematics about the design pose, no gyroscopic term). A
    /// second-order effect: it vanishes at small amplitude.
    pub large_rotations: bool,
    /// The static preloads follow the geometry: each acts along its parent's rotated axes
    /// at its attachment point where it is, so that a weight carried above its supports
    /// (the cabin 0.85 m above its mounts) has the pendulum stiffness -W h, and a tilted
    /// spring's load turns with it. A first-order effect of the real geometry, present at
    /// any amplitude (off: preloads vertical at their design lever arms, as in the half
    /// truck). With small-angle kinematics it acts to first order (its geometric
    /// stiffness), as in the linearised truck.
    pub preload_geometry: bool,
    /// Tyres push but cannot pull: a wheel can leave its plate (off: a bilateral spring).
    pub tyre_lift_off: bool,
    /// Progressive bump stops beyond the travel of the cabin mounts and seats.
    pub bump_stops: bool,
    /// Roll of chassis, cabin and axles, which couples with pitch under uneven input
    /// (off: roll locked, a pitch-plane truck).
    pub roll_pitch_coupling: bool,
    /// The seats at their lateral offsets in the cabin, where cabin roll moves them
    /// vertically (off: both on the centreline).
    pub seat_lateral_offset: bool,
    /// The laws' own nonlinearities: friction (interleaf, a seat's), the dampers'
    /// rebound-compression asymmetry and blow-off, the air springs' gas law (off: each
    /// such law acts as its tangent at the static equilibrium, as the linearised truck
    /// has it). The thesis truck has none.
    pub nonlinear_laws: bool,
}

impl Default for NonlinearEffects {
    fn default() -> Self {
        NonlinearEffects {
            large_rotations: true,
            preload_geometry: true,
            tyre_lift_off: true,
            bump_stops: true,
            roll_pitch_coupling: true,
            seat_lateral_offset: true,
            nonlinear_laws: true,
        }
    }
}

impl NonlinearEffects {
    /// Every effect off: the linearised 3D truck.
    pub fn none() -> Self {
        NonlinearEffects {
            large_rotations: false,
            preload_geometry: false,
            tyre_lift_off: false,
            bump_stops: false,
            roll_pitch_coupling: false,
            seat_lateral_offset: false,
            nonlinear_laws: false,
        }
    }

    /// The effects that are nonlinear at the equilibrium: what the linearised truck leaves
    /// out (the others, preload geometry, roll and the seats' offsets, are in it).
    pub const NONLINEAR: [&'static str; 4] = [
        "large_rotations",
        "tyre_lift_off",
        "bump_stops",
        "nonlinear_laws",
    ];

    /// These effects with the nonlinear ones off: what the linearised truck has.
    pub fn linear_part(&self) -> Self {
        NonlinearEffects {
            large_rotations: false,
            tyre_lift_off: false,
            bump_stops: false,
            nonlinear_laws: false,
            ..*self
        }
    }

    /// Every effect's name, as a scene's `[multibody]` table writes it.
    pub const ALL: [&'static str; 7] = [
        "large_rotations",
        "preload_geometry",
        "tyre_lift_off",
        "bump_stops",
        "roll_pitch_coupling",
        "seat_lateral_offset",
        "nonlinear_laws",
    ];

    /// Whether an effect (by its name) is on; `None` for a name that is not an effect.
    pub fn get(&self, name: &str) -> Option<bool> {
        Some(match name {
            "large_rotations" => self.large_rotations,
            "preload_geometry" => self.preload_geometry,
            "tyre_lift_off" => self.tyre_lift_off,
            "bump_stops" => self.bump_stops,
            "roll_pitch_coupling" => self.roll_pitch_coupling,
            "seat_lateral_offset" => self.seat_lateral_offset,
            "nonlinear_laws" => self.nonlinear_laws,
            _ => return None,
        })
    }

    /// The same effects with one switched on or off (by its name; another name changes
    /// nothing).
    pub fn with(&self, name: &str, on: bool) -> Self {
        let mut e = *self;
        match name {
            "large_rotations" => e.large_rotations = on,
            "preload_geometry" => e.preload_geometry = on,
            "tyre_lift_off" => e.tyre_lift_off = on,
            "bump_stops" => e.bump_stops = on,
            "roll_pitch_coupling" => e.roll_pitch_coupling = on,
            "seat_lateral_offset" => e.seat_lateral_offset = on,
            "nonlinear_laws" => e.nonlinear_laws = on,
            _ => {}
        }
        e
    }

    /// The same effects with one switched off (by its name, as in [`Self::active`]).
    pub fn without(&self, name: &str) -> Self {
        self.with(name, false)
    }

    /// The names of the effects switched on.
    pub fn active(&self) -> Vec<&'static str> {
        Self::ALL
            .into_iter()
            .filter(|n| self.get(n) == Some(true))
            .collect()
    }
}

impl MultibodyError {
    /// Whether the error is about the physics step (too large for a mode, a stop, the
    /// servo loop; not a positive number).
    pub fn is_about_the_step(&self) -> bool {
        matches!(
            self,
            MultibodyError::StepTooLarge { .. }
                | MultibodyError::StepUnstable { .. }
                | MultibodyError::StopTooStiff { .. }
                | MultibodyError::ServoStepTooLarge { .. }
                | MultibodyError::BadArgument(_)
        )
    }
}

/// Errors of the multibody model.
#[derive(Debug, thiserror::Error)]
pub enum MultibodyError {
    /// The truck cannot be built as a multibody model.
    #[error("multibody model: {problem}")]
    Build {
        /// What is wrong.
        problem: String,
    },
    /// The truck has no static equilibrium (a singular stiffness): what moves freely and
    /// the elements on it.
    #[error(
        "multibody model: the truck has no static equilibrium on the rig (its linearised stiffness is singular): {free}"
    )]
    NoEquilibrium {
        /// The body and motion nothing holds, and the elements that act on it.
        free: String,
    },
    /// The step is too large for the stiffest mode.
    #[error(
        "time step {step_s} s is too large for the multibody model: its fastest mode ({rate_1_s:.0} 1/s, mostly body '{body}' on element '{element}') needs time_step_s <= {} s",
        crate::format::significant(*limit_s, 4)
    )]
    StepTooLarge {
        /// The step asked for, s.
        step_s: f64,
        /// The largest stable step, s.
        limit_s: f64,
        /// The fastest rate, 1/s.
        rate_1_s: f64,
        /// The body that moves most in that mode.
        body: String,
        /// The element that holds most of that mode's energy.
        element: String,
    },
    /// The step makes the scheme unstable on the linearised truck through its damping
    /// (the dampers' extrapolated velocity): a damped mode that the fastest rate's limit
    /// admits.
    #[error(
        "time step {step_s} s is unstable for the multibody model: its dampers' extrapolated velocity makes a damped mode grow by {radius:.4} per step (mostly body '{body}'); it needs time_step_s <= {} s",
        crate::format::significant(*limit_s, 4)
    )]
    StepUnstable {
        /// The step asked for, s.
        step_s: f64,
        /// The scheme's spectral radius at that step (> 1).
        radius: f64,
        /// The largest stable step, s.
        limit_s: f64,
        /// The body that moves most in the growing mode.
        body: String,
    },
    /// A bump stop is too stiff for the step: even its initial rate makes the explicit
    /// integrator unstable once the stop is reached.
    #[error(
        "element '{element}': its bump stop (stop_k = {stop_k_n_m} N/m) is too stiff for time step {step_s} s: with the bodies it connects it needs time_step_s <= {} s (or a softer stop_k)",
        crate::format::significant(*limit_s, 4)
    )]
    StopTooStiff {
        /// The element.
        element: String,
        /// The stop's initial rate, N/m.
        stop_k_n_m: f64,
        /// The step asked for, s.
        step_s: f64,
        /// The largest step at which the stop is stable, s.
        limit_s: f64,
    },
    /// The excitation gives a plate a motion that is not finite.
    #[error(
        "the excitation moves plate '{plate}' by {value} at t = {time_s:.4} s: not a finite number"
    )]
    BadExcitation {
        /// The plate.
        plate: String,
        /// When, s.
        time_s: f64,
        /// The value.
        value: f64,
    },
    /// The static equilibrium is unstable: a weight carried above too soft a support
    /// topples (a negative stiffness from the preloads' geometry).
    #[error(
        "multibody model: the truck's static equilibrium is unstable (a mode grows at {rate_1_s:.3} 1/s, mostly body '{body}'): a weight above too soft a support topples; stiffen its mounts or lower it"
    )]
    Unstable {
        /// The body that moves most in the unstable mode.
        body: String,
        /// Its growth rate, 1/s.
        rate_1_s: f64,
    },
    /// The simulation diverged.
    #[error("multibody simulation diverged at t = {time_s:.4} s: {what} (body '{body}')")]
    Diverged {
        /// When, s.
        time_s: f64,
        /// Which body.
        body: String,
        /// What happened.
        what: String,
    },
    /// A run parameter is out of range.
    #[error("multibody simulation: {0}")]
    BadArgument(String),
    /// An element's co-simulation slave (an `fmu` element's FMU) failed or gave what
    /// cannot be a force.
    #[error("element '{element}': {problem}")]
    Controller {
        /// The element.
        element: String,
        /// What happened, naming the FMU.
        problem: String,
    },
    /// The run was asked to stop ([`crate::cancel::Cancel`]) before its end.
    #[error("multibody simulation: stopped at t = {time_s:.3} s, as asked")]
    Cancelled {
        /// When, s.
        time_s: f64,
    },
    /// The servo's position loop is too fast for the step.
    #[error(
        "time step {step_s} s is too large for the servo rig: its position loop (position_gain_1_s = {gain_1_s}) is sampled every step and needs time_step_s <= {} s",
        crate::format::significant(*limit_s, 4)
    )]
    ServoStepTooLarge {
        /// The step asked for, s.
        step_s: f64,
        /// The largest step for the loop, s.
        limit_s: f64,
        /// The loop's gain, 1/s.
        gain_1_s: f64,
    },
    /// A rig limit was exceeded with `on_limit = "abort"`.
    #[error("rig limit exceeded, run stopped (on_limit = \"abort\"): {0}")]
    RigLimit(String),
}

#[cfg(test)]
mod tests {
    use super::MultibodyError;

    #[test]
    fn a_step_limit_is_printed_with_its_significant_digits() {
        let e = MultibodyError::StepTooLarge {
            step_s: 0.002,
            limit_s: 2.5e-10,
            rate_1_s: 4e9,
            body: "cabin".into(),
            element: "cabin_mount_front_left".into(),
        };
        let text = e.to_string();
        assert!(text.contains("needs time_step_s <= 2.500e-10 s"), "{text}");
        let e = MultibodyError::StepUnstable {
            step_s: 0.004,
            radius: 1.02,
            limit_s: 0.00375,
            body: "chassis".into(),
        };
        assert!(e.to_string().contains("needs time_step_s <= 0.003750 s"));
    }
}
