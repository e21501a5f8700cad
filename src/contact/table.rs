//! Contact tables: the rigid contact geometry of a wheel/rail pair precomputed over a range of
//! lateral shifts (default ±12 mm at 0.1 mm) and interpolated, as multibody codes do; the
//! rolling-radius difference Δr(y), contact angles, roll; and the equivalent conicity
//! (EN 15302) from Δr.
//!
//! * **Key**: [`ContactTableKey`] names everything a table depends on — a content fingerprint
//!   of each of the four profiles, the track/wheelset parameters, the yaw, the shift grid and
//!   the search settings — rounded to integers (nm, nrad) so that it is `Hash + Eq`; the
//!   planner caches tables by it.
//! * **Interpolation**: linear between the two nodes around y for Δr, roll and centre height
//!   (continuous functions, with kinks where contact jumps). Contact points are interpolated
//!   field by field when both nodes have the same number of points on that wheel and each pair
//!   lies within [`JUMP_DISTANCE_M`] on the wheel; otherwise (a contact jump between the nodes)
//!   the nearer node's points are returned unchanged, so a jump moves by at most half a step.
//! * **Conicity** (harmonic linearisation, the describing function of Δr; REFERENCE Part 2 §4.3):
//!   tan γe(ŷ) = (1/(2πŷ))∫₀^{2π} Δr(ŷ sin θ) sin θ dθ, which gives γ exactly for a cone
//!   (Δr = 2 tan γ · y). Evaluated by a 720-point midpoint rule in θ on the table's Δr.
//!   REFERENCE Part 2 §4.3 shows it agrees with the Annex-B integration to ~0.001 on benchmark
//!   data; [`ContactTable::equivalent_conicity_annex_b`] computes the Annex-B value too.
//!
//! Sign: Δr = r_left − r_right, positive for a shift to the left (y > 0) on coned wheels.

use std::hash::{Hash, Hasher};

use super::error::{finite, positive, ContactError, Side};
use super::geometry::{
    ContactGeometry, ContactPoint, SideContacts, WheelsetContact, MAX_POINTS_PER_WHEEL,
};
use super::hertz::RelativeCurvature;
use crate::profile::standard::RailInclination;
use crate::profile::{Profile, ProfilePoint};

/// Two points on the same wheel at neighbouring nodes farther apart than this on the wheel
/// profile (m) are different contacts (a jump), not the same point moving: 1 mm is 10 table
/// steps of smooth motion at the steepest tread gradients seen on S1002 (≈ 0.3 mm/step near
/// the flange root).
pub const JUMP_DISTANCE_M: f64 = 1e-3;
/// θ points of the conicity quadrature.
const CONICITY_POINTS: usize = 720;

/// Fingerprint of a profile's content (kind and every point's bits).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct ProfileId(pub u64);

impl ProfileId {
    /// Hash of the kind and points (SipHash with fixed keys: stable within a build).
    pub fn of(profile: &Profile) -> Self {
        let mut h = std::collections::hash_map::DefaultHasher::new();
        profile.kind().hash(&mut h);
        for p in profile.points() {
            p.y_m().to_bits().hash(&mut h);
            p.z_m().to_bits().hash(&mut h);
        }
        ProfileId(h.finish())
    }
}

/// Lateral shifts of a table (m): `from` to `to` inclusive in steps of `step`.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ShiftRange {
    pub from_m: f64,
    pub to_m: f64,
    pub step_m: f64,
}

impl Default for ShiftRange {
    /// ±12 mm at 0.1 mm (issue 3).
    fn default() -> Self {
        Self {
            from_m: -0.012,
            to_m: 0.012,
            step_m: 1e-4,
        }
    }
}

impl ShiftRange {
    pub fn validate(&self) -> Result<usize, ContactError> {
        finite("table start shift (m)", self.from_m)?;
        finite("table end shift (m)", self.to_m)?;
        positive("table shift step (m)", self.step_m)?;
        positive("table shift span (m)", self.to_m - self.from_m)?;
        let nodes = ((self.to_m - self.from_m) / self.step_m).round() as usize + 1;
        if nodes > 1_000_000 {
            return Err(ContactError::OutOfRange {
                what: "table nodes",
                value: nodes as f64,
                min: 2.0,
                max: 1e6,
            });
        }
        Ok(nodes.max(2))
    }
}

