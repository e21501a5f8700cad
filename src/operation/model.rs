//! The operation model resolved against a network and a fleet: routes as traversal lists,
//! the semi-Markov kernel over the line routes, the initial or entry distribution, and the
//! daily service pattern with its depot moves.
//!
//! States: the kernel's states are the routes that have a row in `[operation.transition]`
//! (the line routes). Depot moves (`pull_out`, `pull_in`) are routes outside the chain: a
//! vehicle starting a service period runs the pull-out route, enters the chain by the entry
//! distribution, and when its period is over runs on until it ends a route at the start of a
//! pull-in route, which takes it back to the depot.
//!
//! Roster: vehicle k has rank (k + day) mod N on each day (N vehicles; the rank rotates so
//! that every vehicle runs every duty); a vehicle of rank r is in service during hour h iff
//! r < vehicles_in_service[h]. Its service periods are the runs of consecutive such hours.

use std::collections::{BTreeMap, HashMap, VecDeque};

use petgraph::graph::NodeIndex;

use super::distribution::Sojourn;
use super::error::OperationError;
use super::kernel::{cumulative_row, SemiMarkovKernel};
use crate::fleet::operation_spec::{OperationSpec, ServiceSpec, TransitionSpec};
use crate::network::{Network, Traversal};

/// Seconds per hour and per day.
pub use crate::units::{DAY_S, HOUR_S};

/// A route: a node path run as a sequence of section traversals.
#[derive(Debug, Clone)]
pub struct Route {
    pub id: String,
    pub traversals: Vec<Traversal>,
    pub start: NodeIndex,
    pub end: NodeIndex,
    pub length_m: f64,
    /// Nominal running time at line speed, s.
    pub running_time_s: f64,
    /// Nominal time from the route start to the start of each traversal, s.
    pub offsets_s: Vec<f64>,
    pub sojourn: Sojourn,
}

/// The daily service pattern.
#[derive(Debug, Clone)]
pub struct Service {
    /// Vehicles in service in each hour of the day.
    pub vehicles_in_service: [u32; 24],
    /// Route index of the pull-out.
    pub pull_out: usize,
    /// Cumulative entry distribution over kernel states.
    pub entry: Vec<f64>,
    /// For each node, the pull-in route starting there, if any.
    pub pull_in_at: HashMap<NodeIndex, usize>,
}

/// A service period of one vehicle on one day, s from the horizon start.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ServicePeriod {
    pub start_s: f64,
    pub end_s: f64,
}

/// A resolved operation model.
#[derive(Debug, Clone)]
pub struct OperationModel {
    pub routes: Vec<Route>,
    pub kernel: SemiMarkovKernel,
    /// Route index of each kernel state.
    pub state_routes: Vec<usize>,
    /// Cumulative initial distribution over kernel states (used without a service pattern).
    pub initial: Option<Vec<f64>>,
    pub service: Option<Service>,
    /// Vehicles the roster rotates over.
    pub fleet_size: usize,
}

const KEY: &str = "operation";

