//! `railwear contact …`: the wheel–rail contact of a wheelset scanned over lateral shifts, a
//! single patch's tangential solution, and plots of both.
//!
//! Units on the command line and in the output are in the flag/column names (mm, N, MPa, rad,
//! 1/m); the library works in SI. Profile coordinates are reported in each input file's own
//! coordinates (mm).

use std::path::{Path, PathBuf};

use anyhow::anyhow;
use clap::{Args, Subcommand, ValueEnum};
use nalgebra::Vector2;
use serde_json::json;

use super::CliError;
use crate::contact::{
    hertz_load_sharing, normal_contact, solve_tangential, ContactError, ContactGeometry, Creepage,
    FastripOptions, FastsimOptions, GeometryOptions, GeometryParams, LocalSolution, Material,
    NormalModel, PatchProblem, PolachParams, Side, TangentialForces, TangentialModel,
    TractionBound, WheelsetContact,
};
use crate::profile::io::{read_profile, ReadOptions, ReadProfile};
use crate::profile::standard::RailInclination;
use crate::profile::{Profile, ProfileKind, MM};
use crate::report::contact_plot::{plot_contact, ContactPlot, PatchCell, PatchMap, ScanPoint};

#[derive(Debug, Subcommand)]
pub enum ContactCommand {
    /// Contact points, rolling-radius difference, roll and Hertz patches of a wheelset over a
    /// range of lateral shifts (one row per shift, side and loaded patch). The same wheel and
    /// rail files serve both sides (mirrored). Positive shifts move the wheelset to the left.
    Scan(ScanArgs),
    /// Tangential forces of one contact patch with a chosen creep-force model.
    Patch(PatchArgs),
    /// Plot contact positions on both profiles and Δr against the shift, and the traction map of
    /// one patch (SVG or PNG).
    Plot(PlotArgs),
}

#[derive(Debug, Args)]
pub struct GeometryArgs {
    /// Wheel profile file (railwear CSV, SIMPACK .prw, MiniProf .whl).
    #[arg(long)]
    pub wheel: PathBuf,
    /// Rail profile file (railwear CSV, SIMPACK .prr, MiniProf .ban), as laid in track.
    #[arg(long)]
    pub rail: PathBuf,
    /// Track gauge measured 14 mm below the top of rail, mm.
    #[arg(long, default_value_t = 1435.0, allow_hyphen_values = true)]
    pub gauge_mm: f64,
    /// Rail inclination (1/40, 1/20 or 0). Rail files hold the rail as laid in track (the
    /// inclination is already in the points), so it is recorded, not applied — unless
    /// --rail-upright says the file is in the rail's own upright frame.
    #[arg(long, default_value = "1/40")]
    pub inclination: String,
    /// The rail file is upright (e.g. a rail-referenced measurement): tilt it by --inclination
    /// towards the track centre, about its origin.
    #[arg(long)]
    pub rail_upright: bool,
    /// Wheel flange-back (back-to-back) spacing, mm.
    #[arg(long, default_value_t = 1360.0, allow_hyphen_values = true)]
    pub flange_back_mm: f64,
    /// Rolling radius at the tread datum, mm.
    #[arg(long, default_value_t = 460.0, allow_hyphen_values = true)]
    pub r0_mm: f64,
    /// Wheelset yaw angle, rad (positive turns the nose to the left).
    #[arg(long, default_value_t = 0.0, allow_hyphen_values = true)]
    pub yaw_rad: f64,
}

#[derive(Debug, Args)]
pub struct ShiftArgs {
    /// First lateral shift of the wheelset, mm (positive to the left).
    #[arg(long, allow_hyphen_values = true)]
    pub y_from_mm: f64,
    /// Last lateral shift, mm.
    #[arg(long, allow_hyphen_values = true)]
    pub y_to_mm: f64,
    /// Step between shifts, mm (> 0).
    #[arg(long, allow_hyphen_values = true)]
    pub y_step_mm: f64,
}

