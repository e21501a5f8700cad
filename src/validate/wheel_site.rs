//! Wheel sites of the field validation: a fleet's measured wheel wear, as the distance its
//! wheels take to reach a maintenance limit (seed 002: the Minuetto's S1002 wheels on the
//! mean line reach a flange thickness Sd of 22 mm after about 80 000 km). Each site is a
//! bundled planner scenario; its reference wheel trajectory (the planner's own: vehicle-mean
//! wheel, the friction collective's most probable state, median wear factor, no turning,
//! [`crate::planner::reference::reference_wheel_path`]) is run from new until the measure
//! reaches the limit, and the distance is read by linear interpolation between wear steps.
//!
//! ```toml
//! [[wheel_site]]
//! name = "Minuetto, S1002 on the mean line"
//! scenario = "minuetto_scenario.toml"   # relative to this file
//! measure = "sd_mm"                     # sd_mm (falls to the limit) | qr_mm (falls)
//!                                       # | sh_mm (rises)
//! limit = 22.0                          # in the measure's unit
//! measured_km = 80000.0                 # the field's distance to the limit
//! ratio_band = [0.75, 1.25]             # accepted predicted/measured distance
//! max_km = 240000.0                     # stop there if the limit is not reached
//!                                       # (default 3 × measured)
//! source = "seed 002 §5"
//! ```
//!
//! Units as in the keys (mm, km); every bad value is an error naming the file, the key and
//! the value.

use std::path::{Path, PathBuf};

use serde::Deserialize;

use super::spec::ValidationFileError;
use crate::planner::reference::reference_wheel_path;
use crate::planner::trajectory::WheelState;
use crate::profile::MM;
use crate::scenario::Scenario;

/// Largest distance a wheel site may run (km): 10⁶, ten times a wheel's life between
/// turnings on any of the seeds' fleets; a bound against runs without end, not a model.
pub const MAX_WHEEL_SITE_KM: f64 = 1e6;
/// `max_km` as a multiple of `measured_km` when not given.
pub const DEFAULT_MAX_FACTOR: f64 = 3.0;

/// The wheel measure a site compares (EN 15313).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum WheelMeasure {
    /// Flange thickness Sd (mm); wear makes it fall to the limit.
    SdMm,
    /// Flange height Sh (mm); wear makes it rise to the limit.
    ShMm,
    /// qR (mm); wear makes it fall to the limit.
    QrMm,
}

impl WheelMeasure {
    pub fn label(self) -> &'static str {
        match self {
            WheelMeasure::SdMm => "Sd [mm]",
            WheelMeasure::ShMm => "Sh [mm]",
            WheelMeasure::QrMm => "qR [mm]",
        }
    }

    /// The measure of `state` in mm.
    pub fn of(self, state: &WheelState) -> f64 {
        match self {
            WheelMeasure::SdMm => state.sd_m / MM,
            WheelMeasure::ShMm => state.sh_m / MM,
            WheelMeasure::QrMm => state.qr_m / MM,
        }
    }

    /// Whether `value_mm` has reached `limit_mm` (from above for Sd and qR, from below for Sh).
    pub fn reached(self, value_mm: f64, limit_mm: f64) -> bool {
        match self {
            WheelMeasure::SdMm | WheelMeasure::QrMm => value_mm <= limit_mm,
            WheelMeasure::ShMm => value_mm >= limit_mm,
        }
    }
}

