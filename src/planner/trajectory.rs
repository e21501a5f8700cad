//! Reference wear trajectories: the profile states of a vehicle type's wheels over distance
//! run, and of a rail pair over axle passages, for one friction state and the nominal wear
//! coefficient. They are the planner's cache: a trajectory is keyed by every input of its
//! wear loads (vehicle type, initial profiles, load cells, friction state, law, step
//! settings), computed once, extended on demand, and shared by every sample that needs it.
//!
//! * **Linear scaling in the wear coefficient**: each load is proportional to the law's
//!   coefficient, so a sample whose coefficient is κ times the nominal one runs through the
//!   same states with its distance (passages) multiplied by κ: its state after x metres is
//!   the reference state at κ·x. Exact for the wear ODE dP/dx = κ·L(P) and for steps sized
//!   by depth; the step caps (km, passages) act on reference distance.
//! * **Between steps** depths and measures are interpolated linearly in distance — the
//!   same linear scaling inside a step that the update itself makes (seed 000 eq. 7).
//! * **Wheels of one vehicle evolve together**: one state per wheel position, loads of each
//!   position from the steady curving of the whole vehicle with all its current wheels,
//!   averaged over the load cells with their distance shares. All wheels of a vehicle are
//!   turned together (see [`crate::planner::sample`]), so they share their distance since
//!   turning and one trajectory serves all the vehicles of a type.
//! * **Contact geometry kept while it is close**: a wheelset's contact table (half the cost
//!   of a step) is rebuilt only once one of its wheels has moved by the step's depth limit
//!   ([`GEOMETRY_REFRESH_FRACTION`]) since the table's profiles, instead of after every step.
//!   Inside a step every profile is held fixed over a removal of up to that limit (seed 000
//!   eq. 8), so a geometry older by less than the limit is within the error the step strategy
//!   already accepts; the wear is still placed on the current profile's nodes and the
//!   measures are those of the current profile. The wheel that sizes the step moves by the
//!   whole limit and is refreshed after every step.
//! * **Rails**: both rails of the representative curve evolve together under the fleet's
//!   initial wheels and the other traffic's wheel classes (seed 003 §7, the rails see the
//!   class mix of the traffic), one rail trajectory per distinct curve.
//! * **Tracing**: for an observer that asks for it ([`crate::progress::Tracing`]; the command
//!   line does with the environment variable `RAILWEAR_TRACE`), every step is logged
//!   to the observer (distance, evaluations, reused solves) — to see where a long forecast spends
//!   its time; with controlled steps also every try (its estimate, the Sd/Sh/qR gaps, the
//!   cells whose wear changed by a quarter), and with `RAILWEAR_TRACE_PATH` each cell's wear
//!   along the try's Euler path (six more evaluations per try: a diagnostic).
//! * **Controlled steps** (`StepStrategy::Controlled`): steps sized from their error
//!   estimate ([`crate::wear::step_control`]), midpoint steps or trapezoid-checked Euler
//!   steps ([`StepEstimate`]); every state they evaluate gets contact tables of its own
//!   profiles. A trapezoid step's end-state loads are kept as the next step's start loads
//!   (first same as last), so an accepted step evaluates one state, as an Euler step does.

use crate::contact::ProfileId;
use crate::planner::load_core::LoadCore;
use crate::planner::numerical_error::StateErrors;
use crate::planner::quasi_static::{CellLoads, CurveCase};
use crate::planner::rail_wheels::RailWheelState;
use crate::planner::record::{
    ConvergedByStage, ProfileGrid, SeizureWatch, SolveCounts, StepCounts,
};
use crate::profile::measures::{radius_loss, rail_wear, wheel_measures};
use crate::profile::{GeometryError, Profile, ProfilePoint};
use crate::progress::{Progress, SharedProgress, Tracing};
use crate::scenario::planner_settings::{StepDepth, WheelPositions};
use crate::simulate::PressureDiagnostics;
use crate::vehicle::curving::WarmStart;
use crate::vehicle::setup::Rails;
use crate::wear::step_control::{decide, measure_gap_m, StepDecision};
use crate::wear::update::{sizing_load, update_profile, Smoothing, UpdateScratch};
use crate::wear::{StepEstimate, StepStrategy, WearLoad};

/// Maintenance measures of a wheel state, m.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct WheelState {
    pub sh_m: f64,
    pub sd_m: f64,
    pub qr_m: f64,
    pub radius_loss_m: f64,
}

impl WheelState {
    /// The maintenance measures the reprofiling policy checks.
    pub fn measures(&self) -> crate::profile::measures::WheelMeasures {
        crate::profile::measures::WheelMeasures {
            flange_height: self.sh_m,
            flange_thickness: self.sd_m,
            qr: self.qr_m,
        }
    }
}

/// One step of a wheel trajectory.
#[derive(Debug, Clone, PartialEq)]
pub struct WheelStep {
    /// Reference distance run, m.
    pub distance_m: f64,
    pub profiles: Vec<Profile>,
    /// Per wheel: depths on its class grid, m.
    pub depths: Vec<Vec<f64>>,
    pub measures: Vec<WheelState>,
}

/// A cell's situation and its share of the running.
#[derive(Debug, Clone)]
pub struct WeightedCell {
    pub case: CurveCase,
    pub rails: Rails,
    pub share: f64,
}

/// Step and update settings shared by the trajectories.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepSettings {
    pub step: StepStrategy,
    pub smoothing: Smoothing,
    pub wheel_nodes: usize,
    pub rail_nodes: usize,
    pub wheel_positions: WheelPositions,
    pub step_depth: StepDepth,
}

/// The next step of a trajectory whose state has `profiles` under `loads`: the smallest step
/// `size` gives any of the loads that size it ([`sizing_loads`]), with those loads; `None`
/// when no finite positive step exists (the state no longer changes).
fn next_step(
    loads: &[WearLoad],
    profiles: &[Profile],
    settings: &StepSettings,
    size: fn(&StepStrategy, &WearLoad, f64) -> f64,
) -> Result<Option<(f64, Vec<WearLoad>)>, String> {
    let sizing = sizing_loads(loads, profiles, settings)?;
    let step = sizing
        .iter()
        .map(|l| size(&settings.step, l, f64::INFINITY))
        .fold(f64::INFINITY, f64::min);
    Ok((step.is_finite() && step > 0.0).then_some((step, sizing)))
}

/// The loads that size the steps (and count towards the geometry's drift), by
/// [`sizing_load`].
fn sizing_loads(
    loads: &[WearLoad],
    profiles: &[Profile],
    settings: &StepSettings,
) -> Result<Vec<WearLoad>, String> {
    loads
        .iter()
        .zip(profiles)
        .map(|(load, profile)| {
            sizing_load(settings.step_depth, &settings.smoothing, profile, load)
                .map(std::borrow::Cow::into_owned)
                .map_err(|e| format!("smoothing a wear load: {e}"))
        })
        .collect()
}

/// Radius from which a cell whose steady curving finds no equilibrium is taken as unworn, m
/// (the 400 m edge of the curve bands: a tram wheelset's flange is far from the rail there).
pub const UNWORN_IF_UNSOLVED_RADIUS_M: f64 = 400.0;

/// Fraction of the step's depth limit a wheel may move before its wheelset's contact table is
/// rebuilt. The drift is checked after every step, so a table in use is always older than
/// its wheel's current profile by less than this fraction of the limit: with 1, by less than
/// the removal over which the adaptive strategy holds every profile fixed inside one step.
pub const GEOMETRY_REFRESH_FRACTION: f64 = 1.0;

/// Largest number of steps of one trajectory (a guard against a step strategy far too fine).
pub const MAX_STEPS: usize = 5000;

/// How an extension of a trajectory ended ([`WheelTrajectory::extend_to`],
/// [`RailTrajectory::extend_to`]).
#[derive(Debug, Clone, PartialEq)]
pub enum TrajectoryEnd {
    /// The state asked for is there.
    Reached,
    /// No cell wears any more: the last state holds for any distance.
    Stationary,
    /// More than [`MAX_STEPS`] steps: a step control that never lets the state move on.
    StepCap,
    /// A step could not be taken (its update or its loads failed).
    Failed(TrajectoryError),
}

/// Why a trajectory step failed, as its stage said it.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{0}")]
pub struct TrajectoryError(pub String);

