//! 1D compliant blood-flow segment: PQ equations (eqs 2.55-2.56) by the Simplified
//! Trapezoidal Method (eqs 2.59-2.70), BDF2 in time (eq 2.64, variable step), upwinded
//! convection (eq 2.67) and implicit or explicit Poiseuille friction.
//!
//! Each element has its own end flows Q1, Q2 (conventional, along z). Its two equations
//! give them as affine functions of the end pressures ([`ElementFlow`]); continuity at
//! the shared nodes then yields a tridiagonal system in the nodal pressures (eq 5.1-5.4).

use crate::params::Friction;
use crate::viscosity::Viscosity;
use std::f64::consts::PI;

/// Backward-difference weights: ∂U/∂t ≈ inv_dt (a0 U^{n+1} − a1 U^n + a2 U^{n−1}).
/// `inv_dt = 0` turns every time derivative off (the steady problem).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bdf {
    pub a0: f64,
    pub a1: f64,
    pub a2: f64,
    pub inv_dt: f64,
}

impl Bdf {
    /// BDF1 (first step), or variable-step BDF2 with ω = dt/dt_prev (eq 2.64 for ω = 1).
    pub fn new(dt: f64, dt_prev: Option<f64>) -> Bdf {
        match dt_prev {
            None => Bdf {
                a0: 1.0,
                a1: 1.0,
                a2: 0.0,
                inv_dt: 1.0 / dt,
            },
            Some(prev) => {
                let w = dt / prev;
                Bdf {
                    a0: (1.0 + 2.0 * w) / (1.0 + w),
                    a1: 1.0 + w,
                    a2: w * w / (1.0 + w),
                    inv_dt: 1.0 / dt,
                }
            }
        }
    }

    /// No time derivatives.
    pub fn steady() -> Bdf {
        Bdf {
            a0: 1.0,
            a1: 1.0,
            a2: 0.0,
            inv_dt: 0.0,
        }
    }

    /// The history part inv_dt (a1 U^n − a2 U^{n−1}).
    pub fn history(&self, now: f64, prev: f64) -> f64 {
        self.inv_dt * (self.a1 * now - self.a2 * prev)
    }
}

/// Per-node coefficients the step is linearised about (iterate k; k = 0 is step n).
#[derive(Debug, Clone, Copy)]
pub struct NodeLin {
    /// Area A^k [cm²].
    pub a: f64,
    /// Compliance C_A^k = dA/dP [cm⁴/dyn].
    pub c: f64,
    /// Flow Q^k [cm³/s].
    pub q: f64,
    /// Pressure at which A^k holds under the new external pressure [dyn/cm²].
    pub p: f64,
}

/// Per-node history for the time derivatives.
#[derive(Debug, Clone, Copy)]
pub struct NodeHist {
    pub a_now: f64,
    pub a_prev: f64,
    pub q_now: f64,
    pub q_prev: f64,
}

/// Element end flows as affine functions of the end pressures:
/// Q1 = a11 P1 + a12 P2 + g1, Q2 = a21 P1 + a22 P2 + g2 (conventional orientation).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct ElementFlow {
    pub a11: f64,
    pub a12: f64,
    pub g1: f64,
    pub a21: f64,
    pub a22: f64,
    pub g2: f64,
}

impl ElementFlow {
    pub fn q1(&self, p1: f64, p2: f64) -> f64 {
        self.a11 * p1 + self.a12 * p2 + self.g1
    }
    pub fn q2(&self, p1: f64, p2: f64) -> f64 {
        self.a21 * p1 + self.a22 * p2 + self.g2
    }
}

/// The 1D segment: uniform elements of length dz.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Segment {
    pub n_elements: usize,
    pub dz: f64,
    pub rho: f64,
    /// Blood viscosity, constant or a function of the node's area (eq 2.56's μ).
    pub viscosity: Viscosity,
    pub friction: Friction,
    /// Q²/A just upstream of the inlet and just downstream of the outlet, where the
    /// segment continues another across a joint of a network (None at a boundary): the
    /// upwinded convection at an end node then reaches across, as at an inner node.
    pub ghosts: [Option<f64>; 2],
}

impl Segment {
    /// Poiseuille friction coefficient 8πμ/A² (ζ = 2, eq 2.56), μ at the area A: lagged
    /// with A in the step (the friction's A-dependence is not linearised), so a viscosity
    /// law that depends on A needs nothing more than its value there.
    pub fn friction_coeff(&self, a: f64) -> f64 {
        8.0 * PI * self.viscosity.at_area(a) / (a * a)
    }

    /// Upwinded ∂(Q²/A)/∂z at node j (eq 2.67; one-sided at the ends).
    fn convection(&self, lin: &[NodeLin], j: usize) -> f64 {
        let u = |i: usize| lin[i].q * lin[i].q / lin[i].a;
        let n = self.n_elements;
        match (j, lin[j].q >= 0.0, self.ghosts) {
            (0, true, [Some(before), _]) => return (u(0) - before) / self.dz,
            (j, false, [_, Some(after)]) if j == n => return (after - u(n)) / self.dz,
            _ => {}
        }
        let backward = if lin[j].q >= 0.0 { j > 0 } else { j == n };
        if backward {
            (u(j) - u(j - 1)) / self.dz
        } else {
            (u(j + 1) - u(j)) / self.dz
        }
    }

