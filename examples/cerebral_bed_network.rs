//! Writes `networks/cerebral_bed.yaml` (issue 27 §1): the human brain's bed between the
//! arterial and the venous pressure as one network FMU, sized at the whole-body loop's
//! resting state through the network engine's own steady state
//! (`docs/model-card-network.md` §7f):
//!
//! - the generations of `examples/cerebral_bed.py` (`GENERATIONS`): pial arteries (200 µm,
//!   5 mm), precortical (60 µm, 1 mm, 194 600) and penetrating arterioles (35 µm, 1 mm,
//!   Murray's cube law from the precortical count), each n_parallel vessels of the
//!   calibrated rat-MCA preset (`presets/fitted/golding_1998_rat_mca.ssv`) scaled to its
//!   diameter at 50 mmHg (r_outer_lf = the preset's × d/d_ref);
//! - the capillaries and veins as a `starling` outlet: R1 (capillaries and venules), the
//!   veins' compliance, R2 (the bridging veins), which collapse against the ICP;
//! - sized as the glue sizes its bed: at rest (the loop's MAP and vena-caval pressure at
//!   its start, 13 % of its cardiac output) the pial arteries hold UPSTREAM_SHARE of the
//!   drop to the bed's downstream pressure, the generations below them and the outlet
//!   the rest; the pial count is the flow over one vessel's, the outlet's total
//!   resistance a secant root. R2 is the drop from the veins to the ICP over the flow.
//!
//! `cargo run --release --example cerebral_bed_network -- [--write]` prints the file (or
//! writes it). `--generations NAME` gives each generation the values `{label}.{name}` of
//! `presets/NAME.ssv` over the rat-MCA preset (a calibre fit, `python/calibrate_bed.py`),
//! `--project NAME` names the network, `--out PATH` writes it there. `--shear` puts the
//! fitted shear signal (`presets/signals/shear_bryan_2001.ssv`) on every generation and
//! sizes the bed with it (a candidate: `networks/candidates/cerebral_bed_shear.yaml`).

use self_regulated_vessel::network::engine::Engine;
use self_regulated_vessel::network::Network;
use self_regulated_vessel::params::Params;
use self_regulated_vessel::units::{Unit, MMHG};
use self_regulated_vessel::vessel::{Inputs, Signals, Vessel};
use std::error::Error;
use std::fmt::Write;

/// The whole-body loop's start (examples/whole_body.py, Smith et al. 2004): aortic and
/// vena-caval pressures from its initial volumes [mmHg] and 13 % of its output [mL/s].
const P_AO: f64 = 0.6913 * 133.338;
const P_VC: f64 = 0.0059 * 329.78;
const CEREBRAL_SHARE: f64 = 0.13;
const R_SYS: f64 = 1.0889; // mmHg s/mL
/// The arteries upstream of the 20-70 µm arterioles hold 45-50 % of the cortex's
/// resistance (Harper et al. 1984); `examples/cerebral_bed.py` UPSTREAM_SHARE.
const UPSTREAM_SHARE: f64 = 0.475;
/// A generation's diameter is the preset's active one at this pressure [mmHg].
const REFERENCE_MMHG: f64 = 50.0;
/// Both hemispheres' cortex [mm²] (Van Essen et al. 2012), one precortical arteriole per
/// mm² (Nonaka et al. 2003).
const CORTEX_MM2: f64 = 2.0 * 973e2;
/// The generations: label, diameter [µm], count (None: sized), length [m].
const GENERATIONS: [(&str, f64, Option<f64>, f64); 3] = [
    ("pial", 200.0, None, 5e-3),
    ("precortical", 60.0, Some(CORTEX_MM2), 1e-3),
    // Murray's cube law from the precortical count: × (60/35)³
    (
        "penetrating",
        35.0,
        Some(CORTEX_MM2 * 216e3 / 42_875.0),
        1e-3,
    ),
];
/// The microcirculation's compliance, as the glue's Windkessel [mL/mmHg].
const COMPLIANCE: f64 = 0.02;
/// The intracranial compartment (Ursino & Lodi 1997, `data/intracranial_ursino_lodi.csv`):
/// elastance coefficient [1/mL], CSF formation and absorption resistances [mmHg s/mL].
const K_E: f64 = 0.11;
const R_F: f64 = 2380.0;
const R_O: f64 = 526.3;
/// ICP at rest [mmHg] (the first guess of the compartment's) and the drop from the
/// cerebral veins to it [mmHg]
/// (`data/intracranial_ursino_lodi.csv`: P_ic 9.5 of Ursino & Lodi 1997, P_v 14.1 of
/// Ursino & Giannessi 2010; both read in public code that copies the papers' tables).
const ICP: f64 = 9.5;
const VENOUS_DROP: f64 = 14.1 - 9.5;

