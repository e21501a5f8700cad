//! Evolution drivers: state in → state out, with the wear loads supplied by an injected
//! provider (the vehicle dynamics in the planner, a replayed contact history, or a synthetic
//! provider in tests).
//!
//! * [`evolve_wheel`]: a wheel over a mileage on a fixed rail;
//! * [`evolve_rail`]: a rail over axle passages under a fixed wheel, or under a mix of wheel
//!   classes with probabilities p_j, whose rail loads are combined as w = Σ_j w_j p_j
//!   (seed 003 §5, §7);
//! * [`evolve_combined`]: wheel and rail on their own time scales (seed 000 Fig. 8): inside
//!   each rail step the wheel evolves from its initial to its final state on the fixed rail,
//!   and the rail step uses the average of the rail loads of every wheel state.
//!
//! Each step: loads of the current profiles → step size from the strategy → linear scaling →
//! update (smoothing, removal along the normal, re-parameterisation).

use std::borrow::Cow;

use super::load::WearLoad;
use super::step::{StepDepth, StepEstimate, StepStrategy};
use super::step_control::{decide, measure_gap_m, StepDecision};
use super::update::{sizing_load, update_profile, Smoothing, UpdateScratch};
use crate::profile::{GeometryError, Profile};

/// The loads of one wheel/rail pair: wheel depth per metre run, rail depth per axle passage.
#[derive(Debug, Clone, PartialEq)]
pub struct PairLoads {
    pub wheel: WearLoad,
    pub rail: WearLoad,
}

/// Supplies the wear loads of a wheel/rail pair in their current states.
pub trait WearLoadProvider {
    fn loads(&mut self, wheel: &Profile, rail: &Profile) -> Result<PairLoads, EvolutionError>;
}

/// Why an evolution stopped.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum EvolutionError {
    #[error("the wear-load provider failed: {0}")]
    Provider(String),
    #[error("profile update failed at step {step}: {source}")]
    Update { step: usize, source: GeometryError },
    #[error("a wear load has {got} nodes but the profile has {expected}")]
    LoadSize { got: usize, expected: usize },
    #[error("{what} must be positive and finite, got {value}")]
    NonPositive { what: &'static str, value: f64 },
    #[error("the wheel class probabilities sum to {sum}, not 1")]
    ClassProbabilities { sum: f64 },
    #[error("the wear load is zero: no step can be sized and nothing would change")]
    NoWear,
    #[error("more than {max} steps: the step strategy is too fine for the total")]
    TooManySteps { max: usize },
    #[error("step {step}: {source}")]
    Estimate {
        step: usize,
        source: super::step_control::EstimateError,
    },
}

/// Settings shared by the drivers.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EvolutionSettings {
    pub step: StepStrategy,
    /// What the adaptive step's depth limit bounds: the load as computed, or after the
    /// smoothing (as the planner's `step_depth`).
    pub step_depth: StepDepth,
    pub smoothing: Smoothing,
    /// Points of the wheel and rail profiles after each update.
    pub wheel_nodes: usize,
    pub rail_nodes: usize,
    /// Safety limit on the number of steps.
    pub max_steps: usize,
}

impl Default for EvolutionSettings {
    fn default() -> Self {
        Self {
            step: StepStrategy::default(),
            step_depth: StepDepth::Raw,
            smoothing: Smoothing::default(),
            wheel_nodes: 700,
            rail_nodes: 500,
            max_steps: 10_000,
        }
    }
}

/// One state of an evolving profile.
#[derive(Debug, Clone, PartialEq)]
pub struct Snapshot {
    /// Step index (0 = initial).
    pub step: usize,
    /// Metres run (wheel) or axle passages (rail) so far.
    pub amount: f64,
    pub profile: Profile,
    /// Largest depth removed in the step that led here (m; 0 for the initial state).
    pub step_max_depth: f64,
}

fn check_total(what: &'static str, value: f64) -> Result<(), EvolutionError> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(EvolutionError::NonPositive { what, value })
    }
}

fn check_load(load: &WearLoad, profile: &Profile) -> Result<(), EvolutionError> {
    if load.depth.len() == profile.len() {
        Ok(())
    } else {
        Err(EvolutionError::LoadSize {
            got: load.depth.len(),
            expected: profile.len(),
        })
    }
}

