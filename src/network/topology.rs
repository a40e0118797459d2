//! What a network file means, checked once: its segments, its nodes (inlets, junctions
//! of any number of vessels, outlets) and their boundary conditions, in SI units. A
//! file that cannot be run is refused with the line and the reason: a vessel's
//! parameter out of its range, a dangling node, a part of the network without an
//! inlet, an outlet without its condition, or a condition where vessels meet
//! (`docs/model-card-network.md` §1).

use super::bed::{BedSignals, SignalMaps};
use super::file::{line, At, BedFile, FileError, NetworkFile, VesselFile};
use super::openbf;
use crate::bounds::{short, Range};
use std::collections::BTreeMap;

/// Wall thickness of a vessel of lumen radius `r0` [m] where the file gives none:
/// h0 = R0 (a e^(b R0) + c e^(d R0)), a = 0.2802, b = −505.3 m⁻¹, c = 0.1324,
/// d = −11.14 m⁻¹ (the fit of 1D network models to arterial data, Avolio 1980, as in
/// Alastruey et al. 2007 and openBF; `data/alastruey2007/README.md`).
pub fn thickness_from_radius(r0: f64) -> f64 {
    r0 * (0.2802 * (-505.3 * r0).exp() + 0.1324 * (-11.14 * r0).exp())
}

/// The wall law of a segment.
#[derive(Debug, Clone, PartialEq)]
pub enum WallLaw {
    /// The thin linear-elastic tube of 1D network models: P − P_ext = β (√(A/A0) − 1),
    /// β = (4/3) E h0 / R0 (Poisson ratio ½).
    Linear { young: f64, h0: f64 },
    /// The thesis's thick HGO wall with tone: a preset's parameters, its load-free
    /// outer radius [m] replaced where the file gives one.
    Hgo {
        preset: String,
        r_outer_lf: Option<f64>,
        /// The file's `parameters`: the vessel FMU's names and values (SI; a Boolean as
        /// 0 or 1), applied over the preset.
        parameters: Vec<(String, f64)>,
    },
}

/// One segment of the network, SI units.
#[derive(Debug, Clone, PartialEq)]
pub struct Segment {
    pub label: String,
    /// The file's line of the vessel.
    pub line: usize,
    pub from: u32,
    pub to: u32,
    pub length: f64,
    /// Lumen radius at zero transmural pressure, proximal and distal (tapered if they
    /// differ).
    pub r_proximal: f64,
    pub r_distal: f64,
    pub elements: u32,
    pub p_ext: f64,
    pub wall: WallLaw,
    /// Identical vessels in parallel the segment stands for (1, or a bed's count): its
    /// flows at the nodes are n_parallel times one vessel's.
    pub n_parallel: f64,
    /// A bed's options (all off for every other segment).
    pub signals: BedSignals,
}

/// What closes a node that only one vessel reaches.
#[derive(Debug, Clone, PartialEq)]
pub enum Terminal {
    /// A given flow into the network (`inlet: Q`, the file's time series).
    Flow { file: Option<String>, number: u32 },
    /// A given pressure (`inlet: P`, or `outlet: pressure` with `value` its Pout).
    Pressure {
        file: Option<String>,
        number: u32,
        value: f64,
    },
    /// The capillaries and veins of a bed (`outlet: starling`): R1 (the capillaries) to
    /// the veins' compliance Cc, then R2 (the bridging veins) to the sinus pressure
    /// `p_out`; the bridging veins collapse against the ICP around them (a Starling
    /// resistor), so R2's downstream pressure is max(ICP, p_out).
    Starling {
        r1: f64,
        r2: f64,
        cc: f64,
        p_out: f64,
        icp: f64,
        /// The intracranial compartment (the file's `csf`); None: the ICP fixed.
        csf: Option<Csf>,
    },
    /// Two-element Windkessel: R1 in parallel with Cc, to `p_out` (`outlet: wk2`).
    Windkessel2 { r1: f64, cc: f64, p_out: f64 },
    /// The three-element Windkessel matched to its vessel (`outlet: matched`, the
    /// default for R1 and Cc without R2): the vessel's characteristic impedance Z0 in
    /// series, then R_T − Z0 in parallel with Cc, R_T the file's R1 (Alastruey et al.
    /// 2007, as openBF up to 1.5 read the file; model-card-network §4).
    Matched { rt: f64, cc: f64, p_out: f64 },
    /// openBF's own reading of R1 and Cc without R2 (from its v2.0; the current syntax,
    /// model-card-network §1b): R1 in series, then R1 − Z0 in parallel with Cc.
    ProximalR1 { r1: f64, cc: f64, p_out: f64 },
    /// Three-element Windkessel: R1 in series, then R2 in parallel with Cc, to `p_out`.
    Windkessel3 {
        r1: f64,
        r2: f64,
        cc: f64,
        p_out: f64,
    },
    /// A reflection coefficient Rt in [−1, 1].
    Reflection { rt: f64 },
    /// A myogenic bed: `n_parallel` self-regulated vessels of `preset` into their own
    /// Windkessel to `p_out`: two elements (R1 ∥ Cc) without `r2`, else three. [`Network::from_file`] makes it a segment of
    /// its own ([`Network::bed_segments`]), so no node keeps it.
    Bed {
        preset: String,
        n_parallel: f64,
        r1: f64,
        r2: Option<f64>,
        cc: f64,
        p_out: f64,
        /// The bed's options (boxed: the largest variant by far).
        signals: Box<BedSignals>,
    },
}

