//! Vehicle dynamics against independent references: Klingel's kinematic wavelength, the
//! pure-rolling offset in a curve, the lateral force balance of steady curving, symmetry
//! (centred on straight track, mirrored curves), hunting below and above the critical speed,
//! and the absence of kinematic oscillation with independently rotating wheels.

use std::path::{Path, PathBuf};

use nalgebra::{DVector, Vector2};
use railwear::contact::Side;
use railwear::profile::standard::RailInclination;
use railwear::profile::{Profile, ProfileKind};
use railwear::track::{ElementSpec, Section, SectionSpec};
use railwear::vehicle::curving::{steady_curving, CurvingCase};
use railwear::vehicle::setup::{vehicle_contacts, Rails, TableCache};
use railwear::vehicle::stability::{hunting_run, straight_track, HuntingTest};
use railwear::vehicle::{
    run, DynamicsSettings, RunOptions, TrackTable, VehicleContacts, VehicleModel, VehicleSystem,
};

fn crate_path(rel: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(rel)
}

/// The contact tables of `model` on new UIC60 1:40 at 1435 mm.
fn standard_contacts(model: &VehicleModel) -> VehicleContacts {
    vehicle_contacts(
        model,
        &Rails::standard(),
        Default::default(),
        &mut TableCache::new(),
    )
    .unwrap()
}

fn manchester() -> (VehicleModel, VehicleContacts) {
    let model = VehicleModel::load(&crate_path("fleets/vehicles/manchester.toml")).unwrap();
    let contacts = standard_contacts(&model);
    (model, contacts)
}

/// Cone slope of the test wheel and crown radius of the test rail (as in the contact tests).
const CONE: f64 = 0.05;
const CROWN_M: f64 = 0.3;

/// A pure cone (tan γ = 0.05) over ±70 mm of the wheel.
fn cone_wheel() -> Profile {
    let points: Vec<Vector2<f64>> = (0..=280)
        .map(|k| {
            let y = -0.07 + 0.0005 * k as f64;
            Vector2::new(y, CONE * y)
        })
        .collect();
    Profile::new(ProfileKind::Wheel, points).unwrap()
}

/// A rail head of crown radius 300 mm (±30 mm) with steep sides for the gauge point.
fn crowned_rail() -> Profile {
    let mut rail = vec![Vector2::new(-0.032, -0.030)];
    for k in 0..=600 {
        let y = -0.03 + 1e-4 * k as f64;
        rail.push(Vector2::new(
            y,
            -(CROWN_M - (CROWN_M * CROWN_M - y * y).sqrt()),
        ));
    }
    rail.push(Vector2::new(0.032, -0.030));
    Profile::new(ProfileKind::Rail, rail).unwrap()
}

/// A lone S1002 wheelset of the axle kind and mass (the Manchester one's inertias); its file
/// goes to a temporary folder.
fn wheelset_model(dir: &Path, axle: &str, mass_kg: f64) -> VehicleModel {
    std::fs::create_dir_all(dir).unwrap();
    let text = format!(
        r#"
name = "free wheelset"
[wheels]
profile = "s1002"
radius_mm = 460.0
flange_back_mm = 1360.0
[[body]]
name = "ws"
kind = "wheelset"
axle = "{axle}"
x_m = 0.0
mass_kg = {mass_kg:?}
ixx_kgm2 = 1120.0
iyy_kgm2 = 112.0
izz_kgm2 = 1120.0
"#
    );
    let file = dir.join("vehicle.toml");
    std::fs::write(&file, text).unwrap();
    VehicleModel::load(&file).unwrap()
}

/// A lone wheelset (the Manchester one's mass, 1813 kg) with `wheel` profiles.
fn lone_wheelset(dir: &Path, wheel: &Profile, axle: &str) -> VehicleModel {
    let name = String::from("test wheel");
    wheelset_model(dir, axle, 1813.0)
        .with_wheelset_profiles(0, [wheel.clone(), wheel.clone()], [name.clone(), name])
        .unwrap()
}

