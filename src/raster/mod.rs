//! Scan conversion of the scene into a G-buffer.
//!
//! How it works (see docs/design.md for the why):
//! 1. every triangle is transformed to homogeneous pixel coordinates by the camera's K·R
//!    matrix and clipped there against the near plane and a guard band (`clip`);
//! 2. survivors are snapped to 1/256 pixel and set up as integer edge functions with the
//!    top-left rule (`setup`), then binned to full-width bands of rows in submission order;
//! 3. bands are scan-converted in parallel (`bands`): one sample per pixel at the given offset
//!    (the pixel centre unless supersampling), depth-tested on 1/w into a visibility buffer;
//! 4. attributes of the surviving triangles are interpolated perspective-correctly into the
//!    G-buffer (`gbuffer`), and the water plane fills in where it is the nearest surface
//!    (`water_plane`).
//!
//! The output does not depend on the number of threads: each pixel is owned by one band and
//! each band draws its triangles in submission order. This module knows nothing of light.

pub mod bands;
pub mod clip;
pub mod coverage;
pub mod disk_coverage;
pub mod gbuffer;
pub mod mirror;
pub mod scene;
pub mod setup;
pub mod shadow_map;
pub mod water_plane;

use crate::camera::PinholeCamera;
use bands::{Fragment, bin, scan_convert};
use clip::{ClipPlanes, ClipVertex, clip_triangle};
pub use coverage::Coverage;
use gbuffer::{GBuffer, VisSample};
use glam::{Vec2, Vec3};
use rayon::prelude::*;
pub use scene::{RasterScene, RasterTriangle};
use setup::{FIXED_ONE, TriangleSetup};
pub use shadow_map::SunShadows;
pub use water_plane::WaterPlane;

/// Projects, clips and sets up every triangle of `scene` for one sample offset.
pub fn setup_triangles(
    scene: &RasterScene,
    camera: &PinholeCamera,
    sample_offset: Vec2,
) -> Vec<TriangleSetup> {
    let all: Vec<u32> = (0..scene.triangles.len() as u32).collect();
    setup_triangles_of(scene, camera, sample_offset, &all)
}

/// The triangle `index` of `scene` through K·R, clipped: up to 7 polygon corners.
fn clipped(
    scene: &RasterScene,
    clip_from_render: &glam::DMat3,
    planes: &ClipPlanes,
    index: u32,
) -> clip::ClippedPolygon {
    let triangle = &scene.triangles[index as usize];
    let corners: [ClipVertex; 3] = std::array::from_fn(|k| {
        let mut bary = Vec3::ZERO;
        bary[k] = 1.0;
        ClipVertex {
            clip: *clip_from_render * scene.positions[triangle.vertices[k] as usize].as_dvec3(),
            source_bary: bary,
        }
    });
    clip_triangle(corners, planes)
}

/// As [`setup_triangles`], for the triangles `indices` of `scene` (in their order): a tile's
/// share of the frame ([`triangle_rows`]).
pub fn setup_triangles_of(
    scene: &RasterScene,
    camera: &PinholeCamera,
    sample_offset: Vec2,
    indices: &[u32],
) -> Vec<TriangleSetup> {
    let clip_from_render = camera.clip_from_render().as_dmat3();
    let planes = ClipPlanes::for_image(camera.width(), camera.height());
    let offset = fixed_offset(sample_offset);
    // `collect` keeps the sequential order for any rayon iterator, so the setups come out in
    // submission order whatever the thread count.
    indices
        .par_iter()
        .flat_map_iter(|&index| {
            let polygon = clipped(scene, &clip_from_render, &planes, index);
            (1..polygon.len.saturating_sub(1)).filter_map(move |k| {
                let v = polygon.as_slice();
                TriangleSetup::new(
                    [v[0], v[k], v[k + 1]],
                    index,
                    offset,
                    camera.width(),
                    camera.height(),
                )
            })
        })
        .collect()
}

