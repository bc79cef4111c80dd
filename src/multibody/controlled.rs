//! The co-simulation slaves inside a simulation: one FMU instance per `fmu` element
//! (`crate::elements::FmuLaw`), part of the simulation's state, not of its model. Each
//! communication step the element's inputs at the step's start are set, the FMU steps
//! over the communication step, and its `force_n` is held in the law's state until the
//! next communication point.

use crate::elements::{ControllerInput, LawInput};
use crate::fmi::Instance;

use super::MultibodyError;
use super::parts::ElementModel;

/// One `fmu` element's instance and what it remembers between steps.
struct Slave {
    element: String,
    instance: Instance,
    inputs: Vec<(ControllerInput, u32)>,
    force_vr: u32,
    /// Physics steps per communication step.
    every: u64,
    /// The attachments' axial velocities at the last step's start (for the accelerations).
    previous_velocity: Option<(f64, f64)>,
    values: Vec<f64>,
    vrs: Vec<u32>,
}

/// The slaves of a simulation, by element.
#[derive(Default)]
pub(crate) struct Controlled {
    slaves: Vec<Option<Slave>>,
}

impl std::fmt::Debug for Controlled {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Controlled")
            .field("slaves", &self.slaves.iter().flatten().count())
            .finish()
    }
}

fn failed(element: &str, problem: impl std::fmt::Display) -> MultibodyError {
    MultibodyError::Controller {
        element: element.to_string(),
        problem: problem.to_string(),
    }
}

impl Controlled {
    /// Instantiates and initialises every `fmu` element's FMU at time 0 for a physics step
    /// `dt_s`; a communication step that is not a whole number of physics steps is
    /// refused.
    pub(crate) fn new(elements: &[ElementModel], dt_s: f64) -> Result<Self, MultibodyError> {
        let mut slaves = Vec::with_capacity(elements.len());
        for e in elements {
            let Some(c) = e.law.controller() else {
                slaves.push(None);
                continue;
            };
            let h = c.communication_step_s;
            let every = if h == 0.0 { 1.0 } else { (h / dt_s).round() };
            if h != 0.0 && (every < 1.0 || (every * dt_s - h).abs() > 1e-9 * h) {
                return Err(failed(
                    &e.name,
                    format!(
                        "communication_step_s = {h} s is not a whole number of physics steps ({dt_s} s)"
                    ),
                ));
            }
            let parameters: Vec<(u32, f64)> = c
                .binding
                .parameters
                .iter()
                .map(|(_, vr, v)| (*vr, *v))
                .collect();
            let instance = Instance::new(&c.binding.fmu, &e.name, &parameters, 0.0)
                .map_err(|err| failed(&e.name, err))?;
            let inputs = c.binding.inputs.clone();
            slaves.push(Some(Slave {
                element: e.name.clone(),
                instance,
                vrs: inputs.iter().map(|i| i.1).collect(),
                values: vec![0.0; inputs.len()],
                inputs,
                force_vr: c.binding.force_vr,
                every: every as u64,
                previous_velocity: None,
            }));
        }
        Ok(Controlled { slaves })
    }

    /// Whether there is any slave.
    pub(crate) fn any(&self) -> bool {
        self.slaves.iter().any(Option::is_some)
    }

    /// At the start of physics step `step` (time `step * dt_s`), element `k`'s state `x`:
    /// at a communication point its FMU is given its inputs and steps, and its force is
    /// put in `held[0]`; in between the force is held.
    pub(crate) fn exchange(
        &mut self,
        k: usize,
        step: u64,
        dt_s: f64,
        x: &LawInput,
        held: &mut [f64],
    ) -> Result<(), MultibodyError> {
        let Some(Some(s)) = self.slaves.get_mut(k) else {
            return Ok(());
        };
        let (child_v, parent_v) = (x.child_velocity.z, x.parent_velocity.z);
        let (child_a, parent_a) = match s.previous_velocity {
            Some((c, p)) => ((child_v - c) / dt_s, (parent_v - p) / dt_s),
            None => (0.0, 0.0),
        };
        s.previous_velocity = Some((child_v, parent_v));
        if !step.is_multiple_of(s.every) {
            return Ok(());
        }
        let t = step as f64 * dt_s;
        for (value, (input, _)) in s.values.iter_mut().zip(&s.inputs) {
            *value = match input {
                ControllerInput::Time => t,
                ControllerInput::Deflection => x.deflection.z,
                ControllerInput::Rate => x.rate.z,
                ControllerInput::ParentVelocity => parent_v,
                ControllerInput::ChildVelocity => child_v,
                ControllerInput::ParentAcceleration => parent_a,
                ControllerInput::ChildAcceleration => child_a,
            };
        }
        let element = &s.element;
        s.instance
            .set_reals(&s.vrs, &s.values)
            .map_err(|e| failed(element, e))?;
        s.instance
            .do_step(t, s.every as f64 * dt_s)
            .map_err(|e| failed(element, e))?;
        let mut force = [0.0];
        s.instance
            .get_reals(&[s.force_vr], &mut force)
            .map_err(|e| failed(element, e))?;
        if !force[0].is_finite() {
            return Err(failed(
                element,
                format!(
                    "FMU {} gave force_n = {} at t = {t} s",
                    s.instance.fmu().path.display(),
                    force[0]
                ),
            ));
        }
        held[0] = force[0];
        Ok(())
    }
}
