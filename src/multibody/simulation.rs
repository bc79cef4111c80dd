//! The changing state of the multibody truck (rapier's world, the element forces, the
//! energy account) and the run: step after step from rest, the sensors read at the output
//! rate, the poses at the animation rate, the divergence monitor watching.

use std::collections::BTreeMap;

use rapier3d_f64::prelude::*;

use super::MultibodyError;
use super::energy::{DivergenceMonitor, EnergyAccount};
use super::forces::{self, ElementNow};
use super::gyroscopic;
use super::kinematics::{BodyNow, Design, ElementGeometry};
use super::model::MultibodyModel;
use super::sensors::{Reading, Sensor};
use super::world::{self, World};
use crate::excitation::{Excitation, PlateMotion};
use crate::rig::{LimitMonitor, LimitSource, Rig, RigMode, ServoState};
use crate::series::{Series, names};
use crate::vehicle::{BodyRole, ElementRole, Plate};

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
    /// Per plate, the largest absolute displacement (m), velocity (m/s), acceleration
    /// (m/s^2) and actuator force (N) in the run.
    pub peaks: [[f64; 4]; 4],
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

/// A simulation of a model: the state that changes as it runs.
pub struct Simulation<'m> {
    model: &'m MultibodyModel,
    world: World,
    geometry: Vec<ElementGeometry>,
    designs: Vec<Design>,
    previous_velocity: Vec<(Vector, Vector)>,
    /// The velocity before that (two steps back), for the quadratic estimate.
    older_velocity: Vec<(Vector, Vector)>,
    now: Vec<BodyNow>,
    force: Vec<Vector>,
    torque: Vec<Vector>,
    elements_now: Vec<ElementNow>,
    /// Every element at the last step, for the work and dissipation over the step.
    previous_elements: Vec<ElementNow>,
    /// Each law's internal state.
    law_state: Vec<Vec<f64>>,
    dt_s: f64,
    steps: u64,
    /// Work done on the truck by the plates, J.
    input_work_j: f64,
    /// Energy dissipated by the elements, J.
    dissipated_j: f64,
    /// Whether the Euler equations' gyroscopic term is applied (with large rotations).
    gyroscopic: bool,
    /// Kinetic energy given by initial velocities, J.
    initial_energy_j: f64,
    /// The rig under the plates.
    rig: Rig,
    /// The model's body of each plate, in [`Plate::ALL`] order.
    plate_body: [Option<usize>; 4],
    /// Each servo's state (servo mode).
    servo: [Option<ServoState>; 4],
    /// The bodies rapier moves: the truck's and, in servo mode, the plates.
    moving: Vec<usize>,
}

impl std::fmt::Debug for Simulation<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Simulation")
            .field("dt_s", &self.dt_s)
            .field("steps", &self.steps)
            .field("bodies", &self.model.body_names())
            .finish()
    }
}

impl<'m> Simulation<'m> {
    /// Builds rapier's world for a model at its design pose, at rest, on an ideal rig
    /// without limits.
    pub fn new(model: &'m MultibodyModel, dt_s: f64) -> Result<Self, MultibodyError> {
        let masses = Plate::ALL.map(|p| {
            model
                .bodies
                .iter()
                .find(|b| b.role == BodyRole::Plate(p))
                .map_or(0.0, |b| b.mass_kg)
        });
        Self::on_rig(model, &Rig::ideal_unlimited(masses), dt_s)
    }