fn temp_dir(name: &str) -> PathBuf {
    std::env::temp_dir().join(format!("railwear-vehicle-{name}-{}", std::process::id()))
}

fn cone_setup(name: &str) -> (VehicleModel, VehicleContacts, f64) {
    let wheel = cone_wheel();
    let model = lone_wheelset(&temp_dir(name), &wheel, "solid");
    let rail = crowned_rail();
    let rails = Rails {
        profiles: [rail.clone(), rail],
        gauge_m: 1.435,
        inclination: RailInclination::OneIn40,
    };
    let contacts =
        vehicle_contacts(&model, &rails, Default::default(), &mut TableCache::new()).unwrap();
    // Half the distance between the contact points of the centred wheelset (m): the contact
    // sits where the rail slope equals the cone's, R·γ from the crown.
    let table = &contacts.tables[0];
    let centred = table.side(Side::Left, 0.0).unwrap();
    let half_spacing = centred.points()[centred.primary()].offset_y;
    (model, contacts, half_spacing)
}

/// Wickens's linearised effective conicity of a cone on a crowned rail with the roll the
/// contact geometry imposes: tan γe = γ(l + γR)/(l − γ r0) (the contact module's test).
fn cone_conicity(half_spacing: f64) -> f64 {
    CONE * (half_spacing + CONE * CROWN_M) / (half_spacing - CONE * 0.46)
}

fn straight(length_m: f64) -> TrackTable {
    let spec = SectionSpec {
        name: None,
        nominal_gauge_mm: 1435.0,
        cant_base_mm: 1500.0,
        rail_inclination_one_in: 40.0,
        start_x_m: 0.0,
        start_y_m: 0.0,
        start_heading_deg: 0.0,
        elements: vec![ElementSpec::Straight {
            length_m,
            rail_inclination_one_in: None,
        }],
    };
    TrackTable::new(&Section::new(&spec).unwrap(), None).unwrap()
}

/// Distances (m) where y(s) changes sign, by linear interpolation between outputs.
fn zero_crossings(samples: &[(f64, f64)]) -> Vec<f64> {
    samples
        .windows(2)
        .filter(|w| w[0].1 * w[1].1 < 0.0)
        .map(|w| w[0].0 - w[0].1 * (w[1].0 - w[0].0) / (w[1].1 - w[0].1))
        .collect()
}

fn lateral_history(result: &railwear::vehicle::DynamicsRun, wheelset: usize) -> Vec<(f64, f64)> {
    result
        .diagnostics
        .iter()
        .filter(|r| r.wheelset == wheelset)
        .map(|r| (r.distance_m, r.lateral_m))
        .collect()
}

