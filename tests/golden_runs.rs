//! Every shipped scene's `truckride run --json`, byte for byte, against the files in
//! `tests/golden/run/` committed before a change that must not change behaviour (the
//! reshaping of the code). A change that is meant to change results regenerates them with
//! `TRUCKRIDE_BLESS=1 cargo test --release --test golden_runs` and says why in its
//! commit.

mod common;
#[path = "common/suite.rs"]
mod suite;

use std::path::PathBuf;

fn golden(scene: &str) -> PathBuf {
    common::root().join("tests/golden/run").join(format!(
        "{}.json",
        scene.trim_end_matches(".toml").replace('/', "__")
    ))
}

#[test]
fn every_shipped_scene_runs_as_before() {
    let dir = common::scratch("golden");
    suite::copy_tree(&common::root().join("models"), &dir.join("models"));
    suite::copy_tree(&common::root().join("scenes"), &dir.join("scenes"));
    let bless = std::env::var_os("TRUCKRIDE_BLESS").is_some();
    let mut scenes: Vec<String> = Vec::new();
    for folder in ["scenes", "scenes/full-truck", "scenes/semi-active"] {
        // A scene with an FMU controller is its built-in twin's run, asserted by
        // tests/semi_active_fmu.rs (which builds the FMU).
        for p in common::scene_files(folder)
            .into_iter()
            .filter(|p| !p.to_string_lossy().ends_with("-fmu.toml"))
        {
            scenes.push(format!(
                "{folder}/{}",
                p.file_name().unwrap().to_string_lossy()
            ));
        }
    }
    assert!(scenes.len() >= 20, "{scenes:?}");
    let mut differ = Vec::new();
    for scene in &scenes {
        let (code, out, err) =
            common::truckride_in(&dir, &["run", scene, "--json", "--rrd", "out/golden.rrd"]);
        assert_eq!(code, 0, "{scene}: {err}");
        let file = golden(scene);
        if bless {
            std::fs::write(&file, &out).unwrap();
            continue;
        }
        let expected = std::fs::read_to_string(&file)
            .unwrap_or_else(|e| panic!("{}: {e} (bless with TRUCKRIDE_BLESS=1)", file.display()));
        if out != expected {
            let line = out
                .lines()
                .zip(expected.lines())
                .position(|(a, b)| a != b)
                .unwrap_or(0);
            differ.push(format!(
                "{scene}: line {}: now {:?}, before {:?}",
                line + 1,
                out.lines().nth(line).unwrap_or(""),
                expected.lines().nth(line).unwrap_or("")
            ));
        }
    }
    assert!(
        differ.is_empty(),
        "{} scenes differ:\n{}",
        differ.len(),
        differ.join("\n")
    );
}
