//! The wear core against closed forms and bookkeeping invariants.

use std::path::Path;

use nalgebra::Vector2;
use railwear::contact::{
    fastsim, Creepage, FastsimOptions, LocalSolution, Material, PatchElement, PatchProblem,
    SlipState, Strip, TractionBound,
};
use railwear::profile::io::{read_profile, ReadOptions};
use railwear::profile::standard::{s1002, uic60, RailInclination, DEFAULT_SPACING_M};
use railwear::profile::{Profile, MM};
use railwear::wear::accumulate::{PlacedPatch, RunAccumulator};
use railwear::wear::history::{parse_history, HistoryError, HistoryReplay, LocalModel};
use railwear::wear::law::{ArchardParams, TgammaParams, WearLaw};
use railwear::wear::load::{LoadBasis, WearGrid, WearLoad};
use railwear::wear::patch::{local_strip_wear, StripWear};
use railwear::wear::step::StepStrategy;
use railwear::wear::{
    evolve_wheel, EvolutionError, EvolutionSettings, PairLoads, Smoothing, StepDepth,
    WearLoadProvider,
};

/// A hand-made grid in full sliding: every element has pressure `p` and slip speed `v`.
fn uniform_sliding_grid(a: f64, b: f64, nx: usize, ny: usize, p: f64, v: f64) -> LocalSolution {
    let dy = 2.0 * b / ny as f64;
    let strips: Vec<Strip> = (0..ny)
        .map(|j| {
            let y = -b + (j as f64 + 0.5) * dy;
            let half_length = a * (1.0 - (y / b).powi(2)).sqrt();
            Strip {
                y,
                dy,
                half_length,
                dx: 2.0 * half_length / nx as f64,
            }
        })
        .collect();
    let mut elements = Vec::new();
    for s in &strips {
        for i in 0..nx {
            elements.push(PatchElement {
                x: s.x(i),
                pressure: p,
                traction: Vector2::new(-0.3 * p, 0.0),
                state: SlipState::Slip,
                slip_velocity: Vector2::new(v, 0.0),
                friction_power_density: 0.3 * p * v,
            });
        }
    }
    LocalSolution {
        nx,
        ny,
        strips,
        elements,
    }
}

#[test]
fn archard_in_uniform_full_sliding_is_k_p_s_over_h() {
    // Closed form (seed 001 eq. 2-5): a material point crossing strip j slides for the time
    // 2a_j/V at speed v, i.e. s = v·2a_j/V, and loses Δζ = k p s / H. With p = 1 GPa < 0.8 H
    // and v = 0.5 m/s the KTH map gives k2.
    let law = ArchardParams::default();
    let (p, v, speed) = (1.0e9, 0.5, 20.0);
    let grid = uniform_sliding_grid(6e-3, 4e-3, 30, 16, p, v);
    let mut strips = Vec::new();
    local_strip_wear(&WearLaw::Archard(law), &grid, speed, &mut strips);
    for (strip, s) in strips.iter().zip(&grid.strips) {
        let slide = v * 2.0 * s.half_length / speed;
        let expected = law.k2 * p * slide / law.hardness_pa;
        assert!(
            (strip.depth_per_passage - expected).abs() <= 1e-12 * expected,
            "{} vs {expected}",
            strip.depth_per_passage
        );
    }
}

#[test]
fn tgamma_depth_follows_the_law_and_density() {
    // Hand calculation: power density 0.3·1.2 GPa·0.4 m/s = 1.44e8 W/m² at V = 10 m/s gives
    // I_W = 1.44e7 N/m² = 14.4 N/mm², in the severe regime K_W = 55.1 µg/(m·mm²) (seed 000
    // eq. 2) = 5.51e-2 kg/(m·m²); over ρ = 7800 kg/m³ the depth gradient is 7.0641e-6.
    let law = TgammaParams::default();
    let grid = uniform_sliding_grid(5e-3, 5e-3, 10, 10, 1.2e9, 0.4);
    let mut strips = Vec::new();
    local_strip_wear(&WearLaw::Tgamma(law), &grid, 10.0, &mut strips);
    let q: f64 = 5.51e-2 / 7800.0;
    assert!((q - 7.0641e-6).abs() < 1e-9);
    for (strip, s) in strips.iter().zip(&grid.strips) {
        let expected = q * 2.0 * s.half_length;
        assert!((strip.depth_per_passage - expected).abs() <= 1e-12 * expected);
    }
}

