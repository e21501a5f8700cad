//! Running the validation sites: each site's case, with the measured rail tracked and run in
//! rail mode to the site's last point (×`scale`), read at every point by linear
//! interpolation between the wear steps' snapshots.
//!
//! * One parameter set: the cases' own (the seeds' coefficients, stated in each case file);
//!   nothing here changes a coefficient.
//! * A point given in vehicles is converted with the case's gross vehicle mass (its mean
//!   axle load, payload included, × axles).
//! * Sites run in parallel (rayon); each site is a deterministic simulation, so the result
//!   does not depend on the thread count.

use std::path::PathBuf;

use rayon::prelude::*;

use super::spec::{PointAt, Quantity, Site, ValidationSpec};
use super::wheel_site::{run_wheel_site, WheelSiteResult};
use crate::profile::MM;
use crate::simulate::driver::prepare_spec;
use crate::simulate::{rail_wear_series, CaseSpec, RunMode, SimulateError, SimulationResult};

/// One point's comparison.
#[derive(Debug, Clone, PartialEq)]
pub struct PointResult {
    pub mgt: f64,
    /// The point's vehicle count, where it was given so.
    pub vehicles: Option<f64>,
    pub predicted: f64,
    pub measured: f64,
}

impl PointResult {
    pub fn ratio(&self) -> f64 {
        self.predicted / self.measured
    }
}

/// One site's run: its points and the whole predicted curve (MGT, quantity).
#[derive(Debug, Clone, PartialEq)]
pub struct SiteResult {
    pub site: Site,
    pub points: Vec<PointResult>,
    pub curve: Vec<(f64, f64)>,
    pub steps: usize,
    pub seconds: f64,
}

impl SiteResult {
    /// Whether every point's ratio lies in the site's band.
    pub fn within_band(&self) -> bool {
        let [lo, hi] = self.site.ratio_band;
        self.points.iter().all(|p| (lo..=hi).contains(&p.ratio()))
    }
}

/// Why a site could not be run.
#[derive(Debug, thiserror::Error)]
pub enum ValidationRunError {
    #[error("{validation}: site \"{site}\": {source}")]
    Site {
        validation: PathBuf,
        site: String,
        source: Box<SimulateError>,
    },
    #[error("{validation}: site \"{site}\": {message}")]
    Measure {
        validation: PathBuf,
        site: String,
        message: String,
    },
}

/// Runs every site of `spec` with its horizons × `scale` (1 for the validation itself;
/// smaller for a quick look, which is then no validation). `on_done` is called after each
/// site.
pub fn run_sites(
    spec: &ValidationSpec,
    scale: f64,
    on_done: &(dyn Fn(&str) + Sync),
) -> Result<Vec<SiteResult>, ValidationRunError> {
    spec.sites
        .par_iter()
        .map(|site| {
            let result = run_site(spec, site, scale);
            on_done(&site.name);
            result
        })
        .collect()
}

/// Every site's result: the rail sites' and the wheel sites'.
#[derive(Debug, Clone, PartialEq)]
pub struct ValidationResults {
    pub sites: Vec<SiteResult>,
    pub wheel_sites: Vec<WheelSiteResult>,
}

/// Runs the rail sites ([`run_sites`]) and the wheel sites
/// ([`super::wheel_site::run_wheel_site`]) of `spec` side by side.
pub fn run_all(
    spec: &ValidationSpec,
    scale: f64,
    on_done: &(dyn Fn(&str) + Sync),
) -> Result<ValidationResults, ValidationRunError> {
    let (sites, wheel_sites) = rayon::join(
        || run_sites(spec, scale, on_done),
        || {
            spec.wheel_sites
                .par_iter()
                .map(|site| {
                    let result = run_wheel_site(site, scale).map_err(|message| {
                        ValidationRunError::Measure {
                            validation: spec.file.clone(),
                            site: site.name.clone(),
                            message,
                        }
                    });
                    on_done(&site.name);
                    result
                })
                .collect::<Result<Vec<_>, _>>()
        },
    );
    Ok(ValidationResults {
        sites: sites?,
        wheel_sites: wheel_sites?,
    })
}

