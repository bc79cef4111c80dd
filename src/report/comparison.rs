//! The models side by side: one row per quantity a ride engineer compares (the seat by
//! ISO 2631-1, the cab and chassis, the rattle space, the tyres' contact), one value per
//! model, and the 3D truck's difference against the half truck. Built from the models'
//! summaries alone, so that its numbers are theirs.

use std::collections::BTreeMap;

use serde::Serialize;
use serde::ser::SerializeMap;

use super::ModelSummary;

/// The row keys of the comparison, in the order they are shown, with what a person reads
/// and its unit (as shown in the text; the JSON value is in SI, the key's unit).
pub const ROWS: [(&str, &str); 11] = [
    ("seat_rms_m_s2", "seat r.m.s., m/s^2"),
    ("seat_a_w_m_s2", "seat a_w (Wk), m/s^2"),
    ("seat_vdv_m_s1_75", "seat VDV, m/s^1.75"),
    ("seat_mtvv_m_s2", "seat MTVV, m/s^2"),
    ("seat_a_v_m_s2", "seat a_v (3 axes), m/s^2"),
    ("cabin_rms_m_s2", "cabin r.m.s., m/s^2"),
    ("chassis_rms_m_s2", "chassis r.m.s., m/s^2"),
    ("cabin_pitch_rms_rad", "cabin pitch r.m.s., rad"),
    ("cabin_roll_rms_rad", "cabin roll r.m.s., rad"),
    ("cab_mount_max_travel_m", "largest cab-mount travel, mm"),
    ("tyre_lift_off_first_s", "first tyre lift-off, s"),
];

/// Below these magnitudes (SI, the row's unit) two values are round-off, not results (a
/// symmetric run's roll, 1e-17 rad against 1e-15): their difference is not given (JSON
/// `null`, text `-`). Accelerations 1e-6 m/s^2, angles 1e-9 rad, travels 1e-7 m.
pub fn difference_floor(key: &str) -> f64 {
    match key {
        "cabin_pitch_rms_rad" | "cabin_roll_rms_rad" => 1e-9,
        "cab_mount_max_travel_m" => 1e-7,
        _ => 1e-6,
    }
}

/// One quantity in every model that ran.
#[derive(Debug, Clone, PartialEq)]
pub struct ComparisonRow {
    /// Each model's value (by model name); `None` where the model does not have the
    /// quantity (see `not_modelled`) or, for the lift-off, where no tyre left its plate.
    pub values: BTreeMap<String, Option<f64>>,
    /// The 3D truck's value against the half truck's, `100 (3D - 7-DOF) / |7-DOF|`, %:
    /// the nonlinear 3D truck when it ran, else the linearised one. `None` when either
    /// value is missing, the half truck's is zero, both are below the row's
    /// [`difference_floor`], and for the lift-off (a time).
    pub difference_percent: Option<f64>,
    /// The nonlinear 3D truck against the linearised 3D truck, %, when both ran.
    pub difference_vs_linearised_percent: Option<f64>,
    /// Whether the linearised 3D truck ran (the key above is written only then).
    with_linearised: bool,
    /// The models that do not have this quantity (the half truck's roll, a_v, lift-off).
    pub not_modelled: Vec<String>,
}

impl Serialize for ComparisonRow {
    /// `{MODEL: value, ..., difference_percent, [difference_vs_linearised_percent],
    /// not_modelled}`.
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let mut m = s.serialize_map(None)?;
        for (model, v) in &self.values {
            m.serialize_entry(model, v)?;
        }
        m.serialize_entry("difference_percent", &self.difference_percent)?;
        if self.with_linearised {
            m.serialize_entry(
                "difference_vs_linearised_percent",
                &self.difference_vs_linearised_percent,
            )?;
        }
        m.serialize_entry("not_modelled", &self.not_modelled)?;
        m.end()
    }
}

/// The comparison of the models of one run, row by row (keys of [`ROWS`]).
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(transparent)]
pub struct Comparison {
    /// Rows by key.
    pub rows: BTreeMap<String, ComparisonRow>,
}

/// `100 (value - reference) / |reference|`, %; `None` when either is missing or not
/// finite, or the reference is zero.
pub fn difference_percent(value: Option<f64>, reference: Option<f64>) -> Option<f64> {
    let (v, r) = (value?, reference?);
    if !(v.is_finite() && r.is_finite()) || r == 0.0 {
        return None;
    }
    Some(100.0 * (v - r) / r.abs())
}

