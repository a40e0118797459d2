//! Steady states of the active wall (ch. 4.2, card §4): the stretch and stress at which
//! the sliding rate vanishes for a given ū, the wall's equilibrium among them (scan and
//! bisection, the tone-lost root), and the linearised rate of the sliding there.

use super::*;

/// Steady state at a given ū, where the sliding rate of [`sliding_residual`] vanishes:
/// β (F_a − F_c) + ρ (ū_rest − ū) = 0, so F_a = F_c − ρ (ū_rest − ū)/β (F_a = F_c of the
/// thesis wherever cross-bridges are attached: ρ < 10⁻¹² s⁻¹ at n_AMp ≥ 0.28, card §7a);
/// the mid-wall stretch λ*(ū) = 1 + 2 N_CU ū + F_a/(L_SMC K) and σθ_a* = λ* N_CF F_a.
/// None if there is no active stress (K = 0).
pub fn steady_at_sliding(p: &ChemoParams, u: f64, inp: &ActiveInputs) -> Option<(f64, f64)> {
    let (k, _) = series_stiffness(p, u, inp);
    if k <= 0.0 {
        return None;
    }
    let fa = cycling_force(p, u, inp) - p.reassembly_rate(inp.n_amp) * (U_REST - u) / p.beta;
    let lambda = 1.0 + 2.0 * p.n_cu * u + fa / (p.l_smc * k);
    Some((lambda, lambda * p.n_cf * fa))
}

/// Steady active state of a node.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SteadyActive {
    /// Sliding ū [-].
    pub u: f64,
    /// Mid-wall λθ [-].
    pub lambda: f64,
    /// Active Cauchy stress σθ_a [dyn/cm²].
    pub sigma: f64,
}

/// Steady state of the coupled wall: the root nearest below ū_opt in ū ∈ [ū_opt − 8 w, ū_opt)
/// (ascending limb of the overlap, w = s_f0/L_m; scanned downwards from ū_opt, so a
/// tone-free root far out on the tail, which appears for N_CU ≥ 2, is not taken) of
/// `wall_residual(λ*(ū), σθ_a*(ū)) = P_wall − P`, where the caller's closure maps a
/// mid-wall stretch to its lumen (eq 2.86 inverted) and integrates eq 4.14 with σθ_a.
/// The ascending-limb root is the stable one (card §4: linearised rate < 0 at 10-140 mmHg;
/// the roots with ū > ū_opt are a saddle and a near-passive state). The closure must
/// return NaN where the stretch has no admissible lumen (r_i ≤ 0); such points are
/// skipped. Bisection after a 400-point scan; Err if no sign change.
pub fn steady_state<F: FnMut(f64, f64) -> f64>(
    p: &ChemoParams,
    inp: &ActiveInputs,
    wall_residual: F,
) -> Result<SteadyActive, String> {
    steady_state_near(p, inp, wall_residual, None).map(|(st, _)| st)
}

/// Points of the scan of [`steady_state`] (grid ū_i = ū_opt − 8 w i / SCAN_POINTS).
const SCAN_POINTS: usize = 400;

/// [`steady_state`], also returning the scan cell i of the root (between grid points
/// i − 1 and i). With `hint`, the cell of a nearby solve (a previous iterate), only the
/// cells i − 2 … i + 2 are scanned first, in the same order, and bisected the same way:
/// the same root to the bit whenever no root appeared above that window, at 50 instead of
/// 450 wall evaluations; the caller confirms the converged state with a full scan.
pub fn steady_state_near<F: FnMut(f64, f64) -> f64>(
    p: &ChemoParams,
    inp: &ActiveInputs,
    mut wall_residual: F,
    hint: Option<usize>,
) -> Result<(SteadyActive, usize), String> {
    let w = p.overlap_width();
    let (lo, hi) = (p.u_opt - 8.0 * w, p.u_opt);
    let n = SCAN_POINTS;
    let mut g = |u: f64| -> Option<f64> {
        let (l, s) = steady_at_sliding(p, u, inp)?;
        let r = wall_residual(l, s);
        r.is_finite().then_some(r)
    };
    // the first sign change between consecutive defined grid points of `points`
    let mut scan =
        |points: std::ops::RangeInclusive<usize>| -> Option<Result<(SteadyActive, usize), String>> {
            let mut prev: Option<(f64, f64)> = None;
            for i in points {
                let u = hi - (hi - lo) * i as f64 / n as f64;
                let gu = g(u);
                if let (Some((ua, ga)), Some(gb)) = (prev, gu) {
                    if gb == 0.0 || ga * gb < 0.0 {
                        let found = bisect(&mut g, u, ua, "steady_state").and_then(|u| {
                            let (lambda, sigma) =
                                steady_at_sliding(p, u, inp).ok_or("no active stress")?;
                            Ok((SteadyActive { u, lambda, sigma }, i))
                        });
                        return Some(found);
                    }
                }
                prev = gu.map(|v| (u, v));
            }
            None
        };
    if let Some(c) = hint.filter(|c| (1..=n).contains(c)) {
        if let Some(found) = scan(c.saturating_sub(3)..=(c + 2).min(n)) {
            return found;
        }
    }
    scan(0..=n).unwrap_or_else(|| Err("steady_state: no root on the ascending overlap limb".into()))
}