impl OperationModel {
    /// Resolves the `[operation]` table of a fleet of `fleet_size` vehicles on `network`.
    pub fn resolve(
        spec: &OperationSpec,
        network: &Network,
        fleet_size: usize,
    ) -> Result<Self, OperationError> {
        let routes = resolve_routes(spec, network)?;
        let route_index: HashMap<&str, usize> = routes
            .iter()
            .enumerate()
            .map(|(i, r)| (r.id.as_str(), i))
            .collect();
        let known = || {
            routes
                .iter()
                .map(|r| r.id.as_str())
                .collect::<Vec<_>>()
                .join(", ")
        };
        let lookup = |key: &str, id: &str| {
            route_index
                .get(id)
                .copied()
                .ok_or_else(|| OperationError::UnknownRoute {
                    key: key.to_string(),
                    id: id.to_string(),
                    known: known(),
                })
        };
        if spec.transition.is_empty() {
            return Err(OperationError::Invalid {
                key: format!("{KEY}.transition"),
                message: "give at least one row of the transition matrix".into(),
            });
        }
        let mut state_routes = Vec::new();
        for id in spec.transition.keys() {
            state_routes.push(lookup(&format!("{KEY}.transition.{id}"), id)?);
        }
        let state_of: HashMap<usize, usize> = state_routes
            .iter()
            .enumerate()
            .map(|(s, &r)| (r, s))
            .collect();
        let n = state_routes.len();
        let mut p = vec![vec![0.0; n]; n];
        let mut overrides = vec![vec![None; n]; n];
        for (i, (from_id, row)) in spec.transition.iter().enumerate() {
            for (to_id, entry) in row {
                let key = format!("{KEY}.transition.{from_id}.{to_id}");
                let to_route = lookup(&key, to_id)?;
                let j = *state_of
                    .get(&to_route)
                    .ok_or_else(|| OperationError::Invalid {
                        key: key.clone(),
                        message: format!(
                            "route \"{to_id}\" has no row in [{KEY}.transition]; every \
                        state the chain can reach needs one"
                        ),
                    })?;
                let (value, sojourn) = match entry {
                    TransitionSpec::Probability(v) => (*v, None),
                    TransitionSpec::WithSojourn { p, sojourn } => (
                        *p,
                        Some(Sojourn::from_spec(sojourn, &format!("{key}.sojourn"))?),
                    ),
                };
                p[i][j] = value;
                overrides[i][j] = sojourn;
                let (from, to) = (&routes[state_routes[i]], &routes[to_route]);
                if value > 0.0 && from.end != to.start {
                    return Err(OperationError::Disconnected {
                        key,
                        from: from.id.clone(),
                        from_end: network.node(from.end).id.clone(),
                        to: to.id.clone(),
                        to_start: network.node(to.start).id.clone(),
                    });
                }
            }
        }
        let row_names: Vec<String> = spec.transition.keys().cloned().collect();
        let sojourn = state_routes
            .iter()
            .map(|&r| routes[r].sojourn.clone())
            .collect();
        let kernel = SemiMarkovKernel::new(p, sojourn, overrides, &|i| {
            format!(
                "{KEY}.transition.{}",
                row_names.get(i).map_or("?", String::as_str)
            )
        })?;
        let distribution =
            |key: &str, table: &BTreeMap<String, f64>| -> Result<Vec<f64>, OperationError> {
                state_distribution(key, table, &lookup, &state_of, n)
            };
        let initial = spec
            .initial
            .as_ref()
            .map(|t| distribution(&format!("{KEY}.initial"), t))
            .transpose()?;
        let service = spec
            .service
            .as_ref()
            .map(|s| {
                resolve_service(
                    s,
                    &routes,
                    &state_routes,
                    &lookup,
                    &distribution,
                    network,
                    fleet_size,
                )
            })
            .transpose()?;
        if service.is_none() && initial.is_none() {
            return Err(OperationError::Invalid {
                key: KEY.into(),
                message: "give [operation.service] or an `initial` distribution of the first route"
                    .into(),
            });
        }
        let model = OperationModel {
            routes,
            kernel,
            state_routes,
            initial,
            service,
            fleet_size,
        };
        model.check_pull_in_reachable()?;
        Ok(model)
    }

    /// Line route runs per day in the stationary regime: the vehicle-time in service per day
    /// (Σ_h vehicles_in_service[h] hours, or the whole fleet all day without a service
    /// pattern) over the mean time per step Σ_i π_i m_i. Overruns after a service period and
    /// depot moves are neglected.
    pub fn steps_per_day(&self) -> Result<f64, OperationError> {
        let pi = self.kernel.stationary()?;
        let mean_step_s: f64 = pi
            .iter()
            .enumerate()
            .map(|(i, p)| p * self.kernel.mean_sojourn_s(i))
            .sum();
        let vehicle_s = match &self.service {
            Some(s) => s
                .vehicles_in_service
                .iter()
                .map(|&n| f64::from(n) * HOUR_S)
                .sum(),
            None => self.fleet_size as f64 * DAY_S,
        };
        Ok(vehicle_s / mean_step_s)
    }

    /// Expected vehicle passes per day per section and direction in the stationary regime:
    /// steps per day × Σ_i π_i × (traversals of route i). Depot moves are not included.
    pub fn expected_passes_per_day(
        &self,
        network: &Network,
    ) -> Result<Vec<[f64; 2]>, OperationError> {
        let steps = self.steps_per_day()?;
        let pi: Vec<f64> = self
            .kernel
            .stationary()?
            .iter()
            .map(|p| p * steps)
            .collect();
        let mut passes = vec![[0.0; 2]; network.sections().len()];
        for (s, weight) in pi.iter().enumerate() {
            for t in &self.state_route(s).traversals {
                let d = usize::from(t.direction == crate::network::Direction::Reverse);
                passes[t.section][d] += weight;
            }
        }
        Ok(passes)
    }

    /// The route of kernel state `s`.
    pub fn state_route(&self, s: usize) -> &Route {
        &self.routes[self.state_routes[s]]
    }

