//! The linear 7-DOF half truck of the thesis (Section 2.2.2, eqs. 2-6), derived from the
//! full truck's description as the projection onto its symmetric (no roll) motions.
//!
//! Coordinates `q = [x1, x2, x3, th3, x4, th4, x5]`: front axle, rear axle, chassis
//! bounce and pitch, cabin bounce and pitch, seat; displacements up, pitch positive when
//! it lifts the front (a point `a` ahead of a CG moves `x + a th`). Each element `i` has
//! a deflection `d_i = b_i . q - y` (the road term only for tyres), and
//! `K = sum k_i b_i b_i^T`, `C = sum c_i b_i b_i^T`, `M = diag(m1, m2, m3, I3, m4, I4, m5)`
//! (see `shared/notes/half-truck-model.md`; this reproduces eq. 2 and corrects the
//! printed matrices 5 and 6).
//!
//! The half truck is one side of the symmetric full truck: masses and pitch inertias are
//! halved, each element group (both sides) gives its per-side k and c, and the road input
//! of an axle is the mean of its left and right plates.

mod complex_solve;
mod frf;
mod lumping;
pub mod modal;
mod modes;
mod mount_sweep;
mod response;

use nalgebra::{SMatrix, SVector};

use crate::vehicle::{BodyRole, Plate, Truck};

pub use frf::{FrfOutput, Quantity, RoadInput};
pub use modal::{SEAT_MODE_MAX_DAMPING_RATIO, SEAT_MODE_MIN_ENERGY_FRACTION};
pub use modes::{Mode, Modes};
pub use mount_sweep::{MountSweep, MountSweepResponse};
pub use response::{Discretisation, LinearResponse, RoadSamples};

/// Number of degrees of freedom.
pub const N_DOF: usize = 7;
/// A vector over the seven DOFs.
pub type DofVector = SVector<f64, N_DOF>;
/// A 7x7 matrix over the DOFs.
pub type DofMatrix = SMatrix<f64, N_DOF, N_DOF>;

/// The element groups of the thesis, in the order of k1..k7 and c1..c7.
pub const THESIS_GROUPS: [&str; 7] = crate::kinds::groups::THESIS;

/// Most passes of the static equilibrium with load-dependent rates.
const STATIC_PASSES: usize = 50;

/// A degree of freedom of the half truck.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum HalfTruckDof {
    /// x1, front axle bounce, m.
    FrontAxle = 0,
    /// x2, rear axle bounce, m.
    RearAxle = 1,
    /// x3, chassis bounce, m.
    ChassisBounce = 2,
    /// th3, chassis pitch, rad (positive lifts the front).
    ChassisPitch = 3,
    /// x4, cabin bounce, m.
    CabinBounce = 4,
    /// th4, cabin pitch, rad (positive lifts the front).
    CabinPitch = 5,
    /// x5, seat bounce, m.
    Seat = 6,
}

impl HalfTruckDof {
    /// All DOFs in coordinate order.
    pub const ALL: [HalfTruckDof; N_DOF] = [
        HalfTruckDof::FrontAxle,
        HalfTruckDof::RearAxle,
        HalfTruckDof::ChassisBounce,
        HalfTruckDof::ChassisPitch,
        HalfTruckDof::CabinBounce,
        HalfTruckDof::CabinPitch,
        HalfTruckDof::Seat,
    ];

    /// Index in `q`.
    pub fn index(self) -> usize {
        self as usize
    }

    /// The thesis' symbol.
    pub fn symbol(self) -> &'static str {
        ["x1", "x2", "x3", "th3", "x4", "th4", "x5"][self.index()]
    }

    /// A readable name.
    pub fn name(self) -> &'static str {
        [
            "front_axle",
            "rear_axle",
            "chassis",
            "chassis_pitch",
            "cabin",
            "cabin_pitch",
            "seat",
        ][self.index()]
    }

    /// Whether the coordinate is a rotation (rad) rather than a displacement (m).
    pub fn is_rotation(self) -> bool {
        matches!(self, HalfTruckDof::ChassisPitch | HalfTruckDof::CabinPitch)
    }
}