/// Where a step lands: its index and the running total after it.
#[derive(Debug, Clone, Copy)]
struct StepMark {
    step: usize,
    total: f64,
}

/// Applies `amount` of a load to a profile and returns the snapshot.
fn advance(
    profile: &Profile,
    load: &WearLoad,
    amount: f64,
    nodes: usize,
    settings: &EvolutionSettings,
    mark: StepMark,
    scratch: &mut UpdateScratch,
) -> Result<Snapshot, EvolutionError> {
    let depth = load.scaled_depth(amount);
    let max = depth.iter().cloned().fold(0.0, f64::max);
    let next =
        update_profile(profile, &depth, &settings.smoothing, nodes, scratch).map_err(|source| {
            EvolutionError::Update {
                step: mark.step,
                source,
            }
        })?;
    Ok(Snapshot {
        step: mark.step,
        amount: mark.total,
        profile: next,
        step_max_depth: max,
    })
}

/// A wheel over `total_m` metres on a fixed rail.
pub fn evolve_wheel(
    provider: &mut dyn WearLoadProvider,
    wheel: &Profile,
    rail: &Profile,
    total_m: f64,
    settings: &EvolutionSettings,
) -> Result<Vec<Snapshot>, EvolutionError> {
    Ok(evolve_wheel_with_rail_loads(provider, wheel, rail, total_m, settings)?.0)
}

/// [`evolve_wheel`], also returning the rail load each wheel state produced on the way (one
/// per snapshot, or one per snapshot but the last where the steps never load the final
/// state), so the combined driver need not compute them again.
fn evolve_wheel_with_rail_loads(
    provider: &mut dyn WearLoadProvider,
    wheel: &Profile,
    rail: &Profile,
    total_m: f64,
    settings: &EvolutionSettings,
) -> Result<(Vec<Snapshot>, Vec<WearLoad>), EvolutionError> {
    check_total("wheel mileage (m)", total_m)?;
    let mut rail_loads = Vec::new();
    let snapshots = step_until(
        wheel,
        total_m,
        settings.wheel_nodes,
        settings,
        StepSizing {
            size: StepStrategy::wheel_step_m,
            tolerance_m: settings.step.wheel_error_m(),
        },
        |current, role| {
            let loads = provider.loads(current, rail)?;
            check_load(&loads.wheel, current)?;
            check_load(&loads.rail, rail)?;
            role.record(&mut rail_loads, loads.rail);
            Ok(loads.wheel)
        },
    )?;
    Ok((snapshots, rail_loads))
}

/// What the state a driver's `load_of` is asked to load is to the trajectory, so that what
/// the driver records per state (a rail load, a wheel trajectory) stays one per state.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum LoadRole {
    /// A state the trajectory keeps: the start, or with the trapezoid estimate a step's end
    /// state (kept unless the step is retried).
    State,
    /// A controlled midpoint step's midpoint: not a state of the trajectory.
    Midpoint,
    /// A retried trapezoid step's end state: it replaces the end state loaded before it.
    Replaces,
}

impl LoadRole {
    /// Records `item` for this state in `list`, one entry per kept state.
    fn record<T>(self, list: &mut Vec<T>, item: T) {
        match self {
            LoadRole::State => list.push(item),
            LoadRole::Midpoint => {}
            LoadRole::Replaces => {
                list.pop();
                list.push(item);
            }
        }
    }
}

/// How a driver's steps are sized: the strategy's step for a load (at most what remains),
/// and the tolerance of a controlled strategy's error estimate.
#[derive(Clone, Copy)]
struct StepSizing {
    size: fn(&StepStrategy, &WearLoad, f64) -> f64,
    tolerance_m: Option<f64>,
}

