//! Measured accelerations from a CSV file (a header row; a time column or a given rate),
//! evaluated channel by channel in one streaming pass.

use std::collections::BTreeMap;
use std::path::PathBuf;

use serde::Serialize;

use super::bands::{ComfortBand, comfort_bands};
use super::meter::{AxisMeter, AxisResult};
use super::weighting::Weighting;
use super::{Axis, ComfortError, seat_transmissibility, vibration_total_value};
use crate::table::{Table, TableError};

/// How far the time step may vary from the first one, relative.
pub const MAX_STEP_VARIATION: f64 = 0.01;

/// One channel to evaluate.
#[derive(Debug, Clone, PartialEq)]
pub struct ChannelSpec {
    /// Column name.
    pub column: String,
    /// Weighting.
    pub weighting: Weighting,
    /// The seat axis it measures, if known (for the vibration total value).
    pub axis: Option<Axis>,
}

/// What to read.
#[derive(Debug, Clone, PartialEq)]
pub struct MeasuredInput {
    /// The CSV file.
    pub path: PathBuf,
    /// Name of the time column (s); ignored when `rate_hz` is given.
    pub time_column: String,
    /// Sample rate, Hz, when the file has no time column.
    pub rate_hz: Option<f64>,
    /// Channels (empty: every column but the time column, weighting by axis name).
    pub channels: Vec<ChannelSpec>,
    /// A floor column for SEAT: paired with the first channel of the same axis (by
    /// name), else with the first channel, and weighted as that channel.
    pub floor_column: Option<String>,
}

/// SEAT of a seat channel on the floor channel.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SeatResult {
    /// The seat channel.
    pub seat_column: String,
    /// The floor channel.
    pub floor_column: String,
    /// a_w of the floor with the seat channel's weighting, m/s^2.
    pub floor_a_w_m_s2: f64,
    /// SEAT = a_w(seat) / a_w(floor).
    pub seat: f64,
}

/// The evaluation of a measured file.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MeasuredReport {
    /// The file.
    pub file: String,
    /// Sample rate, Hz.
    pub sample_rate_hz: f64,
    /// Samples per channel.
    pub samples: u64,
    /// Duration, s.
    pub duration_s: f64,
    /// Per channel.
    pub axes: BTreeMap<String, AxisResult>,
    /// Vibration total value for comfort (seat surface, k = 1), when several axes are
    /// known, m/s^2.
    pub a_v_m_s2: Option<f64>,
    /// Comfort reaction bands of a_v.
    pub a_v_comfort: Option<Vec<ComfortBand>>,
    /// Health: the highest k a_w of the axes (k = 1.4 for x and y), m/s^2.
    pub health_highest_axis_m_s2: Option<f64>,
    /// SEAT, when a floor column was given.
    pub seat: Option<SeatResult>,
    /// Legal but implausible data (a spike, values in another unit, too short a record).
    pub warnings: Vec<String>,
}

/// The axis a channel name suggests: a name that is, or ends in, `x`, `y` or `z`
/// (`z`, `az`, `seat_z`, `acc.z`), case-insensitive.
pub fn axis_of(name: &str) -> Option<Axis> {
    let lower = name.trim().to_ascii_lowercase();
    let last = lower
        .rsplit(|c: char| !c.is_ascii_alphanumeric())
        .find(|s| !s.is_empty())?;
    match last.chars().last()? {
        'x' => Some(Axis::X),
        'y' => Some(Axis::Y),
        'z' => Some(Axis::Z),
        _ => None,
    }
}

/// The columns a measured file is evaluated by: the time (none with `--rate`), the
/// channels and their places, the floor's, and which channel the floor's is the seat of.
struct Columns {
    time: Option<usize>,
    channels: Vec<ChannelSpec>,
    idx: Vec<usize>,
    floor: Option<usize>,
    seat_channel: usize,
}

impl Columns {
    fn of(input: &MeasuredInput, headers: &csv::StringRecord) -> Result<Self, ComfortError> {
        let path = &input.path;
        let err = |line: Option<u64>, column: Option<&str>, problem: String| {
            ComfortError::from(TableError::new(path, line, column, problem))
        };
        let col = |name: &str| -> Result<usize, ComfortError> {
            headers.iter().position(|h| h == name).ok_or_else(|| {
                err(
                    Some(1),
                    Some(name),
                    format!(
                        "no such column; the columns are: {}",
                        headers.iter().collect::<Vec<_>>().join(", ")
                    ),
                )
            })
        };
        let time = match input.rate_hz {
            Some(r) if !(r.is_finite() && r > 0.0) => {
                return Err(ComfortError::Argument(format!(
                    "--rate {r}: must be positive and finite"
                )));
            }
            Some(_) => None,
            None => Some(col(&input.time_column)?),
        };
        let channels: Vec<ChannelSpec> = if input.channels.is_empty() {
            headers
                .iter()
                .enumerate()
                .filter(|(i, h)| Some(*i) != time && Some(*h) != input.floor_column.as_deref())
                .map(|(_, h)| {
                    let axis = axis_of(h).ok_or_else(|| {
                        err(
                            Some(1),
                            Some(h),
                            "cannot tell its axis from its name; give --column and --weighting"
                                .into(),
                        )
                    })?;
                    Ok(ChannelSpec {
                        column: h.to_string(),
                        weighting: axis.seat_weighting(),
                        axis: Some(axis),
                    })
                })
                .collect::<Result<_, ComfortError>>()?
        } else {
            input.channels.clone()
        };
        if channels.is_empty() {
            return Err(err(
                Some(1),
                None,
                "no acceleration column to evaluate".into(),
            ));
        }
        let idx: Vec<usize> = channels
            .iter()
            .map(|c| col(&c.column))
            .collect::<Result<_, _>>()?;
        let floor = input.floor_column.as_deref().map(col).transpose()?;
        let floor_axis = input.floor_column.as_deref().and_then(axis_of);
        let seat_channel = channels
            .iter()
            .position(|c| floor_axis.is_some() && c.axis == floor_axis)
            .unwrap_or(0);
        Ok(Columns {
            time,
            channels,
            idx,
            floor,
            seat_channel,
        })
    }
}

