//! What a vessel reports: its outputs, length averages over the nodes.

use super::*;

/// Outputs (CGS). Flows, volume and compliance are those of the bed of `n_parallel`
/// vessels, resistance the bed's; areas, diameters, stresses and states are one vessel's.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Outputs {
    /// Flow into the inlet [cm³/s].
    pub q_in: f64,
    /// Flow out of the vessel outlet [cm³/s].
    pub q_out: f64,
    /// Flow out of the Windkessel into the venous side (q_out without Windkessel).
    pub q_venous: f64,
    pub a_in: f64,
    pub a_out: f64,
    /// Length-averaged lumen area [cm²].
    pub a_mean: f64,
    pub d_inner_mean: f64,
    pub d_outer_mean: f64,
    /// Volume compliance ∫ C_A dz [cm⁵/dyn].
    pub compliance: f64,
    /// Viscous (Poiseuille) resistance ∫ 8πμ/A² dz [dyn·s/cm⁵].
    pub resistance: f64,
    /// Lumen volume ∫ A dz [cm³].
    pub volume: f64,
    /// Pressure at the vessel outlet [dyn/cm²].
    pub p_outlet: f64,
    /// Windkessel node pressure (p_outlet without Windkessel).
    pub p_wk: f64,
    /// Signalling states ξ0 … ξ6 (Ca²⁺, ROK, pHSP27, pMLCP, pCofilin, pLC20, G-actin) [-];
    /// length-averaged over the nodes in node-wise tone mode.
    pub xi: [f64; 7],
    /// F-actin fraction 1 − ξ6 [-].
    pub f_actin: f64,
    /// Attached cross-bridge fraction n_AMp = 0.55 ξ5 [-] (0 with `active = false`).
    pub n_amp: f64,
    /// Normalised filament sliding ū_fs [-], length-averaged.
    pub u_fs: f64,
    /// Mid-wall active circumferential Cauchy stress σθ,a [dyn/cm²], length-averaged.
    pub active_stress: f64,
    /// pSE stiffness k_pSE (eq 4.15) [dyn/cm], length-averaged (0 with `active = false`).
    pub k_pse: f64,
    /// The tissue PO₂ the metabolic signal reads [dyn/cm²]: the compartment's, else the input.
    pub po2_tissue: f64,
    /// The metabolic signal's factor on its pathway's term (1 when off) [-].
    pub met_factor: f64,
    /// O₂ the bed's inflow brings and the tissue consumes [cm³ O₂/s] (0 without the
    /// tissue compartment).
    pub o2_delivery: f64,
    pub o2_consumption: f64,
    /// Wall shear stress of the flow, Poiseuille's 4μ|Q|/(πr³), length-averaged [dyn/cm²].
    pub wall_shear: f64,
    /// The shear signal's factor on its pathway's distance from full activation,
    /// length-averaged (1 when off) [-].
    pub shear_factor: f64,
    /// The CO₂ signal's factor on its pathway's term (1 when off) [-].
    pub co2_factor: f64,
    /// The sympathetic signal's factor on the ROK drive's distance from full activation
    /// (1 when off) [-].
    pub sympathetic_factor: f64,
}

