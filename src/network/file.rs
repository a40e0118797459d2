//! The network file: openBF's YAML format (the keys its example networks use, SI
//! units, `docs/model-card-network.md` §1), plus keys of ours for the wall law and the
//! myogenic beds. Every value keeps the line it was read from, so that a wrong file is
//! refused with the line and the reason ([`super::topology`] checks what the file means).

use marked_yaml::Spanned;
use serde::Deserialize;
use std::collections::HashMap;

/// A number, text or count with the line it was read from.
pub type At<T> = Spanned<T>;

/// The line of a value (1-based; 0 if unknown).
pub fn line<T>(v: &At<T>) -> usize {
    v.span().start().map_or(0, |m| m.line())
}

/// The whole file.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NetworkFile {
    #[serde(rename = "project name")]
    pub project_name: Option<At<String>>,
    /// openBF's current syntax ([`super::openbf`]): `project_name`, the top-level
    /// `inlet_file` (the inlet vessel's, at node 1), and its output keys (read, not used).
    #[serde(rename = "project_name")]
    pub project_name_v2: Option<At<String>>,
    pub inlet_file: Option<At<String>>,
    pub write_results: Option<Vec<At<String>>>,
    pub output_directory: Option<At<String>>,
    pub blood: Option<BloodFile>,
    /// openBF's explicit solver (Courant number, cycles, output, convergence): read and
    /// not used (the engine steps implicitly, model-card-network §1); our `dt_max` and
    /// `coarsen` are used.
    pub solver: Option<SolverFile>,
    #[serde(deserialize_with = "vessels")]
    pub network: Vec<VesselFile>,
    /// Ours: fixed names for generated variables, `name: generated` (e.g. `cbf:
    /// pial.q_in`), so that a lumped modeller can wire the FMU without reading the file.
    pub ports: Option<HashMap<At<String>, At<String>>>,
    /// Ours: a name for several generated variables of one kind and unit (e.g. `p_venous:
    /// [a.p_venous, b.p_venous]`): an input that sets them all, or an output that is their
    /// sum.
    pub port_groups: Option<HashMap<At<String>, Vec<At<String>>>>,
    /// Ours: one tissue a bed's segments perfuse in series (its O₂ compartment, read
    /// by the metabolic signals in series up to `segment`), perfused by the flow out of it.
    pub tissue: Option<SharedTissueFile>,
    /// Ours: several such tissues (a network of beds, each its territory's).
    pub tissues: Option<Vec<SharedTissueFile>>,
}

/// The `network` list, refused where it stands when it lists no vessel.
fn vessels<'de, D: serde::Deserializer<'de>>(d: D) -> Result<Vec<VesselFile>, D::Error> {
    let v = Vec::<VesselFile>::deserialize(d)?;
    if v.is_empty() {
        return Err(serde::de::Error::custom("`network` lists no vessel"));
    }
    Ok(v)
}

