//! Statistical virtual track (seed 002 §6, Table 1): the network's traffic-weighted track
//! replaced by a short list of classes — radius range, mean radius, cant, speed and weight
//! p_k — with straight track as a class of its own.
//!
//! # Method
//!
//! Every constant-curvature [`Piece`](super::pieces::Piece) of every section, in each
//! direction, is a sample weighted by its length times the traffic in that direction (vehicle
//! passes): a sample's weight is vehicle-km. Samples with radius above the straight limit
//! (10 000 m, the largest radius bin of seed 002 Table 1) form the straight class. The others
//! fall into curvature bins — the caller's radius edges, or `classes` bins of equal width in
//! curvature between the smallest and largest traffic-weighted curvature (seed 002's bins are
//! equal steps of 0.4 1/km: 250, 278, 313, 357, 417, 500, 625, 833, 1250, 2500 m) — and, inside
//! each, cant bins (default: none, (0, 40], (40, 80], … mm, as the table's 10–40, 50–80, …).
//!
//! Each class carries, from its samples' weights w:
//!
//! * weight p_k = Σw / Σ_all w;
//! * mean radius R_k = 1 / (Σ w|κ| / Σw), so the mean curvature is kept;
//! * cant h_k = Σ w·u / Σw (raise of the outer rail);
//! * speed V_k = √(Σ w·v²|κ| / (Σw · |κ|_k)), so the mean of v²|κ| — the centrifugal
//!   acceleration, hence with h_k the mean cant deficiency — is kept (on straight track
//!   V = √(Σ w v² / Σ w)).
//!
//! # What is preserved, and the error reported
//!
//! Exactly, up to rounding: the weights, the traffic-weighted mean curvature and mean cant
//! deficiency (per class and overall). Not preserved — and reported by [`VirtualTrackError`]
//! statistics — the spread inside a class: the RMS curvature, the RMS cant deficiency and the
//! whole distributions, compared by the Kolmogorov–Smirnov distance (largest difference of the
//! vehicle-km-weighted cumulative distributions of |κ| and of cant deficiency between the
//! network and the virtual track).
//!
//! Cant deficiency d = b v² |κ| / g − h, with b the section's cant base (rail-centre distance).

use super::graph::{Direction, Network};

/// Standard gravity, m/s² (3rd CGPM, 1901).
const G: f64 = 9.80665;
/// Radius above which track counts as straight, m: the upper edge of the widest curve class
/// in seed 002 Table 1 (2500–10000 m).
pub const STRAIGHT_RADIUS_M: f64 = 10_000.0;
/// Cant below which a curve counts as uncanted, m (0.5 mm: half the resolution of cant
/// values in files, which are whole millimetres).
const NO_CANT_M: f64 = 0.5e-3;
/// Default cant bin edges above zero, mm: seed 002 Table 1 groups cant in 40 mm bins
/// (10–40, 50–80, 90–120, 130–160); 200 mm is the largest cant accepted by the track module.
pub const DEFAULT_CANT_EDGES_MM: [f64; 6] = [0.0, 40.0, 80.0, 120.0, 160.0, 200.0];

/// Most equal-width curvature bins: a virtual track is a short list of classes (seed 002
/// Table 1 has about a dozen); a thousand already gives bins with a handful of curves each.
/// A bound on the work and memory of the binning, not a model.
pub const MAX_CLASSES: usize = 1000;

/// How to build the classes.
#[derive(Debug, Clone, PartialEq)]
pub struct VirtualTrackOptions {
    /// Number of equal-width curvature bins (used when `radius_edges_m` is `None`).
    pub classes: usize,
    /// Radius bin edges, m, e.g. seed 002's `[250, 278, …, 2500, 10000]`; curves tighter than
    /// the smallest edge get a bin of their own. The largest edge is the straight limit.
    pub radius_edges_m: Option<Vec<f64>>,
    /// Cant bin edges, mm, starting at 0 (uncanted curves form their own bin).
    pub cant_edges_mm: Vec<f64>,
}

impl Default for VirtualTrackOptions {
    fn default() -> Self {
        VirtualTrackOptions {
            classes: 10,
            radius_edges_m: None,
            cant_edges_mm: DEFAULT_CANT_EDGES_MM.to_vec(),
        }
    }
}

