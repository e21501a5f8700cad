//! The operation model as written in the fleet file's `[operation]` table (TOML,
//! `deny_unknown_fields`; times in minutes, hours of day 0–23).
//!
//! States of the semi-Markov chain are **routes**: node paths over the network (a line run
//! from terminus to terminus, a short working, a depot move). The chain jumps from route to
//! route with the transition matrix P; the sojourn in a route is the time from its start to
//! the start of the next route (running, dwells and the layover after it).
//!
//! ```toml
//! [operation]
//! initial = { out = 1.0 }          # first state when there is no service pattern
//!
//! [[operation.route]]
//! id = "out"
//! nodes = ["SMN", "VAL", "VCO"]
//! sojourn = { distribution = "gamma", shape = 30.0, scale_min = 1.0 }
//!
//! [operation.transition]           # rows of P over the line routes; p_ij in [0, 1]
//! out = { back = 1.0 }
//! back = { out = 0.9, short = { p = 0.1, sojourn = { distribution = "deterministic", value_min =
//! 20.0 } } }
//!
//! [operation.service]              # optional daily pattern (else vehicles run all day)
//! vehicles_in_service = [0, 0, 0, 0, 0, 6, 12, …]   # 24 values, hour of day 0–23
//! pull_out = "depot_out"           # route from the depot into the line
//! entry = { back = 1.0 }           # state entered after pulling out
//! pull_in = ["depot_in"]           # routes back to the depot
//! ```
//!
//! Sojourn distributions (`distribution = …`): `exponential` (mean_min), `gamma` (shape,
//! scale_min), `lognormal` (median_min, sigma of ln t), `weibull` (shape, scale_min),
//! `deterministic` (value_min), `empirical` (values_min, optional weights). A transition may
//! override its row's route sojourn: Q_ij(t) = p_ij F_ij(t).

use std::collections::BTreeMap;

use serde::Deserialize;

/// `[operation]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OperationSpec {
    #[serde(rename = "route", default)]
    pub routes: Vec<RouteSpec>,
    #[serde(default)]
    pub transition: BTreeMap<String, BTreeMap<String, TransitionSpec>>,
    #[serde(default)]
    pub initial: Option<BTreeMap<String, f64>>,
    #[serde(default)]
    pub service: Option<ServiceSpec>,
}

/// `[[operation.route]]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RouteSpec {
    pub id: String,
    pub nodes: Vec<String>,
    pub sojourn: SojournSpec,
}

/// One entry of a row of P: a probability, or a probability with its own sojourn.
#[derive(Debug, Clone, Deserialize)]
#[serde(untagged)]
pub enum TransitionSpec {
    Probability(f64),
    WithSojourn { p: f64, sojourn: SojournSpec },
}

/// Sojourn-time distribution, minutes in the keys.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(tag = "distribution", rename_all = "snake_case", deny_unknown_fields)]
pub enum SojournSpec {
    Exponential {
        mean_min: f64,
    },
    Gamma {
        shape: f64,
        scale_min: f64,
    },
    Lognormal {
        median_min: f64,
        sigma: f64,
    },
    Weibull {
        shape: f64,
        scale_min: f64,
    },
    Deterministic {
        value_min: f64,
    },
    Empirical {
        values_min: Vec<f64>,
        #[serde(default)]
        weights: Option<Vec<f64>>,
    },
}

/// `[operation.service]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ServiceSpec {
    pub vehicles_in_service: Vec<u32>,
    pub pull_out: String,
    pub entry: BTreeMap<String, f64>,
    pub pull_in: Vec<String>,
}
