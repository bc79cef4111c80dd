//! Whole-body vibration comfort by ISO 2631-1:1997, for simulated and measured
//! accelerations: the frequency weightings (as analog responses and as digital filters),
//! weighted r.m.s., running r.m.s., MTVV, VDV, crest factor, the vibration total value,
//! the comfort reactions of Annex C, SEAT (ISO 10326-1), and a_w from a PSD. Plain slices
//! and streams in, numbers out: this module knows nothing of trucks.

mod bands;
mod filter;
mod measured;
mod meter;
mod weighting;

pub use bands::{BANDS, ComfortBand, comfort_bands, describe};
pub use filter::{
    BILINEAR_FROM_HZ, CHECK_BAND_HZ, MAX_DEVIATION_DB, WeightingFilter, WeightingLanes,
};
pub use measured::{ChannelSpec, MeasuredInput, MeasuredReport, SeatResult, axis_of, evaluate_csv};
pub use meter::{
    AxisMeter, AxisResult, CREST_FACTOR_LIMIT, MTVV_RATIO_LIMIT, RUNNING_RMS_TAU_S,
    VDV_RATIO_LIMIT, evaluate, running_rms, weighted,
};
pub use weighting::{Weighting, WeightingParameters};

/// A translational axis of a seated person (ISO 2631-1 Figure 1).
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Axis {
    /// Fore-and-aft.
    X,
    /// Lateral.
    Y,
    /// Vertical.
    Z,
}

impl Axis {
    /// The weighting for comfort and health on a seat surface (Table 1): Wd for x and y,
    /// Wk for z.
    pub fn seat_weighting(self) -> Weighting {
        match self {
            Axis::X | Axis::Y => Weighting::Wd,
            Axis::Z => Weighting::Wk,
        }
    }

    /// Multiplying factor k for comfort on a seat surface (8.2.2): 1 on every axis.
    pub fn comfort_factor(self) -> f64 {
        1.0
    }

    /// Multiplying factor k for health (7.2.3): 1.4 for x and y, 1 for z.
    pub fn health_factor(self) -> f64 {
        match self {
            Axis::X | Axis::Y => 1.4,
            Axis::Z => 1.0,
        }
    }
}

/// Errors of the comfort evaluation.
#[derive(Debug, thiserror::Error)]
pub enum ComfortError {
    /// The sample rate cannot carry the weighting.
    #[error("a sample rate of {sample_rate_hz} Hz is refused for {weighting}: {reason}")]
    SampleRate {
        /// The rate.
        sample_rate_hz: f64,
        /// The weighting.
        weighting: &'static str,
        /// Why.
        reason: String,
    },
    /// A measured data file is malformed.
    #[error(transparent)]
    Data(#[from] crate::table::TableError),
    /// An argument is out of range.
    #[error("{0}")]
    Argument(String),
}

/// Vibration total value `a_v = sqrt(sum (k_j a_wj)^2)` (eq. 9), m/s^2.
pub fn vibration_total_value(weighted_rms_and_factor: &[(f64, f64)]) -> f64 {
    weighted_rms_and_factor
        .iter()
        .map(|(a, k)| (k * a).powi(2))
        .sum::<f64>()
        .sqrt()
}

/// SEAT (ISO 10326-1): weighted r.m.s. on the seat over that at its base (the cabin
/// floor), both with the same weighting.
pub fn seat_transmissibility(seat_a_w_m_s2: f64, floor_a_w_m_s2: f64) -> f64 {
    seat_a_w_m_s2 / floor_a_w_m_s2
}

/// Weighted r.m.s. from a one-sided acceleration PSD, `a_w = sqrt(int |W(f)|^2 G(f) df)`
/// (the frequency-domain equivalent of eq. 1), by the trapezoidal rule over the given
/// frequencies (Hz) and densities ((m/s^2)^2/Hz).
pub fn a_w_from_psd(
    frequency_hz: &[f64],
    psd_m2_s4_hz: &[f64],
    weighting: Weighting,
) -> Result<f64, ComfortError> {
    if frequency_hz.len() != psd_m2_s4_hz.len() || frequency_hz.len() < 2 {
        return Err(ComfortError::Argument(
            "a PSD needs at least two frequencies, as many densities as frequencies".into(),
        ));
    }
    if frequency_hz
        .windows(2)
        .any(|w| w[1].is_nan() || w[1] <= w[0])
    {
        return Err(ComfortError::Argument(
            "the PSD's frequencies must increase".into(),
        ));
    }
    let g = |i: usize| weighting.magnitude(frequency_hz[i]).powi(2) * psd_m2_s4_hz[i];
    let integral: f64 = (1..frequency_hz.len())
        .map(|i| 0.5 * (g(i) + g(i - 1)) * (frequency_hz[i] - frequency_hz[i - 1]))
        .sum();
    Ok(integral.max(0.0).sqrt())
}
