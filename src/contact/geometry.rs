//! Rigid contact geometry of a wheelset on a track: every contact point on each wheel (tread and
//! flange: multi-point contact) for a lateral shift y and yaw ψ, with the wheelset roll that
//! keeps both wheels on their rails.
//!
//! # Frames and placement
//!
//! * **Track frame**: X along the track (running direction), Y to the left, Z up; Z = 0 at the
//!   rail profiles' z = 0 (their own origins, the top of the head for new rails). No cant.
//! * **Profiles** are in the internal profile frame ([`crate::profile`]): y to the field side,
//!   z up. The left side sees its profiles at Y = +(e + y), the right at Y = −(e + y): the
//!   *side frame* of each side is simply its rail profile's frame. Rails are taken **as laid**
//!   (any inclination is already in the points, as the profile module stores them), so the
//!   inclination in [`GeometryParams`] is recorded, not applied.
//! * **Wheels**: the tread datum at e_w = flange-back spacing/2 + 70 mm from the wheelset centre
//!   (the profile frame puts the flange back at y = −70 mm, REFERENCE §6.1); rolling radius
//!   r = r0 − z(y).
//! * **Rails**: each rail's gauge point — the most gauge-side point 14 mm (configurable) below
//!   the highest point of its head — at gauge/2 from the track centre.
//! * **Wheelset**: centre at lateral Y = y (positive **to the left**), height Z_c; roll φ about
//!   X (positive lifts the left wheel); yaw ψ about Z (positive turns the nose to the left).
//!
//! # Method
//!
//! * Yaw is handled with the **contact trace line** (Wang 1984; the standard rigid treatment):
//!   for a prismatic rail the contact normal has no X component, so on the wheel circle at
//!   profile point y the candidate point sits at angle θ from the lowest point with
//!   sin θ = σ tan γ_w tan ψ (γ_w the wheel profile slope there, σ = ±1 for left/right). Each
//!   candidate's (X, Y, Z) in the yawed wheelset frame is precomputed once per ψ. X is the
//!   contact point's lead ahead of the axle.
//! * The rail's upper envelope is rasterised on a uniform lateral grid (default 0.01 mm) from
//!   the spline sampled every 0.01 mm of arc length; the wheel trace is sampled every 0.05 mm of
//!   arc length. For a wheelset pose the vertical gap at every wheel sample is its height minus
//!   the rail envelope below it; its minimum, refined by a parabola through the three samples
//!   around it, is the rigid contact.
//! * Roll: D(φ) = min gap_left(φ) − min gap_right(φ) is continuous and increasing in φ (roll
//!   lifts the left wheel, lowers the right); its root is found by a safeguarded secant
//!   iteration (REFERENCE Part 2 §3.2: the usual tabulation approach). Then Z_c closes both
//!   gaps.
//! * Multi-point contact: every further local minimum of a wheel's gap within
//!   `max_separation` of zero, separated from the others by a ridge at least
//!   `min_prominence` high, is a further contact point, with its rigid vertical separation
//!   (REFERENCE Part 2 §3.4 (a), (c)). Points are listed from the field side to the flange
//!   (CONTACT's ordering, REFERENCE Part 2 §3.1).
//! * At each point: contact angle from the rail normal (positive when the normal leans to the
//!   track centre — flange contact is positive on either wheel), rolling radius, and the
//!   principal relative curvatures: rolling cos γ_w/r (straight rail), lateral κ_wheel + κ_rail
//!   (profile curvatures, convex positive). Yaw's effect on the curvatures is neglected.
//!
//! Units SI. Pure functions; the precomputed [`ContactGeometry`] is immutable and can be shared.

use nalgebra::Vector2;
use serde::{Deserialize, Serialize};

use super::error::{finite, in_range, positive, ContactError, Side};
use super::hertz::RelativeCurvature;
use crate::profile::standard::RailInclination;
use crate::profile::{Profile, ProfileKind, ProfilePoint};

/// Most contact points kept per wheel.
pub const MAX_POINTS_PER_WHEEL: usize = 3;
/// Lateral distance from the flange back to the tread datum (m), REFERENCE §6.1 (GENSYS).
pub const DATUM_FROM_FLANGE_BACK_M: f64 = 0.070;

/// Track and wheelset dimensions of a contact-geometry problem.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GeometryParams {
    /// Track gauge between the gauge points (m).
    pub gauge_m: f64,
    /// Depth of the gauge point below the top of the rail (m); 14 mm in EN 13848 / UIC.
    pub gauge_depth_m: f64,
    /// Wheel flange-back (back-to-back) spacing (m).
    pub flange_back_m: f64,
    /// Rolling radius at the tread datum (m).
    pub nominal_radius_m: f64,
    /// Inclination the rails are laid at (already in the rail profile points; recorded only).
    pub rail_inclination: RailInclination,
}

impl Default for GeometryParams {
    /// The Manchester contact benchmark (REFERENCE Part 2 §3.6): 1435 mm gauge at 14 mm,
    /// 1360 mm flange-back spacing, r0 = 460 mm, rails at 1:40.
    fn default() -> Self {
        Self {
            gauge_m: 1.435,
            gauge_depth_m: 0.014,
            flange_back_m: 1.360,
            nominal_radius_m: 0.460,
            rail_inclination: RailInclination::OneIn40,
        }
    }
}

