//! The wheels' load cells binned by the statistical virtual track (`[planner] cells =
//! "virtual_track"`, seed 002 §6 as the planner's fast path) against the curve-band cells:
//!
//! * the same pieces enter, so the curved share Σ share agrees (1e-12 relative: the same
//!   lengths summed in another grouping), on the planner's test line (one R 400 m curve with
//!   clothoids) and on the reproduction ring (three R 300 m arcs);
//! * every binned cell runs one row of the virtual track — built here from the reference
//!   runs' passes per section and direction with `network::virtual_track` — with that row's
//!   mean radius, cant and speed;
//! * on the ring the one class is the ring's curve (radius, cant and speed equal to
//!   rounding), so the forecast is the curve-band one — to 10 % of the day's Sd loss, not to
//!   rounding: the steady-curving solve of the worn coach stalls now and then and reuses the
//!   previous state's loads, which makes the evolution sensitive at the few-per-cent level to
//!   rounding-level changes of its inputs (3.5 % seen here; README "Planner cost", solver
//!   sensitivity).

use crate::common;

use std::path::{Path, PathBuf};

use railwear::network::{virtual_track, Direction, VirtualTrack};
use railwear::operation::SampleSettings;
use railwear::planner::cells::{wheel_cells, WheelCell, REFERENCE_SAMPLE};
use railwear::planner::engine::{plan, PlanOptions};
use railwear::planner::record::{PlanResult, SampleOutcome};
use railwear::planner::Shard;
use railwear::scenario::planner_settings::CellSource;
use railwear::scenario::Scenario;
use railwear::wear::StepStrategy;

fn root(rel: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(rel)
}

/// The planner's reference operation of a scenario.
fn reference_operation(s: &Scenario) -> railwear::scenario::OperationSample {
    s.sample_operation(SampleSettings {
        seed: s.run.seed,
        sample: REFERENCE_SAMPLE,
        horizon_days: s.run.horizon_days,
    })
    .unwrap()
}

/// Curve-band cells, binned cells and the virtual track of the reference runs.
fn both_cells(rel: &str) -> (Vec<WheelCell>, Vec<WheelCell>, VirtualTrack) {
    let s = Scenario::load(&root(rel)).unwrap();
    let reference = reference_operation(&s);
    let histories: Vec<_> = reference.histories.iter().collect();
    let bands = wheel_cells(&s.network, &histories, false, None).unwrap();
    let binned = wheel_cells(&s.network, &histories, false, Some(&s.virtual_track)).unwrap();
    let mut passes = vec![[0.0; 2]; s.network.sections().len()];
    for h in &reference.histories {
        for r in &h.runs {
            passes[r.section as usize][usize::from(r.direction == Direction::Reverse)] += 1.0;
        }
    }
    let vt = virtual_track(&s.network, &passes, &s.virtual_track).unwrap();
    (bands, binned, vt)
}

#[test]
fn binned_cells_keep_the_curved_share_and_run_their_class_curves() {
    for rel in [
        "tests/data/planner/scenario.toml",
        "tests/data/planner_exact/scenario.toml",
    ] {
        let (bands, binned, vt) = both_cells(rel);
        let share = |c: &[WheelCell]| c.iter().map(|c| c.share).sum::<f64>();
        let (a, b) = (share(&bands), share(&binned));
        eprintln!(
            "{rel}: {} curve-band cells, {} binned cells, curved share {a:.6} / {b:.6}",
            bands.len(),
            binned.len()
        );
        assert!(
            (a - b).abs() <= 1e-12 * a,
            "{rel}: curved share {a} against {b}"
        );
        for c in &binned {
            let row = vt.classes.iter().find(|k| {
                k.mean_radius_m == c.radius_m.abs()
                    && k.cant_m == c.cant_m
                    && k.speed_mps == c.speed_mps
            });
            assert!(
                row.is_some(),
                "{rel}: cell {c:?} is no row of the virtual track"
            );
        }
    }
}

