//! A value owned by a thread of its own and reached by calls that each have a time limit.
//! An FMU's instance lives there: a call that does not return (a controller caught in a
//! loop, a library waiting on something that never comes) then ends the caller's wait
//! after the limit, with the call named, instead of holding the run forever. The thread
//! of a call that never returned is left behind (nothing can stop code inside a foreign
//! library); it ends with the process.

use std::panic::{AssertUnwindSafe, catch_unwind};
use std::sync::mpsc::{Receiver, RecvTimeoutError, SyncSender, sync_channel};
use std::time::Duration;

/// A call on the worker's value.
type Job<T> = Box<dyn FnOnce(&mut T) + Send>;

/// Whether a call of this process was given up (its thread still runs it).
static GIVEN_UP: std::sync::atomic::AtomicBool = std::sync::atomic::AtomicBool::new(false);

/// Whether a call of this process did not return and was given up: its thread still runs
/// it, and may hold what the process's exit handlers wait for (Python's lock), so the
/// process should end without them.
pub fn any_given_up() -> bool {
    GIVEN_UP.load(std::sync::atomic::Ordering::SeqCst)
}

fn give_up() {
    GIVEN_UP.store(true, std::sync::atomic::Ordering::SeqCst);
}

/// Why a call gave no answer.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum NoAnswer {
    /// It did not return within its limit (the worker is left to it).
    TimedOut,
    /// It panicked, or the worker is gone (an earlier call did not return).
    Gone,
}

/// A thread that owns a `T` and runs calls on it, one at a time.
pub(super) struct Worker<T> {
    requests: Option<SyncSender<Job<T>>>,
    thread: Option<std::thread::JoinHandle<()>>,
    /// A call did not return: the thread is not waited for.
    hung: bool,
}

impl<T: 'static> Worker<T> {
    /// Starts a thread named `name` that makes its value with `make` (on that thread: a
    /// value that may not leave its thread never does) and then serves calls; `make`'s
    /// error, or [`NoAnswer`] when it does not return within `limit`.
    pub(super) fn start<E: Send + 'static>(
        name: String,
        limit: Duration,
        make: impl FnOnce() -> Result<T, E> + Send + 'static,
    ) -> Result<Result<Self, E>, NoAnswer> {
        let (requests, jobs) = sync_channel::<Job<T>>(1);
        let (made_tx, made_rx) = sync_channel::<Result<(), E>>(1);
        let thread = std::thread::Builder::new()
            .name(name)
            .spawn(move || serve(make, &made_tx, &jobs))
            .map_err(|_| NoAnswer::Gone)?;
        let mut worker = Worker {
            requests: Some(requests),
            thread: Some(thread),
            hung: false,
        };
        match made_rx.recv_timeout(limit) {
            Ok(Ok(())) => Ok(Ok(worker)),
            Ok(Err(e)) => Ok(Err(e)),
            Err(RecvTimeoutError::Timeout) => {
                worker.hung = true;
                give_up();
                Err(NoAnswer::TimedOut)
            }
            Err(RecvTimeoutError::Disconnected) => Err(NoAnswer::Gone),
        }
    }

    /// Runs `f` on the value and gives its result, or [`NoAnswer`] when it does not return
    /// within `limit` (every later call is then [`NoAnswer::Gone`]).
    pub(super) fn call<R: Send + 'static>(
        &mut self,
        limit: Duration,
        f: impl FnOnce(&mut T) -> R + Send + 'static,
    ) -> Result<R, NoAnswer> {
        if self.hung {
            return Err(NoAnswer::Gone);
        }
        let requests = self.requests.as_ref().ok_or(NoAnswer::Gone)?;
        let (answer_tx, answer_rx) = sync_channel::<R>(1);
        requests
            .send(Box::new(move |value: &mut T| {
                let _ = answer_tx.send(f(value));
            }))
            .map_err(|_| NoAnswer::Gone)?;
        match answer_rx.recv_timeout(limit) {
            Ok(r) => Ok(r),
            Err(RecvTimeoutError::Timeout) => {
                self.hung = true;
                give_up();
                Err(NoAnswer::TimedOut)
            }
            Err(RecvTimeoutError::Disconnected) => Err(NoAnswer::Gone),
        }
    }
}

/// The worker's thread: makes the value, says so, then runs each call until the handle
/// is dropped; the value is dropped on this thread.
fn serve<T, E>(
    make: impl FnOnce() -> Result<T, E>,
    made: &SyncSender<Result<(), E>>,
    jobs: &Receiver<Job<T>>,
) {
    let mut value = match make() {
        Ok(v) => {
            if made.send(Ok(())).is_err() {
                return;
            }
            v
        }
        Err(e) => {
            let _ = made.send(Err(e));
            return;
        }
    };
    while let Ok(job) = jobs.recv() {
        // A call that panics answers nothing (its caller hears `Gone`); the value stays.
        if catch_unwind(AssertUnwindSafe(|| job(&mut value))).is_err() {
            break;
        }
    }
}

impl<T> Drop for Worker<T> {
    fn drop(&mut self) {
        // Closing the requests ends the thread's loop, which drops the value there.
        self.requests = None;
        if let Some(thread) = self.thread.take()
            && !self.hung
        {
            let _ = thread.join();
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn calls_run_on_the_workers_value_in_order() {
        let mut w = Worker::start("test".into(), Duration::from_secs(5), || {
            Ok::<_, ()>(Vec::<u32>::new())
        })
        .unwrap()
        .unwrap();
        for i in 0..10 {
            w.call(Duration::from_secs(5), move |v| v.push(i)).unwrap();
        }
        let all = w.call(Duration::from_secs(5), |v| v.clone()).unwrap();
        assert_eq!(all, (0..10).collect::<Vec<_>>());
    }

    #[test]
    fn a_call_that_does_not_return_is_given_up_after_its_limit() {
        let mut w = Worker::start("test".into(), Duration::from_secs(5), || Ok::<_, ()>(0u32))
            .unwrap()
            .unwrap();
        let started = std::time::Instant::now();
        let r = w.call(Duration::from_millis(200), |_| {
            std::thread::sleep(Duration::from_secs(3600));
        });
        assert_eq!(r, Err(NoAnswer::TimedOut));
        let waited = started.elapsed();
        assert!(
            waited >= Duration::from_millis(200) && waited < Duration::from_secs(5),
            "{waited:?}"
        );
        // Every later call is refused at once; dropping the worker does not wait.
        assert_eq!(w.call(Duration::from_secs(5), |v| *v), Err(NoAnswer::Gone));
        drop(w);
        assert!(started.elapsed() < Duration::from_secs(5));
    }

    #[test]
    fn a_value_that_cannot_be_made_gives_its_error_and_one_that_hangs_times_out() {
        let e = Worker::<u32>::start("test".into(), Duration::from_secs(5), || Err("no"));
        assert_eq!(e.ok().map(|r| r.err()), Some(Some("no")));
        let hung = Worker::<u32>::start("test".into(), Duration::from_millis(100), || {
            std::thread::sleep(Duration::from_secs(3600));
            Ok::<_, ()>(0)
        });
        assert!(matches!(hung, Err(NoAnswer::TimedOut)));
    }
}
