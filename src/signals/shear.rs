//! Shear-dependent control of the wall (issue 19 §1; docs/model-card-shear.md): the wall
//! shear stress of the segment's own flow activates a constricting pathway of the
//! signalling network, node by node. Cerebral arteries constrict to luminal flow, unlike
//! most beds: the rat MCA and its penetrating arterioles constrict ~20 % with increasing
//! flow, 8 % at 20 dyn/cm², without their endothelium, through β3 integrins (Bryan et al.
//! 2001), with 20-HETE and thromboxane (TP) receptors as mediators (Toth et al. 2011,
//! Szenasi et al. 2021; `data/shear_cerebral_arteries.csv`). Off by default: then nothing
//! here is evaluated and the vessel is the thesis's, bit for bit.
//!
//! Units are the crate's (CGS): shear stress in dyn/cm², flows in cm³/s, areas in cm².

use crate::bounds::{ParamError, Range};
use crate::signalling::Modulation;
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// Where the shear signal acts (docs/model-card-shear.md §1): on the drive of one of the
/// thesis's pressure-activated kinases, which the signal pushes towards full activation.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum Pathway {
    /// PKC: 20-HETE activates PKC, which phosphorylates HSP27 (ξ2, eq 3.14) and so
    /// polymerises actin through χ8 (eq 3.18).
    #[default]
    Pkc,
    /// ROK: integrins activate RhoA/ROK (ξ1, eq 3.13), which inhibits MLCP (χ3) and
    /// phosphorylates cofilin (χ4).
    Rok,
}

/// The shear signal: S(τ) = τⁿ/(τⁿ + Kⁿ), 0 without flow, ½ at τ = K, towards 1 at high
/// shear; the pathway's drive χ becomes 1 − (1 − χ)(1 − g S), so g is the fraction of the
/// kinase's remaining activity range the signal can add.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ShearParams {
    pub enabled: bool,
    pub pathway: Pathway,
    /// K: wall shear stress of half activation [dyn/cm²].
    pub k_shear: f64,
    /// n: the activation's Hill exponent.
    pub n: f64,
    /// g: the largest fraction of the kinase's remaining range the signal adds.
    pub gain: f64,
}

impl Default for ShearParams {
    fn default() -> Self {
        Self {
            enabled: false,
            pathway: Pathway::Pkc,
            k_shear: 20.0,
            n: 2.0,
            gain: 0.5,
        }
    }
}

impl ShearParams {
    /// 0.01 to 50 Pa: below the shear of large veins to above the highest arteriolar.
    pub const K_SHEAR: Range = Range::new(0.1, 500.0, "0.01 to 50 Pa");

    pub fn validate(&self) -> Result<(), ParamError> {
        Self::K_SHEAR.check("shear.k_shear", self.k_shear)?;
        Range::SIGNAL_EXPONENT.check("shear.n", self.n)?;
        Range::FRACTION.check("shear.gain", self.gain)
    }

    /// S(τ) = τⁿ/(τⁿ + Kⁿ) = 1/(1 + (K/τ)ⁿ) of the magnitude of the shear; 0 without.
    pub fn activation(&self, tau: f64) -> f64 {
        let tau = tau.abs();
        if tau == 0.0 || !tau.is_finite() {
            return if tau == 0.0 { 0.0 } else { 1.0 };
        }
        1.0 / (1.0 + (self.k_shear / tau).powf(self.n))
    }

    /// The factor 1 − g S(τ) on the distance of the pathway's drive from full activation;
    /// exactly 1 when off.
    pub fn factor(&self, tau: f64) -> f64 {
        if !self.enabled {
            return 1.0;
        }
        1.0 - self.gain * self.activation(tau)
    }

    /// `base` (another signal's modulation) with this signal's at wall shear `tau` added;
    /// `base` itself, exactly, when off.
    pub fn modulate(&self, base: Modulation, tau: f64) -> Modulation {
        if !self.enabled {
            return base;
        }
        let f = self.factor(tau);
        match self.pathway {
            Pathway::Pkc => Modulation {
                phsp27: base.phsp27 * f,
                ..base
            },
            Pathway::Rok => Modulation {
                rok: base.rok * f,
                ..base
            },
        }
    }
}

/// Wall shear stress of Poiseuille flow `q` through a lumen of area `a` with viscosity
/// `mu`: τ = 4 μ |Q| / (π r³), r = √(A/π), the shear of the friction term 8πμQ/A of
/// eq 2.56 (ζ = 2) spread over the wall 2πr [dyn/cm²].
pub fn wall_shear(mu: f64, a: f64, q: f64) -> f64 {
    let r = (a / PI).sqrt();
    4.0 * mu * q.abs() / (PI * r * r * r)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn off_leaves_the_modulation_untouched() {
        let s = ShearParams::default();
        let base = Modulation {
            lc20: 0.7,
            ..Modulation::NONE
        };
        assert_eq!(s.modulate(base, 35.0), base);
        assert_eq!(s.factor(35.0), 1.0);
    }

    #[test]
    fn activation_is_a_hill_function_of_the_shear_magnitude() {
        let s = ShearParams {
            enabled: true,
            ..ShearParams::default()
        };
        assert_eq!(s.activation(0.0), 0.0);
        assert!((s.activation(s.k_shear) - 0.5).abs() < 1e-15);
        assert_eq!(s.activation(-10.0), s.activation(10.0));
        assert!(s.activation(1e6) > 0.999_999);
        let m = s.modulate(Modulation::NONE, s.k_shear);
        assert_eq!(m.phsp27, 1.0 - 0.5 * s.gain);
        assert_eq!((m.rok, m.lc20, m.f_actin), (1.0, 1.0, 1.0));
    }

    #[test]
    fn poiseuille_wall_shear_balances_the_pressure_drop() {
        // a tube of length L with Poiseuille flow Q = π r⁴ ΔP/(8 μ L): the wall's shear
        // 2π r L τ balances the drop's force π r² ΔP, so τ = ΔP r/(2L)
        let (mu, r, l, dp): (f64, f64, f64, f64) = (0.035, 0.0093, 0.2, 1333.22);
        let q = PI * r.powi(4) * dp / (8.0 * mu * l);
        let tau = wall_shear(mu, PI * r * r, q);
        let balance = dp * r / (2.0 * l);
        assert!(
            (tau - balance).abs() <= 1e-12 * balance,
            "{tau} vs {balance}"
        );
        assert_eq!(wall_shear(mu, PI * r * r, -q), tau);
    }
}
