//! A bump rubber (an elastomer jounce bumper) beyond a gap: no force until the gap
//! closes, then a progressive force with the compression `e` beyond it, and a damping
//! while compressed that never pulls.
//!
//! Along the extension (`z`), with the deflection `d_z` (compression negative) and its
//! rate `v_z`:
//!
//! ```text
//!     e = max(0, -d_z - gap)
//!     F_z = max(0, F_ref (e / e_ref)^n - c v_z)        while e > 0, else 0
//!     V = F_ref e_ref / (n + 1) (e / e_ref)^(n + 1)
//! ```
//!
//! It carries no static load (it does not touch at the design geometry), so its tangent
//! there is zero and it takes no part in the static solve.

use nalgebra::{Matrix3, Vector3};

use super::{
    Declared, ForceLaw, LawError, LawInput, LawOptions, LawOutput, Parameter, RoleUse, Tangent,
};
use crate::kinds::ElementRole;

/// A bump rubber (see the module documentation).
#[derive(Debug, Clone, PartialEq)]
pub struct BumpRubber {
    /// Clearance before it touches, m.
    pub gap_m: f64,
    /// Force at the reference compression, N.
    pub force_ref_n: f64,
    /// Reference compression, m.
    pub compression_ref_m: f64,
    /// Progression exponent `n` (1: linear).
    pub exponent: f64,
    /// Damping while compressed, N s/m.
    pub damping_n_s_m: f64,
}

impl BumpRubber {
    /// The elastic force at compression `e` beyond the gap, N.
    pub fn elastic_force_n(&self, e: f64) -> f64 {
        if e <= 0.0 {
            0.0
        } else {
            self.force_ref_n * (e / self.compression_ref_m).powf(self.exponent)
        }
    }

    /// The stored energy at compression `e` beyond the gap, J.
    pub fn energy_j(&self, e: f64) -> f64 {
        if e <= 0.0 {
            0.0
        } else {
            self.force_ref_n * self.compression_ref_m / (self.exponent + 1.0)
                * (e / self.compression_ref_m).powf(self.exponent + 1.0)
        }
    }
}

impl Declared for BumpRubber {
    const NAME: &'static str = "bump_rubber";
    const SUMMARY: &'static str = "an elastomer bump rubber past a gap: `F_z = max(0, F_ref (e / e_ref)^n - c v_z)` with `e` the compression beyond the gap; no force before; no static load; zero tangent";
    const PARAMETERS: &'static [Parameter<Self>] = crate::law_parameters![BumpRubber;
        "gap_m" [gap_m] "clearance in compression before it touches" "m" = None,
        "force_ref_n" [force_ref_n] "force at the reference compression" "N" = None,
        "compression_ref_m" [compression_ref_m] "reference compression beyond the gap" "m" = Some(0.01),
        "exponent" [exponent] "progression exponent n (1: linear)" "" = Some(2.0),
        "c" [damping_n_s_m] "damping while compressed" "N s/m" = Some(0.0),
    ];
    const ROLES: &'static [RoleUse] = &[RoleUse {
        role: ElementRole::EndStop,
        requires: &[],
    }];

    fn blank() -> Self {
        BumpRubber {
            gap_m: 0.0,
            force_ref_n: 0.0,
            compression_ref_m: 0.01,
            exponent: 2.0,
            damping_n_s_m: 0.0,
        }
    }

    fn check(&self) -> Result<(), LawError> {
        if self.compression_ref_m <= 0.0 {
            return Err("compression_ref_m must be positive".into());
        }
        if self.exponent < 1.0 {
            return Err(format!(
                "exponent = {}: a bump rubber stiffens as it is compressed (1 or more)",
                self.exponent
            )
            .into());
        }
        Ok(())
    }
}

impl ForceLaw for BumpRubber {
    fn evaluate(
        &self,
        x: &LawInput,
        preload: &Vector3<f64>,
        options: &LawOptions,
        _state: &mut [f64],
    ) -> LawOutput {
        let e = -x.deflection.z - self.gap_m;
        let touching = options.stops && e > 0.0;
        let f = if touching {
            (self.elastic_force_n(e) - self.damping_n_s_m * x.rate.z).max(0.0)
        } else {
            0.0
        };
        let mut force = *preload;
        force.z += f;
        LawOutput {
            force,
            stored_energy_j: -preload.dot(&x.deflection)
                + if touching { self.energy_j(e) } else { 0.0 },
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
        Some(self.gap_m)
    }

    fn carries_load(&self) -> bool {
        false
    }
}