#[derive(Debug, Clone, Copy, ValueEnum, PartialEq, Eq)]
pub enum NormalArg {
    /// Hertz, or Kik–Piotrowski on a wheel whose contact has no Hertzian solution (conformal).
    Auto,
    Hertz,
    /// Kik–Piotrowski semi-Hertzian (a, b of the equivalent ellipse).
    Kp,
}

#[derive(Debug, Args)]
pub struct ScanArgs {
    #[command(flatten)]
    pub geometry: GeometryArgs,
    #[command(flatten)]
    pub shifts: ShiftArgs,
    /// Vertical load per wheel, N.
    #[arg(long, default_value_t = 10_000.0, allow_hyphen_values = true)]
    pub load_n: f64,
    /// Normal contact model.
    #[arg(long, value_enum, default_value_t = NormalArg::Auto)]
    pub normal: NormalArg,
    /// Write CSV (with a header) instead of an aligned table.
    #[arg(long)]
    pub csv: bool,
}

#[derive(Debug, Clone, Copy, ValueEnum, PartialEq, Eq)]
pub enum ModelArg {
    Fastsim,
    Fastrip,
    Polach,
    Linear,
    She,
}

#[derive(Debug, Clone, Copy, ValueEnum, PartialEq, Eq)]
pub enum BoundArg {
    Parabolic,
    Elliptic,
}

#[derive(Debug, Args)]
pub struct PatchArgs {
    /// Semi-axis in the rolling direction, mm.
    #[arg(long, allow_hyphen_values = true)]
    pub a_mm: f64,
    /// Lateral semi-axis, mm.
    #[arg(long, allow_hyphen_values = true)]
    pub b_mm: f64,
    /// Normal force, N.
    #[arg(long, allow_hyphen_values = true)]
    pub fn_n: f64,
    /// Longitudinal creepage ξ (−).
    #[arg(long, allow_hyphen_values = true)]
    pub creep_long: f64,
    /// Lateral creepage η (−).
    #[arg(long, allow_hyphen_values = true)]
    pub creep_lat: f64,
    /// Spin creepage φ, 1/m.
    #[arg(long, allow_hyphen_values = true)]
    pub spin_per_m: f64,
    /// Coefficient of friction μ (> 0).
    #[arg(long, allow_hyphen_values = true)]
    pub mu: f64,
    /// Poisson ratio.
    #[arg(long, default_value_t = 0.28, allow_hyphen_values = true)]
    pub nu: f64,
    /// Shear modulus, GPa.
    #[arg(long, default_value_t = 82.0, allow_hyphen_values = true)]
    pub g_gpa: f64,
    /// Creep-force model.
    #[arg(long, value_enum)]
    pub model: ModelArg,
    /// Grid of FASTSIM/FaStrip: NXxNY (cells along the rolling direction × strips).
    #[arg(long, default_value = "20x20")]
    pub grid: String,
    /// FASTSIM traction bound.
    #[arg(long, value_enum, default_value_t = BoundArg::Parabolic)]
    pub bound: BoundArg,
    /// Print one JSON object instead of text.
    #[arg(long)]
    pub json: bool,
}

