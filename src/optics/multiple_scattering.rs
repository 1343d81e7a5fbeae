//! A multiple-scattering correction of the QSS water model, beyond the paper.
//!
//! QSS (eq. 8 corrected) keeps one order of scattering in a medium whose forward scattering
//! is no scattering. It is within a few per cent of the full radiative transfer for clear
//! water, but falls 20–60 % short for deep turbid water (X = b_b/(a + b_b) ≳ 0.03; see
//! docs/accuracy.md). The correction multiplies the QSS column and bottom terms by ratios
//! computed once by the Monte Carlo reference (src/reference) and shipped as data
//! (`data/ms_correction.csv`, made by `tools/src/bin/make_ms_correction.rs`):
//!
//! L = k_column(X, s, μ0′, μ, cos Δφ) · L_column,QSS + k_bottom(…) · f_ir · L_bottom,QSS
//!
//! with s = τ′/(1 + τ′), τ′ = (a + b_b) z_d the QSS optical depth, μ0′ and μ the in-water
//! source and view cosines and Δφ their relative azimuth. The ratios are interpolated
//! multilinearly in (log X, s, θ0′, θ, cos Δφ) — the two cosines by their angles — clamped to
//! the table's range. They are
//! calibrated for one phase function (the default particle lobe BZ(0.87, 0.45)) and n = 1.333;
//! for any other water the correction is not applied (and `--explain` says so).
//! f_ir = 1/(1 − R_b ρ(X, τ′)) is the light bouncing between the bottom and the water column
//! and surface above it (ρ the fraction of the bottom's upward flux they return,
//! `bottom_return`, itself Monte Carlo), applied with the scene's albedo: it is exact for any
//! albedo in a plane-parallel slab, so k_bottom, calibrated at albedo 0.1 with f_ir divided
//! out, holds for all albedos. k_bottom is pooled over the azimuth nodes, on which the
//! bottom's contribution does not depend.

use std::sync::OnceLock;

/// The lobe and refractive index the table was computed for.
pub const CALIBRATED_E_F: f64 = 0.87;
pub const CALIBRATED_E_B: f64 = 0.45;
pub const CALIBRATED_REFRACTIVE_INDEX: f64 = 1.333;
pub const BOTTOM_CALIBRATION_ALBEDO: f64 = 0.1;

/// Table nodes.
pub const X_NODES: &[f64] = &[
    0.0003, 0.001, 0.003, 0.01, 0.02, 0.04, 0.07, 0.1, 0.15, 0.22, 0.3, 0.4,
];
pub const DEPTH_NODES: &[f64] = &[0.0, 0.1, 0.25, 0.4, 0.55, 0.7, 0.82, 0.92, 1.0];
pub const MU0_NODES: &[f64] = &[0.66, 0.76, 0.86, 0.94, 1.0];
pub const MU_NODES: &[f64] = &[0.66, 0.76, 0.86, 0.94, 1.0];
pub const COS_DPHI_NODES: &[f64] = &[-1.0, -0.5, 0.0, 0.5, 1.0];

const DATA: &str = include_str!("data/ms_correction.csv");

/// The parsed table.
#[derive(Clone, Debug)]
pub struct MultipleScattering {
    column: Vec<f64>,
    bottom: Vec<f64>,
}

/// The two correction factors at one point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Factors {
    pub column: f64,
    pub bottom: f64,
}

impl Factors {
    pub const NONE: Factors = Factors {
        column: 1.0,
        bottom: 1.0,
    };
}

const SHAPE: [usize; 5] = [
    X_NODES.len(),
    DEPTH_NODES.len(),
    MU0_NODES.len(),
    MU_NODES.len(),
    COS_DPHI_NODES.len(),
];

fn flat_index(i: [usize; 5]) -> usize {
    (((i[0] * SHAPE[1] + i[1]) * SHAPE[2] + i[2]) * SHAPE[3] + i[3]) * SHAPE[4] + i[4]
}

