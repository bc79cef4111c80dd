//! A tyre on its plate: a vertical spring-damper that pushes but cannot pull, and
//! horizontal rates (lateral, and the rig's fore-aft restraint) while it touches.
//!
//! Along the extension (`z`, plate to axle) with the static wheel load `P` (> 0):
//!
//! ```text
//!     F_z = max(0, P - k d_z - c v_z)        on the plate while P - k d_z > 0 (the gap closed)
//!     F_x,y = -k_x,y d_x,y - c_x,y v_x,y      while it carries load; 0 off the plate
//!     V = -P d_z + k d_z^2 / 2 + (k_x d_x^2 + k_y d_y^2) / 2      on the plate
//!     V = -P^2 / (2 k)                                           off it (no spring force)
//! ```
//!
//! With lift-off off (`LawOptions::one_sided` false) it is bilateral. The tangent at the
//! design geometry is its rates and dampings (it carries its static load there).

use nalgebra::Vector3;

use super::{
    Field, ForceLaw, LawInput, LawOptions, LawOutput, Motion, Params, Spec, Tangent, diagonal,
    fields, set_field,
};

const SPECS: [Spec; 6] = [
    ("k", "vertical rate, N/m", None),
    ("c", "vertical damping, N s/m", None),
    ("k_lateral", "lateral rate, N/m", Some(0.0)),
    ("c_lateral", "lateral damping, N s/m", Some(0.0)),
    (
        "k_longitudinal",
        "longitudinal rate (the rig's restraint), N/m",
        Some(0.0),
    ),
    ("c_longitudinal", "longitudinal damping, N s/m", Some(0.0)),
];

/// A one-sided tyre (see the module documentation).
#[derive(Debug, Clone, PartialEq)]
pub struct Tyre {
    /// Rates along x, y and the extension, N/m.
    pub stiffness_n_m: [f64; 3],
    /// Dampings along x, y and the extension, N s/m.
    pub damping_n_s_m: [f64; 3],
}

pub(super) fn parse(p: &Params) -> Result<Box<dyn ForceLaw>, String> {
    let v = p.read(&SPECS)?;
    Ok(Box::new(Tyre {
        stiffness_n_m: [v[4], v[2], v[0]],
        damping_n_s_m: [v[5], v[3], v[1]],
    }))
}

impl ForceLaw for Tyre {
    fn name(&self) -> &'static str {
        "tyre"
    }

    fn motion(&self) -> Motion {
        Motion::Translation
    }

    fn fields(&self) -> Vec<Field> {
        let (k, c) = (self.stiffness_n_m, self.damping_n_s_m);
        fields(&SPECS, &[k[2], c[2], k[1], c[1], k[0], c[0]])
    }

    fn set(&mut self, field: &str, value: f64) -> Result<(), String> {
        let [kx, ky, kz] = &mut self.stiffness_n_m;
        let [cx, cy, cz] = &mut self.damping_n_s_m;
        set_field("tyre", &SPECS, &mut [kz, cz, ky, cy, kx, cx], field, value)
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
        if engaged {
            LawOutput {
                force: bilateral,
                stored_energy_j: on_plate_energy,
                engaged,
            }
        } else {
            let energy = if spring > 0.0 {
                // Touching, but the damper pulls it off: only the vertical spring stores.
                -preload.z * d.z + 0.5 * k.z * d.z * d.z
            } else if k.z > 0.0 {
                -0.5 * preload.z * preload.z / k.z
            } else {
                0.0
            };
            LawOutput {
                force: Vector3::zeros(),
                stored_energy_j: energy,
                engaged: false,
            }
        }
    }

    fn tangent(&self, _preload: &Vector3<f64>) -> Tangent {
        Tangent {
            stiffness: diagonal(self.stiffness_n_m),
            damping: diagonal(self.damping_n_s_m),
        }
    }

    fn clone_box(&self) -> Box<dyn ForceLaw> {
        Box::new(self.clone())
    }
}
