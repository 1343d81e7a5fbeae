//! One frame, rendered as tiles: bands of rows, each a pure function of (the prepared scene,
//! the frame's setup, its rows), handed to a [`Film`] in row order.
//!
//! Why tiles: a frame's working memory (visibility buffer, G-buffer, the mirrored view,
//! wave jets, radiance: about 200 bytes a sample) then grows with the tile, not with the
//! image, so a 16384² poster renders in the memory of a small frame; and two cores share the
//! work by whole tiles, which need no locks.
//!
//! What must not depend on the tiles (docs/design.md): every pixel's value. Three things a
//! pass reads are not local to its tile, and the frame fixes them before any tile is
//! shaded:
//! - the shadow maps are fitted to every surface the frame sees, directly or in the water's
//!   mirror; and the near field's wave grid is planned from the census of the frame's water
//!   pixels by footprint. A *pre-pass* scan-converts the frame's first sample offset tile by
//!   tile (no shading) and gathers both as order-independent censuses (bounds, extremes,
//!   integer counts);
//! - a wave-tilted water sample looks up its reflection elsewhere in the mirrored view. The
//!   frame bounds how far (`mirror_reach_rows`, from its waves' steepest slope), and each
//!   tile's mirrored pass covers its rows and that reach on either side.

use super::film::{Film, FilmTile, Pass};
use super::{PreparedScene, RenderSettings};
use crate::raster::gbuffer::{GBuffer, SurfaceKind};
use crate::raster::{self, Coverage, RasterTarget, SunShadows, shadow_map::ShadowReceivers};
use crate::shade::{self, PixelSkyLobes, SunOnWater};
use crate::water_surface;
use crate::water_surface::wave_jets::PixelWaveJets;
use crate::waves::frame_waves::FrameWaves;
use crate::waves::near_field::{COST_MODEL, FootprintCensus, NearFieldGrid, NearFieldPlan};
use glam::Vec2;
use rayon::prelude::*;
use std::ops::Range;

/// Rows of a tile are a multiple of the rasterizer's bands.
const TILE_ALIGN: u32 = raster::bands::BAND_ROWS as u32;

/// Samples a tile holds when the caller does not choose: about 128 k, so that the tiles in
/// flight stay within a few tens of megabytes at any width, and a 1080p frame has 17 tiles
/// to share between cores.
const TILE_SAMPLES: u32 = 1 << 17;

/// How a frame is cut into tiles. The image does not depend on it.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Tiling {
    /// Rows per tile (rounded up to a multiple of 16; the last tile may be shorter). `None`:
    /// chosen from the frame's width and its mirror's reach.
    pub tile_rows: Option<u32>,
    /// How far (rows) a reflection lookup may land from its sample's row; `None`: the
    /// frame's bound from its waves ([`mirror_reach_rows`]). Tests set the image's height
    /// (no bound) to check that the bound cuts no lookup.
    pub mirror_reach_rows: Option<u32>,
}

/// Rows per tile of a frame of `prepared` cut as `tiling` says.
pub fn tile_rows(prepared: &PreparedScene, tiling: Tiling) -> u32 {
    let reach = reach_rows(prepared, tiling);
    let (width, height) = (prepared.camera.width(), prepared.camera.height());
    let align = |r: u32| r.div_ceil(TILE_ALIGN).max(1) * TILE_ALIGN;
    let rows = match tiling.tile_rows {
        Some(r) => align(r.min(height)),
        None => {
            // A tile at least as tall as the mirror's reach on both sides, so that its
            // mirrored pass is at most about twice the tile.
            let by_size = (TILE_SAMPLES / width.max(1)) / TILE_ALIGN * TILE_ALIGN;
            align(by_size.max(TILE_ALIGN).max(2 * reach))
        }
    };
    rows.min(align(height))
}

