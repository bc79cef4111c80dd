//! FMI 3.0 co-simulation: `fmi3InstantiateCoSimulation` to `fmi3FreeInstance`, the
//! getters and setters of `Float64` and `Boolean`, `fmi3DoStep`, and the FMU state for
//! rollback. Model exchange, scheduled execution, event mode and clocks are not offered.

use std::ffi::{CString, c_char, c_void};

use truckride::cosim::CoSimError;

use truckride::cosim::Instance as TruckInstance;

use crate::slave::{
    Slave, Status, free_handle, get_each, guard, new_handle, set_each, slice, slice_mut, text,
};

type Instance = *mut c_void;
type FmuState = *mut c_void;
type ValueReference = u32;

/// FMI 3's logger: `(environment, status, category, message)`.
type LogMessage = Option<unsafe extern "C" fn(*mut c_void, i32, *const c_char, *const c_char)>;

fn handle(c: Instance) -> *mut Slave {
    c.cast()
}

fn c_text(s: &str) -> CString {
    CString::new(s.replace('\0', " ")).expect("no NUL left")
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi3GetVersion() -> *const c_char {
    c"3.0".as_ptr()
}

/// # Safety
/// The pointers are as FMI 3.0 says.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3InstantiateCoSimulation(
    instance_name: *const c_char,
    instantiation_token: *const c_char,
    resource_path: *const c_char,
    _visible: bool,
    _logging_on: bool,
    event_mode_used: bool,
    _early_return_allowed: bool,
    _required_intermediate_variables: *const ValueReference,
    _n_required_intermediate_variables: usize,
    instance_environment: *mut c_void,
    log_message: LogMessage,
    _intermediate_update: *mut c_void,
) -> Instance {
    let env = instance_environment as usize;
    let log: crate::slave::Logger = Box::new(move |status, category, message| {
        if let Some(logger) = log_message {
            let (category, message) = (c_text(category), c_text(message));
            // SAFETY: the master's logger, with its own environment.
            unsafe {
                logger(
                    env as *mut c_void,
                    status as i32,
                    category.as_ptr(),
                    message.as_ptr(),
                )
            };
        }
    });
    // SAFETY: NUL-terminated strings or null.
    let name = unsafe { text(instance_name) }
        .unwrap_or("truckride")
        .to_string();
    if event_mode_used {
        log(
            Status::Error,
            "logStatusError",
            "truckride's FMU has no event mode",
        );
        return std::ptr::null_mut();
    }
    // SAFETY: NUL-terminated strings or null.
    let (token, path) = unsafe { (text(instantiation_token), text(resource_path)) };
    new_handle(name, token, path, "fmi3InstantiateCoSimulation", log).cast()
}

/// # Safety
/// `c` is null or an instance of ours, not used after.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3FreeInstance(c: Instance) {
    // SAFETY: as the caller says.
    unsafe { free_handle(handle(c)) }
}

/// # Safety
/// `c` is null or an instance of ours.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SetDebugLogging(
    c: Instance,
    _logging_on: bool,
    _n: usize,
    _categories: *const *const c_char,
) -> i32 {
    unsafe { guard(handle(c), |_| Ok(Status::Ok)) as i32 }
}

/// # Safety
/// `c` is null or an instance of ours.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3EnterInitializationMode(
    c: Instance,
    _tolerance_defined: bool,
    _tolerance: f64,
    start_time: f64,
    stop_time_defined: bool,
    stop_time: f64,
) -> i32 {
    unsafe {
        guard(handle(c), |s| {
            s.instance
                .set_experiment(start_time, stop_time_defined.then_some(stop_time))?;
            s.instance.enter_initialisation()?;
            Ok(Status::Ok)
        }) as i32
    }
}

macro_rules! lifecycle {
    ($name:ident, $method:ident) => {
        /// # Safety
        /// `c` is null or an instance of ours.
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn $name(c: Instance) -> i32 {
            unsafe {
                guard(handle(c), |s| {
                    s.instance.$method()?;
                    Ok(Status::Ok)
                }) as i32
            }
        }
    };
}

lifecycle!(fmi3ExitInitializationMode, exit_initialisation);
lifecycle!(fmi3Terminate, terminate);

/// # Safety
/// `c` is null or an instance of ours.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3Reset(c: Instance) -> i32 {
    unsafe {
        guard(handle(c), |s| {
            s.instance.reset();
            Ok(Status::Ok)
        }) as i32
    }
}

/// A getter and a setter of one type: each reference's value, every variable a scalar.
macro_rules! accessors {
    ($get:ident, $set:ident, $t:ty, $read:expr, $write:expr) => {
        /// # Safety
        /// The arrays hold their lengths' values.
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn $get(
            c: Instance,
            vr: *const ValueReference,
            n_vr: usize,
            values: *mut $t,
            n_values: usize,
        ) -> i32 {
            unsafe {
                guard(handle(c), |s| {
                    scalars(n_vr, n_values)?;
                    get_each(s, slice(vr, n_vr)?, slice_mut(values, n_values)?, $read)
                }) as i32
            }
        }

        /// # Safety
        /// The arrays hold their lengths' values.
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn $set(
            c: Instance,
            vr: *const ValueReference,
            n_vr: usize,
            values: *const $t,
            n_values: usize,
        ) -> i32 {
            unsafe {
                guard(handle(c), |s| {
                    scalars(n_vr, n_values)?;
                    set_each(s, slice(vr, n_vr)?, slice(values, n_values)?, $write)
                }) as i32
            }
        }
    };
}