/// Options or traffic that cannot give a virtual track.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum VirtualTrackError {
    #[error("--classes = {0}: at least one curve class is needed")]
    NoClasses(usize),
    #[error("--classes = {0}: at most {MAX_CLASSES} curve classes")]
    TooManyClasses(usize),
    #[error("radius edges must be positive, finite and increasing (m); got {0:?}")]
    BadRadiusEdges(Vec<f64>),
    #[error("cant edges must start at 0 and increase (mm); got {0:?}")]
    BadCantEdges(Vec<f64>),
    #[error("traffic weights: {given} sections given for a network of {expected}")]
    TrafficShape { given: usize, expected: usize },
    #[error("traffic weights must be finite and not negative; section {section} has {value}")]
    BadTraffic { section: usize, value: f64 },
    #[error("no traffic runs over the network: every traffic weight is zero")]
    NoTraffic,
}

/// One class of the virtual track (a row of seed 002 Table 1).
#[derive(Debug, Clone, PartialEq)]
pub struct VirtualTrackClass {
    /// Straight track (radius above the straight limit).
    pub straight: bool,
    /// Radius range of the bin, m (infinite for straight track and the open tight bin).
    pub radius_min_m: f64,
    pub radius_max_m: f64,
    /// Cant range of the bin, m: (min, max]; (0, 0) for uncanted.
    pub cant_range_m: (f64, f64),
    pub mean_radius_m: f64,
    /// Traffic-weighted mean |κ| of the class, 1/m (0 for straight track).
    pub mean_curvature_per_m: f64,
    pub cant_m: f64,
    pub speed_mps: f64,
    /// Fraction of the vehicle-km, 0..1.
    pub weight: f64,
    /// Vehicle-km of the traffic given (in the traffic's own unit × km).
    pub vehicle_km: f64,
}

impl VirtualTrackClass {
    /// Mean cant deficiency of the class, m, with cant base `b_m`.
    pub fn cant_deficiency_m(&self, b_m: f64) -> f64 {
        if self.straight {
            return 0.0;
        }
        b_m * self.speed_mps * self.speed_mps / (self.mean_radius_m * G) - self.cant_m
    }
}

/// A statistic of the full network against the virtual track.
#[derive(Debug, Clone, PartialEq)]
pub struct StatisticComparison {
    pub name: &'static str,
    pub unit: &'static str,
    pub network: f64,
    pub virtual_track: f64,
}

impl StatisticComparison {
    pub fn error(&self) -> f64 {
        self.virtual_track - self.network
    }
}

/// The classes and how well they represent the network.
#[derive(Debug, Clone, PartialEq)]
pub struct VirtualTrack {
    pub classes: Vec<VirtualTrackClass>,
    /// Mean values (kept), RMS values and KS distances (not kept), network vs virtual track.
    pub comparisons: Vec<StatisticComparison>,
    /// Largest difference of the km-weighted CDFs of |κ|, 0..1.
    pub ks_curvature: f64,
    /// Largest difference of the km-weighted CDFs of cant deficiency, 0..1.
    pub ks_cant_deficiency: f64,
    /// Curvature bin edges, 1/m (the first is the straight limit), and cant bin edges, m.
    curvature_edges: Vec<f64>,
    cant_edges: Vec<f64>,
    /// Combined bin index (curvature bin × cant bins + cant bin) of each class.
    class_bins: Vec<usize>,
}

impl VirtualTrack {
    /// Index of the class a piece of track with curvature magnitude `curvature_per_m` (1/m)
    /// and outer-rail raise `cant_m` (m) falls into — by the same bins the classes were
    /// built with — or `None` if that bin holds no class (no traffic of the network fell
    /// into it).
    pub fn class_of(&self, curvature_per_m: f64, cant_m: f64) -> Option<usize> {
        let bin = bin_of_curvature(curvature_per_m.abs(), &self.curvature_edges);
        let cant_bin = if bin == 0 {
            0
        } else {
            cant_bin_of(cant_m, &self.cant_edges)
        };
        let index = bin * (self.cant_edges.len() + 1) + cant_bin;
        self.class_bins.iter().position(|&b| b == index)
    }
}

/// One weighted sample of the network.
#[derive(Debug, Clone, Copy)]
struct Sample {
    weight: f64,
    curvature: f64,
    cant: f64,
    speed: f64,
    cant_base: f64,
}

impl Sample {
    fn cant_deficiency(&self) -> f64 {
        self.cant_base * self.speed * self.speed * self.curvature / G - self.cant
    }
}

