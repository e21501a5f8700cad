//! Track-irregularity spectra: the closed set of models (FRA classes 1–6, German / ERRI B176
//! low and high disturbance, SNCF) and their power spectral densities per channel.
//!
//! # The PSD convention (one statement for the whole crate)
//!
//! [`ChannelPsd::density`] returns the **one-sided** PSD G(Ω) in **m²/(rad/m)** of a channel
//! in **m**, at the spatial angular frequency **Ω in rad/m** (Ω = 2π/λ), so that the variance
//! is σ² = ∫₀^∞ G(Ω) dΩ — over a band, σ² = ∫_{Ω_l}^{Ω_u} G dΩ. This is checked by the variance
//! of realisations in `tests/suite/track_irregularity.rs`.
//!
//! The literature does not say whether its FRA and German formulas are one- or two-sided
//! (REFERENCE.md §7.5). By default we read the published formula P(Ω) as one-sided, G = P, as
//! \[FRApy\] does with its amplitudes √(2 P ΔΩ); [`PublishedSides::Two`] reads it as two-sided,
//! G = 2P (the \[STEMirr\] amplitudes √(4 P ΔΩ)). The choice is a documented reading of the
//! source, not a fitted factor, and is exposed so a user can follow either.
//!
//! # Channels (the track frame: y to the left, z up)
//!
//! * lateral alignment a = (y_L + y_R)/2, vertical profile v = (z_L + z_R)/2, both in m;
//! * cross-level c = z_L − z_R, the height difference of the rails in m over the rail-centre
//!   distance 2b;
//! * gauge deviation g = y_L − y_R − nominal gauge, in m (widening positive).
//!
//! The German cross-level formula is that of an **angle** (its PSD has units 1/(rad/m): A_v/b²
//! with A_v in m²·rad/m; the dimension analysis agrees with e.g. the summary quoted on
//! scite.ai, "cross-level input [in 1/(rad/m)] … b is one half of right and left rail center
//! distance"). We convert it to the height difference c = 2b·angle, so its G is 4b² times the
//! formula: 4 A_v Ω_c² Ω² / (…), with b cancelling (REFERENCE.md §7.2).
//!
//! # Sources and status (REFERENCE.md §7)
//!
//! * FRA vertical: form, k = 0.25, Ω_c = 0.8245 rad/m and A_v per class CONFIRMED (\[FRApy\],
//!   \[TTB2D\]). FRA alignment form and A_a, Ω_s, the cross-level and gauge forms: UNCONFIRMED,
//!   kept as overridable parameters. The gauge amplitude defaults to A_v, as REFERENCE writes it
//!   (some sources use A_a).
//! * German low/high: CONFIRMED (\[GERspec\]). "ERRI B176" low/high is the same spectrum under
//!   another name (REFERENCE §7.3, UNCONFIRMED as a separate entity): `b176-low`/`b176-high` are
//!   aliases of `german-low`/`german-high`.
//! * SNCF (REFERENCE §7.4, \[TTB2D\] citing Berawi): a vertical-profile spectrum in cycles/m,
//!   S(n) = A / (1 + n/n₀)³. The source gives no lateral, cross-level or gauge spectrum, so an
//!   SNCF realisation has those three channels identically zero ([`ChannelPsd::None`]).

use serde::{Deserialize, Serialize};

use super::error::IrregularityError;

/// Square centimetres per square metre: FRA amplitudes are tabulated in cm²·rad/m.
const CM2: f64 = 1e-4;

/// The four irregularity channels.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Channel {
    /// Lateral alignment a = (y_L + y_R)/2.
    Lateral,
    /// Vertical profile v = (z_L + z_R)/2.
    Vertical,
    /// Gauge deviation g = y_L − y_R − nominal gauge.
    Gauge,
    /// Cross-level c = z_L − z_R (height difference).
    Crosslevel,
}

impl Channel {
    /// All channels, in the column order of irregularity files.
    pub const ALL: [Channel; 4] = [
        Channel::Lateral,
        Channel::Vertical,
        Channel::Gauge,
        Channel::Crosslevel,
    ];

    pub fn name(self) -> &'static str {
        match self {
            Channel::Lateral => "lateral alignment",
            Channel::Vertical => "vertical profile",
            Channel::Gauge => "gauge",
            Channel::Crosslevel => "cross-level",
        }
    }

    pub fn index(self) -> usize {
        match self {
            Channel::Lateral => 0,
            Channel::Vertical => 1,
            Channel::Gauge => 2,
            Channel::Crosslevel => 3,
        }
    }
}

