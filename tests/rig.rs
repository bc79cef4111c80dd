//! The rig: its servo-hydraulic actuators against their analytic model (a quarter car on
//! one plate built here, and the shipped truck), tracking, the velocity limit and the end
//! of stroke enforced, limits reported, and the load cells against the truck's statics.

mod common;

use std::path::Path;

use nalgebra::{Matrix3, Vector3};
use truckride::elements::{Law, Tyre};
use truckride::excitation::{Excitation, TimeSignal};
use truckride::multibody::{
    GuideSpec, Mechanism, MechanismBody, MechanismElement, MultibodyModel, NonlinearEffects,
    Simulation,
};
use truckride::rig::{
    Actuator, ActuatorLimits, LimitQuantity, LimitSource, OnLimit, Rig, RigFile, RigMode,
    ServoActuator,
};
use truckride::run::run_scene;
use truckride::scene::{ModelKind, Scene};
use truckride::series::names;
use truckride::study::rig_frf::{self, RigFrfOptions};
use truckride::vehicle::{BodyRole, ElementRole, Plate, Plates};

const PLATE_KG: f64 = 150.0;

fn rig_file() -> RigFile {
    RigFile::load(&Path::new(env!("CARGO_MANIFEST_DIR")).join("models/rig.toml")).unwrap()
}

/// The shipped rig's servo under plate front_left, with these limits; the other plates
/// ideal.
fn one_servo(limits: ActuatorLimits) -> Rig {
    let file = rig_file();
    let servo = ServoActuator::new(
        file.servo,
        PLATE_KG,
        limits.max_force_n,
        limits.max_velocity_m_s,
        limits.stroke_m(),
    );
    let actuator = |plate: Plate| Actuator {
        plate,
        joint: String::new(),
        moving_mass_kg: PLATE_KG,
        limits,
        servo: (plate == Plate::FRONT_LEFT).then_some(servo),
    };
    Rig {
        mode: RigMode::Servo,
        on_limit: OnLimit::Warn,
        plates: Plates::default(),
        actuators: Plates::default().iter().map(actuator).collect(),
        warnings: Vec::new(),
    }
}

fn shipped_limits() -> ActuatorLimits {
    ActuatorLimits {
        lower_m: -0.125,
        upper_m: 0.125,
        max_velocity_m_s: 2.0,
        max_acceleration_m_s2: 200.0,
        max_force_n: 130_000.0,
    }
}

/// A quarter car: 1000 kg on a 900 kN/m, 2000 N s/m tyre on plate front_left.
fn quarter_car() -> MultibodyModel {
    let mut mass = MechanismBody::free(
        "mass",
        BodyRole::Other,
        1000.0,
        Matrix3::identity() * 10.0,
        Vector3::new(0.0, 0.0, 0.5),
    );
    mass.guide = Some(GuideSpec {
        parent: "world".into(),
        free_translations: vec![Vector3::z()],
        free_rotations: vec![],
    });
    let mechanism = Mechanism {
        plates: Default::default(),
        bodies: vec![
            MechanismBody::fixed("world", BodyRole::Ground, Vector3::zeros()),
            MechanismBody::fixed(
                "plate",
                BodyRole::Plate(Plate::FRONT_LEFT),
                Vector3::zeros(),
            ),
            mass,
        ],
        elements: vec![MechanismElement {
            name: "tyre".into(),
            group: "tyre".into(),
            role: ElementRole::Tyre,
            parent: "plate".into(),
            child: "mass".into(),
            parent_point_m: Vector3::zeros(),
            child_point_m: Vector3::new(0.0, 0.0, 0.5),
            law: Law::new(Tyre {
                stiffness_n_m: [0.0, 0.0, 900_000.0],
                damping_n_s_m: [0.0, 0.0, 2000.0],
                friction_coefficient: 0.8,
            }),
        }],
        gravity_m_s2: 9.81,
    };
    MultibodyModel::new(&mechanism, NonlinearEffects::default()).unwrap()
}

