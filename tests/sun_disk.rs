//! The sun's energy in the image does not depend on the resolution or the sample count
//! (issue #18 items 2 and 4): seen directly, and mirrored by calm water.
//!
//! The energy is Σ over the pixels near the disk's image of (L_on − L_off) · Ω_px, L_off
//! the same render with the sun's beam at 0 lux (the sky is given by its own illuminance, so
//! it does not change), Ω_px each pixel's exact solid angle. It must be E⊥ (times Fresnel's
//! R for the mirror) within 1 % at 64, 128, 256 and 512 px wide and 1, 4 and 16 samples per
//! pixel; the disk is about 4 px across at 512.

use aquatint::camera::PinholeCamera;
use aquatint::composite::HdrImage;
use aquatint::optics::fresnel;
use aquatint::render::{RenderSettings, prepare, render};
use aquatint::scene::{Scene, parse_scene};
use aquatint::shade::sun_pixels::pixel_solid_angle;
use glam::{DVec2, DVec3};

mod common;

const WIDTHS: [u32; 4] = [64, 128, 256, 512];
const SAMPLES: [u32; 3] = [1, 4, 16];
const SUN_LUX: f64 = 85_000.0;
const SUN_ZENITH_DEG: f64 = 80.0;
const SUN_AZIMUTH_DEG: f64 = 20.0;

/// No mesh, deep calm water, a clear sky of its own illuminance; the camera 2 m up looks
/// 5° left of the sun and at `pitch_deg` elevation, with a 17° vertical field (f ≈ 430 px at
/// 512 × 128, where the disk is 4 px across).
fn scene(name: &str, pitch_deg: f64, sun_lux: f64) -> Scene {
    scene_with_mesh(name, pitch_deg, sun_lux, None, "")
}

/// As [`scene`], with an OBJ mesh (grey) when given, and `extra` lines.
fn scene_with_mesh(
    name: &str,
    pitch_deg: f64,
    sun_lux: f64,
    obj: Option<&str>,
    extra: &str,
) -> Scene {
    let azimuth = (SUN_AZIMUTH_DEG - 5.0).to_radians();
    let pitch = pitch_deg.to_radians();
    let look = DVec3::new(
        azimuth.sin() * pitch.cos(),
        azimuth.cos() * pitch.cos(),
        pitch.sin(),
    ) * 100.0
        + DVec3::new(0.0, 0.0, 2.0);
    let text = format!(
        "[camera]\nposition_m = [0.0, 0.0, 2.0]\nlook_at_m = [{}, {}, {}]\nfov_y_deg = 17.0\n\
         [sun]\nzenith_deg = {SUN_ZENITH_DEG}\nazimuth_deg = {SUN_AZIMUTH_DEG}\n\
         direct_normal_illuminance_lux = {sun_lux}\n\
         [sky]\nmodel = \"cie-clear\"\nhorizontal_illuminance_lux = 16000.0\n\
         [water]\nmodel = \"qss\"\n\
         [bottom]\ndepth_m = inf\n{extra}",
        look.x, look.y, look.z
    );
    let dir = common::scratch("sun_disk", name);
    let mut text = text;
    if let Some(obj) = obj {
        std::fs::write(dir.join("mesh.obj"), obj).unwrap();
        text += "[[mesh]]\npath = \"mesh.obj\"\nalbedo = [0.5, 0.5, 0.5]\n";
    }
    let path = dir.join("scene.toml");
    std::fs::write(&path, &text).unwrap();
    parse_scene(&text, &path).unwrap()
}

fn luminance(p: [f32; 3]) -> f64 {
    0.2126 * p[0] as f64 + 0.7152 * p[1] as f64 + 0.0722 * p[2] as f64
}

/// Σ (L_on − L_off) Ω_px [lx] over the pixels whose centre lies within 3 disk radii plus
/// two pixels of `direction`'s image.
fn energy_near(camera: &PinholeCamera, on: &HdrImage, off: &HdrImage, direction: DVec3) -> f64 {
    let (centre, _) = camera
        .project(camera.position_site() + direction * 1.0e6)
        .unwrap();
    let radius = 3.0 * aquatint::sky::sun::SUN_ANGULAR_RADIUS_RAD * camera.focal_px() + 2.0;
    let mut energy = 0.0;
    for y in 0..camera.height() {
        for x in 0..camera.width() {
            let p = DVec2::new(x as f64 + 0.5, y as f64 + 0.5);
            if (p - centre).length() <= radius {
                let i = (y * camera.width() + x) as usize;
                let dl = luminance(on.pixels[i]) - luminance(off.pixels[i]);
                energy += dl * pixel_solid_angle(camera, x, y);
            }
        }
    }
    energy
}

