//! Time response of the half truck by an exact discretisation of its state-space model:
//! the matrix exponential with a first-order hold on the road input, so the response at
//! the samples is exact for a road input that is linear between them.

use nalgebra::{SMatrix, SVector};

use super::modes::inverse_diagonal;
use super::{HalfElement, HalfTruck, HalfTruckDof, LinearError, N_DOF};

const NX: usize = 2 * N_DOF;
const NU: usize = 4;
type State = SVector<f64, NX>;
type Input = SVector<f64, NU>;

/// The road input of the half truck at a fixed step: front (y1) and rear (y2) axle,
/// each the mean of its two plates.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct RoadSamples {
    /// Sample interval, s.
    pub step_s: f64,
    /// `[y1, y2]` per sample, m.
    pub displacement_m: Vec<[f64; 2]>,
    /// `[y1', y2']` per sample, m/s.
    pub velocity_m_s: Vec<[f64; 2]>,
}

/// The exact one-step map `x[n+1] = Phi x[n] + G0 u[n] + G1 u[n+1]`, with
/// `u = [y1, y2, y1', y2']` held first-order between samples.
#[derive(Debug, Clone, PartialEq)]
pub struct Discretisation {
    /// Step, s.
    pub step_s: f64,
    /// `[Phi | G0 | G1]`.
    pub step_matrix: SMatrix<f64, NX, { NX + 2 * NU }>,
}

impl HalfTruck {
    /// The input matrix `B` of `x' = A x + B u`, `u = [y1, y2, y1', y2']`.
    pub fn input_matrix(&self) -> SMatrix<f64, NX, NU> {
        let minv = inverse_diagonal(&self.mass);
        let mut b = SMatrix::<f64, NX, NU>::zeros();
        b.fixed_view_mut::<N_DOF, 2>(N_DOF, 0)
            .copy_from(&(minv * self.road_stiffness));
        b.fixed_view_mut::<N_DOF, 2>(N_DOF, 2)
            .copy_from(&(minv * self.road_damping));
        b
    }

    /// Discretises the model at `step_s` with a first-order hold: the exponential of the
    /// augmented matrix `[[A, B, 0], [0, 0, I], [0, 0, 0]] h` holds `Phi`, `Gamma_a` and
    /// `Gamma_b`; then `G0 = Gamma_a - Gamma_b / h` and `G1 = Gamma_b / h`.
    pub fn discretise(&self, step_s: f64) -> Result<Discretisation, LinearError> {
        if !(step_s.is_finite() && step_s > 0.0) {
            return Err(LinearError::BadArgument(format!(
                "time step {step_s} s must be positive and finite"
            )));
        }
        const NA: usize = NX + 2 * NU;
        let mut aug = SMatrix::<f64, NA, NA>::zeros();
        aug.fixed_view_mut::<NX, NX>(0, 0)
            .copy_from(&self.state_matrix());
        aug.fixed_view_mut::<NX, NU>(0, NX)
            .copy_from(&self.input_matrix());
        aug.fixed_view_mut::<NU, NU>(NX, NX + NU)
            .copy_from(&SMatrix::<f64, NU, NU>::identity());
        let e = (aug * step_s).exp();
        let phi = e.fixed_view::<NX, NX>(0, 0);
        let gamma_a = e.fixed_view::<NX, NU>(0, NX);
        let gamma_b = e.fixed_view::<NX, NU>(0, NX + NU) / step_s;
        let mut step_matrix = SMatrix::<f64, NX, NA>::zeros();
        step_matrix.fixed_view_mut::<NX, NX>(0, 0).copy_from(&phi);
        step_matrix
            .fixed_view_mut::<NX, NU>(0, NX)
            .copy_from(&(gamma_a - gamma_b));
        step_matrix
            .fixed_view_mut::<NX, NU>(0, NX + NU)
            .copy_from(&gamma_b);
        if !step_matrix.iter().all(|v| v.is_finite()) {
            return Err(LinearError::BadArgument(format!(
                "the discretisation at {step_s} s is not finite"
            )));
        }
        Ok(Discretisation {
            step_s,
            step_matrix,
        })
    }

