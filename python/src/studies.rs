//! The studies from Python: Table 4.3's scenarios, the models compared across bumps, the
//! cab-mount sweep and the optimiser, each returning its command's `--json` text.

use std::path::PathBuf;

use pyo3::prelude::*;
use truckride::run::RunError;
use truckride::scene::ModelKind;

use crate::{Error, SceneError, SimulationError, error_of, scene_and_description};

/// `scenarios --json`: the twelve design scenarios of Table 4.3 (or `only` some, with
/// scenario 1, the reference) through `models`, the GIL released.
#[pyfunction]
#[pyo3(signature = (scene=None, scene_json=None, models=vec!["linear".to_string(), "multibody".to_string()], only=Vec::new(), truck=None, preset=None, set=Vec::new()))]
#[allow(clippy::too_many_arguments)]
pub fn scenarios(
    py: Python<'_>,
    scene: Option<PathBuf>,
    scene_json: Option<String>,
    models: Vec<String>,
    only: Vec<u32>,
    truck: Option<PathBuf>,
    preset: Option<String>,
    set: Vec<String>,
) -> PyResult<String> {
    let (scene, description) = scene_and_description(scene, scene_json, truck, preset, None, &set)?;
    let mut kinds = Vec::new();
    for m in &models {
        let k = match m.as_str() {
            "linear" => ModelKind::Linear,
            "multibody" => ModelKind::Multibody,
            other => {
                return Err(SceneError::new_err(format!(
                    "models: unknown model '{other}'; use linear, multibody or both"
                )));
            }
        };
        if !kinds.contains(&k) {
            kinds.push(k);
        }
    }
    let rows = py
        .detach(|| truckride::study::scenarios::run(&scene, &description, &kinds, &only))
        .map_err(|e| SimulationError::new_err(e.to_string()))?;
    study_json(&serde_json::json!({
        "scene": scene.path.display().to_string(),
        "description": scene.description,
        "scenarios": rows,
    }))
}

/// `compare --json`: the half truck against the 3D truck across bump heights and speeds,
/// and which nonlinear effect makes them differ; the GIL released.
#[pyfunction]
#[pyo3(signature = (scene=None, scene_json=None, heights_m=Vec::new(), speeds_kmh=Vec::new(), length_m=0.5, attribution=true, tyre_envelope="point", truck=None, preset=None, scenario=None, set=Vec::new()))]
#[allow(clippy::too_many_arguments)]
pub fn compare(
    py: Python<'_>,
    scene: Option<PathBuf>,
    scene_json: Option<String>,
    heights_m: Vec<f64>,
    speeds_kmh: Vec<f64>,
    length_m: f64,
    attribution: bool,
    tyre_envelope: &str,
    truck: Option<PathBuf>,
    preset: Option<String>,
    scenario: Option<u32>,
    set: Vec<String>,
) -> PyResult<String> {
    use truckride::excitation::TyreEnvelope;
    use truckride::study::compare::{CompareSpec, DEFAULT_HEIGHTS_M, DEFAULT_SPEEDS_KMH};
    let (scene, description) =
        scene_and_description(scene, scene_json, truck, preset, scenario, &set)?;
    let or = |v: Vec<f64>, d: &[f64]| if v.is_empty() { d.to_vec() } else { v };
    let spec = CompareSpec {
        heights_m: or(heights_m, &DEFAULT_HEIGHTS_M),
        speeds_kmh: or(speeds_kmh, &DEFAULT_SPEEDS_KMH),
        length_m,
        attribute: attribution,
        tyre_envelope: match tyre_envelope {
            "point" => TyreEnvelope::Point,
            "disc" => TyreEnvelope::Disc,
            "flexible" => TyreEnvelope::Flexible,
            other => {
                return Err(SceneError::new_err(format!(
                    "tyre_envelope = '{other}': point, disc or flexible"
                )));
            }
        },
    };
    let result = py
        .detach(|| truckride::study::compare::run(&scene, &description, &spec))
        .map_err(|e| SimulationError::new_err(e.to_string()))?;
    study_json(&result)
}

/// A study's `--json`: its result and the charts `--plot` writes (none from Python).
fn study_json(result: &impl serde::Serialize) -> PyResult<String> {
    let mut v = serde_json::to_value(result).map_err(|e| Error::new_err(e.to_string()))?;
    v["plots"] = serde_json::json!([]);
    Ok(v.to_string())
}

/// The road of a study: the scene's, or an ISO 8608 road (the CLI's `--road`, `--class`,
/// `--speed-kmh`, `--tracks`, `--seed`, `--duration-s`).
fn road_of(
    road: &str,
    road_class: &str,
    speed_kmh: f64,
    tracks: &str,
    seed: u64,
    duration_s: Option<f64>,
    model: truckride::study::sweep::SweepModel,
) -> PyResult<truckride::study::sweep::Road> {
    use truckride::excitation::TrackCoherence;
    use truckride::study::sweep::{IsoRoad, Road};
    let bad = |t: String| SceneError::new_err(t);
    Ok(match road {
        "scene" => Road::Scene,
        "iso8608" => {
            let tracks = match tracks {
                "independent" => TrackCoherence::Independent,
                "identical" => TrackCoherence::Identical,
                other => return Err(bad(format!("tracks = '{other}': independent or identical"))),
            };
            let r = IsoRoad::for_study(
                road_class,
                speed_kmh,
                tracks,
                seed,
                duration_s,
                model,
                "duration_s",
            )
            .map_err(|e| bad(e.to_string()))?;
            Road::Iso8608(r)
        }
        other => return Err(bad(format!("road = '{other}': scene or iso8608"))),
    })
}

