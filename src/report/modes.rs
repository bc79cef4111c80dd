//! The modes as a table for a person: a row per mode with its damped and undamped natural
//! frequency and damping ratio, or, for a mode that does not oscillate, that it is
//! overdamped and its time constant (a damped frequency of 0 would read as a mode at 0 Hz).

/// What the table shows of one mode.
#[derive(Debug, Clone, PartialEq)]
pub struct ModeRow {
    /// Damped natural frequency, Hz.
    pub damped_hz: f64,
    /// Undamped natural frequency, Hz.
    pub undamped_hz: f64,
    /// Damping ratio.
    pub damping_ratio: f64,
    /// The time constant of an overdamped mode, s; `None` when it oscillates.
    pub time_constant_s: Option<f64>,
    /// What follows the numbers: the shape or the mode's name.
    pub detail: String,
    /// Whether this is the seat mode.
    pub seat: bool,
}

/// The table's header line, with `detail` over the last column.
pub fn header(detail: &str) -> String {
    format!(
        "  {:>3} {:>10} {:>12} {:>8}   {detail}",
        "#", "damped Hz", "undamped Hz", "zeta"
    )
}

/// One mode's line (`number` from 1).
pub fn line(number: usize, m: &ModeRow) -> String {
    let numbers = match m.time_constant_s {
        Some(tau) => format!("{:<32}", format!("  overdamped, tau {tau:.4} s")),
        None => format!(
            "{:>10.4} {:>12.4} {:>8.4}",
            m.damped_hz, m.undamped_hz, m.damping_ratio
        ),
    };
    let mark = if m.seat { "  <- seat mode" } else { "" };
    format!("  {number:>3} {numbers}   {}{mark}", m.detail)
}

/// The whole table: the header and a line per mode.
pub fn table(detail: &str, modes: &[ModeRow]) -> String {
    let mut s = header(detail);
    s.push('\n');
    for (i, m) in modes.iter().enumerate() {
        s.push_str(&line(i + 1, m));
        s.push('\n');
    }
    s
}
