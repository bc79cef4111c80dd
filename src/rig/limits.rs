//! An actuator's limits as a rig controller has them (stroke, velocity, acceleration,
//! force) and the watch kept on them: before a run on the command, during it on what the
//! plates do. Every limit exceeded is reported once per plate and quantity, with its first
//! time and the largest demand.

use serde::Serialize;

use crate::vehicle::{MAX_PLATES, PerPlate, Plates};

/// What a limit bounds.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum LimitQuantity {
    /// Displacement from the design height beyond the stroke, m.
    Displacement,
    /// Velocity, m/s.
    Velocity,
    /// Acceleration, m/s^2.
    Acceleration,
    /// The actuator's force, N.
    Force,
}

impl LimitQuantity {
    /// The name and unit as reports write them.
    pub fn as_str(self) -> &'static str {
        match self {
            LimitQuantity::Displacement => "displacement",
            LimitQuantity::Velocity => "velocity",
            LimitQuantity::Acceleration => "acceleration",
            LimitQuantity::Force => "force",
        }
    }

    /// The unit of its values.
    pub fn unit(self) -> &'static str {
        match self {
            LimitQuantity::Displacement => "m",
            LimitQuantity::Velocity => "m/s",
            LimitQuantity::Acceleration => "m/s^2",
            LimitQuantity::Force => "N",
        }
    }
}

/// Whether the demand is the command's (checked before the run) or the plate's (during
/// it).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum LimitSource {
    /// The command, before the run.
    Command,
    /// What the actuator did in the run.
    Run,
}

/// The limits of one actuator.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ActuatorLimits {
    /// Lowest displacement from the design height (the lower end of stroke), m.
    pub lower_m: f64,
    /// Highest displacement (the upper end of stroke), m.
    pub upper_m: f64,
    /// Largest speed, m/s.
    pub max_velocity_m_s: f64,
    /// Largest acceleration, m/s^2.
    pub max_acceleration_m_s2: f64,
    /// Largest force, N.
    pub max_force_n: f64,
}

impl ActuatorLimits {
    /// No limits at all (a rig of infinite capacity).
    pub fn unlimited() -> Self {
        ActuatorLimits {
            lower_m: f64::NEG_INFINITY,
            upper_m: f64::INFINITY,
            max_velocity_m_s: f64::INFINITY,
            max_acceleration_m_s2: f64::INFINITY,
            max_force_n: f64::INFINITY,
        }
    }

    /// The stroke end to end, m.
    pub fn stroke_m(&self) -> f64 {
        self.upper_m - self.lower_m
    }

    /// By how much a value of `quantity` exceeds its limit (a positive number when it
    /// does), and the limit (the end of stroke it passed, for a displacement).
    fn excess(&self, quantity: LimitQuantity, value: f64) -> (f64, f64) {
        match quantity {
            LimitQuantity::Displacement => {
                if value > self.upper_m {
                    (value - self.upper_m, self.upper_m)
                } else {
                    (self.lower_m - value, self.lower_m)
                }
            }
            LimitQuantity::Velocity => (value.abs() - self.max_velocity_m_s, self.max_velocity_m_s),
            LimitQuantity::Acceleration => (
                value.abs() - self.max_acceleration_m_s2,
                self.max_acceleration_m_s2,
            ),
            LimitQuantity::Force => (value.abs() - self.max_force_n, self.max_force_n),
        }
    }
}

/// A limit that a command or a plate exceeded.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LimitExceeded {
    /// The plate.
    pub plate: String,
    /// What was exceeded.
    pub quantity: LimitQuantity,
    /// The limit (SI: m, m/s, m/s^2, N).
    pub limit: f64,
    /// The largest demand beyond it (signed, as demanded).
    pub demand: f64,
    /// When it was first exceeded, s.
    pub first_s: f64,
    /// The command's (before the run) or the plate's (in the run).
    pub source: LimitSource,
}

impl LimitExceeded {
    /// A sentence for a person.
    pub fn describe(&self) -> String {
        let whose = match self.source {
            LimitSource::Command => "command asks for",
            LimitSource::Run => "actuator reached",
        };
        let q = self.quantity.as_str();
        let article = if q.starts_with(['a', 'e', 'i', 'o', 'u']) {
            "an"
        } else {
            "a"
        };
        let unit = self.quantity.unit();
        format!(
            "plate {}'s {whose} {article} {q} of {} {unit} (first at t = {:.3} s), beyond the actuator's {} {unit}",
            self.plate,
            significant(self.demand),
            self.first_s,
            significant(self.limit)
        )
    }
}

/// A value with four significant digits.
fn significant(v: f64) -> String {
    crate::format::significant(v, 4)
}

/// Keeps watch on the actuators' limits.
#[derive(Debug, Clone)]
pub struct LimitMonitor {
    plates: Plates,
    limits: PerPlate<ActuatorLimits>,
    source: LimitSource,
    /// Per plate and quantity: the first time, the largest excess and its demand.
    seen: PerPlate<[Option<(f64, f64, f64)>; 4]>,
    /// Largest absolute value per plate and quantity.
    peak: PerPlate<[f64; 4]>,
}

impl LimitMonitor {
    /// A watch on the limits of `plates`' actuators, for demands of `source`.
    pub fn new(plates: &Plates, limits: PerPlate<ActuatorLimits>, source: LimitSource) -> Self {
        LimitMonitor {
            plates: plates.clone(),
            limits,
            source,
            seen: [[None; 4]; MAX_PLATES],
            peak: [[0.0; 4]; MAX_PLATES],
        }
    }

