//! The moving track frame under each body: the section's plan position, heading, curvature,
//! bank (cant) angle and gauge widening, with the track irregularities, tabulated once per
//! section so that the equations of motion can query them at every body's station cheaply.
//!
//! * Nodes every [`TRACK_NODE_SPACING_M`] from [`Section::point`]. Between nodes: plan
//!   position by cubic Hermite interpolation with the unit tangent (cos θ, sin θ) as slope,
//!   heading by cubic Hermite with the curvature as slope (exact for the piecewise-quadratic
//!   heading of clothoids and arcs), curvature, bank angle and widening linearly (exact
//!   inside each element; they are continuous at joints). Hermite's error for a circle is
//!   h⁴κ³/384: 6e-10 m at h = 0.25 m on R = 25 m, far below any contact tolerance.
//! * Bank angle β > 0 lowers the left rail (the track module's cant angle, banked towards a
//!   left curve's centre). A body's roll φ (> 0 lifts its left side) is measured from its
//!   own track plane; the track plane itself is rolled by −β about the running direction.
//! * Irregularities ([`crate::track::Irregularities`], Catmull–Rom cubic between samples): the
//!   lateral offsets of the two rails (alignment ± gauge/2) and the cross-level, which wheelsets
//!   see as an extra bank −c/b (c > 0 raises the left rail; b the cant base). The vertical
//!   channel is not used: the vehicle model has no vertical degrees of freedom.
//! * **Run-in ramp**: a run starts with every body centred on the nominal track, so the
//!   irregularities are faded in over the first [`IRREGULARITY_RAMP_M`] the vehicle runs
//!   ([`IrregularityRamp`], a half-cosine in the distance run, the same factor for every
//!   wheelset): without it a wheelset starts on rails already displaced by the realisation
//!   (FRA class 4 alignment: ≈ 13 mm RMS over 3–150 m) while its bogie and carbody sit on the
//!   centre line, and the suspension's first reaction unloaded a wheel within 11 m in every
//!   second run of the bundled vehicles.

use crate::track::{Irregularities, Section};

use super::error::DynamicsError;

/// Distance the vehicle runs while the irregularities are faded in (m): 20 m, about twice the
/// kinematic wavelength of a wheelset on S1002/UIC60 (≈ 10–20 m at the bundled vehicles'
/// conicities), so the fade adds no excitation of its own at the wavelengths the vehicle
/// responds to; the bundled cases and the planner's cell tracks run 40 m or more before the
/// section's curve.
pub const IRREGULARITY_RAMP_M: f64 = 20.0;

/// The fade-in factor of the irregularities and its rate per metre run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IrregularityRamp {
    pub factor: f64,
    pub rate_per_m: f64,
}

impl IrregularityRamp {
    /// Full irregularities.
    pub const FULL: Self = Self {
        factor: 1.0,
        rate_per_m: 0.0,
    };

    /// After `run_m` metres of running: ½(1 − cos(π·run/L)) over the first L.
    pub fn after(run_m: f64) -> Self {
        if run_m >= IRREGULARITY_RAMP_M {
            return Self::FULL;
        }
        let x = (run_m / IRREGULARITY_RAMP_M).max(0.0);
        let phase = std::f64::consts::PI * x;
        Self {
            factor: 0.5 * (1.0 - phase.cos()),
            rate_per_m: 0.5 * std::f64::consts::PI * phase.sin() / IRREGULARITY_RAMP_M,
        }
    }
}

/// Spacing of the tabulated track (m), see the module docs for the accuracy.
pub const TRACK_NODE_SPACING_M: f64 = 0.25;

#[derive(Debug, Clone, Copy, PartialEq, Default)]
struct Node {
    x: f64,
    y: f64,
    heading: f64,
    curvature: f64,
    bank: f64,
    widening: f64,
}

/// The track at one station.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct TrackState {
    /// Plan position of the track centre line (m) and its heading (rad).
    pub x: f64,
    pub y: f64,
    pub heading: f64,
    /// Curvature κ (1/m, > 0 left) and dκ/ds (1/m²).
    pub curvature: f64,
    pub curvature_rate: f64,
    /// Bank angle β (rad, > 0 left rail lower) and dβ/ds (rad/m), cross-level included for
    /// wheelsets (see [`TrackTable::at_wheelset`]).
    pub bank: f64,
    pub bank_rate: f64,
    /// Lateral displacement of the left and right rail (m, > 0 to the left): irregularity
    /// and gauge widening; and its slope d/ds (−).
    pub rail_offset: [f64; 2],
    pub rail_offset_slope: [f64; 2],
}

/// A section tabulated for the dynamics, with optional irregularities.
#[derive(Debug, Clone, PartialEq)]
pub struct TrackTable {
    nodes: Vec<Node>,
    spacing: f64,
    length: f64,
    cant_base: f64,
    nominal_gauge: f64,
    irregularities: Option<Irregularities>,
}

impl TrackTable {
    /// Tabulates `section`; `irregularities` (if any) must be laid out along the same
    /// distances (the track module's generators start at s = 0).
    pub fn new(
        section: &Section,
        irregularities: Option<Irregularities>,
    ) -> Result<Self, DynamicsError> {
        let length = section.length_m();
        DynamicsError::positive("section length (m)", length)?;
        let count = (length / TRACK_NODE_SPACING_M).ceil() as usize + 1;
        let spacing = length / (count - 1) as f64;
        let mut nodes = Vec::with_capacity(count);
        for i in 0..count {
            let p = section
                .point((i as f64 * spacing).min(length))
                .map_err(|e| DynamicsError::Section(e.to_string()))?;
            nodes.push(Node {
                x: p.x_m,
                y: p.y_m,
                heading: p.heading_rad,
                curvature: p.curvature_per_m,
                bank: p.cant_angle_rad,
                widening: p.gauge_widening_m,
            });
        }
        if let Some(irr) = &irregularities {
            if irr.is_empty() || irr.step_m.is_nan() || irr.step_m <= 0.0 {
                return Err(DynamicsError::Section(
                    "the irregularity realisation is empty".into(),
                ));
            }
        }
        Ok(Self {
            nodes,
            spacing,
            length,
            cant_base: section.cant_base_m(),
            nominal_gauge: section.nominal_gauge_m(),
            irregularities,
        })
    }

