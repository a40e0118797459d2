//! Sympathetic constriction of the large cerebral arteries (issue 27 §4;
//! docs/model-card-network.md §7i): the perivascular nerves of the superior cervical
//! ganglion release noradrenaline and neuropeptide Y onto the pial arteries. Two
//! pathways of the thesis's network can carry it ([`Pathway`]). (Pushing the ROK drive
//! χ1, or scaling up the LC20 phosphorylation χ5, was tried: in the fitted cerebral
//! preset both are near saturation, and fully on they constrict the bed's arteries by
//! less than 0.3 %.) Its input is the nerve activity `s` relative to a published surge:
//! 0 at rest, 1 at the activity whose constriction the gain is fitted to. Off by
//! default: then nothing here is evaluated and the vessel is the thesis's, bit for bit.

use crate::bounds::{ParamError, Range};
use crate::signalling::Modulation;
use serde::{Deserialize, Serialize};

/// Where the sympathetic signal acts (docs/model-card-network.md §7i). Both push a term
/// towards its fully constricting value by the factor (1 − g)^s on its distance from it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum Pathway {
    /// α₁-adrenoceptors → G_q → DAG → PKC, which phosphorylates HSP27 (ξ2, eq 3.14) and so
    /// polymerises actin through χ8 (eq 3.18): the PKC drive χ2 towards 1.
    #[default]
    Pkc,
    /// Neuropeptide Y, the nerves' co-transmitter (Y₁ receptors, and α₂-adrenoceptors),
    /// → G_i, which inhibits adenylyl cyclase: less cAMP, less PKA, so less of the
    /// depolymerisation through HSP20 that the metabolic and CO₂ signals model. Their
    /// factor on the polymerising drive χ7 χ8 (eq 3.18) goes back towards 1; without
    /// those signals (factor 1) this pathway does nothing.
    Camp,
}

/// The sympathetic signal: the pathway's term x (the PKC drive χ2, or the other
/// signals' factor on actin polymerisation) becomes 1 − (1 − x)(1 − g)^s, so g is the
/// fraction of its remaining range that the surge's activity (s = 1) adds; each further
/// unit of activity adds the same fraction of what remains, which saturates at x = 1
/// (s → ∞) and is exactly x at rest (s = 0).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SympatheticParams {
    pub enabled: bool,
    pub pathway: Pathway,
    /// g: the fraction of the term's remaining range added at s = 1.
    pub gain: f64,
}

impl Default for SympatheticParams {
    fn default() -> Self {
        Self {
            enabled: false,
            pathway: Pathway::Pkc,
            gain: 0.5,
        }
    }
}

impl SympatheticParams {
    /// Admissible nerve activities, relative to the published surge: 0 (none) to 10.
    pub const ACTIVITY: Range = Range::new(0.0, 10.0, "0 to 10 (1 = the published surge)");
    /// Admissible gains: below 1, so that a term reaches 1 only in the limit.
    pub const GAIN: Range = Range::new(0.0, 0.999, "0 to 0.999");

    pub fn validate(&self) -> Result<(), ParamError> {
        Self::GAIN.check("sympathetic.gain", self.gain)
    }

    /// The factor (1 − g)^s on the distance of the pathway's term from 1; exactly 1 when
    /// off or at rest.
    pub fn factor(&self, s: f64) -> f64 {
        if !self.enabled || s <= 0.0 {
            return 1.0;
        }
        (1.0 - self.gain).powf(s)
    }

    /// `base` (the other signals' modulation) with this signal at activity `s` added;
    /// `base` itself, exactly, when off, at rest or at gain 0.
    pub fn modulate(&self, base: Modulation, s: f64) -> Modulation {
        let f = self.factor(s);
        if f == 1.0 {
            return base;
        }
        match self.pathway {
            // the PKC drive χ2 is pushed as the shear signal pushes it: its distance
            // from 1 is multiplied by `phsp27` (crate::signalling)
            Pathway::Pkc => Modulation {
                phsp27: base.phsp27 * f,
                ..base
            },
            Pathway::Camp => Modulation {
                f_actin: 1.0 - (1.0 - base.f_actin) * f,
                ..base
            },
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn off_or_at_rest_leaves_the_modulation_untouched() {
        let base = Modulation {
            lc20: 0.7,
            f_actin: 0.4,
            ..Modulation::NONE
        };
        let off = SympatheticParams::default();
        assert_eq!(off.modulate(base, 1.0), base);
        for pathway in [Pathway::Pkc, Pathway::Camp] {
            let on = SympatheticParams {
                enabled: true,
                pathway,
                ..off
            };
            assert_eq!(on.modulate(base, 0.0), base);
            assert_eq!(on.factor(0.0), 1.0);
        }
    }

    #[test]
    fn each_unit_of_activity_adds_the_gain_of_what_remains() {
        let s = SympatheticParams {
            enabled: true,
            pathway: Pathway::Pkc,
            gain: 0.4,
        };
        assert!((s.factor(1.0) - 0.6).abs() < 1e-15);
        assert!((s.factor(2.0) - 0.36).abs() < 1e-15);
        assert!(s.factor(10.0) > 0.0 && s.factor(10.0) < s.factor(2.0));
        let base = Modulation {
            phsp27: 0.5,
            f_actin: 0.2,
            ..Modulation::NONE
        };
        let m = s.modulate(base, 1.0);
        assert!((m.phsp27 - 0.3).abs() < 1e-15);
        assert_eq!((m.lc20, m.f_actin, m.rok), (1.0, 0.2, 1.0));
        // cAMP: the other signals' factor 0.2 on actin goes back towards 1 by 40 % of 0.8
        let c = SympatheticParams {
            pathway: Pathway::Camp,
            ..s
        };
        let m = c.modulate(base, 1.0);
        assert!((m.f_actin - 0.52).abs() < 1e-15);
        assert_eq!((m.lc20, m.phsp27, m.rok), (1.0, 0.5, 1.0));
        assert_eq!(c.modulate(Modulation::NONE, 3.0), Modulation::NONE);
    }
}