/// One wheel site, its paths resolved.
#[derive(Debug, Clone, PartialEq)]
pub struct WheelSite {
    pub name: String,
    pub scenario: PathBuf,
    pub measure: WheelMeasure,
    pub limit_mm: f64,
    pub measured_km: f64,
    pub ratio_band: [f64; 2],
    pub max_km: f64,
    pub source: String,
    pub note: Option<String>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct WheelSiteSpec {
    name: String,
    scenario: String,
    measure: WheelMeasure,
    limit: f64,
    measured_km: f64,
    ratio_band: [f64; 2],
    #[serde(default)]
    max_km: Option<f64>,
    source: String,
    #[serde(default)]
    note: Option<String>,
}

/// Checks wheel site `i` of `file`.
pub(super) fn wheel_site(
    file: &Path,
    i: usize,
    s: WheelSiteSpec,
    base: &Path,
) -> Result<WheelSite, ValidationFileError> {
    let invalid = |k: &str, value: String, requirement: String| ValidationFileError::Invalid {
        file: file.to_path_buf(),
        key: format!("wheel_site[{i}].{k}"),
        value,
        requirement,
    };
    let positive = |k: &str, v: f64, max: f64| {
        if v.is_finite() && v > 0.0 && v <= max {
            Ok(v)
        } else {
            Err(invalid(
                k,
                v.to_string(),
                format!("must be positive and at most {max}"),
            ))
        }
    };
    // 100 mm: above every wheel measure of a real profile (Sh ≈ 28–36 mm).
    let limit_mm = positive("limit", s.limit, 100.0)?;
    let measured_km = positive("measured_km", s.measured_km, MAX_WHEEL_SITE_KM)?;
    let max_km = match s.max_km {
        Some(m) => positive("max_km", m, MAX_WHEEL_SITE_KM)?,
        None => (DEFAULT_MAX_FACTOR * measured_km).min(MAX_WHEEL_SITE_KM),
    };
    let [lo, hi] = s.ratio_band;
    if !(lo.is_finite() && hi.is_finite() && 0.0 < lo && lo < hi) {
        return Err(invalid(
            "ratio_band",
            format!("[{lo}, {hi}]"),
            "must be [low, high] with 0 < low < high".into(),
        ));
    }
    Ok(WheelSite {
        name: s.name,
        scenario: base.join(s.scenario),
        measure: s.measure,
        limit_mm,
        measured_km,
        ratio_band: s.ratio_band,
        max_km,
        source: s.source,
        note: s.note,
    })
}

/// One wheel site's run: the measure against distance along the reference trajectory, and
/// the distance at which it reached the limit (`None` if it did not by `max_km` × scale).
#[derive(Debug, Clone, PartialEq)]
pub struct WheelSiteResult {
    pub site: WheelSite,
    /// (km, measure in mm) at every wear step.
    pub curve: Vec<(f64, f64)>,
    pub reached_km: Option<f64>,
    pub seconds: f64,
}

impl WheelSiteResult {
    /// Predicted over measured distance (NaN when the limit was not reached).
    pub fn ratio(&self) -> f64 {
        self.reached_km
            .map_or(f64::NAN, |km| km / self.site.measured_km)
    }

    pub fn within_band(&self) -> bool {
        let [lo, hi] = self.site.ratio_band;
        (lo..=hi).contains(&self.ratio())
    }
}

/// Runs a wheel site to its limit, or to `max_km` × `scale`.
pub fn run_wheel_site(site: &WheelSite, scale: f64) -> Result<WheelSiteResult, String> {
    let started = std::time::Instant::now();
    let scenario = Scenario::load(&site.scenario).map_err(|e| e.to_string())?;
    let (measure, limit) = (site.measure, site.limit_mm);
    let path = reference_wheel_path(
        &scenario,
        &|s: &WheelState| measure.reached(measure.of(s), limit),
        site.max_km * scale * 1e3,
    )
    .map_err(|e| e.to_string())?;
    let curve: Vec<(f64, f64)> = path.iter().map(|(m, s)| (m / 1e3, measure.of(s))).collect();
    Ok(WheelSiteResult {
        site: site.clone(),
        reached_km: crossing_km(&curve, measure, limit),
        curve,
        seconds: started.elapsed().as_secs_f64(),
    })
}

/// The first distance at which the curve reaches `limit`, linear between its points.
pub fn crossing_km(curve: &[(f64, f64)], measure: WheelMeasure, limit: f64) -> Option<f64> {
    let first = curve.first()?;
    if measure.reached(first.1, limit) {
        return Some(first.0);
    }
    curve.windows(2).find_map(|w| {
        let ((xa, ya), (xb, yb)) = (w[0], w[1]);
        measure
            .reached(yb, limit)
            .then(|| xa + (xb - xa) * (limit - ya) / (yb - ya))
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_crossing_is_linear_between_steps_and_none_when_not_reached() {
        // Sd falling 32 → 30 → 21 over 0, 10, 20 km: 22 mm is reached at 10 + 10·8/9 km.
        let curve = [(0.0, 32.0), (10.0, 30.0), (20.0, 21.0)];
        let km = crossing_km(&curve, WheelMeasure::SdMm, 22.0).unwrap();
        assert!((km - (10.0 + 10.0 * 8.0 / 9.0)).abs() < 1e-12);
        assert_eq!(crossing_km(&curve, WheelMeasure::SdMm, 20.0), None);
        // Sh rising.
        let sh = [(0.0, 28.0), (5.0, 29.0)];
        assert_eq!(crossing_km(&sh, WheelMeasure::ShMm, 28.5), Some(2.5));
    }
}
