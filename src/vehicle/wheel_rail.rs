//! Contact tables for the dynamics: the contact module's rigid tables
//! ([`crate::contact::ContactTable`], both wheels of a wheelset on their rails, tabulated over
//! the lateral shift at zero yaw) with, at every node and contact point, the constants the
//! force evaluation needs precomputed — the Hertz force coefficient K (N = K δ^{3/2}), the
//! semi-axes per N^{1/3}, Kalker's coefficients at the patch's a/b, and the point's position
//! relative to the wheelset centre — so that one evaluation is a lookup and a few products.
//!
//! * **Yaw** is not a table dimension: the contact points of the unyawed wheelset are used at
//!   any yaw (the usual table approach; the lead of a flange contact at large attack angles
//!   is neglected). Yaw enters the creepages exactly.
//! * **Each wheel at its own shift**: the left wheel is looked up at the shift of the
//!   wheelset relative to the left rail, the right wheel relative to the right rail, so rail
//!   irregularities, gauge widening and rail flexibility act per side; roll and centre height
//!   are taken at the mean of the two shifts.
//! * **Interpolation** follows the contact table's rule: points are interpolated field by
//!   field between two nodes when the point sets match (same count, each within
//!   [`crate::contact::table::JUMP_DISTANCE_M`] on the wheel); across a contact jump the
//!   forces of the two nodes' point sets are blended linearly in the shift ([`SideLookup`]),
//!   so that the contact forces are continuous in the shift.
//! * **Conformal points** (lateral relative curvature below [`MIN_LATERAL_CURVATURE_PER_M`],
//!   where Hertz has no solution, e.g. on worn profiles) get that curvature: the Hertz patch of
//!   a 1 m relative lateral radius is ≈ 20 mm wide at 50 kN, the width of the conformal
//!   patches of worn profiles (contact module, `KP_WINDOW_HALF_WIDTH_M`). Such points are
//!   marked `regularised`.
//! * **Flange climb**: on each side the node where the flange-side contact angle peaks (the
//!   steepest flange point) is found at build time; a wheel whose contact has moved past it
//!   towards the flange tip has climbed `r − r_peak` up the flange.

use crate::contact::hertz::hertz_shape;
use crate::contact::table::JUMP_DISTANCE_M;
use crate::contact::{
    kalker_coefficients, ContactError, ContactGeometry, ContactPoint, ContactTable,
    ContactTableKey, GeometryOptions, GeometryParams, Material, ShiftRange, Side, WheelsetContact,
};
use crate::profile::Profile;

/// Most points per wheel and node: the contact module's three, plus the continued points of
/// neighbouring nodes (see [`continue_vanishing_points`]).
pub const MAX_TABLE_POINTS: usize = 5;
/// Change of the touching point's contact angle across a node interval above which its move
/// counts as a tread–flange jump (rad): 0.2 rad, far above the switches between the tread
/// bands of S1002 on UIC60 (0.04 rad) and below any root-to-face jump (≈ 0.7 rad).
pub const JUMP_ANGLE_RAD: f64 = 0.2;
/// Smallest lateral relative curvature used for a Hertz patch (1/m); see the module docs.
pub const MIN_LATERAL_CURVATURE_PER_M: f64 = 1.0;
/// Half range of a table (m): ±20 mm covers tread and flange contact up to the flange tip
/// region of new and worn S1002-like wheels.
pub const TABLE_HALF_RANGE_M: f64 = 0.020;
/// Shift (m) beyond which a table may end early where the rigid geometry has no solution
/// (a worn flange leaves no two-point roll equilibrium far out): 5 mm, the nominal flangeway
/// clearance of S1002 on UIC60 at 1435 mm gauge, (1435 − 1360 − 2 · 32.5) / 2 mm (EN 13715
/// flange thickness, EN 13260 back-to-back). A run that leaves such a table is reported as
/// flange climb; a failure nearer the centre is an error.
pub const TABLE_KEEP_HALF_RANGE_M: f64 = 0.005;
/// Largest rigid separation of a listed contact point (m): 1 mm, several times the elastic
/// approach of the heaviest flange contacts (≈ 0.2–0.3 mm at 150–200 kN on the flange's small
/// radii), so that a point is still listed, with its true separation, while it can carry
/// load. (The contact module's default 0.1 mm suits 10 kN tread loads; with it the tread
/// point of a wheel going onto its flange disappears from the table while it still carries
/// tens of kN, a jump of 100 kN in the lateral force.)
pub const MAX_SEPARATION_M: f64 = 1e-3;
/// Table step (m): 0.1 mm, the contact module's default.
pub const TABLE_STEP_M: f64 = 1e-4;

