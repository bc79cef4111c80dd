//! The changing state of the multibody truck: rapier's sets, the step, the force
//! elements applied as user forces, the sensors, and the checks that stop a run that
//! diverges.

use std::collections::BTreeMap;

use nalgebra::{UnitQuaternion, Vector3 as NVector3};
use rapier3d_f64::prelude::*;

use super::MultibodyError;
use super::energy::{DivergenceMonitor, EnergyAccount};
use super::gyroscopic;
use super::model::{ElementModel, Mount, MultibodyModel};
use crate::excitation::{Excitation, PlateMotion};
use crate::series::{Series, names};
use crate::vehicle::{BodyRole, ElementRole, Plate};

fn vec(n: &NVector3<f64>) -> Vector {
    Vector::new(n.x, n.y, n.z)
}

fn rot(u: &UnitQuaternion<f64>) -> Rotation {
    Rotation::from_xyzw(u.i, u.j, u.k, u.w)
}

/// A body that moves farther than this from its design position has left the rig, m.
const MAX_DISPLACEMENT_M: f64 = 2.0;
/// ... or turns more than about 0.6 rad (sin(0.3) of a quaternion's half angle).
const MAX_HALF_SIN_TURN: f64 = 0.2955;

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
    /// Series at the output rate (the channel names of [`names`], plus 3D channels).
    pub series: Series,
    /// Per tyre element.
    pub lift_off: BTreeMap<String, LiftOff>,
    /// Physics steps taken.
    pub steps: u64,
    /// Poses of every body at the animation rate.
    pub frames: Vec<Frame>,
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

/// Kinematic state of one body at the start of a step.
#[derive(Debug, Clone, Copy)]
struct BodyNow {
    origin: Vector,
    rotation: Rotation,
    /// `rotation` as a matrix (cheaper to apply to many vectors).
    matrix: Matrix,
    com: Vector,
    linvel: Vector,
    angvel: Vector,
}

/// Per element, precomputed geometry.
#[derive(Debug, Clone, Copy)]
struct ElementGeometry {
    child_local: Vector,
    parent_local: Vector,
    design_offset: Vector,
    child_arm_origin: Vector,
    parent_arm_origin: Vector,
    child_arm_com: Vector,
    parent_arm_com: Vector,
    parent_rotation0: Rotation,
}

/// What one element does at one instant.
#[derive(Debug, Clone, Copy, Default)]
struct ElementNow {
    /// Extension from the design length, m.
    extension_m: f64,
    /// Total force along the element (compression positive), N.
    compression_n: f64,
    /// Whether a tyre touches its plate.
    contact: bool,
    /// Elastic energy of the deflection from the static state (without the preload's
    /// part), J.
    elastic_j: f64,
    /// Stored energy with the preload's part, `-P . d + d^T K d / 2 + V_stop`, J.
    stored_j: f64,
    /// Its deflection in its own axes (the parent's), m (twist about x for a torsion
    /// bar, rad).
    delta: Vector,
    /// The non-conservative part of its force, `f_elastic - f`, in the same axes: the
    /// damping force (and, for a lifted tyre, what its elastic force could not hold), N.
    dissipative_n: Vector,
    /// Vertical force on the truck through it from a plate (tyres), N.
    plate_force_n: f64,
    /// The plate's displacement (tyres), m.
    plate_z_m: f64,
}

