//! The circle of Willis with issue 27's human bed at each of its six cerebral outlets
//! (`networks/circle_of_willis_autoregulated.yaml`, issue 28 §4;
//! `docs/model-card-network.md` §7k): the published network
//! (`networks/circle_of_willis.yaml`) with each outlet's Windkessel replaced by a graft of
//! `networks/cerebral_bed.yaml`, scaled to its territory's share of the whole brain:
//! - the bed's generations and its Starling outlet, labelled `{outlet}.{generation}`,
//!   from the artery's end: n_parallel × share, R1 and R2 ÷ share, Cc × share, and the
//!   CSF's formation resistance ÷ share (so the six territories form the brain's CSF
//!   between them); k_E, R_o, the sinus pressure and the ICP's start are the skull's,
//!   one for all;
//! - the bed's tissue × share (its consumption, volume and blood): each territory has its
//!   own tissue, perfused by its penetrating arterioles (top-level `tissues`);
//! - the generations' `M` × the circle's `coarsen`, so that each keeps the bed's 10
//!   elements.
//!
//! The shares are Zarrinkoob et al. 2015's (J Cereb Blood Flow Metab 35:648, 94 healthy
//! adults, phase-contrast MRI; abstract, `data/cerebral_territory_flows.md`): each side's
//! MCA 21 %, ACA 12 %, PCA 8 % of the total CBF. The six carry 82 % of the brain; the
//! rest (the cerebellum and brainstem through the vertebral and basilar branches, the
//! ophthalmic and choroidal arteries) has no outlet in the 33 arteries, so the grafts are
//! 82 % of the bed. The bed's tissue is split in the same proportions (flow per unit of
//! tissue the same in every territory: a choice).

use super::lines::{block, value};
use std::error::Error;
use std::fmt::Write;

/// Each efferent artery and its territory's share of the total CBF (Zarrinkoob et al.
/// 2015, abstract: per side, MCA 21 %, ACA 12 %, PCA 8 %).
pub const SHARES: [(&str, f64); 6] = [
    ("L-ACA-A2", 0.12),
    ("R-ACA-A2", 0.12),
    ("L-MCA", 0.21),
    ("R-MCA", 0.21),
    ("L-PCA-P2", 0.08),
    ("R-PCA-P2", 0.08),
];

/// `line` with its `key`'s value (at `indent` spaces) scaled by `by`, its comment
/// replaced by `note`; other lines as they are.
fn scaled(line: &str, indent: usize, key: &str, by: f64, note: &str) -> Option<String> {
    value(line, indent, key).map(|v| format!("{}{key}: {:e} # {note}", " ".repeat(indent), v * by))
}

/// A file's lines (a vessel's block, a map's lines).
type Lines = Vec<String>;

/// The bed file's vessel blocks (its `network:` list, one block per vessel) and its
/// top-level `tissue` map's lines.
fn bed_parts(bed: &str) -> Result<(Vec<Lines>, Lines), Box<dyn Error>> {
    let lines: Vec<&str> = bed.lines().collect();
    let start = lines
        .iter()
        .position(|l| *l == "network:")
        .ok_or("the bed file has no `network:`")?;
    let mut blocks: Vec<Vec<String>> = Vec::new();
    for l in &lines[start + 1..] {
        if l.starts_with("  - label:") {
            blocks.push(Vec::new());
        }
        if let Some(b) = blocks.last_mut() {
            b.push(l.to_string());
        }
    }
    let t = lines
        .iter()
        .position(|l| *l == "tissue:")
        .ok_or("the bed file has no top-level `tissue:`")?;
    let tissue = lines[t + 1..]
        .iter()
        .take_while(|l| l.starts_with("  "))
        .map(|l| l.to_string())
        .collect();
    Ok((blocks, tissue))
}