/// One contact point of a node with its precomputed constants (SI).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct PointData {
    pub wheel_y: f64,
    pub wheel_s: f64,
    pub rail_y: f64,
    pub rail_s: f64,
    pub contact_angle: f64,
    pub rolling_radius: f64,
    /// Rigid vertical separation (m): 0 for the touching point.
    pub separation: f64,
    /// Position relative to the wheelset centre: lateral (track frame, m) and vertical.
    pub offset_y: f64,
    pub offset_z: f64,
    /// Hertz force coefficient K (N/m^{3/2}) and semi-axes at N = 1 N (m/N^{1/3}).
    pub hertz_k: f64,
    pub a_unit: f64,
    pub b_unit: f64,
    /// Semi-axes per square root of the normal approach (m/√m): a = a_unit·N^{1/3} with
    /// N = K δ^{3/2}, i.e. a = a_unit K^{1/3} √δ.
    pub a_per_root: f64,
    pub b_per_root: f64,
    /// Kalker's coefficients at a/b.
    pub c11: f64,
    pub c22: f64,
    pub c23: f64,
    pub regularised: bool,
    /// A point carried over from a neighbouring node across a contact jump
    /// ([`continue_vanishing_points`]).
    pub continued: bool,
}

/// The points of one wheel.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SidePoints {
    pub count: usize,
    pub points: [PointData; MAX_TABLE_POINTS],
}

impl SidePoints {
    pub fn points(&self) -> &[PointData] {
        &self.points[..self.count]
    }

    /// Index of the touching point (smallest separation).
    pub fn primary(&self) -> usize {
        (0..self.count)
            .min_by(|&a, &b| {
                self.points[a]
                    .separation
                    .total_cmp(&self.points[b].separation)
            })
            .unwrap_or(0)
    }
}

/// The contact points of one wheel at a shift, as the forces use them. Between two nodes
/// whose point sets match, one set interpolated field by field (`weight_second` 0). Across a
/// contact jump (a point appears, vanishes or moves on the wheel between the nodes) the rigid
/// search has no continuous answer, so the wheel's forces are those of the two nodes' point
/// sets, each evaluated at the actual state, blended linearly in the shift:
/// F = (1 − t) F(set of node i) + t F(set of node i+1). The forces are then continuous in
/// the shift (they equal each node's at the node, where the neighbouring smooth interval
/// ends), as Newton's method on the steady-curving equilibrium needs; interpolating the points
/// themselves cannot be, because points appear and vanish with finite separations. Over the
/// interval (one table step, 0.1 mm, of the order of the elastic approach that blends a
/// two-point contact physically) the load passes from one configuration to the other; the
/// patches of both are kept with their weight as a share of the running time, so the wear of
/// a blended state is the weighted sum of the two configurations' wear.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SideLookup {
    pub sets: [SidePoints; 2],
    /// Weight of `sets[1]`, in [0, 1): the position within the node interval.
    pub weight_second: f64,
}

impl SideLookup {
    fn single(points: SidePoints) -> Self {
        Self {
            sets: [points, points],
            weight_second: 0.0,
        }
    }

    /// The point sets with a positive weight, and their weights.
    pub fn weighted(&self) -> impl Iterator<Item = (&SidePoints, f64)> {
        let t = self.weight_second;
        [(&self.sets[0], 1.0 - t), (&self.sets[1], t)]
            .into_iter()
            .filter(|(_, w)| *w > 0.0)
    }
}