/// How the published formulas are read (see the module header).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum PublishedSides {
    /// G(Ω) = P(Ω): the formula is the one-sided PSD (default, as \[FRApy\]).
    #[default]
    One,
    /// G(Ω) = 2 P(Ω): the formula is two-sided (as \[STEMirr\]).
    Two,
}

impl PublishedSides {
    fn factor(self) -> f64 {
        match self {
            PublishedSides::One => 1.0,
            PublishedSides::Two => 2.0,
        }
    }
}

/// FRA spectra (Hamid & Yang 1981) for a track class, with optional overrides of the
/// UNCONFIRMED parameters. Amplitudes in cm²·rad/m, frequencies in rad/m.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FraSpectrum {
    /// FRA track class, 1 (worst) … 6 (best).
    pub class: u8,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub a_v_cm2_rad_per_m: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub a_a_cm2_rad_per_m: Option<f64>,
    /// Amplitude used in the gauge spectrum; default A_v.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub a_g_cm2_rad_per_m: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub omega_c_rad_per_m: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub omega_s_rad_per_m: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub k: Option<f64>,
}

/// Disturbance level of the German / B176 spectra.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum DisturbanceLevel {
    Low,
    High,
}

/// German high/low disturbance spectra (ORE B176 family), with optional overrides.
/// Amplitudes in m²·rad/m, frequencies in rad/m.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GermanSpectrum {
    pub level: DisturbanceLevel,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub a_a_m2_rad_per_m: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub a_v_m2_rad_per_m: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub a_g_m2_rad_per_m: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub omega_c_rad_per_m: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub omega_r_rad_per_m: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub omega_s_rad_per_m: Option<f64>,
}

/// SNCF track quality.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SncfQuality {
    Good,
    Poor,
}

/// SNCF vertical-profile spectrum S(n) = A/(1 + n/n₀)³ (n in cycles/m, S in m³).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SncfSpectrum {
    pub quality: SncfQuality,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub a_m3: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub n0_cycles_per_m: Option<f64>,
}

/// The closed set of irregularity models (`model = "fra" | "german" | "b176" | "sncf"`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "model", rename_all = "snake_case")]
pub enum IrregularityModel {
    Fra(FraSpectrum),
    #[serde(alias = "b176")]
    German(GermanSpectrum),
    Sncf(SncfSpectrum),
}

/// Short names accepted on the command line, with what they mean.
pub const MODEL_NAMES: [(&str, &str); 12] = [
    ("fra1", "FRA class 1 (worst)"),
    ("fra2", "FRA class 2"),
    ("fra3", "FRA class 3"),
    ("fra4", "FRA class 4"),
    ("fra5", "FRA class 5"),
    ("fra6", "FRA class 6 (best)"),
    ("german-low", "German low disturbance"),
    ("german-high", "German high disturbance"),
    ("b176-low", "ERRI B176 low = German low"),
    ("b176-high", "ERRI B176 high = German high"),
    ("sncf-good", "SNCF good track (vertical only)"),
    ("sncf-poor", "SNCF poor track (vertical only)"),
];

impl IrregularityModel {
    /// FRA spectrum of a class with the tabulated parameters.
    pub fn fra(class: u8) -> Self {
        IrregularityModel::Fra(FraSpectrum {
            class,
            a_v_cm2_rad_per_m: None,
            a_a_cm2_rad_per_m: None,
            a_g_cm2_rad_per_m: None,
            omega_c_rad_per_m: None,
            omega_s_rad_per_m: None,
            k: None,
        })
    }

    /// German (= B176) spectrum of a disturbance level with the tabulated parameters.
    pub fn german(level: DisturbanceLevel) -> Self {
        IrregularityModel::German(GermanSpectrum {
            level,
            a_a_m2_rad_per_m: None,
            a_v_m2_rad_per_m: None,
            a_g_m2_rad_per_m: None,
            omega_c_rad_per_m: None,
            omega_r_rad_per_m: None,
            omega_s_rad_per_m: None,
        })
    }

    /// SNCF spectrum of a quality with the tabulated parameters.
    pub fn sncf(quality: SncfQuality) -> Self {
        IrregularityModel::Sncf(SncfSpectrum {
            quality,
            a_m3: None,
            n0_cycles_per_m: None,
        })
    }

