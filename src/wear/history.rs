//! Contact histories: per time sample and patch, what a multibody run (railwear's own, or
//! Simpack, GENSYS, VAMPIRE …) saw at each wheel–rail contact, and their replay into wear
//! loads.
//!
//! # CSV schema (one header line, columns in any order, `#` comments)
//!
//! | column | unit | meaning |
//! |---|---|---|
//! | `distance_m` | m | position along the run; rows with the same distance are one sample |
//! | `speed_mps` or `speed_kmh` | m/s or km/h | rolling speed (exactly one of the two) |
//! | `side` | — | `left` or `right` wheel |
//! | `patch` | — | patch index at that wheel (0, 1, … for tread and flange) |
//! | `y_wheel_mm` | mm | contact point lateral position on the wheel profile, in the wheel file's
//! coordinates | | `y_rail_mm` | mm | contact point lateral position on the rail profile, in the
//! rail file's coordinates | | `contact_angle_rad` | rad | contact angle |
//! | `rolling_radius_mm` | mm | rolling radius at the contact point |
//! | `a_mm`, `b_mm` | mm | patch semi-axes, rolling and lateral direction |
//! | `normal_force_n` | N | normal force, > 0 |
//! | `creep_long`, `creep_lat` | — | longitudinal and lateral creepage |
//! | `spin_per_m` | 1/m | spin creepage |
//! | `share` (optional) | — | share of the running time the patch stands for, in (0, 1]; 1 when
//! absent (railwear's own runs write < 1 for the two point sets blended across a contact jump) |
//!
//! These are the columns `railwear contact scan` writes, plus the run's distance, speed and
//! creepages. Each sample stands for the track length half-way to its neighbours (the first
//! and last for half a step), so the run length is the distance between the first and the
//! last sample.
//!
//! # Replay
//!
//! The history is replayed unchanged at every wear step: contact positions, patch sizes,
//! forces and creepages do not respond to the wear, so a replay holds while the profiles stay
//! close to those the history was computed on (the scaling assumption of seed 000 eq. 7–8).
//! `railwear simulate` couples dynamics and wear instead.

use std::path::{Path, PathBuf};

use crate::contact::{
    fastrip, fastsim, Creepage, FastripOptions, FastsimOptions, LocalSolution, Material,
    PatchProblem, Side, TractionBound,
};
use crate::profile::clean::FileFrame;
use crate::profile::{Profile, ProfileKind, ProfilePoint, MM};

use super::accumulate::{PlacedPatch, RunAccumulator};
use super::evolution::{EvolutionError, PairLoads, WearLoadProvider};
use super::law::{Spreading, WearLaw};
use super::load::WearGrid;
use super::patch::{
    global_strip_wear, hertz_lateral_load, local_lateral_load, local_strip_wear, GlobalPatch,
    LateralLoad, StripWear,
};

/// One row of a contact history (SI units).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HistoryRow {
    /// Line of the file the row came from (1-based), for messages.
    pub line: usize,
    pub distance: f64,
    pub speed: f64,
    pub side: Side,
    pub patch: u32,
    /// Lateral positions in the files' own coordinates (m).
    pub y_wheel_file: f64,
    pub y_rail_file: f64,
    pub contact_angle: f64,
    pub rolling_radius: f64,
    pub a: f64,
    pub b: f64,
    pub normal_force: f64,
    pub creepage: Creepage,
    /// Share of the running time (−), in (0, 1].
    pub share: f64,
}

/// A contact history with the track length each row stands for.
#[derive(Debug, Clone, PartialEq)]
pub struct ContactHistory {
    pub rows: Vec<HistoryRow>,
    /// Track length (m) each row's sample stands for (equal for rows of one sample).
    pub distance_steps: Vec<f64>,
    /// First sample index of each row (rows of one sample share it).
    pub sample_of_row: Vec<usize>,
    pub run_length: f64,
}

/// A history file that cannot be used.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum HistoryError {
    #[error("{path}: {message}")]
    File { path: PathBuf, message: String },
    #[error("{path}: line {line}: missing column `{column}` (the header names {header})")]
    MissingColumn {
        path: PathBuf,
        line: usize,
        column: &'static str,
        header: String,
    },
    #[error("{path}: line {line}, column `{column}`: {message} (value {value:?})")]
    Value {
        path: PathBuf,
        line: usize,
        column: String,
        value: String,
        message: String,
    },
}

const REQUIRED: [&str; 13] = [
    "distance_m",
    "side",
    "patch",
    "y_wheel_mm",
    "y_rail_mm",
    "contact_angle_rad",
    "rolling_radius_mm",
    "a_mm",
    "b_mm",
    "normal_force_n",
    "creep_long",
    "creep_lat",
    "spin_per_m",
];

