//! The explorer's JSON API. Every input goes through the command line's own parsers and
//! checks (`set=cabin_mount_front.k=25000` is `--set cabin_mount_front.k=25000`), so the
//! API refuses what the CLI refuses, with the same message, as a 4xx JSON error.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use axum::Json;
use axum::extract::{RawQuery, State as Shared};
use axum::http::StatusCode;
use axum::response::{IntoResponse, Response};
use clap::Parser;
use serde_json::{Value, json};
use truckride::comfort::{comfort_bands, describe};
use truckride::scene::{ModelKind, Scene};
use truckride::study::design::Evaluator;
use truckride::study::sweep::{self, Constraints, IsoRoad, Mounts, Road, SweepModel, SweepSpec};
use truckride::study::{GridAxis, sweep::CABIN_MOUNTS};

use super::State;
use crate::cli::{TruckArgs, frf, modes, params};

/// Most frequencies an FRF request may ask for.
pub const MAX_FRF_POINTS: usize = 5_000;
/// Most rates or dampings along a side of the design map.
pub const MAX_MAP_SIDE: usize = 60;

/// An API error: a status and a message, answered as `{"error": message}`.
#[derive(Debug)]
pub struct ApiError {
    status: StatusCode,
    message: String,
}

impl ApiError {
    pub fn new(status: StatusCode, message: impl Into<String>) -> Self {
        ApiError {
            status,
            message: message.into(),
        }
    }

    pub fn bad(message: impl Into<String>) -> Self {
        Self::new(StatusCode::BAD_REQUEST, message)
    }
}

impl From<anyhow::Error> for ApiError {
    fn from(e: anyhow::Error) -> Self {
        ApiError::bad(crate::cli::message(&e))
    }
}

impl IntoResponse for ApiError {
    fn into_response(self) -> Response {
        (self.status, Json(json!({ "error": self.message }))).into_response()
    }
}

pub type ApiResult = Result<Json<Value>, ApiError>;

/// The query's pairs, decoded.
pub fn pairs(raw: Option<String>) -> Vec<(String, String)> {
    form_urlencoded::parse(raw.unwrap_or_default().as_bytes())
        .map(|(k, v)| (k.into_owned(), v.into_owned()))
        .collect()
}

/// The command line for `command` from the query: each allowed key becomes its option
/// (`--KEY=VALUE`), anything else is refused by name.
pub fn cli_args(
    state: &State,
    command: &str,
    query: &[(String, String)],
    allowed: &[(&str, &str)],
) -> Result<Vec<String>, ApiError> {
    const TRUCK: [(&str, &str); 3] = [
        ("set", "--set"),
        ("scenario", "--scenario"),
        ("preset", "--params"),
    ];
    let mut args = vec![format!("truckride {command}")];
    for (k, v) in query {
        let Some((_, flag)) = TRUCK.iter().chain(allowed).find(|(key, _)| key == k) else {
            let mut known: Vec<&str> = TRUCK.iter().chain(allowed).map(|(k, _)| *k).collect();
            known.dedup();
            return Err(ApiError::bad(format!(
                "unknown parameter '{k}' for /api/{command}; it takes: {}",
                known.join(", ")
            )));
        };
        if flag.is_empty() {
            continue;
        }
        if v.is_empty() {
            return Err(ApiError::bad(format!("parameter '{k}' has no value")));
        }
        args.push(format!("{flag}={v}"));
    }
    if let Some(t) = &state.truck {
        args.push(format!("--truck={}", t.display()));
    }
    Ok(args)
}

/// Parses `args` with the CLI's parser for `T`.
pub(super) fn parse<T: clap::Args>(args: Vec<String>) -> Result<T, ApiError> {
    #[derive(Parser)]
    #[command(no_binary_name = false)]
    struct Wrap<T: clap::Args> {
        #[command(flatten)]
        inner: T,
    }
    Wrap::<T>::try_parse_from(args)
        .map(|w| w.inner)
        .map_err(|e| ApiError::bad(e.render().to_string().trim().replace("\n\n", "\n")))
}

