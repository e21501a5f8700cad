//! Readers: every supported format, the cleaning they report, mirror invariance of the
//! measures, and one error per kind of bad file, each naming the file and line.

use std::path::{Path, PathBuf};

use railwear::profile::io::{
    read_profile, read_profile_str, to_csv_string, ProfileFormat, ReadOptions,
};
use railwear::profile::measures::{rail_wear, wheel_measures};
use railwear::profile::{ProfileFileError, ProfileKind, MM};

fn data(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data/profiles")
        .join(name)
}

fn read_text(
    content: &str,
    kind: Option<ProfileKind>,
) -> Result<railwear::profile::io::ReadProfile, ProfileFileError> {
    read_profile_str(
        Path::new("test.csv"),
        content,
        ProfileFormat::Text,
        None,
        ReadOptions {
            kind,
            ..Default::default()
        },
    )
}

#[test]
fn miniprof_wheels_measure_as_their_headers_say() {
    // The MiniProf headers carry the instrument's own Sd/Sh/qR (REFERENCE profiles README):
    // an independent computation of the same EN 15313 definitions. Agreement within 0.1 mm
    // (the instrument rounds its reference points; the profiles are 0.2–0.3 mm apart).
    for (file, sd, sh, qr) in [
        ("worn/whl_left_iter288.whl", 36.4023, 28.3512, 5.4454),
        ("worn/whl_left_iter795.whl", 34.33, 35.00, 10.07),
    ] {
        let read = read_profile(&data(file), ReadOptions::default()).unwrap();
        assert_eq!(read.profile.kind(), ProfileKind::Wheel);
        let m = wheel_measures(&read.profile).unwrap();
        assert!(
            (m.flange_thickness / MM - sd).abs() < 0.1,
            "{file}: Sd {}",
            m.flange_thickness / MM
        );
        assert!(
            (m.flange_height / MM - sh).abs() < 0.1,
            "{file}: Sh {}",
            m.flange_height / MM
        );
        assert!((m.qr / MM - qr).abs() < 0.1, "{file}: qR {}", m.qr / MM);
    }
}

#[test]
fn heavy_haul_worn_wheel_reads_with_its_origin_at_the_flange_back() {
    // CONTACT reads this file with FBPOS = 0 (origin at the flange back) and the README gives
    // the flange tip at z = +35.36 mm (down) at y = 20.6 mm: so Sh ≈ 35.4 and the tip lies
    // at y = 20.6 − 70 = −49.4 mm in the internal frame.
    let read = read_profile(&data("worn/worn_high_mileage.prw"), ReadOptions::default()).unwrap();
    assert!((read.report.lateral_shift_mm + 70.0).abs() < 1e-9);
    let m = wheel_measures(&read.profile).unwrap();
    assert!(
        (m.flange_height / MM - 35.36).abs() < 0.05,
        "Sh {}",
        m.flange_height / MM
    );
    let tip = read.profile.points()[read.profile.extreme_point_index()];
    assert!((tip.x / MM + 49.4).abs() < 0.3, "tip at {}", tip.x / MM);
}

#[test]
fn later_rail_iteration_is_more_worn_than_the_earlier() {
    // Both rails are one wear calculation (iterations 288 and 795) in the same MiniProf
    // frame: the later one must have lost material everywhere the measures look.
    let early = read_profile(&data("worn/rail_left_iter288.ban"), ReadOptions::default())
        .unwrap()
        .profile;
    let late = read_profile(&data("worn/rail_left_iter795.ban"), ReadOptions::default())
        .unwrap()
        .profile;
    let w = rail_wear(&late, &early).unwrap();
    assert!(
        w.vertical_wear > 1.0 * MM && w.vertical_wear < 15.0 * MM,
        "vertical {}",
        w.vertical_wear / MM
    );
    assert!(
        w.side_wear > 1.0 * MM && w.side_wear < 20.0 * MM,
        "side {}",
        w.side_wear / MM
    );
    assert!(w.worn_area > 0.0);
    // Reproducible: reading and measuring again gives the same numbers bit for bit.
    let again = rail_wear(
        &read_profile(&data("worn/rail_left_iter795.ban"), ReadOptions::default())
            .unwrap()
            .profile,
        &early,
    )
    .unwrap();
    assert_eq!(w, again);
}

