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
//!     F_h = P_h - k_h (d_h - a) - c_h (v_h - a')   with |F_h| <= mu F_z; beyond it F_h is
//!                                            scaled to mu F_z and the contact point slides
//!                                            (a' != 0) so that the carcass gives it
//!     V = -P d_z + k d_z^2 / 2 + sum_h (-P_h (d_h - a) + k_h (d_h - a)^2 / 2)   on the plate
//!     V = -P^2 / (2 k) + ...                                     off it (no spring force)
//! ```
//!
//! The carcass' damper acts on its own deflection rate, the wheel's less the contact
//! point's (the bristle damping of the brush and LuGre models), so that a sliding contact
//! does not load it with its sliding speed. Over a physics step the contact point slides at
//! a constant rate (implicit Euler, [`sliding_contact_m`]), and a wheel that lands or
//! leaves within the step carries load for that part of it ([`contact_force_over_step_n`]).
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
    const SUMMARY: &'static str = "`F_z = max(0, P - k d_z - c v_z)` while the gap is closed; horizontal rates from the contact point (its damper on the carcass' own rate), at most `mu F_z` (beyond, the contact slides), so they fade as the wheel unloads and a wheel takes hold where it lands (state per element)";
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

/// The tyre's carcass along one horizontal axis, between the wheel and its contact point.
#[derive(Debug, Clone, Copy)]
pub struct SlidingCarcass {
    /// Rate, N/m.
    pub stiffness_n_m: f64,
    /// Damping of the carcass' deflection rate, N s/m.
    pub damping_n_s_m: f64,
    /// Static force along the axis, N.
    pub preload_n: f64,
}

/// Where a sliding contact point ends a step of `step_s`, m: the carcass (its spring on
/// the wheel's deflection `deflection_m` from the contact point, its damper on that
/// deflection's rate, the wheel's `rate_m_s` less the contact point's own) then gives the
/// grip's force `force_n`, the contact point having moved from `contact_m` at a constant
/// rate over the step (implicit Euler):
/// `P - k (d - a) - c (v - (a - a0) / h) = F`. The damper acting on the carcass' own rate,
/// not on the wheel's, is the bristle damping of the LuGre and brush models: a contact that
/// slides does not load the damper with its sliding speed. With the damper on the wheel's
/// rate the contact point moved so that the spring alone gave `F`, and the damper's
/// `c v`, added again at the next step, made how far it slid depend on the step (the full
/// truck's class C run changed by 5 % from 0.125 to 0.0625 ms). `step_s = 0`: the spring
/// alone gives `F`.
pub fn sliding_contact_m(
    carcass: SlidingCarcass,
    force_n: f64,
    deflection_m: f64,
    rate_m_s: f64,
    contact_m: f64,
    step_s: f64,
) -> f64 {
    let SlidingCarcass {
        stiffness_n_m: k,
        damping_n_s_m: c,
        preload_n: p,
    } = carcass;
    // The damper's share: `c v` from the wheel, `c / h` holding the contact where it was.
    let (c_wheel, c_held) = if step_s > 0.0 {
        (c, c / step_s)
    } else {
        (0.0, 0.0)
    };
    if k + c_held > 0.0 {
        (force_n - p + k * deflection_m + c_wheel * rate_m_s + c_held * contact_m) / (k + c_held)
    } else {
        deflection_m
    }
}

