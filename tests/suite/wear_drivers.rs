//! Global laws' spreading, the rail drivers (class weighting, combined time scales) and the
//! wear commands.

use std::path::Path;
use std::process::Command;

use railwear::contact::{Creepage, TangentialForces};
use railwear::profile::standard::{s1002, uic60, RailInclination, DEFAULT_SPACING_M};
use railwear::profile::{Profile, MM};
use railwear::wear::law::{BrrParams, WearLaw, ZoboryParams};
use railwear::wear::load::{LoadBasis, WearLoad};
use railwear::wear::patch::{
    global_strip_wear, global_volume_rate, hertz_lateral_load, strip_volume_rate, GlobalPatch,
};
use railwear::wear::step::{StepEstimate, StepStrategy};
use railwear::wear::{
    evolve_combined, evolve_rail, evolve_wheel, EvolutionError, EvolutionSettings, PairLoads,
    Smoothing, WearLoadProvider,
};

fn patch(t_gamma: f64, angle: f64) -> GlobalPatch {
    GlobalPatch {
        normal_force: 50e3,
        forces: TangentialForces {
            fx: -5e3,
            fy: -8e3,
            mz: 0.0,
            slip_area_fraction: 0.5,
            friction_power_per_speed: t_gamma,
        },
        creepage: Creepage {
            longitudinal: 0.003,
            lateral: 0.004,
            spin: 0.0,
        },
        contact_angle: angle,
    }
}

#[test]
fn brr_volume_is_spread_as_seed_004_eq_2_integrated_over_the_patch() {
    // Independent reference: integrate seed 004 eq. 2, H(x, y) ∝ sqrt(1 − x²/a² − y²/b²),
    // over x by the midpoint rule (2000 points) at every strip centre, normalise, and compare
    // with the strips' depth shape; the strips must carry exactly the law's volume per
    // metre rolled, W(Tγ)/ρ with the plateau W = 25 µg/m (REFERENCE.md §4.3).
    let law = WearLaw::BrrGlobal(BrrParams::default());
    let p = patch(150.0, 0.02);
    let (a, b) = (6e-3, 4e-3);
    let mut lateral = Vec::new();
    hertz_lateral_load(b, 50e3, 40, &mut lateral);
    let mut strips = Vec::new();
    global_strip_wear(&law, &p, &lateral, &mut strips);
    let expected = 25.0e-9 / 7800.0;
    assert!((global_volume_rate(&law, &p) - expected).abs() < 1e-24);
    assert!((strip_volume_rate(&strips) - expected).abs() < 1e-12 * expected);
    let integral = |y: f64| {
        let n = 2000;
        (0..n)
            .map(|i| {
                let x = -a + (i as f64 + 0.5) * 2.0 * a / n as f64;
                (1.0 - (x / a).powi(2) - (y / b).powi(2)).max(0.0).sqrt()
            })
            .sum::<f64>()
            * 2.0
            * a
            / n as f64
    };
    let reference: Vec<f64> = strips.iter().map(|s| integral(s.eta)).collect();
    let (ref_max, got_max) = (
        reference.iter().cloned().fold(0.0, f64::max),
        strips
            .iter()
            .map(|s| s.depth_per_passage)
            .fold(0.0, f64::max),
    );
    for (s, r) in strips.iter().zip(&reference) {
        // Midpoint quadrature of a square-root edge converges as n^-1.5: ≤ 1e-3 relative.
        assert!(
            (s.depth_per_passage / got_max - r / ref_max).abs() < 1e-3,
            "η = {}",
            s.eta
        );
    }
}

#[test]
fn brr_spreading_choice_changes_the_distribution_on_a_non_elliptic_patch() {
    // Semi-Hertzian spreading follows the patch's own lateral pressure (seed 004 eq. 3); on a
    // patch loaded towards one edge the two spreadings must differ, the volume must not.
    let law = WearLaw::BrrGlobal(BrrParams::default());
    let p = patch(150.0, 0.02);
    let mut hertz = Vec::new();
    hertz_lateral_load(4e-3, 50e3, 20, &mut hertz);
    let skewed: Vec<_> = hertz
        .iter()
        .map(|l| railwear::wear::patch::LateralLoad {
            force_per_width: l.force_per_width * (1.0 + l.eta / 4e-3),
            ..*l
        })
        .collect();
    let (mut a, mut b) = (Vec::new(), Vec::new());
    global_strip_wear(&law, &p, &hertz, &mut a);
    global_strip_wear(&law, &p, &skewed, &mut b);
    assert!((strip_volume_rate(&a) - strip_volume_rate(&b)).abs() < 1e-12 * strip_volume_rate(&a));
    assert!(b[15].depth_per_passage > 1.2 * a[15].depth_per_passage);
}

