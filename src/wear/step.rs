//! Discrete steps: how far a wear load is scaled before the profile is updated (seed 000 eq.
//! 7–11, seed 002 §5, seed 001 §4.6). Wheel steps are distances run (m), rail steps axle
//! passages; the tonnage follows from M_tot = N_tot·M_v (seed 000 eq. 11). Scaling is linear
//! inside a step.

use serde::{Deserialize, Serialize};

use super::load::WearLoad;

/// Seed 002's wheel step threshold D_step (m): 0.1 mm of maximum depth per step.
pub const SEED002_WHEEL_DEPTH_STEP_M: f64 = 0.1e-3;
/// KTH rail step caps (seed 001 §4.6): at most 3000 axle passages and 0.05 mm per step.
pub const KTH_RAIL_MAX_PASSAGES: f64 = 3000.0;
pub const KTH_RAIL_DEPTH_STEP_M: f64 = 0.05e-3;

/// How the next step is sized (closed set, serde-tagged by `strategy`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "strategy", rename_all = "snake_case", deny_unknown_fields)]
pub enum StepStrategy {
    /// Fixed steps: the wheel runs `wheel_km` per step, the rail sees `rail_axle_passages`.
    Constant {
        wheel_km: f64,
        rail_axle_passages: f64,
    },
    /// Steps sized so that the largest depth reaches the threshold (seed 000 eq. 8 and 10),
    /// capped by a maximum step (the KTH caps for the rail by default).
    Adaptive {
        wheel_depth_mm: f64,
        rail_depth_mm: f64,
        max_wheel_km: f64,
        max_rail_axle_passages: f64,
    },
    /// Steps sized by an estimate of their error (issue 15). Each step is an explicit
    /// midpoint step: the loads are evaluated half a step on (the state after an Euler half
    /// step) and applied from the start state over the whole step. The difference between
    /// that step and the Euler step (the start loads over the whole step), read on the
    /// maintenance measures (wheel Sd, Sh, qR; rail vertical, side and 45° wear), estimates
    /// the Euler step's local error ((h²/2)·dL/dx, see [`super::step_control`]); a step
    /// whose estimate exceeds `wheel_error_mm` (`rail_error_mm`) is rejected and retried
    /// shorter, and the next step is sized so that the estimate meets
    /// the tolerance ([`controlled_step_factor`]). The midpoint step taken is one order more
    /// accurate than the Euler step the estimate describes (local extrapolation), so the
    /// tolerance bounds the error from above. The depth limits and caps bound the step as in
    /// `adaptive` (and, in the planner, the age of a wheelset's contact table). Each
    /// tolerance is optional: a side without one (wheels or rails) takes the adaptive Euler
    /// steps of its depth limit, so the rails' steps can be controlled where they are cheap
    /// and the wheels' stay on the depth limit (or the reverse). `estimate` chooses the
    /// second state the Euler step is compared with ([`StepEstimate`]): the midpoint step
    /// (default) or the trapezoidal rule with the end state's loads, which costs no
    /// evaluation beyond the Euler step's own when the step is accepted.
    Controlled {
        #[serde(default)]
        wheel_error_mm: Option<f64>,
        #[serde(default)]
        rail_error_mm: Option<f64>,
        #[serde(default)]
        estimate: StepEstimate,
        wheel_depth_mm: f64,
        rail_depth_mm: f64,
        max_wheel_km: f64,
        max_rail_axle_passages: f64,
    },
}

/// How a controlled step estimates its error (closed set, `estimate = "…"` in the file).
///
/// Both compare the Euler step U(P₀, h·L₀) with a second-order step from the same start and
/// read the difference on the maintenance measures: ≈ (h²/2)·dL/dx, the Euler step's local
/// error to leading order ([`super::step_control`]). They differ in the second load and in
/// the step they keep:
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum StepEstimate {
    /// The explicit midpoint step: the loads L½ of the state half a step on, applied from
    /// P₀. Two load evaluations per step (start and midpoint); the midpoint step is kept
    /// (local extrapolation: one order more accurate than the estimate describes).
    #[default]
    Midpoint,
    /// The trapezoidal rule: the loads L₁ of the Euler step's end state, with ½(L₀ + L₁)
    /// applied from P₀ (the Heun–Euler pair). L₁ is the next step's start load (first same
    /// as last), so an accepted step costs one evaluation, as an Euler step does; a
    /// rejected one costs one more. The Euler step is kept, so the tolerance bounds the
    /// error of the step taken itself. Where a contact table must be rebuilt for every
    /// evaluated state (the planner's rails), this halves the cost of `midpoint`.
    Trapezoid,
}

