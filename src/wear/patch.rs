//! From one contact patch to the depth it removes per passage, strip by strip across the
//! patch (seed 000 eq. 3–4, seed 001 eq. 2-5, seed 003 §3, seed 004 eq. 1–3).
//!
//! A patch is cut into lateral strips at patch coordinate η (m, along the contact plane's
//! lateral axis). For each strip the result is the depth a material point loses when it
//! crosses the patch once — a wheel point once per revolution, a rail point once per wheel
//! passage. The same strip depths apply to wheel and rail (seed 000 eq. 3).
//!
//! * Local laws sum the element depth gradients along the strip: `D_j = Σ_i q_i dx_j`.
//! * Global laws compute the worn volume per metre rolled `V' = m'/ρ` from the patch's creep
//!   forces and spread it in proportion to the normal force per unit width `f(η) = ∫ p dx`
//!   (seed 004 eq. 2–3: the elliptic/semi-Hertzian depth integrated over x; seed 003: the
//!   normal-force share): `D_j = V' f_j / Σ_k f_k w_k`, so `Σ_j D_j w_j = V'`.

use crate::contact::{Creepage, KpPatch, LocalSolution, TangentialForces};

use super::law::{WearLaw, ZoboryParams};

/// Depth per passage of one lateral strip of a patch.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct StripWear {
    /// Lateral patch coordinate of the strip centre (m).
    pub eta: f64,
    /// Strip width (m).
    pub width: f64,
    /// Depth removed from a material point crossing the patch once (m).
    pub depth_per_passage: f64,
}

/// Normal force per unit width of one lateral strip (the lateral load distribution).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct LateralLoad {
    pub eta: f64,
    pub width: f64,
    /// ∫ p dx over the strip (N/m).
    pub force_per_width: f64,
}

/// What a global law needs of a patch.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GlobalPatch {
    pub normal_force: f64,
    pub forces: TangentialForces,
    pub creepage: Creepage,
    /// Contact angle (rad): tread or flange contact for Zobory's law.
    pub contact_angle: f64,
}

/// Strip depths of a local law from a FASTSIM/FaStrip grid solution (written into `out`,
/// cleared first). `rolling_speed` is the speed the local solution was computed at (m/s).
/// Global laws give no local wear here: see [`global_strip_wear`].
pub fn local_strip_wear(
    law: &WearLaw,
    local: &LocalSolution,
    rolling_speed: f64,
    out: &mut Vec<StripWear>,
) {
    out.clear();
    for (j, strip) in local.strips.iter().enumerate() {
        let row = &local.elements[j * local.nx..(j + 1) * local.nx];
        let gradient_sum: f64 = match law {
            WearLaw::Archard(p) => row
                .iter()
                .map(|e| p.depth_gradient(e.pressure, e.slip_velocity.norm(), rolling_speed))
                .sum(),
            WearLaw::Tgamma(p) => row
                .iter()
                .map(|e| p.depth_gradient(e.friction_power_density, rolling_speed))
                .sum(),
            WearLaw::BrrGlobal(_) | WearLaw::Zobory(_) => 0.0,
        };
        out.push(StripWear {
            eta: strip.y,
            width: strip.dy,
            depth_per_passage: gradient_sum * strip.dx,
        });
    }
}

/// The worn volume per passage of a patch under a local law and the part of it from the
/// Archard map's seizure region (elements at p ≥ 0.8 H, coefficient k4), both in m³ per
/// passage (Σ q dx dy over the elements). Issue 15 reports the seizure share step by step:
/// a share that grows from step to step is the signature of the numerical feedback through
/// the profile (narrow features → small patches → high pressure → k4 → narrower features).
/// Other laws have no seizure region: (volume, 0).
pub fn seizure_volume(law: &WearLaw, local: &LocalSolution, rolling_speed: f64) -> (f64, f64) {
    let WearLaw::Archard(p) = law else {
        return (0.0, 0.0);
    };
    let threshold = p.seizure_pressure();
    let (mut total, mut seizure) = (0.0, 0.0);
    for (j, strip) in local.strips.iter().enumerate() {
        let row = &local.elements[j * local.nx..(j + 1) * local.nx];
        for e in row {
            let volume = p.depth_gradient(e.pressure, e.slip_velocity.norm(), rolling_speed)
                * strip.dx
                * strip.dy;
            total += volume;
            if e.pressure >= threshold {
                seizure += volume;
            }
        }
    }
    (total, seizure)
}