fn sine(amplitude_m: f64, frequency_hz: f64) -> Excitation {
    Excitation::signal(
        TimeSignal::Sine {
            amplitude_m,
            frequency_hz,
            phase_rad: 0.0,
            start_s: 0.0,
            taper_s: 1.0,
        },
        &[Plate::FRONT_LEFT],
    )
}

fn assert_frf_close(frf: &rig_frf::RigFrf, upto_hz: f64, tolerance: f64) -> f64 {
    let mut worst: f64 = 0.0;
    for p in &frf.plates {
        for (k, f) in frf.frequency_hz.iter().enumerate() {
            if *f > upto_hz {
                break;
            }
            let e = (p.magnitude[k] / p.analytic_magnitude[k] - 1.0).abs();
            worst = worst.max(e);
            assert!(
                e < tolerance,
                "plate {} at {f} Hz: measured {} against analytic {}",
                p.plate,
                p.magnitude[k],
                p.analytic_magnitude[k]
            );
        }
    }
    worst
}

#[test]
fn a_servo_under_a_quarter_car_responds_as_its_analytic_model() {
    let model = quarter_car();
    let rig = one_servo(shipped_limits());
    let options = RigFrfOptions {
        plates: std::array::from_fn(|k| k == 0),
        ..RigFrfOptions::default()
    };
    let frf = rig_frf::measure(&model, &rig, 0.001, &options).unwrap();
    let worst = assert_frf_close(&frf, 20.0, 0.02);
    let p = &frf.plates[0];
    // A position servo: near 1 at low frequency, lagging more and more.
    assert!((p.magnitude[0] - 1.0).abs() < 0.02, "{}", p.magnitude[0]);
    let lag = p.phase_lag_at_10_hz_deg.unwrap();
    let lag_model = p.analytic_phase_lag_at_10_hz_deg.unwrap();
    assert!(
        (lag - lag_model).abs() < 2.0,
        "lag {lag} against {lag_model} deg"
    );
    let (bw, bw_model) = (p.bandwidth_hz.unwrap(), p.analytic_bandwidth_hz.unwrap());
    assert!(
        (bw / bw_model - 1.0).abs() < 0.03,
        "bandwidth {bw} against {bw_model} Hz"
    );
    eprintln!(
        "quarter car: worst gain error {:.2} % to 20 Hz; bandwidth {bw:.2} Hz (model {bw_model:.2}); lag at 10 Hz {lag:.1} deg (model {lag_model:.1})",
        100.0 * worst
    );
}

#[test]
fn the_servo_rig_under_the_truck_responds_as_its_analytic_model() {
    let d = common::description();
    let scene = Scene::load(&common::scene_path("iso8608-class-c-60kmh-servo.toml")).unwrap();
    let truck = scene.truck(&d).unwrap();
    let rig = scene.rig(&truck, &d).unwrap();
    let model = MultibodyModel::from_truck(&truck, NonlinearEffects::default()).unwrap();
    let frf = rig_frf::measure(&model, &rig, scene.time_step_s, &RigFrfOptions::default()).unwrap();
    let worst = assert_frf_close(&frf, 20.0, 0.02);
    for p in &frf.plates {
        let (bw, lag) = (p.bandwidth_hz.unwrap(), p.phase_lag_at_10_hz_deg.unwrap());
        assert!((10.0..30.0).contains(&bw), "{}: {bw} Hz", p.plate);
        assert!((20.0..60.0).contains(&lag), "{}: {lag} deg", p.plate);
        eprintln!(
            "truck, plate {}: bandwidth {bw:.2} Hz (model {:.2}), lag at 10 Hz {lag:.1} deg (model {:.1})",
            p.plate,
            p.analytic_bandwidth_hz.unwrap(),
            p.analytic_phase_lag_at_10_hz_deg.unwrap()
        );
    }
    eprintln!("truck: worst gain error {:.2} % to 20 Hz", 100.0 * worst);
}

