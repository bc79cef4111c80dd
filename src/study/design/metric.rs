//! What a study judges a design by: metrics from its run (the seat's ISO 2631-1 values,
//! element travel, tyre load variation, the seat damped frequency), an objective to
//! minimise and constraints to meet.
//!
//! Metric names (a run gives those its model and method carry):
//! - `seat.a_w_m_s2`: seat vertical Wk-weighted r.m.s. (ISO 2631-1, 6.4.1);
//! - `seat.a_v_m_s2`: the vibration total value over the seat's three axes, Wd for x and
//!   y, Wk for z, comfort factors 1 (ISO 2631-1, eq. 9 and 8.2.2; the 3D truck only);
//! - `seat.vdv_m_s1_75`, `seat.mtvv_m_s2` (runs in time only), `seat.rms_m_s2`;
//! - `seat_damped_hz`: the half truck's seat damped natural frequency (Table 4.4);
//! - `GROUP.max_travel_m`: an element group's largest deflection either way (on a random
//!   road in the frequency domain: three standard deviations);
//! - `GROUP.load_variation`: a tyre group's dynamic load r.m.s. over its static load,
//!   and `tyre_load_variation` the largest of them.

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

use crate::study::StudyError;

/// The metrics of one design, by name.
pub type Metrics = BTreeMap<String, f64>;

/// The default objective: the seat's vertical a_w.
pub const DEFAULT_OBJECTIVE: &str = "seat.a_w_m_s2";

/// Which way a constraint bounds its metric.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum Bound {
    /// `metric <= limit`.
    #[serde(rename = "<=")]
    AtMost,
    /// `metric >= limit`.
    #[serde(rename = ">=")]
    AtLeast,
}

/// A constraint on a metric.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Constraint {
    /// The metric.
    pub metric: String,
    /// `<=` or `>=`.
    pub bound: Bound,
    /// The limit, in the metric's unit.
    pub limit: f64,
}

impl Constraint {
    /// Parses `METRIC<=LIMIT` or `METRIC>=LIMIT`.
    pub fn parse(text: &str) -> Result<Self, StudyError> {
        let bad = |why: &str| StudyError::Argument(format!("--constraint '{text}': {why}"));
        let (metric, bound, limit) = if let Some((m, l)) = text.split_once("<=") {
            (m, Bound::AtMost, l)
        } else if let Some((m, l)) = text.split_once(">=") {
            (m, Bound::AtLeast, l)
        } else {
            return Err(bad(
                "expected METRIC<=LIMIT or METRIC>=LIMIT, e.g. cabin_mount_front.max_travel_m<=0.04",
            ));
        };
        let limit = crate::study::finite_number(limit)
            .ok_or_else(|| bad("the limit is not a finite number"))?;
        let metric = metric.trim();
        if metric.is_empty() {
            return Err(bad("no metric before the bound"));
        }
        Ok(Constraint {
            metric: metric.to_string(),
            bound,
            limit,
        })
    }

    /// How far `value` is beyond the limit, relative to the limit's size (0 when met).
    pub fn excess(&self, value: f64) -> f64 {
        let over = match self.bound {
            Bound::AtMost => value - self.limit,
            Bound::AtLeast => self.limit - value,
        };
        over.max(0.0) / self.limit.abs().max(f64::MIN_POSITIVE)
    }

    /// Constraints as written, joined by commas (`none` for none).
    pub fn list(constraints: &[Constraint]) -> String {
        if constraints.is_empty() {
            return "none".into();
        }
        constraints
            .iter()
            .map(Constraint::text)
            .collect::<Vec<_>>()
            .join(", ")
    }

    /// The constraint as written.
    pub fn text(&self) -> String {
        let op = match self.bound {
            Bound::AtMost => "<=",
            Bound::AtLeast => ">=",
        };
        format!("{}{op}{}", self.metric, self.limit)
    }
}

/// How a design fares against its objective and constraints.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Verdict {
    /// The objective's value (null when the design failed).
    pub objective: Option<f64>,
    /// Whether every constraint is met.
    pub feasible: bool,
    /// Sum of the constraints' relative excesses (0 when feasible; infinite when the
    /// design failed). What an optimiser's penalty uses; not written out.
    #[serde(skip)]
    pub excess: f64,
    /// What is not met, or why the design failed.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub violations: Vec<String>,
}

