//! The CSV of a sweep: one row per design.

use super::*;

/// The grid as CSV: one line per design.
pub fn csv(result: &SweepResult) -> Result<Vec<u8>, csv::Error> {
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record([
        "k_n_m",
        "c_n_s_m",
        "a_w_m_s2",
        "rms_m_s2",
        "max_travel_m",
        "seat_damped_hz",
        "feasible",
        "violations",
    ])?;
    let opt = |v: Option<f64>| v.map_or(String::new(), |v| v.to_string());
    for p in &result.grid {
        w.write_record([
            p.k.to_string(),
            p.c.to_string(),
            opt(p.a_w_m_s2),
            opt(p.rms_m_s2),
            opt(p.max_travel_m),
            opt(p.seat_damped_hz),
            p.feasible.to_string(),
            p.violations.join("; "),
        ])?;
    }
    w.into_inner().map_err(|e| csv::Error::from(e.into_error()))
}
