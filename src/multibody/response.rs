//! Responses of the linearised 3D truck: its frequency response from any plates to any
//! sensor, and its time response by an exact discretisation (the matrix exponential with a
//! first-order hold on the plate motion, as the half truck's), with the same channels as
//! the simulation's series (every sensor that is linear).

use nalgebra::{Complex, DMatrix, DVector};

use super::MultibodyError;
use super::linearised::{Linearised, OutputRow};
use super::model::MultibodyModel;
use super::sensors::{Quantity, Sensor, add_group_channels};
use crate::excitation::PlateSamples;
use crate::series::Series;
use crate::vehicle::{MAX_PLATES, PerPlate, Plate};

type C64 = Complex<f64>;

/// Which plates move in a frequency response, per unit displacement, each with its delay
/// (an axle's distance behind the front one over the speed, on a road; none on a rig
/// driving its plates in phase).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FrfInput {
    /// The plates that move, in the rig's order.
    pub plates: PerPlate<bool>,
    /// Each plate's delay, s.
    pub delay_s: PerPlate<f64>,
}

impl FrfInput {
    /// These plates, in phase.
    pub fn in_phase(plates: PerPlate<bool>) -> Self {
        FrfInput {
            plates,
            delay_s: [0.0; MAX_PLATES],
        }
    }

    /// These plates on a road at `speed_m_s`, each plate `behind_m` behind the front axle:
    /// each later by its distance over the speed.
    pub fn at_speed(plates: PerPlate<bool>, behind_m: &PerPlate<f64>, speed_m_s: f64) -> Self {
        FrfInput {
            plates,
            delay_s: behind_m.map(|b| b / speed_m_s),
        }
    }

    /// The complex amplitudes of the first `n` plates at angular frequency `w`.
    pub fn amplitudes(&self, w: f64, n: usize) -> Vec<C64> {
        (0..n)
            .map(|i| {
                if self.plates[i] && self.delay_s[i] == 0.0 {
                    C64::new(1.0, 0.0)
                } else if self.plates[i] {
                    C64::from_polar(1.0, -w * self.delay_s[i])
                } else {
                    C64::new(0.0, 0.0)
                }
            })
            .collect()
    }
}

/// A time response of the linearised truck.
#[derive(Debug, Clone)]
pub struct LinearisedRun {
    /// Its series: the channels of the simulation that are linear.
    pub series: Series,
}

impl MultibodyModel {
    /// The tyre elements standing on a plate (their force on it is the load the rig's
    /// actuator carries), by name; empty when the model has no such plate.
    pub fn tyres_on_plate(&self, plate: Plate) -> Vec<String> {
        let Some(i) = self
            .bodies
            .iter()
            .position(|b| b.role == crate::vehicle::BodyRole::Plate(plate))
        else {
            return Vec::new();
        };
        self.elements
            .iter()
            .filter(|e| e.parent == i && e.role == crate::vehicle::ElementRole::Tyre)
            .map(|e| e.name.clone())
            .collect()
    }

    /// The sensor of a channel name.
    pub fn sensor(&self, name: &str) -> Option<&Sensor> {
        self.sensors.iter().find(|s| s.name == name)
    }

    fn row(&self, sensor: &Sensor) -> Option<OutputRow> {
        sensor.linear_row(&self.linearised, &self.bodies, &self.elements)
    }

    /// The frequency response of sensor `output` (a channel name) to `input`, per unit
    /// plate displacement, at each frequency; `quantity` takes its time derivatives (for a
    /// displacement or angle channel).
    pub fn frequency_response(
        &self,
        input: FrfInput,
        output: &str,
        quantity: Quantity,
        frequencies_hz: &[f64],
    ) -> Result<Vec<C64>, MultibodyError> {
        let sensor = self.sensor(output).ok_or_else(|| {
            MultibodyError::BadArgument(format!(
                "no 3D channel '{output}'; the channels are: {}",
                self.sensors
                    .iter()
                    .filter(|s| self.row(s).is_some())
                    .map(|s| s.name.as_str())
                    .collect::<Vec<_>>()
                    .join(", ")
            ))
        })?;
        let row = self.row(sensor).ok_or_else(|| {
            MultibodyError::BadArgument(format!("'{output}' is not a linear output"))
        })?;
        frequencies_hz
            .iter()
            .map(|&f| {
                if !(f.is_finite() && f > 0.0) {
                    return Err(MultibodyError::BadArgument(format!(
                        "frequency {f} Hz must be positive and finite"
                    )));
                }
                let w = std::f64::consts::TAU * f;
                let u = input.amplitudes(w, self.plates.len());
                let q = self.linearised.harmonic_response(f, &u).ok_or_else(|| {
                    MultibodyError::BadArgument(format!(
                        "the linearised truck is singular at {f} Hz"
                    ))
                })?;
                let y = Linearised::output(&row, &q, &u, w);
                let jw = C64::new(0.0, w);
                Ok(match quantity {
                    Quantity::Displacement => y,
                    Quantity::Velocity => y * jw,
                    Quantity::Acceleration => y * jw * jw,
                })
            })
            .collect()
    }

