//! Operation histories and passage accounting on a small line network: determinism across
//! thread counts and sampling order, conservation of passages (every traversal counted once
//! per axle per rail), transitions of full histories converging to P, orientation at
//! reversals, the service pattern and the horizon.

// Matrix entries P[i][j] and counts[i][j] read as in the formulas.
#![allow(clippy::needless_range_loop)]

use crate::common;

use std::collections::HashMap;

use railwear::network::{RailSide, TrackUse};
use railwear::operation::{sample_fleet, sample_vehicle, SampleSettings, VisitKind};
use railwear::scenario::Scenario;

fn scenario(name: &str, vehicles: u32) -> Scenario {
    let dir = common::temp_dir(name);
    let path = common::write_scenario(
        &dir,
        &common::line_network(),
        &common::fleet_text(vehicles, common::LINE_OPERATION),
    );
    Scenario::load(&path).unwrap()
}

fn settings(days: u64) -> SampleSettings {
    SampleSettings {
        seed: 11,
        sample: 3,
        horizon_days: days,
    }
}

#[test]
fn histories_do_not_depend_on_thread_count_or_order() {
    let s = scenario("determinism", 6);
    let model = s.operation.as_ref().unwrap();
    let run = |threads: usize| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
            .install(|| sample_fleet(&s.fleet, model, settings(20)).unwrap())
    };
    let one = run(1);
    assert_eq!(one, run(2));
    assert_eq!(one, run(4));
    // A vehicle sampled on its own equals its place in the fleet run.
    for k in [5, 0, 3] {
        assert_eq!(
            sample_vehicle(&s.fleet, model, settings(20), k).unwrap(),
            one[k]
        );
    }
    // Accounting reduced in vehicle order: identical too.
    let a = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap()
        .install(|| s.sample_operation(settings(20)).unwrap());
    let b = rayon::ThreadPoolBuilder::new()
        .num_threads(3)
        .build()
        .unwrap()
        .install(|| s.sample_operation(settings(20)).unwrap());
    assert_eq!(a.account, b.account);
    // Another sample index gives another history.
    let other = sample_vehicle(
        &s.fleet,
        model,
        SampleSettings {
            sample: 4,
            ..settings(20)
        },
        0,
    )
    .unwrap();
    assert_ne!(other, one[0]);
}

#[test]
fn every_traversal_is_counted_once_per_axle_per_rail() {
    let s = scenario("conservation", 5);
    let sample = s.sample_operation(settings(30)).unwrap();
    let net = &s.network;
    let vt = &s.fleet.vehicle_types[0];
    let axles = f64::from(vt.axles);
    // Independent count from the histories.
    let mut runs: HashMap<(usize, TrackUse), (f64, f64)> = HashMap::new();
    let mut total_runs = 0.0;
    let mut run_km = 0.0;
    for h in &sample.histories {
        for r in &h.runs {
            let section = net.section(r.section as usize);
            let e = runs
                .entry((r.section as usize, section.track_use(r.direction)))
                .or_default();
            e.0 += 1.0;
            e.1 += (vt.tare_kg + f64::from(r.payload_kg)) / 1000.0;
            total_runs += 1.0;
            run_km += section.length_m() / 1000.0;
        }
    }
    assert!(
        total_runs > 1000.0,
        "the test needs traffic: {total_runs} runs"
    );
    let mut axle_total = 0.0;
    for (i, section) in net.sections().iter().enumerate() {
        for &track in section.tracks() {
            let (count, tonnes) = runs.get(&(i, track)).copied().unwrap_or_default();
            for rail in RailSide::BOTH {
                let t = sample.account.rail(i, track, rail);
                assert_eq!(t.vehicle_passes, count, "{} {track:?} {rail:?}", section.id);
                assert_eq!(t.axle_passages, axles * count);
                // Each axle puts one wheel on each rail.
                assert_eq!(t.wheels_by_class.iter().sum::<f64>(), t.axle_passages);
                assert_eq!(t.axles_by_type[0], t.axle_passages);
                // Same sums in the same order: equal to rounding of a different grouping.
                assert!((t.gross_tonnes - tonnes).abs() <= 1e-9 * tonnes.max(1.0));
                axle_total += t.axle_passages;
            }
        }
    }
    assert_eq!(axle_total, 2.0 * axles * total_runs);
    // Wheel km: every wheel of a vehicle runs every traversal.
    let mut wheel_km = 0.0;
    for (v, vehicle) in s.fleet.vehicles.iter().enumerate() {
        for w in &vehicle.wheels {
            wheel_km += sample
                .account
                .wheel_section_km(net, &s.fleet, v, w.axle, w.side)
                .iter()
                .map(|r| r.km)
                .sum::<f64>();
            let curves: f64 = sample
                .account
                .wheel_curve_km(v, w.side)
                .iter()
                .map(|c| c[0] + c[1])
                .sum();
            let sections: f64 = sample
                .account
                .wheel_section_km(net, &s.fleet, v, w.axle, w.side)
                .iter()
                .map(|r| r.km)
                .sum();
            assert!(
                (curves - sections).abs() < 1e-9 * sections.max(1.0),
                "curve km {curves} vs section km {sections}"
            );
        }
    }
    let wheels_per_vehicle = 2.0 * axles;
    assert!((wheel_km - wheels_per_vehicle * run_km).abs() < 1e-9 * wheel_km);
}