/// The tyre's vertical force over a physics step of `step_s` centred on this instant: the
/// spring's force `spring_n` (`P - k d_z`) changing at `spring_rate_n_s` over the step, the
/// damper's `damper_n` (`c v_z`) held. The tyre pushes `spring - damper` while the spring
/// exceeds both zero and the damper's force, else nothing; where the step crosses that
/// threshold the result is the exact mean over the step, else the force at its middle.
/// A wheel that lands within a step then carries load for the part of the step it is down:
/// the damper's jump at landing, applied for the whole step or for none of it, made each
/// landing's impulse wrong by up to `c v_z` times the step (an error of first order in the
/// step). `step_s = 0` is the force at this instant.
pub fn contact_force_over_step_n(
    spring_n: f64,
    spring_rate_n_s: f64,
    damper_n: f64,
    step_s: f64,
) -> f64 {
    // On the plate above the threshold, where the force is `spring - damper`: its
    // antiderivative in the spring's force (negated) plays the law's energy.
    let threshold = damper_n.max(0.0);
    let on_plate = |s: f64| s.max(threshold) - damper_n;
    super::step_mean::mean_over_step(
        spring_n,
        spring_rate_n_s * step_s,
        &[threshold],
        |s| if s > threshold { on_plate(s) } else { 0.0 },
        |s| -0.5 * on_plate(s) * on_plate(s),
    )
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
        if !options.one_sided {
            return LawOutput {
                force: preload - k.component_mul(&d) - c.component_mul(&x.rate),
                stored_energy_j: -preload.dot(&d) + 0.5 * k.component_mul(&d).dot(&d),
                engaged: true,
            };
        }
        // The gap is closed while the spring alone still pushes; then the tyre pushes
        // with the damper too, but never pulls. Over the physics step: a wheel that lands
        // or leaves within it is on the plate for that part of it.
        let spring = preload.z - k.z * d.z;
        let f_z = contact_force_over_step_n(spring, -k.z * x.rate.z, c.z * x.rate.z, x.step_s);
        let engaged = f_z > 0.0;
        let vertical_energy = if spring > 0.0 {
            -preload.z * d.z + 0.5 * k.z * d.z * d.z
        } else if k.z > 0.0 {
            -0.5 * preload.z * preload.z / k.z
        } else {
            0.0
        };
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
                anchor[i] = sliding_contact_m(
                    SlidingCarcass {
                        stiffness_n_m: k[i],
                        damping_n_s_m: c[i],
                        preload_n: preload[i],
                    },
                    f_h[i],
                    d[i],
                    x.rate[i],
                    anchor[i],
                    x.step_s,
                );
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

#[cfg(test)]
mod tests {
    use super::*;

    /// The pointwise contact force: `spring - damper` while the spring exceeds zero and the
    /// damper's force, else nothing.
    fn pointwise(spring: f64, damper: f64) -> f64 {
        if spring > 0.0 && spring - damper > 0.0 {
            spring - damper
        } else {
            0.0
        }
    }

    #[test]
    fn a_wheel_that_lands_or_leaves_within_a_step_carries_load_for_that_part_of_it() {
        let (k, c, step) = (900e3, 3000.0, 0.002);
        // Landing at 0.3 m/s (the spring rising) and leaving at 0.3 m/s, each with the
        // spring's zero (or the damper's threshold) inside the step.
        for (spring, v) in [(100.0, -0.3), (-200.0, -0.3), (150.0, 0.3), (1000.0, 0.3)] {
            let (rate, damper) = (-k * v, c * v);
            let mean = contact_force_over_step_n(spring, rate, damper, step);
            let n = 100_000;
            let by_quadrature = (0..n)
                .map(|i| {
                    let tau = step * ((i as f64 + 0.5) / n as f64 - 0.5);
                    pointwise(spring + rate * tau, damper)
                })
                .sum::<f64>()
                / n as f64;
            assert!(
                (mean - by_quadrature).abs() < 1e-4 * by_quadrature.abs().max(1.0),
                "{spring} N at {v} m/s: {mean} against {by_quadrature}"
            );
        }
        // On the plate through the step: the force at its middle; without a step likewise.
        assert_eq!(
            contact_force_over_step_n(5000.0, 900e3 * 0.3, -900.0, step),
            5900.0
        );
        assert_eq!(contact_force_over_step_n(100.0, -k * -0.3, 900.0, 0.0), 0.0);
    }

    #[test]
    fn a_sliding_contact_point_leaves_the_carcass_giving_the_grips_force() {
        let carcass = SlidingCarcass {
            stiffness_n_m: 600e3,
            damping_n_s_m: 1000.0,
            preload_n: 50.0,
        };
        let (force, d, v, a0, h) = (-2000.0, 0.012, 0.4, 0.004, 0.002);
        let a = sliding_contact_m(carcass, force, d, v, a0, h);
        // The carcass' spring on the deflection from the new contact point, its damper on
        // the wheel's rate less the contact point's, give the grip's force.
        let carcass_force = carcass.preload_n
            - carcass.stiffness_n_m * (d - a)
            - carcass.damping_n_s_m * (v - (a - a0) / h);
        assert!((carcass_force - force).abs() < 1e-9, "{carcass_force}");
        assert!(a > a0, "it slides the way the wheel goes");
        // Without a damper, or without a step, the spring alone gives it.
        let spring_alone = d - (carcass.preload_n - force) / carcass.stiffness_n_m;
        let undamped = SlidingCarcass {
            damping_n_s_m: 0.0,
            ..carcass
        };
        assert!((sliding_contact_m(undamped, force, d, v, a0, h) - spring_alone).abs() < 1e-15);
        assert!((sliding_contact_m(carcass, force, d, v, a0, 0.0) - spring_alone).abs() < 1e-15);
    }
}
