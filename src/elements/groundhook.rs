//! Groundhook (Valášek et al. 1997, the skyhook's mirror): a semi-active damper beside a
//! spring that asks for the force of a damper `c_ground` between the unsprung side (the
//! parent: the chassis under the cab, the cab under the seat) and the ground. Its force
//! on the parent is `-c_ground v_parent`, so on the child
//!
//! ```text
//!     F_d = +c_ground v_parent,z
//! ```
//!
//! given as a damper can (see [`super::semi_active`]). It calms the parent (wheel hop,
//! chassis shake) at the sprung side's expense; the linear models use `tangent_c`.

use nalgebra::Vector3;

use super::semi_active::{SEMI_ACTIVE_ROLES, SemiActiveParts};
use super::{Declared, ForceLaw, LawError, LawInput, LawOptions, LawOutput, Parameter, ProgressiveStop, RoleUse, Tangent};

/// A groundhook semi-active damper with its spring (see the module documentation).
#[derive(Debug, Clone, PartialEq)]
pub struct Groundhook {
    /// The spring, the damper, `c_ground` and the tangent damping.
    pub parts: SemiActiveParts,
}

impl Groundhook {
    /// The controller's demand: the ground damper's force, as it acts on the child, N.
    pub fn demand_n(&self, x: &LawInput) -> f64 {
        self.parts.gain_n_s_m * x.parent_velocity.z
    }
}

impl Declared for Groundhook {
    const NAME: &'static str = "groundhook";
    const SUMMARY: &'static str = "a spring and a semi-active damper under groundhook: demand `+c_ground v_parent` on the child (the parent held to the ground), given within `c_min..c_max` where a damper can, capped at `force_max_n`; linear models use `tangent_c`";
    const PARAMETERS: &'static [Parameter<Self>] = crate::semi_active_parameters!(
        Groundhook,
        "c_ground",
        "the ground damper's damping (on the parent's absolute velocity)"
    );
    const ROLES: &'static [RoleUse] = SEMI_ACTIVE_ROLES;

    fn blank() -> Self {
        Groundhook {
            parts: SemiActiveParts::blank(),
        }
    }

    fn check(&self) -> Result<(), LawError> {
        self.parts.check()
    }
}

impl ForceLaw for Groundhook {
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