/// Klingel: a free wheelset rolling without lateral slip on a cone has the kinematic
/// wavelength λ = 2π sqrt(r0 l / tan γe). At 5 m/s the inertia terms are ~1e-3 of the creep
/// forces (m ω² against 2 f22 ω/V), so the dynamic wavelength is the kinematic one to that
/// order. Klingel's formula leaves out one kinematic term the rigid-body creepages include:
/// the wheelset's roll rate moves the contact point laterally by r0·φ̇ (and vertically by
/// l·φ̇, seen through the contact angle), so rolling without lateral slip is
/// y′(1 + r0 φ′ + γ l φ′) = ψ; with the roll slope φ′ = dφ/dy of this geometry (0.07 rad/m)
/// that lengthens λ by sqrt(1.035) ≈ 1.8 %. Tolerance against Klingel 2 % (the issue's);
/// against the roll-corrected kinematic wavelength 0.2 % (integration with rtol 1e-4 and
/// the 0.05 m output spacing add < 0.05 %; the rest is the inertia).
#[test]
fn free_conical_wheelset_has_klingels_wavelength() {
    let (model, contacts, l) = cone_setup("klingel");
    let conicity = cone_conicity(l);
    let klingel = 2.0 * std::f64::consts::PI * (0.46 * l / conicity).sqrt();
    let track = straight(4.0 * klingel);
    let settings = DynamicsSettings::new(5.0, 0.3);
    let options = RunOptions {
        initial_wheelset_shift_m: 1e-3,
        output_step_m: 0.05,
        record_contacts: false,
        ..Default::default()
    };
    let result = run(&model, &contacts, &track, &settings, &options).unwrap();
    let crossings = zero_crossings(&lateral_history(&result, 0));
    assert!(
        crossings.len() >= 5,
        "only {} zero crossings",
        crossings.len()
    );
    let half_waves: Vec<f64> = crossings.windows(2).map(|w| w[1] - w[0]).collect();
    let wavelength = 2.0 * half_waves.iter().sum::<f64>() / half_waves.len() as f64;
    let error = wavelength / klingel - 1.0;
    let roll_slope = contacts.tables[0].roll(0.0).unwrap().roll_slope;
    let corrected = klingel * (1.0 + (0.46 + CONE * l) * roll_slope).sqrt();
    let corrected_error = wavelength / corrected - 1.0;
    eprintln!(
        "Klingel: λ = {wavelength:.4} m, Klingel {klingel:.4} m ({:+.3} %), with the roll rate {corrected:.4} m ({:+.3} %)",
        100.0 * error,
        100.0 * corrected_error
    );
    assert!(error.abs() < 0.02, "λ {wavelength} vs {klingel}");
    assert!(
        corrected_error.abs() < 0.002,
        "λ {wavelength} vs {corrected}"
    );
}

/// Pure rolling in a curve: the wheelset shifts outwards until Δr = 2 r0 l / R, i.e.
/// y = r0 l/(tan γe R). On R = 2000 m at 5 m/s the centrifugal force (23 N) shifts this by
/// < 1e-4 of it through the creep forces. Tolerance 5 % (the issue's).
#[test]
fn pure_rolling_offset_in_a_large_curve() {
    let (model, contacts, l) = cone_setup("rolling");
    let conicity = cone_conicity(l);
    let radius = 2000.0;
    let expected = 0.46 * l / (conicity * radius);
    let case = CurvingCase {
        radius_m: radius,
        cant_m: 0.0,
        speed_mps: 5.0,
    };
    let solution =
        steady_curving(&model, &contacts, &case, &DynamicsSettings::new(5.0, 0.3)).unwrap();
    let y = solution.wheelsets[0].lateral_mm * 1e-3;
    let error = y / expected - 1.0;
    eprintln!(
        "pure rolling: y = {:.4} mm, closed form {:.4} mm ({:+.3} %)",
        y * 1e3,
        expected * 1e3,
        100.0 * error
    );
    assert!(error.abs() < 0.05, "y {y} vs {expected}");
}

/// Steady curving: the wheels' lateral forces carry the in-plane force of every body,
/// Σ m (V²κ cos β − g sin β). The bodies' frames differ in direction by at most
/// 10.78/1200 rad here, so the scalar sums agree to ~1e-4 of the longitudinal forces; the
/// equilibrium itself is solved to 1e-8 of the weight. Tolerance 1 % (the issue's).
#[test]
fn steady_curving_balances_the_cant_deficiency() {
    let (model, contacts) = manchester();
    let case = CurvingCase {
        radius_m: 1200.0,
        cant_m: 0.150,
        speed_mps: 50.0,
    };
    let s = steady_curving(&model, &contacts, &case, &DynamicsSettings::new(50.0, 0.3)).unwrap();
    let error = s.wheel_lateral_n / s.body_centripetal_n - 1.0;
    eprintln!(
        "curving balance: wheels {:.1} N, bodies {:.1} N ({:+.4} %), cant deficiency {:.1} mm",
        s.wheel_lateral_n,
        s.body_centripetal_n,
        100.0 * error,
        s.cant_deficiency_mm
    );
    assert!(error.abs() < 0.01);
    // The cant deficiency: 1.5/9.80665 · 50²/1200 − 0.15 m.
    let expected_mm = (1.5 / 9.80665 * 2500.0 / 1200.0 - 0.150) * 1e3;
    assert!((s.cant_deficiency_mm - expected_mm).abs() < 1e-9);
    // Y positive outwards: the wheels push the vehicle inwards, so ΣY (on the rails) > 0.
    let total_y: f64 = s
        .wheelsets
        .iter()
        .flat_map(|w| w.wheels.iter().map(|x| x.y_n))
        .sum();
    assert!((total_y - s.wheel_lateral_n).abs() < 1e-6 * s.wheel_lateral_n.abs());
}

