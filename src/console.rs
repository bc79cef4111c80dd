//! The process's standard output, kept for truckride's own output.
//!
//! Code loaded from elsewhere (an FMU's library, Python inside an FMU built by
//! pythonfmu) may print to standard output. Where that output is a document (`run
//! --json`, a CSV on standard output), one line of theirs breaks it. A binary asks for
//! the guard ([`guard_stdout`]); when the first foreign library is then loaded
//! ([`before_foreign_code`]), file descriptor 1 becomes a pipe whose lines go to standard
//! error, each with the name of the FMU being called, and truckride's own output
//! ([`write_stdout`]) goes to the standard output the process was given. A library user
//! (the Python package) keeps its standard output as it is. A leaf module: it imports
//! nothing of the project.

use std::io::Write;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Mutex, OnceLock};

/// Whether the binary asked for the guard.
static GUARD: AtomicBool = AtomicBool::new(false);
/// The standard output the process was given, once diverted (`None`: diverting failed,
/// and output goes to descriptor 1 as before).
static SAVED: OnceLock<Option<std::fs::File>> = OnceLock::new();
/// The forwarder of the pipe's lines, to be waited for at the end.
static FORWARDER: Mutex<Option<std::thread::JoinHandle<()>>> = Mutex::new(None);
/// Who is being called: the label the forwarded lines carry.
static SPEAKER: Mutex<String> = Mutex::new(String::new());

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

fn divert() -> Option<std::fs::File> {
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
        if libc::dup2(fds[1], 1) < 0 {
            libc::close(saved);
            libc::close(fds[0]);
            libc::close(fds[1]);
            return None;
        }
        libc::close(fds[1]);
        let reader = std::fs::File::from_raw_fd(fds[0]);
        let forwarder = std::thread::Builder::new()
            .name("foreign-stdout".into())
            .spawn(move || forward(reader));
        match forwarder {
            Ok(h) => *FORWARDER.lock().unwrap_or_else(|p| p.into_inner()) = Some(h),
            Err(_) => {
                libc::dup2(saved, 1);
                libc::close(saved);
                return None;
            }
        }
        Some(std::fs::File::from_raw_fd(saved))
    }
}

/// Forwards the pipe's lines to standard error, each with the speaker's name.
fn forward(reader: std::fs::File) {
    use std::io::BufRead;
    for line in std::io::BufReader::new(reader)
        .split(b'\n')
        .map_while(Result::ok)
    {
        let speaker = SPEAKER.lock().unwrap_or_else(|p| p.into_inner()).clone();
        let who = if speaker.is_empty() {
            "an FMU".to_string()
        } else {
            format!("FMU {speaker}")
        };
        let _ = writeln!(
            std::io::stderr(),
            "{who} printed: {}",
            String::from_utf8_lossy(&line)
        );
    }
}

/// Writes truckride's own output to the process's standard output, and flushes it.
pub fn write_stdout(bytes: &[u8]) -> std::io::Result<()> {
    match SAVED.get() {
        Some(Some(file)) => {
            let mut f = file;
            f.write_all(bytes).and_then(|()| f.flush())
        }
        _ => {
            let mut out = std::io::stdout().lock();
            out.write_all(bytes).and_then(|()| out.flush())
        }
    }
}

/// Names the FMU being called until the returned guard is dropped.
pub fn speaking(label: &str) -> Speaking {
    if diverted() {
        let mut s = SPEAKER.lock().unwrap_or_else(|p| p.into_inner());
        s.clear();
        s.push_str(label);
    }
    Speaking
}

/// While it lives, the forwarded lines carry the name given to [`speaking`].
pub struct Speaking;

impl Drop for Speaking {
    fn drop(&mut self) {
        if diverted() {
            SPEAKER.lock().unwrap_or_else(|p| p.into_inner()).clear();
        }
    }
}

/// After a foreign call: what the C library buffered is written out now (to the pipe),
/// not at the process's exit.
pub fn after_foreign_call() {
    if diverted() {
        // SAFETY: flushes every C stream; no stream is closed.
        unsafe { libc::fflush(std::ptr::null_mut()) };
    }
}

/// At the end of the process: the pipe is closed and its last lines forwarded (waited for
/// a second at most).
pub fn finish() {
    if !diverted() {
        return;
    }
    after_foreign_call();
    // SAFETY: descriptor 1 becomes /dev/null, closing the pipe's only write end.
    unsafe {
        let null = libc::open(c"/dev/null".as_ptr(), libc::O_WRONLY | libc::O_CLOEXEC);
        if null >= 0 {
            libc::dup2(null, 1);
            libc::close(null);
        }
    }
    let handle = FORWARDER.lock().unwrap_or_else(|p| p.into_inner()).take();
    if let Some(h) = handle {
        let deadline = std::time::Instant::now() + std::time::Duration::from_secs(1);
        while !h.is_finished() && std::time::Instant::now() < deadline {
            std::thread::sleep(std::time::Duration::from_millis(5));
        }
        if h.is_finished() {
            let _ = h.join();
        }
    }
}
