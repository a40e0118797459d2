//! The wall's signals beside the thesis's pressure signalling ([`crate::signalling`]),
//! one file each: the shear stress of the vessel's own flow ([`shear`]), the tissue's
//! PO₂ with its O₂ compartment ([`metabolic`]), the arterial PCO₂ ([`co2`]) and the
//! perivascular nerves' activity ([`sympathetic`]). Each
//! scales a term of the signalling network and is off by default (the vessel is then
//! the thesis's, bit for bit).

pub mod co2;
pub mod metabolic;
pub mod shear;
pub mod sympathetic;
