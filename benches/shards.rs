//! Sharding overhead on this machine: a 3D study of 96 designs (Sobol, the thesis bump)
//! run whole, then as four shard processes at once (as four one-CPU array tasks would
//! share two cores) and merged. Target (the studies-at-scale issue): the four shards and
//! the merge within 10 % of the unsharded study's time. Also the cost of one 3D design
//! on a 600 s ISO 8608 road, for the README's estimate of a cluster study.

use std::process::{Command, Stdio};
use std::time::Instant;

const STUDY: [&str; 10] = [
    "sweep",
    "--model",
    "multibody",
    "--param",
    "cabin_mount_front.k,cabin_mount_rear.k=30000:120000",
    "--param",
    "cabin_mount_front.c,cabin_mount_rear.c=800:3000",
    "--design",
    "sobol",
    "--samples",
];

fn truckride(args: &[&str], threads: Option<usize>) -> std::process::Child {
    let mut c = Command::new(env!("CARGO_BIN_EXE_truckride"));
    c.args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .stdout(Stdio::null())
        .stderr(Stdio::inherit());
    if let Some(t) = threads {
        c.env("RAYON_NUM_THREADS", t.to_string());
    }
    c.spawn().expect("truckride runs")
}

fn wait(mut c: std::process::Child) {
    assert!(c.wait().unwrap().success());
}

fn main() {
    let dir = std::env::temp_dir().join(format!("truckride-bench-shards-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let mut study: Vec<&str> = STUDY.to_vec();
    study.push("96");
    println!(
        "cores: {}",
        std::thread::available_parallelism().map_or(1, |n| n.get())
    );
    // Warm the file cache.
    let mut warm: Vec<&str> = STUDY.to_vec();
    warm.push("4");
    wait(truckride(&warm, None));

    let mut whole = Vec::new();
    let mut sharded = Vec::new();
    for _ in 0..3 {
        let t = Instant::now();
        wait(truckride(&[&study[..], &["--json"]].concat(), None));
        whole.push(t.elapsed().as_secs_f64());

        let t = Instant::now();
        let parts: Vec<String> = (0..4)
            .map(|i| dir.join(format!("part-{i}.json")).display().to_string())
            .collect();
        for p in &parts {
            let _ = std::fs::remove_file(p);
        }
        let shards: Vec<_> = (0..4)
            .map(|i| {
                let shard = format!("{i}/4");
                truckride(
                    &[&study[..], &["--shard", &shard, "--part-out", &parts[i]]].concat(),
                    Some(1),
                )
            })
            .collect();
        shards.into_iter().for_each(wait);
        let merge: Vec<&str> = std::iter::once("merge")
            .chain(parts.iter().map(String::as_str))
            .chain(["--json"])
            .collect();
        wait(truckride(&merge, None));
        sharded.push(t.elapsed().as_secs_f64());
    }
    let best = |v: &[f64]| v.iter().copied().fold(f64::INFINITY, f64::min);
    let (w, s) = (best(&whole), best(&sharded));
    println!(
        "3D study, 96 designs on the thesis bump: unsharded {w:.2} s, 4 shards + merge {s:.2} s ({:+.1} %)",
        (s / w - 1.0) * 100.0
    );

    // One 3D design on a 600 s ISO 8608 road, on one core.
    let t = Instant::now();
    wait(truckride(
        &[
            "sweep",
            "--model",
            "multibody",
            "--road",
            "iso8608",
            "--duration-s",
            "600",
            "--param",
            "seat.k=60000:60000:1",
        ],
        Some(1),
    ));
    let one = t.elapsed().as_secs_f64() / 2.0;
    println!(
        "one 3D design on a 600 s ISO 8608 road: {one:.1} s on one core (the run and the base design, halved)"
    );
    println!(
        "10^5 such designs on 1000 cores: {:.1} min of computing ({:.0} core-hours)",
        1e5 * one / 1000.0 / 60.0,
        1e5 * one / 3600.0
    );
    let _ = std::fs::remove_dir_all(&dir);
}
