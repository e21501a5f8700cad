//! A-posteriori estimate of the numerical error of explicit Euler wear steps, from the path
//! the steps took (issue 15: every forecast states how large its numerical error is, not only
//! a run with `--step-check`).
//!
//! A wear step applies the load of its start state over the whole step, so a measure m
//! (Sd, Sh, qR of a wheel; vertical, side wear or worn area of a rail) follows the explicit
//! Euler rule m_{k+1} = m_k + h_k r_k with r_k its rate at state k. Along the path the rates
//! are known from the states themselves, r_k = (m_{k+1} − m_k)/h_k. The global error
//! e = m_true − m_Euler then obeys, to leading order,
//!
//!   e_{k+1} = (1 + h_k a_k) e_k + ½ h_k (r_{k+1} − r_k),
//!
//! the second term the local error (the trapezoidal rule's correction of the step: the rate
//! changes linearly over the step instead of staying at r_k), the factor the propagation of
//! the error so far, with a_k = (r_{k+1} − r_k)/(m_{k+1} − m_k) the sensitivity of the rate to
//! the measure read along the path. Where the rate falls as the profile wears (running-in:
//! a_k < 0) an error made early is damped; where it rises it grows. The measure stands for
//! the profile here: the rate's change is attributed to the measure's change, which is exact
//! for a rate that depends on the measure alone and a proxy otherwise.
//!
//! Tested against the closed form of such a rate (`tests/suite/wear_step_error.rs`, a band
//! whose rate falls e-fold every 0.5 mm worn): the estimate is within 5 % of the true
//! Euler error with 5 steps, 1.1 % with 10 and 0.2 % with 25. Without the propagation the
//! estimate would be 2.4–3.1× the true error there.
//!
//! Limits, stated with the numbers: the last state has no next rate, so its local term is
//! left out (the error there is the propagated one of the state before); the propagation
//! factor is clamped to [0, 2] per step (a measure that hardly moves while its rate changes
//! would otherwise give an unbounded a_k); the estimate is of the Euler error — controlled
//! midpoint steps are one order more accurate, and for them it bounds from above.
//!
//! Units: those of the measure (m or m²) and of the step (m run or axle passages); the
//! estimate has the measure's unit and is signed (positive: the true value is larger).

/// Bounds of the per-step propagation factor 1 + h a (see the module docs).
const PROPAGATION_MIN: f64 = 0.0;
const PROPAGATION_MAX: f64 = 2.0;

/// The estimated Euler error of one measure at every state of a path: `positions` (step
/// coordinate, increasing) and `values` (the measure at each state), same length. The first
/// state has no error (it is the start); see the module docs for the rest.
pub fn euler_error_path(positions: &[f64], values: &[f64]) -> Vec<f64> {
    let mut path = EulerError::default();
    let mut errors = Vec::with_capacity(positions.len());
    for (&x, &m) in positions.iter().zip(values) {
        let (before, now) = path.push(x, m);
        if let Some(e) = errors.last_mut() {
            *e = before;
        }
        errors.push(now);
    }
    errors
}

/// The estimate along a path that grows one state at a time (a trajectory's steps).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct EulerError {
    /// The last three states (position, value), oldest first; `len` of them set.
    recent: [(f64, f64); 3],
    len: usize,
    /// Final error at the state before last.
    before_last: f64,
}

impl EulerError {
    /// Adds the next state: returns the error of the state before it (final now: the rate
    /// after it is known) and the error of this state (provisional: its local term comes
    /// with the next state; until then it is the error before it, propagated).
    pub fn push(&mut self, position: f64, value: f64) -> (f64, f64) {
        if self.len == 3 {
            self.recent.rotate_left(1);
            self.len = 2;
        }
        self.recent[self.len] = (position, value);
        self.len += 1;
        match self.len {
            1 => (0.0, 0.0),
            2 => (0.0, 0.0),
            _ => {
                let [(x0, m0), (x1, m1), (x2, m2)] = self.recent;
                let (r0, r1) = (rate(x0, m0, x1, m1), rate(x1, m1, x2, m2));
                let a = sensitivity(r1 - r0, m1 - m0);
                // Step 0→1 with the rates at its two ends: the error at state 1 is final.
                let settled =
                    propagation(x1 - x0, a) * self.before_last + 0.5 * (x1 - x0) * (r1 - r0);
                self.before_last = settled;
                // State 2: the error at 1 propagated with the latest sensitivity.
                (settled, propagation(x2 - x1, a) * settled)
            }
        }
    }
}

/// The rate of the measure over a step (0 over an empty step).
fn rate(x0: f64, m0: f64, x1: f64, m1: f64) -> f64 {
    let h = x1 - x0;
    if h > 0.0 {
        (m1 - m0) / h
    } else {
        0.0
    }
}

/// The rate's sensitivity to the measure, a = dr/dm, read along the path; 0 when the
/// measure did not move.
fn sensitivity(dr: f64, dm: f64) -> f64 {
    let a = dr / dm;
    if dm != 0.0 && a.is_finite() {
        a
    } else {
        0.0
    }
}

/// The propagation factor 1 + h a of a step, clamped (see the module docs).
fn propagation(h: f64, a: f64) -> f64 {
    (1.0 + h * a).clamp(PROPAGATION_MIN, PROPAGATION_MAX)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_constant_rate_has_no_error() {
        let x = [0.0, 1.0, 3.0, 4.0];
        let m = [0.0, 2.0, 6.0, 8.0];
        assert_eq!(euler_error_path(&x, &m), vec![0.0; 4]);
    }

    #[test]
    fn the_first_local_term_is_the_trapezoids_correction() {
        // Rates 1 then 3 over unit steps: the trapezoid gives ½·1·(3 − 1) = 1 more at state
        // 1 than Euler; the measure moved by 1 while the rate rose by 2 (a = 2), so the error
        // at 1 propagates to state 2 with 1 + 1·2 = 3, clamped to 2.
        let e = euler_error_path(&[0.0, 1.0, 2.0], &[0.0, 1.0, 4.0]);
        assert_eq!(e, vec![0.0, 1.0, 2.0]);
    }
}
