//! Section geometry against closed forms: clothoid positions against Fresnel integrals
//! (computed here by their power series, independently of the library's Gauss–Legendre
//! quadrature), circular arcs, heading sums, continuity of curvature and cant at transition
//! ends, cant ramps; and every bad-input case with its error.

use railwear::track::{ElementKind, Section, SectionError, SectionFileError};

/// Fresnel integrals C(u) = ∫₀ᵘ cos(πt²/2) dt, S(u) = ∫₀ᵘ sin(πt²/2) dt by their Maclaurin
/// series (Abramowitz & Stegun 7.3.11/7.3.13): C = Σ (−1)ⁿ (π/2)²ⁿ u⁴ⁿ⁺¹ / ((2n)! (4n+1)),
/// S = Σ (−1)ⁿ (π/2)²ⁿ⁺¹ u⁴ⁿ⁺³ / ((2n+1)! (4n+3)). For |u| ≤ 2 the terms fall below 1e-17
/// well before n = 40, and the largest term is < 10, so cancellation costs < 1e-15.
fn fresnel(u: f64) -> (f64, f64) {
    let h = std::f64::consts::FRAC_PI_2;
    let (mut c, mut s) = (0.0, 0.0);
    // term_k = (π/2)^k u^(2k+1) / k!, alternating in pairs: k even → C, k odd → S.
    let mut term = u; // k = 0
    for k in 0..80 {
        let sign = if (k / 2) % 2 == 0 { 1.0 } else { -1.0 };
        let value = sign * term / (2 * k + 1) as f64;
        if k % 2 == 0 {
            c += value;
        } else {
            s += value;
        }
        term *= h * u * u / (k + 1) as f64;
    }
    (c, s)
}

/// End displacement of a clothoid from heading 0 with curvature κ₀ → κ₁ over L, by completing
/// the square in θ(t) = κ₀t + ct²/2 (c = (κ₁ − κ₀)/L > 0):
/// ∫ e^{iθ} dt = e^{−iκ₀²/(2c)} √(π/c) [F(v₁) − F(v₀)], F = C + iS, v = (t + κ₀/c)√(c/π).
fn clothoid_end(k0: f64, k1: f64, length: f64) -> (f64, f64) {
    let c = (k1 - k0) / length;
    assert!(c > 0.0);
    let scale = (c / std::f64::consts::PI).sqrt();
    let (c0, s0) = fresnel(k0 / c * scale);
    let (c1, s1) = fresnel((length + k0 / c) * scale);
    let (re, im) = ((c1 - c0) / scale, (s1 - s0) / scale);
    let phase = -k0 * k0 / (2.0 * c);
    (
        re * phase.cos() - im * phase.sin(),
        re * phase.sin() + im * phase.cos(),
    )
}

fn section(text: &str) -> Section {
    Section::from_toml_str(text).unwrap_or_else(|e| panic!("valid section rejected: {e}"))
}

fn invalid(text: &str) -> SectionError {
    match Section::from_toml_str(text) {
        Err(SectionFileError::Invalid { source, .. }) => source,
        other => panic!("expected a validation error, got {other:?}"),
    }
}

const CURVE: &str = r#"
name = "left curve R 300"
[[element]]
kind = "straight"
length_m = 50.0
[[element]]
kind = "transition"
length_m = 100.0
[[element]]
kind = "arc"
length_m = 200.0
radius_m = 300.0
cant_mm = 120.0
gauge_widening_mm = 10.0
[[element]]
kind = "transition"
length_m = 80.0
[[element]]
kind = "straight"
length_m = 70.0
"#;

