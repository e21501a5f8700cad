//! Extends the reference trajectories, in parallel, before the samples run.
//!
//! The samples extend the shared trajectories on demand, each under the trajectory's lock, so
//! two worker threads whose samples share a load state would take turns on one
//! trajectory while the other state's waits. Here every trajectory is first extended to what
//! the samples are expected to ask of it — the largest wear-coefficient factor κ of the
//! samples in its load state times the distance (wheels: the most-run vehicle of its
//! start set; rails: the busiest track it represents) of the reference operation sample
//! ([`crate::planner::cells::REFERENCE_SAMPLE`], the one the load cells come from) — by a fixed
//! number of workers taking the costliest trajectories first (wheels, then rails by their
//! passages). A wheel trajectory stops earlier, one day's running (× κ) after the first state in
//! which a wheel breaches a reprofiling limit: the vehicle is turned that evening and starts again
//! from the initial state.
//!
//! Results do not depend on it: a trajectory's steps are the same however far and in whatever
//! order it is extended; a sample that needs more than the estimate extends it further.

use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;

use crate::fleet::ReprofilingPolicy;
use crate::operation::VehicleHistory;
use crate::planner::sample::{daily_traffic, draw_load_state, draw_wear_factor, Trajectories};
use crate::planner::trajectory::{RailTrajectory, WheelTrajectory};
use crate::scenario::Scenario;

/// How far a wheel trajectory is extended: to `distance_m`, or `margin_m` past the first
/// state where a wheel breaches the policy's limits at `diameter_m`.
struct WheelTarget<'p> {
    distance_m: f64,
    margin_m: f64,
    diameter_m: f64,
    policy: &'p ReprofilingPolicy,
}

/// One trajectory and how far to extend it.
enum Job<'t, 'a, 'p> {
    Wheel(&'t Mutex<WheelTrajectory<'a>>, WheelTarget<'p>),
    Rail(&'t Mutex<RailTrajectory<'a>>, f64),
}

/// Extends a wheel trajectory one step at a time until it reaches its target.
fn extend_wheels(t: &mut WheelTrajectory, target: &WheelTarget) {
    let mut until = target.distance_m;
    loop {
        let Some(last) = t.steps.last() else { return };
        let reached = last.distance_m;
        let breached = last.measures.iter().any(|m| {
            !target
                .policy
                .breaches(&m.measures(), target.diameter_m)
                .is_empty()
        });
        if breached {
            until = until.min(reached + target.margin_m);
        }
        let steps = t.steps.len();
        if reached >= until {
            return;
        }
        // `extend_to` just past the last state takes exactly one step.
        t.extend_to(reached + f64::EPSILON * reached.max(1.0));
        if t.steps.len() == steps {
            return; // failed or stationary: the samples report it
        }
    }
}

impl Job<'_, '_, '_> {
    fn run(&self) {
        // A poisoned lock (a panicked worker) is left to the samples to report.
        match self {
            Job::Wheel(t, target) => {
                if let Ok(mut t) = t.lock() {
                    extend_wheels(&mut t, target);
                }
            }
            Job::Rail(t, target) => {
                if let Ok(mut t) = t.lock() {
                    t.extend_to(*target);
                }
            }
        }
    }
}

/// Largest wear-coefficient factor of the `samples` in each load state (0: no sample).
fn largest_factors(s: &Scenario, samples: &[u32]) -> Vec<f64> {
    let mut kappa = vec![0.0_f64; s.planner.load_states().len()];
    for &i in samples {
        let f = draw_load_state(s, i);
        let factor = draw_wear_factor(s.run.seed, i, s.planner.wear_median, s.planner.wear_log_sd);
        kappa[f] = kappa[f].max(factor);
    }
    kappa
}

