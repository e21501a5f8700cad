//! One Monte Carlo sample: draw the stochastic inputs, sample the operation, run every wheel
//! and rail through its reference trajectory, apply the reprofiling policy, and record the
//! snapshots, measures, limits and workshop events ([`crate::planner::record`]).
//!
//! * **Time**: days from the start; a snapshot at t days is the state after ⌊t⌋ days of
//!   running. Each run's distance counts on the day it starts.
//! * **Reprofiling**: every evening each vehicle's wheels are checked against the policy
//!   (EN 15313 limits by diameter, operator limits and interval); when one wheel is due,
//!   all wheelsets of the vehicle are turned (a workshop visit): the cut restores the worst
//!   flange (policy turning loss), the wheels return to their initial profile at the new
//!   diameter — or are replaced when the cut would pass the scrap diameter. The diameter
//!   does not change the wear rate (a few per cent of radius over a wheel's life).
//! * **Time to limit**: per wheel, the first day it breaches a limit itself; a wheel turned
//!   earlier because another wheel of its vehicle was due is censored at that turning.
//! * **Rails**: axle passages and tonnage per track from the sample's runs (every vehicle's
//!   axles on both rails of the track it uses) plus other traffic at its expected daily
//!   rate; the rail state at P passages is the reference trajectory's at κ·P.

use std::collections::BTreeMap;
use std::sync::Mutex;

use rand::Rng;
use rand_distr::{Distribution, LogNormal};

use crate::fleet::{Fleet, TurningOutcome};
use crate::operation::SampleSettings;
use crate::planner::cells::{RailCurveSide, SectionTrack};
use crate::planner::join::JoinedWheel;
use crate::planner::record::{
    RailMeasureRow, RailObservation, SampleFailure, SampleOutcome, SampleOutput, SampleRecord,
    SampledInputs, TimeToLimitRow, TrajectoryKey, TrajectoryRead, TurningRow, WheelMeasureRow,
    WheelObservation,
};
use crate::planner::seeds::{sample_rng, Purpose};
use crate::planner::trajectory::{RailTrajectory, WheelState, WheelTrajectory};
use crate::scenario::planner_settings::LoadModel;
use crate::scenario::Scenario;

/// Seconds per day.
const DAY_S: f64 = 86_400.0;

/// Where each vehicle and rail finds its trajectory, shared by all samples.
pub struct Trajectories<'a> {
    /// [vehicle start set][load state: (friction state, irregularity realisation)].
    pub wheels: Vec<Vec<Mutex<WheelTrajectory<'a>>>>,
    /// Per vehicle: its start set.
    pub vehicle_set: Vec<usize>,
    /// Per vehicle: the set of its design profiles, which a turning restores.
    pub turned_set: Vec<usize>,
    /// [vehicle][load state]: its measured wheels' places on its design set's trajectory
    /// ([`crate::planner::join`]), `None` for a vehicle that starts at the start of its own
    /// start set's trajectory.
    pub joins: Vec<Vec<Option<Vec<JoinedWheel>>>>,
    /// Per vehicle: the diameter of a new wheelset (a scrapped one's replacement), m.
    pub new_diameter_m: Vec<f64>,
    /// [rail trajectory][load state].
    pub rails: Vec<Vec<Mutex<RailTrajectory<'a>>>>,
    /// Per layout rail: its rail trajectory and side of travel.
    pub rail_of: Vec<RailCurveSide>,
    /// Per layout rail: its section and track.
    pub rail_track: Vec<SectionTrack>,
    /// Per vehicle: initial measures of each wheel (for the turning cut).
    pub initial_sd_m: Vec<Vec<f64>>,
    /// Per vehicle: lateral extent of each wheel profile, m (volume of a cut).
    pub wheel_width_m: Vec<Vec<f64>>,
    /// Per vehicle: layout wheel class of each wheel.
    pub wheel_class: Vec<Vec<usize>>,
}

