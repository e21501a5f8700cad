//! Tables of a Monte Carlo forecast, built from a [`PlanResult`] and its [`Forecast`] and
//! written as Parquet and CSV through [`super::tables`]. Rows follow the sample order
//! (ascending index), then the order of the layout (classes, rails, snapshots, grid points),
//! so the same result always gives the same bytes. Only samples that did not fail
//! contribute rows to the per-record tables; `failures` lists the others.
//!
//! Units are in the column names (mm, mm², cm³, km, days, MGt = 10⁶ gross tonnes).
//! Statistics: mean, unbiased variance / standard deviation, quantiles by Hyndman & Fan
//! definition 7 ([`crate::stats`]); NaN where a statistic is undefined (no values, or a
//! variance of fewer than two).
//!
//! | table | columns |
//! |---|---|
//! | `wheel_manifold` | `class` (label), `time_days`, `s_mm` arc length on the nominal profile,
//! `y_mm`, `z_nominal_mm` nominal point, `mean_depth_mm`, `var_depth_mm2`, `p05_depth_mm`,
//! `p50_depth_mm`, `p95_depth_mm` (depth along the inward normal, + = material removed),
//! `mean_y_mm`, `mean_z_mm` (the worn point at the mean depth), `var_z_mm2` (variance of the worn
//! point's z = var_depth · inward_z²), `count` (wheel profiles pooled: all vehicles, all samples) |
//! | `rail_manifold` | `rail` (label), `section`, `track`, `side`, then as `wheel_manifold` from
//! `time_days` on | | `wheel_measures` | `sample`, `vehicle` (id), `class` (label), `axle`, `side`,
//! `time_days`, `km` (odometer), `km_since_turning`, `sd_mm`, `sh_mm`, `qr_mm`, `diameter_mm`,
//! `radius_loss_mm` — one row per wheel and snapshot | | `rail_measures` | `sample`, `rail`,
//! `section`, `track`, `side`, `time_days`, `mgt` (since the start), `axle_passages`,
//! `vertical_wear_mm`, `side_wear_mm`, `wear_45_mm`, `worn_area_mm2` | | `measure_bands` | `class`,
//! `time_days`, `measure` (`sd_mm`, `sh_mm`, `qr_mm`, `radius_loss_mm`), `mean`, `sd`, `p05`,
//! `p50`, `p95` (in the measure's unit), `count` | | `time_to_limit` | `sample`, `vehicle`,
//! `class`, `days` (null when censored), `km` (to the limit, or to the horizon when censored),
//! `limit` (null when censored), `censored` | | `workshop_load` | `month` (1-based, 30.4375-day
//! months from day 0), `start_day`, `mean_wheelsets`, `p05_wheelsets`, `p50_wheelsets`,
//! `p95_wheelsets` (wheelsets turned in the month, across samples), `mean_vehicle_visits`,
//! `mean_volume_removed_cm3` | | `turnings` | `sample`, `vehicle`, `day`, `km`, `wheelsets`,
//! `diameter_loss_mm`, `diameter_after_mm`, `volume_removed_cm3`, `reason`, `scrapped` | |
//! `failures` | `sample`, `stage`, `reason` — written even when empty | | `samples` | `sample`,
//! `friction_state`, `friction`, `wear_factor`, `irregularity_realisation` (null for quasi-static
//! loads), `mean_daily_km`, `outcome` (`done` / `failed`) |

use super::tables::{ColumnData, Table};
use crate::planner::aggregate::{check_result, records_in_order, FoldError, Forecast, Spread};
use crate::planner::record::{PlanLayout, PlanResult, ProfileGrid, SampleOutcome, SampleOutput};
use crate::profile::MM;
use crate::stats::manifold::PositionSummary;

use crate::units::KM as M_PER_KM;
/// Cubic centimetres per cubic metre.
const CM3_PER_M3: f64 = 1e6;
use crate::units::MGT_T as T_PER_MGT;

