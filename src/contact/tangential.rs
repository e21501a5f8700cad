//! The closed set of tangential contact models and their dispatch; the problem and its
//! result, with the sign conventions every model follows, are in [`super::patch_problem`].

use serde::{Deserialize, Serialize};

use super::error::ContactError;
use super::fastrip::{fastrip, FastripOptions};
use super::fastsim::{fastsim, FastsimOptions};
use super::local::LocalSolution;
use super::patch_problem::{PatchProblem, TangentialForces};
use super::polach::{polach, PolachParams};
use super::she::{kalker_linear, shen_hedrick_elkins};

/// Tangential contact models (closed set; serde-tagged by `model`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "model", rename_all = "snake_case", deny_unknown_fields)]
pub enum TangentialModel {
    /// Kalker's linear theory (unbounded by friction).
    Linear,
    /// Shen–Hedrick–Elkins saturation of the linear forces.
    ShenHedrickElkins,
    /// Polach's method.
    Polach(PolachParams),
    /// FASTSIM (Kalker 1982) on a grid; local output.
    Fastsim(FastsimOptions),
    /// FaStrip (Sichani, Enblom & Berg 2016) on a grid; local output.
    Fastrip(FastripOptions),
}

impl TangentialModel {
    /// Whether the model produces a per-element local solution.
    pub fn is_local(&self) -> bool {
        matches!(
            self,
            TangentialModel::Fastsim(_) | TangentialModel::Fastrip(_)
        )
    }
}

/// Solves `problem` with `model`. Local models write their elements into `local` (its
/// buffers are reused; no allocation once they have grown to the grid size); global models
/// leave it empty.
pub fn solve_tangential(
    model: &TangentialModel,
    problem: &PatchProblem,
    local: &mut LocalSolution,
) -> Result<TangentialForces, ContactError> {
    match model {
        TangentialModel::Linear => {
            local.clear();
            kalker_linear(problem)
        }
        TangentialModel::ShenHedrickElkins => {
            local.clear();
            shen_hedrick_elkins(problem)
        }
        TangentialModel::Polach(params) => {
            local.clear();
            polach(problem, params)
        }
        TangentialModel::Fastsim(options) => fastsim(problem, options, local),
        TangentialModel::Fastrip(options) => fastrip(problem, options, local),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The model enums are closed, tagged by `model`, and round-trip through JSON.
    #[test]
    fn models_are_tagged_and_round_trip() {
        let model = TangentialModel::Fastsim(FastsimOptions::default());
        let text = serde_json::to_string(&model).unwrap();
        assert_eq!(
            text,
            r#"{"model":"fastsim","nx":20,"ny":20,"bound":"parabolic"}"#
        );
        assert_eq!(
            serde_json::from_str::<TangentialModel>(&text).unwrap(),
            model
        );
        let polach: TangentialModel = serde_json::from_str(r#"{"model":"polach"}"#).unwrap();
        assert_eq!(polach, TangentialModel::Polach(PolachParams::default()));
        assert!(serde_json::from_str::<TangentialModel>(
            r#"{"model":"fastsim","nx":20,"ny":20,"typo":1}"#
        )
        .is_err());
        let normal: crate::contact::NormalModel =
            serde_json::from_str(r#"{"model":"kik_piotrowski","penetration_scaling":0.55}"#)
                .unwrap();
        assert!(matches!(
            normal,
            crate::contact::NormalModel::KikPiotrowski(_)
        ));
    }
}
