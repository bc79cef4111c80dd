//! Drive-file iteration (time waveform replication, "remote parameter control"): the
//! plate commands that make the truck on the rig reproduce responses measured on the road
//! (axle or cabin-floor accelerations), found as a rig lab finds them.
//!
//! 1. Identification ([`identify`]): the response `H` (targets x plates, per frequency
//!    line) from four uncorrelated random commands, by H1 with coherence.
//! 2. First drive, per frequency bin of the target's spectrum `T`: `D1 = H+ T`, with
//!    `H+` the pseudo-inverse that drops singular values below `rcond` times the largest
//!    (the stated regularisation; outside the identified band the drive is zero).
//! 3. Each iteration runs the (nonlinear) 3D truck on the scene's rig with the drive
//!    `D_k` and updates `D_(k+1) = D_k + alpha H+ (T - R_k)`.
//! 4. It stops when every channel's `rms(T - R) / rms(T)` is below the tolerance
//!    (converged), or after the maximum number of iterations, or when the worst error
//!    grew two iterations in a row (the target is out of the rig's reach, or the truck
//!    too nonlinear for the identification), or before sending a drive beyond the rig's
//!    limits (the last drive within them is kept): it never loops or diverges silently,
//!    and says why it stopped.
//!
//! Spectra are taken over the whole record zero-padded to twice its length (so that the
//! drive's filtering is a linear, not a circular, convolution); the drive is ramped in
//! over a tenth of a second. The inverse is not causal (it leads where the rig and the
//! truck lag), so near the record's end it anticipates the padding's silence: as rig
//! labs give their drives a lead-out, the record's last `lead_out_s` (1 s) is neither
//! judged nor corrected.

pub mod identify;
pub mod target;

use std::collections::BTreeMap;

use nalgebra::{Complex, DMatrix};
use serde::Serialize;

pub use identify::{Identification, IdentificationSpec, IdentificationSummary};
pub use target::Target;

use super::StudyError;
use crate::dsp::{fft_real, ifft_real, peak_abs, rms};
use crate::excitation::Excitation;
use crate::multibody::{MultibodyModel, Simulation};
use crate::rig::Rig;
use crate::scene::Scene;
use crate::series::Series;
use crate::vehicle::{Description, MAX_PLATES, PerPlate, Plates};

type C64 = Complex<f64>;

/// How to iterate.
#[derive(Debug, Clone, PartialEq)]
pub struct IterationSpec {
    /// Stop when every channel's r.m.s. error ratio is below this.
    pub tolerance: f64,
    /// At most this many iterations (runs with a drive).
    pub max_iterations: usize,
    /// The update's gain `alpha` (1: the full correction).
    pub gain: f64,
    /// Singular values of `H` below this share of the largest are dropped.
    pub rcond: f64,
    /// The record's last part, where the drive winds down: its error is neither judged
    /// nor corrected, s.
    pub lead_out_s: f64,
    /// The identification.
    pub identification: IdentificationSpec,
}

impl Default for IterationSpec {
    /// 5 % r.m.s., 8 iterations, full correction, `rcond` 0.01, a lead-out of 1 s.
    fn default() -> Self {
        IterationSpec {
            tolerance: 0.05,
            max_iterations: 8,
            gain: 1.0,
            rcond: 0.01,
            lead_out_s: 1.0,
            identification: IdentificationSpec::default(),
        }
    }
}

/// One channel's error after an iteration.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ChannelError {
    /// `rms(T - R) / rms(T)`.
    pub rms_error_ratio: f64,
    /// Largest `|T - R|`, in the channel's unit.
    pub peak_error: f64,
}

/// One iteration.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct IterationRecord {
    /// From 1.
    pub iteration: usize,
    /// Per target channel.
    pub channels: BTreeMap<String, ChannelError>,
}

impl IterationRecord {
    /// The worst channel's r.m.s. error ratio.
    pub fn worst(&self) -> f64 {
        self.channels
            .values()
            .map(|c| c.rms_error_ratio)
            .fold(0.0, f64::max)
    }
}

