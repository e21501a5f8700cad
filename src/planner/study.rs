//! The reprofiling-interval study: the same forecast under preventive turning intervals, with
//! the wear trajectories shared (the policy decides when wheels are turned, not how they
//! wear). Per interval, over the samples:
//!
//! * **wheel life**, km: the km a wheel runs from new to the scrap diameter — the mean km
//!   between turnings times the turnings the diameter allows, (D₀ − D_scrap) / mean cut;
//! * **material turned off** per 1000 km of running, cm³ (all wheels of the fleet);
//! * **probability of reaching a limit before the interval**: the share of workshop visits
//!   caused by a limit rather than the interval;
//! * **workshop load**: wheelsets turned per month (30.4375 days).
//!
//! Each figure is the mean over the successful samples, with the 5th and 95th percentiles
//! over samples for wheel life and workshop load.

use crate::planner::record::{PlanResult, SampleOutcome};
use crate::stats::{quantile_sorted, MeanVariance};

/// Days per month of the workshop-load figure.
const DAYS_PER_MONTH: f64 = 30.4375;

/// One interval's figures.
#[derive(Debug, Clone, PartialEq)]
pub struct IntervalFigures {
    /// The preventive interval, m (`None`: limits only).
    pub interval_m: Option<f64>,
    pub samples: usize,
    pub wheel_life_m: Summary,
    pub volume_per_1000km_m3: f64,
    pub limit_before_interval: f64,
    pub wheelsets_per_month: Summary,
}

/// Mean and 5–95 % band over samples.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Summary {
    pub mean: f64,
    pub p05: f64,
    pub p95: f64,
}

fn summary(values: &mut [f64]) -> Summary {
    let finite: Vec<f64> = values.iter().copied().filter(|v| v.is_finite()).collect();
    if finite.is_empty() {
        return Summary {
            mean: f64::NAN,
            p05: f64::NAN,
            p95: f64::NAN,
        };
    }
    let mut sorted = finite.clone();
    sorted.sort_by(f64::total_cmp);
    let mut m = MeanVariance::new();
    finite.iter().for_each(|v| m.push(*v));
    Summary {
        mean: m.mean(),
        p05: quantile_sorted(&sorted, 0.05),
        p95: quantile_sorted(&sorted, 0.95),
    }
}

/// The figures of one interval's plan result. `usable_diameter_m` is D₀ − D_scrap.
pub fn interval_figures(
    result: &PlanResult,
    interval_m: Option<f64>,
    usable_diameter_m: f64,
) -> IntervalFigures {
    let months = (result.layout.horizon_days / DAYS_PER_MONTH).max(1e-9);
    let mut lives = Vec::new();
    let mut loads = Vec::new();
    let (mut volume, mut distance) = (0.0, 0.0);
    let (mut visits, mut by_limit) = (0usize, 0usize);
    let mut samples = 0;
    let mut records: Vec<_> = result.records.iter().collect();
    records.sort_by_key(|r| r.sample);
    for r in records {
        let SampleOutcome::Done(out) = &r.outcome else {
            continue;
        };
        samples += 1;
        let fleet_km: f64 = final_distances(out, result.layout.vehicles.len())
            .iter()
            .sum();
        distance += fleet_km;
        let turned: f64 = out.turnings.iter().map(|t| f64::from(t.wheelsets)).sum();
        loads.push(turned / months);
        volume += out
            .turnings
            .iter()
            .map(|t| t.volume_removed_m3)
            .sum::<f64>();
        visits += out.turnings.len();
        by_limit += out
            .turnings
            .iter()
            .filter(|t| t.reason != "interval")
            .count();
        let cuts: Vec<f64> = out
            .turnings
            .iter()
            .filter(|t| !t.scrapped)
            .map(|t| t.diameter_loss_m)
            .collect();
        if !cuts.is_empty() {
            let mean_cut = cuts.iter().sum::<f64>() / cuts.len() as f64;
            let km_per_turning = fleet_km / out.turnings.len() as f64;
            lives.push(km_per_turning * usable_diameter_m / mean_cut);
        }
    }
    IntervalFigures {
        interval_m,
        samples,
        wheel_life_m: summary(&mut lives),
        volume_per_1000km_m3: if distance > 0.0 {
            volume / distance * 1e6
        } else {
            f64::NAN
        },
        limit_before_interval: if visits > 0 {
            by_limit as f64 / visits as f64
        } else {
            0.0
        },
        wheelsets_per_month: summary(&mut loads),
    }
}

/// Odometer of every vehicle at the last snapshot, m.
fn final_distances(out: &crate::planner::record::SampleOutput, vehicles: usize) -> Vec<f64> {
    let mut d = vec![0.0; vehicles];
    for m in &out.wheel_measures {
        if let Some(v) = d.get_mut(m.vehicle) {
            *v = f64::max(*v, m.distance_m);
        }
    }
    d
}
