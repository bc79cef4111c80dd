//! What a path is on disk, and the file it names once symbolic links and `..` are resolved.

use std::io;
use std::os::unix::fs::{FileTypeExt, MetadataExt};
use std::path::{Component, Path, PathBuf};

/// What an output path names now.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FileKind {
    /// Nothing yet: the file will be created.
    New,
    /// A regular file: replaced whole by renaming a finished temporary file over it.
    Regular,
    /// A character device or FIFO (`/dev/null`, a named pipe): written in place.
    Stream,
    /// Something no output may be: a folder, a socket, a block device.
    Other(&'static str),
}

/// The identity of an existing file: device and inode (hard links share it).
pub(crate) type FileId = (u64, u64);

pub(crate) fn file_id(path: &Path) -> Option<FileId> {
    std::fs::metadata(path).ok().map(|m| (m.dev(), m.ino()))
}

/// The kind of `path` (following symbolic links).
pub(crate) fn kind(path: &Path) -> io::Result<FileKind> {
    match std::fs::metadata(path) {
        Ok(m) => {
            let t = m.file_type();
            Ok(if t.is_file() {
                FileKind::Regular
            } else if t.is_char_device() || t.is_fifo() {
                FileKind::Stream
            } else if t.is_dir() {
                FileKind::Other("it is a folder")
            } else if t.is_socket() {
                FileKind::Other("it is a socket")
            } else if t.is_block_device() {
                FileKind::Other("it is a block device")
            } else {
                FileKind::Other("it is not a regular file")
            })
        }
        Err(e)
            if e.kind() == io::ErrorKind::NotFound || e.kind() == io::ErrorKind::NotADirectory =>
        {
            if std::fs::symlink_metadata(path).is_ok() {
                Ok(FileKind::Other(
                    "it is a symbolic link to a file that does not exist",
                ))
            } else {
                Ok(FileKind::New)
            }
        }
        Err(e) => Err(e),
    }
}

/// The absolute path `path` names: symbolic links of the part that exists followed, `.`
/// and `..` of the rest taken out. Two paths name the same file when their resolved
/// paths are equal (or, for existing files, their [`FileId`]s).
pub fn resolve(path: &Path) -> io::Result<PathBuf> {
    if let Ok(p) = std::fs::canonicalize(path) {
        return Ok(p);
    }
    let absolute = if path.is_absolute() {
        path.to_path_buf()
    } else {
        std::env::current_dir()?.join(path)
    };
    // The longest prefix that exists, canonicalised; the rest lexically.
    let components: Vec<Component> = absolute.components().collect();
    let mut split = components.len();
    let mut base = PathBuf::from("/");
    while split > 0 {
        let prefix: PathBuf = components[..split].iter().collect();
        if let Ok(p) = std::fs::canonicalize(&prefix) {
            base = p;
            break;
        }
        split -= 1;
    }
    for c in &components[split..] {
        match c {
            Component::CurDir | Component::RootDir | Component::Prefix(_) => {}
            Component::ParentDir => {
                base.pop();
            }
            Component::Normal(n) => base.push(n),
        }
    }
    Ok(base)
}

/// The folder `path` is in (`.` for a bare name).
pub(crate) fn parent(path: &Path) -> &Path {
    match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    }
}