/// An axle's road input: the mean of its two plates.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Axle {
    /// y1, the front plates.
    Front = 0,
    /// y2, the rear plates.
    Rear = 1,
}

/// The half truck's parameters in the thesis' names (Table 4.2), derived from the truck.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct HalfTruckParameters {
    /// Front axle mass, kg.
    pub m1_kg: f64,
    /// Rear axle mass, kg.
    pub m2_kg: f64,
    /// Chassis mass, kg.
    pub m3_kg: f64,
    /// Cabin mass, kg.
    pub m4_kg: f64,
    /// Seat + driver mass, kg.
    pub m5_kg: f64,
    /// Chassis pitch inertia, kg m^2.
    pub i3_kg_m2: f64,
    /// Cabin pitch inertia, kg m^2.
    pub i4_kg_m2: f64,
    /// k1..k7, N/m (tyre front, tyre rear, suspension front, rear, cabin mount front,
    /// rear, seat).
    pub k_n_m: [f64; 7],
    /// c1..c7, N s/m.
    pub c_n_s_m: [f64; 7],
    /// Front axle ahead of the chassis CG, m.
    pub l1_m: f64,
    /// Front cabin mount ahead of the cabin CG, m.
    pub l2_m: f64,
    /// Rear axle behind the chassis CG, m.
    pub l3_m: f64,
    /// Rear cabin mount behind the cabin CG, m.
    pub l4_m: f64,
}

/// One spring-damper of the half truck (one group of the full truck, per side).
#[derive(Debug, Clone, PartialEq)]
pub struct HalfElement {
    /// Group name (`cabin_mount_front`, ...).
    pub name: String,
    /// Per-side rate, N/m.
    pub stiffness_n_m: f64,
    /// Per-side damping, N s/m.
    pub damping_n_s_m: f64,
    /// Deflection (extension) per unit of each coordinate: `d = b . q - y_axle`.
    pub b: DofVector,
    /// The axle whose road input acts on this element (tyres only).
    pub road: Option<Axle>,
    /// Whether it is a tyre (its force is the road-holding load).
    pub is_tyre: bool,
}

/// Errors in building or using the half truck.
#[derive(Debug, thiserror::Error)]
pub enum LinearError {
    /// A group the thesis model needs is not in the truck.
    #[error("{}: the half truck needs element group '{group}' ({role})", file.display())]
    MissingGroup {
        /// The truck file.
        file: std::path::PathBuf,
        /// The group.
        group: String,
        /// What it is in the thesis.
        role: &'static str,
    },
    /// The instances of a group sit at different longitudinal positions, so one half
    /// truck element cannot represent them.
    #[error("{}: group '{group}': the half truck needs its elements at one longitudinal position, but '{a}' and '{b}' differ", file.display())]
    Asymmetric {
        /// The truck file.
        file: std::path::PathBuf,
        /// The group.
        group: String,
        /// One element.
        a: String,
        /// Another.
        b: String,
    },
    /// An element acts on a body that has no coordinate in the half truck and is not
    /// lumped into one that has.
    #[error("{}: element '{element}' acts on link '{link}', which has no coordinate in the half truck: lump it into the body it moves with ([[lump]] link = \"{link}\", into = ..., why = ...)", file.display())]
    Unplaced {
        /// The truck file.
        file: std::path::PathBuf,
        /// The link.
        link: String,
        /// The element.
        element: String,
    },
    /// The truck cannot stand: the stiffness matrix is singular (or its load-dependent
    /// rates do not settle): where.
    #[error("the half truck has no static equilibrium: {free}")]
    NoEquilibrium {
        /// The coordinate nothing holds and the element groups on it.
        free: String,
    },
    /// A frequency, speed or step is out of range.
    #[error("{0}")]
    BadArgument(String),
}

