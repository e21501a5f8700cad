//! Wheel–rail forces of one wheelset: normal forces from the vertical wheel loads, creepages
//! from the kinematics, the wheel spin from the torque balance, and the tangential forces of
//! the chosen model (Polach, Kalker + Shen–Hedrick–Elkins, Kalker linear; FASTSIM/FaStrip are
//! accepted but slow).
//!
//! # Normal forces
//!
//! Each wheel carries a vertical load Q ([`super::system`]: quasi-static load transfer). The
//! rigid points of the wheel share it by the elastic approach as in the contact module
//! ([`crate::contact::normal`]): the wheel sinks by δ_v, point i is compressed by
//! δᵢ = (δ_v − gᵢ) cos γᵢ and carries Nᵢ = Kᵢ δᵢ^{3/2}. The vertical balance includes the
//! tangential forces: Σᵢ (Nᵢ cos γᵢ + σ F_y,i sin γᵢ) = Q, i.e. Σ Nᵢ eᵢ = Q with the vertical
//! efficiency eᵢ = cos γᵢ + σ (F_y,i/Nᵢ) sin γᵢ (σ = +1 left, −1 right). This is what makes
//! Nadal's relation hold at a flange. eᵢ depends weakly on N (F_y/N is constant at
//! saturation), so N and the tangential forces are iterated to |Δe|/e < 1e-6 (2–4 passes).
//! Where friction at a steep flange pulls the wheel down (σ F_y < 0) the balance becomes
//! singular as μ tan γ → 1 (the normal force needed to carry Q grows without bound and the
//! tread and flange points chatter); eᵢ is therefore held at or above 0.5 cos γᵢ, i.e. the
//! friction may take at most half of the normal force's vertical component. A documented
//! regularisation: it only acts for μ tan γ > 0.5 with downward friction, a flange state
//! which the flange-climb check ([`super::run`]) watches through Y/Q.
//!
//! # Spin
//!
//! The spin of an axle (or of each independent wheel) is not a state: its relaxation time
//! τ = I_y V/(r² Σ G a b C11) is 0.1–1 ms for the vehicles here (e.g. 0.7 ms for the
//! Manchester wheelset at 100 km/h, 0.1 ms for a tram wheel at 14 km/h), two to three orders
//! below the lateral dynamics, so the spin follows its torque balance
//! T + Σ z_i F_x,i(Ω) = 0 (z_i < 0 the contact's height below the axle) at every instant. The
//! balance is solved by a safeguarded secant iteration started from its linear-creep
//! solution. Making it algebraic removes the stiffest eigenvalue from the explicit
//! integration. The creepages are affine in Ω, so they are computed once at Ω = 0 and 1.
//!
//! Force on the wheel in the track frame (X forward, Y left, Z up), contact frame as in
//! [`crate::contact::creepage`]: n = (0, −σ sin γ, cos γ), y_c = n × x = (0, cos γ, σ sin γ).

use nalgebra::Vector3;

use super::spec::AxleKind;
use super::wheel_rail::{PointData, RollState, SidePoints, MAX_TABLE_POINTS};
use crate::contact::polach::polach_unchecked;
use crate::contact::{
    creepages_at, kalker_linear, shen_hedrick_elkins, solve_tangential, ContactError,
    ContactLocation, Creepage, LocalSolution, Material, PatchProblem, Side, TangentialForces,
    TangentialModel, WheelsetMotion,
};

