//! Rerun recordings (`.rrd`) of a run: the truck animated on the rig, both models' time
//! series side by side, the summary, and a blueprint that lays them out, so that opening
//! the file (`rerun FILE.rrd`) shows the comparison without any manual layout.
//!
//! Everything is on one `sim_time` timeline; series and poses are sent as columns
//! (`send_columns`), geometry once as static data. The recording is built in memory (each
//! message encoded as rerun hands it over, beside the simulation: `sink`) and handed back
//! as bytes, so that the caller writes it with the run's other outputs
//! (`crate::output::OutputSet`): a run that fails, or is interrupted, leaves no recording.
//!
//! Two runs of the same inputs record the same data. What differs between their `.rrd`
//! files is rerun's bookkeeping: the chunk and row ids (time-based unique ids) and the
//! compression of the chunks. The recording id is [`RecordingOptions::recording_id`]
//! (by default derived from the run's inputs), and no wall-clock `log_time` is logged.

mod animation;
mod geometry;
mod layout;
mod plots;
mod session;
mod sink;

use std::path::{Path, PathBuf};

use rerun::blueprint::{
    Blueprint, BlueprintActivation, Horizontal, Spatial3DView, Tabs, TextDocumentView, TimePanel,
    TimeSeriesView, Vertical,
};
use rerun::{RecordingStream, RecordingStreamBuilder, TimeColumn};

use crate::comfort::{self, Weighting};
use crate::kinds::ModelKind;
use crate::multibody::{BodyPose, Frame};
use crate::report::RunSummary;
use crate::run::RunOutput;
use crate::series::{Series, names};
use crate::vehicle::{BodyRole, ElementRole, Shape, Truck};

pub use animation::linear_frames;
pub use session::{Session, record};

use animation::log_frames;
use geometry::log_geometry;
use layout::{blueprint, summary_markdown};
use plots::{log_limits, log_series};

/// The timeline every row is logged on, s.
pub const TIMELINE: &str = "sim_time";

/// Default rate of the animation of the bodies, Hz.
pub const DEFAULT_ANIMATION_RATE_HZ: f64 = crate::kinds::DEFAULT_ANIMATION_RATE_HZ;

/// The viewer that matches the pinned SDK (the Python package that carries it).
pub const VIEWER_PACKAGE: &str = "rerun-sdk==0.36.3";

/// Where and how to record.
#[derive(Debug, Clone, PartialEq)]
pub struct RecordingOptions {
    /// The `.rrd` file it is meant for (named in messages).
    pub path: PathBuf,
    /// Rate of the body poses, Hz (independent of the physics step).
    pub animation_rate_hz: f64,
    /// Rerun's recording id: the viewer merges recordings that share one. Derive it from
    /// the run's inputs ([`recording_id_for`]) so that identical runs record identically.
    pub recording_id: String,
    /// The recording's name, by which the viewer lists it (the scene's).
    pub name: String,
}

/// A recording id from a description of the run's inputs (their contents and the
/// options): `truckride-` and 16 hex digits of a stable 64-bit FNV-1a hash.
pub fn recording_id_for(inputs: &[&[u8]]) -> String {
    let mut h = crate::fingerprint::Fnv1a::default();
    for part in inputs {
        h.write(part);
        h.write(&[0xff]);
    }
    format!("truckride-{}", h.hex())
}

/// The recording id of a run by default: from its scene's and its truck's files, its
/// variant and its models, so that identical runs record identically.
pub fn default_recording_id(
    scene: &crate::scene::Scene,
    description: &crate::vehicle::Description,
    models: &[ModelKind],
) -> String {
    let mut parts: Vec<Vec<u8>> = Vec::new();
    // Regular files only, bounded: a replay that is a FIFO or a device is refused by the
    // run itself, and must not block or exhaust memory here first.
    let read = |p: &std::path::Path| {
        crate::source::read_bytes(p, crate::source::MAX_BINARY_BYTES).unwrap_or_default()
    };
    for (p, _) in scene.files() {
        parts.push(read(&p));
    }
    for (p, _) in description.files() {
        parts.push(read(p));
    }
    parts.push(format!("{:?} {:?}", scene.variant, models).into_bytes());
    let refs: Vec<&[u8]> = parts.iter().map(|v| v.as_slice()).collect();
    recording_id_for(&refs)
}

/// A finished recording, not yet written.
#[derive(Debug, Clone, PartialEq)]
pub struct Recording {
    /// The `.rrd` bytes.
    pub bytes: Vec<u8>,
    /// Animation frames logged.
    pub frames: usize,
}

/// Errors of a recording.
#[derive(Debug, thiserror::Error)]
pub enum RecordingError {
    /// Rerun refused a message.
    #[error("rerun recording {}: {message}", path.display())]
    Rerun {
        /// The file.
        path: PathBuf,
        /// Rerun's message.
        message: String,
    },
    /// The file cannot be written.
    #[error(transparent)]
    Output(#[from] crate::output::OutputError),
}

/// The force elements are drawn on every this many animation frames.
pub(crate) const LINE_FRAME_STRIDE: usize = 4;

pub(crate) const LINEAR_RGBA: [u8; 4] = [31, 119, 180, 255];

pub(crate) const MULTIBODY_RGBA: [u8; 4] = [255, 127, 14, 255];

pub(crate) const LINEARISED_RGBA: [u8; 4] = [44, 160, 44, 255];

pub(crate) const LIMIT_RGBA: [u8; 4] = [200, 40, 40, 255];

pub(crate) fn model_rgba(kind: ModelKind) -> [u8; 4] {
    match kind {
        ModelKind::Linear => LINEAR_RGBA,
        ModelKind::Linearised => LINEARISED_RGBA,
        ModelKind::Multibody => MULTIBODY_RGBA,
    }
}

pub(crate) fn rgba8(c: [f32; 4]) -> rerun::Color {
    let b = |v: f32| (v.clamp(0.0, 1.0) * 255.0).round() as u8;
    rerun::Color::from_unmultiplied_rgba(b(c[0]), b(c[1]), b(c[2]), b(c[3]))
}

/// Entity path of a body's frame in the 3D view.
pub fn body_entity(body: &str) -> String {
    format!("world/truck/{body}")
}

/// Entity paths of the time series of a model, by plot.
pub fn series_entity(plot: &str, model: ModelKind) -> String {
    format!("plots/{plot}/{}", model.as_str())
}

pub(crate) type LogResult<T> = Result<T, Box<dyn std::error::Error>>;

pub(crate) fn time_column(times: impl IntoIterator<Item = f64>) -> TimeColumn {
    TimeColumn::new_duration_secs(TIMELINE, times)
}
