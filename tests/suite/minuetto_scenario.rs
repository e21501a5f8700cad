//! The ALn 501 Minuetto model (`fleets/vehicles/minuetto.toml`, seed 002 §4) and its
//! forecast (`networks/minuetto_scenario.toml`: the seed 002 Table 1 mean line, the Minuetto
//! fleet), checked against invariants that do not come from the code under test:
//!
//! * the layout seed 002 §4 states: three coaches, four bogies, eight solid wheelsets, all on
//!   the fleet's 850 mm S1002 wheels, the model's mass the fleet's tare;
//! * force equilibrium: the static axle loads, and the wheel loads of the steady state on a
//!   curve so wide that it is straight track (R = 1000 km), sum to the weight within 1e-6;
//!   moment equilibrium: each coach's support preloads have no moment about its centre of
//!   gravity (the lever rule), whatever load shares the file states;
//! * the line's tightest class of Table 1 (R 263 m, h 160 mm, 75 km/h) is curved in
//!   equilibrium with every wheel loaded and Y/Q below Nadal's limit for S1002 (flange angle
//!   ≈ 70°, μ 0.3: (tan 70° − 0.3)/(1 + 0.3 tan 70°) ≈ 1.34), and a 3 mm disturbance on
//!   straight track dies out at 160 km/h, the line's highest speed (Table 1);
//! * a one-day forecast through the library: one record per wheel (8 wheelsets × 2 sides of
//!   each of the 8 units) and snapshot; new S1002 at day 0 (Sd 32.5 mm, REFERENCE.md §5); wear
//!   only thins a flange — between snapshots Sd may rise by no more than the tread's radius
//!   loss (the Sd point, 10 mm above the tread datum, sinks with the tread onto a flange
//!   flank steeper than 45°, where the flange is at most that much thicker); a unit that
//!   ran has thinner flanges, one that did not is untouched; no wheel reaches the EN 15313
//!   limit (22 mm for d > 840 mm, seed 002 Fig. 7) in a day.
//!
//! The forecast's horizon is cut to one day (1 sample): ≈ 20 s of computing in release mode.

use crate::common;

use std::collections::{BTreeMap, BTreeSet};

use railwear::fleet::Fleet;
use railwear::planner::engine::plan;
use railwear::planner::record::SampleOutcome;
use railwear::profile::io::{read_profile, ReadOptions};
use railwear::profile::ProfileKind;
use railwear::scenario::Scenario;
use railwear::vehicle::curving::{steady_curving, CurvingCase};
use railwear::vehicle::setup::{vehicle_contacts, Rails, TableCache};
use railwear::vehicle::stability::{hunting_run, HuntingTest};
use railwear::vehicle::{AxleKind, BodyKind, DynamicsSettings, VehicleContacts, VehicleModel};

/// Standard gravity (m/s², CGPM 1901), written out here rather than taken from the crate.
const G: f64 = 9.80665;

fn model() -> VehicleModel {
    VehicleModel::load(&common::repo().join("fleets/vehicles/minuetto.toml")).unwrap()
}

fn fleet() -> Fleet {
    Fleet::load(&common::fleets_dir().join("minuetto.toml")).unwrap()
}

/// The line's rails: new UIC60 inclined 1:20 (seed 002 §1), the network's default profile.
fn line_contacts(model: &VehicleModel) -> VehicleContacts {
    let options = ReadOptions {
        kind: Some(ProfileKind::Rail),
        ..Default::default()
    };
    let rail = read_profile(
        &common::networks_dir().join("rails/uic60_1in20.csv"),
        options,
    )
    .unwrap()
    .profile;
    let rails = Rails {
        profiles: [rail.clone(), rail],
        gauge_m: 1.435,
        inclination: Rails::standard().inclination,
    };
    vehicle_contacts(model, &rails, Default::default(), &mut TableCache::new()).unwrap()
}

