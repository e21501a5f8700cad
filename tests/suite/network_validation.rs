//! Network files: the bundled networks load; every bad input gives an error naming the file
//! and the key path; `railwear network check` / `plot` exit with 1 and write nothing on bad
//! input, and plot a good network as SVG and PNG.

use crate::common;

use clap::Parser;
use railwear::cli::{run, Cli, CliError};
use railwear::network::{Direction, Lubrication, Network, RailSide, TrackUse};

fn error_of(text: &str) -> String {
    match common::load_network(text) {
        Ok(_) => panic!("expected an error for:\n{text}"),
        Err(e) => {
            let m = e.to_string();
            assert!(m.starts_with("networks/test.toml: "), "{m}");
            m
        }
    }
}

fn run_args(args: &[&str]) -> Result<(), CliError> {
    let mut all = vec!["railwear"];
    all.extend_from_slice(args);
    run(Cli::try_parse_from(all).expect("arguments parse"))
}

#[test]
fn bundled_networks_load() {
    for (file, km) in [
        ("florence_t1.toml", 7.4),
        ("tvarbanan.toml", 13.0),
        ("minuetto_mainline.toml", 100.0),
    ] {
        let n = Network::load(&common::networks_dir().join(file)).unwrap();
        assert_eq!(n.connected_parts(), 1, "{file}");
        // Line length without the depot spur: within 1 % of the seed's figure.
        let depot: f64 = n
            .sections()
            .iter()
            .filter(|s| n.node(s.from).kind == railwear::network::NodeKind::Depot)
            .map(|s| s.length_m())
            .sum();
        let line_km = (n.line_length_m() - depot) / 1000.0;
        assert!((line_km - km).abs() < 0.01 * km, "{file}: {line_km} km");
    }
    let t1 = Network::load(&common::networks_dir().join("florence_t1.toml")).unwrap();
    let stations = t1
        .nodes()
        .filter(|(_, n)| n.kind == railwear::network::NodeKind::Station)
        .count();
    assert_eq!(
        stations, 16,
        "14 intermediate stops and two termini (seed 000)"
    );
    let tightest = t1
        .sections()
        .iter()
        .flat_map(|s| s.pieces())
        .map(|p| p.radius_m())
        .fold(f64::INFINITY, f64::min);
    assert!((tightest - 25.0).abs() < 1e-9, "curve A-V08, R 25 m");
    let av08 = t1.section(t1.section_index("AV08").unwrap());
    assert!((av08.speed_mps(Direction::Forward) * 3.6 - 14.0).abs() < 1e-9);
    // Tvärbanan: the R 85 site curve, lubricated high rail 43 m before the site (seed 001).
    let tv = Network::load(&common::networks_dir().join("tvarbanan.toml")).unwrap();
    let k85 = tv.section(tv.section_index("K85").unwrap());
    assert!(
        matches!(k85.rail(RailSide::Right).lubrication, Lubrication::Deliberate { lubricator_distance_m } if lubricator_distance_m == -4.0)
    );
    assert_eq!(k85.rail(RailSide::Left).lubrication, Lubrication::Natural);
    assert_eq!(k85.track_use(Direction::Reverse), TrackUse::ReverseTrack);
}

#[test]
fn a_small_network_is_a_directed_graph_with_both_directions() {
    let n = common::load_network(&common::line_network()).unwrap();
    assert_eq!(n.graph().node_count(), 5);
    assert_eq!(n.graph().edge_count(), 8, "two edges per section");
    let route = n.route(&["D".into(), "C".into(), "B".into()], "r").unwrap();
    assert_eq!(route.len(), 2);
    assert_eq!(route[0].direction, Direction::Reverse);
    assert_eq!(n.section(route[0].section).id, "CD");
    // A rail defaults to dry, unlubricated.
    assert_eq!(
        n.section(0).rail(RailSide::Left).lubrication,
        Lubrication::None
    );
}

#[test]
fn unknown_node_names_the_key_path() {
    let text =
        common::line_network().replace("from = \"C\"\nto = \"D\"", "from = \"C\"\nto = \"X\"");
    let m = error_of(&text);
    assert!(m.contains("section[2].to = \"X\": unknown node"), "{m}");
}

#[test]
fn duplicate_ids_are_errors() {
    let text = common::line_network() + &common::node("B", "station");
    let m = error_of(&text);
    assert!(
        m.contains("node[5].id = \"B\": duplicate id (first used at node[2].id)"),
        "{m}"
    );
    let text = common::line_network() + &common::section("AB", "A", "C", 100.0, f64::INFINITY);
    let m = error_of(&text);
    assert!(
        m.contains("section[4].id = \"AB\": duplicate id (first used at section[0].id)"),
        "{m}"
    );
}