/// The sun's energy near `direction(sun)`'s image for every width and sample count.
fn energies(
    name: &str,
    pitch_deg: f64,
    direction: impl Fn(DVec3) -> DVec3,
) -> Vec<(u32, u32, f64)> {
    let (on, off) = (
        scene(name, pitch_deg, SUN_LUX),
        scene(&format!("{name}-off"), pitch_deg, 0.0),
    );
    let mut out = Vec::new();
    for width in WIDTHS {
        for samples in SAMPLES {
            let settings = RenderSettings {
                width,
                height: width / 4,
                samples_per_pixel: samples,
                time_s: 0.0,
            };
            let p_on = prepare(&on, &settings).unwrap();
            let p_off = prepare(&off, &settings).unwrap();
            let sun = p_on.lighting.sun_direction().unwrap();
            let (i_on, i_off) = (
                render(&p_on, &settings, &|| {}),
                render(&p_off, &settings, &|| {}),
            );
            out.push((
                width,
                samples,
                energy_near(&p_on.camera, &i_on, &i_off, direction(sun)),
            ));
        }
    }
    out
}

fn check(what: &str, energies: &[(u32, u32, f64)], expected: f64) {
    let report: Vec<String> = energies
        .iter()
        .map(|(w, n, e)| format!("{w} px × {n}: {:.6}", e / expected))
        .collect();
    eprintln!("{what}: energy / expected: {}", report.join(", "));
    let (lo, hi) = energies
        .iter()
        .fold((f64::MAX, f64::MIN), |(lo, hi), &(_, _, e)| {
            (lo.min(e), hi.max(e))
        });
    assert!(
        hi / lo - 1.0 < 0.01,
        "{what}: the energy moves by {:.2} % between renders (relative to E): {}",
        100.0 * (hi / lo - 1.0),
        report.join(", ")
    );
    for (w, n, e) in energies {
        assert!(
            (e / expected - 1.0).abs() < 0.01,
            "{what}: {w} px × {n} samples carries {:.4} of the expected energy; all: {}",
            e / expected,
            report.join(", ")
        );
    }
}

#[test]
fn the_sun_in_view_carries_its_irradiance_at_every_resolution_and_sample_count() {
    // The sun 10° up, the camera 7° up: the disk 3° above the image's centre.
    let energies = energies("direct", 7.0, |sun| sun);
    check("the sun in view", &energies, SUN_LUX);
}

#[test]
fn the_suns_mirror_image_on_calm_water_carries_fresnels_share_of_it() {
    // The mirror image 10° down, the camera 7° down.
    let energies = energies("mirror", -7.0, |sun| DVec3::new(sun.x, sun.y, -sun.z));
    // Fresnel's R at the mirror's incidence, the sun's zenith angle.
    let scene = scene("mirror-n", -7.0, SUN_LUX);
    let n = scene.water.refractive_index;
    let r = fresnel::reflectance(SUN_ZENITH_DEG.to_radians().cos(), n);
    check("the sun's mirror image", &energies, SUN_LUX * r);
}

/// The sun's direction in the scenes above.
fn sun_direction() -> DVec3 {
    aquatint::sky::sun::direction_from_angles(
        SUN_ZENITH_DEG.to_radians(),
        SUN_AZIMUTH_DEG.to_radians(),
    )
}

/// A thin wall 50 m away whose vertical east edge passes through the sun's centre as seen
/// from the camera, hiding the disk's western half: the face the camera sees is turned
/// from the sun, so only the sky lights it and the sun's beam changes nothing of it.
fn wall_through_the_sun() -> String {
    let p = DVec3::new(0.0, 0.0, 2.0) + sun_direction() * 50.0;
    let (x0, x1, y0, y1, z0, z1) = (p.x - 30.0, p.x, p.y - 0.01, p.y + 0.01, -1.0, p.z + 20.0);
    let mut text = String::from("o wall\n");
    for k in 0..8 {
        let x = if k & 1 == 0 { x0 } else { x1 };
        let y = if k & 2 == 0 { y0 } else { y1 };
        let z = if k & 4 == 0 { z0 } else { z1 };
        text += &format!("v {x} {y} {z}\n");
    }
    for [a, b, c, d] in [
        [1, 3, 4, 2],
        [5, 6, 8, 7],
        [1, 2, 6, 5],
        [3, 7, 8, 4],
        [1, 5, 7, 3],
        [2, 4, 8, 6],
    ] {
        text += &format!("f {a} {b} {c}\nf {a} {c} {d}\n");
    }
    text
}