/// Index of the node interval containing `v` and the weight of its upper node (clamped; a
/// NaN takes the first node).
pub(crate) fn locate(nodes: &[f64], v: f64) -> (usize, f64) {
    if v.is_nan() || v <= nodes[0] {
        return (0, 0.0);
    }
    let last = nodes.len() - 1;
    if v >= nodes[last] {
        return (last - 1, 1.0);
    }
    let i = nodes.partition_point(|&n| n <= v) - 1;
    (i, (v - nodes[i]) / (nodes[i + 1] - nodes[i]))
}

/// [`locate`] among the cos Δφ nodes −1, −½, 0, ½, 1, without the search: the sky's
/// per-patch sums locate one azimuth per patch, view and ring (half a million per frame),
/// and the binary search's branches, taken by the patch's azimuth, were mispredicted half
/// the time. The interval is the count of inner nodes at or below the value (as the
/// search's `n <= v`), and the weight divides by the spacing ½, exactly a doubling.
#[inline]
fn locate_azimuth(cos_dphi: f64) -> (usize, f64) {
    const { assert!(matches!(COS_DPHI_NODES, [-1.0, -0.5, 0.0, 0.5, 1.0])) };
    if cos_dphi.is_nan() || cos_dphi <= -1.0 {
        return (0, 0.0);
    }
    if cos_dphi >= 1.0 {
        return (3, 1.0);
    }
    let i = (cos_dphi >= -0.5) as usize + (cos_dphi >= 0.0) as usize + (cos_dphi >= 0.5) as usize;
    (i, (cos_dphi - COS_DPHI_NODES[i]) * 2.0)
}

/// Locates a cosine among cosine nodes by its angle: the azimuthal part of the ratios scales
/// with sin θ, which varies fastest exactly where the cosine does not (near the vertical), so
/// interpolation is linear in θ = acos μ rather than in μ. Both node sets are in the same
/// order (ascending μ, descending θ), so the returned index is the cosine node's. One acos
/// per call: the nodes' angles are computed once.
fn locate_cosine(nodes: &[f64], mu: f64) -> (usize, f64) {
    // μ0′ and μ share one set of node values, so one table of angles serves both axes.
    const { assert!(MU0_NODES.len() == MU_NODES.len()) };
    debug_assert!(nodes == MU_NODES && nodes == MU0_NODES);
    static ANGLES: OnceLock<[f64; MU_NODES.len()]> = OnceLock::new();
    let angles = ANGLES.get_or_init(|| std::array::from_fn(|k| MU_NODES[k].acos()));
    if mu.is_nan() || mu <= nodes[0] {
        return (0, 0.0);
    }
    let last = nodes.len() - 1;
    if mu >= nodes[last] {
        return (last - 1, 1.0);
    }
    let i = nodes.partition_point(|&n| n <= mu) - 1;
    let (lo, hi) = (angles[i], angles[i + 1]);
    (i, (lo - mu.acos()) / (lo - hi))
}

/// The optical depth τ′ of a depth node s = τ′/(1 + τ′) (s = 1 is infinitely deep).
pub fn depth_of_node(s: f64) -> f64 {
    if s >= 1.0 {
        f64::INFINITY
    } else {
        s / (1.0 - s)
    }
}

/// The depth coordinate s = τ′/(1 + τ′) of an optical depth.
pub(crate) fn node_of_depth(tau: f64) -> f64 {
    if tau.is_infinite() {
        1.0
    } else {
        tau / (1.0 + tau)
    }
}

/// Multilinear interpolation of the column and bottom tables, which share one row-major grid
/// of `shape`, at the located `axes` (interval index and weight of the upper node per axis).
/// `CORNERS` is 2^N (a const generic expression is not stable Rust).
///
/// Each corner's weight is the product of its axes' weights taken in axis order, and the
/// corners are summed in the order of their bits (axis 0 the lowest), skipping those of
/// weight zero: the same products and sums as the corner-by-corner loop this replaces (the
/// tests keep it as the reference), so the same bits, with the weights built by doubling
/// (2^(N+1) − 2 products instead of N·2^N, and no branch per axis and corner).
#[inline]
fn interpolate<const N: usize, const CORNERS: usize>(
    axes: &[(usize, f64); N],
    shape: &[usize; N],
    column: &[f64],
    bottom: &[f64],
) -> Factors {
    let (weights, index) = corners::<N, CORNERS>(axes, shape);
    let (mut c, mut b) = (0.0, 0.0);
    for (&weight, &k) in weights.iter().zip(&index) {
        if weight != 0.0 {
            c += weight * column[k];
            b += weight * bottom[k];
        }
    }
    Factors {
        column: c,
        bottom: b,
    }
}

