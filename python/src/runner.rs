//! Long calls: run Rust work without the GIL on a per-call rayon pool, with an optional tqdm bar
//! and Ctrl-C turned into cancellation.
//!
//! The work runs on a scoped worker thread inside `windtrain_core::with_threads(n_threads, ..)`.
//! The calling (main) thread waits with the GIL released and wakes every [`POLL`] to update the
//! progress bar and call `py.check_signals()`. A pending `KeyboardInterrupt` (or any exception a
//! signal handler raises) sets the shared `Progress`'s cancel flag; the worker stops at its next
//! `progress.check()`, the thread is joined, and the Python exception is raised. A panic in the
//! worker becomes a `WindtrainError` (never a `PanicException`).

use std::sync::mpsc;
use std::time::Duration;

use pyo3::prelude::*;
use windtrain::core::Progress;

use crate::errors::{config_error, panic_error};

/// How often the waiting thread wakes to update the bar and check for Ctrl-C.
const POLL: Duration = Duration::from_millis(50);

/// Validate an `n_threads` argument: `None` means the environment's choice (`RAYON_NUM_THREADS`,
/// else `OMP_NUM_THREADS` as Ray and Dask set it, else every core).
pub fn threads_arg(n_threads: Option<i64>) -> PyResult<Option<usize>> {
    match n_threads {
        // The CLI's `--threads` bound, from one place.
        Some(n) => windtrain::core::threads::check("n_threads", n)
            .map(Some)
            .map_err(|e| config_error(Some("n_threads"), format!("{e} or None"))),
        // The environment's count through the same check (the rule is in core, for both
        // front ends): a bad RAYON_NUM_THREADS / OMP_NUM_THREADS is a ConfigError naming it.
        None => {
            windtrain::core::threads::from_env().map_err(|e| config_error(e.field(), e.to_string()))
        }
    }
}

/// A tqdm bar driven from a [`Progress`]. The bar class comes from `windtrain._progress` (the
/// notebook widget when a kernel has ipywidgets, else tqdm's text bar, with no warning); the bar
/// itself is created once the work has set its total, so no empty `0it` bar is drawn first.
struct Bar<'py> {
    class: Bound<'py, PyAny>,
    label: String,
    /// What the bar counts (`"steps"`, `"cases"`, ...; `windtrain._progress.unit_for`).
    unit: String,
    bar: Option<Bound<'py, PyAny>>,
    shown_done: u64,
    shown_total: u64,
}

impl<'py> Bar<'py> {
    fn new(py: Python<'py>, label: &str) -> PyResult<Self> {
        // Raises the ImportError that names the extra when tqdm is missing, before any work.
        let module = py.import("windtrain._progress")?;
        let class = module.getattr("bar_class")?.call0()?;
        let unit = module
            .getattr("unit_for")?
            .call1((label,))?
            .extract::<String>()?;
        Ok(Bar {
            class,
            label: label.to_string(),
            unit,
            bar: None,
            shown_done: 0,
            shown_total: 0,
        })
    }

    fn update(&mut self, progress: &Progress, finished: bool) -> PyResult<()> {
        self.update_counts(progress.done(), progress.total(), None, finished)
    }

    /// Show `done` of `total` with an optional text after the bar (tqdm's postfix).
    fn update_counts(
        &mut self,
        done: u64,
        total: u64,
        postfix: Option<&str>,
        finished: bool,
    ) -> PyResult<()> {
        if self.bar.is_none() {
            if total == 0 && !finished {
                return Ok(());
            }
            let kwargs = pyo3::types::PyDict::new(self.class.py());
            kwargs.set_item("desc", &self.label)?;
            kwargs.set_item("unit", format!(" {}", self.unit))?;
            kwargs.set_item("total", total)?;
            self.bar = Some(self.class.call((), Some(&kwargs))?);
            self.shown_total = total;
        }
        let Some(bar) = self.bar.as_ref() else {
            return Ok(());
        };
        if total != self.shown_total {
            bar.setattr("total", total)?;
            self.shown_total = total;
            bar.call_method0("refresh")?;
        }
        if let Some(text) = postfix {
            bar.call_method1("set_postfix_str", (text, false))?;
        }
        if done > self.shown_done {
            bar.call_method1("update", (done - self.shown_done,))?;
            self.shown_done = done;
        }
        Ok(())
    }

