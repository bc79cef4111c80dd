//! Writing an RPC III file: its header records (the channels' descriptions, units, scales
//! and limits) and its data in groups, little-endian, as float32 or short integers with a
//! scale per channel.

use super::{
    BLOCK, Channel, DataType, INT_FULL_SCALE, KEY, PTS_PER_FRAME, PTS_PER_GROUP, RECORD, Rpc3,
    Rpc3Error,
};

impl Rpc3 {
    /// Refuses what a file cannot hold: no channel, channels of different lengths, a
    /// step that is not positive, a value that is not a number, a description or unit
    /// that is not short ASCII.
    fn check_writable(&self) -> Result<usize, Rpc3Error> {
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
        Ok(n)
    }

    /// The header's records after the first three, for `n` samples per channel.
    fn parameters(&self, data_type: DataType, n: usize, scales: &[f64]) -> Vec<(String, String)> {
        let frames = n.div_ceil(PTS_PER_FRAME).max(1);
        let real = |v: f64| format!("{v:.9e}");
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
        params
    }

    /// The file's bytes, little-endian, with the data as `data_type` (short integers with
    /// each channel's scale at its largest magnitude over [`INT_FULL_SCALE`]).
    pub fn to_bytes(&self, data_type: DataType) -> Result<Vec<u8>, Rpc3Error> {
        let n = self.check_writable()?;
        let frames = n.div_ceil(PTS_PER_FRAME).max(1);
        let groups = frames.div_ceil(PTS_PER_GROUP / PTS_PER_FRAME);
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
        let params = self.parameters(data_type, n, &scales);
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
}
