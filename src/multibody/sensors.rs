//! The sensors of the 3D truck, each defined once as a name (with its unit) and what it
//! measures. A sensor is read from the simulation's state ([`Sensor::read_cached`]) and, where it
//! is linear, turned into an output of the linearised truck ([`Sensor::linear_row`]), so
//! the simulated and the linearised series have the same channels.
//!
//! Seat channels are at the cushion (the seat link's origin), along the seat's own axes,
//! as a seat-pad accelerometer measures; body channels at the CG; pitch is positive when
//! it lifts the front (the thesis' sign), roll when it lifts the left side.

use rapier3d_f64::prelude::{Matrix, Vector};

use super::energy::EnergyAccount;
use super::kinematics::{BodyNow, Design};
use super::linearised::{Linearised, OutputRow, point_rows, rotation_rows};
use super::parts::{BodyModel, ElementModel};
use super::state::ElementNow;
use crate::elements::Motion;
use crate::excitation::PlateMotion;
use crate::series::names;
use crate::vehicle::{ElementRole, PerPlate, Plate};

/// Displacement (angle), velocity (rate) or acceleration.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Quantity {
    /// m or rad.
    Displacement,
    /// m/s or rad/s.
    Velocity,
    /// m/s^2 or rad/s^2.
    Acceleration,
}

pub(crate) const QUANTITIES: [Quantity; 3] = [
    Quantity::Displacement,
    Quantity::Velocity,
    Quantity::Acceleration,
];

/// A rotation of a body from its design pose.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Angle {
    /// About x, positive lifting the left side.
    Roll,
    /// About y, positive lifting the front (a negative rotation about y).
    Pitch,
}

/// What a sensor measures.
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum SensorKind {
    /// Vertical (world z) motion of a point fixed on a body (link frame); its
    /// acceleration along the body's own z axis when `body_axes`.
    Vertical {
        body: usize,
        point: Vector,
        quantity: Quantity,
        body_axes: bool,
    },
    /// An angle of a body.
    Angle {
        body: usize,
        angle: Angle,
        quantity: Quantity,
    },
    /// Acceleration of a point (link frame) along one of the body's own axes.
    Acceleration {
        body: usize,
        point: Vector,
        axis: usize,
    },
    /// Angular velocity of a body about one of its own axes, rad/s.
    AngularVelocity { body: usize, axis: usize },
    /// An element's extension from its design length, m.
    Deflection { element: usize },
    /// An element's dynamic force along its extension (compression positive), N.
    Force { element: usize },
    /// A tyre's total load, N.
    Load { element: usize },
    /// Whether a tyre touches its plate, 1 or 0.
    Contact { element: usize },
    /// A torsion element's twist, rad.
    Twist { element: usize },
    /// A torsion element's dynamic torque, N m.
    Torque { element: usize },
    /// A plate's displacement, m.
    Plate { plate: Plate },
    /// An energy of the balance, J.
    Energy(EnergyChannel),
}

/// The energy channels.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum EnergyChannel {
    Vibration,
    Input,
    Dissipated,
    Residual,
}

/// One sensor: its channel name and what it measures.
#[derive(Debug, Clone, PartialEq)]
pub struct Sensor {
    /// Channel name with its unit (`seat.acceleration_m_s2`).
    pub name: String,
    pub(crate) kind: SensorKind,
}

/// What a reading needs of the simulation at one instant.
pub(crate) struct Reading<'a> {
    pub now: &'a [BodyNow],
    pub designs: &'a [Design],
    /// Velocity (linear, angular) of each body at the instant.
    pub velocity: &'a [(Vector, Vector)],
    /// Acceleration (linear, angular) of each body.
    pub acceleration: &'a [(Vector, Vector)],
    pub elements: &'a [ElementNow],
    pub plates: &'a PerPlate<PlateMotion>,
    pub energy: &'a EnergyAccount,
    pub large_rotations: bool,
}

