//! The multibody model: the immutable description of the 3D truck on the rig that the
//! simulation reads, built from a [`Truck`] once (bodies, guides, force laws with their
//! preloads, the nonlinear effects switched on, the stable step).

use nalgebra::{Matrix3, UnitQuaternion, Vector3};

use super::linearised::Linearised;
use super::{MultibodyError, NonlinearEffects};
use crate::vehicle::{BodyRole, ElementRole, JointKind, Truck, links};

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

/// Bump-stop law `F = k e (1 + e / progression)` for `e` past the travel.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct StopLaw {
    pub travel_m: f64,
    pub stiffness_n_m: f64,
    pub progression_m: f64,
}

impl StopLaw {
    /// Force of the stop (positive pushes back towards the design position) at an
    /// extension `d` (m), and its stored energy (J).
    pub fn force_and_energy(&self, d: f64) -> (f64, f64) {
        let e = d.abs() - self.travel_m;
        if e <= 0.0 {
            return (0.0, 0.0);
        }
        let f = self.stiffness_n_m * e * (1.0 + e / self.progression_m);
        let energy = self.stiffness_n_m * (0.5 * e * e + e * e * e / (3.0 * self.progression_m));
        (f * d.signum(), energy)
    }

    /// Tangent rate of the stop at extension `d`, N/m (zero inside the travel).
    pub fn rate_n_m(&self, d: f64) -> f64 {
        let e = d.abs() - self.travel_m;
        if e <= 0.0 {
            0.0
        } else {
            self.stiffness_n_m * (1.0 + 2.0 * e / self.progression_m)
        }
    }
}

/// Torsion law about the parent's x axis.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct TorsionLaw {
    pub stiffness_n_m_rad: f64,
    pub damping_n_m_s_rad: f64,
    /// Torque on the child about x at design, N m.
    pub preload_n_m: f64,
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
    /// Rates along the parent's x, y, z, N/m.
    pub stiffness: [f64; 3],
    /// Dampings along x, y, z, N s/m.
    pub damping: [f64; 3],
    /// Force on the child at the design geometry (parent axes), N.
    pub preload_n: Vector3<f64>,
    /// A tyre: it pushes but cannot pull (when lift-off is on).
    pub one_sided: bool,
    pub stop: Option<StopLaw>,
    /// +1 when the child point is above the parent point (extension = +delta_z).
    pub extension_sign: f64,
    pub torsion: Option<TorsionLaw>,
}

/// The 3D truck on the four-post rig, as the simulation reads it.
#[derive(Debug, Clone)]
pub struct MultibodyModel {
    pub(crate) bodies: Vec<BodyModel>,
    /// Indices of the dynamic bodies, parents before children.
    pub(crate) dynamic: Vec<usize>,
    pub(crate) elements: Vec<ElementModel>,
    pub(crate) gravity_m_s2: f64,
    /// The nonlinear effects switched on.
    pub effects: NonlinearEffects,
    /// The model linearised about the design pose.
    pub linearised: Linearised,
    /// Largest stable time step, s (symplectic Euler needs `dt |lambda| < 2`; this keeps
    /// a factor 2 of margin on the fastest rate of the linearised system).
    pub stable_step_s: f64,
}

fn vec3(p: &nalgebra::Point3<f64>) -> Vector3<f64> {
    p.coords
}

impl MultibodyModel {
    /// Builds the model of a truck with some nonlinear effects on.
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

        let mut bodies: Vec<BodyModel> = Vec::new();
        let mut index = std::collections::HashMap::new();
        for b in &truck.bodies {
            index.insert(b.name.clone(), bodies.len());
            bodies.push(BodyModel {
                name: b.name.clone(),
                role: b.role,
                mass_kg: b.mass_kg,
                inertia_world: b.inertia_kg_m2,
                cg: vec3(&b.cg_m),
                origin: b.vehicle_from_link.translation.vector,
                rotation: b.vehicle_from_link.rotation,
                mount: Mount::Free { locked_roll: false },
            });
        }
        let idx = |name: &str| -> Result<usize, MultibodyError> {
            index
                .get(name)
                .copied()
                .ok_or_else(|| build(format!("link '{name}' is not a body of the model")))
        };
        let roll_locked = !effects.roll_pitch_coupling;
        for bi in 0..bodies.len() {
            let name = bodies[bi].name.clone();
            if !bodies[bi].role.is_dynamic() {
                continue;
            }
            let mount = match truck.guide(&name) {
                None => Mount::Free {
                    locked_roll: roll_locked,
                },
                Some(g) => Mount::Guided {
                    parent: idx(&g.parent)?,
                    free_translations: g.free_translations,
                    free_rotations: g
                        .free_rotations
                        .into_iter()
                        .filter(|a| !(roll_locked && a.x.abs() > 1.0 - 1e-9))
                        .collect(),
                    joint_point: bodies[bi].origin,
                },
            };
            if let Some(j) = truck
                .joints
                .iter()
                .find(|j| j.child == name && j.kind == JointKind::Planar)
            {
                return Err(build(format!(
                    "joint '{}': planar joints are not supported by the multibody model",
                    j.name
                )));
            }
            if let Mount::Guided { parent, .. } = &mount
                && !bodies[*parent].role.is_dynamic()
            {
                return Err(build(format!(
                    "link '{name}' is guided on '{}', which does not move under forces",
                    bodies[*parent].name
                )));
            }
            bodies[bi].mount = mount;
        }
        // Parents before children.
        let mut dynamic: Vec<usize> = Vec::new();
        let candidates: Vec<usize> = (0..bodies.len())
            .filter(|&i| bodies[i].role.is_dynamic())
            .collect();
        while dynamic.len() < candidates.len() {
            let before = dynamic.len();
            for &i in &candidates {
                if dynamic.contains(&i) {
                    continue;
                }
                let ready = match &bodies[i].mount {
                    Mount::Free { .. } => true,
                    Mount::Guided { parent, .. } => dynamic.contains(parent),
                };
                if ready {
                    dynamic.push(i);
                }
            }
            if dynamic.len() == before {
                return Err(build("the guides form a loop".into()));
            }
        }

