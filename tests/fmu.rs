//! The truck as an FMU, run by FMPy (an FMI master no one here wrote): validated, and
//! giving the same channels as `truckride run` on the same plate inputs; held inputs over
//! ten internal steps, rollback, two instances at once, and bad use.

mod common;

use std::path::{Path, PathBuf};
use std::process::Command;

use truckride::dsp::rms;
use truckride::multibody::{MultibodyModel, Simulation};
use truckride::rig::RigMode;
use truckride::run::run_scene;
use truckride::scene::{ModelKind, Scene};
use truckride::series::Series;

/// Python with FMPy, or `None` (the test says it skips; it fails when
/// TRUCKRIDE_REQUIRE_FMPY is set, as CI sets it).
fn python_with_fmpy() -> Option<&'static str> {
    let ok = Command::new("python3")
        .args(["-c", "import fmpy"])
        .output()
        .is_ok_and(|o| o.status.success());
    if ok {
        return Some("python3");
    }
    assert!(
        std::env::var_os("TRUCKRIDE_REQUIRE_FMPY").is_none(),
        "the FMU tests need Python with `pip install fmpy`"
    );
    eprintln!("skipped: no Python with FMPy (pip install fmpy)");
    None
}

fn driver(args: &[&str]) -> String {
    let script = common::root().join("tests/fmu/fmpy_driver.py");
    let out = Command::new("python3")
        .arg(script)
        .args(args)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "fmpy_driver {args:?} failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout).unwrap()
}

/// Exports an FMU with the CLI into `dir`.
fn export(dir: &Path, name: &str, args: &[&str]) -> PathBuf {
    export_from(&common::root(), dir, name, args)
}

/// Exports an FMU with the CLI run in `cwd` into `dir`.
fn export_from(cwd: &Path, dir: &Path, name: &str, args: &[&str]) -> PathBuf {
    let out = dir.join(name);
    let mut all = vec!["fmu", "--out", out.to_str().unwrap()];
    all.extend_from_slice(args);
    let (code, _, err) = common::truckride_in(cwd, &all);
    assert_eq!(code, 0, "truckride fmu {args:?}: {err}");
    out
}

/// The plates' inputs of a scene at every `every`-th physics step, as the FMU names them
/// (on the servo rig the command and its velocity).
fn write_inputs(scene: &Scene, rig: RigMode, every: usize, path: &Path) -> f64 {
    let description = truckride::vehicle::Description::load(&scene.truck_file).unwrap();
    let truck = scene.truck(&description).unwrap();
    let ex = scene.excitation(&truck, scene.time_step_s).unwrap();
    let (d, v) = match rig {
        RigMode::Ideal => ("displacement_m", "velocity_m_s"),
        RigMode::Servo => ("command_m", "command_velocity_m_s"),
    };
    let plates = truck.plates.names();
    let mut text = String::from("time");
    for p in &plates {
        text += &format!(",plate.{p}.{d},plate.{p}.{v}");
    }
    text.push('\n');
    let h = scene.time_step_s * every as f64;
    let n = (scene.duration_s / h).round() as usize;
    for k in 0..=n {
        let t = k as f64 * h;
        let m = ex.plates_at(t);
        text += &format!("{t:?}");
        for p in &m[..plates.len()] {
            text += &format!(",{:?},{:?}", p.displacement_m, p.velocity_m_s);
        }
        text.push('\n');
    }
    std::fs::write(path, text).unwrap();
    h
}

/// A CSV of FMPy's (a `time` column and one per output).
fn read_csv(path: &Path) -> (Vec<String>, Vec<Vec<f64>>) {
    let mut r = csv::Reader::from_path(path).unwrap();
    let names: Vec<String> = r
        .headers()
        .unwrap()
        .iter()
        .map(|s| s.trim_matches('"').to_string())
        .collect();
    let mut columns = vec![Vec::new(); names.len()];
    for rec in r.records() {
        for (c, v) in columns.iter_mut().zip(rec.unwrap().iter()) {
            c.push(v.trim().parse::<f64>().unwrap());
        }
    }
    (names, columns)
}

