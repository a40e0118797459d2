//! Thick-walled, incompressible, fibre-reinforced (HGO) tube with residual stress
//! (thesis ch. 2.2, eqs 2.27-2.48, 2.78, 2.86; active stress of eq 4.14 as a hook).
//!
//! The unknown is the loaded inner radius r_i (A = π r_i²). The transmural pressure
//! P − P_ext(r_i) is the thickness integral of eq 2.45, evaluated by Gauss-Legendre (or the
//! thesis's composite Simpson, `quadrature::Rule`) in
//! the stress-free radius R, together with its analytic derivative dP/dr_i.

use crate::params::{Geometry, Material};
pub use crate::quadrature::{simpson_weight, Rule};
use std::f64::consts::PI;
use std::sync::Arc;

mod linear;
mod table;
pub use linear::LinearWall;
pub use table::PassiveTable;

/// Why the wall could not carry a pressure.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum WallError {
    #[error("transmural pressure {0:.6e} dyn/cm² is not a finite number")]
    NotFinite(f64),
    #[error("transmural pressure {0:.6e} dyn/cm² exceeds what the wall can carry before its stretch leaves the model's range")]
    TooHigh(f64),
    #[error("transmural pressure {0:.6e} dyn/cm² collapses the lumen (inner radius below the model's range)")]
    Collapse(f64),
    #[error("area solve did not converge at transmural pressure {0:.6e} dyn/cm²")]
    NoConvergence(f64),
}

/// Active circumferential Cauchy stress σθ,a uniform across the wall, as a function of
/// the mid-wall stretch λθ (eq 2.86): returns (σθ,a, dσθ,a/dλθ). Added to λθ ∂Ψ/∂λθ in
/// eq 2.45 (eq 4.14).
pub trait ActiveStress {
    fn stress(&self, lambda_mid: f64) -> (f64, f64);
}

/// No active stress (the passive wall).
pub struct Passive;

impl ActiveStress for Passive {
    fn stress(&self, _lambda_mid: f64) -> (f64, f64) {
        (0.0, 0.0)
    }
}

/// A given uniform active stress, independent of the stretch (for steady-state scans).
pub struct Uniform(pub f64);

impl ActiveStress for Uniform {
    fn stress(&self, _lambda_mid: f64) -> (f64, f64) {
        (self.0, 0.0)
    }
}

/// Transmural pressure at one inner radius, with derivatives.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WallState {
    /// P − P_ext [dyn/cm²].
    pub p: f64,
    /// dP/dr_i at frozen active state [dyn/cm³].
    pub dp_dri: f64,
    /// Loaded inner radius [cm].
    pub r_inner: f64,
    /// Loaded outer radius [cm].
    pub r_outer: f64,
    /// Mid-wall circumferential stretch (eq 2.86).
    pub lambda_mid: f64,
    /// ln(r_o/r_i) where the active term needed it ([`WallState::log_ratio`]).
    pub log: Option<f64>,
}

impl WallState {
    /// Lumen area A = π r_i².
    pub fn area(&self) -> f64 {
        PI * self.r_inner * self.r_inner
    }
    /// Area compliance C_A = dA/dP = 2π r_i / (dP/dr_i).
    pub fn compliance(&self) -> f64 {
        2.0 * PI * self.r_inner / self.dp_dri
    }
    /// ln(r_o/r_i): a uniform σθ,a adds σθ,a times this to P (eq 4.14); the one the
    /// active term took where it was computed.
    pub fn log_ratio(&self) -> f64 {
        self.log
            .unwrap_or_else(|| (self.r_outer / self.r_inner).ln())
    }
}

/// The wall of one vessel: stress-free geometry, material and quadrature.
#[derive(Debug, Clone, PartialEq)]
pub struct Wall {
    /// Stress-free inner radius R_i (eq 2.78).
    pub r_i_sf: f64,
    /// Wall thickness H = η.
    pub h: f64,
    pub kappa: f64,
    pub lambda_z: f64,
    pub material: Material,
    /// Quadrature points across the thickness.
    points: Vec<Point>,
    energy: Energy,
    /// The passive law tabulated (shared by the clones of a vessel); None: integrate.
    table: Option<Arc<PassiveTable>>,
}

