//! What a run keeps at the output rate: each sensor's channel, and each plate's motion
//! and forces (its achieved motion handed back for the models that follow a servo rig).

use super::parts::ElementModel;
use super::sensors::{Reading, Sensor};
use super::state::PlateState;
use crate::elements::Motion;
use crate::excitation::{PlateMotion, PlateSamples};
use crate::kinds::ElementRole;
use crate::series::{Series, names};
use crate::vehicle::{PerPlate, Plates};

/// One plate at one output instant.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct PlateSample {
    /// Displacement, m.
    pub displacement_m: f64,
    /// Velocity, m/s.
    pub velocity_m_s: f64,
    /// Acceleration, m/s^2.
    pub acceleration_m_s2: f64,
    /// The load cell's force (the wheel's load on the plate), N.
    pub load_cell_n: f64,
    /// The actuator's force, N.
    pub actuator_force_n: f64,
    /// The command, m.
    pub command_m: f64,
    /// Command less achieved displacement, m.
    pub tracking_error_m: f64,
}

impl PlateSample {
    /// A plate's sample from what it did over a step and its command.
    pub(crate) fn of(p: &PlateState, command: &PlateMotion) -> Self {
        PlateSample {
            displacement_m: p.displacement_m,
            velocity_m_s: p.velocity_m_s,
            acceleration_m_s2: p.acceleration_m_s2,
            load_cell_n: p.load_cell_n,
            actuator_force_n: p.actuator_force_n,
            command_m: command.displacement_m,
            tracking_error_m: command.displacement_m - p.displacement_m,
        }
    }
}

/// The channels of a multibody run in the series' order: every sensor's, each element
/// group's means (the symmetric part the half truck represents), then each plate's own
/// (velocity, acceleration, load cell, actuator force, command, tracking error). A run's
/// series and a co-simulation's outputs are both rows of it.
#[derive(Debug, Clone, PartialEq)]
pub struct Channels {
    /// Every channel's name.
    names: Vec<String>,
    /// The sensor columns each group channel is the mean of.
    groups: Vec<Vec<usize>>,
    /// The plates whose own channels end a row.
    plates: Plates,
}

/// A channel's name from its plate's.
type ChannelName = fn(&str) -> String;
/// A plate channel's value in a sample.
type PlateValue = fn(&PlateSample) -> f64;

/// The plate channels of [`Channels`] after the sensors and groups, per plate.
const PLATE_CHANNELS: [(ChannelName, PlateValue); 6] = [
    (names::plate_velocity, |p| p.velocity_m_s),
    (names::plate_acceleration, |p| p.acceleration_m_s2),
    (names::plate_force, |p| p.load_cell_n),
    (names::plate_actuator_force, |p| p.actuator_force_n),
    (names::plate_command, |p| p.command_m),
    (names::plate_tracking_error, |p| p.tracking_error_m),
];

impl Channels {
    /// The layout of a model's sensors and elements.
    pub(crate) fn new(sensors: &[Sensor], elements: &[ElementModel], plates: &Plates) -> Self {
        let mut names: Vec<String> = sensors.iter().map(|s| s.name.clone()).collect();
        let column = |n: &str| sensors.iter().position(|s| s.name == n);
        let mut groups = Vec::new();
        for (group, members) in group_members(elements) {
            let tyres = members.iter().all(|e| e.role == ElementRole::Tyre);
            for (name, tyre_only) in [
                (names::deflection as fn(&str) -> String, false),
                (names::force, false),
                (names::tyre_load, true),
            ] {
                if tyre_only && !tyres {
                    continue;
                }
                let columns: Option<Vec<usize>> =
                    members.iter().map(|e| column(&name(&e.name))).collect();
                if let Some(columns) = columns {
                    names.push(name(group));
                    groups.push(columns);
                }
            }
        }
        for p in plates.iter() {
            for (name, _) in PLATE_CHANNELS {
                names.push(name(&plates.name(p)));
            }
        }
        Channels {
            names,
            groups,
            plates: plates.clone(),
        }
    }

    /// Every channel's name, in the order of a row.
    pub fn names(&self) -> &[String] {
        &self.names
    }

    /// The plates whose channels end a row (the truck's).
    pub fn plates(&self) -> &Plates {
        &self.plates
    }