impl GeometryParams {
    pub fn validate(&self) -> Result<(), ContactError> {
        in_range("track gauge (m)", self.gauge_m, 0.3, 3.0)?;
        in_range(
            "gauge depth below the rail top (m)",
            self.gauge_depth_m,
            0.0,
            0.05,
        )?;
        in_range("flange-back spacing (m)", self.flange_back_m, 0.2, 3.0)?;
        in_range(
            "nominal rolling radius (m)",
            self.nominal_radius_m,
            0.1,
            1.5,
        )?;
        Ok(())
    }

    /// Lateral distance of each wheel's tread datum from the wheelset centre (m).
    pub fn wheel_datum_offset(&self) -> f64 {
        0.5 * self.flange_back_m + DATUM_FROM_FLANGE_BACK_M
    }
}

/// Numerical settings of the contact search (defaults justified in the module docs).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GeometryOptions {
    /// Arc-length spacing of the wheel samples (m).
    pub wheel_spacing_m: f64,
    /// Lateral spacing of the rail envelope grid (m).
    pub rail_spacing_m: f64,
    /// Largest rigid separation of a further contact point (m): 0.1 mm, several times the
    /// elastic approach of a 10 kN wheel load (≈ 0.02 mm), so every point that can carry
    /// load is kept, and near misses keep tables continuous.
    pub max_separation_m: f64,
    /// Smallest ridge between two accepted minima (m): 1 µm, above the noise of measured
    /// profiles' splines, below any real gap between tread and flange contact.
    pub min_prominence_m: f64,
    /// Roll search interval ±max (rad).
    pub max_roll_rad: f64,
}

impl Default for GeometryOptions {
    fn default() -> Self {
        Self {
            wheel_spacing_m: 5e-5,
            rail_spacing_m: 1e-5,
            max_separation_m: 1e-4,
            min_prominence_m: 1e-6,
            max_roll_rad: 0.1,
        }
    }
}

/// One contact point of a wheel on its rail.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct ContactPoint {
    /// Lateral coordinate on the wheel profile (m, wheel profile frame).
    pub wheel_y: f64,
    /// Height on the wheel profile (m, wheel profile frame).
    pub wheel_z: f64,
    /// Arc length on the wheel profile (m).
    pub wheel_s: f64,
    /// Lateral coordinate on the rail profile (m, rail profile frame).
    pub rail_y: f64,
    /// Height on the rail profile (m).
    pub rail_z: f64,
    /// Arc length on the rail profile (m).
    pub rail_s: f64,
    /// Contact angle (rad) of the rail normal from the vertical, positive towards the track
    /// centre (flange contact ≈ +1.2 rad on either wheel).
    pub contact_angle: f64,
    /// Rolling radius of the wheel at the point (m).
    pub rolling_radius: f64,
    /// Principal relative curvatures (1/m).
    pub curvature: RelativeCurvature,
    /// Rigid vertical separation (m): 0 for the point that touches, > 0 for further points.
    pub separation: f64,
    /// Longitudinal position of the point ahead of the axle (m); non-zero only with yaw.
    pub lead: f64,
}

/// The contact points of one wheel, from the field side to the flange.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SideContacts {
    count: usize,
    points: [ContactPoint; MAX_POINTS_PER_WHEEL],
}

impl SideContacts {
    pub fn len(&self) -> usize {
        self.count
    }

    pub fn is_empty(&self) -> bool {
        self.count == 0
    }

    pub fn points(&self) -> &[ContactPoint] {
        &self.points[..self.count]
    }

    /// The point with the smallest separation (the one that touches).
    pub fn primary(&self) -> &ContactPoint {
        self.points()
            .iter()
            .min_by(|a, b| a.separation.total_cmp(&b.separation))
            .unwrap_or(&self.points[0])
    }

    pub(crate) fn from_slice(points: &[ContactPoint]) -> Self {
        let mut out = Self::default();
        for p in points.iter().take(MAX_POINTS_PER_WHEEL) {
            out.points[out.count] = *p;
            out.count += 1;
        }
        out
    }
}

/// The contact state of the wheelset at one lateral shift.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WheelsetContact {
    /// Lateral shift of the wheelset, positive to the left (m).
    pub shift: f64,
    /// Yaw (rad).
    pub yaw: f64,
    /// Roll (rad), positive lifting the left wheel.
    pub roll: f64,
    /// Height of the wheelset centre above the rail-top level (m).
    pub centre_height: f64,
    /// Rolling-radius difference r_left − r_right of the touching points (m).
    pub delta_r: f64,
    /// Left and right wheel, indexed by [`Side::index`].
    pub sides: [SideContacts; 2],
}

impl WheelsetContact {
    pub fn side(&self, side: Side) -> &SideContacts {
        &self.sides[side.index()]
    }
}

/// A wheel sample on its contact trace line, in the yawed (unrolled) wheelset frame.
#[derive(Debug, Clone, Copy)]
struct WheelSample {
    /// Track-frame lateral Y and height Z relative to the wheelset centre (m).
    y: f64,
    z: f64,
    /// Lead X (m).
    x: f64,
}

