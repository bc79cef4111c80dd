//! Rig signals in time: a sine with phase (eq. 10 in time), a swept sine, and a periodic
//! multisine (the "periodic random" of rig labs), each with an optional half-cosine taper
//! of the amplitude so that the plates start (and a sweep ends) without a jump.

use std::f64::consts::{PI, TAU};
use std::sync::Arc;

use super::PlateMotion;

/// How a sweep's frequency moves from its start to its end frequency.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SweepLaw {
    /// Frequency linear in time.
    Linear,
    /// Frequency exponential in time (equal time per octave).
    Logarithmic,
}

/// A signal of the rig in time; zero before `start_s`.
#[derive(Debug, Clone, PartialEq)]
pub enum TimeSignal {
    /// `z = A w(t) sin(2 pi f (t - t0) - psi)` for `t >= t0`.
    Sine {
        /// Amplitude, m.
        amplitude_m: f64,
        /// Frequency, Hz.
        frequency_hz: f64,
        /// Phase lag psi, rad.
        phase_rad: f64,
        /// Start t0, s.
        start_s: f64,
        /// Taper at the start, s (0: none).
        taper_s: f64,
    },
    /// A swept sine from `start_hz` to `end_hz` over `sweep_s`, zero after it.
    Sweep {
        /// Amplitude, m.
        amplitude_m: f64,
        /// Frequency at the start, Hz.
        start_hz: f64,
        /// Frequency at the end, Hz.
        end_hz: f64,
        /// Linear or logarithmic.
        law: SweepLaw,
        /// Start, s.
        start_s: f64,
        /// Duration of the sweep, s.
        sweep_s: f64,
        /// Taper at both ends, s.
        taper_s: f64,
    },
    /// A periodic multisine: `sum a sin(2 pi f_k (t - t0) + phi_k)` over lines `f_k` that
    /// are whole multiples of `1 / period`, so that every period after the taper is the
    /// same and its spectrum is exactly on the lines (no leakage in a frequency response
    /// taken over whole periods).
    Multisine {
        /// Components: amplitude (m), frequency (Hz), phase (rad).
        components: Arc<Vec<(f64, f64, f64)>>,
        /// Start t0, s.
        start_s: f64,
        /// Taper at the start, s.
        taper_s: f64,
    },
}

/// The components of a multisine of r.m.s. `rms_m` (m) on every line `k / period_s` from
/// `start_hz` to `end_hz`: equal amplitudes, phases random from `seed`, or Schroeder's
/// (`-pi k (k - 1) / K`, for a low crest factor) without one.
pub fn multisine_components(
    rms_m: f64,
    start_hz: f64,
    end_hz: f64,
    period_s: f64,
    seed: Option<u64>,
) -> Vec<(f64, f64, f64)> {
    use rand::{RngExt, SeedableRng};
    let first = (start_hz * period_s).ceil().max(1.0) as usize;
    let last = (end_hz * period_s).floor() as usize;
    let lines: Vec<usize> = (first..=last).collect();
    let count = lines.len().max(1) as f64;
    let a = rms_m * (2.0 / count).sqrt();
    let mut rng = seed.map(rand_chacha::ChaCha8Rng::seed_from_u64);
    lines
        .iter()
        .enumerate()
        .map(|(i, &k)| {
            let phase = match rng.as_mut() {
                Some(r) => TAU * r.random::<f64>(),
                None => -PI * (i * (i + 1)) as f64 / count,
            };
            (a, k as f64 / period_s, phase)
        })
        .collect()
}

/// Half-cosine taper of length `taper_s` at both ends of `[0, length_s]`, with its
/// derivative.
fn taper(tau: f64, taper_s: f64, length_s: f64) -> (f64, f64) {
    if taper_s <= 0.0 {
        return (1.0, 0.0);
    }
    let ramp = |u: f64| {
        (
            0.5 * (1.0 - (PI * u).cos()),
            0.5 * PI / taper_s * (PI * u).sin(),
        )
    };
    if tau < taper_s {
        ramp(tau / taper_s)
    } else if tau > length_s - taper_s {
        let (w, dw) = ramp((length_s - tau) / taper_s);
        (w, -dw)
    } else {
        (1.0, 0.0)
    }
}

