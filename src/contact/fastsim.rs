//! FASTSIM: Kalker's simplified theory of rolling contact (Kalker 1982, "A fast algorithm for
//! the simplified theory of rolling contact", VSD 11:1–13) on an nx × ny grid of the Hertzian
//! ellipse, with the per-element output the wear laws need.
//!
//! Algorithm (REFERENCE §3.1–3.2, Part 2 §1.5):
//!
//! * Flexibilities L1 = 8a/(3 C11 G), L2 = 8a/(3 C22 G), L3 = π a sqrt(a/b)/(4 C23 G), with
//!   Kalker's coefficients at (a/b, ν) ([`crate::contact::kalker`]).
//! * Each strip is marched from its leading edge (x = +a_j, zero traction) to the trailing
//!   edge. The adhesion predictor over a step h is
//!   p_H,x = p_x − (ξ/L1 − φ y/L3)·h and p_H,y = p_y − (η/L2 + φ x̄/L3)·h, with x̄ the middle of
//!   the step (cell centres are used, so the first step is h = dx/2; this makes the
//!   full-adhesion tractions exact at the cell centres and the midpoint force sum exact for
//!   ξ, η — no FASTSIM "quadrature factor").
//! * Traction bound μ·p(x, y): **parabolic** p = (2N/πab)(1 − x²/a² − y²/b²) (Kalker's
//!   original) or **elliptic** p = (3N/2πab)·sqrt(1 − x²/a² − y²/b²) (Hertz; CONTACT advises it).
//!   The cell pressures are scaled so that their grid sum is exactly N, so that full sliding
//!   saturates at exactly μN on any grid.
//! * |p_H| ≤ μp: adhesion, p = p_H; else slip, p = μp·p_H/|p_H|.
//! * Slip (per unit rolled distance) in the slip zone: s = (L1 (p_x − p_H,x), L2 (p_y − p_H,y))/h,
//!   which is the discrete form of w − ∂u/∂x with u = L·p: the rigid slip **and** the elastic
//!   term of seed 001 eq. 2-6. Slip velocity V·s; friction power density −p·s·V ≥ 0.
//!
//! Sign conventions and the grid: see [`crate::contact::tangential`] and
//! [`crate::contact::local`]. The hot loop does not allocate: the grid buffers in
//! [`LocalSolution`] are reused.

use serde::{Deserialize, Serialize};

use super::error::ContactError;
use super::kalker::{kalker_coefficients_unchecked, KalkerCoefficients};
use super::local::{LocalSolution, PatchElement, SlipState, Strip};
use super::patch_problem::{PatchProblem, TangentialForces};

/// Largest grid accepted (cells): 1000 × 1000; beyond this a patch solve is a mistake.
pub const MAX_GRID_CELLS: usize = 1_000_000;

/// Which normal pressure bounds the tractions (and is reported per element).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum TractionBound {
    /// Kalker's 1982 parabolic bound (2N/πab)(1 − x²/a² − y²/b²).
    #[default]
    Parabolic,
    /// The Hertzian (ellipsoidal) pressure.
    Elliptic,
}

/// Grid and bound of a FASTSIM solve.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FastsimOptions {
    /// Cells per strip along the rolling direction.
    pub nx: usize,
    /// Number of lateral strips.
    pub ny: usize,
    #[serde(default)]
    pub bound: TractionBound,
}

impl Default for FastsimOptions {
    fn default() -> Self {
        Self {
            nx: 20,
            ny: 20,
            bound: TractionBound::Parabolic,
        }
    }
}

/// Checks a grid size: at least one cell each way, at most [`MAX_GRID_CELLS`].
pub(crate) fn check_grid(what: &'static str, nx: usize, ny: usize) -> Result<(), ContactError> {
    if nx == 0 || ny == 0 {
        return Err(ContactError::EmptyGrid { nx, ny });
    }
    if nx.saturating_mul(ny) > MAX_GRID_CELLS {
        return Err(ContactError::GridTooLarge {
            what,
            nx,
            ny,
            max: MAX_GRID_CELLS,
        });
    }
    Ok(())
}

