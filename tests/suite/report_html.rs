//! `report.html` (issue 20 item 4): the Markdown subset rendered against HTML written out
//! by hand; on the planner's small test scenario (two coaches, 6 days, 3 samples) the page
//! is self-contained (no URL, no `src=`, links only to files of the folder and to anchors of
//! the page), inlines every SVG plot of the folder byte for byte, has the expected table
//! rows with the worst wheel and rail found here from the records directly, is written
//! identically twice, and a merge of two shards gives the same page but for its summary
//! part (which renders `summary.md`, and that names the shard and sums the shards' cache
//! counts); and, where Chromium is installed, `.ci/html-check` opens it headless.

use crate::common;

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use railwear::planner::engine::{plan, PlanOptions};
use railwear::planner::record::{PlanResult, SampleOutcome};
use railwear::planner::{merge_results, Shard};
use railwear::report::html_report::{markdown_html, REPORT_FILE, TABLE_ROWS};
use railwear::report::output::OutputDir;
use railwear::report::planner_report::write_forecast;
use railwear::scenario::Scenario;

const SAMPLES: u32 = 3;

fn scenario() -> Scenario {
    Scenario::load(&common::repo().join("tests/data/planner/scenario.toml")).unwrap()
}

fn options(shard: Shard) -> PlanOptions {
    PlanOptions {
        samples: SAMPLES,
        seed: 7,
        threads: Some(2),
        shard,
        max_minutes: None,
        progress: Default::default(),
    }
}

/// The whole run of the test scenario, computed once for the tests of this module.
fn whole() -> &'static PlanResult {
    static RESULT: OnceLock<PlanResult> = OnceLock::new();
    RESULT.get_or_init(|| plan(&scenario(), &options(Shard::WHOLE)).unwrap())
}

/// Writes the forecast of `result` into a fresh folder named after `name`; returns the
/// folder and the files the writer listed.
fn write(result: &PlanResult, name: &str) -> (PathBuf, Vec<String>) {
    let base = common::temp_dir(&format!("html-{name}"));
    let out = OutputDir::create(&base.join("out"), false).unwrap();
    let files = write_forecast(&out, result).unwrap();
    (out.commit().unwrap(), files)
}

fn read(dir: &Path, name: &str) -> String {
    std::fs::read_to_string(dir.join(name)).unwrap()
}

/// The names of the folder's files, sorted.
fn folder_files(dir: &Path) -> BTreeSet<String> {
    std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect()
}

/// Every value of attribute `attr` (`href`, `src`, `id`) in the page.
fn attribute_values(html: &str, attr: &str) -> Vec<String> {
    let key = format!(" {attr}=\"");
    html.match_indices(&key)
        .map(|(at, _)| {
            let rest = &html[at + key.len()..];
            rest[..rest.find('"').unwrap()].to_string()
        })
        .collect()
}

/// The rows of the sortable table `id`, each as its cells' texts.
fn table_rows(html: &str, id: &str) -> Vec<Vec<String>> {
    let at = html
        .find(&format!("id=\"table-{id}\""))
        .unwrap_or_else(|| panic!("no table {id}"));
    let body = &html[at..];
    let body = &body[body.find("<tbody>").unwrap()..body.find("</tbody>").unwrap()];
    body.split("<tr>")
        .skip(1)
        .map(|row| {
            row.split("<td")
                .skip(1)
                .map(|cell| {
                    let start = cell.find('>').unwrap() + 1;
                    cell[start..cell.find("</td>").unwrap()].to_string()
                })
                .collect()
        })
        .collect()
}

fn done(result: &PlanResult) -> Vec<(u32, &railwear::planner::record::SampleOutput)> {
    result
        .records
        .iter()
        .filter_map(|r| match &r.outcome {
            SampleOutcome::Done(o) => Some((r.sample, o)),
            SampleOutcome::Failed(_) => None,
        })
        .collect()
}

/// The median of three or more values (definition 7, written out here).
fn median(values: &mut [f64]) -> f64 {
    values.sort_by(f64::total_cmp);
    let h = (values.len() - 1) as f64 * 0.5;
    let lo = h.floor() as usize;
    let hi = (lo + 1).min(values.len() - 1);
    values[lo] + (h - lo as f64) * (values[hi] - values[lo])
}