#[test]
fn series_fresnel_matches_tabulated_values() {
    // A&S Table 7.7: C(1) = 0.7798934004, S(1) = 0.4382591474; C(0.5) = 0.4923442259,
    // S(0.5) = 0.0647324328. Guards the test's own reference, to 1e-10 (table digits).
    let (c, s) = fresnel(1.0);
    assert!((c - 0.779_893_400_4).abs() < 1e-10 && (s - 0.438_259_147_4).abs() < 1e-10);
    let (c, s) = fresnel(0.5);
    assert!((c - 0.492_344_225_9).abs() < 1e-10 && (s - 0.064_732_432_8).abs() < 1e-10);
}

#[test]
fn clothoid_from_straight_ends_at_the_fresnel_closed_form() {
    // Transition of L = 100 m into R = 300 m, starting at the origin with heading 0:
    // x = a C(L/a), y = a S(L/a), a = √(πRL). Tolerance 1e-9 m: the quadrature error is
    // < 1e-12 relative (module header), the series error < 1e-15 relative.
    let s = section(
        r#"
[[element]]
kind = "transition"
length_m = 100.0
[[element]]
kind = "arc"
length_m = 10.0
radius_m = 300.0
"#,
    );
    let p = s.point(100.0).unwrap();
    let a = (std::f64::consts::PI * 300.0 * 100.0).sqrt();
    let (c, sf) = fresnel(100.0 / a);
    assert!((p.x_m - a * c).abs() < 1e-9, "x {} vs {}", p.x_m, a * c);
    assert!((p.y_m - a * sf).abs() < 1e-9, "y {} vs {}", p.y_m, a * sf);
    // Heading at the end of a clothoid from straight: L/(2R).
    assert!((p.heading_rad - 100.0 / 600.0).abs() < 1e-14);
    // Mid-way too: at t = 50, position a·F(50/a).
    let p = s.point(50.0).unwrap();
    let (c, sf) = fresnel(50.0 / a);
    assert!((p.x_m - a * c).abs() < 1e-9 && (p.y_m - a * sf).abs() < 1e-9);
}

#[test]
fn compound_clothoid_between_two_arcs_matches_fresnel() {
    // A compound transition R 1000 → R 250 over 120 m as the first element (so it starts at
    // the origin with heading 0; its start radius is given explicitly), into an arc R 250.
    // Same 1e-9 m tolerance as above.
    let s = section(
        r#"
start_heading_deg = 0.0
[[element]]
kind = "transition"
length_m = 120.0
radius_start_m = 1000.0
radius_end_m = 250.0
[[element]]
kind = "arc"
length_m = 10.0
radius_m = 250.0
"#,
    );
    let p = s.point(120.0).unwrap();
    let (x, y) = clothoid_end(1e-3, 4e-3, 120.0);
    assert!(
        (p.x_m - x).abs() < 1e-9 && (p.y_m - y).abs() < 1e-9,
        "({}, {}) vs ({x}, {y})",
        p.x_m,
        p.y_m
    );
    // Heading: (κ₀ + κ₁)/2 · L.
    assert!((p.heading_rad - 2.5e-3 * 120.0).abs() < 1e-14);
}

#[test]
fn right_curve_is_the_mirror_image_of_the_left_one() {
    let left = section(CURVE);
    let right = section(&CURVE.replace("radius_m = 300.0", "radius_m = -300.0"));
    for s in [0.0, 75.0, 150.0, 260.0, 400.0, 500.0] {
        let (l, r) = (left.point(s).unwrap(), right.point(s).unwrap());
        assert!((l.x_m - r.x_m).abs() < 1e-12 && (l.y_m + r.y_m).abs() < 1e-12);
        assert_eq!(l.curvature_per_m, -r.curvature_per_m);
        assert_eq!(l.cant_m, -r.cant_m);
        assert_eq!(l.gauge_m, r.gauge_m);
    }
    // Left curve: heading grows, y > 0, cant > 0 (right rail raised).
    let end = left.point(left.length_m()).unwrap();
    assert!(end.y_m > 0.0 && end.heading_rad > 0.0);
    assert!(left.point(250.0).unwrap().cant_m > 0.0);
}