/// Fixed inputs of every sample.
pub struct SampleContext<'a> {
    pub scenario: &'a Scenario,
    pub trajectories: &'a Trajectories<'a>,
    pub snapshot_days: &'a [f64],
    pub rails_total: usize,
    /// The reprofiling policy (the fleet's, or a study's variant of it).
    pub policy: &'a crate::fleet::ReprofilingPolicy,
}

/// Why a sample stopped: the stage (operation, wheel wear, rail wear) and its reason.
struct Failure {
    stage: &'static str,
    reason: String,
}

impl Failure {
    fn at(stage: &'static str, reason: impl Into<String>) -> Self {
        Failure {
            stage,
            reason: reason.into(),
        }
    }
}

/// Draws the friction state: index into the collective.
pub fn draw_friction(seed: u64, sample: u32, states: &[(f64, f64)]) -> usize {
    let u: f64 = sample_rng(seed, u64::from(sample), Purpose::Friction).random();
    let mut acc = 0.0;
    for (i, (_, p)) in states.iter().enumerate() {
        acc += p;
        if u < acc {
            return i;
        }
    }
    states.len() - 1
}

/// Draws the track-irregularity realisation index (uniform over `realisations`); `None`
/// for loads that do not see irregularities.
pub fn draw_realisation(seed: u64, sample: u32, loads: &LoadModel) -> Option<u32> {
    match loads {
        LoadModel::QuasiStatic => None,
        LoadModel::TimeDomain(t) => {
            let mut rng = sample_rng(seed, u64::from(sample), Purpose::Irregularity);
            Some(rng.random_range(0..t.realisations))
        }
    }
}

/// The load state of a sample: index into
/// [`crate::scenario::planner_settings::PlannerSettings::load_states`].
pub fn draw_load_state(s: &crate::scenario::Scenario, sample: u32) -> usize {
    let friction = draw_friction(s.run.seed, sample, &s.planner.friction);
    let realisation = draw_realisation(s.run.seed, sample, &s.planner.loads);
    s.planner.load_state_index(friction, realisation)
}

/// Draws the wear-coefficient factor: log-normal with median `median` (1 unless the
/// scenario is calibrated) and log standard deviation `log_sd`.
pub fn draw_wear_factor(seed: u64, sample: u32, median: f64, log_sd: f64) -> f64 {
    if log_sd == 0.0 {
        return median;
    }
    let mut rng = sample_rng(seed, u64::from(sample), Purpose::WearCoefficient);
    median * LogNormal::new(0.0, log_sd).map_or(1.0, |d| d.sample(&mut rng))
}

/// Runs one sample.
pub fn run_sample(ctx: &SampleContext, sample: u32) -> SampleRecord {
    let s = ctx.scenario;
    let friction_state = draw_friction(s.run.seed, sample, &s.planner.friction);
    let realisation = draw_realisation(s.run.seed, sample, &s.planner.loads);
    let load_state = s.planner.load_state_index(friction_state, realisation);
    let wear_factor = draw_wear_factor(
        s.run.seed,
        sample,
        s.planner.wear_median,
        s.planner.wear_log_sd,
    );
    let mu = s.planner.friction[friction_state].0;
    let mut inputs = SampledInputs {
        friction_state: format!("μ {mu:.2}"),
        friction: mu,
        wear_factor,
        irregularity_realisation: realisation,
        mean_daily_distance_m: 0.0,
    };
    let mut farthest = Farthest::new();
    let evaluated = evaluate(
        ctx,
        sample,
        load_state,
        wear_factor,
        &mut inputs,
        &mut farthest,
    );
    let outcome = match evaluated {
        Ok(out) => SampleOutcome::Done(out),
        Err(Failure { stage, reason }) => SampleOutcome::Failed(SampleFailure {
            stage: stage.into(),
            reason,
        }),
    };
    SampleRecord {
        sample,
        inputs,
        outcome,
        reads: farthest.reads(ctx.trajectories),
    }
}

/// The farthest position a sample read on each trajectory (reference distance, m, or axle
/// passages), for the counts its record carries ([`TrajectoryRead`]).
struct Farthest(BTreeMap<TrajectoryKey, f64>);

