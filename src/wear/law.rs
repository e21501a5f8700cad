//! Wear laws: the closed set of models railwear offers, each with its parameters, defaults
//! and source. Local laws turn one FASTSIM/FaStrip element into a wear-depth gradient; global
//! laws turn a patch's creep forces into a worn mass per metre rolled, spread over the patch
//! afterwards ([`super::patch`]).
//!
//! # The depth gradient of a local law
//!
//! For an element of a patch strip, `q` (dimensionless) is the depth removed per unit
//! distance the material travels through the element; a material point crossing a strip of
//! cells loses `Σ_i q_i dx_i` of depth in one passage (seed 000 eq. 3–4, seed 001 eq. 2-5):
//!
//! * Archard (seed 001 §2.3): `Δζ = k p Δs / H` with the slip distance `Δs = |v_slip| Δx / V`,
//!   so `q = k p |v_slip| / (H V)`;
//! * T-gamma / USFD (seeds 000 eq. 1–3, 002 eq. 1): `I_W = |τ · v_slip| / V` in N/mm², the
//!   worn mass per metre rolled per mm² of contact `K_W(I_W)` in µg/(m·mm²), so
//!   `q = K_W · 1e-3 / ρ` (1 µg/(m·mm²) = 1e-3 kg/(m·m²)).
//!
//! Constants that no confirmed source gives (the KTH wear-map coefficients, the BRR and
//! Zobory coefficients) are parameters with defaults marked UNCONFIRMED in their comments.

use serde::{Deserialize, Serialize};

/// Wear laws (closed set, serde-tagged by `law`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "law", rename_all = "snake_case", deny_unknown_fields)]
pub enum WearLaw {
    /// Archard's law with the KTH wear map (seed 001 §2.3, §4.5; Jendel 2002).
    Archard(ArchardParams),
    /// The T-gamma / USFD twin-disc law, local per element (seeds 000, 002).
    Tgamma(TgammaParams),
    /// The BRR global T-gamma law with Hertzian or semi-Hertzian spreading (seed 004).
    BrrGlobal(BrrParams),
    /// Zobory's energy-dissipation law with normal-force weighting (seed 003 §3).
    Zobory(ZoboryParams),
}

impl WearLaw {
    /// The law at a contact on a rail with `lubrication` (from the network or a case's
    /// rails): the Archard map's coefficients reduced by its factor (seed 001 §4.5: the
    /// map is dry laboratory data, scaled down by field factors). `Dry` leaves the law as it
    /// is (so a law given with its own lubrication keeps it on unlubricated rails). The
    /// energy laws (T-gamma, BRR, Zobory) have no lubrication factor in their seeds (000,
    /// 002, 003, 004): lubrication acts on them only through the lower friction of the rail
    /// (its friction class), which lowers Tγ; they are returned unchanged.
    pub fn on_rail(&self, lubrication: Lubrication) -> WearLaw {
        match self {
            WearLaw::Archard(p) if lubrication != Lubrication::Dry => {
                WearLaw::Archard(ArchardParams { lubrication, ..*p })
            }
            _ => *self,
        }
    }

    /// The law's short name as the CLI and files write it.
    pub fn name(&self) -> &'static str {
        match self {
            WearLaw::Archard(_) => "archard",
            WearLaw::Tgamma(_) => "tgamma",
            WearLaw::BrrGlobal(_) => "brr",
            WearLaw::Zobory(_) => "zobory",
        }
    }

    /// The law with its default parameters, by name (`archard`, `tgamma`, `brr`, `zobory`).
    pub fn default_named(name: &str) -> Option<Self> {
        match name {
            "archard" => Some(WearLaw::Archard(ArchardParams::default())),
            "tgamma" | "t-gamma" | "usfd" => Some(WearLaw::Tgamma(TgammaParams::default())),
            "brr" | "brr-global" => Some(WearLaw::BrrGlobal(BrrParams::default())),
            "zobory" => Some(WearLaw::Zobory(ZoboryParams::default())),
            _ => None,
        }
    }

    /// Whether the law works on the local (per element) solution.
    pub fn is_local(&self) -> bool {
        matches!(self, WearLaw::Archard(_) | WearLaw::Tgamma(_))
    }

    /// Checks every parameter; the error names it and its value.
    pub fn validate(&self) -> Result<(), LawError> {
        match self {
            WearLaw::Archard(p) => p.validate(),
            WearLaw::Tgamma(p) => p.validate(),
            WearLaw::BrrGlobal(p) => p.validate(),
            WearLaw::Zobory(p) => p.validate(),
        }
    }
}

