//! The linear half truck against the 3D multibody truck across bump heights and
//! driving speeds: the ratio of their seat r.m.s., and why they differ. The thesis could
//! only guess (Section 6.3: "the linearization operation and the assumptions"); here each
//! nonlinear effect of the multibody model is switched off in turn and the change of the
//! seat r.m.s. says how much of the difference it makes, beside the events seen in the
//! run (a tyre leaving its plate, a mount or seat reaching its bump stop, the largest
//! body rotation).

use std::collections::BTreeMap;
use std::path::Path;

use rayon::prelude::*;
use serde::Serialize;

use super::{StudyError, change_percent, progress};
use crate::excitation::ExcitationSpec;
use crate::excitation::{PlateSelection, TyreEnvelope};
use crate::multibody::NonlinearEffects;
use crate::plot::{self, Line};
use crate::report::ModelSummary;
use crate::run::run_scene;
use crate::scene::{ModelKind, Scene};
use crate::vehicle::Description;

/// Bump heights of the default study, m (Section 4.3.1's bump is 0.1 m).
pub const DEFAULT_HEIGHTS_M: [f64; 5] = [0.01, 0.03, 0.05, 0.10, 0.15];
/// Driving speeds of the default study, km/h.
pub const DEFAULT_SPEEDS_KMH: [f64; 5] = [5.0, 10.0, 20.0, 40.0, 60.0];
/// An effect acts when switching it off changes the seat r.m.s. by at least this, %.
pub const ACTING_THRESHOLD_PERCENT: f64 = 1.0;
/// Time after the rear axle has crossed the bump that the run goes on, s.
pub const SETTLE_S: f64 = 5.0;

/// The effects, each switched off in turn.
/// (`nonlinear_laws` only on a truck that has such a law: on the others it does nothing.)
const EFFECTS: [&str; 7] = [
    "large_rotations",
    "preload_geometry",
    "tyre_lift_off",
    "bump_stops",
    "roll_pitch_coupling",
    "seat_lateral_offset",
    "nonlinear_laws",
];

/// A comparison to run.
#[derive(Debug, Clone, PartialEq)]
pub struct CompareSpec {
    /// Bump heights, m.
    pub heights_m: Vec<f64>,
    /// Driving speeds, km/h.
    pub speeds_kmh: Vec<f64>,
    /// Bump length, m (the thesis' 0.5 m).
    pub length_m: f64,
    /// Whether to switch each effect off in turn (eight multibody runs per cell instead
    /// of one).
    pub attribute: bool,
    /// How the 3D truck's tyres meet the bump (the half truck's follow it as points, as
    /// in the thesis): with `disc` or `flexible`, the envelope's share is one more part.
    pub tyre_envelope: TyreEnvelope,
}

impl Default for CompareSpec {
    fn default() -> Self {
        CompareSpec {
            heights_m: DEFAULT_HEIGHTS_M.to_vec(),
            speeds_kmh: DEFAULT_SPEEDS_KMH.to_vec(),
            length_m: 0.5,
            attribute: true,
            tyre_envelope: TyreEnvelope::Point,
        }
    }
}

/// What one multibody run showed besides its seat r.m.s.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Events {
    /// Tyres that left their plate.
    pub lift_off: Vec<String>,
    /// Element groups that went beyond their travel onto the bump stop.
    pub bump_stop: Vec<String>,
    /// Largest pitch or roll of the chassis or the cabin, rad.
    pub max_rotation_rad: f64,
}

/// One bump height at one speed.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CompareCell {
    /// Bump height, m.
    pub height_m: f64,
    /// Driving speed, km/h.
    pub speed_kmh: f64,
    /// Seat r.m.s. of the half truck, m/s^2.
    pub linear_rms_m_s2: f64,
    /// Seat r.m.s. of the 3D truck with every effect on, m/s^2.
    pub multibody_rms_m_s2: f64,
    /// How the 3D truck's tyres met the bump (`point`, `disc`, `flexible`).
    pub tyre_envelope: &'static str,
    /// Multibody over linear.
    pub rms_ratio: f64,
    /// Seat a_w of the half truck, m/s^2.
    pub linear_a_w_m_s2: Option<f64>,
    /// Seat a_w of the 3D truck, m/s^2.
    pub multibody_a_w_m_s2: Option<f64>,
    /// What happened in the multibody run.
    pub events: Events,
    /// Per effect: how much higher the seat r.m.s. is with it than without it, %
    /// (empty without attribution).
    pub effects: BTreeMap<String, f64>,
    /// The difference split into structure, each nonlinear effect and their interaction
    /// (with attribution).
    pub explain: Option<crate::study::explain::Explain>,
    /// The effects that act: an event shows them, or they change the seat r.m.s. by at
    /// least [`ACTING_THRESHOLD_PERCENT`].
    pub acting: Vec<String>,
    /// The effect that changes the seat r.m.s. most, when one acts.
    pub dominant: Option<String>,
}

