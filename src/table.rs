//! Reading CSV tables of numbers (measured accelerations, plate replays): a header row,
//! then rows read one at a time into one reused record, every problem located by file,
//! line and column.

use std::path::{Path, PathBuf};

/// A problem in a CSV table, with where it is.
#[derive(Debug, thiserror::Error)]
#[error("{}{}: {problem}", path.display(), location(*line, column.as_deref()))]
pub struct TableError {
    /// The file.
    pub path: PathBuf,
    /// 1-based line, when the problem is on one.
    pub line: Option<u64>,
    /// Column name, when the problem is in one.
    pub column: Option<String>,
    /// What is wrong.
    pub problem: String,
}

impl TableError {
    /// A problem at `line` and `column` of `path`.
    pub fn new(path: &Path, line: Option<u64>, column: Option<&str>, problem: String) -> Self {
        TableError {
            path: path.to_path_buf(),
            line,
            column: column.map(str::to_string),
            problem,
        }
    }
}

fn location(line: Option<u64>, column: Option<&str>) -> String {
    match (line, column) {
        (Some(l), Some(c)) => format!(":{l}: column '{c}'"),
        (Some(l), None) => format!(":{l}"),
        (None, Some(c)) => format!(": column '{c}'"),
        (None, None) => String::new(),
    }
}

/// Counts the lines of a file up to a byte offset, reading it once, forwards (the csv
/// reader's own line count skips blank lines).
#[derive(Debug)]
struct LineCounter {
    reader: std::io::BufReader<std::fs::File>,
    offset: u64,
    line: u64,
}

impl LineCounter {
    /// The 1-based line at byte `offset` (offsets must not decrease).
    fn line_at(&mut self, offset: u64) -> u64 {
        use std::io::BufRead;
        while self.offset < offset {
            let Ok(buf) = self.reader.fill_buf() else {
                break;
            };
            if buf.is_empty() {
                break;
            }
            let take = ((offset - self.offset) as usize).min(buf.len());
            self.line += buf[..take].iter().filter(|&&b| b == b'\n').count() as u64;
            self.reader.consume(take);
            self.offset += take as u64;
        }
        self.line
    }

    /// The 1-based line of the record whose reading began at byte `offset`: the csv
    /// reader's position is where it began, before the blank lines it skipped.
    fn record_line(&mut self, offset: u64) -> u64 {
        use std::io::BufRead;
        self.line_at(offset);
        while let Ok(buf) = self.reader.fill_buf() {
            match buf.first() {
                Some(b'\n') => self.line += 1,
                Some(b'\r') => {}
                _ => break,
            }
            self.reader.consume(1);
            self.offset += 1;
        }
        self.line
    }
}

/// An open CSV table: its header, and the row last read.
#[derive(Debug)]
pub struct Table {
    path: PathBuf,
    reader: csv::Reader<std::fs::File>,
    headers: csv::StringRecord,
    record: csv::StringRecord,
    /// Line of the row last read (1: the header).
    line: u64,
    lines: Option<LineCounter>,
}

impl Table {
    /// Opens `path` and reads its header row (cells trimmed).
    pub fn open(path: &Path) -> Result<Self, TableError> {
        let error = |line, problem| TableError::new(path, line, None, problem);
        // Streamed, so any size of regular file; a FIFO or a device is refused (it would
        // block, or never end).
        crate::source::check_regular(path).map_err(|e| error(None, format!("cannot read: {e}")))?;
        let mut reader = csv::ReaderBuilder::new()
            .trim(csv::Trim::All)
            .from_path(path)
            .map_err(|e| error(None, format!("cannot read: {e}")))?;
        let headers = reader
            .headers()
            .map_err(|e| error(Some(1), format!("cannot read the header row: {e}")))?
            .clone();
        // A table of another locale: one column whose header holds semicolons (and its
        // numbers, decimal commas).
        if headers.len() == 1 && headers[0].contains(';') {
            return Err(error(
                Some(1),
                format!(
                    "the header '{}' separates its columns with ';': truckride reads comma-separated values with decimal points (1.25, not 1,25); export the file as CSV with ',' between columns",
                    &headers[0]
                ),
            ));
        }
        for (i, h) in headers.iter().enumerate() {
            if h.is_empty() {
                return Err(error(Some(1), format!("column {} has no name", i + 1)));
            }
            if let Some(j) = headers.iter().take(i).position(|x| x == h) {
                return Err(TableError::new(
                    path,
                    Some(1),
                    Some(h),
                    format!(
                        "columns {} and {} have the same name: a channel must be named once",
                        j + 1,
                        i + 1
                    ),
                ));
            }
        }
        let lines = std::fs::File::open(path).ok().map(|f| LineCounter {
            reader: std::io::BufReader::new(f),
            offset: 0,
            line: 1,
        });
        Ok(Table {
            path: path.to_path_buf(),
            reader,
            headers,
            record: csv::StringRecord::new(),
            line: 1,
            lines,
        })
    }

    /// The column names.
    pub fn headers(&self) -> &csv::StringRecord {
        &self.headers
    }

    /// Line of the row last read (1 before the first).
    pub fn line(&self) -> u64 {
        self.line
    }

    /// A problem at `line` and `column` of this table.
    pub fn error(&self, line: Option<u64>, column: Option<&str>, problem: String) -> TableError {
        TableError::new(&self.path, line, column, problem)
    }

    /// A problem in column `col` of the row last read.
    pub fn cell_error(&self, col: usize, problem: String) -> TableError {
        self.error(Some(self.line), self.headers.get(col), problem)
    }

    /// Reads the next row; false at the end of the file. Blank lines are skipped; the
    /// line reported is the file's own.
    pub fn next_row(&mut self) -> Result<bool, TableError> {
        match self.reader.read_record(&mut self.record) {
            Ok(true) => {
                self.line = match (self.record.position(), self.lines.as_mut()) {
                    (Some(p), Some(counter)) => counter.record_line(p.byte()),
                    _ => self.line + 1,
                };
                Ok(true)
            }
            Ok(false) => Ok(false),
            Err(e) => {
                let line = match (&e.kind(), self.lines.as_mut()) {
                    (csv::ErrorKind::Utf8 { pos: Some(p), .. }, Some(c))
                    | (csv::ErrorKind::UnequalLengths { pos: Some(p), .. }, Some(c)) => {
                        c.record_line(p.byte())
                    }
                    _ => self.line + 1,
                };
                let problem = match e.kind() {
                    csv::ErrorKind::Utf8 { .. } => "the row is not UTF-8 text".to_string(),
                    csv::ErrorKind::UnequalLengths {
                        expected_len, len, ..
                    } => format!("the row has {len} fields, the header {expected_len}"),
                    _ => e.to_string(),
                };
                Err(self.error(Some(line), None, problem))
            }
        }
    }

    /// Column `col` of the row last read as a finite number.
    pub fn number(&self, col: usize) -> Result<f64, TableError> {
        let name = self.headers.get(col).unwrap_or("?");
        let at = |problem: String| self.error(Some(self.line), Some(name), problem);
        let text = self
            .record
            .get(col)
            .ok_or_else(|| at("the row is too short".into()))?;
        let v: f64 = text
            .parse()
            .map_err(|_| at(format!("'{text}' is not a number")))?;
        if !v.is_finite() {
            return Err(at(format!("{v} is not finite")));
        }
        Ok(v)
    }
}