/// The frame rows each triangle of `scene` may cover a sample in, at any sample offset
/// (`None`: none): a frame sorts its triangles into tiles once for all its passes, and each
/// tile's pass sets up only its own.
pub fn triangle_rows(scene: &RasterScene, camera: &PinholeCamera) -> Vec<Option<(u32, u32)>> {
    let clip_from_render = camera.clip_from_render().as_dmat3();
    let planes = ClipPlanes::for_image(camera.width(), camera.height());
    let height = camera.height();
    (0..scene.triangles.len() as u32)
        .into_par_iter()
        .map(|index| {
            let polygon = clipped(scene, &clip_from_render, &planes, index);
            let v = polygon.as_slice();
            (1..polygon.len.saturating_sub(1))
                .filter_map(|k| TriangleSetup::rows_at_any_offset(&[v[0], v[k], v[k + 1]], height))
                .reduce(|a, b| (a.0.min(b.0), a.1.max(b.1)))
                .map(|(a, b)| (a as u32, b as u32))
        })
        .collect()
}

/// Scan-converts `setups` into a visibility buffer of `width` samples per row over the frame
/// rows `y0 .. y0 + height` (the nearest fragment per pixel).
pub fn visibility_into(
    setups: &[TriangleSetup],
    width: u32,
    (y0, height): (u32, u32),
    sample_offset: Vec2,
    buffer: &mut [VisSample],
    after_band: &(dyn Fn() + Sync),
) {
    let bins = bin(setups, y0, height);
    buffer.par_iter_mut().for_each(|v| *v = VisSample::EMPTY);
    scan_convert(
        setups,
        &bins,
        width,
        y0,
        fixed_offset(sample_offset),
        buffer,
        |pixel: &mut VisSample, f: &Fragment| {
            // Strictly nearer wins, so the first of two equal depths (in submission order) stays.
            if f.inv_w > pixel.inv_w {
                *pixel = VisSample {
                    inv_w: f.inv_w,
                    source: f.source,
                    bary: f.bary,
                };
            }
        },
        after_band,
    );
}

/// Buffers reused from one raster pass to the next, over a frame's rows (a tile, or the
/// whole frame).
pub struct RasterTarget {
    pub visibility: Vec<VisSample>,
    pub gbuffer: GBuffer,
}

impl RasterTarget {
    /// Buffers for a whole frame of `width` × `height`.
    pub fn new(width: u32, height: u32) -> RasterTarget {
        RasterTarget::for_rows(width, 0..height)
    }

    /// Buffers for the frame rows `rows`, `width` samples each.
    pub fn for_rows(width: u32, rows: std::ops::Range<u32>) -> RasterTarget {
        let mut target = RasterTarget {
            visibility: Vec::new(),
            gbuffer: GBuffer {
                width,
                height: 0,
                y0: 0,
                samples: Vec::new(),
            },
        };
        target.set_rows(rows);
        target
    }

    /// Moves the buffers to the frame rows `rows` (same width), reusing their memory.
    pub fn set_rows(&mut self, rows: std::ops::Range<u32>) {
        let n = self.gbuffer.width as usize * rows.len();
        self.visibility.resize(n, VisSample::EMPTY);
        self.gbuffer.samples.resize(n, gbuffer::GSample::SKY);
        self.gbuffer.y0 = rows.start;
        self.gbuffer.height = rows.len() as u32;
    }

    /// The bytes these buffers take per sample.
    pub const BYTES_PER_SAMPLE: usize =
        std::mem::size_of::<VisSample>() + std::mem::size_of::<gbuffer::GSample>();
}

/// The whole raster stage for one sample offset: meshes, then the water plane.
pub fn render_gbuffer(
    scene: &RasterScene,
    camera: &PinholeCamera,
    sample_offset: Vec2,
    water: Option<&WaterPlane>,
    after_band: &(dyn Fn() + Sync),
) -> GBuffer {
    let mut target = RasterTarget::new(camera.width(), camera.height());
    render_gbuffer_into(scene, camera, sample_offset, water, &mut target, after_band);
    target.gbuffer
}

