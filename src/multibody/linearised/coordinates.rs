//! Reduced coordinates that respect the guides, the bodies' exact poses at them, and the
//! potential of the preloads and gravity whose Hessian is the geometric stiffness.

use nalgebra::{DMatrix, DVector, Matrix3, Vector3};
use rapier3d_f64::prelude::{Rotation, Vector};

use super::rows::skew;
use crate::elements::Motion;
use crate::multibody::NonlinearEffects;
use crate::multibody::kinematics::{self, BodyNow, Design, ElementGeometry, vec};
use crate::multibody::parts::{BodyModel, ElementModel, Mount};

/// Reduced coordinates of the bodies: the basis from reduced to body coordinates.
pub(crate) fn reduced_basis(bodies: &[BodyModel], dynamic: &[usize]) -> DMatrix<f64> {
    let nfull = 6 * dynamic.len();
    let mut columns: Vec<DVector<f64>> = Vec::new();
    let column = |k: usize, local: [f64; 6]| {
        let mut c = DVector::zeros(nfull);
        c.rows_mut(6 * k, 6).copy_from_slice(&local);
        c
    };
    for (k, &b) in dynamic.iter().enumerate() {
        let body = &bodies[b];
        match &body.mount {
            Mount::Free { locked_roll } => {
                for i in 0..6 {
                    if *locked_roll && i == 3 {
                        continue;
                    }
                    let mut l = [0.0; 6];
                    l[i] = 1.0;
                    columns.push(column(k, l));
                }
            }
            Mount::Guided {
                parent,
                free_translations,
                free_rotations,
                joint_point,
            } => {
                // The body follows its parent's rigid motion (none for the ground)...
                if let Some(pk) = dynamic.iter().position(|d| d == parent) {
                    let r = body.cg - bodies[*parent].cg;
                    let mut follow = DMatrix::<f64>::zeros(6, 6);
                    follow
                        .view_mut((0, 0), (3, 3))
                        .copy_from(&Matrix3::identity());
                    follow.view_mut((0, 3), (3, 3)).copy_from(&(-skew(&r)));
                    follow
                        .view_mut((3, 3), (3, 3))
                        .copy_from(&Matrix3::identity());
                    for c in columns.iter_mut() {
                        let parent_part = c.rows(6 * pk, 6).clone_owned();
                        let add = &follow * parent_part;
                        let mut mine = c.rows_mut(6 * k, 6);
                        mine += add;
                    }
                }
                // ...plus its free motions about the joint point.
                for axis in free_translations {
                    let mut l = [0.0; 6];
                    l[..3].copy_from_slice(axis.as_slice());
                    columns.push(column(k, l));
                }
                for axis in free_rotations {
                    let lin = axis.cross(&(body.cg - joint_point));
                    let mut l = [0.0; 6];
                    l[..3].copy_from_slice(lin.as_slice());
                    l[3..].copy_from_slice(axis.as_slice());
                    columns.push(column(k, l));
                }
            }
        }
    }
    DMatrix::from_columns(&columns)
}

/// The bodies' states at reduced coordinates `q` (exact poses, at rest): a free body moves
/// its CG by `u` and turns by the rotation vector `theta`; a guided body moves with its
/// parent's exact pose, then along its parent's (rotated) free axes and about them through
/// its joint point, as rapier's joints hold it.
pub(crate) fn states_at(bodies: &[BodyModel], dynamic: &[usize], q: &DVector<f64>) -> Vec<BodyNow> {
    let designs: Vec<Design> = bodies.iter().map(Design::of).collect();
    let mut states: Vec<BodyNow> = designs.iter().map(BodyNow::at_design).collect();
    let mut at = 0;
    for &b in dynamic {
        let body = &bodies[b];
        let d = designs[b];
        let com_local = d.rotation.inverse() * (d.com - d.origin);
        match &body.mount {
            Mount::Free { locked_roll } => {
                let mut c = [0.0; 6];
                for (i, ci) in c.iter_mut().enumerate() {
                    if *locked_roll && i == 3 {
                        continue;
                    }
                    *ci = q[at];
                    at += 1;
                }
                let rotation =
                    Rotation::from_scaled_axis(Vector::new(c[3], c[4], c[5])) * d.rotation;
                let com = d.com + Vector::new(c[0], c[1], c[2]);
                let origin = com - rotation * com_local;
                states[b] = BodyNow::at_pose(origin, rotation, com_local);
            }
            Mount::Guided {
                parent,
                free_translations,
                free_rotations,
                joint_point,
            } => {
                let p = states[*parent];
                let pd = designs[*parent];
                let to_local = |v: &Vector3<f64>| pd.rotation.inverse() * vec(v);
                let mut slide = Vector::ZERO;
                for a in free_translations {
                    slide += q[at] * to_local(a);
                    at += 1;
                }
                let mut turn = Vector::ZERO;
                for a in free_rotations {
                    turn += q[at] * to_local(a);
                    at += 1;
                }
                let joint_local = pd.rotation.inverse() * (vec(joint_point) - pd.origin);
                let joint = p.origin + p.matrix * (joint_local + slide);
                let relative0 = pd.rotation.inverse() * d.rotation;
                let rotation = p.rotation * Rotation::from_scaled_axis(turn) * relative0;
                // The joint point is the link origin at design.
                states[b] = BodyNow::at_pose(joint, rotation, com_local);
            }
        }
    }
    states
}

/// The potential of the preloads and of gravity at reduced coordinates `q`, J: what the
/// geometric stiffness is the second derivative of.
pub(super) fn geometric_potential(
    bodies: &[BodyModel],
    dynamic: &[usize],
    elements: &[ElementModel],
    geometry: &[ElementGeometry],
    gravity_m_s2: f64,
    effects: &NonlinearEffects,
    q: &DVector<f64>,
) -> f64 {
    let states = states_at(bodies, dynamic, q);
    let designs: Vec<Design> = bodies.iter().map(Design::of).collect();
    let mut v = 0.0;
    for (e, g) in elements.iter().zip(geometry) {
        let (p, c) = (&states[e.parent], &states[e.child]);
        let (pd, cd) = (&designs[e.parent], &designs[e.child]);
        match e.motion {
            Motion::Translation => {
                // The deflection the preload works through: exact in the parent's rotated
                // axes when it follows the geometry, else as the simulation applies it.
                let d = if effects.preload_geometry {
                    kinematics::translation(g, p, c, pd, cd, true).delta
                } else {
                    g.parent_rotation0.inverse() * kinematics::preload_displacement(g, p, c, pd, cd)
                };
                v -= vec(&e.preload_parent_axes()).dot(d);
            }
            Motion::Torsion => {
                let (phi, _, _) = kinematics::torsion(g, p, c, pd, cd, effects.preload_geometry);
                v -= e.preload.x * phi;
            }
        }
    }
    for &b in dynamic {
        v += bodies[b].mass_kg * gravity_m_s2 * (states[b].com.z - designs[b].com.z);
    }
    v
}
