//! Quasi-static (steady) curving: the equilibrium of the vehicle on a circular curve of
//! constant radius and cant at constant speed — every rate and acceleration zero in the
//! moving track frames — found by Newton's method on the generalised forces. This is the
//! fast path for classes of curves: one solve replaces a time-domain run to steady state.
//!
//! * The curve is a section of one arc, long enough for the vehicle plus 10 m at each end;
//!   the vehicle's reference sits so that its extent is centred on it.
//! * Residual: mass × acceleration of every degree of freedom from the equations of motion
//!   ([`super::system`]) at zero rates: forces (N) and moments (N·m); its scaled norm divides
//!   by the vehicle weight (and 1 m for moments).
//! * Newton with a forward-difference Jacobian (steps 1e-7 m / 1e-7 rad: well above the
//!   1e-8 relative tolerance of the spin balance, below any contact non-linearity) built
//!   once and then kept current by Broyden's rank-one updates (rebuilt when a step fails to
//!   descend), LU solve, steps limited to 1 mm of wheelset shift, and backtracking on the
//!   scaled max-norm residual. Converged when it is below 1e-8 (≈ 4 mN on a 44 t vehicle).
//! * A Newton stall is followed by Levenberg–Marquardt from the best iterate (damped
//!   Gauss–Newton on the smooth merit ‖r‖²/W², with a fresh Jacobian): it still descends
//!   where a kink of the contact forces leaves the Newton direction useless.
//! * The residual is continuous in the positions: across a contact jump of the tables the
//!   forces of the two point sets are blended ([`super::wheel_rail::SideLookup`]), and each
//!   wheel's load acts at the centre of its points' vertical forces
//!   ([`super::wheel_forces::ContactSolver::prepare`]). (Before, the residual jumped by up
//!   to 2.5 % of the weight within 2 µm at table nodes, and no method could converge there.)
//! * Where Newton stalls on this continuous residual (about one solve in eight on the default
//!   forecast, at 1e-3–5e-3 of the weight, on the Sirio's independently rotating wheelsets
//!   on curves of R ≈ 2100 m), the norm has a local minimum that is not a root: the branch a
//!   warm start followed has ended as the profiles wore, and the vehicle run into the curve
//!   settles on another (in every stall examined, some or all wheelsets against the other
//!   flanges), from which Newton converges. A cold restart, pseudo-transient continuation
//!   and moving the wheelset along its unbalanced force do not leave that basin.
//! * A stall is never a solution: every solve that returns a state converged, and says from
//!   which start ([`SolveStage`]); one whose starts all stall returns the last stall's error.
//! * Trial points with a wheel past its steepest flange point are rejected in the line search,
//!   so that the solution stays on the physical (rising) branch of the flange.
//! * The starts, in the order of [`Attempt::plan`]: after a warm start (the equilibrium of a
//!   nearby state), the same positions with every wheelset mirrored to the other flanges,
//!   then the cold start. From cold, Newton starts in two stages: the bodies with the
//!   wheelsets held centred (stiff articulations of long vehicles and the chord offsets
//!   settle in a few iterations), then everything; if the second fails, the wheelset yaws are
//!   solved with their lateral positions still held before everything is freed again. If
//!   that fails (on a tight curve the centred vehicle can unload a wheel or sit too far from
//!   the flange contact), the curve of half the curvature and cant is solved first and its
//!   equilibrium is the start (continuation, up to three halvings). Last, when the caller
//!   allows it, the vehicle is run in the time domain into the curve through a transition
//!   until it settles, and Newton restarts from there (0.5 s to 100 s of computing on the
//!   default forecast's trams: the explicit integration is held to the stability limit of
//!   the creep-damped wheelset modes, λ ≈ 2f/(mV), at 5–13 m/s).
//!
//! Signs of the outputs: lateral displacement, attack angle and Y are positive towards the
//! **outside of the curve** (the attack angle: the wheelset's front turned outwards).

use nalgebra::{DMatrix, DVector};

use super::error::DynamicsError;
use super::model::VehicleModel;
use super::run::{nadal, run, RunOptions, FLANGE_CLIMB_LIMIT_M};
use super::spec::BodyKind;
use super::statics::GRAVITY_MPS2;
use super::system::{
    apparent_lateral, DynamicsSettings, VehicleContacts, VehicleSystem, WheelsetState,
};
use super::track_frame::TrackTable;
use crate::contact::Side;
use crate::track::{ElementSpec, Section, SectionSpec};