impl TrajectoryEnd {
    /// Why the trajectory cannot give states beyond its last one, if it cannot (`kind`
    /// names its steps, "wheel" or "rail"); `None` when reached or stationary.
    pub fn failure(&self, kind: &str) -> Option<String> {
        match self {
            TrajectoryEnd::Reached | TrajectoryEnd::Stationary => None,
            TrajectoryEnd::StepCap => Some(format!("more than {MAX_STEPS} {kind} steps")),
            TrajectoryEnd::Failed(e) => Some(e.to_string()),
        }
    }
}

/// A wear trajectory: the states of a vehicle type's wheels over distance run, or of a
/// curve's rail pair over axle passages, under one friction state — extended on demand, one
/// step at a time. What the two share (the states, the stop, the solves' memory, the step
/// settings and the observer) is here; what differs (whose loads, which profiles) is its
/// kind `K` ([`WheelKind`], [`RailKind`]).
#[derive(Debug)]
pub struct Trajectory<K: TrajectoryKind> {
    kind: K,
    settings: StepSettings,
    pub steps: Vec<K::Step>,
    /// Why it cannot go on, once it cannot (`None`: it can be extended).
    stop: Option<TrajectoryEnd>,
    /// The solve counts up to each step (`counts_so_far[i]`: after step `i` was found),
    /// and up to the stop, for the reads the samples record ([`TrajectoryRead`]).
    counts_so_far: Vec<SolveCounts>,
    counts_at_stop: Option<SolveCounts>,
    /// The estimated Euler error of the tracked measures at each state
    /// ([`crate::planner::numerical_error`]).
    errors: StateErrors,
    memory: SolveMemory,
    /// Who is told of the developer traces, and which it asked for (read once).
    observer: SharedProgress,
    tracing: Tracing,
}

/// What makes a trajectory a wheel or a rail one: its states, their position, and how the
/// next state is found.
pub trait TrajectoryKind: Sized {
    type Step: std::fmt::Debug;
    /// The position of a state: distance run (m) or axle passages.
    fn position(step: &Self::Step) -> f64;
    /// One more state of `t` (or its stop set to [`TrajectoryEnd::Stationary`]).
    fn advance(t: &mut Trajectory<Self>) -> Result<(), String>;
    /// What the solves and steps of `t` did so far.
    fn counts(t: &Trajectory<Self>) -> SolveCounts;
    /// The measures of a state whose numerical error is estimated, in a fixed order.
    fn tracked(step: &Self::Step) -> Vec<f64>;
}

impl<K: TrajectoryKind> Trajectory<K> {
    /// Adds states one step at a time until the last one reaches `target` (the kind's
    /// position) or the trajectory stops; the stop is kept, so a later extension returns it
    /// at once.
    pub fn extend_to(&mut self, target: f64) -> TrajectoryEnd {
        self.note_counts();
        while self.stop.is_none() && K::position(self.steps.last().expect("never empty")) < target {
            if self.steps.len() > MAX_STEPS {
                self.stop = Some(TrajectoryEnd::StepCap);
                break;
            }
            if let Err(e) = K::advance(self) {
                self.stop = Some(TrajectoryEnd::Failed(TrajectoryError(e)));
            }
            self.note_counts();
        }
        self.note_errors();
        self.stop.clone().unwrap_or(TrajectoryEnd::Reached)
    }

    /// The estimated Euler error of tracked measure `k` ([`TrajectoryKind::tracked`]) at
    /// `position`, or why the trajectory does not reach it (`kind` names its steps).
    fn error_at(&self, k: usize, position: f64, kind: &str) -> Result<f64, String> {
        locate(
            self.steps.iter().map(K::position),
            position,
            self.stop.as_ref(),
            kind,
        )?;
        Ok(self.errors.at(position, k))
    }

    /// Notes the tracked measures of every state found since the last call.
    fn note_errors(&mut self) {
        while self.errors.len() < self.steps.len() {
            let s = &self.steps[self.errors.len()];
            self.errors.note(K::position(s), &K::tracked(s));
        }
    }

    /// Keeps the counts of every step found since the last call, and of the stop.
    fn note_counts(&mut self) {
        while self.counts_so_far.len() < self.steps.len() {
            let c = K::counts(self);
            self.counts_so_far.push(c);
        }
        if self.stop.is_some() && self.counts_at_stop.is_none() {
            self.counts_at_stop = Some(K::counts(self));
        }
    }

    /// The step that covers a read at `position` — the first at or past it, or one past the
    /// last step when the trajectory stopped before it — and the counts up to it.
    pub fn counts_to(&mut self, position: f64) -> (u32, SolveCounts) {
        self.note_counts();
        let covering = self.steps.iter().position(|s| K::position(s) >= position);
        match (covering, self.counts_at_stop) {
            (Some(i), _) => (i as u32, self.counts_so_far[i]),
            (None, Some(stop)) => (self.steps.len() as u32, stop),
            (None, None) => {
                let last = self.steps.len() - 1;
                (last as u32, self.counts_so_far[last])
            }
        }
    }

    /// Why it cannot be extended, once it cannot.
    pub fn stop(&self) -> Option<&TrajectoryEnd> {
        self.stop.as_ref()
    }
}

/// The wheels of one vehicle type under one friction state.
pub type WheelTrajectory<'a> = Trajectory<WheelKind<'a>>;

/// The rails of one representative curve under one friction state.
pub type RailTrajectory<'a> = Trajectory<RailKind<'a>>;

/// A wheel trajectory's own part: the vehicle's core and load cells, the wheels' grids and
/// initial profiles, the contact geometry in use.
#[derive(Debug)]
pub struct WheelKind<'a> {
    core: LoadCore<'a>,
    cells: Vec<WeightedCell>,
    grids: Vec<ProfileGrid>,
    initial: Vec<Profile>,
    /// Per wheel: the profile its wheelset's contact table was built on, and the largest depth
    /// removed from the wheel since (sum of its steps' peak depths, m).
    geometry: Vec<Profile>,
    drift_m: Vec<f64>,
    /// `RAILWEAR_TRACE`: per cell of the last evaluation, its radius, its share-weighted
    /// wheel wear (sum of depths per metre) and its equilibrium positions.
    traced_cells: Vec<TracedCell>,
}

impl TrajectoryKind for WheelKind<'_> {
    type Step = WheelStep;
    fn position(step: &WheelStep) -> f64 {
        step.distance_m
    }
    /// Each wheel's Sd.
    fn tracked(step: &WheelStep) -> Vec<f64> {
        step.measures.iter().map(|m| m.sd_m).collect()
    }
    fn advance(t: &mut Trajectory<Self>) -> Result<(), String> {
        t.advance()
    }
    fn counts(t: &Trajectory<Self>) -> SolveCounts {
        t.counts()
    }
}

/// What `RAILWEAR_TRACE` keeps of a cell's evaluation.
#[derive(Debug, Clone)]
struct TracedCell {
    radius_m: f64,
    wear: f64,
    positions: Option<nalgebra::DVector<f64>>,
}

/// `RAILWEAR_TRACE`: the cells whose wheel wear changed by more than a quarter between the
/// start and the midpoint state of a controlled try, with the largest change of their
/// equilibrium's positions (m or rad): a jump of millimetres is another branch.
fn trace_cell_changes(out: &dyn Progress, start: &[TracedCell], mid: &[TracedCell]) {
    for (c, (a, b)) in start.iter().zip(mid).enumerate() {
        let change = (b.wear - a.wear).abs() / a.wear.abs().max(b.wear.abs()).max(1e-300);
        if change > 0.25 {
            let moved = match (&a.positions, &b.positions) {
                (Some(p), Some(q)) if p.len() == q.len() => (p - q).amax(),
                _ => f64::NAN,
            };
            out.trace(&format!(
                "    cell {c} (R {:.0} m): wheel wear {:.3e} -> {:.3e}, equilibrium moved by \
                 {moved:.2e}",
                a.radius_m, a.wear, b.wear
            ));
        }
    }
}

/// A controlled trajectory's proposal for its next step and the tally of its steps.
#[derive(Debug, Default, Clone, Copy)]
struct Stepping {
    proposed: Option<f64>,
    counts: StepCounts,
}

impl Stepping {
    /// The step to try first: the proposal, at most the strategy's cap.
    fn first_try(&self, cap: f64) -> f64 {
        self.proposed.map_or(cap, |p| p.min(cap))
    }

    fn taken(&mut self, error_m: f64, over_tolerance: bool) {
        self.counts.accepted += 1;
        self.counts.over_tolerance += u64::from(over_tolerance);
        self.counts.largest_error_m = self.counts.largest_error_m.max(error_m);
    }