/// The linear 7-DOF half truck: an immutable model built from a [`Truck`].
#[derive(Debug, Clone)]
pub struct HalfTruck {
    /// Parameters in the thesis' names.
    pub parameters: HalfTruckParameters,
    /// Elements: the seven of the thesis first (k1..k7), then any other vertical
    /// spring-dampers of the truck.
    pub elements: Vec<HalfElement>,
    /// Mass matrix M, kg and kg m^2.
    pub mass: DofMatrix,
    /// Damping matrix C.
    pub damping: DofMatrix,
    /// Stiffness matrix K.
    pub stiffness: DofMatrix,
    /// Road input matrices: generalised force `F = E_k y + E_c y'`, y = [y1, y2].
    pub road_stiffness: SMatrix<f64, N_DOF, 2>,
    /// See `road_stiffness`.
    pub road_damping: SMatrix<f64, N_DOF, 2>,
    /// Each element's static load (compression positive) when the truck stands at its
    /// design geometry under gravity, N.
    pub static_force_n: Vec<f64>,
    /// Wheelbase, m: the rear plates see a road event this far behind the front.
    pub wheelbase_m: f64,
}

/// Where a body's motion enters `q`: its bounce coordinate and its pitch coordinate
/// (with the body's CG x for the lever arm), or a road input.
enum Place {
    Body {
        bounce: usize,
        pitch: Option<usize>,
        cg_x_m: f64,
    },
    Road(Axle),
}

