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

use std::path::Path;

use rayon::prelude::*;
use serde::Serialize;

use super::{GridAxis, StudyError, progress};
use crate::comfort::{self, Weighting};
use crate::dsp::{frequency_grid, rms};
use crate::excitation::{ExcitationSpec, Iso8608Spec, KMH_TO_M_S, PlateSelection};
use crate::excitation::{RoadClass, TrackCoherence, reference_psd_m3};
use crate::linear::{
    FrfOutput, HalfTruck, HalfTruckDof, MountSweep, Quantity, RoadInput, RoadSamples,
};
use crate::plot::{self, Boundary, Line, Mark};
use crate::run::{road_samples, run_scene};
use crate::scene::{ModelKind, Scene};
use crate::vehicle::{Description, Override};

/// The element groups a sweep sets: the front and the rear cabin mounts.
pub const CABIN_MOUNTS: [&str; 2] = [
    crate::kinds::groups::CABIN_MOUNT_FRONT,
    crate::kinds::groups::CABIN_MOUNT_REAR,
];
/// Rattle space when the mounts do not state their travel, m.
pub const DEFAULT_RATTLE_SPACE_M: f64 = 0.04;

/// Most designs a linear sweep in time may have: about 0.3 ms each for a 10 s scene,
/// 40 000 take a minute on two cores.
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

/// The road of a sweep.
#[derive(Debug, Clone, PartialEq)]
pub enum Road {
    /// The sweep's scene as it is (its own excitation), run in time.
    Scene,
    /// An ISO 8608 road.
    Iso8608(IsoRoad),
}

/// An ISO 8608 road at a speed.
#[derive(Debug, Clone, PartialEq)]
pub struct IsoRoad {
    /// Class, `A`..`H`.
    pub class: String,
    /// Driving speed, km/h.
    pub speed_kmh: f64,
    /// Left and right tracks.
    pub tracks: TrackCoherence,
    /// Band of the road, cycle/m.
    pub n_min_cycles_per_m: f64,
    /// Band of the road, cycle/m.
    pub n_max_cycles_per_m: f64,
    /// Seed of the realisation run in time.
    pub seed: u64,
    /// Length in time of the realisation run in time, s.
    pub duration_s: f64,
}

impl IsoRoad {
    /// Class C-style road at `speed_kmh` with the scene-file defaults (band 0.011 to 2.83
    /// cycle/m, independent tracks, seed 1, 600 s).
    pub fn new(class: &str, speed_kmh: f64) -> Self {
        IsoRoad {
            class: class.to_string(),
            speed_kmh,
            tracks: TrackCoherence::Independent,
            n_min_cycles_per_m: 0.011,
            n_max_cycles_per_m: 2.83,
            seed: 1,
            duration_s: 600.0,
        }
    }

    fn class(&self) -> Result<RoadClass, StudyError> {
        RoadClass::parse(&self.class).ok_or_else(|| {
            StudyError::Argument(format!(
                "road class '{}': use A, B, C, D, E, F, G or H (ISO 8608)",
                self.class
            ))
        })
    }

    fn speed_m_s(&self) -> Result<f64, StudyError> {
        if !(self.speed_kmh.is_finite() && self.speed_kmh > 0.0) {
            return Err(StudyError::Argument(format!(
                "road speed {} km/h must be positive",
                self.speed_kmh
            )));
        }
        Ok(self.speed_kmh * KMH_TO_M_S)
    }

    /// The one-sided PSD of an axle's input (the mean of its two plates) at temporal
    /// frequency `f_hz`, m^2/Hz: `Gd(f/v) / v`, halved for independent tracks.
    pub fn axle_input_psd_m2_hz(&self, f_hz: f64) -> Result<f64, StudyError> {
        let v = self.speed_m_s()?;
        let n = f_hz / v;
        if n < self.n_min_cycles_per_m || n > self.n_max_cycles_per_m {
            return Ok(0.0);
        }
        let coherence = match self.tracks {
            TrackCoherence::Identical => 1.0,
            TrackCoherence::Independent => 0.5,
        };
        Ok(coherence * reference_psd_m3(self.class()?, n) / v)
    }

