//! `truckride comfort`: ISO 2631-1 evaluation of measured accelerations from a CSV file.

use std::path::PathBuf;

use anyhow::{Result, bail};
use clap::Args;
use truckride::comfort::{ChannelSpec, MeasuredInput, Weighting, axis_of, describe, evaluate_csv};

use super::print_json;

#[derive(Debug, Args)]
pub struct ComfortArgs {
    /// CSV file with a header row.
    file: PathBuf,
    /// Name of the time column, s.
    #[arg(long, default_value = "t")]
    time_column: String,
    /// Sample rate, Hz, for a file without a time column.
    #[arg(long, value_name = "HZ")]
    rate: Option<f64>,
    /// A column to evaluate, m/s^2 (repeatable; default: every column but time).
    #[arg(long = "column", value_name = "NAME")]
    columns: Vec<String>,
    /// Weighting per column: wk, wd, wf, wc, we, wj, in the order of --column, or
    /// NAME=WEIGHTING (default: Wk for a name like z, Wd for x and y).
    #[arg(long = "weighting", value_name = "W|NAME=W")]
    weightings: Vec<String>,
    /// Cabin-floor column for SEAT (ISO 10326-1): paired with the channel of the same
    /// axis (floor_z with az), else the first, and weighted as that channel.
    #[arg(long, value_name = "NAME")]
    floor_column: Option<String>,
    /// Print JSON.
    #[arg(long)]
    json: bool,
}

fn parse_weighting(text: &str) -> Result<Weighting> {
    Weighting::parse(text)
        .ok_or_else(|| anyhow::anyhow!("--weighting '{text}': not one of wk, wd, wf, wc, we, wj"))
}

fn channels(a: &ComfortArgs) -> Result<Vec<ChannelSpec>> {
    let mut named = Vec::new();
    let mut positional = Vec::new();
    for w in &a.weightings {
        match w.split_once('=') {
            Some((name, w)) => named.push((name.trim().to_string(), parse_weighting(w)?)),
            None => positional.push(parse_weighting(w)?),
        }
    }
    if a.columns.is_empty() {
        if !a.weightings.is_empty() {
            bail!("--weighting needs --column to say which channel it weights");
        }
        return Ok(Vec::new());
    }
    if positional.len() > a.columns.len() {
        bail!(
            "{} --weighting values for {} --column",
            positional.len(),
            a.columns.len()
        );
    }
    for (name, _) in &named {
        if !a.columns.contains(name) {
            bail!("--weighting {name}=...: '{name}' is not a --column");
        }
    }
    a.columns
        .iter()
        .enumerate()
        .map(|(i, c)| {
            let axis = axis_of(c);
            let weighting = named
                .iter()
                .find(|(n, _)| n == c)
                .map(|(_, w)| *w)
                .or_else(|| positional.get(i).copied())
                .or_else(|| axis.map(|ax| ax.seat_weighting()));
            let Some(weighting) = weighting else {
                bail!("column '{c}': cannot tell its axis from its name; give --weighting");
            };
            Ok(ChannelSpec {
                column: c.clone(),
                weighting,
                axis,
            })
        })
        .collect()
}

pub fn run(a: ComfortArgs) -> Result<()> {
    let input = MeasuredInput {
        path: a.file.clone(),
        time_column: a.time_column.clone(),
        rate_hz: a.rate,
        channels: channels(&a)?,
        floor_column: a.floor_column.clone(),
    };
    let report = evaluate_csv(&input)?;
    super::warn(&report.warnings);
    if a.json {
        return print_json(&report);
    }
    outln!(
        "{}: {} samples at {:.1} Hz ({:.1} s)",
        report.file,
        report.samples,
        report.sample_rate_hz,
        report.duration_s
    );
    outln!(
        "  {:<14} {:>4} {:>9} {:>9} {:>10} {:>9} {:>7} {:>6} {:>6}  comfort (Annex C)",
        "channel",
        "W",
        "rms m/s2",
        "a_w m/s2",
        "VDV m/s1.75",
        "MTVV",
        "crest",
        "MTVV/",
        "VDV/",
    );
    for (name, r) in &report.axes {
        outln!(
            "  {:<14} {:>4} {:>9.4} {:>9.4} {:>10.4} {:>9.4} {:>7.2} {:>6.2} {:>6.2}  {}{}",
            name,
            r.weighting.as_str(),
            r.a_rms_m_s2,
            r.a_w_m_s2,
            r.vdv_m_s1_75,
            r.mtvv_m_s2,
            r.crest_factor,
            r.mtvv_ratio,
            r.vdv_ratio,
            describe(&r.comfort),
            if r.additional_methods_needed {
                "  (additional methods needed: report MTVV and VDV)"
            } else {
                ""
            }
        );
    }
    if let (Some(av), Some(c)) = (report.a_v_m_s2, &report.a_v_comfort) {
        outln!(
            "  vibration total value a_v = {av:.4} m/s^2: {}",
            describe(c)
        );
    }
    if let Some(h) = report.health_highest_axis_m_s2 {
        outln!("  health: highest k a_w = {h:.4} m/s^2");
    }
    if let Some(s) = &report.seat {
        outln!(
            "  SEAT {} on {}: {:.3} (floor a_w {:.4} m/s^2)",
            s.seat_column,
            s.floor_column,
            s.seat,
            s.floor_a_w_m_s2
        );
    }
    Ok(())
}
