//! A grid over the cabin-mount rate and damping: the seat's Wk-weighted a_w, the seat
//! damped natural frequency and the cabin-mount travel of every design, the constraints
//! an engineer must respect (rattle space, a seat frequency of at least 1 Hz against
//! motion sickness, Section 4.2) and the best design under them (Figures 5.3 and 6.7,
//! with the FRF families of Figures 4.27 and 4.28).
//!
//! On a scene (the thesis bump by default) every design is run in time, by the linear
//! model (its exact discretisation) or the multibody one. On an ISO 8608 road the linear
//! model is evaluated exactly in the frequency domain,
//! `a_w^2 = int |Wk(f)|^2 |H_a(f)|^2 S_y(f) df`, with `H_a` the seat acceleration per
//! unit road input (rear input delayed by wheelbase / speed), `S_y(f) = Gd(f/v) / v` the
//! road's temporal PSD (halved for the axle mean of independent tracks), and the
//! optimum is cross-checked by a run in time on a realisation of that road.

mod charts;
mod evaluate;
mod optimum;
mod road;
mod table;

use std::path::Path;

use rayon::prelude::*;
use serde::Serialize;

use super::{GridAxis, StudyError, progress};
use crate::dsp::frequency_grid;
use crate::excitation::{ExcitationSpec, Iso8608Spec, KMH_TO_M_S, PlateSelection};
use crate::excitation::{RoadClass, TrackCoherence, reference_psd_m3};
use crate::linear::{
    FrfOutput, HalfTruck, HalfTruckDof, LANES, MountSweep, Quantity, RoadInput, StudyRoad,
    study_responses,
};
use crate::plot::{self, Boundary, Line, Mark};
use crate::run::{road_samples, run_scene};
use crate::scene::{ModelKind, Scene};
use crate::vehicle::{Description, Override};

pub use charts::plot;
pub use road::{IsoRoad, Road};
pub use table::csv;

use evaluate::{Evaluation, FrequencyDomain, linear_time, multibody, seat_damped_hz};
use optimum::{base_design, best, judge, optimum as optimum_of};

/// The element groups a sweep sets: the front and the rear cabin mounts.
pub const CABIN_MOUNTS: [&str; 2] = [
    crate::kinds::groups::CABIN_MOUNT_FRONT,
    crate::kinds::groups::CABIN_MOUNT_REAR,
];
/// Rattle space when the mounts do not state their travel, m.
pub const DEFAULT_RATTLE_SPACE_M: f64 = 0.04;

/// Most designs a linear sweep in time may have: about 0.18 ms of CPU each for a 10 s scene,
/// 40 000 take about 4 s on two cores.
pub const MAX_POINTS_LINEAR_TIME: usize = 40_000;
/// Most designs a linear sweep in the frequency domain may have (about 20 us each).
pub const MAX_POINTS_FREQUENCY: usize = 1_000_000;
/// Most designs a multibody sweep may have: about 0.05 s each for a 10 s scene, 2 500
/// take a minute on two cores, longer scenes proportionally more.
pub const MAX_POINTS_MULTIBODY: usize = 2_500;
/// Most curves in an FRF family or in the a_w-over-damping chart (evenly chosen).
pub const MAX_CURVES: usize = 8;
/// Frequencies of the frequency-domain integral (logarithmic over the road's band).
pub const FREQUENCY_POINTS: usize = 800;

/// Which cabin mounts a grid point sets.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Mounts {
    /// Front and rear mounts alike (the thesis' design scenarios, Figure 5.3).
    Both,
    /// The front mounts only; the rear keep the truck's values.
    Front,
    /// The rear mounts only; the front keep the truck's values.
    Rear,
}

/// Which model evaluates the designs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum SweepModel {
    /// The 7-DOF half truck.
    Linear,
    /// The 3D truck in rapier.
    Multibody,
}

/// The constraints on a design.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Constraints {
    /// Largest cabin-mount travel allowed (the rattle space), m. On a random road the
    /// travel is three standard deviations of the deflection.
    pub max_travel_m: f64,
    /// Lowest seat damped natural frequency allowed (motion sickness, Section 4.2), Hz.
    pub min_seat_hz: f64,
}

