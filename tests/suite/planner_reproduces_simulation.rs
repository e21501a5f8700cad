//! With every stochastic input fixed, the planner reproduces the deterministic single-section
//! wear simulation (issue 8).
//!
//! The scenario (`tests/data/planner_exact/`) is a ring of three left arcs of R 300 m, 60 mm
//! cant, 60 km/h, run by one Manchester coach with end 1 leading: one friction state, no
//! wear-coefficient spread, a deterministic route, one profile per vehicle
//! (`wheel_positions = "vehicle_mean"`, as the simulation evolves one profile on every
//! wheel) and steps limited by depth only. Its counterpart is the wear module's own evolution
//! driver (`wear::evolve_wheel`, the loop `railwear simulate` runs) on that one curve, with
//! the steady-curving loads of the vehicle (at its type's mean payload) with the evolving
//! profile on every wheel, warm-started from the previous state as the planner's cells are.
//!
//! What the planner adds on top — load cells and shares from the network and a sampled
//! operation, the shared reference trajectory, each sample's distance from its history, the
//! linear reading between steps, the observations per snapshot — must leave the result
//! unchanged. Tolerance 1e-9 m on Sd, Sh, qR and on the depth at every grid point (1/50 000
//! of one step's 0.05 mm): the planner's cell carries the length-weighted mean curvature and
//! speed of the ring's arcs, equal to the section's to within rounding, and the two paths
//! otherwise run the same arithmetic — including the profile continuation of a solve that
//! fails from every start (rewritten here on the public API).
//!
//! The second test does the same with time-domain loads (`loads = { model = "time_domain" }`)
//! against `railwear simulate` itself: a case file on the planner's cell track of that curve,
//! run by the simulate driver (dynamics with irregularities → wear → scaled step → update).

use std::path::{Path, PathBuf};

use railwear::contact::Side;
use railwear::operation::LeadingEnd;
use railwear::planner::engine::{plan, PlanOptions};
use railwear::planner::quasi_static::{
    model_at_mean_payload, CellLoads, CurveCase, QuasiStaticCore,
};
use railwear::planner::record::{
    PlanResult, ProfileGrid, SampleOutcome, SampleOutput, SampleRecord,
};
use railwear::planner::time_domain::{CellTrackLayout, TimeDomainCore};
use railwear::planner::trajectory::CONTINUATION_SUBSTEPS;
use railwear::planner::Shard;
use railwear::profile::io::{read_profile, ReadOptions};
use railwear::profile::measures::wheel_measures;
use railwear::profile::{Profile, ProfileKind};
use railwear::scenario::planner_settings::{LoadModel, TimeDomainSettings};
use railwear::scenario::Scenario;
use railwear::simulate::prepare;
use railwear::vehicle::curving::WarmStart;
use railwear::vehicle::setup::Rails;
use railwear::vehicle::VehicleModel;
use railwear::wear::{
    evolve_wheel, EvolutionError, EvolutionSettings, PairLoads, Smoothing, Snapshot, WearLoad,
    WearLoadProvider,
};

fn root(rel: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(rel)
}

fn read(rel: &str, kind: ProfileKind) -> Profile {
    let options = ReadOptions {
        kind: Some(kind),
        ..Default::default()
    };
    read_profile(&root(rel), options).unwrap().profile
}

/// Steady curving of the coach on the ring's curve with one profile on every wheel: the
/// mean wheel load, and the load of the rail under the outer (right) wheels.
struct SteadyCurve<'a> {
    core: QuasiStaticCore<'a>,
    rails: Rails,
    case: CurveCase,
    axles: usize,
    last: Option<CellLoads>,
    /// The wheel profile the last equilibrium converged on.
    converged_on: Option<Profile>,
}