/// The stepping loop all drivers share: from `initial`, repeatedly take the load of the
/// current profile, size the step with `sizing` (at most what remains of `total`), scale and
/// update, until `total` is reached. With a tolerance the step is a controlled step
/// ([`super::step_control`]; midpoint or trapezoid estimate); `load_of` is told what the state
/// it loads is to the trajectory ([`LoadRole`]). A trapezoid step's end-state load is the next
/// step's start load and is not asked for again.
fn step_until(
    initial: &Profile,
    total: f64,
    nodes: usize,
    settings: &EvolutionSettings,
    sizing: StepSizing,
    mut load_of: impl FnMut(&Profile, LoadRole) -> Result<WearLoad, EvolutionError>,
) -> Result<Vec<Snapshot>, EvolutionError> {
    let mut out = vec![Snapshot {
        step: 0,
        amount: 0.0,
        profile: initial.clone(),
        step_max_depth: 0.0,
    }];
    let mut scratch = UpdateScratch::default();
    let mut done = 0.0;
    let mut proposed: Option<f64> = None;
    let mut end_load: Option<WearLoad> = None;
    while done < total * (1.0 - 1e-12) {
        let step = out.len();
        if step > settings.max_steps {
            return Err(EvolutionError::TooManySteps {
                max: settings.max_steps,
            });
        }
        let last = &out[step - 1].profile;
        let current = if sizing.tolerance_m.is_some() && last.len() != nodes {
            // A controlled step applies the midpoint state's load on the start's nodes, and
            // every update returns `nodes` points: the initial profile is put on as many.
            Cow::Owned(
                last.resampled(nodes)
                    .map_err(|source| EvolutionError::Update { step, source })?,
            )
        } else {
            Cow::Borrowed(last)
        };
        let load = match end_load.take() {
            Some(load) => load,
            None => load_of(&current, LoadRole::State)?,
        };
        if load.max_depth() <= 0.0 && !matches!(settings.step, StepStrategy::Constant { .. }) {
            return Err(EvolutionError::NoWear);
        }
        let sized = sizing_load(settings.step_depth, &settings.smoothing, &current, &load)
            .map_err(|source| EvolutionError::Update { step, source })?;
        let cap = (sizing.size)(&settings.step, &sized, total - done);
        let next = match sizing.tolerance_m {
            None => advance(
                &current,
                &load,
                cap,
                nodes,
                settings,
                StepMark {
                    step,
                    total: done + cap,
                },
                &mut scratch,
            )?,
            Some(tolerance_m) => {
                let first = proposed.map_or(cap, |p: f64| p.min(cap));
                let controlled = ControlledStep {
                    start: &current,
                    load: &load,
                    nodes,
                    settings,
                    step,
                };
                let taken = match settings.step.estimate() {
                    StepEstimate::Midpoint => {
                        controlled.midpoint(first, tolerance_m, &mut load_of, &mut scratch)?
                    }
                    StepEstimate::Trapezoid => {
                        controlled.trapezoid(first, tolerance_m, &mut load_of, &mut scratch)?
                    }
                };
                proposed = Some(taken.next_step);
                end_load = taken.end_load;
                Snapshot {
                    step,
                    amount: done + taken.amount,
                    profile: taken.profile,
                    step_max_depth: taken.load.max_depth() * taken.amount,
                }
            }
        };
        done = next.amount;
        out.push(next);
    }
    Ok(out)
}

/// A controlled step taken: its size, the load applied over it (the midpoint's, or the
/// start's for a trapezoid step), the profile it gave, the size proposed for the next step,
/// and, for a trapezoid step, the load of the end state (the next step's start load).
struct TakenStep {
    amount: f64,
    load: WearLoad,
    profile: Profile,
    next_step: f64,
    end_load: Option<WearLoad>,
}

/// One controlled step of a driver from `start` with its `load`.
struct ControlledStep<'a> {
    start: &'a Profile,
    load: &'a WearLoad,
    nodes: usize,
    settings: &'a EvolutionSettings,
    step: usize,
}

