//! The gyroscopic term of the Euler equations, `I w' + w x (I w) = tau`, applied by
//! truckride rather than by rapier.
//!
//! Rapier's own treatment (`gyroscopic_forces_enabled`) adds the term explicitly and caps
//! the momentum's magnitude: it keeps the kinetic energy of a free tumbling body to 3e-7,
//! but lets the direction of its world angular momentum drift by 0.36 % in 10 s at the
//! truck's 2 ms step (measured on a free body with inertias 1, 2, 3 kg m^2 spinning at
//! 6 rad/s about its intermediate axis). Here the world angular momentum `L = R I R^T w`
//! changes only by the applied torque, `L(n+1) = L(n) + h tau`, and the angular velocity
//! over the step is taken at the step's midpoint orientation (implicit midpoint rule):
//! `w = R(n+1/2) I^-1 R(n+1/2)^T L(n+1)`, `R(n+1/2) = exp(h w / 2) R(n)`, solved by fixed
//! point. Rapier is then handed the torque that takes its explicit update to that `w`.
//! A torque-free body keeps `L` exactly and its energy to second order in `h w`.
//!
//! With `large_rotations` off the term is off (it is second order in the rotation rates).

use rapier3d_f64::prelude::{Matrix, Rotation, Vector};

/// Fixed-point iterations for the midpoint angular velocity (each gains a factor of about
/// `h |w|`, 0.01 for the truck: three are far more than enough).
const ITERATIONS: usize = 3;

/// Below this rotation angle (rad) [`small_rotation`] takes the series of the half-angle's
/// sine and cosine: its first neglected term is below 1e-16 of the value there.
const SERIES_ANGLE_RAD: f64 = 0.1;

/// A body's inertia about its CG in its own axes, kg m^2, with its inverse: made once per
/// body, so that a step rotates vectors, never matrices.
#[derive(Debug, Clone, Copy)]
pub struct BodyInertia {
    /// The inertia, body axes, kg m^2.
    pub body: Matrix,
    /// Its inverse, 1/(kg m^2).
    pub inverse: Matrix,
}

impl BodyInertia {
    /// The inertia of a body (body axes, kg m^2) with its inverse.
    pub fn new(body: Matrix) -> Self {
        // A body without rotational inertia (the ground) has no gyroscopic term.
        let det = body.determinant();
        BodyInertia {
            body,
            inverse: if det.is_finite() && det > 0.0 {
                body.inverse()
            } else {
                Matrix::ZERO
            },
        }
    }
}

/// `R M R^T v` for an orientation `r`: a body-axes matrix applied to a world vector.
fn in_world(r: Rotation, m: &Matrix, v: Vector) -> Vector {
    r * (*m * (r.inverse() * v))
}

/// The rotation by the scaled axis `v` (angle |v|, rad), as `Rotation::from_scaled_axis`,
/// by the half angle's series where the angle is small (a step's rotation, 0.01 rad): no
/// square root, sine or cosine in the step.
pub fn small_rotation(v: Vector) -> Rotation {
    let angle2 = v.length_squared();
    if angle2 >= SERIES_ANGLE_RAD * SERIES_ANGLE_RAD {
        return Rotation::from_scaled_axis(v);
    }
    // With a = angle / 2: cos a and sin(a) / angle = (sin a / a) / 2.
    let a2 = 0.25 * angle2;
    let cos = 1.0 - a2 / 2.0 * (1.0 - a2 / 12.0 * (1.0 - a2 / 30.0 * (1.0 - a2 / 56.0)));
    let sinc_half = 0.5 * (1.0 - a2 / 6.0 * (1.0 - a2 / 20.0 * (1.0 - a2 / 42.0)));
    Rotation::from_xyzw(v.x * sinc_half, v.y * sinc_half, v.z * sinc_half, cos)
}

/// The torque that, given to rapier's explicit angular update (`w += h I(n)^-1 tau`, with
/// the world inertia at the step's start), makes a body with the gyroscopic term obey its
/// Euler equations under the applied torque `tau` (world axes, N m).
///
/// `w_n` is the body's angular velocity over the last step (rapier's stored one, rad/s),
/// `r_n` its orientation now, `inertia` its inertia about the CG in its own axes.
pub fn equivalent_torque(
    w_n: Vector,
    r_n: Rotation,
    inertia: &BodyInertia,
    tau: Vector,
    h: f64,
) -> Vector {
    let w_new = midpoint_angular_velocity(w_n, r_n, inertia, tau, h);
    in_world(r_n, &inertia.body, w_new - w_n) / h
}