/// Kalker's simplified-theory flexibilities (m/Pa).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Flexibilities {
    pub l1: f64,
    pub l2: f64,
    pub l3: f64,
}

impl Flexibilities {
    /// L1 = 8a/(3C11G), L2 = 8a/(3C22G), L3 = πa·sqrt(a/b)/(4C23G) (REFERENCE §3.1).
    pub fn new(a: f64, b: f64, shear_modulus: f64, c: KalkerCoefficients) -> Self {
        Self {
            l1: 8.0 * a / (3.0 * c.c11 * shear_modulus),
            l2: 8.0 * a / (3.0 * c.c22 * shear_modulus),
            l3: std::f64::consts::PI * a * (a / b).sqrt() / (4.0 * c.c23 * shear_modulus),
        }
    }
}

/// Solves `problem` with FASTSIM; the local solution is written into `local`.
///
/// One pass over the elements: pressure, march and force sums together (the parabolic
/// normalisation is a closed form per strip: Σᵢ xᵢ² = dx²·nx(nx² − 1)/12 over the cell centres).
pub fn fastsim(
    problem: &PatchProblem,
    options: &FastsimOptions,
    local: &mut LocalSolution,
) -> Result<TangentialForces, ContactError> {
    problem.validate()?;
    check_grid("FASTSIM", options.nx, options.ny)?;
    let (a, b) = (problem.a, problem.b);
    local.layout_strips(a, b, options.nx, options.ny);
    let coeff = kalker_coefficients_unchecked(a / b, problem.material.poisson);
    let flex = Flexibilities::new(a, b, problem.material.shear_modulus_pa, coeff);
    let pressure = BoundPressure {
        scale: pressure_scale(local, a, b, problem.normal_force, options.bound),
        inv_a2: 1.0 / (a * a),
        inv_b2: 1.0 / (b * b),
        bound: options.bound,
    };
    let mut sums = ForceSums::default();
    let nx = local.nx;
    let mut pairs = local.elements.chunks_exact_mut(2 * nx);
    for (k, pair) in pairs.by_ref().enumerate() {
        let (row_a, row_b) = pair.split_at_mut(nx);
        let (strip_a, strip_b) = (local.strips[2 * k], local.strips[2 * k + 1]);
        let (sum_a, sum_b) = march_strip_pair(
            problem,
            flex,
            (&strip_a, &strip_b),
            pressure,
            (row_a, row_b),
        );
        sums.add(&strip_a, sum_a);
        sums.add(&strip_b, sum_b);
    }
    let last = pairs.into_remainder();
    if !last.is_empty() {
        let strip = local.strips[local.ny - 1];
        sums.add(&strip, march_strip(problem, flex, &strip, pressure, last));
    }
    Ok(sums.finish(problem))
}

/// The bound's pressure at a cell centre: scale·shape(1 − x²/a² − y²/b²), shape = q
/// (parabolic) or sqrt q (elliptic).
#[derive(Debug, Clone, Copy)]
pub(crate) struct BoundPressure {
    pub scale: f64,
    pub inv_a2: f64,
    pub inv_b2: f64,
    pub bound: TractionBound,
}

/// Sums of one strip's elements (per unit cell area).
#[derive(Debug, Clone, Copy, Default)]
pub(crate) struct StripSums {
    fx: f64,
    fy: f64,
    /// Σ x·τ_y.
    x_fy: f64,
    power: f64,
    slipping: usize,
}

/// Factor turning the bound's shape (q or sqrt q, q = 1 − x²/a² − y²/b²) into a pressure
/// whose grid sum is N.
pub(crate) fn pressure_scale(
    local: &LocalSolution,
    a: f64,
    b: f64,
    normal_force: f64,
    bound: TractionBound,
) -> f64 {
    let nx = local.nx as f64;
    let mut total = 0.0;
    for strip in &local.strips {
        let lateral = 1.0 - (strip.y / b).powi(2);
        let shape_sum = match bound {
            TractionBound::Parabolic => {
                nx * lateral - strip.dx * strip.dx / (a * a) * nx * (nx * nx - 1.0) / 12.0
            }
            TractionBound::Elliptic => (0..local.nx)
                .map(|i| (lateral - (strip.x(i) / a).powi(2)).max(0.0).sqrt())
                .sum(),
        };
        total += shape_sum * strip.cell_area();
    }
    if total > 0.0 {
        normal_force / total
    } else {
        0.0
    }
}

