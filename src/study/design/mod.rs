//! Studies over any parameters of the truck: designs chosen by a grid, a Latin hypercube
//! or a Sobol sequence ([`sampling`]) over element, group or link fields
//! ([`parameter`]), each evaluated by the half truck (in the frequency domain on an ISO
//! 8608 road, or in time) or the 3D truck ([`evaluate`]), judged by an objective and
//! constraints on the run's metrics ([`metric`]), and run whole or as deterministic
//! shards whose parts merge into exactly the whole study ([`shard`]).
//!
//! A study is a header (what was studied, the base design) and its designs; its result
//! is a pure function of the two ([`assemble`]), so a merge of parts and an unsharded
//! run print the same bytes.

pub mod evaluate;
pub mod metric;
pub mod parameter;
pub mod sampling;
pub mod shard;

use std::collections::BTreeMap;

use rayon::prelude::*;
use serde::{Deserialize, Serialize};

pub use evaluate::Evaluator;
pub use metric::{Bound, Constraint, DEFAULT_OBJECTIVE, Metrics, Verdict, judge};
pub use parameter::Parameter;
pub use sampling::Sampling;
pub use shard::{MAX_PART_BYTES, MAX_SHARDS, Part, Shard, merge};

use super::StudyError;
use super::sweep::{Road, SweepModel};
use crate::scene::Scene;
use crate::vehicle::Description;

/// A study to run.
#[derive(Debug, Clone)]
pub struct StudySpec {
    /// The design variables.
    pub parameters: Vec<Parameter>,
    /// How the designs are chosen.
    pub sampling: Sampling,
    /// The model that evaluates them.
    pub model: SweepModel,
    /// The road.
    pub road: Road,
    /// The metric to minimise.
    pub objective: String,
    /// The constraints a design must meet.
    pub constraints: Vec<Constraint>,
}

/// The truck as described, evaluated like every design.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BaseDesign {
    /// Its metrics.
    pub metrics: Metrics,
    /// Its objective and constraints.
    #[serde(flatten)]
    pub verdict: Verdict,
}

/// What a study is: everything its result says besides the designs. Every shard of a
/// study makes the same header; its hash identifies the study's parts.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StudyHeader {
    /// The study (`sweep`).
    pub study: String,
    /// Scene file.
    pub scene: String,
    /// Preset.
    pub preset: String,
    /// Design scenario applied, if any.
    pub scenario: Option<u32>,
    /// Overrides every design has (the scene's and `--set`), as written.
    pub overrides: Vec<String>,
    /// `linear` or `multibody`.
    pub model: String,
    /// `frequency_domain` or `time_domain`.
    pub method: String,
    /// The road.
    pub road: String,
    /// The design variables.
    pub parameters: Vec<Parameter>,
    /// How the designs were chosen.
    pub design: Sampling,
    /// How many designs the study has.
    pub designs_total: usize,
    /// The metric minimised.
    pub objective: String,
    /// The constraints.
    pub constraints: Vec<Constraint>,
    /// The truck as described.
    pub base: BaseDesign,
    /// Input that is legal but implausible.
    pub warnings: Vec<String>,
}

/// One evaluated design.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Design {
    /// Its place in the study's design list.
    pub index: usize,
    /// Its parameter values by name.
    pub parameters: BTreeMap<String, f64>,
    /// Its metrics (empty when it failed).
    pub metrics: Metrics,
    /// Its objective and constraints.
    #[serde(flatten)]
    pub verdict: Verdict,
}

/// The result of a study.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StudyResult {
    /// What was studied.
    #[serde(flatten)]
    pub header: StudyHeader,
    /// Designs that ran (did not fail).
    pub evaluated: usize,
    /// Designs that meet every constraint.
    pub feasible: usize,
    /// The feasible design with the lowest objective (or, when none is feasible, the
    /// lowest of all, with `feasible: false`).
    pub optimum: Option<Design>,
    /// The lowest objective regardless of the constraints.
    pub unconstrained_optimum: Option<Design>,
    /// Every design, in order.
    pub designs: Vec<Design>,
}

/// A study ready to run: validated, its designs listed, its base design evaluated.
pub struct Prepared<'a> {
    /// The header every shard shares.
    pub header: StudyHeader,
    /// The designs' values, in the parameters' order.
    pub designs: Vec<Vec<f64>>,
    /// What evaluates them.
    pub evaluator: Evaluator<'a>,
}

