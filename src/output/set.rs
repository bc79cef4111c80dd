//! The outputs of one command: declared and checked before any work, staged as temporary
//! files, committed together.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::sync::atomic::{AtomicU64, Ordering};

use super::OutputError;
use super::files::{FileId, FileKind, file_id, kind, parent, resolve};

/// Temporary files of this process not yet renamed into place: what a signal removes.
static LIVE: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());
/// Numbers the temporary files of this process.
static SEQUENCE: AtomicU64 = AtomicU64::new(0);

fn live() -> std::sync::MutexGuard<'static, Vec<PathBuf>> {
    LIVE.lock().unwrap_or_else(|e| e.into_inner())
}

/// Removes every temporary file this process has not yet renamed into place.
pub fn remove_live_temporaries() {
    for p in live().drain(..) {
        let _ = std::fs::remove_file(p);
    }
}

/// On SIGINT, SIGTERM or SIGHUP, removes the temporary files and exits with `128 + signal`
/// (130 for SIGINT, 143 for SIGTERM), as a shell reports a process killed by it. For
/// binaries; a library user keeps the signals to itself.
pub fn install_signal_cleanup() -> std::io::Result<()> {
    use signal_hook::consts::{SIGHUP, SIGINT, SIGTERM};
    let mut signals = signal_hook::iterator::Signals::new([SIGINT, SIGTERM, SIGHUP])?;
    std::thread::Builder::new()
        .name("signal-cleanup".into())
        .spawn(move || {
            if let Some(sig) = signals.forever().next() {
                // Hold the registry while exiting: no temporary can be made after the
                // clean-up (they are created under this lock).
                let mut files = live();
                for p in files.drain(..) {
                    let _ = std::fs::remove_file(p);
                }
                crate::cleanup::remove_folders();
                // At once, without the exit handlers: a foreign library's (an FMU's
                // Python) may not be finalised from this thread while another runs in it
                // (glibc aborts); nothing of this process is left to flush.
                // SAFETY: ends the process; the clean-up above is all it must do.
                unsafe { libc::_exit(128 + sig) };
            }
        })?;
    Ok(())
}

/// Environment variable for fault tests: seconds to hold staged outputs before committing.
pub const PAUSE_BEFORE_COMMIT_ENV: &str = "TRUCKRIDE_PAUSE_BEFORE_COMMIT_S";

const TEMP_TAG: &str = ".truckride-";
const TEMP_SUFFIX: &str = ".partial";

/// `.NAME.truckride-PID-N.partial` beside `target`.
fn temp_path(target: &Path) -> PathBuf {
    let name = target
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "output".into());
    let n = SEQUENCE.fetch_add(1, Ordering::Relaxed);
    parent(target).join(format!(
        ".{name}{TEMP_TAG}{}-{n}{TEMP_SUFFIX}",
        std::process::id()
    ))
}

/// Removes the temporary files for `target` that a process killed outright (`kill -9`)
/// left beside it: those whose process no longer runs.
fn remove_stale_temporaries(target: &Path) {
    let Some(name) = target.file_name().map(|n| n.to_string_lossy().into_owned()) else {
        return;
    };
    // Without /proc there is no telling whether a process runs: leave them.
    if !Path::new("/proc/self").exists() {
        return;
    }
    let prefix = format!(".{name}{TEMP_TAG}");
    let Ok(entries) = std::fs::read_dir(parent(target)) else {
        return;
    };
    for e in entries.flatten() {
        let file = e.file_name().to_string_lossy().into_owned();
        let Some(rest) = file
            .strip_prefix(&prefix)
            .and_then(|r| r.strip_suffix(TEMP_SUFFIX))
        else {
            continue;
        };
        let Some(pid) = rest.split('-').next().and_then(|p| p.parse::<u32>().ok()) else {
            continue;
        };
        if pid != std::process::id() && !Path::new("/proc").join(pid.to_string()).exists() {
            let _ = std::fs::remove_file(e.path());
        }
    }
}

