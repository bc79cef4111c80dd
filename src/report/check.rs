//! `truckride check`: the truck as truckride reads it, before any run: its total mass and
//! CG, what each axle carries, each element's static force, the deflection that force
//! means at its rate and the travel left to its stop, each body's mass and what holds it,
//! the lowest modes of both models, and warnings where something is legal but unlikely.
//!
//! Every number comes from the models a run builds (the 3D truck's static solve, the half
//! truck's and the linearised 3D truck's modes), so `check` says what a run will use.

use serde::Serialize;

use crate::linear::HalfTruck;
use crate::multibody::{MultibodyModel, NonlinearEffects};
use crate::report::modal::{ModesError, multibody_modes};
use crate::report::mode_names;
use crate::vehicle::{BodyRole, ElementRole, JointKind, Truck};

/// An axle carrying less than this share of the truck's weight is likely a mistake (a CG
/// or an axle in the wrong place); real trucks put at least a fifth on each axle group.
pub const MIN_AXLE_LOAD_SHARE: f64 = 0.05;

/// Modes below this (Hz) are likely a missing spring (a body held by almost nothing).
pub const MIN_MODE_HZ: f64 = 0.3;

/// Modes above this (Hz) are likely a rate typed 1000 times too high (they also set the
/// stable step).
pub const MAX_MODE_HZ: f64 = 100.0;

/// An element within this of its stop at rest (m) rides on it at the smallest motion.
pub const MIN_TRAVEL_TO_STOP_M: f64 = 0.001;

/// How many of each model's lowest modes the check lists.
pub const LOWEST_MODES: usize = 6;

/// What `truckride check` finds (JSON keys as named here).
#[derive(Debug, Clone, Serialize)]
pub struct Check {
    /// The truck file.
    pub truck: String,
    /// The preset.
    pub preset: String,
    /// Total mass of the bodies that move (the plates and the ground left out), kg.
    pub mass_kg: f64,
    /// Their common CG, vehicle frame (x forward, y left, z up), m.
    pub cg_m: [f64; 3],
    /// The static load on each axle's tyres, N, by axle name.
    pub axle_loads_n: serde_json::Map<String, serde_json::Value>,
    /// Each axle's share of the weight, by axle name.
    pub axle_load_shares: serde_json::Map<String, serde_json::Value>,
    /// Every translational element at rest.
    pub elements: Vec<ElementCheck>,
    /// Every body that moves.
    pub bodies: Vec<BodyCheck>,
    /// The lowest modes of each model.
    pub modes: ModesCheck,
    /// What is legal but unlikely, with the threshold it was judged by.
    pub warnings: Vec<String>,
}

/// One element at rest.
#[derive(Debug, Clone, Serialize)]
pub struct ElementCheck {
    /// Its name.
    pub name: String,
    /// Its group.
    pub group: String,
    /// Its law.
    pub law: String,
    /// Its static force along its extension (compression positive), N.
    pub static_force_n: f64,
    /// Its vertical rate at rest (the tangent the linear models use), N/m.
    pub rate_n_m: f64,
    /// The static force over that rate: how far a linear spring of that rate is compressed
    /// from its unloaded length, m (null where the element has no rate or carries no load).
    pub static_deflection_m: Option<f64>,
    /// Travel from rest to its stop (the nearer of bump and rebound), m (null: no stop).
    pub travel_to_stop_m: Option<f64>,
}

/// One body that moves.
#[derive(Debug, Clone, Serialize)]
pub struct BodyCheck {
    /// Its link name.
    pub name: String,
    /// Its mass, kg.
    pub mass_kg: f64,
    /// Its CG, vehicle frame, m.
    pub cg_m: [f64; 3],
    /// What holds it: the elements it hangs on (as their child) and the joint or guide
    /// to its parent.
    pub held_by: Vec<String>,
}

