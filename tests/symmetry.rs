//! A mirror-symmetric truck on a mirror-symmetric road neither rolls nor moves sideways:
//! every roll angle and every lateral acceleration of the 3D truck on the thesis bump
//! (both tracks alike) stays below 1e-10 (rad, m/s^2) r.m.s., on both trucks, while the
//! truck pitches and bounces in earnest. Mirrored guides solved one side first (rapier's
//! joint solver with one pass, a seat cushion guided on its seat frame) gave 1.3e-9 rad on
//! the thesis truck and 1.0e-6 rad on the full truck.

mod common;

use truckride::dsp::rms;
use truckride::run::run_scene;
use truckride::scene::{ModelKind, Scene};
use truckride::vehicle::Description;

/// Largest r.m.s. of the roll angles and the lateral accelerations, with its channel, and
/// the cabin's pitch r.m.s.
fn asymmetry(scene: &str, truck: &str) -> ((f64, String), f64) {
    let scene = Scene::load(&common::root().join(scene)).unwrap();
    let description = Description::load(&common::root().join(truck)).unwrap();
    let out = run_scene(&scene, &description, &[ModelKind::Multibody]).unwrap();
    let series = &out.models[0].series;
    let mut worst = (0.0, String::new());
    let mut checked = 0;
    for c in &series.channels {
        if c.name.ends_with("_roll.angle_rad") || c.name.ends_with(".acceleration_y_m_s2") {
            checked += 1;
            let r = rms(&c.values);
            if r >= worst.0 {
                worst = (r, c.name.clone());
            }
        }
    }
    assert!(checked >= 6, "{checked} roll and lateral channels");
    let pitch = rms(series.get("cabin_pitch.angle_rad").unwrap());
    (worst, pitch)
}

#[test]
fn the_thesis_truck_on_the_symmetric_bump_does_not_roll() {
    let ((worst, channel), pitch) = asymmetry("scenes/bump-10kmh.toml", "models/truck.toml");
    assert!(pitch > 1e-3, "the cabin pitches {pitch} rad r.m.s.");
    assert!(worst < 1e-10, "{channel}: {worst:e} r.m.s.");
}

#[test]
fn the_full_truck_on_the_symmetric_bump_does_not_roll() {
    let ((worst, channel), pitch) = asymmetry(
        "scenes/full-truck/bump-10kmh.toml",
        "models/full-truck/truck.toml",
    );
    assert!(pitch > 1e-3, "the cabin pitches {pitch} rad r.m.s.");
    assert!(worst < 1e-10, "{channel}: {worst:e} r.m.s.");
}
