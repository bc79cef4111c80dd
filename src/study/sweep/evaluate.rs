//! Evaluating one design of a sweep: the linear model in time (its exact discretisation),
//! exactly in the frequency domain on an ISO 8608 road, or the multibody model in time.

use super::*;

/// What one design gives.
#[derive(Debug, Clone, Default)]
pub(super) struct Evaluation {
    pub(super) a_w_m_s2: Option<f64>,
    pub(super) rms_m_s2: Option<f64>,
    pub(super) max_travel_m: Option<f64>,
    pub(super) error: Option<String>,
}

impl Evaluation {
    pub(super) fn failed(why: impl std::fmt::Display) -> Self {
        Evaluation {
            error: Some(why.to_string()),
            ..Evaluation::default()
        }
    }
}

/// The linear model run in time on sampled road inputs: the seat's Wk-weighted r.m.s.
/// (only a_w is needed here, not the whole ISO evaluation) and the mount travel.
pub(super) fn linear_time(half: &HalfTruck, road: &RoadSamples) -> Evaluation {
    let run = || -> Result<Evaluation, StudyError> {
        let r = half.simulate(road)?;
        let seat = r.acceleration(HalfTruckDof::Seat);
        let a_w = rms(&comfort::weighted(&seat, Weighting::Wk, 1.0 / road.step_s)?);
        let travel = CABIN_MOUNTS
            .iter()
            .filter_map(|n| half.element_index(n))
            .map(|i| crate::dsp::peak_abs(&r.deflection(i)))
            .fold(0.0, f64::max);
        Ok(Evaluation {
            a_w_m_s2: Some(a_w),
            rms_m_s2: Some(rms(&seat)),
            max_travel_m: Some(travel),
            error: None,
        })
    };
    run().unwrap_or_else(Evaluation::failed)
}

/// Precomputed frequency-domain weights of an ISO 8608 road.
pub(super) struct FrequencyDomain {
    pub(super) sweep: MountSweep,
    /// Trapezoid weight times the road PSD at each frequency, m^2.
    weight_m2: Vec<f64>,
    /// |Wk|^2 at each frequency.
    wk2: Vec<f64>,
}

impl FrequencyDomain {
    pub(super) fn new(half: &HalfTruck, road: &IsoRoad) -> Result<Self, StudyError> {
        let v = road.speed_m_s()?;
        let q = road.quadrature()?;
        let sweep = MountSweep::new(
            half,
            RoadInput::at_speed(half.wheelbase_m, v)?,
            &q.frequencies_hz,
        )?;
        let (weight_m2, wk2) = (q.weight_m2, q.wk2);
        Ok(FrequencyDomain {
            sweep,
            weight_m2,
            wk2,
        })
    }

    /// a_w, r.m.s. and 3-sigma mount travel of a design.
    pub(super) fn evaluate(&self, v: [f64; 4]) -> Evaluation {
        let r = self.sweep.response(v[0], v[1], v[2], v[3]);
        let (mut aw2, mut a2, mut d2) = (0.0, 0.0, [0.0; 2]);
        for i in 0..self.weight_m2.len() {
            let w = self.weight_m2[i];
            let a = r.seat_acceleration[i].norm_sqr() * w;
            a2 += a;
            aw2 += a * self.wk2[i];
            for (m, d) in d2.iter_mut().enumerate() {
                *d += r.mount_deflection[m][i].norm_sqr() * w;
            }
        }
        Evaluation {
            a_w_m_s2: Some(aw2.sqrt()),
            rms_m_s2: Some(a2.sqrt()),
            max_travel_m: Some(3.0 * d2[0].max(d2[1]).sqrt()),
            error: None,
        }
    }
}

pub(super) fn seat_damped_hz(half: &HalfTruck) -> Option<f64> {
    half.modes().ok()?.seat_damped_hz()
}

/// One multibody design: the scene with the mounts overridden.
pub(super) fn multibody(scene: &Scene, description: &Description, v: [f64; 4]) -> Evaluation {
    let s = scene.clone().with_cli(None, None, overrides(v));
    let out = match run_scene(&s, description, &[ModelKind::Multibody]) {
        Ok(o) => o,
        Err(e) => return Evaluation::failed(e),
    };
    let summary = out.summary();
    let Some(m) = summary.models.get("multibody") else {
        return Evaluation::failed("the multibody model gave no result");
    };
    let travel = CABIN_MOUNTS
        .iter()
        .filter_map(|g| m.elements.get(*g))
        .map(|e| e.max_deflection_m)
        .fold(0.0, f64::max);
    Evaluation {
        a_w_m_s2: m.seat.iso.as_ref().map(|i| i.a_w_m_s2),
        rms_m_s2: Some(m.seat.rms_m_s2),
        max_travel_m: Some(travel),
        error: m.seat.iso_note.clone(),
    }
}
