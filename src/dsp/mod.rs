//! Signal processing on plain slices: r.m.s. and peak, Welch power spectral density,
//! cross-spectral transfer-function estimates, and frequency grids.

use rustfft::{FftPlanner, num_complex::Complex};

/// Root mean square of a signal.
pub fn rms(x: &[f64]) -> f64 {
    if x.is_empty() {
        return 0.0;
    }
    (x.iter().map(|v| v * v).sum::<f64>() / x.len() as f64).sqrt()
}

/// Largest absolute value.
pub fn peak_abs(x: &[f64]) -> f64 {
    x.iter().fold(0.0, |m, v| m.max(v.abs()))
}

/// A one-sided spectral estimate.
#[derive(Debug, Clone, PartialEq)]
pub struct Spectrum {
    /// Frequencies (per unit of the sample spacing: Hz for time, cycle/m for distance).
    pub frequency: Vec<f64>,
    /// Density, units^2 per frequency unit.
    pub density: Vec<f64>,
}

fn hann(n: usize) -> Vec<f64> {
    (0..n)
        .map(|i| 0.5 * (1.0 - (std::f64::consts::TAU * i as f64 / n as f64).cos()))
        .collect()
}

/// Segments of `segment_len` with 50 % overlap, Hann window, FFT; calls `f` with the
/// spectra of each segment.
fn segments(
    signals: &[&[f64]],
    segment_len: usize,
    mut f: impl FnMut(&[Vec<Complex<f64>>]),
) -> usize {
    let n = signals[0].len();
    let w = hann(segment_len);
    let mut planner = FftPlanner::new();
    let fft = planner.plan_fft_forward(segment_len);
    let hop = segment_len / 2;
    let mut count = 0;
    let mut start = 0;
    while start + segment_len <= n {
        let spectra: Vec<Vec<Complex<f64>>> = signals
            .iter()
            .map(|x| {
                let seg = &x[start..start + segment_len];
                let mean = seg.iter().sum::<f64>() / segment_len as f64;
                let mut buf: Vec<Complex<f64>> = seg
                    .iter()
                    .zip(&w)
                    .map(|(v, wi)| Complex::new((v - mean) * wi, 0.0))
                    .collect();
                fft.process(&mut buf);
                buf
            })
            .collect();
        f(&spectra);
        count += 1;
        start += hop;
    }
    count
}

/// Welch's estimate of the one-sided power spectral density of `x` sampled every
/// `spacing` (s or m): Hann-windowed segments of `segment_len` samples, 50 % overlap,
/// scaled so that the density integrates to the variance.
pub fn welch_psd(x: &[f64], spacing: f64, segment_len: usize) -> Spectrum {
    assert!(
        segment_len >= 8 && x.len() >= segment_len,
        "signal shorter than one segment"
    );
    let w = hann(segment_len);
    let u: f64 = w.iter().map(|v| v * v).sum();
    let nf = segment_len / 2 + 1;
    let mut acc = vec![0.0; nf];
    let count = segments(&[x], segment_len, |s| {
        for (k, a) in acc.iter_mut().enumerate() {
            *a += s[0][k].norm_sqr();
        }
    });
    let fs = 1.0 / spacing;
    let scale = 1.0 / (fs * u * count as f64);
    let density = acc
        .iter()
        .enumerate()
        .map(|(k, a)| {
            let one_sided = if k == 0 || (segment_len.is_multiple_of(2) && k == nf - 1) {
                1.0
            } else {
                2.0
            };
            a * scale * one_sided
        })
        .collect();
    Spectrum {
        frequency: (0..nf)
            .map(|k| k as f64 * fs / segment_len as f64)
            .collect(),
        density,
    }
}

/// The H1 estimate of the transfer function from `input` to `output`,
/// `G_xy / G_xx`, by Welch averaging; returns the frequencies and complex gains.
pub fn transfer_estimate(
    input: &[f64],
    output: &[f64],
    spacing: f64,
    segment_len: usize,
) -> (Vec<f64>, Vec<Complex<f64>>) {
    assert_eq!(input.len(), output.len(), "input and output lengths differ");
    let nf = segment_len / 2 + 1;
    let mut gxx = vec![0.0; nf];
    let mut gxy = vec![Complex::new(0.0, 0.0); nf];
    segments(&[input, output], segment_len, |s| {
        for k in 0..nf {
            gxx[k] += s[0][k].norm_sqr();
            gxy[k] += s[0][k].conj() * s[1][k];
        }
    });
    let fs = 1.0 / spacing;
    (
        (0..nf)
            .map(|k| k as f64 * fs / segment_len as f64)
            .collect(),
        gxy.iter().zip(&gxx).map(|(a, b)| a / *b).collect(),
    )
}

/// `n` frequencies from `fmin` to `fmax`, linearly or logarithmically spaced.
pub fn frequency_grid(fmin: f64, fmax: f64, n: usize, logarithmic: bool) -> Vec<f64> {
    if n == 1 {
        return vec![fmin];
    }
    (0..n)
        .map(|i| {
            let u = i as f64 / (n - 1) as f64;
            if logarithmic {
                fmin * (fmax / fmin).powf(u)
            } else {
                fmin + (fmax - fmin) * u
            }
        })
        .collect()
}

