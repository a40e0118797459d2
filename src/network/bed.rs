//! A myogenic bed's options (issue 19, `docs/model-card-network.md` §7e): the shear
//! signal, the metabolic signal, the tissue's O₂ compartment, the CO₂ and the sympathetic
//! signals of its vessels, read from the bed's `shear`, `metabolic`, `tissue`, `co2` and
//! `sympathetic` maps of the
//! network file (SI units), and
//! put into the parameters of the one vessel the engine steps for the bed.

use super::file::{line, At, BedFile, FileError, SignalFile, SympatheticFile, TissueFile};
use crate::bounds::Range;
use crate::params::Params;
use crate::signals::co2::Co2Params;
use crate::signals::metabolic::{MetabolicParams, Pathway as MetabolicPathway, TissueParams};
use crate::signals::shear::{Pathway as ShearPathway, ShearParams};
use crate::signals::sympathetic::{Pathway as SympatheticPathway, SympatheticParams};
use crate::units::Unit;

/// The options of a bed's vessels (internal CGS units; the tissue is the whole bed's).
/// All off: the bed is the thesis's vessels, bit for bit.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct BedSignals {
    pub shear: ShearParams,
    pub metabolic: MetabolicParams,
    pub tissue: TissueParams,
    pub co2: Co2Params,
    pub sympathetic: SympatheticParams,
}

/// `v` (SI) in internal units, within `range` (internal units), or the line and reason.
fn ranged(
    v: &At<f64>,
    unit: Option<Unit>,
    range: Range,
    what: &str,
    label: &str,
) -> Result<f64, FileError> {
    let x = unit.map_or(**v, |u| u.from_si(**v));
    if range.contains(x) {
        Ok(x)
    } else {
        let (factor, name) = unit.map_or((1.0, ""), |u| (u.si_per_cgs(), u.si_name()));
        let reason = range.reason_scaled(x, factor, name);
        Err(FileError::at(
            line(v),
            format!("{label}: bed `{what}` = {} {reason}", **v),
        ))
    }
}

/// The pathway named `v` among `names` (its index), `default` when omitted.
fn choice(
    v: &Option<At<String>>,
    names: [&str; 2],
    what: &str,
    label: &str,
) -> Result<bool, FileError> {
    match v {
        None => Ok(false),
        Some(s) if s.as_str() == names[0] => Ok(false),
        Some(s) if s.as_str() == names[1] => Ok(true),
        Some(s) => Err(FileError::at(
            line(s),
            format!(
                "{label}: bed `{what}` = {:?}: use `{}` or `{}`",
                s.as_str(),
                names[0],
                names[1]
            ),
        )),
    }
}

/// What every signal's map shares, read: whether it names the second of its pathways, K
/// (internal units, within `k_range`), n, g, and tau (within `lag`, the signal's time
/// constant's range; a signal without one refuses a `tau`, and tau is then 0).
struct Hill {
    second: bool,
    k: f64,
    n: f64,
    gain: f64,
    tau: f64,
}

impl Hill {
    fn read(
        f: &SignalFile,
        signal: &str,
        pathways: [&str; 2],
        k_range: Range,
        lag: Option<Range>,
        label: &str,
    ) -> Result<Hill, FileError> {
        let key = |what: &str| format!("{signal}.{what}");
        let tau = match (&f.tau, lag) {
            (None, _) => 0.0,
            (Some(t), Some(range)) => ranged(t, Some(Unit::Time), range, &key("tau"), label)?,
            (Some(t), None) => {
                return Err(FileError::at(
                    line(t),
                    format!(
                        "{label}: bed `{}`: the {signal} signal has no time constant",
                        key("tau")
                    ),
                ))
            }
        };
        Ok(Hill {
            second: choice(&f.pathway, pathways, &key("pathway"), label)?,
            k: ranged(&f.k, Some(Unit::Pressure), k_range, &key("K"), label)?,
            n: ranged(&f.n, None, Range::SIGNAL_EXPONENT, &key("n"), label)?,
            gain: ranged(&f.gain, None, Range::FRACTION, &key("gain"), label)?,
            tau,
        })
    }
}

/// A tissue compartment (internal units) of consumption `cmro2` [m³ O₂/s], `volume` and
/// `blood_volume` [m³], each within its range, or the line and reason (`label` names
/// whose: a vessel's, or the network's).
pub fn tissue(
    cmro2: &At<f64>,
    volume: &At<f64>,
    blood_volume: &At<f64>,
    label: &str,
) -> Result<TissueParams, FileError> {
    let vol = |v, what| ranged(v, Some(Unit::Volume), TissueParams::VOLUME, what, label);
    Ok(TissueParams {
        enabled: true,
        cmro2: ranged(
            cmro2,
            Some(Unit::Flow),
            TissueParams::CMRO2,
            "tissue.cmro2",
            label,
        )?,
        volume: vol(volume, "tissue.volume")?,
        blood_volume: vol(blood_volume, "tissue.blood_volume")?,
        ..TissueParams::default()
    })
}

