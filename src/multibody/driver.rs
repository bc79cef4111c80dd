//! Driving a simulation: building it on a rig (the step checked against the stability
//! criterion and the servo loop), advancing it one physics step at a time
//! ([`Simulation::advance`]), reading it at the output rate ([`Simulation::observe`]),
//! and the shaker-rig run built from the two ([`Simulation::run`]); a co-simulation
//! drives the same two calls.

use rapier3d_f64::prelude::*;

use super::MultibodyError;
use super::energy::DivergenceMonitor;
use super::kinematics::{BodyNow, Design, ElementGeometry};
use super::model::MultibodyModel;
use super::monitor::{check_plates, stable_step_s};
use super::recorder::{Channels, PlateSample, Recorder};
use super::rig_coupling::SERVO_LOOP_STEP;
use super::sensors::Reading;
use super::simulation::{
    BodyPose, Frame, LiftOff, Monitors, MultibodyRun, Observation, RigRun, Simulation,
};
use super::state::State;
use super::world;
use crate::excitation::{Excitation, PlateMotion};
use crate::rig::{LimitMonitor, LimitSource, OnLimit, Rig, RigMode};
use crate::vehicle::{BodyRole, ElementRole, PerPlate, Plate};

/// How often a run looks whether it is asked to stop, steps (a few milliseconds of the
/// slowest truck).
pub const CANCEL_CHECK_STEPS: usize = 256;

impl Simulation {
    /// Builds rapier's world for a model at its design pose, at rest, on an ideal rig
    /// without limits.
    pub fn new(model: &MultibodyModel, dt_s: f64) -> Result<Self, MultibodyError> {
        let masses: Vec<f64> = model
            .plates
            .iter()
            .map(|p| {
                model
                    .bodies
                    .iter()
                    .find(|b| b.role == BodyRole::Plate(p))
                    .map_or(0.0, |b| b.mass_kg)
            })
            .collect();
        Self::on_rig(model, &Rig::ideal_unlimited(&model.plates, &masses), dt_s)
    }

    /// Builds rapier's world for a model on a rig: in servo mode each plate a dynamic
    /// body on a vertical prismatic joint to the ground, with its stroke's end stops, its
    /// actuator's force applied by the servo.
    pub fn on_rig(model: &MultibodyModel, rig: &Rig, dt_s: f64) -> Result<Self, MultibodyError> {
        Self::on_rig_shared(std::sync::Arc::new(model.clone()), rig, dt_s)
    }

    /// As [`Simulation::on_rig`], on a model shared with others (no copy of it).
    pub fn on_rig_shared(
        model: std::sync::Arc<MultibodyModel>,
        rig: &Rig,
        dt_s: f64,
    ) -> Result<Self, MultibodyError> {
        if !(dt_s.is_finite() && dt_s > 0.0) {
            return Err(MultibodyError::BadArgument(format!(
                "time step {dt_s} s must be positive and finite"
            )));
        }
        if dt_s > model.stable_step_s {
            return Err(MultibodyError::StepTooLarge {
                step_s: dt_s,
                limit_s: model.stable_step_s,
                rate_1_s: model.linearised.fastest_rate_1_s,
                body: model.linearised.fastest_body.clone(),
                element: model.linearised.fastest_element.clone(),
            });
        }
        if let Some(stop) = model.stiffest_stop(dt_s) {
            return Err(stop);
        }
        if rig.plates != model.plates || rig.actuators.len() != model.plates.len() {
            return Err(MultibodyError::BadArgument(format!(
                "the rig's plates ({}) are not the truck's ({})",
                rig.plates.names().join(", "),
                model.plates.names().join(", ")
            )));
        }
        let plate_body: PerPlate<Option<usize>> = std::array::from_fn(|k| {
            model
                .bodies
                .iter()
                .position(|b| b.role == BodyRole::Plate(Plate::at(k)))
        });
        let servo_plates: Vec<usize> = if rig.mode == RigMode::Servo {
            for a in &rig.actuators {
                let gain = a.servo.map_or(0.0, |s| s.parameters.position_gain_1_s);
                let limit = SERVO_LOOP_STEP * 1.0 / gain;
                if dt_s > limit * (1.0 + 1e-9) {
                    return Err(MultibodyError::ServoStepTooLarge {
                        step_s: dt_s,
                        limit_s: limit,
                        gain_1_s: gain,
                    });
                }
            }
            plate_body.iter().flatten().copied().collect()
        } else {
            Vec::new()
        };
        // After the servo's loop (a tighter limit on a rig in servo mode, and cheaper).
        if let Some(unstable) = model.unstable_step(dt_s) {
            return Err(unstable);
        }
        let world = world::build(&model, dt_s, rig, &servo_plates)?;
        let designs: Vec<Design> = model.bodies.iter().map(Design::of).collect();
        let geometry = model
            .elements
            .iter()
            .map(|e| ElementGeometry::of(e, &model.bodies))
            .collect();
        let law_state = model
            .elements
            .iter()
            .map(|e| vec![0.0; e.law.state_len()])
            .collect();
        let state = State::at_rest(
            designs.iter().map(BodyNow::at_design).collect(),
            model.elements.len(),
            law_state,
        );
        let moving = model
            .dynamic
            .iter()
            .copied()
            .chain(servo_plates.iter().copied())
            .collect();
        let controlled = super::controlled::Controlled::new(&model.elements, dt_s)?;
        Ok(Simulation {
            controlled,
            gyroscopic: model.effects.large_rotations,
            model,
            world,
            geometry,
            state,
            designs,
            monitors: Monitors {
                limits: LimitMonitor::new(&rig.plates, rig.limits(), LimitSource::Run),
                divergence: DivergenceMonitor::default(),
            },
            dt_s,
            rig: rig.clone(),
            plate_body,
            moving,
            servo_plates,
        })
    }

