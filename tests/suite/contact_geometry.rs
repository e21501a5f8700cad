//! Wheelset contact geometry and tables: S1002 on UIC60 1:40 (gauge 1435, flange-back 1360)
//! against the Manchester contact benchmark reference outputs (REFERENCE Part 2 §3.6, CONTACT
//! `mbench_a22_*.ref_out`), a pure cone against its closed form, and mirror symmetry.

use nalgebra::Vector2;
use railwear::contact::geometry::gauge_point_y;
use railwear::contact::*;
use railwear::profile::standard::{s1002, uic60, RailInclination, DEFAULT_SPACING_M};
use railwear::profile::{Profile, ProfileKind};

fn manchester() -> ContactGeometry {
    let w = s1002(DEFAULT_SPACING_M).unwrap();
    let r = uic60(RailInclination::OneIn40, DEFAULT_SPACING_M).unwrap();
    ContactGeometry::symmetric(
        &w,
        &r,
        GeometryParams::default(),
        0.0,
        GeometryOptions::default(),
    )
    .unwrap()
}

/// Our y is positive to the left, CONTACT's to the right: our left wheel at +y is CONTACT's
/// right ("flange-side") wheel at +y, and our roll is minus CONTACT's. CONTACT's case has
/// elastic contact at 10 kN and a yaw of 2.4 mrad/mm; ours is rigid and unyawed. The roll is
/// set by the rolling radii at the contact points, which the elastic approach (≈ 0.02 mm)
/// and the yaw shift slightly: observed differences are ≤ 5 %, so 10 %.
#[test]
fn roll_matches_the_manchester_benchmark() {
    let g = manchester();
    let reference = [
        (0.5, -2.304e-5),
        (1.0, -5.049e-5),
        (1.5, -8.103e-5),
        (2.0, -1.1280e-4),
        (3.0, -1.8030e-4),
        (4.0, -2.5570e-4),
        (5.0, -3.5540e-4),
        (6.0, -6.2720e-4),
        (6.5, -4.3760e-3),
        (7.0, -6.3930e-3),
        (8.0, -8.6060e-3),
        (9.0, -1.010113e-2),
        (10.0, -1.126431e-2),
    ];
    let mut roll = 0.0;
    for (y_mm, contact_roll) in reference {
        let c = g.solve(y_mm * 1e-3, roll).unwrap();
        roll = c.roll;
        assert!(
            (c.roll / -contact_roll - 1.0).abs() < 0.10,
            "y {y_mm}: roll {} vs {}",
            c.roll,
            -contact_roll
        );
    }
}

/// Contact angle on the flange-side wheel (CONTACT reference output, REFERENCE Part 2 §3.6).
/// At 5 mm CONTACT merges tread and flange-root contact; our touching point is the flange root.
/// Tolerance 0.03 rad: CONTACT reports the angle at its weighted contact reference (elastic).
#[test]
fn flange_side_contact_angle_matches_the_benchmark() {
    let g = manchester();
    for (y_mm, angle) in [
        (2.0, 0.081),
        (4.0, 0.108),
        (5.0, 0.29),
        (6.0, 0.42),
        (6.5, 1.159),
    ] {
        let c = g.solve(y_mm * 1e-3, 0.0).unwrap();
        let got = c.side(Side::Left).primary().contact_angle;
        assert!(
            (got - angle).abs() < 0.03,
            "y {y_mm}: contact angle {got} vs {angle}"
        );
    }
}

