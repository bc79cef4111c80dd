//! A cosine bump (eq. 8) driven over at a speed: `y = H (1 - cos(2 pi x / L)) / 2` over
//! its length `L`.

use serde::Deserialize;

use super::{BuildContext, BuiltSource, Check, ExcitationError, PlateSelection, TyreEnvelope};
use crate::excitation::{KMH_TO_M_S, RoadProfile};

/// Cosine bump (eq. 8) driven over at a speed.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BumpSpec {
    /// Height H, m.
    pub height_m: f64,
    /// Length L, m.
    pub length_m: f64,
    /// Driving speed, km/h.
    pub speed_kmh: f64,
    /// When the front plates meet the bump, s.
    #[serde(default)]
    pub start_s: f64,
    /// How the plate input is made from the road: `point` or `disc` (default: the
    /// scene's `tyre_envelope`).
    #[serde(default)]
    pub tyre_envelope: Option<TyreEnvelope>,
    /// Plates that see it (the rear ones a wheelbase later).
    #[serde(default)]
    pub plates: PlateSelection,
}

impl BumpSpec {
    fn build_road(&self, c: &Check, ctx: &BuildContext<'_>) -> Result<BuiltSource, ExcitationError> {
        if self.height_m.is_finite() && self.height_m <= 0.0 {
            return Err(c.bad(
                "height_m",
                format!(
                    "{} must be positive (a bump's height above the road); a dip is type = \"pothole\" with its depth_m",
                    self.height_m
                ),
            ));
        }
        let profile = RoadProfile::Bump {
            height_m: c.finite("height_m", self.height_m)?,
            length_m: c.positive("length_m", self.length_m)?,
        };
        let v = self.speed_kmh * KMH_TO_M_S;
        Ok(BuiltSource {
            plates: c.plates(&self.plates)?,
            signal: c.road(profile, self.speed_kmh, self.start_s, ctx)?,
            shortest_feature: Some((self.length_m / v, "the bump".into())),
        })
    }
}

road_source!(BumpSpec, "bump");
