//! Cell signalling network (thesis ch. 3.3, eqs 3.9, 3.12-3.18, Table 3.3; model-card-active §9).
//!
//! Pressure drives seven normalised intracellular states ξ ∈ [0, 1] through nine
//! activation functions χᵢ. With one time constant τ (model-card-active §9), every equation has
//! the form τ ξᵢ' = aᵢ − bᵢ ξᵢ, where aᵢ, bᵢ ≥ 0 depend only on P̄ and on states with a
//! lower index: the network is a feed-forward DAG and the index order is topological
//! (ξ0, ξ1, ξ2 from P̄; ξ3, ξ4 from ξ1; ξ5 from ξ0, ξ3; ξ6 from ξ4, ξ2).
//!
//! **Decision (beyond the model of record; model-card-active §9):** every activation input is clamped to [0, 1] (so
//! P ≥ P_ref responds as P_ref). Eq 3.9 exceeds 1 for inputs above 1 (χ1 tends to
//! ≈ 6·10¹¹ as P̄ → ∞), which would push states out of [0, 1] and could make b5 < 0.

use crate::bounds::{ParamError, Range};
use crate::units::MMHG;
use serde::{Deserialize, Serialize};

/// Activation function of eq 3.9: χ(x) = χ₀ + (1 − χ₀)(1 + Kⁿ) xⁿ / (xⁿ + Kⁿ).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Activation {
    pub chi0: f64,
    pub k: f64,
    pub n: f64,
}

impl Activation {
    pub const fn new(chi0: f64, k: f64, n: f64) -> Self {
        Self { chi0, k, n }
    }

    /// χ(x) of eq 3.9, with χ(0) = χ₀ and χ(1) = 1 (eq 3.10). Negative x counts as 0;
    /// NaN propagates. Evaluated without xⁿ and Kⁿ (`Hill::gain`), so finite and
    /// NaN-free for any x ≥ 0 and any finite K, n > 0 (n = 521.5 and K = 6413 overflow
    /// xⁿ, Kⁿ if computed directly).
    pub fn eval(&self, x: f64) -> f64 {
        Hill::new(self).eval(x, &mut LnMemo::default())
    }

    /// χ₀ (below 1, so that χ rises from χ(0) = χ₀ to χ(1) = 1).
    pub const CHI0: Range = Range::new(0.0, 0.999, "a fraction below 1");
    /// K: Table 3.3 spans 0.219 to 6413.
    pub const K: Range = Range::new(1e-4, 1e5, "activation thresholds");
    /// n: Table 3.3 spans 0.464 to 521.5.
    pub const N: Range = Range::new(1e-2, 1e3, "Hill exponents");

    /// Checks χ₀, K and n against their ranges; `names` are the parameter paths of
    /// (chi0, k, n) used in the error.
    fn validate(&self, names: &[&'static str; 3]) -> Result<(), ParamError> {
        Self::CHI0.check(names[0], self.chi0)?;
        Self::K.check(names[1], self.k)?;
        Self::N.check(names[2], self.n)
    }
}

/// An [`Activation`] with its parameter-only terms evaluated once: ln K, 1 + Kⁿ and the
/// softplus tail of u = n ln K (the vessel evaluates nine of them every step, issue 9).
#[derive(Debug, Clone, Copy, PartialEq)]
struct Hill {
    chi0: f64,
    n: f64,
    ln_k: f64,
    /// 1 + Kⁿ = 1 + e^u (∞ where it overflows: then χ is evaluated in logs).
    one_plus_kn: f64,
    /// u = n ln K and its tail ln(1 + e^−|u|).
    u: f64,
    tail_u: f64,
}

/// The softplus tail ln(1 + e^−|z|).
fn tail(z: f64) -> f64 {
    (-z.abs()).exp().ln_1p()
}

impl Hill {
    fn new(a: &Activation) -> Self {
        let ln_k = a.k.ln();
        let u = a.n * ln_k;
        Hill {
            chi0: a.chi0,
            n: a.n,
            ln_k,
            one_plus_kn: 1.0 + u.exp(),
            u,
            tail_u: tail(u),
        }
    }

    /// χ(x) of eq 3.9, with χ(0) = χ₀ and χ(1) = 1 (eq 3.10). Negative x counts as 0;
    /// NaN propagates.
    /// NaN propagates. ln x from `memo` (shared with the Hill function evaluated before,
    /// if it had the same input).
    fn eval(&self, x: f64, memo: &mut LnMemo) -> f64 {
        if x.is_nan() {
            return f64::NAN;
        }
        if x <= 0.0 {
            return self.chi0;
        }
        self.chi0 + (1.0 - self.chi0) * self.gain(memo.ln(x))
    }

    /// (1 + Kⁿ) xⁿ/(xⁿ + Kⁿ) = (1 + Kⁿ)/(1 + e^w), w = n ln(K/x), with one `exp` of
    /// −|w| ≤ 0 (no overflow); in logs ([`Hill::ln_gain`]) where 1 + Kⁿ overflows.
    /// Of `lx` = ln x.
    fn gain(&self, lx: f64) -> f64 {
        if !self.one_plus_kn.is_finite() {
            return self.ln_gain(lx).exp();
        }
        let w = self.n * (self.ln_k - lx);
        let y = (-w.abs()).exp();
        let sigmoid = if w >= 0.0 {
            y / (1.0 + y)
        } else {
            1.0 / (1.0 + y)
        };
        self.one_plus_kn * sigmoid
    }