/// A simulation of a model: the state that changes as it runs.
pub struct Simulation<'m> {
    model: &'m MultibodyModel,
    world: PhysicsWorld,
    handles: Vec<RigidBodyHandle>,
    geometry: Vec<ElementGeometry>,
    origin0: Vec<Vector>,
    rotation0: Vec<Rotation>,
    com0: Vec<Vector>,
    inertia_local: Vec<Matrix>,
    /// CG in the link frame (rapier computes its world CG only inside a step).
    com_local: Vec<Vector>,
    previous_velocity: Vec<(Vector, Vector)>,
    /// The velocity before that (two steps back), for the quadratic estimate.
    older_velocity: Vec<(Vector, Vector)>,
    now: Vec<BodyNow>,
    force: Vec<Vector>,
    torque: Vec<Vector>,
    elements_now: Vec<ElementNow>,
    dt_s: f64,
    steps: u64,
    /// Work done on the truck by the plates, J (trapezoidal rule over the steps).
    input_work_j: f64,
    /// Energy dissipated by the dampers, J (trapezoidal rule).
    dissipated_j: f64,
    /// Energy released or taken up at once by tyres leaving or landing on their plates, J.
    jump_dissipated_j: f64,
    /// Every element at the last step, for the work and dissipation over the step.
    previous_elements: Vec<ElementNow>,
    /// Whether the Euler equations' gyroscopic term is applied (with large rotations).
    gyroscopic: bool,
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
    /// Builds rapier's world for a model at its design pose, at rest.
    pub fn new(model: &'m MultibodyModel, dt_s: f64) -> Result<Self, MultibodyError> {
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
        let mut world = PhysicsWorld {
            gravity: Vector::new(0.0, 0.0, -model.gravity_m_s2),
            ..PhysicsWorld::default()
        };
        world.integration_parameters.dt = dt_s;
        world.integration_parameters.num_solver_iterations = 1;
        // No colliders, so no continuous collision detection: rapier then skips its CCD
        // bookkeeping for every body.
        world.integration_parameters.max_ccd_substeps = 0;

        let mut handles = Vec::with_capacity(model.bodies.len());
        let mut inertia_local = Vec::with_capacity(model.bodies.len());
        let mut com_local = Vec::with_capacity(model.bodies.len());
        for b in &model.bodies {
            let r0 = b.rotation;
            let local_com = r0.inverse() * (b.cg - b.origin);
            let local_inertia = r0.inverse().to_rotation_matrix().matrix()
                * b.inertia_world
                * r0.to_rotation_matrix().matrix();
            let m = local_inertia;
            let inertia = Matrix::from_cols(
                Vector::new(m[(0, 0)], m[(1, 0)], m[(2, 0)]),
                Vector::new(m[(0, 1)], m[(1, 1)], m[(2, 1)]),
                Vector::new(m[(0, 2)], m[(1, 2)], m[(2, 2)]),
            );
            inertia_local.push(inertia);
            com_local.push(vec(&local_com));
            let pose = Pose::from_parts(vec(&b.origin), rot(&r0));
            let builder = if b.role.is_dynamic() {
                let mut rb = RigidBodyBuilder::dynamic()
                    .pose(pose)
                    .additional_mass_properties(MassProperties::with_inertia_matrix(
                        vec(&local_com),
                        b.mass_kg,
                        inertia,
                    ))
                    .can_sleep(false)
                    // The gyroscopic term is applied by truckride (`gyroscopic.rs`), when
                    // large rotations are on: rapier's own lets a tumbling body's angular
                    // momentum drift.
                    .gyroscopic_forces_enabled(false)
                    .linear_damping(0.0)
                    .angular_damping(0.0);
                if let Mount::Free { locked_roll: true } = b.mount {
                    rb = rb.enabled_rotations(false, true, true);
                }
                rb
            } else if b.role == BodyRole::Ground {
                // The ground never moves and nothing in rapier touches it: it stays out of
                // rapier's world (it would cost a body in every step).
                handles.push(RigidBodyHandle::invalid());
                continue;
            } else {
                RigidBodyBuilder::kinematic_position_based().pose(pose)
            };
            handles.push(world.bodies.insert(builder.build()));
        }
        for &i in &model.dynamic {
            let b = &model.bodies[i];
            let Mount::Guided {
                parent,
                free_translations,
                free_rotations,
                joint_point,
            } = &b.mount
            else {
                continue;
            };
            let p = &model.bodies[*parent];
            let anchor1 = vec(&(p.rotation.inverse() * (joint_point - p.origin)));
            let anchor2 = vec(&(b.rotation.inverse() * (joint_point - b.origin)));
            let to_parent = |a: &NVector3<f64>| vec(&(p.rotation.inverse() * a));
            let joint: GenericJoint = match (
                free_translations.as_slice(),
                free_rotations.as_slice(),
            ) {
                ([axis], []) => PrismaticJointBuilder::new(to_parent(axis))
                    .local_anchor1(anchor1)
                    .local_anchor2(anchor2)
                    .build()
                    .into(),
                ([], [axis]) => RevoluteJointBuilder::new(to_parent(axis))
                    .local_anchor1(anchor1)
                    .local_anchor2(anchor2)
                    .build()
                    .into(),
                (lin, ang) => {
                    // Free axes along the parent's own axes.
                    let mut locked = JointAxesMask::LOCKED_FIXED_AXES;
                    let principal = |a: &NVector3<f64>| -> Result<usize, MultibodyError> {
                        let l = p.rotation.inverse() * a;
                        (0..3).find(|&k| (l[k].abs() - 1.0).abs() < 1e-9).ok_or_else(|| {
                            MultibodyError::Build {
                                problem: format!(
                                    "the guide of '{}' frees an axis that is not one of '{}''s own axes",
                                    b.name, p.name
                                ),
                            }
                        })
                    };
                    let lin_masks = [
                        JointAxesMask::LIN_X,
                        JointAxesMask::LIN_Y,
                        JointAxesMask::LIN_Z,
                    ];
                    let ang_masks = [
                        JointAxesMask::ANG_X,
                        JointAxesMask::ANG_Y,
                        JointAxesMask::ANG_Z,
                    ];
                    for a in lin {
                        locked.remove(lin_masks[principal(a)?]);
                    }
                    for a in ang {
                        locked.remove(ang_masks[principal(a)?]);
                    }
                    GenericJointBuilder::new(locked)
                        .local_anchor1(anchor1)
                        .local_anchor2(anchor2)
                        .build()
                }
            };
            world
                .impulse_joints
                .insert(handles[*parent], handles[i], joint, true);
        }

        let geometry = model
            .elements
            .iter()
            .map(|e| {
                let (p, c) = (&model.bodies[e.parent], &model.bodies[e.child]);
                ElementGeometry {
                    child_local: vec(&(c.rotation.inverse() * (e.child_point - c.origin))),
                    parent_local: vec(&(p.rotation.inverse() * (e.parent_point - p.origin))),
                    design_offset: vec(&(p.rotation.inverse() * (e.child_point - e.parent_point))),
                    child_arm_origin: vec(&(e.child_point - c.origin)),
                    parent_arm_origin: vec(&(e.child_point - p.origin)),
                    child_arm_com: vec(&(e.child_point - c.cg)),
                    parent_arm_com: vec(&(e.child_point - p.cg)),
                    parent_rotation0: rot(&p.rotation),
                }
            })
            .collect();
        let n = model.bodies.len();
        let now = model
            .bodies
            .iter()
            .map(|b| BodyNow {
                origin: vec(&b.origin),
                rotation: rot(&b.rotation),
                matrix: Matrix::from_quat(rot(&b.rotation)),
                com: vec(&b.cg),
                linvel: Vector::ZERO,
                angvel: Vector::ZERO,
            })
            .collect();
        Ok(Simulation {
            model,
            world,
            handles,
            geometry,
            origin0: model.bodies.iter().map(|b| vec(&b.origin)).collect(),
            rotation0: model.bodies.iter().map(|b| rot(&b.rotation)).collect(),
            com0: model.bodies.iter().map(|b| vec(&b.cg)).collect(),
            inertia_local,
            com_local,
            previous_velocity: vec![(Vector::ZERO, Vector::ZERO); n],
            older_velocity: vec![(Vector::ZERO, Vector::ZERO); n],
            now,
            force: vec![Vector::ZERO; n],
            torque: vec![Vector::ZERO; n],
            elements_now: vec![ElementNow::default(); model.elements.len()],
            dt_s,
            steps: 0,
            input_work_j: 0.0,
            dissipated_j: 0.0,
            jump_dissipated_j: 0.0,
            previous_elements: vec![ElementNow::default(); model.elements.len()],
            gyroscopic: model.effects.large_rotations,
        })
    }

    /// The same simulation without the gyroscopic term of the Euler equations, with large
    /// rotations still on: to measure what the term does (it is part of `large_rotations`,
    /// and off with it).
    pub fn without_gyroscopic_term(mut self) -> Self {
        self.gyroscopic = false;
        self
    }

    /// Reads the bodies at the start of a step; the plates from the excitation (their
    /// analytic position and velocity, not rapier's lagging kinematic velocity).
    fn read_state(&mut self, plates: &[PlateMotion; 4]) {
        for (i, b) in self.model.bodies.iter().enumerate() {
            if let BodyRole::Plate(p) = b.role {
                let m = plates[p.index()];
                let o = self.origin0[i] + Vector::new(0.0, 0.0, m.displacement_m);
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
            let rb = &self.world.bodies[self.handles[i]];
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
                com: origin + matrix * self.com_local[i],
                linvel: 1.875 * v - 1.25 * v1 + 0.375 * v2,
                angvel: 1.875 * w - 1.25 * w1 + 0.375 * w2,
            };
        }
    }

    /// Computes every element's force and sums the forces and torques on each body; keeps
    /// each element's stored energy, dissipation and plate power for the energy balance.
    fn apply_elements(&mut self) {
        for f in self.force.iter_mut().chain(self.torque.iter_mut()) {
            *f = Vector::ZERO;
        }
        let large = self.model.effects.large_rotations;
        for (k, e) in self.model.elements.iter().enumerate() {
            let g = &self.geometry[k];
            let (p, c) = (self.now[e.parent], self.now[e.child]);
            if let Some(t) = &e.torsion {
                let (phi, rate, axis) = if large {
                    let rp = p.rotation * g.parent_rotation0.inverse();
                    let rc = c.rotation * self.rotation0[e.child].inverse();
                    let rel = (rp.inverse() * rc).to_scaled_axis();
                    (
                        rel.x,
                        (rp.inverse() * (c.angvel - p.angvel)).x,
                        rp * Vector::X,
                    )
                } else {
                    let th = |b: &BodyNow, i: usize| {
                        (b.rotation * self.rotation0[i].inverse()).to_scaled_axis()
                    };
                    (
                        (th(&c, e.child) - th(&p, e.parent)).x,
                        (c.angvel - p.angvel).x,
                        g.parent_rotation0 * Vector::X,
                    )
                };
                let torque =
                    axis * (t.preload_n_m - t.stiffness_n_m_rad * phi - t.damping_n_m_s_rad * rate);
                self.torque[e.child] += torque;
                self.torque[e.parent] -= torque;
                let elastic = 0.5 * t.stiffness_n_m_rad * phi * phi;
                self.elements_now[k] = ElementNow {
                    extension_m: phi,
                    compression_n: torque.x,
                    contact: true,
                    elastic_j: elastic,
                    stored_j: elastic - t.preload_n_m * phi,
                    delta: Vector::new(phi, 0.0, 0.0),
                    dissipative_n: Vector::new(t.damping_n_m_s_rad * rate, 0.0, 0.0),
                    plate_force_n: 0.0,
                    plate_z_m: 0.0,
                };
                continue;
            }
            let (delta, rate, to_world, at_child, at_parent) = if large {
                let x_c = c.origin + c.matrix * g.child_local;
                let x_p = p.origin + p.matrix * g.parent_local;
                let rp_inv = p.matrix.transpose();
                let delta = rp_inv * (x_c - x_p) - g.design_offset;
                let v_c = c.linvel + c.angvel.cross(x_c - c.com);
                let v_p = p.linvel + p.angvel.cross(x_c - p.com);
                (delta, rp_inv * (v_c - v_p), p.matrix, x_c, x_c)
            } else {
                let r0_inv = g.parent_rotation0.inverse();
                let delta = r0_inv
                    * (self.small_angle_displacement(e.child, g.child_arm_origin)
                        - self.small_angle_displacement(e.parent, g.parent_arm_origin));
                let v_c = c.linvel + c.angvel.cross(g.child_arm_com);
                let v_p = p.linvel + p.angvel.cross(g.parent_arm_com);
                (
                    delta,
                    r0_inv * (v_c - v_p),
                    Matrix::from_quat(g.parent_rotation0),
                    c.com + g.child_arm_com,
                    p.com + g.parent_arm_com,
                )
            };
            let kd = Vector::from(e.stiffness);
            let cd = Vector::from(e.damping);
            // The elastic and damping part, in the parent's axes.
            let elastic_force = -kd * delta;
            let mut f = elastic_force - cd * rate;
            let extension = e.extension_sign * delta.z;
            let mut elastic = 0.5 * (kd * delta).dot(delta);
            let mut stop_force = 0.0;
            if let Some(stop) = &e.stop {
                let (fs, es) = stop.force_and_energy(extension);
                stop_force = -e.extension_sign * fs;
                f.z += stop_force;
                elastic += es;
            }
            let preload = vec(&e.preload_n);
            // The deflection the preload works through: the element's own with the
            // preload's geometry, else the small-angle motion of the design points.
            let preload_delta = if self.model.effects.preload_geometry || !large {
                delta
            } else {
                g.parent_rotation0.inverse()
                    * (self.small_angle_displacement(e.child, g.child_arm_origin)
                        - self.small_angle_displacement(e.parent, g.parent_arm_origin))
            };
            let contact = !(e.one_sided && (f.z + preload.z) * e.extension_sign <= 0.0);
            // Stored energy on the plate (every element but a lifted tyre) and off it: a
            // lifted tyre keeps only its vertical spring with the preload, taken to zero
            // force at its free length (its horizontal deflections are released).
            let on_plate = elastic - preload.dot(preload_delta);
            let lift = (preload.z + elastic_force.z + stop_force) * e.extension_sign;
            let off_plate = || {
                let kz = e.stiffness[2];
                if lift > 0.0 {
                    -preload.z * delta.z + 0.5 * kz * delta.z * delta.z
                } else if kz > 0.0 {
                    -0.5 * preload.z * preload.z / kz
                } else {
                    0.0
                }
            };
            let mut stored = on_plate;
            let mut dissipative = cd * rate;
            let mut plate_force = 0.0;
            if contact {
                // The preload: with its geometry, along the parent's rotated axes where the
                // attachment is (with the elastic force); without, along the design axes
                // at the design lever arms.
                let total = if self.model.effects.preload_geometry {
                    let fw = to_world * (f + preload);
                    self.torque[e.child] += (at_child - c.com).cross(fw);
                    self.torque[e.parent] -= (at_parent - p.com).cross(fw);
                    fw
                } else {
                    let (fw, pw) = (to_world * f, g.parent_rotation0 * preload);
                    self.torque[e.child] +=
                        (at_child - c.com).cross(fw) + g.child_arm_com.cross(pw);
                    self.torque[e.parent] -=
                        (at_parent - p.com).cross(fw) + g.parent_arm_com.cross(pw);
                    fw + pw
                };
                self.force[e.child] += total;
                self.force[e.parent] -= total;
                if e.role == ElementRole::Tyre {
                    plate_force = total.z;
                }
            } else {
                // The damper dissipated what the elastic force could not hold when it
                // pulled the tyre off its plate.
                stored = off_plate();
                elastic = 0.0;
                dissipative = Vector::new(0.0, 0.0, lift.max(0.0) * e.extension_sign);
                f = Vector::ZERO;
            }
            // A tyre landing on or leaving its plate changes its stored energy at once
            // (it takes up or releases its horizontal deflection): the change is counted
            // as dissipated, so that the balance holds across the event.
            if e.one_sided && self.steps > 0 && self.elements_now[k].contact != contact {
                let (before, after) = if contact {
                    (off_plate(), on_plate)
                } else {
                    (on_plate, off_plate())
                };
                self.jump_dissipated_j += before - after;
            }
            let total_z = if contact { f.z + preload.z } else { 0.0 };
            self.elements_now[k] = ElementNow {
                extension_m: extension,
                compression_n: total_z * e.extension_sign,
                contact,
                elastic_j: elastic,
                stored_j: stored,
                delta,
                dissipative_n: dissipative,
                plate_force_n: plate_force,
                plate_z_m: p.origin.z - self.origin0[e.parent].z,
            };
        }
        for &i in &self.model.dynamic {
            let rb = &mut self.world.bodies[self.handles[i]];
            // With large rotations, the Euler equations' gyroscopic term, applied as the
            // torque that gives rapier's explicit update the right angular velocity (see
            // `gyroscopic.rs` for why not rapier's own).
            let torque = if self.gyroscopic {
                gyroscopic::equivalent_torque(
                    rb.angvel(),
                    *rb.rotation(),
                    &self.inertia_local[i],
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
    }

    /// Displacement of a point of body `i` (its arm from the link origin at the design
    /// pose) by small-angle kinematics about the design pose, m.
    fn small_angle_displacement(&self, i: usize, arm_origin: Vector) -> Vector {
        let b = &self.now[i];
        let th = (b.rotation * self.rotation0[i].inverse()).to_scaled_axis();
        (b.origin - self.origin0[i]) + th.cross(arm_origin)
    }

    /// Advances one step, with the plates' motion at its start. The plates are
    /// kinematic bodies of the rig; nothing in rapier touches them (the tyres are our
    /// forces, fed the plates' analytic motion), so rapier is not told where they are
    /// every step: their pose is taken from the excitation when it is recorded.
    fn step(&mut self, plates: &[PlateMotion; 4]) {
        self.read_state(plates);
        self.apply_elements();
        // Work and dissipation over the last step, by the trapezoidal rule in the
        // displacements (not in time), so that a plate that jumps within one step (a
        // replay with a step in it) is accounted for as the work of the force through the
        // jump: `dW = (F0 + F1)/2 dz_plate`, `dD = (f0 + f1)/2 . d(delta)`.
        if self.steps > 0 {
            for (now, was) in self.elements_now.iter().zip(&self.previous_elements) {
                self.input_work_j +=
                    0.5 * (now.plate_force_n + was.plate_force_n) * (now.plate_z_m - was.plate_z_m);
                self.dissipated_j +=
                    0.5 * (now.dissipative_n + was.dissipative_n).dot(now.delta - was.delta);
            }
        }
        self.previous_elements.clone_from(&self.elements_now);

        for &i in &self.model.dynamic {
            let rb = &self.world.bodies[self.handles[i]];
            self.older_velocity[i] = self.previous_velocity[i];
            self.previous_velocity[i] = (rb.linvel(), rb.angvel());
        }
        self.world.step();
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
            kinetic +=
                0.5 * b.mass_kg * v.length_squared() + 0.5 * wl.dot(self.inertia_local[i] * wl);
            gravity += b.mass_kg * g * (self.now[i].com.z - self.com0[i].z);
        }
        EnergyAccount {
            kinetic_j: kinetic,
            gravity_j: gravity,
            stored_j: self.elements_now.iter().map(|n| n.stored_j).sum(),
            elastic_j: self.elements_now.iter().map(|n| n.elastic_j).sum(),
            input_work_j: self.input_work_j,
            dissipated_j: self.dissipated_j + self.jump_dissipated_j,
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
        let n_out = steps / output_every.max(1) + 1;
        let model = self.model;
        let mut rec = Recorder::new(model, n_out);
        let mut lift_off: Vec<Option<f64>> = vec![None; model.elements.len()];
        let mut frames = Vec::new();
        let mut vel = vec![(Vector::ZERO, Vector::ZERO); model.bodies.len()];
        let mut acc = vec![(Vector::ZERO, Vector::ZERO); model.bodies.len()];
        let mut monitor = DivergenceMonitor::default();
        let mut plates = excitation.plates_at(0.0);
        for n in 0..=steps {
            let t = n as f64 * dt;
            let next = excitation.plates_at(t + dt);
            check_plates(&next, t + dt)?;
            if animation_every > 0 && n % animation_every == 0 {
                frames.push(Frame {
                    time_s: t,
                    poses: self.poses(&plates),
                });
            }
            self.step(&plates);
            for (k, el) in model.elements.iter().enumerate() {
                if el.role == ElementRole::Tyre
                    && !self.elements_now[k].contact
                    && lift_off[k].is_none()
                {
                    lift_off[k] = Some(t);
                }
            }
            if n % output_every.max(1) == 0 {
                // Velocity at t is the mean over the step; acceleration the change.
                for (i, b) in model.bodies.iter().enumerate() {
                    if b.role.is_dynamic() {
                        let rb = &self.world.bodies[self.handles[i]];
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
                rec.record(&self, t, &vel, &acc, &plates, &energy);
            }
            plates = next;
        }
        let series = rec.finish(model);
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
        })
    }

    /// Why a run diverged, as far as the elements tell: the stops that are engaged with a
    /// rate too stiff for the step.
    fn diagnose(&self) -> String {
        let mut causes = Vec::new();
        for (k, e) in self.model.elements.iter().enumerate() {
            let Some(stop) = &e.stop else { continue };
            let rate = stop.rate_n_m(self.elements_now[k].extension_m);
            if rate <= 0.0 {
                continue;
            }
            let m = self.model.reduced_mass_kg(e);
            let limit = 2.0 / ((e.stiffness[2] + rate) / m).sqrt();
            if self.dt_s > 0.5 * limit {
                causes.push(format!(
                    "element '{}' is {:.1} mm into its bump stop, whose rate there ({rate:.3e} N/m) needs time_step_s <= {:.5} s",
                    e.name,
                    1e3 * (self.elements_now[k].extension_m.abs() - stop.travel_m),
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
                let (t, r) = if let BodyRole::Plate(p) = b.role {
                    // Where the excitation puts the plate.
                    let z = plates[p.index()].displacement_m;
                    (
                        self.origin0[i] + Vector::new(0.0, 0.0, z),
                        self.rotation0[i],
                    )
                } else if b.role == BodyRole::Ground {
                    (self.origin0[i], self.rotation0[i])
                } else {
                    let rb = &self.world.bodies[self.handles[i]];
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
            let moved = (b.origin - self.origin0[i]).length();
            // sin(angle / 2) is the norm of the quaternion's vector part.
            let r = b.rotation * self.rotation0[i].inverse();
            let half_sin = (r.x * r.x + r.y * r.y + r.z * r.z).sqrt();
            if moved > MAX_DISPLACEMENT_M || half_sin > MAX_HALF_SIN_TURN {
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

/// Collects the output channels.
struct Recorder {
    names: Vec<String>,
    values: Vec<Vec<f64>>,
    time_s: Vec<f64>,
    /// One output row, reused.
    row: Vec<f64>,
    driver_seat: usize,
    codriver_seat: usize,
    cabin: usize,
    chassis: usize,
    front_axle: usize,
    rear_axle: usize,
    floor_points: [(usize, Vector); 2],
}

fn euler(r: Rotation) -> (f64, f64) {
    // Roll about x (positive lifts the left side), pitch positive lifting the front
    // (the thesis' sign: a negative rotation about y).
    // The ZYX (yaw, pitch, roll) Euler angles of a unit quaternion.
    let roll_x = (2.0 * (r.w * r.x + r.y * r.z)).atan2(1.0 - 2.0 * (r.x * r.x + r.y * r.y));
    let pitch_y = (2.0 * (r.w * r.y - r.z * r.x)).clamp(-1.0, 1.0).asin();
    (roll_x, -pitch_y)
}

impl Recorder {
    fn new(model: &MultibodyModel, n: usize) -> Self {
        let find = |role: BodyRole| {
            model
                .bodies
                .iter()
                .position(|b| b.role == role)
                .expect("validated truck")
        };
        let (ds, cs) = (find(BodyRole::DriverSeat), find(BodyRole::CodriverSeat));
        // The cabin floor under each seat: where the seat suspension meets the cabin.
        let floor = |seat: usize| -> (usize, Vector) {
            let cabin = find(BodyRole::Cabin);
            let p = model
                .elements
                .iter()
                .find(|e| e.child == seat && e.parent == cabin)
                .map(|e| e.parent_point)
                .unwrap_or(model.bodies[seat].origin);
            let c = &model.bodies[cabin];
            (cabin, vec(&(c.rotation.inverse() * (p - c.origin))))
        };
        let mut names: Vec<String> = Vec::new();
        let dof = |n: &str, rotation: bool| names::dof(n, rotation).to_vec();
        for (n, r) in [
            ("seat", false),
            ("codriver_seat", false),
            ("cabin", false),
            ("cabin_pitch", true),
            ("cabin_roll", true),
            ("chassis", false),
            ("chassis_pitch", true),
            ("chassis_roll", true),
            ("front_axle", false),
            ("front_axle_roll", true),
            ("rear_axle", false),
            ("rear_axle_roll", true),
        ] {
            names.extend(dof(n, r));
        }
        for s in [
            "driver_seat",
            "codriver_seat",
            "cabin_floor_driver",
            "cabin_floor_codriver",
            "chassis_cg",
        ] {
            for a in ["x", "y", "z"] {
                names.push(format!("{s}.acceleration_{a}_m_s2"));
            }
        }
        for e in &model.elements {
            if e.torsion.is_some() {
                names.push(format!("element.{}.twist_rad", e.name));
                names.push(format!("element.{}.torque_n_m", e.name));
                continue;
            }
            names.push(names::deflection(&e.name));
            names.push(names::force(&e.name));
            if e.role == ElementRole::Tyre {
                names.push(names::tyre_load(&e.name));
                names.push(format!("tyre.{}.contact", e.name));
            }
        }
        for p in Plate::ALL {
            names.push(names::plate(p.as_str()));
        }
        names.push("energy.vibration_j".into());
        names.push("energy.input_j".into());
        names.push("energy.dissipated_j".into());
        names.push("energy.residual_j".into());
        let count = names.len();
        Recorder {
            names,
            values: (0..count).map(|_| Vec::with_capacity(n)).collect(),
            time_s: Vec::with_capacity(n),
            row: Vec::with_capacity(count),
            driver_seat: ds,
            codriver_seat: cs,
            cabin: find(BodyRole::Cabin),
            chassis: find(BodyRole::Chassis),
            front_axle: find(BodyRole::FrontAxle),
            rear_axle: find(BodyRole::RearAxle),
            floor_points: [floor(ds), floor(cs)],
        }
    }

    #[allow(clippy::too_many_arguments)]
    fn record(
        &mut self,
        sim: &Simulation<'_>,
        t: f64,
        vel: &[(Vector, Vector)],
        acc: &[(Vector, Vector)],
        plates: &[PlateMotion; 4],
        energy: &EnergyAccount,
    ) {
        self.time_s.push(t);
        let mut out = std::mem::take(&mut self.row);
        out.clear();
        let now = &sim.now;
        // Motion of a point fixed on a body, given its arm from the CG now (`r`) and at
        // the design pose (`r0`): exact with large rotations; by small-angle kinematics
        // about the design pose without (no centripetal term, design axes), as the half
        // truck measures. Returns the displacement from design, velocity, acceleration
        // (world axes) and the rotation from world to the body's sensor axes.
        let large = sim.model.effects.large_rotations;
        let point = |i: usize, r: Vector, r0: Vector| -> (Vector, Vector, Vector, Matrix) {
            let b = &now[i];
            let (a, alpha) = acc[i];
            let (v, w) = vel[i];
            if large {
                let disp = (b.com + r) - (sim.com0[i] + r0);
                (
                    disp,
                    v + w.cross(r),
                    a + alpha.cross(r) + w.cross(w.cross(r)),
                    b.matrix.transpose(),
                )
            } else {
                let th = (b.rotation * sim.rotation0[i].inverse()).to_scaled_axis();
                let disp = (b.com - sim.com0[i]) + th.cross(r0);
                (
                    disp,
                    v + w.cross(r0),
                    a + alpha.cross(r0),
                    Matrix::from_quat(sim.rotation0[i]).transpose(),
                )
            }
        };
        // Vertical motion at a body's origin (seats: the cushion, along the seat's own z
        // axis, as a seat-pad accelerometer) or at its CG (world vertical).
        let vertical = |out: &mut Vec<f64>, i: usize, at_origin: bool| {
            let b = &now[i];
            let (r, r0) = if at_origin {
                (b.origin - b.com, sim.origin0[i] - sim.com0[i])
            } else {
                (Vector::ZERO, Vector::ZERO)
            };
            let (d, v, a, to_body) = point(i, r, r0);
            out.push(d.z);
            out.push(v.z);
            out.push(if at_origin { (to_body * a).z } else { a.z });
        };
        // Roll and pitch of a body: angle, rate, acceleration (body axes).
        let angles = |i: usize| -> ([f64; 3], [f64; 3]) {
            let r = now[i].rotation * sim.rotation0[i].inverse();
            let (roll, pitch) = euler(r);
            let to_body = Matrix::from_quat(r).transpose();
            let w = to_body * vel[i].1;
            let al = to_body * acc[i].1;
            ([roll, w.x, al.x], [pitch, -w.y, -al.y])
        };
        vertical(&mut out, self.driver_seat, true);
        vertical(&mut out, self.codriver_seat, true);
        for body in [self.cabin, self.chassis] {
            vertical(&mut out, body, false);
            let (roll, pitch) = angles(body);
            out.extend(pitch);
            out.extend(roll);
        }
        for axle in [self.front_axle, self.rear_axle] {
            vertical(&mut out, axle, false);
            out.extend(angles(axle).0);
        }
        let cabin = self.cabin;
        let floor = |k: usize| {
            let local = self.floor_points[k].1;
            (
                now[cabin].origin + now[cabin].matrix * local - now[cabin].com,
                sim.origin0[cabin] + sim.rotation0[cabin] * local - sim.com0[cabin],
            )
        };
        let seat_arm = |i: usize| (now[i].origin - now[i].com, sim.origin0[i] - sim.com0[i]);
        for (i, (r, r0)) in [
            (self.driver_seat, seat_arm(self.driver_seat)),
            (self.codriver_seat, seat_arm(self.codriver_seat)),
            (cabin, floor(0)),
            (cabin, floor(1)),
            (self.chassis, (Vector::ZERO, Vector::ZERO)),
        ] {
            let (_, _, a, to_body) = point(i, r, r0);
            let a = to_body * a;
            out.extend([a.x, a.y, a.z]);
        }
        for (k, e) in sim.model.elements.iter().enumerate() {
            let en = &sim.elements_now[k];
            if let Some(tl) = &e.torsion {
                out.push(en.extension_m);
                out.push(en.compression_n - tl.preload_n_m);
                continue;
            }
            let stat = e.preload_n.z * e.extension_sign;
            out.push(en.extension_m);
            out.push(en.compression_n - stat);
            if e.role == ElementRole::Tyre {
                out.push(en.compression_n);
                out.push(if en.contact { 1.0 } else { 0.0 });
            }
        }
        for p in plates {
            out.push(p.displacement_m);
        }
        out.push(energy.vibration_j());
        out.push(energy.input_work_j);
        out.push(energy.dissipated_j);
        out.push(energy.residual_j());
        debug_assert_eq!(out.len(), self.names.len());
        for (col, v) in self.values.iter_mut().zip(&out) {
            col.push(*v);
        }
        self.row = out;
    }

    fn finish(self, model: &MultibodyModel) -> Series {
        let mut s = Series {
            time_s: self.time_s,
            ..Series::default()
        };
        for (name, values) in self.names.into_iter().zip(self.values) {
            s.push(name, values);
        }
        // Group channels: the mean of the instances (the symmetric part that the half
        // truck represents), and the group's static force.
        let mut groups: Vec<&str> = Vec::new();
        for e in &model.elements {
            if e.torsion.is_none()
                && !groups.contains(&e.group.as_str())
                && model.elements.iter().filter(|x| x.group == e.group).count() > 1
            {
                groups.push(&e.group);
            }
        }
        for e in &model.elements {
            if e.torsion.is_none() {
                s.static_force_n
                    .insert(e.name.clone(), e.preload_n.z * e.extension_sign);
            }
        }
        for g in groups {
            let members: Vec<&ElementModel> =
                model.elements.iter().filter(|e| e.group == g).collect();
            let mean = |s: &Series, f: &dyn Fn(&str) -> String| -> Vec<f64> {
                let cols: Vec<&[f64]> = members.iter().filter_map(|e| s.get(&f(&e.name))).collect();
                (0..s.time_s.len())
                    .map(|i| cols.iter().map(|c| c[i]).sum::<f64>() / cols.len() as f64)
                    .collect()
            };
            let d = mean(&s, &|n| names::deflection(n));
            let f = mean(&s, &|n| names::force(n));
            let tyre = members.iter().all(|e| e.role == ElementRole::Tyre);
            let load = tyre.then(|| mean(&s, &|n| names::tyre_load(n)));
            s.push(names::deflection(g), d);
            s.push(names::force(g), f);
            if let Some(l) = load {
                s.push(names::tyre_load(g), l);
            }
            let stat = members
                .iter()
                .map(|e| e.preload_n.z * e.extension_sign)
                .sum::<f64>()
                / members.len() as f64;
            s.static_force_n.insert(g.to_string(), stat);
        }
        s
    }
}