    /// The same simulation without the gyroscopic term of the Euler equations, with large
    /// rotations still on: to measure what the term does (it is part of `large_rotations`,
    /// and off with it).
    pub fn without_gyroscopic_term(mut self) -> Self {
        self.gyroscopic = false;
        self
    }

    /// The nonlinear effects it simulates.
    pub fn effects(&self) -> super::NonlinearEffects {
        self.model.effects
    }

    /// The physics step, s.
    pub fn time_step_s(&self) -> f64 {
        self.dt_s
    }

    /// The state: what has changed since the start.
    pub fn state(&self) -> &State {
        &self.state
    }

    /// Starts a body with a velocity (world axes: m/s, and rad/s about its CG) instead of
    /// at rest: for free-vibration and rigid-body studies.
    pub fn set_velocity(
        &mut self,
        body: &str,
        linear_m_s: [f64; 3],
        angular_rad_s: [f64; 3],
    ) -> Result<(), MultibodyError> {
        let i = self
            .model
            .bodies
            .iter()
            .position(|b| b.name == body && b.role.is_dynamic())
            .ok_or_else(|| {
                MultibodyError::BadArgument(format!("no body '{body}' that moves under forces"))
            })?;
        let (v, w) = (Vector::from(linear_m_s), Vector::from(angular_rad_s));
        let rb = &mut self.world.physics.bodies[self.world.handles[i]];
        rb.set_linvel(v, true);
        rb.set_angvel(w, true);
        let s = &mut self.state;
        s.previous_velocity[i] = (v, w);
        s.older_velocity[i] = (v, w);
        let b = &self.model.bodies[i];
        let wl = s.now[i].rotation.inverse() * w;
        s.initial_energy_j += 0.5 * b.mass_kg * v.length_squared()
            + 0.5 * wl.dot(self.world.inertia_local[i].body * wl);
        Ok(())
    }

    /// Advances one physics step with the plates' command at its start, `command`, and
    /// at its end, `next` (an ideal plate's acceleration is the central difference of its
    /// commanded velocity; a caller that holds the command over the step gives it twice).
    /// Watches the rig's limits (an `on_limit = "abort"` rig stops the run at the first)
    /// and the tyres' contact.
    pub fn advance(
        &mut self,
        command: &PerPlate<PlateMotion>,
        next: &PerPlate<PlateMotion>,
    ) -> Result<(), MultibodyError> {
        let t = self.state.steps as f64 * self.dt_s;
        let first = self.state.steps == 0;
        if first {
            check_plates(&self.model.plates, command, t)?;
            self.state.previous_command = *command;
        }
        check_plates(&self.model.plates, next, t + self.dt_s)?;
        let achieved = self.achieved(command);
        self.integrate(command)?;
        let previous = self.state.previous_command;
        let plates = self.plate_state(&achieved, (&previous, next), first);
        // In ideal mode the plates' motion is the command's, checked before the run: only
        // the force is new. Servo plates are watched in everything.
        let servo = self.rig.mode == RigMode::Servo;
        for (k, p) in plates.iter().enumerate().take(self.model.plates.len()) {
            let exceeded = self.monitors.limits.observe_some(
                k,
                t,
                [
                    Some(p.displacement_m),
                    Some(p.velocity_m_s),
                    Some(p.acceleration_m_s2),
                    Some(p.actuator_force_n),
                ],
                [servo, servo, servo, true],
            );
            if exceeded && self.rig.on_limit == OnLimit::Abort {
                let e = self
                    .monitors
                    .limits
                    .exceeded()
                    .into_iter()
                    .find(|e| e.plate == self.model.plates.name(Plate::at(k)))
                    .expect("a limit was exceeded");
                return Err(MultibodyError::RigLimit(e.describe()));
            }
        }
        for (k, el) in self.model.elements.iter().enumerate() {
            if el.role == ElementRole::Tyre
                && !self.state.elements[k].contact
                && self.state.lift_off[k].is_none()
            {
                self.state.lift_off[k] = Some(t);
            }
        }
        let s = &mut self.state;
        s.achieved = achieved;
        s.plates = plates;
        s.previous_command = *command;
        s.command = *command;
        Ok(())
    }