    fn label(&self) -> String {
        let tracks = match self.tracks {
            TrackCoherence::Identical => "identical",
            TrackCoherence::Independent => "independent",
        };
        format!(
            "ISO 8608 class {} at {} km/h, {tracks} tracks",
            self.class.to_ascii_uppercase(),
            self.speed_kmh
        )
    }

    /// The sweep's scene with this road as its only excitation.
    fn scene(&self, base: &Scene, duration_s: f64) -> Result<Scene, StudyError> {
        let v = self.speed_m_s()?;
        let mut s = base.clone();
        s.duration_s = duration_s;
        s.excitation = vec![ExcitationSpec::Iso8608(Iso8608Spec {
            class: self.class.clone(),
            speed_kmh: self.speed_kmh,
            seed: self.seed,
            tracks: self.tracks,
            n_min_cycles_per_m: self.n_min_cycles_per_m,
            n_max_cycles_per_m: self.n_max_cycles_per_m,
            start_s: 0.0,
            plates: PlateSelection::all(),
        })];
        // Twenty samples per shortest wavelength, at least the scene's rate.
        let rate = (20.0 * self.n_max_cycles_per_m * v).ceil();
        if rate > s.output_rate_hz {
            s.output_rate_hz = rate;
        }
        s.description = self.label();
        Ok(s)
    }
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
    /// The rattle space of the truck's cabin mounts (their travel to the bump stops) and
    /// 1 Hz.
    pub fn for_truck(truck: &crate::vehicle::Truck) -> Self {
        let travel = CABIN_MOUNTS
            .iter()
            .flat_map(|g| truck.group(g).filter_map(|e| e.travel_m()))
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
            "a linear design run in time costs about 0.3 ms per 10 s of road; 40 000 take minutes",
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

/// What one design gives.
#[derive(Debug, Clone, Default)]
struct Evaluation {
    a_w_m_s2: Option<f64>,
    rms_m_s2: Option<f64>,
    max_travel_m: Option<f64>,
    error: Option<String>,
}

impl Evaluation {
    fn failed(why: impl std::fmt::Display) -> Self {
        Evaluation {
            error: Some(why.to_string()),
            ..Evaluation::default()
        }
    }
}

/// The linear model run in time on sampled road inputs: the seat's Wk-weighted r.m.s.
/// (only a_w is needed here, not the whole ISO evaluation) and the mount travel.
fn linear_time(half: &HalfTruck, road: &RoadSamples) -> Evaluation {
    let run = || -> Result<Evaluation, StudyError> {
        let r = half.simulate(road)?;
        let seat = r.acceleration(HalfTruckDof::Seat);
        let a_w = rms(&comfort::weighted(&seat, Weighting::Wk, 1.0 / road.step_s)?);
        let travel = CABIN_MOUNTS
            .iter()
            .filter_map(|n| half.element_index(n))
            .map(|i| crate::dsp::peak_abs(&r.deflection(i)))
            .fold(0.0, f64::max);
        Ok(Evaluation {
            a_w_m_s2: Some(a_w),
            rms_m_s2: Some(rms(&seat)),
            max_travel_m: Some(travel),
            error: None,
        })
    };
    run().unwrap_or_else(Evaluation::failed)
}

/// Precomputed frequency-domain weights of an ISO 8608 road.
struct FrequencyDomain {
    sweep: MountSweep,
    /// Trapezoid weight times the road PSD at each frequency, m^2.
    weight_m2: Vec<f64>,
    /// |Wk|^2 at each frequency.
    wk2: Vec<f64>,
}

impl FrequencyDomain {
    fn new(half: &HalfTruck, road: &IsoRoad) -> Result<Self, StudyError> {
        let v = road.speed_m_s()?;
        road.class()?;
        if !(road.n_min_cycles_per_m > 0.0 && road.n_max_cycles_per_m > road.n_min_cycles_per_m) {
            return Err(StudyError::Argument(format!(
                "road band {} to {} cycle/m must be positive and increasing",
                road.n_min_cycles_per_m, road.n_max_cycles_per_m
            )));
        }
        let f = frequency_grid(
            road.n_min_cycles_per_m * v,
            road.n_max_cycles_per_m * v,
            FREQUENCY_POINTS,
            true,
        );
        let sweep = MountSweep::new(half, RoadInput::at_speed(half.wheelbase_m, v)?, &f)?;
        let n = f.len();
        let mut weight_m2 = vec![0.0; n];
        for i in 0..n {
            let lo = if i > 0 { 0.5 * (f[i] - f[i - 1]) } else { 0.0 };
            let hi = if i + 1 < n {
                0.5 * (f[i + 1] - f[i])
            } else {
                0.0
            };
            weight_m2[i] = (lo + hi) * road.axle_input_psd_m2_hz(f[i])?;
        }
        let wk2 = f
            .iter()
            .map(|&x| Weighting::Wk.magnitude(x).powi(2))
            .collect();
        Ok(FrequencyDomain {
            sweep,
            weight_m2,
            wk2,
        })
    }

    /// a_w, r.m.s. and 3-sigma mount travel of a design.
    fn evaluate(&self, v: [f64; 4]) -> Evaluation {
        let r = self.sweep.response(v[0], v[1], v[2], v[3]);
        let (mut aw2, mut a2, mut d2) = (0.0, 0.0, [0.0; 2]);
        for i in 0..self.weight_m2.len() {
            let w = self.weight_m2[i];
            let a = r.seat_acceleration[i].norm_sqr() * w;
            a2 += a;
            aw2 += a * self.wk2[i];
            for (m, d) in d2.iter_mut().enumerate() {
                *d += r.mount_deflection[m][i].norm_sqr() * w;
            }
        }
        Evaluation {
            a_w_m_s2: Some(aw2.sqrt()),
            rms_m_s2: Some(a2.sqrt()),
            max_travel_m: Some(3.0 * d2[0].max(d2[1]).sqrt()),
            error: None,
        }
    }
}

fn seat_damped_hz(half: &HalfTruck) -> Option<f64> {
    half.modes().ok()?.seat_damped_hz()
}

fn judge(k: f64, c: f64, e: Evaluation, hz: Option<f64>, limits: &Constraints) -> DesignPoint {
    let mut violations = Vec::new();
    if let Some(err) = &e.error {
        violations.push(format!("failed: {err}"));
    }
    if let Some(t) = e.max_travel_m.filter(|t| *t > limits.max_travel_m) {
        violations.push(format!(
            "cabin-mount travel {:.1} mm exceeds {:.1} mm",
            t * 1e3,
            limits.max_travel_m * 1e3
        ));
    }
    match hz {
        Some(h) if h < limits.min_seat_hz => violations.push(format!(
            "seat damped frequency {h:.3} Hz is below {:.3} Hz",
            limits.min_seat_hz
        )),
        None => violations.push(format!(
            "no lightly damped seat mode (zeta < {}) to judge against the {:.2} Hz limit",
            crate::linear::SEAT_MODE_MAX_DAMPING_RATIO,
            limits.min_seat_hz
        )),
        _ => {}
    }
    DesignPoint {
        k,
        c,
        a_w_m_s2: e.a_w_m_s2,
        rms_m_s2: e.rms_m_s2,
        max_travel_m: e.max_travel_m,
        seat_damped_hz: hz,
        feasible: violations.is_empty(),
        violations,
    }
}

fn best<'a>(points: impl Iterator<Item = &'a DesignPoint>) -> Option<&'a DesignPoint> {
    points
        .filter(|p| p.a_w_m_s2.is_some_and(f64::is_finite))
        .min_by(|a, b| {
            a.a_w_m_s2
                .partial_cmp(&b.a_w_m_s2)
                .unwrap_or(std::cmp::Ordering::Equal)
        })
}