    /// Judges a tried controlled step of size `step` with estimate `error_m`: the shorter
    /// step to retry at, or `None` when it is taken (counted, the next step proposed).
    fn judge(
        &mut self,
        step: f64,
        error_m: f64,
        tolerance_m: f64,
        rejections: &mut usize,
    ) -> Option<f64> {
        match decide(step, error_m, tolerance_m, *rejections) {
            StepDecision::Retry { step } => {
                *rejections += 1;
                self.counts.rejected += 1;
                Some(step)
            }
            StepDecision::Accept {
                next_step,
                over_tolerance,
            } => {
                self.taken(error_m, over_tolerance);
                self.proposed = Some(next_step);
                None
            }
        }
    }
}

/// The error estimate of a controlled step over the profiles of a state (m): the largest
/// measure gap between its Euler and its midpoint profiles ([`measure_gap_m`]).
fn state_error_m(start: &[Profile], euler: &[Profile], next: &[Profile]) -> Result<f64, String> {
    let mut worst: f64 = 0.0;
    for ((s, e), n) in start.iter().zip(euler).zip(next) {
        let gap = measure_gap_m(s, e, n).map_err(|e| format!("step error estimate: {e}"))?;
        worst = worst.max(gap);
    }
    Ok(worst)
}

/// What a cell remembers: its loads of the previous state (its warm start and, for a
/// failed solve, its stand-in) with the contact geometry they converged on (the start of a
/// continuation), and on its first state the loads of a neighbouring state (a rail's next
/// wheel state starts from the previous, less worn one's equilibrium: the continuation
/// along the wheels' wear; if that solve fails from every start, the state takes the
/// neighbour's loads, counted in `reused` like every other stand-in).
struct CellMemory<'m> {
    last_good: &'m mut Option<CellLoads>,
    converged_on: &'m mut Option<ConvergedOn>,
    neighbour: Option<&'m CellLoads>,
}

/// The contact geometry (wheels in fleet order, rails left/right of travel) on which a
/// cell's last equilibrium converged.
#[derive(Debug, Clone, PartialEq)]
struct ConvergedOn {
    wheels: Vec<Profile>,
    rails: [Profile; 2],
}

impl ConvergedOn {
    /// Whether this is the geometry of `wheels` on `rails`.
    fn is(&self, wheels: &[Profile], rails: &Rails) -> bool {
        self.wheels.as_slice() == wheels && self.rails == rails.profiles
    }

    /// Remembers `wheels` and `rails` (cloning only what changed).
    fn remember(slot: &mut Option<ConvergedOn>, wheels: &[Profile], rails: &Rails) {
        match slot {
            Some(c) if c.is(wheels, rails) => {}
            _ => {
                *slot = Some(ConvergedOn {
                    wheels: wheels.to_vec(),
                    rails: rails.profiles.clone(),
                })
            }
        }
    }
}

/// What a trajectory's cell solves did besides converging directly.
#[derive(Debug, Clone, Copy, Default)]
struct CellTally {
    /// Failed from every start, the previous (or neighbouring) state's loads taken.
    reused: u64,
    /// Wide-curve cells without an equilibrium, taken as unworn.
    dropped: u64,
    /// Converged only after the profile continuation ([`continued_loads`]).
    continued: u64,
    /// Profile continuations tried (each leaves contact tables of intermediate profiles in
    /// the core's cache, which the wheel trajectory then drops).
    continuations_tried: u64,
}

/// What a trajectory, wheel or rail, keeps of its cells' solves from state to state: each
/// cell's last good loads and the geometry it converged on, the tally of what the solves
/// did, the pressure diagnostics of the last evaluation and of each step's start loads, the
/// update's buffers and the step control's state.
#[derive(Debug, Default)]
struct SolveMemory {
    evaluations: u64,
    tally: CellTally,
    last_good: Vec<Option<CellLoads>>,
    converged_on: Vec<Option<ConvergedOn>>,
    last_pressure: PressureDiagnostics,
    pressure_log: Vec<PressureDiagnostics>,
    scratch: UpdateScratch,
    stepping: Stepping,
    /// An accepted trapezoid step's end-state loads with their pressure diagnostics: the
    /// next step's start loads.
    end_loads: Option<(Vec<WearLoad>, PressureDiagnostics)>,
}

impl SolveMemory {
    /// The start loads handed on by an accepted trapezoid step, with their pressure
    /// diagnostics made the last evaluation's.
    fn take_end_loads(&mut self) -> Option<Vec<WearLoad>> {
        let (loads, pressure) = self.end_loads.take()?;
        self.last_pressure = pressure;
        Some(loads)
    }

    /// Keeps `loads`, just evaluated on an accepted step's end state, for the next step.
    fn keep_end_loads(&mut self, loads: Vec<WearLoad>) {
        self.end_loads = Some((loads, self.last_pressure));
    }

    /// A memory with a slot for each of `cells` cells (more are added as they appear).
    fn with_cells(cells: usize) -> Self {
        SolveMemory {
            last_good: vec![None; cells],
            converged_on: vec![None; cells],
            ..Default::default()
        }
    }

    /// The trajectory's solve counts, with its cores' worst residual and stages.
    fn counts(&self, worst_residual: f64, converged: ConvergedByStage) -> SolveCounts {
        SolveCounts {
            evaluations: self.evaluations,
            reused: self.tally.reused,
            dropped: self.tally.dropped,
            continued: self.tally.continued,
            worst_residual,
            converged,
            steps: self.stepping.counts,
            seizure: SeizureWatch::of_steps(&self.pressure_log),
        }
    }
}

/// Sub-step counts of the profile continuation, tried in turn: the equilibrium followed
/// from the last converged geometry to the current one through 1, then 3 intermediate
/// states (blends of the two, [`Profile::blended`]). Two tries bound the cost of a failure
/// to four intermediate solves, each with contact tables of its own.
pub const CONTINUATION_SUBSTEPS: [usize; 2] = [2, 4];

#[derive(Clone, Copy)]
struct WheelProfiles<'p> {
    current: &'p [Profile],
    geometry: &'p [Profile],
}

/// Loads of one cell: a Newton solve warm-started from the cell's previous equilibrium, then
/// from the other flanges and from the centred vehicle; if all stall, the equilibrium is
/// followed from the geometry the previous one converged on to the current one in sub-steps
/// ([`continued_loads`], issue 15: the branch the cell was on, so that a mirrored case takes
/// the mirrored branch); if that fails too, the solve fails and the cell takes its loads of
/// the previous state (profiles one step apart), counted in `reused`. On the first state: a
/// solve from the centred vehicle, then from a gentler curve, then with the settling run.
/// (Settling after every failed warm start converges on most of them but took the default
/// forecast from 74 s to 3 min 37 s, so it is kept for the first state.)
fn cell_loads(
    core: &mut LoadCore,
    wheels: WheelProfiles,
    rails: &Rails,
    case: &CurveCase,
    memory: CellMemory,
    tally: &mut CellTally,
) -> Result<CellLoads, String> {
    let describe = |e: crate::wear::EvolutionError| format!("{e} (curve R {:.0} m)", case.radius_m);
    let CellMemory {
        last_good,
        converged_on,
        neighbour,
    } = memory;
    let start = last_good
        .as_ref()
        .or(neighbour)
        .and_then(|l| l.warm.clone());
    let WheelProfiles { current, geometry } = wheels;
    let converged = |l: CellLoads,
                     last_good: &mut Option<CellLoads>,
                     converged_on: &mut Option<ConvergedOn>| {
        ConvergedOn::remember(converged_on, geometry, rails);
        *last_good = Some(l.clone());
        l
    };
    match core.loads_on_geometry(current, geometry, rails, case, false, start.as_ref()) {
        Ok(l) => Ok(converged(l, last_good, converged_on)),
        // A time-domain run that fails (wheel unloading, flange climb) fails again on the same
        // inputs, and its previous loads are not a stand-in for a physical failure.
        Err(e) if !core.can_settle() => Err(describe(e)),
        Err(e) => match last_good.as_ref().or(neighbour) {
            Some(previous) => {
                if let Some(l) = start.as_ref().and_then(|warm| {
                    let from = converged_on.as_ref()?;
                    if from.is(geometry, rails) {
                        return None;
                    }
                    tally.continuations_tried += 1;
                    continued_loads(core, (current, geometry), rails, case, from, warm)
                }) {
                    tally.continued += 1;
                    return Ok(converged(l, last_good, converged_on));
                }
                // The update keeps the node count, so the previous loads fit the current
                // nodes; the state moved by at most one step's depth.
                let fits = previous
                    .wheels
                    .iter()
                    .zip(current)
                    .all(|(l, w)| l.depth.len() == w.len())
                    && previous
                        .rails
                        .iter()
                        .zip(&rails.profiles)
                        .all(|(l, r)| l.depth.len() == r.len());
                if fits {
                    tally.reused += 1;
                    let previous = previous.clone();
                    *last_good = Some(previous.clone());
                    Ok(previous)
                } else {
                    Err(describe(e))
                }
            }
            None => match core.loads_on_geometry(current, geometry, rails, case, true, None) {
                Ok(l) => Ok(converged(l, last_good, converged_on)),
                // Wide curves: independent wheels have almost no lateral guidance there and
                // Newton may find no equilibrium; their quasi-static wear is negligible
                // (creepages ∝ 1/R), so the cell is taken as unworn and counted.
                Err(_) if case.radius_m.abs() >= UNWORN_IF_UNSOLVED_RADIUS_M => {
                    tally.dropped += 1;
                    let l = CellLoads::zero(current, rails);
                    *last_good = Some(l.clone());
                    Ok(l)
                }
                Err(e) => Err(describe(e)),
            },
        },
    }
}