/// Scaled residual below which the equilibrium counts as found.
pub const RESIDUAL_TOLERANCE: f64 = 1e-8;
const MAX_NEWTON_ITERATIONS: usize = 200;
/// Broyden updates between two rebuilt Jacobians.
const JACOBIAN_REBUILD_EVERY: usize = 25;
/// Largest wheelset lateral move per Newton step (m): 1 mm, ten table steps; a longer step
/// could cross the whole tread–flange transition of S1002 on UIC60 (6.0–6.4 mm) at once and
/// land past the flange's steepest point, which the line search then has to back out of.
const MAX_WHEELSET_STEP_M: f64 = 1e-3;
/// Levenberg–Marquardt after a Newton stall: iterations, and the damping's start, floor and
/// ceiling (relative to the diagonal of JᵀJ; at 1e8 the step is a steepest-descent step far
/// below any table step, and a fresh Jacobian is tried before giving up).
const LM_ITERATIONS: usize = 100;
const LM_INITIAL_DAMPING: f64 = 1e-3;
const LM_MIN_DAMPING: f64 = 1e-9;
const LM_MAX_DAMPING: f64 = 1e8;
/// Forward-difference step (m or rad).
const JACOBIAN_STEP: f64 = 1e-7;
/// Margin of arc before and after the vehicle (m).
const ARC_MARGIN_M: f64 = 10.0;
/// Distance run on the arc in the time domain before Newton restarts (m), and the length of
/// the transition into it (m).
const SETTLING_DISTANCE_M: f64 = 200.0;
const SETTLING_TRANSITION_M: f64 = 100.0;
/// Integration steps a settling run may take before it counts as failed: 20 000. Measured on
/// the default forecast's Sirio runs (settling after every failed warm start, 98 runs): the
/// runs that settled took 7 500–19 900 steps (median 9 500, 0.5–1 s of computing), the
/// explicit steps held to the stability limit of the creep-damped wheelset modes
/// (λ ≈ 2f/(mV)); at 5–7 m/s on worn profiles a run needs several times more (up to 100 s
/// of computing without a budget). The budget keeps a settling run below ≈ 8 s.
const SETTLING_MAX_STEPS: u64 = 20_000;
/// Halvings of the curvature tried for a continuation start before the settling run: three
/// (down to an eighth of the curvature, where the centred vehicle is close to equilibrium
/// on every bundled curve).
const CONTINUATION_HALVINGS: usize = 3;

/// The stage of the steady-curving solve whose Newton iteration reached the tolerance.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SolveStage {
    /// From the equilibrium of a nearby state ([`WarmStart`]).
    Warm,
    /// From the centred vehicle: bodies first with the wheelsets held, then everything.
    Centred,
    /// From the centred vehicle with the wheelset yaws solved before their lateral positions.
    YawHeld,
    /// From the warm start's positions with every wheelset moved across the track centre to
    /// the mirror image of its lateral position ([`Attempt::OtherFlanges`]).
    OtherFlanges,
    /// From the equilibrium of the curve of half (a quarter, an eighth of) the curvature.
    Continuation,
    /// From the end of a time-domain run into the curve.
    Settling,
}

impl SolveStage {
    /// What the stage's Newton iteration started from, in words.
    pub fn start(&self) -> &'static str {
        match self {
            SolveStage::Warm => "the previous state's equilibrium (warm start)",
            SolveStage::Centred => "the centred vehicle",
            SolveStage::YawHeld => "the centred vehicle, wheelset yaws first",
            SolveStage::OtherFlanges => {
                "the previous state with the wheelsets on the other flanges"
            }
            SolveStage::Continuation => "a gentler curve (curvature continuation)",
            SolveStage::Settling => "a time-domain run into the curve",
        }
    }
}

/// One way of starting Newton, tried in the order of [`Attempt::plan`] until one converges.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Attempt {
    /// From the warm start's positions with its Jacobian.
    Warm,
    /// From the centred vehicle, staged ([`SolveStage::Centred`], then [`SolveStage::YawHeld`]).
    Cold,
    /// From the warm start with every wheelset's lateral position mirrored about the track
    /// centre: the other flanges' branch. Independently rotating wheelsets have no
    /// longitudinal creep to steer them, and on wide curves they can rest against either
    /// flange; as the profiles wear, the branch a trajectory followed can end (a fold: Newton
    /// stalls at 2–5e-3 of the weight where the residual's norm has a local minimum that is
    /// not a root), and the vehicle run into the curve then settles against the other
    /// flanges (measured on the default forecast's Sirio cells of R ≈ 2100 m). One Newton
    /// solve from the mirrored positions costs a fraction of a settling run (0.5–100 s
    /// there), but reaches that branch rarely: 13 of the ≈ 230 warm stalls of the default
    /// forecast (a mirrored start often unloads a wheel, the bodies' roll not following).
    OtherFlanges,
    /// From the equilibrium of a gentler curve.
    Continuation,
    /// From the end of a time-domain run into the curve.
    Settling,
}

impl Attempt {
    /// The attempts of a solve, cheapest first: one Newton solve each for the warm start, its
    /// mirror and the staged cold start, a few for the continuation, a time-domain run for
    /// the settling.
    fn plan(warm: bool, allow_settling: bool) -> &'static [Attempt] {
        use Attempt::*;
        match (warm, allow_settling) {
            (true, true) => &[Warm, OtherFlanges, Cold, Settling],
            (true, false) => &[Warm, OtherFlanges, Cold],
            (false, true) => &[Cold, Continuation, Settling],
            (false, false) => &[Cold, Continuation],
        }
    }
}

/// A circular curve at a speed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CurvingCase {
    /// Signed radius (m): > 0 curves to the left.
    pub radius_m: f64,
    /// Raise of the outer rail (m), ≥ 0.
    pub cant_m: f64,
    pub speed_mps: f64,
}

/// One patch in the curving output.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct PatchSummary {
    pub y_wheel_mm: f64,
    pub y_rail_mm: f64,
    pub contact_angle_rad: f64,
    pub rolling_radius_mm: f64,
    pub normal_force_n: f64,
    pub a_mm: f64,
    pub b_mm: f64,
    pub creep_long: f64,
    pub creep_lat: f64,
    pub spin_per_m: f64,
    pub fx_n: f64,
    pub fy_n: f64,
    pub tgamma_n: f64,
    /// Share of the running time (1, or a point set's weight across a contact jump).
    pub share: f64,
}