/// Validates `spec` on `scene` (every parameter applied to the truck at both ends of its
/// range, the objective and constraints among the metrics the runs give), lists the
/// designs and evaluates the base design: all before any design runs.
pub fn prepare<'a>(
    scene: &Scene,
    description: &'a Description,
    spec: &StudySpec,
) -> Result<Prepared<'a>, StudyError> {
    let truck = scene
        .truck(description)
        .map_err(crate::run::RunError::from)?;
    parameter::check(&spec.parameters, &truck)?;
    let designs = sampling::designs(&spec.parameters, spec.sampling)?;
    let evaluator = Evaluator::new(scene, description, spec.model, &spec.road)?;
    let limit = match (spec.model, evaluator.method()) {
        (SweepModel::Linear, "frequency_domain") => super::sweep::MAX_POINTS_FREQUENCY,
        (SweepModel::Linear, _) => super::sweep::MAX_POINTS_LINEAR_TIME,
        (SweepModel::Multibody, _) => super::sweep::MAX_POINTS_MULTIBODY * 40,
    };
    if designs.len() > limit {
        return Err(StudyError::Argument(format!(
            "{} designs exceed the limit of {limit} for a {} study in the {}: choose fewer",
            designs.len(),
            spec.model_name(),
            evaluator.method().replace('_', " ")
        )));
    }
    let base_metrics = evaluator.evaluate(&[]).map_err(|e| {
        StudyError::Argument(format!(
            "the truck as described fails on this road, so no design can be judged against it: {e}"
        ))
    })?;
    metric::check_available(
        &base_metrics,
        &spec.objective,
        &spec.constraints,
        &format!(
            "the {} model in the {}",
            spec.model_name(),
            evaluator.method().replace('_', " ")
        ),
    )?;
    let verdict = judge(Ok(&base_metrics), &spec.objective, &spec.constraints);
    let header = StudyHeader {
        study: "sweep".into(),
        scene: scene.path.display().to_string(),
        preset: scene.variant.preset.clone(),
        scenario: scene.variant.scenario,
        overrides: scene.variant.overrides.iter().map(|o| o.text()).collect(),
        model: spec.model_name().into(),
        method: evaluator.method().into(),
        road: evaluator.road().to_string(),
        parameters: spec.parameters.clone(),
        design: spec.sampling,
        designs_total: designs.len(),
        objective: spec.objective.clone(),
        constraints: spec.constraints.clone(),
        base: BaseDesign {
            metrics: base_metrics,
            verdict,
        },
        warnings: truck
            .warnings
            .iter()
            .cloned()
            .chain(
                spec.parameters
                    .iter()
                    .filter(|p| p.points.is_some() && spec.sampling != Sampling::Grid)
                    .map(|p| {
                        format!(
                            "--param '{}': its N ({} points) is used only by a grid (--design grid); this study chooses its designs otherwise ({}, or the optimiser), so N is ignored",
                            p.name,
                            p.points.unwrap_or_default(),
                            spec.sampling.name()
                        )
                    }),
            )
            .collect(),
    };
    Ok(Prepared {
        header,
        designs,
        evaluator,
    })
}

impl StudySpec {
    fn model_name(&self) -> &'static str {
        match self.model {
            SweepModel::Linear => "linear",
            SweepModel::Multibody => "multibody",
        }
    }
}

impl Prepared<'_> {
    /// The hash that identifies this study's parts.
    pub fn hash(&self) -> String {
        shard::study_hash(&self.header)
    }

    /// Evaluates one design's values.
    pub fn evaluate(&self, index: usize, values: &[f64]) -> Design {
        let h = &self.header;
        let metrics = parameter::design_overrides(&h.parameters, values)
            .map_err(|e| e.to_string())
            .and_then(|o| self.evaluator.evaluate(&o));
        let verdict = judge(
            metrics.as_ref().map_err(String::as_str),
            &h.objective,
            &h.constraints,
        );
        Design {
            index,
            parameters: h
                .parameters
                .iter()
                .zip(values)
                .map(|(p, v)| (p.name.clone(), *v))
                .collect(),
            metrics: metrics.unwrap_or_default(),
            verdict,
        }
    }

    /// Runs the designs of `shard` (in parallel, with a progress bar on a terminal).
    pub fn run(&self, shard: Shard) -> Vec<Design> {
        let mine: Vec<usize> = (0..self.designs.len())
            .filter(|i| shard.holds(*i))
            .collect();
        let bar = super::progress(mine.len() as u64, "study");
        let out = mine
            .par_iter()
            .map(|&i| {
                let d = self.evaluate(i, &self.designs[i]);
                bar.inc(1);
                d
            })
            .collect();
        bar.finish_and_clear();
        out
    }
}

