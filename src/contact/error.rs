//! Errors of the contact module. Each variant carries the offending value and what it was,
//! so that a caller (the CLI, the planner's failure records) can say exactly what went wrong.
//! Numerical "no contact" situations are errors here too: they are never turned into NaN.

use crate::profile::ProfileKind;

/// Which wheel of the wheelset (track frame: y to the left).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Side {
    Left,
    Right,
}

impl Side {
    /// +1 for the left side, −1 for the right: a profile point at lateral `y` (profile frame,
    /// to the field side) lies at track lateral `sign·(e + y)`.
    pub fn sign(self) -> f64 {
        match self {
            Side::Left => 1.0,
            Side::Right => -1.0,
        }
    }

    pub fn index(self) -> usize {
        match self {
            Side::Left => 0,
            Side::Right => 1,
        }
    }

    pub const BOTH: [Side; 2] = [Side::Left, Side::Right];
}

impl std::fmt::Display for Side {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Side::Left => "left",
            Side::Right => "right",
        })
    }
}

/// Why a contact computation could not be done.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ContactError {
    #[error("{what} must be positive, got {value}")]
    NonPositive { what: &'static str, value: f64 },
    #[error("{what} must be finite, got {value}")]
    NonFinite { what: &'static str, value: f64 },
    #[error("{what} = {value} is outside the allowed range [{min}, {max}]")]
    OutOfRange {
        what: &'static str,
        value: f64,
        min: f64,
        max: f64,
    },
    #[error("the patch grid must have at least one cell in each direction, got {nx} × {ny}")]
    EmptyGrid { nx: usize, ny: usize },
    #[error("{what} grid {nx} × {ny} exceeds the limit of {max} cells")]
    GridTooLarge {
        what: &'static str,
        nx: usize,
        ny: usize,
        max: usize,
    },
    #[error(
        "the relative curvatures (rolling {rolling} 1/m, lateral {lateral} 1/m) are not both \
         positive: the contact is conformal or concave there and has no Hertzian solution; use \
         the Kik–Piotrowski model"
    )]
    NonHertzian { rolling: f64, lateral: f64 },
    #[error("expected a {expected} profile, got a {found} profile")]
    WrongKind {
        expected: ProfileKind,
        found: ProfileKind,
    },
    #[error(
        "the {side} wheel and rail profiles do not overlap laterally at a wheelset shift of \
         {shift_mm:.3} mm: they can never touch there"
    )]
    NoOverlap { side: Side, shift_mm: f64 },
    #[error(
        "no wheelset roll in ±{max_roll_rad} rad puts both wheels on their rails at a shift of \
         {shift_mm:.3} mm"
    )]
    RollNotFound { shift_mm: f64, max_roll_rad: f64 },
    #[error(
        "the rail profile has no point {depth_mm} mm below its top, so the gauge point is \
        undefined"
    )]
    NoGaugePoint { depth_mm: f64 },
    #[error(
        "lateral shift {shift_mm:.4} mm is outside the contact table's range \
         [{min_mm:.4}, {max_mm:.4}] mm"
    )]
    ShiftOutsideTable {
        shift_mm: f64,
        min_mm: f64,
        max_mm: f64,
    },
    #[error("the separation function has no interpenetration: no Kik–Piotrowski patch")]
    NoInterpenetration,
    #[error("{what} did not converge after {iterations} iterations")]
    NoConvergence {
        what: &'static str,
        iterations: usize,
    },
}

/// Checks that `value` is finite and > 0.
pub(crate) fn positive(what: &'static str, value: f64) -> Result<f64, ContactError> {
    if !value.is_finite() {
        return Err(ContactError::NonFinite { what, value });
    }
    if value <= 0.0 {
        return Err(ContactError::NonPositive { what, value });
    }
    Ok(value)
}

/// Checks that `value` is finite.
pub(crate) fn finite(what: &'static str, value: f64) -> Result<f64, ContactError> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(ContactError::NonFinite { what, value })
    }
}

/// Checks `min ≤ value ≤ max` (and finiteness).
pub(crate) fn in_range(
    what: &'static str,
    value: f64,
    min: f64,
    max: f64,
) -> Result<f64, ContactError> {
    finite(what, value)?;
    if value < min || value > max {
        return Err(ContactError::OutOfRange {
            what,
            value,
            min,
            max,
        });
    }
    Ok(value)
}
