//! One-axis evaluation in a single streaming pass: unweighted and weighted r.m.s.
//! (ISO 2631-1 6.1, eq. 1), running r.m.s. with tau = 1 s, linear (6.3.1 eq. 2) and
//! exponential (eq. 3), MTVV (eq. 4), VDV (6.3.2 eq. 5), crest factor (6.2.1), and the
//! ratios of 6.3.3 (eqs. 6, 7) that say when the additional methods are needed. Memory
//! is the filter state and one second of squared samples, whatever the record's length.

use serde::Serialize;

use super::ComfortError;
use super::bands::{ComfortBand, comfort_bands};
use super::filter::WeightingFilter;
use super::weighting::Weighting;

/// Integration time of the running r.m.s., s (ISO 2631-1 6.3.1 recommends 1 s).
pub const RUNNING_RMS_TAU_S: f64 = 1.0;
/// MTVV / a_w above which the additional methods are needed (6.3.3, eq. 6).
pub const MTVV_RATIO_LIMIT: f64 = 1.5;
/// VDV / (a_w T^1/4) above which the additional methods are needed (6.3.3, eq. 7).
pub const VDV_RATIO_LIMIT: f64 = 1.75;
/// Crest factor up to which the basic method is normally enough (6.2.1).
pub const CREST_FACTOR_LIMIT: f64 = 9.0;

/// The ISO 2631-1 evaluation of one axis.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct AxisResult {
    /// The weighting applied.
    pub weighting: Weighting,
    /// Sample rate, Hz.
    pub sample_rate_hz: f64,
    /// Duration of the record, s.
    pub duration_s: f64,
    /// Unweighted r.m.s., m/s^2.
    pub a_rms_m_s2: f64,
    /// Weighted r.m.s. a_w, m/s^2.
    pub a_w_m_s2: f64,
    /// Vibration dose value, m/s^1.75.
    pub vdv_m_s1_75: f64,
    /// Maximum transient vibration value (linear running r.m.s., tau = 1 s), m/s^2.
    pub mtvv_m_s2: f64,
    /// MTVV with the exponential running r.m.s. (eq. 3), m/s^2.
    pub mtvv_exponential_m_s2: f64,
    /// Peak of the weighted signal, m/s^2.
    pub peak_weighted_m_s2: f64,
    /// Peak of the weighted signal over a_w.
    pub crest_factor: f64,
    /// MTVV / a_w (eq. 6).
    pub mtvv_ratio: f64,
    /// VDV / (a_w T^1/4) (eq. 7).
    pub vdv_ratio: f64,
    /// Whether a ratio exceeds its limit, so that MTVV or VDV must be reported too.
    pub additional_methods_needed: bool,
    /// The comfort reactions of Annex C that a_w falls in.
    pub comfort: Vec<ComfortBand>,
}

/// Streaming evaluator of one axis.
#[derive(Debug, Clone)]
pub struct AxisMeter {
    filter: WeightingFilter,
    dt_s: f64,
    n: u64,
    sum_sq: f64,
    sum_sq_weighted: f64,
    sum_fourth_weighted: f64,
    peak_weighted: f64,
    window: Vec<f64>,
    at: usize,
    window_sum: f64,
    max_window_sum: f64,
    exp_alpha: f64,
    exp_mean_square: f64,
    max_exp_mean_square: f64,
}

impl AxisMeter {
    /// A meter for `weighting` at `sample_rate_hz` (refused when the weighting cannot be
    /// honoured up to 80 Hz at that rate).
    pub fn new(weighting: Weighting, sample_rate_hz: f64) -> Result<Self, ComfortError> {
        let filter = WeightingFilter::new(weighting, sample_rate_hz)?;
        let dt_s = 1.0 / sample_rate_hz;
        let len = (RUNNING_RMS_TAU_S * sample_rate_hz).round().max(1.0) as usize;
        Ok(AxisMeter {
            filter,
            dt_s,
            n: 0,
            sum_sq: 0.0,
            sum_sq_weighted: 0.0,
            sum_fourth_weighted: 0.0,
            peak_weighted: 0.0,
            window: vec![0.0; len],
            at: 0,
            window_sum: 0.0,
            max_window_sum: 0.0,
            exp_alpha: (-dt_s / RUNNING_RMS_TAU_S).exp(),
            exp_mean_square: 0.0,
            max_exp_mean_square: 0.0,
        })
    }