    /// Reads the truck after the last step, at that step's start: the bodies' velocities
    /// (the mean over the step) and accelerations (its change), the energy account and
    /// the plates; stops a run whose state is not finite, that has left the rig, or whose
    /// integrator created energy.
    pub fn observe(&mut self) -> Result<Observation, MultibodyError> {
        let dt = self.dt_s;
        let t = (self.state.steps.max(1) - 1) as f64 * dt;
        let n = self.model.bodies.len();
        let mut velocity = vec![(Vector::ZERO, Vector::ZERO); n];
        let mut acceleration = vec![(Vector::ZERO, Vector::ZERO); n];
        for (i, b) in self.model.bodies.iter().enumerate() {
            if b.role.is_dynamic() || self.servo_driven(i) {
                let rb = &self.world.physics.bodies[self.world.handles[i]];
                let (v0, w0) = self.state.previous_velocity[i];
                let (v1, w1) = (rb.linvel(), rb.angvel());
                velocity[i] = (0.5 * (v0 + v1), 0.5 * (w0 + w1));
                acceleration[i] = ((v1 - v0) / dt, (w1 - w0) / dt);
            } else {
                velocity[i] = (self.state.now[i].linvel, Vector::ZERO);
            }
        }
        self.check(t, &velocity)?;
        let energy = self.energy(&velocity);
        if let Some(what) = self.monitors.divergence.check(&energy) {
            return Err(MultibodyError::Diverged {
                time_s: t,
                body: self.most_energetic(&velocity),
                what: what + &self.diagnose(),
            });
        }
        let s = &self.state;
        Ok(Observation {
            time_s: t,
            velocity,
            acceleration,
            energy,
            plates: std::array::from_fn(|k| PlateSample::of(&s.plates[k], &s.command[k])),
        })
    }

    /// The sensors' reading of an observation.
    pub(crate) fn reading<'a>(&'a self, o: &'a Observation) -> Reading<'a> {
        Reading {
            now: &self.state.now,
            designs: &self.designs,
            velocity: &o.velocity,
            acceleration: &o.acceleration,
            elements: &self.state.elements,
            plates: &self.state.achieved,
            energy: &o.energy,
            large_rotations: self.model.effects.large_rotations,
        }
    }

    /// Runs the model from rest for `duration_s` on the excitation, recording every
    /// `output_every` steps, and the poses at `animation_every` steps (0: none).
    pub fn run(
        self,
        excitation: &Excitation,
        duration_s: f64,
        output_every: usize,
        animation_every: usize,
    ) -> Result<MultibodyRun, MultibodyError> {
        self.run_until_cancelled(excitation, duration_s, output_every, animation_every, None)
    }

    /// As [`Simulation::run`], stopping with [`MultibodyError::Cancelled`] within
    /// [`CANCEL_CHECK_STEPS`] steps of `cancel` being asked.
    pub fn run_until_cancelled(
        mut self,
        excitation: &Excitation,
        duration_s: f64,
        output_every: usize,
        animation_every: usize,
        cancel: Option<&crate::cancel::Cancel>,
    ) -> Result<MultibodyRun, MultibodyError> {
        let dt = self.dt_s;
        let steps = (duration_s / dt + 1e-9).floor() as usize;
        let every = output_every.max(1);
        let mut rec = Recorder::new(self.channels(), steps / every + 1);
        let mut frames = Vec::new();
        let mut command = excitation.plates_at(0.0);
        for n in 0..=steps {
            let t = n as f64 * dt;
            if n % CANCEL_CHECK_STEPS == 0 && crate::cancel::asked(cancel) {
                return Err(MultibodyError::Cancelled { time_s: t });
            }
            let next = excitation.plates_at(t + dt);
            if animation_every > 0 && n % animation_every == 0 {
                frames.push(Frame {
                    time_s: t,
                    poses: self.poses(&command),
                });
            }
            self.advance(&command, &next)?;
            if n % every == 0 {
                let o = self.observe()?;
                self.record(&mut rec, &o);
            }
            command = next;
        }
        Ok(self.finish(rec, frames, dt * every as f64))
    }

    /// The channels a run records, in order.
    pub fn channels(&self) -> Channels {
        Channels::new(
            &self.model.sensors,
            &self.model.elements,
            &self.model.plates,
        )
    }

