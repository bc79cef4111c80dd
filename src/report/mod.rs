//! The summary of a run: per model, seat and cabin accelerations, every element's
//! travel, every tyre's load. Computed from [`Series`] alone, so both models are judged
//! by the same code. Serialises to the JSON that other tools read.

use std::collections::BTreeMap;
use std::fmt::Write as _;

use serde::Serialize;

pub mod check;
pub mod comparison;
pub mod facts;

pub use facts::ModelFacts;
pub mod frf;
pub mod iteration;
pub mod modal;
pub mod mode_names;
pub mod modes;
pub mod optimise;
pub mod parameters;

pub use comparison::{Comparison, ComparisonRow};

use crate::comfort::{self, ComfortBand, Weighting};
use crate::dsp::{peak_abs, rms};
use crate::series::{MissingChannel, Series, names};

/// Vertical acceleration statistics of a body, with its pitch and roll.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct AccelerationSummary {
    /// Unweighted r.m.s. over the whole run, m/s^2.
    pub rms_m_s2: f64,
    /// Largest absolute value, m/s^2.
    pub peak_m_s2: f64,
    /// R.m.s. pitch (positive lifts the front), rad; null when the model lacks it.
    pub pitch_rms_rad: Option<f64>,
    /// R.m.s. roll (positive lifts the left side), rad; null when the model lacks it
    /// (the half truck has no roll).
    pub roll_rms_rad: Option<f64>,
}

/// The seat by ISO 2631-1: unweighted r.m.s. (Table 5.2's quantity) and the
/// Wk-weighted evaluation of the vertical seat acceleration.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SeatSummary {
    /// Unweighted r.m.s. over the whole run, m/s^2.
    pub rms_m_s2: f64,
    /// The same value under the comfort command's name, m/s^2.
    pub a_rms_m_s2: f64,
    /// Largest absolute value, m/s^2.
    pub peak_m_s2: f64,
    /// The Wk evaluation; absent when the output rate cannot carry Wk (see `iso_note`).
    #[serde(flatten)]
    pub iso: Option<IsoSummary>,
    /// Why the ISO 2631-1 evaluation is absent.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub iso_note: Option<String>,
    /// The seat cushion's three axes by ISO 2631-1 (Table 1: Wd on x and y, Wk on z),
    /// from the accelerometer in the seat's own axes; null when the model has only the
    /// vertical (the half truck).
    pub axes: Option<SeatAxes>,
    /// Vibration total value over the three axes, `a_v = sqrt(sum (k_j a_wj)^2)` with the
    /// comfort factors k = 1 (ISO 2631-1, eq. 9 and 8.2.2), m/s^2; null without `axes`.
    pub a_v_m_s2: Option<f64>,
    /// Comfort reaction bands of a_v (Annex C).
    pub a_v_comfort: Option<Vec<ComfortBand>>,
}

/// One seat axis by ISO 2631-1.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct AxisSummary {
    /// The frequency weighting (`wd`, `wk`).
    pub weighting: &'static str,
    /// Weighted r.m.s. a_w, m/s^2.
    pub a_w_m_s2: f64,
    /// Vibration dose value, m/s^1.75.
    pub vdv_m_s1_75: f64,
    /// Maximum transient vibration value (tau = 1 s), m/s^2.
    pub mtvv_m_s2: f64,
}

/// The seat's fore-aft (x), lateral (y) and vertical (z) axes.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SeatAxes {
    /// Fore-aft, Wd.
    pub x: AxisSummary,
    /// Lateral, Wd.
    pub y: AxisSummary,
    /// Vertical, Wk.
    pub z: AxisSummary,
}

/// The seat accelerometer's three axes, when the series has them (the 3D truck's
/// `driver_seat.acceleration_{x,y,z}_m_s2`) and the rate carries the weightings.
fn seat_axes(series: &Series) -> Option<SeatAxes> {
    use comfort::Axis;
    let rate = 1.0 / series.step_s();
    let axis = |a: Axis, name: &str| -> Option<AxisSummary> {
        let x = series.get(&format!("driver_seat.acceleration_{name}_m_s2"))?;
        let w = a.seat_weighting();
        let r = comfort::evaluate(x, w, rate).ok()?;
        Some(AxisSummary {
            weighting: w.as_str(),
            a_w_m_s2: r.a_w_m_s2,
            vdv_m_s1_75: r.vdv_m_s1_75,
            mtvv_m_s2: r.mtvv_m_s2,
        })
    };
    Some(SeatAxes {
        x: axis(Axis::X, "x")?,
        y: axis(Axis::Y, "y")?,
        z: axis(Axis::Z, "z")?,
    })
}

