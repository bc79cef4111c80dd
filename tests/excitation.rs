//! The excitation: road events, rig signals, random roads and replay, checked against
//! their definitions.

mod common;

use std::path::Path;

use truckride::dsp::welch_psd;
use truckride::excitation::{
    BuildContext, Excitation, ExcitationError, ExcitationSpec, KMH_TO_M_S, RoadClass, RoadProfile,
    SweepLaw, TimeSignal, TrackCoherence, reference_psd_m3,
};
use truckride::vehicle::{Plate, Plates};

const WHEELBASE_M: f64 = 4.198;

fn bump(height_m: f64) -> Excitation {
    Excitation::road(
        RoadProfile::Bump {
            height_m,
            length_m: 0.5,
        },
        10.0 * KMH_TO_M_S,
        0.5,
        &[0.0, WHEELBASE_M],
        &truckride::vehicle::Plates::default()
            .iter()
            .collect::<Vec<_>>(),
    )
}

fn specs(toml_text: &str) -> Vec<ExcitationSpec> {
    #[derive(serde::Deserialize)]
    struct F {
        excitation: Vec<ExcitationSpec>,
    }
    toml::from_str::<F>(toml_text)
        .expect("valid spec")
        .excitation
}

fn build(toml_text: &str, duration_s: f64) -> Result<Excitation, ExcitationError> {
    Excitation::build(
        &specs(toml_text),
        BuildContext::new(
            &Plates::default(),
            &[0.0, WHEELBASE_M],
            duration_s,
            Path::new("."),
        ),
    )
}

/// The velocity of every channel is the time derivative of its displacement.
fn assert_velocity_consistent(ex: &Excitation, t_end: f64) {
    let h = 1e-6;
    // From just after t = 0, where a road sine with a phase lag starts with a step.
    let mut t = 0.001;
    while t < t_end {
        let (a, b, m) = (ex.plates_at(t - h), ex.plates_at(t + h), ex.plates_at(t));
        for p in 0..4 {
            let fd = (b[p].displacement_m - a[p].displacement_m) / (2.0 * h);
            let v = m[p].velocity_m_s;
            assert!(
                (fd - v).abs() <= 1e-4 * (1.0 + v.abs()),
                "t = {t}: plate {p}: finite difference {fd}, velocity {v}"
            );
        }
        t += 0.00731;
    }
}

#[test]
fn bump_peak_equals_its_height_and_pothole_its_depth() {
    let ex = bump(0.1);
    let v = 10.0 * KMH_TO_M_S;
    // Mid-bump for the front plates.
    let mid = ex.plates_at(0.5 + 0.25 / v);
    assert!((mid[0].displacement_m - 0.1).abs() < 1e-12);
    assert!(mid[0].velocity_m_s.abs() < 1e-12);
    let samples = ex.sample(&Plates::default(), 1e-4, 30_000);
    let max = samples
        .displacement_m
        .iter()
        .map(|d| d[0])
        .fold(f64::MIN, f64::max);
    assert!(max <= 0.1 + 1e-12 && max > 0.1 - 1e-6);
    let pothole = build(
        "[[excitation]]\ntype = \"pothole\"\ndepth_m = 0.1\nlength_m = 0.5\nspeed_kmh = 10\nstart_s = 0.5",
        5.0,
    )
    .unwrap();
    let min = pothole
        .sample(&Plates::default(), 1e-4, 30_000)
        .displacement_m
        .iter()
        .map(|d| d[2])
        .fold(f64::MAX, f64::min);
    assert!((min + 0.1).abs() < 1e-6, "pothole bottom {min}");
}

#[test]
fn rear_plates_see_the_road_one_wheelbase_later() {
    let v = 10.0 * KMH_TO_M_S;
    let ex = bump(0.1);
    let delay = WHEELBASE_M / v;
    for i in 0..400 {
        let t = 0.45 + i as f64 * 0.001;
        let front = ex.plates_at(t);
        let rear = ex.plates_at(t + delay);
        for (f, r) in [(0, 2), (1, 3)] {
            assert!((front[f].displacement_m - rear[r].displacement_m).abs() < 1e-12);
        }
    }
    // Before the rear plates arrive, they are still.
    assert_eq!(ex.plates_at(0.5 + 0.9 * delay)[2].displacement_m, 0.0);
}

