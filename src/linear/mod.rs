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
mod derive;
mod expm;
mod frf;
mod lumping;
pub mod modal;
mod modes;
mod mount_sweep;
mod response;
mod streamed;

use nalgebra::{DMatrix, DVector};

use crate::vehicle::{PerPlate, Plate, Side};

pub use frf::{FrfOutput, Quantity, RoadInput};
pub use modal::{SEAT_MODE_MAX_DAMPING_RATIO, SEAT_MODE_MIN_ENERGY_FRACTION};
pub use modes::{Mode, Modes};
pub use mount_sweep::{MountSweep, MountSweepResponse};
pub use response::{Discretisation, LinearResponse, RoadSamples};
pub use streamed::{
    LANES, MAX_ELEMENTS, MODAL_TOLERANCE, StudyResponse, StudyRoad, hold_gains, study_responses,
};

/// The thesis' half truck's number of degrees of freedom (two axles).
pub const THESIS_DOF: usize = 7;
/// The coordinates that are not an axle's: chassis bounce and pitch, cabin bounce and
/// pitch, seat.
pub const BODY_DOF: usize = 5;
/// A vector over the coordinates.
pub type DofVector = DVector<f64>;
/// A matrix over the coordinates.
pub type DofMatrix = DMatrix<f64>;

/// The element groups of the thesis, in the order of k1..k7 and c1..c7.
pub const THESIS_GROUPS: [&str; 7] = crate::kinds::groups::THESIS;

/// Most passes of the static equilibrium with load-dependent rates.
const STATIC_PASSES: usize = 50;

/// A degree of freedom of the half truck: a heave per axle (from the front), then the
/// chassis' and the cabin's heave and pitch and the seat's heave.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum HalfTruckDof {
    /// An axle's bounce (0: the front axle), m.
    Axle(usize),
    /// Chassis bounce, m.
    ChassisBounce,
    /// Chassis pitch, rad (positive lifts the front).
    ChassisPitch,
    /// Cabin bounce, m.
    CabinBounce,
    /// Cabin pitch, rad (positive lifts the front).
    CabinPitch,
    /// Seat bounce, m.
    Seat,
}

impl HalfTruckDof {
    /// The coordinates that are not an axle's, in their order after the axles.
    pub const BODIES: [HalfTruckDof; BODY_DOF] = [
        HalfTruckDof::ChassisBounce,
        HalfTruckDof::ChassisPitch,
        HalfTruckDof::CabinBounce,
        HalfTruckDof::CabinPitch,
        HalfTruckDof::Seat,
    ];

    /// Every coordinate of a half truck of `axles` axles, in the order of `q`.
    pub fn all(axles: usize) -> Vec<HalfTruckDof> {
        (0..axles)
            .map(HalfTruckDof::Axle)
            .chain(Self::BODIES)
            .collect()
    }

    /// Its index in `q` of a half truck of `axles` axles: the axles first (the thesis'
    /// `x1, x2`), then `x3, th3, x4, th4, x5`.
    pub fn index(self, axles: usize) -> usize {
        match self {
            HalfTruckDof::Axle(i) => i,
            other => axles + Self::BODIES.iter().position(|d| *d == other).unwrap_or(0),
        }
    }

    /// The thesis' symbol: `x1 .. xN` for the axles, then `x(N+1)`, `th(N+1)` (chassis),
    /// `x(N+2)`, `th(N+2)` (cabin), `x(N+3)` (seat): for two axles `x1, x2, x3, th3, x4, th4,
    /// x5`.
    pub fn symbol(self, axles: usize) -> String {
        match self {
            HalfTruckDof::Axle(i) => format!("x{}", i + 1),
            HalfTruckDof::ChassisBounce => format!("x{}", axles + 1),
            HalfTruckDof::ChassisPitch => format!("th{}", axles + 1),
            HalfTruckDof::CabinBounce => format!("x{}", axles + 2),
            HalfTruckDof::CabinPitch => format!("th{}", axles + 2),
            HalfTruckDof::Seat => format!("x{}", axles + 3),
        }
    }

    /// Whether the coordinate is a rotation (rad) rather than a displacement (m).
    pub fn is_rotation(self) -> bool {
        matches!(self, HalfTruckDof::ChassisPitch | HalfTruckDof::CabinPitch)
    }
}

/// An axle of the half truck: the name the description gives it (`front`, `rear`,
/// `drive_1`, ...), its link, and how far behind the front axle it rides, m (a road event
/// reaches it that much later).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct HalfAxle {
    /// Its name.
    pub name: String,
    /// Its link.
    pub link: String,
    /// Distance behind the front axle, m (0 for the front axle).
    pub behind_front_m: f64,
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
    /// The axle (its index from the front) whose road input acts on this element (tyres
    /// only).
    pub road: Option<usize>,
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
        role: String,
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

