//! Periodic β2-spline height grids (physics.md §7.3): large waves are sampled on a grid once
//! per frame and interpolated between the samples with analytic normals.
//!
//! A β2-spline is Barsky's β-spline with bias β1 = 1 and tension β2 ≥ 0: uniform, C1 (so the
//! normals are continuous) and G2. With δ = β2 + 12 the basis on a span, for control points
//! P_{i−1}, P_i, P_{i+1}, P_{i+2} and u ∈ [0, 1], is
//!
//!   b0 = 2(1−u)³/δ
//!   b1 = [2u(u²−3u+3) + 2(u³−3u²+2) + 2(u³−3u+2) + β2(2u³−3u²+1)]/δ
//!   b2 = [2u²(3−u) + 2u(3−u²) + β2u²(3−2u) + 2(1−u³)]/δ
//!   b3 = 2u³/δ
//!
//! (β2 = 0 is the uniform cubic B-spline). The spline only approximates its control points —
//! at a knot it takes (2P_{i−1} + (β2+8)P_i + 2P_{i+1})/(β2+12) — so the control points are
//! solved for, row by row and then column by column, from the cyclic tridiagonal system that
//! makes the surface pass through every sample.

use rayon::prelude::*;

/// Basis weights at u ∈ [0, 1] for tension β2.
pub fn basis(u: f64, tension: f64) -> [f64; 4] {
    let delta = tension + 12.0;
    let (u2, u3) = (u * u, u * u * u);
    [
        2.0 * (1.0 - u).powi(3) / delta,
        (2.0 * u * (u2 - 3.0 * u + 3.0)
            + 2.0 * (u3 - 3.0 * u2 + 2.0)
            + 2.0 * (u3 - 3.0 * u + 2.0)
            + tension * (2.0 * u3 - 3.0 * u2 + 1.0))
            / delta,
        (2.0 * u2 * (3.0 - u)
            + 2.0 * u * (3.0 - u2)
            + tension * u2 * (3.0 - 2.0 * u)
            + 2.0 * (1.0 - u3))
            / delta,
        2.0 * u3 / delta,
    ]
}

/// d/du of [`basis`].
pub fn basis_derivative(u: f64, tension: f64) -> [f64; 4] {
    let delta = tension + 12.0;
    let u2 = u * u;
    [
        -6.0 * (1.0 - u).powi(2) / delta,
        (2.0 * (3.0 * u2 - 6.0 * u + 3.0)
            + 2.0 * (3.0 * u2 - 6.0 * u)
            + 2.0 * (3.0 * u2 - 3.0)
            + tension * (6.0 * u2 - 6.0 * u))
            / delta,
        (2.0 * (6.0 * u - 3.0 * u2) + 2.0 * (3.0 - 3.0 * u2) + tension * (6.0 * u - 6.0 * u2)
            - 6.0 * u2)
            / delta,
        6.0 * u2 / delta,
    ]
}

/// d²/du² of [`basis`].
pub fn basis_second_derivative(u: f64, tension: f64) -> [f64; 4] {
    let delta = tension + 12.0;
    [
        12.0 * (1.0 - u) / delta,
        (2.0 * (6.0 * u - 6.0) + 2.0 * (6.0 * u - 6.0) + 12.0 * u + tension * (12.0 * u - 6.0))
            / delta,
        (2.0 * (6.0 - 6.0 * u) - 12.0 * u + tension * (6.0 - 12.0 * u) - 12.0 * u) / delta,
        12.0 * u / delta,
    ]
}

/// Why a grid cannot be built.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum GridError {
    #[error("a periodic height grid needs at least 4 × 4 samples, got {0} × {1}")]
    TooSmall(usize, usize),
    #[error("the samples are {got}, not {nx} × {ny}")]
    SampleCount { got: usize, nx: usize, ny: usize },
    #[error("grid spacing {0} m: must be a positive finite number")]
    Spacing(f64),
    #[error("tension β2 = {0}: must be a finite number ≥ 0")]
    Tension(f64),
}

/// A periodic tile of heights over [0, nx·spacing) × [0, ny·spacing), interpolated through its
/// samples by a tensor-product β2-spline.
#[derive(Clone, Debug, PartialEq)]
pub struct HeightGrid {
    nx: usize,
    ny: usize,
    spacing_m: f64,
    tension: f64,
    /// Control points, row-major (x fastest).
    control: Vec<f64>,
}

