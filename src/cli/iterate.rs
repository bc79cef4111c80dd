//! `truckride iterate`: drive-file iteration (time waveform replication) on the virtual
//! rig: the plate commands that make the 3D truck reproduce target responses.

use std::path::PathBuf;

use anyhow::{Result, bail};
use clap::Args;
use serde_json::json;
use truckride::excitation::Excitation;
use truckride::output::OutputSet;
use truckride::recording::{self, RecordingOptions};
use truckride::rpc3::DataType;
use truckride::scene::ModelKind;
use truckride::study::iteration::{self, IdentificationSpec, IterationSpec, Target};

use super::{TruckArgs, print_json};

#[derive(Debug, Args)]
pub struct IterateArgs {
    /// Scene giving the truck, the rig (a servo rig, as a lab's), the effects and the
    /// time step; its excitation is replaced by the drive.
    scene: PathBuf,
    /// Target responses: CSV (`t` or `time_s` and one column per channel) or RPC III
    /// (`.rsp`, `.tim`, ...), channels named as in the run's CSV
    /// (`multibody.front_axle.acceleration_m_s2`, the model optional).
    #[arg(long, value_name = "FILE")]
    target: PathBuf,
    /// The target channels to reproduce, comma-separated [default: all of the file's].
    #[arg(long, value_delimiter = ',', value_name = "CHANNEL,...")]
    channels: Vec<String>,
    /// Stop when every channel's r.m.s. error is below this share of its r.m.s.
    #[arg(long, default_value_t = 0.05)]
    tolerance: f64,
    /// At most this many iterations.
    #[arg(long, default_value_t = 8)]
    max_iterations: usize,
    /// The update's gain (1: the full correction each iteration).
    #[arg(long, default_value_t = 1.0)]
    gain: f64,
    /// Singular values of the identified response below this share of the largest are
    /// dropped from its pseudo-inverse.
    #[arg(long, default_value_t = 0.01)]
    rcond: f64,
    /// The identification's command r.m.s. per plate, m.
    #[arg(long, default_value_t = 0.002, value_name = "M")]
    identification_amplitude_m: f64,
    /// The identification's (and the drive's) band, Hz: LO:HI.
    #[arg(long, default_value = "0.25:50", value_name = "LO:HI")]
    band_hz: String,
    /// The drive as an RPC III drive file [default: out/<scene>-drive.drv].
    #[arg(long, value_name = "PATH")]
    drive_out: Option<PathBuf>,
    /// The drive as CSV (t, front_left, ...; a replay file) [default:
    /// out/<scene>-drive.csv].
    #[arg(long, value_name = "PATH")]
    drive_csv: Option<PathBuf>,
    /// The final run's recording: target and achieved side by side [default:
    /// out/<scene>-iterate.rrd].
    #[arg(long, value_name = "PATH")]
    rrd: Option<PathBuf>,
    /// Write the charts (error per iteration, each target against the achieved) here.
    #[arg(long, value_name = "DIR")]
    plot: Option<PathBuf>,
    /// Print JSON instead of the readable table.
    #[arg(long)]
    json: bool,
    #[command(flatten)]
    truck: TruckArgs,
}

fn band(text: &str) -> Result<(f64, f64)> {
    let parsed = text
        .split_once(':')
        .and_then(|(a, b)| Some((a.trim().parse::<f64>().ok()?, b.trim().parse::<f64>().ok()?)));
    match parsed {
        Some((lo, hi)) if lo.is_finite() && hi.is_finite() && lo > 0.0 && hi > lo => Ok((lo, hi)),
        _ => bail!("--band-hz '{text}': expected LO:HI in Hz, 0 < LO < HI, e.g. 0.25:50"),
    }
}

