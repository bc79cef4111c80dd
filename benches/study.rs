//! Speed of the design studies on two cores (rayon), targets from the studies issue:
//! a linear sweep of 100 x 100 cabin-mount designs over the thesis bump in at most 1 s
//! (issue 25; 5 s before the designs were stepped in modal coordinates);
//! the same grid on an ISO 8608 road in the frequency domain in at most 0.5 s; the twelve
//! design scenarios through the multibody model in at most 10 s.

use std::hint::black_box;
use std::time::Duration;

use criterion::{Criterion, criterion_group, criterion_main};
use truckride::scene::{ModelKind, Scene};
use truckride::study::sweep::{self, IsoRoad, Mounts, Road, SweepModel, SweepSpec};
use truckride::study::{GridAxis, scenarios};
use truckride::vehicle::Description;

fn grid(road: Road) -> SweepSpec {
    SweepSpec {
        k: GridAxis::parse("20000:200000:100", "k").unwrap(),
        c: GridAxis::parse("500:10000:100", "c").unwrap(),
        mounts: Mounts::Both,
        model: SweepModel::Linear,
        road,
        constraints: None,
        cross_check: false,
    }
}

fn bench(c: &mut Criterion) {
    let d = Description::load(&Description::default_path()).unwrap();
    let scene = Scene::load(&Scene::default_path()).unwrap();
    println!("rayon threads: {}", rayon::current_num_threads());
    let mut group = c.benchmark_group("study");
    group.sample_size(10);
    group.measurement_time(Duration::from_secs(40));
    group.bench_function("linear bump sweep 100 x 100 (10 s at 500 Hz each)", |b| {
        let spec = grid(Road::Scene);
        b.iter(|| black_box(sweep::run(&scene, &d, &spec).unwrap()))
    });
    group.measurement_time(Duration::from_secs(10));
    group.bench_function("linear ISO 8608 sweep 100 x 100, frequency domain", |b| {
        let spec = grid(Road::Iso8608(IsoRoad::new("C", 60.0)));
        b.iter(|| black_box(sweep::run(&scene, &d, &spec).unwrap()))
    });
    group.measurement_time(Duration::from_secs(20));
    group.bench_function("twelve scenarios through the multibody model", |b| {
        b.iter(|| black_box(scenarios::run(&scene, &d, &[ModelKind::Multibody], &[]).unwrap()))
    });
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
