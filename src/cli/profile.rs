//! `railwear profile …`: generate standard profiles, measure them, plot them.

use std::path::{Path, PathBuf};

use anyhow::{anyhow, Context};
use clap::{Args, Subcommand, ValueEnum};
use serde_json::{json, Map, Value};

use super::CliError;
use crate::profile::clean::WheelOrigin;
use crate::profile::io::{read_profile, write_csv, ReadOptions, ReadProfile};
use crate::profile::measures::{
    radius_loss, rail_wear, top_of_rail, wheel_measures, GAUGE_DEPTH_M,
};
use crate::profile::standard::{a32, bv50, s1002, uic60, RailInclination};
use crate::profile::wear_ops::depth_along_normals;
use crate::profile::ProfilePoint;
use crate::profile::{Profile, ProfileKind, MM};
use crate::report::profile_plot::{plot_profiles, DepthSeries, LabelledProfile};

#[derive(Debug, Subcommand)]
pub enum ProfileCommand {
    /// Generate a standard profile from its definition and write it as railwear CSV (mm,
    /// y to the field side, z up; wheel origin at the tread datum, rail origin at the top):
    /// wheels s1002 and a32 (the A32 tram, seed 001, with stated assumptions), rails uic60
    /// (60E1) and 50e3 (BV50), the rails inclined as --inclination says.
    Generate(GenerateArgs),
    /// Measure a wheel (Sh, Sd, qR; radius loss with --against) or a rail (with --against:
    /// vertical wear at the centreline, side wear 14 mm below the top, 45° gauge-corner wear,
    /// worn area).
    Measure(MeasureArgs),
    /// Plot profiles overlaid (mm, equal scales, legend); with --against also the wear depth
    /// along the reference profile's normal.
    Plot(PlotArgs),
}

#[derive(Debug, Clone, Copy, ValueEnum)]
pub enum StandardProfile {
    /// S1002 wheel (EN 13715 / UIC 510-2).
    S1002,
    /// A32 tram wheel, Stockholm Tvärbanan (seed 001 §3.2.1: 1:40 tread, 1:10 outer section,
    /// 62° flank, 630 mm; flange height 28, thickness 30 mm and the radii assumed).
    A32,
    /// 60E1 (UIC60) rail head (EN 13674-1), inclined as --inclination says.
    Uic60,
    /// 50E3 (BV50) rail head (EN 13674-1), inclined as --inclination says.
    #[value(name = "50e3", alias = "bv50")]
    P50e3,
}

#[derive(Debug, Clone, Copy, ValueEnum, PartialEq, Eq)]
pub enum KindArg {
    Wheel,
    Rail,
}

impl From<KindArg> for ProfileKind {
    fn from(k: KindArg) -> Self {
        match k {
            KindArg::Wheel => ProfileKind::Wheel,
            KindArg::Rail => ProfileKind::Rail,
        }
    }
}

#[derive(Debug, Args)]
pub struct GenerateArgs {
    /// Which standard profile.
    pub which: StandardProfile,
    /// Rail inclination in track: 1/40, 1/20 or 0 (rails only).
    #[arg(long, default_value = "1/40", value_parser = parse_inclination)]
    pub inclination: RailInclination,
    /// Point spacing along the profile, mm.
    #[arg(long, default_value_t = 0.2)]
    pub spacing_mm: f64,
    /// Output CSV file.
    #[arg(short, long)]
    pub output: PathBuf,
}

#[derive(Debug, Args)]
pub struct ReadArgs {
    /// Wheel or rail (default: from the file: extension, SIMPACK type, railwear CSV comment,
    /// or the lateral extent of a bare two-column file).
    #[arg(long)]
    pub kind: Option<KindArg>,
    /// Lateral position of the wheel's inner face in the file's own coordinates, mm (default:
    /// detected — the file origin is taken as the flange back when the flange tip lies within
    /// 40 mm of it, else as the tread datum).
    #[arg(long)]
    pub flange_back_mm: Option<f64>,
}

impl ReadArgs {
    fn options(&self) -> ReadOptions {
        ReadOptions {
            kind: self.kind.map(Into::into),
            wheel_origin: self
                .flange_back_mm
                .map_or(WheelOrigin::Detect, WheelOrigin::InnerFaceAtMm),
        }
    }
}

