//! Constrained minimisation over any parameters of the truck: a Sobol sample of the
//! parameters' box (seeded) finds a start, then Nelder-Mead (argmin) searches from the
//! best design, restarted with a simplex half the size each time it settles, until a
//! restart no longer improves or the evaluation budget is spent. The search works on the
//! parameters scaled to [0, 1], the bounds and the constraints as an extreme barrier:
//! a design outside the box or failing is worse than any infeasible one, an infeasible
//! one worse than any feasible one, and among infeasible designs the smaller relative
//! excess over the limits is better, which leads the simplex back to the feasible set.
//! The optimum is then confirmed by a full run in time (on an ISO road: a realisation
//! of it, as the sweep's cross-check does).

use std::sync::Mutex;

use argmin::core::{CostFunction, Executor};
use argmin::solver::neldermead::NelderMead;
use serde::Serialize;

use super::StudyError;
use super::design::{self, Constraint, Design, Prepared, Sampling, Shard, StudyHeader, StudySpec};
use super::sweep::{Road, SweepModel};
use crate::scene::Scene;
use crate::vehicle::Description;

/// Cost of a design outside the parameters' box (not run).
const OUTSIDE: f64 = 1e15;
/// Cost of a design that failed.
const FAILED: f64 = 1e12;
/// Cost of an infeasible design, times one plus its relative excess.
const INFEASIBLE: f64 = 1e9;
/// First simplex edge, as a fraction of each parameter's range.
const FIRST_STEP: f64 = 0.1;
/// Smallest simplex edge a restart uses.
const SMALLEST_STEP: f64 = 1e-4;

/// An optimisation to run.
#[derive(Debug, Clone)]
pub struct OptimiseSpec {
    /// The parameters with their bounds (`FROM:TO`).
    pub parameters: Vec<design::Parameter>,
    /// The model.
    pub model: SweepModel,
    /// The road.
    pub road: Road,
    /// The metric minimised.
    pub objective: String,
    /// The constraints.
    pub constraints: Vec<Constraint>,
    /// Seed of the starting sample.
    pub seed: u64,
    /// Designs of the starting Sobol sample.
    pub initial_samples: usize,
    /// Most designs evaluated in all.
    pub max_evaluations: usize,
}

/// The confirmation of the optimum by a full run in time.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Confirmation {
    /// What ran: the road and its length.
    pub run: String,
    /// The objective the run gives.
    pub objective: Option<f64>,
    /// Its difference from the optimiser's value, %.
    pub difference_percent: Option<f64>,
    /// Whether the run meets every constraint.
    pub feasible: bool,
    /// What it does not meet.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub violations: Vec<String>,
}

/// The best design found.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct OptimumDesign {
    /// `{"NAME.FIELD": value}`.
    pub parameters: std::collections::BTreeMap<String, f64>,
    /// The objective there.
    pub objective: f64,
    /// Whether it meets every constraint.
    pub feasible: bool,
    /// Which evaluation found it.
    pub evaluation: usize,
    /// Its metrics.
    pub metrics: design::Metrics,
    /// What it does not meet.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub violations: Vec<String>,
    /// Change of the objective against the truck as described, %.
    pub change_percent: Option<f64>,
}

/// One evaluation of the search.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Step {
    /// The design.
    #[serde(flatten)]
    pub design: Design,
    /// `sample` (the starting Sobol sample) or `nelder_mead` (with its restart).
    pub phase: String,
    /// The lowest feasible objective so far.
    pub best_objective: Option<f64>,
}

/// The result of an optimisation.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct OptimiseResult {
    /// What was optimised (its `design` is the starting sample).
    #[serde(flatten)]
    pub header: StudyHeader,
    /// `nelder_mead`.
    pub method: &'static str,
    /// Seed of the starting sample.
    pub seed: u64,
    /// The best design.
    pub optimum: Option<OptimumDesign>,
    /// Designs evaluated.
    pub evaluations: usize,
    /// Why the search stopped.
    pub stopped: String,
    /// Nelder-Mead restarts made.
    pub restarts: usize,
    /// The optimum run in full.
    pub confirmation: Option<Confirmation>,
    /// Every evaluation in order.
    pub history: Vec<Step>,
}

/// The search's cost of a design: its objective when feasible, else a barrier.
pub fn barrier_cost(d: &Design) -> f64 {
    match d.verdict.objective {
        None => FAILED,
        Some(o) if d.verdict.feasible => o,
        Some(_) => INFEASIBLE * (1.0 + d.verdict.excess.min(1e5)),
    }
}

