//! The static preload of an element, and its geometry.
//!
//! Every element carries, at the design geometry, the force `P` that holds the truck in
//! static equilibrium there (the model finds it from the static deflection of the
//! linearised truck under gravity; see `multibody::model`). It is part of the element's
//! force in every law (`F = P - K d - ...`) and of its stored energy (`-P . d`).
//!
//! With its geometry (`preload_geometry`), the preload turns with the parent (it acts
//! along the parent's rotated axes) at the child's attachment where that now is, so the
//! weight carried above its supports has the pendulum stiffness `-W h` (the cabin, 0.85 m
//! above its mounts). To first order in the rotations `theta` of parent and child and the
//! motion of the attachment relative to the parent's CG, `dx = u_c + theta_c x r_c - u_p`,
//! with `P` the preload force on the child in world axes, `r_c` and `r_p` the arms from
//! each CG to the attachment:
//!
//! ```text
//!     dF_child  =  theta_p x P                      dF_parent = -dF_child
//!     dT_child  = (theta_c x r_c) x P + r_c x (theta_p x P)
//!     dT_parent = -(dx x P + r_p x (theta_p x P))
//! ```
//!
//! and a preload torque `T` (a torsion bar) turns with the parent: `dT_child = theta_p x T`,
//! `dT_parent = -dT_child`. These are the geometric terms the small-angle kinematics adds
//! ([`preload_geometric_forces`]); with exact kinematics they come out of the rotated
//! geometry itself, and the linearisation takes them from the second derivative of the
//! preloads' and gravity's potential.

use nalgebra::Vector3;

/// How the preload acts when the bodies move.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PreloadGeometry {
    /// Along the design axes at the design lever arms (the half truck's assumption).
    Fixed,
    /// Along the parent's rotated axes at the attachment where it is.
    Follows,
}

/// First-order forces and torques of a preload force `p` (on the child, world axes) from
/// the rotations of parent and child (see the module documentation): `(dF_child,
/// dT_child, dT_parent)`, the parent's force being `-dF_child`.
pub fn preload_geometric_forces(
    p: Vector3<f64>,
    theta_parent: Vector3<f64>,
    theta_child: Vector3<f64>,
    arm_child: Vector3<f64>,
    arm_parent: Vector3<f64>,
    attachment_motion: Vector3<f64>,
) -> (Vector3<f64>, Vector3<f64>, Vector3<f64>) {
    let df = theta_parent.cross(&p);
    let dt_child = theta_child.cross(&arm_child).cross(&p) + arm_child.cross(&df);
    let dt_parent = -(attachment_motion.cross(&p) + arm_parent.cross(&df));
    (df, dt_child, dt_parent)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A weight W carried at height h above its support on a body that turns by theta:
    /// the support's force (W up, following the body) at the turned attachment has the
    /// pendulum moment W h theta about the CG (toppling).
    #[test]
    fn a_weight_above_its_support_has_the_pendulum_moment() {
        let (w, h, theta) = (5000.0, 0.85, 1e-3);
        // The child (cabin) turns about x; its support point is h below its CG; the
        // parent (chassis) does not turn.
        let (_, dt, _) = preload_geometric_forces(
            Vector3::new(0.0, 0.0, w),
            Vector3::zeros(),
            Vector3::new(theta, 0.0, 0.0),
            Vector3::new(0.0, 0.0, -h),
            Vector3::new(0.0, 0.0, 0.3),
            Vector3::zeros(),
        );
        // (theta x r) x P: the support point moves by +h theta in y; with W up this is a
        // moment +W h theta about x: the same sense as the roll, so it topples.
        assert!((dt.x - w * h * theta).abs() < 1e-9, "{dt}");
    }
}
