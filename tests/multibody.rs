//! The 3D multibody truck against the 7-DOF half truck: equivalence at small amplitude,
//! nonlinearity where it belongs, rest, determinism, step convergence, bad input.

mod common;

use truckride::dsp::{rms, spectrum_ratio};
use truckride::excitation::{Excitation, KMH_TO_M_S, RoadProfile};
use truckride::linear::{FrfOutput, HalfTruck, HalfTruckDof, Quantity, RoadInput};
use truckride::multibody::{MultibodyModel, NonlinearEffects, Simulation};
use truckride::run::{RunOutput, run_scene};
use truckride::scene::{ModelKind, Scene};
use truckride::series::{Series, names};

fn scene(name: &str) -> Scene {
    Scene::load(&common::root().join("scenes").join(name)).unwrap()
}

fn run(scene: &Scene) -> RunOutput {
    let d = common::description();
    run_scene(scene, &d, &[ModelKind::Linear, ModelKind::Multibody]).unwrap()
}

fn series(out: &RunOutput, kind: ModelKind) -> &Series {
    &out.models.iter().find(|m| m.kind == kind).unwrap().series
}

fn seat_rms(out: &RunOutput, kind: ModelKind) -> f64 {
    rms(series(out, kind).get(names::SEAT_ACCELERATION).unwrap())
}

/// Small symmetric bump: the 3D truck's seat r.m.s. is the half truck's within 1 %
/// (scenarios 1 and 12), and the seat histories differ by less than 2 % r.m.s.
#[test]
fn small_symmetric_bump_matches_the_half_truck() {
    for n in [1, 12] {
        let s = scene("bump-small-symmetric.toml").with_cli(None, Some(n), vec![]);
        let out = run(&s);
        let (lin, mb) = (
            seat_rms(&out, ModelKind::Linear),
            seat_rms(&out, ModelKind::Multibody),
        );
        assert!(
            (mb / lin - 1.0).abs() < 0.01,
            "scenario {n}: multibody {mb}, linear {lin}"
        );
        let a = series(&out, ModelKind::Linear)
            .get(names::SEAT_ACCELERATION)
            .unwrap();
        let b = series(&out, ModelKind::Multibody)
            .get(names::SEAT_ACCELERATION)
            .unwrap();
        let diff: Vec<f64> = a.iter().zip(b).map(|(x, y)| x - y).collect();
        let nrms = rms(&diff) / rms(a);
        assert!(
            nrms < 0.02,
            "scenario {n}: normalised r.m.s. difference {nrms:.4}"
        );
    }
}

/// The seat/road FRF of the multibody truck, estimated from a small tapered sweep on all
/// four plates (the ratio of the seat's and the plates' spectra over the whole record),
/// is the analytic 7-DOF FRF within 2 % from 0.5 to 15 Hz; the estimate from the half
/// truck's own time response is checked alongside, so that the estimator is known good.
#[test]
fn sweep_frf_matches_the_analytic_half_truck() {
    let s = scene("sine-sweep-symmetric.toml");
    let out = run(&s);
    let model = HalfTruck::from_truck(&out.truck).unwrap();
    let dt = 1.0 / s.output_rate_hz;
    for kind in [ModelKind::Linear, ModelKind::Multibody] {
        let ser = series(&out, kind);
        let road = ser.get(&names::plate("front_left")).unwrap();
        let seat = ser.get(names::SEAT_DISPLACEMENT).unwrap();
        let (f, h) = spectrum_ratio(road, seat, dt);
        let picked: Vec<(f64, f64)> = f
            .iter()
            .zip(&h)
            .filter(|(f, _)| **f >= 0.5 && **f <= 15.0)
            .map(|(f, h)| (*f, h.norm()))
            .collect();
        let freqs: Vec<f64> = picked.iter().map(|p| p.0).collect();
        let exact = model
            .frequency_response(
                RoadInput::InPhase,
                FrfOutput::Dof(HalfTruckDof::Seat),
                Quantity::Displacement,
                &freqs,
            )
            .unwrap();
        let worst = picked
            .iter()
            .zip(&exact)
            .map(|((f, m), e)| (*f, (m / e.norm() - 1.0).abs()))
            .fold((0.0, 0.0), |a, b| if b.1 > a.1 { b } else { a });
        assert!(
            worst.1 < 0.02,
            "{kind:?}: |H| off by {:.2} % at {:.2} Hz",
            worst.1 * 100.0,
            worst.0
        );
    }
}