fn column<'a>(csv: &'a (Vec<String>, Vec<Vec<f64>>), name: &str) -> &'a [f64] {
    let i = csv
        .0
        .iter()
        .position(|n| n == name)
        .unwrap_or_else(|| panic!("no {name}"));
    &csv.1[i]
}

/// The relative r.m.s. difference of an FMU output and the run's channel at the same
/// times: the output at the communication point of time `t` is the run's sample at `t`.
fn difference(fmu: &[f64], run: &[f64], run_every: usize) -> f64 {
    let pairs: Vec<(f64, f64)> = run
        .iter()
        .enumerate()
        .filter_map(|(j, r)| fmu.get(j * run_every).map(|f| (*f, *r)))
        .collect();
    assert!(pairs.len() > 100, "{} samples compared", pairs.len());
    let d: Vec<f64> = pairs.iter().map(|(f, r)| f - r).collect();
    let r: Vec<f64> = pairs.iter().map(|(_, r)| *r).collect();
    rms(&d) / rms(&r)
}

/// Runs the scene with `truckride run`'s library and the FMU through FMPy on its plate
/// inputs, and checks the seat, the cabin's `rotation` (roll, or pitch on a symmetric
/// road, where the roll is round-off) and every tyre's load.
fn same_as_run(scene_path: &Path, export_args: &[&str], rig: RigMode, rotation: &str, name: &str) {
    let dir = common::scratch(name);
    let fmu = export(&dir, "truck.fmu", export_args);
    let scene = Scene::load(scene_path).unwrap();
    let inputs = dir.join("inputs.csv");
    let h = write_inputs(&scene, rig, 1, &inputs);
    let out = dir.join("out.csv");
    driver(&[
        "simulate",
        fmu.to_str().unwrap(),
        inputs.to_str().unwrap(),
        out.to_str().unwrap(),
        &format!("{h:?}"),
    ]);
    let fmu_out = read_csv(&out);
    let description = truckride::vehicle::Description::load(&scene.truck_file).unwrap();
    let run = run_scene(&scene, &description, &[ModelKind::Multibody]).unwrap();
    let series: &Series = &run.models[0].series;
    let every = scene.steps_per_output();
    let mut channels = vec!["seat.acceleration_m_s2", rotation];
    let tyres: Vec<String> = fmu_out
        .0
        .iter()
        .filter(|n| n.starts_with("tyre.") && n.ends_with(".load_n"))
        .cloned()
        .collect();
    assert!(tyres.len() >= 4, "tyre loads {tyres:?}");
    channels.extend(tyres.iter().map(String::as_str));
    for c in channels {
        let ran = series
            .get(&format!("multibody.{c}"))
            .or_else(|| series.get(c));
        let ran = ran.unwrap_or_else(|| panic!("the run has no {c}"));
        let d = difference(column(&fmu_out, c), ran, every);
        assert!(
            d < 1e-9,
            "{name}: {c} differs from the run by {d:e} (relative r.m.s.)"
        );
        // Not round-off: every channel compared moves (a rotation by more than 1e-5 rad).
        assert!(
            rms(ran) > 1e-5,
            "{c} barely moves in the run ({})",
            rms(ran)
        );
    }
}

#[test]
fn fmpy_validates_both_versions() {
    if python_with_fmpy().is_none() {
        return;
    }
    let dir = common::scratch("fmu-validate");
    for (file, args) in [("t2.fmu", vec![]), ("t3.fmu", vec!["--fmi", "3"])] {
        let fmu = export(&dir, file, &args);
        let problems: Vec<String> =
            serde_json::from_str(&driver(&["validate", fmu.to_str().unwrap()])).unwrap();
        assert!(problems.is_empty(), "{file}: {problems:?}");
    }
}

#[test]
fn the_fmu_runs_the_thesis_bump_as_run_does_fmi_2_and_3() {
    if python_with_fmpy().is_none() {
        return;
    }
    let scene = common::scene_path("bump-10kmh.toml");
    // The bump is symmetric: the cabin pitches, its roll is round-off (1e-9 rad).
    let pitch = "cabin_pitch.angle_rad";
    same_as_run(&scene, &[], RigMode::Ideal, pitch, "fmu-bump-2");
    same_as_run(&scene, &["--fmi", "3"], RigMode::Ideal, pitch, "fmu-bump-3");
}

