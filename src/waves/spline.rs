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
        for row in control.chunks_exact_mut(nx) {
            let solved = solve_cyclic(side, diagonal, row);
            row.copy_from_slice(&solved);
        }
        for i in 0..nx {
            let column: Vec<f64> = (0..ny).map(|j| control[j * nx + i]).collect();
            for (j, v) in solve_cyclic(side, diagonal, &column)
                .into_iter()
                .enumerate()
            {
                control[j * nx + i] = v;
            }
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
        let (gx, gy) = (x / self.spacing_m, y / self.spacing_m);
        let (cx, cy) = (gx.floor(), gy.floor());
        let (u, v) = (gx - cx, gy - cy);
        let (bu, du) = (basis(u, self.tension), basis_derivative(u, self.tension));
        let (bv, dv) = (basis(v, self.tension), basis_derivative(v, self.tension));
        let wrap =
            |c: f64, offset: i64, n: usize| (c as i64 + offset).rem_euclid(n as i64) as usize;
        let (mut h, mut hx, mut hy) = (0.0, 0.0, 0.0);
        for (b, oy) in (-1..=2).enumerate() {
            let row = wrap(cy, oy, self.ny) * self.nx;
            for (a, ox) in (-1..=2).enumerate() {
                let p = self.control[row + wrap(cx, ox, self.nx)];
                h += bu[a] * bv[b] * p;
                hx += du[a] * bv[b] * p;
                hy += bu[a] * dv[b] * p;
            }
        }
        (h, [hx / self.spacing_m, hy / self.spacing_m])
    }
}

/// Solves the cyclic tridiagonal system s·x_{i−1} + d·x_i + s·x_{i+1} = r_i (indices mod n) by
/// the Sherman–Morrison form of the Thomas algorithm.
fn solve_cyclic(side: f64, diagonal: f64, rhs: &[f64]) -> Vec<f64> {
    let n = rhs.len();
    // A = T + u vᵀ with T tridiagonal: corners moved into the rank-one term (γ = −d).
    let gamma = -diagonal;
    let mut main = vec![diagonal; n];
    main[0] = diagonal - gamma;
    main[n - 1] = diagonal - side * side / gamma;
    let thomas = |r: &[f64]| -> Vec<f64> {
        let mut c = vec![0.0; n];
        let mut d = vec![0.0; n];
        c[0] = side / main[0];
        d[0] = r[0] / main[0];
        for i in 1..n {
            let m = main[i] - side * c[i - 1];
            c[i] = side / m;
            d[i] = (r[i] - side * d[i - 1]) / m;
        }
        let mut x = d;
        for i in (0..n - 1).rev() {
            x[i] -= c[i] * x[i + 1];
        }
        x
    };
    let x = thomas(rhs);
    let mut u = vec![0.0; n];
    u[0] = gamma;
    u[n - 1] = side;
    let z = thomas(&u);
    let factor = (x[0] + side / gamma * x[n - 1]) / (1.0 + z[0] + side / gamma * z[n - 1]);
    x.iter().zip(&z).map(|(xi, zi)| xi - factor * zi).collect()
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