#[test]
fn all_three_encodings_of_the_benchmark_wheel_give_one_profile() {
    // The same 399 points as SIMPACK (with its mirror/inversion flags), as raw CSV (flange
    // towards +y, z down) and as CONTACT-canonical CSV (z down): detection brings all three
    // into the internal frame, identical to rounding.
    let prw = read_profile(&data("MBench_S1002_v3.prw"), ReadOptions::default()).unwrap();
    let raw = read_profile(&data("s1002_mbench.csv"), ReadOptions::default()).unwrap();
    let canon = read_profile(&data("s1002_mbench_canonical.csv"), ReadOptions::default()).unwrap();
    assert!(raw.report.mirrored && raw.report.vertical_flipped);
    assert!(canon.report.vertical_flipped && !canon.report.mirrored);
    for other in [&raw, &canon] {
        assert_eq!(other.profile.len(), prw.profile.len());
        for (a, b) in other.profile.points().iter().zip(prw.profile.points()) {
            assert!((a - b).norm() < 1e-12);
        }
    }
}

#[test]
fn a_mirrored_file_gives_identical_measures() {
    let original = read_profile(&data("MBench_S1002_v3.prw"), ReadOptions::default()).unwrap();
    let mirrored_text: String = to_csv_string(&original.profile, "")
        .lines()
        .map(|l| match l.split_once(',') {
            Some((y, z)) if !l.starts_with('y') && !l.starts_with('#') => {
                format!("{},{}\n", -y.parse::<f64>().unwrap(), z)
            }
            _ => format!("{l}\n"),
        })
        .collect();
    let mirrored = read_text(&mirrored_text, None).unwrap();
    assert!(mirrored.report.mirrored);
    let (a, b) = (
        wheel_measures(&original.profile).unwrap(),
        wheel_measures(&mirrored.profile).unwrap(),
    );
    assert!((a.flange_height - b.flange_height).abs() < 1e-9);
    assert!((a.flange_thickness - b.flange_thickness).abs() < 1e-9);
    assert!((a.qr - b.qr).abs() < 1e-9);
    // And the profile type's own mirror is an involution.
    assert_eq!(
        original.profile.mirrored().mirrored().points(),
        original.profile.points()
    );
}

#[test]
fn internal_points_map_back_to_the_file_coordinates() {
    let read = read_profile(&data("worn/whl_left_iter288.whl"), ReadOptions::default()).unwrap();
    let first_file_point = (-0.2373, -21.5136); // line 27 of the file
    let p = read.profile.points()[0];
    let (y, z) = read.to_file_mm(p);
    assert!(
        (y - first_file_point.0).abs() < 1e-9 && (z - first_file_point.1).abs() < 1e-9,
        "{y} {z}"
    );
    let back = read.frame.from_file_mm(y, z);
    assert!((back - p).norm() < 1e-15);
}

#[test]
fn duplicates_are_dropped_and_reported() {
    let mut text = String::from("y_mm,z_mm\n");
    for i in 0..40 {
        let y = -20.0 + i as f64;
        let z = -(y * y) / 40.0;
        text.push_str(&format!("{y},{z}\n"));
        if i == 10 {
            text.push_str(&format!("{y},{z}\n"));
        }
    }
    let read = read_text(&text, Some(ProfileKind::Rail)).unwrap();
    assert_eq!(read.report.duplicates_dropped, 1);
    assert_eq!(read.profile.len(), 40);
}

fn syntax_line(e: ProfileFileError) -> (usize, String) {
    match e {
        ProfileFileError::Syntax { line, message, .. } => (line, message),
        other => panic!("expected a syntax error, got {other:?}"),
    }
}

#[test]
fn a_non_number_names_its_line_and_value() {
    let (line, msg) = syntax_line(read_text("# c\ny_mm,z_mm\n1,2\n2,x3\n", None).unwrap_err());
    assert_eq!(line, 4);
    assert!(msg.contains("\"x3\""), "{msg}");
}

#[test]
fn a_wrong_column_count_names_its_line() {
    let (line, msg) = syntax_line(read_text("1,2\n2,3,4\n", None).unwrap_err());
    assert_eq!(line, 2);
    assert!(msg.contains("found 3"), "{msg}");
}

#[test]
fn nan_is_not_a_number_here() {
    let (line, _) = syntax_line(read_text("1,2\nNaN,3\n", None).unwrap_err());
    assert_eq!(line, 2);
}

