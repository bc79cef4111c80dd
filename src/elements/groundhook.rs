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

use super::LawInput;
use super::semi_active::SemiActiveParts;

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

crate::semi_active_law!(
    Groundhook,
    "groundhook",
    "a spring and a semi-active damper under groundhook: demand `+c_ground v_parent` on the child (the parent held to the ground), given within `c_min..c_max` where a damper can, capped at `force_max_n`; linear models use `tangent_c`",
    "c_ground",
    "the ground damper's damping (on the parent's absolute velocity)"
);
