//! The near field's large waves baked into a β2-spline height grid once per frame (issue 5,
//! build item 2; physics.md §7.3), so that the pixels close to the camera, where every long
//! component is resolved, read one spline instead of summing those components each.
//!
//! What is baked, and where the grid is read:
//!
//! * The grid has spacing h. A component is baked when its shortest harmonic is at least
//!   [`SAMPLES_PER_WAVELENGTH`] h long. The interpolating cubic spline's slope error is
//!   then at most (kh)³/24 of the slope's amplitude (Hall & Meyer 1976), 0.25 % at 16
//!   samples per wavelength, and measured at 0.05 % (`spline` tests).
//! * The grid is read only where the footprint L is at most the edge of the census bin at or
//!   below 2h (a little less than 2h). There every baked harmonic is at least 8 L long,
//!   where the filter gives it the weight 1 (`footprint::RESOLVED_RATIO`). So the baked sum
//!   is the filtered sum of those components, and their whole slope variance is resolved.
//! * Farther out, and for the components too short to bake, the filter banks sum directly
//!   as before. The normal's step where the two meet is the spline's interpolation error,
//!   well under a thousandth of the baked slope (measured in tests/waves_render.rs).
//!
//! The grid covers the bounding box of the census's water pixels with such footprints, plus
//! [`MARGIN_CELLS`] on every side. The spline is periodic (`spline::HeightGrid`) while the
//! waves over the box are not, so the solve sees a jump at the seam. Its effect on the
//! control points falls by 2 − √3 = 0.268 per cell for β2 = 0 (the root of the knot
//! stencil 2r² + 8r + 2 = 0). A read inside the box uses control points at least 16 cells
//! from the seam, where the effect is below 10⁻⁹ of the jump.
//!
//! The spacing is chosen per frame from the pass's census of footprints. Each candidate
//! bakes the components down to one of the wavelengths. It is scored by the component sums
//! it saves in the region, less the lookups and the grid's own cost ([`CostModel`]). The
//! best candidate is kept if it saves anything; a frame with few near pixels, or few long
//! components, keeps the direct sums.

use super::filter_bank::{FilterBank, SymmetricHessian};
use super::footprint::{FilteredSlope, RESOLVED_RATIO, harmonic_mean_square_slopes};
use super::spline::{GridError, HeightGrid};
use super::stokes::StokesWave;
use glam::DVec2;
use rayon::prelude::*;

/// Grid points per wavelength of the shortest baked harmonic.
pub const SAMPLES_PER_WAVELENGTH: f64 = 16.0;
/// The grid is read where the footprint is at most this multiple of its spacing: where the
/// shortest baked harmonic is at least `RESOLVED_RATIO` footprints long, so that the filter
/// gives every baked component the weight 1.
pub const FOOTPRINT_PER_SPACING: f64 = SAMPLES_PER_WAVELENGTH / RESOLVED_RATIO;
/// Cells beyond the read region on each side, where the periodic seam dies out: a read
/// reaches two cells beyond the box, so 16 cells remain to the seam.
pub const MARGIN_CELLS: usize = 18;
/// The most grid points a frame builds (2048² f64 points: 32 MiB per copy, three copies at
/// most while the grid is solved).
pub const MAX_NODES: usize = 2048 * 2048;
/// The spline's tension. β2 = 0, the cubic B-spline, is measured the most accurate for a
/// smooth wave: its slope error falls as h³, while with any tension it falls only as h
/// (1.2 % at β2 = 1 and 16 points per wavelength) and the curvature keeps an error of about
/// a third (docs/waves.md §7).
pub const TENSION: f64 = 0.0;

/// Footprint bins per octave in the census.
const BINS_PER_OCTAVE: f64 = 4.0;
/// The census's smallest binned footprint is 2^MIN_OCTAVE m; smaller ones join the first bin.
const MIN_OCTAVE: f64 = -16.0;
const BIN_COUNT: usize = 112;

/// The water pixels of a pass, by footprint: for each bin, how many and their bounding box in
/// site plan coordinates.
#[derive(Clone, Debug, PartialEq)]
pub struct FootprintCensus {
    bins: Vec<CensusBin>,
}

#[derive(Clone, Copy, Debug, PartialEq)]
struct CensusBin {
    count: u64,
    min: DVec2,
    max: DVec2,
}

