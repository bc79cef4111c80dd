//! The parts of a multibody model, resolved from a [`super::Mechanism`]: bodies with their
//! mounts by index, elements with their laws, preloads and geometry. Read by the model,
//! its linearisation and the simulation alike (a leaf: it imports none of them).

use nalgebra::{Matrix3, UnitQuaternion, Vector3};

use crate::elements::{Law, LawInput, LawOptions, LawOutput, Motion, Tangent};
use crate::vehicle::{BodyRole, ElementRole};

/// How a body is held.
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum Mount {
    /// Free in space (six DOFs; roll locked when roll-pitch coupling is off).
    Free { locked_roll: bool },
    /// Guided on a parent body: free only along these axes and about these axes through
    /// `joint_point` (vehicle axes at design).
    Guided {
        parent: usize,
        free_translations: Vec<Vector3<f64>>,
        free_rotations: Vec<Vector3<f64>>,
        joint_point: Vector3<f64>,
    },
}

/// A body of the model at the design pose.
#[derive(Debug, Clone)]
pub(crate) struct BodyModel {
    pub name: String,
    pub role: BodyRole,
    pub mass_kg: f64,
    /// Inertia about the CG in vehicle axes, kg m^2.
    pub inertia_world: Matrix3<f64>,
    /// CG, vehicle frame, m.
    pub cg: Vector3<f64>,
    /// Link frame origin, vehicle frame, m.
    pub origin: Vector3<f64>,
    /// Link frame orientation.
    pub rotation: UnitQuaternion<f64>,
    pub mount: Mount,
}

/// A force element of the model.
#[derive(Debug, Clone)]
pub(crate) struct ElementModel {
    pub name: String,
    pub group: String,
    pub role: ElementRole,
    pub parent: usize,
    pub child: usize,
    /// Design points, vehicle frame, m.
    pub parent_point: Vector3<f64>,
    pub child_point: Vector3<f64>,
    pub law: Law,
    /// The law's nonlinearities kept (the model's effects).
    pub options: LawOptions,
    pub motion: Motion,
    /// Force (torque about x, for a torsion law) on the child at the design geometry in
    /// the element's axes (x, y, extension), N: it holds the truck's weight.
    pub preload: Vector3<f64>,
    /// +1 when the child point is above the parent point (extension = +delta_z of the
    /// parent's axes), -1 below.
    pub extension_sign: f64,
    /// With the model's `nonlinear_laws` off, the tangent (at the static preload) that a
    /// law nonlinear in its own right acts as; `None`: the law itself.
    pub as_tangent: Option<Tangent>,
}

impl ElementModel {
    /// The element's axes from the parent's: z flipped when the child is below.
    pub fn to_element(&self, v: Vector3<f64>) -> Vector3<f64> {
        Vector3::new(v.x, v.y, self.extension_sign * v.z)
    }

    /// The parent's axes from the element's.
    pub fn to_parent(&self, v: Vector3<f64>) -> Vector3<f64> {
        self.to_element(v)
    }

    /// The law's force, stored energy and engagement at a state; acting as its tangent
    /// (`as_tangent`), `P - K d - C v` and `V = -P . d + d K d / 2`, as the linearised
    /// truck has it.
    pub fn evaluate(&self, x: &LawInput, state: &mut [f64]) -> LawOutput {
        let Some(t) = &self.as_tangent else {
            return self.law.evaluate(x, &self.preload, &self.options, state);
        };
        let elastic = t.stiffness * x.deflection;
        LawOutput {
            force: self.preload - elastic - t.damping * x.rate,
            stored_energy_j: -self.preload.dot(&x.deflection) + 0.5 * x.deflection.dot(&elastic),
            engaged: true,
        }
    }

    /// The preload in the parent's axes, N.
    pub fn preload_parent_axes(&self) -> Vector3<f64> {
        self.to_parent(self.preload)
    }

    /// The static force along the extension (compression positive), N.
    pub fn static_force_n(&self) -> f64 {
        self.preload.z
    }

    /// Whether the parent is a plate (the rig works through this element).
    pub fn on_plate(&self, bodies: &[BodyModel]) -> bool {
        matches!(bodies[self.parent].role, BodyRole::Plate(_))
    }
}