/// The profile continuation of a failed cell solve: the equilibrium `warm`, converged on the
/// geometry `from`, followed through blends of `from` and the current geometry
/// ([`CONTINUATION_SUBSTEPS`]; each intermediate solve from the last alone, so it stays on
/// the branch), and then the current state's loads solved from the last blend. `None` when
/// no sub-step count gets through.
fn continued_loads(
    core: &mut LoadCore,
    (current, geometry): (&[Profile], &[Profile]),
    rails: &Rails,
    case: &CurveCase,
    from: &ConvergedOn,
    warm: &WarmStart,
) -> Option<CellLoads> {
    'substeps: for n in CONTINUATION_SUBSTEPS {
        let mut state = warm.clone();
        for k in 1..n {
            let s = k as f64 / n as f64;
            let wheels: Vec<Profile> = from
                .wheels
                .iter()
                .zip(geometry)
                .map(|(a, b)| a.blended(b, s))
                .collect::<Result<_, _>>()
                .ok()?;
            let blended_rails = Rails {
                profiles: [
                    from.rails[0].blended(&rails.profiles[0], s).ok()?,
                    from.rails[1].blended(&rails.profiles[1], s).ok()?,
                ],
                ..rails.clone()
            };
            match core.follow_on_geometry(&wheels, &blended_rails, case, &state)? {
                Ok(next) => state = next,
                Err(_) => continue 'substeps,
            }
        }
        if let Ok(l) = core.loads_on_geometry(current, geometry, rails, case, false, Some(&state)) {
            return Some(l);
        }
    }
    None
}

/// Follows the equilibrium from `start` (a less worn state's loads) along the intermediate
/// wheel states of `state.approach`, each solve from the last that converged alone
/// ([`LoadCore::follow_on_geometry`]: no wear computed, not counted among the cell solves);
/// returns `start` with the last equilibrium reached as its warm start. Only that
/// equilibrium is used, as the first warm start of `state`'s own solve; the loads stay the
/// less worn state's (the stand-in if that solve fails).
fn approach(
    core: &mut LoadCore,
    state: &RailWheelState,
    rails: &Rails,
    case: &CurveCase,
    start: Option<CellLoads>,
) -> Option<CellLoads> {
    let mut last = start?;
    for profiles in &state.approach {
        let Some(warm) = last.warm.as_ref() else {
            break;
        };
        if let Some(Ok(next)) = core.follow_on_geometry(profiles, rails, case, warm) {
            last.warm = Some(next);
        }
    }
    Some(last)
}

/// The mean of a vehicle's wheel loads, for every wheel (`wheel_positions = "vehicle_mean"`;
/// the wheels share one profile, so their loads lie on the same nodes).
/// ½(a + b) load by load: the trapezoidal rule's loads over a step from start loads `a`
/// and end loads `b` ([`WearLoad::trapezoid_with`]).
fn trapezoid_loads(a: &[WearLoad], b: &[WearLoad]) -> Vec<WearLoad> {
    a.iter().zip(b).map(|(a, b)| a.trapezoid_with(b)).collect()
}

fn vehicle_mean(loads: &[WearLoad]) -> Result<Vec<WearLoad>, String> {
    let weighted: Vec<(&WearLoad, f64)> = loads.iter().map(|l| (l, 1.0)).collect();
    let mean = WearLoad::weighted_average(&weighted)
        .ok_or_else(|| "no wheel loads to average".to_string())?;
    Ok(vec![mean; loads.len()])
}

fn wheel_state(profile: &Profile, initial: &Profile) -> Result<WheelState, String> {
    let m = wheel_measures(profile).map_err(|e| e.to_string())?;
    Ok(WheelState {
        sh_m: m.flange_height,
        sd_m: m.flange_thickness,
        qr_m: m.qr,
        radius_loss_m: radius_loss(profile, initial).map_err(|e| e.to_string())?,
    })
}

impl<'a> WheelTrajectory<'a> {
    pub fn new(
        core: LoadCore<'a>,
        cells: Vec<WeightedCell>,
        grids: Vec<ProfileGrid>,
        initial: Vec<Profile>,
        settings: StepSettings,
        observer: SharedProgress,
    ) -> Result<Self, String> {
        // Every state on the update's node count, so the loads of one state fit the next.
        let initial = initial
            .iter()
            .map(|p| p.resampled(settings.wheel_nodes))
            .collect::<Result<Vec<_>, _>>()
            .map_err(|e| format!("initial wheel profile: {e}"))?;
        if settings.wheel_positions == WheelPositions::VehicleMean
            && initial.iter().any(|p| p != &initial[0])
        {
            return Err(
                "wheel_positions = \"vehicle_mean\" needs every wheel of a vehicle on one \
                 initial profile"
                    .to_string(),
            );
        }
        let measures = initial
            .iter()
            .map(|p| wheel_state(p, p))
            .collect::<Result<Vec<_>, _>>()?;
        let depths = grids.iter().map(|g| vec![0.0; g.len()]).collect();
        let cells_count = cells.len();
        let geometry = initial.clone();
        let drift_m = vec![0.0; initial.len()];
        let first = WheelStep {
            distance_m: 0.0,
            profiles: initial.clone(),
            depths,
            measures,
        };
        Ok(Trajectory {
            kind: WheelKind {
                core,
                cells,
                grids,
                initial,
                geometry,
                drift_m,
                traced_cells: Vec::new(),
            },
            settings,
            steps: vec![first],
            stop: None,
            counts_so_far: Vec::new(),
            counts_at_stop: None,
            errors: StateErrors::default(),
            memory: SolveMemory::with_cells(cells_count),
            tracing: observer.tracing(),
            observer,
        })
    }

    /// Wheel `w`'s depth grid (its class's, on the design profile).
    pub fn grid(&self, w: usize) -> &ProfileGrid {
        &self.kind.grids[w]
    }

    /// The trajectory with its first state's depths measured on its grids: a trajectory
    /// that starts from a measured wheel, not from the grid's own design profile (whose
    /// depths are zero by construction).
    pub fn with_start_depths_on_grids(mut self) -> Self {
        let first = &mut self.steps[0];
        for (w, p) in first.profiles.iter().enumerate() {
            first.depths[w] = self.kind.grids[w].depths_of(p);
        }
        self
    }