    /// A model by its command-line name (`fra4`, `b176-low`, …; case-insensitive).
    pub fn from_name(name: &str) -> Result<Self, IrregularityError> {
        let lower = name.trim().to_ascii_lowercase();
        let model = match lower.as_str() {
            "german-low" | "b176-low" => Self::german(DisturbanceLevel::Low),
            "german-high" | "b176-high" => Self::german(DisturbanceLevel::High),
            "sncf-good" => Self::sncf(SncfQuality::Good),
            "sncf-poor" => Self::sncf(SncfQuality::Poor),
            other => match other.strip_prefix("fra").and_then(|c| c.parse::<u8>().ok()) {
                Some(class @ 1..=6) => Self::fra(class),
                _ => {
                    return Err(IrregularityError::UnknownModel {
                        name: name.to_string(),
                        known: MODEL_NAMES
                            .iter()
                            .map(|(n, _)| *n)
                            .collect::<Vec<_>>()
                            .join(", "),
                    })
                }
            },
        };
        Ok(model)
    }

    /// A short human-readable label.
    pub fn label(&self) -> String {
        match self {
            IrregularityModel::Fra(f) => format!("FRA class {}", f.class),
            IrregularityModel::German(g) => format!("German/B176 {:?} disturbance", g.level),
            IrregularityModel::Sncf(s) => format!("SNCF {:?} track", s.quality),
        }
    }

    /// The four channel densities, in SI, under the given reading of the formulas.
    pub fn channel_psds(
        &self,
        sides: PublishedSides,
    ) -> Result<[ChannelPsd; 4], IrregularityError> {
        let psds = match self {
            IrregularityModel::Fra(f) => fra_psds(f)?,
            IrregularityModel::German(g) => german_psds(g)?,
            IrregularityModel::Sncf(s) => sncf_psds(s)?,
        };
        let factor = sides.factor();
        Ok(psds.map(|p| p.scaled(factor)))
    }
}

impl std::str::FromStr for IrregularityModel {
    type Err = IrregularityError;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Self::from_name(s)
    }
}

/// Closed-form one-sided PSD of one channel, SI (m²/(rad/m) at Ω in rad/m). `scale` is the
/// sidedness factor of [`PublishedSides`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ChannelPsd {
    /// G = scale · kA Ω_c² / (Ω² (Ω² + Ω_c²)) (FRA profile and alignment), `ka` = k·A in m²·rad/m.
    FraRollOff { ka: f64, omega_c: f64, scale: f64 },
    /// G = scale · 4kA Ω_c² / ((Ω² + Ω_c²)(Ω² + Ω_s²)) (FRA cross-level and gauge).
    FraBand {
        ka: f64,
        omega_c: f64,
        omega_s: f64,
        scale: f64,
    },
    /// G = scale · A Ω_c² / ((Ω² + Ω_r²)(Ω² + Ω_c²)) (German profile and alignment).
    GermanRollOff {
        a: f64,
        omega_c: f64,
        omega_r: f64,
        scale: f64,
    },
    /// G = scale · A Ω_c² Ω² / ((Ω² + Ω_r²)(Ω² + Ω_c²)(Ω² + Ω_s²)) (German gauge; cross-level with
    /// A = 4 A_v, see the module header).
    GermanBand {
        a: f64,
        omega_c: f64,
        omega_r: f64,
        omega_s: f64,
        scale: f64,
    },
    /// G(Ω) = scale · S(Ω/2π)/(2π), S(n) = A/(1 + n/n₀)³ in m³ at n in cycles/m (SNCF): the
    /// factor 1/(2π) keeps G dΩ = S dn.
    SncfCycles { a_m3: f64, n0: f64, scale: f64 },
    /// The model does not define this channel: zero.
    None,
}

impl ChannelPsd {
    fn scaled(self, factor: f64) -> Self {
        match self {
            ChannelPsd::FraRollOff { ka, omega_c, scale } => ChannelPsd::FraRollOff {
                ka,
                omega_c,
                scale: scale * factor,
            },
            ChannelPsd::FraBand {
                ka,
                omega_c,
                omega_s,
                scale,
            } => ChannelPsd::FraBand {
                ka,
                omega_c,
                omega_s,
                scale: scale * factor,
            },
            ChannelPsd::GermanRollOff {
                a,
                omega_c,
                omega_r,
                scale,
            } => ChannelPsd::GermanRollOff {
                a,
                omega_c,
                omega_r,
                scale: scale * factor,
            },
            ChannelPsd::GermanBand {
                a,
                omega_c,
                omega_r,
                omega_s,
                scale,
            } => ChannelPsd::GermanBand {
                a,
                omega_c,
                omega_r,
                omega_s,
                scale: scale * factor,
            },
            ChannelPsd::SncfCycles { a_m3, n0, scale } => ChannelPsd::SncfCycles {
                a_m3,
                n0,
                scale: scale * factor,
            },
            ChannelPsd::None => ChannelPsd::None,
        }
    }

