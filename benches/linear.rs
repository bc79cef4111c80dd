//! Speed of the 7-DOF half truck: a 10-s bump response at 1 kHz output (target <= 1 ms),
//! an FRF at 1000 frequencies (<= 1 ms), the modes (<= 50 us).

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use truckride::dsp::frequency_grid;
use truckride::excitation::Excitation;
use truckride::linear::{FrfOutput, HalfTruck, HalfTruckDof, Quantity, RoadInput};
use truckride::run::road_samples;
use truckride::vehicle::{Description, Variant};

fn model() -> HalfTruck {
    let d = Description::load(&Description::default_path()).unwrap();
    HalfTruck::from_truck(&d.truck(&Variant::default()).unwrap()).unwrap()
}

fn bench(c: &mut Criterion) {
    let m = model();
    let ex = Excitation::thesis_bump(m.wheelbase_m);
    let road = road_samples(&ex.sample(&truckride::vehicle::Plates::default(), 1e-3, 10_001));
    c.bench_function("linear bump response 10 s at 1 kHz (simulate)", |b| {
        b.iter(|| black_box(m.simulate(black_box(&road)).unwrap()))
    });
    c.bench_function(
        "linear bump response 10 s at 1 kHz (sample road, simulate, seat acceleration)",
        |b| {
            b.iter(|| {
                let road =
                    road_samples(&ex.sample(&truckride::vehicle::Plates::default(), 1e-3, 10_001));
                let r = m.simulate(&road).unwrap();
                black_box(r.acceleration(HalfTruckDof::Seat))
            })
        },
    );
    let f = frequency_grid(0.1, 20.0, 1000, true);
    c.bench_function("linear FRF seat/road at 1000 frequencies", |b| {
        b.iter(|| {
            black_box(
                m.frequency_response(
                    RoadInput::InPhase,
                    FrfOutput::Dof(HalfTruckDof::Seat),
                    Quantity::Displacement,
                    black_box(&f),
                )
                .unwrap(),
            )
        })
    });
    c.bench_function("linear modes", |b| b.iter(|| black_box(m.modes().unwrap())));
    let a = m.state_matrix();
    c.bench_function(
        "linear modes: Schur eigenvalues alone (part of the above)",
        |b| b.iter(|| black_box(black_box(&a).complex_eigenvalues())),
    );
}

criterion_group!(benches, bench);
criterion_main!(benches);