impl HeightGrid {
    /// Builds the grid whose surface passes through `samples` (row-major, x fastest; sample
    /// (i, j) at (i·spacing, j·spacing)).
    pub fn interpolating(
        nx: usize,
        ny: usize,
        spacing_m: f64,
        tension: f64,
        samples: &[f64],
    ) -> Result<HeightGrid, GridError> {
        if nx < 4 || ny < 4 {
            return Err(GridError::TooSmall(nx, ny));
        }
        if samples.len() != nx * ny {
            return Err(GridError::SampleCount {
                got: samples.len(),
                nx,
                ny,
            });
        }
        if !(spacing_m.is_finite() && spacing_m > 0.0) {
            return Err(GridError::Spacing(spacing_m));
        }
        if !(tension.is_finite() && tension >= 0.0) {
            return Err(GridError::Tension(tension));
        }
        // At a knot the spline is (2P_{i−1} + (β2+8)P_i + 2P_{i+1})/(β2+12): a constant cyclic
        // tridiagonal system, diagonally dominant for β2 ≥ 0, solved per row then per column.
        let (side, diagonal) = (2.0 / (tension + 12.0), (tension + 8.0) / (tension + 12.0));
        let mut control = samples.to_vec();
        let along_x = CyclicSolver::new(nx, side, diagonal);
        control
            .par_chunks_exact_mut(nx)
            .for_each(|row| along_x.solve_in_place(row));
        // The columns as rows of the transpose, solved the same way, and transposed back.
        let mut transposed: Vec<f64> = (0..nx * ny)
            .map(|k| control[(k % ny) * nx + k / ny])
            .collect();
        let along_y = CyclicSolver::new(ny, side, diagonal);
        transposed
            .par_chunks_exact_mut(ny)
            .for_each(|column| along_y.solve_in_place(column));
        for (k, value) in control.iter_mut().enumerate() {
            *value = transposed[(k % nx) * ny + k / nx];
        }
        Ok(HeightGrid {
            nx,
            ny,
            spacing_m,
            tension,
            control,
        })
    }

    /// The tile's size [m] in x and y.
    pub fn period_m(&self) -> (f64, f64) {
        (
            self.nx as f64 * self.spacing_m,
            self.ny as f64 * self.spacing_m,
        )
    }

    /// Height and its analytic gradient (∂h/∂x, ∂h/∂y) at (x, y), periodic.
    pub fn sample(&self, x: f64, y: f64) -> (f64, [f64; 2]) {
        let jet = self.sample_jet(x, y);
        (jet.height, jet.gradient)
    }

    /// Height, gradient and Hessian at (x, y), periodic, all analytic.
    pub fn sample_jet(&self, x: f64, y: f64) -> SurfaceJet {
        let gx = into_period(x / self.spacing_m, self.nx);
        let gy = into_period(y / self.spacing_m, self.ny);
        let (cx, cy) = (gx.floor(), gy.floor());
        let along_x = AxisWeights::at(gx - cx, self.tension, self.spacing_m);
        let along_y = AxisWeights::at(gy - cy, self.tension, self.spacing_m);
        let columns = span_indices(cx, self.nx);
        let rows = span_indices(cy, self.ny);
        let mut jet = SurfaceJet::default();
        for (b, &row_index) in rows.iter().enumerate() {
            let row = &self.control[row_index * self.nx..][..self.nx];
            // The row's values and x-derivatives, then weighted along y.
            let (mut value, mut slope, mut curvature) = (0.0, 0.0, 0.0);
            for (a, &column) in columns.iter().enumerate() {
                let p = row[column];
                value += along_x.value[a] * p;
                slope += along_x.first[a] * p;
                curvature += along_x.second[a] * p;
            }
            jet.height += along_y.value[b] * value;
            jet.gradient[0] += along_y.value[b] * slope;
            jet.gradient[1] += along_y.first[b] * value;
            jet.hessian[0] += along_y.value[b] * curvature;
            jet.hessian[1] += along_y.first[b] * slope;
            jet.hessian[2] += along_y.second[b] * value;
        }
        jet
    }
}

/// `g` (in cells) moved into one period [0, n), so that a span's indices stay small for any
/// finite input; a non-finite one gives NaN, not a panic. Inside the period (nearly every
/// lookup) it is left alone: `rem_euclid` is a library call.
#[inline]
fn into_period(g: f64, n: usize) -> f64 {
    if (0.0..n as f64).contains(&g) {
        g
    } else {
        g.rem_euclid(n as f64)
    }
}