/// Floor of the vertical efficiency as a fraction of cos γ (see the module docs).
const MIN_EFFICIENCY_FRACTION: f64 = 0.5;
/// Convergence of the normal–tangential iteration (relative change of e).
const EFFICIENCY_TOLERANCE: f64 = 1e-6;
/// Torque balance tolerance relative to Σ μ N |z| (−): 1e-8, a longitudinal force error of
/// ~1e-8 μN (≈ 0.1 mN at 50 kN), far below what the equations resolve.
const SPIN_TOLERANCE: f64 = 1e-8;
/// Passes in which the vertical efficiencies are updated.
const EFFICIENCY_PASSES: usize = 2;
/// Passes of the joint spin / vertical-efficiency iteration.
const MAX_PASSES: usize = 60;
/// Most patches of a wheel's result: a blend across contact jumps on both wheels of a
/// wheelset combines four point sets ([`super::wheel_rail::SideLookup`]).
pub const MAX_WHEEL_PATCHES: usize = 4 * MAX_TABLE_POINTS;

/// What the contact needs of a wheelset's motion and loads.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct WheelsetInput {
    /// Shift of the wheelset relative to the left and the right rail (m, > 0 left).
    pub shift: [f64; 2],
    /// Yaw relative to the track (rad).
    pub yaw: f64,
    pub roll: RollState,
    pub speed: f64,
    /// Lateral velocity relative to each rail (m/s).
    pub lateral_velocity: [f64; 2],
    pub vertical_velocity: f64,
    /// Absolute yaw rate (track turning V κ plus ψ̇) and roll rate relative to the track.
    pub yaw_rate: f64,
    pub roll_rate: f64,
    /// Vertical wheel loads Q (N).
    pub vertical_load: [f64; 2],
    pub friction: [f64; 2],
    pub torque: f64,
    pub axle: AxleKind,
}

/// One loaded contact patch.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Patch {
    pub point: PointData,
    /// Longitudinal position of the contact point ahead of the wheelset centre (m).
    pub lead: f64,
    pub normal_force: f64,
    pub a: f64,
    pub b: f64,
    pub creepage: Creepage,
    pub forces: TangentialForces,
    /// Force on the wheel, track frame (X, Y, Z), N.
    pub force: [f64; 3],
    /// Share of the running time the patch stands for: 1, or across a contact jump the
    /// weight of its point set in the blend ([`super::wheel_rail::SideLookup`]).
    pub share: f64,
}

/// One wheel's contact result.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WheelResult {
    pub count: usize,
    pub patches: [Patch; MAX_WHEEL_PATCHES],
    /// Index of the touching (primary) point.
    pub primary: usize,
    pub spin_rate: f64,
    /// Sum of the patch forces on the wheel (track frame, N) and their yaw moment about the
    /// wheelset centre (N·m).
    pub force: [f64; 3],
    pub yaw_moment: f64,
    /// Σ frictional power / V over the patches (N): the wheel's T-gamma.
    pub tgamma: f64,
}

impl Default for WheelResult {
    fn default() -> Self {
        Self {
            count: 0,
            patches: [Patch::default(); MAX_WHEEL_PATCHES],
            primary: 0,
            spin_rate: 0.0,
            force: [0.0; 3],
            yaw_moment: 0.0,
            tgamma: 0.0,
        }
    }
}

impl WheelResult {
    pub fn patches(&self) -> &[Patch] {
        &self.patches[..self.count]
    }

    /// Adds `weight` × `other` (forces, moments, spin) and `other`'s patches with their
    /// shares scaled by `weight`: a blend of point sets across a contact jump. The primary
    /// point is the dominant set's (the first added with the largest weight).
    pub fn add_weighted(&mut self, other: &WheelResult, weight: f64, dominant: bool) {
        for (total, f) in self.force.iter_mut().zip(other.force) {
            *total += weight * f;
        }
        self.yaw_moment += weight * other.yaw_moment;
        self.tgamma += weight * other.tgamma;
        self.spin_rate += weight * other.spin_rate;
        if dominant {
            self.primary = self.count + other.primary;
        }
        for p in other.patches() {
            self.patches[self.count] = Patch {
                share: p.share * weight,
                ..*p
            };
            self.count += 1;
        }
    }
}

