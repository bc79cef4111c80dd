//! A tyre on its plate: a vertical spring-damper that pushes but cannot pull, and
//! horizontal rates (lateral, and fore and aft the tread's or the rig's restraint) from
//! its contact point, which the tyre's grip holds: the horizontal force is at most
//! `mu F_z`, beyond which the contact slides (Coulomb), so that it fades as the wheel
//! unloads and a wheel that lands takes hold where it lands.
//!
//! Along the extension (`z`, plate to axle) with the static wheel load `P` (> 0), and `a`
//! the contact point's shift on the plate (state):
//!
//! ```text
//!     F_z = max(0, P - k d_z - c v_z)        on the plate while P - k d_z > 0 (the gap closed)
//!     F_h = P_h - k_h (d_h - a) - c_h v_h    with |F_h| <= mu F_z; beyond it F_h is scaled to
//!                                            mu F_z and a moves so that the spring gives it
//!     V = -P d_z + k d_z^2 / 2 + sum_h (-P_h (d_h - a) + k_h (d_h - a)^2 / 2)   on the plate
//!     V = -P^2 / (2 k) + ...                                     off it (no spring force)
//! ```
//!
//! Off the plate `F_z = 0`, so `F_h = 0` and the contact point follows the wheel. With
//! lift-off off (`LawOptions::one_sided` false) it is bilateral and holds without limit.
//! The tangent at the design geometry is its rates and dampings (it carries its static
//! load there, and holds).

use nalgebra::Vector3;

use super::{
    Declared, ForceLaw, LawError, LawInput, LawOptions, LawOutput, Parameter, RoleUse, Tangent,
    diagonal,
};
use crate::kinds::ElementRole;

/// A one-sided tyre (see the module documentation).
#[derive(Debug, Clone, PartialEq)]
pub struct Tyre {
    /// Rates along x, y and the extension, N/m.
    pub stiffness_n_m: [f64; 3],
    /// Dampings along x, y and the extension, N s/m.
    pub damping_n_s_m: [f64; 3],
    /// Grip on the plate, `mu` (a truck tyre on a rig's steel plate, 0.6 to 0.9).
    pub friction_coefficient: f64,
}

impl Declared for Tyre {
    const NAME: &'static str = "tyre";
    const SUMMARY: &'static str = "`F_z = max(0, P - k d_z - c v_z)` while the gap is closed; horizontal rates from the contact point, at most `mu F_z` (beyond, the contact slides), so they fade as the wheel unloads and a wheel takes hold where it lands (state per element)";
    const PARAMETERS: &'static [Parameter<Self>] = crate::law_parameters![Tyre;
        "k" [stiffness_n_m[2]] "vertical rate" "N/m" = None,
        "c" [damping_n_s_m[2]] "vertical damping" "N s/m" = None,
        "k_lateral" [stiffness_n_m[1]] "lateral rate" "N/m" = Some(0.0),
        "c_lateral" [damping_n_s_m[1]] "lateral damping" "N s/m" = Some(0.0),
        "k_longitudinal" [stiffness_n_m[0]] "longitudinal rate (the rig's restraint)" "N/m" = Some(0.0),
        "c_longitudinal" [damping_n_s_m[0]] "longitudinal damping" "N s/m" = Some(0.0),
        "friction_coefficient" [friction_coefficient] "grip on the plate, mu: the horizontal force is at most mu F_z" "" = Some(0.8),
    ];
    const ROLES: &'static [RoleUse] = &[RoleUse {
        role: ElementRole::Tyre,
        requires: &["k", "c"],
    }];

    fn blank() -> Self {
        Tyre {
            stiffness_n_m: [0.0; 3],
            damping_n_s_m: [0.0; 3],
            friction_coefficient: 0.8,
        }
    }

    fn check(&self) -> Result<(), LawError> {
        if self.friction_coefficient <= 0.0 {
            return Err(format!(
                "friction_coefficient = {}: a tyre without grip holds nothing on its plate; a truck tyre on a rig's steel plate has 0.6 to 0.9",
                self.friction_coefficient
            ).into());
        }
        Ok(())
    }
}

impl ForceLaw for Tyre {
    fn evaluate(
        &self,
        x: &LawInput,
        preload: &Vector3<f64>,
        options: &LawOptions,
        state: &mut [f64],
    ) -> LawOutput {
        let k = Vector3::from(self.stiffness_n_m);
        let c = Vector3::from(self.damping_n_s_m);
        let d = x.deflection;
        let bilateral = preload - k.component_mul(&d) - c.component_mul(&x.rate);
        let on_plate_energy = -preload.dot(&d) + 0.5 * k.component_mul(&d).dot(&d);
        if !options.one_sided {
            return LawOutput {
                force: bilateral,
                stored_energy_j: on_plate_energy,
                engaged: true,
            };
        }
        // The gap is closed while the spring alone still pushes; then the tyre pushes
        // with the damper too, but never pulls.
        let spring = preload.z - k.z * d.z;
        let engaged = spring > 0.0 && bilateral.z > 0.0;
        let vertical_energy = if spring > 0.0 {
            -preload.z * d.z + 0.5 * k.z * d.z * d.z
        } else if k.z > 0.0 {
            -0.5 * preload.z * preload.z / k.z
        } else {
            0.0
        };
        let f_z = if engaged { bilateral.z } else { 0.0 };
        // The horizontal force from the contact point, limited by the grip.
        let mut anchor = match state {
            [ax, ay, ..] => [*ax, *ay],
            _ => [0.0, 0.0],
        };
        let mut f_h = [0.0; 2];
        for i in 0..2 {
            f_h[i] = preload[i] - k[i] * (d[i] - anchor[i]) - c[i] * x.rate[i];
        }
        let limit = self.friction_coefficient * f_z;
        let magnitude = f_h[0].hypot(f_h[1]);
        if magnitude > limit {
            let scale = if magnitude > 0.0 {
                limit / magnitude
            } else {
                0.0
            };
            for i in 0..2 {
                f_h[i] *= scale;
                // Sliding: the contact point moves so that the spring alone gives it.
                anchor[i] = if k[i] > 0.0 {
                    d[i] - (preload[i] - f_h[i]) / k[i]
                } else {
                    d[i]
                };
            }
        }
        if let [ax, ay, ..] = state {
            *ax = anchor[0];
            *ay = anchor[1];
        }
        let horizontal_energy: f64 = (0..2)
            .map(|i| {
                let e = d[i] - anchor[i];
                -preload[i] * e + 0.5 * k[i] * e * e
            })
            .sum();
        LawOutput {
            force: Vector3::new(f_h[0], f_h[1], f_z),
            stored_energy_j: vertical_energy + horizontal_energy,
            engaged,
        }
    }

    fn state_len(&self) -> usize {
        2
    }

    fn tangent(&self, _preload: &Vector3<f64>) -> Tangent {
        Tangent {
            stiffness: diagonal(self.stiffness_n_m),
            damping: diagonal(self.damping_n_s_m),
        }
    }
}
