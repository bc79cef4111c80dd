//! A recording session: opened when the truck is known (its geometry), each model's
//! series and animation logged as soon as it has run, the summary and the layout at the
//! end; the recording handed back as bytes.

use super::*;

/// A recording being written while a run goes on: the geometry when the truck is known,
/// each model's series as soon as that model has run (so that rerun compresses them
/// while the next model simulates), the animation, summary and layout at the end. The
/// file is written beside its final name and renamed by [`Session::finish`]; a session
/// dropped before that leaves nothing behind.
pub struct Session {
    rec: Option<RecordingStream>,
    bytes: super::sink::EncodedBytes,
    path: PathBuf,
    animation_rate_hz: f64,
    frames: usize,
    models: Vec<ModelKind>,
    /// Whether targets were logged beside what was achieved.
    targets: bool,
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
        let rec = RecordingStreamBuilder::new("truckride")
            .recording_id(options.recording_id.clone())
            .buffered()
            .map_err(|e| error(&e))?;
        let (sink, bytes) = super::sink::encoding_sink().map_err(|e| error(&e))?;
        rec.set_sink(Box::new(sink));
        rec.set_log_time_enabled(false);
        // A recording id of our own means rerun sends no properties: the name is sent
        // here, so that the viewer lists the recording by it (not as `<unknown>`).
        rec.send_recording_name(options.name.clone())
            .map_err(|e| error(&e))?;
        let mut session = Session {
            rec: None,
            bytes,
            path,
            animation_rate_hz: options.animation_rate_hz,
            frames: 0,
            models: Vec::new(),
            targets: false,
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

    /// Logs target channels beside what a model achieved (a drive-file iteration's): per
    /// channel one plot under `plots/target/NAME` with both lines.
    pub fn log_targets(
        &mut self,
        step_s: f64,
        targets: &[(String, Vec<f64>)],
        achieved: &Series,
    ) -> Result<(), RecordingError> {
        let logged = (|| -> LogResult<()> {
            let t: Vec<f64> = (0..targets.first().map_or(0, |c| c.1.len()))
                .map(|i| i as f64 * step_s)
                .collect();
            let every = self.every(achieved);
            for (name, values) in targets {
                let path = format!("plots/target/{name}");
                super::plots::scalar_series(
                    self.rec(),
                    &format!("{path}/target"),
                    &[("target", values)],
                    [120, 120, 120, 255],
                    &t,
                    1,
                )?;
                if let Some(a) = achieved.get(name) {
                    let n = a.len().min(t.len());
                    super::plots::scalar_series(
                        self.rec(),
                        &format!("{path}/achieved"),
                        &[("achieved", &a[..n])],
                        [230, 120, 20, 255],
                        &t[..n],
                        every.min(1),
                    )?;
                }
            }
            Ok(())
        })();
        logged.map_err(|e| self.error(&e))?;
        self.targets = true;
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
            blueprint(out, self.targets).send(self.rec(), BlueprintActivation::default())?;
            Ok(())
        })();
        logged.map_err(|e| self.error(&e))?;
        let rec = self.rec.take().expect("an open session");
        rec.flush_blocking().map_err(|e| self.error(&e))?;
        let bytes = self.bytes.finish().map_err(|e| self.error(&e))?;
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