    /// The exact time response of the linearised truck to sampled plate motions, from rest
    /// at its static equilibrium: `x[n+1] = Phi x[n] + G0 w[n] + G1 w[n+1]` with
    /// `x = [q, q']`, `w = [u, u']` held first-order between samples.
    pub fn simulate_linearised(
        &self,
        plates: &PlateSamples,
    ) -> Result<LinearisedRun, MultibodyError> {
        let lin = &self.linearised;
        let n = lin.coordinates();
        let h = plates.step_s;
        if !(h.is_finite() && h > 0.0) {
            return Err(MultibodyError::BadArgument(format!(
                "output step {h} s must be positive and finite"
            )));
        }
        let (a, b) = lin.state_space();
        let np = self.plates.len();
        let (nx, nw) = (2 * n, 2 * np);
        let na = nx + 2 * nw;
        let mut aug = DMatrix::<f64>::zeros(na, na);
        aug.view_mut((0, 0), (nx, nx)).copy_from(&a);
        aug.view_mut((0, nx), (nx, nw)).copy_from(&b);
        aug.view_mut((nx, nx + nw), (nw, nw))
            .copy_from(&DMatrix::identity(nw, nw));
        let e = (aug * h).exp();
        let phi = e.view((0, 0), (nx, nx)).clone_owned();
        let gamma_a = e.view((0, nx), (nx, nw)).clone_owned();
        let gamma_b = e.view((0, nx + nw), (nx, nw)).clone_owned() / h;
        let g0 = &gamma_a - &gamma_b;
        let g1 = gamma_b;
        if !phi.iter().chain(g0.iter()).all(|v| v.is_finite()) {
            return Err(MultibodyError::BadArgument(format!(
                "the discretisation at {h} s is not finite"
            )));
        }
        // Each output as rows over x and w: q'' = M^-1 (-K q - C q' + P_k u + P_c u').
        let minv = lin
            .mass
            .clone()
            .try_inverse()
            .ok_or_else(|| MultibodyError::NoEquilibrium {
                free: "the linearised truck's stiffness cannot be solved for its static response"
                    .into(),
            })?;
        let acc_x = {
            let mut m = DMatrix::<f64>::zeros(n, nx);
            m.view_mut((0, 0), (n, n))
                .copy_from(&(-&minv * &lin.stiffness));
            m.view_mut((0, n), (n, n))
                .copy_from(&(-&minv * &lin.damping));
            m
        };
        let acc_w = {
            let mut m = DMatrix::<f64>::zeros(n, nw);
            m.view_mut((0, 0), (n, np))
                .copy_from(&(&minv * &lin.plate_stiffness));
            m.view_mut((0, np), (n, np))
                .copy_from(&(&minv * &lin.plate_damping));
            m
        };
        let outputs: Vec<(&Sensor, DVector<f64>, DVector<f64>, f64)> = self
            .sensors
            .iter()
            .filter_map(|s| {
                let r = self.row(s)?;
                let mut rx = DVector::<f64>::zeros(nx);
                rx.rows_mut(0, n).copy_from(&r.q);
                rx.rows_mut(n, n).copy_from(&r.dq);
                rx += acc_x.transpose() * &r.ddq;
                let mut rw = DVector::<f64>::zeros(nw);
                rw.rows_mut(0, np).copy_from_slice(&r.u[..np]);
                rw.rows_mut(np, np).copy_from_slice(&r.du[..np]);
                rw += acc_w.transpose() * &r.ddq;
                Some((s, rx, rw, r.offset))
            })
            .collect();
        let samples = plates.displacement_m.len();
        let w_at = |i: usize| -> DVector<f64> {
            let mut w = DVector::zeros(nw);
            for p in 0..np {
                w[p] = plates.displacement_m[i][p];
                w[np + p] = plates.velocity_m_s[i][p];
            }
            w
        };
        let mut values: Vec<Vec<f64>> = outputs
            .iter()
            .map(|_| Vec::with_capacity(samples))
            .collect();
        let mut x = DVector::<f64>::zeros(nx);
        let mut w = if samples > 0 {
            w_at(0)
        } else {
            DVector::zeros(nw)
        };
        for i in 0..samples {
            for ((_, rx, rw, offset), col) in outputs.iter().zip(values.iter_mut()) {
                col.push(rx.dot(&x) + rw.dot(&w) + offset);
            }
            if i + 1 < samples {
                let next = w_at(i + 1);
                x = &phi * &x + &g0 * &w + &g1 * &next;
                w = next;
            }
        }
        let mut series = Series {
            time_s: (0..samples).map(|i| i as f64 * h).collect(),
            ..Series::default()
        };
        for ((s, _, _, _), v) in outputs.iter().zip(values) {
            series.push(s.name.clone(), v);
        }
        add_group_channels(&mut series, &self.elements);
        Ok(LinearisedRun { series })
    }
}
