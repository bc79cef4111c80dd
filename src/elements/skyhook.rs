//! Skyhook (Karnopp): a semi-active damper beside a spring that asks for the force of a
//! damper `c_sky` between the sprung side (the child: the cab, the seat) and the sky,
//!
//! ```text
//!     F_d = -c_sky v_child,z
//! ```
//!
//! and gives what a damper can (see [`super::semi_active`]: continuous or on-off,
//! within `c_min`..`c_max` and `force_max_n`). The spring's force and energy are a
//! spring-damper's with no vertical damping; the linear models use `tangent_c`.

use nalgebra::Vector3;

use super::semi_active::{SEMI_ACTIVE_ROLES, SemiActiveParts};
use super::{Declared, ForceLaw, LawError, LawInput, LawOptions, LawOutput, Parameter, ProgressiveStop, RoleUse, Tangent};

/// A skyhook semi-active damper with its spring (see the module documentation).
#[derive(Debug, Clone, PartialEq)]
pub struct Skyhook {
    /// The spring, the damper, `c_sky` and the tangent damping.
    pub parts: SemiActiveParts,
}

impl Skyhook {
    /// The controller's demand: the sky damper's force on the child, N.
    pub fn demand_n(&self, x: &LawInput) -> f64 {
        -self.parts.gain_n_s_m * x.child_velocity.z
    }
}

impl Declared for Skyhook {
    const NAME: &'static str = "skyhook";
    const SUMMARY: &'static str = "a spring and a semi-active damper under Karnopp's skyhook: demand `-c_sky v_child`, given within `c_min..c_max` where a damper can (continuous or on-off), capped at `force_max_n`; linear models use `tangent_c`";
    const PARAMETERS: &'static [Parameter<Self>] = crate::semi_active_parameters!(
        Skyhook,
        "c_sky",
        "the sky damper's damping (on the child's absolute velocity)"
    );
    const ROLES: &'static [RoleUse] = SEMI_ACTIVE_ROLES;

    fn blank() -> Self {
        Skyhook {
            parts: SemiActiveParts::blank(),
        }
    }

    fn check(&self) -> Result<(), LawError> {
        self.parts.check()
    }
}

impl ForceLaw for Skyhook {
    fn evaluate(
        &self,
        x: &LawInput,
        preload: &Vector3<f64>,
        options: &LawOptions,
        _state: &mut [f64],
    ) -> LawOutput {
        self.parts.evaluate(x, preload, options, self.demand_n(x))
    }

    fn tangent(&self, _preload: &Vector3<f64>) -> Tangent {
        self.parts.tangent()
    }

    fn travel_m(&self) -> Option<f64> {
        self.parts.passive.travel_m()
    }

    fn stop(&self) -> Option<ProgressiveStop> {
        self.parts.passive.stop()
    }

    fn is_linear(&self) -> bool {
        false
    }
}