#[test]
fn every_source_gives_consistent_velocity() {
    let text = r#"
[[excitation]]
type = "bump"
height_m = 0.05
length_m = 0.7
speed_kmh = 20
start_s = 0.2
[[excitation]]
type = "cleat"
height_m = 0.03
length_m = 0.4
ramp_m = 0.05
speed_kmh = 15
start_s = 1.0
plates = ["front_left", "rear_left"]
[[excitation]]
type = "road_sine"
amplitude_m = 0.01
wavelength_m = 3.0
phase_deg = 30
speed_kmh = 30
[[excitation]]
type = "sine"
amplitude_m = 0.002
frequency_hz = 3.3
phase_deg = 45
taper_s = 0.3
[[excitation]]
type = "sweep"
amplitude_m = 0.003
start_hz = 0.5
end_hz = 15
law = "logarithmic"
sweep_s = 3.0
[[excitation]]
type = "sweep"
amplitude_m = 0.003
start_hz = 1
end_hz = 8
law = "linear"
start_s = 0.5
sweep_s = 2.0
[[excitation]]
type = "iso8608"
class = "C"
speed_kmh = 60
seed = 7
"#;
    let ex = build(text, 4.0).unwrap();
    assert_velocity_consistent(&ex, 4.0);
}

#[test]
fn cleat_is_flat_topped_with_finite_ramps() {
    let ex = build(
        "[[excitation]]\ntype = \"cleat\"\nheight_m = 0.02\nlength_m = 0.3\nramp_m = 0.05\nspeed_kmh = 10",
        2.0,
    )
    .unwrap();
    let v = 10.0 * KMH_TO_M_S;
    assert!((ex.plates_at(0.15 / v)[0].displacement_m - 0.02).abs() < 1e-15);
    let peak_v = ex
        .sample(&Plates::default(), 1e-5, 20_000)
        .velocity_m_s
        .iter()
        .map(|p| p[0].abs())
        .fold(0.0, f64::max);
    // Half-cosine ramp: the steepest slope is H pi / (2 ramp).
    let bound = 0.02 * std::f64::consts::PI / (2.0 * 0.05) * v;
    assert!(
        peak_v <= bound * (1.0 + 1e-9) && peak_v > 0.99 * bound,
        "{peak_v} vs {bound}"
    );
}

#[test]
fn one_plate_and_twist_drive_only_their_plates() {
    let one = build(
        "[[excitation]]\ntype = \"pothole\"\ndepth_m = 0.05\nlength_m = 0.5\nspeed_kmh = 10\nplates = [\"front_left\"]",
        3.0,
    )
    .unwrap();
    let s = one.sample(&Plates::default(), 1e-3, 3000);
    let moved: Vec<bool> = (0..4)
        .map(|p| s.displacement_m.iter().any(|d| d[p] != 0.0))
        .collect();
    assert_eq!(moved, vec![true, false, false, false]);

    let twist = build(
        r#"
[[excitation]]
type = "sine"
amplitude_m = 0.01
frequency_hz = 1.0
plates = ["front_left", "rear_right"]
[[excitation]]
type = "sine"
amplitude_m = 0.01
frequency_hz = 1.0
phase_deg = 180
plates = ["front_right", "rear_left"]
"#,
        3.0,
    )
    .unwrap();
    let m = twist.plates_at(0.25);
    let fl = Plate::FRONT_LEFT.index();
    assert!((m[fl].displacement_m - 0.01).abs() < 1e-12);
    assert!((m[Plate::REAR_RIGHT.index()].displacement_m - 0.01).abs() < 1e-12);
    assert!((m[Plate::FRONT_RIGHT.index()].displacement_m + 0.01).abs() < 1e-12);
    assert!((m[Plate::REAR_LEFT.index()].displacement_m + 0.01).abs() < 1e-12);
}

/// A sweep runs through as many cycles as its frequency law integrates to:
/// `f0 T (k - 1) / ln k` for a logarithmic sweep (k = f1 / f0), `(f0 + f1) T / 2` for a
/// linear one.
#[test]
fn sweeps_run_through_the_cycles_of_their_frequency_law() {
    let (f0, f1, len): (f64, f64, f64) = (1.0, 16.0, 10.0);
    for (law, cycles) in [
        (
            SweepLaw::Logarithmic,
            f0 * len * (f1 / f0 - 1.0) / (f1 / f0).ln(),
        ),
        (SweepLaw::Linear, 0.5 * (f0 + f1) * len),
    ] {
        let sig = TimeSignal::Sweep {
            amplitude_m: 1.0,
            start_hz: f0,
            end_hz: f1,
            law,
            start_s: 0.0,
            sweep_s: len,
            taper_s: 0.0,
        };
        let dt = 1e-5;
        let mut up = 0;
        let mut prev = sig.at(dt).displacement_m;
        let mut t = dt;
        while t < len {
            t += dt;
            let z = sig.at(t).displacement_m;
            if prev < 0.0 && z >= 0.0 {
                up += 1;
            }
            prev = z;
        }
        // The phase starts at 0 going up; each whole cycle after that adds one crossing.
        assert_eq!(
            up,
            cycles.floor() as usize,
            "{law:?}: {up} crossings, {cycles:.2} cycles"
        );
    }
}

