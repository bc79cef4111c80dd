//! The C calls of one co-simulation instance of an FMU: instantiated, its parameters set,
//! initialised; then inputs set, a step done and outputs read each communication step;
//! its state got and set; terminated and freed when dropped. Its log messages go to
//! stderr with the FMU's name; the last one is kept for the error of a call that fails.
//! It lives on the thread of its [`super::Instance`], which puts a time limit on each
//! call.

use std::ffi::{CStr, CString, c_char, c_int, c_void};
use std::sync::{Arc, Mutex};

use super::abi::{Fmi2Callbacks, Functions, status_name};
use super::{FmiError, Fmu};

/// Where an instance's log messages go: its label and the last message.
struct Log {
    label: String,
    last: Mutex<Option<String>>,
}

impl Log {
    fn write(&self, status: c_int, category: *const c_char, message: *const c_char) {
        let text = |p: *const c_char| {
            if p.is_null() {
                String::new()
            } else {
                // SAFETY: the FMU passes NUL-terminated strings valid for the call.
                unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned()
            }
        };
        let (category, message) = (text(category), text(message));
        eprintln!(
            "FMU {} [{}{}]: {message}",
            self.label,
            status_name(status),
            if category.is_empty() {
                String::new()
            } else {
                format!(", {category}")
            }
        );
        *self.last.lock().unwrap_or_else(|p| p.into_inner()) = Some(message);
    }
}

unsafe extern "C" fn log2(
    environment: *mut c_void,
    _instance: *const c_char,
    status: c_int,
    category: *const c_char,
    message: *const c_char,
) {
    if environment.is_null() {
        return;
    }
    // SAFETY: the environment is the instance's boxed `Log`, alive while the instance is.
    unsafe { &*(environment as *const Log) }.write(status, category, message);
}

unsafe extern "C" fn log3(
    environment: *mut c_void,
    status: c_int,
    category: *const c_char,
    message: *const c_char,
) {
    if environment.is_null() {
        return;
    }
    // SAFETY: as `log2`.
    unsafe { &*(environment as *const Log) }.write(status, category, message);
}

unsafe extern "C" fn allocate(n: usize, size: usize) -> *mut c_void {
    // SAFETY: the C allocator, as FMI 2 asks of the master.
    unsafe { libc::calloc(n, size) }
}

unsafe extern "C" fn free(p: *mut c_void) {
    // SAFETY: memory from `allocate`.
    unsafe { libc::free(p) }
}

/// Instantiation, initialisation and freeing are one at a time in the process: an FMU need
/// not be safe to instantiate from several threads at once (one built by pythonfmu starts
/// Python's interpreter in its first instance, which two threads must not do together),
/// and a study runs its designs on several.
static LIFECYCLE: Mutex<()> = Mutex::new(());

/// A co-simulation instance, its C calls.
pub(super) struct Raw {
    fmu: Arc<Fmu>,
    raw: *mut c_void,
    log: Box<Log>,
    // FMI 2 keeps the callbacks' address for the instance's life.
    _callbacks: Box<Fmi2Callbacks>,
    _name: CString,
    initialised: bool,
    /// After a Fatal status nothing more may be called.
    fatal: bool,
}

// SAFETY: an FMU instance may be used from any one thread at a time (FMI 2.0 section 2.1.5,
// FMI 3.0 section 2.2.2); `Raw` is not `Sync`, so it is.
unsafe impl Send for Raw {}

impl std::fmt::Debug for Raw {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Raw").field("fmu", &self.fmu).finish()
    }
}

