//! Measured irregularities from a recording car, as CSV, and the same format written back.
//!
//! Format (one header line, then one row per sample; blank lines and lines starting with `#`
//! are skipped):
//!
//! ```text
//! s_m,lateral_mm,vertical_mm,gauge_mm,crosslevel_mm
//! 0.00,0.31,-1.20,0.40,0.80
//! 0.25,…
//! ```
//!
//! Channels as defined in [`super::psd`]: lateral alignment, vertical profile, gauge deviation
//! and cross-level (height difference of the rails), in mm; s in m, equally spaced and
//! increasing (Welch's estimate needs a uniform grid). Values are converted to m here, once.
//! The spacing tolerance is 1e-6 of the step plus 1 µm (the rounding of a written s column).

use std::io::Write;
use std::path::Path;

use super::error::MeasuredFileError;
use super::realisation::Irregularities;

/// The header of irregularity files, exactly.
pub const CSV_HEADER: &str = "s_m,lateral_mm,vertical_mm,gauge_mm,crosslevel_mm";
const COLUMNS: [&str; 5] = [
    "s_m",
    "lateral_mm",
    "vertical_mm",
    "gauge_mm",
    "crosslevel_mm",
];
use crate::units::MM;

/// Reads a measured irregularity file.
pub fn load_irregularity_csv(path: &Path) -> Result<Irregularities, MeasuredFileError> {
    let text = std::fs::read_to_string(path).map_err(|source| MeasuredFileError::Io {
        path: path.to_path_buf(),
        source,
    })?;
    parse_irregularity_csv(&text, path)
}

/// Parses the CSV text; `path` only names the source in errors.
pub fn parse_irregularity_csv(
    text: &str,
    path: &Path,
) -> Result<Irregularities, MeasuredFileError> {
    let mut lines = text
        .lines()
        .enumerate()
        .map(|(i, l)| (i + 1, l.trim()))
        .filter(|(_, l)| !l.is_empty() && !l.starts_with('#'));
    let (header_line, header) = lines.next().unwrap_or((1, ""));
    let normalised: String = header
        .split(',')
        .map(str::trim)
        .collect::<Vec<_>>()
        .join(",");
    if normalised != CSV_HEADER {
        return Err(MeasuredFileError::Header {
            path: path.to_path_buf(),
            line: header_line,
            expected: CSV_HEADER,
            found: header.to_string(),
        });
    }
    let mut out = Irregularities::default();
    let mut s_values = Vec::new();
    for (line, text) in lines {
        let row = parse_row(text, line, path)?;
        check_spacing(&s_values, row[0], line, path)?;
        s_values.push(row[0]);
        out.lateral_m.push(row[1] * MM);
        out.vertical_m.push(row[2] * MM);
        out.gauge_m.push(row[3] * MM);
        out.crosslevel_m.push(row[4] * MM);
    }
    if s_values.len() < 2 {
        return Err(MeasuredFileError::TooFewRows {
            path: path.to_path_buf(),
            rows: s_values.len(),
            min: 2,
        });
    }
    out.start_s_m = s_values[0];
    out.step_m = (s_values[s_values.len() - 1] - s_values[0]) / (s_values.len() - 1) as f64;
    Ok(out)
}

fn parse_row(text: &str, line: usize, path: &Path) -> Result<[f64; 5], MeasuredFileError> {
    let fields: Vec<&str> = text.split(',').map(str::trim).collect();
    if fields.len() != COLUMNS.len() {
        return Err(MeasuredFileError::FieldCount {
            path: path.to_path_buf(),
            line,
            expected: COLUMNS.len(),
            found: fields.len(),
        });
    }
    let mut row = [0.0; 5];
    for ((value, field), column) in row.iter_mut().zip(&fields).zip(COLUMNS) {
        *value = field
            .parse::<f64>()
            .ok()
            .filter(|v| v.is_finite())
            .ok_or_else(|| MeasuredFileError::Value {
                path: path.to_path_buf(),
                line,
                column,
                value: field.to_string(),
            })?;
    }
    Ok(row)
}

/// Checks that `s` continues the uniform, increasing spacing of the previous values.
fn check_spacing(
    previous: &[f64],
    s: f64,
    line: usize,
    path: &Path,
) -> Result<(), MeasuredFileError> {
    let n = previous.len();
    if n == 0 {
        return Ok(());
    }
    let step = s - previous[n - 1];
    let expected = if n >= 2 {
        previous[1] - previous[0]
    } else {
        step
    };
    let tolerance = 1e-6 * expected.abs() + 1e-6;
    // `!(… <= tolerance)` also refuses a step that overflows to infinity (∞ − ∞ is NaN).
    if !(step > 0.0 && step.is_finite() && (step - expected).abs() <= tolerance) {
        return Err(MeasuredFileError::NonUniformStep {
            path: path.to_path_buf(),
            line,
            expected_m: expected,
            found_m: step,
        });
    }
    Ok(())
}

/// Writes irregularities in the measured-file format (mm, 6 decimals: 1 nm resolution).
pub fn write_irregularity_csv<W: Write>(mut w: W, irr: &Irregularities) -> std::io::Result<()> {
    writeln!(w, "{CSV_HEADER}")?;
    for i in 0..irr.len() {
        writeln!(
            w,
            "{:.6},{:.6},{:.6},{:.6},{:.6}",
            irr.s_m(i),
            irr.lateral_m[i] / MM,
            irr.vertical_m[i] / MM,
            irr.gauge_m[i] / MM,
            irr.crosslevel_m[i] / MM
        )?;
    }
    Ok(())
}
