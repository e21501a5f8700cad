//! Shared test helpers: paths of the bundled data and small network / fleet files written as
//! TOML text (so every test states its input in full).
#![allow(dead_code)]

use std::path::{Path, PathBuf};

pub fn repo() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// The `networks/` folder: network texts below resolve `rails/…` against it.
pub fn networks_dir() -> PathBuf {
    repo().join("networks")
}

pub fn fleets_dir() -> PathBuf {
    repo().join("fleets")
}

/// A fresh temporary folder for one test.
pub fn temp_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("railwear-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// Header of a small network file (defaults with the bundled UIC60 rail).
pub const NETWORK_HEAD: &str = r#"
[network]
name = "test network"

[defaults]
track = "double"
speed_kmh = 40.0
rail_steel = "R260"
irregularity = "fra4"
[defaults.rail]
profile = "rails/uic60_1in40.csv"
"#;

pub fn node(id: &str, kind: &str) -> String {
    format!("[[node]]\nid = \"{id}\"\nkind = \"{kind}\"\n")
}

/// A section of one arc (or straight if `radius_m` is infinite) of `length_m`.
pub fn section(id: &str, from: &str, to: &str, length_m: f64, radius_m: f64) -> String {
    let element = if radius_m.is_infinite() {
        format!("[[section.geometry.element]]\nkind = \"straight\"\nlength_m = {length_m}\n")
    } else {
        format!("[[section.geometry.element]]\nkind = \"arc\"\nlength_m = {length_m}\nradius_m = {radius_m}\n")
    };
    format!("[[section]]\nid = \"{id}\"\nfrom = \"{from}\"\nto = \"{to}\"\n[section.geometry]\n{element}")
}

/// A line A – B – C – D of three sections, plus a depot DEP joined to A.
pub fn line_network() -> String {
    let mut s = NETWORK_HEAD.to_string();
    for (id, kind) in [
        ("DEP", "depot"),
        ("A", "station"),
        ("B", "station"),
        ("C", "station"),
        ("D", "station"),
    ] {
        s.push_str(&node(id, kind));
    }
    s.push_str(&section("AB", "A", "B", 500.0, 300.0));
    s.push_str(&section("BC", "B", "C", 400.0, f64::INFINITY));
    s.push_str(&section("CD", "C", "D", 300.0, -120.0));
    s.push_str(&section("DA", "DEP", "A", 200.0, f64::INFINITY));
    s
}

pub fn load_network(
    text: &str,
) -> Result<railwear::network::Network, railwear::network::NetworkFileError> {
    railwear::network::Network::from_toml_str(
        text,
        &networks_dir(),
        Path::new("networks/test.toml"),
    )
}

/// A fleet of `count` two-axle vehicles on the line network with the given operation table.
pub fn fleet_text(count: u32, operation: &str) -> String {
    format!(
        r#"
[fleet]
name = "test fleet"

[[vehicle_type]]
id = "tram"
model = "vehicles/sirio.toml"
axles = 2
wheel_diameter_mm = 660.0
tare_t = 30.0
[vehicle_type.payload]
max_payload_t = 10.0
load_factor = {{ distribution = "uniform", min = 0.0, max = 1.0 }}

[[wheel_class]]
id = "new"
profile = "wheels/s1002.csv"

[[vehicle_series]]
prefix = "V"
count = {count}
vehicle_type = "tram"
wheel_class = "new"

[reprofiling]
limits = "en15313"
turning_base_loss_mm = 2.0
turning_loss_per_sd_mm = 3.0
scrap_diameter_mm = 600.0

{operation}
"#
    )
}

/// Out-and-back operation on the line network with a short working A–B–A.
pub const LINE_OPERATION: &str = r#"
[operation]
[[operation.route]]
id = "out"
nodes = ["A", "B", "C", "D"]
sojourn = { distribution = "gamma", shape = 9.0, scale_min = 1.0 }
[[operation.route]]
id = "back"
nodes = ["D", "C", "B", "A"]
sojourn = { distribution = "exponential", mean_min = 8.0 }
[[operation.route]]
id = "short"
nodes = ["A", "B"]
sojourn = { distribution = "weibull", shape = 2.0, scale_min = 4.0 }
[[operation.route]]
id = "short_back"
nodes = ["B", "A"]
sojourn = { distribution = "lognormal", median_min = 3.0, sigma = 0.3 }
[[operation.route]]
id = "pull_out"
nodes = ["DEP", "A"]
sojourn = { distribution = "deterministic", value_min = 2.0 }
[[operation.route]]
id = "pull_in"
nodes = ["A", "DEP"]
sojourn = { distribution = "deterministic", value_min = 2.0 }

[operation.transition]
out = { back = 1.0 }
back = { out = 0.7, short = 0.3 }
short = { short_back = 1.0 }
short_back = { out = 0.5, short = 0.5 }

[operation.service]
vehicles_in_service = [0, 0, 0, 0, 0, 2, 3, 4, 4, 3, 2, 2, 2, 2, 2, 3, 4, 4, 3, 2, 2, 1, 1, 0]
pull_out = "pull_out"
entry = { out = 0.5, short = 0.5 }
pull_in = ["pull_in"]
"#;

/// Writes a small scenario (network, fleet, scenario files) into `dir`; returns its path.
pub fn write_scenario(dir: &Path, network: &str, fleet: &str) -> PathBuf {
    std::fs::create_dir_all(dir.join("rails")).unwrap();
    std::fs::create_dir_all(dir.join("wheels")).unwrap();
    std::fs::create_dir_all(dir.join("vehicles")).unwrap();
    std::fs::copy(
        networks_dir().join("rails/uic60_1in40.csv"),
        dir.join("rails/uic60_1in40.csv"),
    )
    .unwrap();
    std::fs::copy(
        fleets_dir().join("wheels/s1002.csv"),
        dir.join("wheels/s1002.csv"),
    )
    .unwrap();
    std::fs::copy(
        fleets_dir().join("vehicles/sirio.toml"),
        dir.join("vehicles/sirio.toml"),
    )
    .unwrap();
    std::fs::write(dir.join("network.toml"), network).unwrap();
    std::fs::write(dir.join("fleet.toml"), fleet).unwrap();
    let path = dir.join("scenario.toml");
    std::fs::write(
        &path,
        "[scenario]\nname = \"test\"\nnetwork = \"network.toml\"\nfleet = \"fleet.toml\"\n[run]\nseed = 7\nhorizon_days = 10\n",
    )
    .unwrap();
    path
}

/// A profile file of the repository (`rel` from the repository root) as a profile of `kind`.
pub fn read_repo_profile(
    rel: &str,
    kind: railwear::profile::ProfileKind,
) -> railwear::profile::Profile {
    let options = railwear::profile::io::ReadOptions {
        kind: Some(kind),
        ..Default::default()
    };
    railwear::profile::io::read_profile(&repo().join(rel), options)
        .unwrap()
        .profile
}

/// A copy of the scenario file `rel` (from the repository root) with `edits` (text
/// replacements) applied, written as `bad.toml` in a fresh folder named after `test`; its
/// network and fleet paths are made absolute so the copy loads from there. Returns the file
/// and the error of loading it (the copy must be rejected).
pub fn rejected_scenario_variant(
    rel: &str,
    edits: &[(&str, &str)],
    test: &str,
) -> (PathBuf, String) {
    let source = repo().join(rel);
    let folder = source.parent().unwrap().to_path_buf();
    let mut text = std::fs::read_to_string(&source).unwrap();
    for key in ["network", "fleet"] {
        let line = text
            .lines()
            .find(|l| l.starts_with(&format!("{key} = ")))
            .unwrap()
            .to_string();
        let value = line.split('"').nth(1).unwrap();
        text = text.replace(&line, &format!("{key} = {:?}", folder.join(value)));
    }
    for (from, to) in edits {
        assert!(text.contains(from), "{rel} has no {from:?}");
        text = text.replace(from, to);
    }
    let dir = temp_dir(test);
    let file = dir.join("bad.toml");
    std::fs::write(&file, text).unwrap();
    let err = match railwear::scenario::Scenario::load(&file) {
        Ok(_) => panic!("{rel} with {edits:?} was accepted"),
        Err(e) => e.to_string(),
    };
    (file, err)
}

/// A wear depth of Gaussian bumps on `profile` (m at its points): each `(centre, width_mm,
/// amplitude_mm)` centred at that fraction of the arc length, with that standard deviation.
pub fn gaussian_bumps(profile: &railwear::profile::Profile, spec: &[(f64, f64, f64)]) -> Vec<f64> {
    use railwear::profile::MM;
    let length = profile.total_length();
    profile
        .arc_length()
        .iter()
        .map(|&s| {
            spec.iter()
                .map(|&(centre, width_mm, amp_mm)| {
                    let x = (s - centre * length) / (width_mm * MM);
                    amp_mm * MM * (-0.5 * x * x).exp()
                })
                .sum()
        })
        .collect()
}

/// The planner's reproduction ring (tests/data/planner_exact) in a folder of its own, with
/// the middle arc's radius `middle_m` (300 m as bundled; −300 m mirrors it).
pub fn ring_scenario(name: &str, middle_m: f64) -> railwear::scenario::Scenario {
    let repo = repo();
    let source = repo.join("tests/data/planner_exact");
    let dir = temp_dir(name);
    let root = format!("{}/", repo.display());
    for file in ["scenario.toml", "fleet.toml", "network.toml"] {
        let text = std::fs::read_to_string(source.join(file))
            .unwrap()
            .replace("../../../", &root);
        let text = if file == "network.toml" {
            mirror_middle_arc(&text, middle_m)
        } else {
            text
        };
        std::fs::write(dir.join(file), text).unwrap();
    }
    railwear::scenario::Scenario::load(&dir.join("scenario.toml")).unwrap()
}

/// The network text with section BC's arc radius replaced.
fn mirror_middle_arc(text: &str, radius_m: f64) -> String {
    let at = text.find("id = \"BC\"").expect("the ring has a section BC");
    let key = "radius_m = 300.0";
    let offset = text[at..].find(key).expect("BC has an arc of 300 m") + at;
    format!(
        "{}radius_m = {radius_m:?}{}",
        &text[..offset],
        &text[offset + key.len()..]
    )
}

/// Plan options of one sample with `seed` on two threads, no progress bar.
pub fn one_sample(seed: u64) -> railwear::planner::engine::PlanOptions {
    railwear::planner::engine::PlanOptions {
        samples: 1,
        seed,
        threads: Some(2),
        shard: railwear::planner::Shard::WHOLE,
        max_minutes: None,
        progress: Default::default(),
    }
}

/// A forecast's `report.html` without its summary part (`<section id="summary">…</section>`,
/// `summary.md` rendered): what must be identical between a run and the merge of its shards,
/// whose `summary.md` names the shard and sums the shards' cache counts.
pub fn html_without_summary(html: &str) -> String {
    let start = html
        .find("<section id=\"summary\">")
        .expect("report.html has a summary section");
    let end = start
        + html[start..]
            .find("</section>")
            .expect("the summary section is closed")
        + "</section>".len();
    format!("{}{}", &html[..start], &html[end..])
}
