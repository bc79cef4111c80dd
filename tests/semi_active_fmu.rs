//! Controllers from FMUs inside the 3D truck (law `fmu`): the skyhook written in Python as
//! an FMI 2.0 (PyPI `pythonfmu`) and an FMI 3.0 (`pythonfmu3`) co-simulation FMU gives
//! the built-in `skyhook` law's runs; held over a communication step of five physics
//! steps, the built-in law held the same way; a passive damper FMU is the spring-damper of
//! its damping, and its `tangent_c` gives the same linear models; bad FMUs are refused or
//! stop the run with the element and the FMU named.
//!
//! The FMUs are built here from their sources (`models/fmu/build.py`,
//! `tests/fmu/components/*.py`). Without pythonfmu the tests say they are skipped, unless
//! `TRUCKRIDE_REQUIRE_PYTHONFMU` is set (`.ci/run` sets it): then its absence fails.

mod common;
#[path = "common/suite.rs"]
mod suite;

use std::path::Path;

use truckride::elements::{
    Declared, ForceLaw, Law, LawInput, LawOptions, LawOutput, Parameter, ProgressiveStop, RoleUse,
    Skyhook, Tangent,
};
use truckride::excitation::{Excitation, TimeSignal};
use truckride::multibody::{MultibodyModel, MultibodyRun, NonlinearEffects, Simulation};
use truckride::scene::Scene;
use truckride::vehicle::{Description, ElementRole, Plate};

fn built() -> Option<&'static Path> {
    common::fmus_built()
}

/// The 3D run of a scene with its truck from `truck` (a changed truck: `change`).
fn multibody_run(
    scene: &Path,
    truck: &Path,
    change: impl Fn(&mut truckride::vehicle::Truck),
) -> MultibodyRun {
    let scene = Scene::load(scene).unwrap();
    let description = Description::load(truck).unwrap();
    let mut truck = scene.truck(&description).unwrap();
    change(&mut truck);
    let model = MultibodyModel::from_truck(&truck, scene.effects).unwrap();
    let excitation = scene.excitation(&truck, scene.time_step_s).unwrap();
    let rig = scene.rig(&truck, &description).unwrap();
    Simulation::on_rig(&model, &rig, scene.time_step_s)
        .unwrap()
        .run(&excitation, scene.duration_s, scene.steps_per_output(), 0)
        .unwrap()
}

/// The largest difference between two runs' channels relative to the channel's r.m.s.
fn largest_relative_difference(a: &MultibodyRun, b: &MultibodyRun) -> (f64, String) {
    assert_eq!(a.series.time_s, b.series.time_s);
    let mut worst = (0.0, String::new());
    for c in &a.series.channels {
        let (diff, rms) = common::largest_difference(&c.values, b.series.get(&c.name).unwrap());
        let relative = if rms > 0.0 { diff / rms } else { diff };
        if relative > worst.0 {
            worst = (relative, c.name.clone());
        }
    }
    worst
}

/// Every shipped `*-skyhook-fmu.toml` scene (both trucks on class B, C and D) prints what
/// its built-in twin `*-skyhook.toml` prints, both models,
/// every metric: the FMU's controller is the built-in law's, called at the physics step.
#[test]
fn each_fmu_scene_is_its_built_in_twin() {
    let Some(dir) = built() else { return };
    let scenes = common::scene_files("scenes/semi-active");
    let fmu: Vec<_> = scenes
        .iter()
        .filter(|p| p.to_string_lossy().ends_with("-skyhook-fmu.toml"))
        .collect();
    assert_eq!(fmu.len(), 6, "{fmu:?}");
    for scene in fmu {
        let name = scene.file_name().unwrap().to_string_lossy().to_string();
        let twin = name.replace("-fmu", "");
        let run = |s: &str| {
            let (code, out, err) = common::truckride_in(
                dir,
                &[
                    "run",
                    &format!("scenes/semi-active/{s}"),
                    "--json",
                    "--no-rrd",
                ],
            );
            assert_eq!(code, 0, "{s}: {err}");
            serde_json::from_str::<serde_json::Value>(&out).unwrap()
        };
        let (mut a, mut b) = (run(&name), run(&twin));
        // The linear model names the law it takes a stand-in for: fmu, and skyhook.
        let stand_ins =
            |v: &mut serde_json::Value| v["models"]["linear"]["passive_stand_ins"].take();
        let (sa, sb) = (stand_ins(&mut a), stand_ins(&mut b));
        assert_eq!(sa.as_array().unwrap().len(), sb.as_array().unwrap().len());
        assert!(sa[0].as_str().unwrap().ends_with("(fmu)"), "{sa}");
        assert!(sb[0].as_str().unwrap().ends_with("(skyhook)"), "{sb}");
        assert_eq!(a["models"], b["models"], "{name} against {twin}");
        assert_eq!(a["comparison"], b["comparison"], "{name} against {twin}");
        assert!(
            a["models"]["multibody"]["seat"]["axes"]["z"]["a_w_m_s2"]
                .as_f64()
                .unwrap()
                > 0.1
        );
    }
}