/// A safeguarded secant iteration on a spin's torque balance f(Ω) (f decreases with Ω).
#[derive(Debug, Clone, Copy, Default)]
struct SpinIteration {
    omega: f64,
    previous: Option<(f64, f64)>,
    /// Bracket: f(lo) > 0 > f(hi).
    lo: f64,
    hi: f64,
    linear_slope: f64,
    tolerance: f64,
}

impl SpinIteration {
    /// Moves to the next Ω from f(Ω) = `f`. While the normal forces are still changing the
    /// function moves too, so the bracket is dropped (`moving`).
    fn advance(&mut self, f: f64, moving: bool) {
        if moving {
            self.lo = f64::NEG_INFINITY;
            self.hi = f64::INFINITY;
        }
        let x = self.omega;
        if f > 0.0 {
            self.lo = self.lo.max(x);
        } else {
            self.hi = self.hi.min(x);
        }
        let slope = match self.previous {
            Some((x0, f0)) if x != x0 => (f - f0) / (x - x0),
            _ => self.linear_slope,
        };
        let slope = if slope < 0.0 && slope.is_finite() {
            slope
        } else {
            self.linear_slope
        };
        let mut next = x - f / slope;
        if self.lo.is_finite() && self.hi.is_finite() && !(next > self.lo && next < self.hi) {
            next = 0.5 * (self.lo + self.hi);
        }
        self.previous = Some((x, f));
        self.omega = next;
    }
}

/// Working data of one point.
#[derive(Debug, Clone, Copy, Default)]
struct Work {
    /// Creepage at Ω = 0 and its change per unit Ω.
    c0: Creepage,
    c1: Creepage,
    efficiency: f64,
    /// cos γ (floored at 1e-3) and sin γ.
    cos: f64,
    sin: f64,
}

/// Reusable solver (the local buffer of FASTSIM/FaStrip lives here).
#[derive(Debug, Clone)]
pub struct ContactSolver {
    model: TangentialModel,
    material: Material,
    local: LocalSolution,
    work: [[Work; MAX_TABLE_POINTS]; 2],
}

impl ContactSolver {
    pub fn new(model: TangentialModel, material: Material) -> Self {
        Self {
            model,
            material,
            local: LocalSolution::new(),
            work: Default::default(),
        }
    }

    pub fn model(&self) -> &TangentialModel {
        &self.model
    }

    /// Takes the contact points of both wheels [left, right] and computes their creepage
    /// coefficients; returns where each wheel's load acts laterally relative to the wheelset
    /// centre [left, right] (m), which the wheel-load balance needs before the loads are
    /// known: the centre of the points' vertical forces when the wheel carries
    /// `reference_load` (N) shared by the elastic approach. With one loaded point that is its
    /// position; where two points both touch, the centre moves continuously from one to the
    /// other as their separations change (the touching point's position alone would jump by
    /// the tread–flange distance, ≈ 35 mm, when the two separations cross).
    pub fn prepare(
        &mut self,
        points: [&SidePoints; 2],
        input: &WheelsetInput,
        reference_load: f64,
        out: &mut [WheelResult; 2],
    ) -> Result<[f64; 2], ContactError> {
        for side in Side::BOTH {
            self.prepare_side(points[side.index()], input, side, &mut out[side.index()])?;
        }
        Ok([0, 1].map(|k| {
            share_load(&mut out[k], &self.work[k], reference_load);
            load_centre(&out[k], &self.work[k])
        }))
    }

