//! Drive-file iteration on targets the truck itself made: a known road played on the servo
//! rig, its responses kept as the targets and its drive forgotten; the iteration must
//! find a drive that reproduces them, and that drive must be the road's where the
//! identified response is well conditioned. With ideal plates and a linear truck it
//! converges at once; on a rough road that lifts the tyres it converges or says why not.

mod common;

use truckride::dsp::{fft_real, ifft_real};
use truckride::multibody::NonlinearEffects;
use truckride::rig::RigMode;
use truckride::run::run_scene;
use truckride::scene::{ModelKind, Scene};
use truckride::study::iteration::{self, IterationSpec, Target};

/// Axle heave and roll and the cabin floor under both seats: what a lab measures.
const CHANNELS: [&str; 6] = [
    "front_axle.acceleration_m_s2",
    "rear_axle.acceleration_m_s2",
    "front_axle_roll.acceleration_rad_s2",
    "rear_axle_roll.acceleration_rad_s2",
    "cabin_floor_driver.acceleration_z_m_s2",
    "cabin_floor_codriver.acceleration_z_m_s2",
];

fn servo_scene(duration_s: f64) -> Scene {
    let mut s = Scene::load(&common::scene_path("iso8608-class-c-60kmh-servo.toml")).unwrap();
    s.duration_s = duration_s;
    s
}

/// What a road's run made: its targets, its drive (the plates' commands), and per
/// sample whether every tyre was on its plate.
struct Made {
    target: Target,
    drive: Vec<truckride::vehicle::PerPlate<f64>>,
    touching: Vec<bool>,
}

fn made_by_the_truck(scene: &Scene) -> Made {
    let out = run_scene(scene, &common::description(), &[ModelKind::Multibody]).unwrap();
    let s = &out.models[0].series;
    let contacts: Vec<&[f64]> = s
        .channels
        .iter()
        .filter(|c| c.name.ends_with(".contact"))
        .map(|c| c.values.as_slice())
        .collect();
    Made {
        target: Target {
            step_s: s.step_s(),
            channels: CHANNELS
                .iter()
                .map(|c| (c.to_string(), s.get(c).unwrap().to_vec()))
                .collect(),
        },
        drive: out.plates.displacement_m.clone(),
        touching: (0..s.time_s.len())
            .map(|i| contacts.iter().all(|c| c[i] > 0.5))
            .collect(),
    }
}

/// `x` band-passed to `lo..hi` Hz (its spectrum zeroed outside, zero-padded).
fn band_pass(x: &[f64], step: f64, lo: f64, hi: f64) -> Vec<f64> {
    let n = (2 * x.len()).next_power_of_two();
    let mut s = fft_real(x, n);
    for (k, z) in s.iter_mut().enumerate() {
        let f = k.min(n - k) as f64 / (n as f64 * step);
        if !(lo..=hi).contains(&f) {
            *z = Default::default();
        }
    }
    let mut y = ifft_real(&s);
    y.truncate(x.len());
    y
}

#[test]
fn the_iteration_reproduces_what_the_truck_felt_on_the_road() {
    let scene = servo_scene(20.0);
    let made = made_by_the_truck(&scene);
    let target = &made.target;
    let d = common::description();
    let out = iteration::iterate(&scene, &d, target, &IterationSpec::default()).unwrap();
    let r = &out.report;
    for it in &r.iterations {
        eprintln!(
            "iteration {}: worst {:.2} %: {}",
            it.iteration,
            100.0 * it.worst(),
            it.channels
                .iter()
                .map(|(n, e)| format!("{n} {:.2} %", 100.0 * e.rms_error_ratio))
                .collect::<Vec<_>>()
                .join(", ")
        );
    }
    eprintln!(
        "{}; coherence min {:.3}",
        r.stop_reason, r.identification.coherence_min
    );
    assert!(r.converged, "{}", r.stop_reason);
    assert!(r.iterations.len() <= 8);
    for (name, e) in &r.iterations.last().unwrap().channels {
        assert!(e.rms_error_ratio < 0.05, "{name}: {}", e.rms_error_ratio);
    }
    // The drive found is the road's where the identified response is well conditioned:
    // 2-20 Hz (below, the plates' displacement hardly moves the accelerations; above,
    // the rig's attenuation and the band's edge), over the judged record (the lead-out's
    // drive anticipates the record's end), away from the instants a tyre was off its
    // plate (there the plate's motion does not reach the truck: no drive is the one).
    let judged = (r.judged_s / target.step_s).round() as usize;
    let margin = (0.1 / target.step_s) as usize;
    let t = &made.touching;
    let kept: Vec<usize> = (0..judged)
        .filter(|&i| {
            let (a, b) = (i.saturating_sub(margin), (i + margin).min(t.len() - 1));
            t[a..=b].iter().all(|x| *x)
        })
        .collect();
    eprintln!(
        "{} of {judged} samples with every tyre on its plate",
        kept.len()
    );
    assert!(kept.len() > judged / 2);
    let mut worst_drive: f64 = 0.0;
    for p in 0..4 {
        let column = |d: &[truckride::vehicle::PerPlate<f64>]| -> Vec<f64> {
            band_pass(
                &d.iter().map(|x| x[p]).collect::<Vec<_>>(),
                target.step_s,
                2.0,
                20.0,
            )
        };
        let (f, o) = (column(&out.drive), column(&made.drive));
        let e2: f64 = kept.iter().map(|&i| (f[i] - o[i]).powi(2)).sum();
        let o2: f64 = kept.iter().map(|&i| o[i].powi(2)).sum();
        let e = (e2 / o2).sqrt();
        eprintln!(
            "plate {p}: drive against the road's, 2-20 Hz, tyres on their plates: {:.2} %",
            100.0 * e
        );
        worst_drive = worst_drive.max(e);
    }
    // Measured 1.9-6.0 % r.m.s. (rear right the most: it lifts most often).
    assert!(
        worst_drive < 0.08,
        "the drive departs from the road's by {worst_drive}"
    );
}

