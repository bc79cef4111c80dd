//! MTS RPC III files: round trips, an implementation no one here wrote (PyPI `rpc3-file`)
//! reading what we write and we reading what it writes, every kind of bad file refused
//! with its place, and drive files replayed on the rig.

mod common;

use std::path::{Path, PathBuf};
use std::process::Command;

use truckride::excitation::{BuildContext, Excitation, ExcitationSpec};
use truckride::rpc3::{Channel, DataType, INT_FULL_SCALE, Rpc3, Rpc3Error, TimeType};

fn file(n: usize, channels: usize) -> Rpc3 {
    Rpc3 {
        delta_t_s: 0.001,
        time_type: TimeType::Response,
        channels: (0..channels)
            .map(|c| Channel {
                name: format!("chan{c}"),
                unit: "m/s^2".into(),
                values: (0..n)
                    .map(|i| (c as f64 + 1.0) * (0.37 * i as f64).sin() + 0.1 * c as f64)
                    .collect(),
            })
            .collect(),
    }
}

#[test]
fn round_trips_are_exact_in_float_and_within_a_count_in_short_integers() {
    for n in [1, 2, 1023, 1024, 1025, 2048, 2049, 5000] {
        for channels in [1, 3] {
            let f = file(n, channels);
            let back = Rpc3::parse(
                &f.to_bytes(DataType::FloatingPoint).unwrap(),
                Path::new("a.rsp"),
            )
            .unwrap();
            assert_eq!(back.channels.len(), channels);
            for (a, b) in f.channels.iter().zip(&back.channels) {
                assert_eq!(
                    (a.name.as_str(), a.unit.as_str()),
                    (b.name.as_str(), b.unit.as_str())
                );
                assert_eq!(a.values.len(), b.values.len(), "n = {n}");
                assert!(
                    a.values
                        .iter()
                        .zip(&b.values)
                        .all(|(x, y)| *x as f32 as f64 == *y)
                );
            }
            let back = Rpc3::parse(
                &f.to_bytes(DataType::ShortInteger).unwrap(),
                Path::new("a.rsp"),
            )
            .unwrap();
            for (a, b) in f.channels.iter().zip(&back.channels) {
                let count = a.values.iter().fold(0.0f64, |m, v| m.max(v.abs())) / INT_FULL_SCALE;
                let worst = a
                    .values
                    .iter()
                    .zip(&b.values)
                    .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()));
                assert!(
                    worst <= 0.5 * count * (1.0 + 1e-9),
                    "{worst} > half a count {count}"
                );
            }
        }
    }
}

/// Python with `rpc3-file`, or `None` (the test then says why it skips, and fails when
/// TRUCKRIDE_REQUIRE_RPC3_FILE is set, as CI sets it).
fn python_with_rpc3() -> Option<&'static str> {
    for py in ["python3", "python"] {
        let ok = Command::new(py)
            .args(["-c", "import rpc3"])
            .output()
            .is_ok_and(|o| o.status.success());
        if ok {
            return Some(py);
        }
    }
    assert!(
        std::env::var_os("TRUCKRIDE_REQUIRE_RPC3_FILE").is_none(),
        "the cross-check needs Python with `pip install rpc3-file`"
    );
    eprintln!("skipped: no Python with rpc3-file (pip install rpc3-file) for the cross-check");
    None
}

