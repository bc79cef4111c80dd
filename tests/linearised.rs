//! The linearised 3D truck is the simulated one: at small amplitude, with every effect
//! that is linear at the equilibrium on (the preloads' geometry included), its seat FRF
//! matches the FRF estimated from a simulated sweep within 2 % to 15 Hz, its resonances
//! are at the sweep's peaks within 1 %, its exact time response follows the simulation;
//! the energy balance closes over a bump and a twist; the decomposition of the models'
//! difference adds up.

mod common;

use truckride::dsp::{rms, spectrum_ratio};
use truckride::excitation::{Excitation, SweepLaw, TimeSignal};
use truckride::multibody::{FrfInput, MultibodyModel, NonlinearEffects, Quantity, Simulation};
use truckride::run::run_scene;
use truckride::scene::{ModelKind, Scene};
use truckride::series::names;
use truckride::vehicle::{MAX_PLATES, Plate, Plates};

fn scene(name: &str) -> Scene {
    Scene::load(&common::root().join("scenes").join(name)).unwrap()
}

/// Every effect on; at 2 mm none of the nonlinear ones acts.
fn model() -> (truckride::vehicle::Truck, MultibodyModel) {
    let truck = common::truck("table-4.2", Some(1), &[]);
    let model = MultibodyModel::from_truck(&truck, NonlinearEffects::default()).unwrap();
    (truck, model)
}

fn sweep(plates: Vec<Plate>) -> Excitation {
    Excitation::signal(
        TimeSignal::Sweep {
            amplitude_m: 0.002,
            start_hz: 0.3,
            end_hz: 20.0,
            law: SweepLaw::Logarithmic,
            start_s: 1.0,
            sweep_s: 60.0,
            taper_s: 2.0,
        },
        &plates,
    )
}

/// The simulated FRF of a channel to the plate motion of `reference`, from a sweep.
fn simulated_frf(
    model: &MultibodyModel,
    ex: &Excitation,
    reference: &str,
    output: &str,
) -> (Vec<f64>, Vec<f64>) {
    let run = Simulation::new(model, 0.002)
        .unwrap()
        .run(ex, 62.0, 1, 0)
        .unwrap();
    let road = run.series.get(reference).unwrap();
    let out = run.series.get(output).unwrap();
    let (f, h) = spectrum_ratio(road, out, 0.002);
    (f, h.iter().map(|z| z.norm()).collect())
}

/// Local maxima of |H| over `(lo, hi)` Hz that stand out of their neighbourhood (5 % above
/// the lowest value within a factor 1.3 of frequency either side).
fn peaks(f: &[f64], h: &[f64], lo: f64, hi: f64) -> Vec<f64> {
    let mut out = Vec::new();
    for i in 1..f.len() - 1 {
        if f[i] < lo || f[i] > hi || !(h[i] >= h[i - 1] && h[i] >= h[i + 1]) {
            continue;
        }
        let around: Vec<f64> = (0..f.len())
            .filter(|&j| f[j] > f[i] / 1.3 && f[j] < f[i] * 1.3)
            .map(|j| h[j])
            .collect();
        let max = around.iter().fold(0.0f64, |m, v| m.max(*v));
        let min = around.iter().fold(f64::INFINITY, |m, v| m.min(*v));
        if h[i] >= max && h[i] > 1.05 * min {
            out.push(f[i]);
        }
    }
    out
}

/// The linearised truck's seat FRF (preload geometry included) against the FRF estimated
/// from the simulated 2 mm sweep on all four plates: within 2 % from 0.5 to 15 Hz.
#[test]
fn the_linearised_seat_frf_is_the_simulated_one() {
    let (_, model) = model();
    let ex = sweep(Plates::default().iter().collect());
    let (f, h) = simulated_frf(
        &model,
        &ex,
        &names::plate("front_left"),
        names::SEAT_DISPLACEMENT,
    );
    let picked: Vec<(f64, f64)> = f
        .iter()
        .zip(&h)
        .filter(|(f, _)| **f >= 0.5 && **f <= 15.0)
        .map(|(f, h)| (*f, *h))
        .collect();
    let freqs: Vec<f64> = picked.iter().map(|p| p.0).collect();
    let lin = model
        .frequency_response(
            FrfInput::in_phase([true; MAX_PLATES]),
            names::SEAT_DISPLACEMENT,
            Quantity::Displacement,
            &freqs,
        )
        .unwrap();
    let worst = picked
        .iter()
        .zip(&lin)
        .map(|((f, m), l)| (*f, (m / l.norm() - 1.0).abs()))
        .fold((0.0, 0.0), |a, b| if b.1 > a.1 { b } else { a });
    assert!(
        worst.1 < 0.02,
        "|H| off by {:.2} % at {:.2} Hz",
        worst.1 * 100.0,
        worst.0
    );
}