/// Safety factor on the step a controlled step's error estimate proposes (the usual 0.9 of
/// ODE step control: the estimate is itself an estimate, and a step a little below the
/// proposal is rejected less often).
pub const STEP_SAFETY: f64 = 0.9;
/// Bounds of the factor by which a controlled step may change from one step to the next:
/// growth at most ×2, shrinkage at most ×¼ per rejection (the usual ODE bounds; they keep a
/// single outlier estimate from swinging the step).
pub const STEP_GROWTH_MAX: f64 = 2.0;
pub const STEP_SHRINK_MAX: f64 = 0.25;
/// Rejections of one controlled step before it is accepted with its estimate above the
/// tolerance (counted and reported): six shrinks by at least ¼ are a 4096th of the step;
/// an estimate that does not fall with h² over that range is not a smooth step error
/// (a contact jump inside the step) and a shorter step does not remove it.
pub const MAX_STEP_REJECTIONS: usize = 6;

/// Factor for the next step from a controlled step's error estimate `error` against
/// `tolerance` (same unit): the estimate grows with h², so h·(tol/err)^½ meets the
/// tolerance; times [`STEP_SAFETY`], clamped to [[`STEP_SHRINK_MAX`], [`STEP_GROWTH_MAX`]].
pub fn controlled_step_factor(error: f64, tolerance: f64) -> f64 {
    // No error (or none measurable, NaN included): grow by the bound.
    if error.is_nan() || error <= 0.0 {
        return STEP_GROWTH_MAX;
    }
    (STEP_SAFETY * (tolerance / error).sqrt()).clamp(STEP_SHRINK_MAX, STEP_GROWTH_MAX)
}

impl Default for StepStrategy {
    /// Seed 002's wheel threshold (0.1 mm) and the KTH rail caps (0.05 mm, 3000 passages);
    /// the wheel cap 1000 km is the validity of a stabilised wheel wear load that seed 003
    /// §5 quotes (≈ 1000 km).
    fn default() -> Self {
        StepStrategy::Adaptive {
            wheel_depth_mm: SEED002_WHEEL_DEPTH_STEP_M * 1e3,
            rail_depth_mm: KTH_RAIL_DEPTH_STEP_M * 1e3,
            max_wheel_km: 1000.0,
            max_rail_axle_passages: KTH_RAIL_MAX_PASSAGES,
        }
    }
}

/// Smallest accepted step parameters. A step strategy is a bound on how far a state moves
/// per step; below these the run takes so many steps that it does not end in any useful
/// time (each step costs contact solves), so they are refused rather than run:
/// - lengths (`wheel_km`, `max_wheel_km`): 0.1 km, the 100 m settling run on an arc of the
///   curving solve; a wheel load is never resolved more finely than that;
/// - passages (`rail_axle_passages`, `max_rail_axle_passages`): one axle passage;
/// - depths (`wheel_depth_mm`, `rail_depth_mm`): 0.1 µm, a thousandth of seed 002's 0.1 mm
///   wheel threshold and 1/500 of the KTH rail cap 0.05 mm (seed 001 §4.6);
/// - error tolerances (`wheel_error_mm`, `rail_error_mm`): 10 nm, a hundredth of the finest
///   tolerance railwear's convergence tests use (1 µm).
pub const MIN_STEP_KM: f64 = 0.1;
pub const MIN_STEP_PASSAGES: f64 = 1.0;
pub const MIN_STEP_DEPTH_MM: f64 = 1e-4;
pub const MIN_STEP_ERROR_MM: f64 = 1e-5;

/// A step strategy parameter out of range.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("step strategy: {parameter} = {value:?} must be finite and at least {minimum:?}")]
pub struct StepError {
    pub parameter: &'static str,
    pub value: f64,
    pub minimum: f64,
}

/// The depth limits and caps of the adaptive and controlled strategies, each with its
/// minimum ([`StepStrategy::validate`]).
fn depth_limits(
    wheel_depth_mm: f64,
    rail_depth_mm: f64,
    max_wheel_km: f64,
    max_rail_axle_passages: f64,
) -> Vec<(&'static str, f64, f64)> {
    vec![
        ("wheel_depth_mm", wheel_depth_mm, MIN_STEP_DEPTH_MM),
        ("rail_depth_mm", rail_depth_mm, MIN_STEP_DEPTH_MM),
        ("max_wheel_km", max_wheel_km, MIN_STEP_KM),
        (
            "max_rail_axle_passages",
            max_rail_axle_passages,
            MIN_STEP_PASSAGES,
        ),
    ]
}

