//! The native part of the `truckride` Python package: the library's entry points with
//! the CLI's names, returning JSON text and plain columns that `truckride/__init__.py`
//! turns into dicts and numpy arrays. Errors are Python exceptions of `truckride.Error`'s
//! kinds carrying the CLI's located message; long runs release the GIL.

use std::path::{Path, PathBuf};

mod studies;

use pyo3::create_exception;
use pyo3::exceptions::PyException;
use pyo3::prelude::*;
use truckride::comfort::Weighting;
use truckride::output::OutputSet;
use truckride::recording::{self, RecordingOptions};
use truckride::run::RunError;
use truckride::scene::{ModelKind, Scene, SceneError as SceneFileError};
use truckride::vehicle::{DEFAULT_PRESET, Description, Override, Variant};

create_exception!(truckride, Error, PyException, "An error of truckride.");
create_exception!(
    truckride,
    DescriptionError,
    Error,
    "A truck description is wrong."
);
create_exception!(truckride, SceneError, Error, "A scene is wrong.");
create_exception!(truckride, ExcitationError, Error, "An excitation is wrong.");
create_exception!(truckride, SimulationError, Error, "A simulation failed.");
create_exception!(
    truckride,
    OutputError,
    Error,
    "An output cannot be written."
);
create_exception!(truckride, SignalError, Error, "A signal is wrong.");

/// An error of a kind, with its message.
fn error_of(e: &RunError) -> PyErr {
    let text = e.to_string();
    match e {
        RunError::Model(_) => DescriptionError::new_err(text),
        RunError::Scene(SceneFileError::Excitation { .. }) => ExcitationError::new_err(text),
        RunError::Scene(SceneFileError::Model(_)) => DescriptionError::new_err(text),
        RunError::Scene(_) => SceneError::new_err(text),
        _ => SimulationError::new_err(text),
    }
}

fn overrides(set: &[String]) -> PyResult<Vec<Override>> {
    Override::parse_all(set, "set").map_err(|e| DescriptionError::new_err(e.to_string()))
}

/// A truck from its file, preset, scenario and overrides.
fn truck_of(
    path: Option<PathBuf>,
    preset: Option<String>,
    scenario: Option<u32>,
    set: Vec<String>,
) -> PyResult<truckride::vehicle::Truck> {
    let path = path.unwrap_or_else(Description::default_path);
    let description =
        Description::load(&path).map_err(|e| DescriptionError::new_err(e.to_string()))?;
    description
        .truck(&Variant {
            preset: preset.unwrap_or_else(|| DEFAULT_PRESET.into()),
            scenario,
            overrides: overrides(&set)?,
        })
        .map_err(|e| DescriptionError::new_err(e.to_string()))
}

/// Reads and checks a truck as `Truck(...)` is made (as `mujoco.MjModel.from_xml_path`
/// reads its file): the description, the variant and every check; its warnings.
#[pyfunction]
#[pyo3(signature = (path=None, preset=None, scenario=None, set=Vec::new()))]
fn check_truck(
    path: Option<PathBuf>,
    preset: Option<String>,
    scenario: Option<u32>,
    set: Vec<String>,
) -> PyResult<Vec<String>> {
    Ok(truck_of(path, preset, scenario, set)?.warnings)
}

/// `params --json` of a truck.
#[pyfunction]
#[pyo3(signature = (path=None, preset=None, scenario=None, set=Vec::new()))]
fn parameters(
    path: Option<PathBuf>,
    preset: Option<String>,
    scenario: Option<u32>,
    set: Vec<String>,
) -> PyResult<(String, Vec<String>)> {
    let truck = truck_of(path, preset, scenario, set)?;
    let v = truckride::report::parameters::parameters_json(&truck)
        .map_err(|e| SimulationError::new_err(e.to_string()))?;
    Ok((v.to_string(), truck.warnings.clone()))
}