impl Raw {
    /// Instantiates `fmu` as `name`, sets `parameters` (value reference, value), and
    /// initialises it at `start_time_s`.
    pub(super) fn new(
        fmu: &Arc<Fmu>,
        name: &str,
        parameters: &[(u32, f64)],
        start_time_s: f64,
    ) -> Result<Self, FmiError> {
        let _one_at_a_time = LIFECYCLE.lock().unwrap_or_else(|p| p.into_inner());
        let label = format!("{} ({name})", fmu.label());
        let log = Box::new(Log {
            label,
            last: Mutex::new(None),
        });
        let environment = &*log as *const Log as *mut c_void;
        let callbacks = Box::new(Fmi2Callbacks {
            logger: log2,
            allocate_memory: allocate,
            free_memory: free,
            step_finished: std::ptr::null(),
            environment,
        });
        let c = |s: &str| CString::new(s).unwrap_or_default();
        let name_c = c(name);
        let token = c(&fmu.description.token);
        let raw = match &fmu.functions {
            Functions::Two(f) => {
                let uri = c(&format!("file://{}", fmu.resources.display()));
                // SAFETY: every pointer is valid for the call; the callbacks and the
                // environment they carry live as long as the instance.
                unsafe {
                    (f.instantiate)(
                        name_c.as_ptr(),
                        1,
                        token.as_ptr(),
                        uri.as_ptr(),
                        &*callbacks,
                        0,
                        1,
                    )
                }
            }
            Functions::Three(f) => {
                let path = c(&format!("{}/", fmu.resources.display()));
                // SAFETY: as above (FMI 3's callback takes the environment directly).
                unsafe {
                    (f.instantiate_co_simulation)(
                        name_c.as_ptr(),
                        token.as_ptr(),
                        path.as_ptr(),
                        false,
                        true,
                        false,
                        false,
                        std::ptr::null(),
                        0,
                        environment,
                        Some(log3),
                        std::ptr::null(),
                    )
                }
            }
        };
        let mut instance = Raw {
            fmu: fmu.clone(),
            raw,
            log,
            _callbacks: callbacks,
            _name: name_c,
            initialised: false,
            fatal: false,
        };
        if raw.is_null() {
            return Err(instance.failed("Instantiate", 3));
        }
        let (vrs, values): (Vec<u32>, Vec<f64>) = parameters.iter().copied().unzip();
        instance.set_reals(&vrs, &values)?;
        let status = match &instance.fmu.functions {
            // SAFETY: a live instance; the arguments are plain values.
            Functions::Two(f) => unsafe {
                let s = (f.setup_experiment)(raw, 0, 0.0, start_time_s, 0, 0.0);
                if s > 1 {
                    return Err(instance.failed("SetupExperiment", s));
                }
                (f.enter_initialization_mode)(raw)
            },
            // SAFETY: as above.
            Functions::Three(f) => unsafe {
                (f.enter_initialization_mode)(raw, false, 0.0, start_time_s, false, 0.0)
            },
        };
        instance.check("EnterInitializationMode", status)?;
        let status = match &instance.fmu.functions {
            // SAFETY: a live instance in initialisation mode.
            Functions::Two(f) => unsafe { (f.exit_initialization_mode)(raw) },
            // SAFETY: as above.
            Functions::Three(f) => unsafe { (f.exit_initialization_mode)(raw) },
        };
        instance.check("ExitInitializationMode", status)?;
        instance.initialised = true;
        Ok(instance)
    }

    /// Sets real variables by value reference.
    pub(super) fn set_reals(&mut self, vrs: &[u32], values: &[f64]) -> Result<(), FmiError> {
        if vrs.is_empty() {
            return Ok(());
        }
        let status = match &self.fmu.functions {
            // SAFETY: a live instance; the slices are as long as `vrs`.
            Functions::Two(f) => unsafe {
                (f.set_real)(self.raw, vrs.as_ptr(), vrs.len(), values.as_ptr())
            },
            // SAFETY: as above.
            Functions::Three(f) => unsafe {
                (f.set_float64)(
                    self.raw,
                    vrs.as_ptr(),
                    vrs.len(),
                    values.as_ptr(),
                    values.len(),
                )
            },
        };
        self.check("SetReal", status)
    }

    /// Reads real variables by value reference into `out`.
    pub(super) fn get_reals(&mut self, vrs: &[u32], out: &mut [f64]) -> Result<(), FmiError> {
        let status = match &self.fmu.functions {
            // SAFETY: a live instance; `out` is as long as `vrs`.
            Functions::Two(f) => unsafe {
                (f.get_real)(self.raw, vrs.as_ptr(), vrs.len(), out.as_mut_ptr())
            },
            // SAFETY: as above.
            Functions::Three(f) => unsafe {
                (f.get_float64)(
                    self.raw,
                    vrs.as_ptr(),
                    vrs.len(),
                    out.as_mut_ptr(),
                    out.len(),
                )
            },
        };
        self.check("GetReal", status)
    }

