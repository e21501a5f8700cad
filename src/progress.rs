//! Progress of long library work, observed rather than drawn: the library reports what it
//! has done, the caller decides how to show it. The command line draws `indicatif` bars
//! ([`crate::cli`]); a library user may log, forward or ignore it ([`Silent`]).
//!
//! Every method has an empty default, so an observer implements only what it shows. The
//! library calls them from its worker threads, hence `Send + Sync`.

use std::sync::Arc;

/// An observer of one piece of long work (a forecast's samples, a simulation's wear-load
/// evaluations, a validation's sites).
pub trait Progress: Send + Sync {
    /// The work has `total` units (samples, sites; 0 when not known in advance).
    fn begin(&self, _total: u64) {}
    /// `units` more are done.
    fn advance(&self, _units: u64) {}
    /// What is being done now, one short line (e.g. "reference trajectories 3/12").
    fn note(&self, _what: &str) {}
    /// The work is over, done or failed: a display may clear itself.
    fn end(&self) {}
    /// Which developer traces this observer wants (none by default).
    fn tracing(&self) -> Tracing {
        Tracing::default()
    }
    /// One line of a trace it asked for.
    fn trace(&self, _line: &str) {}
}

/// Developer traces of the planner's trajectories: each step's loads and controlled tries
/// (`steps`), and each try's wear along its Euler path (`path`, with `steps`; it costs six
/// more wear-load evaluations per try, so it is asked for, never on by default).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Tracing {
    pub steps: bool,
    pub path: bool,
}

/// Shows nothing.
#[derive(Debug, Clone, Copy, Default)]
pub struct Silent;

impl Progress for Silent {}

/// A shared observer, as stored by the stages that keep one (cheap to clone).
#[derive(Clone)]
pub struct SharedProgress(pub Arc<dyn Progress>);

impl SharedProgress {
    pub fn silent() -> Self {
        SharedProgress(Arc::new(Silent))
    }
}

impl Default for SharedProgress {
    fn default() -> Self {
        Self::silent()
    }
}

impl std::fmt::Debug for SharedProgress {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("SharedProgress")
    }
}

impl std::ops::Deref for SharedProgress {
    type Target = dyn Progress;
    fn deref(&self) -> &Self::Target {
        &*self.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::sync::atomic::{AtomicU64, Ordering};

    struct Count(AtomicU64);
    impl Progress for Count {
        fn advance(&self, units: u64) {
            self.0.fetch_add(units, Ordering::Relaxed);
        }
    }

    #[test]
    fn a_shared_observer_reaches_the_callers_counter() {
        let count = Arc::new(Count(AtomicU64::new(0)));
        let shared = SharedProgress(count.clone());
        let copy = shared.clone();
        shared.advance(2);
        copy.advance(3);
        copy.note("ignored by Count");
        assert_eq!(count.0.load(Ordering::Relaxed), 5);
        SharedProgress::silent().advance(1);
    }
}