impl Default for CensusBin {
    fn default() -> CensusBin {
        CensusBin {
            count: 0,
            min: DVec2::splat(f64::INFINITY),
            max: DVec2::splat(f64::NEG_INFINITY),
        }
    }
}

impl Default for FootprintCensus {
    fn default() -> FootprintCensus {
        FootprintCensus {
            bins: vec![CensusBin::default(); BIN_COUNT],
        }
    }
}

impl FootprintCensus {
    /// Counts `pixels` water pixels at site plan position `plan` with footprint
    /// `footprint_m` (a census may read one sample for several pixels). Footprints beyond
    /// the last bin (or not finite) are left out: no grid is read there.
    pub fn add(&mut self, plan: DVec2, footprint_m: f64, pixels: u64) {
        let Some(index) = bin_of(footprint_m) else {
            return;
        };
        let bin = &mut self.bins[index];
        bin.count += pixels;
        bin.min = bin.min.min(plan);
        bin.max = bin.max.max(plan);
    }

    /// The union of two censuses. Counts add and boxes join, so the result does not depend
    /// on how the pixels were split between threads.
    pub fn merge(mut self, other: &FootprintCensus) -> FootprintCensus {
        for (a, b) in self.bins.iter_mut().zip(&other.bins) {
            a.count += b.count;
            a.min = a.min.min(b.min);
            a.max = a.max.max(b.max);
        }
        self
    }

    /// The pixels whose footprint bin lies wholly at or below `footprint_m`: how many, their
    /// box, and the largest footprint they can have (the last such bin's upper edge).
    fn region_at_most(&self, footprint_m: f64) -> Option<Region> {
        let mut region: Option<Region> = None;
        for (index, bin) in self.bins.iter().enumerate() {
            let upper = bin_upper_edge(index);
            if upper > footprint_m {
                break;
            }
            if bin.count == 0 {
                continue;
            }
            let r = region.get_or_insert(Region {
                pixels: 0,
                min: bin.min,
                max: bin.max,
                max_footprint_m: upper,
            });
            r.pixels += bin.count;
            r.min = r.min.min(bin.min);
            r.max = r.max.max(bin.max);
            r.max_footprint_m = upper;
        }
        region
    }
}

/// 2^(q/4) for q = 0..3, the steps of a quarter octave.
const QUARTER_STEPS: [f64; 4] = [
    1.0,
    1.189_207_115_002_721,
    std::f64::consts::SQRT_2,
    1.681_792_830_507_429,
];

/// The bin (lower, upper] holding `footprint_m`, from its exponent and mantissa (no
/// logarithm: the census runs over every water sample of a pass).
fn bin_of(footprint_m: f64) -> Option<usize> {
    if !footprint_m.is_finite() {
        return None;
    }
    if footprint_m < f64::MIN_POSITIVE {
        return Some(0);
    }
    let bits = footprint_m.to_bits();
    let exponent = ((bits >> 52) & 0x7ff) as i64 - 1023;
    let mantissa = f64::from_bits((bits & ((1u64 << 52) - 1)) | (1023u64 << 52));
    let quarter = QUARTER_STEPS
        .iter()
        .filter(|&&step| mantissa > step)
        .count() as i64;
    let index = (exponent - MIN_OCTAVE as i64) * BINS_PER_OCTAVE as i64 + quarter - 1;
    match usize::try_from(index) {
        Err(_) => Some(0),
        Ok(index) => (index < BIN_COUNT).then_some(index),
    }
}

/// The largest footprint of bin `index`: 2^((index + 1)/4 + MIN_OCTAVE), exactly as
/// `bin_of` divides.
fn bin_upper_edge(index: usize) -> f64 {
    let edge = index as i64 + 1;
    let octave = edge.div_euclid(BINS_PER_OCTAVE as i64) + MIN_OCTAVE as i64;
    2f64.powi(octave as i32) * QUARTER_STEPS[edge.rem_euclid(BINS_PER_OCTAVE as i64) as usize]
}

#[derive(Clone, Copy, Debug, PartialEq)]
struct Region {
    pixels: u64,
    min: DVec2,
    max: DVec2,
    max_footprint_m: f64,
}

