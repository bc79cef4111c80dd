//! What watches a run: the one stability criterion of the explicit integrator (used to
//! refuse a step before the run and to say why a run diverged), the energy account and
//! its divergence monitor, a state that is not finite or has left the rig, a plate
//! command that is not a number.

use rapier3d_f64::prelude::*;

use super::MultibodyError;
use super::energy::EnergyAccount;
use super::simulation::Simulation;
use crate::excitation::PlateMotion;
use crate::vehicle::{PerPlate, Plates};

/// The largest stable step for a mode of angular frequency `omega_rad_s`, s. Symplectic
/// Euler is stable for `dt omega < 2`; truckride keeps a factor 2 of margin, `dt omega <= 1`,
/// for the model's fastest mode, a bump stop at its initial rate, and the diagnosis of a
/// divergence alike.
pub fn stable_step_s(omega_rad_s: f64) -> f64 {
    1.0 / omega_rad_s
}

impl Simulation {
    /// The energy account at the start of the last step, with `velocity` the bodies'
    /// velocities at that instant.
    pub(crate) fn energy(&self, velocity: &[(Vector, Vector)]) -> EnergyAccount {
        let g = self.model.gravity_m_s2;
        let s = &self.state;
        let (mut kinetic, mut gravity) = (0.0, 0.0);
        for &i in &self.model.dynamic {
            let b = &self.model.bodies[i];
            let (v, w) = velocity[i];
            let wl = s.now[i].rotation.inverse() * w;
            kinetic += 0.5 * b.mass_kg * v.length_squared()
                + 0.5 * wl.dot(self.world.inertia_local[i].body * wl);
            gravity += b.mass_kg * g * (s.now[i].com.z - self.designs[i].com.z);
        }
        EnergyAccount {
            kinetic_j: kinetic,
            gravity_j: gravity,
            stored_j: s.elements.iter().map(|n| n.stored_j).sum(),
            elastic_j: s.elements.iter().map(|n| n.elastic_j).sum(),
            input_work_j: s.input_work_j,
            dissipated_j: s.dissipated_j,
            initial_j: s.initial_energy_j,
        }
    }

    /// Why a run diverged, as far as the elements tell: the stops that are engaged with a
    /// rate too stiff for the step (by [`stable_step_s`]), and the force each FMU element
    /// last gave (a controller's force is the likeliest cause where there is one).
    pub(crate) fn diagnose(&self) -> String {
        let mut causes = Vec::new();
        for (k, e) in self.model.elements.iter().enumerate() {
            let Some(stop) = e.law.stop() else {
                continue;
            };
            let ext = self.state.elements[k].extension_m;
            let rate = stop.rate_n_m(ext);
            if rate <= 0.0 {
                continue;
            }
            let m = self.model.reduced_mass_kg(e);
            let k_el = e.law.vertical_tangent(e.preload.z).0;
            let limit = stable_step_s(((k_el + rate) / m).sqrt());
            if self.dt_s > limit {
                causes.push(format!(
                    "element '{}' is {:.1} mm into its bump stop, whose rate there ({rate:.3e} N/m) needs time_step_s <= {} s",
                    e.name,
                    1e3 * (ext.abs() - stop.travel_m),
                    crate::format::significant(limit, 4),
                ));
            }
        }
        let mut controllers: Vec<(f64, String)> = self
            .controlled
            .elements()
            .into_iter()
            .filter_map(|(name, fmu)| {
                let k = self.model.elements.iter().position(|e| e.name == name)?;
                let force = self.state.law_state[k].first().copied().unwrap_or(0.0);
                Some((
                    force.abs(),
                    format!(
                        "the fmu element '{name}' (FMU {fmu}) last gave force_n = {force:.4e} N"
                    ),
                ))
            })
            .collect();
        controllers.sort_by(|a, b| b.0.total_cmp(&a.0));
        causes.extend(controllers.into_iter().map(|(_, c)| c));
        if causes.is_empty() {
            String::new()
        } else {
            format!("; {}", causes.join("; "))
        }
    }

    /// The body with the most kinetic energy (where a divergence shows first).
    pub(crate) fn most_energetic(&self, velocity: &[(Vector, Vector)]) -> String {
        let m = &self.model;
        m.dynamic
            .iter()
            .max_by(|a, b| {
                let ke = |i: usize| m.bodies[i].mass_kg * velocity[i].0.length_squared();
                ke(**a).total_cmp(&ke(**b))
            })
            .map(|&i| m.bodies[i].name.clone())
            .unwrap_or_default()
    }

    /// Stops a run whose state is not finite or that has left the rig.
    pub(crate) fn check(&self, t: f64, vel: &[(Vector, Vector)]) -> Result<(), MultibodyError> {
        for &i in &self.model.dynamic {
            let b = &self.state.now[i];
            let d = &self.designs[i];
            let name = &self.model.bodies[i].name;
            let finite = b.origin.is_finite()
                && b.rotation.is_finite()
                && vel[i].0.is_finite()
                && vel[i].1.is_finite();
            if !finite {
                return Err(MultibodyError::Diverged {
                    time_s: t,
                    body: name.clone(),
                    what: "its state is not finite".to_string() + &self.diagnose(),
                });
            }
            let Some((max_m, max_rad)) = self.model.excursion_limits else {
                continue;
            };
            let moved = (b.origin - d.origin).length();
            // sin(angle / 2) is the norm of the quaternion's vector part.
            let r = b.rotation * d.rotation.inverse();
            let half_sin = (r.x * r.x + r.y * r.y + r.z * r.z).sqrt();
            if moved > max_m || half_sin > (0.5 * max_rad).sin() {
                let turned = 2.0 * half_sin.min(1.0).asin();
                return Err(MultibodyError::Diverged {
                    time_s: t,
                    body: name.clone(),
                    what: format!(
                        "it moved {moved:.2} m and turned {turned:.2} rad from its design pose{}",
                        self.diagnose()
                    ),
                });
            }
        }
        Ok(())
    }
}

/// Refuses a plate motion that is not finite (an excitation that produced NaN).
pub fn check_plates(
    names: &Plates,
    plates: &PerPlate<PlateMotion>,
    t: f64,
) -> Result<(), MultibodyError> {
    for p in names.iter() {
        let m = plates[p.index()];
        for value in [m.displacement_m, m.velocity_m_s] {
            if !value.is_finite() {
                return Err(MultibodyError::BadExcitation {
                    plate: names.name(p),
                    time_s: t,
                    value,
                });
            }
        }
    }
    Ok(())
}