    /// Normal and tangential forces for the prepared points under `input.vertical_load`.
    pub fn resolve(
        &mut self,
        input: &WheelsetInput,
        out: &mut [WheelResult; 2],
    ) -> Result<(), ContactError> {
        for side in Side::BOTH {
            let q = input.vertical_load[side.index()];
            if !(q > 0.0 && q.is_finite()) {
                return Err(ContactError::NonPositive {
                    what: "vertical wheel load (N)",
                    value: q,
                });
            }
        }
        for side in Side::BOTH {
            share_load(
                &mut out[side.index()],
                &self.work[side.index()],
                input.vertical_load[side.index()],
            );
        }
        // Spin groups: the whole axle, or each wheel with half the torque.
        let groups: &[(&[Side], f64)] = match input.axle {
            AxleKind::Solid => &[(&[Side::Left, Side::Right], input.torque)],
            AxleKind::Independent => &[
                (&[Side::Left], 0.5 * input.torque),
                (&[Side::Right], 0.5 * input.torque),
            ],
        };
        let mut spins = [SpinIteration::default(); 2];
        for (g, (sides, torque)) in groups.iter().enumerate() {
            spins[g] = self.linear_spin(input, out, sides, *torque)?;
        }
        // A first estimate of the vertical efficiencies from Kalker's linear forces at the
        // linear spin (no tangential solve): it brings the iteration below within a pass or
        // two of its end.
        for (g, (sides, _)) in groups.iter().enumerate() {
            for &side in sides.iter() {
                self.linear_efficiencies(
                    &out[side.index()],
                    side,
                    spins[g].omega,
                    input.friction[side.index()],
                );
            }
        }
        for side in Side::BOTH {
            share_load(
                &mut out[side.index()],
                &self.work[side.index()],
                input.vertical_load[side.index()],
            );
        }
        for (g, (sides, torque)) in groups.iter().enumerate() {
            spins[g] = self.linear_spin(input, out, sides, *torque)?;
        }
        // One tangential solve per point and pass: the spin takes a secant step on its torque
        // balance and the vertical efficiencies a fixed-point step, until both have settled.
        for _pass in 0..MAX_PASSES {
            let mut balanced = true;
            let mut residuals = [0.0; 2];
            for (g, (sides, torque)) in groups.iter().enumerate() {
                residuals[g] = self.torque_balance(input, out, sides, *torque, spins[g].omega)?;
                balanced &= residuals[g].abs() <= spins[g].tolerance;
            }
            // The efficiencies follow the forces for two passes, then stay: their later changes
            // are ~1e-6 (F_y/N hardly depends on N), and a fixed number of updates keeps the
            // result a smooth function of the state.
            let change = if _pass < EFFICIENCY_PASSES {
                self.update_efficiencies(out)
            } else {
                0.0
            };
            let settled = change < EFFICIENCY_TOLERANCE;
            if balanced && settled {
                break;
            }
            for (g, _) in groups.iter().enumerate() {
                spins[g].advance(residuals[g], !settled);
            }
            if _pass < EFFICIENCY_PASSES {
                for side in Side::BOTH {
                    share_load(
                        &mut out[side.index()],
                        &self.work[side.index()],
                        input.vertical_load[side.index()],
                    );
                }
            }
        }
        let spin = match input.axle {
            AxleKind::Solid => [spins[0].omega; 2],
            AxleKind::Independent => [spins[0].omega, spins[1].omega],
        };
        for side in Side::BOTH {
            finish_wheel(&mut out[side.index()], side, spin[side.index()]);
        }
        Ok(())
    }