/// How a search ended.
#[derive(Debug, Clone, PartialEq)]
pub struct SearchOutcome {
    /// The best point found, in the unit box.
    pub best: Vec<f64>,
    /// Its cost.
    pub best_cost: f64,
    /// Costs evaluated, the starting points included.
    pub evaluations: usize,
    /// Nelder-Mead runs made.
    pub restarts: usize,
    /// Why it stopped.
    pub stopped: String,
}

/// A cost of a point in the unit box and the restart that asks for it.
type CostOf<'f> = &'f mut dyn FnMut(&[f64], usize) -> f64;

/// A cost function in the unit box with an evaluation budget, for argmin.
struct Bounded<'f> {
    cost: Mutex<CostOf<'f>>,
    evaluations: Mutex<usize>,
    best: Mutex<(Vec<f64>, f64)>,
    budget: usize,
    restart: Mutex<usize>,
}

const BUDGET_SPENT: &str = "the evaluation budget is spent";

impl CostFunction for &Bounded<'_> {
    type Param = Vec<f64>;
    type Output = f64;

    fn cost(&self, u: &Vec<f64>) -> Result<f64, argmin::core::Error> {
        let outside: f64 = u.iter().map(|x| (-x).max(x - 1.0).max(0.0)).sum();
        if outside > 0.0 {
            return Ok(OUTSIDE * (1.0 + outside));
        }
        let lock = || anyhow::anyhow!("a search's state was poisoned by a panic");
        let mut n = self.evaluations.lock().map_err(|_| lock())?;
        if *n >= self.budget {
            return Err(anyhow::anyhow!(BUDGET_SPENT));
        }
        let restart = *self.restart.lock().map_err(|_| lock())?;
        let c = (self.cost.lock().map_err(|_| lock())?)(u, restart);
        *n += 1;
        let mut best = self.best.lock().map_err(|_| lock())?;
        if c < best.1 {
            *best = (u.clone(), c);
        }
        Ok(c)
    }
}

/// Minimises `cost` over the unit box `[0, 1]^dimensions`: Nelder-Mead from the best of
/// `start` (points already evaluated, with their costs), restarted from the best point
/// with a simplex edge halved while a restart does not improve (doubled, up to the
/// first, when it does), until a restart with the smallest edge finds nothing better or
/// `budget` costs (the start included) are spent. `cost` gets the point and the
/// restart's number; points outside the box are never passed to it.
pub fn search(
    dimensions: usize,
    start: &[(Vec<f64>, f64)],
    budget: usize,
    cost: &mut dyn FnMut(&[f64], usize) -> f64,
) -> Result<SearchOutcome, StudyError> {
    let best_start = start
        .iter()
        .min_by(|a, b| a.1.partial_cmp(&b.1).unwrap_or(std::cmp::Ordering::Equal))
        .cloned()
        .ok_or_else(|| StudyError::Argument("the search has no point to start from".into()))?;
    let problem = Bounded {
        cost: Mutex::new(cost),
        evaluations: Mutex::new(start.len()),
        best: Mutex::new(best_start),
        budget,
        restart: Mutex::new(0),
    };
    let poisoned = || StudyError::Argument("a search's state was poisoned by a panic".into());
    let mut step = FIRST_STEP;
    let mut restarts = 0;
    let stopped = loop {
        let (x0, before) = problem.best.lock().map_err(|_| poisoned())?.clone();
        *problem.restart.lock().map_err(|_| poisoned())? = restarts;
        let mut simplex = vec![x0.clone()];
        for i in 0..dimensions {
            let mut v = x0.clone();
            v[i] = if v[i] + step <= 1.0 {
                v[i] + step
            } else {
                v[i] - step
            };
            simplex.push(v);
        }
        let tolerance = 1e-9 * before.abs().max(1e-12);
        let solver = NelderMead::new(simplex)
            .with_sd_tolerance(tolerance)
            .map_err(|e| StudyError::Argument(format!("Nelder-Mead: {e}")))?;
        let outcome = Executor::new(&problem, solver)
            .configure(|s| s.max_iters(budget as u64 * 4))
            .run();
        restarts += 1;
        if let Err(e) = outcome {
            if e.to_string() == BUDGET_SPENT {
                break format!("evaluation budget ({budget}) spent");
            }
            return Err(StudyError::Argument(format!("Nelder-Mead: {e}")));
        }
        let after = problem.best.lock().map_err(|_| poisoned())?.1;
        let improved = after < before - tolerance;
        if !improved && step <= SMALLEST_STEP {
            break "converged: a restart with the smallest simplex found nothing better".into();
        }
        step = if improved {
            FIRST_STEP.min(step * 2.0)
        } else {
            (step * 0.5).max(SMALLEST_STEP)
        };
    };
    let (best, best_cost) = problem.best.into_inner().map_err(|_| poisoned())?;
    let evaluations = problem.evaluations.into_inner().map_err(|_| poisoned())?;
    Ok(SearchOutcome {
        best,
        best_cost,
        evaluations,
        restarts,
        stopped,
    })
}