/// Bytes a tile keeps per sample while it renders: the visibility buffer and the G-buffer
/// (88), the radiance (12), the wave jets and sky lobes over the water's spans (64 at most),
/// and the film's tile (the montage layers': 68), rounded up.
pub const TILE_BYTES_PER_SAMPLE: u64 = 256;
const _: () =
    assert!(RasterTarget::BYTES_PER_SAMPLE as u64 + 12 + 64 + 68 <= TILE_BYTES_PER_SAMPLE);
/// Bytes per sample of a tile's mirrored view: its raster buffers and coverage bit.
pub const MIRROR_BYTES_PER_SAMPLE: u64 = 96;
// The raster buffers and, rounded up, the coverage bit.
const _: () = assert!((RasterTarget::BYTES_PER_SAMPLE as u64) < MIRROR_BYTES_PER_SAMPLE);

/// The working memory of a frame of `prepared` on `threads` threads: the tiles in flight
/// with their mirrored views (the pre-pass needs less), the shadow maps at their largest,
/// and each triangle's rows. What a film keeps of the frame is the film's.
pub fn working_bytes(prepared: &PreparedScene, threads: usize) -> u64 {
    let camera = &prepared.camera;
    let (width, height) = (u64::from(camera.width()), u64::from(camera.height()));
    let rows = u64::from(tile_rows(prepared, prepared.tiling));
    let reach = u64::from(reach_rows(prepared, prepared.tiling));
    let window = if prepared.mirrored.is_some() {
        (rows + 2 * reach).min(height)
    } else {
        0
    };
    let tiles_in_flight = (2 * threads.max(1) as u64).min(height.div_ceil(rows));
    let per_tile = width * (rows * TILE_BYTES_PER_SAMPLE + window * MIRROR_BYTES_PER_SAMPLE);
    let side = shadow_map_resolution(camera.width(), camera.height()) as u64;
    let shadows = if prepared.shadow_sun.is_some() {
        raster::shadow_map::CASCADES as u64 * side * side * 4
    } else {
        0
    };
    let triangles = 8
        * (prepared.geometry.triangles.len()
            + prepared.mirrored.as_ref().map_or(0, |m| m.triangles.len())) as u64;
    tiles_in_flight * per_tile + shadows + triangles
}

/// How a frame of `prepared` is cut and what its setup does, for `render --explain`.
pub fn describe(prepared: &PreparedScene, threads: usize) -> String {
    let height = prepared.camera.height();
    let rows = tile_rows(prepared, prepared.tiling);
    let reach = reach_rows(prepared, prepared.tiling);
    let count = |n: u32, what: &str| format!("{n} {what}{}", if n == 1 { "" } else { "s" });
    let mut parts = vec![format!(
        "the frame is rendered in {} of {} ({} MiB of working memory on {})",
        count(height.div_ceil(rows), "tile"),
        count(rows, "row"),
        working_bytes(prepared, threads).div_ceil(1 << 20),
        count(threads as u32, "thread")
    )];
    parts.push(match (&prepared.mirrored, reach) {
        (None, _) => "no mirrored view".to_owned(),
        (Some(_), r) if r >= height => {
            "the mirrored view spans the frame (the waves' steepest tilt can turn a \
             reflection by the image's height)"
                .to_owned()
        }
        (Some(_), r) => format!(
            "each tile's mirrored view reaches {} beyond it",
            count(r, "row")
        ),
    });
    let shadows = prepared.shadow_sun.is_some();
    let census =
        prepared.near_field_grid && !prepared.waves.is_empty() && prepared.wave_census.is_none();
    parts.push(match (shadows, census) {
        (false, false) => "no pre-pass (no shadow maps to fit, no wave grid to plan)".to_owned(),
        (true, false) => "a pre-pass fits the shadow maps".to_owned(),
        (false, true) => "a pre-pass plans the wave grid".to_owned(),
        (true, true) => "a pre-pass fits the shadow maps and plans the wave grid".to_owned(),
    });
    parts.join("; ")
}

/// The row ranges of the tiles of `rows` rows each.
fn tiles(height: u32, rows: u32) -> Vec<Range<u32>> {
    (0..height.div_ceil(rows))
        .map(|t| t * rows..((t + 1) * rows).min(height))
        .collect()
}

