//! The divergence monitor: no false alarm on any shipped scene through any model, and every
//! real divergence caught with its cause named (a non-finite excitation, a step beyond the
//! stable limit, a bump stop too stiff for the step, an element too stiff or too strongly
//! damped for the step).

mod common;

use truckride::excitation::{Excitation, KMH_TO_M_S, RoadProfile, TimeSignal};
use truckride::multibody::{MultibodyError, MultibodyModel, NonlinearEffects, Simulation};
use truckride::run::run_scene;
use truckride::scene::{ModelKind, Scene};

fn bump(height_m: f64, speed_kmh: f64, wheelbase_m: f64) -> Excitation {
    Excitation::road(
        RoadProfile::Bump {
            height_m,
            length_m: 0.5,
        },
        speed_kmh * KMH_TO_M_S,
        0.5,
        &[0.0, wheelbase_m],
        &truckride::vehicle::Plates::default()
            .iter()
            .collect::<Vec<_>>(),
    )
}

/// Every scene in `scenes/` runs through each of its models, and through both, without a
/// false alarm; in 3D the energy balance (kinetic + gravity + stored = rig work -
/// dissipation) closes within 1 % of the energy that flowed through the truck. The thesis
/// pothole pinned the old monitor, which left gravity and the preloads out of its balance
/// and stopped the run when the truck dropped into the hole.
#[test]
fn every_shipped_scene_runs_through_every_model_without_a_false_alarm() {
    let d = common::description();
    let scenes = common::scene_files("scenes");
    assert!(scenes.len() >= 7, "{scenes:?}");
    for path in &scenes {
        let scene = Scene::load(path).unwrap();
        let out = run_scene(&scene, &d, &[ModelKind::Linear, ModelKind::Multibody])
            .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        let (residual, flow) = common::energy_balance(&out.models[1].series);
        assert!(
            residual < 0.01 * flow + 1.0,
            "{}: energy balance off by {residual:.2} J of {flow:.1} J",
            path.display()
        );
    }
}

/// The thesis pothole, both tracks and one plate, runs, and the truck drops into it (the
/// front axle goes down by more than a centimetre).
#[test]
fn the_thesis_pothole_runs() {
    let d = common::description();
    for name in ["pothole.toml", "pothole-front-left.toml"] {
        let scene = Scene::load(&common::root().join("scenes").join(name)).unwrap();
        let out = run_scene(&scene, &d, &[ModelKind::Multibody]).unwrap();
        let axle = out.models[0]
            .series
            .get("front_axle.displacement_m")
            .unwrap();
        let low = axle.iter().fold(0.0f64, |m, v| m.min(*v));
        assert!(low < -0.01, "{name}: the front axle only went down {low} m");
    }
}

/// An excitation that produces NaN stops the run at once, naming the plate and the time.
#[test]
fn a_non_finite_excitation_is_caught_with_the_plate_named() {
    let truck = common::truck("table-4.2", Some(1), &[]);
    let model = MultibodyModel::from_truck(&truck, NonlinearEffects::default()).unwrap();
    let nan = Excitation::signal(
        TimeSignal::Sine {
            amplitude_m: f64::NAN,
            frequency_hz: 2.0,
            phase_rad: 0.0,
            start_s: 1.0,
            taper_s: 0.0,
        },
        &[truckride::vehicle::Plate::REAR_RIGHT],
    );
    let err = Simulation::new(&model, 0.002)
        .unwrap()
        .run(&nan, 3.0, 1, 0)
        .expect_err("NaN is caught");
    let msg = err.to_string();
    assert!(matches!(err, MultibodyError::BadExcitation { .. }), "{msg}");
    assert!(
        msg.contains("rear_right") && msg.contains("t = 1.00"),
        "{msg}"
    );
}

/// A step beyond the stable limit of the fastest mode is refused before the run, with the
/// limit; so is an element so strongly damped that its real eigenvalue sets the limit.
#[test]
fn a_step_beyond_the_stable_limit_is_refused_with_the_limit() {
    let truck = common::truck("table-4.2", Some(1), &[]);
    let model = MultibodyModel::from_truck(&truck, NonlinearEffects::default()).unwrap();
    let err = Simulation::new(&model, 0.05).expect_err("refused");
    let msg = err.to_string();
    assert!(matches!(err, MultibodyError::StepTooLarge { .. }), "{msg}");
    assert!(
        msg.contains("0.05 s") && msg.contains("time_step_s <="),
        "{msg}"
    );
    // A seat damper of 1e6 N s/m on a 100 kg seat: a real eigenvalue near -1e4 1/s.
    let damped = common::truck("table-4.2", Some(1), &["seat.c=1e6"]);
    let model = MultibodyModel::from_truck(&damped, NonlinearEffects::default()).unwrap();
    let err = Simulation::new(&model, 0.002).expect_err("refused");
    let msg = err.to_string();
    assert!(matches!(err, MultibodyError::StepTooLarge { .. }), "{msg}");
    assert!(msg.contains("element 'seat_"), "{msg}");
}