/// Everything a contact table depends on, as integers.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct ContactTableKey {
    pub wheels: [ProfileId; 2],
    pub rails: [ProfileId; 2],
    pub gauge_nm: i64,
    pub gauge_depth_nm: i64,
    pub flange_back_nm: i64,
    pub nominal_radius_nm: i64,
    pub rail_inclination: RailInclination,
    pub yaw_nrad: i64,
    pub from_nm: i64,
    pub to_nm: i64,
    pub step_nm: i64,
    /// Bits of the search settings (wheel and rail spacing, separation, prominence, roll).
    pub options_bits: [u64; 5],
}

fn nano(v: f64) -> i64 {
    (v * 1e9).round() as i64
}

impl ContactTableKey {
    /// The key of the mirror-image wheelset: wheels and rails swapped side for side, the yaw
    /// and the shift range negated.
    pub fn mirrored(&self) -> Self {
        let mut out = *self;
        out.wheels.swap(0, 1);
        out.rails.swap(0, 1);
        out.yaw_nrad = -self.yaw_nrad;
        out.from_nm = -self.to_nm;
        out.to_nm = -self.from_nm;
        out
    }

    pub fn new(geometry: &ContactGeometry, range: &ShiftRange) -> Self {
        let p = geometry.params();
        let o = geometry.options();
        Self {
            wheels: Side::BOTH.map(|s| ProfileId::of(geometry.wheel(s))),
            rails: Side::BOTH.map(|s| ProfileId::of(geometry.rail(s))),
            gauge_nm: nano(p.gauge_m),
            gauge_depth_nm: nano(p.gauge_depth_m),
            flange_back_nm: nano(p.flange_back_m),
            nominal_radius_nm: nano(p.nominal_radius_m),
            rail_inclination: p.rail_inclination,
            yaw_nrad: nano(geometry.yaw()),
            from_nm: nano(range.from_m),
            to_nm: nano(range.to_m),
            step_nm: nano(range.step_m),
            options_bits: [
                o.wheel_spacing_m.to_bits(),
                o.rail_spacing_m.to_bits(),
                o.max_separation_m.to_bits(),
                o.min_prominence_m.to_bits(),
                o.max_roll_rad.to_bits(),
            ],
        }
    }
}

/// A precomputed contact table.
#[derive(Debug, Clone)]
pub struct ContactTable {
    key: ContactTableKey,
    from: f64,
    step: f64,
    rows: Vec<WheelsetContact>,
}

impl ContactTable {
    /// Solves the geometry at every node of `range`, marching out from the node nearest
    /// y = 0 so that each solve starts from its neighbour's roll. Any failure is an error.
    pub fn build(geometry: &ContactGeometry, range: &ShiftRange) -> Result<Self, ContactError> {
        Self::build_truncated(geometry, range, f64::INFINITY)
    }

    /// As [`ContactTable::build`], but a march that fails at a shift of magnitude at least
    /// `keep_m` (m) ends the table there instead of failing: a worn flange can leave no
    /// two-point equilibrium of the rigid wheelset far out on the flange. The table then
    /// spans the nodes solved before that failure on each side (possibly asymmetric); a
    /// failure closer to the centre than `keep_m` is still an error.
    pub fn build_truncated(
        geometry: &ContactGeometry,
        range: &ShiftRange,
        keep_m: f64,
    ) -> Result<Self, ContactError> {
        let nodes = range.validate()?;
        let step = (range.to_m - range.from_m) / (nodes - 1) as f64;
        let shift = |i: usize| range.from_m + step * i as f64;
        let centre = ((-range.from_m / step).round().max(0.0) as usize).min(nodes - 1);
        let first = geometry.solve(shift(centre), 0.0)?;
        let solve_outward = |indices: &mut dyn Iterator<Item = usize>| {
            let mut solved = Vec::new();
            let mut roll = first.roll;
            for i in indices {
                match geometry.solve(shift(i), roll) {
                    Ok(c) => {
                        roll = c.roll;
                        solved.push(c);
                    }
                    Err(_) if shift(i).abs() >= keep_m => break,
                    Err(e) => return Err(e),
                }
            }
            Ok(solved)
        };
        let upper = solve_outward(&mut (centre + 1..nodes))?;
        let lower = solve_outward(&mut (0..centre).rev())?;
        let from = shift(centre - lower.len());
        let mut rows = lower;
        rows.reverse();
        rows.push(first);
        rows.extend(upper);
        if rows.len() < 2 {
            return Err(ContactError::OutOfRange {
                what: "contact table nodes solved",
                value: rows.len() as f64,
                min: 2.0,
                max: nodes as f64,
            });
        }
        Ok(Self {
            key: ContactTableKey::new(geometry, range),
            from,
            step,
            rows,
        })
    }