#[test]
fn transitions_of_full_histories_converge_to_p() {
    let s = scenario("transitions", 8);
    let model = s.operation.as_ref().unwrap();
    let sample = s.sample_operation(settings(400)).unwrap();
    let n = model.kernel.states();
    let mut counts = vec![vec![0.0; n]; n];
    for h in &sample.histories {
        for pair in h.visits.windows(2) {
            if let (Some(i), Some(j)) = (pair[0].state, pair[1].state) {
                counts[i as usize][j as usize] += 1.0;
            }
        }
    }
    for i in 0..n {
        let n_i: f64 = counts[i].iter().sum();
        assert!(n_i > 2000.0, "state {i}: only {n_i} transitions");
        for j in 0..n {
            let p = model.kernel.p(i, j);
            let f = counts[i][j] / n_i;
            if p == 0.0 || p == 1.0 {
                assert_eq!(f, p, "{i}->{j}");
                continue;
            }
            // Binomial z-score; 4.5 as in tests/suite/operation_kernel.rs.
            let z = (f - p) / (p * (1.0 - p) / n_i).sqrt();
            eprintln!(
                "{} -> {}: p = {p}, observed {f:.4} (z = {z:.2})",
                model.state_route(i).id,
                model.state_route(j).id
            );
            assert!(z.abs() < 4.5, "{i}->{j}: z = {z}");
        }
    }
}

#[test]
fn bidirectional_vehicles_change_leading_end_only_when_reversing() {
    let s = scenario("orientation", 4);
    let sample = s.sample_operation(settings(5)).unwrap();
    let mut reversals = 0;
    for h in &sample.histories {
        for pair in h.runs.windows(2) {
            let reversed =
                pair[1].section == pair[0].section && pair[1].direction != pair[0].direction;
            if reversed {
                reversals += 1;
                assert_ne!(pair[0].leading_end, pair[1].leading_end);
            } else {
                assert_eq!(pair[0].leading_end, pair[1].leading_end);
            }
        }
    }
    assert!(reversals > 100);
}

#[test]
fn service_periods_pull_out_and_in_and_respect_the_horizon() {
    let s = scenario("service", 4);
    let model = s.operation.as_ref().unwrap();
    let days = 6;
    let sample = s.sample_operation(settings(days)).unwrap();
    for h in &sample.histories {
        let periods: usize = (0..days)
            .map(|d| model.service_periods(h.vehicle, d).len())
            .sum();
        let pull_outs = h
            .visits
            .iter()
            .filter(|v| v.kind == VisitKind::PullOut)
            .count();
        let pull_ins = h
            .visits
            .iter()
            .filter(|v| v.kind == VisitKind::PullIn)
            .count();
        // One pull-out per service period (periods are hours apart, much longer than the
        // few minutes a vehicle overruns its period), and as many pull-ins.
        assert_eq!(pull_outs, periods, "vehicle {}", h.vehicle);
        assert!(pull_ins == pull_outs || pull_ins + 1 == pull_outs);
        for r in &h.runs {
            assert!(r.start_s < settings(days).horizon_s());
        }
        // Nobody runs while out of service: every line visit starts inside a period or
        // within one route of its end.
        for v in h.visits.iter().filter(|v| v.kind == VisitKind::Line) {
            let day = (v.start_s / 86_400.0) as u64;
            let inside = (day.saturating_sub(1)..=day)
                .flat_map(|d| model.service_periods(h.vehicle, d))
                .any(|p| v.start_s >= p.start_s && v.start_s < p.end_s + 3600.0);
            assert!(
                inside,
                "vehicle {} runs at {} s outside its service",
                h.vehicle, v.start_s
            );
        }
    }
    // Rank rotation: over 4 days (= fleet size) every vehicle has run the same duties.
    let hours = |k: usize| -> f64 {
        (0..4)
            .flat_map(|d| model.service_periods(k, d))
            .map(|p| p.end_s - p.start_s)
            .sum()
    };
    for k in 1..4 {
        assert_eq!(hours(k), hours(0));
    }
}

#[test]
fn sampled_passes_match_the_stationary_expectation_of_the_default_scenario() {
    let s = Scenario::load(&common::networks_dir().join("default_scenario.toml")).unwrap();
    let expected = s.expected_passes().unwrap();
    let sample = s.sample_operation(settings(14)).unwrap();
    let sampled = sample.account.passes_by_direction(&s.network);
    let av08 = s.network.section_index("AV08").unwrap();
    for d in 0..2 {
        let per_day = sampled[av08][d] / 14.0;
        let e = expected[av08][d];
        eprintln!("A-V08 direction {d}: sampled {per_day:.1} passes/day, stationary {e:.1}");
        // Vehicles finish their route after a service period ends (the expectation counts
        // service hours only), so sampling gives a few per cent more, never much less.
        assert!(
            per_day >= 0.98 * e && per_day <= 1.06 * e,
            "{per_day} vs {e}"
        );
        // Seed 000 Table 4: 51 145 passes in 200 days = 256 a day.
        assert!((per_day - 256.0).abs() < 0.05 * 256.0);
    }
}