/// The linearised 3D truck's seat mode is the 7-DOF seat mode within 1 %, both without
/// the preloads' geometry (which the half truck does not have; with it the cabin's
/// pendulum term lowers the seat mode, by 2.4 % on scenario 12's soft mounts).
#[test]
fn multibody_seat_mode_matches_the_half_truck() {
    for n in [1, 12] {
        let truck = common::truck("table-4.2", Some(n), &[]);
        let half = HalfTruck::from_truck(&truck)
            .unwrap()
            .modes()
            .unwrap()
            .seat_damped_hz()
            .unwrap();
        let effects = NonlinearEffects {
            preload_geometry: false,
            ..NonlinearEffects::default()
        };
        let mb = MultibodyModel::from_truck(&truck, effects).unwrap();
        let hz = mb.seat_mode_damped_hz().unwrap();
        assert!(
            (hz / half - 1.0).abs() < 0.01,
            "scenario {n}: 3D {hz:.4} Hz, 7-DOF {half:.4} Hz"
        );
    }
}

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

fn simulate(
    effects: NonlinearEffects,
    ex: &Excitation,
    duration_s: f64,
    dt: f64,
) -> truckride::multibody::MultibodyRun {
    let truck = common::truck("table-4.2", Some(1), &[]);
    let model = MultibodyModel::from_truck(&truck, effects).unwrap();
    Simulation::new(&model, dt)
        .unwrap()
        .run(ex, duration_s, 1, 0)
        .unwrap()
}

/// The thesis bump (0.1 m) lifts the front tyres as they leave it and the rear ones a
/// wheelbase later, at every speed here; the seat then parts from the half truck's. With
/// every effect off, the 3D truck follows the half truck again: the difference is the
/// nonlinear effects, not the 3D model.
#[test]
fn thesis_bump_lifts_the_tyres_and_the_models_part_only_through_the_effects() {
    let truck = common::truck("table-4.2", Some(1), &[]);
    let wb = truck.wheelbase_m();
    let half = HalfTruck::from_truck(&truck).unwrap();
    for speed in [10.0, 20.0, 40.0] {
        let ex = bump(0.1, speed, wb);
        let run = simulate(NonlinearEffects::default(), &ex, 8.0, 0.002);
        let v = speed * KMH_TO_M_S;
        let front = run.lift_off["tyre_front_left"]
            .first_s
            .expect("the front tyre lifts");
        let rear = run.lift_off["tyre_rear_left"]
            .first_s
            .expect("the rear tyre lifts");
        // The front tyres leave their plates while on or just after the bump, the rear
        // ones a wheelbase later.
        assert!(
            front > 0.5 && front < 0.5 + 0.5 / v + 0.3,
            "{speed} km/h: front lifts at {front}"
        );
        assert!(
            (rear - front - wb / v).abs() < 0.15,
            "{speed} km/h: rear at {rear}, front at {front}"
        );
        assert_eq!(
            run.lift_off["tyre_front_left"],
            run.lift_off["tyre_front_right"]
        );
        if speed == 10.0 {
            let plates = ex.sample(&truck.plates, 0.002, 4001);
            let lin = half
                .simulate(&truckride::run::road_samples(&plates))
                .unwrap();
            let lin_rms = rms(&lin.acceleration(HalfTruckDof::Seat));
            let mb_rms = rms(run.series.get(names::SEAT_ACCELERATION).unwrap());
            assert!(
                mb_rms / lin_rms > 1.1,
                "with the effects: {mb_rms} against {lin_rms}"
            );
            let linear_3d = simulate(NonlinearEffects::none(), &ex, 8.0, 0.002);
            let l3 = rms(linear_3d.series.get(names::SEAT_ACCELERATION).unwrap());
            assert!(
                (l3 / lin_rms - 1.0).abs() < 0.01,
                "without the effects: {l3} against {lin_rms}"
            );
            assert!(linear_3d.lift_off.values().all(|l| !l.lifted));
        }
    }
    // The small bump lifts nothing.
    let small = simulate(
        NonlinearEffects::default(),
        &bump(0.01, 10.0, wb),
        6.0,
        0.002,
    );
    assert!(small.lift_off.values().all(|l| !l.lifted));
}

/// The twist rolls the cabin; the half truck sees no input at all and reports its roll as
/// not modelled.
#[test]
fn twist_rolls_the_cabin() {
    let s = scene("twist.toml");
    let out = run(&s);
    let summary = out.summary();
    let mb = &summary.models["multibody"];
    let lin = &summary.models["linear"];
    let roll = mb.cabin.roll_rms_rad.unwrap();
    assert!(roll > 1e-3, "cabin roll {roll} rad");
    assert!(mb.cabin.pitch_rms_rad.unwrap() < 0.05 * roll);
    assert!(lin.cabin.roll_rms_rad.is_none());
    assert!(lin.seat.rms_m_s2 < 1e-12);
    assert!(mb.seat.rms_m_s2 > 0.01, "the seats sit off the roll axis");
}

