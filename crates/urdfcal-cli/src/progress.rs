//! Progress bars on stderr: only on a terminal, never with the global `--quiet`.
//!
//! The library never prints; its long runs take a progress callback (e.g.
//! [`urdfcal::calibrate::study::run_trials`]) that ticks the bars made here. When stderr
//! is not a terminal (a pipe, a file, CI) or `--quiet` was given, the bar is hidden:
//! nothing is drawn, not even once.

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::io::IsTerminal;
use std::sync::atomic::{AtomicBool, Ordering};

static QUIET: AtomicBool = AtomicBool::new(false);

/// Set by `main` from the global `--quiet` flag.
pub fn set_quiet(quiet: bool) {
    QUIET.store(quiet, Ordering::Relaxed);
}

/// Whether bars are drawn: stderr is a terminal and `--quiet` was not given.
pub fn enabled() -> bool {
    !QUIET.load(Ordering::Relaxed) && std::io::stderr().is_terminal()
}

/// A bar of `len` steps named `what` (e.g. "trials"), hidden unless [`enabled`].
pub fn bar(len: usize, what: &str) -> ProgressBar {
    if !enabled() {
        return ProgressBar::hidden();
    }
    let bar = ProgressBar::with_draw_target(Some(len as u64), ProgressDrawTarget::stderr());
    bar.set_style(
        ProgressStyle::with_template(&format!(
            "{{bar:40}} {{pos}}/{{len}} {what} {{elapsed}} (eta {{eta}})"
        ))
        .expect("template"),
    );
    bar.tick();
    bar
}