/// The bed's vessel blocks grafted at node `from` for the artery `artery` with `share`
/// of the bed, its new nodes numbered from `next`; the generations' `M` × `coarsen`.
/// Returns the blocks' lines and the last generation's label.
fn graft(
    blocks: &[Vec<String>],
    artery: &str,
    share: f64,
    from: u32,
    next: u32,
    coarsen: u32,
) -> Result<(Vec<String>, String), Box<dyn Error>> {
    let mut out = Vec::new();
    let mut last = String::new();
    let n = blocks.len() as u32;
    for (i, block) in blocks.iter().enumerate() {
        let i = i as u32;
        let (sn, tn) = (if i == 0 { from } else { next + i - 1 }, next + i);
        let mut csf = false;
        for l in block {
            if let Some(rest) = l.strip_prefix("  - label: ") {
                let (gen, note) = rest.split_once(" #").unwrap_or((rest, ""));
                last = format!("{artery}.{}", gen.trim());
                out.push(format!("  - label: {last} #{note}"));
                continue;
            }
            // the bed's own inlet is the artery's end
            if l.starts_with("    inlet:") || l.starts_with("    Pin:") {
                continue;
            }
            if l.starts_with("    csf:") {
                csf = true;
            } else if l.starts_with("    ") && !l.starts_with("      ") {
                csf = false;
            }
            let s = share;
            let line = if let Some(v) = value(l, 4, "sn") {
                debug_assert!(v >= 1.0);
                format!("    sn: {sn}")
            } else if value(l, 4, "tn").is_some() {
                format!("    tn: {tn}")
            } else if let Some(m) = value(l, 4, "M") {
                format!(
                    "    M: {} # the bed's {m}, × the circle's coarsen",
                    m as u32 * coarsen
                )
            } else if let Some(x) = scaled(l, 4, "n_parallel", s, &format!("the bed's × {s}")) {
                x
            } else if let Some(x) =
                scaled(l, 4, "R1", 1.0 / s, &format!("Pa s/m^3: the bed's ÷ {s}"))
            {
                x
            } else if let Some(x) =
                scaled(l, 4, "R2", 1.0 / s, &format!("Pa s/m^3: the bed's ÷ {s}"))
            {
                x
            } else if let Some(x) = scaled(l, 4, "Cc", s, &format!("m^3/Pa: the bed's × {s}")) {
                x
            } else if let (true, Some(x)) = (
                csf,
                scaled(
                    l,
                    6,
                    "Rf",
                    1.0 / s,
                    &format!("Pa s/m^3: the bed's ÷ {s} (its territory's share of the CSF formed)"),
                ),
            ) {
                x
            } else {
                l.clone()
            };
            out.push(line);
        }
        if i + 1 == n && !out.iter().any(|l| l.starts_with("    outlet: starling")) {
            return Err("the bed's last generation has no `starling` outlet".into());
        }
    }
    Ok((out, last))
}

/// The circle of Willis `circle` (its text) with the bed `bed` (its text) grafted at
/// each outlet of [`SHARES`]; `header` opens the file.
pub fn with_human_beds(circle: &str, bed: &str, header: &str) -> Result<String, Box<dyn Error>> {
    let (blocks, tissue) = bed_parts(bed)?;
    let mut lines: Vec<String> = circle.lines().map(String::from).collect();
    let coarsen = lines
        .iter()
        .find_map(|l| value(l, 2, "coarsen"))
        .map_or(1, |c| c as u32);
    let last_node = lines
        .iter()
        .filter_map(|l| value(l, 4, "tn").or_else(|| value(l, 4, "sn")))
        .fold(0.0, f64::max) as u32;
    let mut next = last_node + 1;
    let mut grafts = Vec::new();
    let mut tissues = String::from(
        "# each territory's tissue: the brain's × its share, perfused by its penetrating\n# arterioles and read by its bed's metabolic signals\ntissues:\n",
    );
    for (artery, share) in SHARES {
        let range = block(&lines, artery)?;
        let to = lines[range.clone()]
            .iter()
            .find_map(|l| value(l, 4, "tn"))
            .ok_or_else(|| format!("{artery}: no tn"))? as u32;
        // its outlet's Windkessel goes: the bed closes it
        let keep: Vec<String> = lines[range.clone()]
            .iter()
            .filter(|l| {
                !(l.starts_with("    R1:")
                    || l.starts_with("    Cc:")
                    || l.starts_with("    R2:")
                    || l.starts_with("    outlet:"))
            })
            .cloned()
            .collect();
        lines.splice(range, keep);
        let (graft_lines, last) = graft(&blocks, artery, share, to, next, coarsen)?;
        next += blocks.len() as u32;
        grafts.push(format!(
            "  # {artery}'s territory: {share} of the brain's bed"
        ));
        grafts.extend(graft_lines);
        grafts.push(String::new());
        let _ = writeln!(tissues, "  # {artery}'s territory");
        for (i, l) in tissue.iter().enumerate() {
            let line = ["cmro2", "volume", "blood_volume"]
                .iter()
                .find_map(|k| scaled(l, 2, k, share, &format!("the brain's × {share}")))
                .unwrap_or_else(|| {
                    if l.trim_start().starts_with("segment:") {
                        format!("  segment: {last}")
                    } else {
                        l.clone()
                    }
                });
            let dash = if i == 0 { "- " } else { "  " };
            let _ = writeln!(tissues, "  {dash}{}", line.trim_start());
        }
    }
    let body = retitled(
        lines,
        "circle_of_willis_autoregulated",
        "periodic # from the steady state of the mean inflow, cycles until the pressures repeat\n  periodic_tolerance: 1.0e-4 # of the largest, cycle to cycle: the beds' tone and tissues drift over minutes (the metabolic signal's 367 s), 3e-5 per cycle",
        &format!("{tissues}\n"),
    );
    let mut text = format!("{header}{body}\n");
    text.push_str("\n\n");
    text.push_str(&grafts.join("\n"));
    Ok(text.trim_end().to_string() + "\n")
}

