//! The railway network as a petgraph directed graph: nodes (stations, junctions, depots) and,
//! for every section of the file, two edges — forward (`from` → `to`, the direction its
//! geometry is written in) and reverse — each carrying a [`Traversal`]. Loading resolves the
//! file defaults, converts to SI, builds each section's geometry with the track module and
//! checks everything a route or the planner will rely on.
//!
//! Rails are named looking forward: on a left curve (κ > 0) the left rail is the inner (low)
//! rail. On double track the forward and reverse tracks are separate rails with the same
//! per-side data; on single track both directions run over the same two rails.

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use petgraph::graph::{DiGraph, EdgeIndex, NodeIndex};
use petgraph::visit::EdgeRef;

use super::error::{NetworkError, NetworkFileError, RouteError};
use super::pieces::{piece_count, section_pieces, Piece, MAX_NETWORK_PIECES};
use super::spec::{
    FrictionClass, LubricationKind, NetworkSpec, NodeKind, RailSpec, RailSteel, SectionEntrySpec,
    TrackLayout,
};
use crate::profile::io::{read_profile, ReadOptions};
use crate::profile::ProfileKind;
use crate::track::{load_irregularity_csv, IrregularityModel, IrregularitySpec, Section};

/// km/h → m/s.
const KMH: f64 = 1.0 / 3.6;
/// Highest plausible line speed, km/h: above every high-speed line in service (350 km/h)
/// with margin; beyond it a value is a typo (m/s for km/h the other way round is caught by
/// nothing, so say the unit in every message).
const MAX_SPEED_KMH: f64 = 400.0;

/// A node of the network.
#[derive(Debug, Clone, PartialEq)]
pub struct Node {
    pub id: String,
    pub name: String,
    pub kind: NodeKind,
}

/// Which way a section is run: forward = from → to, as its geometry is written.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Direction {
    Forward,
    Reverse,
}

impl Direction {
    pub fn opposite(self) -> Self {
        match self {
            Direction::Forward => Direction::Reverse,
            Direction::Reverse => Direction::Forward,
        }
    }

    pub fn name(self) -> &'static str {
        match self {
            Direction::Forward => "forward",
            Direction::Reverse => "reverse",
        }
    }
}

/// The edge weight: one section run in one direction.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct Traversal {
    /// Index into [`Network::sections`].
    pub section: usize,
    pub direction: Direction,
}

/// The physical track of a section a traversal uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum TrackUse {
    /// Single track: both directions on the same rails.
    Single,
    /// Double track, the track run forward.
    ForwardTrack,
    /// Double track, the track run in reverse.
    ReverseTrack,
}

impl TrackUse {
    pub fn name(self) -> &'static str {
        match self {
            TrackUse::Single => "single",
            TrackUse::ForwardTrack => "forward",
            TrackUse::ReverseTrack => "reverse",
        }
    }

    /// Dense index 0..3 for tables.
    pub fn index(self) -> usize {
        match self {
            TrackUse::Single => 0,
            TrackUse::ForwardTrack => 1,
            TrackUse::ReverseTrack => 2,
        }
    }
}

/// A rail, named looking forward along its section.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum RailSide {
    Left,
    Right,
}

impl RailSide {
    pub const BOTH: [RailSide; 2] = [RailSide::Left, RailSide::Right];

    pub fn name(self) -> &'static str {
        match self {
            RailSide::Left => "left",
            RailSide::Right => "right",
        }
    }

    pub fn index(self) -> usize {
        match self {
            RailSide::Left => 0,
            RailSide::Right => 1,
        }
    }

    pub fn opposite(self) -> Self {
        match self {
            RailSide::Left => RailSide::Right,
            RailSide::Right => RailSide::Left,
        }
    }
}

/// Lubrication of a rail's gauge face.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Lubrication {
    None,
    Natural,
    /// Deliberate, from a trackside lubricator this far (m, in the direction of travel)
    /// before the section's entry point: a point s metres into the section lies
    /// s + lubricator_distance_m after the lubricator. Negative: the lubricator stands inside
    /// the section. Given for the forward track (and single track); on double track the
    /// reverse track is taken to have its own lubricator at the same distance before its
    /// entry point (the section end).
    Deliberate {
        lubricator_distance_m: f64,
    },
}