accessors!(
    fmi3GetFloat64,
    fmi3SetFloat64,
    f64,
    TruckInstance::get_real,
    TruckInstance::set_real
);
accessors!(
    fmi3GetBoolean,
    fmi3SetBoolean,
    bool,
    |i, r| i.get_boolean(r),
    TruckInstance::set_boolean
);

/// # Safety
/// The arrays hold their lengths' values.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetString(
    c: Instance,
    vr: *const ValueReference,
    n_vr: usize,
    values: *mut *const c_char,
    n_values: usize,
) -> i32 {
    unsafe {
        guard(handle(c), |s| {
            scalars(n_vr, n_values)?;
            let strings = s.strings(slice(vr, n_vr)?)?;
            slice_mut(values, n_values)?.copy_from_slice(&strings);
            Ok(Status::Ok)
        }) as i32
    }
}

/// # Safety
/// The arrays hold their lengths' values, each a NUL-terminated string.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SetString(
    c: Instance,
    vr: *const ValueReference,
    n_vr: usize,
    values: *const *const c_char,
    n_values: usize,
) -> i32 {
    unsafe {
        guard(handle(c), |s| {
            scalars(n_vr, n_values)?;
            s.set_strings(slice(vr, n_vr)?, slice(values, n_values)?)?;
            Ok(Status::Ok)
        }) as i32
    }
}

/// Every variable is a scalar: as many values as references.
fn scalars(n_vr: usize, n_values: usize) -> Result<(), CoSimError> {
    if n_vr != n_values {
        return Err(CoSimError::Use(format!(
            "{n_vr} value references and {n_values} values: every variable is a scalar"
        )));
    }
    Ok(())
}

/// # Safety
/// The pointers are null or writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3DoStep(
    c: Instance,
    current_communication_point: f64,
    communication_step_size: f64,
    _no_set_fmu_state_prior: bool,
    event_handling_needed: *mut bool,
    terminate_simulation: *mut bool,
    early_return: *mut bool,
    last_successful_time: *mut f64,
) -> i32 {
    unsafe {
        for flag in [event_handling_needed, terminate_simulation, early_return] {
            if !flag.is_null() {
                *flag = false;
            }
        }
        if !last_successful_time.is_null() {
            *last_successful_time = current_communication_point;
        }
        let status = guard(handle(c), |s| {
            s.instance
                .do_step(current_communication_point, communication_step_size)?;
            Ok(Status::Ok)
        });
        if status == Status::Ok && !last_successful_time.is_null() {
            *last_successful_time = current_communication_point + communication_step_size;
        }
        status as i32
    }
}

/// # Safety
/// `state` is null or points at a state pointer (null or one this instance gave).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetFMUState(c: Instance, state: *mut FmuState) -> i32 {
    unsafe { guard(handle(c), |s| s.get_state(state, "fmi3GetFMUState")) as i32 }
}

/// # Safety
/// `c` is null or an instance of ours; `state` any pointer (one not given by this
/// library, or freed, is refused).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SetFMUState(c: Instance, state: FmuState) -> i32 {
    unsafe { guard(handle(c), |s| s.set_state(state, "fmi3SetFMUState")) as i32 }
}

/// # Safety
/// `state` is null or points at a state pointer (null or one this instance gave).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3FreeFMUState(c: Instance, state: *mut FmuState) -> i32 {
    unsafe {
        guard(handle(c), |s| {
            if !state.is_null() && !(*state).is_null() {
                s.free_state(*state as usize, "fmi3FreeFMUState")?;
                *state = std::ptr::null_mut();
            }
            Ok(Status::Ok)
        }) as i32
    }
}

/// Instantiations this FMU does not offer: null, as FMI 3 asks.
#[unsafe(no_mangle)]
pub extern "C" fn fmi3InstantiateModelExchange(
    _instance_name: *const c_char,
    _instantiation_token: *const c_char,
    _resource_path: *const c_char,
    _visible: bool,
    _logging_on: bool,
    _instance_environment: *mut c_void,
    _log_message: LogMessage,
) -> Instance {
    std::ptr::null_mut()
}

/// Scheduled execution is not offered: null.
#[unsafe(no_mangle)]
#[allow(clippy::too_many_arguments)]
pub extern "C" fn fmi3InstantiateScheduledExecution(
    _instance_name: *const c_char,
    _instantiation_token: *const c_char,
    _resource_path: *const c_char,
    _visible: bool,
    _logging_on: bool,
    _instance_environment: *mut c_void,
    _log_message: LogMessage,
    _clock_update: *mut c_void,
    _lock_preemption: *mut c_void,
    _unlock_preemption: *mut c_void,
) -> Instance {
    std::ptr::null_mut()
}

mod unsupported;
