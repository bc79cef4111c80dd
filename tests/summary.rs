//! The run summary answers its question at a glance: the models side by side (values that
//! are the per-model summaries', differences computed from them), groups listed once, an
//! overdamped mode shown with its time constant, the recording named after its scene.

mod common;

use std::collections::BTreeMap;

use serde_json::Value;
use truckride::elements::{Law, SpringDamper};
use truckride::multibody::{MultibodyModel, NonlinearEffects};
use truckride::report::comparison::{self, ROWS};
use truckride::scene::{ModelKind, Scene};
use truckride::vehicle::ElementRole;

fn run_json(args: &[&str]) -> Value {
    let dir = common::scratch(&format!("summary-{}", args.len()));
    let mut all = vec!["run"];
    all.extend_from_slice(args);
    let rrd = dir.join("run.rrd");
    let rrd = rrd.to_str().unwrap();
    all.extend(["--rrd", rrd, "--json"]);
    let (code, out, err) = common::truckride_in(&common::root(), &all);
    assert_eq!(code, 0, "{err}");
    serde_json::from_str(&out).unwrap()
}

/// Every row's value in the comparison is the value of the per-model block it names, and
/// its difference is computed from those two values.
#[test]
fn comparison_values_are_the_models_values() {
    let v = run_json(&["scenes/bump-10kmh.toml", "--model", "all"]);
    let c = &v["comparison"];
    let models = ["linear", "linearised", "multibody"];
    let path = |m: &str, keys: &[&str]| {
        let mut x = &v["models"][m];
        for k in keys {
            x = &x[*k];
        }
        x.clone()
    };
    let pairs: [(&str, &[&str]); 9] = [
        ("seat_rms_m_s2", &["seat", "rms_m_s2"]),
        ("seat_a_w_m_s2", &["seat", "a_w_m_s2"]),
        ("seat_vdv_m_s1_75", &["seat", "vdv_m_s1_75"]),
        ("seat_mtvv_m_s2", &["seat", "mtvv_m_s2"]),
        ("seat_a_v_m_s2", &["seat", "a_v_m_s2"]),
        ("cabin_rms_m_s2", &["cabin", "rms_m_s2"]),
        ("chassis_rms_m_s2", &["chassis", "rms_m_s2"]),
        ("cabin_pitch_rms_rad", &["cabin", "pitch_rms_rad"]),
        ("cabin_roll_rms_rad", &["cabin", "roll_rms_rad"]),
    ];
    for (row, keys) in pairs {
        for m in models {
            assert_eq!(c[row][m], path(m, keys), "{row} of {m}");
        }
        // Below the row's floor two values are round-off: no difference is given.
        let floor = truckride::report::comparison::difference_floor(row);
        let d = |a: &Value, b: &Value| match (a.as_f64(), b.as_f64()) {
            (Some(a), Some(b)) if a.abs() >= floor || b.abs() >= floor => {
                Value::from(100.0 * (a - b) / b.abs())
            }
            _ => Value::Null,
        };
        assert_eq!(
            c[row]["difference_percent"],
            d(&c[row]["multibody"], &c[row]["linear"]),
            "{row}"
        );
        assert_eq!(
            c[row]["difference_vs_linearised_percent"],
            d(&c[row]["multibody"], &c[row]["linearised"]),
            "{row}"
        );
    }
    // The symmetric bump rolls the 3D truck's cab only by what the joint solver's passes
    // leave (3.7e-12 rad with two), the linearised one by round-off (4e-15): both below the
    // row's floor, so their difference is not a percentage.
    let roll = &c["cabin_roll_rms_rad"];
    let roll_floor = truckride::report::comparison::difference_floor("cabin_roll_rms_rad");
    assert!(roll["multibody"].as_f64().unwrap() < roll_floor, "{roll}");
    assert_eq!(roll["difference_vs_linearised_percent"], Value::Null);
    // The half truck has no roll and no a_v: said, not zero.
    assert_eq!(c["cabin_roll_rms_rad"]["linear"], Value::Null);
    assert_eq!(
        c["cabin_roll_rms_rad"]["not_modelled"],
        serde_json::json!(["linear"])
    );
    assert_eq!(
        c["seat_a_v_m_s2"]["not_modelled"],
        serde_json::json!(["linear"])
    );
    // The rattle space: the larger of the two cab-mount groups' travel.
    for m in models {
        let e = &v["models"][m]["elements"];
        let travel = e["cabin_mount_front"]["max_deflection_m"]
            .as_f64()
            .unwrap()
            .max(e["cabin_mount_rear"]["max_deflection_m"].as_f64().unwrap());
        assert_eq!(c["cab_mount_max_travel_m"][m].as_f64(), Some(travel), "{m}");
    }
    // The 3D truck leaves its plates on the thesis bump: the first time is the earliest of
    // its tyres'; the linear models cannot lift a tyre.
    let first = v["models"]["multibody"]["lift_off"]
        .as_object()
        .unwrap()
        .values()
        .filter_map(|l| l["first_s"].as_f64())
        .fold(f64::INFINITY, f64::min);
    assert_eq!(
        c["tyre_lift_off_first_s"]["multibody"].as_f64(),
        Some(first)
    );
    assert_eq!(
        c["tyre_lift_off_first_s"]["not_modelled"],
        serde_json::json!(["linear", "linearised"])
    );
    assert_eq!(
        c["tyre_lift_off_first_s"]["difference_percent"],
        Value::Null
    );
    assert_eq!(c.as_object().unwrap().len(), ROWS.len());
}