#[test]
fn circular_arc_position_is_a_circle() {
    // Arc as first element from the origin: x = R sin(L/R), y = R(1 − cos(L/R)).
    let s = section(
        r#"
[[element]]
kind = "arc"
length_m = 400.0
radius_m = 500.0
"#,
    );
    let p = s.point(400.0).unwrap();
    let phi: f64 = 400.0 / 500.0;
    assert!((p.x_m - 500.0 * phi.sin()).abs() < 1e-9);
    assert!((p.y_m - 500.0 * (1.0 - phi.cos())).abs() < 1e-9);
}

#[test]
fn heading_and_length_sum_over_the_elements() {
    let s = section(CURVE);
    assert!((s.length_m() - 500.0).abs() < 1e-12);
    // Δθ = L₁/(2R) + L_arc/R + L₂/(2R) for the two transitions and the arc.
    let expected = 100.0 / 600.0 + 200.0 / 300.0 + 80.0 / 600.0;
    let end = s.point(500.0).unwrap();
    assert!((end.heading_rad - expected).abs() < 1e-14);
    assert_eq!(end.curvature_per_m, 0.0);
    assert_eq!(s.elements()[1].kind, ElementKind::Transition);
}

#[test]
fn curvature_and_cant_are_continuous_at_the_clothoid_ends() {
    let s = section(CURVE);
    let eps = 1e-7;
    for joint in [50.0, 150.0, 350.0, 430.0] {
        let (a, b) = (s.point(joint - eps).unwrap(), s.point(joint + eps).unwrap());
        // Both sides differ only by the slope over 2ε (κ' ≤ 1/(300·80) 1/m²).
        assert!(
            (a.curvature_per_m - b.curvature_per_m).abs() < 1e-10,
            "κ at {joint}"
        );
        assert!((a.cant_m - b.cant_m).abs() < 1e-8, "cant at {joint}");
        assert!((a.heading_rad - b.heading_rad).abs() < 1e-9);
        assert!((a.x_m - b.x_m).abs() < 1e-6 && (a.y_m - b.y_m).abs() < 1e-6);
    }
    assert_eq!(s.point(150.0).unwrap().curvature_per_m, 1.0 / 300.0);
}

#[test]
fn cant_ramp_follows_the_curvature_in_a_transition() {
    // Straight → arc R 300, cant 120 mm: in the transition both are linear from 0, so
    // cant/curvature = 0.120·300 m² throughout, and du/ds = 0.120/100.
    let s = section(CURVE);
    for t in [10.0, 33.0, 50.0, 99.0] {
        let p = s.point(50.0 + t).unwrap();
        assert!((p.cant_m - 0.120 * t / 100.0).abs() < 1e-15);
        assert!((p.cant_m / p.curvature_per_m - 0.120 * 300.0).abs() < 1e-9);
        assert!((p.cant_rate - 0.120 / 100.0).abs() < 1e-15);
        assert!((p.curvature_rate_per_m2 - 1.0 / (300.0 * 100.0)).abs() < 1e-18);
    }
    // Run-off: 80 m from 120 mm to 0.
    let p = s.point(390.0).unwrap();
    assert!((p.cant_m - 0.120 * 40.0 / 80.0).abs() < 1e-15);
    assert!((p.cant_rate + 0.120 / 80.0).abs() < 1e-15);
    // Cant angle over the 1.5 m base.
    let arc = s.point(250.0).unwrap();
    assert!((arc.cant_angle_rad - (0.120_f64 / 1.5).asin()).abs() < 1e-15);
    // Widening ramps with them: 10 mm in the arc, 5 mm half-way along the first transition.
    assert!((arc.gauge_m - 1.445).abs() < 1e-12);
    assert!((s.point(100.0).unwrap().gauge_widening_m - 0.005).abs() < 1e-15);
    // Default rail inclination 1:40.
    assert!((arc.rail_inclination_rad - (1.0_f64 / 40.0).atan()).abs() < 1e-15);
}