/// `NAME.FIELD=FROM:TO[:N]` design parameters, read as `--param` reads them.
fn parameters_of(texts: &[String]) -> PyResult<Vec<truckride::study::design::Parameter>> {
    texts
        .iter()
        .map(|p| {
            truckride::study::design::Parameter::parse(p, "parameters")
                .map_err(|e| SceneError::new_err(e.to_string()))
        })
        .collect()
}

/// `METRIC<=LIMIT` or `METRIC>=LIMIT` constraints, read as `--constraint` reads them.
fn constraints_of(texts: &[String]) -> PyResult<Vec<truckride::study::design::Constraint>> {
    texts
        .iter()
        .map(|c| {
            truckride::study::design::Constraint::parse(c)
                .map_err(|e| SceneError::new_err(e.to_string()))
        })
        .collect()
}

fn sweep_model(model: &str) -> PyResult<truckride::study::sweep::SweepModel> {
    use truckride::study::sweep::SweepModel;
    match model {
        "linear" => Ok(SweepModel::Linear),
        "multibody" => Ok(SweepModel::Multibody),
        other => Err(SceneError::new_err(format!(
            "model = '{other}': linear or multibody"
        ))),
    }
}

/// `optimise --json`: constrained minimisation over any parameters (`NAME.FIELD=FROM:TO`),
/// a Sobol start then Nelder-Mead, the optimum confirmed by a full run; the GIL
/// released.
#[pyfunction]
#[pyo3(signature = (parameters, scene=None, scene_json=None, objective=None, constraints=Vec::new(), initial_samples=16, max_evaluations=300, model="linear", road="scene", road_class="C", speed_kmh=60.0, tracks="independent", seed=1, duration_s=None, truck=None, preset=None, scenario=None, set=Vec::new()))]
#[allow(clippy::too_many_arguments)]
pub fn optimise(
    py: Python<'_>,
    parameters: Vec<String>,
    scene: Option<PathBuf>,
    scene_json: Option<String>,
    objective: Option<String>,
    constraints: Vec<String>,
    initial_samples: usize,
    max_evaluations: usize,
    model: &str,
    road: &str,
    road_class: &str,
    speed_kmh: f64,
    tracks: &str,
    seed: u64,
    duration_s: Option<f64>,
    truck: Option<PathBuf>,
    preset: Option<String>,
    scenario: Option<u32>,
    set: Vec<String>,
) -> PyResult<(String, Vec<String>)> {
    use truckride::study::design::DEFAULT_OBJECTIVE;
    use truckride::study::optimise::OptimiseSpec;
    let bad = |t: String| SceneError::new_err(t);
    let (scene, description) =
        scene_and_description(scene, scene_json, truck, preset, scenario, &set)?;
    if parameters.is_empty() {
        return Err(bad(
            "parameters: name at least one NAME.FIELD=FROM:TO".into()
        ));
    }
    if initial_samples == 0 {
        return Err(bad(
            "initial_samples 0: the search starts from the best of at least one design".into(),
        ));
    }
    let model = sweep_model(model)?;
    let spec = OptimiseSpec {
        parameters: parameters_of(&parameters)?,
        model,
        road: road_of(road, road_class, speed_kmh, tracks, seed, duration_s, model)?,
        objective: objective.unwrap_or_else(|| DEFAULT_OBJECTIVE.to_string()),
        constraints: constraints_of(&constraints)?,
        seed,
        initial_samples,
        max_evaluations,
    };
    let result = py
        .detach(|| truckride::study::optimise::optimise(&scene, &description, &spec))
        .map_err(|e| SimulationError::new_err(e.to_string()))?;
    Ok((study_json(&result)?, result.header.warnings.clone()))
}