    /// One-sided G(Ω), m²/(rad/m), at Ω in rad/m.
    pub fn density(&self, omega: f64) -> f64 {
        let w2 = omega * omega;
        match *self {
            ChannelPsd::FraRollOff { ka, omega_c, scale } => {
                scale * ka * omega_c * omega_c / (w2 * (w2 + omega_c * omega_c))
            }
            ChannelPsd::FraBand {
                ka,
                omega_c,
                omega_s,
                scale,
            } => {
                scale * 4.0 * ka * omega_c * omega_c
                    / ((w2 + omega_c * omega_c) * (w2 + omega_s * omega_s))
            }
            ChannelPsd::GermanRollOff {
                a,
                omega_c,
                omega_r,
                scale,
            } => {
                scale * a * omega_c * omega_c
                    / ((w2 + omega_r * omega_r) * (w2 + omega_c * omega_c))
            }
            ChannelPsd::GermanBand {
                a,
                omega_c,
                omega_r,
                omega_s,
                scale,
            } => {
                scale * a * omega_c * omega_c * w2
                    / ((w2 + omega_r * omega_r)
                        * (w2 + omega_c * omega_c)
                        * (w2 + omega_s * omega_s))
            }
            ChannelPsd::SncfCycles { a_m3, n0, scale } => {
                let n = omega / std::f64::consts::TAU;
                scale * a_m3 / (1.0 + n / n0).powi(3) / std::f64::consts::TAU
            }
            ChannelPsd::None => 0.0,
        }
    }

    /// Whether the model defines this channel.
    pub fn is_defined(&self) -> bool {
        !matches!(self, ChannelPsd::None)
    }
}

/// Tabulated FRA parameters of a class (REFERENCE.md §7.1): (A_v, A_a, Ω_s), cm²·rad/m, rad/m.
/// A_v CONFIRMED \[FRApy\]/\[TTB2D\]; A_a and Ω_s UNCONFIRMED.
fn fra_class_table(class: u8) -> Result<(f64, f64, f64), IrregularityError> {
    Ok(match class {
        1 => (1.2107, 3.3634, 0.6046),
        2 => (1.0181, 1.2107, 0.9308),
        3 => (0.6816, 0.4128, 0.8520),
        4 => (0.5376, 0.3027, 1.1312),
        5 => (0.2095, 0.0762, 0.8209),
        6 => (0.0339, 0.0339, 0.4380),
        _ => return Err(IrregularityError::UnknownFraClass { class }),
    })
}

/// FRA k, dimensionless (REFERENCE.md §7.1, CONFIRMED \[FRApy\], \[TTB2D\]).
const FRA_K: f64 = 0.25;
/// FRA Ω_c, rad/m (REFERENCE.md §7.1, CONFIRMED \[FRApy\], \[TTB2D\]; \[STEMirr\] has 0.8242).
const FRA_OMEGA_C: f64 = 0.8245;

fn positive(key: &'static str, value: f64) -> Result<f64, IrregularityError> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(IrregularityError::NonPositive { key, value })
    }
}

fn fra_psds(f: &FraSpectrum) -> Result<[ChannelPsd; 4], IrregularityError> {
    let (a_v_tab, a_a_tab, omega_s_tab) = fra_class_table(f.class)?;
    let a_v = positive("a_v_cm2_rad_per_m", f.a_v_cm2_rad_per_m.unwrap_or(a_v_tab))? * CM2;
    let a_a = positive("a_a_cm2_rad_per_m", f.a_a_cm2_rad_per_m.unwrap_or(a_a_tab))? * CM2;
    let a_g = match f.a_g_cm2_rad_per_m {
        Some(v) => positive("a_g_cm2_rad_per_m", v)? * CM2,
        None => a_v,
    };
    let omega_c = positive(
        "omega_c_rad_per_m",
        f.omega_c_rad_per_m.unwrap_or(FRA_OMEGA_C),
    )?;
    let omega_s = positive(
        "omega_s_rad_per_m",
        f.omega_s_rad_per_m.unwrap_or(omega_s_tab),
    )?;
    let k = positive("k", f.k.unwrap_or(FRA_K))?;
    let roll_off = |a: f64| ChannelPsd::FraRollOff {
        ka: k * a,
        omega_c,
        scale: 1.0,
    };
    let band = |a: f64| ChannelPsd::FraBand {
        ka: k * a,
        omega_c,
        omega_s,
        scale: 1.0,
    };
    Ok([roll_off(a_a), roll_off(a_v), band(a_g), band(a_v)])
}

