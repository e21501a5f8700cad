//! Section definitions as they appear in scenario and section files, and their validation.
//!
//! A section is a sequence of elements — `straight`, `transition` (clothoid: curvature linear
//! in distance) and `arc` — read with serde from TOML. Keys carry their unit (`length_m`,
//! `radius_m`, `cant_mm`, `gauge_widening_mm`); they are converted to SI once, here, by
//! [`SectionSpec::resolve`], which checks every value and joins the elements into the
//! continuous states [`Section`](super::geometry::Section) is built from.
//!
//! Conventions (the track frame of DESIGN.md: x along the track, y to the left, z up):
//!
//! * **Curve direction by sign**: `radius_m > 0` is a left curve (the track turns towards
//!   +y, heading grows), `radius_m < 0` a right curve. Curvature κ = 1/R carries the sign.
//! * **Cant** in files is the raise of the outer rail, `0 ≤ cant_mm ≤ 200`. Inside the
//!   library it is signed like the curvature: u > 0 raises the right rail (banked for a left
//!   curve), u < 0 the left rail.
//! * **Transitions** ramp curvature, cant and gauge widening linearly from their start to
//!   their end state. A state not given in the file is taken from the neighbour (so the
//!   transition joins it); at the section's first or last joint a missing state is straight
//!   track (κ = 0, no cant, no widening). A given state must equal the neighbour's, or the file
//!   is rejected ([`SectionError::TransitionMismatch`]).
//! * Curvature may jump where a straight meets an arc directly (tram and old lines do this);
//!   cant may not (the rails are continuous), so such a joint with cant is rejected.
//! * Gauge widening is ramped in transitions from the neighbours only (no file key) and may
//!   step at other joints: a few millimetres of widening are run out over a short length in
//!   practice and we do not model that run-out.
//!
//! Not modelled: vertical alignment (gradients, vertical curves), non-clothoid transitions
//! (Bloss, sinusoid), cant ramps that do not coincide with a transition.

use serde::{Deserialize, Serialize};

use super::error::SectionError;
use super::geometry::{Element, ElementKind};

use crate::units::MM;

/// Tightest plausible radius, m. Trams are specified down to 15 m (e.g. the City Class tram's
/// 15 m minimum radius quoted by the Bath tram proposal, bathtrams.uk); mainline stock needs
/// ≳ 150 m. Anything tighter is almost surely a typo (mm for m, a missing digit).
pub const MIN_RADIUS_M: f64 = 15.0;

/// Largest accepted cant, mm. The German EBO allows 180 mm on standard-gauge lines
/// (de.wikipedia "Gleisüberhöhung", citing EBO); 200 mm leaves room for networks that allow a
/// little more (UNCONFIRMED: Shinkansen up to 200 mm, from memory). Above it is a typo.
pub const MAX_CANT_MM: f64 = 200.0;

/// Largest accepted gauge widening, mm. UNCONFIRMED (memory): the historic European maximum
/// gauge of 1470 mm for very tight curves, i.e. 35 mm over 1435 mm. A plausibility bound only.
pub const MAX_GAUGE_WIDENING_MM: f64 = 35.0;

/// Plausible nominal gauges, mm: from 500 mm (below the narrowest public 597/600 mm lines) to
/// 1700 mm (above the broadest, 1676 mm Indian gauge).
pub const GAUGE_RANGE_MM: (f64, f64) = (500.0, 1700.0);

/// Longest accepted element, m. The longest straight track in service, across the Nullarbor
/// Plain (Trans-Australian Railway), is 478 km (Wikipedia, "Trans-Australian Railway"); twice
/// that, rounded up, is a plausibility bound, not a model. It keeps a typo such as `1e300`
/// from reaching the geometry, whose quadrature and transition pieces grow with the length.
pub const MAX_ELEMENT_LENGTH_M: f64 = 1.0e6;

