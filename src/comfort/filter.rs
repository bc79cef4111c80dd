//! ISO 2631-1 weightings as digital filters for time signals.
//!
//! Each analog stage becomes one digital section. The high-pass and the upward step are
//! flat near 80 Hz and take the bilinear transform, pre-warped at their corner. The
//! stages that fall off at high frequency (the band-limiting low-pass and the
//! acceleration-velocity transition) are bent by the bilinear transform near Nyquist
//! (about 1.3 dB of Wk at 80 Hz when sampled at 500 Hz), so below
//! [`BILINEAR_FROM_HZ`] they take their poles by the matched z-transform
//! (`z = exp(p T)`, exact) and a five-tap numerator fitted by least squares to the analog
//! complex response from 0.3 Hz to `min(0.4 fs, 100 Hz)`: magnitude and phase then follow
//! the analog definition within a few hundredths of a dB and a fraction of a degree from
//! 0.5 to 80 Hz at 500 Hz sampling. Every filter is checked against the analog
//! definition when it is designed; a rate at which it cannot hold 0.1 dB up to 80 Hz is
//! refused.

use std::f64::consts::TAU;

use nalgebra::{Complex, DMatrix, DVector};

use super::ComfortError;
use super::weighting::{AnalogStage, Weighting};

/// From this sample rate up, every stage takes the pre-warped bilinear transform (its
/// error at 80 Hz is then below 0.01 dB for Wk).
pub const BILINEAR_FROM_HZ: f64 = 4000.0;
/// The band over which a filter must follow the analog weighting, Hz.
pub const CHECK_BAND_HZ: (f64, f64) = (0.5, 80.0);
/// The largest deviation from the analog weighting accepted in the band, dB.
pub const MAX_DEVIATION_DB: f64 = 0.1;

const NB: usize = 5;

/// One digital section `(b0 + b1 z^-1 + ... + b4 z^-4) / (1 + a1 z^-1 + a2 z^-2)`, in
/// transposed direct form II.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Section {
    b: [f64; NB],
    a: [f64; 2],
    state: [f64; NB - 1],
}

impl Section {
    #[inline]
    fn process(&mut self, x: f64) -> f64 {
        let s = &mut self.state;
        let y = self.b[0] * x + s[0];
        s[0] = self.b[1] * x - self.a[0] * y + s[1];
        s[1] = self.b[2] * x - self.a[1] * y + s[2];
        s[2] = self.b[3] * x + s[3];
        s[3] = self.b[4] * x;
        y
    }

    fn response(&self, omega_t: f64) -> Complex<f64> {
        let z = Complex::from_polar(1.0, -omega_t);
        let mut num = Complex::new(0.0, 0.0);
        let mut zk = Complex::new(1.0, 0.0);
        for b in self.b {
            num += zk * b;
            zk *= z;
        }
        num / (Complex::new(1.0, 0.0) + z * self.a[0] + z * z * self.a[1])
    }
}

/// A weighting as a digital filter at one sample rate, with its state.
#[derive(Debug, Clone, PartialEq)]
pub struct WeightingFilter {
    weighting: Weighting,
    sample_rate_hz: f64,
    sections: Vec<Section>,
    /// Largest deviation from the analog weighting over 0.5-80 Hz, dB.
    deviation_db: f64,
}

fn bilinear(stage: &AnalogStage, fs: f64) -> Section {
    let t = 1.0 / fs;
    let k = stage.corner_rad_s / (stage.corner_rad_s * t / 2.0).tan();
    let map = |c: &[f64; 3]| {
        [
            c[0] + c[1] * k + c[2] * k * k,
            2.0 * c[0] - 2.0 * c[2] * k * k,
            c[0] - c[1] * k + c[2] * k * k,
        ]
    };
    let (n, d) = (map(&stage.num), map(&stage.den));
    Section {
        b: [n[0] / d[0], n[1] / d[0], n[2] / d[0], 0.0, 0.0],
        a: [d[1] / d[0], d[2] / d[0]],
        state: [0.0; NB - 1],
    }
}