/// The ZYX (yaw, pitch, roll) roll and pitch of a unit quaternion, with the thesis'
/// sign for pitch.
fn euler(r: rapier3d_f64::prelude::Rotation) -> (f64, f64) {
    let roll_x = (2.0 * (r.w * r.x + r.y * r.z)).atan2(1.0 - 2.0 * (r.x * r.x + r.y * r.y));
    let pitch_y = (2.0 * (r.w * r.y - r.z * r.x)).clamp(-1.0, 1.0).asin();
    (roll_x, -pitch_y)
}

impl Sensor {
    pub(crate) fn new(name: impl Into<String>, kind: SensorKind) -> Self {
        Sensor {
            name: name.into(),
            kind,
        }
    }

    /// Motion of a point of body `i` (its arm from the CG now, and at design): exact with
    /// large rotations; by small-angle kinematics about the design pose without (no
    /// centripetal term, design axes), as the half truck measures. Displacement from
    /// design, velocity, acceleration (world) and the rotation from world to the body's
    /// sensor axes.
    fn point(r: &Reading, i: usize, point: Vector) -> (Vector, Vector, Vector, Matrix) {
        let b = &r.now[i];
        let d = &r.designs[i];
        let arm = b.origin + b.matrix * point - b.com;
        let arm0 = d.origin + d.rotation * point - d.com;
        let (a, alpha) = r.acceleration[i];
        let (v, w) = r.velocity[i];
        if r.large_rotations {
            (
                (b.com + arm) - (d.com + arm0),
                v + w.cross(arm),
                a + alpha.cross(arm) + w.cross(w.cross(arm)),
                b.matrix.transpose(),
            )
        } else {
            let th = b.rotation_vector(d);
            (
                (b.com - d.com) + th.cross(arm0),
                v + w.cross(arm0),
                a + alpha.cross(arm0),
                Matrix::from_quat(d.rotation).transpose(),
            )
        }
    }

    /// The sensor's value at one instant of a simulation, with the kinematics of the last
    /// point and the angles of the last body kept in `cache` for the sensors after it: a point's displacement, velocity
    /// and acceleration channels (and a body's roll and pitch ones) stand together, and
    /// each would otherwise recompute them. `cache` holds one instant's reading only.
    pub(crate) fn read_cached(&self, r: &Reading, cache: &mut ReadCache) -> f64 {
        match &self.kind {
            SensorKind::Vertical {
                body,
                point,
                quantity,
                body_axes,
            } => {
                let (d, v, a, to_body) = cache.point(r, *body, *point);
                match quantity {
                    Quantity::Displacement => d.z,
                    Quantity::Velocity => v.z,
                    Quantity::Acceleration if *body_axes => (to_body * a).z,
                    Quantity::Acceleration => a.z,
                }
            }
            SensorKind::Angle {
                body,
                angle,
                quantity,
            } => {
                let (roll, pitch, w, al) = cache.angles(r, *body);
                match (angle, quantity) {
                    (Angle::Roll, Quantity::Displacement) => roll,
                    (Angle::Roll, Quantity::Velocity) => w.x,
                    (Angle::Roll, Quantity::Acceleration) => al.x,
                    (Angle::Pitch, Quantity::Displacement) => pitch,
                    (Angle::Pitch, Quantity::Velocity) => -w.y,
                    (Angle::Pitch, Quantity::Acceleration) => -al.y,
                }
            }
            SensorKind::Acceleration { body, point, axis } => {
                let (_, _, a, to_body) = cache.point(r, *body, *point);
                (to_body * a)[*axis]
            }
            SensorKind::AngularVelocity { body, axis } => {
                (r.now[*body].matrix.transpose() * r.velocity[*body].1)[*axis]
            }
            SensorKind::Deflection { element } | SensorKind::Twist { element } => {
                r.elements[*element].extension_m
            }
            SensorKind::Force { element } | SensorKind::Torque { element } => {
                let e = &r.elements[*element];
                e.compression_n - e.static_n
            }
            SensorKind::Load { element } => r.elements[*element].compression_n,
            SensorKind::Contact { element } => {
                if r.elements[*element].contact {
                    1.0
                } else {
                    0.0
                }
            }
            SensorKind::Plate { plate } => r.plates[plate.index()].displacement_m,
            SensorKind::Energy(c) => match c {
                EnergyChannel::Vibration => r.energy.vibration_j(),
                EnergyChannel::Input => r.energy.input_work_j,
                EnergyChannel::Dissipated => r.energy.dissipated_j,
                EnergyChannel::Residual => r.energy.residual_j(),
            },
        }
    }