    /// Whether operation is random: a row of P with several successors, a random sojourn, or
    /// a random first state.
    pub fn is_stochastic(&self) -> bool {
        let several = |c: &Vec<f64>| support_size(c) > 1;
        let random_depot = self.service.as_ref().is_some_and(|s| {
            several(&s.entry)
                || !self.routes[s.pull_out].sojourn.is_deterministic()
                || s.pull_in_at
                    .values()
                    .any(|&r| !self.routes[r].sojourn.is_deterministic())
        });
        !self.kernel.is_deterministic()
            || self.initial.as_ref().is_some_and(several)
            || random_depot
    }

    /// The service periods of vehicle `k` on `day` (empty without a service pattern).
    pub fn service_periods(&self, k: usize, day: u64) -> Vec<ServicePeriod> {
        let Some(service) = &self.service else {
            return Vec::new();
        };
        let n = self.fleet_size.max(1) as u64;
        let rank = ((k as u64 + day) % n) as u32;
        let day_start = day as f64 * DAY_S;
        let mut periods = Vec::new();
        let mut open: Option<usize> = None;
        for h in 0..=24 {
            let active = h < 24 && rank < service.vehicles_in_service[h];
            match (active, open) {
                (true, None) => open = Some(h),
                (false, Some(start)) => {
                    periods.push(ServicePeriod {
                        start_s: day_start + start as f64 * HOUR_S,
                        end_s: day_start + h as f64 * HOUR_S,
                    });
                    open = None;
                }
                _ => {}
            }
        }
        periods
    }

    /// Every kernel state must lead, with positive probability, to a route ending at the start
    /// of a pull-in route (else a vehicle could never return to the depot).
    fn check_pull_in_reachable(&self) -> Result<(), OperationError> {
        let Some(service) = &self.service else {
            return Ok(());
        };
        let n = self.kernel.states();
        let exits: Vec<bool> = (0..n)
            .map(|s| service.pull_in_at.contains_key(&self.state_route(s).end))
            .collect();
        for start in 0..n {
            let mut seen = vec![false; n];
            let mut queue = VecDeque::from([start]);
            seen[start] = true;
            let mut found = false;
            while let Some(s) = queue.pop_front() {
                if exits[s] {
                    found = true;
                    break;
                }
                for (j, seen_j) in seen.iter_mut().enumerate() {
                    if self.kernel.p(s, j) > 0.0 && !*seen_j {
                        *seen_j = true;
                        queue.push_back(j);
                    }
                }
            }
            if !found {
                return Err(OperationError::Invalid {
                    key: format!("{KEY}.service.pull_in"),
                    message: format!(
                        "from route \"{}\" the chain never reaches the start of a pull-in route",
                        self.state_route(start).id
                    ),
                });
            }
        }
        Ok(())
    }
}

/// Number of outcomes with positive probability in a cumulative distribution.
fn support_size(cumulative: &[f64]) -> usize {
    let mut previous = 0.0;
    cumulative
        .iter()
        .filter(|&&c| {
            let positive = c > previous;
            previous = c;
            positive
        })
        .count()
}

fn resolve_routes(spec: &OperationSpec, network: &Network) -> Result<Vec<Route>, OperationError> {
    if spec.routes.is_empty() {
        return Err(OperationError::Invalid {
            key: format!("{KEY}.route"),
            message: "give at least one [[operation.route]]".into(),
        });
    }
    let mut routes: Vec<Route> = Vec::with_capacity(spec.routes.len());
    for (i, r) in spec.routes.iter().enumerate() {
        let key = format!("{KEY}.route[{i}]");
        if routes.iter().any(|x| x.id == r.id) {
            return Err(OperationError::DuplicateRoute {
                key: format!("{key}.id"),
                id: r.id.clone(),
            });
        }
        let traversals = network.route(&r.nodes, &format!("{key}.nodes"))?;
        let mut offsets_s = Vec::with_capacity(traversals.len());
        let mut time = 0.0;
        let mut length_m = 0.0;
        for t in &traversals {
            offsets_s.push(time);
            let section = network.section(t.section);
            time += section.running_time_s(t.direction);
            length_m += section.length_m();
        }
        routes.push(Route {
            id: r.id.clone(),
            start: network.ends(traversals[0]).0,
            end: network.ends(traversals[traversals.len() - 1]).1,
            traversals,
            length_m,
            running_time_s: time,
            offsets_s,
            sojourn: Sojourn::from_spec(&r.sojourn, &format!("{key}.sojourn"))?,
        });
    }
    Ok(routes)
}