/// The resonances of the linearised truck are at the peaks of simulated sweeps within
/// 1 %: of the seat and the front axle under the symmetric sweep, and of the cabin's roll
/// under a sweep of one side's plates. Each peak is near one of its named modes.
#[test]
fn the_linearised_resonances_are_at_the_simulated_peaks() {
    let (_, model) = model();
    let modes = model.modes().unwrap();
    let all: Vec<Plate> = Plates::default().iter().collect();
    let both = [true; MAX_PLATES];
    let cases = [
        (all.clone(), both, names::SEAT_DISPLACEMENT),
        (all, both, names::FRONT_AXLE_DISPLACEMENT),
        (
            vec![Plate::FRONT_LEFT, Plate::REAR_LEFT],
            std::array::from_fn(|k| k == 0 || k == 2),
            "cabin_roll.angle_rad",
        ),
    ];
    let mut checked = 0;
    for (plates, mask, output) in cases {
        let ex = sweep(plates);
        let (f, h) = simulated_frf(&model, &ex, &names::plate("front_left"), output);
        let band: Vec<usize> = (0..f.len())
            .filter(|&i| f[i] > 0.4 && f[i] < 16.0)
            .collect();
        let fb: Vec<f64> = band.iter().map(|&i| f[i]).collect();
        let hb: Vec<f64> = band.iter().map(|&i| h[i]).collect();
        let lin: Vec<f64> = model
            .frequency_response(
                FrfInput::in_phase(mask),
                output,
                Quantity::Displacement,
                &fb,
            )
            .unwrap()
            .iter()
            .map(|z| z.norm())
            .collect();
        let sim_peaks = peaks(&fb, &hb, 0.5, 15.0);
        let lin_peaks = peaks(&fb, &lin, 0.5, 15.0);
        assert!(!sim_peaks.is_empty(), "{output}: no peak");
        for p in &sim_peaks {
            let nearest = lin_peaks
                .iter()
                .copied()
                .min_by(|a, b| (a / p - 1.0).abs().total_cmp(&(b / p - 1.0).abs()))
                .unwrap_or(f64::NAN);
            assert!(
                (nearest / p - 1.0).abs() < 0.01,
                "{output}: simulated peak at {p:.3} Hz, linearised at {nearest:.3} Hz"
            );
            let mode = modes
                .modes
                .iter()
                .filter(|m| !m.overdamped)
                .min_by(|a, b| {
                    (a.damped_hz / p - 1.0)
                        .abs()
                        .total_cmp(&(b.damped_hz / p - 1.0).abs())
                })
                .unwrap();
            assert!(
                (mode.damped_hz / p - 1.0).abs() < 0.15,
                "{output}: peak at {p:.3} Hz, nearest mode at {:.3} Hz",
                mode.damped_hz
            );
            checked += 1;
        }
    }
    assert!(checked >= 4, "{checked} peaks");
}

