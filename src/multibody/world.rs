//! Rapier's world for a model: a dynamic body for every body that moves under forces
//! (mass and inertia as user mass properties, no colliders), a kinematic body for every
//! plate the command moves, and an impulse joint for every guide. A plate on a servo is
//! a dynamic body with the actuator's moving mass whose only free motion is its vertical
//! translation (a prismatic joint to the ground as rapier's locked axes: exact, and no
//! constraint to solve); its ends of stroke are the servo's hard stops
//! (`crate::rig::ServoActuator::step`). The ground is in rapier's world only when something
//! is guided on it.

use rapier3d_f64::prelude::*;

use super::MultibodyError;
use super::kinematics::{rot, vec};
use super::model::MultibodyModel;
use super::parts::Mount;
use crate::vehicle::BodyRole;

/// Rapier's world with one handle per model body (invalid for the ground), the bodies'
/// inertias in their link frames and their CGs in their link frames.
pub(crate) struct World {
    pub physics: PhysicsWorld,
    pub handles: Vec<RigidBodyHandle>,
    pub inertia_local: Vec<super::gyroscopic::BodyInertia>,
    pub com_local: Vec<Vector>,
}

pub(crate) fn build(
    model: &MultibodyModel,
    dt_s: f64,
    rig: &crate::rig::Rig,
    servo_plates: &[usize],
) -> Result<World, MultibodyError> {
    let mut physics = physics_world(model.gravity_m_s2, dt_s);
    let mut handles = Vec::with_capacity(model.bodies.len());
    let mut inertia_local = Vec::with_capacity(model.bodies.len());
    let mut com_local = Vec::with_capacity(model.bodies.len());
    for (i, b) in model.bodies.iter().enumerate() {
        let local = LocalMass::of(b);
        inertia_local.push(super::gyroscopic::BodyInertia::new(local.inertia));
        com_local.push(local.com);
        let servo_mass_kg = match b.role {
            BodyRole::Plate(plate) if servo_plates.contains(&i) => {
                Some(rig.actuators[plate.index()].moving_mass_kg)
            }
            _ => None,
        };
        handles.push(match body_builder(b, &local, servo_mass_kg) {
            Some(builder) => physics.bodies.insert(builder.build()),
            None => RigidBodyHandle::invalid(),
        });
    }
    // A fixed body for the ground when a body is guided on it.
    for &i in &model.dynamic {
        if let Mount::Guided { parent, .. } = &model.bodies[i].mount
            && model.bodies[*parent].role == BodyRole::Ground
            && handles[*parent] == RigidBodyHandle::invalid()
        {
            let g = &model.bodies[*parent];
            let pose = Pose::from_parts(vec(&g.origin), rot(&g.rotation));
            handles[*parent] = physics
                .bodies
                .insert(RigidBodyBuilder::fixed().pose(pose).build());
        }
    }
    for &i in &model.dynamic {
        if let Some((parent, joint)) = guide_joint(model, i)? {
            physics
                .impulse_joints
                .insert(handles[parent], handles[i], joint, true);
        }
    }
    Ok(World {
        physics,
        handles,
        inertia_local,
        com_local,
    })
}

/// Gauss-Seidel passes of rapier's joint solver per step, for the velocities and for the
/// position correction. Mirrored guides (the two seats, a cushion on its seat frame) are
/// solved one side first, so a symmetric truck on a symmetric road rolls by what the passes
/// leave: on the thesis bump the full truck rolled 5.9e-8 rad with one pass, 1.0e-9 rad
/// with two and to rounding with five; 1e-8 rad is below anything a comfort figure sees
/// (`tests/symmetry.rs`). Two passes instead of five took 12 % of the step's instructions
/// (thesis truck 114 431 to 99 971 per step, full truck 218 736 to 192 223, callgrind); the
/// shipped scenes moved by at most 3.2e-5 in the 3D seat a_w.
pub(crate) const JOINT_SOLVER_PASSES: usize = 2;

/// An empty world stepped by symplectic Euler at `dt_s`.
fn physics_world(gravity_m_s2: f64, dt_s: f64) -> PhysicsWorld {
    let mut physics = PhysicsWorld {
        gravity: Vector::new(0.0, 0.0, -gravity_m_s2),
        ..PhysicsWorld::default()
    };
    physics.integration_parameters.dt = dt_s;
    // One substep: symplectic Euler (several would inject energy with user forces).
    physics.integration_parameters.num_solver_iterations = 1;
    // No colliders, so no continuous collision detection: rapier then skips its CCD
    // bookkeeping for every body.
    physics.integration_parameters.max_ccd_substeps = 0;
    physics.integration_parameters.num_internal_pgs_iterations = JOINT_SOLVER_PASSES;
    physics
        .integration_parameters
        .num_internal_stabilization_iterations = JOINT_SOLVER_PASSES;
    physics
}

