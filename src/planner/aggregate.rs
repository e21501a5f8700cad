//! The fold of a [`PlanResult`] into a [`Forecast`]: the distributions over the Monte Carlo
//! samples that the report writes.
//!
//! * **Order.** Records are folded in ascending sample index (a sorted view; the input
//!   order does not matter), and within a record in the order of its rows. Floating-point
//!   sums depend on their order, so this makes the forecast of a merged result bit for bit
//!   the forecast of one run ([`crate::stats`]). A result holding a sample twice is refused.
//! * **Failed samples** are excluded from every distribution and listed in
//!   [`Forecast::failures`]; samples not run (`--max-minutes`) are listed in
//!   [`Forecast::not_run`].
//! * **Wheel manifolds** pool every [`WheelObservation`](super::record::WheelObservation) of
//!   a wheel class and snapshot — all vehicles of all samples — on the class's grid: the
//!   fleet's distribution of that wheel position's depth profile. Rail manifolds are per
//!   rail and snapshot. Each manifold is built, summarised and dropped in turn (classes on
//!   rayon's threads, each in its fixed pooled order, so the thread count changes no bit);
//!   peak memory is one manifold per thread (exact quantiles keep every value:
//!   observations × grid points × 8 bytes).
//! * **Measures** (Sd, Sh, qR, radius loss, diameter per class and snapshot; vertical, side,
//!   45° wear and worn area per rail and snapshot) get mean, standard deviation and p05,
//!   p50, p95 ([`Spread`]).
//! * **Time to limit** per class: the fraction of wheels that reached a limit within the
//!   horizon, with its binomial standard error √(f(1 − f)/n); censored wheels (limit not
//!   reached by the horizon) count in that fraction's denominator and are **excluded** from
//!   the quantiles of days and distance, which therefore describe the wheels that did reach
//!   a limit (no Kaplan–Meier estimate is attempted).
//! * **Workshop load** per calendar month of 30.4375 days (365.25 / 12) from day 0; an event
//!   on day d falls in month ⌊d / 30.4375⌋ + 1, an event on the horizon day itself in the
//!   last month. Per sample: wheelsets turned (sum of `wheelsets`), vehicle visits (number of
//!   turning events; a vehicle turned twice in a month counts twice) and volume turned off;
//!   then their spread across the samples that did not fail (a sample without turnings
//!   contributes zeros). Events outside [0, horizon] are counted in
//!   [`Forecast::workshop_events_outside`] and left out of the months.
//!
//! Units: SI as in the records (m, m², m³, days for times); quantiles are Hyndman & Fan
//! definition 7 ([`crate::stats::quantile_sorted`]); variances are unbiased (n − 1).

use std::collections::BTreeSet;

use super::record::{
    CacheStats, PlanLayout, PlanResult, SampleOutcome, SampleOutput, SampleRecord, SampledInputs,
    WheelClassInfo,
};
use crate::stats::manifold::PositionSummary;
use crate::stats::{Manifold, MeanVariance, SampleSet};

/// Days of a report month: a Julian year over twelve.
pub const DAYS_PER_MONTH: f64 = 365.25 / 12.0;
/// Longest horizon the monthly workshop load is binned for (1000 years).
pub const MAX_MONTHS: usize = 12_000;

/// Mean, standard deviation and quantiles of a set of values.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Spread {
    pub count: u64,
    pub mean: f64,
    /// Sample standard deviation (n − 1); NaN below two values.
    pub sd: f64,
    pub p05: f64,
    pub p50: f64,
    pub p95: f64,
}

impl Spread {
    /// The spread of `values`, accumulated in the given order.
    pub fn of(values: &[f64]) -> Spread {
        let mut moments = MeanVariance::new();
        let mut set = SampleSet::new();
        for &v in values {
            moments.push(v);
            set.push(v);
        }
        Spread {
            count: moments.count(),
            mean: moments.mean(),
            sd: moments.std_dev(),
            p05: set.quantile(0.05),
            p50: set.quantile(0.5),
            p95: set.quantile(0.95),
        }
    }
}