#[derive(Debug, Args)]
pub struct MeasureArgs {
    /// Profile file (.csv/.txt/.dat two-column mm, SIMPACK .prw/.prr, MiniProf .whl/.ban;
    /// MiniProf's legacy ASCII export, whose first line is `#MINIWHEELPROF`,
    /// `#MINIRAILPROF` or `MINIPROF <version>`, under any of these names).
    pub file: PathBuf,
    #[command(flatten)]
    pub read: ReadArgs,
    /// Reference (new) profile, same kind and frame: enables radius loss and the rail wear
    /// measures.
    #[arg(long)]
    pub against: Option<PathBuf>,
    /// Print one JSON object (keys carry their units) instead of text.
    #[arg(long)]
    pub json: bool,
}

#[derive(Debug, Args)]
pub struct PlotArgs {
    /// Profile files to overlay.
    #[arg(required = true)]
    pub files: Vec<PathBuf>,
    #[command(flatten)]
    pub read: ReadArgs,
    /// Reference profile: drawn too, and the wear depth of each profile against it is
    /// plotted in a second panel.
    #[arg(long)]
    pub against: Option<PathBuf>,
    /// Output plot, .svg or .png.
    #[arg(short, long)]
    pub output: PathBuf,
}

fn parse_inclination(text: &str) -> Result<RailInclination, String> {
    RailInclination::parse(text)
        .ok_or_else(|| format!("inclination must be 1/40, 1/20 or 0, got {text:?}"))
}

pub fn run(cmd: ProfileCommand) -> Result<(), CliError> {
    match cmd {
        ProfileCommand::Generate(a) => generate(&a),
        ProfileCommand::Measure(a) => measure(&a),
        ProfileCommand::Plot(a) => plot(&a),
    }
}

fn generate(a: &GenerateArgs) -> Result<(), CliError> {
    if !(a.spacing_mm > 0.001 && a.spacing_mm <= 5.0) {
        return Err(CliError::User(anyhow!(
            "--spacing-mm must lie in (0.001, 5] mm, got {}",
            a.spacing_mm
        )));
    }
    let spacing = a.spacing_mm * MM;
    let (profile, what) = match a.which {
        StandardProfile::S1002 => (
            s1002(spacing),
            "S1002 wheel (EN 13715), generated from its analytic definition".to_string(),
        ),
        StandardProfile::A32 => (
            a32(spacing),
            "A32 tram wheel (seed 001 §3.2.1: 1:40 tread, 1:10 outer section, 62° flank), \
             generated; Sh 28, Sd 30 mm and the radii assumed (src/profile/standard/a32.rs)"
                .to_string(),
        ),
        StandardProfile::Uic60 => (
            uic60(a.inclination, spacing),
            format!(
                "60E1/UIC60 rail head (EN 13674-1), inclination {}, origin at the highest point",
                a.inclination
            ),
        ),
        StandardProfile::P50e3 => (
            bv50(a.inclination, spacing),
            format!(
                "50E3/BV50 rail head (EN 13674-1 drawing geometry via rohrbecka/EN13674 \
                 P50E3.swift), inclination {}, origin at the highest point",
                a.inclination
            ),
        ),
    };
    let profile =
        profile.map_err(|e| CliError::Internal(anyhow!("generating the profile failed: {e}")))?;
    write_csv(
        &a.output,
        &profile,
        &format!(
            "{what}\ngenerated by railwear {}",
            env!("CARGO_PKG_VERSION")
        ),
    )?;
    eprintln!("wrote {} ({} points)", a.output.display(), profile.len());
    Ok(())
}

fn read(path: &Path, args: &ReadArgs) -> Result<ReadProfile, CliError> {
    let read = read_profile(path, args.options())?;
    if !read.report.is_clean() || !read.report.notes.is_empty() {
        eprintln!("note: {}: {}", path.display(), read.report);
    }
    Ok(read)
}

