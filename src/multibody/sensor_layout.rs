//! Which sensors a truck has: its named channels for the bodies with a role (the seats at
//! their cushions, cabin, chassis and axles at their CGs, the accelerometers of ISO 2631-1
//! and ISO 10326-1), a body's own channels for any other body, every element's, the
//! plates' and the energy balance's. What each measures and how it is read is
//! `sensors.rs`.

use rapier3d_f64::prelude::Vector;

use super::kinematics::vec;
use super::parts::{BodyModel, ElementModel};
use super::sensors::{Angle, EnergyChannel, QUANTITIES, Sensor, SensorKind};
use crate::elements::Motion;
use crate::series::names;
use crate::vehicle::{BodyRole, ElementRole, Plates};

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