/// Running sums of the global results over the strips.
#[derive(Debug, Default)]
pub(crate) struct ForceSums {
    fx: f64,
    fy: f64,
    mz: f64,
    power: f64,
    area: f64,
    slip_area: f64,
}

impl ForceSums {
    pub(crate) fn add_strip(&mut self, strip: &Strip, row: &[PatchElement]) {
        let mut sums = StripSums::default();
        for e in row {
            sums.fx += e.traction.x;
            sums.fy += e.traction.y;
            sums.x_fy += e.x * e.traction.y;
            sums.power += e.friction_power_density;
            sums.slipping += usize::from(e.state == SlipState::Slip);
        }
        self.add_cells(strip, sums, row.len());
    }

    pub(crate) fn add(&mut self, strip: &Strip, sums: StripSums) {
        self.add_cells(strip, sums, strip_cells(strip));
    }

    fn add_cells(&mut self, strip: &Strip, sums: StripSums, cells: usize) {
        let da = strip.cell_area();
        self.fx += sums.fx * da;
        self.fy += sums.fy * da;
        self.mz += (sums.x_fy - strip.y * sums.fx) * da;
        self.power += sums.power * da;
        self.area += da * cells as f64;
        self.slip_area += da * sums.slipping as f64;
    }

    pub(crate) fn finish(&self, problem: &PatchProblem) -> TangentialForces {
        TangentialForces {
            fx: self.fx,
            fy: self.fy,
            mz: self.mz,
            slip_area_fraction: if self.area > 0.0 {
                self.slip_area / self.area
            } else {
                0.0
            },
            friction_power_per_speed: self.power / problem.rolling_speed,
        }
    }
}

/// Number of cells of a strip (its length over its cell length).
fn strip_cells(strip: &Strip) -> usize {
    if strip.dx > 0.0 {
        (2.0 * strip.half_length / strip.dx).round() as usize
    } else {
        0
    }
}

/// Per-strip constants of the march.
#[derive(Debug, Clone, Copy)]
struct StripMarch {
    rate_x: f64,
    rate_y_const: f64,
    spin_rate: f64,
    lateral: f64,
    dx: f64,
    inv_dx: f64,
}

/// The running state of a march: traction so far, position, step and sums.
#[derive(Debug, Clone, Copy, Default)]
struct MarchState {
    px: f64,
    py: f64,
    x: f64,
    step: f64,
    inv_step: f64,
    sums: StripSums,
}

/// Material and flexibility constants shared by every strip.
#[derive(Debug, Clone, Copy)]
struct MarchConstants {
    flex: Flexibilities,
    mu: f64,
    speed: f64,
    pressure: BoundPressure,
}

impl StripMarch {
    fn new(
        problem: &PatchProblem,
        flex: Flexibilities,
        strip: &Strip,
        pressure: &BoundPressure,
    ) -> (Self, MarchState) {
        let cr = problem.creepage;
        let y = strip.y;
        let dx = strip.dx;
        let inv_dx = if dx > 0.0 { 1.0 / dx } else { 0.0 };
        (
            Self {
                // Rate of change of the adhesion traction per unit length towards the trailing
                // edge.
                rate_x: cr.longitudinal / flex.l1 - cr.spin * y / flex.l3,
                rate_y_const: cr.lateral / flex.l2,
                spin_rate: cr.spin / flex.l3,
                lateral: 1.0 - y * y * pressure.inv_b2,
                dx,
                inv_dx,
            },
            // First step: leading edge to the first centre (dx/2), then centre to centre (dx).
            MarchState {
                x: strip.half_length - 0.5 * dx,
                step: 0.5 * dx,
                inv_step: 2.0 * inv_dx,
                ..MarchState::default()
            },
        )
    }
}