/// The intracranial compartment of a Starling outlet (Ursino & Lodi 1997, SI): the
/// exponential pressure-volume law's elastance coefficient k_E [1/m³] (dP/dV = k_E P),
/// CSF formation R_f and absorption R_o [Pa·s/m³].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Csf {
    pub k_e: f64,
    pub r_f: f64,
    pub r_o: f64,
}

/// A node where vessels meet (mass conserved, pressure continuous), or an end.
#[derive(Debug, Clone, PartialEq)]
pub enum Node {
    /// Two or more vessels: those ending here (`tn`) and those starting here (`sn`).
    Junction {
        incoming: Vec<usize>,
        outgoing: Vec<usize>,
    },
    /// One vessel's end with its condition.
    End { segment: usize, terminal: Terminal },
}

/// How a network FMU starts.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Initial {
    /// At rest at a uniform pressure, without flow.
    Rest,
    /// At the steady state of its start inputs (an inlet file's mean).
    Steady,
    /// From the steady state at its inlet files' mean, run through their cycles into the
    /// periodic state, then started at a cycle's beginning.
    Periodic,
}

/// What is continuous across a joint of two vessels (one in, one out; model card §4).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Joints {
    /// The static pressure, as at every junction.
    Static,
    /// The total pressure P + ρu²/2 (openBF's joints, `src/conjunctions.jl`).
    Total,
}

/// A checked network.
#[derive(Debug, Clone, PartialEq)]
pub struct Network {
    pub name: String,
    pub rho: f64,
    pub mu: f64,
    pub segments: Vec<Segment>,
    /// By node number.
    pub nodes: BTreeMap<u32, Node>,
    /// The file's `solver: dt_max` [s], if given.
    pub dt_max: Option<f64>,
    /// How the network FMU starts (`solver: initial`).
    pub initial: Initial,
    /// What a joint keeps continuous (`solver: joints`).
    pub joints: Joints,
    /// The periodic start's criterion (`solver: periodic_tolerance`): the largest change
    /// of a node pressure from one cycle's end to the next, over the largest pressure.
    pub periodic_tolerance: f64,
    /// The file's `ports`: fixed names for generated variables, (name, generated, line).
    pub ports: Vec<(String, String, usize)>,
    /// The file's `port_groups`: (name, the generated variables, line).
    pub port_groups: Vec<(String, Vec<String>, usize)>,
    /// The tissues the segments' metabolic signals read (the file's top-level `tissue`
    /// or `tissues`, [`super::brain`]).
    pub tissue: Vec<super::brain::Tissue>,
    /// The keys the file gives that the engine does not model, each with its line and
    /// what the engine does instead ([`super::openbf::warnings`]).
    pub warnings: Vec<FileError>,
}

/// Ranges of a vessel's numbers (SI), with the reason, as the FMU's own parameters have.
const LENGTH: Range = Range::new(1e-4, 2.0, "segments of 0.1 mm to 2 m");
const RADIUS: Range = Range::new(1e-5, 0.05, "lumen radii of 10 µm to 5 cm");
const YOUNG: Range = Range::new(1e3, 1e9, "Young's moduli of 1 kPa to 1 GPa");
const THICKNESS: Range = Range::new(1e-6, 0.02, "walls of 1 µm to 2 cm");
const ELEMENTS: Range = Range::new(1.0, 10_000.0, "1 to 10 000 elements");
/// The most elements of a whole network (about 10⁶ nodes: a few GB of vessels' state and
/// tables, seconds per step).
const MAX_ELEMENTS: u64 = 1_000_000;
const PRESSURE: Range = Range::new(-6666.1, 133_322.0, "−50 to 1000 mmHg");
const RESISTANCE: Range = Range::new(1e3, 1e16, "10³ to 10¹⁶ Pa·s/m³");
const COMPLIANCE: Range = Range::new(1e-16, 1e-5, "10⁻¹⁶ to 10⁻⁵ m³/Pa");
const ELASTANCE: Range = Range::new(1e3, 1e9, "elastance coefficients of 0.001 to 1000 /mL");
const REFLECTION: Range = Range::new(-1.0, 1.0, "a reflection coefficient, −1 to 1");
const N_PARALLEL: Range = Range::new(1.0, 1e10, "1 to 10¹⁰ vessels");
const DENSITY: Range = Range::new(500.0, 2000.0, "densities of 500 to 2000 kg/m³");
const VISCOSITY: Range = Range::new(1e-4, 0.1, "viscosities of 0.1 to 100 mPa·s");
const PERIODIC: Range = Range::new(1e-12, 1e-2, "changes of 10⁻¹² to 10⁻² per cycle");