fn python(py: &str, script: &str) -> String {
    let out = Command::new(py).args(["-c", script]).output().unwrap();
    assert!(
        out.status.success(),
        "python failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout).unwrap()
}

#[test]
fn the_independent_reader_reads_what_we_write_and_we_read_what_it_writes() {
    let Some(py) = python_with_rpc3() else {
        return;
    };
    let dir = common::scratch("rpc3-cross");
    let f = file(3000, 3);
    for (data_type, name) in [
        (DataType::FloatingPoint, "float"),
        (DataType::ShortInteger, "short"),
    ] {
        let path = dir.join(format!("ours-{name}.rsp"));
        std::fs::write(&path, f.to_bytes(data_type).unwrap()).unwrap();
        let back = Rpc3::read(&path).unwrap();
        // Theirs: every value as it reads it, one channel per line.
        let text = python(
            py,
            &format!(
                "import rpc3\nrpc3.progressbar = False\nch, p = rpc3.read({:?})\nprint(p['DELTA_T'], p['TIME_TYPE'])\nfor c in ch:\n    print(c.name, c.unit, ' '.join(repr(float(v)) for v in c.data))\n",
                path.display().to_string()
            ),
        );
        let mut lines = text.lines();
        assert_eq!(lines.next().unwrap(), "0.001 RESPONSE");
        for (c, line) in back.channels.iter().zip(lines) {
            let mut words = line.split(' ');
            assert_eq!(words.next().unwrap(), c.name);
            assert_eq!(words.next().unwrap(), c.unit);
            let theirs: Vec<f64> = words.map(|w| w.parse().unwrap()).collect();
            assert_eq!(theirs.len(), c.values.len(), "{name}: sample count");
            // The same values, to float32 (theirs are float32 arrays).
            for (x, y) in c.values.iter().zip(&theirs) {
                assert!(
                    (x - y).abs() <= 1e-6 * x.abs().max(1e-3),
                    "{name} {}: {x} against {y}",
                    c.name
                );
            }
        }
    }
    // Theirs written, ours read: integers and floats.
    for (datatype, tolerance) in [("int", 3.0 / INT_FULL_SCALE), ("float", 1e-6)] {
        let path = dir.join(format!("theirs-{datatype}.rsp"));
        python(
            py,
            &format!(
                "import rpc3, numpy as np\nrpc3.progressbar = False\nt = np.arange(2500) * 0.002\nch = [rpc3.Channel('front_left', 'mm', 0.002, 12.5 * np.sin(7.0 * t)), rpc3.Channel('axle', 'm/s^2', 0.002, 3.0 * np.cos(3.0 * t) + 1.0)]\nrpc3.write({:?}, ch, datatype={datatype}, overwrite=True)\n",
                path.display().to_string()
            ),
        );
        let f = Rpc3::read(&path).unwrap();
        assert_eq!(f.delta_t_s, 0.002);
        assert_eq!(f.channels.len(), 2);
        let fl = f.channel("front_left").unwrap();
        assert_eq!((fl.unit.as_str(), fl.values.len()), ("mm", 2500));
        for (i, v) in fl.values.iter().enumerate() {
            let t = i as f64 * 0.002;
            assert!(
                (v - 12.5 * (7.0 * t).sin()).abs() <= 12.5 * tolerance,
                "{datatype} {i}: {v}"
            );
        }
        let axle = f.channel("axle").unwrap();
        let t = 1000.0 * 0.002;
        assert!((axle.values[1000] - (3.0 * f64::cos(3.0 * t) + 1.0)).abs() <= 4.0 * tolerance);
    }
}

/// The bytes of a file with one header record replaced (`key` at its record: its value).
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

fn refused(bytes: &[u8], needles: &[&str]) -> Rpc3Error {
    let e = match Rpc3::parse(bytes, Path::new("bad.rsp")) {
        Ok(_) => panic!("accepted; expected {needles:?}"),
        Err(e) => e,
    };
    let msg = e.to_string();
    for n in needles {
        assert!(msg.contains(n), "'{n}' not in: {msg}");
    }
    e
}

#[test]
fn every_kind_of_bad_file_is_refused_with_its_place() {
    let good = file(3000, 2).to_bytes(DataType::ShortInteger).unwrap();
    let float = file(3000, 2).to_bytes(DataType::FloatingPoint).unwrap();
    // Sizes.
    refused(&good[..good.len() - 1], &["bad.rsp", "bytes", "announces"]);
    let mut longer = good.clone();
    longer.extend_from_slice(&[0; 64]);
    refused(&longer, &["bad.rsp", "announces"]);
    refused(&good[..100], &["block 1, record 1", "ends after 100 bytes"]);
    refused(&good[..700], &["inside the header"]);
    refused(&[], &["block 1, record 1", "FORMAT", "ends after 0 bytes"]);
    // The first three records.
    let mut not = good.clone();
    not[..6].copy_from_slice(b"FORMAX");
    refused(&not, &["block 1, record 1", "must be FORMAT"]);
    refused(
        &with_value(&good, "FORMAT", "ASCII"),
        &["record 1 (FORMAT)", "'ASCII'"],
    );
    refused(
        &with_value(&good, "FORMAT", "EBCDIC"),
        &["(FORMAT)", "'EBCDIC'"],
    );
    refused(
        &with_value(&good, "NUM_PARAMS", "400"),
        &["(NUM_PARAMS)", "do not fit"],
    );
    refused(
        &with_value(&good, "NUM_HEADER_BLOCKS", "x"),
        &["(NUM_HEADER_BLOCKS)", "whole number"],
    );
    // Keywords.
    refused(
        &with_value(&good, "DELTA_T", "nan"),
        &["(DELTA_T)", "not a finite number"],
    );
    refused(
        &with_value(&good, "DELTA_T", "-0.001"),
        &["(DELTA_T)", "must be positive"],
    );
    refused(
        &with_value(&good, "DATA_TYPE", "DOUBLE"),
        &["(DATA_TYPE)", "'DOUBLE'"],
    );
    refused(
        &with_value(&good, "FILE_TYPE", "FATIGUE"),
        &["(FILE_TYPE)", "TIME_HISTORY"],
    );
    refused(
        &with_value(&good, "TIME_TYPE", "LATER"),
        &["(TIME_TYPE)", "DRIVE"],
    );
    refused(
        &with_value(&good, "PTS_PER_GROUP", "1000"),
        &["(PTS_PER_GROUP)", "whole number of frames"],
    );
    refused(
        &with_value(&good, "CHANNELS", "0"),
        &["(CHANNELS)", "at least 1"],
    );
    refused(
        &with_value(&good, "SCALE.CHAN_2", "0.0"),
        &["(SCALE.CHAN_2)", "scale of zero"],
    );
    refused(
        &with_value(&good, "SCALE.CHAN_1", "inf"),
        &["(SCALE.CHAN_1)", "finite"],
    );
    refused(
        &with_value(&good, "SAMPLES", "99999"),
        &["(SAMPLES)", "within"],
    );
    refused(&with_value(&good, "FRAMES", "5"), &["bad.rsp", "announces"]);
    // A value that is not a number.
    let mut nan = float.clone();
    let data = nan.len() - 2 * 2048 * 4 * 2;
    nan[data + 4 * 17..data + 4 * 18].copy_from_slice(&f32::NAN.to_le_bytes());
    refused(
        &nan,
        &["channel 1 ('chan0'), sample 17", "not a finite number"],
    );
    // Big-endian is read.
    let mut big = file(10, 1);
    big.channels[0].values = vec![1.5; 10];
    let mut b = with_value(
        &big.to_bytes(DataType::FloatingPoint).unwrap(),
        "FORMAT",
        "BINARY_IEEE_BIG_END",
    );
    let header = b.len() - 2048 * 4;
    for k in 0..2048 {
        let at = header + 4 * k;
        let v = f32::from_le_bytes(b[at..at + 4].try_into().unwrap());
        b[at..at + 4].copy_from_slice(&v.to_be_bytes());
    }
    let f = Rpc3::parse(&b, Path::new("big.rsp")).unwrap();
    assert_eq!(f.channels[0].values, vec![1.5; 10]);
}

fn replay(dir: &Path, extra: &str) -> Result<Excitation, String> {
    #[derive(serde::Deserialize)]
    struct F {
        excitation: Vec<ExcitationSpec>,
    }
    let text = format!("[[excitation]]\ntype = \"replay\"\nfile = \"drive.drv\"\n{extra}");
    let specs = toml::from_str::<F>(&text)
        .map_err(|e| e.to_string())?
        .excitation;
    Excitation::build(
        &specs,
        BuildContext::new(&Default::default(), &[0.0, 4.198], 5.0, dir),
    )
    .map_err(|e| e.to_string())
}

fn write_drive(dir: &Path, names: [&str; 4], unit: &str, scale: f64) -> PathBuf {
    let n = 2001;
    let f = Rpc3 {
        delta_t_s: 0.002,
        time_type: TimeType::Drive,
        channels: names
            .iter()
            .enumerate()
            .map(|(k, name)| Channel {
                name: name.to_string(),
                unit: unit.into(),
                values: (0..n)
                    .map(|i| scale * 0.01 * (k as f64 + 1.0) * (TAU * 1.5 * i as f64 * 0.002).sin())
                    .collect(),
            })
            .collect(),
    };
    let p = dir.join("drive.drv");
    std::fs::write(&p, f.to_bytes(DataType::FloatingPoint).unwrap()).unwrap();
    p
}

use std::f64::consts::TAU;

#[test]
fn a_drive_file_is_replayed_on_the_plates() {
    let dir = common::scratch("rpc3-replay");
    let check = |ex: &Excitation, order: [usize; 4]| {
        for i in [1, 100, 333, 1500] {
            let t = i as f64 * 0.002;
            let m = ex.plates_at(t);
            for (p, k) in order.iter().enumerate() {
                let expected = 0.01 * (*k as f64 + 1.0) * (TAU * 1.5 * t).sin();
                assert!((m[p].displacement_m - expected).abs() < 1e-7, "{i} {p}");
            }
        }
    };
    write_drive(
        &dir,
        ["front_left", "front_right", "rear_left", "rear_right"],
        "m",
        1.0,
    );
    check(&replay(&dir, "").unwrap(), [0, 1, 2, 3]);
    // In mm, mapped by description and by number.
    write_drive(&dir, ["LF", "RF", "LR", "RR"], "mm", 1000.0);
    let map = "[excitation.channels]\nfront_left = \"RF\"\nfront_right = 1\nrear_left = \"RR\"\nrear_right = 3\n";
    check(&replay(&dir, map).unwrap(), [1, 0, 3, 2]);
    // Refused: an unmapped plate, an unknown channel, a channel number too big, not a length.
    let e = replay(&dir, "").unwrap_err();
    assert!(
        e.contains("drive.drv")
            && e.contains("no channel is described 'front_left'")
            && e.contains("1 'LF'"),
        "{e}"
    );
    let e = replay(&dir, "[excitation.channels]\nfront_left = \"XX\"\n").unwrap_err();
    assert!(e.contains("plate front_left: no channel 'XX'"), "{e}");
    let e = replay(
        &dir,
        "[excitation.channels]\nfront_left = 9\nfront_right = 1\nrear_left = 2\nrear_right = 3\n",
    )
    .unwrap_err();
    assert!(e.contains("channel 9 is not among its 4 channels"), "{e}");
    write_drive(
        &dir,
        ["front_left", "front_right", "rear_left", "rear_right"],
        "N",
        1.0,
    );
    let e = replay(&dir, "").unwrap_err();
    assert!(e.contains("is in 'N', not a length"), "{e}");
    let e = replay(
        &dir,
        "format = \"csv\"\n[excitation.channels]\nfront_left = 1\n",
    )
    .unwrap_err();
    assert!(e.contains("channels") && e.contains("RPC III"), "{e}");
}

/// `run --drive-out` writes the commands; replaying that file drives the half truck as
/// the road did (to 0.2 %: the replay interpolates the samples linearly, its velocity is
/// their secant, not the road's own).
#[test]
fn run_writes_a_drive_file_that_replays_the_run() {
    let dir = common::scratch("rpc3-run");
    let models = dir.join("models");
    std::fs::create_dir_all(&models).unwrap();
    common::copy_models(&models);
    let scenes = dir.join("scenes");
    std::fs::create_dir_all(&scenes).unwrap();
    std::fs::copy(
        common::scene_path("bump-10kmh.toml"),
        scenes.join("bump.toml"),
    )
    .unwrap();
    let bin = env!("CARGO_BIN_EXE_truckride");
    let run = |args: &[&str]| {
        let o = Command::new(bin)
            .args(args)
            .current_dir(&dir)
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        serde_json::from_slice::<serde_json::Value>(&o.stdout).unwrap()
    };
    let a = run(&[
        "run",
        "scenes/bump.toml",
        "--model",
        "linear",
        "--json",
        "--rrd",
        "out/a.rrd",
        "--drive-out",
        "out/bump.drv",
        "--response-out",
        "out/bump.rsp",
    ]);
    let drive = Rpc3::read(&dir.join("out/bump.drv")).unwrap();
    assert_eq!(drive.time_type, TimeType::Drive);
    assert_eq!(drive.channels.len(), 4);
    let response = Rpc3::read(&dir.join("out/bump.rsp")).unwrap();
    assert!(response.channel("linear.seat.acceleration_m_s2").is_some());
    std::fs::write(
        scenes.join("replay.toml"),
        "duration_s = 10.0\ntime_step_s = 0.002\noutput_rate_hz = 500.0\nmodels = [\"linear\"]\n\n[[excitation]]\ntype = \"replay\"\nfile = \"../out/bump.drv\"\n",
    )
    .unwrap();
    let b = run(&["run", "scenes/replay.toml", "--json", "--rrd", "out/b.rrd"]);
    let seat = |v: &serde_json::Value| v["models"]["linear"]["seat"]["rms_m_s2"].as_f64().unwrap();
    assert!(
        (seat(&a) / seat(&b) - 1.0).abs() < 2e-3,
        "{} against {}",
        seat(&a),
        seat(&b)
    );
}