    /// ln[(1 + Kⁿ) xⁿ/(xⁿ + Kⁿ)] = softplus(u) − softplus(w), u = n ln K,
    /// w = n ln(K/x), softplus(z) = max(z, 0) + ln(1 + e^−|z|). The difference of the
    /// max terms is taken case-wise (u − w = n ln x exactly) to avoid ∞ − ∞.
    fn ln_gain(&self, lx: f64) -> f64 {
        let (u, w) = (self.u, self.n * (self.ln_k - lx));
        let head = match (u >= 0.0, w >= 0.0) {
            (true, true) => self.n * lx,
            (true, false) => u,
            (false, true) => -w,
            (false, false) => 0.0,
        };
        head + self.tail_u - tail(w)
    }
}

/// The last input of a Hill function and its logarithm: consecutive Hill functions of
/// one input (χ0-χ2 of the pressure, χ3-χ4 of ROK) share one `ln`.
#[derive(Debug, Clone, Copy)]
struct LnMemo {
    x: f64,
    ln: f64,
}

impl Default for LnMemo {
    /// Of no input (NaN never equals one).
    fn default() -> Self {
        LnMemo {
            x: f64::NAN,
            ln: f64::NAN,
        }
    }
}

impl LnMemo {
    /// ln x, computed unless x is the last input.
    fn ln(&mut self, x: f64) -> f64 {
        if x != self.x {
            *self = LnMemo { x, ln: x.ln() };
        }
        self.ln
    }
}

/// Parameter paths of χ0 … χ8 (chi0, k, n), for validation errors.
const CHI_NAMES: [[&str; 3]; 9] = [
    [
        "signalling.chi[0].chi0",
        "signalling.chi[0].k",
        "signalling.chi[0].n",
    ],
    [
        "signalling.chi[1].chi0",
        "signalling.chi[1].k",
        "signalling.chi[1].n",
    ],
    [
        "signalling.chi[2].chi0",
        "signalling.chi[2].k",
        "signalling.chi[2].n",
    ],
    [
        "signalling.chi[3].chi0",
        "signalling.chi[3].k",
        "signalling.chi[3].n",
    ],
    [
        "signalling.chi[4].chi0",
        "signalling.chi[4].k",
        "signalling.chi[4].n",
    ],
    [
        "signalling.chi[5].chi0",
        "signalling.chi[5].k",
        "signalling.chi[5].n",
    ],
    [
        "signalling.chi[6].chi0",
        "signalling.chi[6].k",
        "signalling.chi[6].n",
    ],
    [
        "signalling.chi[7].chi0",
        "signalling.chi[7].k",
        "signalling.chi[7].n",
    ],
    [
        "signalling.chi[8].chi0",
        "signalling.chi[8].k",
        "signalling.chi[8].n",
    ],
];

/// Parameter paths of τ_ξ0 … τ_ξ6, for validation errors.
const TAU_XI_NAMES: [&str; 7] = [
    "signalling.tau_xi[0]",
    "signalling.tau_xi[1]",
    "signalling.tau_xi[2]",
    "signalling.tau_xi[3]",
    "signalling.tau_xi[4]",
    "signalling.tau_xi[5]",
    "signalling.tau_xi[6]",
];

/// Parameters of the signalling network (Table 3.3, ch. 4.3.1-4.3.2).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SignallingParams {
    /// Reference pressure of P̄ = P/P_ref, dyn/cm² (140 mmHg, ch. 3.3.2).
    pub p_ref: f64,
    /// Common time constant τ of eqs 3.12-3.18, s (1 s, ch. 4.3.2).
    pub tau: f64,
    /// One time constant per state, s (the thesis's next step, ch. 6.2); 0 (the default)
    /// means the common `tau`, so that results are unchanged, bit for bit, when none is set.
    #[serde(default)]
    pub tau_xi: [f64; 7],
    /// χ0 … χ8 (Table 3.3).
    pub chi: [Activation; 9],
    /// ξ1 (ROK) held by H1152, 0.3 µM (ch. 4.3.1).
    pub h1152_rok: f64,
    /// ξ2 (pHSP27) held by GF109203X, 3.0 µM (ch. 4.3.1).
    pub gf_phsp27: f64,
}

impl Default for SignallingParams {
    fn default() -> Self {
        Self {
            p_ref: 140.0 * MMHG,
            tau: 1.0,
            tau_xi: [0.0; 7],
            chi: [
                Activation::new(0.131, 15.47, 0.464),  // χ0(P̄) → Ca²⁺
                Activation::new(0.181, 6413.0, 3.083), // χ1(P̄) → ROK
                Activation::new(0.0, 0.926, 0.558),    // χ2(P̄) → pHSP27 (PKC)
                Activation::new(0.0, 0.512, 1.325),    // χ3(ξ1) → pMLCP
                Activation::new(0.419, 0.219, 15.83),  // χ4(ξ1) → pCofilin
                Activation::new(0.0, 0.423, 521.5),    // χ5(ξ0) → LC20 phosphorylation
                Activation::new(0.02, 0.332, 10.68),   // χ6(ξ3) → MLCP inhibition
                Activation::new(0.187, 0.44, 88.7),    // χ7(ξ4) → G-actin loss (Cofilin)
                Activation::new(0.142, 4401.0, 1.408), // χ8(ξ2) → G-actin loss (HSP27)
            ],
            h1152_rok: 0.12,
            gf_phsp27: 0.1,
        }
    }
}