/// The time column as it is read: each step must be positive and within
/// [`MAX_STEP_VARIATION`] of the first.
#[derive(Default)]
struct Clock {
    first: Option<f64>,
    previous: f64,
    step_s: Option<f64>,
}

impl Clock {
    fn tick(&mut self, table: &Table, tc: usize) -> Result<(), ComfortError> {
        let t = table.number(tc)?;
        if self.first.is_none() {
            self.first = Some(t);
        } else {
            let step = t - self.previous;
            if step <= 0.0 {
                return Err(table
                    .cell_error(
                        tc,
                        format!(
                            "time {t} s does not increase (previous row: {} s)",
                            self.previous
                        ),
                    )
                    .into());
            }
            match self.step_s {
                None => self.step_s = Some(step),
                Some(dt) if (step - dt).abs() > MAX_STEP_VARIATION * dt => {
                    return Err(table
                        .cell_error(
                            tc,
                            format!(
                                "the time step {step} s differs from the first step {dt} s by more than {} %",
                                MAX_STEP_VARIATION * 100.0
                            ),
                        )
                        .into());
                }
                Some(_) => {}
            }
        }
        self.previous = t;
        Ok(())
    }
}

/// Per channel: the largest absolute value and its line, and how many samples are
/// beyond what an occupant can feel.
struct Extremes {
    peaks: Vec<(f64, u64)>,
    implausible: Vec<u64>,
}

impl Extremes {
    fn take(&mut self, row: &[f64], line: u64) {
        for ((p, n), v) in self
            .peaks
            .iter_mut()
            .zip(self.implausible.iter_mut())
            .zip(row)
        {
            if v.abs() > p.0 {
                *p = (v.abs(), line);
            }
            if v.abs() > crate::limits::PLAUSIBLE_ACCELERATION_M_S2 {
                *n += 1;
            }
        }
    }

    /// The warnings they give: many samples beyond the bound, the unit; a few, spikes.
    fn warnings(
        &self,
        path: &std::path::Path,
        cols: &Columns,
        results: &[AxisResult],
        samples: u64,
    ) -> Vec<String> {
        use crate::limits::PLAUSIBLE_ACCELERATION_M_S2;
        let mut warnings = Vec::new();
        for (((c, (peak, line)), r), n) in cols
            .channels
            .iter()
            .zip(&self.peaks)
            .zip(results)
            .zip(&self.implausible)
        {
            if *n as f64 > 0.01 * samples as f64 {
                warnings.push(format!(
                    "{}: column '{}': {n} of {samples} samples exceed {PLAUSIBLE_ACCELERATION_M_S2} m/s^2 (r.m.s. {:.1} m/s^2), implausible for a vehicle occupant: are the values in mm/s^2?",
                    path.display(),
                    c.column,
                    r.a_rms_m_s2
                ));
            } else if *peak > PLAUSIBLE_ACCELERATION_M_S2 {
                warnings.push(format!(
                    "{}:{line}: column '{}': {peak:.1} m/s^2 is implausible for a vehicle occupant (over {PLAUSIBLE_ACCELERATION_M_S2} m/s^2): a spike in the data?",
                    path.display(),
                    c.column
                ));
            }
        }
        warnings
    }
}

type Meters = (Vec<AxisMeter>, Option<AxisMeter>);

/// The meters, once the sample rate is known (the first step, or `--rate`): a rate that
/// cannot carry a weighting is said where it came from.
fn start_meters(table: &Table, cols: &Columns, dt: f64) -> Result<Meters, ComfortError> {
    let rate = 1.0 / dt;
    let located = |e: ComfortError| match (cols.time, &e) {
        (Some(tc), ComfortError::SampleRate { .. }) => {
            ComfortError::from(table.cell_error(tc, format!("its first time step {dt} s: {e}")))
        }
        (None, ComfortError::SampleRate { .. }) => {
            ComfortError::from(table.error(None, None, format!("--rate {rate}: {e}")))
        }
        _ => e,
    };
    let m: Vec<AxisMeter> = cols
        .channels
        .iter()
        .map(|c| AxisMeter::new(c.weighting, rate))
        .collect::<Result<_, _>>()
        .map_err(located)?;
    let floor = cols
        .floor
        .map(|_| AxisMeter::new(cols.channels[cols.seat_channel].weighting, rate))
        .transpose()
        .map_err(located)?;
    Ok((m, floor))
}