#[test]
fn with_ideal_plates_and_a_linear_truck_it_converges_at_once() {
    let mut scene = servo_scene(20.0);
    scene.rig.mode = RigMode::Ideal;
    scene.effects = NonlinearEffects::default().linear_part();
    let made = made_by_the_truck(&scene);
    let out = iteration::iterate(
        &scene,
        &common::description(),
        &made.target,
        &IterationSpec::default(),
    )
    .unwrap();
    let first = &out.report.iterations[0];
    eprintln!(
        "first iteration's worst error {:.3} %",
        100.0 * first.worst()
    );
    assert!(out.report.converged);
    assert_eq!(out.report.iterations.len(), 1, "{}", out.report.stop_reason);
}

#[test]
fn on_a_road_that_lifts_the_tyres_it_converges_or_says_why_not() {
    let mut scene = servo_scene(12.0);
    if let truckride::excitation::ExcitationSpec::Iso8608(s) = &mut scene.excitation[0] {
        s.class = "D".into();
        s.speed_kmh = 30.0;
    }
    let made = made_by_the_truck(&scene);
    let lifted = made.touching.iter().filter(|t| !**t).count();
    eprintln!("{lifted} samples with a tyre off its plate");
    assert!(lifted > 0, "the rough road lifts a tyre");
    let spec = IterationSpec {
        max_iterations: 6,
        ..IterationSpec::default()
    };
    match iteration::iterate(&scene, &common::description(), &made.target, &spec) {
        Ok(out) => {
            let r = &out.report;
            for it in &r.iterations {
                eprintln!(
                    "iteration {}: worst {:.2} %",
                    it.iteration,
                    100.0 * it.worst()
                );
            }
            eprintln!("{} ({} iterations)", r.stop_reason, r.iterations.len());
            assert!(r.iterations.len() <= 6);
            if !r.converged {
                assert!(
                    r.stop_reason.contains("not converged")
                        || r.stop_reason.contains("grew")
                        || r.stop_reason.contains("limits")
                        || r.stop_reason.contains("failed"),
                    "{}",
                    r.stop_reason
                );
            }
        }
        Err(e) => {
            // Refused with the reason: no drive within the rig's limits.
            let msg = e.to_string();
            eprintln!("{msg}");
            assert!(msg.contains("limits") && msg.contains("no drive"), "{msg}");
        }
    }
}

/// `truckride iterate` on a response file `run --response-out` wrote: the JSON other tools
/// read, the drive files, the recording, the charts.
#[test]
fn the_iterate_command_writes_what_a_lab_keeps() {
    let dir = common::scratch("iterate-cli");
    let models = dir.join("models");
    std::fs::create_dir_all(&models).unwrap();
    common::copy_models(&models);
    let scenes = dir.join("scenes");
    std::fs::create_dir_all(&scenes).unwrap();
    let text = std::fs::read_to_string(common::scene_path("iso8608-class-c-60kmh-servo.toml"))
        .unwrap()
        .replace("duration_s = 20.0", "duration_s = 8.0");
    std::fs::write(scenes.join("road.toml"), text).unwrap();
    let bin = env!("CARGO_BIN_EXE_truckride");
    let run = |args: &[&str]| {
        let o = std::process::Command::new(bin)
            .args(args)
            .current_dir(&dir)
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        o.stdout
    };
    run(&[
        "run",
        "scenes/road.toml",
        "--model",
        "multibody",
        "--response-out",
        "out/road.rsp",
        "--rrd",
        "out/road.rrd",
    ]);
    let out = run(&[
        "iterate",
        "scenes/road.toml",
        "--target",
        "out/road.rsp",
        "--json",
        "--plot",
        "out/charts",
    ]);
    let v: serde_json::Value = serde_json::from_slice(&out).unwrap();
    assert_eq!(v["converged"], true, "{v}");
    let it = &v["iterations"][0];
    assert_eq!(it["iteration"], 1);
    let ch = &it["channels"]["front_axle.acceleration_m_s2"];
    assert!(ch["rms_error_ratio"].as_f64().unwrap() < 0.05 && ch["peak_error"].as_f64().is_some());
    assert!(v["identification"]["coherence_min"].as_f64().unwrap() > 0.5);
    assert_eq!(
        v["identification"]["band_hz"],
        serde_json::json!([0.25, 50.0])
    );
    let drive = dir.join(v["drive_file"].as_str().unwrap());
    let f = truckride::rpc3::Rpc3::read(&drive).unwrap();
    assert_eq!(f.time_type, truckride::rpc3::TimeType::Drive);
    assert_eq!(f.channels.len(), 4);
    assert!(dir.join(v["drive_csv"].as_str().unwrap()).is_file());
    assert!(dir.join(v["recording"]["path"].as_str().unwrap()).is_file());
    assert!(dir.join("out/charts/iteration_error.png").is_file());
    assert!(
        dir.join("out/charts/target_front_axle_acceleration_m_s2.svg")
            .is_file()
    );
}