#[test]
fn zobory_switches_to_the_flange_formula_above_the_flange_angle() {
    // Seed 003 §3 with the default coefficients 2.5e-10 kg/J: tread Tγ = 80 N → 2.0e-8 kg/m;
    // flange N|γ| = 50 kN × 0.005 = 250 N → 6.25e-8 kg/m.
    let law = ZoboryParams::default();
    let w = WearLaw::Zobory(law);
    let tread = global_volume_rate(&w, &patch(80.0, 0.05)) * law.density_kg_m3;
    assert!((tread - 2.0e-8).abs() < 1e-20, "{tread}");
    let flange = global_volume_rate(&w, &patch(80.0, 1.1)) * law.density_kg_m3;
    assert!((flange - 6.25e-8).abs() < 1e-20, "{flange}");
}

/// A wear band on `p`: `rate` × a Gaussian of 6 mm width centred at y = −10 mm.
fn band(p: &Profile, rate: f64, basis: LoadBasis) -> WearLoad {
    band_at(p, BAND_CENTRE_M, rate, basis)
}

/// Centre of the test bands (y, m): on S1002's tread, 10 mm to the flange side of the tread
/// datum, where none of the maintenance measures reads the profile.
const BAND_CENTRE_M: f64 = -0.010;

/// A Gaussian band of depth rate `rate` centred at `centre_m`, e-fold half-width 6 mm.
fn band_at(p: &Profile, centre_m: f64, rate: f64, basis: LoadBasis) -> WearLoad {
    WearLoad {
        basis,
        depth: p
            .points()
            .iter()
            .map(|q| rate * (-((q.x - centre_m) / 0.006).powi(2)).exp())
            .collect(),
        lost: 0.0,
    }
}

/// The profile's height at the band centre (y = −10 mm; its outermost crossing), m.
fn radius_at_band(p: &Profile) -> f64 {
    radius_at(p, BAND_CENTRE_M)
}

/// The profile's height at `y_m` (its outermost crossing), m.
fn radius_at(p: &Profile, y_m: f64) -> f64 {
    let s = p.crossings_at_y(y_m);
    p.point_at(s[s.len() - 1]).y
}

/// Rail wear band whose rate depends on which wheel runs on it: scale × Gaussian at y0.
struct ClassProvider;

impl WearLoadProvider for ClassProvider {
    fn loads(&mut self, wheel: &Profile, rail: &Profile) -> Result<PairLoads, EvolutionError> {
        // The wheel's flange height tells the classes apart (worn vs new) — any wheel
        // property would do; the rate doubles for the worn class.
        let worn = wheel.points()[wheel.extreme_point_index()].y < -0.0285;
        let rate = if worn { 2e-9 } else { 1e-9 };
        Ok(PairLoads {
            wheel: band(wheel, rate, LoadBasis::PerMetreRun),
            rail: band(rail, rate, LoadBasis::PerAxlePassage),
        })
    }
}

fn constant_steps() -> EvolutionSettings {
    EvolutionSettings {
        step: StepStrategy::Constant {
            wheel_km: 1000.0,
            rail_axle_passages: 50_000.0,
        },
        smoothing: Smoothing::None,
        ..Default::default()
    }
}

