//! Command-line interface: one module per command, shared options here.

/// `println!` to standard output that returns the error (a closed pipe, a full disk)
/// instead of panicking; for functions that return `anyhow::Result`.
macro_rules! outln {
    ($($t:tt)*) => {
        $crate::cli::emit(&format!("{}\n", format_args!($($t)*)))?
    };
}

pub(crate) mod check;
mod comfort;
mod compare;
mod explore;
mod fmu;
pub(crate) mod frf;
mod iterate;
mod laws;
pub(crate) mod modes;
mod optimise;
pub(crate) mod params;
pub(crate) mod run;
mod scenarios;
mod slurm;
mod study;
mod sweep;

use std::path::PathBuf;

use anyhow::{Context, Result};
use clap::{Args, CommandFactory, FromArgMatches, Parser, Subcommand};
use truckride::output::OutputSet;
use truckride::vehicle::{DEFAULT_PRESET, Description, Override, Truck, Variant};

/// Standard output could not be written.
#[derive(Debug, thiserror::Error)]
#[error("cannot write to standard output: {0}")]
pub struct StdoutError(pub std::io::Error);

thread_local! {
    /// What [`emit`] holds back while a command's printing is captured.
    static CAPTURED: std::cell::RefCell<Option<Vec<u8>>> = const { std::cell::RefCell::new(None) };
}

/// Runs `print` with [`emit`] (and `outln!`) collecting into a buffer instead of standard
/// output, and returns what it printed: to be staged with the command's files
/// ([`OutputSet::stage_stdout`]) so that both are committed together.
pub fn capture(print: impl FnOnce() -> Result<()>) -> Result<Vec<u8>> {
    CAPTURED.with(|c| *c.borrow_mut() = Some(Vec::new()));
    let printed = print();
    let bytes = CAPTURED.with(|c| c.borrow_mut().take()).unwrap_or_default();
    printed.map(|()| bytes)
}

/// Commits `set` with what `print` prints: standard output and the files together (see
/// [`OutputSet::commit`]).
pub fn commit_with(mut set: OutputSet, print: impl FnOnce() -> Result<()>) -> Result<()> {
    let printed = capture(print)?;
    set.stage_stdout(printed);
    set.commit()?;
    Ok(())
}

/// Writes `text` to standard output (or to the capture, see [`capture`]).
pub fn emit(text: &str) -> Result<()> {
    let captured = CAPTURED.with(|c| {
        c.borrow_mut()
            .as_mut()
            .map(|buffer| buffer.extend_from_slice(text.as_bytes()))
            .is_some()
    });
    if captured {
        return Ok(());
    }
    truckride::console::write_stdout(text.as_bytes()).map_err(|e| StdoutError(e).into())
}

/// The error and its causes, each said once: a cause whose text the message already holds
/// (`cannot read X: No such file` over the I/O error itself) is not repeated.
pub fn message(e: &anyhow::Error) -> String {
    let mut msg = e.to_string();
    for cause in e.chain().skip(1) {
        let c = cause.to_string();
        if !msg.contains(&c) {
            msg.push_str(": ");
            msg.push_str(&c);
        }
    }
    msg
}

/// Prints warnings on standard error, one per line.
pub fn warn(warnings: &[String]) {
    use std::io::Write;
    let mut err = std::io::stderr().lock();
    for w in warnings {
        let _ = writeln!(err, "warning: {w}");
    }
}

/// Prints a note on standard error.
pub fn note(text: &str) {
    use std::io::Write;
    let _ = writeln!(std::io::stderr(), "note: {text}");
}

impl Cli {
    /// Whether the command handles SIGINT and SIGTERM itself (the explorer's server shuts
    /// down cleanly on them) rather than by the temporary-file clean-up's exit.
    pub fn handles_signals(&self) -> bool {
        matches!(self.command, Command::Explore(_))
    }

    /// Parses the command line; every option that takes a value also takes a negative
    /// number (`--heights-m -0.1` is a value, not a flag).
    pub fn parse_args() -> Self {
        let command = Cli::command().mut_subcommands(|sub| {
            sub.mut_args(|a| {
                if a.get_action().takes_values() || a.is_positional() {
                    a.allow_negative_numbers(true)
                } else {
                    a
                }
            })
        });
        let matches = command.get_matches();
        Cli::from_arg_matches(&matches).unwrap_or_else(|e| e.exit())
    }
}

/// Registers every file a command reads (the truck description's files, and the scene's
/// when there is one), so that no output replaces one of them.
pub fn register_inputs(
    set: &mut OutputSet,
    description: &Description,
    scene: Option<&truckride::scene::Scene>,
) {
    for (p, what) in description.files() {
        set.input(p, *what);
    }
    if let Some(s) = scene {
        for (p, what) in s.files() {
            set.input(&p, what);
        }
    }
}

