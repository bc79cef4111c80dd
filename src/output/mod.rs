//! Writing output files so that no input is destroyed and no half-written file is left.
//!
//! A command declares every output before it does any work ([`OutputSet::declare`]): each
//! path is resolved (symbolic links followed, `..` taken out) and refused when it is an
//! input of the command (the scene, the truck files, a replay file), another output of the
//! same command, a folder, a socket or a block device. Results are staged as temporary
//! files beside their targets ([`OutputSet::stage`]) and renamed into place together by
//! [`OutputSet::commit`]; a regular file is replaced whole, a device or FIFO (`/dev/null`,
//! a pipe) is written in place and never replaced. A temporary file is removed on every
//! error, when the set is dropped, and on SIGINT, SIGTERM or SIGHUP
//! ([`install_signal_cleanup`]); one left by `kill -9` (named `.NAME.truckride-PID-N.partial`)
//! is removed by the next run that writes beside it.

mod csv;
mod files;
mod set;

pub use csv::{columns_csv, series_columns, series_csv};
pub use files::{FileKind, resolve};
pub use set::{
    OutputSet, PAUSE_BEFORE_COMMIT_ENV, install_signal_cleanup, remove_live_temporaries,
};

use std::path::PathBuf;

/// An output file could not be written, or would destroy an input.
#[derive(Debug, thiserror::Error)]
pub enum OutputError {
    /// The file system refused.
    #[error("cannot write {}: {}", path.display(), describe_io(error))]
    Io {
        /// The path.
        path: PathBuf,
        /// The I/O error (said in the message, so not a separate cause).
        error: std::io::Error,
    },
    /// The path cannot be an output.
    #[error("{what} {}: {problem}", path.display())]
    Refused {
        /// What the output is (`--csv`, `[outputs] rrd`, a chart).
        what: String,
        /// The path as given.
        path: PathBuf,
        /// Why not.
        problem: String,
    },
    /// Standard output could not be written (a full disk behind `> FILE`, a closed pipe):
    /// nothing of the command's outputs was committed.
    #[error("cannot write to standard output: {}; no output file was written", describe_io(.0))]
    Stdout(std::io::Error),
}

impl OutputError {
    pub(crate) fn io(path: &std::path::Path, source: std::io::Error) -> Self {
        OutputError::Io {
            path: path.to_path_buf(),
            error: source,
        }
    }
}

/// The I/O error in words, with "disk full" said plainly.
fn describe_io(e: &std::io::Error) -> String {
    match e.raw_os_error() {
        Some(28) => "the disk is full (no space left on device)".into(),
        Some(122) => "the disk quota is exceeded".into(),
        _ => e.to_string(),
    }
}
