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
