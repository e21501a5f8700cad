//! The equations of motion of a vehicle on a section: degrees of freedom, the evaluation of
//! the state derivative, and what an evaluation leaves behind for the outputs.
//!
//! # Degrees of freedom (each relative to the body's own moving track frame)
//!
//! * carbodies, bogies, bolsters: lateral y, yaw ψ, roll φ;
//! * wheelsets: lateral y and yaw ψ; their roll and height follow from the rigid contact
//!   geometry (the table at the mean shift), their spins from the torque balance
//!   ([`super::wheel_forces`]);
//! * with lateral track flexibility (seed 001 Fig. 4-1, reduced to its lateral part): a rail
//!   mass under each wheel on a lateral spring and damper to the ground, moving with the
//!   vehicle (GENSYS's moving track model).
//!
//! The state is [positions; velocities] in a `DVector`; the time t is the independent
//! variable and the vehicle's reference station is s = s₀ + V t (constant speed).
//!
//! # Equations (small angles within each body's frame; exact plan geometry between frames)
//!
//! * lateral: m ÿ = F_susp + F_contact + m (g sin β − V²κ cos β) — the in-plane components of
//!   gravity and of the centripetal acceleration of the moving frame, β the bank angle;
//! * yaw: I_z ψ̈ = M_susp + M_contact − I_z V² dκ/ds − I_y Ω φ̇ (the last, gyroscopic, for
//!   wheelsets);
//! * roll: I_x φ̈ = M_susp (the track plane's own roll acceleration, V² d²β/ds², vanishes on
//!   linear cant ramps and is neglected at their ends);
//! * rail: m_r ÿ_r = −k_r y_r − c_r ẏ_r − F_contact,y.
//!
//! # Vertical loads (quasi-static)
//!
//! There are no vertical degrees of freedom. Each wheelset's wheel loads Q_L, Q_R follow at
//! every instant from its vertical and roll equilibrium about the track centre at rail
//! level: the primary suspension's vertical forces (static preload plus the roll-induced
//! deflections of bodies, twist and cross-level included) and lateral forces at their
//! heights, the wheelset's weight and its in-plane apparent force at axle height, the wheel
//! loads at the touching points' lateral positions. Neglected: the wheelset's own roll
//! inertia and lateral inertia moment, the moments of the lateral contact forces about rail
//! level (contact points lie within ≈ 20 mm of it), and the change of the vertical
//! components of gravity and centripetal acceleration with cant (≤ 1 % for cant
//! deficiencies and excesses below 150 mm).

use std::sync::Arc;

use nalgebra::DVector;

use super::error::DynamicsError;
use super::model::{VehicleModel, Wheelset};
use super::spec::AxleKind;
use super::statics::GRAVITY_MPS2;
use super::suspension::{attachments, element_effect, BodyFrame, BodyLoad};
use super::track_frame::{IrregularityRamp, TrackTable};
use super::wheel_forces::{ContactSolver, WheelResult, WheelsetInput};
use super::wheel_rail::{RollState, SideLookup, SidePoints, WheelRailTable};
use crate::contact::{ContactError, Material, Side, TangentialModel};

/// Wheel loads below this fraction of the static load count as wheel lift (−): 5 %, i.e.
/// ΔQ/Q = 0.95, beyond the 0.9 usually taken as the unloading limit in safety assessments.
pub const WHEEL_LIFT_FRACTION: f64 = 0.05;

/// Lateral flexibility of the track under each wheel: a rail mass on a spring and damper.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TrackFlexibility {
    pub mass_kg: f64,
    pub stiffness_mn_per_m: f64,
    pub damping_kns_per_m: f64,
}

impl Default for TrackFlexibility {
    /// Plausible ballasted-track values per rail and wheel (UNCONFIRMED for seed 001, whose
    /// Fig. 4-1 gives the model but not its numbers): participating rail and sleeper mass
    /// 100 kg, lateral stiffness 40 MN/m and damping 100 kN·s/m, within the ranges of
    /// Knothe & Grassie (VSD 22, 1993) for lateral rail support.
    fn default() -> Self {
        Self {
            mass_kg: 100.0,
            stiffness_mn_per_m: 40.0,
            damping_kns_per_m: 100.0,
        }
    }
}