#[test]
fn the_model_has_seed_002s_layout_on_the_fleets_wheels_and_tare() {
    let m = model();
    let count = |kind| m.bodies.iter().filter(|b| b.kind == kind).count();
    assert_eq!(count(BodyKind::Carbody), 3, "three coaches");
    assert_eq!(count(BodyKind::Bogie), 4, "four bogies");
    assert_eq!(m.wheelsets.len(), 8, "eight wheelsets");
    let fleet = fleet();
    let vt = &fleet.vehicle_types[0];
    assert_eq!(vt.axles as usize, m.wheelsets.len());
    assert_eq!(
        vt.model.canonicalize().unwrap(),
        common::repo()
            .join("fleets/vehicles/minuetto.toml")
            .canonicalize()
            .unwrap(),
        "the fleet's vehicle type uses this model"
    );
    for ws in &m.wheelsets {
        assert_eq!(ws.axle, AxleKind::Solid);
        assert!((2.0 * ws.nominal_radius_m - vt.wheel_diameter_m).abs() < 1e-12);
        for name in &ws.profile_names {
            assert!(name.ends_with("s1002.csv"), "{name}");
        }
    }
    assert!(
        (m.total_mass_kg() - vt.tare_kg).abs() < 1e-6 * vt.tare_kg,
        "model {} kg, fleet tare {} kg",
        m.total_mass_kg(),
        vt.tare_kg
    );
    // The two Jacobs bogies each carry two coaches (seed 002 §4: "interposed between two
    // successive coaches"); the motor bogies one.
    let mut coaches_on: BTreeMap<usize, BTreeSet<usize>> = BTreeMap::new();
    for c in m.connections.iter().filter(|c| c.stiffness[2] > 0.0) {
        if m.bodies[c.upper].kind == BodyKind::Carbody {
            coaches_on.entry(c.lower).or_default().insert(c.upper);
        }
    }
    let mut shared: Vec<usize> = coaches_on.values().map(BTreeSet::len).collect();
    shared.sort();
    assert_eq!(shared, vec![1, 1, 2, 2]);
}

#[test]
fn static_loads_sum_to_the_weight_and_balance_each_coach() {
    let m = model();
    let weight = m.total_mass_kg() * G;
    let axle_sum: f64 = m.axle_loads_n().iter().sum();
    assert!(
        (axle_sum - weight).abs() <= 1e-6 * weight,
        "axle loads {axle_sum} N, weight {weight} N"
    );
    // Moment equilibrium of every coach on its vertical supports, about its centre of
    // gravity: Σ P (x − x_cog) = 0, and Σ P = its weight (nothing rests on a coach).
    for (b, body) in m.bodies.iter().enumerate() {
        if body.kind != BodyKind::Carbody {
            continue;
        }
        let supports: Vec<_> = m
            .connections
            .iter()
            .filter(|c| c.upper == b && c.stiffness[2] > 0.0)
            .collect();
        let force: f64 = supports.iter().map(|c| c.preload_n).sum();
        let moment: f64 = supports
            .iter()
            .map(|c| c.preload_n * (c.location[0] - body.x_m))
            .sum();
        let w = body.mass_kg * G;
        assert!((force - w).abs() <= 1e-9 * w, "{}: {force} N", body.name);
        assert!(
            moment.abs() <= 1e-9 * w * 1.0,
            "{}: moment {moment} N·m",
            body.name
        );
    }
    // The wheel loads of the dynamics: the steady state on R = 1000 km at 10 km/h.
    let contacts = line_contacts(&m);
    let case = CurvingCase {
        radius_m: 1.0e6,
        cant_m: 0.0,
        speed_mps: 10.0 / 3.6,
    };
    let sol = steady_curving(
        &m,
        &contacts,
        &case,
        &DynamicsSettings::new(case.speed_mps, 0.3),
    )
    .unwrap();
    let q_sum: f64 = sol
        .wheelsets
        .iter()
        .flat_map(|w| &w.wheels)
        .map(|w| w.q_n)
        .sum();
    assert_eq!(sol.wheelsets.len(), 8);
    assert!(
        (q_sum - weight).abs() <= 1e-6 * weight,
        "wheel loads {q_sum} N, weight {weight} N"
    );
}

#[test]
fn it_curves_the_tightest_class_and_runs_stably_at_the_line_speed() {
    let m = model();
    let contacts = line_contacts(&m);
    // Seed 002 Table 1: R 263 m, h 160 mm, V 75 km/h.
    let case = CurvingCase {
        radius_m: 263.0,
        cant_m: 0.160,
        speed_mps: 75.0 / 3.6,
    };
    let sol = steady_curving(
        &m,
        &contacts,
        &case,
        &DynamicsSettings::new(case.speed_mps, 0.3),
    )
    .unwrap();
    let nadal = (70f64.to_radians().tan() - 0.3) / (1.0 + 0.3 * 70f64.to_radians().tan());
    for (k, ws) in sol.wheelsets.iter().enumerate() {
        for w in &ws.wheels {
            assert!(w.q_n > 0.0, "ws {k}: Q = {} N", w.q_n);
            assert!(
                w.y_n / w.q_n < nadal,
                "ws {k}: Y/Q = {} (Nadal {nadal})",
                w.y_n / w.q_n
            );
        }
    }
    // The leading wheelset runs out towards its flange.
    assert!(
        sol.wheelsets[0].lateral_mm > 3.0,
        "{}",
        sol.wheelsets[0].lateral_mm
    );
    let speed = 160.0 / 3.6;
    let outcome = hunting_run(
        &m,
        &contacts,
        &DynamicsSettings::new(speed, 0.3),
        speed,
        &HuntingTest::default(),
    )
    .unwrap();
    assert!(
        outcome.decays,
        "a 3 mm disturbance grows to {} mm at 160 km/h",
        outcome.final_amplitude_m * 1e3
    );
}

