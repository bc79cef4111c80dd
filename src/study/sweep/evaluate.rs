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

/// Designs of the linear model run in time on the sampled road, [`crate::linear::LANES`]
/// at a time in modal coordinates ([`study_responses`]): the seat's Wk-weighted r.m.s.
/// (only a_w is needed here, not the whole ISO evaluation), the mount travel and the
/// seat damped natural frequency of each.
pub(super) fn linear_time(
    half: &HalfTruck,
    road: &StudyRoad,
    values: &[[f64; 4]],
) -> Vec<(Evaluation, Option<f64>)> {
    let trucks: Vec<Result<HalfTruck, StudyError>> =
        values.iter().map(|&v| with_mounts(half, v)).collect();
    let ok: Vec<&HalfTruck> = trucks.iter().filter_map(|t| t.as_ref().ok()).collect();
    let mounts: Vec<usize> = ok.first().map_or_else(Vec::new, |h| {
        CABIN_MOUNTS
            .iter()
            .filter_map(|n| h.element_index(n))
            .collect()
    });
    let mut responses = study_responses(&ok, road, &mounts).into_iter();
    trucks
        .iter()
        .map(|t| match t {
            Err(e) => (Evaluation::failed(e), None),
            Ok(_) => match responses.next() {
                Some(Ok(r)) => (
                    Evaluation {
                        a_w_m_s2: Some(r.seat_a_w_m_s2),
                        rms_m_s2: Some(r.seat_rms_m_s2),
                        max_travel_m: Some(r.peak_deflection_m.iter().copied().fold(0.0, f64::max)),
                        error: None,
                    },
                    r.modes.ok().and_then(|m| m.seat_damped_hz()),
                ),
                Some(Err(e)) => (Evaluation::failed(e), None),
                None => (Evaluation::failed("no response"), None),
            },
        })
        .collect()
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
        let sweep = MountSweep::new(half, RoadInput::at_speed(v)?, &q.frequencies_hz)?;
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
