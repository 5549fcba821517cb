//! Long calls that Ctrl-C stops and a callback watches.
//!
//! The work runs on a thread of its own without the GIL; the calling thread
//! (the interpreter's main thread in a notebook or a script) wakes every
//! [`POLL`] to run Python's signal handlers (`check_signals`: a Ctrl-C
//! raises `KeyboardInterrupt` there) and to call the progress callback. On
//! an exception from either it sets the work's stop flag, which a sweep
//! checks before every row, waits up to [`GRACE`] for the work to end and
//! raises the exception: nothing is returned half-done. Work that does not
//! check the flag (an optimiser, a line-up search) is left to finish on its
//! thread, its result dropped, so that the interpreter answers at once.

use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::mpsc::{self, RecvTimeoutError};
use std::sync::Arc;
use std::time::Duration;

use pyo3::exceptions::PyRuntimeError;
use pyo3::prelude::*;

use crate::errors::guard;

/// How often the calling thread checks for signals and reports progress.
const POLL: Duration = Duration::from_millis(50);

/// How long a stopped call waits for its work to see the stop flag.
const GRACE: Duration = Duration::from_millis(500);

/// What a long call shares with the thread that watches it.
#[derive(Debug, Default)]
pub struct Watch {
    /// Set when the call is interrupted: the work should end now (a sweep
    /// checks it before every row, a bootstrap before every resample).
    pub stop: AtomicBool,
    /// Units of work done so far (rows, resamples).
    pub done: AtomicU64,
    /// Units of work in all (0 while unknown).
    pub total: AtomicU64,
}

impl Watch {
    /// Records `done` units finished.
    pub fn done(&self, done: u64) {
        // Tasks finish out of order: the count only grows.
        self.done.fetch_max(done, Ordering::Relaxed);
    }
}

/// Runs `work` on a thread of its own with the GIL released, raising
/// `KeyboardInterrupt` (or the callback's exception) within about [`POLL`]
/// of a Ctrl-C, and calling `progress(done, total)` every [`POLL`] and once
/// at the end. A panic of `work` is a `RuntimeError` ([`guard`]).
pub fn interruptible<T: Send + 'static>(
    py: Python<'_>,
    progress: Option<Bound<'_, PyAny>>,
    work: impl FnOnce(&Watch) -> PyResult<T> + Send + 'static,
) -> PyResult<T> {
    let watch = Arc::new(Watch::default());
    let progress: Option<Py<PyAny>> = progress.map(Bound::unbind);
    let (tx, rx) = mpsc::channel();
    let worker = Arc::clone(&watch);
    std::thread::Builder::new()
        .name("rowdyn-work".to_owned())
        .spawn(move || {
            let result = guard(|| work(&worker));
            // The receiver is gone only when the call was interrupted.
            let _ = tx.send(result);
        })
        .map_err(|e| PyRuntimeError::new_err(format!("rowdyn: cannot start a worker thread: {e}")))?;
    let report = |py: Python<'_>| -> PyResult<()> {
        if let Some(callback) = &progress {
            callback.call1(py, (watch.done.load(Ordering::Relaxed), watch.total.load(Ordering::Relaxed)))?;
        }
        Ok(())
    };
    let (watching, reporting) = (&watch, &report);
    let result: PyResult<T> = py.detach(move || loop {
        match rx.recv_timeout(POLL) {
            Ok(result) => break result,
            Err(RecvTimeoutError::Disconnected) => {
                break Err(PyRuntimeError::new_err("rowdyn internal error (a bug): the worker thread ended without a result"))
            }
            Err(RecvTimeoutError::Timeout) => {
                if let Err(error) = Python::attach(|py| py.check_signals().and_then(|()| reporting(py))) {
                    watching.stop.store(true, Ordering::Relaxed);
                    // A sweep or a bootstrap sees the flag within a row or a resample; anything else finishes on its own.
                    let _ = rx.recv_timeout(GRACE);
                    break Err(error);
                }
            }
        }
    });
    if result.is_ok() {
        report(py)?;
    }
    result
}