/// A `{ route = probability }` table as a cumulative distribution over kernel states.
fn state_distribution(
    key: &str,
    table: &BTreeMap<String, f64>,
    lookup: &dyn Fn(&str, &str) -> Result<usize, OperationError>,
    state_of: &HashMap<usize, usize>,
    n: usize,
) -> Result<Vec<f64>, OperationError> {
    let mut p = vec![0.0; n];
    for (id, &v) in table {
        let entry_key = format!("{key}.{id}");
        let route = lookup(&entry_key, id)?;
        let s = *state_of
            .get(&route)
            .ok_or_else(|| OperationError::Invalid {
                key: entry_key.clone(),
                message: format!(
                    "route \"{id}\" is not a state of the chain (it has no row in \
                [{KEY}.transition])"
                ),
            })?;
        if !(0.0..=1.0).contains(&v) {
            return Err(OperationError::Value {
                key: entry_key,
                value: v,
                reason: "a probability must lie in [0, 1]".into(),
            });
        }
        p[s] = v;
    }
    let sum: f64 = p.iter().sum();
    if (sum - 1.0).abs() > super::kernel::ROW_SUM_TOLERANCE {
        return Err(OperationError::RowSum {
            key: key.to_string(),
            sum,
        });
    }
    Ok(cumulative_row(&p))
}

type Distribution<'a> =
    dyn Fn(&str, &BTreeMap<String, f64>) -> Result<Vec<f64>, OperationError> + 'a;

fn resolve_service(
    s: &ServiceSpec,
    routes: &[Route],
    state_routes: &[usize],
    lookup: &dyn Fn(&str, &str) -> Result<usize, OperationError>,
    distribution: &Distribution,
    network: &Network,
    fleet_size: usize,
) -> Result<Service, OperationError> {
    let key = format!("{KEY}.service");
    let hours: [u32; 24] = s
        .vehicles_in_service
        .clone()
        .try_into()
        .map_err(|v: Vec<u32>| OperationError::Invalid {
            key: format!("{key}.vehicles_in_service"),
            message: format!("give 24 values (hours 0–23), found {}", v.len()),
        })?;
    if let Some((h, &most)) = hours
        .iter()
        .enumerate()
        .find(|(_, &v)| v as usize > fleet_size)
    {
        return Err(OperationError::Value {
            key: format!("{key}.vehicles_in_service[{h}]"),
            value: f64::from(most),
            reason: format!("more vehicles in service than the fleet's {fleet_size}"),
        });
    }
    let pull_out = lookup(&format!("{key}.pull_out"), &s.pull_out)?;
    if state_routes.contains(&pull_out) {
        return Err(OperationError::Invalid {
            key: format!("{key}.pull_out"),
            message:
                "the pull-out route is a depot move, not a state of the chain: remove its row \
                from the transition matrix"
                    .into(),
        });
    }
    let entry = distribution(&format!("{key}.entry"), &s.entry)?;
    let depot = routes[pull_out].start;
    for (state, c) in entry.iter().enumerate() {
        let previous = if state == 0 { 0.0 } else { entry[state - 1] };
        let route = &routes[state_routes[state]];
        if c - previous > 0.0 && route.start != routes[pull_out].end {
            return Err(OperationError::Disconnected {
                key: format!("{key}.entry.{}", route.id),
                from: routes[pull_out].id.clone(),
                from_end: network.node(routes[pull_out].end).id.clone(),
                to: route.id.clone(),
                to_start: network.node(route.start).id.clone(),
            });
        }
    }
    let mut pull_in_at = HashMap::new();
    for (i, id) in s.pull_in.iter().enumerate() {
        let ikey = format!("{key}.pull_in[{i}]");
        let r = lookup(&ikey, id)?;
        if routes[r].end != depot {
            return Err(OperationError::Invalid {
                key: ikey,
                message: format!(
                    "pull-in route \"{id}\" ends at \"{}\", not at the depot \"{}\" where the \
                        pull-out starts",
                    network.node(routes[r].end).id,
                    network.node(depot).id
                ),
            });
        }
        if pull_in_at.insert(routes[r].start, r).is_some() {
            return Err(OperationError::Invalid {
                key: ikey,
                message: "two pull-in routes start at the same node".into(),
            });
        }
    }
    if pull_in_at.is_empty() {
        return Err(OperationError::Invalid {
            key: format!("{key}.pull_in"),
            message: "give at least one pull-in route".into(),
        });
    }
    Ok(Service {
        vehicles_in_service: hours,
        pull_out,
        entry,
        pull_in_at,
    })
}