/// Runs `f` on a blocking thread (the models are synchronous).
pub(super) async fn blocking<T: Send + 'static>(
    f: impl FnOnce() -> Result<T, ApiError> + Send + 'static,
) -> Result<T, ApiError> {
    tokio::task::spawn_blocking(f).await.map_err(|e| {
        ApiError::new(
            StatusCode::INTERNAL_SERVER_ERROR,
            format!("the computation failed: {e}"),
        )
    })?
}

pub async fn info(Shared(state): Shared<Arc<State>>) -> ApiResult {
    let scenes = list_scenes(&state.scenes).map_err(|e| ApiError::bad(e.to_string()))?;
    Ok(Json(json!({
        "version": env!("CARGO_PKG_VERSION"),
        "rerun": state.rerun,
        "scenes_folder": state.scenes.display().to_string(),
        "scenes": scenes.iter().map(|(n, d)| json!({"name": n, "description": d})).collect::<Vec<_>>(),
        "max_body_bytes": super::MAX_BODY_BYTES,
        "max_3d_runs": state.jobs.capacity(),
    })))
}

pub async fn scenes(Shared(state): Shared<Arc<State>>) -> ApiResult {
    let scenes = list_scenes(&state.scenes).map_err(|e| ApiError::bad(e.to_string()))?;
    Ok(Json(json!(
        scenes
            .iter()
            .map(|(n, d)| json!({"name": n, "description": d}))
            .collect::<Vec<_>>()
    )))
}

/// `GET /api/params`: exactly `truckride params --json`.
pub async fn params(Shared(state): Shared<Arc<State>>, RawQuery(q): RawQuery) -> ApiResult {
    let args = cli_args(&state, "params", &pairs(q), &[])?;
    let a: params::ParamsArgs = parse([args, vec!["--json".into()]].concat())?;
    blocking(move || Ok(Json(params::json(&a)?))).await
}

/// `GET /api/modes`: exactly `truckride modes --json`.
pub async fn modes(Shared(state): Shared<Arc<State>>, RawQuery(q): RawQuery) -> ApiResult {
    let args = cli_args(&state, "modes", &pairs(q), &[("model", "--model")])?;
    let a: modes::ModesArgs = parse([args, vec!["--json".into()]].concat())?;
    blocking(move || Ok(Json(modes::json(&a)?))).await
}

/// `GET /api/frf`: exactly `truckride frf --json`.
pub async fn frf(Shared(state): Shared<Arc<State>>, RawQuery(q): RawQuery) -> ApiResult {
    let query = pairs(q);
    if let Some((_, p)) = query.iter().find(|(k, _)| k == "points")
        && p.trim().parse::<usize>().is_ok_and(|n| n > MAX_FRF_POINTS)
    {
        return Err(ApiError::bad(format!(
            "points={p}: at most {MAX_FRF_POINTS} frequencies per request"
        )));
    }
    let args = cli_args(
        &state,
        "frf",
        &query,
        &[
            ("model", "--model"),
            ("input", "--input"),
            ("output", "--output"),
            ("quantity", "--quantity"),
            ("speed_kmh", "--speed-kmh"),
            ("fmin", "--fmin"),
            ("fmax", "--fmax"),
            ("points", "--points"),
            ("spacing", "--spacing"),
        ],
    )?;
    let a: frf::FrfArgs = parse([args, vec!["--json".into()]].concat())?;
    blocking(move || Ok(Json(frf::json(&a)?))).await
}

/// How the picker describes a scene file that does not load.
pub const DOES_NOT_LOAD: &str = "(does not load: ";

/// The scene files (`*.toml`) of the scenes folder, by name: read from the folder only.
pub fn scene_names(dir: &Path) -> std::io::Result<Vec<String>> {
    let mut out = Vec::new();
    for e in std::fs::read_dir(dir)? {
        let e = e?;
        let name = e.file_name().to_string_lossy().into_owned();
        if name.ends_with(".toml") && e.file_type()?.is_file() {
            out.push(name);
        }
    }
    out.sort();
    Ok(out)
}

