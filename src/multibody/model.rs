//! The multibody model: the immutable description of the 3D truck on the rig that the
//! simulation reads, built once from a [`Mechanism`] (a truck's, or one written in a
//! test): bodies with their mounts, force elements with their laws and the preloads that
//! hold the design pose in static equilibrium, the nonlinear effects switched on, the
//! linearisation, the stable step and the sensors.

use nalgebra::{DVector, Vector3};

use super::linearised::{Linearised, LinearisedModes, reduced_basis};
use super::mechanism::Mechanism;
use super::parts::{BodyModel, ElementModel, Mount};
use super::sensor_layout;
use super::sensors::Sensor;
use super::{MultibodyError, NonlinearEffects};
use crate::elements::{LawOptions, Motion};
use crate::vehicle::Truck;

/// Iterations of the static solve for laws whose rate depends on their load.
const STATIC_ITERATIONS: usize = 20;

/// The 3D truck on the four-post rig, as the simulation reads it.
#[derive(Debug, Clone)]
pub struct MultibodyModel {
    /// The rig's plates under it.
    pub plates: crate::vehicle::Plates,
    pub(crate) bodies: Vec<BodyModel>,
    /// Indices of the dynamic bodies, parents before children.
    pub(crate) dynamic: Vec<usize>,
    pub(crate) elements: Vec<ElementModel>,
    pub(crate) gravity_m_s2: f64,
    /// The nonlinear effects switched on.
    pub effects: NonlinearEffects,
    /// The model linearised about its static equilibrium.
    pub linearised: Linearised,
    /// Largest stable time step, s (symplectic Euler needs `dt |lambda| < 2`; this keeps
    /// a factor 2 of margin on the fastest rate of the linearised system).
    pub stable_step_s: f64,
    pub(crate) sensors: Vec<Sensor>,
    /// How far a body may move (m) and turn (rad) from its design pose before the run is
    /// stopped as having left the rig: a truck's model sets 2 m and 0.6 rad; a mechanism
    /// of a study has none.
    pub excursion_limits: Option<(f64, f64)>,
}

/// A truck on the rig that moves 2 m or turns 0.6 rad from its design pose has left it.
pub const TRUCK_EXCURSION_LIMITS: (f64, f64) = (2.0, 0.6);

impl MultibodyModel {
    /// A fingerprint of everything the model holds: two models built alike (the same
    /// truck, values and effects, in two co-simulation instances) have the same one.
    pub(crate) fn fingerprint(&self) -> String {
        crate::fingerprint::fnv1a_hex(format!("{self:?}").as_bytes())
    }

    /// Builds the model of a truck with some nonlinear effects on.
    pub fn from_truck(truck: &Truck, effects: NonlinearEffects) -> Result<Self, MultibodyError> {
        let mut model = Self::new(&Mechanism::from_truck(truck, effects)?, effects)?;
        model.excursion_limits = Some(TRUCK_EXCURSION_LIMITS);
        Ok(model)
    }

