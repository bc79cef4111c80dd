//! What a multibody model is built from: rigid bodies, how each is held (free, or guided
//! on another along some axes), and force elements with their laws. A [`Mechanism`] comes
//! from a truck description ([`Mechanism::from_truck`]), or is written directly, as the
//! tests do for one mass on one spring.

use nalgebra::{Matrix3, UnitQuaternion, Vector3};

use super::{MultibodyError, NonlinearEffects};
use crate::elements::Law;
use crate::vehicle::{BodyRole, ElementRole, JointKind, Truck, links};

/// How a body is held on another: free only along and about these axes (vehicle frame at
/// the design pose), the rotations about the body's link origin.
#[derive(Debug, Clone, PartialEq)]
pub struct GuideSpec {
    /// The body it is guided on.
    pub parent: String,
    /// Free translation axes (unit).
    pub free_translations: Vec<Vector3<f64>>,
    /// Free rotation axes (unit).
    pub free_rotations: Vec<Vector3<f64>>,
}

/// A rigid body at its design pose.
#[derive(Debug, Clone, PartialEq)]
pub struct MechanismBody {
    /// Name (a URDF link).
    pub name: String,
    /// What it is: the ground and the plates do not move under forces.
    pub role: BodyRole,
    /// Mass, kg.
    pub mass_kg: f64,
    /// Inertia about the CG in vehicle axes, kg m^2.
    pub inertia_kg_m2: Matrix3<f64>,
    /// CG, vehicle frame, m.
    pub cg_m: Vector3<f64>,
    /// Link frame origin, vehicle frame, m.
    pub origin_m: Vector3<f64>,
    /// Link frame orientation.
    pub rotation: UnitQuaternion<f64>,
    /// How it is held; `None`: free (six degrees of freedom).
    pub guide: Option<GuideSpec>,
    /// Roll locked (a free body of a pitch-plane truck).
    pub locked_roll: bool,
}

impl MechanismBody {
    /// A free body with its link frame at its CG, in vehicle axes.
    pub fn free(
        name: &str,
        role: BodyRole,
        mass_kg: f64,
        inertia_kg_m2: Matrix3<f64>,
        cg_m: Vector3<f64>,
    ) -> Self {
        MechanismBody {
            name: name.into(),
            role,
            mass_kg,
            inertia_kg_m2,
            cg_m,
            origin_m: cg_m,
            rotation: UnitQuaternion::identity(),
            guide: None,
            locked_roll: false,
        }
    }

    /// A body the rig holds (the ground) or moves (a plate), at `origin_m`.
    pub fn fixed(name: &str, role: BodyRole, origin_m: Vector3<f64>) -> Self {
        MechanismBody {
            name: name.into(),
            role,
            mass_kg: 0.0,
            inertia_kg_m2: Matrix3::zeros(),
            cg_m: origin_m,
            origin_m,
            rotation: UnitQuaternion::identity(),
            guide: None,
            locked_roll: false,
        }
    }
}

/// A force element between two bodies, at the design geometry.
#[derive(Debug, Clone, PartialEq)]
pub struct MechanismElement {
    /// Unique name.
    pub name: String,
    /// Group (left and right instances share one).
    pub group: String,
    /// What it is (a tyre's load and contact are reported).
    pub role: ElementRole,
    /// Parent body.
    pub parent: String,
    /// Child body.
    pub child: String,
    /// Attachment on the parent, vehicle frame, m.
    pub parent_point_m: Vector3<f64>,
    /// Attachment on the child, vehicle frame, m.
    pub child_point_m: Vector3<f64>,
    /// Its law.
    pub law: Law,
}

/// Bodies, guides and force elements: the input of a multibody model.
#[derive(Debug, Clone, PartialEq)]
pub struct Mechanism {
    /// The rig's plates under it (their names; a mechanism of a test has a two-axle
    /// truck's, [`Plates::default`]).
    pub plates: crate::vehicle::Plates,
    /// Bodies (and plates, and the ground).
    pub bodies: Vec<MechanismBody>,
    /// Force elements.
    pub elements: Vec<MechanismElement>,
    /// Gravitational acceleration, m/s^2 (along -z).
    pub gravity_m_s2: f64,
}

impl Mechanism {
    /// The mechanism of a truck with some effects on: seats moved to the centreline
    /// without `seat_lateral_offset`, roll locked without `roll_pitch_coupling`.
    pub fn from_truck(truck: &Truck, effects: NonlinearEffects) -> Result<Self, MultibodyError> {
        let build = |problem: String| MultibodyError::Build { problem };
        let mut truck = truck.clone();
        if !effects.seat_lateral_offset {
            // Both seats on the cabin's centreline: no roll reaches them vertically.
            for seat in [links::DRIVER_SEAT, links::CODRIVER_SEAT] {
                if let Some(b) = truck.bodies.iter_mut().find(|b| b.name == seat) {
                    b.cg_m.y = 0.0;
                    b.vehicle_from_link.translation.vector.y = 0.0;
                }
                for e in truck
                    .elements
                    .iter_mut()
                    .filter(|e| e.child == seat || e.parent == seat)
                {
                    e.parent_point_m.y = 0.0;
                    e.child_point_m.y = 0.0;
                }
            }
        }
        let roll_locked = !effects.roll_pitch_coupling;
        let mut bodies = Vec::with_capacity(truck.bodies.len());
        for b in &truck.bodies {
            if let Some(j) = truck
                .joints
                .iter()
                .find(|j| j.child == b.name && j.kind == JointKind::Planar)
            {
                return Err(build(format!(
                    "joint '{}': planar joints are not supported by the multibody model",
                    j.name
                )));
            }
            let guide = if b.role.is_dynamic() {
                truck.guide(&b.name).map(|g| GuideSpec {
                    parent: g.parent,
                    free_translations: g.free_translations,
                    free_rotations: g
                        .free_rotations
                        .into_iter()
                        .filter(|a| !(roll_locked && a.x.abs() > 1.0 - 1e-9))
                        .collect(),
                })
            } else {
                None
            };
            bodies.push(MechanismBody {
                name: b.name.clone(),
                role: b.role,
                mass_kg: b.mass_kg,
                inertia_kg_m2: b.inertia_kg_m2,
                cg_m: b.cg_m.coords,
                origin_m: b.vehicle_from_link.translation.vector,
                rotation: b.vehicle_from_link.rotation,
                locked_roll: roll_locked && guide.is_none(),
                guide,
            });
        }
        let elements = truck
            .elements
            .iter()
            .map(|e| MechanismElement {
                name: e.name.clone(),
                group: e.group.clone(),
                role: e.role,
                parent: e.parent.clone(),
                child: e.child.clone(),
                parent_point_m: e.parent_point_m.coords,
                child_point_m: e.child_point_m.coords,
                law: e.law.clone(),
            })
            .collect();
        Ok(Mechanism {
            plates: truck.plates.clone(),
            bodies,
            elements,
            gravity_m_s2: truck.gravity_m_s2,
        })
    }
}
