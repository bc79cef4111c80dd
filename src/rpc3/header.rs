//! An RPC III header as read: its records (keyword, value, place), found by keyword,
//! read as numbers with the block and record of any that is wrong.

use std::path::PathBuf;

use super::{KEY, RECORD, Rpc3Error};

/// A header as read: each record's keyword and value with where it is.
pub(super) struct Header {
    pub records: Vec<(String, String, usize)>,
    pub path: PathBuf,
}

impl Header {
    pub fn find(&self, key: &str) -> Option<(&str, usize)> {
        self.records
            .iter()
            .find(|(k, _, _)| k == key)
            .map(|(_, v, i)| (v.as_str(), *i))
    }

    pub fn at(&self, index: usize, problem: String) -> Rpc3Error {
        let keyword = self
            .records
            .iter()
            .find(|r| r.2 == index)
            .map(|r| r.0.clone())
            .unwrap_or_default();
        Rpc3Error::Header {
            path: self.path.clone(),
            block: index / 4 + 1,
            record: index % 4 + 1,
            keyword,
            problem,
        }
    }

    pub fn missing(&self, key: &str) -> Rpc3Error {
        Rpc3Error::Keyword {
            path: self.path.clone(),
            keyword: key.to_string(),
            problem: "missing from the header".into(),
        }
    }

    /// An integer keyword (`None` when absent).
    pub fn integer(&self, key: &str) -> Result<Option<i64>, Rpc3Error> {
        let Some((v, i)) = self.find(key) else {
            return Ok(None);
        };
        v.trim()
            .parse::<i64>()
            .map(Some)
            .map_err(|_| self.at(i, format!("'{v}' is not a whole number")))
    }

    pub fn required_integer(&self, key: &str, min: i64) -> Result<usize, Rpc3Error> {
        let v = self.integer(key)?.ok_or_else(|| self.missing(key))?;
        if v < min {
            let (_, i) = self.find(key).expect("found");
            return Err(self.at(i, format!("{v} must be at least {min}")));
        }
        Ok(v as usize)
    }

    /// A real keyword (`None` when absent); not a finite number is an error.
    pub fn real(&self, key: &str) -> Result<Option<f64>, Rpc3Error> {
        let Some((v, i)) = self.find(key) else {
            return Ok(None);
        };
        match v.trim().parse::<f64>() {
            Ok(x) if x.is_finite() => Ok(Some(x)),
            _ => Err(self.at(i, format!("'{v}' is not a finite number"))),
        }
    }
}

/// Record `index` of a file's header: its keyword and value, trimmed; `None` past the
/// file's end.
fn record(bytes: &[u8], index: usize) -> Option<(String, String)> {
    let at = index * RECORD;
    let r = bytes.get(at..at + RECORD)?;
    let text = |b: &[u8]| -> String {
        let end = b.iter().position(|&c| c == 0).unwrap_or(b.len());
        b[..end]
            .iter()
            .map(|&c| c as char)
            .collect::<String>()
            .trim()
            .to_string()
    };
    Some((text(&r[..KEY]), text(&r[KEY..])))
}

/// Reads a file's header: the three records it starts with, then as many as it
/// announces, each ASCII with a keyword; returns it with its size in bytes (the data
/// start there).
pub(super) fn read(bytes: &[u8], path: &std::path::Path) -> Result<(Header, usize), Rpc3Error> {
    let path = path.to_path_buf();
    let cut = |index: usize, keyword: &str| Rpc3Error::Header {
        path: path.clone(),
        block: index / 4 + 1,
        record: index % 4 + 1,
        keyword: keyword.to_string(),
        problem: format!(
            "the file ends after {} bytes, inside the header",
            bytes.len()
        ),
    };
    let mut records = Vec::new();
    for (i, key) in ["FORMAT", "NUM_HEADER_BLOCKS", "NUM_PARAMS"]
        .iter()
        .enumerate()
    {
        let (k, v) = record(bytes, i).ok_or_else(|| cut(i, key))?;
        if k != *key {
            return Err(Rpc3Error::Header {
                path: path.clone(),
                block: 1,
                record: i + 1,
                keyword: k,
                problem: format!("record {} must be {key}: is this an RPC III file?", i + 1),
            });
        }
        records.push((k, v, i));
    }
    let mut header = Header {
        records,
        path: path.clone(),
    };
    let blocks = header.required_integer("NUM_HEADER_BLOCKS", 1)?;
    let params = header.required_integer("NUM_PARAMS", 3)?;
    // Sizes from the header in saturating arithmetic: a count near 2^64 is a header
    // larger than any file, found cut short below.
    if params > blocks.saturating_mul(4) {
        return Err(header.at(
            2,
            format!("{params} parameters do not fit in {blocks} header blocks of 4 records"),
        ));
    }
    for i in 3..params {
        let (k, v) = record(bytes, i).ok_or_else(|| cut(i, "?"))?;
        let problem = if k.is_empty() {
            Some(format!(
                "an empty keyword among the {params} parameters the header announces"
            ))
        } else if !k.is_ascii() || !v.is_ascii() {
            Some("not ASCII text".to_string())
        } else {
            None
        };
        if let Some(problem) = problem {
            return Err(Rpc3Error::Header {
                path: path.clone(),
                block: i / 4 + 1,
                record: i % 4 + 1,
                keyword: k,
                problem,
            });
        }
        header.records.push((k, v, i));
    }
    let header_bytes = blocks.saturating_mul(super::BLOCK);
    if bytes.len() < header_bytes {
        return Err(cut(params.min(blocks.saturating_mul(4) - 1), "(padding)"));
    }
    Ok((header, header_bytes))
}
