//! The twelve cabin-suspension design scenarios of Table 4.3 on a scene, through the
//! chosen models: the thesis' comparison (Table 5.2, Figures 5.2 and 6.6), for both
//! models at once, with the ISO 2631-1 evaluation and the rattle space and road holding
//! an engineer also has to watch.

use std::collections::BTreeMap;
use std::path::Path;

use rayon::prelude::*;
use serde::Serialize;

use super::{StudyError, change_percent, progress};
use crate::dsp::frequency_grid;
use crate::linear::{FrfOutput, HalfTruck, HalfTruckDof, Quantity, RoadInput};
use crate::report::ModelSummary;
use crate::run::run_scene;
use crate::scene::{ModelKind, Scene};
use crate::vehicle::Description;

/// One model's results for one scenario.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ScenarioModelRow {
    /// Seat r.m.s. acceleration, unweighted (Table 5.2's quantity), m/s^2.
    pub rms_m_s2: f64,
    /// Seat Wk-weighted r.m.s., m/s^2.
    pub a_w_m_s2: Option<f64>,
    /// Seat vibration dose value, m/s^1.75.
    pub vdv_m_s1_75: Option<f64>,
    /// Seat maximum transient vibration value, m/s^2.
    pub mtvv_m_s2: Option<f64>,
    /// Largest cabin-mount travel (front or rear), m.
    pub max_cabin_mount_travel_m: f64,
    /// Largest seat travel, m.
    pub max_seat_travel_m: f64,
    /// Largest tyre load variation: r.m.s. dynamic load over static load.
    pub tyre_load_variation: f64,
    /// Change of `rms_m_s2` against scenario 1, %.
    pub rms_change_percent: f64,
    /// Change of `a_w_m_s2` against scenario 1, %.
    pub a_w_change_percent: Option<f64>,
}

/// One design scenario's row.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ScenarioRow {
    /// Scenario number (Table 4.3).
    pub scenario: u32,
    /// Front cabin mount damping, N s/m.
    pub c5: f64,
    /// Rear cabin mount damping, N s/m.
    pub c6: f64,
    /// Front cabin mount rate, N/m.
    pub k5: f64,
    /// Rear cabin mount rate, N/m.
    pub k6: f64,
    /// Seat damped natural frequency of the half truck (Table 4.4), Hz.
    pub seat_damped_hz: Option<f64>,
    /// Peak of the half truck's seat/axle transmissibility (Figures 4.15-4.26).
    pub peak_transmissibility: f64,
    /// Where that peak is, Hz.
    pub peak_transmissibility_hz: f64,
    /// Per model (`linear`, `multibody`).
    #[serde(flatten)]
    pub models: BTreeMap<String, ScenarioModelRow>,
}

fn model_row(m: &ModelSummary) -> ScenarioModelRow {
    let travel = |names: &[&str]| {
        names
            .iter()
            .filter_map(|n| m.elements.get(*n))
            .map(|e| e.max_deflection_m)
            .fold(0.0, f64::max)
    };
    ScenarioModelRow {
        rms_m_s2: m.seat.rms_m_s2,
        a_w_m_s2: m.seat.iso.as_ref().map(|i| i.a_w_m_s2),
        vdv_m_s1_75: m.seat.iso.as_ref().map(|i| i.vdv_m_s1_75),
        mtvv_m_s2: m.seat.iso.as_ref().map(|i| i.mtvv_m_s2),
        max_cabin_mount_travel_m: travel(&super::sweep::CABIN_MOUNTS),
        max_seat_travel_m: travel(&[crate::kinds::groups::SEAT]),
        tyre_load_variation: m
            .tyres
            .values()
            .map(|t| t.load_variation)
            .fold(0.0, f64::max),
        rms_change_percent: 0.0,
        a_w_change_percent: None,
    }
}

