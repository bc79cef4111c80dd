//! The 6x4 tractor (`models/tractor-6x4/`) on its six-post rig: every one of its scenes
//! through the three models, its modes named, its plates replayed from a six-column CSV
//! and a six-channel RPC III drive file, and drive-file iteration on a target of its own.

mod common;

use std::path::PathBuf;

use truckride::multibody::{MultibodyModel, NonlinearEffects};
use truckride::rig::RigMode;
use truckride::rpc3::DataType;
use truckride::run::run_scene;
use truckride::scene::{ModelKind, Scene};
use truckride::series::{Series, names};
use truckride::study::iteration::{self, IterationSpec, Target};
use truckride::vehicle::{Description, Truck, Variant};

const PLATES: [&str; 6] = [
    "front_left",
    "front_right",
    "drive_1_left",
    "drive_1_right",
    "drive_2_left",
    "drive_2_right",
];

fn description() -> Description {
    Description::load(&common::root().join("models/tractor-6x4/truck.toml")).unwrap()
}

fn truck() -> Truck {
    description().truck(&Variant::default()).unwrap()
}

fn scene(name: &str) -> Scene {
    Scene::load(&common::root().join("scenes/tractor-6x4").join(name)).unwrap()
}

fn seat_a_w(s: &Series) -> f64 {
    let a = s.get(names::SEAT_ACCELERATION).unwrap();
    truckride::comfort::evaluate(a, truckride::comfort::Weighting::Wk, 1.0 / s.step_s())
        .unwrap()
        .a_w_m_s2
}

/// Every scene of the tractor runs through the half truck, the linearised 3D truck and the
/// 3D truck: each has the six plates' channels, the 3D run's energy balance closes within
/// 1 % of what flowed, and the three seats' a_w lie within a factor of two of each other
/// (the lift-off of the light tandem's tyres is the 3D truck's alone).
#[test]
fn every_scene_runs_through_the_three_models() {
    let d = description();
    let scenes = common::scene_files("scenes/tractor-6x4");
    assert_eq!(scenes.len(), 6, "{scenes:?}");
    for path in &scenes {
        let s = Scene::load(path).unwrap();
        let out = run_scene(
            &s,
            &d,
            &[
                ModelKind::Linear,
                ModelKind::Linearised,
                ModelKind::Multibody,
            ],
        )
        .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        for m in &out.models {
            for p in PLATES {
                assert!(
                    m.series.get(&names::plate(p)).is_some(),
                    "{}: {:?} has no plate {p}",
                    path.display(),
                    m.kind
                );
            }
        }
        let three_d = &out.models[2].series;
        let (residual, flow) = common::energy_balance(three_d);
        assert!(
            residual < 0.01 * flow + 1.0,
            "{}: energy balance off by {residual:.2} J of {flow:.1} J",
            path.display()
        );
        let a: Vec<f64> = out.models.iter().map(|m| seat_a_w(&m.series)).collect();
        eprintln!("{}: seat a_w {a:?} m/s^2", path.display());
        let within_two = |a: &[f64]| {
            let lo = a.iter().copied().fold(f64::INFINITY, f64::min);
            let hi = a.iter().copied().fold(0.0, f64::max);
            lo > 0.0 && hi < 2.0 * lo
        };
        if path.ends_with("twist.toml") {
            // Each axle's plates in antiphase: the half truck sees nothing.
            assert!(a[0] < 1e-9 && within_two(&a[1..]), "twist: {a:?}");
        } else if path.ends_with("pothole-drive-2-left.toml") {
            // One plate: the half truck sees half of it, without the roll it makes.
            assert!(a[0] < a[1] && within_two(&a[1..]), "one plate: {a:?}");
        } else {
            assert!(within_two(&a), "{}: {a:?}", path.display());
        }
    }
}

/// The modes a ride engineer looks for on a tandem: both axles hopping together and
/// against each other, and tramping, named so; the cab's and seats' below 2 Hz.
#[test]
fn the_tandems_modes_are_named() {
    let model = MultibodyModel::from_truck(&truck(), NonlinearEffects::default()).unwrap();
    let modes = model.modes().unwrap();
    let named = truckride::report::mode_names::names(&modes);
    for wanted in [
        "tandem axles hop in phase",
        "tandem axles hop in antiphase",
        "front axle hop",
        "frame torsion",
    ] {
        assert!(named.iter().any(|n| n == wanted), "{wanted}: {named:?}");
    }
    assert!(
        named.iter().any(|n| n.starts_with("tandem axles tramp")),
        "{named:?}"
    );
    let hop = named
        .iter()
        .position(|n| n == "tandem axles hop in phase")
        .unwrap();
    let f = modes.modes[hop].undamped_hz;
    // 1100 kg on four 850 kN/m tyres and two 150 kN/m air springs: about 9.4 Hz.
    let hand = (4.0f64 * 850e3 + 2.0 * 150e3).sqrt() / 1100f64.sqrt() / std::f64::consts::TAU;
    assert!((f / hand - 1.0).abs() < 0.1, "{f} Hz against {hand} Hz");
}

