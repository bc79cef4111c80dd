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
    common::recording_rows(path)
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
            name: "bump-small-symmetric".into(),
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

/// A chunk's place in an order that does not depend on when it was written: its entity,
/// rows and time ranges.
fn chunk_key(c: &Chunk) -> String {
    let mut t: Vec<String> = c
        .timelines()
        .iter()
        .map(|(name, column)| format!("{name}:{:?}", column.time_range()))
        .collect();
    t.sort();
    format!("{}|{}|{}", c.entity_path(), c.num_rows(), t.join(","))
}

/// Chunks of the recording store, in file order.
fn chunks(path: &std::path::Path) -> Vec<Chunk> {
    let file = std::fs::File::open(path).unwrap();
    DecoderApp::decode_eager(std::io::BufReader::new(file))
        .expect("an rrd file")
        .filter_map(|m| match m.expect("decodes") {
            LogMsg::ArrowMsg(store, arrow) if store.kind() == rerun::StoreKind::Recording => {
                Some(Chunk::from_arrow_msg(&arrow).unwrap())
            }
            _ => None,
        })
        .collect()
}

/// Two runs of the same inputs give byte-identical JSON and CSV, and recordings with the
/// same recording id and the same data in every chunk (only rerun's chunk and row ids,
/// which are unique by construction, differ); a run of other inputs gets another id.
#[test]
fn identical_runs_give_identical_outputs() {
    let dir = common::scratch("determinism");
    std::fs::create_dir_all(dir.join("models")).unwrap();
    common::copy_models(&dir.join("models"));
    let run = |tag: &str, extra: &[&str]| -> (Vec<u8>, Vec<u8>, std::path::PathBuf) {
        let csv = format!("{tag}.csv");
        let rrd = format!("{tag}.rrd");
        let mut args = vec!["run", "--json", "--csv", &csv, "--rrd", &rrd];
        args.extend(extra);
        let out = std::process::Command::new(env!("CARGO_BIN_EXE_truckride"))
            .args(&args)
            .current_dir(&dir)
            .output()
            .unwrap();
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        let json = String::from_utf8(out.stdout).unwrap();
        // The paths differ by name only; everything else must be equal.
        let json = json.replace(&rrd, "RRD").into_bytes();
        (json, std::fs::read(dir.join(&csv)).unwrap(), dir.join(&rrd))
    };
    let (j1, c1, r1) = run("a", &[]);
    let (j2, c2, r2) = run("b", &[]);
    assert!(j1 == j2, "the JSON of two identical runs differs");
    assert!(c1 == c2, "the CSV of two identical runs differs");
    // The order of chunks in the file follows rerun's batcher threads; their contents
    // must be equal.
    let (mut a, mut b) = (chunks(&r1), chunks(&r2));
    a.sort_by_key(chunk_key);
    b.sort_by_key(chunk_key);
    assert_eq!(a.len(), b.len());
    for (x, y) in a.iter().zip(&b) {
        Chunk::ensure_similar(x, y).unwrap_or_else(|e| panic!("{}: {e:#}", x.entity_path()));
    }
    let id = |j: &[u8]| -> String {
        let v: serde_json::Value = serde_json::from_slice(j).unwrap();
        v["recording"]["recording_id"].as_str().unwrap().to_string()
    };
    let (j3, _, _) = run("c", &["--set", "seat.c=1500"]);
    assert_ne!(id(&j1), id(&j3));
    assert!(id(&j1).starts_with("truckride-"));
}
