//! The 60E1 (UIC60) rail head (EN 13674-1) from its drawing geometry, REFERENCE.md §5.2
//! (source: the path definition `P60E1.swift` of the EN13674 package): R300 crown to
//! |y| = 20.456/2, tangent R80 to |y| = 52.053/2, tangent R13 until the flank slope 1:20,
//! straight flank, R3 fillet, underhead line at 1:2.75 through (0, −51). The head is
//! generated down the underhead line to |y| = 30 mm, which covers every point a wheel can
//! touch (and the Manchester benchmark file's range).
//!
//! Inclination: the rail is tilted towards the track centre (the gauge side, −y) by
//! atan(1/n), i.e. rotated counter-clockwise in the internal frame, and the origin is moved
//! to the highest point of the inclined head (the convention of the Manchester benchmark
//! file, CONTACT `MBench_UIC60_v3.prr`).

use serde::{Deserialize, Serialize};

use super::rail_head::HeadGeometry;
use crate::profile::{GeometryError, Profile};

/// Rail inclination in track (EN 13674 rails are laid at 1:40 or 1:20, some networks upright).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum RailInclination {
    #[serde(rename = "0")]
    Upright,
    #[serde(rename = "1/40")]
    OneIn40,
    #[serde(rename = "1/20")]
    OneIn20,
}

impl RailInclination {
    /// Tilt angle towards the track centre (rad).
    pub fn angle_rad(self) -> f64 {
        match self {
            RailInclination::Upright => 0.0,
            RailInclination::OneIn40 => (1.0f64 / 40.0).atan(),
            RailInclination::OneIn20 => (1.0f64 / 20.0).atan(),
        }
    }

    /// Parses `1/40`, `1/20` or `0` (also `none`).
    pub fn parse(text: &str) -> Option<Self> {
        match text.trim() {
            "1/40" | "1:40" => Some(RailInclination::OneIn40),
            "1/20" | "1:20" => Some(RailInclination::OneIn20),
            "0" | "none" | "upright" => Some(RailInclination::Upright),
            _ => None,
        }
    }
}

impl std::fmt::Display for RailInclination {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            RailInclination::Upright => "0",
            RailInclination::OneIn40 => "1/40",
            RailInclination::OneIn20 => "1/20",
        })
    }
}

/// The 60E1 head (mm), EN 13674-1 via REFERENCE.md §5.2 (`P60E1.swift`).
pub const UIC60_HEAD: HeadGeometry = HeadGeometry {
    r_crown: 300.0,
    y_crown_end: 20.456 / 2.0,
    r_shoulder: 80.0,
    y_shoulder_end: 52.053 / 2.0,
    r_corner: 13.0,
    // Flank: 1 mm outward per 20 mm down.
    flank_slope: (1.0, -20.0),
    r_fillet: 3.0,
    // Underhead line through (0, −51) rising 1 in 2.75 outwards.
    underhead_point: (0.0, -51.0),
    underhead_slope: (2.75, 1.0),
    // Where the generated head stops on the underhead line, |y| (mm).
    y_underhead_end: 30.0,
};

/// The whole upright 60E1 head from the gauge side to the field side (mm), crown at (0, 0).
pub fn upright_head_mm() -> Vec<(f64, f64)> {
    UIC60_HEAD.upright_head_mm()
}

/// The 60E1 rail head in the internal frame, inclined and re-origined at its highest point,
/// points every `spacing_m` of arc length.
pub fn uic60(inclination: RailInclination, spacing_m: f64) -> Result<Profile, GeometryError> {
    UIC60_HEAD.inclined(inclination, spacing_m)
}