/// What one pixel's lookup and one grid point cost, in units of one component's filtered sum
/// with its Hessian at one pixel (the work a baked component saves). Estimated from the
/// operation counts: a component's sum is a sin/cos polynomial and about 30 multiply-adds;
/// a lookup evaluates 3 × 4 basis polynomials per axis and 80 multiply-adds over 16 control
/// points; a grid point takes a rotation (6 flops) per component and its share of the row
/// and column solves. Callgrind on `lake-wind` (docs/performance.md) counts 104
/// instructions per component and pixel for the direct sum, and the stage that reads the grid
/// 21 % cheaper with it than without.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CostModel {
    pub lookup: f64,
    pub node_per_component: f64,
    pub node_solve: f64,
}

pub const COST_MODEL: CostModel = CostModel {
    lookup: 6.0,
    node_per_component: 0.3,
    node_solve: 2.0,
};

/// The chosen grid for a frame, before its heights are baked.
#[derive(Clone, Debug, PartialEq)]
pub struct NearFieldPlan {
    pub spacing_m: f64,
    /// The number of components baked: the longest ones, by shortest harmonic.
    pub baked_components: usize,
    /// The read region: plan box and the largest footprint.
    pub region_min: DVec2,
    pub region_max: DVec2,
    pub max_footprint_m: f64,
    /// Grid points along x and y, margins included.
    pub nx: usize,
    pub ny: usize,
    /// Pixels of the census inside the region.
    pub pixels: u64,
}

/// The shortest harmonic's wavelength of a component: λ/n for its highest non-zero n.
pub fn shortest_wavelength_m(wave: &StokesWave) -> f64 {
    let order = wave
        .harmonics()
        .iter()
        .rposition(|&a| a != 0.0)
        .map_or(1, |n| n + 1);
    wave.wavelength_m() / order as f64
}

/// The components sorted for baking: longest shortest-harmonic first, ties in input order.
fn baking_order(waves: &[StokesWave]) -> Vec<usize> {
    let mut order: Vec<usize> = (0..waves.len()).collect();
    order.sort_by(|&a, &b| {
        shortest_wavelength_m(&waves[b]).total_cmp(&shortest_wavelength_m(&waves[a]))
    });
    order
}

impl NearFieldPlan {
    /// The grid that saves the most work for `waves` over the pixels of `census`, or None
    /// when no grid saves anything.
    pub fn choose(
        waves: &[StokesWave],
        census: &FootprintCensus,
        cost: &CostModel,
    ) -> Option<NearFieldPlan> {
        let order = baking_order(waves);
        let mut best: Option<(f64, NearFieldPlan)> = None;
        for (position, &index) in order.iter().enumerate() {
            let shortest = shortest_wavelength_m(&waves[index]);
            // Bake every component at least this long: ties go in together.
            if order
                .get(position + 1)
                .is_some_and(|&next| shortest_wavelength_m(&waves[next]) == shortest)
            {
                continue;
            }
            let baked = position + 1;
            let spacing_m = shortest / SAMPLES_PER_WAVELENGTH;
            if !(spacing_m.is_finite() && spacing_m > 0.0) {
                continue;
            }
            let Some(region) = census.region_at_most(FOOTPRINT_PER_SPACING * spacing_m) else {
                continue;
            };
            let cells = |extent: f64| -> Option<usize> {
                let n = (extent / spacing_m).ceil() + 1.0 + 2.0 * MARGIN_CELLS as f64;
                (n.is_finite() && n <= MAX_NODES as f64).then_some(n as usize)
            };
            let size = region.max - region.min;
            let (Some(nx), Some(ny)) = (cells(size.x), cells(size.y)) else {
                continue;
            };
            if nx.saturating_mul(ny) > MAX_NODES {
                continue;
            }
            let nodes = (nx * ny) as f64;
            let pixels = region.pixels as f64;
            let saving = pixels * (baked as f64 - cost.lookup)
                - nodes * (baked as f64 * cost.node_per_component + cost.node_solve);
            if saving > 0.0 && best.as_ref().is_none_or(|(s, _)| saving > *s) {
                best = Some((
                    saving,
                    NearFieldPlan {
                        spacing_m,
                        baked_components: baked,
                        region_min: region.min,
                        region_max: region.max,
                        max_footprint_m: region.max_footprint_m,
                        nx,
                        ny,
                        pixels: region.pixels,
                    },
                ));
            }
        }
        best.map(|(_, plan)| plan)
    }
}

