//! One co-simulation instance of an FMU as a force element drives it: on a thread of its
//! own ([`super::worker`]), every call within a time limit (`fmu_timeout_s`), so that a
//! controller that never returns stops the run with the element's FMU and the call named.
//! Its state can be got and set where the FMU declares it can (a rollback of the
//! simulation that holds it). What it prints goes where [`crate::console`] says.

use std::sync::{Arc, Mutex, Weak};
use std::time::Duration;

use super::raw::Raw;
use super::worker::{NoAnswer, Worker};
use super::{FmiError, Fmu};

/// The default limit on one call of an FMU, s (`fmu_timeout_s`): a controller's step
/// takes microseconds to milliseconds; one that takes seconds is stuck.
pub const DEFAULT_TIMEOUT_S: f64 = 5.0;

/// The least limit on instantiation and initialisation, s: the first instance of an FMU
/// built with pythonfmu starts Python in the process.
const LIFECYCLE_TIMEOUT_S: f64 = 30.0;

type Shared = Arc<Mutex<Worker<Raw>>>;

/// A co-simulation instance on a thread of its own.
pub struct Instance {
    fmu: Arc<Fmu>,
    label: String,
    worker: Shared,
    limit: Duration,
    limit_s: f64,
}

impl std::fmt::Debug for Instance {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Instance")
            .field("fmu", &self.fmu)
            .field("label", &self.label)
            .finish()
    }
}

/// A state an instance gave ([`Instance::state`]), freed by it when dropped.
pub struct FmuState {
    address: usize,
    owner: Weak<Mutex<Worker<Raw>>>,
    limit: Duration,
}

impl std::fmt::Debug for FmuState {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("FmuState").finish_non_exhaustive()
    }
}

impl Drop for FmuState {
    fn drop(&mut self) {
        let address = self.address;
        if let Some(worker) = self.owner.upgrade() {
            let mut w = worker.lock().unwrap_or_else(|p| p.into_inner());
            let _ = w.call(self.limit, move |raw| raw.free_state(address));
        }
    }
}

impl Instance {
    /// Instantiates `fmu` as `name` on a thread of its own, sets `parameters` (value
    /// reference, value) and initialises it at `start_time_s`; each later call may take
    /// `timeout_s` at most (instantiation and initialisation at least
    /// `LIFECYCLE_TIMEOUT_S`).
    pub fn new(
        fmu: &Arc<Fmu>,
        name: &str,
        parameters: &[(u32, f64)],
        start_time_s: f64,
        timeout_s: f64,
    ) -> Result<Self, FmiError> {
        let label = format!("{} ({name})", fmu.label());
        let limit = Duration::from_secs_f64(timeout_s);
        let lifecycle_s = timeout_s.max(LIFECYCLE_TIMEOUT_S);
        let made = {
            let (fmu, name, label) = (fmu.clone(), name.to_string(), label.clone());
            let parameters = parameters.to_vec();
            Worker::start(
                format!("fmu {name}"),
                Duration::from_secs_f64(lifecycle_s),
                move || {
                    let _speaking = crate::console::speaking(&label);
                    Raw::new(&fmu, &name, &parameters, start_time_s)
                },
            )
        };
        let worker = match made {
            Ok(Ok(w)) => w,
            Ok(Err(e)) => return Err(e),
            Err(why) => {
                return Err(no_answer(why, &label, instantiate_call(fmu), lifecycle_s));
            }
        };
        if crate::console::diverted() {
            super::python_host::line_buffered_stdout();
        }
        Ok(Instance {
            fmu: fmu.clone(),
            label,
            worker: Arc::new(Mutex::new(worker)),
            limit,
            limit_s: timeout_s,
        })
    }

    /// The FMU it is an instance of.
    pub fn fmu(&self) -> &Arc<Fmu> {
        &self.fmu
    }

