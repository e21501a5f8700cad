//! Plan view of a network: every section as laid out by `network::layout` (equal scales in
//! x and y, m), nodes with their ids, and the radius of every arc tighter than
//! [`LABELLED_RADIUS_M`] written beside it. Written through a temporary file (`plot::render`).

use std::path::Path;

use plotters::coord::Shift;
use plotters::prelude::*;

use super::plot::{format_of, padded_range, render, series_colour, Figure, PlotError, FONT_FAMILY};
use crate::network::{plan_layout, Network, NodeKind, PlanLayout};

/// Arcs of this radius or tighter get a label, m (wider ones would crowd a main-line plan).
pub const LABELLED_RADIUS_M: f64 = 2000.0;
const WIDTH_PX: u32 = 1400;
const MARGIN_PX: u32 = 60;

/// Draws the plan of `network` to an SVG or PNG file.
pub fn plot_network(path: &Path, network: &Network) -> Result<(), PlotError> {
    format_of(path)?;
    let layout = plan_layout(network);
    if layout.sections.is_empty() {
        return Err(PlotError::Empty("the network has no sections".into()));
    }
    let xs = || {
        layout
            .sections
            .iter()
            .flat_map(|s| s.points.iter().map(|p| p.0))
    };
    let ys = || {
        layout
            .sections
            .iter()
            .flat_map(|s| s.points.iter().map(|p| p.1))
    };
    let (mut x0, mut x1) = padded_range(xs(), 0.05);
    let (mut y0, mut y1) = padded_range(ys(), 0.05);
    // Equal scales: widen the narrower range; keep the picture between 1:4 and 4:1.
    let aspect = ((y1 - y0) / (x1 - x0)).clamp(0.25, 1.0);
    let height = ((WIDTH_PX - 2 * MARGIN_PX) as f64 * aspect) as u32 + 2 * MARGIN_PX;
    let want_h = (x1 - x0) * aspect;
    if want_h > y1 - y0 {
        let c = 0.5 * (y0 + y1);
        (y0, y1) = (c - 0.5 * want_h, c + 0.5 * want_h);
    } else {
        let want_w = (y1 - y0) / aspect;
        let c = 0.5 * (x0 + x1);
        (x0, x1) = (c - 0.5 * want_w, c + 0.5 * want_w);
    }
    let figure = PlanFigure {
        title: format!("{} — plan view (radii in m)", network.name),
        network,
        layout: &layout,
        ranges: ((x0, x1), (y0, y1)),
        size: (WIDTH_PX, height.max(300)),
    };
    render(path, &figure)
}

struct PlanFigure<'a> {
    title: String,
    network: &'a Network,
    layout: &'a PlanLayout,
    ranges: Ranges,
    size: (u32, u32),
}

impl Figure for PlanFigure<'_> {
    fn size(&self) -> (u32, u32) {
        self.size
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), String> {
        draw(root, &self.title, self.network, self.layout, self.ranges)
    }
}

type Ranges = ((f64, f64), (f64, f64));

fn draw<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    title: &str,
    network: &Network,
    layout: &PlanLayout,
    ((x0, x1), (y0, y1)): Ranges,
) -> Result<(), String> {
    root.fill(&WHITE).map_err(|e| e.to_string())?;
    let mut chart = ChartBuilder::on(root)
        .caption(title, (FONT_FAMILY, 20))
        .margin(15)
        .x_label_area_size(40)
        .y_label_area_size(60)
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(|e| e.to_string())?;
    chart
        .configure_mesh()
        .x_desc("x [m]")
        .y_desc("y [m]")
        .label_style((FONT_FAMILY, 13))
        .draw()
        .map_err(|e| e.to_string())?;
    for plan in &layout.sections {
        let double = network.section(plan.section).tracks().len() == 2;
        let style = series_colour(0).stroke_width(if double { 3 } else { 1 });
        chart
            .draw_series(LineSeries::new(plan.points.iter().cloned(), style))
            .map_err(|e| e.to_string())?;
        for &(x, y, r) in plan.arcs.iter().filter(|a| a.2.abs() <= LABELLED_RADIUS_M) {
            chart
                .draw_series(std::iter::once(Text::new(
                    format!("R {:.0}", r.abs()),
                    (x, y),
                    (FONT_FAMILY, 11).into_font().color(&series_colour(1)),
                )))
                .map_err(|e| e.to_string())?;
        }
    }
    for ((_, node), &(x, y)) in network.nodes().zip(&layout.nodes) {
        let colour = match node.kind {
            NodeKind::Station => BLACK,
            NodeKind::Junction => series_colour(2),
            NodeKind::Depot => series_colour(3),
            NodeKind::Boundary => series_colour(5),
        };
        chart
            .draw_series(std::iter::once(Circle::new((x, y), 4, colour.filled())))
            .map_err(|e| e.to_string())?;
        chart
            .draw_series(std::iter::once(Text::new(
                node.id.clone(),
                (x, y),
                (FONT_FAMILY, 12).into_font().color(&BLACK),
            )))
            .map_err(|e| e.to_string())?;
    }
    Ok(())
}
