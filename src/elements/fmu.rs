//! A force element whose axial force comes from a co-simulation FMU (a controller, a
//! supplier's damper model), beside a passive spring:
//!
//! ```text
//!     F_z = P - k d_z + F_fmu     (+ the stop beyond travel_m)
//!     F_x,y = -k_x,y d_x,y - c_x,y v_x,y
//! ```
//!
//! `P` is the element's static preload, `F_fmu` the FMU's output `force_n` (on the child
//! along the extension, positive pushing the points apart: a damper gives
//! `-c rate_m_s`). Each communication step (`communication_step_s`, a whole number of
//! physics steps; 0: the physics step) the FMU is given the inputs it declares out of
//! [`ControllerInput`], at the step's start, steps over the communication step, and its
//! `force_n` is held until the next. The linear models take `tangent_k` (beside `k`) and
//! `tangent_c` in its place: the linear comparison is then a passive reference.

use std::path::PathBuf;
use std::sync::Arc;

use nalgebra::Vector3;

use super::{
    ForceLaw, LawError, LawInput, LawOptions, LawOutput, ProgressiveStop, RoleUse, SpringDamper,
    Tangent, diagonal,
};
use crate::fmi::{Causality, Fmu};

/// An input a force element gives an FMU: its name in the FMU is the contract.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ControllerInput {
    /// `time_s`: the communication point, s.
    Time,
    /// `deflection_m`: extension from the design length along the element's axis, m.
    Deflection,
    /// `rate_m_s`: its rate, m/s.
    Rate,
    /// `parent_velocity_m_s`: absolute velocity of the parent's attachment along the
    /// axis, m/s.
    ParentVelocity,
    /// `child_velocity_m_s`: the child's, m/s.
    ChildVelocity,
    /// `parent_acceleration_m_s2`: absolute acceleration of the parent's attachment
    /// along the axis (its velocity's backward difference over the last physics step),
    /// m/s^2.
    ParentAcceleration,
    /// `child_acceleration_m_s2`: the child's, m/s^2.
    ChildAcceleration,
}

impl ControllerInput {
    /// Every input, in the README's order.
    pub const ALL: [ControllerInput; 7] = [
        ControllerInput::Time,
        ControllerInput::Deflection,
        ControllerInput::Rate,
        ControllerInput::ParentVelocity,
        ControllerInput::ChildVelocity,
        ControllerInput::ParentAcceleration,
        ControllerInput::ChildAcceleration,
    ];

    /// Its name in the FMU.
    pub fn name(self) -> &'static str {
        match self {
            ControllerInput::Time => "time_s",
            ControllerInput::Deflection => "deflection_m",
            ControllerInput::Rate => "rate_m_s",
            ControllerInput::ParentVelocity => "parent_velocity_m_s",
            ControllerInput::ChildVelocity => "child_velocity_m_s",
            ControllerInput::ParentAcceleration => "parent_acceleration_m_s2",
            ControllerInput::ChildAcceleration => "child_acceleration_m_s2",
        }
    }
}

/// The output an FMU gives a force element.
pub const FORCE_OUTPUT: &str = "force_n";

/// An FMU bound to an element: what to set, what to read, its parameters.
#[derive(Debug, Clone)]
pub struct FmuBinding {
    /// The opened FMU (shared by every element and run that uses the file).
    pub fmu: Arc<Fmu>,
    /// The inputs it declares, with their value references.
    pub inputs: Vec<(ControllerInput, u32)>,
    /// The value reference of `force_n`.
    pub force_vr: u32,
    /// Its parameters set before initialisation: name, value reference, value.
    pub parameters: Vec<(String, u32, f64)>,
}

/// What the simulation steps for an `fmu` element: the FMU bound, and its communication
/// step (s; 0: the physics step).
#[derive(Debug, Clone, Copy)]
pub struct Controller<'a> {
    /// The FMU and its variables.
    pub binding: &'a FmuBinding,
    /// The communication step, s (0: the physics step).
    pub communication_step_s: f64,
    /// The longest one call of the FMU may take, s.
    pub timeout_s: f64,
}