/// The report of an iteration.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct IterationReport {
    /// Every iteration's errors.
    pub iterations: Vec<IterationRecord>,
    /// Whether every channel came within the tolerance.
    pub converged: bool,
    /// Why it stopped.
    pub stop_reason: String,
    /// The identification.
    pub identification: IdentificationSummary,
    /// The drive's sample interval, s.
    pub drive_step_s: f64,
    /// The judged part of the record, s (all but the lead-out).
    pub judged_s: f64,
    /// The tolerance.
    pub tolerance: f64,
    /// The update's gain.
    pub gain: f64,
    /// The pseudo-inverse's cutoff.
    pub rcond: f64,
    /// What is legal but likely not meant (fewer target channels than plates).
    #[serde(skip)]
    pub warnings: Vec<String>,
}

/// An iteration's result: the report, the drive kept, and its run.
#[derive(Debug, Clone)]
pub struct IterationOutcome {
    /// The report.
    pub report: IterationReport,
    /// The drive (plate commands), m, every `report.drive_step_s`.
    pub drive: Vec<PerPlate<f64>>,
    /// The plates it drives (the rig's).
    pub plates: Plates,
    /// The 3D truck's series with that drive.
    pub series: Series,
    /// The target.
    pub target: Target,
    /// The identified response.
    pub identification: Identification,
}

/// Runs the 3D truck on the scene's rig with a drive and returns its series.
struct Runner<'a> {
    model: MultibodyModel,
    rig: Rig,
    scene: &'a Scene,
    step_s: f64,
}

impl Runner<'_> {
    fn limits_exceeded(&self, drive: &[PerPlate<f64>]) -> Vec<String> {
        let ex =
            Excitation::from_samples(&self.rig.plates, self.step_s, drive.to_vec(), "the drive");
        let duration = (drive.len() - 1) as f64 * self.step_s;
        crate::rig::check_command(
            &self.rig.plates,
            &self.rig.limits(),
            &ex,
            self.scene.time_step_s,
            duration,
        )
        .iter()
        .map(|e| e.describe())
        .collect()
    }

    fn run(&self, drive: &[PerPlate<f64>]) -> Result<Series, StudyError> {
        let ex =
            Excitation::from_samples(&self.rig.plates, self.step_s, drive.to_vec(), "the drive");
        let duration = (drive.len() - 1) as f64 * self.step_s;
        let every = (self.step_s / self.scene.time_step_s).round() as usize;
        let run = Simulation::on_rig(&self.model, &self.rig, self.scene.time_step_s)
            .map_err(|e| StudyError::Argument(e.to_string()))?
            .run(&ex, duration, every, 0)
            .map_err(|e| StudyError::Argument(e.to_string()))?;
        Ok(run.series)
    }
}

/// Fewer target channels than plates: the targets leave some drive free, and the
/// pseudo-inverse gives the smallest drive that reproduces them (legal, likely not meant).
fn underdetermined(channels: usize, plates: usize) -> Option<String> {
    (channels < plates).then(|| {
        format!(
            "{channels} target channel(s) for {plates} plates: the targets do not determine the drive, and the iteration finds the smallest one that reproduces them (a rig lab gives at least one channel per plate, e.g. each axle's heave and roll)"
        )
    })
}

fn channel<'s>(series: &'s Series, name: &str) -> Result<&'s [f64], StudyError> {
    series.get(name).ok_or_else(|| {
        let axles: Vec<&str> = series
            .channels
            .iter()
            .map(|c| c.name.as_str())
            .filter(|n| n.ends_with("_axle.acceleration_m_s2"))
            .collect();
        StudyError::Argument(format!(
            "the 3D truck has no channel '{name}' to reproduce (channels are named as in the run's CSV without 'multibody.'; this truck's axle channels: {})",
            axles.join(", ")
        ))
    })
}