#[test]
fn the_fmu_runs_the_full_truck_on_a_class_c_road_as_run_does() {
    if python_with_fmpy().is_none() {
        return;
    }
    let scene = common::scene_path("full-truck/iso8608-class-c-60kmh.toml");
    let truck = common::root().join("models/full-truck/truck.toml");
    same_as_run(
        &scene,
        &["--truck", truck.to_str().unwrap(), "--scenario", "1"],
        RigMode::Ideal,
        "cabin_roll.angle_rad",
        "fmu-full-truck",
    );
}

/// The 6x4 tractor's FMU: twelve plate inputs (displacement and velocity of six plates)
/// and its run, the same.
#[test]
fn the_fmu_of_the_6x4_tractor_has_twelve_plate_inputs_and_runs_as_run_does() {
    if python_with_fmpy().is_none() {
        return;
    }
    let scene = common::scene_path("tractor-6x4/iso8608-class-c-60kmh.toml");
    let truck = common::root().join("models/tractor-6x4/truck.toml");
    let dir = common::scratch("fmu-6x4-inputs");
    let fmu = export(&dir, "t.fmu", &["--truck", truck.to_str().unwrap()]);
    let problems: Vec<String> =
        serde_json::from_str(&driver(&["validate", fmu.to_str().unwrap()])).unwrap();
    assert!(problems.is_empty(), "{problems:?}");
    let inputs: Vec<String> =
        serde_json::from_str(&driver(&["inputs", fmu.to_str().unwrap()])).unwrap();
    assert_eq!(inputs.len(), 12, "{inputs:?}");
    assert!(
        inputs
            .iter()
            .any(|i| i == "plate.drive_2_right.velocity_m_s"),
        "{inputs:?}"
    );
    same_as_run(
        &scene,
        &["--truck", truck.to_str().unwrap(), "--scenario", "1"],
        RigMode::Ideal,
        "cabin_roll.angle_rad",
        "fmu-6x4",
    );
}

#[test]
fn the_fmu_runs_the_servo_rig_as_run_does() {
    if python_with_fmpy().is_none() {
        return;
    }
    let scene = common::scene_path("iso8608-class-c-60kmh-servo.toml");
    same_as_run(
        &scene,
        &["--rig", "servo", "--time-step", "0.001"],
        RigMode::Servo,
        "cabin_roll.angle_rad",
        "fmu-servo",
    );
}

/// A communication step of ten internal steps with the inputs held over it is the
/// simulation advanced ten times with those inputs.
#[test]
fn a_communication_step_of_ten_internal_steps_holds_the_inputs() {
    if python_with_fmpy().is_none() {
        return;
    }
    let dir = common::scratch("fmu-held");
    let fmu = export(&dir, "truck.fmu", &[]);
    let scene = Scene::load(&common::scene_path("bump-10kmh.toml")).unwrap();
    let inputs = dir.join("inputs.csv");
    let h = write_inputs(&scene, RigMode::Ideal, 10, &inputs);
    let out = dir.join("out.csv");
    driver(&[
        "simulate",
        fmu.to_str().unwrap(),
        inputs.to_str().unwrap(),
        out.to_str().unwrap(),
        &format!("{h:?}"),
    ]);
    let fmu_out = read_csv(&out);
    // The replay: the same held inputs, ten physics steps each.
    let description = truckride::vehicle::Description::load(&scene.truck_file).unwrap();
    let truck = scene.truck(&description).unwrap();
    let ex = scene.excitation(&truck, scene.time_step_s).unwrap();
    let model = MultibodyModel::from_truck(&truck, scene.effects).unwrap();
    let mut sim = Simulation::new(&model, scene.time_step_s).unwrap();
    let channels = sim.channels();
    let seat = channels
        .names()
        .iter()
        .position(|n| n == "seat.acceleration_m_s2")
        .unwrap();
    let fmu_seat = column(&fmu_out, "seat.acceleration_m_s2");
    let mut row = Vec::new();
    let mut replay = Vec::new();
    for k in 0..fmu_seat.len() {
        // The outputs at the point: the step from there with its inputs, read ahead.
        let u = ex.plates_at(k as f64 * h);
        let here = sim.snapshot().unwrap();
        sim.advance(&u, &u).unwrap();
        let o = sim.observe().unwrap();
        sim.row(&channels, &o, &mut row);
        replay.push(row[seat]);
        sim.restore(&here).unwrap();
        for _ in 0..10 {
            sim.advance(&u, &u).unwrap();
        }
    }
    assert_eq!(fmu_seat, &replay[..]);
    assert!(rms(&replay) > 0.5, "the seat moved over the bump");
}