/// The FMI 3.0 FMU (pythonfmu3) in the same places: the built-in law's 3D run, every
/// channel within 1e-9 of its r.m.s.
#[test]
fn the_fmi_3_controller_is_the_built_in_law() {
    let Some(dir) = built() else { return };
    let text = std::fs::read_to_string(dir.join("models/truck-skyhook-fmu.toml")).unwrap();
    let fmi3 = dir.join("models/truck-skyhook-fmu3.toml");
    std::fs::write(
        &fmi3,
        text.replace("fmu/skyhook_damper.fmu", "fmu/skyhook_damper3.fmu"),
    )
    .unwrap();
    let scene = dir.join("scenes/semi-active/class-c-60kmh-skyhook.toml");
    let built_in = multibody_run(&scene, &dir.join("models/truck-skyhook.toml"), |_| {});
    let from_fmu = multibody_run(&scene, &fmi3, |_| {});
    let (worst, channel) = largest_relative_difference(&built_in, &from_fmu);
    assert!(worst < 1e-9, "{channel}: {worst}");
}

/// The built-in skyhook with its damper's force held over `every` physics steps, as an FMU
/// element's force is held over its communication step: the test's own law, beside the
/// shipped one.
#[derive(Debug, Clone)]
struct HeldSkyhook {
    sky: Skyhook,
    every: u64,
}

impl Declared for HeldSkyhook {
    const NAME: &'static str = "held_skyhook";
    const SUMMARY: &'static str = "the skyhook, its damper's force held";
    const PARAMETERS: &'static [Parameter<Self>] = &[];
    const ROLES: &'static [RoleUse] = &[];
    fn blank() -> Self {
        HeldSkyhook {
            sky: Skyhook::blank(),
            every: 1,
        }
    }
}

impl ForceLaw for HeldSkyhook {
    // Evaluated once per physics step (the simulation's force pass): state [held force,
    // steps].
    fn evaluate(
        &self,
        x: &LawInput,
        preload: &nalgebra::Vector3<f64>,
        options: &LawOptions,
        state: &mut [f64],
    ) -> LawOutput {
        let parts = &self.sky.parts;
        if (state[1] as u64).is_multiple_of(self.every) {
            state[0] = parts.damper.force_n(self.sky.demand_n(x), x.rate.z);
        }
        state[1] += 1.0;
        let mut o = parts.passive.evaluate_spring(x, preload, options);
        o.force.z += state[0];
        o
    }
    fn tangent(&self, _preload: &nalgebra::Vector3<f64>) -> Tangent {
        self.sky.parts.tangent()
    }
    fn travel_m(&self) -> Option<f64> {
        self.sky.parts.passive.travel_m()
    }
    fn stop(&self) -> Option<ProgressiveStop> {
        self.sky.parts.passive.stop()
    }
    fn is_linear(&self) -> bool {
        false
    }
    fn state_len(&self) -> usize {
        2
    }
}

