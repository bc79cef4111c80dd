//! MTS RPC III time-history files, the drive and response files of rig labs.
//!
//! Layout (as two independent readers implement it, PyPI `rpc3-file` and `pyRPC3`):
//! - a header of 512-byte blocks, each four records of 128 bytes: a keyword (32 bytes) and
//!   its value (96 bytes), ASCII, NUL-padded; the first three records are `FORMAT`,
//!   `NUM_HEADER_BLOCKS` and `NUM_PARAMS`, in that order; the data start at
//!   `NUM_HEADER_BLOCKS * 512`;
//! - `FORMAT` `BINARY_IEEE_LITTLE_END` (or `BINARY`, little-endian) or
//!   `BINARY_IEEE_BIG_END`; `DATA_TYPE` `SHORT_INTEGER` (int16, value = raw x
//!   `SCALE.CHAN_n`; full scale `INT_FULL_SCALE` = 32752) or `FLOATING_POINT` (float32);
//! - `CHANNELS`, `DELTA_T` (s), `PTS_PER_FRAME`, `PTS_PER_GROUP` (a whole number of
//!   frames), `FRAMES`, `FILE_TYPE = TIME_HISTORY`, `TIME_TYPE` (`DRIVE`, `RESPONSE`,
//!   `MULT_DRIVE`, `MULT_RESP`); per channel (n from 1) `DESC.CHAN_n`, `UNITS.CHAN_n`,
//!   `SCALE.CHAN_n`, `LOWER_LIMIT.CHAN_n`, `UPPER_LIMIT.CHAN_n`, `MAP.CHAN_n`;
//! - the data in groups of `PTS_PER_GROUP` samples: inside a group channel 1's samples,
//!   then channel 2's, ...; the last group padded (here with each channel's last value).
//!   `SAMPLES`, when present (as `rpc3-file` writes it), is the number of samples before
//!   the padding; without it every frame counts.
//!
//! A file whose size differs from what its header says, an unknown format or data type, a
//! scale that is zero or not finite, a value that is not a number, a header cut short:
//! each is refused with the block, record and keyword, or the channel and sample.

use std::path::{Path, PathBuf};

/// The full scale of a short integer channel.
pub const INT_FULL_SCALE: f64 = 32752.0;
/// Samples per frame of the files written here.
pub const PTS_PER_FRAME: usize = 1024;
/// Samples per group of the files written here (two frames).
pub const PTS_PER_GROUP: usize = 2048;

/// A float sample beyond this magnitude (in its file's unit) is no measured or drive
/// signal; it is what a float read in the wrong byte order looks like.
const MAX_PLAUSIBLE_FLOAT: f64 = 1e15;

/// When a float channel read in its header's byte order holds an absurd sample: the
/// largest magnitude of the channel read in the other byte order, if every sample there
/// is finite and plausible (then the byte order is what is wrong).
fn other_byte_order(
    bytes: &[u8],
    offset: impl Fn(usize) -> usize,
    samples: usize,
    big_endian: bool,
    scale: f64,
) -> Option<f64> {
    let mut max = 0.0f64;
    for k in 0..samples {
        let at = offset(k);
        let b = [bytes[at], bytes[at + 1], bytes[at + 2], bytes[at + 3]];
        let v = if big_endian {
            f32::from_le_bytes(b)
        } else {
            f32::from_be_bytes(b)
        } as f64
            * scale;
        if !v.is_finite() || v.abs() > MAX_PLAUSIBLE_FLOAT {
            return None;
        }
        max = max.max(v.abs());
    }
    Some(max)
}

const BLOCK: usize = 512;
const RECORD: usize = 128;
const KEY: usize = 32;

/// How the samples are stored.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum DataType {
    /// 16-bit integers times a scale per channel (the resolution is the scale).
    ShortInteger,
    /// 32-bit floating point.
    FloatingPoint,
}

/// What the file holds.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TimeType {
    /// Drive signals of the actuators.
    Drive,
    /// Responses (measured or simulated).
    Response,
    /// Drives of several files.
    MultDrive,
    /// Responses of several files.
    MultResp,
}

