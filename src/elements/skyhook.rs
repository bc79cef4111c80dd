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

use super::LawInput;
use super::semi_active::SemiActiveParts;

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

crate::semi_active_law!(
    Skyhook,
    "skyhook",
    "a spring and a semi-active damper under Karnopp's skyhook: demand `-c_sky v_child`, given within `c_min..c_max` where a damper can (continuous or on-off), capped at `force_max_n`; linear models use `tangent_c`",
    "c_sky",
    "the sky damper's damping (on the child's absolute velocity)"
);