#[test]
fn fastsim_with_the_elliptic_bound_gives_the_laws_the_hertz_pressure() {
    // The wear laws take the Hertzian pressure (seed 001 §2.3.2): the elliptic-bound grid's
    // largest cell pressure approaches p0 = 3N/(2πab) from below (cell centres sit off the
    // patch centre: within 2 % on 20 × 20).
    let p = problem(Creepage {
        longitudinal: 0.001,
        lateral: 0.0,
        spin: 0.0,
    });
    let mut local = LocalSolution::new();
    let options = FastsimOptions {
        bound: TractionBound::Elliptic,
        ..Default::default()
    };
    fastsim(&p, &options, &mut local).unwrap();
    let peak = local
        .elements
        .iter()
        .map(|e| e.pressure)
        .fold(0.0, f64::max);
    let p0 = 3.0 * p.normal_force / (2.0 * std::f64::consts::PI * p.a * p.b);
    assert!(peak <= p0 && peak > 0.98 * p0, "peak {peak} vs p0 {p0}");
}

fn problem(creepage: Creepage) -> PatchProblem {
    PatchProblem {
        a: 6e-3,
        b: 4e-3,
        normal_force: 60e3,
        creepage,
        friction: 0.3,
        material: Material::default(),
        rolling_speed: 20.0,
    }
}

#[test]
fn zero_creepage_gives_zero_wear() {
    // Without creepage nothing slips (FASTSIM: no slip, no power): both local laws give 0.
    let mut local = LocalSolution::new();
    fastsim(
        &problem(Creepage::default()),
        &FastsimOptions::default(),
        &mut local,
    )
    .unwrap();
    for law in [
        WearLaw::Archard(Default::default()),
        WearLaw::Tgamma(Default::default()),
    ] {
        let mut strips = Vec::new();
        local_strip_wear(&law, &local, 20.0, &mut strips);
        assert!(strips.iter().all(|s| s.depth_per_passage == 0.0), "{law:?}");
    }
}

#[test]
fn worn_volume_bookkeeping_closes() {
    // Independent sum: the law integrated over the elements (q·dx·dy per passage) times the
    // passages over the run, against the area the loads hold times the run length; 1e-9.
    let wheel = s1002(DEFAULT_SPACING_M).unwrap();
    let rail = uic60(RailInclination::OneIn40, DEFAULT_SPACING_M).unwrap();
    let (wg, rg) = (WearGrid::new(&wheel), WearGrid::new(&rail));
    let law = TgammaParams::default();
    let mut local = LocalSolution::new();
    let creep = Creepage {
        longitudinal: 0.002,
        lateral: 0.003,
        spin: 0.5,
    };
    fastsim(&problem(creep), &FastsimOptions::default(), &mut local).unwrap();
    let mut strips = Vec::new();
    local_strip_wear(&WearLaw::Tgamma(law), &local, 20.0, &mut strips);
    let per_passage: f64 = local
        .strips
        .iter()
        .enumerate()
        .map(|(j, s)| {
            let row = &local.elements[j * local.nx..(j + 1) * local.nx];
            row.iter()
                .map(|e| law.depth_gradient(e.friction_power_density, 20.0) * s.dx * s.dy)
                .sum::<f64>()
        })
        .sum();
    let (radius, dx, samples) = (0.46, 0.5, 40);
    let mut acc = RunAccumulator::new(&wg, &rg);
    let s_w = wheel.crossings_at_y(0.0)[0];
    let s_r = rail.crossings_at_y(-5.0 * MM)[0];
    for _ in 0..samples {
        acc.add_distance(dx);
        acc.add_patch(&PlacedPatch {
            strips: &strips,
            s_wheel: s_w,
            s_rail: s_r,
            sign: 1.0,
            rolling_radius: radius,
            distance_step: dx,
        });
    }
    let run = dx * samples as f64;
    let (wheel_load, rail_load) = acc.finish().unwrap();
    let wheel_expected = per_passage * run / (std::f64::consts::TAU * radius);
    let rail_expected = per_passage * run;
    assert!((wheel_load.area(&wg) * run - wheel_expected).abs() <= 1e-9 * wheel_expected);
    assert!((rail_load.area(&rg) * run - rail_expected).abs() <= 1e-9 * rail_expected);
    assert!(wheel_load.lost.abs() <= 1e-12 * wheel_expected / run);
}