impl SignallingParams {
    /// τ [s]: the thesis's 1 s, from fast (ms) to slow (tens of minutes) processes.
    pub const TAU: Range = Range::new(1e-3, 1e3, "1 ms to 1000 s");
    /// τ_ξi [s]: 0 for the common τ, else as τ.
    pub const TAU_XI: Range = Range::new(0.0, 1e3, "0 (the common tau) or 1 ms to 1000 s");

    /// The time constant of state `i`: its own, or the common τ.
    pub fn tau_of(&self, i: usize) -> f64 {
        if self.tau_xi[i] > 0.0 {
            self.tau_xi[i]
        } else {
            self.tau
        }
    }

    /// P_ref [dyn/cm²]: the thesis's 140 mmHg, within 10 to 1000 mmHg.
    pub const P_REF: Range = Range::new(10.0 * MMHG, 1000.0 * MMHG, "10 to 1000 mmHg");

    /// Checks every parameter against its admissible range; the error names it by its
    /// path in [`crate::params::Params`] (`signalling.tau`, `signalling.chi[3].k`, …).
    pub fn validate(&self) -> Result<(), ParamError> {
        Self::TAU.check("signalling.tau", self.tau)?;
        for (name, &t) in TAU_XI_NAMES.iter().zip(&self.tau_xi) {
            Self::TAU_XI.check(name, t)?;
            crate::bounds::check(
                name,
                t,
                t == 0.0 || t >= Self::TAU.min,
                "must be 0 (the common tau) or in [0.001, 1000] s",
            )?;
        }
        Self::P_REF.check("signalling.p_ref", self.p_ref)?;
        for (c, names) in self.chi.iter().zip(&CHI_NAMES) {
            c.validate(names)?;
        }
        Range::FRACTION.check("signalling.h1152_rok", self.h1152_rok)?;
        Range::FRACTION.check("signalling.gf_phsp27", self.gf_phsp27)
    }
}

/// Pharmacological / bath conditions (ch. 4.3.1). All false: the control vessel.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Interventions {
    /// Calcium-free bath (passive case): χ1 = χ3 = χ5 = 0, hence ξ5 → 0.
    pub calcium_free: bool,
    /// ROK inhibitor H1152: ξ1 held at `h1152_rok`.
    pub h1152: bool,
    /// PKC inhibitor GF109203X: ξ2 held at `gf_phsp27`.
    pub gf109203x: bool,
}

/// ξ0 … ξ6, normalised to [0, 1].
pub type State = [f64; 7];

pub const CA: usize = 0;
pub const ROK: usize = 1;
pub const PHSP27: usize = 2;
pub const PMLCP: usize = 3;
pub const PCOFILIN: usize = 4;
pub const PLC20: usize = 5;
pub const GACTIN: usize = 6;

pub const STATE_NAMES: [&str; 7] = [
    "Ca", "ROK", "pHSP27", "pMLCP", "pCofilin", "pLC20", "G_actin",
];

pub const STATE_DESCRIPTIONS: [&str; 7] = [
    "Normalised intracellular Ca2+ concentration (xi0)",
    "Normalised Rho-associated kinase activity (xi1)",
    "Normalised phosphorylated HSP27 level (xi2)",
    "Normalised phosphorylated MLCP level (xi3)",
    "Normalised phosphorylated Cofilin level (xi4)",
    "Fraction of phosphorylated myosin light chains, pLC20 (xi5)",
    "Normalised G-actin content (xi6); F-actin = 1 - xi6",
];

/// Right-hand side of one state equation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Rate {
    /// τ ξ' = a − b ξ, with a, b ≥ 0.
    Linear { a: f64, b: f64 },
    /// ξ held at this value by an intervention (ξ' = 0).
    Fixed(f64),
}

impl Rate {
    /// The equilibrium ξ∞ = a/b. b = 0 happens only with a = 0 (ξ5 when χ5 = 0 and
    /// χ6 = 1), where every value is an equilibrium; 0 is returned.
    pub fn steady(self) -> f64 {
        match self {
            Rate::Linear { a, b } if b > 0.0 => a / b,
            Rate::Linear { .. } => 0.0,
            Rate::Fixed(v) => v,
        }
    }

    /// dξ/dt at ξ = x.
    pub fn derivative(self, x: f64, tau: f64) -> f64 {
        match self {
            Rate::Linear { a, b } => (a - b * x) / tau,
            Rate::Fixed(_) => 0.0,
        }
    }

    /// Exact solution after a scaled time h = dt/τ ≥ 0 with a, b frozen:
    /// ξ∞ + (x − ξ∞) e^{−b h}, a convex combination, so stable for any h.
    pub fn advance(self, x: f64, h: f64) -> f64 {
        match self {
            Rate::Linear { a, b } if b > 0.0 => {
                let xs = a / b;
                xs + (x - xs) * (-b * h).exp()
            }
            Rate::Linear { a, .. } => x + a * h,
            Rate::Fixed(v) => v,
        }
    }

    /// [`Rate::advance`] with e^{−h} given: the relaxations (b = 1) then need no `exp`
    /// (the same decay every step of one length, [`Decays`]).
    fn advance_decayed(self, x: f64, h: f64, e_h: f64) -> f64 {
        match self {
            Rate::Linear { a, b: 1.0 } => a + (x - a) * e_h,
            _ => self.advance(x, h),
        }
    }
}

