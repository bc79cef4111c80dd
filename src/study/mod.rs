//! Design studies built only from the library's public pieces: the thesis' design
//! scenarios through both models ([`scenarios`]), grids over the cabin-mount rate and
//! damping with constraints and an optimum ([`sweep`]), and the linear model against the
//! multibody one across bump heights and speeds, saying which nonlinear effect makes them
//! part ([`compare`]), with the difference split into structure and each nonlinear
//! effect ([`explain`]); the rig's own frequency response with the truck on it
//! ([`rig_frf`]); the drive-file iteration that makes it reproduce measured responses
//! ([`iteration`]). Designs run in parallel (rayon).

pub mod compare;
pub mod design;
pub mod explain;
pub mod iteration;
pub mod optimise;
pub mod rig_frf;
pub mod scenarios;
pub mod sweep;

use std::io::IsTerminal;

use crate::linear::LinearError;
use crate::run::RunError;
use crate::vehicle::ModelError;

/// Errors of a study.
#[derive(Debug, thiserror::Error)]
pub enum StudyError {
    /// A run failed.
    #[error(transparent)]
    Run(#[from] RunError),
    /// The truck is wrong.
    #[error(transparent)]
    Model(#[from] ModelError),
    /// The linear model failed.
    #[error(transparent)]
    Linear(#[from] LinearError),
    /// The ISO 2631-1 evaluation failed.
    #[error(transparent)]
    Comfort(#[from] crate::comfort::ComfortError),
    /// A chart failed.
    #[error(transparent)]
    Plot(#[from] crate::plot::PlotError),
    /// An argument is out of range.
    #[error("{0}")]
    Argument(String),
}

/// An axis of a design grid: `n` values from `from` to `to`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GridAxis {
    /// First value.
    pub from: f64,
    /// Last value.
    pub to: f64,
    /// Number of values.
    pub n: usize,
}

impl GridAxis {
    /// Parses `FROM:TO:N` (`N` >= 1; `FROM` <= `TO`; `N = 1` needs `FROM = TO`).
    pub fn parse(text: &str, what: &str) -> Result<Self, StudyError> {
        let bad = |why: String| StudyError::Argument(format!("{what} '{text}': {why}"));
        let parts: Vec<&str> = text.split(':').collect();
        let [from, to, n] = parts.as_slice() else {
            return Err(bad("expected FROM:TO:N, e.g. 20000:200000:10".into()));
        };
        let num = |s: &str| -> Result<f64, StudyError> {
            finite_number(s).ok_or_else(|| bad(format!("'{s}' is not a finite number")))
        };
        let (from, to) = (num(from)?, num(to)?);
        let n: usize = n
            .trim()
            .parse()
            .map_err(|_| bad(format!("'{n}' is not a whole number of points")))?;
        if n == 0 {
            return Err(bad("the range is empty (N = 0)".into()));
        }
        if to < from {
            return Err(bad(format!("the range is inverted ({to} < {from})")));
        }
        if n > 1 && to == from {
            return Err(bad("an empty range cannot hold more than one point".into()));
        }
        if from < 0.0 {
            return Err(bad("rates and dampings must not be negative".into()));
        }
        Ok(GridAxis { from, to, n })
    }

    /// The values.
    pub fn values(&self) -> Vec<f64> {
        if self.n == 1 {
            return vec![self.from];
        }
        (0..self.n)
            .map(|i| self.from + (self.to - self.from) * i as f64 / (self.n - 1) as f64)
            .collect()
    }
}

/// A finite number from a range's text (surrounding blanks allowed).
pub(crate) fn finite_number(s: &str) -> Option<f64> {
    s.trim().parse::<f64>().ok().filter(|v| v.is_finite())
}

/// A progress bar on a terminal; nothing otherwise.
pub(crate) fn progress(total: u64, what: &str) -> indicatif::ProgressBar {
    if !std::io::stderr().is_terminal() {
        return indicatif::ProgressBar::hidden();
    }
    let bar = indicatif::ProgressBar::new(total);
    bar.set_style(
        indicatif::ProgressStyle::with_template("{msg} [{bar:40}] {pos}/{len} ({eta})")
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
    );
    bar.set_message(what.to_string());
    bar
}

/// Change of `value` against `base`, %.
pub(crate) fn change_percent(value: f64, base: f64) -> f64 {
    (value / base - 1.0) * 100.0
}
