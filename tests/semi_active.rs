//! The semi-active laws (skyhook, groundhook) on their own and on one mass over a plate:
//! the damper gives the demand where it can (hand values), and the skyhook's
//! transmissibility against Karnopp's analytic curve of the ideal skyhook.

mod common;

use std::f64::consts::TAU;

use nalgebra::Vector3;
use truckride::elements::semi_active::{SemiActiveDamper, SemiActiveParts};
use truckride::elements::{ForceLaw, Groundhook, Law, LawInput, LawOptions, Skyhook, SpringDamper};
use truckride::excitation::{Excitation, TimeSignal};
use truckride::multibody::{MultibodyModel, NonlinearEffects, Simulation};
use truckride::vehicle::{ElementRole, Plate};

const M: f64 = 100.0;
const K: f64 = 10_000.0;

fn parts(c_min: f64, c_max: f64, gain: f64, on_off: bool, force_max_n: f64) -> SemiActiveParts {
    let mut p = SemiActiveParts::blank();
    p.passive = SpringDamper::vertical(K, 0.0);
    p.damper = SemiActiveDamper {
        c_min_n_s_m: c_min,
        c_max_n_s_m: c_max,
        force_max_n,
        on_off: if on_off { 1.0 } else { 0.0 },
    };
    p.gain_n_s_m = gain;
    p.tangent_c_n_s_m = 0.5 * (c_min + c_max);
    p
}

fn input(child_v: f64, parent_v: f64) -> LawInput {
    LawInput {
        rate: Vector3::new(0.0, 0.0, child_v - parent_v),
        child_velocity: Vector3::new(0.0, 0.0, child_v),
        parent_velocity: Vector3::new(0.0, 0.0, parent_v),
        ..LawInput::default()
    }
}

fn force(law: &dyn ForceLaw, x: &LawInput) -> f64 {
    law.evaluate(x, &Vector3::zeros(), &LawOptions::default(), &mut [])
        .force
        .z
}

#[test]
fn the_damper_gives_the_demand_where_it_can() {
    let sky = Skyhook {
        parts: parts(200.0, 3000.0, 2000.0, false, f64::INFINITY),
    };
    // The cab rises at 0.2 m/s, the mount extends at 0.1 m/s: the sky damper asks for
    // -400 N, a damper of 4000 N s/m would give it; clipped to c_max, -300 N.
    assert_eq!(force(&sky, &input(0.2, 0.1)), -300.0);
    // Extending at 0.4 m/s (the chassis falls): c = 2000 * 0.2 / 0.4 = 1000 N s/m.
    assert!((force(&sky, &input(0.2, -0.2)) + 400.0).abs() < 1e-12);
    // The cab rises, the mount compresses: a damper would have to push; c_min.
    assert!((force(&sky, &input(0.2, 0.3)) - 200.0 * 0.1).abs() < 1e-12);
    // On-off: c_max whenever it can, c_min else.
    let on_off = Skyhook {
        parts: parts(200.0, 3000.0, 2000.0, true, f64::INFINITY),
    };
    assert_eq!(force(&on_off, &input(0.2, -0.2)), -3000.0 * 0.4);
    assert!((force(&on_off, &input(0.2, 0.3)) - 20.0).abs() < 1e-12);
    // The force limit.
    let limited = Skyhook {
        parts: parts(200.0, 3000.0, 2000.0, true, 500.0),
    };
    assert_eq!(force(&limited, &input(0.2, -0.2)), -500.0);
    // Groundhook: the chassis falls at 0.2 m/s under a still cab, the mount extends;
    // the ground damper's force on the child is c_ground v_parent = -400 N.
    let ground = Groundhook {
        parts: parts(200.0, 3000.0, 2000.0, false, f64::INFINITY),
    };
    assert!((force(&ground, &input(0.0, -0.2)) + 400.0).abs() < 1e-12);
    // The chassis rises into a still cab (compression): it asks for +400 N, a push a
    // damper in compression gives: c = 2000 N s/m.
    assert!((force(&ground, &input(0.0, 0.2)) - 400.0).abs() < 1e-12);
    // The chassis falls (it asks for a pull) while the cab falls faster and the mount
    // compresses (a damper pushes): c_min.
    assert!((force(&ground, &input(-0.3, -0.2)) - 20.0).abs() < 1e-12);
    // The tangent is the spring and tangent_c.
    let t = sky.tangent(&Vector3::zeros());
    assert_eq!(t.stiffness[(2, 2)], K);
    assert_eq!(t.damping[(2, 2)], 1600.0);
}

