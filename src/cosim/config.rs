//! What a co-simulation's truck is: the file an exported FMU carries in its `resources/`
//! (`truckride.toml`), written by `truckride fmu` and read at instantiation. Everything
//! else the FMU needs (the URDF, the truck file, presets, scenarios, the rig file) is
//! beside it.

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use super::CoSimError;
use crate::multibody::NonlinearEffects;
use crate::rig::{RigMode, RigSpec};
use crate::vehicle::{Description, Override, Truck, Variant};

/// The name of the configuration file in an FMU's resources.
pub const CONFIG_FILE: &str = "truckride.toml";

/// The truck of a co-simulation, the rig under it and its physics step.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CoSimConfig {
    /// The truck description file, relative to this file.
    pub truck: PathBuf,
    /// The parameter preset.
    pub preset: String,
    /// The design scenario of Table 4.3, if any.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub scenario: Option<u32>,
    /// Overrides `NAME.FIELD=VALUE` applied when the FMU was exported (its parameters'
    /// start values include them).
    #[serde(default)]
    pub set: Vec<String>,
    /// `ideal` (the plates move as the inputs say) or `servo` (the servo-hydraulic
    /// actuators follow the inputs as commands).
    pub rig: RigMode,
    /// The internal physics step, s (a parameter of the FMU; this is its start value).
    pub time_step_s: f64,
    /// The nonlinear effects' start values.
    pub multibody: NonlinearEffects,
}

impl CoSimConfig {
    /// Reads the configuration in `resources`.
    pub fn load(resources: &Path) -> Result<Self, CoSimError> {
        let path = resources.join(CONFIG_FILE);
        let text = crate::source::read_text(&path).map_err(|e| CoSimError::Resources {
            problem: e.to_string(),
        })?;
        let config: CoSimConfig = toml::from_str(&text).map_err(|e| CoSimError::Resources {
            problem: format!("{}: {e}", path.display()),
        })?;
        if !(config.time_step_s.is_finite() && config.time_step_s > 0.0) {
            return Err(CoSimError::Resources {
                problem: format!(
                    "{}: time_step_s = {} must be positive and finite",
                    path.display(),
                    config.time_step_s
                ),
            });
        }
        Ok(config)
    }

    /// The text of the file.
    pub fn to_toml(&self) -> String {
        format!(
            "# What this FMU's truck is, written by `truckride fmu` and read when it is\n# instantiated; the truck's files are beside it.\n{}",
            toml::to_string(self).expect("a configuration serialises")
        )
    }

    /// The truck description in `resources`.
    pub fn description(&self, resources: &Path) -> Result<Description, CoSimError> {
        Ok(Description::load(&resources.join(&self.truck))?)
    }

    /// The variant: the preset, the scenario, the export's overrides then `more`.
    pub fn variant(&self, more: Vec<Override>) -> Result<Variant, CoSimError> {
        let mut overrides = Override::parse_all(&self.set, "the FMU's export (--set)")?;
        overrides.extend(more);
        Ok(Variant {
            preset: self.preset.clone(),
            scenario: self.scenario,
            overrides,
        })
    }

    /// The truck with the export's overrides and `more`.
    pub fn truck(
        &self,
        description: &Description,
        more: Vec<Override>,
    ) -> Result<Truck, CoSimError> {
        Ok(description.truck(&self.variant(more)?)?)
    }

    /// The rig table a scene would have.
    pub fn rig_spec(&self) -> RigSpec {
        RigSpec {
            mode: self.rig,
            ..RigSpec::default()
        }
    }
}
