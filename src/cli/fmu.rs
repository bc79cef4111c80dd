//! `truckride fmu`: the 3D truck on its rig as a co-simulation FMU (FMI 2.0 or 3.0), a
//! shell over [`truckride::cosim::export_fmu`].

use std::path::PathBuf;

use anyhow::{Context, Result, bail};
use clap::{Args, ValueEnum};
use serde_json::json;
use truckride::cosim::{CoSimConfig, FmiVersion, MODEL_IDENTIFIER, export_fmu};
use truckride::multibody::NonlinearEffects;
use truckride::output::OutputSet;
use truckride::rig::RigMode;
use truckride::vehicle::{DEFAULT_PRESET, Description};

use super::{TruckArgs, commit_with, print_json, warn};

#[derive(Debug, Clone, Copy, ValueEnum)]
enum Fmi {
    #[value(name = "2")]
    Two,
    #[value(name = "3")]
    Three,
}

#[derive(Debug, Clone, Copy, ValueEnum)]
enum RigArg {
    Ideal,
    Servo,
}

#[derive(Debug, Args)]
pub struct FmuArgs {
    /// The FMU file to write.
    #[arg(long, value_name = "FILE.fmu")]
    out: PathBuf,
    /// FMI version.
    #[arg(long, value_enum, default_value = "2")]
    fmi: Fmi,
    #[command(flatten)]
    truck: TruckArgs,
    /// The rig under the plates: `ideal` (inputs are the plates' motion) or `servo`
    /// (inputs are the servo actuators' commands).
    #[arg(long, value_enum, default_value = "ideal")]
    rig: RigArg,
    /// The internal physics step, s (the FMU's parameter `time_step_s` starts at it).
    #[arg(long, value_name = "S", default_value_t = 0.002)]
    time_step: f64,
    /// The FMU's shared library [default: libtruckride_fmu.so beside this program, as
    /// `cargo build` puts it].
    #[arg(long, value_name = "PATH")]
    library: Option<PathBuf>,
    /// Print JSON.
    #[arg(long)]
    json: bool,
}

/// The library `cargo build` puts beside the executable.
fn default_library() -> Result<PathBuf> {
    let exe = std::env::current_exe().context("finding this program")?;
    let dir = exe.parent().context("this program's folder")?;
    let name = format!("lib{MODEL_IDENTIFIER}.so");
    // A build as a dependency (the tests') leaves it in deps/: the newer of the two.
    let newest = [dir.join(&name), dir.join("deps").join(&name)]
        .into_iter()
        .filter_map(|p| Some((std::fs::metadata(&p).ok()?.modified().ok()?, p)))
        .max();
    if let Some((_, p)) = newest {
        return Ok(p);
    }
    bail!(
        "the FMU library {name} is not beside {} (build it with `cargo build --release`, or give --library)",
        exe.display()
    )
}

pub fn run(a: FmuArgs) -> Result<()> {
    let truck_file = a
        .truck
        .truck
        .clone()
        .unwrap_or_else(Description::default_path);
    let config = CoSimConfig {
        truck: truck_file.clone(),
        preset: a
            .truck
            .preset
            .clone()
            .unwrap_or_else(|| DEFAULT_PRESET.into()),
        scenario: a.truck.scenario,
        set: a.truck.set.clone(),
        rig: match a.rig {
            RigArg::Ideal => RigMode::Ideal,
            RigArg::Servo => RigMode::Servo,
        },
        time_step_s: a.time_step,
        multibody: NonlinearEffects::default(),
    };
    if !(a.time_step.is_finite() && a.time_step >= truckride::limits::MIN_TIME_STEP_S) {
        bail!(
            "--time-step {:e} s: the physics step must be at least {:e} s (as a run's)",
            a.time_step,
            truckride::limits::MIN_TIME_STEP_S
        );
    }
    let version = match a.fmi {
        Fmi::Two => FmiVersion::Two,
        Fmi::Three => FmiVersion::Three,
    };
    let library = match &a.library {
        Some(p) => p.clone(),
        None => default_library()?,
    };
    // The truck is built once here so that a bad one is refused with the CLI's message.
    let (truck, description) = a.truck.build_with_description()?;
    let mut set = OutputSet::new();
    set.inputs(
        description
            .files()
            .iter()
            .map(|(p, what)| (p.as_path(), what.to_string())),
    );
    set.input(&library, "the FMU library");
    set.declare(&a.out, "--out")?;
    let exported = export_fmu(version, config, &library)?;
    set.stage(&a.out, &exported.bytes)?;
    let mut warnings = truck.warnings.clone();
    warnings.extend(exported.warnings.iter().cloned());
    warn(&warnings);
    commit_with(set, || {
        if a.json {
            return print_json(&json!({
                "fmu": a.out,
                "fmi_version": version.as_str(),
                "model_identifier": MODEL_IDENTIFIER,
                "token": exported.token,
                "inputs": exported.inputs,
                "outputs": exported.outputs,
                "parameters": exported.parameters,
                "resources": exported.resources,
                "bytes": exported.bytes.len(),
                "warnings": warnings,
            }));
        }
        outln!(
            "wrote {} (FMI {} co-simulation, {} inputs, {} outputs, {} parameters, {} resource files, {} bytes)",
            a.out.display(),
            version.as_str(),
            exported.inputs,
            exported.outputs,
            exported.parameters,
            exported.resources.len(),
            exported.bytes.len()
        );
        Ok(())
    })
}