#[test]
fn a_mesh_crossing_the_disk_hides_the_part_it_covers() {
    let wall = wall_through_the_sun();
    let on = scene_with_mesh("wall", 7.0, SUN_LUX, Some(&wall), "");
    let off = scene_with_mesh("wall-off", 7.0, 0.0, Some(&wall), "");
    for (width, samples) in [(256, 16), (512, 16), (512, 4)] {
        let settings = RenderSettings {
            width,
            height: width / 4,
            samples_per_pixel: samples,
            time_s: 0.0,
        };
        let (p_on, p_off) = (
            prepare(&on, &settings).unwrap(),
            prepare(&off, &settings).unwrap(),
        );
        let (i_on, i_off) = (
            render(&p_on, &settings, &|| {}),
            render(&p_off, &settings, &|| {}),
        );
        let share = energy_near(&p_on.camera, &i_on, &i_off, sun_direction()) / SUN_LUX;
        eprintln!("{width} px × {samples}: the wall leaves {share:.4} of the sun");
        // Half the disk, to within the samples' resolution of the edge: the edge crosses
        // about four pixels of the disk, and each pixel's share of sky samples is a multiple
        // of 1/`samples` (0.491 and 0.513 at 16 samples, 0.554 at 4, measured).
        assert!(
            (share - 0.5).abs() < 0.25 / (samples as f64).sqrt(),
            "{width} px × {samples}: the wall leaves {share:.4} of the sun"
        );
    }
}

#[test]
fn the_suns_pixels_do_not_depend_on_the_thread_count() {
    for (name, pitch) in [("threads-direct", 7.0), ("threads-mirror", -7.0)] {
        let scene = scene(name, pitch, SUN_LUX);
        let settings = RenderSettings {
            width: 256,
            height: 64,
            samples_per_pixel: 4,
            time_s: 0.0,
        };
        let prepared = prepare(&scene, &settings).unwrap();
        let one = common::render_on_threads(&prepared, &settings, 1);
        let three = common::render_on_threads(&prepared, &settings, 3);
        assert!(one.pixels == three.pixels, "{name}: 1 and 3 threads differ");
    }
}

#[test]
fn a_spectral_render_keeps_the_suns_energy_across_resolutions_too() {
    // Every band group's sun goes through the same shares: the disk in view and its mirror
    // image at 64 px × 1 and 256 px × 16 carry the same energy.
    let spectral = "[output]\nspectral_bands = 6\n";
    for (name, pitch, mirrored) in [("spectral", 7.0, false), ("spectral-mirror", -7.0, true)] {
        let on = scene_with_mesh(name, pitch, SUN_LUX, None, spectral);
        let off = scene_with_mesh(&format!("{name}-off"), pitch, 0.0, None, spectral);
        let mut energies = Vec::new();
        for (width, samples) in [(64, 1), (256, 16)] {
            let settings = RenderSettings {
                width,
                height: width / 4,
                samples_per_pixel: samples,
                time_s: 0.0,
            };
            let (p_on, p_off) = (
                prepare(&on, &settings).unwrap(),
                prepare(&off, &settings).unwrap(),
            );
            let sun = sun_direction();
            let direction = if mirrored {
                DVec3::new(sun.x, sun.y, -sun.z)
            } else {
                sun
            };
            energies.push(energy_near(
                &p_on.camera,
                &render(&p_on, &settings, &|| {}),
                &render(&p_off, &settings, &|| {}),
                direction,
            ));
        }
        let ratio = energies[1] / energies[0];
        eprintln!(
            "{name}: {:.1} lx at 64 px × 1, ratio {ratio:.6}",
            energies[0]
        );
        assert!(energies[0] > 0.0);
        assert!((ratio - 1.0).abs() < 0.01, "{name}: {energies:?}");
    }
}