/// Precomputed data of one side.
#[derive(Debug, Clone)]
struct SideGeometry {
    side: Side,
    wheel: Profile,
    rail: Profile,
    /// Wheel samples and their arc length s_k = s0 + k·ds on the wheel profile.
    samples: Vec<WheelSample>,
    /// Arc length of each sample (m); samples with no trace point (|sin θ| > 1) are absent.
    sample_s: Vec<f64>,
    /// Rail envelope on the grid u_i = u0 + i·du: height and arc length (NaN where no rail).
    rail_u0: f64,
    rail_du: f64,
    rail_inv_du: f64,
    rail_z: Vec<f64>,
    rail_s: Vec<f64>,
    /// Lateral offset of the rail profile origin from the track centre (m).
    rail_offset: f64,
}

/// The contact geometry of a wheel/rail pair on both sides, precomputed for one yaw angle.
#[derive(Debug, Clone)]
pub struct ContactGeometry {
    params: GeometryParams,
    options: GeometryOptions,
    yaw: f64,
    sides: [SideGeometry; 2],
}

/// Gap minimum of one side at one pose.
#[derive(Debug, Clone, Copy)]
struct GapMinimum {
    gap: f64,
}

impl ContactGeometry {
    /// The same wheel and rail profile on both sides (mirrored by the side frames).
    pub fn symmetric(
        wheel: &Profile,
        rail: &Profile,
        params: GeometryParams,
        yaw: f64,
        options: GeometryOptions,
    ) -> Result<Self, ContactError> {
        Self::new([wheel, wheel], [rail, rail], params, yaw, options)
    }

    /// Left and right wheel and rail profiles (indexed by [`Side::index`]), each in its own
    /// profile frame.
    pub fn new(
        wheels: [&Profile; 2],
        rails: [&Profile; 2],
        params: GeometryParams,
        yaw: f64,
        options: GeometryOptions,
    ) -> Result<Self, ContactError> {
        params.validate()?;
        in_range("wheelset yaw (rad)", yaw, -0.2, 0.2)?;
        positive("wheel sample spacing (m)", options.wheel_spacing_m)?;
        positive("rail grid spacing (m)", options.rail_spacing_m)?;
        positive("maximum roll (rad)", options.max_roll_rad)?;
        finite("maximum separation (m)", options.max_separation_m)?;
        finite("minimum prominence (m)", options.min_prominence_m)?;
        let build = |side: Side| -> Result<SideGeometry, ContactError> {
            let i = side.index();
            SideGeometry::new(side, wheels[i], rails[i], &params, yaw, &options)
        };
        Ok(Self {
            sides: [build(Side::Left)?, build(Side::Right)?],
            params,
            options,
            yaw,
        })
    }

    pub fn params(&self) -> &GeometryParams {
        &self.params
    }

    pub fn options(&self) -> &GeometryOptions {
        &self.options
    }

    pub fn yaw(&self) -> f64 {
        self.yaw
    }

    /// Wheel profile of a side.
    pub fn wheel(&self, side: Side) -> &Profile {
        &self.sides[side.index()].wheel
    }

    /// Rail profile of a side.
    pub fn rail(&self, side: Side) -> &Profile {
        &self.sides[side.index()].rail
    }

    /// Lateral position of a side's rail profile origin from the track centre (m).
    pub fn rail_offset(&self, side: Side) -> f64 {
        self.sides[side.index()].rail_offset
    }

    /// Solves the contact at lateral shift `shift` (m, to the left), starting the roll search
    /// at `roll_guess` (rad; the previous shift's roll when tabulating).
    pub fn solve(&self, shift: f64, roll_guess: f64) -> Result<WheelsetContact, ContactError> {
        finite("lateral shift (m)", shift)?;
        let roll = self.solve_roll(shift, roll_guess)?;
        let left = self.sides[0]
            .minimum(shift, roll, 0.0)
            .ok_or(self.no_overlap(Side::Left, shift))?;
        let centre_height = -left.gap;
        let mut sides = [SideContacts::default(); 2];
        for side in Side::BOTH {
            sides[side.index()] = self.sides[side.index()].contacts(
                shift,
                roll,
                centre_height,
                &self.params,
                &self.options,
            );
            if sides[side.index()].is_empty() {
                return Err(self.no_overlap(side, shift));
            }
        }
        let delta_r = sides[0].primary().rolling_radius - sides[1].primary().rolling_radius;
        Ok(WheelsetContact {
            shift,
            yaw: self.yaw,
            roll,
            centre_height,
            delta_r,
            sides,
        })
    }

    fn no_overlap(&self, side: Side, shift: f64) -> ContactError {
        ContactError::NoOverlap {
            side,
            shift_mm: shift * 1e3,
        }
    }

    /// D(φ) = min gap_left − min gap_right at Z_c = 0.
    fn gap_difference(&self, shift: f64, roll: f64) -> Result<f64, ContactError> {
        let left = self.sides[0]
            .minimum(shift, roll, 0.0)
            .ok_or(self.no_overlap(Side::Left, shift))?;
        let right = self.sides[1]
            .minimum(shift, roll, 0.0)
            .ok_or(self.no_overlap(Side::Right, shift))?;
        Ok(left.gap - right.gap)
    }

