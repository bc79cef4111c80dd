//! Replay of plate motions from a CSV file (a header row, a time column `t` or `time_s`
//! and one column per plate, `front_left`, `front_right`, `rear_left`, `rear_right`, in m)
//! or from an MTS RPC III file (a drive file: its channels mapped to the plates by their
//! descriptions or by a table, their units converted to m). Linear interpolation between
//! samples; the velocity is the slope of the segment; before the first and after the last
//! sample the plates hold still.

use std::path::{Path, PathBuf};

use super::{ExcitationError, PlateMotion};
use crate::table::Table;
use crate::vehicle::Plate;

/// A channel of an RPC III file, by description or by number (from 1).
#[derive(Debug, Clone, PartialEq, Eq, serde::Deserialize)]
#[serde(untagged)]
pub enum ChannelRef {
    /// The channel's description (`DESC.CHAN_n`).
    Name(String),
    /// Its number, from 1.
    Number(usize),
}

/// A table of plate displacements over time.
#[derive(Debug, Clone, PartialEq)]
pub struct Replay {
    /// The file it was read from.
    pub path: PathBuf,
    /// Times, s, strictly increasing.
    pub time_s: Vec<f64>,
    /// Displacements of the four plates per row, m.
    pub displacement_m: Vec<[f64; 4]>,
}

impl Replay {
    /// Reads and checks a replay file.
    pub fn read(path: &Path) -> Result<Self, ExcitationError> {
        let mut table = Table::open(path)?;
        let find = |names: &[&str]| table.headers().iter().position(|h| names.contains(&h));
        let t_col = find(&["t", "time_s"]).ok_or_else(|| {
            table.error(
                Some(1),
                None,
                "no time column: name it 't' or 'time_s'".into(),
            )
        })?;
        let mut plate_cols = [0usize; 4];
        for p in Plate::ALL {
            plate_cols[p.index()] = find(&[p.as_str()]).ok_or_else(|| {
                table.error(
                    Some(1),
                    None,
                    format!(
                        "no column '{}'; the columns must be t, front_left, front_right, rear_left, rear_right",
                        p.as_str()
                    ),
                )
            })?;
        }
        let mut time_s = Vec::new();
        let mut displacement_m = Vec::new();
        while table.next_row()? {
            let t = table.number(t_col)?;
            if let Some(&prev) = time_s.last()
                && t <= prev
            {
                return Err(table
                    .cell_error(
                        t_col,
                        format!("time {t} s does not increase (previous row: {prev} s)"),
                    )
                    .into());
            }
            let mut row = [0.0; 4];
            for (k, c) in plate_cols.iter().enumerate() {
                row[k] = table.number(*c)?;
            }
            time_s.push(t);
            displacement_m.push(row);
        }
        if time_s.len() < 2 {
            return Err(table
                .error(
                    Some(table.line()),
                    None,
                    format!(
                        "the file ends after {} row(s) of data: a replay needs at least two rows",
                        time_s.len()
                    ),
                )
                .into());
        }
        Ok(Replay {
            path: path.to_path_buf(),
            time_s,
            displacement_m,
        })
    }

