//! Wear loads: depth distributions on a profile's nodes, and the deposit of patch strip
//! depths onto them (seed 000 eq. 4–7).
//!
//! * A **wheel** wear load is depth per metre run (m/m), a **rail** wear load depth per
//!   axle passage (m), each at the profile's points, positive where material is removed.
//! * Node `i` owns the cell between the mid-points to its neighbours (its trapezoid weight
//!   `w_i`); a strip of width `w` centred at arc length `s` deposits its volume `D·w·f` over
//!   the cells it overlaps in proportion to the overlap, so `Σ depth_i w_i` equals the
//!   deposited volume exactly (what falls beyond the profile ends is counted as lost).
//! * Placing a patch: its lateral axis lies along the profile tangent at the contact point;
//!   patch coordinate η maps to arc length `s_c + sign·η`, `sign = +1` when η points towards
//!   increasing arc length (the left wheel/rail, where the contact frame's y points to the
//!   field side) and `−1` on the right side.

use crate::profile::Profile;

/// Cell boundaries and trapezoid weights of a profile's nodes, built once per profile.
#[derive(Debug, Clone, PartialEq)]
pub struct WearGrid {
    /// `n + 1` boundaries: s_0, mid-points, s_{n−1} (m).
    boundaries: Vec<f64>,
    /// `n` cell widths (m).
    weights: Vec<f64>,
}

impl WearGrid {
    pub fn new(profile: &Profile) -> Self {
        let s = profile.arc_length();
        let n = s.len();
        let mut boundaries = Vec::with_capacity(n + 1);
        boundaries.push(s[0]);
        boundaries.extend(s.windows(2).map(|w| 0.5 * (w[0] + w[1])));
        boundaries.push(s[n - 1]);
        let weights = boundaries.windows(2).map(|w| w[1] - w[0]).collect();
        Self {
            boundaries,
            weights,
        }
    }

    pub fn len(&self) -> usize {
        self.weights.len()
    }

    pub fn is_empty(&self) -> bool {
        self.weights.is_empty()
    }

    pub fn weights(&self) -> &[f64] {
        &self.weights
    }

    /// Adds `volume` (depth × arc length, m²-per-unit) spread uniformly over the arc-length
    /// interval `[lo, hi]` to `depth`; returns the part that fell outside the profile.
    pub fn deposit(&self, depth: &mut [f64], lo: f64, hi: f64, volume: f64) -> f64 {
        let width = hi - lo;
        if width <= 0.0 || volume == 0.0 {
            return 0.0;
        }
        let density = volume / width;
        let n = self.weights.len();
        let start = self
            .boundaries
            .partition_point(|&b| b <= lo)
            .saturating_sub(1);
        let mut placed = 0.0;
        let mut i = start;
        while i < n && self.boundaries[i] < hi {
            let overlap = hi.min(self.boundaries[i + 1]) - lo.max(self.boundaries[i]);
            if overlap > 0.0 {
                let v = density * overlap;
                depth[i] += v / self.weights[i];
                placed += v;
            }
            i += 1;
        }
        volume - placed
    }
}

/// What a wear load's depth is per.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum LoadBasis {
    /// Wheel: depth per metre run (m/m).
    PerMetreRun,
    /// Rail: depth per axle passage (m).
    PerAxlePassage,
}

/// A depth distribution on a profile's nodes.
#[derive(Debug, Clone, PartialEq)]
pub struct WearLoad {
    pub basis: LoadBasis,
    pub depth: Vec<f64>,
    /// Volume that fell beyond the profile ends (same basis × m).
    pub lost: f64,
}

impl WearLoad {
    pub fn zero(basis: LoadBasis, nodes: usize) -> Self {
        Self {
            basis,
            depth: vec![0.0; nodes],
            lost: 0.0,
        }
    }

    /// Largest depth (same basis).
    pub fn max_depth(&self) -> f64 {
        self.depth.iter().cloned().fold(0.0, f64::max)
    }

    /// Worn area per basis unit (m²/m run or m² per passage): Σ depth_i w_i.
    pub fn area(&self, grid: &WearGrid) -> f64 {
        self.depth
            .iter()
            .zip(grid.weights())
            .map(|(d, w)| d * w)
            .sum()
    }

    /// `self += factor · other` (same basis and grid).
    pub fn add_scaled(&mut self, other: &WearLoad, factor: f64) {
        debug_assert_eq!(self.basis, other.basis);
        for (a, b) in self.depth.iter_mut().zip(&other.depth) {
            *a += factor * b;
        }
        self.lost += factor * other.lost;
    }

    /// The depth after `amount` basis units (metres run or axle passages): linear scaling
    /// inside a step (seed 000 eq. 7 and 9).
    pub fn scaled_depth(&self, amount: f64) -> Vec<f64> {
        self.depth.iter().map(|d| d * amount).collect()
    }

    /// Weighted average of loads on one grid, weights normalised (seed 000: average over
    /// simulations with weights p_k; seed 003: class-weighted rail load Σ_j w_ij p_j).
    /// ½(self + end) node by node: the trapezoidal rule's load over a step from this start
    /// load to the end state's `end` (on corresponding nodes; a controlled step's estimate).
    pub fn trapezoid_with(&self, end: &WearLoad) -> WearLoad {
        let mut out = WearLoad::zero(self.basis, self.depth.len());
        out.add_scaled(self, 0.5);
        out.add_scaled(end, 0.5);
        out
    }

    pub fn weighted_average(loads: &[(&WearLoad, f64)]) -> Option<WearLoad> {
        let (first, _) = loads.first()?;
        let total: f64 = loads.iter().map(|(_, w)| w).sum();
        if total <= 0.0 {
            return None;
        }
        let mut out = WearLoad::zero(first.basis, first.depth.len());
        for (load, w) in loads {
            out.add_scaled(load, w / total);
        }
        Some(out)
    }
}

/// Deposits the strip depths of one patch onto a profile load: strip j goes to arc length
/// `s_contact + sign·η_j` with volume `D_j·w_j·factor` (factor 1/(2πr)·Δx/L on a wheel, Δx/L
/// on a rail when integrating a run; see [`super::accumulate`]).
pub fn deposit_strips(
    grid: &WearGrid,
    load: &mut WearLoad,
    strips: &[super::patch::StripWear],
    s_contact: f64,
    sign: f64,
    factor: f64,
) {
    for strip in strips {
        let centre = s_contact + sign * strip.eta;
        let half = 0.5 * strip.width;
        let lost = grid.deposit(
            &mut load.depth,
            centre - half,
            centre + half,
            strip.depth_per_passage * strip.width * factor,
        );
        load.lost += lost;
    }
}