/// A network file's `lines` after its header comments, its project named `project`, its
/// `solver: initial` (and any `periodic_tolerance`) made `initial` (value and comment, and
/// any further solver lines), `before` put ahead of its `network:` list; the text without
/// trailing blank lines.
fn retitled(lines: Vec<String>, project: &str, initial: &str, before: &str) -> String {
    let body: Vec<String> = lines
        .into_iter()
        .skip_while(|l| l.starts_with('#'))
        .filter(|l| !l.trim_start().starts_with("periodic_tolerance:"))
        .map(|l| {
            if l.starts_with("project name:") {
                format!("project name: {project}")
            } else if l.trim_start().starts_with("initial:") {
                format!("  initial: {initial}")
            } else if l == "network:" {
                format!("{before}network:")
            } else {
                l
            }
        })
        .collect();
    body.join("\n").trim_end().to_string()
}

/// The arteries a whole-body model already holds (its aorta, arms and lower body): the
/// pressure-ported variant leaves them out.
const BODY: [&str; 9] = [
    "Ascendingaorta",
    "AorticarchI",
    "AorticarchII",
    "Brachiocephalic",
    "Thoracicaorta",
    "R-subclavian",
    "L-subclavian",
    "R-brachial",
    "L-brachial",
];
/// The head's inlets once those are gone: the common carotids and the vertebral arteries.
const HEAD_INLETS: [&str; 4] = [
    "L-commoncarotid",
    "R-commoncarotid",
    "R-vertebral",
    "L-vertebral",
];
/// The head's outlets besides the beds: the external carotids' Windkessels.
const FACE: [&str; 2] = ["L-ext-carotid", "R-ext-carotid"];
/// The whole-body loop's start (`examples/whole_body.py`, Smith et al. 2004; as
/// `examples/cerebral_bed_network.rs`): the aortic pressure [mmHg].
const P_AORTA_MMHG: f64 = 0.6913 * 133.338;

/// The pressure-ported variant of the autoregulated circle `text` (issue 28 §6, for a
/// whole-body model): the head's arteries from the common carotids and the vertebral
/// arteries, each given the arterial pressure, every outlet draining to the venous one;
/// the ports `p_arterial`, `p_venous` (inputs that set every inlet's and outlet's), `cbf`
/// (the six territories' inflow), `q_in` (the head's, from the aorta) and `q_venous` (all
/// its outlets' venous flow), and the skull's (`icp`, `v_csf`, `q_csf_absorbed`).
pub fn pressure_ported(text: &str, header: &str) -> Result<String, Box<dyn Error>> {
    let mut lines: Vec<String> = text.lines().map(String::from).collect();
    for label in BODY {
        let range = block(&lines, label)?;
        lines.drain(range);
    }
    let pin = format!(
        "    inlet: P\n    Pin: {:e} # Pa ({P_AORTA_MMHG:.3} mmHg): the whole-body loop's start",
        P_AORTA_MMHG * 133.322
    );
    for label in HEAD_INLETS {
        let range = block(&lines, label)?;
        // after its last key (the block ends with a blank line)
        let at = (range.start..range.end)
            .rev()
            .find(|&i| !lines[i].trim().is_empty())
            .ok_or("an empty block")?;
        lines.insert(at + 1, pin.clone());
    }
    let (beds, skull) = (SHARES.map(|(a, _)| a), SHARES[0].0);
    let list = |items: Vec<String>| format!("[{}]", items.join(", "));
    let groups = format!(
        "# ours: the ports a whole-body model wires (issue 28 §6; docs/model-card-network.md §7k)
port_groups:
  p_arterial: {} # the aortic pressure at the head's four inlets
  p_venous: {} # every outlet's venous pressure
  cbf: {} # the six territories' inflow
  q_in: {} # what the head takes from the aorta
  q_venous: {} # what all its outlets return (the CSF apart)
ports:
  icp: {skull}.penetrating.icp
  v_csf: {skull}.penetrating.v_csf
  q_csf_absorbed: {skull}.penetrating.q_csf_absorbed
  icp_compartment: {skull}.penetrating.icp_compartment
  icp_fixed: {skull}.penetrating.icp_fixed

",
        list(HEAD_INLETS.iter().map(|l| format!("{l}.p_inlet")).collect()),
        list(
            beds.iter()
                .map(|a| format!("{a}.penetrating.p_venous"))
                .chain(FACE.iter().map(|l| format!("{l}.p_venous")))
                .collect()
        ),
        list(beds.iter().map(|a| format!("{a}.pial.q_in")).collect()),
        list(HEAD_INLETS.iter().map(|l| format!("{l}.q_in")).collect()),
        list(
            beds.iter()
                .map(|a| format!("{a}.penetrating.q_venous"))
                .chain(FACE.iter().map(|l| format!("{l}.q_venous")))
                .collect()
        ),
    );
    let body = retitled(
        lines,
        "circle_of_willis_autoregulated_ports",
        "steady # the steady state of the start inputs",
        &groups,
    );
    Ok(format!("{header}{body}\n"))
}
