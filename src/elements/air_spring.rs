//! An air spring (rolling-lobe bellows) levelled to its ride height: a gas column of
//! effective area `A` and volume `V0` at the design height, whose pressure the levelling
//! valve sets so that it carries its static load there, compressed and expanded
//! polytropically in ride (Quaglia and Sorli, *Air Suspension Dimensional Analysis and
//! Design*, Proc. AVEC 2000: `p V^n` constant, `n` between 1 (slow, isothermal) and 1.4
//! (fast, adiabatic); about 1.3 at ride frequencies). The bellows' own lateral and
//! fore-aft rates act across it. The effective area is taken constant (a straight piston).
//!
//! With `P_z` the static load along the extension, `p0 = p_atm + max(P_z, 0) / A` the
//! absolute pressure at the design height, and the extension `d_z`:
//!
//! ```text
//!     V = V0 + A d_z,      p = p0 (V0 / V)^n
//!     F_z = (p - p_atm) A,             F_x,y = -k_x,y d_x,y
//!     K_z = -dF_z/dd_z = n p A^2 / V   (at the design height: n p0 A^2 / V0)
//!     V_e = -int_0^d F_z ds + (k_x d_x^2 + k_y d_y^2) / 2
//!         = -p0 V0^n ((V0 + A d)^(1-n) - V0^(1-n)) / (1 - n) + p_atm A d + ...
//! ```
//!
//! The rate grows with the load (a levelled air spring keeps its natural frequency as
//! the load changes, which is why cabs and seats use them), so its tangent depends on the
//! preload; the linear models take it at the static load.
//!
//! A designer often chooses the rate rather than the volume (a design scenario's `k6`, a
//! seat's `k7`): given `k`, the volume is the one that gives that rate at the spring's
//! static load, `V0 = n p0 A^2 / k` (the air spring a supplier would pick for it), and the
//! gas law above is unchanged. A module with a damper inside the bellows (the cab and seat
//! air-spring dampers trucks use) adds `F_z -= c v_z`, `C_z = c`. The gas volume is kept above
//! 5 % of `V0` (beyond, the bellows would be flat: a bump stop belongs there).

use nalgebra::{Matrix3, Vector3};

use super::{
    Declared, ForceLaw, LawError, LawInput, LawOptions, LawOutput, Parameter, RoleUse, Tangent,
};
use crate::kinds::ElementRole;

/// Standard atmosphere, Pa.
pub const ATMOSPHERE_PA: f64 = 101_325.0;
/// Smallest gas volume, as a fraction of the design volume.
const MIN_VOLUME_FRACTION: f64 = 0.05;

/// A levelled air spring (see the module documentation).
#[derive(Debug, Clone, PartialEq)]
pub struct AirSpring {
    /// `A`, m^2.
    pub effective_area_m2: f64,
    /// `V0`, m^3; zero when the volume follows from `rate_n_m`.
    pub volume_m3: f64,
    /// The rate at the design height under the static load, N/m; zero when the volume is
    /// given.
    pub design_rate_n_m: f64,
    /// Damping of the module's damper along the extension, N s/m.
    pub damping_n_s_m: f64,
    /// `n`.
    pub polytropic_index: f64,
    /// `p_atm`, Pa.
    pub atmosphere_pa: f64,
    /// Lateral rate, N/m.
    pub k_lateral_n_m: f64,
    /// Fore-aft rate, N/m.
    pub k_longitudinal_n_m: f64,
}

impl AirSpring {
    /// The absolute pressure at the design height that carries `load_n`, Pa.
    pub fn design_pressure_pa(&self, load_n: f64) -> f64 {
        self.atmosphere_pa + load_n.max(0.0) / self.effective_area_m2
    }

    /// The gas volume at the design height carrying `load_n`, m^3: the given one, or the
    /// one that gives the design rate (`V0 = n p0 A^2 / k`).
    pub fn design_volume_m3(&self, load_n: f64) -> f64 {
        if self.design_rate_n_m > 0.0 {
            self.polytropic_index * self.design_pressure_pa(load_n) * self.effective_area_m2.powi(2)
                / self.design_rate_n_m
        } else {
            self.volume_m3
        }
    }

    fn volume_at(&self, v0: f64, d: f64) -> f64 {
        (v0 + self.effective_area_m2 * d).max(MIN_VOLUME_FRACTION * v0)
    }

    /// The force along the extension at extension `d`, carrying `load_n` at the design
    /// height, N (positive pushes the attachment points apart).
    pub fn force_n(&self, load_n: f64, d: f64) -> f64 {
        let p0 = self.design_pressure_pa(load_n);
        let v0 = self.design_volume_m3(load_n);
        let p = p0 * (v0 / self.volume_at(v0, d)).powf(self.polytropic_index);
        (p - self.atmosphere_pa) * self.effective_area_m2
    }

    /// The rate along the extension at the design height, carrying `load_n`, N/m.
    pub fn rate_n_m(&self, load_n: f64) -> f64 {
        self.polytropic_index * self.design_pressure_pa(load_n) * self.effective_area_m2.powi(2)
            / self.design_volume_m3(load_n)
    }

