//! `summary.md`: the page of a forecast a person reads first — the scenario, the samples
//! run and why some were not, failures with their reasons, what was sampled and the
//! settings, the headline forecasts with their uncertainty, the cache use, and the files of
//! the folder with one line each.
//!
//! Headlines (all at the horizon, i.e. the last snapshot):
//! * per vehicle type, its **worst class** — the wheel position with the lowest mean flange
//!   thickness Sd — with Sd mean ± sd and p05–p95, the EN 15313 Sd minimum for the smallest
//!   initial diameter of the class's vehicles, the fraction of its wheels reaching a limit
//!   within the horizon (± binomial standard error) and the median days to the limit among
//!   those that reached it (censored wheels are in the fraction, not in the median);
//! * time to limit per class;
//! * the **most worn rails** by median side wear (p50 and p95);
//! * the **workshop load**: mean wheelsets turned per month over the horizon (the mean
//!   over months of the per-month sample mean) and the busiest month.
//!
//! Units: mm, days, km, cm³ as stated in each column. No wall time or date is written, so
//! the same result always gives the same bytes (the CLI prints the run time).

use std::fmt::Write as _;

use crate::fleet::reprofiling::en15313_limits;
use crate::planner::aggregate::{binomial_fraction, Forecast, Spread};
use crate::planner::step_check::StepCheck;
use crate::profile::MM;

/// Most failures and not-run samples listed by index before the rest is only counted.
const LIST_MAX: usize = 20;
/// Rails in the most-worn table.
const RAILS_LISTED: usize = 5;

/// A number with `digits` decimals, or "–" when undefined.
fn num(v: f64, digits: usize) -> String {
    if v.is_finite() {
        format!("{v:.digits$}")
    } else {
        "–".into()
    }
}

/// `mean ± sd` of a spread in mm.
fn mean_sd_mm(s: &Spread) -> String {
    format!("{} ± {}", num(s.mean / MM, 2), num(s.sd / MM, 2))
}

/// `p05 – p95` of a spread in mm.
fn band_mm(s: &Spread) -> String {
    format!("{} – {}", num(s.p05 / MM, 2), num(s.p95 / MM, 2))
}

/// Markdown table cell text: no pipes or line breaks.
fn cell(text: &str) -> String {
    text.replace('|', "\\|").replace(['\n', '\r'], " ")
}

/// The summary text; `files` are the names of every file of the folder; `check` the
/// coarse/fine comparison of a run with `--step-check`.
pub fn summary_markdown(f: &Forecast, files: &[String], check: Option<&StepCheck>) -> String {
    let mut s = String::new();
    header(&mut s, f);
    samples_section(&mut s, f);
    measured_start_section(&mut s, f);
    inputs_section(&mut s, f);
    wheels_section(&mut s, f);
    limits_section(&mut s, f);
    rails_section(&mut s, f);
    workshop_section(&mut s, f);
    cache_section(&mut s, f);
    numerical_error_section(&mut s, f, check);
    files_section(&mut s, files);
    s
}

fn header(s: &mut String, f: &Forecast) {
    let l = &f.layout;
    let _ = writeln!(s, "# Wear forecast: {}\n", l.scenario);
    let _ = writeln!(s, "- scenario file: `{}`", l.scenario_file);
    let _ = writeln!(s, "- master seed: {}", l.seed);
    // A whole run and the merge of all its shards state the same (issue 20: their
    // summaries are byte-identical); a single shard of several says which it is.
    let one_of_several = f
        .shard
        .split_once('/')
        .is_some_and(|(_, n)| n.trim() != "1");
    if one_of_several {
        let _ = writeln!(
            s,
            "- shard: {} (of the plan's {} samples)",
            f.shard, l.samples
        );
    } else {
        let _ = writeln!(s, "- samples of the plan: {}", l.samples);
    }
    let _ = writeln!(
        s,
        "- horizon: {} days, profile snapshots at days {}\n",
        l.horizon_days,
        l.snapshot_days
            .iter()
            .map(f64::to_string)
            .collect::<Vec<_>>()
            .join(", ")
    );
}

