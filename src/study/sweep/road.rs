//! The roads of a sweep: the scene's own excitation, or an ISO 8608 random road of a class
//! at a speed, with its temporal PSD at the axles (`S_y(f) = Gd(f/v) / v`, halved for the
//! mean of two independent tracks).

use super::*;

/// The road of a sweep.
#[derive(Debug, Clone, PartialEq)]
pub enum Road {
    /// The sweep's scene as it is (its own excitation), run in time.
    Scene,
    /// An ISO 8608 road.
    Iso8608(IsoRoad),
}

/// An ISO 8608 road at a speed.
#[derive(Debug, Clone, PartialEq)]
pub struct IsoRoad {
    /// Class, `A`..`H`.
    pub class: String,
    /// Driving speed, km/h.
    pub speed_kmh: f64,
    /// Left and right tracks.
    pub tracks: TrackCoherence,
    /// Band of the road, cycle/m.
    pub n_min_cycles_per_m: f64,
    /// Band of the road, cycle/m.
    pub n_max_cycles_per_m: f64,
    /// Seed of the realisation run in time.
    pub seed: u64,
    /// Length in time of the realisation run in time, s.
    pub duration_s: f64,
}

/// The frequency-domain quadrature of an ISO 8608 road ([`IsoRoad::quadrature`]).
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct RoadQuadrature {
    /// Frequencies, Hz.
    pub(crate) frequencies_hz: Vec<f64>,
    /// Trapezoid weight times the axle-input PSD at each frequency, m^2.
    pub(crate) weight_m2: Vec<f64>,
    /// |Wk|^2 at each frequency.
    pub(crate) wk2: Vec<f64>,
}

impl IsoRoad {
    /// Class C-style road at `speed_kmh` with the scene-file defaults (band 0.011 to 2.83
    /// cycle/m, independent tracks, seed 1, 600 s).
    pub fn new(class: &str, speed_kmh: f64) -> Self {
        IsoRoad {
            class: class.to_string(),
            speed_kmh,
            tracks: TrackCoherence::Independent,
            n_min_cycles_per_m: 0.011,
            n_max_cycles_per_m: 2.83,
            seed: 1,
            duration_s: 600.0,
        }
    }

    /// The road of a study of `model`: `tracks`, `seed`, and its length in time
    /// `duration_s` or the default (600 s for the half truck, 60 s for the 3D truck);
    /// a length that is not positive is refused, named as `duration_name` says (the CLI's
    /// `--duration-s`, Python's `duration_s`).
    pub fn for_study(
        class: &str,
        speed_kmh: f64,
        tracks: TrackCoherence,
        seed: u64,
        duration_s: Option<f64>,
        model: super::SweepModel,
        duration_name: &str,
    ) -> Result<Self, StudyError> {
        let mut r = IsoRoad::new(class, speed_kmh);
        r.tracks = tracks;
        r.seed = seed;
        r.duration_s = duration_s.unwrap_or(match model {
            super::SweepModel::Linear => 600.0,
            super::SweepModel::Multibody => 60.0,
        });
        if !(r.duration_s.is_finite() && r.duration_s > 0.0) {
            return Err(StudyError::Argument(format!(
                "{duration_name} {}: must be positive",
                r.duration_s
            )));
        }
        if r.duration_s > crate::limits::MAX_DURATION_S {
            return Err(StudyError::Argument(format!(
                "{duration_name} {} s: a run lasts at most {} s (an hour of rig time)",
                r.duration_s,
                crate::limits::MAX_DURATION_S
            )));
        }
        Ok(r)
    }

    /// The class, or why the letter is not one.
    pub fn class(&self) -> Result<RoadClass, StudyError> {
        RoadClass::parse(&self.class).ok_or_else(|| {
            StudyError::Argument(format!(
                "road class '{}': use A, B, C, D, E, F, G or H (ISO 8608)",
                self.class
            ))
        })
    }

    /// The speed in m/s, or why it is not a speed.
    pub fn speed_m_s(&self) -> Result<f64, StudyError> {
        if !(self.speed_kmh.is_finite() && self.speed_kmh > 0.0) {
            return Err(StudyError::Argument(format!(
                "road speed {} km/h must be positive",
                self.speed_kmh
            )));
        }
        Ok(self.speed_kmh * KMH_TO_M_S)
    }