fn optimum(p: &DesignPoint, base: Option<f64>) -> Optimum {
    let a_w = p.a_w_m_s2.unwrap_or(f64::NAN);
    Optimum {
        k: p.k,
        c: p.c,
        a_w_m_s2: a_w,
        feasible: p.feasible,
        max_travel_m: p.max_travel_m,
        seat_damped_hz: p.seat_damped_hz,
        a_w_change_percent: base.map(|b| super::change_percent(a_w, b)),
    }
}

/// The scene's truck, its half truck, and its cabin mounts `[k5, c5, k6, c6]`.
fn base_design(
    scene: &Scene,
    description: &Description,
) -> Result<(crate::vehicle::Truck, HalfTruck, [f64; 4]), StudyError> {
    let truck = scene
        .truck(description)
        .map_err(crate::run::RunError::from)?;
    let half = HalfTruck::from_truck(&truck)?;
    let p = &half.parameters;
    let mounts = [p.k_n_m[4], p.c_n_s_m[4], p.k_n_m[5], p.c_n_s_m[5]];
    Ok((truck, half, mounts))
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

    // The road, prepared once for all designs.
    enum Prepared {
        Time(RoadSamples),
        Frequency(Box<FrequencyDomain>),
        Multibody(Box<Scene>),
    }
    let (prepared, road_label) = match (&spec.road, spec.model) {
        (Road::Scene, SweepModel::Linear) => {
            let ex = scene
                .excitation(&truck, scene.output_step_s())
                .map_err(crate::run::RunError::from)?;
            let plates = ex.sample(scene.output_step_s(), scene.output_samples());
            (Prepared::Time(road_samples(&plates)), scene_label(scene))
        }
        (Road::Scene, SweepModel::Multibody) => (
            Prepared::Multibody(Box::new(scene.clone())),
            scene_label(scene),
        ),
        (Road::Iso8608(r), SweepModel::Linear) => (
            Prepared::Frequency(Box::new(FrequencyDomain::new(&half, r)?)),
            r.label(),
        ),
        (Road::Iso8608(r), SweepModel::Multibody) => {
            r.class()?;
            (
                Prepared::Multibody(Box::new(r.scene(scene, r.duration_s)?)),
                r.label(),
            )
        }
    };
    // One design: the half truck with its mounts (for its seat mode, and the run when
    // the linear model runs in time), and what the road gives.
    let design = |v: [f64; 4]| -> (Evaluation, Option<f64>) {
        let h = match with_mounts(&half, v) {
            Ok(h) => h,
            Err(e) => return (Evaluation::failed(e), None),
        };
        let e = match &prepared {
            Prepared::Time(road) => linear_time(&h, road),
            Prepared::Frequency(fd) => fd.evaluate(v),
            Prepared::Multibody(s) => multibody(s, description, v),
        };
        (e, seat_damped_hz(&h))
    };

    let bar = progress(designs.len() as u64, "sweep");
    let grid: Vec<DesignPoint> = designs
        .par_iter()
        .map(|&(k, c)| {
            let v = mount_values(spec.mounts, base_values, k, c);
            let (e, hz) = design(v);
            let point = judge(k, c, e, hz, &constraints);
            bar.inc(1);
            point
        })
        .collect();
    bar.finish_and_clear();

    let (base_eval, _) = design(base_values);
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
            let s = r
                .scene(scene, r.duration_s)?
                .with_cli(None, None, overrides(v));
            let out = run_scene(&s, description, &[ModelKind::Linear])?;
            let summary = out.summary();
            let time = summary
                .models
                .get("linear")
                .and_then(|m| m.seat.iso.as_ref())
                .map(|i| i.a_w_m_s2);
            match (time, p.a_w_m_s2) {
                (Some(t), Some(f)) => Some(CrossCheck {
                    frequency_domain_a_w_m_s2: f,
                    time_domain_a_w_m_s2: t,
                    difference_percent: super::change_percent(t, f),
                    duration_s: r.duration_s,
                    seed: r.seed,
                }),
                _ => None,
            }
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
        optimum: optimum_point.map(|p| optimum(p, base.a_w_m_s2)),
        unconstrained_optimum: best_any.map(|p| optimum(p, base.a_w_m_s2)),
        base,
        cross_check,
        grid,
    })
}

