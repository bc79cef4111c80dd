//! Writing output files: every path checked before a run starts, every file written
//! whole (to a temporary file beside it, then renamed), so that a failed run leaves no
//! half-written output.

use std::io::Write;
use std::path::{Path, PathBuf};

use crate::series::Series;

/// An output file could not be written.
#[derive(Debug, thiserror::Error)]
#[error("cannot write {}: {source}", path.display())]
pub struct OutputError {
    /// The path.
    pub path: PathBuf,
    /// The I/O error.
    pub source: std::io::Error,
}

/// Checks that `path` can be written: its folder exists or can be made, and a file can
/// be created there. Nothing is left behind.
pub fn check_writable(path: &Path) -> Result<(), OutputError> {
    let err = |source| OutputError {
        path: path.to_path_buf(),
        source,
    };
    if path.is_dir() {
        return Err(err(std::io::Error::other("it is a folder")));
    }
    let dir = parent(path);
    std::fs::create_dir_all(dir).map_err(err)?;
    let probe = temp_path(path);
    std::fs::File::create(&probe).map_err(err)?;
    std::fs::remove_file(&probe).map_err(err)?;
    Ok(())
}

/// Checks that files can later be written into folder `dir` without making anything
/// now: `dir`, or the nearest folder above it that exists, must take a new file.
pub fn check_folder_writable(dir: &Path) -> Result<(), OutputError> {
    let err = |source| OutputError {
        path: dir.to_path_buf(),
        source,
    };
    let mut existing = dir;
    while !existing.exists() {
        existing = match existing.parent() {
            Some(p) if !p.as_os_str().is_empty() => p,
            _ => Path::new("."),
        };
    }
    if !existing.is_dir() {
        return Err(err(std::io::Error::other(format!(
            "{} is a file, not a folder",
            existing.display()
        ))));
    }
    let probe = existing.join(format!(".truckride-probe.{}", std::process::id()));
    std::fs::File::create(&probe).map_err(err)?;
    std::fs::remove_file(&probe).map_err(err)?;
    Ok(())
}

fn parent(path: &Path) -> &Path {
    match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    }
}

/// A temporary file beside `path`, unique to this process.
pub fn temp_path(path: &Path) -> PathBuf {
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "output".into());
    parent(path).join(format!(".{name}.{}.partial", std::process::id()))
}

/// Writes `bytes` to `path` atomically.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), OutputError> {
    let err = |source| OutputError {
        path: path.to_path_buf(),
        source,
    };
    std::fs::create_dir_all(parent(path)).map_err(err)?;
    let tmp = temp_path(path);
    let result = (|| {
        let mut f = std::fs::File::create(&tmp)?;
        f.write_all(bytes)?;
        f.sync_all()?;
        std::fs::rename(&tmp, path)
    })();
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result.map_err(err)
}

/// CSV of one or more models' series on a common time base: `time_s`, then each
/// model's channels prefixed with its name (`linear.seat.acceleration_m_s2`).
pub fn series_csv(models: &[(&str, &Series)]) -> Result<Vec<u8>, csv::Error> {
    let mut w = csv::Writer::from_writer(Vec::new());
    let Some((_, first)) = models.first() else {
        return Ok(Vec::new());
    };
    let mut header = vec!["time_s".to_string()];
    for (name, s) in models {
        header.extend(s.channels.iter().map(|c| format!("{name}.{}", c.name)));
    }
    w.write_record(&header)?;
    let n = models
        .iter()
        .map(|(_, s)| s.time_s.len())
        .min()
        .unwrap_or(0);
    let mut row = Vec::with_capacity(header.len());
    for i in 0..n {
        row.clear();
        row.push(format!("{}", first.time_s[i]));
        for (_, s) in models {
            row.extend(s.channels.iter().map(|c| format!("{}", c.values[i])));
        }
        w.write_record(&row)?;
    }
    w.into_inner().map_err(|e| csv::Error::from(e.into_error()))
}

/// CSV of named columns of equal length.
pub fn columns_csv(columns: &[(&str, &[f64])]) -> Result<Vec<u8>, csv::Error> {
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record(columns.iter().map(|c| c.0))?;
    let n = columns.iter().map(|c| c.1.len()).min().unwrap_or(0);
    for i in 0..n {
        w.write_record(columns.iter().map(|c| format!("{}", c.1[i])))?;
    }
    w.into_inner().map_err(|e| csv::Error::from(e.into_error()))
}