    /// Root of D(φ) by a secant iteration kept inside a bracket (bisection when it leaves it).
    fn solve_roll(&self, shift: f64, guess: f64) -> Result<f64, ContactError> {
        let max = self.options.max_roll_rad;
        let not_found = ContactError::RollNotFound {
            shift_mm: shift * 1e3,
            max_roll_rad: max,
        };
        // dD/dφ ≈ distance between the two contact points (≈ 1.5 m): the first secant step.
        let slope_guess = 2.0 * self.params.wheel_datum_offset();
        let (mut lo, mut hi) = (-max, max);
        let mut x0 = guess.clamp(-max, max);
        let evaluate = |roll: f64| self.gap_difference(shift, roll);
        let mut f0 = evaluate(x0)?;
        let mut x1 = (x0 - f0 / slope_guess).clamp(-max, max);
        let mut f1 = evaluate(x1)?;
        let mut bracketed = false;
        for _ in 0..80 {
            for (x, f) in [(x0, f0), (x1, f1)] {
                if f < 0.0 {
                    lo = lo.max(x);
                } else {
                    hi = hi.min(x);
                }
            }
            if !bracketed {
                bracketed = (f0 < 0.0) != (f1 < 0.0);
            }
            // 1e-11 m of gap difference: far below the profiles' precision; the roll follows to
            // ~1e-11 rad.
            if f1.abs() < 1e-11 {
                return Ok(x1);
            }
            let mut x2 = if f1 != f0 {
                x1 - f1 * (x1 - x0) / (f1 - f0)
            } else {
                x1 - f1 / slope_guess
            };
            if !(x2 > lo && x2 < hi) {
                x2 = 0.5 * (lo + hi);
            }
            if (x2 - x1).abs() < 1e-14 {
                return Ok(x2);
            }
            (x0, f0) = (x1, f1);
            x1 = x2;
            f1 = evaluate(x1)?;
            if hi - lo < 1e-14 {
                return Ok(x1);
            }
        }
        if bracketed && f1.abs() < 1e-9 {
            return Ok(x1);
        }
        Err(not_found)
    }

    /// The vertical gap between wheel and rail across a side at a solved pose: for every wheel
    /// sample under which there is rail, (rail-frame lateral u, gap) in metres, appended to
    /// `out` (cleared first). For plots and diagnostics.
    pub fn gap_profile(&self, contact: &WheelsetContact, side: Side, out: &mut Vec<(f64, f64)>) {
        out.clear();
        let g = &self.sides[side.index()];
        g.for_each_gap(
            contact.shift,
            contact.roll,
            contact.centre_height,
            |_, u, gap| out.push((u, gap)),
        );
    }

    /// The undeformed separation across a contact point, normal to its contact plane, sampled
    /// at `count` points uniformly over ±`half_width` along the contact plane, for the
    /// Kik–Piotrowski model: lateral positions, gaps (m) and the rolling-direction radius
    /// r/cos γ_w (m) at each sample. Samples where either surface is missing get a large gap.
    pub fn local_separation(
        &self,
        contact: &WheelsetContact,
        side: Side,
        point: &ContactPoint,
        half_width: f64,
        count: usize,
        out: &mut LocalSeparation,
    ) {
        self.sides[side.index()].local_separation(contact, point, half_width, count.max(3), out);
    }
}

/// Samples of [`ContactGeometry::local_separation`].
#[derive(Debug, Clone, Default, PartialEq)]
pub struct LocalSeparation {
    pub y: Vec<f64>,
    pub gap: Vec<f64>,
    pub radius_x: Vec<f64>,
}

/// Stride of the coarse pass of the gap minimum search (samples): 4, i.e. 0.2 mm of wheel arc
/// at the default spacing.
const COARSE_STRIDE: usize = 4;
/// How far the gap can dip between two coarse samples below their chord (m): the gap's second
/// derivative along the wheel arc is bounded by the relative curvature in the vertical
/// direction, ≤ 77 1/m (R13 gauge corner) × (1 + 3.7²)^{3/2} ≈ 4500 1/m up to 75° of contact
/// angle, times cos² of the wheel slope (≤ 0.12 there), i.e. ≈ 550 1/m; over a stride of
/// 0.2 mm the dip is ≤ 550·(2e-4)²/8 ≈ 3e-6 m. 2e-5 m leaves a factor of 7; the fine pass
/// then finds the exact minimum of the samples.
const COARSE_MARGIN_M: f64 = 2e-5;

/// Gap given to [`LocalSeparation`] samples where a surface is missing (m): far outside any
/// interpenetration.
const MISSING_GAP_M: f64 = 1.0;

impl SideGeometry {
    fn new(
        side: Side,
        wheel: &Profile,
        rail: &Profile,
        params: &GeometryParams,
        yaw: f64,
        options: &GeometryOptions,
    ) -> Result<Self, ContactError> {
        if wheel.kind() != ProfileKind::Wheel {
            return Err(ContactError::WrongKind {
                expected: ProfileKind::Wheel,
                found: wheel.kind(),
            });
        }
        if rail.kind() != ProfileKind::Rail {
            return Err(ContactError::WrongKind {
                expected: ProfileKind::Rail,
                found: rail.kind(),
            });
        }
        let rail_offset = 0.5 * params.gauge_m - gauge_point_y(rail, params.gauge_depth_m)?;
        let (rail_u0, rail_du, rail_z, rail_s) = rail_envelope(rail, options.rail_spacing_m);
        let (samples, sample_s) = wheel_trace(side, wheel, params, yaw, options.wheel_spacing_m);
        Ok(Self {
            side,
            wheel: wheel.clone(),
            rail: rail.clone(),
            samples,
            sample_s,
            rail_u0,
            rail_du,
            rail_inv_du: 1.0 / rail_du,
            rail_z,
            rail_s,
            rail_offset,
        })
    }

