//! Bump mapping of the water by the wave field (paper eqs. 16–17, corrected; physics.md §7),
//! filtered by each sample's footprint on the water.
//!
//! The geometry stays the flat plane (or the TIN's water faces); only the shading normal
//! moves. A pixel at distance d whose ray meets the water at cosine μ_v (with the vertical)
//! covers about d/f across and d/(f μ_v) along the view on the water, f the focal length in
//! pixels: the larger axis, L = d/(f μ_v), is the footprint that decides which waves the
//! pixel resolves (`waves::footprint`). Resolved waves tilt the normal; the slope variance of
//! the rest goes to the glint lobe of the sun's reflection, so that far water neither
//! aliases nor loses the sun's glitter (the geometry-to-BRDF hand-off of Bruneton et al.
//! 2010). The footprint is computed from the camera in closed form, which for a plane is what
//! G-buffer position derivatives between neighbouring pixels would give.

use super::wave_jets::{PixelWaveJets, SampleSlope};
use crate::camera::PinholeCamera;
use crate::raster::gbuffer::{GBuffer, SurfaceKind};
use crate::waves::footprint::FilteredSlope;
use crate::waves::frame_waves::FrameWaves;
use crate::waves::near_field::FootprintCensus;
use glam::{DVec2, DVec3};
use rayon::prelude::*;

/// Below this view cosine the footprint stops growing: a ray grazing the water at the
/// horizon would otherwise give an infinite footprint (and, rightly, resolve nothing).
const MIN_FOOTPRINT_COSINE: f64 = 1e-4;

/// The larger axis of a sample's footprint on horizontal water [m], for a sample at `position`
/// (render space: camera at the origin) and a camera of focal length `focal_px`.
pub fn footprint_m(position: DVec3, focal_px: f64) -> f64 {
    let distance = position.length();
    let mu = (position.z.abs() / distance).max(MIN_FOOTPRINT_COSINE);
    distance / (focal_px * mu)
}

/// Tilts every water sample's normal by the resolved waves of the frame and stores the
/// unresolved slope variance for the glint lobe.
///
/// `waves` has the scene's `[[waves]]` and the components drawn from the wind's spectrum
/// (and the near field's grid of the long ones, `waves::near_field`); `wind_slope_variance`
/// is the whole wind sea's mean-square slope by Cox–Munk's fit. The wind's components are
/// only its long-wave part: the lobe gets what the pixel does not resolve of the whole,
/// σ²_CM − σ²_resolved(wind) (physics.md §6.2), but never less than the wind components'
/// own unresolved part (at light wind they alone can exceed Cox–Munk's total,
/// docs/waves.md). The explicit waves (a swell) are not part of Cox–Munk's fit: their
/// unresolved part is added on top.
///
/// With `jets`, a sample whose pixel has one takes its slope from the pixel's expansion
/// (`wave_jets`); the others sum the components at their own footprint.
pub fn bump_water_normals(
    gbuffer: &mut GBuffer,
    camera: &PinholeCamera,
    waves: &FrameWaves,
    wind_slope_variance: Option<f64>,
    jets: Option<&PixelWaveJets>,
) {
    if waves.is_flat() && wind_slope_variance.is_none() {
        return;
    }
    let camera_site = camera.position_site();
    let focal_px = camera.focal_px();
    let width = gbuffer.width as usize;
    let y0 = gbuffer.y0 as usize;
    gbuffer
        .samples
        .par_chunks_mut(width)
        .enumerate()
        .for_each(|(row_index, row)| {
            let y = y0 + row_index;
            for (x, g) in row.iter_mut().enumerate() {
                if g.kind != SurfaceKind::Water {
                    continue;
                }
                let position = g.position.as_dvec3();
                let from_jet =
                    jets.and_then(|j| j.slope_at(x as u32, y as u32, g.position.truncate()));
                let slope = from_jet.unwrap_or_else(|| {
                    let footprint = footprint_m(position, focal_px);
                    let site = camera_site + position;
                    let plan = DVec2::new(site.x, site.y);
                    let slopes = waves.filtered_jet(footprint, plan);
                    SampleSlope {
                        gradient: slopes.swell.gradient + slopes.sea.gradient,
                        slope_variance: unresolved_slope_variance(
                            &slopes.swell,
                            &slopes.sea,
                            wind_slope_variance,
                        ),
                        footprint_m: footprint,
                        hessian: [slopes.hessian.xx, slopes.hessian.xy, slopes.hessian.yy],
                    }
                });
                let spread =
                    footprint_spread(slope.hessian, position, focal_px, waves.samples_per_pixel);
                g.normal = bumped_normal(slope.gradient, position).as_vec3();
                g.slope_variance = (slope.slope_variance + spread) as f32;
                g.footprint_m = slope.footprint_m as f32;
            }
        });
}