/// The iteration the options ask for, each checked.
fn spec(a: &IterateArgs) -> Result<IterationSpec> {
    if !(a.tolerance.is_finite() && a.tolerance > 0.0 && a.tolerance < 1.0) {
        bail!("--tolerance {}: a share between 0 and 1", a.tolerance);
    }
    if !(1..=100).contains(&a.max_iterations) {
        bail!("--max-iterations {}: between 1 and 100", a.max_iterations);
    }
    if !(a.gain.is_finite() && a.gain > 0.0 && a.gain <= 2.0) {
        bail!("--gain {}: in (0, 2]", a.gain);
    }
    if !(a.rcond.is_finite() && a.rcond > 0.0 && a.rcond < 1.0) {
        bail!("--rcond {}: between 0 and 1", a.rcond);
    }
    if !(a.identification_amplitude_m.is_finite() && a.identification_amplitude_m > 0.0) {
        bail!(
            "--identification-amplitude-m {}: must be positive",
            a.identification_amplitude_m
        );
    }
    Ok(IterationSpec {
        tolerance: a.tolerance,
        max_iterations: a.max_iterations,
        gain: a.gain,
        rcond: a.rcond,
        identification: IdentificationSpec {
            amplitude_m: a.identification_amplitude_m,
            band_hz: band(&a.band_hz)?,
            ..IdentificationSpec::default()
        },
        ..IterationSpec::default()
    })
}

/// Where the drive, its CSV and the recording go (by default `out/<scene>-...`).
struct Outputs {
    drive_out: PathBuf,
    drive_csv: PathBuf,
    rrd: PathBuf,
}

impl Outputs {
    fn of(a: &IterateArgs, scene: &truckride::scene::Scene) -> Self {
        let stem = scene.name();
        let out_dir = PathBuf::from("out");
        let or = |p: &Option<PathBuf>, suffix: &str| {
            p.clone()
                .unwrap_or_else(|| out_dir.join(format!("{stem}-{suffix}")))
        };
        Outputs {
            drive_out: or(&a.drive_out, "drive.drv"),
            drive_csv: or(&a.drive_csv, "drive.csv"),
            rrd: or(&a.rrd, "iterate.rrd"),
        }
    }
}

/// Stages the drive as an RPC III drive file and as CSV (a replay file).
fn stage_drive(
    set: &mut OutputSet,
    out: &Outputs,
    outcome: &iteration::IterationOutcome,
) -> Result<()> {
    let (drive, step_s) = (&outcome.drive, outcome.report.drive_step_s);
    let samples = truckride::excitation::PlateSamples {
        plates: outcome.plates.clone(),
        step_s,
        displacement_m: drive.to_vec(),
        velocity_m_s: vec![[0.0; truckride::vehicle::MAX_PLATES]; drive.len()],
    };
    let file = truckride::drive::drive_file(&samples);
    set.stage(&out.drive_out, &file.to_bytes(DataType::FloatingPoint)?)?;
    let t: Vec<f64> = (0..drive.len()).map(|i| i as f64 * step_s).collect();
    let columns: Vec<(String, Vec<f64>)> = std::iter::once(("t".to_string(), t))
        .chain(outcome.plates.iter().map(|p| {
            (
                outcome.plates.name(p),
                drive.iter().map(|d| d[p.index()]).collect(),
            )
        }))
        .collect();
    let refs: Vec<(&str, &[f64])> = columns
        .iter()
        .map(|(n, v)| (n.as_str(), v.as_slice()))
        .collect();
    set.stage(&out.drive_csv, &truckride::output::columns_csv(&refs)?)?;
    Ok(())
}

