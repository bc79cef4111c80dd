//! Helpers shared by the integration tests.
#![allow(dead_code)]

use std::path::{Path, PathBuf};

use truckride::linear::HalfTruck;
use truckride::vehicle::{Description, Override, Truck, Variant};

pub fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

pub fn description() -> Description {
    Description::load(&root().join("models/truck.toml")).expect("the shipped truck loads")
}

pub fn truck(preset: &str, scenario: Option<u32>, set: &[&str]) -> Truck {
    let overrides = set
        .iter()
        .map(|s| Override::parse(s, "test").expect("valid override"))
        .collect();
    description()
        .truck(&Variant {
            preset: preset.into(),
            scenario,
            overrides,
        })
        .expect("the variant builds")
}

pub fn half_truck(preset: &str, scenario: Option<u32>, set: &[&str]) -> HalfTruck {
    HalfTruck::from_truck(&truck(preset, scenario, set)).expect("the half truck derives")
}

/// A scratch folder for a test, emptied first.
pub fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("truckride-test-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// Copies the shipped model files into `dir` and returns the truck file there.
pub fn copy_models(dir: &Path) -> PathBuf {
    for f in [
        "truck.toml",
        "truck.urdf",
        "presets.toml",
        "scenarios.toml",
        "rig.toml",
    ] {
        std::fs::copy(root().join("models").join(f), dir.join(f)).unwrap();
    }
    dir.join("truck.toml")
}

pub fn relative_error(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

/// A shipped scene's path.
pub fn scene_path(name: &str) -> PathBuf {
    root().join("scenes").join(name)
}

/// Runs the `truckride` binary with `args` in `dir`: exit code, standard output, standard
/// error.
pub fn truckride_in(dir: &Path, args: &[&str]) -> (i32, String, String) {
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_truckride"))
        .args(args)
        .current_dir(dir)
        .output()
        .unwrap();
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// The largest |residual| of a 3D run's energy balance, and the most energy that flowed
/// through the truck (the largest of the vibration energy, the plates' work and the
/// dissipated energy), J.
pub fn energy_balance(series: &truckride::series::Series) -> (f64, f64) {
    let col = |n: &str| series.get(n).unwrap_or_else(|| panic!("no channel {n}"));
    let flow = col("energy.vibration_j")
        .iter()
        .chain(col("energy.input_j"))
        .chain(col("energy.dissipated_j"))
        .fold(0.0f64, |m, v| m.max(v.abs()));
    let residual = col("energy.residual_j")
        .iter()
        .fold(0.0f64, |m, v| m.max(v.abs()));
    (residual, flow)
}

/// The scene files (`*.toml`) of a folder of the source tree, sorted.
pub fn scene_files(folder: &str) -> Vec<PathBuf> {
    let mut scenes: Vec<_> = std::fs::read_dir(root().join(folder))
        .unwrap()
        .flatten()
        .map(|e| e.path())
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .collect();
    scenes.sort();
    scenes
}

/// A mass of `mass_kg` (inertia 2 kg m^2 about each axis) on one element `spring` from a plate below it, sliding vertically on the ground (its CG
/// 0.5 m above the plate).
pub fn one_mass(
    mass_kg: f64,
    law: truckride::elements::Law,
    role: truckride::vehicle::ElementRole,
    gravity: f64,
) -> truckride::multibody::Mechanism {
    use nalgebra::{Matrix3, Vector3};
    use truckride::multibody::{GuideSpec, Mechanism, MechanismBody, MechanismElement};
    use truckride::vehicle::{BodyRole, Plate};
    let mut mass = MechanismBody::free(
        "mass",
        BodyRole::Other,
        mass_kg,
        Matrix3::identity() * 2.0,
        Vector3::new(0.0, 0.0, 0.5),
    );
    mass.guide = Some(GuideSpec {
        parent: "world".into(),
        free_translations: vec![Vector3::z()],
        free_rotations: vec![],
    });
    Mechanism {
        plates: Default::default(),
        bodies: vec![
            MechanismBody::fixed("world", BodyRole::Ground, Vector3::zeros()),
            MechanismBody::fixed(
                "plate",
                BodyRole::Plate(Plate::FRONT_LEFT),
                Vector3::zeros(),
            ),
            mass,
        ],
        elements: vec![MechanismElement {
            name: "spring".into(),
            group: "spring".into(),
            role,
            parent: "plate".into(),
            child: "mass".into(),
            parent_point_m: Vector3::zeros(),
            child_point_m: Vector3::new(0.0, 0.0, 0.5),
            law,
        }],
        gravity_m_s2: gravity,
    }
}

/// Entities of a rerun recording with their rows (rerun's own decoder), and whether the
/// blueprint was activated.
pub fn recording_rows(path: &Path) -> (std::collections::BTreeMap<String, usize>, bool) {
    use rerun::external::re_log_encoding::DecoderApp;
    use rerun::log::{Chunk, LogMsg};
    let file = std::fs::File::open(path).unwrap();
    let mut rows = std::collections::BTreeMap::new();
    let mut activated = false;
    for msg in DecoderApp::decode_eager(std::io::BufReader::new(file)).expect("an rrd file") {
        match msg.expect("every message decodes") {
            LogMsg::ArrowMsg(store, arrow) => {
                if store.kind() != rerun::StoreKind::Recording {
                    continue;
                }
                let chunk = Chunk::from_arrow_msg(&arrow).unwrap();
                let entity = chunk.entity_path().to_string();
                *rows
                    .entry(entity.trim_start_matches('/').to_string())
                    .or_insert(0) += chunk.num_rows();
            }
            LogMsg::BlueprintActivationCommand(_) => activated = true,
            LogMsg::SetStoreInfo(_) => {}
        }
    }
    (rows, activated)
}

/// The largest absolute difference between a channel and another one of the same
/// length, and the first one's r.m.s.: how two runs' series compare.
pub fn largest_difference(reference: &[f64], other: &[f64]) -> (f64, f64) {
    assert_eq!(reference.len(), other.len());
    let diff = reference
        .iter()
        .zip(other)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max);
    (diff, truckride::dsp::rms(reference))
}

/// A scratch copy of `models/` and `scenes/` with the FMUs built into `models/fmu/` and
/// the test components into `components/`; `None` (skipped) without pythonfmu.
pub fn fmus_built() -> Option<&'static Path> {
    static BUILT: std::sync::OnceLock<Option<PathBuf>> = std::sync::OnceLock::new();
    BUILT
        .get_or_init(|| {
            let have = std::process::Command::new("python3")
                .args(["-c", "import pythonfmu, pythonfmu3"])
                .status()
                .is_ok_and(|s| s.success());
            if !have {
                assert!(
                    std::env::var_os("TRUCKRIDE_REQUIRE_PYTHONFMU").is_none(),
                    "TRUCKRIDE_REQUIRE_PYTHONFMU is set and python3 cannot import pythonfmu and pythonfmu3"
                );
                eprintln!("skipped: python3 has no pythonfmu/pythonfmu3 (pip install pythonfmu pythonfmu3)");
                return None;
            }
            let dir = scratch("fmus-built");
            copy_tree(&root().join("models"), &dir.join("models"));
            copy_tree(&root().join("scenes"), &dir.join("scenes"));
            let build = |args: &[&str]| {
                let out = std::process::Command::new("python3")
                    .args(args)
                    .current_dir(&dir)
                    .output()
                    .unwrap();
                assert!(out.status.success(), "{args:?}: {}", String::from_utf8_lossy(&out.stderr));
            };
            let script = root().join("models/fmu/build.py");
            build(&[script.to_str().unwrap(), "models/fmu"]);
            for c in [
                "passive_damper",
                "no_force",
                "nan_force",
                "failing_step",
                "failing_init",
                "hanging_step",
                "printing_step",
                "huge_force",
            ] {
                let source = root().join(format!("tests/fmu/components/{c}.py"));
                build(&["-m", "pythonfmu", "build", "-f", source.to_str().unwrap(), "-d", "components"]);
            }
            Some(dir)
        })
        .as_deref()
}

/// Copies a folder of the source tree (files and sub-folders).
pub fn copy_tree(from: &Path, to: &Path) {
    std::fs::create_dir_all(to).unwrap();
    for e in std::fs::read_dir(from).unwrap().flatten() {
        let p = e.path();
        if p.is_dir() {
            copy_tree(&p, &to.join(e.file_name()));
        } else {
            std::fs::copy(&p, to.join(e.file_name())).unwrap();
        }
    }
}
