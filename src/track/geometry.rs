//! Section geometry queried by distance: curvature, cant, their derivatives, heading, plan
//! position, gauge and rail inclination at any s along a validated section.
//!
//! Every element (straight, clothoid transition, arc) is held in one form: curvature κ, signed
//! cant u and gauge widening w each linear in the local distance t = s − s_start over the
//! element (constant for straights and arcs). Hence, in the track frame (x along the track at
//! s = 0 when the start heading is 0, y to the left):
//!
//! * heading θ(t) = θ₀ + κ₀ t + (κ₁ − κ₀) t² / (2L), exact;
//! * plan position (x, y)(t) = (x₀, y₀) + ∫₀ᵗ (cos θ, sin θ) dτ, integrated by composite
//!   5-point Gauss–Legendre quadrature with panels short enough that θ turns by at most
//!   0.25 rad per panel (error of that rule ~ (0.25)¹⁰/10! relative, i.e. < 1e-12: far below
//!   any survey tolerance). The clothoid closed form (Fresnel integrals) is used only in the
//!   tests, as the independent reference.
//!
//! Units: SI throughout (m, rad, 1/m). Cant u is a height difference of the rails in m,
//! positive when the right rail is higher (banked for a left curve, κ > 0); its angle is
//! asin(u / cant base), the cant base being the rail-centre distance (1.5 m for standard
//! gauge). Derivatives are those of the element containing s; at joints the element starting
//! there is used (intervals are half-open, the last element is closed at the section end).

use std::path::Path;

use super::element::{SectionFrame, SectionSpec};
use super::error::{OutOfSection, SectionError, SectionFileError};

/// What an element is (its file `kind`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ElementKind {
    Straight,
    Transition,
    Arc,
}

/// One validated element: linear curvature, cant and widening between its two ends.
#[derive(Debug, Clone, PartialEq)]
pub struct Element {
    pub kind: ElementKind,
    /// Distance of its start from the section start, m.
    pub s_start_m: f64,
    pub length_m: f64,
    /// Signed curvature at start and end, 1/m (> 0 left).
    pub curvature_per_m: [f64; 2],
    /// Signed cant at start and end, m (> 0 right rail higher).
    pub cant_m: [f64; 2],
    /// Gauge widening at start and end, m.
    pub widening_m: [f64; 2],
    /// Rail inclination (towards the track centre), rad.
    pub rail_inclination_rad: f64,
}

impl Element {
    /// Distance of its end from the section start, m.
    pub fn s_end_m(&self) -> f64 {
        self.s_start_m + self.length_m
    }

    fn fraction(&self, t: f64) -> f64 {
        t / self.length_m
    }

    fn curvature_at(&self, t: f64) -> f64 {
        lerp(self.curvature_per_m, self.fraction(t))
    }

    /// dκ/ds, 1/m².
    fn curvature_rate(&self) -> f64 {
        (self.curvature_per_m[1] - self.curvature_per_m[0]) / self.length_m
    }

    fn cant_at(&self, t: f64) -> f64 {
        lerp(self.cant_m, self.fraction(t))
    }

    /// du/ds, m/m.
    fn cant_rate(&self) -> f64 {
        (self.cant_m[1] - self.cant_m[0]) / self.length_m
    }

    fn widening_at(&self, t: f64) -> f64 {
        lerp(self.widening_m, self.fraction(t))
    }

    /// Heading change from the element start to local distance t, rad.
    fn heading_change(&self, t: f64) -> f64 {
        self.curvature_per_m[0] * t + 0.5 * self.curvature_rate() * t * t
    }

    /// Plan displacement from the element start to local distance t, for start heading θ₀.
    fn displacement(&self, heading_start: f64, t: f64) -> (f64, f64) {
        let max_curvature = self.curvature_per_m[0]
            .abs()
            .max(self.curvature_per_m[1].abs());
        // Panels: at most 0.25 rad of turning each (see the module header).
        let panels = ((max_curvature * t) / MAX_TURN_PER_PANEL_RAD)
            .ceil()
            .max(1.0) as usize;
        let h = t / panels as f64;
        let mut dx = 0.0;
        let mut dy = 0.0;
        for p in 0..panels {
            let centre = (p as f64 + 0.5) * h;
            for (node, weight) in gauss_legendre_5() {
                let tau = centre + 0.5 * h * node;
                let theta = heading_start + self.heading_change(tau);
                dx += weight * theta.cos();
                dy += weight * theta.sin();
            }
        }
        (0.5 * h * dx, 0.5 * h * dy)
    }
}

