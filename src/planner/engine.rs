//! The planner run: from a loaded scenario to a [`PlanResult`]. This file keeps the run;
//! each stage before it has its own ([`crate::planner::prepare`] gathers 1 and 2; errors in
//! [`crate::planner::error`], options in [`crate::planner::options`]):
//!
//! 1. **Layout** ([`crate::planner::wheel_layout`]): the vehicle models at their payload
//!    states, the initial wheel sets with their grids, the wheel position classes (vehicle
//!    type × axle × side) — fixed by the scenario, so every shard has the same.
//! 2. **Load cells** from the reference operation sample ([`crate::planner::load_cells`],
//!    on [`crate::planner::cells`]): each vehicle type's wheel cells with their rails, and the
//!    rails (section × track × side) with their distinct curves and traffic mixes. The run
//!    description the summary prints is [`crate::planner::description`].
//! 3. **Trajectories** ([`crate::planner::build`], [`crate::planner::trajectory`]): one per
//!    (vehicle start set, friction state) and per (distinct rail curve, friction state),
//!    created empty and extended on demand by the samples — the wear-load cache. Their states
//!    are a pure function of their inputs, whichever sample or thread extends them first, so
//!    results do not depend on the thread count.
//! 4. **Samples** in parallel (rayon, `--threads`), collected in sample order; a sample that
//!    starts after `--max-minutes`, or after a stop was asked for ([`RunHooks::stop`]: SIGINT
//!    or SIGTERM in the command line), is not run and is listed in `not_run`.
//!
//! **Resuming** ([`plan_with`], issue 20): the records of samples finished by an earlier,
//! interrupted run are given back ([`RunHooks::finished`]) and only the others are run; each
//! new record is handed to [`RunHooks::on_sample`] as soon as it is done (the command line
//! writes it to disk). Trajectories are not saved: they are rebuilt as far as the remaining
//! samples need them. A resumed result equals the uninterrupted one: the samples'
//! records do not depend on which samples ran with them (shared trajectories are a pure
//! function of their inputs), and the solve counts come from the records
//! ([`CacheStats::of_records`]).

use std::collections::BTreeSet;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Instant;

use rayon::prelude::*;

use crate::planner::build::{build_trajectories, join_measured};
use crate::planner::prepare::prepare;
use crate::planner::prewarm::prewarm;
use crate::planner::record::{CacheStats, PlanLayout, PlanResult, SampleRecord};
use crate::planner::sample::{run_sample, SampleContext};
use crate::scenario::Scenario;

pub use crate::planner::error::PlannerError;
pub use crate::planner::options::PlanOptions;

/// Checks a plan's layout before its samples run (`Err`: the reason not to go on).
pub type LayoutCheck<'h> = &'h (dyn Fn(&PlanLayout) -> Result<(), String> + Sync);
/// Keeps a finished sample's record (`Err`: why it could not).
pub type SampleKeeper<'h> = &'h (dyn Fn(&SampleRecord) -> Result<(), String> + Sync);

/// What a resumable run is told and tells (all optional; [`RunHooks::default`] is a plain
/// run).
#[derive(Default)]
pub struct RunHooks<'h> {
    /// Records of samples an earlier run of the same plan finished: not run again.
    pub finished: Vec<SampleRecord>,
    /// Called once with the plan's layout before any sample runs: refuses (with its message)
    /// to go on, e.g. when the finished records come from another plan.
    pub on_layout: Option<LayoutCheck<'h>>,
    /// Called with each new record as soon as it is done, from the worker that ran it.
    pub on_sample: Option<SampleKeeper<'h>>,
    /// Once set, samples not yet started are not run (listed in `not_run`) and the
    /// reference trajectories not yet started are not extended.
    pub stop: Option<&'h AtomicBool>,
}

impl RunHooks<'_> {
    fn stopped(&self) -> bool {
        self.stop.is_some_and(|s| s.load(Ordering::Relaxed))
    }
}

/// Runs the plan's samples of `options.shard`.
pub fn plan(scenario: &Scenario, options: &PlanOptions) -> Result<PlanResult, PlannerError> {
    plan_with(scenario, options, &RunHooks::default())
}

