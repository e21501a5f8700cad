//! Contact plots: where the contact points sit on the wheel and on the rail as the wheelset
//! shifts, the rolling-radius difference Δr(y), and the traction map of one patch (traction
//! relative to the Coulomb bound μp per element, slipping elements outlined).
//!
//! Input is computed elsewhere ([`crate::contact`], via the CLI); this only draws.

use std::path::Path;

use plotters::coord::Shift;
use plotters::prelude::*;

use super::plot::{padded_range, render, series_colour, Figure, PlotError, FONT_FAMILY};
use crate::contact::Side;

/// One contact point of a scan (mm, in the profile files' own coordinates).
#[derive(Debug, Clone, Copy)]
pub struct ScanPoint {
    pub y_ws_mm: f64,
    pub side: Side,
    pub y_wheel_mm: f64,
    pub y_rail_mm: f64,
    /// Whether the point touches (separation 0) or is a near miss.
    pub touching: bool,
}

/// One grid element of a traction map (mm).
#[derive(Debug, Clone, Copy)]
pub struct PatchCell {
    pub x_mm: f64,
    pub y_mm: f64,
    pub dx_mm: f64,
    pub dy_mm: f64,
    /// |τ|/(μp) (0 … 1).
    pub traction_ratio: f64,
    pub slip: bool,
}

/// A traction map.
#[derive(Debug, Clone)]
pub struct PatchMap {
    pub title: String,
    pub a_mm: f64,
    pub b_mm: f64,
    pub cells: Vec<PatchCell>,
}

/// Everything a contact plot shows.
#[derive(Debug, Clone)]
pub struct ContactPlot {
    pub scan: Vec<ScanPoint>,
    /// (y_ws, Δr) in mm.
    pub delta_r_mm: Vec<(f64, f64)>,
    pub patch: Option<PatchMap>,
}

const WIDTH_PX: u32 = 1100;
const POSITIONS_PX: u32 = 430;
const DELTA_R_PX: u32 = 300;
const PATCH_PX: u32 = 420;

/// Draws the plot into an SVG or PNG file (by extension, through a temporary file).
pub fn plot_contact(path: &Path, plot: &ContactPlot) -> Result<(), PlotError> {
    if plot.scan.is_empty() || plot.delta_r_mm.is_empty() {
        return Err(PlotError::Empty("no contact points to plot".into()));
    }
    render(path, plot)
}

impl Figure for ContactPlot {
    fn size(&self) -> (u32, u32) {
        let height = POSITIONS_PX + DELTA_R_PX + if self.patch.is_some() { PATCH_PX } else { 0 };
        (WIDTH_PX, height)
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), String> {
        root.fill(&WHITE).map_err(|e| e.to_string())?;
        let (positions, rest) = root.split_vertically(POSITIONS_PX);
        let (delta_r, patch) = rest.split_vertically(DELTA_R_PX);
        draw_positions(&positions, &self.scan).map_err(|e| e.to_string())?;
        draw_delta_r(&delta_r, &self.delta_r_mm).map_err(|e| e.to_string())?;
        if let Some(map) = &self.patch {
            draw_patch(&patch, map).map_err(|e| e.to_string())?;
        }
        Ok(())
    }
}