/// Most full turns one curved element may make. A spiral (helical) loop turns the line once
/// (e.g. the Brusio spiral viaduct, 360°); ten turns is a plausibility bound. The geometry's
/// quadrature uses one panel per 0.25 rad of turning, so this bounds its work per element.
pub const MAX_ELEMENT_TURNS: f64 = 10.0;

/// Rail inclination as "1 in n": n from 10 (steeper than any used; 1:20 and 1:40 are usual)
/// to infinity (upright rails, written `inf`).
pub const MIN_RAIL_INCLINATION_ONE_IN: f64 = 10.0;

fn default_gauge_mm() -> f64 {
    // Standard gauge, EN 13848-1 / UIC.
    1435.0
}
fn default_cant_base_mm() -> f64 {
    // Distance between the rail centre lines over which cant is measured for standard
    // gauge: 2b = 1.5 m (REFERENCE.md §7.2, b = 0.75 m; EN 13848-1 uses 1500 mm).
    1500.0
}
fn default_rail_inclination_one_in() -> f64 {
    // 1:40, the UIC/EN inclination for 60E1 on many European networks (REFERENCE.md Part 2
    // §3.6: the Manchester benchmark uses UIC60 at 1:40).
    40.0
}

/// One element of a section file (`[[element]]` tables, tagged by `kind`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum ElementSpec {
    /// Straight track: no curvature, no cant, no widening.
    Straight {
        length_m: f64,
        #[serde(default, skip_serializing_if = "Option::is_none")]
        rail_inclination_one_in: Option<f64>,
    },
    /// Clothoid transition: curvature, cant and widening linear in distance.
    Transition {
        length_m: f64,
        /// Signed radius where the transition starts (`inf` = straight); default: the
        /// previous element's.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        radius_start_m: Option<f64>,
        /// Signed radius where it ends; default: the next element's.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        radius_end_m: Option<f64>,
        /// Raise of the outer rail at the start, mm; default: the previous element's.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        cant_start_mm: Option<f64>,
        /// Raise of the outer rail at the end, mm; default: the next element's.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        cant_end_mm: Option<f64>,
        #[serde(default, skip_serializing_if = "Option::is_none")]
        rail_inclination_one_in: Option<f64>,
    },
    /// Circular arc of constant curvature and cant.
    Arc {
        length_m: f64,
        /// Signed radius: > 0 left curve, < 0 right curve.
        radius_m: f64,
        /// Raise of the outer rail, mm.
        #[serde(default)]
        cant_mm: f64,
        /// Gauge widening over the nominal gauge, mm.
        #[serde(default)]
        gauge_widening_mm: f64,
        #[serde(default, skip_serializing_if = "Option::is_none")]
        rail_inclination_one_in: Option<f64>,
    },
}

/// A section as written in a file: global keys and the element list.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SectionSpec {
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub name: Option<String>,
    #[serde(default = "default_gauge_mm")]
    pub nominal_gauge_mm: f64,
    /// Distance between rail centre lines over which cant is measured, mm.
    #[serde(default = "default_cant_base_mm")]
    pub cant_base_mm: f64,
    /// Default rail inclination "1 in n" for elements that do not give their own.
    #[serde(default = "default_rail_inclination_one_in")]
    pub rail_inclination_one_in: f64,
    #[serde(default)]
    pub start_x_m: f64,
    #[serde(default)]
    pub start_y_m: f64,
    /// Heading at s = 0, degrees anticlockwise from the x axis.
    #[serde(default)]
    pub start_heading_deg: f64,
    #[serde(rename = "element", default)]
    pub elements: Vec<ElementSpec>,
}

impl SectionSpec {
    /// A section of `elements` starting at the origin along x, with the file defaults:
    /// standard gauge, its cant base and the 1:40 rail inclination (the dynamics' own test
    /// and settling tracks).
    pub fn standard(name: &str, elements: Vec<ElementSpec>) -> Self {
        SectionSpec {
            name: Some(name.to_string()),
            nominal_gauge_mm: default_gauge_mm(),
            cant_base_mm: default_cant_base_mm(),
            rail_inclination_one_in: default_rail_inclination_one_in(),
            start_x_m: 0.0,
            start_y_m: 0.0,
            start_heading_deg: 0.0,
            elements,
        }
    }
}

