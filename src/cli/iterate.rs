//! `truckride iterate`: drive-file iteration (time waveform replication) on the virtual
//! rig: the plate commands that make the 3D truck reproduce target responses.

use std::path::PathBuf;

use anyhow::{Result, bail};
use clap::Args;
use serde_json::json;
use truckride::excitation::Excitation;
use truckride::output::OutputSet;
use truckride::plot::{self, Line};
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

pub fn run(a: IterateArgs) -> Result<()> {
    let (scene, description) = a.truck.scene(Some(&a.scene))?;
    let spec = IterationSpec {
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
    };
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
    let stem = scene
        .path
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "scene".into());
    let out_dir = PathBuf::from("out");
    let drive_out = a
        .drive_out
        .clone()
        .unwrap_or_else(|| out_dir.join(format!("{stem}-drive.drv")));
    let drive_csv = a
        .drive_csv
        .clone()
        .unwrap_or_else(|| out_dir.join(format!("{stem}-drive.csv")));
    let rrd = a
        .rrd
        .clone()
        .unwrap_or_else(|| out_dir.join(format!("{stem}-iterate.rrd")));
    let mut set = OutputSet::new();
    super::register_inputs(&mut set, &description, Some(&scene));
    set.input(&a.target, "the target file");
    set.declare(&drive_out, "--drive-out")?;
    set.declare(&drive_csv, "--drive-csv")?;
    set.declare(&rrd, "--rrd")?;
    if let Some(d) = &a.plot {
        set.declare_folder(d, "--plot")?;
    }
    super::warn(description.warnings());
    let target = Target::read(&a.target, &a.channels)?;
    let outcome = iteration::iterate(&scene, &description, &target, &spec)?;
    let report = &outcome.report;
    // The drive files.
    let plates = truckride::excitation::PlateSamples {
        step_s: report.drive_step_s,
        displacement_m: outcome.drive.clone(),
        velocity_m_s: vec![[0.0; 4]; outcome.drive.len()],
    };
    let drive = truckride::drive::drive_file(&plates);
    set.stage(&drive_out, &drive.to_bytes(DataType::FloatingPoint)?)?;
    let t: Vec<f64> = (0..outcome.drive.len())
        .map(|i| i as f64 * report.drive_step_s)
        .collect();
    let columns: Vec<(String, Vec<f64>)> = std::iter::once(("t".to_string(), t.clone()))
        .chain(truckride::vehicle::Plate::ALL.iter().map(|p| {
            (
                p.as_str().to_string(),
                outcome.drive.iter().map(|d| d[p.index()]).collect(),
            )
        }))
        .collect();
    let refs: Vec<(&str, &[f64])> = columns
        .iter()
        .map(|(n, v)| (n.as_str(), v.as_slice()))
        .collect();
    set.stage(&drive_csv, &truckride::output::columns_csv(&refs)?)?;
    // The final run, recorded with the targets beside it.
    let excitation = Excitation::from_samples(
        report.drive_step_s,
        outcome.drive.clone(),
        "the iterated drive",
    );
    let mut scene_run = scene.clone();
    scene_run.duration_s = (outcome.drive.len() - 1) as f64 * report.drive_step_s;
    scene_run.output_rate_hz = 1.0 / report.drive_step_s;
    let options = RecordingOptions {
        path: rrd.clone(),
        animation_rate_hz: scene_run.animation_rate_hz(),
        name: format!("{} (drive iteration)", scene.name()),
        recording_id: recording::recording_id_for(&[
            truckride::source::read_bytes(&a.target, truckride::source::MAX_BINARY_BYTES)
                .unwrap_or_default()
                .as_slice(),
            truckride::source::read_bytes(&scene.path, truckride::source::MAX_BINARY_BYTES)
                .unwrap_or_default()
                .as_slice(),
        ]),
    };
    let mut session: Option<recording::Session> = None;
    let result = truckride::run::run_scene_driven(
        &scene_run,
        &description,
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
    set.stage(&rrd, &recording.bytes)?;
    let mut charts = Vec::new();
    if let Some(dir) = &a.plot {
        let lines: Vec<Line> = target
            .channels
            .iter()
            .enumerate()
            .map(|(k, (name, _))| Line {
                label: name.clone(),
                points: report
                    .iterations
                    .iter()
                    .map(|it| {
                        (
                            it.iteration as f64,
                            100.0 * it.channels[name].rms_error_ratio,
                        )
                    })
                    .collect(),
                color: k,
                dashed: false,
            })
            .chain(std::iter::once(Line {
                label: format!("tolerance {:.1} %", 100.0 * report.tolerance),
                points: vec![
                    (1.0, 100.0 * report.tolerance),
                    (
                        report.iterations.len().max(2) as f64,
                        100.0 * report.tolerance,
                    ),
                ],
                color: 7,
                dashed: true,
            }))
            .collect();
        charts.extend(plot::lines(
            &dir.join("iteration_error"),
            "Drive-file iteration: r.m.s. error per channel",
            "iteration",
            "r.m.s. error, % of the target's",
            false,
            &lines,
            &[],
        )?);
        let achieved = &outcome.series;
        for (k, (name, values)) in target.channels.iter().enumerate() {
            let Some(r) = achieved.get(name) else {
                continue;
            };
            // Two seconds from the record's middle: readable.
            let width = ((2.0 / target.step_s) as usize).min(values.len());
            let first = (values.len() - width) / 2;
            let line = |label: &str, v: &[f64], color: usize| Line {
                label: label.to_string(),
                points: (first..first + width)
                    .map(|i| (i as f64 * target.step_s, v[i]))
                    .collect(),
                color,
                dashed: false,
            };
            charts.extend(plot::lines(
                &dir.join(format!("target_{}", name.replace('.', "_"))),
                &format!("{name}: target against achieved"),
                "time, s",
                &format!("{name} ({})", truckride::series::unit_of(name)),
                false,
                &[line("target", values, 7), line("achieved", r, k % 7)],
                &[],
            )?);
        }
        for c in &charts {
            set.stage(&c.path, &c.bytes)?;
        }
    }
    super::commit_with(set, || {
        if a.json {
            let mut v = serde_json::to_value(report)?;
            v["drive_file"] = json!(drive_out.display().to_string());
            v["drive_csv"] = json!(drive_csv.display().to_string());
            v["recording"] = json!({"path": rrd.display().to_string(), "frames": recording.frames});
            v["plots"] = json!(
                charts
                    .iter()
                    .map(|c| c.path.display().to_string())
                    .collect::<Vec<_>>()
            );
            v["warnings"] = json!(summary.warnings);
            return print_json(&v);
        }
        super::warn(&summary.warnings);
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
        let names: Vec<&String> = target.channels.iter().map(|c| &c.0).collect();
        let mut header = format!("  {:>9}", "iteration");
        for n in &names {
            header += &format!(" {:>24}", truncate(n, 24));
        }
        outln!("{header}");
        outln!("  {:>9} {}", "", "r.m.s. error % (peak error)");
        for it in &report.iterations {
            let mut row = format!("  {:>9}", it.iteration);
            for n in &names {
                let e = &it.channels[*n];
                row += &format!(
                    " {:>24}",
                    format!("{:.2} ({:.3})", 100.0 * e.rms_error_ratio, e.peak_error)
                );
            }
            outln!("{row}");
        }
        outln!(
            "{}: {}",
            if report.converged {
                "converged"
            } else {
                "not converged"
            },
            report.stop_reason
        );
        outln!(
            "drive {} and {}; recording {} (target and achieved side by side)",
            drive_out.display(),
            drive_csv.display(),
            rrd.display()
        );
        for c in &charts {
            outln!("chart {}", c.path.display());
        }
        Ok(())
    })
}

fn truncate(s: &str, n: usize) -> String {
    if s.len() <= n {
        s.to_string()
    } else {
        format!("..{}", &s[s.len() - (n - 2)..])
    }
}