fn reach_rows(prepared: &PreparedScene, tiling: Tiling) -> u32 {
    tiling
        .mirror_reach_rows
        .unwrap_or_else(|| mirror_reach_rows(prepared))
}

/// How many rows from its own row a water sample's reflection lookup may land
/// (`shade::MirrorView::reach_rows`): for still water its own pixel (one row of margin for
/// rounding); with waves, the row shift of the steepest possible tilt. A facet tilted by θ
/// turns the reflected ray by at most 2θ, and the point it reaches, seen from the camera, by
/// at most as much (it lies further than the water point along the flat mirror's ray); an
/// angle α moves the image point by at most f·α / cos²φ, φ the largest angle off the axis in
/// the image. The slope bound is the sum of every component's steepest slope, with a
/// quarter more for the near field grid's interpolation; the reach is at most the image.
pub fn mirror_reach_rows(prepared: &PreparedScene) -> u32 {
    let camera = &prepared.camera;
    if prepared.mirrored.is_none() {
        return 0;
    }
    let slope: f64 = prepared
        .waves
        .iter()
        .map(|w| {
            let [a1, a2, a3] = w.harmonics();
            w.wave_number() * (a1.abs() + 2.0 * a2.abs() + 3.0 * a3.abs())
        })
        .sum::<f64>()
        * 1.25;
    if slope == 0.0 {
        return 1;
    }
    let turn = (2.0 * slope.atan()).min(std::f64::consts::FRAC_PI_2);
    let f = camera.focal_px();
    let half_diagonal = 0.5 * f64::from(camera.width()).hypot(f64::from(camera.height()));
    let cos_edge = (f / f.hypot(half_diagonal)).max(1e-3);
    let rows = (f * turn / (cos_edge * cos_edge)).ceil() + 2.0;
    rows.min(f64::from(camera.height())) as u32
}

/// Everything a frame's tiles share, fixed before any tile is shaded.
pub struct FrameSetup<'a> {
    pub offsets: Vec<Vec2>,
    pub waves: FrameWaves<'a>,
    pub shadows: Option<SunShadows>,
    /// Rows per tile, and each triangle's frame rows (direct and mirrored views).
    tile_rows: u32,
    direct_rows: Vec<Option<(u32, u32)>>,
    mirrored_rows: Option<Vec<Option<(u32, u32)>>>,
    reach_rows: u32,
}

impl FrameSetup<'_> {
    /// The frame's tiles' rows.
    pub fn tiles(&self, height: u32) -> Vec<Range<u32>> {
        tiles(height, self.tile_rows)
    }
}

/// The triangles of a view whose rows (`spans`, from [`raster::triangle_rows`]) meet
/// `rows`, in submission order.
fn triangles_in(spans: &[Option<(u32, u32)>], rows: &Range<u32>) -> Vec<u32> {
    spans
        .iter()
        .enumerate()
        .filter(|(_, s)| s.is_some_and(|(a, b)| a < rows.end && b >= rows.start))
        .map(|(i, _)| i as u32)
        .collect()
}

/// What the pre-pass gathers of one tile.
struct TileCensus {
    water: FootprintCensus,
    receivers: Option<ShadowReceivers>,
}