/// One wheel in the curving output.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct WheelCurving {
    pub side: Side,
    /// Lateral force on the rail, towards the outside of the curve (N).
    pub y_n: f64,
    /// Vertical force on the rail (N).
    pub q_n: f64,
    pub tgamma_n: f64,
    pub patches: Vec<PatchSummary>,
}

/// One wheelset in the curving output.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct WheelsetCurving {
    /// Lateral displacement towards the outside of the curve (mm).
    pub lateral_mm: f64,
    /// Angle of attack, > 0 with the front turned outwards (rad).
    pub attack_rad: f64,
    pub wheels: Vec<WheelCurving>,
}

/// The steady state on the curve.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct CurvingSolution {
    pub wheelsets: Vec<WheelsetCurving>,
    /// Lateral acceleration felt in the (first) carbody, towards the outside (m/s²).
    pub carbody_lateral_acc_mps2: f64,
    /// (b/g)·V²/R − cant with b the cant base (mm); > 0 deficient.
    pub cant_deficiency_mm: f64,
    #[serde(skip)]
    pub positions: DVector<f64>,
    #[serde(skip)]
    pub iterations: usize,
    #[serde(skip)]
    pub residual: f64,
    /// The start from which Newton converged.
    pub stage: SolveStage,
    /// Newton's (Broyden-updated) Jacobian at the solution: with `positions`, a warm start
    /// for a nearby state ([`WarmStart`]).
    #[serde(skip)]
    pub jacobian: Option<DMatrix<f64>>,
    /// Σ over every body of m·(V²κ cos β − g sin β): the in-plane force the wheels must
    /// provide (N, towards the curve centre); and Σ of the wheels' lateral forces on the
    /// vehicle (N). Equal at equilibrium.
    #[serde(skip)]
    pub body_centripetal_n: f64,
    #[serde(skip)]
    pub wheel_lateral_n: f64,
    /// The loaded patches of every wheelset in the replay schema (distance 0), for wear
    /// (not part of the `curving --json` output, whose per-wheel patches carry the same).
    #[serde(skip)]
    pub contacts: Vec<crate::vehicle::record::ContactRecord>,
}

/// The equilibrium of a nearby state (the same vehicle with slightly different profiles):
/// Newton starts from its positions with its Jacobian, which saves the forward-difference
/// Jacobian (one residual evaluation per degree of freedom, ≈ 36 for a six-axle tram) on
/// solves that converge from it; a stale Jacobian that no longer points downhill is rebuilt
/// as usual.
#[derive(Debug, Clone, PartialEq)]
pub struct WarmStart {
    pub positions: DVector<f64>,
    pub jacobian: Option<DMatrix<f64>>,
}

impl CurvingSolution {
    /// This solution as a warm start for a nearby state.
    pub fn warm_start(&self) -> WarmStart {
        WarmStart {
            positions: self.positions.clone(),
            jacobian: self.jacobian.clone(),
        }
    }
}

/// A circular track for the vehicle, and the reference station that centres it.
pub fn arc_track(
    model: &VehicleModel,
    case: &CurvingCase,
    extra_m: f64,
) -> Result<(TrackTable, f64), DynamicsError> {
    let (rear, front) = model.extent_m();
    let length = front - rear + 2.0 * ARC_MARGIN_M + extra_m;
    let spec = SectionSpec::standard("steady curve", vec![arc_element(case, length)]);
    let section = Section::new(&spec).map_err(|e| DynamicsError::Section(e.to_string()))?;
    Ok((TrackTable::new(&section, None)?, ARC_MARGIN_M - rear))
}

/// Solves the steady state of `model` on the curve: staged Newton from the centred
/// vehicle, then, if that fails, from a gentler curve's equilibrium and from the end of a
/// time-domain run into the curve ([`Attempt::plan`]).
pub fn steady_curving(
    model: &VehicleModel,
    contacts: &VehicleContacts,
    case: &CurvingCase,
    settings: &DynamicsSettings,
) -> Result<CurvingSolution, DynamicsError> {
    steady_curving_from(model, contacts, case, settings, true, None)
}

/// As [`steady_curving`] from `start` (the equilibrium of a nearby state) when given, and
/// without the time-domain settling run unless `allow_settling`: the starts of
/// [`Attempt::plan`] are tried in turn until Newton converges to [`RESIDUAL_TOLERANCE`]; when
/// none does, the error of the last (a stall is never accepted as a solution).
pub fn steady_curving_from(
    model: &VehicleModel,
    contacts: &VehicleContacts,
    case: &CurvingCase,
    settings: &DynamicsSettings,
    allow_settling: bool,
    start: Option<&WarmStart>,
) -> Result<CurvingSolution, DynamicsError> {
    let plan = |warm: bool| Attempt::plan(warm, allow_settling);
    solve_with_plan(model, contacts, case, settings, plan, start)
}

