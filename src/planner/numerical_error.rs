//! The numerical error of a trajectory's measures along its states (issue 15): each tracked
//! measure — a wheel's flange thickness Sd; a rail's side wear and worn area — gets the
//! a-posteriori estimate of its Euler steps' error ([`crate::wear::step_error`]) at every
//! state, kept beside the states as they are found, and read where the samples read the
//! measures (interpolated between states like the measures themselves).
//!
//! The estimate is of the reference trajectory's steps; a sample reads the trajectory at its
//! own (scaled) position, so its measure carries the error of the state it reads. A turned
//! wheel starts a new wear cycle on the trajectory of its turned profile; the error of the
//! cycle before it does not carry over (it moves the turning date, which is not estimated).
//!
//! **What it does not see.** The estimate is of the smooth truncation error of the steps.
//! What a step changes discontinuously — which equilibrium branch a steady-curving solve
//! finds at a contact jump, when a wheelset's contact table is rebuilt — is not in it. On the
//! reproduction ring (`tests/suite/planner_step_check.rs`) the worst wheel's Sd estimate is
//! −3.4, +6.6 and +1.1 µm at depth steps of 0.1, 0.05 and 0.025 mm, while the three runs'
//! Sd are 30.9945, 30.9165 and 30.9348 mm: the ring's step error (60 µm at 0.1 mm) is
//! that of the jumps, not of the smooth part, and only a coarse/fine pair
//! (`--step-check`, [`crate::planner::step_check`]) sees it. The summary says so.
//!
//! Units: those of the measures (m, m²).

use crate::planner::aggregate::Forecast;
use crate::wear::step_error::EulerError;

/// The estimate of every tracked measure at every state so far.
///
/// Reads depend only on the states up to the one that covers them (the first at or past the
/// read), whatever the trajectory was extended to since: a sample's record must not depend
/// on how far other samples pushed the shared trajectory (determinism for any thread count,
/// sharding and resume). So a state keeps its provisional error (from the states up to it:
/// the local term of the step into it is not known yet) beside its final one (known once the
/// next state exists), and a read between states c − 1 and c interpolates between the
/// final error of c − 1 and the provisional one of c.
#[derive(Debug, Clone, Default)]
pub struct StateErrors {
    paths: Vec<EulerError>,
    /// Each noted state's position (increasing).
    positions: Vec<f64>,
    /// `settled[i][k]`: the final error of measure `k` at state `i` (all states but the last).
    settled: Vec<Vec<f64>>,
    /// `provisional[i][k]`: its error from the states up to `i` alone.
    provisional: Vec<Vec<f64>>,
}

impl StateErrors {
    /// States noted so far.
    pub fn len(&self) -> usize {
        self.provisional.len()
    }

    pub fn is_empty(&self) -> bool {
        self.provisional.is_empty()
    }

    /// Notes the next state: its position and the values of its tracked measures (the same
    /// number at every state).
    pub fn note(&mut self, position: f64, values: &[f64]) {
        if self.paths.len() < values.len() {
            self.paths.resize(values.len(), EulerError::default());
        }
        let (before, now): (Vec<f64>, Vec<f64>) = values
            .iter()
            .zip(&mut self.paths)
            .map(|(&v, path)| path.push(position, v))
            .unzip();
        if !self.provisional.is_empty() {
            self.settled.push(before);
        }
        self.provisional.push(now);
        self.positions.push(position);
    }

    /// The error of measure `k` at `position`: from the state covering it and the one before
    /// (see the type's docs); beyond the last state (a stationary trajectory), the last's.
    pub fn at(&self, position: f64, k: usize) -> f64 {
        match covering(&self.positions, position) {
            Some((c, f)) => self.covered_by(c, f, k),
            None => self.at_state(self.len().saturating_sub(1), k),
        }
    }

    /// The error of measure `k` at a read covered by state `c` (the first state at or past
    /// the read), a fraction `f` of the way from state c − 1 to c (0 for c = 0: the start).
    fn covered_by(&self, c: usize, f: f64, k: usize) -> f64 {
        if c == 0 {
            return 0.0;
        }
        let pick = |rows: &Vec<Vec<f64>>, i: usize| {
            rows.get(i).and_then(|e| e.get(k)).copied().unwrap_or(0.0)
        };
        let (a, b) = (pick(&self.settled, c - 1), pick(&self.provisional, c));
        a + f * (b - a)
    }