#[test]
fn rollback_to_a_saved_state_repeats_the_run_exactly() {
    if python_with_fmpy().is_none() {
        return;
    }
    let dir = common::scratch("fmu-rollback");
    let fmu = export(&dir, "truck.fmu", &[]);
    let scene = Scene::load(&common::scene_path("bump-10kmh.toml")).unwrap();
    let inputs = dir.join("inputs.csv");
    write_inputs(&scene, RigMode::Ideal, 1, &inputs);
    let report: serde_json::Value = serde_json::from_str(&driver(&[
        "rollback",
        fmu.to_str().unwrap(),
        inputs.to_str().unwrap(),
        "0.002",
        "3.0",
        "5.0",
    ]))
    .unwrap();
    assert_eq!(report["samples"], 1000, "{report}");
    assert_eq!(report["identical"], true, "{report}");
    // From 3 s to 5 s the truck moves (the rear axle meets the bump), so that the
    // repetition is not of a state at rest.
    assert!(report["moved"].as_f64().unwrap() > 1e-3, "{report}");
}

#[test]
fn two_instances_with_different_parameters_keep_their_own_results() {
    if python_with_fmpy().is_none() {
        return;
    }
    let dir = common::scratch("fmu-two");
    let fmu = export(&dir, "truck.fmu", &[]);
    let mut scene = Scene::load(&common::scene_path("bump-10kmh.toml")).unwrap();
    scene.duration_s = 3.0;
    let inputs = dir.join("inputs.csv");
    write_inputs(&scene, RigMode::Ideal, 1, &inputs);
    let (a, b) = (dir.join("a.csv"), dir.join("b.csv"));
    let set = "seat.c=400.0";
    driver(&[
        "two",
        fmu.to_str().unwrap(),
        inputs.to_str().unwrap(),
        "0.002",
        set,
        a.to_str().unwrap(),
        b.to_str().unwrap(),
    ]);
    // Each alone, in its own process.
    let (alone_a, alone_b) = (dir.join("alone-a.csv"), dir.join("alone-b.csv"));
    for (path, extra) in [(&alone_a, None), (&alone_b, Some(set))] {
        let mut args = vec![
            "simulate",
            fmu.to_str().unwrap(),
            inputs.to_str().unwrap(),
            path.to_str().unwrap(),
            "0.002",
        ];
        args.extend(extra);
        driver(&args);
    }
    let seat = "seat.acceleration_m_s2";
    let (a, b) = (read_csv(&a), read_csv(&b));
    let (alone_a, alone_b) = (read_csv(&alone_a), read_csv(&alone_b));
    assert_eq!(column(&a, seat), &column(&alone_a, seat)[1..]);
    assert_eq!(column(&b, seat), &column(&alone_b, seat)[1..]);
    let (ra, rb) = (rms(column(&a, seat)), rms(column(&b, seat)));
    assert!(
        (ra / rb - 1.0).abs() > 0.05,
        "seat r.m.s. {ra} and {rb} m/s2"
    );
}

