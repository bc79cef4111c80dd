//! One instance of the truck in a co-simulation: its lifecycle as FMI asks (instantiated,
//! initialising, stepping, terminated), its values by reference, its communication steps
//! in whole physics steps with the inputs held, and its state for rollback. The FMU's C
//! functions are a thin shell over it; so is any other master written in Rust.

use std::path::{Path, PathBuf};

use super::build::{layout, simulation, whole_steps};
use super::config::CoSimConfig;
use super::recording::{Context, Take};
use super::running::Running;
use super::variables::{Causality, Kind, Role, Variables};
use super::{CoSimError, model_description};
use crate::excitation::PlateMotion;
use crate::multibody::{NonlinearEffects, Snapshot};
use crate::vehicle::{Description, MAX_PLATES, Override, PerPlate};

/// Where an instance is in FMI's lifecycle.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Phase {
    /// Parameters may be set.
    Instantiated,
    /// Parameters and inputs may be set; outputs are those of the start.
    Initialising,
    /// Communication steps are taken.
    Stepping,
    /// Terminated: values may be read, nothing more taken.
    Terminated,
    /// A step failed: values may be read, the instance reset or freed.
    Failed,
}

/// A value of a variable.
#[derive(Debug, Clone, PartialEq)]
enum Value {
    Real(f64),
    Boolean(bool),
    Text(String),
}

impl Value {
    /// As a message shows it.
    fn text(&self) -> String {
        match self {
            Value::Real(x) => format!("{x}"),
            Value::Boolean(b) => format!("{b}"),
            Value::Text(t) => format!("\"{t}\""),
        }
    }
}

/// The truck as a co-simulation slave.
pub struct Instance {
    config: CoSimConfig,
    description: Description,
    variables: Variables,
    values: Vec<Value>,
    phase: Phase,
    start_time_s: f64,
    /// The experiment's stop time, if the master gave one, s.
    stop_time_s: Option<f64>,
    running: Option<Running>,
    warnings: Vec<String>,
}

/// What [`Instance::state`] saves: the simulation and every value.
#[derive(Debug, Clone)]
pub struct InstanceState {
    snapshot: Snapshot,
    values: Vec<Value>,
    outputs: Vec<f64>,
    current: bool,
    time_s: f64,
    phase: Phase,
    /// The recording's samples when it was taken.
    recorded: usize,
}

impl Instance {
    /// Reads the truck in `resources` (its `truckride.toml` and the files beside it).
    pub fn instantiate(resources: &Path) -> Result<Self, CoSimError> {
        let config = CoSimConfig::load(resources)?;
        let description = config.description(resources)?;
        let (variables, truck) = layout(&config, &description)?;
        let values = start_values(&variables);
        let mut warnings: Vec<String> = description.warnings().to_vec();
        warnings.extend(truck.warnings.iter().cloned());
        Ok(Instance {
            config,
            description,
            variables,
            values,
            phase: Phase::Instantiated,
            start_time_s: 0.0,
            stop_time_s: None,
            running: None,
            warnings,
        })
    }

    /// The variables, a value reference being an index.
    pub fn variables(&self) -> &Variables {
        &self.variables
    }

    /// What the FMU carries.
    pub fn config(&self) -> &CoSimConfig {
        &self.config
    }

    /// Where the instance is.
    pub fn phase(&self) -> Phase {
        self.phase
    }

    /// Legal but implausible input found so far (the description's, the truck's); taken
    /// once.
    pub fn take_warnings(&mut self) -> Vec<String> {
        std::mem::take(&mut self.warnings)
    }