/// The linear half truck: the thesis' 7-DOF model for a two-axle truck, `5 + N` DOF for
/// N axles; an immutable model built from a [`Truck`].
#[derive(Debug, Clone)]
pub struct HalfTruck {
    /// Its axles, front first.
    pub axles: Vec<HalfAxle>,
    /// Parameters in the thesis' names (Table 4.2), for a truck of the thesis' layout: two
    /// axles, `front` and `rear`, and so its seven groups; `None` for any other.
    pub parameters: Option<HalfTruckParameters>,
    /// Elements: the seven of the thesis first (k1..k7), then any other vertical
    /// spring-dampers of the truck.
    pub elements: Vec<HalfElement>,
    /// Mass matrix M, kg and kg m^2.
    pub mass: DofMatrix,
    /// Damping matrix C.
    pub damping: DofMatrix,
    /// Stiffness matrix K.
    pub stiffness: DofMatrix,
    /// Road input matrices: generalised force `F = E_k y + E_c y'`, `y` one input per
    /// axle (`[y1, y2]` for two axles).
    pub road_stiffness: DMatrix<f64>,
    /// See `road_stiffness`.
    pub road_damping: DMatrix<f64>,
    /// Each element's static load (compression positive) when the truck stands at its
    /// design geometry under gravity, N.
    pub static_force_n: Vec<f64>,
    /// Wheelbase, m: the last axle's distance behind the front axle.
    pub wheelbase_m: f64,
}

impl HalfTruck {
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
        let bbt = &e.b * e.b.transpose();
        m.stiffness += &bbt * (stiffness_n_m - e.stiffness_n_m);
        m.damping += &bbt * (damping_n_s_m - e.damping_n_s_m);
        e.stiffness_n_m = stiffness_n_m;
        e.damping_n_s_m = damping_n_s_m;
        if let (Some(p), Some(k)) = (
            m.parameters.as_mut(),
            THESIS_GROUPS.iter().position(|g| *g == name),
        ) {
            p.k_n_m[k] = stiffness_n_m;
            p.c_n_s_m[k] = damping_n_s_m;
        }
        Ok(m)
    }

    /// Index of an element by group name.
    pub fn element_index(&self, name: &str) -> Option<usize> {
        self.elements.iter().position(|e| e.name == name)
    }

    /// An element by group name.
    pub fn element(&self, name: &str) -> Option<&HalfElement> {
        self.elements.iter().find(|e| e.name == name)
    }

    /// How many of its elements are the groups every half truck has (each axle's tyres and
    /// suspension, the cabin's two mounts, the seat: `2 N + 3`, the thesis' seven for two
    /// axles); the elements after them are the truck's others.
    pub fn required_groups(&self) -> usize {
        2 * self.n_axles() + 3
    }

    /// Number of coordinates.
    pub fn n_dof(&self) -> usize {
        self.mass.nrows()
    }

    /// Number of axles (road inputs).
    pub fn n_axles(&self) -> usize {
        self.axles.len()
    }

    /// The index of a coordinate in `q`.
    pub fn index(&self, dof: HalfTruckDof) -> usize {
        dof.index(self.n_axles())
    }

    /// Every coordinate, in the order of `q`.
    pub fn dofs(&self) -> Vec<HalfTruckDof> {
        HalfTruckDof::all(self.n_axles())
    }

    /// A coordinate's name (`front_axle`, `chassis`, `chassis_pitch`, `cabin`,
    /// `cabin_pitch`, `seat`: the names the 3D truck's channels use).
    pub fn dof_name(&self, dof: HalfTruckDof) -> String {
        match dof {
            HalfTruckDof::Axle(i) => format!("{}_axle", self.axles[i].name),
            HalfTruckDof::ChassisBounce => "chassis".into(),
            HalfTruckDof::ChassisPitch => "chassis_pitch".into(),
            HalfTruckDof::CabinBounce => "cabin".into(),
            HalfTruckDof::CabinPitch => "cabin_pitch".into(),
            HalfTruckDof::Seat => "seat".into(),
        }
    }

    /// The coordinate of a name (see [`HalfTruck::dof_name`]).
    pub fn dof_of(&self, name: &str) -> Option<HalfTruckDof> {
        self.dofs().into_iter().find(|d| self.dof_name(*d) == name)
    }

    /// The thesis' symbol of a coordinate.
    pub fn dof_symbol(&self, dof: HalfTruckDof) -> String {
        dof.symbol(self.n_axles())
    }

    /// The axle inputs of plate values (in the rig's order) of a truck of `n_axles`: the
    /// mean of each axle's two plates.
    pub fn axle_inputs(plates: &PerPlate<f64>, n_axles: usize) -> Vec<f64> {
        (0..n_axles)
            .map(|a| {
                0.5 * (plates[Plate::of(a, Side::Left).index()]
                    + plates[Plate::of(a, Side::Right).index()])
            })
            .collect()
    }
}