#[derive(Debug, Args)]
pub struct PlotArgs {
    #[command(flatten)]
    pub geometry: GeometryArgs,
    #[command(flatten)]
    pub shifts: ShiftArgs,
    /// Shift at which the traction map is drawn (left wheel, most loaded patch), mm.
    #[arg(long, default_value_t = 0.0, allow_hyphen_values = true)]
    pub patch_y_mm: f64,
    /// Vertical load per wheel, N.
    #[arg(long, default_value_t = 10_000.0, allow_hyphen_values = true)]
    pub load_n: f64,
    /// Creepages of the traction map: longitudinal ξ, lateral η, spin (1/m).
    #[arg(long, default_value_t = 1e-3, allow_hyphen_values = true)]
    pub creep_long: f64,
    #[arg(long, default_value_t = 0.0, allow_hyphen_values = true)]
    pub creep_lat: f64,
    #[arg(long, default_value_t = 0.0, allow_hyphen_values = true)]
    pub spin_per_m: f64,
    /// Coefficient of friction of the traction map.
    #[arg(long, default_value_t = 0.3, allow_hyphen_values = true)]
    pub mu: f64,
    /// Local model of the traction map.
    #[arg(long, value_enum, default_value_t = LocalModelArg::Fastsim)]
    pub model: LocalModelArg,
    /// Grid of the traction map, NXxNY.
    #[arg(long, default_value = "20x20")]
    pub grid: String,
    /// Output plot, .svg or .png.
    #[arg(short, long)]
    pub output: PathBuf,
}

#[derive(Debug, Clone, Copy, ValueEnum, PartialEq, Eq)]
pub enum LocalModelArg {
    Fastsim,
    Fastrip,
}

fn parse_inclination(text: &str) -> Result<RailInclination, CliError> {
    RailInclination::parse(text).ok_or_else(|| {
        user(format!(
            "--inclination must be 1/40, 1/20 or 0, got {text:?}"
        ))
    })
}

fn parse_grid(text: &str) -> Result<(usize, usize), CliError> {
    let bad = || {
        user(format!(
            "--grid must be NXxNY with whole numbers, e.g. 20x20, got {text:?}"
        ))
    };
    let (nx, ny) = text.split_once(['x', 'X']).ok_or_else(bad)?;
    let nx: usize = nx.trim().parse().map_err(|_| bad())?;
    let ny: usize = ny.trim().parse().map_err(|_| bad())?;
    if nx == 0 || ny == 0 {
        return Err(user(format!(
            "--grid {text:?} has no cells: NX and NY must be at least 1"
        )));
    }
    if nx * ny > crate::contact::fastsim::MAX_GRID_CELLS {
        return Err(user(format!(
            "--grid {text:?} has {} cells; at most {}",
            nx * ny,
            crate::contact::fastsim::MAX_GRID_CELLS
        )));
    }
    Ok((nx, ny))
}

pub fn run(cmd: ContactCommand) -> Result<(), CliError> {
    match cmd {
        ContactCommand::Scan(a) => scan(&a),
        ContactCommand::Patch(a) => patch(&a),
        ContactCommand::Plot(a) => plot(&a),
    }
}

fn user(message: String) -> CliError {
    CliError::User(anyhow!(message))
}

/// The profiles as read (kept for mapping back to file coordinates) and the geometry.
struct Setup {
    wheel: ReadProfile,
    rail: ReadProfile,
    geometry: ContactGeometry,
}

fn read_kind(path: &Path, kind: ProfileKind, flag: &str) -> Result<ReadProfile, CliError> {
    let options = ReadOptions {
        kind: Some(kind),
        ..ReadOptions::default()
    };
    let read =
        read_profile(path, options).map_err(|e| user(format!("{flag} {}: {e}", path.display())))?;
    if !read.report.is_clean() || !read.report.notes.is_empty() {
        eprintln!("note: {}: {}", path.display(), read.report);
    }
    Ok(read)
}

fn check_positive(flag: &str, value: f64) -> Result<f64, CliError> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(user(format!(
            "{flag} must be a positive number, got {value}"
        )))
    }
}

