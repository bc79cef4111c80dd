//! The C functions of FMI 2.0 and 3.0 co-simulation a master calls, as function pointers
//! read from the FMU's library (FMI 2.0 section 2.1 and 4.2, FMI 3.0 sections 2.2 and
//! 4.2).

use std::ffi::{c_char, c_int, c_uint, c_void};

use libloading::Library;

use super::FmiError;
use super::description::FmiVersion;

/// FMI 2's logger as the FMU calls it (variadic in the standard: the fixed arguments are
/// passed the same way on the platforms truckride builds for, and the message is shown
/// as the FMU wrote it, its `%` arguments unexpanded).
pub type Fmi2Logger = unsafe extern "C" fn(
    environment: *mut c_void,
    instance_name: *const c_char,
    status: c_int,
    category: *const c_char,
    message: *const c_char,
);

/// FMI 2's callback functions.
#[repr(C)]
pub struct Fmi2Callbacks {
    /// The logger.
    pub logger: Fmi2Logger,
    /// `calloc`.
    pub allocate_memory: unsafe extern "C" fn(usize, usize) -> *mut c_void,
    /// `free`.
    pub free_memory: unsafe extern "C" fn(*mut c_void),
    /// For asynchronous steps (not used: null).
    pub step_finished: *const c_void,
    /// Given back to the logger.
    pub environment: *mut c_void,
}

/// FMI 3's log-message callback.
pub type Fmi3Logger = unsafe extern "C" fn(
    environment: *mut c_void,
    status: c_int,
    category: *const c_char,
    message: *const c_char,
);

/// The FMI 2.0 co-simulation functions.
#[allow(missing_docs)]
pub struct Fmi2 {
    pub instantiate: unsafe extern "C" fn(
        *const c_char,
        c_int,
        *const c_char,
        *const c_char,
        *const Fmi2Callbacks,
        c_int,
        c_int,
    ) -> *mut c_void,
    pub setup_experiment: unsafe extern "C" fn(*mut c_void, c_int, f64, f64, c_int, f64) -> c_int,
    pub enter_initialization_mode: unsafe extern "C" fn(*mut c_void) -> c_int,
    pub exit_initialization_mode: unsafe extern "C" fn(*mut c_void) -> c_int,
    pub set_real: unsafe extern "C" fn(*mut c_void, *const c_uint, usize, *const f64) -> c_int,
    pub get_real: unsafe extern "C" fn(*mut c_void, *const c_uint, usize, *mut f64) -> c_int,
    pub do_step: unsafe extern "C" fn(*mut c_void, f64, f64, c_int) -> c_int,
    pub terminate: unsafe extern "C" fn(*mut c_void) -> c_int,
    pub free_instance: unsafe extern "C" fn(*mut c_void),
    /// Its state, where the FMU declares `canGetAndSetFMUstate`.
    pub state: Option<StateFunctions>,
}

/// `GetFMUstate`, `SetFMUstate` and `FreeFMUstate`, the same in FMI 2.0 (section 2.1.8)
/// and 3.0 (section 2.2.6, `fmi3...FMUState`): the instance, and the state's address.
#[allow(missing_docs)]
#[derive(Clone, Copy)]
pub struct StateFunctions {
    pub get: unsafe extern "C" fn(*mut c_void, *mut *mut c_void) -> c_int,
    pub set: unsafe extern "C" fn(*mut c_void, *mut c_void) -> c_int,
    pub free: unsafe extern "C" fn(*mut c_void, *mut *mut c_void) -> c_int,
}

