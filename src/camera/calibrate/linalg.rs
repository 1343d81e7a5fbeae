//! The small dense linear algebra the calibration needs, written out rather than pulled in
//! (ecosystem.md §10 vets nalgebra for this, but the needs are two routines and a few
//! dozen lines): eigenvectors of a symmetric matrix by cyclic Jacobi rotations, and a
//! linear solve by Gaussian elimination with partial pivoting.
//!
//! Jacobi's method (Golub & Van Loan, *Matrix Computations*, 4th ed., §8.5) is slow for big
//! matrices but exact to rounding for the 4×4 to 12×12 ones here, and it has no thin-SVD
//! trap (ecosystem.md §10): every eigenvector, the null vector included, comes back. The DLT's
//! null vector is the eigenvector of AᵀA with the smallest eigenvalue; forming AᵀA squares
//! the condition number, which Hartley normalisation keeps small, and the Levenberg–Marquardt
//! refinement removes what remains of the error.

/// A dense row-major square matrix of side `n`.
#[derive(Clone, Debug, PartialEq)]
pub struct Square {
    pub n: usize,
    pub a: Vec<f64>,
}

impl Square {
    pub fn zeros(n: usize) -> Square {
        Square {
            n,
            a: vec![0.0; n * n],
        }
    }

    pub fn at(&self, i: usize, j: usize) -> f64 {
        self.a[i * self.n + j]
    }

    pub fn at_mut(&mut self, i: usize, j: usize) -> &mut f64 {
        &mut self.a[i * self.n + j]
    }

    /// AᵀA of a row-major matrix with `n` columns, given by its rows.
    pub fn gram<'r>(n: usize, rows: impl IntoIterator<Item = &'r [f64]>) -> Square {
        let mut g = Square::zeros(n);
        for row in rows {
            for i in 0..n {
                for j in i..n {
                    g.a[i * n + j] += row[i] * row[j];
                }
            }
        }
        for i in 0..n {
            for j in 0..i {
                g.a[i * n + j] = g.a[j * n + i];
            }
        }
        g
    }
}

/// Eigenvalues (ascending) and unit eigenvectors (`vectors[k]` belongs to `values[k]`) of a
/// symmetric matrix.
pub fn symmetric_eigen(m: &Square) -> (Vec<f64>, Vec<Vec<f64>>) {
    let n = m.n;
    let mut a = m.clone();
    let mut v = Square::zeros(n);
    for i in 0..n {
        *v.at_mut(i, i) = 1.0;
    }
    let norm: f64 = a.a.iter().map(|x| x * x).sum::<f64>().sqrt();
    for _sweep in 0..100 {
        let off: f64 = (0..n)
            .flat_map(|i| (0..n).filter(move |&j| j != i).map(move |j| (i, j)))
            .map(|(i, j)| a.at(i, j).powi(2))
            .sum::<f64>()
            .sqrt();
        if off <= 1e-300 || off <= 1e-17 * norm {
            break;
        }
        for p in 0..n {
            for q in p + 1..n {
                let apq = a.at(p, q);
                if apq == 0.0 {
                    continue;
                }
                // The rotation that zeroes a_pq (Golub & Van Loan Algorithm 8.5.1).
                let theta = (a.at(q, q) - a.at(p, p)) / (2.0 * apq);
                let t = theta.signum() / (theta.abs() + (theta * theta + 1.0).sqrt());
                let t = if theta == 0.0 { 1.0 } else { t };
                let c = 1.0 / (t * t + 1.0).sqrt();
                let s = t * c;
                for k in 0..n {
                    let (akp, akq) = (a.at(k, p), a.at(k, q));
                    *a.at_mut(k, p) = c * akp - s * akq;
                    *a.at_mut(k, q) = s * akp + c * akq;
                }
                for k in 0..n {
                    let (apk, aqk) = (a.at(p, k), a.at(q, k));
                    *a.at_mut(p, k) = c * apk - s * aqk;
                    *a.at_mut(q, k) = s * apk + c * aqk;
                }
                for k in 0..n {
                    let (vkp, vkq) = (v.at(k, p), v.at(k, q));
                    *v.at_mut(k, p) = c * vkp - s * vkq;
                    *v.at_mut(k, q) = s * vkp + c * vkq;
                }
            }
        }
    }
    let mut order: Vec<usize> = (0..n).collect();
    order.sort_by(|&i, &j| a.at(i, i).total_cmp(&a.at(j, j)));
    let values = order.iter().map(|&i| a.at(i, i)).collect();
    let vectors = order
        .iter()
        .map(|&j| (0..n).map(|k| v.at(k, j)).collect())
        .collect();
    (values, vectors)
}