/// As [`interpolate`], the column table alone.
#[inline]
fn interpolate_column<const N: usize, const CORNERS: usize>(
    axes: &[(usize, f64); N],
    shape: &[usize; N],
    column: &[f64],
) -> f64 {
    let (weights, index) = corners::<N, CORNERS>(axes, shape);
    let mut c = 0.0;
    for (&weight, &k) in weights.iter().zip(&index) {
        if weight != 0.0 {
            c += weight * column[k];
        }
    }
    c
}

/// The weights and flat indices of the 2^N corners of the located cell, corner `m` having the
/// upper node on axis `a` where bit `a` of `m` is set. Weight m = ((1·w₀)·w₁)···w_{N−1}, the
/// factors in axis order.
#[inline(always)]
fn corners<const N: usize, const CORNERS: usize>(
    axes: &[(usize, f64); N],
    shape: &[usize; N],
) -> ([f64; CORNERS], [usize; CORNERS]) {
    const { assert!(CORNERS == 1 << N) };
    let stride = |axis: usize| -> usize { shape[axis + 1..].iter().product() };
    let mut weights = [1.0; CORNERS];
    let mut index = [0usize; CORNERS];
    index[0] = (0..N).map(|axis| axes[axis].0 * stride(axis)).sum();
    let mut filled = 1;
    for (axis, &(_, f)) in axes.iter().enumerate() {
        let step = stride(axis);
        for m in 0..filled {
            weights[m + filled] = weights[m] * f;
            weights[m] *= 1.0 - f;
            index[m + filled] = index[m] + step;
        }
        filled *= 2;
    }
    (weights, index)
}
impl MultipleScattering {
    /// The shipped table (parsed once).
    pub fn shipped() -> &'static MultipleScattering {
        static TABLE: OnceLock<MultipleScattering> = OnceLock::new();
        TABLE.get_or_init(|| {
            MultipleScattering::parse(DATA).expect("the shipped correction table parses")
        })
    }

    /// Parses the CSV written by the generator.
    pub fn parse(text: &str) -> Result<MultipleScattering, String> {
        let len: usize = SHAPE.iter().product();
        let mut column = vec![f64::NAN; len];
        let mut bottom = vec![f64::NAN; len];
        let node = |nodes: &[f64], v: f64, what: &str, line: usize| {
            nodes
                .iter()
                .position(|n| (n - v).abs() < 1e-9)
                .ok_or_else(|| format!("line {line}: {what} = {v} is not a table node"))
        };
        for (number, line) in text.lines().enumerate() {
            let line = line.trim();
            if line.is_empty() || line.starts_with('#') || line.starts_with("x,") {
                continue;
            }
            let values: Vec<f64> = line
                .split(',')
                .map(|v| {
                    v.parse::<f64>()
                        .map_err(|e| format!("line {}: {e}", number + 1))
                })
                .collect::<Result<_, _>>()?;
            let [x, s, mu0, mu, cos_dphi, k_column, _, k_bottom, _] = values[..] else {
                return Err(format!("line {}: expected 9 values", number + 1));
            };
            let index = flat_index([
                node(X_NODES, x, "x", number + 1)?,
                node(DEPTH_NODES, s, "s", number + 1)?,
                node(MU0_NODES, mu0, "mu0", number + 1)?,
                node(MU_NODES, mu, "mu", number + 1)?,
                node(COS_DPHI_NODES, cos_dphi, "cos_dphi", number + 1)?,
            ]);
            column[index] = k_column;
            bottom[index] = k_bottom;
        }
        if let Some(missing) = column.iter().position(|v| v.is_nan()) {
            return Err(format!("the table misses node {missing} of {len}"));
        }
        Ok(MultipleScattering { column, bottom })
    }

    /// The factors for QSS albedo `x`, optical depth `tau` (may be ∞), source and view
    /// cosines and the cosine of their relative azimuth.
    pub fn factors(&self, x: f64, tau: f64, mu0: f64, mu: f64, cos_dphi: f64) -> Factors {
        self.factors_at(&[
            locate_x(x),
            locate_depth(tau),
            locate_cosine(MU0_NODES, mu0),
            locate_cosine(MU_NODES, mu),
            locate_azimuth(cos_dphi),
        ])
    }

    /// The factors at located axes (X, s, μ0′, μ, cos Δφ).
    #[inline]
    fn factors_at(&self, axes: &[(usize, f64); 5]) -> Factors {
        interpolate::<5, 32>(axes, &SHAPE, &self.column, &self.bottom)
    }

    /// Tabulates on the (s, μ, cos Δφ) grid: `row(s, μ)` gives the factors at every cos Δφ
    /// node for the located depth and view nodes. Each node is located once per table, not
    /// once per lookup (the location is the same function of the same node, so the same
    /// bits as locating it in every [`Self::factors`] call).
    fn reduce(
        row: impl Fn((usize, f64), (usize, f64)) -> [Factors; COS_DPHI_NODES.len()],
    ) -> SourceCorrection {
        let mut column = Vec::with_capacity(REDUCED.iter().product());
        let mut bottom = Vec::with_capacity(column.capacity());
        for &s in DEPTH_NODES {
            let at_s = locate_depth(depth_of_node(s));
            for &mu in MU_NODES {
                for v in row(at_s, locate_cosine(MU_NODES, mu)) {
                    column.push(v.column);
                    bottom.push(v.bottom);
                }
            }
        }
        SourceCorrection { column, bottom }
    }
}