/// The slope variance the glint lobe gets: the explicit waves' unresolved part, plus the
/// wind's: what the pixel does not resolve of Cox–Munk's total, but never less than the
/// wind components' own unresolved part (see `bump_water_normals`).
pub fn unresolved_slope_variance(
    swell: &FilteredSlope,
    sea: &FilteredSlope,
    wind_slope_variance: Option<f64>,
) -> f64 {
    let wind_unresolved = match wind_slope_variance {
        Some(total) => (total - sea.variances.resolved).max(sea.variances.unresolved),
        None => sea.variances.unresolved,
    };
    swell.variances.unresolved + wind_unresolved
}

/// The mean-square spread of the resolved slope over a sample's share of its pixel's
/// footprint: what a point sample of the bumped normal misses. Over the share, the slope
/// moves by H·δ (H = ∇∇η of the resolved waves, δ the offset from the sample), δ uniform over
/// a cell of the footprint's 1/N (N samples per pixel): d/(f μ_v √N) along the view and
/// d/(f √N) across it, of variance length²/12 per axis. The slopes' covariance is H Σ_δ H;
/// its trace joins the glint lobe's Gaussian. Without it the sun's reflection in resolved
/// waves is the disk's narrow lobe at one point a sample, tiny glints the samples hit or miss
/// — noise at every resolution, its mean right, its picture not (issue #18). This is the
/// curvature filtering of normal maps (Kaplanyan et al. 2016, "Filtering distributions of
/// normals for shading antialiasing"), from the waves' exact Hessian.
pub fn footprint_spread(
    hessian: [f64; 3],
    position: DVec3,
    focal_px: f64,
    samples_per_pixel: u32,
) -> f64 {
    let distance = position.length();
    let plan = DVec2::new(position.x, position.y);
    if !(distance > 0.0 && focal_px > 0.0) || plan.length_squared() == 0.0 {
        return 0.0;
    }
    let mu = (position.z.abs() / distance).max(MIN_FOOTPRINT_COSINE);
    let along = plan.normalize();
    let across = DVec2::new(-along.y, along.x);
    let share = f64::from(samples_per_pixel.max(1));
    let (length_along, length_across) = (distance / (focal_px * mu), distance / focal_px);
    let [xx, xy, yy] = hessian;
    let times = |d: DVec2| DVec2::new(xx * d.x + xy * d.y, xy * d.x + yy * d.y);
    let spread = (length_along * length_along * times(along).length_squared()
        + length_across * length_across * times(across).length_squared())
        / (12.0 * share);
    if spread.is_finite() { spread } else { 0.0 }
}

/// The unit normal of the water tilted by `slope`, seen from the camera at the origin from
/// the sample at `position`.
pub fn bumped_normal(slope: DVec2, position: DVec3) -> DVec3 {
    let normal = DVec3::new(-slope.x, -slope.y, 1.0).normalize();
    // A resolved facet turned away from the camera cannot be seen from it (the wave in
    // front hides it): keep the normal just facing the camera, tilted no further.
    let to_camera = -position.normalize();
    let facing = normal.dot(to_camera);
    if facing >= 1e-3 {
        return normal;
    }
    let vertical_facing = to_camera.z.max(1e-6);
    let t = ((1e-3 - facing) / (vertical_facing - facing)).clamp(0.0, 1.0);
    normal.lerp(DVec3::Z, t).normalize()
}

/// Pixels between the samples the census reads, along each axis.
pub const CENSUS_STRIDE: usize = 4;

