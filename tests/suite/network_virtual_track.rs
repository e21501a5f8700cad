//! Statistical virtual track against seed 002 Table 1: a network built from the table — one
//! arc section per class at the class's mean radius, cant and speed, of length p_k, and a
//! straight section of 52.3 % — must give back the table's classes and weights. Also the
//! equal-width binning on a small network, the error statistics and the bundled scenarios.

use crate::common;

use railwear::network::{virtual_track, VirtualTrackOptions};

/// One row of a radius class: (cant h mm, speed V km/h, weight p_k %).
type CantRow = (f64, f64, f64);
/// A radius class: (R_min, R_max, R_m, rows), m.
type RadiusClass = (f64, f64, f64, &'static [CantRow]);

/// Seed 002 Table 1.
const TABLE_1: [RadiusClass; 10] = [
    (
        250.0,
        278.0,
        263.0,
        &[(90.0, 65.0, 1.90), (160.0, 75.0, 4.21)],
    ),
    (
        278.0,
        313.0,
        294.0,
        &[(90.0, 70.0, 1.11), (160.0, 80.0, 1.62)],
    ),
    (
        313.0,
        357.0,
        333.0,
        &[(90.0, 70.0, 0.44), (140.0, 80.0, 1.24)],
    ),
    (
        357.0,
        417.0,
        385.0,
        &[(50.0, 70.0, 0.80), (120.0, 80.0, 1.33), (150.0, 90.0, 4.17)],
    ),
    (
        417.0,
        500.0,
        455.0,
        &[(80.0, 70.0, 1.44), (100.0, 80.0, 4.72), (130.0, 90.0, 1.29)],
    ),
    (
        500.0,
        625.0,
        556.0,
        &[
            (10.0, 70.0, 0.14),
            (80.0, 80.0, 1.52),
            (90.0, 85.0, 2.01),
            (150.0, 110.0, 1.46),
        ],
    ),
    (
        625.0,
        833.0,
        714.0,
        &[
            (10.0, 70.0, 0.09),
            (70.0, 85.0, 1.56),
            (90.0, 95.0, 1.77),
            (130.0, 115.0, 0.78),
        ],
    ),
    (
        833.0,
        1250.0,
        1000.0,
        &[
            (10.0, 70.0, 1.10),
            (50.0, 85.0, 2.41),
            (120.0, 130.0, 2.16),
            (140.0, 140.0, 0.93),
        ],
    ),
    (
        1250.0,
        2500.0,
        1667.0,
        &[
            (0.0, 70.0, 0.17),
            (30.0, 85.0, 1.91),
            (80.0, 140.0, 1.68),
            (90.0, 145.0, 0.99),
            (150.0, 160.0, 0.17),
        ],
    ),
    (
        2500.0,
        10000.0,
        5000.0,
        &[
            (0.0, 70.0, 1.08),
            (20.0, 120.0, 1.21),
            (50.0, 160.0, 0.25),
            (100.0, 160.0, 0.004),
        ],
    ),
];
const STRAIGHT_PERCENT: f64 = 52.3;
/// 1 % of the table = this many metres of track.
const METRES_PER_PERCENT: f64 = 1000.0;

/// The table as a network: nodes N0, N1, …; section k an arc of class k (alternately left and
/// right), then a straight. Arcs only — no transitions — so every metre is in its class.
fn table_network() -> String {
    let mut s = String::from(
        "[network]\nname = \"seed 002 Table 1\"\n[defaults]\ntrack = \"single\"\nrail_steel = \"R260\"\nirregularity = \"fra5\"\n[defaults.rail]\nprofile = \"rails/uic60_1in20.csv\"\n",
    );
    let mut k = 0;
    for (_, _, rm, rows) in TABLE_1 {
        for &(h, v, p) in rows {
            let radius = if k % 2 == 0 { rm } else { -rm };
            s.push_str(&common::node(&format!("N{k}"), "boundary"));
            s.push_str(&format!(
                "[[section]]\nid = \"C{k}\"\nfrom = \"N{k}\"\nto = \"N{}\"\nspeed_kmh = {v}\n[section.geometry]\n[[section.geometry.element]]\nkind = \"arc\"\nlength_m = {}\nradius_m = {radius}\ncant_mm = {h}\n",
                k + 1,
                p * METRES_PER_PERCENT
            ));
            k += 1;
        }
    }
    s.push_str(&common::node(&format!("N{k}"), "boundary"));
    s.push_str(&common::node("END", "station"));
    s.push_str(&format!(
        "[[section]]\nid = \"STRAIGHT\"\nfrom = \"N{k}\"\nto = \"END\"\nspeed_kmh = 140\n[section.geometry]\n[[section.geometry.element]]\nkind = \"straight\"\nlength_m = {}\n",
        STRAIGHT_PERCENT * METRES_PER_PERCENT
    ));
    s
}

fn seed_002_options() -> VirtualTrackOptions {
    VirtualTrackOptions {
        classes: 10,
        radius_edges_m: Some(vec![
            250.0, 278.0, 313.0, 357.0, 417.0, 500.0, 625.0, 833.0, 1250.0, 2500.0, 10000.0,
        ]),
        cant_edges_mm: vec![0.0, 40.0, 80.0, 120.0, 160.0, 200.0],
    }
}

#[test]
fn virtual_track_of_the_table_network_reproduces_table_1() {
    let network = common::load_network(&table_network()).unwrap();
    // Every section run once each way: the weights are lengths.
    let passes = vec![[1.0, 1.0]; network.sections().len()];
    let vt = virtual_track(&network, &passes, &seed_002_options()).unwrap();
    let rows: Vec<(f64, f64, f64, f64, f64, f64)> = TABLE_1
        .iter()
        .flat_map(|&(lo, hi, rm, rows)| rows.iter().map(move |&(h, v, p)| (lo, hi, rm, h, v, p)))
        .collect();
    // The printed weights sum to 99.964 % (rounding in the seed): compare shares of the sum.
    let total: f64 = rows.iter().map(|r| r.5).sum::<f64>() + STRAIGHT_PERCENT;
    assert!((total - 99.964).abs() < 1e-9);
    assert_eq!(
        vt.classes.len(),
        rows.len() + 1,
        "33 curve classes and straight track"
    );
    let straight = vt.classes.iter().find(|c| c.straight).unwrap();
    // Weights: sums of lengths over a total, exact to rounding (1e-12).
    assert!((straight.weight - STRAIGHT_PERCENT / total).abs() < 1e-12);
    for &(lo, hi, rm, h, v, p) in &rows {
        let class = vt
            .classes
            .iter()
            .find(|c| {
                !c.straight
                    && (c.mean_radius_m - rm).abs() < 1e-6
                    && (c.cant_m * 1e3 - h).abs() < 1e-9
            })
            .unwrap_or_else(|| panic!("no class R {rm} h {h}"));
        assert!(
            (class.weight - p / total).abs() < 1e-12,
            "R {rm} h {h}: {} vs {}",
            class.weight,
            p / total
        );
        assert!((class.speed_mps * 3.6 - v).abs() < 1e-9);
        assert!(class.radius_min_m <= rm && rm < class.radius_max_m);
        assert!((class.radius_min_m - lo).abs() < 1e-6 && (class.radius_max_m - hi).abs() < 1e-6);
    }
    // One value per class: nothing is lost, every error is zero.
    for s in &vt.comparisons {
        assert!(
            s.error().abs() < 1e-9 * s.network.abs().max(1.0),
            "{}: {} vs {}",
            s.name,
            s.network,
            s.virtual_track
        );
    }
    assert!(vt.ks_curvature < 1e-12 && vt.ks_cant_deficiency < 1e-12);
}

#[test]
fn traffic_weights_the_classes() {
    // Two sections, a tight curve run 3 times as often as a straight of the same length.
    let mut text = common::NETWORK_HEAD.to_string();
    for id in ["A", "B", "C"] {
        text.push_str(&common::node(id, "station"));
    }
    text.push_str(&common::section("AB", "A", "B", 100.0, 80.0));
    text.push_str(&common::section("BC", "B", "C", 100.0, f64::INFINITY));
    let network = common::load_network(&text).unwrap();
    let vt = virtual_track(
        &network,
        &[[2.0, 1.0], [0.5, 0.5]],
        &VirtualTrackOptions::default(),
    )
    .unwrap();
    let curve = vt.classes.iter().find(|c| !c.straight).unwrap();
    assert!((curve.weight - 0.75).abs() < 1e-12);
    assert!((curve.mean_radius_m - 80.0).abs() < 1e-9);
    // Cant deficiency of the class at 40 km/h, no cant: b v² / (R g) with b = 1.5 m.
    let v = 40.0 / 3.6;
    assert!((curve.cant_deficiency_m(1.5) - 1.5 * v * v / (80.0 * 9.80665)).abs() < 1e-12);
}

#[test]
fn equal_width_curvature_bins_and_their_error() {
    // Radii 100 … 1000 m in 10 arcs of equal length: 3 classes of equal curvature width.
    let mut text = common::NETWORK_HEAD.to_string();
    for k in 0..=10 {
        text.push_str(&common::node(&format!("N{k}"), "boundary"));
    }
    for k in 0..10 {
        text.push_str(&common::section(
            &format!("S{k}"),
            &format!("N{k}"),
            &format!("N{}", k + 1),
            100.0,
            100.0 * (k + 1) as f64,
        ));
    }
    let network = common::load_network(&text).unwrap();
    let options = VirtualTrackOptions {
        classes: 3,
        ..VirtualTrackOptions::default()
    };
    let vt = virtual_track(&network, &[[1.0, 0.0]; 10], &options).unwrap();
    assert_eq!(vt.classes.len(), 3);
    let sum: f64 = vt.classes.iter().map(|c| c.weight).sum();
    assert!((sum - 1.0).abs() < 1e-12);
    // Curvatures 0.01/k (k = 1 … 10) 1/m: bins of width (0.01 − 0.001)/3 = 0.003 from 0.001,
    // so [0.001, 0.004) holds k = 3 … 10, [0.004, 0.007) k = 2, [0.007, 0.01] k = 1.
    let mut weights: Vec<f64> = vt.classes.iter().map(|c| c.weight).collect();
    weights.sort_by(f64::total_cmp);
    let expected = [0.1, 0.1, 0.8];
    for (a, b) in weights.iter().zip(&expected) {
        assert!((a - b).abs() < 1e-12, "{weights:?} vs {expected:?}");
    }
    // Within-class spread is lost: RMS curvature and KS distance are not zero, means are.
    let rms = vt
        .comparisons
        .iter()
        .find(|s| s.name == "RMS curvature")
        .unwrap();
    assert!(rms.error() < 0.0 && rms.error().abs() > 1e-6);
    let mean = vt
        .comparisons
        .iter()
        .find(|s| s.name == "mean curvature |κ|")
        .unwrap();
    assert!(mean.error().abs() < 1e-12);
    assert!(vt.ks_curvature > 0.05);
}

#[test]
fn bad_options_and_traffic_are_errors() {
    let network = common::load_network(&common::line_network()).unwrap();
    let n = network.sections().len();
    let ok = vec![[1.0, 1.0]; n];
    let bad_classes = VirtualTrackOptions {
        classes: 0,
        ..VirtualTrackOptions::default()
    };
    assert!(virtual_track(&network, &ok, &bad_classes)
        .unwrap_err()
        .to_string()
        .contains("classes"));
    let bad_edges = VirtualTrackOptions {
        radius_edges_m: Some(vec![500.0, 300.0]),
        ..VirtualTrackOptions::default()
    };
    assert!(virtual_track(&network, &ok, &bad_edges).is_err());
    assert!(virtual_track(
        &network,
        &vec![[0.0, 0.0]; n],
        &VirtualTrackOptions::default()
    )
    .unwrap_err()
    .to_string()
    .contains("no traffic"));
    assert!(virtual_track(
        &network,
        &vec![[-1.0, 0.0]; n],
        &VirtualTrackOptions::default()
    )
    .is_err());
    assert!(virtual_track(&network, &ok[..1], &VirtualTrackOptions::default()).is_err());
}

/// Whether cant `h_mm` belongs to a class's cant bin: 0 to the uncanted bin, else (lo, hi].
fn in_cant_bin(h_mm: f64, (lo, hi): (f64, f64)) -> bool {
    let h = h_mm * 1e-3;
    if h_mm == 0.0 {
        hi == 0.0
    } else {
        lo < h - 1e-12 && h <= hi + 1e-12
    }
}

#[test]
fn bundled_minuetto_line_is_close_to_table_1() {
    let scenario =
        railwear::scenario::Scenario::load(&common::networks_dir().join("minuetto_scenario.toml"))
            .unwrap();
    let passes = scenario.expected_passes().unwrap();
    let vt = virtual_track(&scenario.network, &passes, &scenario.virtual_track).unwrap();
    let straight = vt.classes.iter().find(|c| c.straight).unwrap();
    // Transitions (1 m per 1.5 mm of cant, 30–120 m) move some straight and arc length into
    // neighbouring classes; the line keeps 52.3 % less the transitions straight, so the
    // straight class lies a few per cent below Table 1's 52.3 %.
    eprintln!(
        "straight {:.3} %, KS(κ) {:.4}",
        straight.weight * 100.0,
        vt.ks_curvature
    );
    assert!(straight.weight > 0.45 && straight.weight < 0.523);
    // Every Table 1 class is found with its weight within 1 percentage point: transitions
    // (4.6 % of the line) put their low-curvature, low-cant ends into the wide-radius,
    // small-cant classes — most into R 2500–10000 m, cant ≤ 40 mm (+0.65 pp).
    let mut worst = 0.0_f64;
    for (_, _, rm, rows) in TABLE_1 {
        for &(h, _, p) in rows {
            let w: f64 = vt
                .classes
                .iter()
                .filter(|c| {
                    !c.straight
                        && c.radius_min_m <= rm
                        && rm < c.radius_max_m
                        && in_cant_bin(h, c.cant_range_m)
                })
                .map(|c| c.weight)
                .sum();
            worst = worst.max((w * 100.0 - p).abs());
            assert!(
                (w * 100.0 - p).abs() < 1.0,
                "R {rm} h {h}: {:.3} % vs {p} %",
                w * 100.0
            );
        }
    }
    eprintln!("largest class weight difference from Table 1: {worst:.3} percentage points");
}
