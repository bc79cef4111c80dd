//! A linear spring-damper (bushing) in three axes, with an optional progressive bump stop
//! along its extension: a leaf spring with its damper, a cabin mount, a seat suspension,
//! a locator (horizontal rates only).
//!
//! In the element's axes (`x`, `y`, extension `z`), with the static preload `P`:
//!
//! ```text
//!     F = P - K d - C v + F_stop(d_z) e_z        K = diag(k_x, k_y, k_z), C = diag(c_x, c_y, c_z)
//!     V = -P . d + d^T K d / 2 + V_stop(d_z)
//! ```
//!
//! The tangent at the design geometry is `K`, `C` (the stop acts only past its travel).

use nalgebra::Vector3;

use super::{
    ForceLaw, LawInput, LawOptions, LawOutput, Params, ProgressiveStop, Spec, Tangent, diagonal,
};

const SPECS: [Spec; 9] = [
    ("k", "vertical rate, N/m", Some(0.0)),
    ("c", "vertical damping, N s/m", Some(0.0)),
    ("k_lateral", "lateral rate, N/m", Some(0.0)),
    ("c_lateral", "lateral damping, N s/m", Some(0.0)),
    ("k_longitudinal", "longitudinal rate, N/m", Some(0.0)),
    ("c_longitudinal", "longitudinal damping, N s/m", Some(0.0)),
    (
        "travel_m",
        "travel to the bump stop each way, m",
        Some(f64::INFINITY),
    ),
    ("stop_k", "bump-stop rate, N/m", Some(0.0)),
    ("stop_progression_m", "bump-stop progression, m", Some(0.01)),
];

/// A linear spring-damper with an optional stop (see the module documentation).
#[derive(Debug, Clone, PartialEq)]
pub struct SpringDamper {
    /// Rates along x, y and the extension, N/m.
    pub stiffness_n_m: [f64; 3],
    /// Dampings along x, y and the extension, N s/m.
    pub damping_n_s_m: [f64; 3],
    /// The bump stop (its travel infinite when there is none).
    pub stop: ProgressiveStop,
}

impl SpringDamper {
    /// A spring-damper along the extension only.
    pub fn vertical(k_n_m: f64, c_n_s_m: f64) -> Self {
        SpringDamper {
            stiffness_n_m: [0.0, 0.0, k_n_m],
            damping_n_s_m: [0.0, 0.0, c_n_s_m],
            stop: ProgressiveStop {
                travel_m: f64::INFINITY,
                stiffness_n_m: 0.0,
                progression_m: 0.01,
            },
        }
    }

    fn has_stop(&self) -> bool {
        self.stop.travel_m.is_finite() && self.stop.stiffness_n_m > 0.0
    }
}

pub(super) fn parse(p: &Params) -> Result<Box<dyn ForceLaw>, String> {
    let v = p.read(&SPECS)?;
    if p.has("travel_m") != p.has("stop_k") {
        return Err(
            "a bump stop needs both 'travel_m' (where it starts) and 'stop_k' (its rate)".into(),
        );
    }
    let law = SpringDamper {
        stiffness_n_m: [v[4], v[2], v[0]],
        damping_n_s_m: [v[5], v[3], v[1]],
        stop: ProgressiveStop {
            travel_m: v[6],
            stiffness_n_m: v[7],
            progression_m: v[8],
        },
    };
    law.check()?;
    Ok(Box::new(law))
}

impl ForceLaw for SpringDamper {
    fn name(&self) -> &'static str {
        "spring_damper"
    }

    fn specs(&self) -> &'static [Spec] {
        &SPECS
    }

    fn parameter_values(&self) -> Vec<f64> {
        vec![
            self.stiffness_n_m[2],
            self.damping_n_s_m[2],
            self.stiffness_n_m[1],
            self.damping_n_s_m[1],
            self.stiffness_n_m[0],
            self.damping_n_s_m[0],
            self.stop.travel_m,
            self.stop.stiffness_n_m,
            self.stop.progression_m,
        ]
    }

    fn parameter_slots(&mut self) -> Vec<&mut f64> {
        let [kx, ky, kz] = &mut self.stiffness_n_m;
        let [cx, cy, cz] = &mut self.damping_n_s_m;
        let s = &mut self.stop;
        vec![
            kz,
            cz,
            ky,
            cy,
            kx,
            cx,
            &mut s.travel_m,
            &mut s.stiffness_n_m,
            &mut s.progression_m,
        ]
    }

    fn check(&self) -> Result<(), String> {
        if self.stop.progression_m <= 0.0 {
            return Err(format!(
                "stop_progression_m = {} must be positive",
                self.stop.progression_m
            ));
        }
        Ok(())
    }

    fn evaluate(
        &self,
        x: &LawInput,
        preload: &Vector3<f64>,
        options: &LawOptions,
        _state: &mut [f64],
    ) -> LawOutput {
        let k = Vector3::from(self.stiffness_n_m);
        let c = Vector3::from(self.damping_n_s_m);
        let d = x.deflection;
        let mut force = preload - k.component_mul(&d) - c.component_mul(&x.rate);
        let mut energy = -preload.dot(&d) + 0.5 * k.component_mul(&d).dot(&d);
        if options.stops && self.has_stop() {
            force.z += self.stop.force_n(d.z);
            energy += self.stop.energy_j(d.z);
        }
        LawOutput {
            force,
            stored_energy_j: energy,
            engaged: true,
        }
    }

    fn tangent(&self, _preload: &Vector3<f64>) -> Tangent {
        Tangent {
            stiffness: diagonal(self.stiffness_n_m),
            damping: diagonal(self.damping_n_s_m),
        }
    }

    fn travel_m(&self) -> Option<f64> {
        self.stop.travel_m.is_finite().then_some(self.stop.travel_m)
    }

    fn stop(&self) -> Option<ProgressiveStop> {
        self.has_stop().then_some(self.stop)
    }
}