/// A law parameter out of its range.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("wear law {law}: {parameter} = {value} is invalid: {requirement}")]
pub struct LawError {
    pub law: &'static str,
    pub parameter: &'static str,
    pub value: f64,
    pub requirement: &'static str,
}

fn require(
    law: &'static str,
    parameter: &'static str,
    value: f64,
    ok: bool,
    requirement: &'static str,
) -> Result<(), LawError> {
    if ok && value.is_finite() {
        Ok(())
    } else {
        Err(LawError {
            law,
            parameter,
            value,
            requirement,
        })
    }
}

fn positive(law: &'static str, parameter: &'static str, value: f64) -> Result<(), LawError> {
    require(law, parameter, value, value > 0.0, "must be positive")
}

/// Lubrication state of a contact: reduces the Archard coefficient (seed 001 §4.5, §5.2).
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize, Default,
)]
#[serde(rename_all = "snake_case")]
pub enum Lubrication {
    /// Dry: the wear map as measured (laboratory, dry).
    #[default]
    Dry,
    /// Natural lubrication (weather, contamination): k ÷ 5.5 (Jendel, seed 001 §4.5).
    Natural,
    /// Deliberate lubrication (trackside lubricator): k ÷ 11 (Jendel, seed 001 §4.5).
    Deliberate,
    /// Natural lubrication with Enblom's revised factor: k ÷ 7 (seed 001 §5.2).
    NaturalEnblom,
    /// Deliberate lubrication with Enblom's revised factor: k ÷ 21 (seed 001 §5.2).
    DeliberateEnblom,
}

impl Lubrication {
    /// Factor dividing the dry wear coefficient (seed 001 §4.5 and §5.2).
    pub fn reduction(self) -> f64 {
        match self {
            Lubrication::Dry => 1.0,
            Lubrication::Natural => 5.5,
            Lubrication::Deliberate => 11.0,
            Lubrication::NaturalEnblom => 7.0,
            Lubrication::DeliberateEnblom => 21.0,
        }
    }
}

/// Archard with the KTH wear map: four regions by sliding velocity and pressure (seed 001
/// §2.3.2, Fig. 2-7): below 0.8 H, k1 for v < 0.2 m/s, k2 for 0.2 ≤ v ≤ 0.7 m/s, k3 above;
/// at or above 0.8 H, k4 (seizure).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ArchardParams {
    /// Mild region, v_slip < 0.2 m/s (−). UNCONFIRMED: the KTH map gives 1–10e-4
    /// (REFERENCE.md §4.1); the mid-range 5e-4 is taken as default.
    pub k1: f64,
    /// Severe region, 0.2–0.7 m/s (−). UNCONFIRMED: 30–40e-4 (REFERENCE.md §4.1); 35e-4.
    pub k2: f64,
    /// Mild oxidative region, v_slip > 0.7 m/s (−). UNCONFIRMED: 1–10e-4; 5e-4.
    pub k3: f64,
    /// Seizure region, p ≥ 0.8 H (−): seed 001 §2.3.2 states "10 times the highest value
    /// below the limit", i.e. 10·k2 = 350e-4 with the defaults above.
    pub k4: f64,
    /// Sliding-velocity limits of the regions (m/s), seed 001 §2.3.2.
    pub v_mild_severe_mps: f64,
    pub v_severe_mild_mps: f64,
    /// Pressure limit as a fraction of the hardness, seed 001 §2.3.2 (0.8 H).
    pub seizure_pressure_fraction: f64,
    /// Hardness of the softer material H (Pa). UNCONFIRMED: wheel/rail steel ≈ 2.5–3 GPa
    /// Vickers (REFERENCE.md §4.1); 2.8 GPa default.
    pub hardness_pa: f64,
    /// Lubrication reduction of every k (seed 001 §4.5).
    pub lubrication: Lubrication,
}

impl Default for ArchardParams {
    fn default() -> Self {
        Self {
            k1: 5e-4,
            k2: 35e-4,
            k3: 5e-4,
            k4: 350e-4,
            v_mild_severe_mps: 0.2,
            v_severe_mild_mps: 0.7,
            seizure_pressure_fraction: 0.8,
            hardness_pa: 2.8e9,
            lubrication: Lubrication::Dry,
        }
    }
}

