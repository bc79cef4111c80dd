//! The studies' streamed linear responses (modal coordinates, designs stepped together)
//! against the stored dense response of `HalfTruck::simulate`, read the way a single run
//! reads it.

mod common;

use truckride::comfort::{self, Weighting};
use truckride::dsp::{peak_abs, rms};
use truckride::linear::{
    HalfTruck, HalfTruckDof, LANES, RoadSamples, StudyResponse, StudyRoad, study_responses,
};
use truckride::run::road_samples;
use truckride::scene::Scene;

fn bump_road() -> RoadSamples {
    let scene = Scene::load(&common::root().join("scenes/bump-10kmh.toml")).unwrap();
    let truck = scene.truck(&common::description()).unwrap();
    let ex = scene.excitation(&truck, scene.output_step_s()).unwrap();
    road_samples(&ex.sample(
        &truckride::vehicle::Plates::default(),
        scene.output_step_s(),
        scene.output_samples(),
    ))
}

fn mounts(h: &HalfTruck) -> Vec<usize> {
    ["cabin_mount_front", "cabin_mount_rear", "tyre_front"]
        .iter()
        .map(|g| h.element_index(g).unwrap())
        .collect()
}

/// The dense reference: the stored response, weighted and read.
fn dense(h: &HalfTruck, road: &RoadSamples, elements: &[usize]) -> (f64, f64, Vec<f64>) {
    let r = h.simulate(road).unwrap();
    let seat = r.acceleration(HalfTruckDof::Seat);
    let w = comfort::weighted(&seat, Weighting::Wk, 1.0 / road.step_s).unwrap();
    let peaks = elements
        .iter()
        .map(|&i| peak_abs(&r.deflection(i)))
        .collect();
    (rms(&w), rms(&seat), peaks)
}

fn assert_close(s: &StudyResponse, d: &(f64, f64, Vec<f64>), what: &str, tol: f64) {
    let rel = |a: f64, b: f64| common::relative_error(a, b);
    assert!(
        rel(s.seat_a_w_m_s2, d.0) < tol,
        "{what}: a_w {} against {}",
        s.seat_a_w_m_s2,
        d.0
    );
    assert!(
        rel(s.seat_rms_m_s2, d.1) < tol,
        "{what}: r.m.s. {} against {}",
        s.seat_rms_m_s2,
        d.1
    );
    for (a, b) in s.peak_deflection_m.iter().zip(&d.2) {
        assert!(rel(*a, *b) < tol, "{what}: peak deflection {a} against {b}");
    }
}

/// Designs across the thesis' range, stepped together (more than one vector of lanes,
/// one design overdamped at the mounts), each equal to its dense run within 1e-9, and
/// stepped in modal coordinates.
#[test]
fn streamed_designs_equal_their_dense_runs() {
    let base = common::half_truck("table-4.2", None, &[]);
    let road = bump_road();
    let study = StudyRoad::new(road.clone()).unwrap();
    let mut designs = Vec::new();
    for (k, c) in [
        (20000.0, 500.0),
        (60000.0, 2000.0),
        (180000.0, 6000.0),
        (200000.0, 10000.0),
        (40000.0, 3000.0),
        (20000.0, 60000.0),
        (30000.0, 1000.0),
        (90000.0, 500.0),
        (120000.0, 8000.0),
        (50000.0, 4000.0),
    ] {
        designs.push(
            base.with_element("cabin_mount_front", k, c)
                .unwrap()
                .with_element("cabin_mount_rear", k, c)
                .unwrap(),
        );
    }
    assert!(designs.len() > LANES);
    let elements = mounts(&base);
    let refs: Vec<&HalfTruck> = designs.iter().collect();
    let streamed = study_responses(&refs, &study, &elements);
    for (i, (h, s)) in designs.iter().zip(&streamed).enumerate() {
        let s = s.as_ref().unwrap();
        assert!(s.modal, "design {i} was not stepped in modal coordinates");
        assert_close(s, &dense(h, &road, &elements), &format!("design {i}"), 1e-9);
        assert_eq!(
            s.modes.as_ref().unwrap().seat_damped_hz(),
            h.modes().unwrap().seat_damped_hz()
        );
    }
    // The overdamped design has real modes; the sweep's designs differ from each other.
    let overdamped = designs[5].modes().unwrap();
    assert!(overdamped.modes.iter().any(|m| m.overdamped));
    let a: Vec<f64> = streamed
        .iter()
        .map(|s| s.as_ref().unwrap().seat_a_w_m_s2)
        .collect();
    assert!((a[0] - a[2]).abs() > 1e-3 * a[2], "{a:?}");
}

/// A road that starts off zero (the first-order hold's start term) and rises linearly
/// between samples: the modal step is still the dense one.
#[test]
fn a_road_that_does_not_start_at_zero() {
    let h = common::half_truck("table-4.2", None, &[]);
    let step_s = 0.002;
    let n = 2500;
    let road = RoadSamples {
        step_s,
        displacement_m: (0..n)
            .map(|i| {
                let t = i as f64 * step_s;
                vec![0.01 + 0.02 * (7.0 * t).sin(), 0.005 * (3.0 * t).cos()]
            })
            .collect(),
        velocity_m_s: (0..n)
            .map(|i| {
                let t = i as f64 * step_s;
                vec![0.14 * (7.0 * t).cos(), -0.015 * (3.0 * t).sin()]
            })
            .collect(),
    };
    let elements = mounts(&h);
    let s = study_responses(&[&h], &StudyRoad::new(road.clone()).unwrap(), &elements);
    let s = s[0].as_ref().unwrap();
    assert!(s.modal);
    assert_close(s, &dense(&h, &road, &elements), "offset road", 1e-9);
}

/// Elements that are not there, or too many of them, are refused for every design.
#[test]
fn bad_element_requests_are_refused() {
    let h = common::half_truck("table-4.2", None, &[]);
    let road = StudyRoad::new(bump_road()).unwrap();
    let n = h.elements.len();
    for (elements, needle) in [(vec![n], "has"), (vec![0, 1, 2, 3, 4], "at most")] {
        let r = study_responses(&[&h, &h], &road, &elements);
        assert_eq!(r.len(), 2);
        for x in r {
            let e = x.unwrap_err().to_string();
            assert!(e.contains(needle), "{e}");
        }
    }
}