impl Constraints {
    /// The rattle space of the truck's cabin mounts (their travel to the bump stops, their
    /// own or the end stops beside them) and 1 Hz.
    pub fn for_truck(truck: &crate::vehicle::Truck) -> Self {
        // The cab's rattle space: its mounts' own stops, or the end stops beside them
        // (between the same two links: the full truck's cab buffers and straps).
        let mounts: Vec<_> = CABIN_MOUNTS.iter().flat_map(|g| truck.group(g)).collect();
        let beside = |e: &crate::vehicle::ForceElement| {
            e.role == crate::vehicle::ElementRole::EndStop
                && mounts
                    .iter()
                    .any(|m| m.parent == e.parent && m.child == e.child)
        };
        let travel = truck
            .elements
            .iter()
            .filter(|e| mounts.iter().any(|m| m.name == e.name) || beside(e))
            .filter_map(|e| e.travel_m())
            .fold(f64::INFINITY, f64::min);
        Constraints {
            max_travel_m: if travel.is_finite() {
                travel
            } else {
                DEFAULT_RATTLE_SPACE_M
            },
            min_seat_hz: 1.0,
        }
    }
}

/// A sweep to run.
#[derive(Debug, Clone)]
pub struct SweepSpec {
    /// Cabin-mount rate per mount, N/m.
    pub k: GridAxis,
    /// Cabin-mount damping per mount, N s/m.
    pub c: GridAxis,
    /// Which mounts the grid sets.
    pub mounts: Mounts,
    /// Which model evaluates the designs.
    pub model: SweepModel,
    /// The road.
    pub road: Road,
    /// The constraints; `None`: [`Constraints::for_truck`].
    pub constraints: Option<Constraints>,
    /// On an ISO 8608 road, run the linear optimum in time as a cross-check of the
    /// frequency domain.
    pub cross_check: bool,
}

/// One design of the grid.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DesignPoint {
    /// Cabin-mount rate per mount, N/m.
    pub k: f64,
    /// Cabin-mount damping per mount, N s/m.
    pub c: f64,
    /// Seat Wk-weighted r.m.s., m/s^2 (null when the run failed).
    pub a_w_m_s2: Option<f64>,
    /// Seat unweighted r.m.s., m/s^2.
    pub rms_m_s2: Option<f64>,
    /// Largest cabin-mount travel, m (on a random road: three standard deviations).
    pub max_travel_m: Option<f64>,
    /// Seat damped natural frequency of the half truck (Table 4.4's quantity), Hz.
    pub seat_damped_hz: Option<f64>,
    /// Whether the design meets the constraints.
    pub feasible: bool,
    /// Why it does not, or why it failed.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub violations: Vec<String>,
}

/// The best design.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Optimum {
    /// Cabin-mount rate per mount, N/m.
    pub k: f64,
    /// Cabin-mount damping per mount, N s/m.
    pub c: f64,
    /// Its seat a_w, m/s^2.
    pub a_w_m_s2: f64,
    /// Whether it meets the constraints (false: no design of the grid does, and this is
    /// the best regardless of them).
    pub feasible: bool,
    /// Its cabin-mount travel, m.
    pub max_travel_m: Option<f64>,
    /// Its seat damped natural frequency, Hz.
    pub seat_damped_hz: Option<f64>,
    /// Change of a_w against the truck as described (the base design), %.
    pub a_w_change_percent: Option<f64>,
}

/// The frequency-domain a_w of the optimum against a run in time on the road.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CrossCheck {
    /// From the FRF and the road PSD, m/s^2.
    pub frequency_domain_a_w_m_s2: f64,
    /// From a run in time on one realisation of the road, m/s^2.
    pub time_domain_a_w_m_s2: f64,
    /// Their difference, % of the frequency-domain value.
    pub difference_percent: f64,
    /// Length of the run, s.
    pub duration_s: f64,
    /// Seed of the realisation.
    pub seed: u64,
}