/// As [`render_gbuffer`], into reused buffers.
pub fn render_gbuffer_into(
    scene: &RasterScene,
    camera: &PinholeCamera,
    sample_offset: Vec2,
    water: Option<&WaterPlane>,
    target: &mut RasterTarget,
    after_band: &(dyn Fn() + Sync),
) {
    target.set_rows(0..camera.height());
    let setups = setup_triangles(scene, camera, sample_offset);
    draw_setups(
        scene,
        camera,
        sample_offset,
        water,
        &setups,
        target,
        after_band,
    );
}

/// The raster stage for one sample offset over the rows of `target` (a tile), drawing the
/// triangles `triangles` of `scene` (the tile's, from [`triangle_rows`]): the same samples
/// as [`render_gbuffer_into`] gives those rows.
pub fn render_rows_into(
    scene: &RasterScene,
    camera: &PinholeCamera,
    sample_offset: Vec2,
    water: Option<&WaterPlane>,
    triangles: &[u32],
    target: &mut RasterTarget,
    after_band: &(dyn Fn() + Sync),
) {
    let setups = setup_triangles_of(scene, camera, sample_offset, triangles);
    draw_setups(
        scene,
        camera,
        sample_offset,
        water,
        &setups,
        target,
        after_band,
    );
}

fn draw_setups(
    scene: &RasterScene,
    camera: &PinholeCamera,
    sample_offset: Vec2,
    water: Option<&WaterPlane>,
    setups: &[TriangleSetup],
    target: &mut RasterTarget,
    after_band: &(dyn Fn() + Sync),
) {
    let g = &target.gbuffer;
    visibility_into(
        setups,
        camera.width(),
        (g.y0, g.height),
        sample_offset,
        &mut target.visibility,
        after_band,
    );
    gbuffer::resolve_into(&target.visibility, scene, &mut target.gbuffer);
    if let Some(water) = water {
        water_plane::fill_water(&mut target.gbuffer, camera, sample_offset, water);
    }
}

/// Number of bands `render_gbuffer` reports through `after_band`.
pub fn band_count(height: u32) -> u64 {
    (height as usize).div_ceil(bands::BAND_ROWS) as u64
}

/// A sample offset in [0, 1)² as fixed-point units inside the pixel.
fn fixed_offset(offset: Vec2) -> (i64, i64) {
    let to_fixed = |v: f32| ((v as f64 * FIXED_ONE as f64).round() as i64).clamp(0, FIXED_ONE - 1);
    (to_fixed(offset.x), to_fixed(offset.y))
}

/// Sample offsets inside the pixel for `n` samples: the centre for one sample; otherwise
/// points of the R2 low-discrepancy sequence (Roberts 2018), which stratifies well for any n,
/// each paired with its point reflection through the pixel centre (and the centre itself
/// for odd n). The pairing makes the mean offset exactly the centre: a plain prefix of R2 is
/// not centred (its first two points average (0.38, 0.29)), which shifts the whole image by a
/// fraction of a pixel that depends on n, so that 2 samples were measured further from a
/// 64-sample reference than 1 sample. Same on every run.
pub fn sample_offsets(n: u32) -> Vec<Vec2> {
    let centre = Vec2::splat(0.5);
    if n <= 1 {
        return vec![centre];
    }
    // The plastic number's powers give the R2 generators.
    let g = 1.324_717_957_244_746_f64;
    let (a1, a2) = (1.0 / g, 1.0 / (g * g));
    let mut offsets = Vec::with_capacity(n as usize);
    if n % 2 == 1 {
        offsets.push(centre);
    }
    // R2 point 0 is the centre itself, so the pairs start at point 1.
    for i in 1..=(n / 2) {
        let x = (0.5 + a1 * f64::from(i)).fract();
        let y = (0.5 + a2 * f64::from(i)).fract();
        // Reflected through the centre. 1 − x leaves [0, 1) only for x = 0, which the
        // irrational generators never give for i ≥ 1.
        offsets.push(Vec2::new(x as f32, y as f32));
        offsets.push(Vec2::new((1.0 - x) as f32, (1.0 - y) as f32));
    }
    offsets
}