/// The scene files of the scenes folder with their descriptions (each file loaded: for
/// the picker, not for every request).
pub fn list_scenes(dir: &Path) -> std::io::Result<Vec<(String, String)>> {
    Ok(scene_names(dir)?
        .into_iter()
        .map(|name| {
            let description = match Scene::load(&dir.join(&name)) {
                Ok(s) => s.description,
                Err(err) => format!("{DOES_NOT_LOAD}{err})"),
            };
            (name, description)
        })
        .collect())
}

/// A scene of the scenes folder by its file name (nothing else is read).
pub fn scene_path(state: &State, name: &str) -> Result<PathBuf, ApiError> {
    let names = scene_names(&state.scenes).map_err(|e| ApiError::bad(e.to_string()))?;
    if names.iter().any(|n| n == name) {
        Ok(state.scenes.join(name))
    } else {
        Err(ApiError::bad(format!(
            "scene '{name}' is not a scene file of the scenes folder {} (it has: {})",
            state.scenes.display(),
            names.join(", ")
        )))
    }
}

/// A design: the truck options, the scene, the ISO road of the frequency-domain answers
/// and the design map's axes.
#[derive(Debug, clap::Args)]
pub struct DesignQuery {
    #[command(flatten)]
    pub truck: TruckArgs,
    /// Scene file name in the scenes folder.
    #[arg(long)]
    pub scene: Option<String>,
    /// ISO 8608 class.
    #[arg(long, default_value = "C")]
    pub class: String,
    /// Speed on the ISO road, km/h.
    #[arg(long, default_value_t = 60.0)]
    pub speed_kmh: f64,
    /// Design map: cab-mount rates, FROM:TO:N.
    #[arg(long, default_value = "20000:200000:40")]
    pub k: String,
    /// Design map: cab-mount dampings, FROM:TO:N.
    #[arg(long, default_value = "500:10000:40")]
    pub c: String,
}

const DESIGN_KEYS: [(&str, &str); 5] = [
    ("scene", "--scene"),
    ("class", "--class"),
    ("speed_kmh", "--speed-kmh"),
    ("k", "--k"),
    ("c", "--c"),
];

/// A design as a query gives it, checked: its options, the ISO road and the map's axes
/// they name, its scene (the default: the thesis bump) with the truck options, and the
/// description.
pub struct Design {
    pub query: DesignQuery,
    pub road: IsoRoad,
    pub k: GridAxis,
    pub c: GridAxis,
    pub scene: Scene,
    pub description: truckride::vehicle::Description,
}

/// The design of a query; every option given is checked, whichever endpoint uses it.
pub fn design(
    state: &State,
    command: &str,
    query: &[(String, String)],
) -> Result<Design, ApiError> {
    let args = cli_args(state, command, query, &DESIGN_KEYS)?;
    let d: DesignQuery = parse(args)?;
    let road = iso_road(&d)?;
    let k = GridAxis::parse(&d.k, "k").map_err(anyhow::Error::from)?;
    let c = GridAxis::parse(&d.c, "c").map_err(anyhow::Error::from)?;
    // The map's axes, whichever endpoint is given them: said, not taken in silence.
    if k.n > MAX_MAP_SIDE || c.n > MAX_MAP_SIDE {
        return Err(ApiError::bad(format!(
            "the design map is at most {MAX_MAP_SIDE} x {MAX_MAP_SIDE} here, not {} x {} (the CLI's sweep takes more)",
            k.n, c.n
        )));
    }
    let path = match &d.scene {
        Some(name) => scene_path(state, name)?,
        None => scene_path(state, "bump-10kmh.toml").unwrap_or_else(|_| Scene::default_path()),
    };
    let (scene, description) = d.truck.scene(Some(&path))?;
    scene.truck(&description).map_err(anyhow::Error::from)?;
    Ok(Design {
        query: d,
        road,
        k,
        c,
        scene,
        description,
    })
}

fn iso_road(d: &DesignQuery) -> Result<IsoRoad, ApiError> {
    // The page's range; the road itself checks the rest.
    if d.speed_kmh > 200.0 {
        return Err(ApiError::bad(format!(
            "speed_kmh={}: at most 200 km/h here",
            d.speed_kmh
        )));
    }
    let r = IsoRoad::new(&d.class, d.speed_kmh);
    r.class().map_err(anyhow::Error::from)?;
    r.speed_m_s().map_err(anyhow::Error::from)?;
    Ok(r)
}