    /// A body's roll and pitch from its design orientation, its angular velocity and
    /// acceleration in its own axes.
    fn angles(r: &Reading, body: usize) -> (f64, f64, Vector, Vector) {
        let rel = r.now[body].rotation * r.designs[body].rotation.inverse();
        let to_body = Matrix::from_quat(rel).transpose();
        let (roll, pitch) = euler(rel);
        (
            roll,
            pitch,
            to_body * r.velocity[body].1,
            to_body * r.acceleration[body].1,
        )
    }

    /// The sensor as an output of the linearised truck, when it is linear (not a tyre's
    /// contact, not an energy).
    pub(crate) fn linear_row(
        &self,
        lin: &Linearised,
        bodies: &[BodyModel],
        elements: &[ElementModel],
    ) -> Option<OutputRow> {
        let dynamic = &lin.dynamic;
        let n = lin.coordinates();
        let mut row = OutputRow::zeros(n);
        let reduce = |full: nalgebra::RowDVector<f64>| -> nalgebra::DVector<f64> {
            (full * &lin.basis).transpose()
        };
        let set = |row: &mut OutputRow, q: Quantity, v: nalgebra::DVector<f64>| match q {
            Quantity::Displacement => row.q = v,
            Quantity::Velocity => row.dq = v,
            Quantity::Acceleration => row.ddq = v,
        };
        match &self.kind {
            SensorKind::Vertical {
                body,
                point,
                quantity,
                body_axes,
            } => {
                let b = &bodies[*body];
                let world = b.origin + b.rotation * super::kinematics::na(*point);
                let rows = point_rows(bodies, dynamic, *body, &world);
                let r0 = b.rotation.inverse().to_rotation_matrix();
                let z = if *body_axes && *quantity == Quantity::Acceleration {
                    let local = r0.matrix() * rows.fixed_rows::<3>(0);
                    local.row(2).clone_owned()
                } else {
                    rows.row(2).clone_owned()
                };
                set(&mut row, *quantity, reduce(z));
            }
            SensorKind::Angle {
                body,
                angle,
                quantity,
            } => {
                let rows = rotation_rows(dynamic, *body);
                let r = match angle {
                    Angle::Roll => rows.row(0).clone_owned(),
                    Angle::Pitch => -rows.row(1).clone_owned(),
                };
                set(&mut row, *quantity, reduce(r));
            }
            SensorKind::Acceleration { body, point, axis } => {
                let b = &bodies[*body];
                let world = b.origin + b.rotation * super::kinematics::na(*point);
                let rows = point_rows(bodies, dynamic, *body, &world);
                let r0 = b.rotation.inverse().to_rotation_matrix();
                let local = r0.matrix() * rows.fixed_rows::<3>(0);
                row.ddq = reduce(local.row(*axis).clone_owned());
            }
            SensorKind::Deflection { element }
            | SensorKind::Force { element }
            | SensorKind::Load { element }
            | SensorKind::Twist { element }
            | SensorKind::Torque { element } => {
                let e = &elements[*element];
                let (g, plates) = super::linearised::element_rows(bodies, dynamic, e);
                let (axis, sign) = match e.motion {
                    Motion::Torsion => (0, 1.0),
                    Motion::Translation => (2, e.extension_sign),
                };
                let q = reduce(g.row(axis).clone_owned() * sign);
                let u: PerPlate<f64> = std::array::from_fn(|p| plates[(axis, p)] * sign);
                match &self.kind {
                    SensorKind::Deflection { .. } | SensorKind::Twist { .. } => {
                        row.q = q;
                        row.u = u;
                    }
                    _ => {
                        let t = e.law.tangent(&e.preload);
                        let (k, c) = (t.stiffness[(axis, axis)], t.damping[(axis, axis)]);
                        row.q = &q * -k;
                        row.dq = &q * -c;
                        row.u = u.map(|x| -k * x);
                        row.du = u.map(|x| -c * x);
                        if matches!(self.kind, SensorKind::Load { .. }) {
                            row.offset = e.static_force_n();
                        }
                    }
                }
            }
            SensorKind::AngularVelocity { body, axis } => {
                let rows = rotation_rows(dynamic, *body);
                let r0 = bodies[*body].rotation.inverse().to_rotation_matrix();
                let local = r0.matrix() * rows.fixed_rows::<3>(0);
                row.dq = reduce(local.row(*axis).clone_owned());
            }
            SensorKind::Plate { plate } => row.u[plate.index()] = 1.0,
            SensorKind::Contact { .. } | SensorKind::Energy(_) => return None,
        }
        Some(row)
    }
}

