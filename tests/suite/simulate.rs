//! The single-section simulation: the dynamics' contact history follows the wear core's replay
//! schema (and replays to the same wear loads), and a short wheel evolution wears the flange.

use std::path::{Path, PathBuf};

use railwear::contact::{Material, Side};
use railwear::profile::clean::{FileAxes, FileFrame};
use railwear::profile::measures::wheel_measures;
use railwear::profile::wear_ops::{depth_along_normals, worn_area};
use railwear::simulate::{
    prepare, wear_fastsim_options, DynamicsWearProvider, FrictionState, LocalPatchModel,
    SimulationResult,
};
use railwear::track::Section;
use railwear::vehicle::record::history_csv;
use railwear::vehicle::setup::Rails;
use railwear::vehicle::{DynamicsSettings, TrackTable, VehicleModel};
use railwear::wear::history::{parse_history, HistoryReplay, LocalModel};
use railwear::wear::{WearGrid, WearLaw, WearLoadProvider};

fn root(rel: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(rel)
}

/// The contact history written by the dynamics parses as a replay history, and replaying it
/// gives the provider's own wear loads: the replay deposits every wheelset's patches per sample
/// (a vehicle passage), the provider their mean (an axle passage), so the replayed rail load of
/// the tracked side is n_wheelsets times the provider's. The two differ only in how the ends
/// of the sampled window are weighted (a half sample at each end in the replay: 1/N of the
/// ~320 samples, ≤ 0.3 %) and in the arc length found back from the lateral position on the
/// profile; both solve the patches with FASTSIM under the Hertzian bound. Tolerance 0.5 % on
/// the worn area (measured: 0.006 %).
#[test]
fn contact_history_replays_to_the_providers_loads() {
    let model = VehicleModel::load(&root("fleets/vehicles/manchester.toml")).unwrap();
    let section = Section::load(&root("networks/sections/manchester_r600.toml")).unwrap();
    let track = TrackTable::new(&section, None).unwrap();
    let rails = Rails::standard();
    let law = WearLaw::default_named("tgamma").unwrap();
    let mut provider = DynamicsWearProvider::new(
        &model,
        &track,
        DynamicsSettings::new(120.0 / 3.6, 0.3),
        rails.clone(),
        Side::Right,
        vec![FrictionState {
            friction: [0.3; 2],
            weight: 1.0,
        }],
        law,
        LocalPatchModel::Fastsim(wear_fastsim_options()),
    );
    provider.window_m = Some((100.0, 260.0));
    let wheel = model.wheelsets[0].profiles[0].clone();
    let rail = rails.profiles[1].clone();
    let own = provider.loads(&wheel, &rail).unwrap();
    let records = provider.contact_history(&wheel, &rail, [0.3; 2]).unwrap();
    let text = history_csv(&records, "test");
    let history = parse_history(Path::new("<dynamics>"), &text).unwrap();
    assert_eq!(history.rows.len(), records.len());
    // The history speaks railwear's internal frame in mm: the identity file frame.
    let frame = FileFrame {
        axes: FileAxes {
            to_metres: 1e-3,
            mirror_y: false,
            z_down: false,
        },
        vertical_flipped: false,
        mirrored: false,
        lateral_shift_m: 0.0,
    };
    let mut replay = HistoryReplay::new(
        &history,
        law,
        0.3,
        Material::default(),
        LocalModel::Fastsim,
        (20, 20),
        frame,
        frame,
    );
    replay.side = Some(Side::Right);
    let replayed = replay.loads(&wheel, &rail).unwrap();
    let area = |load: &railwear::wear::WearLoad, grid: &WearGrid| load.area(grid);
    let grid = WearGrid::new(&rail);
    let (a, b) = (area(&replayed.rail, &grid), 4.0 * area(&own.rail, &grid));
    eprintln!("rail worn area per vehicle passage: replay {a:.4e} m², provider × 4 {b:.4e} m²");
    assert!(a > 0.0 && (a / b - 1.0).abs() < 0.005, "{a} vs {b}");
}

