//! A hydraulic damper with separate rebound and compression characteristics and
//! blow-off: each direction linear at low speed, its valve opening at the blow-off speed
//! and the force growing with a lower (digressive) slope beyond it, the shape of a truck
//! cab or axle damper's force-velocity curve (Dixon, *The Shock Absorber Handbook*, 2nd
//! ed., 2007, ch. 5: bilinear digressive characteristics with rebound about two to three
//! times compression). Along the extension only; no spring, so it carries no static load.
//!
//! With `v` the rate of extension (positive: rebound),
//!
//! ```text
//!     f(v) = c_r v                                  0 <= v <= v_r
//!          = c_r v_r + c_rb (v - v_r)               v > v_r          (rebound blow-off)
//!          = c_c v                                  -v_c <= v < 0
//!          = -c_c v_c + c_cb (v + v_c)              v < -v_c         (compression blow-off)
//!     F = P - f(v_z) e_z,      V = -P . d
//! ```
//!
//! Its tangent at rest is the describing function of the two low-speed slopes for a small
//! harmonic motion: the fundamental of the force over a cycle is `(c_r + c_c) / 2 * v`
//! (exact while the speed stays below both blow-offs), so the linear models use
//! `C = (c_r + c_c) / 2` along the extension, and `K = 0`.

use nalgebra::{Matrix3, Vector3};

use super::{
    Declared, ForceLaw, LawError, LawInput, LawOptions, LawOutput, Parameter, RoleUse, Tangent,
};
use crate::kinds::ElementRole;

/// A digressive damper with blow-off (see the module documentation).
#[derive(Debug, Clone, PartialEq)]
pub struct Damper {
    /// `c_r`, N s/m.
    pub rebound_n_s_m: f64,
    /// `c_c`, N s/m.
    pub compression_n_s_m: f64,
    /// `v_r`, m/s.
    pub rebound_blow_off_m_s: f64,
    /// `v_c`, m/s.
    pub compression_blow_off_m_s: f64,
    /// `c_rb`, N s/m.
    pub rebound_after_n_s_m: f64,
    /// `c_cb`, N s/m.
    pub compression_after_n_s_m: f64,
}

impl Damper {
    /// The damper's force against the rate of extension `v`, `f(v)`, N (positive resists
    /// extension).
    pub fn force_n(&self, v: f64) -> f64 {
        if v >= 0.0 {
            if v <= self.rebound_blow_off_m_s {
                self.rebound_n_s_m * v
            } else {
                self.rebound_n_s_m * self.rebound_blow_off_m_s
                    + self.rebound_after_n_s_m * (v - self.rebound_blow_off_m_s)
            }
        } else if -v <= self.compression_blow_off_m_s {
            self.compression_n_s_m * v
        } else {
            -self.compression_n_s_m * self.compression_blow_off_m_s
                + self.compression_after_n_s_m * (v + self.compression_blow_off_m_s)
        }
    }
}

impl Declared for Damper {
    const NAME: &'static str = "damper";
    const SUMMARY: &'static str = "`F_z = P - f(v_z)`, `f` linear in each direction up to its blow-off speed, a lower slope beyond; no static load; tangent `(c_r + c_c) / 2` (the describing function)";
    const PARAMETERS: &'static [Parameter<Self>] = crate::law_parameters![Damper;
        "c_rebound" [rebound_n_s_m] "rebound (extension) damping below blow-off" "N s/m" = None,
        "c_compression" [compression_n_s_m] "compression damping below blow-off" "N s/m" = None,
        "blow_off_rebound_m_s" [rebound_blow_off_m_s] "rebound speed at which the valve opens" "m/s" = Some(f64::INFINITY),
        "blow_off_compression_m_s" [compression_blow_off_m_s] "compression speed at which the valve opens" "m/s" = Some(f64::INFINITY),
        "c_rebound_blow_off" [rebound_after_n_s_m] "rebound damping beyond blow-off" "N s/m" = Some(0.0),
        "c_compression_blow_off" [compression_after_n_s_m] "compression damping beyond blow-off" "N s/m" = Some(0.0),
    ];
    const ROLES: &'static [RoleUse] = &[
        RoleUse { role: ElementRole::LeafSpring, requires: &["c_rebound", "c_compression"] },
        RoleUse { role: ElementRole::Damper, requires: &["c_rebound", "c_compression"] },
        RoleUse { role: ElementRole::SeatSuspension, requires: &["c_rebound", "c_compression"] },
        RoleUse { role: ElementRole::CabinMount, requires: &["c_rebound", "c_compression"] },
    ];

    fn blank() -> Self {
        Damper {
            rebound_n_s_m: 0.0,
            compression_n_s_m: 0.0,
            rebound_blow_off_m_s: f64::INFINITY,
            compression_blow_off_m_s: f64::INFINITY,
            rebound_after_n_s_m: 0.0,
            compression_after_n_s_m: 0.0,
        }
    }

    fn check_given(given: &dyn Fn(&str) -> bool) -> Result<(), LawError> {
        for (speed, slope) in [
            ("blow_off_rebound_m_s", "c_rebound_blow_off"),
            ("blow_off_compression_m_s", "c_compression_blow_off"),
        ] {
            if given(speed) != given(slope) {
                return Err(format!(
                    "a blow-off needs both '{speed}' (where the valve opens) and '{slope}' (the slope beyond)"
                )
                .into());
            }
        }
        Ok(())
    }

    fn check(&self) -> Result<(), LawError> {
        for (field, v) in [
            ("blow_off_rebound_m_s", self.rebound_blow_off_m_s),
            ("blow_off_compression_m_s", self.compression_blow_off_m_s),
        ] {
            if v == 0.0 {
                return Err(format!("{field} = 0: a blow-off speed must be positive").into());
            }
        }
        Ok(())
    }
}

impl ForceLaw for Damper {
    fn evaluate(
        &self,
        x: &LawInput,
        preload: &Vector3<f64>,
        _options: &LawOptions,
        _state: &mut [f64],
    ) -> LawOutput {
        let mut force = *preload;
        force.z -= self.force_n(x.rate.z);
        LawOutput {
            force,
            stored_energy_j: -preload.dot(&x.deflection),
            engaged: true,
        }
    }

    fn tangent(&self, _preload: &Vector3<f64>) -> Tangent {
        let mut damping = Matrix3::zeros();
        damping[(2, 2)] = 0.5 * (self.rebound_n_s_m + self.compression_n_s_m);
        Tangent {
            stiffness: Matrix3::zeros(),
            damping,
        }
    }

    fn carries_load(&self) -> bool {
        false
    }

    fn is_linear(&self) -> bool {
        self.rebound_n_s_m == self.compression_n_s_m
            && self.rebound_blow_off_m_s.is_infinite()
            && self.compression_blow_off_m_s.is_infinite()
    }
}