/// A step that the fastest rate's limit admits but the dampers' extrapolated velocity
/// makes unstable is refused before the run, with the limit (`step_stability.rs`): one
/// mass critically damped (the scheme's narrowest boundary, h omega = 0.28) at h omega =
/// 0.5; at the limit it runs, bounded. The thesis truck at 4 ms (its overdamped chassis
/// pitch, -107 and -40 1/s) is refused naming the chassis; it ran 1.2 s and diverged before.
#[test]
fn a_step_its_dampers_make_unstable_is_refused_with_the_limit() {
    use truckride::elements::{Law, SpringDamper};
    use truckride::vehicle::ElementRole;
    let (m, k) = (100.0_f64, 1e4_f64);
    let omega = (k / m).sqrt();
    let critical = 2.0 * (k * m).sqrt();
    let law = Law::new(SpringDamper::vertical(k, critical));
    let mech = common::one_mass(m, law, ElementRole::SeatSuspension, 0.0);
    let model = MultibodyModel::new(&mech, NonlinearEffects::default()).unwrap();
    let h = 0.5 / omega;
    assert!(
        h < model.stable_step_s,
        "the fastest rate's limit admits it"
    );
    let err = Simulation::new(&model, h).expect_err("refused");
    let msg = err.to_string();
    let MultibodyError::StepUnstable {
        limit_s, radius, ..
    } = err
    else {
        panic!("{msg}");
    };
    assert!(radius > 1.0 && msg.contains("body 'mass'"), "{msg}");
    assert!((limit_s * omega / 0.28 - 1.0).abs() < 0.02, "{msg}");
    let r = Simulation::new(&model, limit_s)
        .unwrap()
        .run(&bump(0.01, 10.0, 1.0), 6.0, 1, 0)
        .unwrap();
    // At the limit the scheme's spurious root sits on the unit circle: bounded, not growing.
    let x = r.series.get("mass.displacement_m").unwrap();
    let peak = |x: &[f64]| x.iter().fold(0.0f64, |a, v| a.max(v.abs()));
    let (all, last) = (peak(x), peak(&x[x.len() * 5 / 6..]));
    assert!(
        all > 1e-3 && last < 0.5 * all,
        "peak {all} m, last second {last} m"
    );

    let truck = common::truck("table-4.2", Some(1), &[]);
    let model = MultibodyModel::from_truck(&truck, NonlinearEffects::default()).unwrap();
    let err = Simulation::new(&model, 0.004).expect_err("refused");
    let msg = err.to_string();
    assert!(matches!(err, MultibodyError::StepUnstable { .. }), "{msg}");
    assert!(
        msg.contains("body 'chassis'") && msg.contains("time_step_s <="),
        "{msg}"
    );
    assert!(Simulation::new(&model, 0.002).is_ok());
}

/// A bump stop whose initial rate is unstable at the step is refused before the run,
/// naming the element; a progressive stop that becomes too stiff only deep in its travel
/// stops the run with the time, the body and the element in its stop.
#[test]
fn a_stop_too_stiff_for_the_step_is_caught_with_the_element_named() {
    let stiff = common::truck("table-4.2", Some(1), &["cabin_mount_rear.stop_k=1e10"]);
    let model = MultibodyModel::from_truck(&stiff, NonlinearEffects::default()).unwrap();
    let err = Simulation::new(&model, 0.002).expect_err("refused");
    let msg = err.to_string();
    assert!(matches!(err, MultibodyError::StopTooStiff { .. }), "{msg}");
    assert!(msg.contains("cabin_mount_rear_left"), "{msg}");

    // Stable at its initial rate (dt omega = 0.8), but a hundred times as progressive as
    // the shipped stops: 0.2 mm into its travel its rate is five times the initial one.
    // (Ten times as progressive, 1 mm, now runs: the stop is met within a step as the
    // step's mean force, `ProgressiveStop::force_over_step_n`.)
    let stiff = common::truck(
        "table-4.2",
        Some(1),
        &[
            "cabin_mount_front.stop_k=1e8",
            "cabin_mount_rear.stop_k=1e8",
            "cabin_mount_front.stop_progression_m=0.0001",
            "cabin_mount_rear.stop_progression_m=0.0001",
        ],
    );
    let model = MultibodyModel::from_truck(&stiff, NonlinearEffects::default()).unwrap();
    let err = Simulation::new(&model, 0.002)
        .unwrap()
        .run(&bump(0.1, 10.0, stiff.wheelbase_m()), 8.0, 1, 0)
        .expect_err("diverges");
    let msg = err.to_string();
    assert!(matches!(err, MultibodyError::Diverged { .. }), "{msg}");
    assert!(
        msg.contains("diverged at t =")
            && msg.contains("body '")
            && msg.contains("into its bump stop"),
        "{msg}"
    );
    // The same initial rate with the shipped progression runs.
    let ok = common::truck(
        "table-4.2",
        Some(1),
        &[
            "cabin_mount_front.stop_k=1e8",
            "cabin_mount_rear.stop_k=1e8",
        ],
    );
    let model = MultibodyModel::from_truck(&ok, NonlinearEffects::default()).unwrap();
    Simulation::new(&model, 0.002)
        .unwrap()
        .run(&bump(0.1, 10.0, ok.wheelbase_m()), 8.0, 1, 0)
        .expect("a stiff but stable stop runs");
}
