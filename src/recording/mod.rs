//! Rerun recordings (`.rrd`) of a run: the truck animated on the rig, both models' time
//! series side by side, the summary, and a blueprint that lays them out, so that opening
//! the file (`rerun FILE.rrd`) shows the comparison without any manual layout.
//!
//! Everything is on one `sim_time` timeline; series and poses are sent as columns
//! (`send_columns`), geometry once as static data. The recording is built in memory and
//! handed back as bytes, so that the caller writes it with the run's other outputs
//! (`crate::output::OutputSet`): a run that fails, or is interrupted, leaves no recording.
//!
//! Two runs of the same inputs record the same data. What differs between their `.rrd`
//! files is rerun's bookkeeping: the chunk and row ids (time-based unique ids) and the
//! compression of the chunks. The recording id is [`RecordingOptions::recording_id`]
//! (by default derived from the run's inputs), and no wall-clock `log_time` is logged.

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
use crate::vehicle::{BodyRole, ElementRole, Plate, Shape, Truck};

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
}

/// A recording id from a description of the run's inputs (their contents and the
/// options): `truckride-` and 16 hex digits of a stable 64-bit FNV-1a hash.
pub fn recording_id_for(inputs: &[&[u8]]) -> String {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for part in inputs {
        for b in part.iter().chain(&[0xff]) {
            h ^= u64::from(*b);
            h = h.wrapping_mul(0x0000_0100_0000_01b3);
        }
    }
    format!("truckride-{h:016x}")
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
const LINE_FRAME_STRIDE: usize = 4;

const LINEAR_RGBA: [u8; 4] = [31, 119, 180, 255];
const MULTIBODY_RGBA: [u8; 4] = [255, 127, 14, 255];
const LINEARISED_RGBA: [u8; 4] = [44, 160, 44, 255];
const LIMIT_RGBA: [u8; 4] = [200, 40, 40, 255];

fn model_rgba(kind: ModelKind) -> [u8; 4] {
    match kind {
        ModelKind::Linear => LINEAR_RGBA,
        ModelKind::Linearised => LINEARISED_RGBA,
        ModelKind::Multibody => MULTIBODY_RGBA,
    }
}

fn rgba8(c: [f32; 4]) -> rerun::Color {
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

/// The body poses of the half truck at the animation rate, from its series: each body
/// rises by its bounce and turns by its pitch (the axles and seats only rise).
pub fn linear_frames(truck: &Truck, series: &Series, every: usize) -> Vec<Frame> {
    let get = |n: &str| series.get(n);
    let body_dofs = |b: &crate::vehicle::Body| -> (Option<&[f64]>, Option<&[f64]>) {
        match b.role {
            BodyRole::Chassis => (get(names::CHASSIS_DISPLACEMENT), get(names::CHASSIS_PITCH)),
            BodyRole::Cabin => (get(names::CABIN_DISPLACEMENT), get(names::CABIN_PITCH)),
            BodyRole::FrontAxle => (get(names::FRONT_AXLE_DISPLACEMENT), None),
            BodyRole::RearAxle => (get(names::REAR_AXLE_DISPLACEMENT), None),
            BodyRole::DriverSeat | BodyRole::CodriverSeat => (get(names::SEAT_DISPLACEMENT), None),
            BodyRole::Plate(p) => (get(&names::plate(p.as_str())), None),
            BodyRole::Ground | BodyRole::Other => (None, None),
        }
    };
    // Pitch turns a body about its own CG; the seats ride on the cabin's pitch.
    let cabin_pitch = get(names::CABIN_PITCH);
    (0..series.time_s.len())
        .step_by(every.max(1))
        .map(|i| Frame {
            time_s: series.time_s[i],
            poses: truck
                .bodies
                .iter()
                .map(|b| {
                    let (z, pitch) = body_dofs(b);
                    let pitch = pitch
                        .or(
                            matches!(b.role, BodyRole::DriverSeat | BodyRole::CodriverSeat)
                                .then_some(cabin_pitch)
                                .flatten(),
                        )
                        .map_or(0.0, |p| p[i]);
                    // The thesis' pitch lifts the front: a negative rotation about y.
                    let q = nalgebra::UnitQuaternion::from_euler_angles(0.0, -pitch, 0.0);
                    let o = b.vehicle_from_link.translation.vector;
                    let about = if matches!(b.role, BodyRole::DriverSeat | BodyRole::CodriverSeat) {
                        truck.body_with_role(BodyRole::Cabin).cg_m.coords
                    } else {
                        b.cg_m.coords
                    };
                    let t = about
                        + q * (o - about)
                        + nalgebra::Vector3::new(0.0, 0.0, z.map_or(0.0, |z| z[i]));
                    BodyPose {
                        translation_m: [t.x, t.y, t.z],
                        rotation_xyzw: [q.i, q.j, q.k, q.w],
                    }
                })
                .collect(),
        })
        .collect()
}

/// A recording being written while a run goes on: the geometry when the truck is known,
/// each model's series as soon as that model has run (so that rerun compresses them
/// while the next model simulates), the animation, summary and layout at the end. The
/// file is written beside its final name and renamed by [`Session::finish`]; a session
/// dropped before that leaves nothing behind.
pub struct Session {
    rec: Option<RecordingStream>,
    storage: rerun::sink::MemorySinkStorage,
    path: PathBuf,
    animation_rate_hz: f64,
    frames: usize,
    models: Vec<ModelKind>,
}

impl std::fmt::Debug for Session {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Session")
            .field("path", &self.path)
            .field("models", &self.models)
            .finish()
    }
}

impl Session {
    fn error(&self, e: &dyn std::fmt::Display) -> RecordingError {
        RecordingError::Rerun {
            path: self.path.clone(),
            message: e.to_string(),
        }
    }

    /// Opens the recording and logs the truck's geometry.
    pub fn start(options: &RecordingOptions, truck: &Truck) -> Result<Self, RecordingError> {
        let path = options.path.clone();
        let error = |e: &dyn std::fmt::Display| RecordingError::Rerun {
            path: path.clone(),
            message: e.to_string(),
        };
        let (rec, storage) = RecordingStreamBuilder::new("truckride")
            .recording_id(options.recording_id.clone())
            .memory()
            .map_err(|e| error(&e))?;
        rec.set_log_time_enabled(false);
        let mut session = Session {
            rec: None,
            storage,
            path,
            animation_rate_hz: options.animation_rate_hz,
            frames: 0,
            models: Vec::new(),
        };
        let logged = rec
            .log_static("world", &rerun::ViewCoordinates::RIGHT_HAND_Z_UP())
            .map_err(Into::into)
            .and_then(|()| log_geometry(&rec, truck));
        session.rec = Some(rec);
        logged.map_err(|e| session.error(&e))?;
        Ok(session)
    }

    fn rec(&self) -> &RecordingStream {
        self.rec.as_ref().expect("an open session")
    }

    fn every(&self, series: &Series) -> usize {
        ((1.0 / self.animation_rate_hz) / series.step_s())
            .round()
            .max(1.0) as usize
    }

    /// Logs one model's series (and, for the multibody model, the animation).
    pub fn log_model(
        &mut self,
        truck: &Truck,
        run: &crate::run::ModelRun,
    ) -> Result<(), RecordingError> {
        let every = self.every(&run.series);
        let first = self.models.is_empty();
        // The plates are the same for every model: the first one logs them, with the
        // travel limits.
        let logged = log_series(self.rec(), truck, run.kind, &run.series, every, first)
            .and_then(|()| {
                if first {
                    log_limits(self.rec(), truck, Some(&run.series))
                } else {
                    Ok(())
                }
            })
            .and_then(|()| {
                if run.kind == ModelKind::Multibody && !run.frames.is_empty() {
                    log_frames(self.rec(), truck, &run.frames)
                } else {
                    Ok(())
                }
            });
        logged.map_err(|e| self.error(&e))?;
        if run.kind == ModelKind::Multibody && !run.frames.is_empty() {
            self.frames = run.frames.len();
        }
        self.models.push(run.kind);
        Ok(())
    }

    /// Logs what needs the whole run (the half truck's animation when the 3D truck did not
    /// run, the summary, the layout), then completes the recording.
    pub fn finish(
        mut self,
        out: &RunOutput,
        summary: &RunSummary,
    ) -> Result<Recording, RecordingError> {
        let mut frames = self.frames;
        let logged = (|| -> LogResult<()> {
            if frames == 0
                && let Some(m) = out.models.first()
            {
                let f = linear_frames(&out.truck, &m.series, self.every(&m.series));
                log_frames(self.rec(), &out.truck, &f)?;
                frames = f.len();
            }
            self.rec().log_static(
                "summary",
                &rerun::TextDocument::from_markdown(summary_markdown(summary)),
            )?;
            blueprint(out).send(self.rec(), BlueprintActivation::default())?;
            Ok(())
        })();
        logged.map_err(|e| self.error(&e))?;
        let rec = self.rec.take().expect("an open session");
        rec.flush_blocking().map_err(|e| self.error(&e))?;
        let bytes = self.storage.drain_as_bytes().map_err(|e| self.error(&e))?;
        drop(rec);
        Ok(Recording { bytes, frames })
    }
}

/// The recording of a finished run, in one go.
pub fn record(
    out: &RunOutput,
    summary: &RunSummary,
    options: &RecordingOptions,
) -> Result<Recording, RecordingError> {
    let mut session = Session::start(options, &out.truck)?;
    for m in &out.models {
        session.log_model(&out.truck, m)?;
    }
    session.finish(out, summary)
}

type LogResult<T> = Result<T, Box<dyn std::error::Error>>;

fn log_geometry(rec: &RecordingStream, truck: &Truck) -> LogResult<()> {
    let urdf_dir = truck.urdf_file.parent().unwrap_or(Path::new("."));
    for b in &truck.bodies {
        for v in &b.visuals {
            let path = format!("{}/{}", body_entity(&b.name), v.name);
            let c = v.link_from_visual.translation.vector.map(|x| x as f32);
            let q = v.link_from_visual.rotation;
            let center = [c.x, c.y, c.z];
            let quat =
                rerun::Quaternion::from_xyzw([q.i as f32, q.j as f32, q.k as f32, q.w as f32]);
            let color = rgba8(v.rgba);
            match &v.shape {
                Shape::Box { size_m } => rec.log_static(
                    path,
                    &rerun::Boxes3D::from_half_sizes([[
                        size_m.x as f32 / 2.0,
                        size_m.y as f32 / 2.0,
                        size_m.z as f32 / 2.0,
                    ]])
                    .with_centers([center])
                    .with_quaternions([quat])
                    .with_colors([color])
                    .with_fill_mode(rerun::FillMode::Solid),
                )?,
                Shape::Cylinder { radius_m, length_m } => rec.log_static(
                    path,
                    &rerun::Cylinders3D::from_lengths_and_radii(
                        [*length_m as f32],
                        [*radius_m as f32],
                    )
                    .with_centers([center])
                    .with_quaternions([quat])
                    .with_colors([color])
                    .with_fill_mode(rerun::FillMode::Solid),
                )?,
                Shape::Capsule { radius_m, length_m } => rec.log_static(
                    path,
                    &rerun::Capsules3D::from_lengths_and_radii(
                        [*length_m as f32],
                        [*radius_m as f32],
                    )
                    .with_translations([center])
                    .with_quaternions([quat])
                    .with_colors([color]),
                )?,
                Shape::Sphere { radius_m } => rec.log_static(
                    path,
                    &rerun::Ellipsoids3D::from_radii([*radius_m as f32])
                        .with_centers([center])
                        .with_colors([color])
                        .with_fill_mode(rerun::FillMode::Solid),
                )?,
                Shape::Mesh { filename, scale } => {
                    let file = urdf_dir.join(filename.trim_start_matches("file://"));
                    rec.log_static(
                        format!("{path}/frame"),
                        &rerun::Transform3D::from_translation_rotation_scale(
                            center,
                            quat,
                            [scale.x as f32, scale.y as f32, scale.z as f32],
                        ),
                    )?;
                    rec.log_static(
                        format!("{path}/frame"),
                        &rerun::Asset3D::from_file_path(&file)?,
                    )?;
                }
            }
        }
    }
    Ok(())
}

fn time_column(times: impl IntoIterator<Item = f64>) -> TimeColumn {
    TimeColumn::new_duration_secs(TIMELINE, times)
}

fn log_frames(rec: &RecordingStream, truck: &Truck, frames: &[Frame]) -> LogResult<()> {
    if frames.is_empty() {
        return Ok(());
    }
    for (k, b) in truck.bodies.iter().enumerate() {
        if b.visuals.is_empty() {
            continue;
        }
        let translations = frames
            .iter()
            .map(|f| f.poses[k].translation_m.map(|v| v as f32));
        let rotations = frames.iter().map(|f| {
            let r = f.poses[k].rotation_xyzw;
            rerun::Quaternion::from_xyzw([r[0] as f32, r[1] as f32, r[2] as f32, r[3] as f32])
        });
        rec.send_columns(
            body_entity(&b.name),
            [time_column(frames.iter().map(|f| f.time_s))],
            rerun::Transform3D::default()
                .with_many_translation(translations)
                .with_many_quaternion(rotations)
                .columns_of_unit_batches()?,
        )?;
    }
    // The force elements as lines between their attachment points.
    let body_index = |name: &str| truck.bodies.iter().position(|b| b.name == name);
    let attach =
        |pose: &BodyPose, b: &crate::vehicle::Body, p: &nalgebra::Point3<f64>| -> [f32; 3] {
            let local = b.vehicle_from_link.inverse_transform_point(p);
            let [x, y, z, w] = pose.rotation_xyzw;
            let q =
                nalgebra::UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(w, x, y, z));
            let t = nalgebra::Vector3::from(pose.translation_m);
            let v = q * local.coords + t;
            [v.x as f32, v.y as f32, v.z as f32]
        };
    let elements: Vec<_> = truck
        .elements
        .iter()
        .filter(|e| e.role != ElementRole::Locator && e.role != ElementRole::AntiRollBar)
        .filter_map(|e| Some((e, body_index(&e.parent)?, body_index(&e.child)?)))
        .collect();
    // The lines need not move as smoothly as the bodies: a quarter of the frames.
    let line_frames: Vec<&Frame> = frames.iter().step_by(LINE_FRAME_STRIDE).collect();
    let mut strips: Vec<Vec<[f32; 3]>> = Vec::with_capacity(line_frames.len() * elements.len());
    for f in &line_frames {
        for (e, ip, ic) in &elements {
            strips.push(vec![
                attach(&f.poses[*ip], &truck.bodies[*ip], &e.parent_point_m),
                attach(&f.poses[*ic], &truck.bodies[*ic], &e.child_point_m),
            ]);
        }
    }
    let colors = elements.iter().map(|(e, _, _)| match e.role {
        ElementRole::Tyre => rerun::Color::from_rgb(60, 60, 60),
        ElementRole::LeafSpring => rerun::Color::from_rgb(120, 200, 80),
        ElementRole::CabinMount => rerun::Color::from_rgb(240, 200, 40),
        ElementRole::SeatSuspension => rerun::Color::from_rgb(200, 80, 200),
        _ => rerun::Color::from_rgb(200, 200, 200),
    });
    rec.log_static(
        "world/elements",
        &rerun::LineStrips3D::update_fields()
            .with_colors(colors)
            .with_radii([0.015f32]),
    )?;
    rec.send_columns(
        "world/elements",
        [time_column(line_frames.iter().map(|f| f.time_s))],
        rerun::LineStrips3D::new(strips)
            .columns(std::iter::repeat_n(elements.len(), line_frames.len()))?,
    )?;
    Ok(())
}