/// Wk-weighted evaluation of a vertical acceleration (ISO 2631-1).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct IsoSummary {
    /// Weighted r.m.s. a_w, m/s^2.
    pub a_w_m_s2: f64,
    /// Vibration dose value, m/s^1.75.
    pub vdv_m_s1_75: f64,
    /// Maximum transient vibration value (tau = 1 s), m/s^2.
    pub mtvv_m_s2: f64,
    /// Peak of the weighted signal over a_w.
    pub crest_factor: f64,
    /// Whether MTVV / a_w > 1.5 or VDV / (a_w T^1/4) > 1.75.
    pub additional_methods_needed: bool,
    /// Comfort reaction bands of Annex C.
    pub comfort: Vec<ComfortBand>,
}

/// Travel and force of an element group.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ElementSummary {
    /// Largest deflection from the static position either way, m (the rattle space used).
    pub max_deflection_m: f64,
    /// Largest compression, m (positive).
    pub max_compression_m: f64,
    /// Largest extension, m (positive).
    pub max_extension_m: f64,
    /// Static preload (compression positive), N.
    pub static_force_n: f64,
    /// Largest absolute dynamic force, N.
    pub max_dynamic_force_n: f64,
}

/// Load of a tyre group: road holding.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TyreSummary {
    /// Static load, N.
    pub static_load_n: f64,
    /// Smallest total load, N.
    pub min_load_n: f64,
    /// R.m.s. of the dynamic load, N.
    pub dynamic_load_rms_n: f64,
    /// Dynamic load r.m.s. over static load.
    pub load_variation: f64,
    /// Whether the total load turned negative (tension): a real tyre would lift off;
    /// a linear tyre model is then used beyond its validity.
    pub tensile: bool,
    /// First time the load turned negative, s.
    pub first_tensile_s: Option<f64>,
}

/// Summary of one model's run.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ModelSummary {
    /// Seat vertical acceleration, with its ISO 2631-1 evaluation.
    pub seat: SeatSummary,
    /// Cabin vertical acceleration at its CG.
    pub cabin: AccelerationSummary,
    /// Chassis vertical acceleration at its CG.
    pub chassis: AccelerationSummary,
    /// Element groups by name.
    pub elements: BTreeMap<String, ElementSummary>,
    /// Tyre groups (and, in 3D, each tyre) by name.
    pub tyres: BTreeMap<String, TyreSummary>,
    /// Per tyre: whether and when it left its plate; null when the model cannot lift a
    /// tyre (the half truck: see `tyres.NAME.tensile`).
    pub lift_off: Option<BTreeMap<String, crate::multibody::LiftOff>>,
    /// The nonlinear effects the run had on.
    pub effects: Vec<&'static str>,
    /// What this model does not represent (its results for these are null, not zero).
    pub not_modelled: Vec<&'static str>,
    /// The controlled elements (semi-active laws, FMU controllers) this model takes as
    /// the passive rates they state (`tangent_k`, `tangent_c`): its results for them are
    /// a passive reference. Absent when there are none.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub passive_stand_ins: Vec<String>,
    /// The plate motion that drove it: `command` (the excitation), or `achieved` (the
    /// servo rig's in the multibody run, so that the models compare as trucks, not rigs).
    pub input: &'static str,
    /// What the rig did (multibody only).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub rig: Option<crate::rig::RigSummary>,
    /// The members of each group among `elements` and `tyres` (a group's summary is the
    /// worst of them): what the text lists once.
    #[serde(skip)]
    pub members: BTreeMap<String, Vec<String>>,
}