impl TimeType {
    fn as_str(self) -> &'static str {
        match self {
            TimeType::Drive => "DRIVE",
            TimeType::Response => "RESPONSE",
            TimeType::MultDrive => "MULT_DRIVE",
            TimeType::MultResp => "MULT_RESP",
        }
    }

    fn parse(s: &str) -> Option<Self> {
        match s {
            "DRIVE" | "1" => Some(TimeType::Drive),
            "RESPONSE" | "2" => Some(TimeType::Response),
            "MULT_DRIVE" | "3" => Some(TimeType::MultDrive),
            "MULT_RESP" | "4" => Some(TimeType::MultResp),
            _ => None,
        }
    }
}

/// One channel.
#[derive(Debug, Clone, PartialEq)]
pub struct Channel {
    /// Its description (`DESC.CHAN_n`): the channel's name.
    pub name: String,
    /// Its unit (`UNITS.CHAN_n`).
    pub unit: String,
    /// Its samples, in its unit.
    pub values: Vec<f64>,
}

/// A time-history file.
#[derive(Debug, Clone, PartialEq)]
pub struct Rpc3 {
    /// Sample interval, s.
    pub delta_t_s: f64,
    /// What the file holds.
    pub time_type: TimeType,
    /// The channels, all of one length.
    pub channels: Vec<Channel>,
}

/// Errors in an RPC III file.
#[derive(Debug, thiserror::Error)]
pub enum Rpc3Error {
    /// The file cannot be read.
    #[error("cannot read {}: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// Why.
        source: std::io::Error,
    },
    /// A header record is wrong.
    #[error("{}: RPC III header block {block}, record {record} ({keyword}): {problem}", path.display())]
    Header {
        /// The file.
        path: PathBuf,
        /// The 512-byte block, from 1.
        block: usize,
        /// The record in the block, from 1.
        record: usize,
        /// The keyword.
        keyword: String,
        /// What is wrong.
        problem: String,
    },
    /// A keyword the file needs is missing or wrong.
    #[error("{}: RPC III keyword {keyword}: {problem}", path.display())]
    Keyword {
        /// The file.
        path: PathBuf,
        /// The keyword.
        keyword: String,
        /// What is wrong.
        problem: String,
    },
    /// The file's size is not what its header says.
    #[error(
        "{}: RPC III file of {actual} bytes, but its header ({header_bytes} bytes) announces {channels} channels of {groups} groups of {pts_per_group} samples of {bytes_per_sample} bytes: {expected} bytes in all",
        path.display()
    )]
    Size {
        /// The file.
        path: PathBuf,
        /// Its size, bytes.
        actual: usize,
        /// What the header says, bytes.
        expected: usize,
        /// The header's size, bytes.
        header_bytes: usize,
        /// Channels.
        channels: usize,
        /// Groups.
        groups: usize,
        /// Samples per group.
        pts_per_group: usize,
        /// Bytes per sample.
        bytes_per_sample: usize,
    },
    /// A sample is not a number.
    #[error("{}: RPC III channel {channel} ('{name}'), sample {sample}: {value} is not a finite number", path.display())]
    Value {
        /// The file.
        path: PathBuf,
        /// The channel, from 1.
        channel: usize,
        /// Its description.
        name: String,
        /// The sample, from 0.
        sample: usize,
        /// The value.
        value: f64,
    },
    /// The samples read in the header's byte order are absurd, and read in the other one
    /// they are not: the header's `FORMAT` is wrong.
    #[error("{}: RPC III channel {channel}: {problem}: the file's byte order is mislabelled (is FORMAT right?)", path.display())]
    ByteOrder {
        /// The file.
        path: PathBuf,
        /// The channel, from 1.
        channel: usize,
        /// What was read, both ways.
        problem: String,
    },
    /// What a writer was given cannot be written.
    #[error("RPC III: {0}")]
    Write(String),
}

