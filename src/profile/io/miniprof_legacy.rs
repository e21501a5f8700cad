//! MiniProf's legacy ASCII export (issue 19), common in operators' archives: no `Key=Value`
//! header, but
//!
//! 1. a signature line: `#MINIWHEELPROF` (a wheel), `#MINIRAILPROF` (a rail) or
//!    `MINIPROF <version…>` (the kind from the extension or the caller);
//! 2. free-text header lines (stock, car number, axle, wheel id…), kept as notes;
//! 3. often a line of three numbers followed by `(Sd/Sh/qR)`, the instrument's flange
//!    measures, sometimes quoted, sometimes stale template values that do not describe the
//!    geometry: reported as a note, **never** taken for points nor for the result (railwear
//!    measures the profile itself);
//! 4. the points: blank- (or comma-) separated `x z` pairs in mm, one per line.
//!
//! Axes as MiniProf's own files define them (the same as [`super::miniprof`]): a wheel's x
//! from the flange back (inner face) towards the field side, z towards the flange tip (the
//! cleaning detects a file whose vertical axis is the other way round, and the flange-back
//! origin, and moves the origin to the tread datum 70 mm from the inner face); a rail's x
//! towards the gauge side, z up.
//!
//! Which lines are points: the points are the file's last block of `x z` pairs, and the
//! header ends at the last line that is not one. A header line that happens to hold two
//! numbers (an axle "1 2") stays in the header; a garbled line *among* the points (more
//! than [`MAX_PAIRS_IN_HEADER`] pairs before it) is an error naming it, not a silent cut.

use std::path::Path;

use super::text::parse_number;
use super::RawPoints;
use crate::profile::clean::FileAxes;
use crate::profile::error::ProfileFileError;
use crate::profile::ProfileKind;

/// Pair-like lines tolerated in the header (a header of free text with an odd "1 2" line);
/// more, and the last non-pair line is taken to be a garbled point line among the points.
pub const MAX_PAIRS_IN_HEADER: usize = 3;

/// Most points a profile file may hold: a MiniProf traverse records about 500–1000 points,
/// and a profile of 10⁵ points at 0.01 mm spacing would span a metre; a larger file is not a
/// profile (refused before it is stored).
pub const MAX_PROFILE_POINTS: usize = 100_000;

/// The signature of a legacy export on its first non-blank line, with the kind it declares.
pub(super) fn signature(content: &str) -> Option<Option<ProfileKind>> {
    let first = content.lines().map(str::trim).find(|l| !l.is_empty())?;
    let upper = first.to_ascii_uppercase();
    if upper.starts_with("#MINIWHEELPROF") {
        Some(Some(ProfileKind::Wheel))
    } else if upper.starts_with("#MINIRAILPROF") {
        Some(Some(ProfileKind::Rail))
    } else if upper.starts_with("MINIPROF") && !first.contains('=') {
        Some(None)
    } else {
        None
    }
}

/// One line of the file as the reader classifies it.
enum Line<'a> {
    Blank,
    Pair(&'a str, &'a str),
    Other(&'a str),
}

fn classify(line: &str) -> Line<'_> {
    let trimmed = line.trim();
    if trimmed.is_empty() {
        return Line::Blank;
    }
    let fields: Vec<&str> = trimmed
        .split(|c: char| c == ',' || c.is_whitespace())
        .filter(|f| !f.is_empty())
        .collect();
    let numeric = |f: &str| f.parse::<f64>().is_ok();
    match fields.as_slice() {
        [x, z] if numeric(x) && numeric(z) => Line::Pair(x, z),
        _ => Line::Other(trimmed),
    }
}

/// Parses a legacy export read as `kind`; `declared` is the kind its signature states
/// ([`signature`]).
pub(super) fn parse(
    path: &Path,
    content: &str,
    kind: ProfileKind,
    declared: Option<ProfileKind>,
) -> Result<(RawPoints, FileAxes), ProfileFileError> {
    let syntax = |line: usize, message: String| ProfileFileError::Syntax {
        path: path.to_path_buf(),
        line,
        message,
    };
    let lines: Vec<Line> = content.lines().map(classify).collect();
    let header_end = lines
        .iter()
        .rposition(|l| matches!(l, Line::Other(_)))
        .ok_or_else(|| syntax(1, "no MiniProf signature line".into()))?;
    let pairs_in_header = lines[..header_end]
        .iter()
        .filter(|l| matches!(l, Line::Pair(..)))
        .count();
    if pairs_in_header > MAX_PAIRS_IN_HEADER {
        let text = match lines[header_end] {
            Line::Other(text) => text,
            _ => "",
        };
        return Err(syntax(
            header_end + 1,
            format!("{text:?} among the points: expected an x z pair of numbers (mm)"),
        ));
    }
    let mut raw = RawPoints {
        declared_kind: declared.map(|k| (k, first_line(content))),
        ..Default::default()
    };
    for (index, line) in lines.iter().enumerate().take(header_end + 1) {
        if let Line::Other(text) = line {
            raw.notes.push(header_note(index + 1, text));
        }
    }
    for (index, line) in lines.iter().enumerate().skip(header_end + 1) {
        let Line::Pair(x, z) = *line else { continue };
        if raw.points.len() >= MAX_PROFILE_POINTS {
            return Err(syntax(
                index + 1,
                format!("more than {MAX_PROFILE_POINTS} points: not a profile"),
            ));
        }
        let number = index + 1;
        raw.points.push((
            parse_number(path, number, x, "x")?,
            parse_number(path, number, z, "z")?,
        ));
        raw.lines.push(number);
    }
    Ok((raw, super::miniprof::axes(kind)))
}

/// 1-based number of the first non-blank line (the signature's).
fn first_line(content: &str) -> usize {
    content
        .lines()
        .position(|l| !l.trim().is_empty())
        .map_or(1, |i| i + 1)
}

/// The note a header line leaves in the cleaning report: the instrument's own flange
/// measures are named as not used.
fn header_note(line: usize, text: &str) -> String {
    if text.contains("Sd/Sh/qR") {
        format!(
            "line {line}: the file's own measures {text:?} are not used (they can be stale \
             template values); Sd, Sh and qR are measured on the points"
        )
    } else {
        format!("line {line}: header {text:?}")
    }
}