/// The census of a pass's water samples by footprint, in site plan coordinates: what the
/// near field's grid is planned from (`waves::near_field`). It reads every
/// [`CENSUS_STRIDE`]-th sample of every such row, each standing for the stride² pixels
/// around it: reading the whole G-buffer took as long as baking the grid. A box found
/// this way may miss the region's outermost pixels; those sum their waves directly. The
/// rows read are the frame's every stride-th, whatever rows `gbuffer` holds, so that the
/// censuses of a frame's tiles merge into the whole frame's.
pub fn footprint_census(gbuffer: &GBuffer, camera: &PinholeCamera) -> FootprintCensus {
    let camera_site = camera.position_site();
    let focal_px = camera.focal_px();
    let width = camera.width() as usize;
    let weight = (CENSUS_STRIDE * CENSUS_STRIDE) as u64;
    let skip = (CENSUS_STRIDE - gbuffer.y0 as usize % CENSUS_STRIDE) % CENSUS_STRIDE;
    gbuffer
        .samples
        .par_chunks(width)
        .skip(skip)
        .step_by(CENSUS_STRIDE)
        .fold(FootprintCensus::default, |mut census, row| {
            for g in row.iter().step_by(CENSUS_STRIDE) {
                if g.kind != SurfaceKind::Water {
                    continue;
                }
                let position = g.position.as_dvec3();
                let site = camera_site + position;
                let plan = DVec2::new(site.x, site.y);
                census.add(plan, footprint_m(position, focal_px), weight);
            }
            census
        })
        .reduce(FootprintCensus::default, |a, b| a.merge(&b))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The spread against the slopes' actual variance over the sample's cell, for one
    /// resolved sinusoid η = a cos(k·p) in several directions and phases and for 1, 4 and 16
    /// samples a pixel: the cell's slopes −a k sin(k·(p₀ + δ)), δ on a fine grid over the
    /// cell, have the variance tr(HΣH) to leading order in k·ℓ (ℓ the cell's size; 0.04 here,
    /// so within 1 %).
    #[test]
    fn the_spread_is_the_slopes_variance_over_the_cell() {
        let (amplitude, wavelength, focal_px) = (0.05, 20.0, 1000.0);
        let k = std::f64::consts::TAU / wavelength;
        // A sample 20 m ahead and 3 m below the camera: its plan direction is +y.
        let position = DVec3::new(0.0, 20.0, -3.0);
        let distance = position.length();
        let mu = 3.0 / distance;
        for samples in [1u32, 4, 16] {
            let shrink = f64::from(samples).sqrt();
            let (along, across) = (
                distance / (focal_px * mu) / shrink,
                distance / focal_px / shrink,
            );
            for angle_deg in [0.0f64, 35.0, 90.0] {
                let direction =
                    DVec2::new(angle_deg.to_radians().sin(), angle_deg.to_radians().cos());
                let wave = direction * k;
                for phase in [0.3f64, 1.0, 2.5] {
                    // p₀ with k·p₀ = phase.
                    let p0 = direction * (phase / k);
                    let c = (wave.dot(p0)).cos();
                    let hessian = [
                        -amplitude * c * wave.x * wave.x,
                        -amplitude * c * wave.x * wave.y,
                        -amplitude * c * wave.y * wave.y,
                    ];
                    let spread = footprint_spread(hessian, position, focal_px, samples);
                    let n = 64;
                    let (mut sum, mut sum2) = (DVec2::ZERO, 0.0);
                    for i in 0..n {
                        for j in 0..n {
                            let u = (i as f64 + 0.5) / n as f64 - 0.5;
                            let v = (j as f64 + 0.5) / n as f64 - 0.5;
                            // Across is x, along is y (the plan direction).
                            let p = p0 + DVec2::new(u * across, v * along);
                            let slope = -wave * (amplitude * wave.dot(p).sin());
                            sum += slope;
                            sum2 += slope.length_squared();
                        }
                    }
                    let count = (n * n) as f64;
                    let variance = sum2 / count - (sum / count).length_squared();
                    assert!(
                        (spread / variance - 1.0).abs() < 0.01,
                        "{samples} spp, {angle_deg}°, phase {phase}: spread {spread:e} against {variance:e}"
                    );
                }
            }
        }
    }
}
