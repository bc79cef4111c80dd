//! The target of a drive-file iteration: response channels measured on the road (or made
//! by a run), from a CSV file (a time column `t` or `time_s` and one column per channel)
//! or an RPC III response file (channels by their descriptions), named as the run's CSV
//! names its channels (`multibody.front_axle.acceleration_m_s2`, or without the model).

use std::path::Path;

use super::super::StudyError;
use crate::rpc3::Rpc3;
use crate::table::Table;

/// Target channels sampled at one rate.
#[derive(Debug, Clone, PartialEq)]
pub struct Target {
    /// Sample interval, s.
    pub step_s: f64,
    /// Channels: the 3D truck's channel name (without `multibody.`) and its samples (SI).
    pub channels: Vec<(String, Vec<f64>)>,
}

/// The widest sample interval a target may have, s: its Nyquist frequency (25 Hz) must
/// hold the ride band the drive is iterated over (ISO 2631-1's Wk weights to 80 Hz).
pub const MAX_TARGET_STEP_S: f64 = 0.02;

/// Refuses a target sampled too coarsely for ride (times in ms read as s, most often).
fn check_sampling(path: &Path, step_s: f64) -> Result<(), StudyError> {
    if !(step_s.is_finite() && step_s > 0.0) {
        return Err(StudyError::Argument(format!(
            "{}: a sample interval of {step_s} s: the times must increase, in s",
            path.display()
        )));
    }
    if step_s > MAX_TARGET_STEP_S {
        return Err(StudyError::Argument(format!(
            "{}: samples {step_s} s apart (a Nyquist frequency of {} Hz) cannot hold the ride band: are the times in ms? (a target needs samples at most {MAX_TARGET_STEP_S} s apart)",
            path.display(),
            0.5 / step_s
        )));
    }
    Ok(())
}

impl Target {
    /// Reads a CSV or an RPC III file (by extension), keeping `wanted` channels (all
    /// but time when empty).
    pub fn read(path: &Path, wanted: &[String]) -> Result<Self, StudyError> {
        let mut t = if Rpc3::is_rpc3_path(path) {
            let f = Rpc3::read(path).map_err(|e| StudyError::Argument(e.to_string()))?;
            let mut channels = Vec::new();
            for c in &f.channels {
                let factor = crate::rpc3::si_factor(&c.unit).ok_or_else(|| {
                    StudyError::Argument(format!(
                        "{}: channel '{}' is in '{}', a unit not converted here",
                        path.display(),
                        c.name,
                        c.unit
                    ))
                })?;
                channels.push((
                    c.name.clone(),
                    c.values.iter().map(|v| v * factor).collect(),
                ));
            }
            Target {
                step_s: f.delta_t_s,
                channels,
            }
        } else {
            Self::read_csv(path)?
        };
        let written: Vec<String> = t.channels.iter().map(|c| c.0.clone()).collect();
        for (name, _) in &mut t.channels {
            if let Some(rest) = name.strip_prefix("multibody.") {
                *name = rest.to_string();
            }
        }
        // `multibody.X` and `X` are one channel of the 3D truck: given twice, which is
        // the target is not for the tool to guess.
        for (i, (name, _)) in t.channels.iter().enumerate() {
            if let Some(j) = t.channels[..i].iter().position(|(n, _)| n == name) {
                return Err(StudyError::Argument(format!(
                    "{}: columns '{}' and '{}' are one channel (the 3D truck's {name}): give it once",
                    path.display(),
                    written[j],
                    written[i]
                )));
            }
        }
        check_sampling(path, t.step_s)?;
        if !wanted.is_empty() {
            let mut kept = Vec::new();
            for w in wanted {
                let w = w.strip_prefix("multibody.").unwrap_or(w);
                let c = t.channels.iter().find(|(n, _)| n == w).ok_or_else(|| {
                    StudyError::Argument(format!(
                        "--channels: '{w}' is not in {} (its channels: {})",
                        path.display(),
                        t.channels
                            .iter()
                            .map(|c| c.0.as_str())
                            .collect::<Vec<_>>()
                            .join(", ")
                    ))
                })?;
                kept.push(c.clone());
            }
            t.channels = kept;
        }
        if t.channels.is_empty() {
            return Err(StudyError::Argument(format!(
                "{}: no target channel",
                path.display()
            )));
        }
        // A channel that is zero throughout is no target: any drive would "converge" to
        // it with an error of 0 / 0.
        if let Some((name, _)) = t.channels.iter().find(|(_, v)| v.iter().all(|x| *x == 0.0)) {
            return Err(StudyError::Argument(format!(
                "{}: target channel '{name}' is zero throughout: there is nothing to iterate to (leave it out with --channels)",
                path.display()
            )));
        }
        Ok(t)
    }

    fn read_csv(path: &Path) -> Result<Self, StudyError> {
        let table_error = |e: crate::table::TableError| StudyError::Argument(e.to_string());
        let mut table = Table::open(path).map_err(table_error)?;
        let headers: Vec<String> = table.headers().iter().map(|h| h.to_string()).collect();
        let t_col = headers
            .iter()
            .position(|h| h == "t" || h == "time_s")
            .ok_or_else(|| {
                table_error(table.error(
                    Some(1),
                    None,
                    "no time column: name it 't' or 'time_s'".into(),
                ))
            })?;
        let mut time = Vec::new();
        let mut columns: Vec<Vec<f64>> = vec![Vec::new(); headers.len()];
        while table.next_row().map_err(table_error)? {
            for (c, col) in columns.iter_mut().enumerate() {
                col.push(table.number(c).map_err(table_error)?);
            }
            time.push(columns[t_col][columns[t_col].len() - 1]);
        }
        if time.len() < 16 {
            return Err(StudyError::Argument(format!(
                "{}: {} rows: a target needs at least 16 samples",
                path.display(),
                time.len()
            )));
        }
        let step = (time[time.len() - 1] - time[0]) / (time.len() - 1) as f64;
        if let Some((i, w)) = time.windows(2).enumerate().find(|(_, w)| w[1] <= w[0]) {
            return Err(StudyError::Argument(format!(
                "{}: the time column does not increase: {} s then {} s at row {} (times must increase, in s)",
                path.display(),
                w[0],
                w[1],
                i + 2
            )));
        }
        if let Some((i, w)) = time
            .windows(2)
            .enumerate()
            .find(|(_, w)| ((w[1] - w[0]) / step - 1.0).abs() > 1e-3)
        {
            return Err(StudyError::Argument(format!(
                "{}: the samples must be equally spaced: {} s to {} s after row {} (the mean step is {step} s)",
                path.display(),
                w[0],
                w[1],
                i + 1
            )));
        }
        Ok(Target {
            step_s: step,
            channels: headers
                .into_iter()
                .zip(columns)
                .enumerate()
                .filter(|(c, _)| *c != t_col)
                .map(|(_, x)| x)
                .collect(),
        })
    }

    /// Samples per channel.
    pub fn len(&self) -> usize {
        self.channels.first().map_or(0, |c| c.1.len())
    }

    /// Whether it has no samples.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}
