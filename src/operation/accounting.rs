//! Passage accounting: from operation histories (and traffic not simulated wheel by wheel),
//! per section, track and rail the vehicle passes, axle passages, tonnage and the mix of
//! vehicle types and wheel classes; per vehicle the exposure from which every wheel's km per
//! section, rail and curve class follow.
//!
//! Counting rule: each traversal of a section by a vehicle of n axles adds one vehicle pass
//! and n axle passages to **each** of the two rails of the track it uses, and its gross mass
//! to the track's tonnage (reported on both rails: the usual MGT per track). Each rail also
//! gets the wheels that rolled on it, by wheel class (the wheel's initial class; wheels with
//! their own profile file under "individual"). Rails are named looking forward along the
//! section; side a of a vehicle is on the left of the direction of travel when end 1 leads.
//!
//! Curve classes of wheel km: radius bands [`CURVE_BANDS_M`]; a wheel is on the outer rail of
//! a curve when it is on the right rail of a left curve or the left rail of a right curve
//! (looking forward; the outer rail is a property of the place, not of the running
//! direction).

use super::history::{LeadingEnd, VehicleHistory};
use crate::fleet::{ClassVariation, Fleet, InitialProfile, VehicleSide};
use crate::network::{Direction, Network, RailSide, TrackUse, Traversal};

/// Upper radius edges of the curve bands of wheel km, m: tram-tight (< 50 m, seed 000's
/// "radius smaller than 50 m"), then doubling bands up to the 10 000 m straight limit of the
/// virtual track (seed 002 Table 1's widest class ends there).
pub const CURVE_BANDS_M: [f64; 8] = [50.0, 100.0, 200.0, 400.0, 800.0, 1600.0, 3200.0, 10_000.0];

/// Number of curve bands plus straight track.
pub const CURVE_CLASSES: usize = CURVE_BANDS_M.len() + 1;

/// Band of a radius (m): 0 … 7 by [`CURVE_BANDS_M`], 8 = straight.
pub fn curve_class_of(radius_m: f64) -> usize {
    CURVE_BANDS_M.partition_point(|&edge| edge <= radius_m)
}

/// Label of a curve class.
pub fn curve_class_label(class: usize) -> String {
    match class {
        0 => format!("R < {} m", CURVE_BANDS_M[0]),
        c if c < CURVE_BANDS_M.len() => format!("{}–{} m", CURVE_BANDS_M[c - 1], CURVE_BANDS_M[c]),
        _ => format!(
            "straight (R ≥ {} m)",
            CURVE_BANDS_M[CURVE_BANDS_M.len() - 1]
        ),
    }
}

/// Traffic on one rail.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct RailTraffic {
    pub vehicle_passes: f64,
    pub axle_passages: f64,
    /// Gross tonnes over the track (the vehicle's whole mass), t.
    pub gross_tonnes: f64,
    /// Axle passages by vehicle type.
    pub axles_by_type: Vec<f64>,
    /// Wheels that rolled on this rail by wheel class; the last entry is "individual".
    pub wheels_by_class: Vec<f64>,
}

/// Exposure of one vehicle in one (section, direction, leading end).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ExposureCell {
    pub traversals: u64,
    pub km: f64,
}

/// One wheel's km on one rail of one section's track.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WheelSectionKm {
    pub section: usize,
    pub track: TrackUse,
    pub rail: RailSide,
    /// Axle position counted from the leading end, 1-based.
    pub position_from_front: u32,
    pub traversals: u64,
    pub km: f64,
}

/// Passages over every rail and the vehicles' exposures.
#[derive(Debug, Clone, PartialEq)]
pub struct PassageAccount {
    sections: usize,
    types: usize,
    classes: usize,
    rails: Vec<RailTraffic>,
    /// Per simulated vehicle: cells indexed [section][direction][leading end].
    exposures: Vec<Vec<ExposureCell>>,
    /// Per section: km of each curve class in left curves [.][0] and right curves [.][1]
    /// (straight counted in both halves equally, 0.5 each).
    curve_km: Vec<[[f64; 2]; CURVE_CLASSES]>,
}