    fn close(&self) {
        // Closing a bar only fails if tqdm itself is broken; nothing useful to report then.
        if let Some(b) = self.bar.as_ref() {
            let _ = b.call_method0("close");
        }
    }
}

/// Run `work` without the GIL on a rayon pool of `n_threads`, with an optional progress bar
/// labelled `label`, honouring Ctrl-C. `work` must not touch Python objects.
///
/// Returns the work's own result; a Python exception raised by a signal handler (usually
/// `KeyboardInterrupt`) is returned as the error after the work has stopped.
pub fn run<R, F>(
    py: Python<'_>,
    label: &str,
    n_threads: Option<usize>,
    show_progress: bool,
    work: F,
) -> PyResult<R>
where
    F: FnOnce(&Progress) -> R + Send,
    R: Send,
{
    run_counted(py, label, n_threads, show_progress, None, work)
}

/// What a bar shows instead of the `Progress` step counts: `(done, total, text after the bar)`,
/// read on the calling thread at every poll (e.g. a campaign's cases).
pub type Counts<'a> = &'a (dyn Fn() -> (u64, u64, String) + Sync);

/// [`run`] with the bar fed by `counts` when given (else by the `Progress` step counts).
pub fn run_counted<R, F>(
    py: Python<'_>,
    label: &str,
    n_threads: Option<usize>,
    show_progress: bool,
    counts: Option<Counts<'_>>,
    work: F,
) -> PyResult<R>
where
    F: FnOnce(&Progress) -> R + Send,
    R: Send,
{
    let progress = Progress::new();
    let mut bar = if show_progress {
        Some(Bar::new(py, label)?)
    } else {
        None
    };
    let (tx, rx) = mpsc::channel::<()>();
    let outcome = std::thread::scope(|s| {
        let progress = &progress;
        let handle = s.spawn(move || {
            let out = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
                windtrain::core::with_threads(n_threads, || work(progress))
            }));
            // The receiver may be gone if the caller already stopped waiting; nothing to do then.
            let _ = tx.send(());
            out
        });
        let mut interrupted: Option<PyErr> = None;
        // The receiver is moved into and out of each detached wait (it is Send, not Sync).
        let mut rx = rx;
        loop {
            let (finished, back) = py.detach(move || {
                let f = match rx.recv_timeout(POLL) {
                    Ok(()) | Err(mpsc::RecvTimeoutError::Disconnected) => true,
                    Err(mpsc::RecvTimeoutError::Timeout) => false,
                };
                (f, rx)
            });
            rx = back;
            let drawn = bar.as_mut().map(|b| match counts {
                Some(c) => {
                    let (done, total, text) = c();
                    b.update_counts(done, total, Some(&text), finished)
                }
                None => b.update(progress, finished),
            });
            if let Some(Err(e)) = drawn {
                // A broken bar must not lose the computation: stop drawing, keep going.
                e.print(py);
                bar = None;
            }
            if finished {
                break;
            }
            if let Err(e) = py.check_signals() {
                progress.cancel();
                interrupted = Some(e);
                // Wait for the worker to reach its next check; it cannot outlive the scope.
                py.detach(move || {
                    let _ = rx.recv();
                });
                break;
            }
        }
        let joined = py.detach(move || handle.join());
        (joined, interrupted)
    });
    if let Some(b) = bar.as_ref() {
        b.close();
    }
    match outcome {
        (_, Some(err)) => Err(err),
        (Ok(Ok(r)), None) => Ok(r),
        (Ok(Err(payload)), None) | (Err(payload), None) => Err(panic_error(payload.as_ref())),
    }
}
