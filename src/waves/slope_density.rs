//! The density of the slopes a pixel does not resolve of a few explicit waves: not Gaussian.
//!
//! Over a footprint much larger than its wavelength, a component's phase is uniform, so its
//! slope there is r sin φ along its direction k̂, φ uniform: the arcsine law, bounded by ±r.
//! The slopes of several unresolved components add, independent (their wave vectors differ),
//! so the pixel's slope density is the convolution of their arcsine laws — bounded by Σ r,
//! far from the Gaussian of the same variance for a few components: the Gaussian's tails
//! reach slopes no facet has, which under a low sun drew a broad glitter column where the
//! resolved waves show a thin one (issue #18). The glint lobe takes this density instead
//! (docs/waves.md §5).
//!
//! The characteristic function of the sum is exact and simple, Π_i J₀(r_i t·k̂_i) (J₀ the
//! arcsine law's), so the density is tabulated per frame by an inverse FFT of it, on a grid
//! per footprint node (the residual amplitudes depend on the footprint only, never on
//! position or time). The glint adds a Gaussian of its own (the sun disk's slopes, the wind's
//! Cox–Munk roughness, the spread of the resolved slopes over the sample's share of the
//! footprint) of mean-square slope s² that varies per sample; each node is tabulated already
//! convolved with Gaussians of s² = s₀², 4s₀², 16s₀², … and the sample reads the two that
//! bracket its own. Once s² exceeds four times the explicit part's variance the sum is
//! Gaussian to within the central limit's few per cent and the lobe stays the Beckmann one.
//!
//! Approximations, stated:
//! * a Stokes component's harmonics are phase-locked, not independent: its unresolved slope
//!   is taken as one arcsine law with the harmonics' variance Σₙ (1 − wₙ²)(n k aₙ)²/2; the
//!   second harmonic's slope is k a of the first's (≤ 0.3), so the bound is that close;
//! * a partly resolved harmonic (the footprint filter's ramp, 4L–8L) leaves (1 − w²) of its
//!   variance, taken as an arcsine of that variance;
//! * the table's own smoothing s₀² (1.5 grid steps, the grid 128 points across the support)
//!   blurs the density by about 1 % of its width, where the sample's Gaussian is narrower;
//! * slopes are in the site's axes and added to the resolved slope, to first order in it.

use super::footprint::{harmonic_mean_square_slopes, resolved_weight};
use super::stokes::StokesWave;
use crate::numeric::bessel::bessel_j0;
use crate::numeric::fft::{Complex, fft_2d};
use glam::DVec2;
use rayon::prelude::*;
use std::f64::consts::PI;

/// Footprint nodes per octave.
const NODES_PER_OCTAVE: f64 = 4.0;
/// Grid points along each axis of a table.
const SIDE: usize = 128;
/// The table's own Gaussian, in grid steps (standard deviation per axis): the characteristic
/// function is e^{−(1.5π)²/2} = 1.5 % of its peak at the grid's Nyquist frequency, so the
/// truncated transform barely rings.
const OWN_SMOOTHING_STEPS: f64 = 1.5;
/// Standard deviations of the widest Gaussian kept inside a grid's half-width.
const GAUSSIAN_REACH: f64 = 5.0;
/// The explicit part's density is taken as Gaussian once the sample's own Gaussian has this
/// many times its variance.
const GAUSSIAN_REGIME: f64 = 4.0;
/// At most this many blur levels per node.
const MAX_LEVELS: usize = 10;

/// One unresolved component's share at a footprint: its residual amplitude r and direction.
#[derive(Clone, Copy, Debug)]
struct Residual {
    amplitude: f64,
    direction: DVec2,
}

/// A table of the density of slopes z = (z_x, z_y): p(z) on a square grid.
#[derive(Clone, Debug)]
struct DensityGrid {
    /// The Gaussian the table is convolved with (mean-square slope, z_x² + z_y²).
    blur_variance: f64,
    /// Grid step [slope]; point m along an axis is at (m − SIDE/2)·step.
    step: f64,
    values: Vec<f32>,
}

