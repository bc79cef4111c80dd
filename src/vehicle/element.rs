//! Force elements (spring-dampers, tyres, anti-roll bars) and guides, as written in the
//! truck's TOML file.

use nalgebra::Point3;
use serde::Deserialize;

/// What a force element is in the truck; it decides the force law a model applies.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ElementRole {
    /// Tyre: plate to axle, vertical rate and damping; it can only push (one-sided in
    /// the 3D model), lateral and longitudinal rates hold the truck on the rig.
    Tyre,
    /// Leaf spring with its damper: axle to chassis.
    LeafSpring,
    /// Cabin mount: chassis to cabin, with bushing rates across the mount.
    CabinMount,
    /// Seat suspension: cabin floor to seat.
    SeatSuspension,
    /// Torsion (anti-roll) bar: a roll rate between two bodies; no vertical rate.
    AntiRollBar,
    /// A locator: horizontal rates only (fore-aft and lateral), no vertical rate.
    Locator,
}

impl ElementRole {
    /// The role as written in the file.
    pub fn as_str(self) -> &'static str {
        match self {
            ElementRole::Tyre => "tyre",
            ElementRole::LeafSpring => "leaf_spring",
            ElementRole::CabinMount => "cabin_mount",
            ElementRole::SeatSuspension => "seat_suspension",
            ElementRole::AntiRollBar => "anti_roll_bar",
            ElementRole::Locator => "locator",
        }
    }

    /// The fields (of [`ELEMENT_FIELDS`]) an element of this role uses, and those of them
    /// it must give; any other field is refused, in the truck file and in an override.
    pub fn fields(self) -> (&'static [&'static str], &'static [&'static str]) {
        const TRANSLATIONAL: &[&str] = &[
            "k",
            "c",
            "k_lateral",
            "c_lateral",
            "k_longitudinal",
            "c_longitudinal",
            "travel_m",
            "stop_k",
            "stop_progression_m",
        ];
        match self {
            ElementRole::Tyre => (&TRANSLATIONAL[..6], &["k", "c"]),
            ElementRole::LeafSpring | ElementRole::CabinMount | ElementRole::SeatSuspension => {
                (TRANSLATIONAL, &["k", "c"])
            }
            ElementRole::AntiRollBar => (&["k_roll", "c_roll"], &["k_roll"]),
            ElementRole::Locator => (
                &["k_lateral", "c_lateral", "k_longitudinal", "c_longitudinal"],
                &[],
            ),
        }
    }

    /// Whether the element carries vertical load through a translational spring-damper
    /// (everything but the anti-roll bar and the locators).
    pub fn is_vertical_spring(self) -> bool {
        !matches!(self, ElementRole::AntiRollBar | ElementRole::Locator)
    }
}

/// A force element between two links, at the design geometry.
///
/// The vertical spring-damper acts along the parent's z axis between `parent_point_m`
/// and `child_point_m`. Its deflection is the change of the vertical distance between
/// the upper and the lower point (extension positive); its force is
/// `-(k d + c d')`, positive when it pushes the bodies apart (compression).
#[derive(Debug, Clone, PartialEq)]
pub struct ForceElement {
    /// Unique name, e.g. `cabin_mount_front_left`.
    pub name: String,
    /// Group name shared by the left and right instances, e.g. `cabin_mount_front`.
    pub group: String,
    /// What the element is.
    pub role: ElementRole,
    /// Parent link.
    pub parent: String,
    /// Child link.
    pub child: String,
    /// Attachment on the parent, vehicle frame at the design pose, m.
    pub parent_point_m: Point3<f64>,
    /// Attachment on the child, vehicle frame at the design pose, m.
    pub child_point_m: Point3<f64>,
    /// Vertical rate k, N/m.
    pub stiffness_n_m: f64,
    /// Vertical damping c, N s/m.
    pub damping_n_s_m: f64,
    /// Rate along the vehicle's y axis, N/m (3D model).
    pub lateral_stiffness_n_m: f64,
    /// Damping along y, N s/m (3D model).
    pub lateral_damping_n_s_m: f64,
    /// Rate along the vehicle's x axis, N/m (3D model).
    pub longitudinal_stiffness_n_m: f64,
    /// Damping along x, N s/m (3D model).
    pub longitudinal_damping_n_s_m: f64,
    /// Torsional rate about x, N m/rad (anti-roll bar).
    pub roll_stiffness_n_m_rad: f64,
    /// Torsional damping about x, N m s/rad (anti-roll bar).
    pub roll_damping_n_m_s_rad: f64,
    /// Travel from the design position to the bump stop, each way, m (the rattle space);
    /// `None`: no stop.
    pub travel_m: Option<f64>,
    /// Initial rate of the bump stop, N/m.
    pub stop_stiffness_n_m: f64,
    /// Progression of the stop: its rate grows by its initial rate for every this much
    /// compression of the stop, m (`F = k e (1 + e / progression)`).
    pub stop_progression_m: f64,
    /// The line of the truck file where it is declared, when known.
    pub line: Option<usize>,
}