/// The four control points' indices of the span starting at grid line `c`, wrapped around a
/// period of `n` (a plain range away from the edges, where nearly every lookup falls).
#[inline]
fn span_indices(c: f64, n: usize) -> [usize; 4] {
    let first = c as i64 - 1;
    if first >= 0 && first + 3 < n as i64 {
        let first = first as usize;
        return [first, first + 1, first + 2, first + 3];
    }
    [0, 1, 2, 3].map(|k| (first + k).rem_euclid(n as i64) as usize)
}

/// The surface's height [m], gradient (∂/∂x, ∂/∂y) and Hessian (xx, xy, yy) [m⁻¹] at a point.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct SurfaceJet {
    pub height: f64,
    pub gradient: [f64; 2],
    pub hessian: [f64; 3],
}

/// One axis's weights of the four control points of a span: for the value and for its first
/// and second derivative with respect to the position along the axis.
///
/// A β2-spline surface is a parametric surface: its x, like its height, is the spline of the
/// control points' x, here the uniform grid. With β2 = 0 that is x = u exactly (the cubic
/// B-spline reproduces linear functions). With tension it is not: x(u) = Σ (j − 1) b_j(u)
/// bends toward the knots, so the point at position x has a parameter u ≠ x, found by
/// Newton's method, and the derivatives follow the chain rule, d/dx = (1/x_u) d/du and
/// d²/dx² = (d²/du² − x_uu/x_u · d/du)/x_u². Reading the height at u = x instead, as a plain
/// height field would, puts 8 % errors in the slope at β2 = 1 that no finer grid removes.
struct AxisWeights {
    value: [f64; 4],
    first: [f64; 4],
    second: [f64; 4],
}

impl AxisWeights {
    /// At fraction `t` ∈ [0, 1) of a span of `spacing_m`.
    fn at(t: f64, tension: f64, spacing_m: f64) -> AxisWeights {
        if tension == 0.0 {
            // The cubic B-spline reproduces x: x = u, x_u = 1, x_uu = 0.
            let inverse = 1.0 / spacing_m;
            return AxisWeights {
                value: basis(t, 0.0),
                first: basis_derivative(t, 0.0).map(|w| w * inverse),
                second: basis_second_derivative(t, 0.0).map(|w| w * inverse * inverse),
            };
        }
        let offsets = [-1.0, 0.0, 1.0, 2.0];
        let dot = |w: [f64; 4]| -> f64 { w.iter().zip(offsets).map(|(w, o)| w * o).sum() };
        // x(u) is monotone on the span (x_u ≥ 12/(β2 + 12) > 0 at the knots and above it
        // inside), from x(0) = 0 to x(1) = 1: Newton from u = t converges in a few steps; the
        // bracket keeps every step inside the span.
        let mut u = t;
        for _ in 0..8 {
            let step = (dot(basis(u, tension)) - t) / dot(basis_derivative(u, tension));
            u = (u - step).clamp(0.0, 1.0);
            if step.abs() < 1e-14 {
                break;
            }
        }
        let value = basis(u, tension);
        let d_du = basis_derivative(u, tension);
        let d2_du2 = basis_second_derivative(u, tension);
        let x_u = dot(d_du) * spacing_m;
        let x_uu = dot(d2_du2) * spacing_m;
        AxisWeights {
            value,
            first: d_du.map(|w| w / x_u),
            second: std::array::from_fn(|j| (d2_du2[j] - x_uu / x_u * d_du[j]) / (x_u * x_u)),
        }
    }
}

/// The cyclic tridiagonal system s·x_{i−1} + d·x_i + s·x_{i+1} = r_i (indices mod n, d > 2s)
/// factored once, for the many rows of a grid that share it: the Sherman–Morrison form of
/// the Thomas algorithm, whose elimination multipliers and correction vector depend only on
/// n, s and d.
struct CyclicSolver {
    side: f64,
    /// Thomas's c_i and 1/m_i of the tridiagonal part T (the corners moved into u vᵀ).
    upper: Vec<f64>,
    inverse_pivot: Vec<f64>,
    /// T⁻¹u, and the factor that turns T⁻¹r into A⁻¹r: x = y − z (v·y)/(1 + v·z).
    correction: Vec<f64>,
    v_first: f64,
    v_last: f64,
    correction_denominator: f64,
}