impl FmuBinding {
    /// Binds an opened FMU: `force_n` an output, every input one of [`ControllerInput`]
    /// (at least one), every parameter given one of its parameters.
    pub fn bind(fmu: Arc<Fmu>, parameters: &[(String, f64)]) -> Result<Self, String> {
        let d = &fmu.description;
        let has = || format!("it has: {}", d.listed());
        let label = fmu.path.display();
        let force_vr = d
            .real(FORCE_OUTPUT, Causality::Output)
            .ok_or_else(|| format!("FMU {label} has no real output '{FORCE_OUTPUT}'; {}", has()))?
            .value_reference;
        let mut inputs = Vec::new();
        for v in d.reals.iter().filter(|v| v.causality == Causality::Input) {
            let Some(input) = ControllerInput::ALL.into_iter().find(|i| i.name() == v.name)
            else {
                return Err(format!(
                    "FMU {label}: input '{}' is none a force element gives (it gives {}); {}",
                    v.name,
                    ControllerInput::ALL.map(|i| i.name()).join(", "),
                    has()
                ));
            };
            inputs.push((input, v.value_reference));
        }
        if d.all.iter().any(|(n, c)| *c == Causality::Input && d.real(n, Causality::Input).is_none()) {
            return Err(format!("FMU {label}: an input is not real; {}", has()));
        }
        if let Some((input, _)) = inputs.iter().find(|(_, vr)| *vr == force_vr) {
            return Err(format!(
                "FMU {label}: its output '{FORCE_OUTPUT}' and its input '{}' share value reference {force_vr}: setting the input would overwrite the force",
                input.name()
            ));
        }
        if inputs.is_empty() {
            return Err(format!(
                "FMU {label} has none of the inputs a force element gives ({}); {}",
                ControllerInput::ALL.map(|i| i.name()).join(", "),
                has()
            ));
        }
        let mut bound = Vec::new();
        for (name, value) in parameters {
            let v = d.real(name, Causality::Parameter).ok_or_else(|| {
                format!("FMU {label} has no real parameter '{name}'; {}", has())
            })?;
            bound.push((name.clone(), v.value_reference, *value));
        }
        Ok(FmuBinding {
            fmu,
            inputs,
            force_vr,
            parameters: bound,
        })
    }
}

/// A passive spring beside a force from an FMU (see the module documentation).
#[derive(Debug, Clone)]
pub struct FmuLaw {
    /// The spring (its axial damping zero: the FMU gives the axial force beyond it).
    pub spring: SpringDamper,
    /// The rate the linear models add for the FMU's force, N/m.
    pub tangent_k_n_m: f64,
    /// The damping the linear models use for it, N s/m.
    pub tangent_c_n_s_m: f64,
    /// The communication step, s (0: the physics step).
    pub communication_step_s: f64,
    /// The longest one call of the FMU may take, s.
    pub timeout_s: f64,
    /// The FMU file.
    pub file: PathBuf,
    /// The FMU bound (none only in a blank law).
    pub binding: Option<FmuBinding>,
}

impl FmuLaw {
    fn read_parameters(table: &toml::Table) -> Result<Vec<(String, f64)>, LawError> {
        let Some(value) = table.get("parameters") else {
            return Ok(Vec::new());
        };
        let toml::Value::Table(t) = value else {
            return Err(format!("parameters = {value} must be a table, {{ NAME = value, ... }}").into());
        };
        t.iter()
            .map(|(name, v)| {
                let x = match v {
                    toml::Value::Float(x) => *x,
                    toml::Value::Integer(i) => *i as f64,
                    other => {
                        return Err(LawError::from(format!(
                            "parameters.{name} = {other} must be a number"
                        )));
                    }
                };
                if !x.is_finite() {
                    return Err(format!("parameters.{name} = {x} is not finite").into());
                }
                Ok((name.clone(), x))
            })
            .collect()
    }
}