fn matched_least_squares(stage: &AnalogStage, fs: f64) -> Section {
    let t = 1.0 / fs;
    // Poles of d2 s^2 + d1 s + d0, mapped by z = exp(p T).
    let [d0, d1, d2] = stage.den;
    let disc = Complex::new(d1 * d1 - 4.0 * d0 * d2, 0.0).sqrt();
    let p1 = (-d1 + disc) / (2.0 * d2);
    let p2 = (-d1 - disc) / (2.0 * d2);
    let (z1, z2) = ((p1 * t).exp(), (p2 * t).exp());
    let a = [-(z1 + z2).re, (z1 * z2).re];
    let f_hi = (0.4 * fs).min(100.0);
    let n = 400;
    let mut m = DMatrix::<f64>::zeros(2 * n, NB);
    let mut rhs = DVector::<f64>::zeros(2 * n);
    for i in 0..n {
        let f = 0.3 * (f_hi / 0.3f64).powf(i as f64 / (n - 1) as f64);
        let w = TAU * f;
        let z = Complex::from_polar(1.0, -w * t);
        let s = Complex::new(0.0, w);
        let h = {
            let p = |c: &[f64; 3]| c[0] + s * c[1] + s * s * c[2];
            p(&stage.num) / p(&stage.den)
        };
        let target = h * (Complex::new(1.0, 0.0) + z * a[0] + z * z * a[1]);
        let weight = 1.0 / target.norm();
        let mut zk = Complex::new(weight, 0.0);
        for k in 0..NB {
            m[(i, k)] = zk.re;
            m[(n + i, k)] = zk.im;
            zk *= z;
        }
        rhs[i] = target.re * weight;
        rhs[n + i] = target.im * weight;
    }
    let b = m
        .svd(true, true)
        .solve(&rhs, 1e-14)
        .expect("the SVD has both factors");
    Section {
        b: std::array::from_fn(|k| b[k]),
        a,
        state: [0.0; NB - 1],
    }
}

impl WeightingFilter {
    /// Designs the filter of `weighting` at `sample_rate_hz` and checks it against the
    /// analog definition over 0.5-80 Hz.
    pub fn new(weighting: Weighting, sample_rate_hz: f64) -> Result<Self, ComfortError> {
        let refuse = |reason: String| ComfortError::SampleRate {
            sample_rate_hz,
            weighting: weighting.as_str(),
            reason,
        };
        if !(sample_rate_hz.is_finite() && sample_rate_hz > 0.0) {
            return Err(refuse("the rate must be positive and finite".into()));
        }
        if sample_rate_hz <= 2.0 * CHECK_BAND_HZ.1 {
            return Err(refuse(format!(
                "its Nyquist frequency {} Hz is below the {} Hz that ISO 2631-1 weights up to",
                sample_rate_hz / 2.0,
                CHECK_BAND_HZ.1
            )));
        }
        let sections = weighting
            .stages()
            .iter()
            .map(|st| {
                if sample_rate_hz >= BILINEAR_FROM_HZ || !st.low_pass_type {
                    bilinear(st, sample_rate_hz)
                } else {
                    matched_least_squares(st, sample_rate_hz)
                }
            })
            .collect();
        let mut f = WeightingFilter {
            weighting,
            sample_rate_hz,
            sections,
            deviation_db: 0.0,
        };
        f.deviation_db = f.deviation_from_analog_db(CHECK_BAND_HZ.0, CHECK_BAND_HZ.1, 400);
        if f.deviation_db.is_nan() || f.deviation_db > MAX_DEVIATION_DB {
            return Err(refuse(format!(
                "the digital {} deviates {:.2} dB from ISO 2631-1 between {} and {} Hz (at most {MAX_DEVIATION_DB} dB); sample at 500 Hz or more",
                weighting.as_str(),
                f.deviation_db,
                CHECK_BAND_HZ.0,
                CHECK_BAND_HZ.1
            )));
        }
        Ok(f)
    }

