//! Modal tools shared by the 7-DOF half truck and the linearised 3D truck, for
//! `M q'' + C q' + K q = f`: the state matrix, the modes (eigenvalues of the state matrix,
//! refined with their shapes as null vectors of the quadratic pencil
//! `lambda^2 M + lambda C + K`), and the seat-mode rule.

use nalgebra::{Complex, DMatrix, DVector};

type C64 = Complex<f64>;

/// The state matrix `A = [[0, I], [-M^-1 K, -M^-1 C]]` of `x = [q, q']`; `None` when `M`
/// is singular.
pub fn state_matrix(
    mass: &DMatrix<f64>,
    damping: &DMatrix<f64>,
    stiffness: &DMatrix<f64>,
) -> Option<DMatrix<f64>> {
    let n = mass.nrows();
    let minv = mass.clone().try_inverse()?;
    let mut a = DMatrix::<f64>::zeros(2 * n, 2 * n);
    a.view_mut((0, n), (n, n))
        .copy_from(&DMatrix::identity(n, n));
    a.view_mut((n, 0), (n, n)).copy_from(&(-&minv * stiffness));
    a.view_mut((n, n), (n, n)).copy_from(&(-&minv * damping));
    Some(a)
}

/// One mode: its eigenvalue and shape.
#[derive(Debug, Clone, PartialEq)]
pub struct ModalPair {
    /// Eigenvalue lambda, 1/s (upper half plane for an oscillating mode).
    pub eigenvalue: C64,
    /// Shape over the coordinates, scaled so that its largest component is 1 + 0j.
    pub shape: DVector<C64>,
    /// Whether the eigenvalue is real (no oscillation).
    pub overdamped: bool,
}

impl ModalPair {
    /// Damped natural frequency Im(lambda) / 2 pi, Hz (0 for an over-damped mode).
    pub fn damped_hz(&self) -> f64 {
        self.eigenvalue.im.abs() / std::f64::consts::TAU
    }

    /// Undamped natural frequency |lambda| / 2 pi, Hz.
    pub fn undamped_hz(&self) -> f64 {
        self.eigenvalue.norm() / std::f64::consts::TAU
    }

    /// Damping ratio -Re(lambda) / |lambda|.
    pub fn damping_ratio(&self) -> f64 {
        -self.eigenvalue.re / self.eigenvalue.norm()
    }

    /// The time constant of an overdamped mode, `tau = -1 / lambda` for its real root
    /// (its motion decays as `exp(-t / tau)`), s; `None` for an oscillating mode.
    pub fn time_constant_s(&self) -> Option<f64> {
        self.overdamped.then(|| -1.0 / self.eigenvalue.re)
    }
}

fn complex(m: &DMatrix<f64>) -> DMatrix<C64> {
    m.map(|v| C64::new(v, 0.0))
}

/// The pencil `lambda^2 M + lambda C + K`.
pub fn pencil(
    mass: &DMatrix<f64>,
    damping: &DMatrix<f64>,
    stiffness: &DMatrix<f64>,
    lambda: C64,
) -> DMatrix<C64> {
    complex(mass) * (lambda * lambda) + complex(damping) * lambda + complex(stiffness)
}

/// The modes of `(M, C, K)`, lowest undamped frequency first: the eigenvalues of the
/// state matrix (one of each conjugate pair), each refined by inverse iteration on the
/// pencil for its shape and a Rayleigh-quotient step for the eigenvalue (the pencil is
/// symmetric when M, C and K are; then `phi^T P(lambda) phi = 0` is a quadratic in
/// lambda). Rigid-body modes (lambda = 0) are left out.
pub fn modes(
    mass: &DMatrix<f64>,
    damping: &DMatrix<f64>,
    stiffness: &DMatrix<f64>,
) -> Option<Vec<ModalPair>> {
    let a = state_matrix(mass, damping, stiffness)?;
    let eig = a.complex_eigenvalues();
    let scale = eig.iter().map(|l| l.norm()).fold(0.0, f64::max).max(1e-300);
    let mut out = Vec::with_capacity(mass.nrows() + 2);
    for lam in eig.iter() {
        if lam.norm() <= 1e-9 * scale {
            continue;
        }
        let is_real = lam.im.abs() <= 1e-7 * lam.norm();
        if !is_real && lam.im < 0.0 {
            continue;
        }
        let lam = if is_real { C64::new(lam.re, 0.0) } else { *lam };
        let (lam, shape) = refine(mass, damping, stiffness, lam, is_real);
        out.push(ModalPair {
            eigenvalue: lam,
            shape,
            overdamped: is_real,
        });
    }
    out.sort_by(|x, y| x.eigenvalue.norm().total_cmp(&y.eigenvalue.norm()));
    Some(out)
}