/// `value` within `range`, else the line and the reason naming `what`.
fn ranged(v: &At<f64>, range: Range, what: &str, label: &str) -> Result<f64, FileError> {
    let x = **v;
    if range.contains(x) {
        Ok(x)
    } else {
        Err(FileError::at(
            line(v),
            format!("{label}: `{what}` = {} {}", short(x), range.reason(x)),
        ))
    }
}

fn required<'a>(
    v: &'a Option<At<f64>>,
    what: &str,
    label: &str,
    at: usize,
    why: &str,
) -> Result<&'a At<f64>, FileError> {
    v.as_ref()
        .ok_or_else(|| FileError::at(at, format!("{label}: `{what}` is missing ({why})")))
}

fn segment(v: &VesselFile) -> Result<Segment, FileError> {
    let label = v.label.as_str();
    let at = line(&v.label);
    let length = ranged(&v.length, LENGTH, "L", label)?;
    let hgo = v.wall.as_ref().is_some_and(|w| w.as_str() == "hgo");
    let (rp, rd) = match (&v.r0, &v.rp, &v.rd) {
        // an HGO segment's radius is its preset's load-free geometry (or `Rlf`)
        (None, None, None) if hgo => (0.0, 0.0),
        _ if hgo => {
            return Err(FileError::at(
                at,
                format!(
                    "{label}: an `hgo` segment's radius is its preset's load-free geometry; \
                     give `Rlf` (its load-free outer radius), not `R0`, `Rp` or `Rd`"
                ),
            ))
        }
        (Some(r0), None, None) => {
            let r = ranged(r0, RADIUS, "R0", label)?;
            (r, r)
        }
        (None, Some(rp), Some(rd)) => (
            ranged(rp, RADIUS, "Rp", label)?,
            ranged(rd, RADIUS, "Rd", label)?,
        ),
        _ => {
            return Err(FileError::at(
                at,
                format!("{label}: give the radius as `R0`, or as `Rp` and `Rd` (not both)"),
            ))
        }
    };
    let wall = match v.wall.as_ref().map(|w| (w.as_str(), line(w))) {
        None | Some(("linear", _)) => {
            let e = required(&v.young, "E", label, at, "the linear-elastic wall needs it")?;
            let young = ranged(e, YOUNG, "E", label)?;
            // the thickness from the mean radius where none is given
            let h0 = match &v.h0 {
                Some(h) => ranged(h, THICKNESS, "h0", label)?,
                None => thickness_from_radius(0.5 * (rp + rd)),
            };
            WallLaw::Linear { young, h0 }
        }
        Some(("hgo", l)) => {
            let Some(name) = &v.preset else {
                return Err(FileError::at(
                    l,
                    format!("{label}: an `hgo` wall needs its `preset`"),
                ));
            };
            if crate::presets::by_name_preset(name).is_none() {
                return Err(FileError::at(
                    line(name),
                    format!(
                        "{label}: preset {:?} is not one of the presets",
                        name.as_str()
                    ),
                ));
            }
            WallLaw::Hgo {
                preset: name.to_string(),
                r_outer_lf: v
                    .r_lf
                    .as_ref()
                    .map(|r| ranged(r, RADIUS, "Rlf", label))
                    .transpose()?,
                parameters: parameters(v)?,
            }
        }
        Some((other, l)) => {
            return Err(FileError::at(
                l,
                format!("{label}: `wall` = {other:?}: use `linear` or `hgo`"),
            ))
        }
    };
    // an HGO segment's radius: its load-free outer radius
    let (rp, rd) = match &wall {
        WallLaw::Hgo {
            preset, r_outer_lf, ..
        } => {
            let r = r_outer_lf
                .or_else(|| Segment::preset_radius(preset))
                .expect("a preset checked above");
            (r, r)
        }
        WallLaw::Linear { .. } => (rp, rd),
    };
    let elements = match &v.elements {
        Some(m) => {
            let n = **m as f64;
            if !ELEMENTS.contains(n) {
                return Err(FileError::at(
                    line(m),
                    format!("{label}: `M` = {n} {}", ELEMENTS.reason(n)),
                ));
            }
            **m
        }
        // about one element per millimetre, as openBF's examples
        None => ((length * 1e3).round() as u32).max(1),
    };
    let p_ext = match &v.p_ext {
        Some(p) => ranged(p, PRESSURE, "Pext", label)?,
        None => 0.0,
    };
    let n_parallel = match &v.n_parallel {
        Some(n) => ranged(n, N_PARALLEL, "n_parallel", label)?,
        None => 1.0,
    };
    let maps = SignalMaps {
        shear: v.shear.as_ref(),
        metabolic: v.metabolic.as_ref(),
        tissue: v.tissue.as_ref(),
        co2: v.co2.as_ref(),
        sympathetic: v.sympathetic.as_ref(),
    };
    if let (false, Some(at)) = (hgo, maps.first_line().or(v.parameters.as_ref().map(|_| at))) {
        return Err(FileError::at(
            at,
            format!("{label}: `parameters` and the signals (`shear`, `metabolic`, `tissue`, `co2`, `sympathetic`) are an `hgo` segment's"),
        ));
    }
    Ok(Segment {
        label: label.to_string(),
        line: at,
        from: *v.sn,
        to: *v.tn,
        length,
        r_proximal: rp,
        r_distal: rd,
        elements,
        p_ext,
        wall,
        n_parallel,
        signals: BedSignals::read_maps(&maps, label)?,
    })
}