/// The equilibrium reached by Newton from `start` alone — no mirrored, cold or settled
/// start: the branch that `start` lies on, followed to a nearby state (a continuation step;
/// a stall is an error, as everywhere).
pub fn follow_equilibrium(
    model: &VehicleModel,
    contacts: &VehicleContacts,
    case: &CurvingCase,
    settings: &DynamicsSettings,
    start: &WarmStart,
) -> Result<CurvingSolution, DynamicsError> {
    let plan = |_: bool| -> &'static [Attempt] { &[Attempt::Warm] };
    solve_with_plan(model, contacts, case, settings, plan, Some(start))
}

/// The starts of `plan` (given whether a usable warm start exists) tried in turn until
/// Newton converges ([`steady_curving_from`]).
fn solve_with_plan(
    model: &VehicleModel,
    contacts: &VehicleContacts,
    case: &CurvingCase,
    settings: &DynamicsSettings,
    plan: impl Fn(bool) -> &'static [Attempt],
    warm: Option<&WarmStart>,
) -> Result<CurvingSolution, DynamicsError> {
    DynamicsError::positive("curve radius |R| (m)", case.radius_m.abs())?;
    DynamicsError::positive("speed (m/s)", case.speed_mps)?;
    let mut settings = settings.clone();
    settings.speed_mps = case.speed_mps;
    let (track, station) = arc_track(model, case, 0.0)?;
    let mut solver = Newton::new(model, contacts, &track, settings.clone(), station)?;
    let n = solver.system.layout.positions;
    let warm = warm.filter(|w| w.positions.len() == n);
    let mut last_error = None;
    for &attempt in plan(warm.is_some()) {
        // Each start's Levenberg–Marquardt begins from its own best iterate.
        solver.best = None;
        let found = match attempt {
            Attempt::Warm => warm.map(|warm| {
                solver.initial_jacobian = warm.jacobian.clone().filter(|j| j.nrows() == n);
                solver
                    .solve(warm.positions.clone())
                    .map(|q| (q, SolveStage::Warm))
            }),
            Attempt::OtherFlanges => warm.map(|warm| {
                let mirrored = other_flanges(model, &solver.system.layout, &warm.positions);
                solver
                    .solve(mirrored)
                    .map(|q| (q, SolveStage::OtherFlanges))
            }),
            Attempt::Cold => Some(solver.solve_staged(DVector::zeros(n))),
            Attempt::Continuation => {
                continuation_start(model, contacts, case, &settings, CONTINUATION_HALVINGS)
                    .map(|q| solver.solve(q).map(|q| (q, SolveStage::Continuation)))
            }
            Attempt::Settling => Some(
                settle(model, contacts, case, &settings)
                    .and_then(|q| solver.solve(q))
                    .map(|q| (q, SolveStage::Settling)),
            ),
        };
        match found {
            Some(Ok((q, stage))) => {
                let residual = solver.residual_norm;
                let mut solution = solver.solution(case, q, residual, stage)?;
                solution.jacobian = solver.last_jacobian.take();
                return Ok(solution);
            }
            Some(Err(e)) => last_error = Some(e),
            None => {}
        }
    }
    Err(last_error.unwrap_or(DynamicsError::NoEquilibrium {
        iterations: 0,
        residual: f64::INFINITY,
    }))
}

/// `positions` with every wheelset's lateral position mirrored about its track centre line.
fn other_flanges(
    model: &VehicleModel,
    layout: &super::system::Layout,
    positions: &DVector<f64>,
) -> DVector<f64> {
    let mut q = positions.clone();
    for w in &model.wheelsets {
        let i = layout.body_start[w.body];
        q[i] = -q[i];
    }
    q
}

/// The equilibrium on a curve of half the curvature and cant (recursively, up to `halvings`
/// times), solved from the centred vehicle: a start for Newton when the centred vehicle on
/// the full curve is too far from it (on a tight curve the centred wheelsets of an
/// articulated tram can leave a wheel unloaded, or the flange step is too far away for the
/// step limit). Positions are relative to each body's own track frame, so the solution of
/// the gentler curve is geometrically compatible with the tighter one.
fn continuation_start(
    model: &VehicleModel,
    contacts: &VehicleContacts,
    case: &CurvingCase,
    settings: &DynamicsSettings,
    halvings: usize,
) -> Option<DVector<f64>> {
    if halvings == 0 {
        return None;
    }
    let gentler = CurvingCase {
        radius_m: 2.0 * case.radius_m,
        cant_m: 0.5 * case.cant_m,
        ..*case
    };
    let (track, station) = arc_track(model, &gentler, 0.0).ok()?;
    let mut solver = Newton::new(model, contacts, &track, settings.clone(), station).ok()?;
    let n = solver.system.layout.positions;
    if let Ok((q, _)) = solver.solve_staged(DVector::zeros(n)) {
        return Some(q);
    }
    let start = continuation_start(model, contacts, &gentler, settings, halvings - 1)?;
    solver.solve(start).ok()
}

