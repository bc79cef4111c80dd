//! The rerun recording, read back with rerun's own decoder: entity paths, row counts,
//! both models' seat series, and a complete file.

mod common;

use std::collections::BTreeMap;

use rerun::external::re_log_encoding::DecoderApp;
use rerun::log::{Chunk, LogMsg};
use truckride::recording::{self, RecordingOptions};
use truckride::run::run_scene;
use truckride::scene::{ModelKind, Scene};

/// Rows per entity of the recording store, and whether the blueprint was activated.
fn decode(path: &std::path::Path) -> (BTreeMap<String, usize>, bool) {
    let file = std::fs::File::open(path).unwrap();
    let mut rows = BTreeMap::new();
    let mut activated = false;
    for msg in DecoderApp::decode_eager(std::io::BufReader::new(file)).expect("an rrd file") {
        match msg.expect("every message decodes") {
            LogMsg::ArrowMsg(store, arrow) => {
                if store.kind() != rerun::StoreKind::Recording {
                    continue;
                }
                let chunk = Chunk::from_arrow_msg(&arrow).unwrap();
                let path = chunk.entity_path().to_string();
                let path = path.trim_start_matches('/').to_string();
                *rows.entry(path).or_insert(0) += chunk.num_rows();
            }
            LogMsg::BlueprintActivationCommand(_) => activated = true,
            LogMsg::SetStoreInfo(_) => {}
        }
    }
    (rows, activated)
}

#[test]
fn recording_holds_the_truck_and_both_models_series() {
    let scene = Scene::load(&common::root().join("scenes/bump-small-symmetric.toml")).unwrap();
    let d = common::description();
    let out = run_scene(&scene, &d, &[ModelKind::Linear, ModelKind::Multibody]).unwrap();
    let summary = out.summary();
    // Where CI's `rerun rrd verify` finds it: cargo's temporary folder for tests.
    let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("truckride-recordings");
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("bump-small-symmetric.rrd");
    let stats = recording::record(
        &out,
        &summary,
        &RecordingOptions {
            path: path.clone(),
            animation_rate_hz: 100.0,
            recording_id: "truckride-test".into(),
        },
    )
    .unwrap();
    assert!(!stats.bytes.is_empty());
    std::fs::write(&path, &stats.bytes).unwrap();

    let (rows, activated) = decode(&path);
    assert!(activated, "the blueprint's activation closes the stream");
    let samples = scene.output_samples();
    let frames = (scene.duration_s * 100.0).round() as usize + 1;
    assert_eq!(stats.frames, frames);
    for model in ["linear", "multibody"] {
        let seat = format!("plots/seat_acceleration/{model}");
        assert_eq!(
            rows.get(&seat).copied(),
            Some(samples + 1),
            "{seat}: {rows:?}"
        );
    }
    for body in [
        "chassis",
        "cabin",
        "driver_seat",
        "codriver_seat",
        "front_axle",
        "rear_axle",
        "plate_front_left",
    ] {
        let e = recording::body_entity(body);
        assert_eq!(rows.get(&e).copied(), Some(frames), "{e}");
        assert!(
            rows.keys().any(|k| k.starts_with(&format!("{e}/"))),
            "{e} has no geometry"
        );
    }
    for e in [
        "world",
        "world/elements",
        "summary",
        "plots/travel/linear",
        "plots/travel/multibody",
        "plots/travel/limits",
        "plots/tyre_force/linear",
        "plots/tyre_force/multibody",
        "plots/plates",
    ] {
        assert!(
            rows.contains_key(e),
            "{e} missing: {:?}",
            rows.keys().collect::<Vec<_>>()
        );
    }
}