impl DensityGrid {
    fn new(residuals: &[Residual], support: f64, blur_variance: f64) -> DensityGrid {
        let sigma_axis = (blur_variance / 2.0).sqrt();
        let half_width = support + GAUSSIAN_REACH * sigma_axis;
        let step = 2.0 * half_width / SIDE as f64;
        // φ(t) = Π J₀(r t·k̂) e^{−s² |t|²/4}, at t_k = 2π k′/(SIDE·step), k′ the signed
        // index; the (−1)^k puts x = 0 at the grid's centre (m = SIDE/2), and the forward
        // transform's e^{−i t·x} is the inverse of the characteristic function's e^{+i t·x}.
        let dt = 2.0 * PI / (SIDE as f64 * step);
        let signed = |k: usize| {
            if k < SIDE / 2 {
                k as f64
            } else {
                k as f64 - SIDE as f64
            }
        };
        let mut grid: Vec<Complex> = (0..SIDE * SIDE)
            .map(|i| {
                let (kx, ky) = (i % SIDE, i / SIDE);
                let t = DVec2::new(signed(kx), signed(ky)) * dt;
                let phi = residuals
                    .iter()
                    .map(|r| bessel_j0(r.amplitude * t.dot(r.direction)))
                    .product::<f64>()
                    * (-blur_variance * t.length_squared() / 4.0).exp();
                let sign = if (kx + ky) % 2 == 0 { 1.0 } else { -1.0 };
                (phi * sign, 0.0)
            })
            .collect();
        fft_2d(&mut grid, SIDE);
        let scale = 1.0 / (SIDE as f64 * step).powi(2);
        // The truncated transform rings by a fraction of a per cent of the peak where the
        // density is zero; negative densities are cut.
        let values = grid.iter().map(|c| (c.0 * scale).max(0.0) as f32).collect();
        DensityGrid {
            blur_variance,
            step,
            values,
        }
    }

    /// p(z), bilinear between grid points; 0 outside the grid.
    fn at(&self, z: DVec2) -> f64 {
        let u = z / self.step + DVec2::splat(SIDE as f64 / 2.0);
        if !(u.x >= 0.0 && u.y >= 0.0 && u.x < (SIDE - 1) as f64 && u.y < (SIDE - 1) as f64) {
            return 0.0;
        }
        let (x, y) = (u.x.floor() as usize, u.y.floor() as usize);
        let (fx, fy) = (u.x - x as f64, u.y - y as f64);
        let v = |x: usize, y: usize| self.values[y * SIDE + x] as f64;
        (1.0 - fy) * ((1.0 - fx) * v(x, y) + fx * v(x + 1, y))
            + fy * ((1.0 - fx) * v(x, y + 1) + fx * v(x + 1, y + 1))
    }
}

/// The unresolved explicit slopes at one footprint node.
#[derive(Clone, Debug)]
struct FootprintNode {
    /// Their mean-square slope Σ r²/2.
    variance: f64,
    /// Blur levels, s² growing by 4 from the first (the grid's own smoothing); the last is the
    /// first at or above the Gaussian regime.
    levels: Vec<DensityGrid>,
}

impl FootprintNode {
    fn new(residuals: &[Residual]) -> FootprintNode {
        let variance: f64 = residuals.iter().map(|r| r.amplitude.powi(2) / 2.0).sum();
        // The support's half-width along the grid's axes.
        let support = residuals
            .iter()
            .map(|r| r.amplitude * r.direction.x.abs().max(r.direction.y.abs()))
            .sum::<f64>();
        if variance <= 0.0 || support <= 0.0 {
            return FootprintNode {
                variance: 0.0,
                levels: Vec::new(),
            };
        }
        // Level 0: σ per axis = OWN_SMOOTHING_STEPS steps, the step set by the half-width it
        // makes: W = R + reach·σ, step = 2W/SIDE.
        let steps = OWN_SMOOTHING_STEPS;
        let half_width = support / (1.0 - 2.0 * GAUSSIAN_REACH * steps / SIDE as f64);
        let sigma_axis = steps * 2.0 * half_width / SIDE as f64;
        let first = 2.0 * sigma_axis * sigma_axis;
        let mut blurs = vec![first];
        while blurs.len() < MAX_LEVELS && blurs[blurs.len() - 1] < GAUSSIAN_REGIME * variance {
            blurs.push(blurs[blurs.len() - 1] * 4.0);
        }
        FootprintNode {
            variance,
            levels: blurs
                .into_iter()
                .map(|b| DensityGrid::new(residuals, support, b))
                .collect(),
        }
    }

