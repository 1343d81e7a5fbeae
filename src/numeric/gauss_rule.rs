//! Gauss rules for a weight known only numerically: the discretised Stieltjes procedure
//! (Gautschi 2004, §2.2.3) gives the weight's orthogonal polynomials from a fine discrete
//! measure, the rule's nodes are the roots of the n-th (found by bracketing and bisection:
//! they are real, simple and inside the measure's support), and its weights follow from
//! Christoffel's formula. Used to build, once, the rules over the facets a camera sees.

/// An n-point rule ∫ f w ≈ Σ wᵢ f(xᵢ) for the discrete measure (points, masses), with the
/// masses normalised to sum 1. `None` when the measure has fewer than n distinct points
/// with positive mass (no n-point rule exists).
pub fn gauss_rule(measure: &[(f64, f64)], n: usize) -> Option<(Vec<f64>, Vec<f64>)> {
    let support = measure.iter().filter(|(_, m)| *m > 0.0).count();
    if n == 0 || support < n {
        return None;
    }
    let (alpha, norms) = recurrence(measure, n)?;
    let lo = measure.iter().map(|p| p.0).fold(f64::INFINITY, f64::min);
    let hi = measure
        .iter()
        .map(|p| p.0)
        .fold(f64::NEG_INFINITY, f64::max);
    let beta: Vec<f64> = (0..n)
        .map(|k| if k == 0 { 0.0 } else { norms[k] / norms[k - 1] })
        .collect();
    // π_n(x) by the recurrence, without storing the lower polynomials.
    let monic = |x: f64| {
        let (mut previous, mut current) = (0.0, 1.0);
        for k in 0..n {
            (previous, current) = (current, (x - alpha[k]) * current - beta[k] * previous);
        }
        current
    };
    // The roots lie where the measure has its mass: scan its mean ± 10 standard deviations
    // (clipped to the support), 32 steps per root.
    let spread = if n > 1 {
        10.0 * beta[1].sqrt()
    } else {
        hi - lo
    };
    let (lo, hi) = (lo.max(alpha[0] - spread), hi.min(alpha[0] + spread));
    let scan = 32 * n;
    let step = (hi - lo) / scan as f64;
    let mut nodes = Vec::with_capacity(n);
    let mut a = lo;
    let mut fa = monic(a);
    for i in 1..=scan {
        let b = if i == scan { hi } else { lo + i as f64 * step };
        let fb = monic(b);
        if fa == 0.0 {
            nodes.push(a);
        } else if fa * fb < 0.0 {
            let (mut l, mut r, mut fl) = (a, b, fa);
            loop {
                let m = 0.5 * (l + r);
                if m <= l || m >= r {
                    break;
                }
                let fm = monic(m);
                if fm * fl <= 0.0 {
                    r = m;
                } else {
                    (l, fl) = (m, fm);
                }
            }
            nodes.push(0.5 * (l + r));
        }
        (a, fa) = (b, fb);
    }
    if nodes.len() != n {
        return None;
    }
    // The lower polynomials' values at x, π_0 … π_{n−1}, for Christoffel's formula.
    let values = |x: f64| {
        let mut p = vec![0.0; n];
        p[0] = 1.0;
        for k in 0..n - 1 {
            let previous = if k == 0 { 0.0 } else { p[k - 1] };
            p[k + 1] = (x - alpha[k]) * p[k] - beta[k] * previous;
        }
        p
    };
    // Christoffel: wᵢ = 1 / Σ_k π_k(xᵢ)² / ‖π_k‖², with the masses summing to ‖π_0‖² = 1.
    let weights: Vec<f64> = nodes
        .iter()
        .map(|&x| {
            let p = values(x);
            1.0 / (0..n).map(|k| p[k] * p[k] / norms[k]).sum::<f64>()
        })
        .collect();
    Some((nodes, weights))
}

