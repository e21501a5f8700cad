//! The numerical error of a forecast from a coarse/fine pair (issue 15): the same scenario,
//! seed and samples run again with every wear step halved, and the measures that matter
//! compared at the horizon — the worst wheel position's mean flange thickness Sd, and the
//! most worn rail's median side wear and median worn area.
//!
//! * **Order.** A wear step applies the loads of its start state for the whole step (an
//!   explicit Euler step of the profile evolution), so the step error is at least of first
//!   order in the step size, e(h) ≈ C h^p with p ≥ 1, and the coarse run's error — the
//!   forecast reported — is e(h) = |coarse − fine|·2^p/(2^p − 1) ≤ 2 |coarse − fine|: the
//!   estimate reported is 2 |coarse − fine|, Richardson's with p = 1, exact at first order and
//!   conservative above it. Measured on the reproduction ring (`tests/suite/planner_step_check.rs`)
//!   the observed order is ≈ 6 between 0.1, 0.05 and 0.025 mm steps (the coarse step's
//!   error vanishes below a threshold rather than in proportion), so there the estimate is
//!   twice the actual error. A measured figure, not a bound: where p < 1 (not the Euler
//!   error) it would underestimate.
//! * **Halving.** Adaptive steps halve their depth thresholds and their caps (so that the
//!   step halves wherever either limits it); constant steps halve both sizes. Controlled
//!   steps halve their depth limits and caps and their tolerances, except that a
//!   trapezoid-checked Euler step (`estimate = "trapezoid"`) quarters its tolerance: it
//!   bounds a local error of order h², so a quarter of it halves the step, and the Euler
//!   step's global error with it.
//! * The worst position and the most worn rail are those of the coarse run; the same class
//!   and rail are read in the fine run.
//! * **Network means.** One rail's figure is sensitive to its solver path (the whole
//!   default network mirrored, an exact symmetry of the model, moved the most worn rail's
//!   median side wear by a third and the mean over its 70 rails by 0.06 mm: a round-off
//!   difference flips a solve's branch, README "Planner cost"). So the check also compares
//!   the mean, over the rails worn to at least [`WORN_RAIL_SHARE`] of the most worn one's
//!   side wear (the coarse run's), of their median side wear and median worn area: a
//!   systematic step error moves it, a single rail's branch flip moves it little.
//!
//! Units: m and m² inside, as everywhere.

use crate::planner::aggregate::Forecast;
use crate::wear::{StepEstimate, StepStrategy};

/// The step strategy with every step halved (see the module docs).
pub fn halved(step: &StepStrategy) -> StepStrategy {
    scaled(step, 0.5)
}

/// The step strategy with every step size — depth thresholds, caps, constant sizes —
/// multiplied by `factor` (> 0).
pub fn scaled(step: &StepStrategy, factor: f64) -> StepStrategy {
    match *step {
        StepStrategy::Constant {
            wheel_km,
            rail_axle_passages,
        } => StepStrategy::Constant {
            wheel_km: factor * wheel_km,
            rail_axle_passages: factor * rail_axle_passages,
        },
        StepStrategy::Adaptive {
            wheel_depth_mm,
            rail_depth_mm,
            max_wheel_km,
            max_rail_axle_passages,
        } => StepStrategy::Adaptive {
            wheel_depth_mm: factor * wheel_depth_mm,
            rail_depth_mm: factor * rail_depth_mm,
            max_wheel_km: factor * max_wheel_km,
            max_rail_axle_passages: factor * max_rail_axle_passages,
        },
        StepStrategy::Controlled {
            wheel_error_mm,
            rail_error_mm,
            estimate,
            wheel_depth_mm,
            rail_depth_mm,
            max_wheel_km,
            max_rail_axle_passages,
        } => StepStrategy::Controlled {
            wheel_error_mm: wheel_error_mm.map(|e| tolerance_factor(estimate, factor) * e),
            rail_error_mm: rail_error_mm.map(|e| tolerance_factor(estimate, factor) * e),
            estimate,
            wheel_depth_mm: factor * wheel_depth_mm,
            rail_depth_mm: factor * rail_depth_mm,
            max_wheel_km: factor * max_wheel_km,
            max_rail_axle_passages: factor * max_rail_axle_passages,
        },
    }
}

/// The factor on a controlled step's tolerance that scales its steps by `factor`: the
/// midpoint step's global error is of first order in its tolerance, so the tolerance scales
/// as the error; a trapezoid-checked Euler step's local estimate grows with h², so its
/// tolerance scales with `factor²` for the step (and its first-order error) to scale with
/// `factor`.
fn tolerance_factor(estimate: StepEstimate, factor: f64) -> f64 {
    match estimate {
        StepEstimate::Midpoint => factor,
        StepEstimate::Trapezoid => factor * factor,
    }
}

/// One measure in the coarse and the fine run, with the coarse run's sample spread.
#[derive(Debug, Clone, PartialEq)]
pub struct MeasurePair {
    /// What is compared, e.g. "Sd mean of sirio/axle5/a".
    pub what: String,
    pub coarse: f64,
    pub fine: f64,
    /// The coarse run's spread across samples (standard deviation), same unit.
    pub sample_sd: f64,
}

