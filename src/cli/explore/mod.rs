//! `truckride explore`: the thesis' parameter GUI as a local web page. A small HTTP
//! server (axum) serves one page, with every asset in the binary, and a JSON API that
//! mirrors the command line: `/api/modes` and `/api/frf` take the CLI's options as query
//! parameters, are parsed by the CLI's own parsers and answer exactly its `--json`. The
//! linear answers are computed on request (microseconds to milliseconds); the 3D run of a
//! design is a background job, a few at a time, the others queued.

mod api;
mod fields;
mod jobs;
mod listener;

use std::net::SocketAddr;
use std::path::PathBuf;
use std::sync::Arc;

use anyhow::{Context, Result};
use axum::Router;
use axum::extract::DefaultBodyLimit;
use axum::http::{StatusCode, header};
use axum::response::{IntoResponse, Response};
use axum::routing::{get, post};
use clap::Args;

/// Largest request body (a scene file to load), bytes.
pub const MAX_BODY_BYTES: usize = 256 * 1024;

#[derive(Debug, Args)]
pub struct ExploreArgs {
    /// Port to listen on (0: any free port; the first line printed says which).
    #[arg(long, default_value_t = 8620)]
    port: u16,
    /// Address to bind: the loopback only, unless another is asked for (anyone who can
    /// reach it can then run simulations on this machine).
    #[arg(long, default_value = "127.0.0.1")]
    host: String,
    /// Truck description file [default: each scene's, or models/truck.toml].
    #[arg(long, value_name = "PATH")]
    truck: Option<PathBuf>,
    /// The scenes folder the scene picker lists (scenes are only read from it).
    #[arg(long, default_value = "scenes", value_name = "DIR")]
    scenes: PathBuf,
    /// Most 3D runs at once (the others wait in a queue).
    #[arg(long, default_value_t = 2, value_name = "N")]
    max_3d_runs: usize,
}

/// What the handlers share.
pub struct State {
    /// `--truck`, passed to every CLI parse.
    truck: Option<PathBuf>,
    /// The scenes folder.
    scenes: PathBuf,
    /// 3D runs.
    jobs: jobs::Jobs,
    /// Whether the `rerun` viewer is on the PATH.
    rerun: bool,
}

pub fn run(a: ExploreArgs) -> Result<()> {
    if a.max_3d_runs == 0 {
        anyhow::bail!("--max-3d-runs 0: at least one 3D run must be able to start");
    }
    // The truck and the scenes folder are checked before the server listens.
    if let Some(t) = &a.truck {
        truckride::vehicle::Description::load(t)?;
    }
    let listed =
        api::list_scenes(&a.scenes).with_context(|| format!("--scenes {}", a.scenes.display()))?;
    if listed.is_empty() {
        anyhow::bail!(
            "--scenes {}: no scene file (*.toml) in it",
            a.scenes.display()
        );
    }
    if listed
        .iter()
        .all(|(_, d)| d.starts_with(api::DOES_NOT_LOAD))
    {
        anyhow::bail!(
            "--scenes {}: none of its scene files loads: {}",
            a.scenes.display(),
            listed
                .iter()
                .map(|(n, d)| format!(
                    "{n} {}",
                    d.trim_start_matches(api::DOES_NOT_LOAD)
                        .trim_end_matches(')')
                ))
                .collect::<Vec<_>>()
                .join("; ")
        );
    }
    let scratch = std::env::temp_dir().join(format!("truckride-explore-{}", std::process::id()));
    std::fs::create_dir_all(&scratch).with_context(|| {
        format!(
            "{}: cannot create the folder for 3D runs",
            scratch.display()
        )
    })?;
    let rerun = std::process::Command::new("rerun")
        .arg("--version")
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        .status()
        .is_ok_and(|s| s.success());
    let state = Arc::new(State {
        truck: a.truck.clone(),
        scenes: a.scenes.clone(),
        jobs: jobs::Jobs::new(a.max_3d_runs, scratch.clone()),
        rerun,
    });
    let runtime = tokio::runtime::Builder::new_multi_thread()
        .enable_all()
        .build()
        .context("starting the server's runtime")?;
    let served = runtime.block_on(serve(state, &a.host, a.port));
    runtime.shutdown_timeout(std::time::Duration::from_secs(2));
    let _ = std::fs::remove_dir_all(&scratch);
    served
}

