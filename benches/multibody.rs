//! Speed of the multibody truck: 20 s of the thesis bump at the step its accuracy needs
//! (2 ms, output at 500 Hz), target at least 200 times faster than real time on one
//! core, i.e. <= 100 ms; and the cost of one step.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use truckride::excitation::{Excitation, KMH_TO_M_S, PlateSelection, RoadProfile};
use truckride::multibody::{MultibodyModel, NonlinearEffects, Simulation};
use truckride::vehicle::{Description, Variant};

const DT_S: f64 = 0.002;

fn bench(c: &mut Criterion) {
    let d = Description::load(&Description::default_path()).unwrap();
    let truck = d.truck(&Variant::default()).unwrap();
    let model = MultibodyModel::from_truck(&truck, NonlinearEffects::default()).unwrap();
    let ex = Excitation::road(
        RoadProfile::Bump {
            height_m: 0.1,
            length_m: 0.5,
        },
        10.0 * KMH_TO_M_S,
        0.5,
        truck.wheelbase_m(),
        PlateSelection::all(),
    );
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
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
