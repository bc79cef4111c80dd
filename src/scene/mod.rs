//! Scene files: one runnable experiment on the rig (`scenes/*.toml`). A scene holds the
//! truck variant (preset, scenario, overrides), the excitation, the duration, the physics
//! time step, the output rate, the models to run and the output files.

use std::path::{Path, PathBuf};

use serde::Deserialize;

use crate::excitation::{BuildContext, Excitation, ExcitationError, ExcitationSpec, TyreEnvelope};
use crate::multibody::NonlinearEffects;
use crate::rig::{Rig, RigError, RigFile, RigSpec};
use crate::vehicle::{self, Description, ModelError, Override, Truck, Variant};

pub use crate::kinds::ModelKind;

/// Output files a scene asks for (paths relative to the current directory).
#[derive(Debug, Clone, Default, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Outputs {
    /// Time series as CSV.
    pub csv: Option<PathBuf>,
    /// Summary as JSON.
    pub json: Option<PathBuf>,
    /// Rerun recording: `rrd = "PATH"`, `rrd = true` (the default, `out/<scene
    /// name>.rrd`) or `rrd = false` (none: a scripted run that only wants the summary
    /// does not pay for one).
    pub rrd: Option<RrdOutput>,
    /// Rate of the body poses in the recording, Hz (default 100).
    pub animation_rate_hz: Option<f64>,
}

/// What a scene's `[outputs] rrd` says.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(try_from = "toml::Value")]
pub enum RrdOutput {
    /// `true`: at the default path; `false`: none.
    Write(bool),
    /// At this path.
    At(PathBuf),
}