/// A header as read: each record's keyword and value with where it is.
struct Header {
    records: Vec<(String, String, usize)>,
    path: PathBuf,
}

impl Header {
    fn find(&self, key: &str) -> Option<(&str, usize)> {
        self.records
            .iter()
            .find(|(k, _, _)| k == key)
            .map(|(_, v, i)| (v.as_str(), *i))
    }

    fn at(&self, index: usize, problem: String) -> Rpc3Error {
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

    fn missing(&self, key: &str) -> Rpc3Error {
        Rpc3Error::Keyword {
            path: self.path.clone(),
            keyword: key.to_string(),
            problem: "missing from the header".into(),
        }
    }

    /// An integer keyword (`None` when absent).
    fn integer(&self, key: &str) -> Result<Option<i64>, Rpc3Error> {
        let Some((v, i)) = self.find(key) else {
            return Ok(None);
        };
        v.trim()
            .parse::<i64>()
            .map(Some)
            .map_err(|_| self.at(i, format!("'{v}' is not a whole number")))
    }

    fn required_integer(&self, key: &str, min: i64) -> Result<usize, Rpc3Error> {
        let v = self.integer(key)?.ok_or_else(|| self.missing(key))?;
        if v < min {
            let (_, i) = self.find(key).expect("found");
            return Err(self.at(i, format!("{v} must be at least {min}")));
        }
        Ok(v as usize)
    }

    /// A real keyword (`None` when absent); not a finite number is an error.
    fn real(&self, key: &str) -> Result<Option<f64>, Rpc3Error> {
        let Some((v, i)) = self.find(key) else {
            return Ok(None);
        };
        match v.trim().parse::<f64>() {
            Ok(x) if x.is_finite() => Ok(Some(x)),
            _ => Err(self.at(i, format!("'{v}' is not a finite number"))),
        }
    }
}

impl Rpc3 {
    /// Reads a file.
    pub fn read(path: &Path) -> Result<Self, Rpc3Error> {
        let bytes =
            crate::source::read_bytes(path, crate::source::MAX_BINARY_BYTES).map_err(|source| {
                Rpc3Error::Io {
                    path: path.to_path_buf(),
                    source,
                }
            })?;
        Self::parse(&bytes, path)
    }