/// Sets up a frame: its tiles, the triangles each view draws where, and (from the pre-pass
/// over the first sample offset) its shadow maps and its waves' near-field grid.
pub fn setup_frame<'a>(
    prepared: &'a PreparedScene,
    settings: &RenderSettings,
    tiling: Tiling,
) -> FrameSetup<'a> {
    let camera = &prepared.camera;
    let (width, height) = (camera.width(), camera.height());
    let offsets = raster::sample_offsets(settings.samples_per_pixel);
    let tile_rows = tile_rows(prepared, tiling);
    let direct_rows = raster::triangle_rows(&prepared.geometry, camera);
    let mirrored_rows = prepared
        .mirrored
        .as_ref()
        .map(|m| raster::triangle_rows(m, camera));
    let wants_census =
        prepared.near_field_grid && !prepared.waves.is_empty() && prepared.wave_census.is_none();
    let empty_receivers = prepared
        .shadow_sun
        .and_then(|to_sun| ShadowReceivers::new(to_sun, &prepared.geometry));
    let mut census = FootprintCensus::default();
    let mut receivers = empty_receivers.clone();
    if wants_census || empty_receivers.is_some() {
        let offset = offsets[0];
        let tiles = tiles(height, tile_rows);
        // Censuses join in any order to the same result, so the tiles' are reduced as they
        // come instead of kept.
        let all = tiles
            .par_iter()
            .map(|rows| {
                let mut target = direct_view(prepared, &direct_rows, offset, rows);
                let water = if wants_census {
                    water_surface::wave_normals::footprint_census(&target.gbuffer, camera)
                } else {
                    FootprintCensus::default()
                };
                let receivers = empty_receivers.clone().map(|mut r| {
                    add_receivers(&mut r, &target.gbuffer, None);
                    if let (Some(mirrored), Some(spans)) = (&prepared.mirrored, &mirrored_rows) {
                        raster::render_rows_into(
                            mirrored,
                            camera,
                            offset,
                            None,
                            &triangles_in(spans, rows),
                            &mut target,
                            &|| {},
                        );
                        add_receivers(&mut r, &target.gbuffer, Some(prepared.level_render));
                    }
                    r
                });
                TileCensus { water, receivers }
            })
            .reduce(
                || TileCensus {
                    water: FootprintCensus::default(),
                    receivers: empty_receivers.clone(),
                },
                |mut a, b| {
                    a.water = a.water.merge(&b.water);
                    if let (Some(x), Some(y)) = (&mut a.receivers, &b.receivers) {
                        x.merge(y);
                    }
                    a
                },
            );
        census = all.water;
        receivers = all.receivers;
    }
    let shadows = receivers.and_then(|r| {
        SunShadows::from_receivers(&prepared.geometry, &r, shadow_map_resolution(width, height))
    });
    let census = prepared.wave_census.as_ref().unwrap_or(&census);
    FrameSetup {
        waves: frame_waves_from_census(prepared, settings, census),
        offsets,
        shadows,
        tile_rows,
        direct_rows,
        mirrored_rows,
        reach_rows: reach_rows(prepared, tiling),
    }
}

/// Counts every surface sample of `gbuffer` as a receiver, at its real position (mirrored
/// back about `mirrored_about` for the mirrored view).
fn add_receivers(receivers: &mut ShadowReceivers, gbuffer: &GBuffer, mirrored_about: Option<f32>) {
    for g in gbuffer
        .samples
        .iter()
        .filter(|g| g.kind != SurfaceKind::Sky)
    {
        receivers.add(match mirrored_about {
            None => g.position,
            Some(level) => raster::mirror::mirror_point(g.position, level),
        });
    }
}

/// Texels on a side of each shadow cascade: the image's larger side, so a cascade's texel is
/// about a pixel's footprint across the receivers it covers, within [512, 2048].
fn shadow_map_resolution(width: u32, height: u32) -> usize {
    (width.max(height) as usize).clamp(512, 2048)
}

/// The frame's waves at the settings' time, with the near field's long waves baked into a
/// grid when that saves work over the water of `census`.
pub fn frame_waves_from_census<'a>(
    prepared: &'a PreparedScene,
    settings: &RenderSettings,
    census: &FootprintCensus,
) -> FrameWaves<'a> {
    let near_field = (prepared.near_field_grid && !prepared.waves.is_empty())
        .then(|| NearFieldPlan::choose(&prepared.waves, census, &COST_MODEL))
        .flatten()
        .and_then(|plan| {
            // Only a grid under 4 × 4 points is refused, and a plan has at least 37 × 37.
            NearFieldGrid::bake(
                plan,
                &prepared.waves,
                prepared.explicit_wave_count,
                settings.time_s,
            )
            .ok()
        });
    FrameWaves {
        explicit: &prepared.explicit_bank,
        wind: &prepared.wind_bank,
        near_field,
        time_s: settings.time_s,
        samples_per_pixel: settings.samples_per_pixel.max(1),
    }
}