impl SteadyCurve<'_> {
    /// The planner's profile continuation after a solve that failed from every start: the
    /// last equilibrium followed from the wheel it converged on to `wheel` through
    /// `CONTINUATION_SUBSTEPS` blends, each solved from the last alone, then `wheel`'s own
    /// loads from the last blend (`planner::trajectory`'s order of work, rewritten here on
    /// the public API).
    fn continued(&mut self, wheel: &Profile, warm: &WarmStart) -> Option<CellLoads> {
        let from = self.converged_on.clone()?;
        if &from == wheel {
            return None;
        }
        let wheels = vec![wheel.clone(); 2 * self.axles];
        'substeps: for n in CONTINUATION_SUBSTEPS {
            let mut state = warm.clone();
            for k in 1..n {
                let blend = from.blended(wheel, k as f64 / n as f64).ok()?;
                let blends = vec![blend; 2 * self.axles];
                match self
                    .core
                    .follow_on_geometry(&blends, &self.rails, &self.case, &state)
                {
                    Ok(next) => state = next,
                    Err(_) => continue 'substeps,
                }
            }
            if let Ok(l) = self
                .core
                .loads(&wheels, &self.rails, &self.case, false, Some(&state))
            {
                return Some(l);
            }
        }
        None
    }
}

impl WearLoadProvider for SteadyCurve<'_> {
    fn loads(&mut self, wheel: &Profile, _rail: &Profile) -> Result<PairLoads, EvolutionError> {
        let wheels = vec![wheel.clone(); 2 * self.axles];
        let warm = self.last.as_ref().and_then(|l| l.warm.clone());
        let loads = match self
            .core
            .loads(&wheels, &self.rails, &self.case, false, warm.as_ref())
        {
            Ok(l) => l,
            Err(_) if warm.is_none() => {
                self.core
                    .loads(&wheels, &self.rails, &self.case, true, None)?
            }
            // A stalled warm start: the profile continuation, else the loads of the
            // previous state, as the planner's cells do (the profiles are one step apart).
            Err(_) => match self.continued(wheel, warm.as_ref().expect("a warm start")) {
                Some(l) => l,
                None => {
                    let previous = self
                        .last
                        .clone()
                        .expect("a warm start has a previous state");
                    self.last = Some(previous.clone());
                    return pair_loads(&previous);
                }
            },
        };
        self.converged_on = Some(wheel.clone());
        let out = pair_loads(&loads);
        self.last = Some(loads);
        out
    }
}

/// The mean wheel load and the outer (right) rail's load of a cell.
fn pair_loads(loads: &CellLoads) -> Result<PairLoads, EvolutionError> {
    let weighted: Vec<(&WearLoad, f64)> = loads.wheels.iter().map(|l| (l, 1.0)).collect();
    let wheel = WearLoad::weighted_average(&weighted).ok_or(EvolutionError::NoWear)?;
    let rail = loads.rails[Side::Right.index()].clone();
    Ok(PairLoads { wheel, rail })
}

/// The planner's sample against the simulation's snapshots: Sd, Sh, qR and the depth at every
/// grid point, read at each snapshot's distance by the same linear interpolation.
fn assert_matches(result: &PlanResult, out: &SampleOutput, snapshots: &[Snapshot]) {
    let measures: Vec<_> = snapshots
        .iter()
        .map(|s| wheel_measures(&s.profile).unwrap())
        .collect();
    let locate = |x: f64| {
        let i = snapshots
            .partition_point(|s| s.amount <= x)
            .saturating_sub(1);
        let f = (x - snapshots[i].amount) / (snapshots[i + 1].amount - snapshots[i].amount);
        (i, f)
    };
    let mut worst = 0.0_f64;
    for m in &out.wheel_measures {
        let (i, f) = locate(m.distance_since_turning_m);
        let (a, b) = (&measures[i], &measures[i + 1]);
        for (planner, direct) in [
            (m.sd_m, lerp(a.flange_thickness, b.flange_thickness, f)),
            (m.sh_m, lerp(a.flange_height, b.flange_height, f)),
            (m.qr_m, lerp(a.qr, b.qr, f)),
        ] {
            worst = worst.max((planner - direct).abs());
        }
    }
    assert!(worst < 1e-9, "measures differ by {worst:e} m");
    let last = out
        .wheel_measures
        .iter()
        .map(|m| m.sd_m)
        .fold(f64::INFINITY, f64::min);
    assert!(
        last < measures[0].flange_thickness - 1e-5,
        "the flange must wear: Sd {last} m"
    );

    // Depth at every grid point of every wheel class and snapshot.
    let mut worst_depth = 0.0_f64;
    let mut compared = 0;
    for obs in &out.wheel_profiles {
        let grid: &ProfileGrid = &result.layout.wheel_classes[obs.class].grid;
        let distance = out
            .wheel_measures
            .iter()
            .find(|m| {
                m.vehicle == obs.vehicle && m.class == obs.class && m.snapshot == obs.snapshot
            })
            .unwrap()
            .distance_since_turning_m;
        let (i, f) = locate(distance);
        let a = grid.depths_of(&snapshots[i].profile);
        let b = grid.depths_of(&snapshots[i + 1].profile);
        for (k, d) in obs.depth_m.iter().enumerate() {
            worst_depth = worst_depth.max((d - lerp(a[k], b[k], f)).abs());
            compared += 1;
        }
    }
    assert!(compared > 0);
    eprintln!(
        "planner against the simulation: {} steps, measures within {worst:e} m, \
         {compared} depths within {worst_depth:e} m",
        snapshots.len() - 1
    );
    assert!(worst_depth < 1e-9, "depths differ by {worst_depth:e} m");
}

