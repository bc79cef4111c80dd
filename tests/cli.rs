//! The command line: the JSON keys other tools rely on, CSV output, overrides.

mod common;

use std::process::Command;

use serde_json::Value;

fn truckride(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_truckride"))
        .args(args)
        .current_dir(common::root())
        .output()
        .expect("the binary runs");
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

fn json(args: &[&str]) -> Value {
    let (code, out, err) = truckride(args);
    assert_eq!(code, 0, "{args:?} failed: {err}");
    serde_json::from_str(&out).unwrap_or_else(|e| panic!("{args:?}: not JSON ({e}): {out}"))
}

#[test]
fn modes_json_has_the_contract_keys() {
    let v = json(&["modes", "--json"]);
    let seat = v["seat_damped_hz"].as_f64().unwrap();
    assert!((seat - 1.45).abs() < 0.01, "{seat}");
    let modes = v["modes"].as_array().unwrap();
    assert!(modes.len() >= 7);
    for m in modes {
        for key in ["damped_hz", "undamped_hz", "damping_ratio"] {
            assert!(m[key].as_f64().is_some(), "mode lacks {key}: {m}");
        }
        assert_eq!(m["shape"].as_array().unwrap().len(), 7);
    }
}

/// `modes --model multibody --no-preload-geometry`: the linearised 3D truck without the
/// preloads' geometric stiffness, whose pendulum stiffness of the cab's weight above its
/// mounts is negative, so that the cab pitches faster without it (the truck MuJoCo's
/// unloaded springs model, `benches/mujoco_peer.py`); the half truck, which has no such
/// term, refuses the option.
#[test]
fn modes_can_leave_out_the_preloads_geometry() {
    let pitch_hz = |v: &Value| {
        v["modes"]
            .as_array()
            .unwrap()
            .iter()
            .find(|m| m["name"] == "cabin pitch")
            .unwrap_or_else(|| panic!("no cabin pitch mode: {v}"))["undamped_hz"]
            .as_f64()
            .unwrap()
    };
    let with = pitch_hz(&json(&["modes", "--model", "multibody", "--json"]));
    let without = pitch_hz(&json(&[
        "modes",
        "--model",
        "multibody",
        "--no-preload-geometry",
        "--json",
    ]));
    assert!(
        without > with * 1.001 && without < with * 1.02,
        "cab pitch {without} Hz without, {with} Hz with the preloads' geometry"
    );
    let (code, out, err) = truckride(&["modes", "--no-preload-geometry"]);
    assert_eq!(code, 2, "{out}");
    assert!(
        err.contains("--no-preload-geometry") && err.contains("--model multibody"),
        "{err}"
    );
}

#[test]
fn set_changes_both_front_mounts_for_every_model() {
    // Scenario 12 written out as overrides gives the scenario's seat mode.
    let scenario = json(&["modes", "--json", "--scenario", "12"]);
    let by_hand = json(&[
        "modes",
        "--json",
        "--set",
        "cabin_mount_front.k=25000",
        "--set",
        "cabin_mount_rear.k=25000",
        "--set",
        "cabin_mount_front.c=1500",
        "--set",
        "cabin_mount_rear.c=1500",
    ]);
    assert_eq!(scenario["seat_damped_hz"], by_hand["seat_damped_hz"]);
    assert!((by_hand["seat_damped_hz"].as_f64().unwrap() - 1.07).abs() < 0.01);
    let p = json(&["params", "--json", "--set", "cabin_mount_front.k=25000"]);
    assert_eq!(p["parameters"]["k_n_m"][4].as_f64().unwrap(), 25000.0);
    // One instance only: the half truck sees the mean of the two sides.
    let one = json(&[
        "params",
        "--json",
        "--set",
        "cabin_mount_front_left.k=20000",
    ]);
    assert_eq!(one["parameters"]["k_n_m"][4].as_f64().unwrap(), 100_000.0);
}

#[test]
fn frf_json_has_the_contract_keys_and_writes_csv() {
    let dir = common::scratch("frf");
    let csv = dir.join("frf.csv");
    let v = json(&[
        "frf",
        "--input",
        "both",
        "--output",
        "seat",
        "--quantity",
        "displacement",
        "--fmin",
        "0.01",
        "--fmax",
        "15",
        "--points",
        "200",
        "--json",
        "--csv",
        csv.to_str().unwrap(),
    ]);
    let f = v["frequency_hz"].as_array().unwrap();
    let m = v["magnitude"].as_array().unwrap();
    let p = v["phase_deg"].as_array().unwrap();
    assert_eq!((f.len(), m.len(), p.len()), (200, 200, 200));
    assert!((m[0].as_f64().unwrap() - 1.0).abs() < 1e-3);
    let text = std::fs::read_to_string(&csv).unwrap();
    assert!(text.starts_with("frequency_hz,magnitude,phase_deg\n"));
    assert_eq!(text.lines().count(), 201);
    // With a speed, the rear input lags: the response differs from the in-phase one.
    let delayed = json(&[
        "frf",
        "--speed-kmh",
        "30",
        "--fmin",
        "1",
        "--fmax",
        "2",
        "--points",
        "3",
        "--json",
    ]);
    let inphase = json(&[
        "frf", "--fmin", "1", "--fmax", "2", "--points", "3", "--json",
    ]);
    assert_ne!(delayed["magnitude"], inphase["magnitude"]);
}

#[test]
fn run_linear_json_has_the_contract_keys() {
    let dir = common::scratch("run");
    let csv = dir.join("run.csv");
    let v = json(&[
        "run",
        "scenes/bump-10kmh.toml",
        "--model",
        "linear",
        "--json",
        "--csv",
        csv.to_str().unwrap(),
    ]);
    let lin = &v["models"]["linear"];
    let rms = lin["seat"]["rms_m_s2"].as_f64().unwrap();
    let peak = lin["seat"]["peak_m_s2"].as_f64().unwrap();
    assert!(rms > 0.5 && peak > rms, "rms {rms}, peak {peak}");
    for name in [
        "cabin_mount_front",
        "cabin_mount_rear",
        "seat",
        "tyre_front",
        "tyre_rear",
        "suspension_front",
        "suspension_rear",
    ] {
        let d = lin["elements"][name]["max_deflection_m"].as_f64();
        assert!(
            d.is_some_and(|d| d > 0.0),
            "{name}: {:?}",
            lin["elements"][name]
        );
    }
    let header = std::fs::read_to_string(&csv).unwrap();
    let header = header.lines().next().unwrap();
    assert!(
        header.starts_with("time_s,")
            && header
                .split(',')
                .any(|c| c == "linear.seat.acceleration_m_s2")
            && header
                .split(',')
                .any(|c| c == "linear.element.cabin_mount_front.deflection_m"),
        "{header}"
    );
}

/// The thesis bump drives the linear tyres into tension: the sign that the linear model
/// is used beyond its validity (one reason why the thesis' two models disagreed).
#[test]
fn thesis_bump_flags_tensile_tyre_force_in_the_linear_model() {
    let v = json(&["run", "--model", "linear", "--json"]);
    let tyres = &v["models"]["linear"]["tyres"];
    assert_eq!(tyres["tyre_front"]["tensile"], Value::Bool(true));
    let t = tyres["tyre_front"]["first_tensile_s"].as_f64().unwrap();
    // The front tyres meet the bump at 0.5 s and leave it 0.18 s later.
    assert!(t > 0.5 && t < 0.8, "{t}");
    let small = json(&[
        "run",
        "scenes/bump-small-symmetric.toml",
        "--model",
        "linear",
        "--json",
    ]);
    assert_eq!(
        small["models"]["linear"]["tyres"]["tyre_front"]["tensile"],
        Value::Bool(false)
    );
}

/// The run summary carries the Wk evaluation of the seat, and it equals what
/// `truckride comfort` finds in the run's own CSV.
#[test]
fn run_seat_iso_evaluation_matches_the_comfort_command() {
    let dir = common::scratch("run-comfort");
    let csv = dir.join("run.csv");
    let v = json(&[
        "run",
        "--model",
        "linear",
        "--json",
        "--csv",
        csv.to_str().unwrap(),
    ]);
    let seat = &v["models"]["linear"]["seat"];
    for key in [
        "rms_m_s2",
        "a_rms_m_s2",
        "a_w_m_s2",
        "vdv_m_s1_75",
        "mtvv_m_s2",
    ] {
        assert!(seat[key].as_f64().is_some(), "seat.{key}: {seat}");
    }
    assert!(seat["comfort"].as_array().is_some_and(|c| !c.is_empty()));
    let c = json(&[
        "comfort",
        csv.to_str().unwrap(),
        "--time-column",
        "time_s",
        "--column",
        "linear.seat.acceleration_m_s2",
        "--weighting",
        "wk",
        "--json",
    ]);
    let axis = &c["axes"]["linear.seat.acceleration_m_s2"];
    for key in ["a_w_m_s2", "vdv_m_s1_75", "mtvv_m_s2", "a_rms_m_s2"] {
        let (a, b) = (seat[key].as_f64().unwrap(), axis[key].as_f64().unwrap());
        assert!(
            (a - b).abs() <= 1e-9 * a.abs(),
            "{key}: run {a}, comfort {b}"
        );
    }
}

/// `run` with both models: the multibody keys, lift-off per tyre, and the half truck's
/// roll reported as not modelled (null), not zero.
#[test]
fn run_both_models_json_has_the_multibody_keys() {
    let v = json(&["run", "--model", "both", "--json"]);
    let mb = &v["models"]["multibody"];
    assert!(mb["seat"]["rms_m_s2"].as_f64().unwrap() > 0.0);
    assert!(mb["cabin"]["roll_rms_rad"].as_f64().is_some());
    assert!(mb["cabin"]["pitch_rms_rad"].as_f64().unwrap() > 0.0);
    for tyre in [
        "tyre_front_left",
        "tyre_front_right",
        "tyre_rear_left",
        "tyre_rear_right",
    ] {
        assert_eq!(mb["lift_off"][tyre]["lifted"], Value::Bool(true), "{tyre}");
        assert!(mb["lift_off"][tyre]["first_s"].as_f64().is_some());
    }
    for name in [
        "cabin_mount_front",
        "cabin_mount_front_left",
        "seat",
        "tyre_rear",
    ] {
        assert!(
            mb["elements"][name]["max_deflection_m"].as_f64().is_some(),
            "{name}"
        );
    }
    let lin = &v["models"]["linear"];
    assert!(lin["cabin"]["roll_rms_rad"].is_null());
    assert!(lin["lift_off"].is_null());
    assert!(
        lin["not_modelled"]
            .as_array()
            .unwrap()
            .iter()
            .any(|x| x == "roll")
    );
}

/// `--spawn` without a viewer on PATH: a hint with the matching version, and the file is
/// still written.
#[test]
fn spawn_without_a_viewer_hints_and_still_writes_the_recording() {
    let dir = common::scratch("spawn");
    let rrd = dir.join("run.rrd");
    let out = Command::new(env!("CARGO_BIN_EXE_truckride"))
        .args([
            "run",
            "scenes/bump-small-symmetric.toml",
            "--model",
            "linear",
            "--rrd",
            rrd.to_str().unwrap(),
            "--spawn",
        ])
        .current_dir(common::root())
        .env("PATH", dir.to_str().unwrap())
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{err}");
    assert!(err.contains("pip install rerun-sdk==0.36.3"), "{err}");
    assert!(std::fs::metadata(&rrd).unwrap().len() > 1000);
}

/// `scenarios --json`: a row per scenario with the mounts, the seat frequency and per
/// model the seat r.m.s., a_w, VDV and MTVV.
#[test]
fn scenarios_json_has_the_contract_keys_and_writes_csv() {
    let dir = common::scratch("scenarios-cli");
    let csv = dir.join("scenarios.csv");
    let v = json(&[
        "scenarios",
        "--only",
        "12",
        "--json",
        "--csv",
        csv.to_str().unwrap(),
    ]);
    let rows = v["scenarios"].as_array().unwrap();
    assert_eq!(rows.len(), 2, "scenario 1 always comes along");
    for row in rows {
        for key in ["scenario", "c5", "c6", "k5", "k6", "seat_damped_hz"] {
            assert!(row[key].is_number(), "{key} in {row}");
        }
        for model in ["linear", "multibody"] {
            for key in ["rms_m_s2", "a_w_m_s2", "vdv_m_s1_75", "mtvv_m_s2"] {
                assert!(row[model][key].as_f64().unwrap() > 0.0, "{model}.{key}");
            }
        }
    }
    assert_eq!(rows[1]["k5"].as_f64(), Some(25000.0));
    let text = std::fs::read_to_string(&csv).unwrap();
    assert_eq!(text.lines().count(), 3);
    assert!(text.lines().next().unwrap().contains("multibody.a_w_m_s2"));
}

/// `sweep --json`: the grid and the optimum with `k`, `c`, `a_w_m_s2`, `feasible`; the
/// optimum is the grid's best feasible point.
#[test]
fn sweep_json_has_the_contract_keys() {
    let v = json(&[
        "sweep",
        "--k",
        "20000:200000:5",
        "--c",
        "1000:9000:5",
        "--json",
    ]);
    let grid = v["grid"].as_array().unwrap();
    assert_eq!(grid.len(), 25);
    let opt = &v["optimum"];
    for key in ["k", "c", "a_w_m_s2"] {
        assert!(opt[key].is_number(), "optimum.{key}");
    }
    assert!(opt["feasible"].is_boolean());
    let best = grid
        .iter()
        .filter(|p| p["feasible"] == true)
        .map(|p| p["a_w_m_s2"].as_f64().unwrap())
        .fold(f64::INFINITY, f64::min);
    assert_eq!(opt["a_w_m_s2"].as_f64().unwrap(), best);
    for p in grid {
        for key in ["k", "c", "a_w_m_s2", "max_travel_m", "feasible"] {
            assert!(!p[key].is_null(), "{key} in {p}");
        }
        // Null where the design has no lightly damped seat mode.
        assert!(p.get("seat_damped_hz").is_some());
    }
}

/// `run --no-rrd` and a scene's `[outputs] rrd = false` write no recording (and no `out/`
/// folder for it), print `recording: null`, and the summary is the recorded run's.
#[test]
fn a_run_can_go_without_a_recording() {
    let dir = common::scratch("no-rrd");
    let scene = common::scene_path("bump-small-symmetric.toml");
    let scene = scene.to_str().unwrap();
    let (code, with, err) =
        common::truckride_in(&dir, &["run", scene, "--json", "--rrd", "with.rrd"]);
    assert_eq!(code, 0, "{err}");
    assert!(dir.join("with.rrd").is_file());
    let (code, without, err) = common::truckride_in(&dir, &["run", scene, "--json", "--no-rrd"]);
    assert_eq!(code, 0, "{err}");
    assert!(
        !dir.join("out").exists(),
        "a folder for a recording that is not written"
    );
    let (mut with, without): (serde_json::Value, serde_json::Value) = (
        serde_json::from_str(&with).unwrap(),
        serde_json::from_str(&without).unwrap(),
    );
    assert!(without["recording"].is_null());
    with["recording"] = serde_json::Value::Null;
    assert_eq!(with, without);
    // The scene's own switch.
    let text = std::fs::read_to_string(common::scene_path("bump-small-symmetric.toml")).unwrap();
    let own = dir.join("quiet.toml");
    let text = text.replace(
        "\"../models/",
        &format!("\"{}/models/", common::root().display()),
    );
    std::fs::write(&own, format!("{text}\n[outputs]\nrrd = false\n")).unwrap();
    let (code, out, err) = common::truckride_in(&dir, &["run", "quiet.toml"]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("no recording"), "{out}");
    assert!(!dir.join("out").exists());
    // Both at once is a contradiction.
    let (code, _, err) = common::truckride_in(&dir, &["run", scene, "--no-rrd", "--rrd", "x.rrd"]);
    assert_eq!(code, 2, "{err}");
}