    /// Share-weighted wheel loads of the vehicle on `wheels`.
    fn loads_at(&mut self, wheels: &[Profile]) -> Result<Vec<WearLoad>, String> {
        let mut total: Option<Vec<WearLoad>> = None;
        let continuations_before = self.memory.tally.continuations_tried;
        self.memory.last_pressure = PressureDiagnostics::default();
        for (c, cell) in self.kind.cells.iter().enumerate() {
            self.memory.evaluations += 1;
            let loads = cell_loads(
                &mut self.kind.core,
                WheelProfiles {
                    current: wheels,
                    geometry: &self.kind.geometry,
                },
                &cell.rails,
                &cell.case,
                CellMemory {
                    last_good: &mut self.memory.last_good[c],
                    converged_on: &mut self.memory.converged_on[c],
                    neighbour: None,
                },
                &mut self.memory.tally,
            )?;
            if self.tracing.steps {
                self.kind.traced_cells.truncate(c);
                self.kind.traced_cells.push(TracedCell {
                    radius_m: cell.case.radius_m,
                    wear: cell.share * loads.wheels.iter().flat_map(|l| &l.depth).sum::<f64>(),
                    positions: loads.warm.as_ref().map(|w| w.positions.clone()),
                });
            }
            self.memory
                .last_pressure
                .add_scaled(&loads.pressure, cell.share);
            let loads = loads.wheels;
            match &mut total {
                None => {
                    let mut t = loads;
                    t.iter_mut().for_each(|l| scale(l, cell.share));
                    total = Some(t);
                }
                Some(t) => t
                    .iter_mut()
                    .zip(&loads)
                    .for_each(|(a, b)| a.add_scaled(b, cell.share)),
            }
        }
        if self.memory.tally.continuations_tried != continuations_before {
            // Drop the intermediate profiles' tables of the continuations.
            let ids: Vec<ProfileId> = self.kind.geometry.iter().map(ProfileId::of).collect();
            self.kind.core.retain_tables(&ids);
        }
        let total = total.ok_or_else(|| "no load cells".to_string())?;
        Ok(match self.settings.wheel_positions {
            WheelPositions::Each => total,
            WheelPositions::VehicleMean => vehicle_mean(&total)?,
        })
    }

    /// One more state: the loads of the last one, a step sized on them (Euler or controlled),
    /// the updated profiles and their measures; stationary when nothing wears.
    fn advance(&mut self) -> Result<(), String> {
        if self.kind.cells.is_empty() {
            self.stop = Some(TrajectoryEnd::Stationary);
            return Ok(());
        }
        let start = self.steps.last().expect("never empty").profiles.clone();
        if self.settings.step.wheel_error_m().is_some() {
            self.use_geometry(&start);
        }
        let loads = match self.memory.take_end_loads() {
            Some(loads) => loads,
            None => self.loads_at(&start)?,
        };
        self.memory.pressure_log.push(self.memory.last_pressure);
        if loads.iter().all(|l| l.max_depth() <= 0.0) {
            // No wear anywhere: the state stays as it is for any distance.
            self.stop = Some(TrajectoryEnd::Stationary);
            return Ok(());
        }
        let Some((cap_m, sizing)) =
            next_step(&loads, &start, &self.settings, StepStrategy::wheel_step_m)?
        else {
            self.stop = Some(TrajectoryEnd::Stationary);
            return Ok(());
        };
        let (step_m, profiles, sizing) = match self.settings.step.wheel_error_m() {
            None => {
                let (step_m, profiles) = self.update_wheels(&start, &loads, cap_m)?;
                self.memory.stepping.taken(0.0, false);
                (step_m, profiles, sizing)
            }
            Some(tolerance_m) => match self.settings.step.estimate() {
                StepEstimate::Midpoint => {
                    self.controlled_step(&start, &loads, cap_m, tolerance_m)?
                }
                StepEstimate::Trapezoid => {
                    let (step_m, profiles) =
                        self.trapezoid_step(&start, &loads, cap_m, tolerance_m)?;
                    (step_m, profiles, sizing)
                }
            },
        };
        let last = self.steps.last().expect("never empty");
        let mut next = WheelStep {
            distance_m: last.distance_m + step_m,
            profiles: Vec::with_capacity(loads.len()),
            depths: Vec::with_capacity(loads.len()),
            measures: Vec::with_capacity(loads.len()),
        };
        for (w, profile) in profiles.into_iter().enumerate() {
            next.depths.push(self.kind.grids[w].depths_of(&profile));
            next.measures
                .push(wheel_state(&profile, &self.kind.initial[w])?);
            next.profiles.push(profile);
        }
        if self.tracing.steps {
            for (w, load) in loads.iter().enumerate() {
                trace_wheel_load(&*self.observer, w, load, &last.profiles[w], step_m);
            }
            self.observer.trace(&format!(
                "wheel step {} to {:.0} km ({} cells, {} evaluations, {} reused); \
                 worst wheel Sd {:.2} mm, Sh {:.2} mm, qR {:.2} mm",
                self.steps.len(),
                next.distance_m / 1e3,
                self.kind.cells.len(),
                self.memory.evaluations,
                self.memory.tally.reused,
                next.measures
                    .iter()
                    .map(|m| m.sd_m)
                    .fold(f64::INFINITY, f64::min)
                    * 1e3,
                next.measures.iter().map(|m| m.sh_m).fold(0.0, f64::max) * 1e3,
                next.measures
                    .iter()
                    .map(|m| m.qr_m)
                    .fold(f64::INFINITY, f64::min)
                    * 1e3,
            ));
        }
        self.refresh_geometry(&sizing, step_m, &next.profiles);
        self.steps.push(next);
        Ok(())
    }

    /// The wheels updated from `start` by `loads` over `step_m` (halved on folds).
    fn update_wheels(
        &mut self,
        start: &[Profile],
        loads: &[WearLoad],
        step_m: f64,
    ) -> Result<(f64, Vec<Profile>), String> {
        let at_m = self.steps.last().expect("never empty").distance_m;
        update_halving_on_folds(
            start,
            loads,
            step_m,
            &self.settings.smoothing,
            self.settings.wheel_nodes,
            &mut self.memory.scratch,
        )
        .map_err(|(w, e)| format!("wheel {} update at {:.0} km: {e}", w + 1, at_m / 1e3))
    }

    /// A controlled step from `start` with its loads (`StepStrategy::Controlled`, see
    /// [`crate::wear::step_control`]): the step taken, the new profiles and the sizing loads
    /// of the midpoint loads applied. Every state it evaluates, start and midpoint, gets
    /// contact tables of its own profiles ([`Self::use_geometry`]): a table kept over a
    /// drift, as Euler steps keep it, makes the start and midpoint loads agree by
    /// construction and hides the state's effect on the contact from the estimate (measured
    /// on the reproduction ring: the same Sd at every tolerance, 0.09 mm from the converged
    /// Euler value).
    fn controlled_step(
        &mut self,
        start: &[Profile],
        loads: &[WearLoad],
        cap_m: f64,
        tolerance_m: f64,
    ) -> Result<(f64, Vec<Profile>, Vec<WearLoad>), String> {
        let mut step_m = self.memory.stepping.first_try(cap_m);
        let mut rejections = 0;
        loop {
            let (half_m, mid) = self.update_wheels(start, loads, 0.5 * step_m)?;
            step_m = 2.0 * half_m;
            self.use_geometry(&mid);
            let start_cells = std::mem::take(&mut self.kind.traced_cells);
            let mid_loads = self.loads_at(&mid)?;
            let (taken_m, next) = self.update_wheels(start, &mid_loads, step_m)?;
            let (_, euler) = self.update_wheels(start, loads, taken_m)?;
            let error_m = state_error_m(start, &euler, &next)?;
            if self.tracing.steps {
                trace_controlled_try(
                    &*self.observer,
                    taken_m / 1e3,
                    error_m,
                    start,
                    &euler,
                    &next,
                );
                trace_cell_changes(&*self.observer, &start_cells, &self.kind.traced_cells);
                if self.tracing.path {
                    self.trace_wear_path(start, loads, taken_m, &start_cells)?;
                }
            }
            self.kind.traced_cells = start_cells;
            match self
                .memory
                .stepping
                .judge(taken_m, error_m, tolerance_m, &mut rejections)
            {
                Some(shorter) => step_m = shorter,
                None => {
                    let sizing = sizing_loads(&mid_loads, start, &self.settings)?;
                    return Ok((taken_m, next, sizing));
                }
            }
        }
    }

