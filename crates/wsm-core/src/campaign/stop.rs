//! Stopping a campaign on request without losing work: a [`StopRequest`] is asked after
//! every batch whether to stop there. The campaign then writes its checkpoint and returns
//! (unfinished), and `--resume` continues it exactly as if it had never stopped.
//!
//! The command line asks a flag that its Ctrl-C / SIGTERM handler sets; the Python
//! bindings ask Python's own signal check, so that `KeyboardInterrupt` works there too.

use std::fmt;
use std::path::Path;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};

/// Whether a campaign should stop after the batch in progress. The default never asks to
/// stop. Clones share their state: [`StopRequest::fired`] is true on every clone once one
/// of them has answered "stop".
#[derive(Clone, Default)]
pub struct StopRequest {
    /// Asked after every batch; `None`: never stop.
    check: Option<Arc<dyn Fn() -> bool + Send + Sync>>,
    /// Set when `check` first answered true.
    fired: Arc<AtomicBool>,
}

impl StopRequest {
    /// A request that stops when `check` returns true (asked once per batch, on the
    /// thread that runs the campaign).
    pub fn new(check: impl Fn() -> bool + Send + Sync + 'static) -> Self {
        StopRequest {
            check: Some(Arc::new(check)),
            fired: Arc::new(AtomicBool::new(false)),
        }
    }

    /// A request that stops once `flag` is set (by a signal handler, another thread...).
    pub fn on_flag(flag: Arc<AtomicBool>) -> Self {
        Self::new(move || flag.load(Ordering::SeqCst))
    }

    /// Whether to stop now. Once true, it stays true (and [`StopRequest::fired`] too).
    pub fn requested(&self) -> bool {
        if self.fired() {
            return true;
        }
        let stop = self.check.as_ref().is_some_and(|c| c());
        if stop {
            self.fired.store(true, Ordering::SeqCst);
        }
        stop
    }

    /// Whether a campaign was asked to stop (and so may have stopped before its budget).
    pub fn fired(&self) -> bool {
        self.fired.load(Ordering::SeqCst)
    }

    /// What to tell the user when this request stopped `run` before its budget: how far
    /// it got and `resume DIR` (the command that continues it, e.g. `wsm campaign
    /// --resume`), or why its checkpoint could not be written. `None` when it did not stop
    /// it (finished, or never asked to stop).
    pub fn interruption(&self, run: &super::Campaign, dir: &Path, resume: &str) -> Option<String> {
        let s = &run.state;
        if s.finished || !self.fired() {
            return None;
        }
        Some(match &s.checkpoint_error {
            Some(e) => format!(
                "interrupted after {} of {} evaluations, and the checkpoint could not be \
                 written: {e}",
                s.evaluations, s.budget
            ),
            None => format!(
                "interrupted after {} of {} evaluations; the checkpoint is written: continue \
                 with `{resume} {}`",
                s.evaluations,
                s.budget,
                dir.display()
            ),
        })
    }
}

impl fmt::Debug for StopRequest {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("StopRequest")
            .field("checked", &self.check.is_some())
            .field("fired", &self.fired())
            .finish()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_request_fires_once_its_flag_is_set_and_stays_fired_on_every_clone() {
        let flag = Arc::new(AtomicBool::new(false));
        let stop = StopRequest::on_flag(flag.clone());
        let clone = stop.clone();
        assert!(!stop.requested() && !clone.fired());
        flag.store(true, Ordering::SeqCst);
        assert!(stop.requested());
        flag.store(false, Ordering::SeqCst);
        assert!(
            clone.fired() && clone.requested(),
            "a fired request stays fired"
        );
        assert!(!StopRequest::default().requested());
    }
}
