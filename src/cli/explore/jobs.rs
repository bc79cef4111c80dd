//! 3D runs of a design in the background: at most a few at once (a semaphore), a short
//! queue behind them, each job's stage and progress polled by the page, its recording
//! (`.rrd`) kept in the server's scratch folder for download or for the viewer.

use std::collections::BTreeMap;
use std::path::PathBuf;
use std::sync::{Arc, Mutex};

use axum::Json;
use axum::extract::{Path as UrlPath, RawQuery, State as Shared};
use axum::http::{StatusCode, header};
use axum::response::{IntoResponse, Response};
use serde::Serialize;
use serde_json::{Value, json};
use tokio::sync::Semaphore;
use truckride::recording::{self, RecordingOptions};
use truckride::run::run_scene_with;
use truckride::scene::ModelKind;

use super::State;
use super::api::{ApiError, ApiResult, design, pairs};

/// Most jobs waiting or running at once; more are refused (429).
pub const MAX_PENDING: usize = 8;
/// Most points of each seat series sent to the page.
pub const MAX_SERIES_POINTS: usize = 2_000;

/// One 3D run.
#[derive(Debug, Clone, Serialize)]
pub struct Job {
    /// Its number.
    pub id: u64,
    /// `queued`, `running`, `done` or `failed`.
    pub state: &'static str,
    /// What it is doing.
    pub stage: String,
    /// 0 to 1, by stage (queued 0, the half truck 0.1, the 3D truck 0.15 to 0.9, the
    /// recording 0.95, done 1).
    pub progress: f64,
    /// Why it failed.
    pub error: Option<String>,
    /// The run's summary (what `truckride run --json` reports for the models).
    pub summary: Option<Value>,
    /// The seat's vertical acceleration of both models, m/s^2, and its time, s.
    pub seat: Option<Value>,
    /// Where to download the recording.
    pub rrd: Option<String>,
    #[serde(skip)]
    rrd_path: Option<PathBuf>,
}

/// The jobs of a server.
pub struct Jobs {
    permits: Arc<Semaphore>,
    capacity: usize,
    scratch: PathBuf,
    next: Mutex<u64>,
    table: Arc<Mutex<BTreeMap<u64, Job>>>,
}

impl Jobs {
    pub fn new(capacity: usize, scratch: PathBuf) -> Self {
        Jobs {
            permits: Arc::new(Semaphore::new(capacity)),
            capacity,
            scratch,
            next: Mutex::new(1),
            table: Arc::new(Mutex::new(BTreeMap::new())),
        }
    }

    pub fn capacity(&self) -> usize {
        self.capacity
    }

    fn update(table: &Mutex<BTreeMap<u64, Job>>, id: u64, f: impl FnOnce(&mut Job)) {
        if let Ok(mut t) = table.lock()
            && let Some(j) = t.get_mut(&id)
        {
            f(j);
        }
    }
}

fn poisoned() -> ApiError {
    ApiError::new(
        StatusCode::INTERNAL_SERVER_ERROR,
        "the job table was poisoned",
    )
}

/// `POST /api/run3d?scene=...&set=...`: starts the 3D run of a design; answers its job.
pub async fn start(Shared(state): Shared<Arc<State>>, RawQuery(q): RawQuery) -> ApiResult {
    let super::api::Design {
        scene, description, ..
    } = design(&state, "run3d", &pairs(q))?;
    let jobs = &state.jobs;
    let pending = jobs
        .table
        .lock()
        .map_err(|_| poisoned())?
        .values()
        .filter(|j| matches!(j.state, "queued" | "running"))
        .count();
    if pending >= MAX_PENDING {
        return Err(ApiError::new(
            StatusCode::TOO_MANY_REQUESTS,
            format!("{pending} 3D runs are waiting or running; try again when one is done"),
        ));
    }
    let id = {
        let mut n = jobs.next.lock().map_err(|_| poisoned())?;
        *n += 1;
        *n - 1
    };
    let running = jobs.capacity - jobs.permits.available_permits();
    let job = Job {
        id,
        state: "queued",
        stage: if running >= jobs.capacity {
            format!(
                "queued: {running} 3D runs under way, at most {} at once",
                jobs.capacity
            )
        } else {
            "starting".into()
        },
        progress: 0.0,
        error: None,
        summary: None,
        seat: None,
        rrd: None,
        rrd_path: None,
    };
    jobs.table
        .lock()
        .map_err(|_| poisoned())?
        .insert(id, job.clone());
    let table = jobs.table.clone();
    let permits = jobs.permits.clone();
    let rrd_path = jobs.scratch.join(format!("job-{id}.rrd"));
    tokio::spawn(async move {
        let Ok(_permit) = permits.acquire_owned().await else {
            return;
        };
        Jobs::update(&table, id, |j| {
            j.state = "running";
            j.stage = "running the half truck".into();
            j.progress = 0.05;
        });
        let t = table.clone();
        let outcome = tokio::task::spawn_blocking(move || {
            run(&t, id, &scene, &description, &rrd_path).map(|r| (r, rrd_path))
        })
        .await;
        Jobs::update(&table, id, |j| match outcome {
            Ok(Ok(((summary, seat), path))) => {
                j.state = "done";
                j.stage = "done".into();
                j.progress = 1.0;
                j.summary = Some(summary);
                j.seat = Some(seat);
                j.rrd = Some(format!("/api/jobs/{id}/rrd"));
                j.rrd_path = Some(path);
            }
            Ok(Err(e)) => {
                j.state = "failed";
                j.stage = "failed".into();
                j.error = Some(e);
            }
            Err(e) => {
                j.state = "failed";
                j.stage = "failed".into();
                j.error = Some(format!("the run stopped: {e}"));
            }
        });
    });
    Ok(Json(serde_json::to_value(&job).unwrap_or_default()))
}