    /// A trapezoid-checked Euler step from `start` with its loads (`estimate = "trapezoid"`,
    /// [`StepEstimate::Trapezoid`]): the step taken and the new profiles. The end state is
    /// evaluated on tables of its own profiles; on acceptance its loads are kept as the next
    /// step's start loads.
    fn trapezoid_step(
        &mut self,
        start: &[Profile],
        loads: &[WearLoad],
        cap_m: f64,
        tolerance_m: f64,
    ) -> Result<(f64, Vec<Profile>), String> {
        let mut step_m = self.memory.stepping.first_try(cap_m);
        let mut rejections = 0;
        loop {
            let (taken_m, euler) = self.update_wheels(start, loads, step_m)?;
            self.use_geometry(&euler);
            let end_loads = self.loads_at(&euler)?;
            let mean = trapezoid_loads(loads, &end_loads);
            let (_, trapezoid) = self.update_wheels(start, &mean, taken_m)?;
            let error_m = state_error_m(start, &euler, &trapezoid)?;
            if self.tracing.steps {
                trace_controlled_try(
                    &*self.observer,
                    taken_m / 1e3,
                    error_m,
                    start,
                    &euler,
                    &trapezoid,
                );
            }
            match self
                .memory
                .stepping
                .judge(taken_m, error_m, tolerance_m, &mut rejections)
            {
                Some(shorter) => step_m = shorter,
                None => {
                    self.memory.keep_end_loads(end_loads);
                    return Ok((taken_m, euler));
                }
            }
        }
    }

    /// `RAILWEAR_TRACE_PATH` (with `RAILWEAR_TRACE`): each cell's wheel wear along the
    /// Euler path from `start` at 0, 1/64, 1/16, 1/8, 1/4 and 1/2 of the step, beside the
    /// start's — a smooth load changes in proportion at small fractions, a jump shows as a
    /// step between two of them (0 checks that the update itself changes nothing). Diagnostic
    /// only: it costs six more evaluations per try, and leaves the tables and warm starts of
    /// its last state (the try's own midpoint is evaluated again after it).
    fn trace_wear_path(
        &mut self,
        start: &[Profile],
        loads: &[WearLoad],
        step_m: f64,
        start_cells: &[TracedCell],
    ) -> Result<(), String> {
        let mut rows: Vec<Vec<f64>> = start_cells.iter().map(|c| vec![c.wear]).collect();
        for fraction in [0.0, 1.0 / 64.0, 1.0 / 16.0, 1.0 / 8.0, 0.25, 0.5] {
            let (_, state) = self.update_wheels(start, loads, fraction * step_m)?;
            self.use_geometry(&state);
            self.loads_at(&state)?;
            for (row, cell) in rows.iter_mut().zip(&self.kind.traced_cells) {
                row.push(cell.wear);
            }
        }
        for (c, row) in rows.iter().enumerate() {
            let text: Vec<String> = row.iter().map(|w| format!("{w:.3e}")).collect();
            self.observer
                .trace(&format!("    path cell {c}: {}", text.join(" ")));
        }
        Ok(())
    }

    /// Contact tables built on `profiles` for every wheelset (those of other profiles are
    /// dropped), the drift reset.
    fn use_geometry(&mut self, profiles: &[Profile]) {
        if self.kind.geometry.as_slice() == profiles {
            return;
        }
        self.kind.geometry = profiles.to_vec();
        self.kind.drift_m.iter_mut().for_each(|d| *d = 0.0);
        let ids: Vec<ProfileId> = self.kind.geometry.iter().map(ProfileId::of).collect();
        self.kind.core.retain_tables(&ids);
    }

    /// Adds the step's peak depths to each wheel's drift and moves the geometry of every
    /// wheelset with a wheel past [`GEOMETRY_REFRESH_FRACTION`] of the depth limit to its
    /// current profiles; tables of profiles no longer used are dropped.
    fn refresh_geometry(&mut self, loads: &[WearLoad], step_m: f64, current: &[Profile]) {
        // Without a depth limit to stay within every step gets its own geometry.
        let limit_m = self
            .settings
            .step
            .wheel_depth_limit_m()
            .map_or(0.0, |d| GEOMETRY_REFRESH_FRACTION * d);
        for (drift, load) in self.kind.drift_m.iter_mut().zip(loads) {
            *drift += load.max_depth() * step_m;
        }
        // Fleet order: wheels 2a and 2a + 1 are the two wheels of axle a.
        let mut refreshed = false;
        for axle in 0..current.len() / 2 {
            let wheels = 2 * axle..2 * axle + 2;
            // The wheel that sized the step has moved by the limit up to rounding
            // (limit / depth × depth): it is refreshed.
            let due = |d: f64| d >= limit_m * (1.0 - 1e-9);
            if self.kind.drift_m[wheels.clone()].iter().any(|&d| due(d)) {
                for w in wheels {
                    self.kind.geometry[w] = current[w].clone();
                    self.kind.drift_m[w] = 0.0;
                }
                refreshed = true;
            }
        }
        if refreshed {
            let ids: Vec<ProfileId> = self.kind.geometry.iter().map(ProfileId::of).collect();
            self.kind.core.retain_tables(&ids);
        }
    }

    /// Depths and measures of wheel `w` at reference distance `x_m` (interpolated), or the
    /// failure that keeps the trajectory from reaching it.
    pub fn at(&self, w: usize, x_m: f64) -> Result<(Vec<f64>, WheelState), String> {
        let m = self.measures_at(w, x_m)?;
        let (i, f) = self.locate(x_m)?;
        let a = &self.steps[i];
        let depth = match self.steps.get(i + 1) {
            None => a.depths[w].clone(),
            Some(b) => lerp_vec(&a.depths[w], &b.depths[w], f),
        };
        Ok((depth, m))
    }

    /// What its steady-curving solves did.
    pub fn counts(&self) -> SolveCounts {
        self.memory
            .counts(self.kind.core.worst_residual(), self.kind.core.converged())
    }

    /// Measures only (no depth vector): the daily limit check.
    pub fn measures_at(&self, w: usize, x_m: f64) -> Result<WheelState, String> {
        let (i, f) = self.locate(x_m)?;
        let a = self.steps[i].measures[w];
        Ok(match self.steps.get(i + 1) {
            None => a,
            Some(b) => {
                let b = b.measures[w];
                WheelState {
                    sh_m: lerp(a.sh_m, b.sh_m, f),
                    sd_m: lerp(a.sd_m, b.sd_m, f),
                    qr_m: lerp(a.qr_m, b.qr_m, f),
                    radius_loss_m: lerp(a.radius_loss_m, b.radius_loss_m, f),
                }
            }
        })
    }

    /// The estimated Euler error of wheel `w`'s Sd at reference distance `x_m` (m, signed:
    /// positive where the true Sd is larger), interpolated as the measures are.
    pub fn sd_error_at(&self, w: usize, x_m: f64) -> Result<f64, String> {
        self.error_at(w, x_m, "wheel")
    }

    fn locate(&self, x_m: f64) -> Result<(usize, f64), String> {
        locate(
            self.steps.iter().map(|s| s.distance_m),
            x_m,
            self.stop.as_ref(),
            "wheel",
        )
    }
}

/// Index of the step at or before `x` and the fraction towards the next one; beyond the
/// last step, the last state if the trajectory is stationary, else why it stopped (`kind`:
/// "wheel" or "rail" names its steps).
fn locate(
    distances: impl Iterator<Item = f64> + Clone,
    x: f64,
    stop: Option<&TrajectoryEnd>,
    kind: &str,
) -> Result<(usize, f64), String> {
    let d: Vec<f64> = distances.collect();
    let last = *d.last().expect("never empty");
    if x > last {
        return match stop {
            Some(TrajectoryEnd::Stationary) => Ok((d.len() - 1, 0.0)),
            Some(end) => Err(end
                .failure(kind)
                .unwrap_or_else(|| "trajectory not extended".to_string())),
            None => Err("trajectory not extended".to_string()),
        };
    }
    let i = d.partition_point(|&v| v <= x).saturating_sub(1);
    if i + 1 >= d.len() {
        return Ok((i, 0.0));
    }
    Ok((i, (x - d[i]) / (d[i + 1] - d[i])))
}

/// `RAILWEAR_TRACE`: where a wheel's load of a step is deepest and its worn area.
fn trace_wheel_load(out: &dyn Progress, w: usize, load: &WearLoad, profile: &Profile, step_m: f64) {
    let (node, depth) =
        load.depth
            .iter()
            .enumerate()
            .fold((0, 0.0), |a, (i, &d)| if d > a.1 { (i, d) } else { a });
    out.trace(&format!(
        "  wheel {} deepest {:.3} mm at y {:.1} mm over the step",
        w + 1,
        depth * step_m * 1e3,
        profile.points()[node].y_m() * 1e3
    ));
}