/// An `hgo` vessel's `parameters`, in the order of the file: each a parameter of the
/// vessel FMU (its name, SI value), admissible.
fn parameters(v: &VesselFile) -> Result<Vec<(String, f64)>, FileError> {
    let label = v.label.as_str();
    let mut keyed: Vec<_> = v.parameters.iter().flatten().collect();
    keyed.sort_by_key(|(k, _)| line(k));
    keyed
        .into_iter()
        .map(|(k, x)| {
            let fail = |why: String| {
                FileError::at(
                    line(k),
                    format!("{label}: parameter `{}` {why}", k.as_str()),
                )
            };
            let Some((_, var)) = crate::variables::by_name(k) else {
                return Err(fail("is not a parameter of the vessel FMU".into()));
            };
            if !matches!(var.role, crate::variables::Role::Parameter { .. }) {
                return Err(fail(format!(
                    "is the vessel FMU's {}, not a parameter",
                    var.causality()
                )));
            }
            let boolean = var.kind == crate::variables::Kind::Boolean;
            let value = match (x.as_str(), boolean) {
                ("true", true) => 1.0,
                ("false", true) => 0.0,
                (_, true) => {
                    return Err(fail(format!("= {:?}: give `true` or `false`", x.as_str())))
                }
                (t, false) => t
                    .trim()
                    .parse::<f64>()
                    .ok()
                    .filter(|v| v.is_finite())
                    .ok_or_else(|| fail(format!("= {t:?}: give a finite number")))?,
            };
            var.admissible(value).map_err(fail)?;
            Ok((k.to_string(), value))
        })
        .collect()
}

/// The inlet condition a vessel gives its node `sn`, if any.
fn inlet(v: &VesselFile) -> Result<Option<Terminal>, FileError> {
    let label = v.label.as_str();
    let Some(kind) = &v.inlet else {
        return Ok(None);
    };
    let file = v.inlet_file.as_ref().map(|f| f.to_string());
    let number = v.inlet_number.as_ref().map_or(1, |n| **n);
    match kind.as_str() {
        "Q" => Ok(Some(Terminal::Flow { file, number })),
        "P" => Ok(Some(Terminal::Pressure {
            file,
            number,
            value: match &v.p_in {
                Some(p) => ranged(p, PRESSURE, "Pin", label)?,
                None => 0.0,
            },
        })),
        other => Err(FileError::at(
            line(kind),
            format!(
                "{label}: `inlet` = {other:?}: use `Q` (a given flow) or `P` (a given pressure)"
            ),
        )),
    }
}

/// Whether a vessel carries any outlet key.
fn has_outlet_keys(v: &VesselFile) -> Option<usize> {
    let keys = [&v.r1, &v.r2, &v.cc, &v.rt, &v.p_out, &v.icp];
    let csf = v.csf.as_ref().map(|c| line(&c.k_e));
    let first = keys.iter().find_map(|k| k.as_ref().map(line)).or(csf);
    first
        .or_else(|| v.outlet.as_ref().map(line))
        .or_else(|| v.bed.as_ref().map(|b| line(&b.preset)))
}