/// How the fleet's measured wheels started (nothing for a fleet at its design profiles).
fn measured_start_section(s: &mut String, f: &Forecast) {
    let m = &f.measured_start;
    if m.joined_vehicles + m.own_vehicles == 0 {
        return;
    }
    let _ = writeln!(
        s,
        "## Measured wheels
"
    );
    if m.tolerance_m == 0.0 {
        let _ = writeln!(
            s,
            "{} vehicle(s) start from their measured wheels on trajectories of their own              (`measured_wheels = {{ start = \"own\" }}`).\n",
            m.own_vehicles
        );
        return;
    }
    let _ = writeln!(
        s,
        "{} vehicle(s) start from their measured wheels joined to their design profile's \
         reference trajectory at each wheel's equivalent state, the differences carried as \
         offsets (largest misfit {} mm of measures or shape, tolerance {} mm); {} vehicle(s) \
         further than the tolerance run on trajectories of their own{}. A turning restores the \
         design profile.\n",
        m.joined_vehicles,
        num(m.largest_joined_misfit_m * 1e3, 3),
        num(m.tolerance_m * 1e3, 3),
        m.own_vehicles,
        if m.own_vehicles > 0 {
            format!(
                " (the nearest {} mm)",
                num(m.smallest_own_misfit_m * 1e3, 3)
            )
        } else {
            String::new()
        }
    );
}

/// Up to [`LIST_MAX`] sample indices, then a count of the rest.
fn index_list(samples: &[u32]) -> String {
    let shown: Vec<String> = samples.iter().take(LIST_MAX).map(u32::to_string).collect();
    let rest = samples.len().saturating_sub(LIST_MAX);
    if rest > 0 {
        format!("{} … and {rest} more", shown.join(", "))
    } else {
        shown.join(", ")
    }
}

fn samples_section(s: &mut String, f: &Forecast) {
    let planned = f.layout.samples;
    let run = f.samples.len();
    let failed = f.failures.len();
    let _ = writeln!(s, "## Samples\n");
    let _ = writeln!(s, "| planned | run | completed | failed | not run |");
    let _ = writeln!(s, "|---:|---:|---:|---:|---:|");
    let _ = writeln!(
        s,
        "| {planned} | {run} | {} | {failed} | {} |\n",
        run - failed,
        f.not_run.len()
    );
    if !f.not_run.is_empty() {
        let _ = writeln!(
            s,
            "Not run (the run was stopped — `--max-minutes`, SIGINT or SIGTERM — before they \
             started, or their shard was not merged; `railwear run … --resume` runs them): \
             {}.\n",
            index_list(&f.not_run)
        );
    }
    let others = (planned as usize).saturating_sub(run + f.not_run.len());
    if others > 0 {
        let _ = writeln!(
            s,
            "{others} samples of the plan belong to other shards (merge the shards for the \
             whole forecast).\n"
        );
    }
    if failed == 0 {
        let _ = writeln!(s, "No sample failed (`failures.csv` is empty).\n");
        return;
    }
    let _ = writeln!(
        s,
        "Failed samples are excluded from every distribution below:\n"
    );
    let _ = writeln!(s, "| sample | stage | reason |");
    let _ = writeln!(s, "|---:|---|---|");
    for r in f.failures.iter().take(LIST_MAX) {
        let _ = writeln!(
            s,
            "| {} | {} | {} |",
            r.sample,
            cell(&r.stage),
            cell(&r.reason)
        );
    }
    if failed > LIST_MAX {
        let _ = writeln!(s, "\n… and {} more in `failures.csv`.", failed - LIST_MAX);
    }
    let _ = writeln!(s);
}

fn inputs_section(s: &mut String, f: &Forecast) {
    let l = &f.layout;
    let _ = writeln!(s, "## What was sampled\n");
    let sampled = super::run_description::sampled_inputs(&l.facts);
    if sampled.is_empty() {
        let _ = writeln!(s, "Nothing (every sample has the same inputs).");
    }
    for line in &sampled {
        let _ = writeln!(s, "- {line}");
    }
    let _ = writeln!(s, "\n## Settings\n");
    let _ = writeln!(s, "| setting | value |");
    let _ = writeln!(s, "|---|---|");
    for (k, v) in &super::run_description::settings(&l.facts) {
        let _ = writeln!(s, "| {} | {} |", cell(k), cell(v));
    }
    let _ = writeln!(s);
}

