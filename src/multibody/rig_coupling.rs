//! The rig under the truck: in ideal mode the plates move as commanded (kinematic
//! bodies); in servo mode each plate is a body driven by its servo-hydraulic actuator,
//! stepped with the command at each step's start. What each plate and its actuator did
//! over a step, and the load cell's force.

use rapier3d_f64::prelude::*;

use super::simulation::Simulation;
use super::state::PlateState;
use crate::excitation::PlateMotion;
use crate::vehicle::PerPlate;

/// The steps between the servo loop's sampling and its gain: `K_p dt` at most this keeps
/// the sampled loop's lag at its crossover (about `K_p dt / 2` rad) within 7 degrees.
pub(crate) const SERVO_LOOP_STEP: f64 = 0.25;

impl Simulation {
    /// Whether the plate of body `i` is moved by its servo (not by the command).
    pub(crate) fn servo_driven(&self, i: usize) -> bool {
        self.servo_plates.contains(&i)
    }

    /// Steps each servo with the command at the step's start and adds its force to its
    /// plate's (servo mode).
    pub(crate) fn apply_servos(&mut self, commands: &PerPlate<PlateMotion>) {
        if self.servo_plates.is_empty() {
            return;
        }
        let g = self.model.gravity_m_s2;
        for (k, body) in self.plate_body.iter().enumerate() {
            let servo = self.rig.actuators.get(k).and_then(|a| a.servo);
            let (Some(i), Some(actuator)) = (*body, servo) else {
                continue;
            };
            let mass = actuator.moving_mass_kg;
            let force = self.state.force[i];
            // Rapier applies the plate's weight; the tyre's force is the elements'.
            let external = force.z - mass * g;
            let state = *self.state.servo[k].get_or_insert_with(|| actuator.at_rest(-external));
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
            self.state.servo[k] = Some(next);
            rb.reset_forces(false);
            rb.add_force(force + Vector::new(0.0, 0.0, next.force_n), false);
        }
    }

    /// The plates' motion at the start of the coming step: the command's in ideal mode,
    /// rapier's bodies' in servo mode.
    pub(crate) fn achieved(&self, command: &PerPlate<PlateMotion>) -> PerPlate<PlateMotion> {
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
    pub(crate) fn plate_state(
        &self,
        before: &PerPlate<PlateMotion>,
        (previous, next): (&PerPlate<PlateMotion>, &PerPlate<PlateMotion>),
        first: bool,
    ) -> PerPlate<PlateState> {
        let dt = self.dt_s;
        let g = self.model.gravity_m_s2;
        std::array::from_fn(|k| {
            let (Some(i), Some(actuator)) = (self.plate_body[k], self.rig.actuators.get(k)) else {
                return PlateState::default();
            };
            let mass = actuator.moving_mass_kg;
            let wheel_n = -self.state.force[i].z;
            if self.servo_driven(i) {
                let rb = &self.world.physics.bodies[self.world.handles[i]];
                let v0 = self.state.previous_velocity[i].0.z;
                let v1 = rb.linvel().z;
                let a = (v1 - v0) / dt;
                let force = self.state.servo[k].map_or(0.0, |s| s.force_n);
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
}