/// One quadrature point across the thickness, with what eq 2.45 needs there that does
/// not depend on the load.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Point {
    /// Weight w_k [cm].
    w: f64,
    /// (R² − R_i²)/(κ λz): r² = this + r_i² (eq 2.31) [cm²].
    r2_offset: f64,
    /// κ/R: λθ = (κ/R) r (eq 2.34) [1/cm].
    kappa_over_r: f64,
    /// R/(κ λz): λr = this / r (eq 2.33), and 1/(λθ λz r) = this / r² [cm].
    r_over_kl: f64,
}

/// The strain-energy constants of eq 2.47 as the integrand uses them.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Energy {
    c: f64,
    /// k2 (1 − α), k2 α.
    k2_iso: f64,
    k2_aniso: f64,
    /// 2 k1 (1 − α), 2 k1 α.
    k1_iso: f64,
    k1_aniso: f64,
    /// cos²φ and sin²φ · λz².
    cos2: f64,
    lz2_sin2: f64,
    /// λz².
    lz2: f64,
}

/// d ln(r_o/r_i)/dr_i = r_i/r_o² − 1/r_i (r_o dr_o = r_i dr_i, incompressibility).
#[inline]
fn dlog_dri(r_inner: f64, r_outer: f64) -> f64 {
    r_inner / (r_outer * r_outer) - 1.0 / r_inner
}

/// Passive integrand of eq 2.45 and its derivative in the loaded radius r, at fixed R
/// (point `q`, r and 1/r given).
#[inline]
fn passive_integrand(m: &Energy, q: &Point, r: f64, inv_r: f64) -> (f64, f64) {
    let lt = q.kappa_over_r * r; // eq 2.34
    let lr = q.r_over_kl * inv_r; // eq 2.33
    let lt2 = lt * lt;
    let lr2 = lr * lr;
    let i1 = lr2 + lt2 + m.lz2; // eq 2.37
    let i4 = lt2 * m.cos2 + m.lz2_sin2; // eq 2.38
    let e = i1 - 3.0;
    // fibres bear no compression: the anisotropic (I4 − 1) part is nullified for I4 < 1
    let (m4, on4) = if i4 > 1.0 {
        (i4 - 1.0, 1.0)
    } else {
        (0.0, 0.0)
    };
    let x = (m.k2_iso * e * e + m.k2_aniso * m4 * m4).exp();
    // ∂Ψ/∂I1, ∂Ψ/∂I4 of eq 2.47 (two fibre families with ±φ contribute equally)
    let psi1 = m.c + m.k1_iso * e * x;
    let psi4 = m.k1_aniso * m4 * x;
    // λθ ∂Ψ/∂λθ − λr ∂Ψ/∂λr
    let s = 2.0 * psi1 * (lt2 - lr2) + 2.0 * psi4 * lt2 * m.cos2;
    // derivatives in r: dλθ/dr = λθ/r, dλr/dr = −λr/r
    let di1 = 2.0 * (lt2 - lr2) * inv_r;
    let di4 = 2.0 * lt2 * m.cos2 * inv_r;
    let de = 2.0 * (m.k2_iso * e * di1 + m.k2_aniso * m4 * di4);
    let dpsi1 = m.k1_iso * x * (di1 + e * de);
    let dpsi4 = m.k1_aniso * x * (on4 * di4 + m4 * de);
    let ds = 2.0 * dpsi1 * (lt2 - lr2)
        + 4.0 * psi1 * (lt2 + lr2) * inv_r
        + 2.0 * m.cos2 * (dpsi4 * lt2 + 2.0 * psi4 * lt2 * inv_r);
    // 1/(λθ λz r) = R/(κ λz r²)
    let inv_r2 = inv_r * inv_r;
    let g = s * q.r_over_kl * inv_r2;
    let dg = q.r_over_kl * inv_r2 * (ds - 2.0 * s * inv_r);
    (g, dg)
}

impl Wall {
    /// The wall of `geometry` and `material`, its thickness integral by `rule`, and its
    /// passive law tabulated ([`PassiveTable`]).
    pub fn new(geometry: &Geometry, material: &Material, rule: Rule) -> Wall {
        let mut wall = Wall::untabulated(geometry, material, rule);
        let table = PassiveTable::build(
            |r| wall.passive_integral(r),
            geometry.r_inner_lf(),
            material.c,
        );
        wall.table = table.map(Arc::new);
        wall
    }

