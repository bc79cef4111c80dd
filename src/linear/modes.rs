//! Modes of the half truck: eigenvalues of the state matrix, mode shapes as null
//! vectors of the quadratic pencil `lambda^2 M + lambda C + K`, and the seat mode.

use nalgebra::{Complex, SMatrix, SVector};

use super::complex_solve::{pencil, solve};
use super::{DofMatrix, HalfTruck, HalfTruckDof, LinearError, N_DOF};

type C64 = Complex<f64>;
type CVector = SVector<C64, N_DOF>;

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

/// One mode of the half truck.
#[derive(Debug, Clone, PartialEq)]
pub struct Mode {
    /// Eigenvalue lambda, 1/s (upper half plane for an oscillating mode).
    pub eigenvalue: C64,
    /// Damped natural frequency Im(lambda) / 2 pi, Hz (0 for an over-damped mode).
    pub damped_hz: f64,
    /// Undamped natural frequency |lambda| / 2 pi, Hz.
    pub undamped_hz: f64,
    /// Damping ratio -Re(lambda) / |lambda|.
    pub damping_ratio: f64,
    /// Mode shape over `q`, scaled so that its largest component is 1 + 0j.
    pub shape: SVector<C64, N_DOF>,
    /// Whether the eigenvalue is real (no oscillation).
    pub overdamped: bool,
    /// Share of the mode's kinetic energy (M-weighted) in the seat, 0..1.
    pub seat_energy_fraction: f64,
}

/// All modes, by undamped frequency, and which one is the seat mode.
#[derive(Debug, Clone, PartialEq)]
pub struct Modes {
    /// The modes, lowest undamped frequency first.
    pub modes: Vec<Mode>,
    /// Index of the seat mode in `modes`.
    pub seat: Option<usize>,
}

impl Modes {
    /// The seat damped natural frequency (Table 4.4's quantity), Hz.
    pub fn seat_damped_hz(&self) -> Option<f64> {
        self.seat.map(|i| self.modes[i].damped_hz)
    }
}

impl HalfTruck {
    /// The state matrix `A = [[0, I], [-M^-1 K, -M^-1 C]]`.
    pub fn state_matrix(&self) -> SMatrix<f64, 14, 14> {
        let minv = inverse_diagonal(&self.mass);
        let mut a = SMatrix::<f64, 14, 14>::zeros();
        a.fixed_view_mut::<N_DOF, N_DOF>(0, N_DOF)
            .copy_from(&DofMatrix::identity());
        a.fixed_view_mut::<N_DOF, N_DOF>(N_DOF, 0)
            .copy_from(&(-minv * self.stiffness));
        a.fixed_view_mut::<N_DOF, N_DOF>(N_DOF, N_DOF)
            .copy_from(&(-minv * self.damping));
        a
    }

    /// Modes: eigenvalues of the state matrix, refined and paired with their shapes.
    pub fn modes(&self) -> Result<Modes, LinearError> {
        let eig = self.state_matrix().complex_eigenvalues();
        let mut modes = Vec::with_capacity(N_DOF + 2);
        for lam in eig.iter() {
            let scale = lam.norm().max(1e-12);
            let is_real = lam.im.abs() <= 1e-7 * scale;
            if !is_real && lam.im < 0.0 {
                continue; // the conjugate of a mode kept already
            }
            let lam = if is_real { C64::new(lam.re, 0.0) } else { *lam };
            let (lam, shape) = self.refine(lam, is_real)?;
            modes.push(self.describe(lam, shape, is_real));
        }
        modes.sort_by(|a, b| a.undamped_hz.total_cmp(&b.undamped_hz));
        let seat = modes
            .iter()
            .enumerate()
            .filter(|(_, m)| {
                !m.overdamped
                    && m.damping_ratio < SEAT_MODE_MAX_DAMPING_RATIO
                    && m.seat_energy_fraction >= SEAT_MODE_MIN_ENERGY_FRACTION
            })
            .max_by(|a, b| {
                a.1.seat_energy_fraction
                    .total_cmp(&b.1.seat_energy_fraction)
            })
            .map(|(i, _)| i);
        Ok(Modes { modes, seat })
    }

    /// Inverse iteration for the null vector of the pencil, then a Rayleigh-quotient
    /// refinement of the eigenvalue (the pencil is symmetric, so the left and right
    /// vectors coincide and `phi^T (lambda^2 M + lambda C + K) phi = 0` is a quadratic in
    /// lambda).
    fn refine(&self, mut lam: C64, is_real: bool) -> Result<(C64, CVector), LinearError> {
        let mut phi = [C64::new(1.0, 0.0); N_DOF];
        let quad = |m: &DofMatrix, phi: &[C64; N_DOF]| -> C64 {
            let mut acc = C64::new(0.0, 0.0);
            for i in 0..N_DOF {
                let mut row = C64::new(0.0, 0.0);
                for j in 0..N_DOF {
                    row += phi[j] * m[(i, j)];
                }
                acc += phi[i] * row;
            }
            acc
        };
        for _ in 0..2 {
            let shift = lam * (1.0 + 1e-10);
            let d = pencil(&self.mass, &self.damping, &self.stiffness, shift);
            phi = solve(d, phi)
                .ok_or_else(|| LinearError::BadArgument("mode shape solve failed".into()))?;
            let n = phi.iter().map(|z| z.norm_sqr()).sum::<f64>().sqrt();
            for z in &mut phi {
                *z /= n;
            }
            let (a, b, c) = (
                quad(&self.mass, &phi),
                quad(&self.damping, &phi),
                quad(&self.stiffness, &phi),
            );
            let disc = (b * b - a * c * 4.0).sqrt();
            let r1 = (-b + disc) / (a * 2.0);
            let r2 = (-b - disc) / (a * 2.0);
            let next = if (r1 - lam).norm() <= (r2 - lam).norm() {
                r1
            } else {
                r2
            };
            if next.re.is_finite() && next.im.is_finite() {
                lam = next;
            }
            if is_real {
                lam.im = 0.0;
            }
        }
        Ok((lam, CVector::from(phi)))
    }

    fn describe(&self, lam: C64, mut shape: CVector, overdamped: bool) -> Mode {
        let (imax, _) = shape
            .iter()
            .enumerate()
            .max_by(|a, b| a.1.norm().total_cmp(&b.1.norm()))
            .expect("7 components");
        let pivot = shape[imax];
        shape /= pivot;
        let energy: f64 = (0..N_DOF)
            .map(|i| self.mass[(i, i)] * shape[i].norm_sqr())
            .sum();
        let seat = HalfTruckDof::Seat.index();
        let w = lam.norm();
        Mode {
            eigenvalue: lam,
            damped_hz: lam.im.abs() / std::f64::consts::TAU,
            undamped_hz: w / std::f64::consts::TAU,
            damping_ratio: -lam.re / w,
            shape,
            overdamped,
            seat_energy_fraction: self.mass[(seat, seat)] * shape[seat].norm_sqr() / energy,
        }
    }
}

pub(crate) fn inverse_diagonal(m: &DofMatrix) -> DofMatrix {
    DofMatrix::from_diagonal(&m.diagonal().map(|v| 1.0 / v))
}
