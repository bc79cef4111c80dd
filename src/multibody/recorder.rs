//! What a run keeps at the output rate: each sensor's channel, and each plate's motion
//! and forces (its achieved motion handed back for the models that follow a servo rig).

use super::parts::ElementModel;
use super::sensors::{Reading, Sensor, add_group_channels};
use super::state::PlateState;
use crate::excitation::{PlateMotion, PlateSamples};
use crate::series::{Series, names};
use crate::vehicle::Plate;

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

/// Collects the sensors' and the plates' channels at the output rate.
pub(crate) struct Recorder<'a> {
    sensors: &'a [Sensor],
    values: Vec<Vec<f64>>,
    time_s: Vec<f64>,
    plates: [Vec<PlateSample>; 4],
}

impl<'a> Recorder<'a> {
    /// A recorder of `sensors` for `n` samples.
    pub fn new(sensors: &'a [Sensor], n: usize) -> Self {
        Recorder {
            sensors,
            values: sensors.iter().map(|_| Vec::with_capacity(n)).collect(),
            time_s: Vec::with_capacity(n),
            plates: std::array::from_fn(|_| Vec::with_capacity(n)),
        }
    }

    /// Takes every sensor's reading at `t` and the plates' samples.
    pub fn record(&mut self, t: f64, r: &Reading, plates: [PlateSample; 4]) {
        self.time_s.push(t);
        for (s, col) in self.sensors.iter().zip(self.values.iter_mut()) {
            col.push(s.read(r));
        }
        for (k, p) in plates.into_iter().enumerate() {
            self.plates[k].push(p);
        }
    }

    /// The series (the sensors' channels, the element groups' means, the plates'
    /// channels; a plate's displacement is a sensor's) and the plates' achieved motion,
    /// `step_s` apart.
    pub fn finish(self, elements: &[ElementModel], step_s: f64) -> (Series, PlateSamples) {
        let mut s = Series {
            time_s: self.time_s,
            ..Series::default()
        };
        for (sensor, values) in self.sensors.iter().zip(self.values) {
            s.push(sensor.name.clone(), values);
        }
        add_group_channels(&mut s, elements);
        let n = self.plates[0].len();
        for (k, p) in Plate::ALL.iter().enumerate() {
            let col =
                |f: fn(&PlateSample) -> f64| self.plates[k].iter().map(f).collect::<Vec<f64>>();
            let name = p.as_str();
            s.push(names::plate_velocity(name), col(|p| p.velocity_m_s));
            s.push(
                names::plate_acceleration(name),
                col(|p| p.acceleration_m_s2),
            );
            s.push(names::plate_force(name), col(|p| p.load_cell_n));
            s.push(
                names::plate_actuator_force(name),
                col(|p| p.actuator_force_n),
            );
            s.push(names::plate_command(name), col(|p| p.command_m));
            s.push(
                names::plate_tracking_error(name),
                col(|p| p.tracking_error_m),
            );
        }
        let achieved = PlateSamples {
            step_s,
            displacement_m: (0..n)
                .map(|i| std::array::from_fn(|k| self.plates[k][i].displacement_m))
                .collect(),
            velocity_m_s: (0..n)
                .map(|i| std::array::from_fn(|k| self.plates[k][i].velocity_m_s))
                .collect(),
        };
        (s, achieved)
    }
}
