//! Named time series, in one shape for every model, so that the summary, the CSV and the
//! recordings each read one thing. Channel names carry their unit.

use std::collections::BTreeMap;

/// One named signal.
#[derive(Debug, Clone, PartialEq)]
pub struct Channel {
    /// Name with unit, e.g. `seat.acceleration_m_s2`.
    pub name: String,
    /// Values, one per sample.
    pub values: Vec<f64>,
}

/// The time series of one model run, at the output rate.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Series {
    /// Sample times, s.
    pub time_s: Vec<f64>,
    /// Channels, each as long as `time_s`.
    pub channels: Vec<Channel>,
    /// Static force of each element group at the design geometry (compression
    /// positive), N: the preload that holds the truck's weight.
    pub static_force_n: BTreeMap<String, f64>,
}

/// A channel a consumer needs is not in a series.
#[derive(Debug, thiserror::Error)]
#[error("the {model} model's series has no channel '{channel}'")]
pub struct MissingChannel {
    /// The model.
    pub model: String,
    /// The channel.
    pub channel: String,
}

impl Series {
    /// A channel's values by name, or the error that names it.
    pub fn channel(&self, model: &str, name: &str) -> Result<&[f64], MissingChannel> {
        self.get(name).ok_or_else(|| MissingChannel {
            model: model.to_string(),
            channel: name.to_string(),
        })
    }

    /// A channel's values by name.
    pub fn get(&self, name: &str) -> Option<&[f64]> {
        self.channels
            .iter()
            .find(|c| c.name == name)
            .map(|c| c.values.as_slice())
    }

    /// The plates whose displacement is a channel (`plate.NAME.displacement_m`), by name in
    /// the series' order (the rig's).
    pub fn plate_names(&self) -> Vec<&str> {
        self.channels
            .iter()
            .filter_map(|c| {
                c.name
                    .strip_prefix("plate.")?
                    .strip_suffix(".displacement_m")
            })
            .collect()
    }

    /// Adds a channel.
    pub fn push(&mut self, name: impl Into<String>, values: Vec<f64>) {
        debug_assert_eq!(values.len(), self.time_s.len());
        self.channels.push(Channel {
            name: name.into(),
            values,
        });
    }

    /// Output interval, s.
    pub fn step_s(&self) -> f64 {
        if self.time_s.len() < 2 {
            0.0
        } else {
            self.time_s[1] - self.time_s[0]
        }
    }
}

/// The unit of a channel from its name's suffix (`_m_s2` is m/s^2, ...); "1" when it has
/// none.
pub fn unit_of(channel: &str) -> &'static str {
    [
        ("_rad_s2", "rad/s^2"),
        ("_rad_s", "rad/s"),
        ("_rad", "rad"),
        ("_m_s2", "m/s^2"),
        ("_m_s", "m/s"),
        ("_m", "m"),
        ("_n_m", "N m"),
        ("_n", "N"),
        ("_j", "J"),
    ]
    .iter()
    .find(|(s, _)| channel.ends_with(s))
    .map(|(_, u)| *u)
    .unwrap_or("1")
}

/// The channel names both models write.
pub mod names {
    /// Seat vertical acceleration (the driver's seat in 3D), m/s^2.
    pub const SEAT_ACCELERATION: &str = "seat.acceleration_m_s2";
    /// Seat vertical displacement from equilibrium, m.
    pub const SEAT_DISPLACEMENT: &str = "seat.displacement_m";
    /// Cabin vertical acceleration at its CG, m/s^2.
    pub const CABIN_ACCELERATION: &str = "cabin.acceleration_m_s2";
    /// Cabin vertical displacement at its CG, m.
    pub const CABIN_DISPLACEMENT: &str = "cabin.displacement_m";
    /// Cabin pitch, rad (positive lifts the front).
    pub const CABIN_PITCH: &str = "cabin_pitch.angle_rad";
    /// Chassis vertical acceleration at its CG, m/s^2.
    pub const CHASSIS_ACCELERATION: &str = "chassis.acceleration_m_s2";
    /// Chassis vertical displacement at its CG, m.
    pub const CHASSIS_DISPLACEMENT: &str = "chassis.displacement_m";
    /// Chassis pitch, rad (positive lifts the front).
    pub const CHASSIS_PITCH: &str = "chassis_pitch.angle_rad";
    /// Front axle vertical displacement, m.
    pub const FRONT_AXLE_DISPLACEMENT: &str = "front_axle.displacement_m";
    /// Rear axle vertical displacement, m.
    pub const REAR_AXLE_DISPLACEMENT: &str = "rear_axle.displacement_m";

    /// Displacement, velocity and acceleration channels of a body's vertical motion
    /// (`seat.displacement_m`, ...) or of a rotation (`cabin_pitch.angle_rad`,
    /// `cabin_pitch.rate_rad_s`, `cabin_pitch.acceleration_rad_s2`).
    pub fn dof(name: &str, rotation: bool) -> [String; 3] {
        if rotation {
            [
                format!("{name}.angle_rad"),
                format!("{name}.rate_rad_s"),
                format!("{name}.acceleration_rad_s2"),
            ]
        } else {
            [
                format!("{name}.displacement_m"),
                format!("{name}.velocity_m_s"),
                format!("{name}.acceleration_m_s2"),
            ]
        }
    }

    /// Deflection of an element group (extension positive), m.
    pub fn deflection(element: &str) -> String {
        format!("element.{element}.deflection_m")
    }

    /// Dynamic force of an element group (compression positive), N.
    pub fn force(element: &str) -> String {
        format!("element.{element}.force_n")
    }

    /// Total load of a tyre group (static plus dynamic; negative would be tension), N.
    pub fn tyre_load(element: &str) -> String {
        format!("tyre.{element}.load_n")
    }

    /// Displacement of a plate, m.
    pub fn plate(plate: &str) -> String {
        format!("plate.{plate}.displacement_m")
    }

    /// Velocity of a plate, m/s.
    pub fn plate_velocity(plate: &str) -> String {
        format!("plate.{plate}.velocity_m_s")
    }

    /// Acceleration of a plate, m/s^2.
    pub fn plate_acceleration(plate: &str) -> String {
        format!("plate.{plate}.acceleration_m_s2")
    }

    /// A plate's load cell (inertia compensated): the wheel's load on it, N.
    pub fn plate_force(plate: &str) -> String {
        format!("plate.{plate}.force_n")
    }

    /// A plate actuator's force, N.
    pub fn plate_actuator_force(plate: &str) -> String {
        format!("plate.{plate}.actuator_force_n")
    }

    /// A plate's command, m.
    pub fn plate_command(plate: &str) -> String {
        format!("plate.{plate}.command_m")
    }

    /// A plate's tracking error, command less displacement, m.
    pub fn plate_tracking_error(plate: &str) -> String {
        format!("plate.{plate}.tracking_error_m")
    }

    /// Whether a tyre touches its plate (1) or not (0).
    pub fn tyre_contact(element: &str) -> String {
        format!("tyre.{element}.contact")
    }

    /// Vibration energy: kinetic and elastic about the static state, J.
    pub const ENERGY_VIBRATION: &str = "energy.vibration_j";
    /// Work done by the plates, J.
    pub const ENERGY_INPUT: &str = "energy.input_j";
    /// Energy dissipated by the elements, J.
    pub const ENERGY_DISSIPATED: &str = "energy.dissipated_j";
    /// Energy the integrator created (the balance's residual), J.
    pub const ENERGY_RESIDUAL: &str = "energy.residual_j";
}
