//! What a semi-active damper can give, and the parts a semi-active law shares: a passive
//! spring (and its stop) in parallel with a damper whose damping a controller sets
//! between `c_min` and `c_max` each instant, within the damper's force limit.
//!
//! A damper's force opposes the relative velocity: `F_z = -c v_z` with `c >= 0`. Asked
//! for a force `F_d` (the controller's demand, on the child along the extension), the
//! damper gives
//!
//! ```text
//!     continuous:  c = clamp(-F_d / v_z, c_min, c_max)  when F_d v_z < 0,  else c_min
//!     on-off:      c = c_max                            when F_d v_z < 0,  else c_min
//!     F_z = clamp(-c v_z, -F_max, F_max)
//! ```
//!
//! (Karnopp, Crosby and Harwood 1974, "Vibration control using semi-active force
//! generators", J. Eng. Ind. 96: the damper follows the demand where it dissipates and
//! does its least where it would have to push.) Its tangent for the linear models is a
//! passive damping `tangent_c` the law states, the passive reference it is compared with.

use nalgebra::Vector3;

use super::{LawError, LawInput, LawOptions, LawOutput, SpringDamper, Tangent, diagonal};

/// A semi-active damper (see the module documentation).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SemiActiveDamper {
    /// The least damping, N s/m.
    pub c_min_n_s_m: f64,
    /// The most damping, N s/m.
    pub c_max_n_s_m: f64,
    /// The damper's force limit, N.
    pub force_max_n: f64,
    /// 1: on-off (c_min or c_max); 0: continuous.
    pub on_off: f64,
}

impl SemiActiveDamper {
    /// The damping it sets for a demand `demand_n` at the relative velocity `rate_m_s`,
    /// N s/m.
    pub fn damping_n_s_m(&self, demand_n: f64, rate_m_s: f64) -> f64 {
        if demand_n * rate_m_s >= 0.0 {
            return self.c_min_n_s_m;
        }
        if self.on_off != 0.0 {
            self.c_max_n_s_m
        } else {
            (-demand_n / rate_m_s).clamp(self.c_min_n_s_m, self.c_max_n_s_m)
        }
    }

    /// The force it gives on the child along the extension, N.
    pub fn force_n(&self, demand_n: f64, rate_m_s: f64) -> f64 {
        (-self.damping_n_s_m(demand_n, rate_m_s) * rate_m_s)
            .clamp(-self.force_max_n, self.force_max_n)
    }

    /// Its parameters' checks.
    pub fn check(&self) -> Result<(), LawError> {
        if self.c_min_n_s_m.is_nan()
            || self.c_min_n_s_m < 0.0
            || self.c_max_n_s_m.is_nan()
            || self.c_min_n_s_m > self.c_max_n_s_m
        {
            return Err(format!(
                "c_min = {} and c_max = {} N s/m: a damper's range needs 0 <= c_min <= c_max",
                self.c_min_n_s_m, self.c_max_n_s_m
            )
            .into());
        }
        if self.force_max_n.is_nan() || self.force_max_n <= 0.0 {
            return Err(format!("force_max_n = {} must be positive", self.force_max_n).into());
        }
        if self.on_off != 0.0 && self.on_off != 1.0 {
            return Err(format!("on_off = {} must be 0 (continuous) or 1", self.on_off).into());
        }
        Ok(())
    }
}

/// A semi-active law's parts: the passive spring beside the damper (its vertical damping
/// zero: the damper is the semi-active one), the damper, the controller's gain and the
/// passive damping the linear models take in its place.
#[derive(Debug, Clone, PartialEq)]
pub struct SemiActiveParts {
    /// The spring (rates, lateral and longitudinal dampings, stop).
    pub passive: SpringDamper,
    /// The semi-active damper along the extension.
    pub damper: SemiActiveDamper,
    /// The controller's gain (skyhook's `c_sky`, groundhook's `c_ground`), N s/m.
    pub gain_n_s_m: f64,
    /// The vertical damping the linear models use, N s/m.
    pub tangent_c_n_s_m: f64,
}

impl SemiActiveParts {
    /// A blank set (every parameter to be given or defaulted).
    pub fn blank() -> Self {
        SemiActiveParts {
            passive: SpringDamper::vertical(0.0, 0.0),
            damper: SemiActiveDamper {
                c_min_n_s_m: 0.0,
                c_max_n_s_m: 0.0,
                force_max_n: f64::INFINITY,
                on_off: 0.0,
            },
            gain_n_s_m: 0.0,
            tangent_c_n_s_m: 0.0,
        }
    }

    /// The checks of every part: the spring's are a spring-damper's.
    pub fn check(&self) -> Result<(), LawError> {
        self.damper.check()?;
        if self.gain_n_s_m < 0.0 || self.tangent_c_n_s_m < 0.0 {
            return Err("the gain and tangent_c are dampings: not negative".into());
        }
        <SpringDamper as super::Declared>::check(&self.passive)
    }

    /// The force with the damper following `demand_n`: the spring's, plus the damper's
    /// along the extension.
    pub fn evaluate(
        &self,
        x: &LawInput,
        preload: &Vector3<f64>,
        options: &LawOptions,
        demand_n: f64,
    ) -> LawOutput {
        let mut o = self.passive.evaluate_spring(x, preload, options);
        o.force.z += self.damper.force_n(demand_n, x.rate.z);
        o
    }