#[test]
fn rail_load_is_the_class_weighted_mean() {
    // Seed 003: w = Σ_j w_j p_j. Classes new (p = 0.75, rate 1e-9) and worn (p = 0.25, rate
    // 2e-9): mean rate 1.25e-9 per passage, so 2e5 passages remove 0.25 mm at the band centre.
    let new = s1002(DEFAULT_SPACING_M).unwrap();
    let worn = new.translated(nalgebra::Vector2::new(0.0, -MM));
    let rail = uic60(RailInclination::OneIn40, DEFAULT_SPACING_M).unwrap();
    let snaps = evolve_rail(
        &mut ClassProvider,
        &[(new, 0.75), (worn, 0.25)],
        &rail,
        2e5,
        &constant_steps(),
    )
    .unwrap();
    let last = &snaps.last().unwrap().profile;
    let depth = railwear::profile::wear_ops::depth_along_normals(&rail, last);
    let at_centre = rail
        .points()
        .iter()
        .zip(&depth)
        .filter(|(p, _)| (p.x + 0.010).abs() < 0.1 * MM)
        .filter_map(|(_, d)| *d)
        .next()
        .unwrap();
    // Tolerance 1 %: the band is removed along the normal, sampled at 0.2 mm.
    assert!(
        (at_centre / MM - 0.25).abs() < 0.0025,
        "depth {} mm",
        at_centre / MM
    );
}

/// Wheel and rail bands at y = −10 mm; the rail's rate grows with the wheel's wear there,
/// r_rail = 1e-9·(1 + w/1 mm) per passage, w the wheel's radius loss at the band.
struct CoupledBand {
    new_wheel: Profile,
}

impl WearLoadProvider for CoupledBand {
    fn loads(&mut self, wheel: &Profile, rail: &Profile) -> Result<PairLoads, EvolutionError> {
        let wheel_wear = radius_at_band(wheel) - radius_at_band(&self.new_wheel);
        let rail_rate = 1e-9 * (1.0 + wheel_wear / MM);
        Ok(PairLoads {
            wheel: band(wheel, 1e-9, LoadBasis::PerMetreRun),
            rail: band(rail, rail_rate, LoadBasis::PerAxlePassage),
        })
    }
}

/// The depth removed from `rail` at the band centre (y = −10 mm, along the normals), m.
fn depth_at_band(rail: &Profile, worn: &Profile) -> f64 {
    let depth = railwear::profile::wear_ops::depth_along_normals(rail, worn);
    rail.points()
        .iter()
        .zip(&depth)
        .filter(|(p, _)| (p.x + 0.010).abs() < 0.1 * MM)
        .filter_map(|(_, d)| *d)
        .next()
        .unwrap()
}

#[test]
fn combined_evolution_averages_the_rail_load_over_the_wheel_life() {
    // Seed 000 Fig. 8: inside every rail step the wheel runs its life from new (3000 km in
    // constant 1000 km steps: radius loss 0, 1, 2, 3 mm at the band, since 1e-9 m/m × 1e6 m =
    // 1 mm), and the rail step uses the mean of the rail loads of those four states:
    // 1e-9 × (1 + 2 + 3 + 4)/4 = 2.5e-9 per passage, so 50 000 passages remove 0.125 mm.
    let wheel = s1002(DEFAULT_SPACING_M).unwrap();
    let rail = uic60(RailInclination::OneIn40, DEFAULT_SPACING_M).unwrap();
    let mut provider = CoupledBand {
        new_wheel: wheel.clone(),
    };
    let out = evolve_combined(
        &mut provider,
        &wheel,
        &rail,
        3000e3,
        1.5e5,
        &constant_steps(),
    )
    .unwrap();
    assert_eq!(out.rail.len(), 4); // 3 steps of 50 000 passages
    assert_eq!(out.wheel_per_rail_step.len(), 3);
    for trajectory in &out.wheel_per_rail_step {
        assert_eq!(
            trajectory[0].profile, wheel,
            "each rail step starts from the new wheel"
        );
        assert!((trajectory.last().unwrap().amount - 3000e3).abs() < 1e-6);
    }
    let centre = depth_at_band(&rail, &out.rail[1].profile);
    // 1 %: the wheel's radius loss at y = −10 mm is measured on a tread sloping ≈ 2°.
    assert!(
        (centre / MM - 0.125).abs() < 0.00125,
        "rail depth {} mm",
        centre / MM
    );
}