#[derive(Debug, Clone, Copy, PartialEq)]
struct Node {
    roll: f64,
    centre_height: f64,
    sides: [SidePoints; 2],
}

/// Where each side's flange climb starts: the shift of the steepest flange contact and the
/// rolling radius there.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ClimbOnset {
    pub shift: f64,
    pub rolling_radius: f64,
    pub contact_angle: f64,
}

/// The roll state of the wheelset at a (mean) shift.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct RollState {
    pub roll: f64,
    /// dφ/dy (rad/m).
    pub roll_slope: f64,
    pub centre_height: f64,
    /// dz_c/dy (−).
    pub height_slope: f64,
}

/// A dynamics contact table of one wheelset type on one pair of rails.
#[derive(Debug, Clone)]
pub struct WheelRailTable {
    key: ContactTableKey,
    from: f64,
    step: f64,
    nodes: Vec<Node>,
    /// Whether node i and i+1 can be interpolated, per side.
    smooth: Vec<[bool; 2]>,
    climb: [ClimbOnset; 2],
    material: Material,
}

impl WheelRailTable {
    /// Builds the table of wheels `[left, right]` on rails `[left, right]` over
    /// ±[`TABLE_HALF_RANGE_M`].
    pub fn build(
        wheels: [&Profile; 2],
        rails: [&Profile; 2],
        params: GeometryParams,
        material: Material,
    ) -> Result<Self, ContactError> {
        Self::build_within(wheels, rails, params, material, TABLE_HALF_RANGE_M)
    }

    /// As [`WheelRailTable::build`] over ±`half_range_m` (m): the nodes are those of the
    /// wider table inside that range (each node is solved from its neighbour's roll,
    /// marching out from the centre).
    pub fn build_within(
        wheels: [&Profile; 2],
        rails: [&Profile; 2],
        params: GeometryParams,
        material: Material,
        half_range_m: f64,
    ) -> Result<Self, ContactError> {
        let options = GeometryOptions {
            max_separation_m: MAX_SEPARATION_M,
            ..GeometryOptions::default()
        };
        let geometry = ContactGeometry::new(wheels, rails, params, 0.0, options)?;
        let range = ShiftRange {
            from_m: -half_range_m,
            to_m: half_range_m,
            step_m: TABLE_STEP_M,
        };
        let table = ContactTable::build_truncated(&geometry, &range, TABLE_KEEP_HALF_RANGE_M)?;
        Self::from_table(&geometry, &table, material)
    }

    fn from_table(
        geometry: &ContactGeometry,
        table: &ContactTable,
        material: Material,
    ) -> Result<Self, ContactError> {
        let rows = table.rows();
        let mut nodes = rows
            .iter()
            .map(|row| node(geometry, row, &material))
            .collect::<Result<Vec<_>, _>>()?;
        let (from, to) = table.range();
        let step = (to - from) / (rows.len() - 1) as f64;
        for k in 0..2 {
            continue_vanishing_points(&mut nodes, k, step, MAX_SEPARATION_M);
        }
        let smooth = nodes
            .windows(2)
            .map(|w| [0, 1].map(|k| matching(&w[0].sides[k], &w[1].sides[k])))
            .collect();
        let climb = [Side::Left, Side::Right].map(|s| climb_onset(&nodes, from, step, s));
        Ok(Self {
            key: *table.key(),
            from,
            step,
            nodes,
            smooth,
            climb,
            material,
        })
    }

    pub fn key(&self) -> &ContactTableKey {
        &self.key
    }

    pub fn material(&self) -> &Material {
        &self.material
    }

    /// (first, last) shift (m).
    pub fn range(&self) -> (f64, f64) {
        (
            self.from,
            self.from + self.step * (self.nodes.len() - 1) as f64,
        )
    }

    pub fn climb_onset(&self, side: Side) -> &ClimbOnset {
        &self.climb[side.index()]
    }