/// Distributions of one wheel class's measures at one snapshot, m.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WheelMeasureSpread {
    pub sd: Spread,
    /// The estimated numerical error of each wheel's Sd ([`crate::planner::numerical_error`]).
    pub sd_error: Spread,
    pub sh: Spread,
    pub qr: Spread,
    pub radius_loss: Spread,
    pub diameter: Spread,
}

/// Distributions of one rail's wear at one snapshot (m; area m²).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RailMeasureSpread {
    pub vertical: Spread,
    pub side: Spread,
    pub wear_45: Spread,
    pub worn_area: Spread,
    /// The estimated numerical errors of the side wear and the worn area.
    pub side_error: Spread,
    pub worn_area_error: Spread,
}

/// Time to the first reprofiling limit of one wheel class.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LimitSpread {
    /// Wheels observed (reached + censored).
    pub wheels: u64,
    pub reached: u64,
    /// reached / wheels (NaN without wheels) and its binomial standard error.
    pub fraction: f64,
    pub fraction_se: f64,
    /// Days and distance (m) to the limit, among the wheels that reached it.
    pub days: Spread,
    pub distance_m: Spread,
}

/// Workshop load of one month across the samples.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MonthLoad {
    /// 1-based.
    pub month: u32,
    pub start_day: f64,
    pub wheelsets: Spread,
    pub vehicle_visits: Spread,
    /// Material turned off, m³.
    pub volume_m3: Spread,
}

/// One sample's inputs and outcome.
#[derive(Debug, Clone, PartialEq)]
pub struct SampleRow {
    pub sample: u32,
    pub inputs: SampledInputs,
    pub failed: bool,
}

/// A failed sample.
#[derive(Debug, Clone, PartialEq)]
pub struct FailureRow {
    pub sample: u32,
    pub stage: String,
    pub reason: String,
}

/// Everything the report writes, folded from a [`PlanResult`].
#[derive(Debug, Clone, PartialEq)]
pub struct Forecast {
    pub layout: PlanLayout,
    pub shard: String,
    /// Every record's inputs, ascending by sample.
    pub samples: Vec<SampleRow>,
    pub failures: Vec<FailureRow>,
    /// Plan samples not run, ascending.
    pub not_run: Vec<u32>,
    pub cache: CacheStats,
    /// `[class][snapshot][grid point]`: depth (m) over the class grid, position = s (m).
    pub wheel_manifolds: Vec<Vec<Vec<PositionSummary>>>,
    /// `[rail][snapshot][grid point]`.
    pub rail_manifolds: Vec<Vec<Vec<PositionSummary>>>,
    /// `[class][snapshot]`.
    pub wheel_measures: Vec<Vec<WheelMeasureSpread>>,
    /// `[rail][snapshot]`.
    pub rail_measures: Vec<Vec<RailMeasureSpread>>,
    /// `[class]`.
    pub time_to_limit: Vec<LimitSpread>,
    /// One entry per month of the horizon.
    pub workshop: Vec<MonthLoad>,
    pub workshop_events_outside: u64,
    /// How the fleet's measured wheels started.
    pub measured_start: crate::planner::record::MeasuredStart,
}

/// A result that cannot be folded: it contradicts its own layout.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum FoldError {
    #[error("sample {sample} appears more than once in the result")]
    DuplicateSample { sample: u32 },
    #[error("sample {sample}: {field} = {value}, but the layout has only {len} of them")]
    Index {
        sample: u32,
        field: String,
        value: usize,
        len: usize,
    },
    #[error("sample {sample}: {field} has {got} depths, but its grid has {expected} points")]
    GridLength {
        sample: u32,
        field: String,
        got: usize,
        expected: usize,
    },
    #[error("layout grid of {owner}: {field} has {got} points, s_m has {expected}")]
    Grid {
        owner: String,
        field: &'static str,
        got: usize,
        expected: usize,
    },
    #[error(
        "layout horizon_days = {horizon_days} needs more than {MAX_MONTHS} report months \
         (or is not a finite, non-negative number)"
    )]
    Horizon { horizon_days: f64 },
}