/// `GET /api/comfort`: the seat by ISO 2631-1 on the scene (the half truck in time) and
/// on an ISO 8608 road (exactly, in the frequency domain), the cab-mount travel against
/// its rattle space, and the sweep's constraints.
pub async fn comfort(Shared(state): Shared<Arc<State>>, RawQuery(q): RawQuery) -> ApiResult {
    let Design {
        road,
        scene,
        description,
        ..
    } = design(&state, "comfort", &pairs(q))?;
    blocking(move || {
        let out = truckride::run::run_scene(&scene, &description, &[ModelKind::Linear])
            .map_err(anyhow::Error::from)?;
        let summary = out.summary();
        let linear = summary
            .models
            .get("linear")
            .ok_or_else(|| ApiError::bad("the linear model gave no result"))?;
        let travel_time = CABIN_MOUNTS
            .iter()
            .filter_map(|g| linear.elements.get(*g))
            .map(|e| e.max_deflection_m)
            .fold(0.0, f64::max);
        let evaluator = Evaluator::new(&scene, &description, SweepModel::Linear, &Road::Iso8608(road.clone()))
            .map_err(anyhow::Error::from)?;
        let m = evaluator.evaluate(&[]).map_err(ApiError::bad)?;
        let travel_iso = CABIN_MOUNTS
            .iter()
            .filter_map(|g| m.get(&format!("{g}.max_travel_m")))
            .fold(0.0_f64, |a, b| a.max(*b));
        let limits = Constraints::for_truck(&out.truck);
        let seat_hz = m.get("seat_damped_hz").copied();
        let iso_aw = m.get("seat.a_w_m_s2").copied().unwrap_or(f64::NAN);
        let time = linear.seat.iso.as_ref();
        Ok(Json(json!({
            "scene": scene.path.file_name().map(|n| n.to_string_lossy().into_owned()),
            "description": scene.description,
            "time_domain": {
                "a_w_m_s2": time.map(|i| i.a_w_m_s2),
                "vdv_m_s1_75": time.map(|i| i.vdv_m_s1_75),
                "mtvv_m_s2": time.map(|i| i.mtvv_m_s2),
                "rms_m_s2": linear.seat.rms_m_s2,
                "comfort": time.map(|i| describe(&comfort_bands(i.a_w_m_s2))),
                "note": linear.seat.iso_note,
                "cab_mount_travel_m": travel_time,
            },
            "frequency_domain": {
                "road": road.label(),
                "a_w_m_s2": iso_aw,
                "comfort": describe(&comfort_bands(iso_aw)),
                "cab_mount_travel_m": travel_iso,
            },
            "seat_damped_hz": seat_hz,
            "rattle_space_m": limits.max_travel_m,
            "constraints": [
                {"name": "cab-mount travel on the scene", "value": travel_time, "limit": limits.max_travel_m, "bound": "<=", "met": travel_time <= limits.max_travel_m},
                {"name": "cab-mount travel on the ISO road (3 sigma)", "value": travel_iso, "limit": limits.max_travel_m, "bound": "<=", "met": travel_iso <= limits.max_travel_m},
                {"name": "seat damped frequency", "value": seat_hz, "limit": limits.min_seat_hz, "bound": ">=", "met": seat_hz.is_some_and(|h| h >= limits.min_seat_hz)},
            ],
            "warnings": summary.warnings,
        })))
    })
    .await
}

/// `GET /api/map`: the cab-mount sweep on the ISO road in the frequency domain (what
/// `truckride sweep --road iso8608 --k K --c C --no-cross-check --json` prints).
pub async fn map(Shared(state): Shared<Arc<State>>, RawQuery(q): RawQuery) -> ApiResult {
    let Design {
        road,
        k,
        c,
        scene,
        description,
        ..
    } = design(&state, "map", &pairs(q))?;
    blocking(move || {
        let truck = scene.truck(&description).map_err(anyhow::Error::from)?;
        let spec = SweepSpec {
            k,
            c,
            mounts: Mounts::Both,
            model: SweepModel::Linear,
            road: Road::Iso8608(road),
            constraints: Some(Constraints::for_truck(&truck)),
            cross_check: false,
        };
        let r = sweep::run(&scene, &description, &spec).map_err(anyhow::Error::from)?;
        let mut v = serde_json::to_value(&r).map_err(anyhow::Error::from)?;
        v["plots"] = json!([]);
        Ok(Json(v))
    })
    .await
}