/// The result of a comparison.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CompareResult {
    /// Bump length, m.
    pub length_m: f64,
    /// Heights, m.
    pub heights_m: Vec<f64>,
    /// Speeds, km/h.
    pub speeds_kmh: Vec<f64>,
    /// Cells, height outer, speed inner.
    pub cells: Vec<CompareCell>,
}

fn check(values: &[f64], what: &str, unit: &str, max: f64) -> Result<(), StudyError> {
    if values.is_empty() {
        return Err(StudyError::Argument(format!("{what}: the list is empty")));
    }
    if let Some(v) = values
        .iter()
        .find(|v| !(v.is_finite() && **v > 0.0 && **v <= max))
    {
        return Err(StudyError::Argument(format!(
            "{what}: {v} {unit} is outside (0, {max}] {unit}"
        )));
    }
    Ok(())
}

/// The scene of one cell: `base` with its excitation replaced by the bump on all plates,
/// long enough for the rear axle to cross it and the truck to settle.
pub fn cell_scene(
    base: &Scene,
    height_m: f64,
    speed_kmh: f64,
    length_m: f64,
    wheelbase_m: f64,
) -> Scene {
    let start_s = 0.5;
    let v = speed_kmh * crate::excitation::KMH_TO_M_S;
    let mut s = base.clone();
    s.excitation = vec![ExcitationSpec::Bump(crate::excitation::BumpSpec {
        height_m,
        length_m,
        speed_kmh,
        start_s,
        plates: PlateSelection::all(),
        tyre_envelope: None,
    })];
    s.duration_s = start_s + (wheelbase_m + length_m) / v + SETTLE_S;
    s.description = format!("bump {height_m} m x {length_m} m at {speed_kmh} km/h");
    s
}

fn events(m: &ModelSummary, run: &crate::run::ModelRun, travel: &BTreeMap<String, f64>) -> Events {
    let lift_off = m
        .lift_off
        .as_ref()
        .map(|l| {
            l.iter()
                .filter(|(_, v)| v.lifted)
                .map(|(k, _)| k.clone())
                .collect()
        })
        .unwrap_or_default();
    let bump_stop = travel
        .iter()
        .filter(|(g, t)| m.elements.get(*g).is_some_and(|e| e.max_deflection_m > **t))
        .map(|(g, _)| g.clone())
        .collect();
    let max_rotation_rad = ["chassis_pitch", "chassis_roll", "cabin_pitch", "cabin_roll"]
        .iter()
        .filter_map(|b| run.series.get(&format!("{b}.angle_rad")))
        .map(crate::dsp::peak_abs)
        .fold(0.0, f64::max);
    Events {
        lift_off,
        bump_stop,
        max_rotation_rad,
    }
}

/// Runs the comparison on `base` (its truck, step, rate; its excitation is replaced).
pub fn run(
    base: &Scene,
    description: &Description,
    spec: &CompareSpec,
) -> Result<CompareResult, StudyError> {
    check(&spec.heights_m, "bump heights", "m", 0.5)?;
    check(&spec.speeds_kmh, "speeds", "km/h", 200.0)?;
    check(&[spec.length_m], "bump length", "m", 20.0)?;
    let truck = base
        .truck(description)
        .map_err(crate::run::RunError::from)?;
    // Travel to the bump stop per group.
    let mut travel = BTreeMap::new();
    for e in &truck.elements {
        if let Some(t) = e.travel_m() {
            let v: &mut f64 = travel.entry(e.group.clone()).or_insert(f64::INFINITY);
            *v = v.min(t);
        }
    }
    let study = Study {
        base,
        description,
        spec,
        truck: &truck,
        travel: &travel,
    };
    let cells: Vec<(f64, f64)> = spec
        .heights_m
        .iter()
        .flat_map(|&h| spec.speeds_kmh.iter().map(move |&v| (h, v)))
        .collect();
    let bar = progress(cells.len() as u64, "compare");
    let rows: Vec<CompareCell> = cells
        .par_iter()
        .map(|&(h, v)| {
            let cell = study.cell(h, v);
            bar.inc(1);
            cell
        })
        .collect::<Result<_, _>>()?;
    bar.finish_and_clear();
    Ok(CompareResult {
        length_m: spec.length_m,
        heights_m: spec.heights_m.clone(),
        speeds_kmh: spec.speeds_kmh.clone(),
        cells: rows,
    })
}

/// What every cell of a comparison shares.
struct Study<'a> {
    base: &'a Scene,
    description: &'a Description,
    spec: &'a CompareSpec,
    truck: &'a crate::vehicle::Truck,
    /// Travel to the bump stop per element group, m.
    travel: &'a BTreeMap<String, f64>,
}