#[test]
fn bad_use_is_an_fmi_error_with_a_message_never_a_crash() {
    if python_with_fmpy().is_none() {
        return;
    }
    let dir = common::scratch("fmu-bad");
    let fmu = export(&dir, "truck.fmu", &[]);
    let report: serde_json::Value =
        serde_json::from_str(&driver(&["bad", fmu.to_str().unwrap()])).unwrap();
    for (case, says) in [
        (
            "unknown_reference",
            "value reference 100000 is not a variable",
        ),
        ("nan_input", "plate.front_left.displacement_m = NaN"),
        (
            "step_not_whole",
            "not a whole number of internal steps of time_step_s = 0.002 s",
        ),
        (
            "step_before_initialisation",
            "a communication step is taken only",
        ),
        ("divergence", "diverged"),
        ("missing_resource", "truck.urdf"),
        (
            "stop_before_start",
            "the experiment's stop time 0.5 s is before its start time 1 s",
        ),
        ("huge_step", "more than a run may last (3600 s"),
        ("past_stop", "ends after the experiment's stop time 0.01 s"),
        (
            "small_time_step",
            "time_step_s = 1e-9 s: the physics step must be at least 1e-6 s",
        ),
    ] {
        let r = &report[case];
        let result = r["result"].as_str().unwrap();
        assert!(
            result.contains("status 3") || result.contains("Failed to instantiate"),
            "{case}: {r}"
        );
        let messages = r["messages"].to_string();
        assert!(messages.contains(says), "{case}: {messages}");
    }
    // A command beyond the rig's stroke: the warnings a run gives, through the logger,
    // before the step (a plate thrown 1 m in one step then diverges, as a run would).
    let r = &report["beyond_stroke"];
    let messages = r["messages"].to_string();
    for says in [
        "rig: plate front_left's command asks for a displacement of 1.000 m",
        "plate.front_left asks for 1 m at t = 0 s, more than a rig's stroke",
        "are the values in mm?",
    ] {
        assert!(messages.contains(says), "beyond_stroke: {messages}");
    }
}

/// With `recording_path` set, the FMU writes on termination the recording `run --rrd`
/// writes of the same scene: the same entities (the truck animated on the rig, the
/// series, the summary), as many samples (the last at the end time, read ahead as the
/// outputs are), the poses at 100 Hz. A folder as the path is refused.
#[test]
fn the_fmu_records_its_run_as_run_does() {
    if python_with_fmpy().is_none() {
        return;
    }
    let dir = common::scratch("fmu-recording");
    // Where CI's `rerun rrd verify` finds it.
    let recordings = Path::new(env!("CARGO_TARGET_TMPDIR")).join("truckride-recordings-fmu");
    let _ = std::fs::remove_dir_all(&recordings);
    std::fs::create_dir_all(&recordings).unwrap();
    let scene_path = common::scene_path("bump-10kmh.toml");
    let scene = Scene::load(&scene_path).unwrap();
    let inputs = dir.join("inputs.csv");
    write_inputs(&scene, RigMode::Ideal, 1, &inputs);
    let ran = recordings.join("run.rrd");
    let (code, _, err) = common::truckride_in(
        &common::root(),
        &[
            "run",
            scene_path.to_str().unwrap(),
            "--model",
            "multibody",
            "--rrd",
            ran.to_str().unwrap(),
        ],
    );
    assert_eq!(code, 0, "{err}");
    let expected = common::recording_rows(&ran).0;
    for (file, args) in [("fmu2.rrd", vec![]), ("fmu3.rrd", vec!["--fmi", "3"])] {
        let fmu = export(&dir, &format!("{file}.fmu"), &args);
        let path = recordings.join(file);
        let setting = format!("recording_path={}", path.display());
        driver(&[
            "simulate",
            fmu.to_str().unwrap(),
            inputs.to_str().unwrap(),
            dir.join("out.csv").to_str().unwrap(),
            "0.002",
            &setting,
        ]);
        let rows = common::recording_rows(&path).0;
        assert_eq!(
            rows.keys().collect::<Vec<_>>(),
            expected.keys().collect::<Vec<_>>(),
            "{file}"
        );
        let seat = "plots/seat_acceleration/multibody";
        assert_eq!(rows[seat], expected[seat], "{file}: {seat}");
        let chassis = truckride::recording::body_entity("chassis");
        assert_eq!(
            rows[&chassis], 1001,
            "{file}: 10 s of poses at 100 Hz, both ends"
        );
        assert_eq!(
            rows[&chassis], expected[&chassis],
            "{file}: the run's poses"
        );
    }
    // A path that is not a regular file (here a folder) is refused on termination, with
    // the FMI error the master sees; the folder is left as it was.
    let fmu = export(&dir, "refuse.fmu", &[]);
    let folder = dir.join("a-folder.rrd");
    std::fs::create_dir_all(&folder).unwrap();
    let out = Command::new("python3")
        .arg(common::root().join("tests/fmu/fmpy_driver.py"))
        .args([
            "simulate",
            fmu.to_str().unwrap(),
            inputs.to_str().unwrap(),
            dir.join("out.csv").to_str().unwrap(),
            "0.002",
            &format!("recording_path={}", folder.display()),
        ])
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        !out.status.success(),
        "a folder as the recording was accepted"
    );
    assert!(err.contains("fmi2Terminate"), "{err}");
    assert!(folder.is_dir() && std::fs::read_dir(&folder).unwrap().next().is_none());
}