/// Δr derived from the benchmark outputs (REFERENCE Part 2 §3.6) for 1–4.5 mm. Observed
/// differences ≤ 4.5 % (elastic weighted reference point and yaw in CONTACT); 6 %. At 0.5 mm
/// CONTACT's reference point is a weighted centre of the two near-simultaneous tread
/// interpenetrations (our y = 0 shows two points 8.5 µm apart), so it is not compared.
#[test]
fn delta_r_matches_the_benchmark() {
    let g = manchester();
    for (y_mm, dr_mm) in [
        (1.0, 0.604),
        (1.5, 0.705),
        (2.0, 0.797),
        (2.5, 0.889),
        (3.0, 0.989),
        (3.5, 1.100),
        (4.0, 1.230),
        (4.5, 1.390),
    ] {
        let c = g.solve(y_mm * 1e-3, 0.0).unwrap();
        assert!(
            (c.delta_r * 1e3 / dr_mm - 1.0).abs() < 0.06,
            "y {y_mm}: Δr {} mm vs {dr_mm}",
            c.delta_r * 1e3
        );
    }
}

/// Centred wheelset at 10 kN: CONTACT reports p_max 338.3 MPa and approach 0.0160 mm on one
/// patch (REFERENCE Part 2 §3.6). The rigid geometry shows a second tread point 8.5 µm away,
/// which the load sharing loads too; the main patch's Hertz p0 and approach must match within
/// 3 % and 5 % (CONTACT solves the exact non-Hertzian elastic problem; the contact here is
/// nearly Hertzian).
#[test]
fn centred_hertz_patch_matches_the_benchmark() {
    let g = manchester();
    let c = g.solve(0.0, 0.0).unwrap();
    let loads = hertz_load_sharing(c.side(Side::Left), 10_000.0, &Material::default()).unwrap();
    let main = loads
        .patches
        .iter()
        .flatten()
        .max_by(|a, b| a.normal_force.total_cmp(&b.normal_force))
        .unwrap();
    assert!(
        (main.p0 / 338.3e6 - 1.0).abs() < 0.03,
        "p0 {} MPa",
        main.p0 / 1e6
    );
    assert!(
        (main.approach / 0.0160e-3 - 1.0).abs() < 0.05,
        "approach {} mm",
        main.approach * 1e3
    );
    let vertical: f64 = c
        .side(Side::Left)
        .points()
        .iter()
        .zip(&loads.patches)
        .filter_map(|(p, h)| h.map(|h| h.normal_force * p.contact_angle.cos()))
        .sum();
    assert!((vertical / 10_000.0 - 1.0).abs() < 1e-9);
}

/// Flange contact appears where the flange clearance closes. Independent bound from the
/// profiles alone: at the gauge height (14 mm below the rail top) the lateral gap between the
/// wheel's flange flank and the rail's gauge point is the clearance c; a shift c would make the
/// profiles overlap there, so flange contact (contact angle > 0.8 rad) must have appeared at a
/// shift ≤ c, and it cannot appear more than ~1 mm earlier (the flank above the gauge height
/// is steeper than 1:1 for S1002). The benchmark shows it between 6.0 and 6.5 mm.
#[test]
fn flange_contact_appears_where_the_clearance_closes() {
    let g = manchester();
    let params = GeometryParams::default();
    let rail = g.rail(Side::Left);
    let wheel = g.wheel(Side::Left);
    let top = rail.points()[rail.extreme_point_index()].y;
    let gauge_y = gauge_point_y(rail, params.gauge_depth_m).unwrap();
    let flank_y = wheel
        .crossings_at_z(top - params.gauge_depth_m)
        .into_iter()
        .map(|s| wheel.point_at(s).x)
        .filter(|&y| y > -0.065)
        .fold(f64::NEG_INFINITY, f64::max);
    let clearance =
        (0.5 * params.gauge_m + 0.0 * gauge_y) - (params.wheel_datum_offset() + flank_y);
    let table = ContactTable::build(&g, &ShiftRange::default()).unwrap();
    let first = table
        .rows()
        .iter()
        .find(|r| r.shift > 0.0 && r.side(Side::Left).primary().contact_angle > 0.8)
        .map(|r| r.shift)
        .unwrap();
    assert!(
        first <= clearance + 1e-9 && first > clearance - 1e-3,
        "flange contact at {first}, clearance {clearance}"
    );
    assert!(
        first > 6.0e-3 && first <= 6.5e-3 + 1e-9,
        "flange contact at {} mm",
        first * 1e3
    );
    // Flange contact has a large rolling radius: Δr jumps by > 10 mm (r at the flange root).
    assert!(table.delta_r(first).unwrap() > 10e-3);
}