fn scene_label(scene: &Scene) -> String {
    format!("{} ({})", scene.description, scene.path.display())
}

/// One multibody design: the scene with the mounts overridden.
fn multibody(scene: &Scene, description: &Description, v: [f64; 4]) -> Evaluation {
    let s = scene.clone().with_cli(None, None, overrides(v));
    let out = match run_scene(&s, description, &[ModelKind::Multibody]) {
        Ok(o) => o,
        Err(e) => return Evaluation::failed(e),
    };
    let summary = out.summary();
    let Some(m) = summary.models.get("multibody") else {
        return Evaluation::failed("the multibody model gave no result");
    };
    let travel = CABIN_MOUNTS
        .iter()
        .filter_map(|g| m.elements.get(*g))
        .map(|e| e.max_deflection_m)
        .fold(0.0, f64::max);
    Evaluation {
        a_w_m_s2: m.seat.iso.as_ref().map(|i| i.a_w_m_s2),
        rms_m_s2: Some(m.seat.rms_m_s2),
        max_travel_m: Some(travel),
        error: m.seat.iso_note.clone(),
    }
}

/// As [`spread`], with `must` among them (replacing the nearest).
fn spread_with(len: usize, n: usize, must: Option<usize>) -> Vec<usize> {
    let mut v = spread(len, n);
    if let Some(m) = must.filter(|m| *m < len && !v.contains(m)) {
        if let Some(nearest) = v.iter_mut().min_by_key(|i| i.abs_diff(m)) {
            *nearest = m;
        }
        v.sort_unstable();
        v.dedup();
    }
    v
}

