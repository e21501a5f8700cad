//! A time-domain run of a vehicle over a section: integration ([`super::integrate`]) of the
//! equations of motion ([`super::system`]), outputs at a fixed distance interval by dense
//! output, and the checks that end a run — flange climb, wheel lift, divergence — each
//! reported with the distance where it happened.
//!
//! * The vehicle's reference station runs from where its rearmost body or element is at the
//!   section start to where its foremost one is at the section end (or a narrower window).
//! * Outputs every `output_step_m` of the reference station: [`DiagnosticRow`]s and, inside
//!   the recording window, [`ContactRecord`]s.
//! * Flange climb, after every accepted step: a wheel whose contact has climbed past its
//!   steepest flange point ([`super::wheel_rail`]) by more than `flange_climb_limit_m`, a
//!   contact that leaves its table (beyond the tabulated ±20 mm), or a flange contact
//!   (γ ≥ 0.5 rad) whose Y/Q stays above Nadal's limit (tan γ − μ)/(1 + μ tan γ), γ the
//!   steepest flange angle, over 2 m of travel. Reported with the wheel's Y/Q and the limit.

use nalgebra::DVector;

use super::error::DynamicsError;
use super::integrate::{Bs32, IntegrationError, Rhs, StepControl, StepView};
use super::model::VehicleModel;
use super::record::{contact_records, diagnostics, ContactRecord, DiagnosticRow};
use super::system::{DynamicsSettings, VehicleContacts, VehicleSystem};
use super::track_frame::{IrregularityRamp, TrackTable};
use crate::contact::{ContactError, Side};

/// Climb past the steepest flange point that counts as derailment (m): 5 mm, a sixth of an
/// S1002 flange's 28 mm height; ordinary flanging in curves stays on the rising part of the
/// flange (Y/Q below Nadal's limit puts the contact before the steepest point).
pub const FLANGE_CLIMB_LIMIT_M: f64 = 5e-3;
/// Contact angle from which a contact counts as flange contact for Nadal's criterion (rad):
/// 0.5 rad (29°), above every tread angle of S1002-like wheels (≤ 0.3 rad in the tables).
pub const FLANGE_CONTACT_ANGLE_RAD: f64 = 0.5;
/// Travel over which Y/Q must stay above Nadal's limit to count as flange climb (m): 2 m, the
/// length EN 14363 uses for its flange-climb assessment of Y/Q (UNCONFIRMED here; it keeps
/// short flange impacts, which do not climb, from counting).
pub const NADAL_DISTANCE_M: f64 = 2.0;

/// How to run.
#[derive(Debug, Clone, PartialEq)]
pub struct RunOptions {
    /// Window of the vehicle reference station (m); `None`: as far as the section allows.
    pub from_m: Option<f64>,
    pub to_m: Option<f64>,
    /// Output interval (m).
    pub output_step_m: f64,
    /// Stations between which contact records are kept (m); `None`: the whole run.
    pub record_window_m: Option<(f64, f64)>,
    /// Keep contact records at all.
    pub record_contacts: bool,
    /// Initial lateral displacement of every wheelset (m).
    pub initial_wheelset_shift_m: f64,
    /// Initial state (positions and velocities in the system's layout), overriding the shift.
    pub initial_state: Option<DVector<f64>>,
    pub flange_climb_limit_m: f64,
    /// Relative tolerance of the integration; the absolute tolerances are 0.01·rtol in m or
    /// rad for positions (1 µm at the default 1e-4, a hundredth of the contact tables' step)
    /// and rtol in m/s or rad/s for rates.
    pub rtol: f64,
    /// Largest number of accepted integration steps; `None`: no limit. A run that needs more
    /// stops with [`DynamicsError::StepBudget`].
    pub max_steps: Option<u64>,
}

impl Default for RunOptions {
    fn default() -> Self {
        Self {
            from_m: None,
            to_m: None,
            output_step_m: 0.5,
            record_window_m: None,
            record_contacts: true,
            initial_wheelset_shift_m: 0.0,
            initial_state: None,
            flange_climb_limit_m: FLANGE_CLIMB_LIMIT_M,
            rtol: 1e-4,
            max_steps: None,
        }
    }
}