/// `modes --json` of a truck's half truck (`linear`) or linearised 3D truck
/// (`multibody`).
#[pyfunction]
#[pyo3(signature = (model, path=None, preset=None, scenario=None, set=Vec::new(), preload_geometry=true))]
fn modes(
    model: &str,
    path: Option<PathBuf>,
    preset: Option<String>,
    scenario: Option<u32>,
    set: Vec<String>,
    preload_geometry: bool,
) -> PyResult<(String, Vec<String>)> {
    let truck = truck_of(path, preset, scenario, set)?;
    let v = match model {
        "linear" if !preload_geometry => {
            return Err(SceneError::new_err(
                "preload_geometry=False: the half truck has no preloads' geometry (a 3D truck's effect: model='multibody')",
            ));
        }
        "linear" => truckride::report::modal::linear_modes_json(&truck),
        "multibody" => {
            truckride::report::modal::multibody_modes_json(&truck, preload_geometry)
        }
        other => {
            return Err(SceneError::new_err(format!(
                "model = '{other}': linear or multibody"
            )));
        }
    }
    .map_err(|e| SimulationError::new_err(e.to_string()))?;
    Ok((v.to_string(), truck.warnings.clone()))
}

/// `frf --json` of a truck (not `--rig`): the response per unit road displacement.
#[pyfunction]
#[pyo3(signature = (path=None, preset=None, scenario=None, set=Vec::new(), model="linear", input="both", output="seat", quantity="displacement", speed_kmh=None, fmin=None, fmax=None, points=500, spacing="log"))]
#[allow(clippy::too_many_arguments)]
fn frf(
    path: Option<PathBuf>,
    preset: Option<String>,
    scenario: Option<u32>,
    set: Vec<String>,
    model: &str,
    input: &str,
    output: &str,
    quantity: &str,
    speed_kmh: Option<f64>,
    fmin: Option<f64>,
    fmax: Option<f64>,
    points: usize,
    spacing: &str,
) -> PyResult<String> {
    use truckride::linear::Quantity;
    use truckride::report::frf::{FrfModel, FrfRequest};
    let request_error = |t: String| SceneError::new_err(t);
    let truck = truck_of(path, preset, scenario, set)?;
    let frf_model = match model {
        "linear" => FrfModel::Linear,
        "multibody" => FrfModel::Multibody,
        other => {
            return Err(request_error(format!(
                "model = '{other}': linear or multibody"
            )));
        }
    };
    let q = match quantity {
        "displacement" => Quantity::Displacement,
        "velocity" => Quantity::Velocity,
        "acceleration" => Quantity::Acceleration,
        other => {
            return Err(request_error(format!(
                "quantity = '{other}': displacement, velocity or acceleration"
            )));
        }
    };
    let (lo, hi) = (fmin.unwrap_or(0.1), fmax.unwrap_or(20.0));
    let log = match spacing {
        "log" => true,
        "linear" => false,
        other => return Err(request_error(format!("spacing = '{other}': log or linear"))),
    };
    if !(lo.is_finite() && hi.is_finite() && lo >= 0.0 && hi > lo) || (log && lo <= 0.0) {
        return Err(request_error(format!(
            "fmin {lo} and fmax {hi}: need 0 <= fmin < fmax, both finite (fmin > 0 for log spacing)"
        )));
    }
    if !(2..=1_000_000).contains(&points) {
        return Err(request_error(format!(
            "points {points}: between 2 and 1000000"
        )));
    }
    let f = truckride::dsp::frequency_grid(lo, hi, points, log);
    let answer = truckride::report::frf::frf(
        &truck,
        &FrfRequest {
            model: frf_model,
            input,
            output,
            quantity: q,
            speed_kmh,
            frequency_hz: &f,
        },
    )
    .map_err(|e| match e {
        truckride::report::frf::FrfError::Request(t) => request_error(t),
        other => SimulationError::new_err(other.to_string()),
    })?;
    Ok(serde_json::json!({
        "model": model,
        "input": input,
        "output": answer.output,
        "quantity": quantity,
        "unit": answer.unit,
        "speed_kmh": speed_kmh,
        "frequency_hz": f,
        "magnitude": answer.magnitude,
        "phase_deg": answer.phase_deg,
        "warnings": truck.warnings,
    })
    .to_string())
}

