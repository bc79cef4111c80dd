//! `truckride compare`: the linear half truck against the multibody truck across bump
//! heights and speeds, and which nonlinear effect makes them differ.

use std::path::PathBuf;

use anyhow::Result;
use clap::Args;
use truckride::study::compare::{
    self, CompareResult, CompareSpec, DEFAULT_HEIGHTS_M, DEFAULT_SPEEDS_KMH,
};

use super::{StudyOutputArgs, TruckArgs};
use truckride::excitation::TyreEnvelope;

#[derive(Debug, Clone, Copy, clap::ValueEnum)]
enum EnvelopeArg {
    /// The plate follows the road under the wheel centre (the thesis).
    Point,
    /// A rigid disc of the tyre's radius.
    Disc,
    /// The disc averaged over the tyre's contact length.
    Flexible,
}

#[derive(Debug, Args)]
pub struct CompareArgs {
    /// Scene file giving the truck, step and rate (its excitation is replaced by the
    /// bumps) [default: scenes/bump-10kmh.toml].
    scene: Option<PathBuf>,
    /// Bump heights, m, comma-separated [default: 0.01,0.03,0.05,0.10,0.15].
    #[arg(long, value_delimiter = ',', value_name = "M,M,...")]
    heights_m: Vec<f64>,
    /// Driving speeds, km/h, comma-separated [default: 5,10,20,40,60].
    #[arg(long, value_delimiter = ',', value_name = "KMH,KMH,...")]
    speeds_kmh: Vec<f64>,
    /// Bump length, m.
    #[arg(long, default_value_t = 0.5)]
    length_m: f64,
    /// Skip switching each effect off in turn (one multibody run per bump instead of
    /// eight; the events are still reported).
    #[arg(long)]
    no_attribution: bool,
    /// How the 3D truck's tyres meet the bumps: point (the thesis), disc or flexible;
    /// the half truck's follow them as points, and the envelope's share of the
    /// difference is reported beside the other effects.
    #[arg(long, value_enum, default_value = "point")]
    tyre_envelope: EnvelopeArg,
    #[command(flatten)]
    truck: TruckArgs,
    #[command(flatten)]
    out: StudyOutputArgs,
}

pub fn run(a: CompareArgs) -> Result<()> {
    let (scene, description) = a.truck.scene(a.scene.as_ref())?;
    let spec = CompareSpec {
        heights_m: if a.heights_m.is_empty() {
            DEFAULT_HEIGHTS_M.to_vec()
        } else {
            a.heights_m.clone()
        },
        speeds_kmh: if a.speeds_kmh.is_empty() {
            DEFAULT_SPEEDS_KMH.to_vec()
        } else {
            a.speeds_kmh.clone()
        },
        length_m: a.length_m,
        attribute: !a.no_attribution,
        tyre_envelope: match a.tyre_envelope {
            EnvelopeArg::Point => TyreEnvelope::Point,
            EnvelopeArg::Disc => TyreEnvelope::Disc,
            EnvelopeArg::Flexible => TyreEnvelope::Flexible,
        },
    };
    super::warn(description.warnings());
    let mut set = truckride::output::OutputSet::new();
    super::register_inputs(&mut set, &description, Some(&scene));
    a.out.declare(&mut set)?;
    let result = compare::run(&scene, &description, &spec)?;
    a.out.finish(
        set,
        serde_json::to_value(&result)?,
        || compare::csv(&result),
        |d| compare::plot(&result, d),
        || text(&result),
    )
}

fn text(r: &CompareResult) -> String {
    use std::fmt::Write as _;
    let mut s = String::new();
    let _ = writeln!(
        s,
        "Linear half truck against the multibody truck: cosine bumps {} m long on all plates",
        r.length_m
    );
    let _ = writeln!(
        s,
        "{:>7} {:>6} {:>9} {:>9} {:>6} {:>7}  {:<28} acting effects (change of mb rms when off, %)",
        "bump mm", "km/h", "lin m/s2", "mb m/s2", "ratio", "rot mrad", "events",
    );
    for c in &r.cells {
        let mut events = Vec::new();
        if !c.events.lift_off.is_empty() {
            events.push(format!("lift-off {}", c.events.lift_off.join(",")));
        }
        if !c.events.bump_stop.is_empty() {
            events.push(format!("stop {}", c.events.bump_stop.join(",")));
        }
        let acting: Vec<String> = c
            .acting
            .iter()
            .map(|a| match c.effects.get(a) {
                Some(v) => format!("{a} {v:+.1}"),
                None => a.clone(),
            })
            .collect();
        let _ = writeln!(
            s,
            "{:>7.0} {:>6.0} {:>9.3} {:>9.3} {:>6.3} {:>7.1}  {:<28} {}",
            c.height_m * 1e3,
            c.speed_kmh,
            c.linear_rms_m_s2,
            c.multibody_rms_m_s2,
            c.rms_ratio,
            c.events.max_rotation_rad * 1e3,
            if events.is_empty() {
                "-".to_string()
            } else {
                events.join("; ")
            },
            if acting.is_empty() {
                "none".to_string()
            } else {
                acting.join(", ")
            }
        );
    }
    let _ = writeln!(
        s,
        "ratio: multibody over linear seat r.m.s.; rot: largest chassis or cabin pitch/roll; an effect acts when an event shows it or switching it off changes the seat r.m.s. by at least {} %",
        compare::ACTING_THRESHOLD_PERCENT
    );
    s
}
