//! Calibration of the wear-coefficient factor κ to a fleet's own measurement history
//! (issue 19 item 4): from two or more wheel campaigns, the posterior of κ per vehicle type.
//!
//! * **Data.** Every wheel measured in two consecutive campaigns of its vehicle gives one
//!   pair: the measured changes of Sd, Sh and qR between them (railwear measures each
//!   profile itself; the instrument's own figures are never used) over the vehicle's
//!   odometer difference Δx. A pair whose Sd grew by more than [`TURNED_SD_GAIN_M`] was
//!   turned in between and is left out (noted).
//! * **Model.** The planner's reference trajectory of each wheel position (its own loads,
//!   `wheel_positions = "each"`, most probable friction state, no turning) from the profiles
//!   of the earlier campaign: wear loads are proportional to κ, so with factor κ the wheel
//!   after Δx is the reference wheel after κ·Δx ([`crate::planner::trajectory`], linear
//!   scaling). The prediction of a pair is the reference path's change over κ·Δx, linear
//!   between its steps. The earlier profiles are measured wheels of the planner
//!   ([`crate::planner::join`]): each joins its design's trajectory at its equivalent state
//!   where that is within the scenario's tolerance, so every campaign shares one
//!   trajectory per vehicle type; a vehicle that does not join gets its own from its
//!   measured profiles. A wheel of the vehicle not measured on the earlier date keeps the
//!   fleet's profile in that trajectory (it shares the vehicle's curving).
//! * **Measurement error.** Each measure of each profile has an independent Gaussian error
//!   of the manifest's repeatability (MiniProf ≈ 0.1 mm, issue 19), so a change has
//!   σ² = r₁² + r₂². Sd, Sh and qR of a wheel are taken as independent (a simplification:
//!   qR shares the Sd reference point).
//! * **Prior and method.** ln κ ~ N(ln m, s²), by default m = 1 and s = ln 10 / 1.645 (90 %
//!   of the prior between 1/10 and 10: the seeds' own models were 4–18× off their field
//!   data before tuning, seed 001 Table 5-2); the scenario's own `log_sd` (0.2) is a guess
//!   of the sample spread, not a prior belief. Self-normalised importance sampling from the
//!   prior ([`crate::stats::importance`]); κ is bounded to [1/K, K] with K = `max_factor`
//!   (the reference trajectories are followed to K·Δx), and beyond where a trajectory
//!   stopped (a geometry failure) a κ has no prediction and no weight.
//! * **Hold-out.** With three or more campaigns, the pairs that end on the last date are
//!   held out: the posterior from the others predicts them, and the report says how many
//!   measured changes fall inside the 90 % predictive interval.
//!
//! Units: m inside; κ dimensionless.

use std::collections::BTreeMap;

use crate::fleet::campaign::{CampaignRow, Manifest};
use crate::fleet::{Fleet, Vehicle, VehicleSide};
use crate::planner::reference::{reference_wheel_paths, ReferenceWheelPaths};
use crate::planner::trajectory::WheelState;
use crate::profile::io::{read_profile, ReadOptions};
use crate::profile::measures::wheel_measures;
use crate::profile::{ProfileKind, MM};
use crate::scenario::Scenario;
use crate::stats::importance::{importance_posterior, LogNormal, Posterior};
use crate::stats::weighted_quantile_sorted;

pub mod synthetic;

/// A gain of Sd between two campaigns above which the wheel was turned in between, m: wear
/// only thins a flange, and 1 mm is ten times MiniProf's repeatability.
pub const TURNED_SD_GAIN_M: f64 = 1.0 * MM;

/// The measures a pair compares, in [`WheelState`] order of [`measures_m`].
pub const MEASURES: [&str; 3] = ["Sd", "Sh", "qR"];

/// 1.6449: the standard normal's 95 % quantile.
const Z95: f64 = 1.644_853_626_951_472_2;