impl Lubrication {
    pub fn name(&self) -> &'static str {
        match self {
            Lubrication::None => "none",
            Lubrication::Natural => "natural",
            Lubrication::Deliberate { .. } => "deliberate",
        }
    }
}

/// One rail of a section.
#[derive(Debug, Clone, PartialEq)]
pub struct Rail {
    /// Profile file, resolved against the network file's folder (checked to be a rail).
    pub profile: PathBuf,
    pub lubrication: Lubrication,
    pub friction_class: FrictionClass,
}

/// Where a section's track irregularities come from.
#[derive(Debug, Clone, PartialEq)]
pub enum IrregularitySource {
    /// A PSD model (realisations drawn by the track module).
    Model(IrregularitySpec),
    /// A measured file (checked to parse).
    Measured(PathBuf),
}

/// A validated section of the network, SI.
#[derive(Debug, Clone)]
pub struct TrackSection {
    pub id: String,
    pub name: Option<String>,
    pub from: NodeIndex,
    pub to: NodeIndex,
    pub layout: TrackLayout,
    /// Line speed forward and in reverse, m/s.
    pub speed_mps: [f64; 2],
    pub rail_steel: RailSteel,
    /// Left and right rail (looking forward).
    pub rails: [Rail; 2],
    pub irregularity: IrregularitySource,
    pub geometry: Section,
    pieces: Vec<Piece>,
}

impl TrackSection {
    pub fn length_m(&self) -> f64 {
        self.geometry.length_m()
    }

    /// Line speed in a direction, m/s.
    pub fn speed_mps(&self, direction: Direction) -> f64 {
        match direction {
            Direction::Forward => self.speed_mps[0],
            Direction::Reverse => self.speed_mps[1],
        }
    }

    /// Nominal running time at line speed, s.
    pub fn running_time_s(&self, direction: Direction) -> f64 {
        self.length_m() / self.speed_mps(direction)
    }

    /// The physical track a traversal in `direction` uses.
    pub fn track_use(&self, direction: Direction) -> TrackUse {
        match (self.layout, direction) {
            (TrackLayout::Single, _) => TrackUse::Single,
            (TrackLayout::Double, Direction::Forward) => TrackUse::ForwardTrack,
            (TrackLayout::Double, Direction::Reverse) => TrackUse::ReverseTrack,
        }
    }

    /// The tracks this section has (one or two).
    pub fn tracks(&self) -> &'static [TrackUse] {
        match self.layout {
            TrackLayout::Single => &[TrackUse::Single],
            TrackLayout::Double => &[TrackUse::ForwardTrack, TrackUse::ReverseTrack],
        }
    }

    pub fn rail(&self, side: RailSide) -> &Rail {
        &self.rails[side.index()]
    }

    /// Constant-curvature pieces, forward direction.
    pub fn pieces(&self) -> &[Piece] {
        &self.pieces
    }
}

/// A validated network.
#[derive(Debug, Clone)]
pub struct Network {
    pub name: String,
    pub description: Option<String>,
    /// The file it was read from (or a label for in-memory text).
    pub source: PathBuf,
    graph: DiGraph<Node, Traversal>,
    sections: Vec<TrackSection>,
    node_ids: HashMap<String, NodeIndex>,
    section_ids: HashMap<String, usize>,
}

impl Network {
    /// Reads and validates a network file; relative paths inside resolve against its folder.
    pub fn load(path: &Path) -> Result<Self, NetworkFileError> {
        let text = std::fs::read_to_string(path).map_err(|e| NetworkError::Io(e).in_file(path))?;
        let base = path.parent().unwrap_or(Path::new("."));
        Self::from_toml_str(&text, base, path)
    }

    /// Parses network TOML; `base` resolves relative files, `label` names it in errors.
    pub fn from_toml_str(text: &str, base: &Path, label: &Path) -> Result<Self, NetworkFileError> {
        let spec: NetworkSpec =
            toml::from_str(text).map_err(|e| NetworkError::Syntax(e.to_string()).in_file(label))?;
        Self::from_spec(&spec, base, label)
    }

