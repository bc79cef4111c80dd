//! The shipped descriptions as a person reads them: each truck is mirror-symmetric where
//! its names say so (every `_left` element the mirror of its `_right` one, every
//! `_driver` one of its `_codriver` one), and the 3D modes are named after the body, or
//! mirrored pair, that holds the largest share of their kinetic energy, computed here
//! from the mode shapes and the URDF's masses and inertias.

mod common;

use truckride::multibody::{MultibodyModel, NonlinearEffects};
use truckride::report::mode_names;
use truckride::vehicle::{Description, Truck, Variant};

fn trucks() -> Vec<(&'static str, Truck)> {
    ["models/truck.toml", "models/full-truck/truck.toml"]
        .into_iter()
        .map(|f| {
            let d = Description::load(&common::root().join(f)).unwrap();
            (f, d.truck(&Variant::default()).unwrap())
        })
        .collect()
}

/// Every element whose name has a side has its mirror: the same law and values, its
/// points mirrored across the vehicle's x-z plane (to 1 mm).
#[test]
fn sided_elements_mirror_each_other() {
    let sides = [("_left", "_right"), ("_driver", "_codriver")];
    for (file, t) in trucks() {
        let mut pairs = 0;
        for e in &t.elements {
            for (a, b) in sides {
                let Some(stem) = e.name.strip_suffix(a) else {
                    continue;
                };
                // `_codriver` ends with `_driver` too: the other side's name is whole.
                if a == "_driver" && e.name.ends_with(b) {
                    continue;
                }
                let other_name = format!("{stem}{b}");
                let other = t
                    .elements
                    .iter()
                    .find(|o| o.name == other_name)
                    .unwrap_or_else(|| panic!("{file}: {} has no {other_name}", e.name));
                let mirrored = |p: &nalgebra::Point3<f64>, q: &nalgebra::Point3<f64>| {
                    (p.x - q.x).abs() < 1e-3 && (p.y + q.y).abs() < 1e-3 && (p.z - q.z).abs() < 1e-3
                };
                assert!(
                    mirrored(&e.parent_point_m, &other.parent_point_m)
                        && mirrored(&e.child_point_m, &other.child_point_m),
                    "{file}: {} at {:?} / {:?} and {other_name} at {:?} / {:?} do not mirror",
                    e.name,
                    e.parent_point_m,
                    e.child_point_m,
                    other.parent_point_m,
                    other.child_point_m
                );
                assert_eq!(e.law.name(), other.law.name(), "{file}: {}", e.name);
                let values = |l: &truckride::elements::Law| {
                    l.fields().iter().map(|f| f.value).collect::<Vec<f64>>()
                };
                assert_eq!(values(&e.law), values(&other.law), "{file}: {}", e.name);
                pairs += 1;
            }
        }
        assert!(pairs >= 4, "{file}: {pairs} mirrored pairs");
    }
}

/// Each mode's name names the body (or mirrored pair) with the largest share of its
/// kinetic energy, by an energy computed here from the shape and the URDF's masses and
/// principal inertias; two modes of one mirrored pair are told apart by their phase; and
/// no mode is named after one side of a pair.
#[test]
fn modes_are_named_after_the_body_with_the_most_energy() {
    for (file, t) in trucks() {
        let model = MultibodyModel::from_truck(&t, NonlinearEffects::default()).unwrap();
        let modes = model.modes().unwrap();
        let names = mode_names::names(&modes);
        let pairs = mode_names::mirrored_pairs(&modes.bodies);
        assert!(!pairs.is_empty(), "{file}: the seats mirror each other");
        for (m, name) in modes.modes.iter().zip(&names) {
            // Kinetic energy per body: m |v|^2 + the rotations on the inertia's diagonal
            // in vehicle axes (the truck's links are not rotated at the design pose).
            let energy: Vec<f64> = modes
                .bodies
                .iter()
                .enumerate()
                .map(|(k, b)| {
                    let body = t.body(&b.name).unwrap();
                    let i = body
                        .vehicle_from_link
                        .rotation
                        .to_rotation_matrix()
                        .matrix()
                        * body.inertia_kg_m2
                        * body
                            .vehicle_from_link
                            .rotation
                            .to_rotation_matrix()
                            .matrix()
                            .transpose();
                    (0..3)
                        .map(|j| body.mass_kg * m.body_shape[6 * k + j].norm_sqr())
                        .sum::<f64>()
                        + (0..3)
                            .map(|j| i[(j, j)] * m.body_shape[6 * k + 3 + j].norm_sqr())
                            .sum::<f64>()
                })
                .collect();
            let total: f64 = energy.iter().sum();
            let paired = |k: usize| pairs.iter().any(|&(a, b)| a == k || b == k);
            let mut best = (String::new(), f64::NEG_INFINITY);
            for (k, e) in energy.iter().enumerate() {
                if !paired(k) && *e > best.1 {
                    best = (modes.bodies[k].name.clone(), *e);
                }
            }
            for &(a, b) in &pairs {
                if energy[a] + energy[b] > best.1 {
                    best = (
                        format!("pair {}", modes.bodies[a].name),
                        energy[a] + energy[b],
                    );
                }
            }
            let holder = mode_names::holder(m, &pairs, &[]);
            let named: Vec<&str> = holder
                .bodies()
                .iter()
                .map(|&k| modes.bodies[k].name.as_str())
                .collect();
            let expected = if best.0.starts_with("pair ") {
                best.0.trim_start_matches("pair ").to_string()
            } else {
                best.0.clone()
            };
            assert_eq!(
                named[0],
                expected,
                "{file}: '{name}' at {:.3} Hz: the most energy ({:.0} % of it) is in {}",
                m.undamped_hz,
                100.0 * best.1 / total,
                best.0
            );
            // One side of a pair is never a mode's name.
            for &(a, b) in &pairs {
                for k in [a, b] {
                    let side = modes.bodies[k].name.replace('_', " ");
                    assert!(
                        !name.starts_with(&side) || name == "frame torsion",
                        "{file}: '{name}' is named after one side of a pair"
                    );
                }
            }
        }
        // The lightly damped modes of a pair come in phase and in antiphase, never twice
        // under one name.
        for (i, a) in names.iter().enumerate() {
            if a.ends_with("in phase") || a.ends_with("in antiphase") {
                let twins = names
                    .iter()
                    .enumerate()
                    .filter(|(j, b)| {
                        *b == a && !modes.modes[*j].overdamped && !modes.modes[i].overdamped
                    })
                    .count();
                assert!(
                    twins <= 1 || modes.modes[i].overdamped,
                    "{file}: '{a}' {twins} times"
                );
            }
        }
        let frame_torsion = names.iter().filter(|n| *n == "frame torsion").count();
        let expected = if file.contains("full-truck") { 1 } else { 0 };
        assert_eq!(frame_torsion, expected, "{file}: {names:?}");
        eprintln!("{file}: {names:?}");
    }
}