/// How to calibrate.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CalibrationSettings {
    pub prior: LogNormal,
    /// κ is bounded to [1/max_factor, max_factor].
    pub max_factor: f64,
    pub draws: usize,
    pub seed: u64,
}

impl Default for CalibrationSettings {
    fn default() -> Self {
        CalibrationSettings {
            prior: LogNormal {
                median: 1.0,
                log_sd: std::f64::consts::LN_10 / Z95,
            },
            max_factor: 10.0,
            draws: 20_000,
            seed: 19,
        }
    }
}

/// Why a calibration could not be made.
#[derive(Debug, thiserror::Error)]
pub enum CalibrationError {
    #[error("{0}")]
    Data(String),
    #[error(transparent)]
    Planner(#[from] crate::planner::error::PlannerError),
    #[error("{0}")]
    Posterior(#[from] crate::stats::importance::ImportanceError),
}

/// One wheel measured in two consecutive campaigns of its vehicle.
#[derive(Debug, Clone, PartialEq)]
pub struct WheelPair {
    pub vehicle: String,
    pub vehicle_type: String,
    pub axle: u32,
    pub side: VehicleSide,
    pub from: CampaignRow,
    pub to: CampaignRow,
    /// Odometer difference, m.
    pub distance_m: f64,
    /// Measured changes of Sd, Sh, qR (m).
    pub measured_m: [f64; 3],
    /// Standard deviation of each change (m).
    pub sigma_m: f64,
}

/// The pairs of a manifest, and the pairs left out with the reason.
pub fn wheel_pairs(
    manifest: &Manifest,
    fleet: &Fleet,
) -> Result<(Vec<WheelPair>, Vec<String>), CalibrationError> {
    let mut by_wheel: BTreeMap<(String, u32, VehicleSide), Vec<&CampaignRow>> = BTreeMap::new();
    for row in &manifest.rows {
        by_wheel
            .entry((row.vehicle.clone(), row.axle, row.side))
            .or_default()
            .push(row);
    }
    let mut pairs = Vec::new();
    let mut notes = Vec::new();
    for ((vehicle, axle, side), mut rows) in by_wheel {
        rows.sort_by_key(|r| r.date);
        let v = fleet
            .vehicles
            .iter()
            .find(|v| v.id == vehicle)
            .ok_or_else(|| CalibrationError::Data(format!("{vehicle}: not in the fleet")))?;
        let vehicle_type = fleet.vehicle_types[v.vehicle_type].id.clone();
        // Each campaign's profile measured once: a middle campaign ends one pair and
        // starts the next.
        let measures = rows
            .iter()
            .map(|r| measures_of(r))
            .collect::<Result<Vec<_>, _>>()?;
        for (k, w) in rows.windows(2).enumerate() {
            let (from, to) = (w[0], w[1]);
            let (a, b) = (measures[k], measures[k + 1]);
            let measured_m = [b[0] - a[0], b[1] - a[1], b[2] - a[2]];
            if measured_m[0] > TURNED_SD_GAIN_M {
                notes.push(format!(
                    "{vehicle} axle {axle} side {}: Sd grew by {:.2} mm from {} to {} (lines \
                     {} and {}): turned in between, left out",
                    side.name(),
                    measured_m[0] / MM,
                    from.date,
                    to.date,
                    from.line,
                    to.line
                ));
                continue;
            }
            pairs.push(WheelPair {
                vehicle: vehicle.clone(),
                vehicle_type: vehicle_type.clone(),
                axle,
                side,
                from: from.clone(),
                to: to.clone(),
                distance_m: (to.odometer_km - from.odometer_km) * 1e3,
                measured_m,
                sigma_m: (from.repeatability_mm.powi(2) + to.repeatability_mm.powi(2)).sqrt() * MM,
            });
        }
    }
    if pairs.is_empty() {
        return Err(CalibrationError::Data(format!(
            "{}: no wheel is measured in two campaigns (calibration needs at least two)",
            manifest.path.display()
        )));
    }
    Ok((pairs, notes))
}

/// Sd, Sh, qR (m) of a row's profile.
fn measures_of(row: &CampaignRow) -> Result<[f64; 3], CalibrationError> {
    let options = ReadOptions {
        kind: Some(ProfileKind::Wheel),
        ..Default::default()
    };
    let data = |e: String| {
        CalibrationError::Data(format!(
            "line {}: {}: {e}",
            row.line,
            row.resolved.display()
        ))
    };
    let read = read_profile(&row.resolved, options).map_err(|e| data(e.to_string()))?;
    let m = wheel_measures(&read.profile).map_err(|e| data(e.to_string()))?;
    Ok([m.flange_thickness, m.flange_height, m.qr])
}

fn measures_m(s: &WheelState) -> [f64; 3] {
    [s.sd_m, s.sh_m, s.qr_m]
}

/// A pair's reference path: the measures of its wheel along its start's trajectory, and the
/// distance beyond which the trajectory has no states (stopped).
#[derive(Debug, Clone)]
struct PairPath {
    path: Vec<(f64, WheelState)>,
    /// Last reference distance with a state, m; past it, no prediction.
    reach_m: f64,
}

impl PairPath {
    /// The predicted changes of Sd, Sh, qR over reference distance `x_m`, or `None` beyond
    /// the path.
    fn change_over(&self, x_m: f64) -> Option<[f64; 3]> {
        if x_m > self.reach_m * (1.0 + 1e-12) {
            return None;
        }
        let start = measures_m(&self.path.first()?.1);
        let k = self.path.partition_point(|(d, _)| *d <= x_m);
        let at = if k == 0 {
            start
        } else if k >= self.path.len() {
            measures_m(&self.path.last()?.1)
        } else {
            let ((d0, s0), (d1, s1)) = (self.path[k - 1], self.path[k]);
            let f = if d1 > d0 { (x_m - d0) / (d1 - d0) } else { 0.0 };
            let (a, b) = (measures_m(&s0), measures_m(&s1));
            [
                a[0] + f * (b[0] - a[0]),
                a[1] + f * (b[1] - a[1]),
                a[2] + f * (b[2] - a[2]),
            ]
        };
        Some([at[0] - start[0], at[1] - start[1], at[2] - start[2]])
    }
}

/// The posterior of one vehicle type (or of all pairs pooled).
#[derive(Debug, Clone, PartialEq)]
pub struct TypePosterior {
    /// The vehicle type's id, or "all" for the pooled posterior.
    pub vehicle_type: String,
    pub pairs: usize,
    pub posterior: Posterior,
}

/// One measured change against its predictions.
#[derive(Debug, Clone, PartialEq)]
pub struct Prediction {
    /// Index into [`Calibration::pairs`].
    pub pair: usize,
    pub measure: &'static str,
    pub measured_m: f64,
    /// At κ = 1 (the law as published) and at the posterior median of the pair's type.
    pub nominal_m: f64,
    pub calibrated_m: f64,
    /// The 90 % predictive interval under the posterior (the weighted 5–95 % of the
    /// prediction, widened by 1.645 σ of the measurement).
    pub interval_m: (f64, f64),
    /// Held out of the posterior it is predicted from.
    pub held_out: bool,
}

/// A calibration: the pairs, the posteriors per vehicle type and pooled, the predictions,
/// the notes.
#[derive(Debug, Clone)]
pub struct Calibration {
    pub settings: CalibrationSettings,
    pub pairs: Vec<WheelPair>,
    pub types: Vec<TypePosterior>,
    pub pooled: TypePosterior,
    pub predictions: Vec<Prediction>,
    /// The date whose pairs were held out (three or more campaigns).
    pub held_out_date: Option<chrono::NaiveDate>,
    pub notes: Vec<String>,
}

/// Calibrates κ on `manifest`'s campaigns of `scenario`'s fleet.
pub fn calibrate(
    scenario: &Scenario,
    manifest: &Manifest,
    settings: CalibrationSettings,
) -> Result<Calibration, CalibrationError> {
    if !(settings.max_factor.is_finite() && (1.0..=100.0).contains(&settings.max_factor)) {
        return Err(CalibrationError::Data(format!(
            "max_factor = {}: between 1 and 100",
            settings.max_factor
        )));
    }
    let (pairs, mut notes) = wheel_pairs(manifest, &scenario.fleet)?;
    let paths = reference_paths(scenario, &pairs, settings.max_factor, &mut notes)?;
    calibrate_on(pairs, &paths, &manifest.dates(), settings, notes)
}

/// Each pair's reference path, in pair order: the costly stage of [`calibrate`], shared by
/// calibrations of pairs that start from the same profiles over the same distances.
#[derive(Debug, Clone)]
pub struct PairPaths(Vec<PairPath>);

/// The reference paths of `pairs` (see the module header), followed to `max_factor` × each
/// start's longest Δx; notes on starts that did not join or whose trajectory stopped.
pub fn reference_paths(
    scenario: &Scenario,
    pairs: &[WheelPair],
    max_factor: f64,
    notes: &mut Vec<String>,
) -> Result<PairPaths, CalibrationError> {
    pair_paths(scenario, pairs, max_factor, notes).map(PairPaths)
}

/// The calibration of `pairs` on their `paths` ([`reference_paths`]); `dates` are the
/// campaigns' (three or more: the last one's pairs are held out).
pub fn calibrate_on(
    pairs: Vec<WheelPair>,
    paths: &PairPaths,
    dates: &[chrono::NaiveDate],
    settings: CalibrationSettings,
    notes: Vec<String>,
) -> Result<Calibration, CalibrationError> {
    if !(settings.max_factor.is_finite() && (1.0..=100.0).contains(&settings.max_factor)) {
        return Err(CalibrationError::Data(format!(
            "max_factor = {}: between 1 and 100",
            settings.max_factor
        )));
    }
    if paths.0.len() != pairs.len() {
        return Err(CalibrationError::Data(format!(
            "{} pairs but {} reference paths",
            pairs.len(),
            paths.0.len()
        )));
    }
    let paths = &paths.0;
    let held_out_date = (dates.len() >= 3).then(|| *dates.last().expect("three dates"));
    let fitted = |i: &usize| held_out_date != Some(pairs[*i].to.date);
    let all: Vec<usize> = (0..pairs.len()).collect();
    let posterior_of = |members: &[usize]| -> Result<Posterior, CalibrationError> {
        let used: Vec<usize> = members.iter().copied().filter(fitted).collect();
        let log_likelihood = |kappa: f64| log_likelihood(kappa, &used, &pairs, paths, settings);
        Ok(importance_posterior(
            settings.prior,
            settings.prior,
            settings.draws,
            settings.seed,
            log_likelihood,
        )?)
    };
    let mut types = Vec::new();
    let mut type_names: Vec<&str> = pairs.iter().map(|p| p.vehicle_type.as_str()).collect();
    type_names.sort();
    type_names.dedup();
    for t in &type_names {
        let members: Vec<usize> = all
            .iter()
            .copied()
            .filter(|&i| pairs[i].vehicle_type == *t)
            .collect();
        types.push(TypePosterior {
            vehicle_type: t.to_string(),
            pairs: members.iter().filter(|i| fitted(i)).count(),
            posterior: posterior_of(&members)?,
        });
    }
    let pooled = TypePosterior {
        vehicle_type: "all".into(),
        pairs: all.iter().filter(|i| fitted(i)).count(),
        posterior: posterior_of(&all)?,
    };
    let mut predictions = Vec::new();
    for (i, pair) in pairs.iter().enumerate() {
        let posterior = &types
            .iter()
            .find(|t| t.vehicle_type == pair.vehicle_type)
            .expect("every pair's type has a posterior")
            .posterior;
        predictions.extend(predict(i, pair, &paths[i], posterior, !fitted(&i)));
    }
    Ok(Calibration {
        settings,
        pairs,
        types,
        pooled,
        predictions,
        held_out_date,
        notes,
    })
}

/// ln L(κ) of the pairs `used`: Gaussian in each measured change; −∞ outside [1/K, K] or
/// beyond a pair's path.
fn log_likelihood(
    kappa: f64,
    used: &[usize],
    pairs: &[WheelPair],
    paths: &[PairPath],
    settings: CalibrationSettings,
) -> f64 {
    if !(1.0 / settings.max_factor..=settings.max_factor).contains(&kappa) {
        return f64::NEG_INFINITY;
    }
    let mut sum = 0.0;
    for &i in used {
        let pair = &pairs[i];
        let Some(predicted) = paths[i].change_over(kappa * pair.distance_m) else {
            return f64::NEG_INFINITY;
        };
        for (m, p) in pair.measured_m.iter().zip(predicted) {
            sum -= 0.5 * ((m - p) / pair.sigma_m).powi(2);
        }
    }
    sum
}

/// The three predictions of pair `i`.
fn predict(
    i: usize,
    pair: &WheelPair,
    path: &PairPath,
    posterior: &Posterior,
    held_out: bool,
) -> Vec<Prediction> {
    let at = |kappa: f64| path.change_over(kappa * pair.distance_m);
    let nominal = at(1.0);
    let calibrated = at(posterior.median);
    // Each weighted draw's predicted changes, once for the three measures.
    let changes: Vec<([f64; 3], f64)> = posterior
        .draws
        .iter()
        .zip(&posterior.weights)
        .filter(|(_, w)| **w > 0.0)
        .filter_map(|(k, w)| at(*k).map(|c| (c, *w)))
        .collect();
    let total: f64 = changes.iter().map(|c| c.1).sum();
    (0..3)
        .map(|m| {
            let mut weighted: Vec<(f64, f64)> = changes.iter().map(|(c, w)| (c[m], *w)).collect();
            weighted.sort_by(|a, b| a.0.total_cmp(&b.0));
            let (values, weights): (Vec<f64>, Vec<f64>) = weighted.into_iter().unzip();
            let q = |p: f64| weighted_quantile_sorted(&values, &weights, total, p);
            let widen = Z95 * pair.sigma_m;
            Prediction {
                pair: i,
                measure: MEASURES[m],
                measured_m: pair.measured_m[m],
                nominal_m: nominal.map_or(f64::NAN, |c| c[m]),
                calibrated_m: calibrated.map_or(f64::NAN, |c| c[m]),
                interval_m: (q(0.05) - widen, q(0.95) + widen),
                held_out,
            }
        })
        .collect()
}

/// Each pair's reference path: a calibration fleet with one vehicle per (vehicle, earlier
/// campaign), its measured wheels on their profiles of that campaign, followed to
/// `max_factor` × the longest Δx that starts there.
fn pair_paths(
    scenario: &Scenario,
    pairs: &[WheelPair],
    max_factor: f64,
    notes: &mut Vec<String>,
) -> Result<Vec<PairPath>, CalibrationError> {
    let fleet = &scenario.fleet;
    let mut starts: Vec<(String, chrono::NaiveDate)> = pairs
        .iter()
        .map(|p| (p.vehicle.clone(), p.from.date))
        .collect();
    starts.sort();
    starts.dedup();
    let mut vehicles = Vec::with_capacity(starts.len());
    for (vehicle, date) in &starts {
        let base = fleet
            .vehicles
            .iter()
            .find(|v| &v.id == vehicle)
            .ok_or_else(|| CalibrationError::Data(format!("{vehicle}: not in the fleet")))?;
        let mut v: Vehicle = base.clone();
        v.id = format!("{vehicle}@{date}");
        for p in pairs
            .iter()
            .filter(|p| &p.vehicle == vehicle && p.from.date == *date)
        {
            let wheel = &mut v.wheels[Vehicle::wheel_index(p.axle, p.side)];
            wheel.measured = Some(p.from.resolved.clone());
            wheel.diameter_m = p.from.diameter_mm * MM;
        }
        vehicles.push(v);
    }
    let mut calibration = scenario.clone();
    calibration.fleet.vehicles = vehicles;
    let until: Vec<f64> = starts
        .iter()
        .map(|(vehicle, date)| {
            pairs
                .iter()
                .filter(|p| &p.vehicle == vehicle && p.from.date == *date)
                .map(|p| p.distance_m)
                .fold(0.0, f64::max)
                * max_factor
        })
        .collect();
    let ReferenceWheelPaths {
        paths,
        stopped,
        measured_start,
    } = reference_wheel_paths(&calibration, &until)?;
    if measured_start.own_vehicles > 0 {
        notes.push(format!(
            "{} of {} campaign starts are more than {:.2} mm (measures or shape) from their \
             reference path and got trajectories of their own",
            measured_start.own_vehicles,
            starts.len(),
            measured_start.tolerance_m * 1e3
        ));
    }
    for ((vehicle, date), reason) in starts.iter().zip(&stopped) {
        if let Some(r) = reason {
            notes.push(format!(
                "{vehicle} from {date}: the reference trajectory stopped ({r}); factors \
                 beyond it have no prediction"
            ));
        }
    }
    Ok(pairs
        .iter()
        .map(|p| {
            let v = starts
                .iter()
                .position(|(vehicle, date)| vehicle == &p.vehicle && *date == p.from.date)
                .expect("every pair has its start");
            let path = paths[v][Vehicle::wheel_index(p.axle, p.side)].clone();
            let reach_m = path.last().map_or(0.0, |s| s.0);
            PairPath { path, reach_m }
        })
        .collect())
}

/// The scenario file `text` (read from `scenario_path`) with `[planner.wear_coefficient]`
/// set to `posterior`'s log-normal fit, and its network and fleet paths rebased to
/// `out_dir`, where the calibrated scenario is written. Comments and layout are kept.
pub fn calibrated_scenario_toml(
    text: &str,
    scenario_path: &std::path::Path,
    out_dir: &std::path::Path,
    posterior: &Posterior,
) -> Result<String, String> {
    use crate::fleet::campaign::relative_path;
    use toml_edit::{value, DocumentMut, Item, Table};
    let mut doc: DocumentMut = text
        .parse()
        .map_err(|e| format!("{}: {e}", scenario_path.display()))?;
    let base = scenario_path.parent().unwrap_or(std::path::Path::new("."));
    if let Some(header) = doc.get_mut("scenario").and_then(Item::as_table_mut) {
        for key in ["network", "fleet"] {
            if let Some(path) = header.get(key).and_then(Item::as_str) {
                let rebased = relative_path(&base.join(path), out_dir);
                header.insert(key, value(rebased.to_string_lossy().replace('\\', "/")));
            }
        }
    }
    if doc.get("planner").is_none() {
        doc.insert("planner", Item::Table(Table::new()));
    }
    let planner = doc
        .get_mut("planner")
        .and_then(Item::as_table_mut)
        .ok_or_else(|| format!("{}: [planner] is not a table", scenario_path.display()))?;
    let mut coefficient = Table::new();
    coefficient.insert("log_sd", value(round6(posterior.log_sd)));
    coefficient.insert("median", value(round6(posterior.log_mean.exp())));
    coefficient.decor_mut().set_prefix(
        "\n# Calibrated by `railwear calibrate` (importance sampling; see calibration.md): the\n\
         # posterior's log-normal fit.\n",
    );
    planner.insert("wear_coefficient", Item::Table(coefficient));
    Ok(doc.to_string())
}

/// `x` to 6 significant decimals (what the file needs; the draws' Monte Carlo error is
/// far larger).
fn round6(x: f64) -> f64 {
    (x * 1e6).round() / 1e6
}