    /// `-int_0^d F_z ds`, J.
    fn energy_j(&self, load_n: f64, d: f64) -> f64 {
        let (a, v0, n) = (
            self.effective_area_m2,
            self.design_volume_m3(load_n),
            self.polytropic_index,
        );
        let p0 = self.design_pressure_pa(load_n);
        let v = v0 + a * d;
        let gas = if (n - 1.0).abs() < 1e-12 {
            p0 * v0 * (v / v0).ln()
        } else {
            p0 * v0.powf(n) * (v.powf(1.0 - n) - v0.powf(1.0 - n)) / (1.0 - n)
        };
        -gas + self.atmosphere_pa * a * d
    }
}

impl Declared for AirSpring {
    const NAME: &'static str = "air_spring";
    const SUMMARY: &'static str = "levelled: `p0 = p_atm + P_z / A`, `p = p0 (V0 / (V0 + A d_z))^n`, `F_z = (p - p_atm) A - c v_z`; rate `n p0 A^2 / V0` at its static load (the half truck iterates its equilibrium with it); given its rate `k` instead of its volume (one of the two), `V0 = n p0 A^2 / k` (the spring a supplier would pick; a scenario's k6 sets it); `c` a damper in the module";
    const PARAMETERS: &'static [Parameter<Self>] = crate::law_parameters![AirSpring;
        "effective_area_m2" [effective_area_m2] "effective area" "m^2" = None,
        "volume_m3" [volume_m3] "gas volume at the design height" "m^3" note "(0: the one that gives rate k)" = Some(0.0),
        "k" [design_rate_n_m] "rate at the design height under the static load" "N/m" note "(0: from volume_m3)" = Some(0.0),
        "c" [damping_n_s_m] "damping of a damper in the module" "N s/m" = Some(0.0),
        "polytropic_index" [polytropic_index] "polytropic index n of p V^n (1 isothermal, 1.4 adiabatic)" "" = Some(1.3),
        "atmosphere_pa" [atmosphere_pa] "ambient pressure" "Pa" = Some(ATMOSPHERE_PA),
        "k_lateral" [k_lateral_n_m] "bellows lateral rate" "N/m" = Some(0.0),
        "k_longitudinal" [k_longitudinal_n_m] "bellows fore-aft rate" "N/m" = Some(0.0),
    ];
    const ROLES: &'static [RoleUse] = &[
        RoleUse { role: ElementRole::LeafSpring, requires: &["effective_area_m2"] },
        RoleUse { role: ElementRole::SeatSuspension, requires: &["effective_area_m2"] },
        RoleUse { role: ElementRole::CabinMount, requires: &["effective_area_m2"] },
    ];

    fn blank() -> Self {
        AirSpring {
            effective_area_m2: 0.0,
            volume_m3: 0.0,
            design_rate_n_m: 0.0,
            damping_n_s_m: 0.0,
            polytropic_index: 1.3,
            atmosphere_pa: ATMOSPHERE_PA,
            k_lateral_n_m: 0.0,
            k_longitudinal_n_m: 0.0,
        }
    }

    /// Setting the rate makes the volume follow it, and the other way round.
    fn after_set(&mut self, field: &str, value: f64) {
        match field {
            "k" if value > 0.0 => self.volume_m3 = 0.0,
            "volume_m3" if value > 0.0 => self.design_rate_n_m = 0.0,
            _ => {}
        }
    }

    fn check(&self) -> Result<(), LawError> {
        if self.effective_area_m2 <= 0.0 {
            return Err("an air spring needs a positive effective_area_m2".into());
        }
        let (volume, rate) = (self.volume_m3, self.design_rate_n_m);
        if (volume > 0.0) == (rate > 0.0) {
            return Err(format!(
                "an air spring needs either its gas volume (volume_m3) or its rate (k), not {}",
                if volume > 0.0 { "both" } else { "neither" }
            ).into());
        }
        let n = self.polytropic_index;
        if !(1.0..=1.4).contains(&n) {
            return Err(format!(
                "polytropic_index = {n}: between 1 (isothermal) and 1.4 (adiabatic air)"
            ).into());
        }
        Ok(())
    }
}

impl ForceLaw for AirSpring {
    fn evaluate(
        &self,
        x: &LawInput,
        preload: &Vector3<f64>,
        _options: &LawOptions,
        _state: &mut [f64],
    ) -> LawOutput {
        let d = x.deflection;
        let force = Vector3::new(
            preload.x - self.k_longitudinal_n_m * d.x,
            preload.y - self.k_lateral_n_m * d.y,
            self.force_n(preload.z, d.z) - self.damping_n_s_m * x.rate.z,
        );
        let energy = -preload.x * d.x - preload.y * d.y
            + 0.5 * (self.k_longitudinal_n_m * d.x * d.x + self.k_lateral_n_m * d.y * d.y)
            + self.energy_j(preload.z, d.z);
        LawOutput {
            force,
            stored_energy_j: energy,
            engaged: true,
        }
    }

    fn tangent(&self, preload: &Vector3<f64>) -> Tangent {
        Tangent {
            stiffness: Matrix3::from_diagonal(&Vector3::new(
                self.k_longitudinal_n_m,
                self.k_lateral_n_m,
                self.rate_n_m(preload.z),
            )),
            damping: Matrix3::from_diagonal(&Vector3::new(0.0, 0.0, self.damping_n_s_m)),
        }
    }

    fn is_linear(&self) -> bool {
        false
    }
}