#[derive(Debug)]
struct Input {
    resolved: PathBuf,
    id: Option<FileId>,
    what: String,
}

#[derive(Debug)]
struct Target {
    given: PathBuf,
    resolved: PathBuf,
    id: Option<FileId>,
    what: String,
    kind: FileKind,
    folder: bool,
}

#[derive(Debug)]
enum Staged {
    /// A finished temporary file to rename over `target`.
    File { temp: PathBuf, target: PathBuf },
    /// Bytes to write in place into a device or FIFO.
    Stream { target: PathBuf, bytes: Vec<u8> },
}

/// The outputs of one command (see the module documentation).
#[derive(Debug, Default)]
pub struct OutputSet {
    inputs: Vec<Input>,
    targets: Vec<Target>,
    staged: Vec<Staged>,
    created_dirs: Vec<PathBuf>,
    /// What the command prints, written with the outputs (see [`OutputSet::commit`]).
    stdout: Option<Vec<u8>>,
}

impl OutputSet {
    /// An empty set.
    pub fn new() -> Self {
        Self::default()
    }

    /// Registers a file the command reads: no output may replace it. `what` names it in
    /// messages (`the scene`, `the URDF`).
    pub fn input(&mut self, path: &Path, what: impl Into<String>) {
        if let Ok(resolved) = resolve(path) {
            self.inputs.push(Input {
                id: file_id(&resolved),
                resolved,
                what: what.into(),
            });
        }
    }

