//! The table and summary section of the virtual track's wear check
//! ([`crate::planner::virtual_check`]): wheel wear rates of the full network and of the
//! virtual track, per wheel and as fleet means, with their relative errors.
//!
//! Table `virtual_track_wear`, one row per wheel of each checked vehicle type and one row
//! `wheel = "mean"` per type (the mean over its wheels):
//!
//! | column | unit |
//! |---|---|
//! | `vehicle_type`, `wheel` (`axle1/a`, …, `mean`) | — |
//! | `full_area_mm2_per_1000km`, `virtual_area_mm2_per_1000km` | worn area, mm² per 1000 km |
//! | `area_relative_error` | (virtual − full) / full; null when full is 0 |
//! | `full_max_depth_mm_per_1000km`, `virtual_max_depth_mm_per_1000km` | mm per 1000 km |
//! | `max_depth_relative_error` | (virtual − full) / full; null when full is 0 |

use super::tables::{ColumnData, Table};
use crate::planner::virtual_check::{RateComparison, WearCheckReport};

/// The `virtual_track_wear` table.
pub fn wear_check_table(report: &WearCheckReport) -> Table {
    let mut rows = Rows::default();
    for t in &report.types {
        for w in &t.wheels {
            rows.push(
                &t.vehicle_type,
                &w.wheel,
                w.area_mm2_per_1000km,
                w.max_depth_mm_per_1000km,
            );
        }
        rows.push(
            &t.vehicle_type,
            "mean",
            t.mean_area_mm2_per_1000km,
            t.mean_max_depth_mm_per_1000km,
        );
    }
    rows.table()
}

#[derive(Default)]
struct Rows {
    vehicle_type: Vec<String>,
    wheel: Vec<String>,
    area: [Vec<f64>; 2],
    area_error: Vec<Option<f64>>,
    depth: [Vec<f64>; 2],
    depth_error: Vec<Option<f64>>,
}

impl Rows {
    fn push(
        &mut self,
        vehicle_type: &str,
        wheel: &str,
        area: RateComparison,
        depth: RateComparison,
    ) {
        self.vehicle_type.push(vehicle_type.to_string());
        self.wheel.push(wheel.to_string());
        self.area[0].push(area.full);
        self.area[1].push(area.virtual_track);
        self.area_error.push(area.relative_error());
        self.depth[0].push(depth.full);
        self.depth[1].push(depth.virtual_track);
        self.depth_error.push(depth.relative_error());
    }

    fn table(self) -> Table {
        let [full_area, virtual_area] = self.area;
        let [full_depth, virtual_depth] = self.depth;
        Table::new("virtual_track_wear")
            .with("vehicle_type", ColumnData::Str(self.vehicle_type))
            .with("wheel", ColumnData::Str(self.wheel))
            .with("full_area_mm2_per_1000km", ColumnData::F64(full_area))
            .with("virtual_area_mm2_per_1000km", ColumnData::F64(virtual_area))
            .with("area_relative_error", ColumnData::OptF64(self.area_error))
            .with("full_max_depth_mm_per_1000km", ColumnData::F64(full_depth))
            .with(
                "virtual_max_depth_mm_per_1000km",
                ColumnData::F64(virtual_depth),
            )
            .with(
                "max_depth_relative_error",
                ColumnData::OptF64(self.depth_error),
            )
    }
}

fn percent(error: Option<f64>) -> String {
    error.map_or_else(|| "—".to_string(), |e| format!("{:+.2} %", e * 100.0))
}

/// The summary section: headline rates and errors, situations solved, failures.
pub fn wear_check_markdown(report: &WearCheckReport, friction: &[(f64, f64)]) -> String {
    let mut md = String::from("\n## Wear check: the virtual track against the full network\n\n");
    md.push_str(&format!(
        "Wheel wear by the planner's steady-curving core with each vehicle type's initial wheels \
         (its first vehicle), friction states {}; rates per 1000 km of the traffic mix, straight \
         track included. Pieces and classes with R > 3000 m have no quasi-static wear. Virtual \
         track: each class half left, half right, on the rails of the network's first section \
         ({}). Per wheel: \
         `virtual_track_wear.csv`.\n\n",
        friction
            .iter()
            .map(|(m, w)| format!("μ {m:.2} (p {w:.2})"))
            .collect::<Vec<_>>()
            .join(", "),
        report.virtual_rails
    ));
    md.push_str(
        "| vehicle type | fleet-mean rate | full network | virtual track | relative error |\n",
    );
    md.push_str("|---|---|---:|---:|---:|\n");
    for t in &report.types {
        for (name, r) in [
            ("worn area (mm²/1000 km)", t.mean_area_mm2_per_1000km),
            ("max depth (mm/1000 km)", t.mean_max_depth_mm_per_1000km),
        ] {
            md.push_str(&format!(
                "| {} | {name} | {:.4} | {:.4} | {} |\n",
                t.vehicle_type,
                r.full,
                r.virtual_track,
                percent(r.relative_error())
            ));
        }
    }
    md.push_str(&format!(
        "\n{} distinct situations solved per vehicle type and friction state ({} steady-curving \
        solves); \
         largest equilibrium residual accepted {:.1e} of the vehicle weight (where Newton stalls \
         near the accepted bound, a solve's loads move by up to a few tenths of a percent with \
         its inputs: read smaller relative errors as agreement).\n",
        report.situations, report.solves, report.worst_residual
    ));
    if !report.skipped_types.is_empty() {
        md.push_str(&format!(
            "Not checked (no vehicle of the type in the fleet): {}.\n",
            report.skipped_types.join(", ")
        ));
    }
    md.push_str(&failures_markdown(report));
    md
}

fn failures_markdown(report: &WearCheckReport) -> String {
    if report.failures.is_empty() {
        return "Failed solves: none.\n".to_string();
    }
    let mut md = format!(
        "\nFailed solves: {} (their weight is excluded from both sides, see the planner's \
            virtual_check docs):\n\n",
        report.failures.len()
    );
    md.push_str("| vehicle type | R (m) | cant (mm) | V (km/h) | μ | in | reason |\n");
    md.push_str("|---|---:|---:|---:|---:|---|---|\n");
    for f in &report.failures {
        let s = &f.situation;
        md.push_str(&format!(
            "| {} | {:.1} | {:.1} | {:.1} | {:.2} | {} | {} |\n",
            f.vehicle_type,
            s.radius_m,
            s.cant_m * 1e3,
            s.speed_mps * 3.6,
            f.friction,
            f.failed_in.name(),
            f.reason.replace('|', "/")
        ));
    }
    for t in &report.types {
        md.push_str(&format!(
            "\n{}: excluded {:.3} % of the full network's vehicle-km and {:.3} % of the virtual \
                track's weight (friction-weighted).\n",
            t.vehicle_type,
            t.excluded_full_share * 100.0,
            t.excluded_virtual_share * 100.0
        ));
    }
    md
}