/// Lateral load of a Hertzian ellipse with lateral semi-axis `b` (m) and normal force `n`
/// (N), in `strips` equal strips: f(η) = 3N/(4b)·(1 − η²/b²), which integrates to N.
pub fn hertz_lateral_load(b: f64, normal_force: f64, strips: usize, out: &mut Vec<LateralLoad>) {
    out.clear();
    let width = 2.0 * b / strips as f64;
    out.extend((0..strips).map(|j| {
        let eta = -b + (j as f64 + 0.5) * width;
        LateralLoad {
            eta,
            width,
            force_per_width: 0.75 * normal_force / b * (1.0 - (eta / b).powi(2)),
        }
    }));
}

/// Lateral load of a Kik–Piotrowski patch: f(y) = p(0, y)·π a(y)/2 (the semi-elliptic
/// longitudinal pressure integrated over x), strips of the patch's own spacing `width` (m).
pub fn kp_lateral_load(patch: &KpPatch, width: f64, out: &mut Vec<LateralLoad>) {
    out.clear();
    out.extend(patch.strips.iter().map(|s| LateralLoad {
        eta: s.y - patch.origin_y,
        width,
        force_per_width: s.pressure * std::f64::consts::FRAC_PI_2 * s.half_length,
    }));
}

/// Lateral load of a grid solution: Σ_i p_i dx_j per strip.
pub fn local_lateral_load(local: &LocalSolution, out: &mut Vec<LateralLoad>) {
    out.clear();
    for (j, strip) in local.strips.iter().enumerate() {
        let row = &local.elements[j * local.nx..(j + 1) * local.nx];
        out.push(LateralLoad {
            eta: strip.y,
            width: strip.dy,
            force_per_width: row.iter().map(|e| e.pressure).sum::<f64>() * strip.dx,
        });
    }
}

/// Worn volume per metre rolled (m³/m) of a global law for one patch; 0 for local laws.
pub fn global_volume_rate(law: &WearLaw, patch: &GlobalPatch) -> f64 {
    match law {
        WearLaw::BrrGlobal(p) => {
            p.mass_rate(patch.forces.friction_power_per_speed) / p.density_kg_m3
        }
        WearLaw::Zobory(p) => zobory_mass_rate(p, patch) / p.density_kg_m3,
        WearLaw::Archard(_) | WearLaw::Tgamma(_) => 0.0,
    }
}

/// Zobory's mass rate (kg/m): tread `k_t·Tγ`, flange `k_f·N·|γ|` (seed 003 §3).
fn zobory_mass_rate(p: &ZoboryParams, patch: &GlobalPatch) -> f64 {
    if patch.contact_angle.abs() >= p.flange_angle_rad {
        let sliding = patch.creepage.longitudinal.hypot(patch.creepage.lateral);
        p.k_flange_kg_per_j * patch.normal_force * sliding
    } else {
        p.k_tread_kg_per_j * patch.forces.friction_power_per_speed.abs()
    }
}

/// Strip depths of a global law: its volume rate spread over `lateral` by the normal-force
/// share (see the module docs). Written into `out`, cleared first.
pub fn global_strip_wear(
    law: &WearLaw,
    patch: &GlobalPatch,
    lateral: &[LateralLoad],
    out: &mut Vec<StripWear>,
) {
    out.clear();
    let volume_rate = global_volume_rate(law, patch);
    let total: f64 = lateral.iter().map(|l| l.force_per_width * l.width).sum();
    if total <= 0.0 {
        return;
    }
    out.extend(lateral.iter().map(|l| StripWear {
        eta: l.eta,
        width: l.width,
        depth_per_passage: volume_rate * l.force_per_width / total,
    }));
}

/// Worn volume per metre rolled of a set of strips (m³/m): Σ D_j w_j.
pub fn strip_volume_rate(strips: &[StripWear]) -> f64 {
    strips.iter().map(|s| s.depth_per_passage * s.width).sum()
}
