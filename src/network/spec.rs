//! Network files as written (TOML, `deny_unknown_fields`): nodes, sections, per-rail data and
//! file-wide defaults. Units are in the keys (`speed_kmh`, `lubricator_distance_m`); the
//! conversion to SI and every check happen in [`super::graph`].
//!
//! ```toml
//! [network]
//! name = "Florence tram line T1 (modelled)"
//!
//! [defaults]                       # optional; a section key left out falls back to these
//! track = "double"                 # "single" | "double"
//! speed_kmh = 50.0
//! rail_steel = "R260"
//! irregularity = "fra4"            # a model name of `track irregularity --model`
//! [defaults.rail]                  # both rails
//! profile = "rails/uic60_1in40.csv"   # relative to this file's folder
//! lubrication = "none"             # "none" | "natural" | "deliberate": the planner divides
//!                                  # the Archard map's k by 5.5 / 11 on that rail (seed 001
//!                                  # §4.5; the lubricator distance is recorded, not used)
//! friction_class = "dry"           # "dry" | "lubricated" (seed 001 §4.3 collectives)
//!
//! [[node]]
//! id = "SMN"
//! name = "Alamanni – Stazione SMN"
//! kind = "station"                 # "station" | "junction" | "depot" | "boundary"
//!
//! [[section]]
//! id = "S01"
//! from = "SMN"                     # geometry runs from `from` to `to` ("forward")
//! to = "VAL"
//! speed_kmh = 30.0                 # line speed forward; speed_reverse_kmh for the other way
//! [section.right_rail]             # rails named looking forward (from → to)
//! lubrication = "deliberate"
//! lubricator_distance_m = 56.0     # from the lubricator to the section start (< 0: inside)
//! [section.geometry]               # a track section (see `railwear::track`)
//! [[section.geometry.element]]
//! kind = "straight"
//! length_m = 250.0
//! ```
//!
//! Instead of `irregularity`, a section may give a full `[section.irregularity_spec]` (the
//! track module's `IrregularitySpec`) or a measured file `irregularity_file = "…csv"`;
//! instead of `[section.geometry]`, `geometry_file = "…toml"` (a track section file).

use serde::Deserialize;

use crate::track::{IrregularitySpec, SectionSpec};

/// A whole network file.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NetworkSpec {
    pub network: NetworkHeader,
    #[serde(default)]
    pub defaults: SectionDefaults,
    #[serde(rename = "node", default)]
    pub nodes: Vec<NodeSpec>,
    #[serde(rename = "section", default)]
    pub sections: Vec<SectionEntrySpec>,
}

/// `[network]`: what the file describes.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NetworkHeader {
    pub name: String,
    #[serde(default)]
    pub description: Option<String>,
}

/// What a node is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum NodeKind {
    Station,
    Junction,
    Depot,
    /// A point where section properties change (speed, lubrication, curve data) without a
    /// stop or a switch.
    Boundary,
}

/// `[[node]]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NodeSpec {
    pub id: String,
    #[serde(default)]
    pub name: Option<String>,
    pub kind: NodeKind,
}

/// Single track (both directions on the same rails) or double track (one track each way).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum TrackLayout {
    Single,
    Double,
}

/// Lubrication of one rail's gauge face (seed 001 §3.1: deliberate lubrication of high rails
/// from trackside boxes; natural lubrication by weather and contamination).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum LubricationKind {
    None,
    Natural,
    Deliberate,
}

/// Friction collective of a rail: the two of seed 001 §4.3 (lubricated 0.10/0.15/0.20, dry
/// 0.25/0.35/0.45, weights 1/6, 2/3, 1/6). The values belong to the planner; the network
/// only says which collective applies.
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Deserialize, serde::Serialize,
)]
#[serde(rename_all = "snake_case")]
pub enum FrictionClass {
    Dry,
    Lubricated,
}

/// Rail steel grades of EN 13674-1 (by minimum hardness). `UIC900A`, the older name the
/// seeds use (seed 000 twin-disc tests, seed 001 §3.1.2), is read as R260 (UIC 900A and R260
/// share the 880–1030 MPa tensile class; commonly treated as equivalent).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, serde::Serialize)]
pub enum RailSteel {
    R200,
    R220,
    #[serde(alias = "UIC900A", alias = "900A")]
    R260,
    R260Mn,
    R320Cr,
    R350HT,
    R350LHT,
    R370CrHT,
    R400HT,
}

/// One rail's keys; each falls back to `[defaults.rail]`.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RailSpec {
    /// Profile file, relative to the network file's folder.
    #[serde(default)]
    pub profile: Option<String>,
    #[serde(default)]
    pub lubrication: Option<LubricationKind>,
    /// Distance in the direction of travel from the lubricator to the section's entry point,
    /// m (deliberate lubrication only); negative when the lubricator stands inside the
    /// section, that far after its start. See [`super::graph::Lubrication`].
    #[serde(default)]
    pub lubricator_distance_m: Option<f64>,
    #[serde(default)]
    pub friction_class: Option<FrictionClass>,
}

/// `[defaults]`: values for sections that leave a key out.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SectionDefaults {
    #[serde(default)]
    pub track: Option<TrackLayout>,
    #[serde(default)]
    pub speed_kmh: Option<f64>,
    #[serde(default)]
    pub rail_steel: Option<RailSteel>,
    #[serde(default)]
    pub irregularity: Option<String>,
    #[serde(default)]
    pub rail: RailSpec,
}

/// `[[section]]`: a stretch of line between two nodes.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SectionEntrySpec {
    pub id: String,
    #[serde(default)]
    pub name: Option<String>,
    pub from: String,
    pub to: String,
    #[serde(default)]
    pub track: Option<TrackLayout>,
    /// Line speed running forward (from → to), km/h.
    #[serde(default)]
    pub speed_kmh: Option<f64>,
    /// Line speed running backward (to → from), km/h; default: `speed_kmh`.
    #[serde(default)]
    pub speed_reverse_kmh: Option<f64>,
    #[serde(default)]
    pub rail_steel: Option<RailSteel>,
    #[serde(default)]
    pub irregularity: Option<String>,
    #[serde(default)]
    pub irregularity_spec: Option<IrregularitySpec>,
    #[serde(default)]
    pub irregularity_file: Option<String>,
    #[serde(default)]
    pub left_rail: RailSpec,
    #[serde(default)]
    pub right_rail: RailSpec,
    #[serde(default)]
    pub geometry: Option<SectionSpec>,
    #[serde(default)]
    pub geometry_file: Option<String>,
}