/// Global, SI values of a validated section.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SectionFrame {
    pub nominal_gauge_m: f64,
    pub cant_base_m: f64,
    pub start_x_m: f64,
    pub start_y_m: f64,
    pub start_heading_rad: f64,
}

impl ElementSpec {
    /// The `kind` tag as written in files.
    pub fn kind_name(&self) -> &'static str {
        match self {
            ElementSpec::Straight { .. } => "straight",
            ElementSpec::Transition { .. } => "transition",
            ElementSpec::Arc { .. } => "arc",
        }
    }

    fn length_m(&self) -> f64 {
        match self {
            ElementSpec::Straight { length_m, .. }
            | ElementSpec::Transition { length_m, .. }
            | ElementSpec::Arc { length_m, .. } => *length_m,
        }
    }

    fn rail_inclination_one_in(&self) -> Option<f64> {
        match self {
            ElementSpec::Straight {
                rail_inclination_one_in,
                ..
            }
            | ElementSpec::Transition {
                rail_inclination_one_in,
                ..
            }
            | ElementSpec::Arc {
                rail_inclination_one_in,
                ..
            } => *rail_inclination_one_in,
        }
    }
}

/// A value at one end of an element before the joints are resolved.
#[derive(Debug, Clone, Copy, PartialEq)]
enum EndValue {
    /// Fixed by a straight or arc.
    Fixed(f64),
    /// Given explicitly at a transition end.
    Explicit(f64),
    /// A transition end left to its neighbour.
    Free,
}

impl EndValue {
    fn known(self) -> Option<f64> {
        match self {
            EndValue::Fixed(v) | EndValue::Explicit(v) => Some(v),
            EndValue::Free => None,
        }
    }
}

/// Which end of an element.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum End {
    Start,
    End,
}

impl SectionSpec {
    /// Validates every value and joins the elements into continuous SI states.
    pub fn resolve(&self) -> Result<(SectionFrame, Vec<Element>), SectionError> {
        if self.elements.is_empty() {
            return Err(SectionError::Empty);
        }
        let frame = self.frame()?;
        for (index, element) in self.elements.iter().enumerate() {
            check_element(index, element)?;
        }
        let curvature = self.resolve_curvature()?;
        let cant = self.resolve_cant(&curvature)?;
        let widening = self.resolve_widening()?;
        let mut elements = Vec::with_capacity(self.elements.len());
        let mut s = 0.0;
        for (index, spec) in self.elements.iter().enumerate() {
            check_turning(index, spec, curvature[index])?;
            let inclination = spec
                .rail_inclination_one_in()
                .unwrap_or(self.rail_inclination_one_in);
            elements.push(Element {
                kind: element_kind(spec),
                s_start_m: s,
                length_m: spec.length_m(),
                curvature_per_m: curvature[index],
                cant_m: cant[index],
                widening_m: widening[index],
                rail_inclination_rad: (1.0 / inclination).atan(),
            });
            s += spec.length_m();
        }
        Ok((frame, elements))
    }

    fn frame(&self) -> Result<SectionFrame, SectionError> {
        check_section_range(
            "nominal_gauge_mm",
            self.nominal_gauge_mm,
            GAUGE_RANGE_MM,
            "mm",
        )?;
        check_section_range(
            "cant_base_mm",
            self.cant_base_mm,
            (self.nominal_gauge_mm, self.nominal_gauge_mm + 200.0),
            "mm",
        )?;
        check_section_range(
            "rail_inclination_one_in",
            self.rail_inclination_one_in,
            (MIN_RAIL_INCLINATION_ONE_IN, f64::INFINITY),
            "",
        )?;
        for (key, value) in [
            ("start_x_m", self.start_x_m),
            ("start_y_m", self.start_y_m),
            ("start_heading_deg", self.start_heading_deg),
        ] {
            if !value.is_finite() {
                return Err(SectionError::SectionValueOutOfRange {
                    key,
                    value,
                    min: f64::MIN,
                    max: f64::MAX,
                    unit: "",
                });
            }
        }
        Ok(SectionFrame {
            nominal_gauge_m: self.nominal_gauge_mm * MM,
            cant_base_m: self.cant_base_mm * MM,
            start_x_m: self.start_x_m,
            start_y_m: self.start_y_m,
            start_heading_rad: self.start_heading_deg.to_radians(),
        })
    }

