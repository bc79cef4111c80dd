//! The harness of the bad-input suites: cases that edit copies of the shipped files in a
//! folder of their own and run the binary there, asserting
//! - refused input: exit code 2, a message that names the file and the place (line,
//!   key, element or option), and no file of the folder added, changed or removed;
//! - implausible input: exit code 0, the warning on standard error (and in the JSON's
//!   `warnings[]` where the command has JSON);
//! - and for every case: no crash (no exit code but 0 and 2, no signal), no temporary
//!   file left, and an end within the case's time (a read that blocks is a failure).
#![allow(dead_code)]

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::Command;

/// What a case expects.
#[derive(Debug, Clone)]
pub enum Expect {
    /// Exit code 2 with every needle in the message.
    Refused(Vec<String>),
    /// Exit code 0 with every needle in a warning.
    Warned(Vec<String>),
    /// Exit code 0, no warning (a control).
    Accepted,
}

/// A change to a file of the case folder.
#[derive(Debug, Clone)]
pub enum Edit {
    /// Replace the `nth` (0-based) occurrence of `from` by `to`.
    Replace {
        file: &'static str,
        from: String,
        to: String,
        nth: usize,
    },
    /// Write a file.
    Write { file: String, bytes: Vec<u8> },
    /// Truncate a file to a fraction of its length.
    Truncate { file: &'static str, fraction: f64 },
    /// A symbolic link `link` to `target` (relative to the folder).
    Symlink {
        link: &'static str,
        target: &'static str,
    },
    /// A hard link.
    HardLink {
        link: &'static str,
        target: &'static str,
    },
    /// A FIFO (named pipe) at a path.
    Fifo { path: String },
    /// No file at a path (removed if the copy has one).
    Remove { path: String },
}

#[derive(Debug, Clone)]
pub struct Case {
    pub category: &'static str,
    pub name: String,
    pub edits: Vec<Edit>,
    pub args: Vec<String>,
    pub expect: Expect,
}

pub fn case(
    category: &'static str,
    name: impl Into<String>,
    edits: Vec<Edit>,
    args: &[&str],
    expect: Expect,
) -> Case {
    Case {
        category,
        name: name.into(),
        edits,
        args: args.iter().map(|s| s.to_string()).collect(),
        expect,
    }
}

pub fn refused(needles: &[&str]) -> Expect {
    Expect::Refused(needles.iter().map(|s| s.to_string()).collect())
}

pub fn warned(needles: &[&str]) -> Expect {
    Expect::Warned(needles.iter().map(|s| s.to_string()).collect())
}

pub fn replace(file: &'static str, from: &str, to: &str) -> Edit {
    Edit::Replace {
        file,
        from: from.to_string(),
        to: to.to_string(),
        nth: 0,
    }
}

pub fn replace_nth(file: &'static str, from: &str, to: &str, nth: usize) -> Edit {
    Edit::Replace {
        file,
        from: from.to_string(),
        to: to.to_string(),
        nth,
    }
}

pub fn write(file: &str, text: &str) -> Edit {
    Edit::Write {
        file: file.to_string(),
        bytes: text.as_bytes().to_vec(),
    }
}

pub fn shipped(rel: &str) -> String {
    std::fs::read_to_string(crate::common::root().join(rel)).unwrap()
}

/// Every file of a folder (relative path to contents; links as their target).
pub fn snapshot(dir: &Path) -> BTreeMap<PathBuf, Vec<u8>> {
    let mut out = BTreeMap::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).unwrap().flatten() {
            let p = e.path();
            let meta = std::fs::symlink_metadata(&p).unwrap();
            if meta.is_dir() {
                stack.push(p);
            } else {
                use std::os::unix::fs::FileTypeExt;
                let t = meta.file_type();
                let bytes = if t.is_fifo() || t.is_char_device() || t.is_socket() {
                    format!("special file {t:?}").into_bytes()
                } else if meta.file_type().is_symlink() {
                    std::fs::read_link(&p)
                        .unwrap()
                        .to_string_lossy()
                        .as_bytes()
                        .to_vec()
                } else {
                    std::fs::read(&p).unwrap()
                };
                out.insert(p.strip_prefix(dir).unwrap().to_path_buf(), bytes);
            }
        }
    }
    out
}