/// The tone-lost steady root: the largest-ū root of the same equation as
/// [`steady_state`], scanned upwards from ū_opt in steps of w/25 until the overlap is
/// negligible (ū > ū_opt + 6 w, L̄0 < 1.6·10⁻⁸) and the residual is positive (beyond it the
/// active stress is negligible and the residual only grows). It is the stable state left
/// when the active root has vanished (forced dilatation above the fold, card §4b). Err if
/// no root up to ū_opt + 30 w.
pub fn steady_state_tone_lost<F: FnMut(f64, f64) -> f64>(
    p: &ChemoParams,
    inp: &ActiveInputs,
    mut wall_residual: F,
) -> Result<SteadyActive, String> {
    let w = p.overlap_width();
    let mut g = |u: f64| -> Option<f64> {
        let (l, s) = steady_at_sliding(p, u, inp)?;
        let r = wall_residual(l, s);
        r.is_finite().then_some(r)
    };
    let h = w / 25.0;
    let mut prev: Option<(f64, f64)> = None;
    let mut root: Option<(f64, f64)> = None;
    for i in 0..=30 * 25 {
        let u = p.u_opt + h * i as f64;
        let gu = g(u);
        if let (Some((ua, ga)), Some(gb)) = (prev, gu) {
            if ga <= 0.0 && gb > 0.0 {
                root = Some((ua, u));
            }
            if gb > 0.0 && u > p.u_opt + 6.0 * w && root.is_some() {
                break;
            }
        }
        prev = gu.map(|v| (u, v));
    }
    let (a, b) = root.ok_or("steady_state_tone_lost: no root")?;
    let u = bisect(&mut g, a, b, "steady_state_tone_lost")?;
    let (lambda, sigma) = steady_at_sliding(p, u, inp).ok_or("no active stress")?;
    Ok(SteadyActive { u, lambda, sigma })
}

/// Mid-wall stretches λθ scanned by [`steady_state_reassembled`]: from a lumen far
/// below the load-free one to one far beyond what 1000 mmHg gives the passive wall.
const LAMBDA_SCAN: (f64, f64, usize) = (0.25, 4.0, 750);

/// The reassembled steady root: the state of a wall with almost no attached bridges
/// (n_AMp ≲ 10⁻⁵: calcium below χ5's threshold, at low pressures), where the detached
/// lattice's reassembly (card §7a) holds ū at ū_rest. There F_a = F_c − ρ (ū_rest − ū)/β
/// with K ∝ n_AMp, so the root of [`steady_state`]'s equation in ū lies within a distance
/// ∝ n_AMp of ū_rest, narrower than any grid in ū (both scans above miss it). So it is
/// parameterised by λθ: at each λθ the steady sliding balance
/// r(ū) = β H(λθ, ū) + ρ (ū_rest − ū) = 0 (H = F_a − F_c, the fixed point of the
/// backward-Euler sliding step) is solved by Newton from ū_rest, where r'(ū) = β ∂H/∂ū − ρ
/// must be < 0 (the sliding is stable at frozen λθ); then the wall residual is scanned
/// upwards in λθ for its first change from ≤ 0 to > 0 and bisected. Err without
/// reassembly (n_det = 0), where the sliding is not stable, or without a root.
pub fn steady_state_reassembled<F: FnMut(f64, f64) -> f64>(
    p: &ChemoParams,
    inp: &ActiveInputs,
    wall_residual: F,
) -> Result<SteadyActive, String> {
    steady_state_reassembled_near(p, inp, wall_residual, None).map(|(st, _)| st)
}