/// One cell of the march: writes every field of `e` and advances the state.
#[inline(always)]
fn advance(c: &MarchConstants, m: &StripMarch, s: &mut MarchState, e: &mut PatchElement) {
    let Flexibilities { l1, l2, .. } = c.flex;
    let x = s.x;
    let step = s.step;
    let x_mid = x + 0.5 * step;
    let hx = s.px - m.rate_x * step;
    let hy = s.py - (m.rate_y_const + m.spin_rate * x_mid) * step;
    let q = (m.lateral - x * x * c.pressure.inv_a2).max(0.0);
    let p = c.pressure.scale
        * match c.pressure.bound {
            TractionBound::Parabolic => q,
            TractionBound::Elliptic => q.sqrt(),
        };
    let limit = c.mu * p;
    let squared = hx * hx + hy * hy;
    e.x = x;
    e.pressure = p;
    if squared <= limit * limit {
        e.state = SlipState::Adhesion;
        e.traction.x = hx;
        e.traction.y = hy;
        e.slip_velocity.x = 0.0;
        e.slip_velocity.y = 0.0;
        e.friction_power_density = 0.0;
        (s.px, s.py) = (hx, hy);
    } else {
        let scale = limit / squared.sqrt();
        let (tx, ty) = (hx * scale, hy * scale);
        let (sx, sy) = (l1 * (tx - hx) * s.inv_step, l2 * (ty - hy) * s.inv_step);
        let power = (-(tx * sx + ty * sy)).max(0.0) * c.speed;
        e.state = SlipState::Slip;
        e.traction.x = tx;
        e.traction.y = ty;
        e.slip_velocity.x = c.speed * sx;
        e.slip_velocity.y = c.speed * sy;
        e.friction_power_density = power;
        s.sums.power += power;
        s.sums.slipping += 1;
        (s.px, s.py) = (tx, ty);
    }
    s.sums.fx += s.px;
    s.sums.fy += s.py;
    s.sums.x_fy += x * s.py;
    s.x = x - m.dx;
    s.step = m.dx;
    s.inv_step = m.inv_dx;
}

/// FASTSIM along one strip from the leading edge, writing every field of every element (x,
/// pressure, traction, state, slip velocity, power density) and returning the strip's sums.
pub(crate) fn march_strip(
    problem: &PatchProblem,
    flex: Flexibilities,
    strip: &Strip,
    pressure: BoundPressure,
    row: &mut [PatchElement],
) -> StripSums {
    let c = MarchConstants {
        flex,
        mu: problem.friction,
        speed: problem.rolling_speed,
        pressure,
    };
    let (m, mut s) = StripMarch::new(problem, flex, strip, &pressure);
    for e in row.iter_mut() {
        advance(&c, &m, &mut s, e);
    }
    s.sums
}

/// Two strips marched side by side: their traction recurrences are independent, so
/// interleaving them lets the CPU overlap the sqrt/division latency of one with the other.
fn march_strip_pair(
    problem: &PatchProblem,
    flex: Flexibilities,
    strips: (&Strip, &Strip),
    pressure: BoundPressure,
    rows: (&mut [PatchElement], &mut [PatchElement]),
) -> (StripSums, StripSums) {
    let c = MarchConstants {
        flex,
        mu: problem.friction,
        speed: problem.rolling_speed,
        pressure,
    };
    let (ma, mut sa) = StripMarch::new(problem, flex, strips.0, &pressure);
    let (mb, mut sb) = StripMarch::new(problem, flex, strips.1, &pressure);
    for (ea, eb) in rows.0.iter_mut().zip(rows.1.iter_mut()) {
        advance(&c, &ma, &mut sa, ea);
        advance(&c, &mb, &mut sb, eb);
    }
    (sa.sums, sb.sums)
}

/// Global forces, slip-area fraction and friction power from a filled grid.
pub(crate) fn summarise(problem: &PatchProblem, local: &LocalSolution) -> TangentialForces {
    let mut sums = ForceSums::default();
    for (j, strip) in local.strips.iter().enumerate() {
        sums.add_strip(strip, &local.elements[j * local.nx..(j + 1) * local.nx]);
    }
    sums.finish(problem)
}
