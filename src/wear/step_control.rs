//! Controlled wear steps (issue 15): the explicit midpoint step of the profile evolution
//! dP/dx = −L(P), with the Euler step beside it as its error estimate, and the decision to
//! accept a step or retry it shorter.
//!
//! * **The step.** From the start state P₀ with loads L₀ (depth per metre run or per axle
//!   passage), the Euler half step gives P½ = U(P₀, ½h·L₀); its loads L½ are applied to P₀
//!   over the whole step: P₁ = U(P₀, h·L½), where U smooths the depth and removes it along
//!   the normals. Second order in h for a smooth L, at the cost of one more load evaluation
//!   per step.
//! * **The estimate.** The same step with the start loads (the Euler step the adaptive and
//!   constant strategies take), U(P₀, h·L₀), differs from it by h·S(L½ − L₀) of removed
//!   depth (S the update's smoothing, linear), ≈ (h²/2)·dL/dx: the Euler step's local error
//!   to leading order. The estimate is that difference read on the measures that matter
//!   ([`measure_gap_m`]): on a wheel the largest change of flange thickness Sd, flange height
//!   Sh and qR, on a rail of vertical, side and 45° wear — what issue 15 asks the steps to
//!   converge on. The largest depth difference over the nodes was tried first: a narrow
//!   contact band that moves by a node between two states changes the depth at that node by
//!   its whole height and no measure by as much; on the default scenario's first 60 days it
//!   took 1926 rail steps against 1161 with the measures (187 Euler steps at the depth
//!   limit).
//! * **Fresh geometry.** The loads of both states must come from contact geometry of their
//!   own profiles (the planner rebuilds the tables for each): from one shared table they
//!   differ only by where the wear is placed, and the estimate misses the contact's change.
//! * **The decision.** The estimate grows with h², so the step that meets tolerance τ is
//!   h·(τ/e)^½ ([`super::step::controlled_step_factor`]): above τ the step is retried that
//!   much shorter, at or below it is taken and the next one proposed from it (the standard
//!   step control of Hairer, Nørsett and Wanner, *Solving Ordinary Differential Equations
//!   I*, §II.4, with its safety factor and bounds). After
//!   [`super::step::MAX_STEP_REJECTIONS`] retries the step is taken above the tolerance and
//!   the caller counts it: an estimate that does not fall as h² is a contact jump inside the
//!   step, not a smooth step error.
//!
//! Assumption: the loads of consecutive states lie on nodes that correspond one to one (the
//! update keeps the node count and moves nodes by about the removed depth), so L½ can be
//! applied on P₀'s nodes, as a reused load is.
//!
//! Units: m of depth, the step in the loads' basis (m run or axle passages).

use super::step::{controlled_step_factor, MAX_STEP_REJECTIONS};
use crate::profile::error::MeasureError;
use crate::profile::measures::{rail_wear, wheel_measures};
use crate::profile::{Profile, ProfileKind};

/// What to do with a controlled step whose estimate is known.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum StepDecision {
    /// Take the step; the next one is proposed at `next_step`. `over_tolerance` when it was
    /// taken after the last permitted retry with its estimate still above the tolerance.
    Accept {
        next_step: f64,
        over_tolerance: bool,
    },
    /// Retry the step at `step`.
    Retry { step: f64 },
}

/// The decision for a step of size `step` with estimate `error` against `tolerance`, after
/// `rejections` retries of it.
pub fn decide(step: f64, error: f64, tolerance: f64, rejections: usize) -> StepDecision {
    let factor = controlled_step_factor(error, tolerance);
    // A step taken after a retry proposes no longer a next one (Hairer, Nørsett & Wanner,
    // Solving ODEs I, §II.4): the estimate just showed it varies faster than h².
    let next = if rejections > 0 {
        factor.min(1.0)
    } else {
        factor
    };
    if error <= tolerance {
        StepDecision::Accept {
            next_step: step * next,
            over_tolerance: false,
        }
    } else if rejections >= MAX_STEP_REJECTIONS {
        StepDecision::Accept {
            next_step: step * next,
            over_tolerance: true,
        }
    } else {
        StepDecision::Retry {
            step: step * factor,
        }
    }
}

/// Why a midpoint step's estimate could not be formed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum EstimateError {
    #[error("measuring a step's states: {0}")]
    Measure(#[from] MeasureError),
}

/// The largest difference of the maintenance measures between the Euler and the midpoint
/// state of one step from `start` (m): on wheels Sd, Sh and qR, on rails the vertical, side
/// and 45° wear (both measured against the start).
pub fn measure_gap_m(
    start: &Profile,
    euler: &Profile,
    midpoint: &Profile,
) -> Result<f64, EstimateError> {
    Ok(measure_gaps_m(start, euler, midpoint)?
        .iter()
        .fold(0.0, |m: f64, g| m.max(g.abs())))
}

/// The signed measure differences (Euler − midpoint, m) of [`measure_gap_m`]: wheels
/// [Sd, Sh, qR], rails [vertical, side, 45°].
pub fn measure_gaps_m(
    start: &Profile,
    euler: &Profile,
    midpoint: &Profile,
) -> Result<[f64; 3], EstimateError> {
    Ok(match start.kind() {
        ProfileKind::Wheel => {
            let (a, b) = (wheel_measures(euler)?, wheel_measures(midpoint)?);
            [
                a.flange_thickness - b.flange_thickness,
                a.flange_height - b.flange_height,
                a.qr - b.qr,
            ]
        }
        ProfileKind::Rail => {
            let (a, b) = (rail_wear(euler, start)?, rail_wear(midpoint, start)?);
            [
                a.vertical_wear - b.vertical_wear,
                a.side_wear - b.side_wear,
                a.wear_45 - b.wear_45,
            ]
        }
    })
}