#[test]
fn self_loops_and_zero_length_sections_are_errors() {
    let text = common::line_network() + &common::section("LOOP", "B", "B", 100.0, f64::INFINITY);
    assert!(error_of(&text).contains("section[4]: the section starts and ends at node \"B\""));
    let text = common::line_network() + &common::section("Z", "A", "C", 0.0, f64::INFINITY);
    let m = error_of(&text);
    assert!(
        m.contains("section[4].geometry") && m.contains("length_m = 0"),
        "{m}"
    );
    let text = common::line_network()
        + "[[section]]\nid = \"E\"\nfrom = \"A\"\nto = \"C\"\n[section.geometry]\n";
    assert!(error_of(&text).contains("section[4].geometry: the section has zero length"));
    let text = common::line_network() + "[[section]]\nid = \"E\"\nfrom = \"A\"\nto = \"C\"\n";
    assert!(
        error_of(&text).contains("section[4]: give exactly one of `geometry` and `geometry_file`")
    );
}

#[test]
fn missing_and_wrong_profile_files_are_errors() {
    let text = common::line_network().replace("rails/uic60_1in40.csv", "rails/missing.csv");
    let m = error_of(&text);
    assert!(
        m.contains(
            "defaults.rail.profile = \"rails/missing.csv\": the profile file does not exist"
        ),
        "{m}"
    );
    let text = common::line_network().replacen(
        "[section.geometry]",
        "[section.left_rail]\nprofile = \"../fleets/wheels/s1002.csv\"\n[section.geometry]",
        1,
    );
    let m = error_of(&text);
    assert!(
        m.contains("section[0].left_rail.profile") && m.contains("wheel profile"),
        "{m}"
    );
}

#[test]
fn bad_values_are_errors_with_their_unit() {
    let text = common::line_network().replace("speed_kmh = 40.0", "speed_kmh = -5.0");
    let m = error_of(&text);
    assert!(m.contains("speed_kmh = -5 km/h"), "{m}");
    let text = common::line_network().replacen(
        "[section.geometry]",
        "[section.right_rail]\nlubrication = \"deliberate\"\n[section.geometry]",
        1,
    );
    assert!(error_of(&text).contains(
        "section[0].right_rail: lubrication = \"deliberate\" needs lubricator_distance_m"
    ));
    let text = common::line_network().replacen(
        "[section.geometry]",
        "[section.right_rail]\nlubricator_distance_m = 10.0\n[section.geometry]",
        1,
    );
    assert!(error_of(&text)
        .contains("lubricator_distance_m is given but lubrication is not \"deliberate\""));
    let text = common::line_network().replacen("[section.geometry]", "[section.right_rail]\nlubrication = \"deliberate\"\nlubricator_distance_m = -900.0\n[section.geometry]", 1);
    assert!(error_of(&text).contains("section[0].right_rail.lubricator_distance_m = -900 m"));
    let text = common::line_network().replace("irregularity = \"fra4\"", "irregularity = \"fra9\"");
    assert!(error_of(&text).contains("defaults.irregularity = \"fra9\""));
    let text = common::line_network().replace("radius_m = 300", "radius_m = 3");
    let m = error_of(&text);
    assert!(
        m.contains("section[0].geometry") && m.contains("radius_m = 3"),
        "{m}"
    );
    let text = common::line_network().replace("track = \"double\"\n", "");
    assert!(error_of(&text).contains("section[0].track is missing"));
    let text = common::line_network().replace("kind = \"depot\"", "kind = \"yard\"");
    assert!(error_of(&text).contains("yard"));
    let text = common::line_network().replace("[defaults]", "[defaults]\ncolour = \"red\"");
    assert!(error_of(&text).contains("colour"));
}

#[test]
fn routes_through_missing_sections_are_errors() {
    let n = common::load_network(&common::line_network()).unwrap();
    let e = n
        .route(&["A".into(), "C".into()], "operation.route[0].nodes")
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("operation.route[0].nodes[0..1]: no section joins \"A\" and \"C\""),
        "{e}"
    );
    let e = n
        .route(&["A".into(), "Q".into()], "r")
        .unwrap_err()
        .to_string();
    assert!(e.contains("r[1] = \"Q\": unknown node"), "{e}");
    // Two sections between the same nodes make a route ambiguous.
    let text = common::line_network() + &common::section("AB2", "A", "B", 510.0, f64::INFINITY);
    let n = common::load_network(&text).unwrap();
    let e = n
        .route(&["A".into(), "B".into()], "r")
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("2 sections join \"A\" and \"B\" (AB, AB2)"),
        "{e}"
    );
}