impl Farthest {
    fn new() -> Self {
        Farthest(BTreeMap::new())
    }

    fn note(&mut self, key: TrajectoryKey, position: f64) {
        let p = self.0.entry(key).or_insert(position);
        *p = p.max(position);
    }

    /// The covering step of each farthest read and the counts up to it. A poisoned lock
    /// (a panicked worker, reported by the sample itself) leaves its trajectory out.
    fn reads(&self, t: &Trajectories) -> Vec<TrajectoryRead> {
        self.0
            .iter()
            .filter_map(|(&key, &position)| {
                let (step, counts) = match key {
                    TrajectoryKey::Wheel { set, load_state } => t.wheels[set as usize]
                        [load_state as usize]
                        .lock()
                        .ok()?
                        .counts_to(position),
                    TrajectoryKey::Rail { curve, load_state } => t.rails[curve as usize]
                        [load_state as usize]
                        .lock()
                        .ok()?
                        .counts_to(position),
                };
                Some(TrajectoryRead {
                    trajectory: key,
                    step,
                    counts,
                })
            })
            .collect()
    }
}

/// The tracks of `section` an other traffic's run over traversal `t` uses each day: the
/// traversal's own, and the opposite direction's too when it runs both ways (shared by the
/// passage accounting and the rails' traffic mix).
pub(crate) fn other_traffic_tracks(
    section: &crate::network::TrackSection,
    t: &crate::network::Traversal,
    both_directions: bool,
) -> impl Iterator<Item = crate::network::TrackUse> {
    let back = both_directions.then(|| section.track_use(t.direction.opposite()));
    std::iter::once(section.track_use(t.direction)).chain(back)
}

/// Daily distance of every vehicle, and daily axle passages and tonnes per track.
pub(crate) struct DailyTraffic {
    pub vehicle_m: Vec<Vec<f64>>,
    /// [section * 3 + track][day]: (axle passages, tonnes).
    pub track: Vec<Vec<(f64, f64)>>,
}

pub(crate) fn daily_traffic(
    s: &Scenario,
    histories: &[crate::operation::VehicleHistory],
    days: usize,
) -> DailyTraffic {
    let fleet: &Fleet = &s.fleet;
    let sections = s.network.sections();
    let mut vehicle_m = vec![vec![0.0; days]; fleet.vehicles.len()];
    let mut track = vec![vec![(0.0, 0.0); days]; sections.len() * 3];
    for h in histories {
        let vt = &fleet.vehicle_types[fleet.vehicles[h.vehicle].vehicle_type];
        for r in &h.runs {
            let day = ((r.start_s / DAY_S).floor() as usize).min(days.saturating_sub(1));
            let section = &sections[r.section as usize];
            vehicle_m[h.vehicle][day] += section.length_m();
            let t = r.section as usize * 3 + section.track_use(r.direction).index();
            let cell = &mut track[t][day];
            cell.0 += f64::from(vt.axles);
            cell.1 += (vt.tare_kg + f64::from(r.payload_kg)) / 1000.0;
        }
    }
    // Other traffic at its expected daily rate on every track of its route.
    for (o, route) in fleet.other_traffic.iter().zip(&s.other_traffic_routes) {
        let vt = &fleet.vehicle_types[o.vehicle_type];
        for t in route {
            for u in other_traffic_tracks(&sections[t.section], t, o.both_directions) {
                for cell in &mut track[t.section * 3 + u.index()] {
                    cell.0 += o.runs_per_day * f64::from(vt.axles);
                    cell.1 += o.runs_per_day * vt.mean_mass_kg() / 1000.0;
                }
            }
        }
    }
    DailyTraffic { vehicle_m, track }
}

