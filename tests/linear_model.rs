//! Properties of the half-truck model that a wrong model would break: matrix symmetry
//! and definiteness, the thesis' equations of motion (with its errata), static limits,
//! and the time response against the frequency response.

mod common;

use common::half_truck;
use nalgebra::SMatrix;
use truckride::excitation::{Excitation, TimeSignal};
use truckride::linear::{FrfOutput, HalfTruckDof, Quantity, RoadInput};
use truckride::vehicle::{Plate, Plates};

#[test]
fn matrices_are_symmetric_and_stiffness_positive_definite() {
    for n in 1..=12 {
        let m = half_truck("table-4.2", Some(n), &[]);
        for mat in [&m.mass, &m.damping, &m.stiffness] {
            assert!((mat - mat.transpose()).amax() < 1e-9 * mat.amax());
        }
        let eig = m.stiffness.symmetric_eigen().eigenvalues;
        assert!(eig.min() > 0.0, "scenario {n}: K eigenvalues {eig:?}");
        assert!(m.mass.cholesky().is_some());
    }
}

/// K and C written out from the thesis' equations of motion (eq. 2), with the errata of
/// the note: matrices 5 and 6 print the (th3, x4) entry of K with the wrong sign and the
/// (th3, th4) entries as sums; the th4 equation's `x4 (k5 - k6 L4)` is `x4 (k5 L2 - k6 L4)`.
#[test]
fn matrices_equal_the_thesis_equations_of_motion() {
    let m = half_truck("table-4.2", Some(3), &[]);
    let p = m.parameters.unwrap();
    let (l1, l2, l3, l4) = (p.l1_m, p.l2_m, p.l3_m, p.l4_m);
    let build = |v: [f64; 7]| {
        let [a1, a2, a3, a4, a5, a6, a7] = v;
        SMatrix::<f64, 7, 7>::from_row_slice(&[
            a1 + a3,
            0.0,
            -a3,
            -a3 * l1,
            0.0,
            0.0,
            0.0,
            0.0,
            a2 + a4,
            -a4,
            a4 * l3,
            0.0,
            0.0,
            0.0,
            -a3,
            -a4,
            a3 + a4 + a5 + a6,
            a3 * l1 - a4 * l3 + a5 * (l1 + l2) + a6 * (l1 - l4),
            -(a5 + a6),
            a6 * l4 - a5 * l2,
            0.0,
            -a3 * l1,
            a4 * l3,
            a3 * l1 - a4 * l3 + a5 * (l1 + l2) + a6 * (l1 - l4),
            a3 * l1 * l1 + a4 * l3 * l3 + a5 * (l1 + l2).powi(2) + a6 * (l1 - l4).powi(2),
            -(a5 * (l1 + l2) + a6 * (l1 - l4)),
            -a5 * l2 * (l1 + l2) + a6 * l4 * (l1 - l4),
            0.0,
            0.0,
            0.0,
            -(a5 + a6),
            -(a5 * (l1 + l2) + a6 * (l1 - l4)),
            a5 + a6 + a7,
            a5 * l2 - a6 * l4,
            -a7,
            0.0,
            0.0,
            a6 * l4 - a5 * l2,
            -a5 * l2 * (l1 + l2) + a6 * l4 * (l1 - l4),
            a5 * l2 - a6 * l4,
            a5 * l2 * l2 + a6 * l4 * l4,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
            -a7,
            0.0,
            a7,
        ])
    };
    let k = build(p.k_n_m);
    let c = build(p.c_n_s_m);
    assert!(
        (k - &m.stiffness).amax() < 1e-6,
        "K differs:\n{k}\n{}",
        m.stiffness
    );
    assert!((c - &m.damping).amax() < 1e-9, "C differs");
    // The erratum: K(th3, x4) is negative.
    assert!(m.stiffness[(3, 4)] < 0.0);
}