/// The run itself: both models, the recording, the seat series.
fn run(
    table: &Mutex<BTreeMap<u64, Job>>,
    id: u64,
    scene: &truckride::scene::Scene,
    description: &truckride::vehicle::Description,
    rrd: &std::path::Path,
) -> Result<(Value, Value), String> {
    let models = [ModelKind::Linear, ModelKind::Multibody];
    let recording_id = truckride::recording::default_recording_id(scene, description, &models);
    let options = RecordingOptions {
        path: rrd.to_path_buf(),
        animation_rate_hz: scene.animation_rate_hz(),
        recording_id,
        name: scene.name(),
    };
    let mut session: Option<recording::Session> = None;
    let out = run_scene_with(scene, description, &models, |truck, model| {
        if session.is_none() {
            session = Some(recording::Session::start(&options, truck)?);
        }
        if let Some(s) = session.as_mut() {
            s.log_model(truck, model)?;
        }
        if model.kind == ModelKind::Linear {
            Jobs::update(table, id, |j| {
                j.stage = "running the 3D truck".into();
                j.progress = 0.15;
            });
        }
        Ok::<(), anyhow::Error>(())
    })
    .map_err(|e| crate::cli::message(&e))?;
    Jobs::update(table, id, |j| {
        j.stage = "writing the recording".into();
        j.progress = 0.95;
    });
    let summary = out.summary();
    let session = session.ok_or("no model ran")?;
    let rec = session.finish(&out, &summary).map_err(|e| e.to_string())?;
    std::fs::write(rrd, &rec.bytes).map_err(|e| format!("{}: {e}", rrd.display()))?;
    let mut seat = json!({});
    for m in &out.models {
        let x = m
            .series
            .get(truckride::series::names::SEAT_ACCELERATION)
            .unwrap_or(&[]);
        let stride = x.len().div_ceil(MAX_SERIES_POINTS).max(1);
        seat[m.kind.as_str()] = json!(x.iter().step_by(stride).collect::<Vec<_>>());
        seat["time_s"] = json!(m.series.time_s.iter().step_by(stride).collect::<Vec<_>>());
    }
    let summary = serde_json::to_value(&summary).map_err(|e| e.to_string())?;
    Ok((summary, seat))
}

fn job_of(state: &State, id: &str) -> Result<Job, ApiError> {
    let n: u64 = id
        .parse()
        .map_err(|_| ApiError::bad(format!("job '{id}': not a job number")))?;
    state
        .jobs
        .table
        .lock()
        .map_err(|_| poisoned())?
        .get(&n)
        .cloned()
        .ok_or_else(|| ApiError::new(StatusCode::NOT_FOUND, format!("no job {n}")))
}

/// `GET /api/jobs/ID`: the job's state, and its result when done.
pub async fn status(Shared(state): Shared<Arc<State>>, UrlPath(id): UrlPath<String>) -> ApiResult {
    let j = job_of(&state, &id)?;
    Ok(Json(serde_json::to_value(&j).unwrap_or_default()))
}

/// `GET /api/jobs/ID/rrd`: the recording.
pub async fn rrd(
    Shared(state): Shared<Arc<State>>,
    UrlPath(id): UrlPath<String>,
) -> Result<Response, ApiError> {
    let j = job_of(&state, &id)?;
    let path = j.rrd_path.ok_or_else(|| {
        ApiError::new(
            StatusCode::CONFLICT,
            format!("job {}: no recording yet ({})", j.id, j.state),
        )
    })?;
    let bytes = tokio::fs::read(&path)
        .await
        .map_err(|e| ApiError::new(StatusCode::GONE, format!("{}: {e}", path.display())))?;
    Ok((
        [
            (header::CONTENT_TYPE, "application/octet-stream".to_string()),
            (
                header::CONTENT_DISPOSITION,
                format!("attachment; filename=\"truckride-design-{}.rrd\"", j.id),
            ),
        ],
        bytes,
    )
        .into_response())
}

/// `POST /api/jobs/ID/open`: opens the recording in the rerun viewer on this machine.
pub async fn open(Shared(state): Shared<Arc<State>>, UrlPath(id): UrlPath<String>) -> ApiResult {
    if !state.rerun {
        return Err(ApiError::new(
            StatusCode::CONFLICT,
            format!(
                "the rerun viewer is not on the server's PATH (pip install {})",
                recording::VIEWER_PACKAGE
            ),
        ));
    }
    let j = job_of(&state, &id)?;
    let path = j.rrd_path.ok_or_else(|| {
        ApiError::new(
            StatusCode::CONFLICT,
            format!("job {}: no recording yet", j.id),
        )
    })?;
    std::process::Command::new("rerun")
        .arg(&path)
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        .spawn()
        .map_err(|e| ApiError::new(StatusCode::INTERNAL_SERVER_ERROR, format!("rerun: {e}")))?;
    Ok(Json(json!({"opened": path.display().to_string()})))
}