/// One model alone has nothing to compare with: no `comparison`.
#[test]
fn one_model_has_no_comparison() {
    let v = run_json(&["scenes/bump-10kmh.toml", "--model", "linear"]);
    assert!(v.get("comparison").is_none(), "{}", v["comparison"]);
}

/// A hand-made pair: the same summary twice, the second one's seat r.m.s. and cab pitch
/// changed by known factors; the differences are those factors, the rest zero.
#[test]
fn differences_of_a_hand_made_pair() {
    let scene = Scene::load(&common::scene_path("bump-small-symmetric.toml")).unwrap();
    let out =
        truckride::run::run_scene(&scene, &common::description(), &[ModelKind::Linear]).unwrap();
    let linear = out.summary().models["linear"].clone();
    let mut other = linear.clone();
    other.seat.rms_m_s2 *= 1.25;
    other.cabin.pitch_rms_rad = other.cabin.pitch_rms_rad.map(|p| 0.5 * p);
    other.cabin.roll_rms_rad = Some(1e-3);
    let models = BTreeMap::from([
        ("linear".to_string(), linear.clone()),
        ("multibody".to_string(), other),
    ]);
    let c = comparison::compare(&models, &["cabin_mount_rear".to_string()]).unwrap();
    let d = |row: &str| c.rows[row].difference_percent;
    assert!((d("seat_rms_m_s2").unwrap() - 25.0).abs() < 1e-12);
    assert!((d("cabin_pitch_rms_rad").unwrap() + 50.0).abs() < 1e-12);
    assert_eq!(d("chassis_rms_m_s2"), Some(0.0));
    // The half truck has no roll: no difference, and it says which model lacks it.
    assert_eq!(d("cabin_roll_rms_rad"), None);
    assert_eq!(
        c.rows["cabin_roll_rms_rad"].not_modelled,
        vec!["linear".to_string()]
    );
    assert_eq!(
        comparison::difference_percent(Some(3.0), Some(-2.0)),
        Some(250.0)
    );
    assert_eq!(comparison::difference_percent(Some(3.0), Some(0.0)), None);
    assert_eq!(comparison::difference_percent(None, Some(1.0)), None);
    // Its text shows the differences.
    let text = c.to_text();
    assert!(text.contains("+25.00 %"), "{text}");
    assert!(text.contains("-50.00 %"), "{text}");
}

/// The text summary starts with the table, whose numbers are the JSON's, and lists a group
/// once with its members only where they differ (all of them with `--elements all`).
#[test]
fn text_table_and_groups_listed_once() {
    let dir = common::scratch("summary-text");
    let rrd = dir.join("a.rrd");
    let rrd = rrd.to_str().unwrap();
    let scene = "scenes/bump-10kmh.toml";
    let v = run_json(&[scene]);
    let (code, text, err) = common::truckride_in(&common::root(), &["run", scene, "--rrd", rrd]);
    assert_eq!(code, 0, "{err}");
    let table = text.find("the models side by side").expect("the table");
    let linear_block = text.find("[linear]").unwrap();
    assert!(table < linear_block, "{text}");
    let row = text[table..]
        .lines()
        .find(|l| l.trim_start().starts_with("seat r.m.s."))
        .unwrap();
    let c = &v["comparison"]["seat_rms_m_s2"];
    for cell in [
        format!("{:.4}", c["linear"].as_f64().unwrap()),
        format!("{:.4}", c["multibody"].as_f64().unwrap()),
        format!("{:+.2} %", c["difference_percent"].as_f64().unwrap()),
    ] {
        assert!(row.contains(&cell), "{cell} not in {row}");
    }
    assert!(text[table..linear_block].contains("not modelled"));
    // The symmetric bump: members equal their groups, listed once.
    let multibody = &text[text.find("[multibody]").unwrap()..];
    assert!(multibody.contains("cabin_mount_front "));
    assert!(!multibody.contains("cabin_mount_front_left"), "{multibody}");
    assert!(!multibody.contains("tyre tyre_rear_left"), "{multibody}");
    let (_, all, _) = common::truckride_in(
        &common::root(),
        &["run", scene, "--rrd", rrd, "--elements", "all"],
    );
    let all = &all[all.find("[multibody]").unwrap()..];
    for name in [
        "cabin_mount_front_left",
        "cabin_mount_front_right",
        "tyre_rear_left",
    ] {
        assert!(all.contains(name), "{name} with --elements all");
    }
    // One mount made softer: that member differs from its group and is listed.
    let (_, one, _) = common::truckride_in(
        &common::root(),
        &[
            "run",
            scene,
            "--rrd",
            rrd,
            "--model",
            "multibody",
            "--set",
            "cabin_mount_front_left.k=20000",
        ],
    );
    let one = &one[one.find("[multibody]").unwrap()..];
    assert!(one.contains("cabin_mount_front_left"), "{one}");
}

