//! Bad vehicles and runs that cannot go on: every error names the file, key and value, or
//! the distance and the reason.

use std::path::{Path, PathBuf};

use railwear::contact::Side;
use railwear::track::Section;
use railwear::vehicle::setup::{vehicle_contacts, Rails, TableCache};
use railwear::vehicle::{
    run, DynamicsError, DynamicsSettings, RunOptions, TrackTable, VehicleError, VehicleModel,
};

fn manchester_file() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("fleets/vehicles/manchester.toml")
}

fn manchester_text() -> String {
    std::fs::read_to_string(manchester_file()).unwrap()
}

/// Parses edited Manchester text as if it were the bundled file (relative profiles resolve).
fn parse(text: &str) -> Result<VehicleModel, VehicleError> {
    VehicleModel::from_toml_str(text, &manchester_file())
}

#[test]
fn bundled_vehicles_load_with_their_axle_loads() {
    let model = VehicleModel::load(&manchester_file()).unwrap();
    // 32 t + 2 × 2.615 t + 4 × 1.813 t shared equally: 11.1205 t per axle.
    for q in model.axle_loads_n() {
        assert!((q / 9.80665 - 11120.5).abs() < 1e-6, "{q}");
    }
    for file in ["sirio.toml", "a32.toml"] {
        let path = Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("fleets/vehicles")
            .join(file);
        let model = VehicleModel::load(&path).unwrap();
        let total: f64 = model.axle_loads_n().iter().sum();
        assert!(
            (total / 9.80665 / model.total_mass_kg() - 1.0).abs() < 1e-12,
            "{file}"
        );
    }
    // A32: 37.48 t empty against 37.6 t in seed 001 Table 3-3.
    let a32 =
        VehicleModel::load(&Path::new(env!("CARGO_MANIFEST_DIR")).join("fleets/vehicles/a32.toml"))
            .unwrap();
    assert!((a32.total_mass_kg() - 37_600.0).abs() < 200.0);
}

/// A payload on the carbody: the axle loads grow by its weight in total (vertical force
/// equilibrium) and, on the symmetric Manchester coach, by a quarter of it on each axle; the
/// Sirio's articulated carbodies share it in proportion to their masses, and the total still
/// closes. A negative payload is refused.
#[test]
fn a_payload_adds_its_weight_to_the_axle_loads() {
    const G: f64 = 9.80665; // standard gravity, m/s²
    let coach = VehicleModel::load(&manchester_file()).unwrap();
    let loaded = coach.with_payload(6000.0).unwrap();
    assert!((loaded.total_mass_kg() - coach.total_mass_kg() - 6000.0).abs() < 1e-9);
    for (q0, q1) in coach.axle_loads_n().iter().zip(loaded.axle_loads_n()) {
        assert!((q1 - q0 - 6000.0 * G / 4.0).abs() < 1e-6, "{q0} -> {q1}");
    }
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("fleets/vehicles/sirio.toml");
    let tram = VehicleModel::load(&path).unwrap();
    let loaded = tram.with_payload(6000.0).unwrap();
    let gained: f64 =
        loaded.axle_loads_n().iter().sum::<f64>() - tram.axle_loads_n().iter().sum::<f64>();
    assert!((gained / G - 6000.0).abs() < 1e-6, "{gained}");
    assert!(coach.with_payload(-1.0).is_none());
}

#[test]
fn a_missing_mass_is_named() {
    let text = manchester_text().replacen("mass_kg = 2615.0", "", 1);
    match parse(&text) {
        Err(VehicleError::Missing { key, .. }) => assert_eq!(key, "body[bogie_front].mass_kg"),
        other => panic!("{other:?}"),
    }
}

#[test]
fn a_negative_mass_is_named_with_its_value() {
    let text = manchester_text().replacen("mass_kg = 1813.0", "mass_kg = -1813.0", 1);
    let err = parse(&text).unwrap_err();
    match &err {
        VehicleError::Invalid { key, value, .. } => {
            assert_eq!(key, "body[ws1].mass_kg");
            assert_eq!(value, "-1813");
        }
        other => panic!("{other:?}"),
    }
    assert!(err.to_string().contains("manchester.toml"), "{err}");
}

#[test]
fn an_unconnected_body_is_reported() {
    let text = manchester_text()
        + r#"
[[body]]
name = "loose"
kind = "bogie"
x_m = 0.0
cog_height_m = 0.5
mass_kg = 100.0
ixx_kgm2 = 1.0
iyy_kgm2 = 1.0
izz_kgm2 = 1.0
"#;
    match parse(&text) {
        Err(VehicleError::Unconnected { rest, .. }) => assert_eq!(rest, "loose"),
        other => panic!("{other:?}"),
    }
}

