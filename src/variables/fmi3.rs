//! The variables only the FMI 3.0 interface has, with value references from [`FIRST_VR`]
//! on, after [`TABLE`]'s (which both interfaces share; a fixed start, so that variables
//! appended to the table later move neither): the independent variable
//! `time`, the structural parameter `n_nodes` (= n_elements + 1, the arrays' dimension)
//! and the per-node arrays along the vessel: pressure, flow, area, inner diameter and
//! the seven cell-signalling states.

use crate::params::Params;
use crate::units::Unit;
use crate::vessel::State;

/// An output array with one value per node (inlet first), internal (CGS) units.
pub struct NodeArray {
    pub name: &'static str,
    pub unit: Option<Unit>,
    pub description: &'static str,
    pub get: fn(&State, &Params) -> Vec<f64>,
}

pub const TIME: &str = "time";

/// The table's structural parameter: it sets the arrays' size (n_nodes = n_elements + 1),
/// so FMI 3.0 lets it change only before initialisation (Instantiated, Configuration
/// Mode).
pub const STRUCTURAL: &str = "n_elements";

pub fn is_structural(name: &str) -> bool {
    name == STRUCTURAL
}
pub const N_NODES: &str = "n_nodes";
pub const N_NODES_DESCRIPTION: &str =
    "Number of nodes along the vessel, n_elements + 1: the length of the per-node arrays";

macro_rules! signalling {
    ($name:literal, $i:literal, $what:literal) => {
        NodeArray {
            name: $name,
            unit: None,
            description: concat!(
                "Cell signalling at each node: ",
                $what,
                " (xi",
                $i,
                "; the vessel's one state at every node when tone_mode = 0)"
            ),
            get: |s, _| signalling_at_nodes(s, $i),
        }
    };
}

/// The per-node outputs. Flows are the bed's (times n_parallel, like q_in), areas and
/// diameters one vessel's (like a_in).
pub static NODE_ARRAYS: &[NodeArray] = &[
    NodeArray {
        name: "p_nodes",
        unit: Some(Unit::Pressure),
        description: "Pressure at each node, inlet to outlet",
        get: |s, _| s.p.clone(),
    },
    NodeArray {
        name: "q_nodes",
        unit: Some(Unit::Flow),
        description: "Flow at each node, inlet to outlet (of all n_parallel vessels)",
        get: |s, p| s.q.iter().map(|q| q * p.n_parallel).collect(),
    },
    NodeArray {
        name: "a_nodes",
        unit: Some(Unit::Area),
        description: "Lumen area at each node, inlet to outlet (one vessel)",
        get: |s, _| s.a.clone(),
    },
    NodeArray {
        name: "d_inner_nodes",
        unit: Some(Unit::Length),
        description: "Inner (luminal) diameter at each node, inlet to outlet (one vessel)",
        get: |s, _| s.r_inner.iter().map(|r| 2.0 * r).collect(),
    },
    signalling!("xi0_nodes", 0, "normalised intracellular Ca2+"),
    signalling!("xi1_nodes", 1, "normalised ROK activity"),
    signalling!("xi2_nodes", 2, "normalised pHSP27"),
    signalling!("xi3_nodes", 3, "normalised pMLCP"),
    signalling!("xi4_nodes", 4, "normalised pCofilin"),
    signalling!("xi5_nodes", 5, "pLC20 fraction"),
    signalling!("xi6_nodes", 6, "G-actin fraction"),
];

/// Signalling state `i` acting at each node: one state per node when the tone is
/// node-wise (tone_mode = 1), the vessel's one state at every node when it follows the
/// inlet (tone_mode = 0).
fn signalling_at_nodes(s: &State, i: usize) -> Vec<f64> {
    (0..s.p.len())
        .map(|j| s.xi.get(j).unwrap_or(&s.xi[0])[i])
        .collect()
}

/// The first FMI 3.0-only value reference (the shared table stays below it: tested).
pub const FIRST_VR: u32 = 1000;

pub fn time_vr() -> u32 {
    FIRST_VR
}

pub fn n_nodes_vr() -> u32 {
    FIRST_VR + 1
}

/// Value reference of the `i`-th node array.
pub fn array_vr(i: usize) -> u32 {
    FIRST_VR + 2 + i as u32
}

/// One past the largest FMI 3.0 value reference.
pub fn vr_end() -> u32 {
    array_vr(NODE_ARRAYS.len())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::variables::TABLE;

    #[test]
    fn value_references_follow_the_table_and_are_unique() {
        let vars = crate::models::vessel::all_variables();
        let name = |vr| vars.iter().find(|v| v.vr == vr).map(|v| v.name.as_str());
        assert_eq!(name(time_vr()), Some(TIME));
        assert_eq!(name(n_nodes_vr()), Some(N_NODES));
        for (i, a) in NODE_ARRAYS.iter().enumerate() {
            assert_eq!(name(array_vr(i)), Some(a.name));
            assert!(super::super::by_name(a.name).is_none());
        }
        assert!(name(vr_end()).is_none());
        assert!(
            (TABLE.len() as u32) < FIRST_VR,
            "the shared table reaches FIRST_VR"
        );
        assert!(name(TABLE.len() as u32).is_none() && name(FIRST_VR - 1).is_none());
        assert!(vars.windows(2).all(|w| w[0].vr < w[1].vr), "sorted by vr");
    }

    #[test]
    fn arrays_have_one_value_per_node() {
        let p = Params::default();
        let v = crate::vessel::Vessel::new(p).unwrap();
        for a in NODE_ARRAYS {
            assert_eq!(
                (a.get)(v.state(), &p).len(),
                p.numerics.n_elements as usize + 1
            );
        }
    }
}