/// The class of `vehicle_type` with the lowest mean Sd at the last snapshot.
fn worst_class(f: &Forecast, vehicle_type: &str) -> Option<usize> {
    f.worst_class(|c| c.vehicle_type == vehicle_type)
}

fn vehicle_types(f: &Forecast) -> Vec<String> {
    let mut types: Vec<String> = Vec::new();
    for c in &f.layout.wheel_classes {
        if !types.contains(&c.vehicle_type) {
            types.push(c.vehicle_type.clone());
        }
    }
    types
}

/// The EN 15313 Sd minimum of class `c`, mm, for its vehicles' smallest initial diameter.
fn sd_limit_mm(f: &Forecast, c: usize) -> f64 {
    f.layout
        .vehicles
        .iter()
        .filter(|v| v.wheel_classes.contains(&c))
        .map(|v| v.initial_diameter_m)
        .filter(|d| d.is_finite())
        .min_by(f64::total_cmp)
        .map_or(f64::NAN, |d| en15313_limits(d).sd_min / MM)
}

fn wheels_section(s: &mut String, f: &Forecast) {
    let day = f.layout.snapshot_days.last().copied().unwrap_or(f64::NAN);
    let _ = writeln!(s, "## Wheels at the horizon (day {})\n", num(day, 0));
    let _ = writeln!(
        s,
        "Worst wheel position of each vehicle type (lowest mean flange thickness Sd):\n"
    );
    let _ = writeln!(
        s,
        "| vehicle type | worst class | Sd mean ± sd [mm] | Sd p05 – p95 [mm] | EN 15313 Sd min \
         [mm] | its wheels reaching a limit | its median time to limit [days] | all wheels \
         of the type reaching a limit |"
    );
    let _ = writeln!(s, "|---|---|---:|---:|---:|---:|---:|---:|");
    let last = f.layout.snapshot_days.len().saturating_sub(1);
    for t in vehicle_types(f) {
        let found = worst_class(f, &t).and_then(|c| {
            let sd = &f.wheel_measures.get(c)?.get(last)?.sd;
            Some((
                c,
                sd,
                f.time_to_limit.get(c)?,
                f.layout.wheel_classes.get(c)?,
            ))
        });
        let Some((c, sd, ttl, info)) = found else {
            let _ = writeln!(s, "| {} | – | – | – | – | – | – | – |", cell(&t));
            continue;
        };
        let _ = writeln!(
            s,
            "| {} | {} | {} | {} | {} | {} | {} | {} |",
            cell(&t),
            cell(&info.label),
            mean_sd_mm(sd),
            band_mm(sd),
            num(sd_limit_mm(f, c), 1),
            fraction_text(ttl.reached, ttl.wheels),
            num(ttl.days.p50, 0),
            type_fraction(f, &t)
        );
    }
    let _ = writeln!(s);
}

/// `12.5 % ± 2.1 % (5 of 40)`: a fraction with its binomial standard error.
fn fraction_text(reached: u64, wheels: u64) -> String {
    let (f, se) = binomial_fraction(reached, wheels);
    format!(
        "{} % ± {} % ({reached} of {wheels})",
        num(100.0 * f, 1),
        num(100.0 * se, 1)
    )
}

/// The fraction of all wheels of a vehicle type (every class) reaching a limit.
fn type_fraction(f: &Forecast, vehicle_type: &str) -> String {
    let (reached, wheels) = f
        .time_to_limit
        .iter()
        .zip(&f.layout.wheel_classes)
        .filter(|(_, c)| c.vehicle_type == vehicle_type)
        .fold((0, 0), |(r, w), (t, _)| (r + t.reached, w + t.wheels));
    fraction_text(reached, wheels)
}