/// The skyhook's elements of a truck with their damper's force held over `every` steps.
fn hold_skyhook(truck: &mut truckride::vehicle::Truck, every: u64) {
    for e in truck
        .elements
        .iter_mut()
        .filter(|e| e.law.name() == "skyhook")
    {
        let mut sky = Skyhook::blank();
        for p in Skyhook::PARAMETERS {
            *(p.place)(&mut sky) = e.law.get(p.name).unwrap();
        }
        e.law = Law::new(HeldSkyhook { sky, every });
    }
}

/// At a communication step of five physics steps (10 ms at 2 ms) the FMU's force is held
/// in between; the built-in law held the same way gives the same run (every channel within
/// 1e-9 of its r.m.s.), and the hold changes the run (so that the comparison sees it).
#[test]
fn a_communication_step_of_five_physics_steps_is_the_built_in_law_held() {
    let Some(dir) = built() else { return };
    let scene = dir.join("scenes/semi-active/class-c-60kmh-skyhook.toml");
    let built_in = dir.join("models/truck-skyhook.toml");
    let held = multibody_run(&scene, &built_in, |t| hold_skyhook(t, 5));
    let from_fmu = multibody_run(&scene, &dir.join("models/truck-skyhook-fmu.toml"), |t| {
        for e in t.elements.iter_mut().filter(|e| e.law.name() == "fmu") {
            e.law.set("communication_step_s", 0.01).unwrap();
        }
    });
    let (worst, channel) = largest_relative_difference(&held, &from_fmu);
    assert!(worst < 1e-9, "{channel}: {worst}");
    let every_step = multibody_run(&scene, &built_in, |t| hold_skyhook(t, 1));
    let unheld = multibody_run(&scene, &built_in, |_| {});
    assert_eq!(largest_relative_difference(&every_step, &unheld).0, 0.0);
    let (change, _) = largest_relative_difference(&held, &unheld);
    assert!(
        change > 1e-3,
        "holding the force changed the run by only {change}"
    );
}

/// The passive damper FMU (`force_n = -c rate_m_s`) beside a spring on one mass over a
/// plate is the spring-damper of that c, sample for sample; with its `tangent_c` the
/// linearised model is the same.
#[test]
fn a_passive_damper_fmu_is_the_spring_damper_of_its_damping() {
    let Some(dir) = built() else { return };
    let fmu = dir.join("components/PassiveDamper.fmu");
    let table = |text: &str| -> toml::Table { toml::from_str(text).unwrap() };
    let from_fmu = Law::parse(
        "fmu",
        &table(&format!(
            "fmu = {:?}\nk = 20000.0\ntangent_c = 800.0\nparameters = {{ c = 800.0 }}",
            fmu.display().to_string()
        )),
    )
    .unwrap();
    let passive = Law::parse("spring_damper", &table("k = 20000.0\nc = 800.0")).unwrap();
    let model = |law: Law| {
        let m = common::one_mass(300.0, law, ElementRole::SeatSuspension, 9.81);
        MultibodyModel::new(&m, NonlinearEffects::default()).unwrap()
    };
    let (a, b) = (model(from_fmu), model(passive));
    assert_eq!(a.linearised.stiffness, b.linearised.stiffness);
    assert_eq!(a.linearised.damping, b.linearised.damping);
    assert_eq!(a.modes(), b.modes());
    let sine = Excitation::signal(
        TimeSignal::Sine {
            amplitude_m: 0.01,
            frequency_hz: 1.4,
            phase_rad: 0.0,
            start_s: 0.0,
            taper_s: 1.0,
        },
        &[Plate::FRONT_LEFT],
    );
    let run = |m: &MultibodyModel| {
        Simulation::new(m, 0.002)
            .unwrap()
            .run(&sine, 5.0, 1, 0)
            .unwrap()
    };
    let (ra, rb) = (run(&a), run(&b));
    assert_eq!(ra.series, rb.series);
    let x = ra.series.get("mass.displacement_m").unwrap();
    assert!(x.iter().any(|v| v.abs() > 5e-3), "the mass moved");
}