async fn serve(state: Arc<State>, host: &str, port: u16) -> Result<()> {
    let listener = tokio::net::TcpListener::bind((host, port))
        .await
        .with_context(|| format!("cannot listen on {host}:{port}"))?;
    let addr: SocketAddr = listener.local_addr()?;
    let listener = listener::JsonErrorListener(listener);
    super::emit(&format!("listening on http://{addr}\n"))?;
    if !addr.ip().is_loopback() {
        super::warn(&[format!(
            "serving on {addr}, not the loopback: anyone who can reach it can run simulations here"
        )]);
    }
    let app = Router::new()
        .route("/", get(index))
        .route("/app.js", get(script))
        .route("/style.css", get(style))
        .route("/api/info", get(api::info))
        .route("/api/scenes", get(api::scenes))
        .route("/api/params", get(api::params))
        .route("/api/fields", get(fields::fields))
        .route("/api/modes", get(api::modes))
        .route("/api/frf", get(api::frf))
        .route("/api/comfort", get(api::comfort))
        .route("/api/map", get(api::map))
        .route("/api/export", get(api::export))
        .route("/api/load", post(api::load))
        .route("/api/run3d", post(jobs::start))
        .route("/api/jobs/{id}", get(jobs::status))
        .route("/api/jobs/{id}/rrd", get(jobs::rrd))
        .route("/api/jobs/{id}/open", post(jobs::open))
        .fallback(not_found)
        .method_not_allowed_fallback(method_not_allowed)
        .layer(DefaultBodyLimit::max(MAX_BODY_BYTES))
        .layer(axum::middleware::from_fn(guard))
        .with_state(state);
    axum::serve(listener, app)
        .with_graceful_shutdown(shutdown())
        .await
        .context("serving")?;
    super::note("explore: stopped");
    Ok(())
}

/// SIGINT or SIGTERM: stop accepting, finish the answers under way, stop.
async fn shutdown() {
    let interrupt = tokio::signal::ctrl_c();
    #[cfg(unix)]
    {
        let mut term =
            match tokio::signal::unix::signal(tokio::signal::unix::SignalKind::terminate()) {
                Ok(t) => t,
                Err(_) => {
                    let _ = interrupt.await;
                    return;
                }
            };
        tokio::select! {
            _ = interrupt => {},
            _ = term.recv() => {},
        }
    }
    #[cfg(not(unix))]
    let _ = interrupt.await;
}

const PAGE: &str = include_str!("page/index.html");
const SCRIPT: &str = include_str!("page/app.js");
const STYLE: &str = include_str!("page/style.css");

async fn index() -> Response {
    ([(header::CONTENT_TYPE, "text/html; charset=utf-8")], PAGE).into_response()
}

async fn script() -> Response {
    (
        [(header::CONTENT_TYPE, "text/javascript; charset=utf-8")],
        SCRIPT,
    )
        .into_response()
}

async fn style() -> Response {
    ([(header::CONTENT_TYPE, "text/css; charset=utf-8")], STYLE).into_response()
}

/// How long a request's body may take to arrive whole.
pub const BODY_TIMEOUT: std::time::Duration = std::time::Duration::from_secs(10);

/// Every request, before its handler: its body must arrive whole within
/// [`BODY_TIMEOUT`] and [`MAX_BODY_BYTES`], or the connection is answered and closed (a
/// body that never arrives holds nothing). A request with both `Content-Length` and
/// `Transfer-Encoding` never gets here: the listener refuses it (`listener.rs`).
async fn guard(request: axum::extract::Request, next: axum::middleware::Next) -> Response {
    let (parts, body) = request.into_parts();
    let read = tokio::time::timeout(BODY_TIMEOUT, axum::body::to_bytes(body, MAX_BODY_BYTES));
    let bytes = match read.await {
        Ok(Ok(b)) => b,
        Ok(Err(e)) => {
            return api::ApiError::new(
                StatusCode::PAYLOAD_TOO_LARGE,
                format!("the request body: {e} (at most {MAX_BODY_BYTES} bytes)"),
            )
            .into_response();
        }
        Err(_) => {
            let mut r = api::ApiError::new(
                StatusCode::REQUEST_TIMEOUT,
                format!(
                    "the request body did not arrive within {} s",
                    BODY_TIMEOUT.as_secs()
                ),
            )
            .into_response();
            r.headers_mut().insert(
                header::CONNECTION,
                header::HeaderValue::from_static("close"),
            );
            return r;
        }
    };
    next.run(axum::extract::Request::from_parts(
        parts,
        axum::body::Body::from(bytes),
    ))
    .await
}

async fn method_not_allowed(method: axum::http::Method, uri: axum::http::Uri) -> Response {
    api::ApiError::new(
        StatusCode::METHOD_NOT_ALLOWED,
        format!(
            "{method} {}: this endpoint does not take {method}",
            uri.path()
        ),
    )
    .into_response()
}

async fn not_found() -> Response {
    api::ApiError::new(StatusCode::NOT_FOUND, "no such page or API endpoint").into_response()
}
