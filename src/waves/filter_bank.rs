//! The wave components laid out for the per-sample filtered slope of a rendered frame: the
//! same sum as `footprint::filtered_slope`, with everything that does not depend on the
//! sample computed once, in structure-of-arrays lanes of four components with a branch-free
//! fast sin_cos and footprint weight (so that a build for a wider target can vectorise the
//! lane loop), sorted from the longest wave down, so the sum stops at the first lane the
//! pixel cannot resolve and adds the rest's slope variance from a suffix sum.
//! docs/performance.md gives what 16 components cost a frame.

use super::footprint::harmonic_mean_square_slopes;
use super::footprint::{FilteredSlope, SlopeVariances, UNRESOLVED_RATIO, smooth_ramp};
use super::stokes::StokesWave;
use glam::DVec2;
use std::f64::consts::FRAC_PI_2;

const LANES: usize = 4;

/// Four components, one per lane; unused lanes have zero amplitude and zero wavelength.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
struct Lane {
    kx: [f64; LANES],
    ky: [f64; LANES],
    angular_frequency: [f64; LANES],
    phase_rad: [f64; LANES],
    /// −n·a_n for harmonics n = 1, 2, 3: ∇(a_n cos nθ) = k·(−n a_n sin nθ).
    slope_factors: [[f64; LANES]; 3],
    /// λ/n of each harmonic.
    wavelengths_m: [[f64; LANES]; 3],
    /// (n k a_n)²/2 of each harmonic.
    variances: [[f64; LANES]; 3],
    /// Harmonics with any amplitude in the lane: 1 for linear waves, up to 3.
    harmonics: usize,
}

/// Components sorted by wavelength, longest first, with their precomputed constants.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct FilterBank {
    lanes: Vec<Lane>,
    /// The longest wavelength in each lane (its first).
    lane_longest_m: Vec<f64>,
    /// `unresolved_from[i]`: the total slope variance of lanes i.. (one more entry).
    unresolved_from: Vec<f64>,
}

impl FilterBank {
    pub fn new(waves: &[StokesWave]) -> FilterBank {
        let mut sorted: Vec<&StokesWave> = waves.iter().collect();
        // Stable, so equal wavelengths keep their order: the sum is the same on every run.
        sorted.sort_by(|a, b| b.wavelength_m().total_cmp(&a.wavelength_m()));
        let mut lanes = Vec::new();
        let mut lane_longest_m = Vec::new();
        for chunk in sorted.chunks(LANES) {
            let mut lane = Lane::default();
            for (j, w) in chunk.iter().enumerate() {
                let [a1, a2, a3] = w.harmonics();
                lane.kx[j] = w.wave_vector().x;
                lane.ky[j] = w.wave_vector().y;
                lane.angular_frequency[j] = w.angular_frequency();
                lane.phase_rad[j] = w.phase_rad();
                let factors = [-a1, -2.0 * a2, -3.0 * a3];
                let variances = harmonic_mean_square_slopes(w);
                let order = if a3 != 0.0 {
                    3
                } else if a2 != 0.0 {
                    2
                } else {
                    1
                };
                lane.harmonics = lane.harmonics.max(order);
                for n in 0..3 {
                    lane.slope_factors[n][j] = factors[n];
                    lane.wavelengths_m[n][j] = w.wavelength_m() / (n + 1) as f64;
                    lane.variances[n][j] = variances[n];
                }
            }
            lanes.push(lane);
            lane_longest_m.push(chunk[0].wavelength_m());
        }
        let mut unresolved_from = vec![0.0; lanes.len() + 1];
        for i in (0..lanes.len()).rev() {
            let lane_total: f64 = lanes[i].variances.iter().flatten().sum();
            unresolved_from[i] = unresolved_from[i + 1] + lane_total;
        }
        FilterBank {
            lanes,
            lane_longest_m,
            unresolved_from,
        }
    }

    pub fn is_empty(&self) -> bool {
        self.lanes.is_empty()
    }

    /// `footprint::filtered_slope` of the same components (to rounding: the sum runs in
    /// another order, and sin/cos are the fast ones).
    pub fn filtered_slope(&self, footprint_m: f64, position: DVec2, time_s: f64) -> FilteredSlope {
        let (slope, _) = self.filtered_sum::<false>(footprint_m, position, time_s);
        slope
    }