/// `RAILWEAR_TRACE`: a controlled wheel step's try, its estimate and the measure gaps
/// (Sd, Sh, qR) of the wheel that sets it.
fn trace_controlled_try(
    out: &dyn Progress,
    step_km: f64,
    error_m: f64,
    start: &[Profile],
    euler: &[Profile],
    next: &[Profile],
) {
    let gaps = start
        .iter()
        .zip(euler)
        .zip(next)
        .filter_map(|((s, e), n)| crate::wear::step_control::measure_gaps_m(s, e, n).ok())
        .max_by(|a, b| {
            let m = |g: &[f64; 3]| g.iter().fold(0.0, |x: f64, v| x.max(v.abs()));
            m(a).total_cmp(&m(b))
        })
        .unwrap_or([0.0; 3]);
    out.trace(&format!(
        "  controlled try {step_km:.1} km: estimate {:.4} mm (Sd {:+.4}, Sh {:+.4}, qR {:+.4})",
        error_m * 1e3,
        gaps[0] * 1e3,
        gaps[1] * 1e3,
        gaps[2] * 1e3
    ));
}

/// Halvings of a step whose profile update folds or loops a profile before the trajectory
/// fails: six (a 64th of the step). Removal along the normals is a first-order picture of
/// wear that holds while the depth changes slowly against the arc length and the curvature
/// radius; a fold or loop says the step broke that, and a shorter step of the same load is
/// the same physics within it. With the default Gaussian smoothing no bundled case needs it.
const FOLD_HALVINGS: usize = 6;

/// Every profile updated by its load scaled to `step`; on a fold or a self-intersection, the
/// step halved (up to [`FOLD_HALVINGS`] times). The step taken and the new profiles, or the
/// index of the profile that could not be updated and why.
fn update_halving_on_folds(
    profiles: &[Profile],
    loads: &[WearLoad],
    step: f64,
    smoothing: &Smoothing,
    nodes: usize,
    scratch: &mut UpdateScratch,
) -> Result<(f64, Vec<Profile>), (usize, GeometryError)> {
    let mut step = step;
    let mut halvings = 0;
    loop {
        let updated: Result<Vec<Profile>, (usize, GeometryError)> = profiles
            .iter()
            .zip(loads)
            .enumerate()
            .map(|(k, (profile, load))| {
                update_profile(profile, &load.scaled_depth(step), smoothing, nodes, scratch)
                    .map_err(|e| (k, e))
            })
            .collect();
        match updated {
            Ok(p) => return Ok((step, p)),
            Err((_, GeometryError::Fold { .. } | GeometryError::SelfIntersection { .. }))
                if halvings < FOLD_HALVINGS =>
            {
                halvings += 1;
                step *= 0.5;
            }
            Err(e) => return Err(e),
        }
    }
}

fn lerp(a: f64, b: f64, f: f64) -> f64 {
    a + (b - a) * f
}

fn lerp_vec(a: &[f64], b: &[f64], f: f64) -> Vec<f64> {
    a.iter().zip(b).map(|(x, y)| lerp(*x, *y, f)).collect()
}

fn scale(load: &mut WearLoad, k: f64) {
    load.depth.iter_mut().for_each(|d| *d *= k);
    load.lost *= k;
}

/// Wear of a rail state, m and m².
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct RailState {
    pub vertical_m: f64,
    pub side_m: f64,
    pub w45_m: f64,
    pub area_m2: f64,
}

/// One step of a rail trajectory (both rails, left/right of travel).
#[derive(Debug, Clone, PartialEq)]
pub struct RailStep {
    /// Reference axle passages.
    pub passages: f64,
    pub profiles: [Profile; 2],
    pub depths: [Vec<f64>; 2],
    pub measures: [RailState; 2],
}

/// One traffic component of a rail: a vehicle type's core, the wheel sets it runs on the
/// rail with their shares of its axle passages, its axle share.
#[derive(Debug)]
pub struct RailTraffic<'a> {
    pub core: LoadCore<'a>,
    /// The wheel sets with their shares of this component's passages (summing to 1): the
    /// own fleet's wheels at several states of their wear, or one set (other traffic's
    /// class, or the initial wheels).
    pub wheel_states: Vec<RailWheelState>,
    /// Cases (e.g. end 1 and end 2 leading) with their shares of this type's passages.
    pub cases: Vec<(CurveCase, f64)>,
    pub axle_share: f64,
}

/// A rail trajectory's own part: the traffic that wears the curve, the rails' grids and
/// initial profiles, the gauge.
#[derive(Debug)]
pub struct RailKind<'a> {
    traffic: Vec<RailTraffic<'a>>,
    grids: [ProfileGrid; 2],
    initial: [Profile; 2],
    gauge_m: f64,
}

impl TrajectoryKind for RailKind<'_> {
    type Step = RailStep;
    fn position(step: &RailStep) -> f64 {
        step.passages
    }
    /// Each rail's side wear and worn area (left rail first).
    fn tracked(step: &RailStep) -> Vec<f64> {
        step.measures
            .iter()
            .flat_map(|m| [m.side_m, m.area_m2])
            .collect()
    }
    fn advance(t: &mut Trajectory<Self>) -> Result<(), String> {
        t.advance()
    }
    fn counts(t: &Trajectory<Self>) -> SolveCounts {
        t.counts()
    }
}

/// Loads of a rail pair as the pair they are.
fn two_rails(loads: Vec<WearLoad>) -> Result<[WearLoad; 2], String> {
    loads
        .try_into()
        .map_err(|_| "rail loads of other than two rails".to_string())
}

fn rail_state(profile: &Profile, initial: &Profile) -> Result<RailState, String> {
    let w = rail_wear(profile, initial).map_err(|e| e.to_string())?;
    Ok(RailState {
        vertical_m: w.vertical_wear,
        side_m: w.side_wear,
        w45_m: w.wear_45,
        area_m2: w.worn_area,
    })
}

impl<'a> RailTrajectory<'a> {
    pub fn new(
        traffic: Vec<RailTraffic<'a>>,
        grids: [ProfileGrid; 2],
        initial: [Profile; 2],
        gauge_m: f64,
        settings: StepSettings,
        observer: SharedProgress,
    ) -> Result<Self, String> {
        let initial = [
            initial[0]
                .resampled(settings.rail_nodes)
                .map_err(|e| format!("initial rail profile: {e}"))?,
            initial[1]
                .resampled(settings.rail_nodes)
                .map_err(|e| format!("initial rail profile: {e}"))?,
        ];
        let first = RailStep {
            passages: 0.0,
            profiles: initial.clone(),
            depths: [vec![0.0; grids[0].len()], vec![0.0; grids[1].len()]],
            measures: [RailState::default(); 2],
        };
        Ok(Trajectory {
            kind: RailKind {
                traffic,
                grids,
                initial,
                gauge_m,
            },
            settings,
            steps: vec![first],
            stop: None,
            counts_so_far: Vec::new(),
            counts_at_stop: None,
            errors: StateErrors::default(),
            memory: SolveMemory::with_cells(0),
            tracing: observer.tracing(),
            observer,
        })
    }

    /// Traffic-weighted loads of both rails in state `profiles`; `None` without traffic.
    /// The traffic's contact tables hold the rails they were built on: the caller drops them
    /// ([`Self::clear_tables`]) whenever the rails change.
    pub(crate) fn loads_at(
        &mut self,
        profiles: &[Profile; 2],
    ) -> Result<Option<[WearLoad; 2]>, String> {
        let rails = Rails {
            profiles: profiles.clone(),
            gauge_m: self.kind.gauge_m,
            inclination: Rails::standard().inclination,
        };
        let mut total: Option<[WearLoad; 2]> = None;
        let mut slot = 0;
        self.memory.last_pressure = PressureDiagnostics::default();
        for t in &mut self.kind.traffic {
            let RailTraffic {
                core,
                wheel_states,
                cases,
                axle_share,
            } = t;
            for (case, share) in cases.iter() {
                // The states run new to worn: each starts from the previous one's
                // equilibrium until it has one of its own.
                let mut neighbour: Option<CellLoads> = None;
                for state in wheel_states.iter() {
                    self.memory.evaluations += 1;
                    if self.memory.last_good.len() <= slot {
                        self.memory.last_good.push(None);
                        self.memory.converged_on.push(None);
                    }
                    if self.memory.last_good[slot].is_none() && neighbour.is_some() {
                        neighbour = approach(core, state, &rails, case, neighbour);
                    }
                    let wheels = &state.profiles;
                    let loads = cell_loads(
                        core,
                        WheelProfiles {
                            current: wheels,
                            geometry: wheels,
                        },
                        &rails,
                        case,
                        CellMemory {
                            last_good: &mut self.memory.last_good[slot],
                            converged_on: &mut self.memory.converged_on[slot],
                            neighbour: neighbour.as_ref(),
                        },
                        &mut self.memory.tally,
                    )?;
                    slot += 1;
                    neighbour = Some(loads.clone());
                    // Seed 003: w = Σ_j w_j p_j over the wheel states, then over the traffic.
                    let k = share * state.share * *axle_share;
                    self.memory.last_pressure.add_scaled(&loads.pressure, k);
                    match &mut total {
                        None => {
                            let mut r = loads.rails;
                            r.iter_mut().for_each(|l| scale(l, k));
                            total = Some(r);
                        }
                        Some(r) => {
                            r[0].add_scaled(&loads.rails[0], k);
                            r[1].add_scaled(&loads.rails[1], k);
                        }
                    }
                }
            }
        }
        Ok(total)
    }

