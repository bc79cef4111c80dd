//! CSV of time series and of named columns, formatted in memory (then staged as one file).

use crate::series::Series;

/// CSV of one or more models' series on a common time base: `time_s`, then each
/// model's channels prefixed with its name (`linear.seat.acceleration_m_s2`).
pub fn series_csv(models: &[(&str, &Series)]) -> Result<Vec<u8>, csv::Error> {
    let mut w = csv::Writer::from_writer(Vec::new());
    let Some((_, first)) = models.first() else {
        return Ok(Vec::new());
    };
    let mut header = vec!["time_s".to_string()];
    for (name, s) in models {
        header.extend(s.channels.iter().map(|c| format!("{name}.{}", c.name)));
    }
    w.write_record(&header)?;
    let n = models
        .iter()
        .map(|(_, s)| s.time_s.len())
        .min()
        .unwrap_or(0);
    let mut row = Vec::with_capacity(header.len());
    for i in 0..n {
        row.clear();
        row.push(format!("{}", first.time_s[i]));
        for (_, s) in models {
            row.extend(s.channels.iter().map(|c| format!("{}", c.values[i])));
        }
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
