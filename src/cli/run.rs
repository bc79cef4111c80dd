//! `truckride run`: run a scene through the models and summarise.

use std::path::PathBuf;

use anyhow::Result;
use clap::{Args, ValueEnum};
use truckride::output;
use truckride::run::run_scene;
use truckride::scene::{ModelKind, Scene};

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
    /// Which model(s) to run [default: the scene's models].
    #[arg(long, value_enum)]
    model: Option<ModelArg>,
    #[command(flatten)]
    truck: TruckArgs,
    #[command(flatten)]
    out: OutputArgs,
}

pub fn run(a: RunArgs) -> Result<()> {
    let path = a.scene.clone().unwrap_or_else(Scene::default_path);
    let scene = Scene::load(&path)?.with_cli(
        a.truck.preset.clone(),
        a.truck.scenario,
        a.truck.overrides()?,
    );
    let description = a.truck.description(Some(scene.truck_file.clone()))?;
    let models = match a.model {
        None => scene.models.clone(),
        Some(ModelArg::Linear) => vec![ModelKind::Linear],
        Some(ModelArg::Multibody) => vec![ModelKind::Multibody],
        Some(ModelArg::Both) => vec![ModelKind::Linear, ModelKind::Multibody],
    };
    // Every output path is checked before the run starts.
    let csv_path = a.out.csv.clone().or(scene.outputs.csv.clone());
    let json_path = scene.outputs.json.clone();
    for p in csv_path.iter().chain(json_path.iter()) {
        output::check_writable(p)?;
    }
    let result = run_scene(&scene, &description, &models)?;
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
    if a.out.json {
        print_json(&summary)
    } else {
        print!("{}", summary.to_text());
        Ok(())
    }
}