    pub fn length_m(&self) -> f64 {
        self.length
    }

    pub fn nominal_gauge_m(&self) -> f64 {
        self.nominal_gauge
    }

    pub fn cant_base_m(&self) -> f64 {
        self.cant_base
    }

    pub fn has_irregularities(&self) -> bool {
        self.irregularities.is_some()
    }

    /// The track at station `s` (clamped to the section), without irregularities.
    pub fn at(&self, s: f64) -> TrackState {
        let last = self.nodes.len() - 1;
        let u = (s / self.spacing).clamp(0.0, last as f64);
        let i = (u as usize).min(last - 1);
        let t = u - i as f64;
        let (a, b) = (&self.nodes[i], &self.nodes[i + 1]);
        let h = self.spacing;
        let (h00, h10, h01, h11) = hermite(t);
        let (sa, ca) = a.heading.sin_cos();
        let (sb, cb) = b.heading.sin_cos();
        let lerp = |p: f64, q: f64| p + t * (q - p);
        let widening = lerp(a.widening, b.widening);
        TrackState {
            x: h00 * a.x + h10 * h * ca + h01 * b.x + h11 * h * cb,
            y: h00 * a.y + h10 * h * sa + h01 * b.y + h11 * h * sb,
            heading: h00 * a.heading
                + h10 * h * a.curvature
                + h01 * b.heading
                + h11 * h * b.curvature,
            curvature: lerp(a.curvature, b.curvature),
            curvature_rate: (b.curvature - a.curvature) / h,
            bank: lerp(a.bank, b.bank),
            bank_rate: (b.bank - a.bank) / h,
            rail_offset: [0.5 * widening, -0.5 * widening],
            rail_offset_slope: [
                0.5 * (b.widening - a.widening) / h,
                -0.5 * (b.widening - a.widening) / h,
            ],
        }
    }

    /// The track under a wheelset: [`Self::at`] plus the irregularities (rail offsets and
    /// cross-level as extra bank), scaled by `ramp` (the run-in fade; the slopes carry the
    /// ramp's rate, since the vehicle's stations all advance with the distance run).
    pub fn at_wheelset(&self, s: f64, ramp: IrregularityRamp) -> TrackState {
        let mut state = self.at(s);
        if let Some(irr) = &self.irregularities {
            let [lat, gauge, cross] = [&irr.lateral_m, &irr.gauge_m, &irr.crosslevel_m].map(|c| {
                let (value, slope) = sample(irr, c, s);
                (
                    ramp.factor * value,
                    ramp.factor * slope + ramp.rate_per_m * value,
                )
            });
            for (k, sign) in [(0, 0.5), (1, -0.5)] {
                state.rail_offset[k] += lat.0 + sign * gauge.0;
                state.rail_offset_slope[k] += lat.1 + sign * gauge.1;
            }
            state.bank -= cross.0 / self.cant_base;
            state.bank_rate -= cross.1 / self.cant_base;
        }
        state
    }
}

/// Value and slope of one irregularity channel at `s`: Catmull–Rom cubic (Hermite with
/// central-difference tangents, one-sided at the ends), so that value and slope are
/// continuous — with linear interpolation the rail's lateral velocity would jump at every
/// sample and the step control would cut the step there. Held constant beyond the ends.
fn sample(irr: &Irregularities, channel: &[f64], s: f64) -> (f64, f64) {
    let n = channel.len();
    if n < 2 {
        return (channel.first().copied().unwrap_or(0.0), 0.0);
    }
    let u = (s - irr.start_s_m) / irr.step_m;
    if u <= 0.0 {
        return (channel[0], 0.0);
    }
    if u >= (n - 1) as f64 {
        return (channel[n - 1], 0.0);
    }
    let i = (u as usize).min(n - 2);
    let t = u - i as f64;
    let tangent = |k: usize| {
        let lo = k.saturating_sub(1);
        let hi = (k + 1).min(n - 1);
        (channel[hi] - channel[lo]) / (hi - lo) as f64
    };
    let (p0, p1, m0, m1) = (channel[i], channel[i + 1], tangent(i), tangent(i + 1));
    let (h00, h10, h01, h11) = hermite(t);
    let t2 = t * t;
    let slope = (6.0 * t2 - 6.0 * t) * p0
        + (3.0 * t2 - 4.0 * t + 1.0) * m0
        + (-6.0 * t2 + 6.0 * t) * p1
        + (3.0 * t2 - 2.0 * t) * m1;
    (
        h00 * p0 + h10 * m0 + h01 * p1 + h11 * m1,
        slope / irr.step_m,
    )
}

/// Cubic Hermite basis (h00, h10, h01, h11) at t ∈ [0, 1].
fn hermite(t: f64) -> (f64, f64, f64, f64) {
    let t2 = t * t;
    let t3 = t2 * t;
    (
        2.0 * t3 - 3.0 * t2 + 1.0,
        t3 - 2.0 * t2 + t,
        -2.0 * t3 + 3.0 * t2,
        t3 - t2,
    )
}
