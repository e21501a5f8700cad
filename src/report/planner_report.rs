//! The forecast output folder: [`write_forecast`] folds a [`PlanResult`] and writes every
//! table ([`super::planner_tables`], Parquet + CSV), every plot ([`super::planner_plots`],
//! SVG), `summary.md` ([`super::planner_summary`]) and `report.html` (the summary, the plots
//! and the worst wheels and rails as one self-contained page, [`super::html_report`]) into
//! an [`OutputDir`] being prepared; the caller commits it.
//!
//! Determinism: nothing written depends on the clock, the thread count or the order of the
//! records (the fold sorts by sample), and no wall time is written, so the same result — or
//! the merge of its shards — gives identical bytes in every file.

use super::html_report::{report_html, HtmlReportError, PlotSvg, REPORT_FILE};
use super::output::{OutputDir, OutputError};
use super::planner_plots::write_forecast_plots;
use super::planner_summary::summary_markdown;
use super::planner_tables::forecast_tables;
use super::plot::PlotError;
use super::tables::{write_tables, TableError};
use crate::planner::aggregate::{FoldError, Forecast};
use crate::planner::record::PlanResult;
use crate::planner::step_check::StepCheck;

/// Name of the summary page.
pub const SUMMARY_FILE: &str = "summary.md";

/// A forecast could not be written.
#[derive(Debug, thiserror::Error)]
pub enum ReportError {
    #[error("the planner result cannot be reported: {0}")]
    Fold(#[from] FoldError),
    #[error(transparent)]
    Table(#[from] TableError),
    #[error(transparent)]
    Plot(#[from] PlotError),
    #[error(transparent)]
    Output(#[from] OutputError),
    #[error(transparent)]
    Html(#[from] HtmlReportError),
}

/// Writes the whole forecast of `result` into `dir`; returns the names of the files written,
/// in the order the summary lists them (tables, plots, then the summary and the HTML page).
pub fn write_forecast(dir: &OutputDir, result: &PlanResult) -> Result<Vec<String>, ReportError> {
    let forecast = Forecast::fold(result)?;
    write_folded(dir, result, &forecast, None)
}

/// As [`write_forecast`] for a result already folded, with the coarse/fine comparison of a
/// step check for the summary.
pub fn write_folded(
    dir: &OutputDir,
    result: &PlanResult,
    forecast: &Forecast,
    check: Option<&StepCheck>,
) -> Result<Vec<String>, ReportError> {
    let tables = forecast_tables(result, forecast)?;
    write_tables(dir, &tables, &[])?;
    let mut files: Vec<String> = tables
        .iter()
        .flat_map(|t| [format!("{}.parquet", t.name), format!("{}.csv", t.name)])
        .collect();
    let plot_names = write_forecast_plots(&dir.file(""), forecast)?;
    files.extend(plot_names.iter().cloned());
    files.push(SUMMARY_FILE.to_string());
    files.push(REPORT_FILE.to_string());
    let text = summary_markdown(forecast, &files, check);
    dir.write(SUMMARY_FILE, text.as_bytes())?;
    // The page inlines the plot files as written, so it shows exactly what the folder holds.
    let plots = plot_names
        .iter()
        .filter(|name| name.ends_with(".svg"))
        .map(|name| PlotSvg::read(&dir.file(""), name))
        .collect::<Result<Vec<_>, _>>()?;
    let html = report_html(result, forecast, &text, &plots, &files);
    dir.write(REPORT_FILE, html.as_bytes())?;
    Ok(files)
}