/// `tissue:` at the top level: a bed's whole tissue (as a bed's `tissue` map) and the
/// segment whose outflow perfuses it.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SharedTissueFile {
    pub cmro2: At<f64>,
    pub volume: At<f64>,
    pub blood_volume: At<f64>,
    pub segment: At<String>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BloodFile {
    pub rho: At<f64>,
    pub mu: At<f64>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SolverFile {
    #[serde(rename = "Ccfl")]
    pub ccfl: Option<At<f64>>,
    pub cycles: Option<At<f64>>,
    pub jump: Option<At<f64>>,
    #[serde(rename = "convergence tolerance", alias = "convergence_tolerance")]
    pub convergence_tolerance: Option<At<f64>>,
    /// Ours: the network FMU's default internal step [s] (its `dt_max` parameter's start).
    pub dt_max: Option<At<f64>>,
    /// Ours: every vessel's `M` divided by this, at least one element (the grid of a
    /// convergence study, with the published `M` kept as published).
    pub coarsen: Option<At<u32>>,
    /// Ours: how the network FMU starts, `rest` (uniform at `p_initial`, no flow; the
    /// default) or `steady` (the steady state of the start inputs).
    pub initial: Option<At<String>>,
    /// Ours: the periodic start's criterion, the largest change of a node pressure from
    /// one cycle's end to the next over the largest pressure (default 10⁻⁶).
    pub periodic_tolerance: Option<At<f64>>,
    /// Ours: what is continuous across a joint of two vessels, `static` pressure (the
    /// default) or `total` pressure, P + ρu²/2 (as openBF's joints).
    pub joints: Option<At<String>>,
}

/// One vessel (a segment between nodes `sn` and `tn`).
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct VesselFile {
    pub label: At<String>,
    pub sn: At<u32>,
    pub tn: At<u32>,
    /// Length [m].
    #[serde(rename = "L")]
    pub length: At<f64>,
    /// Young's modulus [Pa] (the linear-elastic wall).
    #[serde(rename = "E")]
    pub young: Option<At<f64>>,
    /// Lumen radius at zero transmural pressure [m]: uniform, or proximal and distal.
    #[serde(rename = "R0")]
    pub r0: Option<At<f64>>,
    #[serde(rename = "Rp")]
    pub rp: Option<At<f64>>,
    #[serde(rename = "Rd")]
    pub rd: Option<At<f64>>,
    /// Wall thickness [m] (else from the radius).
    pub h0: Option<At<f64>>,
    /// Number of elements.
    #[serde(rename = "M")]
    pub elements: Option<At<u32>>,
    /// External pressure [Pa].
    #[serde(rename = "Pext")]
    pub p_ext: Option<At<f64>>,
    /// `Q` (a given flow) or `P` (a given pressure) at node `sn`.
    pub inlet: Option<At<String>>,
    #[serde(rename = "inlet file")]
    pub inlet_file: Option<At<String>>,
    #[serde(rename = "inlet number")]
    pub inlet_number: Option<At<u32>>,
    /// Ours: the start value of a `P` inlet's pressure [Pa] (0 when omitted).
    #[serde(rename = "Pin")]
    pub p_in: Option<At<f64>>,
    /// `matched`, `wk2`, `wk3`, `reflection` or `pressure` (Pout given) at node `tn`;
    /// omitted: `reflection` with Rt, `wk3` with R2, else `matched` (R1 the total
    /// resistance, Z0 in series).
    pub outlet: Option<At<String>>,
    #[serde(rename = "R1")]
    pub r1: Option<At<f64>>,
    #[serde(rename = "R2")]
    pub r2: Option<At<f64>>,
    #[serde(rename = "Cc")]
    pub cc: Option<At<f64>>,
    #[serde(rename = "Rt")]
    pub rt: Option<At<f64>>,
    #[serde(rename = "Pout")]
    pub p_out: Option<At<f64>>,
    /// openBF's keys the engine does not model (warnings, [`super::openbf`]) or honours
    /// in part (`inlet_impedance_matching`: Z0 at rest).
    pub gamma_profile: Option<At<f64>>,
    /// The older spelling (which openBF's current solver does not read).
    #[serde(rename = "gamma profile")]
    pub gamma_profile_spaced: Option<At<f64>>,
    pub inlet_impedance_matching: Option<At<bool>>,
    pub to_save: Option<At<bool>>,
    pub initial_pressure: Option<At<f64>>,
    pub initial_flow: Option<At<f64>>,
    #[serde(rename = "visco-elastic")]
    pub visco_elastic: Option<At<bool>>,
    pub phi: Option<At<f64>>,
    /// Ours: `linear` (the thin linear-elastic tube of 1D network models, the default
    /// for a vessel with `E`) or `hgo` (the thesis's thick wall with tone).
    pub wall: Option<At<String>>,
    /// Ours: the preset of an `hgo` segment (its wall, tone and elements).
    pub preset: Option<At<String>>,
    /// Ours: the load-free outer radius of an `hgo` segment [m] (else the preset's).
    #[serde(rename = "Rlf")]
    pub r_lf: Option<At<f64>>,
    /// ICP [Pa] around the bridging veins of a `starling` outlet: they collapse against
    /// it, so its outflow sees the larger of ICP and `Pout`.
    #[serde(rename = "ICP")]
    pub icp: Option<At<f64>>,
    /// Ours: a `starling` outlet's intracranial compartment (else its ICP is fixed).
    pub csf: Option<CsfFile>,
    /// Ours: a myogenic bed at node `tn` in place of a Windkessel.
    pub bed: Option<BedFile>,
    /// Ours: identical vessels in parallel the segment stands for (a generation of a
    /// bed; 1 when omitted).
    pub n_parallel: Option<At<f64>>,
    /// Ours: the `hgo` segment's parameters beyond its preset, by the vessel FMU's names,
    /// SI (a fitted preset's values): a number, or `true` or `false` for a Boolean.
    pub parameters: Option<HashMap<At<String>, At<String>>>,
    /// Ours: the `hgo` segment's signals, as a bed's.
    pub shear: Option<SignalFile>,
    pub metabolic: Option<SignalFile>,
    pub tissue: Option<TissueFile>,
    pub co2: Option<SignalFile>,
    pub sympathetic: Option<SympatheticFile>,
}

/// A myogenic bed: `n_parallel` self-regulated vessels of a preset, draining into their
/// own Windkessel (R1, R2, Cc as an outlet's).
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BedFile {
    pub preset: At<String>,
    pub n_parallel: At<f64>,
    #[serde(rename = "R1")]
    pub r1: Option<At<f64>>,
    #[serde(rename = "R2")]
    pub r2: Option<At<f64>>,
    #[serde(rename = "Cc")]
    pub cc: Option<At<f64>>,
    /// Ours (issue 19): the bed's options, [`super::bed`].
    pub shear: Option<SignalFile>,
    pub metabolic: Option<SignalFile>,
    pub tissue: Option<TissueFile>,
    pub co2: Option<SignalFile>,
    pub sympathetic: Option<SympatheticFile>,
}

/// `shear:`, `metabolic:` or `co2:` of a bed: the signal's pathway (shear: `pkc`, the
/// default, or `rok`; metabolic: `lc20`, the default, or `actin`; CO₂: `actin`, the
/// default, or `lc20`), K [Pa: of shear stress, PO₂ or PCO₂], n, g, and for the metabolic
/// signal its time constant tau [s] (0 when omitted).
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SignalFile {
    pub pathway: Option<At<String>>,
    #[serde(rename = "K")]
    pub k: At<f64>,
    pub n: At<f64>,
    pub gain: At<f64>,
    pub tau: Option<At<f64>>,
}

/// `sympathetic:` of a bed or an `hgo` segment: its signal's pathway (`pkc`, the default,
/// or `camp`) and gain g (`crate::signals::sympathetic`); the activity is the network's
/// `sympathetic` input.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SympatheticFile {
    pub pathway: Option<At<String>>,
    pub gain: At<f64>,
}