/// Up to `n` indices spread evenly over `0..len`.
fn spread(len: usize, n: usize) -> Vec<usize> {
    if len <= n {
        return (0..len).collect();
    }
    let mut v: Vec<usize> = (0..n)
        .map(|i| (i * (len - 1) + (n - 1) / 2) / (n - 1))
        .collect();
    v.dedup();
    v
}

/// Writes the sweep's charts into `dir`: a_w over damping per rate (Figure 5.3 / 6.7),
/// the a_w, seat-frequency and travel maps with the constraints and the optimum, and the
/// seat/axle transmissibility families over rate and over damping (Figures 4.27, 4.28).
pub fn plot(
    result: &SweepResult,
    scene: &Scene,
    description: &Description,
    dir: &Path,
) -> Result<Vec<crate::plot::ChartFile>, StudyError> {
    let mut files = Vec::new();
    let kn = |k: f64| format!("{:.0} kN/m", k / 1e3);
    let who = match result.model {
        SweepModel::Linear => "7-DOF half truck",
        SweepModel::Multibody => "3D multibody truck",
    };
    let mark = result.optimum.as_ref().map(|o| Mark {
        label: format!(
            "optimum{}: k {}, c {:.0} N s/m, a_w {:.3} m/s²",
            if o.feasible {
                ""
            } else {
                " (no feasible design)"
            },
            kn(o.k),
            o.c,
            o.a_w_m_s2
        ),
        at: (o.c, o.a_w_m_s2),
    });

    // a_w over damping, one curve per rate: solid where feasible, dashed where not.
    let mut lines = Vec::new();
    let optimum_k = result
        .optimum
        .as_ref()
        .and_then(|o| result.k_values.iter().position(|k| *k == o.k));
    let optimum_c = result
        .optimum
        .as_ref()
        .and_then(|o| result.c_values.iter().position(|c| *c == o.c));
    for (n, i) in spread_with(result.k_values.len(), MAX_CURVES, optimum_k)
        .into_iter()
        .enumerate()
    {
        let pts = |only_feasible: bool| -> Vec<(f64, f64)> {
            (0..result.c_values.len())
                .map(|j| result.at(i, j))
                .filter(|p| !only_feasible || p.feasible)
                .filter_map(|p| p.a_w_m_s2.map(|a| (p.c, a)))
                .collect()
        };
        let all = pts(false);
        let feasible = pts(true);
        if feasible.len() < all.len() {
            lines.push(Line {
                label: String::new(),
                points: all,
                color: n,
                dashed: true,
            });
        }
        lines.push(Line {
            label: format!("k = {}", kn(result.k_values[i])),
            points: feasible,
            color: n,
            dashed: false,
        });
    }
    files.extend(plot::lines(
        &dir.join("sweep-a_w-over-damping"),
        &format!("Seat a_w over cabin-mount damping per rate ({who}; Figures 5.3, 6.7)\n{}; dashed: violates a constraint", result.road),
        "cabin-mount damping c, N s/m",
        "seat a_w (Wk), m/s²",
        false,
        &lines,
        mark.as_slice(),
    )?);

    // Maps over the grid with the constraint boundaries.
    let at_kc = result.optimum.as_ref().map(|o| Mark {
        label: format!("optimum: k {}, c {:.0} N s/m", kn(o.k), o.c),
        at: (o.k, o.c),
    });
    let limits = result.constraints;
    let boundaries = vec![
        Boundary {
            label: format!("cabin-mount travel <= {:.0} mm", limits.max_travel_m * 1e3),
            color: 3,
            holds: result.over_grid(|p| p.max_travel_m.is_some_and(|t| t <= limits.max_travel_m)),
        },
        Boundary {
            label: format!(
                "seat damped frequency >= {} Hz",
                plot::tick(limits.min_seat_hz)
            ),
            color: 1,
            holds: result.over_grid(|p| p.seat_damped_hz.is_some_and(|h| h >= limits.min_seat_hz)),
        },
    ];
    for (stem, what, f) in [
        (
            "sweep-a_w-map",
            "Seat a_w (Wk, m/s²)",
            &(|p: &DesignPoint| p.a_w_m_s2.unwrap_or(f64::NAN)) as &dyn Fn(&DesignPoint) -> f64,
        ),
        (
            "sweep-seat-frequency-map",
            "Seat damped natural frequency (Hz)",
            &|p: &DesignPoint| p.seat_damped_hz.unwrap_or(f64::NAN),
        ),
        (
            "sweep-travel-map",
            "Largest cabin-mount travel (m)",
            &|p: &DesignPoint| p.max_travel_m.unwrap_or(f64::NAN),
        ),
    ] {
        files.extend(plot::map(
            &dir.join(stem),
            &format!(
                "{what} over the cabin-mount design ({who})\n{}",
                result.road
            ),
            "cabin-mount rate k, N/m",
            "cabin-mount damping c, N s/m",
            &result.k_values,
            &result.c_values,
            &result.over_grid(f),
            &boundaries,
            at_kc.as_slice(),
        )?);
    }

    // FRF families at the optimum's damping (over rate) and rate (over damping).
    let (_, half, base_values) = base_design(scene, description)?;
    let (k_opt, c_opt) = result
        .optimum
        .as_ref()
        .map_or((base_values[0], base_values[1]), |o| (o.k, o.c));
    let f = frequency_grid(0.1, 20.0, 500, true);
    let family = |designs: Vec<(f64, f64)>,
                  label: &dyn Fn(f64, f64, Option<f64>) -> String|
     -> Result<Vec<Line>, StudyError> {
        designs
            .into_iter()
            .enumerate()
            .map(|(n, (k, c))| {
                let v = mount_values(result.mounts, base_values, k, c);
                let h = with_mounts(&half, v)?;
                let t = h.frequency_response(
                    RoadInput::Both { delay_s: 0.0 },
                    FrfOutput::Dof(HalfTruckDof::Seat),
                    Quantity::Displacement,
                    &f,
                )?;
                Ok(Line {
                    label: label(k, c, seat_damped_hz(&h)),
                    points: f.iter().zip(&t).map(|(x, z)| (*x, z.norm())).collect(),
                    color: n,
                    dashed: false,
                })
            })
            .collect()
    };
    let hz = |h: Option<f64>| {
        h.map_or("no lightly damped seat mode".to_string(), |h| {
            format!("seat {h:.2} Hz")
        })
    };
    let over_k = family(
        spread_with(result.k_values.len(), MAX_CURVES, optimum_k)
            .into_iter()
            .map(|i| (result.k_values[i], c_opt))
            .collect(),
        &|k, _, h| format!("k = {}, {}", kn(k), hz(h)),
    )?;
    files.extend(plot::lines(
        &dir.join("sweep-frf-over-rate"),
        &format!("Seat/axle transmissibility per cabin-mount rate (Figure 4.27)\n7-DOF half truck, cabin-mount damping c = {c_opt:.0} N s/m (the optimum's), axles in phase"),
        "frequency, Hz",
        "seat/axle displacement ratio",
        true,
        &over_k,
        &[],
    )?);
    let over_c = family(
        spread_with(result.c_values.len(), MAX_CURVES, optimum_c)
            .into_iter()
            .map(|j| (k_opt, result.c_values[j]))
            .collect(),
        &|_, c, h| format!("c = {c:.0} N s/m, {}", hz(h)),
    )?;
    files.extend(plot::lines(
        &dir.join("sweep-frf-over-damping"),
        &format!("Seat/axle transmissibility per cabin-mount damping (Figure 4.28)\n7-DOF half truck, cabin-mount rate k = {} (the optimum's), axles in phase", kn(k_opt)),
        "frequency, Hz",
        "seat/axle displacement ratio",
        true,
        &over_c,
        &[],
    )?);
    Ok(files)
}

