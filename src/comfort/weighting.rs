//! The frequency weightings of ISO 2631-1:1997 Annex A (the same as ISO 8041): each the
//! product of a band-limiting high-pass `Hh`, low-pass `Hl`, an acceleration-velocity
//! transition `Ht` and an upward step `Hs`, with `s = j 2 pi f`:
//!
//! - `Hh = 1 / (1 + sqrt(2) w1/s + (w1/s)^2)`
//! - `Hl = 1 / (1 + sqrt(2) s/w2 + (s/w2)^2)`
//! - `Ht = (1 + s/w3) / (1 + s/(Q4 w4) + (s/w4)^2)`
//! - `Hs = (1 + s/(Q5 w5) + (s/w5)^2) / (1 + s/(Q6 w6) + (s/w6)^2) (w5/w6)^2`
//!
//! A corner at infinity makes its stage 1.

use std::f64::consts::TAU;

use nalgebra::Complex;

/// An ISO 2631-1 frequency weighting.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Weighting {
    /// Vertical (z) on a seat, feet; the comfort and health weighting for z.
    Wk,
    /// Horizontal (x, y) on a seat.
    Wd,
    /// Motion sickness (vertical, 0.1-0.5 Hz).
    Wf,
    /// Backrest, x.
    Wc,
    /// Rotation.
    We,
    /// Head, vertical (recumbent).
    Wj,
}

/// A second-order analog stage `(n0 + n1 s + n2 s^2) / (d0 + d1 s + d2 s^2)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct AnalogStage {
    pub num: [f64; 3],
    pub den: [f64; 3],
    /// A characteristic frequency of the stage, rad/s (for pre-warping).
    pub corner_rad_s: f64,
    /// Whether the stage falls off at high frequency (a low-pass-type stage), which a
    /// bilinear transform bends near Nyquist.
    pub low_pass_type: bool,
}

impl AnalogStage {
    fn response(&self, s: Complex<f64>) -> Complex<f64> {
        let p = |c: &[f64; 3]| c[0] + s * c[1] + s * s * c[2];
        p(&self.num) / p(&self.den)
    }
}

/// The parameters of a weighting (Table A.2 of ISO 2631-1): corner frequencies in Hz
/// (infinity for an absent stage), quality factors, gain.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WeightingParameters {
    /// High-pass corner f1, Hz.
    pub f1_hz: f64,
    /// Low-pass corner f2, Hz.
    pub f2_hz: f64,
    /// Transition zero f3, Hz.
    pub f3_hz: f64,
    /// Transition pole f4, Hz.
    pub f4_hz: f64,
    /// Q4.
    pub q4: f64,
    /// Upward-step zero f5, Hz.
    pub f5_hz: f64,
    /// Q5.
    pub q5: f64,
    /// Upward-step pole f6, Hz.
    pub f6_hz: f64,
    /// Q6.
    pub q6: f64,
    /// Gain K.
    pub gain: f64,
}

const INF: f64 = f64::INFINITY;

impl Weighting {
    /// All six weightings.
    pub const ALL: [Weighting; 6] = [
        Weighting::Wk,
        Weighting::Wd,
        Weighting::Wf,
        Weighting::Wc,
        Weighting::We,
        Weighting::Wj,
    ];

    /// Name as used on the command line (`wk`, ...).
    pub fn as_str(self) -> &'static str {
        match self {
            Weighting::Wk => "wk",
            Weighting::Wd => "wd",
            Weighting::Wf => "wf",
            Weighting::Wc => "wc",
            Weighting::We => "we",
            Weighting::Wj => "wj",
        }
    }

    /// Parses `wk`, `Wk`, ...
    pub fn parse(s: &str) -> Option<Self> {
        Weighting::ALL
            .into_iter()
            .find(|w| w.as_str().eq_ignore_ascii_case(s.trim()))
    }

    /// ISO 2631-1 Table A.2.
    pub fn parameters(self) -> WeightingParameters {
        let p = |f1_hz, f2_hz, f3_hz, f4_hz, q4, f5_hz, q5, f6_hz, q6| WeightingParameters {
            f1_hz,
            f2_hz,
            f3_hz,
            f4_hz,
            q4,
            f5_hz,
            q5,
            f6_hz,
            q6,
            gain: 1.0,
        };
        match self {
            Weighting::Wk => p(0.4, 100.0, 12.5, 12.5, 0.63, 2.37, 0.91, 3.35, 0.91),
            Weighting::Wd => p(0.4, 100.0, 2.0, 2.0, 0.63, INF, 0.0, INF, 0.0),
            Weighting::Wf => p(0.08, 0.63, INF, 0.25, 0.86, 0.0625, 0.80, 0.10, 0.80),
            Weighting::Wc => p(0.4, 100.0, 8.0, 8.0, 0.63, INF, 0.0, INF, 0.0),
            Weighting::We => p(0.4, 100.0, 1.0, 1.0, 0.63, INF, 0.0, INF, 0.0),
            Weighting::Wj => p(0.4, 100.0, INF, INF, 0.0, 3.75, 0.91, 5.32, 0.91),
        }
    }

    /// The weighting's analog stages: Hh, Hl, Ht and Hs, those that exist.
    pub(crate) fn stages(self) -> Vec<AnalogStage> {
        let p = self.parameters();
        let w = |f: f64| TAU * f;
        let sqrt2 = std::f64::consts::SQRT_2;
        let mut out = Vec::with_capacity(4);
        let w1 = w(p.f1_hz);
        out.push(AnalogStage {
            num: [0.0, 0.0, 1.0],
            den: [w1 * w1, sqrt2 * w1, 1.0],
            corner_rad_s: w1,
            low_pass_type: false,
        });
        let w2 = w(p.f2_hz);
        out.push(AnalogStage {
            num: [1.0, 0.0, 0.0],
            den: [1.0, sqrt2 / w2, 1.0 / (w2 * w2)],
            corner_rad_s: w2,
            low_pass_type: true,
        });
        if p.f4_hz.is_finite() {
            let w4 = w(p.f4_hz);
            let n1 = if p.f3_hz.is_finite() {
                1.0 / w(p.f3_hz)
            } else {
                0.0
            };
            out.push(AnalogStage {
                num: [p.gain, p.gain * n1, 0.0],
                den: [1.0, 1.0 / (p.q4 * w4), 1.0 / (w4 * w4)],
                corner_rad_s: w4,
                low_pass_type: true,
            });
        }
        if p.f5_hz.is_finite() {
            let (w5, w6) = (w(p.f5_hz), w(p.f6_hz));
            let g = (w5 / w6).powi(2);
            out.push(AnalogStage {
                num: [g, g / (p.q5 * w5), g / (w5 * w5)],
                den: [1.0, 1.0 / (p.q6 * w6), 1.0 / (w6 * w6)],
                corner_rad_s: w6,
                low_pass_type: false,
            });
        }
        out
    }

    /// The analog (complex) weighting `H(j 2 pi f)`.
    pub fn response(self, frequency_hz: f64) -> Complex<f64> {
        let s = Complex::new(0.0, TAU * frequency_hz);
        self.stages()
            .iter()
            .fold(Complex::new(1.0, 0.0), |h, st| h * st.response(s))
    }

    /// `|W(f)|`, for weighting an FRF or a PSD in the frequency domain.
    pub fn magnitude(self, frequency_hz: f64) -> f64 {
        self.response(frequency_hz).norm()
    }
}