    /// Rail envelope height and arc length at lateral u (linear on the grid); None off the rail.
    #[inline]
    fn rail_at(&self, u: f64) -> Option<(f64, f64)> {
        let t = (u - self.rail_u0) * self.rail_inv_du;
        if t.is_nan() || t < 0.0 {
            return None;
        }
        let i = t as usize;
        if i + 1 >= self.rail_z.len() {
            return None;
        }
        let f = t - i as f64;
        let (z0, z1) = (self.rail_z[i], self.rail_z[i + 1]);
        if z0.is_nan() || z1.is_nan() {
            return None;
        }
        Some((
            z0 + f * (z1 - z0),
            self.rail_s[i] + f * (self.rail_s[i + 1] - self.rail_s[i]),
        ))
    }

    /// Side-frame lateral u and height z of wheel sample `w` at a pose.
    #[inline]
    fn place(
        &self,
        w: &WheelSample,
        shift: f64,
        roll_sin: f64,
        roll_cos: f64,
        centre_height: f64,
    ) -> (f64, f64) {
        let sigma = self.side.sign();
        let y_track = shift + roll_cos * w.y - roll_sin * w.z;
        let z = centre_height + roll_sin * w.y + roll_cos * w.z;
        (sigma * y_track - self.rail_offset, z)
    }

    /// Calls `f(k, u, gap)` for every wheel sample with rail under it.
    fn for_each_gap(
        &self,
        shift: f64,
        roll: f64,
        centre_height: f64,
        mut f: impl FnMut(usize, f64, f64),
    ) {
        let (roll_sin, roll_cos) = roll.sin_cos();
        for (k, w) in self.samples.iter().enumerate() {
            let (u, z) = self.place(w, shift, roll_sin, roll_cos, centre_height);
            if let Some((zr, _)) = self.rail_at(u) {
                f(k, u, z - zr);
            }
        }
    }

    /// Sample windows `[start, end)` that contain every sample whose gap is within `margin` of
    /// the smallest gap at a pose — coarse to fine and exact: a pass over every
    /// [`COARSE_STRIDE`]-th sample finds the coarse minimum g_c; between two coarse samples the
    /// gap cannot dip more than [`COARSE_MARGIN_M`] below their chord (constant docs), so only
    /// the strides next to coarse samples within `margin` + that dip of g_c (and those at the
    /// rail's edges) are kept. Allocates the coarse buffer and the windows: this runs when
    /// tables are built, not in the per-step hot path.
    fn near_windows(
        &self,
        shift: f64,
        roll: f64,
        centre_height: f64,
        margin: f64,
    ) -> Vec<(usize, usize)> {
        let (roll_sin, roll_cos) = roll.sin_cos();
        let n = self.samples.len();
        let coarse: Vec<f64> = (0..n)
            .step_by(COARSE_STRIDE)
            .map(|k| {
                let (u, z) = self.place(&self.samples[k], shift, roll_sin, roll_cos, centre_height);
                self.rail_at(u).map_or(f64::NAN, |(zr, _)| z - zr)
            })
            .collect();
        let coarse_min = coarse
            .iter()
            .copied()
            .filter(|g| !g.is_nan())
            .fold(f64::INFINITY, f64::min);
        let threshold = coarse_min + margin + COARSE_MARGIN_M;
        let on_rail = |c: usize| coarse.get(c).is_some_and(|g| !g.is_nan());
        let mut windows: Vec<(usize, usize)> = Vec::new();
        for (c, &g) in coarse.iter().enumerate() {
            let (before, after) = (c > 0 && on_rail(c - 1), on_rail(c + 1));
            // Near the minimum, or at an edge of the rail (which may begin between samples).
            let near = if g.is_nan() {
                before || after
            } else {
                g <= threshold || !before || !after
            };
            if !near {
                continue;
            }
            let k = c * COARSE_STRIDE;
            let (start, end) = (
                k.saturating_sub(COARSE_STRIDE),
                (k + COARSE_STRIDE + 1).min(n),
            );
            match windows.last_mut() {
                Some(last) if start <= last.1 => last.1 = last.1.max(end),
                _ => windows.push((start, end)),
            }
        }
        windows
    }

    /// Smallest gap at a pose, refined by a parabola through its neighbours.
    fn minimum(&self, shift: f64, roll: f64, centre_height: f64) -> Option<GapMinimum> {
        let (roll_sin, roll_cos) = roll.sin_cos();
        let gap_of = |k: usize| -> Option<f64> {
            let (u, z) = self.place(&self.samples[k], shift, roll_sin, roll_cos, centre_height);
            self.rail_at(u).map(|(zr, _)| z - zr)
        };
        let n = self.samples.len();
        let mut best = (usize::MAX, f64::INFINITY);
        for (start, end) in self.near_windows(shift, roll, centre_height, 0.0) {
            for j in start..end {
                if let Some(gap) = gap_of(j) {
                    if gap < best.1 {
                        best = (j, gap);
                    }
                }
            }
        }
        if best.0 == usize::MAX {
            return None;
        }
        let k = best.0;
        let refined = if k > 0 && k + 1 < n {
            match (gap_of(k - 1), gap_of(k + 1)) {
                (Some(gm), Some(gp)) => parabola_vertex(gm, best.1, gp).1,
                _ => best.1,
            }
        } else {
            best.1
        };
        Some(GapMinimum { gap: refined })
    }