/// The pseudo-inverse of `h` without the singular values below `rcond` times the largest.
fn pinv(h: &DMatrix<C64>, rcond: f64) -> DMatrix<C64> {
    let svd = h.clone().svd(true, true);
    let largest = svd.singular_values.iter().copied().fold(0.0, f64::max);
    svd.pseudo_inverse(rcond * largest)
        .unwrap_or_else(|_| DMatrix::zeros(h.ncols(), h.nrows()))
}
/// Checks an iteration against its target and scene: the spec's values, a band below the
/// target's Nyquist frequency, a target interval of whole physics steps.
fn check(scene: &Scene, target: &Target, spec: &IterationSpec) -> Result<(), StudyError> {
    if !(spec.tolerance > 0.0 && spec.max_iterations >= 1 && spec.gain > 0.0 && spec.gain <= 2.0) {
        return Err(StudyError::Argument(format!(
            "tolerance {} must be positive, at least one iteration ({}), gain {} in (0, 2]",
            spec.tolerance, spec.max_iterations, spec.gain
        )));
    }
    let step = target.step_s;
    let nyquist_hz = 0.5 / step;
    let (lo, hi) = spec.identification.band_hz;
    if hi > nyquist_hz {
        return Err(StudyError::Argument(format!(
            "--band-hz {lo}:{hi}: the band reaches above the target's Nyquist frequency of {nyquist_hz} Hz (samples every {step} s): lower its upper end to at most {nyquist_hz} Hz"
        )));
    }
    let every = step / scene.time_step_s;
    if (every - every.round()).abs() > 1e-6 || every < 0.5 {
        return Err(StudyError::Argument(format!(
            "the target's sample interval {step} s must be a whole number of the scene's physics steps of {} s",
            scene.time_step_s
        )));
    }
    Ok(())
}

/// The identification: four uncorrelated commands through the truck on the rig, the
/// response of the target channels to them (every channel checked to be the truck's on a
/// run of two samples first).
fn identify_truck(
    runner: &Runner,
    names: &[String],
    spec: &IdentificationSpec,
    step: f64,
) -> Result<Identification, StudyError> {
    let probe = runner.run(&[[0.0; MAX_PLATES]; 2])?;
    for n in names {
        channel(&probe, n)?;
    }
    let n_id = (spec.duration_s / step).round() as usize;
    let plates = runner.rig.plates.len();
    let commands = identify::commands(spec, step, n_id, plates);
    if let Some(e) = runner.limits_exceeded(&commands).first() {
        return Err(StudyError::Argument(format!(
            "the identification's commands exceed the rig's limits ({e}): lower their amplitude"
        )));
    }
    let series = runner.run(&commands)?;
    let responses: Vec<Vec<f64>> = names
        .iter()
        .map(|n| channel(&series, n).map(|v| v.to_vec()))
        .collect::<Result<_, _>>()?;
    identify::estimate(spec, step, &commands, plates, &responses)
}

/// How spectra become drives: the identified response's pseudo-inverse on every bin of
/// the target's padded spectrum in the band, the drive ramped in, the judged record and
/// the fade of its last ramp.
struct Shaping {
    n: usize,
    /// The plates driven.
    plates: usize,
    nfft: usize,
    ramp: usize,
    inverse: Vec<Option<DMatrix<C64>>>,
}

impl Shaping {
    fn new(id: &Identification, plates: usize, n: usize, step: f64, rcond: f64) -> Self {
        let nfft = (2 * n).next_power_of_two();
        let df = 1.0 / (nfft as f64 * step);
        Shaping {
            n,
            plates,
            nfft,
            // Ramped in over a tenth of a second (as a lab ramps its drives), so that the
            // plates start at rest at their design height, where the run starts.
            ramp: ((0.1 / step).round() as usize).clamp(1, (n / 4).max(1)),
            inverse: (0..=nfft / 2)
                .map(|k| id.at(k as f64 * df).map(|h| pinv(&h, rcond)))
                .collect(),
        }
    }

