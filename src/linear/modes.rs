//! Modes of the half truck, by the modal tools it shares with the linearised 3D truck
//! ([`super::modal`]): eigenvalues of the state matrix, shapes as null vectors of the
//! quadratic pencil, and the one seat-mode rule.

use nalgebra::{Complex, DMatrix, DVector};

use super::modal::{self, SeatModeFacts};
use super::{HalfTruck, HalfTruckDof, LinearError};

type C64 = Complex<f64>;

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
    pub shape: DVector<C64>,
    /// Whether the eigenvalue is real (no oscillation).
    pub overdamped: bool,
    /// An overdamped mode's time constant `-1 / lambda`, s (`None` when it oscillates).
    pub time_constant_s: Option<f64>,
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
    /// The state matrix `A = [[0, I], [-M^-1 K, -M^-1 C]]` (by the shared builder).
    pub fn state_matrix(&self) -> DMatrix<f64> {
        modal::state_matrix(&self.mass, &self.damping, &self.stiffness)
            .expect("the half truck's mass matrix is diagonal and positive")
    }

    /// Modes, refined, with the seat mode marked.
    pub fn modes(&self) -> Result<Modes, LinearError> {
        let pairs = modal::modes(&self.mass, &self.damping, &self.stiffness)
            .ok_or_else(|| LinearError::BadArgument("the mass matrix is singular".into()))?;
        let seat = self.index(HalfTruckDof::Seat);
        let n = self.n_dof();
        let modes: Vec<Mode> = pairs
            .into_iter()
            .map(|p| {
                let shape = DVector::<C64>::from_iterator(n, p.shape.iter().copied());
                let energy: f64 = (0..n)
                    .map(|i| self.mass[(i, i)] * shape[i].norm_sqr())
                    .sum();
                Mode {
                    time_constant_s: p.time_constant_s(),
                    eigenvalue: p.eigenvalue,
                    damped_hz: p.damped_hz(),
                    undamped_hz: p.undamped_hz(),
                    damping_ratio: p.damping_ratio(),
                    seat_energy_fraction: self.mass[(seat, seat)] * shape[seat].norm_sqr() / energy,
                    shape,
                    overdamped: p.overdamped,
                }
            })
            .collect();
        let seat = modal::seat_mode(modes.iter().map(|m| SeatModeFacts {
            damping_ratio: m.damping_ratio,
            overdamped: m.overdamped,
            seat_energy_fraction: m.seat_energy_fraction,
            seats_in_phase: true,
        }));
        Ok(Modes { modes, seat })
    }
}

pub(crate) fn inverse_diagonal(m: &DMatrix<f64>) -> DMatrix<f64> {
    DMatrix::from_diagonal(&m.diagonal().map(|v| 1.0 / v))
}
