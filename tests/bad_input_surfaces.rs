//! The bad-input suite of the surfaces that landed after the first reliability round (RPC
//! III files, studies, shards and merge, Slurm scripts, the full truck's laws, the rig,
//! the explorer), by class: sizes taken from files and options, special files, a failed
//! run's outputs, values that reach shell scripts, input accepted without a word, vague
//! messages, valid input refused. Same harness as `bad_input_suite.rs`: each case in a
//! folder of its own, asserting the exit code, a located message, no file added, changed
//! or removed, no crash, no temporary file, and an end in good time (a read that blocks
//! fails the case). `--nocapture` prints the counts per class.

mod common;
#[path = "common/suite.rs"]
mod suite;

use std::collections::BTreeMap;

use suite::*;
use truckride::excitation::PlateSamples;
use truckride::rpc3::DataType;

/// A run of a scene.
fn run(scene: &str) -> Vec<String> {
    [
        "run",
        scene,
        "--rrd",
        "out/case.rrd",
        "--csv",
        "out/case.csv",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect()
}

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

fn bytes(file: &str, b: Vec<u8>) -> Edit {
    Edit::Write {
        file: file.to_string(),
        bytes: b,
    }
}

/// A drive file of four plates: a 10 mm, 1 Hz sine for `duration_s` every 2 ms.
fn drive_bytes(duration_s: f64) -> Vec<u8> {
    let step_s = 0.002;
    let n = (duration_s / step_s).round() as usize + 1;
    let z = |i: usize| 0.01 * (std::f64::consts::TAU * i as f64 * step_s).sin();
    let plates = PlateSamples {
        plates: Default::default(),
        step_s,
        displacement_m: (0..n)
            .map(|i| [z(i), z(i), -z(i), -z(i), 0.0, 0.0, 0.0, 0.0])
            .collect(),
        velocity_m_s: vec![[0.0; truckride::vehicle::MAX_PLATES]; n],
    };
    truckride::drive::drive_file(&plates)
        .to_bytes(DataType::FloatingPoint)
        .unwrap()
}

/// The bytes with one header record's value replaced.
fn with_value(bytes: &[u8], key: &str, value: &str) -> Vec<u8> {
    let mut b = bytes.to_vec();
    let at = (0..b.len() / 128)
        .map(|i| i * 128)
        .find(|&at| b[at..at + 32].starts_with(key.as_bytes()) && b[at + key.len()] == 0)
        .unwrap_or_else(|| panic!("no {key}"));
    for x in &mut b[at + 32..at + 128] {
        *x = 0;
    }
    b[at + 32..at + 32 + value.len()].copy_from_slice(value.as_bytes());
    b
}

/// A scene replaying `file` (relative to the scenes folder).
fn replay_scene(file: &str, extra: &str) -> Edit {
    write(
        "scenes/replay.toml",
        &format!(
            "duration_s = 4.0\ntime_step_s = 0.002\noutput_rate_hz = 500.0\nmodels = [\"linear\", \"multibody\"]\n\n[[excitation]]\ntype = \"replay\"\nfile = \"{file}\"\n{extra}"
        ),
    )
}

/// A part file of a small study (shard 0 of 2), made once by the binary.
fn part_json() -> serde_json::Value {
    static PART: std::sync::OnceLock<serde_json::Value> = std::sync::OnceLock::new();
    PART.get_or_init(|| {
        let dir = common::scratch("surfaces-part");
        copy_tree(&common::root().join("models"), &dir.join("models"));
        copy_tree(&common::root().join("scenes"), &dir.join("scenes"));
        let (code, _, err) = common::truckride_in(
            &dir,
            &[
                "sweep",
                "--param",
                "seat.k=30000:90000:4",
                "--shard",
                "0/2",
                "--part-out",
                "part.json",
            ],
        );
        assert_eq!(code, 0, "{err}");
        serde_json::from_str(&std::fs::read_to_string(dir.join("part.json")).unwrap()).unwrap()
    })
    .clone()
}

/// Class 1: sizes and counts from files and options, checked before anything is sized by
/// them.
fn size_cases() -> Vec<Case> {
    let c = "sizes";
    let mut out = Vec::new();
    let good = drive_bytes(4.0);
    for (key, values) in [
        (
            "FRAMES",
            &[
                "1152921504606846976",
                "9223372036854775807",
                "18014398509481984",
                "1000000000000",
            ][..],
        ),
        (
            "CHANNELS",
            &["1152921504606846976", "4294967296", "100000"][..],
        ),
        (
            "PTS_PER_GROUP",
            &["1152921504606846976", "2305843009213693952"][..],
        ),
        (
            "NUM_HEADER_BLOCKS",
            &["1152921504606846976", "9223372036854775807", "100000"][..],
        ),
        (
            "NUM_PARAMS",
            &["4611686018427387904", "9223372036854775807"][..],
        ),
        (
            "SAMPLES",
            &["1152921504606846976", "9223372036854775807"][..],
        ),
    ] {
        for v in values {
            out.push(case_of(
                c,
                format!("RPC III {key} = {v}"),
                vec![
                    bytes("scenes/d.drv", with_value(&good, key, v)),
                    replay_scene("d.drv", ""),
                ],
                run("scenes/replay.toml"),
                refused(&["d.drv", "RPC III"]),
            ));
        }
    }
    // FRAMES + 2^62: every size computed from it wraps to the file's true size in 64-bit
    // arithmetic (2^61 more groups of 2048 four-byte samples in four channels are 2^76
    // bytes), so only checked arithmetic tells.
    let frames: u64 = {
        let at = (0..good.len() / 128)
            .map(|i| i * 128)
            .find(|&at| good[at..at + 32].starts_with(b"FRAMES\0"))
            .unwrap();
        String::from_utf8_lossy(&good[at + 32..at + 128])
            .trim_end_matches('\0')
            .trim()
            .parse()
            .unwrap()
    };
    let wrapped = (frames + (1u64 << 62)).to_string();
    out.push(case_of(
        c,
        format!("RPC III FRAMES = {wrapped} (wraps to the file's size)"),
        vec![
            bytes("scenes/d.drv", with_value(&good, "FRAMES", &wrapped)),
            replay_scene("d.drv", ""),
        ],
        run("scenes/replay.toml"),
        refused(&["d.drv", "RPC III", "FRAMES", "2^64"]),
    ));
    for n in [
        "1000000000000",
        "18446744073709551615",
        "10000001",
        "99999999999999999999",
    ] {
        out.push(case_of(
            c,
            format!("--param with {n} points"),
            vec![],
            args(&["sweep", "--param", &format!("seat.k=30000:90000:{n}")]),
            refused(&["--param", "seat.k"]),
        ));
    }
    out.push(case_of(
        c,
        "a grid of 10^4 x 10^4 designs".into(),
        vec![],
        args(&[
            "sweep",
            "--param",
            "seat.k=30000:90000:10000",
            "--param",
            "seat.c=500:3000:10000",
        ]),
        refused(&["designs"]),
    ));
    for n in ["1000000000000", "18446744073709551615"] {
        out.push(case_of(
            c,
            format!("--samples {n}"),
            vec![],
            args(&[
                "sweep",
                "--param",
                "seat.k=30000:90000",
                "--design",
                "lhs",
                "--samples",
                n,
            ]),
            refused(&["--samples"]),
        ));
    }
    for n in ["1000000000", "10001", "18446744073709551615"] {
        out.push(case_of(
            c,
            format!("slurm --shards {n}"),
            vec![],
            args(&[
                "slurm",
                "sweep",
                "--param",
                "seat.k=30000:90000:3",
                "--shards",
                n,
                "--out",
                "out/slurm",
            ]),
            refused(&["--shards"]),
        ));
        out.push(case_of(
            c,
            format!("--shard 0/{n}"),
            vec![],
            args(&[
                "sweep",
                "--param",
                "seat.k=30000:90000:3",
                "--shard",
                &format!("0/{n}"),
                "--part-out",
                "out/p.json",
            ]),
            refused(&["--shard"]),
        ));
    }
    // A part file whose counts are huge: its shard count (not covered by the study's
    // hash) and its study's design count (covered by it).
    for (what, edit) in [
        (
            "shard count 10^12",
            ("shard", "count", serde_json::json!(1_000_000_000_000u64)),
        ),
        (
            "shard count 2^63",
            (
                "shard",
                "count",
                serde_json::json!(9_223_372_036_854_775_807u64),
            ),
        ),
        (
            "designs_total 10^15",
            (
                "header",
                "designs_total",
                serde_json::json!(1_000_000_000_000_000u64),
            ),
        ),
    ] {
        let mut p = part_json();
        p[edit.0][edit.1] = edit.2;
        out.push(case_of(
            c,
            format!("merge: a part with {what}"),
            vec![write("out/part-a.json", &p.to_string())],
            args(&["merge", "out/part-a.json", "--json"]),
            refused(&["out/part-a.json"]),
        ));
    }
    for period in ["1000000", "1e12", "1e300"] {
        out.push(case_of(
            c,
            format!("multisine of period {period} s"),
            vec![write(
                "scenes/ms.toml",
                &format!(
                    "duration_s = 4.0\ntime_step_s = 0.002\noutput_rate_hz = 500.0\n[rig]\nmode = \"ideal\"\n[[excitation]]\ntype = \"multisine\"\namplitude_m = 0.001\nstart_hz = 0.5\nend_hz = 50.0\nperiod_s = {period}\n"
                ),
            )],
            run("scenes/ms.toml"),
            refused(&["scenes/ms.toml", "period_s"]),
        ));
    }
    out
}

/// Class 2: special files as inputs: refused as not regular files, never read.
fn special_file_cases() -> Vec<Case> {
    let c = "special-files";
    let mut out = Vec::new();
    let fifo = |p: &str| Edit::Fifo { path: p.into() };
    for (name, target, kind) in [
        ("a FIFO", "fifo", "FIFO"),
        ("/dev/zero", "/dev/zero", "character device"),
        ("/dev/null", "/dev/null", "character device"),
        ("/dev/urandom", "/dev/urandom", "character device"),
    ] {
        let make = if target == "fifo" {
            vec![fifo("scenes/fifo")]
        } else {
            vec![]
        };
        let file = if target == "fifo" { "fifo" } else { target };
        for (what, extra) in [
            ("CSV replay", "format = \"csv\"\n"),
            ("RPC III replay", "format = \"rpc3\"\n"),
        ] {
            let mut e = make.clone();
            e.push(replay_scene(file, extra));
            out.push(case_of(
                c,
                format!("{name} as a {what}"),
                e,
                run("scenes/replay.toml"),
                refused(&[file, kind]),
            ));
        }
        let rel = if target == "fifo" {
            "scenes/fifo"
        } else {
            target
        };
        out.push(case_of(
            c,
            format!("{name} as a part to merge"),
            make.clone(),
            args(&["merge", rel]),
            refused(&[rel, kind]),
        ));
        out.push(case_of(
            c,
            format!("{name} as an iteration target"),
            make.clone(),
            args(&["iterate", "scenes/bump-10kmh.toml", "--target", rel]),
            refused(&[rel, kind]),
        ));
        out.push(case_of(
            c,
            format!("{name} as the scene"),
            make.clone(),
            run(rel),
            refused(&[rel, kind]),
        ));
        out.push(case_of(
            c,
            format!("{name} as the truck file"),
            make.clone(),
            args(&["modes", "--truck", rel]),
            refused(&[rel, kind]),
        ));
        out.push(case_of(
            c,
            format!("{name} as a measured CSV"),
            make.clone(),
            args(&["comfort", rel, "--rate", "500"]),
            refused(&[rel, kind]),
        ));
        if target == "fifo" {
            out.push(case_of(
                c,
                format!("{name} as the URDF"),
                vec![
                    fifo("models/fifo.urdf"),
                    replace(
                        "models/truck.toml",
                        "urdf = \"truck.urdf\"",
                        "urdf = \"fifo.urdf\"",
                    ),
                ],
                args(&["modes"]),
                refused(&["fifo.urdf", kind]),
            ));
            out.push(case_of(
                c,
                format!("{name} as the rig file"),
                vec![
                    fifo("models/fifo-rig.toml"),
                    replace(
                        "models/truck.toml",
                        "rig = \"rig.toml\"",
                        "rig = \"fifo-rig.toml\"",
                    ),
                ],
                run("scenes/iso8608-class-c-60kmh-servo.toml"),
                refused(&["fifo-rig.toml", kind]),
            ));
            out.push(case_of(
                c,
                format!("{name} as --part-out (read back to resume)"),
                make.clone(),
                args(&[
                    "sweep",
                    "--param",
                    "seat.k=30000:90000:3",
                    "--shard",
                    "0/2",
                    "--part-out",
                    rel,
                ]),
                refused(&["--part-out", kind]),
            ));
        }
    }
    out
}

/// Class 3: a run whose one output fails leaves none of them.
fn atomic_cases() -> Vec<Case> {
    let c = "atomic-outputs";
    let mut out = Vec::new();
    for (name, full) in [
        ("--drive-out", "--drive-out"),
        ("--response-out", "--response-out"),
    ] {
        for fmt in ["", "--json"] {
            let mut a = args(&[
                "run",
                "scenes/bump-10kmh.toml",
                "--csv",
                "out/run.csv",
                "--rrd",
                "out/run.rrd",
                full,
                "/dev/full",
            ]);
            if !fmt.is_empty() {
                a.push(fmt.into());
            }
            out.push(case_of(
                c,
                format!("run with {name} /dev/full {fmt}"),
                vec![],
                a,
                refused(&["/dev/full", "disk is full"]),
            ));
        }
    }
    out.push(case_of(
        c,
        "run with the CSV on /dev/full".into(),
        vec![],
        args(&[
            "run",
            "scenes/bump-10kmh.toml",
            "--csv",
            "/dev/full",
            "--rrd",
            "out/run.rrd",
            "--drive-out",
            "out/d.drv",
        ]),
        refused(&["/dev/full"]),
    ));
    out.push(case_of(
        c,
        "run with the recording on /dev/full".into(),
        vec![],
        args(&[
            "run",
            "scenes/bump-10kmh.toml",
            "--csv",
            "out/run.csv",
            "--rrd",
            "/dev/full",
        ]),
        refused(&["/dev/full"]),
    ));
    out.push(case_of(
        c,
        "frf with its CSV on /dev/full".into(),
        vec![],
        args(&["frf", "--csv", "/dev/full", "--json"]),
        refused(&["/dev/full"]),
    ));
    out.push(case_of(
        c,
        "sweep with its CSV on /dev/full and charts".into(),
        vec![],
        args(&[
            "sweep",
            "--param",
            "seat.k=30000:90000:3",
            "--csv",
            "/dev/full",
            "--plot",
            "out/charts",
        ]),
        refused(&["/dev/full"]),
    ));
    out
}

/// Class 4: values that reach Slurm's scripts: checked against what Slurm accepts,
/// control characters refused, the merge's outputs checked when the scripts are written.
fn script_cases() -> Vec<Case> {
    let c = "scripts";
    let mut out = Vec::new();
    let slurm = |extra: &[&str]| {
        let mut a = args(&[
            "slurm",
            "sweep",
            "--param",
            "seat.k=30000:90000:3",
            "--shards",
            "2",
            "--out",
            "out/slurm",
        ]);
        a.extend(extra.iter().map(|s| s.to_string()));
        a
    };
    for p in [
        "debug\necho X",
        "debug;echo X",
        "a b",
        "$(echo X)",
        "debug'x",
        "",
        "debug,,batch",
        "déb",
    ] {
        out.push(case_of(
            c,
            format!("--partition {p:?}"),
            vec![],
            slurm(&["--partition", p]),
            refused(&["--partition"]),
        ));
    }
    for t in [
        "1:00:00\necho X",
        "abc",
        "1-2-3",
        "1:2:3:4",
        "9999999999",
        "-1",
        "1:00:00 ; rm -rf x",
        "",
    ] {
        out.push(case_of(
            c,
            format!("--time {t:?}"),
            vec![],
            slurm(&["--time", t]),
            refused(&["--time"]),
        ));
    }
    for o in ["out/a\nb", "out/a b", "out/a\"b", "out/a'b"] {
        out.push(case_of(
            c,
            format!("--out {o:?}"),
            vec![],
            args(&[
                "slurm",
                "sweep",
                "--param",
                "seat.k=30000:90000:3",
                "--shards",
                "2",
                "--out",
                o,
            ]),
            refused(&["--out"]),
        ));
    }
    out.push(case_of(
        c,
        "--binary with a newline".into(),
        vec![],
        slurm(&["--binary", "/usr/bin/x\necho X"]),
        refused(&["--binary"]),
    ));
    out.push(case_of(
        c,
        "a study argument with a newline".into(),
        vec![],
        slurm(&["--objective", "seat.a_w_m_s2\necho X"]),
        refused(&["control character"]),
    ));
    for (what, extra) in [
        (
            "the merge's CSV is the truck file",
            vec!["--csv", "models/truck.toml"],
        ),
        (
            "the merge's CSV is the scene",
            vec!["--csv", "scenes/bump-10kmh.toml"],
        ),
        (
            "the merge's charts are a file",
            vec!["--plot", "models/truck.urdf"],
        ),
    ] {
        out.push(case_of(
            c,
            what.into(),
            vec![],
            slurm(&extra),
            refused(&["the merge"]),
        ));
    }
    for ok in [
        vec!["--partition", "debug"],
        vec!["--partition", "debug,batch"],
        vec!["--time", "1-00:00:00"],
        vec!["--time", "30"],
        vec!["--time", "UNLIMITED"],
    ] {
        out.push(case_of(
            c,
            format!("accepted: {ok:?}"),
            vec![],
            slurm(&ok),
            Expect::Accepted,
        ));
    }
    out
}

/// Class 5: input that no run can use, or that is implausible, said so.
fn silent_cases() -> Vec<Case> {
    let c = "silent";
    let mut out = Vec::new();
    let good = drive_bytes(4.0);
    for s in ["0", "-1", "-1e-9", "-0"] {
        out.push(case_of(
            c,
            format!("RPC III float data with SCALE.CHAN_1 = {s}"),
            vec![
                bytes("scenes/d.drv", with_value(&good, "SCALE.CHAN_1", s)),
                replay_scene("d.drv", ""),
            ],
            run("scenes/replay.toml"),
            refused(&["d.drv", "SCALE.CHAN_1"]),
        ));
    }
    for (a, b) in [(1, 2), (1, 4), (3, 4)] {
        out.push(case_of(
            c,
            format!("RPC III channels {a} and {b} with one description"),
            vec![
                bytes(
                    "scenes/d.drv",
                    with_value(
                        &good,
                        &format!("DESC.CHAN_{b}"),
                        ["front_left", "front_right", "rear_left", "rear_right"][a - 1],
                    ),
                ),
                replay_scene("d.drv", ""),
            ],
            run("scenes/replay.toml"),
            refused(&["d.drv", "same description"]),
        ));
    }
    for (lo, hi) in [
        ("seat_damped_hz>=5", "seat_damped_hz<=1"),
        ("seat.a_w_m_s2>=2", "seat.a_w_m_s2<=1"),
        (
            "cabin_mount_front.max_travel_m>=0.1",
            "cabin_mount_front.max_travel_m<=0.01",
        ),
    ] {
        for order in [[lo, hi], [hi, lo]] {
            out.push(case_of(
                c,
                format!("constraints {} and {}", order[0], order[1]),
                vec![],
                args(&[
                    "sweep",
                    "--param",
                    "seat.k=30000:90000:3",
                    "--constraint",
                    order[0],
                    "--constraint",
                    order[1],
                ]),
                refused(&["--constraint", "no design can meet both"]),
            ));
        }
    }
    for (what, a) in [
        (
            "lhs",
            args(&[
                "sweep",
                "--param",
                "seat.k=30000:90000:7",
                "--design",
                "lhs",
                "--samples",
                "4",
                "--json",
            ]),
        ),
        (
            "sobol",
            args(&[
                "sweep",
                "--param",
                "seat.k=30000:90000:7",
                "--design",
                "sobol",
                "--samples",
                "4",
                "--json",
            ]),
        ),
        (
            "optimise",
            args(&[
                "optimise",
                "--param",
                "seat.k=30000:90000:7",
                "--max-evaluations",
                "30",
                "--json",
            ]),
        ),
    ] {
        out.push(case_of(
            c,
            format!(":N with {what}"),
            vec![],
            a,
            warned(&["--param 'seat.k'", "is used only by a grid"]),
        ));
    }
    for (what, a) in [
        (
            "one key twice in a --param",
            args(&["sweep", "--param", "seat.k,seat.k=30000:90000:3"]),
        ),
        (
            "one field in two --param",
            args(&[
                "sweep",
                "--param",
                "seat.k=30000:90000:3",
                "--param",
                "seat.k=1:2:2",
            ]),
        ),
        (
            "a group and its member",
            args(&[
                "sweep",
                "--param",
                "cabin_mount_front.k=20000:30000:2",
                "--param",
                "cabin_mount_front_left.k=20000:30000:2",
            ]),
        ),
        (
            "a group and its member in one --param",
            args(&["sweep", "--param", "seat.c,seat_driver.c=500:900:2"]),
        ),
    ] {
        out.push(case_of(c, what.into(), vec![], a, refused(&["--param"])));
    }
    let zeros: String = std::iter::once("t,front_left.acc\n".to_string())
        .chain((0..2000).map(|i| format!("{},0\n", i as f64 * 0.002)))
        .collect();
    out.push(case_of(
        c,
        "an all-zero iteration target".into(),
        vec![write("out/target.csv", &zeros)],
        args(&[
            "iterate",
            "scenes/bump-10kmh.toml",
            "--target",
            "out/target.csv",
        ]),
        refused(&["out/target.csv", "zero throughout"]),
    ));
    let target: String = std::iter::once("t,multibody.front_axle.acceleration_m_s2\n".to_string())
        .chain((0..2000).map(|i| format!("{},{}\n", i as f64 * 0.002, (i as f64 * 0.05).sin())))
        .collect();
    for band in ["0.25:300", "0.25:250.5", "100:1000"] {
        out.push(case_of(
            c,
            format!("an iteration band {band} Hz over a 500 Hz target"),
            vec![write("out/target.csv", &target)],
            args(&[
                "iterate",
                "scenes/bump-10kmh.toml",
                "--target",
                "out/target.csv",
                "--band-hz",
                band,
            ]),
            refused(&["--band-hz", "Nyquist"]),
        ));
    }
    let limit = "<limit lower=\"-0.125\" upper=\"0.125\" effort=\"130000\" velocity=\"2.0\"/>";
    for (what, to) in [
        (
            "lower above upper",
            "<limit lower=\"0.125\" upper=\"-0.125\" effort=\"130000\" velocity=\"2.0\"/>",
        ),
        (
            "zero velocity",
            "<limit lower=\"-0.125\" upper=\"0.125\" effort=\"130000\" velocity=\"0\"/>",
        ),
        (
            "negative velocity",
            "<limit lower=\"-0.125\" upper=\"0.125\" effort=\"130000\" velocity=\"-2\"/>",
        ),
        (
            "negative effort",
            "<limit lower=\"-0.125\" upper=\"0.125\" effort=\"-5\" velocity=\"2.0\"/>",
        ),
        (
            "zero effort",
            "<limit lower=\"-0.125\" upper=\"0.125\" effort=\"0\" velocity=\"2.0\"/>",
        ),
        ("no <limit>", ""),
    ] {
        for nth in [0, 3] {
            out.push(case_of(
                c,
                format!("plate joint {nth}: {what}"),
                vec![replace_nth("models/truck.urdf", limit, to, nth)],
                run("scenes/bump-10kmh.toml"),
                refused(&["truck.urdf", "plate '", "actuator"]),
            ));
        }
    }
    for p in ["1e300", "1.0e9"] {
        out.push(case_of(
            c,
            format!("servo supply pressure {p} Pa"),
            vec![replace(
                "scenes/iso8608-class-c-60kmh-servo.toml",
                "mode = \"servo\"\n",
                &format!("mode = \"servo\"\n\n[rig.servo]\nsupply_pressure_pa = {p}\n"),
            )],
            run("scenes/iso8608-class-c-60kmh-servo.toml"),
            warned(&["supply_pressure_pa"]),
        ));
    }
    out.push(case_of(
        c,
        "[rig.servo] on an ideal rig".into(),
        vec![replace(
            "scenes/bump-10kmh.toml",
            "[rig]\nmode = \"ideal\"\n",
            "[rig]\nmode = \"ideal\"\n[rig.servo]\nposition_gain_1_s = 50.0\n",
        )],
        args(&[
            "run",
            "scenes/bump-10kmh.toml",
            "--rrd",
            "out/r.rrd",
            "--json",
        ]),
        warned(&["[rig.servo]", "ignored"]),
    ));
    for mu in ["0", "0.0"] {
        out.push(case_of(
            c,
            format!("a tyre with friction_coefficient = {mu}"),
            vec![],
            args(&[
                "modes",
                "--set",
                &format!("tyre_front.friction_coefficient={mu}"),
            ]),
            refused(&["friction_coefficient"]),
        ));
    }
    out.push(case_of(
        c,
        "the full truck's frame with k_roll = 0".into(),
        vec![],
        args(&[
            "modes",
            "--truck",
            "models/full-truck/truck.toml",
            "--set",
            "frame_torsion.k_roll=0",
        ]),
        refused(&["full-truck/truck.toml", "frame_torsion", "k_roll"]),
    ));
    out.push(case_of(
        c,
        "the full truck's seat friction of 0 N".into(),
        vec![],
        args(&[
            "modes",
            "--truck",
            "models/full-truck/truck.toml",
            "--set",
            "seat_friction.friction_n=0",
            "--json",
        ]),
        warned(&["seat_friction_driver", "gives no force"]),
    ));
    let short = drive_bytes(2.0);
    out.push(case_of(
        c,
        "a replay that ends before the run".into(),
        vec![bytes("scenes/d.drv", short), replay_scene("d.drv", "")],
        args(&["run", "scenes/replay.toml", "--rrd", "out/r.rrd", "--json"]),
        warned(&["d.drv", "ends at 2 s", "hold its last row"]),
    ));
    out.push(case_of(
        c,
        "a scenes folder none of whose files loads".into(),
        vec![
            write("broken/a.toml", "duration_s = \"x\"\n"),
            write("broken/b.toml", "not toml ["),
        ],
        args(&["explore", "--port", "0", "--scenes", "broken"]),
        refused(&[
            "--scenes broken",
            "none of its scene files loads",
            "a.toml",
            "b.toml",
        ]),
    ));
    out
}

/// Class 6: messages that say where the problem is.
fn vague_cases() -> Vec<Case> {
    let c = "vague";
    let mut out = Vec::new();
    let good = drive_bytes(4.0);
    out.push(case_of(
        c,
        "an RPC III file labelled BINARY_IEEE_BIG_END that is little-endian".into(),
        vec![
            bytes(
                "scenes/d.drv",
                with_value(&good, "FORMAT", "BINARY_IEEE_BIG_END"),
            ),
            replay_scene("d.drv", ""),
        ],
        run("scenes/replay.toml"),
        refused(&["d.drv", "byte order", "FORMAT"]),
    ));
    for dt in ["1e-9", "1e-7", "2e-6"] {
        out.push(case_of(
            c,
            format!("an RPC III DELTA_T of {dt} s"),
            vec![
                bytes("scenes/d.drv", with_value(&good, "DELTA_T", dt)),
                replay_scene("d.drv", ""),
            ],
            run("scenes/replay.toml"),
            refused(&["d.drv", "DELTA_T"]),
        ));
    }
    // Parts that merge wrongly, each named.
    let p = part_json();
    let mut cut = p.clone();
    let designs = cut["designs"].as_array().unwrap().clone();
    cut["designs"] = serde_json::json!(designs[..1]);
    cut["designs_checksum"] = serde_json::json!(truckride::fingerprint::fnv1a_hex(
        serde_json::to_string(&cut["designs"]).unwrap().as_bytes()
    ));
    out.push(case_of(
        c,
        "merge: a part that lost a design".into(),
        vec![write("out/part-cut.json", &cut.to_string())],
        args(&["merge", "out/part-cut.json"]),
        refused(&["out/part-cut.json"]),
    ));
    let mut other = p.clone();
    other["shard"]["index"] = serde_json::json!(1);
    out.push(case_of(
        c,
        "merge: a part whose designs are another shard's".into(),
        vec![
            write("out/part-b.json", &other.to_string()),
            write("out/part-a.json", &p.to_string()),
        ],
        args(&["merge", "out/part-a.json", "out/part-b.json"]),
        refused(&["out/part-b.json"]),
    ));
    out.push(case_of(
        c,
        "merge: the same part twice".into(),
        vec![
            write("out/part-a.json", &p.to_string()),
            write("out/part-c.json", &p.to_string()),
        ],
        args(&["merge", "out/part-a.json", "out/part-c.json"]),
        refused(&["out/part-a.json", "out/part-c.json"]),
    ));
    out.push(case_of(
        c,
        "merge: a part missing".into(),
        vec![write("out/part-a.json", &p.to_string())],
        args(&["merge", "out/part-a.json"]),
        refused(&["1/2", "missing"]),
    ));
    out
}

/// Class 7: valid input that was refused.
fn valid_cases() -> Vec<Case> {
    let c = "valid";
    let mut out = Vec::new();
    // Rows on an exact 2 ms grid far into the file (times near 40 000 s carry 1e-12 s of
    // round-off): the interval is the grid's.
    let row = |i: u64| format!("{},0,0,0,0\n", i as f64 * 0.002);
    let text: String =
        std::iter::once("t,front_left,front_right,rear_left,rear_right\n".to_string())
            .chain((0..=2500).map(row))
            .chain((19_997_000..20_000_000).map(row))
            .collect();
    out.push(case_of(
        c,
        "a replay on an exact 2 ms grid reaching 40 000 s, at 500 Hz".into(),
        vec![
            write("scenes/grid.csv", &text),
            replay_scene("grid.csv", "format = \"csv\"\n"),
        ],
        args(&["run", "scenes/replay.toml", "--rrd", "out/r.rrd", "--json"]),
        warned(&["grid.csv", "its times reach 39999.998 s"]),
    ));
    out
}

fn all_cases() -> Vec<Case> {
    let mut v = size_cases();
    v.extend(special_file_cases());
    v.extend(atomic_cases());
    v.extend(script_cases());
    v.extend(silent_cases());
    v.extend(vague_cases());
    v.extend(valid_cases());
    v
}

/// The suite's counts per class.
#[test]
fn the_classes_have_their_cases() {
    let mut per: BTreeMap<&str, usize> = BTreeMap::new();
    for c in &all_cases() {
        *per.entry(c.category).or_default() += 1;
    }
    eprintln!(
        "cases per class: {per:?}, total {}",
        per.values().sum::<usize>()
    );
    assert_eq!(per.len(), 7);
    assert!(per.values().all(|n| *n >= 1));
    assert!(per.values().sum::<usize>() >= 150);
}

#[test]
fn sizes() {
    check("sizes", all_cases());
}

#[test]
fn special_files() {
    check("special-files", all_cases());
}

#[test]
fn atomic_outputs() {
    check("atomic-outputs", all_cases());
}

#[test]
fn scripts() {
    check("scripts", all_cases());
}

#[test]
fn silent_acceptance() {
    check("silent", all_cases());
}

#[test]
fn vague_messages() {
    check("vague", all_cases());
}

#[test]
fn valid_input() {
    check("valid", all_cases());
}