/// Adds to a series the element groups' channels (the mean of the instances: the
/// symmetric part that the half truck represents) and every element's and group's static
/// force.
pub(crate) fn add_group_channels(s: &mut crate::series::Series, elements: &[ElementModel]) {
    let translational: Vec<&ElementModel> = elements
        .iter()
        .filter(|e| e.motion == Motion::Translation)
        .collect();
    for e in &translational {
        s.static_force_n.insert(e.name.clone(), e.static_force_n());
    }
    let mut groups: Vec<&str> = Vec::new();
    for e in &translational {
        if !groups.contains(&e.group.as_str())
            && translational.iter().filter(|x| x.group == e.group).count() > 1
        {
            groups.push(&e.group);
        }
    }
    for g in groups {
        let members: Vec<&&ElementModel> = translational.iter().filter(|e| e.group == g).collect();
        let mean = |s: &crate::series::Series, f: &dyn Fn(&str) -> String| -> Option<Vec<f64>> {
            let cols: Vec<&[f64]> = members.iter().filter_map(|e| s.get(&f(&e.name))).collect();
            (cols.len() == members.len()).then(|| {
                (0..s.time_s.len())
                    .map(|i| cols.iter().map(|c| c[i]).sum::<f64>() / cols.len() as f64)
                    .collect()
            })
        };
        let d = mean(s, &|n| names::deflection(n));
        let f = mean(s, &|n| names::force(n));
        let tyre = members.iter().all(|e| e.role == ElementRole::Tyre);
        let load = if tyre {
            mean(s, &|n| names::tyre_load(n))
        } else {
            None
        };
        if let Some(d) = d {
            s.push(names::deflection(g), d);
        }
        if let Some(f) = f {
            s.push(names::force(g), f);
        }
        if let Some(l) = load {
            s.push(names::tyre_load(g), l);
        }
        let stat = members.iter().map(|e| e.static_force_n()).sum::<f64>() / members.len() as f64;
        s.static_force_n.insert(g.to_string(), stat);
    }
}

/// What consecutive sensors of one instant share (see [`Sensor::read_cached`]).
#[derive(Debug, Default)]
pub(crate) struct ReadCache {
    point: Option<((usize, Vector), PointKinematics)>,
    angles: Option<(usize, (f64, f64, Vector, Vector))>,
}

/// A point's displacement, velocity and acceleration (world axes) and the world-to-body
/// rotation.
type PointKinematics = (Vector, Vector, Vector, Matrix);

impl ReadCache {
    fn point(&mut self, r: &Reading, body: usize, point: Vector) -> PointKinematics {
        match self.point {
            Some((key, k)) if key == (body, point) => k,
            _ => {
                let k = Sensor::point(r, body, point);
                self.point = Some(((body, point), k));
                k
            }
        }
    }

    fn angles(&mut self, r: &Reading, body: usize) -> (f64, f64, Vector, Vector) {
        match self.angles {
            Some((b, a)) if b == body => a,
            _ => {
                let a = Sensor::angles(r, body);
                self.angles = Some((body, a));
                a
            }
        }
    }
}