/// The scenario's one sample on one thread.
fn plan_one_sample(scenario: &Scenario) -> PlanResult {
    let options = PlanOptions {
        samples: 1,
        seed: 11,
        threads: Some(1),
        shard: Shard::WHOLE,
        max_minutes: None,
        progress: Default::default(),
    };
    plan(scenario, &options).unwrap()
}

fn done(record: &SampleRecord) -> &SampleOutput {
    match &record.outcome {
        SampleOutcome::Done(o) => o,
        SampleOutcome::Failed(f) => panic!("the sample failed: {f:?}"),
    }
}

/// The ring's vehicle and profiles as the planner starts from them: the coach at its type's
/// mean payload (the planner's load state), the bundled rail on both sides at the ring's
/// gauge, and the new wheel resampled to the update's node count.
struct Ring {
    model: VehicleModel,
    rail: Profile,
    wheel: Profile,
    rails: Rails,
}

impl Ring {
    fn of(scenario: &Scenario) -> Self {
        let empty = VehicleModel::load(&root("fleets/vehicles/manchester.toml")).unwrap();
        let model = model_at_mean_payload(&empty, &scenario.fleet.vehicle_types[0]).unwrap();
        let rail = read("networks/rails/uic60_1in40.csv", ProfileKind::Rail);
        let wheel = read("fleets/wheels/s1002.csv", ProfileKind::Wheel)
            .resampled(scenario.planner.wheel_nodes)
            .unwrap();
        let rails = Rails {
            profiles: [rail.clone(), rail.clone()],
            gauge_m: scenario.network.section(0).geometry.nominal_gauge_m(),
            inclination: Rails::standard().inclination,
        };
        Ring {
            model,
            rail,
            wheel,
            rails,
        }
    }
}

/// The ring's curve with end 1 leading and μ 0.35 (`track_section`: whose irregularities a
/// time-domain run sees).
fn ring_case(track_section: Option<usize>) -> CurveCase {
    CurveCase {
        radius_m: 300.0,
        cant_m: 0.060,
        speed_mps: 60.0 / 3.6,
        leading: LeadingEnd::One,
        friction: [0.35; 2],
        lubrication: Default::default(),
        track_section,
        payload_state: 0,
    }
}

fn lerp(a: f64, b: f64, f: f64) -> f64 {
    a + (b - a) * f
}

