//! FMI 2.0 co-simulation: `fmi2Instantiate` to `fmi2FreeInstance`, the getters and
//! setters of reals and booleans, `fmi2DoStep`, and the FMU state for rollback.

use std::ffi::{CString, c_char, c_int, c_uint, c_void};

use truckride::cosim::CoSimError;

use truckride::cosim::Instance as TruckInstance;

use crate::slave::{
    Slave, Status, free_handle, get_each, guard, new_handle, set_each, slice, slice_mut, text,
};

type Component = *mut c_void;
type FmuState = *mut c_void;
type ValueReference = c_uint;
type Boolean = c_int;

/// FMI 2's logger: `(environment, instance name, status, category, format, ...)`.
type LoggerFn = Option<
    unsafe extern "C" fn(*mut c_void, *const c_char, c_int, *const c_char, *const c_char, ...),
>;

/// `fmi2CallbackFunctions`.
#[repr(C)]
pub struct CallbackFunctions {
    logger: LoggerFn,
    allocate_memory: Option<unsafe extern "C" fn(usize, usize) -> *mut c_void>,
    free_memory: Option<unsafe extern "C" fn(*mut c_void)>,
    step_finished: Option<unsafe extern "C" fn(*mut c_void, c_int)>,
    component_environment: *mut c_void,
}

const CO_SIMULATION: c_int = 1;

fn handle(c: Component) -> *mut Slave {
    c.cast()
}

fn c_text(s: &str) -> CString {
    CString::new(s.replace('\0', " ")).expect("no NUL left")
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2GetTypesPlatform() -> *const c_char {
    c"default".as_ptr()
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2GetVersion() -> *const c_char {
    c"2.0".as_ptr()
}

/// # Safety
/// The pointers are as FMI 2.0 says.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2Instantiate(
    instance_name: *const c_char,
    fmu_type: c_int,
    guid: *const c_char,
    resource_location: *const c_char,
    functions: *const CallbackFunctions,
    _visible: Boolean,
    _logging_on: Boolean,
) -> Component {
    let (logger, env) = if functions.is_null() {
        (None, std::ptr::null_mut())
    } else {
        // SAFETY: a non-null pointer to the master's callbacks.
        let f = unsafe { &*functions };
        (f.logger, f.component_environment)
    };
    // SAFETY: NUL-terminated strings or null.
    let name = unsafe { text(instance_name) }
        .unwrap_or("truckride")
        .to_string();
    let c_name = c_text(&name);
    let log: crate::slave::Logger = Box::new(move |status, category, message| {
        if let Some(logger) = logger {
            // The message is the format, its `%` doubled and no argument after it: a C
            // master formats it back to the text, one that cannot format (FMPy's ctypes)
            // reads the text itself.
            let (category, message) = (c_text(category), c_text(&message.replace('%', "%%")));
            // SAFETY: the master's logger, called as FMI 2 says.
            unsafe {
                logger(
                    env,
                    c_name.as_ptr(),
                    status as c_int,
                    category.as_ptr(),
                    message.as_ptr(),
                )
            };
        }
    });
    if fmu_type != CO_SIMULATION {
        log(
            Status::Error,
            "logStatusError",
            "truckride's FMU is for co-simulation only, not model exchange",
        );
        return std::ptr::null_mut();
    }
    // SAFETY: NUL-terminated strings or null.
    let (token, location) = unsafe { (text(guid), text(resource_location)) };
    new_handle(name, token, location, "fmi2Instantiate", log).cast()
}

/// # Safety
/// `c` is null or an instance of ours, not used after.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2FreeInstance(c: Component) {
    // SAFETY: as the caller says.
    unsafe { free_handle(handle(c)) }
}

/// # Safety
/// `c` is null or an instance of ours.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetDebugLogging(
    c: Component,
    _logging_on: Boolean,
    _n: usize,
    _categories: *const *const c_char,
) -> c_int {
    // Errors and warnings are always sent; there is nothing more to say.
    unsafe { guard(handle(c), |_| Ok(Status::Ok)) as c_int }
}

