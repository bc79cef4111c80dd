//! truckride as an FMI master: an FMU opened (unpacked, its model description read, its
//! library loaded) once per file and shared, and its co-simulation instances stepped by
//! the elements that use it (`crate::elements::FmuLaw`). FMI 2.0 and 3.0 co-simulation
//! FMUs for Linux x86-64. The other direction, the truck as an FMU, is `crate::cosim`.

mod abi;
pub mod description;
mod instance;
mod python_host;
mod raw;
mod worker;

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex, Weak};

pub use description::{Causality, FmiVersion, ModelDescription, RealVariable};
pub use instance::{DEFAULT_TIMEOUT_S, FmuState, Instance};
pub use worker::any_given_up;

/// What went wrong with an FMU, naming it.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum FmiError {
    /// The file cannot be read or is not an FMU archive.
    #[error("FMU {fmu}: {problem}")]
    Archive {
        /// The FMU's file.
        fmu: String,
        /// What is wrong.
        problem: String,
    },
    /// Its model description is wrong or of a kind truckride does not import.
    #[error("FMU {fmu}: modelDescription.xml: {problem}")]
    Description {
        /// The FMU's file.
        fmu: String,
        /// What is wrong.
        problem: String,
    },
    /// Its library cannot be loaded or lacks a function.
    #[error("FMU {fmu}: {problem}")]
    Library {
        /// The FMU's file.
        fmu: String,
        /// What is wrong.
        problem: String,
    },
    /// A call failed.
    #[error("FMU {fmu}: {call} returned {status}{log}")]
    Call {
        /// The FMU's file.
        fmu: String,
        /// The function.
        call: String,
        /// Its status.
        status: &'static str,
        /// The last message it logged, if any (`: ...`).
        log: String,
    },
    /// A call did not return within its limit (the instance is given up).
    #[error(
        "FMU {fmu}: {call} did not return within {limit_s} s (fmu_timeout_s); the run is stopped and the instance given up"
    )]
    TimedOut {
        /// The FMU's file.
        fmu: String,
        /// The function.
        call: String,
        /// The limit, s.
        limit_s: f64,
    },
    /// The instance is unusable: an earlier call did not return, or panicked.
    #[error("FMU {fmu}: {call} cannot be called: an earlier call did not return")]
    Gone {
        /// The FMU's file.
        fmu: String,
        /// The function.
        call: String,
    },
    /// Its state was asked for, and it does not declare that it can give it.
    #[error(
        "FMU {fmu} cannot get and set its state (its model description does not declare canGetAndSetFMUstate), so a simulation that holds it cannot be rolled back"
    )]
    NoState {
        /// The FMU's file.
        fmu: String,
    },
}

/// An opened FMU: unpacked into a folder of its own (removed when the last user lets it
/// go), its description read, its library loaded.
pub struct Fmu {
    /// The file it was opened from.
    pub path: PathBuf,
    /// What its model description says.
    pub description: ModelDescription,
    functions: abi::Functions,
    /// The unpacked archive's `resources/` folder.
    resources: PathBuf,
    // Dropped after `functions` (fields drop in order): the library, then its folder.
    _library: libloading::Library,
    _unpacked: Unpacked,
}

/// The folder an FMU is unpacked into: removed when dropped, and on a signal before.
struct Unpacked(tempfile::TempDir);

impl Drop for Unpacked {
    fn drop(&mut self) {
        crate::cleanup::release_folder(self.0.path());
    }
}

impl std::fmt::Debug for Fmu {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Fmu")
            .field("path", &self.path)
            .field("fmi", &self.description.version.as_str())
            .field("model", &self.description.model_name)
            .finish()
    }
}

/// The FMUs open in this process, by file (and its size and time): an FMU used by many
/// elements, trucks or runs is unpacked and loaded once.
type Opened = HashMap<(PathBuf, u64, Option<std::time::SystemTime>), Weak<Fmu>>;
static OPENED: Mutex<Option<Opened>> = Mutex::new(None);