/// `tissue:` of a bed: the whole bed's tissue, its largest O₂ consumption [m³ O₂/s], its
/// volume and the blood in its capillaries and venules [m³]; haemoglobin's constants are
/// the FMU's defaults.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TissueFile {
    pub cmro2: At<f64>,
    pub volume: At<f64>,
    pub blood_volume: At<f64>,
}

/// `csf:` of a `starling` outlet: the intracranial compartment of Ursino & Lodi 1997,
/// SI: the elastance coefficient of its exponential pressure-volume law [1/m³], the CSF
/// formation and absorption resistances [Pa·s/m³].
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CsfFile {
    #[serde(rename = "kE")]
    pub k_e: At<f64>,
    #[serde(rename = "Rf")]
    pub r_f: At<f64>,
    #[serde(rename = "Ro")]
    pub r_o: At<f64>,
}

/// A file that cannot be used: the line (0 if unknown) and the reason.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("line {line}: {reason}")]
pub struct FileError {
    pub line: usize,
    pub reason: String,
}

impl FileError {
    pub fn at(line: usize, reason: impl Into<String>) -> FileError {
        FileError {
            line,
            reason: reason.into(),
        }
    }
}

/// Parse the text of a network file (its YAML and the keys' types).
pub fn parse(text: &str) -> Result<NetworkFile, FileError> {
    marked_yaml::from_yaml(0, text).map_err(|e| {
        let (line, reason) = match &e {
            marked_yaml::FromYamlError::ParseYaml(p) => {
                use marked_yaml::LoadError as L;
                let line = match p {
                    L::TopLevelMustBeMapping(m)
                    | L::TopLevelMustBeSequence(m)
                    | L::UnexpectedAnchor(m)
                    | L::MappingKeyMustBeScalar(m)
                    | L::UnexpectedTag(m)
                    | L::ScanError(m, _) => m.line(),
                    L::DuplicateKey(d) => d.key.span().start().map_or(0, |m| m.line()),
                };
                (line, p.to_string())
            }
            marked_yaml::FromYamlError::FromNode(n) => {
                let line = match (n.start_mark(), &**n) {
                    (Some(m), _) => m.line(),
                    // the loader gives an unknown key no position: its first use as a key
                    (None, marked_yaml::Error::UnknownFieldError(key, _, _)) => key_line(text, key),
                    // nor a missing key: the line of the mapping that lacks it
                    (None, _) => n.path().map_or(0, |p| path_line(text, p)),
                };
                // the message starts with serde's path to the key (`network[2].L: ...`)
                (line, n.to_string())
            }
        };
        FileError::at(line, reason)
    })
}

/// The line (1-based) of the value at `path` (serde's path to an error: keys joined by
/// `.`, sequence indices in `[k]`), or of the deepest value on it that the file has; 0 if
/// the text does not parse.
fn path_line(text: &str, path: &str) -> usize {
    let Ok(root) = marked_yaml::parse_yaml(0, text) else {
        return 0;
    };
    let mut node = &root;
    for part in path.split('.').filter(|p| !p.is_empty()) {
        let (key, indices) = part.split_once('[').unwrap_or((part, ""));
        let next = if key.is_empty() {
            Some(node)
        } else {
            node.as_mapping().and_then(|m| m.get_node(key))
        };
        let Some(mut next) = next else { break };
        for index in indices.split('[').map(|i| i.trim_end_matches(']')) {
            match index
                .parse()
                .ok()
                .and_then(|i| next.as_sequence()?.get_node(i))
            {
                Some(item) => next = item,
                None => break,
            }
        }
        node = next;
    }
    node.span().start().map_or(0, |m| m.line())
}

/// The first line (1-based) on which `key` is a mapping key, 0 if none.
fn key_line(text: &str, key: &str) -> usize {
    text.lines()
        .position(|l| {
            let l = l.trim_start();
            let l = l.strip_prefix("- ").unwrap_or(l);
            l.strip_prefix(key)
                .is_some_and(|rest| rest.trim_start().starts_with(':'))
        })
        .map_or(0, |i| i + 1)
}
