//! `truckride scenarios`: the twelve design scenarios of Table 4.3 through the models.

use std::path::PathBuf;

use anyhow::{Result, bail};
use clap::Args;
use truckride::scene::{ModelKind, Scene};
use truckride::study::scenarios::{self, ScenarioRow};

use super::{StudyOutputArgs, TruckArgs};

#[derive(Debug, Args)]
pub struct ScenariosArgs {
    /// Scene file [default: the thesis bump, scenes/bump-10kmh.toml].
    scene: Option<PathBuf>,
    /// Models to run, comma-separated.
    #[arg(long, value_delimiter = ',', default_value = "linear,multibody")]
    models: Vec<String>,
    /// Only these scenarios (comma-separated; scenario 1, the reference, always runs).
    #[arg(long, value_delimiter = ',', value_name = "N,N,...")]
    only: Vec<u32>,
    #[command(flatten)]
    truck: TruckArgs,
    #[command(flatten)]
    out: StudyOutputArgs,
}

fn parse_models(names: &[String]) -> Result<Vec<ModelKind>> {
    let mut models = Vec::new();
    for n in names {
        let m = match n.trim() {
            "linear" => ModelKind::Linear,
            "multibody" => ModelKind::Multibody,
            other => bail!(
                "--models: unknown model '{other}'; use linear, multibody or both, comma-separated"
            ),
        };
        if !models.contains(&m) {
            models.push(m);
        }
    }
    if models.is_empty() {
        bail!("--models: name at least one model (linear, multibody)");
    }
    Ok(models)
}

pub fn run(a: ScenariosArgs) -> Result<()> {
    if a.truck.scenario.is_some() {
        bail!("--scenario has no meaning here: every scenario is run (choose some with --only)");
    }
    let models = parse_models(&a.models)?;
    let (scene, description) = a.truck.scene(a.scene.as_ref())?;
    super::warn(description.warnings());
    let mut set = truckride::output::OutputSet::new();
    super::register_inputs(&mut set, &description, Some(&scene));
    a.out.declare(&mut set)?;
    let result = scenarios::run(&scene, &description, &models, &a.only)?;
    a.out.finish(
        set,
        serde_json::json!({
            "scene": scene.path.display().to_string(),
            "description": scene.description,
            "scenarios": result,
        }),
        || scenarios::csv(&result),
        |d| scenarios::plot(&result, d),
        || table(&scene, &result),
    )
}

fn table(scene: &Scene, rows: &[ScenarioRow]) -> String {
    use std::fmt::Write as _;
    let mut s = String::new();
    let _ = writeln!(
        s,
        "Design scenarios (Table 4.3) on {} ({})",
        scene.description,
        scene.path.display()
    );
    let models: Vec<String> = rows
        .first()
        .map(|r| r.models.keys().cloned().collect())
        .unwrap_or_default();
    let _ = write!(
        s,
        "{:>3} {:>7} {:>7} {:>7} {:>7} {:>6} {:>6}",
        "#", "k5 kN/m", "k6 kN/m", "c5 Ns/m", "c6 Ns/m", "seat Hz", "peak T"
    );
    for m in &models {
        let _ = write!(s, " | {m:^52}");
    }
    let _ = writeln!(s);
    let _ = write!(s, "{:51}", "");
    for _ in &models {
        let _ = write!(
            s,
            " | {:>6} {:>6} {:>6} {:>6} {:>6} {:>6} {:>6}",
            "rms", "change", "a_w", "VDV", "MTVV", "mnt mm", "tyre %"
        );
    }
    let _ = writeln!(s);
    let opt = |v: Option<f64>, p: usize| v.map_or("-".to_string(), |v| format!("{v:.p$}"));
    for r in rows {
        let _ = write!(
            s,
            "{:>3} {:>7.0} {:>7.0} {:>7.0} {:>7.0} {:>6}  {:>6.3}",
            r.scenario,
            r.k5 / 1e3,
            r.k6 / 1e3,
            r.c5,
            r.c6,
            opt(r.seat_damped_hz, 3),
            r.peak_transmissibility
        );
        for m in &models {
            let x = &r.models[m];
            let _ = write!(
                s,
                " | {:>6.3} {:>5.1}% {:>6} {:>6} {:>6} {:>6.1} {:>6.1}",
                x.rms_m_s2,
                x.rms_change_percent,
                opt(x.a_w_m_s2, 3),
                opt(x.vdv_m_s1_75, 3),
                opt(x.mtvv_m_s2, 3),
                x.max_cabin_mount_travel_m * 1e3,
                x.tyre_load_variation * 100.0
            );
        }
        let _ = writeln!(s);
    }
    let _ = writeln!(
        s,
        "rms: seat r.m.s. acceleration, m/s^2 (Table 5.2); change against scenario 1; a_w, MTVV in m/s^2 and VDV in m/s^1.75 (ISO 2631-1, Wk);\nmnt: largest cabin-mount travel; tyre: largest r.m.s. dynamic tyre load over static load; peak T: seat/axle transmissibility peak"
    );
    for m in &models {
        if let Some(best) = rows
            .iter()
            .min_by(|a, b| a.models[m].rms_m_s2.total_cmp(&b.models[m].rms_m_s2))
        {
            let _ = writeln!(s, "lowest seat r.m.s. ({m}): scenario {}", best.scenario);
        }
    }
    s
}