impl Study<'_> {
    /// One cell: the bump of height `h` (m) at speed `v` (km/h), the half truck on point
    /// contact against the 3D truck with every effect (and the tyre envelope asked for).
    fn cell(&self, h: f64, v: f64) -> Result<CompareCell, StudyError> {
        let (spec, description) = (self.spec, self.description);
        let mut point = cell_scene(self.base, h, v, spec.length_m, self.truck.wheelbase_m());
        point.effects = NonlinearEffects::default();
        point.tyre_envelope = TyreEnvelope::Point;
        let mut scene = point.clone();
        scene.tyre_envelope = spec.tyre_envelope;
        let lin_out = run_scene(&point, description, &[ModelKind::Linear])?;
        let out = run_scene(&scene, description, &[ModelKind::Multibody])?;
        let lin_summary = lin_out.summary();
        let summary = out.summary();
        let lin = &lin_summary.models["linear"];
        let mb = &summary.models["multibody"];
        let mb_run = out
            .models
            .iter()
            .find(|m| m.kind == ModelKind::Multibody)
            .ok_or_else(|| StudyError::Argument("the multibody model gave no result".into()))?;
        let ev = events(mb, mb_run, self.travel);
        let (effects, explain) = if spec.attribute {
            let (effects, explain) = self.attribute(&point, &scene, lin, mb)?;
            (effects, Some(explain))
        } else {
            (BTreeMap::new(), None)
        };
        let (acting, dominant) = acting_effects(&effects, &ev);
        Ok(CompareCell {
            height_m: h,
            speed_kmh: v,
            linear_rms_m_s2: lin.seat.rms_m_s2,
            multibody_rms_m_s2: mb.seat.rms_m_s2,
            tyre_envelope: spec.tyre_envelope.as_str(),
            rms_ratio: mb.seat.rms_m_s2 / lin.seat.rms_m_s2,
            linear_a_w_m_s2: lin.seat.iso.as_ref().map(|i| i.a_w_m_s2),
            multibody_a_w_m_s2: mb.seat.iso.as_ref().map(|i| i.a_w_m_s2),
            events: ev,
            effects,
            explain,
            acting,
            dominant,
        })
    }

    /// Each effect's share of the 3D truck's seat r.m.s. (the change when it alone is
    /// off, %), and the decomposition of the models' difference.
    fn attribute(
        &self,
        point: &Scene,
        scene: &Scene,
        lin: &ModelSummary,
        mb: &ModelSummary,
    ) -> Result<(BTreeMap<String, f64>, crate::study::explain::Explain), StudyError> {
        let description = self.description;
        let seat_rms = |s: &Scene| -> Result<f64, StudyError> {
            let o = run_scene(s, description, &[ModelKind::Multibody])?;
            Ok(o.summary().models["multibody"].seat.rms_m_s2)
        };
        let mut effects = BTreeMap::new();
        let mut without = BTreeMap::new();
        for name in EFFECTS
            .into_iter()
            .filter(|n| *n != "nonlinear_laws" || self.truck.has_nonlinear_laws())
        {
            let mut s = scene.clone();
            s.effects = scene.effects.without(name);
            let rms = seat_rms(&s)?;
            without.insert(name, rms);
            effects.insert(name.to_string(), change_percent(mb.seat.rms_m_s2, rms));
        }
        let linearised = run_scene(point, description, &[ModelKind::Linearised])?;
        let l3 = linearised.summary().models["linearised"].seat.rms_m_s2;
        let mut parts: Vec<(&str, f64)> = NonlinearEffects::NONLINEAR
            .iter()
            .filter_map(|n| Some((*n, *without.get(n)?)))
            .collect();
        if self.spec.tyre_envelope != TyreEnvelope::Point {
            let on_point = seat_rms(point)?;
            effects.insert(
                "tyre_envelope".to_string(),
                change_percent(mb.seat.rms_m_s2, on_point),
            );
            parts.push(("tyre_envelope", on_point));
        }
        let explain =
            crate::study::explain::decompose(lin.seat.rms_m_s2, l3, mb.seat.rms_m_s2, &parts);
        Ok((effects, explain))
    }
}