/// A symmetric vehicle on straight, perfect track stays centred: every lateral force is
/// zero by symmetry, so any displacement above round-off (1e-12 m) is a sign error.
#[test]
fn straight_perfect_track_keeps_the_wheelsets_centred() {
    let (model, contacts) = manchester();
    let track = straight_track(&model, 300.0).unwrap();
    let options = RunOptions {
        output_step_m: 1.0,
        record_contacts: false,
        ..Default::default()
    };
    let result = run(
        &model,
        &contacts,
        &track,
        &DynamicsSettings::new(30.0, 0.3),
        &options,
    )
    .unwrap();
    let largest = result
        .diagnostics
        .iter()
        .map(|r| r.lateral_m.abs().max(r.yaw_rad.abs()))
        .fold(0.0, f64::max);
    assert!(largest < 1e-12, "largest displacement {largest}");
}

/// Left and right curves mirror each other: displacements outwards, attack angles and the
/// outer/inner wheels' forces swap sides. Both solves converge to 1e-8 of the weight, so
/// they agree to ~1e-6 relative; tolerance 1e-4 mm, 1e-6 rad and 0.5 N.
fn assert_mirrored(model: &VehicleModel, contacts: &VehicleContacts, case: CurvingCase) {
    let settings = DynamicsSettings::new(case.speed_mps, 0.3);
    let solve = |radius_m: f64| {
        let case = CurvingCase { radius_m, ..case };
        steady_curving(model, contacts, &case, &settings).unwrap()
    };
    let (left, right) = (solve(case.radius_m), solve(-case.radius_m));
    for (a, b) in left.wheelsets.iter().zip(&right.wheelsets) {
        assert!(
            (a.lateral_mm - b.lateral_mm).abs() < 1e-4,
            "{} vs {}",
            a.lateral_mm,
            b.lateral_mm
        );
        assert!((a.attack_rad - b.attack_rad).abs() < 1e-6);
        for k in 0..2 {
            let (p, q) = (&a.wheels[k], &b.wheels[1 - k]);
            assert!(
                (p.y_n - q.y_n).abs() < 0.5 && (p.q_n - q.q_n).abs() < 0.5,
                "{p:?} vs {q:?}"
            );
        }
    }
    assert!((left.carbody_lateral_acc_mps2 - right.carbody_lateral_acc_mps2).abs() < 1e-6);
}

#[test]
fn left_and_right_curves_mirror() {
    let (model, contacts) = manchester();
    let case = CurvingCase {
        radius_m: 600.0,
        cant_m: 0.1,
        speed_mps: 40.0,
    };
    assert_mirrored(&model, &contacts, case);
}