/// German parameters (REFERENCE.md §7.2, CONFIRMED \[GERspec\]): Ω_c, Ω_r, Ω_s in rad/m.
const GERMAN_OMEGA_C: f64 = 0.8246;
const GERMAN_OMEGA_R: f64 = 0.0206;
const GERMAN_OMEGA_S: f64 = 0.438;

/// (A_a, A_v, A_g) in m²·rad/m by level (REFERENCE.md §7.2, CONFIRMED \[GERspec\]).
fn german_level_table(level: DisturbanceLevel) -> (f64, f64, f64) {
    match level {
        DisturbanceLevel::Low => (2.119e-7, 4.032e-7, 5.32e-8),
        DisturbanceLevel::High => (6.125e-7, 1.080e-6, 1.032e-7),
    }
}

fn german_psds(g: &GermanSpectrum) -> Result<[ChannelPsd; 4], IrregularityError> {
    let (a_a_tab, a_v_tab, a_g_tab) = german_level_table(g.level);
    let a_a = positive("a_a_m2_rad_per_m", g.a_a_m2_rad_per_m.unwrap_or(a_a_tab))?;
    let a_v = positive("a_v_m2_rad_per_m", g.a_v_m2_rad_per_m.unwrap_or(a_v_tab))?;
    let a_g = positive("a_g_m2_rad_per_m", g.a_g_m2_rad_per_m.unwrap_or(a_g_tab))?;
    let omega_c = positive(
        "omega_c_rad_per_m",
        g.omega_c_rad_per_m.unwrap_or(GERMAN_OMEGA_C),
    )?;
    let omega_r = positive(
        "omega_r_rad_per_m",
        g.omega_r_rad_per_m.unwrap_or(GERMAN_OMEGA_R),
    )?;
    let omega_s = positive(
        "omega_s_rad_per_m",
        g.omega_s_rad_per_m.unwrap_or(GERMAN_OMEGA_S),
    )?;
    let roll_off = |a: f64| ChannelPsd::GermanRollOff {
        a,
        omega_c,
        omega_r,
        scale: 1.0,
    };
    let band = |a: f64| ChannelPsd::GermanBand {
        a,
        omega_c,
        omega_r,
        omega_s,
        scale: 1.0,
    };
    // Cross-level: the published angle spectrum (A_v/b²) times (2b)² → 4 A_v (module header).
    Ok([roll_off(a_a), roll_off(a_v), band(a_g), band(4.0 * a_v)])
}

/// SNCF reference amplitude, m³, and n₀, cycles/m (REFERENCE.md §7.4, \[TTB2D\]):
/// A = 0.509·308e-6 (good) or 1.790·308e-6 (poor), n₀ = 0.0489.
const SNCF_A_BASE_M3: f64 = 308e-6;
const SNCF_N0: f64 = 0.0489;

fn sncf_psds(s: &SncfSpectrum) -> Result<[ChannelPsd; 4], IrregularityError> {
    let a_tab = match s.quality {
        SncfQuality::Good => 0.509 * SNCF_A_BASE_M3,
        SncfQuality::Poor => 1.790 * SNCF_A_BASE_M3,
    };
    let a_m3 = positive("a_m3", s.a_m3.unwrap_or(a_tab))?;
    let n0 = positive("n0_cycles_per_m", s.n0_cycles_per_m.unwrap_or(SNCF_N0))?;
    let vertical = ChannelPsd::SncfCycles {
        a_m3,
        n0,
        scale: 1.0,
    };
    Ok([
        ChannelPsd::None,
        vertical,
        ChannelPsd::None,
        ChannelPsd::None,
    ])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_listed_name_parses_and_resolves() {
        for (name, _) in MODEL_NAMES {
            let model = IrregularityModel::from_name(name).unwrap();
            let psds = model.channel_psds(PublishedSides::One).unwrap();
            // Every model defines at least the vertical profile, positive in the band.
            assert!(psds[Channel::Vertical.index()].density(0.5) > 0.0, "{name}");
        }
    }

    #[test]
    fn aliases_name_the_same_spectrum() {
        assert_eq!(
            IrregularityModel::from_name("b176-high").unwrap(),
            IrregularityModel::from_name("german-high").unwrap()
        );
    }
}
