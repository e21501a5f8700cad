//! The command line's progress display: `indicatif` bars behind the library's
//! [`Progress`] observer (the library reports, only the command line draws).

use std::sync::Arc;

use indicatif::{ProgressBar, ProgressStyle};

use crate::progress::{Progress, SharedProgress, Tracing};

/// An `indicatif` bar as a progress observer; the developer traces it was asked for are
/// printed above it.
pub struct Bar(pub ProgressBar);

/// The traces the environment asks for: `RAILWEAR_TRACE` (each trajectory step and
/// controlled try), with `RAILWEAR_TRACE_PATH` also each try's Euler path.
pub fn tracing_from_env() -> Tracing {
    let steps = std::env::var_os("RAILWEAR_TRACE").is_some();
    Tracing {
        steps,
        path: steps && std::env::var_os("RAILWEAR_TRACE_PATH").is_some(),
    }
}

impl Progress for Bar {
    fn begin(&self, total: u64) {
        if total > 0 {
            self.0.set_length(total);
        }
    }
    fn advance(&self, units: u64) {
        self.0.inc(units);
    }
    fn note(&self, what: &str) {
        self.0.set_message(what.to_string());
        self.0.tick();
    }
    fn end(&self) {
        self.0.finish_and_clear();
    }
    fn tracing(&self) -> Tracing {
        tracing_from_env()
    }
    fn trace(&self, line: &str) {
        self.0.suspend(|| eprintln!("{line}"));
    }
}

/// A bar with `template` (a hidden one when `quiet`).
pub fn bar(quiet: bool, template: &str) -> ProgressBar {
    if quiet {
        return ProgressBar::hidden();
    }
    let bar = ProgressBar::new(0);
    if let Ok(style) = ProgressStyle::with_template(template) {
        bar.set_style(style);
    }
    bar
}

/// The forecast's samples bar.
pub fn samples(quiet: bool) -> SharedProgress {
    let template =
        "{spinner} samples {pos}/{len} [{elapsed_precise} elapsed, ETA {eta}] {wide_bar} {msg}";
    SharedProgress(Arc::new(Bar(bar(quiet, template))))
}