/// The records of a result in ascending sample order (a view; the result is not changed).
pub fn records_in_order(result: &PlanResult) -> Vec<&SampleRecord> {
    let mut view: Vec<&SampleRecord> = result.records.iter().collect();
    view.sort_by_key(|r| r.sample);
    view
}

/// Checks that a result agrees with its own layout: no sample twice, grids of consistent
/// length, every index in range and every depth profile on its grid. Folding and the
/// tables rely on it (they index the layout with the records' indices).
pub fn check_result(result: &PlanResult) -> Result<(), FoldError> {
    let view = records_in_order(result);
    if let Some(w) = view.windows(2).find(|w| w[0].sample == w[1].sample) {
        return Err(FoldError::DuplicateSample {
            sample: w[0].sample,
        });
    }
    check_grids(&result.layout)?;
    for (sample, out) in done_outputs(&view) {
        check_output(&result.layout, sample, out)?;
    }
    Ok(())
}

/// The outputs of the samples that did not fail, ascending by sample.
fn done_outputs<'a>(view: &[&'a SampleRecord]) -> Vec<(u32, &'a SampleOutput)> {
    view.iter()
        .filter_map(|r| match &r.outcome {
            SampleOutcome::Done(out) => Some((r.sample, out)),
            SampleOutcome::Failed(_) => None,
        })
        .collect()
}

impl Forecast {
    /// Index of the last snapshot (the horizon).
    pub fn last_snapshot(&self) -> Option<usize> {
        self.layout.snapshot_days.len().checked_sub(1)
    }

    /// The wheel class of the layout with the lowest mean Sd at the horizon among those
    /// `keep` accepts (ties: the lower index).
    pub fn worst_class(&self, keep: impl Fn(&WheelClassInfo) -> bool) -> Option<usize> {
        let last = self.last_snapshot()?;
        self.layout
            .wheel_classes
            .iter()
            .enumerate()
            .filter(|(_, c)| keep(c))
            .filter_map(|(c, _)| Some((c, self.wheel_measures.get(c)?.get(last)?.sd.mean)))
            .filter(|(_, sd)| sd.is_finite())
            .min_by(|a, b| a.1.total_cmp(&b.1).then(a.0.cmp(&b.0)))
            .map(|(c, _)| c)
    }

    /// The rails with a median side wear at the horizon, most worn first (ties: the lower
    /// index).
    pub fn rails_by_side_wear(&self) -> Vec<usize> {
        let Some(last) = self.last_snapshot() else {
            return Vec::new();
        };
        let mut rails: Vec<(usize, f64)> = self
            .rail_measures
            .iter()
            .zip(&self.layout.rails)
            .enumerate()
            .filter_map(|(r, (m, _))| Some((r, m.get(last)?.side.p50)))
            .filter(|(_, v)| v.is_finite())
            .collect();
        rails.sort_by(|a, b| b.1.total_cmp(&a.1).then(a.0.cmp(&b.0)));
        rails.into_iter().map(|(r, _)| r).collect()
    }

