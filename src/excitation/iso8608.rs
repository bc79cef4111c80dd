//! ISO 8608 random road profiles: classes A-H by their displacement PSD
//! `Gd(n) = Gd(n0) (n / n0)^-2`, `n0 = 0.1 cycle/m`, generated as a sum of cosines with
//! amplitudes `sqrt(2 Gd(n_i) dn)` and uniform random phases (by an inverse FFT).

use std::f64::consts::TAU;

use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rustfft::{FftPlanner, num_complex::Complex};

use super::road::RandomProfile;

/// Reference spatial frequency n0, cycle/m.
pub const N0_CYCLES_PER_M: f64 = 0.1;

/// An ISO 8608 road class.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RoadClass {
    /// Very good.
    A,
    /// Good.
    B,
    /// Average.
    C,
    /// Poor.
    D,
    /// Very poor.
    E,
    /// F.
    F,
    /// G.
    G,
    /// H.
    H,
}

impl RoadClass {
    /// Parses `A`..`H` (either case).
    pub fn parse(s: &str) -> Option<Self> {
        Some(match s.trim().to_ascii_uppercase().as_str() {
            "A" => RoadClass::A,
            "B" => RoadClass::B,
            "C" => RoadClass::C,
            "D" => RoadClass::D,
            "E" => RoadClass::E,
            "F" => RoadClass::F,
            "G" => RoadClass::G,
            "H" => RoadClass::H,
            _ => return None,
        })
    }
}

/// Geometric mean of the class's `Gd(n0)`, m^3 (= m^2 / (cycle/m)): 16e-6 m^3 for A,
/// four times more for each class after it (ISO 8608 Table 1).
pub fn gd_n0_m3(class: RoadClass) -> f64 {
    16e-6 * 4f64.powi(class as i32)
}

/// The class's displacement PSD at spatial frequency `n` (cycle/m), m^3.
pub fn reference_psd_m3(class: RoadClass, n_cycles_per_m: f64) -> f64 {
    gd_n0_m3(class) * (n_cycles_per_m / N0_CYCLES_PER_M).powi(-2)
}

/// Whether the left and right tracks are one profile or two independent ones.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum TrackCoherence {
    /// Both tracks the same (a parallel-track road, Figure 2.7).
    Identical,
    /// Independent tracks (same class, other phases).
    Independent,
}

/// Generates a random road of `class` at least `length_m` long, sampled every
/// `spacing_m`, with components between `n_min` and `n_max` cycle/m.
pub fn generate(
    class: RoadClass,
    length_m: f64,
    spacing_m: f64,
    n_min: f64,
    n_max: f64,
    tracks: TrackCoherence,
    seed: u64,
) -> RandomProfile {
    // Long enough for the run and for at least four periods of the longest wavelength.
    let needed = length_m.max(4.0 / n_min) / spacing_m;
    let n = (needed.ceil() as usize).next_power_of_two().max(1024);
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let left = track(class, n, spacing_m, n_min, n_max, &mut rng);
    let right = match tracks {
        TrackCoherence::Identical => None,
        TrackCoherence::Independent => Some(track(class, n, spacing_m, n_min, n_max, &mut rng)),
    };
    RandomProfile {
        spacing_m,
        left,
        right,
        fade_in_m: 5.0,
    }
}

fn track(
    class: RoadClass,
    n: usize,
    dx: f64,
    n_min: f64,
    n_max: f64,
    rng: &mut ChaCha8Rng,
) -> Vec<(f64, f64)> {
    let dn = 1.0 / (n as f64 * dx);
    let mut z = vec![Complex::new(0.0, 0.0); n];
    let mut dz = vec![Complex::new(0.0, 0.0); n];
    for k in 1..n / 2 {
        let nk = k as f64 * dn;
        // Draw a phase for every bin so that the stream does not depend on the band.
        let phase = TAU * rng.random::<f64>();
        if nk < n_min || nk > n_max {
            continue;
        }
        let amp = (2.0 * reference_psd_m3(class, nk) * dn).sqrt();
        let c = Complex::from_polar(0.5 * amp, phase);
        z[k] = c;
        z[n - k] = c.conj();
        let d = c * Complex::new(0.0, TAU * nk);
        dz[k] = d;
        dz[n - k] = d.conj();
    }
    let mut planner = FftPlanner::new();
    let ifft = planner.plan_fft_inverse(n);
    ifft.process(&mut z);
    ifft.process(&mut dz);
    z.iter().zip(&dz).map(|(a, b)| (a.re, b.re)).collect()
}
