//! The process's standard output, kept for truckride's own output.
//!
//! Code loaded from elsewhere (an FMU's library, Python inside an FMU built by
//! pythonfmu) may print to standard output. Where that output is a document (`run
//! --json`, a CSV on standard output), one line of theirs breaks it. A binary asks for
//! the guard ([`guard_stdout`]); when the first foreign library is then loaded
//! ([`before_foreign_code`]), file descriptor 1 becomes a pipe, drained after each
//! foreign call ([`speaking`]) to standard error, each line with the name of the FMU that
//! printed it; truckride's own output ([`write_stdout`]) goes to the standard output the
//! process was given. A library user
//! (the Python package) keeps its standard output as it is. A leaf module: it imports
//! nothing of the project.

use std::io::Write;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Mutex, OnceLock};

/// Whether the binary asked for the guard.
static GUARD: AtomicBool = AtomicBool::new(false);
/// The standard output the process was given and the pipe's read end, once diverted
/// (`None`: diverting failed, and output goes to descriptor 1 as before).
static SAVED: OnceLock<Option<Diverted>> = OnceLock::new();
/// One foreign call at a time while diverted: what the pipe holds after a call is that
/// call's (Python's FMUs are one at a time under its lock anyway).
static CALL: Mutex<()> = Mutex::new(());

/// Descriptor 1 made a pipe: the output the process was given, and the pipe's read end.
struct Diverted {
    stdout: std::fs::File,
    pipe: std::fs::File,
}

/// What a pipe of the diverted output holds at most, bytes: an FMU that prints more in
/// one call waits until its call's limit ends it.
const PIPE_BYTES: i32 = 1 << 20;

/// Asks for standard output to be kept for truckride's own output once foreign code is
/// loaded (binaries call it at their start).
pub fn guard_stdout() {
    GUARD.store(true, Ordering::SeqCst);
}

/// Whether foreign output is diverted from standard output.
pub fn diverted() -> bool {
    SAVED.get().is_some_and(Option::is_some)
}

/// Called before a foreign library is loaded: with the guard asked for, descriptor 1 is
/// made a pipe to standard error (once).
pub fn before_foreign_code() {
    if !GUARD.load(Ordering::SeqCst) {
        return;
    }
    SAVED.get_or_init(divert);
}

fn divert() -> Option<Diverted> {
    use std::os::fd::FromRawFd;
    // Whatever truckride printed before goes first.
    let _ = std::io::stdout().flush();
    let mut fds = [0; 2];
    // SAFETY: plain system calls on descriptors this function owns; on any failure the
    // descriptors opened are closed and descriptor 1 is left as it was.
    unsafe {
        let saved = libc::fcntl(1, libc::F_DUPFD_CLOEXEC, 3);
        if saved < 0 {
            return None;
        }
        if libc::pipe2(fds.as_mut_ptr(), libc::O_CLOEXEC) != 0 {
            libc::close(saved);
            return None;
        }
        // A larger pipe than the default 64 KiB (where the system allows it), and a read
        // end that never blocks: it is drained after each call.
        libc::fcntl(fds[1], libc::F_SETPIPE_SZ, PIPE_BYTES);
        let flags = libc::fcntl(fds[0], libc::F_GETFL);
        if flags < 0
            || libc::fcntl(fds[0], libc::F_SETFL, flags | libc::O_NONBLOCK) < 0
            || libc::dup2(fds[1], 1) < 0
        {
            libc::close(saved);
            libc::close(fds[0]);
            libc::close(fds[1]);
            return None;
        }
        libc::close(fds[1]);
        Some(Diverted {
            stdout: std::fs::File::from_raw_fd(saved),
            pipe: std::fs::File::from_raw_fd(fds[0]),
        })
    }
}

/// Forwards what the pipe holds to standard error, line by line, each with `who`.
fn drain(d: &Diverted, who: &str) {
    use std::io::Read;
    let mut bytes = Vec::new();
    let mut chunk = [0u8; 8192];
    let mut pipe = &d.pipe;
    loop {
        match pipe.read(&mut chunk) {
            Ok(0) => break,
            Ok(n) => bytes.extend_from_slice(&chunk[..n]),
            Err(e) if e.kind() == std::io::ErrorKind::Interrupted => continue,
            Err(_) => break,
        }
    }
    if bytes.is_empty() {
        return;
    }
    let text = String::from_utf8_lossy(&bytes);
    let mut err = std::io::stderr().lock();
    for line in text.lines() {
        let _ = writeln!(err, "{who} printed: {line}");
    }
}

/// Writes truckride's own output to the process's standard output, and flushes it.
pub fn write_stdout(bytes: &[u8]) -> std::io::Result<()> {
    match SAVED.get() {
        Some(Some(d)) => {
            let mut f = &d.stdout;
            f.write_all(bytes).and_then(|()| f.flush())
        }
        _ => {
            let mut out = std::io::stdout().lock();
            out.write_all(bytes).and_then(|()| out.flush())
        }
    }
}

/// Names the FMU being called until the returned guard is dropped; while diverted, calls
/// are one at a time, and what the call printed is forwarded when the guard is dropped.
pub fn speaking(label: &str) -> Speaking {
    let call = diverted().then(|| CALL.lock().unwrap_or_else(|p| p.into_inner()));
    Speaking {
        label: format!("FMU {label}"),
        _call: call,
    }
}

/// While it lives, foreign calls are this one's; dropped, what it printed is forwarded.
pub struct Speaking {
    label: String,
    _call: Option<std::sync::MutexGuard<'static, ()>>,
}

impl Drop for Speaking {
    fn drop(&mut self) {
        if let Some(Some(d)) = SAVED.get() {
            flush_c_streams();
            drain(d, &self.label);
        }
    }
}

/// What the C library buffered is written out now (to the pipe), not at the exit.
fn flush_c_streams() {
    // SAFETY: flushes every C stream; no stream is closed.
    unsafe { libc::fflush(std::ptr::null_mut()) };
}

/// At the end of the process: what is left in the pipe (printed outside a call) is
/// forwarded, unless a call that never returned still holds the calls.
pub fn finish() {
    if let Some(Some(d)) = SAVED.get()
        && let Ok(_call) = CALL.try_lock()
    {
        flush_c_streams();
        drain(d, "an FMU's library");
    }
}