/// Minimises the objective under the constraints.
pub fn optimise(
    scene: &Scene,
    description: &Description,
    spec: &OptimiseSpec,
) -> Result<OptimiseResult, StudyError> {
    let d = spec.parameters.len();
    if spec.max_evaluations < spec.initial_samples + d + 1 {
        return Err(StudyError::Argument(format!(
            "--max-evaluations {}: needs at least the starting sample ({}) and a simplex ({})",
            spec.max_evaluations,
            spec.initial_samples,
            d + 1
        )));
    }
    let study = StudySpec {
        parameters: spec.parameters.clone(),
        sampling: Sampling::Sobol {
            samples: spec.initial_samples,
            seed: spec.seed,
        },
        model: spec.model,
        road: spec.road.clone(),
        objective: spec.objective.clone(),
        constraints: spec.constraints.clone(),
    };
    let prepared = design::prepare(scene, description, &study)?;
    let parameters = &prepared.header.parameters;
    let unit = |d: &Design| -> Vec<f64> {
        parameters
            .iter()
            .map(|p| p.fraction(d.parameters[&p.name]))
            .collect()
    };
    let mut log: Vec<(Design, f64, String)> = prepared
        .run(Shard::WHOLE)
        .into_iter()
        .map(|d| {
            let c = barrier_cost(&d);
            (d, c, "sample".to_string())
        })
        .collect();
    let start: Vec<(Vec<f64>, f64)> = log.iter().map(|(d, c, _)| (unit(d), *c)).collect();
    let bar = super::progress(spec.max_evaluations as u64, "optimise");
    bar.set_position(log.len() as u64);
    let outcome = search(d, &start, spec.max_evaluations, &mut |u, restart| {
        let values: Vec<f64> = parameters.iter().zip(u).map(|(p, x)| p.at(*x)).collect();
        let design = prepared.evaluate(log.len(), &values);
        let c = barrier_cost(&design);
        log.push((design, c, format!("nelder_mead (restart {restart})")));
        bar.inc(1);
        c
    })?;
    bar.finish_and_clear();
    let mut best_feasible: Option<f64> = None;
    let history: Vec<Step> = log
        .iter()
        .map(|(d, _, phase)| {
            if d.verdict.feasible
                && let Some(o) = d.verdict.objective
            {
                best_feasible = Some(best_feasible.map_or(o, |b| b.min(o)));
            }
            Step {
                design: d.clone(),
                phase: phase.clone(),
                best_objective: best_feasible,
            }
        })
        .collect();
    let base = prepared.header.base.verdict.objective;
    let optimum = log
        .iter()
        .min_by(|a, b| a.1.partial_cmp(&b.1).unwrap_or(std::cmp::Ordering::Equal))
        .filter(|(d, _, _)| d.verdict.objective.is_some())
        .map(|(d, _, _)| OptimumDesign {
            parameters: d.parameters.clone(),
            objective: d.verdict.objective.unwrap_or(f64::NAN),
            feasible: d.verdict.feasible,
            evaluation: d.index,
            metrics: d.metrics.clone(),
            violations: d.verdict.violations.clone(),
            change_percent: base
                .zip(d.verdict.objective)
                .map(|(b, o)| super::change_percent(o, b)),
        });
    let confirmation = match &optimum {
        Some(o) => Some(confirm(scene, description, spec, &prepared, o)?),
        None => None,
    };
    Ok(OptimiseResult {
        header: prepared.header.clone(),
        method: "nelder_mead",
        seed: spec.seed,
        optimum,
        evaluations: log.len(),
        stopped: outcome.stopped,
        restarts: outcome.restarts,
        confirmation,
        history,
    })
}

