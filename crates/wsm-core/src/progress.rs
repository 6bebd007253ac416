//! How a campaign tells its caller how far it has got. The library never prints: a
//! campaign (and a sweep of campaigns) calls the [`Progress`] it was given, and the caller
//! decides what to show. The command line draws a progress bar on a terminal and one plain
//! line per batch otherwise ([`BatchClock::line`]); the Python bindings write that line to
//! `sys.stderr`; tests and library users pass [`Reporter::silent`].

use std::fmt;
use std::sync::Arc;
use std::time::{Duration, Instant};

use mtme::LogRow;

/// What a campaign reports while it runs. Every method does nothing by default.
/// [`Progress::evaluation`] is called from the evaluation threads, the others from the
/// thread that runs the campaign.
pub trait Progress: Send + Sync {
    /// A campaign starts, or resumes: `budget` evaluations in all, `done` of them done
    /// before this call (0 for a new campaign).
    fn start(&self, _budget: u64, _done: u64) {}

    /// One evaluation has ended (in any order, on any evaluation thread).
    fn evaluation(&self) {}

    /// A batch has been inserted into the archive; `row` is its log row (evaluations so
    /// far, fail rate, cost statistics).
    fn batch(&self, _row: &LogRow) {}

    /// Something went wrong that the campaign survives (an output not written, a
    /// checkpoint to retry); the same message is in the campaign's failures.
    fn warning(&self, _message: &str) {}

    /// The campaign has ended (budget spent or stopped); its last checkpoint is written.
    fn finish(&self) {}
}

/// A shared handle on a [`Progress`] (clones report to the same one). The default is
/// [`Reporter::silent`].
#[derive(Clone)]
pub struct Reporter(Arc<dyn Progress>);

/// The progress that shows nothing.
struct Silent;

impl Progress for Silent {}

impl Reporter {
    /// A reporter that passes everything to `progress`.
    pub fn new(progress: impl Progress + 'static) -> Self {
        Reporter(Arc::new(progress))
    }

    /// A reporter that shows nothing.
    pub fn silent() -> Self {
        Reporter::new(Silent)
    }
}

impl Default for Reporter {
    fn default() -> Self {
        Reporter::silent()
    }
}

impl fmt::Debug for Reporter {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("Reporter")
    }
}

impl std::ops::Deref for Reporter {
    type Target = dyn Progress;

    fn deref(&self) -> &Self::Target {
        &*self.0
    }
}

/// The clock of one campaign call, for a plain progress line per batch: elapsed time
/// since [`BatchClock::start`], and the time left at the rate of this call.
#[derive(Debug, Clone, Copy)]
pub struct BatchClock {
    started: Instant,
    budget: u64,
    done: u64,
}

impl BatchClock {
    /// A clock started now for a campaign of `budget` evaluations, `done` of them before
    /// this call.
    pub fn start(budget: u64, done: u64) -> Self {
        BatchClock {
            started: Instant::now(),
            budget,
            done,
        }
    }

    /// `row` as one line: evaluations out of the budget, fail rate, mean f_suit, elapsed
    /// time and estimated time left, e.g. `120/400 evaluations (30 %), fail rate 25 %,
    /// mean f_suit 0.512, elapsed 0:01:23, ETA 0:03:14`.
    pub fn line(&self, row: &LogRow) -> String {
        self.line_at(row, self.started.elapsed())
    }

    /// [`BatchClock::line`] with `elapsed` time since the start.
    pub fn line_at(&self, row: &LogRow, elapsed: Duration) -> String {
        let n = row.evaluations;
        let this_call = n.saturating_sub(self.done);
        let left = self.budget.saturating_sub(n);
        let eta = if left == 0 {
            hms(Duration::ZERO)
        } else if this_call == 0 {
            "-".to_string()
        } else {
            hms(elapsed.mul_f64(left as f64 / this_call as f64))
        };
        format!(
            "{n}/{} evaluations ({:.0} %), fail rate {:.0} %, mean f_suit {}, elapsed {}, ETA {eta}",
            self.budget,
            100.0 * n as f64 / self.budget.max(1) as f64,
            100.0 * row.stats.fail_rate,
            row.stats
                .mean_cost
                .map_or("-".to_string(), |c| format!("{c:.3}")),
            hms(elapsed),
        )
    }
}

/// `h:mm:ss`.
fn hms(d: Duration) -> String {
    let s = d.as_secs();
    format!("{}:{:02}:{:02}", s / 3600, s / 60 % 60, s % 60)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row(evaluations: u64, fail_rate: f64, mean_cost: Option<f64>) -> LogRow {
        LogRow {
            batch: 0,
            evaluations,
            batch_evaluations: 0,
            improvements: 0,
            errors: 0,
            t_size: None,
            stats: mtme::ArchiveStats {
                filled: 0,
                fill_ratio: 0.0,
                fail_rate,
                mean_cost,
                median_cost: None,
                p5_cost: None,
                p95_cost: None,
            },
        }
    }

    #[test]
    fn the_batch_line_extrapolates_the_rate_of_this_call() {
        // Resumed at 100 of 400: 50 more in 10 s, so 250 left take 50 s.
        let clock = BatchClock::start(400, 100);
        let line = clock.line_at(&row(150, 0.25, Some(0.5123)), Duration::from_secs(10));
        assert_eq!(
            line,
            "150/400 evaluations (38 %), fail rate 25 %, mean f_suit 0.512, elapsed 0:00:10, \
             ETA 0:00:50"
        );
        let done = clock.line_at(&row(400, 0.0, None), Duration::from_secs(3725));
        assert!(
            done.ends_with("mean f_suit -, elapsed 1:02:05, ETA 0:00:00"),
            "{done}"
        );
        let none_yet = clock.line_at(&row(100, 1.0, None), Duration::from_secs(1));
        assert!(none_yet.ends_with("ETA -"), "{none_yet}");
    }
}
