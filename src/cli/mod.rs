//! Command-line interface: one module per command, shared options here.

mod comfort;
mod frf;
mod modes;
mod params;
mod run;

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
    }
}