    fn advance(&mut self) -> Result<(), String> {
        let start = self.steps.last().expect("never empty").profiles.clone();
        let loads = match self.memory.take_end_loads() {
            Some(loads) => Some(two_rails(loads)?),
            None => self.loads_at(&start)?,
        };
        self.memory.pressure_log.push(self.memory.last_pressure);
        let Some(loads) = loads.filter(|l| l.iter().any(|r| r.max_depth() > 0.0)) else {
            // No traffic or no wear: the rails stay as they are.
            self.stop = Some(TrajectoryEnd::Stationary);
            return Ok(());
        };
        let Some((cap, _)) = next_step(
            &loads,
            &start,
            &self.settings,
            StepStrategy::rail_step_passages,
        )?
        else {
            self.stop = Some(TrajectoryEnd::Stationary);
            return Ok(());
        };
        let (step, profiles) = match self.settings.step.rail_error_m() {
            None => {
                let taken = self.update_rails(&start, &loads, cap)?;
                self.memory.stepping.taken(0.0, false);
                taken
            }
            Some(tolerance_m) => match self.settings.step.estimate() {
                StepEstimate::Midpoint => self.controlled_step(&start, &loads, cap, tolerance_m)?,
                StepEstimate::Trapezoid => self.trapezoid_step(&start, &loads, cap, tolerance_m)?,
            },
        };
        let last = self.steps.last().expect("never empty");
        let profiles: [Profile; 2] = profiles
            .try_into()
            .map_err(|_| "a rail update returned other than two rails".to_string())?;
        let depths = [
            self.kind.grids[0].depths_of(&profiles[0]),
            self.kind.grids[1].depths_of(&profiles[1]),
        ];
        let measures = [
            rail_state(&profiles[0], &self.kind.initial[0])?,
            rail_state(&profiles[1], &self.kind.initial[1])?,
        ];
        let passages = last.passages + step;
        if self.tracing.steps {
            self.observer.trace(&format!(
                "rail step {} to {passages:.0} passages",
                self.steps.len()
            ));
        }
        self.steps.push(RailStep {
            passages,
            profiles,
            depths,
            measures,
        });
        // Every rail state gets its own tables.
        self.clear_tables();
        Ok(())
    }

    /// Drops the traffic's contact tables (built on rails that just changed).
    fn clear_tables(&mut self) {
        for t in &mut self.kind.traffic {
            t.core.clear_tables();
        }
    }

    /// Both rails updated from `start` by `loads` over `step` passages (halved on folds).
    fn update_rails(
        &mut self,
        start: &[Profile; 2],
        loads: &[WearLoad; 2],
        step: f64,
    ) -> Result<(f64, Vec<Profile>), String> {
        let at = self.steps.last().expect("never empty").passages;
        update_halving_on_folds(
            start,
            loads,
            step,
            &self.settings.smoothing,
            self.settings.rail_nodes,
            &mut self.memory.scratch,
        )
        .map_err(|(_, e)| format!("rail update at {at:.0} axle passages: {e}"))
    }

    /// The loads of rails inside a controlled step, on contact tables built for them.
    fn loads_on_own_tables(&mut self, rails: Vec<Profile>) -> Result<[WearLoad; 2], String> {
        let rails: [Profile; 2] = rails
            .try_into()
            .map_err(|_| "a rail update returned other than two rails".to_string())?;
        self.clear_tables();
        self.loads_at(&rails)?
            .ok_or_else(|| "the rails lost their traffic inside a step".to_string())
    }

    /// A controlled step of the rails (see [`WheelTrajectory`]'s and
    /// [`crate::wear::step_control`]): the step taken and the new rails. The midpoint state
    /// is evaluated on tables of its own rails, so that the estimate sees the contact
    /// geometry change with the state.
    fn controlled_step(
        &mut self,
        start: &[Profile; 2],
        loads: &[WearLoad; 2],
        cap: f64,
        tolerance_m: f64,
    ) -> Result<(f64, Vec<Profile>), String> {
        let mut step = self.memory.stepping.first_try(cap);
        let mut rejections = 0;
        loop {
            let (half, mid) = self.update_rails(start, loads, 0.5 * step)?;
            step = 2.0 * half;
            let mid_loads = self.loads_on_own_tables(mid)?;
            let (taken, next) = self.update_rails(start, &mid_loads, step)?;
            let (_, euler) = self.update_rails(start, loads, taken)?;
            let error_m = state_error_m(start, &euler, &next)?;
            match self
                .memory
                .stepping
                .judge(taken, error_m, tolerance_m, &mut rejections)
            {
                Some(shorter) => step = shorter,
                None => return Ok((taken, next)),
            }
        }
    }

    /// A trapezoid-checked Euler step of the rails (see [`WheelTrajectory`]'s): the step
    /// taken and the new rails, whose loads (on tables of their own) are kept as the next
    /// step's start loads.
    fn trapezoid_step(
        &mut self,
        start: &[Profile; 2],
        loads: &[WearLoad; 2],
        cap: f64,
        tolerance_m: f64,
    ) -> Result<(f64, Vec<Profile>), String> {
        let mut step = self.memory.stepping.first_try(cap);
        let mut rejections = 0;
        loop {
            let (taken, euler) = self.update_rails(start, loads, step)?;
            let end_loads = self.loads_on_own_tables(euler.clone())?;
            let mean = two_rails(trapezoid_loads(loads, &end_loads))?;
            let (_, trapezoid) = self.update_rails(start, &mean, taken)?;
            let error_m = state_error_m(start, &euler, &trapezoid)?;
            match self
                .memory
                .stepping
                .judge(taken, error_m, tolerance_m, &mut rejections)
            {
                Some(shorter) => step = shorter,
                None => {
                    self.memory.keep_end_loads(end_loads.to_vec());
                    return Ok((taken, euler));
                }
            }
        }
    }

    /// What its steady-curving solves did.
    pub fn counts(&self) -> SolveCounts {
        let worst_residual = self
            .kind
            .traffic
            .iter()
            .map(|t| t.core.worst_residual())
            .fold(0.0, f64::max);
        let converged = self
            .kind
            .traffic
            .iter()
            .fold(ConvergedByStage::default(), |a, t| {
                a.merged(&t.core.converged())
            });
        self.memory.counts(worst_residual, converged)
    }

    /// Depths and measures of rail `k` (0 left, 1 right of travel) at reference passages.
    pub fn at(&self, k: usize, passages: f64) -> Result<(Vec<f64>, RailState), String> {
        let (i, f) = locate(
            self.steps.iter().map(|s| s.passages),
            passages,
            self.stop.as_ref(),
            "rail",
        )?;
        let a = &self.steps[i];
        let Some(b) = self.steps.get(i + 1) else {
            return Ok((a.depths[k].clone(), a.measures[k]));
        };
        let (ma, mb) = (a.measures[k], b.measures[k]);
        Ok((
            lerp_vec(&a.depths[k], &b.depths[k], f),
            RailState {
                vertical_m: lerp(ma.vertical_m, mb.vertical_m, f),
                side_m: lerp(ma.side_m, mb.side_m, f),
                w45_m: lerp(ma.w45_m, mb.w45_m, f),
                area_m2: lerp(ma.area_m2, mb.area_m2, f),
            },
        ))
    }

    /// The estimated Euler error of rail `k`'s side wear (m) and worn area (m²) at reference
    /// passages (signed: positive where the true wear is larger).
    pub fn errors_at(&self, k: usize, passages: f64) -> Result<(f64, f64), String> {
        Ok((
            self.error_at(2 * k, passages, "rail")?,
            self.error_at(2 * k + 1, passages, "rail")?,
        ))
    }
}