/// A truck whose dampers are FMUs (the skyhook written in Python, four elements sharing
/// one FMU file) exports with that file once, declares it can get and set its state (its
/// FMUs can), runs in FMPy as `run` runs it (its outputs at their times, the inputs of
/// each point set before they are read), runs in FMPy's own `simulate_fmu` (positions at
/// their times as `run`'s: they do not depend on the inputs of the point) and rolls back.
#[test]
fn a_truck_with_fmu_elements_exports_runs_as_run_does_and_rolls_back() {
    if python_with_fmpy().is_none() {
        return;
    }
    let Some(built) = common::fmus_built() else {
        return;
    };
    let dir = common::scratch("fmu-of-fmus");
    let truck = built.join("models/truck-skyhook-fmu.toml");
    let fmu = export_from(
        built,
        &dir,
        "sky.fmu",
        &["--truck", truck.to_str().unwrap()],
    );
    // The FMU the four elements share is in the archive once.
    let archive = zip::ZipArchive::new(std::fs::File::open(&fmu).unwrap()).unwrap();
    let names: Vec<String> = archive
        .file_names()
        .map(|n| n.unwrap().into_owned())
        .collect();
    assert_eq!(
        names
            .iter()
            .filter(|n| n.ends_with("skyhook_damper.fmu"))
            .count(),
        1,
        "{names:?}"
    );
    let md = Command::new("unzip")
        .args(["-p", fmu.to_str().unwrap(), "modelDescription.xml"])
        .output()
        .unwrap();
    assert!(String::from_utf8_lossy(&md.stdout).contains("canGetAndSetFMUstate=\"true\""));

    let mut scene =
        Scene::load(&built.join("scenes/semi-active/class-c-60kmh-skyhook-fmu.toml")).unwrap();
    scene.duration_s = 3.0;
    let inputs = dir.join("inputs.csv");
    let h = write_inputs(&scene, RigMode::Ideal, 1, &inputs);
    let description = truckride::vehicle::Description::load(&scene.truck_file).unwrap();
    let run = run_scene(&scene, &description, &[ModelKind::Multibody]).unwrap();
    let series = &run.models[0].series;
    let every = scene.steps_per_output();
    let ran = |c: &str| {
        series
            .get(&format!("multibody.{c}"))
            .or_else(|| series.get(c))
            .unwrap_or_else(|| panic!("the run has no {c}"))
            .to_vec()
    };
    let out = dir.join("out.csv");
    driver(&[
        "simulate",
        fmu.to_str().unwrap(),
        inputs.to_str().unwrap(),
        out.to_str().unwrap(),
        &format!("{h:?}"),
    ]);
    let fmu_out = read_csv(&out);
    for c in [
        "seat.acceleration_m_s2",
        "cabin_roll.angle_rad",
        "tyre.tyre_rear_left.load_n",
        "element.seat_driver.force_n",
    ] {
        let d = difference(column(&fmu_out, c), &ran(c), every);
        assert!(d < 1e-9, "{c} differs from the run by {d:e}");
    }
    // FMPy's own loop reads the outputs before it sets the next point's inputs: the
    // positions are the run's at their times all the same.
    let plain = dir.join("plain.csv");
    driver(&[
        "plain",
        fmu.to_str().unwrap(),
        inputs.to_str().unwrap(),
        plain.to_str().unwrap(),
        &format!("{h:?}"),
    ]);
    let plain = read_csv(&plain);
    for c in ["seat.displacement_m", "cabin_roll.angle_rad"] {
        let d = difference(column(&plain, c), &ran(c), every);
        assert!(d < 1e-9, "simulate_fmu: {c} differs from the run by {d:e}");
    }
    let report: serde_json::Value = serde_json::from_str(&driver(&[
        "rollback",
        fmu.to_str().unwrap(),
        inputs.to_str().unwrap(),
        "0.002",
        "1.0",
        "2.0",
    ]))
    .unwrap();
    assert_eq!(report["identical"], true, "{report}");
    assert!(report["moved"].as_f64().unwrap() > 1e-4, "{report}");
}

