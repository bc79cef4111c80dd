//! Time response of the half truck by an exact discretisation of its state-space model:
//! the matrix exponential with a first-order hold on the road input, so the response at
//! the samples is exact for a road input that is linear between them.

use nalgebra::{DMatrix, DVector};

use super::modes::inverse_diagonal;
use super::{HalfElement, HalfTruck, HalfTruckDof, LinearError};

type State = DVector<f64>;
type Input = DVector<f64>;

/// The road input of the half truck at a fixed step: each axle's (front first), each the
/// mean of its two plates.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct RoadSamples {
    /// Sample interval, s.
    pub step_s: f64,
    /// `[y1, y2, ...]` per sample, one per axle, m.
    pub displacement_m: Vec<Vec<f64>>,
    /// `[y1', y2', ...]` per sample, m/s.
    pub velocity_m_s: Vec<Vec<f64>>,
}

/// The exact one-step map `x[n+1] = Phi x[n] + G0 u[n] + G1 u[n+1]`, with
/// `u = [y1 .. yN, y1' .. yN']` held first-order between samples.
#[derive(Debug, Clone, PartialEq)]
pub struct Discretisation {
    /// Step, s.
    pub step_s: f64,
    /// `[Phi | G0 | G1]`.
    pub step_matrix: DMatrix<f64>,
}

impl HalfTruck {
    /// The input matrix `B` of `x' = A x + B u`, `u = [y1 .. yN, y1' .. yN']`.
    pub fn input_matrix(&self) -> DMatrix<f64> {
        let (n, na) = (self.n_dof(), self.n_axles());
        let minv = inverse_diagonal(&self.mass);
        let mut b = DMatrix::<f64>::zeros(2 * n, 2 * na);
        b.view_mut((n, 0), (n, na))
            .copy_from(&(&minv * &self.road_stiffness));
        b.view_mut((n, na), (n, na))
            .copy_from(&(&minv * &self.road_damping));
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
        let (nx, nu) = (2 * self.n_dof(), 2 * self.n_axles());
        let na = nx + 2 * nu;
        let mut aug = DMatrix::<f64>::zeros(na, na);
        aug.view_mut((0, 0), (nx, nx))
            .copy_from(&self.state_matrix());
        aug.view_mut((0, nx), (nx, nu))
            .copy_from(&self.input_matrix());
        aug.view_mut((nx, nx + nu), (nu, nu))
            .copy_from(&DMatrix::<f64>::identity(nu, nu));
        let e = super::expm::exp(&(aug * step_s));
        let phi = e.view((0, 0), (nx, nx));
        let gamma_a = e.view((0, nx), (nx, nu));
        let gamma_b = e.view((0, nx + nu), (nx, nu)) / step_s;
        let mut step_matrix = DMatrix::<f64>::zeros(nx, na);
        step_matrix.view_mut((0, 0), (nx, nx)).copy_from(&phi);
        step_matrix
            .view_mut((0, nx), (nx, nu))
            .copy_from(&(gamma_a - &gamma_b));
        step_matrix
            .view_mut((0, nx + nu), (nx, nu))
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
        let (nd, na) = (self.n_dof(), self.n_axles());
        let (nx, nu) = (2 * nd, 2 * na);
        if let Some(bad) = road
            .displacement_m
            .iter()
            .chain(&road.velocity_m_s)
            .find(|y| y.len() != na)
        {
            return Err(LinearError::BadArgument(format!(
                "a road sample has {} axle inputs; the half truck has {na} axles",
                bad.len()
            )));
        }
        let disc = self.discretise(road.step_s)?;
        let input: Vec<Input> = road
            .displacement_m
            .iter()
            .zip(&road.velocity_m_s)
            .map(|(y, v)| Input::from_iterator(nu, y.iter().chain(v).copied()))
            .collect();
        let mut state = Vec::with_capacity(n);
        let mut x = State::zeros(nx);
        let phi = disc.step_matrix.view((0, 0), (nx, nx)).into_owned();
        let g0 = disc.step_matrix.view((0, nx), (nx, nu)).into_owned();
        let g1 = disc.step_matrix.view((0, nx + nu), (nx, nu)).into_owned();
        for i in 0..n {
            state.push(x.clone());
            if i + 1 < n {
                x = &phi * &x + &g0 * &input[i] + &g1 * &input[i + 1];
            }
        }
        let a = self.state_matrix();
        let b = self.input_matrix();
        Ok(LinearResponse {
            step_s: road.step_s,
            state,
            input,
            accel_from_state: a.view((nd, 0), (nd, nx)).into_owned(),
            accel_from_input: b.view((nd, 0), (nd, nu)).into_owned(),
            elements: self.elements.clone(),
            n_axles: na,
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
    pub state: Vec<DVector<f64>>,
    /// `u = [y1 .. yN, y1' .. yN']` per sample.
    pub input: Vec<DVector<f64>>,
    accel_from_state: DMatrix<f64>,
    accel_from_input: DMatrix<f64>,
    elements: Vec<HalfElement>,
    n_axles: usize,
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

    fn n_dof(&self) -> usize {
        self.accel_from_state.nrows()
    }

    /// Displacement of a coordinate from equilibrium (m or rad).
    pub fn displacement(&self, dof: HalfTruckDof) -> Vec<f64> {
        let i = dof.index(self.n_axles);
        self.state.iter().map(|x| x[i]).collect()
    }

    /// Velocity of a coordinate (m/s or rad/s).
    pub fn velocity(&self, dof: HalfTruckDof) -> Vec<f64> {
        let i = self.n_dof() + dof.index(self.n_axles);
        self.state.iter().map(|x| x[i]).collect()
    }

    /// Acceleration of a coordinate from the equations of motion at each sample
    /// (m/s^2 or rad/s^2).
    pub fn acceleration(&self, dof: HalfTruckDof) -> Vec<f64> {
        let i = dof.index(self.n_axles);
        let (ra, rb) = (self.accel_from_state.row(i), self.accel_from_input.row(i));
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
                let q = x.rows(0, self.n_dof());
                e.b.dot(&q) - e.road.map_or(0.0, |a| u[a])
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
                let v = x.rows(self.n_dof(), self.n_dof());
                e.b.dot(&v) - e.road.map_or(0.0, |a| u[self.n_axles + a])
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