/// [`steady_state_reassembled`], also returning the scan index i of the bracket's upper
/// end. With `hint`, the index of a nearby solve (a previous iterate), only the points
/// i − 3 … i + 2 are scanned first, in the same order, and bisected the same way: the same
/// root to the bit whenever no change of sign lies below that window, at about a hundredth
/// of the full scan's work; the caller confirms the converged state with a full scan.
pub fn steady_state_reassembled_near<F: FnMut(f64, f64) -> f64>(
    p: &ChemoParams,
    inp: &ActiveInputs,
    mut wall_residual: F,
    hint: Option<usize>,
) -> Result<(SteadyActive, usize), String> {
    let rho = p.reassembly_rate(inp.n_amp);
    if rho <= 0.0 {
        return Err("steady_state_reassembled: no lattice reassembly (n_detached = 0)".into());
    }
    let sliding_at = |lambda: f64| -> Option<f64> {
        let mut u = U_REST;
        for _ in 0..60 {
            let (h, _, h_u) = force_imbalance(p, lambda, u, inp);
            let r = p.beta * h + rho * (U_REST - u);
            let dr = p.beta * h_u - rho;
            if dr.is_nan() || dr >= 0.0 || !r.is_finite() {
                return None;
            }
            let du = -r / dr;
            u += du;
            if du.abs() <= 1e-16 * (1.0 + u.abs()) {
                return Some(u);
            }
        }
        None
    };
    let mut g = |lambda: f64| -> Option<f64> {
        let u = sliding_at(lambda)?;
        let r = wall_residual(lambda, active_cauchy(p, lambda, u, inp));
        r.is_finite().then_some(r)
    };
    let (lo, hi, n) = LAMBDA_SCAN;
    // the first change from <= 0 to > 0 between consecutive defined points of `points`
    let mut scan = |points: std::ops::RangeInclusive<usize>| {
        let mut prev: Option<(f64, f64)> = None;
        for i in points {
            let lambda = lo + (hi - lo) * i as f64 / n as f64;
            let gl = g(lambda);
            if let (Some((la, ga)), Some(gb)) = (prev, gl) {
                if ga <= 0.0 && gb > 0.0 {
                    return Some((la, lambda, i));
                }
            }
            prev = gl.map(|v| (lambda, v));
        }
        None
    };
    let window = hint
        .filter(|c| (1..=n).contains(c))
        .and_then(|c| scan(c.saturating_sub(3)..=(c + 2).min(n)));
    let (a, b, cell) = window
        .or_else(|| scan(0..=n))
        .ok_or("steady_state_reassembled: no root")?;
    let lambda = bisect(&mut g, a, b, "steady_state_reassembled")?;
    let u = sliding_at(lambda).ok_or("steady_state_reassembled: sliding not stable")?;
    let sigma = active_cauchy(p, lambda, u, inp);
    Ok((SteadyActive { u, lambda, sigma }, cell))
}

/// Bisection of `g` between `a` and `b`, where it changes sign, to 10⁻¹⁵ (relative).
fn bisect(
    g: &mut impl FnMut(f64) -> Option<f64>,
    mut a: f64,
    mut b: f64,
    who: &str,
) -> Result<f64, String> {
    let mut fa = g(a).ok_or_else(|| format!("{who}: wall residual undefined"))?;
    for _ in 0..200 {
        let m = 0.5 * (a + b);
        let fm = g(m).ok_or_else(|| format!("{who}: wall residual undefined"))?;
        if (fm < 0.0) == (fa < 0.0) {
            a = m;
            fa = fm;
        } else {
            b = m;
        }
        if (b - a).abs() <= 1e-15 * (1.0 + m.abs()) {
            break;
        }
    }
    Ok(0.5 * (a + b))
}

/// Linearised rate of the sliding at frozen signalling and pressure [s⁻¹]:
/// μ = β (∂H/∂s − ∂H/∂λ · (∂P/∂s)/(∂P/∂λ)) with s = ū_chem, ū = s + m λ.
/// `dp_dlambda_frozen` is ∂P_wall/∂λθ at frozen ū (passive + active, via the lumen),
/// `active_factor` = ∂P_wall/∂σθ_a = ∫ dR/(λθ λz r). Stable iff the total wall stiffness
/// at frozen s is > 0 and μ < 0 (card §4).
pub fn sliding_eigenvalue(
    p: &ChemoParams,
    lambda: f64,
    u: f64,
    inp: &ActiveInputs,
    dp_dlambda_frozen: f64,
    active_factor: f64,
) -> (f64, f64) {
    let m = p.mech_rate();
    let (_, h_l, h_u) = force_imbalance(p, lambda, u, inp);
    let p_u = active_factor * d_active_cauchy_du(p, lambda, u, inp);
    let p_l = dp_dlambda_frozen + m * p_u; // at frozen s
    let h_l_s = h_l + m * h_u;
    (p_l, p.beta * (h_u - h_l_s * p_u / p_l))
}