/// Factors extrinsic signals put on the network. The metabolic one ([`crate::signals::metabolic`])
/// and the CO₂ one ([`crate::signals::co2`], multiplied in) scale the rate χ5 at which Ca²⁺
/// phosphorylates LC20 (eq 3.17: Ca²⁺ desensitisation) or the actin polymerisation
/// χ7 χ8 (eq 3.18: depolymerisation). The shear one
/// ([`crate::signals::shear`]) scales the distance 1 − χ of the ROK (eq 3.13) or PKC (pHSP27,
/// eq 3.14) drive from full activation. Each in [0, 1]; exactly 1 leaves its term
/// untouched, bit for bit.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Modulation {
    pub lc20: f64,
    pub f_actin: f64,
    pub rok: f64,
    pub phsp27: f64,
}

impl Modulation {
    pub const NONE: Modulation = Modulation {
        lc20: 1.0,
        f_actin: 1.0,
        rok: 1.0,
        phsp27: 1.0,
    };
}

/// A drive χ pushed towards full activation: 1 − (1 − χ) f; χ itself when f = 1.
fn towards_one(chi: f64, f: f64) -> f64 {
    if f == 1.0 {
        chi
    } else {
        1.0 - (1.0 - chi) * f
    }
}

/// The signalling network of a parameter set with its parameter-only terms evaluated
/// once (the Hill functions' constants), for the vessel's every step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Network {
    params: SignallingParams,
    hill: [Hill; 9],
}

/// The relaxations' decays e^{−Δt/τᵢ} over steps of length `dt`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Decays {
    dt: f64,
    h: [f64; 7],
    e: [f64; 7],
}

impl Network {
    pub fn new(params: &SignallingParams) -> Self {
        Network {
            params: *params,
            hill: std::array::from_fn(|i| Hill::new(&params.chi[i])),
        }
    }

    /// χᵢ of an input clamped to [0, 1] (module-level decision), so χᵢ ∈ [χ₀, 1].
    fn chi(&self, i: usize, x: f64, memo: &mut LnMemo) -> f64 {
        self.hill[i].eval(x.clamp(0.0, 1.0), memo)
    }

    fn pbar(&self, pressure: f64) -> f64 {
        pressure / self.params.p_ref
    }

    /// Rate of state `i` at normalised pressure `pbar`, using only x[j] for j < i, with an
    /// extrinsic signal's [`Modulation`] (none: the thesis's network, untouched); `memo`
    /// carries the last Hill input's ln from the rate before (evaluate the states in
    /// order with one memo).
    fn rate_at(
        &self,
        pbar: f64,
        m: Modulation,
        iv: Interventions,
        x: &State,
        i: usize,
        memo: &mut LnMemo,
    ) -> Rate {
        let p = &self.params;
        let mut chi = |k: usize, x: f64| self.chi(k, x, memo);
        let cf = |v: f64| if iv.calcium_free { 0.0 } else { v };
        let relax = |a: f64| Rate::Linear { a, b: 1.0 };
        match i {
            CA => relax(chi(0, pbar)),                   // eq 3.12
            ROK if iv.h1152 => Rate::Fixed(p.h1152_rok), // ch. 4.3.1
            // eq 3.13; a shear signal pushes the drive towards 1 (none: untouched)
            ROK => relax(cf(towards_one(chi(1, pbar), m.rok))),
            PHSP27 if iv.gf109203x => Rate::Fixed(p.gf_phsp27), // ch. 4.3.1
            PHSP27 => relax(towards_one(chi(2, pbar), m.phsp27)), // eq 3.14
            PMLCP => relax(cf(chi(3, x[ROK]))),                 // eq 3.15
            PCOFILIN => relax(chi(4, x[ROK])),                  // eq 3.16
            PLC20 => {
                // eq 3.17: τ ξ5' = χ5 (1 − ξ5) − (1 − χ6) ξ5
                let c5 = cf(chi(5, x[CA]));
                // a signal's Ca2+ desensitisation scales χ5 (none: the thesis's, untouched)
                let c5 = if m.lc20 == 1.0 { c5 } else { c5 * m.lc20 };
                let c6 = chi(6, x[PMLCP]);
                Rate::Linear {
                    a: c5,
                    b: c5 + (1.0 - c6),
                }
            }
            // eq 3.18: (1 − χ7) OR (1 − χ8) = 1 − χ7 χ8
            GACTIN => {
                let polymerising = chi(7, x[PCOFILIN]) * chi(8, x[PHSP27]);
                // a signal's actin depolymerisation scales it (none: untouched)
                let polymerising = if m.f_actin == 1.0 {
                    polymerising
                } else {
                    polymerising * m.f_actin
                };
                relax(1.0 - polymerising)
            }
            _ => panic!("signalling state index {i} out of range"),
        }
    }

    /// Rates of all states at `x` (each uses only its upstream entries of `x`).
    /// `pressure` in dyn/cm².
    pub fn rates(&self, pressure: f64, iv: Interventions, x: &State) -> [Rate; 7] {
        let pb = self.pbar(pressure);
        let mut memo = LnMemo::default();
        std::array::from_fn(|i| self.rate_at(pb, Modulation::NONE, iv, x, i, &mut memo))
    }