fn scratch_scene(dir: &std::path::Path, excitation: &str) -> PathBuf {
    let truck = common::root().join("models/tractor-6x4/truck.toml");
    let text = format!(
        "truck = {truck:?}\nduration_s = 3.0\ntime_step_s = 0.002\noutput_rate_hz = 500.0\nmodels = [\"multibody\"]\n\n{excitation}"
    );
    let p = dir.join("scene.toml");
    std::fs::write(&p, text).unwrap();
    p
}

/// The tractor's plates from the class C run, written as a six-column CSV and as a
/// six-channel RPC III drive file, replay the plates' motion the run had (to the file's
/// precision) through the same truck; a CSV without a plate the truck has is refused
/// with the plates the truck has.
#[test]
fn six_plates_replay_from_csv_and_rpc3() {
    let dir = common::scratch("tractor-6x4-replay");
    let mut s = scene("iso8608-class-c-60kmh.toml");
    s.duration_s = 3.0;
    s.models = vec![ModelKind::Multibody];
    let out = run_scene(&s, &description(), &[ModelKind::Multibody]).unwrap();
    let series = &out.models[0].series;
    let plates = &out.plates;
    assert_eq!(plates.plates.names(), PLATES);
    // The CSV: t and one column per plate.
    let mut csv = format!("t,{}\n", PLATES.join(","));
    for (i, d) in plates.displacement_m.iter().enumerate() {
        let row: Vec<String> = d[..6].iter().map(|v| format!("{v:?}")).collect();
        csv += &format!("{:?},{}\n", i as f64 * plates.step_s, row.join(","));
    }
    std::fs::write(dir.join("road.csv"), &csv).unwrap();
    std::fs::write(
        dir.join("road.drv"),
        truckride::drive::drive_file(plates)
            .to_bytes(DataType::FloatingPoint)
            .unwrap(),
    )
    .unwrap();
    for (file, tolerance) in [("road.csv", 1e-15), ("road.drv", 1e-6)] {
        let path = scratch_scene(
            &dir,
            &format!("[[excitation]]\ntype = \"replay\"\nfile = \"{file}\"\n"),
        );
        let replay = Scene::load(&path).unwrap();
        let again = run_scene(&replay, &description(), &[ModelKind::Multibody]).unwrap();
        let r = &again.models[0].series;
        for p in PLATES {
            let (a, b) = (
                series.get(&names::plate(p)).unwrap(),
                r.get(&names::plate(p)).unwrap(),
            );
            let worst = a
                .iter()
                .zip(b)
                .map(|(x, y)| (x - y).abs())
                .fold(0.0, f64::max);
            assert!(
                worst < tolerance * 0.1 + 1e-12,
                "{file}: plate {p} off by {worst} m"
            );
        }
    }
    // Without the drive_2 plates: refused, with the truck's plates named.
    let four: String = csv
        .lines()
        .map(|l| l.split(',').take(5).collect::<Vec<_>>().join(","))
        .collect::<Vec<_>>()
        .join("\n");
    std::fs::write(dir.join("four.csv"), four).unwrap();
    let path = scratch_scene(
        &dir,
        "[[excitation]]\ntype = \"replay\"\nfile = \"four.csv\"\n",
    );
    let err = run_scene(
        &Scene::load(&path).unwrap(),
        &description(),
        &[ModelKind::Multibody],
    )
    .unwrap_err()
    .to_string();
    assert!(
        err.contains("drive_2_left") && err.contains("four.csv"),
        "{err}"
    );
}

/// Drive-file iteration on the tractor on the servo rig: the targets are what its axles
/// felt on a class B road (each axle's heave and roll: six channels for six plates), the
/// road's drive forgotten; the iteration finds a drive that reproduces them within 5 %.
#[test]
fn drive_iteration_converges_on_a_target_of_its_own() {
    let mut s = scene("iso8608-class-b-60kmh.toml");
    s.duration_s = 20.0;
    s.rig.mode = RigMode::Servo;
    let out = run_scene(&s, &description(), &[ModelKind::Multibody]).unwrap();
    let series = &out.models[0].series;
    let channels: Vec<String> = ["front_axle", "drive_1_axle", "drive_2_axle"]
        .iter()
        .flat_map(|a| {
            [
                format!("{a}.acceleration_m_s2"),
                format!("{a}_roll.acceleration_rad_s2"),
            ]
        })
        .collect();
    let target = Target {
        step_s: series.step_s(),
        channels: channels
            .iter()
            .map(|c| (c.clone(), series.get(c).unwrap().to_vec()))
            .collect(),
    };
    let r = iteration::iterate(&s, &description(), &target, &IterationSpec::default())
        .unwrap()
        .report;
    for it in &r.iterations {
        eprintln!(
            "iteration {}: worst {:.2} %",
            it.iteration,
            100.0 * it.worst()
        );
    }
    assert!(r.converged, "{}", r.stop_reason);
    for (name, e) in &r.iterations.last().unwrap().channels {
        assert!(e.rms_error_ratio < 0.05, "{name}: {}", e.rms_error_ratio);
    }
}