/// The null vector of the pencil at `lambda`, by inverse iteration, with the eigenvalue
/// refined; the shape scaled so that its largest component is 1 + 0j.
///
/// The start vector is no symmetric pattern: a vector of ones has no component along a
/// mode in antiphase (two tandem axles tramping against each other), and iterating from
/// it once walked onto the neighbouring mode's eigenvalue. The refined eigenvalue is kept
/// only where it stays within [`REFINE_MAX_MOVE`] of the one given (the state matrix's
/// eigenvalue is already accurate to far better; the step only polishes it).
pub fn refine(
    mass: &DMatrix<f64>,
    damping: &DMatrix<f64>,
    stiffness: &DMatrix<f64>,
    given: C64,
    is_real: bool,
) -> (C64, DVector<C64>) {
    let n = mass.nrows();
    let (cm, cc, ck) = (complex(mass), complex(damping), complex(stiffness));
    let quad = |m: &DMatrix<C64>, phi: &DVector<C64>| (phi.transpose() * m * phi)[(0, 0)];
    let mut phi = DVector::from_fn(n, |k, _| {
        C64::new(1.0 + 0.5 * (1.7 * k as f64 + 0.3).sin(), 0.0)
    });
    let mut lam = given;
    for _ in 0..3 {
        let shift = lam * (1.0 + 1e-10);
        let p = &cm * (shift * shift) + &cc * shift + &ck;
        let Some(next) = p.lu().solve(&phi) else {
            break;
        };
        let norm = next.norm();
        if !(norm.is_finite() && norm > 0.0) {
            break;
        }
        phi = next / C64::new(norm, 0.0);
        let (a, b, c) = (quad(&cm, &phi), quad(&cc, &phi), quad(&ck, &phi));
        let disc = (b * b - a * c * 4.0).sqrt();
        let r1 = (-b + disc) / (a * 2.0);
        let r2 = (-b - disc) / (a * 2.0);
        let mut next = if (r1 - lam).norm() <= (r2 - lam).norm() {
            r1
        } else {
            r2
        };
        if is_real {
            next.im = 0.0;
        }
        if next.re.is_finite()
            && next.im.is_finite()
            && (next - given).norm() <= REFINE_MAX_MOVE * given.norm()
        {
            lam = next;
        }
    }
    let imax = (0..n)
        .max_by(|a, b| phi[*a].norm().total_cmp(&phi[*b].norm()))
        .unwrap_or(0);
    let pivot = phi[imax];
    if pivot.norm() > 0.0 {
        phi /= pivot;
    }
    (lam, phi)
}

/// How far (relative) a refinement may move an eigenvalue of the state matrix: far more
/// than its rounding, far less than the gap to any mode it could be confused with.
pub const REFINE_MAX_MOVE: f64 = 1e-6;

/// The seat mode is the lightly damped mode (damping ratio below this) in which the seat
/// holds the largest share of the modal kinetic energy. The bound leaves out the nearly
/// critically damped seat-on-cabin mode of scenario 3 (zeta ~ 1, 0.13 Hz), which also
/// moves mostly the seat.
pub const SEAT_MODE_MAX_DAMPING_RATIO: f64 = 0.5;