    /// Validates a parsed network file.
    pub fn from_spec(
        spec: &NetworkSpec,
        base: &Path,
        label: &Path,
    ) -> Result<Self, NetworkFileError> {
        build(spec, base, label).map_err(|e| e.in_file(label))
    }

    pub fn graph(&self) -> &DiGraph<Node, Traversal> {
        &self.graph
    }

    pub fn sections(&self) -> &[TrackSection] {
        &self.sections
    }

    pub fn section(&self, index: usize) -> &TrackSection {
        &self.sections[index]
    }

    pub fn node(&self, index: NodeIndex) -> &Node {
        &self.graph[index]
    }

    pub fn node_index(&self, id: &str) -> Option<NodeIndex> {
        self.node_ids.get(id).copied()
    }

    pub fn section_index(&self, id: &str) -> Option<usize> {
        self.section_ids.get(id).copied()
    }

    /// Nodes in file order.
    pub fn nodes(&self) -> impl Iterator<Item = (NodeIndex, &Node)> {
        self.graph.node_indices().map(move |i| (i, &self.graph[i]))
    }

    /// Route length of all sections, m (each section once, whatever its track count).
    pub fn line_length_m(&self) -> f64 {
        self.sections.iter().map(TrackSection::length_m).sum()
    }

    /// Weakly connected parts of the network.
    pub fn connected_parts(&self) -> usize {
        petgraph::algo::connected_components(&self.graph)
    }

    /// Start and end node of a traversal.
    pub fn ends(&self, t: Traversal) -> (NodeIndex, NodeIndex) {
        let s = &self.sections[t.section];
        match t.direction {
            Direction::Forward => (s.from, s.to),
            Direction::Reverse => (s.to, s.from),
        }
    }

    /// The traversals of a node path (`key` names the path in errors). Each consecutive pair
    /// must be joined by exactly one section.
    pub fn route(&self, nodes: &[String], key: &str) -> Result<Vec<Traversal>, RouteError> {
        if nodes.len() < 2 {
            return Err(RouteError::TooShort {
                key: key.to_string(),
            });
        }
        let mut indices = Vec::with_capacity(nodes.len());
        for (i, id) in nodes.iter().enumerate() {
            let index = self.node_index(id).ok_or_else(|| RouteError::UnknownNode {
                key: format!("{key}[{i}]"),
                id: id.clone(),
            })?;
            indices.push(index);
        }
        indices
            .windows(2)
            .enumerate()
            .map(|(i, pair)| self.edge_between(pair[0], pair[1], &format!("{key}[{i}..{}]", i + 1)))
            .collect()
    }

    fn edge_between(&self, a: NodeIndex, b: NodeIndex, key: &str) -> Result<Traversal, RouteError> {
        let edges: Vec<EdgeIndex> = self.graph.edges_connecting(a, b).map(|e| e.id()).collect();
        match edges.as_slice() {
            [one] => Ok(self.graph[*one]),
            [] => Err(RouteError::NoSection {
                key: key.to_string(),
                from: self.graph[a].id.clone(),
                to: self.graph[b].id.clone(),
            }),
            many => {
                let mut ids: Vec<&str> = many
                    .iter()
                    .map(|e| self.sections[self.graph[*e].section].id.as_str())
                    .collect();
                ids.sort_unstable();
                Err(RouteError::Ambiguous {
                    key: key.to_string(),
                    from: self.graph[a].id.clone(),
                    to: self.graph[b].id.clone(),
                    count: many.len(),
                    ids: ids.join(", "),
                })
            }
        }
    }
}