    /// Curvature (1/m) at both ends of every element.
    fn resolve_curvature(&self) -> Result<Vec<[f64; 2]>, SectionError> {
        let ends: Vec<[EndValue; 2]> = self.elements.iter().map(curvature_ends).collect();
        self.join_ends(&ends, JoinedQuantity::Curvature)
    }

    /// Signed cant (m) at both ends of every element, given the resolved curvature.
    fn resolve_cant(&self, curvature: &[[f64; 2]]) -> Result<Vec<[f64; 2]>, SectionError> {
        let mut ends = Vec::with_capacity(self.elements.len());
        for (index, spec) in self.elements.iter().enumerate() {
            ends.push(cant_ends(index, spec, curvature[index])?);
        }
        self.join_ends(&ends, JoinedQuantity::Cant)
    }

    /// Gauge widening (m) at both ends; transitions ramp between their neighbours.
    fn resolve_widening(&self) -> Result<Vec<[f64; 2]>, SectionError> {
        let ends: Vec<[EndValue; 2]> = self.elements.iter().map(widening_ends).collect();
        self.join_ends(&ends, JoinedQuantity::Widening)
    }

    /// Resolves every joint between consecutive elements (and the two section edges).
    fn join_ends(
        &self,
        ends: &[[EndValue; 2]],
        quantity: JoinedQuantity,
    ) -> Result<Vec<[f64; 2]>, SectionError> {
        let n = ends.len();
        let mut out = vec![[0.0; 2]; n];
        // Section edges: a free end is straight track with nothing on it.
        out[0][0] = ends[0][0].known().unwrap_or(0.0);
        out[n - 1][1] = ends[n - 1][1].known().unwrap_or(0.0);
        for i in 0..n.saturating_sub(1) {
            let value = self.join(i, ends[i][1], ends[i + 1][0], quantity)?;
            out[i][1] = value;
            out[i + 1][0] = value;
        }
        for (i, spec) in self.elements.iter().enumerate() {
            // Fixed elements keep their own values at both ends even where the joint steps.
            if !matches!(spec, ElementSpec::Transition { .. }) {
                out[i] = [
                    ends[i][0].known().unwrap_or(0.0),
                    ends[i][1].known().unwrap_or(0.0),
                ];
            }
        }
        Ok(out)
    }

    /// The value at the joint of element `i` (its end) and `i + 1` (its start).
    fn join(
        &self,
        i: usize,
        before: EndValue,
        after: EndValue,
        quantity: JoinedQuantity,
    ) -> Result<f64, SectionError> {
        match (before, after) {
            (EndValue::Free, EndValue::Free) => {
                if quantity == JoinedQuantity::Widening {
                    // Widening has no file key at transitions: where two transitions meet,
                    // the joint has no widening.
                    return Ok(0.0);
                }
                Err(SectionError::AdjacentTransitionsUnresolved {
                    index: i,
                    next: i + 1,
                    key: quantity.key(End::End),
                })
            }
            (EndValue::Free, known) => Ok(known.known().unwrap_or(0.0)),
            (known, EndValue::Free) => Ok(known.known().unwrap_or(0.0)),
            (EndValue::Fixed(a), EndValue::Fixed(b)) => {
                if quantity == JoinedQuantity::Cant && !nearly_equal(a, b) {
                    return Err(SectionError::CantJump {
                        index: i,
                        kind: self.elements[i].kind_name(),
                        next: i + 1,
                        next_kind: self.elements[i + 1].kind_name(),
                        before_mm: a / MM,
                        after_mm: b / MM,
                    });
                }
                Ok(a)
            }
            (EndValue::Explicit(a), other) => {
                self.check_mismatch(i, End::End, a, i + 1, "next", other.known(), quantity)
            }
            (other, EndValue::Explicit(b)) => {
                self.check_mismatch(i + 1, End::Start, b, i, "previous", other.known(), quantity)
            }
        }
    }