    /// Runs `f` on the instance's thread within the limit (`call` names the function in
    /// the error).
    fn call<R: Send + 'static>(
        &self,
        call: &str,
        f: impl FnOnce(&mut Raw) -> Result<R, FmiError> + Send + 'static,
    ) -> Result<R, FmiError> {
        let label = self.label.clone();
        let mut worker = self.worker.lock().unwrap_or_else(|p| p.into_inner());
        worker
            .call(self.limit, move |raw| {
                let _speaking = crate::console::speaking(&label);
                f(raw)
            })
            .unwrap_or_else(|why| Err(no_answer(why, &self.label, self.name(call), self.limit_s)))
    }

    fn name(&self, call: &str) -> String {
        match self.fmu.description.version {
            super::FmiVersion::Two => format!("fmi2{call}"),
            super::FmiVersion::Three => format!("fmi3{call}"),
        }
    }

    /// Sets real variables by value reference.
    pub fn set_reals(&mut self, vrs: &[u32], values: &[f64]) -> Result<(), FmiError> {
        let (vrs, values) = (vrs.to_vec(), values.to_vec());
        self.call("SetReal", move |raw| raw.set_reals(&vrs, &values))
    }

    /// Reads real variables by value reference into `out`.
    pub fn get_reals(&mut self, vrs: &[u32], out: &mut [f64]) -> Result<(), FmiError> {
        let (vrs, n) = (vrs.to_vec(), out.len());
        let got = self.call("GetReal", move |raw| {
            let mut values = vec![0.0; n];
            raw.get_reals(&vrs, &mut values).map(|()| values)
        })?;
        out.copy_from_slice(&got);
        Ok(())
    }

    /// One communication step from `time_s` over `step_s`.
    pub fn do_step(&mut self, time_s: f64, step_s: f64) -> Result<(), FmiError> {
        self.call("DoStep", move |raw| raw.do_step(time_s, step_s))
    }

    /// One communication step as a force element takes it, in one call on the instance's
    /// thread: the inputs set (`vrs`, `values`), the step from `time_s` over `step_s`, and
    /// the real output `output_vr` read.
    pub fn exchange(
        &mut self,
        vrs: &[u32],
        values: &[f64],
        time_s: f64,
        step_s: f64,
        output_vr: u32,
    ) -> Result<f64, FmiError> {
        let (vrs, values) = (vrs.to_vec(), values.to_vec());
        self.call("DoStep", move |raw| {
            raw.set_reals(&vrs, &values)?;
            raw.do_step(time_s, step_s)?;
            let mut out = [0.0];
            raw.get_reals(&[output_vr], &mut out)?;
            Ok(out[0])
        })
    }

    /// Whether its FMU declares that it can get and set its state.
    pub fn can_get_and_set_state(&self) -> bool {
        self.fmu.description.can_get_and_set_state
    }

    /// Its state now, for a later [`Instance::set_state`]; refused, naming the FMU, when
    /// the FMU does not declare that it can give it.
    pub fn state(&mut self) -> Result<FmuState, FmiError> {
        if !self.can_get_and_set_state() {
            return Err(FmiError::NoState {
                fmu: self.label.clone(),
            });
        }
        let address = self.call("GetFMUstate", |raw| raw.get_state())?;
        Ok(FmuState {
            address,
            owner: Arc::downgrade(&self.worker),
            limit: self.limit,
        })
    }

    /// Puts the instance back to a state it gave; a state of another instance is refused.
    pub fn set_state(&mut self, state: &FmuState) -> Result<(), FmiError> {
        if !Weak::ptr_eq(&state.owner, &Arc::downgrade(&self.worker)) {
            return Err(FmiError::Call {
                fmu: self.label.clone(),
                call: self.name("SetFMUstate"),
                status: "refused",
                log: ": the state is another instance's".into(),
            });
        }
        let address = state.address;
        self.call("SetFMUstate", move |raw| raw.set_state(address))
    }
}

fn instantiate_call(fmu: &Fmu) -> String {
    match fmu.description.version {
        super::FmiVersion::Two => "fmi2Instantiate".into(),
        super::FmiVersion::Three => "fmi3InstantiateCoSimulation".into(),
    }
}

fn no_answer(why: NoAnswer, label: &str, call: String, limit_s: f64) -> FmiError {
    match why {
        NoAnswer::TimedOut => FmiError::TimedOut {
            fmu: label.to_string(),
            call,
            limit_s,
        },
        NoAnswer::Gone => FmiError::Gone {
            fmu: label.to_string(),
            call,
        },
    }
}