/// The direct view's G-buffer over the frame rows `rows` at `offset` (no waves, no
/// bottom): what the pre-pass reads.
fn direct_view(
    prepared: &PreparedScene,
    spans: &[Option<(u32, u32)>],
    offset: Vec2,
    rows: &Range<u32>,
) -> RasterTarget {
    let mut target = RasterTarget::for_rows(prepared.camera.width(), rows.clone());
    raster::render_rows_into(
        &prepared.geometry,
        &prepared.camera,
        offset,
        prepared.water.as_ref(),
        &triangles_in(spans, rows),
        &mut target,
        &|| {},
    );
    target
}

/// The census of the frame's water pixels by footprint, at its first sample offset: what it
/// plans its near-field grid from (one scan conversion, tile by tile).
pub fn water_census(prepared: &PreparedScene, settings: &RenderSettings) -> FootprintCensus {
    let camera = &prepared.camera;
    let offset = raster::sample_offsets(settings.samples_per_pixel)[0];
    let spans = raster::triangle_rows(&prepared.geometry, camera);
    let rows = tile_rows(prepared, Tiling::default());
    tiles(camera.height(), rows)
        .par_iter()
        .map(|rows| {
            let target = direct_view(prepared, &spans, offset, rows);
            water_surface::wave_normals::footprint_census(&target.gbuffer, camera)
        })
        .collect::<Vec<_>>()
        .iter()
        .fold(FootprintCensus::default(), |a, b| a.merge(b))
}

/// A tile's buffers, reused from pass to pass and from tile to tile of one worker: a frame
/// allocates them once per worker, not once per tile (page faults were 5 % of a frame).
#[derive(Default)]
pub struct TileScratch {
    target: Option<RasterTarget>,
    mirror: Option<RasterTarget>,
    radiance: Vec<[f32; 3]>,
}

/// Renders the frame of `setup` into `film`: the tiles in row order, as many at a time as
/// there are threads (twice, for balance), each handed to the film when done.
/// `progress` is called once per finished band of 16 rows of each pass.
pub fn render_frame<F: Film + Sync>(
    prepared: &PreparedScene,
    setup: &FrameSetup,
    film: &mut F,
    progress: &(dyn Fn() + Sync),
) -> Result<(), F::Error> {
    let tiles = setup.tiles(prepared.camera.height());
    let in_flight = 2 * rayon::current_num_threads().max(1);
    for group in tiles.chunks(in_flight) {
        let done: Vec<F::Tile> = group
            .par_iter()
            .map_init(TileScratch::default, |scratch, rows| {
                let mut tile = film.tile(rows.clone());
                render_tile(prepared, setup, rows.clone(), scratch, &mut tile, progress);
                tile
            })
            .collect();
        for tile in done {
            film.merge(tile)?;
        }
    }
    Ok(())
}