#[test]
fn an_empty_file_is_reported_as_such() {
    assert!(matches!(
        read_text("# only a comment\n\n", None),
        Err(ProfileFileError::Empty { .. })
    ));
}

#[test]
fn garbled_bytes_give_a_syntax_error_not_a_panic() {
    let (line, _) = syntax_line(read_text("1,2\n\u{1}\u{7f}@@,##\n", None).unwrap_err());
    assert_eq!(line, 2);
}

#[test]
fn a_profile_without_determinable_orientation_is_refused_with_its_line() {
    // A straight ramp has both extremes at its ends: neither a wheel nor a rail shape.
    let text: String = (0..30)
        .map(|i| format!("{},{}\n", i, i as f64 * 0.5))
        .collect();
    match read_text(
        &format!("# header comment\n{text}"),
        Some(ProfileKind::Rail),
    ) {
        Err(ProfileFileError::Orientation { line, .. }) => assert!((2..=31).contains(&line)),
        other => panic!("expected an orientation error, got {other:?}"),
    }
}

#[test]
fn a_simpack_file_without_point_end_is_refused() {
    let text = "header.begin\n type = 1\nheader.end\nspline.begin\n point.begin\n 1 2\n 2 3\n";
    let e = read_profile_str(
        Path::new("x.prw"),
        text,
        ProfileFormat::Simpack,
        Some(ProfileKind::Wheel),
        ReadOptions::default(),
    )
    .unwrap_err();
    let (line, msg) = syntax_line(e);
    assert_eq!(line, 7);
    assert!(msg.contains("point.end"), "{msg}");
}

#[test]
fn a_truncated_miniprof_file_is_refused() {
    let text = "ColumnDef=X,Y\nXYPoints=5\n\n1 2\n2 3\n3 4\n";
    let e = read_profile_str(
        Path::new("x.ban"),
        text,
        ProfileFormat::MiniProf,
        Some(ProfileKind::Rail),
        ReadOptions::default(),
    )
    .unwrap_err();
    let (line, msg) = syntax_line(e);
    assert_eq!(line, 2);
    assert!(msg.contains("XYPoints=5"), "{msg}");
}

#[test]
fn a_self_intersecting_profile_names_the_line() {
    let mut text = String::new();
    for i in 0..20 {
        let y = i as f64 - 10.0;
        text.push_str(&format!("{y},{}\n", -y * y / 20.0));
    }
    text.push_str("-5,0\n-6,-10\n");
    match read_text(&text, Some(ProfileKind::Rail)) {
        Err(ProfileFileError::Geometry { line, .. }) => assert!(line >= 20, "line {line}"),
        other => panic!("expected a geometry error, got {other:?}"),
    }
}

#[test]
fn an_unknown_extension_is_refused() {
    assert!(matches!(
        read_profile(Path::new("a.xyz"), ReadOptions::default()),
        Err(ProfileFileError::UnknownFormat { .. })
    ));
}

#[test]
fn railwear_csv_round_trips() {
    let read = read_profile(&data("MBench_UIC60_v3.prr"), ReadOptions::default()).unwrap();
    let text = to_csv_string(&read.profile, "round trip");
    let back = read_text(&text, None).unwrap();
    assert_eq!(back.profile.kind(), ProfileKind::Rail);
    assert!(back.report.is_clean(), "{}", back.report);
    for (a, b) in back.profile.points().iter().zip(read.profile.points()) {
        assert!((a - b).norm() < 1e-9); // 6 decimals of mm
    }
}

#[test]
fn rail_measures_of_a_uniformly_offset_head_match_the_closed_form() {
    // Remove 0.5 mm uniformly along the normal of the upright 60E1 head. Closed forms: the
    // crown drops 0.5 mm (vertical wear); the 45° gauge-corner normal sees 0.5 mm; at the
    // gauge depth, 14 mm below the original top, the R13 corner (centre 0.949 mm below that
    // level, REFERENCE.md §5.2) becomes R12.5: side wear √(13² − 0.949²) − √(12.5² − 0.949²)
    // = 0.5013 mm. Tolerance 2 µm (0.2 mm point spacing on R13: chord sag < 0.4 µm).
    use railwear::profile::measures::rail_wear;
    use railwear::profile::standard::{uic60, RailInclination, DEFAULT_SPACING_M};
    use railwear::profile::wear_ops::remove_along_normals;
    let head = uic60(RailInclination::Upright, DEFAULT_SPACING_M).unwrap();
    let worn = remove_along_normals(&head, &vec![0.5 * MM; head.len()]).unwrap();
    let w = rail_wear(&worn, &head).unwrap();
    let side =
        (13.0f64.powi(2) - 0.949f64.powi(2)).sqrt() - (12.5f64.powi(2) - 0.949f64.powi(2)).sqrt();
    assert!(
        (w.vertical_wear / MM - 0.5).abs() < 0.002,
        "vertical {}",
        w.vertical_wear / MM
    );
    assert!(
        (w.wear_45 / MM - 0.5).abs() < 0.002,
        "45° {}",
        w.wear_45 / MM
    );
    assert!(
        (w.side_wear / MM - side).abs() < 0.002,
        "side {} vs {side}",
        w.side_wear / MM
    );
}