pub fn apply(dir: &Path, e: &Edit) {
    match e {
        Edit::Replace {
            file,
            from,
            to,
            nth,
        } => {
            let p = dir.join(file);
            let text = std::fs::read_to_string(&p).unwrap();
            let at = text
                .match_indices(from.as_str())
                .nth(*nth)
                .unwrap_or_else(|| panic!("'{from}' (#{nth}) not in {file}"))
                .0;
            let mut t = text.clone();
            t.replace_range(at..at + from.len(), to);
            std::fs::write(&p, t).unwrap();
        }
        Edit::Write { file, bytes } => {
            let p = dir.join(file);
            std::fs::create_dir_all(p.parent().unwrap()).unwrap();
            std::fs::write(p, bytes).unwrap();
        }
        Edit::Truncate { file, fraction } => {
            let p = dir.join(file);
            let b = std::fs::read(&p).unwrap();
            std::fs::write(&p, &b[..(b.len() as f64 * fraction) as usize]).unwrap();
        }
        Edit::Symlink { link, target } => {
            std::os::unix::fs::symlink(dir.join(target), dir.join(link)).unwrap()
        }
        Edit::HardLink { link, target } => {
            std::fs::hard_link(dir.join(target), dir.join(link)).unwrap()
        }
        Edit::Remove { path } => match std::fs::remove_file(dir.join(path)) {
            Ok(()) => {}
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => {}
            Err(e) => panic!("removing {path}: {e}"),
        },
        Edit::Fifo { path } => {
            let p = dir.join(path);
            std::fs::create_dir_all(p.parent().unwrap()).unwrap();
            let c = std::ffi::CString::new(p.to_string_lossy().as_bytes()).unwrap();
            assert_eq!(
                unsafe { libc::mkfifo(c.as_ptr(), 0o644) },
                0,
                "mkfifo {}",
                p.display()
            );
        }
    }
}

#[derive(Debug, Default)]
pub struct Counts {
    pub tried: usize,
    pub refused_with_location: usize,
    pub warned: usize,
    pub accepted: usize,
    pub crashed: usize,
    pub partial_files: usize,
    pub failures: Vec<String>,
}

pub fn run_cases(category: &str, all: Vec<Case>) -> Counts {
    let cases: Vec<Case> = all.into_iter().filter(|c| c.category == category).collect();
    let root = crate::common::scratch(&format!("suite-{category}"));
    let mut counts = Counts::default();
    for (i, c) in cases.iter().enumerate() {
        let dir = root.join(format!("{i}"));
        copy_tree(&crate::common::root().join("models"), &dir.join("models"));
        copy_tree(&crate::common::root().join("scenes"), &dir.join("scenes"));
        std::fs::create_dir_all(dir.join("out")).unwrap();
        for e in &c.edits {
            apply(&dir, e);
        }
        let before = snapshot(&dir);
        let Some(out) = run_within(&c.args, &dir, CASE_TIMEOUT) else {
            counts.tried += 1;
            counts.crashed += 1;
            counts.failures.push(format!(
                "[{category}] {}: did not end within {} s (a read that blocks?)\n  args: {:?}",
                c.name,
                CASE_TIMEOUT.as_secs(),
                c.args
            ));
            continue;
        };
        let after = snapshot(&dir);
        let err = String::from_utf8_lossy(&out.stderr).into_owned();
        let stdout = String::from_utf8_lossy(&out.stdout).into_owned();
        counts.tried += 1;
        let code = out.status.code();
        let fail = |counts: &mut Counts, why: String| {
            counts.failures.push(format!(
                "[{category}] {}: {why}\n  args: {:?}\n  stderr: {err}",
                c.name, c.args
            ));
        };
        if !matches!(code, Some(0) | Some(2)) {
            counts.crashed += 1;
            fail(&mut counts, format!("crashed: {:?}", out.status));
            continue;
        }
        if err.contains("panicked") {
            counts.crashed += 1;
            fail(&mut counts, "panicked".into());
            continue;
        }
        let partial = after
            .keys()
            .filter(|p| p.to_string_lossy().contains(".partial"))
            .count();
        counts.partial_files += partial;
        if partial > 0 {
            fail(&mut counts, format!("{partial} partial files left"));
        }
        match &c.expect {
            Expect::Refused(needles) => {
                if code != Some(2) {
                    fail(&mut counts, format!("expected exit 2, got {code:?}"));
                    continue;
                }
                let missing: Vec<&String> = needles
                    .iter()
                    .filter(|n| !err.contains(n.as_str()))
                    .collect();
                if !missing.is_empty() {
                    fail(&mut counts, format!("message lacks {missing:?}"));
                    continue;
                }
                if before != after {
                    let changed: Vec<_> = after
                        .keys()
                        .chain(before.keys())
                        .filter(|k| before.get(*k) != after.get(*k))
                        .collect();
                    fail(&mut counts, format!("files changed: {changed:?}"));
                    continue;
                }
                counts.refused_with_location += 1;
            }
            Expect::Warned(needles) => {
                if code != Some(0) {
                    fail(&mut counts, format!("expected exit 0, got {code:?}"));
                    continue;
                }
                let warnings: String = err
                    .lines()
                    .filter(|l| l.starts_with("warning: "))
                    .collect::<Vec<_>>()
                    .join("\n");
                let missing: Vec<&String> = needles
                    .iter()
                    .filter(|n| !warnings.contains(n.as_str()))
                    .collect();
                if !missing.is_empty() {
                    fail(&mut counts, format!("warnings lack {missing:?}"));
                    continue;
                }
                if c.args.iter().any(|a| a == "--json") {
                    let v: serde_json::Value = serde_json::from_str(&stdout).unwrap_or_default();
                    let in_json = v["warnings"].as_array().is_some_and(|w| {
                        w.iter()
                            .any(|w| w.as_str().is_some_and(|w| w.contains(needles[0].as_str())))
                    });
                    if !in_json {
                        fail(
                            &mut counts,
                            "the warning is not in the JSON's warnings[]".into(),
                        );
                        continue;
                    }
                }
                counts.warned += 1;
            }
            Expect::Accepted => {
                if code != Some(0) || err.contains("warning: ") {
                    fail(&mut counts, format!("expected a clean run, got {code:?}"));
                    continue;
                }
                counts.accepted += 1;
            }
        }
    }
    eprintln!(
        "{category}: tried {}, refused with a location {}, warned {}, accepted {}, crashed {}, partial files {}",
        counts.tried,
        counts.refused_with_location,
        counts.warned,
        counts.accepted,
        counts.crashed,
        counts.partial_files
    );
    let _ = std::fs::remove_dir_all(&root);
    counts
}

