//! Networks of vessels, a layer above [`crate::vessel`] (`docs/model-card-network.md`):
//! the network file (openBF's YAML, [`file`]) and what it means, checked once
//! ([`topology`]: segments, junctions of any number of vessels, inlets and outlets
//! with their conditions); each segment as a vessel ([`segment`]); the outlets' flow
//! relations ([`terminals`]); a myogenic bed's options ([`bed`]); the skull and the tissues ([`brain`]); and the engine that steps them as one ([`engine`]). The
//! network FMU builds on these (issue 17).

pub mod bed;
pub mod brain;
pub mod engine;
pub mod file;
pub mod inlet;
pub mod intracranial;
pub mod node_solve;
pub mod openbf;
pub mod segment;
pub mod terminals;
pub mod topology;

pub use file::FileError;
pub use topology::{Csf, Initial, Joints, Network, Node, Segment, Terminal, WallLaw};
