//! Standard errors from batch means. Every output of the solver is a ratio of two sums over
//! photons (a radiance or flux over E_d(0⁻), which itself grows with internal reflection), so
//! each is estimated as a ratio of totals r = ΣX_j/ΣY_j over batches j, and its standard error
//! comes from the spread of the batch residuals X_j − r·Y_j (the delta method for a ratio
//! estimator). Batches are independent because each has its own random stream, and with
//! thousands of photons per batch their sums are close to normal, so ±3σ means what it says.

/// A Monte Carlo estimate with its standard error (one σ).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Estimate {
    pub value: f64,
    pub std_error: f64,
}

impl Estimate {
    /// |value − expected| in units of σ (∞ if σ = 0 and they differ).
    pub fn sigmas_from(&self, expected: f64) -> f64 {
        let deviation = (self.value - expected).abs();
        if deviation == 0.0 {
            0.0
        } else {
            deviation / self.std_error
        }
    }

    /// σ/|value| (0 for an exact zero).
    pub fn relative_error(&self) -> f64 {
        if self.value == 0.0 {
            0.0
        } else {
            self.std_error / self.value.abs()
        }
    }
}

impl std::fmt::Display for Estimate {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{:.6e} ± {:.2e}", self.value, self.std_error)
    }
}

/// The ratio estimate ΣX/ΣY over batches, with its batch-means standard error. Needs at
/// least two batches; the sums are taken in batch order, so the result is reproducible.
pub(crate) fn ratio_estimate(numerators: &[f64], denominators: &[f64]) -> Estimate {
    debug_assert_eq!(numerators.len(), denominators.len());
    let batches = numerators.len();
    let total_numerator: f64 = numerators.iter().sum();
    let total_denominator: f64 = denominators.iter().sum();
    if batches < 2 || total_denominator == 0.0 {
        return Estimate {
            value: if total_denominator == 0.0 {
                0.0
            } else {
                total_numerator / total_denominator
            },
            std_error: f64::INFINITY,
        };
    }
    let ratio = total_numerator / total_denominator;
    let residual_square_sum: f64 = numerators
        .iter()
        .zip(denominators)
        .map(|(x, y)| {
            let residual = x - ratio * y;
            residual * residual
        })
        .sum();
    let n = batches as f64;
    let mean_denominator = total_denominator / n;
    let variance_of_mean_residual = residual_square_sum / (n * (n - 1.0));
    Estimate {
        value: ratio,
        std_error: variance_of_mean_residual.sqrt() / mean_denominator,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn with_equal_denominators_it_is_the_standard_error_of_the_mean() {
        let x = [1.0, 2.0, 3.0, 4.0];
        let y = [1.0; 4];
        let e = ratio_estimate(&x, &y);
        assert_eq!(e.value, 2.5);
        // Sample standard deviation √(5/3), over √4.
        assert!((e.std_error - (5.0f64 / 3.0).sqrt() / 2.0).abs() < 1e-15);
    }

    #[test]
    fn an_exact_ratio_has_no_error() {
        let y = [3.0, 5.0, 7.0];
        let x: Vec<f64> = y.iter().map(|v| 0.25 * v).collect();
        let e = ratio_estimate(&x, &y);
        assert_eq!(e.value, 0.25);
        assert_eq!(e.std_error, 0.0);
        assert_eq!(e.sigmas_from(0.25), 0.0);
    }
}
