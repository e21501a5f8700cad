//! The maintenance measures of a wheel's profile snapshots against its first one, as the
//! `simulate` and `wear replay` outputs tabulate them: flange height Sh, flange thickness
//! Sd, qR and radius loss (mm), worn area (mm²).

use crate::profile::measures::{radius_loss, wheel_measures};
use crate::profile::wear_ops::worn_area;
use crate::profile::MM;
use crate::wear::Snapshot;

/// The columns of [`wheel_measure_rows`], in order.
pub const WHEEL_MEASURE_COLUMNS: [&str; 5] = [
    "flange_height_mm",
    "flange_thickness_mm",
    "qr_mm",
    "radius_loss_mm",
    "worn_area_mm2",
];

/// A snapshot whose measures cannot be taken: its step and why.
#[derive(Debug, Clone, PartialEq)]
pub struct MeasureAtStep {
    pub step: usize,
    pub message: String,
}

/// Per snapshot: Sh, Sd, qR, radius loss (mm) and worn area (mm²) against the first
/// snapshot's profile.
pub fn wheel_measure_rows(snapshots: &[Snapshot]) -> Result<Vec<[f64; 5]>, MeasureAtStep> {
    let Some(first) = snapshots.first() else {
        return Ok(Vec::new());
    };
    let reference = &first.profile;
    let at = |step: usize| {
        move |e: crate::profile::MeasureError| MeasureAtStep {
            step,
            message: e.to_string(),
        }
    };
    snapshots
        .iter()
        .map(|s| {
            let m = wheel_measures(&s.profile).map_err(at(s.step))?;
            let loss = radius_loss(&s.profile, reference).map_err(at(s.step))?;
            Ok([
                m.flange_height / MM,
                m.flange_thickness / MM,
                m.qr / MM,
                loss / MM,
                worn_area(reference, &s.profile) / (MM * MM),
            ])
        })
        .collect()
}
