//! Co-simulation: the 3D truck on its rig as an FMI 2.0 / 3.0 co-simulation slave. The
//! library side of the FMU: what it carries ([`CoSimConfig`]), its variables
//! ([`Variables`]), one instance's lifecycle and steps ([`Instance`]), its model
//! description ([`model_description`]) and the export of the archive ([`export`]). The
//! C functions a master calls are in the `fmu/` crate, a shell over [`Instance`].

mod build;
mod config;
pub mod export;
mod instance;
pub mod model_description;
mod recording;
mod running;
pub mod units;
mod variables;

pub use build::{Built, layout, simulation, whole_steps};
pub use config::{CONFIG_FILE, CoSimConfig};
pub use export::{Exported, export_fmu};
pub use instance::{Instance, InstanceState, Phase};
pub use model_description::{FmiVersion, MODEL_IDENTIFIER};
pub use variables::{Causality, Kind, Role, Variable, Variables};

/// Errors of a co-simulation, each with the located message the CLI gives.
#[derive(Debug, thiserror::Error)]
pub enum CoSimError {
    /// The FMU's resources are missing or wrong.
    #[error("the FMU's resources: {problem}")]
    Resources {
        /// What is wrong, and where.
        problem: String,
    },
    /// The truck description is wrong.
    #[error(transparent)]
    Model(#[from] crate::vehicle::ModelError),
    /// The rig is wrong.
    #[error(transparent)]
    Rig(#[from] crate::rig::RigError),
    /// The multibody model failed (a divergence, a rig limit, a bad step).
    #[error(transparent)]
    Multibody(#[from] crate::multibody::MultibodyError),
    /// The master used the FMU wrongly (an unknown reference, a call out of order, a
    /// value that is not finite, a step that is not whole).
    #[error("{0}")]
    Use(String),
    /// The recording could not be written.
    #[error("{0}")]
    Recording(String),
    /// The export could not be written.
    #[error("{0}")]
    Export(String),
}
