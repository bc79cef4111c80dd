//! The tyre envelope (`tyre_envelope = "disc"`) against geometry computed here, with
//! nothing of the envelope's code: the circle about a step's edge, the road itself under a
//! long gentle bump, a brute-force search of the highest point under the disc over the
//! analytic profile, and parry's own cylinder cast; and its effect on a random road's
//! spectrum.

use std::path::Path;
use std::sync::Arc;

use truckride::dsp::welch_psd;
use truckride::excitation::{
    BuildContext, EnvelopedTrack, Excitation, ExcitationSpec, KMH_TO_M_S, RoadClass, RoadProfile,
    RoadSurface, TrackCoherence, TyreEnvelope, TyreGeometry, generate_random_road,
};

const R: f64 = 0.5;
/// The thesis truck's front tyre: 0.5 m, 0.32 m wide; its contact length is set where
/// it matters.
const TYRE: TyreGeometry = TyreGeometry {
    radius_m: R,
    width_m: 0.32,
    contact_length_m: 0.0,
};

/// The disc's plate input by brute force: the highest `z(x) + sqrt(R^2 - (x - s)^2) - R`
/// over 20 001 points of the analytic profile under the disc.
fn brute_force(profile: &RoadProfile, s: f64) -> f64 {
    (0..=20_000)
        .map(|i| {
            let x = s - R + 2.0 * R * i as f64 / 20_000.0;
            profile.height(x, true).0 + (R * R - (x - s).powi(2)).max(0.0).sqrt() - R
        })
        .fold(f64::NEG_INFINITY, f64::max)
}

fn excitation(toml_text: &str, duration_s: f64, envelope: TyreEnvelope) -> Excitation {
    #[derive(serde::Deserialize)]
    struct F {
        excitation: Vec<ExcitationSpec>,
    }
    let specs = toml::from_str::<F>(toml_text).unwrap().excitation;
    let plates = truckride::vehicle::Plates::default();
    let mut ctx = BuildContext::new(&plates, &[0.0, 4.198], duration_s, Path::new("."));
    ctx.tyres = [TYRE; truckride::vehicle::MAX_PLATES];
    ctx.tyre_envelope = envelope;
    Excitation::build(&specs, ctx).unwrap()
}

#[test]
fn over_a_step_the_centre_follows_the_circle_about_its_edge() {
    // A step of h = 0.1 m (< R) at x = 1 mm: flat, then a wall of one 1 mm cell.
    let h = 0.1;
    let dx = 0.001;
    let heights: Vec<f64> = (0..2001).map(|j| if j <= 1000 { 0.0 } else { h }).collect();
    let surface = RoadSurface::new(-1.0, dx, &heights, TYRE.width_m);
    let edge = dx;
    // The disc first touches the edge when its centre is sqrt(R^2 - (R - h)^2) before it.
    let first = edge - (R * R - (R - h).powi(2)).sqrt();
    for i in 0..=200 {
        let s = -0.45 + 0.45 * i as f64 / 200.0;
        let expected = if s < first {
            R
        } else {
            h + (R * R - (edge - s).powi(2)).sqrt()
        };
        let got = surface.disc(s, R).centre_height_m;
        assert!(
            (got - expected).abs() < 1e-9,
            "s = {s}: {got} m, the arc gives {expected} m"
        );
    }
    // And parry's own shape cast of the cylinder agrees.
    for s in [-0.35, -0.25, -0.1, 0.0, 0.2] {
        let cast = surface.cast_cylinder(s, TYRE).unwrap();
        let disc = surface.disc(s, R).centre_height_m;
        assert!(
            (cast - disc).abs() < 1e-6,
            "s = {s}: cast {cast}, disc {disc}"
        );
    }
}

#[test]
fn over_a_bump_much_longer_than_the_wheel_the_disc_follows_the_road() {
    // 10 mm over 30 m: the slope (1e-3) lifts a disc by R m^2 / 2 < 1e-6 m.
    let toml_text = "[[excitation]]\ntype = \"bump\"\nheight_m = 0.01\nlength_m = 30.0\nspeed_kmh = 36.0\nstart_s = 0.5\n";
    let disc = excitation(toml_text, 12.0, TyreEnvelope::Disc);
    let point = excitation(toml_text, 12.0, TyreEnvelope::Point);
    assert_eq!(disc.tyre_envelope(), "disc");
    assert_eq!(point.tyre_envelope(), "point");
    let mut worst: f64 = 0.0;
    for i in 0..12_000 {
        let t = i as f64 * 1e-3;
        let (d, p) = (disc.plates_at(t), point.plates_at(t));
        for k in 0..4 {
            worst = worst.max((d[k].displacement_m - p[k].displacement_m).abs());
        }
    }
    assert!(worst < 1e-6, "the disc departs from the road by {worst} m");
}

