//! Wheel–rail contact: wheelset–track contact geometry and contact tables, normal contact
//! (Hertz, Kik–Piotrowski) and tangential contact (Kalker's linear theory,
//! Shen–Hedrick–Elkins, Polach, FASTSIM, FaStrip), with the local per-element solution the
//! wear laws need.
//!
//! One file per stage:
//!
//! | stage | file |
//! |---|---|
//! | wheelset–track contact geometry (multi-point, roll) | [`geometry`] |
//! | contact tables, Δr, EN 15302 conicity | [`table`] |
//! | creepages from wheelset kinematics | [`creepage`] |
//! | elastic constants | [`material`] |
//! | complete elliptic integrals (AGM) | [`elliptic`] |
//! | errors, wheel side | [`error`] |
//! | Hertz normal contact | [`hertz`] |
//! | Kik–Piotrowski semi-Hertzian normal contact | [`mod@kik_piotrowski`] |
//! | a wheel's load shared among its points; `NormalModel` | [`normal`] |
//! | Kalker's coefficients, linear theory | [`kalker`] |
//! | tangential problem and its result (sign conventions) | [`patch_problem`] |
//! | tangential model enum, dispatch | [`tangential`] |
//! | Shen–Hedrick–Elkins | [`she`] |
//! | Polach | [`mod@polach`] |
//! | local grid solution | [`local`] |
//! | FASTSIM | [`mod@fastsim`] |
//! | FaStrip | [`mod@fastrip`] |
//!
//! # Conventions
//!
//! SI units throughout (m, N, Pa, rad, 1/m for curvatures and spin). Nothing here reads files,
//! prints or keeps state. Bad input is a [`ContactError`], never NaN.
//!
//! **Track frame and placement** (geometry, tables, creepages): X forward, Y to the left, Z up;
//! positive lateral shift moves the wheelset left; positive roll lifts the left wheel; profiles
//! in their own frames (y to the field side), left/right as mirror images. See [`geometry`].
//!
//! **Hot paths** (FASTSIM, FaStrip with a reused [`LocalSolution`], Polach, SHE, linear theory,
//! Hertz, Hertz load sharing, table lookups) do not allocate — `tests/suite/contact_no_alloc.rs`.
//! Building geometry and tables, and Kik–Piotrowski, allocate.
//!
//! **Contact frame** (every patch model): x along the track in the running direction, n the
//! contact normal from the rail into the wheel, y = n × x; leading edge at x = +a. Creepages
//! are the wheel's rigid slip relative to the rail over the rolling speed; forces are those on
//! the wheel and oppose the slip (F_x = −G c² C11 ξ for small ξ). See [`patch_problem`].

pub mod creepage;
pub mod elliptic;
pub mod error;
pub mod fastrip;
pub mod fastsim;
pub mod geometry;
pub mod hertz;
pub mod kalker;
pub mod kik_piotrowski;
pub mod local;
pub mod material;
pub mod normal;
pub mod patch_problem;
pub mod polach;
pub mod she;
pub mod table;
pub mod tangential;

pub use creepage::{contact_location, creepages, creepages_at, ContactLocation, WheelsetMotion};
pub use error::{ContactError, Side};
pub use fastrip::{fastrip, FastripOptions};
pub use fastsim::{fastsim, FastsimOptions, TractionBound};
pub use geometry::{
    ContactGeometry, ContactPoint, GeometryOptions, GeometryParams, LocalSeparation, SideContacts,
    WheelsetContact,
};
pub use hertz::{
    hertz_from_approach, hertz_from_load, hertz_shape, HertzPatch, HertzShape, RelativeCurvature,
};
pub use kalker::{kalker_coefficients, Creepage, KalkerCoefficients};
pub use kik_piotrowski::{
    kik_piotrowski, kik_piotrowski_at_approach, KikPiotrowskiOptions, KpPatch, KpSolution,
    Separation,
};
pub use local::{LocalSolution, PatchElement, SlipState, Strip};
pub use material::Material;
pub use normal::{hertz_load_sharing, normal_contact, HertzWheelLoad, NormalModel, NormalPatch};
pub use patch_problem::{PatchProblem, TangentialForces};
pub use polach::{polach, PolachParams};
pub use she::{kalker_linear, shen_hedrick_elkins};
pub use table::{ContactTable, ContactTableKey, ProfileId, ShiftRange};
pub use tangential::{solve_tangential, TangentialModel};