    /// A transition's explicit end value must equal its neighbour's.
    #[allow(clippy::too_many_arguments)]
    fn check_mismatch(
        &self,
        index: usize,
        end: End,
        value: f64,
        neighbour_index: usize,
        neighbour: &'static str,
        neighbour_value: Option<f64>,
        quantity: JoinedQuantity,
    ) -> Result<f64, SectionError> {
        let Some(other) = neighbour_value else {
            return Ok(value);
        };
        if nearly_equal(value, other) {
            return Ok(value);
        }
        let key = quantity.key(end);
        Err(match quantity {
            JoinedQuantity::Curvature => SectionError::TransitionMismatch {
                index,
                key,
                value_per_km: value * 1000.0,
                neighbour,
                neighbour_index,
                neighbour_kind: self.elements[neighbour_index].kind_name(),
                neighbour_per_km: other * 1000.0,
            },
            JoinedQuantity::Cant | JoinedQuantity::Widening => {
                SectionError::TransitionCantMismatch {
                    index,
                    key,
                    value: value.abs() / MM,
                    neighbour,
                    neighbour_index,
                    neighbour_mm: other.abs() / MM,
                }
            }
        })
    }
}

/// The quantity being joined, for error keys.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum JoinedQuantity {
    Curvature,
    Cant,
    Widening,
}

impl JoinedQuantity {
    fn key(self, end: End) -> &'static str {
        match (self, end) {
            (JoinedQuantity::Curvature, End::Start) => "radius_start_m",
            (JoinedQuantity::Curvature, End::End) => "radius_end_m",
            (JoinedQuantity::Cant, End::Start) => "cant_start_mm",
            (JoinedQuantity::Cant, End::End) => "cant_end_mm",
            (JoinedQuantity::Widening, _) => "gauge_widening_mm",
        }
    }
}

/// Equality of joint values written by a user: identical numbers, or equal to 1 ppm (a radius
/// typed twice the same way gives the same curvature; 1 ppm absorbs rounding of 1/R).
fn nearly_equal(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-12 + 1e-6 * a.abs().max(b.abs())
}

fn element_kind(spec: &ElementSpec) -> ElementKind {
    match spec {
        ElementSpec::Straight { .. } => ElementKind::Straight,
        ElementSpec::Transition { .. } => ElementKind::Transition,
        ElementSpec::Arc { .. } => ElementKind::Arc,
    }
}

/// Curvature from a signed radius; ±inf is straight.
fn curvature_of(radius_m: f64) -> f64 {
    if radius_m.is_infinite() {
        0.0
    } else {
        1.0 / radius_m
    }
}

fn curvature_ends(spec: &ElementSpec) -> [EndValue; 2] {
    match spec {
        ElementSpec::Straight { .. } => [EndValue::Fixed(0.0); 2],
        ElementSpec::Arc { radius_m, .. } => [EndValue::Fixed(curvature_of(*radius_m)); 2],
        ElementSpec::Transition {
            radius_start_m,
            radius_end_m,
            ..
        } => [
            radius_start_m.map_or(EndValue::Free, |r| EndValue::Explicit(curvature_of(r))),
            radius_end_m.map_or(EndValue::Free, |r| EndValue::Explicit(curvature_of(r))),
        ],
    }
}