fn data(name: &str) -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data")
        .join(name)
}

fn history_text(rows: &[(f64, &str, f64, f64, f64, f64)]) -> String {
    let mut t = String::from("distance_m,speed_mps,side,patch,y_wheel_mm,y_rail_mm,contact_angle_rad,rolling_radius_mm,a_mm,b_mm,normal_force_n,creep_long,creep_lat,spin_per_m\n");
    for (d, side, yw, yr, lat, spin) in rows {
        t.push_str(&format!(
            "{d},20,{side},0,{yw},{yr},0.03,460,6,4,60000,0.001,{lat},{spin}\n"
        ));
    }
    t
}

fn replay_loads(text: &str, side_rows: railwear::contact::Side) -> PairLoads {
    let history = parse_history(Path::new("h.csv"), text).unwrap();
    let wheel = read_profile(
        &data("../../fleets/wheels/s1002.csv"),
        ReadOptions::default(),
    )
    .unwrap();
    let rail = read_profile(
        &data("../../networks/rails/uic60_1in40.csv"),
        ReadOptions::default(),
    )
    .unwrap();
    let mut replay = HistoryReplay::new(
        &history,
        WearLaw::Tgamma(Default::default()),
        0.3,
        Material::default(),
        LocalModel::Fastsim,
        (20, 20),
        wheel.frame,
        rail.frame,
    );
    replay.side = Some(side_rows);
    replay.loads(&wheel.profile, &rail.profile).unwrap()
}

#[test]
fn a_mirrored_history_gives_the_same_wear_on_the_mirrored_side() {
    // The right wheel is the left wheel's mirror image: the same contact positions in the
    // files' frames with lateral creepage and spin reversed must wear the (shared) profiles
    // identically. Tolerance 1e-12 relative: the two runs differ only in the sign bookkeeping.
    use railwear::contact::Side;
    let left = history_text(&[
        (0.0, "left", -2.0, -3.0, 0.002, 0.4),
        (1.0, "left", -2.0, -3.0, 0.002, 0.4),
        (2.0, "left", -2.5, -3.5, 0.0025, 0.45),
    ]);
    let right = history_text(&[
        (0.0, "right", -2.0, -3.0, -0.002, -0.4),
        (1.0, "right", -2.0, -3.0, -0.002, -0.4),
        (2.0, "right", -2.5, -3.5, -0.0025, -0.45),
    ]);
    let (l, r) = (
        replay_loads(&left, Side::Left),
        replay_loads(&right, Side::Right),
    );
    let max = l.wheel.max_depth();
    assert!(max > 0.0);
    for (a, b) in l.wheel.depth.iter().zip(&r.wheel.depth) {
        assert!((a - b).abs() <= 1e-12 * max, "{a} vs {b}");
    }
    for (a, b) in l.rail.depth.iter().zip(&r.rail.depth) {
        assert!((a - b).abs() <= 1e-12 * l.rail.max_depth());
    }
}

#[test]
fn wear_per_metre_does_not_depend_on_the_simulated_length() {
    // A steady run of 5 m and of 50 m (same conditions) give the same load per metre run and
    // per passage: the scaling of seed 000 eq. 7 must not depend on km_prove. 1e-12 relative.
    use railwear::contact::Side;
    let rows = |n: usize| {
        (0..=n)
            .map(|k| (k as f64 * 0.5, "left", -2.0, -3.0, 0.002, 0.4))
            .collect::<Vec<_>>()
    };
    let short = replay_loads(&history_text(&rows(10)), Side::Left);
    let long = replay_loads(&history_text(&rows(100)), Side::Left);
    for (a, b) in short.wheel.depth.iter().zip(&long.wheel.depth) {
        assert!((a - b).abs() <= 1e-12 * short.wheel.max_depth());
    }
    for (a, b) in short.rail.depth.iter().zip(&long.rail.depth) {
        assert!((a - b).abs() <= 1e-12 * short.rail.max_depth());
    }
}