/// A state of one instance set into a second of the same truck and parameters gives the
/// first's run exactly; into one with another parameter value it is refused naming the
/// parameter (and both values).
#[test]
fn a_state_moves_between_instances_of_the_same_truck() {
    if python_with_fmpy().is_none() {
        return;
    }
    let dir = common::scratch("fmu-cross");
    let fmu = export(&dir, "truck.fmu", &[]);
    let mut scene = Scene::load(&common::scene_path("bump-10kmh.toml")).unwrap();
    scene.duration_s = 3.0;
    let inputs = dir.join("inputs.csv");
    write_inputs(&scene, RigMode::Ideal, 1, &inputs);
    let report: serde_json::Value = serde_json::from_str(&driver(&[
        "cross",
        fmu.to_str().unwrap(),
        inputs.to_str().unwrap(),
        "0.002",
        "1.0",
        "2.0",
        "seat.c=400.0",
    ]))
    .unwrap();
    assert_eq!(report["samples"], 500, "{report}");
    assert_eq!(report["identical"], true, "{report}");
    assert!(report["moved"].as_f64().unwrap() > 1e-3, "{report}");
    assert!(
        report["other_parameters"]
            .as_str()
            .unwrap()
            .contains("status 3"),
        "{report}"
    );
    let messages = report["other_messages"].to_string();
    assert!(
        messages.contains("the state was taken with seat.c = ")
            && messages.contains("this instance has 400"),
        "{messages}"
    );
}

/// An instance freed with states the master took and never freed takes them with it:
/// no unpacked FMU is left in the temporary folder (the truck's own FMU elements'
/// included).
#[test]
fn an_instance_freed_with_its_states_leaves_no_unpacked_fmus() {
    if python_with_fmpy().is_none() {
        return;
    }
    let Some(built) = common::fmus_built() else {
        return;
    };
    let dir = common::scratch("fmu-leak");
    let truck = built.join("models/truck-skyhook-fmu.toml");
    let fmu = export_from(
        built,
        &dir,
        "sky.fmu",
        &["--truck", truck.to_str().unwrap()],
    );
    let scene =
        Scene::load(&built.join("scenes/semi-active/class-c-60kmh-skyhook-fmu.toml")).unwrap();
    let inputs = dir.join("inputs.csv");
    let mut short = scene.clone();
    short.duration_s = 0.5;
    write_inputs(&short, RigMode::Ideal, 1, &inputs);
    let tmp = dir.join("tmp");
    std::fs::create_dir_all(&tmp).unwrap();
    let out = Command::new("python3")
        .arg(common::root().join("tests/fmu/fmpy_driver.py"))
        .args([
            "leak",
            fmu.to_str().unwrap(),
            inputs.to_str().unwrap(),
            "0.002",
        ])
        .env("TMPDIR", &tmp)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let report: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    // While it runs, its element FMU is unpacked; after, nothing is left.
    assert!(report["during"].as_u64().unwrap() >= 1, "{report}");
    assert_eq!(report["after"], 0, "{report}");
}