/// Integration statistics.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize)]
pub struct RunStats {
    pub accepted_steps: usize,
    pub rejected_steps: usize,
    pub evaluations: usize,
    pub simulated_time_s: f64,
}

/// The result of a run.
#[derive(Debug, Clone, PartialEq)]
pub struct DynamicsRun {
    pub diagnostics: Vec<DiagnosticRow>,
    pub contacts: Vec<ContactRecord>,
    /// Reference stations of the run (m).
    pub from_m: f64,
    pub to_m: f64,
    pub final_state: DVector<f64>,
    pub stats: RunStats,
}

impl Rhs for VehicleSystem<'_> {
    type Error = DynamicsError;
    fn rhs(
        &mut self,
        t: f64,
        y: &DVector<f64>,
        dy: &mut DVector<f64>,
    ) -> Result<(), DynamicsError> {
        self.evaluate(t, y, dy)
    }
}

/// Station window the vehicle fits in (m).
pub fn station_window(
    model: &VehicleModel,
    track: &TrackTable,
    options: &RunOptions,
) -> Result<(f64, f64), DynamicsError> {
    let (rear, front) = model.extent_m();
    let lo = options.from_m.unwrap_or(-rear).max(-rear);
    let hi = options
        .to_m
        .unwrap_or(track.length_m() - front)
        .min(track.length_m() - front);
    if hi.is_nan() || lo.is_nan() || hi <= lo {
        return Err(DynamicsError::SectionTooShort {
            length_m: track.length_m(),
            needed_m: front - rear
                + options
                    .to_m
                    .zip(options.from_m)
                    .map_or(0.0, |(b, a)| (b - a).max(0.0)),
        });
    }
    Ok((lo, hi))
}

/// Step control for a system: see [`RunOptions::rtol`].
pub fn step_control(system: &VehicleSystem, rtol: f64) -> StepControl {
    let n = system.layout.positions;
    let v = system.settings.speed_mps;
    let mut atol = DVector::from_element(2 * n, rtol);
    for i in 0..n {
        atol[i] = 1e-2 * rtol;
    }
    StepControl {
        rtol,
        atol,
        initial_step: 1e-4,
        min_step: 1e-8,
        // Half a metre of travel, at most 20 ms: resolves 3 m irregularity wavelengths with
        // six steps per wave before the error control acts.
        max_step: (0.5 / v).min(0.02),
    }
}

/// Runs the vehicle over the section.
pub fn run(
    model: &VehicleModel,
    contacts: &VehicleContacts,
    track: &TrackTable,
    settings: &DynamicsSettings,
    options: &RunOptions,
) -> Result<DynamicsRun, DynamicsError> {
    DynamicsError::positive("output step (m)", options.output_step_m)?;
    DynamicsError::positive("relative tolerance", options.rtol)?;
    let (from, to) = station_window(model, track, options)?;
    let mut system = VehicleSystem::new(model, contacts, track, settings.clone(), from)?;
    let mut state = initial_state(&system, options)?;
    let control = step_control(&system, options.rtol);
    let speed = settings.speed_mps;
    let t_end = (to - from) / speed;
    let mut recorder = Recorder {
        next: from,
        step: options.output_step_m,
        window: options.record_window_m,
        keep_contacts: options.record_contacts,
        climb_limit: options.flange_climb_limit_m,
        nadal_since: vec![None; 2 * model.wheelsets.len()],
        last_load_ratio: 1.0,
        diagnostics: Vec::new(),
        contacts: Vec::new(),
        scratch_state: DVector::zeros(state.len()),
        scratch_rate: DVector::zeros(state.len()),
    };
    let mut integrator = Bs32::new(state.len());
    let mut steps: u64 = 0;
    // The initial state itself is an output.
    system.evaluate(0.0, &state, &mut recorder.scratch_rate)?;
    recorder.check(&system, from)?;
    recorder.record(&system, from);
    recorder.next = from + recorder.step;
    let result = integrator.integrate(
        &mut system,
        0.0,
        &mut state,
        t_end,
        &control,
        |view, sys| {
            steps += 1;
            match options.max_steps {
                Some(max) if steps > max => Err(DynamicsError::StepBudget {
                    steps: max,
                    distance_m: sys.station(view.t1) - from,
                }),
                _ => recorder.observe(view, sys),
            }
        },
    );
    if let Err(e) = result {
        return Err(failure(e, &recorder, &system));
    }
    Ok(DynamicsRun {
        diagnostics: recorder.diagnostics,
        contacts: recorder.contacts,
        from_m: from,
        to_m: to,
        final_state: state,
        stats: RunStats {
            accepted_steps: integrator.accepted,
            rejected_steps: integrator.rejected,
            evaluations: integrator.evaluations,
            simulated_time_s: t_end,
        },
    })
}

