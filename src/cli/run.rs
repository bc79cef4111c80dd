//! `truckride run`: run a scene through the models and summarise.

use std::path::PathBuf;

use anyhow::Result;
use clap::{Args, ValueEnum};
use truckride::output::{self, OutputSet};
use truckride::recording::{self, RecordingOptions};
use truckride::run::run_scene_with;
use truckride::scene::ModelKind;

use super::{OutputArgs, TruckArgs};

#[derive(Debug, Clone, Copy, ValueEnum)]
enum ModelArg {
    /// The half truck (7 DOF for two axles).
    Linear,
    /// The 3D truck linearised about its static equilibrium, exact in time.
    Linearised,
    /// The 3D multibody truck.
    Multibody,
    /// The half truck and the 3D truck.
    Both,
    /// All three.
    All,
}

/// How the text summary lists the members of an element group.
#[derive(Debug, Clone, Copy, Default, ValueEnum)]
enum ElementsArg {
    /// Each group once, and its members only where they differ from it.
    #[default]
    Grouped,
    /// Every member of every group.
    All,
}

#[derive(Debug, Args)]
pub struct RunArgs {
    /// Scene file [default: scenes/bump-10kmh.toml].
    scene: Option<PathBuf>,
    /// Which model(s) to run [default: the scene's models, both unless it says].
    #[arg(long, value_enum)]
    model: Option<ModelArg>,
    /// Rerun recording to write [default: the scene's, else out/<scene>.rrd].
    #[arg(long, value_name = "PATH", conflicts_with = "no_rrd")]
    rrd: Option<PathBuf>,
    /// Write no recording (a scripted run that wants only the summary, the CSV or the
    /// JSON); as a scene's `[outputs] rrd = false`.
    #[arg(long, conflicts_with = "spawn")]
    no_rrd: bool,
    /// Rerun recording id [default: derived from the run's inputs, so that identical runs
    /// record identically; the viewer merges recordings that share an id].
    #[arg(long, value_name = "ID", conflicts_with = "no_rrd")]
    recording_id: Option<String>,
    /// Also split the difference between the half truck's and the 3D truck's seat r.m.s.
    /// into structure (the linearised 3D truck against the half truck), each nonlinear
    /// effect and their interaction (JSON `explain`; runs the models it needs).
    #[arg(long)]
    explain: bool,
    /// Also open the recording in the rerun viewer (needs `rerun` on PATH).
    #[arg(long)]
    spawn: bool,
    /// Write the plates' commands as an MTS RPC III drive file (the CSV stays).
    #[arg(long, value_name = "PATH")]
    drive_out: Option<PathBuf>,
    /// Write response channels as an MTS RPC III response file.
    #[arg(long, value_name = "PATH")]
    response_out: Option<PathBuf>,
    /// The channels of --response-out, as in the CSV (MODEL.CHANNEL), comma-separated
    /// [default: the 3D truck's axle and cabin-floor vertical accelerations].
    #[arg(long, value_delimiter = ',', value_name = "CHANNEL,...")]
    response_channels: Vec<String>,
    /// Store RPC III samples as 16-bit integers (with a scale per channel) instead of
    /// 32-bit floats.
    #[arg(long)]
    rpc3_short: bool,
    /// Which element rows the text summary lists: each group once with the members that
    /// differ from it (`grouped`), or every member (`all`).
    #[arg(long, value_enum, default_value = "grouped")]
    elements: ElementsArg,
    #[command(flatten)]
    truck: TruckArgs,
    #[command(flatten)]
    out: OutputArgs,
}