    /// The filtered slope and its derivative in space at the same footprint: the jet from
    /// which `water_surface::wave_jets` extrapolates the slope to the samples of one pixel.
    pub fn filtered_jet(&self, footprint_m: f64, position: DVec2, time_s: f64) -> FilteredJet {
        let (slope, hessian) = self.filtered_sum::<true>(footprint_m, position, time_s);
        FilteredJet { slope, hessian }
    }

    /// The one lane loop behind both: with `CURVATURE`, also Σ w ∇∇η_n, where harmonic n's
    /// height a_n cos nθ has the Hessian −n² a_n cos(nθ) k kᵀ.
    #[inline(always)]
    fn filtered_sum<const CURVATURE: bool>(
        &self,
        footprint_m: f64,
        position: DVec2,
        time_s: f64,
    ) -> (FilteredSlope, SymmetricHessian) {
        let mut gradient = DVec2::ZERO;
        let mut hessian = SymmetricHessian::default();
        let mut variances = SlopeVariances::default();
        let point_sample = footprint_m <= 0.0;
        if !(footprint_m.is_finite() || point_sample) {
            variances.unresolved = self.unresolved_from[0];
            let slope = FilteredSlope {
                gradient,
                variances,
            };
            return (slope, hessian);
        }
        let inverse_footprint = if point_sample { 0.0 } else { 1.0 / footprint_m };
        for (i, lane) in self.lanes.iter().enumerate() {
            // Harmonics and later lanes are shorter than a lane's first wave: once it is
            // unresolved, so is everything from here on.
            if !point_sample && self.lane_longest_m[i] <= UNRESOLVED_RATIO * footprint_m {
                variances.unresolved += self.unresolved_from[i];
                break;
            }
            let mut along = [0.0; LANES];
            let mut curvature = [0.0; LANES];
            let mut resolved = [0.0; LANES];
            let mut unresolved = [0.0; LANES];
            for j in 0..LANES {
                let theta = lane.kx[j] * position.x + lane.ky[j] * position.y
                    - lane.angular_frequency[j] * time_s
                    + lane.phase_rad[j];
                let (sin, cos) = sin_cos_lane(theta);
                let sines = [sin, 2.0 * sin * cos, sin * (3.0 - 4.0 * sin * sin)];
                let cosines = [cos, 1.0 - 2.0 * sin * sin, cos * (1.0 - 4.0 * sin * sin)];
                for n in 0..lane.harmonics {
                    let w = if point_sample {
                        1.0
                    } else {
                        smooth_ramp(lane.wavelengths_m[n][j] * inverse_footprint)
                    };
                    let variance = lane.variances[n][j];
                    along[j] += w * lane.slope_factors[n][j] * sines[n];
                    if CURVATURE {
                        // −n² a_n = n · (−n a_n).
                        curvature[j] += w * (n + 1) as f64 * lane.slope_factors[n][j] * cosines[n];
                    }
                    resolved[j] += w * w * variance;
                    unresolved[j] += (1.0 - w * w) * variance;
                }
            }
            for j in 0..LANES {
                gradient += DVec2::new(lane.kx[j], lane.ky[j]) * along[j];
                if CURVATURE {
                    hessian.xx += lane.kx[j] * lane.kx[j] * curvature[j];
                    hessian.xy += lane.kx[j] * lane.ky[j] * curvature[j];
                    hessian.yy += lane.ky[j] * lane.ky[j] * curvature[j];
                }
                variances.resolved += resolved[j];
                variances.unresolved += unresolved[j];
            }
        }
        let slope = FilteredSlope {
            gradient,
            variances,
        };
        (slope, hessian)
    }
}

/// The symmetric matrix of second derivatives of the filtered height [m⁻¹]: the gradient of
/// the filtered slope.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct SymmetricHessian {
    pub xx: f64,
    pub xy: f64,
    pub yy: f64,
}

impl SymmetricHessian {
    /// The change of the slope over the step `d`.
    pub fn times(&self, d: DVec2) -> DVec2 {
        DVec2::new(self.xx * d.x + self.xy * d.y, self.xy * d.x + self.yy * d.y)
    }
}

/// The filtered slope at a point and its Hessian, both at one footprint.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FilteredJet {
    pub slope: FilteredSlope,
    pub hessian: SymmetricHessian,
}

