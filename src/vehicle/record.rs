//! Outputs of a run: per-wheelset diagnostics (lateral displacement, angle of attack, and per
//! wheel Y, Q, Y/Q, T-gamma, flange climb) and the contact history (per wheel and patch, the
//! columns of the wear core's replay schema, [`crate::wear::history`]), with their CSV forms.
//!
//! Signs: Y is the lateral force of the wheel **on the rail**, positive towards that rail's
//! field side (so a flange pushing its rail outwards is positive on either side); Q the
//! vertical force of the wheel on the rail (> 0). Lateral positions on the profiles are in
//! railwear's internal profile frame (mm in the CSV: y to the field side; the frame
//! `railwear profile generate` writes), so a history replays against the bundled profile
//! files unchanged.

use std::fmt::Write as _;

use super::system::WheelsetState;
use crate::contact::{Creepage, Side, TangentialForces};

/// One wheel at one output distance.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize)]
pub struct WheelDiagnostics {
    /// Lateral force on the rail, towards its field side (N).
    pub y_n: f64,
    /// Vertical force on the rail (N).
    pub q_n: f64,
    pub y_over_q: f64,
    /// Σ frictional power / speed over the patches (N).
    pub tgamma_n: f64,
    /// Height climbed up the flange past its steepest point (m).
    pub climb_m: f64,
    pub patches: usize,
}

/// One wheelset at one output distance.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize)]
pub struct DiagnosticRow {
    /// Vehicle reference station (m).
    pub distance_m: f64,
    pub wheelset: usize,
    /// Lateral displacement relative to the track centre line (m, > 0 left) and yaw relative
    /// to the track (rad, > 0 nose left).
    pub lateral_m: f64,
    pub yaw_rad: f64,
    pub wheels: [WheelDiagnostics; 2],
}

/// One patch of one wheel at one output distance: the replay schema's row plus the arc
/// lengths on the profiles, the wheelset index and the patch's forces.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ContactRecord {
    /// Vehicle reference station of the sample (m): every wheel of one sample shares it.
    pub distance_m: f64,
    pub speed_mps: f64,
    pub wheelset: usize,
    pub side: Option<Side>,
    pub patch: usize,
    /// Contact point on the wheel and the rail profile: lateral position (m, internal frame)
    /// and arc length (m).
    pub y_wheel_m: f64,
    pub y_rail_m: f64,
    pub s_wheel_m: f64,
    pub s_rail_m: f64,
    pub contact_angle_rad: f64,
    pub rolling_radius_m: f64,
    pub a_m: f64,
    pub b_m: f64,
    pub normal_force_n: f64,
    pub creepage: Creepage,
    pub forces: TangentialForces,
    pub friction: f64,
    /// Share of the running time the patch stands for (−): 1, or across a contact jump its
    /// point set's weight in the blend ([`crate::vehicle::wheel_rail::SideLookup`]); wear
    /// scales with it.
    pub share: f64,
}

/// Diagnostics of a wheelset from the evaluation results.
pub fn diagnostics(
    distance_m: f64,
    wheelset: usize,
    state: &WheelsetState,
    climb: [f64; 2],
) -> DiagnosticRow {
    let mut wheels = [WheelDiagnostics::default(); 2];
    for side in Side::BOTH {
        let k = side.index();
        let w = &state.wheels[k];
        let y = -side.sign() * w.force[1];
        let q = w.force[2];
        wheels[k] = WheelDiagnostics {
            y_n: y,
            q_n: q,
            y_over_q: if q > 0.0 { y / q } else { 0.0 },
            tgamma_n: w.tgamma,
            climb_m: climb[k],
            patches: w.patches().iter().filter(|p| p.normal_force > 0.0).count(),
        };
    }
    DiagnosticRow {
        distance_m,
        wheelset,
        lateral_m: state.lateral,
        yaw_rad: state.yaw,
        wheels,
    }
}