/// Sends one or more scalar series that share their times (one line each), with their
/// names and colour, every `every`-th sample.
fn scalar_series(
    rec: &RecordingStream,
    path: &str,
    lines: &[(&str, &[f64])],
    rgba: [u8; 4],
    time_s: &[f64],
    every: usize,
) -> LogResult<()> {
    if lines.is_empty() {
        return Ok(());
    }
    let color = rerun::Color::from_unmultiplied_rgba(rgba[0], rgba[1], rgba[2], rgba[3]);
    rec.log_static(
        path,
        &rerun::SeriesLines::new()
            .with_names(lines.iter().map(|l| l.0.to_string()))
            .with_colors(std::iter::repeat_n(color, lines.len())),
    )?;
    let rows: Vec<usize> = (0..time_s.len()).step_by(every.max(1)).collect();
    let values = rows.iter().flat_map(|&i| lines.iter().map(move |l| l.1[i]));
    rec.send_columns(
        path,
        [time_column(rows.iter().map(|&i| time_s[i]))],
        rerun::Scalars::new(values).columns(std::iter::repeat_n(lines.len(), rows.len()))?,
    )?;
    Ok(())
}

fn as_lines<'a>(v: &'a [(String, &'a [f64])]) -> Vec<(&'a str, &'a [f64])> {
    v.iter().map(|(n, d)| (n.as_str(), *d)).collect()
}

/// Logs a model's series: accelerations at the full output rate, the rest (travel,
/// loads, angles, plates) at `every`-th sample.
fn log_series(
    rec: &RecordingStream,
    truck: &Truck,
    kind: ModelKind,
    s: &Series,
    every: usize,
    with_plates: bool,
) -> LogResult<()> {
    let m = kind.as_str();
    let rgba = model_rgba(kind);
    let t = &s.time_s;
    for (plot, channel, stride) in [
        ("seat_acceleration", names::SEAT_ACCELERATION, 1),
        ("cabin_acceleration", names::CABIN_ACCELERATION, every),
        ("cabin_angles/pitch", names::CABIN_PITCH, every),
        ("cabin_angles/roll", "cabin_roll.angle_rad", every),
    ] {
        if let Some(v) = s.get(channel) {
            scalar_series(rec, &series_entity(plot, kind), &[(m, v)], rgba, t, stride)?;
        }
    }
    if let Some(a) = s.get(names::SEAT_ACCELERATION)
        && let Ok(running) = comfort::running_rms(a, Weighting::Wk, 1.0 / s.step_s())
    {
        scalar_series(
            rec,
            &series_entity("seat_running_a_w", kind),
            &[(m, &running)],
            rgba,
            t,
            every,
        )?;
    }
    // Every element's travel in one entity per model, every tyre's load in another: the
    // half truck has each group, the 3D truck each element.
    let mut travel: Vec<(String, &[f64])> = Vec::new();
    let mut loads: Vec<(String, &[f64])> = Vec::new();
    let mut tyres: Vec<String> = Vec::new();
    for g in truck.groups() {
        if !truck.group(g).all(|e| e.role.is_vertical_spring()) {
            continue;
        }
        let is_tyre = truck.group(g).all(|e| e.role == ElementRole::Tyre);
        let channels: Vec<String> = if kind != ModelKind::Linear {
            truck.group(g).map(|e| e.name.clone()).collect()
        } else {
            vec![g.to_string()]
        };
        for c in channels {
            if let Some(d) = s.get(&names::deflection(&c)) {
                travel.push((format!("{m} {c}"), d));
            }
            if is_tyre {
                if let Some(l) = s.get(&names::tyre_load(&c)) {
                    loads.push((format!("{m} {c}"), l));
                }
                tyres.push(c);
            }
        }
    }
    scalar_series(
        rec,
        &series_entity("travel", kind),
        &as_lines(&travel),
        rgba,
        t,
        every,
    )?;
    scalar_series(
        rec,
        &series_entity("tyre_force", kind),
        &as_lines(&loads),
        rgba,
        t,
        every,
    )?;
    for c in &tyres {
        let Some(contact) = s.get(&format!("tyre.{c}.contact")) else {
            continue;
        };
        let lifted: Vec<usize> = (0..contact.len())
            .step_by(every.max(1))
            .filter(|&i| contact[i] < 0.5)
            .collect();
        if lifted.is_empty() {
            continue;
        }
        let path = format!("plots/tyre_force/lift_off/{c}");
        rec.log_static(
            path.as_str(),
            &rerun::SeriesPoints::new()
                .with_names([format!("{c} off its plate")])
                .with_colors([rerun::Color::from_rgb(220, 30, 30)])
                .with_marker_sizes([3.0f32]),
        )?;
        rec.send_columns(
            path.as_str(),
            [time_column(lifted.iter().map(|&i| t[i]))],
            rerun::Scalars::new(lifted.iter().map(|_| 0.0)).columns_of_unit_batches()?,
        )?;
    }
    if with_plates {
        let plates: Vec<(&str, &[f64])> = Plate::ALL
            .iter()
            .filter_map(|p| s.get(&names::plate(p.as_str())).map(|z| (p.as_str(), z)))
            .collect();
        scalar_series(rec, "plots/plates", &plates, [90, 90, 90, 255], t, every)?;
    }
    Ok(())
}

/// Each element's travel limits, as lines across the run.
fn log_limits(rec: &RecordingStream, truck: &Truck, series: Option<&Series>) -> LogResult<()> {
    let Some(s) = series else { return Ok(()) };
    let (Some(&t0), Some(&t1)) = (s.time_s.first(), s.time_s.last()) else {
        return Ok(());
    };
    let mut labels = Vec::new();
    let mut values = Vec::new();
    for g in truck.groups() {
        let Some(travel) = truck.group(g).filter_map(|e| e.travel_m()).reduce(f64::min) else {
            continue;
        };
        for v in [travel, -travel] {
            labels.push(format!("{g} travel limit {v:+.3} m"));
            values.push([v, v]);
        }
    }
    let lines: Vec<(&str, &[f64])> = labels
        .iter()
        .map(String::as_str)
        .zip(values.iter().map(|v| &v[..]))
        .collect();
    scalar_series(rec, "plots/travel/limits", &lines, LIMIT_RGBA, &[t0, t1], 1)?;
    Ok(())
}

fn summary_markdown(s: &RunSummary) -> String {
    let mut md = format!("# {}\n\n{}\n\n", s.scene, s.description);
    md += &format!("Preset `{}`", s.preset);
    if let Some(n) = s.scenario {
        md += &format!(", design scenario {n}");
    }
    md += &format!(", {} s at {} Hz.\n\n", s.duration_s, s.output_rate_hz);
    md += "| model | seat rms m/s² | a_w m/s² | VDV m/s^1.75 | MTVV m/s² | comfort (ISO 2631-1 Annex C) |\n|---|---|---|---|---|---|\n";
    for (name, m) in &s.models {
        let (aw, vdv, mtvv, band) = match &m.seat.iso {
            Some(i) => (
                format!("{:.4}", i.a_w_m_s2),
                format!("{:.4}", i.vdv_m_s1_75),
                format!("{:.4}", i.mtvv_m_s2),
                comfort::describe(&i.comfort),
            ),
            None => (
                "-".into(),
                "-".into(),
                "-".into(),
                m.seat.iso_note.clone().unwrap_or_default(),
            ),
        };
        md += &format!(
            "| {name} | {:.4} | {aw} | {vdv} | {mtvv} | {band} |\n",
            m.seat.rms_m_s2
        );
    }
    for (name, m) in &s.models {
        if let Some(lift) = &m.lift_off {
            let lifted: Vec<String> = lift
                .iter()
                .filter_map(|(t, l)| l.first_s.map(|s| format!("{t} at {s:.3} s")))
                .collect();
            md += &format!(
                "\n{name}: {}\n",
                if lifted.is_empty() {
                    "every tyre stays on its plate".to_string()
                } else {
                    format!("tyres leave their plates: {}", lifted.join(", "))
                }
            );
        }
    }
    md
}

fn blueprint(out: &RunOutput) -> Blueprint {
    let both = out.models.len() > 1;
    let seat_title = if both {
        "Seat vertical acceleration, m/s²: linear against multibody"
    } else {
        "Seat vertical acceleration, m/s²"
    };
    Blueprint::new(Horizontal::new([
        Spatial3DView::new("Truck on the rig")
            .with_origin("world")
            .into(),
        Vertical::new([
            TimeSeriesView::new(seat_title)
                .with_origin("plots/seat_acceleration")
                .into(),
            Tabs::new([
                TimeSeriesView::new("Travel against limits, m")
                    .with_origin("plots/travel")
                    .into(),
                TimeSeriesView::new("Tyre loads, N (red: off the plate)")
                    .with_origin("plots/tyre_force")
                    .into(),
                TimeSeriesView::new("Running Wk a_w (1 s), m/s²")
                    .with_origin("plots/seat_running_a_w")
                    .into(),
                TimeSeriesView::new("Cabin pitch and roll, rad")
                    .with_origin("plots/cabin_angles")
                    .into(),
                TimeSeriesView::new("Cabin acceleration, m/s²")
                    .with_origin("plots/cabin_acceleration")
                    .into(),
                TimeSeriesView::new("Plates, m")
                    .with_origin("plots/plates")
                    .into(),
            ])
            .into(),
            TextDocumentView::new("Summary")
                .with_origin("summary")
                .into(),
        ])
        .with_row_shares([0.4, 0.4, 0.2])
        .into(),
    ]))
    .with_time_panel(TimePanel::new().with_timeline(TIMELINE))
}