impl ArchardParams {
    fn validate(&self) -> Result<(), LawError> {
        const L: &str = "archard";
        for (name, v) in [
            ("k1", self.k1),
            ("k2", self.k2),
            ("k3", self.k3),
            ("k4", self.k4),
        ] {
            require(L, name, v, (0.0..1.0).contains(&v), "must lie in [0, 1)")?;
        }
        positive(L, "v_mild_severe_mps", self.v_mild_severe_mps)?;
        require(
            L,
            "v_severe_mild_mps",
            self.v_severe_mild_mps,
            self.v_severe_mild_mps > self.v_mild_severe_mps,
            "must exceed v_mild_severe_mps",
        )?;
        require(
            L,
            "seizure_pressure_fraction",
            self.seizure_pressure_fraction,
            self.seizure_pressure_fraction > 0.0 && self.seizure_pressure_fraction <= 2.0,
            "must lie in (0, 2]",
        )?;
        positive(L, "hardness_pa", self.hardness_pa)
    }

    /// The pressure from which the map is in its seizure region, 0.8 H by default (Pa).
    pub fn seizure_pressure(&self) -> f64 {
        self.seizure_pressure_fraction * self.hardness_pa
    }

    /// The wear coefficient k (−) at sliding speed `v_slip` (m/s) and pressure `p` (Pa),
    /// after the lubrication reduction.
    pub fn coefficient(&self, v_slip: f64, pressure: f64) -> f64 {
        let dry = if pressure >= self.seizure_pressure() {
            self.k4
        } else if v_slip < self.v_mild_severe_mps {
            self.k1
        } else if v_slip <= self.v_severe_mild_mps {
            self.k2
        } else {
            self.k3
        };
        dry / self.lubrication.reduction()
    }

    /// Depth gradient q = k p |v_slip| / (H V) of one element (see the module docs).
    pub fn depth_gradient(&self, pressure: f64, slip_speed: f64, rolling_speed: f64) -> f64 {
        if slip_speed <= 0.0 || pressure <= 0.0 {
            return 0.0;
        }
        self.coefficient(slip_speed, pressure) * pressure * slip_speed
            / (self.hardness_pa * rolling_speed)
    }
}

/// T-gamma / USFD law (Braghin et al. 2006; seed 000 eq. 2, seed 002 eq. 1):
/// `K_W = 5.3 I_W` (I_W < 10.4), `55.1` (10.4 ≤ I_W ≤ 77.2), `61.9 I_W − 4723.7` (I_W > 77.2),
/// µg/(m·mm²) with I_W in N/mm². The third branch's intercept is **−4723.7** (seed 000), not
/// seed 002's −4778.68: with −4778.68 the law drops from 55 to ≈ 0 at 77.2 N/mm² (a transcription
/// of slope × threshold), with −4723.7 it is continuous (61.9·77.2 − 4723.7 = 55.0).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct TgammaParams {
    /// Steel density ρ (kg/m³). Sources differ (7800–8000, REFERENCE.md §4.5); 7800.
    pub density_kg_m3: f64,
}

impl Default for TgammaParams {
    fn default() -> Self {
        Self {
            density_kg_m3: 7800.0,
        }
    }
}

/// Regime limits and coefficients of the T-gamma law (seed 000 eq. 2).
pub const TGAMMA_MILD_LIMIT_N_MM2: f64 = 10.4;
pub const TGAMMA_SEVERE_LIMIT_N_MM2: f64 = 77.2;
pub const TGAMMA_MILD_SLOPE: f64 = 5.3;
pub const TGAMMA_SEVERE_LEVEL: f64 = 55.1;
pub const TGAMMA_CATASTROPHIC_SLOPE: f64 = 61.9;
pub const TGAMMA_CATASTROPHIC_INTERCEPT: f64 = 4723.7;

/// `K_W(I_W)` in µg/(m·mm²) for `I_W` in N/mm² (seed 000 eq. 2, continuous branch).
pub fn tgamma_wear_rate(iw_n_per_mm2: f64) -> f64 {
    let iw = iw_n_per_mm2.max(0.0);
    if iw < TGAMMA_MILD_LIMIT_N_MM2 {
        TGAMMA_MILD_SLOPE * iw
    } else if iw <= TGAMMA_SEVERE_LIMIT_N_MM2 {
        TGAMMA_SEVERE_LEVEL
    } else {
        TGAMMA_CATASTROPHIC_SLOPE * iw - TGAMMA_CATASTROPHIC_INTERCEPT
    }
}

