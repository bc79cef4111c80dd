//! End stops of a suspension's travel: a rubber bump stop in compression and a rebound
//! strap (or rebound buffer) in extension, each engaging only past its own clearance,
//! the limits that axles, cabs and seats have beside their springs (Gillespie,
//! *Fundamentals of Vehicle Dynamics*, 1992, ch. 6: progressive jounce bumpers). It holds
//! no static load. With `d` the extension, `e_b = -d - travel_bump_m` the bump stop's
//! compression and `e_r = d - travel_rebound_m` the strap's stretch (each zero until it
//! engages):
//!
//! ```text
//!     F_z = P + k_b e_b (1 + e_b / progression) - k_r e_r
//!     V   = -P . d + k_b (e_b^2 / 2 + e_b^3 / (3 progression)) + k_r e_r^2 / 2
//! ```
//!
//! Its tangent at the design geometry is zero (both ends are clear).

use nalgebra::{Matrix3, Vector3};

use super::{
    Declared, ForceLaw, LawError, LawInput, LawOptions, LawOutput, Parameter, ProgressiveStop,
    RoleUse, Tangent,
};
use crate::kinds::ElementRole;

/// A bump stop and a rebound strap (see the module documentation).
#[derive(Debug, Clone, PartialEq)]
pub struct EndStop {
    /// Clearance to the bump stop, m.
    pub travel_bump_m: f64,
    /// Clearance to the rebound strap, m.
    pub travel_rebound_m: f64,
    /// Bump stop's initial rate, N/m.
    pub stop_k_n_m: f64,
    /// Bump stop's progression, m.
    pub stop_progression_m: f64,
    /// Rebound strap's rate, N/m.
    pub strap_k_n_m: f64,
}

impl EndStop {
    fn bump(&self) -> ProgressiveStop {
        ProgressiveStop {
            travel_m: self.travel_bump_m,
            stiffness_n_m: self.stop_k_n_m,
            progression_m: self.stop_progression_m,
        }
    }

    /// The force along the extension at extension `d`, preload aside, N (positive pushes
    /// the points apart).
    pub fn force_n(&self, d: f64) -> f64 {
        let bump = if d < 0.0 { self.bump().force_n(d) } else { 0.0 };
        let stretch = (d - self.travel_rebound_m).max(0.0);
        bump - self.strap_k_n_m * stretch
    }

    /// Stored energy at extension `d`, preload aside, J.
    pub fn energy_j(&self, d: f64) -> f64 {
        let bump = if d < 0.0 {
            self.bump().energy_j(d)
        } else {
            0.0
        };
        let stretch = (d - self.travel_rebound_m).max(0.0);
        bump + 0.5 * self.strap_k_n_m * stretch * stretch
    }
}

impl Declared for EndStop {
    const NAME: &'static str = "end_stop";
    const SUMMARY: &'static str = "a progressive bump stop past the bump clearance and a rebound strap past the rebound one; no force between; no static load; zero tangent";
    const PARAMETERS: &'static [Parameter<Self>] = crate::law_parameters![EndStop;
        "travel_bump_m" [travel_bump_m] "travel in compression before the bump stop" "m" = None,
        "travel_rebound_m" [travel_rebound_m] "travel in extension before the rebound strap" "m" = None,
        "stop_k" [stop_k_n_m] "bump stop's initial rate" "N/m" = None,
        "stop_progression_m" [stop_progression_m] "compression over which the bump stop's rate doubles" "m" = Some(0.01),
        "strap_k" [strap_k_n_m] "rebound strap's rate" "N/m" = None,
    ];
    const ROLES: &'static [RoleUse] = &[RoleUse {
        role: ElementRole::EndStop,
        requires: &[],
    }];

    fn blank() -> Self {
        EndStop {
            travel_bump_m: 0.0,
            travel_rebound_m: 0.0,
            stop_k_n_m: 0.0,
            stop_progression_m: 0.01,
            strap_k_n_m: 0.0,
        }
    }

    fn check(&self) -> Result<(), LawError> {
        if self.travel_bump_m <= 0.0 || self.travel_rebound_m <= 0.0 {
            return Err(
                "travel_bump_m and travel_rebound_m must be positive: an end stop engaged at the design geometry would carry load".into(),
            );
        }
        if self.stop_progression_m <= 0.0 {
            return Err("stop_progression_m must be positive".into());
        }
        Ok(())
    }
}

impl ForceLaw for EndStop {
    fn evaluate(
        &self,
        x: &LawInput,
        preload: &Vector3<f64>,
        options: &LawOptions,
        _state: &mut [f64],
    ) -> LawOutput {
        let d = x.deflection.z;
        let mut force = *preload;
        let mut energy = -preload.dot(&x.deflection);
        if options.stops {
            force.z += super::step_mean::mean_over_step(
                d,
                x.rate.z * x.step_s,
                &[-self.travel_bump_m, self.travel_rebound_m],
                |d| self.force_n(d),
                |d| self.energy_j(d),
            );
            energy += self.energy_j(d);
        }
        LawOutput {
            force,
            stored_energy_j: energy,
            engaged: true,
        }
    }

    fn tangent(&self, _preload: &Vector3<f64>) -> Tangent {
        Tangent {
            stiffness: Matrix3::zeros(),
            damping: Matrix3::zeros(),
        }
    }

    fn travel_m(&self) -> Option<f64> {
        Some(self.travel_bump_m.min(self.travel_rebound_m))
    }

    fn stop(&self) -> Option<ProgressiveStop> {
        (self.stop_k_n_m > 0.0).then_some(ProgressiveStop {
            travel_m: self.travel_bump_m.min(self.travel_rebound_m),
            ..self.bump()
        })
    }

    fn carries_load(&self) -> bool {
        false
    }
}