    /// Parses a file's bytes (`path` names it in messages).
    pub fn parse(bytes: &[u8], path: &Path) -> Result<Self, Rpc3Error> {
        let path = path.to_path_buf();
        let record = |index: usize| -> Option<(String, String)> {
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
        };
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
            let (k, v) = record(i).ok_or_else(|| cut(i, key))?;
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
            let (k, v) = record(i).ok_or_else(|| cut(i, "?"))?;
            if k.is_empty() {
                return Err(Rpc3Error::Header {
                    path: path.clone(),
                    block: i / 4 + 1,
                    record: i % 4 + 1,
                    keyword: String::new(),
                    problem: format!(
                        "an empty keyword among the {params} parameters the header announces"
                    ),
                });
            }
            if !k.is_ascii() || !v.is_ascii() {
                return Err(Rpc3Error::Header {
                    path: path.clone(),
                    block: i / 4 + 1,
                    record: i % 4 + 1,
                    keyword: k,
                    problem: "not ASCII text".into(),
                });
            }
            header.records.push((k, v, i));
        }
        let header_bytes = blocks.saturating_mul(BLOCK);
        if bytes.len() < header_bytes {
            return Err(cut(params.min(blocks.saturating_mul(4) - 1), "(padding)"));
        }
        let (format, _) = header.find("FORMAT").expect("read first");
        let big_endian = match format {
            "BINARY_IEEE_LITTLE_END" | "BINARY" => false,
            "BINARY_IEEE_BIG_END" => true,
            other => {
                return Err(header.at(
                    0,
                    format!("'{other}' is not a binary format read here (BINARY_IEEE_LITTLE_END, BINARY_IEEE_BIG_END, BINARY)"),
                ));
            }
        };
        if let Some((t, i)) = header.find("FILE_TYPE")
            && t != "TIME_HISTORY"
        {
            return Err(header.at(i, format!("'{t}': only TIME_HISTORY files are read")));
        }
        let time_type = match header.find("TIME_TYPE") {
            None => TimeType::Response,
            Some((t, i)) => TimeType::parse(t).ok_or_else(|| {
                header.at(
                    i,
                    format!("'{t}' is not DRIVE, RESPONSE, MULT_DRIVE or MULT_RESP"),
                )
            })?,
        };
        let data_type = match header.find("DATA_TYPE") {
            None | Some(("SHORT_INTEGER", _)) => DataType::ShortInteger,
            Some(("FLOATING_POINT", _)) => DataType::FloatingPoint,
            Some((t, i)) => {
                return Err(header.at(i, format!("'{t}' is not SHORT_INTEGER or FLOATING_POINT")));
            }
        };
        let channels = header.required_integer("CHANNELS", 1)?;
        let delta_t_s = header
            .real("DELTA_T")?
            .ok_or_else(|| header.missing("DELTA_T"))?;
        if delta_t_s <= 0.0 {
            let (_, i) = header.find("DELTA_T").expect("found");
            return Err(header.at(i, format!("{delta_t_s} s must be positive")));
        }
        let per_frame = header.required_integer("PTS_PER_FRAME", 1)?;
        let per_group = header.required_integer("PTS_PER_GROUP", 1)?;
        if per_group % per_frame != 0 {
            let (_, i) = header.find("PTS_PER_GROUP").expect("found");
            return Err(header.at(
                i,
                format!("{per_group} is not a whole number of frames of {per_frame} samples"),
            ));
        }
        let frames = header.required_integer("FRAMES", 0)?;
        let frames_per_group = per_group / per_frame;
        let groups = frames.div_ceil(frames_per_group);
        let size = match data_type {
            DataType::ShortInteger => 2,
            DataType::FloatingPoint => 4,
        };
        // Every size from the header in checked arithmetic; the samples are allocated only
        // once the file's size is known to be the header's.
        let data_bytes = groups
            .checked_mul(per_group)
            .and_then(|n| n.checked_mul(channels))
            .and_then(|n| n.checked_mul(size));
        let Some(expected) = data_bytes.and_then(|n| n.checked_add(header_bytes)) else {
            let (_, i) = header.find("FRAMES").expect("found");
            return Err(header.at(
                i,
                format!(
                    "{frames} frames of {per_frame} samples in {channels} channels of {size}-byte samples are more than 2^64 bytes, and the file has {}: are FRAMES, PTS_PER_FRAME, PTS_PER_GROUP and CHANNELS right?",
                    bytes.len()
                ),
            ));
        };
        let mut samples = frames * per_frame;
        if let Some(n) = header.integer("SAMPLES")? {
            if n < 0 || n as usize > samples {
                let (_, i) = header.find("SAMPLES").expect("found");
                return Err(header.at(
                    i,
                    format!("{n} is not within the {samples} samples of the frames"),
                ));
            }
            samples = n as usize;
        }
        // Checked for a number; the values are raw x scale whatever the full scale.
        header.real("INT_FULL_SCALE")?;
        if bytes.len() != expected {
            return Err(Rpc3Error::Size {
                path,
                actual: bytes.len(),
                expected,
                header_bytes,
                channels,
                groups,
                pts_per_group: per_group,
                bytes_per_sample: size,
            });
        }
        let mut out = Vec::with_capacity(channels);
        for c in 1..=channels {
            let name = header
                .find(&format!("DESC.CHAN_{c}"))
                .map(|(v, _)| v.to_string())
                .unwrap_or_else(|| format!("CHAN_{c}"));
            let unit = header
                .find(&format!("UNITS.CHAN_{c}"))
                .map(|(v, _)| v.to_string())
                .unwrap_or_default();
            if let Some(first) = out.iter().position(|o: &Channel| o.name == name) {
                let i = [c, first + 1]
                    .iter()
                    .find_map(|n| header.find(&format!("DESC.CHAN_{n}")))
                    .map_or(2, |(_, i)| i);
                return Err(header.at(
                    i,
                    format!(
                        "channels {} and {c} have the same description '{name}': a channel must be named once (plates and targets are found by it)",
                        first + 1
                    ),
                ));
            }
            let key = format!("SCALE.CHAN_{c}");
            let scale = match (data_type, header.real(&key)?) {
                (DataType::FloatingPoint, None) => 1.0,
                (DataType::ShortInteger, None) => return Err(header.missing(&key)),
                (_, Some(s)) => {
                    let (_, i) = header.find(&key).expect("found");
                    if s == 0.0 {
                        return Err(header.at(i, "a scale of zero: every value would be 0".into()));
                    }
                    if s < 0.0 {
                        return Err(header.at(
                            i,
                            format!("a negative scale ({s}) would turn the channel upside down: RPC III scales are positive"),
                        ));
                    }
                    s
                }
            };
            let mut values = Vec::with_capacity(samples);
            for k in 0..samples {
                let (g, j) = (k / per_group, k % per_group);
                let at = header_bytes + ((g * channels + (c - 1)) * per_group + j) * size;
                let b = &bytes[at..at + size];
                let v = match (data_type, big_endian) {
                    (DataType::ShortInteger, false) => {
                        i16::from_le_bytes([b[0], b[1]]) as f64 * scale
                    }
                    (DataType::ShortInteger, true) => {
                        i16::from_be_bytes([b[0], b[1]]) as f64 * scale
                    }
                    (DataType::FloatingPoint, false) => {
                        f32::from_le_bytes([b[0], b[1], b[2], b[3]]) as f64 * scale
                    }
                    (DataType::FloatingPoint, true) => {
                        f32::from_be_bytes([b[0], b[1], b[2], b[3]]) as f64 * scale
                    }
                };
                let absurd = data_type == DataType::FloatingPoint
                    && (!v.is_finite() || v.abs() > MAX_PLAUSIBLE_FLOAT);
                if absurd
                    && let Some(other_max) = other_byte_order(
                        bytes,
                        |k| {
                            let (g, j) = (k / per_group, k % per_group);
                            header_bytes + ((g * channels + (c - 1)) * per_group + j) * size
                        },
                        samples,
                        big_endian,
                        scale,
                    )
                {
                    return Err(Rpc3Error::ByteOrder {
                        path,
                        channel: c,
                        problem: format!(
                            "('{name}'), sample {k}: {v:e} read in the byte order of FORMAT = {format}, while in the other byte order every sample of the channel is within {other_max:.4e}"
                        ),
                    });
                }
                if !v.is_finite() {
                    return Err(Rpc3Error::Value {
                        path,
                        channel: c,
                        name,
                        sample: k,
                        value: v,
                    });
                }
                values.push(v);
            }
            out.push(Channel { name, unit, values });
        }
        Ok(Rpc3 {
            delta_t_s,
            time_type,
            channels: out,
        })
    }