/// As [`plan`], resumable: see [`RunHooks`] and the module docs.
pub fn plan_with(
    scenario: &Scenario,
    options: &PlanOptions,
    hooks: &RunHooks,
) -> Result<PlanResult, PlannerError> {
    let policy = scenario.fleet.reprofiling.clone();
    let mut results = run_policies(scenario, options, std::slice::from_ref(&policy), hooks)?;
    Ok(results.remove(0))
}

/// Runs the plan once per reprofiling policy, sharing the wear trajectories (the policy
/// decides when wheels are turned, not how they wear): the reprofiling study.
pub fn plan_policies(
    scenario: &Scenario,
    options: &PlanOptions,
    policies: &[crate::fleet::ReprofilingPolicy],
) -> Result<Vec<PlanResult>, PlannerError> {
    run_policies(scenario, options, policies, &RunHooks::default())
}

fn run_policies(
    scenario: &Scenario,
    options: &PlanOptions,
    policies: &[crate::fleet::ReprofilingPolicy],
    hooks: &RunHooks,
) -> Result<Vec<PlanResult>, PlannerError> {
    let started = Instant::now();
    let prepared = prepare(scenario, options)?;
    if let Some(check) = hooks.on_layout {
        check(&prepared.layout).map_err(PlannerError::Resume)?;
    }
    let mut scenario = scenario.clone();
    scenario.run.seed = options.seed;
    let shard_samples: BTreeSet<u32> = options
        .shard
        .samples(u64::from(options.samples))
        .map(|i| i as u32)
        .collect();
    let done = finished_samples(hooks, &shard_samples, policies.len())?;
    let indices: Vec<u32> = shard_samples.difference(&done).copied().collect();
    if indices.is_empty() {
        // No sample reads a rail: the wheel states need not be found (they extend every
        // wheel trajectory over the horizon).
        scenario.planner.rail_wheel_states = 1;
    }
    let mut trajectories = build_trajectories(&scenario, &prepared, &options.progress)?;
    let pool = match options.threads {
        Some(n) => Some(
            rayon::ThreadPoolBuilder::new()
                .num_threads(n)
                .build()
                .map_err(|e| PlannerError::Threads(n, e.to_string()))?,
        ),
        None => None,
    };
    let mut join = || join_measured(&scenario, &prepared, &mut trajectories, &options.progress);
    let measured_start = match &pool {
        Some(p) => p.install(&mut join),
        None => join(),
    }?;
    let bar = &options.progress;
    bar.begin((indices.len() * policies.len()) as u64);
    let deadline = options.max_minutes.map(|m| m * 60.0);
    // With a time limit the samples extend the trajectories themselves, so that the limit
    // is checked between samples.
    // Every policy has the fleet's limits; the first one's serve as the estimate.
    if let (None, Some(policy)) = (deadline, policies.first()) {
        let tick = |done: usize, total: usize| {
            bar.note(&format!("reference trajectories {done}/{total}"));
        };
        let warm = || {
            let reference = &prepared.reference;
            let stop = || hooks.stopped();
            prewarm(
                &scenario,
                &trajectories,
                reference,
                &indices,
                policy,
                &tick,
                &stop,
            )
        };
        match &pool {
            Some(p) => p.install(warm),
            None => warm(),
        }
    }
    let mut results = Vec::with_capacity(policies.len());
    for policy in policies {
        let ctx = SampleContext {
            scenario: &scenario,
            trajectories: &trajectories,
            snapshot_days: &prepared.layout.snapshot_days,
            rails_total: prepared.layout.rails.len(),
            policy,
        };
        let run_one = |&i: &u32| -> Result<Option<SampleRecord>, PlannerError> {
            let late = deadline.is_some_and(|d| started.elapsed().as_secs_f64() > d);
            if late || hooks.stopped() {
                return Ok(None);
            }
            let r = run_sample(&ctx, i);
            if let Some(keep) = hooks.on_sample {
                keep(&r).map_err(PlannerError::Resume)?;
            }
            bar.advance(1);
            Ok(Some(r))
        };
        let outcomes: Vec<Result<Option<SampleRecord>, PlannerError>> = match &pool {
            Some(p) => p.install(|| indices.par_iter().map(run_one).collect()),
            None => indices.par_iter().map(run_one).collect(),
        };
        let mut records: Vec<SampleRecord> = hooks.finished.clone();
        let mut not_run = Vec::new();
        for (i, o) in indices.iter().zip(outcomes) {
            match o? {
                Some(r) => records.push(r),
                None => not_run.push(*i),
            }
        }
        records.sort_by_key(|r| r.sample);
        let cache = CacheStats::of_records(&records);
        results.push(PlanResult {
            layout: prepared.layout.clone(),
            shard: format!("{}/{}", options.shard.index, options.shard.count),
            records,
            not_run,
            cache,
            wall_seconds: started.elapsed().as_secs_f64(),
            measured_start,
        });
    }
    bar.end();
    Ok(results)
}