    /// Exact steady state (ξ' = 0), solved in topological order. `pressure` in dyn/cm².
    pub fn steady_state(&self, pressure: f64, iv: Interventions) -> State {
        self.steady_state_with(pressure, Modulation::NONE, iv)
    }

    /// [`Network::steady_state`] under a signal's [`Modulation`].
    pub fn steady_state_with(&self, pressure: f64, m: Modulation, iv: Interventions) -> State {
        let pb = self.pbar(pressure);
        let mut x = [0.0; 7];
        let mut memo = LnMemo::default();
        for i in 0..7 {
            x[i] = self.rate_at(pb, m, iv, &x, i, &mut memo).steady();
        }
        x
    }

    /// The decays of steps of length `dt` ≥ 0 s (negative counts as 0).
    pub fn decays(&self, dt: f64) -> Decays {
        let h: [f64; 7] = std::array::from_fn(|i| dt.max(0.0) / self.params.tau_of(i));
        Decays {
            dt,
            h,
            e: h.map(|h| (-h).exp()),
        }
    }

    /// [`step`] with the decays of its length (`decays.dt` is the step).
    pub fn step(&self, state: &mut State, pressure: f64, decays: &Decays, iv: Interventions) {
        self.step_with(state, pressure, Modulation::NONE, decays, iv)
    }

    /// [`Network::step`] under an extrinsic signal's [`Modulation`] (the metabolic
    /// signal's pathways, [`crate::signals::metabolic`]).
    pub fn step_with(
        &self,
        state: &mut State,
        pressure: f64,
        m: Modulation,
        decays: &Decays,
        iv: Interventions,
    ) {
        let pb = self.pbar(pressure);
        let mut memo = LnMemo::default();
        for i in 0..7 {
            let rate = self.rate_at(pb, m, iv, state, i, &mut memo);
            state[i] = rate.advance_decayed(state[i], decays.h[i], decays.e[i]);
        }
    }
}

impl Decays {
    /// The step length these decays are for.
    pub fn dt(&self) -> f64 {
        self.dt
    }
}

/// Rates of all states at `x` (each uses only its upstream entries of `x`).
/// `pressure` in dyn/cm².
pub fn rates(p: &SignallingParams, pressure: f64, iv: Interventions, x: &State) -> [Rate; 7] {
    Network::new(p).rates(pressure, iv, x)
}

/// dξ/dt (eqs 3.12-3.18); 0 for states held by an intervention.
pub fn derivatives(p: &SignallingParams, pressure: f64, iv: Interventions, x: &State) -> State {
    let r = rates(p, pressure, iv, x);
    std::array::from_fn(|i| r[i].derivative(x[i], p.tau_of(i)))
}

/// Exact steady state (ξ' = 0), solved in topological order. `pressure` in dyn/cm².
pub fn steady_state(p: &SignallingParams, pressure: f64, iv: Interventions) -> State {
    Network::new(p).steady_state(pressure, iv)
}

/// Advances `state` by `dt` ≥ 0 s (negative counts as 0) at constant `pressure`
/// (dyn/cm²): each state takes the exact exponential solution with a, b frozen at the
/// upstream states already advanced in this step. Unconditionally stable, exact for
/// constant upstream inputs, keeps states in [0, 1], and its fixed point is
/// [`steady_state`].
pub fn step(p: &SignallingParams, state: &mut State, pressure: f64, dt: f64, iv: Interventions) {
    let net = Network::new(p);
    net.step(state, pressure, &net.decays(dt), iv);
}

#[cfg(test)]
mod tests {
    use super::*;

    const CONTROL: Interventions = Interventions {
        calcium_free: false,
        h1152: false,
        gf109203x: false,
    };

    fn mmhg(v: f64) -> f64 {
        v * MMHG
    }

    #[test]
    fn activation_endpoints() {
        for (i, c) in SignallingParams::default().chi.iter().enumerate() {
            assert_eq!(c.eval(0.0), c.chi0, "chi{i}(0)");
            assert_eq!(c.eval(-3.0), c.chi0, "chi{i}(-3)");
            assert!(
                (c.eval(1.0) - 1.0).abs() < 1e-15,
                "chi{i}(1) = {}",
                c.eval(1.0)
            );
        }
    }

    #[test]
    fn activation_matches_direct_formula() {
        for c in SignallingParams::default()
            .chi
            .iter()
            .filter(|c| c.n < 20.0)
        {
            for x in [0.05_f64, 0.3, 0.7, 0.95, 1.3] {
                let (xn, kn) = (x.powf(c.n), c.k.powf(c.n));
                let direct = c.chi0 + (1.0 - c.chi0) * (1.0 + kn) * xn / (xn + kn);
                assert!((c.eval(x) - direct).abs() <= 1e-13 * direct, "{c:?} at {x}");
            }
        }
    }

    #[test]
    fn activation_extremes_are_finite() {
        let mut fns = SignallingParams::default().chi.to_vec();
        fns.extend([
            Activation::new(0.1, 1e300, 1e300),
            Activation::new(0.1, 1e-300, 1e300),
            Activation::new(0.0, 0.5, 1e6),
            Activation::new(0.3, 6413.0, 1e6),
            Activation::new(0.0, 1.0, 521.5),
        ]);
        let xs = [
            0.0,
            5e-324,
            1e-300,
            1e-10,
            0.5,
            0.999,
            1.0,
            1.001,
            2.0,
            1e10,
            1e300,
            f64::MAX,
            f64::INFINITY,
        ];
        for c in &fns {
            for x in xs {
                let v = c.eval(x);
                assert!(!v.is_nan() && v >= c.chi0, "{c:?} at {x}: {v}");
                if x <= 1.0 {
                    assert!(v <= 1.0 + 1e-15, "{c:?} at {x}: {v}");
                }
            }
            assert!((c.eval(1.0) - 1.0).abs() < 1e-15, "{c:?}");
        }
    }

