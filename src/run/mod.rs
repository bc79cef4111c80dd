//! Running a scene: build the truck, the half truck and the excitation once, drive each
//! model with it, collect the series in one shape and summarise them.

mod checks;
mod linear;
pub mod output;

pub use checks::{plate_refusals, plate_warnings, static_checks};
pub use linear::{linear_series, road_samples};
pub use output::{ModelRun, RunOutput};

use crate::excitation::Excitation;
use crate::linear::{HalfTruck, LinearError};
use crate::multibody::{MultibodyError, MultibodyModel, Simulation};
use crate::rig::{OnLimit, RigMode};
use crate::scene::{ModelKind, Scene, SceneError};
use crate::vehicle::{Description, ModelError, Truck};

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
    /// An `fmu` element does not suit the run (its communication step, its FMU).
    #[error("{}: {error}", file.display())]
    Controller {
        /// The truck file.
        file: std::path::PathBuf,
        /// What is wrong, naming the element and its FMU.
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
    /// The excitation moves a plate further than any rig could: a unit mistake.
    #[error(
        "{}: the excitation moves plate {plate} by {displacement_m} m (at t = {time_s:.3} s): are the values in mm? No rig's plate moves more than {} m (strokes are about +-0.1 to +-0.15 m)",
        scene.display(),
        crate::limits::MAX_PLATE_DISPLACEMENT_M
    )]
    PlateBeyondAnyRig {
        /// The scene file.
        scene: std::path::PathBuf,
        /// The plate.
        plate: String,
        /// Its largest displacement, m.
        displacement_m: f64,
        /// When, s.
        time_s: f64,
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

/// Runs `scene` through `models`.
pub fn run_scene(
    scene: &Scene,
    description: &Description,
    models: &[ModelKind],
) -> Result<RunOutput, RunError> {
    run_scene_with(scene, description, models, |_, _| Ok::<(), RunError>(()))
}

/// As [`run_scene`], handing each model's result to `on_model` as soon as it is done (a
/// recording can then write one model while the next one runs); its errors are the
/// caller's kind, into which a run's convert.
pub fn run_scene_with<E: From<RunError>>(
    scene: &Scene,
    description: &Description,
    models: &[ModelKind],
    on_model: impl FnMut(&Truck, &ModelRun) -> Result<(), E>,
) -> Result<RunOutput, E> {
    run_scene_driven(scene, description, models, None, on_model)
}

/// What every model of a run is driven with: the truck, its half truck (built once), the
/// rig, the excitation at the output step and its samples, what the run warns of and
/// what could explain a divergence.
struct Inputs {
    truck: Truck,
    half: Option<HalfTruck>,
    rig: crate::rig::Rig,
    excitation: Excitation,
    plates: crate::excitation::PlateSamples,
    command_limits: Vec<crate::rig::LimitExceeded>,
    warnings: Vec<String>,
    causes: Vec<String>,
}

/// Builds a run's inputs and checks them: the truck's statics, the plates' motion, the
/// command against the rig's limits (`on_limit = "abort"` refuses the run), the duration.
fn inputs(
    scene: &Scene,
    description: &Description,
    drive: Option<&Excitation>,
) -> Result<Inputs, RunError> {
    let truck = scene.truck(description)?;
    let half = HalfTruck::from_truck(&truck).ok();
    let rig = scene.rig(&truck, description)?;
    let mut warnings: Vec<String> = truck.warnings.clone();
    // The warnings that could explain a divergence: the rig's, the truck's sag and the
    // plates' motion.
    let here = |w: &String| format!("{}: {w}", scene.path.display());
    let mut causes: Vec<String> = rig
        .warnings
        .iter()
        .map(|w| here(&format!("rig: {w}")))
        .collect();
    causes.extend(static_checks(&truck, half.as_ref())?);
    warnings.extend(causes.iter().cloned());
    let step = scene.output_step_s();
    let excitation = match drive {
        Some(d) => d.clone(),
        None => scene.excitation_with(&truck, half.as_ref(), step)?,
    };
    warnings.extend(excitation.warnings().iter().map(here));
    let plates = excitation.sample(&truck.plates, step, scene.output_samples());
    plate_refusals(&plates, &scene.path)?;
    let plate = plate_warnings(&plates);
    causes.extend(plate.iter().cloned());
    warnings.extend(plate.iter().map(here));
    // The command against the rig's limits, at the rig's (the physics) step.
    let command_limits = crate::rig::check_command(
        &rig.plates,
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
            let w = here(&format!("rig: {d}"));
            causes.push(w.clone());
            warnings.push(w);
        }
    }
    if scene.duration_s < crate::limits::MIN_COMFORT_DURATION_S {
        warnings.push(here(&format!(
            "duration_s = {} s is too short for a sound ISO 2631-1 judgement (at least {} s)",
            scene.duration_s,
            crate::limits::MIN_COMFORT_DURATION_S
        )));
    }
    Ok(Inputs {
        truck,
        half,
        rig,
        excitation,
        plates,
        command_limits,
        warnings,
        causes,
    })
}