impl ControlledStep<'_> {
    /// The start profile updated by `load` over `amount`.
    fn update(
        &self,
        load: &WearLoad,
        amount: f64,
        scratch: &mut UpdateScratch,
    ) -> Result<Profile, EvolutionError> {
        update_profile(
            self.start,
            &load.scaled_depth(amount),
            &self.settings.smoothing,
            self.nodes,
            scratch,
        )
        .map_err(|source| EvolutionError::Update {
            step: self.step,
            source,
        })
    }

    /// The midpoint step: tries `first`, retried shorter while the estimate is above
    /// `tolerance_m`.
    fn midpoint(
        &self,
        first: f64,
        tolerance_m: f64,
        load_of: &mut impl FnMut(&Profile, LoadRole) -> Result<WearLoad, EvolutionError>,
        scratch: &mut UpdateScratch,
    ) -> Result<TakenStep, EvolutionError> {
        let step = self.step;
        let mut amount = first;
        let mut rejections = 0;
        loop {
            let mid = self.update(self.load, 0.5 * amount, scratch)?;
            let mid_load = load_of(&mid, LoadRole::Midpoint)?;
            check_load(&mid_load, self.start)?;
            let euler = self.update(self.load, amount, scratch)?;
            let next = self.update(&mid_load, amount, scratch)?;
            let error = measure_gap_m(self.start, &euler, &next)
                .map_err(|source| EvolutionError::Estimate { step, source })?;
            match decide(amount, error, tolerance_m, rejections) {
                StepDecision::Retry { step: shorter } => {
                    rejections += 1;
                    amount = shorter;
                }
                StepDecision::Accept { next_step, .. } => {
                    return Ok(TakenStep {
                        amount,
                        load: mid_load,
                        profile: next,
                        next_step,
                        end_load: None,
                    });
                }
            }
        }
    }

    /// The trapezoid-checked Euler step: tries `first`, retried shorter while the estimate
    /// (the Euler step against ½(L₀ + L₁) over the same step) is above `tolerance_m`. Keeps
    /// the Euler step and hands its end-state load on.
    fn trapezoid(
        &self,
        first: f64,
        tolerance_m: f64,
        load_of: &mut impl FnMut(&Profile, LoadRole) -> Result<WearLoad, EvolutionError>,
        scratch: &mut UpdateScratch,
    ) -> Result<TakenStep, EvolutionError> {
        let step = self.step;
        let mut amount = first;
        let mut rejections = 0;
        loop {
            let euler = self.update(self.load, amount, scratch)?;
            let role = if rejections == 0 {
                LoadRole::State
            } else {
                LoadRole::Replaces
            };
            let end_load = load_of(&euler, role)?;
            check_load(&end_load, self.start)?;
            let trapezoid = self.update(&self.load.trapezoid_with(&end_load), amount, scratch)?;
            let error = measure_gap_m(self.start, &euler, &trapezoid)
                .map_err(|source| EvolutionError::Estimate { step, source })?;
            match decide(amount, error, tolerance_m, rejections) {
                StepDecision::Retry { step: shorter } => {
                    rejections += 1;
                    amount = shorter;
                }
                StepDecision::Accept { next_step, .. } => {
                    return Ok(TakenStep {
                        amount,
                        load: self.load.clone(),
                        profile: euler,
                        next_step,
                        end_load: Some(end_load),
                    });
                }
            }
        }
    }
}

/// A rail over `total_passages` axle passages under wheel classes `(profile, p_j)`; the rail
/// load is Σ_j w_j p_j / Σ p_j (seed 003). One class of weight 1 is a single wheel.
pub fn evolve_rail(
    provider: &mut dyn WearLoadProvider,
    wheel_classes: &[(Profile, f64)],
    rail: &Profile,
    total_passages: f64,
    settings: &EvolutionSettings,
) -> Result<Vec<Snapshot>, EvolutionError> {
    check_total("rail axle passages", total_passages)?;
    if wheel_classes.is_empty() {
        return Err(EvolutionError::NonPositive {
            what: "number of wheel classes",
            value: 0.0,
        });
    }
    for (_, p) in wheel_classes {
        check_total("wheel class probability", *p)?;
    }
    let total: f64 = wheel_classes.iter().map(|(_, p)| p).sum();
    if (total - 1.0).abs() > 1e-9 {
        // Seed 003: the class probabilities p_j of a traffic mix sum to one.
        return Err(EvolutionError::ClassProbabilities { sum: total });
    }
    step_until(
        rail,
        total_passages,
        settings.rail_nodes,
        settings,
        StepSizing {
            size: StepStrategy::rail_step_passages,
            tolerance_m: settings.step.rail_error_m(),
        },
        |current, _role| class_weighted_rail_load(provider, wheel_classes, current),
    )
}