    /// [`Wall::new`] without the table: every passive evaluation integrates across the
    /// wall. For a vessel that does not use this wall (a linear-elastic segment), whose
    /// 64 KiB table would only fill the caches.
    pub fn untabulated(geometry: &Geometry, material: &Material, rule: Rule) -> Wall {
        let r_i_sf = geometry.r_inner_sf();
        let h = geometry.thickness_lf();
        let kl = geometry.kappa * geometry.lambda_z;
        let points = rule
            .nodes(r_i_sf, h)
            .into_iter()
            .map(|(big_r, w)| Point {
                w,
                r2_offset: (big_r * big_r - r_i_sf * r_i_sf) / kl,
                kappa_over_r: geometry.kappa / big_r,
                r_over_kl: big_r / kl,
            })
            .collect();
        let m = material;
        Wall {
            r_i_sf,
            h,
            kappa: geometry.kappa,
            lambda_z: geometry.lambda_z,
            material: *material,
            points,
            energy: Energy {
                c: m.c,
                k2_iso: m.k2 * (1.0 - m.alpha),
                k2_aniso: m.k2 * m.alpha,
                k1_iso: 2.0 * m.k1 * (1.0 - m.alpha),
                k1_aniso: 2.0 * m.k1 * m.alpha,
                cos2: m.phi.cos().powi(2),
                lz2_sin2: (geometry.lambda_z * m.phi.sin()).powi(2),
                lz2: geometry.lambda_z * geometry.lambda_z,
            },
            table: None,
        }
    }

    /// The passive part of eq 2.45 at inner radius r_i: (P_pass, dP_pass/dr_i), from the
    /// table where it covers r_i, else [`Wall::passive_integral`].
    #[inline]
    pub fn passive(&self, r_inner: f64) -> (f64, f64) {
        match self.table.as_ref().and_then(|t| t.eval(r_inner)) {
            Some(v) => v,
            None => self.passive_integral(r_inner),
        }
    }

    /// The passive part of eq 2.45 by the quadrature rule across the thickness.
    pub fn passive_integral(&self, r_inner: f64) -> (f64, f64) {
        let (mut p, mut dp) = (0.0, 0.0);
        let ri2 = r_inner * r_inner;
        for q in &self.points {
            let r = (q.r2_offset + ri2).sqrt(); // eq 2.31
            let inv_r = 1.0 / r;
            let (g, dg) = passive_integrand(&self.energy, q, r, inv_r);
            p += q.w * g;
            dp += q.w * dg * r_inner * inv_r; // dr/dr_i = r_i / r at fixed R
        }
        (p, dp)
    }

    /// The inner radii where the passive law is tabulated (None: integrated everywhere).
    pub fn table_range(&self) -> Option<(f64, f64)> {
        self.table.as_ref().map(|t| t.range())
    }

    /// Loaded radius of the material point at stress-free radius R (eq 2.31).
    pub fn loaded_radius(&self, big_r: f64, r_inner: f64) -> f64 {
        ((big_r * big_r - self.r_i_sf * self.r_i_sf) / (self.kappa * self.lambda_z)
            + r_inner * r_inner)
            .sqrt()
    }

    /// Loaded outer radius for inner radius r_i.
    pub fn outer_radius(&self, r_inner: f64) -> f64 {
        self.loaded_radius(self.r_i_sf + self.h, r_inner)
    }

    /// Mid-wall circumferential stretch λθ = κ (r_i + r_o)/(R_i + R_o) (eq 2.86).
    pub fn lambda_mid(&self, r_inner: f64) -> f64 {
        self.lambda_of(r_inner, self.outer_radius(r_inner))
    }

    fn lambda_of(&self, r_inner: f64, r_outer: f64) -> f64 {
        self.kappa * (r_inner + r_outer) / (2.0 * self.r_i_sf + self.h)
    }

