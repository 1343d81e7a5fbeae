//! An in-place radix-2 fast Fourier transform of complex rows and square grids: what turns a
//! characteristic function into a density (`waves::slope_density`). Small and exact enough
//! for 64–256 points a side; not a general FFT library.

/// A complex number as (re, im).
pub type Complex = (f64, f64);

/// The discrete Fourier transform X_k = Σ_m x_m e^{−2πi k m/N} of `data`, in place; N must
/// be a power of two (asserted in debug builds; the callers build only such sizes).
pub fn fft(data: &mut [Complex]) {
    fft_with(data, &twiddles(data.len()));
}

/// e^{−2πi k/N} for k < N/2: each computed directly (not by recurrence), so the rounding is
/// one ulp whatever the size.
fn twiddles(n: usize) -> Vec<Complex> {
    (0..n / 2)
        .map(|k| {
            let (s, c) = (-2.0 * std::f64::consts::PI * k as f64 / n as f64).sin_cos();
            (c, s)
        })
        .collect()
}

fn fft_with(data: &mut [Complex], twiddles: &[Complex]) {
    let n = data.len();
    debug_assert!(n.is_power_of_two() && twiddles.len() == n / 2);
    // Bit-reversal permutation.
    let mut j = 0;
    for i in 1..n {
        let mut bit = n >> 1;
        while j & bit != 0 {
            j ^= bit;
            bit >>= 1;
        }
        j |= bit;
        if i < j {
            data.swap(i, j);
        }
    }
    let mut len = 2;
    while len <= n {
        let stride = n / len;
        for start in (0..n).step_by(len) {
            for k in 0..len / 2 {
                let (c, s) = twiddles[k * stride];
                let (a, b) = (data[start + k], data[start + k + len / 2]);
                let t = (b.0 * c - b.1 * s, b.0 * s + b.1 * c);
                data[start + k] = (a.0 + t.0, a.1 + t.1);
                data[start + k + len / 2] = (a.0 - t.0, a.1 - t.1);
            }
        }
        len <<= 1;
    }
}

/// The 2-D transform of a row-major `side` × `side` grid, in place: rows, then columns.
pub fn fft_2d(data: &mut [Complex], side: usize) {
    let twiddles = twiddles(side);
    for row in data.chunks_mut(side) {
        fft_with(row, &twiddles);
    }
    let mut column = vec![(0.0, 0.0); side];
    for x in 0..side {
        for (y, c) in column.iter_mut().enumerate() {
            *c = data[y * side + x];
        }
        fft_with(&mut column, &twiddles);
        for (y, c) in column.iter().enumerate() {
            data[y * side + x] = *c;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn direct(data: &[Complex]) -> Vec<Complex> {
        let n = data.len();
        (0..n)
            .map(|k| {
                data.iter().enumerate().fold((0.0, 0.0), |acc, (m, x)| {
                    let a = -2.0 * std::f64::consts::PI * (k * m) as f64 / n as f64;
                    let (s, c) = a.sin_cos();
                    (acc.0 + x.0 * c - x.1 * s, acc.1 + x.0 * s + x.1 * c)
                })
            })
            .collect()
    }

    #[test]
    fn fft_matches_the_direct_sum() {
        for n in [1, 2, 8, 64] {
            let data: Vec<Complex> = (0..n)
                .map(|i| ((i as f64 * 0.7).sin(), (i as f64 * 1.3).cos() - 0.2))
                .collect();
            let mut fast = data.clone();
            fft(&mut fast);
            for (a, b) in fast.iter().zip(direct(&data)) {
                assert!((a.0 - b.0).abs() < 1e-10 && (a.1 - b.1).abs() < 1e-10);
            }
        }
    }

    #[test]
    fn fft_2d_is_rows_then_columns_of_a_separable_grid() {
        let side = 8;
        let row: Vec<Complex> = (0..side)
            .map(|i| ((i as f64).cos(), 0.3 * i as f64))
            .collect();
        let column: Vec<Complex> = (0..side).map(|i| (1.0 / (1.0 + i as f64), 0.0)).collect();
        let mut grid: Vec<Complex> = (0..side * side)
            .map(|i| {
                let (a, b) = (column[i / side], row[i % side]);
                (a.0 * b.0 - a.1 * b.1, a.0 * b.1 + a.1 * b.0)
            })
            .collect();
        fft_2d(&mut grid, side);
        let (fr, fc) = (direct(&row), direct(&column));
        for (i, g) in grid.iter().enumerate() {
            let (a, b) = (fc[i / side], fr[i % side]);
            let expected = (a.0 * b.0 - a.1 * b.1, a.0 * b.1 + a.1 * b.0);
            assert!((g.0 - expected.0).abs() < 1e-9 && (g.1 - expected.1).abs() < 1e-9);
        }
    }
}