impl Fmu {
    /// Opens an FMU file, or shares the one already open.
    pub fn open(path: &Path) -> Result<Arc<Fmu>, FmiError> {
        let what = path.display().to_string();
        let archive = |problem: String| FmiError::Archive {
            fmu: what.clone(),
            problem,
        };
        let meta = std::fs::metadata(path).map_err(|e| {
            // A shipped FMU is built from its source by the script beside it (one that
            // names it).
            let build = path.parent().map(|d| d.join("build.py"));
            let stem = path.file_stem().map(|s| s.to_string_lossy().into_owned());
            let builds_it = |b: &Path| {
                stem.as_ref().is_some_and(|stem| {
                    std::fs::read_to_string(b).is_ok_and(|t| t.contains(&format!("\"{stem}.py\"")))
                })
            };
            match build {
                Some(b) if e.kind() == std::io::ErrorKind::NotFound && builds_it(&b) => archive(
                    format!(
                        "it is not there: it is built from its source, with `python3 {}` (needs `pip install pythonfmu pythonfmu3`)",
                        b.display()
                    ),
                ),
                _ => archive(format!("cannot read it: {e}")),
            }
        })?;
        if !meta.is_file() {
            return Err(archive("it is not a regular file".into()));
        }
        let canonical = path.canonicalize().unwrap_or_else(|_| path.to_path_buf());
        let key = (canonical, meta.len(), meta.modified().ok());
        let mut opened = OPENED.lock().unwrap_or_else(|p| p.into_inner());
        let opened = opened.get_or_insert_with(HashMap::new);
        if let Some(fmu) = opened.get(&key).and_then(Weak::upgrade) {
            return Ok(fmu);
        }
        let fmu = Arc::new(Self::unpack(path)?);
        opened.retain(|_, w| w.strong_count() > 0);
        opened.insert(key, Arc::downgrade(&fmu));
        Ok(fmu)
    }

    fn unpack(path: &Path) -> Result<Fmu, FmiError> {
        let what = path.display().to_string();
        let archive = |problem: String| FmiError::Archive {
            fmu: what.clone(),
            problem,
        };
        let file =
            std::fs::File::open(path).map_err(|e| archive(format!("cannot read it: {e}")))?;
        let mut zip = zip::ZipArchive::new(file)
            .map_err(|e| archive(format!("it is not an FMU (a zip archive): {e}")))?;
        let unpacked = tempfile::Builder::new()
            .prefix("truckride-fmu-")
            .tempdir()
            .map_err(|e| archive(format!("cannot make a folder to unpack it: {e}")))?;
        // Removed on a signal too (the run's end removes it with the last user).
        crate::cleanup::register_folder(unpacked.path());
        let unpacked = Unpacked(unpacked);
        zip.extract(unpacked.0.path())
            .map_err(|e| archive(format!("cannot unpack it: {e}")))?;
        let xml = std::fs::read_to_string(unpacked.0.path().join("modelDescription.xml"))
            .map_err(|e| archive(format!("it has no readable modelDescription.xml: {e}")))?;
        let description = ModelDescription::parse(&xml, &what)?;
        let platform = description.version.platform();
        let library_path = unpacked
            .0
            .path()
            .join("binaries")
            .join(platform)
            .join(format!("{}.so", description.model_identifier));
        if !library_path.is_file() {
            return Err(FmiError::Library {
                fmu: what,
                problem: format!(
                    "it has no library for Linux x86-64 (binaries/{platform}/{}.so)",
                    description.model_identifier
                ),
            });
        }
        let cannot = |e: String| FmiError::Library {
            fmu: what.clone(),
            problem: format!("its library cannot be loaded: {e}"),
        };
        // What the library prints goes where the binary wants it.
        crate::console::before_foreign_code();
        // SAFETY: loading an FMU's library runs its initialisers; an FMU is code the user
        // chose to run, as a master that imports it always does.
        let load = || {
            unsafe { libloading::Library::new(&library_path) }.map_err(|e| {
                match std::error::Error::source(&e) {
                    Some(why) => format!("{e}: {why}"),
                    None => e.to_string(),
                }
            })
        };
        let library = match load() {
            Ok(l) => l,
            Err(e) if python_host::wants_python(&e) => {
                python_host::load_python().map_err(cannot)?;
                load().map_err(cannot)?
            }
            Err(e) => return Err(cannot(e)),
        };
        let functions = abi::load(
            &library,
            description.version,
            &what,
            description.can_get_and_set_state,
        )?;
        Ok(Fmu {
            path: path.to_path_buf(),
            description,
            functions,
            resources: unpacked.0.path().join("resources"),
            _library: library,
            _unpacked: unpacked,
        })
    }

    /// The name messages give it: its file's name.
    pub fn label(&self) -> String {
        self.path.file_name().map_or_else(
            || self.path.display().to_string(),
            |n| n.to_string_lossy().into(),
        )
    }
}
