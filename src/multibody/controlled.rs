//! The co-simulation slaves inside a simulation: one FMU instance per `fmu` element
//! (`crate::elements::FmuLaw`), part of the simulation's state, not of its model. Each
//! communication step the element's inputs at the step's start are set, the FMU steps
//! over the communication step, and its `force_n` is held in the law's state until the
//! next communication point.
//!
//! An FMU is stepped once from each communication point. A simulation that takes a step
//! again from the same point (a co-simulation's outputs previewed, then the step taken
//! for good) finds the FMU already stepped with the same inputs and takes its answer
//! again; with other inputs it would need the FMU set back, which is refused with the
//! element named. A rollback of the whole simulation ([`Controlled::save`]) takes each
//! FMU's own state, where its FMU can give it.

use std::sync::Arc;

use crate::elements::{ControllerInput, LawInput};
use crate::fmi::{FmuState, Instance};

use super::MultibodyError;
use super::parts::ElementModel;

/// The most inputs an FMU is given (one of each [`ControllerInput`]).
const MOST_INPUTS: usize = ControllerInput::ALL.len();

/// The last time an element's FMU was stepped: from which physics step, with which
/// inputs, and the force it gave.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Stepped {
    step: u64,
    inputs: [f64; MOST_INPUTS],
    force_n: f64,
}

/// One `fmu` element's instance and what it remembers between steps.
struct Slave {
    element: String,
    instance: Instance,
    inputs: Vec<(ControllerInput, u32)>,
    force_vr: u32,
    /// Physics steps per communication step.
    every: u64,
    vrs: Vec<u32>,
    /// The FMU's last step (what its own state now follows).
    stepped: Option<Stepped>,
}

/// The slaves of a simulation, by element.
#[derive(Default)]
pub(crate) struct Controlled {
    slaves: Vec<Option<Slave>>,
}

/// The FMUs' own states and their last steps, for a rollback of the simulation that holds
/// them: each element's state shared, so that a snapshot can be copied.
#[derive(Debug, Clone, Default)]
pub(crate) struct ControlledSaved {
    slaves: Vec<Option<(Arc<FmuState>, Option<Stepped>)>>,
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
            let every = steps_per_communication(c.communication_step_s, dt_s)
                .map_err(|problem| failed(&e.name, problem))?;
            let parameters: Vec<(u32, f64)> = c
                .binding
                .parameters
                .iter()
                .map(|(_, vr, v)| (*vr, *v))
                .collect();
            let instance = Instance::new(&c.binding.fmu, &e.name, &parameters, 0.0, c.timeout_s)
                .map_err(|err| failed(&e.name, err))?;
            let inputs = c.binding.inputs.clone();
            slaves.push(Some(Slave {
                element: e.name.clone(),
                instance,
                vrs: inputs.iter().map(|i| i.1).collect(),
                inputs,
                force_vr: c.binding.force_vr,
                every,
                stepped: None,
            }));
        }
        Ok(Controlled { slaves })
    }

    /// Whether there is any slave.
    pub(crate) fn any(&self) -> bool {
        self.slaves.iter().any(Option::is_some)
    }

    /// Every FMU's own state and last step, for [`Controlled::restore`]; refused, naming
    /// the element and its FMU, when an FMU cannot give its state.
    pub(crate) fn save(&mut self) -> Result<ControlledSaved, MultibodyError> {
        let mut out = Vec::with_capacity(self.slaves.len());
        for s in &mut self.slaves {
            out.push(match s {
                None => None,
                Some(s) => {
                    let state = s.instance.state().map_err(|e| failed(&s.element, e))?;
                    Some((Arc::new(state), s.stepped))
                }
            });
        }
        Ok(ControlledSaved { slaves: out })
    }

    /// Puts every FMU back to its saved state; a save of another simulation's FMUs is
    /// refused.
    pub(crate) fn restore(&mut self, saved: &ControlledSaved) -> Result<(), MultibodyError> {
        if saved.slaves.len() != self.slaves.len() {
            return Err(MultibodyError::BadArgument(
                "the snapshot's fmu elements are not this simulation's".into(),
            ));
        }
        for (s, saved) in self.slaves.iter_mut().zip(&saved.slaves) {
            match (s, saved) {
                (None, None) => {}
                (Some(s), Some((state, stepped))) => {
                    s.instance
                        .set_state(state)
                        .map_err(|e| failed(&s.element, e))?;
                    s.stepped = *stepped;
                }
                _ => {
                    return Err(MultibodyError::BadArgument(
                        "the snapshot's fmu elements are not this simulation's".into(),
                    ));
                }
            }
        }
        Ok(())
    }

    /// At the start of physics step `step` (time `step * dt_s`), element `k`'s state `x`:
    /// at a communication point its FMU is given its inputs and steps, and its force is
    /// put in `held[0]`; in between the force is held. `held[1..4]` keep the attachments'
    /// velocities for the accelerations.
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
        let (child_a, parent_a) = if held[3] != 0.0 {
            ((child_v - held[1]) / dt_s, (parent_v - held[2]) / dt_s)
        } else {
            (0.0, 0.0)
        };
        held[1] = child_v;
        held[2] = parent_v;
        held[3] = 1.0;
        if !step.is_multiple_of(s.every) {
            return Ok(());
        }
        let t = step as f64 * dt_s;
        let mut values = [0.0; MOST_INPUTS];
        for (value, (input, _)) in values.iter_mut().zip(&s.inputs) {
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
        if let Some(last) = s.stepped
            && last.step >= step
        {
            if last.step == step && last.inputs == values {
                held[0] = last.force_n;
                return Ok(());
            }
            return Err(failed(
                element,
                format!(
                    "FMU {} was already stepped from t = {} s{}, and it is not set back: a step from t = {t} s {} needs a rollback its FMU {}",
                    s.instance.fmu().path.display(),
                    last.step as f64 * dt_s,
                    if last.step == step {
                        " with other inputs"
                    } else {
                        ""
                    },
                    if last.step == step {
                        "with these inputs"
                    } else {
                        "again"
                    },
                    if s.instance.can_get_and_set_state() {
                        "can give only with the simulation's snapshot (FMI get and set state)"
                    } else {
                        "cannot give (it does not declare canGetAndSetFMUstate)"
                    }
                ),
            ));
        }
        let n = s.inputs.len();
        let force = s
            .instance
            .exchange(&s.vrs, &values[..n], t, s.every as f64 * dt_s, s.force_vr)
            .map_err(|e| failed(element, e))?;
        if !force.is_finite() {
            return Err(failed(
                element,
                format!(
                    "FMU {} gave force_n = {force} at t = {t} s",
                    s.instance.fmu().path.display(),
                ),
            ));
        }
        s.stepped = Some(Stepped {
            step,
            inputs: values,
            force_n: force,
        });
        held[0] = force;
        Ok(())
    }

    /// Each element with an FMU and its FMU's file, for messages.
    pub(crate) fn elements(&self) -> Vec<(String, String)> {
        self.slaves
            .iter()
            .flatten()
            .map(|s| (s.element.clone(), s.instance.fmu().label()))
            .collect()
    }
}