    /// One communication step from `time_s` over `step_s`.
    pub(super) fn do_step(&mut self, time_s: f64, step_s: f64) -> Result<(), FmiError> {
        match &self.fmu.functions {
            Functions::Two(f) => {
                // SAFETY: a live, initialised instance.
                let status = unsafe { (f.do_step)(self.raw, time_s, step_s, 1) };
                self.check("DoStep", status)
            }
            Functions::Three(f) => {
                let (mut event, mut terminate, mut early, mut last) = (false, false, false, 0.0);
                // SAFETY: as above; the out-pointers are to locals.
                let status = unsafe {
                    (f.do_step)(
                        self.raw,
                        time_s,
                        step_s,
                        true,
                        &mut event,
                        &mut terminate,
                        &mut early,
                        &mut last,
                    )
                };
                self.check("DoStep", status)?;
                if terminate {
                    return Err(FmiError::Call {
                        fmu: self.log.label.clone(),
                        call: "fmi3DoStep".into(),
                        status: "terminateSimulation",
                        log: self.last_log(),
                    });
                }
                Ok(())
            }
        }
    }

    /// Its state as the FMU keeps it (`GetFMUstate`), as an address the FMU gave.
    pub(super) fn get_state(&mut self) -> Result<usize, FmiError> {
        let f = self.state_functions()?;
        let mut state: *mut c_void = std::ptr::null_mut();
        // SAFETY: a live instance; the FMU writes its state's address into the local.
        let status = unsafe { (f.get)(self.raw, &mut state) };
        self.check("GetFMUstate", status)?;
        Ok(state as usize)
    }

    /// Puts the instance back to a state it gave (`SetFMUstate`).
    pub(super) fn set_state(&mut self, state: usize) -> Result<(), FmiError> {
        let f = self.state_functions()?;
        // SAFETY: a live instance and a state it gave, not yet freed.
        let status = unsafe { (f.set)(self.raw, state as *mut c_void) };
        self.check("SetFMUstate", status)
    }

    /// Frees a state it gave (`FreeFMUstate`).
    pub(super) fn free_state(&mut self, state: usize) {
        if let Some(f) = self.fmu.functions.state()
            && !self.fatal
        {
            let mut s = state as *mut c_void;
            // SAFETY: a live instance and a state it gave, freed once.
            unsafe { (f.free)(self.raw, &mut s) };
        }
    }

    fn state_functions(&self) -> Result<super::abi::StateFunctions, FmiError> {
        self.fmu.functions.state().ok_or_else(|| FmiError::NoState {
            fmu: self.log.label.clone(),
        })
    }

    fn check(&mut self, call: &'static str, status: c_int) -> Result<(), FmiError> {
        if status <= 1 {
            Ok(())
        } else {
            Err(self.failed(call, status))
        }
    }

    fn failed(&mut self, call: &'static str, status: c_int) -> FmiError {
        if status == 4 {
            self.fatal = true;
        }
        let call = match (self.fmu.description.version, call) {
            (super::FmiVersion::Two, "Instantiate") => "fmi2Instantiate".to_string(),
            (super::FmiVersion::Three, "Instantiate") => "fmi3InstantiateCoSimulation".into(),
            (super::FmiVersion::Two, c) => format!("fmi2{c}"),
            (super::FmiVersion::Three, "SetReal") => "fmi3SetFloat64".into(),
            (super::FmiVersion::Three, "GetReal") => "fmi3GetFloat64".into(),
            (super::FmiVersion::Three, c) => format!("fmi3{}", c.replace("FMUstate", "FMUState")),
        };
        FmiError::Call {
            fmu: self.log.label.clone(),
            call,
            status: if self.raw.is_null() {
                "no instance"
            } else {
                status_name(status)
            },
            log: self.last_log(),
        }
    }

    fn last_log(&self) -> String {
        self.log
            .last
            .lock()
            .unwrap_or_else(|p| p.into_inner())
            .as_ref()
            .map_or(String::new(), |m| format!(": {m}"))
    }
}

impl Drop for Raw {
    fn drop(&mut self) {
        if self.raw.is_null() || self.fatal {
            return;
        }
        let _one_at_a_time = LIFECYCLE.lock().unwrap_or_else(|p| p.into_inner());
        // SAFETY: a live instance, freed once.
        unsafe {
            match &self.fmu.functions {
                Functions::Two(f) => {
                    if self.initialised {
                        (f.terminate)(self.raw);
                    }
                    (f.free_instance)(self.raw);
                }
                Functions::Three(f) => {
                    if self.initialised {
                        (f.terminate)(self.raw);
                    }
                    (f.free_instance)(self.raw);
                }
            }
        }
    }
}