    #[test]
    fn activation_is_monotonic() {
        for c in SignallingParams::default().chi {
            let mut prev = c.eval(0.0);
            for j in 1..=3000 {
                let v = c.eval(j as f64 * 5e-4);
                assert!(v >= prev, "{c:?} decreases at {}", j as f64 * 5e-4);
                prev = v;
            }
        }
    }

    #[test]
    fn validate_names_the_parameter() {
        let p = SignallingParams::default();
        assert_eq!(p.validate(), Ok(()));
        let bad = |f: fn(&mut SignallingParams), key: &str| {
            let mut q = p;
            f(&mut q);
            match q.validate() {
                Err(ParamError::Range { name, .. }) => assert_eq!(name, key),
                other => panic!("{key}: {other:?}"),
            }
            let msg = q.validate().unwrap_err().to_string();
            assert!(msg.contains(&format!("`{key}`")), "{msg}");
        };
        bad(|q| q.tau = 0.0, "signalling.tau");
        bad(|q| q.tau = f64::INFINITY, "signalling.tau");
        bad(|q| q.p_ref = -1.0, "signalling.p_ref");
        bad(|q| q.chi[3].chi0 = 1.0, "signalling.chi[3].chi0");
        bad(|q| q.chi[7].k = 0.0, "signalling.chi[7].k");
        bad(|q| q.chi[5].n = f64::NAN, "signalling.chi[5].n");
        bad(|q| q.h1152_rok = 1.5, "signalling.h1152_rok");
        bad(|q| q.gf_phsp27 = -0.1, "signalling.gf_phsp27");
    }