    /// The final error of measure `k` at state `i`, or its provisional one at the last state.
    pub fn at_state(&self, i: usize, k: usize) -> f64 {
        let rows = if i < self.settled.len() {
            &self.settled
        } else {
            &self.provisional
        };
        rows.get(i).and_then(|e| e.get(k)).copied().unwrap_or(0.0)
    }
}

/// The covering state of a read at `x` among increasing state positions `d` — the first at
/// or past it — and the fraction of the way from the state before; `None` beyond the last.
fn covering(d: &[f64], x: f64) -> Option<(usize, f64)> {
    let c = d.partition_point(|&v| v < x);
    if c >= d.len() {
        return None;
    }
    if c == 0 {
        return Some((0, 0.0));
    }
    let span = d[c] - d[c - 1];
    let f = if span > 0.0 {
        (x - d[c - 1]) / span
    } else {
        1.0
    };
    Some((c, f.clamp(0.0, 1.0)))
}

/// One measure of a forecast with the estimate of its numerical error.
#[derive(Debug, Clone, PartialEq)]
pub struct MeasureError {
    /// What it is, e.g. "Sd mean of sirio/axle5/a".
    pub what: String,
    /// The value the forecast reports.
    pub reported: f64,
    /// Mean over the samples' wheels or rails of the estimated error (signed: positive where
    /// the converged value is larger), same unit.
    pub error: f64,
    /// The forecast's spread across samples (standard deviation), same unit.
    pub sample_sd: f64,
}

/// The estimated numerical error at the horizon of the measures `--step-check` compares:
/// the worst wheel position's mean Sd, the most worn rail's median side wear and median
/// worn area ([`crate::planner::step_check`]).
pub fn forecast_errors(f: &Forecast) -> Vec<MeasureError> {
    let mut out = Vec::new();
    let Some(last) = f.last_snapshot() else {
        return out;
    };
    let worst = f.worst_class(|_| true).and_then(|c| {
        let m = f.wheel_measures.get(c)?.get(last)?;
        Some(MeasureError {
            what: format!("Sd mean of {}", f.layout.wheel_classes.get(c)?.label),
            reported: m.sd.mean,
            error: m.sd_error.mean,
            sample_sd: m.sd.sd,
        })
    });
    out.extend(worst);
    let rail = f.rails_by_side_wear().first().copied().and_then(|r| {
        let label = &f.layout.rails.get(r)?.label;
        let m = f.rail_measures.get(r)?.get(last)?;
        Some([
            MeasureError {
                what: format!("median side wear of {label}"),
                reported: m.side.p50,
                error: m.side_error.mean,
                sample_sd: m.side.sd,
            },
            MeasureError {
                what: format!("median worn area of {label}"),
                reported: m.worn_area.p50,
                error: m.worn_area_error.mean,
                sample_sd: m.worn_area.sd,
            },
        ])
    });
    out.extend(rail.into_iter().flatten());
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::wear::step_error::euler_error_path;

    #[test]
    fn noting_states_one_by_one_gives_the_path_estimate() {
        let x = [0.0, 1.0, 2.5, 3.0, 5.0];
        let m = [[0.0, 1.0], [1.0, 0.9], [2.2, 0.75], [2.5, 0.7], [3.1, 0.5]];
        let mut errors = StateErrors::default();
        for (xi, mi) in x.iter().zip(&m) {
            errors.note(*xi, mi);
        }
        for k in 0..2 {
            let values: Vec<f64> = m.iter().map(|v| v[k]).collect();
            let path = euler_error_path(&x, &values);
            for (i, e) in path.iter().enumerate() {
                assert_eq!(errors.at_state(i, k), *e);
            }
        }
    }

    #[test]
    fn a_read_does_not_change_when_the_path_grows_past_it() {
        let x = [0.0, 1.0, 2.5, 3.0, 5.0];
        let m = [[0.0], [1.0], [2.2], [2.5], [3.1]];
        let mut errors = StateErrors::default();
        let reads = [0.5, 1.0, 2.0, 2.5, 2.9];
        let mut first_seen = vec![None; reads.len()];
        for (n, (xi, mi)) in x.iter().zip(&m).enumerate() {
            errors.note(*xi, mi);
            // Reads the states so far reach (beyond the last is a stationary trajectory's).
            for (r, &at) in reads.iter().enumerate().filter(|(_, &at)| at <= *xi) {
                let v = errors.at(at, 0);
                match first_seen[r] {
                    None => first_seen[r] = Some(v),
                    Some(seen) => assert_eq!(seen, v, "read at {at} after state {n}"),
                }
            }
        }
        assert!(first_seen.iter().all(Option::is_some));
    }
}