fn bed(b: &BedFile, label: &str, p_out: f64) -> Result<Terminal, FileError> {
    let at = line(&b.preset);
    if crate::presets::by_name_preset(&b.preset).is_none() {
        return Err(FileError::at(
            at,
            format!(
                "{label}: bed preset {:?} is not one of the presets",
                b.preset.as_str()
            ),
        ));
    }
    let why = "the bed drains into its own Windkessel (R1 with Cc, or R1, R2 and Cc)";
    Ok(Terminal::Bed {
        preset: b.preset.to_string(),
        n_parallel: ranged(&b.n_parallel, N_PARALLEL, "n_parallel", label)?,
        r1: ranged(
            required(&b.r1, "R1", label, at, why)?,
            RESISTANCE,
            "R1",
            label,
        )?,
        r2: b
            .r2
            .as_ref()
            .map(|r| ranged(r, RESISTANCE, "R2", label))
            .transpose()?,
        cc: ranged(
            required(&b.cc, "Cc", label, at, why)?,
            COMPLIANCE,
            "Cc",
            label,
        )?,
        p_out,
        signals: Box::new(BedSignals::read(b, label)?),
    })
}

/// The outlet condition a vessel gives its node `tn` (it ends the network there).
fn outlet(file: &NetworkFile, v: &VesselFile) -> Result<Terminal, FileError> {
    let label = v.label.as_str();
    let at = line(&v.label);
    let p_out = match &v.p_out {
        Some(p) => ranged(p, PRESSURE, "Pout", label)?,
        None => 0.0,
    };
    if let Some(b) = &v.bed {
        return bed(b, label, p_out);
    }
    let current = openbf::is_current(file);
    let kind = match (&v.outlet, &v.rt, &v.r2) {
        // openBF's current syntax: its solver's choice by the keys (§1b)
        (None, ..) if current => openbf::outlet_kind(v).into(),
        (Some(_), ..) if openbf::ignored_outlet(file, v).is_some() => openbf::outlet_kind(v).into(),
        (Some(k), _, _) => k.as_str().to_string(),
        (None, Some(_), _) => "reflection".into(),
        (None, None, Some(_)) => "wk3".into(),
        (None, None, None) => "matched".into(),
    };
    let need = |x: &Option<At<f64>>, what: &str, range: Range| -> Result<f64, FileError> {
        let why = format!("outlet `{kind}` needs it");
        ranged(required(x, what, label, at, &why)?, range, what, label)
    };
    let csf_at = v.csf.as_ref().map(|c| line(&c.k_e));
    if let (Some(at), false) = (v.icp.as_ref().map(line).or(csf_at), kind == "starling") {
        return Err(FileError::at(
            at,
            format!("{label}: `ICP` and `csf` are a `starling` outlet's (this one is `{kind}`)"),
        ));
    }
    match kind.as_str() {
        "wk2" => Ok(Terminal::Windkessel2 {
            r1: need(&v.r1, "R1", RESISTANCE)?,
            cc: need(&v.cc, "Cc", COMPLIANCE)?,
            p_out,
        }),
        // with openBF's `inlet_impedance_matching`, R1 + R2 is the total behind Z0
        "matched" if current && v.r2.is_some() => Ok(Terminal::Matched {
            rt: need(&v.r1, "R1", RESISTANCE)? + need(&v.r2, "R2", RESISTANCE)?,
            cc: need(&v.cc, "Cc", COMPLIANCE)?,
            p_out,
        }),
        "matched" => Ok(Terminal::Matched {
            rt: need(&v.r1, "R1", RESISTANCE)?,
            cc: need(&v.cc, "Cc", COMPLIANCE)?,
            p_out,
        }),
        "openbf" => Ok(Terminal::ProximalR1 {
            r1: need(&v.r1, "R1", RESISTANCE)?,
            cc: need(&v.cc, "Cc", COMPLIANCE)?,
            p_out,
        }),
        // openBF's default reflection coefficient: 0, absorbing
        "reflection" if current && v.rt.is_none() => Ok(Terminal::Reflection { rt: 0.0 }),
        "wk3" => Ok(Terminal::Windkessel3 {
            r1: need(&v.r1, "R1", RESISTANCE)?,
            r2: need(&v.r2, "R2", RESISTANCE)?,
            cc: need(&v.cc, "Cc", COMPLIANCE)?,
            p_out,
        }),
        "pressure" => Ok(Terminal::Pressure {
            file: None,
            number: 0,
            value: need(&v.p_out, "Pout", PRESSURE)?,
        }),
        "reflection" => Ok(Terminal::Reflection {
            rt: need(&v.rt, "Rt", REFLECTION)?,
        }),
        "starling" => Ok(Terminal::Starling {
            r1: need(&v.r1, "R1", RESISTANCE)?,
            r2: need(&v.r2, "R2", RESISTANCE)?,
            cc: need(&v.cc, "Cc", COMPLIANCE)?,
            p_out,
            icp: need(&v.icp, "ICP", PRESSURE)?,
            csf: v
                .csf
                .as_ref()
                .map(|c| -> Result<Csf, FileError> {
                    Ok(Csf {
                        k_e: ranged(&c.k_e, ELASTANCE, "csf.kE", label)?,
                        r_f: ranged(&c.r_f, RESISTANCE, "csf.Rf", label)?,
                        r_o: ranged(&c.r_o, RESISTANCE, "csf.Ro", label)?,
                    })
                })
                .transpose()?,
        }),
        other => Err(FileError::at(
            v.outlet.as_ref().map_or(at, line),
            format!("{label}: `outlet` = {other:?}: use `matched`, `wk2`, `wk3`, `starling`, `reflection` or `pressure`"),
        )),
    }
}