/// The same for the five-module Sirio tram with independently rotating wheels on the tight
/// curves of Florence (R 45 m and R 25 m, 14 km/h): both hands reach the equilibrium
/// (one hand used to stall in Newton and fall back on the time-domain settling run).
#[test]
fn tram_curves_mirror_on_tight_radii() {
    let model = VehicleModel::load(&crate_path("fleets/vehicles/sirio.toml")).unwrap();
    let contacts = vehicle_contacts(
        &model,
        &Rails::standard(),
        Default::default(),
        &mut TableCache::new(),
    )
    .unwrap();
    for radius_m in [45.0, 25.0] {
        let case = CurvingCase {
            radius_m,
            cant_m: 0.0,
            speed_mps: 14.0 / 3.6,
        };
        assert_mirrored(&model, &contacts, case);
    }
}

/// Hunting of the Manchester vehicle (S1002 on UIC60 1:40, μ 0.3, Polach). The critical
/// speed, found with `stability::critical_speed` by bisection to 0.25 m/s between 40 and
/// 60 m/s (a 3 mm disturbance of every wheelset on 1 km of straight, perfect track; "decays"
/// = largest wheelset displacement over the last fifth below 10 % of the disturbance), is
/// 53.0 m/s ≈ 191 km/h: at 50 m/s the disturbance dies out completely, at 52.5 m/s a small
/// limit cycle (0.26 mm) remains, at 55 m/s 0.9 mm, at 80 m/s the flange-to-flange cycle
/// (≈ 6 mm). Here: at 30 m/s it dies out (to < 2 %); at 80 m/s it grows into the limit cycle
/// (> 5 mm, more than the disturbance) without derailing.
#[test]
fn hunting_decays_below_and_cycles_above_the_critical_speed() {
    let (model, contacts) = manchester();
    let settings = DynamicsSettings::new(30.0, 0.3);
    let test = HuntingTest {
        distance_m: 800.0,
        ..Default::default()
    };
    let below = hunting_run(&model, &contacts, &settings, 30.0, &test).unwrap();
    assert!(
        below.decays && below.final_amplitude_m < 0.02 * test.initial_shift_m,
        "{below:?}"
    );
    let above = hunting_run(&model, &contacts, &settings, 80.0, &test).unwrap();
    assert!(!above.decays && above.final_amplitude_m > 5e-3, "{above:?}");
}

/// Independently rotating wheels: no longitudinal creep forces, hence no yaw moment from Δr
/// and no kinematic oscillation. A free solid wheelset on the same S1002/UIC60 profiles
/// oscillates (its lateral motion changes sign several times in 80 m at 5 m/s); the free
/// wheelset with independent wheels, from the same 3 mm start, never crosses the centre line.
#[test]
fn independent_wheels_show_no_kinematic_oscillation() {
    let wheel =
        railwear::profile::standard::s1002(railwear::profile::standard::DEFAULT_SPACING_M).unwrap();
    let track = straight(80.0);
    let options = RunOptions {
        initial_wheelset_shift_m: 3e-3,
        output_step_m: 0.1,
        record_contacts: false,
        ..Default::default()
    };
    let settings = DynamicsSettings::new(5.0, 0.3);
    let crossings = |axle: &str| {
        let model = lone_wheelset(&temp_dir(axle), &wheel, axle);
        let contacts = vehicle_contacts(
            &model,
            &Rails::standard(),
            Default::default(),
            &mut TableCache::new(),
        )
        .unwrap();
        let result = run(&model, &contacts, &track, &settings, &options).unwrap();
        let history = lateral_history(&result, 0);
        (zero_crossings(&history).len(), history.last().unwrap().1)
    };
    let (solid, _) = crossings("solid");
    let (independent, end) = crossings("independent");
    eprintln!(
        "zero crossings in 80 m: solid {solid}, independent {independent} (ends at {:.3} mm)",
        end * 1e3
    );
    assert!(
        solid >= 4,
        "the solid wheelset should oscillate: {solid} crossings"
    );
    assert_eq!(independent, 0);
}

