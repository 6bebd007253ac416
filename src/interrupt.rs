//! Ctrl-C, SIGTERM and SIGHUP during a campaign: the first signal lets the batch in
//! progress finish, writes the checkpoint and ends the command (`--resume` continues it
//! exactly); a second signal ends the process at once, keeping the last checkpoint (one
//! per batch by default, so at most one batch of work is redone on resume).

use std::path::Path;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};

use wsm_core::campaign::{Campaign, StopRequest};

/// Exit status of a command ended by a second signal (128 + SIGINT, as shells report it).
const EXIT_ON_SECOND_SIGNAL: i32 = 130;

/// A stop request that the first Ctrl-C / SIGTERM / SIGHUP of this process fires. If the
/// handler cannot be installed (it is already, or the platform refuses), a warning is
/// printed and signals keep their default effect.
pub fn stop_on_signal() -> StopRequest {
    let flag = Arc::new(AtomicBool::new(false));
    let set = flag.clone();
    let installed = ctrlc::set_handler(move || {
        if set.swap(true, Ordering::SeqCst) {
            eprintln!("\nsecond interrupt: stopping now; the last checkpoint is kept");
            std::process::exit(EXIT_ON_SECOND_SIGNAL);
        }
        eprintln!(
            "\ninterrupt: finishing the batch in progress, then writing the checkpoint \
             (interrupt again to stop at once, keeping the last checkpoint)"
        );
    });
    if let Err(e) = installed {
        eprintln!("warning: no interrupt handler ({e}): Ctrl-C stops without a checkpoint");
    }
    StopRequest::on_flag(flag)
}

/// `Err` with what to do next when `run` was stopped by a signal before its budget
/// ([`StopRequest::interruption`]); `Ok` otherwise. `command` is the subcommand that
/// resumes it (`campaign`, `reference`).
pub fn check(run: &Campaign, dir: &Path, stop: &StopRequest, command: &str) -> Result<(), String> {
    match stop.interruption(run, dir, &format!("wsm {command} --resume")) {
        Some(message) => Err(message),
        None => Ok(()),
    }
}