/// A mass on a cab mount from a plate below it, without gravity.
fn one_mass(law: Law) -> MultibodyModel {
    let mech = common::one_mass(M, law, ElementRole::CabinMount, 0.0);
    MultibodyModel::new(&mech, NonlinearEffects::default()).unwrap()
}

/// The steady amplitude ratio of the mass to the plate at `hz` (the last two periods of
/// a sine of 1 mm after its transient has died).
fn transmissibility(model: &MultibodyModel, hz: f64) -> f64 {
    let amplitude = 0.001;
    let ex = Excitation::signal(
        TimeSignal::Sine {
            amplitude_m: amplitude,
            frequency_hz: hz,
            phase_rad: 0.0,
            start_s: 0.0,
            taper_s: 1.0,
        },
        &[Plate::FRONT_LEFT],
    );
    let seconds = 12.0 + 4.0 / hz;
    let run = Simulation::new(model, 0.0005)
        .unwrap()
        .run(&ex, seconds, 1, 0)
        .unwrap();
    let x = run.series.get("mass.displacement_m").unwrap();
    let t = &run.series.time_s;
    let from = t.iter().position(|v| *v > seconds - 2.0 / hz).unwrap();
    x[from..].iter().fold(0.0f64, |m, v| m.max(v.abs())) / amplitude
}

/// Karnopp's ideal skyhook on one mass: `|X/Y| = k / |k - m w^2 + i c_sky w|`.
fn karnopp(hz: f64, c_sky: f64) -> f64 {
    let w = TAU * hz;
    K / ((K - M * w * w).powi(2) + (c_sky * w).powi(2)).sqrt()
}

/// A passive damper of `c`: `|X/Y| = |k + i c w| / |k - m w^2 + i c w|`.
fn passive(hz: f64, c: f64) -> f64 {
    let w = TAU * hz;
    (K * K + (c * w).powi(2)).sqrt() / ((K - M * w * w).powi(2) + (c * w).powi(2)).sqrt()
}

/// Skyhook with the damper's whole range (c_min 0, c_max 100 times c_sky) on one mass:
/// at resonance and above it follows Karnopp's ideal skyhook within 5 % (the
/// damper cannot push where the ideal one would, a small share of each period: 2.9 % at
/// resonance, less above), and where the
/// passive damper of the same damping transmits most (resonance, 2 and 3 times it) it
/// transmits less, by more than a third at twice resonance; with the damper limited to
/// c_max = c_sky (a real damper's range), it still beats the passive one above
/// resonance. The model of the test is simulated: this is the law in the 3D truck's
/// integrator, not only its formula.
#[test]
fn skyhook_on_one_mass_follows_karnopps_curve() {
    let fn_hz = (K / M).sqrt() / TAU; // 1.59 Hz
    let c_sky = 2.0 * 0.3 * (K * M).sqrt(); // 30 % of critical
    let wide = Law::new(Skyhook {
        parts: parts(0.0, 100.0 * c_sky, c_sky, false, f64::INFINITY),
    });
    let model = one_mass(wide);
    for ratio in [1.0, 2.0, 3.0] {
        let hz = ratio * fn_hz;
        let measured = transmissibility(&model, hz);
        let ideal = karnopp(hz, c_sky);
        let damper = passive(hz, c_sky);
        eprintln!("{hz:.3} Hz: skyhook {measured:.4}, Karnopp {ideal:.4}, passive {damper:.4}");
        assert!(
            (measured / ideal - 1.0).abs() < 0.05,
            "{hz} Hz: {measured} against Karnopp's {ideal}"
        );
        assert!(
            measured < damper,
            "{hz} Hz: {measured} against passive {damper}"
        );
    }
    let at_twice = transmissibility(&model, 2.0 * fn_hz);
    assert!(at_twice < 0.67 * passive(2.0 * fn_hz, c_sky));
    let real = one_mass(Law::new(Skyhook {
        parts: parts(0.1 * c_sky, c_sky, c_sky, false, f64::INFINITY),
    }));
    for ratio in [2.0, 3.0] {
        let hz = ratio * fn_hz;
        assert!(transmissibility(&real, hz) < passive(hz, c_sky));
    }
}