fn limits_section(s: &mut String, f: &Forecast) {
    let _ = writeln!(s, "## Time to the first reprofiling limit\n");
    let _ = writeln!(
        s,
        "Wheels that did not reach a limit by the horizon are censored: they count in the \
         fraction, not in the quantiles.\n"
    );
    let _ = writeln!(
        s,
        "| class | wheels reaching a limit | days p05 / p50 / p95 | km p05 / p50 / p95 |"
    );
    let _ = writeln!(s, "|---|---:|---:|---:|");
    for (t, info) in f.time_to_limit.iter().zip(&f.layout.wheel_classes) {
        let km = |v: f64| num(v / 1e3, 0);
        let _ = writeln!(
            s,
            "| {} | {} | {} / {} / {} | {} / {} / {} |",
            cell(&info.label),
            fraction_text(t.reached, t.wheels),
            num(t.days.p05, 0),
            num(t.days.p50, 0),
            num(t.days.p95, 0),
            km(t.distance_m.p05),
            km(t.distance_m.p50),
            km(t.distance_m.p95)
        );
    }
    let _ = writeln!(s);
}

fn rails_section(s: &mut String, f: &Forecast) {
    let _ = writeln!(s, "## Most worn rails at the horizon\n");
    let Some(last) = f.last_snapshot() else {
        return;
    };
    let rails = f.rails_by_side_wear();
    if rails.is_empty() {
        let _ = writeln!(s, "No rail wear was recorded.\n");
        return;
    }
    let _ = writeln!(
        s,
        "| rail | min radius [m] | side wear p50 [mm] | side wear p95 [mm] | side wear mean ± sd \
         [mm] | vertical wear p50 [mm] |"
    );
    let _ = writeln!(s, "|---|---:|---:|---:|---:|---:|");
    for &r in rails.iter().take(RAILS_LISTED) {
        let info = &f.layout.rails[r];
        let m = &f.rail_measures[r][last];
        let _ = writeln!(
            s,
            "| {} | {} | {} | {} | {} ± {} | {} |",
            cell(&info.label),
            info.min_radius_m.map_or("straight".into(), |v| num(v, 0)),
            num(m.side.p50 / MM, 3),
            num(m.side.p95 / MM, 3),
            num(m.side.mean / MM, 3),
            num(m.side.sd / MM, 3),
            num(m.vertical.p50 / MM, 3)
        );
    }
    let _ = writeln!(s);
}

fn workshop_section(s: &mut String, f: &Forecast) {
    let _ = writeln!(s, "## Workshop load\n");
    let months = f.workshop.len();
    let means: Vec<f64> = f.workshop.iter().map(|m| m.wheelsets.mean).collect();
    let per_month = means.iter().sum::<f64>() / months.max(1) as f64;
    let volume = f.workshop.iter().map(|m| m.volume_m3.mean).sum::<f64>() / months.max(1) as f64;
    let _ = writeln!(
        s,
        "- mean wheelsets turned per month over the horizon ({months} months of 30.4375 days): \
         {}",
        num(per_month, 2)
    );
    let _ = writeln!(
        s,
        "- mean material turned off per month: {} cm³",
        num(volume * 1e6, 0)
    );
    let busiest = f
        .workshop
        .iter()
        .filter(|m| m.wheelsets.mean.is_finite())
        .max_by(|a, b| {
            a.wheelsets
                .mean
                .total_cmp(&b.wheelsets.mean)
                .then(b.month.cmp(&a.month))
        });
    if let Some(m) = busiest {
        let _ = writeln!(
            s,
            "- busiest month: month {} (days {} – {}), mean {} wheelsets (p05 – p95 {} – {})",
            m.month,
            num(m.start_day, 1),
            num(m.start_day + crate::planner::aggregate::DAYS_PER_MONTH, 1),
            num(m.wheelsets.mean, 2),
            num(m.wheelsets.p05, 0),
            num(m.wheelsets.p95, 0)
        );
    }
    if f.workshop_events_outside > 0 {
        let _ = writeln!(
            s,
            "- {} turning events fell outside the horizon and are not in the months",
            f.workshop_events_outside
        );
    }
    let _ = writeln!(s);
}

