//! Comfort reactions of ISO 2631-1 Annex C (public transport): approximate indications
//! of likely reactions to a vibration total value. The bands overlap in the standard;
//! a value can fall in two.

use serde::Serialize;

/// One comfort reaction band.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub enum ComfortBand {
    /// Less than 0.315 m/s^2.
    #[serde(rename = "not uncomfortable")]
    NotUncomfortable,
    /// 0.315 to 0.63 m/s^2.
    #[serde(rename = "a little uncomfortable")]
    ALittleUncomfortable,
    /// 0.5 to 1 m/s^2.
    #[serde(rename = "fairly uncomfortable")]
    FairlyUncomfortable,
    /// 0.8 to 1.6 m/s^2.
    #[serde(rename = "uncomfortable")]
    Uncomfortable,
    /// 1.25 to 2.5 m/s^2.
    #[serde(rename = "very uncomfortable")]
    VeryUncomfortable,
    /// Greater than 2 m/s^2.
    #[serde(rename = "extremely uncomfortable")]
    ExtremelyUncomfortable,
}

/// The bands and their ranges `[low, high)`, m/s^2.
pub const BANDS: [(ComfortBand, f64, f64); 6] = [
    (ComfortBand::NotUncomfortable, 0.0, 0.315),
    (ComfortBand::ALittleUncomfortable, 0.315, 0.63),
    (ComfortBand::FairlyUncomfortable, 0.5, 1.0),
    (ComfortBand::Uncomfortable, 0.8, 1.6),
    (ComfortBand::VeryUncomfortable, 1.25, 2.5),
    (ComfortBand::ExtremelyUncomfortable, 2.0, f64::INFINITY),
];

impl ComfortBand {
    /// The standard's words.
    pub fn label(self) -> &'static str {
        match self {
            ComfortBand::NotUncomfortable => "not uncomfortable",
            ComfortBand::ALittleUncomfortable => "a little uncomfortable",
            ComfortBand::FairlyUncomfortable => "fairly uncomfortable",
            ComfortBand::Uncomfortable => "uncomfortable",
            ComfortBand::VeryUncomfortable => "very uncomfortable",
            ComfortBand::ExtremelyUncomfortable => "extremely uncomfortable",
        }
    }
}

/// The band or bands that hold a vibration total value `a_m_s2` (`low <= a < high`).
pub fn comfort_bands(a_m_s2: f64) -> Vec<ComfortBand> {
    BANDS
        .iter()
        .filter(|(_, lo, hi)| a_m_s2 >= *lo && a_m_s2 < *hi)
        .map(|(b, _, _)| *b)
        .collect()
}

/// The bands as one readable phrase ("fairly uncomfortable / uncomfortable").
pub fn describe(bands: &[ComfortBand]) -> String {
    bands
        .iter()
        .map(|b| b.label())
        .collect::<Vec<_>>()
        .join(" / ")
}
