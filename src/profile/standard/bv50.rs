//! The 50E3 rail head (EN 13674-1), the Swedish BV50, from its drawing geometry, with its
//! inclination in track.
//!
//! BV50 is the rail of seed 001's Tvärbanan sites (§3.1.2, "rail type BV50", laid at 1:40).
//! The `rohrbecka/EN13674` package, whose legacy names follow EN 13674-1 table A.1 (its
//! README), gives "BV 50" as the legacy name of 50E3 (`P50E3.swift`; `RailProfileType.swift`:
//! `BV50` is `.p50E3`), and its path definition `Sources/EN13674/Profiles/P50E3.swift` gives
//! the head (facts carried over, no code): R300 crown centred at (0, −300) to
//! |y| = 18.233/2, tangent R80 to |y| = 49.982/2, tangent R13 until the flank slope 1:20
//! (widening downwards), straight flank, R2 fillet, underhead line through (0, −48) rising
//! 1 in 3 outwards. (60E1 has the same R300/R80/R13 arcs, REFERENCE.md §5.2, but wider
//! shoulders, an R3 fillet and its underhead line through (0, −51) at 1:2.75.)
//!
//! Derived from these numbers (computed by [`super::rail_head`], checked in the tests):
//! * head width 70.000 mm between the ends of the R13 arcs, 14.230 mm below the crown — the
//!   round value is the check that the tabulated arc ends were read right, as 60E1's
//!   72.000 mm is (REFERENCE.md §5.2); 70 mm is also the head width usually catalogued for
//!   50E3 (from memory, not found in a source: UNCONFIRMED);
//! * the flank meets the underhead line (without the fillet) 35.97 mm below the crown, at
//!   |y| = 36.09 mm; the underhead line crosses the rail axis 48 mm below the crown.
//!
//! The head is generated down the underhead line to |y| = 30 mm, as the 60E1 head is: every
//! point a wheel can touch lies above it.
//!
//! Inclination and origin as for 60E1 ([`super::uic60`]): tilted towards the track centre by
//! atan(1/n), origin at the highest point of the inclined head. Units: mm in the drawing
//! numbers, m in the returned [`Profile`].

use super::rail_head::HeadGeometry;
use super::RailInclination;
use crate::profile::{GeometryError, Profile};

/// The 50E3 head (mm), `P50E3.swift` of `rohrbecka/EN13674` (EN 13674-1 drawing geometry).
pub const BV50_HEAD: HeadGeometry = HeadGeometry {
    // R300 crown, centre (0, −300), to |y| = 18.233/2 = 9.1165 mm.
    r_crown: 300.0,
    y_crown_end: 18.233 / 2.0,
    // R80 shoulder to |y| = 49.982/2 = 24.991 mm.
    r_shoulder: 80.0,
    y_shoulder_end: 49.982 / 2.0,
    // R13 gauge corner until the flank slope.
    r_corner: 13.0,
    // Flank: 1 mm outward per 20 mm down.
    flank_slope: (1.0, -20.0),
    // R2 fillet between the flank and the underhead line.
    r_fillet: 2.0,
    // Underhead line through (0, −48) rising 1 in 3 outwards.
    underhead_point: (0.0, -48.0),
    underhead_slope: (3.0, 1.0),
    // Generated down to |y| = 30 mm on the underhead line (as for 60E1; assumed, below any
    // wheel contact: the fillet ends at |y| = 34.6 mm, 36.5 mm below the crown).
    y_underhead_end: 30.0,
};

/// The 50E3 (BV50) rail head in the internal frame, inclined and re-origined at its highest
/// point, points every `spacing_m` of arc length.
pub fn bv50(inclination: RailInclination, spacing_m: f64) -> Result<Profile, GeometryError> {
    BV50_HEAD.inclined(inclination, spacing_m)
}

/// Head width at the ends of the R13 gauge-corner arcs (mm), the drawing's head width.
pub fn head_width_mm() -> f64 {
    2.0 * BV50_HEAD.corner_flank_joint_mm().0
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn head_width_is_the_round_drawing_value() {
        // The arc ends are tabulated to 0.001 mm (halved: 0.0005): the construction lands
        // within 1e-3 mm of a round 70 mm (observed 0.00025 mm), as 60E1's lands on 72.
        let w = head_width_mm();
        assert!((w - 70.0).abs() < 1e-3, "head width {w} mm");
    }

    #[test]
    fn the_flank_meets_the_underhead_line_below_the_gauge_corner() {
        let (y_joint, z_joint) = BV50_HEAD.corner_flank_joint_mm();
        let (y_corner, z_corner) = BV50_HEAD.flank_underhead_corner_mm();
        assert!(z_corner < z_joint - 20.0, "flank {z_joint} → {z_corner} mm");
        // 1:20 flank: 1 mm out per 20 mm down, to 1e-9 mm (rounding of the construction).
        let slope = (y_corner - y_joint) / (z_joint - z_corner);
        assert!((slope - 1.0 / 20.0).abs() < 1e-9, "flank slope {slope}");
    }
}