impl super::Declared for FmuLaw {
    const NAME: &'static str = "fmu";
    const SUMMARY: &'static str = "a passive spring beside an FMU's force: `F_z = P - k d_z + force_n`, the FMU given the inputs it declares (time_s, deflection_m, rate_m_s, parent/child_velocity_m_s, parent/child_acceleration_m_s2) each communication step, its `force_n` held between; linear models use `k + tangent_k` and `tangent_c`";
    const PARAMETERS: &'static [super::Parameter<Self>] = crate::law_parameters![FmuLaw;
        "k" [spring.stiffness_n_m[2]] "vertical rate of the spring beside the FMU" "N/m" = Some(0.0),
        "tangent_k" [tangent_k_n_m] "the rate the linear models add for the FMU's force" "N/m" = Some(0.0),
        "tangent_c" [tangent_c_n_s_m] "the damping the linear models use for the FMU's force" "N s/m" = None,
        "communication_step_s" [communication_step_s] "the FMU's communication step, a whole number of physics steps" "s" note "(0: the physics step)" = Some(0.0),
        "fmu_timeout_s" [timeout_s] "the longest one call of the FMU may take; a call that takes longer stops the run, naming the element and the FMU" "s" note "(instantiation at least 30 s)" = Some(crate::fmi::DEFAULT_TIMEOUT_S),
        "k_lateral" [spring.stiffness_n_m[1]] "lateral rate" "N/m" = Some(0.0),
        "c_lateral" [spring.damping_n_s_m[1]] "lateral damping" "N s/m" = Some(0.0),
        "k_longitudinal" [spring.stiffness_n_m[0]] "longitudinal rate" "N/m" = Some(0.0),
        "c_longitudinal" [spring.damping_n_s_m[0]] "longitudinal damping" "N s/m" = Some(0.0),
        "travel_m" [spring.stop.travel_m] "travel to the bump stop each way" "m" = Some(f64::INFINITY),
        "stop_k" [spring.stop.stiffness_n_m] "bump-stop rate" "N/m" = Some(0.0),
        "stop_progression_m" [spring.stop.progression_m] "bump-stop progression" "m" = Some(0.01),
    ];
    const ROLES: &'static [RoleUse] = super::semi_active::SEMI_ACTIVE_ROLES;
    const OTHER: &'static [(&'static str, &'static str)] = &[
        ("fmu", "the FMU file (FMI 2.0 or 3.0 co-simulation), relative to the truck file; required"),
        ("parameters", "the FMU's parameters set before its initialisation, { NAME = value, ... }"),
    ];
    const FILES: &'static [&'static str] = &["fmu"];

    fn blank() -> Self {
        FmuLaw {
            spring: SpringDamper::vertical(0.0, 0.0),
            tangent_k_n_m: 0.0,
            tangent_c_n_s_m: 0.0,
            communication_step_s: 0.0,
            timeout_s: crate::fmi::DEFAULT_TIMEOUT_S,
            file: PathBuf::new(),
            binding: None,
        }
    }

    fn read_other(&mut self, table: &toml::Table) -> Result<(), LawError> {
        let file = match table.get("fmu") {
            Some(toml::Value::String(f)) => PathBuf::from(f),
            Some(other) => return Err(format!("fmu = {other} must be a file name").into()),
            None => {
                return Err("the law 'fmu' needs 'fmu' (the FMU file, relative to the truck file)".into());
            }
        };
        let parameters = Self::read_parameters(table)?;
        let fmu = Fmu::open(&file).map_err(|e| LawError::from(e.to_string()))?;
        self.binding = Some(FmuBinding::bind(fmu, &parameters)?);
        self.file = file;
        Ok(())
    }

    fn check(&self) -> Result<(), LawError> {
        if !(self.timeout_s.is_finite() && self.timeout_s > 0.0) {
            return Err(format!(
                "fmu_timeout_s = {} s must be positive and finite (the default is {} s)",
                self.timeout_s,
                crate::fmi::DEFAULT_TIMEOUT_S
            )
            .into());
        }
        if !(self.communication_step_s.is_finite() && self.communication_step_s >= 0.0) {
            return Err(format!(
                "communication_step_s = {} s must be zero (the physics step) or positive and finite",
                self.communication_step_s
            )
            .into());
        }
        <SpringDamper as super::Declared>::check(&self.spring)
    }

    fn check_given(given: &dyn Fn(&str) -> bool) -> Result<(), LawError> {
        <SpringDamper as super::Declared>::check_given(given)
    }
}

impl ForceLaw for FmuLaw {
    fn evaluate(
        &self,
        x: &LawInput,
        preload: &Vector3<f64>,
        options: &LawOptions,
        state: &mut [f64],
    ) -> LawOutput {
        let mut o = self.spring.evaluate_spring(x, preload, options);
        o.force.z += state[0];
        o
    }

    fn tangent(&self, _preload: &Vector3<f64>) -> Tangent {
        let mut k = self.spring.stiffness_n_m;
        k[2] += self.tangent_k_n_m;
        let mut c = self.spring.damping_n_s_m;
        c[2] = self.tangent_c_n_s_m;
        Tangent {
            stiffness: diagonal(k),
            damping: diagonal(c),
        }
    }

    fn travel_m(&self) -> Option<f64> {
        self.spring.travel_m()
    }

    fn stop(&self) -> Option<ProgressiveStop> {
        self.spring.stop()
    }

    fn carries_load(&self) -> bool {
        self.spring.stiffness_n_m[2] + self.tangent_k_n_m > 0.0
    }

    fn is_linear(&self) -> bool {
        false
    }

    fn tangent_is_stand_in(&self) -> bool {
        true
    }

    /// The FMU's force, held between communication points, N; the attachments' axial
    /// velocities at the last physics step's start (child, parent; m/s) and whether there
    /// was one (1), for the accelerations it may be given.
    fn state_len(&self) -> usize {
        4
    }

    fn files(&self) -> Vec<PathBuf> {
        vec![self.file.clone()]
    }

    fn controller(&self) -> Option<Controller<'_>> {
        self.binding.as_ref().map(|binding| Controller {
            binding,
            communication_step_s: self.communication_step_s,
            timeout_s: self.timeout_s,
        })
    }
}