/// A synthetic provider: a Gaussian wear band fixed in lateral position y (not in arc
/// length), so the load follows the profile as it wears — a non-trivial but linear regime.
struct GaussianBand {
    centre_y: f64,
    width: f64,
    peak_per_m: f64,
}

impl WearLoadProvider for GaussianBand {
    fn loads(&mut self, wheel: &Profile, rail: &Profile) -> Result<PairLoads, EvolutionError> {
        let band = |p: &Profile, basis| WearLoad {
            basis,
            depth: p
                .points()
                .iter()
                .map(|q| self.peak_per_m * (-((q.x - self.centre_y) / self.width).powi(2)).exp())
                .collect(),
            lost: 0.0,
        };
        Ok(PairLoads {
            wheel: band(wheel, LoadBasis::PerMetreRun),
            rail: band(rail, LoadBasis::PerAxlePassage),
        })
    }
}

fn band() -> GaussianBand {
    GaussianBand {
        centre_y: 5e-3,
        width: 8e-3,
        peak_per_m: 2e-8,
    }
}

fn adaptive(depth_mm: f64) -> EvolutionSettings {
    EvolutionSettings {
        step: StepStrategy::Adaptive {
            wheel_depth_mm: depth_mm,
            rail_depth_mm: depth_mm,
            max_wheel_km: 1e6,
            max_rail_axle_passages: 1e9,
        },
        smoothing: Smoothing::MovingAverage { window_mm: 1.0 },
        ..Default::default()
    }
}

#[test]
fn an_adaptive_step_never_exceeds_its_depth_threshold() {
    let wheel = s1002(DEFAULT_SPACING_M).unwrap();
    let rail = uic60(RailInclination::OneIn40, DEFAULT_SPACING_M).unwrap();
    let snaps = evolve_wheel(&mut band(), &wheel, &rail, 100e3, &adaptive(0.1)).unwrap();
    assert!(snaps.len() > 10);
    for s in &snaps[1..] {
        assert!(
            s.step_max_depth <= 0.1 * MM * (1.0 + 1e-12),
            "step {} removed {} mm",
            s.step,
            s.step_max_depth / MM
        );
    }
    // Closed form at the tread datum y = 0: rate × distance × exp(−(5/8)²) = 2 mm × 0.6766
    // = 1.353 mm (the tread is nearly flat, so normal and radial depth agree to < 0.1 %);
    // 2 % for the 1 mm smoothing and the stepping.
    let loss =
        railwear::profile::measures::radius_loss(&snaps.last().unwrap().profile, &wheel).unwrap();
    let expected = 2.0 * (-(5.0f64 / 8.0).powi(2)).exp();
    assert!(
        (loss / MM - expected).abs() < 0.02 * expected,
        "loss {} vs {expected}",
        loss / MM
    );
}

/// A provider whose wear rate decays with the wear already done at each point,
/// r = r0·exp(−d/z0) along the band, d measured along the reference normal: the depth then
/// obeys dd/dx = r0 e^{−d/z0}, whose solution is d(x) = z0·ln(1 + r0 x / z0).
struct DecayingBand {
    reference: Profile,
    r0: f64,
    z0: f64,
}