/// Largest heading change over one quadrature panel, rad (see the module header).
const MAX_TURN_PER_PANEL_RAD: f64 = 0.25;

/// Nodes and weights of the 5-point Gauss–Legendre rule on [−1, 1], from their closed forms
/// (roots of P₅: 0, ±⅓√(5 ∓ 2√(10/7)); weights 128/225, (322 ± 13√70)/900).
fn gauss_legendre_5() -> [(f64, f64); 5] {
    let inner = (5.0 - 2.0 * (10.0_f64 / 7.0).sqrt()).sqrt() / 3.0;
    let outer = (5.0 + 2.0 * (10.0_f64 / 7.0).sqrt()).sqrt() / 3.0;
    let w_inner = (322.0 + 13.0 * 70.0_f64.sqrt()) / 900.0;
    let w_outer = (322.0 - 13.0 * 70.0_f64.sqrt()) / 900.0;
    [
        (-outer, w_outer),
        (-inner, w_inner),
        (0.0, 128.0 / 225.0),
        (inner, w_inner),
        (outer, w_outer),
    ]
}

fn lerp(ends: [f64; 2], f: f64) -> f64 {
    ends[0] + (ends[1] - ends[0]) * f
}

/// Plan pose at an element start.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Pose {
    x_m: f64,
    y_m: f64,
    heading_rad: f64,
}

/// Everything known about the track at one distance s.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrackPoint {
    pub s_m: f64,
    pub element_index: usize,
    pub kind: ElementKind,
    /// Signed curvature, 1/m (> 0 left curve).
    pub curvature_per_m: f64,
    /// dκ/ds, 1/m².
    pub curvature_rate_per_m2: f64,
    /// Signed cant, m (> 0 right rail higher).
    pub cant_m: f64,
    /// du/ds, m/m (the cant ramp gradient).
    pub cant_rate: f64,
    /// Roll angle of the track plane, asin(cant / cant base), rad (> 0 banked to the left).
    pub cant_angle_rad: f64,
    /// Heading, rad anticlockwise from the x axis.
    pub heading_rad: f64,
    pub x_m: f64,
    pub y_m: f64,
    /// Nominal gauge plus widening, m.
    pub gauge_m: f64,
    pub gauge_widening_m: f64,
    pub rail_inclination_rad: f64,
}

/// A validated section: elements joined into continuous curvature-cant-heading states.
#[derive(Debug, Clone, PartialEq)]
pub struct Section {
    name: Option<String>,
    frame: SectionFrame,
    elements: Vec<Element>,
    starts: Vec<Pose>,
    length_m: f64,
}

/// Slack for distances computed by callers, m: s within this of an end is taken as the end.
const S_SLACK_M: f64 = 1e-9;

impl Section {
    /// Validates a section definition and builds its geometry.
    pub fn new(spec: &SectionSpec) -> Result<Self, SectionError> {
        let (frame, elements) = spec.resolve()?;
        let mut starts = Vec::with_capacity(elements.len());
        let mut pose = Pose {
            x_m: frame.start_x_m,
            y_m: frame.start_y_m,
            heading_rad: frame.start_heading_rad,
        };
        for element in &elements {
            starts.push(pose);
            let (dx, dy) = element.displacement(pose.heading_rad, element.length_m);
            pose = Pose {
                x_m: pose.x_m + dx,
                y_m: pose.y_m + dy,
                heading_rad: pose.heading_rad + element.heading_change(element.length_m),
            };
        }
        let length_m = elements.last().map_or(0.0, Element::s_end_m);
        Ok(Section {
            name: spec.name.clone(),
            frame,
            elements,
            starts,
            length_m,
        })
    }