/// The base design: the truck's own mounts.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BaseDesign {
    /// Front mount rate, N/m.
    pub k5: f64,
    /// Front mount damping, N s/m.
    pub c5: f64,
    /// Rear mount rate, N/m.
    pub k6: f64,
    /// Rear mount damping, N s/m.
    pub c6: f64,
    /// Its seat a_w, m/s^2.
    pub a_w_m_s2: Option<f64>,
}

/// The result of a sweep.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SweepResult {
    /// The model that evaluated the designs.
    pub model: SweepModel,
    /// How: `time_domain` or `frequency_domain`.
    pub method: &'static str,
    /// The road.
    pub road: String,
    /// Which mounts the grid set.
    pub mounts: Mounts,
    /// The rates, N/m.
    pub k_values: Vec<f64>,
    /// The dampings, N s/m.
    pub c_values: Vec<f64>,
    /// The constraints.
    pub constraints: Constraints,
    /// The designs, `k` outer, `c` inner (`grid[i * c_values.len() + j]`).
    pub grid: Vec<DesignPoint>,
    /// The best feasible design (or the best of all, `feasible: false`, if none is).
    pub optimum: Option<Optimum>,
    /// The best design regardless of the constraints.
    pub unconstrained_optimum: Option<Optimum>,
    /// The truck's own design.
    pub base: BaseDesign,
    /// The frequency-domain optimum against a run in time (ISO 8608 roads).
    pub cross_check: Option<CrossCheck>,
}

impl SweepResult {
    /// The design at rate index `i`, damping index `j`.
    pub fn at(&self, i: usize, j: usize) -> &DesignPoint {
        &self.grid[i * self.c_values.len() + j]
    }

    /// `f` of every design, as `[rate index][damping index]`.
    pub fn over_grid<T>(&self, f: impl Fn(&DesignPoint) -> T) -> Vec<Vec<T>> {
        self.grid
            .chunks(self.c_values.len().max(1))
            .map(|row| row.iter().map(&f).collect())
            .collect()
    }
}

/// The grid's limit for a model and method, with the reason.
fn limit(model: SweepModel, frequency_domain: bool) -> (usize, &'static str) {
    match (model, frequency_domain) {
        (SweepModel::Linear, true) => (
            MAX_POINTS_FREQUENCY,
            "a frequency-domain design costs about 20 us; a million take tens of seconds",
        ),
        (SweepModel::Linear, false) => (
            MAX_POINTS_LINEAR_TIME,
            "a linear design run in time costs about 0.18 ms per 10 s of road; 40 000 take seconds",
        ),
        (SweepModel::Multibody, _) => (
            MAX_POINTS_MULTIBODY,
            "a multibody design costs about 0.05 s per 10 s of road; 2 500 take minutes on two cores (use --model linear for finer grids)",
        ),
    }
}

/// The four mount values of a grid point.
fn mount_values(mounts: Mounts, base: [f64; 4], k: f64, c: f64) -> [f64; 4] {
    let [k5, c5, k6, c6] = base;
    match mounts {
        Mounts::Both => [k, c, k, c],
        Mounts::Front => [k, c, k6, c6],
        Mounts::Rear => [k5, c5, k, c],
    }
}

fn with_mounts(half: &HalfTruck, v: [f64; 4]) -> Result<HalfTruck, StudyError> {
    let [front, rear] = CABIN_MOUNTS;
    Ok(half
        .with_element(front, v[0], v[1])?
        .with_element(rear, v[2], v[3])?)
}

/// Designs evaluated one at a time by `evaluate`, each with its seat damped frequency.
fn one_by_one(
    half: &HalfTruck,
    values: &[[f64; 4]],
    evaluate: impl Fn([f64; 4]) -> Evaluation,
) -> Vec<(Evaluation, Option<f64>)> {
    values
        .iter()
        .map(|&v| match with_mounts(half, v) {
            Ok(h) => (evaluate(v), seat_damped_hz(&h)),
            Err(e) => (Evaluation::failed(e), None),
        })
        .collect()
}