    /// One row: the sensors' readings, the groups' means, the plates' samples.
    pub(crate) fn row(
        &self,
        sensors: &[Sensor],
        r: &Reading,
        plates: &PerPlate<PlateSample>,
        out: &mut Vec<f64>,
    ) {
        out.clear();
        let mut cache = super::sensors::ReadCache::default();
        out.extend(sensors.iter().map(|s| s.read_cached(r, &mut cache)));
        for columns in &self.groups {
            let mean = columns.iter().map(|&c| out[c]).sum::<f64>() / columns.len() as f64;
            out.push(mean);
        }
        for p in &plates[..self.plates.len()] {
            out.extend(PLATE_CHANNELS.iter().map(|(_, value)| value(p)));
        }
    }
}

/// The translational element groups of more than one member, in the elements' order,
/// with their members.
fn group_members(elements: &[ElementModel]) -> Vec<(&str, Vec<&ElementModel>)> {
    let translational: Vec<&ElementModel> = elements
        .iter()
        .filter(|e| e.motion == Motion::Translation)
        .collect();
    let mut out: Vec<(&str, Vec<&ElementModel>)> = Vec::new();
    for e in &translational {
        if out.iter().any(|(g, _)| *g == e.group) {
            continue;
        }
        let members: Vec<&ElementModel> = translational
            .iter()
            .copied()
            .filter(|x| x.group == e.group)
            .collect();
        if members.len() > 1 {
            out.push((&e.group, members));
        }
    }
    out
}

/// Collects a run's rows at the output rate.
#[derive(Debug, Clone)]
pub struct Recorder {
    layout: Channels,
    columns: Vec<Vec<f64>>,
    time_s: Vec<f64>,
    plates: Vec<Vec<PlateSample>>,
    row: Vec<f64>,
}

impl Recorder {
    /// A recorder of `layout` for `n` samples (`Simulation::channels`).
    pub fn new(layout: Channels, n: usize) -> Self {
        Recorder {
            columns: layout.names.iter().map(|_| Vec::with_capacity(n)).collect(),
            plates: (layout.plates.iter())
                .map(|_| Vec::with_capacity(n))
                .collect(),
            layout,
            time_s: Vec::with_capacity(n),
            row: Vec::new(),
        }
    }

    /// Samples taken.
    pub fn len(&self) -> usize {
        self.time_s.len()
    }

    /// Whether none was taken.
    pub fn is_empty(&self) -> bool {
        self.time_s.is_empty()
    }

    /// Forgets the samples after the first `n` (a co-simulation rolled back).
    pub fn truncate(&mut self, n: usize) {
        self.time_s.truncate(n);
        for c in &mut self.columns {
            c.truncate(n);
        }
        for p in &mut self.plates {
            p.truncate(n);
        }
    }

    /// Takes every channel at `t`.
    pub(crate) fn record(
        &mut self,
        t: f64,
        sensors: &[Sensor],
        r: &Reading,
        plates: PerPlate<PlateSample>,
    ) {
        self.layout.row(sensors, r, &plates, &mut self.row);
        self.time_s.push(t);
        for (col, v) in self.columns.iter_mut().zip(&self.row) {
            col.push(*v);
        }
        for (k, samples) in self.plates.iter_mut().enumerate() {
            samples.push(plates[k]);
        }
    }

    /// The series (every channel, and each element's and group's static force) and the
    /// plates' achieved motion, `step_s` apart.
    pub(crate) fn finish(self, elements: &[ElementModel], step_s: f64) -> (Series, PlateSamples) {
        let mut s = Series {
            time_s: self.time_s,
            ..Series::default()
        };
        for (name, values) in self.layout.names.into_iter().zip(self.columns) {
            s.push(name, values);
        }
        static_forces(&mut s, elements);
        let n = s.time_s.len();
        let at = |i: usize, k: usize, value: fn(&PlateSample) -> f64| {
            self.plates.get(k).map_or(0.0, |p| value(&p[i]))
        };
        let achieved = PlateSamples {
            plates: self.layout.plates.clone(),
            step_s,
            displacement_m: (0..n)
                .map(|i| std::array::from_fn(|k| at(i, k, |p| p.displacement_m)))
                .collect(),
            velocity_m_s: (0..n)
                .map(|i| std::array::from_fn(|k| at(i, k, |p| p.velocity_m_s)))
                .collect(),
        };
        (s, achieved)
    }
}

/// Every translational element's and group's static force, N (a group's the mean of its
/// members').
fn static_forces(s: &mut Series, elements: &[ElementModel]) {
    for e in elements.iter().filter(|e| e.motion == Motion::Translation) {
        s.static_force_n.insert(e.name.clone(), e.static_force_n());
    }
    for (g, members) in group_members(elements) {
        let stat = members.iter().map(|e| e.static_force_n()).sum::<f64>() / members.len() as f64;
        s.static_force_n.insert(g.to_string(), stat);
    }
}