    /// How far (m) a wheel with rolling radius `radius` at `shift` has climbed its flange:
    /// 0 before the steepest flange point.
    pub fn climb(&self, side: Side, shift: f64, radius: f64) -> f64 {
        let onset = &self.climb[side.index()];
        let beyond = match side {
            Side::Left => shift > onset.shift,
            Side::Right => shift < onset.shift,
        };
        if beyond {
            (radius - onset.rolling_radius).max(0.0)
        } else {
            0.0
        }
    }

    #[inline]
    fn locate(&self, shift: f64) -> Result<(usize, f64), ContactError> {
        let u = (shift - self.from) / self.step;
        let last = (self.nodes.len() - 1) as f64;
        if !(u >= 0.0 && u <= last) {
            let (min, max) = self.range();
            return Err(ContactError::ShiftOutsideTable {
                shift_mm: shift * 1e3,
                min_mm: min * 1e3,
                max_mm: max * 1e3,
            });
        }
        let i = (u as usize).min(self.nodes.len() - 2);
        Ok((i, u - i as f64))
    }

    /// The contact points of one wheel at its shift relative to its rail: interpolated
    /// between two nodes whose point sets match; across a contact jump, the two nodes' point
    /// sets with their weights ([`SideLookup`]).
    pub fn lookup(&self, side: Side, shift: f64) -> Result<SideLookup, ContactError> {
        let (i, t) = self.locate(shift)?;
        let k = side.index();
        let (a, b) = (&self.nodes[i].sides[k], &self.nodes[i + 1].sides[k]);
        if self.smooth[i][k] {
            let mut out = *a;
            for (p, q) in out.points[..a.count].iter_mut().zip(&b.points[..b.count]) {
                *p = interpolate(p, q, t);
            }
            return Ok(SideLookup::single(out));
        }
        Ok(SideLookup {
            sets: [*a, *b],
            weight_second: t,
        })
    }

    /// The points of the set that dominates at `shift` (the interpolated points, or across
    /// a contact jump the nearer node's): for inspection; the forces use [`Self::lookup`].
    pub fn side(&self, side: Side, shift: f64) -> Result<SidePoints, ContactError> {
        let lookup = self.lookup(side, shift)?;
        Ok(lookup.sets[usize::from(lookup.weight_second > 0.5)])
    }

    /// The table of the mirror-image wheelset: wheels and rails swapped side for side
    /// (issue 15: the planner solves a right curve as the mirror image of a left one). By
    /// symmetry its node at shift −y is this table's node at y with the sides swapped, the
    /// roll and the track-frame lateral offsets negated; profile-frame quantities (positions
    /// and arc lengths on the profiles, contact angles, radii, Hertz and Kalker data) stay.
    /// Derived instead of built, it costs a copy and is the exact mirror, where a second
    /// build agrees only to its roll solve (`tests/suite/dynamics_tables.rs` compares the
    /// two).
    pub fn mirrored(&self) -> Self {
        let mirror_side = |points: &SidePoints| {
            let mut out = *points;
            for p in &mut out.points[..out.count] {
                p.offset_y = -p.offset_y;
            }
            out
        };
        let nodes = self
            .nodes
            .iter()
            .rev()
            .map(|n| Node {
                roll: -n.roll,
                centre_height: n.centre_height,
                sides: [mirror_side(&n.sides[1]), mirror_side(&n.sides[0])],
            })
            .collect();
        let smooth = self.smooth.iter().rev().map(|[l, r]| [*r, *l]).collect();
        let mirror_climb = |c: &ClimbOnset| ClimbOnset {
            shift: -c.shift,
            ..*c
        };
        let (_, last) = self.range();
        Self {
            key: self.key.mirrored(),
            from: -last,
            step: self.step,
            nodes,
            smooth,
            climb: [mirror_climb(&self.climb[1]), mirror_climb(&self.climb[0])],
            material: self.material,
        }
    }

    /// Roll and centre height at the mean shift, with their slopes.
    pub fn roll(&self, shift: f64) -> Result<RollState, ContactError> {
        let (i, t) = self.locate(shift)?;
        let (a, b) = (&self.nodes[i], &self.nodes[i + 1]);
        Ok(RollState {
            roll: a.roll + t * (b.roll - a.roll),
            roll_slope: (b.roll - a.roll) / self.step,
            centre_height: a.centre_height + t * (b.centre_height - a.centre_height),
            height_slope: (b.centre_height - a.centre_height) / self.step,
        })
    }
}