/// Checks a truck's `fmu` elements against a run of `duration_s` at physics step `dt_s`
/// before it starts: each communication step a whole number of physics steps and no
/// longer than the run; with `instantiate`, each FMU instantiated and initialised once
/// (a run whose models do not step the FMUs, the half truck's, meets the errors the 3D
/// run would).
pub fn check_controllers(
    truck: &crate::vehicle::Truck,
    dt_s: f64,
    duration_s: f64,
    instantiate: bool,
) -> Result<(), MultibodyError> {
    for e in &truck.elements {
        let Some(c) = e.law.controller() else {
            continue;
        };
        steps_per_communication(c.communication_step_s, dt_s).map_err(|p| failed(&e.name, p))?;
        if c.communication_step_s > duration_s {
            return Err(failed(
                &e.name,
                format!(
                    "communication_step_s = {} s is longer than the run ({duration_s} s): its FMU would be stepped once and its force held throughout",
                    c.communication_step_s
                ),
            ));
        }
        if instantiate {
            let parameters: Vec<(u32, f64)> = c
                .binding
                .parameters
                .iter()
                .map(|(_, vr, v)| (*vr, *v))
                .collect();
            Instance::new(&c.binding.fmu, &e.name, &parameters, 0.0, c.timeout_s)
                .map_err(|err| failed(&e.name, err))?;
        }
    }
    Ok(())
}

/// Physics steps of `dt_s` in a communication step of `step_s` (0: the physics step);
/// why not, when it is not a whole number of them.
pub(crate) fn steps_per_communication(step_s: f64, dt_s: f64) -> Result<u64, String> {
    if step_s == 0.0 {
        return Ok(1);
    }
    let every = (step_s / dt_s).round();
    if every < 1.0 || (every * dt_s - step_s).abs() > 1e-9 * step_s {
        return Err(format!(
            "communication_step_s = {step_s} s is not a whole number of physics steps ({dt_s} s)"
        ));
    }
    Ok(every as u64)
}