fn cache_section(s: &mut String, f: &Forecast) {
    let c = &f.cache;
    let _ = writeln!(s, "## Wear-load cache\n");
    let _ = writeln!(
        s,
        "{} requests, {} computed, hit rate {} %.\n",
        c.requests,
        c.computed,
        num(100.0 * c.hit_rate(), 1)
    );
    // Issue 15: no solver stall is accepted silently. What the steady-curving solves of the
    // reference trajectories did is stated beside the forecast, so a reader sees how much
    // of it rests on an equilibrium below the strict tolerance or on a previous state's loads.
    let _ = writeln!(s, "## Steady-curving solves\n");
    let share = |count: u64| {
        if c.computed == 0 {
            "0.0".to_string()
        } else {
            num(100.0 * count as f64 / c.computed as f64, 1)
        }
    };
    let _ = writeln!(
        s,
        "- {} solves in all;\n- {} ({} %) converged below the strict tolerance {:e}, \
         started from:",
        c.computed,
        c.converged.total(),
        share(c.converged.total()),
        crate::vehicle::curving::RESIDUAL_TOLERANCE,
    );
    for (start, count) in c.converged.entries() {
        let _ = writeln!(s, "  - {start}: {count} ({} %);", share(count));
    }
    let _ = writeln!(
        s,
        "- of the converged, {} ({} %) got there only after the profile continuation: \
         every start stalled on the new state, and the equilibrium was followed from the \
         profiles it last converged on through intermediate profiles;",
        c.continued_solves,
        share(c.continued_solves),
    );
    let _ = writeln!(
        s,
        "- 0 stalls accepted: a solve converges below the strict tolerance or fails;\n- {} \
         ({} %) failed from every start (the previous state's equilibrium, the other \
         flanges, the centred vehicle, the profile continuation) and reused their cell's \
         loads of the previous state;\n- {} wide-curve cells (R ≥ {} m) found no equilibrium and \
         were taken as \
         unworn;\n- largest equilibrium residual: {} of the vehicle weight.\n",
        c.reused_solves,
        share(c.reused_solves),
        c.unworn_cells,
        crate::planner::trajectory::UNWORN_IF_UNSOLVED_RADIUS_M,
        sci(c.worst_residual),
    );
    wear_steps_section(s, &c.wear_steps, &f.layout.facts.step);
    seizure_section(s, &c.seizure);
}

/// Issue 15: the seizure region's share and the high-pressure patches over the wear steps.
fn seizure_section(s: &mut String, w: &crate::planner::record::SeizureWatch) {
    let _ = writeln!(
        s,
        "## Seizure region and contact pressure
"
    );
    let patches = format!(
        "{} of the {} patches of the steps' loads had a peak Hertz pressure p0 above {} × \
         the seizure pressure 0.8 H, and {} were narrower (2b) than two node spacings of \
         their rail's profile",
        w.high_pressure_patches,
        w.patches,
        crate::simulate::HIGH_PRESSURE_FACTOR,
        w.narrow_patches,
    );
    if w.local_steps == 0 {
        let _ = writeln!(
            s,
            "The wear law is global (no seizure region). {patches} (H of the default Archard \
             map, 2.8 GPa).\n"
        );
        return;
    }
    let _ = writeln!(
        s,
        "Over the {} wear steps under the Archard map, the largest share of a step's worn \
         volume from the seizure region (p ≥ 0.8 H) was {} %; {patches}.",
        w.local_steps,
        num(100.0 * w.largest_share, 1),
    );
    if w.growing_trajectories > 0 {
        let _ = writeln!(
            s,
            "**Flagged: in {} trajectories the seizure share grew in each of their last {} or \
             more steps and doubled** — a sign of numerical feedback through the profile \
             (narrow features, small patches, seizure wear); check the step and the smoothing.\n",
            w.growing_trajectories,
            crate::simulate::GROWING_EVALUATIONS,
        );
    } else {
        let _ = writeln!(
            s,
            "No trajectory's seizure share grew step after step (the flag: {} rising steps \
             that double it).\n",
            crate::simulate::GROWING_EVALUATIONS,
        );
    }
}

/// Issue 15: what the wear steps of the reference trajectories did.
fn wear_steps_section(s: &mut String, w: &crate::planner::record::StepCounts, step: &str) {
    let _ = writeln!(s, "## Wear steps\n");
    if w.rejected == 0 && w.largest_error_m == 0.0 {
        let _ = writeln!(
            s,
            "{} wear steps taken over the reference trajectories, each sized by the \
             strategy's depth limit or size (no error control: `step = {{ strategy = \
             \"controlled\", … }}` sizes the steps from an error estimate).\n",
            w.accepted
        );
        return;
    }
    let _ = writeln!(
        s,
        "{} controlled wear steps taken over the reference trajectories ({}, each sized so \
         that its estimate of the Euler step's local error on the measures meets the \
         tolerance); {} tries were rejected and retried shorter; {} steps were \
         taken after the last retry with the estimate still above the tolerance (a contact \
         jump inside the step); largest estimate of a step taken {} mm.\n",
        w.accepted,
        controlled_steps_are(step),
        w.rejected,
        w.over_tolerance,
        num(w.largest_error_m / MM, 4),
    );
}