/// A traction torque on one wheelset (seed 003 §2) is carried by its longitudinal creep
/// forces: the spin balance makes Σ r F_x = T at every instant, so on straight track
/// Σ F_x = T/r with r the contact's rolling radius (459.8 mm for the centred S1002 on UIC60,
/// against the 460 mm nominal: 0.05 %). Tolerance 0.5 %. The wheelsets without torque carry
/// only what their zero torque balance leaves when their two tread points roll on slightly
/// different radii (Σ F_x = −Σ (rᵢ − r̄) Fᵢ / r̄, a few N): below 10 N, 0.05 % of the traction.
#[test]
fn traction_torque_is_carried_by_the_creep_forces() {
    let text = std::fs::read_to_string(crate_path("fleets/vehicles/manchester.toml"))
        .unwrap()
        .replacen(
            "axle = \"solid\"",
            "axle = \"solid\"\ntraction_torque_knm = 10.0",
            1,
        );
    let model =
        VehicleModel::from_toml_str(&text, &crate_path("fleets/vehicles/manchester.toml")).unwrap();
    assert!((model.wheelsets[0].traction_torque_nm - 1e4).abs() < 1e-9);
    let contacts = vehicle_contacts(
        &model,
        &Rails::standard(),
        Default::default(),
        &mut TableCache::new(),
    )
    .unwrap();
    let track = straight_track(&model, 50.0).unwrap();
    let options = RunOptions {
        output_step_m: 5.0,
        ..Default::default()
    };
    let result = run(
        &model,
        &contacts,
        &track,
        &DynamicsSettings::new(20.0, 0.3),
        &options,
    )
    .unwrap();
    let last = result.contacts.last().unwrap().distance_m;
    let force = |w: usize| -> f64 {
        result
            .contacts
            .iter()
            .filter(|r| r.distance_m == last && r.wheelset == w)
            .map(|r| r.forces.fx)
            .sum()
    };
    let expected = 1e4 / 0.46;
    eprintln!(
        "ΣF_x of the driven wheelset {:.1} N, T/r0 {expected:.1} N",
        force(0)
    );
    assert!((force(0) / expected - 1.0).abs() < 0.005);
    for w in 1..4 {
        assert!(force(w).abs() < 10.0, "wheelset {w}: {}", force(w));
    }
}

/// Lateral track flexibility (a rail mass on a spring and damper under each wheel, seed 001
/// Fig. 4-1): in steady curving each rail sits where its spring carries the wheel's lateral
/// force, y_r = −F_Y/k. Newton solves the rails with the vehicle to 1e-8 of the weight (≈ 4 mN
/// against forces of kN), so the balance holds to 1e-6 relative; tolerance 1e-4.
#[test]
fn flexible_rails_carry_the_lateral_wheel_forces() {
    use railwear::vehicle::system::Layout;
    use railwear::vehicle::TrackFlexibility;
    let (model, contacts) = manchester();
    let mut settings = DynamicsSettings::new(40.0, 0.3);
    settings.track_flexibility = Some(TrackFlexibility::default());
    let case = CurvingCase {
        radius_m: 600.0,
        cant_m: 0.1,
        speed_mps: 40.0,
    };
    let s = steady_curving(&model, &contacts, &case, &settings).unwrap();
    let start = Layout::new(&model, true).rail_start.unwrap();
    let k = TrackFlexibility::default().stiffness_mn_per_m * 1e6;
    for (w, ws) in s.wheelsets.iter().enumerate() {
        for (side, wheel) in ws.wheels.iter().enumerate() {
            // Y positive outwards = −y for this left curve; the wheel's force on the rail is −F_Y.
            let rail_force = -wheel.y_n;
            let y_r = s.positions[start + 2 * w + side];
            assert!(
                (k * y_r - rail_force).abs() < 1e-4 * wheel.y_n.abs().max(1e3),
                "ws {w} side {side}: k y {} vs {}",
                k * y_r,
                rail_force
            );
        }
    }
    let outer = s.positions[start + 1];
    eprintln!(
        "leading outer rail displaced {:.3} mm under Y = {:.1} kN",
        outer * 1e3,
        s.wheelsets[0].wheels[1].y_n / 1e3
    );
    assert!(outer < 0.0, "the outer (right) rail is pushed outwards");
}