    /// Bytes held on the heap (its second-order sections).
    pub fn heap_bytes(&self) -> usize {
        self.sections.capacity() * std::mem::size_of::<Section>()
    }

    /// The weighting.
    pub fn weighting(&self) -> Weighting {
        self.weighting
    }

    /// The sample rate, Hz.
    pub fn sample_rate_hz(&self) -> f64 {
        self.sample_rate_hz
    }

    /// Filters one sample.
    #[inline]
    pub fn process(&mut self, x: f64) -> f64 {
        self.sections.iter_mut().fold(x, |v, s| s.process(v))
    }

    /// Clears the state.
    pub fn reset(&mut self) {
        for s in &mut self.sections {
            s.state = [0.0; NB - 1];
        }
    }

    /// The digital filter's frequency response at `frequency_hz`.
    pub fn response(&self, frequency_hz: f64) -> Complex<f64> {
        let wt = TAU * frequency_hz / self.sample_rate_hz;
        self.sections
            .iter()
            .fold(Complex::new(1.0, 0.0), |h, s| h * s.response(wt))
    }

    /// Largest magnitude deviation from the analog weighting over `[f_lo, f_hi]`, dB,
    /// on `n` logarithmically spaced frequencies.
    pub fn deviation_from_analog_db(&self, f_lo: f64, f_hi: f64, n: usize) -> f64 {
        (0..n)
            .map(|i| {
                let f = f_lo * (f_hi / f_lo).powf(i as f64 / (n - 1) as f64);
                let d = self.response(f).norm() / self.weighting.magnitude(f);
                (20.0 * d.log10()).abs()
            })
            .fold(0.0, f64::max)
    }

    /// Largest deviation over 0.5-80 Hz found when the filter was designed, dB.
    pub fn deviation_db(&self) -> f64 {
        self.deviation_db
    }
}

/// One weighting filter run on `L` signals at once (the designs of a study stepped
/// together): the same sections and the same operations in the same order as
/// [`WeightingFilter::process`], so each lane is that filter's output bit for bit, laid
/// out for the compiler to vectorise across lanes.
#[derive(Debug, Clone, PartialEq)]
pub struct WeightingLanes<const L: usize> {
    sections: Vec<([f64; NB], [f64; 2])>,
    state: Vec<[[f64; L]; NB - 1]>,
}

impl<const L: usize> WeightingLanes<L> {
    /// `L` copies of `filter`, at rest.
    pub fn new(filter: &WeightingFilter) -> Self {
        WeightingLanes {
            sections: filter.sections.iter().map(|s| (s.b, s.a)).collect(),
            state: vec![[[0.0; L]; NB - 1]; filter.sections.len()],
        }
    }

    /// Filters one sample of each lane.
    #[inline(always)]
    #[allow(clippy::needless_range_loop)] // lane loops over several arrays: vectorised
    pub fn process(&mut self, x: [f64; L]) -> [f64; L] {
        let mut v = x;
        for (&(b, a), state) in self.sections.iter().zip(self.state.iter_mut()) {
            // Coefficients and state in locals: the compiler then knows they do not alias
            // and vectorises across lanes.
            let [mut s0, mut s1, mut s2, mut s3] = *state;
            let mut y = [0.0; L];
            for l in 0..L {
                y[l] = b[0] * v[l] + s0[l];
            }
            // Row by row: each row takes the next row's old value.
            for l in 0..L {
                s0[l] = b[1] * v[l] - a[0] * y[l] + s1[l];
            }
            for l in 0..L {
                s1[l] = b[2] * v[l] - a[1] * y[l] + s2[l];
            }
            for l in 0..L {
                s2[l] = b[3] * v[l] + s3[l];
            }
            for l in 0..L {
                s3[l] = b[4] * v[l];
            }
            *state = [s0, s1, s2, s3];
            v = y;
        }
        v
    }
}