#[test]
fn combined_evolution_weights_each_wheel_state_by_its_share_of_the_wheel_life() {
    // Adaptive wheel steps of 0.7 mm at 1e-9 m/m are 700 km each, the last 200 km: states at
    // 0, 700, 1400, 2100, 2800 and 3000 km with radius loss w = 0 … 3 mm. The rail rate
    // 1e-9 × (1 + w/1 mm) is linear in the distance run, so its mean over the life is its
    // value at 1500 km, 2.5e-9 per passage (the trapezoidal weights integrate a linear
    // function exactly), and one rail step of 50 000 passages removes 0.125 mm. The
    // arithmetic mean of the six states would give 2.667e-9 (0.1333 mm, 6.7 % more).
    let wheel = s1002(DEFAULT_SPACING_M).unwrap();
    let rail = uic60(RailInclination::OneIn40, DEFAULT_SPACING_M).unwrap();
    let mut provider = CoupledBand {
        new_wheel: wheel.clone(),
    };
    let settings = EvolutionSettings {
        step: StepStrategy::Adaptive {
            wheel_depth_mm: 0.7,
            rail_depth_mm: 10.0,
            max_wheel_km: 1e6,
            max_rail_axle_passages: 1e6,
        },
        smoothing: Smoothing::None,
        ..Default::default()
    };
    let out = evolve_combined(&mut provider, &wheel, &rail, 3000e3, 5e4, &settings).unwrap();
    assert_eq!(out.rail.len(), 2, "one rail step");
    let km: Vec<f64> = out.wheel_per_rail_step[0]
        .iter()
        .map(|s| (s.amount / 1e3).round())
        .collect();
    assert_eq!(km, [0.0, 700.0, 1400.0, 2100.0, 2800.0, 3000.0]);
    let centre = depth_at_band(&rail, &out.rail[1].profile);
    // 0.5 %: the radius loss is read on the sloping tread and the band's peak between nodes
    // (both ≲ 0.1 %, see the test above); the arithmetic mean is 6.7 % away.
    assert!(
        (centre / MM - 0.125).abs() < 0.000625,
        "rail depth {} mm",
        centre / MM
    );
}

/// A wheel band at y = −10 mm whose rate falls as the band wears (a conforming contact):
/// dw/dx = r₀·exp(−w/w₀), w the wheel's radius loss at the band. Closed form:
/// w(x) = w₀·ln(1 + r₀x/w₀). Counts its load evaluations.
struct SelfLimitingBand {
    new_wheel: Profile,
    evaluations: usize,
    centre_m: f64,
}

/// r₀ (m per metre run) and w₀ (m) of [`SelfLimitingBand`]: 1 mm per 1000 km new, falling
/// e-fold every 0.5 mm worn.
const BAND_RATE: f64 = 1e-9;
const BAND_SCALE_M: f64 = 0.5e-3;

impl WearLoadProvider for SelfLimitingBand {
    fn loads(&mut self, wheel: &Profile, rail: &Profile) -> Result<PairLoads, EvolutionError> {
        self.evaluations += 1;
        let worn = radius_at(wheel, self.centre_m) - radius_at(&self.new_wheel, self.centre_m);
        let rate = BAND_RATE * (-worn / BAND_SCALE_M).exp();
        Ok(PairLoads {
            wheel: band_at(wheel, self.centre_m, rate, LoadBasis::PerMetreRun),
            rail: band(rail, 0.0, LoadBasis::PerAxlePassage),
        })
    }
}

/// The band's radius loss after 3000 km with `step`, and the load evaluations it took.
fn self_limiting_run(step: StepStrategy) -> (f64, usize) {
    self_limiting_run_at(step, BAND_CENTRE_M)
}

/// [`self_limiting_run`] with the band centred at `centre_m`.
fn self_limiting_run_at(step: StepStrategy, centre_m: f64) -> (f64, usize) {
    let wheel = s1002(DEFAULT_SPACING_M).unwrap();
    let rail = uic60(RailInclination::OneIn40, DEFAULT_SPACING_M).unwrap();
    let mut provider = SelfLimitingBand {
        new_wheel: wheel.clone(),
        evaluations: 0,
        centre_m,
    };
    let settings = EvolutionSettings {
        step,
        smoothing: Smoothing::None,
        ..Default::default()
    };
    let out = evolve_wheel(&mut provider, &wheel, &rail, 3000e3, &settings).unwrap();
    let last = &out.last().unwrap().profile;
    (
        radius_at(last, centre_m) - radius_at(&wheel, centre_m),
        provider.evaluations,
    )
}

