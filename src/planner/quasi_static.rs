//! The planner's deterministic core for one load cell: steady curving of a vehicle with its
//! current wheel profiles on its current rails (Newton on the equilibrium,
//! [`crate::vehicle::curving`]) → the loaded patches → strip wear of each patch by the law
//! (FASTSIM under the Hertzian bound, as `railwear simulate`) → wear loads: each wheel's
//! depth per metre run and each rail's depth per axle passage (seed 000 eq. 4–6 for a run
//! whose every sample is the same steady state).
//!
//! The vehicle carries its type's mean payload ([`model_at_mean_payload`]), or one of the
//! payload states of its load-factor distribution ([`payload_states`]), each a load cell of
//! its own with its probability in the cell's share.
//!
//! Wheel order is the fleet's (axle 1 side a, axle 1 side b, axle 2 …). The vehicle model's
//! wheelset 0 is the front one when end 1 leads; with end 2 leading the same model runs
//! with the axles in reverse order and side b on the left of travel (a fore–aft symmetric
//! vehicle, as bidirectional trams are; stated in the planner's summary).

use std::borrow::Cow;

use crate::contact::Side;
use crate::fleet::VehicleType;
use crate::operation::LeadingEnd;
use crate::planner::record::ConvergedByStage;
use crate::profile::Profile;
use crate::simulate::{
    seizure_pressure_of, wear_fastsim_options, LocalPatchModel, PatchPlace, PatchWear,
    PressureDiagnostics,
};
use crate::vehicle::curving::{follow_equilibrium, steady_curving_from, CurvingCase, WarmStart};
use crate::vehicle::setup::{vehicle_contacts, Rails, TableCache};
use crate::vehicle::{DynamicsSettings, VehicleModel};
use crate::wear::accumulate::{PlacedPatch, RunAccumulator};
use crate::wear::{EvolutionError, LoadBasis, Lubrication, WearGrid, WearLaw, WearLoad};

/// Half range of the planner's contact tables (m): ±12 mm, the contact module's default
/// range (issue 3), instead of the dynamics' ±20 mm. A steady state keeps each wheelset
/// within its flange contact (≈ 6–7 mm for S1002 on 1435 mm gauge, see `railwear curving`);
/// the rows inside the range are those of the wider table, so the loads agree within the
/// equilibrium's tolerance (`tests/suite/planner_tables.rs`), and
/// building 241 instead of 401 nodes cuts the table time of every wear step by 40 %. A
/// wheelset pushed beyond it has climbed its flange and is an error.
pub const PLANNER_TABLE_HALF_RANGE_M: f64 = 0.012;

/// The vehicle model of a fleet type at its mean payload ([`VehicleType::mean_payload_kg`]),
/// the load state of the planner's wear loads: the dynamics file describes the empty
/// vehicle, and the wear of a tram or coach in service is that of its passengers' load too.
/// (One mean state, not a sampled one: a payload per sample would multiply the reference
/// trajectories, and the operation's payload draws average out over a day's runs.)
pub fn model_at_mean_payload(
    model: &VehicleModel,
    vehicle_type: &VehicleType,
) -> Result<VehicleModel, String> {
    let payload = vehicle_type.mean_payload_kg();
    model.with_payload(payload).ok_or_else(|| {
        format!(
            "vehicle type {}: cannot add its mean payload of {payload:.0} kg to the model \
             (no carbody mass)",
            vehicle_type.id
        )
    })
}

/// Draws of the load-factor distribution the payload states are cut from (4096: the states'
/// conditional means then carry a sampling error of ≈ σ/√(4096/n), below 0.5 % of the rated
/// payload for n ≤ 9 and any load factor in [0, 1]).
const PAYLOAD_STATE_DRAWS: usize = 4096;
/// Seed of those draws: a fixed stream, so the states are the same in every run and shard.
const PAYLOAD_STATE_SEED: u64 = 0x7061_796c_6f61_6473; // "payloads"

