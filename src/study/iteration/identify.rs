//! Identification for a drive-file iteration: the frequency response from the plate
//! commands to the target channels, from uncorrelated (one per plate) band-limited random commands
//! played on the rig under the (nonlinear) 3D truck, by the H1 estimator from Welch
//! cross-spectra (`crate::dsp::mimo_h1`), with each channel's multiple coherence.
//!
//! The commands: random noise per plate (independent seeds: every frequency bin of the
//! record with a random phase, so that the sum is Gaussian), flat in velocity (its
//! displacement spectrum falling as `1 / f`, as a road's does) over the band, scaled to
//! the amplitude's r.m.s., tapered in and out over a second.

use nalgebra::{Complex, DMatrix};
use rand::{RngExt, SeedableRng};
use serde::Serialize;

use super::super::StudyError;
use crate::dsp::{ifft_real, mimo_h1};
use crate::vehicle::PerPlate;

type C64 = Complex<f64>;

/// How to identify.
#[derive(Debug, Clone, PartialEq)]
pub struct IdentificationSpec {
    /// R.m.s. of each plate's command, m.
    pub amplitude_m: f64,
    /// Band of the commands and of the drive, Hz.
    pub band_hz: (f64, f64),
    /// Length of the commands, s.
    pub duration_s: f64,
    /// Welch segment, s (the lines' spacing is its inverse).
    pub segment_s: f64,
    /// Seed of the noise.
    pub seed: u64,
}

impl Default for IdentificationSpec {
    /// 2 mm r.m.s. per plate over 0.25-50 Hz (a road at highway speed reaches about
    /// 47 Hz; its long waves move the cabin below 0.5 Hz), 512 s, 16 s segments
    /// (0.0625 Hz lines, fine enough for the cabin's modes; 63 averages).
    fn default() -> Self {
        IdentificationSpec {
            amplitude_m: 0.002,
            band_hz: (0.25, 50.0),
            duration_s: 512.0,
            segment_s: 16.0,
            seed: 1,
        }
    }
}

/// The identified response.
#[derive(Debug, Clone)]
pub struct Identification {
    /// Lines in the band, Hz.
    pub frequency_hz: Vec<f64>,
    /// Per line, targets x plates (per metre of command).
    pub h: Vec<DMatrix<C64>>,
    /// Per line, each target's multiple coherence.
    pub coherence: Vec<Vec<f64>>,
}

/// What the identification says of itself.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct IdentificationSummary {
    /// The band, Hz.
    pub band_hz: [f64; 2],
    /// Each plate's command r.m.s., m.
    pub amplitude_m: f64,
    /// The commands' length, s.
    pub duration_s: f64,
    /// Lines in the band.
    pub lines: usize,
    /// The lowest multiple coherence of any target channel on any line.
    pub coherence_min: f64,
    /// Each channel's lowest coherence.
    pub coherence_min_per_channel: std::collections::BTreeMap<String, f64>,
}

/// Uncorrelated band-limited random commands of `n` samples every `step_s`, one for each
/// of `plates` plates.
pub fn commands(
    spec: &IdentificationSpec,
    step_s: f64,
    n: usize,
    plates: usize,
) -> Vec<PerPlate<f64>> {
    let nfft = n.next_power_of_two();
    let df = 1.0 / (nfft as f64 * step_s);
    let taper = (1.0 / step_s).round() as usize;
    let columns: Vec<Vec<f64>> = (0..plates)
        .map(|p| {
            let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(
                spec.seed.wrapping_mul(31).wrapping_add(p as u64),
            );
            let mut s = vec![C64::new(0.0, 0.0); nfft];
            for k in 1..nfft / 2 {
                let f = k as f64 * df;
                if f >= spec.band_hz.0 && f <= spec.band_hz.1 {
                    let z = C64::from_polar(1.0 / f, std::f64::consts::TAU * rng.random::<f64>());
                    s[k] = z;
                    s[nfft - k] = z.conj();
                }
            }
            let mut x = ifft_real(&s);
            x.truncate(n);
            for i in 0..taper.min(n / 2) {
                let w = 0.5 * (1.0 - (std::f64::consts::PI * i as f64 / taper as f64).cos());
                x[i] *= w;
                x[n - 1 - i] *= w;
            }
            let r = crate::dsp::rms(&x);
            x.iter().map(|v| v * spec.amplitude_m / r).collect()
        })
        .collect();
    (0..n)
        .map(|i| std::array::from_fn(|p| columns.get(p).map_or(0.0, |c| c[i])))
        .collect()
}