/// What a run needs besides the vehicle and the track.
#[derive(Debug, Clone, PartialEq)]
pub struct DynamicsSettings {
    pub speed_mps: f64,
    /// Coefficient of friction on the left and the right rail.
    pub friction: [f64; 2],
    pub tangential: TangentialModel,
    pub material: Material,
    pub track_flexibility: Option<TrackFlexibility>,
}

impl DynamicsSettings {
    pub fn new(speed_mps: f64, friction: f64) -> Self {
        Self {
            speed_mps,
            friction: [friction; 2],
            tangential: TangentialModel::Polach(Default::default()),
            material: Material::default(),
            track_flexibility: None,
        }
    }

    pub fn validate(&self) -> Result<(), DynamicsError> {
        DynamicsError::positive("speed (m/s)", self.speed_mps)?;
        for mu in self.friction {
            DynamicsError::positive("coefficient of friction", mu)?;
        }
        self.material
            .validate()
            .map_err(|_| DynamicsError::Setting {
                what: "material shear modulus / Poisson ratio",
                value: self.material.shear_modulus_pa,
                requirement: "G > 0, 0 ≤ ν ≤ 0.5",
            })?;
        if let crate::contact::TangentialModel::Polach(p) = &self.tangential {
            p.validate().map_err(|_| DynamicsError::Setting {
                what: "Polach k_A",
                value: p.k_adhesion,
                requirement: "0 < k_S ≤ k_A ≤ 1, A in (0, 1], B ≥ 0",
            })?;
        }
        if let Some(f) = &self.track_flexibility {
            for (what, v) in [
                ("rail mass (kg)", f.mass_kg),
                ("rail lateral stiffness (MN/m)", f.stiffness_mn_per_m),
            ] {
                DynamicsError::positive(what, v)?;
            }
            if !(f.damping_kns_per_m >= 0.0 && f.damping_kns_per_m.is_finite()) {
                return Err(DynamicsError::Setting {
                    what: "rail lateral damping (kN·s/m)",
                    value: f.damping_kns_per_m,
                    requirement: "must be zero or positive",
                });
            }
        }
        Ok(())
    }
}

/// Where each body's degrees of freedom sit in the position half of the state.
#[derive(Debug, Clone, PartialEq)]
pub struct Layout {
    /// First index of each body (wheelsets: y, ψ; others: y, ψ, φ).
    pub body_start: Vec<usize>,
    /// First rail index of each wheelset (left, right) with track flexibility.
    pub rail_start: Option<usize>,
    /// Number of positions (the state has twice as many entries).
    pub positions: usize,
}

impl Layout {
    pub fn new(model: &VehicleModel, flexible: bool) -> Self {
        let mut body_start = Vec::with_capacity(model.bodies.len());
        let mut n = 0;
        for (b, _) in model.bodies.iter().enumerate() {
            body_start.push(n);
            n += if model.wheelset_of_body(b).is_some() {
                2
            } else {
                3
            };
        }
        let rail_start = flexible.then_some(n);
        if flexible {
            n += 2 * model.wheelsets.len();
        }
        Self {
            body_start,
            rail_start,
            positions: n,
        }
    }

    pub fn state_len(&self) -> usize {
        2 * self.positions
    }
}

/// The contact tables of a vehicle's wheelsets (shared between identical wheelsets).
#[derive(Debug, Clone)]
pub struct VehicleContacts {
    pub tables: Vec<Arc<WheelRailTable>>,
}

/// Per-wheelset results of the last evaluation.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct WheelsetState {
    pub input: WheelsetInput,
    pub wheels: [WheelResult; 2],
    /// Lateral displacement and yaw relative to the actual track (the mean of the two rails'
    /// positions and directions, irregularities included) (m, rad).
    pub lateral: f64,
    pub yaw: f64,
}

/// Reusable evaluation buffers.
#[derive(Debug, Clone)]
struct Scratch {
    frames: Vec<BodyFrame>,
    loads: Vec<BodyLoad>,
    /// Per wheelset: Σ vertical element forces on it (N), their roll moment about the track
    /// centre at rail level (N·m).
    vertical: Vec<f64>,
    moment: Vec<f64>,
    wheelsets: Vec<WheelsetState>,
    rail_force: Vec<[f64; 2]>,
    solver: ContactSolver,
    /// One evaluation of a blend across a contact jump ([`SideLookup`]).
    blend_buffer: [WheelResult; 2],
}