/// `n` payload states of a vehicle type, (payload kg, probability): the load-factor
/// distribution cut into `n` bins of equal probability, each state the conditional mean of
/// its bin (the quantisation that keeps the mean and minimises the squared error for a given
/// n, Lloyd's condition on the bin means). `n = 1` is the mean payload exactly
/// ([`VehicleType::mean_payload_kg`]). The planner weights the states' wear loads by their
/// probabilities: the expected wear over the payload spread instead of the wear at the
/// expected payload (wear is not linear in the axle load).
pub fn payload_states(vehicle_type: &VehicleType, n: usize) -> Vec<(f64, f64)> {
    if n <= 1 {
        return vec![(vehicle_type.mean_payload_kg(), 1.0)];
    }
    use rand::SeedableRng;
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(PAYLOAD_STATE_SEED);
    let load = &vehicle_type.payload.load_factor;
    let mut draws: Vec<f64> = (0..PAYLOAD_STATE_DRAWS)
        .map(|_| load.sample(&mut rng))
        .collect();
    draws.sort_by(f64::total_cmp);
    let per_bin = PAYLOAD_STATE_DRAWS / n;
    (0..n)
        .map(|k| {
            let end = if k + 1 == n {
                PAYLOAD_STATE_DRAWS
            } else {
                (k + 1) * per_bin
            };
            let bin = &draws[k * per_bin..end];
            let mean_factor = bin.iter().sum::<f64>() / bin.len() as f64;
            (
                vehicle_type.payload.max_payload_kg * mean_factor,
                bin.len() as f64 / PAYLOAD_STATE_DRAWS as f64,
            )
        })
        .collect()
}

/// The vehicle model of a fleet type at each of its `n` payload states, with the states'
/// probabilities.
pub fn models_at_payload_states(
    model: &VehicleModel,
    vehicle_type: &VehicleType,
    n: usize,
) -> Result<Vec<(VehicleModel, f64)>, String> {
    payload_states(vehicle_type, n)
        .into_iter()
        .map(|(kg, p)| {
            model.with_payload(kg).map(|m| (m, p)).ok_or_else(|| {
                format!(
                    "vehicle type {}: cannot add a payload of {kg:.0} kg to the model \
                     (no carbody mass)",
                    vehicle_type.id
                )
            })
        })
        .collect()
}

/// A cell's vehicle: the model at the case's payload state with the geometry profiles on its
/// wheels (fleet order, the case's leading end), the case's dynamics settings (speed,
/// friction per rail) and the contact tables.
pub(crate) struct CellVehicle {
    pub model: VehicleModel,
    pub settings: DynamicsSettings,
    pub contacts: crate::vehicle::VehicleContacts,
}

/// [`CellVehicle`] of `case` (shared by the steady-curving and the time-domain core), the
/// wheels placed in `frame` (`rails` and `case` are already in it).
pub(crate) fn cell_vehicle(
    models: &[VehicleModel],
    (wheels, geometry): (&[Profile], &[Profile]),
    rails: &Rails,
    case: &CurveCase,
    frame: SolveFrame,
    cache: &mut TableCache,
) -> Result<CellVehicle, EvolutionError> {
    let base = models.get(case.payload_state).ok_or_else(|| {
        EvolutionError::Provider(format!("no payload state {}", case.payload_state))
    })?;
    let axles = base.wheelsets.len();
    if wheels.len() != 2 * axles || geometry.len() != wheels.len() {
        return Err(EvolutionError::Provider(format!(
            "the vehicle model has {axles} wheelsets but the fleet gives {} wheels",
            wheels.len()
        )));
    }
    let mut model = base.clone();
    for (p, ws) in model.wheelsets.iter_mut().enumerate() {
        for side in Side::BOTH {
            let w = fleet_wheel(axles, p, frame.physical(side), case.leading);
            ws.profiles[side.index()] = geometry[w].clone();
        }
    }
    let mut settings = DynamicsSettings::new(case.speed_mps, case.friction[0]);
    settings.friction = case.friction;
    let contacts = vehicle_contacts(&model, rails, settings.material, cache)
        .map_err(|e| EvolutionError::Provider(e.to_string()))?;
    Ok(CellVehicle {
        model,
        settings,
        contacts,
    })
}