/// Summary of a run: what was run, and each model's results.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RunSummary {
    /// Scene file.
    pub scene: String,
    /// Scene description.
    pub description: String,
    /// Preset.
    pub preset: String,
    /// Design scenario, if one was applied.
    pub scenario: Option<u32>,
    /// Overrides applied, as written.
    pub overrides: Vec<String>,
    /// Simulated time, s.
    pub duration_s: f64,
    /// Output rate, Hz.
    pub output_rate_hz: f64,
    /// How the road sources' plate inputs were made: `point` (the thesis), `disc`,
    /// `flexible` or `mixed`.
    pub tyre_envelope: String,
    /// The rig's mode: `ideal` or `servo`.
    pub rig_mode: String,
    /// Per model (`linear`, `multibody`).
    pub models: BTreeMap<String, ModelSummary>,
    /// The models side by side, when more than one ran (`comparison.ROW.{MODEL: value,
    /// difference_percent}`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub comparison: Option<Comparison>,
    /// Input that is legal but implausible (also printed on standard error).
    pub warnings: Vec<String>,
}

/// How much the text summary lists.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct TextOptions {
    /// Every member of a group, also where it equals its group (`--elements all`).
    pub all_members: bool,
}

fn seat(series: &Series, model: &str) -> Result<SeatSummary, MissingChannel> {
    let x = series.channel(model, names::SEAT_ACCELERATION)?;
    let step = series.step_s();
    let (iso, iso_note) = match comfort::evaluate(x, Weighting::Wk, 1.0 / step) {
        Ok(r) => (
            Some(IsoSummary {
                a_w_m_s2: r.a_w_m_s2,
                vdv_m_s1_75: r.vdv_m_s1_75,
                mtvv_m_s2: r.mtvv_m_s2,
                crest_factor: r.crest_factor,
                additional_methods_needed: r.additional_methods_needed,
                comfort: r.comfort,
            }),
            None,
        ),
        Err(e) => (None, Some(e.to_string())),
    };
    let rms_m_s2 = rms(x);
    let axes = seat_axes(series);
    let a_v_m_s2 = axes.as_ref().map(|a| {
        use comfort::Axis;
        comfort::vibration_total_value(&[
            (a.x.a_w_m_s2, Axis::X.comfort_factor()),
            (a.y.a_w_m_s2, Axis::Y.comfort_factor()),
            (a.z.a_w_m_s2, Axis::Z.comfort_factor()),
        ])
    });
    Ok(SeatSummary {
        rms_m_s2,
        a_rms_m_s2: rms_m_s2,
        peak_m_s2: peak_abs(x),
        iso,
        iso_note,
        a_v_m_s2,
        a_v_comfort: a_v_m_s2.map(comfort::comfort_bands),
        axes,
    })
}

fn acceleration(
    series: &Series,
    body: &str,
    facts: &ModelFacts,
) -> Result<AccelerationSummary, MissingChannel> {
    let x = series.channel(&facts.model, &format!("{body}.acceleration_m_s2"))?;
    // An angle the model has must be in its series; one it lacks is null.
    let angle = |axis: &str| -> Result<Option<f64>, MissingChannel> {
        let name = format!("{body}_{axis}");
        if facts.angles.contains(&name) {
            Ok(Some(rms(
                series.channel(&facts.model, &format!("{name}.angle_rad"))?
            )))
        } else {
            Ok(None)
        }
    };
    Ok(AccelerationSummary {
        rms_m_s2: rms(x),
        peak_m_s2: peak_abs(x),
        pitch_rms_rad: angle("pitch")?,
        roll_rms_rad: angle("roll")?,
    })
}

