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

use super::{ForceLaw, LawInput, LawOptions, LawOutput, Params, Spec, Tangent};

const SPECS: [Spec; 6] = [
    (
        "c_rebound",
        "rebound (extension) damping below blow-off, N s/m",
        None,
    ),
    (
        "c_compression",
        "compression damping below blow-off, N s/m",
        None,
    ),
    (
        "blow_off_rebound_m_s",
        "rebound speed at which the valve opens, m/s",
        Some(f64::INFINITY),
    ),
    (
        "blow_off_compression_m_s",
        "compression speed at which the valve opens, m/s",
        Some(f64::INFINITY),
    ),
    (
        "c_rebound_blow_off",
        "rebound damping beyond blow-off, N s/m",
        Some(0.0),
    ),
    (
        "c_compression_blow_off",
        "compression damping beyond blow-off, N s/m",
        Some(0.0),
    ),
];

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

pub(super) fn parse(p: &Params) -> Result<Box<dyn ForceLaw>, String> {
    let v = p.read(&SPECS)?;
    for (i, j) in [(2, 4), (3, 5)] {
        if p.has(SPECS[i].0) != p.has(SPECS[j].0) {
            return Err(format!(
                "a blow-off needs both '{}' (where the valve opens) and '{}' (the slope beyond)",
                SPECS[i].0, SPECS[j].0
            ));
        }
    }
    let law = Damper {
        rebound_n_s_m: v[0],
        compression_n_s_m: v[1],
        rebound_blow_off_m_s: v[2],
        compression_blow_off_m_s: v[3],
        rebound_after_n_s_m: v[4],
        compression_after_n_s_m: v[5],
    };
    law.check()?;
    Ok(Box::new(law))
}

impl ForceLaw for Damper {
    fn name(&self) -> &'static str {
        "damper"
    }

    fn specs(&self) -> &'static [Spec] {
        &SPECS
    }

    fn parameter_values(&self) -> Vec<f64> {
        vec![
            self.rebound_n_s_m,
            self.compression_n_s_m,
            self.rebound_blow_off_m_s,
            self.compression_blow_off_m_s,
            self.rebound_after_n_s_m,
            self.compression_after_n_s_m,
        ]
    }

    fn parameter_slots(&mut self) -> Vec<&mut f64> {
        vec![
            &mut self.rebound_n_s_m,
            &mut self.compression_n_s_m,
            &mut self.rebound_blow_off_m_s,
            &mut self.compression_blow_off_m_s,
            &mut self.rebound_after_n_s_m,
            &mut self.compression_after_n_s_m,
        ]
    }

    fn check(&self) -> Result<(), String> {
        for (field, v) in [
            ("blow_off_rebound_m_s", self.rebound_blow_off_m_s),
            ("blow_off_compression_m_s", self.compression_blow_off_m_s),
        ] {
            if v == 0.0 {
                return Err(format!("{field} = 0: a blow-off speed must be positive"));
            }
        }
        Ok(())
    }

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
