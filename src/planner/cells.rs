//! Load cells: the distinct steady-curving situations a vehicle type meets on the network,
//! with the share of its running each stands for, and the representative curve of each
//! rail.
//!
//! * **Wheel cells**: every constant-curvature piece ([`crate::network::Piece`]) a vehicle
//!   runs, keyed by radius band ([`crate::operation::CURVE_BANDS_M`]), hand relative
//!   to the direction of travel, the rails and the vehicle's leading end. The cell carries
//!   the length-weighted mean curvature, cant and speed of its pieces and its share of the
//!   type's total distance. Pieces wider than
//!   [`STRAIGHT_RADIUS_M`] count as straight: their quasi-static creepages vanish, and so
//!   does their wear (hunting and irregularity wear on straight track need the time-domain
//!   dynamics of `railwear simulate`; see the planner's summary).
//! * **Exposure**: the shares come from a reference operation sample — the scenario's
//!   operation sampled over the horizon with the sample index [`REFERENCE_SAMPLE`] (a stream
//!   no Monte Carlo sample uses) — so they are the same for every sample and every shard.
//!   Each sample's own history gives each vehicle's distance day by day.
//! * **Rail cells**: each (section, track) is represented by its tightest piece — the place
//!   of the largest rail wear, as the seeds model a curve by its circular part — run in the
//!   track's direction at its line speed, with the leading-end shares of the reference
//!   sample.

use std::collections::BTreeMap;

use crate::network::{
    Direction, FrictionClass, Network, TrackUse, VirtualTrack, VirtualTrackOptions,
};
use crate::operation::{curve_class_of, LeadingEnd, VehicleHistory};
use crate::wear::law::Lubrication;

// Radius bins are the curve bands of wheel km (`CURVE_BANDS_M`, doubling from 50 m): each
// steady-curving solve costs ≈ 10–100 ms for a six-axle tram, and seed 002 Table 1 classes
// its network as coarsely. Each cell carries its pieces' length-weighted mean curvature,
// cant and speed.
/// Radius above which a piece counts as straight, m (the virtual track's straight limit of
/// seed 002 Table 1 is 10 000 m; 3000 m keeps only curves whose quasi-static wear matters —
/// the T-gamma threshold is not reached by a coach wheelset above ≈ 3000 m).
pub const STRAIGHT_RADIUS_M: f64 = 3000.0;
/// Sample index of the reference operation sample.
pub const REFERENCE_SAMPLE: u32 = u32::MAX;

/// One steady-curving situation of a vehicle type.
#[derive(Debug, Clone, PartialEq)]
pub struct WheelCell {
    /// Signed radius, m: > 0 a curve to the left of the direction of travel.
    pub radius_m: f64,
    /// Raise of the outer rail, m.
    pub cant_m: f64,
    pub speed_mps: f64,
    pub leading: LeadingEnd,
    /// Rail profile files left and right of the direction of travel.
    pub rails: [std::path::PathBuf; 2],
    /// Friction classes of those rails (which value of a friction state applies).
    pub friction_classes: [FrictionClass; 2],
    /// The wear law's lubrication on those rails ([`wear_lubrication`]).
    pub lubrication: [Lubrication; 2],
    /// Share of the type's total distance run in this cell.
    pub share: f64,
    /// The section that contributes most of the cell's length (the first of equals): its
    /// irregularities stand for the cell's in time-domain loads.
    pub section: usize,
    /// Nominal track gauge of every section in the cell, m (cells do not mix gauges).
    pub gauge_m: f64,
}

#[derive(Debug, Clone, PartialEq, Eq, PartialOrd, Ord)]
struct CellKey {
    rails: [std::path::PathBuf; 2],
    /// The sections' nominal gauge, nm (an integer, so the key orders and compares).
    gauge_nm: i64,
    friction_classes: [FrictionClass; 2],
    lubrication: [Lubrication; 2],
    radius_bin: i32,
    left: bool,
    leading_two: bool,
}

#[derive(Debug, Clone, Copy, Default)]
struct CellSum {
    length: f64,
    curvature_length: f64,
    cant_length: f64,
    speed_length: f64,
    /// (length, section) of the section with the most length in the cell so far.
    main_section: (f64, u32),
}

/// How often each section was run in each direction with each end leading.
///
/// Counted first because a year of a fleet's reference history has ≈ 10⁵–10⁶ runs while a
/// network has a few hundred (section, direction, end) combinations; the per-piece sums
/// below then run once per combination (weighted by its count) instead of once per run.
type RunKey = (u32, Direction, LeadingEnd);

fn run_counts<'h>(
    histories: impl IntoIterator<Item = &'h VehicleHistory>,
) -> BTreeMap<RunKey, f64> {
    let mut counts = BTreeMap::new();
    for h in histories {
        for run in &h.runs {
            *counts
                .entry((run.section, run.direction, run.leading_end))
                .or_insert(0.0) += 1.0;
        }
    }
    counts
}