/// Builds the virtual track of `network` under traffic `passes[section] = [forward, reverse]`
/// (vehicle passes or any quantity proportional to them).
pub fn virtual_track(
    network: &Network,
    passes: &[[f64; 2]],
    options: &VirtualTrackOptions,
) -> Result<VirtualTrack, VirtualTrackError> {
    let samples = network_samples(network, passes)?;
    let edges = curvature_edges(&samples, options)?;
    let cant_edges = cant_edges(options)?;
    let total: f64 = samples.iter().map(|s| s.weight).sum();
    let mut bins = vec![ClassSums::default(); (edges.len() + 1) * (cant_edges.len() + 1)];
    let cant_bins = cant_edges.len() + 1;
    for s in &samples {
        // Straight track is one class whatever the cant (cant on straight track is the end
        // of a transition ramp, not a property of the class).
        let bin = bin_of_curvature(s.curvature, &edges);
        let cant_bin = if bin == 0 {
            0
        } else {
            cant_bin_of(s.cant, &cant_edges)
        };
        let index = bin * cant_bins + cant_bin;
        bins[index].add(s);
    }
    let mut classes = Vec::new();
    let mut class_bins = Vec::new();
    for (index, sums) in bins.iter().enumerate() {
        if sums.weight > 0.0 {
            class_bins.push(index);
            classes.push(sums.class(
                index / cant_bins,
                index % cant_bins,
                &edges,
                &cant_edges,
                total,
            ));
        }
    }
    let cant_base = mean_cant_base(&samples, total);
    let (comparisons, ks_curvature, ks_cant_deficiency) =
        compare(&samples, total, &classes, cant_base);
    Ok(VirtualTrack {
        classes,
        comparisons,
        ks_curvature,
        ks_cant_deficiency,
        curvature_edges: edges,
        cant_edges,
        class_bins,
    })
}

fn network_samples(
    network: &Network,
    passes: &[[f64; 2]],
) -> Result<Vec<Sample>, VirtualTrackError> {
    if passes.len() != network.sections().len() {
        return Err(VirtualTrackError::TrafficShape {
            given: passes.len(),
            expected: network.sections().len(),
        });
    }
    let mut samples = Vec::new();
    for (i, (section, traffic)) in network.sections().iter().zip(passes).enumerate() {
        for (d, direction) in [Direction::Forward, Direction::Reverse]
            .into_iter()
            .enumerate()
        {
            let n = traffic[d];
            if !(n.is_finite() && n >= 0.0) {
                return Err(VirtualTrackError::BadTraffic {
                    section: i,
                    value: n,
                });
            }
            if n == 0.0 {
                continue;
            }
            let speed = section.speed_mps(direction);
            for p in section.pieces() {
                samples.push(Sample {
                    weight: n * p.length_m / 1000.0,
                    curvature: p.curvature_per_m.abs(),
                    cant: p.cant_outer_m(),
                    speed,
                    cant_base: section.geometry.cant_base_m(),
                });
            }
        }
    }
    if samples.iter().all(|s| s.weight == 0.0) {
        return Err(VirtualTrackError::NoTraffic);
    }
    Ok(samples)
}

/// Curvature edges, 1/m, increasing; the first is the straight limit.
fn curvature_edges(
    samples: &[Sample],
    options: &VirtualTrackOptions,
) -> Result<Vec<f64>, VirtualTrackError> {
    if let Some(radii) = &options.radius_edges_m {
        let ok = !radii.is_empty()
            && radii.iter().all(|r| r.is_finite() && *r > 0.0)
            && radii.windows(2).all(|w| w[0] < w[1]);
        if !ok {
            return Err(VirtualTrackError::BadRadiusEdges(radii.clone()));
        }
        return Ok(radii.iter().rev().map(|r| 1.0 / r).collect());
    }
    if options.classes == 0 {
        return Err(VirtualTrackError::NoClasses(0));
    }
    if options.classes > MAX_CLASSES {
        return Err(VirtualTrackError::TooManyClasses(options.classes));
    }
    let straight = 1.0 / STRAIGHT_RADIUS_M;
    let curved = samples
        .iter()
        .filter(|s| s.weight > 0.0 && s.curvature >= straight)
        .map(|s| s.curvature);
    let (lo, hi) = curved.fold((f64::INFINITY, 0.0_f64), |(lo, hi), k| {
        (lo.min(k), hi.max(k))
    });
    if !lo.is_finite() {
        return Ok(vec![straight]);
    }
    let n = options.classes;
    let mut edges = vec![straight];
    let width = (hi - lo) / n as f64;
    for k in 0..n {
        let edge = lo + width * k as f64;
        if edge > *edges.last().unwrap_or(&0.0) {
            edges.push(edge);
        }
    }
    // The largest curvature closes the last bin (it belongs to it, see `bin_of`).
    edges.push(hi.max(straight) * (1.0 + 1e-12));
    Ok(edges)
}