/// Mirror symmetry of the scan: with the same profiles on both sides, shifting right mirrors
/// shifting left — roll and Δr change sign, the left wheel's points become the right's. The
/// side computations are mirror images term by term; the roll iteration stops at |D| < 1e-11 m,
/// so 1e-9 (relative, or absolute in metres for positions).
#[test]
fn scan_is_mirror_symmetric() {
    let g = manchester();
    for y_mm in [0.7, 2.0, 4.9, 6.4, 9.0] {
        let y = y_mm * 1e-3;
        let plus = g.solve(y, 0.0).unwrap();
        let minus = g.solve(-y, 0.0).unwrap();
        assert!((plus.roll + minus.roll).abs() < 1e-9 * plus.roll.abs().max(1e-6));
        assert!((plus.delta_r + minus.delta_r).abs() < 1e-9);
        for (a, b) in [(Side::Left, Side::Right), (Side::Right, Side::Left)] {
            let (pa, pb) = (plus.side(a).points(), minus.side(b).points());
            assert_eq!(pa.len(), pb.len(), "y {y_mm}");
            for (p, q) in pa.iter().zip(pb) {
                for (x, y) in [
                    (p.wheel_y, q.wheel_y),
                    (p.rail_y, q.rail_y),
                    (p.rolling_radius, q.rolling_radius),
                    (p.separation, q.separation),
                ] {
                    assert!((x - y).abs() < 1e-9, "y {y_mm}: {x} vs {y}");
                }
                assert!((p.contact_angle - q.contact_angle).abs() < 1e-7);
            }
        }
    }
    // With yaw, mirroring also flips the yaw.
    let w = s1002(DEFAULT_SPACING_M).unwrap();
    let r = uic60(RailInclination::OneIn40, DEFAULT_SPACING_M).unwrap();
    let opts = GeometryOptions::default();
    let gp = ContactGeometry::symmetric(&w, &r, GeometryParams::default(), 0.01, opts).unwrap();
    let gm = ContactGeometry::symmetric(&w, &r, GeometryParams::default(), -0.01, opts).unwrap();
    let (a, b) = (
        gp.solve(6.5e-3, 0.0).unwrap(),
        gm.solve(-6.5e-3, 0.0).unwrap(),
    );
    assert!((a.roll + b.roll).abs() < 1e-9 && (a.delta_r + b.delta_r).abs() < 1e-9);
    let (pa, pb) = (a.side(Side::Left).primary(), b.side(Side::Right).primary());
    assert!((pa.lead - pb.lead).abs() < 1e-9 && (pa.wheel_y - pb.wheel_y).abs() < 1e-9);
}

/// Δr(y) is odd in y for symmetric profiles (table nodes at ±y).
#[test]
fn delta_r_is_odd() {
    let table = ContactTable::build(&manchester(), &ShiftRange::default()).unwrap();
    for k in 1..=120 {
        let y = k as f64 * 1e-4;
        let (p, m) = (table.delta_r(y).unwrap(), table.delta_r(-y).unwrap());
        assert!((p + m).abs() < 1e-9, "y {y}: {p} {m}");
    }
    assert!(table.delta_r(0.0).unwrap().abs() < 1e-12);
}