/// The fields of an element that an override may set, with their meaning and unit.
pub const ELEMENT_FIELDS: [(&str, &str); 11] = [
    ("k", "vertical rate, N/m"),
    ("c", "vertical damping, N s/m"),
    ("k_lateral", "lateral rate, N/m"),
    ("c_lateral", "lateral damping, N s/m"),
    ("k_longitudinal", "longitudinal rate, N/m"),
    ("c_longitudinal", "longitudinal damping, N s/m"),
    ("k_roll", "torsional rate, N m/rad"),
    ("c_roll", "torsional damping, N m s/rad"),
    ("travel_m", "travel to the bump stop each way, m"),
    ("stop_k", "bump-stop rate, N/m"),
    ("stop_progression_m", "bump-stop progression, m"),
];

impl ForceElement {
    /// The value behind an override field name (see [`ELEMENT_FIELDS`]).
    pub fn field_mut(&mut self, field: &str) -> Option<&mut f64> {
        Some(match field {
            "k" => &mut self.stiffness_n_m,
            "c" => &mut self.damping_n_s_m,
            "k_lateral" => &mut self.lateral_stiffness_n_m,
            "c_lateral" => &mut self.lateral_damping_n_s_m,
            "k_longitudinal" => &mut self.longitudinal_stiffness_n_m,
            "c_longitudinal" => &mut self.longitudinal_damping_n_s_m,
            "k_roll" => &mut self.roll_stiffness_n_m_rad,
            "c_roll" => &mut self.roll_damping_n_m_s_rad,
            "travel_m" => self.travel_m.get_or_insert(f64::INFINITY),
            "stop_k" => &mut self.stop_stiffness_n_m,
            "stop_progression_m" => &mut self.stop_progression_m,
            _ => return None,
        })
    }

    /// All rates and dampings with their field names, for validation.
    pub fn coefficients(&self) -> [(&'static str, f64); 11] {
        [
            ("k", self.stiffness_n_m),
            ("c", self.damping_n_s_m),
            ("k_lateral", self.lateral_stiffness_n_m),
            ("c_lateral", self.lateral_damping_n_s_m),
            ("k_longitudinal", self.longitudinal_stiffness_n_m),
            ("c_longitudinal", self.longitudinal_damping_n_s_m),
            ("k_roll", self.roll_stiffness_n_m_rad),
            ("c_roll", self.roll_damping_n_m_s_rad),
            ("travel_m", self.travel_m.unwrap_or(0.0)),
            ("stop_k", self.stop_stiffness_n_m),
            ("stop_progression_m", self.stop_progression_m),
        ]
    }

    /// The upper and the lower attachment point (by design height).
    pub fn upper_lower_points(&self) -> (Point3<f64>, Point3<f64>) {
        if self.child_point_m.z >= self.parent_point_m.z {
            (self.child_point_m, self.parent_point_m)
        } else {
            (self.parent_point_m, self.child_point_m)
        }
    }

    /// The link at the upper and at the lower attachment point.
    pub fn upper_lower_links(&self) -> (&str, &str) {
        if self.child_point_m.z >= self.parent_point_m.z {
            (&self.child, &self.parent)
        } else {
            (&self.parent, &self.child)
        }
    }
}

/// A degree of freedom of one body relative to another.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Dof {
    /// Translation along x (longitudinal).
    X,
    /// Translation along y (lateral).
    Y,
    /// Translation along z (vertical).
    Z,
    /// Rotation about x.
    Roll,
    /// Rotation about y.
    Pitch,
    /// Rotation about z.
    Yaw,
}

/// A guide the URDF cannot express: `link` moves relative to `relative_to` only in the
/// `free` degrees of freedom (axes of `relative_to`).
#[derive(Debug, Clone, PartialEq)]
pub struct Constraint {
    /// The guided link.
    pub link: String,
    /// The link it is guided on.
    pub relative_to: String,
    /// The degrees of freedom left free.
    pub free: Vec<Dof>,
}