fn overrides(v: [f64; 4]) -> Vec<Override> {
    let set = |target: &str, field: &str, value: f64| Override {
        target: target.to_string(),
        field: field.to_string(),
        value,
        origin: "sweep".to_string(),
    };
    let [front, rear] = CABIN_MOUNTS;
    vec![
        set(front, "k", v[0]),
        set(front, "c", v[1]),
        set(rear, "k", v[2]),
        set(rear, "c", v[3]),
    ]
}

/// Runs a sweep on `scene` (its truck, step, rate and effects; its excitation when the
/// road is [`Road::Scene`]).
pub fn run(
    scene: &Scene,
    description: &Description,
    spec: &SweepSpec,
) -> Result<SweepResult, StudyError> {
    let frequency_domain = matches!(
        (spec.model, &spec.road),
        (SweepModel::Linear, Road::Iso8608(_))
    );
    check_grid(spec, frequency_domain)?;
    let (truck, half, base_values) = base_design(scene, description)?;
    let constraints = spec
        .constraints
        .unwrap_or_else(|| Constraints::for_truck(&truck));
    if !(constraints.max_travel_m > 0.0 && constraints.min_seat_hz >= 0.0) {
        return Err(StudyError::Argument(format!(
            "constraints: travel {} m must be positive, seat frequency {} Hz not negative",
            constraints.max_travel_m, constraints.min_seat_hz
        )));
    }
    let ks = spec.k.values();
    let cs = spec.c.values();
    let designs: Vec<(f64, f64)> = ks
        .iter()
        .flat_map(|&k| cs.iter().map(move |&c| (k, c)))
        .collect();
    let (prepared, road_label) = PreparedRoad::new(spec, scene, &truck, &half)?;
    // A few designs at a time (the linear model in time steps them together): each
    // design's evaluation and its seat damped natural frequency.
    let evaluate = |values: &[[f64; 4]]| -> Vec<(Evaluation, Option<f64>)> {
        match &prepared {
            PreparedRoad::Time(road) => linear_time(&half, road, values),
            PreparedRoad::Frequency(fd) => one_by_one(&half, values, |v| fd.evaluate(v)),
            PreparedRoad::Multibody(s) => {
                one_by_one(&half, values, |v| multibody(s, description, v))
            }
        }
    };

    let bar = progress(designs.len() as u64, "sweep");
    let values: Vec<[f64; 4]> = designs
        .iter()
        .map(|&(k, c)| mount_values(spec.mounts, base_values, k, c))
        .collect();
    let grid: Vec<DesignPoint> = designs
        .par_chunks(LANES)
        .zip(values.par_chunks(LANES))
        .flat_map_iter(|(points, values)| {
            let evaluations = evaluate(values);
            bar.inc(points.len() as u64);
            points
                .iter()
                .zip(evaluations)
                .map(|(&(k, c), (e, hz))| judge(k, c, e, hz, &constraints))
                .collect::<Vec<_>>()
        })
        .collect();
    bar.finish_and_clear();

    let (base_eval, _) = evaluate(&[base_values])
        .pop()
        .expect("one evaluation per design");
    let base = BaseDesign {
        k5: base_values[0],
        c5: base_values[1],
        k6: base_values[2],
        c6: base_values[3],
        a_w_m_s2: base_eval.a_w_m_s2,
    };
    let best_feasible = best(grid.iter().filter(|p| p.feasible));
    let best_any = best(grid.iter());
    let optimum_point = best_feasible.or(best_any);
    let cross_check = match (&spec.road, optimum_point, frequency_domain) {
        (Road::Iso8608(r), Some(p), true) if spec.cross_check => {
            let v = mount_values(spec.mounts, base_values, p.k, p.c);
            time_domain_check(scene, description, r, v, p.a_w_m_s2)?
        }
        _ => None,
    };
    Ok(SweepResult {
        model: spec.model,
        method: if frequency_domain {
            "frequency_domain"
        } else {
            "time_domain"
        },
        road: road_label,
        mounts: spec.mounts,
        k_values: ks,
        c_values: cs,
        constraints,
        optimum: optimum_point.map(|p| optimum_of(p, base.a_w_m_s2)),
        unconstrained_optimum: best_any.map(|p| optimum_of(p, base.a_w_m_s2)),
        base,
        cross_check,
        grid,
    })
}