/// The response from the commands to the responses (`responses[channel][sample]`), on
/// the lines of the band.
pub fn estimate(
    spec: &IdentificationSpec,
    step_s: f64,
    commands: &[PerPlate<f64>],
    plates: usize,
    responses: &[Vec<f64>],
) -> Result<Identification, StudyError> {
    let inputs: Vec<Vec<f64>> = (0..plates)
        .map(|p| commands.iter().map(|c| c[p]).collect())
        .collect();
    let ins: Vec<&[f64]> = inputs.iter().map(|v| v.as_slice()).collect();
    let outs: Vec<&[f64]> = responses.iter().map(|v| v.as_slice()).collect();
    let segment = (spec.segment_s / step_s).round() as usize;
    if segment < 16 || segment * 4 > commands.len() {
        return Err(StudyError::Argument(format!(
            "identification: segments of {} s need a record of at least four ({} s given)",
            spec.segment_s, spec.duration_s
        )));
    }
    let e = mimo_h1(&ins, &outs, step_s, segment);
    let keep: Vec<usize> = (0..e.frequency.len())
        .filter(|&k| e.frequency[k] >= spec.band_hz.0 && e.frequency[k] <= spec.band_hz.1)
        .collect();
    Ok(Identification {
        frequency_hz: keep.iter().map(|&k| e.frequency[k]).collect(),
        h: keep.iter().map(|&k| e.h[k].clone()).collect(),
        coherence: keep.iter().map(|&k| e.coherence[k].clone()).collect(),
    })
}

impl Identification {
    /// The response at `f_hz`, interpolated linearly between lines; `None` outside the
    /// band.
    pub fn at(&self, f_hz: f64) -> Option<DMatrix<C64>> {
        let f = &self.frequency_hz;
        if f.is_empty() || f_hz < f[0] || f_hz > f[f.len() - 1] {
            return None;
        }
        let i = f.partition_point(|&x| x <= f_hz).clamp(1, f.len() - 1);
        let u = (f_hz - f[i - 1]) / (f[i] - f[i - 1]);
        Some(&self.h[i - 1] * C64::new(1.0 - u, 0.0) + &self.h[i] * C64::new(u, 0.0))
    }

    /// The condition number of the response at `f_hz` (largest over smallest singular
    /// value): how well the targets there determine the four plates' drives.
    pub fn condition(&self, f_hz: f64) -> Option<f64> {
        let sv = self.at(f_hz)?.singular_values();
        let (hi, lo) = sv
            .iter()
            .fold((0.0f64, f64::INFINITY), |(a, b), v| (a.max(*v), b.min(*v)));
        Some(if lo > 0.0 { hi / lo } else { f64::INFINITY })
    }

    /// Its summary, with the channels' names.
    pub fn summary(&self, spec: &IdentificationSpec, names: &[String]) -> IdentificationSummary {
        let per: std::collections::BTreeMap<String, f64> = names
            .iter()
            .enumerate()
            .map(|(i, n)| {
                (
                    n.clone(),
                    self.coherence
                        .iter()
                        .map(|c| c[i])
                        .fold(f64::INFINITY, f64::min),
                )
            })
            .collect();
        IdentificationSummary {
            band_hz: [spec.band_hz.0, spec.band_hz.1],
            amplitude_m: spec.amplitude_m,
            duration_s: spec.duration_s,
            lines: self.frequency_hz.len(),
            coherence_min: per.values().copied().fold(f64::INFINITY, f64::min),
            coherence_min_per_channel: per,
        }
    }
}