/// One `[[element]]` entry of the truck file.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct ElementEntry {
    pub name: String,
    pub group: Option<String>,
    pub role: ElementRole,
    pub parent: String,
    pub child: String,
    pub parent_point: [f64; 3],
    pub child_point: [f64; 3],
    pub k: Option<f64>,
    pub c: Option<f64>,
    pub k_lateral: Option<f64>,
    pub c_lateral: Option<f64>,
    pub k_longitudinal: Option<f64>,
    pub c_longitudinal: Option<f64>,
    pub k_roll: Option<f64>,
    pub c_roll: Option<f64>,
    pub travel_m: Option<f64>,
    pub stop_k: Option<f64>,
    pub stop_progression_m: Option<f64>,
}

/// Progression of a bump stop when the file gives none, m.
const DEFAULT_PROGRESSION_M: f64 = 0.01;

impl ElementEntry {
    /// The fields given, by name.
    fn given(&self) -> [(&'static str, Option<f64>); 11] {
        [
            ("k", self.k),
            ("c", self.c),
            ("k_lateral", self.k_lateral),
            ("c_lateral", self.c_lateral),
            ("k_longitudinal", self.k_longitudinal),
            ("c_longitudinal", self.c_longitudinal),
            ("k_roll", self.k_roll),
            ("c_roll", self.c_roll),
            ("travel_m", self.travel_m),
            ("stop_k", self.stop_k),
            ("stop_progression_m", self.stop_progression_m),
        ]
    }

    /// The force element, after checking that the entry gives every field its role needs
    /// and none it does not use (a deleted `k` line must not read as k = 0).
    pub(crate) fn into_element(self) -> Result<ForceElement, String> {
        let (allowed, required) = self.role.fields();
        for (field, v) in self.given() {
            if v.is_some() && !allowed.contains(&field) {
                return Err(format!(
                    "a {} has no field '{field}'; its fields are: {}",
                    self.role.as_str(),
                    allowed.join(", ")
                ));
            }
        }
        for field in required {
            if self.given().iter().any(|(f, v)| f == field && v.is_none()) {
                return Err(format!(
                    "a {} needs '{field}' ({})",
                    self.role.as_str(),
                    ELEMENT_FIELDS
                        .iter()
                        .find(|(f, _)| f == field)
                        .map_or("", |(_, d)| d)
                ));
            }
        }
        if self.role == ElementRole::Locator
            && self.k_lateral.is_none()
            && self.k_longitudinal.is_none()
        {
            return Err("a locator needs 'k_lateral' or 'k_longitudinal' (N/m)".into());
        }
        if self.stop_k.is_some() != self.travel_m.is_some() {
            return Err(
                "a bump stop needs both 'travel_m' (where it starts) and 'stop_k' (its rate)"
                    .into(),
            );
        }
        let v = |x: Option<f64>| x.unwrap_or(0.0);
        Ok(ForceElement {
            group: self.group.unwrap_or_else(|| self.name.clone()),
            name: self.name,
            role: self.role,
            parent: self.parent,
            child: self.child,
            parent_point_m: Point3::from(self.parent_point),
            child_point_m: Point3::from(self.child_point),
            stiffness_n_m: v(self.k),
            damping_n_s_m: v(self.c),
            lateral_stiffness_n_m: v(self.k_lateral),
            lateral_damping_n_s_m: v(self.c_lateral),
            longitudinal_stiffness_n_m: v(self.k_longitudinal),
            longitudinal_damping_n_s_m: v(self.c_longitudinal),
            roll_stiffness_n_m_rad: v(self.k_roll),
            roll_damping_n_m_s_rad: v(self.c_roll),
            travel_m: self.travel_m,
            stop_stiffness_n_m: v(self.stop_k),
            stop_progression_m: self.stop_progression_m.unwrap_or(DEFAULT_PROGRESSION_M),
            line: None,
        })
    }
}

/// One `[[constraint]]` entry of the truck file.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct ConstraintEntry {
    pub link: String,
    pub relative_to: String,
    pub free: Vec<Dof>,
}

/// The truck file (`models/truck.toml`).
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct TruckFile {
    pub urdf: String,
    pub gravity_m_s2: f64,
    pub presets: Option<String>,
    pub scenarios: Option<String>,
    #[serde(default)]
    pub element: Vec<ElementEntry>,
    #[serde(default)]
    pub constraint: Vec<ConstraintEntry>,
}
