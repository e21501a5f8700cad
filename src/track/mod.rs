//! Track: section geometry (straight, clothoid transition, arc; cant and its ramps, gauge
//! widening, rail inclination) and track irregularities (PSD models, realisations by spectral
//! representation, measured files, Welch PSD estimates).
//!
//! Stages, one file each:
//!
//! * [`element`] — section files (TOML, units in the keys) and their validation;
//! * [`geometry`] — [`Section`]: curvature, cant, derivatives, heading, plan position by s;
//! * [`psd`] — [`IrregularityModel`] (FRA 1–6, German/B176 low/high, SNCF) and the PSD
//!   convention (one-sided, rad/m) stated once for the crate;
//! * [`realisation`] — [`IrregularityGenerator`]: reproducible realisations on rustfft;
//! * [`measured`] — measured irregularity CSV files;
//! * [`welch`] — Welch PSD estimates.
//!
//! SI inside (m, rad, 1/m); files in mm and m with the unit in the key. Track frame of
//! DESIGN.md: x along the track, y to the left, z up. Randomness enters only through the
//! caller's RNG ([`irregularity_rng`] derives it from (seed, section id, realisation index)).
//!
//! # File formats (TOML, `deny_unknown_fields`)
//!
//! A section ([`SectionSpec`]; every key but `length_m`, `radius_m` optional):
//!
//! ```toml
//! name = "curve 12"
//! nominal_gauge_mm = 1435.0        # default 1435
//! rail_inclination_one_in = 40.0   # default 1:40
//! [[element]]
//! kind = "straight"
//! length_m = 100.0
//! [[element]]
//! kind = "transition"              # states from the neighbours unless given:
//! length_m = 90.0                  # radius_start_m, radius_end_m (inf = straight),
//! [[element]]                      # cant_start_mm, cant_end_mm
//! kind = "arc"
//! length_m = 250.0
//! radius_m = -300.0                # < 0: right curve
//! cant_mm = 120.0                  # raise of the outer rail
//! gauge_widening_mm = 10.0
//! ```
//!
//! An irregularity set-up ([`IrregularitySpec`]):
//!
//! ```toml
//! wavelength_min_m = 3.0           # defaults 3 and 150 m
//! wavelength_max_m = 150.0
//! step_m = 0.25                    # default 0.25 m
//! published_sides = "one"          # or "two" (see psd)
//! [spectrum]
//! model = "fra"                    # "fra" (class 1–6), "german" / "b176" (level),
//!                                  # "sncf" (quality)
//! class = 4                        # optional overrides: a_a_cm2_rad_per_m,
//!                                  # omega_s_rad_per_m, …
//! ```

pub mod element;
pub mod error;
pub mod geometry;
pub mod measured;
pub mod psd;
pub mod realisation;
pub mod welch;

pub use element::{
    ElementSpec, SectionSpec, MAX_CANT_MM, MAX_ELEMENT_LENGTH_M, MAX_ELEMENT_TURNS,
    MAX_GAUGE_WIDENING_MM, MIN_RADIUS_M,
};
pub use error::{
    IrregularityError, MeasuredFileError, OutOfSection, SectionError, SectionFileError, WelchError,
};
pub use geometry::{Element, ElementKind, Section, TrackPoint};
pub use measured::{load_irregularity_csv, parse_irregularity_csv, write_irregularity_csv};
pub use psd::{Channel, ChannelPsd, IrregularityModel, PublishedSides};
pub use realisation::{
    irregularity_rng, Irregularities, IrregularityGenerator, IrregularitySpec, RailOffsets,
    WavelengthBand,
};
pub use welch::{welch_psd, PsdEstimate, WelchEstimator};