    /// All contact points at a solved pose. Only the samples within `max_separation` of the
    /// smallest gap are visited; windows are separated in the gap list by an infinitely high
    /// sentinel, which stands for the ridge (higher than any accepted minimum plus the
    /// prominence, by the window construction) between them.
    fn contacts(
        &self,
        shift: f64,
        roll: f64,
        centre_height: f64,
        params: &GeometryParams,
        options: &GeometryOptions,
    ) -> SideContacts {
        let (roll_sin, roll_cos) = roll.sin_cos();
        let mut gaps: Vec<(usize, f64, f64)> = Vec::new();
        for (start, end) in self.near_windows(shift, roll, centre_height, options.max_separation_m)
        {
            if !gaps.is_empty() {
                gaps.push((usize::MAX, f64::NAN, f64::INFINITY));
            }
            for k in start..end {
                let (u, z) = self.place(&self.samples[k], shift, roll_sin, roll_cos, centre_height);
                if let Some((zr, _)) = self.rail_at(u) {
                    gaps.push((k, u, z - zr));
                }
            }
        }
        let candidates = accepted_minima(&gaps, options);
        let mut points: Vec<ContactPoint> = candidates
            .iter()
            .filter_map(|&i| self.refine(&gaps, i, shift, roll, centre_height, params))
            .collect();
        // Field side first (largest wheel y), as CONTACT orders patches.
        points.sort_by(|a, b| b.wheel_y.total_cmp(&a.wheel_y));
        let floor = points
            .iter()
            .map(|p| p.separation)
            .fold(f64::INFINITY, f64::min);
        for p in &mut points {
            p.separation = (p.separation - floor).max(0.0);
        }
        SideContacts::from_slice(&points)
    }

    /// Contact point at the gap minimum `gaps[i]`, refined by a parabola in the sample index.
    fn refine(
        &self,
        gaps: &[(usize, f64, f64)],
        i: usize,
        shift: f64,
        roll: f64,
        centre_height: f64,
        params: &GeometryParams,
    ) -> Option<ContactPoint> {
        let (k, _, g) = gaps[i];
        let neighbours = i > 0
            && i + 1 < gaps.len()
            && gaps[i - 1].0.wrapping_add(1) == k
            && gaps[i + 1].0 == k + 1;
        let (offset, gap) = if neighbours {
            parabola_vertex(gaps[i - 1].2, g, gaps[i + 1].2)
        } else {
            (0.0, g)
        };
        // Wheel arc length at the refined position (samples are uniform in s).
        let ds = if k + 1 < self.sample_s.len() {
            self.sample_s[k + 1] - self.sample_s[k]
        } else if k > 0 {
            self.sample_s[k] - self.sample_s[k - 1]
        } else {
            0.0
        };
        let wheel_s = self.sample_s[k] + offset * ds;
        let wheel_point = self.wheel.point_at(wheel_s);
        let wheel_normal = self.wheel.normal_at(wheel_s);
        let (roll_sin, roll_cos) = roll.sin_cos();
        let sample = self.sample_at(k, offset);
        let (u, _) = self.place(&sample, shift, roll_sin, roll_cos, centre_height);
        let (_, rail_s) = self.rail_at(u)?;
        let rail_point = self.rail.point_at(rail_s);
        let rail_normal = self.rail.normal_at(rail_s);
        let rolling_radius = params.nominal_radius_m - wheel_point.y;
        let wheel_slope_cos = (-wheel_normal.y).clamp(0.0, 1.0);
        let curvature = RelativeCurvature {
            rolling: wheel_slope_cos / rolling_radius,
            lateral: self.wheel.curvature_at(wheel_s) + self.rail.curvature_at(rail_s),
        };
        Some(ContactPoint {
            wheel_y: wheel_point.x,
            wheel_z: wheel_point.y,
            wheel_s,
            rail_y: u,
            rail_z: rail_point.y,
            rail_s,
            contact_angle: (-rail_normal.x).atan2(rail_normal.y),
            rolling_radius,
            curvature,
            separation: gap,
            lead: sample.x,
        })
    }

    /// Sample k moved by `offset` (−0.5…0.5) samples, linearly.
    fn sample_at(&self, k: usize, offset: f64) -> WheelSample {
        let w = self.samples[k];
        let other = if offset >= 0.0 {
            k + 1
        } else {
            k.wrapping_sub(1)
        };
        match self.samples.get(other) {
            Some(o) => {
                let t = offset.abs();
                WheelSample {
                    y: w.y + t * (o.y - w.y),
                    z: w.z + t * (o.z - w.z),
                    x: w.x + t * (o.x - w.x),
                }
            }
            None => w,
        }
    }