/// The study's result from its header and all its designs (in any order).
pub fn assemble(header: StudyHeader, mut designs: Vec<Design>) -> Result<StudyResult, StudyError> {
    designs.sort_by_key(|d| d.index);
    let complete = designs.len() == header.designs_total
        && designs.iter().enumerate().all(|(i, d)| d.index == i);
    if !complete {
        return Err(StudyError::Argument(format!(
            "the study has {} designs but {} are given (or some twice)",
            header.designs_total,
            designs.len()
        )));
    }
    let best = |feasible_only: bool| {
        designs
            .iter()
            .filter(|d| d.verdict.objective.is_some() && (!feasible_only || d.verdict.feasible))
            .min_by(|a, b| {
                a.verdict
                    .objective
                    .partial_cmp(&b.verdict.objective)
                    .unwrap_or(std::cmp::Ordering::Equal)
            })
            .cloned()
    };
    let unconstrained = best(false);
    let optimum = best(true).or_else(|| unconstrained.clone());
    Ok(StudyResult {
        evaluated: designs.iter().filter(|d| !d.metrics.is_empty()).count(),
        feasible: designs.iter().filter(|d| d.verdict.feasible).count(),
        optimum,
        unconstrained_optimum: unconstrained,
        header,
        designs,
    })
}

/// The designs as CSV: index, the parameters, objective, feasibility, every metric.
pub fn csv(result: &StudyResult) -> Result<Vec<u8>, csv::Error> {
    let metric_names: std::collections::BTreeSet<&String> = result
        .designs
        .iter()
        .flat_map(|d| d.metrics.keys())
        .collect();
    let mut w = csv::Writer::from_writer(Vec::new());
    let mut head = vec!["index".to_string()];
    head.extend(result.header.parameters.iter().map(|p| p.name.clone()));
    head.push(format!("objective ({})", result.header.objective));
    head.push("feasible".into());
    head.extend(metric_names.iter().map(|m| m.to_string()));
    head.push("violations".into());
    w.write_record(&head)?;
    let num = |v: Option<f64>| v.map_or(String::new(), |v| v.to_string());
    for d in &result.designs {
        let mut row = vec![d.index.to_string()];
        row.extend(
            result
                .header
                .parameters
                .iter()
                .map(|p| num(d.parameters.get(&p.name).copied())),
        );
        row.push(num(d.verdict.objective));
        row.push(d.verdict.feasible.to_string());
        row.extend(metric_names.iter().map(|m| num(d.metrics.get(*m).copied())));
        row.push(d.verdict.violations.join("; "));
        w.write_record(&row)?;
    }
    w.into_inner().map_err(|e| e.into_error().into())
}

/// Charts of a grid study: the objective over a one-parameter grid, or its map over a
/// two-parameter grid with each constraint's boundary and the optimum. Sampled designs
/// and grids of more parameters have no chart (their CSV holds every design).
pub fn plot(
    result: &StudyResult,
    dir: &std::path::Path,
) -> Result<Vec<crate::plot::ChartFile>, StudyError> {
    use crate::plot::{self, Boundary, Line, Mark};
    let h = &result.header;
    if h.design != Sampling::Grid {
        return Ok(Vec::new());
    }
    let axes: Vec<Vec<f64>> = h
        .parameters
        .iter()
        .map(sampling::grid_values)
        .collect::<Result<_, _>>()?;
    let value = |d: &Design| d.verdict.objective.unwrap_or(f64::NAN);
    let title = format!(
        "{} over the designs ({} model, {})",
        h.objective, h.model, h.road
    );
    let mark = result.optimum.as_ref().map(|o| {
        let at = |i: usize| o.parameters[&h.parameters[i].name];
        (o, at)
    });
    match axes.len() {
        1 => {
            let points = result
                .designs
                .iter()
                .map(|d| (d.parameters[&h.parameters[0].name], value(d)))
                .collect();
            let marks: Vec<Mark> = mark
                .iter()
                .map(|(o, at)| Mark {
                    label: format!("optimum: {}", plot::tick(at(0))),
                    at: (at(0), o.verdict.objective.unwrap_or(f64::NAN)),
                })
                .collect();
            Ok(plot::lines(
                &dir.join("study-objective"),
                &title,
                &h.parameters[0].name,
                &h.objective,
                false,
                &[Line {
                    label: h.objective.clone(),
                    points,
                    color: 0,
                    dashed: false,
                }],
                &marks,
            )?)
        }
        2 => {
            let n1 = axes[1].len();
            let at_grid = |i: usize, j: usize| &result.designs[i * n1 + j];
            let values: Vec<Vec<f64>> = (0..axes[0].len())
                .map(|i| (0..n1).map(|j| value(at_grid(i, j))).collect())
                .collect();
            let boundaries: Vec<Boundary> = h
                .constraints
                .iter()
                .enumerate()
                .map(|(k, c)| Boundary {
                    label: c.text(),
                    color: k + 1,
                    holds: (0..axes[0].len())
                        .map(|i| {
                            (0..n1)
                                .map(|j| {
                                    at_grid(i, j)
                                        .metrics
                                        .get(&c.metric)
                                        .is_some_and(|v| c.excess(*v) == 0.0)
                                })
                                .collect()
                        })
                        .collect(),
                })
                .collect();
            let marks: Vec<Mark> = mark
                .iter()
                .map(|(o, at)| Mark {
                    label: format!(
                        "optimum: {} {}, {} {}",
                        h.parameters[0].name,
                        plot::tick(at(0)),
                        h.parameters[1].name,
                        plot::tick(at(1))
                    ) + if o.verdict.feasible {
                        ""
                    } else {
                        " (no feasible design)"
                    },
                    at: (at(0), at(1)),
                })
                .collect();
            Ok(plot::map(
                &dir.join("study-map"),
                &title,
                &h.parameters[0].name,
                &h.parameters[1].name,
                &axes[0],
                &axes[1],
                &values,
                &boundaries,
                &marks,
            )?)
        }
        _ => Ok(Vec::new()),
    }
}

