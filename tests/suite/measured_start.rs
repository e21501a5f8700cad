//! A fleet that starts from measured wheels (issue 19 item 3): the fast method — each
//! measured wheel joined to its design's reference trajectory at its equivalent state
//! ([`railwear::planner::join`]) — against the brute force, every measured vehicle on a
//! trajectory of its own from its measured profiles (`measured_wheels = { start = "own" }`).
//!
//! The ring's coach, twice: C1 measured as the reference coach after 100 km, C2 with its
//! first bogie's wheels from the reference after 50 km and its second bogie's after 150 km
//! (a bogie exchanged at a workshop visit), each wheel on its own loads. The two methods
//! follow the same wear law from the same profiles; they differ in the joined wheels'
//! loads (those of the reference vehicle whose other wheels are at the same distance) and
//! in their steps' placement.

use std::path::{Path, PathBuf};

use railwear::planner::engine::plan;
use railwear::planner::options::PlanOptions;
use railwear::planner::record::{PlanResult, SampleOutcome, WheelMeasureRow};
use railwear::planner::reference::reference_wheel_profiles;
use railwear::planner::Shard;
use railwear::profile::io::write_csv;
use railwear::scenario::planner_settings::MeasuredWheels;
use railwear::scenario::Scenario;
use railwear::wear::StepStrategy;

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).to_path_buf()
}

/// The ring scenario's files copied to `dir` with their paths made absolute, the fleet's
/// vehicles replaced by `vehicles` (TOML); loaded with each wheel on its own loads and the
/// ring's own 0.05 mm steps (0.2 mm steps put 0.16 mm of numerical difference between two
/// trajectories through the same state after 350 km: their steps and contact tables
/// differ).
fn ring_in(dir: &Path, vehicles: &str) -> Scenario {
    let data = root().join("tests/data/planner_exact");
    let absolute = |name: &str| {
        std::fs::read_to_string(data.join(name))
            .unwrap()
            .replace("../../../", &format!("{}/", root().display()))
    };
    let fleet = absolute("fleet.toml");
    let series = fleet.find("[[vehicle_series]]").unwrap();
    let rest = fleet[series..].find("[reprofiling]").unwrap() + series;
    let fleet = format!("{}{vehicles}\n{}", &fleet[..series], &fleet[rest..])
        // 10 min at each stop instead of 1.2: ≈ 100 km a day instead of 1440 km, so that the
        // measured wheels wear over the two days without reaching a limit.
        .replace("value_min = 1.2", "value_min = 10.0")
        // Tread wear thickens the flange at its measuring point on some of the ring's wheels
        // (EN 15313's Sd max turns them within a day): the operator's Sd minimum alone.
        .replace(
            "limits = \"en15313\"",
            "limits = \"operator\"\nsd_min_mm = 22.0",
        );
    std::fs::write(dir.join("fleet.toml"), fleet).unwrap();
    std::fs::write(dir.join("network.toml"), absolute("network.toml")).unwrap();
    std::fs::write(dir.join("scenario.toml"), absolute("scenario.toml")).unwrap();
    let mut s = Scenario::load(&dir.join("scenario.toml")).unwrap();
    s.planner.wheel_positions = railwear::scenario::planner_settings::WheelPositions::Each;
    s.planner.step = StepStrategy::Adaptive {
        wheel_depth_mm: 0.05,
        // The rails are not compared: coarse steps, against the initial wheels only.
        rail_depth_mm: 2.0,
        max_wheel_km: 100_000.0,
        max_rail_axle_passages: 1e6,
    };
    s.planner.rail_wheel_states = 1;
    // One day (≈ 170 km at 10 min per stop): the comparison at the horizon.
    s.run.horizon_days = 1;
    s.planner.snapshot_days = vec![0.0, 1.0];
    s
}

/// Distances of the measured states, m: C1 all wheels; C2 bogie 1, bogie 2.
const C1_M: f64 = 100e3;
const C2_BOGIE1_M: f64 = 50e3;
const C2_BOGIE2_M: f64 = 150e3;

/// Writes the measured profiles (the reference coach's wheels after each distance) and
/// returns the fleet's `[[vehicle]]` tables, and the step distances they come from.
fn measured_vehicles(dir: &Path) -> (String, [f64; 3]) {
    let new_fleet = ring_in(dir, &new_vehicles(&["C1"]));
    let mut reached = [0.0; 3];
    let mut files = Vec::new();
    let states = reference_wheel_profiles(&new_fleet, &[C1_M, C2_BOGIE1_M, C2_BOGIE2_M]).unwrap();
    for (k, (at_m, profiles)) in states.per_set[0].iter().enumerate() {
        reached[k] = *at_m;
        // Noise-free: a profile with measurement noise would make the brute force wear the
        // noise off as if it were material, while the joined wheel carries it as an offset
        // (measured with 0.05 mm RMS of smooth noise on C2: Sd gaps up to 0.048 mm and
        // radius-loss gaps above 0.05 mm) — the gap would be the noise's, not the method's.
        let paths: Vec<PathBuf> = profiles
            .iter()
            .enumerate()
            .map(|(w, p)| {
                let path = dir.join(format!("state{k}_wheel{w}.csv"));
                write_csv(&path, p, "reference coach state").unwrap();
                path
            })
            .collect();
        files.push(paths);
    }
    let wheel = |axle: usize, side: &str, file: &Path| {
        format!(
            "{{ axle = {axle}, side = \"{side}\", class = \"new\", measured = \"{}\", \
             diameter_mm = 915.0 }}",
            file.display()
        )
    };
    let mut tables = String::new();
    for (id, source) in [("C1", [0, 0, 0, 0]), ("C2", [1, 1, 2, 2])] {
        let wheels: Vec<String> = (0..8)
            .map(|w| {
                let axle = w / 2 + 1;
                let side = if w % 2 == 0 { "a" } else { "b" };
                wheel(axle, side, &files[source[axle - 1]][w])
            })
            .collect();
        tables.push_str(&format!(
            "[[vehicle]]\nid = \"{id}\"\nvehicle_type = \"coach\"\nkm = 0.0\nwheel_class = \
             \"new\"\nwheels = [\n  {}\n]\n\n",
            wheels.join(",\n  ")
        ));
    }
    (tables, reached)
}