/// # Safety
/// `c` is null or an instance of ours.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetupExperiment(
    c: Component,
    _tolerance_defined: Boolean,
    _tolerance: f64,
    start_time: f64,
    stop_time_defined: Boolean,
    stop_time: f64,
) -> c_int {
    unsafe {
        guard(handle(c), |s| {
            s.instance
                .set_experiment(start_time, (stop_time_defined != 0).then_some(stop_time))?;
            Ok(Status::Ok)
        }) as c_int
    }
}

macro_rules! lifecycle {
    ($name:ident, $method:ident) => {
        /// # Safety
        /// `c` is null or an instance of ours.
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn $name(c: Component) -> c_int {
            unsafe {
                guard(handle(c), |s| {
                    s.instance.$method()?;
                    Ok(Status::Ok)
                }) as c_int
            }
        }
    };
}

lifecycle!(fmi2EnterInitializationMode, enter_initialisation);
lifecycle!(fmi2ExitInitializationMode, exit_initialisation);
lifecycle!(fmi2Terminate, terminate);

/// # Safety
/// `c` is null or an instance of ours.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2Reset(c: Component) -> c_int {
    unsafe {
        guard(handle(c), |s| {
            s.instance.reset();
            Ok(Status::Ok)
        }) as c_int
    }
}

/// A getter and a setter of one type: each reference's value.
macro_rules! accessors {
    ($get:ident, $set:ident, $t:ty, $read:expr, $write:expr) => {
        /// # Safety
        /// The arrays hold `n` values.
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn $get(
            c: Component,
            vr: *const ValueReference,
            n: usize,
            value: *mut $t,
        ) -> c_int {
            unsafe {
                guard(handle(c), |s| {
                    get_each(s, slice(vr, n)?, slice_mut(value, n)?, $read)
                }) as c_int
            }
        }

        /// # Safety
        /// The arrays hold `n` values.
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn $set(
            c: Component,
            vr: *const ValueReference,
            n: usize,
            value: *const $t,
        ) -> c_int {
            unsafe {
                guard(handle(c), |s| {
                    set_each(s, slice(vr, n)?, slice(value, n)?, $write)
                }) as c_int
            }
        }
    };
}

accessors!(
    fmi2GetReal,
    fmi2SetReal,
    f64,
    TruckInstance::get_real,
    TruckInstance::set_real
);
accessors!(
    fmi2GetBoolean,
    fmi2SetBoolean,
    Boolean,
    |i, r| i.get_boolean(r).map(Boolean::from),
    |i, r, v: Boolean| i.set_boolean(r, v != 0)
);

/// No integer variables: any reference is refused by its name.
fn none_of(s: &mut Slave, vr: &[ValueReference], kind: &str) -> Result<Status, CoSimError> {
    match vr.first() {
        None => Ok(Status::Ok),
        Some(r) => Err(CoSimError::Use(match s.instance.variables().get(*r) {
            Some(v) => format!("{} is not {kind}", v.name),
            None => format!("value reference {r} is not a variable of this FMU"),
        })),
    }
}

macro_rules! no_variables {
    ($name:ident, $t:ty, $kind:literal) => {
        /// # Safety
        /// The arrays hold `n` values.
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn $name(
            c: Component,
            vr: *const ValueReference,
            n: usize,
            _value: $t,
        ) -> c_int {
            unsafe { guard(handle(c), |s| none_of(s, slice(vr, n)?, $kind)) as c_int }
        }
    };
}

no_variables!(fmi2GetInteger, *mut c_int, "an integer");
no_variables!(fmi2SetInteger, *const c_int, "an integer");

/// # Safety
/// The arrays hold `n` values.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetString(
    c: Component,
    vr: *const ValueReference,
    n: usize,
    value: *mut *const c_char,
) -> c_int {
    unsafe {
        guard(handle(c), |s| {
            let strings = s.strings(slice(vr, n)?)?;
            slice_mut(value, n)?.copy_from_slice(&strings);
            Ok(Status::Ok)
        }) as c_int
    }
}

