//! The modes of the linearised 3D truck: each with its frequencies, damping, shape and
//! the kinetic energy of each body per motion, and the seat mode.

use nalgebra::{Complex, DVector};

use super::Linearised;
use super::rows::complex;
use crate::linear::modal::{self, ModalPair, SeatModeFacts};
use crate::multibody::parts::BodyModel;
use crate::vehicle::BodyRole;

type C64 = Complex<f64>;

impl Linearised {
    /// Modes of the linearised truck with their names and the seat mode.
    pub(crate) fn modes(&self, bodies: &[BodyModel]) -> Option<LinearisedModes> {
        let pairs = modal::modes(&self.mass, &self.damping, &self.stiffness)?;
        let seats: Vec<usize> = self
            .dynamic
            .iter()
            .enumerate()
            .filter(|(_, b)| {
                matches!(
                    bodies[**b].role,
                    BodyRole::DriverSeat | BodyRole::CodriverSeat
                )
            })
            .map(|(k, _)| k)
            .collect();
        let modes: Vec<LinearisedMode> = pairs
            .into_iter()
            .map(|p| {
                let body = complex(&self.basis) * &p.shape;
                self.describe(p, body, &seats)
            })
            .collect();
        let seat = modal::seat_mode(modes.iter().map(|m| m.seat_facts));
        Some(LinearisedModes {
            modes,
            seat,
            bodies: self
                .dynamic
                .iter()
                .map(|&b| ModeBody {
                    name: bodies[b].name.clone(),
                    role: bodies[b].role,
                    mass_kg: bodies[b].mass_kg,
                    cg_m: [bodies[b].cg.x, bodies[b].cg.y, bodies[b].cg.z],
                })
                .collect(),
            torsion_pairs: self.torsion_pairs.clone(),
        })
    }

    fn describe(
        &self,
        pair: ModalPair,
        body_shape: DVector<C64>,
        seats: &[usize],
    ) -> LinearisedMode {
        // Kinetic energy per body and motion (x, y, z, roll, pitch, yaw), vehicle axes.
        let energy_j: Vec<[f64; 6]> = (0..self.dynamic.len())
            .map(|k| {
                std::array::from_fn(|i| {
                    self.body_mass[(6 * k + i, 6 * k + i)] * body_shape[6 * k + i].norm_sqr()
                })
            })
            .collect();
        let total: f64 = energy_j.iter().flatten().sum();
        let seat_energy: f64 = seats.iter().map(|&k| energy_j[k].iter().sum::<f64>()).sum();
        let seats_in_phase = match seats {
            [a, b, ..] => {
                let (za, zb) = (body_shape[6 * a + 2], body_shape[6 * b + 2]);
                (za + zb).norm() >= (za - zb).norm()
            }
            _ => true,
        };
        LinearisedMode {
            damped_hz: pair.damped_hz(),
            undamped_hz: pair.undamped_hz(),
            damping_ratio: pair.damping_ratio(),
            overdamped: pair.overdamped,
            time_constant_s: pair.time_constant_s(),
            seat_facts: SeatModeFacts {
                damping_ratio: pair.damping_ratio(),
                overdamped: pair.overdamped,
                seat_energy_fraction: if total > 0.0 {
                    seat_energy / total
                } else {
                    0.0
                },
                seats_in_phase,
            },
            eigenvalue: pair.eigenvalue,
            body_shape,
            energy_j,
        }
    }
}

/// A moving body of the linearised truck, as its modes' shapes list them.
#[derive(Debug, Clone, PartialEq)]
pub struct ModeBody {
    /// The link's name.
    pub name: String,
    /// Its role.
    pub role: BodyRole,
    /// Mass, kg.
    pub mass_kg: f64,
    /// Centre of gravity at the design pose, vehicle frame, m.
    pub cg_m: [f64; 3],
}

/// One mode of the linearised 3D truck.
#[derive(Debug, Clone, PartialEq)]
pub struct LinearisedMode {
    /// Damped natural frequency, Hz.
    pub damped_hz: f64,
    /// Undamped natural frequency, Hz.
    pub undamped_hz: f64,
    /// Damping ratio.
    pub damping_ratio: f64,
    /// Whether the eigenvalue is real.
    pub overdamped: bool,
    /// An overdamped mode's time constant `-1 / lambda`, s (`None` when it oscillates).
    pub time_constant_s: Option<f64>,
    /// What the seat-mode rule reads.
    pub seat_facts: SeatModeFacts,
    /// Eigenvalue, 1/s.
    pub eigenvalue: C64,
    /// Shape in body coordinates (6 per dynamic body: x, y, z, roll, pitch, yaw).
    pub body_shape: DVector<C64>,
    /// Kinetic energy of each moving body per motion (x, y, z, roll, pitch, yaw) in the
    /// shape as scaled, J: what the mode's name and the seat's share are read from.
    pub energy_j: Vec<[f64; 6]>,
}

/// The modes of the linearised 3D truck.
#[derive(Debug, Clone, PartialEq)]
pub struct LinearisedModes {
    /// Lowest undamped frequency first.
    pub modes: Vec<LinearisedMode>,
    /// The seat mode.
    pub seat: Option<usize>,
    /// The moving bodies, in the order of the shapes' coordinates.
    pub bodies: Vec<ModeBody>,
    /// The pairs of moving bodies (indices into `bodies`) that a frame-torsion element
    /// joins.
    pub torsion_pairs: Vec<(usize, usize)>,
}

impl LinearisedModes {
    /// The seat damped natural frequency, Hz.
    pub fn seat_damped_hz(&self) -> Option<f64> {
        self.seat.map(|i| self.modes[i].damped_hz)
    }
}