/// Reads a contact history CSV (see the module docs for the schema).
pub fn read_history(path: &Path) -> Result<ContactHistory, HistoryError> {
    let text = std::fs::read_to_string(path).map_err(|e| HistoryError::File {
        path: path.to_path_buf(),
        message: e.to_string(),
    })?;
    parse_history(path, &text)
}

/// Parses history text; `path` only names it in messages.
pub fn parse_history(path: &Path, text: &str) -> Result<ContactHistory, HistoryError> {
    let mut lines = text
        .lines()
        .enumerate()
        .filter(|(_, l)| !l.trim().is_empty() && !l.trim_start().starts_with('#'));
    let (header_index, header) = lines.next().ok_or_else(|| HistoryError::File {
        path: path.to_path_buf(),
        message: "the file is empty".into(),
    })?;
    let columns: Vec<&str> = header.split(',').map(str::trim).collect();
    let find = |name: &'static str| columns.iter().position(|c| *c == name);
    let mut index = Vec::with_capacity(REQUIRED.len());
    for column in REQUIRED {
        index.push(find(column).ok_or_else(|| HistoryError::MissingColumn {
            path: path.to_path_buf(),
            line: header_index + 1,
            column,
            header: columns.join(","),
        })?);
    }
    let speed = match (find("speed_mps"), find("speed_kmh")) {
        (Some(i), None) => (i, 1.0),
        (None, Some(i)) => (i, 1.0 / 3.6),
        _ => {
            return Err(HistoryError::File {
                path: path.to_path_buf(),
                message: "the header must name exactly one of `speed_mps` and `speed_kmh`".into(),
            })
        }
    };
    let share = find("share");
    let mut rows = Vec::new();
    for (i, line) in lines {
        rows.push(parse_row(
            path,
            i + 1,
            line,
            &columns,
            &index,
            (speed, share),
        )?);
    }
    finish_history(path, rows)
}

fn parse_row(
    path: &Path,
    line: usize,
    text: &str,
    columns: &[&str],
    index: &[usize],
    (speed, share): ((usize, f64), Option<usize>),
) -> Result<HistoryRow, HistoryError> {
    let fields: Vec<&str> = text.split(',').map(str::trim).collect();
    if fields.len() != columns.len() {
        return Err(HistoryError::Value {
            path: path.to_path_buf(),
            line,
            column: "(row)".into(),
            value: text.into(),
            message: format!("expected {} columns, found {}", columns.len(), fields.len()),
        });
    }
    let bad = |col: usize, message: &str| HistoryError::Value {
        path: path.to_path_buf(),
        line,
        column: columns[col].to_string(),
        value: fields[col].to_string(),
        message: message.to_string(),
    };
    let number = |k: usize| -> Result<f64, HistoryError> {
        let col = index[k];
        match fields[col].parse::<f64>() {
            Ok(v) if v.is_finite() => Ok(v),
            _ => Err(bad(col, "not a finite number")),
        }
    };
    let positive = |k: usize| -> Result<f64, HistoryError> {
        let v = number(k)?;
        if v > 0.0 {
            Ok(v)
        } else {
            Err(bad(index[k], "must be positive"))
        }
    };
    let side = match fields[index[1]].to_ascii_lowercase().as_str() {
        "left" | "l" => Side::Left,
        "right" | "r" => Side::Right,
        _ => return Err(bad(index[1], "side must be `left` or `right`")),
    };
    let patch = fields[index[2]]
        .parse::<u32>()
        .map_err(|_| bad(index[2], "patch must be a non-negative integer"))?;
    let speed_value = match fields[speed.0].parse::<f64>() {
        Ok(v) if v.is_finite() && v > 0.0 => v * speed.1,
        _ => return Err(bad(speed.0, "speed must be a positive finite number")),
    };
    let share = match share.map(|col| (col, fields[col].parse::<f64>())) {
        None => 1.0,
        Some((_, Ok(v))) if v > 0.0 && v <= 1.0 => v,
        Some((col, _)) => return Err(bad(col, "share must be a number in (0, 1]")),
    };
    Ok(HistoryRow {
        line,
        distance: number(0)?,
        speed: speed_value,
        side,
        patch,
        y_wheel_file: number(3)? * MM,
        y_rail_file: number(4)? * MM,
        contact_angle: number(5)?,
        rolling_radius: positive(6)? * MM,
        a: positive(7)? * MM,
        b: positive(8)? * MM,
        normal_force: positive(9)?,
        creepage: Creepage {
            longitudinal: number(10)?,
            lateral: number(11)?,
            spin: number(12)?,
        },
        share,
    })
}

