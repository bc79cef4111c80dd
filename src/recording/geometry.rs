//! The truck's geometry from its URDF visuals, logged once as static data: each body's
//! shapes under its entity, the force elements as lines.

use super::*;

pub(crate) fn log_geometry(rec: &RecordingStream, truck: &Truck) -> LogResult<()> {
    let urdf_dir = truck.urdf_file.parent().unwrap_or(Path::new("."));
    for b in &truck.bodies {
        for v in &b.visuals {
            let path = format!("{}/{}", body_entity(&b.name), v.name);
            let c = v.link_from_visual.translation.vector.map(|x| x as f32);
            let q = v.link_from_visual.rotation;
            let center = [c.x, c.y, c.z];
            let quat =
                rerun::Quaternion::from_xyzw([q.i as f32, q.j as f32, q.k as f32, q.w as f32]);
            let color = rgba8(v.rgba);
            match &v.shape {
                Shape::Box { size_m } => rec.log_static(
                    path,
                    &rerun::Boxes3D::from_half_sizes([[
                        size_m.x as f32 / 2.0,
                        size_m.y as f32 / 2.0,
                        size_m.z as f32 / 2.0,
                    ]])
                    .with_centers([center])
                    .with_quaternions([quat])
                    .with_colors([color])
                    .with_fill_mode(rerun::FillMode::Solid),
                )?,
                Shape::Cylinder { radius_m, length_m } => rec.log_static(
                    path,
                    &rerun::Cylinders3D::from_lengths_and_radii(
                        [*length_m as f32],
                        [*radius_m as f32],
                    )
                    .with_centers([center])
                    .with_quaternions([quat])
                    .with_colors([color])
                    .with_fill_mode(rerun::FillMode::Solid),
                )?,
                Shape::Capsule { radius_m, length_m } => rec.log_static(
                    path,
                    &rerun::Capsules3D::from_lengths_and_radii(
                        [*length_m as f32],
                        [*radius_m as f32],
                    )
                    .with_translations([center])
                    .with_quaternions([quat])
                    .with_colors([color]),
                )?,
                Shape::Sphere { radius_m } => rec.log_static(
                    path,
                    &rerun::Ellipsoids3D::from_radii([*radius_m as f32])
                        .with_centers([center])
                        .with_colors([color])
                        .with_fill_mode(rerun::FillMode::Solid),
                )?,
                Shape::Mesh { filename, scale } => {
                    let file = urdf_dir.join(filename.trim_start_matches("file://"));
                    rec.log_static(
                        format!("{path}/frame"),
                        &rerun::Transform3D::from_translation_rotation_scale(
                            center,
                            quat,
                            [scale.x as f32, scale.y as f32, scale.z as f32],
                        ),
                    )?;
                    rec.log_static(
                        format!("{path}/frame"),
                        &rerun::Asset3D::from_file_path(&file)?,
                    )?;
                }
            }
        }
    }
    Ok(())
}
