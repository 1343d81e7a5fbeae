//! Gauss–Legendre quadrature: fixed rules (nodes by Newton iteration on P_n, so no tabulated
//! constants to mistype) and an adaptive bisection built on them, for the per-frame integrals
//! over the sky and the phase-function moments.

/// An n-point Gauss–Legendre rule on [−1, 1].
#[derive(Clone, Debug)]
pub struct GaussLegendre {
    pub nodes: Vec<f64>,
    pub weights: Vec<f64>,
}

impl GaussLegendre {
    /// Builds the n-point rule (n ≥ 1). Nodes are the roots of P_n found by Newton's method
    /// from the Chebyshev-like first guess cos(π(i − ¼)/(n + ½)); weights 2/((1−x²)P_n'(x)²).
    pub fn new(n: usize) -> GaussLegendre {
        assert!(n >= 1, "a quadrature rule needs at least one node");
        let mut nodes = vec![0.0; n];
        let mut weights = vec![0.0; n];
        for i in 0..n.div_ceil(2) {
            let mut x = (std::f64::consts::PI * (i as f64 + 0.75) / (n as f64 + 0.5)).cos();
            let mut derivative = 0.0;
            for _ in 0..100 {
                let (p, dp) = legendre_and_derivative(n, x);
                derivative = dp;
                let step = p / dp;
                x -= step;
                if step.abs() < 1e-16 {
                    break;
                }
            }
            let (_, dp) = legendre_and_derivative(n, x);
            derivative = if dp != 0.0 { dp } else { derivative };
            let w = 2.0 / ((1.0 - x * x) * derivative * derivative);
            nodes[i] = -x;
            nodes[n - 1 - i] = x;
            weights[i] = w;
            weights[n - 1 - i] = w;
        }
        GaussLegendre { nodes, weights }
    }

    /// ∫_lo^hi f with this rule mapped onto [lo, hi].
    pub fn integrate(&self, lo: f64, hi: f64, mut f: impl FnMut(f64) -> f64) -> f64 {
        let half = 0.5 * (hi - lo);
        let mid = 0.5 * (hi + lo);
        let sum: f64 = self
            .nodes
            .iter()
            .zip(&self.weights)
            .map(|(&x, &w)| w * f(mid + half * x))
            .sum();
        sum * half
    }

    /// The rule's nodes and weights mapped onto [lo, hi], for tabulating integrands.
    pub fn mapped(&self, lo: f64, hi: f64) -> impl Iterator<Item = (f64, f64)> + '_ {
        let half = 0.5 * (hi - lo);
        let mid = 0.5 * (hi + lo);
        self.nodes
            .iter()
            .zip(&self.weights)
            .map(move |(&x, &w)| (mid + half * x, w * half))
    }
}

/// P_n(x) and P_n'(x) by the three-term recurrence.
fn legendre_and_derivative(n: usize, x: f64) -> (f64, f64) {
    let mut p_prev = 1.0;
    let mut p = x;
    if n == 0 {
        return (1.0, 0.0);
    }
    for k in 2..=n {
        let kf = k as f64;
        let next = ((2.0 * kf - 1.0) * x * p - (kf - 1.0) * p_prev) / kf;
        p_prev = p;
        p = next;
    }
    let dp = n as f64 * (x * p - p_prev) / (x * x - 1.0);
    (p, dp)
}

/// Adaptive ∫_lo^hi f to about `rel_tol` of ∫|f|. A 10-point rule on an interval is accepted
/// when it agrees with the sum of the rule on its two halves to the absolute tolerance
/// rel_tol·∫|f| (estimated first on 16 panels, so an integral that is zero by symmetry does
/// not refine forever); otherwise both halves are refined. Depth is bounded, so a
/// non-integrable f cannot hang the caller.
pub fn integrate_adaptive(lo: f64, hi: f64, rel_tol: f64, f: &impl Fn(f64) -> f64) -> f64 {
    let rule = GaussLegendre::new(10);
    let panels = 16;
    let width = (hi - lo) / panels as f64;
    let magnitude: f64 = (0..panels)
        .map(|i| {
            let a = lo + i as f64 * width;
            rule.integrate(a, a + width, |x| f(x).abs())
        })
        .sum();
    let abs_tol = rel_tol * magnitude.max(f64::MIN_POSITIVE);
    let whole = rule.integrate(lo, hi, f);
    refine(&rule, lo, hi, whole, abs_tol, f, 0)
}

fn refine(
    rule: &GaussLegendre,
    lo: f64,
    hi: f64,
    whole: f64,
    abs_tol: f64,
    f: &impl Fn(f64) -> f64,
    depth: u32,
) -> f64 {
    let mid = 0.5 * (lo + hi);
    let left = rule.integrate(lo, mid, f);
    let right = rule.integrate(mid, hi, f);
    let halves = left + right;
    if depth >= 40 || (halves - whole).abs() <= abs_tol {
        return halves;
    }
    refine(rule, lo, mid, left, abs_tol, f, depth + 1)
        + refine(rule, mid, hi, right, abs_tol, f, depth + 1)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gauss_legendre_is_exact_for_polynomials_up_to_degree_2n_minus_1() {
        for n in [1, 2, 5, 10, 16, 32] {
            let rule = GaussLegendre::new(n);
            for degree in 0..(2 * n) {
                let got = rule.integrate(-1.0, 1.0, |x| x.powi(degree as i32));
                let exact = if degree % 2 == 1 {
                    0.0
                } else {
                    2.0 / (degree as f64 + 1.0)
                };
                assert!(
                    (got - exact).abs() < 1e-13,
                    "n={n} degree={degree}: {got} vs {exact}"
                );
            }
            let weight_sum: f64 = rule.weights.iter().sum();
            assert!((weight_sum - 2.0).abs() < 1e-14);
        }
    }

    #[test]
    fn adaptive_integration_resolves_a_sharp_peak() {
        // ∫_{-1}^{1} dx / (1 - 0.999 x)^4 = [(1-a)^-3 - (1+a)^-3] / (3a), a = 0.999.
        let a = 0.999_f64;
        let exact = ((1.0 - a).powi(-3) - (1.0 + a).powi(-3)) / (3.0 * a);
        let got = integrate_adaptive(-1.0, 1.0, 1e-13, &|x: f64| (1.0 - a * x).powi(-4));
        assert!(((got - exact) / exact).abs() < 1e-11, "{got} vs {exact}");
    }
}