/// Summarises one model's series.
pub fn summarise(series: &Series, facts: ModelFacts) -> Result<ModelSummary, MissingChannel> {
    let mut elements = BTreeMap::new();
    for (name, members) in &facts.elements {
        let (mut max_ext, mut max_comp, mut max_force, mut stat, mut n) =
            (0.0f64, 0.0f64, 0.0f64, 0.0, 0);
        for m in members {
            let d = series.channel(&facts.model, &names::deflection(m))?;
            max_ext = d.iter().fold(max_ext, |a, v| a.max(*v));
            max_comp = d.iter().fold(max_comp, |a, v| a.max(-*v));
            max_force = max_force.max(peak_abs(series.channel(&facts.model, &names::force(m))?));
            stat += series.static_force_n.get(m).copied().unwrap_or(0.0);
            n += 1;
        }
        if n == 0 {
            continue;
        }
        elements.insert(
            name.clone(),
            ElementSummary {
                max_deflection_m: max_ext.max(max_comp),
                max_compression_m: max_comp,
                max_extension_m: max_ext,
                static_force_n: stat / n as f64,
                max_dynamic_force_n: max_force,
            },
        );
    }
    let mut tyres = BTreeMap::new();
    for (name, members) in &facts.tyres {
        let mut worst: Option<TyreSummary> = None;
        for m in members {
            let load = series.channel(&facts.model, &names::tyre_load(m))?;
            let static_load = series.static_force_n.get(m).copied().unwrap_or(0.0);
            let dynamic: Vec<f64> = load.iter().map(|l| l - static_load).collect();
            let first = load.iter().position(|l| *l < 0.0);
            let dyn_rms = rms(&dynamic);
            let t = TyreSummary {
                static_load_n: static_load,
                min_load_n: load.iter().copied().fold(f64::INFINITY, f64::min),
                dynamic_load_rms_n: dyn_rms,
                load_variation: if static_load > 0.0 {
                    dyn_rms / static_load
                } else {
                    f64::NAN
                },
                tensile: first.is_some(),
                first_tensile_s: first.map(|i| series.time_s[i]),
            };
            worst = Some(match worst {
                None => t,
                Some(w) => TyreSummary {
                    static_load_n: 0.5 * (w.static_load_n + t.static_load_n),
                    min_load_n: w.min_load_n.min(t.min_load_n),
                    dynamic_load_rms_n: w.dynamic_load_rms_n.max(t.dynamic_load_rms_n),
                    load_variation: w.load_variation.max(t.load_variation),
                    tensile: w.tensile || t.tensile,
                    first_tensile_s: match (w.first_tensile_s, t.first_tensile_s) {
                        (Some(a), Some(b)) => Some(a.min(b)),
                        (a, b) => a.or(b),
                    },
                },
            });
        }
        if let Some(w) = worst {
            tyres.insert(name.clone(), w);
        }
    }
    let members = facts
        .elements
        .iter()
        .chain(&facts.tyres)
        .filter(|(name, m)| m.len() > 1 || m.first() != Some(name))
        .map(|(name, m)| (name.clone(), m.clone()))
        .collect();
    Ok(ModelSummary {
        members,
        seat: seat(series, &facts.model)?,
        cabin: acceleration(series, "cabin", &facts)?,
        chassis: acceleration(series, "chassis", &facts)?,
        elements,
        tyres,
        lift_off: facts.lift_off,
        effects: facts.effects,
        not_modelled: facts.not_modelled,
        passive_stand_ins: facts.passive_stand_ins,
        input: facts.input,
        rig: facts.rig,
    })
}

impl RunSummary {
    /// The summary as a readable text (groups listed once).
    pub fn to_text(&self) -> String {
        self.to_text_with(TextOptions::default())
    }

    /// The summary as a readable text: what was run, the models side by side when more
    /// than one ran, then each model's block.
    pub fn to_text_with(&self, options: TextOptions) -> String {
        let mut s = String::new();
        let _ = writeln!(s, "scene     {}", self.scene);
        if !self.description.is_empty() {
            let _ = writeln!(s, "          {}", self.description);
        }
        let _ = write!(s, "truck     preset {}", self.preset);
        if let Some(n) = self.scenario {
            let _ = write!(s, ", design scenario {n}");
        }
        for o in &self.overrides {
            let _ = write!(s, ", {o}");
        }
        let _ = writeln!(s);
        let _ = writeln!(
            s,
            "run       {} s at {} Hz output",
            self.duration_s, self.output_rate_hz
        );
        if let Some(c) = &self.comparison {
            let _ = writeln!(s);
            s.push_str(&c.to_text());
        }
        for (name, m) in &self.models {
            let _ = writeln!(s, "\n[{name}]");
            m.write_text(&mut s, options);
        }
        s
    }
}

/// The rows of a table of named entries, each group followed by those of its members
/// whose row differs from the group's (or by all of them), indented; entries that are
/// neither a group nor a member as themselves.
fn grouped_rows(
    entries: &[(&String, String)],
    members: &BTreeMap<String, Vec<String>>,
    options: TextOptions,
) -> Vec<String> {
    let is_member = |n: &String| members.iter().any(|(g, m)| g != n && m.contains(n));
    let row = |n: &String| entries.iter().find(|(e, _)| *e == n).map(|(_, r)| r);
    let mut out = Vec::new();
    for (name, text) in entries {
        if is_member(name) && !members.contains_key(*name) {
            continue;
        }
        out.push(format!("  {name:<22} {text}"));
        for m in members.get(*name).into_iter().flatten() {
            if m == *name {
                continue;
            }
            if let Some(r) = row(m)
                && (options.all_members || r != text)
            {
                out.push(format!("    {m:<20} {r}"));
            }
        }
    }
    out
}

