//! One physics step: the bodies read from rapier (the plates from the command), every
//! element's force evaluated and handed to rapier with the gyroscopic term, the servos'
//! forces on their plates, the energy account advanced, and rapier's step (symplectic
//! Euler, one substep).

use rapier3d_f64::prelude::*;

use super::forces;
use super::gyroscopic;
use super::kinematics::BodyNow;
use super::simulation::Simulation;
use super::step_stability::DAMPER_VELOCITY_WEIGHTS;
use crate::excitation::PlateMotion;
use crate::vehicle::{BodyRole, PerPlate};

impl Simulation {
    /// Reads the bodies at the start of a step; the plates from the excitation (their
    /// analytic position and velocity, not rapier's lagging kinematic velocity).
    fn read_state(&mut self, plates: &PerPlate<PlateMotion>) {
        let s = &mut self.state;
        for (i, b) in self.model.bodies.iter().enumerate() {
            if let BodyRole::Plate(p) = b.role
                && !self.servo_plates.contains(&i)
            {
                let m = plates[p.index()];
                let o = self.designs[i].origin + Vector::new(0.0, 0.0, m.displacement_m);
                s.now[i] = BodyNow {
                    origin: o,
                    com: o,
                    linvel: Vector::new(0.0, 0.0, m.velocity_m_s),
                    ..s.now[i]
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
            // -5/4, 3/8 for the velocities at 0, -1, -2 steps; `step_stability.rs` says
            // what this costs in stability).
            let c = DAMPER_VELOCITY_WEIGHTS;
            let ((v1, w1), (v2, w2)) = match s.steps {
                0 => ((v, w), (v, w)),
                1 => (s.previous_velocity[i], s.previous_velocity[i]),
                _ => (s.previous_velocity[i], s.older_velocity[i]),
            };
            let (origin, rotation) = (rb.translation(), *rb.rotation());
            let matrix = Matrix::from_quat(rotation);
            s.now[i] = BodyNow {
                origin,
                rotation,
                matrix,
                com: origin + matrix * self.world.com_local[i],
                linvel: c[0] * v + c[1] * v1 + c[2] * v2,
                angvel: c[0] * w + c[1] * w1 + c[2] * w2,
            };
        }
    }

    /// Computes the element forces and hands them to rapier, with the servos' forces on
    /// their plates (each servo stepped with the command at the step's start).
    fn apply_elements(
        &mut self,
        commands: &PerPlate<PlateMotion>,
    ) -> Result<(), super::MultibodyError> {
        let s = &mut self.state;
        let (step, dt) = (s.steps, self.dt_s);
        let controlled = &mut self.controlled;
        forces::apply(
            &self.model,
            &self.geometry,
            &self.designs,
            &s.now,
            &mut s.law_state,
            &mut s.elements,
            &mut s.force,
            &mut s.torque,
            dt,
            &mut |k, x, held| controlled.exchange(k, step, dt, x, held),
        )?;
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
                    s.torque[i],
                    self.dt_s,
                )
            } else {
                s.torque[i]
            };
            rb.reset_forces(false);
            rb.reset_torques(false);
            rb.add_force(s.force[i], false);
            rb.add_torque(torque, false);
        }
        self.apply_servos(commands);
        Ok(())
    }

    /// Advances rapier's world one step, with the plates' motion at its start. The plates
    /// are kinematic bodies of the rig; nothing in rapier touches them (the tyres are our
    /// forces, fed the plates' analytic motion), so rapier is not told where they are
    /// every step: their pose is taken from the excitation when it is recorded.
    pub(crate) fn integrate(
        &mut self,
        plates: &PerPlate<PlateMotion>,
    ) -> Result<(), super::MultibodyError> {
        self.read_state(plates);
        self.apply_elements(plates)?;
        let s = &mut self.state;
        // Work and dissipation over the last step, by the trapezoidal rule in the
        // displacements (not in time), so that a plate that jumps within one step (a
        // replay with a step in it) is accounted for as the work of the force through the
        // jump.
        if s.steps > 0 {
            for (k, e) in self.model.elements.iter().enumerate() {
                let (now, was) = (&s.elements[k], &s.previous_elements[k]);
                s.input_work_j += now.plate_work_since(was);
                s.dissipated_j += now.dissipated_since(was, super::kinematics::vec(&e.preload));
            }
        }
        s.previous_elements.clone_from(&s.elements);
        for &i in &self.moving {
            let rb = &self.world.physics.bodies[self.world.handles[i]];
            s.older_velocity[i] = s.previous_velocity[i];
            s.previous_velocity[i] = (rb.linvel(), rb.angvel());
        }
        self.world.physics.step();
        s.steps += 1;
        Ok(())
    }
}
