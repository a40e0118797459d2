//! Quadrature rules across the wall thickness: composite Simpson (the thesis's rule,
//! ch. 2.4 and 4.3.2) and Gauss-Legendre (fewer points for the same accuracy on the
//! smooth integrand of eq 2.45; issue 9, model card §2).

/// How the thickness integral of eq 2.45 is evaluated.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Rule {
    /// Composite Simpson with this many (even) segments.
    Simpson(u32),
    /// Gauss-Legendre with this many points.
    GaussLegendre(u32),
}

/// Composite Simpson weight (1, 4, 2, …, 4, 1) of point k of n (n even), without the
/// h/3 factor.
pub fn simpson_weight(k: usize, n: usize) -> f64 {
    if k == 0 || k == n {
        1.0
    } else if k % 2 == 1 {
        4.0
    } else {
        2.0
    }
}

/// Legendre polynomial P_n(x) and its derivative, by the three-term recurrence
/// (k+1) P_{k+1} = (2k+1) x P_k − k P_{k−1}.
fn legendre(n: usize, x: f64) -> (f64, f64) {
    let (mut p0, mut p1) = (1.0, x);
    if n == 0 {
        return (1.0, 0.0);
    }
    for k in 1..n {
        let k = k as f64;
        let p2 = ((2.0 * k + 1.0) * x * p1 - k * p0) / (k + 1.0);
        p0 = p1;
        p1 = p2;
    }
    // P_n'(x) = n (x P_n − P_{n−1}) / (x² − 1); the roots lie strictly inside (−1, 1)
    let dp = n as f64 * (x * p1 - p0) / (x * x - 1.0);
    (p1, dp)
}

/// Gauss-Legendre nodes and weights on [−1, 1]: the roots of P_n by Newton from the
/// Chebyshev-like estimate cos(π (i − ¼)/(n + ½)), weights 2/((1 − x²) P_n'(x)²).
fn gauss_legendre_unit(n: usize) -> Vec<(f64, f64)> {
    (0..n)
        .map(|i| {
            let mut x = (std::f64::consts::PI * (i as f64 + 0.75) / (n as f64 + 0.5)).cos();
            // quadratic convergence from this start: a few iterations reach rounding;
            // the cap only bounds the loop
            for _ in 0..100 {
                let (p, dp) = legendre(n, x);
                let dx = p / dp;
                x -= dx;
                if dx.abs() <= 1e-16 {
                    break;
                }
            }
            let (_, dp) = legendre(n, x);
            (x, 2.0 / ((1.0 - x * x) * dp * dp))
        })
        .rev()
        .collect()
}

impl Rule {
    /// Nodes and weights of the rule on [a, a + h] (weights include the interval's
    /// length): ∫_a^{a+h} f ≈ Σ w_k f(x_k).
    pub fn nodes(self, a: f64, h: f64) -> Vec<(f64, f64)> {
        match self {
            Rule::Simpson(segments) => {
                let n = segments.max(2) as usize & !1;
                let dx = h / n as f64;
                (0..=n)
                    .map(|k| (a + k as f64 * dx, simpson_weight(k, n) * dx / 3.0))
                    .collect()
            }
            Rule::GaussLegendre(points) => gauss_legendre_unit(points.max(1) as usize)
                .into_iter()
                .map(|(x, w)| (a + 0.5 * h * (x + 1.0), 0.5 * h * w))
                .collect(),
        }
    }

    /// The number of integrand evaluations of one integral.
    pub fn points(self) -> usize {
        match self {
            Rule::Simpson(segments) => (segments.max(2) as usize & !1) + 1,
            Rule::GaussLegendre(points) => points.max(1) as usize,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn integrate(rule: Rule, f: impl Fn(f64) -> f64) -> f64 {
        rule.nodes(0.5, 2.0).iter().map(|&(x, w)| w * f(x)).sum()
    }

    #[test]
    fn gauss_legendre_is_exact_to_degree_2n_minus_1() {
        // ∫_{0.5}^{2.5} x^d dx = (2.5^{d+1} − 0.5^{d+1})/(d + 1)
        for n in 1..=12u32 {
            for d in 0..(2 * n) as i32 {
                let exact = (2.5f64.powi(d + 1) - 0.5f64.powi(d + 1)) / (d + 1) as f64;
                let got = integrate(Rule::GaussLegendre(n), |x| x.powi(d));
                assert!(
                    (got - exact).abs() < 1e-13 * exact,
                    "n {n} degree {d}: {got} vs {exact}"
                );
            }
            // and not to degree 2n: the rule's error term is nonzero there (and measurable
            // in double precision for small n)
            if n > 6 {
                continue;
            }
            let d = (2 * n) as i32;
            let exact = (2.5f64.powi(d + 1) - 0.5f64.powi(d + 1)) / (d + 1) as f64;
            let got = integrate(Rule::GaussLegendre(n), |x| x.powi(d));
            assert!((got - exact).abs() > 1e-10 * exact, "n {n}");
        }
    }

    #[test]
    fn published_nodes_and_weights() {
        // Abramowitz & Stegun Table 25.4, n = 3: ±√(3/5) with 5/9, 0 with 8/9 on [−1, 1]
        let g = gauss_legendre_unit(3);
        let x = (0.6f64).sqrt();
        let expected = [(-x, 5.0 / 9.0), (0.0, 8.0 / 9.0), (x, 5.0 / 9.0)];
        for ((gx, gw), (ex, ew)) in g.iter().zip(expected) {
            assert!(
                (gx - ex).abs() < 1e-15 && (gw - ew).abs() < 1e-15,
                "{gx} {gw}"
            );
        }
        // n = 4: 0.8611363115940526 with 0.3478548451374538
        let g = gauss_legendre_unit(4);
        assert!((g[3].0 - 0.861_136_311_594_052_6).abs() < 1e-15);
        assert!((g[3].1 - 0.347_854_845_137_453_8).abs() < 1e-15);
    }

    #[test]
    fn simpson_is_exact_for_cubics() {
        let got = integrate(Rule::Simpson(4), |x| x * x * x - x);
        let exact =
            (2.5f64.powi(4) - 0.5f64.powi(4)) / 4.0 - (2.5f64.powi(2) - 0.5f64.powi(2)) / 2.0;
        assert!((got - exact).abs() < 1e-13 * exact);
        assert_eq!(Rule::Simpson(8).points(), 9);
        assert_eq!(Rule::GaussLegendre(4).points(), 4);
    }
}