fn cant_edges(options: &VirtualTrackOptions) -> Result<Vec<f64>, VirtualTrackError> {
    let e = &options.cant_edges_mm;
    let ok = e.first() == Some(&0.0)
        && e.windows(2).all(|w| w[0] < w[1])
        && e.iter().all(|v| v.is_finite());
    if !ok {
        return Err(VirtualTrackError::BadCantEdges(e.clone()));
    }
    Ok(e.iter().map(|mm| mm * 1e-3).collect())
}

/// Curvature bin of |κ| (1/m): 0 straight, k for [edge k−1, edge k), last = beyond the
/// last edge.
fn bin_of_curvature(curvature: f64, edges: &[f64]) -> usize {
    edges.partition_point(|&e| e <= curvature)
}

/// Cant bin: 0 uncanted, k for (edge k−1, edge k], last = beyond the last edge.
fn cant_bin_of(cant: f64, edges: &[f64]) -> usize {
    if cant.abs() < NO_CANT_M {
        return 0;
    }
    edges.partition_point(|&e| e < cant).max(1)
}

#[derive(Debug, Clone, Copy, Default)]
struct ClassSums {
    weight: f64,
    curvature: f64,
    cant: f64,
    v2k: f64,
    v2: f64,
}

impl ClassSums {
    fn add(&mut self, s: &Sample) {
        self.weight += s.weight;
        self.curvature += s.weight * s.curvature;
        self.cant += s.weight * s.cant;
        self.v2k += s.weight * s.speed * s.speed * s.curvature;
        self.v2 += s.weight * s.speed * s.speed;
    }

    fn class(
        &self,
        bin: usize,
        cant_bin: usize,
        edges: &[f64],
        cant_edges: &[f64],
        total: f64,
    ) -> VirtualTrackClass {
        let straight = bin == 0;
        let mean_k = self.curvature / self.weight;
        let (radius_min_m, radius_max_m) = if straight {
            (1.0 / edges[0], f64::INFINITY)
        } else if bin < edges.len() {
            (1.0 / edges[bin], 1.0 / edges[bin - 1])
        } else {
            (0.0, 1.0 / edges[edges.len() - 1])
        };
        let cant_range_m = match cant_bin {
            0 => (0.0, 0.0),
            k if k < cant_edges.len() => (cant_edges[k - 1], cant_edges[k]),
            _ => (cant_edges[cant_edges.len() - 1], f64::INFINITY),
        };
        let speed_mps = if straight || mean_k == 0.0 {
            (self.v2 / self.weight).sqrt()
        } else {
            (self.v2k / (self.weight * mean_k)).sqrt()
        };
        VirtualTrackClass {
            straight,
            radius_min_m,
            radius_max_m,
            cant_range_m,
            mean_radius_m: if mean_k > 0.0 {
                1.0 / mean_k
            } else {
                f64::INFINITY
            },
            mean_curvature_per_m: if straight { 0.0 } else { mean_k },
            cant_m: if straight {
                0.0
            } else {
                self.cant / self.weight
            },
            speed_mps,
            weight: self.weight / total,
            vehicle_km: self.weight,
        }
    }
}

fn mean_cant_base(samples: &[Sample], total: f64) -> f64 {
    samples.iter().map(|s| s.weight * s.cant_base).sum::<f64>() / total
}

/// The virtual track's own samples: one per class at its representative values.
fn class_samples(classes: &[VirtualTrackClass], cant_base: f64) -> Vec<Sample> {
    classes
        .iter()
        .map(|c| Sample {
            weight: c.weight,
            curvature: c.mean_curvature_per_m,
            cant: c.cant_m,
            speed: c.speed_mps,
            cant_base,
        })
        .collect()
}

/// Relative difference (of values or of 1e-6, whichever is larger: curvatures in 1/m and
/// deficiencies in m are larger than that) below which two values count as equal in
/// [`ks_distance`] (far above
/// rounding, 1e-16, far below any difference between classes).
const SAME_VALUE: f64 = 1e-9;

type Comparison = (Vec<StatisticComparison>, f64, f64);