fn rail_index(section: usize, track: TrackUse, rail: RailSide) -> usize {
    (section * 3 + track.index()) * 2 + rail.index()
}

fn direction_index(d: Direction) -> usize {
    match d {
        Direction::Forward => 0,
        Direction::Reverse => 1,
    }
}

fn leading_index(l: LeadingEnd) -> usize {
    match l {
        LeadingEnd::One => 0,
        LeadingEnd::Two => 1,
    }
}

/// The section rail that vehicle side a runs on.
pub fn rail_of_side_a(direction: Direction, leading: LeadingEnd) -> RailSide {
    // End 1 leading: side a on the left of travel; running forward, travel-left is the
    // section's left rail.
    match (direction, leading) {
        (Direction::Forward, LeadingEnd::One) | (Direction::Reverse, LeadingEnd::Two) => {
            RailSide::Left
        }
        _ => RailSide::Right,
    }
}

impl PassageAccount {
    /// An empty account for a network and fleet.
    pub fn new(network: &Network, fleet: &Fleet) -> Self {
        let sections = network.sections().len();
        let types = fleet.vehicle_types.len();
        let classes = fleet.wheel_classes.len();
        let empty = RailTraffic {
            axles_by_type: vec![0.0; types],
            wheels_by_class: vec![0.0; classes + 1],
            ..RailTraffic::default()
        };
        let curve_km = network
            .sections()
            .iter()
            .map(|s| {
                let mut km = [[0.0; 2]; CURVE_CLASSES];
                for p in s.pieces() {
                    let class = curve_class_of(p.radius_m());
                    let length_km = p.length_m / 1000.0;
                    if class == CURVE_CLASSES - 1 {
                        km[class][0] += 0.5 * length_km;
                        km[class][1] += 0.5 * length_km;
                    } else if p.curvature_per_m > 0.0 {
                        km[class][0] += length_km;
                    } else {
                        km[class][1] += length_km;
                    }
                }
                km
            })
            .collect();
        PassageAccount {
            sections,
            types,
            classes,
            rails: vec![empty; sections * 3 * 2],
            exposures: vec![vec![ExposureCell::default(); sections * 4]; fleet.vehicles.len()],
            curve_km,
        }
    }

    /// Adds one vehicle's history.
    pub fn add_history(&mut self, network: &Network, fleet: &Fleet, history: &VehicleHistory) {
        let vehicle = &fleet.vehicles[history.vehicle];
        let vt = &fleet.vehicle_types[vehicle.vehicle_type];
        let axles = f64::from(vt.axles);
        let class_of = |w: &crate::fleet::Wheel| match w.initial {
            InitialProfile::Class(c) => c,
            InitialProfile::File(_) => self.classes,
        };
        let mut side_classes = [vec![0.0; self.classes + 1], vec![0.0; self.classes + 1]];
        for w in &vehicle.wheels {
            let side = usize::from(w.side == VehicleSide::B);
            side_classes[side][class_of(w)] += 1.0;
        }
        for run in &history.runs {
            let section = run.section as usize;
            let s = network.section(section);
            let track = s.track_use(run.direction);
            let tonnes = (vt.tare_kg + f64::from(run.payload_kg)) / 1000.0;
            let a_rail = rail_of_side_a(run.direction, run.leading_end);
            for rail in RailSide::BOTH {
                let r = &mut self.rails[rail_index(section, track, rail)];
                r.vehicle_passes += 1.0;
                r.axle_passages += axles;
                r.gross_tonnes += tonnes;
                r.axles_by_type[vehicle.vehicle_type] += axles;
                let side = usize::from(rail != a_rail);
                for (total, n) in r.wheels_by_class.iter_mut().zip(&side_classes[side]) {
                    *total += n;
                }
            }
            let cell =
                (section * 2 + direction_index(run.direction)) * 2 + leading_index(run.leading_end);
            let e = &mut self.exposures[history.vehicle][cell];
            e.traversals += 1;
            e.km += s.length_m() / 1000.0;
        }
    }