#[test]
fn over_the_thesis_bump_the_disc_is_the_geometry_smoother_and_slower() {
    let bump = RoadProfile::Bump {
        height_m: 0.1,
        length_m: 0.5,
    };
    let track = EnvelopedTrack::rigid(&bump, true, TYRE, -0.6, 1.1, bump.surface_spacing_m());
    let v = 10.0 * KMH_TO_M_S;
    let (mut peak_point, mut peak_disc, mut crest): (f64, f64, f64) = (0.0, 0.0, 0.0);
    let mut rises_at = None;
    for i in 0..=1700 {
        let s = -0.6 + i as f64 * 1e-3;
        let (z, slope) = track.height(s);
        if i % 17 == 0 {
            let expected = brute_force(&bump, s);
            assert!(
                (z - expected).abs() < 2e-5,
                "s = {s}: disc {z} m, geometry {expected} m"
            );
        }
        peak_point = peak_point.max((bump.height(s, true).1 * v).abs());
        peak_disc = peak_disc.max((slope * v).abs());
        crest = crest.max(z);
        if rises_at.is_none() && z > 1e-6 {
            rises_at = Some(s);
        }
    }
    // It reaches the crest (a crest is always touched) but starts about 0.1 m early.
    assert!((crest - 0.1).abs() < 1e-5, "crest {crest}");
    let rises_at = rises_at.unwrap();
    assert!(
        (-0.11..-0.09).contains(&rises_at),
        "rises from {rises_at} m"
    );
    // The plate's peak speed is lower: 1.745 m/s following the road, 1.617 m/s for the
    // disc (7.3 % less).
    assert!((peak_point - 1.745).abs() < 1e-3, "{peak_point}");
    let reduction = 1.0 - peak_disc / peak_point;
    assert!(
        (0.06..0.09).contains(&reduction),
        "peak velocity {peak_disc} m/s against {peak_point} m/s: {:.1} % lower",
        100.0 * reduction
    );
}

#[test]
fn in_the_thesis_pothole_a_wheel_sinks_about_half_the_depth() {
    let pothole = RoadProfile::Bump {
        height_m: -0.1,
        length_m: 0.5,
    };
    let track = EnvelopedTrack::rigid(&pothole, true, TYRE, -0.6, 1.1, pothole.surface_spacing_m());
    let deepest = track
        .samples
        .iter()
        .map(|s| s.0)
        .fold(f64::INFINITY, f64::min);
    let expected = brute_force(&pothole, 0.25);
    assert!(
        (deepest - expected).abs() < 1e-5,
        "{deepest} against {expected}"
    );
    assert!((-0.055..-0.045).contains(&deepest), "sinks {deepest} m");
}

#[test]
fn on_a_random_road_the_rigid_disc_passes_gentle_waves_and_the_tread_filters_short_ones() {
    let profile = RoadProfile::Random(Arc::new(generate_random_road(
        RoadClass::C,
        600.0,
        0.1 / 2.83,
        0.011,
        2.83,
        TrackCoherence::Independent,
        7,
    )));
    let spacing = profile.surface_spacing_m();
    // 29 kN on 900 kN/m deflect the tyre 32 mm: a contact patch of 0.353 m.
    let tyre = TYRE.with_static_load(29_000.0, 900_000.0);
    assert!(
        (tyre.contact_length_m - 0.3530).abs() < 1e-3,
        "{}",
        tyre.contact_length_m
    );
    let rigid = EnvelopedTrack::rigid(&profile, true, tyre, 10.0, 590.0, spacing);
    let tread = EnvelopedTrack::flexible(&profile, true, tyre, 10.0, 590.0, spacing);
    // Parry's cylinder agrees with the disc on this road too.
    let surface = RoadSurface::of_profile(&profile, true, 99.0, 101.0, spacing, 0.32);
    for s in [99.6, 100.0, 100.37] {
        let cast = surface.cast_cylinder(s, TYRE).unwrap();
        let disc = surface.disc(s, R).centre_height_m;
        assert!((cast - disc).abs() < 1e-6, "s = {s}: {cast} against {disc}");
    }
    let ds = 0.02;
    let n = 28_000;
    let sample =
        |f: &dyn Fn(f64) -> f64| -> Vec<f64> { (0..n).map(|i| f(10.0 + i as f64 * ds)).collect() };
    let road = welch_psd(&sample(&|s| profile.height(s, true).0), ds, 4096);
    let band = |x: &[f64], lo: f64, hi: f64| {
        let p = welch_psd(x, ds, 4096);
        let (mut a, mut b) = (0.0, 0.0);
        for (k, f) in road.frequency.iter().enumerate() {
            if (lo..hi).contains(f) {
                a += p.density[k];
                b += road.density[k];
            }
        }
        a / b
    };
    let rigid_x = sample(&|s| rigid.height(s).0);
    let tread_x = sample(&|s| tread.height(s).0);
    // Long waves pass both.
    for (name, x) in [("rigid", &rigid_x), ("tread", &tread_x)] {
        let long = band(x, 0.05, 0.3);
        assert!(
            (long - 1.0).abs() < 0.05,
            "{name}, long waves: ratio {long}"
        );
    }
    // A class C road is nowhere curved more than 1 / R: the rigid disc follows it.
    let short_rigid = band(&rigid_x, 1.5, 2.8);
    assert!(short_rigid > 0.9, "rigid, short waves: ratio {short_rigid}");
    // The tread's average over 0.353 m removes what is near 1 / 0.353 = 2.8 cycle/m.
    let short_tread = band(&tread_x, 1.5, 2.8);
    assert!(short_tread < 0.3, "tread, short waves: ratio {short_tread}");
    // Its first zero: the moving average's sinc at n = 1 / (2a).
    let mid = band(&tread_x, 0.9, 1.1);
    let sinc = |n: f64| {
        let x = std::f64::consts::PI * n * tyre.contact_length_m;
        (x.sin() / x).powi(2)
    };
    assert!(
        (mid - sinc(1.0)).abs() < 0.1,
        "tread near 1 cycle/m: {mid} against sinc^2 {}",
        sinc(1.0)
    );
}