impl ModelSummary {
    fn write_text(&self, s: &mut String, options: TextOptions) {
        let m = self;
        let _ = writeln!(
            s,
            "  {:<22} {:>12} {:>12}",
            "vertical acceleration", "rms m/s^2", "peak m/s^2"
        );
        let _ = writeln!(
            s,
            "  {:<22} {:>12.4} {:>12.4}",
            "seat", m.seat.rms_m_s2, m.seat.peak_m_s2
        );
        for (label, a) in [("cabin", &m.cabin), ("chassis", &m.chassis)] {
            let angle =
                |v: Option<f64>| v.map_or("not modelled".to_string(), |r| format!("{r:.5} rad"));
            let _ = writeln!(
                s,
                "  {:<22} {:>12.4} {:>12.4}   pitch rms {}, roll rms {}",
                label,
                a.rms_m_s2,
                a.peak_m_s2,
                angle(a.pitch_rms_rad),
                angle(a.roll_rms_rad)
            );
        }
        match (&m.seat.iso, &m.seat.iso_note) {
            (Some(i), _) => {
                let _ = writeln!(
                    s,
                    "  seat by ISO 2631-1 (Wk): a_w {:.4} m/s^2, VDV {:.4} m/s^1.75, MTVV {:.4} m/s^2, crest factor {:.2}: {}{}",
                    i.a_w_m_s2,
                    i.vdv_m_s1_75,
                    i.mtvv_m_s2,
                    i.crest_factor,
                    comfort::describe(&i.comfort),
                    if i.additional_methods_needed {
                        " (additional methods needed)"
                    } else {
                        ""
                    }
                );
            }
            (None, Some(note)) => {
                let _ = writeln!(s, "  seat by ISO 2631-1: not evaluated: {note}");
            }
            (None, None) => {}
        }
        let _ = writeln!(
            s,
            "  {:<22} {:>12} {:>12} {:>12}",
            "element", "travel mm", "static N", "max dyn N"
        );
        let elements: Vec<(&String, String)> = m
            .elements
            .iter()
            .map(|(g, e)| {
                (
                    g,
                    format!(
                        "{:>12.2} {:>12.0} {:>12.0}",
                        e.max_deflection_m * 1e3,
                        e.static_force_n,
                        e.max_dynamic_force_n
                    ),
                )
            })
            .collect();
        for line in grouped_rows(&elements, &m.members, options) {
            let _ = writeln!(s, "{line}");
        }
        if let Some(lift) = &m.lift_off {
            for (tyre, l) in lift {
                if let Some(t) = l.first_s {
                    let _ = writeln!(s, "  {tyre} leaves its plate at {t:.3} s");
                }
            }
            if lift.values().all(|l| !l.lifted) {
                let _ = writeln!(s, "  every tyre stays on its plate");
            }
        }
        if !m.effects.is_empty() {
            let _ = writeln!(s, "  nonlinear effects on: {}", m.effects.join(", "));
        }
        if !m.passive_stand_ins.is_empty() {
            let _ = writeln!(
                s,
                "  passive stand-ins (tangent_k, tangent_c) for: {}",
                m.passive_stand_ins.join(", ")
            );
        }
        if !m.not_modelled.is_empty() {
            let _ = writeln!(s, "  not modelled: {}", m.not_modelled.join(", "));
        }
        let tyres: Vec<(&String, String)> = m
            .tyres
            .iter()
            .map(|(g, t)| {
                let mut row = format!(
                    "static {:.0} N, min {:.0} N, load variation {:.3}",
                    t.static_load_n, t.min_load_n, t.load_variation
                );
                if let Some(ts) = t.first_tensile_s {
                    let _ = write!(row, "  TENSILE from {ts:.3} s (lift-off)");
                }
                (g, row)
            })
            .collect();
        for line in grouped_rows(&tyres, &m.members, options) {
            let _ = writeln!(s, "  tyre{}", line.strip_prefix(' ').unwrap_or(&line));
        }
    }
}