    /// Points and creepage coefficients of one wheel.
    fn prepare_side(
        &mut self,
        points: &SidePoints,
        input: &WheelsetInput,
        side: Side,
        out: &mut WheelResult,
    ) -> Result<(), ContactError> {
        let k = side.index();
        out.count = points.count;
        out.primary = points.primary();
        let sigma = side.sign();
        let mut motion = WheelsetMotion {
            speed: input.speed,
            lateral_velocity: input.lateral_velocity[k],
            vertical_velocity: input.vertical_velocity,
            yaw_rate: input.yaw_rate,
            roll_rate: input.roll_rate,
            spin_rate: 0.0,
        };
        for (i, p) in points.points().iter().enumerate() {
            let (sin, cos) = p.contact_angle.sin_cos();
            // The tables are unyawed; on a yawed axle each wheel's centre — and its contact
            // point under it — sits at the lead −y·tan ψ (at x = 0 the rim of a yawed wheel
            // would move vertically, a spurious creepage through the contact angle).
            let lead = -p.offset_y * input.yaw.tan();
            let location = ContactLocation {
                offset: Vector3::new(lead, p.offset_y, p.offset_z),
                normal: Vector3::new(0.0, -sigma * sin, cos),
            };
            motion.spin_rate = 0.0;
            let c0 = creepages_at(&location, input.yaw, input.roll.roll, &motion)?;
            motion.spin_rate = 1.0;
            let c1 = creepages_at(&location, input.yaw, input.roll.roll, &motion)?;
            self.work[k][i] = Work {
                c0,
                c1: Creepage {
                    longitudinal: c1.longitudinal - c0.longitudinal,
                    lateral: c1.lateral - c0.lateral,
                    spin: c1.spin - c0.spin,
                },
                efficiency: cos,
                cos: cos.max(1e-3),
                sin,
            };
            out.patches[i] = Patch {
                point: *p,
                lead,
                share: 1.0,
                ..Default::default()
            };
        }
        Ok(())
    }

    /// Tangential forces of every loaded patch of `sides` at spin Ω, returning the torque
    /// balance T + Σ z F_x.
    fn torque_balance(
        &mut self,
        input: &WheelsetInput,
        out: &mut [WheelResult; 2],
        sides: &[Side],
        torque: f64,
        omega: f64,
    ) -> Result<f64, ContactError> {
        let mut balance = torque;
        for &side in sides {
            let k = side.index();
            for i in 0..out[k].count {
                let w = self.work[k][i];
                let patch = &mut out[k].patches[i];
                patch.creepage = Creepage {
                    longitudinal: w.c0.longitudinal + omega * w.c1.longitudinal,
                    lateral: w.c0.lateral + omega * w.c1.lateral,
                    spin: w.c0.spin + omega * w.c1.spin,
                };
                if patch.normal_force <= 0.0 {
                    patch.forces = TangentialForces::default();
                    continue;
                }
                let problem = PatchProblem {
                    a: patch.a,
                    b: patch.b,
                    normal_force: patch.normal_force,
                    creepage: patch.creepage,
                    friction: input.friction[k],
                    material: self.material,
                    rolling_speed: input.speed,
                };
                patch.forces = tangential(&self.model, &problem, &mut self.local)?;
                balance += patch.point.offset_z * patch.forces.fx;
            }
        }
        Ok(balance)
    }

    /// The linear-creep spin of `sides` and the iteration it starts. With Polach the
    /// longitudinal stiffness of its linear limit is G a b c_jj, c_jj = |(C11 ξ, C22 η)|/|(ξ, η)|
    /// (its creep-direction weighting, [`crate::contact::polach`]): the spin is solved with
    /// C11 first, then once more with c_jj at that spin, so the iteration starts within
    /// the model's non-linearity of its root.
    fn linear_spin(
        &self,
        input: &WheelsetInput,
        out: &[WheelResult; 2],
        sides: &[Side],
        torque: f64,
    ) -> Result<SpinIteration, ContactError> {
        let polach = matches!(self.model, TangentialModel::Polach(_));
        let mut omega = None;
        let mut result = SpinIteration::default();
        for _ in 0..if polach { 2 } else { 1 } {
            // Linear creep: F_x = −k (c0 + Ω c1) ⇒ balance T − Σ z k (c0 + Ω c1).
            let (mut num, mut den, mut scale) = (torque, 0.0, torque.abs());
            for &side in sides {
                let k = side.index();
                for i in 0..out[k].count {
                    let p = &out[k].patches[i];
                    let w = &self.work[k][i];
                    let coefficient = match omega {
                        Some(o) => polach_coefficient(p, w, o),
                        None => p.point.c11,
                    };
                    let stiffness = self.material.shear_modulus_pa * p.a * p.b * coefficient;
                    num -= p.point.offset_z * stiffness * w.c0.longitudinal;
                    den += p.point.offset_z * stiffness * w.c1.longitudinal;
                    scale += input.friction[k] * p.normal_force * p.point.offset_z.abs();
                }
            }
            if !(den != 0.0 && scale > 0.0) {
                return Err(ContactError::NonPositive {
                    what: "wheel spin stiffness (no loaded patch)",
                    value: den,
                });
            }
            omega = Some(num / den);
            result = SpinIteration {
                omega: num / den,
                previous: None,
                lo: f64::NEG_INFINITY,
                hi: f64::INFINITY,
                linear_slope: -den,
                tolerance: SPIN_TOLERANCE * scale,
            };
        }
        Ok(result)
    }