/// A conical wheel (slope γ = 1:20) on a rail head of radius R = 300 mm. Rigid kinematics
/// (derived here, small angles): a shift y moves each wheel's contact by y + (R + r0)φ along
/// the cone (the rail contact slides by Rφ on the crown as the roll φ tilts the cone, and the
/// roll about the axle moves the wheel's bottom by r0φ), so Δr = 2γ(y + (R + r0)φ); the axle
/// heights give 2lφ = Δr − 2γRφ with l the lateral semi-distance of the contact points. Hence
/// tan γe = γ(l + γR)/(l − γr0) — Wickens's linearised effective conicity for a cone
/// (R_wheel → ∞), independent of amplitude while contact stays on the cone. Neglected terms
/// are O(γ²) relative to the correction, i.e. ~1e-4 of γ: tolerance 2e-5 absolute.
#[test]
fn cone_has_its_linearised_conicity() {
    let slope = 0.05;
    let radius = 0.3;
    let wheel: Vec<Vector2<f64>> = (0..=280)
        .map(|k| {
            let y = -0.07 + 0.0005 * k as f64;
            Vector2::new(y, slope * y)
        })
        .collect();
    let wheel = Profile::new(ProfileKind::Wheel, wheel).unwrap();
    // R300 head ±30 mm with origin at its top, and steep sides for the gauge point.
    let mut rail = vec![Vector2::new(-0.032, -0.030)];
    for k in 0..=600 {
        let y = -0.03 + 1e-4 * k as f64;
        rail.push(Vector2::new(
            y,
            -(radius - (radius * radius - y * y).sqrt()),
        ));
    }
    rail.push(Vector2::new(0.032, -0.030));
    let rail = Profile::new(ProfileKind::Rail, rail).unwrap();
    let params = GeometryParams::default();
    let g =
        ContactGeometry::symmetric(&wheel, &rail, params, 0.0, GeometryOptions::default()).unwrap();
    let centred = g.solve(0.0, 0.0).unwrap();
    let l = g.rail_offset(Side::Left) + centred.side(Side::Left).primary().rail_y;
    let r0 = params.nominal_radius_m;
    let expected = slope * (l + slope * radius) / (l - slope * r0);
    let table = ContactTable::build(
        &g,
        &ShiftRange {
            from_m: -0.01,
            to_m: 0.01,
            step_m: 1e-4,
        },
    )
    .unwrap();
    for a_mm in [1.0, 3.0, 6.0, 10.0] {
        let c = table.equivalent_conicity(a_mm * 1e-3).unwrap();
        assert!(
            (c - expected).abs() < 2e-5,
            "ŷ {a_mm}: tan γe {c} vs {expected}"
        );
    }
    // The contact sits where the rail slope equals the cone's: R·γ from the crown.
    let p = centred.side(Side::Left).primary();
    assert!(
        (p.rail_y + radius * slope).abs() < 2e-5 && (p.contact_angle - slope.atan()).abs() < 1e-4
    );
}

/// EN 15302 conicity of new S1002 on UIC60 1:40 at 3 mm: REFERENCE Part 2 §4.5 gives ≈ 0.18
/// (derived from the benchmark, elastic and yawed) and asks for the Annex F tolerance ±min(0.05,
/// ½·tan γe).
#[test]
fn s1002_uic60_conicity_at_3_mm() {
    let table = ContactTable::build(&manchester(), &ShiftRange::default()).unwrap();
    let c = table.equivalent_conicity(3e-3).unwrap();
    assert!((c - 0.18).abs() < 0.05, "tan γe(3 mm) = {c}");
    // REFERENCE Part 2 §4.3 evaluated both definitions on the benchmark's (elastic, yawed) Δr:
    // 0.224/0.223, 0.182/0.182, 0.164/0.164 at 2/3/4 mm. Ours is rigid and unyawed; observed
    // differences ≤ 0.005, inside the Annex F tolerance (±0.05): 0.01. At 1 mm CONTACT's Δr at
    // 0.5 mm differs (see `delta_r_matches_the_benchmark`), so 1 mm is not compared. The two
    // definitions, evaluated independently here, agree to 0.005 from 1 to 4 mm.
    for (a_mm, reference) in [
        (1.0, None),
        (2.0, Some(0.223)),
        (3.0, Some(0.182)),
        (4.0, Some(0.164)),
    ] {
        let h = table.equivalent_conicity(a_mm * 1e-3).unwrap();
        let b = table.equivalent_conicity_annex_b(a_mm * 1e-3).unwrap();
        assert!(
            (h - b).abs() < 0.005,
            "ŷ {a_mm}: harmonic {h} vs Annex B {b}"
        );
        if let Some(r) = reference {
            assert!(
                (b - r).abs() < 0.01,
                "ŷ {a_mm}: Annex B {b} vs benchmark {r}"
            );
        }
    }
}

