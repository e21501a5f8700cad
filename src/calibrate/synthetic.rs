//! Synthetic measurement campaigns made by the planner itself (issue 19 item 5): a fleet
//! whose wheels are at staggered ages, measured in several campaigns, with a known wear
//! factor and measurement noise — the data a calibration must recover the factor from, and
//! a measured fleet state to forecast from.
//!
//! * **States.** Vehicle `v` of `n` is `age_v = v/(n−1) · max_age` (actual distance since its
//!   last turning) at the first campaign and runs `interval` between campaigns; its wheels at
//!   campaign `k` are the planner's reference wheels ([`reference_wheel_profiles`]: each
//!   position on its own loads, most probable friction state, no turning) after the
//!   reference distance `κ · (age_v + k · interval)` — with factor κ a wheel after `x` is
//!   the reference wheel after κ·x (linear scaling, [`crate::planner::trajectory`]), at the
//!   nearest trajectory step. Every state must lie inside the fleet's limits.
//! * **Noise.** Each written profile is displaced along its normal by a smooth random field
//!   `n(s) = σ √(2/K) Σₖ aₖ sin(kπ s / L + φₖ)`, k = 1 … K (K = [`NOISE_MODES`], aₖ
//!   standard normal, φₖ uniform, L the profile's arc length): RMS σ, wavelengths down to
//!   2L/K (≈ 35 mm on a wheel), so the profile stays as smooth as a measured one and its
//!   measures move by about σ — a stand-in for a profilometer's repeatability (MiniProf
//!   ≈ 0.1 mm, issue 19), not a model of one.
//! * **Rows.** One manifest row per wheel per campaign: the vehicle's odometer (its age
//!   plus the runs since, from the fleet's own odometer), the date (the first plus
//!   `days_between` per campaign) and the diameter (the vehicle's minus twice the state's
//!   radius loss).
//!
//! Units: m inside; the manifest's km and mm as [`crate::fleet::campaign`] reads them.

use rand::{Rng, SeedableRng};
use rand_distr::StandardNormal;

use super::CalibrationError;
use crate::planner::reference::reference_wheel_profiles;
use crate::profile::measures::{radius_loss, wheel_measures};
use crate::profile::{Profile, ProfileKind};
use crate::scenario::Scenario;

/// Sine modes of the noise field: 8 modes over a ≈ 140 mm wheel profile keep its
/// wavelengths at 35 mm and longer (smoother than the wear bands, which a profilometer
/// resolves).
pub const NOISE_MODES: usize = 8;

/// Most campaigns, vehicles × campaigns rows stay within the manifest's own bound.
pub const MAX_CAMPAIGNS: usize = 100;

/// What to make.
#[derive(Debug, Clone, PartialEq)]
pub struct SyntheticSettings {
    /// The true wear factor κ.
    pub factor: f64,
    pub campaigns: usize,
    /// Actual distance each vehicle runs between campaigns, m.
    pub interval_m: f64,
    /// Age of the oldest vehicle at the first campaign (actual distance), m.
    pub max_age_m: f64,
    /// RMS of the noise field, m (0: exact states).
    pub noise_m: f64,
    pub seed: u64,
    pub first_date: chrono::NaiveDate,
    pub days_between: i64,
    /// Points each written profile is resampled to.
    pub points: usize,
}

/// One measured wheel of one campaign.
#[derive(Debug, Clone)]
pub struct SyntheticWheel {
    pub vehicle: String,
    pub axle: u32,
    pub side: crate::fleet::VehicleSide,
    pub campaign: usize,
    pub date: chrono::NaiveDate,
    pub odometer_km: f64,
    pub diameter_mm: f64,
    /// Reference distance of its state (nearest step), m.
    pub reference_m: f64,
    pub profile: Profile,
}

fn data(message: String) -> CalibrationError {
    CalibrationError::Data(message)
}

/// Checks the settings' ranges.
fn check(s: &SyntheticSettings) -> Result<(), CalibrationError> {
    if !(s.factor.is_finite() && (0.01..=100.0).contains(&s.factor)) {
        return Err(data(format!("factor {}: between 0.01 and 100", s.factor)));
    }
    if !(1..=MAX_CAMPAIGNS).contains(&s.campaigns) {
        return Err(data(format!(
            "campaigns {}: between 1 and {MAX_CAMPAIGNS}",
            s.campaigns
        )));
    }
    // 10⁸ m: the manifest's odometer bound.
    for (name, v) in [("interval", s.interval_m), ("max age", s.max_age_m)] {
        if !(v.is_finite() && (0.0..=1e8).contains(&v)) {
            return Err(data(format!(
                "{name} {} km: between 0 and 100 000 km",
                v / 1e3
            )));
        }
    }
    if !(s.noise_m.is_finite() && (0.0..=1e-3).contains(&s.noise_m)) {
        return Err(data(format!(
            "noise {} mm: between 0 and 1 mm",
            s.noise_m * 1e3
        )));
    }
    if !(20..=5000).contains(&s.points) {
        return Err(data(format!("points {}: between 20 and 5000", s.points)));
    }
    if !(1..=3650).contains(&s.days_between) {
        return Err(data(format!(
            "days between campaigns {}: between 1 and 3650",
            s.days_between
        )));
    }
    Ok(())
}