fn setup(g: &GeometryArgs) -> Result<Setup, CliError> {
    let gauge = check_positive("--gauge-mm", g.gauge_mm)? * MM;
    let flange_back = check_positive("--flange-back-mm", g.flange_back_mm)? * MM;
    let r0 = check_positive("--r0-mm", g.r0_mm)? * MM;
    if !g.yaw_rad.is_finite() || g.yaw_rad.abs() > 0.2 {
        return Err(user(format!(
            "--yaw-rad must lie in [−0.2, 0.2] rad, got {}",
            g.yaw_rad
        )));
    }
    let wheel = read_kind(&g.wheel, ProfileKind::Wheel, "--wheel")?;
    let rail = read_kind(&g.rail, ProfileKind::Rail, "--rail")?;
    let inclination = parse_inclination(&g.inclination)?;
    let rail_profile: Profile = if g.rail_upright {
        rail.profile
            .rotated(inclination.angle_rad(), Vector2::zeros())
    } else {
        rail.profile.clone()
    };
    let params = GeometryParams {
        gauge_m: gauge,
        gauge_depth_m: 0.014,
        flange_back_m: flange_back,
        nominal_radius_m: r0,
        rail_inclination: inclination,
    };
    let geometry = ContactGeometry::symmetric(
        &wheel.profile,
        &rail_profile,
        params,
        g.yaw_rad,
        GeometryOptions::default(),
    )
    .map_err(|e| {
        user(format!(
            "--wheel {} / --rail {}: {e}",
            g.wheel.display(),
            g.rail.display()
        ))
    })?;
    Ok(Setup {
        wheel,
        rail,
        geometry,
    })
}

/// The shifts A, A+S, …, ≤ B (m).
fn shifts(s: &ShiftArgs) -> Result<Vec<f64>, CliError> {
    for (flag, v) in [("--y-from-mm", s.y_from_mm), ("--y-to-mm", s.y_to_mm)] {
        if !v.is_finite() {
            return Err(user(format!("{flag} must be a number, got {v}")));
        }
    }
    let step = check_positive("--y-step-mm", s.y_step_mm)?;
    if s.y_to_mm < s.y_from_mm {
        return Err(user(format!(
            "--y-to-mm ({}) must not be below --y-from-mm ({})",
            s.y_to_mm, s.y_from_mm
        )));
    }
    let count = ((s.y_to_mm - s.y_from_mm) / step + 1e-9).floor() as usize + 1;
    if count > 100_000 {
        return Err(user(format!(
            "--y-step-mm {step} gives {count} shifts; at most 100000"
        )));
    }
    Ok((0..count)
        .map(|k| (s.y_from_mm + step * k as f64) * MM)
        .collect())
}

/// One output row of the scan.
struct ScanRow {
    y_ws_mm: f64,
    side: Side,
    patch: usize,
    y_rail_mm: f64,
    z_rail_mm: f64,
    y_wheel_mm: f64,
    contact_angle: f64,
    rolling_radius_mm: f64,
    delta_r_mm: f64,
    roll: f64,
    a_mm: f64,
    b_mm: f64,
    p0_mpa: f64,
    fn_n: f64,
}

const SCAN_COLUMNS: [&str; 14] = [
    "y_ws_mm",
    "side",
    "patch",
    "y_rail_mm",
    "z_rail_mm",
    "y_wheel_mm",
    "contact_angle_rad",
    "rolling_radius_mm",
    "delta_r_mm",
    "roll_rad",
    "a_mm",
    "b_mm",
    "p0_mpa",
    "fn_n",
];

fn scan(a: &ScanArgs) -> Result<(), CliError> {
    let load = check_positive("--load-n", a.load_n)?;
    let ys = shifts(&a.shifts)?;
    let s = setup(&a.geometry)?;
    let material = Material::default();
    let mut rows = Vec::new();
    let mut roll = 0.0;
    for &y in &ys {
        let contact = s
            .geometry
            .solve(y, roll)
            .map_err(|e| user(format!("at y = {:.4} mm: {e}", y / MM)))?;
        roll = contact.roll;
        for side in Side::BOTH {
            rows.extend(scan_side(&s, &contact, side, load, &material, a.normal)?);
        }
    }
    print_scan(&rows, a.csv);
    Ok(())
}