/// An ISO 8608 class C road has the class's PSD: Welch estimate, band-averaged in octave
/// bands across 0.02-2.5 cycle/m, within 1 dB of the target.
#[test]
fn iso8608_class_c_profile_has_the_target_psd() {
    for tracks in [TrackCoherence::Identical, TrackCoherence::Independent] {
        let dx = 0.05;
        let profile = truckride::excitation::generate_random_road(
            RoadClass::C,
            20_000.0,
            dx,
            0.011,
            2.83,
            tracks,
            42,
        );
        for left in [true, false] {
            let z = profile.heights(left);
            let psd = welch_psd(&z, dx, 8192);
            let mut lo = 0.02;
            while lo * 2.0 <= 2.5 {
                let hi = lo * 2.0;
                let (mut got, mut want, mut n) = (0.0, 0.0, 0);
                for (f, g) in psd.frequency.iter().zip(&psd.density) {
                    if *f >= lo && *f < hi {
                        got += g;
                        want += reference_psd_m3(RoadClass::C, *f);
                        n += 1;
                    }
                }
                assert!(n > 3);
                let db = 10.0 * (got / want).log10();
                assert!(
                    db.abs() < 1.0,
                    "{tracks:?} left={left}: band {lo}-{hi} c/m: {db:.2} dB"
                );
                lo = hi;
            }
        }
        if tracks == TrackCoherence::Independent {
            assert_ne!(profile.heights(true), profile.heights(false));
        } else {
            assert_eq!(profile.heights(true), profile.heights(false));
        }
    }
}

#[test]
fn iso8608_roads_are_reproducible_by_seed() {
    let a = truckride::excitation::generate_random_road(
        RoadClass::D,
        500.0,
        0.05,
        0.011,
        2.83,
        TrackCoherence::Independent,
        3,
    );
    let b = truckride::excitation::generate_random_road(
        RoadClass::D,
        500.0,
        0.05,
        0.011,
        2.83,
        TrackCoherence::Independent,
        3,
    );
    let c = truckride::excitation::generate_random_road(
        RoadClass::D,
        500.0,
        0.05,
        0.011,
        2.83,
        TrackCoherence::Independent,
        4,
    );
    assert_eq!(a, b);
    assert_ne!(a.heights(true), c.heights(true));
}

#[test]
fn replay_interpolates_and_refuses_time_that_does_not_increase() {
    let dir = common::scratch("replay");
    let good = dir.join("good.csv");
    std::fs::write(
        &good,
        "t,front_left,front_right,rear_left,rear_right\n0,0,0,0,0\n1,0.01,0.02,0.03,0.04\n2,0,0,0,0\n",
    )
    .unwrap();
    let ex = Excitation::build(
        &specs("[[excitation]]\ntype = \"replay\"\nfile = \"good.csv\""),
        BuildContext::new(&Plates::default(), &[0.0, WHEELBASE_M], 2.0, &dir),
    )
    .unwrap();
    let m = ex.plates_at(0.5);
    assert!((m[3].displacement_m - 0.02).abs() < 1e-15);
    assert!((m[3].velocity_m_s - 0.04).abs() < 1e-15);

    let bad = dir.join("bad.csv");
    std::fs::write(
        &bad,
        "t,front_left,front_right,rear_left,rear_right\n0,0,0,0,0\n1,0,0,0,0\n1,0,0,0,0\n",
    )
    .unwrap();
    let err = Excitation::build(
        &specs("[[excitation]]\ntype = \"replay\"\nfile = \"bad.csv\""),
        BuildContext::new(&Plates::default(), &[0.0, WHEELBASE_M], 2.0, &dir),
    )
    .unwrap_err()
    .to_string();
    assert!(
        err.contains("bad.csv:4") && err.contains("does not increase"),
        "{err}"
    );
}
