//! Command-line interface: one module per command, shared options here.

mod comfort;
mod compare;
mod frf;
mod modes;
mod params;
mod run;
mod scenarios;
mod sweep;

use std::path::PathBuf;

use anyhow::{Context, Result};
use clap::{Args, Parser, Subcommand};
use truckride::vehicle::{DEFAULT_PRESET, Description, Override, Truck, Variant};

/// Ride comfort of heavy trucks on a virtual four-post shaker rig.
#[derive(Debug, Parser)]
#[command(name = "truckride", version, about, long_about = None)]
pub struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Run a scene (default: the thesis bump, scenes/bump-10kmh.toml) and summarise it.
    Run(run::RunArgs),
    /// Modes of the 7-DOF half truck: natural frequencies, damping ratios, shapes.
    Modes(modes::ModesArgs),
    /// Frequency response of the 7-DOF half truck to road input.
    Frf(frf::FrfArgs),
    /// ISO 2631-1 evaluation of measured accelerations (CSV): a_w, VDV, MTVV, comfort.
    Comfort(comfort::ComfortArgs),
    /// The 7-DOF parameters derived from the truck description (Table 4.2's names).
    Params(params::ParamsArgs),
    /// The twelve cabin-suspension design scenarios (Table 4.3) through both models.
    Scenarios(scenarios::ScenariosArgs),
    /// A grid over cabin-mount rate and damping: seat a_w, constraints, the optimum.
    Sweep(sweep::SweepArgs),
    /// Linear against multibody across bump heights and speeds, and why they differ.
    Compare(compare::CompareArgs),
}

/// Which truck: the description file, a preset, a design scenario, overrides.
#[derive(Debug, Clone, Args)]
pub struct TruckArgs {
    /// Truck description file [default: models/truck.toml].
    #[arg(long, value_name = "PATH")]
    pub truck: Option<PathBuf>,
    /// Parameter preset: table-4.2 (default) or matlab-listing.
    #[arg(long = "params", value_name = "PRESET")]
    pub preset: Option<String>,
    /// Design scenario of Table 4.3 (1-12), applied to the cabin mounts.
    #[arg(long, value_name = "N")]
    pub scenario: Option<u32>,
    /// Override an element, group or link: NAME.FIELD=VALUE, e.g.
    /// cabin_mount_front.k=25000 (N/m), seat.c=1500 (N s/m), cabin.mass=1100 (kg).
    #[arg(long = "set", value_name = "NAME.FIELD=VALUE")]
    pub set: Vec<String>,
}

impl TruckArgs {
    pub fn overrides(&self) -> Result<Vec<Override>> {
        self.set
            .iter()
            .map(|s| Override::parse(s, "--set").map_err(Into::into))
            .collect()
    }

    pub fn description(&self, default: Option<PathBuf>) -> Result<Description> {
        let path = self
            .truck
            .clone()
            .or(default)
            .unwrap_or_else(Description::default_path);
        Ok(Description::load(&path)?)
    }

    /// A scene file (default: the thesis bump) with these truck options applied, and the
    /// description its truck comes from.
    pub fn scene(&self, path: Option<&PathBuf>) -> Result<(truckride::scene::Scene, Description)> {
        use truckride::scene::Scene;
        let path = path.cloned().unwrap_or_else(Scene::default_path);
        let scene =
            Scene::load(&path)?.with_cli(self.preset.clone(), self.scenario, self.overrides()?);
        let description = self.description(Some(scene.truck_file.clone()))?;
        Ok((scene, description))
    }

    /// The truck for commands without a scene.
    pub fn build(&self) -> Result<Truck> {
        let description = self.description(None)?;
        let variant = Variant {
            preset: self.preset.clone().unwrap_or_else(|| DEFAULT_PRESET.into()),
            scenario: self.scenario,
            overrides: self.overrides()?,
        };
        Ok(description.truck(&variant)?)
    }
}

/// Machine-readable outputs.
#[derive(Debug, Clone, Args)]
pub struct OutputArgs {
    /// Print JSON instead of the readable summary.
    #[arg(long)]
    pub json: bool,
    /// Write the series to a CSV file.
    #[arg(long, value_name = "PATH")]
    pub csv: Option<PathBuf>,
}

impl OutputArgs {
    /// Refuses an unwritable CSV path before any work is done.
    pub fn check(&self) -> Result<()> {
        if let Some(p) = &self.csv {
            truckride::output::check_writable(p)?;
        }
        Ok(())
    }

    pub fn write_csv(&self, bytes: impl FnOnce() -> Result<Vec<u8>, csv::Error>) -> Result<()> {
        if let Some(p) = &self.csv {
            let b = bytes().context("formatting CSV")?;
            truckride::output::write_atomic(p, &b)?;
        }
        Ok(())
    }
}

/// What every study command writes: CSV, charts, JSON or a table.
#[derive(Debug, Clone, Args)]
pub struct StudyOutputArgs {
    /// Write the charts (PNG and SVG) into this folder.
    #[arg(long, value_name = "DIR")]
    pub plot: Option<PathBuf>,
    #[command(flatten)]
    pub out: OutputArgs,
}

impl StudyOutputArgs {
    /// Refuses unwritable outputs before the study runs (making nothing).
    pub fn check(&self) -> Result<()> {
        self.out.check()?;
        if let Some(d) = &self.plot {
            truckride::output::check_folder_writable(d)?;
        }
        Ok(())
    }

    /// Writes the CSV and the charts, then prints `json` (with the charts' paths under
    /// `plots`) or `text` and the charts' paths.
    pub fn finish(
        &self,
        mut json: serde_json::Value,
        csv: impl FnOnce() -> Result<Vec<u8>, csv::Error>,
        charts: impl FnOnce(&std::path::Path) -> Result<Vec<PathBuf>, truckride::study::StudyError>,
        text: impl FnOnce() -> String,
    ) -> Result<()> {
        self.out.write_csv(csv)?;
        let plots = match &self.plot {
            Some(d) => charts(d)?,
            None => Vec::new(),
        };
        if self.out.json {
            json["plots"] = serde_json::json!(plots);
            print_json(&json)
        } else {
            print!("{}", text());
            for p in plots {
                println!("chart {}", p.display());
            }
            Ok(())
        }
    }
}

pub fn print_json(value: &impl serde::Serialize) -> Result<()> {
    println!("{}", serde_json::to_string_pretty(value)?);
    Ok(())
}

pub fn run(cli: Cli) -> Result<()> {
    match cli.command {
        Command::Run(a) => run::run(a),
        Command::Modes(a) => modes::run(a),
        Command::Frf(a) => frf::run(a),
        Command::Params(a) => params::run(a),
        Command::Comfort(a) => comfort::run(a),
        Command::Scenarios(a) => scenarios::run(a),
        Command::Sweep(a) => sweep::run(a),
        Command::Compare(a) => compare::run(a),
    }
}