/// A vehicle on a tabulated section at a speed: evaluates the state derivative.
#[derive(Debug, Clone)]
pub struct VehicleSystem<'a> {
    pub model: &'a VehicleModel,
    pub contacts: &'a VehicleContacts,
    pub track: &'a TrackTable,
    pub settings: DynamicsSettings,
    pub layout: Layout,
    /// Vehicle reference station at t = 0 (m).
    pub start_station: f64,
    body_wheelset: Vec<Option<usize>>,
    attach: Vec<[[f64; 3]; 2]>,
    static_wheel_load: Vec<f64>,
    scratch: Scratch,
}

impl<'a> VehicleSystem<'a> {
    pub fn new(
        model: &'a VehicleModel,
        contacts: &'a VehicleContacts,
        track: &'a TrackTable,
        settings: DynamicsSettings,
        start_station: f64,
    ) -> Result<Self, DynamicsError> {
        settings.validate()?;
        if contacts.tables.len() != model.wheelsets.len() {
            return Err(DynamicsError::Setting {
                what: "number of contact tables",
                value: contacts.tables.len() as f64,
                requirement: "one per wheelset",
            });
        }
        let layout = Layout::new(model, settings.track_flexibility.is_some());
        let body_wheelset = (0..model.bodies.len())
            .map(|b| model.wheelset_of_body(b))
            .collect();
        let attach = model
            .connections
            .iter()
            .map(|c| {
                let (u, l) = (&model.bodies[c.upper], &model.bodies[c.lower]);
                attachments(c, (u.x_m, u.cog_height_m), (l.x_m, l.cog_height_m))
            })
            .collect();
        let static_wheel_load = model.axle_loads_n().iter().map(|q| 0.5 * q).collect();
        let n_ws = model.wheelsets.len();
        let scratch = Scratch {
            frames: vec![BodyFrame::default(); model.bodies.len()],
            loads: vec![BodyLoad::default(); model.bodies.len()],
            vertical: vec![0.0; n_ws],
            moment: vec![0.0; n_ws],
            wheelsets: vec![WheelsetState::default(); n_ws],
            rail_force: vec![[0.0; 2]; n_ws],
            solver: ContactSolver::new(settings.tangential, settings.material),
            blend_buffer: Default::default(),
        };
        Ok(Self {
            model,
            contacts,
            track,
            settings,
            layout,
            start_station,
            body_wheelset,
            attach,
            static_wheel_load,
            scratch,
        })
    }

    /// Vehicle reference station at time t (m).
    pub fn station(&self, t: f64) -> f64 {
        self.start_station + self.settings.speed_mps * t
    }

    /// Static load of each wheel of wheelset `w` (N).
    pub fn static_wheel_load(&self, w: usize) -> f64 {
        self.static_wheel_load[w]
    }

    /// Results of the last evaluation, per wheelset.
    pub fn wheelsets(&self) -> &[WheelsetState] {
        &self.scratch.wheelsets
    }

    /// Body frames of the last evaluation.
    pub fn frames(&self) -> &[BodyFrame] {
        &self.scratch.frames
    }

    /// The state derivative at time t. An error (contact out of its table, a wheel lifting,
    /// a non-finite value) means the state is not admissible; the integrator rejects the step.
    pub fn evaluate(
        &mut self,
        t: f64,
        state: &DVector<f64>,
        out: &mut DVector<f64>,
    ) -> Result<(), DynamicsError> {
        let s_ref = self.station(t);
        self.body_frames(s_ref, state)?;
        self.suspension_forces();
        self.wheel_rail_forces(s_ref)?;
        self.accelerations(state, out);
        if out.iter().all(|v| v.is_finite()) {
            Ok(())
        } else {
            Err(DynamicsError::Diverged {
                distance_m: s_ref,
                reason: "a state derivative is not finite".into(),
            })
        }
    }