/// Groups rows into samples by distance and assigns each its track length.
fn finish_history(path: &Path, rows: Vec<HistoryRow>) -> Result<ContactHistory, HistoryError> {
    let file_err = |message: String| HistoryError::File {
        path: path.to_path_buf(),
        message,
    };
    if rows.is_empty() {
        return Err(file_err("the history holds no rows".into()));
    }
    let mut sample_distances: Vec<f64> = Vec::new();
    let mut sample_of_row = Vec::with_capacity(rows.len());
    for r in &rows {
        match sample_distances.last() {
            Some(&d) if d == r.distance => {}
            Some(&d) if r.distance < d => {
                return Err(file_err(format!(
                    "distance_m must not decrease: {} after {d}",
                    r.distance
                )))
            }
            _ => sample_distances.push(r.distance),
        }
        sample_of_row.push(sample_distances.len() - 1);
    }
    let n = sample_distances.len();
    if n < 2 {
        return Err(file_err(
            "a history needs at least two distinct distances to define a run length".into(),
        ));
    }
    let run_length = sample_distances[n - 1] - sample_distances[0];
    if !run_length.is_finite() {
        return Err(file_err(format!(
            "distance_m runs from {} to {}: the run length is not a finite number of metres",
            sample_distances[0],
            sample_distances[n - 1]
        )));
    }
    let step_of = |k: usize| {
        0.5 * (sample_distances[(k + 1).min(n - 1)] - sample_distances[k.saturating_sub(1)])
    };
    let distance_steps = sample_of_row.iter().map(|&k| step_of(k)).collect();
    Ok(ContactHistory {
        run_length,
        rows,
        distance_steps,
        sample_of_row,
    })
}

/// The tangential model used to rebuild the local patch solution of each row.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LocalModel {
    Fastsim,
    Fastrip,
}

/// Replays a history into wear loads for the current wheel and rail profiles.
///
/// The strip depths of each row depend only on the row (patch size, load, creepages,
/// friction), not on the profiles, so they are computed once and reused at every step; only
/// their placement on the evolving profiles is redone.
pub struct HistoryReplay<'h> {
    pub history: &'h ContactHistory,
    pub law: WearLaw,
    pub friction: f64,
    pub material: Material,
    pub model: LocalModel,
    pub grid: (usize, usize),
    /// Pressure FASTSIM reports per element. The wear laws take the Hertzian pressure (seed
    /// 001 §2.3.2: "the Hertzian contact pressure p"), so the default is `Elliptic`; the
    /// parabolic bound's peak is 4/3 of the Hertz peak.
    pub bound: TractionBound,
    /// File frames of the wheel and rail files the history's lateral positions refer to.
    pub wheel_frame: FileFrame,
    pub rail_frame: FileFrame,
    /// Only the rows of this side (`None`: both sides, averaged — right for a wheel, not for
    /// a rail, whose two sides wear differently).
    pub side: Option<Side>,
    strips_of_row: Option<Vec<Vec<StripWear>>>,
}

impl<'h> HistoryReplay<'h> {
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        history: &'h ContactHistory,
        law: WearLaw,
        friction: f64,
        material: Material,
        model: LocalModel,
        grid: (usize, usize),
        wheel_frame: FileFrame,
        rail_frame: FileFrame,
    ) -> Self {
        Self {
            history,
            law,
            friction,
            material,
            model,
            grid,
            bound: TractionBound::Elliptic,
            wheel_frame,
            rail_frame,
            side: None,
            strips_of_row: None,
        }
    }

    /// Strip depths of every row, computed on first use.
    fn strips(&mut self) -> Result<&[Vec<StripWear>], EvolutionError> {
        if self.strips_of_row.is_none() {
            let mut local = LocalSolution::new();
            let mut lateral = Vec::new();
            let mut all = Vec::with_capacity(self.history.rows.len());
            for row in &self.history.rows {
                all.push(self.row_wear(row, &mut local, &mut lateral)?);
            }
            self.strips_of_row = Some(all);
        }
        Ok(self.strips_of_row.as_deref().unwrap_or_default())
    }

    /// Strip depths of one row.
    fn row_wear(
        &self,
        row: &HistoryRow,
        local: &mut LocalSolution,
        lateral: &mut Vec<LateralLoad>,
    ) -> Result<Vec<StripWear>, EvolutionError> {
        let problem = PatchProblem {
            a: row.a,
            b: row.b,
            normal_force: row.normal_force,
            creepage: row.creepage,
            friction: self.friction,
            material: self.material,
            rolling_speed: row.speed,
        };
        let (nx, ny) = self.grid;
        let forces = match self.model {
            LocalModel::Fastsim => fastsim(
                &problem,
                &FastsimOptions {
                    nx,
                    ny,
                    bound: self.bound,
                },
                local,
            ),
            LocalModel::Fastrip => fastrip(&problem, &FastripOptions { nx, ny }, local),
        }
        .map_err(|e| EvolutionError::Provider(format!("history line {}: {e}", row.line)))?;
        let mut strips = Vec::new();
        match self.law {
            WearLaw::Archard(_) | WearLaw::Tgamma(_) => {
                local_strip_wear(&self.law, local, row.speed, &mut strips)
            }
            WearLaw::BrrGlobal(p) => {
                // A history row describes an elliptic patch: Hertzian spreading uses its
                // analytic lateral load (seed 004 eq. 2 over x: ∝ 1 − η²/b²), semi-Hertzian
                // the pressure the patch solution carries (seed 004 eq. 3).
                match p.spreading {
                    Spreading::Hertzian => hertz_lateral_load(row.b, row.normal_force, ny, lateral),
                    Spreading::SemiHertzian => local_lateral_load(local, lateral),
                }
                global_strip_wear(&self.law, &self.global(row, forces), lateral, &mut strips);
            }
            WearLaw::Zobory(_) => {
                // Seed 003: the worn mass is shared by the normal force on each element.
                local_lateral_load(local, lateral);
                global_strip_wear(&self.law, &self.global(row, forces), lateral, &mut strips);
            }
        }
        Ok(strips)
    }

    fn global(&self, row: &HistoryRow, forces: crate::contact::TangentialForces) -> GlobalPatch {
        GlobalPatch {
            normal_force: row.normal_force,
            forces,
            creepage: row.creepage,
            contact_angle: row.contact_angle,
        }
    }
}