    #[test]
    fn params_serde_roundtrip() {
        let p = SignallingParams::default();
        let s = serde_json::to_string(&p).unwrap();
        let back: SignallingParams = serde_json::from_str(&s).unwrap();
        // serde_json's default float parser may be 1 ulp off.
        let close = |a: f64, b: f64| (a - b).abs() <= 1e-15 * a.abs();
        assert!(close(back.p_ref, p.p_ref) && close(back.tau, p.tau));
        assert!(close(back.h1152_rok, p.h1152_rok) && close(back.gf_phsp27, p.gf_phsp27));
        for (a, b) in back.chi.iter().zip(&p.chi) {
            assert!(
                close(a.chi0, b.chi0) && close(a.k, b.k) && close(a.n, b.n),
                "{a:?}"
            );
        }
        let q: SignallingParams = serde_json::from_str(r#"{"tau": 2.5}"#).unwrap();
        assert_eq!(q.tau, 2.5);
        assert_eq!(q.chi, p.chi);
    }

    fn all_interventions() -> Vec<Interventions> {
        (0..8)
            .map(|m| Interventions {
                calcium_free: m & 1 != 0,
                h1152: m & 2 != 0,
                gf109203x: m & 4 != 0,
            })
            .collect()
    }

    #[test]
    fn steady_state_is_the_fixed_point_of_step() {
        let p = SignallingParams::default();
        for iv in all_interventions() {
            for pm in [0.0, 10.0, 40.0, 60.0, 80.0, 120.0, 140.0, 250.0] {
                let s = steady_state(&p, mmhg(pm), iv);
                assert!(s.iter().all(|v| (0.0..=1.0).contains(v)), "{s:?}");
                let d = derivatives(&p, mmhg(pm), iv, &s);
                assert!(d.iter().all(|v| v.abs() < 1e-15), "{pm} {iv:?}: {d:?}");
                for dt in [1e-3, 0.7, 1e6] {
                    let mut x = s;
                    step(&p, &mut x, mmhg(pm), dt, iv);
                    assert_eq!(x, s, "steady state moved: {pm} mmHg, dt {dt}, {iv:?}");
                }
                let mut x = [0.9, 0.05, 0.5, 0.99, 0.0, 0.3, 1.0];
                step(&p, &mut x, mmhg(pm), 1e6, iv);
                for i in 0..7 {
                    assert!((x[i] - s[i]).abs() < 1e-15, "{pm} {iv:?} {i}: {x:?} {s:?}");
                }
            }
        }
    }

    #[test]
    fn each_state_follows_its_own_time_constant() {
        // a pressure step 40 → 100 mmHg from the steady state, every upstream state fast
        // (1 ms): state k then relaxes with its own τ_k (τ_k / b for ξ5, whose equation
        // is τ5 ξ5' = a − b ξ5 with b ≠ 1): its time to 63 % of its change is that constant
        let base = SignallingParams::default();
        for k in 0..7 {
            let mut p = base;
            p.tau_xi = [1e-3; 7];
            p.tau_xi[k] = 2.0 + k as f64 * 0.5;
            let (lo, hi) = (mmhg(40.0), mmhg(100.0));
            let start = steady_state(&p, lo, CONTROL);
            let end = steady_state(&p, hi, CONTROL);
            let change = end[k] - start[k];
            assert!(change.abs() > 1e-6, "state {k} does not respond");
            let b = match rates(&p, hi, CONTROL, &end)[k] {
                Rate::Linear { b, .. } => b,
                Rate::Fixed(_) => unreachable!(),
            };
            let expected = p.tau_xi[k] / b;
            let (mut x, dt, mut t) = (start, 1e-4, 0.0);
            while (x[k] - start[k]) / change < 1.0 - (-1.0f64).exp() {
                step(&p, &mut x, hi, dt, CONTROL);
                t += dt;
                assert!(t < 10.0 * expected, "state {k} too slow");
            }
            // within the upstream lag (~ 3 × 1 ms) and the step
            assert!(
                (t - expected).abs() < 5e-3,
                "state {k}: {t} s vs τ = {expected} s"
            );
        }
    }

    #[test]
    fn unset_time_constants_are_the_common_tau_bit_for_bit() {
        let p = SignallingParams {
            tau: 1.7,
            ..SignallingParams::default()
        };
        let mut q = p;
        q.tau_xi = [1.7; 7];
        let (mut a, mut b) = (steady_state(&p, mmhg(40.0), CONTROL), [0.0; 7]);
        b.copy_from_slice(&a);
        for _ in 0..100 {
            step(&p, &mut a, mmhg(90.0), 0.01, CONTROL);
            step(&q, &mut b, mmhg(90.0), 0.01, CONTROL);
        }
        assert_eq!(a.map(f64::to_bits), b.map(f64::to_bits));
        q.tau_xi[2] = 5e-4;
        assert!(q.validate().is_err(), "below 1 ms and not 0");
    }

    #[test]
    fn first_order_transient_is_exact() {
        let p = SignallingParams {
            tau: 2.0,
            ..Default::default()
        };
        let (s0, s1) = (
            steady_state(&p, mmhg(10.0), CONTROL),
            steady_state(&p, mmhg(80.0), CONTROL),
        );
        let mut x = s0;
        let mut t = 0.0;
        for k in 0..4000 {
            let dt = if k % 3 == 0 { 1e-3 } else { 4e-3 };
            step(&p, &mut x, mmhg(80.0), dt, CONTROL);
            t += dt;
            for i in [CA, ROK, PHSP27] {
                let exact = s1[i] + (s0[i] - s1[i]) * (-t / p.tau).exp();
                assert!((x[i] - exact).abs() < 1e-12, "xi{i} at t={t}");
            }
        }
        // Cascaded states settle too (slower than e^{-t/τ}: products of exponentials).
        for _ in 0..5000 {
            step(&p, &mut x, mmhg(80.0), 1e-2, CONTROL);
        }
        assert!(
            x.iter().zip(&s1).all(|(a, b)| (a - b).abs() < 1e-9),
            "{x:?} {s1:?}"
        );
    }

    #[test]
    fn interventions_clamp() {
        let p = SignallingParams::default();
        let iv = |calcium_free, h1152, gf109203x| Interventions {
            calcium_free,
            h1152,
            gf109203x,
        };
        for pm in [10.0, 60.0, 120.0] {
            let c = steady_state(&p, mmhg(pm), CONTROL);
            let h = steady_state(&p, mmhg(pm), iv(false, true, false));
            assert_eq!(h[ROK], 0.12);
            assert_eq!((h[CA], h[PHSP27]), (c[CA], c[PHSP27]));
            let g = steady_state(&p, mmhg(pm), iv(false, false, true));
            assert_eq!(g[PHSP27], 0.1);
            assert_eq!(&g[..PHSP27], &c[..PHSP27]);
            assert_eq!(&g[PMLCP..GACTIN], &c[PMLCP..GACTIN]);
            let f = steady_state(&p, mmhg(pm), iv(true, false, false));
            assert_eq!((f[ROK], f[PMLCP], f[PLC20]), (0.0, 0.0, 0.0));
            assert_eq!(f[CA], c[CA]);
            // Clamps act at once in step; calcium-free decays to no cross-bridges.
            let mut x = c;
            step(&p, &mut x, mmhg(pm), 1e-3, iv(true, true, true));
            assert_eq!((x[ROK], x[PHSP27]), (0.12, 0.1));
            for _ in 0..100 {
                step(&p, &mut x, mmhg(pm), 1.0, iv(true, false, false));
            }
            assert!(x[PLC20] < 1e-30 && x[PLC20] >= 0.0, "{x:?}");
        }
    }

    #[test]
    fn stable_for_huge_steps_and_out_of_range_inputs() {
        let p = SignallingParams::default();
        let mut x = [0.0, 1.0, 0.0, 1.0, 0.0, 1.0, 0.0];
        for (k, pm) in [10.0, 140.0, 300.0, -20.0, 60.0, 1e6, 0.0]
            .iter()
            .cycle()
            .take(70)
            .enumerate()
        {
            let dt = if k % 2 == 0 { 1e6 } else { 0.37 };
            step(&p, &mut x, mmhg(*pm), dt, CONTROL);
            assert!(x.iter().all(|v| (0.0..=1.0).contains(v)), "{pm}: {x:?}");
        }
        let mut y = [5.0, -3.0, 2.0, -1.0, 9.0, 4.0, -7.0];
        step(&p, &mut y, mmhg(60.0), 1e6, CONTROL);
        assert_eq!(y, steady_state(&p, mmhg(60.0), CONTROL));
    }

    /// (P mmHg, ξ index, normalised value) of Tables B.1-B.3. Column ξ̄1 of the text is
    /// pHSP27 (ξ2) per the captions.
    const TABLE_B1: [(f64, usize, f64); 14] = [
        (60.0, PHSP27, 2.134),
        (60.0, PMLCP, 1.292),
        (60.0, PCOFILIN, 1.821),
        (60.0, PLC20, 1.611),
        (60.0, GACTIN, 0.365),
        (80.0, PLC20, 2.148),
        (80.0, GACTIN, 0.322),
        (100.0, PMLCP, 2.169),
        (100.0, PLC20, 2.078),
        (120.0, PHSP27, 2.582),
        (120.0, PCOFILIN, 2.476),
        (120.0, PLC20, 2.246),
        (120.0, GACTIN, 0.110),
        (140.0, PMLCP, 3.272),
    ];
    const TABLE_B2: [(f64, usize, f64); 7] = [
        (60.0, PMLCP, 0.494),
        (60.0, PLC20, 1.208),
        (100.0, PMLCP, 0.981),
        (100.0, PLC20, 1.176),
        (120.0, PHSP27, 2.387),
        (120.0, PCOFILIN, 0.938),
        (120.0, GACTIN, 1.151),
    ];
    const TABLE_B3: [(f64, usize, f64); 5] = [
        (100.0, PMLCP, 2.045),
        (100.0, PLC20, 0.456),
        (120.0, PHSP27, 0.942),
        (120.0, PCOFILIN, 1.907),
        (120.0, GACTIN, 1.175),
    ];

    /// Prints model values normalised by the 10 mmHg control state; returns the
    /// relative errors (ξ^exp − ξ)/ξ^exp and e of eq 3.19 (root of their sum of squares).
    fn compare(name: &str, table: &[(f64, usize, f64)], iv: Interventions) -> (Vec<f64>, f64) {
        let p = SignallingParams::default();
        let r = steady_state(&p, mmhg(10.0), CONTROL);
        println!("{name}: P/mmHg  state     data    model   rel.err");
        let mut err = vec![];
        for &(pm, i, data) in table {
            let m = steady_state(&p, mmhg(pm), iv)[i] / r[i];
            let rel = (data - m) / data;
            println!(
                "{name}: {pm:6.0}  {:8}  {data:6.3}  {m:6.3}  {rel:+8.3}",
                STATE_NAMES[i]
            );
            err.push(rel);
        }
        let e = err.iter().map(|v| v * v).sum::<f64>().sqrt();
        println!("{name}: e (eq 3.19) = {e:.4}");
        (err, e)
    }

    /// Appendix B anchor (model-card-active §9, model card §0): e ≤ 0.55 and every point within 25%.
    /// The printed parameters miss 25% at one point, G-actin at 120 mmHg (model 0.072
    /// vs 0.110, −34.6%); it is listed here explicitly rather than tolerated silently.
    #[test]
    fn appendix_b_control_anchor() {
        const KNOWN_OUTSIDE_25: [(f64, usize); 1] = [(120.0, GACTIN)];
        let (err, e) = compare("B.1 control", &TABLE_B1, CONTROL);
        assert!(e <= 0.55, "e = {e}");
        for (&(pm, i, _), rel) in TABLE_B1.iter().zip(&err) {
            let known = KNOWN_OUTSIDE_25.contains(&(pm, i));
            assert_eq!(
                rel.abs() > 0.25,
                known,
                "{pm} mmHg {}: {rel}",
                STATE_NAMES[i]
            );
        }
    }

    /// Tables B.2/B.3 with the ch. 3.3.2 / 4.3.1 qualitative statements: H1152 lowers
    /// pMLCP, pLC20 and pCofilin and raises G-actin; GF raises G-actin (no remodelling);
    /// pHSP27 under H1152 and pCofilin, G-actin under both drugs are "accurately"
    /// reproduced (taken as within 25%). The other points are only printed.
    #[test]
    fn appendix_b_interventions() {
        let p = SignallingParams::default();
        let h1152 = Interventions {
            h1152: true,
            ..CONTROL
        };
        let gf = Interventions {
            gf109203x: true,
            ..CONTROL
        };
        let (err_h, _) = compare("B.2 H1152", &TABLE_B2, h1152);
        let (err_g, _) = compare("B.3 GF", &TABLE_B3, gf);
        let claimed = [
            (&TABLE_B2[..], &err_h, &[PHSP27, PCOFILIN, GACTIN][..]),
            (&TABLE_B3[..], &err_g, &[PCOFILIN, GACTIN][..]),
        ];
        for (table, err, states) in claimed {
            for (&(pm, i, _), rel) in table.iter().zip(err) {
                if states.contains(&i) {
                    assert!(rel.abs() <= 0.25, "{pm} mmHg {}: {rel}", STATE_NAMES[i]);
                }
            }
        }
        for pm in [60.0, 100.0, 120.0] {
            let c = steady_state(&p, mmhg(pm), CONTROL);
            let h = steady_state(&p, mmhg(pm), h1152);
            let g = steady_state(&p, mmhg(pm), gf);
            assert!(h[PMLCP] < c[PMLCP] && h[PLC20] < c[PLC20], "{pm}");
            assert!(h[PCOFILIN] < c[PCOFILIN] && h[GACTIN] > c[GACTIN], "{pm}");
            assert!(g[GACTIN] > c[GACTIN], "{pm}");
        }
    }
}