impl Network {
    /// Check a parsed network file.
    pub fn from_file(file: &NetworkFile) -> Result<Network, FileError> {
        let (rho, mu) = match &file.blood {
            Some(b) => (
                ranged(&b.rho, DENSITY, "rho", "blood")?,
                ranged(&b.mu, VISCOSITY, "mu", "blood")?,
            ),
            None => (1060.0, 0.004),
        };
        if file.network.is_empty() {
            return Err(FileError::at(0, "`network` lists no vessel"));
        }
        let solver = file.solver.as_ref();
        let dt_max = solver
            .and_then(|s| s.dt_max.as_ref())
            .map(|d| ranged(d, crate::params::Numerics::DT_MAX, "dt_max", "solver"))
            .transpose()?;
        let coarsen = match solver.and_then(|s| s.coarsen.as_ref()) {
            Some(c) if **c == 0 => {
                return Err(FileError::at(
                    line(c),
                    "solver: `coarsen` = 0: divide the elements by 1 or more",
                ))
            }
            Some(c) => **c,
            None => 1,
        };
        let initial = match solver.and_then(|s| s.initial.as_ref()) {
            None => Initial::Rest,
            Some(i) if i.as_str() == "rest" => Initial::Rest,
            Some(i) if i.as_str() == "steady" => Initial::Steady,
            Some(i) if i.as_str() == "periodic" => Initial::Periodic,
            Some(i) => {
                return Err(FileError::at(
                    line(i),
                    format!(
                        "solver: `initial` = {:?}: use `rest`, `steady` or `periodic`",
                        i.as_str()
                    ),
                ))
            }
        };
        let periodic_tolerance = solver
            .and_then(|s| s.periodic_tolerance.as_ref())
            .map(|t| ranged(t, PERIODIC, "periodic_tolerance", "solver"))
            .transpose()?
            .unwrap_or(1e-6);
        let joints = match solver.and_then(|s| s.joints.as_ref()) {
            None => Joints::Static,
            Some(j) if j.as_str() == "static" => Joints::Static,
            Some(j) if j.as_str() == "total" => Joints::Total,
            Some(j) => {
                return Err(FileError::at(
                    line(j),
                    format!(
                        "solver: `joints` = {:?}: use `static` or `total` (pressure)",
                        j.as_str()
                    ),
                ))
            }
        };
        let mut ports: Vec<(String, String, usize)> = file
            .ports
            .iter()
            .flatten()
            .map(|(k, v)| (k.to_string(), v.to_string(), line(k)))
            .collect();
        ports.sort_by_key(|p| p.2);
        let mut port_groups: Vec<(String, Vec<String>, usize)> = file
            .port_groups
            .iter()
            .flatten()
            .map(|(k, v)| {
                let targets = v.iter().map(|t| t.to_string()).collect();
                (k.to_string(), targets, line(k))
            })
            .collect();
        port_groups.sort_by_key(|p| p.2);
        let mut segments = Vec::with_capacity(file.network.len());
        let mut labels: BTreeMap<&str, usize> = BTreeMap::new();
        let mut elements = 0u64;
        for v in &file.network {
            let mut s = segment(v)?;
            s.elements = (s.elements / coarsen).max(1);
            elements += s.elements as u64;
            if elements > MAX_ELEMENTS {
                return Err(FileError::at(
                    s.line,
                    format!(
                        "{}: the network has more than {MAX_ELEMENTS} elements up to here (the memory and time of a step grow with them): use fewer `M` or `solver: coarsen`",
                        s.label
                    ),
                ));
            }
            if let Some(first) = labels.insert(v.label.as_str(), s.line) {
                return Err(FileError::at(
                    s.line,
                    format!(
                        "{}: the label is used twice (first at line {first})",
                        s.label
                    ),
                ));
            }
            if s.from == s.to {
                return Err(FileError::at(
                    line(&v.tn),
                    format!(
                        "{}: `sn` = `tn` = {}: a vessel joins two nodes",
                        s.label, s.to
                    ),
                ));
            }
            segments.push(s);
        }
        // which vessels start and end at each node
        let mut starts: BTreeMap<u32, Vec<usize>> = BTreeMap::new();
        let mut ends: BTreeMap<u32, Vec<usize>> = BTreeMap::new();
        for (i, s) in segments.iter().enumerate() {
            starts.entry(s.from).or_default().push(i);
            ends.entry(s.to).or_default().push(i);
        }
        let mut nodes = BTreeMap::new();
        let numbers: Vec<u32> = starts.keys().chain(ends.keys()).copied().collect();
        for n in numbers {
            if nodes.contains_key(&n) {
                continue;
            }
            let out = starts.get(&n).cloned().unwrap_or_default();
            let inc = ends.get(&n).cloned().unwrap_or_default();
            let node = match (inc.as_slice(), out.as_slice()) {
                // an end: the inlet of the vessel starting here, or the outlet of the one
                // ending here
                ([], [i]) => {
                    let v = &file.network[*i];
                    match inlet(v)?.or_else(|| openbf::implied_inlet(file, v, n)) {
                        Some(terminal) => Node::End {
                            segment: *i,
                            terminal,
                        },
                        None => {
                            return Err(FileError::at(
                                line(&v.sn),
                                format!(
                                    "{}: node {n} is dangling: no other vessel ends there and it has no `inlet`",
                                    v.label.as_str()
                                ),
                            ))
                        }
                    }
                }
                ([i], []) => {
                    let v = &file.network[*i];
                    // (openBF's current syntax: an outlet without keys reflects with Rt = 0)
                    let keyed = has_outlet_keys(v).is_some() || openbf::is_current(file);
                    if !keyed {
                        return Err(FileError::at(
                            line(&v.tn),
                            format!(
                                "{}: node {n} ends the network but has no outlet condition (`R1`/`Cc`, `R1`/`R2`/`Cc`, `Rt`, `Pout` or `bed`)",
                                v.label.as_str()
                            ),
                        ));
                    }
                    Node::End {
                        segment: *i,
                        terminal: outlet(file, v)?,
                    }
                }
                _ => Node::Junction {
                    incoming: inc,
                    outgoing: out,
                },
            };
            nodes.insert(n, node);
        }
        // conditions where vessels meet, and inlets anywhere else than a first node
        for (i, v) in file.network.iter().enumerate() {
            let label = v.label.as_str();
            if let (Some(Node::Junction { .. }), Some(at)) =
                (nodes.get(&segments[i].to), has_outlet_keys(v))
            {
                return Err(FileError::at(
                    at,
                    format!(
                        "{label}: an outlet condition at node {}, where vessels meet (a junction)",
                        segments[i].to
                    ),
                ));
            }
            if let (Some(Node::Junction { .. }), Some(k)) = (nodes.get(&segments[i].from), &v.inlet)
            {
                return Err(FileError::at(
                    line(k),
                    format!(
                        "{label}: an `inlet` at node {}, where vessels meet (a junction)",
                        segments[i].from
                    ),
                ));
            }
        }
        let (segments, nodes) = Network::bed_segments(segments, nodes)?;
        let mut network = Network {
            name: openbf::project_name(file).unwrap_or("network").to_string(),
            rho,
            mu,
            segments,
            nodes,
            dt_max,
            initial,
            joints,
            periodic_tolerance,
            ports,
            port_groups,
            tissue: Vec::new(),
            warnings: openbf::warnings(file),
        };
        network.tissue = super::brain::tissues(file, &network)?;
        if initial == Initial::Periodic && network.inlet_files().is_empty() {
            let at = solver.and_then(|s| s.initial.as_ref()).map_or(0, line);
            return Err(FileError::at(
                at,
                "solver: `initial: periodic` needs an inlet with an `inlet file` (its period)",
            ));
        }
        network.check_inlets()?;
        super::brain::check_skull(&network)?;
        // every segment's vessel can be built (its parameters among them)
        for s in &network.segments {
            s.vessel_params(&network, &crate::params::Params::default())
                .map_err(|e| FileError::at(s.line, e))?;
        }
        Ok(network)
    }