    /// The experiment's start time and, if the master gives one, its stop time, s (FMI 2's
    /// setup, FMI 3's initialisation arguments). A stop before the start, or further from
    /// it than a run may last ([`crate::limits::MAX_DURATION_S`]), is refused.
    pub fn set_experiment(
        &mut self,
        start_time_s: f64,
        stop_time_s: Option<f64>,
    ) -> Result<(), CoSimError> {
        self.expect(
            &[Phase::Instantiated, Phase::Initialising],
            "the start time is set",
        )?;
        if !start_time_s.is_finite() {
            return Err(CoSimError::Use(format!(
                "start time {start_time_s} s must be finite"
            )));
        }
        if let Some(stop) = stop_time_s {
            if !(stop.is_finite() && stop >= start_time_s) {
                return Err(CoSimError::Use(format!(
                    "the experiment's stop time {stop} s is before its start time {start_time_s} s"
                )));
            }
            if stop - start_time_s > crate::limits::MAX_DURATION_S {
                return Err(CoSimError::Use(format!(
                    "the experiment runs {} s, more than a run may ({} s, an hour of rig time): split longer tests",
                    stop - start_time_s,
                    crate::limits::MAX_DURATION_S
                )));
            }
        }
        self.start_time_s = start_time_s;
        self.stop_time_s = stop_time_s;
        Ok(())
    }

    /// The experiment's start time, s (no stop time given).
    pub fn set_start_time(&mut self, start_time_s: f64) -> Result<(), CoSimError> {
        self.set_experiment(start_time_s, None)
    }

    /// Enters initialisation: parameters and inputs may still be set.
    pub fn enter_initialisation(&mut self) -> Result<(), CoSimError> {
        self.expect(&[Phase::Instantiated], "initialisation is entered")?;
        self.phase = Phase::Initialising;
        Ok(())
    }

    /// Leaves initialisation: the truck is built with the parameters as set, and the
    /// communication steps may begin.
    pub fn exit_initialisation(&mut self) -> Result<(), CoSimError> {
        self.expect(&[Phase::Initialising], "initialisation is left")?;
        self.ensure_running()?;
        self.phase = Phase::Stepping;
        Ok(())
    }

    /// Back to just instantiated, the parameters at their start values.
    pub fn reset(&mut self) {
        self.values = start_values(&self.variables);
        self.phase = Phase::Instantiated;
        self.start_time_s = 0.0;
        self.stop_time_s = None;
        self.running = None;
        self.warnings.clear();
    }

    /// Sets a real: an input (at any time before termination) or a parameter (before
    /// initialisation ends). A value that is not finite is refused with its name.
    pub fn set_real(&mut self, reference: u32, value: f64) -> Result<(), CoSimError> {
        let v = self.variable(reference)?;
        let name = v.name.clone();
        let causality = v.causality;
        if !matches!(v.kind, Kind::Real { .. }) {
            return Err(CoSimError::Use(format!("{name} is not a real")));
        }
        if !value.is_finite() {
            return Err(CoSimError::Use(format!(
                "{name} = {value}: a value must be finite"
            )));
        }
        self.settable(reference, causality)?;
        self.values[reference as usize] = Value::Real(value);
        self.changed(causality);
        Ok(())
    }

    /// Sets a boolean parameter (a nonlinear effect).
    pub fn set_boolean(&mut self, reference: u32, value: bool) -> Result<(), CoSimError> {
        let v = self.variable(reference)?;
        let causality = v.causality;
        if !matches!(v.kind, Kind::Boolean { .. }) {
            return Err(CoSimError::Use(format!("{} is not a boolean", v.name)));
        }
        self.settable(reference, causality)?;
        self.values[reference as usize] = Value::Boolean(value);
        self.changed(causality);
        Ok(())
    }

    /// Sets a string parameter (the recording's path).
    pub fn set_string(&mut self, reference: u32, value: &str) -> Result<(), CoSimError> {
        let v = self.variable(reference)?;
        let causality = v.causality;
        if !matches!(v.kind, Kind::String { .. }) {
            return Err(CoSimError::Use(format!("{} is not a string", v.name)));
        }
        self.settable(reference, causality)?;
        self.values[reference as usize] = Value::Text(value.to_string());
        self.changed(causality);
        Ok(())
    }