    /// Registers several inputs.
    pub fn inputs<'a>(&mut self, files: impl IntoIterator<Item = (&'a Path, String)>) {
        for (p, what) in files {
            self.input(p, what);
        }
    }

    fn refused(what: &str, path: &Path, problem: String) -> OutputError {
        OutputError::Refused {
            what: what.to_string(),
            path: path.to_path_buf(),
            problem,
        }
    }

    fn check(&self, path: &Path, what: &str) -> Result<Target, OutputError> {
        let resolved = resolve(path).map_err(|e| OutputError::io(path, e))?;
        let kind = kind(&resolved).map_err(|e| OutputError::io(path, e))?;
        if let FileKind::Other(problem) = kind {
            return Err(Self::refused(what, path, problem.to_string()));
        }
        let id = file_id(&resolved);
        let same = |r: &Path, i: Option<FileId>| r == resolved || (id.is_some() && i == id);
        if let Some(input) = self.inputs.iter().find(|i| same(&i.resolved, i.id)) {
            return Err(Self::refused(
                what,
                path,
                format!(
                    "it is {} that this run reads ({}); writing it would destroy it: choose another path",
                    input.what,
                    input.resolved.display()
                ),
            ));
        }
        if let Some(other) = self
            .targets
            .iter()
            .find(|t| !t.folder && same(&t.resolved, t.id))
        {
            return Err(Self::refused(
                what,
                path,
                format!(
                    "it is also {} ({}): two outputs of one run cannot share a file",
                    other.what,
                    other.given.display()
                ),
            ));
        }
        if kind != FileKind::Stream {
            probe_folder(&resolved).map_err(|problem| Self::refused(what, path, problem))?;
        }
        Ok(Target {
            given: path.to_path_buf(),
            resolved,
            id,
            what: what.to_string(),
            kind,
            folder: false,
        })
    }

    /// Declares an output file before any work: refused when it is an input, another
    /// output, not a file that may be replaced, or in a folder that cannot take it.
    /// Nothing is created.
    pub fn declare(&mut self, path: &Path, what: impl Into<String>) -> Result<(), OutputError> {
        let what = what.into();
        let t = self.check(path, &what)?;
        self.targets.push(t);
        Ok(())
    }

    /// Declares a folder that files will be staged into (charts): it must be a folder, or
    /// a path where one can be made. Nothing is created.
    pub fn declare_folder(
        &mut self,
        dir: &Path,
        what: impl Into<String>,
    ) -> Result<(), OutputError> {
        let what = what.into();
        let resolved = resolve(dir).map_err(|e| OutputError::io(dir, e))?;
        match kind(&resolved).map_err(|e| OutputError::io(dir, e))? {
            FileKind::New => {}
            FileKind::Other(_) if resolved.is_dir() => {}
            _ => {
                return Err(Self::refused(
                    &what,
                    dir,
                    "it is a file, not a folder".into(),
                ));
            }
        }
        probe_folder(&resolved.join("probe")).map_err(|p| Self::refused(&what, dir, p))?;
        self.targets.push(Target {
            given: dir.to_path_buf(),
            resolved,
            id: None,
            what,
            kind: FileKind::New,
            folder: true,
        });
        Ok(())
    }

    /// Writes `bytes` for the declared output `path` (or a new file inside a declared
    /// folder) to a temporary file beside it; nothing reaches `path` before
    /// [`OutputSet::commit`].
    pub fn stage(&mut self, path: &Path, bytes: &[u8]) -> Result<(), OutputError> {
        let found = self.targets.iter().position(|t| {
            !t.folder && (t.given == path || resolve(path).ok().as_ref() == Some(&t.resolved))
        });
        let index = match found {
            Some(i) => i,
            None => {
                let resolved = resolve(path).map_err(|e| OutputError::io(path, e))?;
                let folder = self
                    .targets
                    .iter()
                    .find(|t| t.folder && resolved.starts_with(&t.resolved))
                    .map(|t| t.what.clone())
                    .ok_or_else(|| {
                        Self::refused(
                            "output",
                            path,
                            "was not declared before the run (a bug: please report it)".into(),
                        )
                    })?;
                let t = self.check(path, &folder)?;
                self.targets.push(t);
                self.targets.len() - 1
            }
        };
        let (target, kind) = (
            self.targets[index].resolved.clone(),
            self.targets[index].kind,
        );
        if kind == FileKind::Stream {
            self.staged.push(Staged::Stream {
                target,
                bytes: bytes.to_vec(),
            });
            return Ok(());
        }
        let dir = parent(&target).to_path_buf();
        self.create_dirs(&dir)
            .map_err(|e| OutputError::io(path, e))?;
        remove_stale_temporaries(&target);
        let temp = temp_path(&target);
        // Created while the registry is held, so that a signal's clean-up sees it.
        let created = {
            let mut files = live();
            files.push(temp.clone());
            std::fs::OpenOptions::new()
                .write(true)
                .create_new(true)
                .open(&temp)
        };
        let written = created.and_then(|mut f| {
            f.write_all(bytes)?;
            f.sync_all()
        });
        if let Err(e) = written {
            forget(&temp);
            let _ = std::fs::remove_file(&temp);
            return Err(OutputError::io(path, e));
        }
        self.staged.push(Staged::File { temp, target });
        Ok(())
    }

    /// Creates `dir` and its missing parents, remembering which it made (to remove them
    /// again if the set is dropped without committing).
    fn create_dirs(&mut self, dir: &Path) -> std::io::Result<()> {
        let mut missing = Vec::new();
        let mut at = dir;
        while !at.exists() {
            missing.push(at.to_path_buf());
            match at.parent() {
                Some(p) if !p.as_os_str().is_empty() => at = p,
                _ => break,
            }
        }
        for d in missing.into_iter().rev() {
            match std::fs::create_dir(&d) {
                Ok(()) => self.created_dirs.push(d),
                // Another process (a parallel run into the same folder) made it first:
                // it is theirs, not ours to remove.
                Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists && d.is_dir() => {}
                Err(e) => return Err(e),
            }
        }
        Ok(())
    }

    /// Stages what the command prints on standard output: it is written by
    /// [`OutputSet::commit`], with the files, so that a standard output that cannot take
    /// it (a full disk behind `> FILE`) leaves no output file either.
    pub fn stage_stdout(&mut self, bytes: impl Into<Vec<u8>>) {
        self.stdout
            .get_or_insert_with(Vec::new)
            .extend_from_slice(&bytes.into());
    }

    /// Commits the outputs: first what cannot be taken back (devices and FIFOs, then
    /// standard output), then every staged file renamed into place. Any failure before the
    /// renames leaves no file (the temporaries are removed when the set is dropped).
    /// Returns the final paths.
    pub fn commit(mut self) -> Result<Vec<PathBuf>, OutputError> {
        // For fault tests: hold the staged files this many seconds before committing, so
        // that a test can signal the process while its temporaries exist.
        if let Some(s) = std::env::var_os(PAUSE_BEFORE_COMMIT_ENV)
            .and_then(|v| v.to_str().and_then(|v| v.parse::<f64>().ok()))
            .filter(|s| s.is_finite() && *s > 0.0)
        {
            std::thread::sleep(std::time::Duration::from_secs_f64(s.min(60.0)));
        }
        let mut done = Vec::new();
        let (streams, files): (Vec<Staged>, Vec<Staged>) = std::mem::take(&mut self.staged)
            .into_iter()
            .partition(|s| matches!(s, Staged::Stream { .. }));
        // Files stay staged (and are removed on failure) until the streams are written.
        self.staged = files;
        for s in streams {
            if let Staged::Stream { target, bytes } = s {
                let mut f = std::fs::OpenOptions::new()
                    .write(true)
                    .open(&target)
                    .map_err(|e| OutputError::io(&target, e))?;
                f.write_all(&bytes)
                    .and_then(|()| f.flush())
                    .map_err(|e| OutputError::io(&target, e))?;
                done.push(target);
            }
        }
        if let Some(bytes) = self.stdout.take() {
            crate::console::write_stdout(&bytes).map_err(OutputError::Stdout)?;
        }
        for s in std::mem::take(&mut self.staged) {
            if let Staged::File { temp, target } = s {
                let renamed = std::fs::rename(&temp, &target);
                forget(&temp);
                if let Err(e) = renamed {
                    let _ = std::fs::remove_file(&temp);
                    return Err(OutputError::io(&target, e));
                }
                done.push(target);
            }
        }
        self.created_dirs.clear();
        Ok(done)
    }
}