/// One mass on a spring and a damper with zeta = 2: two real roots
/// `lambda = -omega_n (zeta -+ sqrt(zeta^2 - 1))`, each an overdamped mode with
/// `tau = -1 / lambda`, shown as overdamped with that time constant.
#[test]
fn overdamped_one_mass_has_two_time_constants() {
    let (m, k, zeta): (f64, f64, f64) = (100.0, 1e4, 2.0);
    let c = 2.0 * zeta * (k * m).sqrt();
    let mech = common::one_mass(
        m,
        Law::new(SpringDamper::vertical(k, c)),
        ElementRole::SeatSuspension,
        9.81,
    );
    let model = MultibodyModel::new(&mech, NonlinearEffects::default()).unwrap();
    let modes = model.modes().unwrap();
    assert_eq!(modes.modes.len(), 2, "{:?}", modes.modes);
    let wn = (k / m).sqrt();
    let root = (zeta * zeta - 1.0f64).sqrt();
    let mut expected = [1.0 / (wn * (zeta - root)), 1.0 / (wn * (zeta + root))];
    expected.sort_by(f64::total_cmp);
    let mut taus: Vec<f64> = modes
        .modes
        .iter()
        .map(|m| {
            assert!(m.overdamped);
            let tau = m.time_constant_s.expect("a time constant");
            assert!((tau + 1.0 / m.eigenvalue.re).abs() < 1e-12 * tau);
            tau
        })
        .collect();
    taus.sort_by(f64::total_cmp);
    for (t, e) in taus.iter().zip(expected) {
        assert!((t - e).abs() < 1e-9 * e, "tau {t} s against {e} s");
    }
    // Shown as overdamped with its time constant, not as 0 Hz.
    let names = truckride::report::mode_names::names(&modes);
    let rows: Vec<_> = modes
        .modes
        .iter()
        .zip(&names)
        .map(|(m, name)| truckride::report::modes::ModeRow {
            damped_hz: m.damped_hz,
            undamped_hz: m.undamped_hz,
            damping_ratio: m.damping_ratio,
            time_constant_s: m.time_constant_s,
            detail: name.clone(),
            seat: false,
        })
        .collect();
    let text = truckride::report::modes::table("dominant motion", &rows);
    for t in &taus {
        assert!(
            text.contains(&format!("overdamped, tau {t:.4} s")),
            "{text}"
        );
    }
    assert!(!text.contains("0.0000"), "{text}");
}

/// `modes --json` marks overdamped modes with their time constant, and only those.
#[test]
fn modes_json_marks_overdamped_modes() {
    for model in ["linear", "multibody"] {
        let (code, out, err) =
            common::truckride_in(&common::root(), &["modes", "--model", model, "--json"]);
        assert_eq!(code, 0, "{err}");
        let v: Value = serde_json::from_str(&out).unwrap();
        let modes = v["modes"].as_array().unwrap();
        let over: Vec<_> = modes.iter().filter(|m| m["overdamped"] == true).collect();
        // The thesis truck's dampers overdamp a few of its modes (Table 4.4's caption).
        assert!(!over.is_empty(), "{model}");
        for m in modes {
            match m["overdamped"].as_bool().unwrap() {
                true => assert!(m["time_constant_s"].as_f64().unwrap() > 0.0),
                false => assert!(m["time_constant_s"].is_null()),
            }
        }
    }
}

/// The recording carries the scene's name (rerun's recording properties), so that the
/// viewer lists it by name: read back by rerun's own CLI where it is installed (CI
/// requires it).
#[test]
fn recording_is_named_after_its_scene() {
    let dir = common::scratch("summary-rrd-name");
    let rrd = dir.join("named.rrd");
    let (code, _, err) = common::truckride_in(
        &common::root(),
        &[
            "run",
            "scenes/bump-small-symmetric.toml",
            "--rrd",
            rrd.to_str().unwrap(),
        ],
    );
    assert_eq!(code, 0, "{err}");
    let printed = std::process::Command::new("rerun")
        .args(["rrd", "print", "-vvv"])
        .arg(&rrd)
        .output();
    let Some(printed) = printed.ok().filter(|o| o.status.success()) else {
        assert!(
            std::env::var_os("TRUCKRIDE_REQUIRE_RERUN").is_none(),
            "rerun's CLI is required (TRUCKRIDE_REQUIRE_RERUN) but did not run"
        );
        eprintln!("skipped: rerun's CLI is not on PATH (pip install rerun-sdk==0.36.3)");
        return;
    };
    let text = String::from_utf8_lossy(&printed.stdout);
    let properties = text
        .split("Chunk(")
        .find(|c| c.contains("/__properties") && c.contains("RecordingInfo:name"))
        .expect("a RecordingInfo chunk");
    assert!(
        properties.contains("[bump-small-symmetric]"),
        "{properties}"
    );
}
