//! `truckride comfort` on measured CSV files: the JSON contract and bad input.

mod common;

use std::path::Path;
use std::process::Command;

fn truckride(dir: &Path, args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_truckride"))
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

fn write_tones(path: &Path, fs: f64, seconds: f64) {
    let mut s = String::from("t,ax,ay,az,floor_z\n");
    let n = (fs * seconds) as usize;
    for i in 0..n {
        let t = i as f64 / fs;
        let w = std::f64::consts::TAU;
        s += &format!(
            "{t},{},{},{},{}\n",
            0.3 * (w * 1.5 * t).sin(),
            0.2 * (w * 2.5 * t).sin(),
            1.0 * (w * 5.0 * t).sin(),
            0.8 * (w * 5.0 * t).sin()
        );
    }
    std::fs::write(path, s).unwrap();
}

#[test]
fn comfort_json_has_the_contract_keys() {
    let dir = common::scratch("comfort-json");
    write_tones(&dir.join("cab.csv"), 1000.0, 120.0);
    let (code, out, err) = truckride(
        &dir,
        &[
            "comfort",
            "cab.csv",
            "--column",
            "ax",
            "--column",
            "ay",
            "--column",
            "az",
            "--floor-column",
            "floor_z",
            "--json",
        ],
    );
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    for axis in ["ax", "ay", "az"] {
        let a = &v["axes"][axis];
        for key in [
            "a_rms_m_s2",
            "a_w_m_s2",
            "vdv_m_s1_75",
            "mtvv_m_s2",
            "crest_factor",
        ] {
            assert!(a[key].as_f64().is_some(), "{axis}.{key}: {a}");
        }
        assert!(a["additional_methods_needed"].is_boolean());
        assert!(a["comfort"].as_array().is_some_and(|c| !c.is_empty()));
    }
    // Default weightings from the names: Wd for x and y, Wk for z.
    assert_eq!(v["axes"]["ax"]["weighting"], "wd");
    assert_eq!(v["axes"]["az"]["weighting"], "wk");
    let az = v["axes"]["az"]["a_w_m_s2"].as_f64().unwrap();
    let want = truckride::comfort::Weighting::Wk.magnitude(5.0) / 2f64.sqrt();
    assert!((az / want - 1.0).abs() < 0.01, "{az} vs {want}");
    let ax = v["axes"]["ax"]["a_w_m_s2"].as_f64().unwrap();
    let ay = v["axes"]["ay"]["a_w_m_s2"].as_f64().unwrap();
    let av = v["a_v_m_s2"].as_f64().unwrap();
    assert!((av - (ax * ax + ay * ay + az * az).sqrt()).abs() < 1e-9);
    // The floor moves 0.8 of the seat at the same frequency: SEAT = 1.25.
    assert!(
        (v["seat"]["seat"].as_f64().unwrap() - 1.0 / 0.8).abs() < 0.01,
        "{}",
        v["seat"]
    );
}

fn refused(dir: &Path, args: &[&str], needles: &[&str]) {
    let (code, _, err) = truckride(dir, args);
    assert_eq!(code, 2, "{args:?}: {err}");
    for n in needles {
        assert!(err.contains(n), "'{n}' not in: {err}");
    }
}

#[test]
fn bad_measured_files_name_file_line_and_column() {
    let dir = common::scratch("comfort-bad");
    std::fs::write(dir.join("missing.csv"), "t,az\n0,0\n0.001,0\n").unwrap();
    refused(
        &dir,
        &["comfort", "missing.csv", "--column", "seat_z"],
        &["missing.csv", "seat_z", "no such column"],
    );
    std::fs::write(dir.join("text.csv"), "t,az\n0,0\n0.001,0\n0.002,abc\n").unwrap();
    refused(
        &dir,
        &["comfort", "text.csv"],
        &["text.csv:4", "column 'az'", "'abc' is not a number"],
    );
    std::fs::write(dir.join("nan.csv"), "t,az\n0,0\n0.001,NaN\n").unwrap();
    refused(
        &dir,
        &["comfort", "nan.csv"],
        &["nan.csv:3", "column 'az'", "not finite"],
    );
    std::fs::write(dir.join("back.csv"), "t,az\n0,0\n0.001,0\n0.0005,0\n").unwrap();
    refused(
        &dir,
        &["comfort", "back.csv"],
        &["back.csv:4", "column 't'", "does not increase"],
    );
    std::fs::write(
        dir.join("jitter.csv"),
        "t,az\n0,0\n0.001,0\n0.002,0\n0.00305,0\n",
    )
    .unwrap();
    refused(
        &dir,
        &["comfort", "jitter.csv"],
        &["jitter.csv:5", "more than 1 %"],
    );
    std::fs::write(dir.join("slow.csv"), "t,az\n0,0\n0.005,0\n0.010,0\n").unwrap();
    refused(&dir, &["comfort", "slow.csv"], &["200 Hz", "refused"]);
    std::fs::write(dir.join("notime.csv"), "az\n0\n0\n").unwrap();
    refused(
        &dir,
        &["comfort", "notime.csv"],
        &["notime.csv:1", "column 't'"],
    );
    std::fs::write(dir.join("axis.csv"), "t,pressure\n0,0\n0.001,0\n").unwrap();
    refused(&dir, &["comfort", "axis.csv"], &["pressure", "axis"]);
}
