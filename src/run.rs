//! Running a scene: build the truck and the excitation once, drive each model with it,
//! collect the series in one shape and summarise them.

use std::collections::BTreeMap;

use crate::excitation::Excitation;
use crate::linear::{HalfTruck, HalfTruckDof, LinearError, LinearResponse, RoadSamples};
use crate::report::{self, RunSummary};
use crate::scene::{ModelKind, Scene, SceneError};
use crate::series::{Series, names};
use crate::vehicle::{Description, ModelError, Plate, Truck};

/// Errors of a run.
#[derive(Debug, thiserror::Error)]
pub enum RunError {
    /// The scene is wrong.
    #[error(transparent)]
    Scene(#[from] SceneError),
    /// The truck description is wrong.
    #[error(transparent)]
    Model(#[from] ModelError),
    /// The linear model failed.
    #[error("linear model: {0}")]
    Linear(#[from] LinearError),
    /// A model that this build does not have.
    #[error("the {0} model is not available in this build; use --model linear")]
    Unavailable(&'static str),
}

/// One model's result.
#[derive(Debug, Clone)]
pub struct ModelRun {
    /// Which model.
    pub kind: ModelKind,
    /// Its series at the output rate.
    pub series: Series,
}

/// The result of running a scene.
#[derive(Debug, Clone)]
pub struct RunOutput {
    /// The scene as run (with command-line choices applied).
    pub scene: Scene,
    /// The truck as built.
    pub truck: Truck,
    /// Plate motions at the output rate.
    pub plates: crate::excitation::PlateSamples,
    /// Each model's result.
    pub models: Vec<ModelRun>,
}

/// Runs `scene` through `models`.
pub fn run_scene(
    scene: &Scene,
    description: &Description,
    models: &[ModelKind],
) -> Result<RunOutput, RunError> {
    let truck = scene.truck(description)?;
    let step = scene.output_step_s();
    let excitation = scene.excitation(&truck, step)?;
    let n = scene.output_samples();
    let plates = excitation.sample(step, n);
    let mut out = Vec::new();
    for &kind in models {
        let series = match kind {
            ModelKind::Linear => linear_series(&truck, &plates)?.2,
            ModelKind::Multibody => return Err(RunError::Unavailable("multibody")),
        };
        out.push(ModelRun { kind, series });
    }
    Ok(RunOutput {
        scene: scene.clone(),
        truck,
        plates,
        models: out,
    })
}

/// The half truck's inputs from plate samples: each axle's mean.
pub fn road_samples(plates: &crate::excitation::PlateSamples) -> RoadSamples {
    RoadSamples {
        step_s: plates.step_s,
        displacement_m: plates
            .displacement_m
            .iter()
            .map(HalfTruck::axle_inputs)
            .collect(),
        velocity_m_s: plates
            .velocity_m_s
            .iter()
            .map(HalfTruck::axle_inputs)
            .collect(),
    }
}

/// Runs the linear model on sampled plate motions; returns the model, its response and
/// its series.
pub fn linear_series(
    truck: &Truck,
    plates: &crate::excitation::PlateSamples,
) -> Result<(HalfTruck, LinearResponse, Series), LinearError> {
    let model = HalfTruck::from_truck(truck)?;
    let response = model.simulate(&road_samples(plates))?;
    let mut s = Series {
        time_s: response.time_s(),
        ..Series::default()
    };
    for dof in HalfTruckDof::ALL {
        let [d, v, a] = names::dof(dof.name(), dof.is_rotation());
        s.push(d, response.displacement(dof));
        s.push(v, response.velocity(dof));
        s.push(a, response.acceleration(dof));
    }
    for (i, e) in model.elements.iter().enumerate() {
        s.push(names::deflection(&e.name), response.deflection(i));
        let force = response.force(i);
        if e.is_tyre {
            let load = force.iter().map(|f| f + model.static_force_n[i]).collect();
            s.push(names::tyre_load(&e.name), load);
        }
        s.push(names::force(&e.name), force);
        s.static_force_n
            .insert(e.name.clone(), model.static_force_n[i]);
    }
    for p in Plate::ALL {
        s.push(
            names::plate(p.as_str()),
            plates.displacement_m.iter().map(|d| d[p.index()]).collect(),
        );
    }
    Ok((model, response, s))
}

impl RunOutput {
    /// The summary of every model.
    pub fn summary(&self) -> RunSummary {
        let element_groups: Vec<String> =
            self.truck.groups().into_iter().map(String::from).collect();
        let tyre_groups: Vec<String> = self
            .truck
            .groups()
            .into_iter()
            .filter(|g| {
                self.truck
                    .group(g)
                    .all(|e| e.role == crate::vehicle::ElementRole::Tyre)
            })
            .map(String::from)
            .collect();
        let models: BTreeMap<String, _> = self
            .models
            .iter()
            .map(|m| {
                (
                    m.kind.as_str().to_string(),
                    report::summarise(&m.series, &element_groups, &tyre_groups),
                )
            })
            .collect();
        RunSummary {
            scene: self.scene.path.display().to_string(),
            description: self.scene.description.clone(),
            preset: self.scene.variant.preset.clone(),
            scenario: self.scene.variant.scenario,
            overrides: self
                .scene
                .variant
                .overrides
                .iter()
                .map(|o| o.text())
                .collect(),
            duration_s: self.scene.duration_s,
            output_rate_hz: self.scene.output_rate_hz,
            models,
        }
    }
}

/// Convenience: the excitation of a scene for a truck at the output step.
pub fn scene_excitation(scene: &Scene, truck: &Truck) -> Result<Excitation, SceneError> {
    scene.excitation(truck, scene.output_step_s())
}