impl HalfTruck {
    /// Derives the half truck from a validated truck.
    pub fn from_truck(truck: &Truck) -> Result<Self, LinearError> {
        let body = |role| truck.body_with_role(role);
        let (front_axle, rear_axle) = (body(BodyRole::FrontAxle), body(BodyRole::RearAxle));
        let (chassis, cabin) = (body(BodyRole::Chassis), body(BodyRole::Cabin));
        let seats = [body(BodyRole::DriverSeat), body(BodyRole::CodriverSeat)];
        // A body with the ones lumped into it (`[[lump]]`): their mass and common CG.
        let cg_x = |b: &crate::vehicle::Body| truck.lumped_mass_and_cg(&b.name).1.x;
        for e in &truck.elements {
            for link in [&e.parent, &e.child] {
                let host = truck.half_truck_body(link);
                if truck.body(host).is_some_and(|b| b.role == BodyRole::Other) {
                    return Err(LinearError::Unplaced {
                        file: truck.truck_file.clone(),
                        link: link.clone(),
                        element: e.name.clone(),
                    });
                }
            }
        }

        let place = |link: &str| -> Place {
            let b = truck.body(truck.half_truck_body(link)).expect("validated");
            let (bounce, pitch) = match b.role {
                BodyRole::FrontAxle => (HalfTruckDof::FrontAxle, None),
                BodyRole::RearAxle => (HalfTruckDof::RearAxle, None),
                BodyRole::Chassis => (
                    HalfTruckDof::ChassisBounce,
                    Some(HalfTruckDof::ChassisPitch),
                ),
                BodyRole::Cabin => (HalfTruckDof::CabinBounce, Some(HalfTruckDof::CabinPitch)),
                BodyRole::DriverSeat | BodyRole::CodriverSeat => (HalfTruckDof::Seat, None),
                BodyRole::Plate(p) => {
                    return Place::Road(if p.is_front() {
                        Axle::Front
                    } else {
                        Axle::Rear
                    });
                }
                BodyRole::Ground | BodyRole::Other => {
                    unreachable!("every element's bodies were placed above")
                }
            };
            Place::Body {
                bounce: bounce.index(),
                pitch: pitch.map(HalfTruckDof::index),
                cg_x_m: cg_x(b),
            }
        };
        // Vertical displacement of a point per unit of each coordinate.
        let point_row = |link: &str, x_m: f64| -> (DofVector, Option<Axle>) {
            let mut row = DofVector::zeros();
            match place(link) {
                Place::Body {
                    bounce,
                    pitch,
                    cg_x_m,
                } => {
                    row[bounce] = 1.0;
                    if let Some(p) = pitch {
                        row[p] = x_m - cg_x_m;
                    }
                    (row, None)
                }
                Place::Road(axle) => (row, Some(axle)),
            }
        };

        // An element inside one lump (an engine mount, the frame's torsion spring, a seat
        // cushion) deflects only when the lump does not move as one: the half truck has no
        // such motion, so it has no such element.
        let mut groups: Vec<&str> = THESIS_GROUPS.to_vec();
        for g in truck.half_truck_groups() {
            if !groups.contains(&g) {
                groups.push(g);
            }
        }
        let roles = crate::kinds::groups::THESIS_ROLES;
        let n_sides = 2.0; // one side of the symmetric truck
        let mut elements = Vec::with_capacity(groups.len());
        for (gi, g) in groups.iter().enumerate() {
            let members: Vec<_> = truck.group(g).collect();
            if members.is_empty() {
                return Err(LinearError::MissingGroup {
                    file: truck.truck_file.clone(),
                    group: g.to_string(),
                    role: roles.get(gi).copied().unwrap_or("extra"),
                });
            }
            let mut first: Option<(DofVector, Option<Axle>, &str)> = None;
            for e in &members {
                let (up_link, low_link) = e.upper_lower_links();
                let (up, low) = e.upper_lower_points();
                let (ru, au) = point_row(up_link, up.x);
                let (rl, al) = point_row(low_link, low.x);
                let b = ru - rl;
                // A plate at the lower end enters as -y (d = b.q - y).
                let road = al.or(au);
                match &first {
                    None => first = Some((b, road, &e.name)),
                    Some((b0, road0, name0)) => {
                        if (b - b0).amax() > 1e-6 || road != *road0 {
                            return Err(LinearError::Asymmetric {
                                file: truck.truck_file.clone(),
                                group: g.to_string(),
                                a: name0.to_string(),
                                b: e.name.clone(),
                            });
                        }
                    }
                }
            }
            let (b, road, _) = first.expect("non-empty group");
            let n = n_sides;
            // Each element's k and c: its law's tangent at the design geometry.
            let (k, c) = members
                .iter()
                .map(|e| e.vertical_rates())
                .fold((0.0, 0.0), |(k, c), (ek, ec)| (k + ek, c + ec));
            elements.push(HalfElement {
                name: g.to_string(),
                stiffness_n_m: k / n,
                damping_n_s_m: c / n,
                b,
                road,
                is_tyre: members
                    .iter()
                    .all(|e| e.role == crate::vehicle::ElementRole::Tyre),
            });
        }

        let half = 0.5;
        // Each body with the ones lumped into it; its pitch inertia with that of the
        // bodies whose pitch rides on it (the axles on the frame, the seats in the cabin).
        let mass = |b: &crate::vehicle::Body| truck.lumped_mass_and_cg(&b.name).0;
        let pitch_inertia = |b: &crate::vehicle::Body| truck.lumped_pitch_inertia_kg_m2(&b.name);
        let m = [
            mass(front_axle) * half,
            mass(rear_axle) * half,
            mass(chassis) * half,
            pitch_inertia(chassis) * half,
            mass(cabin) * half,
            pitch_inertia(cabin) * half,
            (mass(seats[0]) + mass(seats[1])) * half,
        ];
        let mass = DofMatrix::from_diagonal(&DofVector::from(m));
        let assemble = |elements: &[HalfElement]| {
            let mut stiffness = DofMatrix::zeros();
            let mut damping = DofMatrix::zeros();
            let mut road_stiffness = SMatrix::<f64, N_DOF, 2>::zeros();
            let mut road_damping = SMatrix::<f64, N_DOF, 2>::zeros();
            for e in elements {
                let bbt = e.b * e.b.transpose();
                stiffness += bbt * e.stiffness_n_m;
                damping += bbt * e.damping_n_s_m;
                if let Some(axle) = e.road {
                    // d = b.q - y: the element force -(k d + c d') b contributes +k b y.
                    let col = axle as usize;
                    let mut ks = road_stiffness.column_mut(col);
                    ks += e.b * e.stiffness_n_m;
                    let mut cs = road_damping.column_mut(col);
                    cs += e.b * e.damping_n_s_m;
                }
            }
            (stiffness, damping, road_stiffness, road_damping)
        };

        // Static equilibrium under gravity: K q_s = -m g on the bounce coordinates; the
        // preload that holds the design geometry is each element's -k d(q_s).
        let mut weight = DofVector::zeros();
        for d in HalfTruckDof::ALL {
            if !d.is_rotation() {
                weight[d.index()] = -m[d.index()] * truck.gravity_m_s2;
            }
        }
        // A law whose rate depends on its load (an air spring) is linearised at its static
        // load: the equilibrium and the rates are iterated together, each member of a
        // group carrying an equal share of the group's load (left and right). Laws whose
        // rate does not depend on the load settle in one pass.
        // Only laws that can carry a static load take part in it (a damper, a friction, an
        // end stop carry none, whatever their tangent).
        let carries: Vec<bool> = elements
            .iter()
            .map(|e| truck.group(&e.name).any(|m| m.law.carries_load()))
            .collect();
        let mut pass = 0;
        let (stiffness, damping, road_stiffness, road_damping, static_force_n) = loop {
            let carrying: Vec<HalfElement> = elements
                .iter()
                .zip(&carries)
                .filter(|(_, c)| **c)
                .map(|(e, _)| e.clone())
                .collect();
            let (stiffness, ..) = assemble(&carrying);
            let sag = stiffness
                .lu()
                .solve(&weight)
                .filter(|v| v.iter().all(|x| x.is_finite()))
                .ok_or_else(|| LinearError::NoEquilibrium {
                    free: free_coordinate(&stiffness, &carrying),
                })?;
            let static_force_n: Vec<f64> = elements
                .iter()
                .zip(&carries)
                .map(|(e, c)| {
                    if *c {
                        -e.stiffness_n_m * e.b.dot(&sag)
                    } else {
                        0.0
                    }
                })
                .collect();
            let mut change = 0.0f64;
            for (e, force) in elements.iter_mut().zip(&static_force_n) {
                let members: Vec<_> = truck.group(&e.name).collect();
                let load = force * n_sides / members.len() as f64;
                let (k, c) = members
                    .iter()
                    .map(|m| m.law.vertical_tangent(load))
                    .fold((0.0, 0.0), |(k, c), (mk, mc)| (k + mk, c + mc));
                let (k, c) = (k / n_sides, c / n_sides);
                change = change.max((k - e.stiffness_n_m).abs() / k.abs().max(1.0));
                change = change.max((c - e.damping_n_s_m).abs() / c.abs().max(1.0));
                e.stiffness_n_m = k;
                e.damping_n_s_m = c;
            }
            pass += 1;
            if change <= 1e-12 || pass >= STATIC_PASSES {
                let (stiffness, damping, road_stiffness, road_damping) = assemble(&elements);
                if change > 1e-12 {
                    return Err(LinearError::NoEquilibrium {
                        free: format!(
                            "the load-dependent rates did not settle in {STATIC_PASSES} passes (they changed by {:.1e} in the last): is an air spring's or a leaf spring's load beyond its range?",
                            change
                        ),
                    });
                }
                break (
                    stiffness,
                    damping,
                    road_stiffness,
                    road_damping,
                    static_force_n,
                );
            }
        };

        let k = |i: usize| elements[i].stiffness_n_m;
        let c = |i: usize| elements[i].damping_n_s_m;
        let parameters = HalfTruckParameters {
            m1_kg: m[0],
            m2_kg: m[1],
            m3_kg: m[2],
            i3_kg_m2: m[3],
            m4_kg: m[4],
            i4_kg_m2: m[5],
            m5_kg: m[6],
            k_n_m: std::array::from_fn(k),
            c_n_s_m: std::array::from_fn(c),
            l1_m: cg_x(front_axle) - cg_x(chassis),
            l3_m: cg_x(chassis) - cg_x(rear_axle),
            l2_m: mean_x(truck, crate::kinds::groups::CABIN_MOUNT_FRONT) - cg_x(cabin),
            l4_m: cg_x(cabin) - mean_x(truck, crate::kinds::groups::CABIN_MOUNT_REAR),
        };

        Ok(HalfTruck {
            parameters,
            elements,
            mass,
            damping,
            stiffness,
            road_stiffness,
            road_damping,
            static_force_n,
            wheelbase_m: truck.wheelbase_m(),
        })
    }