#[test]
fn reverse_curve_transition_changes_the_cant_side() {
    // Left R 400 (cant 80) → transition → right R 400 (cant 80): cant goes +0.08 → −0.08,
    // through zero where the curvature is zero, half-way.
    let s = section(
        r#"
[[element]]
kind = "arc"
length_m = 50.0
radius_m = 400.0
cant_mm = 80.0
[[element]]
kind = "transition"
length_m = 100.0
[[element]]
kind = "arc"
length_m = 50.0
radius_m = -400.0
cant_mm = 80.0
"#,
    );
    let mid = s.point(100.0).unwrap();
    assert!(mid.curvature_per_m.abs() < 1e-15 && mid.cant_m.abs() < 1e-15);
    assert!((s.point(175.0).unwrap().cant_m + 0.08).abs() < 1e-15);
}

// ---------------------------------------------------------------- bad input

#[test]
fn negative_length_names_the_element() {
    let e = invalid("[[element]]\nkind = \"straight\"\nlength_m = -5.0\n");
    assert_eq!(
        e,
        SectionError::NonPositiveLength {
            index: 0,
            kind: "straight",
            value: -5.0
        }
    );
    assert!(e.to_string().contains("element 0") && e.to_string().contains("-5"));
}

#[test]
fn radius_below_the_tram_minimum_is_rejected() {
    let e = invalid("[[element]]\nkind = \"arc\"\nlength_m = 5.0\nradius_m = -12.0\n");
    assert!(matches!(
        e,
        SectionError::RadiusTooSmall { index: 0, key: "radius_m", value, min_m, .. }
            if value == -12.0 && min_m == 15.0
    ));
}

#[test]
fn cant_beyond_the_limit_is_rejected() {
    let e = invalid(
        "[[element]]\nkind = \"straight\"\nlength_m = 5.0\n[[element]]\nkind = \"arc\"\nlength_m = 5.0\nradius_m = 500.0\ncant_mm = 250.0\n",
    );
    assert!(matches!(
        e,
        SectionError::CantOutOfRange { index: 1, key: "cant_mm", value, max_mm, .. }
            if value == 250.0 && max_mm == 200.0
    ));
    let e =
        invalid("[[element]]\nkind = \"arc\"\nlength_m = 5.0\nradius_m = 500.0\ncant_mm = -10.0\n");
    assert!(matches!(e, SectionError::CantOutOfRange { .. }));
}

#[test]
fn transition_that_does_not_join_its_neighbour_is_rejected() {
    let text = CURVE.replacen(
        "kind = \"transition\"\nlength_m = 100.0",
        "kind = \"transition\"\nlength_m = 100.0\nradius_end_m = 400.0",
        1,
    );
    let e = invalid(&text);
    assert!(
        matches!(
            e,
            SectionError::TransitionMismatch {
                index: 1,
                key: "radius_end_m",
                neighbour_index: 2,
                ..
            }
        ),
        "{e:?}"
    );
    assert!(e.to_string().contains("radius_end_m"));
    // Its start must join the straight before it.
    let text = CURVE.replacen(
        "kind = \"transition\"\nlength_m = 100.0",
        "kind = \"transition\"\nlength_m = 100.0\nradius_start_m = 2000.0",
        1,
    );
    assert!(matches!(
        invalid(&text),
        SectionError::TransitionMismatch {
            index: 1,
            key: "radius_start_m",
            neighbour_index: 0,
            ..
        }
    ));
    // A mismatching cant end is rejected too.
    let text = CURVE.replacen(
        "kind = \"transition\"\nlength_m = 100.0",
        "kind = \"transition\"\nlength_m = 100.0\ncant_end_mm = 100.0",
        1,
    );
    assert!(matches!(
        invalid(&text),
        SectionError::TransitionCantMismatch {
            index: 1,
            key: "cant_end_mm",
            ..
        }
    ));
}

