//! A periodic multisine on the plates (the "periodic random" of rig labs): equal
//! amplitudes on every line `k / period` of a band, Schroeder's or random phases.

use std::sync::Arc;

use serde::Deserialize;

use super::{BuildContext, BuiltSource, Check, ExcitationError, PlateSelection, SourceSpec};
use crate::excitation::{Signal, TimeSignal};

/// A periodic multisine on the plates (periodic random): equal amplitudes on every
/// `1 / period_s` from `start_hz` to `end_hz`.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MultisineSpec {
    /// R.m.s. of the sum, m.
    pub amplitude_m: f64,
    /// Lowest line, Hz.
    pub start_hz: f64,
    /// Highest line, Hz.
    pub end_hz: f64,
    /// Period, s: the lines' spacing is its inverse.
    pub period_s: f64,
    /// Random phases from this seed (default: Schroeder's phases).
    pub seed: Option<u64>,
    /// Start, s.
    #[serde(default)]
    pub start_s: f64,
    /// Amplitude taper at the start, s (default: one period).
    pub taper_s: Option<f64>,
    /// Plates driven.
    #[serde(default)]
    pub plates: PlateSelection,
}

impl SourceSpec for MultisineSpec {
    fn kind(&self) -> &'static str {
        "multisine"
    }

    fn build(&self, c: &Check, ctx: BuildContext<'_>) -> Result<BuiltSource, ExcitationError> {
        let period = c.positive("period_s", self.period_s)?;
        let start_hz = c.positive("start_hz", self.start_hz)?;
        let end_hz = c.positive("end_hz", self.end_hz)?;
        // The lines are counted before they are made: a long period over a wide band is
        // millions of sines at every step.
        let lines = (end_hz * period).floor() - (start_hz * period).ceil().max(1.0) + 1.0;
        if lines > crate::limits::MAX_MULTISINE_LINES {
            return Err(c.bad(
                "period_s",
                format!(
                    "{period} s over {start_hz}-{end_hz} Hz is {lines:.3e} lines (one every 1 / period_s), more than the {} a multisine may have: shorten the period or narrow the band",
                    crate::limits::MAX_MULTISINE_LINES
                ),
            ));
        }
        if end_hz < start_hz || (end_hz * period).floor() < (start_hz * period).ceil() {
            return Err(c.bad(
                "end_hz",
                format!(
                    "no line k / {period} s between {start_hz} and {end_hz} Hz: widen the band or lengthen the period"
                ),
            ));
        }
        match self.taper_s {
            Some(t) => c.taper_within_run(self.start_s, t, "taper_s =", &ctx)?,
            None => c.taper_within_run(
                self.start_s,
                period,
                "the taper (by default one period_s)",
                &ctx,
            )?,
        }
        let components = crate::excitation::multisine_components(
            c.non_negative("amplitude_m", self.amplitude_m)?,
            start_hz,
            end_hz,
            period,
            self.seed,
        );
        let sig = TimeSignal::Multisine {
            components: Arc::new(components),
            start_s: c.non_negative("start_s", self.start_s)?,
            taper_s: c.non_negative("taper_s", self.taper_s.unwrap_or(period))?,
        };
        let fmax = sig.max_frequency_hz();
        Ok(BuiltSource {
            plates: c.plates(&self.plates)?,
            signal: Signal::Time(sig),
            shortest_feature: Some((1.0 / fmax, "the multisine's shortest period".into())),
        })
    }
}
