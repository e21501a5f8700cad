//! Creepages (longitudinal ξ, lateral η, spin φ) at a contact point from the wheelset's rigid
//! motion, exact rigid-body kinematics (no small-angle linearisation).
//!
//! # Definitions and signs
//!
//! * Track frame X forward, Y left, Z up ([`crate::contact::geometry`]); the rail is at rest.
//! * Wheelset: centre velocity (V, ẏ, ż); angular velocity ω = Ω·a + ψ̇·Z + φ̇·X, with a the axle
//!   direction after yaw ψ and roll φ, a = R_X(φ) R_Z(ψ) (0, 1, 0), and Ω the spin about the
//!   axle: **Ω > 0 rolls the wheelset forward** (Ω = V/r0 for pure rolling of a centred coned
//!   wheelset).
//! * The material velocity of the wheel at the contact point P is v = v_c + ω × (P − c).
//! * Contact frame ([`crate::contact::tangential`]): x = X (the rail's normal has no X
//!   component), n = the rail's outward normal at the point (from the rail into the wheel),
//!   y = n × x (to the left, tilted by the contact angle) — the same on both wheels.
//! * ξ = v·x/V, η = v·y/V (rigid slip of the wheel over the rail per unit distance),
//!   φ = ω·n/V (1/m). Kalker's rolling speed is taken as V.
//!
//! For small angles this reduces to the textbook forms (e.g. Wickens): on the left tread
//! ξ ≈ 1 − Ω r/V − l ψ̇/V, η ≈ (ẏ/V − ψ) cos γ, φ ≈ (ψ̇/V) cos γ − (Ω/V) sin γ; the right wheel
//! has the opposite sign of the sin γ spin term (the mirror image flips η and φ).

use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

use super::error::{finite, positive, ContactError, Side};
use super::geometry::{ContactGeometry, ContactPoint, WheelsetContact};
use super::kalker::Creepage;

/// Rigid motion of a wheelset (SI: m/s, rad, rad/s).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WheelsetMotion {
    /// Forward speed V (m/s), > 0; also the reference speed of the creepages.
    pub speed: f64,
    /// Lateral velocity ẏ of the centre (m/s, to the left).
    pub lateral_velocity: f64,
    /// Vertical velocity ż of the centre (m/s, up).
    pub vertical_velocity: f64,
    /// Yaw rate ψ̇ (rad/s, nose to the left).
    pub yaw_rate: f64,
    /// Roll rate φ̇ (rad/s, lifting the left wheel).
    pub roll_rate: f64,
    /// Spin about the axle Ω (rad/s, positive rolling forward).
    pub spin_rate: f64,
}

/// Position of a contact point relative to the wheelset centre and the rail's outward normal,
/// both in the track frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactLocation {
    pub offset: Vector3<f64>,
    pub normal: Vector3<f64>,
}

/// Where a contact point of a solved wheelset lies (track frame).
pub fn contact_location(
    geometry: &ContactGeometry,
    contact: &WheelsetContact,
    side: Side,
    point: &ContactPoint,
) -> ContactLocation {
    let sigma = side.sign();
    let track_y = sigma * (geometry.rail_offset(side) + point.rail_y);
    let (sin, cos) = point.contact_angle.sin_cos();
    ContactLocation {
        offset: Vector3::new(
            point.lead,
            track_y - contact.shift,
            point.rail_z - contact.centre_height,
        ),
        // Side-frame normal (−sin γ, cos γ) mapped to the track frame.
        normal: Vector3::new(0.0, -sigma * sin, cos),
    }
}

/// Creepages at a contact point of a solved wheelset moving with `motion`.
pub fn creepages(
    geometry: &ContactGeometry,
    contact: &WheelsetContact,
    side: Side,
    point: &ContactPoint,
    motion: &WheelsetMotion,
) -> Result<Creepage, ContactError> {
    let location = contact_location(geometry, contact, side, point);
    creepages_at(&location, contact.yaw, contact.roll, motion)
}

/// Creepages at a contact location for a wheelset at yaw ψ and roll φ moving with `motion`.
pub fn creepages_at(
    location: &ContactLocation,
    yaw: f64,
    roll: f64,
    motion: &WheelsetMotion,
) -> Result<Creepage, ContactError> {
    positive("forward speed (m/s)", motion.speed)?;
    for (what, v) in [
        ("lateral velocity (m/s)", motion.lateral_velocity),
        ("vertical velocity (m/s)", motion.vertical_velocity),
        ("yaw rate (rad/s)", motion.yaw_rate),
        ("roll rate (rad/s)", motion.roll_rate),
        ("spin rate (rad/s)", motion.spin_rate),
        ("yaw (rad)", yaw),
        ("roll (rad)", roll),
    ] {
        finite(what, v)?;
    }
    let (sy, cy) = yaw.sin_cos();
    let (sr, cr) = roll.sin_cos();
    let axle = Vector3::new(-sy, cy * cr, cy * sr);
    let omega = motion.spin_rate * axle + Vector3::new(motion.roll_rate, 0.0, motion.yaw_rate);
    let centre = Vector3::new(
        motion.speed,
        motion.lateral_velocity,
        motion.vertical_velocity,
    );
    let velocity = centre + omega.cross(&location.offset);
    let x = Vector3::x();
    let n = location.normal.normalize();
    let y = n.cross(&x);
    Ok(Creepage {
        longitudinal: velocity.dot(&x) / motion.speed,
        lateral: velocity.dot(&y) / motion.speed,
        spin: omega.dot(&n) / motion.speed,
    })
}