impl WearLoadProvider for DecayingBand {
    fn loads(&mut self, wheel: &Profile, rail: &Profile) -> Result<PairLoads, EvolutionError> {
        // Depth done so far at each current point, from the reference (new) profile.
        let done: Vec<f64> = wheel
            .points()
            .iter()
            .map(|p| {
                let s = self.reference.crossings_at_y(p.x);
                s.first()
                    .map_or(0.0, |&s| (p.y - self.reference.point_at(s).y).max(0.0))
            })
            .collect();
        let depth = wheel
            .points()
            .iter()
            .zip(&done)
            .map(|(q, d)| self.r0 * (-((q.x - 5e-3) / 8e-3).powi(2)).exp() * (-d / self.z0).exp())
            .collect();
        Ok(PairLoads {
            wheel: WearLoad {
                basis: LoadBasis::PerMetreRun,
                depth,
                lost: 0.0,
            },
            rail: WearLoad::zero(LoadBasis::PerAxlePassage, rail.len()),
        })
    }
}

#[test]
fn halving_the_step_converges_to_the_closed_form() {
    // Closed form at the band centre (y = 5 mm, where the tread is within 0.3° of flat so
    // normal and vertical depth agree): d = z0 ln(1 + r0 x / z0) = 10 mm · ln 1.2 = 1.823 mm
    // for r0 = 2e-8, z0 = 10 mm, x = 100 km. Explicit steps of Δd err by about Δd/(2 z0)
    // relative: 0.5 % at 0.1 mm, 0.25 % at 0.05 mm. Check both against the closed form within
    // 1 %, and that halving the step halves the error (within 0.4 of the ratio 2).
    let wheel = s1002(DEFAULT_SPACING_M).unwrap();
    let rail = uic60(RailInclination::OneIn40, DEFAULT_SPACING_M).unwrap();
    let mut settings = adaptive(0.1);
    settings.smoothing = Smoothing::None;
    let expected = 10.0 * (1.0f64 + 2e-8 * 1e5 / 1e-2).ln();
    let mut at_centre = |d: f64| {
        let mut provider = DecayingBand {
            reference: wheel.clone(),
            r0: 2e-8,
            z0: 1e-2,
        };
        settings.step = StepStrategy::Adaptive {
            wheel_depth_mm: d,
            rail_depth_mm: d,
            max_wheel_km: 1e6,
            max_rail_axle_passages: 1e9,
        };
        let snaps = evolve_wheel(&mut provider, &wheel, &rail, 100e3, &settings).unwrap();
        let last = &snaps.last().unwrap().profile;
        let s = last.crossings_at_y(5e-3)[0];
        let s0 = wheel.crossings_at_y(5e-3)[0];
        (last.point_at(s).y - wheel.point_at(s0).y) / MM
    };
    let (coarse, fine) = (at_centre(0.1), at_centre(0.05));
    let (e_coarse, e_fine) = ((coarse - expected).abs(), (fine - expected).abs());
    assert!(
        e_coarse < 0.01 * expected && e_fine < 0.01 * expected,
        "{coarse} / {fine} vs {expected}"
    );
    assert!(
        e_fine < e_coarse,
        "halving the step must reduce the error: {e_coarse} → {e_fine}"
    );
    assert!(
        (e_coarse / e_fine - 2.0).abs() < 0.4,
        "first-order convergence: ratio {}",
        e_coarse / e_fine
    );
}

#[test]
fn bad_histories_name_row_and_column() {
    let header = "distance_m,speed_mps,side,patch,y_wheel_mm,y_rail_mm,contact_angle_rad,rolling_radius_mm,a_mm,b_mm,normal_force_n,creep_long,creep_lat,spin_per_m\n";
    let good_row = "0,20,left,0,0,0,0.03,460,6,4,60000,0.001,0.002,0.1\n";
    let p = Path::new("h.csv");
    // Missing column.
    match parse_history(p, "distance_m,side\n0,left\n") {
        Err(HistoryError::MissingColumn { column, line, .. }) => {
            assert_eq!((column, line), ("patch", 1))
        }
        other => panic!("{other:?}"),
    }
    // Non-finite, negative load, negative speed, unknown side.
    for (row, column) in [
        (
            "1,20,left,0,0,0,0.03,460,6,4,NaN,0.001,0.002,0.1",
            "normal_force_n",
        ),
        (
            "1,20,left,0,0,0,0.03,460,6,4,-5,0.001,0.002,0.1",
            "normal_force_n",
        ),
        (
            "1,-3,left,0,0,0,0.03,460,6,4,60000,0.001,0.002,0.1",
            "speed_mps",
        ),
        (
            "1,20,middle,0,0,0,0.03,460,6,4,60000,0.001,0.002,0.1",
            "side",
        ),
    ] {
        match parse_history(p, &format!("{header}{good_row}{row}\n")) {
            Err(HistoryError::Value {
                line, column: c, ..
            }) => assert_eq!((line, c.as_str()), (3, column), "{row}"),
            other => panic!("{row}: {other:?}"),
        }
    }
    // One distance only: no run length.
    assert!(matches!(
        parse_history(p, &format!("{header}{good_row}")),
        Err(HistoryError::File { .. })
    ));
}

