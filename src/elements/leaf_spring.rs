//! A multi-leaf spring with interleaf friction, by Fancher's exponential envelope model
//! (Fancher, Ervin, MacAdam and Winkler, *Measurement and Representation of the
//! Mechanical Properties of Truck Leaf Springs*, SAE 800905, 1980): between the spring's
//! loading and unloading envelopes, `k d ± F_c`, the force approaches the envelope in the
//! direction of motion exponentially with the deflection since the last reversal,
//!
//! ```text
//!     f = f_env + (f_r - f_env) exp(-|d_z - d_r| / beta),    f_env = -F_c sign(d_z')
//!     F_z = P - k d_z - c v_z + f,          F_x,y = -k_x,y d_x,y - c_x,y v_x,y
//!     V = -P . d + d^T K d / 2              (the friction stores nothing)
//! ```
//!
//! with `(d_r, f_r)` the state at the last reversal, kept per element (the law's state:
//! the last deflection and friction force, stepped once per time step; the composition of
//! the exponentials makes the stepwise update exact). The pack starts on the spring line
//! (`f = 0`) at its static load. The leaves also locate the axle fore and aft and
//! laterally (`k_longitudinal`, `k_lateral`).
//!
//! Its tangent at rest: for motions small against `beta` the leaves stick and the
//! friction band acts as a spring of rate `F_c / beta` (the initial slope of the
//! exponential), so `K_z = k + F_c / beta`, `C_z = c`; for larger motions it is
//! hysteretic damping (a loop of height `2 F_c`), which a linear model does not have.
//! Typical truck values (Fancher et al., Table 3 and Figure 7): `F_c` a few per cent of the
//! static load on each spring, `beta` 1 to 5 mm.

use nalgebra::Vector3;

use super::{
    Declared, ForceLaw, LawError, LawInput, LawOptions, LawOutput, Parameter, RoleUse, Tangent,
    diagonal,
};
use crate::kinds::ElementRole;

/// A leaf spring with interleaf friction (see the module documentation).
#[derive(Debug, Clone, PartialEq)]
pub struct LeafSpring {
    /// Rates along x, y and the extension, N/m.
    pub stiffness_n_m: [f64; 3],
    /// Dampings along x, y and the extension, N s/m.
    pub damping_n_s_m: [f64; 3],
    /// `F_c`, N.
    pub friction_n: f64,
    /// `beta`, m.
    pub beta_m: f64,
}

impl LeafSpring {
    /// The friction force after moving from `d_was` (with friction `f_was`) to `d`.
    pub fn friction_after(&self, d_was: f64, f_was: f64, d: f64) -> f64 {
        super::friction_after(self.friction_n, self.beta_m, d_was, f_was, d)
    }
}

impl Declared for LeafSpring {
    const NAME: &'static str = "leaf_spring";
    const SUMMARY: &'static str = "Fancher's interleaf friction: `F_z = P - k d_z - c v_z + f`, `f` approaching `-F_c sign(v)` as `exp(-|d - d_r| / beta)` from the last reversal (state per element); tangent `k + F_c / beta` (the stuck pack)";
    const PARAMETERS: &'static [Parameter<Self>] = crate::law_parameters![LeafSpring;
        "k" [stiffness_n_m[2]] "vertical rate of the pack (mid-line of the envelopes)" "N/m" = None,
        "c" [damping_n_s_m[2]] "vertical viscous damping" "N s/m" = Some(0.0),
        "friction_n" [friction_n] "interleaf friction: half the envelopes' spacing F_c" "N" = None,
        "beta_m" [beta_m] "deflection over which the friction builds (Fancher's beta)" "m" = None,
        "k_lateral" [stiffness_n_m[1]] "lateral rate" "N/m" = Some(0.0),
        "c_lateral" [damping_n_s_m[1]] "lateral damping" "N s/m" = Some(0.0),
        "k_longitudinal" [stiffness_n_m[0]] "fore-aft (locating) rate" "N/m" = Some(0.0),
        "c_longitudinal" [damping_n_s_m[0]] "fore-aft damping" "N s/m" = Some(0.0),
    ];
    const ROLES: &'static [RoleUse] = &[RoleUse {
        role: ElementRole::LeafSpring,
        requires: &["k", "friction_n", "beta_m"],
    }];

    fn blank() -> Self {
        LeafSpring {
            stiffness_n_m: [0.0; 3],
            damping_n_s_m: [0.0; 3],
            friction_n: 0.0,
            beta_m: 0.0,
        }
    }

    fn check(&self) -> Result<(), LawError> {
        super::friction::check_beta(self.beta_m)
    }
}

impl ForceLaw for LeafSpring {
    fn evaluate(
        &self,
        x: &LawInput,
        preload: &Vector3<f64>,
        _options: &LawOptions,
        state: &mut [f64],
    ) -> LawOutput {
        let k = Vector3::from(self.stiffness_n_m);
        let c = Vector3::from(self.damping_n_s_m);
        let d = x.deflection;
        // The state: [last deflection, last friction force]; none (a law evaluated
        // outside a simulation): from the spring line at the design geometry.
        let (d_was, f_was) = match state {
            [dw, fw, ..] => (*dw, *fw),
            _ => (0.0, 0.0),
        };
        let f = self.friction_after(d_was, f_was, d.z);
        if let [dw, fw, ..] = state {
            *dw = d.z;
            *fw = f;
        }
        let mut force = preload - k.component_mul(&d) - c.component_mul(&x.rate);
        force.z += f;
        LawOutput {
            force,
            stored_energy_j: -preload.dot(&d) + 0.5 * k.component_mul(&d).dot(&d),
            engaged: true,
        }
    }

    fn tangent(&self, _preload: &Vector3<f64>) -> Tangent {
        let mut k = self.stiffness_n_m;
        k[2] += self.friction_n / self.beta_m;
        Tangent {
            stiffness: diagonal(k),
            damping: diagonal(self.damping_n_s_m),
        }
    }

    fn is_linear(&self) -> bool {
        self.friction_n == 0.0
    }

    fn state_len(&self) -> usize {
        2
    }
}