    /// Folds `result` (see the module documentation for order, failures and units).
    pub fn fold(result: &PlanResult) -> Result<Forecast, FoldError> {
        check_result(result)?;
        let layout = &result.layout;
        let view = records_in_order(result);
        let done = done_outputs(&view);
        let mut not_run: Vec<u32> = result
            .not_run
            .iter()
            .copied()
            .collect::<BTreeSet<_>>()
            .into_iter()
            .collect();
        not_run.retain(|s| view.binary_search_by_key(s, |r| r.sample).is_err());
        let (workshop, outside) = workshop_load(layout, &done)?;
        Ok(Forecast {
            layout: layout.clone(),
            shard: result.shard.clone(),
            samples: sample_rows(&view),
            failures: failure_rows(&view),
            not_run,
            cache: result.cache,
            wheel_manifolds: wheel_manifolds(layout, &done),
            rail_manifolds: rail_manifolds(layout, &done),
            wheel_measures: wheel_measure_spreads(layout, &done),
            rail_measures: rail_measure_spreads(layout, &done),
            time_to_limit: limit_spreads(layout, &done),
            workshop,
            workshop_events_outside: outside,
            measured_start: result.measured_start,
        })
    }

    /// Samples that completed.
    pub fn samples_done(&self) -> usize {
        self.samples.iter().filter(|s| !s.failed).count()
    }
}

fn sample_rows(view: &[&SampleRecord]) -> Vec<SampleRow> {
    view.iter()
        .map(|r| SampleRow {
            sample: r.sample,
            inputs: r.inputs.clone(),
            failed: matches!(r.outcome, SampleOutcome::Failed(_)),
        })
        .collect()
}

fn failure_rows(view: &[&SampleRecord]) -> Vec<FailureRow> {
    view.iter()
        .filter_map(|r| match &r.outcome {
            SampleOutcome::Failed(f) => Some(FailureRow {
                sample: r.sample,
                stage: f.stage.clone(),
                reason: f.reason.clone(),
            }),
            SampleOutcome::Done(_) => None,
        })
        .collect()
}

/// An index of a row that must be below `len`.
fn index(sample: u32, field: String, value: usize, len: usize) -> Result<(), FoldError> {
    if value < len {
        Ok(())
    } else {
        Err(FoldError::Index {
            sample,
            field,
            value,
            len,
        })
    }
}

fn grid_length(sample: u32, field: String, got: usize, expected: usize) -> Result<(), FoldError> {
    if got == expected {
        Ok(())
    } else {
        Err(FoldError::GridLength {
            sample,
            field,
            got,
            expected,
        })
    }
}

/// Checks that every grid's five arrays have the same length.
fn check_grids(layout: &PlanLayout) -> Result<(), FoldError> {
    let wheels = layout.wheel_classes.iter().map(|c| (&c.label, &c.grid));
    let rails = layout.rails.iter().map(|r| (&r.label, &r.grid));
    for (owner, g) in wheels.chain(rails) {
        let arrays = [
            ("y_m", g.y_m.len()),
            ("z_m", g.z_m.len()),
            ("inward_y", g.inward_y.len()),
            ("inward_z", g.inward_z.len()),
        ];
        if let Some(&(field, got)) = arrays.iter().find(|(_, n)| *n != g.s_m.len()) {
            return Err(FoldError::Grid {
                owner: owner.clone(),
                field,
                got,
                expected: g.s_m.len(),
            });
        }
    }
    Ok(())
}