    /// A real. An output is the truck at the instance's time with the inputs as they are
    /// set now (FMI's outputs at a communication point, with direct feedthrough): its
    /// positions there, and its velocities and accelerations over the physics step that
    /// starts there with these inputs, as `run` samples it at that time.
    pub fn get_real(&mut self, reference: u32) -> Result<f64, CoSimError> {
        let v = self.variable(reference)?;
        match (&v.role, &v.kind) {
            (Role::Channel(k), _) => {
                let k = *k;
                self.ensure_outputs()?;
                let running = self.running.as_ref().expect("outputs are computed");
                Ok(running.outputs[k])
            }
            (Role::Time, _) => {
                Ok(self.start_time_s + self.running.as_ref().map_or(0.0, |r| r.time_s))
            }
            (_, Kind::Real { .. }) => match &self.values[reference as usize] {
                Value::Real(x) => Ok(*x),
                _ => unreachable!("a real variable holds a real"),
            },
            _ => Err(CoSimError::Use(format!("{} is not a real", v.name))),
        }
    }

    /// A boolean.
    pub fn get_boolean(&self, reference: u32) -> Result<bool, CoSimError> {
        let v = self.variable(reference)?;
        match &self.values[reference as usize] {
            Value::Boolean(b) => Ok(*b),
            _ => Err(CoSimError::Use(format!("{} is not a boolean", v.name))),
        }
    }

    /// A string.
    pub fn get_string(&self, reference: u32) -> Result<&str, CoSimError> {
        let v = self.variable(reference)?;
        match &self.values[reference as usize] {
            Value::Text(s) => Ok(s),
            _ => Err(CoSimError::Use(format!("{} is not a string", v.name))),
        }
    }

    /// The communication step from `time_s` over `step_s`: a whole number of physics
    /// steps with the inputs held. A step at another time than the instance's, or not a
    /// whole number of physics steps, is refused; a failed step (a divergence, a rig
    /// limit with `on_limit = "abort"`) leaves the instance failed.
    pub fn do_step(&mut self, time_s: f64, step_s: f64) -> Result<(), CoSimError> {
        self.expect(&[Phase::Stepping], "a communication step is taken")?;
        let command = self.command();
        let start = self.start_time_s;
        let running = self.running.as_mut().expect("a stepping instance runs");
        let dt = running.sim.time_step_s();
        let now = start + running.time_s;
        if (time_s - now).abs() > 1e-6 * dt {
            return Err(CoSimError::Use(format!(
                "the communication step starts at {time_s} s, the instance is at {now} s"
            )));
        }
        let steps = whole_steps(step_s, dt)?;
        let end = now + steps as f64 * dt;
        if let Some(stop) = self.stop_time_s
            && end > stop + 1e-6 * dt
        {
            return Err(CoSimError::Use(format!(
                "the communication step from {now} s over {step_s} s ends after the experiment's stop time {stop} s"
            )));
        }
        if end - start > crate::limits::MAX_DURATION_S + 1e-6 * dt {
            return Err(CoSimError::Use(format!(
                "the communication step from {now} s over {step_s} s ends {} s after the start, more than a run may last ({} s, an hour of rig time): split longer tests",
                end - start,
                crate::limits::MAX_DURATION_S
            )));
        }
        match running.watch_command(&command, now) {
            Ok(warnings) => self.warnings.extend(warnings),
            Err(e) => {
                self.phase = Phase::Failed;
                return Err(CoSimError::Use(e));
            }
        }
        let result = running.advance_by(&command, steps);
        if let Err(e) = result {
            self.phase = Phase::Failed;
            return Err(e);
        }
        running.time_s += steps as f64 * dt;
        running.current = false;
        Ok(())
    }