/// Lateral force on a heavy lone S1002 wheelset (10 t: 49 kN per wheel) on new UIC60 1:40 at
/// lateral shift `y` (m) and zero yaw, and the left wheel's vertical load, from one
/// evaluation of the equations of motion (mass × lateral acceleration).
struct ForceProbe {
    model: VehicleModel,
    contacts: VehicleContacts,
    track: TrackTable,
}

impl ForceProbe {
    fn new() -> Self {
        let model = wheelset_model(&temp_dir("continuity"), "solid", 10_000.0);
        let contacts = standard_contacts(&model);
        Self {
            model,
            contacts,
            track: straight(100.0),
        }
    }

    fn forces(&self, y: f64) -> [f64; 2] {
        let settings = DynamicsSettings::new(20.0, 0.3);
        let mut system =
            VehicleSystem::new(&self.model, &self.contacts, &self.track, settings, 50.0).unwrap();
        let n = system.layout.positions;
        let mut state = DVector::zeros(2 * n);
        state[system.layout.body_start[0]] = y;
        let mut rate = DVector::zeros(2 * n);
        system.evaluate(0.0, &state, &mut rate).unwrap();
        let wheels = &system.wheelsets()[0].wheels;
        [wheels[0].force[1] + wheels[1].force[1], wheels[0].force[2]]
    }
}

/// The contact forces are continuous in the wheelset's shift (what Newton's method on the
/// steady-curving equilibrium needs): scanned in 1 µm steps over ±7 mm (tread, two-point and
/// flange contact on both wheels), the largest change of each step is bisected down to
/// ≈ 1 nm. A continuous force with a stiffness below 1e10 N/m — ten times the stiffest Hertz
/// contact here, a flange at up to 100 kN with an approach of 0.15 mm, 1.5 N/δ ≈ 1e9 N/m —
/// changes by less than 10 N over 1 nm; a change of the contact point set without a blend
/// keeps its full size (kN) at any scale. Tolerance 20 N.
#[test]
fn contact_forces_are_continuous_in_the_shift() {
    let probe = ForceProbe::new();
    let step = 1e-6;
    let ys: Vec<f64> = (-7000..=7000).map(|k| k as f64 * step).collect();
    let forces: Vec<[f64; 2]> = ys.iter().map(|&y| probe.forces(y)).collect();
    for component in 0..2 {
        let mut changes: Vec<(f64, usize)> = forces
            .windows(2)
            .enumerate()
            .map(|(i, w)| ((w[1][component] - w[0][component]).abs(), i))
            .collect();
        changes.sort_by(|a, b| b.0.total_cmp(&a.0));
        for &(_, i) in changes.iter().take(20) {
            let (mut a, mut b) = (ys[i], ys[i + 1]);
            let (mut fa, mut fb) = (forces[i][component], forces[i + 1][component]);
            for _ in 0..10 {
                let m = 0.5 * (a + b);
                let fm = probe.forces(m)[component];
                if (fm - fa).abs() > (fb - fm).abs() {
                    (b, fb) = (m, fm);
                } else {
                    (a, fa) = (m, fm);
                }
            }
            assert!(
                (fb - fa).abs() < 20.0,
                "component {component}: {:.1} N over {:.2e} m at y = {:.6} mm",
                fb - fa,
                b - a,
                a * 1e3
            );
        }
    }
}

