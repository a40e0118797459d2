//! The models one binary serves through the FMI layer ([`crate::fmi::model::Model`]).
//! A master names the model by the GUID (FMI 2.0) or instantiationToken (FMI 3.0) of
//! the model description it read: each model's description has its own, so the one
//! binary packs into one FMU per model (docs/model-card.md §6a).

pub mod vessel;
pub mod windkessel;

use crate::fmi::model::Model;
use crate::fmi::status::Api;

/// A fresh instance of every model.
fn all() -> [Box<dyn Model>; 2] {
    [
        Box::new(vessel::VesselModel::default()),
        Box::new(windkessel::WindkesselModel::default()),
    ]
}

/// Every model's name and token in `api`, for the refusal of an unknown one.
pub fn tokens(api: Api) -> String {
    all()
        .iter()
        .map(|m| format!("{} {}", m.identity().name, m.token(api)))
        .collect::<Vec<_>>()
        .join(", ")
}

/// The model whose description in `api` has `token`.
pub fn by_token(api: Api, token: &str) -> Option<Box<dyn Model>> {
    all().into_iter().find(|m| m.token(api) == token)
}
