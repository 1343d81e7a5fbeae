//! Wavelength integrals over the tabulated spectra.
//!
//! Every table here is linear between nodes at multiples of 0.5 nm (CMFs 1 nm, Pope & Fry
//! 2.5 nm, CIE daylight basis 5 nm). We split [lo, hi] at every multiple of [`CELL_NM`] and
//! apply 3-point Gauss–Legendre in each cell: exact for products of up to five linear
//! pieces, so band integrals of the tables (and of their products) are exact to rounding,
//! whatever the band edges. Kinks inside a cell (a `max(0, ·)`) cost O(cell³) locally.

/// Quadrature cell [nm]: divides every table spacing.
pub(crate) const CELL_NM: f64 = 0.5;

/// Gauss–Legendre 3-point nodes on [−1, 1] are 0 and ±√(3/5), weights 8/9 and 5/9.
fn gauss3(lo: f64, hi: f64, mut f: impl FnMut(f64, f64)) {
    let half = 0.5 * (hi - lo);
    let mid = 0.5 * (hi + lo);
    let x = (0.6f64).sqrt() * half;
    f(mid - x, 5.0 / 9.0 * half);
    f(mid, 8.0 / 9.0 * half);
    f(mid + x, 5.0 / 9.0 * half);
}

/// Calls `visit(λ, weight)` for quadrature nodes whose weighted sum is ∫_lo^hi dλ; nothing if
/// hi ≤ lo.
pub(crate) fn for_each_node(lo: f64, hi: f64, mut visit: impl FnMut(f64, f64)) {
    if lo.is_nan() || hi.is_nan() || hi <= lo {
        return;
    }
    let mut a = lo;
    while a < hi {
        // Next multiple of CELL_NM strictly above a (guarding against a landing on one).
        let mut b = ((a / CELL_NM).floor() + 1.0) * CELL_NM;
        if b <= a {
            b += CELL_NM;
        }
        let b = b.min(hi);
        gauss3(a, b, &mut visit);
        a = b;
    }
}

/// ∫_lo^hi f(λ) dλ.
pub(crate) fn integrate(lo: f64, hi: f64, f: impl Fn(f64) -> f64) -> f64 {
    let mut sum = 0.0;
    for_each_node(lo, hi, |l, w| sum += w * f(l));
    sum
}

/// ∫_lo^hi of a vector-valued f, component by component.
pub(crate) fn integrate3(lo: f64, hi: f64, f: impl Fn(f64) -> [f64; 3]) -> [f64; 3] {
    let mut sum = [0.0; 3];
    for_each_node(lo, hi, |l, w| {
        let v = f(l);
        for c in 0..3 {
            sum[c] += w * v[c];
        }
    });
    sum
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn polynomials_up_to_degree_five_are_exact_on_any_interval() {
        let f = |x: f64| 3.0 * x.powi(5) - x.powi(3) + 2.0;
        let exact = |x: f64| 0.5 * x.powi(6) - 0.25 * x.powi(4) + 2.0 * x;
        for (lo, hi) in [
            (400.0, 700.0),
            (401.3, 402.2),
            (0.1, 0.35),
            (512.25, 512.75),
        ] {
            let got = integrate(lo, hi, f);
            let want = exact(hi) - exact(lo);
            assert!(
                (got - want).abs() <= 1e-12 * want.abs(),
                "{lo}..{hi}: {got} vs {want}"
            );
        }
        assert_eq!(integrate(5.0, 5.0, f), 0.0);
        assert_eq!(integrate(6.0, 5.0, f), 0.0);
    }

    #[test]
    fn a_piecewise_linear_function_with_half_nanometre_kinks_is_exact() {
        // |λ − 500.5| has its kink on a cell edge.
        let got = integrate(480.2, 530.9, |l| (l - 500.5).abs());
        let want = 0.5 * (20.3f64.powi(2) + 30.4f64.powi(2));
        assert!((got - want).abs() < 1e-10, "{got} vs {want}");
    }
}