fn controlled(wheel_error_mm: f64) -> StepStrategy {
    StepStrategy::Controlled {
        wheel_error_mm: Some(wheel_error_mm),
        rail_error_mm: Some(wheel_error_mm),
        estimate: StepEstimate::Midpoint,
        wheel_depth_mm: 1.0,
        rail_depth_mm: 1.0,
        max_wheel_km: 3000.0,
        max_rail_axle_passages: 1e6,
    }
}

#[test]
fn controlled_steps_converge_to_the_closed_form_at_first_order_in_the_tolerance() {
    // Independent reference: w(x) = w₀ ln(1 + r₀x/w₀) = 0.5 mm × ln 7 = 0.97296 mm at
    // 3000 km. The radius is read at y = −10 mm on S1002's tread, whose slope (≈ 1:40)
    // makes the vertical loss 1/cos θ ≈ 1.0003 times the depth removed along the normal:
    // a 0.3 µm floor below which no step can converge (the 0.5 µm margins below).
    let exact = BAND_SCALE_M * (1.0 + BAND_RATE * 3000e3 / BAND_SCALE_M).ln();
    let error = |step| {
        let (w, n) = self_limiting_run(step);
        ((w - exact).abs(), n)
    };
    let (coarse, n_coarse) = error(controlled(0.004));
    let (fine, n_fine) = error(controlled(0.001));
    eprintln!(
        "closed form {:.5} mm: controlled error {:.3} µm ({n_coarse} loads) with 4 µm, \
         {:.3} µm ({n_fine} loads) with 1 µm",
        exact / MM,
        coarse * 1e6,
        fine * 1e6
    );
    // The midpoint step's error is second order in the step and the step grows as the
    // square root of the tolerance, so a quarter of the tolerance should give a quarter of
    // the error: asserted as at least half an order (÷ 2), with the floor.
    assert!(
        fine <= coarse / 2.0 + 0.5e-6,
        "error {:.2} µm with tolerance 4 µm ({n_coarse} loads), {:.2} µm with 1 µm \
         ({n_fine} loads)",
        coarse * 1e6,
        fine * 1e6
    );
    // The tolerance bounds the Euler step's local error per step; the midpoint step taken is
    // more accurate, so the global error stays below tolerance × steps (steps ≈ loads / 2).
    assert!(
        coarse <= 0.004 * MM * n_coarse as f64 / 2.0 + 0.5e-6,
        "error {:.2} µm over {n_coarse} loads",
        coarse * 1e6
    );
    // Against Euler steps (the adaptive strategy) with as many load evaluations: the
    // midpoint steps are at least twice as accurate for the same cost.
    let euler_depth_mm = exact / MM / n_fine as f64;
    let (euler, n_euler) = error(StepStrategy::Adaptive {
        wheel_depth_mm: euler_depth_mm,
        rail_depth_mm: euler_depth_mm,
        max_wheel_km: 3000.0,
        max_rail_axle_passages: 1e6,
    });
    eprintln!("Euler error {:.3} µm ({n_euler} loads)", euler * 1e6);
    assert!(
        n_euler >= n_fine && fine <= euler / 2.0,
        "controlled {:.2} µm ({n_fine} loads), Euler {:.2} µm ({n_euler} loads)",
        fine * 1e6,
        euler * 1e6
    );
}

fn trapezoid(error_mm: f64) -> StepStrategy {
    StepStrategy::Controlled {
        wheel_error_mm: Some(error_mm),
        rail_error_mm: Some(error_mm),
        estimate: StepEstimate::Trapezoid,
        wheel_depth_mm: 1.0,
        rail_depth_mm: 1.0,
        max_wheel_km: 3000.0,
        max_rail_axle_passages: 1e6,
    }
}