/// With no input the truck holds still: the seat drifts less than 0.1 mm in 60 s and the
/// vibration energy does not grow.
#[test]
fn truck_at_rest_holds_still() {
    let run = simulate(
        NonlinearEffects::default(),
        &Excitation::none(),
        60.0,
        0.002,
    );
    let seat = run.series.get(names::SEAT_DISPLACEMENT).unwrap();
    let drift = seat.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    assert!(drift < 1e-4, "seat drift {drift} m");
    for name in [
        "cabin.displacement_m",
        "chassis.displacement_m",
        "cabin_pitch.angle_rad",
        "cabin_roll.angle_rad",
    ] {
        let x = run.series.get(name).unwrap();
        assert!(x.iter().all(|v| v.abs() < 1e-4), "{name} drifts");
    }
    let energy = run.series.get("energy.vibration_j").unwrap();
    let max = energy.iter().fold(0.0f64, |m, v| m.max(*v));
    assert!(max < 1e-3, "vibration energy reached {max} J with no input");
}

/// Two identical runs give identical outputs; halving the step changes the seat r.m.s.
/// of the thesis bump (lift-off, bump stops and all) by less than 0.2 %.
#[test]
fn deterministic_and_converged_in_the_step() {
    let truck = common::truck("table-4.2", Some(1), &[]);
    let ex = bump(0.1, 10.0, truck.wheelbase_m());
    let a = simulate(NonlinearEffects::default(), &ex, 10.0, 0.002);
    let b = simulate(NonlinearEffects::default(), &ex, 10.0, 0.002);
    assert_eq!(a.series, b.series);
    let half_step = {
        let model = MultibodyModel::from_truck(&truck, NonlinearEffects::default()).unwrap();
        Simulation::new(&model, 0.001)
            .unwrap()
            .run(&ex, 10.0, 2, 0)
            .unwrap()
    };
    let (r1, r2) = (
        rms(a.series.get(names::SEAT_ACCELERATION).unwrap()),
        rms(half_step.series.get(names::SEAT_ACCELERATION).unwrap()),
    );
    assert!(
        (r1 / r2 - 1.0).abs() < 0.002,
        "seat r.m.s. {r1} at 2 ms, {r2} at 1 ms"
    );
}

/// The gyroscopic term of the Euler equations (part of `large_rotations`): on the pothole
/// under the front-left plate, the cabin roll r.m.s. with it differs from without it by
/// less than 1 % (it is second order in the rotation rates), but not by zero.
#[test]
fn the_gyroscopic_term_is_small_but_present_on_the_one_plate_pothole() {
    let s = scene("pothole-front-left.toml");
    let truck = common::truck("table-4.2", Some(1), &[]);
    let ex = s.excitation(&truck, s.time_step_s).unwrap();
    let model = MultibodyModel::from_truck(&truck, s.effects).unwrap();
    let roll = |sim: Simulation| {
        let run = sim.run(&ex, s.duration_s, s.steps_per_output(), 0).unwrap();
        rms(run.series.get("cabin_roll.angle_rad").unwrap())
    };
    let with = roll(Simulation::new(&model, s.time_step_s).unwrap());
    let without = roll(
        Simulation::new(&model, s.time_step_s)
            .unwrap()
            .without_gyroscopic_term(),
    );
    let change = (with / without - 1.0).abs();
    assert!(
        change < 0.01 && change > 1e-6,
        "cabin roll r.m.s. {with} with the term, {without} without: {change:e}"
    );
    eprintln!(
        "gyroscopic term: cabin roll r.m.s. {with:.6e} rad with, {without:.6e} without ({:+.3} %)",
        100.0 * (with / without - 1.0)
    );
}

