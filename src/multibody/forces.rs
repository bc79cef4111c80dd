//! The force elements of the simulation: each law evaluated on its element's kinematics,
//! its force applied to the two bodies as the preload's geometry says, and what the
//! energy balance needs of it.
//!
//! How the forces act (the element's law force `f` holds the preload `P`):
//! - large rotations, preload geometry on: `R_p f` at the child's attachment where it is;
//! - large rotations, preload geometry off: `R_p (f - P)` there, and `R_0 P` at the design
//!   lever arms;
//! - small-angle kinematics: `R_0 f` at the design lever arms, plus (preload geometry on)
//!   the preload's first-order geometric terms (`crate::elements::preload_geometric_forces`),
//!   so that the small-angle truck is exactly the linearised one.
//!
//! Energy: each element's stored energy is its law's; what the bodies did on it over a
//! step, less the change of its stored energy, is what it dissipated (a damper's work, a
//! tyre's release of its deflection when it leaves its plate):
//! `dD = -(f0 - P + f1 - P)/2 . (d1 - d0) - P . (dp1 - dp0) - (V1 - V0)`, with `dp` the
//! deflection the preload works through.

use rapier3d_f64::prelude::Vector;

use super::kinematics::{self, BodyNow, Design, ElementGeometry, na, vec};
use super::model::MultibodyModel;
use super::state::ElementNow;
use crate::elements::{LawInput, Motion, preload_geometric_forces};

/// Evaluates every element on the bodies' states and sums their forces and torques on
/// each body (world axes, torques about the CGs).
#[allow(clippy::too_many_arguments)]
pub(crate) fn apply(
    model: &MultibodyModel,
    geometry: &[ElementGeometry],
    designs: &[Design],
    now: &[BodyNow],
    law_state: &mut [Vec<f64>],
    out: &mut [ElementNow],
    force: &mut [Vector],
    torque: &mut [Vector],
) {
    for f in force.iter_mut().chain(torque.iter_mut()) {
        *f = Vector::ZERO;
    }
    let large = model.effects.large_rotations;
    let follows = model.effects.preload_geometry;
    for (k, e) in model.elements.iter().enumerate() {
        let g = &geometry[k];
        let (p, c) = (&now[e.parent], &now[e.child]);
        let (pd, cd) = (&designs[e.parent], &designs[e.child]);
        let preload = vec(&e.preload);
        match e.motion {
            Motion::Torsion => {
                let (phi, rate, axis) = kinematics::torsion(g, p, c, pd, cd, large);
                let x = LawInput {
                    deflection: nalgebra::Vector3::new(phi, 0.0, 0.0),
                    rate: nalgebra::Vector3::new(rate, 0.0, 0.0),
                };
                let o = e.evaluate(&x, &mut law_state[k]);
                let t = o.force.x;
                // The preload's part about the design axis when it does not follow.
                let axis0 = g.parent_rotation0 * Vector::X;
                let tw = if follows || !large {
                    axis * t
                } else {
                    axis * (t - e.preload.x) + axis0 * e.preload.x
                };
                let mut tc = tw;
                let mut tp = -tw;
                if follows && !large {
                    // First order: the preload torque turns with the parent.
                    let theta_p = p.rotation_vector(pd);
                    let d = theta_p.cross(axis0 * e.preload.x);
                    tc += d;
                    tp -= d;
                }
                torque[e.child] += tc;
                torque[e.parent] += tp;
                let preload_phi = if follows {
                    kinematics::torsion(g, p, c, pd, cd, true).0
                } else {
                    phi
                };
                out[k] = ElementNow {
                    extension_m: phi,
                    compression_n: t,
                    static_n: e.preload.x,
                    contact: o.engaged,
                    elastic_j: o.stored_energy_j + e.preload.x * phi,
                    stored_j: o.stored_energy_j + e.preload.x * (phi - preload_phi),
                    delta: Vector::new(phi, 0.0, 0.0),
                    preload_delta: Vector::new(preload_phi, 0.0, 0.0),
                    working_force: Vector::new(t - e.preload.x, 0.0, 0.0),
                    plate_force_n: 0.0,
                    plate_z_m: 0.0,
                };
            }
            Motion::Translation => {
                let kin = kinematics::translation(g, p, c, pd, cd, large);
                let x = LawInput {
                    deflection: e.to_element(na(kin.delta)),
                    rate: e.to_element(na(kin.rate)),
                };
                let o = e.evaluate(&x, &mut law_state[k]);
                // The law's force in the parent's axes, with and without its preload.
                let f_parent = vec(&e.to_parent(o.force));
                let p_parent = vec(&e.preload_parent_axes());
                let (fw, pw) = if o.engaged {
                    (
                        kin.to_world * (f_parent - p_parent),
                        g.parent_rotation0 * p_parent,
                    )
                } else {
                    (Vector::ZERO, Vector::ZERO)
                };
                let engaged = o.engaged;
                let total = if !engaged {
                    Vector::ZERO
                } else if large && follows {
                    // Everything along the parent's rotated axes, at the attachment.
                    let all = kin.to_world * f_parent;
                    torque[e.child] += (kin.at_child - c.com).cross(all);
                    torque[e.parent] -= (kin.at_parent - p.com).cross(all);
                    all
                } else {
                    // The elastic part where the kinematics puts it; the preload along
                    // the design axes at the design lever arms.
                    torque[e.child] += (kin.at_child - c.com).cross(fw) + g.child_arm_com.cross(pw);
                    torque[e.parent] -=
                        (kin.at_parent - p.com).cross(fw) + g.parent_arm_com.cross(pw);
                    let mut all = fw + pw;
                    if follows && !large {
                        // The preload's first-order geometric terms.
                        let (th_p, th_c) = (p.rotation_vector(pd), c.rotation_vector(cd));
                        let moved =
                            c.small_angle_displacement(cd, g.child_arm_origin) - (p.com - pd.com);
                        let (df, dtc, dtp) = preload_geometric_forces(
                            na(pw),
                            na(th_p),
                            na(th_c),
                            na(g.child_arm_com),
                            na(g.parent_arm_com),
                            na(moved),
                        );
                        let df = vec(&df);
                        torque[e.child] += vec(&dtc);
                        torque[e.parent] += vec(&dtp);
                        all += df;
                    }
                    all
                };
                force[e.child] += total;
                force[e.parent] -= total;
                // The deflection the preload works through.
                let preload_delta = if follows {
                    if large {
                        kin.delta
                    } else {
                        kinematics::translation(g, p, c, pd, cd, true).delta
                    }
                } else {
                    g.parent_rotation0.inverse() * kinematics::small_angle_relative(g, p, c, pd, cd)
                };
                let delta_e = vec(&x.deflection);
                let preload_delta_e = vec(&e.to_element(na(preload_delta)));
                let on_plate = e.on_plate(&model.bodies);
                out[k] = ElementNow {
                    extension_m: x.deflection.z,
                    compression_n: o.force.z,
                    static_n: e.preload.z,
                    contact: engaged,
                    elastic_j: o.stored_energy_j + preload.dot(delta_e),
                    stored_j: o.stored_energy_j + preload.dot(delta_e - preload_delta_e),
                    delta: delta_e,
                    preload_delta: preload_delta_e,
                    working_force: vec(&o.force) - preload,
                    plate_force_n: if on_plate { total.z } else { 0.0 },
                    plate_z_m: if on_plate {
                        p.origin.z - pd.origin.z
                    } else {
                        0.0
                    },
                };
            }
        }
    }
}