/// `sweep --k FROM:TO:N --c FROM:TO:N --json`: the cab-mount grid of rate and damping,
/// its constraints and optimum, on the scene's road or an ISO 8608 road; the GIL
/// released.
#[pyfunction]
#[pyo3(signature = (k, c, scene=None, scene_json=None, mounts="both", model="linear", road="scene", road_class="C", speed_kmh=60.0, tracks="independent", seed=1, duration_s=None, max_travel_m=None, min_seat_hz=1.0, cross_check=true, truck=None, preset=None, scenario=None, set=Vec::new()))]
#[allow(clippy::too_many_arguments)]
pub fn sweep(
    py: Python<'_>,
    k: &str,
    c: &str,
    scene: Option<PathBuf>,
    scene_json: Option<String>,
    mounts: &str,
    model: &str,
    road: &str,
    road_class: &str,
    speed_kmh: f64,
    tracks: &str,
    seed: u64,
    duration_s: Option<f64>,
    max_travel_m: Option<f64>,
    min_seat_hz: f64,
    cross_check: bool,
    truck: Option<PathBuf>,
    preset: Option<String>,
    scenario: Option<u32>,
    set: Vec<String>,
) -> PyResult<String> {
    use truckride::study::GridAxis;
    use truckride::study::sweep::{Constraints, Mounts, SweepSpec};
    let bad = |t: String| SceneError::new_err(t);
    let (scene, description) =
        scene_and_description(scene, scene_json, truck, preset, scenario, &set)?;
    let model = sweep_model(model)?;
    let road = road_of(road, road_class, speed_kmh, tracks, seed, duration_s, model)?;
    let grid = |text: &str, what: &str| GridAxis::parse(text, what).map_err(|e| bad(e.to_string()));
    let built = scene
        .truck(&description)
        .map_err(|e| error_of(&RunError::Scene(e)))?;
    let mut constraints = Constraints::for_truck(&built);
    if let Some(t) = max_travel_m {
        constraints.max_travel_m = t;
    }
    constraints.min_seat_hz = min_seat_hz;
    let spec = SweepSpec {
        k: grid(k, "k")?,
        c: grid(c, "c")?,
        mounts: match mounts {
            "both" => Mounts::Both,
            "front" => Mounts::Front,
            "rear" => Mounts::Rear,
            other => return Err(bad(format!("mounts = '{other}': both, front or rear"))),
        },
        model,
        road,
        constraints: Some(constraints),
        cross_check,
    };
    let result = py
        .detach(|| truckride::study::sweep::run(&scene, &description, &spec))
        .map_err(|e| SimulationError::new_err(e.to_string()))?;
    study_json(&result)
}

/// `sweep --param NAME.FIELD=FROM:TO[:N] ... --json`: a study over any parameters (a grid,
/// a Latin hypercube or a Sobol sample), each design's metrics, the objective and its
/// constraints, and the best feasible design; the GIL released.
#[pyfunction]
#[pyo3(signature = (parameters, scene=None, scene_json=None, design="grid", samples=None, objective=None, constraints=Vec::new(), model="linear", road="scene", road_class="C", speed_kmh=60.0, tracks="independent", seed=1, duration_s=None, truck=None, preset=None, scenario=None, set=Vec::new()))]
#[allow(clippy::too_many_arguments)]
pub fn study(
    py: Python<'_>,
    parameters: Vec<String>,
    scene: Option<PathBuf>,
    scene_json: Option<String>,
    design: &str,
    samples: Option<usize>,
    objective: Option<String>,
    constraints: Vec<String>,
    model: &str,
    road: &str,
    road_class: &str,
    speed_kmh: f64,
    tracks: &str,
    seed: u64,
    duration_s: Option<f64>,
    truck: Option<PathBuf>,
    preset: Option<String>,
    scenario: Option<u32>,
    set: Vec<String>,
) -> PyResult<(String, Vec<String>)> {
    use truckride::study::design::{self, DEFAULT_OBJECTIVE, Sampling, Shard, StudySpec};
    let bad = |t: String| SceneError::new_err(t);
    let (scene, description) =
        scene_and_description(scene, scene_json, truck, preset, scenario, &set)?;
    if parameters.is_empty() {
        return Err(bad(
            "parameters: name at least one NAME.FIELD=FROM:TO[:N]".into()
        ));
    }
    let count = || {
        samples.ok_or_else(|| {
            bad(format!(
                "design = '{design}' needs samples (how many designs)"
            ))
        })
    };
    let sampling = match design {
        "grid" if samples.is_none() => Sampling::Grid,
        "grid" => {
            return Err(bad(
                "samples is for design = 'lhs' or 'sobol'; a grid has FROM:TO:N per parameter"
                    .into(),
            ));
        }
        "lhs" => Sampling::Lhs {
            samples: count()?,
            seed,
        },
        "sobol" => Sampling::Sobol {
            samples: count()?,
            seed,
        },
        other => return Err(bad(format!("design = '{other}': grid, lhs or sobol"))),
    };
    let model = sweep_model(model)?;
    let spec = StudySpec {
        parameters: parameters_of(&parameters)?,
        sampling,
        model,
        road: road_of(road, road_class, speed_kmh, tracks, seed, duration_s, model)?,
        objective: objective.unwrap_or_else(|| DEFAULT_OBJECTIVE.to_string()),
        constraints: constraints_of(&constraints)?,
    };
    let prepared = design::prepare(&scene, &description, &spec).map_err(|e| bad(e.to_string()))?;
    let warnings = prepared.header.warnings.clone();
    let designs = py.detach(|| prepared.run(Shard::WHOLE));
    let result = design::assemble(prepared.header, designs)
        .map_err(|e| SimulationError::new_err(e.to_string()))?;
    Ok((study_json(&result)?, warnings))
}