/// A shipped scene of `scenes/semi-active/` through both models.
fn run_semi_active(name: &str) -> truckride::run::RunOutput {
    use truckride::scene::{ModelKind, Scene};
    let scene = Scene::load(&common::scene_path(&format!("semi-active/{name}"))).unwrap();
    let d = truckride::vehicle::Description::load(&scene.truck_file).unwrap();
    truckride::run::run_scene(&scene, &d, &[ModelKind::Linear, ModelKind::Multibody]).unwrap()
}

/// The 3D truck's seat vertical a_w, m/s^2, from the run's summary.
fn seat_vertical_a_w(out: &truckride::run::RunOutput) -> f64 {
    let s = serde_json::to_value(out.summary()).unwrap();
    s["models"]["multibody"]["seat"]["axes"]["z"]["a_w_m_s2"]
        .as_f64()
        .unwrap()
}

/// The shipped pair on a class C road: skyhook in the rear cab mounts and the seats lowers
/// the seat's vertical a_w by more than 15 % (22 % measured) against the same truck with
/// the passive dampers it replaces, while the half truck, which takes the passive
/// dampings (`tangent_c`), is the same in both, sample for sample.
#[test]
fn skyhook_lowers_the_seats_a_w_on_class_c_and_the_half_truck_stays_passive() {
    let (passive, skyhook) = (
        run_semi_active("class-c-60kmh-passive.toml"),
        run_semi_active("class-c-60kmh-skyhook.toml"),
    );
    let (p, s) = (seat_vertical_a_w(&passive), seat_vertical_a_w(&skyhook));
    assert!(s < 0.85 * p, "seat a_w {s} m/s2 with skyhook, {p} passive");
    let linear = |out: &truckride::run::RunOutput| out.models[0].series.clone();
    assert_eq!(linear(&passive), linear(&skyhook));
}

/// A damper range upside down and an on-off switch that is neither are refused with the
/// element and the line.
#[test]
fn a_bad_semi_active_damper_is_refused_where_it_is() {
    let dir = common::scratch("semi-active-bad");
    common::copy_models(&dir);
    let text = std::fs::read_to_string(common::root().join("models/truck-skyhook.toml")).unwrap();
    for (from, to, says) in [
        (
            "c_min = 300.0",
            "c_min = 9000.0",
            "c_min = 9000 and c_max = 6000 N s/m",
        ),
        (
            "c_sky = 4000.0",
            "c_sky = 4000.0\non_off = 0.5",
            "on_off = 0.5 must be 0",
        ),
    ] {
        let truck = dir.join("truck-skyhook.toml");
        std::fs::write(&truck, text.replacen(from, to, 1)).unwrap();
        let (code, _, err) =
            common::truckride_in(&dir, &["params", "--truck", "truck-skyhook.toml"]);
        assert_eq!(code, 2, "{err}");
        assert!(
            err.contains("truck-skyhook.toml:")
                && err.contains("element 'cabin_mount_rear_left'")
                && err.contains(says),
            "{err}"
        );
    }
}

/// Against the best passive dampers: `optimise` over the seat's and the rear cab mounts'
/// damping (multibody, class C, 60 evaluations) finds a passive optimum about 15 % below
/// the base; skyhook in the same places still has a lower seat a_w (8 % measured).
#[test]
fn skyhook_beats_the_passive_optimum_on_class_c() {
    let (optimum, base) = passive_optimum(
        "class-c-60kmh-passive.toml",
        &["seat.c=200:6000", "cabin_mount_rear.c=300:8000"],
        60,
    );
    assert!(
        optimum < 0.9 * base,
        "passive optimum {optimum}, base {base}"
    );
    let skyhook = cli_seat_a_w("class-c-60kmh-skyhook.toml", &[]);
    assert!(
        skyhook < 0.95 * optimum,
        "skyhook {skyhook}, passive optimum {optimum}"
    );
}

/// `truckride optimise` of a shipped scene of `scenes/semi-active/` over `parameters`
/// (multibody, `evaluations` at most): the optimum's and the base's seat a_w, m/s^2.
fn passive_optimum(scene: &str, parameters: &[&str], evaluations: usize) -> (f64, f64) {
    let scene = format!("scenes/semi-active/{scene}");
    let evaluations = evaluations.to_string();
    let mut args = vec!["optimise", &scene, "--model", "multibody"];
    for p in parameters {
        args.extend(["--param", p]);
    }
    args.extend(["--max-evaluations", &evaluations, "--json"]);
    let (code, out, err) = common::truckride_in(&common::root(), &args);
    assert_eq!(code, 0, "{err}");
    let d: serde_json::Value = serde_json::from_str(&out).unwrap();
    let a_w = |design: &str| d[design]["metrics"]["seat.a_w_m_s2"].as_f64().unwrap();
    (a_w("optimum"), a_w("base"))
}

