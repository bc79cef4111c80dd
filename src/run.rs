//! Running a scene: build the truck and the excitation once, drive each model with it,
//! collect the series in one shape and summarise them.

use std::collections::BTreeMap;

use crate::excitation::Excitation;
use crate::linear::{HalfTruck, HalfTruckDof, LinearError, LinearResponse, RoadSamples};
use crate::multibody::{LiftOff, MultibodyError, MultibodyModel, Simulation};
use crate::report::{self, RunSummary};
use crate::rig::{OnLimit, Rig, RigMode};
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
    /// The multibody model failed.
    #[error(transparent)]
    Multibody(#[from] MultibodyError),
    /// The scene's physics step does not suit the multibody model.
    #[error("{}: time_step_s = {step_s}: {error}", scene.display())]
    Step {
        /// The scene file.
        scene: std::path::PathBuf,
        /// The step, s.
        step_s: f64,
        /// Why not.
        error: MultibodyError,
    },
    /// The multibody run diverged, and the input is implausible in a way that explains
    /// it.
    #[error("{error}; the input is implausible: {causes}")]
    DivergedOnInput {
        /// The divergence.
        error: MultibodyError,
        /// The warnings that name the input.
        causes: String,
    },
    /// The recording failed.
    #[error(transparent)]
    Recording(#[from] crate::recording::RecordingError),
    /// The command exceeds a limit of the rig, with `on_limit = "abort"`.
    #[error(
        "{}: the command exceeds the rig's limits (on_limit = \"abort\"): {}",
        scene.display(),
        exceeded.join("; ")
    )]
    RigLimits {
        /// The scene file.
        scene: std::path::PathBuf,
        /// Each limit, described.
        exceeded: Vec<String>,
    },
    /// A model's series lacks a channel its summary needs.
    #[error(transparent)]
    MissingChannel(#[from] crate::series::MissingChannel),
    /// The truck's own weight would compress an element beyond its length.
    #[error(
        "{}: element group '{group}': the truck's weight compresses it by {deflection_m:.3} m, more than its own length of {length_m:.3} m: is its k right (N/m)?",
        file.display()
    )]
    StaticDeflection {
        /// The truck file.
        file: std::path::PathBuf,
        /// The element group.
        group: String,
        /// Its static deflection, m.
        deflection_m: f64,
        /// The distance between its attachment points, m.
        length_m: f64,
    },
}

/// Checks the truck's static state: an element compressed beyond its own length by the
/// truck's weight is an error, one that sags more than
/// [`crate::limits::PLAUSIBLE_STATIC_DEFLECTION_M`] a warning.
pub fn static_checks(truck: &Truck) -> Result<Vec<String>, RunError> {
    let Ok(half) = HalfTruck::from_truck(truck) else {
        return Ok(Vec::new());
    };
    let mut warnings = Vec::new();
    for (i, e) in half.elements.iter().enumerate() {
        if e.stiffness_n_m <= 0.0 {
            continue;
        }
        let deflection_m = half.static_force_n[i] / e.stiffness_n_m;
        let length_m = truck
            .group(&e.name)
            .map(|m| (m.child_point_m.z - m.parent_point_m.z).abs())
            .fold(f64::INFINITY, f64::min);
        if deflection_m >= length_m {
            return Err(RunError::StaticDeflection {
                file: truck.truck_file.clone(),
                group: e.name.clone(),
                deflection_m,
                length_m,
            });
        }
        if deflection_m.abs() > crate::limits::PLAUSIBLE_STATIC_DEFLECTION_M {
            warnings.push(format!(
                "{}: element group '{}' sags {deflection_m:.3} m under the truck's weight (more than {} m): is its k right?",
                truck.truck_file.display(),
                e.name,
                crate::limits::PLAUSIBLE_STATIC_DEFLECTION_M
            ));
        }
    }
    Ok(warnings)
}

/// Warnings on plate motions that look like a unit mistake: a displacement more than any
/// rig's stroke (the rig's own limits are checked by [`crate::rig::check_command`]).
pub fn plate_warnings(plates: &crate::excitation::PlateSamples) -> Vec<String> {
    use crate::limits::PLAUSIBLE_PLATE_DISPLACEMENT_M;
    let mut out = Vec::new();
    for p in Plate::ALL {
        let k = p.index();
        let (i, d) = plates
            .displacement_m
            .iter()
            .enumerate()
            .map(|(i, v)| (i, v[k].abs()))
            .fold((0, 0.0f64), |a, b| if b.1 > a.1 { b } else { a });
        if d > PLAUSIBLE_PLATE_DISPLACEMENT_M {
            out.push(format!(
                "the excitation moves plate {} by {d:.3} m (at t = {:.3} s), more than a rig's stroke (about {PLAUSIBLE_PLATE_DISPLACEMENT_M} m at most): are the values in mm?",
                p.as_str(),
                i as f64 * plates.step_s
            ));
        }
    }
    out
}