/// The transfer function from `input` to `output` as the ratio of their spectra over the
/// whole record (zero-padded, no window): exact for a linear system when the record
/// starts at rest and ends after the response has died away (a tapered sweep or a
/// transient test). Returns the frequencies and complex gains.
pub fn spectrum_ratio(
    input: &[f64],
    output: &[f64],
    spacing: f64,
) -> (Vec<f64>, Vec<Complex<f64>>) {
    assert_eq!(input.len(), output.len(), "input and output lengths differ");
    let n = (2 * input.len()).next_power_of_two();
    let spectrum = |x: &[f64]| {
        let mut buf: Vec<Complex<f64>> = x.iter().map(|v| Complex::new(*v, 0.0)).collect();
        buf.resize(n, Complex::new(0.0, 0.0));
        FftPlanner::new().plan_fft_forward(n).process(&mut buf);
        buf
    };
    let (x, y) = (spectrum(input), spectrum(output));
    let fs = 1.0 / spacing;
    (
        (0..=n / 2).map(|k| k as f64 * fs / n as f64).collect(),
        (0..=n / 2).map(|k| y[k] / x[k]).collect(),
    )
}

/// A multiple-input, multiple-output transfer estimate: per frequency the matrix of
/// gains from each input to each output, and each output's multiple coherence.
#[derive(Debug, Clone)]
pub struct MimoEstimate {
    /// Frequencies.
    pub frequency: Vec<f64>,
    /// Per frequency, outputs x inputs.
    pub h: Vec<nalgebra::DMatrix<Complex<f64>>>,
    /// Per frequency, each output's multiple coherence with all the inputs (0..1).
    pub coherence: Vec<Vec<f64>>,
}

/// The H1 estimate of a MIMO system from records of its inputs and outputs, by Welch
/// averaging (Hann segments of `segment_len` samples, 50 % overlap):
/// `H = G_yx G_xx^-1`, with the inputs' cross-spectral matrix `G_xx = E[X X^H]` and the
/// outputs' against the inputs' `G_yx = E[Y X^H]`; the multiple coherence of output `i`
/// is `(H G_xx H^H)_ii / G_yy,ii`. The inputs must be uncorrelated enough for `G_xx` to be
/// well conditioned (frequencies where it is singular get no estimate: NaN).
pub fn mimo_h1(
    inputs: &[&[f64]],
    outputs: &[&[f64]],
    spacing: f64,
    segment_len: usize,
) -> MimoEstimate {
    use nalgebra::DMatrix;
    let (ni, no) = (inputs.len(), outputs.len());
    let nf = segment_len / 2 + 1;
    let zero = Complex::new(0.0, 0.0);
    let mut gxx = vec![DMatrix::<Complex<f64>>::from_element(ni, ni, zero); nf];
    let mut gyx = vec![DMatrix::<Complex<f64>>::from_element(no, ni, zero); nf];
    let mut gyy = vec![vec![0.0; no]; nf];
    let all: Vec<&[f64]> = inputs.iter().chain(outputs).copied().collect();
    segments(&all, segment_len, |s| {
        for k in 0..nf {
            for a in 0..ni {
                for b in 0..ni {
                    gxx[k][(a, b)] += s[a][k] * s[b][k].conj();
                }
                for o in 0..no {
                    gyx[k][(o, a)] += s[ni + o][k] * s[a][k].conj();
                }
            }
            for o in 0..no {
                gyy[k][o] += s[ni + o][k].norm_sqr();
            }
        }
    });
    let mut h = Vec::with_capacity(nf);
    let mut coherence = Vec::with_capacity(nf);
    for k in 0..nf {
        match gxx[k].clone().try_inverse() {
            Some(inv) => {
                let hk = &gyx[k] * inv;
                let explained = &hk * &gxx[k] * hk.adjoint();
                coherence.push(
                    (0..no)
                        .map(|o| {
                            if gyy[k][o] > 0.0 {
                                (explained[(o, o)].re / gyy[k][o]).clamp(0.0, 1.0)
                            } else {
                                0.0
                            }
                        })
                        .collect(),
                );
                h.push(hk);
            }
            None => {
                h.push(DMatrix::from_element(
                    no,
                    ni,
                    Complex::new(f64::NAN, f64::NAN),
                ));
                coherence.push(vec![f64::NAN; no]);
            }
        }
    }
    let fs = 1.0 / spacing;
    MimoEstimate {
        frequency: (0..nf)
            .map(|k| k as f64 * fs / segment_len as f64)
            .collect(),
        h,
        coherence,
    }
}

/// The discrete Fourier transform of a real signal zero-padded to `n` samples (all `n`
/// bins).
pub fn fft_real(x: &[f64], n: usize) -> Vec<Complex<f64>> {
    let mut buf: Vec<Complex<f64>> = x.iter().map(|v| Complex::new(*v, 0.0)).collect();
    buf.resize(n, Complex::new(0.0, 0.0));
    FftPlanner::new().plan_fft_forward(n).process(&mut buf);
    buf
}

/// The real signal of a spectrum of all `n` bins (its inverse transform's real part,
/// scaled by `1 / n`).
pub fn ifft_real(spectrum: &[Complex<f64>]) -> Vec<f64> {
    let n = spectrum.len();
    let mut buf = spectrum.to_vec();
    FftPlanner::new().plan_fft_inverse(n).process(&mut buf);
    buf.iter().map(|z| z.re / n as f64).collect()
}