#[test]
fn an_unknown_profile_file_is_named() {
    let text = manchester_text().replace("../wheels/s1002.csv", "../wheels/no_such_wheel.csv");
    match parse(&text) {
        Err(VehicleError::Profile { path, key, .. }) => {
            assert!(path.ends_with("no_such_wheel.csv"), "{path}");
            assert!(key.ends_with("profile_left"), "{key}");
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn an_unknown_body_in_an_element_is_named() {
    let text = manchester_text().replacen(
        "between = [\"bogie_front\", \"ws1\"]",
        "between = [\"bogie_front\", \"ws9\"]",
        1,
    );
    match parse(&text) {
        Err(VehicleError::UnknownBody { name, .. }) => assert_eq!(name, "ws9"),
        other => panic!("{other:?}"),
    }
}

#[test]
fn unknown_keys_are_rejected() {
    let text = manchester_text().replacen(
        "cog_height_m = 1.8",
        "cog_height_m = 1.8\ncog_heigth_m = 1.8",
        1,
    );
    match parse(&text) {
        Err(VehicleError::Syntax { message, .. }) => {
            assert!(message.contains("cog_heigth_m"), "{message}")
        }
        other => panic!("{other:?}"),
    }
}

fn curve(radius_m: f64) -> TrackTable {
    let text = format!(
        "[[element]]\nkind = \"straight\"\nlength_m = 30.0\n[[element]]\nkind = \"transition\"\nlength_m = 40.0\n[[element]]\nkind = \"arc\"\nlength_m = 150.0\nradius_m = {radius_m}\n"
    );
    TrackTable::new(&Section::from_toml_str(&text).unwrap(), None).unwrap()
}

/// A tight curve with very high friction: the lateral creep forces of the leading wheelset's
/// attack angle drive its outer flange past Nadal's limit ((tan γ − μ)/(1 + μ tan γ) = 0.61 at
/// the S1002 flange's 70° and μ 0.8) for more than 2 m: flange climb, reported with Y/Q.
#[test]
fn flange_climb_is_reported_with_y_over_q() {
    let model = VehicleModel::load(&manchester_file()).unwrap();
    let contacts = vehicle_contacts(
        &model,
        &Rails::standard(),
        Default::default(),
        &mut TableCache::new(),
    )
    .unwrap();
    let options = RunOptions {
        record_contacts: false,
        ..Default::default()
    };
    match run(
        &model,
        &contacts,
        &curve(50.0),
        &DynamicsSettings::new(8.0, 0.8),
        &options,
    ) {
        Err(err @ DynamicsError::FlangeClimb { .. }) => {
            if let DynamicsError::FlangeClimb {
                distance_m,
                side,
                y_over_q,
                nadal_limit,
                wheelset,
                ..
            } = &err
            {
                assert_eq!(*wheelset, 0, "the leading wheelset climbs");
                assert_eq!(
                    *side,
                    Side::Right,
                    "its outer (right) wheel on a left curve"
                );
                assert!(y_over_q > nadal_limit && *nadal_limit > 0.5, "{err}");
                assert!(*distance_m > 0.0 && *distance_m < 220.0);
            }
            assert!(err.to_string().contains("Y/Q"), "{err}");
        }
        other => panic!("{other:?}"),
    }
    // The same curve with ordinary friction is run through.
    run(
        &model,
        &contacts,
        &curve(50.0),
        &DynamicsSettings::new(8.0, 0.3),
        &options,
    )
    .unwrap();
}

/// A primary suspension a billion times too stiff on a wheelset of 10 g: its natural
/// frequency (~3e8 rad/s) needs steps below the 1e-8 s floor, so the run stops and says why
/// and where.
#[test]
fn a_diverging_run_stops_with_reason_and_distance() {
    let text = manchester_text()
        .replacen("mass_kg = 1813.0", "mass_kg = 0.01", 1)
        .replacen(
            "stiffness_kn_per_m = { x = 31391.0, y = 3884.0, z = 1220.0 }",
            "stiffness_kn_per_m = { x = 31391.0, y = 3.884e12, z = 1220.0 }",
            1,
        );
    let model = parse(&text).unwrap();
    let contacts = vehicle_contacts(
        &model,
        &Rails::standard(),
        Default::default(),
        &mut TableCache::new(),
    )
    .unwrap();
    let options = RunOptions {
        record_contacts: false,
        ..Default::default()
    };
    match run(
        &model,
        &contacts,
        &curve(500.0),
        &DynamicsSettings::new(20.0, 0.3),
        &options,
    ) {
        Err(err @ DynamicsError::Diverged { .. }) => {
            let text = err.to_string();
            assert!(
                text.contains("diverged at") && text.contains("step size"),
                "{text}"
            );
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn bad_settings_are_rejected() {
    let model = VehicleModel::load(&manchester_file()).unwrap();
    let contacts = vehicle_contacts(
        &model,
        &Rails::standard(),
        Default::default(),
        &mut TableCache::new(),
    )
    .unwrap();
    let options = RunOptions::default();
    for (speed, mu) in [(0.0, 0.3), (-3.0, 0.3), (20.0, 0.0), (f64::NAN, 0.3)] {
        let err = run(
            &model,
            &contacts,
            &curve(500.0),
            &DynamicsSettings::new(speed, mu),
            &options,
        )
        .unwrap_err();
        assert!(matches!(err, DynamicsError::Setting { .. }), "{err}");
    }
    // A section shorter than the vehicle.
    let short = TrackTable::new(
        &Section::from_toml_str("[[element]]\nkind = \"straight\"\nlength_m = 10.0\n").unwrap(),
        None,
    )
    .unwrap();
    let err = run(
        &model,
        &contacts,
        &short,
        &DynamicsSettings::new(20.0, 0.3),
        &options,
    )
    .unwrap_err();
    assert!(
        matches!(err, DynamicsError::SectionTooShort { .. }),
        "{err}"
    );
}
