//! ISO 2631-1 evaluation against the analog definitions, closed forms and a second,
//! frequency-domain method.

mod common;

use std::f64::consts::{PI, TAU};

use rustfft::{FftPlanner, num_complex::Complex};
use truckride::comfort::{
    AxisMeter, ComfortBand, Weighting, WeightingFilter, a_w_from_psd, comfort_bands, evaluate,
    seat_transmissibility, vibration_total_value, weighted,
};

/// Check values of ISO 2631-1 at 100 rad/s (the note's |Wk| = 0.7718, |Wd| = 0.1261).
#[test]
fn analog_weightings_have_the_standard_check_values() {
    let f = 100.0 / TAU;
    assert!((Weighting::Wk.magnitude(f) - 0.7718).abs() < 5e-5);
    assert!((Weighting::Wd.magnitude(f) - 0.1261).abs() < 5e-5);
    // Band-limited: |W| tends to 0 far outside the band, to ~1 (Wk at its plateau).
    assert!(Weighting::Wk.magnitude(0.01) < 1e-3);
    assert!(Weighting::Wk.magnitude(1000.0) < 1e-2);
    assert!((Weighting::Wk.magnitude(6.3) - 1.0).abs() < 0.06);
}

/// Every digital weighting follows its analog definition within 0.1 dB from 0.5 to 80 Hz
/// at 500 Hz, 1 kHz and 2 kHz, and at other rates from 500 Hz up (both designs).
#[test]
fn digital_weightings_follow_the_analog_within_0_1_db() {
    for fs in [
        500.0, 1000.0, 2000.0, 750.0, 1500.0, 3999.0, 4000.0, 8192.0, 48000.0,
    ] {
        for w in Weighting::ALL {
            let f = WeightingFilter::new(w, fs).unwrap_or_else(|e| panic!("{e}"));
            let dev = f.deviation_from_analog_db(0.5, 80.0, 2000);
            assert!(dev < 0.1, "{w:?} at {fs} Hz: {dev:.3} dB");
        }
    }
}

#[test]
fn a_rate_that_cannot_honour_80_hz_is_refused_with_the_reason() {
    let e = WeightingFilter::new(Weighting::Wk, 150.0)
        .unwrap_err()
        .to_string();
    assert!(e.contains("150 Hz") && e.contains("Nyquist"), "{e}");
    let e = WeightingFilter::new(Weighting::Wk, 250.0)
        .unwrap_err()
        .to_string();
    assert!(e.contains("250 Hz") && e.contains("dB"), "{e}");
}

fn tone(amplitude: f64, f_hz: f64, fs: f64, seconds: f64) -> Vec<f64> {
    (0..(seconds * fs) as usize)
        .map(|i| amplitude * (TAU * f_hz * i as f64 / fs).sin())
        .collect()
}

/// A pure tone's a_w / a_rms is |W(f)| at its frequency (the record is long enough for
/// the filter's start-up to be negligible).
#[test]
fn pure_tone_weighted_over_unweighted_is_the_weighting() {
    let fs = 1000.0;
    for (w, f) in [
        (Weighting::Wk, 1.0),
        (Weighting::Wk, 5.0),
        (Weighting::Wk, 40.0),
        (Weighting::Wd, 2.0),
        (Weighting::Wf, 0.2),
        (Weighting::Wj, 12.0),
    ] {
        let x = tone(1.0, f, fs, 400.0);
        let r = evaluate(&x, w, fs).unwrap();
        let got = r.a_w_m_s2 / r.a_rms_m_s2;
        let want = w.magnitude(f);
        assert!(
            (got / want - 1.0).abs() < 0.005,
            "{w:?} at {f} Hz: {got:.5} vs |W| {want:.5}"
        );
    }
}

/// VDV of a steady sine: `(int (A sin wt)^4 dt)^1/4 = A (3T/8)^1/4` with A the weighted
/// amplitude.
#[test]
fn vdv_of_a_steady_sine_is_its_closed_form() {
    let (fs, f, a, t) = (1000.0, 4.0, 2.0, 200.0);
    let r = evaluate(&tone(a, f, fs, t), Weighting::Wk, fs).unwrap();
    let aw = a * Weighting::Wk.magnitude(f);
    let want = aw * (3.0 * t / 8.0f64).powf(0.25);
    assert!(
        (r.vdv_m_s1_75 / want - 1.0).abs() < 0.003,
        "{} vs {want}",
        r.vdv_m_s1_75
    );
    // Steady: MTVV equals a_w, no additional method needed.
    assert!((r.mtvv_m_s2 / r.a_w_m_s2 - 1.0).abs() < 0.01);
    assert!(!r.additional_methods_needed);
}

/// MTVV of a 5-s burst in a 120-s quiet record: the running r.m.s. inside the burst, while
/// a_w is diluted by the quiet; the ratio test asks for the additional methods.
#[test]
fn mtvv_of_a_short_burst_in_a_long_quiet_record() {
    let (fs, f, a) = (1000.0, 5.0, 1.0);
    let mut x = vec![0.0; (120.0 * fs) as usize];
    let burst = tone(a, f, fs, 5.0);
    let at = (50.0 * fs) as usize;
    x[at..at + burst.len()].copy_from_slice(&burst);
    let r = evaluate(&x, Weighting::Wk, fs).unwrap();
    let steady = a * Weighting::Wk.magnitude(f) / 2f64.sqrt();
    assert!(
        (r.mtvv_m_s2 / steady - 1.0).abs() < 0.01,
        "MTVV {} vs {steady}",
        r.mtvv_m_s2
    );
    assert!((r.mtvv_exponential_m_s2 / steady - 1.0).abs() < 0.02);
    let diluted = steady * (5.0f64 / 120.0).sqrt();
    assert!(
        (r.a_w_m_s2 / diluted - 1.0).abs() < 0.02,
        "a_w {} vs {diluted}",
        r.a_w_m_s2
    );
    assert!(r.mtvv_ratio > 1.5 && r.additional_methods_needed);
}

