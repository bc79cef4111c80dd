//! Evaluating one design of a study: the truck with the design's overrides, run by the
//! half truck exactly in the frequency domain on an ISO 8608 road, or by either model in
//! time on the scene's excitation (or a realisation of the ISO road), reduced to
//! [`Metrics`].

use nalgebra::Complex;

use super::metric::Metrics;
use crate::linear::{HalfTruck, HalfTruckDof, RoadInput};
use crate::run::run_scene;
use crate::scene::{ModelKind, Scene};
use crate::study::StudyError;
use crate::study::sweep::{IsoRoad, Road, SweepModel};
use crate::vehicle::{Description, Override};

/// How the designs are evaluated, prepared once for all of them.
pub struct Evaluator<'a> {
    description: &'a Description,
    model: SweepModel,
    how: How,
    road: String,
}

enum How {
    /// The half truck on an ISO 8608 road, exactly in the frequency domain.
    Frequency {
        scene: Box<Scene>,
        road: IsoRoad,
        frequencies_hz: Vec<f64>,
        /// Trapezoid weight times the axle-input PSD, m^2.
        weight_m2: Vec<f64>,
        /// |Wk|^2.
        wk2: Vec<f64>,
    },
    /// A run in time of the scene (its excitation, or the ISO road's realisation).
    Time { scene: Box<Scene> },
}

impl<'a> Evaluator<'a> {
    /// Prepares the evaluation of `model` on `road` for designs of `scene`'s truck.
    pub fn new(
        scene: &Scene,
        description: &'a Description,
        model: SweepModel,
        road: &Road,
    ) -> Result<Self, StudyError> {
        let (how, label) = match (road, model) {
            (Road::Iso8608(r), SweepModel::Linear) => {
                let q = r.quadrature()?;
                (
                    How::Frequency {
                        scene: Box::new(scene.clone()),
                        road: r.clone(),
                        frequencies_hz: q.frequencies_hz,
                        weight_m2: q.weight_m2,
                        wk2: q.wk2,
                    },
                    r.label(),
                )
            }
            (Road::Iso8608(r), SweepModel::Multibody) => (
                How::Time {
                    scene: Box::new(r.scene(scene, r.duration_s)?),
                },
                format!("{} ({} s, seed {})", r.label(), r.duration_s, r.seed),
            ),
            (Road::Scene, _) => (
                How::Time {
                    scene: Box::new(scene.clone()),
                },
                format!("{} ({})", scene.description, scene.path.display()),
            ),
        };
        Ok(Evaluator {
            description,
            model,
            how,
            road: label,
        })
    }

    /// `frequency_domain` or `time_domain`.
    pub fn method(&self) -> &'static str {
        match self.how {
            How::Frequency { .. } => "frequency_domain",
            How::Time { .. } => "time_domain",
        }
    }

    /// The road, as a person reads it.
    pub fn road(&self) -> &str {
        &self.road
    }

    /// The scene a design's run in time uses (on an ISO road: its realisation).
    pub fn scene(&self) -> &Scene {
        match &self.how {
            How::Frequency { scene, .. } | How::Time { scene } => scene,
        }
    }

    /// The ISO road of a frequency-domain study.
    pub fn iso_road(&self) -> Option<&IsoRoad> {
        match &self.how {
            How::Frequency { road, .. } => Some(road),
            How::Time { .. } => None,
        }
    }

    /// The metrics of the truck with `overrides`, or why it failed.
    pub fn evaluate(&self, overrides: &[Override]) -> Result<Metrics, String> {
        let scene = self
            .scene()
            .clone()
            .with_cli(None, None, overrides.to_vec());
        match &self.how {
            How::Frequency {
                road,
                frequencies_hz,
                weight_m2,
                wk2,
                ..
            } => {
                let truck = scene.truck(self.description).map_err(|e| e.to_string())?;
                let half = HalfTruck::from_truck(&truck).map_err(|e| e.to_string())?;
                frequency_domain(&half, road, frequencies_hz, weight_m2, wk2)
            }
            How::Time { .. } => self.time_domain(&scene),
        }
    }

    fn time_domain(&self, scene: &Scene) -> Result<Metrics, String> {
        let kind = match self.model {
            SweepModel::Linear => ModelKind::Linear,
            SweepModel::Multibody => ModelKind::Multibody,
        };
        let out = run_scene(scene, self.description, &[kind]).map_err(|e| e.to_string())?;
        let summary = out.summary();
        let name = kind.as_str();
        let m = summary
            .models
            .get(name)
            .ok_or_else(|| format!("the {name} model gave no result"))?;
        let mut metrics = Metrics::new();
        metrics.insert("seat.rms_m_s2".into(), m.seat.rms_m_s2);
        if let Some(iso) = &m.seat.iso {
            metrics.insert("seat.a_w_m_s2".into(), iso.a_w_m_s2);
            metrics.insert("seat.vdv_m_s1_75".into(), iso.vdv_m_s1_75);
            metrics.insert("seat.mtvv_m_s2".into(), iso.mtvv_m_s2);
        }
        for (g, e) in &m.elements {
            metrics.insert(format!("{g}.max_travel_m"), e.max_deflection_m);
        }
        let mut worst = 0.0_f64;
        for (t, s) in &m.tyres {
            metrics.insert(format!("{t}.load_variation"), s.load_variation);
            worst = worst.max(s.load_variation);
        }
        if !m.tyres.is_empty() {
            metrics.insert("tyre_load_variation".into(), worst);
        }
        if let Some(a_v) = m.seat.a_v_m_s2 {
            metrics.insert("seat.a_v_m_s2".into(), a_v);
        }
        let half = HalfTruck::from_truck(&out.truck).map_err(|e| e.to_string())?;
        if let Some(hz) = half.modes().ok().and_then(|m| m.seat_damped_hz()) {
            metrics.insert("seat_damped_hz".into(), hz);
        }
        Ok(metrics)
    }
}

