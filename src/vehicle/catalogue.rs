//! Named presets and the design scenarios of Table 4.3, read from `models/`.

use std::path::Path;

use serde::Deserialize;

use super::error::ModelError;
use super::overrides::Override;
use super::read_text;
use crate::kinds::groups::{CABIN_MOUNT_FRONT, CABIN_MOUNT_REAR};

/// A named parameter set: overrides applied to the truck file as written.
#[derive(Debug, Clone, PartialEq)]
pub struct Preset {
    /// Name (`table-4.2`, `matlab-listing`).
    pub name: String,
    /// What it is and where it comes from.
    pub description: String,
    /// The overrides, in file order.
    pub overrides: Vec<Override>,
}

impl Preset {
    /// The truck file as written, when no preset file is given.
    pub(crate) fn identity() -> Self {
        Preset {
            name: super::DEFAULT_PRESET.to_string(),
            description: "the truck file as written".to_string(),
            overrides: Vec::new(),
        }
    }
}

/// A cabin-suspension design scenario of Table 4.3: per-mount rates and dampings of the
/// front (k5, c5) and rear (k6, c6) cabin mounts.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    /// Scenario number, 1..=12.
    pub number: u32,
    /// A short label.
    pub label: Option<String>,
    /// Why a value differs from the printed table, where it does.
    pub note: Option<String>,
    /// Front cabin mount rate, N/m.
    pub k5: f64,
    /// Front cabin mount damping, N s/m.
    pub c5: f64,
    /// Rear cabin mount rate, N/m.
    pub k6: f64,
    /// Rear cabin mount damping, N s/m.
    pub c6: f64,
}

impl Scenario {
    /// The scenario as overrides on the `cabin_mount_front` and `cabin_mount_rear`
    /// groups.
    pub fn overrides(&self) -> Vec<Override> {
        let origin = format!("design scenario {}", self.number);
        [
            (CABIN_MOUNT_FRONT, "k", self.k5),
            (CABIN_MOUNT_FRONT, "c", self.c5),
            (CABIN_MOUNT_REAR, "k", self.k6),
            (CABIN_MOUNT_REAR, "c", self.c6),
        ]
        .into_iter()
        .map(|(target, field, value)| Override {
            target: target.into(),
            field: field.into(),
            value,
            origin: origin.clone(),
        })
        .collect()
    }
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct PresetFile {
    preset: Vec<PresetEntry>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct PresetEntry {
    name: String,
    description: String,
    #[serde(default)]
    set: toml::Table,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct ScenarioFile {
    scenario: Vec<Scenario>,
}

/// Turns a TOML table of `"NAME.FIELD" = value` into overrides.
pub(crate) fn overrides_from_table(
    table: &toml::Table,
    origin: &str,
) -> Result<Vec<Override>, ModelError> {
    table
        .iter()
        .map(|(key, value)| {
            let v = match value {
                toml::Value::Float(f) => *f,
                toml::Value::Integer(i) => *i as f64,
                other => {
                    return Err(ModelError::BadOverride {
                        origin: origin.to_string(),
                        text: format!("{key} = {other}"),
                        problem: "the value must be a number".into(),
                    });
                }
            };
            Override::from_key(key, v, origin)
        })
        .collect()
}

pub(crate) fn read_presets(path: &Path) -> Result<Vec<Preset>, ModelError> {
    let text = read_text(path)?;
    let file: PresetFile = toml::from_str(&text).map_err(|e| ModelError::Syntax {
        path: path.to_path_buf(),
        message: e.to_string(),
    })?;
    let mut seen = std::collections::HashSet::new();
    for p in &file.preset {
        if !seen.insert(p.name.as_str()) {
            return Err(ModelError::Syntax {
                path: path.to_path_buf(),
                message: format!("preset '{}' is declared twice", p.name),
            });
        }
    }
    file.preset
        .into_iter()
        .map(|p| {
            let origin = format!("{} (preset '{}')", path.display(), p.name);
            Ok(Preset {
                overrides: overrides_from_table(&p.set, &origin)?,
                name: p.name,
                description: p.description,
            })
        })
        .collect()
}

pub(crate) fn read_scenarios(path: &Path) -> Result<Vec<Scenario>, ModelError> {
    let text = read_text(path)?;
    let file: ScenarioFile = toml::from_str(&text).map_err(|e| ModelError::Syntax {
        path: path.to_path_buf(),
        message: e.to_string(),
    })?;
    let mut seen = std::collections::HashSet::new();
    for s in &file.scenario {
        if !seen.insert(s.number) {
            return Err(ModelError::Syntax {
                path: path.to_path_buf(),
                message: format!(
                    "scenario {} is declared twice (line {})",
                    s.number,
                    super::urdf::line_of(&text, &format!("number = {}", s.number))
                        .map_or("?".to_string(), |l| l.to_string())
                ),
            });
        }
        for (name, v) in [("k5", s.k5), ("c5", s.c5), ("k6", s.k6), ("c6", s.c6)] {
            if !(v.is_finite() && v >= 0.0) {
                return Err(ModelError::Syntax {
                    path: path.to_path_buf(),
                    message: format!(
                        "scenario {}: {name} = {v} must be a finite, non-negative number",
                        s.number
                    ),
                });
            }
        }
    }
    Ok(file.scenario)
}

pub(crate) fn scenario_range(scenarios: &[Scenario]) -> String {
    match (
        scenarios.iter().map(|s| s.number).min(),
        scenarios.iter().map(|s| s.number).max(),
    ) {
        (Some(lo), Some(hi)) => format!("{lo} to {hi}"),
        _ => "none (no scenario file)".into(),
    }
}