/// Radius bin of the straight cell (time-domain loads only).
const STRAIGHT_BIN: i32 = i32::MAX;

/// Wheel cells of one vehicle type from the reference histories of its vehicles. With
/// `straight`, the pieces wider than [`STRAIGHT_RADIUS_M`] form one more cell per (rails,
/// leading end), whose radius is that of their mean |curvature|, run as a right-hand curve
/// (infinite for straight track: wide curves of either hand are few and gentle enough that
/// their hand is not kept); time-domain loads wear the wheels there too, steady curving does
/// not.
///
/// With `virtual_track` (`[planner] cells = "virtual_track"`, the fast path of seed 002 §6)
/// the pieces are binned by the classes of the type's statistical virtual track under those
/// options instead of by curve band, and each cell takes its class's mean radius (with the
/// cell's hand), cant and speed, so a cell's curve is one row of the virtual track; the
/// cells still split by hand, rails and leading end. A class that straddles
/// [`STRAIGHT_RADIUS_M`] keeps its mean radius over all its pieces.
pub fn wheel_cells(
    network: &Network,
    histories: &[&VehicleHistory],
    straight: bool,
    virtual_track: Option<&VirtualTrackOptions>,
) -> Result<Vec<WheelCell>, String> {
    let counts = run_counts(histories.iter().copied());
    let classes = match virtual_track {
        None => None,
        Some(options) => Some(type_virtual_track(network, &counts, options)?),
    };
    let mut sums: BTreeMap<CellKey, CellSum> = BTreeMap::new();
    let mut per_section: BTreeMap<(CellKey, u32), f64> = BTreeMap::new();
    let mut total = 0.0;
    for (&(index, direction, leading_end), &count) in &counts {
        let section = network.section(index as usize);
        let speed = section.speed_mps(direction);
        let rails = travel_rails(section, direction);
        let friction_classes = travel_friction_classes(section, direction);
        let lubrication = travel_lubrication(section, direction);
        for p in section.pieces() {
            let length = count * p.length_m;
            total += length;
            let radius = p.radius_m();
            let wide = radius > STRAIGHT_RADIUS_M;
            if wide && !straight {
                continue;
            }
            let k = p.curvature_along(direction);
            let radius_bin = match (&classes, wide) {
                (_, true) => STRAIGHT_BIN,
                (None, false) => curve_class_of(radius) as i32,
                (Some(vt), false) => match vt.class_of(k, p.cant_outer_m()) {
                    Some(c) => c as i32,
                    None => continue,
                },
            };
            let key = CellKey {
                rails: rails.clone(),
                gauge_nm: (section.geometry.nominal_gauge_m() * 1e9).round() as i64,
                friction_classes,
                lubrication,
                radius_bin,
                left: !wide && k > 0.0,
                leading_two: leading_end == LeadingEnd::Two,
            };
            let in_section = per_section.entry((key.clone(), index)).or_insert(0.0);
            *in_section += length;
            let in_section = *in_section;
            let s = sums.entry(key).or_default();
            if in_section > s.main_section.0 {
                s.main_section = (in_section, index);
            }
            s.length += length;
            s.curvature_length += k.abs() * length;
            s.cant_length += p.cant_outer_m() * length;
            s.speed_length += speed * length;
        }
    }
    if total <= 0.0 {
        return Ok(Vec::new());
    }
    Ok(sums
        .iter()
        .map(|(key, s)| {
            let curvature = s.curvature_length / s.length;
            let sign = if key.left { 1.0 } else { -1.0 };
            // The virtual track's row for a binned curve cell; the cell's own means otherwise.
            let row = classes
                .as_ref()
                .filter(|_| key.radius_bin != STRAIGHT_BIN)
                .map(|vt| &vt.classes[key.radius_bin as usize]);
            let (radius_m, cant_m, speed_mps) = match row {
                Some(c) => (sign * c.mean_radius_m, c.cant_m, c.speed_mps),
                // The straight cell (any hand): +∞ on straight track.
                None if key.radius_bin == STRAIGHT_BIN && curvature == 0.0 => (
                    f64::INFINITY,
                    s.cant_length / s.length,
                    s.speed_length / s.length,
                ),
                None => (
                    sign / curvature,
                    s.cant_length / s.length,
                    s.speed_length / s.length,
                ),
            };
            WheelCell {
                radius_m,
                cant_m,
                speed_mps,
                leading: if key.leading_two {
                    LeadingEnd::Two
                } else {
                    LeadingEnd::One
                },
                rails: key.rails.clone(),
                friction_classes: key.friction_classes,
                lubrication: key.lubrication,
                share: s.length / total,
                section: s.main_section.1 as usize,
                gauge_m: key.gauge_nm as f64 * 1e-9,
            }
        })
        .collect())
}