/// One model's result.
#[derive(Debug, Clone)]
pub struct ModelRun {
    /// Which model.
    pub kind: ModelKind,
    /// Its series at the output rate.
    pub series: Series,
    /// Per tyre, whether and when it left its plate (multibody only).
    pub lift_off: Option<BTreeMap<String, LiftOff>>,
    /// Body poses at the animation rate (multibody only).
    pub frames: Vec<crate::multibody::Frame>,
    /// What the rig did (multibody only).
    pub rig: Option<crate::multibody::RigRun>,
    /// Whether the plate motion that drove it was the rig's achieved one (the half truck
    /// and the linearised truck behind a servo rig), not the command.
    pub driven_by_achieved: bool,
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
    /// Input that is legal but implausible: the truck's, the scene's, the run's.
    pub warnings: Vec<String>,
    /// The rig the multibody model ran on.
    pub rig: Rig,
    /// The limits the command exceeds (checked before the run).
    pub command_limits: Vec<crate::rig::LimitExceeded>,
    /// How the road sources' plate inputs were made (`point`, `disc`, ...).
    pub tyre_envelope: &'static str,
    summary: RunSummary,
}

/// Runs `scene` through `models`.
pub fn run_scene(
    scene: &Scene,
    description: &Description,
    models: &[ModelKind],
) -> Result<RunOutput, RunError> {
    run_scene_with(scene, description, models, |_, _| Ok(()))
}

/// As [`run_scene`], handing each model's result to `on_model` as soon as it is done (a
/// recording can then write one model while the next one runs).
pub fn run_scene_with(
    scene: &Scene,
    description: &Description,
    models: &[ModelKind],
    on_model: impl FnMut(&Truck, &ModelRun) -> Result<(), RunError>,
) -> Result<RunOutput, RunError> {
    run_scene_driven(scene, description, models, None, on_model)
}