#[test]
fn the_planner_reproduces_the_single_section_simulation_with_inputs_fixed() {
    let scenario = Scenario::load(&root("tests/data/planner_exact/scenario.toml")).unwrap();
    let result = plan_one_sample(&scenario);
    let record = &result.records[0];
    assert_eq!(record.inputs.wear_factor, 1.0);
    let out = done(record);

    // The deterministic simulation of the ring's curve.
    let Ring {
        model,
        rail,
        wheel,
        rails,
    } = Ring::of(&scenario);
    let mut provider = SteadyCurve {
        core: QuasiStaticCore::new(&model, scenario.planner.wear_law),
        rails,
        case: ring_case(None),
        axles: model.wheelsets.len(),
        last: None,
        converged_on: None,
    };
    let snapshots = evolve_past_the_planner(&mut provider, &wheel, &rail, &scenario, out, 2000e3);
    assert!(snapshots.len() > 5, "{} steps only", snapshots.len());
    assert_matches(&result, out, &snapshots);
}

/// The evolution driver on `provider` beyond the planner's last reading (so that no step of
/// the compared range is cut short by the end of the run), after checking the coach ran
/// more than `least_m`.
fn evolve_past_the_planner(
    provider: &mut dyn WearLoadProvider,
    wheel: &Profile,
    rail: &Profile,
    scenario: &Scenario,
    out: &SampleOutput,
    least_m: f64,
) -> Vec<Snapshot> {
    let reached = out
        .wheel_measures
        .iter()
        .map(|m| m.distance_since_turning_m)
        .fold(0.0, f64::max);
    assert!(reached > least_m, "the coach ran {} km", reached / 1e3);
    let settings = &scenario.planner;
    let evolution = EvolutionSettings {
        step: settings.step,
        step_depth: settings.step_depth,
        smoothing: Smoothing::default(),
        wheel_nodes: settings.wheel_nodes,
        rail_nodes: settings.rail_nodes,
        max_steps: 10_000,
    };
    evolve_wheel(provider, wheel, rail, 2.0 * reached, &evolution).unwrap()
}

/// The time-domain core of one cell with one profile on every wheel, as [`SteadyCurve`].
struct CellRun<'a> {
    core: TimeDomainCore<'a>,
    rails: Rails,
    case: CurveCase,
    axles: usize,
}

impl WearLoadProvider for CellRun<'_> {
    fn loads(&mut self, wheel: &Profile, _rail: &Profile) -> Result<PairLoads, EvolutionError> {
        let wheels = vec![wheel.clone(); 2 * self.axles];
        let loads = self
            .core
            .loads_on_geometry(&wheels, &wheels, &self.rails, &self.case)?;
        let weighted: Vec<(&WearLoad, f64)> = loads.wheels.iter().map(|l| (l, 1.0)).collect();
        let wheel = WearLoad::weighted_average(&weighted).ok_or(EvolutionError::NoWear)?;
        let rail = loads.rails[Side::Right.index()].clone();
        Ok(PairLoads { wheel, rail })
    }
}