impl CyclicSolver {
    fn new(n: usize, side: f64, diagonal: f64) -> CyclicSolver {
        // A = T + u vᵀ with u = (γ, 0, …, 0, s), v = (1, 0, …, 0, s/γ), γ = −d.
        let gamma = -diagonal;
        let mut main = vec![diagonal; n];
        main[0] = diagonal - gamma;
        main[n - 1] = diagonal - side * side / gamma;
        let mut upper = vec![0.0; n];
        let mut inverse_pivot = vec![0.0; n];
        inverse_pivot[0] = 1.0 / main[0];
        upper[0] = side * inverse_pivot[0];
        for i in 1..n {
            inverse_pivot[i] = 1.0 / (main[i] - side * upper[i - 1]);
            upper[i] = side * inverse_pivot[i];
        }
        let mut solver = CyclicSolver {
            side,
            upper,
            inverse_pivot,
            correction: vec![0.0; n],
            v_first: 1.0,
            v_last: side / gamma,
            correction_denominator: 1.0,
        };
        let mut u = vec![0.0; n];
        u[0] = gamma;
        u[n - 1] = side;
        solver.thomas_in_place(&mut u);
        solver.correction_denominator = 1.0 + solver.v_first * u[0] + solver.v_last * u[n - 1];
        solver.correction = u;
        solver
    }

    fn thomas_in_place(&self, x: &mut [f64]) {
        let n = x.len();
        x[0] *= self.inverse_pivot[0];
        for i in 1..n {
            x[i] = (x[i] - self.side * x[i - 1]) * self.inverse_pivot[i];
        }
        for i in (0..n - 1).rev() {
            x[i] -= self.upper[i] * x[i + 1];
        }
    }