impl StepStrategy {
    pub fn validate(&self) -> Result<(), StepError> {
        let values: Vec<(&'static str, f64, f64)> = match *self {
            StepStrategy::Constant {
                wheel_km,
                rail_axle_passages,
            } => vec![
                ("wheel_km", wheel_km, MIN_STEP_KM),
                ("rail_axle_passages", rail_axle_passages, MIN_STEP_PASSAGES),
            ],
            StepStrategy::Adaptive {
                wheel_depth_mm,
                rail_depth_mm,
                max_wheel_km,
                max_rail_axle_passages,
            } => depth_limits(
                wheel_depth_mm,
                rail_depth_mm,
                max_wheel_km,
                max_rail_axle_passages,
            ),
            StepStrategy::Controlled {
                wheel_error_mm,
                rail_error_mm,
                estimate: _,
                wheel_depth_mm,
                rail_depth_mm,
                max_wheel_km,
                max_rail_axle_passages,
            } => {
                let tolerances = [
                    ("wheel_error_mm", wheel_error_mm),
                    ("rail_error_mm", rail_error_mm),
                ];
                let mut v: Vec<(&'static str, f64, f64)> = tolerances
                    .into_iter()
                    .filter_map(|(key, value)| value.map(|v| (key, v, MIN_STEP_ERROR_MM)))
                    .collect();
                v.extend(depth_limits(
                    wheel_depth_mm,
                    rail_depth_mm,
                    max_wheel_km,
                    max_rail_axle_passages,
                ));
                v
            }
        };
        for (parameter, value, minimum) in values {
            if !(value.is_finite() && value >= minimum) {
                return Err(StepError {
                    parameter,
                    value,
                    minimum,
                });
            }
        }
        Ok(())
    }

    /// Next wheel step (m run), at most `remaining_m`, for a wheel load per metre run.
    pub fn wheel_step_m(&self, load: &WearLoad, remaining_m: f64) -> f64 {
        let step = match *self {
            StepStrategy::Constant { wheel_km, .. } => wheel_km * 1e3,
            StepStrategy::Adaptive {
                wheel_depth_mm,
                max_wheel_km,
                ..
            }
            | StepStrategy::Controlled {
                wheel_depth_mm,
                max_wheel_km,
                ..
            } => threshold_step(wheel_depth_mm * 1e-3, load.max_depth(), max_wheel_km * 1e3),
        };
        step.min(remaining_m)
    }

    /// Next rail step (axle passages), at most `remaining`, for a rail load per passage.
    pub fn rail_step_passages(&self, load: &WearLoad, remaining: f64) -> f64 {
        let step = match *self {
            StepStrategy::Constant {
                rail_axle_passages, ..
            } => rail_axle_passages,
            StepStrategy::Adaptive {
                rail_depth_mm,
                max_rail_axle_passages,
                ..
            }
            | StepStrategy::Controlled {
                rail_depth_mm,
                max_rail_axle_passages,
                ..
            } => threshold_step(
                rail_depth_mm * 1e-3,
                load.max_depth(),
                max_rail_axle_passages,
            ),
        };
        step.min(remaining)
    }

    /// The tolerance on a controlled wheel step's error estimate (m of removed depth), `None`
    /// for the other strategies.
    pub fn wheel_error_m(&self) -> Option<f64> {
        match *self {
            StepStrategy::Controlled { wheel_error_mm, .. } => wheel_error_mm.map(|e| e * 1e-3),
            _ => None,
        }
    }

    /// The tolerance on a controlled rail step's error estimate (m), `None` otherwise.
    pub fn rail_error_m(&self) -> Option<f64> {
        match *self {
            StepStrategy::Controlled { rail_error_mm, .. } => rail_error_mm.map(|e| e * 1e-3),
            _ => None,
        }
    }

    /// How a controlled strategy estimates its error; [`StepEstimate::Midpoint`] (unused)
    /// for the others.
    pub fn estimate(&self) -> StepEstimate {
        match *self {
            StepStrategy::Controlled { estimate, .. } => estimate,
            _ => StepEstimate::Midpoint,
        }
    }

    /// The wheel depth limit (m) of an adaptive or controlled strategy.
    pub fn wheel_depth_limit_m(&self) -> Option<f64> {
        match *self {
            StepStrategy::Adaptive { wheel_depth_mm, .. }
            | StepStrategy::Controlled { wheel_depth_mm, .. } => Some(wheel_depth_mm * 1e-3),
            StepStrategy::Constant { .. } => None,
        }
    }
}

/// `D_step / max Δ`, capped; a load without wear takes the cap.
fn threshold_step(depth_step: f64, max_rate: f64, cap: f64) -> f64 {
    if max_rate > 0.0 {
        (depth_step / max_rate).min(cap)
    } else {
        cap
    }
}

/// Tonnage (t) carried by `axle_passages` of axles with `axle_load_t` each: M = N·M_axle.
pub fn tonnage_t(axle_passages: f64, axle_load_t: f64) -> f64 {
    axle_passages * axle_load_t
}

/// Axle passages that carry `mgt` million gross tonnes with `axle_load_t` per axle.
pub fn axle_passages_for_mgt(mgt: f64, axle_load_t: f64) -> f64 {
    mgt * 1e6 / axle_load_t
}

/// Which depth of a wear load an adaptive step's depth limit bounds.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Deserialize, serde::Serialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum StepDepth {
    /// The load as computed (seeds 000 and 002).
    #[default]
    Raw,
    /// The load after the update's smoothing: the depth the profile loses. Where a contact
    /// band is narrower than the smoothing, the raw peak can be several times what the step
    /// removes, and a step sized on it is that much shorter than the depth limit asks.
    Smoothed,
}