fn forecast(cells: CellSource) -> PlanResult {
    let mut s = Scenario::load(&root("tests/data/planner_exact/scenario.toml")).unwrap();
    s.planner.cells = cells;
    s.run.horizon_days = 1;
    s.planner.snapshot_days = vec![0.0, 1.0];
    s.planner.step = StepStrategy::Adaptive {
        wheel_depth_mm: 0.2,
        rail_depth_mm: 0.5,
        max_wheel_km: 100_000.0,
        max_rail_axle_passages: 1e7,
    };
    let options = PlanOptions {
        samples: 1,
        seed: 11,
        threads: Some(1),
        shard: Shard::WHOLE,
        max_minutes: None,
        progress: Default::default(),
    };
    plan(&s, &options).unwrap()
}

#[test]
fn on_the_ring_the_binned_forecast_is_the_curve_band_forecast() {
    let (bands, binned, _) = both_cells("tests/data/planner_exact/scenario.toml");
    assert_eq!((bands.len(), binned.len()), (1, 1));
    let (a, b) = (&bands[0], &binned[0]);
    assert!((a.radius_m - b.radius_m).abs() < 1e-9 * a.radius_m);
    assert!((a.cant_m - b.cant_m).abs() < 1e-12);
    assert!((a.speed_mps - b.speed_mps).abs() < 1e-12 * a.speed_mps);
    let measures = |r: &PlanResult| match &r.records[0].outcome {
        SampleOutcome::Done(o) => o
            .wheel_measures
            .iter()
            .map(|m| [m.sd_m, m.sh_m, m.qr_m])
            .collect::<Vec<_>>(),
        SampleOutcome::Failed(f) => panic!("failed: {f:?}"),
    };
    let (x, y) = (
        measures(&forecast(CellSource::Network)),
        measures(&forecast(CellSource::VirtualTrack)),
    );
    let worst = x
        .iter()
        .zip(&y)
        .flat_map(|(p, q)| p.iter().zip(q).map(|(u, v)| (u - v).abs()))
        .fold(0.0, f64::max);
    let worn = x.iter().map(|m| x[0][0] - m[0]).fold(0.0, f64::max);
    eprintln!("binned against curve-band cells: measures within {worst:e} m (Sd loss {worn:e} m)");
    assert!(worn > 1e-4, "the flange must wear");
    assert!(worst < 0.1 * worn, "measures differ by {worst:e} m");
}

/// Wheel cells do not mix gauges, and each carries its sections' gauge (issue 17's review:
/// every wheel cell's rails were built with the gauge of section 0). On the test line with
/// AB and CD both R 300 m arcs, CD at 1445 mm: the band's cells split by gauge, and the
/// 1445 mm cells run only on CD.
#[test]
fn wheel_cells_carry_their_sections_gauge() {
    let curve_cd = common::section("CD", "C", "D", 300.0, 300.0).replace(
        "[section.geometry]\n",
        "[section.geometry]\nnominal_gauge_mm = 1445.0\n",
    );
    let network =
        common::line_network().replace(&common::section("CD", "C", "D", 300.0, -120.0), &curve_cd);
    assert!(network.contains("1445"), "the line network's CD moved");
    let dir = common::temp_dir("cell-gauge");
    let fleet = common::fleet_text(4, common::LINE_OPERATION);
    let s = Scenario::load(&common::write_scenario(&dir, &network, &fleet)).unwrap();
    let reference = reference_operation(&s);
    let histories: Vec<_> = reference.histories.iter().collect();
    let cells = wheel_cells(&s.network, &histories, false, None).unwrap();
    let cd = s
        .network
        .sections()
        .iter()
        .position(|x| x.id == "CD")
        .unwrap();
    let wide: Vec<&WheelCell> = cells
        .iter()
        .filter(|c| (c.gauge_m - 1.445).abs() < 1e-12)
        .collect();
    let standard = cells.iter().filter(|c| (c.gauge_m - 1.435).abs() < 1e-12);
    assert!(!wide.is_empty() && standard.count() > 0, "{cells:?}");
    assert!(wide.iter().all(|c| c.section == cd), "{wide:?}");
    assert_eq!(
        cells.len(),
        cells
            .iter()
            .filter(|c| [1.435, 1.445].iter().any(|g| (c.gauge_m - g).abs() < 1e-12))
            .count()
    );
}
