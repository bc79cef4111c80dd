//! Dry friction of a sliding mechanism (a scissor seat's rollers and pivots): a force
//! against the motion that builds up over a small slip and saturates at `F_c`, the
//! exponential approach of Fancher's leaf-spring model without the spring (Fancher et
//! al., *Measurement and Representation of the Mechanical Properties of Truck Leaf
//! Springs*, SAE 800905, 1980). It holds no static load (the springs beside it carry the
//! weight). With `s` the step of the extension since the last evaluation,
//!
//! ```text
//!     F_f' = -F_c sign(s) + (F_f - (-F_c sign(s))) exp(-|s| / beta)
//!     F_z = P + F_f',     V = -P . d       (the friction stores nothing: its work is dissipated)
//! ```
//!
//! Its tangent at rest is the slope at a reversal, `F_c / beta` (a seat that sticks for
//! motions well within `beta`: what the linear models see).

use nalgebra::{Matrix3, Vector3};

use super::{
    Declared, ForceLaw, LawError, LawInput, LawOptions, LawOutput, Parameter, RoleUse, Tangent,
};
use crate::kinds::ElementRole;

/// The friction force after the extension moved from `d_was` (friction `f_was`) to `d`,
/// for a friction `friction_n` building over `beta_m`: the exponential approach, shared
/// by every law with interleaf or mechanism friction.
pub fn friction_after(friction_n: f64, beta_m: f64, d_was: f64, f_was: f64, d: f64) -> f64 {
    let step = d - d_was;
    if step == 0.0 {
        return f_was;
    }
    let target = -friction_n * step.signum();
    target + (f_was - target) * (-step.abs() / beta_m).exp()
}

/// The slip over which a friction builds must be positive (at zero it would be a step).
pub(super) fn check_beta(beta_m: f64) -> Result<(), LawError> {
    if beta_m <= 0.0 {
        return Err(format!("beta_m = {beta_m}: must be positive").into());
    }
    Ok(())
}

/// Dry friction along an element's extension (see the module documentation).
#[derive(Debug, Clone, PartialEq)]
pub struct Friction {
    /// `F_c`, N.
    pub friction_n: f64,
    /// `beta`, m.
    pub beta_m: f64,
}

impl Declared for Friction {
    const NAME: &'static str = "friction";
    const SUMMARY: &'static str = "dry friction of a mechanism (a scissor seat): Fancher's exponential approach without the spring, `f -> -F_c sign(v)` over `beta`; no static load; tangent `F_c / beta`";
    const PARAMETERS: &'static [Parameter<Self>] = crate::law_parameters![Friction;
        "friction_n" [friction_n] "friction force once sliding, F_c" "N" = None,
        "beta_m" [beta_m] "slip over which the friction builds (Fancher's beta)" "m" = None,
    ];
    const ROLES: &'static [RoleUse] = &[RoleUse {
        role: ElementRole::SeatSuspension,
        requires: &[],
    }];

    fn blank() -> Self {
        Friction {
            friction_n: 0.0,
            beta_m: 0.0,
        }
    }

    fn check(&self) -> Result<(), LawError> {
        check_beta(self.beta_m)
    }
}

impl ForceLaw for Friction {
    fn evaluate(
        &self,
        x: &LawInput,
        preload: &Vector3<f64>,
        _options: &LawOptions,
        state: &mut [f64],
    ) -> LawOutput {
        let d = x.deflection.z;
        let (d_was, f_was) = match state {
            [dw, fw, ..] => (*dw, *fw),
            _ => (0.0, 0.0),
        };
        let f = friction_after(self.friction_n, self.beta_m, d_was, f_was, d);
        if let [dw, fw, ..] = state {
            *dw = d;
            *fw = f;
        }
        let mut force = *preload;
        force.z += f;
        LawOutput {
            force,
            stored_energy_j: -preload.dot(&x.deflection),
            engaged: true,
        }
    }

    fn tangent(&self, _preload: &Vector3<f64>) -> Tangent {
        let mut stiffness = Matrix3::zeros();
        stiffness[(2, 2)] = self.friction_n / self.beta_m;
        Tangent {
            stiffness,
            damping: Matrix3::zeros(),
        }
    }

    fn carries_load(&self) -> bool {
        false
    }

    fn is_linear(&self) -> bool {
        false
    }

    fn state_len(&self) -> usize {
        2
    }
}
