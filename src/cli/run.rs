//! `truckride run`: run a scene through the models and summarise.

use std::path::PathBuf;

use anyhow::Result;
use clap::{Args, ValueEnum};
use truckride::output;
use truckride::recording::{self, RecordingOptions};
use truckride::run::run_scene_with;
use truckride::scene::ModelKind;

use super::{OutputArgs, TruckArgs, print_json};

#[derive(Debug, Clone, Copy, ValueEnum)]
enum ModelArg {
    Linear,
    Multibody,
    Both,
}

#[derive(Debug, Args)]
pub struct RunArgs {
    /// Scene file [default: scenes/bump-10kmh.toml].
    scene: Option<PathBuf>,
    /// Which model(s) to run [default: the scene's models, both unless it says].
    #[arg(long, value_enum)]
    model: Option<ModelArg>,
    /// Rerun recording to write [default: the scene's, else out/<scene>.rrd].
    #[arg(long, value_name = "PATH")]
    rrd: Option<PathBuf>,
    /// Also open the recording in the rerun viewer (needs `rerun` on PATH).
    #[arg(long)]
    spawn: bool,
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
        Some(ModelArg::Multibody) => vec![ModelKind::Multibody],
        Some(ModelArg::Both) => vec![ModelKind::Linear, ModelKind::Multibody],
    };
    // Every output path is checked before the run starts.
    let csv_path = a.out.csv.clone().or(scene.outputs.csv.clone());
    let json_path = scene.outputs.json.clone();
    let rrd_path = a.rrd.clone().unwrap_or_else(|| scene.rrd_path());
    for p in csv_path.iter().chain(json_path.iter()).chain([&rrd_path]) {
        output::check_writable(p)?;
    }
    // The recording takes each model as soon as it has run.
    let options = RecordingOptions {
        path: rrd_path,
        animation_rate_hz: scene.animation_rate_hz(),
    };
    let mut session: Option<recording::Session> = None;
    let result = run_scene_with(&scene, &description, &models, |truck, model| {
        if session.is_none() {
            session = Some(recording::Session::start(&options, truck)?);
        }
        if let Some(s) = session.as_mut() {
            s.log_model(truck, model)?;
        }
        Ok(())
    })?;
    let summary = result.summary();
    if let Some(p) = &csv_path {
        let named: Vec<(&str, &truckride::series::Series)> = result
            .models
            .iter()
            .map(|m| (m.kind.as_str(), &m.series))
            .collect();
        output::write_atomic(p, &output::series_csv(&named)?)?;
    }
    if let Some(p) = &json_path {
        output::write_atomic(p, serde_json::to_string_pretty(&summary)?.as_bytes())?;
    }
    let recording = match session {
        Some(s) => s.finish(&result, &summary)?,
        None => recording::write(&result, &summary, &options)?,
    };
    if a.spawn {
        spawn_viewer(&recording.path);
    }
    if a.out.json {
        let mut v = serde_json::to_value(&summary)?;
        v["recording"] = serde_json::json!({
            "path": recording.path.display().to_string(),
            "bytes": recording.bytes,
            "frames": recording.frames,
        });
        print_json(&v)
    } else {
        print!("{}", summary.to_text());
        println!(
            "\nrecording {} ({:.2} MiB, {} frames): open it with `rerun {}`",
            recording.path.display(),
            recording.bytes as f64 / (1024.0 * 1024.0),
            recording.frames,
            recording.path.display()
        );
        Ok(())
    }
}

/// Opens a recording in the rerun viewer, or says how to get one.
fn spawn_viewer(path: &std::path::Path) {
    let found = std::env::var_os("PATH")
        .map(|paths| std::env::split_paths(&paths).any(|d| d.join("rerun").is_file()))
        .unwrap_or(false);
    if !found {
        eprintln!(
            "note: `rerun` is not on PATH, so no viewer was opened; install the viewer that matches this build with `pip install {}`, then `rerun {}`",
            recording::VIEWER_PACKAGE,
            path.display()
        );
        return;
    }
    if let Err(e) = std::process::Command::new("rerun")
        .arg(path)
        .stdin(std::process::Stdio::null())
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        .spawn()
    {
        eprintln!("note: could not start the rerun viewer: {e}");
    }
}
