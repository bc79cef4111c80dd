//! Kinds and names shared by every part of truckride, in one leaf module that imports
//! nothing of the project (so that no two modules need each other for them): the models
//! a scene can run, the element groups of the thesis' half truck, and default rates.

use serde::{Deserialize, Serialize};

/// The models a scene can run.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Deserialize, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum ModelKind {
    /// The linear 7-DOF half truck.
    Linear,
    /// The 3D multibody truck, linearised about its static equilibrium (every term the
    /// simulation has there, preload geometry included), run exactly in time.
    Linearised,
    /// The 3D multibody truck.
    Multibody,
}

impl ModelKind {
    /// Every model, in the order they are run and reported.
    pub const ALL: [ModelKind; 3] = [
        ModelKind::Linear,
        ModelKind::Linearised,
        ModelKind::Multibody,
    ];

    /// Name as used in files, options and JSON keys.
    pub fn as_str(self) -> &'static str {
        match self {
            ModelKind::Linear => "linear",
            ModelKind::Linearised => "linearised",
            ModelKind::Multibody => "multibody",
        }
    }

    /// The model of a name.
    pub fn parse(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|m| m.as_str() == name)
    }
}

/// The element groups of the thesis' half truck (Table 4.2's k1..k7, c1..c7), by their
/// names in the truck file.
pub mod groups {
    /// k1, c1: the front tyres.
    pub const TYRE_FRONT: &str = "tyre_front";
    /// k2, c2: the rear tyres.
    pub const TYRE_REAR: &str = "tyre_rear";
    /// k3, c3: the front suspension.
    pub const SUSPENSION_FRONT: &str = "suspension_front";
    /// k4, c4: the rear suspension.
    pub const SUSPENSION_REAR: &str = "suspension_rear";
    /// k5, c5: the front cabin mounts.
    pub const CABIN_MOUNT_FRONT: &str = "cabin_mount_front";
    /// k6, c6: the rear cabin mounts.
    pub const CABIN_MOUNT_REAR: &str = "cabin_mount_rear";
    /// k7, c7: the seat suspension.
    pub const SEAT: &str = "seat";

    /// The seven, in the order of k1..k7.
    pub const THESIS: [&str; 7] = [
        TYRE_FRONT,
        TYRE_REAR,
        SUSPENSION_FRONT,
        SUSPENSION_REAR,
        CABIN_MOUNT_FRONT,
        CABIN_MOUNT_REAR,
        SEAT,
    ];

    /// What each of [`THESIS`] is in the thesis.
    pub const THESIS_ROLES: [&str; 7] = [
        "k1, c1: front tyre",
        "k2, c2: rear tyre",
        "k3, c3: front suspension",
        "k4, c4: rear suspension",
        "k5, c5: front cabin mount",
        "k6, c6: rear cabin mount",
        "k7, c7: seat",
    ];
}

/// Default rate of the body poses in a recording, Hz.
pub const DEFAULT_ANIMATION_RATE_HZ: f64 = 100.0;

/// What a force element is in the truck: it decides which laws fit it, which parameters
/// it must give, and which links it may connect.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Deserialize, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum ElementRole {
    /// Tyre: plate to axle; it can only push (one-sided in the 3D model), lateral and
    /// longitudinal rates hold the truck on the rig.
    Tyre,
    /// Leaf spring with its damper: axle to chassis.
    LeafSpring,
    /// Cabin mount: chassis to cabin, with bushing rates across the mount.
    CabinMount,
    /// Seat suspension: cabin floor to seat.
    SeatSuspension,
    /// Torsion (anti-roll) bar: a roll rate between two bodies; no vertical rate.
    AntiRollBar,
    /// A locator: horizontal rates only (fore-aft and lateral), no vertical rate (a
    /// Panhard rod, a rig's restraint).
    Locator,
    /// A damper beside a spring (an axle's or a seat's): no static load.
    Damper,
    /// An engine (and gearbox) mount: frame to powertrain, a rubber mount with rates
    /// along all three axes.
    EngineMount,
    /// The frame's torsion between two frame bodies: a roll rate about the frame's axis.
    FrameTorsion,
    /// End stops of a travel (bump stop and rebound strap): no load until engaged.
    EndStop,
    /// A seat cushion: seat frame to seat pan, with the occupant on it.
    SeatCushion,
}

impl ElementRole {
    /// Every role.
    pub const ALL: [ElementRole; 11] = [
        ElementRole::Tyre,
        ElementRole::LeafSpring,
        ElementRole::CabinMount,
        ElementRole::SeatSuspension,
        ElementRole::AntiRollBar,
        ElementRole::Locator,
        ElementRole::Damper,
        ElementRole::EngineMount,
        ElementRole::FrameTorsion,
        ElementRole::EndStop,
        ElementRole::SeatCushion,
    ];

    /// The role as written in the file.
    pub fn as_str(self) -> &'static str {
        match self {
            ElementRole::Tyre => "tyre",
            ElementRole::LeafSpring => "leaf_spring",
            ElementRole::CabinMount => "cabin_mount",
            ElementRole::SeatSuspension => "seat_suspension",
            ElementRole::AntiRollBar => "anti_roll_bar",
            ElementRole::Locator => "locator",
            ElementRole::Damper => "damper",
            ElementRole::EngineMount => "engine_mount",
            ElementRole::FrameTorsion => "frame_torsion",
            ElementRole::EndStop => "end_stop",
            ElementRole::SeatCushion => "seat_cushion",
        }
    }

    /// The role of a name as written in the file.
    pub fn parse(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|r| r.as_str() == name)
    }

    /// Whether the element carries vertical load through a translational spring-damper
    /// (everything but the anti-roll bar and the locators).
    pub fn is_vertical_spring(self) -> bool {
        !matches!(
            self,
            ElementRole::AntiRollBar | ElementRole::Locator | ElementRole::FrameTorsion
        )
    }
}