/// Runs the vehicle into the curve through a transition (curvature and cant ramped over
/// [`SETTLING_TRANSITION_M`]) and along the arc, and returns its final positions.
fn settle(
    model: &VehicleModel,
    contacts: &VehicleContacts,
    case: &CurvingCase,
    settings: &DynamicsSettings,
) -> Result<DVector<f64>, DynamicsError> {
    let (rear, front) = model.extent_m();
    let spec = SectionSpec::standard(
        "settling run",
        vec![
            ElementSpec::Straight {
                length_m: front - rear + 1.0,
                rail_inclination_one_in: None,
            },
            ElementSpec::Transition {
                length_m: SETTLING_TRANSITION_M,
                radius_start_m: None,
                radius_end_m: None,
                cant_start_mm: None,
                cant_end_mm: None,
                rail_inclination_one_in: None,
            },
            arc_element(case, SETTLING_DISTANCE_M + front - rear),
        ],
    );
    let section = Section::new(&spec).map_err(|e| DynamicsError::Section(e.to_string()))?;
    let track = TrackTable::new(&section, None)?;
    let options = RunOptions {
        output_step_m: 10.0,
        record_contacts: false,
        max_steps: Some(SETTLING_MAX_STEPS),
        ..Default::default()
    };
    let result = run(model, contacts, &track, settings, &options)?;
    let n = result.final_state.len() / 2;
    Ok(result.final_state.rows(0, n).into_owned())
}

/// Broyden's rank-one update of a Jacobian from a step taken, `dq`, and the change of the
/// residual over it, `dr`: J ← J + (dr − J dq) dqᵀ / (dqᵀ dq).
fn broyden_update(jacobian: &mut DMatrix<f64>, dq: &DVector<f64>, dr: &DVector<f64>) {
    let denominator = dq.dot(dq);
    if denominator > 0.0 {
        let correction = (dr - &*jacobian * dq) / denominator;
        *jacobian += correction * dq.transpose();
    }
}

fn arc_element(case: &CurvingCase, length_m: f64) -> ElementSpec {
    ElementSpec::Arc {
        length_m,
        radius_m: case.radius_m,
        cant_mm: case.cant_m * 1e3,
        gauge_widening_mm: 0.0,
        rail_inclination_one_in: None,
    }
}

/// Newton's method on the equilibrium.
struct Newton<'a> {
    system: VehicleSystem<'a>,
    /// Mass or inertia of each degree of freedom (to turn accelerations into forces).
    inertia: DVector<f64>,
    /// Scale of the residual: the vehicle weight (N).
    weight: f64,
    state: DVector<f64>,
    rate: DVector<f64>,
    /// Degrees of freedom held at their value (their residual is not solved for).
    frozen: Vec<bool>,
    /// Residual evaluations so far.
    pub evaluations: usize,
    pub iterations: usize,
    pub residual_norm: f64,
    /// The positions with the smallest residual seen, and that residual.
    best: Option<(f64, DVector<f64>)>,
    /// A Jacobian to start the next solve with instead of building one (taken by it).
    initial_jacobian: Option<DMatrix<f64>>,
    /// The Jacobian of the last solve that converged.
    last_jacobian: Option<DMatrix<f64>>,
}

impl<'a> Newton<'a> {
    fn new(
        model: &'a VehicleModel,
        contacts: &'a VehicleContacts,
        track: &'a TrackTable,
        settings: DynamicsSettings,
        station: f64,
    ) -> Result<Self, DynamicsError> {
        let system = VehicleSystem::new(model, contacts, track, settings.clone(), station)?;
        let n = system.layout.positions;
        let mut inertia = DVector::zeros(n);
        for (b, body) in model.bodies.iter().enumerate() {
            let i = system.layout.body_start[b];
            inertia[i] = body.mass_kg;
            inertia[i + 1] = body.inertia.yaw;
            if model.wheelset_of_body(b).is_none() {
                inertia[i + 2] = body.inertia.roll;
            }
        }
        if let (Some(start), Some(flex)) = (system.layout.rail_start, &settings.track_flexibility) {
            for k in 0..2 * model.wheelsets.len() {
                inertia[start + k] = flex.mass_kg;
            }
        }
        Ok(Self {
            weight: model.total_mass_kg() * GRAVITY_MPS2,
            inertia,
            state: DVector::zeros(2 * n),
            rate: DVector::zeros(2 * n),
            frozen: vec![false; n],
            evaluations: 0,
            system,
            iterations: 0,
            residual_norm: f64::INFINITY,
            best: None,
            initial_jacobian: None,
            last_jacobian: None,
        })
    }

    /// Generalised-force residual at positions q (zero rates), written into `out`.
    fn residual(&mut self, q: &DVector<f64>, out: &mut DVector<f64>) -> Result<(), DynamicsError> {
        self.evaluations += 1;
        let n = q.len();
        self.state.rows_mut(0, n).copy_from(q);
        self.state.rows_mut(n, n).fill(0.0);
        self.system.evaluate(0.0, &self.state, &mut self.rate)?;
        for i in 0..n {
            out[i] = if self.frozen[i] {
                0.0
            } else {
                self.rate[n + i] * self.inertia[i]
            };
        }
        Ok(())
    }

