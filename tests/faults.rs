//! Faults: a run interrupted by SIGINT or SIGTERM leaves no output and no temporary file;
//! one killed outright (SIGKILL) leaves a temporary that the next run removes; a full disk
//! is reported as such, with nothing left behind; standard output closed early or full.

mod common;

use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

fn truckride(dir: &Path) -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_truckride"));
    c.current_dir(dir);
    c
}

fn setup(name: &str) -> PathBuf {
    let dir = common::scratch(name);
    std::fs::create_dir_all(dir.join("models")).unwrap();
    common::copy_models(&dir.join("models"));
    std::fs::create_dir_all(dir.join("out")).unwrap();
    dir
}

fn files(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .map(|d| {
            d.flatten()
                .map(|e| e.file_name().to_string_lossy().into_owned())
                .collect()
        })
        .unwrap_or_default();
    v.sort();
    v
}

/// Waits until a temporary output file shows in `dir` (the run has staged its outputs).
fn wait_for_temporary(child: &mut Child, dir: &Path) {
    let t0 = Instant::now();
    while t0.elapsed() < Duration::from_secs(60) {
        if files(dir).iter().any(|f| f.ends_with(".partial")) {
            return;
        }
        if let Some(status) = child.try_wait().unwrap() {
            panic!("the run ended ({status}) before staging its outputs");
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    panic!("no temporary output appeared in {}", dir.display());
}

fn signal(child: &Child, sig: &str) {
    let number = match sig {
        "INT" => libc::SIGINT,
        "TERM" => libc::SIGTERM,
        "KILL" => libc::SIGKILL,
        other => panic!("signal {other}"),
    };
    // SAFETY: kill(2) on the pid of a child this test started and has not yet waited for.
    let r = unsafe { libc::kill(child.id() as libc::pid_t, number) };
    assert_eq!(r, 0, "kill -{sig}");
}

fn staged_run(dir: &Path) -> Child {
    truckride(dir)
        .args([
            "run",
            "--model",
            "linear",
            "--csv",
            "out/run.csv",
            "--rrd",
            "out/run.rrd",
        ])
        .env(truckride::output::PAUSE_BEFORE_COMMIT_ENV, "30")
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap()
}

/// SIGINT and SIGTERM while the outputs are staged: the process exits as killed by the
/// signal would (130, 143) and leaves neither the outputs nor their temporaries.
#[test]
fn sigint_and_sigterm_leave_no_output_and_no_temporary() {
    for (sig, code) in [("INT", 130), ("TERM", 143)] {
        let dir = setup(&format!("signal-{sig}"));
        let mut child = staged_run(&dir);
        wait_for_temporary(&mut child, &dir.join("out"));
        signal(&child, sig);
        let status = child.wait().unwrap();
        assert_eq!(status.code(), Some(code), "SIG{sig}: {status}");
        assert_eq!(files(&dir.join("out")), Vec::<String>::new(), "SIG{sig}");
    }
}

/// SIGKILL cannot be caught: the temporaries stay, hidden and named as such, and the next
/// run that writes the same outputs removes them.
#[test]
fn a_killed_runs_temporaries_are_removed_by_the_next_run() {
    let dir = setup("sigkill");
    let mut child = staged_run(&dir);
    wait_for_temporary(&mut child, &dir.join("out"));
    signal(&child, "KILL");
    child.wait().unwrap();
    let left = files(&dir.join("out"));
    assert!(
        !left.is_empty()
            && left
                .iter()
                .all(|f| f.starts_with('.') && f.ends_with(".partial")),
        "{left:?}"
    );
    let status = truckride(&dir)
        .args([
            "run",
            "--model",
            "linear",
            "--csv",
            "out/run.csv",
            "--rrd",
            "out/run.rrd",
        ])
        .stdout(Stdio::null())
        .status()
        .unwrap();
    assert!(status.success());
    assert_eq!(files(&dir.join("out")), vec!["run.csv", "run.rrd"]);
}

/// A full disk: a small tmpfs takes the recording; the run fails with "disk is full",
/// exit code 2, and nothing is left on the tmpfs. Skipped, with the reason, where no
/// tmpfs can be mounted (not root, or no mount permission).
#[test]
fn a_full_disk_is_reported_and_leaves_nothing() {
    let dir = setup("disk-full");
    let small = dir.join("small");
    std::fs::create_dir_all(&small).unwrap();
    let mounted = Command::new("mount")
        .args(["-t", "tmpfs", "-o", "size=256k", "tmpfs"])
        .arg(&small)
        .stderr(Stdio::null())
        .status()
        .map(|s| s.success())
        .unwrap_or(false);
    if !mounted {
        eprintln!(
            "SKIPPED a_full_disk_is_reported_and_leaves_nothing: cannot mount a tmpfs here (needs root)"
        );
        return;
    }
    let out = truckride(&dir)
        .args(["run", "--rrd", "small/run.rrd", "--csv", "small/run.csv"])
        .output()
        .unwrap();
    let left = files(&small);
    let _ = Command::new("umount").arg(&small).status();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(err.contains("disk is full"), "{err}");
    assert!(err.contains("small/run."), "{err}");
    assert_eq!(left, Vec::<String>::new());
}

/// Standard output that is full (`> /dev/full`) is an error with exit code 2; one that is
/// closed early (`| head`) ends the program quietly, by SIGPIPE as Unix tools end. Either
/// way no output file is written: standard output is committed with them.
#[test]
fn full_and_closed_standard_output() {
    let dir = setup("stdout");
    let full = std::fs::OpenOptions::new()
        .write(true)
        .open("/dev/full")
        .unwrap();
    let out = truckride(&dir)
        .args(["modes", "--json"])
        .stdout(full)
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(err.contains("standard output"), "{err}");

    let mut child = truckride(&dir)
        .args(["frf", "--points", "200000", "--csv", "out/frf.csv"])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    drop(child.stdout.take());
    let out = child.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.is_empty(), "a closed pipe is no error message: {err}");
    use std::os::unix::process::ExitStatusExt;
    assert_eq!(out.status.signal(), Some(13), "{:?}", out.status);
    // Standard output is committed with the files: a run whose output could not be
    // printed leaves none of them.
    assert!(!dir.join("out/frf.csv").exists());
    assert_no_partial(&dir);

    // A full disk behind standard output after everything was staged: no file either.
    std::fs::create_dir_all(dir.join("scenes")).unwrap();
    std::fs::copy(
        common::scene_path("bump-small-symmetric.toml"),
        dir.join("scenes/bump-10kmh.toml"),
    )
    .unwrap();
    let full = std::fs::OpenOptions::new()
        .write(true)
        .open("/dev/full")
        .unwrap();
    let out = truckride(&dir)
        .args(["run", "--csv", "out/run.csv", "--rrd", "out/run.rrd"])
        .stdout(full)
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(
        err.contains("standard output") && err.contains("no output file"),
        "{err}"
    );
    for f in ["out/run.csv", "out/run.rrd"] {
        assert!(!dir.join(f).exists(), "{f}");
    }
    // And one output that fails (a device that is full) keeps the others out too.
    let out = truckride(&dir)
        .args([
            "run",
            "--csv",
            "out/run.csv",
            "--rrd",
            "out/run.rrd",
            "--drive-out",
            "/dev/full",
        ])
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(err.contains("/dev/full"), "{err}");
    for f in ["out/run.csv", "out/run.rrd"] {
        assert!(!dir.join(f).exists(), "{f}");
    }
    assert_no_partial(&dir);
}

/// No temporary output file is left in `dir` (recursively).
fn assert_no_partial(dir: &std::path::Path) {
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).unwrap().flatten() {
            let p = e.path();
            if p.is_dir() {
                stack.push(p);
            } else {
                assert!(
                    !p.to_string_lossy().contains(".partial"),
                    "{} left behind",
                    p.display()
                );
            }
        }
    }
}