#[test]
fn strips_beyond_the_profile_are_counted_as_lost() {
    let wheel = s1002(DEFAULT_SPACING_M).unwrap();
    let grid = WearGrid::new(&wheel);
    let mut load = WearLoad::zero(LoadBasis::PerMetreRun, grid.len());
    let strips = [StripWear {
        eta: 0.0,
        width: 2e-3,
        depth_per_passage: 1e-6,
    }];
    railwear::wear::load::deposit_strips(&grid, &mut load, &strips, wheel.total_length(), 1.0, 1.0);
    // Centred on the last point, half the strip lies beyond the end: 1e-6 × 2e-3 / 2 lost.
    assert!((load.lost - 1e-9).abs() < 1e-21, "lost {}", load.lost);
    assert!(
        (load.area(&grid) - 1e-9).abs() < 1e-21,
        "area {}",
        load.area(&grid)
    );
}

/// Largest depth of `next` below `previous` along `previous`'s normals (m).
fn removed_depth(previous: &Profile, next: &Profile) -> f64 {
    railwear::profile::wear_ops::depth_along_normals(previous, next)
        .into_iter()
        .flatten()
        .fold(0.0, f64::max)
}

#[test]
fn a_step_sized_on_the_smoothed_depth_removes_its_depth_limit() {
    // A band of 0.3 mm (narrower than the σ = 1 mm Gaussian smoothing): sized on the raw
    // load, a step removes only the smoothed fraction of the 0.1 mm limit; sized on the
    // smoothed load (`step_depth = smoothed`, as the planner), it removes the limit itself at
    // its deepest point. Measured independently as the largest normal depth between the two
    // profiles: the removal is along the old normals, so they agree to the re-fit of the
    // spline (≪ 1 %); tolerance 1 % of the limit.
    let wheel = s1002(DEFAULT_SPACING_M).unwrap().resampled(700).unwrap();
    let rail = uic60(RailInclination::OneIn40, DEFAULT_SPACING_M).unwrap();
    let mut narrow = GaussianBand {
        centre_y: 5e-3,
        width: 0.3e-3,
        peak_per_m: 2e-8,
    };
    let mut settings = adaptive(0.1);
    settings.smoothing = Smoothing::default();
    let raw = evolve_wheel(&mut narrow, &wheel, &rail, 200e3, &settings).unwrap();
    settings.step_depth = StepDepth::Smoothed;
    let smoothed = evolve_wheel(&mut narrow, &wheel, &rail, 200e3, &settings).unwrap();
    let limit = 0.1 * MM;
    let removed = |snaps: &[railwear::wear::Snapshot]| -> Vec<f64> {
        snaps
            .windows(2)
            .map(|w| removed_depth(&w[0].profile, &w[1].profile))
            .collect()
    };
    let (raw_removed, smoothed_removed) = (removed(&raw), removed(&smoothed));
    // Every full step (the last one is cut to the total).
    assert!(smoothed_removed.len() > 5, "{smoothed_removed:?}");
    for d in &smoothed_removed[..smoothed_removed.len() - 1] {
        assert!((d - limit).abs() < 0.01 * limit, "removed {} mm", d / MM);
    }
    assert!(
        raw_removed.iter().all(|d| *d < 0.5 * limit),
        "{raw_removed:?}"
    );
    assert!(
        smoothed.len() < raw.len() / 2,
        "{} vs {} steps",
        smoothed.len(),
        raw.len()
    );
}
