//! Replay of plate motions from a CSV file (a header row, a time column `t` or `time_s`
//! and one column per plate of the truck, named as its plates are: `front_left`,
//! `front_right`, `rear_left`, `rear_right` for a two-axle truck, in m)
//! or from an MTS RPC III file (a drive file: its channels mapped to the plates by their
//! descriptions or by a table, their units converted to m). Linear interpolation between
//! samples; the velocity is the slope of the segment; before the first and after the last
//! sample the plates hold still.

use std::path::{Path, PathBuf};

use super::{ExcitationError, PlateMotion};
use crate::table::Table;
use crate::vehicle::{MAX_PLATES, PerPlate, Plates};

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
    /// Displacements of each plate per row, m (the entries past the plates 0).
    pub displacement_m: Vec<PerPlate<f64>>,
}

impl Replay {
    /// Reads and checks a replay file of a truck of `plates`.
    pub fn read(path: &Path, plates: &Plates) -> Result<Self, ExcitationError> {
        let mut table = Table::open(path)?;
        let find = |names: &[&str]| table.headers().iter().position(|h| names.contains(&h));
        let t_col = find(&["t", "time_s"]).ok_or_else(|| {
            table.error(
                Some(1),
                None,
                "no time column: name it 't' or 'time_s'".into(),
            )
        })?;
        let mut plate_cols = Vec::with_capacity(plates.len());
        for p in plates.iter() {
            let name = plates.name(p);
            plate_cols.push(find(&[name.as_str()]).ok_or_else(|| {
                table.error(
                    Some(1),
                    None,
                    format!(
                        "no column '{name}'; the columns must be t, {} (one per plate of the truck)",
                        plates.names().join(", ")
                    ),
                )
            })?);
        }
        // A plate's column this truck has no plate for: a replay of another rig's truck
        // (six columns on a four-poster), which would drop plates in silence.
        if let Some(other) = table.headers().iter().find(|h| {
            (h.ends_with("_left") || h.ends_with("_right")) && plates.by_name(h).is_none()
        }) {
            return Err(table
                .error(
                    Some(1),
                    None,
                    format!(
                        "column '{other}' is not a plate of this truck (its plates: {}): a replay for another truck's rig? Remove the column or run the truck it was made for",
                        plates.names().join(", ")
                    ),
                )
                .into());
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
            let mut row = [0.0; MAX_PLATES];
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
        map: &std::collections::BTreeMap<String, ChannelRef>,
        plates: &Plates,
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
        let mut columns: Vec<Vec<f64>> = Vec::with_capacity(plates.len());
        for p in plates.iter() {
            let plate = plates.name(p);
            let (index, how) = match map.get(&plate) {
                Some(ChannelRef::Number(n)) => {
                    if *n == 0 || *n > file.channels.len() {
                        return Err(bad(format!(
                            "plate {}: channel {n} is not among its {} channels ({})",
                            plate,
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
                            plate,
                            names()
                        ))
                    })?,
                    format!("channel '{name}'"),
                ),
                None => (
                    file.channels
                        .iter()
                        .position(|c| c.name.eq_ignore_ascii_case(&plate))
                        .ok_or_else(|| {
                            bad(format!(
                                "no channel is described '{}' (its channels: {}): map the plates with [excitation] channels = {{ {} = \"...\" }}",
                                plate,
                                names(),
                                plate
                            ))
                        })?,
                    format!("channel '{}'", plate),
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
                        plate, c.unit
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
                .map(|i| std::array::from_fn(|k| columns.get(k).map_or(0.0, |c| c[i])))
                .collect(),
        })
    }

    /// Plate motions at `t_s`, for a step that starts there: the segment the step spans.
    ///
    /// A `t_s` within round-off of a row's time is that row's, so that a step on the rows'
    /// grid (its time `n dt`, the row's a decimal read from the file: they differ in the
    /// last bits) starts at the row and takes the slope of the segment after it, not the
    /// one before; a step from the first row takes the first segment's slope.
    pub fn at(&self, t_s: f64) -> PerPlate<PlateMotion> {
        let n = self.time_s.len();
        let j = self.time_s.partition_point(|&t| t <= t_s);
        let j = if j < n && self.time_s[j] - t_s <= round_off_s(t_s, self.time_s[j]) {
            j + 1
        } else {
            j
        };
        if j == 0 {
            return self.displacement_m[0].map(still);
        }
        if j >= n {
            return self.displacement_m[n - 1].map(still);
        }
        let i = j - 1;
        let (t0, t1) = (self.time_s[i], self.time_s[j]);
        let u = ((t_s - t0) / (t1 - t0)).clamp(0.0, 1.0);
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

/// The round-off two times of about the size of `a` and `b` may carry from being
/// computed differently (a product `n dt`, a decimal read from a file): a few units in
/// their last place, s.
fn round_off_s(a: f64, b: f64) -> f64 {
    8.0 * f64::EPSILON * a.abs().max(b.abs())
}

fn still(z: f64) -> PlateMotion {
    PlateMotion {
        displacement_m: z,
        velocity_m_s: 0.0,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A replay whose every segment has its own slope, its times read as a file gives
    /// them (decimals, `0.006` is not `3.0 * 0.002`).
    fn zigzag(rows: usize, step_s: f64) -> Replay {
        let time_s: Vec<f64> = (0..rows)
            .map(|i| format!("{:.3}", i as f64 * step_s).parse().unwrap())
            .collect();
        let displacement_m = (0..rows)
            .map(|i| {
                let mut r = [0.0; MAX_PLATES];
                r[..4].copy_from_slice(&[(i * i) as f64 * 1e-4, -(i as f64) * 1e-3, 0.0, 1e-3]);
                r
            })
            .collect();
        Replay {
            path: PathBuf::from("zigzag.csv"),
            time_s,
            displacement_m,
        }
    }

    #[test]
    fn a_step_on_the_rows_grid_takes_the_slope_of_the_segment_it_spans() {
        let (rows, dt) = (2000, 0.002);
        let r = zigzag(rows, dt);
        // A run's step starts at the last one's time plus the step: a hair before the
        // row on a share of the steps, where the segment before would be picked (the
        // case the check is for).
        let start = |n: usize| {
            if n == 0 {
                0.0
            } else {
                (n - 1) as f64 * dt + dt
            }
        };
        let off_grid = (0..rows).filter(|&n| start(n) < r.time_s[n]).count();
        assert!(
            off_grid > rows / 10,
            "{off_grid} steps fall before their row"
        );
        for n in 0..rows - 1 {
            let m = r.at(start(n));
            // Segment n's slope of plate 0: ((n+1)^2 - n^2) 1e-4 / dt.
            let slope = (2 * n + 1) as f64 * 1e-4 / (r.time_s[n + 1] - r.time_s[n]);
            assert!(
                (m[0].velocity_m_s - slope).abs() <= 1e-9 * slope,
                "step {n}: {} m/s, the segment's {slope}",
                m[0].velocity_m_s
            );
            assert!(
                (m[0].displacement_m - r.displacement_m[n][0]).abs()
                    <= 1e-12 * (1.0 + r.displacement_m[n][0])
            );
        }
    }

    #[test]
    fn before_the_first_row_and_from_the_last_the_plates_hold_still() {
        let r = zigzag(10, 0.002);
        let before = r.at(-0.001);
        assert_eq!(before[1].velocity_m_s, 0.0);
        assert_eq!(before[0].displacement_m, 0.0);
        let last = r.at(r.time_s[9]);
        assert_eq!(last[1].velocity_m_s, 0.0);
        assert_eq!(last[1].displacement_m, r.displacement_m[9][1]);
        // Mid-segment: the segment's slope and the straight line.
        let mid = r.at(0.003);
        assert!((mid[1].velocity_m_s + 0.5).abs() < 1e-9);
        assert!((mid[1].displacement_m + 1.5e-3).abs() < 1e-15);
    }
}
