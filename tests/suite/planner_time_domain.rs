//! The planner's time-domain loads (`[planner] loads = { model = "time_domain" }`) on the
//! reproduction ring's cell (R 300 m, 60 mm cant, 60 km/h, Manchester coach at its mean
//! payload, new S1002 on UIC60 1:40, German low-disturbance irregularities):
//!
//! * on ideal track a time-domain run settles on the arc, so its loads are those of the
//!   steady-curving solve of the same cell (an independent solution: Newton on the
//!   equilibrium against time integration into the curve);
//! * the realisation index is an input of the loads (different realisations give different
//!   loads, the same one the same bytes), so it must be, and is, a key of the cache;
//! * samples draw the realisations uniformly, and the forecast does not depend on the
//!   thread count;
//! * on ideal straight track the left and right wheels wear alike, and far less than in the
//!   curve;
//! * a bad `loads` table is rejected by name.

use crate::common;

use std::path::{Path, PathBuf};

use railwear::operation::LeadingEnd;
use railwear::planner::engine::{plan, PlanOptions};
use railwear::planner::quasi_static::{model_at_mean_payload, CurveCase, QuasiStaticCore};
use railwear::planner::record::SampleOutcome;
use railwear::planner::sample::draw_realisation;
use railwear::planner::time_domain::TimeDomainCore;
use railwear::planner::Shard;
use railwear::profile::{Profile, ProfileKind};
use railwear::scenario::planner_settings::{LoadModel, TimeDomainSettings};
use railwear::scenario::Scenario;
use railwear::vehicle::setup::Rails;
use railwear::vehicle::VehicleModel;
use railwear::wear::{StepStrategy, WearLoad};

fn root(rel: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(rel)
}

fn read(rel: &str, kind: ProfileKind) -> Profile {
    common::read_repo_profile(rel, kind)
}

fn scenario() -> Scenario {
    Scenario::load(&root("tests/data/planner_exact_dynamics/scenario.toml")).unwrap()
}

struct Cell {
    scenario: Scenario,
    model: VehicleModel,
    wheels: Vec<Profile>,
    rails: Rails,
}

impl Cell {
    fn new() -> Self {
        let scenario = scenario();
        let empty = VehicleModel::load(&root("fleets/vehicles/manchester.toml")).unwrap();
        let model = model_at_mean_payload(&empty, &scenario.fleet.vehicle_types[0]).unwrap();
        let wheel = read("fleets/wheels/s1002.csv", ProfileKind::Wheel);
        let rail = read("networks/rails/uic60_1in40.csv", ProfileKind::Rail);
        Cell {
            wheels: vec![wheel; 2 * model.wheelsets.len()],
            rails: Rails {
                profiles: [rail.clone(), rail],
                gauge_m: 1.435,
                inclination: Rails::standard().inclination,
            },
            model,
            scenario,
        }
    }