#[test]
fn a_hollow_worn_wheel_is_read_the_right_way_up() {
    // Hollow wear raises the tread above the field-side end; the flange tip still stands
    // out 28 mm from the tread, so the orientation is clear (z up, no flip).
    use railwear::profile::standard::{s1002, DEFAULT_SPACING_M};
    let new = s1002(DEFAULT_SPACING_M).unwrap();
    let mut text = String::new();
    for p in new.points() {
        let hollow = 3.5 * (-((p.x / MM - 20.0) / 12.0).powi(2)).exp();
        text.push_str(&format!("{},{}\n", p.x / MM, p.y / MM + hollow));
    }
    let read = read_text(&text, Some(ProfileKind::Wheel)).unwrap();
    assert!(
        !read.report.vertical_flipped && !read.report.mirrored,
        "{}",
        read.report
    );
    // Sh grows by the hollow's depth at the datum, 3.5·exp(−(20/12)²) = 0.217 mm.
    let expected = 28.0 + 3.5 * (-(20.0f64 / 12.0).powi(2)).exp();
    assert!((wheel_measures(&read.profile).unwrap().flange_height / MM - expected).abs() < 0.005);
}

#[test]
fn an_orientation_error_names_the_raw_line_despite_dropped_duplicates() {
    // Three duplicates at the start shift the de-duplicated indices; the line reported must
    // still be that of the offending point in the file (a straight ramp: lowest point, at
    // the start, reported; duplicates of line 1 are lines 2–4).
    let mut text = String::from("0,0\n0,0\n0,0\n0,0\n");
    for i in 1..30 {
        text.push_str(&format!("{},{}\n", i, i as f64 * 0.5));
    }
    match read_text(&text, Some(ProfileKind::Rail)) {
        Err(ProfileFileError::Orientation { line, .. }) => {
            assert!(line == 1 || line >= 5, "line {line}")
        }
        other => panic!("expected an orientation error, got {other:?}"),
    }
}

/// The X and Y columns of a MiniProf `ColumnDef` file's points, as the `x z` lines of a
/// legacy ASCII export.
fn legacy_points(miniprof: &str) -> String {
    let text = std::fs::read_to_string(data(miniprof)).unwrap();
    text.lines()
        .filter(|l| {
            let first = l.split_whitespace().next().unwrap_or("");
            !l.contains('=') && first.parse::<f64>().is_ok()
        })
        .map(|l| {
            let f: Vec<&str> = l.split_whitespace().collect();
            format!("{} {}\n", f[0], f[1])
        })
        .collect()
}

fn read_legacy(
    name: &str,
    content: &str,
    kind: Option<ProfileKind>,
) -> Result<railwear::profile::io::ReadProfile, ProfileFileError> {
    let path = Path::new(name);
    let (format, ext_kind) = ProfileFormat::from_path(path).unwrap();
    read_profile_str(
        path,
        content,
        format,
        ext_kind,
        ReadOptions {
            kind,
            ..Default::default()
        },
    )
}

