//! The reprofiling study's outputs (`railwear reprofiling-study`): one row per preventive
//! interval — wheel life, volume turned off, the probability of reaching a limit before the
//! interval, wheelsets turned per month — as a table and as `summary.md`.
//!
//! Units in the column names (km, cm³ per 1000 km); the figures come from
//! [`crate::planner::study::interval_figures`].

use std::path::Path;

use super::tables::{ColumnData, Table};
use crate::planner::study::IntervalFigures;

/// What the summary's head states of the run.
pub struct StudyHeader<'a> {
    pub scenario: &'a str,
    pub scenario_file: &'a Path,
    pub samples: u32,
    pub seed: u64,
    pub horizon_days: u64,
}

/// A preventive interval as the summary writes it.
fn label(interval_m: Option<f64>) -> String {
    interval_m.map_or("limits only".to_string(), |m| format!("{:.0}", m / 1e3))
}

/// The study's table, one row per interval.
pub fn study_table(figures: &[IntervalFigures]) -> Table {
    Table::new("reprofiling_study")
        .with(
            "interval_km",
            ColumnData::OptF64(
                figures
                    .iter()
                    .map(|f| f.interval_m.map(|m| m / 1e3))
                    .collect(),
            ),
        )
        .with(
            "samples",
            ColumnData::U64(figures.iter().map(|f| f.samples as u64).collect()),
        )
        .with(
            "wheel_life_km_mean",
            ColumnData::F64(figures.iter().map(|f| f.wheel_life_m.mean / 1e3).collect()),
        )
        .with(
            "wheel_life_km_p05",
            ColumnData::F64(figures.iter().map(|f| f.wheel_life_m.p05 / 1e3).collect()),
        )
        .with(
            "wheel_life_km_p95",
            ColumnData::F64(figures.iter().map(|f| f.wheel_life_m.p95 / 1e3).collect()),
        )
        .with(
            "turned_off_cm3_per_1000km",
            ColumnData::F64(
                figures
                    .iter()
                    .map(|f| f.volume_per_1000km_m3 * 1e6)
                    .collect(),
            ),
        )
        .with(
            "p_limit_before_interval",
            ColumnData::F64(figures.iter().map(|f| f.limit_before_interval).collect()),
        )
        .with(
            "wheelsets_per_month_mean",
            ColumnData::F64(figures.iter().map(|f| f.wheelsets_per_month.mean).collect()),
        )
        .with(
            "wheelsets_per_month_p05",
            ColumnData::F64(figures.iter().map(|f| f.wheelsets_per_month.p05).collect()),
        )
        .with(
            "wheelsets_per_month_p95",
            ColumnData::F64(figures.iter().map(|f| f.wheelsets_per_month.p95).collect()),
        )
}

/// The study's `summary.md`.
pub fn study_markdown(header: &StudyHeader, figures: &[IntervalFigures]) -> String {
    let mut text = format!(
        "# Reprofiling study — {}\n\nScenario file: `{}`; {} samples, seed {}; horizon {} days.\n\
         Wheel life = mean km between turnings × (D₀ − D_scrap) / mean cut.\n\n\
         | interval km | wheel life km (p05–p95) | turned off cm³/1000 km | P(limit before \
         interval) | wheelsets turned per month (p05–p95) |\n|---|---|---|---|---|\n",
        header.scenario,
        header.scenario_file.display(),
        header.samples,
        header.seed,
        header.horizon_days
    );
    for f in figures {
        let life = if f.wheel_life_m.mean.is_finite() {
            format!(
                "{:.0} ({:.0}–{:.0})",
                f.wheel_life_m.mean / 1e3,
                f.wheel_life_m.p05 / 1e3,
                f.wheel_life_m.p95 / 1e3
            )
        } else {
            "– (no turning within the horizon)".to_string()
        };
        text.push_str(&format!(
            "| {} | {life} | {:.1} | {:.2} | {:.1} ({:.1}–{:.1}) |\n",
            label(f.interval_m),
            f.volume_per_1000km_m3 * 1e6,
            f.limit_before_interval,
            f.wheelsets_per_month.mean,
            f.wheelsets_per_month.p05,
            f.wheelsets_per_month.p95
        ));
    }
    text
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::planner::study::Summary;

    fn figures(interval_m: Option<f64>, life_m: f64) -> IntervalFigures {
        let band = |mean: f64| Summary {
            mean,
            p05: 0.9 * mean,
            p95: 1.1 * mean,
        };
        IntervalFigures {
            interval_m,
            samples: 4,
            wheel_life_m: band(life_m),
            volume_per_1000km_m3: 2.5e-6,
            limit_before_interval: 0.25,
            wheelsets_per_month: band(3.0),
        }
    }

    #[test]
    fn the_summary_has_a_row_per_interval_in_km_and_cm3() {
        let rows = [figures(None, 300e3), figures(Some(40e3), f64::INFINITY)];
        let header = StudyHeader {
            scenario: "test",
            scenario_file: Path::new("networks/x.toml"),
            samples: 4,
            seed: 9,
            horizon_days: 365,
        };
        let text = study_markdown(&header, &rows);
        // 300 000 m → 300 km (270–330); 2.5e-6 m³ → 2.5 cm³; no turning → no life.
        assert!(text.contains("| limits only | 300 (270–330) | 2.5 | 0.25 | 3.0 (2.7–3.3) |"));
        assert!(text.contains("| 40 | – (no turning within the horizon) |"));
        assert!(text.contains("4 samples, seed 9; horizon 365 days"));
        let table = study_table(&rows);
        assert_eq!(table.rows(), 2);
        assert_eq!(
            table.columns[0].1,
            ColumnData::OptF64(vec![None, Some(40.0)])
        );
    }
}
