//! Fast frequency responses of the half truck for many cabin-mount designs: the dynamic
//! stiffness without the two cabin-mount elements is solved once per frequency, and each
//! design is a rank-two update of it (the Woodbury identity), exact at every frequency.
//!
//! With `D = D0 + B A B^T`, `B = [b5 b6]`, `A = diag(k5 + j w c5, k6 + j w c6)`:
//! `D^-1 F = z0 - U (I + A G)^-1 A h`, where `z0 = D0^-1 F`, `U = D0^-1 B`, `G = B^T U`,
//! `h = B^T z0`. Per design and frequency this costs a 2x2 complex solve.

use nalgebra::Complex;

use super::complex_solve::{pencil, solve};
use super::{DofVector, HalfTruck, HalfTruckDof, LinearError, RoadInput};

type C64 = Complex<f64>;

/// What a sweep reports for each frequency of a design.
#[derive(Debug, Clone, PartialEq)]
pub struct MountSweepResponse {
    /// Seat vertical acceleration per unit road displacement, (m/s^2)/m.
    pub seat_acceleration: Vec<C64>,
    /// Seat displacement per unit road displacement (the transmissibility).
    pub seat_displacement: Vec<C64>,
    /// Front and rear cabin-mount deflection per unit road displacement, m/m.
    pub mount_deflection: [Vec<C64>; 2],
}

#[derive(Debug, Clone)]
struct AtFrequency {
    omega: f64,
    /// `z0[seat]`, `U[seat, :]`.
    seat: (C64, [C64; 2]),
    /// `b_i . z0` and `b_i . U` for the two mounts (also `h` and the rows of `G`).
    mounts: [(C64, [C64; 2]); 2],
}

/// Precomputed responses of a half truck without its cabin mounts.
#[derive(Debug, Clone)]
pub struct MountSweep {
    frequencies_hz: Vec<f64>,
    at: Vec<AtFrequency>,
}

impl MountSweep {
    /// Prepares a sweep of the cabin mounts of `model` (groups `cabin_mount_front` and
    /// `cabin_mount_rear`) for road `input` at `frequencies_hz` (all positive).
    pub fn new(
        model: &HalfTruck,
        input: RoadInput,
        frequencies_hz: &[f64],
    ) -> Result<Self, LinearError> {
        let front = model
            .element_index(crate::kinds::groups::CABIN_MOUNT_FRONT)
            .ok_or_else(|| LinearError::BadArgument("no cabin_mount_front element".into()))?;
        let rear = model
            .element_index(crate::kinds::groups::CABIN_MOUNT_REAR)
            .ok_or_else(|| LinearError::BadArgument("no cabin_mount_rear element".into()))?;
        if let Some(f) = frequencies_hz
            .iter()
            .find(|f| !(f.is_finite() && **f > 0.0))
        {
            return Err(LinearError::BadArgument(format!(
                "frequency {f} Hz: a mount sweep needs positive frequencies (without mounts the cabin is free at 0 Hz)"
            )));
        }
        // The model without its mounts.
        let mut bare = model.clone();
        for i in [front, rear] {
            let e = &bare.elements[i];
            let bbt = &e.b * e.b.transpose();
            bare.stiffness -= &bbt * e.stiffness_n_m;
            bare.damping -= &bbt * e.damping_n_s_m;
        }
        let b = [
            model.elements[front].b.clone(),
            model.elements[rear].b.clone(),
        ];
        let seat = model.index(HalfTruckDof::Seat);
        let n = model.n_dof();
        let dot = |b: &DofVector, x: &[C64]| -> C64 { (0..n).map(|k| x[k] * b[k]).sum() };
        let mut at = Vec::with_capacity(frequencies_hz.len());
        for &f in frequencies_hz {
            let w = std::f64::consts::TAU * f;
            // The cabin mounts do not touch the road: the road force is the truck's.
            let force = model.road_force(w, &input.amplitudes(w, &model.axles));
            let d0 = pencil(&bare.mass, &bare.damping, &bare.stiffness, C64::new(0.0, w));
            let fail = || {
                LinearError::BadArgument(format!(
                    "the truck without cabin mounts is singular at {f} Hz"
                ))
            };
            let z0 = solve(d0.clone(), force).ok_or_else(fail)?;
            let complex = |b: &DofVector| b.iter().map(|v| C64::new(*v, 0.0)).collect();
            let u: [Vec<C64>; 2] = [
                solve(d0.clone(), complex(&b[0])).ok_or_else(fail)?,
                solve(d0, complex(&b[1])).ok_or_else(fail)?,
            ];
            at.push(AtFrequency {
                omega: w,
                seat: (z0[seat], [u[0][seat], u[1][seat]]),
                mounts: std::array::from_fn(|i| {
                    (dot(&b[i], &z0), [dot(&b[i], &u[0]), dot(&b[i], &u[1])])
                }),
            });
        }
        Ok(MountSweep {
            frequencies_hz: frequencies_hz.to_vec(),
            at,
        })
    }

    /// The frequencies, Hz.
    pub fn frequencies_hz(&self) -> &[f64] {
        &self.frequencies_hz
    }

    /// The responses of one design: front mounts `k5`, `c5`, rear mounts `k6`, `c6`
    /// (per mount, N/m and N s/m).
    pub fn response(&self, k5: f64, c5: f64, k6: f64, c6: f64) -> MountSweepResponse {
        let n = self.at.len();
        let mut out = MountSweepResponse {
            seat_acceleration: Vec::with_capacity(n),
            seat_displacement: Vec::with_capacity(n),
            mount_deflection: [Vec::with_capacity(n), Vec::with_capacity(n)],
        };
        for a in &self.at {
            let w = a.omega;
            let alpha = [C64::new(k5, w * c5), C64::new(k6, w * c6)];
            // (I + A G) w = A h, with G[i][j] = b_i . U_j and h_i = b_i . z0.
            let g = |i: usize, j: usize| a.mounts[i].1[j];
            let m = [
                [C64::new(1.0, 0.0) + alpha[0] * g(0, 0), alpha[0] * g(0, 1)],
                [alpha[1] * g(1, 0), C64::new(1.0, 0.0) + alpha[1] * g(1, 1)],
            ];
            let rhs = [alpha[0] * a.mounts[0].0, alpha[1] * a.mounts[1].0];
            let det = m[0][0] * m[1][1] - m[0][1] * m[1][0];
            let v = [
                (rhs[0] * m[1][1] - m[0][1] * rhs[1]) / det,
                (m[0][0] * rhs[1] - m[1][0] * rhs[0]) / det,
            ];
            let x = |(z, u): (C64, [C64; 2])| z - u[0] * v[0] - u[1] * v[1];
            let seat = x(a.seat);
            out.seat_displacement.push(seat);
            out.seat_acceleration.push(seat * (-w * w));
            for (i, d) in out.mount_deflection.iter_mut().enumerate() {
                d.push(x(a.mounts[i]));
            }
        }
        out
    }
}