/// The campaigns of `scenario`'s fleet (see the module header): every wheel of every
/// vehicle in every campaign, in (campaign, vehicle, wheel) order.
pub fn synthesize(
    scenario: &Scenario,
    settings: &SyntheticSettings,
) -> Result<Vec<SyntheticWheel>, CalibrationError> {
    check(settings)?;
    let fleet = &scenario.fleet;
    let n = fleet.vehicles.len();
    let age_m = |v: usize| match n {
        1 => settings.max_age_m,
        _ => settings.max_age_m * v as f64 / (n - 1) as f64,
    };
    let reference_m =
        |v: usize, k: usize| settings.factor * (age_m(v) + k as f64 * settings.interval_m);
    let distances: Vec<f64> = (0..settings.campaigns)
        .flat_map(|k| (0..n).map(move |v| (v, k)))
        .map(|(v, k)| reference_m(v, k))
        .collect();
    let states = reference_wheel_profiles(scenario, &distances)?;
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(settings.seed);
    let mut designs = crate::profile::io::ProfileCache::new();
    let mut out = Vec::with_capacity(distances.len() * 12);
    for k in 0..settings.campaigns {
        let date = settings.first_date + chrono::Duration::days(settings.days_between * k as i64);
        for (v, vehicle) in fleet.vehicles.iter().enumerate() {
            let (reached_m, profiles) = &states.per_set[states.vehicle_set[v]][k * n + v];
            let odometer_km =
                (vehicle.odometer_m + age_m(v) + k as f64 * settings.interval_m) / 1e3;
            for (w, wheel) in vehicle.wheels.iter().enumerate() {
                let new = designs
                    .get(
                        wheel.design_profile(&scenario.fleet.wheel_classes),
                        ProfileKind::Wheel,
                    )
                    .map_err(|e| data(e.to_string()))?;
                let loss = radius_loss(&profiles[w], &new).map_err(|e| data(e.to_string()))?;
                let exact = profiles[w]
                    .resampled(settings.points)
                    .map_err(|e| data(e.to_string()))?;
                let profile = with_noise(&exact, settings.noise_m, &mut rng)?;
                within_limits(scenario, &vehicle.id, &profile, wheel.diameter_m, k)?;
                out.push(SyntheticWheel {
                    vehicle: vehicle.id.clone(),
                    axle: wheel.axle,
                    side: wheel.side,
                    campaign: k,
                    date,
                    odometer_km,
                    diameter_mm: (wheel.diameter_m - 2.0 * loss) * 1e3,
                    reference_m: *reached_m,
                    profile,
                });
            }
        }
    }
    Ok(out)
}

/// An error if a synthetic wheel is outside the fleet's limits (its vehicle would have been
/// turned before campaign `k`).
fn within_limits(
    scenario: &Scenario,
    vehicle: &str,
    profile: &Profile,
    diameter_m: f64,
    k: usize,
) -> Result<(), CalibrationError> {
    let m = wheel_measures(profile).map_err(|e| data(e.to_string()))?;
    let breaches = scenario.fleet.reprofiling.breaches(&m, diameter_m);
    match breaches.first() {
        None => Ok(()),
        Some(b) => Err(data(format!(
            "vehicle {vehicle} is outside the limits at campaign {} ({} = {:.2} mm, limit \
             {:.2} mm): lower the maximum age, the interval or the campaigns",
            k + 1,
            b.measure,
            b.value * 1e3,
            b.limit * 1e3
        ))),
    }
}

/// `profile` displaced along its normals by the noise field of the module header.
pub fn with_noise(
    profile: &Profile,
    rms_m: f64,
    rng: &mut impl Rng,
) -> Result<Profile, CalibrationError> {
    if rms_m == 0.0 {
        return Ok(profile.clone());
    }
    let length = profile.total_length();
    let modes: Vec<(f64, f64)> = (0..NOISE_MODES)
        .map(|_| {
            let a: f64 = rng.sample(StandardNormal);
            let phase = rng.random_range(0.0..std::f64::consts::TAU);
            (a, phase)
        })
        .collect();
    let scale = rms_m * (2.0 / NOISE_MODES as f64).sqrt();
    let points = profile
        .points_with_arc_length()
        .enumerate()
        .map(|(i, (p, s))| {
            let field: f64 = modes
                .iter()
                .enumerate()
                .map(|(k, (a, phase))| {
                    a * ((k + 1) as f64 * std::f64::consts::PI * s / length + phase).sin()
                })
                .sum();
            p + profile.normal_at_point(i) * (scale * field)
        })
        .collect();
    Profile::new(ProfileKind::Wheel, points).map_err(|e| data(format!("noisy profile: {e}")))
}