#[test]
fn trapezoid_checked_steps_converge_to_the_closed_form_at_one_load_per_step() {
    // Independent reference: the closed form w₀ ln(1 + r₀x/w₀) of the self-limiting band
    // (0.3 µm floor from the tread slope, see the midpoint test above), here centred at the
    // tread datum, where the flange height Sh reads the profile: the estimate reads the
    // measures, and the band must be where one of them sees it. The trapezoid estimate keeps
    // the Euler step, whose local error it bounds by the tolerance τ; the step grows as τ^½,
    // so the global error (steps × τ) falls as τ^½: a quarter of the tolerance halves it,
    // asserted as at least a factor 1.5.
    let exact = BAND_SCALE_M * (1.0 + BAND_RATE * 3000e3 / BAND_SCALE_M).ln();
    let run = |step| {
        let (w, n) = self_limiting_run_at(step, 0.0);
        ((w - exact).abs(), n)
    };
    let (coarse, n_coarse) = run(trapezoid(0.004));
    let (fine, n_fine) = run(trapezoid(0.001));
    let (_, n_midpoint) = run(controlled(0.001));
    eprintln!(
        "trapezoid error {:.3} µm ({n_coarse} loads) with 4 µm, {:.3} µm ({n_fine} loads) \
         with 1 µm; midpoint {n_midpoint} loads with 1 µm",
        coarse * 1e6,
        fine * 1e6
    );
    assert!(
        fine <= coarse / 1.5 + 0.5e-6,
        "error {:.2} µm with 4 µm, {:.2} µm with 1 µm",
        coarse * 1e6,
        fine * 1e6
    );
    // The estimate is the Euler step's local error to leading order, so the global error
    // of the steps taken stays below τ per load (each accepted step loads one state).
    assert!(
        coarse <= 0.004 * MM * n_coarse as f64 + 0.5e-6,
        "error {:.2} µm over {n_coarse} loads",
        coarse * 1e6
    );
    // First same as last: a midpoint step loads two states, a trapezoid step one, and the
    // trapezoid takes more steps than the midpoint at one tolerance (its step is not
    // extrapolated) but fewer than twice as many: fewer loads in all.
    assert!(
        n_fine < n_midpoint,
        "trapezoid {n_fine} loads, midpoint {n_midpoint}"
    );
    // Against Euler steps with as many loads (the adaptive strategy): for a rate that falls
    // with the depth worn, equal depth steps are close to the best placement, and the
    // estimate's steps reach their accuracy within 25 % at the same cost — what the
    // trapezoid adds is the error estimate, not a better step.
    let euler_depth_mm = exact / MM / n_fine as f64;
    let (euler, _) = run(StepStrategy::Adaptive {
        wheel_depth_mm: euler_depth_mm,
        rail_depth_mm: euler_depth_mm,
        max_wheel_km: 3000.0,
        max_rail_axle_passages: 1e6,
    });
    eprintln!("Euler error {:.3} µm", euler * 1e6);
    assert!(
        fine <= euler * 1.25,
        "trapezoid {:.2} µm, Euler {:.2} µm",
        fine * 1e6,
        euler * 1e6
    );
}