    /// The same half truck with one element's per-side rate and damping changed (the
    /// matrices updated by the change, `K += (k' - k) b b^T`); the static preloads stay
    /// those of the original.
    pub fn with_element(
        &self,
        name: &str,
        stiffness_n_m: f64,
        damping_n_s_m: f64,
    ) -> Result<Self, LinearError> {
        let i = self.element_index(name).ok_or_else(|| {
            LinearError::BadArgument(format!("the half truck has no element '{name}'"))
        })?;
        let mut m = self.clone();
        let e = &mut m.elements[i];
        let bbt = e.b * e.b.transpose();
        m.stiffness += bbt * (stiffness_n_m - e.stiffness_n_m);
        m.damping += bbt * (damping_n_s_m - e.damping_n_s_m);
        e.stiffness_n_m = stiffness_n_m;
        e.damping_n_s_m = damping_n_s_m;
        if let Some(k) = THESIS_GROUPS.iter().position(|g| *g == name) {
            m.parameters.k_n_m[k] = stiffness_n_m;
            m.parameters.c_n_s_m[k] = damping_n_s_m;
        }
        Ok(m)
    }

    /// Index of an element by group name.
    pub fn element_index(&self, name: &str) -> Option<usize> {
        self.elements.iter().position(|e| e.name == name)
    }

