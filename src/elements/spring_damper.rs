//! A linear spring-damper (bushing) in three axes, with an optional progressive bump stop
//! along its extension: a leaf spring with its damper, a cabin mount, a seat suspension,
//! a locator (horizontal rates only).
//!
//! In the element's axes (`x`, `y`, extension `z`), with the static preload `P`:
//!
//! ```text
//!     F = P - K d - C v + F_stop(d_z) e_z        K = diag(k_x, k_y, k_z), C = diag(c_x, c_y, c_z)
//!     V = -P . d + d^T K d / 2 + V_stop(d_z)
//! ```
//!
//! The tangent at the design geometry is `K`, `C` (the stop acts only past its travel).

use nalgebra::Vector3;

use super::{
    Declared, ForceLaw, LawError, LawInput, LawOptions, LawOutput, Parameter, ProgressiveStop,
    RoleUse, Tangent, diagonal,
};
use crate::kinds::ElementRole;

/// A linear spring-damper with an optional stop (see the module documentation).
#[derive(Debug, Clone, PartialEq)]
pub struct SpringDamper {
    /// Rates along x, y and the extension, N/m.
    pub stiffness_n_m: [f64; 3],
    /// Dampings along x, y and the extension, N s/m.
    pub damping_n_s_m: [f64; 3],
    /// The bump stop (its travel infinite when there is none).
    pub stop: ProgressiveStop,
}

impl SpringDamper {
    /// A spring-damper along the extension only.
    pub fn vertical(k_n_m: f64, c_n_s_m: f64) -> Self {
        SpringDamper {
            stiffness_n_m: [0.0, 0.0, k_n_m],
            damping_n_s_m: [0.0, 0.0, c_n_s_m],
            stop: ProgressiveStop {
                travel_m: f64::INFINITY,
                stiffness_n_m: 0.0,
                progression_m: 0.01,
            },
        }
    }

    /// The force and energy at a state (the law's evaluation, which needs no state).
    pub fn evaluate_spring(
        &self,
        x: &LawInput,
        preload: &Vector3<f64>,
        options: &LawOptions,
    ) -> LawOutput {
        let k = Vector3::from(self.stiffness_n_m);
        let c = Vector3::from(self.damping_n_s_m);
        let d = x.deflection;
        let mut force = preload - k.component_mul(&d) - c.component_mul(&x.rate);
        let mut energy = -preload.dot(&d) + 0.5 * k.component_mul(&d).dot(&d);
        if options.stops && self.has_stop() {
            force.z += self.stop.force_over_step_n(d.z, x.rate.z, x.step_s);
            energy += self.stop.energy_j(d.z);
        }
        LawOutput {
            force,
            stored_energy_j: energy,
            engaged: true,
        }
    }

    fn has_stop(&self) -> bool {
        self.stop.travel_m.is_finite() && self.stop.stiffness_n_m > 0.0
    }
}

impl Declared for SpringDamper {
    const NAME: &'static str = "spring_damper";
    const SUMMARY: &'static str = "`F = P - K d - C v + F_stop(d_z)`, the stop `k e (1 + e/progression)` past the travel";
    const PARAMETERS: &'static [Parameter<Self>] = crate::law_parameters![SpringDamper;
        "k" [stiffness_n_m[2]] "vertical rate" "N/m" = Some(0.0),
        "c" [damping_n_s_m[2]] "vertical damping" "N s/m" = Some(0.0),
        "k_lateral" [stiffness_n_m[1]] "lateral rate" "N/m" = Some(0.0),
        "c_lateral" [damping_n_s_m[1]] "lateral damping" "N s/m" = Some(0.0),
        "k_longitudinal" [stiffness_n_m[0]] "longitudinal rate" "N/m" = Some(0.0),
        "c_longitudinal" [damping_n_s_m[0]] "longitudinal damping" "N s/m" = Some(0.0),
        "travel_m" [stop.travel_m] "travel to the bump stop each way" "m" = Some(f64::INFINITY),
        "stop_k" [stop.stiffness_n_m] "bump-stop rate" "N/m" = Some(0.0),
        "stop_progression_m" [stop.progression_m] "bump-stop progression" "m" = Some(0.01),
    ];
    const ROLES: &'static [RoleUse] = &[
        RoleUse { role: ElementRole::LeafSpring, requires: &["k", "c"] },
        RoleUse { role: ElementRole::CabinMount, requires: &["k", "c"] },
        RoleUse { role: ElementRole::SeatSuspension, requires: &["k", "c"] },
        RoleUse { role: ElementRole::EngineMount, requires: &["k", "c"] },
        RoleUse { role: ElementRole::SeatCushion, requires: &["k", "c"] },
        RoleUse { role: ElementRole::Locator, requires: &[] },
    ];

    fn blank() -> Self {
        SpringDamper::vertical(0.0, 0.0)
    }

    fn check_given(given: &dyn Fn(&str) -> bool) -> Result<(), LawError> {
        if given("travel_m") != given("stop_k") {
            return Err(
                "a bump stop needs both 'travel_m' (where it starts) and 'stop_k' (its rate)".into(),
            );
        }
        Ok(())
    }

    fn check(&self) -> Result<(), LawError> {
        if self.stop.progression_m <= 0.0 {
            return Err(format!(
                "stop_progression_m = {} must be positive",
                self.stop.progression_m
            )
            .into());
        }
        Ok(())
    }
}

impl ForceLaw for SpringDamper {
    fn evaluate(
        &self,
        x: &LawInput,
        preload: &Vector3<f64>,
        options: &LawOptions,
        _state: &mut [f64],
    ) -> LawOutput {
        self.evaluate_spring(x, preload, options)
    }

    fn tangent(&self, _preload: &Vector3<f64>) -> Tangent {
        Tangent {
            stiffness: diagonal(self.stiffness_n_m),
            damping: diagonal(self.damping_n_s_m),
        }
    }

    fn travel_m(&self) -> Option<f64> {
        self.stop.travel_m.is_finite().then_some(self.stop.travel_m)
    }

    fn stop(&self) -> Option<ProgressiveStop> {
        self.has_stop().then_some(self.stop)
    }
}