    /// Inner radius whose mid-wall stretch (eq 2.86) is `lambda_mid`: the exact inverse of
    /// [`Wall::lambda_mid`]. With S = λθ (R_i + R_o)/κ and D = (R_o² − R_i²)/(κ λz),
    /// r_i + r_o = S and r_o² − r_i² = D, so r_i = (S − D/S)/2. None if no lumen (r_i ≤ 0)
    /// has that stretch.
    pub fn inner_radius_of_lambda(&self, lambda_mid: f64) -> Option<f64> {
        let ro = self.r_i_sf + self.h;
        let s = lambda_mid * (self.r_i_sf + ro) / self.kappa;
        let d = (ro * ro - self.r_i_sf * self.r_i_sf) / (self.kappa * self.lambda_z);
        let ri = 0.5 * (s - d / s);
        (s > 0.0 && ri > 0.0 && ri.is_finite()).then_some(ri)
    }

    /// P − P_ext and dP/dr_i at inner radius r_i (eq 2.45 with eq 4.14's active term).
    pub fn state(&self, r_inner: f64, active: &impl ActiveStress) -> WallState {
        let (mut p, mut dp) = self.passive(r_inner);
        let r_outer = self.outer_radius(r_inner);
        let lambda_mid = self.lambda_of(r_inner, r_outer);
        // uniform σθ,a: ∫ σ/(λθ λz r) dR = σ ∫ dr/r = σ ln(r_o/r_i), exactly
        let (sigma, dsigma) = active.stress(lambda_mid);
        let mut log = None;
        if sigma != 0.0 || dsigma != 0.0 {
            let l = (r_outer / r_inner).ln();
            p += sigma * l;
            dp += sigma * dlog_dri(r_inner, r_outer)
                + dsigma * self.dlambda_dri(r_inner, r_outer) * l;
            log = Some(l);
        }
        WallState {
            p,
            dp_dri: dp,
            r_inner,
            r_outer,
            lambda_mid,
            log,
        }
    }

    /// dλθ/dr_i of the mid-wall stretch (eq 2.86, r_o from incompressibility).
    fn dlambda_dri(&self, r_inner: f64, r_outer: f64) -> f64 {
        self.kappa * (1.0 + r_inner / r_outer) / (2.0 * self.r_i_sf + self.h)
    }

    /// The state `s` with the active stress's slope dσθ,a/dλθ changed by `d_dsigma` at the
    /// same σθ,a (e.g. from the backward-Euler tangent to the frozen-ū one): P is
    /// unchanged, dP/dr_i moves by d_dsigma · dλθ/dr_i · ln(r_o/r_i) (`log`,
    /// [`WallState::log_ratio`] of `s`). Saves a second pass over the wall where only the
    /// tangent differs.
    pub fn with_active_slope_changed(&self, s: &WallState, d_dsigma: f64, log: f64) -> WallState {
        WallState {
            dp_dri: s.dp_dri + d_dsigma * self.dlambda_dri(s.r_inner, s.r_outer) * log,
            ..*s
        }
    }

    /// Smallest inner radius the solver considers (below it the lumen is collapsed).
    pub fn r_min(&self) -> f64 {
        1e-3 * self.r_i_sf
    }

    /// Largest inner radius considered: λθ at the inner wall ≈ 4κ(1 + H/R_i), beyond any
    /// physiological stretch (the wall pressure there exceeds 10⁹⁰ dyn/cm² for the baseline).
    pub fn r_max(&self) -> f64 {
        4.0 * (self.r_i_sf + self.h)
    }

    /// Inner radius carrying transmural pressure `p`: Newton on the analytic dP/dr_i
    /// from the warm start `guess`; if a Newton step leaves the bracket known from the
    /// points already evaluated (or dP/dr_i ≤ 0, or P is not finite), a safeguarded
    /// Newton inside a bracket found by expansion from `guess`.
    pub fn solve(
        &self,
        p: f64,
        guess: f64,
        active: &impl ActiveStress,
    ) -> Result<WallState, WallError> {
        if !p.is_finite() {
            return Err(WallError::NotFinite(p));
        }
        let tol_p = 1e-12 * (p.abs() + self.material.c + self.material.k1);
        let guess = if guess.is_finite() && guess > self.r_min() && guess < self.r_max() {
            guess
        } else {
            self.r_i_sf
        };
        let first = self.state(guess, active);
        let (mut s, mut lo, mut hi) = (first, self.r_min(), self.r_max());
        for _ in 0..NEWTON_FIRST {
            let f = s.p - p;
            if !f.is_finite() {
                break;
            }
            if f.abs() <= tol_p {
                return Ok(s);
            }
            if f < 0.0 {
                lo = s.r_inner;
            } else {
                hi = s.r_inner;
            }
            let newton = s.r_inner - f / s.dp_dri;
            if !(s.dp_dri > 0.0 && newton > lo && newton < hi) {
                break;
            }
            if (newton - s.r_inner).abs() <= ACCEPT_STEP * s.r_inner {
                return Ok(self.accepted(&s, newton, p));
            }
            s = self.state(newton, active);
        }
        self.solve_bracketed(p, tol_p, first, active)
    }