fn initial_state(
    system: &VehicleSystem,
    options: &RunOptions,
) -> Result<DVector<f64>, DynamicsError> {
    let len = system.layout.state_len();
    if let Some(s) = &options.initial_state {
        if s.len() != len {
            return Err(DynamicsError::Setting {
                what: "initial state length",
                value: s.len() as f64,
                requirement: "must match the vehicle's state (2 × degrees of freedom)",
            });
        }
        return Ok(s.clone());
    }
    // Every wheelset starts on the mean line of its rails, shifted as asked (the
    // irregularities are faded in from zero as the vehicle starts, see `track_frame`).
    let mut state = DVector::zeros(len);
    for w in &system.model.wheelsets {
        let station = system.start_station + system.model.bodies[w.body].x_m;
        let rails = system
            .track
            .at_wheelset(station, IrregularityRamp::after(0.0))
            .rail_offset;
        state[system.layout.body_start[w.body]] =
            0.5 * (rails[0] + rails[1]) + options.initial_wheelset_shift_m;
    }
    Ok(state)
}

/// Turns an integration failure into the reason the run stopped.
fn failure(
    e: IntegrationError<DynamicsError>,
    recorder: &Recorder,
    system: &VehicleSystem,
) -> DynamicsError {
    match e {
        IntegrationError::Stopped(e) => e,
        IntegrationError::StepUnderflow { t, step, cause } => {
            let s = system.station(t);
            match cause {
                Some(DynamicsError::Contact {
                    wheelset,
                    name,
                    source: ContactError::ShiftOutsideTable { shift_mm, .. },
                    ..
                }) => {
                    let side = if shift_mm > 0.0 {
                        Side::Left
                    } else {
                        Side::Right
                    };
                    let last = recorder.last_wheel(wheelset, side);
                    let table = &system.contacts.tables[wheelset];
                    let onset = table.climb_onset(side);
                    DynamicsError::FlangeClimb {
                        distance_m: s,
                        wheelset,
                        name,
                        side,
                        climb_mm: last
                            .map_or(f64::NAN, |w| w.climb_m * 1e3)
                            .max(shift_mm.abs() - onset.shift.abs() * 1e3),
                        y_over_q: last.map_or(f64::NAN, |w| w.y_over_q),
                        nadal_limit: nadal(
                            onset.contact_angle,
                            system.settings.friction[side.index()],
                        ),
                    }
                }
                // A wheel that lifts from an accepted state with some load left is a
                // physical unloading; one whose last accepted load was still high lifted in a
                // trial state of an unstable integration.
                Some(lift @ DynamicsError::WheelLift { .. }) if recorder.last_load_ratio < 0.5 => {
                    lift
                }
                Some(other) => DynamicsError::Diverged {
                    distance_m: s,
                    reason: format!("the step size fell to {step:.2e} s; last failure: {other}"),
                },
                None => DynamicsError::Diverged {
                    distance_m: s,
                    reason: format!(
                        "the step size fell to {step:.2e} s (the motion is too fast \
                        for the error control)"
                    ),
                },
            }
        }
    }
}

/// Nadal's flange-climb limit (Y/Q) at contact angle γ and friction μ.
pub fn nadal(contact_angle: f64, friction: f64) -> f64 {
    let t = contact_angle.tan();
    (t - friction) / (1.0 + friction * t)
}