    /// Adds traffic not simulated wheel by wheel over `days` days (expected counts; class
    /// probabilities per day from the traffic's variation, Dirichlet draws from `rng`).
    pub fn add_other_traffic<R: rand::Rng + ?Sized>(
        &mut self,
        network: &Network,
        fleet: &Fleet,
        traffic: usize,
        traversals: &[Traversal],
        days: u64,
        rng: &mut R,
    ) {
        let o = &fleet.other_traffic[traffic];
        let vt = &fleet.vehicle_types[o.vehicle_type];
        let axles = f64::from(vt.axles);
        let tonnes = vt.mean_mass_kg() / 1000.0;
        let reverse: Vec<Traversal> = traversals
            .iter()
            .rev()
            .map(|t| Traversal {
                section: t.section,
                direction: t.direction.opposite(),
            })
            .collect();
        for day in 0..days {
            let p = daily_probabilities(&o.variation, &o.class_probabilities, day, rng);
            let directions: &[&[Traversal]] = if o.both_directions {
                &[traversals, &reverse]
            } else {
                &[traversals]
            };
            for list in directions {
                for t in list.iter() {
                    let track = network.section(t.section).track_use(t.direction);
                    for rail in RailSide::BOTH {
                        let r = &mut self.rails[rail_index(t.section, track, rail)];
                        r.vehicle_passes += o.runs_per_day;
                        r.axle_passages += o.runs_per_day * axles;
                        r.gross_tonnes += o.runs_per_day * tonnes;
                        r.axles_by_type[o.vehicle_type] += o.runs_per_day * axles;
                        for (total, pj) in r.wheels_by_class.iter_mut().zip(&p) {
                            *total += o.runs_per_day * axles * pj;
                        }
                    }
                }
            }
        }
    }

    pub fn sections(&self) -> usize {
        self.sections
    }

    pub fn vehicle_types(&self) -> usize {
        self.types
    }

    /// Wheel classes (the "individual" column is index `wheel_classes()`).
    pub fn wheel_classes(&self) -> usize {
        self.classes
    }

    /// Traffic on one rail.
    pub fn rail(&self, section: usize, track: TrackUse, rail: RailSide) -> &RailTraffic {
        &self.rails[rail_index(section, track, rail)]
    }

    /// Exposure of a vehicle in (section, direction, leading end).
    pub fn exposure(
        &self,
        vehicle: usize,
        section: usize,
        direction: Direction,
        leading: LeadingEnd,
    ) -> ExposureCell {
        self.exposures[vehicle]
            [(section * 2 + direction_index(direction)) * 2 + leading_index(leading)]
    }

    /// Vehicle passes per section and direction (the virtual track's traffic weights).
    pub fn passes_by_direction(&self, network: &Network) -> Vec<[f64; 2]> {
        (0..self.sections)
            .map(|s| {
                let section = network.section(s);
                [Direction::Forward, Direction::Reverse].map(|d| {
                    let track = section.track_use(d);
                    let total = self.rail(s, track, RailSide::Left).vehicle_passes;
                    if track == TrackUse::Single {
                        // Both directions share the rails: split by the vehicles' exposures.
                        self.single_track_share(s, d) * total
                    } else {
                        total
                    }
                })
            })
            .collect()
    }

    fn single_track_share(&self, section: usize, direction: Direction) -> f64 {
        let count = |d: Direction| -> f64 {
            (0..self.exposures.len())
                .map(|v| {
                    [LeadingEnd::One, LeadingEnd::Two]
                        .iter()
                        .map(|&l| self.exposure(v, section, d, l).traversals as f64)
                        .sum::<f64>()
                })
                .sum()
        };
        let (this, other) = (count(direction), count(direction.opposite()));
        if this + other > 0.0 {
            this / (this + other)
        } else {
            0.5
        }
    }