    fn body_frames(&mut self, s_ref: f64, state: &DVector<f64>) -> Result<(), DynamicsError> {
        let n = self.layout.positions;
        let v = self.settings.speed_mps;
        let origin_track = self.track.at(s_ref);
        let origin = [origin_track.x, origin_track.y];
        for (b, body) in self.model.bodies.iter().enumerate() {
            let i = self.layout.body_start[b];
            let station = s_ref + body.x_m;
            let mut frame = BodyFrame {
                cog_height: body.cog_height_m,
                y: state[i],
                yaw: state[i + 1],
                lateral_velocity: state[n + i],
                yaw_rate: state[n + i + 1],
                ..Default::default()
            };
            match self.body_wheelset[b] {
                Some(w) => {
                    let ramp = IrregularityRamp::after(s_ref - self.start_station);
                    frame.track = self.track.at_wheelset(station, ramp);
                    self.wheelset_kinematics(s_ref, w, &mut frame, state)?;
                }
                None => {
                    frame.track = self.track.at(station);
                    frame.roll = state[i + 2];
                    frame.roll_rate = state[n + i + 2];
                }
            }
            frame.complete(v, origin);
            self.scratch.frames[b] = frame;
        }
        Ok(())
    }

    /// Shifts relative to each rail, roll and the contact input of wheelset `w`.
    fn wheelset_kinematics(
        &mut self,
        s: f64,
        w: usize,
        frame: &mut BodyFrame,
        state: &DVector<f64>,
    ) -> Result<(), DynamicsError> {
        let n = self.layout.positions;
        let v = self.settings.speed_mps;
        let ws = &self.model.wheelsets[w];
        let mut rail = frame.track.rail_offset;
        let mut rail_rate = frame.track.rail_offset_slope.map(|k| k * v);
        if let Some(start) = self.layout.rail_start {
            for k in 0..2 {
                rail[k] += state[start + 2 * w + k];
                rail_rate[k] += state[n + start + 2 * w + k];
            }
        }
        let shift = [frame.y - rail[0], frame.y - rail[1]];
        let mean = 0.5 * (shift[0] + shift[1]);
        let mean_rate = frame.lateral_velocity - 0.5 * (rail_rate[0] + rail_rate[1]);
        let roll: RollState = self.contacts.tables[w]
            .roll(mean)
            .map_err(|e| contact_error(self.model, s, w, e))?;
        frame.roll = roll.roll;
        frame.roll_rate = roll.roll_slope * mean_rate;
        let input = WheelsetInput {
            shift,
            yaw: frame.yaw,
            roll,
            speed: v,
            lateral_velocity: [
                frame.lateral_velocity - rail_rate[0],
                frame.lateral_velocity - rail_rate[1],
            ],
            vertical_velocity: roll.height_slope * mean_rate,
            yaw_rate: v * frame.track.curvature + frame.yaw_rate,
            roll_rate: frame.roll_rate,
            vertical_load: [0.0; 2],
            friction: self.settings.friction,
            torque: ws.traction_torque_nm,
            axle: ws.axle,
        };
        let st = &mut self.scratch.wheelsets[w];
        st.input = input;
        st.lateral = mean;
        st.yaw =
            frame.yaw - 0.5 * (frame.track.rail_offset_slope[0] + frame.track.rail_offset_slope[1]);
        Ok(())
    }

    fn suspension_forces(&mut self) {
        let sc = &mut self.scratch;
        sc.loads.iter_mut().for_each(|l| *l = BodyLoad::default());
        sc.vertical.iter_mut().for_each(|v| *v = 0.0);
        sc.moment.iter_mut().for_each(|m| *m = 0.0);
        let v = self.settings.speed_mps;
        for (c, r) in self.model.connections.iter().zip(&self.attach) {
            let (a, b) = (&sc.frames[c.upper], &sc.frames[c.lower]);
            let e = element_effect(c, r, a, b, v);
            for (body, load) in [(c.upper, e.upper), (c.lower, e.lower)] {
                let l = &mut sc.loads[body];
                l.lateral += load.lateral;
                l.yaw += load.yaw;
                l.roll += load.roll;
            }
            // Roll moment about the wheelset's track centre at rail level: Y F_z − Z F_y.
            let (y_loc, z_loc) = (c.location[1], c.location[2]);
            if let Some(w) = self.body_wheelset[c.lower] {
                let y = sc.frames[c.lower].y + y_loc;
                sc.vertical[w] += e.lower_vertical;
                sc.moment[w] +=
                    y * e.lower_vertical - z_loc * e.lower_lateral + e.lower_roll_moment;
            }
            if let Some(w) = self.body_wheelset[c.upper] {
                let y = sc.frames[c.upper].y + y_loc;
                sc.vertical[w] += e.upper_vertical;
                sc.moment[w] +=
                    y * e.upper_vertical - z_loc * e.upper_lateral + e.upper_roll_moment;
            }
        }
    }

