//! Each force law on a tiny model built here (one mass on one element, not the shipped
//! truck), against hand values: the static load and deflection, the natural frequency and
//! damping (linearised, and from a simulated free vibration), the stored energy and the
//! energy balance; and each law's tangent against a finite difference of its force. Also a
//! free rigid body tumbling about its intermediate axis (the gyroscopic term).

mod common;

use std::f64::consts::TAU;

use nalgebra::{Matrix3, Vector3};
use truckride::elements::{
    Damper, Law, LawInput, LawOptions, ProgressiveStop, SpringDamper, TorsionBar, Tyre,
};
use truckride::excitation::{Excitation, KMH_TO_M_S, RoadProfile};
use truckride::multibody::{
    GuideSpec, Mechanism, MechanismBody, MechanismElement, MultibodyModel, MultibodyRun,
    NonlinearEffects, Simulation,
};
use truckride::vehicle::{BodyRole, ElementRole, Plate};

const G: f64 = 9.81;
const M: f64 = 100.0;
const K: f64 = 10_000.0;

/// A mass of `M` on one element from a plate below it (see [`common::one_mass`]).
fn one_mass(law: Law, role: ElementRole, gravity: f64) -> Mechanism {
    common::one_mass(M, law, role, gravity)
}

fn run(model: &MultibodyModel, ex: &Excitation, seconds: f64, dt: f64) -> MultibodyRun {
    Simulation::new(model, dt)
        .unwrap()
        .run(ex, seconds, 1, 0)
        .unwrap()
}

/// The damped frequency of a free decay from the zero crossings after `after_s`, Hz.
fn decay_frequency(t: &[f64], x: &[f64], after_s: f64) -> f64 {
    let start = t.iter().position(|v| *v > after_s).unwrap();
    let mut crossings = Vec::new();
    for i in start + 1..x.len() {
        if x[i - 1] < 0.0 && x[i] >= 0.0 {
            // Linear interpolation between the samples.
            crossings.push(t[i - 1] + (t[i] - t[i - 1]) * (-x[i - 1]) / (x[i] - x[i - 1]));
        }
    }
    assert!(crossings.len() >= 3, "{} crossings", crossings.len());
    (crossings.len() - 1) as f64 / (crossings[crossings.len() - 1] - crossings[0])
}

fn a_bump() -> Excitation {
    bump_of(0.005)
}

/// A cosine bump `height_m` high and 0.5 m long under the plate at 10 km/h, from 0.2 s.
fn bump_of(height_m: f64) -> Excitation {
    Excitation::road(
        RoadProfile::Bump {
            height_m,
            length_m: 0.5,
        },
        10.0 * KMH_TO_M_S,
        0.2,
        &[0.0, 4.0],
        &[Plate::FRONT_LEFT],
    )
}

/// The energy balance closes: work of the plate = dissipated + change of stored (springs,
/// gravity, kinetic), within `share` of the energy that flowed.
fn balance_closes(r: &MultibodyRun, share: f64) {
    let (residual, flow) = common::energy_balance(&r.series);
    assert!(flow > 0.0);
    assert!(
        residual <= share * flow,
        "residual {residual} J of {flow} J"
    );
}

/// The mass's positive displacement peaks after `after_s`, m.
fn positive_peaks(r: &MultibodyRun, after_s: f64) -> Vec<f64> {
    let x = r.series.get("mass.displacement_m").unwrap();
    let start = r.series.time_s.iter().position(|v| *v > after_s).unwrap();
    (start + 1..x.len() - 1)
        .filter(|&i| x[i] > x[i - 1] && x[i] >= x[i + 1] && x[i] > 0.0)
        .map(|i| x[i])
        .collect()
}

/// The tangent of a law at the design geometry against central differences of its force.
fn tangent_matches_finite_differences(law: &Law, preload: Vector3<f64>, axes: &[usize]) {
    let t = law.tangent(&preload);
    let opts = LawOptions::default();
    for &i in axes {
        let h = 1e-6;
        let at = |d: f64, v: f64| {
            let mut x = LawInput::default();
            x.deflection[i] = d;
            x.rate[i] = v;
            law.evaluate(&x, &preload, &opts, &mut []).force[i]
        };
        let k = -(at(h, 0.0) - at(-h, 0.0)) / (2.0 * h);
        let c = -(at(0.0, h) - at(0.0, -h)) / (2.0 * h);
        assert!(
            (k - t.stiffness[(i, i)]).abs() <= 1e-6 * t.stiffness[(i, i)].abs().max(1.0),
            "{}: axis {i}: stiffness {k} against {}",
            law.name(),
            t.stiffness[(i, i)]
        );
        assert!(
            (c - t.damping[(i, i)]).abs() <= 1e-6 * t.damping[(i, i)].abs().max(1.0),
            "{}: axis {i}: damping {c} against {}",
            law.name(),
            t.damping[(i, i)]
        );
    }
}

/// Spring-damper: the static load is the weight and the deflection m g / k; the natural
/// frequency sqrt(k/m) / 2 pi and damping ratio c / (2 sqrt(k m)), linearised and from a
/// simulated free decay; the stored energy -P d + k d^2 / 2; the balance closes.
#[test]
fn spring_damper_one_mass() {
    let c = 100.0;
    let law = Law::new(SpringDamper::vertical(K, c));
    tangent_matches_finite_differences(&law, Vector3::new(0.0, 0.0, M * G), &[2]);
    let model = MultibodyModel::new(
        &one_mass(law.clone(), ElementRole::SeatSuspension, G),
        NonlinearEffects::default(),
    )
    .unwrap();
    let (_, _, p) = model.static_force_n()[0].clone();
    assert!((p / (M * G) - 1.0).abs() < 1e-9, "static load {p} N");
    let (k, _) = law.vertical_tangent(p);
    assert!(
        (p / k - M * G / K).abs() < 1e-12,
        "static deflection {} m",
        p / k
    );
    let modes = model.modes().unwrap();
    let wn = (K / M).sqrt();
    let zeta = c / (2.0 * (K * M).sqrt());
    assert_eq!(modes.modes.len(), 1);
    assert!((modes.modes[0].undamped_hz / (wn / TAU) - 1.0).abs() < 1e-9);
    assert!((modes.modes[0].damping_ratio / zeta - 1.0).abs() < 1e-9);
    let r = run(&model, &a_bump(), 6.0, 0.001);
    let x = r.series.get("mass.displacement_m").unwrap();
    let f = decay_frequency(&r.series.time_s, x, 0.6);
    let fd = wn * (1.0 - zeta * zeta).sqrt() / TAU;
    assert!(
        (f / fd - 1.0).abs() < 0.005,
        "decay at {f} Hz, hand {fd} Hz"
    );
    let mut x = LawInput::default();
    x.deflection.z = 0.01;
    let pre = Vector3::new(0.0, 0.0, p);
    let v = law
        .evaluate(&x, &pre, &LawOptions::default(), &mut [])
        .stored_energy_j;
    assert!(
        (v - (-p * 0.01 + 0.5 * K * 1e-4)).abs() < 1e-9,
        "stored {v} J"
    );
    balance_closes(&r, 0.01);
}

