//! What `railwear calibrate` writes (issue 19 item 4): `calibration.md` (the posterior per
//! vehicle type and pooled, the predicted-vs-measured table, the hold-out check, the notes),
//! `predictions.csv`, `posterior.csv` (the weighted draws) and `predicted_vs_measured.svg`.
//!
//! Units: mm in files (the measures' own unit), κ dimensionless.

use std::fmt::Write;
use std::path::Path;

use plotters::coord::Shift;
use plotters::prelude::*;

use super::plot::{padded_range, render, series_colour, Figure, PlotError, FONT_FAMILY};
use crate::calibrate::{Calibration, Prediction, TypePosterior, MEASURES};
use crate::profile::MM;

/// `calibration.md`.
pub fn calibration_markdown(c: &Calibration, scenario: &Path, manifest: &Path) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "# Wear-coefficient calibration\n");
    let _ = writeln!(
        s,
        "Scenario `{}`, campaigns `{}`: {} wheel pairs (a wheel measured in two consecutive \
         campaigns of its vehicle). Prior: ln κ ~ N(ln {}, {:.3}²), κ bounded to [1/{}, {}]; \
         {} importance draws from the prior, seed {}. Measurement error per change: \
         √(r₁² + r₂²) of the manifest's repeatabilities; Sd, Sh and qR taken as \
         independent. Model: the planner's reference trajectory of each wheel from its \
         earlier profile (its own loads, most probable friction state, no turning), the wheel \
         after Δx with factor κ being the reference wheel after κ·Δx.\n",
        scenario.display(),
        manifest.display(),
        c.pairs.len(),
        c.settings.prior.median,
        c.settings.prior.log_sd,
        c.settings.max_factor,
        c.settings.max_factor,
        c.settings.draws,
        c.settings.seed,
    );
    let _ = writeln!(s, "## Posterior of the wear-coefficient factor κ\n");
    let _ = writeln!(
        s,
        "| vehicle type | pairs fitted | median | 90 % interval | ESS | log-normal fit (median, log-sd) |"
    );
    let _ = writeln!(s, "|---|---:|---:|---:|---:|---:|");
    for t in c.types.iter().chain(std::iter::once(&c.pooled)) {
        posterior_row(&mut s, t);
    }
    let _ = writeln!(
        s,
        "\nThe calibrated scenario (`calibrated_scenario.toml`) carries the pooled posterior's \
         log-normal fit in `[planner.wear_coefficient]`, so `railwear run` forecasts with it. \
         An ESS below a few hundred means the draws describe the posterior poorly (a narrow \
         likelihood far from the prior): raise `--draws`.\n"
    );
    hold_out_section(&mut s, c);
    let _ = writeln!(s, "## Predicted and measured changes\n");
    let _ = writeln!(
        s,
        "Measured change between the campaigns, predicted at κ = 1 (the law as published) \
         and at the posterior median of the pair's vehicle type, with the 90 % predictive \
         interval (mm).\n"
    );
    let _ = writeln!(
        s,
        "| vehicle | wheel | from → to | Δx (km) | measure | measured | κ = 1 | calibrated | 90 % interval | held out |"
    );
    let _ = writeln!(s, "|---|---|---|---:|---|---:|---:|---:|---:|---|");
    for p in &c.predictions {
        let pair = &c.pairs[p.pair];
        let _ = writeln!(
            s,
            "| {} | axle {} {} | {} → {} | {:.0} | {} | {:.3} | {:.3} | {:.3} | [{:.3}, {:.3}] | {} |",
            pair.vehicle,
            pair.axle,
            pair.side.name(),
            pair.from.date,
            pair.to.date,
            pair.distance_m / 1e3,
            p.measure,
            p.measured_m / MM,
            p.nominal_m / MM,
            p.calibrated_m / MM,
            p.interval_m.0 / MM,
            p.interval_m.1 / MM,
            if p.held_out { "yes" } else { "" }
        );
    }
    if !c.notes.is_empty() {
        let _ = writeln!(s, "\n## Notes\n");
        for n in &c.notes {
            let _ = writeln!(s, "- {n}");
        }
    }
    let _ = writeln!(
        s,
        "\n## Files\n\n- `predictions.csv` — the table above\n- `posterior.csv` — the pooled \
         posterior's draws and normalised weights\n- `predicted_vs_measured.svg` — measured \
         against calibrated changes\n- `calibrated_scenario.toml` — the scenario with the \
         pooled posterior"
    );
    s
}

fn posterior_row(s: &mut String, t: &TypePosterior) {
    let p = &t.posterior;
    let _ = writeln!(
        s,
        "| {} | {} | {:.3} | [{:.3}, {:.3}] | {:.0} | {:.3}, {:.3} |",
        t.vehicle_type,
        t.pairs,
        p.median,
        p.q05,
        p.q95,
        p.ess,
        p.log_mean.exp(),
        p.log_sd
    );
}