/// Signed cant ends; an explicit magnitude takes the sign of the curvature at its end.
fn cant_ends(
    index: usize,
    spec: &ElementSpec,
    curvature: [f64; 2],
) -> Result<[EndValue; 2], SectionError> {
    match spec {
        ElementSpec::Straight { .. } => Ok([EndValue::Fixed(0.0); 2]),
        ElementSpec::Arc {
            radius_m, cant_mm, ..
        } => Ok([EndValue::Fixed(radius_m.signum() * cant_mm * MM); 2]),
        ElementSpec::Transition {
            cant_start_mm,
            cant_end_mm,
            ..
        } => {
            let start = signed_cant(index, "cant_start_mm", *cant_start_mm, curvature[0])?;
            let end = signed_cant(index, "cant_end_mm", *cant_end_mm, curvature[1])?;
            Ok([start, end])
        }
    }
}

fn signed_cant(
    index: usize,
    key: &'static str,
    cant_mm: Option<f64>,
    curvature: f64,
) -> Result<EndValue, SectionError> {
    let Some(cant_mm) = cant_mm else {
        return Ok(EndValue::Free);
    };
    if curvature == 0.0 && cant_mm != 0.0 {
        return Err(SectionError::CantOnStraight {
            index,
            kind: "transition",
            key,
            value: cant_mm,
        });
    }
    Ok(EndValue::Explicit(curvature.signum() * cant_mm * MM))
}

fn widening_ends(spec: &ElementSpec) -> [EndValue; 2] {
    match spec {
        ElementSpec::Straight { .. } => [EndValue::Fixed(0.0); 2],
        ElementSpec::Arc {
            gauge_widening_mm, ..
        } => [EndValue::Fixed(gauge_widening_mm * MM); 2],
        ElementSpec::Transition { .. } => [EndValue::Free; 2],
    }
}

fn check_section_range(
    key: &'static str,
    value: f64,
    (min, max): (f64, f64),
    unit: &'static str,
) -> Result<(), SectionError> {
    if value.is_nan() || value < min || value > max {
        return Err(SectionError::SectionValueOutOfRange {
            key,
            value,
            min,
            max,
            unit,
        });
    }
    Ok(())
}

/// Checks the values of one element on their own (joints are checked later).
fn check_element(index: usize, spec: &ElementSpec) -> Result<(), SectionError> {
    let kind = spec.kind_name();
    let length = spec.length_m();
    check_finite(index, kind, "length_m", length)?;
    if length <= 0.0 {
        return Err(SectionError::NonPositiveLength {
            index,
            kind,
            value: length,
        });
    }
    if length > MAX_ELEMENT_LENGTH_M {
        return Err(SectionError::TooLong {
            index,
            kind,
            value: length,
            max_m: MAX_ELEMENT_LENGTH_M,
        });
    }
    if let Some(n) = spec.rail_inclination_one_in() {
        if n.is_nan() || n < MIN_RAIL_INCLINATION_ONE_IN {
            return Err(SectionError::SectionValueOutOfRange {
                key: "rail_inclination_one_in",
                value: n,
                min: MIN_RAIL_INCLINATION_ONE_IN,
                max: f64::INFINITY,
                unit: "",
            });
        }
    }
    match spec {
        ElementSpec::Straight { .. } => Ok(()),
        ElementSpec::Arc {
            radius_m,
            cant_mm,
            gauge_widening_mm,
            ..
        } => {
            check_finite(index, kind, "radius_m", *radius_m)?;
            check_radius(index, kind, "radius_m", *radius_m)?;
            check_cant(index, kind, "cant_mm", *cant_mm)?;
            check_widening(index, kind, "gauge_widening_mm", *gauge_widening_mm)
        }
        ElementSpec::Transition {
            radius_start_m,
            radius_end_m,
            cant_start_mm,
            cant_end_mm,
            ..
        } => {
            for (key, radius) in [
                ("radius_start_m", radius_start_m),
                ("radius_end_m", radius_end_m),
            ] {
                if let Some(r) = radius {
                    if r.is_nan() {
                        return Err(SectionError::NotFinite {
                            index,
                            kind,
                            key,
                            value: *r,
                        });
                    }
                    check_radius(index, kind, key, *r)?;
                }
            }
            for (key, cant) in [
                ("cant_start_mm", cant_start_mm),
                ("cant_end_mm", cant_end_mm),
            ] {
                if let Some(c) = cant {
                    check_cant(index, kind, key, *c)?;
                }
            }
            Ok(())
        }
    }
}

