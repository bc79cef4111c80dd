//! Reading an RPC III file's data by its header: the layout (format, data type, channels,
//! frames and groups, every size in checked arithmetic against the file's), then each
//! channel's samples with its scale, a sample that is not a number or read in the wrong
//! byte order refused with its place.

use std::path::Path;

use super::header::{self, Header};
use super::{Channel, DataType, Rpc3, Rpc3Error, TimeType};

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

/// Where a file's samples are and how they are stored, as its header says.
struct Layout {
    big_endian: bool,
    format: String,
    time_type: TimeType,
    data_type: DataType,
    channels: usize,
    delta_t_s: f64,
    per_group: usize,
    samples: usize,
    size: usize,
    header_bytes: usize,
}

impl Layout {
    /// The offset of sample `k` of channel `c` (from 1), bytes.
    fn offset(&self, c: usize, k: usize) -> usize {
        let (g, j) = (k / self.per_group, k % self.per_group);
        self.header_bytes + ((g * self.channels + (c - 1)) * self.per_group + j) * self.size
    }

    /// The layout of a file whose header is `header`; its size must be the header's.
    fn of(header: &Header, bytes: &[u8], header_bytes: usize) -> Result<Self, Rpc3Error> {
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
        let size = match data_type {
            DataType::ShortInteger => 2,
            DataType::FloatingPoint => 4,
        };
        let layout = Layout {
            big_endian,
            format: format.to_string(),
            time_type,
            data_type,
            channels,
            delta_t_s,
            per_group: 0,
            samples: 0,
            size,
            header_bytes,
        };
        layout.sized(header, bytes)
    }

    /// The layout with its frames, groups and samples, every size from the header in
    /// checked arithmetic; the samples are allocated only once the file's size is known
    /// to be the header's.
    fn sized(mut self, header: &Header, bytes: &[u8]) -> Result<Self, Rpc3Error> {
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
        let groups = frames.div_ceil(per_group / per_frame);
        let (channels, size) = (self.channels, self.size);
        let data_bytes = groups
            .checked_mul(per_group)
            .and_then(|n| n.checked_mul(channels))
            .and_then(|n| n.checked_mul(size));
        let Some(expected) = data_bytes.and_then(|n| n.checked_add(self.header_bytes)) else {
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
                path: header.path.clone(),
                actual: bytes.len(),
                expected,
                header_bytes: self.header_bytes,
                channels,
                groups,
                pts_per_group: per_group,
                bytes_per_sample: size,
            });
        }
        self.per_group = per_group;
        self.samples = samples;
        Ok(self)
    }

    /// Sample `k` of channel `c` in the byte order of `big_endian`, times `scale`.
    fn sample(&self, bytes: &[u8], c: usize, k: usize, big_endian: bool, scale: f64) -> f64 {
        let at = self.offset(c, k);
        let b = &bytes[at..at + self.size];
        match (self.data_type, big_endian) {
            (DataType::ShortInteger, false) => i16::from_le_bytes([b[0], b[1]]) as f64 * scale,
            (DataType::ShortInteger, true) => i16::from_be_bytes([b[0], b[1]]) as f64 * scale,
            (DataType::FloatingPoint, false) => {
                f32::from_le_bytes([b[0], b[1], b[2], b[3]]) as f64 * scale
            }
            (DataType::FloatingPoint, true) => {
                f32::from_be_bytes([b[0], b[1], b[2], b[3]]) as f64 * scale
            }
        }
    }
}

/// Channel `c`'s description, unit and scale from the header: a description another
/// channel has, or a scale of zero or below, is refused with its record.
fn channel_keys(
    header: &Header,
    layout: &Layout,
    c: usize,
    before: &[Channel],
) -> Result<(String, String, f64), Rpc3Error> {
    let name = header
        .find(&format!("DESC.CHAN_{c}"))
        .map(|(v, _)| v.to_string())
        .unwrap_or_else(|| format!("CHAN_{c}"));
    let unit = header
        .find(&format!("UNITS.CHAN_{c}"))
        .map(|(v, _)| v.to_string())
        .unwrap_or_default();
    if let Some(first) = before.iter().position(|o| o.name == name) {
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
    let scale = match (layout.data_type, header.real(&key)?) {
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
    Ok((name, unit, scale))
}

/// Channel `c`'s samples: a float that is absurd in the header's byte order and
/// plausible in the other one is a mislabelled byte order; one that is not a number is
/// refused with its place.
fn channel_values(
    path: &Path,
    bytes: &[u8],
    layout: &Layout,
    c: usize,
    name: &str,
    scale: f64,
) -> Result<Vec<f64>, Rpc3Error> {
    let mut values = Vec::with_capacity(layout.samples);
    for k in 0..layout.samples {
        let v = layout.sample(bytes, c, k, layout.big_endian, scale);
        let absurd = layout.data_type == DataType::FloatingPoint
            && (!v.is_finite() || v.abs() > MAX_PLAUSIBLE_FLOAT);
        if absurd
            && let Some(other_max) = other_byte_order(
                bytes,
                |k| layout.offset(c, k),
                layout.samples,
                layout.big_endian,
                scale,
            )
        {
            return Err(Rpc3Error::ByteOrder {
                path: path.to_path_buf(),
                channel: c,
                problem: format!(
                    "('{name}'), sample {k}: {v:e} read in the byte order of FORMAT = {}, while in the other byte order every sample of the channel is within {other_max:.4e}",
                    layout.format
                ),
            });
        }
        if !v.is_finite() {
            return Err(Rpc3Error::Value {
                path: path.to_path_buf(),
                channel: c,
                name: name.to_string(),
                sample: k,
                value: v,
            });
        }
        values.push(v);
    }
    Ok(values)
}

impl Rpc3 {
    /// Parses a file's bytes (`path` names it in messages).
    pub fn parse(bytes: &[u8], path: &Path) -> Result<Self, Rpc3Error> {
        let (header, header_bytes) = header::read(bytes, path)?;
        let layout = Layout::of(&header, bytes, header_bytes)?;
        let mut out: Vec<Channel> = Vec::with_capacity(layout.channels);
        for c in 1..=layout.channels {
            let (name, unit, scale) = channel_keys(&header, &layout, c, &out)?;
            let values = channel_values(path, bytes, &layout, c, &name, scale)?;
            out.push(Channel { name, unit, values });
        }
        Ok(Rpc3 {
            delta_t_s: layout.delta_t_s,
            time_type: layout.time_type,
            channels: out,
        })
    }
}