    /// Time response from rest at the static equilibrium to the sampled road input.
    pub fn simulate(&self, road: &RoadSamples) -> Result<LinearResponse, LinearError> {
        let n = road.displacement_m.len();
        if road.velocity_m_s.len() != n {
            return Err(LinearError::BadArgument(
                "road displacement and velocity have different lengths".into(),
            ));
        }
        let disc = self.discretise(road.step_s)?;
        let input: Vec<Input> = road
            .displacement_m
            .iter()
            .zip(&road.velocity_m_s)
            .map(|(y, v)| Input::new(y[0], y[1], v[0], v[1]))
            .collect();
        let mut state = Vec::with_capacity(n);
        let mut x = State::zeros();
        let phi = disc.step_matrix.fixed_view::<NX, NX>(0, 0).into_owned();
        let g0 = disc.step_matrix.fixed_view::<NX, NU>(0, NX).into_owned();
        let g1 = disc
            .step_matrix
            .fixed_view::<NX, NU>(0, NX + NU)
            .into_owned();
        for i in 0..n {
            state.push(x);
            if i + 1 < n {
                x = phi * x + g0 * input[i] + g1 * input[i + 1];
            }
        }
        let a = self.state_matrix();
        let b = self.input_matrix();
        Ok(LinearResponse {
            step_s: road.step_s,
            state,
            input,
            accel_from_state: a.fixed_view::<N_DOF, NX>(N_DOF, 0).into_owned(),
            accel_from_input: b.fixed_view::<N_DOF, NU>(N_DOF, 0).into_owned(),
            elements: self.elements.clone(),
        })
    }
}

/// A time response of the half truck: the state at each sample, and every derived
/// quantity on demand.
#[derive(Debug, Clone)]
pub struct LinearResponse {
    /// Sample interval, s.
    pub step_s: f64,
    /// `x = [q, q']` per sample, from the static equilibrium.
    pub state: Vec<SVector<f64, NX>>,
    /// `u = [y1, y2, y1', y2']` per sample.
    pub input: Vec<SVector<f64, NU>>,
    accel_from_state: SMatrix<f64, N_DOF, NX>,
    accel_from_input: SMatrix<f64, N_DOF, NU>,
    elements: Vec<HalfElement>,
}

impl LinearResponse {
    /// Number of samples.
    pub fn len(&self) -> usize {
        self.state.len()
    }

    /// Whether there are no samples.
    pub fn is_empty(&self) -> bool {
        self.state.is_empty()
    }

    /// Sample times, s.
    pub fn time_s(&self) -> Vec<f64> {
        (0..self.len()).map(|i| i as f64 * self.step_s).collect()
    }

    /// Displacement of a coordinate from equilibrium (m or rad).
    pub fn displacement(&self, dof: HalfTruckDof) -> Vec<f64> {
        self.state.iter().map(|x| x[dof.index()]).collect()
    }

    /// Velocity of a coordinate (m/s or rad/s).
    pub fn velocity(&self, dof: HalfTruckDof) -> Vec<f64> {
        self.state.iter().map(|x| x[N_DOF + dof.index()]).collect()
    }

    /// Acceleration of a coordinate from the equations of motion at each sample
    /// (m/s^2 or rad/s^2).
    pub fn acceleration(&self, dof: HalfTruckDof) -> Vec<f64> {
        let (ra, rb) = (
            self.accel_from_state.row(dof.index()),
            self.accel_from_input.row(dof.index()),
        );
        self.state
            .iter()
            .zip(&self.input)
            .map(|(x, u)| ra.dot(&x.transpose()) + rb.dot(&u.transpose()))
            .collect()
    }

    /// Deflection of an element (extension positive), m: its rattle space in use.
    pub fn deflection(&self, element: usize) -> Vec<f64> {
        let e = &self.elements[element];
        self.state
            .iter()
            .zip(&self.input)
            .map(|(x, u)| {
                let q = x.fixed_rows::<N_DOF>(0);
                e.b.dot(&q) - e.road.map_or(0.0, |a| u[a as usize])
            })
            .collect()
    }

    /// Rate of deflection of an element, m/s.
    pub fn deflection_rate(&self, element: usize) -> Vec<f64> {
        let e = &self.elements[element];
        self.state
            .iter()
            .zip(&self.input)
            .map(|(x, u)| {
                let v = x.fixed_rows::<N_DOF>(N_DOF);
                e.b.dot(&v) - e.road.map_or(0.0, |a| u[2 + a as usize])
            })
            .collect()
    }

    /// Dynamic force of an element (compression positive), N: for a tyre, the change of
    /// its load from the static load (road holding).
    pub fn force(&self, element: usize) -> Vec<f64> {
        let e = &self.elements[element];
        self.deflection(element)
            .iter()
            .zip(self.deflection_rate(element))
            .map(|(d, v)| -(e.stiffness_n_m * d + e.damping_n_s_m * v))
            .collect()
    }
}