#[test]
fn the_markdown_subset_renders_as_written_by_hand() {
    let md = "# Wear forecast: `a|b` test\n\
              \n\
              Some *emphasis*, **strong** and `code` in\n\
              two lines; snake_case_name stays, 2 * 3 too, <b> is escaped & kept.\n\
              \n\
              - first `data.csv`\n\
              - second\n\
              \x20 - nested **bold**\n\
              - third\n\
              \n\
              | name | value [mm] |\n\
              |---|---:|\n\
              | a \\| b | 1.50 |\n\
              | `data.csv` |\n\
              \n\
              ## Files\n\
              \n\
              ```\n\
              <raw> *not em*\n\
              ```\n";
    let files = vec!["data.csv".to_string()];
    let r = markdown_html(md, &files, "s-");
    let expected =
        "<h1 id=\"s-wear-forecast-a-b-test\">Wear forecast: <code>a|b</code> test</h1>\n\
        <p>Some <em>emphasis</em>, <strong>strong</strong> and <code>code</code> in\n\
        two lines; snake_case_name stays, 2 * 3 too, &lt;b&gt; is escaped &amp; kept.</p>\n\
        <ul>\n\
        <li>first <a href=\"data.csv\"><code>data.csv</code></a></li>\n\
        <li>second\n\
        <ul>\n\
        <li>nested <strong>bold</strong></li>\n\
        </ul>\n\
        </li>\n\
        <li>third</li>\n\
        </ul>\n\
        <div class=\"scroll\"><table>\n\
        <thead><tr><th>name</th><th class=\"r\">value [mm]</th></tr></thead>\n\
        <tbody>\n\
        <tr><td>a | b</td><td class=\"r\">1.50</td></tr>\n\
        <tr><td><a href=\"data.csv\"><code>data.csv</code></a></td><td class=\"r\"></td></tr>\n\
        </tbody>\n\
        </table></div>\n\
        <h2 id=\"s-files\">Files</h2>\n\
        <pre><code>&lt;raw&gt; *not em*\n\
        </code></pre>\n";
    assert_eq!(r.html, expected);
    let headings: Vec<(usize, &str, &str)> = r
        .headings
        .iter()
        .map(|h| (h.level, h.id.as_str(), h.text.as_str()))
        .collect();
    assert_eq!(
        headings,
        [
            (1, "s-wear-forecast-a-b-test", "Wear forecast: a|b test"),
            (2, "s-files", "Files")
        ]
    );
    // A repeated heading gets a counter; unmatched markers stay literal.
    let r = markdown_html("## A\n\n## A\n\nun*matched and `open\n", &[], "");
    assert!(
        r.html
            .contains("<h2 id=\"a\">A</h2>\n<h2 id=\"a-2\">A</h2>"),
        "{}",
        r.html
    );
    assert!(r.html.contains("<p>un*matched and `open</p>"), "{}", r.html);
}

#[test]
fn the_page_is_self_contained_and_shows_every_plot_and_table() {
    let result = whole();
    let (dir, files) = write(result, "page");
    let present = folder_files(&dir);
    assert!(files.contains(&REPORT_FILE.to_string()), "{files:?}");
    assert_eq!(present, files.iter().cloned().collect::<BTreeSet<_>>());
    let html = read(&dir, REPORT_FILE);

    // Nothing from outside the folder: no URL at all, no src attribute, no CSS url().
    for bad in [
        "http://",
        "https://",
        " src=",
        "url(",
        "@import",
        "<link rel=\"stylesheet\"",
    ] {
        assert!(!html.contains(bad), "report.html contains {bad:?}");
    }
    let ids: BTreeSet<String> = attribute_values(&html, "id").into_iter().collect();
    let mut linked = BTreeSet::new();
    for target in attribute_values(&html, "href") {
        if let Some(anchor) = target.strip_prefix('#') {
            assert!(ids.contains(anchor), "link to missing anchor #{anchor}");
        } else if target == "data:," {
            // The empty icon (no favicon.ico request).
        } else {
            assert!(
                !target.contains('/') && !target.contains(':'),
                "link {target} leaves the folder"
            );
            assert!(
                present.contains(&target),
                "link to {target}, not in the folder"
            );
            linked.insert(target);
        }
    }
    for f in &present {
        if f.ends_with(".parquet") || f.ends_with(".csv") || f.ends_with(".svg") {
            assert!(linked.contains(f), "{f} is not linked");
        }
    }

    // One inline <svg> per SVG file, each the file's drawing byte for byte after its root
    // tag (the tag itself loses its xmlns attribute).
    let svgs: Vec<&String> = present.iter().filter(|f| f.ends_with(".svg")).collect();
    assert!(svgs.len() >= 4, "plots: {svgs:?}");
    assert_eq!(html.matches("<svg").count(), svgs.len());
    assert_eq!(html.matches("<figure class=\"plot\"").count(), svgs.len());
    for name in &svgs {
        let svg = read(&dir, name);
        let body = &svg[svg.find('>').unwrap() + 1..];
        assert!(
            html.contains(body.trim_end()),
            "{name} is not inlined as written"
        );
    }

    // The summary is there: its title, and every section heading.
    let summary = read(&dir, "summary.md");
    let title = summary.lines().next().unwrap().trim_start_matches("# ");
    assert!(html.contains(&format!("<title>{title}</title>")), "title");
    for heading in summary.lines().filter_map(|l| l.strip_prefix("## ")) {
        assert!(
            html.contains(&format!("\">{heading}</h2>")),
            "summary heading {heading:?} missing"
        );
    }
    assert!(summary.contains("- `report.html` — "), "{summary}");

    // Tables: row counts as the layout and the records give them.
    let layout = &result.layout;
    let last = layout.snapshot_days.len() - 1;
    let positions = table_rows(&html, "worst-wheel-positions");
    assert_eq!(positions.len(), layout.wheel_classes.len().min(TABLE_ROWS));
    let wheels_at_horizon: Vec<(u32, &railwear::planner::record::WheelMeasureRow)> = done(result)
        .into_iter()
        .flat_map(|(s, o)| o.wheel_measures.iter().map(move |m| (s, m)))
        .filter(|(_, m)| m.snapshot == last && m.sd_m.is_finite())
        .collect();
    let wheels = table_rows(&html, "worst-wheels");
    assert_eq!(wheels.len(), wheels_at_horizon.len().min(TABLE_ROWS));
    let rails = table_rows(&html, "worst-rails");
    assert_eq!(rails.len(), layout.rails.len().min(TABLE_ROWS));
    assert!(!positions.is_empty() && !wheels.is_empty() && !rails.is_empty());

    // The worst single wheel: lowest Sd at the horizon over every record (ties: the first).
    let (sample, worst) = wheels_at_horizon
        .iter()
        .min_by(|a, b| a.1.sd_m.total_cmp(&b.1.sd_m))
        .unwrap();
    assert_eq!(wheels[0][0], sample.to_string());
    assert_eq!(wheels[0][1], layout.vehicles[worst.vehicle].id);
    assert_eq!(wheels[0][5], format!("{:.2}", worst.sd_m / 1e-3));
    // Rows in ascending Sd.
    let sd: Vec<f64> = wheels.iter().map(|r| r[5].parse().unwrap()).collect();
    assert!(sd.windows(2).all(|w| w[0] <= w[1]), "{sd:?}");

    // The most worn rail: highest median side wear over the samples at the horizon.
    let rail_median = |r: usize| {
        let mut v: Vec<f64> = done(result)
            .iter()
            .flat_map(|(_, o)| o.rail_measures.iter())
            .filter(|m| m.rail == r && m.snapshot == last)
            .map(|m| m.side_wear_m)
            .collect();
        median(&mut v)
    };
    let medians: Vec<f64> = (0..layout.rails.len()).map(rail_median).collect();
    let top = (0..medians.len())
        .max_by(|&a, &b| medians[a].total_cmp(&medians[b]).then(b.cmp(&a)))
        .unwrap();
    assert_eq!(rails[0][0], layout.rails[top].label);
    assert_eq!(rails[0][3], format!("{:.3}", medians[top] / 1e-3));
    let _ = std::fs::remove_dir_all(dir.parent().unwrap());
}