    fn case(track_section: Option<usize>) -> CurveCase {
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

    fn settings(&self) -> TimeDomainSettings {
        match self.scenario.planner.loads {
            LoadModel::TimeDomain(t) => t,
            LoadModel::QuasiStatic => panic!("a time-domain scenario"),
        }
    }

    /// Wheel loads of every wheel under realisation `r` (`None`: ideal track).
    fn time_domain(&self, realisation: Option<u32>) -> Vec<WearLoad> {
        self.time_domain_on(Self::case(None), realisation)
    }

    /// [`Self::time_domain`] on the curve of `case`.
    fn time_domain_on(&self, mut case: CurveCase, realisation: Option<u32>) -> Vec<WearLoad> {
        let mut core = TimeDomainCore::new(
            &self.model,
            self.scenario.planner.wear_law,
            self.settings(),
            &self.scenario.network,
            self.scenario.run.seed,
            realisation.unwrap_or(0),
        );
        case.track_section = realisation.map(|_| 0);
        core.loads_on_geometry(&self.wheels, &self.wheels, &self.rails, &case)
            .unwrap()
            .wheels
    }

    fn quasi_static(&self) -> Vec<WearLoad> {
        let mut core = QuasiStaticCore::new(&self.model, self.scenario.planner.wear_law);
        core.loads(&self.wheels, &self.rails, &Self::case(None), true, None)
            .unwrap()
            .wheels
    }
}

/// Worn area per metre run of a wheel load (m² per m; depth × node spacing summed).
fn area(load: &WearLoad, profile: &Profile) -> f64 {
    let s = profile.arc_length();
    load.depth
        .iter()
        .enumerate()
        .map(|(i, d)| {
            let lo = s[i.saturating_sub(1)];
            let hi = s[(i + 1).min(s.len() - 1)];
            d * 0.5 * (hi - lo)
        })
        .sum()
}

/// Relative difference of two sets of loads: Σ|a − b| over Σ|a|, all wheels and nodes.
fn relative_difference(a: &[WearLoad], b: &[WearLoad]) -> f64 {
    let (mut diff, mut total) = (0.0, 0.0);
    for (x, y) in a.iter().zip(b) {
        for (p, q) in x.depth.iter().zip(&y.depth) {
            diff += (p - q).abs();
            total += p.abs();
        }
    }
    diff / total
}

/// On ideal track the time-domain run has settled on the arc 20 m after the whole coach
/// entered it: each wheel's worn area per metre agrees with the steady-curving solve. Tolerance
/// 5 % of the largest wheel's area: the time integration holds positions to 1 µm (rtol 1e-4,
/// `vehicle::run`) and the equilibrium to 1e-8 of the weight (`RESIDUAL_TOLERANCE`); anything above
/// 5 % would be a different steady state (a missing force, a wrong sign of cant or hand).
#[test]
fn on_ideal_track_the_time_domain_loads_are_the_steady_curving_loads() {
    let cell = Cell::new();
    let dynamic = cell.time_domain(None);
    let steady = cell.quasi_static();
    let areas = |loads: &[WearLoad]| -> Vec<f64> {
        loads
            .iter()
            .zip(&cell.wheels)
            .map(|(l, p)| area(l, p))
            .collect()
    };
    let (a, b) = (areas(&dynamic), areas(&steady));
    let largest = b.iter().copied().fold(0.0, f64::max);
    assert!(largest > 0.0, "the curve must wear the wheels");
    for (w, (x, y)) in a.iter().zip(&b).enumerate() {
        eprintln!("wheel {w}: time domain {x:.4e}, steady curving {y:.4e} m²/m");
        assert!(
            (x - y).abs() <= 0.05 * largest,
            "wheel {w}: time domain {x:e} against steady curving {y:e} m²/m"
        );
    }
}

/// The straight cell (infinite radius, no cant). On ideal track the centred coach stays
/// centred and its left and right wheels wear alike (mirror symmetry, to 1e-9 of the peak:
/// the integration's tolerance on a state that stays at rest); the wear there is the
/// T-gamma law's mild regime under the rolling-resistance torque's longitudinal creepage.
/// With the irregularities the symmetry goes. Against the R 300 m curve a straight's wear is
/// small (below a tenth: no flange contact on German low-disturbance track).
#[test]
fn straight_track_wears_symmetrically_and_far_less_than_a_curve() {
    let cell = Cell::new();
    let straight = CurveCase {
        radius_m: f64::INFINITY,
        cant_m: 0.0,
        ..Cell::case(None)
    };
    let total = |loads: &[WearLoad]| -> f64 {
        loads
            .iter()
            .zip(&cell.wheels)
            .map(|(l, p)| area(l, p))
            .sum()
    };
    // Largest difference between the two wheels of an axle, relative to the peak depth.
    let asymmetry = |loads: &[WearLoad]| -> f64 {
        let peak = loads.iter().map(WearLoad::max_depth).fold(0.0, f64::max);
        loads
            .chunks(2)
            .flat_map(|axle| axle[0].depth.iter().zip(&axle[1].depth))
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max)
            / peak
    };
    let ideal = cell.time_domain_on(straight, None);
    let irregular = cell.time_domain_on(straight, Some(0));
    let curve = total(&cell.time_domain(Some(0)));
    let (ideal_area, irregular_area) = (total(&ideal), total(&irregular));
    eprintln!(
        "worn area per metre: straight ideal {ideal_area:e}, irregular {irregular_area:e}, \
         curve {curve:e} m²/m; left–right asymmetry {:e} ideal, {:e} irregular",
        asymmetry(&ideal),
        asymmetry(&irregular)
    );
    assert!(
        asymmetry(&ideal) < 1e-9,
        "ideal straight track is symmetric"
    );
    assert!(asymmetry(&irregular) > 1e-3, "irregular track is not");
    for a in [ideal_area, irregular_area] {
        assert!(
            a > 0.0 && a < 0.1 * curve,
            "straight {a:e} against curve {curve:e}"
        );
    }
}

