//! Rigid bodies of the truck as the URDF describes them, in the vehicle frame.

use nalgebra::{Isometry3, Matrix3, Point3, Vector3};

/// What a link is in the truck. The models find their bodies by role; the roles come
/// from the link names of the URDF (see [`super::links`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum BodyRole {
    /// The rig's ground (the URDF root `world`): fixed, no mass.
    Ground,
    /// A shaker plate, moved by the rig (kinematic).
    Plate(super::Plate),
    /// The chassis (frame, engine, gearbox).
    Chassis,
    /// The cabin, on its four mounts.
    Cabin,
    /// An axle (0: the front axle; the rear axle of a two-axle truck is 1).
    Axle(usize),
    /// The driver's seat (with the driver).
    DriverSeat,
    /// The co-driver's seat (with its occupant).
    CodriverSeat,
    /// Any other body that moves under forces (in a model built for a test or a study).
    Other,
}

impl BodyRole {
    /// Whether the body moves under forces (true) or is imposed or fixed (false).
    pub fn is_dynamic(self) -> bool {
        !matches!(self, BodyRole::Ground | BodyRole::Plate(_))
    }
}

/// A simple visual shape of a link, for the 3D view.
#[derive(Debug, Clone, PartialEq)]
pub enum Shape {
    /// A box with full edge lengths along the visual's x, y, z, m.
    Box {
        /// Edge lengths, m.
        size_m: Vector3<f64>,
    },
    /// A cylinder along the visual's z axis.
    Cylinder {
        /// Radius, m.
        radius_m: f64,
        /// Length, m.
        length_m: f64,
    },
    /// A capsule along the visual's z axis.
    Capsule {
        /// Radius, m.
        radius_m: f64,
        /// Length of the cylindrical part, m.
        length_m: f64,
    },
    /// A sphere.
    Sphere {
        /// Radius, m.
        radius_m: f64,
    },
    /// A mesh file (as the URDF names it) with a scale per axis.
    Mesh {
        /// The file name as written in the URDF.
        filename: String,
        /// Scale factors.
        scale: Vector3<f64>,
    },
}

/// One visual of a link: a shape, where it sits on the link, and its colour.
#[derive(Debug, Clone, PartialEq)]
pub struct Visual {
    /// The visual's name in the URDF, or the link's name and an index.
    pub name: String,
    /// The shape.
    pub shape: Shape,
    /// Pose of the shape in the link frame.
    pub link_from_visual: Isometry3<f64>,
    /// Colour, linear RGBA in 0..1.
    pub rgba: [f32; 4],
}

/// A rigid body of the truck (or a plate of the rig) at the design geometry.
#[derive(Debug, Clone, PartialEq)]
pub struct Body {
    /// The URDF link name.
    pub name: String,
    /// What the body is.
    pub role: BodyRole,
    /// Mass, kg.
    pub mass_kg: f64,
    /// Inertia tensor about the centre of gravity, in vehicle-frame axes at the design
    /// pose, kg m^2.
    pub inertia_kg_m2: Matrix3<f64>,
    /// Centre of gravity in the vehicle frame at the design pose, m.
    pub cg_m: Point3<f64>,
    /// Pose of the link frame in the vehicle frame at the design pose.
    pub vehicle_from_link: Isometry3<f64>,
    /// Visual geometry.
    pub visuals: Vec<Visual>,
    /// Line of the `<link>` in the URDF, for messages.
    pub urdf_line: Option<usize>,
}

/// How a URDF joint lets a body move relative to its parent.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum JointKind {
    /// Six free DOFs (the URDF `floating`).
    Floating,
    /// One translation along `axis` (the URDF `prismatic`).
    Prismatic,
    /// One rotation about `axis` (`revolute` or `continuous`).
    Revolute,
    /// Rigidly attached.
    Fixed,
    /// Motion in the plane normal to `axis` (URDF `planar`).
    Planar,
}

/// A URDF joint: the kinematic tree and the guides the URDF can express.
#[derive(Debug, Clone, PartialEq)]
pub struct Joint {
    /// Joint name.
    pub name: String,
    /// Joint type.
    pub kind: JointKind,
    /// Parent link.
    pub parent: String,
    /// Child link.
    pub child: String,
    /// Axis in the vehicle frame (unit), for prismatic, revolute and planar joints.
    pub axis: Vector3<f64>,
    /// Travel limits, m or rad (lower, upper), when the URDF gives them.
    pub limits: Option<(f64, f64)>,
    /// The URDF limit's `effort`: the largest force (N) or torque (N m), when given.
    pub effort_limit: Option<f64>,
    /// The URDF limit's `velocity`: the largest speed, m/s or rad/s, when given.
    pub velocity_limit: Option<f64>,
}
