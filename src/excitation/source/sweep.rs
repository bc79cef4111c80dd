//! A swept sine on the plates, linear or logarithmic in frequency, tapered at both ends.

use serde::Deserialize;

use super::{BuildContext, BuiltSource, Check, ExcitationError, PlateSelection, SourceSpec};
use crate::excitation::{Signal, SweepLaw, TimeSignal};

fn default_sweep_taper_s() -> f64 {
    0.25
}
fn default_law() -> SweepLaw {
    SweepLaw::Logarithmic
}

/// Swept sine on the plates.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SweepSpec {
    /// Amplitude, m.
    pub amplitude_m: f64,
    /// Start frequency, Hz.
    pub start_hz: f64,
    /// End frequency, Hz.
    pub end_hz: f64,
    /// `linear` or `logarithmic` (default).
    #[serde(default = "default_law")]
    pub law: SweepLaw,
    /// Start, s.
    #[serde(default)]
    pub start_s: f64,
    /// Duration of the sweep, s (default: to the end of the run).
    pub sweep_s: Option<f64>,
    /// Amplitude taper at both ends, s (default 0.25).
    #[serde(default = "default_sweep_taper_s")]
    pub taper_s: f64,
    /// Plates driven.
    #[serde(default)]
    pub plates: PlateSelection,
}

impl SourceSpec for SweepSpec {
    fn kind(&self) -> &'static str {
        "sweep"
    }

    fn build(&self, c: &Check, ctx: BuildContext<'_>) -> Result<BuiltSource, ExcitationError> {
        let start_s = c.non_negative("start_s", self.start_s)?;
        let sweep_s = match self.sweep_s {
            Some(v) => c.positive("sweep_s", v)?,
            None => {
                let rest = ctx.duration_s - start_s;
                if rest > 0.0 {
                    rest
                } else {
                    return Err(c.bad("sweep_s", "the sweep starts after the run ends".into()));
                }
            }
        };
        let taper_s = c.non_negative("taper_s", self.taper_s)?;
        if 2.0 * taper_s > sweep_s {
            return Err(c.bad(
                "taper_s",
                format!("{taper_s} s is more than half the sweep's {sweep_s} s"),
            ));
        }
        let sig = TimeSignal::Sweep {
            amplitude_m: c.non_negative("amplitude_m", self.amplitude_m)?,
            start_hz: c.positive("start_hz", self.start_hz)?,
            end_hz: c.positive("end_hz", self.end_hz)?,
            law: self.law,
            start_s,
            sweep_s,
            taper_s,
        };
        let fmax = sig.max_frequency_hz();
        Ok(BuiltSource {
            plates: c.plates(&self.plates)?,
            signal: Signal::Time(sig),
            shortest_feature: Some((1.0 / fmax, "the sweep's shortest period".into())),
        })
    }
}