    /// Every channel's value in an observation, in the order of `channels`.
    pub fn row(&self, channels: &Channels, o: &Observation, out: &mut Vec<f64>) {
        channels.row(&self.model.sensors, &self.reading(o), &o.plates, out);
    }

    /// Records an observation.
    pub fn record(&self, recorder: &mut Recorder, o: &Observation) {
        recorder.record(o.time_s, &self.model.sensors, &self.reading(o), o.plates);
    }

    /// The run so far: the series `recorder` took (`output_step_s` apart), the frames, the
    /// tyres' lift-off and what the rig did.
    pub fn finish(
        &self,
        recorder: Recorder,
        frames: Vec<Frame>,
        output_step_s: f64,
    ) -> MultibodyRun {
        let model = &self.model;
        let (series, achieved) = recorder.finish(&model.elements, output_step_s);
        let lift_off = model
            .elements
            .iter()
            .zip(&self.state.lift_off)
            .filter(|(e, _)| e.role == ElementRole::Tyre)
            .map(|(e, t)| {
                (
                    e.name.clone(),
                    LiftOff {
                        lifted: t.is_some(),
                        first_s: *t,
                    },
                )
            })
            .collect();
        let limits = &self.monitors.limits;
        MultibodyRun {
            series,
            lift_off,
            steps: self.state.steps,
            frames,
            rig: RigRun {
                peaks: (0..self.model.plates.len())
                    .map(|k| limits.peaks(k))
                    .collect(),
                limits_exceeded: limits.exceeded(),
                achieved,
            },
        }
    }

    /// Every body's pose before the coming step, the plates where `plates` put them.
    pub fn poses(&self, plates: &PerPlate<PlateMotion>) -> Vec<BodyPose> {
        self.model
            .bodies
            .iter()
            .enumerate()
            .map(|(i, b)| {
                let d = &self.designs[i];
                let (t, r) = if let BodyRole::Plate(p) = b.role
                    && !self.servo_driven(i)
                {
                    // Where the excitation puts the plate.
                    let z = plates[p.index()].displacement_m;
                    (d.origin + Vector::new(0.0, 0.0, z), d.rotation)
                } else if b.role == BodyRole::Ground {
                    (d.origin, d.rotation)
                } else {
                    let rb = &self.world.physics.bodies[self.world.handles[i]];
                    (rb.translation(), *rb.rotation())
                };
                BodyPose {
                    translation_m: [t.x, t.y, t.z],
                    rotation_xyzw: [r.x, r.y, r.z, r.w],
                }
            })
            .collect()
    }
}

impl MultibodyModel {
    /// The step's instability through the dampers, when the fastest rate's limit admits
    /// the step but the scheme on the linearised truck does not (`step_stability.rs`);
    /// checked only where `dt |lambda|_max` exceeds [`step_stability::SURELY_STABLE`].
    pub(crate) fn unstable_step(&self, dt_s: f64) -> Option<MultibodyError> {
        use super::step_stability as st;
        let lin = &self.linearised;
        if dt_s * lin.fastest_rate_1_s <= st::SURELY_STABLE {
            return None;
        }
        let a = st::amplification(&lin.mass, &lin.damping, &lin.stiffness, dt_s)?;
        let (radius, mu) = st::spectral_radius(&a);
        if radius <= 1.0 + st::RADIUS_TOLERANCE {
            return None;
        }
        let body = st::unstable_shape(&a, mu)
            .map(|q| lin.body_moving_most(&q, &self.bodies))
            .unwrap_or_default();
        Some(MultibodyError::StepUnstable {
            step_s: dt_s,
            radius,
            limit_s: st::largest_stable_step_s(&lin.mass, &lin.damping, &lin.stiffness, dt_s),
            body,
        })
    }

    /// The first element whose bump stop, at its initial rate, needs a smaller step than
    /// `dt_s` with the explicit integrator (by [`stable_step_s`], with the element's rate
    /// and its stop's rate on the reduced mass of its bodies).
    pub(crate) fn stiffest_stop(&self, dt_s: f64) -> Option<MultibodyError> {
        if !self.effects.bump_stops {
            return None;
        }
        self.elements.iter().find_map(|e| {
            let stop = e.law.stop()?;
            let k = e.law.vertical_tangent(e.preload.z).0;
            let omega = ((k + stop.stiffness_n_m) / self.reduced_mass_kg(e)).sqrt();
            let limit = stable_step_s(omega);
            (dt_s > limit).then(|| MultibodyError::StopTooStiff {
                element: e.name.clone(),
                stop_k_n_m: stop.stiffness_n_m,
                step_s: dt_s,
                limit_s: limit,
            })
        })
    }
}