#[test]
fn cant_needs_a_ramp_and_a_curve() {
    // Straight directly into a canted arc: cant would jump.
    let e = invalid(
        "[[element]]\nkind = \"straight\"\nlength_m = 5.0\n[[element]]\nkind = \"arc\"\nlength_m = 5.0\nradius_m = 500.0\ncant_mm = 50.0\n",
    );
    assert!(
        matches!(
            e,
            SectionError::CantJump {
                index: 0,
                next: 1,
                ..
            }
        ),
        "{e:?}"
    );
    // Cant at the straight end of a transition (section start) has no outer rail.
    let e = invalid(
        "[[element]]\nkind = \"transition\"\nlength_m = 50.0\ncant_start_mm = 20.0\ncant_end_mm = 50.0\n[[element]]\nkind = \"arc\"\nlength_m = 5.0\nradius_m = 500.0\ncant_mm = 50.0\n",
    );
    assert!(
        matches!(
            e,
            SectionError::CantOnStraight {
                index: 0,
                key: "cant_start_mm",
                ..
            }
        ),
        "{e:?}"
    );
}

#[test]
fn adjacent_transitions_need_their_common_state() {
    let e = invalid(
        "[[element]]\nkind = \"transition\"\nlength_m = 50.0\n[[element]]\nkind = \"transition\"\nlength_m = 50.0\n[[element]]\nkind = \"arc\"\nlength_m = 5.0\nradius_m = 500.0\n",
    );
    assert!(matches!(
        e,
        SectionError::AdjacentTransitionsUnresolved {
            index: 0,
            next: 1,
            ..
        }
    ));
}

#[test]
fn widening_beyond_the_limit_and_empty_sections_are_rejected() {
    let e = invalid(
        "[[element]]\nkind = \"arc\"\nlength_m = 5.0\nradius_m = 150.0\ngauge_widening_mm = 50.0\n",
    );
    assert!(matches!(e, SectionError::WideningOutOfRange { value, .. } if value == 50.0));
    assert_eq!(invalid("name = \"nothing\"\n"), SectionError::Empty);
    let e =
        invalid("nominal_gauge_mm = 14350.0\n[[element]]\nkind = \"straight\"\nlength_m = 5.0\n");
    assert!(matches!(
        e,
        SectionError::SectionValueOutOfRange {
            key: "nominal_gauge_mm",
            ..
        }
    ));
}

#[test]
fn unknown_keys_and_kinds_are_syntax_errors_naming_them() {
    for (text, word) in [
        (
            "[[element]]\nkind = \"straight\"\nlength_m = 5.0\nradius_m = 100.0\n",
            "radius_m",
        ),
        ("[[element]]\nkind = \"spiral\"\nlength_m = 5.0\n", "spiral"),
        (
            "[[element]]\nkind = \"arc\"\nlength = 5.0\nradius_m = 100.0\n",
            "length",
        ),
        (
            "gauge = 1435\n[[element]]\nkind = \"straight\"\nlength_m = 5.0\n",
            "gauge",
        ),
    ] {
        match Section::from_toml_str(text) {
            Err(SectionFileError::Syntax { message, .. }) => {
                assert!(message.contains(word), "'{word}' not in: {message}")
            }
            other => panic!("expected a syntax error for {text:?}, got {other:?}"),
        }
    }
}

#[test]
fn queries_outside_the_section_are_errors() {
    let s = section(CURVE);
    assert!(s.point(-1.0).is_err() && s.point(500.1).is_err() && s.point(f64::NAN).is_err());
    assert!(s.point(500.0).is_ok() && s.point(0.0).is_ok());
    let samples = s.sample(1.0);
    assert_eq!(samples.first().unwrap().s_m, 0.0);
    assert_eq!(samples.last().unwrap().s_m, 500.0);
}