    /// Replaces the right-hand side `r` by the solution.
    fn solve_in_place(&self, r: &mut [f64]) {
        self.thomas_in_place(r);
        let n = r.len();
        let factor = (self.v_first * r[0] + self.v_last * r[n - 1]) / self.correction_denominator;
        for (x, z) in r.iter_mut().zip(&self.correction) {
            *x -= factor * z;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::TAU;

    /// Hard case #32: the basis sums to one, and β2 = 0 is the uniform cubic B-spline.
    #[test]
    fn the_basis_is_a_partition_of_unity_and_contains_the_cubic_b_spline() {
        for tension in [0.0, 1.0, 10.0] {
            for k in 0..=20 {
                let u = k as f64 / 20.0;
                let sum: f64 = basis(u, tension).iter().sum();
                assert!((sum - 1.0).abs() < 1e-14);
                assert!(basis_derivative(u, tension).iter().sum::<f64>().abs() < 1e-13);
            }
        }
        for k in 0..=10 {
            let u = k as f64 / 10.0;
            let cubic = [
                (1.0 - u).powi(3) / 6.0,
                (3.0 * u.powi(3) - 6.0 * u * u + 4.0) / 6.0,
                (-3.0 * u.powi(3) + 3.0 * u * u + 3.0 * u + 1.0) / 6.0,
                u.powi(3) / 6.0,
            ];
            for (b, c) in basis(u, 0.0).iter().zip(cubic) {
                assert!((b - c).abs() < 1e-15);
            }
        }
    }

    /// Hard case #32: the curve is C1 across spans and G2 with q''(0⁺) = q''(1⁻) + β2 q'(1⁻),
    /// for arbitrary control points; the derivative basis is the derivative of the basis.
    #[test]
    fn continuity_across_spans() {
        let tension = 4.0;
        let points = [0.3, -1.2, 2.5, 0.7, -0.4];
        let curve = |span: usize, u: f64| -> f64 {
            basis(u, tension)
                .iter()
                .zip(&points[span..span + 4])
                .map(|(b, p)| b * p)
                .sum()
        };
        let (h, eps) = (1e-5, 1e-9);
        let d = |span: usize, u: f64| (curve(span, u + h) - curve(span, u - h)) / (2.0 * h);
        let dd = |span: usize, u: f64| {
            (curve(span, u + h) - 2.0 * curve(span, u) + curve(span, u - h)) / (h * h)
        };
        assert!((curve(0, 1.0) - curve(1, 0.0)).abs() < eps);
        assert!((d(0, 1.0) - d(1, 0.0)).abs() < 1e-8);
        assert!((dd(1, 0.0) - (dd(0, 1.0) + tension * d(0, 1.0))).abs() < 1e-3);
        let analytic: f64 = basis_derivative(0.37, tension)
            .iter()
            .zip(&points[0..4])
            .map(|(b, p)| b * p)
            .sum();
        assert!((analytic - d(0, 0.37)).abs() < 1e-8);
    }

    fn grid_of(f: impl Fn(f64, f64) -> f64, n: usize, spacing: f64, tension: f64) -> HeightGrid {
        let samples: Vec<f64> = (0..n * n)
            .map(|k| f((k % n) as f64 * spacing, (k / n) as f64 * spacing))
            .collect();
        HeightGrid::interpolating(n, n, spacing, tension, &samples).unwrap()
    }

    /// Hard case #32: constants are reproduced; the surface passes through its samples.
    #[test]
    fn constants_and_samples_are_reproduced() {
        let flat = grid_of(|_, _| 0.75, 8, 2.0, 3.0);
        for (x, y) in [(0.0, 0.0), (3.3, 7.9), (15.9, 0.1)] {
            let (h, g) = flat.sample(x, y);
            assert!((h - 0.75).abs() < 1e-14 && g[0].abs() < 1e-14 && g[1].abs() < 1e-14);
        }
        let f = |x: f64, y: f64| (TAU * x / 16.0).sin() + 0.3 * (TAU * 2.0 * y / 16.0).cos();
        let grid = grid_of(f, 16, 1.0, 2.0);
        for (i, j) in [(0, 0), (3, 5), (15, 15), (7, 2)] {
            let (h, _) = grid.sample(i as f64, j as f64);
            assert!((h - f(i as f64, j as f64)).abs() < 1e-12, "({i}, {j})");
        }
    }

    /// Hard case #32: height and normal are continuous across the periodic tile's edges, and
    /// the analytic gradient matches finite differences of the height.
    #[test]
    fn periodic_edges_and_analytic_normals() {
        let f = |x: f64, y: f64| (TAU * (x + 2.0 * y) / 12.0).cos() * 0.2;
        let grid = grid_of(f, 12, 1.0, 5.0);
        let (lx, ly) = grid.period_m();
        for y in [0.0, 2.5, 11.9] {
            let (a, ga) = grid.sample(0.0, y);
            let (b, gb) = grid.sample(lx, y);
            let (c, gc) = grid.sample(lx - 1e-9, y);
            assert!((a - b).abs() < 1e-12 && (ga[0] - gb[0]).abs() < 1e-12);
            assert!((a - c).abs() < 1e-8 && (ga[0] - gc[0]).abs() < 1e-6);
        }
        let (_, g0) = grid.sample(3.0, 0.0);
        let (_, g1) = grid.sample(3.0, ly);
        assert!((g0[1] - g1[1]).abs() < 1e-12);
        let h = 1e-6;
        for (x, y) in [(0.3, 0.9), (5.5, 7.25), (11.99, 3.0)] {
            let (_, g) = grid.sample(x, y);
            let dx = (grid.sample(x + h, y).0 - grid.sample(x - h, y).0) / (2.0 * h);
            let dy = (grid.sample(x, y + h).0 - grid.sample(x, y - h).0) / (2.0 * h);
            assert!((g[0] - dx).abs() < 1e-7 && (g[1] - dy).abs() < 1e-7);
        }
        // Interpolating a smooth wave, the spline is close to it between the samples too.
        let (mid, _) = grid.sample(5.5, 3.5);
        assert!(
            (mid - f(5.5, 3.5)).abs() < 0.01 * 0.2 * 12.0,
            "{mid} vs {}",
            f(5.5, 3.5)
        );
    }

    /// The Hessian is the derivative of the gradient, with and without tension.
    #[test]
    fn analytic_hessian_matches_finite_differences() {
        let f = |x: f64, y: f64| 0.3 * (TAU * (x - 0.7 * y) / 9.0).sin();
        for tension in [0.0, 3.0] {
            let grid = grid_of(f, 18, 0.5, tension);
            let h = 1e-6;
            for (x, y) in [(0.3, 0.9), (4.1, 2.25), (8.7, 6.0)] {
                let jet = grid.sample_jet(x, y);
                let gx = |x: f64, y: f64| grid.sample_jet(x, y).gradient;
                let ddx = (gx(x + h, y)[0] - gx(x - h, y)[0]) / (2.0 * h);
                let dxy = (gx(x, y + h)[0] - gx(x, y - h)[0]) / (2.0 * h);
                let dyx = (gx(x + h, y)[1] - gx(x - h, y)[1]) / (2.0 * h);
                let ddy = (gx(x, y + h)[1] - gx(x, y - h)[1]) / (2.0 * h);
                let [xx, xy, yy] = jet.hessian;
                assert!((xx - ddx).abs() < 1e-6, "β2 {tension}: xx {xx} vs {ddx}");
                assert!((xy - dxy).abs() < 1e-6 && (xy - dyx).abs() < 1e-6);
                assert!((yy - ddy).abs() < 1e-6, "β2 {tension}: yy {yy} vs {ddy}");
            }
        }
    }

    /// The worst slope and Hessian errors of the spline through a plane wave of unit
    /// amplitude sampled `per_wavelength` times along x, relative to k and k².
    fn interpolation_errors(per_wavelength: usize, tension: f64) -> (f64, f64) {
        let n = per_wavelength * 3;
        let k = TAU / per_wavelength as f64;
        let grid = grid_of(|x, _| (k * x).sin(), n, 1.0, tension);
        let (mut slope, mut curvature) = (0.0f64, 0.0f64);
        for step in 0..(20 * n) {
            let x = step as f64 / 20.0;
            let jet = grid.sample_jet(x, 1.5);
            slope = slope.max((jet.gradient[0] - k * (k * x).cos()).abs() / k);
            curvature = curvature.max((jet.hessian[0] + k * k * (k * x).sin()).abs() / (k * k));
        }
        (slope, curvature)
    }

    /// Why the renderer uses β2 = 0 (docs/waves.md §7). The cubic spline meets Hall & Meyer's
    /// (1976) bounds, (kh)³/24 on the slope and 3(kh)²/8 on the curvature, relative to the
    /// wave's. With tension the interpolant converges to the wave only to first order: the
    /// slope error halves when h halves, and the curvature keeps an error of about a third
    /// of the wave's at any h. Measured at 16 points per wavelength: slope 4.9·10⁻⁴
    /// (β2 = 0) and 1.2·10⁻² (β2 = 1).
    #[test]
    fn the_cubic_spline_is_the_most_accurate_for_smooth_waves() {
        for per_wavelength in [8, 16, 32] {
            let kh = TAU / per_wavelength as f64;
            let (slope, curvature) = interpolation_errors(per_wavelength, 0.0);
            assert!(
                slope <= kh.powi(3) / 24.0,
                "{per_wavelength}: slope {slope}"
            );
            assert!(
                curvature <= 3.0 * kh * kh / 8.0,
                "{per_wavelength}: {curvature}"
            );
        }
        let (coarse, coarse_curvature) = interpolation_errors(16, 1.0);
        let (fine, fine_curvature) = interpolation_errors(32, 1.0);
        let (cubic, _) = interpolation_errors(16, 0.0);
        eprintln!(
            "at 16 points: slope error β2 = 0 {cubic:.2e}, β2 = 1 {coarse:.2e}; curvature \
             error β2 = 1 {coarse_curvature:.2} (16 points), {fine_curvature:.2} (32)"
        );
        // First order: halving h halves the error (to 10 %).
        assert!((coarse / fine - 2.0).abs() < 0.2, "{coarse} / {fine}");
        assert!(coarse > 10.0 * cubic);
        // The curvature's error does not shrink with h.
        assert!(coarse_curvature > 0.25 && fine_curvature > 0.25);
    }

    /// Far outside the tile, or not finite, a lookup wraps or gives NaN; it never panics.
    #[test]
    fn lookups_far_away_wrap_and_non_finite_ones_do_not_panic() {
        let f = |x: f64, y: f64| (TAU * (x + y) / 8.0).sin();
        let grid = grid_of(f, 8, 1.0, 0.0);
        let (near, _) = grid.sample(2.5, 3.25);
        let (far, _) = grid.sample(2.5 + 8.0 * 1e6, 3.25 - 8.0 * 3e5);
        assert!((near - far).abs() < 1e-6, "{near} vs {far}");
        for x in [f64::INFINITY, f64::NEG_INFINITY, f64::NAN, 1e300, -9.3e18] {
            let jet = grid.sample_jet(x, 1.0);
            assert!(
                jet.height.is_nan() || jet.height.abs() < 2.0,
                "{x}: {jet:?}"
            );
        }
    }

    #[test]
    fn bad_grids_are_refused() {
        assert_eq!(
            HeightGrid::interpolating(3, 8, 1.0, 0.0, &[0.0; 24]),
            Err(GridError::TooSmall(3, 8))
        );
        assert!(HeightGrid::interpolating(4, 4, 1.0, 0.0, &[0.0; 15]).is_err());
        assert!(HeightGrid::interpolating(4, 4, 0.0, 0.0, &[0.0; 16]).is_err());
        assert!(HeightGrid::interpolating(4, 4, 1.0, -1.0, &[0.0; 16]).is_err());
    }
}
