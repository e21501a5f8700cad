//! Operation histories: per vehicle over a horizon, the routes run (with their sojourns and
//! payload) and the sections run (direction, track, leading end, start time, payload).
//!
//! Reproducibility: vehicle k of Monte Carlo sample m draws from its own ChaCha8 stream
//! ([`operation_rng`]), so a history depends only on (seed, sample, vehicle) — not on thread
//! count or the order vehicles are sampled in. [`sample_fleet`] runs vehicles on rayon and
//! collects them in vehicle order.
//!
//! Timing inside a route: traversal k starts at the route start plus its nominal offset
//! (running at line speed), compressed uniformly when the sampled sojourn is shorter than the
//! nominal running time; the rest of a longer sojourn is the layover at the route's end.
//!
//! Orientation: a vehicle starts with end 1 leading. A bidirectional vehicle changes its
//! leading end when it runs back over the section it has just run (a reversal at a stub
//! terminus or in a depot); a unidirectional one keeps it (it turns on loops). Side a of the
//! vehicle is on the left of the direction of travel when end 1 leads.
//!
//! Payload: drawn once per line route run from the vehicle type's load factor; depot moves
//! run empty.

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;

use super::error::OperationError;
use super::kernel::draw_index;
use super::model::{OperationModel, DAY_S};
use crate::fleet::{Fleet, VehicleType};
use crate::network::Direction;

/// Most routes a vehicle may run after its service period before reaching a pull-in route;
/// a model that needs more is (almost surely) one whose chain avoids the pull-in nodes.
const MAX_ROUTES_TO_PULL_IN: usize = 10_000;

/// The RNG of one vehicle's operation history in one Monte Carlo sample: ChaCha8 keyed by
/// the master seed mixed with a purpose tag, stream (sample, vehicle).
pub fn operation_rng(seed: u64, sample: u32, vehicle: u32) -> ChaCha8Rng {
    /// "oper-hst" in ASCII: the purpose tag of operation-history streams.
    const PURPOSE: u64 = 0x6f70_6572_2d68_7374;
    let mut rng = ChaCha8Rng::seed_from_u64(seed ^ PURPOSE);
    rng.set_stream((u64::from(sample) << 32) | u64::from(vehicle));
    rng
}

/// Which end of the vehicle leads.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum LeadingEnd {
    One,
    Two,
}

impl LeadingEnd {
    pub fn number(self) -> u8 {
        match self {
            LeadingEnd::One => 1,
            LeadingEnd::Two => 2,
        }
    }

    fn flipped(self) -> Self {
        match self {
            LeadingEnd::One => LeadingEnd::Two,
            LeadingEnd::Two => LeadingEnd::One,
        }
    }
}

/// What a route run was.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum VisitKind {
    PullOut,
    /// A state of the semi-Markov chain.
    Line,
    PullIn,
}

impl VisitKind {
    pub fn name(self) -> &'static str {
        match self {
            VisitKind::PullOut => "pull_out",
            VisitKind::Line => "line",
            VisitKind::PullIn => "pull_in",
        }
    }
}

/// One route run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RouteVisit {
    /// Index into [`OperationModel::routes`].
    pub route: u32,
    /// Kernel state (line routes only).
    pub state: Option<u32>,
    pub kind: VisitKind,
    pub start_s: f64,
    pub sojourn_s: f64,
    pub payload_kg: f32,
}

/// One section run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SectionRun {
    pub start_s: f64,
    pub section: u32,
    pub direction: Direction,
    pub leading_end: LeadingEnd,
    pub payload_kg: f32,
    /// Index into the history's `visits`.
    pub visit: u32,
}

/// Everything one vehicle ran over the horizon.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct VehicleHistory {
    pub vehicle: usize,
    pub visits: Vec<RouteVisit>,
    pub runs: Vec<SectionRun>,
}

/// Settings of a sampling run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SampleSettings {
    pub seed: u64,
    /// Monte Carlo sample index.
    pub sample: u32,
    pub horizon_days: u64,
}

impl SampleSettings {
    pub fn horizon_s(&self) -> f64 {
        self.horizon_days as f64 * DAY_S
    }
}

/// Samples the histories of every vehicle of the fleet, in vehicle order (rayon inside).
pub fn sample_fleet(
    fleet: &Fleet,
    model: &OperationModel,
    settings: SampleSettings,
) -> Result<Vec<VehicleHistory>, OperationError> {
    (0..fleet.vehicles.len())
        .into_par_iter()
        .map(|k| sample_vehicle(fleet, model, settings, k))
        .collect()
}