    pub fn key(&self) -> &ContactTableKey {
        &self.key
    }

    /// Node rows, in increasing shift.
    pub fn rows(&self) -> &[WheelsetContact] {
        &self.rows
    }

    /// (first, last) shift of the table (m).
    pub fn range(&self) -> (f64, f64) {
        (
            self.from,
            self.from + self.step * (self.rows.len() - 1) as f64,
        )
    }

    /// Node index and weight of the shift, or the out-of-range error.
    #[inline]
    fn locate(&self, shift: f64) -> Result<(usize, f64), ContactError> {
        let t = (shift - self.from) / self.step;
        let last = (self.rows.len() - 1) as f64;
        // Allow rounding at the end nodes (1e-9 of a step).
        if !(t >= -1e-9 && t <= last + 1e-9) {
            let (min, max) = self.range();
            return Err(ContactError::ShiftOutsideTable {
                shift_mm: shift * 1e3,
                min_mm: min * 1e3,
                max_mm: max * 1e3,
            });
        }
        let t = t.clamp(0.0, last);
        let i = (t as usize).min(self.rows.len() - 2);
        Ok((i, t - i as f64))
    }

    /// The interpolated contact state at a shift inside the table.
    pub fn sample(&self, shift: f64) -> Result<WheelsetContact, ContactError> {
        let (i, t) = self.locate(shift)?;
        let (a, b) = (&self.rows[i], &self.rows[i + 1]);
        let lerp = |x: f64, y: f64| x + t * (y - x);
        Ok(WheelsetContact {
            shift,
            yaw: a.yaw,
            roll: lerp(a.roll, b.roll),
            centre_height: lerp(a.centre_height, b.centre_height),
            delta_r: lerp(a.delta_r, b.delta_r),
            sides: [
                interpolate_side(&a.sides[0], &b.sides[0], t),
                interpolate_side(&a.sides[1], &b.sides[1], t),
            ],
        })
    }

    /// Δr(y) = r_left − r_right (m).
    pub fn delta_r(&self, shift: f64) -> Result<f64, ContactError> {
        let (i, t) = self.locate(shift)?;
        Ok(self.rows[i].delta_r + t * (self.rows[i + 1].delta_r - self.rows[i].delta_r))
    }

    /// Roll φ(y) (rad).
    pub fn roll(&self, shift: f64) -> Result<f64, ContactError> {
        let (i, t) = self.locate(shift)?;
        Ok(self.rows[i].roll + t * (self.rows[i + 1].roll - self.rows[i].roll))
    }

    /// Contact angle of the touching point on each wheel [left, right] (rad).
    pub fn contact_angles(&self, shift: f64) -> Result<[f64; 2], ContactError> {
        let s = self.sample(shift)?;
        Ok([
            s.sides[0].primary().contact_angle,
            s.sides[1].primary().contact_angle,
        ])
    }

    /// Equivalent conicity tan γe at amplitude ŷ (m) by harmonic linearisation (module docs).
    pub fn equivalent_conicity(&self, amplitude: f64) -> Result<f64, ContactError> {
        positive("conicity amplitude (m)", amplitude)?;
        let (min, max) = self.range();
        if -amplitude < min - 1e-12 || amplitude > max + 1e-12 {
            return Err(ContactError::ShiftOutsideTable {
                shift_mm: amplitude * 1e3,
                min_mm: min * 1e3,
                max_mm: max * 1e3,
            });
        }
        let mut sum = 0.0;
        for k in 0..CONICITY_POINTS {
            let theta = std::f64::consts::TAU * (k as f64 + 0.5) / CONICITY_POINTS as f64;
            let s = theta.sin();
            sum += self.delta_r((amplitude * s).clamp(min, max))? * s;
        }
        let integral = sum * std::f64::consts::TAU / CONICITY_POINTS as f64;
        Ok(integral / (std::f64::consts::TAU * amplitude))
    }

    /// ∫ from y0 to y1 of Δr dy (m²) on the table's piecewise-linear Δr (exact for it).
    pub fn delta_r_integral(&self, y0: f64, y1: f64) -> Result<f64, ContactError> {
        let (lo, hi) = (y0.min(y1), y0.max(y1));
        let (i0, t0) = self.locate(lo)?;
        let (i1, t1) = self.locate(hi)?;
        let node = |i: usize| self.rows[i].delta_r;
        // Integral from node i to position (i, t) of the linear segment.
        let partial =
            |i: usize, t: f64| self.step * t * (node(i) + 0.5 * t * (node(i + 1) - node(i)));
        let mut total = -partial(i0, t0);
        for i in i0..i1 {
            total += 0.5 * self.step * (node(i) + node(i + 1));
        }
        total += partial(i1, t1);
        Ok(if y1 >= y0 { total } else { -total })
    }