/// The signals' maps of a bed or of an `hgo` segment, each if given.
#[derive(Debug, Clone, Copy, Default)]
pub struct SignalMaps<'a> {
    pub shear: Option<&'a SignalFile>,
    pub metabolic: Option<&'a SignalFile>,
    pub tissue: Option<&'a TissueFile>,
    pub co2: Option<&'a SignalFile>,
    pub sympathetic: Option<&'a SympatheticFile>,
}

impl SignalMaps<'_> {
    /// The first line of any map given (None: no signal).
    pub fn first_line(&self) -> Option<usize> {
        let k = |f: Option<&SignalFile>| f.map(|f| line(&f.k));
        [
            k(self.shear),
            k(self.metabolic),
            k(self.co2),
            self.tissue.map(|t| line(&t.cmro2)),
            self.sympathetic.map(|f| line(&f.gain)),
        ]
        .into_iter()
        .flatten()
        .min()
    }
}

impl BedSignals {
    /// The options of bed `b` of vessel `label`.
    pub fn read(b: &BedFile, label: &str) -> Result<BedSignals, FileError> {
        let maps = SignalMaps {
            shear: b.shear.as_ref(),
            metabolic: b.metabolic.as_ref(),
            tissue: b.tissue.as_ref(),
            co2: b.co2.as_ref(),
            sympathetic: b.sympathetic.as_ref(),
        };
        BedSignals::read_maps(&maps, label)
    }

    /// The options of the signals' `maps` of vessel `label`.
    pub fn read_maps(maps: &SignalMaps, label: &str) -> Result<BedSignals, FileError> {
        let b = maps;
        let mut s = BedSignals::default();
        if let Some(f) = b.shear {
            let h = Hill::read(
                f,
                "shear",
                ["pkc", "rok"],
                ShearParams::K_SHEAR,
                None,
                label,
            )?;
            s.shear = ShearParams {
                enabled: true,
                pathway: if h.second {
                    ShearPathway::Rok
                } else {
                    ShearPathway::Pkc
                },
                k_shear: h.k,
                n: h.n,
                gain: h.gain,
            };
        }
        if let Some(f) = b.metabolic {
            let (k, lag) = (MetabolicParams::K_PO2, Some(MetabolicParams::TAU));
            let h = Hill::read(f, "metabolic", ["lc20", "actin"], k, lag, label)?;
            s.metabolic = MetabolicParams {
                enabled: true,
                pathway: if h.second {
                    MetabolicPathway::Actin
                } else {
                    MetabolicPathway::Lc20
                },
                k_po2: h.k,
                n: h.n,
                gain: h.gain,
                tau: h.tau,
            };
        }
        if let Some(f) = b.co2 {
            let h = Hill::read(f, "co2", ["actin", "lc20"], Co2Params::K_CO2, None, label)?;
            s.co2 = Co2Params {
                enabled: true,
                pathway: if h.second {
                    MetabolicPathway::Lc20
                } else {
                    MetabolicPathway::Actin
                },
                k_co2: h.k,
                n: h.n,
                gain: h.gain,
            };
        }
        if let Some(f) = b.tissue {
            s.tissue = tissue(&f.cmro2, &f.volume, &f.blood_volume, label)?;
        }
        if let Some(f) = b.sympathetic {
            let camp = choice(&f.pathway, ["pkc", "camp"], "sympathetic.pathway", label)?;
            s.sympathetic = SympatheticParams {
                enabled: true,
                pathway: if camp {
                    SympatheticPathway::Camp
                } else {
                    SympatheticPathway::Pkc
                },
                gain: ranged(
                    &f.gain,
                    None,
                    SympatheticParams::GAIN,
                    "sympathetic.gain",
                    label,
                )?,
            };
        }
        Ok(s)
    }

    /// Put the options into `p`, the parameters of one of the bed's `n_parallel`
    /// vessels. Each vessel perfuses 1/n of the tissue: its consumption and stores are
    /// the bed's over n, so with one vessel's flow its tissue PO₂ is the bed's (the O₂
    /// balance of model-card-metabolic §2 is linear in Q, M, V_t and V_b).
    pub fn apply(&self, p: &mut Params, n_parallel: f64) {
        p.shear = self.shear;
        p.metabolic = self.metabolic;
        p.tissue = self.tissue;
        p.co2 = self.co2;
        p.sympathetic = self.sympathetic;
        if self.tissue.enabled {
            p.tissue.cmro2 /= n_parallel;
            p.tissue.volume /= n_parallel;
            p.tissue.blood_volume /= n_parallel;
        }
    }

    /// Whether any option is on.
    pub fn any(&self) -> bool {
        self.shear.enabled
            || self.metabolic.enabled
            || self.tissue.enabled
            || self.co2.enabled
            || self.sympathetic.enabled
    }
}
