//! A mirror-symmetric truck on a mirror-symmetric road neither rolls nor moves sideways:
//! on the thesis bump (both tracks alike) every roll angle of the 3D truck stays below
//! 1e-8 rad r.m.s. and every lateral acceleration below 1e-5 m/s^2, on both trucks, while
//! the truck pitches and bounces in earnest. 1e-8 rad of roll is below anything a comfort
//! figure sees, and 1e-5 m/s^2 is 5e-5 of the seat's lateral a_w on the twist (0.186
//! m/s^2). Rapier's joint solver solves mirrored guides (the two seats, a cushion on its
//! seat frame) one side first: with one pass the full truck rolled 5.9e-8 rad (lateral
//! 6.0e-5 m/s^2), with two 1.0e-9 rad (2.6e-6 m/s^2), with five to rounding.

mod common;

use truckride::dsp::rms;
use truckride::run::run_scene;
use truckride::scene::{ModelKind, Scene};
use truckride::vehicle::Description;

/// Largest roll r.m.s. (rad) and largest lateral acceleration r.m.s. (m/s^2), each with
/// its channel, and the cabin's pitch r.m.s.
fn asymmetry(scene: &str, truck: &str) -> ((f64, String), (f64, String), f64) {
    let scene = Scene::load(&common::root().join(scene)).unwrap();
    let description = Description::load(&common::root().join(truck)).unwrap();
    let out = run_scene(&scene, &description, &[ModelKind::Multibody]).unwrap();
    let series = &out.models[0].series;
    let (mut roll, mut lateral) = ((0.0, String::new()), (0.0, String::new()));
    let mut checked = 0;
    for c in &series.channels {
        let worst = if c.name.ends_with("_roll.angle_rad") {
            &mut roll
        } else if c.name.ends_with(".acceleration_y_m_s2") {
            &mut lateral
        } else {
            continue;
        };
        checked += 1;
        let r = rms(&c.values);
        if r >= worst.0 {
            *worst = (r, c.name.clone());
        }
    }
    assert!(checked >= 6, "{checked} roll and lateral channels");
    let pitch = rms(series.get("cabin_pitch.angle_rad").unwrap());
    eprintln!(
        "{truck}: roll {} {:e} rad, lateral {} {:e} m/s^2, cabin pitch {pitch:e} rad r.m.s.",
        roll.1, roll.0, lateral.1, lateral.0
    );
    (roll, lateral, pitch)
}

fn assert_symmetric(scene: &str, truck: &str) {
    let ((roll, roll_channel), (lateral, lateral_channel), pitch) = asymmetry(scene, truck);
    assert!(pitch > 1e-3, "the cabin pitches {pitch} rad r.m.s.");
    assert!(roll < 1e-8, "{roll_channel}: {roll:e} rad r.m.s.");
    assert!(
        lateral < 1e-5,
        "{lateral_channel}: {lateral:e} m/s^2 r.m.s."
    );
}

#[test]
fn the_thesis_truck_on_the_symmetric_bump_does_not_roll() {
    assert_symmetric("scenes/bump-10kmh.toml", "models/truck.toml");
}

#[test]
fn the_full_truck_on_the_symmetric_bump_does_not_roll() {
    assert_symmetric(
        "scenes/full-truck/bump-10kmh.toml",
        "models/full-truck/truck.toml",
    );
}