    /// Parses a section from TOML text (the format of `SectionSpec`).
    pub fn from_toml_str(text: &str) -> Result<Self, SectionFileError> {
        Self::parse(text, Path::new("<text>"))
    }

    /// Parses section text read from `path` (named in errors; nothing is read from it).
    pub fn from_toml_str_named(text: &str, path: &Path) -> Result<Self, SectionFileError> {
        Self::parse(text, path)
    }

    /// Reads and validates a section file.
    pub fn load(path: &Path) -> Result<Self, SectionFileError> {
        let text = std::fs::read_to_string(path).map_err(|source| SectionFileError::Io {
            path: path.to_path_buf(),
            source,
        })?;
        Self::parse(&text, path)
    }

    fn parse(text: &str, path: &Path) -> Result<Self, SectionFileError> {
        let spec: SectionSpec = toml::from_str(text).map_err(|e| SectionFileError::Syntax {
            path: path.to_path_buf(),
            message: e.to_string(),
        })?;
        Section::new(&spec).map_err(|source| SectionFileError::Invalid {
            path: path.to_path_buf(),
            source,
        })
    }

    pub fn name(&self) -> Option<&str> {
        self.name.as_deref()
    }

    /// Total length, m.
    pub fn length_m(&self) -> f64 {
        self.length_m
    }

    pub fn elements(&self) -> &[Element] {
        &self.elements
    }

    /// Nominal gauge (without widening), m.
    pub fn nominal_gauge_m(&self) -> f64 {
        self.frame.nominal_gauge_m
    }

    /// Rail-centre distance over which cant is measured, m.
    pub fn cant_base_m(&self) -> f64 {
        self.frame.cant_base_m
    }

    /// Index of the element containing s (half-open intervals, last one closed).
    fn element_index(&self, s_m: f64) -> usize {
        let after = self.elements.partition_point(|e| e.s_start_m <= s_m);
        after.saturating_sub(1)
    }

    /// The track at distance `s_m` from the section start.
    pub fn point(&self, s_m: f64) -> Result<TrackPoint, OutOfSection> {
        if !(s_m >= -S_SLACK_M && s_m <= self.length_m + S_SLACK_M) {
            return Err(OutOfSection {
                s_m,
                length_m: self.length_m,
            });
        }
        let s_m = s_m.clamp(0.0, self.length_m);
        let index = self.element_index(s_m);
        let element = &self.elements[index];
        let start = self.starts[index];
        let t = (s_m - element.s_start_m).clamp(0.0, element.length_m);
        let (dx, dy) = element.displacement(start.heading_rad, t);
        let cant_m = element.cant_at(t);
        let widening = element.widening_at(t);
        Ok(TrackPoint {
            s_m,
            element_index: index,
            kind: element.kind,
            curvature_per_m: element.curvature_at(t),
            curvature_rate_per_m2: element.curvature_rate(),
            cant_m,
            cant_rate: element.cant_rate(),
            cant_angle_rad: (cant_m / self.frame.cant_base_m).asin(),
            heading_rad: start.heading_rad + element.heading_change(t),
            x_m: start.x_m + dx,
            y_m: start.y_m + dy,
            gauge_m: self.frame.nominal_gauge_m + widening,
            gauge_widening_m: widening,
            rail_inclination_rad: element.rail_inclination_rad,
        })
    }

    /// Points every `step_m` from 0 to the end (the end itself always included), for plots
    /// and tables. A non-positive or non-finite step gives the element joints only.
    pub fn sample(&self, step_m: f64) -> Vec<TrackPoint> {
        let mut distances: Vec<f64> = if step_m.is_finite() && step_m > 0.0 {
            let n = (self.length_m / step_m).floor() as usize;
            (0..=n).map(|i| i as f64 * step_m).collect()
        } else {
            Vec::new()
        };
        distances.extend(self.elements.iter().map(|e| e.s_start_m));
        distances.push(self.length_m);
        distances.sort_by(f64::total_cmp);
        distances.dedup_by(|a, b| (*a - *b).abs() < S_SLACK_M);
        distances
            .into_iter()
            .filter_map(|s| self.point(s).ok())
            .collect()
    }
}
