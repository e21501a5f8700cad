//! A section cut into pieces of constant curvature and cant: the form in which traffic
//! statistics (virtual tracks, curve classes of wheel km) see the geometry.
//!
//! Straights and arcs are one piece each, exactly. A clothoid transition has curvature and
//! cant linear in distance; it is cut into equal pieces no longer than
//! [`TRANSITION_PIECE_M`], each carrying its midpoint values (the midpoint rule is exact for
//! the length-weighted mean of curvature and cant over the transition, which are linear).

use super::graph::Direction;
use crate::track::{ElementKind, Section};

/// Longest piece a transition is cut into, m. A 1 m piece of the sharpest clothoid bundled
/// (tram, R 25 m reached over 10 m) changes curvature by 4 1/km: finer than any curvature
/// class width used by the virtual track (seed 002 Table 1: 0.4 1/km steps at the tightest
/// bins only for R ≥ 250 m, where a 1 m piece of a 50 m transition changes κ by < 0.1 1/km).
pub const TRANSITION_PIECE_M: f64 = 1.0;

/// Most pieces a whole network may have: 10⁶ pieces are 1000 km of transition curves (or a
/// million straights and arcs), far beyond any network modelled element by element, and
/// 32 MB of pieces. A plausibility bound: it keeps a typo in a transition's length from
/// becoming an allocation of terabytes.
pub const MAX_NETWORK_PIECES: usize = 1_000_000;

/// How many pieces [`section_pieces`] cuts `section` into, as a float (no overflow however
/// long the transitions).
pub fn piece_count(section: &Section) -> f64 {
    section
        .elements()
        .iter()
        .map(|e| match e.kind {
            ElementKind::Straight | ElementKind::Arc => 1.0,
            ElementKind::Transition => (e.length_m / TRANSITION_PIECE_M).ceil().max(1.0),
        })
        .sum()
}

/// A length of track with constant signed curvature and cant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Piece {
    /// Distance of the piece's start from the section start (forward direction), m.
    pub s_start_m: f64,
    pub length_m: f64,
    /// Signed curvature, 1/m (> 0 left curve, looking forward).
    pub curvature_per_m: f64,
    /// Signed cant, m (> 0 right rail higher), as the track module.
    pub cant_m: f64,
}

impl Piece {
    /// Radius magnitude, m (infinite on straight track).
    pub fn radius_m(&self) -> f64 {
        if self.curvature_per_m == 0.0 {
            f64::INFINITY
        } else {
            1.0 / self.curvature_per_m.abs()
        }
    }

    /// Curvature relative to the direction of travel, 1/m: > 0 a curve to the left of a
    /// vehicle running in `direction` (reverse running flips the hand).
    pub fn curvature_along(&self, direction: Direction) -> f64 {
        match direction {
            Direction::Forward => self.curvature_per_m,
            Direction::Reverse => -self.curvature_per_m,
        }
    }

    /// Raise of the outer rail, m (≥ 0 when the cant is on the curve's outer side).
    pub fn cant_outer_m(&self) -> f64 {
        if self.curvature_per_m == 0.0 {
            self.cant_m.abs()
        } else {
            self.cant_m * self.curvature_per_m.signum()
        }
    }
}

/// The pieces of a section, in order along it.
pub fn section_pieces(section: &Section) -> Vec<Piece> {
    let mut pieces = Vec::with_capacity(section.elements().len());
    for e in section.elements() {
        match e.kind {
            ElementKind::Straight | ElementKind::Arc => pieces.push(Piece {
                s_start_m: e.s_start_m,
                length_m: e.length_m,
                curvature_per_m: e.curvature_per_m[0],
                cant_m: e.cant_m[0],
            }),
            ElementKind::Transition => {
                let n = (e.length_m / TRANSITION_PIECE_M).ceil().max(1.0) as usize;
                let h = e.length_m / n as f64;
                for k in 0..n {
                    let f = (k as f64 + 0.5) / n as f64;
                    pieces.push(Piece {
                        s_start_m: e.s_start_m + k as f64 * h,
                        length_m: h,
                        curvature_per_m: lerp(e.curvature_per_m, f),
                        cant_m: lerp(e.cant_m, f),
                    });
                }
            }
        }
    }
    pieces
}

fn lerp(ends: [f64; 2], f: f64) -> f64 {
    ends[0] + (ends[1] - ends[0]) * f
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn transition_pieces_keep_length_and_mean_curvature() {
        let section = Section::from_toml_str(
            "[[element]]\nkind = \"straight\"\nlength_m = 10.0\n[[element]]\nkind = \
                \"transition\"\nlength_m = 40.5\n[[element]]\nkind = \"arc\"\nlength_m = \
                    20.0\nradius_m = -100.0\ncant_mm = 60.0\n",
        )
        .unwrap();
        let pieces = section_pieces(&section);
        let total: f64 = pieces.iter().map(|p| p.length_m).sum();
        assert!((total - 70.5).abs() < 1e-9);
        // Mean curvature over the transition = half the arc's (linear ramp from 0).
        let transition: Vec<&Piece> = pieces[1..pieces.len() - 1].iter().collect();
        assert_eq!(transition.len(), 41);
        let len: f64 = transition.iter().map(|p| p.length_m).sum();
        let mean_k = transition
            .iter()
            .map(|p| p.length_m * p.curvature_per_m)
            .sum::<f64>()
            / len;
        assert!((mean_k - (-0.005)).abs() < 1e-12, "{mean_k}");
        assert!((pieces.last().unwrap().cant_outer_m() - 0.06).abs() < 1e-12);
    }
}