/// The grid as CSV: one line per design.
pub fn csv(result: &SweepResult) -> Result<Vec<u8>, csv::Error> {
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record([
        "k_n_m",
        "c_n_s_m",
        "a_w_m_s2",
        "rms_m_s2",
        "max_travel_m",
        "seat_damped_hz",
        "feasible",
        "violations",
    ])?;
    let opt = |v: Option<f64>| v.map_or(String::new(), |v| v.to_string());
    for p in &result.grid {
        w.write_record([
            p.k.to_string(),
            p.c.to_string(),
            opt(p.a_w_m_s2),
            opt(p.rms_m_s2),
            opt(p.max_travel_m),
            opt(p.seat_damped_hz),
            p.feasible.to_string(),
            p.violations.join("; "),
        ])?;
    }
    w.into_inner().map_err(|e| csv::Error::from(e.into_error()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn spread_keeps_the_ends_and_is_even() {
        assert_eq!(spread(5, 8), vec![0, 1, 2, 3, 4]);
        assert_eq!(spread(100, 4), vec![0, 33, 66, 99]);
    }

    #[test]
    fn independent_tracks_halve_the_axle_psd() {
        let mut r = IsoRoad::new("C", 36.0);
        let v = 10.0;
        let f = 2.0;
        let expected = reference_psd_m3(RoadClass::C, f / v) / v;
        r.tracks = TrackCoherence::Identical;
        let identical = r.axle_input_psd_m2_hz(f).unwrap();
        assert!((identical / expected - 1.0).abs() < 1e-12);
        r.tracks = TrackCoherence::Independent;
        assert!((r.axle_input_psd_m2_hz(f).unwrap() / identical - 0.5).abs() < 1e-12);
        // Outside the band the road has no content.
        assert_eq!(r.axle_input_psd_m2_hz(0.05).unwrap(), 0.0);
    }
}