    /// The file's bytes, little-endian, with the data as `data_type` (short integers with
    /// each channel's scale at its largest magnitude over [`INT_FULL_SCALE`]).
    pub fn to_bytes(&self, data_type: DataType) -> Result<Vec<u8>, Rpc3Error> {
        let n = self.channels.first().map_or(0, |c| c.values.len());
        if self.channels.is_empty() {
            return Err(Rpc3Error::Write("no channel to write".into()));
        }
        if let Some(c) = self.channels.iter().find(|c| c.values.len() != n) {
            return Err(Rpc3Error::Write(format!(
                "channel '{}' has {} samples, the first {n}",
                c.name,
                c.values.len()
            )));
        }
        if !(self.delta_t_s.is_finite() && self.delta_t_s > 0.0) {
            return Err(Rpc3Error::Write(format!(
                "DELTA_T {} s must be positive",
                self.delta_t_s
            )));
        }
        for (i, c) in self.channels.iter().enumerate() {
            if let Some((k, v)) = c.values.iter().enumerate().find(|(_, v)| !v.is_finite()) {
                return Err(Rpc3Error::Write(format!(
                    "channel {} ('{}'), sample {k}: {v} is not a finite number",
                    i + 1,
                    c.name
                )));
            }
            for (what, text) in [("description", &c.name), ("unit", &c.unit)] {
                if !text.is_ascii() || text.len() > RECORD - KEY || text.contains('\0') {
                    return Err(Rpc3Error::Write(format!(
                        "channel {}'s {what} '{text}' is not ASCII text of at most 96 bytes",
                        i + 1
                    )));
                }
            }
        }
        let frames = n.div_ceil(PTS_PER_FRAME).max(1);
        let groups = frames.div_ceil(PTS_PER_GROUP / PTS_PER_FRAME);
        let real = |v: f64| format!("{v:.9e}");
        let peak = |c: &Channel| c.values.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let scales: Vec<f64> = self
            .channels
            .iter()
            .map(|c| match data_type {
                DataType::FloatingPoint => 1.0,
                DataType::ShortInteger => {
                    let p = peak(c);
                    if p > 0.0 { p / INT_FULL_SCALE } else { 1.0 }
                }
            })
            .collect();
        let mut params: Vec<(String, String)> = vec![
            ("FILE_TYPE".into(), "TIME_HISTORY".into()),
            ("TIME_TYPE".into(), self.time_type.as_str().into()),
            (
                "DATA_TYPE".into(),
                match data_type {
                    DataType::ShortInteger => "SHORT_INTEGER",
                    DataType::FloatingPoint => "FLOATING_POINT",
                }
                .into(),
            ),
            ("CHANNELS".into(), self.channels.len().to_string()),
            ("DELTA_T".into(), real(self.delta_t_s)),
            ("PTS_PER_FRAME".into(), PTS_PER_FRAME.to_string()),
            ("PTS_PER_GROUP".into(), PTS_PER_GROUP.to_string()),
            ("FRAMES".into(), frames.to_string()),
            ("SAMPLES".into(), n.to_string()),
            ("HALF_FRAMES".into(), "0".into()),
            ("REPEATS".into(), "1".into()),
            ("INT_FULL_SCALE".into(), (INT_FULL_SCALE as i64).to_string()),
            ("BYPASS_FILTER".into(), "0".into()),
            ("PARTITIONS".into(), "1".into()),
            ("PART.CHAN_1".into(), "1".into()),
            ("PART.NCHAN_1".into(), self.channels.len().to_string()),
            (
                "OPERATION".into(),
                format!("truckride {}", env!("CARGO_PKG_VERSION")),
            ),
        ];
        for (i, c) in self.channels.iter().enumerate() {
            let k = i + 1;
            let (lo, hi) = c
                .values
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
                    (a.min(*v), b.max(*v))
                });
            params.push((format!("DESC.CHAN_{k}"), c.name.clone()));
            params.push((format!("UNITS.CHAN_{k}"), c.unit.clone()));
            params.push((format!("SCALE.CHAN_{k}"), real(scales[i])));
            params.push((format!("LOWER_LIMIT.CHAN_{k}"), real(lo.min(0.0))));
            params.push((format!("UPPER_LIMIT.CHAN_{k}"), real(hi.max(0.0))));
            params.push((format!("MAP.CHAN_{k}"), k.to_string()));
        }
        let count = params.len() + 3;
        let blocks = count.div_ceil(4);
        let mut all: Vec<(String, String)> = vec![
            ("FORMAT".into(), "BINARY_IEEE_LITTLE_END".into()),
            ("NUM_HEADER_BLOCKS".into(), blocks.to_string()),
            ("NUM_PARAMS".into(), count.to_string()),
        ];
        all.extend(params);
        let mut out =
            Vec::with_capacity(blocks * BLOCK + groups * PTS_PER_GROUP * self.channels.len() * 4);
        for (k, v) in &all {
            let mut r = [0u8; RECORD];
            r[..k.len()].copy_from_slice(k.as_bytes());
            r[KEY..KEY + v.len()].copy_from_slice(v.as_bytes());
            out.extend_from_slice(&r);
        }
        out.resize(blocks * BLOCK, 0);
        for g in 0..groups {
            for (i, c) in self.channels.iter().enumerate() {
                for j in 0..PTS_PER_GROUP {
                    let k = g * PTS_PER_GROUP + j;
                    let v = c.values.get(k).or(c.values.last()).copied().unwrap_or(0.0);
                    match data_type {
                        DataType::FloatingPoint => out.extend_from_slice(&(v as f32).to_le_bytes()),
                        DataType::ShortInteger => {
                            let q = (v / scales[i])
                                .round()
                                .clamp(-INT_FULL_SCALE, INT_FULL_SCALE);
                            out.extend_from_slice(&(q as i16).to_le_bytes());
                        }
                    }
                }
            }
        }
        Ok(out)
    }

    /// A channel by its description.
    pub fn channel(&self, name: &str) -> Option<&Channel> {
        self.channels.iter().find(|c| c.name == name)
    }

    /// Whether a path names an RPC III file by its extension (`.rsp`, `.drv`, `.tim`,
    /// `.rpc`).
    pub fn is_rpc3_path(path: &Path) -> bool {
        path.extension().and_then(|e| e.to_str()).is_some_and(|e| {
            ["rsp", "drv", "tim", "rpc", "rpc3"].contains(&e.to_ascii_lowercase().as_str())
        })
    }
}

