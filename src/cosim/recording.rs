//! The rerun recording of a co-simulation (`recording_path`): the 3D truck's channels at
//! every physics step and its poses at the animation rate, taken as the master steps it,
//! written on termination as `run --rrd` writes a run's (the truck animated on the rig,
//! the series, the ISO 2631-1 summary).

use std::path::{Path, PathBuf};

use super::CoSimError;
use super::config::CoSimConfig;
use crate::multibody::{Frame, Recorder, Simulation};
use crate::output::OutputSet;
use crate::recording::{RecordingOptions, recording_id_for};
use crate::rig::Rig;
use crate::run::ModelRun;
use crate::scene::{ModelKind, Outputs, Scene};
use crate::vehicle::{Description, Truck};

/// A recording being taken.
#[derive(Debug, Clone)]
pub struct Take {
    /// Where it goes.
    pub path: PathBuf,
    /// Every physics step's channels.
    pub recorder: Recorder,
    /// The poses at the animation rate.
    pub frames: Vec<Frame>,
    /// Physics steps between two frames.
    pub animation_every: u64,
}

impl Take {
    /// A recording of `sim` to `path`.
    pub fn new(path: PathBuf, sim: &Simulation) -> Self {
        let dt = sim.time_step_s();
        Take {
            path,
            recorder: Recorder::new(sim.channels(), 1024),
            frames: Vec::new(),
            animation_every: (1.0 / (crate::kinds::DEFAULT_ANIMATION_RATE_HZ * dt))
                .round()
                .max(1.0) as u64,
        }
    }

    /// Back to `samples` samples and the frames before `time_s` (a rollback).
    pub fn truncate(&mut self, samples: usize, time_s: f64) {
        self.recorder.truncate(samples);
        self.frames.retain(|f| f.time_s < time_s - 1e-12);
    }
}

/// What the recording needs besides the take: the truck, its rig and what it was built
/// from.
pub struct Context<'a> {
    /// The FMU's configuration.
    pub config: &'a CoSimConfig,
    /// Its description.
    pub description: &'a Description,
    /// The truck as run.
    pub truck: &'a Truck,
    /// Its rig.
    pub rig: &'a Rig,
    /// The token of the FMU (the recording's id is made from it).
    pub token: &'a str,
}

/// Writes the recording of `take` (the simulation as it ended) beside its path and moves
/// it there; an output that is an input or not a regular file is refused.
pub fn write(take: Take, sim: &Simulation, cx: &Context) -> Result<(), CoSimError> {
    let dt = sim.time_step_s();
    let samples = take.recorder.len();
    let run = sim.finish(take.recorder, take.frames, dt);
    let name = take
        .path
        .file_stem()
        .map_or("fmu".into(), |s| s.to_string_lossy().into_owned());
    let scene = Scene {
        // What the summary is headed with: the FMU's configuration, by the recording's
        // name (the resources are a master's temporary folder).
        path: PathBuf::from(format!("{name} (truckride FMU)")),
        description: "co-simulation of truckride's FMU".into(),
        truck_file: cx.truck.truck_file.clone(),
        variant: cx.truck.variant.clone(),
        duration_s: samples.saturating_sub(1) as f64 * dt,
        time_step_s: dt,
        output_rate_hz: 1.0 / dt,
        models: vec![ModelKind::Multibody],
        excitation: Vec::new(),
        variant_from_cli: (false, false),
        outputs: Outputs::default(),
        effects: sim.effects(),
        tyre_envelope: Default::default(),
        rig: cx.config.rig_spec(),
    };
    let plates = run.rig.achieved.clone();
    let model = ModelRun {
        kind: ModelKind::Multibody,
        series: run.series,
        lift_off: Some(run.lift_off),
        frames: run.frames,
        rig: Some(run.rig),
        driven_by_achieved: false,
    };
    let out = crate::run::output_of_models(
        scene,
        cx.truck.clone(),
        cx.rig.clone(),
        plates,
        vec![model],
        cx.truck.warnings.clone(),
        "given by the master",
    )
    .map_err(|e| recording_error(&take.path, &e))?;
    let options = RecordingOptions {
        path: take.path.clone(),
        animation_rate_hz: crate::kinds::DEFAULT_ANIMATION_RATE_HZ,
        recording_id: recording_id_for(&[cx.token.as_bytes(), name.as_bytes()]),
        name,
    };
    let recording = crate::recording::record(&out, &out.summary(), &options)
        .map_err(|e| recording_error(&take.path, &e))?;
    let mut set = OutputSet::new();
    set.inputs(
        cx.description
            .files()
            .iter()
            .map(|(p, what)| (p.as_path(), what.to_string())),
    );
    let staged = set
        .declare(&take.path, "recording_path")
        .and_then(|()| set.stage(&take.path, &recording.bytes))
        .and_then(|()| set.commit().map(|_| ()));
    staged.map_err(|e| recording_error(&take.path, &e))
}

fn recording_error(path: &Path, e: &dyn std::fmt::Display) -> CoSimError {
    CoSimError::Recording(format!("recording_path = {}: {e}", path.display()))
}
