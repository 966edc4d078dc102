//! The progress line of `cargo xtask figures`, on standard error when it is a terminal: the
//! figures done, those being computed, and the sweep samples evaluated so far, reported by
//! `workspace_sweep::sweep::reduce` through [`ProgressObserver`] (the library prints nothing).

use std::io::IsTerminal;
use std::sync::Mutex;

use workspace_sweep::sweep::{ProgressObserver, set_progress_observer};

/// The spinner of the run, if standard error is a terminal, with the figures being computed.
static BAR: Mutex<Option<Bar>> = Mutex::new(None);

struct Bar {
    bar: indicatif::ProgressBar,
    running: Vec<&'static str>,
    done: usize,
    total: usize,
}

impl Bar {
    fn show(&self) {
        let line = format!("[{}/{}] {}", self.done, self.total, self.running.join(", "));
        self.bar.set_prefix(line.trim_end().to_string());
    }
}

/// Forwards the sweeps' sample counts to [`BAR`].
struct Observer;

impl ProgressObserver for Observer {
    fn samples_done(&self, samples: u64) {
        if let Ok(bar) = BAR.lock()
            && let Some(b) = bar.as_ref()
        {
            b.bar.inc(samples);
        }
    }
}

static OBSERVER: Observer = Observer;

/// A spinner for one run of `total` figures (nothing when standard error is not a terminal);
/// cleared on drop. Figures running side by side are all named.
pub struct RunProgress(());

impl RunProgress {
    /// Starts the spinner of a run of `total` figures.
    pub fn start(total: usize) -> Self {
        if std::io::stderr().is_terminal() {
            let _ = set_progress_observer(&OBSERVER);
            let bar = indicatif::ProgressBar::new_spinner();
            bar.set_style(
                indicatif::ProgressStyle::with_template(
                    "{spinner} {prefix}: {pos} sweep samples ({elapsed})",
                )
                .unwrap_or_else(|_| indicatif::ProgressStyle::default_spinner()),
            );
            bar.enable_steady_tick(std::time::Duration::from_millis(120));
            let b = Bar { bar, running: Vec::new(), done: 0, total };
            b.show();
            if let Ok(mut slot) = BAR.lock() {
                *slot = Some(b);
            }
        }
        RunProgress(())
    }

    /// Figure `id` has started.
    pub fn started(&self, id: &'static str) {
        Self::update(|b| b.running.push(id));
    }

    /// Figure `id` has finished (or failed).
    pub fn finished(&self, id: &'static str) {
        Self::update(|b| {
            b.running.retain(|r| *r != id);
            b.done += 1;
        });
    }

    fn update(f: impl FnOnce(&mut Bar)) {
        if let Ok(mut slot) = BAR.lock()
            && let Some(b) = slot.as_mut()
        {
            f(b);
            b.show();
        }
    }

    /// Prints `line` on standard error above the spinner (or plainly, without one).
    pub fn println(&self, line: &str) {
        match BAR.lock().ok().as_ref().and_then(|slot| slot.as_ref()) {
            Some(b) => b.bar.println(line),
            None => crate::diag!("{line}"),
        }
    }
}

impl Drop for RunProgress {
    fn drop(&mut self) {
        if let Ok(mut slot) = BAR.lock()
            && let Some(b) = slot.take()
        {
            b.bar.finish_and_clear();
        }
    }
}
