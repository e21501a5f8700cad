//! Reprofiling policy: wheel limits by diameter (EN 15313 as tabulated in seed 002 Fig. 7,
//! tightened by operator limits), when a wheel must be turned, what turning costs in
//! diameter, and when a wheel is scrap.
//!
//! Seed 002 Fig. 7 (limit values in mm for a wheel of actual rolling diameter d):
//!
//! | measure | d ≤ 630 | 630 < d ≤ 760 | 760 < d ≤ 840 | d > 840 |
//! |---|---|---|---|---|
//! | Sh (flange height) min | 31.5 | 29.5 | 27.5 | 27.5 |
//! | Sh max | 36 | 36 | 36 | 36 |
//! | Sd (flange thickness) min | 27.5 | 27.5 | 25 | 22 |
//! | Sd max | 33 | 33 | 33 | 33 |
//! | qR min | 6.5 | 6.5 | 6.5 | 6.5 |
//!
//! REFERENCE.md §6.2 (from memory, UNCONFIRMED) gives Sh min 27.5 for every diameter; the
//! seed's figure is used here, as DESIGN.md says. Tram wheels (Sirio 660 mm, A32 630 mm) fall
//! in the small-wheel columns; EN 15313 is written for mainline wheelsets, so tram operators'
//! own limits (the operator keys) are the ones that usually bind.
//!
//! Turning: the diameter lost is `turning_base_loss_mm + turning_loss_per_sd_mm × (Sd_new −
//! Sd_worn)`, both operator figures (no seed gives them; the bundled fleets say what they
//! assume). Below the scrap diameter the wheel is replaced.

use crate::profile::measures::WheelMeasures;
use crate::profile::MM;

use super::error::FleetError;
use super::spec::ReprofilingSpec;

/// Limits for one wheel, m.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WheelLimits {
    pub sh_min: f64,
    pub sh_max: f64,
    pub sd_min: f64,
    pub sd_max: f64,
    pub qr_min: f64,
}

/// EN 15313 limits by rolling diameter (m), seed 002 Fig. 7.
pub fn en15313_limits(diameter_m: f64) -> WheelLimits {
    let d_mm = diameter_m / MM;
    let sh_min_mm = if d_mm <= 630.0 {
        31.5
    } else if d_mm <= 760.0 {
        29.5
    } else {
        27.5
    };
    let sd_min_mm = if d_mm <= 760.0 {
        27.5
    } else if d_mm <= 840.0 {
        25.0
    } else {
        22.0
    };
    WheelLimits {
        sh_min: sh_min_mm * MM,
        sh_max: 36.0 * MM,
        sd_min: sd_min_mm * MM,
        sd_max: 33.0 * MM,
        qr_min: 6.5 * MM,
    }
}

/// A measure outside its limit.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LimitBreach {
    pub measure: &'static str,
    /// Measured and limit values, m.
    pub value: f64,
    pub limit: f64,
}

/// Outcome of turning a wheel.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum TurningOutcome {
    /// Reprofiled to the new profile at this diameter, m.
    Reprofiled { diameter_m: f64, loss_m: f64 },
    /// The cut would go below the scrap diameter: the wheel is replaced.
    Scrapped { diameter_after_m: f64 },
}

/// A checked reprofiling policy, SI.
#[derive(Debug, Clone, PartialEq)]
pub struct ReprofilingPolicy {
    /// Whether EN 15313 applies (else only the operator limits).
    pub en15313: bool,
    /// Operator limits (m), each tightening the EN value where given.
    pub operator: OperatorLimits,
    pub interval_m: Option<f64>,
    pub turning_base_loss_m: f64,
    /// Diameter lost per metre of flange thickness restored (dimensionless).
    pub turning_loss_per_sd: f64,
    pub scrap_diameter_m: f64,
}

/// Optional operator limits, m.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct OperatorLimits {
    pub sd_min: Option<f64>,
    pub sd_max: Option<f64>,
    pub sh_min: Option<f64>,
    pub sh_max: Option<f64>,
    pub qr_min: Option<f64>,
}

/// Plausible limit values, mm: wheel measures of standard profiles lie well inside 0–50 mm.
const LIMIT_RANGE_MM: (f64, f64) = (0.0, 50.0);

