//! An optimisation as a person reads it: its text, and the chart of its search (the
//! objective of every feasible evaluation and the best so far).

use crate::study::StudyError;
use crate::study::design::{Constraint, Sampling};
use crate::study::optimise::OptimiseResult;

/// The search's chart: the objective of every feasible evaluation and the best so far.
pub fn plot(
    r: &OptimiseResult,
    dir: &std::path::Path,
) -> Result<Vec<crate::plot::ChartFile>, StudyError> {
    use crate::plot::{self, Line, Mark};
    let feasible: Vec<(f64, f64)> = r
        .history
        .iter()
        .filter(|s| s.design.verdict.feasible)
        .filter_map(|s| {
            s.design
                .verdict
                .objective
                .map(|o| (s.design.index as f64, o))
        })
        .collect();
    let best: Vec<(f64, f64)> = r
        .history
        .iter()
        .filter_map(|s| s.best_objective.map(|b| (s.design.index as f64, b)))
        .collect();
    let marks: Vec<Mark> = r
        .optimum
        .iter()
        .map(|o| Mark {
            label: format!("optimum: {} {:.5}", r.header.objective, o.objective),
            at: (o.evaluation as f64, o.objective),
        })
        .collect();
    Ok(plot::lines(
        &dir.join("optimise-history"),
        &format!(
            "Search for the lowest {} ({} model, {})",
            r.header.objective, r.header.model, r.header.road
        ),
        "evaluation",
        &r.header.objective,
        false,
        &[
            Line {
                label: "feasible designs evaluated".into(),
                points: feasible,
                color: 0,
                dashed: true,
            },
            Line {
                label: "best so far".into(),
                points: best,
                color: 1,
                dashed: false,
            },
        ],
        &marks,
    )?)
}

/// The result as a person reads it.
pub fn text(r: &OptimiseResult) -> String {
    use std::fmt::Write as _;
    let mut s = String::new();
    let h = &r.header;
    let _ = writeln!(
        s,
        "Minimise {} over {} ({} model, {}, {})",
        h.objective,
        h.parameters
            .iter()
            .map(|p| format!("{} {}..{}", p.name, p.from, p.to))
            .collect::<Vec<_>>()
            .join(", "),
        h.model,
        h.method.replace('_', " "),
        h.road
    );
    let _ = writeln!(s, "constraints: {}", Constraint::list(&h.constraints));
    let _ = writeln!(
        s,
        "{} evaluations ({} from a Sobol sample, seed {}), {} Nelder-Mead restarts; stopped: {}",
        r.evaluations,
        match h.design {
            Sampling::Sobol { samples, .. } => samples,
            _ => 0,
        },
        r.seed,
        r.restarts,
        r.stopped
    );
    if let Some(b) = h.base.verdict.objective {
        let _ = writeln!(s, "base design: {} {b:.5}", h.objective);
    }
    match &r.optimum {
        Some(o) => {
            let _ = writeln!(
                s,
                "optimum (evaluation {}): {} -> {} {:.5}{}{}",
                o.evaluation,
                o.parameters
                    .iter()
                    .map(|(k, v)| format!("{k} = {v:.6}"))
                    .collect::<Vec<_>>()
                    .join(", "),
                h.objective,
                o.objective,
                o.change_percent
                    .map_or(String::new(), |c| format!(" ({c:+.1}% against the base)")),
                if o.feasible {
                    String::new()
                } else {
                    format!(" (infeasible: {})", o.violations.join("; "))
                }
            );
        }
        None => {
            let _ = writeln!(s, "no design could be evaluated");
        }
    }
    if let Some(c) = &r.confirmation {
        let _ = writeln!(
            s,
            "confirmed by a full run ({}): {} {}{}",
            c.run,
            h.objective,
            c.objective.map_or("-".into(), |o| format!("{o:.5}")),
            c.difference_percent
                .map_or(String::new(), |d| format!(" ({d:+.2}% against the search)"))
        );
    }
    s
}