/// Bad FMUs, each refused before the run or stopping it with the element and the FMU
/// named, and no output left: no `force_n` (its variables listed), an input outside the
/// contract, a model-exchange-only FMU, an instantiation that fails, a NaN force, a step
/// that fails (its log message shown), a missing file, a parameter it does not have, a
/// communication step that is not whole.
#[test]
fn bad_fmus_are_refused_or_stop_the_run_where_they_are() {
    let Some(dir) = built() else { return };
    let components = dir.join("components");
    // A model-exchange-only FMU: the passive damper with its CoSimulation element renamed.
    let me_fmu = components.join("ModelExchangeOnly.fmu");
    rewrite_description(&components.join("PassiveDamper.fmu"), &me_fmu, |xml| {
        xml.replace("<CoSimulation", "<ModelExchange")
    });
    // An output that shares an input's value reference: the passive damper's force_n
    // given rate_m_s's.
    let shared = components.join("SharedReference.fmu");
    rewrite_description(&components.join("PassiveDamper.fmu"), &shared, |xml| {
        xml.replace(
            "name=\"force_n\" valueReference=\"2\"",
            "name=\"force_n\" valueReference=\"0\"",
        )
    });
    // An input outside the element's contract: the passive damper's rate renamed.
    let foreign_input = components.join("ForeignInput.fmu");
    rewrite_description(
        &components.join("PassiveDamper.fmu"),
        &foreign_input,
        |xml| xml.replace("\"rate_m_s\"", "\"speed_kmh\""),
    );
    let text = std::fs::read_to_string(dir.join("models/truck-skyhook-fmu.toml")).unwrap();
    let with = |fmu: &str, extra: &str| {
        text.replacen(
            "fmu = \"fmu/skyhook_damper.fmu\"\nparameters = { c_sky = 4000.0, c_min = 300.0, c_max = 6000.0 }",
            &format!("fmu = \"{fmu}\"\n{extra}"),
            1,
        )
    };
    let component = |name: &str| components.join(name).display().to_string();
    for (truck, stage, says) in [
        (
            with(&component("NoForce.fmu"), ""),
            "refused",
            "has no real output 'force_n'; it has: rate_m_s (input), f (output)",
        ),
        (
            with(&me_fmu.display().to_string(), ""),
            "refused",
            "it is not a co-simulation FMU (it has ModelExchange only)",
        ),
        (
            with(&foreign_input.display().to_string(), ""),
            "refused",
            "input 'speed_kmh' is none a force element gives (it gives time_s, deflection_m, rate_m_s,",
        ),
        (
            with("fmu/missing.fmu", ""),
            "refused",
            "fmu/missing.fmu: cannot read it",
        ),
        (
            with(
                &component("PassiveDamper.fmu"),
                "parameters = { c_sky = 1.0 }",
            ),
            "refused",
            "has no real parameter 'c_sky'; it has: rate_m_s (input), c (parameter), force_n (output)",
        ),
        (
            with(
                &component("PassiveDamper.fmu"),
                "communication_step_s = 0.003",
            ),
            "stopped",
            "communication_step_s = 0.003 s is not a whole number of physics steps (0.002 s)",
        ),
        (
            with(&component("NanForce.fmu"), ""),
            "stopped",
            "gave force_n = NaN at t = 0.5 s",
        ),
        (
            with(&component("FailingInit.fmu"), ""),
            "stopped",
            "fmi2Instantiate returned no instance",
        ),
        (
            with(&component("FailingStep.fmu"), ""),
            "stopped",
            "fmi2DoStep returned Discard: the valve model left its table",
        ),
        (
            with(&shared.display().to_string(), ""),
            "refused",
            "its output 'force_n' and its input 'rate_m_s' share value reference 0",
        ),
        (
            with(
                &component("PassiveDamper.fmu"),
                "communication_step_s = 30.0",
            ),
            "refused",
            "communication_step_s = 30 s is longer than the run (20 s)",
        ),
        (
            with(&component("PassiveDamper.fmu"), "fmu_timeout_s = 0.0"),
            "refused",
            "fmu_timeout_s = 0 s must be positive and finite",
        ),
        (
            with(&component("HangingStep.fmu"), "fmu_timeout_s = 1.0"),
            "stopped",
            "fmi2DoStep did not return within 1 s (fmu_timeout_s)",
        ),
        (
            with(&component("HugeForce.fmu"), ""),
            "stopped",
            "(FMU HugeForce.fmu) last gave force_n = 1.0000e9 N",
        ),
    ] {
        let file = dir.join("models/bad-fmu.toml");
        std::fs::write(&file, &truck).unwrap();
        let out = dir.join("bad-out");
        let _ = std::fs::remove_dir_all(&out);
        let started = std::time::Instant::now();
        let (code, _, err) = common::truckride_in(
            dir,
            &[
                "run",
                "scenes/semi-active/class-c-60kmh-skyhook-fmu.toml",
                "--truck",
                "models/bad-fmu.toml",
                "--json",
                "--csv",
                "bad-out/run.csv",
                "--rrd",
                "bad-out/run.rrd",
            ],
        );
        assert_ne!(code, 0, "{says}: {err}");
        assert!(
            err.contains("element 'cabin_mount_rear_left'") && err.contains(says),
            "{stage}: {says}\n{err}"
        );
        if stage == "refused" {
            assert!(err.contains("bad-fmu.toml:"), "{err}");
        }
        // An FMU's failure is not put down to the scene's physics step.
        assert!(!err.contains("time_step_s = 0.002:"), "{says}: {err}");
        assert!(
            !out.join("run.csv").exists() && !out.join("run.rrd").exists(),
            "{says}: output left"
        );
        // A controller that never returns is given up after its limit, not waited for.
        assert!(
            started.elapsed() < std::time::Duration::from_secs(60),
            "{says}: took {:?}",
            started.elapsed()
        );
    }
    // The half truck alone does not step the FMU, and meets its errors all the same.
    std::fs::write(
        dir.join("models/bad-fmu.toml"),
        with(&component("FailingInit.fmu"), ""),
    )
    .unwrap();
    let (code, _, err) = common::truckride_in(
        dir,
        &[
            "run",
            "scenes/semi-active/class-c-60kmh-skyhook-fmu.toml",
            "--truck",
            "models/bad-fmu.toml",
            "--model",
            "linear",
            "--no-rrd",
        ],
    );
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("bad-fmu.toml: element 'cabin_mount_rear_left'")
            && err.contains("fmi2Instantiate returned no instance"),
        "{err}"
    );
}