impl ReprofilingPolicy {
    pub fn from_spec(spec: &ReprofilingSpec) -> Result<Self, FleetError> {
        let limit = |name: &str, v: Option<f64>| -> Result<Option<f64>, FleetError> {
            match v {
                Some(mm) if !(mm.is_finite() && mm > LIMIT_RANGE_MM.0 && mm < LIMIT_RANGE_MM.1) => {
                    Err(FleetError::value(
                        format!("reprofiling.{name}"),
                        mm,
                        "mm",
                        "a wheel limit must lie between 0 and 50 mm",
                    ))
                }
                other => Ok(other.map(|mm| mm * MM)),
            }
        };
        let operator = OperatorLimits {
            sd_min: limit("sd_min_mm", spec.sd_min_mm)?,
            sd_max: limit("sd_max_mm", spec.sd_max_mm)?,
            sh_min: limit("sh_min_mm", spec.sh_min_mm)?,
            sh_max: limit("sh_max_mm", spec.sh_max_mm)?,
            qr_min: limit("qr_min_mm", spec.qr_min_mm)?,
        };
        if let (Some(lo), Some(hi)) = (operator.sd_min, operator.sd_max) {
            if lo >= hi {
                return Err(FleetError::value(
                    "reprofiling.sd_min_mm",
                    lo / MM,
                    "mm",
                    "must be below sd_max_mm",
                ));
            }
        }
        if let (Some(lo), Some(hi)) = (operator.sh_min, operator.sh_max) {
            if lo >= hi {
                return Err(FleetError::value(
                    "reprofiling.sh_min_mm",
                    lo / MM,
                    "mm",
                    "must be below sh_max_mm",
                ));
            }
        }
        let non_negative = |name: &str, v: f64, unit: &'static str| {
            if v.is_finite() && v >= 0.0 {
                Ok(v)
            } else {
                Err(FleetError::value(
                    format!("reprofiling.{name}"),
                    v,
                    unit,
                    "must be finite and not negative",
                ))
            }
        };
        let interval_m = match spec.interval_km {
            Some(km) if !(km.is_finite() && km > 0.0) => {
                return Err(FleetError::value(
                    "reprofiling.interval_km",
                    km,
                    "km",
                    "must be positive",
                ))
            }
            other => other.map(|km| km * 1000.0),
        };
        let scrap = spec.scrap_diameter_mm;
        if !(scrap.is_finite() && scrap > 0.0) {
            return Err(FleetError::value(
                "reprofiling.scrap_diameter_mm",
                scrap,
                "mm",
                "must be positive",
            ));
        }
        Ok(ReprofilingPolicy {
            en15313: spec.limits == super::spec::LimitSet::En15313,
            operator,
            interval_m,
            turning_base_loss_m: non_negative(
                "turning_base_loss_mm",
                spec.turning_base_loss_mm,
                "mm",
            )? * MM,
            turning_loss_per_sd: non_negative(
                "turning_loss_per_sd_mm",
                spec.turning_loss_per_sd_mm,
                "mm/mm",
            )?,
            scrap_diameter_m: scrap * MM,
        })
    }

    /// The binding limits at a rolling diameter (m): the tighter of EN 15313 and the
    /// operator's at that diameter.
    pub fn limits(&self, diameter_m: f64) -> WheelLimits {
        let en = if self.en15313 {
            en15313_limits(diameter_m)
        } else {
            // No standard limit: each measure is bounded by the operator's value alone.
            WheelLimits {
                sh_min: 0.0,
                sh_max: f64::INFINITY,
                sd_min: 0.0,
                sd_max: f64::INFINITY,
                qr_min: 0.0,
            }
        };
        let o = &self.operator;
        WheelLimits {
            sh_min: o.sh_min.map_or(en.sh_min, |v| v.max(en.sh_min)),
            sh_max: o.sh_max.map_or(en.sh_max, |v| v.min(en.sh_max)),
            sd_min: o.sd_min.map_or(en.sd_min, |v| v.max(en.sd_min)),
            sd_max: o.sd_max.map_or(en.sd_max, |v| v.min(en.sd_max)),
            qr_min: o.qr_min.map_or(en.qr_min, |v| v.max(en.qr_min)),
        }
    }

    /// The measures outside their limits (empty: the wheel may run on).
    pub fn breaches(&self, m: &WheelMeasures, diameter_m: f64) -> Vec<LimitBreach> {
        let l = self.limits(diameter_m);
        let mut out = Vec::new();
        let mut check = |measure, value: f64, limit: f64, low: bool| {
            if (low && value < limit) || (!low && value > limit) {
                out.push(LimitBreach {
                    measure,
                    value,
                    limit,
                });
            }
        };
        check("Sh min", m.flange_height, l.sh_min, true);
        check("Sh max", m.flange_height, l.sh_max, false);
        check("Sd min", m.flange_thickness, l.sd_min, true);
        check("Sd max", m.flange_thickness, l.sd_max, false);
        check("qR min", m.qr, l.qr_min, true);
        out
    }

    /// Whether a wheel is due: a limit is breached, or the preventive interval has run out.
    pub fn due(&self, m: &WheelMeasures, diameter_m: f64, km_since_turning_m: f64) -> bool {
        !self.breaches(m, diameter_m).is_empty()
            || self.interval_m.is_some_and(|i| km_since_turning_m >= i)
    }

    /// Turning a wheel of diameter `diameter_m` whose flange thickness went from `sd_new_m`
    /// to `sd_worn_m` (`scrap_m`: the type's scrap diameter).
    pub fn turn(
        &self,
        diameter_m: f64,
        sd_new_m: f64,
        sd_worn_m: f64,
        scrap_m: f64,
    ) -> TurningOutcome {
        let restored = (sd_new_m - sd_worn_m).max(0.0);
        let loss_m = self.turning_base_loss_m + self.turning_loss_per_sd * restored;
        let after = diameter_m - loss_m;
        if after < scrap_m {
            TurningOutcome::Scrapped {
                diameter_after_m: after,
            }
        } else {
            TurningOutcome::Reprofiled {
                diameter_m: after,
                loss_m,
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn en15313_columns_of_seed_002_fig_7() {
        let small = en15313_limits(0.600);
        assert_eq!((small.sh_min / MM, small.sd_min / MM), (31.5, 27.5));
        let tram = en15313_limits(0.660);
        assert_eq!((tram.sh_min / MM, tram.sd_min / MM), (29.5, 27.5));
        let mid = en15313_limits(0.800);
        assert_eq!((mid.sh_min / MM, mid.sd_min / MM), (27.5, 25.0));
        let big = en15313_limits(0.920);
        assert_eq!(
            (big.sh_min / MM, big.sd_min / MM, big.qr_min / MM),
            (27.5, 22.0, 6.5)
        );
        // Boundaries belong to the smaller-wheel column ("d ≤ 760").
        assert_eq!(en15313_limits(0.760).sd_min / MM, 27.5);
        assert_eq!(en15313_limits(0.840).sd_min / MM, 25.0);
    }

    fn policy(sd_min_mm: Option<f64>) -> ReprofilingPolicy {
        ReprofilingPolicy::from_spec(&ReprofilingSpec {
            limits: super::super::spec::LimitSet::En15313,
            sd_min_mm,
            sd_max_mm: None,
            sh_min_mm: None,
            sh_max_mm: None,
            qr_min_mm: None,
            interval_km: None,
            turning_base_loss_mm: 2.0,
            turning_loss_per_sd_mm: 3.0,
            scrap_diameter_mm: 850.0,
        })
        .unwrap()
    }

    #[test]
    fn operator_limits_only_tighten() {
        let p = policy(Some(26.0));
        assert!((p.limits(0.920).sd_min / MM - 26.0).abs() < 1e-12);
        // Small wheels: EN's 27.5 is tighter than the operator's 26.
        assert!((p.limits(0.700).sd_min / MM - 27.5).abs() < 1e-12);
        let worn = WheelMeasures {
            flange_height: 0.030,
            flange_thickness: 0.0255,
            qr: 0.008,
        };
        let b = p.breaches(&worn, 0.920);
        assert_eq!(b.len(), 1);
        assert_eq!(b[0].measure, "Sd min");
    }

    #[test]
    fn turning_loss_and_scrap() {
        let p = policy(None);
        // 2 mm + 3 × (32.5 − 28.5) mm = 14 mm.
        match p.turn(0.900, 0.0325, 0.0285, 0.850) {
            TurningOutcome::Reprofiled { diameter_m, loss_m } => {
                assert!((loss_m - 0.014).abs() < 1e-12);
                assert!((diameter_m - 0.886).abs() < 1e-12);
            }
            other => panic!("{other:?}"),
        }
        assert!(matches!(
            p.turn(0.855, 0.0325, 0.0285, 0.850),
            TurningOutcome::Scrapped { .. }
        ));
    }
}