    /// Equivalent conicity at amplitude ŷ by EN 15302 Annex B — integration of the nonlinear
    /// kinematic equation (REFERENCE Part 2 §4.2): from dy/dx = ψ and dψ/dx = −Δr/(e·r0), the
    /// energy integral ψ² = (2/(e·r0))∫_y^ŷ Δr dy′, the wavelength λ = 2∫_{−ŷ}^{ŷ} dy/ψ and
    /// tan γe = 2π²·e·r0/λ² (Klingel). The result does not depend on e·r0 (REFERENCE Part 2 §4.2),
    /// so e·r0 = 1 m² is used. The substitution y = ŷ sin t removes the turning-point
    /// singularity; a 720-point midpoint rule in t follows. The turning point −ŷ is taken as
    /// the amplitude's mirror, i.e. Δr is assumed odd (symmetric profiles); for asymmetric
    /// pairs this is an approximation.
    pub fn equivalent_conicity_annex_b(&self, amplitude: f64) -> Result<f64, ContactError> {
        positive("conicity amplitude (m)", amplitude)?;
        let (min, max) = self.range();
        if -amplitude < min - 1e-12 || amplitude > max + 1e-12 {
            return Err(ContactError::ShiftOutsideTable {
                shift_mm: amplitude * 1e3,
                min_mm: min * 1e3,
                max_mm: max * 1e3,
            });
        }
        let half_pi = std::f64::consts::FRAC_PI_2;
        let mut wavelength_quarter_sum = 0.0;
        for k in 0..CONICITY_POINTS {
            let t = -half_pi + std::f64::consts::PI * (k as f64 + 0.5) / CONICITY_POINTS as f64;
            let y = amplitude * t.sin();
            // ψ² with e·r0 = 1; ∫_y^ŷ Δr uses |y| so that Δr's odd part sets the energy.
            let energy = 2.0 * self.delta_r_integral(y.abs(), amplitude)?;
            if energy <= 0.0 {
                return Err(ContactError::NonPositive {
                    what: "Annex B energy integral ∫Δr (Δr not increasing with y)",
                    value: energy,
                });
            }
            wavelength_quarter_sum += amplitude * t.cos() / energy.sqrt();
        }
        // λ = 2·∫_{−ŷ}^{ŷ} dy/ψ.
        let half_wave = wavelength_quarter_sum * std::f64::consts::PI / CONICITY_POINTS as f64;
        let wavelength = 2.0 * half_wave;
        Ok(2.0 * std::f64::consts::PI.powi(2) / (wavelength * wavelength))
    }
}

fn interpolate_side(a: &SideContacts, b: &SideContacts, t: f64) -> SideContacts {
    let (pa, pb) = (a.points(), b.points());
    let smooth = pa.len() == pb.len()
        && pa
            .iter()
            .zip(pb)
            .all(|(x, y)| (x.wheel_y - y.wheel_y).abs() < JUMP_DISTANCE_M);
    if !smooth {
        return if t < 0.5 { *a } else { *b };
    }
    let mut points = [ContactPoint::default(); MAX_POINTS_PER_WHEEL];
    for (k, (x, y)) in pa.iter().zip(pb).enumerate() {
        points[k] = interpolate_point(x, y, t);
    }
    SideContacts::from_slice(&points[..pa.len()])
}

fn interpolate_point(a: &ContactPoint, b: &ContactPoint, t: f64) -> ContactPoint {
    let l = |x: f64, y: f64| x + t * (y - x);
    ContactPoint {
        wheel_y: l(a.wheel_y, b.wheel_y),
        wheel_z: l(a.wheel_z, b.wheel_z),
        wheel_s: l(a.wheel_s, b.wheel_s),
        rail_y: l(a.rail_y, b.rail_y),
        rail_z: l(a.rail_z, b.rail_z),
        rail_s: l(a.rail_s, b.rail_s),
        contact_angle: l(a.contact_angle, b.contact_angle),
        rolling_radius: l(a.rolling_radius, b.rolling_radius),
        curvature: RelativeCurvature {
            rolling: l(a.curvature.rolling, b.curvature.rolling),
            lateral: l(a.curvature.lateral, b.curvature.lateral),
        },
        separation: l(a.separation, b.separation),
        lead: l(a.lead, b.lead),
    }
}