/// Two adaptive steps (0.1 mm of largest depth each, seed 002's threshold) of the Manchester
/// coach on R 600 m at 120 km/h: the leading outer wheels run at their flange roots
/// (y ≈ 6.2 mm, contact angle ≈ 0.5 rad), so the deepest wear of the mean wheel is on the
/// flange side of the tread datum (y < −25 mm), each step removes at most its 0.1 mm, and the
/// worn area grows.
#[test]
fn a_short_wheel_evolution_wears_the_flange_root() {
    let dir = std::env::temp_dir().join(format!("railwear-simulate-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let case = format!(
        r#"
name = "test"
vehicle = "{}"
section = "{}"
speed_kmh = 120.0
[[friction]]
high_rail = 0.3
low_rail = 0.3
weight = 1.0
[wear]
law = {{ law = "tgamma" }}
window_m = [100.0, 260.0]
step = {{ strategy = "adaptive", wheel_depth_mm = 0.1, rail_depth_mm = 0.05, max_wheel_km = 1000.0, max_rail_axle_passages = 3000.0 }}
[run]
mode = "wheel"
wheel_km = 40.0
"#,
        root("fleets/vehicles/manchester.toml").display(),
        root("networks/sections/manchester_r600.toml").display()
    );
    let file = dir.join("case.toml");
    std::fs::write(&file, case).unwrap();
    let prepared = prepare(&file).unwrap();
    assert_eq!(
        prepared.tracked,
        Side::Right,
        "the high rail of a left curve"
    );
    let (result, log) = prepared.simulate().unwrap();
    let SimulationResult::Wheel(snapshots) = result else {
        panic!("wheel mode")
    };
    assert!(snapshots.len() >= 2 && log.len() == snapshots.len() - 1);
    let reference = &snapshots[0].profile;
    let mut area = 0.0;
    for s in &snapshots[1..] {
        assert!(
            s.step_max_depth <= 0.1e-3 * (1.0 + 1e-9),
            "step {} removed {} m",
            s.step,
            s.step_max_depth
        );
        let a = worn_area(reference, &s.profile);
        assert!(a > area, "worn area must grow");
        area = a;
    }
    let last = &snapshots.last().unwrap().profile;
    let depths = depth_along_normals(reference, last);
    let (deepest, _) = depths
        .iter()
        .enumerate()
        .filter_map(|(i, d)| d.map(|d| (i, d)))
        .max_by(|a, b| a.1.total_cmp(&b.1))
        .unwrap();
    let y = reference.points()[deepest].x;
    eprintln!(
        "{} steps to {:.1} km, worn area {:.3} mm², deepest at y = {:.1} mm",
        snapshots.len() - 1,
        snapshots.last().unwrap().amount / 1e3,
        area * 1e6,
        y * 1e3
    );
    assert!(y < -0.025, "deepest wear at y = {y}");
    assert!(wheel_measures(last).is_ok());
}

/// A case's `rail_lubrication` reaches the provider per rail: the high rail of the left
/// curve (the right one) takes the high rail's state, the other the low rail's; without the
/// key both are dry.
#[test]
fn rail_lubrication_of_a_case_reaches_each_rail() {
    use railwear::wear::Lubrication;
    let dir = std::env::temp_dir().join(format!("railwear-lubrication-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let case = |extra: &str| rail_case("manchester.toml", "", extra);
    let file = dir.join("lubricated.toml");
    std::fs::write(
        &file,
        case(r#"rail_lubrication = { high_rail = "deliberate", low_rail = "natural" }"#),
    )
    .unwrap();
    let prepared = prepare(&file).unwrap();
    assert_eq!(
        prepared.tracked,
        Side::Right,
        "the high rail of a left curve"
    );
    let mut expected = [Lubrication::Natural; 2];
    expected[Side::Right.index()] = Lubrication::Deliberate;
    assert_eq!(prepared.lubrication, expected);
    assert_eq!(prepared.provider().lubrication, expected);
    let file = dir.join("dry.toml");
    std::fs::write(&file, case("")).unwrap();
    assert_eq!(prepare(&file).unwrap().lubrication, [Lubrication::Dry; 2]);
    let file = dir.join("bad.toml");
    std::fs::write(
        &file,
        case(r#"rail_lubrication = { high_rail = "oily", low_rail = "natural" }"#),
    )
    .unwrap();
    let err = prepare(&file).unwrap_err().to_string();
    assert!(err.contains("bad.toml") && err.contains("oily"), "{err}");
}

/// Gross tonnage: a case's `payload_kg` is carried by the dynamics' vehicle and counted in
/// its tonnage. Independent reference: the statics put the whole weight on the axles (force
/// equilibrium), so the mean axle load is (vehicle mass + payload) / axles, and one mega
/// gross tonne is 10⁶ t over that many axle passages (1e-9 relative: the statics' solve).
#[test]
fn a_cases_payload_counts_in_its_gross_tonnage() {
    let dir = std::env::temp_dir().join(format!("railwear-payload-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let case = |payload: &str| rail_case("a32.toml", payload, "");
    let tare = VehicleModel::load(&root("fleets/vehicles/a32.toml")).unwrap();
    let tare_t = tare.total_mass_kg() / 1e3;
    let axles = tare.wheelsets.len() as f64;
    for payload_kg in [0.0, 4750.0] {
        let file = dir.join(format!("payload{payload_kg}.toml"));
        std::fs::write(&file, case(&format!("payload_kg = {payload_kg:?}"))).unwrap();
        let prepared = prepare(&file).unwrap();
        let gross_axle_t = (tare_t + payload_kg / 1e3) / axles;
        assert!(
            (prepared.axle_load_t / gross_axle_t - 1.0).abs() < 1e-9,
            "{} t against {gross_axle_t} t",
            prepared.axle_load_t
        );
        let passages = prepared.passages_for_mgt(1.0);
        assert!(
            (passages * gross_axle_t / 1e6 - 1.0).abs() < 1e-9,
            "{passages}"
        );
    }
    let file = dir.join("negative.toml");
    std::fs::write(&file, case("payload_kg = -1.0")).unwrap();
    let err = prepare(&file).unwrap_err().to_string();
    assert!(
        err.contains("negative.toml") && err.contains("payload_kg"),
        "{err}"
    );
}

/// A rail-mode case text on the Manchester R 600 m section with vehicle file `vehicle`
/// (in fleets/vehicles), `top` among the top-level keys and `wear` in `[wear]` (Archard).
fn rail_case(vehicle: &str, top: &str, wear: &str) -> String {
    format!(
        r#"
name = "test"
vehicle = "{}"
section = "{}"
speed_kmh = 60.0
{top}
[[friction]]
high_rail = 0.15
low_rail = 0.35
weight = 1.0
[wear]
law = {{ law = "archard" }}
{wear}
[run]
mode = "rail"
rail_mgt = 0.01
"#,
        root(&format!("fleets/vehicles/{vehicle}")).display(),
        root("networks/sections/manchester_r600.toml").display()
    )
}