/// The frame's baked grid and the filter banks of the components it leaves out.
#[derive(Clone, Debug, PartialEq)]
pub struct NearFieldGrid {
    plan: NearFieldPlan,
    /// The grid's first point, in site plan coordinates.
    origin: DVec2,
    grid: HeightGrid,
    /// The components not baked, apart by source as in the full banks.
    pub explicit_rest: FilterBank,
    pub wind_rest: FilterBank,
    /// The baked components' whole slope variance, by source (all resolved in the region).
    baked_explicit_variance: f64,
    baked_wind_variance: f64,
}

/// The filtered slopes of one point, by source, and the Hessian of their sum.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WaveSlopes {
    /// The explicit waves' part. The baked slope and Hessian (of both sources) are added
    /// here; the variances stay with their source.
    pub swell: FilteredSlope,
    pub sea: FilteredSlope,
    pub hessian: SymmetricHessian,
}

impl NearFieldGrid {
    /// Bakes `plan`'s components of `waves` at `time_s`. The first `explicit_count` of
    /// `waves` are the scene's `[[waves]]`, the rest the wind's.
    pub fn bake(
        plan: NearFieldPlan,
        waves: &[StokesWave],
        explicit_count: usize,
        time_s: f64,
    ) -> Result<NearFieldGrid, GridError> {
        if plan.nx < 4 || plan.ny < 4 {
            return Err(GridError::TooSmall(plan.nx, plan.ny));
        }
        let order = baking_order(waves);
        let (baked, rest) = order.split_at(plan.baked_components.min(order.len()));
        let origin = plan.region_min - DVec2::splat(MARGIN_CELLS as f64 * plan.spacing_m);
        let mut heights = vec![0.0; plan.nx * plan.ny];
        let baked_waves: Vec<&StokesWave> = baked.iter().map(|&i| &waves[i]).collect();
        heights
            .par_chunks_mut(plan.nx)
            .enumerate()
            .for_each(|(j, row)| {
                let y = origin.y + j as f64 * plan.spacing_m;
                for wave in &baked_waves {
                    add_row_heights(row, wave, origin.x, y, plan.spacing_m, time_s);
                }
            });
        let grid = HeightGrid::interpolating(plan.nx, plan.ny, plan.spacing_m, TENSION, &heights)?;
        // The baked components' whole slope variance, of the explicit waves or of the wind's.
        let baked_variance = |explicit: bool| -> f64 {
            baked
                .iter()
                .filter(|&&i| (i < explicit_count) == explicit)
                .map(|&i| harmonic_mean_square_slopes(&waves[i]).iter().sum::<f64>())
                .sum()
        };
        let rest_of = |explicit: bool| -> FilterBank {
            // In input order, as the full banks get them: their sort by wavelength is stable,
            // so equal wavelengths sum in the same order with and without the grid.
            let mut chosen: Vec<usize> = rest
                .iter()
                .copied()
                .filter(|&i| (i < explicit_count) == explicit)
                .collect();
            chosen.sort_unstable();
            FilterBank::new(&chosen.iter().map(|&i| waves[i]).collect::<Vec<_>>())
        };
        Ok(NearFieldGrid {
            baked_explicit_variance: baked_variance(true),
            baked_wind_variance: baked_variance(false),
            explicit_rest: rest_of(true),
            wind_rest: rest_of(false),
            origin,
            grid,
            plan,
        })
    }

    pub fn plan(&self) -> &NearFieldPlan {
        &self.plan
    }

    /// The baked slope and Hessian with the rest's filtered sums, at site plan `position`
    /// for footprint `footprint_m`, or None outside the read region.
    pub fn filtered_jet(
        &self,
        footprint_m: f64,
        position: DVec2,
        time_s: f64,
    ) -> Option<WaveSlopes> {
        self.read(footprint_m, position, time_s, true)
    }

    /// As `filtered_jet`, without the Hessian (the rest's sums then skip their curvature).
    pub fn filtered_slopes(
        &self,
        footprint_m: f64,
        position: DVec2,
        time_s: f64,
    ) -> Option<WaveSlopes> {
        self.read(footprint_m, position, time_s, false)
    }

