//! The mirror frame of the planner's steady-curving core (issue 15): a right curve of a
//! mirror-symmetric vehicle is solved as the left curve with wheels and rails swapped side
//! for side, on a contact table derived from the mirror-image table. Checked here against
//! what it stands for, computed independently:
//! * the derived table against a table built from scratch for the swapped wheelset (two
//!   different wheels and two different rails, so that no side equals the other);
//! * the loads of a right curve solved in the mirror frame against the same right curve
//!   solved as given, on a vehicle whose four wheelsets carry different wheel pairs.
//!
//! Tolerances. Tables: a built node solves the wheelset's roll by iteration and its contact
//! search runs over the profiles in their own order, so a second build for the swapped sides
//! agrees with the mirror to that solve, not to the last bit: 1e-9 rad of roll, 1e-9 m of
//! height and positions, 1e-6 relative on the Hertz and Kalker data (observed: see the
//! messages). Loads: the two solves stop at a residual of 1e-8 of the weight, so the two
//! equilibria differ by that much; the loads agree to 1e-6 of the largest depth, as the
//! planner's narrower tables do (`planner_tables.rs`).

use crate::common;

use std::path::Path;

use railwear::contact::Side;
use railwear::operation::LeadingEnd;
use railwear::planner::quasi_static::{model_at_mean_payload, CurveCase, QuasiStaticCore};
use railwear::profile::{Profile, ProfileKind};
use railwear::scenario::Scenario;
use railwear::vehicle::setup::{vehicle_contacts, Rails, TableCache};
use railwear::vehicle::{DynamicsSettings, VehicleModel};
use railwear::wear::{Lubrication, WearLaw};

fn coach() -> VehicleModel {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let scenario = Scenario::load(&root.join("tests/data/planner_exact/scenario.toml")).unwrap();
    let empty = VehicleModel::load(&root.join("fleets/vehicles/manchester.toml")).unwrap();
    model_at_mean_payload(&empty, &scenario.fleet.vehicle_types[0]).unwrap()
}

fn wheel(file: &str) -> Profile {
    common::read_repo_profile(&format!("fleets/wheels/{file}"), ProfileKind::Wheel)
}

/// New UIC60 at 1:40 and a measured worn rail (left rail of the Manchester benchmark's
/// iteration 795), left and right, or swapped.
fn rails(swapped: bool) -> Rails {
    let new = common::read_repo_profile("networks/rails/uic60_1in40.csv", ProfileKind::Rail);
    let worn = common::read_repo_profile(
        "tests/data/profiles/worn/rail_left_iter795.csv",
        ProfileKind::Rail,
    );
    Rails {
        profiles: if swapped { [worn, new] } else { [new, worn] },
        gauge_m: 1.435,
        inclination: Rails::standard().inclination,
    }
}

fn close(what: &str, a: f64, b: f64, tolerance: f64, worst: &mut f64) {
    let d = (a - b).abs();
    *worst = worst.max(d / tolerance);
    assert!(
        d <= tolerance,
        "{what}: {a} against {b} (tolerance {tolerance:e})"
    );
}

#[test]
fn a_mirrored_contact_table_equals_the_table_built_for_the_swapped_wheelset() {
    let model = coach();
    let (new, worn) = (wheel("s1002.csv"), wheel("sirio_s1002_80000km.csv"));
    let names = || ["new".to_string(), "worn".to_string()];
    let one = model
        .with_wheelset_profiles(0, [new.clone(), worn.clone()], names())
        .unwrap();
    let other = model
        .with_wheelset_profiles(0, [worn, new], names())
        .unwrap();
    let material = DynamicsSettings::new(10.0, 0.3).material;
    let built = |m: &VehicleModel, swapped: bool| {
        vehicle_contacts(
            m,
            &rails(swapped),
            material,
            &mut TableCache::with_half_range(0.012),
        )
        .unwrap()
        .tables[0]
            .clone()
    };
    let mirrored = built(&one, false).mirrored();
    let direct = built(&other, true);
    assert_eq!(mirrored.range().0, direct.range().0);
    let mut worst = 0.0f64;
    let mut jumps = 0;
    for k in -2200..=2200 {
        let y = k as f64 * 5e-6; // ±11 mm, 5 µm apart: every node interval, many times
        let (rm, rd) = (mirrored.roll(y).unwrap(), direct.roll(y).unwrap());
        close("roll", rm.roll, rd.roll, 1e-9, &mut worst);
        close(
            "centre height",
            rm.centre_height,
            rd.centre_height,
            1e-9,
            &mut worst,
        );
        for side in Side::BOTH {
            let (m, d) = (
                mirrored.lookup(side, y).unwrap(),
                direct.lookup(side, y).unwrap(),
            );
            close(
                "blend weight",
                m.weight_second,
                d.weight_second,
                1e-9,
                &mut worst,
            );
            jumps += usize::from(m.weight_second > 0.0);
            for (sm, sd) in m.sets.iter().zip(&d.sets) {
                assert_eq!(sm.count, sd.count, "points at {y} m, {side}");
                for (p, q) in sm.points().iter().zip(sd.points()) {
                    close("wheel y", p.wheel_y, q.wheel_y, 1e-9, &mut worst);
                    close("rail y", p.rail_y, q.rail_y, 1e-9, &mut worst);
                    close("offset y", p.offset_y, q.offset_y, 1e-9, &mut worst);
                    close("offset z", p.offset_z, q.offset_z, 1e-9, &mut worst);
                    close("separation", p.separation, q.separation, 1e-9, &mut worst);
                    close(
                        "contact angle",
                        p.contact_angle,
                        q.contact_angle,
                        1e-9,
                        &mut worst,
                    );
                    close(
                        "rolling radius",
                        p.rolling_radius,
                        q.rolling_radius,
                        1e-9,
                        &mut worst,
                    );
                    let rel = |a: f64, b: f64| (a - b).abs() / a.abs().max(b.abs()).max(1e-300);
                    for (what, a, b) in [
                        ("Hertz K", p.hertz_k, q.hertz_k),
                        ("a", p.a_unit, q.a_unit),
                        ("b", p.b_unit, q.b_unit),
                        ("c11", p.c11, q.c11),
                        ("c22", p.c22, q.c22),
                        ("c23", p.c23, q.c23),
                    ] {
                        close(what, rel(a, b), 0.0, 1e-6, &mut worst);
                    }
                }
            }
        }
    }
    for side in Side::BOTH {
        let (m, d) = (mirrored.climb_onset(side), direct.climb_onset(side));
        close("climb onset", m.shift, d.shift, 1e-9, &mut worst);
    }
    eprintln!("mirrored table: worst difference {worst:.3} of its tolerance; {jumps} lookups across a contact jump");
    assert!(
        jumps > 0,
        "the worn wheel on the worn rail has contact jumps to compare"
    );
}