fn build(spec: &NetworkSpec, base: &Path, label: &Path) -> Result<Network, NetworkError> {
    if spec.nodes.is_empty() {
        return Err(NetworkError::NoNodes);
    }
    if spec.sections.is_empty() {
        return Err(NetworkError::NoSections);
    }
    let mut graph = DiGraph::new();
    let mut node_ids = HashMap::new();
    for (i, n) in spec.nodes.iter().enumerate() {
        let key = format!("node[{i}].id");
        check_id(&key, &n.id)?;
        if let Some(&first) = node_ids.get(&n.id) {
            let first: NodeIndex = first;
            return Err(NetworkError::DuplicateId {
                key,
                id: n.id.clone(),
                first_key: format!("node[{}].id", first.index()),
            });
        }
        let index = graph.add_node(Node {
            id: n.id.clone(),
            name: n.name.clone().unwrap_or_else(|| n.id.clone()),
            kind: n.kind,
        });
        node_ids.insert(n.id.clone(), index);
    }
    let mut profiles = ProfileChecks::default();
    let mut pieces = 0.0;
    let mut sections = Vec::with_capacity(spec.sections.len());
    let mut section_ids: HashMap<String, usize> = HashMap::new();
    for (i, entry) in spec.sections.iter().enumerate() {
        let key = format!("section[{i}]");
        check_id(&format!("{key}.id"), &entry.id)?;
        if let Some(&first) = section_ids.get(&entry.id) {
            return Err(NetworkError::DuplicateId {
                key: format!("{key}.id"),
                id: entry.id.clone(),
                first_key: format!("section[{first}].id"),
            });
        }
        let section = build_section(
            spec,
            entry,
            &key,
            &node_ids,
            base,
            (&mut profiles, &mut pieces),
        )?;
        section_ids.insert(entry.id.clone(), i);
        sections.push(section);
    }
    for (i, s) in sections.iter().enumerate() {
        graph.add_edge(
            s.from,
            s.to,
            Traversal {
                section: i,
                direction: Direction::Forward,
            },
        );
        graph.add_edge(
            s.to,
            s.from,
            Traversal {
                section: i,
                direction: Direction::Reverse,
            },
        );
    }
    Ok(Network {
        name: spec.network.name.clone(),
        description: spec.network.description.clone(),
        source: label.to_path_buf(),
        graph,
        sections,
        node_ids,
        section_ids,
    })
}

fn check_id(key: &str, id: &str) -> Result<(), NetworkError> {
    if id.is_empty() || id.chars().any(|c| c.is_whitespace() || c == ',') {
        return Err(NetworkError::BadId {
            key: key.to_string(),
            id: id.to_string(),
        });
    }
    Ok(())
}

fn node_of(
    key: &str,
    id: &str,
    node_ids: &HashMap<String, NodeIndex>,
) -> Result<NodeIndex, NetworkError> {
    node_ids.get(id).copied().ok_or_else(|| {
        let mut known: Vec<&str> = node_ids.keys().map(String::as_str).collect();
        known.sort_unstable();
        NetworkError::UnknownNode {
            key: key.to_string(),
            id: id.to_string(),
            known: known.join(", "),
        }
    })
}