    /// H+ applied to the channels' spectra: the plates' spectra.
    fn apply(&self, channels: &[Vec<C64>]) -> Vec<Vec<C64>> {
        let nfft = self.nfft;
        let mut d = vec![vec![C64::new(0.0, 0.0); nfft]; self.plates];
        for (k, inv) in self.inverse.iter().enumerate() {
            let Some(inv) = inv else { continue };
            for (p, dp) in d.iter_mut().enumerate() {
                let v: C64 = (0..channels.len())
                    .map(|c| inv[(p, c)] * channels[c][k])
                    .sum();
                dp[k] = v;
                if k > 0 && k < nfft / 2 {
                    dp[nfft - k] = v.conj();
                }
            }
        }
        d
    }

    /// The drive of the plates' spectra, ramped in.
    fn to_drive(&self, d: &[Vec<C64>]) -> Vec<PerPlate<f64>> {
        let cols: Vec<Vec<f64>> = d.iter().map(|s| ifft_real(s)).collect();
        (0..self.n)
            .map(|i| {
                let w = if i < self.ramp {
                    0.5 * (1.0 - (std::f64::consts::PI * i as f64 / self.ramp as f64).cos())
                } else {
                    1.0
                };
                std::array::from_fn(|p| cols.get(p).map_or(0.0, |c| w * c[i]))
            })
            .collect()
    }

    /// A channel faded out over the record's last ramp.
    fn fade(&self, x: &[f64]) -> Vec<f64> {
        let (n, ramp) = (self.n, self.ramp);
        x.iter()
            .enumerate()
            .map(|(i, v)| {
                let left = n - 1 - i;
                if left < ramp {
                    v * 0.5 * (1.0 - (std::f64::consts::PI * left as f64 / ramp as f64).cos())
                } else {
                    *v
                }
            })
            .collect()
    }

    fn spectra(&self, x: &[Vec<f64>]) -> Vec<Vec<C64>> {
        x.iter()
            .map(|c| fft_real(&self.fade(c), self.nfft))
            .collect()
    }
}

/// Each channel's error of a run against its target over the judged record, and the
/// whole error (the corrections are made from it).
fn judge(
    k: usize,
    names: &[String],
    targets: &[Vec<f64>],
    series: &Series,
    judged: usize,
) -> Result<(IterationRecord, Vec<Vec<f64>>), StudyError> {
    let mut errors = Vec::with_capacity(names.len());
    let mut record = IterationRecord {
        iteration: k,
        channels: BTreeMap::new(),
    };
    for (c, name) in names.iter().enumerate() {
        let r = channel(series, name)?;
        let e: Vec<f64> = targets[c].iter().zip(r).map(|(t, r)| t - r).collect();
        let (scale, judged_error) = (rms(&targets[c][..judged]), &e[..judged]);
        record.channels.insert(
            name.clone(),
            ChannelError {
                rms_error_ratio: if scale > 0.0 {
                    rms(judged_error) / scale
                } else {
                    rms(judged_error)
                },
                peak_error: peak_abs(judged_error),
            },
        );
        errors.push(e);
    }
    Ok((record, errors))
}

/// Why an iteration stops after one with `worst` error (`previous` the one before, and
/// `rising` how often in a row it grew): converged, growing, or out of iterations.
fn stop_after(spec: &IterationSpec, k: usize, worst: f64, rising: usize) -> Option<(bool, String)> {
    if worst < spec.tolerance {
        return Some((
            true,
            format!(
                "every channel within {:.1} % r.m.s. after {k} iteration(s)",
                100.0 * spec.tolerance
            ),
        ));
    }
    if rising >= 2 {
        return Some((
            false,
            format!(
                "the worst error grew two iterations in a row (to {:.1} %): the target is out of the rig's reach, or the truck too nonlinear for this identification",
                100.0 * worst
            ),
        ));
    }
    if k >= spec.max_iterations {
        return Some((
            false,
            format!(
                "not converged after {k} iterations: the worst channel is at {:.1} % r.m.s. (tolerance {:.1} %)",
                100.0 * worst,
                100.0 * spec.tolerance
            ),
        ));
    }
    None
}

