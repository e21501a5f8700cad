//! Building what a vehicle needs to run on a track: the contact tables of its wheelsets on
//! the track's rails (cached by the identity of their inputs, so identical wheelsets share a
//! table and a planner can keep tables across runs), and the bundled default rails.

use std::collections::HashMap;
use std::sync::Arc;

use super::error::DynamicsError;
use super::model::VehicleModel;
use super::system::VehicleContacts;
use super::wheel_rail::WheelRailTable;
use crate::contact::{GeometryParams, Material, ProfileId};
use crate::profile::standard::{uic60, RailInclination, DEFAULT_SPACING_M};
use crate::profile::Profile;

/// Depth of the gauge point below the rail top (m): 14 mm (EN 13848; REFERENCE Part 2 §3.6).
pub const GAUGE_DEPTH_M: f64 = 0.014;

/// The rails of a track: profiles (internal frame, as laid) and the gauge.
#[derive(Debug, Clone, PartialEq)]
pub struct Rails {
    /// Left and right rail profile.
    pub profiles: [Profile; 2],
    pub gauge_m: f64,
    pub inclination: RailInclination,
}

impl Rails {
    /// New UIC60 (60E1) rails at 1:40 on 1435 mm gauge (the Manchester benchmark's track).
    pub fn standard() -> Self {
        // The generator's output for its own fixed inputs; it cannot fail.
        let rail = uic60(RailInclination::OneIn40, DEFAULT_SPACING_M)
            .expect("the built-in UIC60 profile is valid");
        Self {
            profiles: [rail.clone(), rail],
            gauge_m: 1.435,
            inclination: RailInclination::OneIn40,
        }
    }
}

/// Everything a table depends on, as integers (nm and bit patterns).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct TableKey {
    pub wheels: [ProfileId; 2],
    pub rails: [ProfileId; 2],
    pub gauge_nm: i64,
    pub flange_back_nm: i64,
    pub radius_nm: i64,
    pub material_bits: [u64; 2],
}

/// Contact tables by their inputs, all built over one shift range.
#[derive(Debug, Clone)]
pub struct TableCache {
    tables: HashMap<TableKey, Arc<WheelRailTable>>,
    /// Half range of the tables it builds (m).
    half_range_m: f64,
}

impl Default for TableCache {
    /// Tables over ±[`crate::vehicle::wheel_rail::TABLE_HALF_RANGE_M`].
    fn default() -> Self {
        Self::with_half_range(crate::vehicle::wheel_rail::TABLE_HALF_RANGE_M)
    }
}

impl TableCache {
    pub fn new() -> Self {
        Self::default()
    }

    /// A cache whose tables span ±`half_range_m` (m).
    pub fn with_half_range(half_range_m: f64) -> Self {
        Self {
            tables: HashMap::new(),
            half_range_m,
        }
    }

    /// Forgets every table (the range is kept).
    pub fn clear(&mut self) {
        self.tables.clear();
    }

    /// Forgets every table built on a wheel profile other than `wheels`.
    pub fn retain_wheels(&mut self, wheels: &[ProfileId]) {
        self.tables
            .retain(|key, _| key.wheels.iter().all(|w| wheels.contains(w)));
    }

    pub fn len(&self) -> usize {
        self.tables.len()
    }

    pub fn is_empty(&self) -> bool {
        self.tables.is_empty()
    }

    /// The table for these inputs, built if not yet cached.
    pub fn table(
        &mut self,
        wheels: [&Profile; 2],
        rails: [&Profile; 2],
        params: GeometryParams,
        material: Material,
    ) -> Result<Arc<WheelRailTable>, crate::contact::ContactError> {
        let request = TableRequest {
            wheels,
            rails,
            params,
        };
        self.tables_for(&[request], material)
            .pop()
            .expect("one result per request")
    }

