//! A campaign's progress on standard error ([`wsm_core::progress::Progress`]): a bar on a
//! terminal; one plain line per batch when standard error is not one (nohup, a batch job,
//! CI: a log then shows how far the campaign got); nothing but the warnings with
//! `--quiet`.

use std::io::IsTerminal;
use std::sync::Mutex;

use indicatif::{ProgressBar, ProgressStyle};
use wsm_core::mtme::LogRow;
use wsm_core::progress::{BatchClock, Progress, Reporter};

/// The reporter of a command: [`Bar`] when standard error is a terminal, [`Lines`] when
/// it is not, [`Quiet`] with `quiet`.
pub fn on_stderr(quiet: bool) -> Reporter {
    if quiet {
        Reporter::new(Quiet)
    } else if std::io::stderr().is_terminal() {
        Reporter::new(Bar::default())
    } else {
        Reporter::new(Lines::default())
    }
}

/// Warnings only.
struct Quiet;

impl Progress for Quiet {
    fn warning(&self, message: &str) {
        eprintln!("warning: {message}");
    }
}

/// A progress bar per campaign: evaluations, evaluations/s, ETA, fail rate, mean f_suit.
struct Bar {
    bar: Mutex<ProgressBar>,
}

impl Default for Bar {
    fn default() -> Self {
        Bar {
            bar: Mutex::new(ProgressBar::hidden()),
        }
    }
}

impl Bar {
    fn bar(&self) -> ProgressBar {
        self.bar.lock().expect("the bar's lock").clone()
    }
}

impl Progress for Bar {
    fn start(&self, budget: u64, done: u64) {
        let bar = ProgressBar::new(budget);
        bar.set_style(
            ProgressStyle::with_template(
                "{elapsed_precise} [{bar:30}] {pos}/{len} evals, {per_sec}, ETA {eta} | {msg}",
            )
            .expect("a valid template")
            .progress_chars("=> "),
        );
        bar.set_position(done);
        bar.reset_eta();
        *self.bar.lock().expect("the bar's lock") = bar;
    }

    fn evaluation(&self) {
        self.bar().inc(1);
    }

    fn batch(&self, row: &LogRow) {
        let bar = self.bar();
        bar.set_position(row.evaluations);
        bar.set_message(format!(
            "fail rate {:.0} %, mean f_suit {}",
            100.0 * row.stats.fail_rate,
            row.stats
                .mean_cost
                .map_or("-".to_string(), |c| format!("{c:.3}"))
        ));
    }

    fn warning(&self, message: &str) {
        self.bar().suspend(|| eprintln!("warning: {message}"));
    }

    fn finish(&self) {
        self.bar().finish_and_clear();
    }
}

/// One line per batch ([`BatchClock::line`]).
#[derive(Default)]
struct Lines {
    clock: Mutex<Option<BatchClock>>,
}

impl Progress for Lines {
    fn start(&self, budget: u64, done: u64) {
        *self.clock.lock().expect("the clock's lock") = Some(BatchClock::start(budget, done));
    }

    fn batch(&self, row: &LogRow) {
        if let Some(clock) = *self.clock.lock().expect("the clock's lock") {
            eprintln!("{}", clock.line(row));
        }
    }

    fn warning(&self, message: &str) {
        eprintln!("warning: {message}");
    }
}
