//! The unit factors of the library. Everything inside is SI (m, s, kg, N, Pa); file keys and
//! reports name their units (`radius_mm`, `sojourn = { mean_min }`, `tare_t`, MGT), and
//! these are the factors between the two, defined once.

/// Metres per millimetre.
pub const MM: f64 = 1e-3;
/// Metres per kilometre.
pub const KM: f64 = 1e3;
/// Seconds per minute.
pub const MINUTE_S: f64 = 60.0;
/// Seconds per hour.
pub const HOUR_S: f64 = 3600.0;
/// Seconds per day.
pub const DAY_S: f64 = 86_400.0;
/// Kilograms per tonne.
pub const TONNE_KG: f64 = 1000.0;
/// Tonnes per million gross tonnes (MGT).
pub const MGT_T: f64 = 1e6;