#[test]
fn a_controlled_strategy_without_a_wheel_tolerance_steps_the_wheel_by_euler() {
    // Each tolerance is optional: the side left without one takes the adaptive Euler steps
    // of its depth limit. Reference: the adaptive strategy with the same limits (the same
    // Euler steps, so the same radius loss to the bit), and the closed form, from which an
    // Euler run of 0.1 mm steps (about ten of them) is at least 5 µm away (first order),
    // while the controlled wheel reaches it within 3 µm (its own test above).
    let limits = |wheel_error_mm: Option<f64>| StepStrategy::Controlled {
        wheel_error_mm,
        rail_error_mm: Some(0.001),
        estimate: StepEstimate::Midpoint,
        wheel_depth_mm: 0.1,
        rail_depth_mm: 1.0,
        max_wheel_km: 3000.0,
        max_rail_axle_passages: 1e6,
    };
    let adaptive = StepStrategy::Adaptive {
        wheel_depth_mm: 0.1,
        rail_depth_mm: 1.0,
        max_wheel_km: 3000.0,
        max_rail_axle_passages: 1e6,
    };
    assert_eq!(limits(None).wheel_error_m(), None);
    assert_eq!(limits(None).rail_error_m(), Some(1e-6));
    let exact = BAND_SCALE_M * (1.0 + BAND_RATE * 3000e3 / BAND_SCALE_M).ln();
    let (euler, n_euler) = self_limiting_run(adaptive);
    let (rail_only, n_rail_only) = self_limiting_run(limits(None));
    assert_eq!(
        (rail_only, n_rail_only),
        (euler, n_euler),
        "the wheel without a tolerance takes the adaptive steps"
    );
    assert!(
        (euler - exact).abs() > 5e-6,
        "Euler error {} µm",
        (euler - exact).abs() * 1e6
    );
    let (controlled, _) = self_limiting_run(limits(Some(0.001)));
    assert!(
        (controlled - exact).abs() < 3e-6,
        "controlled error {} µm",
        (controlled - exact).abs() * 1e6
    );
    // The file form: either tolerance may be left out; one that is given keeps its minimum.
    let parse = |text: &str| -> Result<StepStrategy, String> {
        #[derive(serde::Deserialize)]
        struct File {
            step: StepStrategy,
        }
        toml::from_str::<File>(text)
            .map(|f| f.step)
            .map_err(|e| e.to_string())
    };
    let rail_only = parse(
        "step = { strategy = \"controlled\", rail_error_mm = 0.02, wheel_depth_mm = 0.3, \
         rail_depth_mm = 0.3, max_wheel_km = 2000.0, max_rail_axle_passages = 2e5 }",
    )
    .unwrap();
    assert_eq!(rail_only.wheel_error_m(), None);
    assert!((rail_only.rail_error_m().unwrap() - 2e-5).abs() < 1e-18);
    rail_only.validate().unwrap();
    let tiny = parse(
        "step = { strategy = \"controlled\", wheel_error_mm = 1e-300, wheel_depth_mm = 0.3, \
         rail_depth_mm = 0.3, max_wheel_km = 2000.0, max_rail_axle_passages = 2e5 }",
    )
    .unwrap();
    let refused = tiny.validate().unwrap_err().to_string();
    assert!(refused.contains("wheel_error_mm"), "{refused}");
}

#[test]
fn a_step_whose_estimate_grows_with_h_squared_is_proposed_at_the_tolerance() {
    // Closed form: an estimate e = c·h² meets tolerance τ at h* = (τ/c)^½; the proposal is
    // 0.9 h* (the safety factor) unless the growth bound (×2) or shrink bound (×¼) binds.
    use railwear::wear::step_control::{decide, StepDecision};
    let c: f64 = 4.0e-9;
    let tolerance: f64 = 1e-5;
    let h_star = (tolerance / c).sqrt();
    for h in [0.6 * h_star, 1.3 * h_star, 3.0 * h_star] {
        let proposal = match decide(h, c * h * h, tolerance, 0) {
            StepDecision::Accept { next_step, .. } => next_step,
            StepDecision::Retry { step } => step,
        };
        let expected = (0.9 * h_star).clamp(0.25 * h, 2.0 * h);
        assert!(
            (proposal - expected).abs() < 1e-12 * h_star,
            "h {h}: {proposal}"
        );
    }
    // Above the tolerance a step is retried; after six retries it is taken and flagged.
    let h = 3.0 * h_star;
    assert!(matches!(
        decide(h, c * h * h, tolerance, 0),
        StepDecision::Retry { .. }
    ));
    assert!(matches!(
        decide(h, c * h * h, tolerance, 6),
        StepDecision::Accept {
            over_tolerance: true,
            ..
        }
    ));
}

#[test]
fn class_probabilities_must_sum_to_one() {
    let new = s1002(DEFAULT_SPACING_M).unwrap();
    let rail = uic60(RailInclination::OneIn40, DEFAULT_SPACING_M).unwrap();
    let r = evolve_rail(
        &mut ClassProvider,
        &[(new.clone(), 0.5), (new, 0.4)],
        &rail,
        1e5,
        &constant_steps(),
    );
    assert!(matches!(r, Err(EvolutionError::ClassProbabilities { .. })));
}

fn railwear(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_railwear"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .unwrap()
}