pub fn run(a: RunArgs) -> Result<()> {
    let (scene, description) = a.truck.scene(a.scene.as_ref())?;
    let models = match a.model {
        None => scene.models.clone(),
        Some(ModelArg::Linear) => vec![ModelKind::Linear],
        Some(ModelArg::Linearised) => vec![ModelKind::Linearised],
        Some(ModelArg::Multibody) => vec![ModelKind::Multibody],
        Some(ModelArg::Both) => vec![ModelKind::Linear, ModelKind::Multibody],
        Some(ModelArg::All) => ModelKind::ALL.to_vec(),
    };
    // Every output is declared, and checked against every input and each other, before
    // the run starts.
    let mut set = OutputSet::new();
    super::register_inputs(&mut set, &description, Some(&scene));
    let paths = Paths::declare(&a, &scene, &mut set)?;
    let recording_id = match &a.recording_id {
        Some(id) => id.clone(),
        None => recording::default_recording_id(&scene, &description, &models),
    };
    // The recording takes each model as soon as it has run.
    let options = paths.rrd.as_ref().map(|path| RecordingOptions {
        path: path.clone(),
        animation_rate_hz: scene.animation_rate_hz(),
        recording_id,
        name: scene.name(),
    });
    let mut session: Option<recording::Session> = None;
    let result = run_scene_with(&scene, &description, &models, |truck, model| {
        if let Some(options) = &options {
            let s = match session.as_mut() {
                Some(s) => s,
                None => session.insert(recording::Session::start(options, truck)?),
            };
            s.log_model(truck, model)?;
        }
        Ok::<(), anyhow::Error>(())
    })?;
    let summary = result.summary();
    super::warn(&summary.warnings);
    let explain = if a.explain {
        Some(truckride::study::explain::explain(&scene, &description)?)
    } else {
        None
    };
    stage_files(&a, &paths, &result, &summary, &mut set)?;
    let recording = match (session, &options) {
        (Some(s), _) => Some(s.finish(&result, &summary)?),
        (None, Some(o)) => Some(recording::record(&result, &summary, o)?),
        (None, None) => None,
    };
    if let (Some(path), Some(r)) = (&paths.rrd, &recording) {
        set.stage(path, &r.bytes)?;
    }
    // What the run prints is committed with its files: a standard output that cannot take
    // it leaves none of them.
    let recorded = match (&paths.rrd, &options, &recording) {
        (Some(p), Some(o), Some(r)) => Some((p.as_path(), o, r)),
        _ => None,
    };
    let printed = printed(&a, &summary, explain.as_ref(), recorded)?;
    set.stage_stdout(printed);
    set.commit()?;
    if let (true, Some(p)) = (a.spawn, &paths.rrd) {
        spawn_viewer(p);
    }
    Ok(())
}

/// What a run prints: its summary (JSON or text), the explanation, the recording.
fn printed(
    a: &RunArgs,
    summary: &truckride::report::RunSummary,
    explain: Option<&truckride::study::explain::Explain>,
    recorded: Option<(&std::path::Path, &RecordingOptions, &recording::Recording)>,
) -> Result<String> {
    if a.out.json {
        let mut v = serde_json::to_value(summary)?;
        v["recording"] = match recorded {
            Some((path, options, r)) => serde_json::json!({
                "path": path.display().to_string(),
                "recording_id": options.recording_id,
                "frames": r.frames,
            }),
            None => serde_json::Value::Null,
        };
        if let Some(e) = explain {
            v["explain"] = serde_json::to_value(e)?;
        }
        return Ok(format!("{}\n", serde_json::to_string_pretty(&v)?));
    }
    let options = truckride::report::TextOptions {
        all_members: matches!(a.elements, ElementsArg::All),
    };
    let mut text = summary.to_text_with(options);
    if let Some(e) = explain {
        text += &explain_text(e);
    }
    match recorded {
        Some((path, _, r)) => {
            text += &format!(
                "\nrecording {} ({:.2} MiB, {} frames): open it with `rerun {}`\n",
                path.display(),
                r.bytes.len() as f64 / (1024.0 * 1024.0),
                r.frames,
                path.display()
            )
        }
        None => text += "\nno recording (--no-rrd or the scene's rrd = false)\n",
    }
    Ok(text)
}

/// Where a run writes, from its options and its scene's `[outputs]`.
struct Paths {
    csv: Option<PathBuf>,
    json: Option<PathBuf>,
    rrd: Option<PathBuf>,
}

