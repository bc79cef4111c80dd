//! The summary of a run: per model, seat and cabin accelerations, every element's
//! travel, every tyre's load. Computed from [`Series`] alone, so both models are judged
//! by the same code. Serialises to the JSON that other tools read.

use std::collections::BTreeMap;
use std::fmt::Write as _;

use serde::Serialize;

use crate::comfort::{self, ComfortBand, Weighting};
use crate::dsp::{peak_abs, rms};
use crate::series::{Series, names};

/// Vertical acceleration statistics of a body.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct AccelerationSummary {
    /// Unweighted r.m.s. over the whole run (Table 5.2's quantity), m/s^2.
    pub rms_m_s2: f64,
    /// Largest absolute value, m/s^2.
    pub peak_m_s2: f64,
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
    /// Tyre groups by name.
    pub tyres: BTreeMap<String, TyreSummary>,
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
    /// Per model (`linear`, `multibody`).
    pub models: BTreeMap<String, ModelSummary>,
}

fn seat(series: &Series) -> SeatSummary {
    let x = series.get(names::SEAT_ACCELERATION).unwrap_or(&[]);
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
    SeatSummary {
        rms_m_s2,
        a_rms_m_s2: rms_m_s2,
        peak_m_s2: peak_abs(x),
        iso,
        iso_note,
    }
}

fn acceleration(series: &Series, name: &str) -> AccelerationSummary {
    let x = series.get(name).unwrap_or(&[]);
    AccelerationSummary {
        rms_m_s2: rms(x),
        peak_m_s2: peak_abs(x),
    }
}

/// Summarises one model's series.
pub fn summarise(
    series: &Series,
    element_groups: &[String],
    tyre_groups: &[String],
) -> ModelSummary {
    let mut elements = BTreeMap::new();
    for g in element_groups {
        let Some(d) = series.get(&names::deflection(g)) else {
            continue;
        };
        let f = series.get(&names::force(g)).unwrap_or(&[]);
        let max_ext = d.iter().fold(0.0f64, |m, v| m.max(*v));
        let max_comp = d.iter().fold(0.0f64, |m, v| m.max(-*v));
        elements.insert(
            g.clone(),
            ElementSummary {
                max_deflection_m: max_ext.max(max_comp),
                max_compression_m: max_comp,
                max_extension_m: max_ext,
                static_force_n: series.static_force_n.get(g).copied().unwrap_or(0.0),
                max_dynamic_force_n: peak_abs(f),
            },
        );
    }
    let mut tyres = BTreeMap::new();
    for g in tyre_groups {
        let Some(load) = series.get(&names::tyre_load(g)) else {
            continue;
        };
        let static_load = series.static_force_n.get(g).copied().unwrap_or(0.0);
        let dynamic: Vec<f64> = load.iter().map(|l| l - static_load).collect();
        let first = load.iter().position(|l| *l < 0.0);
        let dyn_rms = rms(&dynamic);
        tyres.insert(
            g.clone(),
            TyreSummary {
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
            },
        );
    }
    ModelSummary {
        seat: seat(series),
        cabin: acceleration(series, names::CABIN_ACCELERATION),
        chassis: acceleration(series, names::CHASSIS_ACCELERATION),
        elements,
        tyres,
    }
}

impl RunSummary {
    /// The summary as a readable text.
    pub fn to_text(&self) -> String {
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
        for (name, m) in &self.models {
            let _ = writeln!(s, "\n[{name}]");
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
                let _ = writeln!(
                    s,
                    "  {:<22} {:>12.4} {:>12.4}",
                    label, a.rms_m_s2, a.peak_m_s2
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
            for (g, e) in &m.elements {
                let _ = writeln!(
                    s,
                    "  {:<22} {:>12.2} {:>12.0} {:>12.0}",
                    g,
                    e.max_deflection_m * 1e3,
                    e.static_force_n,
                    e.max_dynamic_force_n
                );
            }
            for (g, t) in &m.tyres {
                let _ = write!(
                    s,
                    "  tyre {:<17} static {:.0} N, min {:.0} N, load variation {:.3}",
                    g, t.static_load_n, t.min_load_n, t.load_variation
                );
                if let Some(ts) = t.first_tensile_s {
                    let _ = write!(s, "  TENSILE from {ts:.3} s (lift-off)");
                }
                let _ = writeln!(s);
            }
        }
        s
    }
}