#[test]
fn a_right_curve_solved_as_its_mirror_image_gives_the_loads_solved_as_given() {
    let model = coach();
    let profiles = [wheel("s1002.csv"), wheel("sirio_s1002_40000km.csv")];
    // Four different wheel pairs (fleet order: axle 1 side a, axle 1 side b, …): new/worn,
    // worn/new, worn/worn, new/new. (With the 80 000 km wheel paired with a new one the
    // coach finds no equilibrium from any start, as-given or mirrored: a stall of the solver
    // on strongly mismatched wheelsets, issue 15, not of the frame.)
    let pick = [0, 1, 1, 0, 1, 1, 0, 0];
    let wheels: Vec<Profile> = pick.iter().map(|&i| profiles[i].clone()).collect();
    // Both rails new (a wrong rail side would still show: the outer and inner rails' loads
    // differ).
    let rails = Rails::standard();
    let law = || WearLaw::default_named("tgamma").unwrap();
    let case = CurveCase {
        radius_m: -300.0,
        cant_m: 0.06,
        speed_mps: 60.0 / 3.6,
        leading: LeadingEnd::One,
        friction: [0.3, 0.4],
        lubrication: [Lubrication::Dry, Lubrication::Natural],
        track_section: None,
        payload_state: 0,
    };
    let mut mirror = QuasiStaticCore::new(&model, law());
    let mut given = QuasiStaticCore::new(&model, law()).solving_right_curves_as_given();
    let b = given.loads(&wheels, &rails, &case, true, None).unwrap();
    let a = mirror.loads(&wheels, &rails, &case, true, None).unwrap();
    let scale = a
        .wheels
        .iter()
        .chain(&a.rails)
        .map(|l| l.max_depth())
        .fold(0.0, f64::max);
    assert!(scale > 0.0, "the curve must wear");
    let mut worst = 0.0f64;
    for (la, lb) in a
        .wheels
        .iter()
        .chain(&a.rails)
        .zip(b.wheels.iter().chain(&b.rails))
    {
        assert_eq!(la.depth.len(), lb.depth.len());
        for (x, y) in la.depth.iter().zip(&lb.depth) {
            worst = worst.max((x - y).abs());
        }
    }
    eprintln!(
        "mirror frame: loads within {:.2e} of the largest depth",
        worst / scale
    );
    assert!(worst <= 1e-6 * scale, "{worst:e} against {scale:e}");
    // The loads are not symmetric themselves: the outer (left of travel on a right curve)
    // wheels wear differently from the inner ones.
    let (outer, inner) = (a.wheels[0].max_depth(), a.wheels[1].max_depth());
    assert!(outer != inner);
}

#[test]
fn the_bundled_vehicles_are_their_own_mirror_images_so_the_frame_applies() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    for name in ["sirio", "a32", "manchester", "minuetto"] {
        let file = root.join(format!("fleets/vehicles/{name}.toml"));
        let model = VehicleModel::load(&file).unwrap();
        assert!(model.is_mirror_symmetric(), "{name}");
        // The statics' preloads of paired elements must agree to the bit with a payload too.
        let loaded = model.with_payload(5000.0).unwrap();
        assert!(loaded.is_mirror_symmetric(), "{name} with 5 t of payload");
    }
}