/// The effects acting in a cell (a share of at least [`ACTING_THRESHOLD_PERCENT`], or an
/// event seen: a tyre lifting off, a bump stop reached), and the one with the largest share.
fn acting_effects(effects: &BTreeMap<String, f64>, ev: &Events) -> (Vec<String>, Option<String>) {
    let mut acting: Vec<String> = effects
        .iter()
        .filter(|(_, c)| c.abs() >= ACTING_THRESHOLD_PERCENT)
        .map(|(n, _)| n.clone())
        .collect();
    for (seen, name) in [
        (!ev.lift_off.is_empty(), "tyre_lift_off"),
        (!ev.bump_stop.is_empty(), "bump_stops"),
    ] {
        if seen && !acting.iter().any(|a| a == name) {
            acting.push(name.to_string());
        }
    }
    acting.sort();
    let dominant = effects
        .iter()
        .filter(|(n, _)| acting.contains(n))
        .max_by(|a, b| {
            a.1.abs()
                .partial_cmp(&b.1.abs())
                .unwrap_or(std::cmp::Ordering::Equal)
        })
        .map(|(n, _)| n.clone());
    (acting, dominant)
}

/// Writes the charts into `dir`: the r.m.s. ratio over speed per height, both models'
/// seat r.m.s. per cell side by side, and (with attribution) each effect's share.
pub fn plot(result: &CompareResult, dir: &Path) -> Result<Vec<crate::plot::ChartFile>, StudyError> {
    let mut files = Vec::new();
    let lines: Vec<Line> = result
        .heights_m
        .iter()
        .enumerate()
        .map(|(n, h)| Line {
            label: format!("bump {:.0} mm", h * 1e3),
            points: result
                .cells
                .iter()
                .filter(|c| c.height_m == *h)
                .map(|c| (c.speed_kmh, c.rms_ratio))
                .collect(),
            color: n,
            dashed: false,
        })
        .collect();
    files.extend(plot::lines(
        &dir.join("compare-rms-ratio"),
        "Seat r.m.s.: 3D multibody over 7-DOF half truck",
        "speed, km/h",
        "multibody / linear seat r.m.s.",
        false,
        &lines,
        &[],
    )?);
    let categories: Vec<String> = result
        .cells
        .iter()
        .map(|c| {
            format!(
                "{}/{}",
                plot::tick(c.height_m * 1e3),
                plot::tick(c.speed_kmh)
            )
        })
        .collect();
    files.extend(plot::bars(
        &dir.join("compare-seat-rms"),
        "Seat r.m.s. per bump: both models",
        "bump height, mm / speed, km/h",
        &categories,
        "seat r.m.s. acceleration, m/s²",
        &[
            (
                "linear".to_string(),
                result.cells.iter().map(|c| c.linear_rms_m_s2).collect(),
            ),
            (
                "multibody".to_string(),
                result.cells.iter().map(|c| c.multibody_rms_m_s2).collect(),
            ),
        ],
    )?);
    if result.cells.iter().any(|c| !c.effects.is_empty()) {
        let series: Vec<(String, Vec<f64>)> = EFFECTS
            .iter()
            .map(|name| {
                (
                    name.to_string(),
                    result
                        .cells
                        .iter()
                        .map(|c| c.effects.get(*name).copied().unwrap_or(0.0).abs())
                        .collect(),
                )
            })
            .collect();
        files.extend(plot::bars(
            &dir.join("compare-effects"),
            "Change of the multibody seat r.m.s. when each effect is switched off",
            "bump height, mm / speed, km/h",
            &categories,
            "|change| of seat r.m.s., %",
            &series,
        )?);
    }
    Ok(files)
}

/// The cells as CSV.
pub fn csv(result: &CompareResult) -> Result<Vec<u8>, csv::Error> {
    let mut w = csv::Writer::from_writer(Vec::new());
    let mut header: Vec<String> = [
        "height_m",
        "speed_kmh",
        "linear_rms_m_s2",
        "multibody_rms_m_s2",
        "rms_ratio",
        "linear_a_w_m_s2",
        "multibody_a_w_m_s2",
        "lift_off",
        "bump_stop",
        "max_rotation_rad",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    header.extend(EFFECTS.iter().map(|n| format!("{n}_change_percent")));
    header.extend(["acting".to_string(), "dominant".to_string()]);
    w.write_record(&header)?;
    let opt = |v: Option<f64>| v.map_or(String::new(), |v| v.to_string());
    for c in &result.cells {
        let mut rec = vec![
            c.height_m.to_string(),
            c.speed_kmh.to_string(),
            c.linear_rms_m_s2.to_string(),
            c.multibody_rms_m_s2.to_string(),
            c.rms_ratio.to_string(),
            opt(c.linear_a_w_m_s2),
            opt(c.multibody_a_w_m_s2),
            c.events.lift_off.join(" "),
            c.events.bump_stop.join(" "),
            c.events.max_rotation_rad.to_string(),
        ];
        rec.extend(EFFECTS.iter().map(|n| opt(c.effects.get(*n).copied())));
        rec.push(c.acting.join(" "));
        rec.push(c.dominant.clone().unwrap_or_default());
        w.write_record(&rec)?;
    }
    w.into_inner().map_err(|e| csv::Error::from(e.into_error()))
}