impl Drop for OutputSet {
    fn drop(&mut self) {
        for s in self.staged.drain(..) {
            if let Staged::File { temp, .. } = s {
                forget(&temp);
                let _ = std::fs::remove_file(&temp);
            }
        }
        for d in self.created_dirs.drain(..).rev() {
            let _ = std::fs::remove_dir(d);
        }
    }
}

fn forget(temp: &Path) {
    live().retain(|p| p != temp);
}

/// Checks that a file can be created beside `target`: the nearest folder above it that
/// exists must be a folder that takes a new file. Leaves nothing behind.
fn probe_folder(target: &Path) -> Result<(), String> {
    let mut existing = parent(target);
    while !existing.exists() {
        existing = parent(existing);
        if existing == Path::new(".") || existing == Path::new("/") {
            break;
        }
    }
    if !existing.is_dir() {
        return Err(format!("{} is a file, not a folder", existing.display()));
    }
    let probe = existing.join(format!(
        ".truckride-probe{TEMP_TAG}{}-{}{TEMP_SUFFIX}",
        std::process::id(),
        SEQUENCE.fetch_add(1, Ordering::Relaxed)
    ));
    std::fs::OpenOptions::new()
        .write(true)
        .create_new(true)
        .open(&probe)
        .map_err(|e| format!("cannot create a file in {}: {e}", existing.display()))?;
    let _ = std::fs::remove_file(&probe);
    Ok(())
}