/// Table lookup: nodes reproduce the direct solve, shifts outside the table are errors, and the
/// key identifies the inputs.
#[test]
fn table_lookup_and_key() {
    let g = manchester();
    let range = ShiftRange {
        from_m: -0.003,
        to_m: 0.003,
        step_m: 1e-4,
    };
    let table = ContactTable::build(&g, &range).unwrap();
    let direct = g.solve(1.2e-3, 0.0).unwrap();
    let sampled = table.sample(1.2e-3).unwrap();
    assert!((sampled.delta_r - direct.delta_r).abs() < 1e-9);
    assert!((sampled.roll - direct.roll).abs() < 1e-9);
    let mid = table.sample(1.25e-3).unwrap();
    let (lo, hi) = (
        table.delta_r(1.2e-3).unwrap(),
        table.delta_r(1.3e-3).unwrap(),
    );
    assert!((mid.delta_r - 0.5 * (lo + hi)).abs() < 1e-12);
    assert!(matches!(
        table.sample(3.5e-3),
        Err(ContactError::ShiftOutsideTable { .. })
    ));
    assert!(table.equivalent_conicity(4e-3).is_err());
    assert_eq!(*table.key(), ContactTableKey::new(&g, &range));
    let other = ShiftRange {
        step_m: 5e-5,
        ..range
    };
    assert_ne!(*table.key(), ContactTableKey::new(&g, &other));
}

/// Profiles that never touch (rail placed far from the wheel) are an error, not NaN.
#[test]
fn profiles_that_never_touch_are_an_error() {
    let w = s1002(DEFAULT_SPACING_M).unwrap();
    let r = uic60(RailInclination::OneIn40, DEFAULT_SPACING_M).unwrap();
    let params = GeometryParams {
        gauge_m: 2.2,
        ..GeometryParams::default()
    };
    let g = ContactGeometry::symmetric(&w, &r, params, 0.0, GeometryOptions::default()).unwrap();
    assert!(matches!(
        g.solve(0.0, 0.0),
        Err(ContactError::NoOverlap { .. })
    ));
    assert!(ContactGeometry::symmetric(
        &r,
        &r,
        GeometryParams::default(),
        0.0,
        GeometryOptions::default()
    )
    .is_err());
}

/// A march that runs out of solutions far out on the flange ends the table there (the
/// flange of S1002 passes over the rail head well before ±150 mm), keeping every node a full
/// build solves: the rows inside ±12 mm equal the untruncated table's, the untruncated
/// build over the same span fails, and a failure nearer the centre than `keep_m` is
/// still an error.
#[test]
fn a_table_ends_where_the_geometry_has_no_solution() {
    let g = manchester();
    let wide = ShiftRange {
        from_m: -0.15,
        to_m: 0.15,
        step_m: 1e-4,
    };
    assert!(ContactTable::build(&g, &wide).is_err());
    let truncated = ContactTable::build_truncated(&g, &wide, 0.005).unwrap();
    let (min, max) = truncated.range();
    assert!(min >= -0.15 && max <= 0.15 && (min > -0.15 || max < 0.15));
    assert!(min <= -0.012 && max >= 0.012, "range {min} … {max}");
    let inner = ContactTable::build(&g, &ShiftRange::default()).unwrap();
    for row in inner.rows() {
        let sampled = truncated.sample(row.shift).unwrap();
        assert!((sampled.roll - row.roll).abs() < 1e-12);
        assert!((sampled.delta_r - row.delta_r).abs() < 1e-12);
    }
    let beyond = min.abs().max(max.abs()) + 1e-3;
    assert!(ContactTable::build_truncated(&g, &wide, beyond).is_err());
}
