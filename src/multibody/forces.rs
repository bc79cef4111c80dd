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

use super::MultibodyError;
use super::kinematics::{self, BodyNow, Design, ElementGeometry, na, vec};
use super::model::MultibodyModel;
use super::parts::{BodyModel, ElementModel};
use super::state::ElementNow;
use crate::elements::{LawInput, Motion, preload_geometric_forces};

/// What the force pass calls for element `k` before its law, with its state and the law's
/// state: an element's co-simulation slave sets its force there (`controlled.rs`).
pub(crate) type Exchange<'a> =
    dyn FnMut(usize, &LawInput, &mut [f64]) -> Result<(), MultibodyError> + 'a;

/// Evaluates every element on the bodies' states and sums their forces and torques on
/// each body (world axes, torques about the CGs); `step_s` is the physics step the forces
/// act over ([`LawInput::step_s`]).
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
    step_s: f64,
    exchange: &mut Exchange,
) -> Result<(), MultibodyError> {
    for f in force.iter_mut().chain(torque.iter_mut()) {
        *f = Vector::ZERO;
    }
    let mut sums = Sums { force, torque };
    for (k, e) in model.elements.iter().enumerate() {
        let at = Acting {
            element: e,
            geometry: &geometry[k],
            parent: &now[e.parent],
            child: &now[e.child],
            parent_design: &designs[e.parent],
            child_design: &designs[e.child],
            large: model.effects.large_rotations,
            follows: model.effects.preload_geometry,
            step_s,
        };
        out[k] = match e.motion {
            Motion::Torsion => torsion(&at, &mut law_state[k], &mut sums),
            Motion::Translation => {
                let exchange = |x: &LawInput, held: &mut [f64]| exchange(k, x, held);
                translation(&at, &model.bodies, &mut law_state[k], &mut sums, exchange)?
            }
        };
    }
    Ok(())
}

/// One element where it acts: its two bodies now and at design, and the effects modelled.
struct Acting<'a> {
    element: &'a ElementModel,
    geometry: &'a ElementGeometry,
    parent: &'a BodyNow,
    child: &'a BodyNow,
    parent_design: &'a Design,
    child_design: &'a Design,
    /// Large-rotation kinematics (else small-angle, about the design).
    large: bool,
    /// The preload turns with the bodies (its geometric stiffness).
    follows: bool,
    /// The physics step the force acts over, s.
    step_s: f64,
}

/// The forces and torques on every body, summed over the elements.
struct Sums<'a> {
    force: &'a mut [Vector],
    torque: &'a mut [Vector],
}

/// A torsion element: its moment about its axis on the two bodies.
fn torsion(at: &Acting, law_state: &mut [f64], sums: &mut Sums) -> ElementNow {
    let (e, g) = (at.element, at.geometry);
    let (p, c, pd, cd) = (at.parent, at.child, at.parent_design, at.child_design);
    let (phi, rate, axis) = kinematics::torsion(g, p, c, pd, cd, at.large);
    let x = LawInput {
        deflection: nalgebra::Vector3::new(phi, 0.0, 0.0),
        rate: nalgebra::Vector3::new(rate, 0.0, 0.0),
        step_s: at.step_s,
        ..LawInput::default()
    };
    let o = e.evaluate(&x, law_state);
    let t = o.force.x;
    // The preload's part about the design axis when it does not follow.
    let axis0 = g.parent_rotation0 * Vector::X;
    let tw = if at.follows || !at.large {
        axis * t
    } else {
        axis * (t - e.preload.x) + axis0 * e.preload.x
    };
    let mut tc = tw;
    let mut tp = -tw;
    if at.follows && !at.large {
        // First order: the preload torque turns with the parent.
        let theta_p = p.rotation_vector(pd);
        let d = theta_p.cross(axis0 * e.preload.x);
        tc += d;
        tp -= d;
    }
    sums.torque[e.child] += tc;
    sums.torque[e.parent] += tp;
    let preload_phi = if at.follows {
        kinematics::torsion(g, p, c, pd, cd, true).0
    } else {
        phi
    };
    ElementNow {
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
    }
}