    /// The one-sided PSD of an axle's input (the mean of its two plates) at temporal
    /// frequency `f_hz`, m^2/Hz: `Gd(f/v) / v`, halved for independent tracks.
    pub fn axle_input_psd_m2_hz(&self, f_hz: f64) -> Result<f64, StudyError> {
        let v = self.speed_m_s()?;
        let n = f_hz / v;
        if n < self.n_min_cycles_per_m || n > self.n_max_cycles_per_m {
            return Ok(0.0);
        }
        let coherence = match self.tracks {
            TrackCoherence::Identical => 1.0,
            TrackCoherence::Independent => 0.5,
        };
        Ok(coherence * reference_psd_m3(self.class()?, n) / v)
    }

    /// The quadrature of the frequency-domain integrals over the road's band: the
    /// frequencies (logarithmic, [`super::FREQUENCY_POINTS`] of them), each one's trapezoid
    /// weight times the axle-input PSD (m^2), and |Wk|^2 there.
    pub(crate) fn quadrature(&self) -> Result<RoadQuadrature, StudyError> {
        let v = self.speed_m_s()?;
        self.class()?;
        if !(self.n_min_cycles_per_m > 0.0 && self.n_max_cycles_per_m > self.n_min_cycles_per_m) {
            return Err(StudyError::Argument(format!(
                "road band {} to {} cycle/m must be positive and increasing",
                self.n_min_cycles_per_m, self.n_max_cycles_per_m
            )));
        }
        let f = crate::dsp::frequency_grid(
            self.n_min_cycles_per_m * v,
            self.n_max_cycles_per_m * v,
            super::FREQUENCY_POINTS,
            true,
        );
        let n = f.len();
        let mut weight_m2 = vec![0.0; n];
        for i in 0..n {
            let lo = if i > 0 { 0.5 * (f[i] - f[i - 1]) } else { 0.0 };
            let hi = if i + 1 < n {
                0.5 * (f[i + 1] - f[i])
            } else {
                0.0
            };
            weight_m2[i] = (lo + hi) * self.axle_input_psd_m2_hz(f[i])?;
        }
        let wk2 = f
            .iter()
            .map(|&x| crate::comfort::Weighting::Wk.magnitude(x).powi(2))
            .collect();
        Ok(RoadQuadrature {
            frequencies_hz: f,
            weight_m2,
            wk2,
        })
    }

    /// The road as a person reads it: class, speed and tracks.
    pub fn label(&self) -> String {
        let tracks = match self.tracks {
            TrackCoherence::Identical => "identical",
            TrackCoherence::Independent => "independent",
        };
        format!(
            "ISO 8608 class {} at {} km/h, {tracks} tracks",
            self.class.to_ascii_uppercase(),
            self.speed_kmh
        )
    }

    /// The sweep's scene with this road as its only excitation.
    pub fn scene(&self, base: &Scene, duration_s: f64) -> Result<Scene, StudyError> {
        let v = self.speed_m_s()?;
        let mut s = base.clone();
        s.duration_s = duration_s;
        s.excitation = vec![ExcitationSpec::Iso8608(Iso8608Spec {
            class: self.class.clone(),
            speed_kmh: self.speed_kmh,
            seed: self.seed,
            tracks: self.tracks,
            n_min_cycles_per_m: self.n_min_cycles_per_m,
            n_max_cycles_per_m: self.n_max_cycles_per_m,
            start_s: 0.0,
            plates: PlateSelection::all(),
            tyre_envelope: None,
        })];
        // Twenty samples per shortest wavelength, at least the scene's rate.
        let rate = (20.0 * self.n_max_cycles_per_m * v).ceil();
        if rate > s.output_rate_hz {
            s.output_rate_hz = rate;
        }
        s.description = self.label();
        Ok(s)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    pub(super) fn independent_tracks_halve_the_axle_psd() {
        let mut r = IsoRoad::new("C", 36.0);
        let v = 10.0;
        let f = 2.0;
        let expected = reference_psd_m3(RoadClass::C, f / v) / v;
        r.tracks = TrackCoherence::Identical;
        let identical = r.axle_input_psd_m2_hz(f).unwrap();
        assert!((identical / expected - 1.0).abs() < 1e-12);
        r.tracks = TrackCoherence::Independent;
        assert!((r.axle_input_psd_m2_hz(f).unwrap() / identical - 0.5).abs() < 1e-12);
        // Outside the band the road has no content.
        assert_eq!(r.axle_input_psd_m2_hz(0.05).unwrap(), 0.0);
    }
}
