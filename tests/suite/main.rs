//! railwear's integration tests, one binary (issue 18: 40 test binaries took 22 min to
//! compile and link on a fresh clone). Each module is one area's tests, as the files were
//! before; `common` holds their shared helpers. Run one area with
//! `cargo test --release --test suite planner_mirror::`.

mod bundled_scenarios;
mod cli_contact;
mod cli_errors;
mod cli_profile;
mod common;
mod contact_creepage;
mod contact_fastsim_speedup;
mod contact_geometry;
mod contact_hertz;
mod contact_kik_piotrowski;
mod contact_no_alloc;
mod contact_tangential;
mod fuzz_readers;
mod layering;
mod minuetto_scenario;
mod network_validation;
mod network_virtual_track;
mod operation_history;
mod operation_kernel;
mod operation_validation;
mod planner;
mod planner_friction;
mod planner_mirror;
mod planner_payload;
mod planner_report;
mod planner_reproduces_simulation;
mod planner_resume;
mod planner_seizure;
mod planner_step_check;
mod planner_tables;
mod planner_time_domain;
mod planner_virtual_cells;
mod planner_wear_monotone;
mod profile_io;
mod profile_properties;
mod profile_standard;
mod profile_update_invariant;
mod profile_wear_ops;
mod report_html;
mod simulate;
mod slurm_scripts;
mod standard_profiles_seed;
mod track_cli;
mod track_irregularity;
mod track_measured;
mod track_section;
mod validate;
mod vehicle_dynamics;
mod vehicle_input;
mod virtual_track_wear;
mod wear_core;
mod wear_drivers;
mod wear_seizure;