/// Samples one vehicle's history.
pub fn sample_vehicle(
    fleet: &Fleet,
    model: &OperationModel,
    settings: SampleSettings,
    k: usize,
) -> Result<VehicleHistory, OperationError> {
    let vehicle = &fleet.vehicles[k];
    let mut sampler = Sampler {
        model,
        vehicle_type: &fleet.vehicle_types[vehicle.vehicle_type],
        rng: operation_rng(settings.seed, settings.sample, k as u32),
        horizon_s: settings.horizon_s(),
        history: VehicleHistory {
            vehicle: k,
            ..VehicleHistory::default()
        },
        leading: LeadingEnd::One,
        last: None,
    };
    match &model.service {
        None => sampler.run_all_day()?,
        Some(_) => {
            let mut free_s = 0.0;
            for day in 0..settings.horizon_days {
                for period in model.service_periods(k, day) {
                    free_s = sampler.run_period(
                        period.start_s.max(free_s),
                        period.end_s,
                        &vehicle.id,
                        day,
                    )?;
                }
            }
        }
    }
    Ok(sampler.history)
}

struct Sampler<'a> {
    model: &'a OperationModel,
    vehicle_type: &'a VehicleType,
    rng: ChaCha8Rng,
    horizon_s: f64,
    history: VehicleHistory,
    leading: LeadingEnd,
    last: Option<(u32, Direction)>,
}

impl Sampler<'_> {
    /// No service pattern: the chain runs from t = 0 to the horizon.
    fn run_all_day(&mut self) -> Result<(), OperationError> {
        let initial = self
            .model
            .initial
            .as_ref()
            .expect("resolve requires `initial` without a service");
        let mut state = draw_index(initial, &mut self.rng);
        let mut t = 0.0;
        while t < self.horizon_s {
            let (next, sojourn) = self.model.kernel.step(state, &mut self.rng);
            self.line_visit(state, t, sojourn);
            t += sojourn;
            state = next;
        }
        Ok(())
    }

    /// One service period from `start_s` to `end_s`; returns when the vehicle is back.
    fn run_period(
        &mut self,
        start_s: f64,
        end_s: f64,
        id: &str,
        day: u64,
    ) -> Result<f64, OperationError> {
        if start_s >= end_s || start_s >= self.horizon_s {
            return Ok(start_s);
        }
        let service = self.model.service.as_ref().expect("called with a service");
        let mut t = start_s;
        let pull_out = service.pull_out;
        let sojourn = self.model.routes[pull_out].sojourn.sample(&mut self.rng);
        self.depot_visit(pull_out, VisitKind::PullOut, t, sojourn);
        t += sojourn;
        let mut state = draw_index(&service.entry, &mut self.rng);
        let mut after_end = 0;
        loop {
            let (next, sojourn) = self.model.kernel.step(state, &mut self.rng);
            self.line_visit(state, t, sojourn);
            t += sojourn;
            if t >= end_s || t >= self.horizon_s {
                if let Some(&pull_in) = service.pull_in_at.get(&self.model.state_route(state).end) {
                    let sojourn = self.model.routes[pull_in].sojourn.sample(&mut self.rng);
                    self.depot_visit(pull_in, VisitKind::PullIn, t, sojourn);
                    return Ok(t + sojourn);
                }
                after_end += 1;
                if after_end > MAX_ROUTES_TO_PULL_IN {
                    return Err(OperationError::NoPullIn {
                        vehicle: id.to_string(),
                        steps: MAX_ROUTES_TO_PULL_IN,
                        day,
                    });
                }
            }
            state = next;
        }
    }

    fn line_visit(&mut self, state: usize, start_s: f64, sojourn_s: f64) {
        let payload = &self.vehicle_type.payload;
        let payload_kg =
            (payload.max_payload_kg * payload.load_factor.sample(&mut self.rng)) as f32;
        let route = self.model.state_routes[state];
        self.visit(
            route,
            Some(state as u32),
            VisitKind::Line,
            start_s,
            sojourn_s,
            payload_kg,
        );
    }

    fn depot_visit(&mut self, route: usize, kind: VisitKind, start_s: f64, sojourn_s: f64) {
        self.visit(route, None, kind, start_s, sojourn_s, 0.0);
    }

    fn visit(
        &mut self,
        route_index: usize,
        state: Option<u32>,
        kind: VisitKind,
        start_s: f64,
        sojourn_s: f64,
        payload_kg: f32,
    ) {
        if start_s >= self.horizon_s {
            return;
        }
        let visit = self.history.visits.len() as u32;
        self.history.visits.push(RouteVisit {
            route: route_index as u32,
            state,
            kind,
            start_s,
            sojourn_s,
            payload_kg,
        });
        let route = &self.model.routes[route_index];
        let pace = (sojourn_s / route.running_time_s).min(1.0);
        for (t, offset) in route.traversals.iter().zip(&route.offsets_s) {
            let run_start = start_s + offset * pace;
            let section = t.section as u32;
            if self.vehicle_type.bidirectional
                && self.last == Some((section, t.direction.opposite()))
            {
                self.leading = self.leading.flipped();
            }
            self.last = Some((section, t.direction));
            if run_start >= self.horizon_s {
                continue;
            }
            self.history.runs.push(SectionRun {
                start_s: run_start,
                section,
                direction: t.direction,
                leading_end: self.leading,
                payload_kg,
                visit,
            });
        }
    }
}
