//! What both FMI versions share: the instance behind a handle, its logger, the status
//! codes, and the guard that keeps errors and panics on this side of the C ABI.

use std::ffi::{CStr, c_char};
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::{Path, PathBuf};

use std::collections::HashSet;
use std::ffi::c_void;
use std::sync::Mutex;

use truckride::cosim::{CoSimError, Instance, InstanceState, model_description};

/// Every state an instance of this library gave and did not yet free (its address): a
/// state handed back is checked against it (one freed, or never ours, is refused, not
/// read).
static LIVE_STATES: Mutex<Option<HashSet<usize>>> = Mutex::new(None);

fn live_states<T>(f: impl FnOnce(&mut HashSet<usize>) -> T) -> T {
    let mut guard = LIVE_STATES.lock().unwrap_or_else(|p| p.into_inner());
    f(guard.get_or_insert_with(HashSet::new))
}

/// An FMI status (the first five codes are the same in FMI 2 and 3).
#[repr(i32)]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Status {
    /// All well.
    Ok = 0,
    /// All well, with something to say.
    Warning = 1,
    /// The step was not taken.
    Discard = 2,
    /// The call failed; the instance may be reset or freed.
    Error = 3,
    /// The instance is unusable.
    Fatal = 4,
}

/// Sends a message to the master.
pub type Logger = Box<dyn Fn(Status, &str, &str)>;

/// An instance with its name, its logger and whether a panic left it unusable.
pub struct Slave {
    /// The truck.
    pub instance: Instance,
    /// The master's name for it.
    pub name: String,
    log: Logger,
    broken: bool,
    /// The strings last handed to the master (valid until its next call, as FMI asks).
    strings: Vec<std::ffi::CString>,
    /// The states it gave and the master did not free: freed with it (FMI 2.0 section
    /// 2.1.5: freeing an instance frees what its functions allocated).
    states: Vec<usize>,
}

impl Drop for Slave {
    fn drop(&mut self) {
        for address in std::mem::take(&mut self.states) {
            live_states(|l| l.remove(&address));
            // SAFETY: a state this instance gave, not freed (it is in its list).
            drop(unsafe { Box::from_raw(address as *mut InstanceState) });
        }
    }
}

impl Slave {
    /// Reads the truck in `resources` and checks it is the one the master's description
    /// declares (`token`); an error is logged and `None` returned.
    pub fn instantiate(name: String, token: &str, resources: &Path, log: Logger) -> Option<Self> {
        let made = catch_unwind(AssertUnwindSafe(|| -> Result<Instance, CoSimError> {
            let mut instance = Instance::instantiate(resources)?;
            let own = model_description::token(instance.config(), instance.variables());
            if own != token {
                return Err(CoSimError::Resources {
                    problem: format!(
                        "{}: the resources are of token {own}, the model description of {token} (resources of another export?)",
                        resources.display()
                    ),
                });
            }
            for w in instance.take_warnings() {
                log(Status::Warning, "logStatusWarning", &w);
            }
            Ok(instance)
        }));
        match made {
            Ok(Ok(instance)) => Some(Slave {
                instance,
                name,
                log,
                broken: false,
                strings: Vec::new(),
                states: Vec::new(),
            }),
            Ok(Err(e)) => {
                log(Status::Error, "logStatusError", &e.to_string());
                None
            }
            Err(panic) => {
                log(Status::Fatal, "logStatusFatal", &panic_text(&*panic));
                None
            }
        }
    }

    /// The strings of `references`, as C strings that live until the next call.
    pub fn strings(&mut self, references: &[u32]) -> Result<Vec<*const c_char>, CoSimError> {
        self.strings.clear();
        for r in references {
            let text = self.instance.get_string(*r)?.replace('\0', " ");
            self.strings
                .push(std::ffi::CString::new(text).expect("no NUL left"));
        }
        Ok(self.strings.iter().map(|s| s.as_ptr()).collect())
    }

    /// Sets strings from C strings.
    ///
    /// # Safety
    /// Each pointer is null or NUL-terminated.
    pub unsafe fn set_strings(
        &mut self,
        references: &[u32],
        values: &[*const c_char],
    ) -> Result<(), CoSimError> {
        for (r, v) in references.iter().zip(values) {
            // SAFETY: as the caller says.
            let Some(text) = (unsafe { text(*v) }) else {
                return Err(CoSimError::Use(format!(
                    "value reference {r}: a string that is null or not UTF-8"
                )));
            };
            self.instance.set_string(*r, text)?;
        }
        Ok(())
    }