/// `frf --rig --json`: the servo rig's response from command to plate displacement with
/// the scene's truck on it (the truck options applied), measured by simulation; the GIL
/// released.
#[pyfunction]
#[pyo3(signature = (scene=None, scene_json=None, truck=None, preset=None, scenario=None, set=Vec::new(), input="both", fmin=None, fmax=None, amplitude_m=0.001, period_s=2.0))]
#[allow(clippy::too_many_arguments)]
fn rig_frf(
    py: Python<'_>,
    scene: Option<PathBuf>,
    scene_json: Option<String>,
    truck: Option<PathBuf>,
    preset: Option<String>,
    scenario: Option<u32>,
    set: Vec<String>,
    input: &str,
    fmin: Option<f64>,
    fmax: Option<f64>,
    amplitude_m: f64,
    period_s: f64,
) -> PyResult<String> {
    use truckride::study::StudyError;
    use truckride::study::rig_frf::{self, RigFrfRequest};
    let scene = match (&scene, &scene_json) {
        (None, None) => Some(rig_frf::default_scene()),
        _ => scene,
    };
    let (scene, description) =
        scene_and_description(scene, scene_json, truck, preset, scenario, &set)?;
    let request = RigFrfRequest {
        input,
        fmin_hz: fmin,
        fmax_hz: fmax,
        amplitude_m,
        period_s,
    };
    let (frf, warnings) = py
        .detach(|| rig_frf::on_scene(&scene, &description, &request))
        .map_err(|e| match e {
            StudyError::Argument(t) => SceneError::new_err(t),
            StudyError::Run(r) => error_of(&r),
            other => SimulationError::new_err(other.to_string()),
        })?;
    Ok(rig_frf::json(&frf, &scene.path, &warnings).to_string())
}

/// The scene: a file, or a scene's TOML structure as JSON text (relative paths from the
/// current folder).
fn scene_of(path: Option<PathBuf>, json: Option<String>) -> PyResult<Scene> {
    let wrap = |e: SceneFileError| error_of(&RunError::Scene(e));
    match (path, json) {
        (Some(p), None) => Scene::load(&p).map_err(wrap),
        (None, Some(text)) => {
            let value: serde_json::Value = serde_json::from_str(&text)
                .map_err(|e| SceneError::new_err(format!("the scene dict: {e}")))?;
            let table = toml::Value::try_from(value)
                .map_err(|e| SceneError::new_err(format!("the scene dict: {e}")))?;
            let text = toml::to_string(&table)
                .map_err(|e| SceneError::new_err(format!("the scene dict: {e}")))?;
            let here = std::env::current_dir().unwrap_or_default();
            Scene::parse(&text, &here.join("<scene dict>.toml")).map_err(wrap)
        }
        (None, None) => Scene::load(&Scene::default_path()).map_err(wrap),
        (Some(_), Some(_)) => Err(SceneError::new_err(
            "a scene file or a scene dict, not both",
        )),
    }
}

/// The scene with the truck options applied, and the description its truck comes from
/// (`truck`, else the scene's).
fn scene_and_description(
    scene: Option<PathBuf>,
    scene_json: Option<String>,
    truck: Option<PathBuf>,
    preset: Option<String>,
    scenario: Option<u32>,
    set: &[String],
) -> PyResult<(Scene, Description)> {
    let scene = scene_of(scene, scene_json)?.with_cli(preset, scenario, overrides(set)?);
    let description = Description::load(truck.as_deref().unwrap_or(&scene.truck_file))
        .map_err(|e| DescriptionError::new_err(e.to_string()))?;
    Ok((scene, description))
}

fn models_of(model: Option<&str>, scene: &Scene) -> PyResult<Vec<ModelKind>> {
    Ok(match model {
        None => scene.models.clone(),
        Some("linear") => vec![ModelKind::Linear],
        Some("linearised") => vec![ModelKind::Linearised],
        Some("multibody") => vec![ModelKind::Multibody],
        Some("both") => vec![ModelKind::Linear, ModelKind::Multibody],
        Some("all") => ModelKind::ALL.to_vec(),
        Some(other) => {
            return Err(SceneError::new_err(format!(
                "model = '{other}': one of linear, linearised, multibody, both, all"
            )));
        }
    })
}