    /// Ends the run.
    pub fn terminate(&mut self) -> Result<(), CoSimError> {
        self.expect(
            &[Phase::Stepping, Phase::Failed, Phase::Initialising],
            "the instance is terminated",
        )?;
        let stepped = self.phase == Phase::Stepping;
        self.phase = Phase::Terminated;
        let token = model_description::token(&self.config, &self.variables);
        let command = self.command();
        if let Some(running) = self.running.as_mut()
            && let Some(mut take) = running.take.take()
            && !take.recorder.is_empty()
        {
            // The sample at the end, as a run has it (a run that failed has none).
            if stepped {
                running.record_last(&mut take, &command)?;
            }
            let cx = Context {
                config: &self.config,
                description: &self.description,
                truck: &running.truck,
                rig: &running.rig,
                token: &token,
            };
            super::recording::write(take, &running.sim, &cx)?;
        }
        Ok(())
    }

    /// The instance's state, for a later [`Instance::set_state`]; refused, naming the
    /// element and its FMU, when the truck has an FMU element whose FMU cannot give its
    /// state.
    pub fn state(&mut self) -> Result<InstanceState, CoSimError> {
        let running = self
            .running
            .as_mut()
            .ok_or_else(|| CoSimError::Use("the state is taken after initialisation".into()))?;
        Ok(InstanceState {
            snapshot: running.sim.snapshot()?,
            values: self.values.clone(),
            outputs: running.outputs.clone(),
            current: running.current,
            time_s: running.time_s,
            phase: self.phase,
            recorded: running.take.as_ref().map_or(0, |t| t.recorder.len()),
        })
    }

    /// Puts the instance back where `state` was taken (of this instance, or of another
    /// of the same truck and parameters: a parameter that differs is named).
    pub fn set_state(&mut self, state: &InstanceState) -> Result<(), CoSimError> {
        if let Some((v, (was, is))) = self
            .variables
            .all()
            .iter()
            .zip(state.values.iter().zip(&self.values))
            .find(|(v, (was, is))| v.causality == Causality::Parameter && was != is)
        {
            return Err(CoSimError::Use(format!(
                "the state was taken with {} = {}, this instance has {}: a state is set on an instance of the same truck and parameters",
                v.name,
                was.text(),
                is.text()
            )));
        }
        let running = self
            .running
            .as_mut()
            .ok_or_else(|| CoSimError::Use("a state is set after initialisation".into()))?;
        running.sim.restore(&state.snapshot)?;
        running.outputs.clone_from(&state.outputs);
        running.current = state.current;
        running.time_s = state.time_s;
        if let Some(take) = running.take.as_mut() {
            take.truncate(
                state.recorded,
                state.snapshot.steps() as f64 * running.sim.time_step_s(),
            );
        }
        self.values.clone_from(&state.values);
        self.phase = state.phase;
        Ok(())
    }

    fn variable(&self, reference: u32) -> Result<&super::Variable, CoSimError> {
        self.variables.get(reference).ok_or_else(|| {
            CoSimError::Use(format!(
                "value reference {reference} is not a variable of this FMU (0 to {})",
                self.variables.all().len().saturating_sub(1)
            ))
        })
    }

    fn expect(&self, phases: &[Phase], what: &str) -> Result<(), CoSimError> {
        if phases.contains(&self.phase) {
            return Ok(());
        }
        Err(CoSimError::Use(format!(
            "{what} only when the instance is {}; it is {:?}",
            phases
                .iter()
                .map(|p| format!("{p:?}"))
                .collect::<Vec<_>>()
                .join(" or "),
            self.phase
        )))
    }

    /// Whether a variable of `causality` may be set now.
    fn settable(&self, reference: u32, causality: Causality) -> Result<(), CoSimError> {
        let name = &self.variables.all()[reference as usize].name;
        match causality {
            Causality::Output | Causality::Independent => {
                Err(CoSimError::Use(format!("{name} is computed, not set")))
            }
            Causality::Parameter => self.expect(
                &[Phase::Instantiated, Phase::Initialising],
                &format!("the parameter {name} is set"),
            ),
            Causality::Input => self.expect(
                &[Phase::Instantiated, Phase::Initialising, Phase::Stepping],
                &format!("the input {name} is set"),
            ),
        }
    }