/// Steady curving on the cases that stalled before the continuous contact forces and the
/// settling fallback (issue 15): the Manchester coach on R 300 m at 90 km/h and on R 600 m at
/// 30 km/h with 150 mm cant (cant excess), the A32 on R 2000 m, the Sirio on R 150 m at 60 and
/// 90 km/h and on R 2105 m at 47.5 km/h (the wide curve of the default forecast where its
/// independently rotating wheelsets stalled against the wrong flanges). Each must converge:
/// the generalised-force residual below 1e-4 of the weight (the issue's 0.01 %; Newton's own
/// tolerance is 1e-8). Independently of the residual, the wheels' lateral forces must carry
/// the bodies' in-plane forces Σ m (V²κ cos β − g sin β) to 0.01 % of the weight plus the
/// scalar-sum error of bodies whose frames differ in direction by up to L/R (≈ 0.1 rad for
/// the 36 m Sirio on R 150 m: cos 0.1 = 0.995, i.e. 0.5 % of the in-plane force).
#[test]
fn steady_curving_converges_on_the_hard_cases() {
    let cases = [
        ("manchester", 300.0, 0.0, 90.0),
        ("manchester", 600.0, 0.150, 30.0),
        ("a32", 2000.0, 0.0, 70.0),
        ("sirio", 150.0, 0.0, 60.0),
        ("sirio", 150.0, 0.0, 90.0),
        ("sirio", 2105.0, 0.0, 47.5),
    ];
    for (vehicle, radius_m, cant_m, speed_kmh) in cases {
        let model =
            VehicleModel::load(&crate_path(&format!("fleets/vehicles/{vehicle}.toml"))).unwrap();
        let contacts = standard_contacts(&model);
        let case = CurvingCase {
            radius_m,
            cant_m,
            speed_mps: speed_kmh / 3.6,
        };
        let settings = DynamicsSettings::new(case.speed_mps, 0.3);
        let s = steady_curving(&model, &contacts, &case, &settings)
            .unwrap_or_else(|e| panic!("{vehicle} R {radius_m} m at {speed_kmh} km/h: {e}"));
        let weight = model.total_mass_kg() * 9.80665;
        let imbalance = (s.wheel_lateral_n - s.body_centripetal_n).abs();
        eprintln!(
            "{vehicle} R {radius_m} m {speed_kmh} km/h: {:?}, residual {:.1e} W, lateral \
             imbalance {:.2e} W (in-plane force {:.2e} W)",
            s.stage,
            s.residual,
            imbalance / weight,
            s.body_centripetal_n.abs() / weight
        );
        assert!(s.residual < 1e-4);
        let frames = (model.extent_m().1 - model.extent_m().0) / radius_m;
        let bound = 1e-4 * weight + (1.0 - frames.cos()) * s.body_centripetal_n.abs();
        assert!(imbalance <= bound, "imbalance {imbalance} N > {bound} N");
    }
}

/// A run over its step budget stops with `StepBudget`, naming the budget and how far it got:
/// the step is at most half a metre of travel (`vehicle::run::step_control`), so 50 steps
/// cover at most 25 m of the 300 m straight that the unbounded run needs more steps for.
#[test]
fn a_run_over_its_step_budget_stops_with_a_named_error() {
    use railwear::vehicle::DynamicsError;
    let (model, contacts) = manchester();
    let track = straight_track(&model, 300.0).unwrap();
    let settings = DynamicsSettings::new(30.0, 0.3);
    let options = |max_steps| RunOptions {
        output_step_m: 1.0,
        record_contacts: false,
        max_steps,
        ..Default::default()
    };
    let full = run(&model, &contacts, &track, &settings, &options(None)).unwrap();
    assert!(
        full.stats.accepted_steps > 50,
        "{}",
        full.stats.accepted_steps
    );
    match run(&model, &contacts, &track, &settings, &options(Some(50))) {
        Err(DynamicsError::StepBudget { steps, distance_m }) => {
            assert_eq!(steps, 50);
            assert!(
                distance_m > 0.0 && distance_m <= 25.0 + 1e-9,
                "{distance_m}"
            );
        }
        other => panic!("expected the step budget, got {:?}", other.map(|r| r.stats)),
    }
}