#[test]
fn the_page_is_deterministic_and_a_merge_gives_the_same_page() {
    let result = whole();
    let (a, _) = write(result, "twice-a");
    let (b, _) = write(result, "twice-b");
    let page = read(&a, REPORT_FILE);
    assert!(page == read(&b, REPORT_FILE), "two writes differ");

    let shards: Vec<PlanResult> = (1..=2)
        .map(|k| plan(&scenario(), &options(Shard { index: k, count: 2 })).unwrap())
        .collect();
    let merged = merge_results(shards).unwrap();
    let (m, _) = write(&merged, "merged");
    let merged_page = read(&m, REPORT_FILE);
    // The summary part of each is its own summary.md rendered.
    for (dir, html) in [(&a, &page), (&m, &merged_page)] {
        let files: Vec<String> = folder_files(dir).into_iter().collect();
        let rendered = markdown_html(&read(dir, "summary.md"), &files, "s-");
        assert!(html.contains(&format!(
            "<section id=\"summary\">\n{}</section>",
            rendered.html
        )));
    }
    // A merge states what one run states (its summary's solve counts come from the records),
    // so the whole page is the same, byte for byte.
    assert!(
        page == merged_page,
        "report.html differs between one run and merged shards"
    );
    for d in [a, b, m] {
        let _ = std::fs::remove_dir_all(d.parent().unwrap());
    }
}

/// `.ci/html-check` in headless Chromium: no console error or failed request, one plot per
/// SVG file, rows in every table, a click on a header sorts, and a screenshot is written.
#[test]
fn headless_chromium_check_passes() {
    let chromium = Path::new("/usr/bin/chromium");
    if !chromium.exists() {
        println!(
            "skipped: chromium not installed (/usr/bin/chromium; apt-get install -y chromium)"
        );
        return;
    }
    let result = whole();
    let (dir, _) = write(result, "chromium");
    let shot = dir.parent().unwrap().join("report.png");
    let out = std::process::Command::new(common::repo().join(".ci/html-check"))
        .arg(&dir)
        .arg(&shot)
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        out.status.success(),
        "html-check failed:\n{stdout}\n{stderr}"
    );
    println!("{stdout}");
    let png = std::fs::read(&shot).unwrap();
    assert!(png.starts_with(b"\x89PNG\r\n\x1a\n"), "not a PNG");
    let _ = std::fs::remove_dir_all(dir.parent().unwrap());
}
