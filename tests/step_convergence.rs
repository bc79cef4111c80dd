//! The default step is converged where a wheel lifts off, lands and slides, and where a
//! stop is met: every seat and cab channel of the 3D truck at the default 2 ms is within
//! 0.1 % (the thesis truck on the thesis bump, both axles over it and its tyres off their
//! plates) and 0.5 % (the full truck on a class C road at 60 km/h, its braked rear tyres
//! lifting off and sliding) r.m.s. of the same run at a step 16 times finer. Before the
//! tyres and stops acted over the step (a wheel that lands within it carries load for that
//! part of it; a sliding tyre's damper works on its carcass, not on its sliding speed), the
//! thesis truck's seat fore-aft was 0.13 % off and the full truck's cab pitch 4.7 %, and no
//! step in reach converged it.

mod common;

use truckride::dsp::rms;
use truckride::run::run_scene;
use truckride::scene::{ModelKind, Scene};
use truckride::series::Series;
use truckride::vehicle::Description;

/// The 3D truck's series on `scene` for its first `duration_s`, at `step_s`.
fn run(scene: &str, duration_s: f64, step_s: f64) -> Series {
    let mut scene = Scene::load(&common::root().join(scene)).unwrap();
    scene.duration_s = duration_s;
    scene.time_step_s = step_s;
    let description = Description::load(&scene.truck_file).unwrap();
    let mut out = run_scene(&scene, &description, &[ModelKind::Multibody]).unwrap();
    out.models.remove(0).series
}

/// The seat and cab channels (accelerations and angles) that move, each with its r.m.s.
/// at the default step relative to the fine step's, less one.
fn differences(coarse: &Series, fine: &Series) -> Vec<(String, f64)> {
    let seat_or_cab = |n: &str| {
        ["seat.", "driver_seat.", "codriver_seat.", "cabin"]
            .iter()
            .any(|p| n.starts_with(p))
            && (n.contains("acceleration") || n.ends_with("angle_rad"))
    };
    let mut out = Vec::new();
    for c in coarse.channels.iter().filter(|c| seat_or_cab(&c.name)) {
        let reference = rms(fine.get(&c.name).unwrap());
        if reference > 1e-8 {
            out.push((c.name.clone(), rms(&c.values) / reference - 1.0));
        }
    }
    out
}

fn assert_within(scene: &str, duration_s: f64, fine_step_s: f64, tolerance: f64, least: usize) {
    let coarse = run(scene, duration_s, 0.002);
    let fine = run(scene, duration_s, fine_step_s);
    assert_eq!(coarse.time_s.len(), fine.time_s.len(), "one output rate");
    let d = differences(&coarse, &fine);
    assert!(d.len() >= least, "{} channels", d.len());
    let worst = d
        .iter()
        .max_by(|a, b| a.1.abs().total_cmp(&b.1.abs()))
        .unwrap();
    assert!(
        worst.1.abs() < tolerance,
        "{scene}: {} is {:+.4} % off at 2 ms",
        worst.0,
        100.0 * worst.1
    );
}

#[test]
fn the_thesis_truck_at_the_default_step_is_within_a_tenth_of_a_percent() {
    assert_within("scenes/bump-10kmh.toml", 4.0, 0.000125, 1e-3, 10);
}

#[test]
fn the_full_truck_at_the_default_step_is_within_half_a_percent_where_its_tyres_slide() {
    assert_within(
        "scenes/full-truck/iso8608-class-c-60kmh.toml",
        5.0,
        0.000125,
        5e-3,
        14,
    );
}