impl TgammaParams {
    fn validate(&self) -> Result<(), LawError> {
        require(
            "tgamma",
            "density_kg_m3",
            self.density_kg_m3,
            (1000.0..20000.0).contains(&self.density_kg_m3),
            "must lie in [1000, 20000) kg/m³",
        )
    }

    /// Depth gradient of one element from its frictional power density (W/m²) and the
    /// rolling speed (m/s): I_W = power/V in N/m², converted to N/mm².
    pub fn depth_gradient(&self, friction_power_density: f64, rolling_speed: f64) -> f64 {
        let iw_n_per_mm2 = friction_power_density / rolling_speed * 1e-6;
        // µg/(m·mm²) → kg/(m·m²): ×1e-9 kg/µg × 1e6 mm²/m².
        tgamma_wear_rate(iw_n_per_mm2) * 1e-3 / self.density_kg_m3
    }
}

/// How a global law spreads its worn mass over the patch (seed 004 eq. 2–3).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum Spreading {
    /// Elliptical depth distribution over a Hertzian ellipse (seed 004 eq. 2).
    #[default]
    Hertzian,
    /// Weighted by the lateral pressure p(0, y)/p0 and the local half-length x_L(y) of a
    /// semi-Hertzian patch (seed 004 eq. 3).
    SemiHertzian,
}

/// BRR global wear law (Pearce & Sherratt 1991, via seed 004): worn mass per metre rolled
/// as a function of Tγ = |F_x γ_x + F_y γ_y| (N). UNCONFIRMED coefficients (REFERENCE.md
/// §4.3): W = 0.25 Tγ (Tγ < 100 N), 25.0 (100 ≤ Tγ < 200 N), 1.19 Tγ − 154 (Tγ ≥ 200 N)
/// µg/m. All are parameters.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct BrrParams {
    pub mild_slope_ug_per_m_n: f64,
    pub mild_limit_n: f64,
    pub plateau_ug_per_m: f64,
    pub severe_limit_n: f64,
    pub severe_slope_ug_per_m_n: f64,
    pub severe_intercept_ug_per_m: f64,
    pub density_kg_m3: f64,
    pub spreading: Spreading,
}

impl Default for BrrParams {
    fn default() -> Self {
        Self {
            mild_slope_ug_per_m_n: 0.25,
            mild_limit_n: 100.0,
            plateau_ug_per_m: 25.0,
            severe_limit_n: 200.0,
            severe_slope_ug_per_m_n: 1.19,
            severe_intercept_ug_per_m: 154.0,
            density_kg_m3: 7800.0,
            spreading: Spreading::Hertzian,
        }
    }
}

impl BrrParams {
    fn validate(&self) -> Result<(), LawError> {
        const L: &str = "brr";
        positive(L, "mild_slope_ug_per_m_n", self.mild_slope_ug_per_m_n)?;
        positive(L, "mild_limit_n", self.mild_limit_n)?;
        require(
            L,
            "severe_limit_n",
            self.severe_limit_n,
            self.severe_limit_n >= self.mild_limit_n,
            "must be ≥ mild_limit_n",
        )?;
        require(
            L,
            "plateau_ug_per_m",
            self.plateau_ug_per_m,
            self.plateau_ug_per_m >= 0.0,
            "must be ≥ 0",
        )?;
        require(
            L,
            "severe_slope_ug_per_m_n",
            self.severe_slope_ug_per_m_n,
            self.severe_slope_ug_per_m_n >= 0.0,
            "must be ≥ 0",
        )?;
        require(
            L,
            "severe_intercept_ug_per_m",
            self.severe_intercept_ug_per_m,
            true,
            "must be finite",
        )?;
        require(
            L,
            "density_kg_m3",
            self.density_kg_m3,
            (1000.0..20000.0).contains(&self.density_kg_m3),
            "must lie in [1000, 20000) kg/m³",
        )
    }

    /// Worn mass per metre rolled (kg/m) at wear index Tγ (N); never negative.
    pub fn mass_rate(&self, t_gamma_n: f64) -> f64 {
        let t = t_gamma_n.abs();
        let ug_per_m = if t < self.mild_limit_n {
            self.mild_slope_ug_per_m_n * t
        } else if t < self.severe_limit_n {
            self.plateau_ug_per_m
        } else {
            self.severe_slope_ug_per_m_n * t - self.severe_intercept_ug_per_m
        };
        ug_per_m.max(0.0) * 1e-9
    }
}