/// ... and in which the seat holds at least this share of the kinetic energy (the seat
/// modes of Table 4.4 hold 0.22 to 0.25, the chassis and axle modes below 0.02). A heavily
/// damped cabin suspension has no such mode: its seat then has no damped natural
/// frequency to speak of, rather than the chassis mode's.
pub const SEAT_MODE_MIN_ENERGY_FRACTION: f64 = 0.05;

/// What the seat-mode rule needs to know of a mode.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SeatModeFacts {
    /// Damping ratio.
    pub damping_ratio: f64,
    /// Whether the mode does not oscillate.
    pub overdamped: bool,
    /// Share of the modal kinetic energy in the seats, 0..1.
    pub seat_energy_fraction: f64,
    /// Whether the seats move vertically in phase (the symmetric motion the half truck
    /// has; always true with one seat).
    pub seats_in_phase: bool,
}

/// The seat mode, the same rule for every model: among the oscillating modes with damping
/// ratio below [`SEAT_MODE_MAX_DAMPING_RATIO`] in which the seats move in phase and hold
/// at least [`SEAT_MODE_MIN_ENERGY_FRACTION`] of the kinetic energy, the one in which
/// they hold the largest share. Its damped natural frequency is Table 4.4's quantity.
pub fn seat_mode(modes: impl IntoIterator<Item = SeatModeFacts>) -> Option<usize> {
    modes
        .into_iter()
        .enumerate()
        .filter(|(_, m)| {
            !m.overdamped
                && m.damping_ratio < SEAT_MODE_MAX_DAMPING_RATIO
                && m.seats_in_phase
                && m.seat_energy_fraction >= SEAT_MODE_MIN_ENERGY_FRACTION
        })
        .max_by(|a, b| {
            a.1.seat_energy_fraction
                .total_cmp(&b.1.seat_energy_fraction)
        })
        .map(|(i, _)| i)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// One mass on a spring and damper: the analytic eigenvalue.
    #[test]
    fn one_degree_of_freedom() {
        let (m, c, k) = (100.0, 200.0, 1e4);
        let one = |v| DMatrix::from_element(1, 1, v);
        let ms = modes(&one(m), &one(c), &one(k)).unwrap();
        assert_eq!(ms.len(), 1);
        let wn = (k / m).sqrt();
        let zeta = c / (2.0 * (k * m).sqrt());
        assert!((ms[0].undamped_hz() - wn / std::f64::consts::TAU).abs() < 1e-9);
        assert!((ms[0].damping_ratio() - zeta).abs() < 1e-9);
    }

    /// Two equal masses, each on its spring and damper to the ground, joined by a soft
    /// spring (two tandem axles): the in-phase mode at `sqrt(k / m)`, the antiphase one
    /// at `sqrt((k + 2 k_c) / m)`, 0.2 % apart. Each found once, with its own shape: the
    /// antiphase mode has no component along a vector of ones, from which the inverse
    /// iteration once started and walked onto the in-phase mode.
    #[test]
    fn two_coupled_masses_in_phase_and_in_antiphase() {
        let (m, c, k, kc) = (500.0, 3000.0, 1e6, 2e3);
        let mass = DMatrix::from_diagonal_element(2, 2, m);
        let damping = DMatrix::from_diagonal_element(2, 2, c);
        let stiffness = DMatrix::from_row_slice(2, 2, &[k + kc, -kc, -kc, k + kc]);
        let ms = modes(&mass, &damping, &stiffness).unwrap();
        assert_eq!(ms.len(), 2);
        let hz = |kk: f64| (kk / m).sqrt() / std::f64::consts::TAU;
        for (mode, (expected, sign)) in ms.iter().zip([(hz(k), 1.0), (hz(k + 2.0 * kc), -1.0)]) {
            assert!(
                (mode.undamped_hz() / expected - 1.0).abs() < 1e-12,
                "{} Hz against {expected} Hz",
                mode.undamped_hz()
            );
            let ratio = mode.shape[1] / mode.shape[0];
            assert!(
                (ratio - C64::new(sign, 0.0)).norm() < 1e-9,
                "shape ratio {ratio}"
            );
        }
    }
}
