//! A drive-file iteration as a person reads it: the table of each iteration's error per
//! channel, and its charts (the error per iteration against the tolerance; each target
//! against what was achieved, two seconds from the record's middle).

use std::fmt::Write as _;
use std::path::Path;

use crate::plot::{self, ChartFile, Line};
use crate::study::StudyError;
use crate::study::iteration::{IterationReport, Target};

fn truncate(s: &str, n: usize) -> String {
    if s.len() <= n {
        s.to_string()
    } else {
        format!("..{}", &s[s.len() - (n - 2)..])
    }
}

/// The table of each iteration's r.m.s. error (and peak error) per channel, and why it
/// stopped.
pub fn table(report: &IterationReport, target: &Target) -> String {
    let mut s = String::new();
    let names: Vec<&String> = target.channels.iter().map(|c| &c.0).collect();
    let mut header = format!("  {:>9}", "iteration");
    for n in &names {
        header += &format!(" {:>24}", truncate(n, 24));
    }
    let _ = writeln!(s, "{header}");
    let _ = writeln!(s, "  {:>9} r.m.s. error % (peak error)", "");
    for it in &report.iterations {
        let mut row = format!("  {:>9}", it.iteration);
        for n in &names {
            let e = &it.channels[*n];
            row += &format!(
                " {:>24}",
                format!("{:.2} ({:.3})", 100.0 * e.rms_error_ratio, e.peak_error)
            );
        }
        let _ = writeln!(s, "{row}");
    }
    let _ = writeln!(
        s,
        "{}: {}",
        if report.converged {
            "converged"
        } else {
            "not converged"
        },
        report.stop_reason
    );
    s
}

/// The error per iteration of each channel, with the tolerance.
fn error_chart(
    dir: &Path,
    report: &IterationReport,
    target: &Target,
) -> Result<Vec<ChartFile>, StudyError> {
    let lines: Vec<Line> = target
        .channels
        .iter()
        .enumerate()
        .map(|(k, (name, _))| Line {
            label: name.clone(),
            points: report
                .iterations
                .iter()
                .map(|it| {
                    (
                        it.iteration as f64,
                        100.0 * it.channels[name].rms_error_ratio,
                    )
                })
                .collect(),
            color: k,
            dashed: false,
        })
        .chain(std::iter::once(Line {
            label: format!("tolerance {:.1} %", 100.0 * report.tolerance),
            points: vec![
                (1.0, 100.0 * report.tolerance),
                (
                    report.iterations.len().max(2) as f64,
                    100.0 * report.tolerance,
                ),
            ],
            color: 7,
            dashed: true,
        }))
        .collect();
    Ok(plot::lines(
        &dir.join("iteration_error"),
        "Drive-file iteration: r.m.s. error per channel",
        "iteration",
        "r.m.s. error, % of the target's",
        false,
        &lines,
        &[],
    )?)
}

/// The charts of an iteration into `dir`: the error per iteration, and each target
/// against what the final drive achieved (`achieved`, by channel name).
pub fn charts(
    dir: &Path,
    report: &IterationReport,
    target: &Target,
    achieved: &crate::series::Series,
) -> Result<Vec<ChartFile>, StudyError> {
    let mut charts = error_chart(dir, report, target)?;
    for (k, (name, values)) in target.channels.iter().enumerate() {
        let Some(r) = achieved.get(name) else {
            continue;
        };
        // Two seconds from the record's middle: readable.
        let width = ((2.0 / target.step_s) as usize).min(values.len());
        let first = (values.len() - width) / 2;
        let line = |label: &str, v: &[f64], color: usize| Line {
            label: label.to_string(),
            points: (first..first + width)
                .map(|i| (i as f64 * target.step_s, v[i]))
                .collect(),
            color,
            dashed: false,
        };
        charts.extend(plot::lines(
            &dir.join(format!("target_{}", name.replace('.', "_"))),
            &format!("{name}: target against achieved"),
            "time, s",
            &format!("{name} ({})", crate::series::unit_of(name)),
            false,
            &[line("target", values, 7), line("achieved", r, k % 7)],
            &[],
        )?);
    }
    Ok(charts)
}