    /// The tables of several requests, in order: those not yet cached are built in
    /// parallel (rayon; each table is a pure function of its inputs, so the result does not
    /// depend on the thread count), each distinct key once.
    pub fn tables_for(
        &mut self,
        requests: &[TableRequest],
        material: Material,
    ) -> Vec<Result<Arc<WheelRailTable>, crate::contact::ContactError>> {
        use rayon::prelude::*;
        let keys: Vec<TableKey> = requests.iter().map(|r| r.key(material)).collect();
        let mut missing: Vec<usize> = Vec::new();
        for (i, key) in keys.iter().enumerate() {
            let seen = missing.iter().any(|&j| keys[j] == *key);
            if !self.tables.contains_key(key) && !seen {
                missing.push(i);
            }
        }
        let half_range = self.half_range_m;
        // A table whose mirror image is cached is derived from it (the right curves of a
        // symmetric vehicle are solved as mirrored left curves, issue 15); the others built.
        let mirrors: Vec<Option<Arc<WheelRailTable>>> = missing
            .iter()
            .map(|&i| self.tables.get(&keys[i].mirrored()).cloned())
            .collect();
        let built: Vec<_> = missing
            .par_iter()
            .zip(&mirrors)
            .map(|(&i, mirror)| match mirror {
                Some(m) => Ok(Arc::new(m.mirrored())),
                None => {
                    let r = &requests[i];
                    WheelRailTable::build_within(r.wheels, r.rails, r.params, material, half_range)
                        .map(Arc::new)
                }
            })
            .collect();
        let mut failed = HashMap::new();
        for (&i, table) in missing.iter().zip(built) {
            match table {
                Ok(t) => {
                    self.tables.insert(keys[i], t);
                }
                Err(e) => {
                    failed.insert(keys[i], e);
                }
            }
        }
        keys.iter()
            .map(|key| match self.tables.get(key) {
                Some(t) => Ok(Arc::clone(t)),
                None => Err(failed[key].clone()),
            })
            .collect()
    }
}

/// The inputs of one contact table.
#[derive(Debug, Clone, Copy)]
pub struct TableRequest<'a> {
    pub wheels: [&'a Profile; 2],
    pub rails: [&'a Profile; 2],
    pub params: GeometryParams,
}

impl TableKey {
    /// The key of the mirror-image wheelset (wheels and rails swapped side for side).
    fn mirrored(&self) -> Self {
        let mut out = *self;
        out.wheels.swap(0, 1);
        out.rails.swap(0, 1);
        out
    }
}

impl TableRequest<'_> {
    fn key(&self, material: Material) -> TableKey {
        let nano = |v: f64| (v * 1e9).round() as i64;
        TableKey {
            wheels: self.wheels.map(ProfileId::of),
            rails: self.rails.map(ProfileId::of),
            gauge_nm: nano(self.params.gauge_m),
            flange_back_nm: nano(self.params.flange_back_m),
            radius_nm: nano(self.params.nominal_radius_m),
            material_bits: [
                material.shear_modulus_pa.to_bits(),
                material.poisson.to_bits(),
            ],
        }
    }
}

/// The contact tables of every wheelset of `model` on `rails`.
pub fn vehicle_contacts(
    model: &VehicleModel,
    rails: &Rails,
    material: Material,
    cache: &mut TableCache,
) -> Result<VehicleContacts, DynamicsError> {
    let rail_refs = [&rails.profiles[0], &rails.profiles[1]];
    let requests: Vec<TableRequest> = model
        .wheelsets
        .iter()
        .map(|ws| TableRequest {
            wheels: [&ws.profiles[0], &ws.profiles[1]],
            rails: rail_refs,
            params: GeometryParams {
                gauge_m: rails.gauge_m,
                gauge_depth_m: GAUGE_DEPTH_M,
                flange_back_m: ws.flange_back_m,
                nominal_radius_m: ws.nominal_radius_m,
                rail_inclination: rails.inclination,
            },
        })
        .collect();
    let tables = cache
        .tables_for(&requests, material)
        .into_iter()
        .enumerate()
        .map(|(w, table)| {
            table.map_err(|source| DynamicsError::Contact {
                distance_m: f64::NAN,
                wheelset: w,
                name: model.bodies[model.wheelsets[w].body].name.clone(),
                source,
            })
        })
        .collect::<Result<Vec<_>, _>>()?;
    Ok(VehicleContacts { tables })
}