    /// Bodies first, then everything: with the wheelsets held centred the suspension's
    /// equilibrium is nearly linear (stiff joints and the chord offsets of long bodies settle
    /// in a few iterations), and the full solve then starts from a geometrically compatible
    /// vehicle. If that full solve fails, a middle stage frees the wheelset yaws with their
    /// lateral positions still held: they yaw into their bogies against the primary yaw
    /// stiffness (a moment of 10⁵ N·m on a tight curve). (Freed together, the flat lateral
    /// direction of independently rotating wheels asks for steps of centimetres that the
    /// wheelset step limit cuts to a sliver of the yaw correction, and Newton stalls.) The
    /// middle stage is the fallback, not the rule: where both paths converge they can reach
    /// different equilibria of a wheel at a tread contact jump, and the direct path is the
    /// one that follows the wheelsets out from the centre.
    fn solve_staged(
        &mut self,
        q: DVector<f64>,
    ) -> Result<(DVector<f64>, SolveStage), DynamicsError> {
        let bodies = self.solve_with_wheelsets_held(q, false);
        if let Ok(q) = self.solve(bodies.clone()) {
            return Ok((q, SolveStage::Centred));
        }
        let best_full = self.best.take();
        let yawed = self.solve_with_wheelsets_held(bodies, true);
        self.keep_better(best_full);
        self.solve(yawed).map(|q| (q, SolveStage::YawHeld))
    }

    /// Keeps `other` as the best iterate if it is better than the current one.
    fn keep_better(&mut self, other: Option<(f64, DVector<f64>)>) {
        if let Some((norm, q)) = other {
            self.offer_best(norm, &q);
        }
    }

    /// Records `q` (scaled residual `norm`) as the best iterate if it beats the current one.
    fn offer_best(&mut self, norm: f64, q: &DVector<f64>) {
        if self.best.as_ref().is_none_or(|(b, _)| norm < *b) {
            self.best = Some((norm, q.clone()));
        }
    }

    /// Solves with every wheelset's lateral position (and, unless `free_yaw`, its yaw) and
    /// any rail mass held; returns the solution, or `q` if that solve fails.
    fn solve_with_wheelsets_held(&mut self, q: DVector<f64>, free_yaw: bool) -> DVector<f64> {
        let model = self.system.model;
        for w in &model.wheelsets {
            let i = self.system.layout.body_start[w.body];
            self.frozen[i] = true;
            self.frozen[i + 1] = !free_yaw;
        }
        if let Some(start) = self.system.layout.rail_start {
            for k in start..start + 2 * model.wheelsets.len() {
                self.frozen[k] = true;
            }
        }
        let solved = self.solve(q.clone()).unwrap_or(q);
        self.frozen.iter_mut().for_each(|f| *f = false);
        // Residuals with frozen degrees of freedom are not the vehicle's: forget their best.
        self.best = None;
        solved
    }

    fn norm(&self, r: &DVector<f64>) -> f64 {
        r.amax() / self.weight
    }

    /// Levenberg–Marquardt's merit: the squared Euclidean norm of the residual over the
    /// weight, smooth where the max-norm has a kink at every change of its largest component.
    fn merit(&self, r: &DVector<f64>) -> f64 {
        r.norm_squared() / (self.weight * self.weight)
    }

    fn solve(&mut self, mut q: DVector<f64>) -> Result<DVector<f64>, DynamicsError> {
        let n = q.len();
        let mut r = DVector::zeros(n);
        let mut trial_r = DVector::zeros(n);
        self.residual(&q, &mut r)?;
        let mut norm = self.norm(&r);
        let given = self.initial_jacobian.take();
        let has_given = given.is_some();
        let mut jacobian = given.unwrap_or_else(|| DMatrix::zeros(n, n));
        let mut fresh = false;
        for iteration in 0..MAX_NEWTON_ITERATIONS {
            self.iterations = iteration;
            self.residual_norm = norm;
            self.offer_best(norm, &q);
            if norm < RESIDUAL_TOLERANCE {
                self.last_jacobian = Some(jacobian);
                return Ok(q);
            }
            if iteration % JACOBIAN_REBUILD_EVERY == 0 && !(iteration == 0 && has_given) {
                self.jacobian(&q, &r, &mut jacobian)?;
                fresh = true;
            }
            let step = match jacobian.clone().lu().solve(&(-&r)) {
                Some(s) if s.iter().all(|v| v.is_finite()) => s,
                _ if !fresh => {
                    self.jacobian(&q, &r, &mut jacobian)?;
                    fresh = true;
                    continue;
                }
                _ => break,
            };
            match self.line_search(&q, &step, norm, &mut trial_r) {
                Some((trial, trial_norm)) => {
                    broyden_update(&mut jacobian, &(&trial - &q), &(&trial_r - &r));
                    q = trial;
                    std::mem::swap(&mut r, &mut trial_r);
                    norm = trial_norm;
                    fresh = false;
                }
                None if !fresh => {
                    // The updated Jacobian no longer points downhill: rebuild it.
                    self.jacobian(&q, &r, &mut jacobian)?;
                    fresh = true;
                }
                None => break,
            }
        }
        if norm >= RESIDUAL_TOLERANCE {
            // Newton stalled (a kink of the contact forces between its iterates): the
            // damped Gauss–Newton steps of Levenberg–Marquardt from the best point.
            if let Some((_, best)) = self.best.clone() {
                q = best;
                self.residual(&q, &mut r)?;
                norm = self.levenberg_marquardt(&mut q, &mut r, &mut jacobian)?;
            }
        }
        self.residual_norm = norm;
        if norm < RESIDUAL_TOLERANCE {
            self.last_jacobian = Some(jacobian);
            return Ok(q);
        }
        Err(DynamicsError::NoEquilibrium {
            iterations: self.iterations,
            residual: norm,
        })
    }