    /// Adds one acceleration sample, m/s^2; returns its weighted value.
    #[inline]
    pub fn push(&mut self, a_m_s2: f64) -> f64 {
        let w = self.filter.process(a_m_s2);
        let w2 = w * w;
        self.n += 1;
        self.sum_sq += a_m_s2 * a_m_s2;
        self.sum_sq_weighted += w2;
        self.sum_fourth_weighted += w2 * w2;
        self.peak_weighted = self.peak_weighted.max(w.abs());
        // Linear running r.m.s. over the last tau (samples before the record count as 0).
        self.window_sum += w2 - self.window[self.at];
        self.window[self.at] = w2;
        self.at += 1;
        if self.at == self.window.len() {
            self.at = 0;
            // Re-add exactly once per window so that rounding cannot drift.
            self.window_sum = self.window.iter().sum();
        }
        self.max_window_sum = self.max_window_sum.max(self.window_sum);
        self.exp_mean_square = self.exp_alpha * self.exp_mean_square + (1.0 - self.exp_alpha) * w2;
        self.max_exp_mean_square = self.max_exp_mean_square.max(self.exp_mean_square);
        w
    }

    /// Bytes the meter holds on the heap: the running r.m.s. window (`tau` of samples)
    /// and the weighting filter's sections. Independent of how much has been pushed.
    pub fn heap_bytes(&self) -> usize {
        self.window.capacity() * std::mem::size_of::<f64>() + self.filter.heap_bytes()
    }

    /// Adds many samples.
    pub fn push_slice(&mut self, a_m_s2: &[f64]) {
        for &a in a_m_s2 {
            self.push(a);
        }
    }

    /// The evaluation of everything pushed so far.
    pub fn result(&self) -> AxisResult {
        let n = self.n.max(1) as f64;
        let duration_s = self.n as f64 * self.dt_s;
        let a_w = (self.sum_sq_weighted / n).sqrt();
        let vdv = (self.sum_fourth_weighted * self.dt_s).powf(0.25);
        let mtvv = (self.max_window_sum / self.window.len() as f64).sqrt();
        let ratio = |num: f64, den: f64| if den > 0.0 { num / den } else { 0.0 };
        let mtvv_ratio = ratio(mtvv, a_w);
        let vdv_ratio = ratio(vdv, a_w * duration_s.powf(0.25));
        AxisResult {
            weighting: self.filter.weighting(),
            sample_rate_hz: self.filter.sample_rate_hz(),
            duration_s,
            a_rms_m_s2: (self.sum_sq / n).sqrt(),
            a_w_m_s2: a_w,
            vdv_m_s1_75: vdv,
            mtvv_m_s2: mtvv,
            mtvv_exponential_m_s2: self.max_exp_mean_square.sqrt(),
            peak_weighted_m_s2: self.peak_weighted,
            crest_factor: ratio(self.peak_weighted, a_w),
            mtvv_ratio,
            vdv_ratio,
            additional_methods_needed: mtvv_ratio > MTVV_RATIO_LIMIT || vdv_ratio > VDV_RATIO_LIMIT,
            comfort: comfort_bands(a_w),
        }
    }
}

/// Evaluates a whole signal.
pub fn evaluate(
    a_m_s2: &[f64],
    weighting: Weighting,
    sample_rate_hz: f64,
) -> Result<AxisResult, ComfortError> {
    let mut m = AxisMeter::new(weighting, sample_rate_hz)?;
    m.push_slice(a_m_s2);
    Ok(m.result())
}

/// The weighted signal.
pub fn weighted(
    a_m_s2: &[f64],
    weighting: Weighting,
    sample_rate_hz: f64,
) -> Result<Vec<f64>, ComfortError> {
    let mut f = WeightingFilter::new(weighting, sample_rate_hz)?;
    Ok(a_m_s2.iter().map(|&a| f.process(a)).collect())
}

/// The linear running r.m.s. of the weighted signal with tau = 1 s, per sample, m/s^2
/// (eq. 2; samples before the record count as zero).
pub fn running_rms(
    a_m_s2: &[f64],
    weighting: Weighting,
    sample_rate_hz: f64,
) -> Result<Vec<f64>, ComfortError> {
    let mut f = WeightingFilter::new(weighting, sample_rate_hz)?;
    let len = (RUNNING_RMS_TAU_S * sample_rate_hz).round().max(1.0) as usize;
    let mut squares = std::collections::VecDeque::with_capacity(len + 1);
    let mut sum = 0.0;
    Ok(a_m_s2
        .iter()
        .map(|&a| {
            let w = f.process(a);
            squares.push_back(w * w);
            sum += w * w;
            if squares.len() > len {
                sum -= squares.pop_front().unwrap_or(0.0);
            }
            (sum.max(0.0) / len as f64).sqrt()
        })
        .collect())
}