fn scan_side(
    s: &Setup,
    contact: &WheelsetContact,
    side: Side,
    load: f64,
    material: &Material,
    normal: NormalArg,
) -> Result<Vec<ScanRow>, CliError> {
    let at = |e: ContactError| {
        user(format!(
            "at y = {:.4} mm, {side} wheel: {e}",
            contact.shift / MM
        ))
    };
    let patches = match normal {
        NormalArg::Hertz => normal_contact(
            &NormalModel::Hertz,
            &s.geometry,
            contact,
            side,
            load,
            material,
        )
        .map_err(at)?,
        NormalArg::Kp => normal_contact(
            &NormalModel::KikPiotrowski(Default::default()),
            &s.geometry,
            contact,
            side,
            load,
            material,
        )
        .map_err(at)?,
        NormalArg::Auto => match hertz_load_sharing(contact.side(side), load, material) {
            Err(ContactError::NonHertzian { .. }) => {
                eprintln!(
                    "note: y = {:.4} mm, {side} wheel: conformal contact, no Hertzian solution; \
                        used Kik–Piotrowski",
                    contact.shift / MM
                );
                normal_contact(
                    &NormalModel::KikPiotrowski(Default::default()),
                    &s.geometry,
                    contact,
                    side,
                    load,
                    material,
                )
                .map_err(at)?
            }
            _ => normal_contact(
                &NormalModel::Hertz,
                &s.geometry,
                contact,
                side,
                load,
                material,
            )
            .map_err(at)?,
        },
    };
    let points = contact.side(side).points();
    Ok(patches
        .iter()
        .map(|p| {
            let pt = &points[p.point];
            let (y_rail_mm, z_rail_mm) = s.rail.to_file_mm(Vector2::new(pt.rail_y, pt.rail_z));
            let (y_wheel_mm, _) = s.wheel.to_file_mm(Vector2::new(pt.wheel_y, pt.wheel_z));
            ScanRow {
                y_ws_mm: contact.shift / MM,
                side,
                patch: p.point,
                y_rail_mm,
                z_rail_mm,
                y_wheel_mm,
                contact_angle: pt.contact_angle,
                rolling_radius_mm: pt.rolling_radius / MM,
                delta_r_mm: contact.delta_r / MM,
                roll: contact.roll,
                a_mm: p.a / MM,
                b_mm: p.b / MM,
                p0_mpa: p.p0 / 1e6,
                fn_n: p.normal_force,
            }
        })
        .collect())
}

fn row_fields(r: &ScanRow) -> [String; 14] {
    [
        format!("{:.4}", r.y_ws_mm),
        r.side.to_string(),
        r.patch.to_string(),
        format!("{:.4}", r.y_rail_mm),
        format!("{:.4}", r.z_rail_mm),
        format!("{:.4}", r.y_wheel_mm),
        format!("{:.6}", r.contact_angle),
        format!("{:.4}", r.rolling_radius_mm),
        format!("{:.5}", r.delta_r_mm),
        format!("{:.6e}", r.roll),
        format!("{:.4}", r.a_mm),
        format!("{:.4}", r.b_mm),
        format!("{:.2}", r.p0_mpa),
        format!("{:.1}", r.fn_n),
    ]
}

fn print_scan(rows: &[ScanRow], csv: bool) {
    let fields: Vec<[String; 14]> = rows.iter().map(row_fields).collect();
    if csv {
        println!("{}", SCAN_COLUMNS.join(","));
        for f in &fields {
            println!("{}", f.join(","));
        }
        return;
    }
    let mut widths = SCAN_COLUMNS.map(str::len);
    for f in &fields {
        for (w, v) in widths.iter_mut().zip(f) {
            *w = (*w).max(v.len());
        }
    }
    let line = |cells: &[String]| {
        cells
            .iter()
            .zip(&widths)
            .map(|(c, w)| format!("{c:>w$}"))
            .collect::<Vec<_>>()
            .join("  ")
    };
    println!("{}", line(&SCAN_COLUMNS.map(String::from)));
    for f in &fields {
        println!("{}", line(f));
    }
}