/// The linearised truck's exact time response follows the simulation on the small bump
/// with the preloads' geometry on: seat r.m.s. within 0.5 %, histories within 2 % r.m.s.
#[test]
fn the_linearised_time_response_follows_the_simulation() {
    let mut s = scene("bump-small-symmetric.toml");
    s.effects = NonlinearEffects::default();
    let d = common::description();
    let out = run_scene(&s, &d, &[ModelKind::Linearised, ModelKind::Multibody]).unwrap();
    let seat = |k: usize| out.models[k].series.get(names::SEAT_ACCELERATION).unwrap();
    let (a, b) = (seat(0), seat(1));
    assert!(
        (rms(a) / rms(b) - 1.0).abs() < 0.005,
        "{} against {}",
        rms(a),
        rms(b)
    );
    let diff: Vec<f64> = a.iter().zip(b).map(|(x, y)| x - y).collect();
    assert!(rms(&diff) / rms(b) < 0.02, "{}", rms(&diff) / rms(b));
    // The same channels, but for what is not linear (contact, energy) and the rig's own
    // (what the plates and actuators did: the linearised truck is driven by the plates).
    let lin = &out.models[0].series;
    for c in &out.models[1].series.channels {
        let rig = c.name.starts_with("plate.") && !c.name.ends_with(".displacement_m");
        let linear = !(c.name.ends_with(".contact") || c.name.starts_with("energy.") || rig);
        assert_eq!(lin.get(&c.name).is_some(), linear, "{}", c.name);
    }
}

/// Energy balance under input: the work done by the plates equals the energy the dampers
/// dissipated plus the change of stored energy (springs, gravity, kinetic), within 1 %,
/// over the thesis bump (with lift-off and stops) and the twist.
#[test]
fn the_energy_balance_closes_over_a_bump_and_a_twist() {
    let d = common::description();
    for name in ["bump-10kmh.toml", "twist.toml"] {
        let out = run_scene(&scene(name), &d, &[ModelKind::Multibody]).unwrap();
        let s = &out.models[0].series;
        let last = |n: &str| *s.get(n).unwrap().last().unwrap();
        let work = last("energy.input_j");
        let residual = s
            .get("energy.residual_j")
            .unwrap()
            .iter()
            .fold(0.0f64, |m, v| m.max(v.abs()));
        assert!(work > 10.0, "{name}: {work} J of work");
        assert!(
            residual < 0.01 * work,
            "{name}: work {work:.1} J, dissipated {:.1} J, off by {residual:.2} J",
            last("energy.dissipated_j")
        );
    }
}

/// The decomposition's parts are what the models give when each is run on its own (the half
/// truck and the linearised truck on the point input, the 3D truck with and without each
/// effect), and on the small symmetric bump the structure, each effect and their
/// interaction are all below 1 %.
#[test]
fn the_decomposition_is_the_models_run_alone_and_is_small_on_the_small_bump() {
    let d = common::description();
    let seat = |s: &Scene, kind: ModelKind| {
        run_scene(s, &d, &[kind]).unwrap().summary().models[kind.as_str()]
            .seat
            .rms_m_s2
    };
    for name in ["bump-small-symmetric.toml", "bump-10kmh.toml"] {
        let sc = scene(name);
        let e = truckride::study::explain::explain(&sc, &d).unwrap();
        let point = sc.with_point_contact();
        let l7 = seat(&point, ModelKind::Linear);
        let l3 = seat(&point, ModelKind::Linearised);
        let n = seat(&sc, ModelKind::Multibody);
        let close = |a: f64, b: f64| (a - b).abs() <= 1e-9 * b.abs().max(1e-12);
        assert!(
            close(e.total_percent, 100.0 * (n - l7) / l7),
            "{name}: {e:?}"
        );
        assert!(
            close(e.structure_percent, 100.0 * (l3 - l7) / l7),
            "{name}: {e:?}"
        );
        // The shipped truck's laws are linear, so the effects are the three geometric
        // and contact ones.
        assert_eq!(e.effects.len(), 3, "{name}: {e:?}");
        for effect in ["large_rotations", "tyre_lift_off", "bump_stops"] {
            let mut off = sc.clone();
            off.effects = sc.effects.without(effect);
            let n_e = seat(&off, ModelKind::Multibody);
            let got = e.effects[&format!("{effect}_percent")];
            assert!(
                close(got, 100.0 * (n - n_e) / l7),
                "{name} {effect}: {got} {e:?}"
            );
        }
        if name == "bump-small-symmetric.toml" {
            assert!(e.structure_percent.abs() < 1.0, "{e:?}");
            assert!(e.interaction_percent.abs() < 1.0, "{e:?}");
            for (n, v) in &e.effects {
                assert!(v.abs() < 1.0, "{n}: {v}");
            }
        } else {
            // The thesis bump: the tyres leave their plates and the mounts reach their
            // stops; the total is far from small.
            assert!(e.total_percent > 10.0, "{e:?}");
        }
    }
}