    /// Builds rapier's world for a model on a rig: in servo mode each plate a dynamic
    /// body on a vertical prismatic joint to the ground, with its stroke's end stops, its
    /// actuator's force applied by the servo.
    pub fn on_rig(model: &'m MultibodyModel, rig: &Rig, dt_s: f64) -> Result<Self, MultibodyError> {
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
        let plate_body = Plate::ALL.map(|p| {
            model
                .bodies
                .iter()
                .position(|b| b.role == BodyRole::Plate(p))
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
        let world = world::build(model, dt_s, rig, &servo_plates)?;
        let designs: Vec<Design> = model.bodies.iter().map(Design::of).collect();
        let geometry = model
            .elements
            .iter()
            .map(|e| ElementGeometry::of(e, &model.bodies))
            .collect();
        let n = model.bodies.len();
        Ok(Simulation {
            model,
            world,
            geometry,
            now: designs.iter().map(BodyNow::at_design).collect(),
            designs,
            previous_velocity: vec![(Vector::ZERO, Vector::ZERO); n],
            older_velocity: vec![(Vector::ZERO, Vector::ZERO); n],
            force: vec![Vector::ZERO; n],
            torque: vec![Vector::ZERO; n],
            elements_now: vec![ElementNow::default(); model.elements.len()],
            previous_elements: vec![ElementNow::default(); model.elements.len()],
            law_state: model
                .elements
                .iter()
                .map(|e| vec![0.0; e.law.state_len()])
                .collect(),
            dt_s,
            steps: 0,
            input_work_j: 0.0,
            dissipated_j: 0.0,
            gyroscopic: model.effects.large_rotations,
            initial_energy_j: 0.0,
            rig: rig.clone(),
            plate_body,
            servo: [None; 4],
            moving: model.dynamic.iter().copied().chain(servo_plates).collect(),
        })
    }

    /// Whether the plate of body `i` is moved by its servo (not by the command).
    fn servo_driven(&self, i: usize) -> bool {
        self.rig.mode == RigMode::Servo && self.plate_body.contains(&Some(i))
    }

    /// The same simulation without the gyroscopic term of the Euler equations, with large
    /// rotations still on: to measure what the term does (it is part of `large_rotations`,
    /// and off with it).
    pub fn without_gyroscopic_term(mut self) -> Self {
        self.gyroscopic = false;
        self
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
        self.previous_velocity[i] = (v, w);
        self.older_velocity[i] = (v, w);
        let b = &self.model.bodies[i];
        let wl = self.now[i].rotation.inverse() * w;
        self.initial_energy_j +=
            0.5 * b.mass_kg * v.length_squared() + 0.5 * wl.dot(self.world.inertia_local[i] * wl);
        Ok(())
    }

    /// Reads the bodies at the start of a step; the plates from the excitation (their
    /// analytic position and velocity, not rapier's lagging kinematic velocity).
    fn read_state(&mut self, plates: &[PlateMotion; 4]) {
        for (i, b) in self.model.bodies.iter().enumerate() {
            if let BodyRole::Plate(p) = b.role
                && !self.servo_driven(i)
            {
                let m = plates[p.index()];
                let o = self.designs[i].origin + Vector::new(0.0, 0.0, m.displacement_m);
                self.now[i] = BodyNow {
                    origin: o,
                    com: o,
                    linvel: Vector::new(0.0, 0.0, m.velocity_m_s),
                    ..self.now[i]
                };
                continue;
            }
            if b.role == BodyRole::Ground {
                continue;
            }
            let rb = &self.world.physics.bodies[self.world.handles[i]];
            let (v, w) = (rb.linvel(), rb.angvel());
            // Rapier's velocity after a step belongs to the middle of it (symplectic
            // Euler). The dampers need the velocity at the start of the next step: half a
            // step ahead of the last three, by quadratic extrapolation (weights 15/8,
            // -5/4, 3/8 for the velocities at 0, -1, -2 steps).
            let ((v1, w1), (v2, w2)) = match self.steps {
                0 => ((v, w), (v, w)),
                1 => (self.previous_velocity[i], self.previous_velocity[i]),
                _ => (self.previous_velocity[i], self.older_velocity[i]),
            };
            let (origin, rotation) = (rb.translation(), *rb.rotation());
            let matrix = Matrix::from_quat(rotation);
            self.now[i] = BodyNow {
                origin,
                rotation,
                matrix,
                com: origin + matrix * self.world.com_local[i],
                linvel: 1.875 * v - 1.25 * v1 + 0.375 * v2,
                angvel: 1.875 * w - 1.25 * w1 + 0.375 * w2,
            };
        }
    }

    /// Computes the element forces and hands them to rapier, with the servos' forces on
    /// their plates (each servo stepped with the command at the step's start).
    fn apply_elements(&mut self, commands: &[PlateMotion; 4]) {
        forces::apply(
            self.model,
            &self.geometry,
            &self.designs,
            &self.now,
            &mut self.law_state,
            &mut self.elements_now,
            &mut self.force,
            &mut self.torque,
        );
        for &i in &self.model.dynamic {
            let rb = &mut self.world.physics.bodies[self.world.handles[i]];
            // With large rotations, the Euler equations' gyroscopic term, applied as the
            // torque that gives rapier's explicit update the right angular velocity (see
            // `gyroscopic.rs` for why not rapier's own).
            let torque = if self.gyroscopic {
                gyroscopic::equivalent_torque(
                    rb.angvel(),
                    *rb.rotation(),
                    &self.world.inertia_local[i],
                    self.torque[i],
                    self.dt_s,
                )
            } else {
                self.torque[i]
            };
            rb.reset_forces(false);
            rb.reset_torques(false);
            rb.add_force(self.force[i], false);
            rb.add_torque(torque, false);
        }
        if self.rig.mode != RigMode::Servo {
            return;
        }
        let g = self.model.gravity_m_s2;
        for (k, body) in self.plate_body.iter().enumerate() {
            let (Some(i), Some(actuator)) = (*body, self.rig.actuators[k].servo) else {
                continue;
            };
            let mass = actuator.moving_mass_kg;
            // Rapier applies the plate's weight; the tyre's force is the elements'.
            let external = self.force[i].z - mass * g;
            let state = *self.servo[k].get_or_insert_with(|| actuator.at_rest(-external));
            let rb = &mut self.world.physics.bodies[self.world.handles[i]];
            let x = rb.translation().z - self.designs[i].origin.z;
            let v = rb.linvel().z;
            let next = actuator.step(
                &state,
                commands[k].displacement_m,
                commands[k].velocity_m_s,
                x,
                v,
                external,
                (
                    self.rig.actuators[k].limits.lower_m,
                    self.rig.actuators[k].limits.upper_m,
                ),
                self.dt_s,
            );
            self.servo[k] = Some(next);
            rb.reset_forces(false);
            rb.add_force(self.force[i] + Vector::new(0.0, 0.0, next.force_n), false);
        }
    }

    /// Advances one step, with the plates' motion at its start. The plates are
    /// kinematic bodies of the rig; nothing in rapier touches them (the tyres are our
    /// forces, fed the plates' analytic motion), so rapier is not told where they are
    /// every step: their pose is taken from the excitation when it is recorded.
    fn step(&mut self, plates: &[PlateMotion; 4]) {
        self.read_state(plates);
        self.apply_elements(plates);
        // Work and dissipation over the last step, by the trapezoidal rule in the
        // displacements (not in time), so that a plate that jumps within one step (a
        // replay with a step in it) is accounted for as the work of the force through the
        // jump.
        if self.steps > 0 {
            for (k, e) in self.model.elements.iter().enumerate() {
                let (now, was) = (&self.elements_now[k], &self.previous_elements[k]);
                self.input_work_j += now.plate_work_since(was);
                self.dissipated_j += now.dissipated_since(was, super::kinematics::vec(&e.preload));
            }
        }
        self.previous_elements.clone_from(&self.elements_now);
        for &i in &self.moving {
            let rb = &self.world.physics.bodies[self.world.handles[i]];
            self.older_velocity[i] = self.previous_velocity[i];
            self.previous_velocity[i] = (rb.linvel(), rb.angvel());
        }
        self.world.physics.step();
        self.steps += 1;
    }

    /// The energy account at the start of the last step, with `velocity` the bodies'
    /// velocities at that instant.
    fn energy(&self, velocity: &[(Vector, Vector)]) -> EnergyAccount {
        let g = self.model.gravity_m_s2;
        let (mut kinetic, mut gravity) = (0.0, 0.0);
        for &i in &self.model.dynamic {
            let b = &self.model.bodies[i];
            let (v, w) = velocity[i];
            let wl = self.now[i].rotation.inverse() * w;
            kinetic += 0.5 * b.mass_kg * v.length_squared()
                + 0.5 * wl.dot(self.world.inertia_local[i] * wl);
            gravity += b.mass_kg * g * (self.now[i].com.z - self.designs[i].com.z);
        }
        EnergyAccount {
            kinetic_j: kinetic,
            gravity_j: gravity,
            stored_j: self.elements_now.iter().map(|n| n.stored_j).sum(),
            elastic_j: self.elements_now.iter().map(|n| n.elastic_j).sum(),
            input_work_j: self.input_work_j,
            dissipated_j: self.dissipated_j,
            initial_j: self.initial_energy_j,
        }
    }

    /// Runs the model from rest for `duration_s` on the excitation, recording every
    /// `output_every` steps, and the poses at `animation_every` steps (0: none).
    pub fn run(
        mut self,
        excitation: &Excitation,
        duration_s: f64,
        output_every: usize,
        animation_every: usize,
    ) -> Result<MultibodyRun, MultibodyError> {
        let dt = self.dt_s;
        let steps = (duration_s / dt + 1e-9).floor() as usize;
        let every = output_every.max(1);
        let n_out = steps / every + 1;
        let model = self.model;
        let mut rec = Recorder::new(&model.sensors, n_out);
        let mut plate_rec = PlateRecorder::new(n_out);
        let mut lift_off: Vec<Option<f64>> = vec![None; model.elements.len()];
        let mut frames = Vec::new();
        let mut vel = vec![(Vector::ZERO, Vector::ZERO); model.bodies.len()];
        let mut acc = vec![(Vector::ZERO, Vector::ZERO); model.bodies.len()];
        let mut monitor = DivergenceMonitor::default();
        let mut limits = LimitMonitor::new(self.rig.limits(), LimitSource::Run);
        let mut command = excitation.plates_at(0.0);
        check_plates(&command, 0.0)?;
        let mut previous = command;
        for n in 0..=steps {
            let t = n as f64 * dt;
            let next = excitation.plates_at(t + dt);
            check_plates(&next, t + dt)?;
            let achieved_before = self.achieved(&command);
            if animation_every > 0 && n % animation_every == 0 {
                frames.push(Frame {
                    time_s: t,
                    poses: self.poses(&command),
                });
            }
            self.step(&command);
            let plates = self.plate_state(&achieved_before, (&previous, &next), n == 0);
            // In ideal mode the plates' motion is the command's, checked before the run:
            // only the force is new. Servo plates are watched in everything.
            let servo = self.rig.mode == RigMode::Servo;
            for (k, p) in plates.iter().enumerate() {
                let first = limits.observe_some(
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
                if first && self.rig.on_limit == crate::rig::OnLimit::Abort {
                    let e = limits
                        .exceeded()
                        .into_iter()
                        .find(|e| e.plate == Plate::ALL[k].as_str())
                        .expect("a limit was exceeded");
                    return Err(MultibodyError::RigLimit(e.describe()));
                }
            }
            for (k, el) in model.elements.iter().enumerate() {
                if el.role == ElementRole::Tyre
                    && !self.elements_now[k].contact
                    && lift_off[k].is_none()
                {
                    lift_off[k] = Some(t);
                }
            }
            if n % every == 0 {
                // Velocity at t is the mean over the step; acceleration the change.
                for (i, b) in model.bodies.iter().enumerate() {
                    if b.role.is_dynamic() || self.servo_driven(i) {
                        let rb = &self.world.physics.bodies[self.world.handles[i]];
                        let (v0, w0) = self.previous_velocity[i];
                        let (v1, w1) = (rb.linvel(), rb.angvel());
                        vel[i] = (0.5 * (v0 + v1), 0.5 * (w0 + w1));
                        acc[i] = ((v1 - v0) / dt, (w1 - w0) / dt);
                    } else {
                        vel[i] = (self.now[i].linvel, Vector::ZERO);
                    }
                }
                self.check(t, &vel)?;
                let energy = self.energy(&vel);
                if let Some(what) = monitor.check(&energy) {
                    return Err(MultibodyError::Diverged {
                        time_s: t,
                        body: self.most_energetic(&vel),
                        what: what + &self.diagnose(),
                    });
                }
                rec.record(
                    t,
                    &Reading {
                        now: &self.now,
                        designs: &self.designs,
                        velocity: &vel,
                        acceleration: &acc,
                        elements: &self.elements_now,
                        plates: &achieved_before,
                        energy: &energy,
                        large_rotations: model.effects.large_rotations,
                    },
                );
                plate_rec.record(&plates, &command);
            }
            previous = command;
            command = next;
        }
        let mut series = rec.finish();
        super::sensors::add_group_channels(&mut series, &model.elements);
        let achieved = plate_rec.finish(&mut series, dt * every as f64);
        let lift_off = model
            .elements
            .iter()
            .zip(&lift_off)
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
        Ok(MultibodyRun {
            series,
            lift_off,
            steps: self.steps,
            frames,
            rig: RigRun {
                peaks: std::array::from_fn(|k| limits.peaks(k)),
                limits_exceeded: limits.exceeded(),
                achieved,
            },
        })
    }

    /// The plates' motion at the start of the coming step: the command's in ideal mode,
    /// rapier's bodies' in servo mode.
    fn achieved(&self, command: &[PlateMotion; 4]) -> [PlateMotion; 4] {
        let mut out = *command;
        for (k, body) in self.plate_body.iter().enumerate() {
            if let Some(i) = *body
                && self.servo_driven(i)
            {
                let rb = &self.world.physics.bodies[self.world.handles[i]];
                out[k] = PlateMotion {
                    displacement_m: rb.translation().z - self.designs[i].origin.z,
                    velocity_m_s: rb.linvel().z,
                };
            }
        }
        out
    }

    /// What each plate and its actuator did over the step just taken, from its start:
    /// in ideal mode the command's motion (acceleration by central difference of its
    /// velocity) and the force that makes it; in servo mode the plate body's motion
    /// (velocity the mean over the step, acceleration its change) and the servo's force.
    /// The load cell's force is the actuator's less the plate's mass times its
    /// acceleration and gravity: the wheel's load on the plate.
    fn plate_state(
        &self,
        before: &[PlateMotion; 4],
        (previous, next): (&[PlateMotion; 4], &[PlateMotion; 4]),
        first: bool,
    ) -> [PlateState; 4] {
        let dt = self.dt_s;
        let g = self.model.gravity_m_s2;
        std::array::from_fn(|k| {
            let mass = self.rig.actuators[k].moving_mass_kg;
            let Some(i) = self.plate_body[k] else {
                return PlateState::default();
            };
            let wheel_n = -self.force[i].z;
            if self.servo_driven(i) {
                let rb = &self.world.physics.bodies[self.world.handles[i]];
                let v0 = self.previous_velocity[i].0.z;
                let v1 = rb.linvel().z;
                let a = (v1 - v0) / dt;
                let force = self.servo[k].map_or(0.0, |s| s.force_n);
                PlateState {
                    displacement_m: before[k].displacement_m,
                    velocity_m_s: 0.5 * (v0 + v1),
                    acceleration_m_s2: a,
                    actuator_force_n: force,
                    load_cell_n: force - mass * (a + g),
                }
            } else {
                let a = if first {
                    (next[k].velocity_m_s - before[k].velocity_m_s) / dt
                } else {
                    (next[k].velocity_m_s - previous[k].velocity_m_s) / (2.0 * dt)
                };
                PlateState {
                    displacement_m: before[k].displacement_m,
                    velocity_m_s: before[k].velocity_m_s,
                    acceleration_m_s2: a,
                    actuator_force_n: mass * (a + g) + wheel_n,
                    load_cell_n: wheel_n,
                }
            }
        })
    }

    /// Why a run diverged, as far as the elements tell: the stops that are engaged with a
    /// rate too stiff for the step.
    fn diagnose(&self) -> String {
        let mut causes = Vec::new();
        for (k, e) in self.model.elements.iter().enumerate() {
            let Some(travel) = e.law.travel_m() else {
                continue;
            };
            let Some(stop_k) = e.law.get("stop_k").filter(|k| *k > 0.0) else {
                continue;
            };
            let stop = crate::elements::ProgressiveStop {
                travel_m: travel,
                stiffness_n_m: stop_k,
                progression_m: e.law.get("stop_progression_m").unwrap_or(0.01),
            };
            let ext = self.elements_now[k].extension_m;
            let rate = stop.rate_n_m(ext);
            if rate <= 0.0 {
                continue;
            }
            let m = self.model.reduced_mass_kg(e);
            let k_el = e.law.vertical_tangent(e.preload.z).0;
            let limit = 2.0 / ((k_el + rate) / m).sqrt();
            if self.dt_s > 0.5 * limit {
                causes.push(format!(
                    "element '{}' is {:.1} mm into its bump stop, whose rate there ({rate:.3e} N/m) needs time_step_s <= {:.5} s",
                    e.name,
                    1e3 * (ext.abs() - travel),
                    0.5 * limit
                ));
            }
        }
        if causes.is_empty() {
            String::new()
        } else {
            format!("; {}", causes.join("; "))
        }
    }

    /// The body with the most kinetic energy (where a divergence shows first).
    fn most_energetic(&self, velocity: &[(Vector, Vector)]) -> String {
        let m = self.model;
        m.dynamic
            .iter()
            .max_by(|a, b| {
                let ke = |i: usize| m.bodies[i].mass_kg * velocity[i].0.length_squared();
                ke(**a).total_cmp(&ke(**b))
            })
            .map(|&i| m.bodies[i].name.clone())
            .unwrap_or_default()
    }

    fn poses(&self, plates: &[PlateMotion; 4]) -> Vec<BodyPose> {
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

    /// Stops a run whose state is not finite or that has left the rig.
    fn check(&self, t: f64, vel: &[(Vector, Vector)]) -> Result<(), MultibodyError> {
        for &i in &self.model.dynamic {
            let b = &self.now[i];
            let d = &self.designs[i];
            let name = &self.model.bodies[i].name;
            let finite = b.origin.is_finite()
                && b.rotation.is_finite()
                && vel[i].0.is_finite()
                && vel[i].1.is_finite();
            if !finite {
                return Err(MultibodyError::Diverged {
                    time_s: t,
                    body: name.clone(),
                    what: "its state is not finite".into(),
                });
            }
            let Some((max_m, max_rad)) = self.model.excursion_limits else {
                continue;
            };
            let moved = (b.origin - d.origin).length();
            // sin(angle / 2) is the norm of the quaternion's vector part.
            let r = b.rotation * d.rotation.inverse();
            let half_sin = (r.x * r.x + r.y * r.y + r.z * r.z).sqrt();
            if moved > max_m || half_sin > (0.5 * max_rad).sin() {
                let turned = 2.0 * half_sin.min(1.0).asin();
                return Err(MultibodyError::Diverged {
                    time_s: t,
                    body: name.clone(),
                    what: format!(
                        "it moved {moved:.2} m and turned {turned:.2} rad from its design pose"
                    ),
                });
            }
        }
        Ok(())
    }
}

/// Refuses a plate motion that is not finite (an excitation that produced NaN).
fn check_plates(plates: &[PlateMotion; 4], t: f64) -> Result<(), MultibodyError> {
    for p in Plate::ALL {
        let m = plates[p.index()];
        for value in [m.displacement_m, m.velocity_m_s] {
            if !value.is_finite() {
                return Err(MultibodyError::BadExcitation {
                    plate: p.as_str().to_string(),
                    time_s: t,
                    value,
                });
            }
        }
    }
    Ok(())
}

/// Collects the sensors' channels at the output rate.
struct Recorder<'a> {
    sensors: &'a [Sensor],
    values: Vec<Vec<f64>>,
    time_s: Vec<f64>,
}

impl<'a> Recorder<'a> {
    fn new(sensors: &'a [Sensor], n: usize) -> Self {
        Recorder {
            sensors,
            values: sensors.iter().map(|_| Vec::with_capacity(n)).collect(),
            time_s: Vec::with_capacity(n),
        }
    }

    fn record(&mut self, t: f64, r: &Reading) {
        self.time_s.push(t);
        for (s, col) in self.sensors.iter().zip(self.values.iter_mut()) {
            col.push(s.read(r));
        }
    }

    fn finish(self) -> Series {
        let mut s = Series {
            time_s: self.time_s,
            ..Series::default()
        };
        for (sensor, values) in self.sensors.iter().zip(self.values) {
            s.push(sensor.name.clone(), values);
        }
        s
    }
}

/// What one plate and its actuator did at one instant.
#[derive(Debug, Clone, Copy, Default)]
struct PlateState {
    displacement_m: f64,
    velocity_m_s: f64,
    acceleration_m_s2: f64,
    actuator_force_n: f64,
    load_cell_n: f64,
}

/// The steps between the servo loop's sampling and its gain: `K_p dt` at most this keeps
/// the sampled loop's lag at its crossover (about `K_p dt / 2` rad) within 7 degrees.
pub(crate) const SERVO_LOOP_STEP: f64 = 0.25;

/// Collects the plates' channels at the output rate.
struct PlateRecorder {
    values: [Vec<[f64; 7]>; 4],
}

impl PlateRecorder {
    fn new(n: usize) -> Self {
        PlateRecorder {
            values: std::array::from_fn(|_| Vec::with_capacity(n)),
        }
    }

    fn record(&mut self, plates: &[PlateState; 4], command: &[PlateMotion; 4]) {
        for k in 0..4 {
            let p = &plates[k];
            self.values[k].push([
                p.velocity_m_s,
                p.acceleration_m_s2,
                p.load_cell_n,
                p.actuator_force_n,
                command[k].displacement_m,
                command[k].displacement_m - p.displacement_m,
                p.displacement_m,
            ]);
        }
    }

    /// Adds the plates' channels (the displacement is a sensor's) and returns the
    /// achieved motion.
    fn finish(self, series: &mut Series, step_s: f64) -> crate::excitation::PlateSamples {
        let n = self.values[0].len();
        for (k, p) in Plate::ALL.iter().enumerate() {
            let col = |c: usize| self.values[k].iter().map(|v| v[c]).collect::<Vec<f64>>();
            let name = p.as_str();
            series.push(names::plate_velocity(name), col(0));
            series.push(names::plate_acceleration(name), col(1));
            series.push(names::plate_force(name), col(2));
            series.push(names::plate_actuator_force(name), col(3));
            series.push(names::plate_command(name), col(4));
            series.push(names::plate_tracking_error(name), col(5));
        }
        crate::excitation::PlateSamples {
            step_s,
            displacement_m: (0..n)
                .map(|i| std::array::from_fn(|k| self.values[k][i][6]))
                .collect(),
            velocity_m_s: (0..n)
                .map(|i| std::array::from_fn(|k| self.values[k][i][0]))
                .collect(),
        }
    }
}