    /// p(z) convolved with a Gaussian of mean-square slope `gaussian`.
    fn density(&self, gaussian: f64, z: DVec2) -> f64 {
        let Some(top) = self.levels.last() else {
            return gaussian_density(gaussian, z);
        };
        if gaussian >= top.blur_variance {
            return gaussian_density(self.variance + gaussian, z);
        }
        let above = self
            .levels
            .iter()
            .position(|l| l.blur_variance > gaussian)
            .unwrap_or(0);
        if above == 0 {
            return self.levels[0].at(z);
        }
        let (lower, upper) = (&self.levels[above - 1], &self.levels[above]);
        let t = (gaussian / lower.blur_variance).ln()
            / (upper.blur_variance / lower.blur_variance).ln();
        (1.0 - t) * lower.at(z) + t * upper.at(z)
    }
}

/// The Gaussian density of slopes of mean-square slope `variance`: e^{−|z|²/s²}/(π s²), the
/// Beckmann lobe's (`sky::glint`).
fn gaussian_density(variance: f64, z: DVec2) -> f64 {
    if variance <= 0.0 {
        return 0.0;
    }
    (-z.length_squared() / variance).exp() / (PI * variance)
}

/// What the glint lobe takes for a sample's unresolved slopes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum LobeDensity {
    /// A Gaussian of this total mean-square slope (the Beckmann lobe).
    Gaussian { variance: f64 },
    /// The tabulated density at the facet slope asked for, and the total mean-square slope
    /// (for the masking, which keeps Smith's Gaussian form).
    Tabulated { density: f64, variance: f64 },
}

/// A frame's table of the explicit waves' unresolved slope density against footprint.
#[derive(Clone, Debug)]
pub struct UnresolvedSlopeDensity {
    /// (harmonic wavelength λ/n, its mean-square slope (n k aₙ)²/2, component index).
    harmonics: Vec<(f64, f64, usize)>,
    directions: Vec<DVec2>,
    /// The first node's footprint [m]; node i is at first · 2^{i/NODES_PER_OCTAVE}.
    first_footprint_m: f64,
    nodes: Vec<FootprintNode>,
}

impl UnresolvedSlopeDensity {
    /// The table for the scene's `[[waves]]`, or None when they have no slope.
    pub fn new(components: &[StokesWave]) -> Option<UnresolvedSlopeDensity> {
        let mut harmonics = Vec::new();
        let mut directions = Vec::new();
        for (index, wave) in components.iter().enumerate() {
            let k = wave.wave_vector();
            directions.push(k.normalize_or_zero());
            for (n, variance) in harmonic_mean_square_slopes(wave).into_iter().enumerate() {
                if variance > 0.0 {
                    harmonics.push((wave.wavelength_m() / (n + 1) as f64, variance, index));
                }
            }
        }
        if harmonics.is_empty() {
            return None;
        }
        // The weights change only on the ramps λ/8 ≤ L ≤ λ/4 (waves::footprint): nodes from
        // the shortest ramp's start to the longest's end; beyond the last, nothing more is
        // resolved and the last node holds.
        let shortest = harmonics.iter().map(|h| h.0).fold(f64::INFINITY, f64::min);
        let longest = harmonics.iter().map(|h| h.0).fold(0.0, f64::max);
        let first_footprint_m = shortest / super::footprint::RESOLVED_RATIO;
        let last = longest / super::footprint::UNRESOLVED_RATIO;
        let count = ((last / first_footprint_m).log2() * NODES_PER_OCTAVE).ceil() as usize + 1;
        let mut table = UnresolvedSlopeDensity {
            harmonics,
            directions,
            first_footprint_m,
            nodes: Vec::new(),
        };
        table.nodes = (0..count)
            .into_par_iter()
            .map(|i| {
                let footprint = first_footprint_m * (i as f64 / NODES_PER_OCTAVE).exp2();
                FootprintNode::new(&table.residuals(footprint))
            })
            .collect();
        Some(table)
    }

    /// Each component's unresolved share at `footprint_m`, as one arcsine law of the
    /// variance its harmonics leave.
    fn residuals(&self, footprint_m: f64) -> Vec<Residual> {
        let mut variance = vec![0.0; self.directions.len()];
        for &(wavelength, v, index) in &self.harmonics {
            let w = resolved_weight(wavelength, footprint_m);
            variance[index] += (1.0 - w * w) * v;
        }
        variance
            .iter()
            .zip(&self.directions)
            .filter(|(v, _)| **v > 0.0)
            .map(|(v, d)| Residual {
                amplitude: (2.0 * v).sqrt(),
                direction: *d,
            })
            .collect()
    }