fn new_vehicles(ids: &[&str]) -> String {
    ids.iter()
        .map(|id| {
            format!(
                "[[vehicle]]\nid = \"{id}\"\nvehicle_type = \"coach\"\nwheel_class = \"new\"\n\n"
            )
        })
        .collect()
}

fn run(s: &Scenario) -> PlanResult {
    let options = PlanOptions {
        samples: 1,
        seed: s.run.seed,
        threads: None,
        shard: Shard::WHOLE,
        max_minutes: None,
        progress: Default::default(),
    };
    plan(s, &options).unwrap()
}

/// Each (vehicle, wheel class) row of the last snapshot.
fn last_measures(r: &PlanResult) -> Vec<WheelMeasureRow> {
    let SampleOutcome::Done(out) = &r.records[0].outcome else {
        panic!("the sample failed: {:?}", r.records[0].outcome)
    };
    let last = out.wheel_measures.iter().map(|m| m.snapshot).max().unwrap();
    let mut rows: Vec<WheelMeasureRow> = out
        .wheel_measures
        .iter()
        .filter(|m| m.snapshot == last)
        .cloned()
        .collect();
    rows.sort_by_key(|m| (m.vehicle, m.class));
    rows
}

#[test]
fn joined_measured_wheels_agree_with_their_own_trajectories() {
    let dir = std::env::temp_dir().join(format!("railwear-measured-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let (vehicles, reached) = measured_vehicles(&dir);
    let mut fast = ring_in(&dir, &vehicles);
    fast.planner.measured_wheels = MeasuredWheels::default();
    let mut brute = fast.clone();
    brute.planner.measured_wheels = MeasuredWheels::Own;
    let (joined, own) = (run(&fast), run(&brute));
    assert_eq!(
        joined.measured_start.joined_vehicles, 2,
        "{:?}",
        joined.measured_start
    );
    assert_eq!(joined.measured_start.own_vehicles, 0);
    assert_eq!(own.measured_start.own_vehicles, 2);
    // The measured states are the reference's own: their misfit is the CSV's 1 µm rounding
    // and the resampling of a profile to the update's nodes (measured: 0.03 mm of shape),
    // a tenth of the 0.5 mm tolerance at most.
    assert!(
        joined.measured_start.largest_joined_misfit_m < 0.05e-3,
        "{:?}",
        joined.measured_start
    );
    for r in [&joined, &own] {
        let SampleOutcome::Done(out) = &r.records[0].outcome else {
            unreachable!()
        };
        assert!(out.turnings.is_empty(), "no turning within the horizon");
    }
    let (a, b) = (last_measures(&joined), last_measures(&own));
    assert_eq!(a.len(), 16);
    let mut worst = 0.0_f64;
    for (x, y) in a.iter().zip(&b) {
        assert_eq!((x.vehicle, x.class), (y.vehicle, y.class));
        let gap = (x.sd_m - y.sd_m).abs();
        worst = worst.max(gap);
        eprintln!(
            "vehicle {} class {}: Sd joined {:.4} mm, own {:.4} mm (gap {:.4} mm), {:.0} km",
            x.vehicle,
            x.class,
            x.sd_m * 1e3,
            y.sd_m * 1e3,
            gap * 1e3,
            x.distance_m / 1e3
        );
        // Issue 19: ≤ 0.05 mm in Sd at the horizon.
        assert!(gap <= 0.05e-3, "{x:?} against {y:?}");
        assert!((x.radius_loss_m - y.radius_loss_m).abs() <= 0.05e-3);
    }
    eprintln!(
        "largest Sd gap {:.4} mm; measured states at {reached:?} m",
        worst * 1e3
    );
    // The wheels wore over the horizon (a comparison of unworn states would prove nothing).
    let start_sd = |v: usize| {
        let SampleOutcome::Done(out) = &own.records[0].outcome else {
            unreachable!()
        };
        out.wheel_measures
            .iter()
            .filter(|m| m.snapshot == 0 && m.vehicle == v)
            .map(|m| m.sd_m)
            .fold(f64::INFINITY, f64::min)
    };
    let end_sd = |v: usize| {
        b.iter()
            .filter(|m| m.vehicle == v)
            .map(|m| m.sd_m)
            .fold(f64::INFINITY, f64::min)
    };
    for v in 0..2 {
        eprintln!(
            "vehicle {v}: smallest Sd {:.4} → {:.4} mm",
            start_sd(v) * 1e3,
            end_sd(v) * 1e3
        );
    }
    assert!(
        start_sd(0) - end_sd(0) > 0.1e-3,
        "C1 lost {} m",
        start_sd(0) - end_sd(0)
    );
    // The fast method evaluates one trajectory (the design's), the brute force three.
    let evaluations = |r: &PlanResult| -> u64 {
        r.records[0]
            .reads
            .iter()
            .filter(|read| {
                matches!(
                    read.trajectory,
                    railwear::planner::record::TrajectoryKey::Wheel { .. }
                )
            })
            .map(|read| read.counts.evaluations)
            .sum()
    };
    eprintln!(
        "wheel load evaluations read: joined {}, own {}",
        evaluations(&joined),
        evaluations(&own)
    );
    std::fs::remove_dir_all(&dir).ok();
}