fn run_site(
    spec: &ValidationSpec,
    site: &Site,
    scale: f64,
) -> Result<SiteResult, ValidationRunError> {
    let started = std::time::Instant::now();
    let site_error = |source: SimulateError| ValidationRunError::Site {
        validation: spec.file.clone(),
        site: site.name.clone(),
        source: Box::new(source),
    };
    let mut case = CaseSpec::load(&site.case).map_err(|e| site_error(e.into()))?;
    case.tracked_rail = site.rail;
    case.run.mode = RunMode::Rail;
    let mut prepared = prepare_spec(&site.case, case).map_err(site_error)?;
    let vehicle_t = prepared.axle_load_t * prepared.vehicle.wheelsets.len() as f64;
    let at_mgt = |at: PointAt| match at {
        PointAt::Mgt(m) => m * scale,
        PointAt::Vehicles(v) => v * scale * vehicle_t * 1e-6,
    };
    let horizon = site.points.iter().map(|p| at_mgt(p.at)).fold(0.0, f64::max);
    prepared.spec.run.rail_mgt = Some(horizon);
    let (result, _) = prepared.simulate().map_err(site_error)?;
    let SimulationResult::Rail(snapshots) = result else {
        unreachable!("the case was set to rail mode")
    };
    let mgt_per_passage = prepared.mgt_per_passage();
    let wear = rail_wear_series(&snapshots).map_err(|message| ValidationRunError::Measure {
        validation: spec.file.clone(),
        site: site.name.clone(),
        message,
    })?;
    let curve: Vec<(f64, f64)> = snapshots
        .iter()
        .zip(&wear)
        .map(|(s, w)| {
            let value = match site.quantity {
                Quantity::SideWearMm => w.side_wear / MM,
                Quantity::VerticalWearMm => w.vertical_wear / MM,
                Quantity::Wear45Mm => w.wear_45 / MM,
                Quantity::WornAreaMm2 => w.worn_area / (MM * MM),
            };
            (s.amount * mgt_per_passage, value)
        })
        .collect();
    let points = site
        .points
        .iter()
        .map(|p| {
            let mgt = at_mgt(p.at);
            PointResult {
                mgt,
                vehicles: match p.at {
                    PointAt::Vehicles(v) => Some(v * scale),
                    PointAt::Mgt(_) => None,
                },
                predicted: interpolate(&curve, mgt),
                measured: p.measured,
            }
        })
        .collect();
    Ok(SiteResult {
        site: site.clone(),
        points,
        curve,
        steps: snapshots.len() - 1,
        seconds: started.elapsed().as_secs_f64(),
    })
}

/// The curve's value at `x` by linear interpolation (held at its ends).
pub fn interpolate(curve: &[(f64, f64)], x: f64) -> f64 {
    let Some(&(x0, y0)) = curve.first() else {
        return f64::NAN;
    };
    if x <= x0 {
        return y0;
    }
    for w in curve.windows(2) {
        let ((xa, ya), (xb, yb)) = (w[0], w[1]);
        if x <= xb {
            let t = if xb > xa { (x - xa) / (xb - xa) } else { 1.0 };
            return ya + t * (yb - ya);
        }
    }
    curve[curve.len() - 1].1
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn interpolation_is_linear_between_snapshots_and_held_at_the_ends() {
        let curve = [(0.0, 0.0), (1.0, 2.0), (3.0, 3.0)];
        assert_eq!(interpolate(&curve, 0.5), 1.0);
        assert_eq!(interpolate(&curve, 2.0), 2.5);
        assert_eq!(interpolate(&curve, -1.0), 0.0);
        assert_eq!(interpolate(&curve, 5.0), 3.0);
        assert!(interpolate(&[], 1.0).is_nan());
    }
}