#[test]
fn a_command_within_the_limits_is_tracked_as_the_model_says() {
    let model = quarter_car();
    let rig = one_servo(shipped_limits());
    let (amp, f) = (0.01, 2.0);
    let run = Simulation::on_rig(&model, &rig, 0.001)
        .unwrap()
        .run(&sine(amp, f), 6.0, 1, 0)
        .unwrap();
    let e = run
        .series
        .get(&names::plate_tracking_error("front_left"))
        .unwrap();
    // After the taper and the transient: the error's amplitude is |1 - H| of the command's.
    let steady = &e[3000..];
    let peak = steady.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let h = rig_frf::analytic(&model, &rig, &[f], std::array::from_fn(|k| k == 0)).unwrap()[0][0];
    let expected = (1.0 - h).norm() * amp;
    assert!(
        (peak / expected - 1.0).abs() < 0.05,
        "error {peak} m against {expected} m"
    );
    // At 2 Hz the rig tracks 1 cm within 1.3 mm.
    assert!(peak < 0.0013, "{peak} m");
    assert!(
        run.rig.limits_exceeded.is_empty(),
        "{:?}",
        run.rig.limits_exceeded
    );
}

#[test]
fn a_command_beyond_the_velocity_limit_saturates_at_it_and_is_reported() {
    let model = quarter_car();
    let rig = one_servo(shipped_limits());
    // 40 mm at 16 Hz asks for 4.0 m/s (twice the valve's flow) and 404 m/s^2.
    let ex = sine(0.04, 16.0);
    let command = truckride::rig::check_command(&rig.plates, &rig.limits(), &ex, 0.0005, 3.0);
    let velocity = command
        .iter()
        .find(|e| e.quantity == LimitQuantity::Velocity && e.plate == "front_left")
        .expect("the command's velocity is reported");
    assert_eq!(velocity.source, LimitSource::Command);
    assert_eq!(velocity.limit, 2.0);
    assert!((velocity.demand.abs() - 0.04 * std::f64::consts::TAU * 16.0).abs() < 0.01);
    let run = Simulation::on_rig(&model, &rig, 0.0005)
        .unwrap()
        .run(&ex, 3.0, 1, 0)
        .unwrap();
    let v = run
        .series
        .get(&names::plate_velocity("front_left"))
        .unwrap();
    let peak = v.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    // The plate reaches the valve's limit and no more (the oil column's give, a few %).
    assert!((1.9..2.1).contains(&peak), "peak plate velocity {peak} m/s");
}

#[test]
fn the_end_of_stroke_is_never_passed() {
    let model = quarter_car();
    let rig = one_servo(shipped_limits());
    // 0.2 m at 1 Hz: 75 mm beyond either end, slowly (1.26 m/s).
    let run = Simulation::on_rig(&model, &rig, 0.0005)
        .unwrap()
        .run(&sine(0.2, 1.0), 4.0, 1, 0)
        .unwrap();
    let x = run.series.get(&names::plate("front_left")).unwrap();
    let (lo, hi) = x
        .iter()
        .fold((0.0f64, 0.0f64), |(a, b), v| (a.min(*v), b.max(*v)));
    assert!(
        hi <= 0.125 + 1e-9 && lo >= -0.125 - 1e-9,
        "plate from {lo} to {hi} m"
    );
    assert!(
        hi > 0.12 && lo < -0.12,
        "it reaches both ends: {lo} to {hi} m"
    );
    let stroke = run
        .rig
        .limits_exceeded
        .iter()
        .any(|e| e.quantity == LimitQuantity::Displacement);
    assert!(
        !stroke,
        "the plate itself stayed in its stroke: {lo} to {hi}: {:?}",
        run.rig.limits_exceeded
    );
}

