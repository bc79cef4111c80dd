//! The temporary folders this process made and has not yet removed (an FMU unpacked for
//! its run), so that a signal that ends the process removes them as it removes the
//! staged output files (`output::install_signal_cleanup`). A leaf module: it imports
//! nothing of the project.

use std::path::{Path, PathBuf};
use std::sync::Mutex;

static FOLDERS: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());

fn folders() -> std::sync::MutexGuard<'static, Vec<PathBuf>> {
    FOLDERS.lock().unwrap_or_else(|p| p.into_inner())
}

/// Registers a temporary folder (removed by [`remove_folders`] unless released first).
pub fn register_folder(path: &Path) {
    folders().push(path.to_path_buf());
}

/// Releases a folder its owner removes itself.
pub fn release_folder(path: &Path) {
    folders().retain(|p| p != path);
}

/// Removes every registered folder (on a signal, before the process exits).
pub fn remove_folders() {
    for p in folders().drain(..) {
        let _ = std::fs::remove_dir_all(p);
    }
}
