//! A rectangular cleat (eq. 7) with half-cosine ramps at its edges.

use serde::Deserialize;

use super::{BuildContext, BuiltSource, Check, ExcitationError, PlateSelection, TyreEnvelope};
use crate::excitation::{KMH_TO_M_S, RoadProfile};

fn default_ramp_m() -> f64 {
    0.05
}

/// Rectangular cleat (eq. 7) with half-cosine ramps.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CleatSpec {
    /// Height H, m.
    pub height_m: f64,
    /// Length L, m.
    pub length_m: f64,
    /// Ramp at each edge, m (default 0.05 m, about a tyre's envelope).
    #[serde(default = "default_ramp_m")]
    pub ramp_m: f64,
    /// Driving speed, km/h.
    pub speed_kmh: f64,
    /// When the front plates meet it, s.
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

impl CleatSpec {
    fn build_road(&self, c: &Check, ctx: &BuildContext<'_>) -> Result<BuiltSource, ExcitationError> {
        let length_m = c.positive("length_m", self.length_m)?;
        let ramp_m = c.positive("ramp_m", self.ramp_m)?;
        if ramp_m > 0.5 * length_m {
            return Err(c.bad(
                "ramp_m",
                format!("{ramp_m} m is more than half the cleat's length {length_m} m"),
            ));
        }
        let profile = RoadProfile::Cleat {
            height_m: c.finite("height_m", self.height_m)?,
            length_m,
            ramp_m,
        };
        let v = self.speed_kmh * KMH_TO_M_S;
        Ok(BuiltSource {
            plates: c.plates(&self.plates)?,
            signal: c.road(profile, self.speed_kmh, self.start_s, ctx)?,
            shortest_feature: Some((ramp_m / v, "the cleat's ramp".into())),
        })
    }
}

road_source!(CleatSpec, "cleat");