    /// One wheel's km per (section, track, rail, position from the front).
    pub fn wheel_section_km(
        &self,
        network: &Network,
        fleet: &Fleet,
        vehicle: usize,
        axle: u32,
        side: VehicleSide,
    ) -> Vec<WheelSectionKm> {
        let axles = fleet.vehicle_types[fleet.vehicles[vehicle].vehicle_type].axles;
        let mut out = Vec::new();
        for section in 0..self.sections {
            for direction in [Direction::Forward, Direction::Reverse] {
                for leading in [LeadingEnd::One, LeadingEnd::Two] {
                    let e = self.exposure(vehicle, section, direction, leading);
                    if e.traversals == 0 {
                        continue;
                    }
                    let a_rail = rail_of_side_a(direction, leading);
                    out.push(WheelSectionKm {
                        section,
                        track: network.section(section).track_use(direction),
                        rail: if side == VehicleSide::A {
                            a_rail
                        } else {
                            a_rail.opposite()
                        },
                        position_from_front: match leading {
                            LeadingEnd::One => axle,
                            LeadingEnd::Two => axles + 1 - axle,
                        },
                        traversals: e.traversals,
                        km: e.km,
                    });
                }
            }
        }
        out
    }

    /// One wheel's km per curve class on the outer [.][0] and inner [.][1] rail (straight
    /// track split equally between the two).
    pub fn wheel_curve_km(&self, vehicle: usize, side: VehicleSide) -> [[f64; 2]; CURVE_CLASSES] {
        let mut out = [[0.0; 2]; CURVE_CLASSES];
        for section in 0..self.sections {
            let length_km = self.curve_km[section]
                .iter()
                .map(|c| c[0] + c[1])
                .sum::<f64>();
            for direction in [Direction::Forward, Direction::Reverse] {
                for leading in [LeadingEnd::One, LeadingEnd::Two] {
                    let e = self.exposure(vehicle, section, direction, leading);
                    if e.traversals == 0 || length_km == 0.0 {
                        continue;
                    }
                    let a_rail = rail_of_side_a(direction, leading);
                    let rail = if side == VehicleSide::A {
                        a_rail
                    } else {
                        a_rail.opposite()
                    };
                    let runs = e.km / length_km;
                    for (class, km) in self.curve_km[section].iter().enumerate() {
                        // Right rail: outer in left curves; left rail: outer in right curves.
                        let (outer, inner) = match rail {
                            RailSide::Right => (km[0], km[1]),
                            RailSide::Left => (km[1], km[0]),
                        };
                        out[class][0] += runs * outer;
                        out[class][1] += runs * inner;
                    }
                }
            }
        }
        out
    }
}

/// The class probabilities of other traffic on one day.
fn daily_probabilities<R: rand::Rng + ?Sized>(
    variation: &ClassVariation,
    base: &[f64],
    day: u64,
    rng: &mut R,
) -> Vec<f64> {
    let mut p = match variation {
        ClassVariation::Fixed => base.to_vec(),
        ClassVariation::Schedule(periods) => {
            // The day's midday decides the period (a period starting mid-day applies from the
            // next day on, when its from_day is fractional).
            let t = day as f64 + 0.5;
            let current = periods
                .iter()
                .rev()
                .find(|(from, _)| *from <= t)
                .map_or(base, |(_, p)| p.as_slice());
            current.to_vec()
        }
        ClassVariation::Dirichlet { concentration } => dirichlet(base, *concentration, rng),
    };
    // The "individual" column: other traffic has none.
    p.push(0.0);
    p
}

/// A Dirichlet(α₀ p) draw as normalised independent Gamma(α₀ p_j, 1) draws (classes with
/// p_j = 0 stay at 0).
fn dirichlet<R: rand::Rng + ?Sized>(p: &[f64], concentration: f64, rng: &mut R) -> Vec<f64> {
    use rand_distr::{Distribution, Gamma};
    let draws: Vec<f64> = p
        .iter()
        .map(|&pj| {
            if pj > 0.0 {
                Gamma::new(concentration * pj, 1.0).map_or(pj, |g| g.sample(rng))
            } else {
                0.0
            }
        })
        .collect();
    let total: f64 = draws.iter().sum();
    if total > 0.0 {
        draws.iter().map(|d| d / total).collect()
    } else {
        p.to_vec()
    }
}