/// Judges `metrics` (or the design's failure).
pub fn judge(
    metrics: Result<&Metrics, &str>,
    objective: &str,
    constraints: &[Constraint],
) -> Verdict {
    let m = match metrics {
        Ok(m) => m,
        Err(why) => {
            return Verdict {
                objective: None,
                feasible: false,
                excess: f64::INFINITY,
                violations: vec![format!("failed: {why}")],
            };
        }
    };
    let mut violations = Vec::new();
    let mut excess = 0.0;
    for c in constraints {
        match m.get(&c.metric) {
            Some(v) if c.excess(*v) > 0.0 => {
                excess += c.excess(*v);
                violations.push(format!("{} = {v:.6} is not {}", c.metric, c.text()));
            }
            Some(_) => {}
            None => {
                excess += 1.0;
                violations.push(format!("{}: not available for this design", c.metric));
            }
        }
    }
    let value = m.get(objective).copied().filter(|v| v.is_finite());
    if value.is_none() {
        violations.push(format!("{objective}: not available for this design"));
    }
    Verdict {
        objective: value,
        feasible: violations.is_empty(),
        excess,
        violations,
    }
}

/// Refuses, before any work, an objective or constraint the study's runs cannot give.
pub fn check_available(
    available: &Metrics,
    objective: &str,
    constraints: &[Constraint],
    method: &str,
) -> Result<(), StudyError> {
    let names = || {
        available
            .keys()
            .map(String::as_str)
            .collect::<Vec<_>>()
            .join(", ")
    };
    // Bounds on one metric that no value can meet together.
    for (i, a) in constraints.iter().enumerate() {
        for b in &constraints[i + 1..] {
            if a.metric != b.metric {
                continue;
            }
            let (lower, upper) = match (a.bound, b.bound) {
                (Bound::AtLeast, Bound::AtMost) => (a, b),
                (Bound::AtMost, Bound::AtLeast) => (b, a),
                _ => continue,
            };
            if lower.limit > upper.limit {
                return Err(StudyError::Argument(format!(
                    "--constraint '{}' and '{}': no design can meet both ({} cannot be at least {} and at most {})",
                    lower.text(),
                    upper.text(),
                    lower.metric,
                    lower.limit,
                    upper.limit
                )));
            }
        }
    }
    for (what, m) in std::iter::once(("--objective", objective)).chain(
        constraints
            .iter()
            .map(|c| ("--constraint", c.metric.as_str())),
    ) {
        if !available.contains_key(m) {
            return Err(StudyError::Argument(format!(
                "{what} '{m}': this study ({method}) gives no such metric; it gives {}",
                names()
            )));
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn constraints_read_both_bounds_and_measure_their_excess() {
        let c = Constraint::parse("cabin_mount_front.max_travel_m<=0.04").unwrap();
        assert_eq!(c.bound, Bound::AtMost);
        assert_eq!(c.excess(0.03), 0.0);
        assert!((c.excess(0.05) - 0.25).abs() < 1e-12);
        let f = Constraint::parse("seat_damped_hz >= 1").unwrap();
        assert_eq!(f.metric, "seat_damped_hz");
        assert!((f.excess(0.9) - 0.1).abs() < 1e-12);
        for bad in ["x<0.1", "x<=y", "<=3", "x>=nan"] {
            assert!(Constraint::parse(bad).is_err(), "{bad}");
        }
    }

    #[test]
    fn a_design_is_feasible_only_when_every_constraint_holds() {
        let m: Metrics = [("a".to_string(), 1.0), ("t".to_string(), 0.05)].into();
        let c = [Constraint::parse("t<=0.04").unwrap()];
        let v = judge(Ok(&m), "a", &c);
        assert_eq!(v.objective, Some(1.0));
        assert!(!v.feasible);
        assert!((v.excess - 0.25).abs() < 1e-12);
        assert!(judge(Ok(&m), "a", &[]).feasible);
        let failed = judge(Err("diverged"), "a", &c);
        assert!(!failed.feasible && failed.objective.is_none());
    }
}