/// The jobs, costliest first.
fn jobs<'t, 'a, 'p>(
    s: &Scenario,
    t: &'t Trajectories<'a>,
    reference: &[VehicleHistory],
    samples: &[u32],
    policy: &'p ReprofilingPolicy,
) -> Vec<Job<'t, 'a, 'p>> {
    let traffic = daily_traffic(s, reference, s.run.horizon_days as usize);
    let kappa = largest_factors(s, samples);
    let mut out = Vec::new();
    for (set, per_state) in t.wheels.iter().enumerate() {
        // The vehicles that start on the set (those turned to it later need less).
        let in_set = || (0..t.vehicle_set.len()).filter(move |&v| t.vehicle_set[v] == set);
        let total = |v: usize| traffic.vehicle_m[v].iter().sum::<f64>();
        let day = |v: usize| traffic.vehicle_m[v].iter().copied().fold(0.0, f64::max);
        // A joined vehicle starts at its wheels' equivalent states.
        let from = |v: usize, state: usize| match (t.vehicle_set[v] == set, &t.joins[v][state]) {
            (true, Some(j)) => j.iter().map(|w| w.from_m).fold(0.0, f64::max),
            _ => 0.0,
        };
        let busiest_day = in_set().map(day).fold(0.0, f64::max);
        let diameter_m = in_set()
            .map(|v| {
                s.fleet.vehicles[v]
                    .wheels
                    .first()
                    .map_or(0.0, |w| w.diameter_m)
            })
            .fold(0.0, f64::max);
        for (state, (traj, &k)) in per_state.iter().zip(&kappa).enumerate() {
            if k > 0.0 {
                let distance = in_set()
                    .map(|v| from(v, state) + k * total(v))
                    .fold(0.0, f64::max);
                let target = WheelTarget {
                    distance_m: distance,
                    margin_m: k * busiest_day,
                    diameter_m,
                    policy,
                };
                out.push(Job::Wheel(traj, target));
            }
        }
    }
    let mut passages = vec![0.0_f64; t.rails.len()];
    for (rail, track) in t.rail_of.iter().zip(&t.rail_track) {
        let total: f64 = traffic.track[track.index()].iter().map(|d| d.0).sum();
        passages[rail.curve] = passages[rail.curve].max(total);
    }
    let mut rails: Vec<(f64, Job)> = Vec::new();
    for (per_state, &p) in t.rails.iter().zip(&passages) {
        for (traj, &k) in per_state.iter().zip(&kappa) {
            if k > 0.0 && p > 0.0 {
                rails.push((k * p, Job::Rail(traj, k * p)));
            }
        }
    }
    rails.sort_by(|a, b| b.0.total_cmp(&a.0));
    out.extend(rails.into_iter().map(|(_, j)| j));
    out
}

/// Extends the trajectories the `samples` will read under `policy`, with as many workers as
/// the current rayon pool has threads; `reference` is the reference operation sample's
/// histories; `done` is called after each trajectory with (done, total); once `stop` is
/// true no further trajectory is started.
pub fn prewarm(
    s: &Scenario,
    t: &Trajectories,
    reference: &[VehicleHistory],
    samples: &[u32],
    policy: &ReprofilingPolicy,
    done: &(dyn Fn(usize, usize) + Sync),
    stop: &(dyn Fn() -> bool + Sync),
) {
    let jobs = jobs(s, t, reference, samples, policy);
    let next = AtomicUsize::new(0);
    let finished = AtomicUsize::new(0);
    // A shared queue instead of a parallel iterator: rayon's halving would hand one worker
    // both wheel trajectories (the first half of the list) while the other took the rails.
    rayon::scope(|scope| {
        for _ in 0..rayon::current_num_threads() {
            scope.spawn(|_| loop {
                let i = next.fetch_add(1, Ordering::Relaxed);
                let Some(job) = jobs.get(i) else { break };
                if stop() {
                    break;
                }
                job.run();
                done(finished.fetch_add(1, Ordering::Relaxed) + 1, jobs.len());
            });
        }
    });
}