/// The static load on each plate's load cell equals the wheel load that the truck's
/// masses and their positions give (a moment balance about the rear axle, each axle's
/// load shared equally by its sides of a symmetric truck).
#[test]
fn the_load_cells_weigh_the_truck() {
    let d = common::description();
    let truck = d.truck(&Default::default()).unwrap();
    let (x_front, x_rear) = (2.323, -1.875);
    let (mut front, mut rear) = (0.0, 0.0);
    for b in &truck.bodies {
        if matches!(b.role, BodyRole::Plate(_) | BodyRole::Ground) {
            continue;
        }
        let w = b.mass_kg * truck.gravity_m_s2;
        let share = (b.cg_m.x - x_rear) / (x_front - x_rear);
        front += w * share;
        rear += w * (1.0 - share);
    }
    for mode in ["ideal", "servo"] {
        let text = std::fs::read_to_string(common::scene_path("bump-10kmh.toml"))
            .unwrap()
            .replace("mode = \"ideal\"", &format!("mode = \"{mode}\""))
            .replace("time_step_s = 0.002", "time_step_s = 0.001");
        let scene = Scene::parse(&text, &common::scene_path("bump-10kmh.toml")).unwrap();
        let out = run_scene(&scene, &d, &[ModelKind::Multibody]).unwrap();
        let s = &out.models[0].series;
        for (plate, expected) in [
            ("front_left", front / 2.0),
            ("front_right", front / 2.0),
            ("rear_left", rear / 2.0),
            ("rear_right", rear / 2.0),
        ] {
            let cell = s.get(&names::plate_force(plate)).unwrap()[0];
            assert!(
                (cell / expected - 1.0).abs() < 1e-3,
                "{mode}, {plate}: load cell {cell} N, statics {expected} N"
            );
            let actuator = s.get(&names::plate_actuator_force(plate)).unwrap()[0];
            let plate_weight = 150.0 * truck.gravity_m_s2;
            assert!((actuator - cell - plate_weight).abs() < 1e-6 * actuator);
        }
    }
}

#[test]
fn the_thesis_bump_at_30_kmh_asks_more_than_the_rig_gives() {
    let d = common::description();
    let text = std::fs::read_to_string(common::scene_path("bump-10kmh.toml"))
        .unwrap()
        .replace("speed_kmh = 10.0", "speed_kmh = 30.0");
    let scene = Scene::parse(&text, &common::scene_path("bump-10kmh.toml")).unwrap();
    let out = run_scene(&scene, &d, &[ModelKind::Linear]).unwrap();
    // 5.2 m/s and 548 m/s^2 on every plate.
    for plate in ["front_left", "front_right", "rear_left", "rear_right"] {
        for q in [LimitQuantity::Velocity, LimitQuantity::Acceleration] {
            let e = out
                .command_limits
                .iter()
                .find(|e| e.plate == plate && e.quantity == q)
                .unwrap_or_else(|| panic!("{plate} {q:?} not reported"));
            let expected = match q {
                LimitQuantity::Velocity => 0.05 * std::f64::consts::TAU / 0.5 * 30.0 / 3.6,
                _ => 0.05 * (std::f64::consts::TAU / 0.5 * 30.0 / 3.6).powi(2),
            };
            assert!(
                (e.demand.abs() / expected - 1.0).abs() < 0.02,
                "{plate} {q:?}: {} against {expected}",
                e.demand
            );
        }
    }
    assert!(
        out.warnings
            .iter()
            .any(|w| w.contains("rig: plate front_left's command asks for a velocity"))
    );
    // The same bump at 10 km/h is within the rig's limits.
    let ok = Scene::load(&common::scene_path("bump-10kmh.toml")).unwrap();
    let out = run_scene(&ok, &d, &[ModelKind::Linear]).unwrap();
    assert!(out.command_limits.is_empty(), "{:?}", out.command_limits);
}