impl TimeSignal {
    /// When the signal starts, s.
    pub fn start_s(&self) -> f64 {
        match self {
            TimeSignal::Sine { start_s, .. }
            | TimeSignal::Sweep { start_s, .. }
            | TimeSignal::Multisine { start_s, .. } => *start_s,
        }
    }

    /// The motion at `t_s`.
    pub fn at(&self, t_s: f64) -> PlateMotion {
        match *self {
            TimeSignal::Sine {
                amplitude_m,
                frequency_hz,
                phase_rad,
                start_s,
                taper_s,
            } => {
                let tau = t_s - start_s;
                if tau < 0.0 {
                    return PlateMotion::default();
                }
                let (w, dw) = taper(tau, taper_s, f64::INFINITY);
                let om = TAU * frequency_hz;
                let arg = om * tau - phase_rad;
                PlateMotion {
                    displacement_m: amplitude_m * w * arg.sin(),
                    velocity_m_s: amplitude_m * (dw * arg.sin() + w * om * arg.cos()),
                }
            }
            TimeSignal::Sweep {
                amplitude_m,
                start_hz,
                end_hz,
                law,
                start_s,
                sweep_s,
                taper_s,
            } => {
                let tau = t_s - start_s;
                if tau < 0.0 || tau > sweep_s {
                    return PlateMotion::default();
                }
                let (phase, freq) = sweep_phase(law, start_hz, end_hz, sweep_s, tau);
                let (w, dw) = taper(tau, taper_s, sweep_s);
                PlateMotion {
                    displacement_m: amplitude_m * w * phase.sin(),
                    velocity_m_s: amplitude_m * (dw * phase.sin() + w * TAU * freq * phase.cos()),
                }
            }
            TimeSignal::Multisine {
                ref components,
                start_s,
                taper_s,
            } => {
                let tau = t_s - start_s;
                if tau < 0.0 {
                    return PlateMotion::default();
                }
                let (w, dw) = taper(tau, taper_s, f64::INFINITY);
                let (mut z, mut v) = (0.0, 0.0);
                for &(a, f, phi) in components.iter() {
                    let arg = TAU * f * tau + phi;
                    z += a * arg.sin();
                    v += a * TAU * f * arg.cos();
                }
                PlateMotion {
                    displacement_m: w * z,
                    velocity_m_s: w * v + dw * z,
                }
            }
        }
    }

    /// Highest frequency of the signal, Hz.
    pub fn max_frequency_hz(&self) -> f64 {
        match *self {
            TimeSignal::Sine { frequency_hz, .. } => frequency_hz,
            TimeSignal::Sweep {
                start_hz, end_hz, ..
            } => start_hz.max(end_hz),
            TimeSignal::Multisine { ref components, .. } => {
                components.iter().map(|c| c.1).fold(0.0, f64::max)
            }
        }
    }
}

/// Phase (rad) and instantaneous frequency (Hz) of a sweep `tau` seconds after its start.
pub fn sweep_phase(law: SweepLaw, f0: f64, f1: f64, length_s: f64, tau: f64) -> (f64, f64) {
    match law {
        SweepLaw::Linear => {
            let rate = (f1 - f0) / length_s;
            (TAU * (f0 * tau + 0.5 * rate * tau * tau), f0 + rate * tau)
        }
        SweepLaw::Logarithmic => {
            let k = (f1 / f0).ln() / length_s;
            if k.abs() < 1e-12 {
                return (TAU * f0 * tau, f0);
            }
            (TAU * f0 * ((k * tau).exp() - 1.0) / k, f0 * (k * tau).exp())
        }
    }
}