/// Solves `m x = b` by Gaussian elimination with partial pivoting; `None` when a pivot
/// vanishes (relative to the matrix's largest entry).
pub fn solve(m: &Square, b: &[f64]) -> Option<Vec<f64>> {
    let n = m.n;
    let mut a = m.a.clone();
    let mut x = b.to_vec();
    let scale = a.iter().fold(0.0f64, |s, v| s.max(v.abs()));
    if !(scale > 0.0 && scale.is_finite()) {
        return None;
    }
    for col in 0..n {
        let pivot =
            (col..n).max_by(|&i, &j| a[i * n + col].abs().total_cmp(&a[j * n + col].abs()))?;
        if a[pivot * n + col].abs() <= 1e-14 * scale {
            return None;
        }
        if pivot != col {
            for k in 0..n {
                a.swap(pivot * n + k, col * n + k);
            }
            x.swap(pivot, col);
        }
        for row in col + 1..n {
            let f = a[row * n + col] / a[col * n + col];
            if f != 0.0 {
                for k in col..n {
                    a[row * n + k] -= f * a[col * n + k];
                }
                x[row] -= f * x[col];
            }
        }
    }
    for row in (0..n).rev() {
        let mut s = x[row];
        for k in row + 1..n {
            s -= a[row * n + k] * x[k];
        }
        x[row] = s / a[row * n + row];
    }
    x.iter().all(|v| v.is_finite()).then_some(x)
}

/// The inverse of a symmetric positive-definite matrix (column by column), for the
/// covariance of the estimate.
pub fn inverse(m: &Square) -> Option<Square> {
    let n = m.n;
    let mut inv = Square::zeros(n);
    for j in 0..n {
        let mut e = vec![0.0; n];
        e[j] = 1.0;
        let col = solve(m, &e)?;
        for (i, v) in col.into_iter().enumerate() {
            *inv.at_mut(i, j) = v;
        }
    }
    Some(inv)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn eigenvectors_reproduce_the_matrix() {
        let rows: Vec<Vec<f64>> = (0..7)
            .map(|i| {
                (0..5)
                    .map(|j| (((i * 5 + j) as f64 * 12.9898).sin() * 43758.5453).fract())
                    .collect()
            })
            .collect();
        let g = Square::gram(5, rows.iter().map(|r| r.as_slice()));
        let (values, vectors) = symmetric_eigen(&g);
        assert!(values.windows(2).all(|w| w[0] <= w[1]));
        for (lambda, v) in values.iter().zip(&vectors) {
            for i in 0..5 {
                let gv: f64 = (0..5).map(|j| g.at(i, j) * v[j]).sum();
                assert!(
                    (gv - lambda * v[i]).abs() < 1e-12,
                    "{gv} vs {}",
                    lambda * v[i]
                );
            }
            let norm: f64 = v.iter().map(|x| x * x).sum();
            assert!((norm - 1.0).abs() < 1e-12);
        }
    }

    #[test]
    fn the_null_vector_of_a_wide_system_is_found() {
        // 8 equations in 9 unknowns (the 4-point homography's shape, the thin-SVD trap):
        // AᵀA is 9×9 and its smallest eigenvector is the null vector.
        let truth = [0.3, -0.1, 0.5, 0.2, 0.9, -0.4, 0.1, 0.05, 1.0];
        let mut rows = Vec::new();
        for i in 0..8 {
            // Pseudo-random entries (a sinusoid's rows would span only two dimensions).
            let mut r: Vec<f64> = (0..9)
                .map(|j| (((i * 9 + j) as f64 * 12.9898).sin() * 43758.5453).fract())
                .collect();
            // Make r orthogonal to the truth.
            let dot: f64 = r.iter().zip(&truth).map(|(a, b)| a * b).sum();
            let tt: f64 = truth.iter().map(|t| t * t).sum();
            for (x, t) in r.iter_mut().zip(&truth) {
                *x -= dot / tt * t;
            }
            rows.push(r);
        }
        let (values, vectors) =
            symmetric_eigen(&Square::gram(9, rows.iter().map(|r| r.as_slice())));
        assert!(values[0].abs() < 1e-12);
        let v = &vectors[0];
        let scale = truth[8] / v[8];
        for (a, b) in v.iter().zip(&truth) {
            assert!((a * scale - b).abs() < 1e-9);
        }
    }

    #[test]
    fn solve_inverts_and_refuses_singular() {
        let m = Square {
            n: 3,
            a: vec![0.0, 2.0, 1.0, 1.0, 1.0, 0.0, 3.0, 0.0, 1.0],
        };
        let x = solve(&m, &[5.0, 3.0, 6.0]).unwrap();
        for (i, want) in [5.0, 3.0, 6.0].iter().enumerate() {
            let got: f64 = (0..3).map(|j| m.at(i, j) * x[j]).sum();
            assert!((got - want).abs() < 1e-12);
        }
        let singular = Square {
            n: 2,
            a: vec![1.0, 2.0, 2.0, 4.0],
        };
        assert!(solve(&singular, &[1.0, 2.0]).is_none());
    }
}