/// A node from a contact-table row.
fn node(
    geometry: &ContactGeometry,
    row: &WheelsetContact,
    material: &Material,
) -> Result<Node, ContactError> {
    let mut sides = [SidePoints::default(); 2];
    for side in Side::BOTH {
        let out = &mut sides[side.index()];
        for p in row.side(side).points() {
            out.points[out.count] = point_data(geometry, row, side, p, material)?;
            out.count += 1;
        }
    }
    Ok(Node {
        roll: row.roll,
        centre_height: row.centre_height,
        sides,
    })
}

fn point_data(
    geometry: &ContactGeometry,
    row: &WheelsetContact,
    side: Side,
    p: &ContactPoint,
    material: &Material,
) -> Result<PointData, ContactError> {
    let mut curvature = p.curvature;
    let regularised = curvature.lateral.is_nan() || curvature.lateral < MIN_LATERAL_CURVATURE_PER_M;
    if regularised {
        curvature.lateral = MIN_LATERAL_CURVATURE_PER_M;
    }
    let shape = hertz_shape(curvature, material)?;
    let unit = shape.at_load(1.0)?;
    let coeff = kalker_coefficients(unit.a / unit.b, material.poisson)?;
    Ok(PointData {
        wheel_y: p.wheel_y,
        wheel_s: p.wheel_s,
        rail_y: p.rail_y,
        rail_s: p.rail_s,
        contact_angle: p.contact_angle,
        rolling_radius: p.rolling_radius,
        separation: p.separation,
        offset_y: side.sign() * (geometry.rail_offset(side) + p.rail_y) - row.shift,
        offset_z: p.rail_z - row.centre_height,
        hertz_k: shape.force_coefficient(),
        a_unit: unit.a,
        b_unit: unit.b,
        a_per_root: unit.a * shape.force_coefficient().cbrt(),
        b_per_root: unit.b * shape.force_coefficient().cbrt(),
        c11: coeff.c11,
        c22: coeff.c22,
        c23: coeff.c23,
        regularised,
        continued: false,
    })
}

/// Continues, node by node, every contact point that the rigid search stops listing at the
/// next node (forwards) or the previous one (backwards): the continued point keeps its data
/// and its separation grows per node by step·|tan γ − tan γ₀| (γ₀ the touching angle of the
/// node it is carried to: the rate at which the gap between two points of one wheel changes
/// with the shift), until it exceeds `max_separation`. The rigid search lists only separate
/// local minima of the gap, so when a wheel goes from its flange root onto the flange face
/// the root point simply vanishes although its gap is still far below the elastic approach of
/// a 150 kN flange load; continued, it keeps carrying load across the next nodes and the
/// normal load passes from root to face continuously instead of jumping by 100 kN at a node.
fn continue_vanishing_points(nodes: &mut [Node], side: usize, step: f64, max_separation: f64) {
    let n = nodes.len();
    let original: Vec<SidePoints> = nodes.iter().map(|node| node.sides[side]).collect();
    // Chains forwards and backwards, each from the search's own points, so that the result
    // is the same whichever way the shift runs (mirror symmetry of the two wheels).
    let forward = continuation_chain(&original, 0..n, step, max_separation);
    let backward = continuation_chain(&original, (0..n).rev(), step, max_separation);
    for (i, node) in nodes.iter_mut().enumerate() {
        let target = &mut node.sides[side];
        for p in forward[i].iter().chain(&backward[i]) {
            let present = target
                .points()
                .iter()
                .any(|q| (p.wheel_y - q.wheel_y).abs() < JUMP_DISTANCE_M);
            if !present && target.count < MAX_TABLE_POINTS {
                target.points[target.count] = *p;
                target.count += 1;
            }
        }
        let count = target.count;
        target.points[..count].sort_by(|a, b| b.wheel_y.total_cmp(&a.wheel_y));
    }
}

