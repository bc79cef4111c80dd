//! An FMU built by pythonfmu runs Python in the process that loads it, and its library
//! expects Python's symbols to be there already (as they are in FMPy, a Python program).
//! truckride is not a Python program: when an FMU's library wants Python's symbols, the
//! library of the `python3` on the path (from its `sysconfig`) is loaded first, its
//! symbols global, once per process, and kept.

use std::sync::OnceLock;

static PYTHON: OnceLock<Result<libloading::os::unix::Library, String>> = OnceLock::new();

/// Whether a loading error is a library's want of Python's symbols.
pub fn wants_python(error: &str) -> bool {
    error.contains("undefined symbol: _Py") || error.contains("undefined symbol: Py")
}

/// Loads Python's library with its symbols global (once); why not, if it cannot.
pub fn load_python() -> Result<(), String> {
    PYTHON
        .get_or_init(|| {
            let out = std::process::Command::new("python3")
                .args([
                    "-c",
                    "import sysconfig, os; print(os.path.join(sysconfig.get_config_var('LIBDIR'), sysconfig.get_config_var('LDLIBRARY')))",
                ])
                .output()
                .map_err(|e| format!("it needs Python's library and python3 cannot be run: {e}"))?;
            let path = String::from_utf8_lossy(&out.stdout).trim().to_string();
            if !out.status.success() || path.is_empty() {
                return Err("it needs Python's library and python3 does not say where it is".into());
            }
            // SAFETY: Python's own library; its initialisers are Python's.
            unsafe {
                libloading::os::unix::Library::open(
                    Some(&path),
                    libloading::os::unix::RTLD_NOW | libloading::os::unix::RTLD_GLOBAL,
                )
            }
            .map_err(|e| format!("it needs Python's library, and {path} cannot be loaded: {e}"))
        })
        .as_ref()
        .map(|_| ())
        .map_err(Clone::clone)
}

/// Whether this process loaded Python's library for an FMU.
pub fn loaded() -> bool {
    PYTHON.get().is_some_and(Result::is_ok)
}

/// Makes Python's standard output line-buffered, once Python runs (started by an FMU's
/// library): what an FMU's Python prints then reaches the pipe [`crate::console`] made of
/// descriptor 1 line by line, not at the process's exit (a pipe is block-buffered).
pub fn line_buffered_stdout() {
    static DONE: OnceLock<()> = OnceLock::new();
    if !loaded() {
        return;
    }
    type IsInitialized = unsafe extern "C" fn() -> std::ffi::c_int;
    type Ensure = unsafe extern "C" fn() -> std::ffi::c_int;
    type Release = unsafe extern "C" fn(std::ffi::c_int);
    type Run = unsafe extern "C" fn(*const std::ffi::c_char) -> std::ffi::c_int;
    // SAFETY: Python's own functions, by the names and types of its C API, from the
    // library loaded above with its symbols global; the GIL is taken around the run.
    unsafe {
        let this = libloading::os::unix::Library::this();
        let (Ok(is_initialized), Ok(ensure), Ok(release), Ok(run)) = (
            this.get::<IsInitialized>(b"Py_IsInitialized\0"),
            this.get::<Ensure>(b"PyGILState_Ensure\0"),
            this.get::<Release>(b"PyGILState_Release\0"),
            this.get::<Run>(b"PyRun_SimpleString\0"),
        ) else {
            return;
        };
        if is_initialized() == 0 || DONE.get().is_some() {
            return;
        }
        DONE.get_or_init(|| {
            let gil = ensure();
            run(c"import sys\ntry:\n    sys.stdout.reconfigure(line_buffering=True)\nexcept Exception:\n    pass\n".as_ptr());
            release(gil);
        });
    }
}