/// The final run on the iterated drive, recorded with the targets beside what it
/// achieved: its summary and the recording.
fn final_run(
    a: &IterateArgs,
    scene: &truckride::scene::Scene,
    description: &truckride::vehicle::Description,
    outcome: &iteration::IterationOutcome,
    target: &Target,
    rrd: &std::path::Path,
) -> Result<(truckride::report::RunSummary, recording::Recording)> {
    let report = &outcome.report;
    let excitation = Excitation::from_samples(
        &outcome.plates,
        report.drive_step_s,
        outcome.drive.clone(),
        "the iterated drive",
    );
    let mut scene_run = scene.clone();
    scene_run.duration_s = (outcome.drive.len() - 1) as f64 * report.drive_step_s;
    scene_run.output_rate_hz = 1.0 / report.drive_step_s;
    let read = |p: &std::path::Path| {
        truckride::source::read_bytes(p, truckride::source::MAX_BINARY_BYTES).unwrap_or_default()
    };
    let options = RecordingOptions {
        path: rrd.to_path_buf(),
        animation_rate_hz: scene_run.animation_rate_hz(),
        name: format!("{} (drive iteration)", scene.name()),
        recording_id: recording::recording_id_for(&[
            read(&a.target).as_slice(),
            read(&scene.path).as_slice(),
        ]),
    };
    let mut session: Option<recording::Session> = None;
    let result = truckride::run::run_scene_driven(
        &scene_run,
        description,
        &[ModelKind::Multibody],
        Some(&excitation),
        |truck, model| {
            if session.is_none() {
                session = Some(recording::Session::start(&options, truck)?);
            }
            if let Some(s) = session.as_mut() {
                s.log_model(truck, model)?;
            }
            Ok::<(), anyhow::Error>(())
        },
    )?;
    let summary = result.summary();
    let mut session = session.expect("the multibody model ran");
    session.log_targets(target.step_s, &target.channels, &result.models[0].series)?;
    let recording = session.finish(&result, &summary)?;
    Ok((summary, recording))
}

pub fn run(a: IterateArgs) -> Result<()> {
    let (scene, description) = a.truck.scene(Some(&a.scene))?;
    let spec = spec(&a)?;
    let out = Outputs::of(&a, &scene);
    let mut set = OutputSet::new();
    super::register_inputs(&mut set, &description, Some(&scene));
    set.input(&a.target, "the target file");
    set.declare(&out.drive_out, "--drive-out")?;
    set.declare(&out.drive_csv, "--drive-csv")?;
    set.declare(&out.rrd, "--rrd")?;
    if let Some(d) = &a.plot {
        set.declare_folder(d, "--plot")?;
    }
    super::warn(description.warnings());
    let target = Target::read(&a.target, &a.channels)?;
    let outcome = iteration::iterate(&scene, &description, &target, &spec)?;
    let report = &outcome.report;
    stage_drive(&mut set, &out, &outcome)?;
    let (summary, recording) = final_run(&a, &scene, &description, &outcome, &target, &out.rrd)?;
    set.stage(&out.rrd, &recording.bytes)?;
    let charts = match &a.plot {
        Some(dir) => truckride::report::iteration::charts(dir, report, &target, &outcome.series)?,
        None => Vec::new(),
    };
    for c in &charts {
        set.stage(&c.path, &c.bytes)?;
    }
    let warnings: Vec<String> = report
        .warnings
        .iter()
        .chain(&summary.warnings)
        .cloned()
        .collect();
    super::commit_with(set, || {
        if a.json {
            let mut v = serde_json::to_value(report)?;
            v["drive_file"] = json!(out.drive_out.display().to_string());
            v["drive_csv"] = json!(out.drive_csv.display().to_string());
            v["recording"] =
                json!({"path": out.rrd.display().to_string(), "frames": recording.frames});
            v["plots"] = json!(
                charts
                    .iter()
                    .map(|c| c.path.display().to_string())
                    .collect::<Vec<_>>()
            );
            v["warnings"] = json!(warnings);
            return print_json(&v);
        }
        super::warn(&warnings);
        outln!(
            "Drive-file iteration of {} on {} ({} channels; identification {} m r.m.s., {}-{} Hz, coherence at least {:.3})",
            a.target.display(),
            scene.path.display(),
            target.channels.len(),
            report.identification.amplitude_m,
            report.identification.band_hz[0],
            report.identification.band_hz[1],
            report.identification.coherence_min
        );
        super::emit(&truckride::report::iteration::table(report, &target))?;
        outln!(
            "drive {} and {}; recording {} (target and achieved side by side)",
            out.drive_out.display(),
            out.drive_csv.display(),
            out.rrd.display()
        );
        for c in &charts {
            outln!("chart {}", c.path.display());
        }
        Ok(())
    })
}