/// The samples of the finished records, each once and of this shard; a resumed study
/// (several policies) is not supported.
fn finished_samples(
    hooks: &RunHooks,
    shard: &BTreeSet<u32>,
    policies: usize,
) -> Result<BTreeSet<u32>, PlannerError> {
    if !hooks.finished.is_empty() && policies != 1 {
        return Err(PlannerError::Resume(
            "a run of several reprofiling policies cannot be resumed".into(),
        ));
    }
    let mut done = BTreeSet::new();
    for r in &hooks.finished {
        if !shard.contains(&r.sample) {
            return Err(PlannerError::Resume(format!(
                "finished sample {} is not a sample of this run's shard",
                r.sample
            )));
        }
        if !done.insert(r.sample) {
            return Err(PlannerError::Resume(format!(
                "sample {} is finished twice",
                r.sample
            )));
        }
    }
    Ok(done)
}

#[cfg(test)]
mod tests {
    //! The rails' traffic mix with other traffic: its axle shares are those of the passage
    //! accounting (`sample::daily_traffic`, which counts the same reference runs and the
    //! other traffic's daily rate independently of the mix), and an other traffic's share is
    //! split over its wheel classes by their probabilities.

    use super::*;
    use crate::fleet::{ClassVariation, OtherTraffic};
    use crate::planner::build::{rail_trajectory, step_settings};
    use crate::planner::rail_wheels::{RailWheelState, WheelStates};
    use crate::planner::shard::Shard;
    use crate::profile::Profile;
    use std::path::Path;

    fn scenario_with_other_traffic() -> Scenario {
        let root = Path::new(env!("CARGO_MANIFEST_DIR"));
        let mut s = Scenario::load(&root.join("tests/data/planner/scenario.toml")).unwrap();
        // A second class (the same new profile under another id), so the split is visible.
        let mut worn = s.fleet.wheel_classes[0].clone();
        worn.id = "second".into();
        s.fleet.wheel_classes.push(worn);
        s.fleet.other_traffic.push(OtherTraffic {
            id: "freight".into(),
            vehicle_type: 0,
            nodes: vec!["A".into(), "B".into()],
            runs_per_day: 3.0,
            both_directions: true,
            class_probabilities: vec![0.25, 0.75],
            variation: ClassVariation::Fixed,
        });
        let route = s
            .network
            .route(&s.fleet.other_traffic[0].nodes, "test")
            .unwrap();
        s.other_traffic_routes.push(route);
        s
    }

    fn one_sample() -> PlanOptions {
        PlanOptions {
            samples: 1,
            seed: 7,
            threads: Some(1),
            shard: Shard::WHOLE,
            max_minutes: None,
            progress: Default::default(),
        }
    }

