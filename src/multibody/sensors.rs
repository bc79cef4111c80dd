//! The sensors of the 3D truck, each defined once as a name (with its unit) and what it
//! measures. A sensor is read from the simulation's state ([`Sensor::read`]) and, where it
//! is linear, turned into an output of the linearised truck ([`Sensor::linear_row`]), so
//! the simulated and the linearised series have the same channels.
//!
//! Seat channels are at the cushion (the seat link's origin), along the seat's own axes,
//! as a seat-pad accelerometer measures; body channels at the CG; pitch is positive when
//! it lifts the front (the thesis' sign), roll when it lifts the left side.

use rapier3d_f64::prelude::{Matrix, Vector};

use super::energy::EnergyAccount;
use super::kinematics::{BodyNow, Design, vec};
use super::linearised::{Linearised, OutputRow, point_rows, rotation_rows};
use super::parts::{BodyModel, ElementModel};
use super::state::ElementNow;
use crate::elements::Motion;
use crate::excitation::PlateMotion;
use crate::series::names;
use crate::vehicle::{BodyRole, ElementRole, PerPlate, Plate, Plates};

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

const QUANTITIES: [Quantity; 3] = [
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
    fn new(name: impl Into<String>, kind: SensorKind) -> Self {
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

    /// The sensor's value at one instant of a simulation.
    pub(crate) fn read(&self, r: &Reading) -> f64 {
        match &self.kind {
            SensorKind::Vertical {
                body,
                point,
                quantity,
                body_axes,
            } => {
                let (d, v, a, to_body) = Self::point(r, *body, *point);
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
                let rel = r.now[*body].rotation * r.designs[*body].rotation.inverse();
                let to_body = Matrix::from_quat(rel).transpose();
                let (roll, pitch) = euler(rel);
                let (w, al) = (
                    to_body * r.velocity[*body].1,
                    to_body * r.acceleration[*body].1,
                );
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
                let (_, _, a, to_body) = Self::point(r, *body, *point);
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

/// The sensors of a model: the truck's named channels for the bodies that have a role
/// (seats at their cushions, cabin, chassis and axles at their CGs, the accelerometers of
/// ISO 2631-1 and ISO 10326-1), a body's own channels for any other body, then every
/// element's, the plates' and the energy balance's.
pub(crate) fn sensors(
    bodies: &[BodyModel],
    elements: &[ElementModel],
    plates: &Plates,
) -> Vec<Sensor> {
    let mut out = Vec::new();
    body_sensors(bodies, &mut out);
    accelerometers(bodies, elements, &mut out);
    element_sensors(elements, &mut out);
    for p in plates.iter() {
        out.push(Sensor::new(
            names::plate(&plates.name(p)),
            SensorKind::Plate { plate: p },
        ));
    }
    for (n, c) in [
        (names::ENERGY_VIBRATION, EnergyChannel::Vibration),
        (names::ENERGY_INPUT, EnergyChannel::Input),
        (names::ENERGY_DISSIPATED, EnergyChannel::Dissipated),
        (names::ENERGY_RESIDUAL, EnergyChannel::Residual),
    ] {
        out.push(Sensor::new(n, SensorKind::Energy(c)));
    }
    out
}

fn find(bodies: &[BodyModel], role: BodyRole) -> Option<usize> {
    bodies.iter().position(|b| b.role == role)
}

/// A body's CG in its link frame, m.
fn com_local(bodies: &[BodyModel], i: usize) -> Vector {
    let b = &bodies[i];
    vec(&(b.rotation.inverse() * (b.cg - b.origin)))
}

/// A point's vertical displacement, velocity and acceleration (in the body's axes or the
/// world's).
fn vertical(out: &mut Vec<Sensor>, name: &str, body: usize, point: Vector, body_axes: bool) {
    for (n, q) in names::dof(name, false).into_iter().zip(QUANTITIES) {
        out.push(Sensor::new(
            n,
            SensorKind::Vertical {
                body,
                point,
                quantity: q,
                body_axes,
            },
        ));
    }
}

/// A body's pitch or roll angle, rate and angular acceleration.
fn angle(out: &mut Vec<Sensor>, name: &str, body: usize, a: Angle) {
    for (n, q) in names::dof(name, true).into_iter().zip(QUANTITIES) {
        out.push(Sensor::new(
            n,
            SensorKind::Angle {
                body,
                angle: a,
                quantity: q,
            },
        ));
    }
}

/// The bodies' motions: the seats at their cushions, cabin, chassis and axles at their
/// CGs; any other body its own vertical motion at the CG, roll and pitch, and its angular
/// velocity in its own axes.
fn body_sensors(bodies: &[BodyModel], out: &mut Vec<Sensor>) {
    if let Some(s) = find(bodies, BodyRole::DriverSeat) {
        vertical(out, "seat", s, Vector::ZERO, true);
    }
    if let Some(s) = find(bodies, BodyRole::CodriverSeat) {
        vertical(out, "codriver_seat", s, Vector::ZERO, true);
    }
    for (role, name, pitch) in [
        (BodyRole::Cabin, "cabin", true),
        (BodyRole::Chassis, "chassis", true),
    ] {
        if let Some(b) = find(bodies, role) {
            vertical(out, name, b, com_local(bodies, b), false);
            if pitch {
                angle(out, &format!("{name}_pitch"), b, Angle::Pitch);
            }
            angle(out, &format!("{name}_roll"), b, Angle::Roll);
        }
    }
    // The axles front first, each under its link's name (`front_axle`, `drive_1_axle`).
    let mut axles: Vec<(usize, usize)> = (bodies.iter().enumerate())
        .filter_map(|(i, b)| match b.role {
            BodyRole::Axle(a) => Some((a, i)),
            _ => None,
        })
        .collect();
    axles.sort_unstable();
    for (_, b) in axles {
        let name = &bodies[b].name;
        vertical(out, name, b, com_local(bodies, b), false);
        angle(out, &format!("{name}_roll"), b, Angle::Roll);
    }
    for (i, b) in bodies.iter().enumerate() {
        if b.role == BodyRole::Other {
            vertical(out, &b.name, i, com_local(bodies, i), false);
            angle(out, &format!("{}_pitch", b.name), i, Angle::Pitch);
            angle(out, &format!("{}_roll", b.name), i, Angle::Roll);
            for (axis, a) in ["x", "y", "z"].iter().enumerate() {
                out.push(Sensor::new(
                    format!("{}.angular_velocity_{a}_rad_s", b.name),
                    SensorKind::AngularVelocity { body: i, axis },
                ));
            }
        }
    }
}

/// Accelerometers, in the body's own axes: seat cushions, the cabin floor under each seat
/// (where its suspension meets the cabin, under the seat or under its frame), the chassis
/// CG.
fn accelerometers(bodies: &[BodyModel], elements: &[ElementModel], out: &mut Vec<Sensor>) {
    let (driver, codriver) = (
        find(bodies, BodyRole::DriverSeat),
        find(bodies, BodyRole::CodriverSeat),
    );
    let cabin = find(bodies, BodyRole::Cabin);
    let floor = |seat: usize| -> Option<(usize, Vector)> {
        let c = cabin?;
        // The suspension carries the seat itself, or the seat's frame under its cushion.
        let carries =
            |b: usize| b == seat || elements.iter().any(|e| e.parent == b && e.child == seat);
        let p = elements
            .iter()
            .find(|e| e.parent == c && carries(e.child))
            .map(|e| e.parent_point)
            .unwrap_or(bodies[seat].origin);
        let b = &bodies[c];
        Some((c, vec(&(b.rotation.inverse() * (p - b.origin)))))
    };
    let mut points: Vec<(&str, usize, Vector)> = Vec::new();
    if let Some(s) = driver {
        points.push(("driver_seat", s, Vector::ZERO));
    }
    if let Some(s) = codriver {
        points.push(("codriver_seat", s, Vector::ZERO));
    }
    if let Some((c, p)) = driver.and_then(floor) {
        points.push(("cabin_floor_driver", c, p));
    }
    if let Some((c, p)) = codriver.and_then(floor) {
        points.push(("cabin_floor_codriver", c, p));
    }
    if let Some(c) = find(bodies, BodyRole::Chassis) {
        points.push(("chassis_cg", c, com_local(bodies, c)));
    }
    for (name, body, point) in points {
        for (axis, a) in ["x", "y", "z"].iter().enumerate() {
            out.push(Sensor::new(
                format!("{name}.acceleration_{a}_m_s2"),
                SensorKind::Acceleration { body, point, axis },
            ));
        }
    }
}

/// Every element's deflection (or twist) and force (or torque); a tyre's load and contact.
fn element_sensors(elements: &[ElementModel], out: &mut Vec<Sensor>) {
    for (k, e) in elements.iter().enumerate() {
        match e.motion {
            Motion::Torsion => {
                out.push(Sensor::new(
                    format!("element.{}.twist_rad", e.name),
                    SensorKind::Twist { element: k },
                ));
                out.push(Sensor::new(
                    format!("element.{}.torque_n_m", e.name),
                    SensorKind::Torque { element: k },
                ));
            }
            Motion::Translation => {
                out.push(Sensor::new(
                    names::deflection(&e.name),
                    SensorKind::Deflection { element: k },
                ));
                out.push(Sensor::new(
                    names::force(&e.name),
                    SensorKind::Force { element: k },
                ));
                if e.role == ElementRole::Tyre {
                    out.push(Sensor::new(
                        names::tyre_load(&e.name),
                        SensorKind::Load { element: k },
                    ));
                    out.push(Sensor::new(
                        names::tyre_contact(&e.name),
                        SensorKind::Contact { element: k },
                    ));
                }
            }
        }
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