fn evaluate(
    ctx: &SampleContext,
    sample: u32,
    load_state: usize,
    kappa: f64,
    inputs: &mut SampledInputs,
    farthest: &mut Farthest,
) -> Result<SampleOutput, Failure> {
    let s = ctx.scenario;
    let settings = SampleSettings {
        seed: s.run.seed,
        sample,
        horizon_days: s.run.horizon_days,
    };
    let operation = s
        .sample_operation(settings)
        .map_err(|e| Failure::at("operation", e.to_string()))?;
    let days = s.run.horizon_days as usize;
    let traffic = daily_traffic(s, &operation.histories, days);
    let total: f64 = traffic.vehicle_m.iter().flatten().sum();
    inputs.mean_daily_distance_m = total / (traffic.vehicle_m.len().max(1) * days.max(1)) as f64;
    let mut out = SampleOutput::default();
    for v in 0..s.fleet.vehicles.len() {
        let daily = &traffic.vehicle_m[v];
        run_vehicle(ctx, v, load_state, kappa, daily, &mut out, farthest)
            .map_err(|r| Failure::at("wheel wear", r))?;
    }
    run_rails(ctx, load_state, kappa, &traffic.track, &mut out, farthest)
        .map_err(|r| Failure::at("rail wear", r))?;
    Ok(out)
}

/// A vehicle's wheels over the horizon.
struct VehicleRun<'t> {
    since_m: f64,
    odometer_m: f64,
    diameter_m: f64,
    limit_recorded: Vec<bool>,
    /// The start set it runs on (its start set, then its design set once turned).
    set: usize,
    /// Its measured wheels' places on the set's trajectory until its first turning.
    join: Option<&'t [JoinedWheel]>,
}

impl VehicleRun<'_> {
    /// Reference distance of wheel `w` on its trajectory after `since_m` at factor `kappa`.
    fn reference_m(&self, w: usize, kappa: f64) -> f64 {
        self.join.map_or(0.0, |j| j[w].from_m) + kappa * self.since_m
    }

    /// The farthest reference distance of its wheels.
    fn farthest_m(&self, kappa: f64) -> f64 {
        let from = self
            .join
            .map_or(0.0, |j| j.iter().map(|w| w.from_m).fold(0.0, f64::max));
        from + kappa * self.since_m
    }

    /// Wheel `w`'s measures with its reference at `reference`.
    fn measures(&self, w: usize, reference: WheelState) -> WheelState {
        self.join.map_or(reference, |j| j[w].measures(reference))
    }
}

fn run_vehicle(
    ctx: &SampleContext,
    v: usize,
    load_state: usize,
    kappa: f64,
    daily_m: &[f64],
    out: &mut SampleOutput,
    farthest: &mut Farthest,
) -> Result<(), String> {
    let s = ctx.scenario;
    let t = ctx.trajectories;
    let vehicle = &s.fleet.vehicles[v];
    let wheels = vehicle.wheels.len();
    let mut state = VehicleRun {
        since_m: 0.0,
        odometer_m: 0.0,
        diameter_m: vehicle.wheels.first().map_or(0.0, |w| w.diameter_m),
        limit_recorded: vec![false; wheels],
        set: t.vehicle_set[v],
        join: t.joins[v][load_state].as_deref(),
    };
    let key = |set: usize| TrajectoryKey::Wheel {
        set: set as u32,
        load_state: load_state as u32,
    };
    let mut snapshot = 0;
    for (day, d) in daily_m.iter().enumerate() {
        while snapshot < ctx.snapshot_days.len()
            && ctx.snapshot_days[snapshot].floor() as usize == day
        {
            record_wheels(ctx, v, snapshot, &state, kappa, load_state, out)?;
            snapshot += 1;
        }
        state.since_m += d;
        state.odometer_m += d;
        farthest.note(key(state.set), state.farthest_m(kappa));
        let measures = daily_measures(t, &state, load_state, kappa, wheels)?;
        if check_and_turn(ctx, v, day, &measures, &mut state, out) {
            // From the next day on: the design set, from its start.
            state.set = t.turned_set[v];
            state.join = None;
        }
    }
    while snapshot < ctx.snapshot_days.len() {
        record_wheels(ctx, v, snapshot, &state, kappa, load_state, out)?;
        snapshot += 1;
    }
    for (w, done) in state.limit_recorded.iter().enumerate() {
        if !done {
            out.time_to_limit.push(TimeToLimitRow {
                vehicle: v,
                class: ctx_class(ctx, v, w),
                days: None,
                distance_m: state.odometer_m,
                limit: None,
            });
        }
    }
    Ok(())
}