fn hold_out_section(s: &mut String, c: &Calibration) {
    let held: Vec<&Prediction> = c.predictions.iter().filter(|p| p.held_out).collect();
    let _ = writeln!(s, "## Hold-out check\n");
    let Some(date) = c.held_out_date else {
        let _ = writeln!(
            s,
            "Two campaigns: every pair is used for the posterior and none is left to check it \
             against. With three or more campaigns the pairs that end on the last date are \
             held out and predicted.\n"
        );
        return;
    };
    let inside = held
        .iter()
        .filter(|p| (p.interval_m.0..=p.interval_m.1).contains(&p.measured_m))
        .count();
    let _ = writeln!(
        s,
        "The pairs that end on {date} were held out of the posterior and predicted from the \
         others: {inside} of {} measured changes lie inside their 90 % predictive interval \
         ({:.0} %; about 90 % expected).\n",
        held.len(),
        if held.is_empty() {
            0.0
        } else {
            100.0 * inside as f64 / held.len() as f64
        }
    );
}

/// `predictions.csv`.
pub fn predictions_csv(c: &Calibration) -> String {
    let mut s = String::from(
        "vehicle,axle,side,from,to,distance_km,measure,measured_mm,nominal_mm,calibrated_mm,\
         interval_low_mm,interval_high_mm,held_out\n",
    );
    for p in &c.predictions {
        let pair = &c.pairs[p.pair];
        let _ = writeln!(
            s,
            "{},{},{},{},{},{},{},{},{},{},{},{},{}",
            pair.vehicle,
            pair.axle,
            pair.side.name(),
            pair.from.date,
            pair.to.date,
            pair.distance_m / 1e3,
            p.measure,
            p.measured_m / MM,
            p.nominal_m / MM,
            p.calibrated_m / MM,
            p.interval_m.0 / MM,
            p.interval_m.1 / MM,
            p.held_out
        );
    }
    s
}

/// `posterior.csv`: the pooled posterior's draws (sorted) and normalised weights.
pub fn posterior_csv(c: &Calibration) -> String {
    let mut s = String::from("kappa,weight\n");
    for (k, w) in c
        .pooled
        .posterior
        .draws
        .iter()
        .zip(&c.pooled.posterior.weights)
    {
        let _ = writeln!(s, "{k},{w}");
    }
    s
}

/// Measured against calibrated changes, one colour per measure, held-out pairs hollow.
struct PredictedVsMeasured<'a>(&'a Calibration);

/// Writes `predicted_vs_measured.svg`.
pub fn plot_predicted_vs_measured(path: &Path, c: &Calibration) -> Result<(), PlotError> {
    if c.predictions.is_empty() {
        return Err(PlotError::Empty("no predictions".into()));
    }
    render(path, &PredictedVsMeasured(c))
}

impl Figure for PredictedVsMeasured<'_> {
    fn size(&self) -> (u32, u32) {
        (720, 640)
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), String> {
        root.fill(&WHITE).map_err(|e| e.to_string())?;
        let values = self
            .0
            .predictions
            .iter()
            .flat_map(|p| [p.measured_m / MM, p.calibrated_m / MM])
            .filter(|v| v.is_finite());
        let range = padded_range(values, 0.05);
        let mut chart = ChartBuilder::on(root)
            .margin(12)
            .caption("measured against calibrated change (mm)", (FONT_FAMILY, 18))
            .x_label_area_size(40)
            .y_label_area_size(56)
            .build_cartesian_2d(range.0..range.1, range.0..range.1)
            .map_err(|e| e.to_string())?;
        chart
            .configure_mesh()
            .x_desc("measured change [mm]")
            .y_desc("calibrated prediction [mm]")
            .label_style((FONT_FAMILY, 14))
            .draw()
            .map_err(|e| e.to_string())?;
        chart
            .draw_series(LineSeries::new(
                [(range.0, range.0), (range.1, range.1)],
                BLACK.mix(0.4),
            ))
            .map_err(|e| e.to_string())?;
        for (m, name) in MEASURES.iter().enumerate() {
            let colour = series_colour(m);
            let points = self
                .0
                .predictions
                .iter()
                .filter(|p| p.measure == *name && p.calibrated_m.is_finite())
                .map(|p| {
                    let style = if p.held_out {
                        colour.stroke_width(2)
                    } else {
                        colour.filled()
                    };
                    Circle::new((p.measured_m / MM, p.calibrated_m / MM), 4, style)
                });
            chart
                .draw_series(points)
                .map_err(|e| e.to_string())?
                .label(*name)
                .legend(move |(x, y)| Circle::new((x + 10, y), 4, colour.filled()));
        }
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .label_font((FONT_FAMILY, 14))
            .draw()
            .map_err(|e| e.to_string())
    }
}