/// fmi-sim (crates.io, rust-fmi's simulator), or `None` (the test says it skips; it fails
/// when TRUCKRIDE_REQUIRE_FMI_SIM is set, as CI sets it). `TRUCKRIDE_FMI_SIM` names it, else
/// the `fmi-sim` on PATH.
fn fmi_sim() -> Option<PathBuf> {
    let named = std::env::var_os("TRUCKRIDE_FMI_SIM").map(PathBuf::from);
    let on_path = || {
        std::env::var_os("PATH").and_then(|p| {
            std::env::split_paths(&p)
                .map(|d| d.join("fmi-sim"))
                .find(|f| f.is_file())
        })
    };
    let found = named.filter(|p| p.is_file()).or_else(on_path);
    if found.is_none() {
        assert!(
            std::env::var_os("TRUCKRIDE_REQUIRE_FMI_SIM").is_none(),
            "TRUCKRIDE_REQUIRE_FMI_SIM is set and fmi-sim is not found (cargo install fmi-sim)"
        );
        eprintln!("skipped: no fmi-sim (cargo install fmi-sim; it needs libclang)");
    }
    found
}

/// A second FMI master no one here wrote (fmi-sim, in Rust over its own FMI bindings):
/// the truck's outputs at their time stamps are `run`'s samples there (FMI 2.0: fmi-sim
/// 0.7.0 refuses FMI 3.0 descriptions whose `<Float64>` has a `unit`, an attribute the
/// standard gives it and FMPy's validator accepts). fmi-sim reads the outputs of a point before it sets that point's inputs, so
/// the channels compared are those the plates' motion at the point does not enter
/// directly (positions, the seat's and cab's motion); FMPy's own loop does the same, and
/// `a_truck_with_fmu_elements_...` holds the others with inputs set first.
#[test]
fn a_second_master_gives_the_runs_samples_at_their_times() {
    if python_with_fmpy().is_none() {
        return;
    }
    let Some(sim) = fmi_sim() else { return };
    let dir = common::scratch("fmu-fmi-sim");
    let mut scene = Scene::load(&common::scene_path("bump-10kmh.toml")).unwrap();
    scene.duration_s = 4.0;
    let description = truckride::vehicle::Description::load(&scene.truck_file).unwrap();
    let run = run_scene(&scene, &description, &[ModelKind::Multibody]).unwrap();
    let series = &run.models[0].series;
    let every = scene.steps_per_output();
    // The inputs as arrow's CSV reader takes them: every number a float.
    let inputs = dir.join("inputs.csv");
    write_inputs(&scene, RigMode::Ideal, 1, &inputs);
    let text = std::fs::read_to_string(&inputs).unwrap();
    let floats: String = text
        .lines()
        .enumerate()
        .map(|(i, l)| {
            if i == 0 {
                return format!("{l}\n");
            }
            let cells: Vec<String> = l
                .split(',')
                .map(|c| format!("{:?}", c.parse::<f64>().unwrap()))
                .collect();
            format!("{}\n", cells.join(","))
        })
        .collect();
    std::fs::write(&inputs, floats).unwrap();
    for file in ["t2.fmu"] {
        let fmu = export(&dir, file, &[]);
        let out = dir.join(format!("{file}.csv"));
        let status = Command::new(&sim)
            .arg("--model")
            .arg(&fmu)
            .arg("-i")
            .arg(&inputs)
            .arg("-o")
            .arg(&out)
            .args([
                "co-simulation",
                "--step",
                "0.002",
                "-s",
                "0",
                "-f",
                "4.0",
                "-n",
                "0",
            ])
            .stdout(std::process::Stdio::null())
            .stderr(std::process::Stdio::piped())
            .output()
            .unwrap();
        assert!(
            status.status.success(),
            "fmi-sim {file}: {}",
            String::from_utf8_lossy(&status.stderr)
        );
        let got = read_csv(&out);
        for c in [
            "seat.acceleration_m_s2",
            "seat.displacement_m",
            "cabin.acceleration_m_s2",
            "cabin_pitch.angle_rad",
            "chassis.displacement_m",
        ] {
            let ran = series
                .get(&format!("multibody.{c}"))
                .or_else(|| series.get(c))
                .unwrap_or_else(|| panic!("the run has no {c}"));
            let d = difference(column(&got, c), ran, every);
            assert!(
                d < 1e-9,
                "fmi-sim {file}: {c} differs from the run by {d:e}"
            );
            assert!(rms(ran) > 1e-5, "{c} barely moves");
        }
    }
}