    /// The spring's rates and the passive dampings, the vertical one `tangent_c`.
    pub fn tangent(&self) -> Tangent {
        let mut c = self.passive.damping_n_s_m;
        c[2] = self.tangent_c_n_s_m;
        Tangent {
            stiffness: diagonal(self.passive.stiffness_n_m),
            damping: diagonal(c),
        }
    }
}

/// The parameters of a semi-active law `$law` (a struct with a `parts:
/// SemiActiveParts`), its gain named `$gain`.
#[macro_export]
macro_rules! semi_active_parameters {
    ($law:ty, $gain:literal, $gain_meaning:literal) => {
        $crate::law_parameters![$law;
            "k" [parts.passive.stiffness_n_m[2]] "vertical rate of the spring beside the damper" "N/m" = None,
            $gain [parts.gain_n_s_m] $gain_meaning "N s/m" = None,
            "c_min" [parts.damper.c_min_n_s_m] "the damper's least damping" "N s/m" = None,
            "c_max" [parts.damper.c_max_n_s_m] "the damper's most damping" "N s/m" = None,
            "on_off" [parts.damper.on_off] "1: on-off (c_min or c_max), 0: continuous" "" = Some(0.0),
            "force_max_n" [parts.damper.force_max_n] "the damper's force limit" "N" = Some(f64::INFINITY),
            "tangent_c" [parts.tangent_c_n_s_m] "the passive vertical damping the linear models use in its place" "N s/m" = None,
            "k_lateral" [parts.passive.stiffness_n_m[1]] "lateral rate" "N/m" = Some(0.0),
            "c_lateral" [parts.passive.damping_n_s_m[1]] "lateral damping (passive)" "N s/m" = Some(0.0),
            "k_longitudinal" [parts.passive.stiffness_n_m[0]] "longitudinal rate" "N/m" = Some(0.0),
            "c_longitudinal" [parts.passive.damping_n_s_m[0]] "longitudinal damping (passive)" "N s/m" = Some(0.0),
            "travel_m" [parts.passive.stop.travel_m] "travel to the bump stop each way" "m" = Some(f64::INFINITY),
            "stop_k" [parts.passive.stop.stiffness_n_m] "bump-stop rate" "N/m" = Some(0.0),
            "stop_progression_m" [parts.passive.stop.progression_m] "bump-stop progression" "m" = Some(0.01),
        ]
    };
}

/// The roles a semi-active law may take: where a passive spring-damper sits.
pub const SEMI_ACTIVE_ROLES: &[super::RoleUse] = &[
    super::RoleUse {
        role: crate::kinds::ElementRole::CabinMount,
        requires: &[],
    },
    super::RoleUse {
        role: crate::kinds::ElementRole::SeatSuspension,
        requires: &[],
    },
    super::RoleUse {
        role: crate::kinds::ElementRole::LeafSpring,
        requires: &[],
    },
    // A damper on its own (k = 0: it carries no load).
    super::RoleUse {
        role: crate::kinds::ElementRole::Damper,
        requires: &[],
    },
];

/// The declaration and physics of a semi-active law `$law` (a struct with `parts:
/// SemiActiveParts` and a `demand_n(&self, &LawInput) -> f64`): its name, summary, gain
/// parameter, the shared roles, checks and force.
#[macro_export]
macro_rules! semi_active_law {
    ($law:ident, $name:literal, $summary:literal, $gain:literal, $gain_meaning:literal) => {
        impl $crate::elements::Declared for $law {
            const NAME: &'static str = $name;
            const SUMMARY: &'static str = $summary;
            const PARAMETERS: &'static [$crate::elements::Parameter<Self>] =
                $crate::semi_active_parameters!($law, $gain, $gain_meaning);
            const ROLES: &'static [$crate::elements::RoleUse] =
                $crate::elements::semi_active::SEMI_ACTIVE_ROLES;

            fn blank() -> Self {
                $law {
                    parts: $crate::elements::semi_active::SemiActiveParts::blank(),
                }
            }

            fn check(&self) -> Result<(), $crate::elements::LawError> {
                self.parts.check()
            }

            // The spring's stop is given whole or not at all, as a spring-damper's.
            fn check_given(given: &dyn Fn(&str) -> bool) -> Result<(), $crate::elements::LawError> {
                <$crate::elements::SpringDamper as $crate::elements::Declared>::check_given(given)
            }
        }

        impl $crate::elements::ForceLaw for $law {
            fn evaluate(
                &self,
                x: &$crate::elements::LawInput,
                preload: &nalgebra::Vector3<f64>,
                options: &$crate::elements::LawOptions,
                _state: &mut [f64],
            ) -> $crate::elements::LawOutput {
                self.parts.evaluate(x, preload, options, self.demand_n(x))
            }

            fn tangent(&self, _preload: &nalgebra::Vector3<f64>) -> $crate::elements::Tangent {
                self.parts.tangent()
            }

            fn travel_m(&self) -> Option<f64> {
                self.parts.passive.travel_m()
            }

            fn stop(&self) -> Option<$crate::elements::ProgressiveStop> {
                self.parts.passive.stop()
            }

            fn carries_load(&self) -> bool {
                self.parts.passive.stiffness_n_m[2] > 0.0
            }

            fn is_linear(&self) -> bool {
                false
            }

            fn tangent_is_stand_in(&self) -> bool {
                true
            }
        }
    };
}