    /// The explicit waves' unresolved mean-square slope at `footprint_m`, exactly as the
    /// footprint filter leaves it (`waves::footprint::split_slope_variance`).
    pub fn unresolved_variance(&self, footprint_m: f64) -> f64 {
        self.harmonics
            .iter()
            .map(|&(wavelength, v, _)| {
                let w = resolved_weight(wavelength, footprint_m);
                (1.0 - w * w) * v
            })
            .sum()
    }

    /// The density the glint lobe takes at facet slope `slope` (relative to the resolved
    /// slope) for a sample of footprint `footprint_m` whose other unresolved slopes (wind,
    /// sun disk, footprint spread) are Gaussian of mean-square slope `gaussian`.
    pub fn lobe_density(&self, footprint_m: f64, gaussian: f64, slope: DVec2) -> LobeDensity {
        let explicit = self.unresolved_variance(footprint_m);
        let variance = explicit + gaussian;
        if explicit <= 0.0 || gaussian >= GAUSSIAN_REGIME * explicit || self.nodes.is_empty() {
            return LobeDensity::Gaussian { variance };
        }
        let u = ((footprint_m / self.first_footprint_m).log2() * NODES_PER_OCTAVE)
            .clamp(0.0, (self.nodes.len() - 1) as f64);
        let i = (u.floor() as usize).min(self.nodes.len() - 1);
        let t = u - i as f64;
        let mut density = (1.0 - t) * self.nodes[i].density(gaussian, slope);
        if t > 0.0 && i + 1 < self.nodes.len() {
            density += t * self.nodes[i + 1].density(gaussian, slope);
        }
        LobeDensity::Tabulated { density, variance }
    }

    /// The largest slope the explicit unresolved part reaches at any footprint: Σ r over the
    /// components (for skipping water far from the glint).
    pub fn reach(&self) -> f64 {
        self.residuals(f64::INFINITY)
            .iter()
            .map(|r| r.amplitude)
            .sum()
    }

    /// The first and the last node's footprint [m].
    pub fn first_footprint_m(&self) -> f64 {
        self.first_footprint_m
    }

    pub fn last_footprint_m(&self) -> f64 {
        self.first_footprint_m * ((self.nodes.len().max(1) - 1) as f64 / NODES_PER_OCTAVE).exp2()
    }