/// `truckride run` of a shipped scene of `scenes/semi-active/` with `--set` overrides: the
/// 3D truck's seat vertical a_w, m/s^2.
fn cli_seat_a_w(scene: &str, set: &[&str]) -> f64 {
    let scene = format!("scenes/semi-active/{scene}");
    let mut args = vec!["run", &scene, "--json", "--no-rrd"];
    for s in set {
        args.extend(["--set", s]);
    }
    let (code, out, err) = common::truckride_in(&common::root(), &args);
    assert_eq!(code, 0, "{err}");
    let s: serde_json::Value = serde_json::from_str(&out).unwrap();
    s["models"]["multibody"]["seat"]["axes"]["z"]["a_w_m_s2"]
        .as_f64()
        .unwrap()
}

/// The full truck's pair on class C: skyhook in the rear cab modules' and the seats'
/// dampers (elements of their own beside the air springs, which carry the load) lowers the
/// seat's vertical a_w by more than 10 % (17.6 % measured); the half truck, which takes
/// the passive dampers' tangents, is the passive one (to rounding: a module's damping is
/// now two elements' sum), channel by channel within 1e-9 of its r.m.s.
#[test]
fn skyhook_dampers_help_the_full_truck_too() {
    let (passive, skyhook) = (
        run_semi_active("full-truck-class-c-60kmh-passive.toml"),
        run_semi_active("full-truck-class-c-60kmh-skyhook.toml"),
    );
    let (p, s) = (seat_vertical_a_w(&passive), seat_vertical_a_w(&skyhook));
    assert!(s < 0.9 * p, "seat a_w {s} m/s2 with skyhook, {p} passive");
    let (a, b) = (&passive.models[0].series, &skyhook.models[0].series);
    assert_eq!(a.time_s, b.time_s);
    // The rear module's force is its air spring's and its damper's together.
    let module: Vec<f64> = b
        .get("element.cabin_mount_rear.force_n")
        .unwrap()
        .iter()
        .zip(b.get("element.cabin_damper_rear.force_n").unwrap())
        .map(|(spring, damper)| spring + damper)
        .collect();
    for c in &a.channels {
        let other = match c.name.as_str() {
            "element.cabin_mount_rear.force_n" => &module[..],
            name => b.get(name).unwrap(),
        };
        let (diff, rms) = common::largest_difference(&c.values, other);
        assert!(
            diff <= 1e-9 * rms.max(1e-12),
            "{}: {diff} against r.m.s. {rms}",
            c.name
        );
    }
}

/// The full truck on class C against its best passive dampers: `optimise` over the seat
/// dampers' rebound and compression damping and the rear cab modules' damping
/// (multibody, 30 evaluations) finds 0.634 m/s^2 (12 % below the base 0.721); the shipped
/// skyhook is 6 % below that (0.594 measured), and with the seats' gains tuned (c_sky 900,
/// c_min 100 N s/m) 21 % below (0.500), for 24 mm of seat travel (the optimum's: 29 mm).
#[test]
fn skyhook_beats_the_full_trucks_passive_optimum() {
    let (optimum, base) = passive_optimum(
        "full-truck-class-c-60kmh-passive.toml",
        &[
            "seat_damper.c_rebound=300:6000",
            "seat_damper.c_compression=300:6000",
            "cabin_mount_rear.c=300:8000",
        ],
        30,
    );
    assert!(
        optimum < 0.92 * base,
        "passive optimum {optimum}, base {base}"
    );
    let skyhook = |set: &[&str]| cli_seat_a_w("full-truck-class-c-60kmh-skyhook.toml", set);
    let shipped = skyhook(&[]);
    assert!(
        shipped < 0.97 * optimum,
        "skyhook {shipped}, passive optimum {optimum}"
    );
    let tuned = skyhook(&["seat_damper.c_sky=900", "seat_damper.c_min=100"]);
    assert!(
        tuned < 0.85 * optimum,
        "tuned skyhook {tuned}, passive optimum {optimum}"
    );
}