fn patch_problem(a: &PatchArgs) -> Result<PatchProblem, CliError> {
    let a_m = check_positive("--a-mm", a.a_mm)? * MM;
    let b_m = check_positive("--b-mm", a.b_mm)? * MM;
    let normal_force = check_positive("--fn-n", a.fn_n)?;
    let friction = check_positive("--mu", a.mu)?;
    let g = check_positive("--g-gpa", a.g_gpa)? * 1e9;
    if !(0.0..=0.5).contains(&a.nu) {
        return Err(user(format!("--nu must lie in [0, 0.5], got {}", a.nu)));
    }
    for (flag, v) in [
        ("--creep-long", a.creep_long),
        ("--creep-lat", a.creep_lat),
        ("--spin-per-m", a.spin_per_m),
    ] {
        if !v.is_finite() {
            return Err(user(format!("{flag} must be a number, got {v}")));
        }
    }
    Ok(PatchProblem {
        a: a_m,
        b: b_m,
        normal_force,
        creepage: Creepage {
            longitudinal: a.creep_long,
            lateral: a.creep_lat,
            spin: a.spin_per_m,
        },
        friction,
        material: Material::new(g, a.nu).map_err(|e| user(format!("--g-gpa/--nu: {e}")))?,
        // Powers per unit rolling speed.
        rolling_speed: 1.0,
    })
}

fn tangential_model(model: ModelArg, grid: (usize, usize), bound: BoundArg) -> TangentialModel {
    let (nx, ny) = grid;
    match model {
        ModelArg::Fastsim => TangentialModel::Fastsim(FastsimOptions {
            nx,
            ny,
            bound: match bound {
                BoundArg::Parabolic => TractionBound::Parabolic,
                BoundArg::Elliptic => TractionBound::Elliptic,
            },
        }),
        ModelArg::Fastrip => TangentialModel::Fastrip(FastripOptions { nx, ny }),
        ModelArg::Polach => TangentialModel::Polach(PolachParams::default()),
        ModelArg::Linear => TangentialModel::Linear,
        ModelArg::She => TangentialModel::ShenHedrickElkins,
    }
}

fn patch(a: &PatchArgs) -> Result<(), CliError> {
    let problem = patch_problem(a)?;
    let model = tangential_model(a.model, parse_grid(&a.grid)?, a.bound);
    let mut local = LocalSolution::new();
    let f = solve_tangential(&model, &problem, &mut local)
        .map_err(|e| user(format!("--model {:?}: {e}", a.model)))?;
    print_forces(&f, a.json);
    Ok(())
}

fn print_forces(f: &TangentialForces, json: bool) {
    let values = [
        ("fx_n", f.fx),
        ("fy_n", f.fy),
        ("mz_nm", f.mz),
        ("slip_area_fraction", f.slip_area_fraction),
        ("friction_power_per_speed_n", f.friction_power_per_speed),
    ];
    if json {
        let map: serde_json::Map<String, serde_json::Value> = values
            .iter()
            .map(|(k, v)| (k.to_string(), json!(v)))
            .collect();
        println!("{}", serde_json::Value::Object(map));
    } else {
        for (k, v) in values {
            println!("{k} {v:.6}");
        }
    }
}