/// Runs that write into the same missing folder at once all succeed (the folder is made
/// by whichever comes first; none fails with "File exists").
#[test]
fn parallel_runs_into_one_new_folder_all_succeed() {
    let dir = common::scratch("parallel-folder");
    std::fs::create_dir_all(dir.join("models")).unwrap();
    common::copy_models(&dir.join("models"));
    for round in 0..20 {
        let children: Vec<_> = (0..6)
            .map(|i| {
                std::process::Command::new(env!("CARGO_BIN_EXE_truckride"))
                    .args(["frf", "--points", "20", "--csv"])
                    .arg(format!("new-{round}/deeper/frf-{i}.csv"))
                    .current_dir(&dir)
                    .stdout(std::process::Stdio::null())
                    .stderr(std::process::Stdio::piped())
                    .spawn()
                    .unwrap()
            })
            .collect();
        for c in children {
            let out = c.wait_with_output().unwrap();
            assert!(
                out.status.success(),
                "{}",
                String::from_utf8_lossy(&out.stderr)
            );
        }
    }
}

/// A FIFO with no writer and a device that never ends, as every kind of input: refused at
/// once as not a regular file, nothing read (a read of the FIFO would block for ever, one of
/// /dev/zero would never end), no file written.
#[test]
fn fifos_and_devices_as_inputs_are_refused_without_reading() {
    let dir = setup("fifos");
    std::fs::create_dir_all(dir.join("scenes")).unwrap();
    let fifo = dir.join("scenes/fifo");
    let c = std::ffi::CString::new(fifo.to_string_lossy().as_bytes()).unwrap();
    assert_eq!(unsafe { libc::mkfifo(c.as_ptr(), 0o644) }, 0);
    for (name, input) in [("fifo", "fifo"), ("zero", "/dev/zero")] {
        let scene = dir.join(format!("scenes/replay-{name}.toml"));
        std::fs::write(
            &scene,
            format!(
                "duration_s = 2.0\ntime_step_s = 0.002\noutput_rate_hz = 500.0\n[[excitation]]\ntype = \"replay\"\nfile = \"{input}\"\n"
            ),
        )
        .unwrap();
        let input_path = if name == "fifo" { "scenes/fifo" } else { input };
        let scene_arg = format!("scenes/replay-{name}.toml");
        for args in [
            vec!["run", scene_arg.as_str(), "--rrd", "out/r.rrd"],
            vec!["merge", input_path],
            vec!["comfort", input_path, "--rate", "500"],
            vec!["modes", "--truck", input_path],
            vec!["run", input_path],
        ] {
            let started = std::time::Instant::now();
            let mut child = truckride(&dir)
                .args(&args)
                .stdout(Stdio::null())
                .stderr(Stdio::piped())
                .spawn()
                .unwrap();
            let status = loop {
                if let Some(s) = child.try_wait().unwrap() {
                    break s;
                }
                if started.elapsed() > std::time::Duration::from_secs(10) {
                    let _ = child.kill();
                    panic!("{args:?}: still reading after 10 s");
                }
                std::thread::sleep(std::time::Duration::from_millis(10));
            };
            let mut err = String::new();
            std::io::Read::read_to_string(&mut child.stderr.take().unwrap(), &mut err).unwrap();
            assert_eq!(status.code(), Some(2), "{args:?}: {err}");
            assert!(err.contains("not a regular file"), "{args:?}: {err}");
        }
    }
    assert_eq!(files(&dir.join("out")), Vec::<String>::new());
}