/// The factor that takes a unit to metres (`m`, `mm`, `cm`, `in`), m/s^2 (`m/s^2`,
/// `mm/s^2`, `g`) or leaves a unit-less value alone; `None` for a unit not known here.
pub fn si_factor(unit: &str) -> Option<f64> {
    let u = unit.trim().to_ascii_lowercase().replace(['²', ' '], "2");
    Some(match u.as_str() {
        "m" | "m/s" | "m/s^2" | "m/s2" | "n" | "rad" | "" => 1.0,
        "mm" | "mm/s" | "mm/s^2" | "mm/s2" => 1e-3,
        "cm" => 1e-2,
        "in" | "inch" => 0.0254,
        "g" => 9.80665,
        "kn" => 1e3,
        _ => return None,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample() -> Rpc3 {
        Rpc3 {
            delta_t_s: 0.002,
            time_type: TimeType::Drive,
            channels: vec![
                Channel {
                    name: "front_left".into(),
                    unit: "m".into(),
                    values: (0..3000).map(|i| 0.01 * (i as f64 * 0.01).sin()).collect(),
                },
                Channel {
                    name: "front_right".into(),
                    unit: "m".into(),
                    values: (0..3000)
                        .map(|i| -0.02 * (i as f64 * 0.013).cos())
                        .collect(),
                },
            ],
        }
    }

    #[test]
    fn floating_point_round_trips_exactly_to_float32() {
        let f = sample();
        let bytes = f.to_bytes(DataType::FloatingPoint).unwrap();
        let back = Rpc3::parse(&bytes, Path::new("x.drv")).unwrap();
        assert_eq!(back.delta_t_s, 0.002);
        assert_eq!(back.time_type, TimeType::Drive);
        for (a, b) in f.channels.iter().zip(&back.channels) {
            assert_eq!(a.name, b.name);
            assert_eq!(a.values.len(), b.values.len());
            for (x, y) in a.values.iter().zip(&b.values) {
                assert_eq!(*x as f32 as f64, *y);
            }
        }
    }

    #[test]
    fn short_integers_round_trip_within_one_count() {
        let f = sample();
        let bytes = f.to_bytes(DataType::ShortInteger).unwrap();
        let back = Rpc3::parse(&bytes, Path::new("x.rsp")).unwrap();
        for (a, b) in f.channels.iter().zip(&back.channels) {
            let peak = a.values.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            let count = peak / INT_FULL_SCALE;
            for (x, y) in a.values.iter().zip(&b.values) {
                assert!((x - y).abs() <= count, "{x} {y} {count}");
            }
        }
    }
}