/// The recurrence coefficients α_k (k < n) and the squared norms ‖π_k‖² (k < n) of the
/// measure's monic orthogonal polynomials, the measure normalised to unit mass.
fn recurrence(measure: &[(f64, f64)], n: usize) -> Option<(Vec<f64>, Vec<f64>)> {
    let total: f64 = measure.iter().map(|p| p.1).sum();
    if !(total.is_finite() && total > 0.0) {
        return None;
    }
    let mut alpha = Vec::with_capacity(n);
    let mut norms = Vec::with_capacity(n);
    let mut previous = vec![0.0; measure.len()];
    let mut current = vec![1.0; measure.len()];
    for k in 0..n {
        let (mut norm, mut moment) = (0.0, 0.0);
        for ((x, m), p) in measure.iter().zip(&current) {
            norm += m / total * p * p;
            moment += m / total * x * p * p;
        }
        if norm.is_nan() || norm <= 0.0 {
            return None;
        }
        let a = moment / norm;
        let b = if k == 0 { 0.0 } else { norm / norms[k - 1] };
        alpha.push(a);
        norms.push(norm);
        let next: Vec<f64> = measure
            .iter()
            .zip(current.iter().zip(&previous))
            .map(|((x, _), (p, q))| (x - a) * p - b * q)
            .collect();
        previous = std::mem::replace(&mut current, next);
    }
    Some((alpha, norms))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::numeric::quadrature::GaussLegendre;

    /// A fine discrete measure for the weight `w` on [lo, hi] (composite Gauss–Legendre).
    fn measure(lo: f64, hi: f64, w: impl Fn(f64) -> f64) -> Vec<(f64, f64)> {
        let rule = GaussLegendre::new(8);
        let panels = 200;
        let width = (hi - lo) / panels as f64;
        (0..panels)
            .flat_map(|i| {
                let a = lo + i as f64 * width;
                rule.mapped(a, a + width)
                    .map(|(x, m)| (x, m * w(x)))
                    .collect::<Vec<_>>()
            })
            .collect()
    }

    /// The uniform weight on [−1, 1] gives Gauss–Legendre back.
    #[test]
    fn the_uniform_weight_gives_gauss_legendre() {
        let discrete = measure(-1.0, 1.0, |_| 1.0);
        for n in 1..=6 {
            let (nodes, weights) = gauss_rule(&discrete, n).unwrap();
            let exact = GaussLegendre::new(n);
            for i in 0..n {
                assert!((nodes[i] - exact.nodes[i]).abs() < 1e-10, "n {n}");
                assert!((weights[i] - exact.weights[i] / 2.0).abs() < 1e-10, "n {n}");
            }
        }
    }

    /// The Gaussian weight gives Gauss–Hermite: for n = 3, nodes 0 and ±√3 (unit variance)
    /// with weights 2/3 and 1/6.
    #[test]
    fn the_normal_weight_gives_gauss_hermite() {
        let discrete = measure(-12.0, 12.0, |t| (-0.5 * t * t).exp());
        let (nodes, weights) = gauss_rule(&discrete, 3).unwrap();
        let expected = [-(3f64.sqrt()), 0.0, 3f64.sqrt()];
        for i in 0..3 {
            assert!((nodes[i] - expected[i]).abs() < 1e-9, "{nodes:?}");
        }
        assert!((weights[1] - 2.0 / 3.0).abs() < 1e-9 && (weights[0] - 1.0 / 6.0).abs() < 1e-9);
    }

    /// A rule of n points integrates the weight times any polynomial of degree 2n − 1 as the
    /// measure does, for a weight with no closed-form rule (a truncated, tilted Gaussian).
    #[test]
    fn rules_are_exact_to_degree_two_n_minus_one() {
        let w = |t: f64| (-0.5 * t * t).exp() * (0.4 - 0.6 * t).max(0.0);
        let discrete = measure(-10.0, 0.4 / 0.6, w);
        let total: f64 = discrete.iter().map(|p| p.1).sum();
        for n in 1..=5 {
            let (nodes, weights) = gauss_rule(&discrete, n).unwrap();
            for degree in 0..(2 * n) as i32 {
                let exact: f64 = discrete
                    .iter()
                    .map(|(x, m)| m * x.powi(degree))
                    .sum::<f64>()
                    / total;
                let rule: f64 = nodes
                    .iter()
                    .zip(&weights)
                    .map(|(x, m)| m * x.powi(degree))
                    .sum();
                assert!(
                    (rule - exact).abs() < 1e-9 * exact.abs().max(1.0),
                    "n {n} degree {degree}"
                );
            }
        }
    }

    #[test]
    fn too_few_points_give_no_rule() {
        assert!(gauss_rule(&[(0.0, 1.0), (1.0, 1.0)], 3).is_none());
        assert!(gauss_rule(&[(0.0, 0.0), (1.0, 0.0)], 1).is_none());
        assert!(gauss_rule(&[], 1).is_none());
    }
}
