//! The energy balance of a run and the divergence monitor built on it.
//!
//! For the truck on the rig, with `H = T + U_g + sum V_e` (kinetic energy, gravity's
//! potential `m g z` of every body, and each force element's stored energy including
//! its preload's part, `V = -P . d + d^T K d / 2 + V_stop`), the work `W` done by the
//! plates and the energy `D` its dampers dissipate,
//!
//! ```text
//!     H(t) - H(0) = W(t) - D(t)
//! ```
//!
//! holds exactly for the continuous model. The residual `R = H - H(0) - W + D` is then
//! the energy the integrator itself created: a few percent of the vibration energy for a
//! stable step (symplectic Euler's energy error is bounded, of order `omega h`), growing
//! without bound when a step, or a stop, is too stiff for the integrator. Gravity and the
//! preloads are in the balance, so a truck that drops into a pothole, or whose tyres leave
//! their plates, does not look like a divergence (the defect pinned by
//! `tests/divergence.rs`).

/// A run diverges when the energy its integrator created exceeds this share of the
/// largest energy that has flowed through the truck so far ...
pub const RESIDUAL_SHARE: f64 = 0.5;
/// ... plus this floor, J (so that a truck at rest, with only round-off, never trips).
pub const RESIDUAL_FLOOR_J: f64 = 20.0;

/// The energy account of a run at one instant, J.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct EnergyAccount {
    /// Kinetic energy of the bodies.
    pub kinetic_j: f64,
    /// Gravity's potential energy relative to the design pose.
    pub gravity_j: f64,
    /// Stored energy of the force elements (with the preloads' part), relative to the
    /// design geometry.
    pub stored_j: f64,
    /// Elastic energy of the elements' deflections from their static state only (without
    /// the preloads' linear part): with the kinetic energy, the vibration energy.
    pub elastic_j: f64,
    /// Work done on the truck by the plates since the start.
    pub input_work_j: f64,
    /// Energy dissipated by the dampers (and released by a tyre leaving its plate).
    pub dissipated_j: f64,
    /// Total mechanical energy at the start, J (zero for a truck started at rest in its
    /// design pose).
    pub initial_j: f64,
}

impl EnergyAccount {
    /// Total mechanical energy relative to the design pose at rest.
    pub fn total_j(&self) -> f64 {
        self.kinetic_j + self.gravity_j + self.stored_j
    }

    /// The energy the integrator created: `H - H(0) - W + D`.
    pub fn residual_j(&self) -> f64 {
        self.total_j() - self.initial_j - self.input_work_j + self.dissipated_j
    }

    /// Vibration energy: kinetic and elastic, about the static state.
    pub fn vibration_j(&self) -> f64 {
        self.kinetic_j + self.elastic_j
    }
}

/// Watches the residual over a run: the largest energy flow so far sets the scale.
#[derive(Debug, Clone, Copy, Default)]
pub struct DivergenceMonitor {
    scale_j: f64,
}

impl DivergenceMonitor {
    /// Takes one account; `Some(message)` when the run diverges.
    pub fn check(&mut self, e: &EnergyAccount) -> Option<String> {
        let flow = e
            .vibration_j()
            .max(e.initial_j.abs())
            .max(e.input_work_j.abs())
            .max(e.dissipated_j.abs());
        self.scale_j = self.scale_j.max(flow);
        let r = e.residual_j();
        if !r.is_finite() {
            return Some("its energy is not finite".into());
        }
        let limit = RESIDUAL_SHARE * self.scale_j + RESIDUAL_FLOOR_J;
        (r > limit).then(|| {
            format!(
                "the integrator created {r:.0} J of energy (more than {limit:.0} J: half the {:.0} J that flowed through the truck, plus {RESIDUAL_FLOOR_J:.0} J); the work from the rig is {:.0} J and the dampers dissipated {:.0} J",
                self.scale_j, e.input_work_j, e.dissipated_j
            )
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_balanced_account_never_trips_and_a_growing_residual_does() {
        let mut m = DivergenceMonitor::default();
        // A truck dropping: gravity's energy turns into kinetic energy, nothing created.
        let fall = EnergyAccount {
            kinetic_j: 4000.0,
            gravity_j: -4000.0,
            ..Default::default()
        };
        assert_eq!(m.check(&fall), None);
        let created = EnergyAccount {
            kinetic_j: 9000.0,
            gravity_j: -4000.0,
            ..Default::default()
        };
        let msg = m.check(&created).expect("5000 J out of nothing");
        assert!(msg.contains("5000 J"), "{msg}");
    }
}
