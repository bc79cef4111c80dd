//! The co-simulation library without a master: the model description's variables are
//! the run's channels, the parameters' starts are the truck's values, and an instance
//! keeps FMI's lifecycle (outputs before the first step, parameters fixed after
//! initialisation, reset, time).

mod common;

use std::path::{Path, PathBuf};

use truckride::cosim::{CoSimConfig, FmiVersion, Instance, Phase, export_fmu};
use truckride::multibody::NonlinearEffects;
use truckride::rig::RigMode;
use truckride::run::run_scene;
use truckride::scene::{ModelKind, Scene};

fn config() -> CoSimConfig {
    CoSimConfig {
        truck: common::root().join("models/truck.toml"),
        preset: "table-4.2".into(),
        scenario: Some(1),
        set: vec!["seat.c=1200".into()],
        rig: RigMode::Ideal,
        time_step_s: 0.002,
        multibody: NonlinearEffects::default(),
    }
}

/// The FMU library `cargo build` put beside the binary (the export checks and copies it).
fn library() -> PathBuf {
    let bin = Path::new(env!("CARGO_BIN_EXE_truckride"));
    let dir = bin.parent().unwrap();
    [
        dir.join("libtruckride_fmu.so"),
        dir.join("deps/libtruckride_fmu.so"),
    ]
    .into_iter()
    .filter_map(|p| Some((std::fs::metadata(&p).ok()?.modified().ok()?, p)))
    .max()
    .expect("the FMU library is built with the tests")
    .1
}

/// Exports the FMU and unpacks it into `dir`; the resources folder.
fn unpacked(dir: &Path, version: FmiVersion) -> (PathBuf, String) {
    let exported = export_fmu(version, config(), &library()).unwrap();
    let mut zip = zip::ZipArchive::new(std::io::Cursor::new(exported.bytes)).unwrap();
    zip.extract(dir).unwrap();
    let xml = std::fs::read_to_string(dir.join("modelDescription.xml")).unwrap();
    (dir.join("resources"), xml)
}

/// Every output is a channel `run --csv` writes for the 3D truck (without `multibody.`),
/// and every such channel is an output or an input; value references are unique; each
/// parameter starts at the truck's value (the export's `--set` included).
#[test]
fn the_description_declares_the_runs_channels_and_the_trucks_values() {
    let dir = common::scratch("cosim-description");
    for version in [FmiVersion::Two, FmiVersion::Three] {
        let (_, xml) = unpacked(&dir, version);
        let doc = roxmltree::Document::parse(&xml).unwrap();
        let tag = match version {
            FmiVersion::Two => "ScalarVariable",
            FmiVersion::Three => "",
        };
        let variables: Vec<roxmltree::Node> = doc
            .descendants()
            .filter(|n| n.attribute("valueReference").is_some() && n.has_attribute("causality"))
            .filter(|n| tag.is_empty() || n.tag_name().name() == tag)
            .collect();
        let mut refs: Vec<&str> = variables
            .iter()
            .map(|n| n.attribute("valueReference").unwrap())
            .collect();
        refs.sort();
        refs.dedup();
        assert_eq!(refs.len(), variables.len(), "value references are unique");
        let named = |c: &str| -> Vec<String> {
            variables
                .iter()
                .filter(|n| n.attribute("causality") == Some(c))
                .map(|n| n.attribute("name").unwrap().to_string())
                .collect()
        };
        let (outputs, inputs) = (named("output"), named("input"));
        let scene = Scene::load(&common::scene_path("bump-10kmh.toml")).unwrap();
        let run = run_scene(&scene, &common::description(), &[ModelKind::Multibody]).unwrap();
        let channels: Vec<String> = run.models[0]
            .series
            .channels
            .iter()
            .map(|c| c.name.clone())
            .collect();
        let mut declared: Vec<String> = outputs.iter().chain(&inputs).cloned().collect();
        declared.sort();
        let mut expected = channels.clone();
        expected.sort();
        assert_eq!(declared, expected, "{version:?}");
        assert_eq!(inputs.len(), 8);
        // The seat's damping starts at the export's --set, a mount's at the scenario's.
        let start = |name: &str| -> f64 {
            let v = variables
                .iter()
                .find(|n| n.attribute("name") == Some(name))
                .unwrap();
            let holder = match version {
                FmiVersion::Two => v.first_element_child().unwrap(),
                FmiVersion::Three => *v,
            };
            holder.attribute("start").unwrap().parse().unwrap()
        };
        assert_eq!(start("seat.c"), 1200.0);
        let truck = common::truck("table-4.2", Some(1), &[]);
        let k = truck
            .group("cabin_mount_front")
            .next()
            .unwrap()
            .law
            .fields();
        let k = k.iter().find(|f| f.name == "k").unwrap().value;
        assert_eq!(start("cabin_mount_front.k"), k);
    }
}

/// Before the first step the outputs are the run's first sample (the reading of the
/// first physics step of the inputs as they are); parameters are fixed once
/// initialisation ends; time counts the steps; reset puts every parameter back.
#[test]
fn an_instance_keeps_the_lifecycle() {
    let dir = common::scratch("cosim-lifecycle");
    let (resources, _) = unpacked(&dir, FmiVersion::Two);
    let mut i = Instance::instantiate(&resources).unwrap();
    let vr = |i: &Instance, n: &str| i.variables().reference(n).unwrap();
    let seat_c = vr(&i, "seat.c");
    let seat = vr(&i, "seat.acceleration_m_s2");
    let tyre = vr(&i, "tyre.tyre_front_left.load_n");
    let time = vr(&i, "time");
    i.set_real(seat_c, 900.0).unwrap();
    i.enter_initialisation().unwrap();
    i.exit_initialisation().unwrap();
    assert_eq!(i.phase(), Phase::Stepping);
    let err = i.set_real(seat_c, 1000.0).unwrap_err().to_string();
    assert!(err.contains("the parameter seat.c is set only"), "{err}");
    // The run of the same truck at rest: its first sample.
    let mut scene = Scene::load(&common::scene_path("bump-10kmh.toml")).unwrap();
    scene.variant.overrides =
        vec![truckride::vehicle::Override::parse("seat.c=900", "test").unwrap()];
    scene.variant.scenario = Some(1);
    scene.duration_s = 0.6;
    let run = run_scene(&scene, &common::description(), &[ModelKind::Multibody]).unwrap();
    let series = &run.models[0].series;
    let load0 = series.get("tyre.tyre_front_left.load_n").unwrap()[0];
    assert_eq!(i.get_real(tyre).unwrap(), load0);
    assert_eq!(
        i.get_real(seat).unwrap(),
        series.get("seat.acceleration_m_s2").unwrap()[0]
    );
    assert!(load0 > 10_000.0, "the tyre carries the truck ({load0} N)");
    for k in 0..5 {
        i.do_step(k as f64 * 0.004, 0.004).unwrap();
    }
    assert!((i.get_real(time).unwrap() - 0.02).abs() < 1e-15);
    let err = i.do_step(0.0, 0.004).unwrap_err().to_string();
    assert!(err.contains("the instance is at 0.02"), "{err}");
    i.reset();
    assert_eq!(i.phase(), Phase::Instantiated);
    assert_eq!(i.get_real(seat_c).unwrap(), 1200.0);
    assert_eq!(i.get_real(time).unwrap(), 0.0);
}