/// At zero frequency every body follows the road: transmissibility 1, phase 0.
#[test]
fn transmissibility_tends_to_one_at_low_frequency() {
    let m = half_truck("table-4.2", Some(1), &[]);
    for dof in [
        HalfTruckDof::Seat,
        HalfTruckDof::CabinBounce,
        HalfTruckDof::ChassisBounce,
    ] {
        let h = m
            .frequency_response(
                RoadInput::InPhase,
                FrfOutput::Dof(dof),
                Quantity::Displacement,
                &[1e-4],
            )
            .unwrap()[0];
        assert!((h.norm() - 1.0).abs() < 1e-6, "{dof:?}: |H| = {}", h.norm());
        assert!(h.arg().abs() < 1e-4);
    }
}

/// The static loads carry the weight: the tyres together hold the half truck.
#[test]
fn static_tyre_loads_sum_to_the_weight() {
    let m = half_truck("table-4.2", Some(1), &[]);
    let p = m.parameters.unwrap();
    let weight = (p.m1_kg + p.m2_kg + p.m3_kg + p.m4_kg + p.m5_kg) * 9.81;
    let tyres: f64 = m
        .elements
        .iter()
        .zip(&m.static_force_n)
        .filter(|(e, _)| e.is_tyre)
        .map(|(_, f)| f)
        .sum();
    assert!(
        (tyres - weight).abs() < 1e-6 * weight,
        "{tyres} N vs {weight} N"
    );
    // The seat spring carries the seat.
    let seat = m.element_index("seat").unwrap();
    assert!((m.static_force_n[seat] - p.m5_kg * 9.81).abs() < 1e-6);
}

/// A sine on the plates: after the transient has died, the exactly discretised time
/// response has the FRF's amplitude and phase (within 0.1 %).
#[test]
fn sine_response_settles_to_the_frf() {
    let m = half_truck("table-4.2", Some(12), &[]);
    for (f_hz, input, plates) in [
        (1.3, RoadInput::InPhase, Plates::default().iter().collect()),
        (
            4.7,
            RoadInput::Axle(0),
            vec![Plate::FRONT_LEFT, Plate::FRONT_RIGHT],
        ),
    ] {
        let amp = 0.01;
        let ex = Excitation::signal(
            TimeSignal::Sine {
                amplitude_m: amp,
                frequency_hz: f_hz,
                phase_rad: 0.0,
                start_s: 0.0,
                taper_s: 0.0,
            },
            &plates,
        );
        let dt = 1e-3;
        let n = 60_001;
        let r = m
            .simulate(&truckride::run::road_samples(&ex.sample(
                &Plates::default(),
                dt,
                n,
            )))
            .unwrap();
        let acc = r.acceleration(HalfTruckDof::Seat);
        // Fit a sin + b cos over the last 20 whole periods.
        let periods = 20.0;
        let samples = (periods / f_hz / dt).round() as usize;
        let w = std::f64::consts::TAU * f_hz;
        let (mut ss, mut sc) = (0.0, 0.0);
        for (i, a) in acc.iter().enumerate().skip(n - samples) {
            let t = i as f64 * dt;
            ss += a * (w * t).sin();
            sc += a * (w * t).cos();
        }
        let (a, b) = (2.0 * ss / samples as f64, 2.0 * sc / samples as f64);
        // amp sin(wt) drives |H| amp sin(wt + arg H) = amp (Re H sin wt + Im H cos wt).
        let got = nalgebra::Complex::new(a, b);
        let h = m
            .frequency_response(
                input,
                FrfOutput::Dof(HalfTruckDof::Seat),
                Quantity::Acceleration,
                &[f_hz],
            )
            .unwrap()[0]
            * amp;
        let want = h;
        let err = (got - want).norm() / want.norm();
        assert!(
            err < 1e-3,
            "{f_hz} Hz: time {got}, FRF {want}, error {err:.2e}"
        );
    }
}