/// Wear loads of one cell.
#[derive(Debug, Clone, PartialEq)]
pub struct CellLoads {
    /// Per fleet wheel: depth per metre run on its profile's nodes.
    pub wheels: Vec<WearLoad>,
    /// Left and right of travel: mean depth per axle passage on the rail's nodes.
    pub rails: [WearLoad; 2],
    /// The equilibrium (a warm start for the next state of the same cell), in the frame the
    /// cell is solved in ([`SolveFrame`]: a right curve's is its mirror image's); `None` for
    /// a cell taken as unworn.
    pub warm: Option<WarmStart>,
    /// The patches' seizure share and high-pressure count (issue 15), volumes per metre run.
    pub pressure: PressureDiagnostics,
}

impl CellLoads {
    /// No wear on any wheel or rail (on their current nodes).
    pub fn zero(wheels: &[Profile], rails: &Rails) -> Self {
        CellLoads {
            wheels: wheels
                .iter()
                .map(|w| WearLoad::zero(LoadBasis::PerMetreRun, w.len()))
                .collect(),
            rails: [
                WearLoad::zero(LoadBasis::PerAxlePassage, rails.profiles[0].len()),
                WearLoad::zero(LoadBasis::PerAxlePassage, rails.profiles[1].len()),
            ],
            warm: None,
            pressure: PressureDiagnostics::default(),
        }
    }
}

/// Mean node spacing of a profile (m): a patch whose width 2b is below two of them is
/// narrower than the profile's nodes resolve (issue 15's narrow-patch count).
pub fn mean_node_spacing(profile: &Profile) -> f64 {
    profile.total_length() / (profile.len().max(2) - 1) as f64
}

/// One steady-curving situation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CurveCase {
    /// Signed radius relative to travel (> 0 left), m.
    pub radius_m: f64,
    pub cant_m: f64,
    pub speed_mps: f64,
    pub leading: LeadingEnd,
    /// Coefficient of friction on the rails left and right of travel.
    pub friction: [f64; 2],
    /// The wear law's lubrication on the rails left and right of travel
    /// ([`crate::wear::WearLaw::on_rail`]; from the network's rails).
    pub lubrication: [Lubrication; 2],
    /// Network section whose track irregularities a time-domain run of the cell sees
    /// ([`crate::planner::time_domain`]); `None`: ideal track. Steady curving ignores it.
    pub track_section: Option<usize>,
    /// Index of the payload state (the core's vehicle models, [`payload_states`]).
    pub payload_state: usize,
}

impl CurveCase {
    /// The mirror image of this case: the curve turned the other way, the rails' friction
    /// and lubrication swapped side for side (cant is the outer rail's raise and follows the
    /// radius's sign).
    pub fn mirrored(&self) -> Self {
        let mut out = *self;
        out.radius_m = -self.radius_m;
        out.friction.swap(0, 1);
        out.lubrication.swap(0, 1);
        out
    }

    /// The circular curve of the steady-curving solve.
    pub fn curving(&self) -> CurvingCase {
        CurvingCase {
            radius_m: self.radius_m,
            cant_m: self.cant_m,
            speed_mps: self.speed_mps,
        }
    }
}

/// The steady-curving wear evaluator of one vehicle type (tables cached across calls).
#[derive(Debug)]
pub struct QuasiStaticCore<'a> {
    /// The vehicle at each payload state ([`CurveCase::payload_state`] indexes it).
    pub models: &'a [VehicleModel],
    pub law: WearLaw,
    pub cache: TableCache,
    /// Largest equilibrium residual accepted so far.
    pub worst_residual: f64,
    /// Solves that converged, by stage.
    pub converged: ConvergedByStage,
    /// Whether every payload state of the vehicle is mirror-symmetric, so that right curves
    /// are solved as their mirror image ([`SolveFrame`]).
    mirror_right_curves: bool,
    patch: PatchWear,
}

/// Fleet wheel index of model wheelset `p`, side `side` (left/right of travel).
pub fn fleet_wheel(axles: usize, p: usize, side: Side, leading: LeadingEnd) -> usize {
    let (axle, side_a) = match leading {
        LeadingEnd::One => (p, side == Side::Left),
        LeadingEnd::Two => (axles - 1 - p, side == Side::Right),
    };
    2 * axle + usize::from(!side_a)
}

