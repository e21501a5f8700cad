//! Mirror symmetry of the planner on the reproduction ring (issue 15): turning the ring's
//! middle arc from a left into a right curve must not change the forecast, since every
//! wheel sees the same curves with its sides swapped and the vehicle is symmetric. What is
//! left is numerical: a steady-curving solve that stalls on one side and not on the other,
//! or takes another branch. Issue 15's target: the worst wheel's Sd agrees to ≤ 1 % of its
//! Sd loss over the whole horizon (2 days, the ring's own 0.05 mm steps). With the 2 mm box
//! smoothing it was 30 % (0.24 of 0.81 mm); with the Gaussian smoothing 0.9 %; with the
//! contact forces made continuous in the shift (blended point sets, load centre) 1.7 %
//! (26.6 µm of 1.56 mm), when each run accepted two or three stalled solves. Since no stall
//! is accepted (session 8) it is 3.9 % (61 µm of 1.58 mm, 24 µm after the first day): every
//! solve but one per run converges to 1e-8 of the weight. The one that fails from every start
//! (stalled at 5e-2 of the weight; its cell then reuses its previous loads) is, in the
//! all-left ring, the R 300 m cell that carries all three arcs, and in the mirrored ring the
//! R −300 m cell of the middle arc alone, while that ring's R 300 m cell converges: the same
//! solve, a round-off apart (the loads are summed in another order), fails in one run and
//! converges in the other, and the reused loads cover three arcs in one run and one in the
//! other. Settling the failed cell instead (it converges there) leaves 3.9 %: the settled
//! equilibrium is another branch than the one the converging warm start follows. The bound
//! asserted was 5 %, a guard against a return of the old asymmetry (30 %). Session 12's profile continuation (a failed solve follows its last
//! equilibrium through intermediate profiles) converts the mirrored ring's failure, not the
//! all-left ring's two, and leaves 4.5 % (71.6 µm of 1.58 mm): the two runs' steps part at
//! step 30 without any failure, where the worn flange's deepest wear moves by 0.6 mm in one
//! run and 2.3 mm in the other.
//!
//! Since session 17 a right curve is solved as its mirror image (the left curve with wheels
//! and rails swapped, `planner::quasi_static::SolveFrame`), so the mirrored ring's R −300 m
//! cell is the same computation as its R 300 m cell and its loads equal them to the last
//! bit: **0.96 %** (15.1 µm of 1.583 mm), and the bound here is the 1 %. What is
//! left is round-off: the all-left ring sums one cell (three arcs), the mirrored ring two
//! (two arcs and one), so the loads differ in their last bits; the two runs' wheel steps
//! agree to the kilometre for 144 steps and part from step 145 (1353 against 1354 km),
//! where a warm start converges in one run and needs the centred start in the other (2
//! against 4 such solves), and each run then has its own two failed solves (steps 286 and
//! 343 in one, 186 in the other). The margin to the bound is small (4 %): the remaining
//! sensitivity is that of the solver's start order at a contact jump, a round-off apart.

use crate::common;

use std::collections::BTreeMap;

use railwear::planner::engine::plan;
use railwear::planner::record::{PlanResult, SampleOutcome};

/// Sd of every wheel at every snapshot, by (vehicle, class, snapshot).
fn flange_thickness(result: &PlanResult) -> BTreeMap<(usize, usize, usize), f64> {
    let out = match &result.records[0].outcome {
        SampleOutcome::Done(o) => o,
        SampleOutcome::Failed(f) => panic!("the ring failed: {f:?}"),
    };
    out.wheel_measures
        .iter()
        .map(|m| ((m.vehicle, m.class, m.snapshot), m.sd_m))
        .collect()
}

#[test]
fn mirroring_the_middle_arc_leaves_the_forecast_within_one_percent_of_the_sd_loss() {
    let options = common::one_sample(11);
    let left =
        flange_thickness(&plan(&common::ring_scenario("mirror-left", 300.0), &options).unwrap());
    let right =
        flange_thickness(&plan(&common::ring_scenario("mirror-right", -300.0), &options).unwrap());
    assert_eq!(left.len(), right.len());
    let new = left.values().cloned().fold(f64::NEG_INFINITY, f64::max);
    let loss = left.values().map(|sd| new - sd).fold(0.0, f64::max);
    let worst = left
        .iter()
        .map(|(k, sd)| (sd - right[k]).abs())
        .fold(0.0, f64::max);
    eprintln!("mirrored ring: Sd within {worst:e} m of an Sd loss of {loss:e} m");
    assert!(loss > 1e-3, "the flanges must wear: {loss}");
    assert!(worst <= 0.01 * loss, "{worst:e} m against {loss:e} m");
}