/// A mode as the check lists it.
#[derive(Debug, Clone, Serialize)]
pub struct ModeCheck {
    /// What moves (the 3D truck's names; the half truck's modes are numbered).
    pub name: String,
    /// Undamped natural frequency, Hz.
    pub undamped_hz: f64,
    /// Damping ratio.
    pub damping_ratio: f64,
    /// Its time constant where it does not oscillate (a real eigenvalue), s; null else.
    pub time_constant_s: Option<f64>,
}

/// The lowest modes of both models.
#[derive(Debug, Clone, Serialize)]
pub struct ModesCheck {
    /// The half truck's.
    pub linear: Vec<ModeCheck>,
    /// The linearised 3D truck's.
    pub multibody: Vec<ModeCheck>,
}

/// Checks a truck (see the module documentation).
pub fn check(truck: &Truck) -> Result<Check, ModesError> {
    let model = MultibodyModel::from_truck(truck, NonlinearEffects::default())?;
    let moving: Vec<_> = truck
        .bodies
        .iter()
        .filter(|b| b.role.is_dynamic())
        .collect();
    let mass_kg: f64 = moving.iter().map(|b| b.mass_kg).sum();
    let cg = moving.iter().fold(nalgebra::Vector3::zeros(), |s, b| {
        s + b.cg_m.coords * b.mass_kg
    }) / mass_kg;
    let statics = model.static_force_n();
    let mut warnings = Vec::new();
    let (axle_loads_n, axle_load_shares) =
        axle_loads(truck, &statics, mass_kg * truck.gravity_m_s2, &mut warnings);
    cg_in_wheelbase(truck, cg.x, &mut warnings);
    let elements = element_checks(truck, &statics, &mut warnings);
    let bodies = moving
        .iter()
        .map(|b| BodyCheck {
            name: b.name.clone(),
            mass_kg: b.mass_kg,
            cg_m: [b.cg_m.x, b.cg_m.y, b.cg_m.z],
            held_by: held_by(truck, &b.name),
        })
        .collect();
    let (linear, multibody) = lowest_modes(truck)?;
    for (model_name, modes) in [("half truck", &linear), ("3D truck", &multibody)] {
        // A mode that does not oscillate has no frequency to judge.
        for m in modes.iter().filter(|m| m.time_constant_s.is_none()) {
            if m.undamped_hz < MIN_MODE_HZ || m.undamped_hz > MAX_MODE_HZ {
                warnings.push(format!(
                    "the {model_name}'s mode '{}' is at {:.3} Hz, outside {MIN_MODE_HZ}-{MAX_MODE_HZ} Hz: a body held by almost nothing, or a rate far too high?",
                    m.name, m.undamped_hz
                ));
            }
        }
    }
    warnings.extend(truck.warnings.iter().cloned());
    Ok(Check {
        truck: truck.truck_file.display().to_string(),
        preset: truck.variant.preset.clone(),
        mass_kg,
        cg_m: [cg.x, cg.y, cg.z],
        axle_loads_n,
        axle_load_shares,
        elements,
        bodies,
        modes: ModesCheck {
            linear: linear.into_iter().take(LOWEST_MODES).collect(),
            multibody: multibody.into_iter().take(LOWEST_MODES).collect(),
        },
        warnings,
    })
}

type Statics = [(String, String, f64)];
type ByAxle = serde_json::Map<String, serde_json::Value>;

/// Each axle's static tyre load, N, and its share of the weight; a light axle warned.
fn axle_loads(
    truck: &Truck,
    statics: &Statics,
    weight_n: f64,
    warnings: &mut Vec<String>,
) -> (ByAxle, ByAxle) {
    let static_of = |name: &str| statics.iter().find(|s| s.0 == name).map_or(0.0, |s| s.2);
    let (mut loads, mut shares) = (ByAxle::new(), ByAxle::new());
    for axle in truck.plates.axles() {
        let link = crate::vehicle::links::axle(axle);
        let load: f64 = truck
            .elements
            .iter()
            .filter(|e| e.role == ElementRole::Tyre && e.child == link)
            .map(|e| static_of(&e.name))
            .sum();
        let share = load / weight_n;
        loads.insert(axle.clone(), load.into());
        shares.insert(axle.clone(), share.into());
        if share < MIN_AXLE_LOAD_SHARE {
            warnings.push(format!(
                "the {axle} axle carries {:.1} % of the weight ({load:.0} N), under {:.0} %: is a CG or an axle in the wrong place?",
                100.0 * share,
                100.0 * MIN_AXLE_LOAD_SHARE
            ));
        }
    }
    (loads, shares)
}