/// The located X axis (interpolation in log X).
fn locate_x(x: f64) -> (usize, f64) {
    static LOG_X_NODES: OnceLock<[f64; X_NODES.len()]> = OnceLock::new();
    let log_nodes = LOG_X_NODES.get_or_init(|| std::array::from_fn(|i| X_NODES[i].ln()));
    locate(log_nodes, x.max(1e-12).ln())
}

/// The located depth axis of an optical depth τ′ (interpolation in s = τ′/(1 + τ′)).
fn locate_depth(tau: f64) -> (usize, f64) {
    locate(DEPTH_NODES, node_of_depth(tau))
}

/// The cos Δφ table nodes, located.
fn located_azimuth_nodes() -> &'static [(usize, f64); COS_DPHI_NODES.len()] {
    static NODES: OnceLock<[(usize, f64); COS_DPHI_NODES.len()]> = OnceLock::new();
    NODES.get_or_init(|| std::array::from_fn(|j| locate(COS_DPHI_NODES, COS_DPHI_NODES[j])))
}

/// Azimuth steps of the mean over the relative azimuth (midpoint rule on [0, π]).
const AZIMUTH_MEAN_STEPS: usize = 16;

/// cos Δφ of each step of the azimuth mean, located.
fn located_azimuth_steps() -> &'static [(usize, f64); AZIMUTH_MEAN_STEPS] {
    static STEPS: OnceLock<[(usize, f64); AZIMUTH_MEAN_STEPS]> = OnceLock::new();
    STEPS.get_or_init(|| {
        std::array::from_fn(|k| {
            let phi = std::f64::consts::PI * (k as f64 + 0.5) / AZIMUTH_MEAN_STEPS as f64;
            locate(COS_DPHI_NODES, phi.cos())
        })
    })
}

/// The table reduced for one water (its X) and one collimated source (its μ0′): factors over
/// (s, μ, cos Δφ), for per-frame use. Multilinear interpolation is separable, so this gives
/// exactly what [`MultipleScattering::factors`] gives, at an eighth of the cost per lookup.
#[derive(Clone, Debug)]
pub struct SourceCorrection {
    column: Vec<f64>,
    bottom: Vec<f64>,
}