/// The report of the meters' results: per channel, the vibration total value and the
/// health check over several axes, the seat's transmissibility against its floor.
fn report(
    input: &MeasuredInput,
    cols: &Columns,
    (meters, floor): Meters,
    rate: f64,
    samples: u64,
    warnings: Vec<String>,
) -> MeasuredReport {
    let results: Vec<AxisResult> = meters.iter().map(|m| m.result()).collect();
    let known: Vec<(f64, Axis)> = results
        .iter()
        .zip(&cols.channels)
        .filter_map(|(r, c)| c.axis.map(|a| (r.a_w_m_s2, a)))
        .collect();
    let several = known.len() > 1;
    let a_v = several.then(|| {
        vibration_total_value(
            &known
                .iter()
                .map(|(a, ax)| (*a, ax.comfort_factor()))
                .collect::<Vec<_>>(),
        )
    });
    let seat = floor.map(|f| {
        let floor_aw = f.result().a_w_m_s2;
        SeatResult {
            seat_column: cols.channels[cols.seat_channel].column.clone(),
            floor_column: input.floor_column.clone().unwrap_or_default(),
            floor_a_w_m_s2: floor_aw,
            seat: seat_transmissibility(results[cols.seat_channel].a_w_m_s2, floor_aw),
        }
    });
    MeasuredReport {
        warnings,
        file: input.path.display().to_string(),
        sample_rate_hz: rate,
        samples,
        duration_s: samples as f64 / rate,
        a_v_comfort: a_v.map(comfort_bands),
        a_v_m_s2: a_v,
        health_highest_axis_m_s2: several.then(|| {
            known
                .iter()
                .map(|(a, ax)| a * ax.health_factor())
                .fold(0.0, f64::max)
        }),
        axes: cols
            .channels
            .iter()
            .map(|c| c.column.clone())
            .zip(results)
            .collect(),
        seat,
    }
}

/// Reads and evaluates a measured file in one pass.
pub fn evaluate_csv(input: &MeasuredInput) -> Result<MeasuredReport, ComfortError> {
    let mut table = Table::open(&input.path)?;
    let cols = Columns::of(input, &table.headers().clone())?;
    let mut meters: Option<Meters> = None;
    let mut pending: Vec<Vec<f64>> = Vec::new();
    let mut clock = Clock {
        step_s: input.rate_hz.map(|r| 1.0 / r),
        ..Clock::default()
    };
    let mut samples = 0u64;
    let mut extremes = Extremes {
        peaks: vec![(0.0, 0); cols.idx.len()],
        implausible: vec![0; cols.idx.len()],
    };
    while table.next_row()? {
        if let Some(tc) = cols.time {
            clock.tick(&table, tc)?;
        }
        let mut row: Vec<f64> = cols
            .idx
            .iter()
            .map(|&c| table.number(c))
            .collect::<Result<_, _>>()?;
        extremes.take(&row, table.line());
        if let Some(f) = cols.floor {
            row.push(table.number(f)?);
        }
        samples += 1;
        match (&mut meters, clock.step_s) {
            (Some((m, floor)), _) => feed(m, floor.as_mut(), &row),
            (None, Some(dt)) => {
                let (mut m, mut floor) = start_meters(&table, &cols, dt)?;
                for r in pending.drain(..) {
                    feed(&mut m, floor.as_mut(), &r);
                }
                feed(&mut m, floor.as_mut(), &row);
                meters = Some((m, floor));
            }
            (None, None) => pending.push(row),
        }
    }
    let Some(meters) = meters else {
        return Err(ComfortError::from(TableError::new(
            &input.path,
            Some(table.line()),
            None,
            format!(
                "the file ends after {samples} row(s) of data: it needs at least two to know the sample rate"
            ),
        )));
    };
    let rate = 1.0 / clock.step_s.expect("meters exist");
    let results: Vec<AxisResult> = meters.0.iter().map(|m| m.result()).collect();
    let mut warnings = Vec::new();
    let duration_s = samples as f64 / rate;
    use crate::limits::MIN_COMFORT_DURATION_S;
    if duration_s < MIN_COMFORT_DURATION_S {
        warnings.push(format!(
            "{}: {samples} samples are {duration_s:.3} s of data, too little for a sound ISO 2631-1 judgement (at least {MIN_COMFORT_DURATION_S} s)",
            input.path.display()
        ));
    }
    warnings.extend(extremes.warnings(&input.path, &cols, &results, samples));
    Ok(report(input, &cols, meters, rate, samples, warnings))
}

fn feed(meters: &mut [AxisMeter], floor: Option<&mut AxisMeter>, row: &[f64]) {
    for (m, v) in meters.iter_mut().zip(row) {
        m.push(*v);
    }
    if let Some(f) = floor {
        f.push(row[meters.len()]);
    }
}