    /// The root one Newton step from `s` lands on, taken without evaluating the integral
    /// there: after a step of relative size δ = |Δr|/r Newton's residual is
    /// ½ κ δ |f| with κ = r P''/P' (quadratic convergence), and dP/dr_i moves by κ δ
    /// relatively; for δ ≤ [`ACCEPT_STEP`] the radius is within ½ κ δ² of the root
    /// (≤ 5·10⁻¹¹ for κ < 10⁴, any wall in the ranges; 10⁻¹³ for the baseline's κ of a few)
    /// and dP/dr_i within κ δ (C_A, which only linearises the next pass or step). P is the
    /// target, dP/dr_i the one at `s`.
    fn accepted(&self, s: &WallState, r_inner: f64, p: f64) -> WallState {
        let r_outer = self.outer_radius(r_inner);
        WallState {
            p,
            dp_dri: s.dp_dri,
            r_inner,
            r_outer,
            lambda_mid: self.lambda_of(r_inner, r_outer),
            // continued to first order (within (δ r_i)²/r_i² ≲ 10⁻¹⁴ of the exact one)
            log: s
                .log
                .map(|l| l + dlog_dri(s.r_inner, s.r_outer) * (r_inner - s.r_inner)),
        }
    }

    /// The safeguarded fallback of [`Wall::solve`], from the state `s` at the guess.
    fn solve_bracketed(
        &self,
        p: f64,
        tol_p: f64,
        s: WallState,
        active: &impl ActiveStress,
    ) -> Result<WallState, WallError> {
        let guess = s.r_inner;
        // bracket [lo, hi] with P(lo) < p < P(hi), expanding geometrically from the guess
        // (×1.25 or ×0.8 a step: r_min to r_max, a factor < 10⁵, takes < 52 steps); the
        // cap also ends the search where a factor cannot move a radius (a subnormal r)
        let (mut lo, mut hi) = (guess, guess);
        let mut bracketed = false;
        for _ in 0..BRACKET_STEPS {
            if s.p < p {
                lo = hi;
                hi = (hi * 1.25).min(self.r_max());
                let t = self.state(hi, active);
                if !t.p.is_finite() || t.p >= p {
                    bracketed = true;
                    break;
                }
                if hi >= self.r_max() {
                    return Err(WallError::TooHigh(p));
                }
            } else {
                hi = lo;
                lo = (lo * 0.8).max(self.r_min());
                let t = self.state(lo, active);
                if t.p.is_finite() && t.p <= p {
                    bracketed = true;
                    break;
                }
                if lo <= self.r_min() {
                    return Err(WallError::Collapse(p));
                }
            }
        }
        if !bracketed {
            return Err(WallError::NoConvergence(p));
        }
        // after more than one expansion the guess lies outside [lo, hi]
        let mut r = guess.clamp(lo, hi);
        let mut s = if r == guess { s } else { self.state(r, active) };
        for _ in 0..BRACKETED_STEPS {
            let f = s.p - p;
            if f.abs() <= tol_p {
                return Ok(s);
            }
            if f.is_finite() {
                if f < 0.0 {
                    lo = r;
                } else {
                    hi = r;
                }
            } else {
                hi = r;
            }
            let newton = r - f / s.dp_dri;
            r = if f.is_finite() && s.dp_dri > 0.0 && newton > lo && newton < hi {
                newton
            } else {
                0.5 * (lo + hi)
            };
            s = self.state(r, active);
            if hi - lo <= 1e-15 * hi {
                if s.p.is_finite() && s.dp_dri > 0.0 {
                    return Ok(s);
                }
                break;
            }
        }
        Err(WallError::NoConvergence(p))
    }
}