/// w = Σ_j w_j p_j / Σ_j p_j over the classes (seed 003).
fn class_weighted_rail_load(
    provider: &mut dyn WearLoadProvider,
    classes: &[(Profile, f64)],
    rail: &Profile,
) -> Result<WearLoad, EvolutionError> {
    let mut loads = Vec::with_capacity(classes.len());
    for (wheel, p) in classes {
        let l = provider.loads(wheel, rail)?;
        check_load(&l.rail, rail)?;
        loads.push((l.rail, *p));
    }
    let refs: Vec<(&WearLoad, f64)> = loads.iter().map(|(l, p)| (l, *p)).collect();
    WearLoad::weighted_average(&refs).ok_or(EvolutionError::NoWear)
}

/// Result of a combined evolution: the rail states, and for each rail step the wheel
/// trajectory that ran on it.
#[derive(Debug, Clone, PartialEq)]
pub struct CombinedEvolution {
    pub rail: Vec<Snapshot>,
    pub wheel_per_rail_step: Vec<Vec<Snapshot>>,
}

/// Wheel and rail on their own time scales (seed 000 Fig. 8): in every rail step the wheel
/// runs `wheel_life_m` from `wheel` (new) on the fixed rail; the rail then takes a step with
/// the mean of the rail loads of all wheel states, initial to final, each weighted by its
/// share of the wheel's life ([`life_mean_rail_load`]).
pub fn evolve_combined(
    provider: &mut dyn WearLoadProvider,
    wheel: &Profile,
    rail: &Profile,
    wheel_life_m: f64,
    total_passages: f64,
    settings: &EvolutionSettings,
) -> Result<CombinedEvolution, EvolutionError> {
    check_total("wheel life (m)", wheel_life_m)?;
    check_total("rail axle passages", total_passages)?;
    let mut wheels = Vec::new();
    let rails = step_until(
        rail,
        total_passages,
        settings.rail_nodes,
        settings,
        StepSizing {
            size: StepStrategy::rail_step_passages,
            tolerance_m: settings.step.rail_error_m(),
        },
        |current, role| {
            let (trajectory, mut rail_loads) =
                evolve_wheel_with_rail_loads(provider, wheel, current, wheel_life_m, settings)?;
            if rail_loads.len() < trajectory.len() {
                let last = trajectory.last().map_or(wheel, |s| &s.profile);
                let final_load = provider.loads(last, current)?;
                check_load(&final_load.rail, current)?;
                rail_loads.push(final_load.rail);
            }
            let mean = life_mean_rail_load(&trajectory, &rail_loads);
            // The wheel trajectory of a controlled step's midpoint rail is not kept.
            role.record(&mut wheels, trajectory);
            mean
        },
    )?;
    // A trapezoid step loads its end state too: the final rail's wheel trajectory ran on no
    // rail step.
    wheels.truncate(rails.len().saturating_sub(1));
    Ok(CombinedEvolution {
        rail: rails,
        wheel_per_rail_step: wheels,
    })
}

/// The rail load averaged over the wheel's life: state i's load (one per snapshot of
/// `trajectory`) weighted by the share of the distance run that it stands for, with the load
/// taken linear in the distance between states (the trapezoidal rule: weights
/// (x_{i+1} − x_{i−1})/2, half-intervals at the ends). An axle passes the rail equally often
/// per kilometre it runs, so these are the states' shares of the axle passages. Seed 000
/// (§2.3, Fig. 8: "each discrete rail profile comes in contact, with the same frequency, with
/// each possible wheel profile") takes the arithmetic mean of constant-km states; the
/// trapezoidal weights agree with it to O(1/n) for constant steps and, unlike it, stay right
/// when an adaptive strategy makes the wheel's steps unequal.
fn life_mean_rail_load(
    trajectory: &[Snapshot],
    loads: &[WearLoad],
) -> Result<WearLoad, EvolutionError> {
    let x: Vec<f64> = trajectory.iter().map(|s| s.amount).collect();
    let weights = crate::stats::trapezoid_weights(&x);
    let refs: Vec<(&WearLoad, f64)> = loads.iter().zip(weights).collect();
    WearLoad::weighted_average(&refs).ok_or(EvolutionError::NoWear)
}