/// The result as a person reads it.
pub fn text(r: &StudyResult) -> String {
    use std::fmt::Write as _;
    let h = &r.header;
    let mut s = String::new();
    let _ = writeln!(
        s,
        "Study of {} ({} design, {} designs), {} model, {}, {}",
        h.parameters
            .iter()
            .map(|p| format!("{} {}..{}", p.name, p.from, p.to))
            .collect::<Vec<_>>()
            .join(", "),
        h.design.name(),
        h.designs_total,
        h.model,
        h.method.replace('_', " "),
        h.road
    );
    let _ = writeln!(
        s,
        "objective: minimise {}; constraints: {}",
        h.objective,
        Constraint::list(&h.constraints)
    );
    let _ = writeln!(
        s,
        "designs evaluated: {} of {}, feasible: {}",
        r.evaluated, h.designs_total, r.feasible
    );
    // Why designs failed, where they did (the first few; every one is in the JSON).
    let failed: Vec<&Design> = r
        .designs
        .iter()
        .filter(|d| d.verdict.objective.is_none())
        .collect();
    const SHOWN: usize = 5;
    for d in failed.iter().take(SHOWN) {
        let _ = writeln!(
            s,
            "  design {} failed: {}",
            d.parameters
                .iter()
                .map(|(k, v)| format!("{k} = {}", crate::plot::tick(*v)))
                .collect::<Vec<_>>()
                .join(", "),
            d.verdict
                .violations
                .iter()
                .map(|v| v.trim_start_matches("failed: "))
                .collect::<Vec<_>>()
                .join("; ")
        );
    }
    if failed.len() > SHOWN {
        let _ = writeln!(
            s,
            "  and {} more designs failed (each with its reason in --json)",
            failed.len() - SHOWN
        );
    }
    let fmt = |v: Option<f64>| v.map_or("-".to_string(), |v| format!("{v:.5}"));
    let _ = writeln!(
        s,
        "base design: {} {}",
        h.objective,
        fmt(h.base.verdict.objective)
    );
    for (name, d) in [
        ("optimum", &r.optimum),
        ("unconstrained optimum", &r.unconstrained_optimum),
    ] {
        if let Some(d) = d {
            let _ = writeln!(
                s,
                "{name}: {} -> {} {}{}{}",
                d.parameters
                    .iter()
                    .map(|(k, v)| format!("{k} = {}", crate::plot::tick(*v)))
                    .collect::<Vec<_>>()
                    .join(", "),
                h.objective,
                fmt(d.verdict.objective),
                match (d.verdict.objective, h.base.verdict.objective) {
                    (Some(a), Some(b)) =>
                        format!(" ({:+.1}% against the base)", super::change_percent(a, b)),
                    _ => String::new(),
                },
                if d.verdict.feasible || name != "optimum" {
                    String::new()
                } else {
                    format!(
                        " (violates the constraints: no design meets them: {})",
                        d.verdict.violations.join("; ")
                    )
                }
            );
        }
    }
    s
}
