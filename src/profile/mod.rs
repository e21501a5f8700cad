//! 2-D wheel and rail profiles: the curve type, readers and writers, standard profiles, wear
//! primitives (removal along the outward normal, area-conserving smoothing,
//! re-parameterisation) and the maintenance measures (EN 15313 wheel dimensions, rail wear).
//!
//! # The internal profile frame
//!
//! Every profile, whatever file it came from, is held in one frame, in **metres**:
//!
//! * **y** — lateral, **positive towards the field side** (away from the track centre).
//! * **z** — vertical, **positive upwards** (from the rail towards the axle).
//! * **Wheel**: origin at the **tread datum** (nominal running circle, 70 mm from the inner
//!   face, REFERENCE.md §6.1), z = 0 at the profile point above the datum for the profiles
//!   railwear generates; the inner face (flange back) is the plane y = −0.070 m. The flange
//!   hangs below the tread (new S1002: flange tip at y ≈ −0.055, z ≈ −0.028). Material lies
//!   **above** the curve; the rolling radius at y is `r0 − z(y)`.
//! * **Rail**: origin at the **highest point of the head** as laid in track (for an inclined
//!   rail, after inclining it), the gauge side at **negative y**. Material lies **below** the
//!   curve. Measured rail files keep their own reference point (MiniProf and SIMPACK files
//!   place it on the rail), so that worn and new rails stay comparable.
//! * **Order**: points run from the track-centre side to the field side (wheel: flange back
//!   first; rail: gauge side first); arc length grows in that direction.
//! * **Outward normal**: from the material into the air (down at a wheel tread, up at a rail
//!   crown). **Curvature** is positive where the surface is convex.
//! * **Left and right** are mirror images: the same profile data serve both sides; in the
//!   track frame (x along the track, y to the left, z up) a point of the left wheel or rail is
//!   at `y_track = +(e + y)`, one of the right at `y_track = −(e + y)`, with `e` the lateral
//!   distance of the profile origin from the track centre line.
//!
//! Files speak mm and their own axes; each reader converts once, at the boundary.

pub mod clean;
pub mod curve;
pub mod error;
pub mod io;
pub mod measures;
pub mod spline;
pub mod standard;
pub mod wear_ops;

pub use clean::CleaningReport;
pub use curve::{Profile, ProfileKind, ProfilePoint};
pub use error::{GeometryError, MeasureError, ProfileFileError};

/// Metres per millimetre: files and reports speak mm, the library m.
pub use crate::units::MM;