    /// Vertical efficiencies of one wheel's points from Kalker's linear lateral force at spin
    /// Ω, its magnitude capped at μN.
    fn linear_efficiencies(&mut self, wheel: &WheelResult, side: Side, omega: f64, friction: f64) {
        let k = side.index();
        let g = self.material.shear_modulus_pa;
        for (i, p) in wheel.patches().iter().enumerate() {
            if p.normal_force <= 0.0 {
                continue;
            }
            let w = &mut self.work[k][i];
            let eta = w.c0.lateral + omega * w.c1.lateral;
            let phi = w.c0.spin + omega * w.c1.spin;
            let c = (p.a * p.b).sqrt();
            let fy = (-g * p.a * p.b * (p.point.c22 * eta + c * p.point.c23 * phi))
                .clamp(-friction * p.normal_force, friction * p.normal_force);
            w.efficiency = (w.cos + side.sign() * fy / p.normal_force * w.sin)
                .max(MIN_EFFICIENCY_FRACTION * w.cos);
        }
    }

    /// New vertical efficiencies from the tangential forces; returns the largest relative
    /// change.
    fn update_efficiencies(&mut self, out: &[WheelResult; 2]) -> f64 {
        let mut change: f64 = 0.0;
        for side in Side::BOTH {
            let k = side.index();
            for (i, p) in out[k].patches().iter().enumerate() {
                if p.normal_force <= 0.0 {
                    continue;
                }
                let w = &mut self.work[k][i];
                let (sin, cos) = (w.sin, w.cos);
                let e = (cos + side.sign() * p.forces.fy / p.normal_force * sin)
                    .max(MIN_EFFICIENCY_FRACTION * cos);
                change = change.max(((e - w.efficiency) / w.efficiency).abs());
                w.efficiency = e;
            }
        }
        change
    }
}

/// Polach's direction-weighted coefficient c_jj at spin Ω (C11 for pure longitudinal creep).
fn polach_coefficient(p: &Patch, w: &Work, omega: f64) -> f64 {
    let xi = w.c0.longitudinal + omega * w.c1.longitudinal;
    let eta = w.c0.lateral + omega * w.c1.lateral;
    let s2 = xi * xi + eta * eta;
    if s2 > 0.0 {
        ((p.point.c11 * xi).powi(2) + (p.point.c22 * eta).powi(2)).sqrt() / s2.sqrt()
    } else {
        p.point.c11
    }
}

/// Tangential forces with the model (the Polach hot path skips re-validation: its inputs
/// are positive by construction and its parameters were validated with the run settings).
fn tangential(
    model: &TangentialModel,
    problem: &PatchProblem,
    local: &mut LocalSolution,
) -> Result<TangentialForces, ContactError> {
    match model {
        TangentialModel::Polach(params) => {
            if !(problem.creepage.longitudinal.is_finite()
                && problem.creepage.lateral.is_finite()
                && problem.creepage.spin.is_finite())
            {
                return Err(ContactError::NonFinite {
                    what: "creepage",
                    value: problem.creepage.longitudinal
                        + problem.creepage.lateral
                        + problem.creepage.spin,
                });
            }
            Ok(polach_unchecked(problem, params))
        }
        TangentialModel::Linear => kalker_linear(problem),
        TangentialModel::ShenHedrickElkins => shen_hedrick_elkins(problem),
        _ => solve_tangential(model, problem, local),
    }
}

