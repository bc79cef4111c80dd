//! An ISO 8608 random road of a class driven over at a speed, generated for the run's
//! length (both tracks, ten samples per shortest wavelength).

use std::sync::Arc;

use serde::Deserialize;

use super::{BuildContext, BuiltSource, Check, ExcitationError, PlateSelection, TyreEnvelope};
use crate::excitation::iso8608::{self, RoadClass, TrackCoherence};
use crate::excitation::{KMH_TO_M_S, RoadProfile};

fn default_seed() -> u64 {
    1
}
fn default_n_min() -> f64 {
    0.011
}
fn default_n_max() -> f64 {
    2.83
}
fn default_tracks() -> TrackCoherence {
    TrackCoherence::Independent
}

/// ISO 8608 random road of a class, driven over at a speed.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Iso8608Spec {
    /// Road class, `A`..`H`.
    pub class: String,
    /// Driving speed, km/h.
    pub speed_kmh: f64,
    /// Random seed (same seed, same road).
    #[serde(default = "default_seed")]
    pub seed: u64,
    /// `identical` or `independent` left and right tracks (default independent).
    #[serde(default = "default_tracks")]
    pub tracks: TrackCoherence,
    /// Lowest spatial frequency, cycle/m (default 0.011).
    #[serde(default = "default_n_min")]
    pub n_min_cycles_per_m: f64,
    /// Highest spatial frequency, cycle/m (default 2.83).
    #[serde(default = "default_n_max")]
    pub n_max_cycles_per_m: f64,
    /// When the front plates reach the start of the road, s.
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

impl Iso8608Spec {
    fn build_road(&self, c: &Check, ctx: &BuildContext<'_>) -> Result<BuiltSource, ExcitationError> {
        let class = RoadClass::parse(&self.class).ok_or_else(|| {
            c.bad(
                "class",
                format!("'{}' is not a class; use A, B, C, D, E, F, G or H", self.class),
            )
        })?;
        let n_min = c.positive("n_min_cycles_per_m", self.n_min_cycles_per_m)?;
        let n_max = c.positive("n_max_cycles_per_m", self.n_max_cycles_per_m)?;
        if n_min >= n_max {
            return Err(c.bad(
                "n_max_cycles_per_m",
                format!("{n_max} must exceed n_min_cycles_per_m = {n_min}"),
            ));
        }
        let v = c.positive("speed_kmh", self.speed_kmh)? * KMH_TO_M_S;
        let length = v * ctx.duration_s.max(0.0) + ctx.longest_behind_m() + 10.0;
        // Ten samples per shortest wavelength.
        let spacing = 0.1 / n_max;
        let samples = 2.0 * length / spacing;
        if samples > crate::limits::MAX_ROAD_SAMPLES {
            return Err(c.bad(
                "n_max_cycles_per_m",
                format!(
                    "a road of {length:.0} m sampled for {n_max} cycle/m is {samples:.2e} samples, more than a run may generate ({:.0e}); lower n_max_cycles_per_m, the speed or the duration",
                    crate::limits::MAX_ROAD_SAMPLES
                ),
            ));
        }
        let profile = iso8608::generate(class, length, spacing, n_min, n_max, self.tracks, self.seed);
        Ok(BuiltSource {
            plates: c.plates(&self.plates)?,
            signal: c.road(
                RoadProfile::Random(Arc::new(profile)),
                self.speed_kmh,
                self.start_s,
                ctx,
            )?,
            shortest_feature: Some((1.0 / (n_max * v), "the road's shortest wavelength".into())),
        })
    }
}

road_source!(Iso8608Spec, "iso8608");
