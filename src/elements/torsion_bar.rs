//! A torsion (anti-roll) bar between two bodies: a torque about the parent's x axis.
//!
//! With the twist `phi` of the child relative to the parent about x and its preload `P`:
//!
//! ```text
//!     T = P - k phi - c phi'        V = -P phi + k phi^2 / 2
//! ```

use nalgebra::Vector3;

use super::{
    Declared, ForceLaw, LawInput, LawOptions, LawOutput, Motion, Parameter, RoleUse, Tangent,
    diagonal,
};
use crate::kinds::ElementRole;

/// A torsion bar (see the module documentation).
#[derive(Debug, Clone, PartialEq)]
pub struct TorsionBar {
    /// Torsional rate, N m/rad.
    pub stiffness_n_m_rad: f64,
    /// Torsional damping, N m s/rad.
    pub damping_n_m_s_rad: f64,
}

impl Declared for TorsionBar {
    const NAME: &'static str = "torsion_bar";
    const SUMMARY: &'static str = "`T = P - k phi - c phi'` about the parent's x";
    const PARAMETERS: &'static [Parameter<Self>] = crate::law_parameters![TorsionBar;
        "k_roll" [stiffness_n_m_rad] "torsional rate" "N m/rad" = None,
        "c_roll" [damping_n_m_s_rad] "torsional damping" "N m s/rad" = Some(0.0),
    ];
    const ROLES: &'static [RoleUse] = &[
        RoleUse { role: ElementRole::AntiRollBar, requires: &["k_roll"] },
        RoleUse { role: ElementRole::FrameTorsion, requires: &["k_roll"] },
    ];

    fn blank() -> Self {
        TorsionBar {
            stiffness_n_m_rad: 0.0,
            damping_n_m_s_rad: 0.0,
        }
    }
}

impl ForceLaw for TorsionBar {
    fn motion(&self) -> Motion {
        Motion::Torsion
    }

    fn evaluate(
        &self,
        x: &LawInput,
        preload: &Vector3<f64>,
        _options: &LawOptions,
        _state: &mut [f64],
    ) -> LawOutput {
        let phi = x.deflection.x;
        let torque = preload.x - self.stiffness_n_m_rad * phi - self.damping_n_m_s_rad * x.rate.x;
        LawOutput {
            force: Vector3::new(torque, 0.0, 0.0),
            stored_energy_j: -preload.x * phi + 0.5 * self.stiffness_n_m_rad * phi * phi,
            engaged: true,
        }
    }

    fn tangent(&self, _preload: &Vector3<f64>) -> Tangent {
        Tangent {
            stiffness: diagonal([self.stiffness_n_m_rad, 0.0, 0.0]),
            damping: diagonal([self.damping_n_m_s_rad, 0.0, 0.0]),
        }
    }
}