fn build_section(
    spec: &NetworkSpec,
    entry: &SectionEntrySpec,
    key: &str,
    node_ids: &HashMap<String, NodeIndex>,
    base: &Path,
    (profiles, pieces_so_far): (&mut ProfileChecks, &mut f64),
) -> Result<TrackSection, NetworkError> {
    let from = node_of(&format!("{key}.from"), &entry.from, node_ids)?;
    let to = node_of(&format!("{key}.to"), &entry.to, node_ids)?;
    if from == to {
        return Err(NetworkError::SelfLoop {
            key: key.to_string(),
            node: entry.from.clone(),
        });
    }
    let defaults = &spec.defaults;
    let layout = entry
        .track
        .or(defaults.track)
        .ok_or_else(|| NetworkError::Missing {
            key: format!("{key}.track"),
            default_key: ".track",
        })?;
    let forward_kmh =
        entry
            .speed_kmh
            .or(defaults.speed_kmh)
            .ok_or_else(|| NetworkError::Missing {
                key: format!("{key}.speed_kmh"),
                default_key: ".speed_kmh",
            })?;
    check_speed(&format!("{key}.speed_kmh"), forward_kmh)?;
    let reverse_kmh = entry.speed_reverse_kmh.unwrap_or(forward_kmh);
    check_speed(&format!("{key}.speed_reverse_kmh"), reverse_kmh)?;
    let rail_steel =
        entry
            .rail_steel
            .or(defaults.rail_steel)
            .ok_or_else(|| NetworkError::Missing {
                key: format!("{key}.rail_steel"),
                default_key: ".rail_steel",
            })?;
    let geometry = section_geometry(entry, key, base)?;
    if geometry.length_m() <= 0.0 {
        return Err(NetworkError::ZeroLength {
            key: key.to_string(),
        });
    }
    *pieces_so_far += piece_count(&geometry);
    if *pieces_so_far > MAX_NETWORK_PIECES as f64 {
        return Err(NetworkError::TooManyPieces {
            key: format!("{key}.geometry"),
            pieces: *pieces_so_far,
            max: MAX_NETWORK_PIECES,
            max_km: MAX_NETWORK_PIECES as f64 * super::pieces::TRANSITION_PIECE_M / 1000.0,
        });
    }
    let rails = [
        resolve_rail(
            &entry.left_rail,
            &defaults.rail,
            &format!("{key}.left_rail"),
            base,
            profiles,
            geometry.length_m(),
        )?,
        resolve_rail(
            &entry.right_rail,
            &defaults.rail,
            &format!("{key}.right_rail"),
            base,
            profiles,
            geometry.length_m(),
        )?,
    ];
    let irregularity = section_irregularity(entry, defaults.irregularity.as_deref(), key, base)?;
    let pieces = section_pieces(&geometry);
    Ok(TrackSection {
        id: entry.id.clone(),
        name: entry.name.clone(),
        from,
        to,
        layout,
        speed_mps: [forward_kmh * KMH, reverse_kmh * KMH],
        rail_steel,
        rails,
        irregularity,
        geometry,
        pieces,
    })
}

fn check_speed(key: &str, kmh: f64) -> Result<(), NetworkError> {
    if !(kmh.is_finite() && kmh > 0.0 && kmh <= MAX_SPEED_KMH) {
        return Err(NetworkError::Value {
            key: key.to_string(),
            value: kmh,
            unit: "km/h",
            reason: "a line speed must be positive and at most 400 km/h",
        });
    }
    Ok(())
}

fn section_geometry(
    entry: &SectionEntrySpec,
    key: &str,
    base: &Path,
) -> Result<Section, NetworkError> {
    match (&entry.geometry, &entry.geometry_file) {
        (Some(spec), None) => {
            if spec.elements.is_empty() {
                return Err(NetworkError::ZeroLength {
                    key: format!("{key}.geometry"),
                });
            }
            Section::new(spec).map_err(|source| NetworkError::Geometry {
                key: format!("{key}.geometry"),
                source,
            })
        }
        (None, Some(file)) => {
            Section::load(&base.join(file)).map_err(|source| NetworkError::GeometryFile {
                key: format!("{key}.geometry_file"),
                source: Box::new(source),
            })
        }
        (a, b) => Err(NetworkError::GeometrySource {
            key: key.to_string(),
            found: usize::from(a.is_some()) + usize::from(b.is_some()),
        }),
    }
}