/// The measures of a vehicle's wheels at the end of a day.
fn daily_measures(
    t: &Trajectories,
    state: &VehicleRun,
    load_state: usize,
    kappa: f64,
    wheels: usize,
) -> Result<Vec<WheelState>, String> {
    let mut tr = t.wheels[state.set][load_state]
        .lock()
        .map_err(|_| "a worker panicked".to_string())?;
    tr.extend_to(state.farthest_m(kappa));
    (0..wheels)
        .map(|w| {
            tr.measures_at(w, state.reference_m(w, kappa))
                .map(|m| state.measures(w, m))
        })
        .collect()
}

fn ctx_class(ctx: &SampleContext, v: usize, w: usize) -> usize {
    ctx.trajectories.wheel_class[v][w]
}

/// The evening check: turns the vehicle when a wheel is due (true when it did).
fn check_and_turn(
    ctx: &SampleContext,
    v: usize,
    day: usize,
    measures: &[WheelState],
    state: &mut VehicleRun,
    out: &mut SampleOutput,
) -> bool {
    let policy = ctx.policy;
    let mut reasons: Vec<&'static str> = Vec::new();
    for (w, m) in measures.iter().enumerate() {
        let breaches = policy.breaches(&m.measures(), state.diameter_m);
        if breaches.is_empty() {
            continue;
        }
        for b in &breaches {
            if !reasons.contains(&b.measure) {
                reasons.push(b.measure);
            }
        }
        if !state.limit_recorded[w] {
            state.limit_recorded[w] = true;
            out.time_to_limit.push(TimeToLimitRow {
                vehicle: v,
                class: ctx_class(ctx, v, w),
                days: Some(day as f64 + 1.0),
                distance_m: state.odometer_m,
                limit: Some(
                    breaches
                        .iter()
                        .map(|b| b.measure)
                        .collect::<Vec<_>>()
                        .join(", "),
                ),
            });
        }
    }
    let interval_due = policy.interval_m.is_some_and(|i| state.since_m >= i);
    if reasons.is_empty() && !interval_due {
        return false;
    }
    // Wheels turned before reaching a limit themselves are censored at this visit.
    for (w, done) in state.limit_recorded.iter_mut().enumerate() {
        if !*done {
            *done = true;
            out.time_to_limit.push(TimeToLimitRow {
                vehicle: v,
                class: ctx_class(ctx, v, w),
                days: None,
                distance_m: state.odometer_m,
                limit: None,
            });
        }
    }
    let t = ctx.trajectories;
    let sd_new = t.initial_sd_m[v]
        .iter()
        .cloned()
        .fold(f64::INFINITY, f64::min);
    let sd_worn = measures
        .iter()
        .map(|m| m.sd_m)
        .fold(f64::INFINITY, f64::min);
    let scrap = ctx.scenario.fleet.vehicle_types[ctx.scenario.fleet.vehicles[v].vehicle_type]
        .scrap_diameter_m;
    let before = state.diameter_m;
    let (after, loss, scrapped) = match policy.turn(before, sd_new, sd_worn, scrap) {
        TurningOutcome::Reprofiled { diameter_m, loss_m } => (diameter_m, loss_m, false),
        TurningOutcome::Scrapped { .. } => (t.new_diameter_m[v], 0.0, true),
    };
    // Material turned off: a ring of the cut's radial depth over each profile's width.
    let volume: f64 = if scrapped {
        0.0
    } else {
        t.wheel_width_m[v]
            .iter()
            .map(|w| std::f64::consts::PI * before * 0.5 * loss * w)
            .sum()
    };
    out.turnings.push(TurningRow {
        vehicle: v,
        day: day as f64 + 1.0,
        distance_m: state.odometer_m,
        wheelsets: (measures.len() / 2) as u32,
        diameter_loss_m: loss,
        diameter_after_m: after,
        volume_removed_m3: volume,
        reason: if reasons.is_empty() {
            "interval".into()
        } else {
            reasons.join(", ")
        },
        scrapped,
    });
    state.diameter_m = after;
    state.since_m = 0.0;
    // A new wear cycle: each wheel may reach a limit again.
    state.limit_recorded.iter_mut().for_each(|d| *d = false);
    true
}