/// The angular velocity over the next step (see the module documentation).
pub fn midpoint_angular_velocity(
    w_n: Vector,
    r_n: Rotation,
    inertia: &BodyInertia,
    tau: Vector,
    h: f64,
) -> Vector {
    // The momentum the body carried over the last step, at that step's midpoint.
    let r_last_half = small_rotation(-0.5 * h * w_n) * r_n;
    let l_next = in_world(r_last_half, &inertia.body, w_n) + h * tau;
    let mut w = w_n;
    for _ in 0..ITERATIONS {
        let r_half = small_rotation(0.5 * h * w) * r_n;
        w = in_world(r_half, &inertia.inverse, l_next);
    }
    w
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A free body integrated as the simulation does: the midpoint angular velocity, then
    /// the orientation advanced by it over the step (rapier's position update).
    /// Returns the largest relative change of energy and of world angular momentum, and the
    /// largest angle between the spin (in body axes) and its first axis, as 1 - cos.
    fn tumble(w0: Vector, seconds: f64, h: f64) -> (f64, f64, f64) {
        let matrix = Matrix::from_diagonal(Vector::new(1.0, 2.0, 3.0));
        let inertia = BodyInertia::new(matrix);
        let world_inertia = |r: Rotation, m: &Matrix| {
            let rm = Matrix::from_quat(r);
            rm * *m * rm.transpose()
        };
        let (mut r, mut w) = (Rotation::IDENTITY, w0);
        // At rest in its orientation before the first step: its momentum is I w0.
        let energy = |r: Rotation, w: Vector| 0.5 * w.dot(world_inertia(r, &matrix) * w);
        let momentum = |r: Rotation, w: Vector| world_inertia(r, &matrix) * w;
        let r_back = Rotation::from_scaled_axis(0.5 * h * w0);
        let (e0, l0) = (energy(r_back, w0), momentum(r_back, w0));
        let (mut de, mut dl, mut off) = (0.0f64, 0.0f64, 0.0f64);
        for _ in 0..(seconds / h) as usize {
            w = midpoint_angular_velocity(w, r, &inertia, Vector::ZERO, h);
            let r_half = Rotation::from_scaled_axis(0.5 * h * w) * r;
            r = Rotation::from_scaled_axis(h * w) * r;
            de = de.max((energy(r_half, w) / e0 - 1.0).abs());
            dl = dl.max((momentum(r_half, w) - l0).length() / l0.length());
            let wb = r.inverse() * w;
            off = off.max(1.0 - wb.dot(w0).abs() / (wb.length() * w0.length()));
        }
        (de, dl, off)
    }

    #[test]
    fn a_free_body_keeps_its_energy_and_momentum_while_it_tumbles() {
        // About the intermediate axis (y), perturbed: it tumbles (the spin leaves y, far).
        let (de, dl, off) = tumble(Vector::new(0.01, 6.0, 0.01), 10.0, 0.002);
        assert!(de < 1e-3 && dl < 1e-3, "energy {de:e}, momentum {dl:e}");
        assert!(off > 0.5, "it did not tumble: {off}");
        // About the largest axis (z): it stays there.
        let (de, dl, off) = tumble(Vector::new(0.01, 0.01, 6.0), 10.0, 0.002);
        assert!(de < 1e-3 && dl < 1e-3 && off < 1e-3, "{de:e} {dl:e} {off}");
    }

    /// The series rotation equals the library's exponential to rounding below its bound,
    /// and is the library's above it.
    #[test]
    fn a_small_rotation_is_the_exponential_of_its_scaled_axis() {
        for angle in [0.0, 1e-8, 1e-3, 0.01, 0.05, 0.0999, 0.1, 0.5, 2.0] {
            let v = Vector::new(0.3, -0.8, 0.52).normalize() * angle;
            let (a, b) = (small_rotation(v), Rotation::from_scaled_axis(v));
            let d = (a.x - b.x).abs() + (a.y - b.y).abs() + (a.z - b.z).abs() + (a.w - b.w).abs();
            assert!(d < 4e-16, "angle {angle}: {a:?} against {b:?}");
        }
    }
}
