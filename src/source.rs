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

/// Reads `path` as UTF-8 text; a byte that is not UTF-8 is reported with its line and
/// column, a file larger than [`MAX_TEXT_BYTES`] is refused before it is read.
pub fn read_text(path: &Path) -> Result<String, SourceError> {
    let io = |source| SourceError::Io {
        path: path.to_path_buf(),
        source,
    };
    let meta = std::fs::metadata(path).map_err(io)?;
    if meta.is_dir() {
        return Err(io(std::io::Error::other("it is a folder, not a file")));
    }
    if meta.is_file() && meta.len() > MAX_TEXT_BYTES {
        return Err(io(std::io::Error::other(format!(
            "{} bytes is more than the {MAX_TEXT_BYTES} bytes an input text file may have",
            meta.len()
        ))));
    }
    let bytes = std::fs::read(path).map_err(io)?;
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
