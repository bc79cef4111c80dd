//! CSV of time series and of named columns, formatted in memory (then staged as one file).

use crate::series::Series;

/// The columns of one or more models' series on a common time base, as `run --csv` names
/// them: `time_s` (the first model's), then each model's channels prefixed with its name
/// (`linear.seat.acceleration_m_s2`).
pub fn series_columns<'a>(models: &[(&str, &'a Series)]) -> Vec<(String, &'a [f64])> {
    let Some((_, first)) = models.first() else {
        return Vec::new();
    };
    let mut out = vec![("time_s".to_string(), first.time_s.as_slice())];
    for (name, s) in models {
        out.extend(
            s.channels
                .iter()
                .map(|c| (format!("{name}.{}", c.name), c.values.as_slice())),
        );
    }
    out
}

/// CSV of [`series_columns`], as long as the shortest model's series.
pub fn series_csv(models: &[(&str, &Series)]) -> Result<Vec<u8>, csv::Error> {
    let columns = series_columns(models);
    if columns.is_empty() {
        return Ok(Vec::new());
    }
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record(columns.iter().map(|(name, _)| name))?;
    let n = models
        .iter()
        .map(|(_, s)| s.time_s.len())
        .min()
        .unwrap_or(0);
    let mut row = Vec::with_capacity(columns.len());
    for i in 0..n {
        row.clear();
        row.extend(columns.iter().map(|(_, v)| format!("{}", v[i])));
        w.write_record(&row)?;
    }
    w.into_inner().map_err(|e| csv::Error::from(e.into_error()))
}

/// CSV of named columns of equal length.
pub fn columns_csv(columns: &[(&str, &[f64])]) -> Result<Vec<u8>, csv::Error> {
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record(columns.iter().map(|c| c.0))?;
    let n = columns.iter().map(|c| c.1.len()).min().unwrap_or(0);
    for i in 0..n {
        w.write_record(columns.iter().map(|c| format!("{}", c.1[i])))?;
    }
    w.into_inner().map_err(|e| csv::Error::from(e.into_error()))
}