/// The brain's volume [mL] and consumption [mL O₂/s] (`examples/cerebral_bed.py`
/// BRAIN_ML and BRAIN_TISSUE: 717 mL/min of CBF at 58 mL/100 mL/min, CMRO₂ 156 µmol/100
/// mL/min), and the blood in its capillaries and venules (3 %).
const BRAIN_ML: f64 = 717.0 / 58.0 * 100.0;
const CMRO2: f64 = 156e-3 * 22.4 / 100.0 * BRAIN_ML / 60.0;

/// The parameters (name, SI value; a Boolean 0 or 1) of the SSV file `name` in `presets/`.
fn ssv(name: &str) -> Result<Vec<(String, f64)>, Box<dyn Error>> {
    let path = format!("{}/presets/{name}.ssv", env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(path)?;
    let mut out = Vec::new();
    let mut name = None;
    let mut reader = quick_xml::Reader::from_str(&text);
    loop {
        match reader.read_event()? {
            quick_xml::events::Event::Start(e) | quick_xml::events::Event::Empty(e) => {
                for a in e.attributes() {
                    let a = a?;
                    let v = a.unescape_value()?.to_string();
                    match (e.name().as_ref(), a.key.as_ref()) {
                        (b"ssv:Parameter", b"name") => name = Some(v),
                        (b"ssv:Real" | b"ssv:Integer", b"value") => {
                            out.push((name.take().ok_or("a value without a name")?, v.parse()?))
                        }
                        (b"ssv:Boolean", b"value") => out.push((
                            name.take().ok_or("a value without a name")?,
                            (v == "true") as u8 as f64,
                        )),
                        _ => {}
                    }
                }
            }
            quick_xml::events::Event::Eof => return Ok(out),
            _ => {}
        }
    }
}

/// The Starling outlet's lines: R1, R2 [SI], the ICP at rest [mmHg].
fn starling(r1: f64, r2: f64, icp: f64) -> String {
    let (p, c) = (MMHG * 0.1, COMPLIANCE * 1e-6 / (MMHG * 0.1));
    let si = |r: f64| r * p / 1e-6;
    format!(
        "    outlet: starling # the capillaries (R1), the veins (Cc), the bridging veins (R2)\n    R1: {r1:e} # Pa s/m^3\n    R2: {r2:e} # Pa s/m^3\n    Cc: {c:e} # m^3/Pa ({COMPLIANCE} mL/mmHg)\n    Pout: {:e} # Pa ({P_VC:.3} mmHg)\n    ICP: {:e} # Pa ({icp:.3} mmHg): the compartment's steady state at rest, and icp_fixed\n    csf: # Ursino & Lodi 1997 (data/intracranial_ursino_lodi.csv)\n      kE: {:e} # 1/m^3 ({K_E} /mL)\n      Rf: {:e} # Pa s/m^3 ({R_F} mmHg s/mL)\n      Ro: {:e} # Pa s/m^3 ({R_O} mmHg s/mL)\n",
        P_VC * p,
        icp * p,
        K_E * 1e6,
        si(R_F),
        si(R_O),
    )
}

/// A fitted signal's map for a segment (`shear`, `metabolic` or `co2`), from its SSV's values
/// `set` with the segment's half-activation from the bed's own fit `bed` (the bed FMU's
/// `{label}.k_po2_met`, `{label}.k_co2`) where that names it.
fn signal_map(
    what: &str,
    set: &[(String, f64)],
    bed: &[(String, f64)],
    label: &str,
) -> Result<String, Box<dyn Error>> {
    let get = |name: &str| {
        let tuned = format!("{label}.{name}");
        bed.iter()
            .find(|(n, _)| *n == tuned)
            .or_else(|| set.iter().find(|(n, _)| n == name))
            .map(|(_, v)| *v)
            .ok_or_else(|| format!("{name} is not in the {what} signal set"))
    };
    Ok(match what {
        "shear" => format!(
            "    shear: {{pathway: {}, K: {:e}, n: {:e}, gain: {:e}}} # presets/signals/shear_bryan_2001.ssv\n",
            ["pkc", "rok"][get("shear_pathway")? as usize],
            get("k_shear")?,
            get("n_shear")?,
            get("gain_shear")?
        ),
        "metabolic" => format!(
            "    metabolic: {{pathway: {}, K: {:e}, n: {:e}, gain: {:e}, tau: {:e}}} # presets/signals/metabolic_harris_2013.ssv, K: cerebral_bed_signals.ssv\n",
            ["lc20", "actin"][get("met_pathway")? as usize],
            get("k_po2_met")?,
            get("n_po2_met")?,
            get("gain_met")?,
            get("tau_met")?
        ),
        _ => format!(
            "    co2: {{pathway: {}, K: {:e}, n: {:e}, gain: {:e}}} # presets/signals/co2_awake.ssv, K: cerebral_bed_signals.ssv\n",
            ["lc20", "actin"][get("co2_pathway")? as usize],
            get("k_co2")?,
            get("n_co2")?,
            get("gain_co2")?
        ),
    })
}

/// The sympathetic signal's pathway in the bed: the cAMP one (docs/model-card-network.md
/// §7i: the PKC drive fully on constricts the pial arteries by 7.2 % in the bed, short of
/// the 13.1 % the cat data ask for).
const SYMPATHETIC_PATHWAY: &str = "camp";

/// Each generation's signal maps (by label): the metabolic and CO₂ signals of their
/// SSVs with the bed's own half-activations (`presets/signals/cerebral_bed_signals.ssv`,
/// examples/fit_bed_signals.py), and the sympathetic signal where its set
/// (`sympathetic_cat.ssv`) gives the generation a gain. The sympathetic signal acts only
/// with nerve activity, none at the sizing's rest.
fn signal_maps(with_shear: bool) -> Result<Vec<(String, String)>, Box<dyn Error>> {
    let shear = ssv("signals/shear_bryan_2001")?;
    let (met, co2) = (
        ssv("signals/metabolic_harris_2013")?,
        ssv("signals/co2_awake")?,
    );
    let (bed, sympathetic) = (
        ssv("signals/cerebral_bed_signals")?,
        ssv("signals/sympathetic_cat")?,
    );
    GENERATIONS
        .iter()
        .map(|&(label, ..)| {
            let mut lines = if with_shear {
                signal_map("shear", &shear, &[], label)?
            } else {
                String::new()
            };
            lines += &signal_map("metabolic", &met, &bed, label)?;
            lines += &signal_map("co2", &co2, &bed, label)?;
            if let Some((_, g)) = sympathetic
                .iter()
                .find(|(n, _)| *n == format!("{label}.gain_sympathetic"))
            {
                let _ = writeln!(
                    lines,
                    "    sympathetic: {{pathway: {SYMPATHETIC_PATHWAY}, gain: {g:e}}} # presets/signals/sympathetic_cat.ssv"
                );
            }
            Ok((label.to_string(), lines))
        })
        .collect()
}

/// The network file of the generations `gens` (index, count, Rlf [m]) in series, the
/// first with a pressure inlet at `p_in` [mmHg], the last closed by `outlet` (its lines);
/// each segment with its preset's `parameters` (by generation index) and its `signals`
/// maps (by label).
fn text(
    parameters: &[Preset],
    gens: &[(usize, f64, f64)],
    p_in: f64,
    outlet: &str,
    header: &str,
    signals: &[(String, String)],
) -> String {
    let mut s = String::from(header);
    s.push_str("network:\n");
    for (i, &(k, n, rlf)) in gens.iter().enumerate() {
        let (label, d, _, len) = GENERATIONS[k];
        let _ = write!(
            s,
            "  - label: {label} # {d} µm at {REFERENCE_MMHG} mmHg\n    sn: {}\n    tn: {}\n    L: {len:e}\n    M: 10\n    wall: hgo\n    preset: baseline\n    Rlf: {rlf:e} # m\n    n_parallel: {n:e}\n    parameters: # {}\n",
            i + 1,
            i + 2,
            parameters[k].source
        );
        for (name, v) in &parameters[k].values {
            let _ = writeln!(s, "      {name}: {v:e}");
        }
        if let Some((_, lines)) = signals.iter().find(|(l, _)| l == label) {
            s.push_str(lines);
        }
        if i == 0 {
            let _ = writeln!(
                s,
                "    inlet: P\n    Pin: {:e} # Pa ({p_in:.3} mmHg): the start",
                p_in * MMHG * 0.1
            );
        }
        if i + 1 == gens.len() {
            s.push_str(outlet);
        }
    }
    s
}

/// The steady inflow [mL/s] of the network `text` at its start values (its pressure
/// ends' `Pin` and `Pout`), and its ICP [mmHg] (NaN without a skull).
/// With `po2` [mmHg], the tissue PO₂ its segments' metabolic signals read (a network
/// without its own tissue). Also the tissue PO₂ [mmHg] of its own tissue (NaN: none).
fn inflow(text: &str, po2: Option<f64>) -> Result<(f64, f64, f64), Box<dyn Error>> {
    let net = Network::parse(text)?;
    let given = net.given_start();
    let mut e = Engine::new(net, &Params::default(), 1e-3)?;
    for k in 0..e.network().segments.len() {
        let d = Signals::default();
        let p_o2_tissue = po2.map_or(d.p_o2_tissue, |p| p * MMHG);
        e.set_signals(k, Signals { p_o2_tissue, ..d });
    }
    e.at_rest(0.0)?;
    e.steady(&|n| given.get(&n).copied().unwrap_or(0.0))?;
    let icp = e.skull().map_or(f64::NAN, |s| s.icp / MMHG);
    let tissue = e.shared_tissue().first().map_or(f64::NAN, |t| t.po2 / MMHG);
    Ok((e.flow(0, 0), icp, tissue))
}

/// The top-level `tissue` map: the brain's, perfused by the penetrating arterioles.
fn tissue_block() -> String {
    format!(
        "# the brain's tissue, one O2 compartment perfused by the bed's outflow, which every
# generation's metabolic signal reads (examples/cerebral_bed.py BRAIN_TISSUE)
tissue:
  cmro2: {:e} # m^3 O2/s
  volume: {:e} # m^3
  blood_volume: {:e} # m^3
  segment: penetrating

",
        CMRO2 * 1e-6,
        BRAIN_ML * 1e-6,
        0.03 * BRAIN_ML * 1e-6
    )
}

/// A generation's preset: the parameters its segment sets (name, SI value) and their
/// source.
struct Preset {
    values: Vec<(String, f64)>,
    source: String,
}

impl Preset {
    /// The preset's load-free outer radius [m] and its active inner diameter [cm] at
    /// REFERENCE_MMHG without flow (the baseline vessel with these values).
    fn reference(&self) -> Result<(f64, f64), Box<dyn Error>> {
        let mut base = Params::default();
        for (name, v) in &self.values {
            let (_, var) = self_regulated_vessel::variables::by_name(name).ok_or("a parameter")?;
            let self_regulated_vessel::variables::Role::Parameter { set, .. } = var.role else {
                return Err(format!("{name} is not a parameter").into());
            };
            set(&mut base, v / var.si_per_cgs());
        }
        base.windkessel.enabled = false;
        let mut v = Vessel::new(base)?;
        let p_ref = REFERENCE_MMHG * MMHG;
        v.initialize(&Inputs {
            p_in: p_ref,
            p_out: p_ref,
            ..Inputs::default()
        })?;
        let r_lf = Unit::Length.si_per_cgs() * base.geometry.r_outer_lf;
        Ok((r_lf, v.outputs().d_inner_mean))
    }
}

/// Each generation's preset: the calibrated rat-MCA one
/// (`presets/fitted/golding_1998_rat_mca.ssv`), with the values `{label}.{name}` of the
/// SSV `presets/{generations}.ssv` (a calibre fit, `python/calibrate_bed.py`) in place of
/// its own or after them.
fn presets(generations: Option<&str>) -> Result<Vec<Preset>, Box<dyn Error>> {
    let fit = ssv("fitted/golding_1998_rat_mca")?;
    let by_label = generations.map(ssv).transpose()?.unwrap_or_default();
    Ok(GENERATIONS
        .iter()
        .map(|&(label, ..)| {
            let own: Vec<(String, f64)> = by_label
                .iter()
                .filter_map(|(n, v)| Some((n.strip_prefix(&format!("{label}."))?.to_string(), *v)))
                .collect();
            let mut values = fit.clone();
            for (name, v) in &own {
                match values.iter_mut().find(|(n, _)| n == name) {
                    Some(slot) => slot.1 = *v,
                    None => values.push((name.clone(), *v)),
                }
            }
            let source = match (own.is_empty(), generations) {
                (false, Some(g)) => {
                    format!("presets/fitted/golding_1998_rat_mca.ssv, presets/{g}.ssv")
                }
                _ => "presets/fitted/golding_1998_rat_mca.ssv".to_string(),
            };
            Preset { values, source }
        })
        .collect())
}

/// The value after `flag` on the command line.
fn arg(flag: &str) -> Option<String> {
    let args: Vec<String> = std::env::args().collect();
    args.iter()
        .position(|a| a == flag)
        .and_then(|i| args.get(i + 1).cloned())
}

fn main() -> Result<(), Box<dyn Error>> {
    let generations = arg("--generations");
    let project = arg("--project").unwrap_or_else(|| "cerebral_bed".into());
    let fit = presets(generations.as_deref())?;
    let with_shear = std::env::args().any(|a| a == "--shear");
    let signals = signal_maps(with_shear)?;
    // each preset scaled to its generation's diameter at REFERENCE_MMHG
    let refs = fit
        .iter()
        .map(Preset::reference)
        .collect::<Result<Vec<_>, _>>()?;
    let rlf = |k: usize| refs[k].0 * GENERATIONS[k].1 * 1e-4 / refs[k].1;
    let q_bed = CEREBRAL_SHARE * (P_AO - P_VC) / R_SYS;
    let si = |r_mmhg_s_ml: f64| r_mmhg_s_ml * MMHG * 0.1 / 1e-6;
    let r2 = VENOUS_DROP / q_bed;
    // the generations below the pial arteries and the outlet carry q_bed from p_mid
    let down: Vec<(usize, f64, f64)> = (1..GENERATIONS.len())
        .map(|k| (k, GENERATIONS[k].2.expect("counted"), rlf(k)))
        .collect();
    // the ICP is the compartment's steady state, which the sizing moves: a fixed point
    let (mut icp, mut r1, mut p_down, mut p_mid) = (ICP, 0.0, 0.0, 0.0);
    let mut tissue_po2 = f64::NAN;
    for round in 0.. {
        p_down = icp.max(P_VC);
        p_mid = p_down + (1.0 - UPSTREAM_SHARE) * (P_AO - p_down);
        let q_down = |r1: f64| -> Result<(f64, f64, f64), Box<dyn Error>> {
            let t = text(
                &fit,
                &down,
                p_mid,
                &starling(si(r1), si(r2), icp),
                &tissue_block(),
                &signals,
            );
            inflow(&t, None)
        };
        let (mut x0, mut x1) = (
            0.5 * (p_mid - p_down) / q_bed,
            0.4 * (p_mid - p_down) / q_bed,
        );
        let (mut f0, mut f1) = (q_down(x0)?.0 / q_bed - 1.0, q_down(x1)?.0 / q_bed - 1.0);
        for _ in 0..40 {
            if f1.abs() < 1e-10 {
                break;
            }
            let x2 = x1 - f1 * (x1 - x0) / (f1 - f0);
            (x0, f0, x1) = (x1, f1, x2);
            f1 = q_down(x1)?.0 / q_bed - 1.0;
        }
        if f1.abs() >= 1e-10 || round == 30 {
            return Err("sizing the outlet: no convergence".into());
        }
        r1 = x1;
        let (_, next, po2) = q_down(r1)?;
        tissue_po2 = po2;
        let done = (next - icp).abs() < 1e-9;
        icp = next;
        if done {
            break;
        }
    }
    // the pial count: the flow over one pial artery's from P_AO to p_mid, in the skull
    let one = [(0, 1.0, rlf(0))];
    let held = format!("    outlet: pressure\n    Pout: {:e}\n", p_mid * MMHG * 0.1);
    let pial = text(&fit, &one, P_AO, &held, "", &signals).replace(
        "    M: 10\n",
        &format!("    M: 10\n    Pext: {:e}\n", icp * MMHG * 0.1),
    );
    // its metabolic signal reads the tissue the generations below perfuse
    let n_pial = q_bed / inflow(&pial, Some(tissue_po2))?.0;
    let gens: Vec<(usize, f64, f64)> = std::iter::once((0, n_pial, rlf(0)))
        .chain(down.iter().copied())
        .collect();
    let d_ref = if refs.iter().all(|r| r.1 == refs[0].1) {
        format!(
            "# d_ref = {:.3} µm: the preset's active diameter at {REFERENCE_MMHG} mmHg.",
            refs[0].1 * 1e4
        )
    } else {
        let each: Vec<String> = refs.iter().map(|r| format!("{:.3}", r.1 * 1e4)).collect();
        format!(
            "# d_ref = {} µm ({}): each preset's active diameter at {REFERENCE_MMHG} mmHg.",
            each.join(" / "),
            GENERATIONS.map(|g| g.0).join(" / ")
        )
    };
    let command = match (&generations, with_shear) {
        (None, false) => "--write".into(),
        _ => format!(
            "{}{}--project {project} --out networks/candidates/{project}.yaml",
            generations
                .as_ref()
                .map_or(String::new(), |g| format!("--generations {g} ")),
            if with_shear { "--shear " } else { "" }
        ),
    };
    let header = format!(
        "# Generated by `cargo run --release --example cerebral_bed_network -- {command}`
# (examples/cerebral_bed_network.rs; docs/model-card-network.md §7f): the human brain's
# bed between the arterial and the venous pressure, the generations of
# examples/cerebral_bed.py in series, sized at the whole-body loop's start (MAP {P_AO:.3}
# mmHg, vena cava {P_VC:.3} mmHg, CBF {q_bed:.4} mL/s = 13 % of the output): the pial
# arteries hold {UPSTREAM_SHARE} of the drop to max(ICP, Pout) = {p_down:.3} mmHg (the ICP
# the steady state of the intracranial compartment), R1 the capillaries' rest (sized), R2
# the bridging veins ({VENOUS_DROP:.1} mmHg to the ICP).
{d_ref}
project name: {project}

{}
solver:
  dt_max: 1.0e-3 # s
  initial: steady # the steady state of the start inputs

blood:
  rho: 1060.0 # kg/m^3
  mu: 4.0e-3  # Pa s

# the ports' fixed names (issue 27): what a lumped modeller wires
ports:
  p_arterial: pial.p_inlet
  p_venous: penetrating.p_venous
  icp_fixed: penetrating.icp_fixed
  icp_compartment: penetrating.icp_compartment
  cbf: pial.q_in
  q_venous: penetrating.q_venous
  icp: penetrating.icp
  v_csf: penetrating.v_csf

",
        tissue_block()
    );
    let file = text(
        &fit,
        &gens,
        P_AO,
        &starling(si(r1), si(r2), icp),
        &header,
        &signals,
    );
    // the whole bed carries q_bed at rest
    let (q, icp_bed, po2) = inflow(&file, None)?;
    eprintln!(
        "d_ref {:?} µm, pial count {n_pial:.1}, R1 {r1:.5} and R2 {r2:.5} mmHg s/mL, ICP {icp:.4} mmHg; the bed carries {q:.6} mL/s (sized for {q_bed:.6}) at ICP {icp_bed:.4} mmHg, tissue PO2 {po2:.3} mmHg",
        refs.iter().map(|r| r.1 * 1e4).collect::<Vec<_>>()
    );
    let out = arg("--out").or_else(|| {
        std::env::args()
            .any(|a| a == "--write")
            .then(|| concat!(env!("CARGO_MANIFEST_DIR"), "/networks/cerebral_bed.yaml").into())
    });
    if let Some(path) = out {
        std::fs::write(&path, &file)?;
        eprintln!("wrote {path}");
    } else {
        print!("{file}");
    }
    Ok(())
}
