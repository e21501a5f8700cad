//! MiniProf profile files (`.whl` wheel, `.ban` rail): `Key=Value` header lines, then the
//! points, one per line, with the columns named by `ColumnDef` (X and Y are used). The count
//! announced by `XYPoints` is checked, so a truncated file is reported. `%` starts a remark.
//!
//! Axes (as CONTACT reads these files): wheel X from the flange back towards the field side,
//! Y towards the flange tip (down); rail X towards the gauge side, Y up.

use std::path::Path;

use super::text::parse_number;
use super::RawPoints;
use crate::profile::clean::FileAxes;
use crate::profile::error::ProfileFileError;
use crate::profile::{ProfileKind, MM};

pub(super) fn parse(
    path: &Path,
    content: &str,
    kind: ProfileKind,
) -> Result<(RawPoints, FileAxes), ProfileFileError> {
    let syntax = |line: usize, message: String| ProfileFileError::Syntax {
        path: path.to_path_buf(),
        line,
        message,
    };
    let mut raw = RawPoints::default();
    let mut columns: Option<Vec<String>> = None;
    let mut announced: Option<(usize, usize)> = None;
    let mut last_line = 0;
    for (index, line) in content.lines().enumerate() {
        let number = index + 1;
        last_line = number;
        // `%` starts a remark on a point line (e.g. "% dent" in CONTACT's test profiles).
        let line = line.split('%').next().unwrap_or("").trim();
        if line.is_empty() {
            continue;
        }
        if let Some((key, value)) = line.split_once('=') {
            if !raw.points.is_empty() {
                return Err(syntax(
                    number,
                    format!("header line {line:?} among the points"),
                ));
            }
            match key.trim() {
                "ColumnDef" => {
                    columns = Some(value.split(',').map(|c| c.trim().to_string()).collect())
                }
                "XYPoints" => {
                    let n = value.trim().parse::<usize>().map_err(|_| {
                        syntax(number, format!("XYPoints must be a count, found {value:?}"))
                    })?;
                    announced = Some((n, number));
                }
                _ => {}
            }
            continue;
        }
        let cols = columns.as_ref().ok_or_else(|| {
            syntax(
                number,
                "points before the `ColumnDef=` header line: not a MiniProf file".into(),
            )
        })?;
        let fields: Vec<&str> = line
            .split(|c: char| c == ',' || c.is_whitespace())
            .filter(|f| !f.is_empty())
            .collect();
        if fields.len() != cols.len() {
            return Err(syntax(
                number,
                format!(
                    "expected {} columns ({}), found {}",
                    cols.len(),
                    cols.join(","),
                    fields.len()
                ),
            ));
        }
        let col = |name: &str| cols.iter().position(|c| c == name);
        let (ix, iy) = match (col("X"), col("Y")) {
            (Some(x), Some(y)) => (x, y),
            _ => return Err(syntax(number, "ColumnDef names no X and Y columns".into())),
        };
        let x = parse_number(path, number, fields[ix], "X")?;
        let y = parse_number(path, number, fields[iy], "Y")?;
        raw.points.push((x, y));
        raw.lines.push(number);
    }
    if let Some((n, line)) = announced {
        if n != raw.points.len() && !raw.points.is_empty() {
            return Err(syntax(
                line,
                format!(
                    "XYPoints={n} but the file holds {} points (truncated or garbled, last \
                    line {last_line})",
                    raw.points.len()
                ),
            ));
        }
    }
    Ok((raw, axes(kind)))
}

/// MiniProf's axes (module docs), shared by its legacy export.
pub(super) fn axes(kind: ProfileKind) -> FileAxes {
    match kind {
        ProfileKind::Wheel => FileAxes {
            to_metres: MM,
            mirror_y: false,
            z_down: true,
        },
        ProfileKind::Rail => FileAxes {
            to_metres: MM,
            mirror_y: true,
            z_down: false,
        },
    }
}