/// Checks every index and depth count of a sample's output against the layout.
fn check_output(layout: &PlanLayout, s: u32, out: &SampleOutput) -> Result<(), FoldError> {
    let (nc, nr, nv) = (
        layout.wheel_classes.len(),
        layout.rails.len(),
        layout.vehicles.len(),
    );
    let nt = layout.snapshot_days.len();
    for (k, o) in out.wheel_profiles.iter().enumerate() {
        index(s, format!("wheel_profiles[{k}].vehicle"), o.vehicle, nv)?;
        index(s, format!("wheel_profiles[{k}].class"), o.class, nc)?;
        index(s, format!("wheel_profiles[{k}].snapshot"), o.snapshot, nt)?;
        let expected = layout.wheel_classes[o.class].grid.len();
        grid_length(
            s,
            format!("wheel_profiles[{k}].depth_m"),
            o.depth_m.len(),
            expected,
        )?;
    }
    for (k, o) in out.rail_profiles.iter().enumerate() {
        index(s, format!("rail_profiles[{k}].rail"), o.rail, nr)?;
        index(s, format!("rail_profiles[{k}].snapshot"), o.snapshot, nt)?;
        let expected = layout.rails[o.rail].grid.len();
        grid_length(
            s,
            format!("rail_profiles[{k}].depth_m"),
            o.depth_m.len(),
            expected,
        )?;
    }
    for (k, m) in out.wheel_measures.iter().enumerate() {
        index(s, format!("wheel_measures[{k}].vehicle"), m.vehicle, nv)?;
        index(s, format!("wheel_measures[{k}].class"), m.class, nc)?;
        index(s, format!("wheel_measures[{k}].snapshot"), m.snapshot, nt)?;
    }
    for (k, m) in out.rail_measures.iter().enumerate() {
        index(s, format!("rail_measures[{k}].rail"), m.rail, nr)?;
        index(s, format!("rail_measures[{k}].snapshot"), m.snapshot, nt)?;
    }
    for (k, t) in out.time_to_limit.iter().enumerate() {
        index(s, format!("time_to_limit[{k}].vehicle"), t.vehicle, nv)?;
        index(s, format!("time_to_limit[{k}].class"), t.class, nc)?;
    }
    for (k, t) in out.turnings.iter().enumerate() {
        index(s, format!("turnings[{k}].vehicle"), t.vehicle, nv)?;
    }
    Ok(())
}

/// Summaries of a manifold on `grid` built from `samples` in the given order.
fn manifold_of(grid: &[f64], samples: &[&[f64]]) -> Vec<PositionSummary> {
    let mut m = Manifold::new(grid.to_vec());
    for s in samples {
        // Lengths were checked against the grid in `check_output`.
        let _ = m.push(s);
    }
    m.summaries()
}

/// Manifolds of every item (class or rail) and snapshot from the pooled observations; items
/// run in parallel (each manifold is independent and built in the pooled order, so the
/// thread count does not change a bit).
fn manifolds(grids: &[&[f64]], pooled: &[Vec<Vec<&[f64]>>]) -> Vec<Vec<Vec<PositionSummary>>> {
    use rayon::prelude::*;
    pooled
        .par_iter()
        .zip(grids)
        .map(|(per_t, grid)| per_t.iter().map(|obs| manifold_of(grid, obs)).collect())
        .collect()
}

fn wheel_manifolds(
    layout: &PlanLayout,
    done: &[(u32, &SampleOutput)],
) -> Vec<Vec<Vec<PositionSummary>>> {
    let nt = layout.snapshot_days.len();
    let mut pooled: Vec<Vec<Vec<&[f64]>>> = vec![vec![Vec::new(); nt]; layout.wheel_classes.len()];
    for (_, out) in done {
        for o in &out.wheel_profiles {
            pooled[o.class][o.snapshot].push(&o.depth_m);
        }
    }
    let grids: Vec<&[f64]> = layout
        .wheel_classes
        .iter()
        .map(|c| c.grid.s_m.as_slice())
        .collect();
    manifolds(&grids, &pooled)
}

fn rail_manifolds(
    layout: &PlanLayout,
    done: &[(u32, &SampleOutput)],
) -> Vec<Vec<Vec<PositionSummary>>> {
    let nt = layout.snapshot_days.len();
    let mut pooled: Vec<Vec<Vec<&[f64]>>> = vec![vec![Vec::new(); nt]; layout.rails.len()];
    for (_, out) in done {
        for o in &out.rail_profiles {
            pooled[o.rail][o.snapshot].push(&o.depth_m);
        }
    }
    let grids: Vec<&[f64]> = layout.rails.iter().map(|r| r.grid.s_m.as_slice()).collect();
    manifolds(&grids, &pooled)
}