/// Collects outputs during the integration.
struct Recorder {
    next: f64,
    step: f64,
    window: Option<(f64, f64)>,
    keep_contacts: bool,
    climb_limit: f64,
    /// Per wheel (2·wheelset + side): where its Y/Q went above Nadal's limit, while it stays.
    nadal_since: Vec<Option<f64>>,
    /// Smallest wheel load over its static value at the last accepted state.
    last_load_ratio: f64,
    diagnostics: Vec<DiagnosticRow>,
    contacts: Vec<ContactRecord>,
    scratch_state: DVector<f64>,
    scratch_rate: DVector<f64>,
}

impl Recorder {
    /// After an accepted step: checks the new state (the system's last evaluation is there,
    /// first-same-as-last), then writes the outputs that fall inside the step.
    fn observe(
        &mut self,
        view: &StepView,
        system: &mut VehicleSystem,
    ) -> Result<(), DynamicsError> {
        let s1 = system.station(view.t1);
        self.check(system, s1)?;
        let speed = system.settings.speed_mps;
        while self.next <= s1 + 1e-9 {
            let t = (self.next - system.start_station) / speed;
            view.interpolate(t.min(view.t1), &mut self.scratch_state);
            system.evaluate(t, &self.scratch_state, &mut self.scratch_rate)?;
            self.record(system, self.next);
            self.next += self.step;
        }
        Ok(())
    }

    /// Flange climb and non-finite states at the last evaluation.
    fn check(&mut self, system: &VehicleSystem, s: f64) -> Result<(), DynamicsError> {
        self.last_load_ratio = f64::INFINITY;
        for (w, st) in system.wheelsets().iter().enumerate() {
            for q in st.input.vertical_load {
                self.last_load_ratio = self.last_load_ratio.min(q / system.static_wheel_load(w));
            }
            let table = &system.contacts.tables[w];
            for side in Side::BOTH {
                let k = side.index();
                let wheel = &st.wheels[k];
                let primary = &wheel.patches[wheel.primary];
                let climb = table.climb(side, st.input.shift[k], primary.point.rolling_radius);
                let row = diagnostics(s, w, st, [0.0; 2]);
                let y_over_q = row.wheels[k].y_over_q;
                let flanging = wheel.patches().iter().any(|p| {
                    p.normal_force > 0.0 && p.point.contact_angle >= FLANGE_CONTACT_ANGLE_RAD
                });
                let limit = nadal(table.climb_onset(side).contact_angle, st.input.friction[k]);
                let over_nadal = flanging && y_over_q > limit;
                let since = &mut self.nadal_since[2 * w + k];
                *since = match (*since, over_nadal) {
                    (None, true) => Some(s),
                    (kept, true) => kept,
                    (_, false) => None,
                };
                let sustained = since.is_some_and(|start| s - start >= NADAL_DISTANCE_M);
                if climb > self.climb_limit || sustained {
                    return Err(DynamicsError::FlangeClimb {
                        distance_m: s,
                        wheelset: w,
                        name: system.model.bodies[system.model.wheelsets[w].body]
                            .name
                            .clone(),
                        side,
                        climb_mm: climb * 1e3,
                        y_over_q,
                        nadal_limit: limit,
                    });
                }
            }
            if !(st.lateral.is_finite() && st.yaw.is_finite()) {
                return Err(DynamicsError::Diverged {
                    distance_m: s,
                    reason: format!("wheelset {w} has a non-finite position"),
                });
            }
        }
        Ok(())
    }

    fn record(&mut self, system: &VehicleSystem, s: f64) {
        let in_window = self
            .window
            .is_none_or(|(a, b)| s >= a - 1e-9 && s <= b + 1e-9);
        for (w, st) in system.wheelsets().iter().enumerate() {
            let table = &system.contacts.tables[w];
            let climb = [Side::Left, Side::Right].map(|side| {
                let wheel = &st.wheels[side.index()];
                table.climb(
                    side,
                    st.input.shift[side.index()],
                    wheel.patches[wheel.primary].point.rolling_radius,
                )
            });
            self.diagnostics.push(diagnostics(s, w, st, climb));
            if self.keep_contacts && in_window {
                contact_records(s, w, st, &mut self.contacts);
            }
        }
    }

    fn last_wheel(&self, wheelset: usize, side: Side) -> Option<super::record::WheelDiagnostics> {
        self.diagnostics
            .iter()
            .rev()
            .find(|r| r.wheelset == wheelset)
            .map(|r| r.wheels[side.index()])
    }
}
