//! The 7-DOF half truck against the thesis' own tables (Tables 4.2, 4.4, 4.5 and 5.2)
//! and the errata of its printed matrices.

mod common;

use common::{half_truck, relative_error};
use truckride::excitation::Excitation;
use truckride::linear::HalfTruckDof;

/// Table 4.2: the parameters derived from the full-truck description are the thesis'.
#[test]
fn table_4_2_parameters_are_derived_from_the_description() {
    let p = half_truck("table-4.2", None, &[]).parameters.unwrap();
    let close = |a: f64, b: f64| (a - b).abs() < 1e-9 * b.abs().max(1.0);
    for (got, want, name) in [
        (p.m1_kg, 225.0, "m1"),
        (p.m2_kg, 225.0, "m2"),
        (p.m3_kg, 1044.0, "m3"),
        (p.m4_kg, 500.0, "m4"),
        (p.m5_kg, 100.0, "m5"),
        (p.i3_kg_m2, 1496.0, "I3"),
        (p.i4_kg_m2, 193.0, "I4"),
        (p.l1_m, 2.323, "L1"),
        (p.l2_m, 1.160, "L2"),
        (p.l3_m, 1.875, "L3"),
        (p.l4_m, 0.402, "L4"),
    ] {
        assert!(close(got, want), "{name}: derived {got}, Table 4.2 {want}");
    }
    let k = [900e3, 900e3, 170e3, 250e3, 180e3, 60e3, 10e3];
    let c = [2000.0, 2000.0, 7500.0, 7500.0, 6000.0, 2000.0, 2000.0];
    for i in 0..7 {
        assert!(
            close(p.k_n_m[i], k[i]),
            "k{}: {} vs {}",
            i + 1,
            p.k_n_m[i],
            k[i]
        );
        assert!(
            close(p.c_n_s_m[i], c[i]),
            "c{}: {} vs {}",
            i + 1,
            p.c_n_s_m[i],
            c[i]
        );
    }
}

/// The MATLAB listing of Section 2.2.2 as a preset.
#[test]
fn matlab_listing_preset_has_the_listing_values() {
    let p = half_truck("matlab-listing", None, &[]).parameters.unwrap();
    assert_eq!(p.m3_kg, 2089.0 / 2.0);
    assert_eq!(p.i3_kg_m2, 2993.0 / 2.0);
    assert_eq!(p.m5_kg, 125.0);
    assert_eq!(p.k_n_m[2], 250_000.0);
    assert_eq!(p.c_n_s_m[6], 100.0);
}

/// Table 4.4: seat damped natural frequency of the twelve design scenarios.
#[test]
fn table_4_4_seat_damped_frequency_of_every_scenario() {
    let table = [
        1.45, 1.42, 1.41, 1.41, 1.42, 1.43, 1.26, 1.27, 1.15, 1.15, 1.05, 1.07,
    ];
    for (i, want) in table.iter().enumerate() {
        let n = i as u32 + 1;
        let got = half_truck("table-4.2", Some(n), &[])
            .modes()
            .unwrap()
            .seat_damped_hz()
            .unwrap();
        assert!(
            (got - want).abs() <= 0.01,
            "scenario {n}: {got:.4} Hz, Table 4.4 {want} Hz"
        );
    }
}

/// Table 4.5: k5 = k6 swept from 90 to 30 kN/m.
#[test]
fn table_4_5_seat_damped_frequency_against_cabin_mount_rate() {
    let table = [
        (90_000, 1.58),
        (80_000, 1.54),
        (70_000, 1.49),
        (60_000, 1.43),
        (50_000, 1.36),
        (40_000, 1.26),
        (30_000, 1.13),
    ];
    for (k, want) in table {
        let front = format!("cabin_mount_front.k={k}");
        let rear = format!("cabin_mount_rear.k={k}");
        let got = half_truck("table-4.2", None, &[&front, &rear])
            .modes()
            .unwrap()
            .seat_damped_hz()
            .unwrap();
        assert!(
            (got - want).abs() <= 0.01,
            "k5 = k6 = {k}: {got:.4} Hz, Table 4.5 {want} Hz"
        );
    }
}

/// Section 2.2.2: "the natural frequency of the seat mass is found around 1.25 Hz".
#[test]
fn matlab_listing_seat_mode_near_1_25_hz() {
    let got = half_truck("matlab-listing", None, &[])
        .modes()
        .unwrap()
        .seat_damped_hz()
        .unwrap();
    assert!((got - 1.25).abs() <= 0.01, "{got:.4} Hz");
}

/// Scenario 6 as printed (k6 = 6000 N/m) does not give Table 4.4's 1.43 Hz: the
/// erratum the scenario file corrects.
#[test]
fn scenario_6_as_printed_would_miss_table_4_4() {
    let printed = half_truck("table-4.2", Some(6), &["cabin_mount_rear.k=6000"]);
    let modes = printed.modes().unwrap();
    // So soft a rear mount leaves no lightly damped seat mode at all: the mode that moves
    // the seat most is slow (below 1 Hz) and damped beyond zeta = 0.5.
    assert_eq!(modes.seat_damped_hz(), None);
    let seat_most = modes
        .modes
        .iter()
        .filter(|m| !m.overdamped)
        .max_by(|a, b| a.seat_energy_fraction.total_cmp(&b.seat_energy_fraction))
        .unwrap();
    assert!(
        seat_most.damped_hz < 1.0 && seat_most.damping_ratio > 0.5,
        "{seat_most:?}"
    );
}

fn bump_seat_rms(scenario: u32) -> f64 {
    let model = half_truck("table-4.2", Some(scenario), &[]);
    let ex = Excitation::thesis_bump(model.wheelbase_m);
    let plates = ex.sample(&Default::default(), 1e-3, 10_001);
    let r = model
        .simulate(&truckride::run::road_samples(&plates))
        .unwrap();
    truckride::dsp::rms(&r.acceleration(HalfTruckDof::Seat))
}

/// Table 5.2: seat r.m.s. acceleration over the thesis bump, as a ratio to scenario 1
/// (the thesis does not state its averaging window; the ratios do not depend on it once
/// the response has decayed). Scenario 12 is the lowest.
#[test]
fn table_5_2_bump_rms_ratios_and_scenario_12_best() {
    let table = [
        1.8356, 1.9373, 1.9103, 1.8948, 1.9020, 1.9263, 1.5840, 1.5870, 1.3641, 1.3578, 1.3138,
        1.2526,
    ];
    let rms: Vec<f64> = (1..=12).map(bump_seat_rms).collect();
    for i in 0..12 {
        let ratio = rms[i] / rms[0];
        let want = table[i] / table[0];
        assert!(
            relative_error(ratio, want) <= 0.03,
            "scenario {}: ratio {ratio:.4}, Table 5.2 {want:.4}",
            i + 1
        );
    }
    let best = (0..12).min_by(|a, b| rms[*a].total_cmp(&rms[*b])).unwrap();
    assert_eq!(best + 1, 12, "lowest seat r.m.s.: scenario {}", best + 1);
}
