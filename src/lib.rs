//! # truckride
//!
//! Ride comfort of heavy trucks on a virtual shaker rig (one plate per wheel station: four,
//! six or eight posts): the open counterpart
//! of a thesis on the vibration comfort of heavy trucks, with two models of one truck
//! built from one description of it and driven by the same excitation.
//!
//! The flow (see `README.md`):
//!
//! ```text
//! models/truck.toml + truck.urdf + rig.toml     scenes/*.toml
//!          |                                         |
//!   vehicle::Truck (immutable)   rig::Rig   scene::Scene --> excitation::Excitation
//!          |                        |                         (4 plates; roads through
//!          |                        |                          the tyre's envelope)
//!   linear::HalfTruck, multibody::MultibodyModel + Rig ---- simulate ----'
//!          |
//!   series::Series (named time series) --> report (summary, JSON, CSV), recording (rerun)
//! ```
//!
//! Conventions: SI units throughout (m, kg, N/m, N s/m, s, Hz), angles in radians; the
//! vehicle frame has x forward, y left, z up. The half truck's pitch follows the thesis
//! (positive lifts the front), which is a negative rotation about the vehicle's y axis.
#![warn(missing_docs)]

pub mod cancel;
pub mod cleanup;
pub mod comfort;
pub mod console;
pub mod cosim;
pub mod drive;
pub mod dsp;
pub mod elements;
pub mod excitation;
pub mod fingerprint;
pub mod fmi;
pub mod format;
pub mod kinds;
pub mod limits;
pub mod linear;
pub mod multibody;
pub mod output;
pub mod plot;
pub mod recording;
pub mod report;
pub mod rig;
pub mod rpc3;
pub mod run;
pub mod scene;
pub mod series;
pub mod source;
pub mod study;
pub mod table;
pub mod vehicle;