/// Names of the tables, in the order [`forecast_tables`] returns them.
pub const TABLE_NAMES: [&str; 10] = [
    "wheel_manifold",
    "rail_manifold",
    "wheel_measures",
    "rail_measures",
    "measure_bands",
    "time_to_limit",
    "workshop_load",
    "turnings",
    "failures",
    "samples",
];

/// Every table of a forecast ([`TABLE_NAMES`]); `forecast` is the fold of `result`.
/// Refuses a result that contradicts its layout ([`check_result`]).
pub fn forecast_tables(result: &PlanResult, forecast: &Forecast) -> Result<Vec<Table>, FoldError> {
    check_result(result)?;
    let done = done_in_order(result);
    Ok(vec![
        wheel_manifold(forecast),
        rail_manifold(forecast),
        wheel_measures(&result.layout, &done),
        rail_measures(&result.layout, &done),
        measure_bands(forecast),
        time_to_limit(&result.layout, &done),
        workshop_load(forecast),
        turnings(&result.layout, &done),
        failures(forecast),
        samples(forecast),
    ])
}

fn done_in_order(result: &PlanResult) -> Vec<(u32, &SampleOutput)> {
    records_in_order(result)
        .into_iter()
        .filter_map(|r| match &r.outcome {
            SampleOutcome::Done(out) => Some((r.sample, out)),
            SampleOutcome::Failed(_) => None,
        })
        .collect()
}

/// The columns shared by the wheel and rail manifold tables, from `time_days` on.
#[derive(Default)]
struct ManifoldColumns {
    time: Vec<f64>,
    s: Vec<f64>,
    y: Vec<f64>,
    z: Vec<f64>,
    mean: Vec<f64>,
    var: Vec<f64>,
    p05: Vec<f64>,
    p50: Vec<f64>,
    p95: Vec<f64>,
    mean_y: Vec<f64>,
    mean_z: Vec<f64>,
    var_z: Vec<f64>,
    count: Vec<u64>,
}

impl ManifoldColumns {
    /// Appends one snapshot's summaries on `grid`; returns the rows added.
    fn push(&mut self, time_days: f64, grid: &ProfileGrid, summaries: &[PositionSummary]) -> usize {
        for (i, p) in summaries.iter().enumerate().take(grid.len()) {
            let (wy, wz) = grid.worn_point(i, p.mean);
            self.time.push(time_days);
            self.s.push(grid.s_m[i] / MM);
            self.y.push(grid.y_m[i] / MM);
            self.z.push(grid.z_m[i] / MM);
            self.mean.push(p.mean / MM);
            self.var.push(p.variance / (MM * MM));
            self.p05.push(p.p05 / MM);
            self.p50.push(p.p50 / MM);
            self.p95.push(p.p95 / MM);
            self.mean_y.push(wy / MM);
            self.mean_z.push(wz / MM);
            self.var_z
                .push(p.variance * grid.inward_z[i] * grid.inward_z[i] / (MM * MM));
            self.count.push(p.count);
        }
        summaries.len().min(grid.len())
    }

    fn into_table(self, table: Table) -> Table {
        table
            .with("time_days", ColumnData::F64(self.time))
            .with("s_mm", ColumnData::F64(self.s))
            .with("y_mm", ColumnData::F64(self.y))
            .with("z_nominal_mm", ColumnData::F64(self.z))
            .with("mean_depth_mm", ColumnData::F64(self.mean))
            .with("var_depth_mm2", ColumnData::F64(self.var))
            .with("p05_depth_mm", ColumnData::F64(self.p05))
            .with("p50_depth_mm", ColumnData::F64(self.p50))
            .with("p95_depth_mm", ColumnData::F64(self.p95))
            .with("mean_y_mm", ColumnData::F64(self.mean_y))
            .with("mean_z_mm", ColumnData::F64(self.mean_z))
            .with("var_z_mm2", ColumnData::F64(self.var_z))
            .with("count", ColumnData::U64(self.count))
    }
}