/// The same with time-domain loads (`loads = { model = "time_domain" }`), in two parts.
///
/// 1. The planner against the wear module's evolution driver with the time-domain core of
///    the ring's cell as its provider (irregularities: realisation 0 of the ring's first
///    section, the cell's main section): the planner's machinery leaves the core's result
///    unchanged, to the quasi-static test's 1e-9 m.
/// 2. That core against `railwear simulate`'s own provider: a case file on the planner's
///    cell track (written as a section file), with the same vehicle (at the mean payload),
///    rails, friction, irregularity model and seed (a case's realisation is stream
///    (seed, 0, 0), the cell's (seed, section 0, realisation 0)), wear window and sample step.
///    The simulation sums its wheel load over the vehicle's wheels in one pass, the core per
///    wheel and then over the wheels: the same terms in another order, so the loads agree to
///    1e-12 of their peak (rounding). The evolution is not compared bit for bit across the
///    two: a time-domain run's adaptive step control turns a rounding difference in a profile
///    into differences at its tolerance (rtol 1e-4), which then accumulate over the steps.
#[test]
fn with_time_domain_loads_the_planner_reproduces_railwear_simulate() {
    let scenario =
        Scenario::load(&root("tests/data/planner_exact_dynamics/scenario.toml")).unwrap();
    let result = plan_one_sample(&scenario);
    let record = &result.records[0];
    assert_eq!(record.inputs.irregularity_realisation, Some(0));
    let out = done(record);
    let settings = &scenario.planner;
    let LoadModel::TimeDomain(td) = settings.loads else {
        panic!("the scenario has time-domain loads")
    };
    let Ring {
        model,
        rail,
        wheel,
        rails,
    } = Ring::of(&scenario);
    let gauge_m = rails.gauge_m;
    let case = ring_case(Some(0));
    let core = || {
        TimeDomainCore::new(
            &model,
            settings.wear_law,
            td,
            &scenario.network,
            scenario.run.seed,
            0,
        )
    };

    // 1. The planner against the evolution driver on the core.
    let mut provider = CellRun {
        core: core(),
        rails: rails.clone(),
        case,
        axles: model.wheelsets.len(),
    };
    let snapshots = evolve_past_the_planner(&mut provider, &wheel, &rail, &scenario, out, 500e3);
    assert!(snapshots.len() > 3, "{} steps only", snapshots.len());
    assert_matches(&result, out, &snapshots);

    // 2. The core against simulate's provider on the same cell track.
    let case_file = write_cell_case(&scenario, &td, &model, gauge_m);
    let mut prepared = prepare(&case_file).unwrap();
    assert_eq!(prepared.spec.wear.law, settings.wear_law);
    prepared.vehicle = model.clone();
    let simulated = prepared.provider().loads(&wheel, &rail).unwrap();
    let planned = provider.loads(&wheel, &rail).unwrap();
    for (what, a, b) in [
        ("wheel", &simulated.wheel, &planned.wheel),
        ("outer rail", &simulated.rail, &planned.rail),
    ] {
        let peak = a.max_depth();
        assert!(peak > 0.0, "{what}: no wear");
        let worst = a
            .depth
            .iter()
            .zip(&b.depth)
            .map(|(x, y)| (x - y).abs())
            .fold(0.0, f64::max);
        eprintln!(
            "{what} load: simulate and the planner's core within {:e} of the peak",
            worst / peak
        );
        assert!(
            worst <= 1e-12 * peak,
            "{what} loads differ by {worst:e} (peak {peak:e})"
        );
    }
    let _ = std::fs::remove_dir_all(case_file.parent().unwrap());
}

/// A `railwear simulate` case file on the planner's cell track of the ring's curve.
fn write_cell_case(
    scenario: &Scenario,
    td: &TimeDomainSettings,
    model: &VehicleModel,
    gauge_m: f64,
) -> PathBuf {
    let layout = CellTrackLayout::new(model, td);
    let dir = std::env::temp_dir().join(format!("railwear-td-exact-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let section = format!(
        "name = \"cell track\"\nnominal_gauge_mm = {}\n\
         [[element]]\nkind = \"straight\"\nlength_m = {}\n\
         [[element]]\nkind = \"transition\"\nlength_m = {}\n\
         [[element]]\nkind = \"arc\"\nlength_m = {}\nradius_m = 300.0\ncant_mm = 60.0\n",
        gauge_m * 1e3,
        td.lead_in_m,
        td.transition_m,
        layout.arc_m,
    );
    std::fs::write(dir.join("section.toml"), section).unwrap();
    let case = format!(
        "name = \"ring curve\"\nvehicle = {:?}\nsection = \"section.toml\"\nspeed_kmh = 60.0\n\
         rail = {:?}\nwheel = {:?}\n\
         [[friction]]\nhigh_rail = 0.35\nlow_rail = 0.35\nweight = 1.0\n\
         [irregularities]\nmodel = \"german-low\"\nseed = {}\n\
         [wear]\nlaw = {{ law = \"tgamma\" }}\nwindow_m = [{}, {}]\nsample_step_m = {}\n\
         [run]\nmode = \"wheel\"\nwheel_km = 1000.0\n",
        root("fleets/vehicles/manchester.toml")
            .display()
            .to_string(),
        root("networks/rails/uic60_1in40.csv").display().to_string(),
        root("fleets/wheels/s1002.csv").display().to_string(),
        scenario.run.seed,
        layout.window_m.0,
        layout.window_m.1,
        td.sample_step_m,
    );
    let file = dir.join("case.toml");
    std::fs::write(&file, case).unwrap();
    file
}