impl TryFrom<toml::Value> for RrdOutput {
    type Error = String;
    fn try_from(v: toml::Value) -> Result<Self, String> {
        match v {
            toml::Value::Boolean(b) => Ok(RrdOutput::Write(b)),
            toml::Value::String(s)
                if ["true", "false", "yes", "no", "on", "off", "none"]
                    .contains(&s.trim().to_ascii_lowercase().as_str()) =>
            {
                Err(format!(
                    "rrd = \"{s}\" is a string, so it would name a file '{s}': write rrd = false (no quotes) for no recording, rrd = true for out/<scene>.rrd, or a path such as \"out/run.rrd\""
                ))
            }
            toml::Value::String(s) if !s.is_empty() => Ok(RrdOutput::At(PathBuf::from(s))),
            other => Err(format!(
                "rrd = {other}: a recording's path (a non-empty string), true (the default path) or false (none)"
            )),
        }
    }
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
struct SceneFile {
    description: Option<String>,
    truck: Option<PathBuf>,
    preset: Option<String>,
    scenario: Option<u32>,
    #[serde(default)]
    set: toml::Table,
    duration_s: f64,
    time_step_s: f64,
    output_rate_hz: f64,
    models: Option<Vec<ModelKind>>,
    excitation: Vec<ExcitationSpec>,
    #[serde(default)]
    outputs: Outputs,
    #[serde(default)]
    multibody: NonlinearEffects,
    #[serde(default)]
    tyre_envelope: TyreEnvelope,
    #[serde(default)]
    rig: RigSpec,
}

/// Errors in a scene: the file, and the key or source.
#[derive(Debug, thiserror::Error)]
pub enum SceneError {
    /// The scene file cannot be read, or is not text.
    #[error(transparent)]
    Read(#[from] crate::source::SourceError),
    /// Not valid TOML, a missing field, an unknown key or excitation type.
    #[error("{}: {message}", path.display())]
    Syntax {
        /// The file.
        path: PathBuf,
        /// The parser's message, with the line.
        message: String,
    },
    /// A value out of range.
    #[error("{}: {key}: {problem}", path.display())]
    Invalid {
        /// The file.
        path: PathBuf,
        /// The key.
        key: String,
        /// What is wrong.
        problem: String,
    },
    /// The excitation is wrong.
    #[error("{}: {error}", path.display())]
    Excitation {
        /// The scene file.
        path: PathBuf,
        /// What is wrong (said in the message).
        error: ExcitationError,
    },
    /// The truck (preset, scenario, overrides) is wrong.
    #[error(transparent)]
    Model(#[from] ModelError),
    /// The rig (its file, the scene's `[rig]`, the plates' joints) is wrong.
    #[error("{}: [rig]: {error}", path.display())]
    Rig {
        /// The scene file.
        path: PathBuf,
        /// What is wrong.
        error: RigError,
    },
}

/// A validated scene.
#[derive(Debug, Clone)]
pub struct Scene {
    /// The scene file.
    pub path: PathBuf,
    /// What the scene is.
    pub description: String,
    /// The truck file.
    pub truck_file: PathBuf,
    /// Preset, scenario and overrides.
    pub variant: Variant,
    /// Simulated time, s.
    pub duration_s: f64,
    /// Physics step of the multibody model, s.
    pub time_step_s: f64,
    /// Output sample rate of both models, Hz (the linear model is discretised exactly at
    /// this interval).
    pub output_rate_hz: f64,
    /// Models run by default.
    pub models: Vec<ModelKind>,
    /// The excitation sources.
    pub excitation: Vec<ExcitationSpec>,
    /// Whether the preset and the scenario came from the command line (not the file).
    pub variant_from_cli: (bool, bool),
    /// Output files.
    pub outputs: Outputs,
    /// The nonlinear effects of the multibody model (`[multibody]`, all on by default).
    pub effects: NonlinearEffects,
    /// How road sources become plate inputs, unless a source says (`point`, the thesis,
    /// by default; `disc`: the tyre envelopes the road).
    pub tyre_envelope: TyreEnvelope,
    /// The rig: its mode, what a limit does, its file and servo overrides (`[rig]`).
    pub rig: RigSpec,
}

/// The default scene, the thesis bump.
pub const DEFAULT_SCENE: &str = "scenes/bump-10kmh.toml";

impl Scene {
    /// The default scene file: `scenes/bump-10kmh.toml` under the current directory, else
    /// the one shipped with the source tree.
    pub fn default_path() -> PathBuf {
        let here = PathBuf::from(DEFAULT_SCENE);
        if here.is_file() {
            here
        } else {
            Path::new(env!("CARGO_MANIFEST_DIR")).join(DEFAULT_SCENE)
        }
    }

    /// Reads and checks a scene file.
    pub fn load(path: &Path) -> Result<Self, SceneError> {
        let text = crate::source::read_text(path)?;
        Self::parse(&text, path)
    }

    /// As [`Scene::load`], from the file's text.
    pub fn parse(text: &str, path: &Path) -> Result<Self, SceneError> {
        let f: SceneFile = toml::from_str(text).map_err(|e| SceneError::Syntax {
            path: path.to_path_buf(),
            message: e.to_string(),
        })?;
        let invalid = |key: &str, problem: String| SceneError::Invalid {
            path: path.to_path_buf(),
            key: key.to_string(),
            problem,
        };
        check_clock(&f).map_err(|(key, problem)| invalid(key, problem))?;
        if f.excitation.is_empty() {
            return Err(invalid(
                "excitation",
                "a scene needs at least one [[excitation]] source".into(),
            ));
        }
        let dir = path.parent().unwrap_or(Path::new("."));
        let truck_file = match &f.truck {
            Some(t) => dir.join(t),
            None => Description::default_path(),
        };
        let origin = format!("{} [set]", path.display());
        let overrides = crate::vehicle::overrides_from_table(&f.set, &origin)?;
        let models = f
            .models
            .unwrap_or_else(|| vec![ModelKind::Linear, ModelKind::Multibody]);
        if models.is_empty() {
            return Err(invalid("models", "name at least one model".into()));
        }
        Ok(Scene {
            path: path.to_path_buf(),
            description: f.description.unwrap_or_default(),
            truck_file,
            variant: Variant {
                preset: f
                    .preset
                    .unwrap_or_else(|| vehicle::DEFAULT_PRESET.to_string()),
                scenario: f.scenario,
                overrides,
            },
            duration_s: f.duration_s,
            time_step_s: f.time_step_s,
            output_rate_hz: f.output_rate_hz,
            models,
            excitation: f.excitation,
            variant_from_cli: (false, false),
            outputs: f.outputs,
            effects: f.multibody,
            tyre_envelope: f.tyre_envelope,
            rig: f.rig,
        })
    }

    /// Every file the scene reads, with what it is (the scene file, replay files): no
    /// output may replace one of them.
    pub fn files(&self) -> Vec<(PathBuf, String)> {
        let dir = self.path.parent().unwrap_or(Path::new("."));
        let mut out = vec![(self.path.clone(), "the scene file".to_string())];
        if let Some(f) = &self.rig.file {
            out.push((dir.join(f), "the scene's rig file".to_string()));
        }
        for (i, e) in self.excitation.iter().enumerate() {
            if let Some(f) = e.source().file() {
                out.push((
                    dir.join(f),
                    format!("the {} file of excitation {}", e.kind(), i + 1),
                ));
            }
        }
        out
    }

    /// The output interval, s.
    pub fn output_step_s(&self) -> f64 {
        1.0 / self.output_rate_hz
    }

    /// The scene's name: its file's stem (`bump-10kmh`).
    pub fn name(&self) -> String {
        self.path
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_else(|| "run".into())
    }

    /// The recording's path: the scene's `[outputs] rrd`, else `out/<scene>.rrd`; `None`
    /// when the scene says `rrd = false`.
    pub fn rrd_path(&self) -> Option<PathBuf> {
        match &self.outputs.rrd {
            Some(RrdOutput::Write(false)) => None,
            Some(RrdOutput::At(p)) => Some(p.clone()),
            _ => {
                let stem = self
                    .path
                    .file_stem()
                    .map(|s| s.to_string_lossy().into_owned())
                    .unwrap_or_else(|| "run".into());
                Some(PathBuf::from("out").join(format!("{stem}.rrd")))
            }
        }
    }

    /// Rate of the recorded body poses, Hz.
    pub fn animation_rate_hz(&self) -> f64 {
        self.outputs
            .animation_rate_hz
            .unwrap_or(crate::kinds::DEFAULT_ANIMATION_RATE_HZ)
            .min(self.output_rate_hz)
    }

    /// Physics steps per output sample.
    pub fn steps_per_output(&self) -> usize {
        (self.output_step_s() / self.time_step_s).round().max(1.0) as usize
    }

    /// Number of output samples: `t = 0, dt, ..., duration`.
    pub fn output_samples(&self) -> usize {
        (self.duration_s * self.output_rate_hz + 1e-9).floor() as usize + 1
    }

    /// Applies command-line choices on top of the scene's: a preset, a scenario, more
    /// overrides (after the scene's).
    pub fn with_cli(
        mut self,
        preset: Option<String>,
        scenario: Option<u32>,
        extra: Vec<Override>,
    ) -> Self {
        if let Some(p) = preset {
            self.variant.preset = p;
            self.variant_from_cli.0 = true;
        }
        if scenario.is_some() {
            self.variant.scenario = scenario;
            self.variant_from_cli.1 = true;
        }
        self.variant.overrides.extend(extra);
        self
    }

    /// Builds the scene's truck from a description. An unknown preset or scenario is
    /// reported with where it was asked for: the scene's key, or the command line's.
    pub fn truck(&self, description: &Description) -> Result<Truck, SceneError> {
        description.truck(&self.variant).map_err(|e| {
            let (key, from_cli) = match &e {
                ModelError::UnknownPreset { .. } => ("preset", self.variant_from_cli.0),
                ModelError::UnknownScenario { .. } => ("scenario", self.variant_from_cli.1),
                _ => return SceneError::Model(e),
            };
            if from_cli {
                SceneError::Model(e)
            } else {
                SceneError::Invalid {
                    path: self.path.clone(),
                    key: key.to_string(),
                    problem: e.to_string(),
                }
            }
        })
    }

    /// The same scene with every road source followed by a point (the thesis' input).
    pub fn with_point_contact(&self) -> Self {
        let mut s = self.clone();
        s.tyre_envelope = TyreEnvelope::Point;
        for e in &mut s.excitation {
            e.set_tyre_envelope(None);
        }
        s
    }

    /// Whether any road source is enveloped by a tyre (not a point follower).
    pub fn envelopes_roads(&self) -> bool {
        self.excitation.iter().any(|e| {
            e.is_road() && e.tyre_envelope().unwrap_or(self.tyre_envelope) != TyreEnvelope::Point
        })
    }

    /// The rig the scene runs on: the scene's rig file or the truck file's, the plates'
    /// joints and masses of the truck's URDF, and the scene's `[rig]` choices.
    pub fn rig(&self, truck: &Truck, description: &Description) -> Result<Rig, SceneError> {
        let wrap = |error: RigError| SceneError::Rig {
            path: self.path.clone(),
            error,
        };
        let dir = self.path.parent().unwrap_or(Path::new("."));
        let path = match &self.rig.file {
            Some(f) => Some(dir.join(f)),
            None => description.rig_file().map(Path::to_path_buf),
        };
        let file = path
            .as_deref()
            .map(RigFile::load)
            .transpose()
            .map_err(wrap)?;
        Rig::build(truck, file.as_ref(), &self.rig).map_err(wrap)
    }

    /// Builds the excitation for a truck, and checks that `step_s` resolves it (at least
    /// ten samples over its shortest feature).
    pub fn excitation(&self, truck: &Truck, step_s: f64) -> Result<Excitation, SceneError> {
        let half = crate::linear::HalfTruck::from_truck(truck).ok();
        self.excitation_with(truck, half.as_ref(), step_s)
    }

    /// As [`Scene::excitation`], with the truck's half truck already built (the tyres'
    /// static loads set their contact length), when there is one.
    pub fn excitation_with(
        &self,
        truck: &Truck,
        half: Option<&crate::linear::HalfTruck>,
        step_s: f64,
    ) -> Result<Excitation, SceneError> {
        let dir = self.path.parent().unwrap_or(Path::new("."));
        let tyres: crate::vehicle::PerPlate<crate::vehicle::TyreGeometry> =
            std::array::from_fn(|k| {
                let p = crate::vehicle::Plate::at(k);
                let Some((name, geometry)) =
                    (k < truck.plates.len()).then(|| truck.tyre_on(p)).flatten()
                else {
                    return crate::vehicle::TyreGeometry {
                        radius_m: f64::NAN,
                        width_m: f64::NAN,
                        contact_length_m: 0.0,
                    };
                };
                // The contact length under the tyre's static load (its group's per side).
                let element = truck.elements.iter().find(|e| e.name == name);
                let load = half.zip(element).and_then(|(h, e)| {
                    let i = h.elements.iter().position(|g| g.name == e.group)?;
                    Some((h.static_force_n[i], e.vertical_rates().0))
                });
                match load {
                    Some((f, k)) => geometry.with_static_load(f, k),
                    None => geometry,
                }
            });
        let behind = truck.axles_behind_front_m();
        let ex = Excitation::build(
            &self.excitation,
            BuildContext {
                plates: &truck.plates,
                axles_behind_m: &behind,
                duration_s: self.duration_s,
                base_dir: dir,
                tyres,
                tyre_envelope: self.tyre_envelope,
            },
        )
        .map_err(|error| SceneError::Excitation {
            path: self.path.clone(),
            error,
        })?;
        if let Some((feature_s, what)) = ex.shortest_feature_s()
            && step_s > feature_s / 10.0 * (1.0 + 1e-9)
        {
            // A feature so short that no output rate a run may have resolves it is the
            // input's doing (a replay's DELTA_T in the wrong unit), not the rate's.
            let needed = 10.0 / feature_s * self.duration_s;
            if needed > crate::limits::MAX_OUTPUT_SAMPLES {
                return Err(SceneError::Invalid {
                    path: self.path.clone(),
                    key: "excitation".into(),
                    problem: format!(
                        "{what} needs an output step of {:.3e} s to be resolved: {needed:.3e} samples over {} s, more than a run may have ({:.0e}); is the input's time step right (in s)?",
                        feature_s / 10.0,
                        self.duration_s,
                        crate::limits::MAX_OUTPUT_SAMPLES
                    ),
                });
            }
            return Err(SceneError::Invalid {
                path: self.path.clone(),
                key: "output_rate_hz".into(),
                problem: format!(
                    "a step of {step_s} s does not resolve {what} ({feature_s:.4} s needs at least 10 samples): raise the rate to at least {:.0} Hz",
                    10.0 / feature_s
                ),
            });
        }
        Ok(ex)
    }
}

/// The scene's clock: a positive, finite duration, step and output rate, within the
/// limits of a run, the output interval a whole number of physics steps, the animation
/// no faster than the output. The key and the problem when it is not so.
fn check_clock(f: &SceneFile) -> Result<(), (&'static str, String)> {
    use crate::limits;
    for (key, v) in [
        ("duration_s", f.duration_s),
        ("time_step_s", f.time_step_s),
        ("output_rate_hz", f.output_rate_hz),
    ] {
        if !(v.is_finite() && v > 0.0) {
            return Err((key, format!("{v} must be a positive, finite number")));
        }
    }
    if let Some(r) = f.outputs.animation_rate_hz
        && !(r.is_finite() && r > 0.0 && r <= f.output_rate_hz)
    {
        return Err((
            "outputs.animation_rate_hz",
            format!(
                "{r} must be positive and at most output_rate_hz = {}",
                f.output_rate_hz
            ),
        ));
    }
    if f.duration_s > limits::MAX_DURATION_S {
        return Err((
            "duration_s",
            format!(
                "{} s is longer than a run may be ({} s); split the test into several runs",
                f.duration_s,
                limits::MAX_DURATION_S
            ),
        ));
    }
    if f.time_step_s < limits::MIN_TIME_STEP_S {
        return Err((
            "time_step_s",
            format!(
                "{} s is below the smallest step ({} s)",
                f.time_step_s,
                limits::MIN_TIME_STEP_S
            ),
        ));
    }
    let samples = f.duration_s * f.output_rate_hz;
    if samples > limits::MAX_OUTPUT_SAMPLES {
        return Err((
            "output_rate_hz",
            format!(
                "{} Hz for {} s is {samples:.0} output samples, more than a run may keep ({:.0}); lower the rate or shorten the run",
                f.output_rate_hz,
                f.duration_s,
                limits::MAX_OUTPUT_SAMPLES
            ),
        ));
    }
    let steps = f.duration_s / f.time_step_s;
    if steps > limits::MAX_PHYSICS_STEPS {
        return Err((
            "time_step_s",
            format!(
                "{} s for {} s is {steps:.0} physics steps, more than a run may take ({:.0})",
                f.time_step_s,
                f.duration_s,
                limits::MAX_PHYSICS_STEPS
            ),
        ));
    }
    let output_step = 1.0 / f.output_rate_hz;
    if output_step < f.time_step_s * (1.0 - 1e-9) {
        return Err((
            "output_rate_hz",
            format!(
                "{} Hz is faster than the physics step of {} s allows (at most {} Hz)",
                f.output_rate_hz,
                f.time_step_s,
                1.0 / f.time_step_s
            ),
        ));
    }
    let ratio = output_step / f.time_step_s;
    if (ratio - ratio.round()).abs() > 1e-6 {
        return Err((
            "output_rate_hz",
            format!(
                "the output interval {output_step} s must be a whole number of physics steps of {} s",
                f.time_step_s
            ),
        ));
    }
    Ok(())
}