fn resolve_rail(
    rail: &RailSpec,
    defaults: &RailSpec,
    key: &str,
    base: &Path,
    profiles: &mut ProfileChecks,
    section_length_m: f64,
) -> Result<Rail, NetworkError> {
    let (file, file_key) = match (&rail.profile, &defaults.profile) {
        (Some(f), _) => (f, format!("{key}.profile")),
        (None, Some(f)) => (f, "defaults.rail.profile".to_string()),
        (None, None) => {
            return Err(NetworkError::Missing {
                key: format!("{key}.profile"),
                default_key: ".rail.profile",
            })
        }
    };
    let profile = profiles.check(&file_key, file, base)?;
    let kind = rail
        .lubrication
        .or(defaults.lubrication)
        .unwrap_or(LubricationKind::None);
    let distance = rail.lubricator_distance_m;
    let lubrication = match (kind, distance) {
        (LubricationKind::Deliberate, Some(d)) => {
            if !(d.is_finite() && d > -section_length_m) {
                return Err(NetworkError::Value {
                    key: format!("{key}.lubricator_distance_m"),
                    value: d,
                    unit: "m",
                    reason:
                        "the lubricator must stand before the section or inside it (a distance \
                        above minus the section length)",
                });
            }
            Lubrication::Deliberate {
                lubricator_distance_m: d,
            }
        }
        (LubricationKind::Deliberate, None) => {
            return Err(NetworkError::LubricatorDistanceMissing {
                key: key.to_string(),
            })
        }
        (_, Some(_)) => {
            return Err(NetworkError::LubricatorWithoutLubrication {
                key: key.to_string(),
            })
        }
        (LubricationKind::None, None) => Lubrication::None,
        (LubricationKind::Natural, None) => Lubrication::Natural,
    };
    // A deliberately lubricated rail runs in seed 001's lubricated friction collective unless
    // the file says otherwise; every other rail in the dry one.
    let friction_class =
        rail.friction_class
            .or(defaults.friction_class)
            .unwrap_or(match lubrication {
                Lubrication::Deliberate { .. } => FrictionClass::Lubricated,
                _ => FrictionClass::Dry,
            });
    Ok(Rail {
        profile,
        lubrication,
        friction_class,
    })
}

/// Profile files already checked (each file is read once per network).
#[derive(Default)]
struct ProfileChecks {
    checked: HashMap<PathBuf, ()>,
}

impl ProfileChecks {
    fn check(&mut self, key: &str, file: &str, base: &Path) -> Result<PathBuf, NetworkError> {
        let resolved = base.join(file);
        if self.checked.contains_key(&resolved) {
            return Ok(resolved);
        }
        if !resolved.is_file() {
            return Err(NetworkError::MissingProfile {
                key: key.to_string(),
                file: file.to_string(),
                resolved,
            });
        }
        let read = read_profile(&resolved, ReadOptions::default()).map_err(|e| {
            NetworkError::BadProfile {
                key: key.to_string(),
                file: file.to_string(),
                source: Box::new(e),
            }
        })?;
        if read.profile.kind() != ProfileKind::Rail {
            return Err(NetworkError::WheelProfileOnRail {
                key: key.to_string(),
                file: file.to_string(),
            });
        }
        self.checked.insert(resolved.clone(), ());
        Ok(resolved)
    }
}

fn section_irregularity(
    entry: &SectionEntrySpec,
    default: Option<&str>,
    key: &str,
    base: &Path,
) -> Result<IrregularitySource, NetworkError> {
    let given = usize::from(entry.irregularity.is_some())
        + usize::from(entry.irregularity_spec.is_some())
        + usize::from(entry.irregularity_file.is_some());
    if given > 1 {
        return Err(NetworkError::IrregularitySource {
            key: key.to_string(),
            found: given,
        });
    }
    if let Some(spec) = &entry.irregularity_spec {
        spec.channel_psds()
            .map_err(|source| NetworkError::Irregularity {
                key: format!("{key}.irregularity_spec"),
                name: spec.spectrum.label(),
                source,
            })?;
        return Ok(IrregularitySource::Model(spec.clone()));
    }
    if let Some(file) = &entry.irregularity_file {
        let path = base.join(file);
        load_irregularity_csv(&path).map_err(|source| NetworkError::IrregularityFile {
            key: format!("{key}.irregularity_file"),
            source: Box::new(source),
        })?;
        return Ok(IrregularitySource::Measured(path));
    }
    let (name, name_key) = match (&entry.irregularity, default) {
        (Some(n), _) => (n.as_str(), format!("{key}.irregularity")),
        (None, Some(n)) => (n, "defaults.irregularity".to_string()),
        (None, None) => {
            return Err(NetworkError::Missing {
                key: format!("{key}.irregularity"),
                default_key: ".irregularity",
            })
        }
    };
    let model =
        IrregularityModel::from_name(name).map_err(|source| NetworkError::Irregularity {
            key: name_key,
            name: name.to_string(),
            source,
        })?;
    Ok(IrregularitySource::Model(IrregularitySpec::new(model)))
}