    /// Each myogenic bed becomes a segment of its own: `n_parallel` vessels of its preset
    /// (the preset's length, radius and elements), labelled `{label}.bed`, from the node
    /// where its vessel ends to a new node (numbered after the file's) closed by the
    /// bed's Windkessel. The vessel's end becomes a joint of the two.
    fn bed_segments(
        mut segments: Vec<Segment>,
        mut nodes: BTreeMap<u32, Node>,
    ) -> Result<(Vec<Segment>, BTreeMap<u32, Node>), FileError> {
        let beds: Vec<(u32, usize, Terminal)> = nodes
            .iter()
            .filter_map(|(n, node)| match node {
                Node::End {
                    segment,
                    terminal: t @ Terminal::Bed { .. },
                } => Some((*n, *segment, t.clone())),
                _ => None,
            })
            .collect();
        let first = nodes.keys().last().map_or(1, |n| n + 1);
        for (next, (n, k, bed)) in (first..).zip(beds) {
            let Terminal::Bed {
                preset,
                n_parallel,
                r1,
                r2,
                cc,
                p_out,
                signals,
            } = bed
            else {
                unreachable!("filtered to beds")
            };
            let (line, label) = (segments[k].line, format!("{}.bed", segments[k].label));
            if segments.iter().any(|s| s.label == label) {
                return Err(FileError::at(
                    line,
                    format!("{label}: the bed's label is a vessel's label too"),
                ));
            }
            let b = segments.len();
            let mut bed = Segment::bed(label, &preset, n_parallel).expect("checked when read");
            bed.signals = *signals;
            (bed.line, bed.from, bed.to, bed.p_ext) = (line, n, next, segments[k].p_ext);
            segments.push(bed);
            nodes.insert(
                n,
                Node::Junction {
                    incoming: vec![k],
                    outgoing: vec![b],
                },
            );
            let terminal = match r2 {
                Some(r2) => Terminal::Windkessel3 { r1, r2, cc, p_out },
                None => Terminal::Windkessel2 { r1, cc, p_out },
            };
            nodes.insert(
                next,
                Node::End {
                    segment: b,
                    terminal,
                },
            );
        }
        Ok((segments, nodes))
    }