/// Newton steps [`Wall::solve`] takes from the warm start before it falls back to the
/// bracketed search (a warm start converges in 2-4).
const NEWTON_FIRST: usize = 8;
/// The largest relative Newton step taken without a confirming evaluation
/// ([`Wall::accepted`]): the area it leaves is within κ δ² ≲ 10⁻¹³ of the root. A warm
/// start's first step is below 10⁻⁷ (measured, the thesis's transient: up to 5·10⁻⁸), so
/// a node takes one wall evaluation per step (at 10⁻⁹, 45 % took two; the results moved
/// by 10⁻¹¹ relative).
pub const ACCEPT_STEP: f64 = 1e-7;
/// Most expansion steps of the bracket search.
const BRACKET_STEPS: usize = 64;
/// Most safeguarded Newton / bisection steps inside the bracket (bisection alone halves
/// the bracket to 10⁻¹⁵ of its size in 50).
const BRACKETED_STEPS: usize = 100;
/// Most wall evaluations ([`Wall::state`]) of one [`Wall::solve`]: the bound of its work.
pub const MAX_EVALUATIONS: usize = 1 + NEWTON_FIRST + BRACKET_STEPS + 1 + BRACKETED_STEPS;

#[cfg(test)]
mod tests {
    use super::*;
    use crate::params::Params;
    use crate::units::mmhg;

    fn baseline() -> Wall {
        let p = Params::default();
        Wall::new(&p.geometry, &p.material, Rule::Simpson(8))
    }

    #[test]
    fn load_free_state_is_near_zero_pressure() {
        // At r_i = R_i' the residual-stress model is load-free only approximately
        // (κ, λz ≠ 1); the transmural pressure must still be small against 40 mmHg.
        let w = baseline();
        let s = w.state(Params::default().geometry.r_inner_lf(), &Passive);
        assert!(s.p.abs() < mmhg(40.0), "{}", s.p);
    }

    #[test]
    fn analytic_derivative_matches_central_difference() {
        let mut p = Params::default();
        for (alpha, phi) in [(0.0, 0.0), (0.5, 0.6), (1.0, 0.3)] {
            p.material.alpha = alpha;
            p.material.phi = phi;
            let w = Wall::new(&p.geometry, &p.material, Rule::Simpson(8));
            for r in [0.006, 0.009, 0.0125, 0.016] {
                let h = 1e-7 * r;
                let d = (w.state(r + h, &Passive).p - w.state(r - h, &Passive).p) / (2.0 * h);
                let a = w.state(r, &Passive).dp_dri;
                // central difference error O(h²·P''') ≪ 1e-6 relative
                assert!(
                    (a - d).abs() < 1e-6 * a.abs(),
                    "α={alpha} r={r}: {a} vs {d}"
                );
            }
        }
    }

    struct Linear(f64, f64);
    impl ActiveStress for Linear {
        fn stress(&self, l: f64) -> (f64, f64) {
            (self.0 + self.1 * l, self.1)
        }
    }

    #[test]
    fn changing_the_active_slope_equals_a_full_evaluation() {
        // two laws with the same σθ,a at the state's λθ and different slopes
        let w = baseline();
        for r in [0.006, 0.0078, 0.012] {
            let l = w.lambda_mid(r);
            let (a, b) = (Linear(2e5 + 1e5 * l, -1e5), Linear(2e5 - 3e5 * l, 3e5));
            let (sa, sb) = (w.state(r, &a), w.state(r, &b));
            let swapped = w.with_active_slope_changed(&sa, 3e5 - -1e5, sa.log_ratio());
            assert!((swapped.p - sb.p).abs() <= 1e-12 * sb.p.abs());
            assert!((swapped.dp_dri - sb.dp_dri).abs() <= 1e-12 * sb.dp_dri.abs());
            assert_eq!(
                (swapped.r_inner, swapped.r_outer, swapped.lambda_mid),
                (sb.r_inner, sb.r_outer, sb.lambda_mid)
            );
        }
    }

