//! Kinematics of the bodies and the force elements: where a body is and how it moves, and
//! from that each element's deflection and rate in its parent's axes, exact (large
//! rotations) or by small-angle kinematics about the design pose. The simulation and the
//! linearisation both call these, so the linear model is the simulated one.

use rapier3d_f64::prelude::{Matrix, Rotation, Vector};

use super::parts::{BodyModel, ElementModel};

pub(crate) fn vec(n: &nalgebra::Vector3<f64>) -> Vector {
    Vector::new(n.x, n.y, n.z)
}

pub(crate) fn rot(u: &nalgebra::UnitQuaternion<f64>) -> Rotation {
    Rotation::from_xyzw(u.i, u.j, u.k, u.w)
}

pub(crate) fn na(v: Vector) -> nalgebra::Vector3<f64> {
    nalgebra::Vector3::new(v.x, v.y, v.z)
}

/// A body's design pose: link origin, orientation and CG, vehicle frame.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Design {
    pub origin: Vector,
    pub rotation: Rotation,
    pub com: Vector,
}

impl Design {
    pub fn of(b: &BodyModel) -> Self {
        Design {
            origin: vec(&b.origin),
            rotation: rot(&b.rotation),
            com: vec(&b.cg),
        }
    }
}

/// Kinematic state of one body at one instant.
#[derive(Debug, Clone, Copy)]
pub(crate) struct BodyNow {
    pub origin: Vector,
    pub rotation: Rotation,
    /// `rotation` as a matrix (cheaper to apply to many vectors).
    pub matrix: Matrix,
    pub com: Vector,
    pub linvel: Vector,
    pub angvel: Vector,
}

impl BodyNow {
    /// At rest in its design pose.
    pub fn at_design(d: &Design) -> Self {
        BodyNow {
            origin: d.origin,
            rotation: d.rotation,
            matrix: Matrix::from_quat(d.rotation),
            com: d.com,
            linvel: Vector::ZERO,
            angvel: Vector::ZERO,
        }
    }

    /// At a pose (link origin and orientation), at rest; `com_local` is the CG in the link
    /// frame.
    pub fn at_pose(origin: Vector, rotation: Rotation, com_local: Vector) -> Self {
        let matrix = Matrix::from_quat(rotation);
        BodyNow {
            origin,
            rotation,
            matrix,
            com: origin + matrix * com_local,
            linvel: Vector::ZERO,
            angvel: Vector::ZERO,
        }
    }

    /// The rotation from the design pose, as a rotation vector (world axes), rad.
    pub fn rotation_vector(&self, design: &Design) -> Vector {
        (self.rotation * design.rotation.inverse()).to_scaled_axis()
    }

    /// Displacement from design of a point given by its arm from the link origin at the
    /// design pose, by small-angle kinematics: `du + theta x arm`.
    pub fn small_angle_displacement(&self, design: &Design, arm_origin: Vector) -> Vector {
        (self.origin - design.origin) + self.rotation_vector(design).cross(arm_origin)
    }
}

/// Per element, its geometry at the design pose.
#[derive(Debug, Clone, Copy)]
pub(crate) struct ElementGeometry {
    /// Child attachment in the child's link frame.
    pub child_local: Vector,
    /// Parent attachment in the parent's link frame.
    pub parent_local: Vector,
    /// Child point less parent point, in the parent's link frame.
    pub design_offset: Vector,
    /// Arms to the child attachment from each link origin and each CG, at design.
    pub child_arm_origin: Vector,
    pub parent_arm_origin: Vector,
    pub child_arm_com: Vector,
    pub parent_arm_com: Vector,
    pub parent_rotation0: Rotation,
    pub child_rotation0: Rotation,
}

impl ElementGeometry {
    pub fn of(e: &ElementModel, bodies: &[BodyModel]) -> Self {
        let (p, c) = (&bodies[e.parent], &bodies[e.child]);
        ElementGeometry {
            child_local: vec(&(c.rotation.inverse() * (e.child_point - c.origin))),
            parent_local: vec(&(p.rotation.inverse() * (e.parent_point - p.origin))),
            design_offset: vec(&(p.rotation.inverse() * (e.child_point - e.parent_point))),
            child_arm_origin: vec(&(e.child_point - c.origin)),
            parent_arm_origin: vec(&(e.child_point - p.origin)),
            child_arm_com: vec(&(e.child_point - c.cg)),
            parent_arm_com: vec(&(e.child_point - p.cg)),
            parent_rotation0: rot(&p.rotation),
            child_rotation0: rot(&c.rotation),
        }
    }
}