    /// Backtracking from the (limited) full step until the scaled residual norm falls; the
    /// accepted point and its norm, its residual left in `trial_r`. (The max-norm, not the
    /// smooth ‖r‖²: it is exact under mirroring, so a left and a right curve take the same
    /// path to the same branch where two equilibria exist; with ‖r‖², whose sum rounds
    /// differently, a mirrored Manchester coach solve reached the other equilibrium.)
    fn line_search(
        &mut self,
        q: &DVector<f64>,
        step: &DVector<f64>,
        norm: f64,
        trial_r: &mut DVector<f64>,
    ) -> Option<(DVector<f64>, f64)> {
        let mut alpha = self.step_limit(step);
        for _ in 0..20 {
            let trial = q + alpha * step;
            if self.residual(&trial, trial_r).is_ok() && !self.climbed() {
                let trial_norm = self.norm(trial_r);
                if trial_norm < norm {
                    return Some((trial, trial_norm));
                }
            }
            alpha *= 0.5;
        }
        None
    }

    /// Levenberg–Marquardt on the merit from `q` (residual `r`, both updated in place): steps
    /// solving (JᵀJ + λ·diag JᵀJ) Δ = −Jᵀr, limited like Newton's, accepted when the merit
    /// falls (λ ÷ 3) and refused otherwise (λ × 4); a fresh forward-difference Jacobian at
    /// the start and after every refusal streak, Broyden updates in between. Interpolating
    /// between Newton (λ → 0) and steepest descent (λ large), it still descends where a kink
    /// of the contact forces leaves the Newton direction useless. Returns the scaled residual
    /// norm reached.
    fn levenberg_marquardt(
        &mut self,
        q: &mut DVector<f64>,
        r: &mut DVector<f64>,
        jacobian: &mut DMatrix<f64>,
    ) -> Result<f64, DynamicsError> {
        let n = q.len();
        let mut trial_r = DVector::zeros(n);
        self.jacobian(q, r, jacobian)?;
        let (mut fresh, mut lambda) = (true, LM_INITIAL_DAMPING);
        let mut norm = self.norm(r);
        let mut merit = self.merit(r);
        for _ in 0..LM_ITERATIONS {
            if norm < RESIDUAL_TOLERANCE {
                break;
            }
            let jt = jacobian.transpose();
            let mut normal = &jt * &*jacobian;
            let gradient = &jt * &*r;
            for i in 0..n {
                normal[(i, i)] += lambda * normal[(i, i)].max(f64::MIN_POSITIVE);
            }
            let step = normal
                .cholesky()
                .map(|c| -c.solve(&gradient))
                .filter(|s| s.iter().all(|v| v.is_finite()));
            let accepted = step.and_then(|step| {
                let trial = &*q + self.step_limit(&step) * &step;
                let ok = self.residual(&trial, &mut trial_r).is_ok()
                    && !self.climbed()
                    && self.merit(&trial_r) < merit;
                ok.then_some(trial)
            });
            match accepted {
                Some(trial) => {
                    broyden_update(jacobian, &(&trial - &*q), &(&trial_r - &*r));
                    *q = trial;
                    std::mem::swap(r, &mut trial_r);
                    norm = self.norm(r);
                    merit = self.merit(r);
                    self.offer_best(norm, q);
                    lambda = (lambda / 3.0).max(LM_MIN_DAMPING);
                    fresh = false;
                }
                None if lambda < LM_MAX_DAMPING => lambda *= 4.0,
                None if !fresh => {
                    self.jacobian(q, r, jacobian)?;
                    fresh = true;
                    lambda = LM_INITIAL_DAMPING;
                }
                None => break,
            }
        }
        Ok(norm)
    }

    /// Largest fraction of a Newton step that moves no wheelset laterally by more than
    /// [`MAX_WHEELSET_STEP_M`]: the contact forces are strongly non-linear in the wheelset
    /// shift (tread–flange jump, the flange's steepest point), and a long step can jump past
    /// the flange onto the climbing branch of the equilibrium.
    fn step_limit(&self, step: &DVector<f64>) -> f64 {
        let model = self.system.model;
        let mut largest: f64 = 0.0;
        for w in &model.wheelsets {
            largest = largest.max(step[self.system.layout.body_start[w.body]].abs());
        }
        if largest > MAX_WHEELSET_STEP_M {
            MAX_WHEELSET_STEP_M / largest
        } else {
            1.0
        }
    }

    fn jacobian(
        &mut self,
        q: &DVector<f64>,
        r: &DVector<f64>,
        out: &mut DMatrix<f64>,
    ) -> Result<(), DynamicsError> {
        let n = q.len();
        let mut column = DVector::zeros(n);
        let mut shifted = q.clone();
        for j in 0..n {
            if self.frozen[j] {
                out.set_column(
                    j,
                    &DVector::from_fn(n, |i, _| if i == j { 1.0 } else { 0.0 }),
                );
                continue;
            }
            shifted[j] = q[j] + JACOBIAN_STEP;
            if self.residual(&shifted, &mut column).is_ok() {
                column -= r;
            } else {
                // Forward point not admissible (e.g. past the table): backward difference.
                shifted[j] = q[j] - JACOBIAN_STEP;
                self.residual(&shifted, &mut column)?;
                column = r - &column;
            }
            column /= JACOBIAN_STEP;
            out.set_column(j, &column);
            shifted[j] = q[j];
        }
        Ok(())
    }

