//! `truckride check`: the truck as truckride reads it. Its mass against the URDF's own
//! masses (read here with an XML parser, not truckride's reader), its axle loads against
//! statics (they carry the weight; on two axles each is the lever rule about the CG), the
//! warnings it gives on the shipped trucks (one, the thesis truck's soft cab locator) and
//! on a truck made wrong, with their thresholds.

mod common;

use serde_json::Value;

const TRUCKS: [&str; 4] = [
    "models/truck.toml",
    "models/truck-3axle.toml",
    "models/full-truck/truck.toml",
    "models/tractor-6x4/truck.toml",
];

fn check_json(args: &[&str]) -> Value {
    let mut all = vec!["check", "--json"];
    all.extend_from_slice(args);
    let (code, stdout, stderr) = common::truckride_in(&common::root(), &all);
    assert_eq!(code, 0, "{stderr}");
    serde_json::from_str(&stdout).unwrap()
}

/// The URDF's links that move (not `world`, not a plate): mass, kg, and CG x, m, by the
/// links' inertial origins and their joints' origins (the shipped URDFs do not rotate).
fn urdf_masses(truck_file: &str) -> Vec<(String, f64, f64)> {
    let truck: toml::Table = std::fs::read_to_string(common::root().join(truck_file))
        .unwrap()
        .parse()
        .unwrap();
    let dir = common::root().join(truck_file);
    let urdf = dir.parent().unwrap().join(truck["urdf"].as_str().unwrap());
    let text = std::fs::read_to_string(urdf).unwrap();
    let doc = roxmltree::Document::parse(&text).unwrap();
    let xyz = |n: roxmltree::Node| -> [f64; 3] {
        let v: Vec<f64> = n
            .attribute("xyz")
            .unwrap_or("0 0 0")
            .split_whitespace()
            .map(|s| s.parse().unwrap())
            .collect();
        [v[0], v[1], v[2]]
    };
    let joints: Vec<(String, String, f64)> = doc
        .descendants()
        .filter(|n| n.has_tag_name("joint"))
        .map(|j| {
            let child = j.children().find(|c| c.has_tag_name("child")).unwrap();
            let parent = j.children().find(|c| c.has_tag_name("parent")).unwrap();
            let origin = j.children().find(|c| c.has_tag_name("origin"));
            (
                child.attribute("link").unwrap().to_string(),
                parent.attribute("link").unwrap().to_string(),
                origin.map_or(0.0, |o| xyz(o)[0]),
            )
        })
        .collect();
    let origin_x = |link: &str| -> f64 {
        let mut x = 0.0;
        let mut at = link.to_string();
        while let Some((_, parent, dx)) = joints.iter().find(|j| j.0 == at) {
            x += dx;
            at = parent.clone();
        }
        x
    };
    doc.descendants()
        .filter(|n| n.has_tag_name("link"))
        .filter_map(|l| {
            let name = l.attribute("name")?.to_string();
            if name == "world" || name.starts_with("plate_") {
                return None;
            }
            let inertial = l.children().find(|c| c.has_tag_name("inertial"))?;
            let mass: f64 = inertial
                .children()
                .find(|c| c.has_tag_name("mass"))?
                .attribute("value")?
                .parse()
                .ok()?;
            let cg_x = inertial
                .children()
                .find(|c| c.has_tag_name("origin"))
                .map_or(0.0, |o| xyz(o)[0]);
            Some((name.clone(), mass, origin_x(&name) + cg_x))
        })
        .collect()
}

/// Total mass, kg, and CG x, m, of links (name, mass, CG x).
fn mass_and_cg_x(links: &[(String, f64, f64)]) -> (f64, f64) {
    let mass: f64 = links.iter().map(|l| l.1).sum();
    (mass, links.iter().map(|l| l.1 * l.2).sum::<f64>() / mass)
}

