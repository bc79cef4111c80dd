//! Speed of the full truck (models/full-truck/): 20 s of an ISO 8608 class C road at
//! 60 km/h, enveloped by the tyres, through the 3D truck alone (target: at least 100 times
//! faster than real time on one core, i.e. <= 200 ms), at the step its accuracy needs.
//!
//! The step: before timing, the same 20 s are run at 2, 1, 0.5 and 0.25 ms, and the
//! seat's ISO 2631-1 values (a_w in z, the vibration total value a_v) and the largest
//! rear cab-mount travel are compared with the 0.25 ms run's; the largest step whose ISO
//! values are within 1 % and whose travel is within 0.5 mm (a rattle space is designed to
//! the millimetre) is the one timed (printed with the table).
//! `cargo bench --bench full_truck`.

use std::hint::black_box;
use std::path::Path;

use criterion::{Criterion, criterion_group, criterion_main};
use truckride::run::run_scene;
use truckride::scene::{ModelKind, Scene};
use truckride::vehicle::Description;

const SCENE: &str = "scenes/full-truck/iso8608-class-c-60kmh.toml";

/// (seat a_w z, seat a_v, largest rear cab-mount travel) of a 3D run at `dt_s`.
fn figures(scene: &Scene, d: &Description, dt_s: f64) -> [f64; 3] {
    let mut s = scene.clone();
    s.time_step_s = dt_s;
    let out = run_scene(&s, d, &[ModelKind::Multibody]).unwrap();
    let summary = out.summary();
    let m = &summary.models["multibody"];
    let seat = &m.seat;
    [
        seat.iso.as_ref().unwrap().a_w_m_s2,
        seat.a_v_m_s2.unwrap(),
        1e3 * m.elements["cabin_mount_rear"].max_deflection_m,
    ]
}

fn bench(c: &mut Criterion) {
    let scene = Scene::load(Path::new(SCENE)).unwrap();
    let d = Description::load(&scene.truck_file).unwrap();
    let steps = [0.002, 0.001, 0.0005];
    let reference = figures(&scene, &d, 0.00025);
    println!("step convergence on {SCENE} (3D truck, 20 s), against dt = 0.25 ms:");
    println!("  dt ms   a_w z m/s^2   a_v m/s^2   cab mount mm   ISO change   travel change");
    println!(
        "   0.25   {:11.5}   {:9.5}   {:12.3}",
        reference[0], reference[1], reference[2]
    );
    let mut chosen = steps[steps.len() - 1];
    for dt in steps.iter().rev() {
        let f = figures(&scene, &d, *dt);
        let iso = (0..2)
            .map(|i| (f[i] / reference[i] - 1.0).abs())
            .fold(0.0f64, f64::max);
        let travel_mm = (f[2] - reference[2]).abs();
        println!(
            "  {:5.2}   {:11.5}   {:9.5}   {:12.3}   {:8.3} %   {:8.3} mm",
            dt * 1e3,
            f[0],
            f[1],
            f[2],
            100.0 * iso,
            travel_mm
        );
        if iso < 0.01 && travel_mm < 0.5 {
            chosen = *dt;
        }
    }
    println!(
        "  the largest step with the ISO values within 1 % and the travel within 0.5 mm: {} ms",
        chosen * 1e3
    );
    let mut timed = scene.clone();
    timed.time_step_s = chosen;
    let mut group = c.benchmark_group("full_truck");
    group.sample_size(20);
    group.bench_function(
        format!(
            "20 s class C road at 60 km/h, 3D truck, dt {} ms",
            chosen * 1e3
        ),
        |b| b.iter(|| black_box(run_scene(&timed, &d, &[ModelKind::Multibody]).unwrap())),
    );
    group.bench_function("build the full truck's model (linearise, preload)", |b| {
        let truck = d.truck(&truckride::vehicle::Variant::default()).unwrap();
        b.iter(|| {
            black_box(
                truckride::multibody::MultibodyModel::from_truck(
                    &truck,
                    truckride::multibody::NonlinearEffects::default(),
                )
                .unwrap(),
            )
        })
    });
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