/// Runs the 3D truck on the rig at the scene's physics step.
fn run_multibody(
    scene: &Scene,
    inputs: &mut Inputs,
    drive: Option<&Excitation>,
    cancel: Option<&crate::cancel::Cancel>,
) -> Result<ModelRun, RunError> {
    let model = std::sync::Arc::new(MultibodyModel::from_truck(&inputs.truck, scene.effects)?);
    let sim =
        Simulation::on_rig_shared(model, &inputs.rig, scene.time_step_s).map_err(|error| {
            // What is about the step says the scene's step; the rest (an FMU element that
            // cannot be instantiated) is not the step's.
            if error.is_about_the_step() {
                RunError::Step {
                    scene: scene.path.clone(),
                    step_s: scene.time_step_s,
                    error,
                }
            } else {
                RunError::Multibody(error)
            }
        })?;
    let excitation = {
        let _looked_at = crate::cancel::on_this_thread(cancel);
        match drive {
            Some(d) => d.clone(),
            None => {
                scene.excitation_with(&inputs.truck, inputs.half.as_ref(), scene.time_step_s)?
            }
        }
    };
    if crate::cancel::asked(cancel) {
        // The excitation may have stopped short: nothing of it is kept.
        return Err(MultibodyError::Cancelled { time_s: 0.0 }.into());
    }
    let animation_every = (1.0 / (scene.animation_rate_hz() * scene.time_step_s))
        .round()
        .max(1.0) as usize;
    let run = sim
        .run_until_cancelled(
            &excitation,
            scene.duration_s,
            scene.steps_per_output(),
            animation_every,
            cancel,
        )
        .map_err(|error| match error {
            MultibodyError::Diverged { .. } if !inputs.causes.is_empty() => {
                RunError::DivergedOnInput {
                    error,
                    causes: inputs.causes.join("; "),
                }
            }
            other => other.into(),
        })?;
    for e in &run.rig.limits_exceeded {
        inputs
            .warnings
            .push(format!("{}: rig: {}", scene.path.display(), e.describe()));
    }
    Ok(ModelRun {
        kind: ModelKind::Multibody,
        series: run.series,
        lift_off: Some(run.lift_off),
        frames: run.frames,
        rig: Some(run.rig),
        driven_by_achieved: false,
    })
}

/// Runs one of the linear models on plate motions `input`.
fn run_linear(
    kind: ModelKind,
    scene: &Scene,
    inputs: &Inputs,
    input: &crate::excitation::PlateSamples,
    driven_by_achieved: bool,
) -> Result<ModelRun, RunError> {
    let series = match kind {
        ModelKind::Linear => {
            let half = match &inputs.half {
                Some(h) => h.clone(),
                None => HalfTruck::from_truck(&inputs.truck)?,
            };
            linear_series(&half, input)?.1
        }
        _ => {
            MultibodyModel::from_truck(&inputs.truck, scene.effects)?
                .simulate_linearised(input)?
                .series
        }
    };
    Ok(ModelRun {
        kind,
        series,
        lift_off: None,
        frames: Vec::new(),
        rig: None,
        driven_by_achieved,
    })
}

/// As [`run_scene_with`], with `drive` (when given) in place of the scene's excitation:
/// a drive file's plate commands, an iterated drive.
pub fn run_scene_driven<E: From<RunError>>(
    scene: &Scene,
    description: &Description,
    models: &[ModelKind],
    drive: Option<&Excitation>,
    on_model: impl FnMut(&Truck, &ModelRun) -> Result<(), E>,
) -> Result<RunOutput, E> {
    run_models(scene, description, models, drive, None, on_model)
}