/// The loaded patches of a wheelset as contact records, appended to `out`.
pub fn contact_records(
    distance_m: f64,
    wheelset: usize,
    state: &WheelsetState,
    out: &mut Vec<ContactRecord>,
) {
    for side in Side::BOTH {
        let k = side.index();
        let mut index = 0;
        for p in state.wheels[k].patches() {
            if p.normal_force <= 0.0 {
                continue;
            }
            out.push(ContactRecord {
                distance_m,
                speed_mps: state.input.speed,
                wheelset,
                side: Some(side),
                patch: index,
                y_wheel_m: p.point.wheel_y,
                y_rail_m: p.point.rail_y,
                s_wheel_m: p.point.wheel_s,
                s_rail_m: p.point.rail_s,
                contact_angle_rad: p.point.contact_angle,
                rolling_radius_m: p.point.rolling_radius,
                a_m: p.a,
                b_m: p.b,
                normal_force_n: p.normal_force,
                creepage: p.creepage,
                forces: p.forces,
                friction: state.input.friction[k],
                share: p.share,
            });
            index += 1;
        }
    }
}

/// The contact history in the replay schema (one header line; `wheelset`, `fx_n`, `fy_n`
/// and `tgamma_n` are extra columns the replay ignores; `share` is the patch's share of the
/// running time). Rows of one sample share
/// `distance_m`: the vehicle's reference station, so all wheels of a sample stand for the
/// same track length.
pub fn history_csv(records: &[ContactRecord], comment: &str) -> String {
    let mut s = String::new();
    for line in comment.lines() {
        let _ = writeln!(s, "# {line}");
    }
    s.push_str(
        "distance_m,speed_mps,wheelset,side,patch,y_wheel_mm,y_rail_mm,contact_angle_rad,\
         rolling_radius_mm,a_mm,b_mm,normal_force_n,creep_long,creep_lat,spin_per_m,fx_n,fy_n,\
         tgamma_n,share\n",
    );
    for r in records {
        let side = r
            .side
            .map_or("?", |s| if s == Side::Left { "left" } else { "right" });
        let _ = writeln!(
            s,
            "{:.4},{:.6},{},{side},{},{:.5},{:.5},{:.6},{:.5},{:.5},{:.5},{:.3},\
             {:.6e},{:.6e},{:.6e},{:.3},{:.3},{:.4},{:.6}",
            r.distance_m,
            r.speed_mps,
            r.wheelset,
            r.patch,
            r.y_wheel_m * 1e3,
            r.y_rail_m * 1e3,
            r.contact_angle_rad,
            r.rolling_radius_m * 1e3,
            r.a_m * 1e3,
            r.b_m * 1e3,
            r.normal_force_n,
            r.creepage.longitudinal,
            r.creepage.lateral,
            r.creepage.spin,
            r.forces.fx,
            r.forces.fy,
            r.forces.friction_power_per_speed,
            r.share,
        );
    }
    s
}

/// Diagnostics as CSV, one row per wheelset and distance.
pub fn diagnostics_csv(rows: &[DiagnosticRow], comment: &str) -> String {
    let mut s = String::new();
    for line in comment.lines() {
        let _ = writeln!(s, "# {line}");
    }
    s.push_str("distance_m,wheelset,lateral_mm,yaw_mrad");
    for side in ["left", "right"] {
        let _ = write!(
            s,
            ",{side}_y_n,{side}_q_n,{side}_y_over_q,{side}_tgamma_n,{side}_climb_mm"
        );
    }
    s.push('\n');
    for r in rows {
        let _ = write!(
            s,
            "{:.4},{},{:.5},{:.5}",
            r.distance_m,
            r.wheelset,
            r.lateral_m * 1e3,
            r.yaw_rad * 1e3
        );
        for w in &r.wheels {
            let _ = write!(
                s,
                ",{:.3},{:.3},{:.5},{:.4},{:.4}",
                w.y_n,
                w.q_n,
                w.y_over_q,
                w.tgamma_n,
                w.climb_m * 1e3
            );
        }
        s.push('\n');
    }
    s
}
