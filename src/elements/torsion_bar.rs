//! A torsion (anti-roll) bar between two bodies: a torque about the parent's x axis.
//!
//! With the twist `phi` of the child relative to the parent about x and its preload `P`:
//!
//! ```text
//!     T = P - k phi - c phi'        V = -P phi + k phi^2 / 2
//! ```

use nalgebra::Vector3;

use super::{ForceLaw, LawInput, LawOptions, LawOutput, Motion, Params, Spec, Tangent, diagonal};

const SPECS: [Spec; 2] = [
    ("k_roll", "torsional rate, N m/rad", None),
    ("c_roll", "torsional damping, N m s/rad", Some(0.0)),
];

/// A torsion bar (see the module documentation).
#[derive(Debug, Clone, PartialEq)]
pub struct TorsionBar {
    /// Torsional rate, N m/rad.
    pub stiffness_n_m_rad: f64,
    /// Torsional damping, N m s/rad.
    pub damping_n_m_s_rad: f64,
}

pub(super) fn parse(p: &Params) -> Result<Box<dyn ForceLaw>, String> {
    let v = p.read(&SPECS)?;
    Ok(Box::new(TorsionBar {
        stiffness_n_m_rad: v[0],
        damping_n_m_s_rad: v[1],
    }))
}

impl ForceLaw for TorsionBar {
    fn name(&self) -> &'static str {
        "torsion_bar"
    }

    fn specs(&self) -> &'static [Spec] {
        &SPECS
    }

    fn parameter_values(&self) -> Vec<f64> {
        vec![self.stiffness_n_m_rad, self.damping_n_m_s_rad]
    }

    fn parameter_slots(&mut self) -> Vec<&mut f64> {
        vec![&mut self.stiffness_n_m_rad, &mut self.damping_n_m_s_rad]
    }

    fn motion(&self) -> Motion {
        Motion::Torsion
    }

    fn evaluate(
        &self,
        x: &LawInput,
        preload: &Vector3<f64>,
        _options: &LawOptions,
        _state: &mut [f64],
    ) -> LawOutput {
        let phi = x.deflection.x;
        let torque = preload.x - self.stiffness_n_m_rad * phi - self.damping_n_m_s_rad * x.rate.x;
        LawOutput {
            force: Vector3::new(torque, 0.0, 0.0),
            stored_energy_j: -preload.x * phi + 0.5 * self.stiffness_n_m_rad * phi * phi,
            engaged: true,
        }
    }

    fn tangent(&self, _preload: &Vector3<f64>) -> Tangent {
        Tangent {
            stiffness: diagonal([self.stiffness_n_m_rad, 0.0, 0.0]),
            damping: diagonal([self.damping_n_m_s_rad, 0.0, 0.0]),
        }
    }
}