/// `GET /api/export`: the current design as a scene file (the chosen scene with the
/// preset, the scenario and the overrides) and as `--set` options.
pub async fn export(Shared(state): Shared<Arc<State>>, RawQuery(q): RawQuery) -> ApiResult {
    let Design {
        query: d, scene, ..
    } = design(&state, "export", &pairs(q))?;
    let text = std::fs::read_to_string(&scene.path)
        .map_err(|e| ApiError::bad(format!("{}: {e}", scene.path.display())))?;
    let mut table: toml::Table = toml::from_str(&text)
        .map_err(|e| ApiError::bad(format!("{}: {e}", scene.path.display())))?;
    if let Some(p) = &d.truck.preset {
        table.insert("preset".into(), toml::Value::String(p.clone()));
    }
    if let Some(n) = d.truck.scenario {
        table.insert("scenario".into(), toml::Value::Integer(i64::from(n)));
    }
    let mut set = toml::Table::new();
    let overrides = d.truck.overrides()?;
    for o in &overrides {
        set.insert(
            format!("{}.{}", o.target, o.field),
            toml::Value::Float(o.value),
        );
    }
    table.insert("set".into(), toml::Value::Table(set));
    let name = scene
        .path
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "scene".into());
    let body = toml::to_string(&table).map_err(|e| ApiError::bad(e.to_string()))?;
    Ok(Json(json!({
        "file_name": format!("{name}-design.toml"),
        "scene_toml": format!("# Exported by truckride explore from {}: the design's preset, scenario and overrides.\n{body}", scene.path.display()),
        "set_options": overrides.iter().map(|o| format!("--set {}", o.text())).collect::<Vec<_>>().join(" "),
    })))
}

/// `POST /api/load`: a scene file's design (its preset, scenario and `[set]`), checked on
/// the truck.
pub async fn load(
    Shared(state): Shared<Arc<State>>,
    body: Result<String, axum::extract::rejection::StringRejection>,
) -> ApiResult {
    let body =
        body.map_err(|e| ApiError::new(e.status(), format!("the scene file: {}", e.body_text())))?;
    let table: toml::Table =
        toml::from_str(&body).map_err(|e| ApiError::bad(format!("the scene file: {e}")))?;
    let preset = match table.get("preset") {
        None => None,
        Some(toml::Value::String(s)) => Some(s.clone()),
        Some(_) => return Err(ApiError::bad("the scene file: preset must be a string")),
    };
    let scenario = match table.get("scenario") {
        None => None,
        Some(toml::Value::Integer(n)) => Some(
            u32::try_from(*n)
                .map_err(|_| ApiError::bad(format!("the scene file: scenario {n}")))?,
        ),
        Some(_) => {
            return Err(ApiError::bad(
                "the scene file: scenario must be a whole number",
            ));
        }
    };
    let mut set = Vec::new();
    if let Some(t) = table.get("set") {
        let toml::Value::Table(t) = t else {
            return Err(ApiError::bad("the scene file: [set] must be a table"));
        };
        for (k, v) in t {
            let value = match v {
                toml::Value::Float(f) => *f,
                toml::Value::Integer(i) => *i as f64,
                _ => {
                    return Err(ApiError::bad(format!(
                        "the scene file: set.\"{k}\" must be a number"
                    )));
                }
            };
            set.push(format!("{k}={value}"));
        }
    }
    let truck = TruckArgs {
        truck: state.truck.clone(),
        preset: preset.clone(),
        scenario,
        set: set.clone(),
    };
    blocking(move || {
        truck.build_with_description()?;
        Ok(Json(json!({
            "preset": preset,
            "scenario": scenario,
            "set": set,
            "description": table.get("description").and_then(|d| d.as_str()),
        })))
    })
    .await
}
