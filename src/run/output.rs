//! What a run gives: each model's series and what its 3D run did, the plate motions,
//! the warnings, and the summary made from them.

use std::collections::BTreeMap;

use crate::multibody::LiftOff;
use crate::report::RunSummary;
use crate::rig::Rig;
use crate::scene::{ModelKind, Scene};
use crate::series::Series;
use crate::vehicle::Truck;

/// One model's result.
#[derive(Debug, Clone)]
pub struct ModelRun {
    /// Which model.
    pub kind: ModelKind,
    /// Its series at the output rate.
    pub series: Series,
    /// Per tyre, whether and when it left its plate (multibody only).
    pub lift_off: Option<BTreeMap<String, LiftOff>>,
    /// Body poses at the animation rate (multibody only).
    pub frames: Vec<crate::multibody::Frame>,
    /// What the rig did (multibody only).
    pub rig: Option<crate::multibody::RigRun>,
    /// Whether the plate motion that drove it was the rig's achieved one (the half truck
    /// and the linearised truck behind a servo rig), not the command.
    pub driven_by_achieved: bool,
}

/// The result of running a scene.
#[derive(Debug, Clone)]
pub struct RunOutput {
    /// The scene as run (with command-line choices applied).
    pub scene: Scene,
    /// The truck as built.
    pub truck: Truck,
    /// Plate motions at the output rate.
    pub plates: crate::excitation::PlateSamples,
    /// Each model's result.
    pub models: Vec<ModelRun>,
    /// Input that is legal but implausible: the truck's, the scene's, the run's.
    pub warnings: Vec<String>,
    /// The rig the multibody model ran on.
    pub rig: Rig,
    /// The limits the command exceeds (checked before the run).
    pub command_limits: Vec<crate::rig::LimitExceeded>,
    /// How the road sources' plate inputs were made (`point`, `disc`, ...).
    pub tyre_envelope: &'static str,
    pub(crate) summary: RunSummary,
}

impl RunOutput {
    /// The summary of every model (made, with its channels checked, when the run ended).
    pub fn summary(&self) -> RunSummary {
        self.summary.clone()
    }
}
