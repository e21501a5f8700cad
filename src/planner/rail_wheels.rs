//! The own fleet's wheel states that the rails wear against (issue 16 item 1).
//!
//! The rails see the fleet's wheels as they wear, not only the initial wheels: seed 000
//! (§2.3, Fig. 8) runs each rail step against the whole wheel evolution, new to worn,
//! "with the same frequency"; seed 003 mixes wheel classes as w = Σ_j w_j p_j; seed 001
//! runs its rails under three A32 wheel profiles (new, ≈ 28 000 and ≈ 51 000 km), equally
//! weighted.
//!
//! Here each start set's reference wheel trajectory (one per load state, at the median wear
//! factor κ = 1) is read at `count` distances spread evenly over the wheels' running life
//! within the horizon:
//! * the life ends at the reference operation's mean distance per vehicle of the set over
//!   the horizon, or earlier at the first state in which a wheel breaches the fleet's
//!   reprofiling limits (or its preventive interval): turned wheels start again from their
//!   initial profiles, so the fleet keeps cycling through the same states;
//! * each state is the trajectory's step nearest to its distance (the trajectory's own
//!   profiles, not interpolated ones), and its weight is its share of the distance run,
//!   by the trapezoidal rule on the distances actually taken (axles pass a rail equally
//!   often per kilometre, so these are the shares of the axle passages; a load linear in the
//!   distance is averaged exactly).
//!
//! Assumptions, stated: the mix is the horizon's mean, applied from the first day (a rail's
//! early steps see worn wheels too; over a horizon much longer than a wheel life the mix is
//! what the rail sees); the wheels wear against the nominal rails, not the rails' current
//! state (the rails move less than the wheels within a wheel life: seed 000's time-scale
//! separation); samples with another wear factor or operation see the reference mix.
//! Distances in metres.

use std::sync::Mutex;

use rayon::prelude::*;

use crate::fleet::ReprofilingPolicy;
use crate::planner::trajectory::WheelTrajectory;
use crate::profile::Profile;
use crate::stats::trapezoid_weights;

/// One wheel state the rails run against.
#[derive(Debug, Clone, PartialEq)]
pub struct RailWheelState {
    /// Profiles of every wheel in fleet order.
    pub profiles: Vec<Profile>,
    /// Share of the set's axle passages (the states' shares sum to 1).
    pub share: f64,
    /// Intermediate states of the trajectory between the previous state and this one (at
    /// most [`MAX_APPROACH`]): the continuation path of this state's first steady-curving
    /// solve, so that a worn state's equilibrium is found from its less worn neighbour's
    /// in steps the wheel trajectory itself took.
    pub approach: Vec<Vec<Profile>>,
}

impl RailWheelState {
    /// A single set taken as it is (other traffic's class, or the initial wheels).
    pub fn only(profiles: Vec<Profile>) -> Self {
        Self {
            profiles,
            share: 1.0,
            approach: Vec::new(),
        }
    }
}

/// A wheel set's states for the rails, new to worn.
pub type WheelStates = Vec<RailWheelState>;

/// Most intermediate states on the continuation path to a wheel state.
pub const MAX_APPROACH: usize = 8;

/// How far a start set's wheels run within the horizon, and what ends a wheel's life.
#[derive(Debug, Clone, Copy)]
pub struct WheelLife<'p> {
    /// Mean distance per vehicle of the set over the horizon (reference operation), m.
    pub horizon_m: f64,
    /// Wheel diameter for the policy's diameter limit, m.
    pub diameter_m: f64,
    pub policy: &'p ReprofilingPolicy,
}

/// The states of every trajectory: `[set][load state]`, extended in parallel (each
/// trajectory's steps do not depend on who extends it, so neither do the states).
pub fn states_of_all(
    wheels: &[Vec<Mutex<WheelTrajectory>>],
    lives: &[WheelLife],
    count: usize,
) -> Result<Vec<Vec<WheelStates>>, String> {
    let jobs: Vec<(usize, &Mutex<WheelTrajectory>)> = wheels
        .iter()
        .enumerate()
        .flat_map(|(set, per_state)| per_state.iter().map(move |t| (set, t)))
        .collect();
    let states: Vec<WheelStates> = jobs
        .par_iter()
        .map(|&(set, t)| {
            let mut t = t.lock().map_err(|_| "a worker panicked".to_string())?;
            states_along(&mut t, &lives[set], count)
        })
        .collect::<Result<_, String>>()?;
    let mut states = states.into_iter();
    Ok(wheels
        .iter()
        .map(|per_state| per_state.iter().filter_map(|_| states.next()).collect())
        .collect())
}

/// `count` states of `t` over its life (see the module header); one state (the initial
/// wheels, weight 1) when `count` is 1 or the life is empty.
pub fn states_along(
    t: &mut WheelTrajectory,
    life: &WheelLife,
    count: usize,
) -> Result<WheelStates, String> {
    let end_m = if count < 2 || life.horizon_m <= 0.0 {
        0.0
    } else {
        life_end_m(t, life)
    };
    if end_m <= 0.0 {
        return Ok(vec![RailWheelState::only(t_profiles(t, 0))]);
    }
    let mut picked: Vec<usize> = (0..count)
        .map(|k| nearest_step(t, end_m * k as f64 / (count - 1) as f64))
        .collect();
    picked.dedup();
    let x: Vec<f64> = picked.iter().map(|&i| t.steps[i].distance_m).collect();
    let weights = trapezoid_weights(&x);
    Ok(picked
        .iter()
        .zip(weights)
        .enumerate()
        .map(|(k, (&i, share))| RailWheelState {
            profiles: t_profiles(t, i),
            share,
            approach: match k {
                0 => Vec::new(),
                _ => approach(picked[k - 1], i)
                    .map(|step| t_profiles(t, step))
                    .collect(),
            },
        })
        .collect())
}

/// At most [`MAX_APPROACH`] step indices strictly between `from` and `to`, evenly spread.
fn approach(from: usize, to: usize) -> impl Iterator<Item = usize> {
    let between = to.saturating_sub(from + 1);
    let n = between.min(MAX_APPROACH);
    let mut steps: Vec<usize> = (1..=n)
        .map(|k| from + (k * (between + 1)) / (n + 1))
        .collect();
    steps.dedup();
    steps.into_iter()
}

fn t_profiles(t: &WheelTrajectory, step: usize) -> Vec<Profile> {
    t.steps[step].profiles.clone()
}

/// Where the wheels' life within the horizon ends: the horizon's distance, the preventive
/// interval, or the first state breaching a limit, whichever comes first; the trajectory
/// is extended to it (and ends earlier only if the trajectory stops).
fn life_end_m(t: &mut WheelTrajectory, life: &WheelLife) -> f64 {
    let end = life
        .policy
        .interval_m
        .map_or(life.horizon_m, |i| i.min(life.horizon_m));
    t.extend_to(end);
    let breach = t.steps.iter().find(|s| {
        s.measures.iter().any(|m| {
            !life
                .policy
                .breaches(&m.measures(), life.diameter_m)
                .is_empty()
        })
    });
    let reached = t.steps.last().map_or(0.0, |s| s.distance_m);
    breach.map_or(end, |s| s.distance_m).min(reached)
}

/// Index of the step whose distance is nearest to `x_m`.
pub fn nearest_step(t: &WheelTrajectory, x_m: f64) -> usize {
    let mut best = 0;
    for (i, s) in t.steps.iter().enumerate() {
        if (s.distance_m - x_m).abs() < (t.steps[best].distance_m - x_m).abs() {
            best = i;
        }
    }
    best
}