#[test]
fn wear_law_csv_has_the_documented_columns_and_range() {
    let out = railwear(&["wear", "law", "--law", "tgamma", "--csv"]);
    assert!(out.status.success());
    let text = String::from_utf8(out.stdout).unwrap();
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some("iw_n_per_mm2,kw_ug_per_m_mm2"));
    let rows: Vec<(f64, f64)> = lines
        .map(|l| {
            let (a, b) = l.split_once(',').unwrap();
            (a.parse().unwrap(), b.parse().unwrap())
        })
        .collect();
    assert_eq!(rows.len(), 201);
    assert_eq!(rows[0].0, 0.0);
    assert_eq!(rows[200].0, 200.0);
    assert!((rows[20].1 - 55.1).abs() < 1e-12);
}

#[test]
fn replay_writes_snapshots_measures_and_plots_atomically() {
    let dir = std::env::temp_dir().join(format!("railwear-replay-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let args = [
        "wear",
        "replay",
        "--history",
        "tests/data/history_tread.csv",
        "--wheel",
        "fleets/wheels/s1002.csv",
        "--rail",
        "networks/rails/uic60_1in40.csv",
        "--law",
        "tgamma",
        "--km",
        "500",
        "--out",
        dir.to_str().unwrap(),
    ];
    let out = railwear(&args);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    for f in [
        "profiles.csv",
        "measures.csv",
        "measures.svg",
        "profiles.svg",
    ] {
        assert!(dir.join(f).exists(), "{f} missing");
    }
    let measures = std::fs::read_to_string(dir.join("measures.csv")).unwrap();
    assert!(measures.starts_with(
        "step,km,flange_height_mm,flange_thickness_mm,qr_mm,radius_loss_mm,worn_area_mm2"
    ));
    // Running again into the same folder is refused (nothing is overwritten by accident) …
    let again = railwear(&args);
    assert_eq!(again.status.code(), Some(1));
    // … and a bad history leaves the old results untouched.
    let bad = dir.with_extension("bad.csv");
    std::fs::write(&bad, "distance_m,side\n0,left\n").unwrap();
    let mut bad_args = args.to_vec();
    bad_args[3] = bad.to_str().unwrap();
    bad_args.push("--overwrite");
    let r = railwear(&bad_args);
    assert_eq!(r.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&r.stderr).contains("missing column"));
    assert_eq!(
        std::fs::read_to_string(dir.join("measures.csv")).unwrap(),
        measures
    );
    let _ = Path::new(&bad);
    // Rail wear needs a side: the two rails of a curve are never averaged.
    let rail_args = [
        "wear",
        "replay",
        "--history",
        "tests/data/history_tread.csv",
        "--wheel",
        "fleets/wheels/s1002.csv",
        "--rail",
        "networks/rails/uic60_1in40.csv",
        "--law",
        "archard",
        "--passages",
        "1000",
        "--out",
        "/tmp/never-written",
    ];
    let r = railwear(&rail_args);
    assert_eq!(r.status.code(), Some(1));
    assert!(!Path::new("/tmp/never-written").exists());
}

#[test]
fn replay_errors_name_the_file_line() {
    // A comment line and a blank line before the data: the message must still name line 5.
    let dir = std::env::temp_dir().join(format!("railwear-lines-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let history = dir.join("h.csv");
    std::fs::write(&history, "# comment\n\ndistance_m,speed_mps,side,patch,y_wheel_mm,y_rail_mm,contact_angle_rad,rolling_radius_mm,a_mm,b_mm,normal_force_n,creep_long,creep_lat,spin_per_m\n0,20,left,0,0,0,0.03,460,6,4,60000,0.001,0.002,0.1\n1,20,left,0,500,0,0.03,460,6,4,60000,0.001,0.002,0.1\n").unwrap();
    let out = dir.join("out");
    let r = railwear(&[
        "wear",
        "replay",
        "--history",
        history.to_str().unwrap(),
        "--wheel",
        "fleets/wheels/s1002.csv",
        "--rail",
        "networks/rails/uic60_1in40.csv",
        "--law",
        "tgamma",
        "--km",
        "10",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(r.status.code(), Some(1));
    let err = String::from_utf8_lossy(&r.stderr);
    assert!(err.contains("line 5"), "{err}");
    assert!(!out.exists());
}
