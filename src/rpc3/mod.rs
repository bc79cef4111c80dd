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

const BLOCK: usize = 512;
const RECORD: usize = 128;
const KEY: usize = 32;

mod header;
mod read;
mod write;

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