    /// A set input changes the outputs (direct feedthrough); a parameter, the truck built
    /// in initialisation.
    fn changed(&mut self, causality: Causality) {
        match causality {
            Causality::Parameter => self.running = None,
            Causality::Input => {
                if let Some(r) = self.running.as_mut() {
                    r.current = false;
                }
            }
            Causality::Output | Causality::Independent => {}
        }
    }

    /// The plates' command from the inputs.
    fn command(&self) -> PerPlate<PlateMotion> {
        let mut out = [PlateMotion::default(); MAX_PLATES];
        for (i, v) in self.variables.plate_inputs() {
            if let (Role::Plate { plate, velocity }, Value::Real(x)) = (&v.role, &self.values[i]) {
                if *velocity {
                    out[*plate].velocity_m_s = *x;
                } else {
                    out[*plate].displacement_m = *x;
                }
            }
        }
        out
    }

    fn recording_path(&self) -> Option<PathBuf> {
        self.variables
            .all()
            .iter()
            .zip(&self.values)
            .find_map(|(v, value)| match (&v.role, value) {
                (Role::RecordingPath, Value::Text(s)) if !s.is_empty() => Some(PathBuf::from(s)),
                _ => None,
            })
    }

    /// The truck as the parameters now say: the export's overrides, then every
    /// parameter that differs from its start; the effects; the physics step.
    fn parameters(&self) -> Result<(Vec<Override>, NonlinearEffects, f64), CoSimError> {
        let mut overrides = Vec::new();
        let mut effects = self.config.multibody;
        let mut dt = self.config.time_step_s;
        for (v, value) in self.variables.all().iter().zip(&self.values) {
            match (&v.role, &v.kind, value) {
                (Role::Setting(key), Kind::Real { start, .. }, Value::Real(x))
                    if Some(*x) != *start =>
                {
                    overrides.push(Override::from_key(key, *x, "the FMU's parameter")?);
                }
                (Role::Effect(name), _, Value::Boolean(on)) => effects = effects.with(name, *on),
                (Role::TimeStep, _, Value::Real(x)) => dt = *x,
                _ => {}
            }
        }
        Ok((overrides, effects, dt))
    }

    /// Builds the truck, its rig and its simulation from the parameters (once after each
    /// change of one).
    fn ensure_running(&mut self) -> Result<(), CoSimError> {
        if self.running.is_some() {
            return Ok(());
        }
        let (overrides, effects, dt) = self.parameters()?;
        let mut built = simulation(&self.config, &self.description, overrides, effects, dt)?;
        self.warnings.append(&mut built.warnings);
        let take = self.recording_path().map(|p| Take::new(p, &built.sim));
        self.running = Some(Running::new(built, take));
        Ok(())
    }

    /// The outputs at the instance's time: the reading of the physics step the inputs as
    /// they are would take from there, the simulation put back after it (its FMU
    /// elements, stepped once, give the same answer to the step taken for good).
    fn ensure_outputs(&mut self) -> Result<(), CoSimError> {
        self.ensure_running()?;
        let command = self.command();
        let running = self.running.as_mut().expect("built");
        if running.current {
            return Ok(());
        }
        running.read_ahead(&command)
    }
}

/// Every variable's start value (an output's is 0 until computed).
fn start_values(variables: &Variables) -> Vec<Value> {
    variables
        .all()
        .iter()
        .map(|v| match &v.kind {
            Kind::Real { start, .. } => Value::Real(start.unwrap_or(0.0)),
            Kind::Boolean { start } => Value::Boolean(*start),
            Kind::String { start } => Value::Text(start.clone()),
        })
        .collect()
}