/// Runs the optimum in full, in time: the scene as it is, or on an ISO road a
/// realisation of it (`duration_s`, seed), by the study's model.
fn confirm(
    scene: &Scene,
    description: &Description,
    spec: &OptimiseSpec,
    prepared: &Prepared,
    optimum: &OptimumDesign,
) -> Result<Confirmation, StudyError> {
    let (run_scene, run) = match prepared.evaluator.iso_road() {
        Some(r) => (
            r.scene(scene, r.duration_s)?,
            format!("{} in time, {} s, seed {}", r.label(), r.duration_s, r.seed),
        ),
        None => (
            prepared.evaluator.scene().clone(),
            format!("{} in time, in full", prepared.header.road),
        ),
    };
    let evaluator = design::Evaluator::new(&run_scene, description, spec.model, &Road::Scene)?;
    let values: Vec<f64> = spec
        .parameters
        .iter()
        .map(|p| optimum.parameters[&p.name])
        .collect();
    let overrides = design::parameter::design_overrides(&spec.parameters, &values)?;
    let metrics = evaluator.evaluate(&overrides);
    let v = design::judge(
        metrics.as_ref().map_err(String::as_str),
        &spec.objective,
        &spec.constraints,
    );
    Ok(Confirmation {
        run,
        difference_percent: v
            .objective
            .map(|o| super::change_percent(o, optimum.objective)),
        objective: v.objective,
        feasible: v.feasible,
        violations: v.violations,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Rosenbrock's valley mapped onto the unit box: minimum 0 at u = (0.75, 0.75).
    fn rosenbrock(u: &[f64]) -> f64 {
        let (x, y) = (4.0 * u[0] - 2.0, 4.0 * u[1] - 2.0);
        (1.0 - x).powi(2) + 100.0 * (y - x * x).powi(2)
    }

    fn start(f: &dyn Fn(&[f64]) -> f64, d: usize) -> Vec<(Vec<f64>, f64)> {
        design::sampling::sobol(d, 8, 1)
            .unwrap()
            .into_iter()
            .map(|u| {
                let c = f(&u);
                (u, c)
            })
            .collect()
    }

    #[test]
    fn the_search_finds_the_minimum_of_rosenbrocks_valley() {
        let mut n = 0;
        let out = search(2, &start(&rosenbrock, 2), 2000, &mut |u, _| {
            n += 1;
            rosenbrock(u)
        })
        .unwrap();
        assert!(out.best_cost < 1e-8, "{out:?}");
        assert!((out.best[0] - 0.75).abs() < 1e-4 && (out.best[1] - 0.75).abs() < 1e-4);
        assert_eq!(out.evaluations, n + 8);
        assert!(out.evaluations <= 2000);
    }

    #[test]
    fn the_search_finds_a_minimum_on_a_constraint_boundary_and_at_a_bound() {
        // (u - 0.2)^2 + (v - 0.2)^2 with u + v >= 1: the optimum is (0.5, 0.5) on the
        // boundary, reached through the barrier cost as a design's would be.
        let f = |u: &[f64]| {
            let objective = (u[0] - 0.2).powi(2) + (u[1] - 0.2).powi(2);
            let excess = (1.0 - u[0] - u[1]).max(0.0);
            if excess > 0.0 {
                INFEASIBLE * (1.0 + excess)
            } else {
                objective
            }
        };
        let out = search(2, &start(&f, 2), 3000, &mut |u, _| f(u)).unwrap();
        assert!(
            (out.best[0] - 0.5).abs() < 2e-3 && (out.best[1] - 0.5).abs() < 2e-3,
            "{out:?}"
        );
        assert!((out.best_cost - 0.18).abs() < 1e-3);
        // A minimum outside the box is found at its bound.
        let g = |u: &[f64]| (u[0] + 0.5).powi(2) + (u[1] - 0.3).powi(2);
        let out = search(2, &start(&g, 2), 3000, &mut |u, _| g(u)).unwrap();
        assert!(
            out.best[0] < 1e-3 && (out.best[1] - 0.3).abs() < 1e-3,
            "{out:?}"
        );
    }

    #[test]
    fn the_search_stops_at_its_budget() {
        let out = search(2, &start(&rosenbrock, 2), 40, &mut |u, _| rosenbrock(u)).unwrap();
        assert_eq!(out.evaluations, 40);
        assert!(out.stopped.contains("budget"), "{}", out.stopped);
    }
}