/// A controller that prints in its step: its lines go to standard error with its FMU's
/// and element's names, and `run --json` prints one JSON document.
#[test]
fn what_an_fmu_prints_goes_to_standard_error_with_its_name() {
    let Some(dir) = built() else { return };
    let text = std::fs::read_to_string(dir.join("models/truck-skyhook-fmu.toml")).unwrap();
    let truck = text.replacen(
        "fmu = \"fmu/skyhook_damper.fmu\"\nparameters = { c_sky = 4000.0, c_min = 300.0, c_max = 6000.0 }",
        &format!(
            "fmu = \"{}\"",
            dir.join("components/PrintingStep.fmu").display()
        ),
        1,
    );
    std::fs::write(dir.join("models/printing-fmu.toml"), truck).unwrap();
    let (code, out, err) = common::truckride_in(
        dir,
        &[
            "run",
            "scenes/semi-active/class-c-60kmh-skyhook-fmu.toml",
            "--truck",
            "models/printing-fmu.toml",
            "--model",
            "multibody",
            "--json",
            "--no-rrd",
        ],
    );
    assert_eq!(code, 0, "{err}");
    let summary: serde_json::Value = serde_json::from_str(&out)
        .unwrap_or_else(|e| panic!("run --json is not one JSON document ({e}):\n{out}"));
    assert!(summary["models"]["multibody"].is_object());
    assert!(
        err.contains(
            "FMU PrintingStep.fmu (cabin_mount_rear_left) printed: printing_step: t = 0.000 s"
        ),
        "{err}"
    );
    // Every step it printed in (t = 0 to 0.008 s), each line once.
    assert_eq!(err.matches("printed: printing_step:").count(), 5, "{err}");
}