#[test]
fn the_minuetto_scenario_runs_a_day() {
    let mut scenario =
        Scenario::load(&common::networks_dir().join("minuetto_scenario.toml")).unwrap();
    scenario.run.horizon_days = 1;
    scenario.planner.snapshot_days = vec![0.0, 0.5, 1.0];
    // The wheels are what this test checks: the rails against the initial wheels only.
    scenario.planner.rail_wheel_states = 1;
    let result = plan(&scenario, &common::one_sample(scenario.run.seed)).unwrap();
    let layout = &result.layout;
    assert_eq!(result.records.len(), 1);
    let out = match &result.records[0].outcome {
        SampleOutcome::Done(o) => o,
        SampleOutcome::Failed(f) => panic!("the sample failed: {f:?}"),
    };
    // 8 units, each with 8 wheelsets × 2 sides.
    assert_eq!(layout.vehicles.len(), 8);
    for v in &layout.vehicles {
        let positions: BTreeSet<(u32, String)> = v
            .wheel_classes
            .iter()
            .map(|&c| {
                (
                    layout.wheel_classes[c].axle,
                    layout.wheel_classes[c].side.clone(),
                )
            })
            .collect();
        let expected: BTreeSet<(u32, String)> = (1..=8)
            .flat_map(|a| [(a, "a".to_string()), (a, "b".to_string())])
            .collect();
        assert_eq!(v.wheel_classes.len(), 16, "{}", v.id);
        assert_eq!(positions, expected, "{}", v.id);
    }
    let snapshots = layout.snapshot_days.len();
    assert_eq!(out.wheel_measures.len(), 8 * 16 * snapshots);
    let mut wheels: BTreeMap<(usize, usize), Vec<_>> = BTreeMap::new();
    for row in &out.wheel_measures {
        wheels
            .entry((row.vehicle, row.class))
            .or_default()
            .push(*row);
    }
    assert_eq!(wheels.len(), 8 * 16);
    let new_sd_m = 32.5e-3;
    let limit_m = 22.0e-3;
    let mut worst_by_vehicle: BTreeMap<usize, (f64, f64)> = BTreeMap::new();
    for ((vehicle, class), rows) in &mut wheels {
        rows.sort_by_key(|r| r.snapshot);
        assert_eq!(rows.len(), snapshots);
        assert!(
            (rows[0].sd_m - new_sd_m).abs() < 1e-5,
            "vehicle {vehicle}, class {class}: Sd {} mm at day 0",
            rows[0].sd_m * 1e3
        );
        for pair in rows.windows(2) {
            let (a, b) = (&pair[0], &pair[1]);
            assert!(b.distance_m >= a.distance_m);
            assert!(b.radius_loss_m >= a.radius_loss_m - 5e-8);
            assert!(
                b.sd_m <= a.sd_m + (b.radius_loss_m - a.radius_loss_m).max(0.0) + 1e-9,
                "vehicle {vehicle}, class {class}: Sd rises from {} to {} mm",
                a.sd_m * 1e3,
                b.sd_m * 1e3
            );
        }
        let last = rows.last().unwrap();
        assert!(last.sd_m > limit_m, "Sd {} mm after a day", last.sd_m * 1e3);
        let entry = worst_by_vehicle
            .entry(*vehicle)
            .or_insert((f64::INFINITY, last.distance_m));
        entry.0 = entry.0.min(last.sd_m);
    }
    assert!(out.turnings.is_empty(), "{:?}", out.turnings);
    let mut ran = 0;
    for (vehicle, (worst_sd, distance)) in &worst_by_vehicle {
        if *distance > 0.0 {
            ran += 1;
            assert!(
                *worst_sd < new_sd_m - 1e-5,
                "vehicle {vehicle} ran {} km, its flanges are unworn",
                distance / 1e3
            );
        } else {
            assert!(
                (worst_sd - new_sd_m).abs() < 1e-5,
                "vehicle {vehicle} stood still"
            );
        }
    }
    // The service plan has up to 7 units out at once.
    assert!(ran >= 4, "only {ran} units ran");
    let worst = worst_by_vehicle
        .values()
        .map(|w| w.0)
        .fold(f64::INFINITY, f64::min);
    eprintln!("worst Sd after a day: {:.3} mm", worst * 1e3);
}