impl Vessel {
    /// Current outputs.
    pub fn outputs(&self) -> Outputs {
        let st = &self.state;
        let n = self.seg.n_elements;
        let length = self.params.geometry.length;
        let inv_a2: Vec<f64> = st.a.iter().map(|a| self.seg.friction_coeff(*a)).collect();
        let d_in: Vec<f64> = st.r_inner.iter().map(|r| 2.0 * r).collect();
        let d_out: Vec<f64> = st.r_outer.iter().map(|r| 2.0 * r).collect();
        let p_outlet = st.p[n];
        let nodes = st.a.len();
        // inlet mode: one signalling state, reported as is; node-wise: length averages
        let xi_nodes: Vec<&signalling::State> =
            (0..nodes).map(|j| Self::xi_at(&st.xi, j)).collect();
        let avg = |f: &dyn Fn(usize) -> f64| -> f64 {
            if st.xi.len() == 1 {
                f(0)
            } else {
                mean(&(0..nodes).map(f).collect::<Vec<_>>())
            }
        };
        let xi: [f64; 7] = std::array::from_fn(|i| avg(&|j| xi_nodes[j][i]));
        let act: Vec<ActiveInputs> = xi_nodes.iter().map(|x| self.active_inputs(x)).collect();
        let sigma: Vec<f64> = act
            .iter()
            .zip(&st.sliding)
            .map(|(a, s)| chemomech::active_cauchy(&self.params.chemo, s.lambda, s.u, a))
            .collect();
        let shear: Vec<f64> = (0..nodes)
            .map(|j| self.wall_shear(st.a[j], st.q[j]))
            .collect();
        // a bed of n_parallel vessels: flows, volume and compliance n times one vessel's,
        // resistance 1/n; everything else is one vessel's
        let bed = self.params.n_parallel;
        Outputs {
            q_in: st.q[0] * bed,
            q_out: st.q[n] * bed,
            q_venous: bed * self.outlet.q_venous(st.q[n], st.p_z, st.inputs.p_venous),
            a_in: st.a[0],
            a_out: st.a[n],
            a_mean: mean(&st.a),
            d_inner_mean: mean(&d_in),
            d_outer_mean: mean(&d_out),
            compliance: mean(&st.c) * length * bed,
            resistance: mean(&inv_a2) * length / bed,
            volume: mean(&st.a) * length * bed,
            p_outlet,
            p_wk: self.outlet.p_behind(p_outlet, st.p_z),
            xi,
            f_actin: 1.0 - xi[signalling::GACTIN],
            n_amp: avg(&|j| act[j].n_amp),
            u_fs: mean(&st.sliding.iter().map(|s| s.u).collect::<Vec<_>>()),
            active_stress: mean(&sigma),
            k_pse: avg(&|j| act[j].k_pse),
            po2_tissue: self.po2_tissue(&st.inputs),
            met_factor: self
                .params
                .metabolic
                .factor_at(self.met_activation(&st.inputs, false)),
            o2_delivery: self.tissue_on(|t| {
                (st.q[0] * bed).max(0.0) * t.content(st.inputs.signals.p_o2_arterial)
            }),
            o2_consumption: self.tissue_on(|t| t.consumption(st.po2)),
            co2_factor: self.params.co2.factor(st.inputs.signals.p_co2_arterial),
            sympathetic_factor: self
                .params
                .sympathetic
                .factor(st.inputs.signals.sympathetic),
            wall_shear: mean(&shear),
            shear_factor: match self.params.tone_mode {
                _ if !self.params.shear.enabled => 1.0,
                ToneMode::Inlet => self.params.shear.factor(shear[0]),
                ToneMode::Nodewise => mean(
                    &shear
                        .iter()
                        .map(|t| self.params.shear.factor(*t))
                        .collect::<Vec<_>>(),
                ),
            },
        }
    }
}

impl Vessel {
    /// The tissue PO₂ the metabolic signal reads: the compartment's, else the input's.
    pub(super) fn po2_tissue(&self, inputs: &Inputs) -> f64 {
        if self.params.tissue.enabled {
            self.state.po2
        } else {
            inputs.signals.p_o2_tissue
        }
    }

    /// The metabolic signal's activation: its lagged state (τ > 0, after the
    /// initialisation and in transients), else A(PO₂) at once ([`crate::signals::metabolic`]).
    pub(super) fn met_activation(&self, inputs: &Inputs, steady: bool) -> f64 {
        let m = &self.params.metabolic;
        if m.tau > 0.0 && !steady {
            self.state.met_a
        } else {
            m.activation(self.po2_tissue(inputs))
        }
    }

    /// The metabolic, CO₂ and sympathetic signals' modulation of the signalling
    /// (`steady`: as in a steady state, the metabolic activation at its equilibrium):
    /// [`signalling::Modulation::NONE`], exactly, when all are off.
    pub(super) fn modulation(&self, inputs: &Inputs, steady: bool) -> signalling::Modulation {
        let m = &self.params.metabolic;
        let base = if m.enabled {
            m.modulation_at(self.met_activation(inputs, steady))
        } else {
            signalling::Modulation::NONE
        };
        let s = &inputs.signals;
        let p = &self.params;
        p.sympathetic
            .modulate(p.co2.modulate(base, s.p_co2_arterial), s.sympathetic)
    }

    /// Wall shear stress of flow `q` through a lumen of area `a` [dyn/cm²]
    /// ([`crate::signals::shear::wall_shear`], the friction's viscosity at `a`).
    pub(super) fn wall_shear(&self, a: f64, q: f64) -> f64 {
        crate::signals::shear::wall_shear(self.seg.viscosity.at_area(a), a, q)
    }

    /// `base` with the shear signal at a node of lumen area `a` and flow `q` added:
    /// `base` itself, exactly, when the signal is off.
    pub(super) fn shear_modulation(
        &self,
        base: signalling::Modulation,
        a: f64,
        q: f64,
    ) -> signalling::Modulation {
        let s = &self.params.shear;
        if !s.enabled {
            return base;
        }
        s.modulate(base, self.wall_shear(a, q))
    }

    /// `f` of the tissue compartment's parameters, 0 without the compartment.
    fn tissue_on(&self, f: impl Fn(&crate::signals::metabolic::TissueParams) -> f64) -> f64 {
        let t = &self.params.tissue;
        if t.enabled {
            f(t)
        } else {
            0.0
        }
    }
}

/// Trapezoidal mean over the nodes.
fn mean(v: &[f64]) -> f64 {
    let n = v.len() - 1;
    if n == 0 {
        return v[0];
    }
    (v.iter().sum::<f64>() - 0.5 * (v[0] + v[n])) / n as f64
}
