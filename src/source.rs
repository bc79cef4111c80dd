//! Reading input text files: whole, as UTF-8, with the line and column of any byte that
//! is not UTF-8, and the positions of parse errors in the file's own lines.

use std::path::{Path, PathBuf};

/// Largest input text file read, bytes (a truck description or scene is a few kB; a
/// measured CSV is streamed, not read whole).
pub const MAX_TEXT_BYTES: u64 = 64 * 1024 * 1024;

/// An input text file could not be read.
#[derive(Debug, thiserror::Error)]
pub enum SourceError {
    /// The file system refused.
    #[error("cannot read {}: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The I/O error.
        source: std::io::Error,
    },
    /// The file is not text.
    #[error("{}:{line}:{column}: {problem}", path.display())]
    Encoding {
        /// The file.
        path: PathBuf,
        /// 1-based line.
        line: usize,
        /// 1-based column (in characters).
        column: usize,
        /// What is wrong.
        problem: String,
    },
}

/// Largest binary input file read whole, bytes (an RPC III drive file of four channels of
/// 20 million float samples is 320 MB).
pub const MAX_BINARY_BYTES: u64 = 1024 * 1024 * 1024;

/// What a file that is not a regular file is, for messages (`None` for a regular file).
pub fn special_kind(file_type: std::fs::FileType) -> Option<&'static str> {
    use std::os::unix::fs::FileTypeExt;
    if file_type.is_file() {
        None
    } else if file_type.is_dir() {
        Some("a folder")
    } else if file_type.is_fifo() {
        Some("a FIFO (named pipe)")
    } else if file_type.is_char_device() {
        Some("a character device")
    } else if file_type.is_block_device() {
        Some("a block device")
    } else if file_type.is_socket() {
        Some("a socket")
    } else {
        Some("not a regular file")
    }
}

/// Refuses `path` unless it is a regular file (following links): a FIFO would block the
/// read, a device (`/dev/zero`) never end it.
pub fn check_regular(path: &Path) -> std::io::Result<std::fs::Metadata> {
    let meta = std::fs::metadata(path)?;
    match special_kind(meta.file_type()) {
        None => Ok(meta),
        Some(kind) => Err(std::io::Error::other(format!(
            "it is {kind}, not a regular file: inputs are read from regular files"
        ))),
    }
}

/// Reads a regular file whole, refusing one larger than `max_bytes` before it is read
/// (and reading no more than that, should it grow meanwhile). Opened without blocking, so
/// that a FIFO put in its place between the check and the open cannot hang the read.
pub fn read_bytes(path: &Path, max_bytes: u64) -> std::io::Result<Vec<u8>> {
    use std::io::Read;
    use std::os::unix::fs::OpenOptionsExt;
    check_regular(path)?;
    let file = std::fs::OpenOptions::new()
        .read(true)
        .custom_flags(libc::O_NONBLOCK)
        .open(path)?;
    let meta = file.metadata()?;
    if let Some(kind) = special_kind(meta.file_type()) {
        return Err(std::io::Error::other(format!(
            "it is {kind}, not a regular file: inputs are read from regular files"
        )));
    }
    let too_large = |n: u64| {
        std::io::Error::other(format!(
            "{n} bytes is more than the {max_bytes} bytes such an input file may have"
        ))
    };
    if meta.len() > max_bytes {
        return Err(too_large(meta.len()));
    }
    let mut bytes = Vec::with_capacity(meta.len() as usize);
    file.take(max_bytes + 1).read_to_end(&mut bytes)?;
    if bytes.len() as u64 > max_bytes {
        return Err(too_large(bytes.len() as u64));
    }
    Ok(bytes)
}

/// Reads `path` as UTF-8 text; a byte that is not UTF-8 is reported with its line and
/// column, a file larger than [`MAX_TEXT_BYTES`] or one that is not a regular file is
/// refused before it is read.
pub fn read_text(path: &Path) -> Result<String, SourceError> {
    read_text_up_to(path, MAX_TEXT_BYTES)
}

/// As [`read_text`], for a kind of file with a larger limit of its own (a study's part).
pub fn read_text_up_to(path: &Path, max_bytes: u64) -> Result<String, SourceError> {
    let io = |source| SourceError::Io {
        path: path.to_path_buf(),
        source,
    };
    let bytes = read_bytes(path, max_bytes).map_err(io)?;
    String::from_utf8(bytes).map_err(|e| {
        let at = e.utf8_error().valid_up_to();
        let valid = std::str::from_utf8(&e.as_bytes()[..at]).unwrap_or_default();
        let (line, column) = line_column(valid, valid.len());
        SourceError::Encoding {
            path: path.to_path_buf(),
            line,
            column,
            problem: format!(
                "byte 0x{:02x} is not UTF-8 text (is this a binary file, or in another encoding?)",
                e.as_bytes()[at]
            ),
        }
    })
}

/// The 1-based line and column (in characters) of byte offset `at` in `text`.
pub fn line_column(text: &str, at: usize) -> (usize, usize) {
    let at = at.min(text.len());
    let before = &text[..text.floor_char_boundary(at)];
    let line = before.bytes().filter(|&b| b == b'\n').count() + 1;
    let start = before.rfind('\n').map_or(0, |i| i + 1);
    (line, before[start..].chars().count() + 1)
}

/// The closest of `known` to `name` by edit distance, if it is close enough to be a
/// likely misspelling (for "did you mean ...?").
pub fn closest<'a>(name: &str, known: impl IntoIterator<Item = &'a str>) -> Option<&'a str> {
    let distance = |a: &str, b: &str| -> usize {
        let b: Vec<char> = b.chars().collect();
        let mut row: Vec<usize> = (0..=b.len()).collect();
        for (i, ca) in a.chars().enumerate() {
            let mut prev = row[0];
            row[0] = i + 1;
            for (j, cb) in b.iter().enumerate() {
                let cur = row[j + 1];
                row[j + 1] = (prev + usize::from(ca != *cb)).min(row[j] + 1).min(cur + 1);
                prev = cur;
            }
        }
        row[b.len()]
    };
    known
        .into_iter()
        .map(|k| (distance(name, k), k))
        .filter(|(d, k)| *d <= (k.len() / 3).max(2) && *d < k.len())
        .min_by_key(|(d, _)| *d)
        .map(|(_, k)| k)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn positions_and_suggestions() {
        assert_eq!(line_column("ab\ncd\nef", 4), (2, 2));
        assert_eq!(line_column("", 0), (1, 1));
        assert_eq!(closest("orgin", ["origin", "axis"]), Some("origin"));
        assert_eq!(closest("zzz", ["origin", "axis"]), None);
    }
}
