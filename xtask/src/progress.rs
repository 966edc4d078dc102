//! The progress line of `cargo xtask figures`, on standard error when it is a terminal: the
//! figure being computed and the sweep samples evaluated so far, reported by
//! `workspace_sweep::sweep::reduce` through [`ProgressObserver`] (the library prints nothing).

use std::io::IsTerminal;
use std::sync::Mutex;

use workspace_sweep::sweep::{ProgressObserver, set_progress_observer};

/// The spinner of the figure being computed, if standard error is a terminal.
static BAR: Mutex<Option<indicatif::ProgressBar>> = Mutex::new(None);

/// Forwards the sweeps' sample counts to [`BAR`].
struct Observer;

impl ProgressObserver for Observer {
    fn samples_done(&self, samples: u64) {
        if let Ok(bar) = BAR.lock()
            && let Some(b) = bar.as_ref()
        {
            b.inc(samples);
        }
    }
}

static OBSERVER: Observer = Observer;

/// A spinner for one figure (nothing when standard error is not a terminal); cleared on drop.
pub struct FigureProgress(());

impl FigureProgress {
    /// Starts the spinner for figure `id`, the `k`-th of `n`.
    pub fn start(id: &str, k: usize, n: usize) -> Self {
        if std::io::stderr().is_terminal() {
            let _ = set_progress_observer(&OBSERVER);
            let b = indicatif::ProgressBar::new_spinner();
            b.set_style(
                indicatif::ProgressStyle::with_template(
                    "{spinner} {prefix}: {pos} sweep samples ({elapsed})",
                )
                .unwrap_or_else(|_| indicatif::ProgressStyle::default_spinner()),
            );
            b.set_prefix(format!("[{k}/{n}] {id}"));
            b.enable_steady_tick(std::time::Duration::from_millis(120));
            if let Ok(mut slot) = BAR.lock() {
                *slot = Some(b);
            }
        }
        FigureProgress(())
    }
}

impl Drop for FigureProgress {
    fn drop(&mut self) {
        if let Ok(mut slot) = BAR.lock()
            && let Some(b) = slot.take()
        {
            b.finish_and_clear();
        }
    }
}