    /// Gives the master the instance's state at `*state` (a state it hands back there is
    /// overwritten: freed, and a new one given).
    ///
    /// # Safety
    /// `state` is null or points at a state pointer (null or one of ours).
    pub unsafe fn get_state(
        &mut self,
        state: *mut *mut c_void,
        call: &str,
    ) -> Result<Status, CoSimError> {
        if state.is_null() {
            return Err(CoSimError::Use(format!("{call}: a null state pointer")));
        }
        let saved = self.instance.state()?;
        // SAFETY: as the caller says.
        let old = unsafe { *state } as usize;
        if old != 0 {
            self.free_state(old, call)?;
        }
        let address = Box::into_raw(Box::new(saved)) as usize;
        live_states(|l| l.insert(address));
        self.states.push(address);
        // SAFETY: as the caller says.
        unsafe { *state = address as *mut c_void };
        Ok(Status::Ok)
    }

    /// Sets the instance to a state an instance of this library gave (this one, or
    /// another of the same truck and parameters).
    pub fn set_state(&mut self, state: *mut c_void, call: &str) -> Result<Status, CoSimError> {
        let address = state as usize;
        if !live_states(|l| l.contains(&address)) {
            return Err(CoSimError::Use(format!(
                "{call}: not a state this FMU gave, or one already freed"
            )));
        }
        // SAFETY: a live state of this library (in the registry, so not freed).
        let saved = unsafe { &*(address as *const InstanceState) };
        self.instance.set_state(saved)?;
        Ok(Status::Ok)
    }

    /// Frees a state this instance gave.
    pub fn free_state(&mut self, address: usize, call: &str) -> Result<Status, CoSimError> {
        let Some(at) = self.states.iter().position(|a| *a == address) else {
            return Err(CoSimError::Use(format!(
                "{call}: not a state this instance gave, or one already freed"
            )));
        };
        self.states.swap_remove(at);
        live_states(|l| l.remove(&address));
        // SAFETY: a state this instance gave, not freed (it was in its list).
        drop(unsafe { Box::from_raw(address as *mut InstanceState) });
        Ok(Status::Ok)
    }

    /// Sends a message.
    pub fn log(&self, status: Status, message: &str) {
        let category = match status {
            Status::Ok => "logAll",
            Status::Warning => "logStatusWarning",
            Status::Discard => "logStatusDiscard",
            Status::Error => "logStatusError",
            Status::Fatal => "logStatusFatal",
        };
        (self.log)(status, category, message);
    }
}

/// A new instance for the master, from its strings: the token and the resource location
/// (`what` names them in the message when one is missing), as a handle; null, with the
/// error logged, when an instance cannot be made.
pub fn new_handle(
    name: String,
    token: Option<&str>,
    location: Option<&str>,
    what: &str,
    log: Logger,
) -> *mut Slave {
    let (Some(token), Some(location)) = (token, location) else {
        log(
            Status::Error,
            "logStatusError",
            &format!("{what}: no token or no resource location"),
        );
        return std::ptr::null_mut();
    };
    let folder = match resource_folder(location) {
        Ok(f) => f,
        Err(e) => {
            log(Status::Error, "logStatusError", &e.to_string());
            return std::ptr::null_mut();
        }
    };
    match Slave::instantiate(name, token, &folder, log) {
        Some(s) => Box::into_raw(Box::new(s)),
        None => std::ptr::null_mut(),
    }
}

/// Frees a handle of ours (null: nothing); a panic in the drop stays here.
///
/// # Safety
/// `handle` is null or from [`new_handle`], not used after.
pub unsafe fn free_handle(handle: *mut Slave) {
    if !handle.is_null() {
        // SAFETY: ours, from Box::into_raw.
        let _ = catch_unwind(AssertUnwindSafe(|| drop(unsafe { Box::from_raw(handle) })));
    }
}

/// Reads each reference into `out` with `get`.
pub fn get_each<T>(
    slave: &mut Slave,
    references: &[u32],
    out: &mut [T],
    get: impl Fn(&mut Instance, u32) -> Result<T, CoSimError>,
) -> Result<Status, CoSimError> {
    for (r, v) in references.iter().zip(out) {
        *v = get(&mut slave.instance, *r)?;
    }
    Ok(Status::Ok)
}

/// Sets each reference from `values` with `set`.
pub fn set_each<T: Copy>(
    slave: &mut Slave,
    references: &[u32],
    values: &[T],
    set: impl Fn(&mut Instance, u32, T) -> Result<(), CoSimError>,
) -> Result<Status, CoSimError> {
    for (r, v) in references.iter().zip(values) {
        set(&mut slave.instance, *r, *v)?;
    }
    Ok(Status::Ok)
}