    /// Every connected part of the network has an inlet (a part without one has no
    /// flow source: its pressures are not determined by the inlets).
    fn check_inlets(&self) -> Result<(), FileError> {
        let n = self.segments.len();
        let mut part: Vec<usize> = (0..n).collect();
        fn root(part: &mut [usize], mut i: usize) -> usize {
            while part[i] != i {
                part[i] = part[part[i]];
                i = part[i];
            }
            i
        }
        for node in self.nodes.values() {
            if let Node::Junction { incoming, outgoing } = node {
                let all: Vec<usize> = incoming.iter().chain(outgoing).copied().collect();
                for w in all.windows(2) {
                    let (a, b) = (root(&mut part, w[0]), root(&mut part, w[1]));
                    part[a] = b;
                }
            }
        }
        let fed: Vec<usize> = self
            .nodes
            .values()
            .filter_map(|node| match node {
                Node::End {
                    segment,
                    terminal: Terminal::Flow { .. } | Terminal::Pressure { .. },
                } => Some(*segment),
                _ => None,
            })
            .collect();
        let fed_roots: Vec<usize> = fed.iter().map(|s| root(&mut part, *s)).collect();
        for i in 0..n {
            if !fed_roots.contains(&root(&mut part, i)) {
                let s = &self.segments[i];
                return Err(FileError::at(
                    s.line,
                    format!(
                        "{}: this part of the network has no inlet (no vessel in it has `inlet`)",
                        s.label
                    ),
                ));
            }
        }
        Ok(())
    }

    /// Read and check the network file `text`.
    pub fn parse(text: &str) -> Result<Network, FileError> {
        Network::from_file(&super::file::parse(text)?)
    }

    /// The start values of the given pressures [dyn/cm²], by node (a `P` inlet's `Pin`,
    /// a `pressure` outlet's `Pout`).
    pub fn given_start(&self) -> BTreeMap<u32, f64> {
        self.nodes
            .iter()
            .filter_map(|(n, node)| match node {
                Node::End {
                    terminal: Terminal::Pressure { value, .. },
                    ..
                } => Some((*n, crate::units::Unit::Pressure.from_si(*value))),
                _ => None,
            })
            .collect()
    }

    /// The inlets that play a file (`inlet file`): node, the vessel's label, the file as
    /// the network file names it, and whether it gives a flow (else a pressure).
    pub fn inlet_files(&self) -> Vec<(u32, &str, &str, bool)> {
        self.nodes
            .iter()
            .filter_map(|(n, node)| match node {
                Node::End {
                    segment,
                    terminal: Terminal::Flow { file: Some(f), .. },
                } => Some((*n, self.segments[*segment].label.as_str(), f.as_str(), true)),
                Node::End {
                    segment,
                    terminal: Terminal::Pressure { file: Some(f), .. },
                } => Some((
                    *n,
                    self.segments[*segment].label.as_str(),
                    f.as_str(),
                    false,
                )),
                _ => None,
            })
            .collect()
    }

    /// The terminals at the network's outlets, by node.
    pub fn outlets(&self) -> impl Iterator<Item = (u32, &Segment, &Terminal)> {
        self.nodes.iter().filter_map(|(n, node)| match node {
            Node::End { segment, terminal }
                if !matches!(terminal, Terminal::Flow { .. } | Terminal::Pressure { .. }) =>
            {
                Some((*n, &self.segments[*segment], terminal))
            }
            _ => None,
        })
    }
}