    const QUANTITIES: [LimitQuantity; 4] = [
        LimitQuantity::Displacement,
        LimitQuantity::Velocity,
        LimitQuantity::Acceleration,
        LimitQuantity::Force,
    ];

    /// Looks at one plate's values at `t_s`: displacement, velocity, acceleration and
    /// force (`None` for what is not known). Returns whether a limit was exceeded for the
    /// first time.
    pub fn observe(&mut self, plate: usize, t_s: f64, values: [Option<f64>; 4]) -> bool {
        self.observe_some(plate, t_s, values, [true; 4])
    }

    /// As [`Self::observe`], checking only the quantities of `checked` against their
    /// limits (the others count for the peaks only).
    pub fn observe_some(
        &mut self,
        plate: usize,
        t_s: f64,
        values: [Option<f64>; 4],
        checked: [bool; 4],
    ) -> bool {
        let mut first = false;
        for (q, value) in values.iter().enumerate() {
            let Some(v) = *value else { continue };
            self.peak[plate][q] = self.peak[plate][q].max(v.abs());
            if !checked[q] {
                continue;
            }
            let (excess, _) = self.limits[plate].excess(Self::QUANTITIES[q], v);
            if excess > 0.0 {
                match &mut self.seen[plate][q] {
                    Some((_, worst, demand)) => {
                        if excess > *worst {
                            *worst = excess;
                            *demand = v;
                        }
                    }
                    slot @ None => {
                        *slot = Some((t_s, excess, v));
                        first = true;
                    }
                }
            }
        }
        first
    }

    /// The largest absolute displacement, velocity, acceleration and force of a plate.
    pub fn peaks(&self, plate: usize) -> [f64; 4] {
        self.peak[plate]
    }

    /// Every limit exceeded so far, by plate and quantity.
    pub fn exceeded(&self) -> Vec<LimitExceeded> {
        let mut out = Vec::new();
        for plate in self.plates.iter() {
            let p = plate.index();
            for (q, seen) in self.seen[p].iter().enumerate() {
                if let Some((first_s, _, demand)) = *seen {
                    let quantity = Self::QUANTITIES[q];
                    out.push(LimitExceeded {
                        plate: self.plates.name(plate),
                        quantity,
                        limit: self.limits[p].excess(quantity, demand).1,
                        demand,
                        first_s,
                        source: self.source,
                    });
                }
            }
        }
        out
    }
}

/// Checks a command (the excitation, sampled every `step_s` over `duration_s`) against
/// the limits: stroke, velocity (the larger of the command's own and the rate between
/// samples) and acceleration (the change of velocity over two steps, as the controller
/// sees it). The force depends on the truck: it is checked in the run.
pub fn check_command(
    plates: &Plates,
    limits: &PerPlate<ActuatorLimits>,
    command: &crate::excitation::Excitation,
    step_s: f64,
    duration_s: f64,
) -> Vec<LimitExceeded> {
    let mut monitor = LimitMonitor::new(plates, *limits, LimitSource::Command);
    let n = (duration_s / step_s + 1e-9).floor() as usize;
    let at = |i: usize| command.plates_at(i as f64 * step_s);
    let (mut previous, mut now) = (at(0), at(0));
    for i in 0..=n {
        let next = at(i + 1);
        for p in 0..plates.len() {
            let mut v = now[p].velocity_m_s;
            if i > 0 {
                let rate = (now[p].displacement_m - previous[p].displacement_m) / step_s;
                if rate.abs() > v.abs() {
                    v = rate;
                }
            }
            let a =
                (i > 0).then(|| (next[p].velocity_m_s - previous[p].velocity_m_s) / (2.0 * step_s));
            monitor.observe(
                p,
                i as f64 * step_s,
                [Some(now[p].displacement_m), Some(v), a, None],
            );
        }
        previous = now;
        now = next;
    }
    monitor.exceeded()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_limit_is_reported_once_with_its_worst_demand() {
        let limits = [ActuatorLimits {
            lower_m: -0.1,
            upper_m: 0.1,
            max_velocity_m_s: 1.0,
            max_acceleration_m_s2: 50.0,
            max_force_n: 1e5,
        }; MAX_PLATES];
        let mut m = LimitMonitor::new(&Plates::default(), limits, LimitSource::Run);
        assert!(!m.observe(0, 0.0, [Some(0.05), Some(0.5), Some(10.0), Some(5e4)]));
        assert!(m.observe(0, 0.1, [Some(-0.12), Some(-1.5), Some(10.0), Some(5e4)]));
        assert!(!m.observe(0, 0.2, [Some(-0.15), Some(1.2), Some(10.0), Some(5e4)]));
        let e = m.exceeded();
        assert_eq!(e.len(), 2);
        assert_eq!(e[0].quantity, LimitQuantity::Displacement);
        assert_eq!((e[0].limit, e[0].demand, e[0].first_s), (-0.1, -0.15, 0.1));
        assert_eq!(e[1].quantity, LimitQuantity::Velocity);
        assert_eq!((e[1].limit, e[1].demand, e[1].first_s), (1.0, -1.5, 0.1));
        assert_eq!(m.peaks(0), [0.15, 1.5, 10.0, 5e4]);
    }
}