/// The seat's three axes by ISO 2631-1 in the 3D run summary: z is the seat's vertical
/// a_w (the same accelerometer), a symmetric bump gives no lateral seat motion, the twist
/// (diagonal plates) a lateral one that the vibration total value counts; the half truck
/// has no axes (null).
#[test]
fn the_3d_summary_judges_the_seat_on_three_axes() {
    use truckride::scene::{ModelKind, Scene};
    let description = common::description();
    let run = |name: &str| {
        let scene = Scene::load(&common::scene_path(name)).unwrap();
        truckride::run::run_scene(
            &scene,
            &description,
            &[ModelKind::Linear, ModelKind::Multibody],
        )
        .unwrap()
        .summary()
    };
    let bump = run("bump-10kmh.toml");
    let seat = &bump.models["multibody"].seat;
    let axes = seat
        .axes
        .as_ref()
        .expect("the 3D truck has the seat's three axes");
    let z = seat.iso.as_ref().unwrap().a_w_m_s2;
    assert!(common::relative_error(axes.z.a_w_m_s2, z) < 1e-12);
    assert_eq!(
        (axes.x.weighting, axes.y.weighting, axes.z.weighting),
        ("wd", "wd", "wk")
    );
    assert!(
        axes.y.a_w_m_s2 < 1e-3 * z,
        "lateral {} on a symmetric bump",
        axes.y.a_w_m_s2
    );
    assert!(
        axes.x.a_w_m_s2 > 0.05 * z,
        "the cabin's pitch moves the seat fore and aft"
    );
    let a_v = seat.a_v_m_s2.unwrap();
    assert!(a_v > z && a_v < z + axes.x.a_w_m_s2 + axes.y.a_w_m_s2);
    assert!(
        bump.models["linear"].seat.axes.is_none() && bump.models["linear"].seat.a_v_m_s2.is_none()
    );

    let twist = run("twist.toml");
    let t = twist.models["multibody"].seat.axes.as_ref().unwrap();
    assert!(
        t.y.a_w_m_s2 > 0.05 * t.z.a_w_m_s2,
        "the twist rolls the cab: lateral {} against vertical {}",
        t.y.a_w_m_s2,
        t.z.a_w_m_s2
    );
}

/// A snapshot taken mid-bump and restored gives the same continuation, bit for bit, as
/// the run that went on (FMI's get and set FMU state rely on it), after the run has
/// gone on past it; so does another simulation of the same truck it is set into (a
/// co-simulation's second instance); a snapshot of another truck or step is refused.
#[test]
fn a_restored_snapshot_continues_exactly_as_the_run_did() {
    let truck = common::truck("table-4.2", Some(1), &[]);
    let ex = bump(0.1, 10.0, truck.wheelbase_m());
    let model = MultibodyModel::from_truck(&truck, NonlinearEffects::default()).unwrap();
    let dt = 0.002;
    let mut sim = Simulation::new(&model, dt).unwrap();
    let channels = sim.channels();
    let step = |sim: &mut Simulation, n: usize| {
        let t = n as f64 * dt;
        sim.advance(&ex.plates_at(t), &ex.plates_at(t + dt))
            .unwrap();
        let o = sim.observe().unwrap();
        let mut row = Vec::new();
        sim.row(&channels, &o, &mut row);
        row
    };
    // Into the bump (the front tyres meet it at 0.5 s), then a snapshot.
    for n in 0..300 {
        step(&mut sim, n);
    }
    let snapshot = sim.snapshot().unwrap();
    assert_eq!(snapshot.steps(), 300);
    let first: Vec<Vec<f64>> = (300..700).map(|n| step(&mut sim, n)).collect();
    sim.restore(&snapshot).unwrap();
    let again: Vec<Vec<f64>> = (300..700).map(|n| step(&mut sim, n)).collect();
    assert_eq!(first, again);
    // The continuation is not trivial: the seat moved over it.
    let seat = channels
        .names()
        .iter()
        .position(|n| n == truckride::series::names::SEAT_ACCELERATION)
        .unwrap();
    let peak = first.iter().fold(0.0f64, |m, r| m.max(r[seat].abs()));
    assert!(peak > 0.5, "seat peak {peak} m/s2 over the bump");
    // The same truck built again, in a simulation of its own.
    let twin = MultibodyModel::from_truck(&truck, NonlinearEffects::default()).unwrap();
    let mut other = Simulation::new(&twin, dt).unwrap();
    other.restore(&snapshot).unwrap();
    let on_twin: Vec<Vec<f64>> = (300..700).map(|n| step(&mut other, n)).collect();
    assert_eq!(first, on_twin);
    // Another truck (a softer seat), another step.
    let softer = common::truck("table-4.2", Some(1), &["seat.k=50000"]);
    let softer = MultibodyModel::from_truck(&softer, NonlinearEffects::default()).unwrap();
    let err = Simulation::new(&softer, dt)
        .unwrap()
        .restore(&snapshot)
        .unwrap_err()
        .to_string();
    assert!(err.contains("another truck"), "{err}");
    let err = Simulation::new(&model, 0.001)
        .unwrap()
        .restore(&snapshot)
        .unwrap_err()
        .to_string();
    assert!(err.contains("another physics step"), "{err}");
}
