//! Speed of the ISO 2631-1 evaluation: one hour of three-axis data at 1 kHz (3.6 million
//! samples per axis), target <= 0.3 s, in one streaming pass with constant memory.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use truckride::comfort::{AxisMeter, Weighting};

fn bench(c: &mut Criterion) {
    let fs = 1000.0;
    let n = 3_600_000;
    let axes: Vec<Vec<f64>> = (0..3)
        .map(|k| {
            (0..n)
                .map(|i| {
                    let t = i as f64 / fs;
                    (6.0 * t + k as f64).sin() + 0.3 * (71.0 * t).sin() + 0.1 * (1.3 * t).cos()
                })
                .collect()
        })
        .collect();
    let weightings = [Weighting::Wd, Weighting::Wd, Weighting::Wk];
    let mut group = c.benchmark_group("comfort");
    group.sample_size(10);
    group.bench_function(
        "one hour, three axes at 1 kHz (a_w, VDV, MTVV, crest)",
        |b| {
            b.iter(|| {
                let results: Vec<_> = axes
                    .iter()
                    .zip(weightings)
                    .map(|(x, w)| {
                        let mut m = AxisMeter::new(w, fs).unwrap();
                        m.push_slice(black_box(x));
                        m.result()
                    })
                    .collect();
                black_box(results)
            })
        },
    );
    group.finish();
    let m = AxisMeter::new(Weighting::Wk, fs).unwrap();
    eprintln!(
        "meter state: {} bytes inline + {} bytes of running-r.m.s. window, for any record length",
        std::mem::size_of_val(&m),
        (fs as usize) * 8
    );
}

criterion_group!(benches, bench);
criterion_main!(benches);
