//! The wheels as the road sees them: each plate's tyre, its radius and width, taken from
//! the wheel's visual in the URDF (the cylinder of the tyre's link nearest the tyre's
//! contact point), so that the picture and the tyre envelope are one description.

use super::{BodyRole, Plate, Shape, Truck};

/// The wheel that envelopes the road.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TyreGeometry {
    /// Unloaded radius, m.
    pub radius_m: f64,
    /// Width of the tread (of the twin pair, for twin tyres), m.
    pub width_m: f64,
    /// Length of the contact patch under the static load, m (0 when not known).
    pub contact_length_m: f64,
}

impl Default for TyreGeometry {
    /// The thesis truck's front wheels (0.5 m radius, 0.32 m wide, 0.34 m of contact
    /// under their 29 kN on 900 kN/m).
    fn default() -> Self {
        TyreGeometry {
            radius_m: 0.5,
            width_m: 0.32,
            contact_length_m: 0.0,
        }
        .with_static_load(29_000.0, 900_000.0)
    }
}

impl TyreGeometry {
    /// The same wheel with the contact length of a static load `load_n` (N) on a radial
    /// rate `k_n_m` (N/m): the chord of the circle deflected by `d = load / k`,
    /// `2 sqrt(2 R d - d^2)`.
    pub fn with_static_load(mut self, load_n: f64, k_n_m: f64) -> Self {
        let d = (load_n / k_n_m).clamp(0.0, self.radius_m);
        self.contact_length_m = if d.is_finite() {
            2.0 * (2.0 * self.radius_m * d - d * d).sqrt()
        } else {
            0.0
        };
        self
    }
}

impl Truck {
    /// The tyre standing on a plate: its element's name and the wheel's geometry, from
    /// the cylinder visual (with its axis across the truck) of the tyre's axle link whose
    /// centre is nearest the tyre's upper (axle) point. `None` when no tyre stands on the plate, or its link has no
    /// cylinder visual.
    pub fn tyre_on(&self, plate: Plate) -> Option<(&str, TyreGeometry)> {
        let plate_link = self
            .bodies
            .iter()
            .find(|b| b.role == BodyRole::Plate(plate))?;
        let tyre = self
            .elements
            .iter()
            .find(|e| e.role == super::ElementRole::Tyre && e.parent == plate_link.name)?;
        let axle = self.body(&tyre.child)?;
        let at = tyre.child_point_m;
        let wheel = axle
            .visuals
            .iter()
            .filter_map(|v| match v.shape {
                Shape::Cylinder { radius_m, length_m } => {
                    let pose = axle.vehicle_from_link * v.link_from_visual;
                    // A wheel turns about an axis across the truck.
                    let axis = pose.rotation * nalgebra::Vector3::z();
                    let d = (pose.translation.vector - at.coords).norm();
                    // The tyre's point lies in the wheel (not a beam or another wheel).
                    (axis.y.abs() > 0.9 && d < radius_m).then_some((d, radius_m, length_m))
                }
                _ => None,
            })
            .min_by(|a, b| a.0.total_cmp(&b.0))?;
        Some((
            tyre.name.as_str(),
            TyreGeometry {
                radius_m: wheel.1,
                width_m: wheel.2,
                contact_length_m: 0.0,
            },
        ))
    }
}
