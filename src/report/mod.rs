//! Reports: plots (SVG/PNG) and tables written from results the other modules computed.
//! Nothing here computes physics; it only draws and writes. polars is used only in
//! [`tables`].

pub mod calibration_report;
pub mod contact_plot;
pub mod html_report;
pub mod network_plot;
pub mod operation_tables;
pub mod output;
pub mod planner_plots;
pub mod planner_report;
pub mod planner_summary;
pub mod planner_tables;
pub mod plot;
pub mod profile_plot;
pub mod replay_report;
pub mod run_description;
pub mod simulate_report;
pub mod snapshot_measures;
pub mod study_report;
pub mod tables;
pub mod track_plot;
pub mod validation_report;
pub mod virtual_track_wear;
