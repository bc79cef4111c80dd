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

/// The inertia about the CG in world axes for orientation `r`, from the body-frame inertia.
fn world_inertia(r: Rotation, body: &Matrix) -> Matrix {
    let m = Matrix::from_quat(r);
    m * *body * m.transpose()
}

/// The torque that, given to rapier's explicit angular update (`w += h I(n)^-1 tau`, with
/// the world inertia at the step's start), makes a body with the gyroscopic term obey its
/// Euler equations under the applied torque `tau` (world axes, N m).
///
/// `w_n` is the body's angular velocity over the last step (rapier's stored one, rad/s),
/// `r_n` its orientation now, `inertia_body` its inertia about the CG in its own axes.
pub fn equivalent_torque(
    w_n: Vector,
    r_n: Rotation,
    inertia_body: &Matrix,
    tau: Vector,
    h: f64,
) -> Vector {
    let w_new = midpoint_angular_velocity(w_n, r_n, inertia_body, tau, h);
    world_inertia(r_n, inertia_body) * (w_new - w_n) / h
}

/// The angular velocity over the next step (see the module documentation).
pub fn midpoint_angular_velocity(
    w_n: Vector,
    r_n: Rotation,
    inertia_body: &Matrix,
    tau: Vector,
    h: f64,
) -> Vector {
    // The momentum the body carried over the last step, at that step's midpoint.
    let r_last_half = Rotation::from_scaled_axis(-0.5 * h * w_n) * r_n;
    let l_n = world_inertia(r_last_half, inertia_body) * w_n;
    let l_next = l_n + h * tau;
    let inverse_body = inertia_body.inverse();
    let mut w = w_n;
    for _ in 0..ITERATIONS {
        let r_half = Rotation::from_scaled_axis(0.5 * h * w) * r_n;
        let m = Matrix::from_quat(r_half);
        w = m * (inverse_body * (m.transpose() * l_next));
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
        let inertia = Matrix::from_diagonal(Vector::new(1.0, 2.0, 3.0));
        let (mut r, mut w) = (Rotation::IDENTITY, w0);
        // At rest in its orientation before the first step: its momentum is I w0.
        let energy = |r: Rotation, w: Vector| 0.5 * w.dot(world_inertia(r, &inertia) * w);
        let momentum = |r: Rotation, w: Vector| world_inertia(r, &inertia) * w;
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
}