/// Zobory's energy hypothesis (seed 003 §3): tread contact `∂m/∂s = k_t (F_x v_x + F_y v_y +
/// M_s v_ω)`, flange contact `∂m/∂s = k_f F_f Δv_s / v`, the mass spread over the profile
/// elements in proportion to their share of the normal force. The seed gives the forms only;
/// the coefficients are UNCONFIRMED parameters (REFERENCE.md §4.4).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ZoboryParams {
    /// k_t, worn mass per dissipated energy on the tread (kg/J). UNCONFIRMED; default chosen
    /// so that the mass rate at the BRR mild slope matches, 0.25 µg/(m·N) = 2.5e-10 kg/J.
    pub k_tread_kg_per_j: f64,
    /// k_f, worn mass per unit flange force per metre of relative sliding (kg/(N·m)).
    /// UNCONFIRMED; the same default as k_t (dimensionally equal).
    pub k_flange_kg_per_j: f64,
    /// Contact angle above which a contact counts as flange contact (rad). Not in the seed;
    /// 45° (0.785 rad) separates tread (≲ 10°) from flange (≈ 60–70°) contacts.
    pub flange_angle_rad: f64,
    pub density_kg_m3: f64,
}

impl Default for ZoboryParams {
    fn default() -> Self {
        Self {
            k_tread_kg_per_j: 2.5e-10,
            k_flange_kg_per_j: 2.5e-10,
            flange_angle_rad: std::f64::consts::FRAC_PI_4,
            density_kg_m3: 7800.0,
        }
    }
}

impl ZoboryParams {
    fn validate(&self) -> Result<(), LawError> {
        const L: &str = "zobory";
        positive(L, "k_tread_kg_per_j", self.k_tread_kg_per_j)?;
        positive(L, "k_flange_kg_per_j", self.k_flange_kg_per_j)?;
        require(
            L,
            "flange_angle_rad",
            self.flange_angle_rad,
            self.flange_angle_rad > 0.0 && self.flange_angle_rad < std::f64::consts::FRAC_PI_2,
            "must lie in (0, π/2)",
        )?;
        require(
            L,
            "density_kg_m3",
            self.density_kg_m3,
            (1000.0..20000.0).contains(&self.density_kg_m3),
            "must lie in [1000, 20000) kg/m³",
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tgamma_is_continuous_at_both_regime_limits() {
        // 5.3·10.4 = 55.12 vs 55.1 (seed value, 0.02 apart); 61.9·77.2 − 4723.7 = 54.98.
        let eps = 1e-9;
        assert!((tgamma_wear_rate(10.4 - eps) - tgamma_wear_rate(10.4 + eps)).abs() < 0.03);
        assert!((tgamma_wear_rate(77.2 - eps) - tgamma_wear_rate(77.2 + eps)).abs() < 0.15);
        // Values from the law as printed (seed 000 eq. 2).
        assert!((tgamma_wear_rate(5.0) - 26.5).abs() < 1e-12);
        assert!((tgamma_wear_rate(40.0) - 55.1).abs() < 1e-12);
        assert!((tgamma_wear_rate(100.0) - (6190.0 - 4723.7)).abs() < 1e-9);
    }

    #[test]
    fn kth_map_regions_and_lubrication() {
        let p = ArchardParams::default();
        let h = p.hardness_pa;
        assert_eq!(p.coefficient(0.1, 0.5 * h), p.k1);
        assert_eq!(p.coefficient(0.5, 0.5 * h), p.k2);
        assert_eq!(p.coefficient(1.0, 0.5 * h), p.k3);
        assert_eq!(p.coefficient(0.1, 0.8 * h), p.k4);
        let natural = ArchardParams {
            lubrication: Lubrication::Natural,
            ..p
        };
        assert!((natural.coefficient(0.5, 0.5 * h) - p.k2 / 5.5).abs() < 1e-18);
        let deliberate = ArchardParams {
            lubrication: Lubrication::DeliberateEnblom,
            ..p
        };
        assert!((deliberate.coefficient(0.5, 0.5 * h) - p.k2 / 21.0).abs() < 1e-18);
    }

    #[test]
    fn out_of_range_parameters_are_named() {
        let bad = WearLaw::Archard(ArchardParams {
            hardness_pa: -1.0,
            ..Default::default()
        });
        let e = bad.validate().unwrap_err();
        assert_eq!(e.parameter, "hardness_pa");
        let bad = WearLaw::Tgamma(TgammaParams { density_kg_m3: 1e9 });
        assert_eq!(bad.validate().unwrap_err().parameter, "density_kg_m3");
    }
}