/// What a run gives Python: `run --json`'s text, the CSV's column names and columns, the
/// warnings.
type RunResult = (String, Vec<String>, Vec<Vec<f64>>, Vec<String>);

/// `run --json` and `run --csv` of a scene, the GIL released while it runs.
#[pyfunction]
#[pyo3(signature = (scene=None, scene_json=None, model=None, truck=None, preset=None, scenario=None, set=Vec::new(), rrd=None, explain=false))]
#[allow(clippy::too_many_arguments)]
fn run(
    py: Python<'_>,
    scene: Option<PathBuf>,
    scene_json: Option<String>,
    model: Option<String>,
    truck: Option<PathBuf>,
    preset: Option<String>,
    scenario: Option<u32>,
    set: Vec<String>,
    rrd: Option<PathBuf>,
    explain: bool,
) -> PyResult<RunResult> {
    let (scene, description) =
        scene_and_description(scene, scene_json, truck, preset, scenario, &set)?;
    let models = models_of(model.as_deref(), &scene)?;
    let (s, d, m) = (scene.clone(), description.clone(), models.clone());
    let result = interruptible(py, move |cancel| {
        truckride::run::run_scene_until_cancelled(&s, &d, &m, cancel)
    })?
    .map_err(|e| error_of(&e))?;
    // `run --explain`: the models the split needs, run on a thread as the run is.
    let explained = if explain {
        let (s, d) = (scene.clone(), description.clone());
        let e = interruptible(py, move |_| truckride::study::explain::explain(&s, &d))?
            .map_err(|e| SimulationError::new_err(e.to_string()))?;
        Some(e)
    } else {
        None
    };
    py.detach(|| {
        record_and_collect(
            &scene,
            &description,
            &models,
            rrd.as_deref(),
            result,
            explained,
        )
    })
}

/// Runs `work` on a thread of its own while this one, the GIL released, waits and looks
/// for Python's signals every 0.1 s: Ctrl-C raises KeyboardInterrupt at once and asks the
/// work to stop (a run does within a few hundred steps; nothing of it is written).
fn interruptible<T: Send + 'static>(
    py: Python<'_>,
    work: impl FnOnce(&truckride::cancel::Cancel) -> T + Send + 'static,
) -> PyResult<T> {
    use std::sync::mpsc::{RecvTimeoutError, channel};
    use truckride::cancel::Cancel;
    let (tx, rx) = channel();
    let cancel = Cancel::new();
    let asked = cancel.clone();
    std::thread::spawn(move || {
        let _ = tx.send(work(&asked));
    });
    let mut rx = rx;
    loop {
        // The receiver goes into the GIL-free wait and comes back (it is Send, not Sync).
        let (got, back) = py.detach(move || {
            let got = rx.recv_timeout(std::time::Duration::from_millis(100));
            (got, rx)
        });
        rx = back;
        match got {
            Ok(result) => return Ok(result),
            Err(RecvTimeoutError::Timeout) => {
                if let Err(interrupt) = py.check_signals() {
                    cancel.cancel();
                    return Err(interrupt);
                }
            }
            Err(RecvTimeoutError::Disconnected) => {
                return Err(SimulationError::new_err(
                    "the run stopped without a result (an internal error; please report it)",
                ));
            }
        }
    }
}