fn draw_positions<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    scan: &[ScanPoint],
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    let x_range = padded_range(scan.iter().map(|p| p.y_ws_mm), 0.03);
    let y_range = padded_range(scan.iter().flat_map(|p| [p.y_wheel_mm, p.y_rail_mm]), 0.08);
    let mut chart = ChartBuilder::on(area)
        .margin(10)
        .caption("contact point positions", (FONT_FAMILY, 18))
        .x_label_area_size(40)
        .y_label_area_size(60)
        .build_cartesian_2d(x_range.0..x_range.1, y_range.0..y_range.1)?;
    chart
        .configure_mesh()
        .x_desc("wheelset shift y [mm] (to the left)")
        .y_desc("lateral position on the profile [mm] (file coordinates)")
        .label_style((FONT_FAMILY, 14))
        .draw()?;
    let series = [
        (Side::Left, true, "left wheel"),
        (Side::Left, false, "left rail"),
        (Side::Right, true, "right wheel"),
        (Side::Right, false, "right rail"),
    ];
    for (index, (side, on_wheel, label)) in series.into_iter().enumerate() {
        let colour = series_colour(index);
        let points = scan.iter().filter(|p| p.side == side).map(|p| {
            let y = if on_wheel { p.y_wheel_mm } else { p.y_rail_mm };
            let style = if p.touching {
                colour.filled()
            } else {
                colour.stroke_width(1)
            };
            Circle::new((p.y_ws_mm, y), 3, style)
        });
        chart
            .draw_series(points)?
            .label(label)
            .legend(move |(x, y)| Circle::new((x + 10, y), 4, colour.filled()));
    }
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .label_font((FONT_FAMILY, 14))
        .draw()
}

fn draw_delta_r<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    delta_r: &[(f64, f64)],
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    let x_range = padded_range(delta_r.iter().map(|p| p.0), 0.03);
    let y_range = padded_range(delta_r.iter().map(|p| p.1).chain([0.0]), 0.08);
    let mut chart = ChartBuilder::on(area)
        .margin(10)
        .caption(
            "rolling-radius difference Δr = r_left − r_right",
            (FONT_FAMILY, 18),
        )
        .x_label_area_size(40)
        .y_label_area_size(60)
        .build_cartesian_2d(x_range.0..x_range.1, y_range.0..y_range.1)?;
    chart
        .configure_mesh()
        .x_desc("wheelset shift y [mm]")
        .y_desc("Δr [mm]")
        .label_style((FONT_FAMILY, 14))
        .draw()?;
    chart.draw_series(LineSeries::new(
        delta_r.iter().copied(),
        series_colour(0).stroke_width(2),
    ))?;
    Ok(())
}

/// Blend from light yellow (no traction) to dark blue (traction at the bound).
fn ratio_colour(ratio: f64) -> RGBColor {
    let t = ratio.clamp(0.0, 1.0);
    let (lo, hi) = ((255.0, 247.0, 188.0), (8.0, 48.0, 107.0));
    let mix = |a: f64, b: f64| (a + t * (b - a)).round() as u8;
    RGBColor(mix(lo.0, hi.0), mix(lo.1, hi.1), mix(lo.2, hi.2))
}

fn draw_patch<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    map: &PatchMap,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    let half = map.a_mm.max(map.b_mm) * 1.1;
    let mut chart = ChartBuilder::on(area)
        .margin(10)
        .caption(
            format!("traction |τ|/μp, slip outlined — {}", map.title),
            (FONT_FAMILY, 14),
        )
        .x_label_area_size(40)
        .y_label_area_size(60)
        .build_cartesian_2d(-half..half, -half..half)?;
    chart
        .configure_mesh()
        .x_desc("x [mm] (rolling direction; leading edge at +a)")
        .y_desc("y [mm]")
        .label_style((FONT_FAMILY, 14))
        .draw()?;
    let rect = |c: &PatchCell| {
        [
            (c.x_mm - 0.5 * c.dx_mm, c.y_mm - 0.5 * c.dy_mm),
            (c.x_mm + 0.5 * c.dx_mm, c.y_mm + 0.5 * c.dy_mm),
        ]
    };
    chart.draw_series(
        map.cells
            .iter()
            .map(|c| Rectangle::new(rect(c), ratio_colour(c.traction_ratio).filled())),
    )?;
    chart.draw_series(
        map.cells
            .iter()
            .filter(|c| c.slip)
            .map(|c| Rectangle::new(rect(c), BLACK.stroke_width(1))),
    )?;
    Ok(())
}