    fn local_separation(
        &self,
        contact: &WheelsetContact,
        point: &ContactPoint,
        half_width: f64,
        count: usize,
        out: &mut LocalSeparation,
    ) {
        let gamma = point.contact_angle;
        let tangent = Vector2::new(gamma.cos(), gamma.sin());
        let normal = Vector2::new(-gamma.sin(), gamma.cos());
        let origin = Vector2::new(point.rail_y, point.rail_z);
        let to_local = |p: Vector2<f64>| {
            let d = p - origin;
            (d.dot(&tangent), d.dot(&normal))
        };
        let h = 2.0 * half_width / (count - 1) as f64;
        out.y.clear();
        out.y.extend((0..count).map(|k| -half_width + h * k as f64));
        let mut rail_top = vec![f64::NEG_INFINITY; count];
        let mut wheel_bottom = vec![f64::INFINITY; count];
        let mut radius = vec![point.rolling_radius; count];
        // Rail: the envelope grid as a polyline.
        let mut prev: Option<(f64, f64)> = None;
        for (i, &z) in self.rail_z.iter().enumerate() {
            if z.is_nan() {
                prev = None;
                continue;
            }
            let p = to_local(Vector2::new(self.rail_u0 + self.rail_du * i as f64, z));
            if let Some(q) = prev {
                rasterise_segment(q, p, -half_width, h, &mut rail_top, None, f64::max);
            }
            prev = Some(p);
        }
        // Wheel: the placed trace samples.
        let (roll_sin, roll_cos) = contact.roll.sin_cos();
        let mut prev: Option<((f64, f64), f64)> = None;
        for (k, w) in self.samples.iter().enumerate() {
            let (u, z) = self.place(w, contact.shift, roll_sin, roll_cos, contact.centre_height);
            let p = to_local(Vector2::new(u, z));
            let s = self.sample_s[k];
            let n = self.wheel.normal_at(s);
            let r = contact_radius_x(self.wheel.point_at(s).y, n, contact_nominal_radius(point));
            if let Some((q, rq)) = prev {
                rasterise_segment(
                    q,
                    p,
                    -half_width,
                    h,
                    &mut wheel_bottom,
                    Some((rq, r, &mut radius)),
                    f64::min,
                );
            }
            prev = Some((p, r));
        }
        out.gap.clear();
        out.gap
            .extend(wheel_bottom.iter().zip(&rail_top).map(|(&w, &r)| {
                if w.is_finite() && r.is_finite() {
                    w - r
                } else {
                    MISSING_GAP_M
                }
            }));
        out.radius_x.clear();
        out.radius_x.extend(radius);
    }
}

/// Nominal radius r0 recovered from a contact point (r = r0 − z_w).
fn contact_nominal_radius(point: &ContactPoint) -> f64 {
    point.rolling_radius + point.wheel_z
}

/// Rolling-direction radius r/cos γ_w of the wheel at height z with outward normal n.
fn contact_radius_x(z: f64, normal: Vector2<f64>, r0: f64) -> f64 {
    let r = r0 - z;
    let cos = (-normal.y).clamp(0.05, 1.0);
    r / cos
}

/// Writes the segment p→q onto the grid y_k = y0 + k·h, combining with `pick` (max for an
/// upper envelope, min for a lower one); optionally interpolates an attribute into `attr`
/// where the segment wins.
fn rasterise_segment(
    p: (f64, f64),
    q: (f64, f64),
    y0: f64,
    h: f64,
    grid: &mut [f64],
    attr: Option<(f64, f64, &mut Vec<f64>)>,
    pick: fn(f64, f64) -> f64,
) {
    let (a, b) = if p.0 <= q.0 { (p, q) } else { (q, p) };
    let first = ((a.0 - y0) / h).ceil().max(0.0) as usize;
    let last = ((b.0 - y0) / h).floor();
    if last < 0.0 || b.0 <= a.0 {
        return;
    }
    let last = (last as usize).min(grid.len().saturating_sub(1));
    let mut attr = attr;
    for k in first..=last {
        let y = y0 + h * k as f64;
        let t = (y - a.0) / (b.0 - a.0);
        let z = a.1 + t * (b.1 - a.1);
        let chosen = pick(grid[k], z);
        if chosen == z && chosen != grid[k] {
            grid[k] = z;
            if let Some((ra, rb, out)) = attr.as_mut() {
                let (r0, r1) = if p.0 <= q.0 { (*ra, *rb) } else { (*rb, *ra) };
                out[k] = r0 + t * (r1 - r0);
            }
        }
    }
}

/// Vertex of the parabola through (−1, a), (0, b), (1, c): (offset clamped to ±0.5, value).
fn parabola_vertex(a: f64, b: f64, c: f64) -> (f64, f64) {
    let curvature = a - 2.0 * b + c;
    if curvature <= 0.0 {
        return (0.0, b);
    }
    let offset = (0.5 * (a - c) / curvature).clamp(-0.5, 0.5);
    (offset, b - 0.25 * (a - c) * offset)
}

