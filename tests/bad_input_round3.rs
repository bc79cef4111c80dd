//! The bad-input suite of the third reliability round, by class: the FMU's surfaces (the
//! export's library, step and overrides), output options that did nothing, input that was
//! accepted in silence, answers that were vague, and the small faces. Same harness as
//! `bad_input_suite.rs`: each case in a folder of its own, asserting the exit code, a
//! located message, no file added, changed or removed, no crash, no temporary file, and
//! an end in good time. The FMI calls' own classes (statuses through a master) are in
//! `tests/fmu.rs`; the FMU elements' (timeouts, prints) in `tests/semi_active_fmu.rs`.
//! `--nocapture` prints the counts per class.

mod common;
#[path = "common/suite.rs"]
mod suite;

use suite::*;

fn args(a: &[&str]) -> Vec<String> {
    a.iter().map(|s| s.to_string()).collect()
}

fn case_of(
    category: &'static str,
    name: String,
    edits: Vec<Edit>,
    args: Vec<String>,
    expect: Expect,
) -> Case {
    Case {
        category,
        name,
        edits,
        args,
        expect,
    }
}

/// The FMU library `cargo build` put beside the binary.
fn fmu_library() -> std::path::PathBuf {
    let bin = std::path::Path::new(env!("CARGO_BIN_EXE_truckride"));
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

/// Class 1: the FMU's export is as strict as a run: the library, the step, the overrides.
fn fmu_cases() -> Vec<Case> {
    let c = "fmu-export";
    let mut out = Vec::new();
    let export = |extra: &[&str]| {
        let mut a = args(&["fmu", "--out", "out/truck.fmu"]);
        a.extend(extra.iter().map(|s| s.to_string()));
        a
    };
    let real = std::fs::read(fmu_library()).unwrap();
    for (name, bytes, says) in [
        (
            "a text file",
            b"not a library at all\n".to_vec(),
            "it is not a shared library",
        ),
        ("an empty file", Vec::new(), "it is not a shared library"),
        (
            "the first 64 bytes of the library",
            real[..64].to_vec(),
            "the FMU library",
        ),
        (
            "the first 4 KiB of the library",
            real[..4096].to_vec(),
            "the FMU library",
        ),
    ] {
        for fmi in ["2", "3"] {
            out.push(case_of(
                c,
                format!("--library {name}, FMI {fmi}"),
                vec![Edit::Write {
                    file: "lib/fake.so".into(),
                    bytes: bytes.clone(),
                }],
                export(&["--library", "lib/fake.so", "--fmi", fmi]),
                refused(&["lib/fake.so", says]),
            ));
        }
    }
    for fmi in ["2", "3"] {
        out.push(case_of(
            c,
            format!("--library the truckride program, FMI {fmi}"),
            vec![],
            export(&["--library", env!("CARGO_BIN_EXE_truckride"), "--fmi", fmi]),
            refused(&[
                "truckride",
                if fmi == "2" {
                    "does not export fmi2Instantiate"
                } else {
                    "does not export fmi3InstantiateCoSimulation"
                },
            ]),
        ));
    }
    for step in ["1e-9", "1e-7", "9e-7", "0", "-0.002", "NaN", "inf"] {
        out.push(case_of(
            c,
            format!("--time-step {step}"),
            vec![],
            export(&["--time-step", step]),
            refused(&["--time-step", "at least 1e-6 s"]),
        ));
    }
    for (field, a, b) in [
        ("seat.k", "60000", "62000"),
        ("cabin.mass", "1000", "1100"),
        ("cabin_mount_front.c", "5000", "5000"),
        ("tyre_front_left.k", "900000", "800000"),
    ] {
        for command in [export(&[]), args(&["run", "--model", "linear", "--no-rrd"])] {
            let mut a2 = command.clone();
            a2.extend(args(&[
                "--set",
                &format!("{field}={a}"),
                "--set",
                &format!("{field}={b}"),
            ]));
            out.push(case_of(
                c,
                format!("{} --set {field} twice", command[0]),
                vec![],
                a2,
                refused(&["--set", &format!("{field} is given twice")]),
            ));
        }
    }
    out
}

/// Class 2: output options that did nothing, said.
fn output_cases() -> Vec<Case> {
    let c = "outputs";
    let mut out = Vec::new();
    for word in [
        "yes", "false", "true", "no", "off", "on", "none", "FALSE", " no ",
    ] {
        out.push(case_of(
            c,
            format!("[outputs] rrd = \"{word}\""),
            vec![replace(
                "scenes/bump-10kmh.toml",
                "[outputs]",
                &format!("[outputs]\nrrd = \"{word}\""),
            )],
            args(&["run", "scenes/bump-10kmh.toml", "--model", "linear"]),
            refused(&["bump-10kmh.toml", "rrd", "is a string", "rrd = false"]),
        ));
    }
    let no_recording = || {
        vec![replace(
            "scenes/bump-10kmh.toml",
            "[outputs]",
            "[outputs]\nrrd = false",
        )]
    };
    out.push(case_of(
        c,
        "--spawn with the scene's rrd = false".into(),
        no_recording(),
        args(&[
            "run",
            "scenes/bump-10kmh.toml",
            "--model",
            "linear",
            "--spawn",
        ]),
        refused(&["--spawn", "writes no recording"]),
    ));
    for id in ["my-run", "x"] {
        out.push(case_of(
            c,
            format!("--recording-id {id} with the scene's rrd = false"),
            no_recording(),
            args(&[
                "run",
                "scenes/bump-10kmh.toml",
                "--model",
                "linear",
                "--recording-id",
                id,
            ]),
            refused(&["--recording-id", "writes no recording"]),
        ));
        out.push(case_of(
            c,
            format!("--recording-id {id} with --no-rrd"),
            vec![],
            args(&["run", "--model", "linear", "--no-rrd", "--recording-id", id]),
            refused(&["--recording-id", "--no-rrd"]),
        ));
    }
    out
}

/// A scene of the thesis truck over `excitation`, 10 s, the half truck.
fn scene_with(excitation: &str) -> Edit {
    write(
        "scenes/case.toml",
        &format!(
            "duration_s = 10.0\ntime_step_s = 0.002\noutput_rate_hz = 500.0\nmodels = [\"linear\"]\n\n{excitation}"
        ),
    )
}

fn run_case_scene() -> Vec<String> {
    args(&[
        "run",
        "scenes/case.toml",
        "--no-rrd",
        "--csv",
        "out/case.csv",
    ])
}

/// Class 3: input accepted in silence, now refused where it is.
fn silent_cases() -> Vec<Case> {
    let c = "silent";
    let mut out = Vec::new();
    for h in ["-0.1", "-0.001", "0.0", "-1e-9"] {
        out.push(case_of(
            c,
            format!("a bump of height_m = {h}"),
            vec![scene_with(&format!(
                "[[excitation]]\ntype = \"bump\"\nheight_m = {h}\nlength_m = 0.5\nspeed_kmh = 10.0\n"
            ))],
            run_case_scene(),
            refused(&["case.toml", "excitation 1 (bump)", "height_m", "pothole"]),
        ));
    }
    for plate in ["front_left", "front_right", "rear_left", "rear_right"] {
        for kind in [
            "type = \"sine\"\namplitude_m = 0.01\nfrequency_hz = 2.0",
            "type = \"bump\"\nheight_m = 0.05\nlength_m = 0.5\nspeed_kmh = 10.0",
        ] {
            out.push(case_of(
                c,
                format!("{plate} listed twice ({})", &kind[6..12]),
                vec![scene_with(&format!(
                    "[[excitation]]\n{kind}\nplates = [\"{plate}\", \"rear_right\", \"{plate}\"]\n"
                ))],
                run_case_scene(),
                refused(&["case.toml", "plates", &format!("'{plate}' is listed twice")]),
            ));
        }
    }
    for (what, source) in [
        (
            "a sine tapered over 20 s",
            "type = \"sine\"\namplitude_m = 0.01\nfrequency_hz = 2.0\ntaper_s = 20.0",
        ),
        (
            "a sine tapered past the end",
            "type = \"sine\"\namplitude_m = 0.01\nfrequency_hz = 2.0\nstart_s = 8.0\ntaper_s = 3.0",
        ),
        (
            "a multisine tapered over 12 s",
            "type = \"multisine\"\namplitude_m = 0.001\nstart_hz = 1.0\nend_hz = 5.0\nperiod_s = 2.0\ntaper_s = 12.0",
        ),
        (
            "a multisine of one 40-s period (its default taper)",
            "type = \"multisine\"\namplitude_m = 0.001\nstart_hz = 1.0\nend_hz = 2.0\nperiod_s = 40.0",
        ),
    ] {
        out.push(case_of(
            c,
            what.into(),
            vec![scene_with(&format!("[[excitation]]\n{source}\n"))],
            run_case_scene(),
            refused(&["case.toml", "taper", "ends after the run's 10 s"]),
        ));
    }
    // The target's channel twice, under both its names.
    let target = |header: &str| -> String {
        let mut t = format!("time_s,{header}\n");
        for i in 0..200 {
            let x = (i as f64 * 0.05).sin();
            t += &format!("{},{x},{x}\n", i as f64 * 0.002);
        }
        t
    };
    for ch in [
        "front_axle.acceleration_m_s2",
        "cabin.acceleration_m_s2",
        "seat.acceleration_m_s2",
    ] {
        out.push(case_of(
            c,
            format!("a target with multibody.{ch} and {ch}"),
            vec![write(
                "target.csv",
                &target(&format!("multibody.{ch},{ch}")),
            )],
            args(&[
                "iterate",
                "scenes/iso8608-class-c-60kmh-servo.toml",
                "--target",
                "target.csv",
                "--max-iterations",
                "1",
            ]),
            refused(&["target.csv", "are one channel", ch]),
        ));
    }
    for d in ["1e12", "1e5", "3601"] {
        out.push(case_of(
            c,
            format!("optimise on a road of {d} s"),
            vec![],
            args(&[
                "optimise",
                "--param",
                "seat.k=30000:90000",
                "--road",
                "iso8608",
                "--duration-s",
                d,
            ]),
            refused(&["--duration-s", "at most 3600 s"]),
        ));
    }
    for (lower, upper) in [("0", "0"), ("0.1", "0.1"), ("0", "0.125"), ("-0.125", "0")] {
        out.push(case_of(
            c,
            format!("plate_front_left's stroke {lower}..{upper}"),
            vec![replace(
                "models/truck.urdf",
                "<limit lower=\"-0.125\" upper=\"0.125\" effort=\"130000\" velocity=\"2.0\"/>",
                &format!(
                    "<limit lower=\"{lower}\" upper=\"{upper}\" effort=\"130000\" velocity=\"2.0\"/>"
                ),
            )],
            args(&["run", "--model", "linear", "--no-rrd"]),
            refused(&["plate_front_left_actuator", "no stroke"]),
        ));
    }
    for a in ["0.1", "0.5", "1.0"] {
        out.push(case_of(
            c,
            format!("the rig's FRF at {a} m r.m.s."),
            vec![],
            args(&["frf", "--rig", "--amplitude-m", a]),
            refused(&["beyond plate", "stroke of +-0.125 m", "fits"]),
        ));
    }
    for k in ["1", "10", "40"] {
        out.push(case_of(
            c,
            format!("engine mounts of {k} N/m"),
            vec![],
            args(&[
                "run",
                "scenes/full-truck/bump-10kmh.toml",
                "--model",
                "linear",
                "--no-rrd",
                "--set",
                &format!("engine_mount.k={k}"),
            ]),
            refused(&[
                "truck.toml",
                "engine_mount_front_left",
                "engine_mount: 50000",
            ]),
        ));
    }
    for fmax in ["1e9", "5000", "1001"] {
        out.push(case_of(
            c,
            format!("frf --fmax {fmax}"),
            vec![],
            args(&["frf", "--fmax", fmax]),
            refused(&["--fmax", "at most 1000 Hz"]),
        ));
    }
    out
}

/// Class 4: answers that were vague, now naming the value, where it is and a sane range.
fn vague_cases() -> Vec<Case> {
    let c = "vague";
    let mut out = Vec::new();
    let linear = |set: &str| args(&["run", "--model", "linear", "--no-rrd", "--set", set]);
    for (set, says) in [
        (
            "tyre_front_left.k=0",
            "a tyre with no rate carries nothing (",
        ),
        ("tyre_rear_right.k=1", "tyre: 200000 to 5000000 N/m"),
        ("cabin.mass=1e-9", "cabin: 200 to 5000 kg"),
        ("chassis.mass=0.01", "chassis: 300 to 40000 kg"),
        (
            "cabin_mount_front.k=1e300",
            "cabin_mount: 5000 to 2000000 N/m",
        ),
        (
            "cabin_mount_rear.k=1e12",
            "cabin_mount: 5000 to 2000000 N/m",
        ),
        ("seat.c=1e12", "seat_suspension: 0 to 20000 N s/m"),
        ("suspension_front.k=3", "leaf_spring: 20000 to 2000000 N/m"),
    ] {
        out.push(case_of(
            c,
            format!("--set {set}"),
            vec![],
            linear(set),
            refused(&["truck.", says]),
        ));
    }
    // Past the typical range but not absurd: a warning with the range, the run goes on.
    for (set, says) in [
        (
            "seat.k=1000000",
            "seat_suspension: 2000 to 200000 N/m): is it right?",
        ),
        (
            "tyre_front.k=100000",
            "tyre: 200000 to 5000000 N/m): is it right?",
        ),
        ("cabin.mass=100", "cabin: 200 to 5000 kg): is it right?"),
        (
            "cabin_mount_rear.c=80000",
            "cabin_mount: 0 to 50000 N s/m): is it right?",
        ),
    ] {
        let mut a = linear(set);
        a.push("--json".into());
        out.push(case_of(
            c,
            format!("--set {set} (implausible)"),
            vec![],
            a,
            warned(&[says]),
        ));
    }
    // Sane values are taken without a word.
    for set in [
        "seat.k=60000",
        "cabin_mount_front.k=40000",
        "tyre_rear.c=3000",
    ] {
        out.push(case_of(
            c,
            format!("--set {set} (sane)"),
            vec![],
            linear(set),
            Expect::Accepted,
        ));
    }
    for (typo, meant) in [
        ("kk", "k"),
        ("k_laterl", "k_lateral"),
        ("cc", "c"),
        ("k_longitudnal", "k_longitudinal"),
    ] {
        out.push(case_of(
            c,
            format!("'{typo}' for '{meant}'"),
            vec![replace(
                "models/truck.toml",
                &format!("\n{meant} = "),
                &format!("\n{typo} = "),
            )],
            args(&["run", "--model", "linear", "--no-rrd"]),
            refused(&[
                "truck.toml:",
                &format!("unknown key '{typo}' (did you mean '{meant}'?)"),
            ]),
        ));
    }
    // A replay written by a spreadsheet of another locale.
    let semicolons = |decimal: &str| {
        let mut t = String::from("t;front_left;front_right;rear_left;rear_right\n");
        for i in 0..100 {
            let z = format!("0{decimal}00{}", i % 10);
            t += &format!("{i}{decimal}0;{z};{z};{z};{z}\n");
        }
        t
    };
    for decimal in [",", "."] {
        out.push(case_of(
            c,
            format!("a replay separated by ';' with decimal '{decimal}'"),
            vec![
                write("scenes/r.csv", &semicolons(decimal)),
                scene_with("[[excitation]]\ntype = \"replay\"\nfile = \"r.csv\"\n"),
            ],
            run_case_scene(),
            refused(&["r.csv:1", "separates its columns with ';'"]),
        ));
    }
    // Targets whose times run backwards or are in ms.
    let target = |time: &dyn Fn(usize) -> f64| -> String {
        let mut t = String::from("time_s,multibody.front_axle.acceleration_m_s2\n");
        for i in 0..200 {
            t += &format!("{},{}\n", time(i), (i as f64 * 0.05).sin());
        }
        t
    };
    for (what, time, says) in [
        (
            "backwards",
            &(|i: usize| 10.0 - i as f64 * 0.002) as &dyn Fn(usize) -> f64,
            "does not increase",
        ),
        (
            "in ms",
            &(|i: usize| i as f64 * 2.0),
            "are the times in ms?",
        ),
        (
            "at 10 Hz",
            &(|i: usize| i as f64 * 0.1),
            "are the times in ms?",
        ),
    ] {
        out.push(case_of(
            c,
            format!("a target whose times are {what}"),
            vec![write("target.csv", &target(time))],
            args(&[
                "iterate",
                "scenes/iso8608-class-c-60kmh-servo.toml",
                "--target",
                "target.csv",
                "--max-iterations",
                "1",
            ]),
            refused(&["target.csv", says]),
        ));
    }
    out.push(case_of(
        c,
        "fmu = \"\"".into(),
        vec![replace(
            "models/truck-skyhook-fmu.toml",
            "fmu = \"fmu/skyhook_damper.fmu\"",
            "fmu = \"\"",
        )],
        args(&[
            "run",
            "--truck",
            "models/truck-skyhook-fmu.toml",
            "--model",
            "linear",
            "--no-rrd",
        ]),
        refused(&["truck-skyhook-fmu.toml:", "fmu = \"\" names no file"]),
    ));
    out
}

/// Class 5: the small faces: what a message tells a new user to do.
fn face_cases() -> Vec<Case> {
    let c = "faces";
    let mut out = Vec::new();
    for scene in [
        "scenes/semi-active/class-c-60kmh-skyhook-fmu.toml",
        "scenes/semi-active/full-truck-class-b-60kmh-skyhook-fmu.toml",
    ] {
        out.push(case_of(
            c,
            format!("{scene} with its FMU not built"),
            vec![Edit::Remove {
                path: "models/fmu/skyhook_damper.fmu".into(),
            }],
            args(&["run", scene, "--model", "linear", "--no-rrd"]),
            refused(&["skyhook_damper.fmu", "it is not there", "build.py"]),
        ));
    }
    out
}

/// A study whose design fails says which and why in its text, not only in its JSON.
#[test]
fn a_study_says_in_its_text_why_a_design_failed() {
    let dir = common::scratch("round3-study-text");
    copy_tree(&common::root().join("models"), &dir.join("models"));
    copy_tree(&common::root().join("scenes"), &dir.join("scenes"));
    let (code, out, err) = common::truckride_in(
        &dir,
        &["sweep", "--param", "cabin_mount_front.k=1:100000:3"],
    );
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("designs evaluated: 2 of 3"), "{out}");
    assert!(
        out.contains("design cabin_mount_front.k = 1 failed: ")
            && out.contains("cabin_mount: 5000 to 2000000 N/m"),
        "{out}"
    );
}

fn all_cases() -> Vec<Case> {
    let mut all = fmu_cases();
    all.extend(output_cases());
    all.extend(silent_cases());
    all.extend(vague_cases());
    all.extend(face_cases());
    all
}

#[test]
fn the_classes_have_their_cases() {
    let all = all_cases();
    for (class, least) in [
        ("fmu-export", 25),
        ("outputs", 12),
        ("silent", 30),
        ("vague", 25),
        ("faces", 2),
    ] {
        let n = all.iter().filter(|c| c.category == class).count();
        assert!(n >= least, "{class}: {n} cases");
    }
}

#[test]
fn fmu_export() {
    check("fmu-export", all_cases());
}

#[test]
fn outputs() {
    check("outputs", all_cases());
}

#[test]
fn silent_acceptance() {
    check("silent", all_cases());
}

#[test]
fn vague_answers() {
    check("vague", all_cases());
}

#[test]
fn small_faces() {
    check("faces", all_cases());
}