/// With the preloads' geometry off the simulation applies each preload as a constant force
/// at the CG with a constant moment, so the linearised truck has no geometric stiffness
/// from it: a free body on four corner springs under its weight, its link frame 0.4 m below
/// its CG (as the seats' are), has the hand modes `4 k / m`, `4 k a^2 / I_yy` and
/// `4 k b^2 / I_xx`. The preloads' deflection had been measured from the link origin's
/// exact motion about the CG, a negative stiffness of `m g` times 0.4 m in pitch and roll:
/// on the thesis truck its seats' 785 N m/rad on the cab, whose pitch mode was 0.13 % low
/// beside MuJoCo's linearisation of the same truck (`benches/mujoco_peer.py`).
#[test]
fn without_the_preloads_geometry_a_body_on_its_springs_has_no_pendulum_stiffness() {
    use nalgebra::{Matrix3, Vector3};
    use std::f64::consts::TAU;
    use truckride::elements::{Law, SpringDamper};
    use truckride::multibody::{Mechanism, MechanismBody, MechanismElement};
    use truckride::vehicle::{BodyRole, ElementRole};
    let (m, k, a, b) = (200.0, 5.0e4, 0.6, 0.4);
    let (ixx, iyy) = (30.0, 50.0);
    let cg = Vector3::new(0.0, 0.0, 1.0);
    let mut body = MechanismBody::free(
        "mass",
        BodyRole::Other,
        m,
        Matrix3::from_diagonal(&Vector3::new(ixx, iyy, 60.0)),
        cg,
    );
    body.origin_m = cg - Vector3::new(0.0, 0.0, 0.4);
    let mut spring = SpringDamper::vertical(k, 0.0);
    spring.stiffness_n_m = [k, k, k];
    let elements = [(a, b), (a, -b), (-a, b), (-a, -b)]
        .iter()
        .enumerate()
        .map(|(i, &(x, y))| MechanismElement {
            name: format!("spring_{i}"),
            group: "spring".into(),
            role: ElementRole::SeatSuspension,
            parent: "plate".into(),
            child: "mass".into(),
            parent_point_m: Vector3::new(x, y, 0.5),
            child_point_m: Vector3::new(x, y, 1.0),
            law: Law::new(spring.clone()),
        })
        .collect();
    let mechanism = Mechanism {
        plates: Default::default(),
        bodies: vec![
            MechanismBody::fixed("world", BodyRole::Ground, Vector3::zeros()),
            MechanismBody::fixed(
                "plate",
                BodyRole::Plate(Plate::FRONT_LEFT),
                Vector3::zeros(),
            ),
            body,
        ],
        elements,
        gravity_m_s2: 9.81,
    };
    let effects = NonlinearEffects {
        preload_geometry: false,
        ..NonlinearEffects::default()
    };
    let model = MultibodyModel::new(&mechanism, effects).unwrap();
    let geometric = model.linearised.geometric_stiffness.abs().max();
    assert!(
        geometric < 1e-2,
        "geometric stiffness {geometric} (m g = 1962 N)"
    );
    let hz: Vec<f64> = model
        .modes()
        .unwrap()
        .modes
        .iter()
        .map(|m| m.undamped_hz)
        .collect();
    let hand = |stiffness: f64, inertia: f64| (stiffness / inertia).sqrt() / TAU;
    for (what, expected) in [
        ("heave", hand(4.0 * k, m)),
        ("pitch", hand(4.0 * k * a * a, iyy)),
        ("roll", hand(4.0 * k * b * b, ixx)),
    ] {
        assert!(
            hz.iter().any(|f| (f / expected - 1.0).abs() < 1e-6),
            "{what}: {expected} Hz by hand, the linearised modes {hz:?}"
        );
    }
}