    fn read(
        &self,
        footprint_m: f64,
        position: DVec2,
        time_s: f64,
        with_hessian: bool,
    ) -> Option<WaveSlopes> {
        // NaN (a grazing ray) is not in the region either.
        if footprint_m.is_nan() || footprint_m > self.plan.max_footprint_m {
            return None;
        }
        let inside = position.cmpge(self.plan.region_min).all()
            && position.cmple(self.plan.region_max).all();
        if !inside {
            return None;
        }
        let local = position - self.origin;
        let jet = self.grid.sample_jet(local.x, local.y);
        let (mut swell, mut sea, hessian) = if with_hessian {
            let swell = self
                .explicit_rest
                .filtered_jet(footprint_m, position, time_s);
            let sea = self.wind_rest.filtered_jet(footprint_m, position, time_s);
            let [xx, xy, yy] = jet.hessian;
            let hessian = SymmetricHessian {
                xx: xx + swell.hessian.xx + sea.hessian.xx,
                xy: xy + swell.hessian.xy + sea.hessian.xy,
                yy: yy + swell.hessian.yy + sea.hessian.yy,
            };
            (swell.slope, sea.slope, hessian)
        } else {
            (
                self.explicit_rest
                    .filtered_slope(footprint_m, position, time_s),
                self.wind_rest.filtered_slope(footprint_m, position, time_s),
                SymmetricHessian::default(),
            )
        };
        swell.gradient += DVec2::from_array(jet.gradient);
        swell.variances.resolved += self.baked_explicit_variance;
        sea.variances.resolved += self.baked_wind_variance;
        Some(WaveSlopes {
            swell,
            sea,
            hessian,
        })
    }
}

