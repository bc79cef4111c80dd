//! Speed of the multibody truck: 20 s of the thesis bump at the step its accuracy needs
//! (2 ms, output at 500 Hz), target at least 200 times faster than real time on one
//! core, i.e. <= 100 ms; and the cost of one step.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use truckride::excitation::Excitation;
use truckride::multibody::{MultibodyModel, NonlinearEffects, Simulation};
use truckride::scene::ModelKind;
use truckride::vehicle::{Description, Variant};

const DT_S: f64 = 0.002;

fn bench(c: &mut Criterion) {
    let d = Description::load(&Description::default_path()).unwrap();
    let truck = d.truck(&Variant::default()).unwrap();
    let model = MultibodyModel::from_truck(&truck, NonlinearEffects::default()).unwrap();
    let ex = Excitation::thesis_bump(truck.wheelbase_m());
    let mut group = c.benchmark_group("multibody");
    group.sample_size(20);
    group.bench_function("20 s thesis bump, dt 2 ms, 500 Hz output", |b| {
        b.iter(|| {
            let sim = Simulation::new(&model, DT_S).unwrap();
            black_box(sim.run(&ex, 20.0, 1, 0).unwrap())
        })
    });
    group.bench_function("one step (from 1000 steps, no output)", |b| {
        b.iter_custom(|iters| {
            let mut total = std::time::Duration::ZERO;
            for _ in 0..iters {
                let sim = Simulation::new(&model, DT_S).unwrap();
                let t0 = std::time::Instant::now();
                black_box(sim.run(&ex, 1000.0 * DT_S, 1_000_000, 0).unwrap());
                total += t0.elapsed() / 1000;
            }
            total
        })
    });
    group.bench_function("build the model from the truck (linearise, preload)", |b| {
        b.iter(|| {
            black_box(MultibodyModel::from_truck(&truck, NonlinearEffects::default()).unwrap())
        })
    });
    // A whole run of the scene (both models, 20 s) against the same run recorded.
    let scene = truckride::scene::Scene::load(std::path::Path::new("scenes/bump-10kmh.toml"))
        .unwrap()
        .with_cli(None, None, vec![]);
    let mut scene20 = scene.clone();
    scene20.duration_s = 20.0;
    group.bench_function(
        "20 s thesis bump, both models (run_scene and its summary)",
        |b| {
            b.iter(|| {
                let out = truckride::run::run_scene(
                    &scene20,
                    &d,
                    &[ModelKind::Linear, ModelKind::Multibody],
                )
                .unwrap();
                black_box(out.summary())
            })
        },
    );
    let dir = std::env::temp_dir().join("truckride-bench");
    std::fs::create_dir_all(&dir).unwrap();
    let options = truckride::recording::RecordingOptions {
        path: dir.join("bench.rrd"),
        animation_rate_hz: 100.0,
        recording_id: "truckride-bench".into(),
        name: "bench".into(),
    };
    // As `truckride run` does it: each model recorded as soon as it has run.
    let recorded_run = || {
        let mut session = None;
        let out = truckride::run::run_scene_with(
            &scene20,
            &d,
            &[ModelKind::Linear, ModelKind::Multibody],
            |truck, model| {
                if session.is_none() {
                    session = Some(truckride::recording::Session::start(&options, truck)?);
                }
                session.as_mut().unwrap().log_model(truck, model)?;
                Ok::<(), Box<dyn std::error::Error>>(())
            },
        )
        .unwrap();
        let summary = out.summary();
        session.unwrap().finish(&out, &summary).unwrap()
    };
    group.bench_function(
        "20 s thesis bump, both models, recorded (run_scene_with + Session)",
        |b| b.iter(|| black_box(recorded_run())),
    );
    let stats = recorded_run();
    eprintln!(
        "recording of the 20 s bump run: {} bytes ({:.2} MiB)",
        stats.bytes.len(),
        stats.bytes.len() as f64 / 1048576.0
    );
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