/// Runs the chosen scenarios (scenario 1 always, as the reference) on `scene` through
/// `models`, in parallel.
pub fn run(
    scene: &Scene,
    description: &Description,
    models: &[ModelKind],
    only: &[u32],
) -> Result<Vec<ScenarioRow>, StudyError> {
    let mut numbers: Vec<u32> = description.scenarios().iter().map(|s| s.number).collect();
    if !only.is_empty() {
        for n in only {
            description.scenario(*n)?;
        }
        numbers.retain(|n| *n == 1 || only.contains(n));
    }
    let bar = progress(numbers.len() as u64, "scenarios");
    let f = frequency_grid(0.1, 20.0, 600, true);
    let mut rows: Vec<ScenarioRow> = numbers
        .par_iter()
        .map(|&n| -> Result<ScenarioRow, StudyError> {
            let s = scene.clone().with_cli(None, Some(n), vec![]);
            let out = run_scene(&s, description, models)?;
            let summary = out.summary();
            let half = HalfTruck::from_truck(&out.truck)?;
            let h = half.frequency_response(
                RoadInput::InPhase,
                FrfOutput::Dof(HalfTruckDof::Seat),
                Quantity::Displacement,
                &f,
            )?;
            let (ipk, peak) = h
                .iter()
                .map(|z| z.norm())
                .enumerate()
                .fold((0, 0.0), |a, (i, v)| if v > a.1 { (i, v) } else { a });
            let sc = description.scenario(n)?;
            bar.inc(1);
            Ok(ScenarioRow {
                scenario: n,
                c5: sc.c5,
                c6: sc.c6,
                k5: sc.k5,
                k6: sc.k6,
                seat_damped_hz: half.modes()?.seat_damped_hz(),
                peak_transmissibility: peak,
                peak_transmissibility_hz: f[ipk],
                models: summary
                    .models
                    .iter()
                    .map(|(k, m)| (k.clone(), model_row(m)))
                    .collect(),
            })
        })
        .collect::<Result<_, _>>()?;
    bar.finish_and_clear();
    rows.sort_by_key(|r| r.scenario);
    let base = rows
        .iter()
        .find(|r| r.scenario == 1)
        .map(|r| r.models.clone())
        .unwrap_or_default();
    for r in &mut rows {
        for (k, m) in r.models.iter_mut() {
            if let Some(b) = base.get(k) {
                m.rms_change_percent = change_percent(m.rms_m_s2, b.rms_m_s2);
                m.a_w_change_percent = m
                    .a_w_m_s2
                    .zip(b.a_w_m_s2)
                    .map(|(v, b)| change_percent(v, b));
            }
        }
    }
    Ok(rows)
}

/// Writes Figures 5.2 and 6.6 (seat r.m.s. per scenario, both models side by side) and the
/// same for a_w into `dir`; returns the files.
pub fn plot(rows: &[ScenarioRow], dir: &Path) -> Result<Vec<crate::plot::ChartFile>, StudyError> {
    let categories: Vec<String> = rows.iter().map(|r| r.scenario.to_string()).collect();
    let models: Vec<String> = rows
        .first()
        .map(|r| r.models.keys().cloned().collect())
        .unwrap_or_default();
    let mut files = Vec::new();
    for (stem, title, y, pick) in [
        (
            "scenarios-seat-rms",
            "Seat r.m.s. vertical acceleration per design scenario (Figures 5.2, 6.6)",
            "seat r.m.s. acceleration, m/s²",
            (|m: &ScenarioModelRow| m.rms_m_s2) as fn(&ScenarioModelRow) -> f64,
        ),
        (
            "scenarios-seat-a_w",
            "Seat Wk-weighted a_w per design scenario (ISO 2631-1)",
            "seat a_w, m/s²",
            |m: &ScenarioModelRow| m.a_w_m_s2.unwrap_or(f64::NAN),
        ),
    ] {
        let series: Vec<(String, Vec<f64>)> = models
            .iter()
            .map(|k| {
                (
                    k.clone(),
                    rows.iter()
                        .map(|r| r.models.get(k).map_or(f64::NAN, pick))
                        .collect(),
                )
            })
            .collect();
        files.extend(crate::plot::bars(
            &dir.join(stem),
            title,
            "design scenario (Table 4.3)",
            &categories,
            y,
            &series,
        )?);
    }
    Ok(files)
}

/// The rows as CSV: one line per scenario, the model columns prefixed by the model.
pub fn csv(rows: &[ScenarioRow]) -> Result<Vec<u8>, csv::Error> {
    let mut w = csv::Writer::from_writer(Vec::new());
    let models: Vec<String> = rows
        .first()
        .map(|r| r.models.keys().cloned().collect())
        .unwrap_or_default();
    let mut header: Vec<String> = [
        "scenario",
        "c5",
        "c6",
        "k5",
        "k6",
        "seat_damped_hz",
        "peak_transmissibility",
        "peak_transmissibility_hz",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    for m in &models {
        for f in [
            "rms_m_s2",
            "a_w_m_s2",
            "vdv_m_s1_75",
            "mtvv_m_s2",
            "max_cabin_mount_travel_m",
            "max_seat_travel_m",
            "tyre_load_variation",
            "rms_change_percent",
        ] {
            header.push(format!("{m}.{f}"));
        }
    }
    w.write_record(&header)?;
    let opt = |v: Option<f64>| v.map_or(String::new(), |v| v.to_string());
    for r in rows {
        let mut rec = vec![
            r.scenario.to_string(),
            r.c5.to_string(),
            r.c6.to_string(),
            r.k5.to_string(),
            r.k6.to_string(),
            opt(r.seat_damped_hz),
            r.peak_transmissibility.to_string(),
            r.peak_transmissibility_hz.to_string(),
        ];
        for m in &models {
            let x = &r.models[m];
            rec.extend([
                x.rms_m_s2.to_string(),
                opt(x.a_w_m_s2),
                opt(x.vdv_m_s1_75),
                opt(x.mtvv_m_s2),
                x.max_cabin_mount_travel_m.to_string(),
                x.max_seat_travel_m.to_string(),
                x.tyre_load_variation.to_string(),
                x.rms_change_percent.to_string(),
            ]);
        }
        w.write_record(&rec)?;
    }
    w.into_inner().map_err(|e| csv::Error::from(e.into_error()))
}
