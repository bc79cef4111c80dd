//! The animation: every body's and plate's pose at the animation rate (the 3D model's,
//! or the half truck's bounce and pitch when it ran alone), and the force elements drawn
//! between their moving attachment points.

use super::*;

/// The body poses of the half truck at the animation rate, from its series: each body
/// rises by its bounce and turns by its pitch (the axles and seats only rise).
pub fn linear_frames(truck: &Truck, series: &Series, every: usize) -> Vec<Frame> {
    let get = |n: &str| series.get(n);
    let body_dofs = |b: &crate::vehicle::Body| -> (Option<&[f64]>, Option<&[f64]>) {
        match b.role {
            BodyRole::Chassis => (get(names::CHASSIS_DISPLACEMENT), get(names::CHASSIS_PITCH)),
            BodyRole::Cabin => (get(names::CABIN_DISPLACEMENT), get(names::CABIN_PITCH)),
            BodyRole::Axle(_) => (get(&names::dof(&b.name, false)[0]), None),
            BodyRole::DriverSeat | BodyRole::CodriverSeat => (get(names::SEAT_DISPLACEMENT), None),
            BodyRole::Plate(p) => (get(&names::plate(&truck.plate_name(p))), None),
            BodyRole::Ground | BodyRole::Other => (None, None),
        }
    };
    // Pitch turns a body about its own CG; the seats ride on the cabin's pitch.
    let cabin_pitch = get(names::CABIN_PITCH);
    (0..series.time_s.len())
        .step_by(every.max(1))
        .map(|i| Frame {
            time_s: series.time_s[i],
            poses: truck
                .bodies
                .iter()
                .map(|b| {
                    let (z, pitch) = body_dofs(b);
                    let pitch = pitch
                        .or(
                            matches!(b.role, BodyRole::DriverSeat | BodyRole::CodriverSeat)
                                .then_some(cabin_pitch)
                                .flatten(),
                        )
                        .map_or(0.0, |p| p[i]);
                    // The thesis' pitch lifts the front: a negative rotation about y.
                    let q = nalgebra::UnitQuaternion::from_euler_angles(0.0, -pitch, 0.0);
                    let o = b.vehicle_from_link.translation.vector;
                    let about = if matches!(b.role, BodyRole::DriverSeat | BodyRole::CodriverSeat) {
                        truck.body_with_role(BodyRole::Cabin).cg_m.coords
                    } else {
                        b.cg_m.coords
                    };
                    let t = about
                        + q * (o - about)
                        + nalgebra::Vector3::new(0.0, 0.0, z.map_or(0.0, |z| z[i]));
                    BodyPose {
                        translation_m: [t.x, t.y, t.z],
                        rotation_xyzw: [q.i, q.j, q.k, q.w],
                    }
                })
                .collect(),
        })
        .collect()
}

pub(crate) fn log_frames(rec: &RecordingStream, truck: &Truck, frames: &[Frame]) -> LogResult<()> {
    if frames.is_empty() {
        return Ok(());
    }
    for (k, b) in truck.bodies.iter().enumerate() {
        if b.visuals.is_empty() {
            continue;
        }
        let translations = frames
            .iter()
            .map(|f| f.poses[k].translation_m.map(|v| v as f32));
        let rotations = frames.iter().map(|f| {
            let r = f.poses[k].rotation_xyzw;
            rerun::Quaternion::from_xyzw([r[0] as f32, r[1] as f32, r[2] as f32, r[3] as f32])
        });
        rec.send_columns(
            body_entity(&b.name),
            [time_column(frames.iter().map(|f| f.time_s))],
            rerun::Transform3D::default()
                .with_many_translation(translations)
                .with_many_quaternion(rotations)
                .columns_of_unit_batches()?,
        )?;
    }
    // The force elements as lines between their attachment points.
    let body_index = |name: &str| truck.bodies.iter().position(|b| b.name == name);
    let attach =
        |pose: &BodyPose, b: &crate::vehicle::Body, p: &nalgebra::Point3<f64>| -> [f32; 3] {
            let local = b.vehicle_from_link.inverse_transform_point(p);
            let [x, y, z, w] = pose.rotation_xyzw;
            let q =
                nalgebra::UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(w, x, y, z));
            let t = nalgebra::Vector3::from(pose.translation_m);
            let v = q * local.coords + t;
            [v.x as f32, v.y as f32, v.z as f32]
        };
    let elements: Vec<_> = truck
        .elements
        .iter()
        .filter(|e| e.role != ElementRole::Locator && e.role != ElementRole::AntiRollBar)
        .filter_map(|e| Some((e, body_index(&e.parent)?, body_index(&e.child)?)))
        .collect();
    // The lines need not move as smoothly as the bodies: a quarter of the frames.
    let line_frames: Vec<&Frame> = frames.iter().step_by(LINE_FRAME_STRIDE).collect();
    let mut strips: Vec<Vec<[f32; 3]>> = Vec::with_capacity(line_frames.len() * elements.len());
    for f in &line_frames {
        for (e, ip, ic) in &elements {
            strips.push(vec![
                attach(&f.poses[*ip], &truck.bodies[*ip], &e.parent_point_m),
                attach(&f.poses[*ic], &truck.bodies[*ic], &e.child_point_m),
            ]);
        }
    }
    let colors = elements.iter().map(|(e, _, _)| match e.role {
        ElementRole::Tyre => rerun::Color::from_rgb(60, 60, 60),
        ElementRole::LeafSpring => rerun::Color::from_rgb(120, 200, 80),
        ElementRole::CabinMount => rerun::Color::from_rgb(240, 200, 40),
        ElementRole::SeatSuspension => rerun::Color::from_rgb(200, 80, 200),
        _ => rerun::Color::from_rgb(200, 200, 200),
    });
    rec.log_static(
        "world/elements",
        &rerun::LineStrips3D::update_fields()
            .with_colors(colors)
            .with_radii([0.015f32]),
    )?;
    rec.send_columns(
        "world/elements",
        [time_column(line_frames.iter().map(|f| f.time_s))],
        rerun::LineStrips3D::new(strips)
            .columns(std::iter::repeat_n(elements.len(), line_frames.len()))?,
    )?;
    Ok(())
}