        let mut elements = Vec::new();
        for e in &truck.elements {
            let parent = idx(&e.parent)?;
            let child = idx(&e.child)?;
            let torsion = (e.role == ElementRole::AntiRollBar).then_some(TorsionLaw {
                stiffness_n_m_rad: e.roll_stiffness_n_m_rad,
                damping_n_m_s_rad: e.roll_damping_n_m_s_rad,
                preload_n_m: 0.0,
            });
            let (stiffness, damping) = if torsion.is_some() {
                ([0.0; 3], [0.0; 3])
            } else {
                (
                    [
                        e.longitudinal_stiffness_n_m,
                        e.lateral_stiffness_n_m,
                        e.stiffness_n_m,
                    ],
                    [
                        e.longitudinal_damping_n_s_m,
                        e.lateral_damping_n_s_m,
                        e.damping_n_s_m,
                    ],
                )
            };
            let stop = match (effects.bump_stops, e.travel_m) {
                (true, Some(t)) if t.is_finite() && e.stop_stiffness_n_m > 0.0 => Some(StopLaw {
                    travel_m: t,
                    stiffness_n_m: e.stop_stiffness_n_m,
                    progression_m: e.stop_progression_m,
                }),
                _ => None,
            };
            elements.push(ElementModel {
                name: e.name.clone(),
                group: e.group.clone(),
                role: e.role,
                parent,
                child,
                parent_point: vec3(&e.parent_point_m),
                child_point: vec3(&e.child_point_m),
                stiffness,
                damping,
                preload_n: Vector3::zeros(),
                one_sided: e.role == ElementRole::Tyre && effects.tyre_lift_off,
                stop,
                extension_sign: if e.child_point_m.z >= e.parent_point_m.z {
                    1.0
                } else {
                    -1.0
                },
                torsion,
            });
        }
        let lin = Linearised::new(&bodies, &dynamic, &elements, truck.gravity_m_s2)
            .ok_or(MultibodyError::NoEquilibrium)?;
        // Preloads: each element's force in the static deflection of the linearised truck,
        // which balances gravity at the design geometry.
        for e in elements.iter_mut() {
            if let Some(t) = e.torsion {
                let rel = lin.static_rotation(&dynamic, e.child)
                    - lin.static_rotation(&dynamic, e.parent);
                e.torsion = Some(TorsionLaw {
                    preload_n_m: -t.stiffness_n_m_rad * rel.x,
                    ..t
                });
                continue;
            }
            let d = lin.static_point(&bodies, &dynamic, e.child, &e.child_point)
                - lin.static_point(&bodies, &dynamic, e.parent, &e.child_point);
            let local = bodies[e.parent].rotation.inverse() * d;
            e.preload_n = Vector3::new(
                -e.stiffness[0] * local.x,
                -e.stiffness[1] * local.y,
                -e.stiffness[2] * local.z,
            );
        }
        Ok(MultibodyModel {
            bodies,
            dynamic,
            elements,
            gravity_m_s2: truck.gravity_m_s2,
            effects,
            stable_step_s: 1.0 / lin.fastest_rate_1_s,
            linearised: lin,
        })
    }

    /// The reduced mass of the two bodies an element connects, kg (a body the rig moves
    /// counts as infinitely heavy).
    pub(crate) fn reduced_mass_kg(&self, e: &ElementModel) -> f64 {
        let inverse = |i: usize| {
            let b = &self.bodies[i];
            if b.role.is_dynamic() {
                1.0 / b.mass_kg
            } else {
                0.0
            }
        };
        1.0 / (inverse(e.parent) + inverse(e.child)).max(1e-300)
    }

    /// The first element whose bump stop, at its initial rate, is unstable with the
    /// explicit integrator at step `dt_s` (`dt omega < 2`, with omega from the element's
    /// rate and stop rate on the reduced mass of its bodies).
    pub(crate) fn stiffest_stop(&self, dt_s: f64) -> Option<MultibodyError> {
        self.elements.iter().find_map(|e| {
            let stop = e.stop.as_ref()?;
            let omega = ((e.stiffness[2] + stop.stiffness_n_m) / self.reduced_mass_kg(e)).sqrt();
            let limit = 2.0 / omega;
            (dt_s >= limit).then(|| MultibodyError::StopTooStiff {
                element: e.name.clone(),
                stop_k_n_m: stop.stiffness_n_m,
                step_s: dt_s,
                limit_s: limit,
            })
        })
    }

    /// Names of the bodies, in model order.
    pub fn body_names(&self) -> Vec<&str> {
        self.bodies.iter().map(|b| b.name.as_str()).collect()
    }

    /// The body that moves most in the fastest mode of the linearised truck.
    pub fn fastest_body(&self) -> &str {
        &self.linearised.fastest_body
    }

    /// Static force of each element at the design geometry (compression positive), N.
    pub fn static_force_n(&self) -> Vec<(String, String, f64)> {
        self.elements
            .iter()
            .filter(|e| e.torsion.is_none())
            .map(|e| {
                (
                    e.name.clone(),
                    e.group.clone(),
                    e.preload_n.z * e.extension_sign,
                )
            })
            .collect()
    }
}