/// Iterates the drive of `scene`'s rig (its truck, rig, effects and time step; its
/// excitation is replaced by the drive) until the 3D truck reproduces `target`.
pub fn iterate(
    scene: &Scene,
    description: &Description,
    target: &Target,
    spec: &IterationSpec,
) -> Result<IterationOutcome, StudyError> {
    check(scene, target, spec)?;
    let step = target.step_s;
    let truck = scene
        .truck(description)
        .map_err(crate::run::RunError::from)?;
    let rig = scene
        .rig(&truck, description)
        .map_err(crate::run::RunError::from)?;
    let model = MultibodyModel::from_truck(&truck, scene.effects)
        .map_err(|e| StudyError::Argument(e.to_string()))?;
    let runner = Runner {
        model,
        rig,
        scene,
        step_s: step,
    };
    let names: Vec<String> = target.channels.iter().map(|c| c.0.clone()).collect();
    let id = identify_truck(&runner, &names, &spec.identification, step)?;
    let n = target.len();
    let shaping = Shaping::new(&id, runner.rig.plates.len(), n, step, spec.rcond);
    // The judged record: all but the lead-out, where the drive anticipates the record's
    // end (the padding's silence). The lead-out's error still feeds the corrections, so
    // that what they anticipate falls there; it is faded out over the record's last ramp.
    let judged = n - ((spec.lead_out_s / step).round() as usize).min(n / 2);
    let targets: Vec<Vec<f64>> = target.channels.iter().map(|c| c.1.clone()).collect();
    let mut d_spectrum = shaping.apply(&shaping.spectra(&targets));
    let mut iterations: Vec<IterationRecord> = Vec::new();
    let mut kept: Option<(Vec<PerPlate<f64>>, Series)> = None;
    let mut rising = 0;
    let (converged, stop_reason) = loop {
        let k = iterations.len() + 1;
        let drive = shaping.to_drive(&d_spectrum);
        let exceeded = runner.limits_exceeded(&drive);
        if !exceeded.is_empty() {
            break (
                false,
                format!(
                    "iteration {k}'s drive would exceed the rig's limits ({}); {}",
                    exceeded.join("; "),
                    if kept.is_some() {
                        "the last drive within them is kept"
                    } else {
                        "no drive within them was found: the target is beyond the rig"
                    }
                ),
            );
        }
        let series = match runner.run(&drive) {
            Ok(s) => s,
            Err(e) => break (false, format!("iteration {k}'s run failed: {e}")),
        };
        let (record, errors) = judge(k, &names, &targets, &series, judged)?;
        let worst = record.worst();
        let previous = iterations.last().map(IterationRecord::worst);
        iterations.push(record);
        kept = Some((drive, series));
        if previous.is_some_and(|p| worst >= p) {
            rising += 1;
        } else {
            rising = 0;
        }
        if let Some(stop) = stop_after(spec, k, worst, rising) {
            break stop;
        }
        let correction = shaping.apply(&shaping.spectra(&errors));
        for (dp, cp) in d_spectrum.iter_mut().zip(&correction) {
            for (d, c) in dp.iter_mut().zip(cp) {
                *d += c * spec.gain;
            }
        }
    };
    let Some((drive, series)) = kept else {
        return Err(StudyError::Argument(format!(
            "no drive could be run: {stop_reason}"
        )));
    };
    Ok(IterationOutcome {
        report: IterationReport {
            iterations,
            converged,
            stop_reason,
            identification: id.summary(&spec.identification, &names),
            drive_step_s: step,
            judged_s: judged as f64 * step,
            tolerance: spec.tolerance,
            gain: spec.gain,
            rcond: spec.rcond,
            warnings: underdetermined(target.channels.len(), runner.rig.plates.len())
                .into_iter()
                .collect(),
        },
        drive,
        plates: runner.rig.plates.clone(),
        series,
        target: target.clone(),
        identification: id,
    })
}