fn plot(a: &PlotArgs) -> Result<(), CliError> {
    let load = check_positive("--load-n", a.load_n)?;
    let friction = check_positive("--mu", a.mu)?;
    let ys = shifts(&a.shifts)?;
    let s = setup(&a.geometry)?;
    let material = Material::default();
    let mut scan_points = Vec::new();
    let mut delta_r = Vec::new();
    let mut roll = 0.0;
    for &y in &ys {
        let c = s
            .geometry
            .solve(y, roll)
            .map_err(|e| user(format!("at y = {:.4} mm: {e}", y / MM)))?;
        roll = c.roll;
        delta_r.push((y / MM, c.delta_r / MM));
        for side in Side::BOTH {
            for p in c.side(side).points() {
                let (y_rail_mm, _) = s.rail.to_file_mm(Vector2::new(p.rail_y, p.rail_z));
                let (y_wheel_mm, _) = s.wheel.to_file_mm(Vector2::new(p.wheel_y, p.wheel_z));
                scan_points.push(ScanPoint {
                    y_ws_mm: y / MM,
                    side,
                    y_wheel_mm,
                    y_rail_mm,
                    touching: p.separation == 0.0,
                });
            }
        }
    }
    let patch_map = traction_map(a, &s, load, friction, &material)?;
    plot_contact(
        &a.output,
        &ContactPlot {
            scan: scan_points,
            delta_r_mm: delta_r,
            patch: Some(patch_map),
        },
    )?;
    eprintln!("wrote {}", a.output.display());
    Ok(())
}

/// The traction map of the left wheel's most loaded Hertz patch at --patch-y-mm.
fn traction_map(
    a: &PlotArgs,
    s: &Setup,
    load: f64,
    friction: f64,
    material: &Material,
) -> Result<PatchMap, CliError> {
    let y = a.patch_y_mm * MM;
    let c = s
        .geometry
        .solve(y, 0.0)
        .map_err(|e| user(format!("--patch-y-mm {}: {e}", a.patch_y_mm)))?;
    let loads = hertz_load_sharing(c.side(Side::Left), load, material)
        .map_err(|e| user(format!("--patch-y-mm {}: {e}", a.patch_y_mm)))?;
    let hertz = loads
        .patches
        .iter()
        .flatten()
        .max_by(|p, q| p.normal_force.total_cmp(&q.normal_force))
        .ok_or_else(|| user(format!("--patch-y-mm {}: no loaded patch", a.patch_y_mm)))?;
    let problem = PatchProblem {
        a: hertz.a,
        b: hertz.b,
        normal_force: hertz.normal_force,
        creepage: Creepage {
            longitudinal: a.creep_long,
            lateral: a.creep_lat,
            spin: a.spin_per_m,
        },
        friction,
        material: *material,
        rolling_speed: 1.0,
    };
    let (nx, ny) = parse_grid(&a.grid)?;
    let model = match a.model {
        LocalModelArg::Fastsim => TangentialModel::Fastsim(FastsimOptions {
            nx,
            ny,
            bound: TractionBound::Elliptic,
        }),
        LocalModelArg::Fastrip => TangentialModel::Fastrip(FastripOptions { nx, ny }),
    };
    let mut local = LocalSolution::new();
    solve_tangential(&model, &problem, &mut local)
        .map_err(|e| user(format!("traction map: {e}")))?;
    let mut cells = Vec::with_capacity(local.elements.len());
    for (j, strip) in local.strips.iter().enumerate() {
        for i in 0..local.nx {
            let e = local.element(i, j);
            let bound = friction * e.pressure;
            cells.push(PatchCell {
                x_mm: e.x / MM,
                y_mm: strip.y / MM,
                dx_mm: strip.dx / MM,
                dy_mm: strip.dy / MM,
                traction_ratio: if bound > 0.0 {
                    e.traction.norm() / bound
                } else {
                    0.0
                },
                slip: e.state == crate::contact::SlipState::Slip,
            });
        }
    }
    Ok(PatchMap {
        title: format!(
            "left wheel at y = {:.2} mm: a = {:.2} mm, b = {:.2} mm, N = {:.0} N, ξ = {}, η = {}, \
                φ = {} 1/m",
            a.patch_y_mm,
            hertz.a / MM,
            hertz.b / MM,
            hertz.normal_force,
            a.creep_long,
            a.creep_lat,
            a.spin_per_m
        ),
        a_mm: hertz.a / MM,
        b_mm: hertz.b / MM,
        cells,
    })
}
