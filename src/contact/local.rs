//! The local solution of a patch on a grid: what the wear laws need per element — normal
//! pressure, tangential traction, adhesion/slip state, slip velocity (including the elastic
//! term, seed 001 eq. 2-6) and frictional power density. FASTSIM and FaStrip both fill it.
//!
//! # Grid
//!
//! The ellipse |x| ≤ a·sqrt(1 − y²/b²) is cut into `ny` lateral strips of equal width
//! dy = 2b/ny, centred at y_j = −b + (j + ½)·dy. Strip j spans |x| ≤ a_j = a·sqrt(1 − y_j²/b²)
//! and holds `nx` cells of length dx_j = 2a_j/nx, centred at x_{ij} = a_j − (i + ½)·dx_j:
//! i = 0 is at the **leading edge** (x = +a_j), i = nx − 1 at the trailing edge. Elements are
//! stored strip by strip (`index = j·nx + i`). Values are cell-centre values; forces are
//! midpoint sums over the cells.
//!
//! Units: m, Pa, m/s, W/m². Signs: see [`crate::contact::tangential`]; the traction is that
//! on the wheel; the slip is the wheel's slip relative to the rail, so in the slip zone
//! traction and slip point (nearly) opposite ways and −τ·v_slip ≥ 0 is the dissipated power.

use nalgebra::Vector2;
use serde::{Deserialize, Serialize};

/// Adhesion or slip in an element.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum SlipState {
    #[default]
    Adhesion,
    Slip,
}

/// One lateral strip of the grid.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Strip {
    /// Lateral centre y_j (m).
    pub y: f64,
    /// Strip width dy (m).
    pub dy: f64,
    /// Half-length a_j (m): the strip runs from x = +a_j (leading) to −a_j.
    pub half_length: f64,
    /// Cell length dx_j = 2a_j/nx (m).
    pub dx: f64,
}

impl Strip {
    /// Centre x of cell i (m).
    pub fn x(&self, i: usize) -> f64 {
        self.half_length - (i as f64 + 0.5) * self.dx
    }

    /// Cell area dx·dy (m²).
    pub fn cell_area(&self) -> f64 {
        self.dx * self.dy
    }
}

/// The local state of one grid cell.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct PatchElement {
    /// Longitudinal cell centre x (m).
    pub x: f64,
    /// Normal pressure (Pa).
    pub pressure: f64,
    /// Tangential traction on the wheel (τ_x, τ_y) (Pa).
    pub traction: Vector2<f64>,
    pub state: SlipState,
    /// Slip velocity of the wheel relative to the rail (m/s): V·(w − ∂u/∂x), rigid slip plus
    /// the elastic term; zero in adhesion.
    pub slip_velocity: Vector2<f64>,
    /// Frictional power density −τ·v_slip (W/m²), ≥ 0.
    pub friction_power_density: f64,
}

/// A grid solution; reuse one value across calls to avoid allocation.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct LocalSolution {
    pub nx: usize,
    pub ny: usize,
    pub strips: Vec<Strip>,
    pub elements: Vec<PatchElement>,
}

impl LocalSolution {
    pub fn new() -> Self {
        Self::default()
    }

    /// Empties the grid (keeps the buffers' capacity).
    pub fn clear(&mut self) {
        self.nx = 0;
        self.ny = 0;
        self.strips.clear();
        self.elements.clear();
    }

    /// Element (i along x from the leading edge, j along y).
    pub fn element(&self, i: usize, j: usize) -> &PatchElement {
        &self.elements[j * self.nx + i]
    }

    /// Lays out the strips for semi-axes a, b (m) and sizes the element buffer (element values
    /// are left for the solver to overwrite: every field of every element is written by it).
    pub(crate) fn layout_strips(&mut self, a: f64, b: f64, nx: usize, ny: usize) {
        self.nx = nx;
        self.ny = ny;
        let dy = 2.0 * b / ny as f64;
        self.strips.clear();
        self.strips.extend((0..ny).map(|j| {
            let y = -b + (j as f64 + 0.5) * dy;
            let half_length = a * (1.0 - (y / b).powi(2)).max(0.0).sqrt();
            Strip {
                y,
                dy,
                half_length,
                dx: 2.0 * half_length / nx as f64,
            }
        }));
        if self.elements.len() != nx * ny {
            self.elements.resize(nx * ny, PatchElement::default());
        }
    }

    /// Sum of pressure × area (N).
    pub fn normal_force(&self) -> f64 {
        self.sum(|e| e.pressure)
    }

    /// Σ over elements of f(e)·area.
    pub fn sum(&self, f: impl Fn(&PatchElement) -> f64) -> f64 {
        let mut total = 0.0;
        for (j, strip) in self.strips.iter().enumerate() {
            let area = strip.cell_area();
            let row = &self.elements[j * self.nx..(j + 1) * self.nx];
            total += area * row.iter().map(&f).sum::<f64>();
        }
        total
    }
}