#[test]
fn the_mass_and_the_axle_loads_are_the_urdfs_and_statics() {
    for truck in TRUCKS {
        let c = check_json(&["--truck", truck]);
        let links = urdf_masses(truck);
        let (mass, cg_x) = mass_and_cg_x(&links);
        let got = c["mass_kg"].as_f64().unwrap();
        assert!(
            (got - mass).abs() < 1e-9 * mass,
            "{truck}: {got} kg against {mass}"
        );
        let got_x = c["cg_m"][0].as_f64().unwrap();
        assert!(
            (got_x - cg_x).abs() < 1e-9,
            "{truck}: CG x {got_x} against {cg_x}"
        );
        // The tyres carry the weight.
        let loads = c["axle_loads_n"].as_object().unwrap();
        let total: f64 = loads.values().map(|v| v.as_f64().unwrap()).sum();
        let weight = mass * 9.81;
        assert!(
            (total - weight).abs() < 1e-6 * weight,
            "{truck}: the axles carry {total} N of {weight}"
        );
        // The thesis truck holds its cab fore and aft by a locator kept soft so that the
        // reduction to the half truck stays exact (models/truck.toml says so): its cab's
        // fore-aft mode, 0.28 Hz, is below the check's 0.3 Hz, and the check says so. No
        // other shipped truck gets a warning.
        let warnings: Vec<&str> = c["warnings"]
            .as_array()
            .unwrap()
            .iter()
            .map(|w| w.as_str().unwrap())
            .collect();
        if truck == "models/truck.toml" {
            assert_eq!(warnings.len(), 1, "{warnings:?}");
            assert!(
                warnings[0].contains("'cabin fore-aft' is at 0.278 Hz, outside 0.3-100 Hz"),
                "{warnings:?}"
            );
        } else {
            assert!(warnings.is_empty(), "{truck}: {warnings:?}");
        }
        for key in ["elements", "bodies"] {
            assert!(!c[key].as_array().unwrap().is_empty(), "{truck}: {key}");
        }
        for model in ["linear", "multibody"] {
            assert!(!c["modes"][model].as_array().unwrap().is_empty(), "{truck}");
        }
    }
}

/// On two axles the loads follow from the moment balance about the CG: the front axle
/// carries `W (x_cg - x_rear) / (x_front - x_rear)`, at its tyres' points.
#[test]
fn on_two_axles_each_load_is_the_lever_rule() {
    for truck in ["models/truck.toml", "models/full-truck/truck.toml"] {
        let c = check_json(&["--truck", truck]);
        let links = urdf_masses(truck);
        let (mass, cg_x) = mass_and_cg_x(&links);
        let x = |axle: &str| {
            links
                .iter()
                .find(|l| l.0 == format!("{axle}_axle"))
                .unwrap()
                .2
        };
        let (front, rear) = (x("front"), x("rear"));
        let expected = mass * 9.81 * (cg_x - rear) / (front - rear);
        let got = c["axle_loads_n"]["front"].as_f64().unwrap();
        assert!(
            (got - expected).abs() < 1e-6 * expected,
            "{truck}: front axle {got} N against the lever rule's {expected}"
        );
    }
}

/// A seat spring 100 times too soft puts the seat mode below 0.3 Hz: the check says so,
/// with the threshold, in text (stderr) and in the JSON's warnings.
#[test]
fn a_mode_below_its_threshold_is_a_warning() {
    let c = check_json(&["--set", "seat.k=100"]);
    let w: Vec<&str> = c["warnings"]
        .as_array()
        .unwrap()
        .iter()
        .map(|w| w.as_str().unwrap())
        .collect();
    assert!(w.iter().any(|w| w.contains("outside 0.3-100 Hz")), "{w:?}");
    let (code, _, stderr) =
        common::truckride_in(&common::root(), &["check", "--set", "seat.k=100"]);
    assert_eq!(code, 0);
    assert!(
        stderr.contains("warning: ") && stderr.contains("outside 0.3-100 Hz"),
        "{stderr}"
    );
}
