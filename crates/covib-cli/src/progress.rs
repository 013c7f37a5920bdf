//! Progress of long work on stderr (indicatif), drawn only when stderr is a terminal: a
//! pipe, a file or a CI log gets nothing, so that scripted runs stay silent.
//!
//! Every long command uses this one helper: a [`Progress::counter`] for work with a known
//! count (samples, time steps), a [`Progress::stage`] spinner for a step without one (a fit,
//! a training). Each ends with one line saying what was done and how long it took.

use std::io::IsTerminal;
use std::sync::atomic::{AtomicU64, Ordering};
use std::time::{Duration, Instant};

use indicatif::{ProgressBar, ProgressStyle};

/// Whether progress is shown at all: stderr is a terminal.
pub fn on_terminal() -> bool {
    std::io::stderr().is_terminal()
}

/// A progress bar or spinner; inert when stderr is not a terminal.
pub struct Progress {
    bar: Option<ProgressBar>,
    high: AtomicU64,
    what: String,
    start: Instant,
}

impl Progress {
    /// A bar for `len` items of `unit` (e.g. `samples`), labelled `what`.
    pub fn counter(what: &str, len: u64, unit: &str) -> Self {
        let bar = on_terminal().then(|| {
            let bar = ProgressBar::new(len);
            let template = format!("{{msg}} [{{wide_bar}}] {{pos}}/{{len}} {unit} ({{eta}} left)");
            bar.set_style(
                ProgressStyle::with_template(&template)
                    .unwrap_or_else(|_| ProgressStyle::default_bar())
                    .progress_chars("=> "),
            );
            bar.set_message(what.to_string());
            bar
        });
        Self::new(bar, what)
    }

    /// A spinner for a step of unknown length, labelled `what`.
    pub fn stage(what: &str) -> Self {
        let bar = on_terminal().then(|| {
            let bar = ProgressBar::new_spinner();
            bar.set_style(
                ProgressStyle::with_template("{spinner} {msg} ({elapsed})")
                    .unwrap_or_else(|_| ProgressStyle::default_spinner()),
            );
            bar.set_message(what.to_string());
            bar.enable_steady_tick(Duration::from_millis(120));
            bar
        });
        Self::new(bar, what)
    }

    fn new(bar: Option<ProgressBar>, what: &str) -> Self {
        Progress {
            bar,
            high: AtomicU64::new(0),
            what: what.to_string(),
            start: Instant::now(),
        }
    }

    /// Reports `n` items done. Safe from any thread and in any order: the bar shows the
    /// largest count reported so far.
    pub fn set(&self, n: u64) {
        if let Some(bar) = &self.bar {
            let before = self.high.fetch_max(n, Ordering::Relaxed);
            if n > before {
                bar.set_position(n);
            }
        }
    }

    /// Clears the bar and leaves one line `what: done in T s` on the terminal.
    pub fn finish(self) {
        if let Some(bar) = &self.bar {
            bar.finish_and_clear();
            eprintln!(
                "{}: done in {:.1} s",
                self.what,
                self.start.elapsed().as_secs_f64()
            );
        }
    }
}

impl Drop for Progress {
    fn drop(&mut self) {
        if let Some(bar) = &self.bar {
            bar.finish_and_clear();
        }
    }
}