/// Warns of a CG ahead of the front axle or behind the rearmost.
fn cg_in_wheelbase(truck: &Truck, cg_x: f64, warnings: &mut Vec<String>) {
    let axle_x: Vec<f64> = (0..truck.plates.axles().len())
        .map(|i| truck.body_with_role(BodyRole::Axle(i)).cg_m.x)
        .collect();
    let rear = axle_x.iter().copied().fold(f64::INFINITY, f64::min);
    let front = axle_x.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    if cg_x < rear || cg_x > front {
        warnings.push(format!(
            "the CG is at x = {cg_x:.3} m, outside the wheelbase ({rear:.3} to {front:.3} m): the truck would tip off its rear or front axle"
        ));
    }
}

/// Every translational element at rest; one within a millimetre of its stop warned.
fn element_checks(
    truck: &Truck,
    statics: &Statics,
    warnings: &mut Vec<String>,
) -> Vec<ElementCheck> {
    truck
        .elements
        .iter()
        .filter_map(|e| {
            let s = statics.iter().find(|s| s.0 == e.name)?;
            let (rate, _) = e.law.vertical_tangent(s.2);
            let travel = e.travel_m();
            if let Some(t) = travel
                && t < MIN_TRAVEL_TO_STOP_M
            {
                warnings.push(format!(
                    "element '{}' is {:.1} mm from its stop at rest (under {:.0} mm): it rides on the stop at the smallest motion",
                    e.name,
                    1e3 * t,
                    1e3 * MIN_TRAVEL_TO_STOP_M
                ));
            }
            Some(ElementCheck {
                name: e.name.clone(),
                group: e.group.clone(),
                law: e.law.name().to_string(),
                static_force_n: s.2,
                rate_n_m: rate,
                static_deflection_m: (rate > 0.0 && s.2 != 0.0).then(|| s.2 / rate),
                travel_to_stop_m: travel,
            })
        })
        .collect()
}

/// What holds a body: the elements it is the child of, its joint (other than floating)
/// and its guide.
fn held_by(truck: &Truck, body: &str) -> Vec<String> {
    let mut out: Vec<String> = truck
        .elements
        .iter()
        .filter(|e| e.child == body)
        .map(|e| e.name.clone())
        .collect();
    if let Some(j) = truck.joints.iter().find(|j| j.child == body)
        && j.kind != JointKind::Floating
    {
        out.push(format!("joint to {}", j.parent));
    }
    if let Some(c) = truck.constraints.iter().find(|c| c.link == body) {
        out.push(format!("guide on {}", c.relative_to));
    }
    out
}

/// Every mode of the half truck (numbered) and of the linearised 3D truck (named).
fn lowest_modes(truck: &Truck) -> Result<(Vec<ModeCheck>, Vec<ModeCheck>), ModesError> {
    let linear = HalfTruck::from_truck(truck)?
        .modes()?
        .modes
        .iter()
        .enumerate()
        .map(|(k, m)| ModeCheck {
            name: format!("half truck mode {}", k + 1),
            undamped_hz: m.undamped_hz,
            damping_ratio: m.damping_ratio,
            time_constant_s: m.time_constant_s.filter(|_| m.overdamped),
        })
        .collect();
    let m3 = multibody_modes(truck, true)?;
    let names = mode_names::names(&m3);
    let multibody = m3
        .modes
        .iter()
        .zip(names)
        .map(|(m, name)| ModeCheck {
            name,
            undamped_hz: m.undamped_hz,
            damping_ratio: m.damping_ratio,
            time_constant_s: m.time_constant_s.filter(|_| m.overdamped),
        })
        .collect();
    Ok((linear, multibody))
}