    fn wheel_rail_forces(&mut self, s_ref: f64) -> Result<(), DynamicsError> {
        for w in 0..self.model.wheelsets.len() {
            self.wheelset_contact(s_ref, w)?;
        }
        Ok(())
    }

    /// The wheel–rail forces of wheelset `w`: one evaluation of its contact, or across a
    /// contact jump on either wheel the blend of the evaluations of the nodes' point sets
    /// (bilinear when both wheels are in a jump interval; [`SideLookup`]).
    fn wheelset_contact(&mut self, s_ref: f64, w: usize) -> Result<(), DynamicsError> {
        let table = &self.contacts.tables[w];
        let input = self.scratch.wheelsets[w].input;
        let lookup = |side: Side| {
            table
                .lookup(side, input.shift[side.index()])
                .map_err(|e| contact_error(self.model, s_ref, w, e))
        };
        let (left, right) = (lookup(Side::Left)?, lookup(Side::Right)?);
        if left.weight_second == 0.0 && right.weight_second == 0.0 {
            let q = self.contact_of_sets(s_ref, w, [&left.sets[0], &right.sets[0]], false)?;
            self.scratch.wheelsets[w].input.vertical_load = q;
        } else {
            self.blended_contact(s_ref, w, &left, &right)?;
        }
        let ws: &Wheelset = &self.model.wheelsets[w];
        let sc = &mut self.scratch;
        let wheels = &sc.wheelsets[w].wheels;
        let l = &mut sc.loads[ws.body];
        l.lateral += wheels[0].force[1] + wheels[1].force[1];
        l.yaw += wheels[0].yaw_moment + wheels[1].yaw_moment;
        sc.rail_force[w] = [-wheels[0].force[1], -wheels[1].force[1]];
        Ok(())
    }

    /// The weighted sum of the contact evaluations of every pair of point sets of the two
    /// wheels, into the wheelset's state.
    fn blended_contact(
        &mut self,
        s_ref: f64,
        w: usize,
        left: &SideLookup,
        right: &SideLookup,
    ) -> Result<(), DynamicsError> {
        let weights = [left, right].map(|l| [1.0 - l.weight_second, l.weight_second]);
        let dominant = [left, right].map(|l| usize::from(l.weight_second > 0.5));
        let mut merged = [WheelResult::default(); 2];
        let mut load = [0.0; 2];
        for a in 0..2 {
            for b in 0..2 {
                let weight = weights[0][a] * weights[1][b];
                if weight == 0.0 {
                    continue;
                }
                let q = self.contact_of_sets(s_ref, w, [&left.sets[a], &right.sets[b]], true)?;
                let is_dominant = [a, b] == dominant;
                let wheels = &self.scratch.blend_buffer;
                for k in 0..2 {
                    merged[k].add_weighted(&wheels[k], weight, is_dominant);
                    load[k] += weight * q[k];
                }
            }
        }
        self.scratch.wheelsets[w].wheels = merged;
        self.scratch.wheelsets[w].input.vertical_load = load;
        Ok(())
    }