/// Whether the facts' debug form of the strategy has the trapezoid estimate.
fn trapezoid_estimate(step: &str) -> bool {
    step.contains("estimate: Trapezoid")
}

/// What a controlled strategy's steps are, from the facts' debug form of the strategy.
fn controlled_steps_are(step: &str) -> &'static str {
    if trapezoid_estimate(step) {
        "Euler steps checked against the trapezoidal rule with their end state's loads"
    } else {
        "midpoint steps"
    }
}

/// Issue 15: the numerical error beside the sample spread — from each trajectory's own
/// path in every run, and from a coarse/fine pair with `--step-check`.
fn numerical_error_section(s: &mut String, f: &Forecast, check: Option<&StepCheck>) {
    let _ = writeln!(
        s,
        "## Numerical error of the wear steps
"
    );
    path_error_table(s, f);
    let Some(check) = check else {
        let _ = writeln!(
            s,
            "A second estimate: `railwear run --step-check` runs the scenario again with \
             every wear step halved and states here how far the measures move.\n"
        );
        return;
    };
    let _ = writeln!(
        s,
        "The scenario was run again with every wear step halved (same seed and samples; \
         with step control: the error tolerances and the depth limits halved). An Euler \
         step (adaptive, constant) has an error of first order in the step, a controlled \
         midpoint step one of first order in its tolerance (a trapezoid-checked Euler step's \
         tolerance is quartered, so that its steps halve), so the reported value's \
         numerical error is estimated as 2 × |coarse − fine|: exact at first order, \
         conservative above it.\n"
    );
    let _ = writeln!(
        s,
        "| measure at the horizon | reported (coarse) | half steps (fine) | estimated \
         numerical error | sample sd | error / sample sd |"
    );
    let _ = writeln!(s, "|---|---:|---:|---:|---:|---:|");
    for m in &check.measures {
        let v = |x: f64| with_unit(&m.what, x, 0);
        let _ = writeln!(
            s,
            "| {} | {} | {} | {} | {} | {} |",
            cell(&m.what),
            v(m.coarse),
            v(m.fine),
            v(m.coarse_error()),
            v(m.sample_sd),
            num(m.coarse_error() / m.sample_sd, 2)
        );
    }
    let _ = writeln!(s);
}

/// The a-posteriori estimate of every run ([`crate::planner::numerical_error`]).
fn path_error_table(s: &mut String, f: &Forecast) {
    // The facts keep the strategy in its debug form; a controlled strategy's tolerances are
    // each optional (`None`: that side takes Euler steps).
    let step = &f.layout.facts.step;
    let given = |key: &str| step.starts_with("Controlled") && !step.contains(key);
    let controlled = match (given("wheel_error_mm: None"), given("rail_error_mm: None")) {
        (true, true) => Some("The steps here are"),
        (true, false) => Some("The wheel steps here are (the rail steps are Euler steps)"),
        (false, true) => Some("The rail steps here are (the wheel steps are Euler steps)"),
        (false, false) => None,
    };
    let _ = writeln!(
        s,
        "Estimated from each reference trajectory's own path (every run): the truncation \
         error of its Euler steps to leading order — each step's trapezoidal correction \
         ½ h (r_next − r), propagated with the rate's sensitivity to the measure read along \
         the path (`wear::step_error`; within 5 % of the true error on a closed form at 5 \
         steps, 0.2 % at 25). Signed: positive where the converged value is larger; the \
         mean over the samples' wheels (rails) at the horizon. **A lower estimate**: it sees \
         the smooth part of the step error only, not what a step changes discontinuously \
         (which equilibrium branch a solve finds at a contact jump, when a contact table is \
         rebuilt); on the reproduction ring it is 3–7 µm of Sd where halving the step moves \
         Sd by 18–78 µm. The coarse/fine pair of `--step-check` sees both.{}\n",
        controlled.map_or(String::new(), |which| {
            if trapezoid_estimate(step) {
                format!(
                    " {which} controlled Euler steps (trapezoid estimate): this describes the \
                 steps taken."
                )
            } else {
                format!(
                    " {which} controlled midpoint steps, one order more accurate than the Euler \
                 steps of the same sizes this estimates: for them it overstates the smooth \
                 part."
                )
            }
        })
    );
    let _ = writeln!(
        s,
        "| measure at the horizon | reported | estimated numerical error | sample sd | \
         error / sample sd |"
    );
    let _ = writeln!(s, "|---|---:|---:|---:|---:|");
    for m in crate::planner::numerical_error::forecast_errors(f) {
        let v = |x: f64, extra: usize| with_unit(&m.what, x, extra);
        let _ = writeln!(
            s,
            "| {} | {} | {} | {} | {} |",
            cell(&m.what),
            v(m.reported, 0),
            v(m.error, 1),
            v(m.sample_sd, 0),
            num(m.error.abs() / m.sample_sd, 2)
        );
    }
    let _ = writeln!(s);
}