/// The weighted signal of a shock, by the streaming digital filter and by weighting its
/// spectrum with the analog H(f) (an independent method): same peak, same crest factor.
#[test]
fn crest_factor_of_a_shock_matches_frequency_domain_weighting() {
    let fs = 1000.0;
    let n = 32_768;
    let mut x = vec![0.0; n];
    // A 40-ms half-sine shock of 20 m/s^2 at 10 s.
    let (start, len) = (10_000, 40);
    for i in 0..len {
        x[start + i] = 20.0 * (PI * i as f64 / len as f64).sin();
    }
    let digital = weighted(&x, Weighting::Wk, fs).unwrap();
    let mut spec: Vec<Complex<f64>> = x.iter().map(|v| Complex::new(*v, 0.0)).collect();
    let mut planner = FftPlanner::new();
    planner.plan_fft_forward(n).process(&mut spec);
    for (k, s) in spec.iter_mut().enumerate() {
        let f = if k <= n / 2 {
            k as f64
        } else {
            k as f64 - n as f64
        } * fs
            / n as f64;
        let h = Weighting::Wk.response(f.abs());
        *s *= if f >= 0.0 { h } else { h.conj() };
    }
    planner.plan_fft_inverse(n).process(&mut spec);
    let analog: Vec<f64> = spec.iter().map(|c| c.re / n as f64).collect();
    let peak = |v: &[f64]| v.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    let rms = |v: &[f64]| (v.iter().map(|x| x * x).sum::<f64>() / v.len() as f64).sqrt();
    assert!(
        (peak(&digital) / peak(&analog) - 1.0).abs() < 0.01,
        "{} vs {}",
        peak(&digital),
        peak(&analog)
    );
    let cf_d = peak(&digital) / rms(&digital);
    let cf_a = peak(&analog) / rms(&analog);
    assert!((cf_d / cf_a - 1.0).abs() < 0.01, "crest {cf_d} vs {cf_a}");
    let r = evaluate(&x, Weighting::Wk, fs).unwrap();
    assert!((r.crest_factor / cf_a - 1.0).abs() < 0.01);
    assert!(
        r.crest_factor > 9.0,
        "a single shock in 32 s has a high crest factor: {}",
        r.crest_factor
    );
}

#[test]
fn comfort_bands_have_the_annex_c_boundaries() {
    use ComfortBand::*;
    let cases: [(f64, &[ComfortBand]); 12] = [
        (0.0, &[NotUncomfortable]),
        (0.3149, &[NotUncomfortable]),
        (0.315, &[ALittleUncomfortable]),
        (0.4999, &[ALittleUncomfortable]),
        (0.5, &[ALittleUncomfortable, FairlyUncomfortable]),
        (0.63, &[FairlyUncomfortable]),
        (0.8, &[FairlyUncomfortable, Uncomfortable]),
        (1.0, &[Uncomfortable]),
        (1.25, &[Uncomfortable, VeryUncomfortable]),
        (1.6, &[VeryUncomfortable]),
        (2.0, &[VeryUncomfortable, ExtremelyUncomfortable]),
        (2.5, &[ExtremelyUncomfortable]),
    ];
    for (a, want) in cases {
        assert_eq!(comfort_bands(a), want, "{a} m/s^2");
    }
}

/// a_w from the PSD of a random signal equals the time-domain a_w.
#[test]
fn a_w_from_psd_agrees_with_the_time_domain() {
    use rand::{RngExt, SeedableRng};
    let fs = 1000.0;
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(5);
    let x: Vec<f64> = (0..600_000).map(|_| rng.random::<f64>() - 0.5).collect();
    let time = evaluate(&x, Weighting::Wk, fs).unwrap().a_w_m_s2;
    let psd = truckride::dsp::welch_psd(&x, 1.0 / fs, 16_384);
    let freq = &psd.frequency;
    let from_psd = a_w_from_psd(freq, &psd.density, Weighting::Wk).unwrap();
    assert!(
        (from_psd / time - 1.0).abs() < 0.02,
        "PSD {from_psd} vs time {time}"
    );
}

#[test]
fn vibration_total_value_and_seat() {
    let av = vibration_total_value(&[(0.3, 1.0), (0.4, 1.0), (1.2, 1.0)]);
    assert!((av - (0.09f64 + 0.16 + 1.44).sqrt()).abs() < 1e-12);
    assert_eq!(seat_transmissibility(0.6, 0.5), 1.2);
}

/// The meter's memory does not grow with the record: what it holds on the heap (the
/// running r.m.s. window of tau = 1 s, 1000 samples at 1 kHz, and the filter's sections)
/// is the same after 2 million samples as before the first. (A test of `size_of_val`
/// could not fail: a struct's size is fixed when it is compiled.)
#[test]
fn meter_memory_is_independent_of_the_record_length() {
    let mut m = AxisMeter::new(Weighting::Wk, 1000.0).unwrap();
    let before = m.heap_bytes();
    let window = 1000 * std::mem::size_of::<f64>();
    assert!(
        before >= window && before < window + 1024,
        "{before} bytes for a 1000-sample window"
    );
    for i in 0..2_000_000 {
        m.push((i as f64 * 0.01).sin());
    }
    assert_eq!(m.heap_bytes(), before);
    assert!(m.result().a_w_m_s2 > 0.0);
}