impl MeasurePair {
    /// Estimated numerical error of the coarse (reported) value: 2 |coarse − fine| for a
    /// first-order step error.
    pub fn coarse_error(&self) -> f64 {
        2.0 * (self.coarse - self.fine).abs()
    }
}

/// Rails counted in the network means: median side wear at the horizon at least this share
/// of the most worn rail's (coarse run). A tenth keeps every rail of a curve the traffic
/// flanges on and leaves out straights and wide curves, whose side wear of a few µm has
/// no step error worth reading but a relative change as large as any.
pub const WORN_RAIL_SHARE: f64 = 0.1;

/// The coarse/fine comparison of a forecast.
#[derive(Debug, Clone, PartialEq)]
pub struct StepCheck {
    /// Sd (m) of the worst wheel position, median side wear (m) and median worn area (m²)
    /// of the most worn rail, and the means of both over the worn rails.
    pub measures: Vec<MeasurePair>,
}

impl StepCheck {
    /// Compares the coarse forecast with the fine one (same layout).
    pub fn compare(coarse: &Forecast, fine: &Forecast) -> StepCheck {
        let mut measures = Vec::new();
        if let Some(pair) = worst_wheel_pair(coarse, fine) {
            measures.push(pair);
        }
        measures.extend(most_worn_rail_pairs(coarse, fine));
        measures.extend(worn_rails_mean_pairs(coarse, fine));
        StepCheck { measures }
    }
}

/// The class with the lowest mean Sd at the horizon in the coarse run.
fn worst_wheel_pair(coarse: &Forecast, fine: &Forecast) -> Option<MeasurePair> {
    let last = coarse.last_snapshot()?;
    let class = coarse.worst_class(|_| true)?;
    let sd = coarse.wheel_measures.get(class)?.get(last)?.sd;
    let fine_sd = fine.wheel_measures.get(class)?.get(last)?.sd;
    Some(MeasurePair {
        what: format!(
            "Sd mean of {}",
            coarse.layout.wheel_classes.get(class)?.label
        ),
        coarse: sd.mean,
        fine: fine_sd.mean,
        sample_sd: sd.sd,
    })
}

/// The rail with the largest median side wear at the horizon in the coarse run: its median
/// side wear and median worn area.
fn most_worn_rail_pairs(coarse: &Forecast, fine: &Forecast) -> Vec<MeasurePair> {
    let pairs = || -> Option<Vec<MeasurePair>> {
        let last = coarse.last_snapshot()?;
        let rail = *coarse.rails_by_side_wear().first()?;
        let label = &coarse.layout.rails.get(rail)?.label;
        let (m, f) = (
            coarse.rail_measures.get(rail)?.get(last)?,
            fine.rail_measures.get(rail)?.get(last)?,
        );
        Some(vec![
            MeasurePair {
                what: format!("median side wear of {label}"),
                coarse: m.side.p50,
                fine: f.side.p50,
                sample_sd: m.side.sd,
            },
            MeasurePair {
                what: format!("median worn area of {label}"),
                coarse: m.worn_area.p50,
                fine: f.worn_area.p50,
                sample_sd: m.worn_area.sd,
            },
        ])
    };
    pairs().unwrap_or_default()
}

/// The means over the worn rails (see the module docs) of the median side wear and the
/// median worn area at the horizon, with the mean of their sample sds.
fn worn_rails_mean_pairs(coarse: &Forecast, fine: &Forecast) -> Vec<MeasurePair> {
    let pairs = || -> Option<Vec<MeasurePair>> {
        let last = coarse.last_snapshot()?;
        let ranked = coarse.rails_by_side_wear();
        let most = coarse
            .rail_measures
            .get(*ranked.first()?)?
            .get(last)?
            .side
            .p50;
        let worn: Vec<_> = ranked
            .iter()
            .filter_map(|&r| {
                let m = coarse.rail_measures.get(r)?.get(last)?;
                let f = fine.rail_measures.get(r)?.get(last)?;
                (m.side.p50 >= WORN_RAIL_SHARE * most).then_some((m, f))
            })
            .collect();
        if worn.is_empty() || most <= 0.0 {
            return None;
        }
        let n = worn.len() as f64;
        let mean = |v: &dyn Fn(usize) -> f64| (0..worn.len()).map(v).sum::<f64>() / n;
        let what = |measure: &str| {
            format!(
                "mean median {measure} of the {} rails worn ≥ {:.0} % of the most",
                worn.len(),
                WORN_RAIL_SHARE * 100.0
            )
        };
        Some(vec![
            MeasurePair {
                what: what("side wear"),
                coarse: mean(&|k| worn[k].0.side.p50),
                fine: mean(&|k| worn[k].1.side.p50),
                sample_sd: mean(&|k| worn[k].0.side.sd),
            },
            MeasurePair {
                what: what("worn area"),
                coarse: mean(&|k| worn[k].0.worn_area.p50),
                fine: mean(&|k| worn[k].1.worn_area.p50),
                sample_sd: mean(&|k| worn[k].0.worn_area.sd),
            },
        ])
    };
    pairs().unwrap_or_default()
}