fn wheel_measure_spreads(
    layout: &PlanLayout,
    done: &[(u32, &SampleOutput)],
) -> Vec<Vec<WheelMeasureSpread>> {
    let rows = done.iter().flat_map(|(_, out)| {
        out.wheel_measures.iter().map(|m| {
            let row = [
                m.sd_m,
                m.sh_m,
                m.qr_m,
                m.radius_loss_m,
                m.diameter_m,
                m.sd_error_m,
            ];
            (m.class, m.snapshot, row)
        })
    });
    spreads_by(layout.wheel_classes.len(), layout.snapshot_days.len(), rows)
        .into_iter()
        .map(|per_t| {
            per_t
                .into_iter()
                .map(
                    |[sd, sh, qr, radius_loss, diameter, sd_error]| WheelMeasureSpread {
                        sd,
                        sd_error,
                        sh,
                        qr,
                        radius_loss,
                        diameter,
                    },
                )
                .collect()
        })
        .collect()
}

/// The spread of each of `N` measures per (item, snapshot) over the rows (item, snapshot,
/// values) in their order: the values of one (item, snapshot) are collected in row order,
/// then summarised ([`Spread::of`]).
fn spreads_by<const N: usize>(
    items: usize,
    snapshots: usize,
    rows: impl Iterator<Item = (usize, usize, [f64; N])>,
) -> Vec<Vec<[Spread; N]>> {
    let mut values: Vec<Vec<[Vec<f64>; N]>> =
        vec![vec![std::array::from_fn(|_| Vec::new()); snapshots]; items];
    for (item, snapshot, row) in rows {
        let v = &mut values[item][snapshot];
        v.iter_mut().zip(row).for_each(|(list, x)| list.push(x));
    }
    values
        .iter()
        .map(|per_t| {
            per_t
                .iter()
                .map(|v| std::array::from_fn(|k| Spread::of(&v[k])))
                .collect()
        })
        .collect()
}

fn rail_measure_spreads(
    layout: &PlanLayout,
    done: &[(u32, &SampleOutput)],
) -> Vec<Vec<RailMeasureSpread>> {
    let rows = done.iter().flat_map(|(_, out)| {
        out.rail_measures.iter().map(|m| {
            let row = [
                m.vertical_wear_m,
                m.side_wear_m,
                m.wear_45_m,
                m.worn_area_m2,
                m.side_wear_error_m,
                m.worn_area_error_m2,
            ];
            (m.rail, m.snapshot, row)
        })
    });
    spreads_by(layout.rails.len(), layout.snapshot_days.len(), rows)
        .into_iter()
        .map(|per_t| {
            per_t
                .into_iter()
                .map(
                    |[vertical, side, wear_45, worn_area, side_error, worn_area_error]| {
                        RailMeasureSpread {
                            vertical,
                            side,
                            wear_45,
                            worn_area,
                            side_error,
                            worn_area_error,
                        }
                    },
                )
                .collect()
        })
        .collect()
}

fn limit_spreads(layout: &PlanLayout, done: &[(u32, &SampleOutput)]) -> Vec<LimitSpread> {
    let nc = layout.wheel_classes.len();
    let mut wheels = vec![0u64; nc];
    let mut days: Vec<Vec<f64>> = vec![Vec::new(); nc];
    let mut distance: Vec<Vec<f64>> = vec![Vec::new(); nc];
    for (_, out) in done {
        for t in &out.time_to_limit {
            wheels[t.class] += 1;
            if let Some(d) = t.days {
                days[t.class].push(d);
                distance[t.class].push(t.distance_m);
            }
        }
    }
    (0..nc)
        .map(|c| {
            let n = wheels[c];
            let reached = days[c].len() as u64;
            let (fraction, fraction_se) = binomial_fraction(reached, n);
            LimitSpread {
                wheels: n,
                reached,
                fraction,
                fraction_se,
                days: Spread::of(&days[c]),
                distance_m: Spread::of(&distance[c]),
            }
        })
        .collect()
}