impl Paths {
    /// Declares every output of the run, so that none overwrites an input or another.
    fn declare(a: &RunArgs, scene: &truckride::scene::Scene, set: &mut OutputSet) -> Result<Self> {
        let csv = match (&a.out.csv, &scene.outputs.csv) {
            (Some(p), _) => Some((p.clone(), "--csv")),
            (None, Some(p)) => Some((p.clone(), "the scene's [outputs] csv")),
            _ => None,
        };
        let json = scene.outputs.json.clone();
        let rrd = match (&a.rrd, a.no_rrd) {
            (Some(p), _) => Some((p.clone(), "--rrd")),
            (None, true) => None,
            (None, false) => scene.rrd_path().map(|p| {
                let what = if scene.outputs.rrd.is_some() {
                    "the scene's [outputs] rrd"
                } else {
                    "the recording (default out/<scene>.rrd)"
                };
                (p, what)
            }),
        };
        if let Some((p, what)) = &csv {
            set.declare(p, *what)?;
        }
        if let Some(p) = &json {
            set.declare(p, "the scene's [outputs] json")?;
        }
        if rrd.is_none() {
            // Options about the recording, where there is none: said, not ignored.
            let none = "this run writes no recording (the scene's [outputs] rrd = false); give --rrd PATH to write one";
            if a.spawn {
                anyhow::bail!("--spawn opens the recording in the viewer, and {none}");
            }
            if a.recording_id.is_some() {
                anyhow::bail!("--recording-id names the recording, and {none}");
            }
        }
        if let Some((p, what)) = &rrd {
            set.declare(p, *what)?;
        }
        if let Some(p) = &a.drive_out {
            set.declare(p, "--drive-out")?;
        }
        if let Some(p) = &a.response_out {
            set.declare(p, "--response-out")?;
        } else if !a.response_channels.is_empty() {
            anyhow::bail!("--response-channels applies to --response-out");
        }
        Ok(Paths {
            csv: csv.map(|(p, _)| p),
            json,
            rrd: rrd.map(|(p, _)| p),
        })
    }
}

/// Stages the run's files other than the recording: series CSV, summary JSON, RPC III
/// drive and response files.
fn stage_files(
    a: &RunArgs,
    paths: &Paths,
    result: &truckride::run::RunOutput,
    summary: &truckride::report::RunSummary,
    set: &mut OutputSet,
) -> Result<()> {
    let named: Vec<(&str, &truckride::series::Series)> = result
        .models
        .iter()
        .map(|m| (m.kind.as_str(), &m.series))
        .collect();
    if let Some(p) = &paths.csv {
        set.stage(p, &output::series_csv(&named)?)?;
    }
    if let Some(p) = &paths.json {
        set.stage(p, serde_json::to_string_pretty(summary)?.as_bytes())?;
    }
    let data_type = if a.rpc3_short {
        truckride::rpc3::DataType::ShortInteger
    } else {
        truckride::rpc3::DataType::FloatingPoint
    };
    if let Some(p) = &a.drive_out {
        let file = truckride::drive::drive_file(&result.plates);
        set.stage(p, &file.to_bytes(data_type)?)?;
    }
    if let Some(p) = &a.response_out {
        let channels = if a.response_channels.is_empty() {
            truckride::drive::default_response_channels(&named)
        } else {
            a.response_channels.clone()
        };
        let file = truckride::drive::response_file(&named, &channels)
            .map_err(|e| anyhow::anyhow!("--response-channels: {e}"))?;
        set.stage(p, &file.to_bytes(data_type)?)?;
    }
    Ok(())
}

/// The text summary's line on why the 3D truck's seat r.m.s. differs from the half
/// truck's (`--explain`).
fn explain_text(e: &truckride::study::explain::Explain) -> String {
    if e.total_percent.is_nan() {
        return format!(
            "\nwhy the models differ: the half truck does not respond to this input (seat r.m.s. {:.3e} m/s^2), so the difference has no share of it\n",
            e.seat_rms_m_s2["linear"]
        );
    }
    format!(
        "\nwhy the 3D truck's seat r.m.s. differs from the half truck's, % of the half truck's: total {:+.2} = structure {:+.2}{} + interaction {:+.2}\n",
        e.total_percent,
        e.structure_percent,
        e.effects
            .iter()
            .map(|(n, v)| format!(" + {} {v:+.2}", n.trim_end_matches("_percent")))
            .collect::<String>(),
        e.interaction_percent
    )
}

/// Opens a recording in the rerun viewer, or says how to get one.
fn spawn_viewer(path: &std::path::Path) {
    let found = std::env::var_os("PATH")
        .map(|paths| std::env::split_paths(&paths).any(|d| d.join("rerun").is_file()))
        .unwrap_or(false);
    if !found {
        super::note(&format!(
            "`rerun` is not on PATH, so no viewer was opened; install the viewer that matches this build with `pip install {}`, then `rerun {}`",
            recording::VIEWER_PACKAGE,
            path.display()
        ));
        return;
    }
    if let Err(e) = std::process::Command::new("rerun")
        .arg(path)
        .stdin(std::process::Stdio::null())
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        .spawn()
    {
        super::note(&format!("could not start the rerun viewer: {e}"));
    }
}