fn record_and_collect(
    scene: &Scene,
    description: &Description,
    models: &[ModelKind],
    rrd: Option<&Path>,
    result: truckride::run::RunOutput,
    explained: Option<truckride::study::explain::Explain>,
) -> PyResult<RunResult> {
    let summary = result.summary();
    let mut v = serde_json::to_value(&summary).map_err(|e| Error::new_err(e.to_string()))?;
    v["recording"] = serde_json::Value::Null;
    if let Some(e) = explained {
        v["explain"] = serde_json::to_value(&e).map_err(|e| Error::new_err(e.to_string()))?;
    }
    if let Some(path) = rrd {
        let options = RecordingOptions {
            path: path.to_path_buf(),
            animation_rate_hz: scene.animation_rate_hz(),
            recording_id: recording::default_recording_id(scene, description, models),
            name: scene.name(),
        };
        let r = recording::record(&result, &summary, &options)
            .map_err(|e| OutputError::new_err(e.to_string()))?;
        let mut set = OutputSet::new();
        set.inputs(
            description
                .files()
                .iter()
                .map(|(p, w)| (p.as_path(), w.to_string())),
        );
        let scene_files = scene.files();
        set.inputs(scene_files.iter().map(|(p, w)| (p.as_path(), w.clone())));
        let out = |e: truckride::output::OutputError| OutputError::new_err(e.to_string());
        set.declare(path, "rrd").map_err(out)?;
        set.stage(path, &r.bytes).map_err(out)?;
        set.commit().map_err(out)?;
        v["recording"] = serde_json::json!({
            "path": path.display().to_string(),
            "recording_id": options.recording_id,
            "frames": r.frames,
        });
    }
    let named: Vec<(&str, &truckride::series::Series)> = result
        .models
        .iter()
        .map(|m| (m.kind.as_str(), &m.series))
        .collect();
    let (names, columns): (Vec<String>, Vec<Vec<f64>>) = truckride::output::series_columns(&named)
        .into_iter()
        .map(|(name, values)| (name, values.to_vec()))
        .unzip();
    Ok((v.to_string(), names, columns, summary.warnings.clone()))
}

/// ISO 2631-1 of one signal (m/s^2 at `rate_hz`): what `comfort --json` gives per axis.
#[pyfunction]
#[pyo3(signature = (signal, rate_hz, weighting="wk"))]
fn comfort(signal: Vec<f64>, rate_hz: f64, weighting: &str) -> PyResult<String> {
    let w = Weighting::parse(weighting).ok_or_else(|| {
        SignalError::new_err(format!(
            "weighting '{weighting}': not one of wk, wd, wf, wc, we, wj"
        ))
    })?;
    if let Some(i) = signal.iter().position(|v| !v.is_finite()) {
        return Err(SignalError::new_err(format!(
            "the signal's sample {i} is {}: a signal must be finite",
            signal[i]
        )));
    }
    let r = truckride::comfort::evaluate(&signal, w, rate_hz)
        .map_err(|e| SignalError::new_err(e.to_string()))?;
    serde_json::to_string(&r).map_err(|e| Error::new_err(e.to_string()))
}

#[pymodule]
fn _truckride(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("Error", py.get_type::<Error>())?;
    m.add("DescriptionError", py.get_type::<DescriptionError>())?;
    m.add("SceneError", py.get_type::<SceneError>())?;
    m.add("ExcitationError", py.get_type::<ExcitationError>())?;
    m.add("SimulationError", py.get_type::<SimulationError>())?;
    m.add("OutputError", py.get_type::<OutputError>())?;
    m.add("SignalError", py.get_type::<SignalError>())?;
    m.add_function(wrap_pyfunction!(check_truck, m)?)?;
    m.add_function(wrap_pyfunction!(parameters, m)?)?;
    m.add_function(wrap_pyfunction!(run, m)?)?;
    m.add_function(wrap_pyfunction!(modes, m)?)?;
    m.add_function(wrap_pyfunction!(frf, m)?)?;
    m.add_function(wrap_pyfunction!(rig_frf, m)?)?;
    m.add_function(wrap_pyfunction!(studies::scenarios, m)?)?;
    m.add_function(wrap_pyfunction!(studies::compare, m)?)?;
    m.add_function(wrap_pyfunction!(studies::sweep, m)?)?;
    m.add_function(wrap_pyfunction!(studies::study, m)?)?;
    m.add_function(wrap_pyfunction!(studies::optimise, m)?)?;
    m.add_function(wrap_pyfunction!(comfort, m)?)?;
    Ok(())
}