/// Renders the frame rows `rows`: every sample pass of the tile, each handed to `tile`. A
/// pure function of the prepared scene, the frame's setup and the rows.
pub fn render_tile(
    prepared: &PreparedScene,
    setup: &FrameSetup,
    rows: Range<u32>,
    scratch: &mut TileScratch,
    tile: &mut dyn FilmTile,
    progress: &(dyn Fn() + Sync),
) {
    let camera = &prepared.camera;
    let (width, height) = (camera.width(), camera.height());
    let weight = 1.0 / setup.offsets.len() as f32;
    let direct = triangles_in(&setup.direct_rows, &rows);
    let window = rows.start.saturating_sub(setup.reach_rows)
        ..rows.end.saturating_add(setup.reach_rows).min(height);
    let mirrored = prepared
        .mirrored
        .as_ref()
        .zip(setup.mirrored_rows.as_ref())
        .map(|(geometry, spans)| (geometry, triangles_in(spans, &window)));
    let target = match &mut scratch.target {
        Some(t) => {
            t.set_rows(rows.clone());
            t
        }
        none => none.insert(RasterTarget::for_rows(width, rows.clone())),
    };
    scratch
        .radiance
        .resize(width as usize * rows.len(), [0.0; 3]);
    let mut mirror_buffers = None;
    // With several samples per pixel, the waves are summed once per pixel, where the first
    // pass sees water, and extrapolated to the pixel's samples (`water_surface::wave_jets`).
    let use_jets = setup.offsets.len() > 1 && prepared.sun_on_water() != SunOnWater::Mirror;
    let mut wave_jets: Option<PixelWaveJets> = None;
    // Likewise the sky's reflection through the glint lobe, at each jet's centre
    // (`shade::sky_lobes`).
    let mut sky_lobes: Option<PixelSkyLobes> = None;
    for (index, &offset) in setup.offsets.iter().enumerate() {
        raster::render_rows_into(
            &prepared.geometry,
            camera,
            offset,
            prepared.water.as_ref(),
            &direct,
            target,
            progress,
        );
        if use_jets && wave_jets.is_none() {
            let jets = PixelWaveJets::compute(
                &target.gbuffer,
                camera,
                prepared.water_level_m,
                &setup.waves,
                prepared.wind_slope_variance,
            );
            if prepared.sun_on_water() == SunOnWater::Lobe {
                sky_lobes =
                    PixelSkyLobes::compute(&jets, &prepared.lighting, prepared.level_render as f64);
            }
            wave_jets = Some(jets);
        }
        super::resolve_water(prepared, &setup.waves, wave_jets.as_ref(), target);
        // The mirrored view, only where the pass sees water.
        let reflecting = match &mirrored {
            Some((geometry, triangles)) if sees_water(&target.gbuffer) => {
                let (m, drawn) = mirror_buffers.get_or_insert_with(|| {
                    let m = match scratch.mirror.take() {
                        Some(mut m) => {
                            m.set_rows(window.clone());
                            m
                        }
                        None => RasterTarget::for_rows(width, window.clone()),
                    };
                    (
                        m,
                        Coverage::for_rows(width, window.start, window.len() as u32),
                    )
                });
                raster::render_rows_into(geometry, camera, offset, None, triangles, m, &|| {});
                drawn.fill_from(&m.visibility);
                Some((&*m, &*drawn))
            }
            _ => None,
        };
        let view = reflecting.map(|(m, drawn)| shade::MirrorView {
            gbuffer: &m.gbuffer,
            drawn,
            camera,
            sample_offset: offset,
            lighting: &prepared.lighting,
            shadows: setup.shadows.as_ref(),
            level_render: prepared.level_render,
            reach_rows: setup.reach_rows,
        });
        // Shaded with weight 1 into a cleared buffer: 0 + 1·v is v exactly, so a film's sum
        // of weight · v is bit-identical to shading with the weight directly.
        scratch.radiance.fill([0.0; 3]);
        shade::shade_into_with(
            &target.gbuffer,
            camera,
            offset,
            &prepared.lighting,
            prepared.sun_on_water(),
            &shade::MeshLight {
                shadows: setup.shadows.as_ref(),
                reflection: view.as_ref(),
                level_render: prepared.level_render,
            },
            sky_lobes.as_ref(),
            1.0,
            &mut scratch.radiance,
        );
        tile.add_pass(&Pass {
            offset,
            index,
            weight,
            gbuffer: &target.gbuffer,
            radiance: &scratch.radiance,
        });
    }
    if let Some((m, _)) = mirror_buffers {
        scratch.mirror = Some(m);
    }
}

fn sees_water(gbuffer: &GBuffer) -> bool {
    gbuffer.samples.iter().any(|g| g.kind == SurfaceKind::Water)
}