/// Ride comfort of heavy trucks on a virtual shaker rig of one plate per wheel station
/// (four, six or eight posts).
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
    /// Modes of the half truck (7 DOF for two axles, 5 + N for N): natural frequencies, damping ratios, shapes.
    Modes(modes::ModesArgs),
    /// Frequency response of the half truck (or the linearised 3D truck) to road input.
    Frf(frf::FrfArgs),
    /// ISO 2631-1 evaluation of measured accelerations (CSV): a_w, VDV, MTVV, comfort.
    Comfort(comfort::ComfortArgs),
    /// The half truck's parameters derived from the truck description (Table 4.2's names).
    Params(params::ParamsArgs),
    /// The truck as truckride reads it: mass and CG, axle loads, each element's static
    /// force, deflection and travel to its stop, the bodies, the lowest modes, warnings.
    Check(check::CheckArgs),
    /// The twelve cabin-suspension design scenarios (Table 4.3) through both models.
    Scenarios(scenarios::ScenariosArgs),
    /// A grid over cabin-mount rate and damping: seat a_w, constraints, the optimum.
    Sweep(sweep::SweepArgs),
    /// Linear against multibody across bump heights and speeds, and why they differ.
    Compare(compare::CompareArgs),
    /// Drive-file iteration: the plate commands that make the 3D truck on the rig
    /// reproduce target responses (RPC III or CSV), as a rig lab iterates its drives.
    Iterate(iterate::IterateArgs),
    /// Constrained minimisation over any parameters (Sobol start, Nelder-Mead), the
    /// optimum confirmed by a full run.
    Optimise(optimise::OptimiseArgs),
    /// Merge the part files of a sharded study into its result (exactly the unsharded
    /// study's output).
    Merge(study::MergeArgs),
    /// Write a Slurm job array (one shard per task) and the merge job for a study.
    Slurm(slurm::SlurmArgs),
    /// The design explorer: a local web page with the parameters, the modes, the FRFs,
    /// ISO 2631-1 comfort, the design map and 3D runs, live.
    Explore(explore::ExploreArgs),
    /// The force laws a truck file may name: equations, parameters, roles.
    Laws(laws::LawsArgs),
    /// The 3D truck on its rig as a co-simulation FMU (FMI 2.0 or 3.0) for any FMI
    /// master: the plates' motion in, every channel of the 3D run out.
    Fmu(fmu::FmuArgs),
}

/// Which truck: the description file, a preset, a design scenario, overrides.
#[derive(Debug, Clone, Args)]
pub struct TruckArgs {
    /// Truck description file [default: models/truck.toml].
    #[arg(long, value_name = "PATH")]
    pub truck: Option<PathBuf>,
    /// Parameter preset of the truck's presets file (the thesis truck: table-4.2, the default, or matlab-listing).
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
        Ok(Override::parse_all(&self.set, "--set")?)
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

    /// The truck for commands without a scene, with the description it comes from.
    pub fn build_with_description(&self) -> Result<(Truck, Description)> {
        let description = self.description(None)?;
        let variant = Variant {
            preset: self.preset.clone().unwrap_or_else(|| DEFAULT_PRESET.into()),
            scenario: self.scenario,
            overrides: self.overrides()?,
        };
        let truck = description.truck(&variant)?;
        warn(&truck.warnings);
        Ok((truck, description))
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
    /// Declares the CSV before any work (refused when it is an input, or unwritable).
    pub fn declare(&self, set: &mut OutputSet) -> Result<()> {
        if let Some(p) = &self.csv {
            set.declare(p, "--csv")?;
        }
        Ok(())
    }

    /// Stages the CSV.
    pub fn stage_csv(
        &self,
        set: &mut OutputSet,
        bytes: impl FnOnce() -> Result<Vec<u8>, csv::Error>,
    ) -> Result<()> {
        if let Some(p) = &self.csv {
            let b = bytes().context("formatting CSV")?;
            set.stage(p, &b)?;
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
    /// Declares the outputs before the study runs (making nothing).
    pub fn declare(&self, set: &mut OutputSet) -> Result<()> {
        self.out.declare(set)?;
        if let Some(d) = &self.plot {
            set.declare_folder(d, "--plot")?;
        }
        Ok(())
    }

    /// Stages the CSV and the charts, commits them, then prints `json` (with the charts'
    /// paths under `plots`) or `text` and the charts' paths.
    pub fn finish(
        &self,
        mut set: OutputSet,
        mut json: serde_json::Value,
        csv: impl FnOnce() -> Result<Vec<u8>, csv::Error>,
        charts: impl FnOnce(
            &std::path::Path,
        )
            -> Result<Vec<truckride::plot::ChartFile>, truckride::study::StudyError>,
        text: impl FnOnce() -> String,
    ) -> Result<()> {
        self.out.stage_csv(&mut set, csv)?;
        let mut plots = Vec::new();
        if let Some(d) = &self.plot {
            for c in charts(d)? {
                set.stage(&c.path, &c.bytes)?;
                plots.push(c.path);
            }
        }
        commit_with(set, || {
            if self.out.json {
                json["plots"] = serde_json::json!(plots);
                print_json(&json)
            } else {
                emit(&text())?;
                for p in plots {
                    outln!("chart {}", p.display());
                }
                Ok(())
            }
        })
    }
}

pub fn print_json(value: &impl serde::Serialize) -> Result<()> {
    emit(&format!("{}\n", serde_json::to_string_pretty(value)?))
}

pub fn run(cli: Cli) -> Result<()> {
    match cli.command {
        Command::Run(a) => run::run(a),
        Command::Laws(a) => laws::run(a),
        Command::Fmu(a) => fmu::run(a),
        Command::Modes(a) => modes::run(a),
        Command::Frf(a) => frf::run(a),
        Command::Params(a) => params::run(a),
        Command::Check(a) => check::run(a),
        Command::Comfort(a) => comfort::run(a),
        Command::Scenarios(a) => scenarios::run(a),
        Command::Sweep(a) => sweep::run(a),
        Command::Compare(a) => compare::run(a),
        Command::Iterate(a) => iterate::run(a),
        Command::Optimise(a) => optimise::run(a),
        Command::Merge(a) => study::merge(a),
        Command::Slurm(a) => slurm::run(a),
        Command::Explore(a) => explore::run(a),
    }
}