/// One model's value of a row: `Ok(value)` (which may be `None`: no lift-off, no ISO
/// evaluation at this rate), or `Err(())` where the model does not have the quantity.
fn value(key: &str, m: &ModelSummary, cab_mounts: &[String]) -> Result<Option<f64>, ()> {
    let modelled = |v: Option<f64>| v.map(Some).ok_or(());
    match key {
        "seat_rms_m_s2" => Ok(Some(m.seat.rms_m_s2)),
        "seat_a_w_m_s2" => Ok(m.seat.iso.as_ref().map(|i| i.a_w_m_s2)),
        "seat_vdv_m_s1_75" => Ok(m.seat.iso.as_ref().map(|i| i.vdv_m_s1_75)),
        "seat_mtvv_m_s2" => Ok(m.seat.iso.as_ref().map(|i| i.mtvv_m_s2)),
        "seat_a_v_m_s2" => modelled(m.seat.a_v_m_s2),
        "cabin_rms_m_s2" => Ok(Some(m.cabin.rms_m_s2)),
        "chassis_rms_m_s2" => Ok(Some(m.chassis.rms_m_s2)),
        "cabin_pitch_rms_rad" => modelled(m.cabin.pitch_rms_rad),
        "cabin_roll_rms_rad" => modelled(m.cabin.roll_rms_rad),
        "cab_mount_max_travel_m" => {
            let travel = cab_mounts
                .iter()
                .filter_map(|g| m.elements.get(g))
                .map(|e| e.max_deflection_m)
                .fold(None, |a: Option<f64>, v| Some(a.map_or(v, |a| a.max(v))));
            modelled(travel)
        }
        "tyre_lift_off_first_s" => match &m.lift_off {
            None => Err(()),
            Some(l) => Ok(l
                .values()
                .filter_map(|l| l.first_s)
                .fold(None, |a: Option<f64>, t| Some(a.map_or(t, |a| a.min(t))))),
        },
        _ => Err(()),
    }
}

/// The comparison of `models` (by model name), or `None` when fewer than two ran.
/// `cab_mounts` names the element groups whose largest travel is the cab's rattle space.
pub fn compare(
    models: &BTreeMap<String, ModelSummary>,
    cab_mounts: &[String],
) -> Option<Comparison> {
    if models.len() < 2 {
        return None;
    }
    let three_d = ["multibody", "linearised"]
        .into_iter()
        .find(|m| models.contains_key(*m));
    let with_linearised = models.contains_key("linearised") && models.contains_key("multibody");
    let mut rows = BTreeMap::new();
    for (key, _) in ROWS {
        let mut values = BTreeMap::new();
        let mut not_modelled = Vec::new();
        for (name, m) in models {
            match value(key, m, cab_mounts) {
                Ok(v) => {
                    values.insert(name.clone(), v);
                }
                Err(()) => {
                    values.insert(name.clone(), None);
                    not_modelled.push(name.clone());
                }
            }
        }
        let relative = key != "tyre_lift_off_first_s";
        let of = |model: Option<&str>| model.and_then(|m| values.get(m).copied().flatten());
        let floor = difference_floor(key);
        let difference = |value: &str, reference: &str| {
            let (v, r) = (of(Some(value)), of(Some(reference)));
            let above_floor =
                v.is_some_and(|v| v.abs() >= floor) || r.is_some_and(|r| r.abs() >= floor);
            if relative && value != reference && above_floor {
                difference_percent(v, r)
            } else {
                None
            }
        };
        let difference_percent = three_d.and_then(|d| difference(d, "linear"));
        let difference_vs_linearised_percent = if with_linearised {
            difference("multibody", "linearised")
        } else {
            None
        };
        rows.insert(
            key.to_string(),
            ComparisonRow {
                values,
                difference_percent,
                difference_vs_linearised_percent,
                with_linearised,
                not_modelled,
            },
        );
    }
    Some(Comparison { rows })
}

impl Comparison {
    /// The models in it, in the order they are run and reported.
    pub fn models(&self) -> Vec<String> {
        let present: Vec<&String> = self
            .rows
            .values()
            .next()
            .map(|r| r.values.keys().collect())
            .unwrap_or_default();
        crate::kinds::ModelKind::ALL
            .iter()
            .map(|k| k.as_str().to_string())
            .filter(|k| present.contains(&k))
            .collect()
    }

    /// The table as text: a row per quantity, a column per model, the differences last.
    pub fn to_text(&self) -> String {
        use std::fmt::Write as _;
        let models = self.models();
        let with_linearised = self.rows.values().any(|r| r.with_linearised);
        let has_half = models.iter().any(|m| m == "linear");
        let mut s = String::new();
        let _ = write!(s, "  {:<30}", "the models side by side");
        for m in &models {
            let _ = write!(s, " {m:>12}");
        }
        if has_half {
            let _ = write!(s, " {:>12}", "3D vs 7-DOF");
        }
        if with_linearised {
            let _ = write!(s, " {:>16}", "3D vs linearised");
        }
        let _ = writeln!(s);
        for (key, label) in ROWS {
            let Some(row) = self.rows.get(key) else {
                continue;
            };
            let _ = write!(s, "  {label:<30}");
            for m in &models {
                let cell = if row.not_modelled.contains(m) {
                    "not modelled".to_string()
                } else {
                    match row.values.get(m).copied().flatten() {
                        Some(v) => format_value(key, v),
                        None if key == "tyre_lift_off_first_s" => "none".to_string(),
                        None => "-".to_string(),
                    }
                };
                let _ = write!(s, " {cell:>12}");
            }
            let percent = |d: Option<f64>| d.map_or("-".to_string(), |d| format!("{d:+.2} %"));
            if has_half {
                let _ = write!(s, " {:>12}", percent(row.difference_percent));
            }
            if with_linearised {
                let _ = write!(s, " {:>16}", percent(row.difference_vs_linearised_percent));
            }
            let _ = writeln!(s);
        }
        s
    }
}

/// A value as the table shows it, in the row's displayed unit.
fn format_value(key: &str, v: f64) -> String {
    if key.ends_with("_rad") {
        format!("{v:.5}")
    } else if key == "cab_mount_max_travel_m" {
        format!("{:.2}", 1e3 * v)
    } else if key.ends_with("_s") {
        format!("{v:.3}")
    } else {
        format!("{v:.4}")
    }
}
