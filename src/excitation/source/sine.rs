//! A sine on the plates (eq. 10 in time), with a half-cosine taper at its start.

use serde::Deserialize;

use super::{BuildContext, BuiltSource, Check, ExcitationError, PlateSelection, SourceSpec};
use crate::excitation::{Signal, TimeSignal};

/// Sine on the plates.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SineSpec {
    /// Amplitude, m.
    pub amplitude_m: f64,
    /// Frequency, Hz.
    pub frequency_hz: f64,
    /// Phase lag, degrees (180 for the other diagonal of a twist).
    #[serde(default)]
    pub phase_deg: f64,
    /// Start, s.
    #[serde(default)]
    pub start_s: f64,
    /// Amplitude taper at the start, s.
    #[serde(default)]
    pub taper_s: f64,
    /// Plates driven.
    #[serde(default)]
    pub plates: PlateSelection,
}

impl SourceSpec for SineSpec {
    fn kind(&self) -> &'static str {
        "sine"
    }

    fn build(&self, c: &Check, ctx: BuildContext<'_>) -> Result<BuiltSource, ExcitationError> {
        let f = c.positive("frequency_hz", self.frequency_hz)?;
        c.taper_within_run(self.start_s, self.taper_s, "taper_s =", &ctx)?;
        let sig = TimeSignal::Sine {
            amplitude_m: c.non_negative("amplitude_m", self.amplitude_m)?,
            frequency_hz: f,
            phase_rad: c.finite("phase_deg", self.phase_deg)?.to_radians(),
            start_s: c.non_negative("start_s", self.start_s)?,
            taper_s: c.non_negative("taper_s", self.taper_s)?,
        };
        Ok(BuiltSource {
            plates: c.plates(&self.plates)?,
            signal: Signal::Time(sig),
            shortest_feature: Some((1.0 / f, "the sine's period".into())),
        })
    }
}
