//! The C functions of truckride's FMU, FMI 2.0 ([`fmi2`]) and FMI 3.0 ([`fmi3`])
//! co-simulation, in one shared library: each a shell over
//! [`truckride::cosim::Instance`]. Nothing unwinds into the host: every function runs
//! in [`slave::guard`], which turns an error into an FMI status with its message sent
//! to the master's logger, and a panic into `Fatal`.

pub mod fmi2;
pub mod fmi3;
pub mod slave;