/// Two realisations give loads that differ by more than 1 % (German low-disturbance track,
/// ≈ 2 mm RMS alignment: enough to move the contact band); the same realisation in a fresh
/// core gives the same bytes, and ideal track differs from both.
#[test]
fn the_irregularity_realisation_is_an_input_of_the_loads() {
    let cell = Cell::new();
    let first = cell.time_domain(Some(0));
    let again = cell.time_domain(Some(0));
    let second = cell.time_domain(Some(1));
    let ideal = cell.time_domain(None);
    assert_eq!(first, again, "one realisation, one result");
    let between = relative_difference(&first, &second);
    let from_ideal = relative_difference(&first, &ideal);
    eprintln!("realisations 0 and 1 differ by {between:.3}, realisation 0 and ideal track by {from_ideal:.3}");
    assert!(between > 0.01, "realisations differ by {between}");
    assert!(
        from_ideal > 0.01,
        "irregular and ideal track differ by {from_ideal}"
    );
}

/// Realisation draws are uniform: 4000 samples over 4 realisations, each within 3 % of a
/// quarter (the binomial standard deviation is 0.7 %, so 3 % is over four of them).
#[test]
fn samples_draw_the_realisations_uniformly() {
    let loads = LoadModel::TimeDomain(TimeDomainSettings::default());
    let mut counts = [0usize; 4];
    for sample in 0..4000 {
        counts[draw_realisation(5, sample, &loads).unwrap() as usize] += 1;
    }
    for c in counts {
        let share = c as f64 / 4000.0;
        assert!((share - 0.25).abs() < 0.03, "{counts:?}");
    }
    assert_eq!(draw_realisation(5, 0, &LoadModel::QuasiStatic), None);
}

/// Four samples over two realisations, 1 and 2 threads: the same records (inputs, measures,
/// profiles), bit for bit; and the realisation alone makes samples differ.
#[test]
fn time_domain_forecasts_do_not_depend_on_the_thread_count() {
    let mut s = scenario();
    if let LoadModel::TimeDomain(t) = &mut s.planner.loads {
        t.realisations = 2;
    }
    // Coarse steps: this checks bookkeeping, not accuracy.
    s.planner.step = StepStrategy::Adaptive {
        wheel_depth_mm: 1.0,
        rail_depth_mm: 2.0,
        max_wheel_km: 100_000.0,
        max_rail_axle_passages: 1e7,
    };
    let run = |threads| {
        let options = PlanOptions {
            samples: 4,
            seed: 11,
            threads: Some(threads),
            shard: Shard::WHOLE,
            max_minutes: None,
            progress: Default::default(),
        };
        plan(&s, &options).unwrap().records
    };
    let (one, two) = (run(1), run(2));
    let drawn: Vec<_> = one
        .iter()
        .map(|r| r.inputs.irregularity_realisation)
        .collect();
    eprintln!("realisations drawn: {drawn:?}");
    assert!(drawn.iter().all(|r| matches!(r, Some(0 | 1))));
    assert!(one == two, "1 and 2 threads differ");
    // The realisation is the only input that varies (one friction state, no wear-coefficient
    // spread, a deterministic route): samples of one realisation agree exactly, samples of
    // different realisations do not — the spread of the forecast is the realisations'.
    let final_sd = |r: &railwear::planner::record::SampleRecord| -> Vec<f64> {
        match &r.outcome {
            SampleOutcome::Done(o) => o
                .wheel_measures
                .iter()
                .filter(|m| m.snapshot == 1)
                .map(|m| m.sd_m)
                .collect(),
            SampleOutcome::Failed(f) => panic!("sample {} failed: {f:?}", r.sample),
        }
    };
    for a in &one {
        for b in &one {
            let same = a.inputs.irregularity_realisation == b.inputs.irregularity_realisation;
            assert_eq!(
                final_sd(a) == final_sd(b),
                same,
                "samples {} and {}",
                a.sample,
                b.sample
            );
        }
    }
}

/// `loads.realisations = 0` and an unknown load model stop the scenario, naming the key.
#[test]
fn a_bad_loads_table_is_rejected_by_name() {
    let file = "tests/data/planner_exact_dynamics/scenario.toml";
    for (from, to, key, test) in [
        (
            "realisations = 1 }",
            "realisations = 0 }",
            "planner.loads.realisations",
            "td-bad-realisations",
        ),
        (
            "model = \"time_domain\"",
            "model = \"finite_elements\"",
            "loads",
            "td-bad-model",
        ),
    ] {
        let (_, err) = common::rejected_scenario_variant(file, &[(from, to)], test);
        assert!(err.contains("bad.toml") && err.contains(key), "{err}");
    }
}
