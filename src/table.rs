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

/// An open CSV table: its header, and the row last read.
#[derive(Debug)]
pub struct Table {
    path: PathBuf,
    reader: csv::Reader<std::fs::File>,
    headers: csv::StringRecord,
    record: csv::StringRecord,
    /// Line of the row last read (1: the header).
    line: u64,
}

impl Table {
    /// Opens `path` and reads its header row (cells trimmed).
    pub fn open(path: &Path) -> Result<Self, TableError> {
        let error = |line, problem| TableError::new(path, line, None, problem);
        let mut reader = csv::ReaderBuilder::new()
            .trim(csv::Trim::All)
            .from_path(path)
            .map_err(|e| error(None, format!("cannot read: {e}")))?;
        let headers = reader
            .headers()
            .map_err(|e| error(Some(1), format!("cannot read the header row: {e}")))?
            .clone();
        Ok(Table {
            path: path.to_path_buf(),
            reader,
            headers,
            record: csv::StringRecord::new(),
            line: 1,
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

    /// Reads the next row; false at the end of the file.
    pub fn next_row(&mut self) -> Result<bool, TableError> {
        match self.reader.read_record(&mut self.record) {
            Ok(true) => {
                self.line += 1;
                Ok(true)
            }
            Ok(false) => Ok(false),
            Err(e) => Err(self.error(Some(self.line + 1), None, e.to_string())),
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
