//! Frequency response of the half truck to road displacement at the front, the rear or
//! both axles, with the wheelbase delay of a truck driving at a speed.

use nalgebra::{Complex, SVector};

use super::complex_solve::{pencil, solve};
use super::{HalfTruck, HalfTruckDof, LinearError, N_DOF};

type C64 = Complex<f64>;

/// Which road inputs move, per unit displacement of the front input (of the rear input
/// for [`RoadInput::Rear`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum RoadInput {
    /// y1 only (both front plates).
    Front,
    /// y2 only (both rear plates).
    Rear,
    /// y1 and y2 with y2 delayed by `delay_s` (0 for in phase; wheelbase / speed on the
    /// road).
    Both {
        /// Delay of the rear input, s.
        delay_s: f64,
    },
}

impl RoadInput {
    /// Both axles at a driving speed: the rear input is the front one a wheelbase later.
    pub fn at_speed(wheelbase_m: f64, speed_m_s: f64) -> Result<Self, LinearError> {
        if !(speed_m_s.is_finite() && speed_m_s > 0.0) {
            return Err(LinearError::BadArgument(format!(
                "speed {speed_m_s} m/s must be positive and finite"
            )));
        }
        Ok(RoadInput::Both {
            delay_s: wheelbase_m / speed_m_s,
        })
    }

    /// The complex amplitudes `[y1, y2]` at angular frequency `omega`, rad/s.
    pub(crate) fn amplitudes(self, omega: f64) -> [C64; 2] {
        match self {
            RoadInput::Front => [C64::new(1.0, 0.0), C64::new(0.0, 0.0)],
            RoadInput::Rear => [C64::new(0.0, 0.0), C64::new(1.0, 0.0)],
            RoadInput::Both { delay_s } => {
                [C64::new(1.0, 0.0), C64::from_polar(1.0, -omega * delay_s)]
            }
        }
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
    ) -> (SVector<C64, N_DOF>, [C64; 2]) {
        let w = std::f64::consts::TAU * frequency_hz;
        let y = input.amplitudes(w);
        let dynamic = pencil(&self.mass, &self.damping, &self.stiffness, C64::new(0.0, w));
        let q =
            solve(dynamic, self.road_force(w, &y)).unwrap_or([C64::new(f64::NAN, f64::NAN); N_DOF]);
        (SVector::from(q), y)
    }

    /// The generalised force of road amplitudes `y` at angular frequency `w`:
    /// `(E_k + j w E_c) Y`.
    pub(crate) fn road_force(&self, w: f64, y: &[C64; 2]) -> [C64; N_DOF] {
        std::array::from_fn(|i| {
            (0..2)
                .map(|col| {
                    C64::new(
                        self.road_stiffness[(i, col)],
                        w * self.road_damping[(i, col)],
                    ) * y[col]
                })
                .sum()
        })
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
                    FrfOutput::Dof(d) => q[d.index()],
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

    fn deflection(&self, i: usize, q: &SVector<C64, N_DOF>, y: &[C64; 2]) -> C64 {
        let e = &self.elements[i];
        let mut d = C64::new(0.0, 0.0);
        for k in 0..N_DOF {
            d += q[k] * e.b[k];
        }
        if let Some(axle) = e.road {
            d -= y[axle as usize];
        }
        d
    }
}