    /// Builds the model of a mechanism.
    pub fn new(mechanism: &Mechanism, effects: NonlinearEffects) -> Result<Self, MultibodyError> {
        let bodies = body_models(mechanism)?;
        let dynamic = parents_first(&bodies)?;
        let mut elements = element_models(mechanism, &effects)?;
        static_preloads(&bodies, &dynamic, &mut elements, mechanism.gravity_m_s2)?;
        if !effects.nonlinear_laws {
            // Each law nonlinear in its own right acts as its tangent at its static load.
            for e in elements.iter_mut().filter(|e| !e.law.is_linear()) {
                e.as_tangent = Some(e.law.tangent(&e.preload));
            }
        }
        let lin = Linearised::new(
            &bodies,
            &dynamic,
            &elements,
            mechanism.gravity_m_s2,
            &effects,
            mechanism.plates.len(),
        )
        .ok_or_else(|| MultibodyError::NoEquilibrium {
            free: "the linearised truck's equations have no solution".into(),
        })?;
        statically_stable(&lin, &bodies, &dynamic)?;
        let sensors = sensor_layout::sensors(&bodies, &elements, &mechanism.plates);
        Ok(MultibodyModel {
            plates: mechanism.plates.clone(),
            stable_step_s: 1.0 / lin.fastest_rate_1_s,
            linearised: lin,
            bodies,
            dynamic,
            elements,
            gravity_m_s2: mechanism.gravity_m_s2,
            effects,
            sensors,
            excursion_limits: None,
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

    /// Static force of each translational element at the design geometry (compression
    /// positive): name, group, force, N.
    pub fn static_force_n(&self) -> Vec<(String, String, f64)> {
        self.elements
            .iter()
            .filter(|e| e.motion == Motion::Translation)
            .map(|e| (e.name.clone(), e.group.clone(), e.static_force_n()))
            .collect()
    }

    /// The modes of the linearised truck, named, with the seat mode.
    pub fn modes(&self) -> Option<LinearisedModes> {
        self.linearised.modes(&self.bodies)
    }

    /// The seat mode's damped natural frequency of the linearised truck, Hz (the rule the
    /// half truck uses).
    pub fn seat_mode_damped_hz(&self) -> Option<f64> {
        self.modes()?.seat_damped_hz()
    }

    /// The sensors: the channels a run records, each with its definition.
    pub fn sensors(&self) -> &[Sensor] {
        &self.sensors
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
}

/// What a singular stiffness leaves free: the body and motion that hold most of the
/// null vector of `k` (the reduced coordinates through `basis`), and the load-carrying
/// elements that act on that body, for a message that names where to look.
fn free_motion(
    bodies: &[BodyModel],
    dynamic: &[usize],
    carrying: &[ElementModel],
    basis: &nalgebra::DMatrix<f64>,
    k: &nalgebra::DMatrix<f64>,
) -> String {
    const MOTIONS: [&str; 6] = ["x", "y", "z", "roll", "pitch", "yaw"];
    let eig = k.clone().symmetric_eigen();
    let Some(smallest) = (0..eig.eigenvalues.len()).min_by(|a, b| {
        eig.eigenvalues[*a]
            .abs()
            .total_cmp(&eig.eigenvalues[*b].abs())
    }) else {
        return "the truck has no coordinate".into();
    };
    let body_motion = basis * eig.eigenvectors.column(smallest);
    let Some(j) = (0..body_motion.len())
        .max_by(|a, b| body_motion[*a].abs().total_cmp(&body_motion[*b].abs()))
    else {
        return "the truck has no coordinate".into();
    };
    let b = dynamic[j / 6];
    let on: Vec<String> = carrying
        .iter()
        .filter(|e| e.parent == b || e.child == b)
        .map(|e| e.name.clone())
        .collect();
    format!(
        "body '{}' is free in {} (nothing holds it there); the load-carrying elements on it are {}: is a rate zero, or an element missing?",
        bodies[b].name,
        MOTIONS[j % 6],
        if on.is_empty() {
            "none".to_string()
        } else {
            on.join(", ")
        }
    )
}

fn build(problem: String) -> MultibodyError {
    MultibodyError::Build { problem }
}

/// The index of a mechanism's body by its link name.
fn body_index(mechanism: &Mechanism, name: &str) -> Result<usize, MultibodyError> {
    mechanism
        .bodies
        .iter()
        .position(|b| b.name == name)
        .ok_or_else(|| build(format!("link '{name}' is not a body of the model")))
}

/// The bodies with their mounts: free, or guided on another body or the ground.
fn body_models(mechanism: &Mechanism) -> Result<Vec<BodyModel>, MultibodyError> {
    let mut bodies = Vec::with_capacity(mechanism.bodies.len());
    for b in &mechanism.bodies {
        let mount = match &b.guide {
            None => Mount::Free {
                locked_roll: b.locked_roll,
            },
            Some(g) => {
                let parent = body_index(mechanism, &g.parent)?;
                let role = mechanism.bodies[parent].role;
                if !role.is_dynamic() && role != crate::vehicle::BodyRole::Ground {
                    return Err(build(format!(
                        "link '{}' is guided on '{}', which the rig moves: a body may be guided on another body or on the ground",
                        b.name, g.parent
                    )));
                }
                Mount::Guided {
                    parent,
                    free_translations: g.free_translations.clone(),
                    free_rotations: g.free_rotations.clone(),
                    joint_point: b.origin_m,
                }
            }
        };
        bodies.push(BodyModel {
            name: b.name.clone(),
            role: b.role,
            mass_kg: b.mass_kg,
            inertia_world: b.inertia_kg_m2,
            cg: b.cg_m,
            origin: b.origin_m,
            rotation: b.rotation,
            mount,
        });
    }
    Ok(bodies)
}

/// The dynamic bodies in an order where a guided body comes after the body it is guided on.
fn parents_first(bodies: &[BodyModel]) -> Result<Vec<usize>, MultibodyError> {
    let candidates: Vec<usize> = (0..bodies.len())
        .filter(|&i| bodies[i].role.is_dynamic())
        .collect();
    let mut dynamic: Vec<usize> = Vec::new();
    while dynamic.len() < candidates.len() {
        let before = dynamic.len();
        for &i in &candidates {
            if dynamic.contains(&i) {
                continue;
            }
            let ready = match &bodies[i].mount {
                Mount::Free { .. } => true,
                Mount::Guided { parent, .. } => {
                    dynamic.contains(parent) || !bodies[*parent].role.is_dynamic()
                }
            };
            if ready {
                dynamic.push(i);
            }
        }
        if dynamic.len() == before {
            return Err(build("the guides form a loop".into()));
        }
    }
    if dynamic.is_empty() {
        return Err(build(
            "the model has no body that moves under forces".into(),
        ));
    }
    Ok(dynamic)
}

/// The force elements between their bodies, without preloads yet.
fn element_models(
    mechanism: &Mechanism,
    effects: &NonlinearEffects,
) -> Result<Vec<ElementModel>, MultibodyError> {
    let options = LawOptions {
        one_sided: effects.tyre_lift_off,
        stops: effects.bump_stops,
    };
    let mut elements = Vec::with_capacity(mechanism.elements.len());
    for e in &mechanism.elements {
        let parent = body_index(mechanism, &e.parent)?;
        let child = body_index(mechanism, &e.child)?;
        elements.push(ElementModel {
            name: e.name.clone(),
            group: e.group.clone(),
            role: e.role,
            parent,
            child,
            parent_point: e.parent_point_m,
            child_point: e.child_point_m,
            motion: e.law.motion(),
            law: e.law.clone(),
            options,
            preload: Vector3::zeros(),
            extension_sign: if e.child_point_m.z >= e.parent_point_m.z {
                1.0
            } else {
                -1.0
            },
            as_tangent: None,
        });
    }
    Ok(elements)
}

/// Refuses a statically unstable equilibrium (a weight toppling off too soft a support):
/// a real eigenvalue in the right half plane, named by the body that moves most in it.
fn statically_stable(
    lin: &Linearised,
    bodies: &[BodyModel],
    dynamic: &[usize],
) -> Result<(), MultibodyError> {
    let worst = lin
        .eigenvalues
        .iter()
        .copied()
        .max_by(|a, b| a.re.total_cmp(&b.re));
    let Some(l) = worst else { return Ok(()) };
    if l.re <= 1e-6 * lin.fastest_rate_1_s.max(1.0) {
        return Ok(());
    }
    let shape = lin.mode_shape(l);
    let energy = |k: usize| -> f64 {
        (0..6)
            .map(|i| lin.body_mass[(6 * k + i, 6 * k + i)] * shape[6 * k + i].norm_sqr())
            .sum()
    };
    let k = (0..dynamic.len())
        .max_by(|a, b| energy(*a).total_cmp(&energy(*b)))
        .unwrap_or(0);
    Err(MultibodyError::Unstable {
        body: bodies[dynamic[k]].name.clone(),
        rate_1_s: l.re,
    })
}

/// Finds each element's preload: the force it carries in the static deflection of the
/// linearised truck under gravity, which balances gravity at the design geometry. For laws
/// whose tangent depends on their load the solve is repeated until the loads settle.
fn static_preloads(
    bodies: &[BodyModel],
    dynamic: &[usize],
    elements: &mut [ElementModel],
    gravity_m_s2: f64,
) -> Result<(), MultibodyError> {
    let basis = reduced_basis(bodies, dynamic);
    let nfull = 6 * dynamic.len();
    let mut gravity = DVector::<f64>::zeros(nfull);
    for (k, &b) in dynamic.iter().enumerate() {
        gravity[6 * k + 2] = -bodies[b].mass_kg * gravity_m_s2;
    }
    let load = basis.transpose() * &gravity;
    // Without a load (no gravity) nothing is preloaded.
    if load.amax() == 0.0 {
        return Ok(());
    }
    for _ in 0..STATIC_ITERATIONS {
        // Only laws that can carry a static load take part (a damper, a friction, an end
        // stop carry none, whatever their tangent).
        let carrying: Vec<ElementModel> = elements
            .iter()
            .filter(|e| e.law.carries_load())
            .cloned()
            .collect();
        let (_, k, _, _, _, _) = Linearised::material(bodies, dynamic, &carrying, &basis, 0);
        let q = k
            .clone()
            .lu()
            .solve(&load)
            .filter(|q| q.iter().all(|v| v.is_finite()))
            .ok_or_else(|| MultibodyError::NoEquilibrium {
                free: free_motion(bodies, dynamic, &carrying, &basis, &k),
            })?;
        let body = &basis * q;
        let mut change = 0.0f64;
        let mut scale = 0.0f64;
        for e in elements.iter_mut().filter(|e| e.law.carries_load()) {
            let t = e.law.tangent(&e.preload);
            let preload = match e.motion {
                Motion::Torsion => {
                    let g = super::linearised::rotation_rows(dynamic, e.child)
                        - super::linearised::rotation_rows(dynamic, e.parent);
                    let phi = (g * &body)[0];
                    Vector3::new(-t.stiffness[(0, 0)] * phi, 0.0, 0.0)
                }
                Motion::Translation => {
                    let world =
                        super::linearised::point_rows(bodies, dynamic, e.child, &e.child_point)
                            - super::linearised::point_rows(
                                bodies,
                                dynamic,
                                e.parent,
                                &e.child_point,
                            );
                    let d = world * &body;
                    let local =
                        bodies[e.parent].rotation.inverse() * Vector3::new(d[0], d[1], d[2]);
                    -t.stiffness * e.to_element(local)
                }
            };
            change = change.max((preload - e.preload).amax());
            scale = scale.max(preload.amax());
            e.preload = preload;
        }
        if change <= 1e-9 * scale.max(1.0) {
            return Ok(());
        }
    }
    Ok(())
}