/// The frame a cell is solved in (issue 15). A right curve of a mirror-symmetric vehicle
/// ([`VehicleModel::is_mirror_symmetric`]) is solved as its mirror image — the left curve
/// with the wheels and rails swapped side for side — and its loads are mapped back: then a
/// right curve and the left curve it mirrors are one computation, so they take the same
/// equilibrium branch and give the same loads to the last bit, where two separately solved
/// mirror images agree only to the solver's tolerance and may part at a contact jump
/// (measured on the reproduction ring: 4.5 % of the Sd loss, `tests/suite/planner_mirror.rs`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SolveFrame {
    /// The cell as given.
    AsGiven,
    /// The cell's mirror image: the solve's left is the right of travel.
    Mirrored,
}

impl SolveFrame {
    /// The side of travel of what stands on `side` in the solve.
    pub fn physical(self, side: Side) -> Side {
        match (self, side) {
            (SolveFrame::AsGiven, s) => s,
            (SolveFrame::Mirrored, Side::Left) => Side::Right,
            (SolveFrame::Mirrored, Side::Right) => Side::Left,
        }
    }

    /// `case` and `rails` in this frame (the rails cloned only when mirrored).
    fn place<'r>(self, case: &CurveCase, rails: &'r Rails) -> (CurveCase, Cow<'r, Rails>) {
        match self {
            SolveFrame::AsGiven => (*case, Cow::Borrowed(rails)),
            SolveFrame::Mirrored => {
                let mut rails = rails.clone();
                rails.profiles.swap(0, 1);
                (case.mirrored(), Cow::Owned(rails))
            }
        }
    }
}

impl<'a> QuasiStaticCore<'a> {
    /// One payload state: `model`.
    pub fn new(model: &'a VehicleModel, law: WearLaw) -> Self {
        Self::with_payload_states(std::slice::from_ref(model), law)
    }

    /// The vehicle at several payload states.
    pub fn with_payload_states(models: &'a [VehicleModel], law: WearLaw) -> Self {
        Self {
            models,
            law,
            cache: TableCache::with_half_range(PLANNER_TABLE_HALF_RANGE_M),
            worst_residual: 0.0,
            converged: ConvergedByStage::default(),
            mirror_right_curves: models.iter().all(VehicleModel::is_mirror_symmetric),
            patch: PatchWear::new(),
        }
    }

    /// This core solving right curves as given instead of as their mirror images: for
    /// comparing the two (`tests/suite/planner_mirror_frame.rs`); the planner never does.
    pub fn solving_right_curves_as_given(mut self) -> Self {
        self.mirror_right_curves = false;
        self
    }

    /// The frame `case` is solved in, the case in that frame and the vehicle on the rails
    /// placed in it ([`SolveFrame`], [`cell_vehicle`]); the wheels in fleet order.
    fn framed_vehicle(
        &mut self,
        wheels: (&[Profile], &[Profile]),
        rails: &Rails,
        case: &CurveCase,
    ) -> Result<(SolveFrame, CurveCase, CellVehicle), EvolutionError> {
        let frame = self.frame_of(case);
        let (case, rails) = frame.place(case, rails);
        let vehicle = cell_vehicle(self.models, wheels, &rails, &case, frame, &mut self.cache)?;
        Ok((frame, case, vehicle))
    }

    /// The frame `case` is solved in ([`SolveFrame`]).
    pub fn frame_of(&self, case: &CurveCase) -> SolveFrame {
        if self.mirror_right_curves && case.radius_m < 0.0 {
            SolveFrame::Mirrored
        } else {
            SolveFrame::AsGiven
        }
    }

    /// Loads of the vehicle with `wheels` (fleet order) on `rails` (left/right of travel).
    ///
    /// `allow_settling`: when Newton stalls from every other start, retry from a time-domain
    /// run into the curve (0.5–100 s for a tram, measured on the default forecast); callers
    /// that can reuse the loads of the previous state of the same cell pass `false`.
    pub fn loads(
        &mut self,
        wheels: &[Profile],
        rails: &Rails,
        case: &CurveCase,
        allow_settling: bool,
        start: Option<&WarmStart>,
    ) -> Result<CellLoads, EvolutionError> {
        self.loads_on_geometry(wheels, wheels, rails, case, allow_settling, start)
    }

