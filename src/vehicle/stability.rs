//! Hunting stability on straight track: whether a lateral disturbance of the wheelsets
//! decays at a speed, and the critical speed by bisection between a decaying and a
//! non-decaying speed.
//!
//! The test: every wheelset starts displaced by `initial_shift_m` on a straight, perfect
//! track and runs `distance_m`; the motion decays if the largest wheelset displacement over
//! the last fifth of the run is below `decayed_fraction` of the initial one. A run that ends
//! in flange climb does not decay. Being nonlinear (wheel–rail geometry, bump stops), the
//! critical speed found this way depends on the disturbance: it is the speed above which a
//! disturbance of that size grows into a limit cycle (or derails) instead of dying out.

use super::error::DynamicsError;
use super::model::VehicleModel;
use super::run::{run, RunOptions};
use super::system::{DynamicsSettings, VehicleContacts};
use super::track_frame::TrackTable;
use crate::track::{ElementSpec, Section, SectionSpec};

/// How a stability run is made.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HuntingTest {
    pub initial_shift_m: f64,
    pub distance_m: f64,
    pub decayed_fraction: f64,
}

impl Default for HuntingTest {
    /// 3 mm (about half the flange clearance of S1002 on UIC60 at 1435/1360), 1.5 km, decayed
    /// below 10 %.
    fn default() -> Self {
        Self {
            initial_shift_m: 3e-3,
            distance_m: 1500.0,
            decayed_fraction: 0.1,
        }
    }
}

/// The outcome of one stability run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HuntingOutcome {
    pub speed_mps: f64,
    pub decays: bool,
    /// Largest wheelset displacement over the last fifth of the run (m); NaN after a climb.
    pub final_amplitude_m: f64,
}

/// A straight section for the vehicle and the run.
pub fn straight_track(model: &VehicleModel, distance_m: f64) -> Result<TrackTable, DynamicsError> {
    let (rear, front) = model.extent_m();
    let spec = SectionSpec::standard(
        "straight",
        vec![ElementSpec::Straight {
            length_m: distance_m + front - rear + 1.0,
            rail_inclination_one_in: None,
        }],
    );
    let section = Section::new(&spec).map_err(|e| DynamicsError::Section(e.to_string()))?;
    TrackTable::new(&section, None)
}

/// Runs the test at one speed.
pub fn hunting_run(
    model: &VehicleModel,
    contacts: &VehicleContacts,
    settings: &DynamicsSettings,
    speed_mps: f64,
    test: &HuntingTest,
) -> Result<HuntingOutcome, DynamicsError> {
    let track = straight_track(model, test.distance_m)?;
    let mut settings = settings.clone();
    settings.speed_mps = speed_mps;
    let options = RunOptions {
        initial_wheelset_shift_m: test.initial_shift_m,
        output_step_m: 1.0,
        record_contacts: false,
        ..Default::default()
    };
    match run(model, contacts, &track, &settings, &options) {
        Ok(result) => {
            let tail = result.from_m + 0.8 * (result.to_m - result.from_m);
            let amplitude = result
                .diagnostics
                .iter()
                .filter(|r| r.distance_m >= tail)
                .map(|r| r.lateral_m.abs())
                .fold(0.0, f64::max);
            Ok(HuntingOutcome {
                speed_mps,
                decays: amplitude < test.decayed_fraction * test.initial_shift_m.abs(),
                final_amplitude_m: amplitude,
            })
        }
        Err(DynamicsError::FlangeClimb { .. }) => Ok(HuntingOutcome {
            speed_mps,
            decays: false,
            final_amplitude_m: f64::NAN,
        }),
        Err(e) => Err(e),
    }
}

/// The critical speed between `stable_mps` (must decay) and `unstable_mps` (must not), to
/// `tolerance_mps`, with every run made.
pub fn critical_speed(
    model: &VehicleModel,
    contacts: &VehicleContacts,
    settings: &DynamicsSettings,
    stable_mps: f64,
    unstable_mps: f64,
    tolerance_mps: f64,
    test: &HuntingTest,
) -> Result<(f64, Vec<HuntingOutcome>), DynamicsError> {
    DynamicsError::positive("critical speed tolerance (m/s)", tolerance_mps)?;
    let mut runs = Vec::new();
    let low = hunting_run(model, contacts, settings, stable_mps, test)?;
    let high = hunting_run(model, contacts, settings, unstable_mps, test)?;
    runs.extend([low, high]);
    if !low.decays || high.decays {
        return Err(DynamicsError::Setting {
            what: "critical-speed bracket (m/s)",
            value: if low.decays { unstable_mps } else { stable_mps },
            requirement: "the lower speed must decay and the upper must not",
        });
    }
    let (mut lo, mut hi) = (stable_mps, unstable_mps);
    while hi - lo > tolerance_mps {
        let mid = 0.5 * (lo + hi);
        let outcome = hunting_run(model, contacts, settings, mid, test)?;
        runs.push(outcome);
        if outcome.decays {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    Ok((0.5 * (lo + hi), runs))
}