/// How long a case may take: a case that blocks (a FIFO read) fails instead of hanging.
pub const CASE_TIMEOUT: std::time::Duration = std::time::Duration::from_secs(120);

/// Runs the binary with `args` in `dir`; `None` (and the process killed) when it does not
/// end within `timeout`.
pub fn run_within(
    args: &[String],
    dir: &Path,
    timeout: std::time::Duration,
) -> Option<std::process::Output> {
    use std::io::Read;
    let mut child = Command::new(env!("CARGO_BIN_EXE_truckride"))
        .args(args)
        .current_dir(dir)
        .stdin(std::process::Stdio::null())
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    let pipe = |r: Option<Box<dyn Read + Send>>| {
        std::thread::spawn(move || {
            let mut v = Vec::new();
            if let Some(mut r) = r {
                let _ = r.read_to_end(&mut v);
            }
            v
        })
    };
    let stdout = pipe(
        child
            .stdout
            .take()
            .map(|s| Box::new(s) as Box<dyn Read + Send>),
    );
    let stderr = pipe(
        child
            .stderr
            .take()
            .map(|s| Box::new(s) as Box<dyn Read + Send>),
    );
    let started = std::time::Instant::now();
    let status = loop {
        if let Some(status) = child.try_wait().unwrap() {
            break status;
        }
        if started.elapsed() > timeout {
            let _ = child.kill();
            let _ = child.wait();
            return None;
        }
        std::thread::sleep(std::time::Duration::from_millis(5));
    };
    Some(std::process::Output {
        status,
        stdout: stdout.join().unwrap(),
        stderr: stderr.join().unwrap(),
    })
}

pub use crate::common::copy_tree;

/// Runs a category's cases and fails with every case that did not behave.
pub fn check(category: &str, all: Vec<Case>) -> Counts {
    let counts = run_cases(category, all);
    assert!(counts.tried > 0);
    assert!(
        counts.failures.is_empty(),
        "{} of {} cases failed:\n{}",
        counts.failures.len(),
        counts.tried,
        counts.failures.join("\n")
    );
    counts
}
