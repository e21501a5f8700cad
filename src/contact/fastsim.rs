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
//!
//! Speed (issue 18): on x86-64 CPUs with AVX (checked at run time) the strips are marched
//! four to a 256-bit vector ([`avx`]), elsewhere two at a time ([`march_strip_pair`]). Both
//! do the same floating-point operations per element in the same order, so they give the
//! same results, bit for bit.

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
/// The march computes pressure, tractions, slip and the force sums together (the parabolic
/// normalisation is a closed form per strip: Σᵢ xᵢ² = dx²·nx(nx² − 1)/12 over the cell centres).
pub fn fastsim(
    problem: &PatchProblem,
    options: &FastsimOptions,
    local: &mut LocalSolution,
) -> Result<TangentialForces, ContactError> {
    let (flex, pressure) = prepare(problem, options, local)?;
    let mut sums = ForceSums::default();
    march_grid(problem, flex, pressure, local, &mut sums);
    Ok(sums.finish(problem))
}

/// Validates, lays out the grid and returns the flexibilities and the traction bound.
fn prepare(
    problem: &PatchProblem,
    options: &FastsimOptions,
    local: &mut LocalSolution,
) -> Result<(Flexibilities, BoundPressure), ContactError> {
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
    Ok((flex, pressure))
}

/// Marches every strip of `local`, adding each strip's sums to `sums` in strip order: four
/// strips to a vector if the CPU has AVX ([`avx::march_grid`]), else two at a time
/// ([`march_grid_scalar`]). Both give the same bits.
fn march_grid(
    problem: &PatchProblem,
    flex: Flexibilities,
    pressure: BoundPressure,
    local: &mut LocalSolution,
    sums: &mut ForceSums,
) {
    #[cfg(target_arch = "x86_64")]
    if avx::available() {
        // SAFETY: `avx::march_grid` needs AVX, which the CPU has (checked just above).
        unsafe { avx::march_grid(problem, flex, pressure, local, sums) };
        return;
    }
    march_grid_scalar(problem, flex, pressure, local, sums);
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

/// [`march_grid`] without AVX: two strips side by side ([`march_strip_pair`]).
fn march_grid_scalar(
    problem: &PatchProblem,
    flex: Flexibilities,
    pressure: BoundPressure,
    local: &mut LocalSolution,
    sums: &mut ForceSums,
) {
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

/// The march with AVX, four strips to a 256-bit vector (a "quad"), on x86-64 CPUs that have
/// it ([`available`]).
///
/// Each lane does the operations of [`advance`](super::advance) in the same order, so the
/// results are bit for bit those of the scalar march, with two differences of form only:
/// instead of its adhesion/slip branch, every cell computes the Coulomb projection and the
/// slip and adhesion selects the predictor and zero slip and power; and the products it makes
/// at every cell from per-strip values only (0.5·step, rate_x·step) are made once per strip.
///
/// Written by hand for speed: one cell's traction update is a chain through a sqrt and a
/// division (some 50 cycles), and it is the quads marched side by side that keep the divider
/// busy. The CPU overlaps their chains only if little else waits in its queues meanwhile, so
/// a block of cells is marched in two passes: the recurrence of every quad ([`recurrence`]),
/// then the rest of the cells' outputs ([`outputs`]).
#[cfg(target_arch = "x86_64")]
mod avx {
    use std::arch::x86_64::*;
    use std::cell::Cell;

    use nalgebra::Vector2;

    use super::{
        BoundPressure, Flexibilities, ForceSums, LocalSolution, PatchElement, PatchProblem,
        SlipState, Strip, StripSums, TractionBound,
    };

    /// Strips per quad (f64 lanes of a 256-bit vector).
    const LANES: usize = 4;

    /// Quads marched side by side: the divider takes a quad's sqrt and division every ~15
    /// cycles, so some four chains of ~50 cycles must be in flight; five also make the
    /// default grid's 20 strips a single group.
    const GROUP_QUADS: usize = 5;

    /// Strips per group.
    const GROUP_STRIPS: usize = LANES * GROUP_QUADS;

    /// Cells per block, the two passes' unit: the recurrence's outputs are held for that
    /// many cells.
    const BLOCK: usize = 8;

    /// Whether this CPU can run [`march_grid`].
    pub(super) fn available() -> bool {
        std::arch::is_x86_feature_detected!("avx")
    }

    /// The constants shared by every strip, in every lane: the material's, the bound's, and
    /// the parts of the rates of [`StripMarch::new`](super::StripMarch::new) common to all
    /// strips.
    #[derive(Clone, Copy)]
    struct Shared {
        mu: __m256d,
        speed: __m256d,
        l1: __m256d,
        l2: __m256d,
        l3: __m256d,
        /// ξ/L1.
        longitudinal_rate: __m256d,
        /// η/L2.
        rate_y_const: __m256d,
        /// φ/L3.
        spin_rate: __m256d,
        /// φ.
        spin: __m256d,
        inv_a2: __m256d,
        inv_b2: __m256d,
        scale: __m256d,
        elliptic: bool,
    }

    /// A step of the march and what the predictor derives from it.
    #[derive(Clone, Copy)]
    struct Step {
        step: __m256d,
        /// 0.5·step.
        half: __m256d,
        /// rate_x·step.
        rate_x: __m256d,
        /// 1/step.
        inv: __m256d,
    }

    /// The constants of a quad: those of [`StripMarch`](super::StripMarch) not in [`Shared`],
    /// lane by lane.
    #[derive(Clone, Copy)]
    struct QuadConstants {
        lateral: __m256d,
        dx: __m256d,
        /// The first step (dx/2) and the others (dx).
        first: Step,
        steady: Step,
    }

    /// The running state of a quad's traction recurrence: that of
    /// [`MarchState`](super::MarchState), lane by lane.
    #[derive(Clone, Copy)]
    struct QuadState {
        x: __m256d,
        px: __m256d,
        py: __m256d,
    }

    /// A quad's sums: [`StripSums`] lane by lane, with the count of adhesion cells (exact as
    /// f64) for that of slipping ones.
    #[derive(Clone, Copy)]
    struct QuadSums {
        fx: __m256d,
        fy: __m256d,
        x_fy: __m256d,
        power: __m256d,
        adhesion: __m256d,
    }

    /// What [`recurrence`] hands [`outputs`] for one cell of a quad; its traction is h·scale.
    #[derive(Clone, Copy)]
    struct QuadCell {
        p: __m256d,
        hx: __m256d,
        hy: __m256d,
        scale: __m256d,
        /// All ones in the adhesion lanes.
        adhesion: __m256d,
    }

    /// A block of cells of a group.
    type Block = [[QuadCell; GROUP_QUADS]; BLOCK];

    /// Marches every strip of `local`, [`GROUP_STRIPS`] at a time, adding each strip's sums
    /// to `sums` in strip order.
    #[target_feature(enable = "avx")]
    pub(super) fn march_grid(
        problem: &PatchProblem,
        flex: Flexibilities,
        pressure: BoundPressure,
        local: &mut LocalSolution,
        sums: &mut ForceSums,
    ) {
        let cr = problem.creepage;
        let shared = Shared {
            mu: _mm256_set1_pd(problem.friction),
            speed: _mm256_set1_pd(problem.rolling_speed),
            l1: _mm256_set1_pd(flex.l1),
            l2: _mm256_set1_pd(flex.l2),
            l3: _mm256_set1_pd(flex.l3),
            longitudinal_rate: _mm256_set1_pd(cr.longitudinal / flex.l1),
            rate_y_const: _mm256_set1_pd(cr.lateral / flex.l2),
            spin_rate: _mm256_set1_pd(cr.spin / flex.l3),
            spin: _mm256_set1_pd(cr.spin),
            inv_a2: _mm256_set1_pd(pressure.inv_a2),
            inv_b2: _mm256_set1_pd(pressure.inv_b2),
            scale: _mm256_set1_pd(pressure.scale),
            elliptic: pressure.bound == TractionBound::Elliptic,
        };
        let nx = local.nx;
        let mut block = [[QuadCell::zero(); GROUP_QUADS]; BLOCK];
        let rows = local.elements.chunks_mut(GROUP_STRIPS * nx);
        for (strips, rows) in local.strips.chunks(GROUP_STRIPS).zip(rows) {
            march_group(&shared, strips, rows, &mut block, sums);
        }
    }

    /// The strips of `strips` (at most [`GROUP_STRIPS`]; `rows`: their rows of nx elements)
    /// side by side, adding their sums to `sums` in strip order. Lanes past the last strip
    /// repeat it: they write the same values to its elements again (hence the rows as
    /// cells), and their sums are dropped. (One function for both passes: split in two it
    /// measured 5–8 % slower.)
    #[target_feature(enable = "avx")]
    fn march_group(
        shared: &Shared,
        strips: &[Strip],
        rows: &mut [PatchElement],
        block: &mut Block,
        sums: &mut ForceSums,
    ) {
        let nx = rows.len() / strips.len();
        let cells = Cell::from_mut(rows).as_slice_of_cells();
        let last = strips.len() - 1;
        // Loops, not `array::from_fn`: a closure would not be inlined into generic code
        // compiled without AVX.
        let mut lane_rows = [&cells[..0]; GROUP_STRIPS];
        for (l, row) in lane_rows.iter_mut().enumerate() {
            *row = &cells[l.min(last) * nx..][..nx];
        }
        let quads = strips.len().div_ceil(LANES);
        let mut constants = [QuadConstants::zero(); GROUP_QUADS];
        let mut states = [QuadState::zero(); GROUP_QUADS];
        for (q, (k, s)) in constants
            .iter_mut()
            .zip(&mut states)
            .take(quads)
            .enumerate()
        {
            let lane = |j: usize| &strips[(LANES * q + j).min(last)];
            (*k, *s) = QuadConstants::new(shared, [lane(0), lane(1), lane(2), lane(3)]);
        }
        // The positions again for the second pass, stepped as the recurrence steps them.
        let mut xs = [_mm256_setzero_pd(); GROUP_QUADS];
        for (x, s) in xs.iter_mut().zip(&states) {
            *x = s.x;
        }
        let mut quad_sums = [QuadSums::zero(); GROUP_QUADS];
        for start in (0..nx).step_by(BLOCK) {
            let block = &mut block[..BLOCK.min(nx - start)];
            // First pass: every quad's recurrence, cell by cell.
            for (j, cell) in block.iter_mut().enumerate() {
                let quads = cell.iter_mut().zip(&constants).zip(&mut states).take(quads);
                for ((cell, k), state) in quads {
                    let step = if start + j == 0 { &k.first } else { &k.steady };
                    *cell = recurrence(shared, k, step, state);
                }
            }
            // Second pass: quad by quad, the rest of each cell's outputs.
            let columns = start..start + block.len();
            let quad_rows = lane_rows.chunks_exact(LANES);
            let second = quad_sums
                .iter_mut()
                .zip(&constants)
                .zip(&mut xs)
                .zip(quad_rows);
            for (q, (((quad_sums, k), x), rows)) in second.take(quads).enumerate() {
                let mut inv_step = if start == 0 {
                    k.first.inv
                } else {
                    k.steady.inv
                };
                // Zipped, the rows need no bounds check per cell.
                let (r0, r1) = (&rows[0][columns.clone()], &rows[1][columns.clone()]);
                let (r2, r3) = (&rows[2][columns.clone()], &rows[3][columns.clone()]);
                let quad_cells = block.iter().zip(r0).zip(r1).zip(r2).zip(r3);
                for ((((cell, e0), e1), e2), e3) in quad_cells {
                    outputs(shared, &cell[q], *x, inv_step, quad_sums, [e0, e1, e2, e3]);
                    *x = _mm256_sub_pd(*x, k.dx);
                    inv_step = k.steady.inv;
                }
            }
        }
        for (quad, quad_sums) in strips.chunks(LANES).zip(&quad_sums) {
            for (strip, strip_sums) in quad.iter().zip(quad_sums.lanes(nx)) {
                sums.add(strip, strip_sums);
            }
        }
    }

    impl QuadConstants {
        /// The constants and the starting state of the quad of `strips`:
        /// [`StripMarch::new`](super::StripMarch::new) lane by lane.
        #[target_feature(enable = "avx")]
        fn new(sh: &Shared, strips: [&Strip; LANES]) -> (Self, QuadState) {
            let [a, b, c, d] = strips;
            let y = _mm256_setr_pd(a.y, b.y, c.y, d.y);
            let dx = _mm256_setr_pd(a.dx, b.dx, c.dx, d.dx);
            let half_length =
                _mm256_setr_pd(a.half_length, b.half_length, c.half_length, d.half_length);
            let zero = _mm256_setzero_pd();
            // 1/dx, or 0 where dx = 0.
            let positive = _mm256_cmp_pd::<_CMP_GT_OQ>(dx, zero);
            let inv_dx = _mm256_and_pd(positive, _mm256_div_pd(_mm256_set1_pd(1.0), dx));
            // ξ/L1 − φy/L3.
            let spin_y_l3 = _mm256_div_pd(_mm256_mul_pd(sh.spin, y), sh.l3);
            let rate_x = _mm256_sub_pd(sh.longitudinal_rate, spin_y_l3);
            let y2_b2 = _mm256_mul_pd(_mm256_mul_pd(y, y), sh.inv_b2);
            // The first step: leading edge to the first centre (dx/2, 1/step = 2/dx).
            let first_step = _mm256_mul_pd(_mm256_set1_pd(0.5), dx);
            let first_inv = _mm256_mul_pd(_mm256_set1_pd(2.0), inv_dx);
            (
                Self {
                    lateral: _mm256_sub_pd(_mm256_set1_pd(1.0), y2_b2),
                    dx,
                    first: Step::new(rate_x, first_step, first_inv),
                    steady: Step::new(rate_x, dx, inv_dx),
                },
                QuadState {
                    x: _mm256_sub_pd(half_length, first_step),
                    px: zero,
                    py: zero,
                },
            )
        }

        /// Placeholder of an unused quad.
        #[target_feature(enable = "avx")]
        fn zero() -> Self {
            let zero = _mm256_setzero_pd();
            let step = Step {
                step: zero,
                half: zero,
                rate_x: zero,
                inv: zero,
            };
            Self {
                lateral: zero,
                dx: zero,
                first: step,
                steady: step,
            }
        }
    }

    impl Step {
        #[target_feature(enable = "avx")]
        fn new(rate_x: __m256d, step: __m256d, inv: __m256d) -> Self {
            Self {
                step,
                half: _mm256_mul_pd(_mm256_set1_pd(0.5), step),
                rate_x: _mm256_mul_pd(rate_x, step),
                inv,
            }
        }
    }

    impl QuadState {
        #[target_feature(enable = "avx")]
        fn zero() -> Self {
            let zero = _mm256_setzero_pd();
            Self {
                x: zero,
                px: zero,
                py: zero,
            }
        }
    }

    impl QuadSums {
        #[target_feature(enable = "avx")]
        fn zero() -> Self {
            let zero = _mm256_setzero_pd();
            Self {
                fx: zero,
                fy: zero,
                x_fy: zero,
                power: zero,
                adhesion: zero,
            }
        }

        /// The lanes' sums after `cells` cells.
        #[target_feature(enable = "avx")]
        fn lanes(&self, cells: usize) -> [StripSums; LANES] {
            let (fx, fy, x_fy) = (to_array(self.fx), to_array(self.fy), to_array(self.x_fy));
            let (power, adhesion) = (to_array(self.power), to_array(self.adhesion));
            let mut lanes = [StripSums::default(); LANES];
            for (l, lane) in lanes.iter_mut().enumerate() {
                *lane = StripSums {
                    fx: fx[l],
                    fy: fy[l],
                    x_fy: x_fy[l],
                    power: power[l],
                    slipping: cells - adhesion[l] as usize,
                };
            }
            lanes
        }
    }

    impl QuadCell {
        #[target_feature(enable = "avx")]
        fn zero() -> Self {
            let zero = _mm256_setzero_pd();
            Self {
                p: zero,
                hx: zero,
                hy: zero,
                scale: zero,
                adhesion: zero,
            }
        }
    }

    /// The traction recurrence of [`advance`](super::advance), lane by lane, for the next
    /// cell of a quad: pressure, predictor, Coulomb projection and adhesion/slip.
    #[target_feature(enable = "avx")]
    #[inline]
    fn recurrence(sh: &Shared, k: &QuadConstants, step: &Step, s: &mut QuadState) -> QuadCell {
        let x = s.x;
        // The predictor (the spin term at the middle of the step).
        let x_mid = _mm256_add_pd(x, step.half);
        let hx = _mm256_sub_pd(s.px, step.rate_x);
        let y_rate = _mm256_add_pd(sh.rate_y_const, _mm256_mul_pd(sh.spin_rate, x_mid));
        let hy = _mm256_sub_pd(s.py, _mm256_mul_pd(y_rate, step.step));
        // The bound: q = max(lateral − x²/a², 0), p = scale·(q or sqrt q).
        let x2_a2 = _mm256_mul_pd(_mm256_mul_pd(x, x), sh.inv_a2);
        let q = _mm256_max_pd(_mm256_sub_pd(k.lateral, x2_a2), _mm256_setzero_pd());
        let p = _mm256_mul_pd(sh.scale, if sh.elliptic { _mm256_sqrt_pd(q) } else { q });
        let limit = _mm256_mul_pd(sh.mu, p);
        let squared = _mm256_add_pd(_mm256_mul_pd(hx, hx), _mm256_mul_pd(hy, hy));
        let adhesion = _mm256_cmp_pd::<_CMP_LE_OQ>(squared, _mm256_mul_pd(limit, limit));
        // Slip: t = h·limit/|h|; adhesion: t = h·1 = h exactly. A quad in adhesion in all
        // four lanes (the leading part of a patch) skips the sqrt and the division.
        let scale = if _mm256_movemask_pd(adhesion) == 0b1111 {
            _mm256_set1_pd(1.0)
        } else {
            let ratio = _mm256_div_pd(limit, _mm256_sqrt_pd(squared));
            _mm256_blendv_pd(ratio, _mm256_set1_pd(1.0), adhesion)
        };
        s.px = _mm256_mul_pd(hx, scale);
        s.py = _mm256_mul_pd(hy, scale);
        s.x = _mm256_sub_pd(x, k.dx);
        QuadCell {
            p,
            hx,
            hy,
            scale,
            adhesion,
        }
    }

    /// The rest of [`advance`](super::advance) for a cell of a quad at position `x`, over a
    /// step of 1/`inv_step`: slip velocity, power density, the sums and the four `elements`.
    #[target_feature(enable = "avx")]
    #[inline]
    fn outputs(
        sh: &Shared,
        c: &QuadCell,
        x: __m256d,
        inv_step: __m256d,
        sums: &mut QuadSums,
        elements: [&Cell<PatchElement>; LANES],
    ) {
        // The traction, as `recurrence` made it.
        let (tx, ty) = (_mm256_mul_pd(c.hx, c.scale), _mm256_mul_pd(c.hy, c.scale));
        let sx = _mm256_mul_pd(_mm256_mul_pd(sh.l1, _mm256_sub_pd(tx, c.hx)), inv_step);
        let sy = _mm256_mul_pd(_mm256_mul_pd(sh.l2, _mm256_sub_pd(ty, c.hy)), inv_step);
        let dot = _mm256_add_pd(_mm256_mul_pd(tx, sx), _mm256_mul_pd(ty, sy));
        // −dot (the sign bit flipped), then max(·, 0) as the scalar march's `max` compiles
        // (the second operand on ties and NaN).
        let minus_dot = _mm256_xor_pd(dot, _mm256_set1_pd(-0.0));
        let power = _mm256_mul_pd(_mm256_max_pd(minus_dot, _mm256_setzero_pd()), sh.speed);
        // Adhesion: no slip and no power (+0, as the scalar march writes them).
        let power = _mm256_andnot_pd(c.adhesion, power);
        let vx = _mm256_andnot_pd(c.adhesion, _mm256_mul_pd(sh.speed, sx));
        let vy = _mm256_andnot_pd(c.adhesion, _mm256_mul_pd(sh.speed, sy));
        sums.fx = _mm256_add_pd(sums.fx, tx);
        sums.fy = _mm256_add_pd(sums.fy, ty);
        sums.x_fy = _mm256_add_pd(sums.x_fy, _mm256_mul_pd(x, ty));
        // Adding power = +0 in adhesion leaves the sum's bits alone (it is never −0).
        sums.power = _mm256_add_pd(sums.power, power);
        let one_if_adhesion = _mm256_and_pd(c.adhesion, _mm256_set1_pd(1.0));
        sums.adhesion = _mm256_add_pd(sums.adhesion, one_if_adhesion);
        let adhesion_bits = _mm256_movemask_pd(c.adhesion);
        let (x, p, power) = (to_array(x), to_array(c.p), to_array(power));
        let (tx, ty, vx, vy) = (to_array(tx), to_array(ty), to_array(vx), to_array(vy));
        for (l, element) in elements.into_iter().enumerate() {
            element.set(PatchElement {
                x: x[l],
                pressure: p[l],
                traction: Vector2::new(tx[l], ty[l]),
                state: if adhesion_bits & (1 << l) != 0 {
                    SlipState::Adhesion
                } else {
                    SlipState::Slip
                },
                slip_velocity: Vector2::new(vx[l], vy[l]),
                friction_power_density: power[l],
            });
        }
    }

    /// The four lanes of `v`.
    #[target_feature(enable = "avx")]
    #[inline]
    fn to_array(v: __m256d) -> [f64; LANES] {
        let (lo, hi) = (_mm256_castpd256_pd128(v), _mm256_extractf128_pd::<1>(v));
        [
            _mm_cvtsd_f64(lo),
            _mm_cvtsd_f64(_mm_unpackhi_pd(lo, lo)),
            _mm_cvtsd_f64(hi),
            _mm_cvtsd_f64(_mm_unpackhi_pd(hi, hi)),
        ]
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::contact::{Creepage, Material};

    /// Every field of every element and the forces, as bits.
    fn bits(local: &LocalSolution, forces: &TangentialForces) -> Vec<u64> {
        let mut bits: Vec<u64> = [
            forces.fx,
            forces.fy,
            forces.mz,
            forces.slip_area_fraction,
            forces.friction_power_per_speed,
        ]
        .map(f64::to_bits)
        .to_vec();
        for e in &local.elements {
            let values = [
                e.x,
                e.pressure,
                e.traction.x,
                e.traction.y,
                e.slip_velocity.x,
                e.slip_velocity.y,
                e.friction_power_density,
            ];
            bits.extend(values.map(f64::to_bits));
            bits.push(u64::from(e.state == SlipState::Slip));
        }
        bits
    }

    /// One march (`scalar` or with AVX) of `problem` on `options`' grid.
    fn solve(problem: &PatchProblem, options: &FastsimOptions, scalar: bool) -> Vec<u64> {
        let mut local = LocalSolution::new();
        let (flex, pressure) = prepare(problem, options, &mut local).unwrap();
        let mut sums = ForceSums::default();
        if scalar {
            march_grid_scalar(problem, flex, pressure, &mut local, &mut sums);
        } else {
            march_grid(problem, flex, pressure, &mut local, &mut sums);
        }
        bits(&local, &sums.finish(problem))
    }

    /// The AVX march and the scalar one give the same bits, on grids whose strip counts
    /// leave partial quads and groups (1, 3, 5, 20, 21, 27 strips), with both bounds, from
    /// full adhesion to full sliding. (Where the CPU lacks AVX both are the scalar march.)
    #[test]
    fn fastsim_avx_march_gives_the_scalar_march_bits() {
        let creepages = [
            (0.0, 0.0, 0.0),
            (1e-4, 5e-5, 0.05),
            (5e-4, -2e-4, 0.4),
            (-3e-3, 2e-3, -1.5),
        ];
        let shapes = [(6e-3, 4e-3), (10e-3, 2e-3), (2e-3, 10e-3)];
        let grids = [(20, 20), (1, 1), (7, 3), (17, 21), (25, 5), (12, 27)];
        for (longitudinal, lateral, spin) in creepages {
            for (a, b) in shapes {
                for (nx, ny) in grids {
                    for bound in [TractionBound::Parabolic, TractionBound::Elliptic] {
                        let problem = PatchProblem {
                            a,
                            b,
                            normal_force: 10_000.0,
                            creepage: Creepage {
                                longitudinal,
                                lateral,
                                spin,
                            },
                            friction: 0.3,
                            material: Material::default(),
                            rolling_speed: 20.0,
                        };
                        let options = FastsimOptions { nx, ny, bound };
                        assert_eq!(
                            solve(&problem, &options, false),
                            solve(&problem, &options, true),
                            "{problem:?} on {options:?}"
                        );
                    }
                }
            }
        }
    }
}