const REDUCED: [usize; 3] = [DEPTH_NODES.len(), MU_NODES.len(), COS_DPHI_NODES.len()];

impl MultipleScattering {
    pub fn for_source(&self, x: f64, mu0: f64) -> SourceCorrection {
        let (at_x, at_mu0) = (locate_x(x), locate_cosine(MU0_NODES, mu0));
        MultipleScattering::reduce(|at_s, at_mu| {
            located_azimuth_nodes()
                .map(|at_dphi| self.factors_at(&[at_x, at_s, at_mu0, at_mu, at_dphi]))
        })
    }

    /// The table reduced for one water and diffuse light arriving at refracted cosine μ0′
    /// from every azimuth (a ring of sky): the factors averaged over the relative azimuth,
    /// so the result does not depend on the cos Δφ it is looked up at (one mean per (s, μ)
    /// node, repeated along cos Δφ).
    pub fn for_diffuse(&self, x: f64, mu0: f64) -> SourceCorrection {
        let (at_x, at_mu0) = (locate_x(x), locate_cosine(MU0_NODES, mu0));
        MultipleScattering::reduce(|at_s, at_mu| {
            [self.azimuth_mean_at(at_x, at_s, at_mu0, at_mu); COS_DPHI_NODES.len()]
        })
    }

    /// The factors averaged over the relative azimuth (for diffuse sky light, whose patches
    /// come from every azimuth).
    pub fn factors_azimuth_mean(&self, x: f64, tau: f64, mu0: f64, mu: f64) -> Factors {
        self.azimuth_mean_at(
            locate_x(x),
            locate_depth(tau),
            locate_cosine(MU0_NODES, mu0),
            locate_cosine(MU_NODES, mu),
        )
    }

    /// [`Self::factors_azimuth_mean`] at located axes.
    fn azimuth_mean_at(
        &self,
        at_x: (usize, f64),
        at_s: (usize, f64),
        at_mu0: (usize, f64),
        at_mu: (usize, f64),
    ) -> Factors {
        let (mut column, mut bottom) = (0.0, 0.0);
        for &at_dphi in located_azimuth_steps() {
            let f = self.factors_at(&[at_x, at_s, at_mu0, at_mu, at_dphi]);
            column += f.column;
            bottom += f.bottom;
        }
        Factors {
            column: column / AZIMUTH_MEAN_STEPS as f64,
            bottom: bottom / AZIMUTH_MEAN_STEPS as f64,
        }
    }
}

impl SourceCorrection {
    #[inline]
    pub fn factors(&self, tau: f64, mu: f64, cos_dphi: f64) -> Factors {
        let axes = [
            locate_depth(tau),
            locate_cosine(MU_NODES, mu),
            locate_azimuth(cos_dphi),
        ];
        interpolate::<3, 8>(&axes, &REDUCED, &self.column, &self.bottom)
    }
}

const DEPTH_REDUCED: [usize; 2] = [MU_NODES.len(), COS_DPHI_NODES.len()];

/// The table reduced further for one depth: factors over (μ, cos Δφ), bilinear.
#[derive(Clone, Debug)]
pub struct DepthCorrection {
    column: Vec<f64>,
    bottom: Vec<f64>,
}

impl SourceCorrection {
    pub fn at_depth(&self, tau: f64) -> DepthCorrection {
        let mut column = Vec::with_capacity(MU_NODES.len() * COS_DPHI_NODES.len());
        let mut bottom = Vec::with_capacity(column.capacity());
        for &mu in MU_NODES {
            for &c in COS_DPHI_NODES {
                let f = self.factors(tau, mu, c);
                column.push(f.column);
                bottom.push(f.bottom);
            }
        }
        DepthCorrection { column, bottom }
    }
}

/// Where a view falls in a [`DepthCorrection`]: found once per sample and shared by every
/// channel and source.
#[derive(Clone, Copy, Debug)]
pub struct ViewCell {
    i: usize,
    fi: f64,
    j: usize,
    fj: f64,
}