    /// The axle input `[y1, y2]` of four plate values: the mean of each axle's plates.
    pub fn axle_inputs(plates: &[f64; 4]) -> [f64; 2] {
        let at = |p: Plate| plates[p.index()];
        [
            0.5 * (at(Plate::FrontLeft) + at(Plate::FrontRight)),
            0.5 * (at(Plate::RearLeft) + at(Plate::RearRight)),
        ]
    }
}

fn mean_x(truck: &Truck, group: &str) -> f64 {
    let xs: Vec<f64> = truck.group(group).map(|e| e.child_point_m.x).collect();
    xs.iter().sum::<f64>() / xs.len().max(1) as f64
}

/// What a singular stiffness leaves free in the half truck: the coordinate that holds most
/// of its null vector, and the element groups that act on it with their rates.
fn free_coordinate(stiffness: &SMatrix<f64, N_DOF, N_DOF>, elements: &[HalfElement]) -> String {
    let eig = stiffness.symmetric_eigen();
    let smallest = (0..N_DOF)
        .min_by(|a, b| {
            eig.eigenvalues[*a]
                .abs()
                .total_cmp(&eig.eigenvalues[*b].abs())
        })
        .unwrap_or(0);
    let v = eig.eigenvectors.column(smallest);
    let dof = (0..N_DOF)
        .max_by(|a, b| v[*a].abs().total_cmp(&v[*b].abs()))
        .unwrap_or(0);
    let d = HalfTruckDof::ALL[dof];
    let on: Vec<String> = elements
        .iter()
        .filter(|e| e.b[dof] != 0.0)
        .map(|e| format!("{} (k = {} N/m)", e.name, e.stiffness_n_m))
        .collect();
    format!(
        "its stiffness is singular: nothing holds {} ({}); the element groups on it are {}: is a rate zero?",
        d.symbol(),
        d.name(),
        if on.is_empty() {
            "none".to_string()
        } else {
            on.join(", ")
        }
    )
}
