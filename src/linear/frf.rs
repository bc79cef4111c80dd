//! Frequency response of the half truck to road displacement at the front, the rear or
//! both axles, with the wheelbase delay of a truck driving at a speed.

use nalgebra::{Complex, DVector};

use super::complex_solve::{pencil, solve};
use super::{HalfAxle, HalfTruck, HalfTruckDof, LinearError};

type C64 = Complex<f64>;

/// Which road inputs move, per unit displacement.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum RoadInput {
    /// One axle's input (its index from the front: 0, the front plates), the others still.
    Axle(usize),
    /// Every axle's, in phase.
    InPhase,
    /// Every axle's at a driving speed: each the front one later by its distance behind
    /// the front axle over the speed.
    AtSpeed {
        /// The speed, m/s.
        speed_m_s: f64,
    },
}

impl RoadInput {
    /// Every axle at a driving speed (see [`RoadInput::AtSpeed`]).
    pub fn at_speed(speed_m_s: f64) -> Result<Self, LinearError> {
        if !(speed_m_s.is_finite() && speed_m_s > 0.0) {
            return Err(LinearError::BadArgument(format!(
                "speed {speed_m_s} m/s must be positive and finite"
            )));
        }
        Ok(RoadInput::AtSpeed { speed_m_s })
    }

    /// The complex amplitudes, one per axle, at angular frequency `omega`, rad/s.
    pub(crate) fn amplitudes(self, omega: f64, axles: &[HalfAxle]) -> Vec<C64> {
        let one = C64::new(1.0, 0.0);
        let zero = C64::new(0.0, 0.0);
        axles
            .iter()
            .enumerate()
            .map(|(i, a)| match self {
                RoadInput::Axle(k) => {
                    if i == k {
                        one
                    } else {
                        zero
                    }
                }
                RoadInput::InPhase => one,
                RoadInput::AtSpeed { speed_m_s } => {
                    if a.behind_front_m == 0.0 {
                        one
                    } else {
                        C64::from_polar(1.0, -omega * (a.behind_front_m / speed_m_s))
                    }
                }
            })
            .collect()
    }
}

/// What to observe.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FrfOutput {
    /// A coordinate of `q` (m or rad).
    Dof(HalfTruckDof),
    /// An element's deflection (index into [`HalfTruck::elements`]), m.
    Deflection(usize),
    /// An element's dynamic force (compression positive), N.
    Force(usize),
}

/// Displacement, velocity or acceleration of the output.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Quantity {
    /// The output itself.
    Displacement,
    /// Its time derivative (times j omega).
    Velocity,
    /// Its second derivative (times -omega^2).
    Acceleration,
}

impl HalfTruck {
    /// The complex response of every coordinate to harmonic road input at `frequency_hz`:
    /// `(K - w^2 M + j w C) Q = (E_k + j w E_c) Y`. Returns `(Q, Y)`.
    pub fn harmonic_response(
        &self,
        input: RoadInput,
        frequency_hz: f64,
    ) -> (DVector<C64>, Vec<C64>) {
        let n = self.n_dof();
        let w = std::f64::consts::TAU * frequency_hz;
        let y = input.amplitudes(w, &self.axles);
        let dynamic = pencil(&self.mass, &self.damping, &self.stiffness, C64::new(0.0, w));
        let q = solve(dynamic, self.road_force(w, &y))
            .unwrap_or_else(|| vec![C64::new(f64::NAN, f64::NAN); n]);
        (DVector::from_vec(q), y)
    }

    /// The generalised force of road amplitudes `y` (one per axle) at angular frequency
    /// `w`: `(E_k + j w E_c) Y`.
    pub(crate) fn road_force(&self, w: f64, y: &[C64]) -> Vec<C64> {
        (0..self.n_dof())
            .map(|i| {
                (0..self.n_axles())
                    .map(|col| {
                        C64::new(
                            self.road_stiffness[(i, col)],
                            w * self.road_damping[(i, col)],
                        ) * y[col]
                    })
                    .sum()
            })
            .collect()
    }

    /// Frequency response of one output, per unit road displacement, at each frequency.
    pub fn frequency_response(
        &self,
        input: RoadInput,
        output: FrfOutput,
        quantity: Quantity,
        frequencies_hz: &[f64],
    ) -> Result<Vec<C64>, LinearError> {
        if let FrfOutput::Deflection(i) | FrfOutput::Force(i) = output
            && i >= self.elements.len()
        {
            return Err(LinearError::BadArgument(format!("no element {i}")));
        }
        if let Some(f) = frequencies_hz
            .iter()
            .find(|f| !(f.is_finite() && **f >= 0.0))
        {
            return Err(LinearError::BadArgument(format!(
                "frequency {f} Hz must be finite and not negative"
            )));
        }
        Ok(frequencies_hz
            .iter()
            .map(|&f| {
                let w = std::f64::consts::TAU * f;
                let (q, y) = self.harmonic_response(input, f);
                let x = match output {
                    FrfOutput::Dof(d) => q[self.index(d)],
                    FrfOutput::Deflection(i) => self.deflection(i, &q, &y),
                    FrfOutput::Force(i) => {
                        let e = &self.elements[i];
                        -self.deflection(i, &q, &y) * C64::new(e.stiffness_n_m, w * e.damping_n_s_m)
                    }
                };
                match quantity {
                    Quantity::Displacement => x,
                    Quantity::Velocity => x * C64::new(0.0, w),
                    Quantity::Acceleration => x * (-w * w),
                }
            })
            .collect())
    }

    fn deflection(&self, i: usize, q: &DVector<C64>, y: &[C64]) -> C64 {
        let e = &self.elements[i];
        let mut d = C64::new(0.0, 0.0);
        for k in 0..self.n_dof() {
            d += q[k] * e.b[k];
        }
        if let Some(axle) = e.road {
            d -= y[axle];
        }
        d
    }
}