fn record_wheels(
    ctx: &SampleContext,
    v: usize,
    snapshot: usize,
    state: &VehicleRun,
    kappa: f64,
    load_state: usize,
    out: &mut SampleOutput,
) -> Result<(), String> {
    let mut tr = ctx.trajectories.wheels[state.set][load_state]
        .lock()
        .map_err(|_| "a worker panicked".to_string())?;
    let wheels = ctx.scenario.fleet.vehicles[v].wheels.len();
    tr.extend_to(state.farthest_m(kappa));
    for w in 0..wheels {
        let x_m = state.reference_m(w, kappa);
        let (depth, reference) = tr.at(w, x_m)?;
        let m = state.measures(w, reference);
        let depth = match state.join {
            Some(j) => j[w].depths(depth),
            None => depth,
        };
        let sd_error_m = tr.sd_error_at(w, x_m)?;
        let class = ctx_class(ctx, v, w);
        out.wheel_profiles.push(WheelObservation {
            vehicle: v,
            class,
            snapshot,
            depth_m: depth,
        });
        out.wheel_measures.push(WheelMeasureRow {
            vehicle: v,
            class,
            snapshot,
            distance_m: state.odometer_m,
            distance_since_turning_m: state.since_m,
            sh_m: m.sh_m,
            sd_m: m.sd_m,
            qr_m: m.qr_m,
            diameter_m: state.diameter_m - 2.0 * m.radius_loss_m,
            radius_loss_m: m.radius_loss_m,
            sd_error_m,
        });
    }
    Ok(())
}

fn run_rails(
    ctx: &SampleContext,
    load_state: usize,
    kappa: f64,
    track: &[Vec<(f64, f64)>],
    out: &mut SampleOutput,
    farthest: &mut Farthest,
) -> Result<(), String> {
    let t = ctx.trajectories;
    for rail in 0..ctx.rails_total {
        let RailCurveSide {
            curve: traj,
            travel_side: k,
        } = t.rail_of[rail];
        let daily = &track[t.rail_track[rail].index()];
        let mut tr = t.rails[traj][load_state]
            .lock()
            .map_err(|_| "a worker panicked".to_string())?;
        for (snapshot, &day) in ctx.snapshot_days.iter().enumerate() {
            let upto = (day.floor() as usize).min(daily.len());
            let (passages, tonnes) = daily[..upto]
                .iter()
                .fold((0.0, 0.0), |a, c| (a.0 + c.0, a.1 + c.1));
            let key = TrajectoryKey::Rail {
                curve: traj as u32,
                load_state: load_state as u32,
            };
            farthest.note(key, kappa * passages);
            tr.extend_to(kappa * passages);
            let (depth, m) = tr.at(k, kappa * passages)?;
            let (side_wear_error_m, worn_area_error_m2) = tr.errors_at(k, kappa * passages)?;
            out.rail_profiles.push(RailObservation {
                rail,
                snapshot,
                depth_m: depth,
            });
            out.rail_measures.push(RailMeasureRow {
                rail,
                snapshot,
                tonnes,
                axle_passages: passages,
                vertical_wear_m: m.vertical_m,
                side_wear_m: m.side_m,
                wear_45_m: m.w45_m,
                worn_area_m2: m.area_m2,
                side_wear_error_m,
                worn_area_error_m2,
            });
        }
    }
    Ok(())
}
