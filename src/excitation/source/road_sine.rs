//! A sinusoidal road (eqs. 9-10) driven over at a speed.

use serde::Deserialize;

use super::{BuildContext, BuiltSource, Check, ExcitationError, PlateSelection, TyreEnvelope};
use crate::excitation::{KMH_TO_M_S, RoadProfile};

/// Sinusoidal road (eqs. 9-10) driven over at a speed.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RoadSineSpec {
    /// Amplitude A, m.
    pub amplitude_m: f64,
    /// Wavelength 2 pi / Omega, m.
    pub wavelength_m: f64,
    /// Phase lag Psi, degrees.
    #[serde(default)]
    pub phase_deg: f64,
    /// Driving speed, km/h.
    pub speed_kmh: f64,
    /// When the front plates reach the start of the waves, s.
    #[serde(default)]
    pub start_s: f64,
    /// How the plate input is made from the road: `point` or `disc` (default: the
    /// scene's `tyre_envelope`).
    #[serde(default)]
    pub tyre_envelope: Option<TyreEnvelope>,
    /// Plates that see it.
    #[serde(default)]
    pub plates: PlateSelection,
}

impl RoadSineSpec {
    fn build_road(&self, c: &Check, ctx: &BuildContext<'_>) -> Result<BuiltSource, ExcitationError> {
        let profile = RoadProfile::Sine {
            amplitude_m: c.non_negative("amplitude_m", self.amplitude_m)?,
            wavelength_m: c.positive("wavelength_m", self.wavelength_m)?,
            phase_rad: c.finite("phase_deg", self.phase_deg)?.to_radians(),
        };
        let v = self.speed_kmh * KMH_TO_M_S;
        Ok(BuiltSource {
            plates: c.plates(&self.plates)?,
            signal: c.road(profile, self.speed_kmh, self.start_s, ctx)?,
            shortest_feature: Some((self.wavelength_m / v, "the road's period".into())),
        })
    }
}

road_source!(RoadSineSpec, "road_sine");
