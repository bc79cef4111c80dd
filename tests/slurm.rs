//! A sharded 3D sweep on a real Slurm: `truckride slurm sweep` writes the job array and
//! the merge job, `submit.sh` submits them (the merge `--dependency=afterok` on the
//! array), and the merged result is byte for byte the unsharded study's `--json`.
//!
//! Needs a running Slurm (`.ci/slurm-one-node start` makes a one-node cluster on this
//! machine). Without one the test says it is skipped and why; with
//! `TRUCKRIDE_REQUIRE_SLURM=1` (set by `.ci/run` once the cluster is up) a missing
//! Slurm is a failure.

mod common;

use std::process::Command;
use std::time::{Duration, Instant};

fn slurm_ready() -> Result<(), String> {
    let out = Command::new("sinfo")
        .args(["-h", "-o", "%t"])
        .output()
        .map_err(|e| format!("sinfo cannot run ({e}): Slurm is not installed"))?;
    let states = String::from_utf8_lossy(&out.stdout);
    if !out.status.success() {
        return Err(format!(
            "sinfo failed: {}",
            String::from_utf8_lossy(&out.stderr).trim()
        ));
    }
    if !states
        .split_whitespace()
        .any(|s| matches!(s.trim_end_matches('*'), "idle" | "mix" | "alloc"))
    {
        return Err(format!("no node is up (states: {})", states.trim()));
    }
    Ok(())
}

fn truckride(args: &[&str]) -> (i32, String, String) {
    common::truckride_in(&common::root(), args)
}

#[test]
fn a_4_shard_3d_sweep_on_slurm_merges_into_exactly_the_unsharded_study() {
    if let Err(why) = slurm_ready() {
        if std::env::var_os("TRUCKRIDE_REQUIRE_SLURM").is_some() {
            panic!("TRUCKRIDE_REQUIRE_SLURM is set but Slurm is not usable: {why}");
        }
        eprintln!("SKIPPED a_4_shard_3d_sweep_on_slurm: {why}");
        return;
    }
    let dir = common::scratch("slurm");
    let out = dir.join("study").display().to_string();
    let study = [
        "--model",
        "multibody",
        "--param",
        "seat.k=40000:80000:3",
        "--param",
        "cabin_mount_front.c,cabin_mount_rear.c=800:3000:3",
        "--objective",
        "seat.a_v_m_s2",
        "--constraint",
        "cabin_mount_rear.max_travel_m<=0.04",
    ];
    let (code, _, err) = truckride(
        &[
            &["slurm", "sweep"][..],
            &study,
            &["--shards", "4", "--out", &out],
        ]
        .concat(),
    );
    assert_eq!(code, 0, "{err}");
    let array = std::fs::read_to_string(dir.join("study/array.sbatch")).unwrap();
    assert!(array.contains("#SBATCH --array=0-3"), "{array}");
    let submit = std::fs::read_to_string(dir.join("study/submit.sh")).unwrap();
    assert!(submit.contains("--dependency=afterok:"), "{submit}");

    let started = Instant::now();
    let s = Command::new(dir.join("study/submit.sh")).output().unwrap();
    assert!(
        s.status.success(),
        "submit.sh: {}",
        String::from_utf8_lossy(&s.stderr)
    );
    let result = dir.join("study/result.json");
    while !result.exists() {
        if started.elapsed() > Duration::from_secs(600) {
            let logs: String = std::fs::read_dir(dir.join("study/logs"))
                .map(|d| {
                    d.filter_map(Result::ok)
                        .map(|e| {
                            format!(
                                "{}:\n{}\n",
                                e.path().display(),
                                std::fs::read_to_string(e.path()).unwrap_or_default()
                            )
                        })
                        .collect()
                })
                .unwrap_or_default();
            panic!("no result after 600 s; the jobs' logs:\n{logs}");
        }
        std::thread::sleep(Duration::from_millis(500));
    }
    eprintln!(
        "Slurm: 4 shards and the merge done in {:.1} s",
        started.elapsed().as_secs_f64()
    );
    let merged = std::fs::read_to_string(&result).unwrap();
    let (code, whole, err) = truckride(&[&["sweep"][..], &study, &["--json"]].concat());
    assert_eq!(code, 0, "{err}");
    assert!(
        merged == whole,
        "the merged result differs from the unsharded study"
    );
    for i in 0..4 {
        assert!(dir.join(format!("study/part-{i}-of-4.json")).exists());
    }
}