/// Copies an FMU with its model description changed.
fn rewrite_description(from: &Path, to: &Path, change: impl Fn(&str) -> String) {
    use std::io::{Read, Write};
    let mut zip = zip::ZipArchive::new(std::fs::File::open(from).unwrap()).unwrap();
    let mut out = zip::ZipWriter::new(std::fs::File::create(to).unwrap());
    for i in 0..zip.len() {
        let mut f = zip.by_index(i).unwrap();
        let mut bytes = Vec::new();
        f.read_to_end(&mut bytes).unwrap();
        let name = f.name().unwrap().to_string();
        if name == "modelDescription.xml" {
            bytes = change(&String::from_utf8(bytes).unwrap()).into_bytes();
        }
        out.start_file(name, zip::write::SimpleFileOptions::default())
            .unwrap();
        out.write_all(&bytes).unwrap();
    }
    out.finish().unwrap();
}

/// A study runs its designs on several threads, each simulation with FMU instances of its
/// own: the study over the seat's rate on the FMU scene gives the built-in scene's designs
/// exactly. (Instantiation is one at a time in the process, `src/fmi/instance.rs`: the
/// tests of this file, on the harness's threads, once started Python in two pythonfmu
/// instances together, which it does not survive.)
#[test]
fn a_study_runs_fmu_designs_in_parallel_as_the_built_in_law() {
    let Some(dir) = built() else { return };
    let study = |scene: &str| {
        let (code, out, err) = common::truckride_in(
            dir,
            &[
                "sweep",
                &format!("scenes/semi-active/{scene}"),
                "--param",
                "seat.k=8000:12000:4",
                "--model",
                "multibody",
                "--json",
            ],
        );
        assert_eq!(code, 0, "{scene}: {err}");
        let d: serde_json::Value = serde_json::from_str(&out).unwrap();
        d["designs"].clone()
    };
    let (fmu, built_in) = (
        study("class-c-60kmh-skyhook-fmu.toml"),
        study("class-c-60kmh-skyhook.toml"),
    );
    assert_eq!(fmu.as_array().unwrap().len(), 4);
    assert_eq!(fmu, built_in);
}

/// A run stopped by Ctrl-C removes the FMU it unpacked, as it removes its staged outputs
/// (exit 130).
#[test]
fn a_run_stopped_by_ctrl_c_leaves_no_unpacked_fmu() {
    let Some(dir) = built() else { return };
    let tmp = common::scratch("fmu-ctrl-c-tmp");
    let mut child = std::process::Command::new(env!("CARGO_BIN_EXE_truckride"))
        .args([
            "run",
            "scenes/semi-active/class-c-60kmh-skyhook-fmu.toml",
            "--model",
            "multibody",
            "--no-rrd",
        ])
        .current_dir(dir)
        .env("TMPDIR", &tmp)
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    let unpacked = || {
        std::fs::read_dir(&tmp)
            .unwrap()
            .flatten()
            .filter(|e| {
                e.file_name()
                    .to_string_lossy()
                    .starts_with("truckride-fmu-")
            })
            .count()
    };
    let started = std::time::Instant::now();
    while unpacked() == 0 && started.elapsed() < std::time::Duration::from_secs(30) {
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    assert!(unpacked() >= 1, "the run never unpacked its FMU");
    // Into the run (the FMU instantiated and stepping), then Ctrl-C.
    std::thread::sleep(std::time::Duration::from_millis(500));
    // SAFETY: a signal to a child of this test.
    unsafe { libc::kill(child.id() as i32, libc::SIGINT) };
    let status = child.wait().unwrap();
    assert_eq!(status.code(), Some(130), "{status:?}");
    assert_eq!(unpacked(), 0, "unpacked FMUs left in {}", tmp.display());
}