    /// The tables' memory [bytes].
    pub fn bytes(&self) -> usize {
        self.nodes
            .iter()
            .map(|n| n.levels.len() * SIDE * SIDE * std::mem::size_of::<f32>())
            .sum()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::waves::stokes::StokesWaveSpec;

    fn wave(amplitude_m: f64, wavelength_m: f64, direction_deg: f64, order: u8) -> StokesWave {
        StokesWave::new(
            &StokesWaveSpec {
                amplitude_m,
                wavelength_m,
                direction_deg,
                phase_deg: 0.0,
                order,
            },
            f64::INFINITY,
        )
        .unwrap()
        .0
    }

    /// ∫ p over a fine grid of slopes, and its second moment ∫ |z|² p.
    fn moments(p: impl Fn(DVec2) -> f64, extent: f64) -> (f64, f64) {
        let n = 400;
        let d = 2.0 * extent / n as f64;
        let (mut mass, mut second) = (0.0, 0.0);
        for i in 0..n {
            for j in 0..n {
                let z = DVec2::new(
                    -extent + (i as f64 + 0.5) * d,
                    -extent + (j as f64 + 0.5) * d,
                );
                let v = p(z) * d * d;
                mass += v;
                second += v * z.length_squared();
            }
        }
        (mass, second)
    }

    /// The density is a density: it integrates to 1 and has the variance of the slopes it
    /// stands for plus its own smoothing, for one, two and three components of any direction.
    #[test]
    fn the_density_integrates_to_one_with_the_slopes_variance() {
        let sets = [
            vec![wave(0.01, 0.5, 170.0, 1)],
            vec![wave(0.03, 2.0, 230.0, 1), wave(0.01, 0.5, 170.0, 1)],
            vec![
                wave(0.08, 6.0, 200.0, 3),
                wave(0.03, 2.0, 230.0, 3),
                wave(0.01, 0.5, 170.0, 3),
            ],
        ];
        for waves in sets {
            let table = UnresolvedSlopeDensity::new(&waves).unwrap();
            for footprint in [0.05, 0.1, 0.3, 1.0, 10.0] {
                let explicit = table.unresolved_variance(footprint);
                if explicit == 0.0 {
                    continue;
                }
                let gaussian = 1e-6;
                let density = |z| match table.lobe_density(footprint, gaussian, z) {
                    LobeDensity::Tabulated { density, .. } => density,
                    LobeDensity::Gaussian { variance } => gaussian_density(variance, z),
                };
                let reach: f64 = table.residuals(footprint).iter().map(|r| r.amplitude).sum();
                let (mass, second) = moments(density, 1.2 * reach + 0.01);
                // Level 0's own smoothing adds its s₀² to the second moment.
                let smoothing = table
                    .nodes
                    .iter()
                    .filter_map(|n| n.levels.first())
                    .map(|l| l.blur_variance)
                    .fold(0.0, f64::max);
                assert!((mass - 1.0).abs() < 0.01, "L {footprint}: mass {mass}");
                assert!(
                    (second - explicit).abs() < 0.03 * explicit + 2.0 * smoothing.max(1e-5),
                    "L {footprint}: second moment {second} against {explicit}"
                );
            }
        }
    }

    /// One linear wave left wholly unresolved: its slopes lie on a segment of half-length
    /// k a along k̂ (the arcsine law), so the density vanishes beyond it and across it, where
    /// a Gaussian of the same variance is still large.
    #[test]
    fn one_unresolved_wave_has_no_slopes_beyond_its_amplitude() {
        let w = wave(0.01, 0.5, 90.0, 1); // travelling east: slopes along x
        let ka = w.wave_number() * 0.01;
        let table = UnresolvedSlopeDensity::new(&[w]).unwrap();
        let density = |z: DVec2| match table.lobe_density(10.0, 1e-6, z) {
            LobeDensity::Tabulated { density, .. } => density,
            other => panic!("{other:?}"),
        };
        let variance = ka * ka / 2.0;
        // Inside the segment the arcsine's density along x, 1/(π√(r² − x²)), is spread across
        // y by the table's own smoothing only.
        // At the centre the table is 1/(π r) along x times the smoothing's 1/(√(2π) σ) across,
        // r/(5σ) ≈ 7.5 times the Gaussian's 2/(π r²) for σ = 0.0265 r.
        assert!(density(DVec2::new(0.0, 0.0)) > 5.0 * gaussian_density(variance, DVec2::ZERO));
        for z in [DVec2::new(1.3 * ka, 0.0), DVec2::new(0.0, 0.3 * ka)] {
            let g = gaussian_density(variance, z);
            assert!(
                density(z) < 1e-3 * g,
                "{z}: {} against Gaussian {g}",
                density(z)
            );
        }
        // The marginal along x is the arcsine law: its mass within ±r/2 is 1/3.
        let n = 600;
        let d = 2.0 * ka / n as f64;
        let mut inner = 0.0;
        for i in 0..n {
            for j in 0..n {
                let z = DVec2::new(-ka + (i as f64 + 0.5) * d, -ka + (j as f64 + 0.5) * d);
                if z.x.abs() < ka / 2.0 {
                    inner += density(z) * d * d;
                }
            }
        }
        assert!(
            (inner - 1.0 / 3.0).abs() < 0.01,
            "mass within ±r/2: {inner}"
        );
    }

    /// A wide Gaussian of the sample's own swamps a few small waves: the lobe is Gaussian of
    /// the total variance; and a footprint that resolves everything leaves nothing.
    #[test]
    fn the_regimes_hand_over() {
        let table = UnresolvedSlopeDensity::new(&[wave(0.01, 0.5, 0.0, 1)]).unwrap();
        let explicit = table.unresolved_variance(10.0);
        assert_eq!(
            table.lobe_density(10.0, 10.0 * explicit, DVec2::ZERO),
            LobeDensity::Gaussian {
                variance: 11.0 * explicit
            }
        );
        assert_eq!(
            table.lobe_density(0.01, 1e-4, DVec2::ZERO),
            LobeDensity::Gaussian { variance: 1e-4 }
        );
    }
}