/// Arc length of the contact point at file lateral position `y_file` on `profile`.
fn contact_arc_length(
    profile: &Profile,
    frame: &FileFrame,
    y_file: f64,
    what: &str,
    line: usize,
) -> Result<f64, EvolutionError> {
    let y = frame.from_file_mm(y_file / MM, 0.0).y_m();
    let crossings = profile.crossings_at_y(y);
    let pick = crossings
        .into_iter()
        .map(|s| (s, profile.point_at(s).z_m()));
    let best = match profile.kind() {
        ProfileKind::Wheel => pick.min_by(|a, b| a.1.total_cmp(&b.1)),
        ProfileKind::Rail => pick.max_by(|a, b| a.1.total_cmp(&b.1)),
    };
    best.map(|(s, _)| s).ok_or_else(|| {
        EvolutionError::Provider(format!(
            "history line {line}: the {what} profile does not reach y = {:.3} mm",
            y_file / MM
        ))
    })
}

impl WearLoadProvider for HistoryReplay<'_> {
    /// Loads of one wheel on one rail from the rows of the selected side; with both sides
    /// selected (the same files serve both, mirrored) the mean over the axle's two wheels.
    fn loads(&mut self, wheel: &Profile, rail: &Profile) -> Result<PairLoads, EvolutionError> {
        let wheel_grid = WearGrid::new(wheel);
        let rail_grid = WearGrid::new(rail);
        let mut acc = RunAccumulator::new(&wheel_grid, &rail_grid);
        let history = self.history;
        let selected = self.side;
        let uses = |side: Side| selected.is_none_or(|only| only == side);
        let present = |side: Side| uses(side) && history.rows.iter().any(|r| r.side == side);
        let sides = Side::BOTH.iter().filter(|&&s| present(s)).count();
        if sides == 0 {
            return Err(EvolutionError::Provider(
                "the history has no rows for the selected side".into(),
            ));
        }
        let (wheel_frame, rail_frame) = (self.wheel_frame, self.rail_frame);
        let strips_of_row = self.strips()?;
        let mut last_sample = usize::MAX;
        for (k, row) in history.rows.iter().enumerate() {
            if history.sample_of_row[k] != last_sample {
                acc.add_distance(history.distance_steps[k]);
                last_sample = history.sample_of_row[k];
            }
            if !uses(row.side) {
                continue;
            }
            let s_wheel =
                contact_arc_length(wheel, &wheel_frame, row.y_wheel_file, "wheel", row.line)?;
            let s_rail = contact_arc_length(rail, &rail_frame, row.y_rail_file, "rail", row.line)?;
            let placed = PlacedPatch {
                strips: &strips_of_row[k],
                s_wheel,
                s_rail,
                sign: row.side.sign(),
                rolling_radius: row.rolling_radius,
                distance_step: row.share * history.distance_steps[k] / sides as f64,
            };
            acc.add_patch(&placed);
        }
        let (wheel_load, rail_load) = acc.finish().ok_or(EvolutionError::NoWear)?;
        Ok(PairLoads {
            wheel: wheel_load,
            rail: rail_load,
        })
    }
}
