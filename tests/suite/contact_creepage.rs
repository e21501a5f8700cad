//! Creepages from wheelset kinematics against the textbook rigid-body expressions.

use railwear::contact::*;
use railwear::profile::standard::{s1002, uic60, RailInclination, DEFAULT_SPACING_M};

fn setup(yaw: f64) -> (ContactGeometry, WheelsetContact) {
    let w = s1002(DEFAULT_SPACING_M).unwrap();
    let r = uic60(RailInclination::OneIn40, DEFAULT_SPACING_M).unwrap();
    let g = ContactGeometry::symmetric(
        &w,
        &r,
        GeometryParams::default(),
        yaw,
        GeometryOptions::default(),
    )
    .unwrap();
    let c = g.solve(0.0, 0.0).unwrap();
    (g, c)
}

/// Centred, unyawed wheelset rolling at Ω = V/r (r the contact's rolling radius): no
/// longitudinal or lateral creepage; spin −(Ω/V) sin γ on the left, +(Ω/V) sin γ on the right
/// (ω = Ω·Y and n = (0, ∓sin γ, cos γ)). The contact height comes from the rail spline and
/// the rolling radius from the wheel spline, which meet to ~0.1 nm at the refined point, so ξ
/// is zero to ~1e-10: tolerance 1e-9 (η and φ involve no such difference: 1e-12).
#[test]
fn pure_rolling_has_only_the_conicity_spin() {
    let (g, c) = setup(0.0);
    let v = 30.0;
    for side in Side::BOTH {
        let p = c.side(side).primary();
        let motion = WheelsetMotion {
            speed: v,
            spin_rate: v / p.rolling_radius,
            ..Default::default()
        };
        let cr = creepages(&g, &c, side, p, &motion).unwrap();
        assert!(
            cr.longitudinal.abs() < 1e-9 && cr.lateral.abs() < 1e-12,
            "{cr:?}"
        );
        let expected = -side.sign() * p.contact_angle.sin() / p.rolling_radius;
        assert!(
            (cr.spin - expected).abs() < 1e-12,
            "{side}: {} vs {expected}",
            cr.spin
        );
    }
}

/// Lateral velocity ẏ: η = (ẏ/V) cos γ on both wheels (y = n × x is to the left on both);
/// yaw rate ψ̇: ξ = ∓ l ψ̇/V (l the contact's lateral distance from the centre), spin gains
/// (ψ̇/V) cos γ. Exact for the centred, unyawed wheelset: 1e-12 (ξ: 1e-9, as above).
#[test]
fn lateral_velocity_and_yaw_rate() {
    let (g, c) = setup(0.0);
    let v = 20.0;
    for side in Side::BOTH {
        let p = c.side(side).primary();
        let rolling = v / p.rolling_radius;
        let motion = WheelsetMotion {
            speed: v,
            lateral_velocity: 0.3,
            spin_rate: rolling,
            ..Default::default()
        };
        let cr = creepages(&g, &c, side, p, &motion).unwrap();
        assert!((cr.lateral - 0.3 / v * p.contact_angle.cos()).abs() < 1e-12);
        let motion = WheelsetMotion {
            speed: v,
            yaw_rate: 0.05,
            spin_rate: rolling,
            ..Default::default()
        };
        let cr = creepages(&g, &c, side, p, &motion).unwrap();
        let l = side.sign() * (g.rail_offset(side) + p.rail_y);
        assert!((cr.longitudinal + l * 0.05 / v).abs() < 1e-9);
        let spin =
            0.05 / v * p.contact_angle.cos() - side.sign() * rolling / v * p.contact_angle.sin();
        assert!((cr.spin - spin).abs() < 1e-12);
    }
}

/// A yawed wheelset rolling straight: η ≈ −ψ cos γ (the wheel rolls in its own plane), equal on
/// both wheels; exact value −sin ψ·(Ω r_P/V)... to first order, so 1e-3 relative at ψ = 5 mrad.
#[test]
fn yaw_angle_gives_lateral_creepage() {
    let psi = 0.005;
    let (g, c) = setup(psi);
    let v = 25.0;
    for side in Side::BOTH {
        let p = c.side(side).primary();
        let motion = WheelsetMotion {
            speed: v,
            spin_rate: v / p.rolling_radius,
            ..Default::default()
        };
        let cr = creepages(&g, &c, side, p, &motion).unwrap();
        let expected = -psi * p.contact_angle.cos();
        assert!(
            (cr.lateral / expected - 1.0).abs() < 1e-3,
            "{side}: {} vs {expected}",
            cr.lateral
        );
    }
    let bad = WheelsetMotion {
        speed: 0.0,
        ..Default::default()
    };
    assert!(creepages(&g, &c, Side::Left, c.side(Side::Left).primary(), &bad).is_err());
}