/// Refuses an element that turns the track more than [`MAX_ELEMENT_TURNS`] full turns (its
/// largest curvature times its length bounds the turning from above).
fn check_turning(
    index: usize,
    spec: &ElementSpec,
    curvature: [f64; 2],
) -> Result<(), SectionError> {
    let curvature_per_m = curvature[0].abs().max(curvature[1].abs());
    let turns = curvature_per_m * spec.length_m() / std::f64::consts::TAU;
    if turns > MAX_ELEMENT_TURNS {
        return Err(SectionError::TooMuchTurning {
            index,
            kind: spec.kind_name(),
            length_m: spec.length_m(),
            curvature_per_m,
            turns,
            max_turns: MAX_ELEMENT_TURNS,
        });
    }
    Ok(())
}

fn check_finite(
    index: usize,
    kind: &'static str,
    key: &'static str,
    value: f64,
) -> Result<(), SectionError> {
    if value.is_finite() {
        Ok(())
    } else {
        Err(SectionError::NotFinite {
            index,
            kind,
            key,
            value,
        })
    }
}

fn check_radius(
    index: usize,
    kind: &'static str,
    key: &'static str,
    radius_m: f64,
) -> Result<(), SectionError> {
    if radius_m.abs() < MIN_RADIUS_M {
        return Err(SectionError::RadiusTooSmall {
            index,
            kind,
            key,
            value: radius_m,
            min_m: MIN_RADIUS_M,
        });
    }
    Ok(())
}

fn check_cant(
    index: usize,
    kind: &'static str,
    key: &'static str,
    cant_mm: f64,
) -> Result<(), SectionError> {
    check_finite(index, kind, key, cant_mm)?;
    if !(0.0..=MAX_CANT_MM).contains(&cant_mm) {
        return Err(SectionError::CantOutOfRange {
            index,
            kind,
            key,
            value: cant_mm,
            max_mm: MAX_CANT_MM,
        });
    }
    Ok(())
}

fn check_widening(
    index: usize,
    kind: &'static str,
    key: &'static str,
    widening_mm: f64,
) -> Result<(), SectionError> {
    check_finite(index, kind, key, widening_mm)?;
    if !(0.0..=MAX_GAUGE_WIDENING_MM).contains(&widening_mm) {
        return Err(SectionError::WideningOutOfRange {
            index,
            kind,
            key,
            value: widening_mm,
            max_mm: MAX_GAUGE_WIDENING_MM,
        });
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn infinite_radius_is_straight_and_sign_is_the_side() {
        assert_eq!(curvature_of(f64::INFINITY), 0.0);
        assert_eq!(curvature_of(f64::NEG_INFINITY), 0.0);
        assert_eq!(curvature_of(-250.0), -0.004);
    }

    #[test]
    fn joint_equality_absorbs_only_rounding() {
        assert!(nearly_equal(1.0 / 300.0, 1.0 / 300.000_000_1));
        assert!(!nearly_equal(1.0 / 300.0, 1.0 / 301.0));
        assert!(nearly_equal(0.0, 0.0) && !nearly_equal(0.0, 1e-9));
    }

    #[test]
    fn explicit_straight_end_written_as_inf_is_accepted() {
        let spec: SectionSpec = toml::from_str(
            "[[element]]\nkind = \"transition\"\nlength_m = 50.0\nradius_start_m = \
                inf\n[[element]]\nkind = \"arc\"\nlength_m = 5.0\nradius_m = 500.0\n",
        )
        .unwrap();
        let (_, elements) = spec.resolve().unwrap();
        assert_eq!(elements[0].curvature_per_m, [0.0, 1.0 / 500.0]);
    }
}