impl ViewCell {
    #[inline]
    pub fn new(mu: f64, cos_dphi: f64) -> ViewCell {
        let (i, fi) = locate_cosine(MU_NODES, mu);
        let (j, fj) = locate_azimuth(cos_dphi);
        ViewCell { i, fi, j, fj }
    }

    /// The same view cosine at another relative azimuth (no second cosine lookup).
    #[inline]
    pub fn at_azimuth(self, cos_dphi: f64) -> ViewCell {
        let (j, fj) = locate_azimuth(cos_dphi);
        ViewCell { j, fj, ..self }
    }
}

impl DepthCorrection {
    #[inline]
    pub fn factors(&self, mu: f64, cos_dphi: f64) -> Factors {
        self.factors_in(ViewCell::new(mu, cos_dphi))
    }

    /// As [`Self::factors`], for a view located beforehand.
    #[inline]
    pub fn factors_in(&self, cell: ViewCell) -> Factors {
        let axes = [(cell.i, cell.fi), (cell.j, cell.fj)];
        interpolate::<2, 4>(&axes, &DEPTH_REDUCED, &self.column, &self.bottom)
    }

    /// The column factor alone, for a view located beforehand (the sky's per-patch sums
    /// need no bottom factor).
    #[inline]
    pub fn column_in(&self, cell: ViewCell) -> f64 {
        let axes = [(cell.i, cell.fi), (cell.j, cell.fj)];
        interpolate_column::<2, 4>(&axes, &DEPTH_REDUCED, &self.column)
    }
}

