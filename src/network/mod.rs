//! Networks of vessels, a layer above [`crate::vessel`] (`docs/model-card-network.md`):
//! the network file (openBF's YAML, [`file`]) and what it means, checked once
//! ([`topology`]: segments, junctions of any number of vessels, inlets and outlets
//! with their conditions). The engine that steps a whole network as one FMU builds on
//! these (issue 17).

pub mod file;
pub mod segment;
pub mod topology;

pub use file::FileError;
pub use topology::{Network, Node, Segment, Terminal, WallLaw};