    /// Whether a wheel of the last evaluation sits past its steepest flange point: such
    /// points are not accepted on the way, so that Newton stays on the rising flange
    /// branch (the physical one; past the steepest point a flange's lateral capacity falls).
    fn climbed(&self) -> bool {
        self.system.wheelsets().iter().enumerate().any(|(w, st)| {
            let table = &self.system.contacts.tables[w];
            Side::BOTH.iter().any(|&side| {
                let k = side.index();
                let wheel = &st.wheels[k];
                table.climb(
                    side,
                    st.input.shift[k],
                    wheel.patches[wheel.primary].point.rolling_radius,
                ) > 0.0
            })
        })
    }

    /// A steady state with a wheel climbed past its steepest flange point is a derailment.
    fn check_climb(&self, case: &CurvingCase) -> Result<(), DynamicsError> {
        let model = self.system.model;
        for (w, st) in self.system.wheelsets().iter().enumerate() {
            let table = &self.system.contacts.tables[w];
            for side in Side::BOTH {
                let k = side.index();
                let wheel = &st.wheels[k];
                let climb = table.climb(
                    side,
                    st.input.shift[k],
                    wheel.patches[wheel.primary].point.rolling_radius,
                );
                if climb > FLANGE_CLIMB_LIMIT_M {
                    let q = wheel.force[2];
                    return Err(DynamicsError::FlangeClimb {
                        distance_m: 0.0,
                        wheelset: w,
                        name: model.bodies[model.wheelsets[w].body].name.clone(),
                        side,
                        climb_mm: climb * 1e3,
                        y_over_q: -side.sign() * wheel.force[1] / q,
                        nadal_limit: nadal(
                            table.climb_onset(side).contact_angle,
                            st.input.friction[k],
                        ),
                    });
                }
            }
        }
        let _ = case;
        Ok(())
    }

    /// The outputs at the solved positions, reached with scaled residual `residual` from the
    /// start `stage`.
    fn solution(
        &mut self,
        case: &CurvingCase,
        q: DVector<f64>,
        residual: f64,
        stage: SolveStage,
    ) -> Result<CurvingSolution, DynamicsError> {
        let n = q.len();
        let mut r = DVector::zeros(n);
        self.residual(&q, &mut r)?;
        let model = self.system.model;
        self.check_climb(case)?;
        let outward = case.radius_m.signum();
        let v = case.speed_mps;
        let wheelsets = self
            .system
            .wheelsets()
            .iter()
            .map(|st| wheelset_output(st, outward))
            .collect();
        let frames = self.system.frames();
        let mut body_centripetal = 0.0;
        for (b, body) in model.bodies.iter().enumerate() {
            body_centripetal -= body.mass_kg * apparent_lateral(&frames[b], v);
        }
        let wheel_lateral: f64 = self
            .system
            .wheelsets()
            .iter()
            .map(|st| st.wheels[0].force[1] + st.wheels[1].force[1])
            .sum();
        let carbody = model
            .bodies
            .iter()
            .position(|b| b.kind == BodyKind::Carbody);
        let carbody_lateral_acc_mps2 = carbody.map_or(0.0, |b| {
            let f = &frames[b];
            -outward * apparent_lateral(f, v) + outward * GRAVITY_MPS2 * f.roll
        });
        let cant_base = self.system.track.cant_base_m();
        let mut contacts = Vec::new();
        for (w, st) in self.system.wheelsets().iter().enumerate() {
            crate::vehicle::record::contact_records(0.0, w, st, &mut contacts);
        }
        Ok(CurvingSolution {
            contacts,
            wheelsets,
            carbody_lateral_acc_mps2,
            cant_deficiency_mm: (cant_base * v * v / (GRAVITY_MPS2 * case.radius_m.abs())
                - case.cant_m)
                * 1e3,
            positions: q,
            iterations: self.iterations,
            residual,
            stage,
            body_centripetal_n: body_centripetal,
            wheel_lateral_n: wheel_lateral,
            jacobian: None,
        })
    }
}

fn wheelset_output(st: &WheelsetState, outward: f64) -> WheelsetCurving {
    let wheels = Side::BOTH
        .iter()
        .map(|&side| {
            let w = &st.wheels[side.index()];
            WheelCurving {
                side,
                y_n: outward * w.force[1],
                q_n: w.force[2],
                tgamma_n: w.tgamma,
                patches: w
                    .patches()
                    .iter()
                    .filter(|p| p.normal_force > 0.0)
                    .map(|p| PatchSummary {
                        y_wheel_mm: p.point.wheel_y * 1e3,
                        y_rail_mm: p.point.rail_y * 1e3,
                        contact_angle_rad: p.point.contact_angle,
                        rolling_radius_mm: p.point.rolling_radius * 1e3,
                        normal_force_n: p.normal_force,
                        a_mm: p.a * 1e3,
                        b_mm: p.b * 1e3,
                        creep_long: p.creepage.longitudinal,
                        creep_lat: p.creepage.lateral,
                        spin_per_m: p.creepage.spin,
                        fx_n: p.forces.fx,
                        fy_n: p.forces.fy,
                        tgamma_n: p.forces.friction_power_per_speed,
                        share: p.share,
                    })
                    .collect(),
            }
        })
        .collect();
    WheelsetCurving {
        lateral_mm: -outward * st.lateral * 1e3,
        attack_rad: -outward * st.yaw,
        wheels,
    }
}