/// Runs `f` on the slave behind `handle`: an error is logged and returned as `Error`, a
/// panic as `Fatal` (the slave refuses every later call). A null handle is an error.
///
/// # Safety
/// `handle` is null or a pointer this library returned from an instantiation and did
/// not free.
pub unsafe fn guard(
    handle: *mut Slave,
    f: impl FnOnce(&mut Slave) -> Result<Status, CoSimError>,
) -> Status {
    if handle.is_null() {
        return Status::Error;
    }
    // SAFETY: the caller passes a live handle of ours.
    let slave = unsafe { &mut *handle };
    if slave.broken {
        slave.log(
            Status::Fatal,
            "an earlier call failed inside the FMU; free it",
        );
        return Status::Fatal;
    }
    match catch_unwind(AssertUnwindSafe(|| {
        let r = f(slave);
        for w in slave.instance.take_warnings() {
            slave.log(Status::Warning, &w);
        }
        r
    })) {
        Ok(Ok(s)) => s,
        Ok(Err(e)) => {
            slave.log(Status::Error, &e.to_string());
            Status::Error
        }
        Err(panic) => {
            slave.broken = true;
            slave.log(Status::Fatal, &panic_text(&*panic));
            Status::Fatal
        }
    }
}

fn panic_text(panic: &(dyn std::any::Any + Send)) -> String {
    let what = panic
        .downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| panic.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "unknown".into());
    format!("internal error in truckride's FMU (please report it): {what}")
}

/// A C string, or `None` for a null pointer or text that is not UTF-8.
///
/// # Safety
/// `s` is null or a NUL-terminated string.
pub unsafe fn text<'a>(s: *const c_char) -> Option<&'a str> {
    if s.is_null() {
        return None;
    }
    // SAFETY: non-null and NUL-terminated, as the caller says.
    unsafe { CStr::from_ptr(s) }.to_str().ok()
}

/// The folder of a resource location: FMI 2's URI (`file:///a/b`, `file://localhost/a`,
/// `file:/a`, percent-encoded) or FMI 3's path.
pub fn resource_folder(location: &str) -> Result<PathBuf, CoSimError> {
    let Some(rest) = location.strip_prefix("file:") else {
        return Ok(PathBuf::from(location));
    };
    let path = if let Some(r) = rest.strip_prefix("//") {
        match r.find('/') {
            Some(0) => r,
            Some(i) if &r[..i] == "localhost" => &r[i..],
            _ => {
                return Err(CoSimError::Resources {
                    problem: format!("{location}: not a local file URI"),
                });
            }
        }
    } else {
        rest
    };
    Ok(PathBuf::from(percent_decoded(path)?))
}

fn percent_decoded(s: &str) -> Result<String, CoSimError> {
    let bytes = s.as_bytes();
    let mut out = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        if bytes[i] == b'%' {
            let hex = s
                .get(i + 1..i + 3)
                .and_then(|h| u8::from_str_radix(h, 16).ok());
            let Some(b) = hex else {
                return Err(CoSimError::Resources {
                    problem: format!("{s}: a bad percent escape at byte {i}"),
                });
            };
            out.push(b);
            i += 3;
        } else {
            out.push(bytes[i]);
            i += 1;
        }
    }
    String::from_utf8(out).map_err(|_| CoSimError::Resources {
        problem: format!("{s}: not UTF-8 once decoded"),
    })
}

/// A slice from a C array, empty for a null pointer or a zero length.
///
/// # Safety
/// `p` is null or points at `n` valid values.
pub unsafe fn slice<'a, T>(p: *const T, n: usize) -> Result<&'a [T], CoSimError> {
    if n == 0 {
        return Ok(&[]);
    }
    if p.is_null() {
        return Err(CoSimError::Use("a null array with a nonzero length".into()));
    }
    // SAFETY: as the caller says.
    Ok(unsafe { std::slice::from_raw_parts(p, n) })
}

/// A mutable slice from a C array.
///
/// # Safety
/// `p` is null or points at `n` writable values.
pub unsafe fn slice_mut<'a, T>(p: *mut T, n: usize) -> Result<&'a mut [T], CoSimError> {
    if n == 0 {
        return Ok(&mut []);
    }
    if p.is_null() {
        return Err(CoSimError::Use("a null array with a nonzero length".into()));
    }
    // SAFETY: as the caller says.
    Ok(unsafe { std::slice::from_raw_parts_mut(p, n) })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn resource_uris_are_read_as_folders() {
        assert_eq!(
            resource_folder("file:///tmp/a%20b/resources/").unwrap(),
            PathBuf::from("/tmp/a b/resources/")
        );
        assert_eq!(
            resource_folder("file://localhost/x").unwrap(),
            PathBuf::from("/x")
        );
        assert_eq!(resource_folder("file:/x/y").unwrap(), PathBuf::from("/x/y"));
        assert_eq!(
            resource_folder("/plain/path/").unwrap(),
            PathBuf::from("/plain/path/")
        );
        assert!(resource_folder("file://server/share").is_err());
        assert!(resource_folder("file:///bad%zz").is_err());
    }
}