/// Whether the shipped table applies to a water: the calibrated lobe in every channel and
/// the calibrated refractive index (within 0.01).
pub fn applies_to(water: &super::water::WaterOptics) -> bool {
    let lobe = super::phase::PhaseFunction::beardsley_zaneveld(CALIBRATED_E_F, CALIBRATED_E_B)
        .expect("valid lobe");
    (water.refractive_index() - CALIBRATED_REFRACTIVE_INDEX).abs() <= 0.01
        && (0..3).all(|c| *water.phase(c) == lobe)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn synthetic() -> MultipleScattering {
        // A table whose ratios are a known multilinear function of the interpolation
        // coordinates (log X, s, θ0′, θ, cos Δφ).
        let mut text = String::new();
        for &x in X_NODES {
            for &s in DEPTH_NODES {
                for &mu0 in MU0_NODES {
                    for &mu in MU_NODES {
                        for &c in COS_DPHI_NODES {
                            let k = 1.0
                                + 0.1 * x.ln()
                                + 0.2 * s
                                + 0.3 * mu0.acos()
                                + 0.4 * mu.acos()
                                + 0.05 * c;
                            text.push_str(&format!("{x},{s},{mu0},{mu},{c},{k},0,{},0\n", 2.0 * k));
                        }
                    }
                }
            }
        }
        MultipleScattering::parse(&text).unwrap()
    }

    #[test]
    fn interpolation_is_exact_for_multilinear_data_and_clamps_outside() {
        let t = synthetic();
        let f = t.factors(0.05, 1.5, 0.8, 0.9, -0.3);
        let s = 1.5 / 2.5;
        let expected =
            1.0 + 0.1 * 0.05f64.ln() + 0.2 * s + 0.3 * 0.8f64.acos() + 0.4 * 0.9f64.acos()
                - 0.05 * 0.3;
        assert!((f.column - expected).abs() < 1e-12, "{f:?} vs {expected}");
        assert!((f.bottom - 2.0 * expected).abs() < 1e-12);
        let below = t.factors(1e-9, 0.0, 0.66, 0.66, -1.0);
        let at_edge = t.factors(X_NODES[0], 0.0, 0.66, 0.66, -1.0);
        assert_eq!(below, at_edge, "clamped below the first X node");
        let reduced = t.for_source(0.05, 0.8).factors(1.5, 0.9, -0.3);
        assert!(
            (reduced.column - f.column).abs() < 1e-12,
            "the per-source reduction is exact"
        );
    }

    #[test]
    fn the_shipped_table_is_complete_and_physical() {
        let t = MultipleScattering::shipped();
        // Zero depth: nothing to correct. Clear water: almost nothing.
        assert_eq!(t.factors(0.1, 0.0, 0.8, 0.9, -1.0), Factors::NONE);
        let clear = t.factors(0.0003, f64::INFINITY, 0.9, 0.95, -1.0);
        assert!((clear.column - 1.0).abs() < 0.03, "{clear:?}");
        // Deep water: from X ≈ 0.01 on, QSS misses more multiple scattering the more turbid
        // the water (below, it is within a few per cent either way, physics.md §8.4).
        for x in [0.0003, 0.001, 0.003, 0.01] {
            let k = t.factors(x, f64::INFINITY, 0.86, 0.94, -1.0).column;
            assert!((k - 1.0).abs() < 0.03, "clear water X = {x}: {k}");
        }
        let mut previous = 0.0;
        for x in [0.01, 0.04, 0.1, 0.2, 0.4] {
            let k = t.factors(x, f64::INFINITY, 0.86, 0.94, -1.0).column;
            assert!(k > previous, "k_column not increasing at X = {x}: {k}");
            previous = k;
        }
        assert!(
            previous > 2.0,
            "deep turbid water: QSS is low by more than half ({previous})"
        );
    }

    /// The corner-by-corner interpolation that `interpolate` replaced: the reference for its
    /// bits.
    fn interpolate_reference<const N: usize>(
        axes: &[(usize, f64); N],
        shape: &[usize; N],
        column: &[f64],
        bottom: &[f64],
    ) -> Factors {
        let (mut c, mut b) = (0.0, 0.0);
        for corner in 0..(1usize << N) {
            let mut weight = 1.0;
            let mut k = 0;
            for axis in 0..N {
                let (i, f) = axes[axis];
                let upper = (corner >> axis) & 1 == 1;
                k = k * shape[axis] + i + upper as usize;
                weight *= if upper { f } else { 1.0 - f };
            }
            if weight != 0.0 {
                c += weight * column[k];
                b += weight * bottom[k];
            }
        }
        Factors {
            column: c,
            bottom: b,
        }
    }

    /// The lookup as it was before the reductions located their nodes once.
    fn factors_reference(
        t: &MultipleScattering,
        x: f64,
        tau: f64,
        mu0: f64,
        mu: f64,
        cos_dphi: f64,
    ) -> Factors {
        let log_nodes: Vec<f64> = X_NODES.iter().map(|x| x.ln()).collect();
        let axes = [
            locate(&log_nodes, x.max(1e-12).ln()),
            locate(DEPTH_NODES, node_of_depth(tau)),
            locate_cosine(MU0_NODES, mu0),
            locate_cosine(MU_NODES, mu),
            locate(COS_DPHI_NODES, cos_dphi),
        ];
        interpolate_reference(&axes, &SHAPE, &t.column, &t.bottom)
    }

    fn same_bits(a: Factors, b: Factors) -> bool {
        a.column.to_bits() == b.column.to_bits() && a.bottom.to_bits() == b.bottom.to_bits()
    }

    /// Points spread over and beyond the table's range (a fixed linear congruential sequence).
    fn points(count: usize) -> Vec<[f64; 5]> {
        let mut state = 0x2545_f491_4f6c_dd1du64;
        let mut next = || {
            state = state
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1_442_695_040_888_963_407);
            (state >> 11) as f64 / (1u64 << 53) as f64
        };
        (0..count)
            .map(|_| {
                [
                    (0.5 * next()).powi(2),
                    if next() < 0.1 {
                        f64::INFINITY
                    } else {
                        5.0 * next()
                    },
                    0.6 + 0.4 * next(),
                    0.6 + 0.4 * next(),
                    2.1 * next() - 1.05,
                ]
            })
            .collect()
    }

    #[test]
    fn lookups_give_the_corner_by_corner_interpolations_bits() {
        let t = MultipleScattering::shipped();
        for [x, tau, mu0, mu, cos_dphi] in points(2000) {
            let f = t.factors(x, tau, mu0, mu, cos_dphi);
            let reference = factors_reference(t, x, tau, mu0, mu, cos_dphi);
            assert!(
                same_bits(f, reference),
                "{x} {tau} {mu0} {mu} {cos_dphi}: {f:?} vs {reference:?}"
            );
            // The reduced tables: trilinear and bilinear.
            let source = t.for_source(x, mu0);
            let axes = [
                locate(DEPTH_NODES, node_of_depth(tau)),
                locate_cosine(MU_NODES, mu),
                locate(COS_DPHI_NODES, cos_dphi),
            ];
            let reference = interpolate_reference(&axes, &REDUCED, &source.column, &source.bottom);
            assert!(same_bits(source.factors(tau, mu, cos_dphi), reference));
            let depth = source.at_depth(tau);
            let cell = ViewCell::new(mu, cos_dphi);
            let reference = interpolate_reference(
                &[(cell.i, cell.fi), (cell.j, cell.fj)],
                &DEPTH_REDUCED,
                &depth.column,
                &depth.bottom,
            );
            assert!(same_bits(depth.factors_in(cell), reference));
            assert_eq!(depth.column_in(cell).to_bits(), reference.column.to_bits());
        }
    }

    #[test]
    fn the_azimuth_is_located_as_the_search_locates_it() {
        let mut values = vec![f64::NAN, f64::INFINITY, f64::NEG_INFINITY, -2.0, 3.0, -0.0];
        for &node in COS_DPHI_NODES {
            values.extend([node, node.next_up(), node.next_down()]);
        }
        values.extend((0..=20_000).map(|k| -1.1 + 2.2 * k as f64 / 20_000.0));
        values.extend((0..2_000).map(|k| (k as f64 * 0.618_033_988_749).sin()));
        for v in values {
            let (i, f) = locate_azimuth(v);
            let (j, g) = locate(COS_DPHI_NODES, v);
            assert_eq!((i, f.to_bits()), (j, g.to_bits()), "cos Δφ = {v}");
        }
    }

    #[test]
    fn reductions_give_the_bits_of_a_lookup_per_node() {
        // The per-frame tables locate X, μ0′ and every node once; a lookup per node, as the
        // tables were built before, must give the same bits.
        let t = MultipleScattering::shipped();
        for [x, _, mu0, _, _] in points(40) {
            let source = t.for_source(x, mu0);
            let diffuse = t.for_diffuse(x, mu0);
            let mut k = 0;
            for &s in DEPTH_NODES {
                let tau = depth_of_node(s);
                for &mu in MU_NODES {
                    let mean = {
                        let (mut column, mut bottom) = (0.0, 0.0);
                        for step in 0..16 {
                            let phi = std::f64::consts::PI * (step as f64 + 0.5) / 16.0;
                            let f = factors_reference(t, x, tau, mu0, mu, phi.cos());
                            column += f.column;
                            bottom += f.bottom;
                        }
                        Factors {
                            column: column / 16.0,
                            bottom: bottom / 16.0,
                        }
                    };
                    assert!(same_bits(t.factors_azimuth_mean(x, tau, mu0, mu), mean));
                    for &cos_dphi in COS_DPHI_NODES {
                        let direct = factors_reference(t, x, tau, mu0, mu, cos_dphi);
                        let reduced = Factors {
                            column: source.column[k],
                            bottom: source.bottom[k],
                        };
                        assert!(same_bits(reduced, direct), "x {x} μ0′ {mu0} node {k}");
                        let reduced = Factors {
                            column: diffuse.column[k],
                            bottom: diffuse.bottom[k],
                        };
                        assert!(same_bits(reduced, mean), "diffuse x {x} μ0′ {mu0} node {k}");
                        k += 1;
                    }
                }
            }
        }
    }

    #[test]
    fn a_table_with_a_missing_node_is_refused() {
        assert!(MultipleScattering::parse("0.1,0,0.66,0.66,-1,1,0,1,0\n").is_err());
        assert!(MultipleScattering::parse("0.123,0,0.66,0.66,-1,1,0,1,0\n").is_err());
    }
}