/// Indices into `gaps` of the accepted local minima (see the module docs).
fn accepted_minima(gaps: &[(usize, f64, f64)], options: &GeometryOptions) -> Vec<usize> {
    let n = gaps.len();
    if n == 0 {
        return Vec::new();
    }
    let floor = gaps.iter().map(|g| g.2).fold(f64::INFINITY, f64::min);
    let mut minima: Vec<usize> = (0..n)
        .filter(|&i| {
            let g = gaps[i].2;
            let left =
                i == 0 || gaps[i - 1].2 > g || (gaps[i - 1].2 == g && i > 1 && gaps[i - 2].2 > g);
            let right = i + 1 == n || gaps[i + 1].2 >= g;
            left && right && g <= floor + options.max_separation_m
        })
        .collect();
    minima.sort_by(|&a, &b| gaps[a].2.total_cmp(&gaps[b].2));
    let mut accepted: Vec<usize> = Vec::new();
    for i in minima {
        let distinct = accepted.iter().all(|&j| {
            let (lo, hi) = (i.min(j), i.max(j));
            let ridge = gaps[lo..=hi]
                .iter()
                .map(|g| g.2)
                .fold(f64::NEG_INFINITY, f64::max);
            ridge >= gaps[i].2.max(gaps[j].2) + options.min_prominence_m
        });
        if distinct {
            accepted.push(i);
            if accepted.len() == MAX_POINTS_PER_WHEEL {
                break;
            }
        }
    }
    accepted
}

/// Lateral coordinate of the gauge point: the most gauge-side crossing of the head `depth`
/// below its highest point.
pub fn gauge_point_y(rail: &Profile, depth: f64) -> Result<f64, ContactError> {
    let top = rail.points()[rail.extreme_point_index()].z_m();
    rail.crossings_at_z(top - depth)
        .into_iter()
        .map(|s| rail.point_at(s).x)
        .reduce(f64::min)
        .ok_or(ContactError::NoGaugePoint {
            depth_mm: depth * 1e3,
        })
}

/// Rail upper envelope on a uniform lateral grid: (u0, du, heights, arc lengths).
fn rail_envelope(rail: &Profile, du: f64) -> (f64, f64, Vec<f64>, Vec<f64>) {
    let length = rail.total_length();
    // Spline samples every du of arc length: chord error < κ du²/8 ≈ 1e-9 m on R13.
    let n = ((length / du).ceil() as usize).max(2);
    let pts: Vec<(Vector2<f64>, f64)> = (0..=n)
        .map(|k| {
            let s = length * k as f64 / n as f64;
            (rail.point_at(s), s)
        })
        .collect();
    let (lo, hi) = pts
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), (p, _)| {
            (lo.min(p.x), hi.max(p.x))
        });
    let u0 = (lo / du).ceil() * du;
    let cells = (((hi - u0) / du).floor() as usize) + 1;
    let mut z = vec![f64::NEG_INFINITY; cells];
    let mut s = vec![f64::NAN; cells];
    for w in pts.windows(2) {
        let ((p, sp), (q, sq)) = (w[0], w[1]);
        let (a, b, sa, sb) = if p.x <= q.x {
            (p, q, sp, sq)
        } else {
            (q, p, sq, sp)
        };
        if b.x <= a.x {
            continue;
        }
        let first = ((a.x - u0) / du).ceil().max(0.0) as usize;
        let last = ((b.x - u0) / du).floor();
        if last < 0.0 {
            continue;
        }
        for i in first..=(last as usize).min(cells - 1) {
            let u = u0 + du * i as f64;
            let t = (u - a.x) / (b.x - a.x);
            let zi = a.y + t * (b.y - a.y);
            if zi > z[i] {
                z[i] = zi;
                s[i] = sa + t * (sb - sa);
            }
        }
    }
    for v in &mut z {
        if !v.is_finite() {
            *v = f64::NAN;
        }
    }
    (u0, du, z, s)
}

/// Wheel samples on the contact trace line (see the module docs) at arc spacing `ds`.
fn wheel_trace(
    side: Side,
    wheel: &Profile,
    params: &GeometryParams,
    yaw: f64,
    ds: f64,
) -> (Vec<WheelSample>, Vec<f64>) {
    let sigma = side.sign();
    let (yaw_sin, yaw_cos) = yaw.sin_cos();
    let yaw_tan = yaw.tan();
    let e_w = params.wheel_datum_offset();
    let length = wheel.total_length();
    let n = ((length / ds).ceil() as usize).max(2);
    let mut samples = Vec::with_capacity(n + 1);
    let mut arc = Vec::with_capacity(n + 1);
    for k in 0..=n {
        let s = length * k as f64 / n as f64;
        let p = wheel.point_at(s);
        let normal = wheel.normal_at(s);
        let r = params.nominal_radius_m - p.y;
        // Only surface facing down can touch a rail below.
        if normal.y >= 0.0 {
            continue;
        }
        let sin_theta = sigma * (normal.x / -normal.y) * yaw_tan;
        if sin_theta.abs() >= 1.0 {
            continue;
        }
        let cos_theta = (1.0 - sin_theta * sin_theta).sqrt();
        let y_axle = sigma * (e_w + p.x);
        let x_axle = r * sin_theta;
        samples.push(WheelSample {
            x: yaw_cos * x_axle - yaw_sin * y_axle,
            y: yaw_sin * x_axle + yaw_cos * y_axle,
            z: -r * cos_theta,
        });
        arc.push(s);
    }
    (samples, arc)
}
