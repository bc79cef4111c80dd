//! `truckride optimise`: constrained minimisation over any parameters.

use std::path::PathBuf;

use anyhow::Result;
use clap::Args;
use truckride::study::design::{Constraint, DEFAULT_OBJECTIVE, Parameter};
use truckride::study::optimise::{self, OptimiseSpec};

use super::sweep::ModelRoadArgs;
use super::{StudyOutputArgs, TruckArgs};

#[derive(Debug, Args)]
pub struct OptimiseArgs {
    /// Scene file: truck, step, rate, and the road for --road scene [default: the thesis
    /// bump, scenes/bump-10kmh.toml].
    scene: Option<PathBuf>,
    /// A parameter and its bounds, NAME.FIELD=FROM:TO (repeatable; fields set alike
    /// joined by commas: cabin_mount_front.k,cabin_mount_rear.k=20000:200000).
    #[arg(long, required = true, value_name = "NAME.FIELD=FROM:TO")]
    param: Vec<String>,
    /// Metric to minimise (see `sweep --help`).
    #[arg(long, default_value = DEFAULT_OBJECTIVE)]
    objective: String,
    /// A constraint, METRIC<=LIMIT or METRIC>=LIMIT (repeatable).
    #[arg(long, value_name = "METRIC<=LIMIT")]
    constraint: Vec<String>,
    /// Designs of the starting Sobol sample.
    #[arg(long, default_value_t = 16, value_name = "N")]
    initial_samples: usize,
    /// Most designs evaluated in all (the sample included).
    #[arg(long, default_value_t = 300, value_name = "N")]
    max_evaluations: usize,
    #[command(flatten)]
    model_road: ModelRoadArgs,
    #[command(flatten)]
    truck: TruckArgs,
    #[command(flatten)]
    out: StudyOutputArgs,
}

pub fn run(a: OptimiseArgs) -> Result<()> {
    let (scene, description) = a.truck.scene(a.scene.as_ref())?;
    let parameters = a
        .param
        .iter()
        .map(|p| Parameter::parse(p, "--param"))
        .collect::<Result<Vec<_>, _>>()?;
    let constraints = a
        .constraint
        .iter()
        .map(|c| Constraint::parse(c))
        .collect::<Result<Vec<_>, _>>()?;
    if a.initial_samples == 0 {
        anyhow::bail!(
            "--initial-samples 0: the search starts from the best of at least one design"
        );
    }
    let spec = OptimiseSpec {
        parameters,
        model: a.model_road.model(),
        road: super::sweep::road(&a.model_road)?,
        objective: a.objective.clone(),
        constraints,
        seed: a.model_road.seed,
        initial_samples: a.initial_samples,
        max_evaluations: a.max_evaluations,
    };
    let mut set = truckride::output::OutputSet::new();
    super::register_inputs(&mut set, &description, Some(&scene));
    a.out.declare(&mut set)?;
    let result = optimise::optimise(&scene, &description, &spec)?;
    super::warn(&result.header.warnings);
    a.out.finish(
        set,
        serde_json::to_value(&result)?,
        || history_csv(&result),
        |d| truckride::report::optimise::plot(&result, d),
        || truckride::report::optimise::text(&result),
    )
}

/// The search's history as CSV: one row per evaluation.
fn history_csv(r: &optimise::OptimiseResult) -> Result<Vec<u8>, csv::Error> {
    let mut w = csv::Writer::from_writer(Vec::new());
    let mut head = vec!["evaluation".to_string(), "phase".to_string()];
    head.extend(r.header.parameters.iter().map(|p| p.name.clone()));
    head.extend([
        format!("objective ({})", r.header.objective),
        "feasible".into(),
        "best_objective".into(),
        "violations".into(),
    ]);
    w.write_record(&head)?;
    let num = |v: Option<f64>| v.map_or(String::new(), |v| v.to_string());
    for s in &r.history {
        let mut row = vec![s.design.index.to_string(), s.phase.clone()];
        row.extend(
            r.header
                .parameters
                .iter()
                .map(|p| num(s.design.parameters.get(&p.name).copied())),
        );
        row.push(num(s.design.verdict.objective));
        row.push(s.design.verdict.feasible.to_string());
        row.push(num(s.best_objective));
        row.push(s.design.verdict.violations.join("; "));
        w.write_record(&row)?;
    }
    w.into_inner().map_err(|e| e.into_error().into())
}