    /// The contact of wheelset `w` with the given point sets [left, right]: the wheel loads
    /// from the vertical and roll balance with the touching points' lateral positions, then
    /// the normal and tangential forces, into the wheelset's state (or, `into_buffer`, the
    /// blend's buffer: written in place, since a wheel result of up to
    /// [`MAX_WHEEL_PATCHES`](super::wheel_forces::MAX_WHEEL_PATCHES) patches is ≈ 5 kB);
    /// returns the wheel loads Q (N).
    fn contact_of_sets(
        &mut self,
        s_ref: f64,
        w: usize,
        points: [&SidePoints; 2],
        into_buffer: bool,
    ) -> Result<[f64; 2], DynamicsError> {
        let ws: &Wheelset = &self.model.wheelsets[w];
        let body = &self.model.bodies[ws.body];
        let frame = self.scratch.frames[ws.body];
        let sc = &mut self.scratch;
        let mut input = sc.wheelsets[w].input;
        let wheels = if into_buffer {
            &mut sc.blend_buffer
        } else {
            &mut sc.wheelsets[w].wheels
        };
        let offsets = sc
            .solver
            .prepare(points, &input, self.static_wheel_load[w], wheels)
            .map_err(|e| contact_error(self.model, s_ref, w, e))?;
        let weight = body.mass_kg * GRAVITY_MPS2;
        let lateral_apparent = body.mass_kg * apparent_lateral(&frame, self.settings.speed_mps);
        let load = weight - sc.vertical[w];
        let moment = sc.moment[w] - frame.y * weight - body.cog_height_m * lateral_apparent;
        let (y_left, y_right) = (frame.y + offsets[0], frame.y + offsets[1]);
        let q_left = (-moment - y_right * load) / (y_left - y_right);
        let q = [q_left, load - q_left];
        let limit = WHEEL_LIFT_FRACTION * self.static_wheel_load[w];
        for side in Side::BOTH {
            if q[side.index()].is_nan() || q[side.index()] <= limit {
                return Err(DynamicsError::WheelLift {
                    distance_m: s_ref,
                    wheelset: w,
                    name: body.name.clone(),
                    side,
                    q_n: q[side.index()],
                    static_n: self.static_wheel_load[w],
                });
            }
        }
        input.vertical_load = q;
        sc.solver
            .resolve(&input, wheels)
            .map_err(|e| contact_error(self.model, s_ref, w, e))?;
        Ok(q)
    }

    fn accelerations(&mut self, state: &DVector<f64>, out: &mut DVector<f64>) {
        let n = self.layout.positions;
        let v = self.settings.speed_mps;
        for k in 0..n {
            out[k] = state[n + k];
        }
        for (b, body) in self.model.bodies.iter().enumerate() {
            let i = self.layout.body_start[b];
            let frame = &self.scratch.frames[b];
            let load = &self.scratch.loads[b];
            out[n + i] = load.lateral / body.mass_kg + apparent_lateral(frame, v);
            let mut yaw_moment = load.yaw - body.inertia.yaw * v * v * frame.track.curvature_rate;
            match self.body_wheelset[b] {
                Some(w) => {
                    let wheels = &self.scratch.wheelsets[w].wheels;
                    let spin_momentum = match self.model.wheelsets[w].axle {
                        AxleKind::Solid => body.inertia.pitch * wheels[0].spin_rate,
                        AxleKind::Independent => {
                            body.inertia.pitch * (wheels[0].spin_rate + wheels[1].spin_rate)
                        }
                    };
                    yaw_moment -= spin_momentum * frame.roll_rate;
                }
                None => out[n + i + 2] = load.roll / body.inertia.roll,
            }
            out[n + i + 1] = yaw_moment / body.inertia.yaw;
        }
        if let (Some(start), Some(flex)) =
            (self.layout.rail_start, &self.settings.track_flexibility)
        {
            let (k, c, m) = (
                flex.stiffness_mn_per_m * 1e6,
                flex.damping_kns_per_m * 1e3,
                flex.mass_kg,
            );
            for w in 0..self.model.wheelsets.len() {
                for side in 0..2 {
                    let j = start + 2 * w + side;
                    out[n + j] =
                        (-k * state[j] - c * state[n + j] + self.scratch.rail_force[w][side]) / m;
                }
            }
        }
    }
}

/// In-plane apparent acceleration of a body's frame (m/s², > 0 to the left):
/// g sin β − V²κ cos β.
pub fn apparent_lateral(frame: &BodyFrame, speed: f64) -> f64 {
    let (sin, cos) = frame.track.bank.sin_cos();
    GRAVITY_MPS2 * sin - speed * speed * frame.track.curvature * cos
}

fn contact_error(model: &VehicleModel, s: f64, w: usize, source: ContactError) -> DynamicsError {
    DynamicsError::Contact {
        distance_m: s,
        wheelset: w,
        name: model.bodies[model.wheelsets[w].body].name.clone(),
        source,
    }
}