/// The FMI 3.0 co-simulation functions.
#[allow(missing_docs)]
pub struct Fmi3 {
    pub instantiate_co_simulation: unsafe extern "C" fn(
        *const c_char,
        *const c_char,
        *const c_char,
        bool,
        bool,
        bool,
        bool,
        *const c_uint,
        usize,
        *mut c_void,
        Option<Fmi3Logger>,
        *const c_void,
    ) -> *mut c_void,
    pub enter_initialization_mode:
        unsafe extern "C" fn(*mut c_void, bool, f64, f64, bool, f64) -> c_int,
    pub exit_initialization_mode: unsafe extern "C" fn(*mut c_void) -> c_int,
    pub set_float64:
        unsafe extern "C" fn(*mut c_void, *const c_uint, usize, *const f64, usize) -> c_int,
    pub get_float64:
        unsafe extern "C" fn(*mut c_void, *const c_uint, usize, *mut f64, usize) -> c_int,
    #[allow(clippy::type_complexity)]
    pub do_step: unsafe extern "C" fn(
        *mut c_void,
        f64,
        f64,
        bool,
        *mut bool,
        *mut bool,
        *mut bool,
        *mut f64,
    ) -> c_int,
    pub terminate: unsafe extern "C" fn(*mut c_void) -> c_int,
    pub free_instance: unsafe extern "C" fn(*mut c_void),
    /// Its state, where the FMU declares `canGetAndSetFMUState`.
    pub state: Option<StateFunctions>,
}

impl Functions {
    /// The state functions, where the FMU has them.
    pub fn state(&self) -> Option<StateFunctions> {
        match self {
            Functions::Two(f) => f.state,
            Functions::Three(f) => f.state,
        }
    }
}

/// The functions of one version.
pub enum Functions {
    /// FMI 2.0.
    Two(Fmi2),
    /// FMI 3.0.
    Three(Fmi3),
}

/// Reads the functions a master calls from the library (`what` names the FMU); the state
/// functions where `with_state` (the FMU declares that it can get and set its state).
pub fn load(
    library: &Library,
    version: FmiVersion,
    what: &str,
    with_state: bool,
) -> Result<Functions, FmiError> {
    macro_rules! get {
        ($name:literal) => {{
            // SAFETY: the symbol is an FMI function of the type the standard gives it,
            // which the field it is stored in declares (the type `get` is asked for); the
            // library outlives the table (both are held by the same `Fmu`).
            let symbol = unsafe { library.get(concat!($name, "\0").as_bytes()) }.map_err(|e| {
                FmiError::Library {
                    fmu: what.to_string(),
                    problem: format!("it has no function {}: {e}", $name),
                }
            })?;
            *symbol
        }};
    }
    Ok(match version {
        FmiVersion::Two => Functions::Two(Fmi2 {
            instantiate: get!("fmi2Instantiate"),
            setup_experiment: get!("fmi2SetupExperiment"),
            enter_initialization_mode: get!("fmi2EnterInitializationMode"),
            exit_initialization_mode: get!("fmi2ExitInitializationMode"),
            set_real: get!("fmi2SetReal"),
            get_real: get!("fmi2GetReal"),
            do_step: get!("fmi2DoStep"),
            terminate: get!("fmi2Terminate"),
            free_instance: get!("fmi2FreeInstance"),
            state: if with_state {
                Some(StateFunctions {
                    get: get!("fmi2GetFMUstate"),
                    set: get!("fmi2SetFMUstate"),
                    free: get!("fmi2FreeFMUstate"),
                })
            } else {
                None
            },
        }),
        FmiVersion::Three => Functions::Three(Fmi3 {
            instantiate_co_simulation: get!("fmi3InstantiateCoSimulation"),
            enter_initialization_mode: get!("fmi3EnterInitializationMode"),
            exit_initialization_mode: get!("fmi3ExitInitializationMode"),
            set_float64: get!("fmi3SetFloat64"),
            get_float64: get!("fmi3GetFloat64"),
            do_step: get!("fmi3DoStep"),
            terminate: get!("fmi3Terminate"),
            free_instance: get!("fmi3FreeInstance"),
            state: if with_state {
                Some(StateFunctions {
                    get: get!("fmi3GetFMUState"),
                    set: get!("fmi3SetFMUState"),
                    free: get!("fmi3FreeFMUState"),
                })
            } else {
                None
            },
        }),
    })
}

/// A status's name (FMI 2 and 3 share the first five).
pub fn status_name(status: c_int) -> &'static str {
    match status {
        0 => "OK",
        1 => "Warning",
        2 => "Discard",
        3 => "Error",
        4 => "Fatal",
        5 => "Pending",
        _ => "an unknown status",
    }
}