    #[test]
    fn active_term_derivative_matches_central_difference() {
        let w = baseline();
        let act = Linear(2e5, -1e5);
        for r in [0.006, 0.0078, 0.012] {
            let h = 1e-7 * r;
            let d = (w.state(r + h, &act).p - w.state(r - h, &act).p) / (2.0 * h);
            let a = w.state(r, &act).dp_dri;
            assert!((a - d).abs() < 1e-6 * a.abs().max(1.0), "r={r}: {a} vs {d}");
        }
    }

    #[test]
    fn active_term_is_sigma_log_of_radius_ratio() {
        // exact: the integral of a uniform σ/(λθ λz r) dR is σ ln(r_o/r_i)
        let w = baseline();
        let r = 0.008;
        let dp = w.state(r, &Linear(1e5, 0.0)).p - w.state(r, &Passive).p;
        let exact = 1e5 * (w.outer_radius(r) / r).ln();
        assert!((dp - exact).abs() < 1e-9 * exact);
        // and it agrees with Simpson applied to σ R/(κ λz r²)
        let n = 2000;
        let dr = w.h / n as f64;
        let mut simpson = 0.0;
        for k in 0..=n {
            let big_r = w.r_i_sf + k as f64 * dr;
            let rr = w.loaded_radius(big_r, r);
            simpson += simpson_weight(k, n) * big_r / (w.kappa * w.lambda_z * rr * rr);
        }
        simpson *= 1e5 * dr / 3.0;
        assert!((dp - simpson).abs() < 1e-9 * exact);
    }

    #[test]
    fn mid_wall_stretch_inverse_is_exact() {
        let w = baseline();
        for r in [0.002, 0.0078, 0.0125, 0.03] {
            let l = w.lambda_mid(r);
            let back = w.inner_radius_of_lambda(l).unwrap();
            assert!((back - r).abs() < 1e-13 * r, "{r}: {back}");
        }
        // λθ at r_i → 0 is the smallest admissible stretch
        assert!(w.inner_radius_of_lambda(0.9 * w.lambda_mid(0.0)).is_none());
        assert!(w.inner_radius_of_lambda(-1.0).is_none());
    }

    #[test]
    fn incompressibility_is_exact() {
        // wall volume per unit loaded length: π(r_o² − r_i²) λz = (π/κ)(R_o² − R_i²)
        let w = baseline();
        for r in [0.004, 0.01, 0.02] {
            let lhs = (w.outer_radius(r).powi(2) - r * r) * w.kappa * w.lambda_z;
            let rhs = (w.r_i_sf + w.h).powi(2) - w.r_i_sf.powi(2);
            assert!((lhs - rhs).abs() < 1e-14);
        }
    }

    #[test]
    fn solve_inverts_pressure_and_is_monotone() {
        let w = baseline();
        let mut last = 0.0;
        for mm in [-5.0, 0.0, 1.0, 10.0, 40.0, 100.0, 140.0, 300.0] {
            let s = w.solve(mmhg(mm), w.r_i_sf, &Passive).unwrap();
            assert!((s.p - mmhg(mm)).abs() < 1e-6, "{mm}");
            assert!(s.r_inner > last && s.compliance() > 0.0);
            last = s.r_inner;
            // warm start from far away gives the same root
            let t = w.solve(mmhg(mm), 3.0 * s.r_inner, &Passive).unwrap();
            assert!((t.r_inner - s.r_inner).abs() < 1e-12 * s.r_inner);
        }
    }

    /// Counts the wall evaluations of a solve (one `stress` call per `Wall::state`).
    struct Counting(std::cell::Cell<usize>);

    impl ActiveStress for Counting {
        fn stress(&self, _lambda_mid: f64) -> (f64, f64) {
            self.0.set(self.0.get() + 1);
            (0.0, 0.0)
        }
    }

    #[test]
    fn warm_start_takes_newton_steps_only() {
        // a time step changes the pressure by well under 1 mmHg: from the previous root
        // Newton converges quadratically, with no bracket search (≤ 4 evaluations)
        let w = baseline();
        for (from, to) in [(40.0, 40.5), (80.0, 79.0), (10.0, 12.0), (120.0, 121.0)] {
            let start = w.solve(mmhg(from), w.r_i_sf, &Passive).unwrap();
            let count = Counting(std::cell::Cell::new(0));
            let s = w.solve(mmhg(to), start.r_inner, &count).unwrap();
            let exact = w.solve(mmhg(to), w.r_i_sf, &Passive).unwrap();
            assert!((s.r_inner - exact.r_inner).abs() < 1e-12 * exact.r_inner);
            assert!(
                count.0.get() <= 4,
                "{from} → {to}: {} evaluations",
                count.0.get()
            );
        }
    }