#[test]
fn cli_check_and_plot() {
    let dir = common::temp_dir("network-cli");
    let good = common::networks_dir().join("florence_t1.toml");
    run_args(&["network", "check", good.to_str().unwrap()]).unwrap();
    for ext in ["svg", "png"] {
        let out = dir.join(format!("t1.{ext}"));
        run_args(&[
            "network",
            "plot",
            good.to_str().unwrap(),
            "-o",
            out.to_str().unwrap(),
        ])
        .unwrap();
        let bytes = std::fs::read(&out).unwrap();
        match ext {
            "svg" => {
                let svg = String::from_utf8_lossy(&bytes);
                assert!(
                    svg.contains("<svg") && svg.contains("R 25"),
                    "the plan labels the R 25 m curve"
                );
            }
            _ => assert_eq!(&bytes[1..4], b"PNG"),
        }
    }
    // Bad input: exit code 1, the file and key in the message, nothing written.
    std::fs::create_dir_all(dir.join("rails")).unwrap();
    std::fs::copy(
        common::networks_dir().join("rails/uic60_1in40.csv"),
        dir.join("rails/uic60_1in40.csv"),
    )
    .unwrap();
    let bad = dir.join("bad.toml");
    std::fs::write(
        &bad,
        common::line_network().replace("to = \"D\"", "to = \"X\""),
    )
    .unwrap();
    let out = dir.join("bad.svg");
    for args in [
        vec!["network", "check", bad.to_str().unwrap()],
        vec![
            "network",
            "plot",
            bad.to_str().unwrap(),
            "-o",
            out.to_str().unwrap(),
        ],
    ] {
        let e = run_args(&args).unwrap_err();
        assert_eq!(e.exit_code(), 1);
        let m = e.to_string();
        assert!(
            m.contains("bad.toml") && m.contains("section[2].to = \"X\""),
            "{m}"
        );
    }
    assert!(!out.exists());
    let e = run_args(&[
        "network",
        "plot",
        good.to_str().unwrap(),
        "-o",
        dir.join("t1.pdf").to_str().unwrap(),
    ])
    .unwrap_err();
    assert_eq!(e.exit_code(), 1);
    assert!(!dir.join("t1.pdf").exists());
}

#[test]
fn geometry_files_reverse_speeds_and_irregularity_specs() {
    let text = common::line_network().replacen(
        "[section.geometry]\n[[section.geometry.element]]\nkind = \"arc\"\nlength_m = 500\nradius_m = 300\n",
        "speed_reverse_kmh = 25.0\ngeometry_file = \"../tests/data/track_curve.toml\"\n[section.irregularity_spec]\nstep_m = 0.5\n[section.irregularity_spec.spectrum]\nmodel = \"german\"\nlevel = \"low\"\n",
        1,
    );
    let n = common::load_network(&text).unwrap();
    let ab = n.section(0);
    let file = railwear::track::Section::load(&common::repo().join("tests/data/track_curve.toml"))
        .unwrap();
    assert_eq!(ab.length_m(), file.length_m());
    assert!((ab.speed_mps(Direction::Forward) * 3.6 - 40.0).abs() < 1e-12);
    assert!((ab.speed_mps(Direction::Reverse) * 3.6 - 25.0).abs() < 1e-12);
    match &ab.irregularity {
        railwear::network::IrregularitySource::Model(spec) => assert_eq!(spec.step_m, 0.5),
        other => panic!("{other:?}"),
    }
    // Two irregularity sources at once, or a missing geometry file, are errors.
    let both = text.replacen(
        "speed_reverse_kmh = 25.0\n",
        "speed_reverse_kmh = 25.0\nirregularity = \"fra3\"\n",
        1,
    );
    assert!(error_of(&both).contains("section[0]: give at most one of `irregularity`, `irregularity_spec` and `irregularity_file` (found 2)"));
    let missing = text.replace("track_curve.toml", "nothing.toml");
    assert!(error_of(&missing).contains("section[0].geometry_file"));
    let measured = common::line_network().replacen(
        "[section.geometry]",
        "irregularity_file = \"none.csv\"\n[section.geometry]",
        1,
    );
    assert!(error_of(&measured).contains("section[0].irregularity_file"));
}