    #[test]
    fn other_traffic_enters_the_rail_mix_with_its_axles_and_classes() {
        let s = scenario_with_other_traffic();
        let p = prepare(&s, &one_sample()).unwrap();
        let days = s.run.horizon_days as usize;
        let traffic = crate::planner::sample::daily_traffic(&s, &p.reference, days);
        let line = s.network.section_index("L1").unwrap();
        let mut checked = 0;
        for spec in p.rails.specs.iter().filter(|r| r.cell.section == line) {
            let t = line * 3 + spec.cell.track.index();
            let all: f64 = traffic.track[t].iter().map(|d| d.0).sum();
            let other = 3.0 * days as f64 * f64::from(s.fleet.vehicle_types[0].axles);
            let share = |set: usize| -> f64 {
                spec.mix
                    .iter()
                    .filter(|m| m.wheel_set == set)
                    .map(|m| m.axle_share)
                    .sum()
            };
            let classes = p.starts.sets.len();
            let (first, second) = (share(classes), share(classes + 1));
            assert!((spec.mix.iter().map(|m| m.axle_share).sum::<f64>() - 1.0).abs() < 1e-12);
            assert!(
                (first + second - other / all).abs() < 1e-12,
                "{:?}",
                spec.mix
            );
            assert!((second - 3.0 * first).abs() < 1e-12, "{:?}", spec.mix);
            checked += 1;
        }
        assert_eq!(checked, 2, "both tracks of the line");
    }

    #[test]
    fn a_rail_under_two_wheel_states_takes_their_share_weighted_loads() {
        // Seed 003's w = Σ_j w_j p_j: a rail run against a mix of the new wheels (p 0.3) and
        // the same wheels after 1000 km of their own reference trajectory (p 0.7) takes, on
        // every node of both rails, 0.3 × the new wheels' load + 0.7 × the worn wheels'.
        // Each state is solved on its own (its own warm start); 1e-9 of the largest depth
        // leaves room for the summation order only.
        let root = Path::new(env!("CARGO_MANIFEST_DIR"));
        let mut s = Scenario::load(&root.join("tests/data/planner/scenario.toml")).unwrap();
        // The states are given below; the trajectories need not find their own.
        s.planner.rail_wheel_states = 1;
        let p = prepare(&s, &one_sample()).unwrap();
        let trajectories = build_trajectories(&s, &p, &Default::default()).unwrap();
        let new = p.starts.sets[0].1.clone();
        let worn = {
            let mut t = trajectories.wheels[0][0].lock().unwrap();
            t.extend_to(1000e3);
            t.steps.last().unwrap().profiles.clone()
        };
        assert_ne!(worn, new, "the wheels wore");
        let spec = p
            .rails
            .specs
            .iter()
            .find(|r| r.cell.radius_m.is_some_and(|r| r.abs() < 1000.0))
            .expect("a curved rail");
        let state = s.planner.load_states()[0];
        let loads = |states: WheelStates| {
            let mut t = rail_trajectory(
                &s,
                &p,
                spec,
                (state, &[&states]),
                step_settings(&s),
                &Default::default(),
            )
            .unwrap();
            let rails = t.steps[0].profiles.clone();
            t.loads_at(&rails).unwrap().unwrap()
        };
        let state = |profiles: &Vec<Profile>, share: f64| RailWheelState {
            profiles: profiles.clone(),
            share,
            approach: Vec::new(),
        };
        // The single-state runs keep the other state at share 0, so that every state's solve
        // starts where it starts in the mix (a worn state from the new one's equilibrium; a
        // cold start lands within the solver's tolerance of it, ~1e-6 of the loads, which
        // is not what this test is about).
        let mixed = loads(vec![state(&new, 0.3), state(&worn, 0.7)]);
        let only_new = loads(vec![state(&new, 1.0), state(&worn, 0.0)]);
        let only_worn = loads(vec![state(&new, 0.0), state(&worn, 1.0)]);
        for r in 0..2 {
            let peak = mixed[r].max_depth();
            assert!(peak > 0.0, "rail {r} wears");
            for (i, d) in mixed[r].depth.iter().enumerate() {
                let sum = 0.3 * only_new[r].depth[i] + 0.7 * only_worn[r].depth[i];
                assert!(
                    (d - sum).abs() <= 1e-9 * peak,
                    "rail {r} node {i}: {d} vs {sum}"
                );
            }
        }
        let differs = (0..only_new[0].depth.len()).any(|i| {
            (only_new[0].depth[i] - only_worn[0].depth[i]).abs() > 1e-3 * mixed[0].max_depth()
        });
        assert!(differs, "the two states load the rail differently");
    }
}