    /// The equilibrium on the contact geometry of `geometry` (fleet order) and `rails`,
    /// reached by Newton from `start` alone ([`follow_equilibrium`]): one step of a
    /// continuation along the wear. No wear is computed and the solve is not counted among
    /// the cell solves (it is an intermediate state, not a load).
    pub fn follow_on_geometry(
        &mut self,
        geometry: &[Profile],
        rails: &Rails,
        case: &CurveCase,
        start: &WarmStart,
    ) -> Result<WarmStart, EvolutionError> {
        let (_, case, vehicle) = self.framed_vehicle((geometry, geometry), rails, case)?;
        let CellVehicle {
            model,
            settings,
            contacts,
        } = vehicle;
        let curve = case.curving();
        follow_equilibrium(&model, &contacts, &curve, &settings, start)
            .map(|s| s.warm_start())
            .map_err(|e| EvolutionError::Provider(e.to_string()))
    }

    /// [`Self::loads`] with the contact geometry of `geometry` (fleet order) and the wear
    /// placed on the nodes of `wheels`: a wheel trajectory keeps a wheelset's contact table
    /// while its profiles have moved by less than a fraction of the step's depth limit
    /// ([`crate::planner::trajectory`]). Patch positions are arc lengths on the geometry
    /// profile, which differ from those on the current one by less than that depth.
    pub fn loads_on_geometry(
        &mut self,
        wheels: &[Profile],
        geometry: &[Profile],
        rails: &Rails,
        case: &CurveCase,
        allow_settling: bool,
        start: Option<&WarmStart>,
    ) -> Result<CellLoads, EvolutionError> {
        let (frame, case, vehicle) = self.framed_vehicle((wheels, geometry), rails, case)?;
        let case = &case;
        let CellVehicle {
            model,
            settings,
            contacts,
        } = vehicle;
        let axles = model.wheelsets.len();
        let provider_err = |e: &dyn std::fmt::Display| EvolutionError::Provider(e.to_string());
        let curve = case.curving();
        let solution =
            steady_curving_from(&model, &contacts, &curve, &settings, allow_settling, start)
                .map_err(|e| provider_err(&e))?;
        self.worst_residual = self.worst_residual.max(solution.residual);
        self.converged.add(solution.stage);
        let wheel_grids: Vec<WearGrid> = wheels.iter().map(WearGrid::new).collect();
        let rail_grids = [
            WearGrid::new(&rails.profiles[0]),
            WearGrid::new(&rails.profiles[1]),
        ];
        let mut out = CellLoads::zero(wheels, rails);
        out.warm = Some(solution.warm_start());
        let local = LocalPatchModel::Fastsim(wear_fastsim_options());
        for p in 0..axles {
            // `side` is the solve's; `rail` the side of travel of what stands there.
            for side in Side::BOTH {
                let rail = frame.physical(side).index();
                let w = fleet_wheel(axles, p, frame.physical(side), case.leading);
                let mut acc = RunAccumulator::new(&wheel_grids[w], &rail_grids[rail]);
                // A steady state: one metre of running stands for every metre.
                acc.add_distance(1.0);
                let patches = solution
                    .contacts
                    .iter()
                    .filter(|r| r.wheelset == p && r.side == Some(side));
                let law = self.law.on_rail(case.lubrication[side.index()]);
                let place = PatchPlace {
                    seizure_pressure: seizure_pressure_of(&law),
                    tracked_node_spacing: Some(mean_node_spacing(&rails.profiles[rail])),
                };
                for r in patches {
                    self.patch.compute(&law, &local, settings.material, r)?;
                    out.pressure.add_patch(&self.patch, r, r.share, place);
                    acc.add_patch(&PlacedPatch {
                        strips: &self.patch.strips,
                        s_wheel: r.s_wheel_m,
                        s_rail: r.s_rail_m,
                        sign: side.sign(),
                        rolling_radius: r.rolling_radius_m,
                        distance_step: r.share,
                    });
                }
                let (wheel, rail_load) = acc.finish().ok_or(EvolutionError::NoWear)?;
                out.wheels[w] = wheel;
                out.rails[rail].add_scaled(&rail_load, 1.0 / axles as f64);
            }
        }
        Ok(out)
    }
}