/// As [`run_scene_with`], with `drive` (when given) in place of the scene's excitation:
/// a drive file's plate commands, an iterated drive.
pub fn run_scene_driven(
    scene: &Scene,
    description: &Description,
    models: &[ModelKind],
    drive: Option<&Excitation>,
    mut on_model: impl FnMut(&Truck, &ModelRun) -> Result<(), RunError>,
) -> Result<RunOutput, RunError> {
    let truck = scene.truck(description)?;
    let rig = scene.rig(&truck, description)?;
    let mut warnings: Vec<String> = truck.warnings.clone();
    // The warnings that could explain a divergence: the rig's, the truck's sag and the
    // plates' motion.
    let mut causes: Vec<String> = rig
        .warnings
        .iter()
        .map(|w| format!("{}: rig: {w}", scene.path.display()))
        .collect();
    causes.extend(static_checks(&truck)?);
    warnings.extend(causes.iter().cloned());
    let step = scene.output_step_s();
    let excitation = match drive {
        Some(d) => d.clone(),
        None => scene.excitation(&truck, step)?,
    };
    warnings.extend(
        excitation
            .warnings()
            .iter()
            .map(|w| format!("{}: {w}", scene.path.display())),
    );
    let n = scene.output_samples();
    let plates = excitation.sample(step, n);
    let plate = plate_warnings(&plates);
    causes.extend(plate.iter().cloned());
    warnings.extend(
        plate
            .into_iter()
            .map(|w| format!("{}: {w}", scene.path.display())),
    );
    // The command against the rig's limits, at the rig's (the physics) step.
    let command_limits = crate::rig::check_command(
        &rig.limits(),
        &excitation,
        scene.time_step_s,
        scene.duration_s,
    );
    if !command_limits.is_empty() {
        let described: Vec<String> = command_limits.iter().map(|e| e.describe()).collect();
        if rig.on_limit == OnLimit::Abort {
            return Err(RunError::RigLimits {
                scene: scene.path.clone(),
                exceeded: described,
            });
        }
        for d in described {
            let w = format!("{}: rig: {d}", scene.path.display());
            causes.push(w.clone());
            warnings.push(w);
        }
    }
    if scene.duration_s < crate::limits::MIN_COMFORT_DURATION_S {
        warnings.push(format!(
            "{}: duration_s = {} s is too short for a sound ISO 2631-1 judgement (at least {} s)",
            scene.path.display(),
            scene.duration_s,
            crate::limits::MIN_COMFORT_DURATION_S
        ));
    }
    // Behind a servo rig, the half truck and the linearised truck are driven with the
    // plate motion the rig achieved in the 3D run: the 3D run goes first.
    let servo = rig.mode == RigMode::Servo;
    let mut order: Vec<ModelKind> = models.to_vec();
    if servo {
        order.sort_by_key(|k| *k != ModelKind::Multibody);
        if !order.contains(&ModelKind::Multibody) {
            order.insert(0, ModelKind::Multibody);
        }
    }
    let mut achieved: Option<crate::excitation::PlateSamples> = None;
    let mut out = Vec::new();
    for &kind in &order {
        let input = if servo {
            achieved.as_ref().unwrap_or(&plates)
        } else {
            &plates
        };
        let run = match kind {
            ModelKind::Linear => ModelRun {
                kind,
                series: linear_series(&truck, input)?.2,
                lift_off: None,
                frames: Vec::new(),
                rig: None,
                driven_by_achieved: servo,
            },
            ModelKind::Linearised => {
                let model = MultibodyModel::from_truck(&truck, scene.effects)?;
                ModelRun {
                    kind,
                    series: model.simulate_linearised(input)?.series,
                    lift_off: None,
                    frames: Vec::new(),
                    rig: None,
                    driven_by_achieved: servo,
                }
            }
            ModelKind::Multibody => {
                let model = MultibodyModel::from_truck(&truck, scene.effects)?;
                let sim = Simulation::on_rig(&model, &rig, scene.time_step_s).map_err(|error| {
                    RunError::Step {
                        scene: scene.path.clone(),
                        step_s: scene.time_step_s,
                        error,
                    }
                })?;
                let mb_excitation = match drive {
                    Some(d) => d.clone(),
                    None => scene.excitation(&truck, scene.time_step_s)?,
                };
                let animation_every = (1.0 / (scene.animation_rate_hz() * scene.time_step_s))
                    .round()
                    .max(1.0) as usize;
                let run = sim
                    .run(
                        &mb_excitation,
                        scene.duration_s,
                        scene.steps_per_output(),
                        animation_every,
                    )
                    .map_err(|error| match error {
                        MultibodyError::Diverged { .. } if !causes.is_empty() => {
                            RunError::DivergedOnInput {
                                error,
                                causes: causes.join("; "),
                            }
                        }
                        other => other.into(),
                    })?;
                for e in &run.rig.limits_exceeded {
                    warnings.push(format!("{}: rig: {}", scene.path.display(), e.describe()));
                }
                achieved = Some(run.rig.achieved.clone());
                ModelRun {
                    kind,
                    series: run.series,
                    lift_off: Some(run.lift_off),
                    frames: run.frames,
                    rig: Some(run.rig),
                    driven_by_achieved: false,
                }
            }
        };
        if models.contains(&kind) {
            on_model(&truck, &run)?;
            out.push(run);
        }
    }
    // In the order asked for.
    out.sort_by_key(|r| models.iter().position(|k| *k == r.kind));
    let tyre_envelope = excitation.tyre_envelope();
    let summary = summarise(
        scene,
        &truck,
        &rig,
        &command_limits,
        tyre_envelope,
        &out,
        &warnings,
    )?;
    Ok(RunOutput {
        scene: scene.clone(),
        truck,
        plates,
        models: out,
        warnings,
        rig,
        command_limits,
        tyre_envelope,
        summary,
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

/// What the half truck does not represent.
pub const LINEAR_NOT_MODELLED: [&str; 5] = [
    "roll",
    "lateral and longitudinal motion",
    "tyre lift-off (see tyres.NAME.tensile)",
    "bump stops",
    "large rotations",
];

/// What the summary needs to know of a model besides its series.
fn model_facts(
    truck: &Truck,
    scene: &Scene,
    rig: &Rig,
    command_limits: &[crate::rig::LimitExceeded],
    m: &ModelRun,
) -> report::ModelFacts {
    let input = if m.driven_by_achieved {
        "achieved"
    } else {
        "command"
    };
    let is_tyre = |g: &str| {
        truck
            .group(g)
            .all(|e| e.role == crate::vehicle::ElementRole::Tyre)
    };
    let pitch = vec!["cabin_pitch".to_string(), "chassis_pitch".to_string()];
    match m.kind {
        ModelKind::Linear => report::ModelFacts {
            model: m.kind.as_str().into(),
            angles: pitch,
            elements: truck
                .half_truck_groups()
                .iter()
                .map(|g| (g.to_string(), vec![g.to_string()]))
                .collect(),
            tyres: truck
                .groups()
                .into_iter()
                .filter(|g| is_tyre(g))
                .map(|g| (g.to_string(), vec![g.to_string()]))
                .collect(),
            lift_off: None,
            effects: Vec::new(),
            not_modelled: LINEAR_NOT_MODELLED.to_vec(),
            input,
            rig: None,
        },
        ModelKind::Linearised | ModelKind::Multibody => {
            let translational = |e: &&crate::vehicle::ForceElement| {
                e.law.motion() == crate::elements::Motion::Translation
            };
            let members = |g: &str| {
                truck
                    .group(g)
                    .filter(translational)
                    .map(|e| e.name.clone())
                    .collect::<Vec<_>>()
            };
            let mut elements: Vec<(String, Vec<String>)> = truck
                .groups()
                .iter()
                .map(|g| (g.to_string(), members(g)))
                .filter(|(_, m)| !m.is_empty())
                .collect();
            elements.extend(
                truck
                    .elements
                    .iter()
                    .filter(|e| e.group != e.name && translational(e))
                    .map(|e| (e.name.clone(), vec![e.name.clone()])),
            );
            let mut tyres: Vec<(String, Vec<String>)> = truck
                .groups()
                .into_iter()
                .filter(|g| is_tyre(g))
                .map(|g| (g.to_string(), members(g)))
                .collect();
            tyres.extend(
                truck
                    .elements
                    .iter()
                    .filter(|e| e.role == crate::vehicle::ElementRole::Tyre && e.group != e.name)
                    .map(|e| (e.name.clone(), vec![e.name.clone()])),
            );
            let effects = if m.kind == ModelKind::Linearised {
                scene.effects.linear_part()
            } else {
                scene.effects
            };
            let all = crate::multibody::NonlinearEffects::default();
            let not_modelled = all
                .active()
                .into_iter()
                .filter(|e| !effects.active().contains(e))
                .collect();
            let mut angles = pitch;
            angles.extend(["cabin_roll".to_string(), "chassis_roll".to_string()]);
            let rig = m.rig.as_ref().map(|r| crate::rig::RigSummary {
                mode: rig.mode,
                plates: Plate::ALL
                    .iter()
                    .map(|p| {
                        let [d, v, a, f] = r.peaks[p.index()];
                        (
                            p.as_str().to_string(),
                            crate::rig::PlatePeaks {
                                max_displacement_m: d,
                                max_velocity_m_s: v,
                                max_acceleration_m_s2: a,
                                max_force_n: f,
                            },
                        )
                    })
                    .collect(),
                limits_exceeded: command_limits
                    .iter()
                    .chain(&r.limits_exceeded)
                    .cloned()
                    .collect(),
            });
            report::ModelFacts {
                model: m.kind.as_str().into(),
                angles,
                elements,
                tyres,
                lift_off: m.lift_off.clone(),
                effects: effects.active(),
                not_modelled,
                input,
                rig,
            }
        }
    }
}

/// The summary of a run's models.
fn summarise(
    scene: &Scene,
    truck: &Truck,
    rig: &Rig,
    command_limits: &[crate::rig::LimitExceeded],
    tyre_envelope: &str,
    models: &[ModelRun],
    warnings: &[String],
) -> Result<RunSummary, RunError> {
    let mut summaries = BTreeMap::new();
    for m in models {
        let facts = model_facts(truck, scene, rig, command_limits, m);
        summaries.insert(
            m.kind.as_str().to_string(),
            report::summarise(&m.series, facts)?,
        );
    }
    // The cab's rattle space: the travel of the cabin mounts' groups.
    let cab_mounts: Vec<String> = truck
        .groups()
        .into_iter()
        .filter(|g| {
            truck
                .group(g)
                .all(|e| e.role == crate::vehicle::ElementRole::CabinMount)
        })
        .map(String::from)
        .collect();
    let comparison = report::comparison::compare(&summaries, &cab_mounts);
    Ok(RunSummary {
        scene: scene.path.display().to_string(),
        description: scene.description.clone(),
        preset: scene.variant.preset.clone(),
        scenario: scene.variant.scenario,
        overrides: scene.variant.overrides.iter().map(|o| o.text()).collect(),
        duration_s: scene.duration_s,
        output_rate_hz: scene.output_rate_hz,
        tyre_envelope: tyre_envelope.to_string(),
        rig_mode: rig.mode.as_str().to_string(),
        models: summaries,
        comparison,
        warnings: warnings.to_vec(),
    })
}

impl RunOutput {
    /// The summary of every model (made, with its channels checked, when the run ended).
    pub fn summary(&self) -> RunSummary {
        self.summary.clone()
    }
}

/// Convenience: the excitation of a scene for a truck at the output step.
pub fn scene_excitation(scene: &Scene, truck: &Truck) -> Result<Excitation, SceneError> {
    scene.excitation(truck, scene.output_step_s())
}
