//! Rig signals in time: a sine with phase (eq. 10 in time) and a swept sine, each with an
//! optional half-cosine taper of the amplitude so that the plates start (and a sweep
//! ends) without a jump.

use std::f64::consts::{PI, TAU};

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
            TimeSignal::Sine { start_s, .. } | TimeSignal::Sweep { start_s, .. } => *start_s,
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
        }
    }

    /// Highest frequency of the signal, Hz.
    pub fn max_frequency_hz(&self) -> f64 {
        match *self {
            TimeSignal::Sine { frequency_hz, .. } => frequency_hz,
            TimeSignal::Sweep {
                start_hz, end_hz, ..
            } => start_hz.max(end_hz),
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
