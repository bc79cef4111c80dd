//! Karnopp's skyhook as a semi-active damper's force (the controller of
//! `models/fmu/skyhook_damper.py`), behind the FMI 2.0 co-simulation functions a force
//! element calls: instantiate, set up, initialise, set and get reals, step, terminate,
//! free. Value references: 0 `rate_m_s`, 1 `child_velocity_m_s` (inputs), 2 `c_sky`,
//! 3 `c_min`, 4 `c_max`, 5 `on_off`, 6 `force_max_n` (parameters), 7 `force_n` (output).
//! A bench component, not a complete FMU (the functions a force element does not call are
//! not exported).

#![allow(non_snake_case, clippy::missing_safety_doc)]

use std::ffi::{c_char, c_int, c_uint, c_void};

const OK: c_int = 0;
const ERROR: c_int = 3;
const VARIABLES: usize = 8;

struct Damper {
    values: [f64; VARIABLES],
}

impl Damper {
    fn force_n(&self) -> f64 {
        let [
            rate,
            child_velocity,
            c_sky,
            c_min,
            c_max,
            on_off,
            force_max_n,
            _,
        ] = self.values;
        let demand = -c_sky * child_velocity;
        let c = if demand * rate >= 0.0 {
            c_min
        } else if on_off != 0.0 {
            c_max
        } else {
            (-demand / rate).clamp(c_min, c_max)
        };
        (-c * rate).clamp(-force_max_n, force_max_n)
    }
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2Instantiate(
    _name: *const c_char,
    _kind: c_int,
    _guid: *const c_char,
    _resources: *const c_char,
    _callbacks: *const c_void,
    _visible: c_int,
    _logging: c_int,
) -> *mut c_void {
    let damper = Box::new(Damper {
        values: [0.0, 0.0, 4000.0, 300.0, 6000.0, 0.0, 1.0e12, 0.0],
    });
    Box::into_raw(damper) as *mut c_void
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2FreeInstance(c: *mut c_void) {
    if !c.is_null() {
        // SAFETY: made by `fmi2Instantiate`, freed once by the master.
        drop(unsafe { Box::from_raw(c as *mut Damper) });
    }
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetupExperiment(
    _: *mut c_void,
    _: c_int,
    _: f64,
    _: f64,
    _: c_int,
    _: f64,
) -> c_int {
    OK
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2EnterInitializationMode(_: *mut c_void) -> c_int {
    OK
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2ExitInitializationMode(_: *mut c_void) -> c_int {
    OK
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2Terminate(_: *mut c_void) -> c_int {
    OK
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetReal(
    c: *mut c_void,
    vr: *const c_uint,
    n: usize,
    values: *const f64,
) -> c_int {
    // SAFETY: the master's instance and arrays of `n`.
    let (d, vr, values) = unsafe {
        (
            &mut *(c as *mut Damper),
            std::slice::from_raw_parts(vr, n),
            std::slice::from_raw_parts(values, n),
        )
    };
    for (&r, &v) in vr.iter().zip(values) {
        match d.values.get_mut(r as usize) {
            Some(slot) if (r as usize) < VARIABLES - 1 => *slot = v,
            _ => return ERROR,
        }
    }
    OK
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetReal(
    c: *mut c_void,
    vr: *const c_uint,
    n: usize,
    values: *mut f64,
) -> c_int {
    // SAFETY: as `fmi2SetReal`.
    let (d, vr, values) = unsafe {
        (
            &*(c as *const Damper),
            std::slice::from_raw_parts(vr, n),
            std::slice::from_raw_parts_mut(values, n),
        )
    };
    for (&r, v) in vr.iter().zip(values) {
        match d.values.get(r as usize) {
            Some(x) => *v = *x,
            None => return ERROR,
        }
    }
    OK
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2DoStep(c: *mut c_void, _t: f64, _h: f64, _no_set: c_int) -> c_int {
    // SAFETY: the master's instance.
    let d = unsafe { &mut *(c as *mut Damper) };
    d.values[7] = d.force_n();
    OK
}