/// The half truck on an ISO 8608 road, exactly: every r.m.s. is the integral of its
/// squared FRF against the axle-input PSD (rear input delayed by wheelbase / speed), the
/// travel three standard deviations of the deflection, the tyre load variation the
/// dynamic tyre force's standard deviation over the static load.
fn frequency_domain(
    half: &HalfTruck,
    road: &IsoRoad,
    frequencies_hz: &[f64],
    weight_m2: &[f64],
    wk2: &[f64],
) -> Result<Metrics, String> {
    let v = road.speed_m_s().map_err(|e| e.to_string())?;
    let input = RoadInput::at_speed(v).map_err(|e| e.to_string())?;
    let n_el = half.elements.len();
    let (mut a2, mut aw2) = (0.0, 0.0);
    let mut d2 = vec![0.0; n_el];
    let mut f2 = vec![0.0; n_el];
    for ((&f, &w), &wk) in frequencies_hz.iter().zip(weight_m2).zip(wk2) {
        if w == 0.0 {
            continue;
        }
        let omega = std::f64::consts::TAU * f;
        let (q, y) = half.harmonic_response(input, f);
        let seat = q[half.index(HalfTruckDof::Seat)] * (-omega * omega);
        let s = seat.norm_sqr() * w;
        a2 += s;
        aw2 += s * wk;
        for (i, e) in half.elements.iter().enumerate() {
            let mut d: Complex<f64> = (0..q.len()).map(|j| q[j] * e.b[j]).sum();
            if let Some(axle) = e.road {
                d -= y[axle];
            }
            let force = d * Complex::new(e.stiffness_n_m, omega * e.damping_n_s_m);
            d2[i] += d.norm_sqr() * w;
            f2[i] += force.norm_sqr() * w;
        }
    }
    if !(aw2.is_finite() && a2.is_finite()) {
        return Err("the frequency response is not finite (a singular design)".into());
    }
    let mut m = Metrics::new();
    m.insert("seat.a_w_m_s2".into(), aw2.sqrt());
    m.insert("seat.rms_m_s2".into(), a2.sqrt());
    let mut worst = None::<f64>;
    for (i, e) in half.elements.iter().enumerate() {
        m.insert(format!("{}.max_travel_m", e.name), 3.0 * d2[i].sqrt());
        if e.is_tyre {
            let static_load = half.static_force_n[i].abs();
            let lv = f2[i].sqrt() / static_load;
            m.insert(format!("{}.load_variation", e.name), lv);
            worst = Some(worst.map_or(lv, |x| x.max(lv)));
        }
    }
    if let Some(w) = worst {
        m.insert("tyre_load_variation".into(), w);
    }
    if let Some(hz) = half.modes().ok().and_then(|m| m.seat_damped_hz()) {
        m.insert("seat_damped_hz".into(), hz);
    }
    Ok(m)
}