    /// Element flow relations for every element into `flows`, with `nodal` for the nodal
    /// terms (buffers kept between steps: no allocation once they have grown). In steady
    /// mode friction is always implicit (the steady solution is the same for both
    /// treatments).
    pub fn element_flows(
        &self,
        bdf: &Bdf,
        lin: &[NodeLin],
        hist: &[NodeHist],
        nodal: &mut Vec<NodalTerms>,
        flows: &mut Vec<ElementFlow>,
    ) {
        let half = 0.5 * self.dz;
        let implicit = self.friction == Friction::Implicit || bdf.inv_dt == 0.0;
        // nodal terms: mass m_j P_j + b_j; momentum g_j Q_j; explicit right-hand side h_j
        nodal.clear();
        nodal.extend((0..lin.len()).map(|j| {
            let (l, h) = (&lin[j], &hist[j]);
            let m = half * bdf.a0 * bdf.inv_dt * l.c; // eq 2.59 with A linearised about A^k
            let b =
                half * (bdf.a0 * bdf.inv_dt * (l.a - l.c * l.p) - bdf.history(h.a_now, h.a_prev));
            let f = self.friction_coeff(l.a);
            let inertia = self.rho / l.a; // eq 2.61
            let g = half * (inertia * bdf.a0 * bdf.inv_dt + if implicit { f } else { 0.0 });
            let mut rhs = -inertia * self.convection(lin, j); // eq 2.63
            if !implicit {
                rhs -= f * l.q;
            }
            let r = half * (rhs + inertia * bdf.history(h.q_now, h.q_prev));
            NodalTerms { m, b, g, r }
        }));
        flows.clear();
        flows.extend((0..self.n_elements).map(|e| {
            let NodalTerms {
                m: m1,
                b: b1,
                g: g1,
                r: r1,
            } = nodal[e];
            let NodalTerms {
                m: m2,
                b: b2,
                g: g2,
                r: r2,
            } = nodal[e + 1];
            // mass: Q2 − Q1 = −(m1 P1 + m2 P2 + b); momentum: g1 Q1 + g2 Q2 = r − (P2 − P1)
            let (b, r, s) = (b1 + b2, r1 + r2, g1 + g2);
            ElementFlow {
                a11: (1.0 + g2 * m1) / s,
                a12: (-1.0 + g2 * m2) / s,
                g1: (r + g2 * b) / s,
                a21: (1.0 - g1 * m1) / s,
                a22: (-1.0 - g1 * m2) / s,
                g2: (r - g1 * b) / s,
            }
        }));
    }
}

/// One node's terms of the element relations ([`Segment::element_flows`]): mass m P + b
/// (eq 2.59), momentum g Q (eq 2.61 with the friction), right-hand side r (eq 2.63).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NodalTerms {
    pub m: f64,
    pub b: f64,
    pub g: f64,
    pub r: f64,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bdf_weights_are_consistent() {
        // exact for linear functions: a0 − a1 + a2 = 0 and the derivative of U = t is 1
        for prev in [None, Some(1e-3), Some(2e-3), Some(0.5e-3)] {
            let dt = 1e-3;
            let b = Bdf::new(dt, prev);
            assert!((b.a0 - b.a1 + b.a2).abs() < 1e-14);
            let tp = prev.unwrap_or(0.0);
            let d = b.inv_dt * (b.a0 * (tp + dt) - b.a1 * tp + b.a2 * 0.0);
            assert!((d - 1.0).abs() < 1e-12, "{prev:?}: {d}");
        }
        // BDF2 (any ω) is exact for quadratics
        let (dt, prev) = (1e-3, 3e-3);
        let b = Bdf::new(dt, Some(prev));
        let u = |t: f64| t * t;
        let (t0, t1, t2) = (0.0, prev, prev + dt);
        let d = b.inv_dt * (b.a0 * u(t2) - b.a1 * u(t1) + b.a2 * u(t0));
        assert!((d - 2.0 * t2).abs() < 1e-10);
    }

    #[test]
    fn steady_rigid_element_is_poiseuille() {
        // rigid tube, no flow history: Q = (P1 − P2) A² / (8πμ dz)
        let seg = Segment {
            n_elements: 1,
            dz: 0.1,
            rho: 1.06,
            viscosity: Viscosity::Constant(0.04),
            friction: Friction::Implicit,
            ghosts: [None, None],
        };
        let a = 1e-4;
        let lin = [NodeLin {
            a,
            c: 0.0,
            q: 0.0,
            p: 0.0,
        }; 2];
        let hist = [NodeHist {
            a_now: a,
            a_prev: a,
            q_now: 0.0,
            q_prev: 0.0,
        }; 2];
        let mut flows = Vec::new();
        seg.element_flows(&Bdf::steady(), &lin, &hist, &mut Vec::new(), &mut flows);
        let f = flows[0];
        let q = f.q1(100.0, 0.0);
        let exact = 100.0 * a * a / (8.0 * PI * 0.04 * 0.1);
        assert!((q - exact).abs() < 1e-12 * exact);
        assert!((f.q2(100.0, 0.0) - q).abs() < 1e-12 * exact);
    }
}