    #[test]
    fn impossible_pressures_are_errors_not_nans() {
        let w = baseline();
        assert!(matches!(
            w.solve(f64::NAN, 0.01, &Passive),
            Err(WallError::NotFinite(_))
        ));
        assert!(matches!(
            w.solve(1e300, 0.01, &Passive),
            Err(WallError::TooHigh(_))
        ));
        assert!(w.solve(-1e300, 0.01, &Passive).is_err());
        assert!(w.solve(f64::INFINITY, f64::NAN, &Passive).is_err());
    }

    #[test]
    fn simpson_converges_at_fourth_order() {
        // composite Simpson: halving ΔR divides the error by ≈ 16; 8 segments are within
        // 2e-5 (relative) of the converged integral, far inside the 1% flow anchors
        let p = Params::default();
        let at = |n| {
            Wall::new(&p.geometry, &p.material, Rule::Simpson(n))
                .state(0.0125, &Passive)
                .p
        };
        let exact = at(256);
        let (e8, e16) = ((at(8) - exact).abs(), (at(16) - exact).abs());
        assert!(e8 / e16 > 12.0 && e8 / e16 < 20.0, "ratio {}", e8 / e16);
        assert!(e8 < 2e-5 * exact.abs());
    }

    /// Relative error of P and dP/dr_i against a converged integral (Gauss-Legendre, 64
    /// points), the largest over inner radii from the load-free lumen to far beyond any
    /// physiological stretch (P from about −20 to 600 mmHg for the baseline).
    fn rule_error(rule: Rule) -> (f64, f64) {
        let p = Params::default();
        let exact = Wall::new(&p.geometry, &p.material, Rule::GaussLegendre(64));
        let wall = Wall::new(&p.geometry, &p.material, rule);
        let (mut ep, mut ed) = (0.0f64, 0.0f64);
        for k in 0..=60 {
            let ri = p.geometry.r_inner_lf() * (0.8 + 0.015 * k as f64);
            let (a, b) = (wall.state(ri, &Passive), exact.state(ri, &Passive));
            // relative to the pressure scale c (P crosses 0 near the load-free radius)
            ep = ep.max((a.p - b.p).abs() / (b.p.abs() + p.material.c));
            ed = ed.max((a.dp_dri - b.dp_dri).abs() / b.dp_dri.abs());
        }
        (ep, ed)
    }

    #[test]
    fn gauss_legendre_across_the_wall_against_simpson() {
        // measured (model card §2): Simpson 8 segments (9 points) P 2.8e-5, dP/dr_i 2.0e-4;
        // Gauss-Legendre 4 points 4.8e-6 and 4.7e-5; 3 points 1.2e-4 and 9.8e-4
        let simpson = rule_error(Rule::Simpson(8));
        let gauss = |n| rule_error(Rule::GaussLegendre(n));
        for n in 2..=6 {
            let (ep, ed) = gauss(n);
            eprintln!("Gauss-Legendre {n}: P {ep:.2e}, dP/dr_i {ed:.2e}");
        }
        eprintln!("Simpson 8: P {:.2e}, dP/dr_i {:.2e}", simpson.0, simpson.1);
        // the default (4 points) is at least as accurate as the thesis's Simpson rule with
        // 8 segments, in P and in its derivative; 3 points are not
        let (g4, g3) = (gauss(4), gauss(3));
        assert!(
            g4.0 < simpson.0 && g4.1 < simpson.1,
            "{g4:?} vs {simpson:?}"
        );
        assert!(g3.0 > simpson.0, "{g3:?}");
        assert_eq!(Params::default().numerics.rule(), Rule::GaussLegendre(4));
        // and converges spectrally: each point gains more than a factor 10
        for n in 2..=5 {
            assert!(gauss(n).0 > 10.0 * gauss(n + 1).0, "{n}");
        }
    }
}