#[test]
fn legacy_miniprof_wheels_read_as_the_same_points_in_the_current_format() {
    // Independent reference: the same measured points in MiniProf's `ColumnDef` format, read
    // by the other reader, and the instrument's own measures in that file's header (Sd
    // 36.4023, Sh 28.3512, qR 5.4454 mm). Both legacy header variants; the legacy file's
    // `(Sd/Sh/qR)` line holds stale template values (32.5 / 28.0 / 10.8) that must not be
    // taken for the result, and a header line of two numbers ("1 2", an axle and a side)
    // must not be taken for a point.
    let reference = read_profile(&data("worn/whl_left_iter288.whl"), ReadOptions::default())
        .unwrap()
        .profile;
    let points = legacy_points("worn/whl_left_iter288.whl");
    let headers = [
        (
            "car_1634_l3.txt",
            "#MINIWHEELPROF\nStock: Tram\nCar 1634\n1 2\nWheel L3\n",
        ),
        (
            "car_1634_l3.whl",
            "MINIPROF 4.1 Greenwood\nCar number: 1634\n\"32.50 28.00 10.80 (Sd/Sh/qR)\"\n",
        ),
    ];
    for (name, header) in headers {
        let content = format!("{header}32.50 28.00 10.80 (Sd/Sh/qR)\n\n{points}");
        let read = read_legacy(name, &content, None).unwrap();
        assert_eq!(read.format, ProfileFormat::MiniProfLegacy, "{name}");
        assert_eq!(read.profile.kind(), ProfileKind::Wheel, "{name}");
        assert_eq!(read.profile.len(), reference.len(), "{name}");
        for (a, b) in read.profile.points().iter().zip(reference.points()) {
            assert!((a - b).norm() < 1e-12, "{name}");
        }
        let m = wheel_measures(&read.profile).unwrap();
        assert!((m.flange_thickness / MM - 36.4023).abs() < 0.1, "{name}");
        assert!((m.qr / MM - 5.4454).abs() < 0.1, "{name}");
        assert!(
            read.report
                .notes
                .iter()
                .any(|n| n.contains("(Sd/Sh/qR)") && n.contains("not used")),
            "{name}: {:?}",
            read.report.notes
        );
    }
}

#[test]
fn legacy_miniprof_rails_read_as_the_same_points_in_the_current_format() {
    // The rail of the same wear calculation, `#MINIRAILPROF`: rail axes (x to the gauge side,
    // z up) as MiniProf's own `.ban` files, so the two readers agree point for point.
    let reference = read_profile(&data("worn/rail_left_iter288.ban"), ReadOptions::default())
        .unwrap()
        .profile;
    let content = format!(
        "#MINIRAILPROF\nLine 4, km 12.300, high rail\n\n{}",
        legacy_points("worn/rail_left_iter288.ban")
    );
    let read = read_legacy("high_rail.dat", &content, None).unwrap();
    assert_eq!(read.profile.kind(), ProfileKind::Rail);
    assert_eq!(read.profile.len(), reference.len());
    for (a, b) in read.profile.points().iter().zip(reference.points()) {
        assert!((a - b).norm() < 1e-12);
    }
    // The file says rail: asked for a wheel, it is refused with the signature's line.
    let e = read_legacy("high_rail.dat", &content, Some(ProfileKind::Wheel)).unwrap_err();
    let (line, message) = syntax_line(e);
    assert_eq!(line, 1);
    assert!(message.contains("declares a rail"), "{message}");
}

#[test]
fn legacy_miniprof_errors_name_the_line() {
    let points = legacy_points("worn/whl_left_iter288.whl");
    // A garbled line among the points: named, not a silent cut of the points before it.
    let mut lines: Vec<&str> = points.lines().collect();
    lines.insert(100, "12.5 x7");
    let content = format!("#MINIWHEELPROF\nCar 1634\n\n{}\n", lines.join("\n"));
    let (line, message) = syntax_line(read_legacy("w.whl", &content, None).unwrap_err());
    assert_eq!(line, 4 + 100, "{message}");
    assert!(message.contains("12.5 x7"), "{message}");
    // A signature and a header but no points.
    let e = read_legacy("w.whl", "#MINIWHEELPROF\nCar 1634\n", None).unwrap_err();
    assert!(matches!(e, ProfileFileError::Empty { .. }), "{e}");
    // Absurd point counts are bounded, not stored.
    use railwear::profile::io::miniprof_legacy::MAX_PROFILE_POINTS;
    let many: String = (0..=MAX_PROFILE_POINTS)
        .map(|i| format!("{} 0\n", i as f64 * 1e-3))
        .collect();
    let (line, message) =
        syntax_line(read_legacy("w.whl", &format!("#MINIWHEELPROF\n{many}"), None).unwrap_err());
    assert_eq!(line, MAX_PROFILE_POINTS + 2, "{message}");
    assert!(message.contains("not a profile"), "{message}");
}