/// As [`run_scene`], stopping with [`MultibodyError::Cancelled`] (as a
/// [`RunError::Multibody`]) soon after `cancel` is asked: the caller keeps nothing.
pub fn run_scene_until_cancelled(
    scene: &Scene,
    description: &Description,
    models: &[ModelKind],
    cancel: &crate::cancel::Cancel,
) -> Result<RunOutput, RunError> {
    run_models(scene, description, models, None, Some(cancel), |_, _| {
        Ok::<(), RunError>(())
    })
}

fn run_models<E: From<RunError>>(
    scene: &Scene,
    description: &Description,
    models: &[ModelKind],
    drive: Option<&Excitation>,
    cancel: Option<&crate::cancel::Cancel>,
    mut on_model: impl FnMut(&Truck, &ModelRun) -> Result<(), E>,
) -> Result<RunOutput, E> {
    let mut inputs = inputs(scene, description, drive)?;
    // The FMU elements, before any model runs: a run of the half truck alone meets their
    // errors too.
    let steps_fmus = models.contains(&ModelKind::Multibody) || inputs.rig.mode == RigMode::Servo;
    crate::multibody::check_controllers(
        &inputs.truck,
        scene.time_step_s,
        scene.duration_s,
        !steps_fmus,
    )
    .map_err(|error| RunError::Controller {
        file: inputs.truck.truck_file.clone(),
        error,
    })?;
    // Behind a servo rig, the half truck and the linearised truck are driven with the
    // plate motion the rig achieved in the 3D run: the 3D run goes first.
    let servo = inputs.rig.mode == RigMode::Servo;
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
        let run = match kind {
            ModelKind::Multibody => {
                let run = run_multibody(scene, &mut inputs, drive, cancel)?;
                achieved = run.rig.as_ref().map(|r| r.achieved.clone());
                run
            }
            _ => {
                let input = match (&achieved, servo) {
                    (Some(a), true) => a,
                    _ => &inputs.plates,
                };
                run_linear(kind, scene, &inputs, input, servo)?
            }
        };
        if models.contains(&kind) {
            on_model(&inputs.truck, &run)?;
            out.push(run);
        }
    }
    // In the order asked for.
    out.sort_by_key(|r| models.iter().position(|k| *k == r.kind));
    let tyre_envelope = inputs.excitation.tyre_envelope();
    let summary = crate::report::facts::summarise(
        &crate::report::facts::RunContext {
            scene,
            truck: &inputs.truck,
            rig: &inputs.rig,
            command_limits: &inputs.command_limits,
            tyre_envelope,
            warnings: &inputs.warnings,
        },
        &out,
    )
    .map_err(RunError::from)?;
    let Inputs {
        truck,
        rig,
        plates,
        command_limits,
        warnings,
        ..
    } = inputs;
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

/// The output of models run elsewhere than [`run_scene`] (a co-simulation's
/// 3D truck, driven by its master): summarised as a run's, with no command checked
/// beforehand. `plates` is the plates' motion at the output rate.
pub fn output_of_models(
    scene: Scene,
    truck: Truck,
    rig: crate::rig::Rig,
    plates: crate::excitation::PlateSamples,
    models: Vec<ModelRun>,
    warnings: Vec<String>,
    tyre_envelope: &'static str,
) -> Result<RunOutput, RunError> {
    let summary = crate::report::facts::summarise(
        &crate::report::facts::RunContext {
            scene: &scene,
            truck: &truck,
            rig: &rig,
            command_limits: &[],
            tyre_envelope,
            warnings: &warnings,
        },
        &models,
    )?;
    Ok(RunOutput {
        scene,
        truck,
        plates,
        models,
        warnings,
        rig,
        command_limits: Vec::new(),
        tyre_envelope,
        summary,
    })
}

/// Convenience: the excitation of a scene for a truck at the output step.
pub fn scene_excitation(scene: &Scene, truck: &Truck) -> Result<Excitation, SceneError> {
    scene.excitation(truck, scene.output_step_s())
}