/// A body's inertia (kg m^2) and CG (m) in its link frame.
struct LocalMass {
    inertia: Matrix,
    com: Vector,
}

impl LocalMass {
    fn of(b: &super::parts::BodyModel) -> Self {
        let r0 = b.rotation;
        let local_com = r0.inverse() * (b.cg - b.origin);
        let m = r0.inverse().to_rotation_matrix().matrix()
            * b.inertia_world
            * r0.to_rotation_matrix().matrix();
        let inertia = Matrix::from_cols(
            Vector::new(m[(0, 0)], m[(1, 0)], m[(2, 0)]),
            Vector::new(m[(0, 1)], m[(1, 1)], m[(2, 1)]),
            Vector::new(m[(0, 2)], m[(1, 2)], m[(2, 2)]),
        );
        LocalMass {
            inertia,
            com: vec(&local_com),
        }
    }
}

/// Rapier's body for a model body: dynamic under the forces, a servo plate's actuator
/// mass (`servo_mass_kg`) free only vertically, a commanded plate kinematic; none for the
/// ground.
fn body_builder(
    b: &super::parts::BodyModel,
    local: &LocalMass,
    servo_mass_kg: Option<f64>,
) -> Option<RigidBodyBuilder> {
    let pose = Pose::from_parts(vec(&b.origin), rot(&b.rotation));
    if b.role.is_dynamic() {
        let mut rb = RigidBodyBuilder::dynamic()
            .pose(pose)
            .additional_mass_properties(MassProperties::with_inertia_matrix(
                local.com,
                b.mass_kg,
                local.inertia,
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
        Some(rb)
    } else if b.role == BodyRole::Ground {
        None
    } else if let Some(mass_kg) = servo_mass_kg {
        // The actuator's moving mass; only its vertical translation is free.
        Some(
            RigidBodyBuilder::dynamic()
                .pose(pose)
                .additional_mass_properties(MassProperties::new(local.com, mass_kg, Vector::ONE))
                .enabled_translations(false, false, true)
                .enabled_rotations(false, false, false)
                .can_sleep(false)
                .linear_damping(0.0)
                .angular_damping(0.0),
        )
    } else {
        Some(RigidBodyBuilder::kinematic_position_based().pose(pose))
    }
}

/// The joint of a guided body on its parent (the parent's index with it): prismatic or
/// revolute for one free axis, else a generic joint freeing the parent's own axes.
fn guide_joint(
    model: &MultibodyModel,
    i: usize,
) -> Result<Option<(usize, GenericJoint)>, MultibodyError> {
    let b = &model.bodies[i];
    let Mount::Guided {
        parent,
        free_translations,
        free_rotations,
        joint_point,
    } = &b.mount
    else {
        return Ok(None);
    };
    let parent = solver_parent(model, *parent, free_translations);
    let p = &model.bodies[parent];
    let anchor1 = vec(&(p.rotation.inverse() * (joint_point - p.origin)));
    let anchor2 = vec(&(b.rotation.inverse() * (joint_point - b.origin)));
    let to_parent = |a: &nalgebra::Vector3<f64>| vec(&(p.rotation.inverse() * a));
    let joint: GenericJoint = match (free_translations.as_slice(), free_rotations.as_slice()) {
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
            let principal = |a: &nalgebra::Vector3<f64>| -> Result<usize, MultibodyError> {
                let l = p.rotation.inverse() * a;
                (0..3)
                    .find(|&k| (l[k].abs() - 1.0).abs() < 1e-9)
                    .ok_or_else(|| MultibodyError::Build {
                        problem: format!(
                            "the guide of '{}' frees an axis that is not one of '{}''s own axes",
                            b.name, p.name
                        ),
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
    Ok(Some((parent, joint)))
}

/// The body a guide's constraint is written against: its parent, or, when the parent is
/// itself only a slider along an axis this body also translates along (a seat cushion on
/// its seat frame on the cabin), the first ancestor that is not. It is the same
/// constraint (the body keeps the same free axes relative to that ancestor), but a star of
/// constraints on one body converges in a few of rapier's Gauss-Seidel iterations where a
/// chain takes tens; an unconverged pair of mirrored constraints is solved one side first,
/// and a symmetric truck on a symmetric road then rolls (1e-6 rad on the full truck).
fn solver_parent(
    model: &MultibodyModel,
    parent: usize,
    free_translations: &[nalgebra::Vector3<f64>],
) -> usize {
    let along = |a: &nalgebra::Vector3<f64>| {
        free_translations
            .iter()
            .any(|b| a.cross(b).norm() < 1e-9 * a.norm() * b.norm())
    };
    let mut p = parent;
    while let Mount::Guided {
        parent: up,
        free_translations: slide,
        free_rotations,
        ..
    } = &model.bodies[p].mount
    {
        if !(free_rotations.is_empty() && slide.len() == 1 && along(&slide[0])) {
            break;
        }
        p = *up;
    }
    p
}