/// The statistical virtual track of one vehicle type's runs (passes per section and
/// direction from the run counts).
fn type_virtual_track(
    network: &Network,
    counts: &BTreeMap<RunKey, f64>,
    options: &VirtualTrackOptions,
) -> Result<VirtualTrack, String> {
    let mut passes = vec![[0.0; 2]; network.sections().len()];
    for (&(section, direction, _), &count) in counts {
        passes[section as usize][usize::from(direction == Direction::Reverse)] += count;
    }
    crate::network::virtual_track(network, &passes, options)
        .map_err(|e| format!("virtual track: {e}"))
}

/// `of` each rail, left and right of the direction of travel (the section names its rails
/// looking forward).
fn along_travel<T>(
    section: &crate::network::TrackSection,
    direction: Direction,
    of: impl Fn(&crate::network::Rail) -> T,
) -> [T; 2] {
    let [left, right] = &section.rails;
    match direction {
        Direction::Forward => [of(left), of(right)],
        Direction::Reverse => [of(right), of(left)],
    }
}

/// Rail profile files left and right of the direction of travel.
pub fn travel_rails(
    section: &crate::network::TrackSection,
    direction: Direction,
) -> [std::path::PathBuf; 2] {
    along_travel(section, direction, |r| r.profile.clone())
}

/// Friction classes of the rails left and right of the direction of travel.
pub fn travel_friction_classes(
    section: &crate::network::TrackSection,
    direction: Direction,
) -> [FrictionClass; 2] {
    along_travel(section, direction, |r| r.friction_class)
}

/// The wear law's lubrication on the rails left and right of the direction of travel.
pub fn travel_lubrication(
    section: &crate::network::TrackSection,
    direction: Direction,
) -> [Lubrication; 2] {
    along_travel(section, direction, |r| wear_lubrication(&r.lubrication))
}

/// The wear law's lubrication state of a network rail (issue 16): natural → k ÷ 5.5,
/// deliberate → k ÷ 11, Jendel's factors as seed 001 §4.5 applies them per curve (one factor
/// for the whole curve: the decay with the distance from the lubricator, which seed 001 §3
/// describes but does not quantify, is not modelled). Only the Archard map has the factor
/// ([`crate::wear::WearLaw::on_rail`]).
pub fn wear_lubrication(lubrication: &crate::network::Lubrication) -> Lubrication {
    match lubrication {
        crate::network::Lubrication::None => Lubrication::Dry,
        crate::network::Lubrication::Natural => Lubrication::Natural,
        crate::network::Lubrication::Deliberate { .. } => Lubrication::Deliberate,
    }
}

/// Where a section rail's states come from: the trajectory of its rail curve, and which of
/// the curve's two rails it is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct RailCurveSide {
    pub curve: usize,
    /// 0: the rail left of travel, 1: right.
    pub travel_side: usize,
}

/// A section rail's track: the section's index and the track's index into `[single,
/// forward, reverse]` (the passage accounting's order).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct SectionTrack {
    pub section: usize,
    pub track: usize,
}

impl SectionTrack {
    /// Index of the track in the accounting's per-track lists (three per section).
    pub fn index(&self) -> usize {
        self.section * 3 + self.track
    }
}

/// The representative curve of one track of a section.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RailCell {
    pub section: usize,
    pub track: TrackUse,
    /// Direction the track is run in (a single track: forward).
    pub direction: Direction,
    /// Signed radius relative to the direction of travel, m (`None`: straight section).
    pub radius_m: Option<f64>,
    pub cant_m: f64,
    pub speed_mps: f64,
    /// Share of traversals with end 2 leading, from the reference sample.
    pub leading_two_share: f64,
}

/// Rail cells of every (section, track) of the network.
pub fn rail_cells(network: &Network, reference: &[VehicleHistory]) -> Vec<RailCell> {
    let counts = run_counts(reference);
    let mut out = Vec::new();
    for (i, section) in network.sections().iter().enumerate() {
        for &track in section.tracks() {
            let direction = match track {
                TrackUse::ReverseTrack => Direction::Reverse,
                _ => Direction::Forward,
            };
            let tightest = section
                .pieces()
                .iter()
                .filter(|p| p.radius_m() <= STRAIGHT_RADIUS_M)
                .max_by(|a, b| a.curvature_per_m.abs().total_cmp(&b.curvature_per_m.abs()));
            let radius_m = tightest.map(|p| 1.0 / p.curvature_along(direction));
            let (mut two, mut all) = (0.0, 0.0);
            let runs = counts.range((i as u32, Direction::Forward, LeadingEnd::One)..);
            for (&(_, direction, leading_end), &count) in runs.take_while(|(k, _)| k.0 == i as u32)
            {
                if section.track_use(direction) == track {
                    all += count;
                    if leading_end == LeadingEnd::Two {
                        two += count;
                    }
                }
            }
            out.push(RailCell {
                section: i,
                track,
                direction,
                radius_m,
                cant_m: tightest.map_or(0.0, |p| p.cant_outer_m()),
                speed_mps: section.speed_mps(direction),
                leading_two_share: if all > 0.0 { two / all } else { 0.5 },
            });
        }
    }
    out
}