/// A value of a numerical-error table in its unit — mm² (1 decimal) for a measure named an
/// area, else mm (3 decimals) — with `extra` more decimals; "–" when undefined.
fn with_unit(what: &str, x: f64, extra: usize) -> String {
    let (scale, unit, digits) = if what.contains("area") {
        (1e-6, "mm²", 1)
    } else {
        (MM, "mm", 3)
    };
    if x.is_finite() {
        format!("{} {unit}", num(x / scale, digits + extra))
    } else {
        "–".to_string()
    }
}

/// A small positive number in scientific notation with two significant digits.
fn sci(x: f64) -> String {
    format!("{x:.1e}")
}

/// One line about a file of the folder (empty for a name it does not know).
pub fn describe_file(name: &str) -> &'static str {
    let stem = name.split('.').next().unwrap_or(name);
    if name.ends_with(".svg") || name.ends_with(".png") {
        return match stem {
            "rail_side_wear" => "plot: rail side wear at the horizon per rail",
            "workshop_load" => "plot: wheelsets turned per month",
            _ if stem.starts_with("wheel_bands_") => {
                "plot: mean worn profile ± 2σ and depth band per axle at the horizon"
            }
            _ if stem.starts_with("sd_fan_") => "plot: Sd fan chart over time per class",
            _ => "plot",
        };
    }
    match stem {
        "summary" => "this page",
        "report" => {
            "this summary, the plots and sortable tables of the worst wheels and rails \
                     as one self-contained web page"
        }
        "wheel_manifold" => "wheel depth manifolds per class, snapshot and grid point",
        "rail_manifold" => "rail depth manifolds per rail, snapshot and grid point",
        "wheel_measures" => "Sd, Sh, qR, diameter, radius loss per sample, wheel and snapshot",
        "rail_measures" => "rail wear measures per sample, rail and snapshot",
        "measure_bands" => "mean, sd, p05/p50/p95 of the wheel measures per class and snapshot",
        "time_to_limit" => "days and km to the first limit per sample and wheel (censored: null)",
        "workshop_load" => "wheelsets turned and vehicle visits per month across samples",
        "turnings" => "every workshop event of every sample",
        "failures" => "failed samples with stage and reason",
        "samples" => "the sampled inputs and outcome of every sample",
        _ => "",
    }
}

fn files_section(s: &mut String, files: &[String]) {
    let _ = writeln!(s, "## Files\n");
    let mut k = 0;
    while k < files.len() {
        let name = &files[k];
        // A table's Parquet and CSV files share one line.
        let csv = name
            .strip_suffix(".parquet")
            .map(|stem| format!("{stem}.csv"))
            .filter(|csv| files.get(k + 1) == Some(csv));
        match csv {
            Some(csv) => {
                let _ = writeln!(s, "- `{name}`, `{csv}` — {}", describe_file(name));
                k += 2;
            }
            None => {
                let _ = writeln!(s, "- `{name}` — {}", describe_file(name));
                k += 1;
            }
        }
    }
}