/// A translational element's kinematics.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Translation {
    /// Deflection from the design geometry, parent's axes, m.
    pub delta: Vector,
    /// Its rate, m/s.
    pub rate: Vector,
    /// The absolute velocities of the child's and the parent's attachment points, in the
    /// same axes, m/s.
    pub child_velocity: Vector,
    pub parent_velocity: Vector,
    /// The parent's axes in world axes (rotated, or at design).
    pub to_world: Matrix,
    /// Where the force acts on the child and on the parent, world.
    pub at_child: Vector,
    pub at_parent: Vector,
}

/// The deflection and rate of a translational element: with large rotations, of the
/// child's attachment relative to the parent's in the parent's rotated axes; else by
/// small-angle kinematics about the design pose, in the design axes.
pub(crate) fn translation(
    g: &ElementGeometry,
    p: &BodyNow,
    c: &BodyNow,
    pd: &Design,
    cd: &Design,
    large: bool,
) -> Translation {
    if large {
        let x_c = c.origin + c.matrix * g.child_local;
        let x_p = p.origin + p.matrix * g.parent_local;
        let rp_inv = p.matrix.transpose();
        let delta = rp_inv * (x_c - x_p) - g.design_offset;
        let v_c = c.linvel + c.angvel.cross(x_c - c.com);
        let v_p = p.linvel + p.angvel.cross(x_c - p.com);
        Translation {
            delta,
            rate: rp_inv * (v_c - v_p),
            child_velocity: rp_inv * v_c,
            parent_velocity: rp_inv * v_p,
            to_world: p.matrix,
            at_child: x_c,
            at_parent: x_c,
        }
    } else {
        let r0_inv = g.parent_rotation0.inverse();
        let delta = r0_inv * small_angle_relative(g, p, c, pd, cd);
        let v_c = c.linvel + c.angvel.cross(g.child_arm_com);
        let v_p = p.linvel + p.angvel.cross(g.parent_arm_com);
        Translation {
            delta,
            rate: r0_inv * (v_c - v_p),
            child_velocity: r0_inv * v_c,
            parent_velocity: r0_inv * v_p,
            to_world: Matrix::from_quat(g.parent_rotation0),
            at_child: c.com + g.child_arm_com,
            at_parent: p.com + g.parent_arm_com,
        }
    }
}

/// What a preload applied as a constant force at each CG with a constant moment (the
/// preload geometry off) works through: each CG's motion and the small rotation about it at
/// the attachment's design arm, the child's less the parent's, world axes, m. (The link
/// origin's exact motion in its place, for a body whose CG is off its link origin, adds a
/// second-order term: a pendulum stiffness of the preload times the offset.)
pub(crate) fn preload_displacement(
    g: &ElementGeometry,
    p: &BodyNow,
    c: &BodyNow,
    pd: &Design,
    cd: &Design,
) -> Vector {
    let at =
        |s: &BodyNow, d: &Design, arm: Vector| (s.com - d.com) + s.rotation_vector(d).cross(arm);
    at(c, cd, g.child_arm_com) - at(p, pd, g.parent_arm_com)
}

/// Motion of the child attachment on the child less on the parent, by small-angle
/// kinematics, world axes, m.
pub(crate) fn small_angle_relative(
    g: &ElementGeometry,
    p: &BodyNow,
    c: &BodyNow,
    pd: &Design,
    cd: &Design,
) -> Vector {
    c.small_angle_displacement(cd, g.child_arm_origin)
        - p.small_angle_displacement(pd, g.parent_arm_origin)
}

/// A torsion element's twist about the parent's x axis, its rate, and that axis in world
/// axes: exact with large rotations, else small-angle.
pub(crate) fn torsion(
    g: &ElementGeometry,
    p: &BodyNow,
    c: &BodyNow,
    pd: &Design,
    cd: &Design,
    large: bool,
) -> (f64, f64, Vector) {
    if large {
        let rp = p.rotation * g.parent_rotation0.inverse();
        let rc = c.rotation * g.child_rotation0.inverse();
        let rel = (rp.inverse() * rc).to_scaled_axis();
        (
            rel.x,
            (rp.inverse() * (c.angvel - p.angvel)).x,
            rp * (g.parent_rotation0 * Vector::X),
        )
    } else {
        (
            (c.rotation_vector(cd) - p.rotation_vector(pd)).x,
            (c.angvel - p.angvel).x,
            g.parent_rotation0 * Vector::X,
        )
    }
}