/// A translational element: its force on the two bodies at their attachments, the torques
/// of its lever arms, and what it does on a plate (a tyre's wheel load).
fn translation(
    at: &Acting,
    bodies: &[BodyModel],
    law_state: &mut [f64],
    sums: &mut Sums,
    mut exchange: impl FnMut(&LawInput, &mut [f64]) -> Result<(), MultibodyError>,
) -> Result<ElementNow, MultibodyError> {
    let (e, g) = (at.element, at.geometry);
    let (p, c, pd, cd) = (at.parent, at.child, at.parent_design, at.child_design);
    let kin = kinematics::translation(g, p, c, pd, cd, at.large);
    let x = LawInput {
        deflection: e.to_element(na(kin.delta)),
        rate: e.to_element(na(kin.rate)),
        child_velocity: e.to_element(na(kin.child_velocity)),
        parent_velocity: e.to_element(na(kin.parent_velocity)),
        step_s: at.step_s,
    };
    // An element with a co-simulation slave: its force at a communication point.
    exchange(&x, law_state)?;
    let o = e.evaluate(&x, law_state);
    let total = if !o.engaged {
        Vector::ZERO
    } else if at.large && at.follows {
        // Everything along the parent's rotated axes, at the attachment.
        let all = kin.to_world * vec(&e.to_parent(o.force));
        sums.torque[e.child] += (kin.at_child - c.com).cross(all);
        sums.torque[e.parent] -= (kin.at_parent - p.com).cross(all);
        all
    } else {
        design_arm_force(at, &kin, &o.force, sums)
    };
    sums.force[e.child] += total;
    sums.force[e.parent] -= total;
    // The deflection the preload works through.
    let preload_delta = if at.follows {
        if at.large {
            kin.delta
        } else {
            kinematics::translation(g, p, c, pd, cd, true).delta
        }
    } else {
        g.parent_rotation0.inverse() * kinematics::preload_displacement(g, p, c, pd, cd)
    };
    let preload = vec(&e.preload);
    let delta_e = vec(&x.deflection);
    let preload_delta_e = vec(&e.to_element(na(preload_delta)));
    let on_plate = e.on_plate(bodies);
    Ok(ElementNow {
        extension_m: x.deflection.z,
        compression_n: o.force.z,
        static_n: e.preload.z,
        contact: o.engaged,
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
    })
}

/// An engaged translational element's force when the preload does not act at the moved
/// attachment: the elastic part where the kinematics puts it, the preload along the design
/// axes at the design lever arms, plus (small angles, preload geometry on) the preload's
/// first-order geometric terms. Adds the torques; returns the force on the child.
fn design_arm_force(
    at: &Acting,
    kin: &kinematics::Translation,
    law_force: &nalgebra::Vector3<f64>,
    sums: &mut Sums,
) -> Vector {
    let (e, g) = (at.element, at.geometry);
    let (p, c, pd, cd) = (at.parent, at.child, at.parent_design, at.child_design);
    // The law's force in the parent's axes, with and without its preload.
    let f_parent = vec(&e.to_parent(*law_force));
    let p_parent = vec(&e.preload_parent_axes());
    let fw = kin.to_world * (f_parent - p_parent);
    let pw = g.parent_rotation0 * p_parent;
    sums.torque[e.child] += (kin.at_child - c.com).cross(fw) + g.child_arm_com.cross(pw);
    sums.torque[e.parent] -= (kin.at_parent - p.com).cross(fw) + g.parent_arm_com.cross(pw);
    let mut all = fw + pw;
    if at.follows && !at.large {
        let (th_p, th_c) = (p.rotation_vector(pd), c.rotation_vector(cd));
        let moved = c.small_angle_displacement(cd, g.child_arm_origin) - (p.com - pd.com);
        let (df, dtc, dtp) = preload_geometric_forces(
            na(pw),
            na(th_p),
            na(th_c),
            na(g.child_arm_com),
            na(g.parent_arm_com),
            na(moved),
        );
        sums.torque[e.child] += vec(&dtc);
        sums.torque[e.parent] += vec(&dtp);
        all += vec(&df);
    }
    all
}