    /// Reads an RPC III file: each plate's channel (by `map`, else the channel whose
    /// description is the plate's name), in a length unit (m, mm, cm, in).
    pub fn read_rpc3(
        path: &Path,
        map: &std::collections::BTreeMap<Plate, ChannelRef>,
    ) -> Result<Self, ExcitationError> {
        let file = crate::rpc3::Rpc3::read(path)?;
        let bad = |problem: String| ExcitationError::Rpc3Mapping {
            path: path.to_path_buf(),
            problem,
        };
        let names = || {
            file.channels
                .iter()
                .enumerate()
                .map(|(i, c)| format!("{} '{}'", i + 1, c.name))
                .collect::<Vec<_>>()
                .join(", ")
        };
        let mut columns: Vec<Vec<f64>> = Vec::with_capacity(4);
        for p in Plate::ALL {
            let (index, how) = match map.get(&p) {
                Some(ChannelRef::Number(n)) => {
                    if *n == 0 || *n > file.channels.len() {
                        return Err(bad(format!(
                            "plate {}: channel {n} is not among its {} channels ({})",
                            p.as_str(),
                            file.channels.len(),
                            names()
                        )));
                    }
                    (*n - 1, format!("channel {n}"))
                }
                Some(ChannelRef::Name(name)) => (
                    file.channels.iter().position(|c| &c.name == name).ok_or_else(|| {
                        bad(format!(
                            "plate {}: no channel '{name}' (its channels: {})",
                            p.as_str(),
                            names()
                        ))
                    })?,
                    format!("channel '{name}'"),
                ),
                None => (
                    file.channels
                        .iter()
                        .position(|c| c.name.eq_ignore_ascii_case(p.as_str()))
                        .ok_or_else(|| {
                            bad(format!(
                                "no channel is described '{}' (its channels: {}): map the plates with [excitation] channels = {{ {} = \"...\" }}",
                                p.as_str(),
                                names(),
                                p.as_str()
                            ))
                        })?,
                    format!("channel '{}'", p.as_str()),
                ),
            };
            let c = &file.channels[index];
            let factor = crate::rpc3::si_factor(&c.unit)
                .filter(|_| {
                    ["m", "mm", "cm", "in", "inch", ""]
                        .contains(&c.unit.trim().to_ascii_lowercase().as_str())
                })
                .ok_or_else(|| {
                    bad(format!(
                        "plate {}: {how} is in '{}', not a length (m, mm, cm, in)",
                        p.as_str(),
                        c.unit
                    ))
                })?;
            columns.push(c.values.iter().map(|v| v * factor).collect());
        }
        let n = columns[0].len();
        if n < 2 {
            return Err(bad(format!("{n} sample(s): a replay needs at least two")));
        }
        Ok(Replay {
            path: path.to_path_buf(),
            time_s: (0..n).map(|i| i as f64 * file.delta_t_s).collect(),
            displacement_m: (0..n)
                .map(|i| std::array::from_fn(|k| columns[k][i]))
                .collect(),
        })
    }

    /// Plate motions at `t_s`.
    pub fn at(&self, t_s: f64) -> [PlateMotion; 4] {
        let n = self.time_s.len();
        if t_s <= self.time_s[0] {
            return self.displacement_m[0].map(still);
        }
        if t_s >= self.time_s[n - 1] {
            return self.displacement_m[n - 1].map(still);
        }
        let j = self.time_s.partition_point(|&t| t <= t_s);
        let i = j - 1;
        let (t0, t1) = (self.time_s[i], self.time_s[j]);
        let u = (t_s - t0) / (t1 - t0);
        std::array::from_fn(|k| {
            let (a, b) = (self.displacement_m[i][k], self.displacement_m[j][k]);
            PlateMotion {
                displacement_m: a + u * (b - a),
                velocity_m_s: (b - a) / (t1 - t0),
            }
        })
    }

    /// Smallest interval between rows, s.
    ///
    /// The times carry round-off of their own size (a row at 40 000 s on a 2 ms grid is
    /// off by about 1e-12 s), so each difference is taken up to that round-off: an exact
    /// grid gives its own interval, not one a hair below it.
    pub fn min_interval_s(&self) -> f64 {
        let magnitude = self.time_s.iter().fold(0.0f64, |m, t| m.max(t.abs()));
        let round_off = 4.0 * f64::EPSILON * magnitude;
        self.time_s
            .windows(2)
            .map(|w| w[1] - w[0])
            .fold(f64::INFINITY, f64::min)
            + round_off
    }
}

fn still(z: f64) -> PlateMotion {
    PlateMotion {
        displacement_m: z,
        velocity_m_s: 0.0,
    }
}
