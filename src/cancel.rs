//! A request to stop a long computation from elsewhere (Python's Ctrl-C, a closed job):
//! shared by the caller and the computation, which looks at it every few hundred steps
//! and stops with a `Cancelled` error, keeping nothing of what it computed.

use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};

/// A shared stop request. Clones see the same request.
#[derive(Debug, Clone, Default)]
pub struct Cancel(Arc<AtomicBool>);

impl Cancel {
    /// A request not (yet) made.
    pub fn new() -> Self {
        Self::default()
    }

    /// Asks the computation to stop.
    pub fn cancel(&self) {
        self.0.store(true, Ordering::Relaxed);
    }

    /// Whether stopping was asked for.
    pub fn is_cancelled(&self) -> bool {
        self.0.load(Ordering::Relaxed)
    }
}

/// Whether `cancel`, when there is one, asks to stop.
pub fn asked(cancel: Option<&Cancel>) -> bool {
    cancel.is_some_and(Cancel::is_cancelled)
}

thread_local! {
    static ON_THIS_THREAD: std::cell::RefCell<Option<Cancel>> = const { std::cell::RefCell::new(None) };
}

/// While it lives, long preparations on this thread that take no request of their own
/// (a tyre's enveloped road, seconds for a long run) look at `cancel` through
/// [`asked_here`]; dropped, it puts back the one before.
#[must_use = "the request is looked at only while the guard lives"]
pub struct OnThisThread(Option<Cancel>);

/// Makes `cancel` the request that [`asked_here`] reads on this thread.
pub fn on_this_thread(cancel: Option<&Cancel>) -> OnThisThread {
    OnThisThread(ON_THIS_THREAD.with(|c| c.replace(cancel.cloned())))
}

impl Drop for OnThisThread {
    fn drop(&mut self) {
        let before = self.0.take();
        ON_THIS_THREAD.with(|c| *c.borrow_mut() = before);
    }
}

/// Whether the request made current on this thread ([`on_this_thread`]) asks to stop. A
/// preparation that sees it may stop short: its caller then stops with `Cancelled` and
/// keeps nothing of it.
pub fn asked_here() -> bool {
    ON_THIS_THREAD.with(|c| c.borrow().as_ref().is_some_and(Cancel::is_cancelled))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_request_is_seen_on_its_thread_while_the_guard_lives() {
        let cancel = Cancel::new();
        assert!(!asked_here());
        {
            let _guard = on_this_thread(Some(&cancel));
            assert!(!asked_here());
            cancel.cancel();
            assert!(asked_here());
            let other = std::thread::spawn(asked_here).join().unwrap();
            assert!(!other, "another thread has its own");
            {
                let _inner = on_this_thread(None);
                assert!(!asked_here());
            }
            assert!(asked_here(), "the outer one is back");
        }
        assert!(!asked_here());
    }
}
