//! Whether a step is stable for the scheme as the simulation runs it, on the linearised
//! truck: symplectic Euler (rapier's one substep), the springs at the step's start and the
//! dampers fed the velocity extrapolated to it from the last three steps' velocities
//! (`integrator.rs`, weights [`DAMPER_VELOCITY_WEIGHTS`]). In reduced coordinates, with
//! `w = 15/8 v[n-1/2] - 5/4 v[n-3/2] + 3/8 v[n-5/2]`,
//!
//! ```text
//!     v[n+1/2] = v[n-1/2] + h M^-1 (-K q[n] - C w)        q[n+1] = q[n] + h v[n+1/2]
//! ```
//!
//! a linear map of `[q[n], v[n-1/2], v[n-3/2], v[n-5/2]]`, stable when its spectral radius
//! is at most one. The extrapolation that makes the dampers second order narrows the
//! scheme's stability for damped modes: a single mode of frequency `omega` and damping ratio
//! `zeta` is stable for `h omega` below 1.68 at `zeta = 0.05`, 1.04 at 0.2, 0.53 at 0.5 and
//! 0.28 at 1, and an overdamped one for `h (|lambda_1| + |lambda_2|) < 0.571`. The thesis
//! truck's overdamped chassis-pitch pair (-107 and -40 1/s) is unstable at 4 ms, though
//! `h |lambda|` is only 0.43 there.

use nalgebra::{Complex, DMatrix, DVector};

/// Weights of the damper velocity, for the velocities over the last three steps (newest
/// first): the quadratic extrapolation half a step ahead of the newest.
pub const DAMPER_VELOCITY_WEIGHTS: [f64; 3] = [1.875, -1.25, 0.375];

/// Below this `h |lambda|_max` the scheme is stable for any damping (a single mode's
/// boundary is lowest, `h omega = 0.28`, when it is critically damped), and the full
/// check is skipped.
pub const SURELY_STABLE: f64 = 0.25;

/// A spectral radius this far above one is an instability (below: round-off of a mode
/// without damping).
pub const RADIUS_TOLERANCE: f64 = 1e-9;

/// The one-step map of the scheme for `M q'' + C q' + K q = 0` at step `h_s`; `None` when
/// `M` is singular.
pub fn amplification(
    mass: &DMatrix<f64>,
    damping: &DMatrix<f64>,
    stiffness: &DMatrix<f64>,
    h_s: f64,
) -> Option<DMatrix<f64>> {
    let n = mass.nrows();
    let minv = mass.clone().try_inverse()?;
    let (mk, mc) = (&minv * stiffness * h_s, &minv * damping * h_s);
    let mut a = DMatrix::<f64>::zeros(4 * n, 4 * n);
    // The new velocity.
    let mut row_v = DMatrix::<f64>::zeros(n, 4 * n);
    row_v.view_mut((0, 0), (n, n)).copy_from(&(-&mk));
    for (j, w) in DAMPER_VELOCITY_WEIGHTS.iter().enumerate() {
        let mut block = -&mc * *w;
        if j == 0 {
            block += DMatrix::<f64>::identity(n, n);
        }
        row_v.view_mut((0, n * (j + 1)), (n, n)).copy_from(&block);
    }
    // The new position: q + h v_new.
    let mut row_q = &row_v * h_s;
    for i in 0..n {
        row_q[(i, i)] += 1.0;
    }
    a.view_mut((0, 0), (n, 4 * n)).copy_from(&row_q);
    a.view_mut((n, 0), (n, 4 * n)).copy_from(&row_v);
    // The older velocities shift by one.
    for i in 0..2 * n {
        a[(2 * n + i, n + i)] = 1.0;
    }
    Some(a)
}

/// The largest modulus of the map's eigenvalues, and that eigenvalue.
pub fn spectral_radius(a: &DMatrix<f64>) -> (f64, Complex<f64>) {
    a.complex_eigenvalues().iter().map(|l| (l.norm(), *l)).fold(
        (0.0, Complex::new(0.0, 0.0)),
        |m, x| if x.0 > m.0 { x } else { m },
    )
}

/// Whether the scheme is stable at `h_s`.
pub fn is_stable(
    mass: &DMatrix<f64>,
    damping: &DMatrix<f64>,
    stiffness: &DMatrix<f64>,
    h_s: f64,
) -> bool {
    amplification(mass, damping, stiffness, h_s)
        .is_some_and(|a| spectral_radius(&a).0 <= 1.0 + RADIUS_TOLERANCE)
}

/// The largest stable step below `h_s` (to 1 %, by bisection), s.
pub fn largest_stable_step_s(
    mass: &DMatrix<f64>,
    damping: &DMatrix<f64>,
    stiffness: &DMatrix<f64>,
    h_s: f64,
) -> f64 {
    let (mut lo, mut hi) = (0.0, h_s);
    while hi - lo > 0.01 * hi {
        let mid = 0.5 * (lo + hi);
        if is_stable(mass, damping, stiffness, mid) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    lo
}

/// The positions part of the map's eigenvector for `mu` (by inverse iteration).
pub fn unstable_shape(a: &DMatrix<f64>, mu: Complex<f64>) -> Option<DVector<Complex<f64>>> {
    let n4 = a.nrows();
    let shift = mu * (1.0 + 1e-10);
    let m = a.map(|v| Complex::new(v, 0.0)) - DMatrix::<Complex<f64>>::identity(n4, n4) * shift;
    let lu = m.lu();
    let mut x = DVector::from_element(n4, Complex::new(1.0, 0.0));
    for _ in 0..2 {
        x = lu.solve(&x)?;
        let norm = x.norm();
        if !(norm.is_finite() && norm > 0.0) {
            return None;
        }
        x /= Complex::new(norm, 0.0);
    }
    Some(x.rows(0, n4 / 4).into_owned())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn one(v: f64) -> DMatrix<f64> {
        DMatrix::from_element(1, 1, v)
    }

    /// One mass on a spring and a damper: the scheme's boundaries quoted above, and the
    /// map against the scheme stepped by hand.
    #[test]
    fn one_mass_boundaries_and_the_stepped_scheme() {
        let (m, k) = (100.0_f64, 1e4_f64);
        let omega = (k / m).sqrt();
        let boundary = |zeta: f64| {
            let c = 2.0 * zeta * omega * m;
            largest_stable_step_s(&one(m), &one(c), &one(k), 1.0) * omega
        };
        for (zeta, expected) in [(0.05, 1.68), (0.2, 1.04), (0.5, 0.53), (1.0, 0.28)] {
            let b = boundary(zeta);
            assert!((b / expected - 1.0).abs() < 0.02, "zeta {zeta}: {b}");
        }
        // The map is the scheme: step it by hand from a state and compare.
        let (c, h) = (800.0, 0.003);
        let a = amplification(&one(m), &one(c), &one(k), h).unwrap();
        let (q, v1, v2, v3) = (0.01, 0.2, -0.1, 0.05);
        let w = 1.875 * v1 - 1.25 * v2 + 0.375 * v3;
        let v_new = v1 + h * (-k * q - c * w) / m;
        let q_new = q + h * v_new;
        let x = a * DVector::from_vec(vec![q, v1, v2, v3]);
        assert!((x[0] - q_new).abs() < 1e-15 && (x[1] - v_new).abs() < 1e-15);
        assert!(x[2] == v1 && x[3] == v2);
    }
}