/// # Safety
/// The arrays hold `n` values, each a NUL-terminated string.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetString(
    c: Component,
    vr: *const ValueReference,
    n: usize,
    value: *const *const c_char,
) -> c_int {
    unsafe {
        guard(handle(c), |s| {
            s.set_strings(slice(vr, n)?, slice(value, n)?)?;
            Ok(Status::Ok)
        }) as c_int
    }
}

/// # Safety
/// `c` is null or an instance of ours.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2DoStep(
    c: Component,
    current_communication_point: f64,
    communication_step_size: f64,
    _no_set_fmu_state_prior: Boolean,
) -> c_int {
    unsafe {
        guard(handle(c), |s| {
            s.instance
                .do_step(current_communication_point, communication_step_size)?;
            Ok(Status::Ok)
        }) as c_int
    }
}

/// # Safety
/// `state` is null or points at a state pointer (null or one this instance gave).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetFMUstate(c: Component, state: *mut FmuState) -> c_int {
    unsafe { guard(handle(c), |s| s.get_state(state, "fmi2GetFMUstate")) as c_int }
}

/// # Safety
/// `c` is null or an instance of ours; `state` any pointer (one not given by this
/// library, or freed, is refused).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetFMUstate(c: Component, state: FmuState) -> c_int {
    unsafe { guard(handle(c), |s| s.set_state(state, "fmi2SetFMUstate")) as c_int }
}

/// # Safety
/// `state` is null or points at a state pointer (null or one this instance gave).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2FreeFMUstate(c: Component, state: *mut FmuState) -> c_int {
    unsafe {
        guard(handle(c), |s| {
            if !state.is_null() && !(*state).is_null() {
                s.free_state(*state as usize, "fmi2FreeFMUstate")?;
                *state = std::ptr::null_mut();
            }
            Ok(Status::Ok)
        }) as c_int
    }
}

macro_rules! unsupported {
    ($name:ident, $what:literal $(, $arg:ty)*) => {
        /// Not supported (the model description declares it so).
        ///
        /// # Safety
        /// `c` is null or an instance of ours.
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn $name(c: Component $(, _: $arg)*) -> c_int {
            unsafe {
                guard(handle(c), |_| {
                    Err(CoSimError::Use(concat!($what, " is not supported by truckride's FMU").into()))
                }) as c_int
            }
        }
    };
}

unsupported!(
    fmi2SerializedFMUstateSize,
    "serialising the FMU state",
    FmuState,
    *mut usize
);
unsupported!(
    fmi2SerializeFMUstate,
    "serialising the FMU state",
    FmuState,
    *mut c_char,
    usize
);
unsupported!(
    fmi2DeSerializeFMUstate,
    "serialising the FMU state",
    *const c_char,
    usize,
    *mut FmuState
);
unsupported!(
    fmi2GetDirectionalDerivative,
    "a directional derivative",
    *const ValueReference,
    usize,
    *const ValueReference,
    usize,
    *const f64,
    *mut f64
);
unsupported!(
    fmi2SetRealInputDerivatives,
    "interpolating inputs",
    *const ValueReference,
    usize,
    *const c_int,
    *const f64
);
unsupported!(
    fmi2GetRealOutputDerivatives,
    "an output derivative",
    *const ValueReference,
    usize,
    *const c_int,
    *mut f64
);
unsupported!(fmi2CancelStep, "an asynchronous step");
unsupported!(
    fmi2GetStatus,
    "an asynchronous step's status",
    c_int,
    *mut c_int
);
unsupported!(
    fmi2GetRealStatus,
    "an asynchronous step's status",
    c_int,
    *mut f64
);
unsupported!(
    fmi2GetIntegerStatus,
    "an asynchronous step's status",
    c_int,
    *mut c_int
);
unsupported!(
    fmi2GetBooleanStatus,
    "an asynchronous step's status",
    c_int,
    *mut Boolean
);
unsupported!(
    fmi2GetStringStatus,
    "an asynchronous step's status",
    c_int,
    *mut *const c_char
);