/// Σ Nᵢ eᵢ = Q by Newton on δ_v from the touching point's own solution (which lies at or
/// right of the root of this convex increasing function, so the iteration decreases
/// monotonically); one point alone is solved in closed form.
fn share_load(wheel: &mut WheelResult, work: &[Work; MAX_TABLE_POINTS], load: f64) {
    let count = wheel.count;
    let patches = &mut wheel.patches[..count];
    let j = wheel.primary;
    let pj = &patches[j];
    let (wj, cj) = (&work[j], work[j].cos);
    // N = K δ^{3/2} ⇒ δ = (Q/(e K))^{2/3}.
    let single = (load / (wj.efficiency * pj.point.hertz_k)).cbrt();
    let mut d = pj.point.separation + single * single / cj;
    let others_loaded = patches
        .iter()
        .enumerate()
        .any(|(i, p)| i != j && p.point.separation < d);
    if others_loaded {
        for _ in 0..60 {
            let (mut f, mut df) = (0.0, 0.0);
            for (i, p) in patches.iter().enumerate() {
                let c = work[i].cos;
                let delta = (d - p.point.separation) * c;
                if delta > 0.0 {
                    let root = delta.sqrt();
                    f += work[i].efficiency * p.point.hertz_k * delta * root;
                    df += 1.5 * work[i].efficiency * p.point.hertz_k * c * root;
                }
            }
            if df <= 0.0 {
                break;
            }
            let step = (f - load) / df;
            d -= step;
            if step.abs() <= 1e-15 + 1e-12 * d.abs() {
                break;
            }
        }
    }
    for (i, p) in patches.iter_mut().enumerate() {
        let delta = (d - p.point.separation) * work[i].cos;
        if delta > 0.0 {
            let root = delta.sqrt();
            p.normal_force = p.point.hertz_k * delta * root;
            p.a = p.point.a_per_root * root;
            p.b = p.point.b_per_root * root;
        } else {
            p.normal_force = 0.0;
            p.a = 0.0;
            p.b = 0.0;
        }
    }
}

/// Lateral centre of a wheel's vertical point forces Nᵢ eᵢ (m, from the wheelset centre).
fn load_centre(wheel: &WheelResult, work: &[Work; MAX_TABLE_POINTS]) -> f64 {
    let (mut moment, mut total) = (0.0, 0.0);
    for (p, w) in wheel.patches().iter().zip(work) {
        let vertical = p.normal_force * w.efficiency;
        moment += vertical * p.point.offset_y;
        total += vertical;
    }
    if total > 0.0 {
        moment / total
    } else {
        wheel.patches[wheel.primary].point.offset_y
    }
}

/// Track-frame forces, sums and the yaw moment.
fn finish_wheel(wheel: &mut WheelResult, side: Side, spin: f64) {
    let sigma = side.sign();
    wheel.spin_rate = spin;
    wheel.force = [0.0; 3];
    wheel.yaw_moment = 0.0;
    wheel.tgamma = 0.0;
    for p in &mut wheel.patches[..wheel.count] {
        let (sin, cos) = p.point.contact_angle.sin_cos();
        let n = p.normal_force;
        p.force = [
            p.forces.fx,
            -sigma * n * sin + p.forces.fy * cos,
            n * cos + sigma * p.forces.fy * sin,
        ];
        for (total, f) in wheel.force.iter_mut().zip(p.force) {
            *total += f;
        }
        wheel.yaw_moment += p.lead * p.force[1] - p.point.offset_y * p.force[0];
        wheel.tgamma += p.forces.friction_power_per_speed;
    }
}