fn read_reference(path: &Path, kind: ProfileKind, args: &ReadArgs) -> Result<Profile, CliError> {
    let options = ReadOptions {
        kind: Some(kind),
        ..args.options()
    };
    let read = read_profile(path, options)?;
    Ok(read.profile)
}

fn measure(a: &MeasureArgs) -> Result<(), CliError> {
    let profile = read(&a.file, &a.read)?.profile;
    let reference = a
        .against
        .as_deref()
        .map(|r| read_reference(r, profile.kind(), &a.read))
        .transpose()?;
    let mut out = Map::new();
    out.insert("file".into(), json!(a.file.display().to_string()));
    out.insert("kind".into(), json!(profile.kind().to_string()));
    match profile.kind() {
        ProfileKind::Wheel => {
            let m = wheel_measures(&profile).with_context(|| format!("{}", a.file.display()))?;
            out.insert("flange_height_mm".into(), json!(m.flange_height / MM));
            out.insert("flange_thickness_mm".into(), json!(m.flange_thickness / MM));
            out.insert("qr_mm".into(), json!(m.qr / MM));
            if let Some(r) = &reference {
                let loss =
                    radius_loss(&profile, r).with_context(|| format!("{}", a.file.display()))?;
                out.insert("radius_loss_mm".into(), json!(loss / MM));
            }
        }
        ProfileKind::Rail => {
            out.insert("top_of_rail_z_mm".into(), json!(top_of_rail(&profile) / MM));
            out.insert("gauge_depth_mm".into(), json!(GAUGE_DEPTH_M / MM));
            if let Some(r) = &reference {
                let w = rail_wear(&profile, r).with_context(|| format!("{}", a.file.display()))?;
                out.insert("vertical_wear_mm".into(), json!(w.vertical_wear / MM));
                out.insert("side_wear_mm".into(), json!(w.side_wear / MM));
                out.insert("wear_45_mm".into(), json!(w.wear_45 / MM));
                out.insert("worn_area_mm2".into(), json!(w.worn_area / (MM * MM)));
            }
        }
    }
    print_measures(&out, a.json);
    Ok(())
}

fn print_measures(out: &Map<String, Value>, as_json: bool) {
    if as_json {
        println!("{}", Value::Object(out.clone()));
        return;
    }
    for (k, v) in out {
        match v {
            Value::Number(n) => println!("{k:<22} {:>10.3}", n.as_f64().unwrap_or(f64::NAN)),
            other => println!("{k:<22} {}", other.as_str().unwrap_or_default()),
        }
    }
}

fn label_of(path: &Path) -> String {
    path.file_name().map_or_else(
        || path.display().to_string(),
        |n| n.to_string_lossy().into_owned(),
    )
}

fn plot(a: &PlotArgs) -> Result<(), CliError> {
    let mut profiles = Vec::new();
    for f in &a.files {
        profiles.push((label_of(f), read(f, &a.read)?.profile));
    }
    let kind = profiles[0].1.kind();
    if let Some((label, p)) = profiles.iter().find(|(_, p)| p.kind() != kind) {
        return Err(CliError::User(anyhow!(
            "{label} is a {} profile but {} is a {kind}: plot one kind at a time",
            p.kind(),
            profiles[0].0
        )));
    }
    let mut depths = Vec::new();
    if let Some(r) = &a.against {
        let reference = read_reference(r, kind, &a.read)?;
        for (label, p) in &profiles {
            depths.push(DepthSeries {
                label: format!("{label} against {}", label_of(r)),
                points_mm: depth_series(&reference, p),
            });
        }
        profiles.push((format!("{} (reference)", label_of(r)), reference));
    }
    let labelled: Vec<LabelledProfile> = profiles
        .iter()
        .map(|(label, profile)| LabelledProfile {
            label: label.clone(),
            profile,
        })
        .collect();
    plot_profiles(&a.output, &labelled, &depths)?;
    eprintln!("wrote {}", a.output.display());
    Ok(())
}

fn depth_series(reference: &Profile, worn: &Profile) -> Vec<(f64, f64)> {
    reference
        .points()
        .iter()
        .zip(depth_along_normals(reference, worn))
        .filter_map(|(p, d)| d.map(|d| (p.y_m() / MM, d / MM)))
        .collect()
}