/// (sin θ, cos θ): reduction by quarter turns in f64 (π/2 in two parts; the product with
/// the full-precision part rounds, so a georeferenced phase k·x ~ 6.5·10⁶ rad keeps about
/// 5·10⁻¹⁰ rad), then Taylor polynomials on [−π/4, π/4] (errors ≤ 3·10⁻⁹,
/// far below what a shading normal needs), and the quadrant applied without branches (it is
/// random from one wave to the next).
#[inline(always)]
fn sin_cos_lane(theta: f64) -> (f64, f64) {
    const HI: f64 = FRAC_PI_2;
    const LO: f64 = 6.123_233_995_736_766e-17;
    // Round to nearest by the 1.5·2⁵² trick: `f64::round` is a library call without SSE4.1,
    // this is two additions (|θ| < 2⁵⁰ rad, far beyond any site).
    const ROUNDER: f64 = 6_755_399_441_055_744.0;
    let quarter = (theta * (1.0 / FRAC_PI_2) + ROUNDER) - ROUNDER;
    let r = (theta - quarter * HI) - quarter * LO;
    let r2 = r * r;
    let s = r
        * (1.0
            + r2 * (-1.0 / 6.0
                + r2 * (1.0 / 120.0 + r2 * (-1.0 / 5040.0 + r2 * (1.0 / 362_880.0)))));
    let c = 1.0
        + r2 * (-0.5
            + r2 * (1.0 / 24.0
                + r2 * (-1.0 / 720.0 + r2 * (1.0 / 40_320.0 + r2 * (-1.0 / 3_628_800.0)))));
    // Quadrant q: odd swaps sin and cos; sin's sign is bit 1 of q, cos's bit 1 of q + 1.
    let q = quarter as i64;
    let odd = (q & 1) as f64;
    let (s, c) = (s + odd * (c - s), c + odd * (s - c));
    let sign_s = 1.0 - ((q & 2) as f64);
    let sign_c = 1.0 - (((q + 1) & 2) as f64);
    (s * sign_s, c * sign_c)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::waves::footprint::filtered_slope;
    use crate::waves::spectrum::{SpectrumKind, WindSpec, wind_waves};
    use crate::waves::stokes::StokesWaveSpec;

    #[test]
    fn the_lane_sin_cos_agrees_with_the_standard_library() {
        let mut worst = 0.0f64;
        for base in [0.0, 1.0e3, 6.48e6, -5.12e5] {
            for i in 0..20_000 {
                let theta = base + (i as f64 - 10_000.0) * 0.001_234_567;
                let (s, c) = sin_cos_lane(theta);
                let (s0, c0) = theta.sin_cos();
                worst = worst.max((s - s0).abs()).max((c - c0).abs());
            }
        }
        assert!(worst < 5e-9, "worst error {worst}");
    }

    #[test]
    fn agrees_with_the_reference_sum_at_every_footprint() {
        let mut waves = wind_waves(
            &WindSpec {
                speed_m_s: 7.0,
                direction_deg: 200.0,
                seed: 4,
                spectrum: SpectrumKind::PiersonMoskowitz,
                fetch_m: None,
                components: 23,
            },
            15.0,
        )
        .unwrap()
        .components;
        for (amplitude_m, wavelength_m, order) in [(0.2, 11.0, 3), (0.05, 3.0, 2)] {
            let spec = StokesWaveSpec {
                amplitude_m,
                wavelength_m,
                direction_deg: 75.0,
                phase_deg: 30.0,
                order,
            };
            waves.push(StokesWave::new(&spec, 15.0).unwrap().0);
        }
        let bank = FilterBank::new(&waves);
        for footprint in [0.0, 0.01, 0.3, 1.0, 2.5, 7.0, 20.0, 1e4, f64::INFINITY] {
            for k in 0..50 {
                let p = DVec2::new(512_000.0 + 13.7 * k as f64, 6_480_000.0 - 5.1 * k as f64);
                let (fast, reference) = (
                    bank.filtered_slope(footprint, p, 3.25),
                    filtered_slope(&waves, footprint, p, 3.25),
                );
                assert!(
                    (fast.gradient - reference.gradient).length() < 1e-8,
                    "L = {footprint}: {fast:?} vs {reference:?}"
                );
                let total = reference.variances.total();
                let close = |a: f64, b: f64| (a - b).abs() < 1e-12 * (1.0 + total);
                assert!(close(fast.variances.resolved, reference.variances.resolved));
                assert!(close(
                    fast.variances.unresolved,
                    reference.variances.unresolved
                ));
            }
        }
    }

    #[test]
    fn the_jet_is_the_slope_and_the_derivative_of_the_slope_at_fixed_footprint() {
        let mut waves = wind_waves(
            &WindSpec {
                speed_m_s: 6.0,
                direction_deg: 120.0,
                seed: 9,
                spectrum: SpectrumKind::Jonswap { gamma: 3.3 },
                fetch_m: Some(20_000.0),
                components: 16,
            },
            f64::INFINITY,
        )
        .unwrap()
        .components;
        let spec = StokesWaveSpec {
            amplitude_m: 0.3,
            wavelength_m: 14.0,
            direction_deg: 40.0,
            phase_deg: 10.0,
            order: 3,
        };
        waves.push(StokesWave::new(&spec, f64::INFINITY).unwrap().0);
        let bank = FilterBank::new(&waves);
        let h = 1e-4;
        for footprint in [0.0, 0.05, 0.4, 1.5] {
            for k in 0..40 {
                let p = DVec2::new(431_000.0 + 7.3 * k as f64, 6_100_000.0 + 3.1 * k as f64);
                let jet = bank.filtered_jet(footprint, p, 1.5);
                assert_eq!(jet.slope, bank.filtered_slope(footprint, p, 1.5));
                let dx = (bank
                    .filtered_slope(footprint, p + DVec2::X * h, 1.5)
                    .gradient
                    - bank
                        .filtered_slope(footprint, p - DVec2::X * h, 1.5)
                        .gradient)
                    / (2.0 * h);
                let dy = (bank
                    .filtered_slope(footprint, p + DVec2::Y * h, 1.5)
                    .gradient
                    - bank
                        .filtered_slope(footprint, p - DVec2::Y * h, 1.5)
                        .gradient)
                    / (2.0 * h);
                let scale = 1.0 + dx.length() + dy.length();
                let close = |a: f64, b: f64| (a - b).abs() < 1e-4 * scale;
                assert!(
                    close(jet.hessian.xx, dx.x),
                    "L = {footprint}: {jet:?} vs {dx}"
                );
                assert!(close(jet.hessian.xy, dx.y) && close(jet.hessian.xy, dy.x));
                assert!(
                    close(jet.hessian.yy, dy.y),
                    "L = {footprint}: {jet:?} vs {dy}"
                );
            }
        }
    }

    /// The first-order expansion from a jet reaches a point δ away within the Taylor
    /// remainder of each harmonic's slope: |sin(θ + ε) − sin θ − ε cos θ| ≤ ε²/2 with
    /// ε = n k·δ, times the harmonic's weighted slope amplitude w n k a_n.
    #[test]
    fn the_jet_extrapolates_within_the_taylor_remainder() {
        use crate::waves::footprint::resolved_weight;
        let waves = wind_waves(
            &WindSpec {
                speed_m_s: 8.0,
                direction_deg: 250.0,
                seed: 3,
                spectrum: SpectrumKind::PiersonMoskowitz,
                fetch_m: None,
                components: 16,
            },
            f64::INFINITY,
        )
        .unwrap()
        .components;
        let bank = FilterBank::new(&waves);
        let mut largest_share = 0.0f64;
        for footprint in [0.02, 0.1, 0.5, 2.0] {
            for k in 0..200 {
                let p = DVec2::new(500_000.0 + 1.37 * k as f64, 6_200_000.0 + 0.71 * k as f64);
                // Up to half a footprint in any direction: a sample's distance from its
                // pixel's centre.
                let angle = 0.7 * k as f64;
                let step = 0.5 * footprint * (k % 7) as f64 / 6.0;
                let delta = DVec2::new(angle.cos(), angle.sin()) * step;
                let jet = bank.filtered_jet(footprint, p, 0.75);
                let extrapolated = jet.slope.gradient + jet.hessian.times(delta);
                let exact = bank.filtered_slope(footprint, p + delta, 0.75).gradient;
                let remainder: f64 = waves
                    .iter()
                    .map(|w| {
                        let kd = w.wave_vector().dot(delta).abs();
                        let k = w.wave_vector().length();
                        w.harmonics()
                            .iter()
                            .enumerate()
                            .map(|(n, a)| {
                                let n = (n + 1) as f64;
                                let weight = resolved_weight(w.wavelength_m() / n, footprint);
                                weight * n * k * a.abs() * 0.5 * (n * kd).powi(2)
                            })
                            .sum::<f64>()
                    })
                    .sum();
                let error = (extrapolated - exact).length();
                assert!(
                    error <= remainder + 1e-9,
                    "L = {footprint}, δ = {delta}: error {error} > remainder {remainder}"
                );
                if jet.slope.gradient.length() > 0.0 {
                    largest_share = largest_share.max(error / jet.slope.gradient.length());
                }
            }
        }
        assert!(
            largest_share > 0.0,
            "the test must exercise a nonzero extrapolation"
        );
    }
}
