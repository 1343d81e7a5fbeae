//! Reflections without holes (issue #18, item 3): what the water reflects of the meshes is
//! defined and continuous wherever its rays go. At a low sun ahead of the camera no open
//! water pixel drops to near-black; a mesh seen in the water keeps its colour (Fresnel
//! weights every channel alike); and a deck's underside, which sees no sky, is lit by the
//! light the water sends up rather than reflecting black.

use aquatint::composite::HdrImage;
use aquatint::optics::fresnel;
use aquatint::render::{PreparedScene, RenderSettings, prepare, render};
use aquatint::scene::{Scene, load_scene};
use aquatint::shade::water::water_terms;
use aquatint::shade::{FrameLighting, Lighting};
use glam::DVec3;

mod common;

fn fixture(name: &str) -> Scene {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/fixtures")
        .join(name);
    load_scene(&path).unwrap()
}

fn luminance(p: [f32; 3]) -> f64 {
    0.2126 * p[0] as f64 + 0.7152 * p[1] as f64 + 0.0722 * p[2] as f64
}

fn rgb_frame(prepared: &PreparedScene) -> &FrameLighting {
    match &prepared.lighting {
        Lighting::Rgb(f) => f,
        Lighting::Spectral(_) => panic!("an RGB scene"),
    }
}

/// Open water pixels (the flat mirror sees the sky there, and in their whole 5 × 5
/// neighbourhood) darker than a tenth of the median of that neighbourhood: a facet that
/// reflected nothing (black) where the rest of the water reflects the sky.
fn isolated_near_black(image: &HdrImage, open: &[bool]) -> Vec<(u32, u32)> {
    let (w, h) = (image.width as usize, image.height as usize);
    let mut found = Vec::new();
    for y in 2..h - 2 {
        for x in 2..w - 2 {
            let mut around = Vec::with_capacity(25);
            for j in y - 2..=y + 2 {
                for i in x - 2..=x + 2 {
                    if open[j * w + i] {
                        around.push(luminance(image.pixels[j * w + i]));
                    }
                }
            }
            if around.len() < 25 {
                continue;
            }
            around.sort_by(f64::total_cmp);
            if luminance(image.pixels[y * w + x]) < 0.1 * around[12] {
                found.push((x as u32, y as u32));
            }
        }
    }
    found
}

/// Issue #18's evening: the lake under a 3 m/s breeze with the sun 10° high ahead. Facets
/// whose mirror rays grazed the far shore reflected it as sharp one-pixel rings (the lobe
/// blurs the sky but the mesh was looked up along one ray), and rays that turned below the
/// horizon jumped to the bright horizon sky. 480 × 270 × 4 on main: 13 such pixels (none
/// at 240 × 135, where the pixels resolve fewer slopes).
#[test]
fn an_evening_lake_has_no_isolated_near_black_water_pixels() {
    let scene = fixture("evening/evening.toml");
    let settings = RenderSettings::from_scene(&scene);
    let (image, open) = common::render_with_sky_reflecting_water_mask(&scene, &settings);
    let open_pixels = open.iter().filter(|&&o| o).count();
    assert!(open_pixels > 5000, "{open_pixels} open water pixels");
    let dark = isolated_near_black(&image, &open);
    assert!(dark.is_empty(), "{} near-black: {dark:?}", dark.len());
}

/// A point in site coordinates and its pixel, row and column rounded down.
fn pixel_of(prepared: &PreparedScene, p: DVec3) -> (u32, u32) {
    let (pixel, _) = prepared.camera.project(p).unwrap();
    (pixel.x.floor() as u32, pixel.y.floor() as u32)
}

fn at(image: &HdrImage, (x, y): (u32, u32)) -> [f64; 3] {
    image.pixels[(y * image.width + x) as usize].map(f64::from)
}

/// The radiance of the mesh a flat-water pixel reflects: (pixel − water-leaving light) /
/// Fresnel's reflectance at its incidence, the water-leaving light from the water model for
/// the pixel's own view (the mesh hides the sky's reflection, not the light from below).
fn reflected_mesh(prepared: &PreparedScene, image: &HdrImage, pixel: (u32, u32)) -> [f64; 3] {
    let frame = rgb_frame(prepared);
    let view = prepared
        .camera
        .ray_direction(glam::DVec2::new(pixel.0 as f64 + 0.5, pixel.1 as f64 + 0.5));
    let terms = water_terms(frame, view, DVec3::Z, 5.0);
    let r = fresnel::reflectance(-view.z, frame.water.refractive_index());
    let p = at(image, pixel);
    let w = terms.water_leaving().rgb().0;
    std::array::from_fn(|c| (p[c] - w[c]) / r)
}

/// The pile's front face, vertical and facing the camera, seen directly and in the flat
/// water: the reflection is the face's radiance × Fresnel, the same in every channel, so
/// the reflected mesh's radiance over the direct one is grey (within 2 %: the f32 radiance
/// and the water model's f32 G-buffer depth).
#[test]
fn a_mesh_seen_in_the_water_keeps_its_colour() {
    let scene = fixture("deck/deck.toml");
    let settings = RenderSettings::from_scene(&scene);
    let prepared = prepare(&scene, &settings).unwrap();
    let image = render(&prepared, &settings, &|| {});
    let direct = at(&image, pixel_of(&prepared, DVec3::new(0.0, 26.4, 0.3)));
    let mirrored = reflected_mesh(
        &prepared,
        &image,
        pixel_of(&prepared, DVec3::new(0.0, 26.4, -0.3)),
    );
    let ratio: [f64; 3] = std::array::from_fn(|c| mirrored[c] / direct[c]);
    for c in 0..3 {
        assert!(
            (ratio[c] / ratio[1] - 1.0).abs() < 0.02,
            "reflected / direct per channel {ratio:?} (direct {direct:?}, reflected {mirrored:?})"
        );
    }
    assert!((ratio[1] - 1.0).abs() < 0.02, "{ratio:?}");
}

/// The deck's underside faces the water and sees no sky; the water sends it at least the
/// sky it reflects (Fresnel's reflectance is at least R(0) ≈ 2 % at every angle), so its
/// radiance is at least ρ R(0) E_sky / π per channel (E_sky the sky's horizontal
/// irradiance; the water-leaving light and the sun's image only add to it). On main it
/// reflected black (0).
#[test]
fn a_decks_underside_seen_in_the_water_is_lit_by_the_water() {
    let scene = fixture("deck/deck.toml");
    let settings = RenderSettings::from_scene(&scene);
    let prepared = prepare(&scene, &settings).unwrap();
    let image = render(&prepared, &settings, &|| {});
    let frame = rgb_frame(&prepared);
    let r0 = fresnel::reflectance(1.0, frame.water.refractive_index());
    let albedo = [0.45, 0.30, 0.18];
    let sky = frame.sky_horizontal_irradiance.rgb().0;
    // The underside's middle, under the deck's far half (the pile hides the near part).
    let underside = reflected_mesh(
        &prepared,
        &image,
        pixel_of(&prepared, DVec3::new(2.0, 33.0, -0.8)),
    );
    for c in 0..3 {
        let bound = albedo[c] * r0 * sky[c] / std::f64::consts::PI;
        assert!(
            underside[c] >= bound,
            "channel {c}: underside {underside:?} below ρR(0)E_sky/π = {bound}"
        );
    }
}