/// Adds `wave`'s heights at time `time_s` to a row of grid points starting at (`x0`, `y`),
/// `spacing_m` apart. The phase advances by a fixed rotation from point to point, so a row
/// takes one sin/cos per component; rounding grows by about 10⁻¹⁶ per step, under 10⁻¹¹
/// over the longest possible row.
fn add_row_heights(
    row: &mut [f64],
    wave: &StokesWave,
    x0: f64,
    y: f64,
    spacing_m: f64,
    time_s: f64,
) {
    let k = wave.wave_vector();
    let theta = k.x * x0 + k.y * y - wave.angular_frequency() * time_s + wave.phase_rad();
    let (mut sin, mut cos) = theta.sin_cos();
    let (step_sin, step_cos) = (k.x * spacing_m).sin_cos();
    let [a1, a2, a3] = wave.harmonics();
    for h in row.iter_mut() {
        // cos 2θ = 2c² − 1, cos 3θ = c(4c² − 3).
        let c2 = cos * cos;
        *h += a1 * cos + a2 * (2.0 * c2 - 1.0) + a3 * cos * (4.0 * c2 - 3.0);
        (sin, cos) = (
            sin * step_cos + cos * step_sin,
            cos * step_cos - sin * step_sin,
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::waves::spectrum::{SpectrumKind, WindSpec, wind_waves};
    use crate::waves::stokes::StokesWaveSpec;

    const SITE: DVec2 = DVec2::new(512_000.0, 6_480_000.0);

    /// Two explicit Stokes waves (orders 3 and 2), then a 23-component wind sea.
    fn waves() -> (Vec<StokesWave>, usize) {
        let mut waves = Vec::new();
        for (amplitude_m, wavelength_m, order, direction_deg) in
            [(0.2, 31.0, 3, 75.0), (0.05, 9.0, 2, 120.0)]
        {
            let spec = StokesWaveSpec {
                amplitude_m,
                wavelength_m,
                direction_deg,
                phase_deg: 30.0,
                order,
            };
            waves.push(StokesWave::new(&spec, 15.0).unwrap().0);
        }
        let sea = wind_waves(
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
        .unwrap();
        waves.extend(sea.components);
        (waves, 2)
    }

    /// A view over a 60 m × 40 m stretch of water whose footprint grows with distance, as a
    /// camera's does: 5 mm at the near edge, 5 m at the far one.
    fn census() -> FootprintCensus {
        let mut census = FootprintCensus::default();
        for j in 0..400 {
            for i in 0..600 {
                let plan = SITE + DVec2::new(i as f64 * 0.1, j as f64 * 0.1);
                census.add(plan, 0.005 * 1000f64.powf(j as f64 / 399.0), 1);
            }
        }
        census
    }

    #[test]
    fn the_census_bins_contain_their_footprints_and_merge_in_any_order() {
        let mut footprints = vec![-1.0, 0.0, 1e-9, 0.01, 0.0625, 0.3, 1.0, 17.0];
        footprints.extend((0..BIN_COUNT).map(bin_upper_edge));
        footprints.extend((0..BIN_COUNT).map(|i| bin_upper_edge(i) * (1.0 + f64::EPSILON)));
        footprints.extend((0..10_000).map(|i| 1e-5 * 1.0021f64.powi(i)));
        for footprint in footprints {
            let Some(index) = bin_of(footprint) else {
                assert!(footprint > bin_upper_edge(BIN_COUNT - 1), "{footprint}");
                continue;
            };
            assert!(footprint <= bin_upper_edge(index), "{footprint}");
            assert!(
                index == 0 || footprint > bin_upper_edge(index - 1),
                "{footprint}"
            );
        }
        // 4 bins per octave from 2⁻¹⁶ m: bin 63 ends at 1 m.
        assert_eq!(bin_upper_edge(63), 1.0);
        assert!((bin_upper_edge(64) / 2f64.powf(0.25) - 1.0).abs() < 1e-15);
        assert_eq!(bin_of(f64::INFINITY), None);
        assert_eq!(bin_of(f64::NAN), None);
        assert_eq!(bin_of(1e9), None);
        let (mut a, mut b) = (FootprintCensus::default(), FootprintCensus::default());
        a.add(DVec2::new(1.0, 2.0), 0.1, 1);
        b.add(DVec2::new(-3.0, 5.0), 0.1, 1);
        b.add(DVec2::new(0.0, 0.0), 4.0, 1);
        assert_eq!(a.clone().merge(&b), b.clone().merge(&a));
        let region = a.merge(&b).region_at_most(0.2).unwrap();
        assert_eq!(region.pixels, 2);
        assert_eq!(
            (region.min, region.max),
            (DVec2::new(-3.0, 2.0), DVec2::new(1.0, 5.0))
        );
    }

    #[test]
    fn no_grid_where_it_saves_nothing() {
        let (waves, _) = waves();
        assert_eq!(
            NearFieldPlan::choose(&waves, &FootprintCensus::default(), &COST_MODEL),
            None
        );
        // Only far water: nothing is fully resolved at the grid's spacing.
        let mut far = FootprintCensus::default();
        for i in 0..10_000 {
            far.add(SITE + DVec2::new(i as f64, 0.0), 5.0, 1);
        }
        assert_eq!(NearFieldPlan::choose(&waves, &far, &COST_MODEL), None);
        assert_eq!(NearFieldPlan::choose(&[], &census(), &COST_MODEL), None);
    }

    /// Hall & Meyer's (1976) bounds for the cubic spline, per harmonic of amplitude a and wave
    /// number κ on a grid of spacing h: slope a κ (κh)³/24, curvature a κ² · 3(κh)²/8. The
    /// tensor product adds the other axis's error once more, hence the factor of 2.
    fn interpolation_bounds(waves: &[StokesWave], plan: &NearFieldPlan) -> (f64, f64, usize) {
        let (mut slope, mut curvature, mut baked) = (0.0, 0.0, 0);
        for wave in waves {
            if shortest_wavelength_m(wave) < SAMPLES_PER_WAVELENGTH * plan.spacing_m * (1.0 - 1e-12)
            {
                continue;
            }
            baked += 1;
            for (n, a) in wave.harmonics().iter().enumerate() {
                let kappa = (n + 1) as f64 * wave.wave_number();
                let kh = kappa * plan.spacing_m;
                slope += 2.0 * a * kappa * kh.powi(3) / 24.0;
                curvature += 2.0 * a * kappa * kappa * 3.0 * kh * kh / 8.0;
            }
        }
        (slope, curvature, baked)
    }

    #[test]
    fn the_grid_gives_the_direct_filtered_sums_within_the_spline_bounds() {
        let (waves, explicit_count) = waves();
        let plan = NearFieldPlan::choose(&waves, &census(), &COST_MODEL).expect("a plan");
        assert!(plan.max_footprint_m <= FOOTPRINT_PER_SPACING * plan.spacing_m);
        let (slope_bound, curvature_bound, baked) = interpolation_bounds(&waves, &plan);
        assert_eq!(baked, plan.baked_components);
        assert!(baked >= 4 && baked < waves.len(), "{plan:?}");
        let time_s = 7.5;
        let grid = NearFieldGrid::bake(plan.clone(), &waves, explicit_count, time_s).unwrap();
        let explicit = FilterBank::new(&waves[..explicit_count]);
        let wind = FilterBank::new(&waves[explicit_count..]);
        let (mut worst_slope, mut worst_curvature) = (0.0f64, 0.0f64);
        for k in 0..2000 {
            let t = (k as f64 * 0.618_034).fract();
            let s = (k as f64 * 0.754_878).fract();
            let p = plan.region_min + (plan.region_max - plan.region_min) * DVec2::new(t, s);
            let footprint = plan.max_footprint_m * (k % 7) as f64 / 6.0;
            let near = grid.filtered_jet(footprint, p, time_s).expect("inside");
            // The slope-only reading gives the same slopes and variances.
            let slopes = grid.filtered_slopes(footprint, p, time_s).expect("inside");
            assert_eq!((slopes.swell, slopes.sea), (near.swell, near.sea));
            let (swell, sea) = (
                explicit.filtered_jet(footprint, p, time_s),
                wind.filtered_jet(footprint, p, time_s),
            );
            let direct = swell.slope.gradient + sea.slope.gradient;
            worst_slope =
                worst_slope.max((near.swell.gradient + near.sea.gradient - direct).length());
            let h = &near.hessian;
            let d = [
                h.xx - swell.hessian.xx - sea.hessian.xx,
                h.xy - swell.hessian.xy - sea.hessian.xy,
                h.yy - swell.hessian.yy - sea.hessian.yy,
            ];
            worst_curvature = worst_curvature.max(d.iter().fold(0.0f64, |m, v| m.max(v.abs())));
            // The variances by source are the direct ones.
            for (a, b) in [(near.swell, swell.slope), (near.sea, sea.slope)] {
                assert!((a.variances.resolved - b.variances.resolved).abs() < 1e-12);
                assert!((a.variances.unresolved - b.variances.unresolved).abs() < 1e-12);
            }
        }
        eprintln!(
            "{plan:?}\nslope error {worst_slope:.2e} (bound {slope_bound:.2e}), Hessian \
             {worst_curvature:.2e} (bound {curvature_bound:.2e})"
        );
        assert!(worst_slope <= slope_bound, "{worst_slope} > {slope_bound}");
        assert!(worst_curvature <= curvature_bound);
        // Outside the box or beyond the footprint the direct sums take over.
        let inside = plan.region_min;
        assert!(grid.filtered_jet(0.0, inside, time_s).is_some());
        assert!(
            grid.filtered_jet(plan.max_footprint_m * 1.01, inside, time_s)
                .is_none()
        );
        assert!(grid.filtered_jet(f64::NAN, inside, time_s).is_none());
        let outside = plan.region_min - DVec2::new(0.01, 0.0);
        assert!(grid.filtered_jet(0.0, outside, time_s).is_none());
    }

    /// The grid's samples are the baked components' heights: the rotation from point to point
    /// keeps the phase of a georeferenced site.
    #[test]
    fn the_baked_heights_are_the_components_heights() {
        let (waves, explicit_count) = waves();
        let plan = NearFieldPlan::choose(&waves, &census(), &COST_MODEL).unwrap();
        let grid = NearFieldGrid::bake(plan.clone(), &waves, explicit_count, 2.0).unwrap();
        let baked: Vec<usize> = baking_order(&waves)[..plan.baked_components].to_vec();
        let mut worst = 0.0f64;
        for (i, j) in [
            (0, 0),
            (plan.nx - 1, 0),
            (17, 9),
            (plan.nx - 1, plan.ny - 1),
        ] {
            let p = grid.origin + DVec2::new(i as f64, j as f64) * plan.spacing_m;
            let local = p - grid.origin;
            let spline = grid.grid.sample_jet(local.x, local.y).height;
            let direct: f64 = baked.iter().map(|&w| waves[w].height(p, 2.0)).sum();
            worst = worst.max((spline - direct).abs());
        }
        assert!(worst < 1e-9, "{worst}");
        // The wave lengths are what the spacing was chosen from.
        let shortest = baked
            .iter()
            .map(|&w| shortest_wavelength_m(&waves[w]))
            .fold(f64::INFINITY, f64::min);
        assert!((shortest / plan.spacing_m - SAMPLES_PER_WAVELENGTH).abs() < 1e-9);
    }
}