fn wheel_manifold(f: &Forecast) -> Table {
    let mut cols = ManifoldColumns::default();
    let mut class = Vec::new();
    for (per_t, info) in f.wheel_manifolds.iter().zip(&f.layout.wheel_classes) {
        for (summaries, &day) in per_t.iter().zip(&f.layout.snapshot_days) {
            let rows = cols.push(day, &info.grid, summaries);
            class.extend(std::iter::repeat_n(info.label.clone(), rows));
        }
    }
    cols.into_table(Table::new("wheel_manifold").with("class", ColumnData::Str(class)))
}

fn rail_manifold(f: &Forecast) -> Table {
    let mut cols = ManifoldColumns::default();
    let (mut rail, mut section, mut track, mut side) =
        (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    for (per_t, info) in f.rail_manifolds.iter().zip(&f.layout.rails) {
        for (summaries, &day) in per_t.iter().zip(&f.layout.snapshot_days) {
            let rows = cols.push(day, &info.grid, summaries);
            rail.extend(std::iter::repeat_n(info.label.clone(), rows));
            section.extend(std::iter::repeat_n(info.section.clone(), rows));
            track.extend(std::iter::repeat_n(info.track.clone(), rows));
            side.extend(std::iter::repeat_n(info.side.clone(), rows));
        }
    }
    let table = Table::new("rail_manifold")
        .with("rail", ColumnData::Str(rail))
        .with("section", ColumnData::Str(section))
        .with("track", ColumnData::Str(track))
        .with("side", ColumnData::Str(side));
    cols.into_table(table)
}

fn wheel_measures(layout: &PlanLayout, done: &[(u32, &SampleOutput)]) -> Table {
    let mut sample = Vec::new();
    let (mut vehicle, mut class, mut axle, mut side) =
        (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    let (mut time, mut km, mut km_turn) = (Vec::new(), Vec::new(), Vec::new());
    let (mut sd, mut sh, mut qr, mut dia, mut loss) =
        (Vec::new(), Vec::new(), Vec::new(), Vec::new(), Vec::new());
    for (s, out) in done {
        for m in &out.wheel_measures {
            let info = &layout.wheel_classes[m.class];
            sample.push(*s);
            vehicle.push(layout.vehicles[m.vehicle].id.clone());
            class.push(info.label.clone());
            axle.push(info.axle);
            side.push(info.side.clone());
            time.push(layout.snapshot_days[m.snapshot]);
            km.push(m.distance_m / M_PER_KM);
            km_turn.push(m.distance_since_turning_m / M_PER_KM);
            sd.push(m.sd_m / MM);
            sh.push(m.sh_m / MM);
            qr.push(m.qr_m / MM);
            dia.push(m.diameter_m / MM);
            loss.push(m.radius_loss_m / MM);
        }
    }
    Table::new("wheel_measures")
        .with("sample", ColumnData::U32(sample))
        .with("vehicle", ColumnData::Str(vehicle))
        .with("class", ColumnData::Str(class))
        .with("axle", ColumnData::U32(axle))
        .with("side", ColumnData::Str(side))
        .with("time_days", ColumnData::F64(time))
        .with("km", ColumnData::F64(km))
        .with("km_since_turning", ColumnData::F64(km_turn))
        .with("sd_mm", ColumnData::F64(sd))
        .with("sh_mm", ColumnData::F64(sh))
        .with("qr_mm", ColumnData::F64(qr))
        .with("diameter_mm", ColumnData::F64(dia))
        .with("radius_loss_mm", ColumnData::F64(loss))
}

fn rail_measures(layout: &PlanLayout, done: &[(u32, &SampleOutput)]) -> Table {
    let mut sample = Vec::new();
    let (mut rail, mut section, mut track, mut side) =
        (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    let (mut time, mut mgt, mut axles) = (Vec::new(), Vec::new(), Vec::new());
    let (mut vertical, mut side_wear, mut w45, mut area) =
        (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    for (s, out) in done {
        for m in &out.rail_measures {
            let info = &layout.rails[m.rail];
            sample.push(*s);
            rail.push(info.label.clone());
            section.push(info.section.clone());
            track.push(info.track.clone());
            side.push(info.side.clone());
            time.push(layout.snapshot_days[m.snapshot]);
            mgt.push(m.tonnes / T_PER_MGT);
            axles.push(m.axle_passages);
            vertical.push(m.vertical_wear_m / MM);
            side_wear.push(m.side_wear_m / MM);
            w45.push(m.wear_45_m / MM);
            area.push(m.worn_area_m2 / (MM * MM));
        }
    }
    Table::new("rail_measures")
        .with("sample", ColumnData::U32(sample))
        .with("rail", ColumnData::Str(rail))
        .with("section", ColumnData::Str(section))
        .with("track", ColumnData::Str(track))
        .with("side", ColumnData::Str(side))
        .with("time_days", ColumnData::F64(time))
        .with("mgt", ColumnData::F64(mgt))
        .with("axle_passages", ColumnData::F64(axles))
        .with("vertical_wear_mm", ColumnData::F64(vertical))
        .with("side_wear_mm", ColumnData::F64(side_wear))
        .with("wear_45_mm", ColumnData::F64(w45))
        .with("worn_area_mm2", ColumnData::F64(area))
}

fn measure_bands(f: &Forecast) -> Table {
    let (mut class, mut time, mut measure) = (Vec::new(), Vec::new(), Vec::new());
    let (mut mean, mut sd, mut p05, mut p50, mut p95, mut count) = (
        Vec::new(),
        Vec::new(),
        Vec::new(),
        Vec::new(),
        Vec::new(),
        Vec::new(),
    );
    for (per_t, info) in f.wheel_measures.iter().zip(&f.layout.wheel_classes) {
        for (m, &day) in per_t.iter().zip(&f.layout.snapshot_days) {
            let rows: [(&str, &Spread); 4] = [
                ("sd_mm", &m.sd),
                ("sh_mm", &m.sh),
                ("qr_mm", &m.qr),
                ("radius_loss_mm", &m.radius_loss),
            ];
            for (name, s) in rows {
                class.push(info.label.clone());
                time.push(day);
                measure.push(name.to_string());
                mean.push(s.mean / MM);
                sd.push(s.sd / MM);
                p05.push(s.p05 / MM);
                p50.push(s.p50 / MM);
                p95.push(s.p95 / MM);
                count.push(s.count);
            }
        }
    }
    Table::new("measure_bands")
        .with("class", ColumnData::Str(class))
        .with("time_days", ColumnData::F64(time))
        .with("measure", ColumnData::Str(measure))
        .with("mean", ColumnData::F64(mean))
        .with("sd", ColumnData::F64(sd))
        .with("p05", ColumnData::F64(p05))
        .with("p50", ColumnData::F64(p50))
        .with("p95", ColumnData::F64(p95))
        .with("count", ColumnData::U64(count))
}

fn time_to_limit(layout: &PlanLayout, done: &[(u32, &SampleOutput)]) -> Table {
    let (mut sample, mut vehicle, mut class) = (Vec::new(), Vec::new(), Vec::new());
    let (mut days, mut km, mut limit, mut censored) =
        (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    for (s, out) in done {
        for t in &out.time_to_limit {
            sample.push(*s);
            vehicle.push(layout.vehicles[t.vehicle].id.clone());
            class.push(layout.wheel_classes[t.class].label.clone());
            days.push(t.days);
            km.push(t.distance_m / M_PER_KM);
            limit.push(t.limit.clone());
            censored.push(t.days.is_none());
        }
    }
    Table::new("time_to_limit")
        .with("sample", ColumnData::U32(sample))
        .with("vehicle", ColumnData::Str(vehicle))
        .with("class", ColumnData::Str(class))
        .with("days", ColumnData::OptF64(days))
        .with("km", ColumnData::F64(km))
        .with("limit", ColumnData::OptStr(limit))
        .with("censored", ColumnData::Bool(censored))
}

fn workshop_load(f: &Forecast) -> Table {
    let w = &f.workshop;
    let col = |g: fn(&crate::planner::aggregate::MonthLoad) -> f64| w.iter().map(g).collect();
    Table::new("workshop_load")
        .with(
            "month",
            ColumnData::U32(w.iter().map(|m| m.month).collect()),
        )
        .with("start_day", ColumnData::F64(col(|m| m.start_day)))
        .with("mean_wheelsets", ColumnData::F64(col(|m| m.wheelsets.mean)))
        .with("p05_wheelsets", ColumnData::F64(col(|m| m.wheelsets.p05)))
        .with("p50_wheelsets", ColumnData::F64(col(|m| m.wheelsets.p50)))
        .with("p95_wheelsets", ColumnData::F64(col(|m| m.wheelsets.p95)))
        .with(
            "mean_vehicle_visits",
            ColumnData::F64(col(|m| m.vehicle_visits.mean)),
        )
        .with(
            "mean_volume_removed_cm3",
            ColumnData::F64(col(|m| m.volume_m3.mean * CM3_PER_M3)),
        )
}

fn turnings(layout: &PlanLayout, done: &[(u32, &SampleOutput)]) -> Table {
    let (mut sample, mut vehicle, mut day, mut km) =
        (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    let (mut wheelsets, mut loss, mut after, mut volume) =
        (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    let (mut reason, mut scrapped) = (Vec::new(), Vec::new());
    for (s, out) in done {
        for t in &out.turnings {
            sample.push(*s);
            vehicle.push(layout.vehicles[t.vehicle].id.clone());
            day.push(t.day);
            km.push(t.distance_m / M_PER_KM);
            wheelsets.push(t.wheelsets);
            loss.push(t.diameter_loss_m / MM);
            after.push(t.diameter_after_m / MM);
            volume.push(t.volume_removed_m3 * CM3_PER_M3);
            reason.push(t.reason.clone());
            scrapped.push(t.scrapped);
        }
    }
    Table::new("turnings")
        .with("sample", ColumnData::U32(sample))
        .with("vehicle", ColumnData::Str(vehicle))
        .with("day", ColumnData::F64(day))
        .with("km", ColumnData::F64(km))
        .with("wheelsets", ColumnData::U32(wheelsets))
        .with("diameter_loss_mm", ColumnData::F64(loss))
        .with("diameter_after_mm", ColumnData::F64(after))
        .with("volume_removed_cm3", ColumnData::F64(volume))
        .with("reason", ColumnData::Str(reason))
        .with("scrapped", ColumnData::Bool(scrapped))
}

fn failures(f: &Forecast) -> Table {
    let rows = &f.failures;
    Table::new("failures")
        .with(
            "sample",
            ColumnData::U32(rows.iter().map(|r| r.sample).collect()),
        )
        .with(
            "stage",
            ColumnData::Str(rows.iter().map(|r| r.stage.clone()).collect()),
        )
        .with(
            "reason",
            ColumnData::Str(rows.iter().map(|r| r.reason.clone()).collect()),
        )
}

fn samples(f: &Forecast) -> Table {
    let rows = &f.samples;
    let outcome = |failed: bool| if failed { "failed" } else { "done" }.to_string();
    Table::new("samples")
        .with(
            "sample",
            ColumnData::U32(rows.iter().map(|r| r.sample).collect()),
        )
        .with(
            "friction_state",
            ColumnData::Str(
                rows.iter()
                    .map(|r| r.inputs.friction_state.clone())
                    .collect(),
            ),
        )
        .with(
            "friction",
            ColumnData::F64(rows.iter().map(|r| r.inputs.friction).collect()),
        )
        .with(
            "wear_factor",
            ColumnData::F64(rows.iter().map(|r| r.inputs.wear_factor).collect()),
        )
        .with(
            "irregularity_realisation",
            ColumnData::OptU32(
                rows.iter()
                    .map(|r| r.inputs.irregularity_realisation)
                    .collect(),
            ),
        )
        .with(
            "mean_daily_km",
            ColumnData::F64(
                rows.iter()
                    .map(|r| r.inputs.mean_daily_distance_m / M_PER_KM)
                    .collect(),
            ),
        )
        .with(
            "outcome",
            ColumnData::Str(rows.iter().map(|r| outcome(r.failed)).collect()),
        )
}