fn compare(
    samples: &[Sample],
    total: f64,
    classes: &[VirtualTrackClass],
    cant_base: f64,
) -> Comparison {
    let vt = class_samples(classes, cant_base);
    let network: Vec<Sample> = samples
        .iter()
        .map(|s| Sample {
            weight: s.weight / total,
            ..*s
        })
        .collect();
    // Straight samples carry no cant deficiency in either (the class sets it to zero).
    let deficiency = |s: &Sample| {
        if s.curvature < 1.0 / STRAIGHT_RADIUS_M {
            0.0
        } else {
            s.cant_deficiency()
        }
    };
    let curvature = |s: &Sample| {
        if s.curvature < 1.0 / STRAIGHT_RADIUS_M {
            0.0
        } else {
            s.curvature
        }
    };
    let mean = |set: &[Sample], f: &dyn Fn(&Sample) -> f64| {
        set.iter().map(|s| s.weight * f(s)).sum::<f64>()
    };
    let rms = |set: &[Sample], f: &dyn Fn(&Sample) -> f64| mean(set, &|s| f(s) * f(s)).sqrt();
    let comparisons = vec![
        StatisticComparison {
            name: "mean curvature |κ|",
            unit: "1/km",
            network: mean(&network, &curvature) * 1e3,
            virtual_track: mean(&vt, &curvature) * 1e3,
        },
        StatisticComparison {
            name: "mean cant deficiency",
            unit: "mm",
            network: mean(&network, &deficiency) * 1e3,
            virtual_track: mean(&vt, &deficiency) * 1e3,
        },
        StatisticComparison {
            name: "RMS curvature",
            unit: "1/km",
            network: rms(&network, &curvature) * 1e3,
            virtual_track: rms(&vt, &curvature) * 1e3,
        },
        StatisticComparison {
            name: "RMS cant deficiency",
            unit: "mm",
            network: rms(&network, &deficiency) * 1e3,
            virtual_track: rms(&vt, &deficiency) * 1e3,
        },
    ];
    let ks_k = ks_distance(&network, &vt, &curvature);
    let ks_d = ks_distance(&network, &vt, &deficiency);
    (comparisons, ks_k, ks_d)
}

/// Largest difference between the weighted CDFs of `f` over two weighted sets (weights sum
/// to one in each). Both CDFs are right-continuous steps, so the supremum is reached at one
/// of their jumps, evaluated after it. Values within [`SAME_VALUE`] (relative) are one jump:
/// a class value recomputed from its sums (a square root squared) differs from its samples'
/// in the last bits only.
fn ks_distance(a: &[Sample], b: &[Sample], f: &dyn Fn(&Sample) -> f64) -> f64 {
    let mut points: Vec<(f64, f64)> = a
        .iter()
        .map(|s| (f(s), s.weight))
        .chain(b.iter().map(|s| (f(s), -s.weight)))
        .collect();
    points.sort_by(|x, y| x.0.total_cmp(&y.0));
    let mut difference = 0.0_f64;
    let mut largest = 0.0_f64;
    let mut i = 0;
    while i < points.len() {
        let x = points[i].0;
        let tolerance = SAME_VALUE * x.abs().max(1e-6);
        while i < points.len() && points[i].0 - x <= tolerance {
            difference += points[i].1;
            i += 1;
        }
        largest = largest.max(difference.abs());
    }
    largest
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample(weight: f64, curvature: f64) -> Sample {
        Sample {
            weight,
            curvature,
            cant: 0.0,
            speed: 10.0,
            cant_base: 1.5,
        }
    }

    #[test]
    fn ks_distance_of_two_point_masses() {
        // a: half at 1, half at 3; b: all at 2 → after 1 the CDFs differ by 0.5.
        let a = [sample(0.5, 1.0), sample(0.5, 3.0)];
        let b = [sample(1.0, 2.0)];
        let d = ks_distance(&a, &b, &|s: &Sample| s.curvature);
        assert!((d - 0.5).abs() < 1e-15);
        assert!(ks_distance(&a, &a, &|s: &Sample| s.curvature) < 1e-15);
    }

    #[test]
    fn cant_bins_follow_seed_002_groups() {
        let edges: Vec<f64> = DEFAULT_CANT_EDGES_MM.iter().map(|v| v * 1e-3).collect();
        assert_eq!(cant_bin_of(0.0, &edges), 0);
        assert_eq!(cant_bin_of(0.010, &edges), 1);
        assert_eq!(cant_bin_of(0.040, &edges), 1);
        assert_eq!(cant_bin_of(0.050, &edges), 2);
        assert_eq!(cant_bin_of(0.160, &edges), 4);
        assert_eq!(cant_bin_of(0.199, &edges), 5);
    }
}