/// Tyre: on its plate it is the spring-damper; when the plate drops 0.2 m within a step,
/// it leaves the plate at once and the mass falls freely until it lands again after
/// sqrt(2 (D - m g / k) / g); the balance closes through the lift-off.
#[test]
fn tyre_one_mass_lifts_off_and_lands() {
    let law = Law::new(Tyre {
        stiffness_n_m: [0.0, 0.0, K],
        damping_n_s_m: [0.0, 0.0, 20.0],
        friction_coefficient: 0.8,
    });
    tangent_matches_finite_differences(&law, Vector3::new(0.0, 0.0, M * G), &[2]);
    let model = MultibodyModel::new(
        &one_mass(law, ElementRole::Tyre, G),
        NonlinearEffects::default(),
    )
    .unwrap();
    let (_, _, p) = model.static_force_n()[0].clone();
    assert!((p / (M * G) - 1.0).abs() < 1e-9);
    assert!(
        (model.modes().unwrap().modes[0].undamped_hz / ((K / M).sqrt() / TAU) - 1.0).abs() < 1e-9
    );
    // The plate drops 0.2 m between t = 1.000 and 1.001 s.
    let dir = std::env::temp_dir().join(format!("truckride-laws-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(
        dir.join("drop.csv"),
        "t,front_left,front_right,rear_left,rear_right\n0,0,0,0,0\n1.0,0,0,0,0\n1.001,-0.2,0,0,0\n5,-0.2,0,0,0\n",
    )
    .unwrap();
    let ex = Excitation::build(
        &[truckride::excitation::ExcitationSpec::Replay(
            truckride::excitation::ReplaySpec {
                file: "drop.csv".into(),
                format: None,
                channels: Default::default(),
            },
        )],
        truckride::excitation::BuildContext::new(&Default::default(), &[0.0, 4.0], 3.0, &dir),
    )
    .unwrap();
    let dt = 0.0005;
    let r = run(&model, &ex, 2.5, dt);
    let contact = r.series.get("tyre.spring.contact").unwrap();
    let t = &r.series.time_s;
    let lost = t[contact.iter().position(|c| *c == 0.0).unwrap()];
    let landed = t[contact
        .iter()
        .enumerate()
        .position(|(i, c)| t[i] > lost && *c == 1.0)
        .unwrap()];
    assert!((lost - 1.0).abs() <= 2.0 * dt, "left the plate at {lost} s");
    let fall = (2.0 * (0.2 - M * G / K) / G).sqrt();
    assert!(
        (landed - lost - fall).abs() <= 3.0 * dt,
        "landed after {} s, hand {fall} s",
        landed - lost
    );
    balance_closes(&r, 0.01);
}

/// Torsion bar: a body of roll inertia I on a torsion bar about x: no static torque, the
/// natural frequency sqrt(k/I) / 2 pi (linearised, and a simulated free decay started with
/// a roll rate), the energy I w^2 / 2 kept.
#[test]
fn torsion_bar_one_body() {
    let (kt, inertia) = (6000.0, 15.0);
    let law = Law::new(TorsionBar {
        stiffness_n_m_rad: kt,
        damping_n_m_s_rad: 0.0,
    });
    tangent_matches_finite_differences(&law, Vector3::zeros(), &[0]);
    let mut body = MechanismBody::free(
        "body",
        BodyRole::Other,
        50.0,
        Matrix3::from_diagonal(&Vector3::new(inertia, 20.0, 20.0)),
        Vector3::new(0.0, 0.0, 1.0),
    );
    body.guide = Some(GuideSpec {
        parent: "world".into(),
        free_translations: vec![],
        free_rotations: vec![Vector3::x()],
    });
    let mech = Mechanism {
        plates: Default::default(),
        bodies: vec![
            MechanismBody::fixed("world", BodyRole::Ground, Vector3::zeros()),
            body,
        ],
        elements: vec![MechanismElement {
            name: "bar".into(),
            group: "bar".into(),
            role: ElementRole::AntiRollBar,
            parent: "world".into(),
            child: "body".into(),
            parent_point_m: Vector3::new(0.0, 0.0, 1.0),
            child_point_m: Vector3::new(0.0, 0.0, 1.0),
            law,
        }],
        gravity_m_s2: G,
    };
    let model = MultibodyModel::new(&mech, NonlinearEffects::default()).unwrap();
    let hand = (kt / inertia).sqrt() / TAU;
    let modes = model.modes().unwrap();
    assert!(
        (modes.modes[0].undamped_hz / hand - 1.0).abs() < 1e-9,
        "{:?}",
        modes.modes[0]
    );
    let mut sim = Simulation::new(&model, 0.001).unwrap();
    sim.set_velocity("body", [0.0; 3], [0.2, 0.0, 0.0]).unwrap();
    let r = sim.run(&Excitation::none(), 5.0, 1, 0).unwrap();
    let roll = r.series.get("body_roll.angle_rad").unwrap();
    let f = decay_frequency(&r.series.time_s, roll, 0.1);
    assert!((f / hand - 1.0).abs() < 0.002, "{f} Hz against {hand} Hz");
    let twist = r.series.get("element.bar.twist_rad").unwrap();
    let peak = twist.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    // Energy kept: the peak twist stores the initial kinetic energy.
    let e0 = 0.5 * inertia * 0.04;
    assert!(
        (0.5 * kt * peak * peak / e0 - 1.0).abs() < 0.01,
        "peak twist {peak} rad"
    );
    balance_closes(&r, 0.01);
}

/// Progressive stop: a mass on a spring with stops at +-10 mm, started at 1 m/s, swings
/// past its travel: its largest deflection x solves k x^2 / 2 + V_stop(x) = m v^2 / 2
/// (solved here by bisection), within 1 %; the balance closes.
#[test]
fn progressive_stop_one_mass() {
    let stop = ProgressiveStop {
        travel_m: 0.01,
        stiffness_n_m: 1e5,
        progression_m: 0.01,
    };
    let mut spring = SpringDamper::vertical(K, 0.0);
    spring.stop = stop;
    let law = Law::new(spring);
    tangent_matches_finite_differences(&law, Vector3::new(0.0, 0.0, M * G), &[2]);
    let model = MultibodyModel::new(
        &one_mass(law, ElementRole::SeatSuspension, G),
        NonlinearEffects::default(),
    )
    .unwrap();
    let v0 = 1.0;
    let mut sim = Simulation::new(&model, 0.0005).unwrap();
    sim.set_velocity("mass", [0.0, 0.0, v0], [0.0; 3]).unwrap();
    let r = sim.run(&Excitation::none(), 0.5, 1, 0).unwrap();
    let d = r.series.get("element.spring.deflection_m").unwrap();
    let peak = d.iter().fold(0.0f64, |m, v| m.max(*v));
    let energy = |x: f64| 0.5 * K * x * x + stop.energy_j(x);
    let (mut lo, mut hi) = (0.0, 1.0);
    for _ in 0..100 {
        let mid = 0.5 * (lo + hi);
        if energy(mid) < 0.5 * M * v0 * v0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    assert!(
        lo > stop.travel_m,
        "the hand value {lo} m stays inside the travel"
    );
    assert!((peak / lo - 1.0).abs() < 0.01, "peak {peak} m, hand {lo} m");
    balance_closes(&r, 0.01);
}

/// A free rigid body with three different principal inertias (1, 2, 3 kg m^2), no forces,
/// 10 s at the truck's step: spun about its intermediate axis it tumbles, and its kinetic
/// energy and world angular momentum stay within 0.1 %; spun about its largest axis it
/// stays there.
#[test]
fn a_free_body_tumbles_about_its_intermediate_axis() {
    let inertia = Vector3::new(1.0, 2.0, 3.0);
    let mech = Mechanism {
        plates: Default::default(),
        bodies: vec![
            MechanismBody::fixed("world", BodyRole::Ground, Vector3::zeros()),
            MechanismBody::free(
                "body",
                BodyRole::Other,
                10.0,
                Matrix3::from_diagonal(&inertia),
                Vector3::new(0.0, 0.0, 1.0),
            ),
        ],
        elements: vec![],
        gravity_m_s2: 0.0,
    };
    let model = MultibodyModel::new(&mech, NonlinearEffects::default()).unwrap();
    for (w0, tumbles) in [([0.01, 6.0, 0.01], true), ([0.01, 0.01, 6.0], false)] {
        let mut sim = Simulation::new(&model, 0.002).unwrap();
        sim.set_velocity("body", [0.0; 3], w0).unwrap();
        let r = sim.run(&Excitation::none(), 10.0, 1, 1).unwrap();
        let col = |a: &str| {
            r.series
                .get(&format!("body.angular_velocity_{a}_rad_s"))
                .unwrap()
        };
        let (wx, wy, wz) = (col("x"), col("y"), col("z"));
        let body = r.frames[0].poses.len() - 1;
        let first = Vector3::from(w0).normalize();
        let (mut e0, mut l0) = (None, None);
        let (mut de, mut dl, mut off) = (0.0f64, 0.0f64, 0.0f64);
        for i in 1..r.series.time_s.len() {
            let w = Vector3::new(wx[i], wy[i], wz[i]);
            let q = r.frames[i].poses[body].rotation_xyzw;
            let rot = nalgebra::UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(
                q[3], q[0], q[1], q[2],
            ));
            let e = 0.5 * w.dot(&inertia.component_mul(&w));
            let l = rot * inertia.component_mul(&w);
            let (e0, l0) = (*e0.get_or_insert(e), *l0.get_or_insert(l));
            de = de.max((e / e0 - 1.0).abs());
            dl = dl.max((l - l0).norm() / l0.norm());
            off = off.max(1.0 - w.normalize().dot(&first).abs());
        }
        assert!(de < 1e-3 && dl < 1e-3, "energy {de:e}, momentum {dl:e}");
        if tumbles {
            assert!(off > 0.5, "it did not tumble: {off}");
        } else {
            assert!(off < 1e-3, "it left its largest axis: {off}");
        }
    }
}

/// Damper with rebound and compression slopes and blow-off: the force curve by hand; its
/// tangent the mean of the two low-speed slopes, which is the describing function (the
/// energy one harmonic cycle dissipates, integrated from the law, equals that of the
/// linear damper); on a mass beside a spring it carries no static load, the linearised
/// damping ratio is the mean slope's, the simulated free decay falls as that ratio says,
/// and the energy balance closes.
#[test]
fn damper_with_rebound_compression_and_blow_off_one_mass() {
    let (cr, cc) = (300.0, 100.0);
    let d = Damper {
        rebound_n_s_m: cr,
        compression_n_s_m: cc,
        rebound_blow_off_m_s: 0.3,
        compression_blow_off_m_s: 0.5,
        rebound_after_n_s_m: 60.0,
        compression_after_n_s_m: 40.0,
    };
    // The curve: below, at and beyond each blow-off.
    for (v, f) in [
        (0.1, 30.0),
        (0.3, 90.0),
        (0.5, 90.0 + 60.0 * 0.2),
        (-0.2, -20.0),
        (-0.5, -50.0),
        (-0.9, -50.0 - 40.0 * 0.4),
    ] {
        assert!(
            (d.force_n(v) - f).abs() < 1e-12,
            "f({v}) = {} against {f}",
            d.force_n(v)
        );
    }
    let law = Law::new(d.clone());
    assert!(!law.carries_load());
    tangent_matches_finite_differences(&law, Vector3::zeros(), &[2]);
    let c_eq = 0.5 * (cr + cc);
    assert_eq!(law.tangent(&Vector3::zeros()).damping[(2, 2)], c_eq);
    // Describing function: over one cycle of x = X sin(w t) (below blow-off), the law
    // dissipates pi c_eq w X^2.
    let (x_amp, w) = (0.004, TAU * 2.0);
    let n = 20_000;
    let dissipated: f64 = (0..n)
        .map(|i| {
            let t = (i as f64 + 0.5) / n as f64 * TAU / w;
            let v = x_amp * w * (w * t).cos();
            d.force_n(v) * v * (TAU / w) / n as f64
        })
        .sum();
    let linear = std::f64::consts::PI * c_eq * w * x_amp * x_amp;
    assert!(
        (dissipated / linear - 1.0).abs() < 1e-6,
        "{dissipated} J against {linear} J"
    );

    // On a mass beside a spring.
    let mut mech = one_mass(
        Law::new(SpringDamper::vertical(K, 0.0)),
        ElementRole::SeatSuspension,
        G,
    );
    let mut damper = mech.elements[0].clone();
    damper.name = "damper".into();
    damper.group = "damper".into();
    damper.law = law.clone();
    mech.elements.push(damper);
    let model = MultibodyModel::new(&mech, NonlinearEffects::default()).unwrap();
    let loads = model.static_force_n();
    let load = |name: &str| loads.iter().find(|(n, _, _)| n == name).unwrap().2;
    assert!((load("spring") / (M * G) - 1.0).abs() < 1e-9);
    assert_eq!(load("damper"), 0.0);
    let zeta = c_eq / (2.0 * (K * M).sqrt());
    let modes = model.modes().unwrap();
    assert!((modes.modes[0].damping_ratio / zeta - 1.0).abs() < 1e-9);
    let r = run(&model, &a_bump(), 6.0, 0.001);
    // Successive positive peaks of the free decay after the bump.
    let peaks = positive_peaks(&r, 0.8);
    assert!(peaks.len() >= 4, "{} peaks", peaks.len());
    let per_cycle = (peaks[3] / peaks[0]).ln() / 3.0;
    let expected = -TAU * zeta / (1.0 - zeta * zeta).sqrt();
    assert!(
        (per_cycle / expected - 1.0).abs() < 0.03,
        "log decrement per cycle {per_cycle} against {expected} of the mean slope"
    );
    balance_closes(&r, 0.01);
}

/// A damper in a truck file: both low-speed slopes required, a blow-off needs its slope
/// beyond, a zero blow-off speed is refused; an override reaches its fields.
#[test]
fn a_damper_is_read_from_its_parameters_and_refuses_incomplete_ones() {
    let table = |text: &str| -> toml::Table { toml::from_str(text).unwrap() };
    let ok = Law::parse(
        "damper",
        &table("c_rebound = 3000.0\nc_compression = 1000.0"),
    )
    .unwrap();
    assert_eq!(ok.get("c_rebound"), Some(3000.0));
    assert_eq!(ok.get("blow_off_rebound_m_s"), Some(f64::INFINITY));
    for (text, needle) in [
        ("c_compression = 1000.0", "c_rebound"),
        (
            "c_rebound = 3000.0\nc_compression = 1000.0\nblow_off_rebound_m_s = 0.3",
            "c_rebound_blow_off",
        ),
        (
            "c_rebound = 3000.0\nc_compression = 1000.0\nblow_off_rebound_m_s = 0.0\nc_rebound_blow_off = 1.0",
            "positive",
        ),
        ("c_rebound = 3000.0\nc_compression = -1.0", "negative"),
        (
            "c_rebound = 3000.0\nc_compression = 1.0\nk = 5.0",
            "no parameter 'k'",
        ),
    ] {
        let e = Law::parse("damper", &table(text)).unwrap_err().to_string();
        assert!(e.contains(needle), "{text}: {e}");
    }
    let mut law = ok.clone();
    law.set("c_compression", 1500.0).unwrap();
    assert_eq!(law.tangent(&Vector3::zeros()).damping[(2, 2)], 2250.0);
    assert!(law.set("blow_off_compression_m_s", 0.0).is_err());
}

/// Air spring: on one mass it carries the weight at its design height with the pressure
/// `p_atm + m g / A`; its rate is `n p0 A^2 / V0` (hand), the tangent, the finite
/// difference of its force and the linearised natural frequency agree, a simulated free
/// vibration has that frequency; it hardens in compression and softens in extension;
/// its stored energy is the integral of its force; the balance closes.
#[test]
fn air_spring_one_mass() {
    use truckride::elements::{ATMOSPHERE_PA, AirSpring};
    let spring = AirSpring {
        effective_area_m2: 0.01,
        volume_m3: 0.002,
        design_rate_n_m: 0.0,
        damping_n_s_m: 0.0,
        polytropic_index: 1.3,
        atmosphere_pa: ATMOSPHERE_PA,
        k_lateral_n_m: 20_000.0,
        k_longitudinal_n_m: 10_000.0,
    };
    let law = Law::new(spring.clone());
    let p = M * G;
    let p0 = ATMOSPHERE_PA + p / 0.01;
    let k_hand = 1.3 * p0 * 0.01 * 0.01 / 0.002;
    assert!((spring.rate_n_m(p) / k_hand - 1.0).abs() < 1e-12);
    tangent_matches_finite_differences(&law, Vector3::new(0.0, 0.0, p), &[0, 1, 2]);
    // Harder in compression than in extension, by the gas law.
    let d = 0.03;
    assert!(spring.force_n(p, -d) - p > k_hand * d);
    assert!(p - spring.force_n(p, d) < k_hand * d);
    // Stored energy: -int F dd (Simpson over 2000 intervals).
    for end in [-0.03, 0.05] {
        let n = 2000;
        let h = end / n as f64;
        let f = |s: f64| spring.force_n(p, s);
        let integral: f64 = (0..=n)
            .map(|i| {
                let w = if i == 0 || i == n {
                    1.0
                } else if i % 2 == 1 {
                    4.0
                } else {
                    2.0
                };
                w * f(i as f64 * h)
            })
            .sum::<f64>()
            * h
            / 3.0;
        let mut x = LawInput::default();
        x.deflection.z = end;
        let e = law
            .evaluate(
                &x,
                &Vector3::new(0.0, 0.0, p),
                &LawOptions::default(),
                &mut [],
            )
            .stored_energy_j;
        assert!(
            (e + integral).abs() < 1e-9 * integral.abs().max(1.0),
            "{e} J against {}",
            -integral
        );
    }
    let model = MultibodyModel::new(
        &one_mass(law, ElementRole::SeatSuspension, G),
        NonlinearEffects::default(),
    )
    .unwrap();
    let (_, _, load) = model.static_force_n()[0].clone();
    assert!((load / p - 1.0).abs() < 1e-9, "static load {load} N");
    let fn_hand = (k_hand / M).sqrt() / TAU;
    let modes = model.modes().unwrap();
    assert!((modes.modes[0].undamped_hz / fn_hand - 1.0).abs() < 1e-9);
    let r = run(&model, &a_bump(), 6.0, 0.001);
    let x = r.series.get("mass.displacement_m").unwrap();
    let f = decay_frequency(&r.series.time_s, x, 0.6);
    assert!(
        (f / fn_hand - 1.0).abs() < 0.005,
        "free vibration at {f} Hz, hand {fn_hand} Hz"
    );
    balance_closes(&r, 0.01);
}

/// Air springs as the rear cab mounts of the shipped truck: the half truck takes their
/// rate at their static load (the equilibrium and the load-dependent rate iterated), the
/// rate the gas law gives for that load, and the 3D truck's statics give each mount the
/// same load.
#[test]
fn air_spring_cab_mounts_are_linearised_at_their_static_load_in_both_models() {
    use truckride::elements::ATMOSPHERE_PA;
    use truckride::linear::HalfTruck;
    use truckride::multibody::MultibodyModel;
    use truckride::vehicle::{Description, Variant};
    let dir = common::scratch("air-spring-mounts");
    let file = common::copy_models(&dir);
    let mut text = std::fs::read_to_string(&file).unwrap();
    let old = "law = \"spring_damper\"\nparent = \"chassis\"\nchild = \"cabin\"\nparent_point = [1.921, 0.80, 1.20]\nchild_point = [1.921, 0.80, 1.45]\nk = 60000.0\nc = 2000.0\nk_lateral = 150000.0\nc_lateral = 1000.0\ntravel_m = 0.04\nstop_k = 400000.0\nstop_progression_m = 0.01";
    let new = "law = \"air_spring\"\nparent = \"chassis\"\nchild = \"cabin\"\nparent_point = [1.921, 0.80, 1.20]\nchild_point = [1.921, 0.80, 1.45]\neffective_area_m2 = 0.005\nvolume_m3 = 0.0015\nk_lateral = 150000.0";
    assert!(
        text.contains(old),
        "the shipped rear mount changed: update this test"
    );
    text = text.replace(old, new);
    text = text.replace(&old.replace("0.80", "-0.80"), &new.replace("0.80", "-0.80"));
    std::fs::write(&file, text).unwrap();
    let description = Description::load(&file).unwrap();
    let truck = description.truck(&Variant::default()).unwrap();
    let half = HalfTruck::from_truck(&truck).unwrap();
    let i = half.element_index("cabin_mount_rear").unwrap();
    let load = half.static_force_n[i];
    assert!(load > 500.0, "rear mount load {load} N");
    let rate = 1.3 * (ATMOSPHERE_PA + load / 0.005) * 0.005 * 0.005 / 0.0015;
    assert!(
        (half.parameters.unwrap().k_n_m[5] / rate - 1.0).abs() < 1e-9,
        "k6 {} against {rate}",
        half.parameters.unwrap().k_n_m[5]
    );
    let model = MultibodyModel::from_truck(&truck, NonlinearEffects::default()).unwrap();
    let loads = model.static_force_n();
    for side in ["cabin_mount_rear_left", "cabin_mount_rear_right"] {
        let l = loads.iter().find(|(n, _, _)| n == side).unwrap().2;
        assert!(
            (l / load - 1.0).abs() < 1e-3,
            "{side}: {l} N in 3D against {load} N in the half truck"
        );
    }
}

/// Leaf spring with interleaf friction (Fancher): the force follows the exponential
/// approach to the envelopes `k d ± F_c` and reverses with the motion (a hysteresis loop
/// of height 2 F_c, whose area is the energy a cycle dissipates); its tangent at rest is
/// `k + F_c / beta`, the small-motion rate: a one-mass model vibrating well within beta
/// has that frequency, one vibrating far beyond it the frequency of `k` alone; the
/// balance closes with the friction's dissipation.
#[test]
fn leaf_spring_with_interleaf_friction_one_mass() {
    use truckride::elements::LeafSpring;
    let (fc, beta) = (150.0, 0.002);
    let leaf = LeafSpring {
        stiffness_n_m: [0.0, 0.0, K],
        damping_n_s_m: [0.0, 0.0, 0.0],
        friction_n: fc,
        beta_m: beta,
    };
    let law = Law::new(leaf.clone());
    let p = M * G;
    // The friction's slope at a reversal is F_c / beta, and the exponential curves
    // within beta: a central difference over 1 nm (the shared helper's 1 um would be off
    // by h / 2 beta).
    let h = 1e-9;
    let at = |d: f64| {
        let mut x = LawInput::default();
        x.deflection.z = d;
        law.evaluate(
            &x,
            &Vector3::new(0.0, 0.0, p),
            &LawOptions::default(),
            &mut [0.0, 0.0],
        )
        .force
        .z
    };
    let fd = -(at(h) - at(-h)) / (2.0 * h);
    assert!(
        (fd / (K + fc / beta) - 1.0).abs() < 1e-6,
        "finite difference {fd} N/m"
    );
    assert_eq!(
        law.tangent(&Vector3::zeros()).stiffness[(2, 2)],
        K + fc / beta
    );
    // A quasi-static cycle of +-20 mm (ten times beta): the friction reaches the envelope,
    // reverses, and the loop encloses about 4 F_c X (less the rounding of each reversal).
    let x_amp = 0.02;
    let n = 4000;
    let mut state = vec![0.0, 0.0];
    let mut work = 0.0;
    let mut last = (0.0, 0.0);
    let mut extremes = (0.0f64, 0.0f64);
    for i in 0..=2 * n {
        let d = x_amp * (TAU * i as f64 / n as f64).sin();
        let mut x = LawInput::default();
        x.deflection.z = d;
        let f = law
            .evaluate(&x, &Vector3::zeros(), &LawOptions::default(), &mut state)
            .force
            .z;
        let friction = f + K * d;
        if i >= n {
            // Second cycle: work done on the spring by the motion, -int F dd.
            work += -0.5 * (f + last.1) * (d - last.0);
            extremes = (extremes.0.min(friction), extremes.1.max(friction));
        }
        last = (d, f);
    }
    assert!(
        (extremes.1 - fc).abs() < 1e-3 * fc && (extremes.0 + fc).abs() < 1e-3 * fc,
        "{extremes:?}"
    );
    let loop_hand = 4.0 * fc * x_amp - 2.0 * 2.0 * fc * beta;
    assert!(
        (work / loop_hand - 1.0).abs() < 0.03,
        "a cycle dissipates {work} J, hand {loop_hand} J"
    );

    let model = MultibodyModel::new(
        &one_mass(law.clone(), ElementRole::LeafSpring, G),
        NonlinearEffects::default(),
    )
    .unwrap();
    let (_, _, load) = model.static_force_n()[0].clone();
    assert!((load / p - 1.0).abs() < 1e-9);
    let stuck_hz = ((K + fc / beta) / M).sqrt() / TAU;
    let modes = model.modes().unwrap();
    assert!((modes.modes[0].undamped_hz / stuck_hz - 1.0).abs() < 1e-9);
    // Small motion (0.1 mm bump, well within beta): the stuck rate.
    let small = bump_of(0.0001);
    let r = run(&model, &small, 3.0, 0.0005);
    let f = decay_frequency(
        &r.series.time_s,
        r.series.get("mass.displacement_m").unwrap(),
        0.5,
    );
    assert!(
        (f / stuck_hz - 1.0).abs() < 0.05,
        "small motion at {f} Hz, stuck {stuck_hz} Hz"
    );
    balance_closes(&r, 0.02);
    // Large motion (a 0.1 m bump): friction slips, the mass swings on k for its first
    // cycles, slower than stuck, and stops at a friction offset.
    let big = bump_of(0.1);
    let r = run(&model, &big, 3.0, 0.0005);
    let x = r.series.get("mass.displacement_m").unwrap();
    let t = &r.series.time_s;
    let start = t.iter().position(|v| *v > 0.5).unwrap();
    let mut crossings = Vec::new();
    let mean = 0.0;
    for i in start + 1..x.len() {
        if x[i - 1] < mean && x[i] >= mean {
            crossings.push(t[i]);
        }
    }
    assert!(crossings.len() >= 2, "{} crossings", crossings.len());
    let f_big = 1.0 / (crossings[1] - crossings[0]);
    assert!(
        f_big < 0.8 * stuck_hz,
        "large motion at {f_big} Hz, stuck {stuck_hz} Hz"
    );
    eprintln!(
        "leaf spring: stuck {stuck_hz:.3} Hz, small motion {f:.3} Hz, large motion {f_big:.3} Hz (k alone {:.3} Hz); a +-20 mm cycle dissipates {work:.3} J (hand {loop_hand:.3} J)",
        (K / M).sqrt() / TAU
    );
    balance_closes(&r, 0.02);
}

/// A mass on a spring (`K`) with a second element of `law` beside it.
fn beside_a_spring(law: Law, role: ElementRole) -> MultibodyModel {
    let mut mech = one_mass(
        Law::new(SpringDamper::vertical(K, 0.0)),
        ElementRole::SeatSuspension,
        G,
    );
    let mut second = mech.elements[0].clone();
    second.name = "second".into();
    second.group = "second".into();
    second.role = role;
    second.law = law;
    mech.elements.push(second);
    MultibodyModel::new(&mech, NonlinearEffects::default()).unwrap()
}

/// Dry friction (a scissor seat's): it holds no static load (the spring beside it carries
/// the weight); its tangent at rest is `F_c / beta`, the slope at a reversal; a quasi-static
/// cycle far beyond beta encloses the loop `4 F_c X` less the rounding of its reversals; a
/// free vibration on a spring decays by `4 F_c / K` per cycle (Coulomb's linear decay), and
/// the balance closes with the friction's dissipation.
#[test]
fn friction_one_mass() {
    use truckride::elements::Friction;
    let (fc, beta) = (20.0, 2e-5);
    let law = Law::new(Friction {
        friction_n: fc,
        beta_m: beta,
    });
    assert!(!law.carries_load());
    assert_eq!(law.tangent(&Vector3::zeros()).stiffness[(2, 2)], fc / beta);
    // The slope at a reversal, over 0.1 nm (the exponential curves within beta).
    let h = 1e-10;
    let at = |d: f64| {
        let mut x = LawInput::default();
        x.deflection.z = d;
        law.evaluate(
            &x,
            &Vector3::zeros(),
            &LawOptions::default(),
            &mut [0.0, 0.0],
        )
        .force
        .z
    };
    let fd = -(at(h) - at(-h)) / (2.0 * h);
    assert!((fd / (fc / beta) - 1.0).abs() < 1e-4, "{fd} N/m");
    // A quasi-static cycle of +-2 mm: the loop.
    let x_amp = 0.002;
    let n = 20_000;
    let mut state = vec![0.0, 0.0];
    let (mut work, mut last) = (0.0, (0.0, 0.0));
    for i in 0..=2 * n {
        let d = x_amp * (TAU * i as f64 / n as f64).sin();
        let mut x = LawInput::default();
        x.deflection.z = d;
        let f = law
            .evaluate(&x, &Vector3::zeros(), &LawOptions::default(), &mut state)
            .force
            .z;
        if i >= n {
            work += -0.5 * (f + last.1) * (d - last.0);
        }
        last = (d, f);
    }
    let loop_hand = 4.0 * fc * x_amp - 4.0 * fc * beta;
    assert!(
        (work / loop_hand - 1.0).abs() < 0.01,
        "a cycle dissipates {work} J, hand {loop_hand} J"
    );

    let model = beside_a_spring(law, ElementRole::SeatSuspension);
    let loads = model.static_force_n();
    let load = |name: &str| loads.iter().find(|(n, _, _)| n == name).unwrap().2;
    assert!((load("spring") / (M * G) - 1.0).abs() < 1e-9);
    assert_eq!(load("second"), 0.0);
    // A 50 mm bump sets it vibrating; the positive peaks then fall by 4 F_c / K per cycle
    // until the spring's force no longer overcomes the friction (within F_c / K of rest).
    let bump = bump_of(0.05);
    let r = run(&model, &bump, 4.0, 0.0002);
    let peaks = positive_peaks(&r, 0.5);
    assert!(peaks.len() >= 3, "{} peaks", peaks.len());
    let coulomb = 4.0 * fc / K;
    assert!(peaks[1] > coulomb, "{peaks:?}");
    let per_cycle = (peaks[0] - peaks[2]) / 2.0;
    assert!(
        (per_cycle / coulomb - 1.0).abs() < 0.03,
        "the peaks fall {per_cycle} m per cycle, Coulomb {coulomb} m"
    );
    balance_closes(&r, 0.01);
}

/// End stops (bump stop and rebound strap): no force inside their clearances, a
/// progressive stop beyond the bump clearance and a linear strap beyond the rebound one;
/// force and energy agree (`F = -dV/dd`); switched off with the stops; no static load and a
/// zero tangent; a mass on a spring driven into them travels less than without, and the
/// balance closes.
#[test]
fn end_stop_one_mass() {
    use truckride::elements::EndStop;
    let stop = EndStop {
        travel_bump_m: 0.005,
        travel_rebound_m: 0.008,
        stop_k_n_m: 10.0 * K,
        stop_progression_m: 0.005,
        strap_k_n_m: 5.0 * K,
    };
    assert_eq!(stop.force_n(-0.0049), 0.0);
    assert_eq!(stop.force_n(0.0079), 0.0);
    // 5 mm into the bump stop: k e (1 + e / p) = 1e5 * 0.005 * 2 = 1000 N, pushing apart.
    assert!((stop.force_n(-0.01) - 1000.0).abs() < 1e-9);
    // 2 mm past the strap: 5e4 * 0.002 = 100 N, pulling back.
    assert!((stop.force_n(0.01) + 100.0).abs() < 1e-9);
    for d in [-0.012, -0.007, 0.009, 0.02] {
        let h = 1e-7;
        let de = (stop.energy_j(d + h) - stop.energy_j(d - h)) / (2.0 * h);
        assert!(
            (de + stop.force_n(d)).abs() < 1e-5 * stop.force_n(d).abs(),
            "{d}"
        );
    }
    let law = Law::new(stop.clone());
    assert!(!law.carries_load());
    assert_eq!(law.tangent(&Vector3::zeros()).stiffness, Matrix3::zeros());
    let mut x = LawInput::default();
    x.deflection.z = -0.01;
    let off = LawOptions {
        stops: false,
        ..LawOptions::default()
    };
    assert_eq!(
        law.evaluate(&x, &Vector3::zeros(), &off, &mut []).force.z,
        0.0
    );

    let bump = bump_of(0.03);
    // The first compression, until the spring is back at its design length: the stop
    // then throws the mass up against its strap.
    let travel = |model: &MultibodyModel| -> (f64, MultibodyRun) {
        let r = run(model, &bump, 3.0, 0.0005);
        let d = r.series.get("element.spring.deflection_m").unwrap();
        let mut first = 0.0f64;
        for v in d {
            if first > 1e-3 && *v >= 0.0 {
                break;
            }
            first = first.max(-v);
        }
        (first, r)
    };
    let model = beside_a_spring(law, ElementRole::EndStop);
    let loads = model.static_force_n();
    assert_eq!(loads.iter().find(|(n, _, _)| n == "second").unwrap().2, 0.0);
    let (with, r) = travel(&model);
    let mut free = one_mass(
        Law::new(SpringDamper::vertical(K, 0.0)),
        ElementRole::SeatSuspension,
        G,
    );
    free.elements[0].name = "spring".into();
    let (without, _) = travel(&MultibodyModel::new(&free, NonlinearEffects::default()).unwrap());
    assert!(
        without > 0.012 && with > stop.travel_bump_m && with < 0.8 * without,
        "compression {with} m with the stops, {without} m without"
    );
    let strap = r.series.get("element.second.deflection_m").unwrap();
    assert!(
        strap.iter().any(|d| *d > stop.travel_rebound_m),
        "the strap never acts"
    );
    balance_closes(&r, 0.01);
}

/// An air spring given by its rate: the volume is the one that gives that rate at its
/// static load (`V0 = n p0 A^2 / k`), for any load; setting `k` replaces a given volume
/// and setting `volume_m3` a given rate; both or neither are refused; the module's
/// damper is its vertical tangent damping; on one mass the natural frequency is
/// `sqrt(k / m)`.
#[test]
fn an_air_spring_given_by_its_rate() {
    let table = |text: &str| -> toml::Table { toml::from_str(text).unwrap() };
    let mut law = Law::parse(
        "air_spring",
        &table("effective_area_m2 = 0.005\nk = 10000.0\nc = 1500.0"),
    )
    .unwrap();
    for load in [500.0, 981.0, 3000.0] {
        let t = law.tangent(&Vector3::new(0.0, 0.0, load));
        assert!(
            (t.stiffness[(2, 2)] / 10_000.0 - 1.0).abs() < 1e-12,
            "{load} N"
        );
        assert_eq!(t.damping[(2, 2)], 1500.0);
    }
    tangent_matches_finite_differences(&law, Vector3::new(0.0, 0.0, 981.0), &[2]);
    law.set("volume_m3", 0.002).unwrap();
    assert_eq!(law.get("k"), Some(0.0));
    law.set("k", 20_000.0).unwrap();
    assert_eq!(law.get("volume_m3"), Some(0.0));
    for (text, why) in [
        (
            "effective_area_m2 = 0.005\nk = 1.0e4\nvolume_m3 = 0.002",
            "both",
        ),
        ("effective_area_m2 = 0.005", "neither"),
    ] {
        let e = Law::parse("air_spring", &table(text))
            .unwrap_err()
            .to_string();
        assert!(e.contains(why), "{e}");
    }
    let spring = Law::parse(
        "air_spring",
        &table("effective_area_m2 = 0.005\nk = 10000.0"),
    )
    .unwrap();
    let model = MultibodyModel::new(
        &one_mass(spring, ElementRole::SeatSuspension, G),
        NonlinearEffects::default(),
    )
    .unwrap();
    let hand = (K / M).sqrt() / TAU;
    assert!((model.modes().unwrap().modes[0].undamped_hz / hand - 1.0).abs() < 1e-9);
}

/// A tyre's grip: the horizontal force from its contact point is at most `mu F_z` (beyond,
/// the contact slides); off the plate it is zero and the contact point follows the wheel,
/// so that a wheel that lands takes hold where it lands (no memory of where it left, which
/// would release the stored horizontal energy of its old contact at once). Its stored
/// energy stays continuous through lift-off.
#[test]
fn a_tyre_holds_by_its_grip_and_takes_hold_where_it_lands() {
    let (k, kx, mu) = (K, 10.0 * K, 0.8);
    let law = Law::new(Tyre {
        stiffness_n_m: [kx, kx, k],
        damping_n_s_m: [0.0, 0.0, 0.0],
        friction_coefficient: mu,
    });
    let p = Vector3::new(0.0, 0.0, M * G);
    let opts = LawOptions::default();
    let mut state = vec![0.0, 0.0];
    let at = |dx: f64, dz: f64, state: &mut Vec<f64>| {
        let x = LawInput {
            deflection: Vector3::new(dx, 0.0, dz),
            ..LawInput::default()
        };
        law.evaluate(&x, &p, &opts, state)
    };
    // Holding: F_x = -k_x d_x while below the grip.
    let o = at(1e-4, 0.0, &mut state);
    assert!((o.force.x + kx * 1e-4).abs() < 1e-9, "{}", o.force.x);
    // Sliding: 20 mm asks for 2000 N, the grip gives mu m g.
    let o = at(0.02, 0.0, &mut state);
    assert!((o.force.x.abs() - mu * M * G).abs() < 1e-9, "{}", o.force.x);
    assert!(o.force.x < 0.0);
    // Off the plate (the axle 10 cm above it): no force, and the contact point follows.
    let lifted = M * G / k + 0.1;
    let o = at(0.2, lifted, &mut state);
    assert_eq!(o.force, Vector3::zeros());
    assert!(!o.engaged);
    // It lands 0.2 m further on: no horizontal force where it lands.
    let o = at(0.2, 0.0, &mut state);
    assert!(o.engaged);
    assert!(o.force.x.abs() < 1e-9, "{}", o.force.x);
    // Unloading it continuously while it holds 700 N sideways (2.45 J in its spring): the
    // stored energy has no jump at lift-off (each step changes it by at most the vertical
    // work of the step, 0.06 J).
    let mut state = vec![0.0, 0.0];
    let dx = 700.0 / kx;
    let mut last = at(dx, 0.0, &mut state).stored_energy_j;
    let n = 2000;
    for i in 1..=n {
        let dz = (M * G / k) * 1.2 * i as f64 / n as f64;
        let e = at(dx, dz, &mut state).stored_energy_j;
        assert!(
            (e - last).abs() < 0.1,
            "a jump of {} J at d_z = {dz}",
            e - last
        );
        last = e;
    }
}

/// A body that nothing holds in one of its motions has no static equilibrium: the error
/// names the body, the motion and the load-carrying elements on it (here a mass on a
/// spring with no vertical rate, whose horizontal rates hold it only sideways).
#[test]
fn a_body_held_by_nothing_is_named() {
    let mut spring = SpringDamper::vertical(0.0, 100.0);
    spring.stiffness_n_m = [K, K, 0.0];
    let mut mech = one_mass(Law::new(spring), ElementRole::SeatSuspension, G);
    mech.bodies[2].guide = Some(GuideSpec {
        parent: "world".into(),
        free_translations: vec![Vector3::x(), Vector3::y(), Vector3::z()],
        free_rotations: vec![],
    });
    let e = MultibodyModel::new(&mech, NonlinearEffects::default()).unwrap_err();
    let msg = e.to_string();
    assert!(
        msg.contains("no static equilibrium")
            && msg.contains("body 'mass' is free in z")
            && msg.contains("spring"),
        "{msg}"
    );
}

/// The bump rubber, a law added as one file (`src/elements/bump_rubber.rs`) and one line
/// (its entry in `laws!`): its force and energy by hand, no force before the gap, a
/// damping that never pulls; its declaration read from a truck file; and on the thesis
/// truck (two rubbers between chassis and front axle) the energy balance still closes.
#[test]
fn a_bump_rubber_added_as_one_file_and_one_line() {
    use truckride::elements::{BumpRubber, LawOptions};
    let toml: toml::Table = toml::from_str(
        "gap_m = 0.03\nforce_ref_n = 20000.0\ncompression_ref_m = 0.02\nexponent = 2.5\nc = 500.0",
    )
    .unwrap();
    let law = Law::parse("bump_rubber", &toml).unwrap();
    assert_eq!(law.name(), "bump_rubber");
    let rubber = BumpRubber {
        gap_m: 0.03,
        force_ref_n: 20000.0,
        compression_ref_m: 0.02,
        exponent: 2.5,
        damping_n_s_m: 500.0,
    };
    let at = |d: f64, v: f64| {
        law.evaluate(
            &LawInput {
                deflection: Vector3::new(0.0, 0.0, d),
                rate: Vector3::new(0.0, 0.0, v),
                ..LawInput::default()
            },
            &Vector3::zeros(),
            &LawOptions::default(),
            &mut [],
        )
    };
    // Before the gap: nothing. At 0.04 m of compression, 0.01 m into it.
    assert_eq!(at(-0.029, -1.0).force.z, 0.0);
    let f = at(-0.04, 0.0).force.z;
    let by_hand = 20000.0 * (0.01f64 / 0.02).powf(2.5);
    assert!(
        (f - by_hand).abs() < 1e-9 * by_hand,
        "{f} against {by_hand}"
    );
    // Its force is the energy's gradient (central difference).
    let h = 1e-7;
    let grad =
        -(at(-0.04 + h, 0.0).stored_energy_j - at(-0.04 - h, 0.0).stored_energy_j) / (2.0 * h);
    assert!((grad - f).abs() < 1e-5 * f, "{grad} against {f}");
    assert!((rubber.energy_j(0.01) - at(-0.04, 0.0).stored_energy_j).abs() < 1e-12);
    // Compressing it adds damping; leaving it fast, the damping never pulls.
    assert!((at(-0.04, -0.2).force.z - (f + 100.0)).abs() < 1e-9);
    assert_eq!(at(-0.04, 10.0).force.z, 0.0);
    // A truck file that names it: the thesis truck with two rubbers over the front axle.
    let dir = common::scratch("bump-rubber");
    let truck = common::copy_models(&dir);
    let mut text = std::fs::read_to_string(&truck).unwrap();
    for (side, y) in [("left", 0.45), ("right", -0.45)] {
        text += &format!(
            "\n[[element]]\nname = \"bump_rubber_front_{side}\"\ngroup = \"bump_rubber_front\"\nrole = \"end_stop\"\nlaw = \"bump_rubber\"\nparent = \"chassis\"\nchild = \"front_axle\"\nparent_point = [2.2, {y}, 0.95]\nchild_point = [2.2, {y}, 0.57]\ngap_m = 0.03\nforce_ref_n = 20000.0\ncompression_ref_m = 0.02\nexponent = 2.5\nc = 500.0\n"
        );
    }
    std::fs::write(&truck, text).unwrap();
    let d = truckride::vehicle::Description::load(&truck).unwrap();
    let t = d.truck(&truckride::vehicle::Variant::default()).unwrap();
    let model = MultibodyModel::from_truck(&t, NonlinearEffects::default()).unwrap();
    let r = run(
        &model,
        &Excitation::thesis_bump(t.wheelbase_m()),
        8.0,
        0.002,
    );
    let force = r
        .series
        .get("element.bump_rubber_front_left.force_n")
        .unwrap();
    assert!(
        force.iter().any(|f| f.abs() > 1000.0),
        "the rubber never touched"
    );
    let (residual, flow) = common::energy_balance(&r.series);
    assert!(residual < 0.01 * flow, "residual {residual} J of {flow} J");
}