/// `k / n` and its binomial standard error √(f(1 − f)/n); NaN for `n = 0`.
pub fn binomial_fraction(k: u64, n: u64) -> (f64, f64) {
    if n == 0 {
        return (f64::NAN, f64::NAN);
    }
    let f = k as f64 / n as f64;
    (f, (f * (1.0 - f) / n as f64).sqrt())
}

/// Number of report months of a horizon (at least one).
pub fn month_count(horizon_days: f64) -> Result<usize, FoldError> {
    let months = (horizon_days / DAYS_PER_MONTH).ceil();
    if !(months >= 0.0 && months <= MAX_MONTHS as f64) {
        return Err(FoldError::Horizon { horizon_days });
    }
    Ok((months as usize).max(1))
}

/// The 0-based month of an event on `day`, `None` outside [0, horizon].
pub fn month_of(day: f64, horizon_days: f64, months: usize) -> Option<usize> {
    if !(day >= 0.0 && day <= horizon_days) {
        return None;
    }
    Some(((day / DAYS_PER_MONTH).floor() as usize).min(months.saturating_sub(1)))
}

/// Monthly workshop load across the samples, and the number of events outside the horizon.
fn workshop_load(
    layout: &PlanLayout,
    done: &[(u32, &SampleOutput)],
) -> Result<(Vec<MonthLoad>, u64), FoldError> {
    let months = month_count(layout.horizon_days)?;
    // [month] → per-sample values in sample order.
    let mut wheelsets: Vec<Vec<f64>> = vec![Vec::with_capacity(done.len()); months];
    let mut visits = wheelsets.clone();
    let mut volume = wheelsets.clone();
    let mut outside = 0u64;
    for (_, out) in done {
        let mut w = vec![0u64; months];
        let mut v = vec![0u64; months];
        let mut m3 = vec![0.0f64; months];
        for t in &out.turnings {
            match month_of(t.day, layout.horizon_days, months) {
                Some(m) => {
                    w[m] += u64::from(t.wheelsets);
                    v[m] += 1;
                    m3[m] += t.volume_removed_m3;
                }
                None => outside += 1,
            }
        }
        for m in 0..months {
            wheelsets[m].push(w[m] as f64);
            visits[m].push(v[m] as f64);
            volume[m].push(m3[m]);
        }
    }
    let loads = (0..months)
        .map(|m| MonthLoad {
            month: m as u32 + 1,
            start_day: m as f64 * DAYS_PER_MONTH,
            wheelsets: Spread::of(&wheelsets[m]),
            vehicle_visits: Spread::of(&visits[m]),
            volume_m3: Spread::of(&volume[m]),
        })
        .collect();
    Ok((loads, outside))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn months_bin_by_julian_month_with_the_horizon_in_the_last() {
        // 365.25 days = exactly 12 months.
        assert_eq!(month_count(365.25).unwrap(), 12);
        assert_eq!(month_count(365.3).unwrap(), 13);
        assert_eq!(month_count(0.0).unwrap(), 1);
        assert!(month_count(f64::NAN).is_err());
        assert!(month_count(1e300).is_err());
        assert_eq!(month_of(0.0, 365.25, 12), Some(0));
        assert_eq!(month_of(30.4374, 365.25, 12), Some(0));
        assert_eq!(month_of(30.4375, 365.25, 12), Some(1));
        assert_eq!(month_of(365.25, 365.25, 12), Some(11));
        assert_eq!(month_of(365.26, 365.25, 12), None);
        assert_eq!(month_of(-1.0, 365.25, 12), None);
        assert_eq!(month_of(f64::NAN, 365.25, 12), None);
    }

    #[test]
    fn binomial_standard_error() {
        let (f, se) = binomial_fraction(3, 12);
        assert_eq!(f, 0.25);
        assert!((se - (0.25f64 * 0.75 / 12.0).sqrt()).abs() < 1e-15);
        assert!(binomial_fraction(0, 0).0.is_nan());
    }
}
