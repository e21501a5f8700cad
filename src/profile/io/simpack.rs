//! SIMPACK profile point files (`.prw` wheel, `.prr` rail), as distributed with CONTACT.
//!
//! Structure: `header.begin … header.end` (key `type`: 0 rail, 1 wheel), `spline.begin …
//! spline.end` with processing keys and a `point.begin … point.end` list of `y z` pairs.
//! `!` starts a comment anywhere on a line (a commented-out point is skipped). The flags
//! `mirror.y`, `mirror.z` and `inversion` and the unit factor `units.len.f` (file length units
//! per metre) are applied; non-zero `shift.y`, `shift.z` or `rotate` are refused rather than
//! guessed at. After the flags, y points to the field side and z down (CONTACT user guide,
//! "Inputs regarding wheel and rail profiles").

use std::collections::HashMap;
use std::path::Path;

use super::text::{parse_number, parse_point};
use super::RawPoints;
use crate::profile::clean::FileAxes;
use crate::profile::error::ProfileFileError;
use crate::profile::ProfileKind;

#[derive(PartialEq)]
enum Block {
    Outside,
    Header,
    Spline,
    Points,
}

pub(super) fn parse(path: &Path, content: &str) -> Result<(RawPoints, FileAxes), ProfileFileError> {
    let syntax = |line: usize, message: String| ProfileFileError::Syntax {
        path: path.to_path_buf(),
        line,
        message,
    };
    let mut raw = RawPoints::default();
    let mut keys: HashMap<String, (String, usize)> = HashMap::new();
    let mut block = Block::Outside;
    let mut saw_points = false;
    let mut last_line = 0;
    for (index, full) in content.lines().enumerate() {
        let number = index + 1;
        last_line = number;
        let line = full.split('!').next().unwrap_or("").trim();
        if line.is_empty() {
            continue;
        }
        match (line, &block) {
            ("header.begin", Block::Outside) => block = Block::Header,
            ("header.end", Block::Header) => block = Block::Outside,
            ("spline.begin", Block::Outside) => block = Block::Spline,
            ("spline.end", Block::Spline) => block = Block::Outside,
            ("point.begin", Block::Spline) => {
                block = Block::Points;
                saw_points = true;
            }
            ("point.end", Block::Points) => block = Block::Spline,
            (_, Block::Points) => {
                let fields: Vec<&str> = line.split_whitespace().collect();
                raw.points.push(parse_point(path, number, &fields)?);
                raw.lines.push(number);
            }
            (_, Block::Header | Block::Spline) => {
                let (key, value) = line.split_once('=').ok_or_else(|| {
                    syntax(number, format!("expected `key = value`, found {line:?}"))
                })?;
                let value = value.trim().trim_matches('\'').to_string();
                // `type` means the profile kind in the header but the data-file type in the
                // spline block: keep the blocks apart.
                let scope = if block == Block::Header {
                    "header."
                } else {
                    ""
                };
                keys.insert(format!("{scope}{}", key.trim()), (value, number));
            }
            (_, Block::Outside) => {
                return Err(syntax(
                    number,
                    format!("unexpected {line:?} outside the header/spline blocks"),
                ))
            }
        }
    }
    if !saw_points {
        return Err(syntax(
            last_line,
            "no `point.begin` block: not a SIMPACK profile".into(),
        ));
    }
    if block != Block::Outside {
        return Err(syntax(
            last_line,
            "the file ends inside a block (missing `point.end` or `spline.end`)".into(),
        ));
    }
    let flag = |name: &str| -> Result<bool, ProfileFileError> {
        match keys.get(name) {
            None => Ok(false),
            Some((v, line)) => match v.as_str() {
                "0" => Ok(false),
                "1" => Ok(true),
                other => Err(syntax(
                    *line,
                    format!("{name} must be 0 or 1, found {other:?}"),
                )),
            },
        }
    };
    for name in ["shift.y", "shift.z", "rotate"] {
        if let Some((v, line)) = keys.get(name) {
            if parse_number(path, *line, v, name)? != 0.0 {
                return Err(syntax(
                    *line,
                    format!("{name} = {v} is not supported; apply it to the points first"),
                ));
            }
        }
    }
    if let Some((v, line)) = keys.get("approx.smooth") {
        if parse_number(path, *line, v, "approx.smooth")? != 0.0 {
            raw.notes.push(format!(
                "approx.smooth = {v} (line {line}) ignored: the points are used as they are"
            ));
        }
    }
    let bound = |name: &str| keys.get(name).and_then(|(v, _)| v.parse::<f64>().ok());
    for axis in ["y", "z"] {
        if let (Some(lo), Some(hi)) = (
            bound(&format!("bound.{axis}.min")),
            bound(&format!("bound.{axis}.max")),
        ) {
            if lo < hi {
                raw.notes.push(format!(
                    "bound.{axis}.min/max = {lo}/{hi} ignored: all points are used"
                ));
            }
        }
    }
    let units_per_metre = match keys.get("units.len.f") {
        None => 1000.0,
        Some((v, line)) => {
            let f = parse_number(path, *line, v, "units.len.f")?;
            if f <= 0.0 {
                return Err(syntax(
                    *line,
                    format!("units.len.f must be positive, found {v}"),
                ));
            }
            f
        }
    };
    if let Some((v, line)) = keys.get("header.type") {
        raw.declared_kind = Some((
            match v.as_str() {
                "0" => ProfileKind::Rail,
                "1" => ProfileKind::Wheel,
                other => {
                    return Err(syntax(
                        *line,
                        format!("type must be 0 (rail) or 1 (wheel), found {other:?}"),
                    ))
                }
            },
            *line,
        ));
    }
    let axes = FileAxes {
        to_metres: 1.0 / units_per_metre,
        mirror_y: flag("mirror.y")?,
        // Canonical SIMPACK z points down; mirror.z turns it up.
        z_down: !flag("mirror.z")?,
    };
    if flag("inversion")? {
        raw.points.reverse();
        raw.lines.reverse();
    }
    Ok((raw, axes))
}