/// The continued points each node receives when walking the nodes in `order`.
fn continuation_chain(
    original: &[SidePoints],
    order: impl Iterator<Item = usize>,
    step: f64,
    max_separation: f64,
) -> Vec<Vec<PointData>> {
    let mut added: Vec<Vec<PointData>> = vec![Vec::new(); original.len()];
    let mut previous: Option<usize> = None;
    for i in order {
        if let Some(from) = previous {
            let (source, target) = (&original[from], &original[i]);
            let here = &source.points[source.primary()];
            let there = &target.points[target.primary()];
            // A tread–flange jump of the touching point starts a chain; tread-band switches
            // (a few hundredths of a radian) do not.
            let jump = (here.wheel_y - there.wheel_y).abs() > JUMP_DISTANCE_M
                && (here.contact_angle - there.contact_angle).abs() > JUMP_ANGLE_RAD;
            let touching = there.contact_angle.tan();
            let carried: Vec<PointData> = source
                .points()
                .iter()
                .filter(|_| jump)
                .copied()
                .chain(added[from].iter().copied())
                .filter(|p| {
                    !target
                        .points()
                        .iter()
                        .any(|q| (p.wheel_y - q.wheel_y).abs() < JUMP_DISTANCE_M)
                })
                .map(|p| PointData {
                    separation: p.separation + step * (p.contact_angle.tan() - touching).abs(),
                    continued: true,
                    ..p
                })
                .filter(|p| p.separation <= max_separation)
                .collect();
            added[i] = carried;
        }
        previous = Some(i);
    }
    added
}

fn matching(a: &SidePoints, b: &SidePoints) -> bool {
    a.count == b.count
        && a.points()
            .iter()
            .zip(b.points())
            .all(|(p, q)| (p.wheel_y - q.wheel_y).abs() < JUMP_DISTANCE_M)
}

fn interpolate(a: &PointData, b: &PointData, t: f64) -> PointData {
    let l = |x: f64, y: f64| x + t * (y - x);
    PointData {
        wheel_y: l(a.wheel_y, b.wheel_y),
        wheel_s: l(a.wheel_s, b.wheel_s),
        rail_y: l(a.rail_y, b.rail_y),
        rail_s: l(a.rail_s, b.rail_s),
        contact_angle: l(a.contact_angle, b.contact_angle),
        rolling_radius: l(a.rolling_radius, b.rolling_radius),
        separation: l(a.separation, b.separation),
        offset_y: l(a.offset_y, b.offset_y),
        offset_z: l(a.offset_z, b.offset_z),
        hertz_k: l(a.hertz_k, b.hertz_k),
        a_unit: l(a.a_unit, b.a_unit),
        b_unit: l(a.b_unit, b.b_unit),
        a_per_root: l(a.a_per_root, b.a_per_root),
        b_per_root: l(a.b_per_root, b.b_per_root),
        c11: l(a.c11, b.c11),
        c22: l(a.c22, b.c22),
        c23: l(a.c23, b.c23),
        regularised: a.regularised || b.regularised,
        continued: a.continued || b.continued,
    }
}

/// The steepest flange contact of a side: the left flange meets its rail at positive
/// shifts, the right at negative ones.
fn climb_onset(nodes: &[Node], from: f64, step: f64, side: Side) -> ClimbOnset {
    let k = side.index();
    let centre = ((-from / step).round() as usize).min(nodes.len() - 1);
    let range: Box<dyn Iterator<Item = usize>> = match side {
        Side::Left => Box::new(centre..nodes.len()),
        Side::Right => Box::new((0..=centre).rev()),
    };
    let mut best = ClimbOnset {
        shift: from + step * centre as f64,
        rolling_radius: 0.0,
        contact_angle: f64::NEG_INFINITY,
    };
    for i in range {
        let s = &nodes[i].sides[k];
        let p = &s.points[s.primary()];
        if p.contact_angle > best.contact_angle {
            best = ClimbOnset {
                shift: from + step * i as f64,
                rolling_radius: p.rolling_radius,
                contact_angle: p.contact_angle,
            };
        }
    }
    best
}