/// Refuses a grid larger than the method can run, or one whose rates start at none.
fn check_grid(spec: &SweepSpec, frequency_domain: bool) -> Result<(), StudyError> {
    let points = spec.k.n.saturating_mul(spec.c.n);
    let (max, why) = limit(spec.model, frequency_domain);
    if points > max {
        return Err(StudyError::Argument(format!(
            "{} x {} = {points} designs exceed the limit of {max} for this sweep: {why}",
            spec.k.n, spec.c.n
        )));
    }
    if spec.k.from <= 0.0 {
        return Err(StudyError::Argument(format!(
            "--k from {} N/m: a cabin mount needs a positive rate to carry the cabin",
            spec.k.from
        )));
    }
    Ok(())
}

/// The road, prepared once for all designs: the scene's plates sampled for the half truck
/// in time, the ISO 8608 road's spectra for it in frequency, or the scene the 3D truck
/// runs.
enum PreparedRoad {
    Time(StudyRoad),
    Frequency(Box<FrequencyDomain>),
    Multibody(Box<Scene>),
}

impl PreparedRoad {
    /// The prepared road and its label in the result.
    fn new(
        spec: &SweepSpec,
        scene: &Scene,
        truck: &crate::vehicle::Truck,
        half: &HalfTruck,
    ) -> Result<(Self, String), StudyError> {
        Ok(match (&spec.road, spec.model) {
            (Road::Scene, SweepModel::Linear) => {
                let ex = scene
                    .excitation(truck, scene.output_step_s())
                    .map_err(crate::run::RunError::from)?;
                let plates =
                    ex.sample(&truck.plates, scene.output_step_s(), scene.output_samples());
                (
                    PreparedRoad::Time(StudyRoad::new(road_samples(&plates))?),
                    scene_label(scene),
                )
            }
            (Road::Scene, SweepModel::Multibody) => (
                PreparedRoad::Multibody(Box::new(scene.clone())),
                scene_label(scene),
            ),
            (Road::Iso8608(r), SweepModel::Linear) => (
                PreparedRoad::Frequency(Box::new(FrequencyDomain::new(half, r)?)),
                r.label(),
            ),
            (Road::Iso8608(r), SweepModel::Multibody) => {
                r.class()?;
                (
                    PreparedRoad::Multibody(Box::new(r.scene(scene, r.duration_s)?)),
                    r.label(),
                )
            }
        })
    }
}

/// The frequency-domain optimum checked by a run of the half truck in time on the same
/// ISO 8608 road (`--cross-check`).
fn time_domain_check(
    scene: &Scene,
    description: &Description,
    road: &IsoRoad,
    mounts: [f64; 4],
    frequency_a_w_m_s2: Option<f64>,
) -> Result<Option<CrossCheck>, StudyError> {
    let s = road
        .scene(scene, road.duration_s)?
        .with_cli(None, None, overrides(mounts));
    let out = run_scene(&s, description, &[ModelKind::Linear])?;
    let summary = out.summary();
    let time = summary
        .models
        .get("linear")
        .and_then(|m| m.seat.iso.as_ref())
        .map(|i| i.a_w_m_s2);
    Ok(match (time, frequency_a_w_m_s2) {
        (Some(t), Some(f)) => Some(CrossCheck {
            frequency_domain_a_w_m_s2: f,
            time_domain_a_w_m_s2: t,
            difference_percent: super::change_percent(t, f),
            duration_s: road.duration_s,
            seed: road.seed,
        }),
        _ => None,
    })
}

fn scene_label(scene: &Scene) -> String {
    format!("{} ({})", scene.description, scene.path.display())
}
