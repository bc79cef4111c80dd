//! Speed of the rig and the road: enveloping a 10 s road at 1 kHz for four wheels (target
//! <= 5 ms), and what the servo rig adds to a multibody step (target <= 30 %).

use std::hint::black_box;
use std::path::Path;

use criterion::{Criterion, criterion_group, criterion_main};
use truckride::excitation::{BuildContext, Excitation, ExcitationSpec, TyreEnvelope};
use truckride::multibody::{MultibodyModel, NonlinearEffects, Simulation};
use truckride::scene::Scene;
use truckride::vehicle::{Description, Plate, Variant};

/// Builds the excitation (the envelope is made here) and samples it at 1 kHz for 10 s on
/// the four plates.
fn envelope(specs: &[ExcitationSpec], ctx: BuildContext<'_>) -> f64 {
    let ex = Excitation::build(specs, ctx).unwrap();
    let mut sum = 0.0;
    for i in 0..10_000 {
        for p in ex.plates_at(i as f64 * 1e-3) {
            sum += p.displacement_m;
        }
    }
    sum
}

fn bench(c: &mut Criterion) {
    let d = Description::load(&Description::default_path()).unwrap();
    let truck = d.truck(&Variant::default()).unwrap();
    let tyres: truckride::vehicle::PerPlate<_> = std::array::from_fn(|k| {
        truck
            .tyre_on(Plate::at(k % truck.plates.len()))
            .unwrap()
            .1
            .with_static_load(12_000.0, 900_000.0)
    });
    let mut group = c.benchmark_group("rig");
    group.sample_size(20);
    let road = |text: &str| -> Vec<ExcitationSpec> {
        #[derive(serde::Deserialize)]
        struct F {
            excitation: Vec<ExcitationSpec>,
        }
        toml::from_str::<F>(text).unwrap().excitation
    };
    let iso = road(
        "[[excitation]]\ntype = \"iso8608\"\nclass = \"C\"\nspeed_kmh = 60.0\nseed = 1\ntracks = \"independent\"\n",
    );
    let bump = road(
        "[[excitation]]\ntype = \"bump\"\nheight_m = 0.1\nlength_m = 0.5\nspeed_kmh = 10.0\nstart_s = 0.5\n",
    );
    for (name, specs) in [
        ("ISO 8608 class C at 60 km/h", &iso),
        ("thesis bump at 10 km/h", &bump),
    ] {
        for envelope_kind in [
            TyreEnvelope::Point,
            TyreEnvelope::Disc,
            TyreEnvelope::Flexible,
        ] {
            let behind = truck.axles_behind_front_m();
            let mut ctx = BuildContext::new(&truck.plates, &behind, 10.0, Path::new("."));
            ctx.tyres = tyres;
            ctx.tyre_envelope = envelope_kind;
            group.bench_function(
                format!(
                    "10 s {name}, four wheels at 1 kHz, {}",
                    envelope_kind.as_str()
                ),
                |b| b.iter(|| black_box(envelope(specs, ctx))),
            );
        }
    }
    // One multibody step on the ideal rig and on the servo rig (the servo scene's 1 ms).
    let scene = Scene::load(Path::new("scenes/iso8608-class-c-60kmh-servo.toml")).unwrap();
    let rig = scene.rig(&truck, &d).unwrap();
    let mut ideal = scene.clone();
    ideal.rig.mode = truckride::rig::RigMode::Ideal;
    let ideal_rig = ideal.rig(&truck, &d).unwrap();
    let model = MultibodyModel::from_truck(&truck, NonlinearEffects::default()).unwrap();
    let ex = scene.excitation(&truck, scene.time_step_s).unwrap();
    for (label, r) in [("ideal", &ideal_rig), ("servo", &rig)] {
        group.bench_function(
            format!("one step on the {label} rig (from 2000, 1 ms)"),
            |b| {
                b.iter_custom(|iters| {
                    let mut total = std::time::Duration::ZERO;
                    for _ in 0..iters {
                        let sim = Simulation::on_rig(&model, r, 0.001).unwrap();
                        let t0 = std::time::Instant::now();
                        black_box(sim.run(&ex, 2.0, 1_000_000, 0).unwrap());
                        total += t0.elapsed() / 2000;
                    }
                    total
                })
            },
        );
    }
    group.finish();
    iteration(&d);
}

/// Drive-file iteration on a 60 s target of the servo rig: the identification (512 s of
/// commands) and one iteration (a 60 s 3D run and the update), timed as the difference
/// of runs with one and with three iterations (a tolerance of zero never converges).
fn iteration(d: &Description) {
    use truckride::study::iteration::{self, IterationSpec, Target};
    let mut scene = Scene::load(Path::new("scenes/iso8608-class-c-60kmh-servo.toml")).unwrap();
    scene.duration_s = 60.0;
    let out =
        truckride::run::run_scene(&scene, d, &[truckride::scene::ModelKind::Multibody]).unwrap();
    let s = &out.models[0].series;
    let channels = [
        "front_axle.acceleration_m_s2",
        "rear_axle.acceleration_m_s2",
        "cabin_floor_driver.acceleration_z_m_s2",
        "cabin_floor_codriver.acceleration_z_m_s2",
    ];
    let target = Target {
        step_s: s.step_s(),
        channels: channels
            .iter()
            .map(|c| (c.to_string(), s.get(c).unwrap().to_vec()))
            .collect(),
    };
    let time = |iterations: usize| {
        let spec = IterationSpec {
            tolerance: 1e-9,
            max_iterations: iterations,
            ..IterationSpec::default()
        };
        let t0 = std::time::Instant::now();
        black_box(iteration::iterate(&scene, d, &target, &spec).unwrap());
        t0.elapsed().as_secs_f64()
    };
    let (one, three) = (time(1), time(3));
    let per = (three - one) / 2.0;
    eprintln!(
        "drive-file iteration, 60 s drive on the servo rig: identification {:.2} s, one iteration (60 s 3D run and the update) {:.2} s",
        one - per,
        per
    );
}

criterion_group!(benches, bench);
criterion_main!(benches);
