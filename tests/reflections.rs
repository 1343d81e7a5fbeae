//! The meshes in the water and their shadows, through the renderer: a vertical pole over
//! flat water appears mirrored below its foot where the reflected camera puts it, dimmed by
//! Fresnel; waves perturb its reflection but keep it centred; a box casts a shadow of the
//! length its height and the sun's elevation give, on land and on water; where nothing stands
//! between a point and the sun it is lit as without shadows; frames do not depend on the
//! thread count; scenes without meshes skip both passes.

use aquatint::composite::HdrImage;
use aquatint::optics::fresnel;
use aquatint::raster::sample_offsets;
use aquatint::render::{PreparedScene, RenderSettings, gbuffer_pass, prepare, render};
use aquatint::scene::{Scene, parse_scene};
use aquatint::shade::water::{Occlusion, SunReflection, water_terms_occluded};
use aquatint::shade::{FrameLighting, Lighting};
use glam::{DVec2, DVec3};

mod common;

/// An axis-aligned box as an OBJ file (site axes, z up), outward faces.
fn box_obj(min: DVec3, max: DVec3) -> String {
    let mut text = String::from("o box\n");
    for k in 0..8 {
        let x = if k & 1 == 0 { min.x } else { max.x };
        let y = if k & 2 == 0 { min.y } else { max.y };
        let z = if k & 4 == 0 { min.z } else { max.z };
        text += &format!("v {x} {y} {z}\n");
    }
    // Vertex k has bits (x, y, z); each face as two counter-clockwise triangles from outside.
    for [a, b, c, d] in [
        [1, 3, 4, 2], // z min (1-based: 0,2,3,1)
        [5, 6, 8, 7], // z max
        [1, 2, 6, 5], // y min
        [3, 7, 8, 4], // y max
        [1, 5, 7, 3], // x min
        [2, 4, 8, 6], // x max
    ] {
        text += &format!("f {a} {b} {c}\nf {a} {c} {d}\n");
    }
    text
}

/// A horizontal square of half-side `half` at height `z`, as an OBJ file.
fn ground_obj(half: f64, z: f64) -> String {
    format!(
        "o ground\nv {m} {m} {z}\nv {half} {m} {z}\nv {half} {half} {z}\nv {m} {half} {z}\nf 1 2 3\nf 1 3 4\n",
        m = -half
    )
}

/// A scene file in a scratch folder with the given meshes (OBJ text, albedo) and the rest of
/// its text.
fn scene_with(name: &str, meshes: &[(&str, [f64; 3])], rest: &str) -> Scene {
    let dir = common::scratch("reflections", name);
    let mut text = String::from(rest);
    for (k, (obj, albedo)) in meshes.iter().enumerate() {
        let file = format!("mesh{k}.obj");
        std::fs::write(dir.join(&file), obj).unwrap();
        text += &format!("\n[[mesh]]\npath = \"{file}\"\nalbedo = {albedo:?}\n");
    }
    let path = dir.join("scene.toml");
    std::fs::write(&path, &text).unwrap();
    parse_scene(&text, &path).unwrap()
}

const POLE_X: f64 = 0.0;
const POLE_Y: f64 = 40.0;
const POLE_HALF_WIDTH: f64 = 0.4;
const POLE_HEIGHT: f64 = 6.0;
const CAMERA_HEIGHT: f64 = 2.0;

/// A white pole 0.8 m square and 6 m high standing in deep water 40 m north of a camera 2 m
/// above the water, which looks at the horizon; the sun behind the camera lights the pole's
/// south face; the sky is black, so the water reflects nothing but the pole.
fn pole_scene(extra: &str) -> Scene {
    let pole = box_obj(
        DVec3::new(POLE_X - POLE_HALF_WIDTH, POLE_Y - POLE_HALF_WIDTH, -2.0),
        DVec3::new(
            POLE_X + POLE_HALF_WIDTH,
            POLE_Y + POLE_HALF_WIDTH,
            POLE_HEIGHT,
        ),
    );
    scene_with(
        if extra.is_empty() {
            "pole"
        } else {
            "pole-waves"
        },
        &[(&pole, [0.8, 0.8, 0.8])],
        &format!(
            "[camera]\nposition_m = [0.0, 0.0, {CAMERA_HEIGHT}]\nlook_at_m = [0.0, 100.0, {CAMERA_HEIGHT}]\nfov_y_deg = 30.0\n\
             [sun]\nzenith_deg = 60.0\nazimuth_deg = 180.0\ndirect_normal_illuminance_lux = 100000.0\n\
             [sky]\nmodel = \"black\"\n\
             [bottom]\ndepth_m = inf\n{extra}"
        ),
    )
}

const POLE_SETTINGS: RenderSettings = RenderSettings {
    width: 200,
    height: 150,
    samples_per_pixel: 1,
    time_s: 0.0,
};

fn luminance(p: [f32; 3]) -> f64 {
    0.2126 * p[0] as f64 + 0.7152 * p[1] as f64 + 0.0722 * p[2] as f64
}

fn at(image: &HdrImage, x: u32, y: u32) -> [f32; 3] {
    image.pixels[(y * image.width + x) as usize]
}

/// The pixel row (fractional) where a site point projects.
fn row_of(prepared: &PreparedScene, p: DVec3) -> f64 {
    prepared.camera.project(p).unwrap().0.y
}

/// The pixel column (fractional) where a site point projects.
fn column_of(prepared: &PreparedScene, p: DVec3) -> f64 {
    prepared.camera.project(p).unwrap().0.x
}

/// The rows of column `x` brighter than `threshold`, top to bottom.
fn bright_rows(image: &HdrImage, x: u32, threshold: f64) -> Vec<u32> {
    (0..image.height)
        .filter(|&y| luminance(at(image, x, y)) > threshold)
        .collect()
}

#[test]
fn a_pole_over_flat_water_is_mirrored_below_its_foot_where_the_reflected_camera_sees_it() {
    let scene = pole_scene("");
    let prepared = prepare(&scene, &POLE_SETTINGS).unwrap();
    assert!(
        prepared.mirrored.is_some(),
        "the pole rises above the water"
    );
    let image = render(&prepared, &POLE_SETTINGS, &|| {});
    let face_y = POLE_Y - POLE_HALF_WIDTH;
    let column = column_of(&prepared, DVec3::new(POLE_X, face_y, 0.0)).floor() as u32;
    let foot = row_of(&prepared, DVec3::new(POLE_X, face_y, 0.0));
    let top = row_of(&prepared, DVec3::new(POLE_X, face_y, POLE_HEIGHT));
    // The pole's own radiance: the middle of its lit south face.
    let pole = luminance(at(&image, column, ((top + foot) / 2.0) as u32));
    let rows = bright_rows(&image, column, 0.02 * pole);
    let (above, below): (Vec<u32>, Vec<u32>) = rows.iter().partition(|&&y| (y as f64 + 0.5) < foot);
    assert!(!above.is_empty() && !below.is_empty(), "{rows:?}");
    assert!(
        (above[0] as f64 - top).abs() <= 1.0,
        "the pole's top at row {} (predicted {top:.2})",
        above[0]
    );
    // The reflected camera: at z → 2·level − z with its frame mirrored, it sees a site point
    // P where the real camera sees P mirrored, (x, y, 2·level − z): the reflection of each
    // pole row lies at the row of that row's point on the face mirrored.
    let level = scene.water.level_m;
    for &y in &above {
        let ray = prepared
            .camera
            .ray_direction(DVec2::new(column as f64 + 0.5, y as f64 + 0.5));
        let t = (face_y - prepared.camera.position_site().y) / ray.y;
        let point = prepared.camera.position_site() + ray * t;
        let mirrored = DVec3::new(point.x, point.y, 2.0 * level - point.z);
        let predicted = row_of(&prepared, mirrored);
        let nearest = below
            .iter()
            .map(|&b| (b as f64 + 0.5 - predicted).abs())
            .fold(f64::INFINITY, f64::min);
        assert!(
            nearest <= 1.0,
            "pole row {y}: no reflection within a pixel of row {predicted:.2}"
        );
    }
    let mirrored_top = row_of(
        &prepared,
        DVec3::new(POLE_X, face_y, 2.0 * level - POLE_HEIGHT),
    );
    let last = *below.last().unwrap() as f64 + 0.5;
    assert!(
        (last - mirrored_top).abs() <= 1.0,
        "the reflection ends at row {last} (predicted {mirrored_top:.2})"
    );
    assert!(
        below.windows(2).all(|w| w[1] == w[0] + 1),
        "the reflection is one run of rows: {below:?}"
    );
    // Same columns: the pole's width is mirrored, not shifted.
    let width_at = |y: u32| {
        (0..image.width)
            .filter(|&x| luminance(at(&image, x, y)) > 0.02 * pole)
            .collect::<Vec<u32>>()
    };
    let mid_above = above[above.len() / 2];
    let mid_below = below[below.len() / 2];
    assert_eq!(width_at(mid_above), width_at(mid_below));
}

#[test]
fn the_reflection_is_the_pole_dimmed_by_the_fresnel_reflectance_of_its_view() {
    let scene = pole_scene("");
    let prepared = prepare(&scene, &POLE_SETTINGS).unwrap();
    let image = render(&prepared, &POLE_SETTINGS, &|| {});
    let face_y = POLE_Y - POLE_HALF_WIDTH;
    let column = column_of(&prepared, DVec3::new(POLE_X, face_y, 0.0)).floor() as u32;
    let foot = row_of(&prepared, DVec3::new(POLE_X, face_y, 0.0));
    let top = row_of(&prepared, DVec3::new(POLE_X, face_y, POLE_HEIGHT));
    let mirrored_top = row_of(&prepared, DVec3::new(POLE_X, face_y, -POLE_HEIGHT));
    let pole = at(&image, column, ((top + foot) / 2.0) as u32);
    // Rows well inside the reflection; "beside" is water 30 columns away in the same row,
    // which reflects the black sky and sends up the same water-leaving light.
    let mut checked = 0;
    for y in (foot.ceil() as u32 + 2)..(mirrored_top.floor() as u32 - 2) {
        let ray = prepared
            .camera
            .ray_direction(DVec2::new(column as f64 + 0.5, y as f64 + 0.5));
        let reflectance = fresnel::reflectance(-ray.z, scene.water.refractive_index);
        let reflection = at(&image, column, y);
        let beside = at(&image, column + 30, y);
        for c in 0..3 {
            let reflected = (reflection[c] - beside[c]) as f64;
            let expected = reflectance * pole[c] as f64;
            assert!(
                (reflected / expected - 1.0).abs() < 0.01,
                "row {y} channel {c}: reflected {reflected} vs R·L = {reflectance}·{} = {expected}",
                pole[c]
            );
        }
        assert!(
            luminance(reflection) < luminance(pole),
            "dimmer than the pole"
        );
        checked += 1;
    }
    assert!(checked >= 20, "{checked} rows");
}

#[test]
fn waves_perturb_the_reflection_but_keep_it_centred() {
    let flat_scene = pole_scene("");
    let flat_prepared = prepare(&flat_scene, &POLE_SETTINGS).unwrap();
    let flat = render(&flat_prepared, &POLE_SETTINGS, &|| {});
    // A swell travelling north: its slopes tilt the normals in the camera's vertical plane.
    let waves = pole_scene(
        "[[waves]]\namplitude_m = 0.02\nwavelength_m = 8.0\ndirection_deg = 0.0\norder = 1\n",
    );
    let prepared = prepare(&waves, &POLE_SETTINGS).unwrap();
    let wavy = render(&prepared, &POLE_SETTINGS, &|| {});
    let face_y = POLE_Y - POLE_HALF_WIDTH;
    let foot = row_of(&prepared, DVec3::new(POLE_X, face_y, 0.0)).ceil() as u32 + 1;
    let pole_column = column_of(&prepared, DVec3::new(POLE_X, face_y, 0.0));
    let top = row_of(&prepared, DVec3::new(POLE_X, face_y, POLE_HEIGHT));
    let pole = luminance(at(
        &flat,
        pole_column as u32,
        ((top + foot as f64) / 2.0) as u32,
    ));
    // The reflection's pixels: below the foot, brighter than the water beside it by a tenth
    // of the pole.
    let reflection = |image: &HdrImage| -> Vec<(u32, u32)> {
        (foot..image.height)
            .flat_map(|y| (0..image.width).map(move |x| (x, y)))
            .filter(|&(x, y)| luminance(at(image, x, y)) > 0.1 * pole)
            .collect()
    };
    let (in_flat, in_wavy) = (reflection(&flat), reflection(&wavy));
    let moved = in_flat.iter().filter(|p| !in_wavy.contains(p)).count()
        + in_wavy.iter().filter(|p| !in_flat.contains(p)).count();
    assert!(
        moved >= 10,
        "the waves move the reflection: {moved} of {} pixels changed",
        in_flat.len()
    );
    let centroid_column = |pixels: &[(u32, u32)]| {
        pixels.iter().map(|p| p.0 as f64 + 0.5).sum::<f64>() / pixels.len() as f64
    };
    assert!(
        (centroid_column(&in_wavy) - pole_column).abs() < 0.75,
        "centred on the pole's column {pole_column:.2}: {}",
        centroid_column(&in_wavy)
    );
    // Vertically the reflection is stretched, not shifted as a whole (the streak of a
    // reflection in ripples), and bounded: a facet tilted by at most the swell's slope
    // amplitude s = k·a turns the reflected ray by at most 2s, which moves the mirrored
    // point by under f·2s pixels (less the nearer the water point is to the camera).
    let slope = std::f64::consts::TAU / 8.0 * 0.02;
    let reach = prepared.camera.focal_px() * 2.0 * slope;
    let mirrored_top = row_of(&prepared, DVec3::new(POLE_X, face_y, -POLE_HEIGHT));
    let last = in_wavy.iter().map(|p| p.1).max().unwrap() as f64 + 0.5;
    assert!(
        last <= mirrored_top + reach,
        "the reflection ends at row {last}, within {reach:.1} rows of {mirrored_top:.2}"
    );
    // Only the rows move: every reflection pixel stays within the pole's columns.
    let columns = |pixels: &[(u32, u32)]| {
        let (lo, hi) = pixels
            .iter()
            .fold((u32::MAX, 0), |(lo, hi), p| (lo.min(p.0), hi.max(p.0)));
        (lo, hi)
    };
    assert_eq!(columns(&in_wavy), columns(&in_flat));
}

/// A 2 m × 2 m box, 3 m high, standing at the origin on ground at z = `ground_z` (or in the
/// water when there is no ground), seen from 60 m straight above; the sun in the east at 30°
/// elevation. On land the sky is black, so a shadow there is black; on water a clear sky
/// keeps the sky's terms in the shadow.
fn shadow_scene(name: &str, on_land: bool) -> (Scene, f64) {
    let ground_z = if on_land { 1.0 } else { 0.0 };
    let block = box_obj(
        DVec3::new(-1.0, -1.0, ground_z - 1.0),
        DVec3::new(1.0, 1.0, ground_z + 3.0),
    );
    let ground = ground_obj(60.0, ground_z);
    let mut meshes = vec![(block.as_str(), [0.5, 0.5, 0.5])];
    if on_land {
        meshes.push((ground.as_str(), [0.3, 0.3, 0.3]));
    }
    let sky = if on_land {
        "model = \"black\""
    } else {
        "model = \"cie-clear\"\nhorizontal_illuminance_lux = 15000.0"
    };
    let scene = scene_with(
        name,
        &meshes,
        &format!(
            "[camera]\nposition_m = [0.0, 0.0, 61.0]\nlook_at_m = [0.0, 0.0, 0.0]\nup = [0.0, 1.0, 0.0]\nfov_y_deg = 30.0\n\
             [sun]\nzenith_deg = 60.0\nazimuth_deg = 90.0\ndirect_normal_illuminance_lux = 100000.0\n\
             [sky]\n{sky}\n\
             [bottom]\ndepth_m = 3.0\n"
        ),
    );
    (scene, ground_z)
}

const SHADOW_SETTINGS: RenderSettings = RenderSettings {
    width: 200,
    height: 200,
    samples_per_pixel: 1,
    time_s: 0.0,
};

fn rgb_frame(prepared: &PreparedScene) -> &FrameLighting {
    match &prepared.lighting {
        Lighting::Rgb(f) => f,
        Lighting::Spectral(_) => panic!("an RGB scene"),
    }
}

#[test]
fn a_box_casts_a_shadow_of_the_length_its_height_and_the_suns_elevation_give() {
    let (scene, ground_z) = shadow_scene("box-on-land", true);
    let prepared = prepare(&scene, &SHADOW_SETTINGS).unwrap();
    let image = render(&prepared, &SHADOW_SETTINGS, &|| {});
    // Unshadowed ground: Lambertian under the sun alone, L = ρ/π · E⊥ · cos θ₀.
    let frame = rgb_frame(&prepared);
    let lit = frame.sun.normal_irradiance().rgb().0[1] * 0.3 / std::f64::consts::PI * 0.5;
    let green = |x: u32, y: u32| at(&image, x, y)[1] as f64;
    // The shadow runs west from the box's west face (x = −1) for h / tan(30°) along y = 0.
    let length = 3.0 / 30f64.to_radians().tan();
    let row = row_of(&prepared, DVec3::new(0.0, 0.0, ground_z)) as u32;
    let west_face = column_of(&prepared, DVec3::new(-1.0, 0.0, ground_z + 3.0));
    let predicted_end = column_of(&prepared, DVec3::new(-1.0 - length, 0.0, ground_z));
    // Walking west from the box, the first lit column is the shadow's end.
    let start = west_face.floor() as u32 - 2;
    let end = (0..start)
        .rev()
        .find(|&x| green(x, row) > 0.5 * lit)
        .expect("the shadow ends inside the image") as f64
        + 0.5;
    assert!(
        (end - predicted_end).abs() <= 1.5,
        "the shadow ends at column {end}, predicted {predicted_end:.2} ({length:.3} m)"
    );
    for x in (end as u32 + 2)..start {
        assert!(green(x, row) < 1e-3 * lit, "column {x} is in the shadow");
    }
    // Its width is the box's, 2 m north to south.
    let column = ((end + west_face) / 2.0) as u32;
    let (north, south) = (
        row_of(&prepared, DVec3::new(-3.0, 1.0, ground_z)),
        row_of(&prepared, DVec3::new(-3.0, -1.0, ground_z)),
    );
    let dark: Vec<u32> = (0..image.height)
        .filter(|&y| green(column, y) < 0.5 * lit)
        .collect();
    assert!(
        (dark[0] as f64 + 0.5 - north).abs() <= 1.5,
        "{dark:?} vs {north}"
    );
    assert!((*dark.last().unwrap() as f64 + 0.5 - south).abs() <= 1.5);
    // Where the sun is behind nothing the ground is lit exactly as without shadows: east of
    // the box, and north and south of the shadow.
    for (x, y) in [
        (
            column_of(&prepared, DVec3::new(5.0, 0.0, ground_z)),
            row as f64,
        ),
        (column as f64, north - 4.0),
        (column as f64, south + 4.0),
        (10.0, 10.0),
    ] {
        let g = green(x as u32, y as u32);
        assert!((g / lit - 1.0).abs() < 1e-5, "({x}, {y}) lit: {g} vs {lit}");
    }
}

#[test]
fn on_water_a_shadow_takes_the_suns_terms_away_and_keeps_the_skys() {
    // The box stands in water 3 m deep. Its shadow on the surface covers x ∈ [−1 − L, −1],
    // y ∈ [−1, 1] (L = 3 m / tan 30°). The sun light reaching the bottom point under a
    // surface point W entered the water at E, z_d·tan θ₀′ toward the sun (east) from that
    // bottom point, so the bottom's shadow is the surface's displaced west by that much.
    // Each case is a surface point W, with the surface's and the bottom's sun known from
    // this geometry, 0.25 m or more from every shadow edge.
    let (scene, _) = shadow_scene("box-in-water", false);
    let prepared = prepare(&scene, &SHADOW_SETTINGS).unwrap();
    let image = render(&prepared, &SHADOW_SETTINGS, &|| {});
    let frame = rgb_frame(&prepared);
    let camera = &prepared.camera;
    let n = scene.water.refractive_index;
    let depth = 3.0;
    let length = 3.0 / 30f64.to_radians().tan();
    let in_surface_shadow = |p: DVec3| {
        let shadow = (-1.0 - length..=-1.0).contains(&p.x) && (-1.0..=1.0).contains(&p.y);
        let in_box = (-1.0..=1.0).contains(&p.x) && (-1.0..=1.0).contains(&p.y);
        shadow || in_box
    };
    // Snell at the flat surface for the sun (zenith 60°, from the east): the refracted sun
    // travels west and down.
    let sin_sun = 60f64.to_radians().sin() / n;
    let sun_travel = DVec3::new(-sin_sun, 0.0, -(1.0 - sin_sun * sin_sun).sqrt());
    let mut kinds = Vec::new();
    for plan in [
        DVec2::new(-3.6, 4.0), // both lit
        DVec2::new(-5.5, 0.0), // both in shadow
        DVec2::new(-7.7, 0.0), // the surface lit, its bottom in the displaced shadow
        DVec2::new(-1.3, 0.0), // the surface in shadow, its bottom lit past the box
    ] {
        let w = DVec3::new(plan.x, plan.y, 0.0);
        let (pixel, _) = camera.project(w).unwrap();
        let (x, y) = (pixel.x as u32, pixel.y as u32);
        // The sample's own surface point, at its pixel centre.
        let view = camera.ray_direction(DVec2::new(x as f64 + 0.5, y as f64 + 0.5));
        let w = camera.position_site() + view * (-camera.position_site().z / view.z);
        let down = fresnel::refract(view, DVec3::Z, n).unwrap();
        let bottom = w + down * (depth / -down.z);
        let entry = bottom - sun_travel * (depth / -sun_travel.z);
        let (surface_lit, bottom_lit) = (!in_surface_shadow(w), !in_surface_shadow(entry));
        kinds.push((surface_lit, bottom_lit));
        let occlusion = Occlusion {
            sun_visibility: if surface_lit { 1.0 } else { 0.0 },
            sun_visibility_bottom: if bottom_lit { 1.0 } else { 0.0 },
            reflected_mesh: None,
        };
        // A flat surface: the projected-area weight is 1.
        let expected = water_terms_occluded(
            frame,
            view,
            DVec3::Z,
            depth,
            SunReflection::Mirror,
            None,
            occlusion,
        )
        .total()
        .rgb()
        .0;
        let actual = at(&image, x, y);
        for c in 0..3 {
            assert!(
                (actual[c] as f64 / expected[c] - 1.0).abs() < 1e-5,
                "W = {w:?} (surface lit {surface_lit}, bottom lit {bottom_lit}) channel {c}: {} vs {}",
                actual[c],
                expected[c]
            );
        }
    }
    assert_eq!(
        kinds,
        [(true, true), (false, false), (true, false), (false, true)],
        "the cases cover every combination"
    );
    // The sun's terms are most of the light, the sky's remain in the shadow.
    let lum = |p: DVec2| {
        let (px, _) = camera.project(DVec3::new(p.x, p.y, 0.0)).unwrap();
        luminance(at(&image, px.x as u32, px.y as u32))
    };
    let (lit, shadowed) = (lum(DVec2::new(-3.6, 4.0)), lum(DVec2::new(-5.5, 0.0)));
    assert!(shadowed < 0.5 * lit, "{shadowed} vs {lit}");
    assert!(shadowed > 0.0, "the sky's terms stay");
    assert!(
        lum(DVec2::new(-7.7, 0.0)) < lit,
        "a shadow on the bottom darkens the view"
    );
}

#[test]
fn reflections_and_shadows_do_not_depend_on_the_thread_count() {
    let scene =
        pole_scene("[[waves]]\namplitude_m = 0.02\nwavelength_m = 8.0\ndirection_deg = 20.0\n");
    let settings = RenderSettings {
        samples_per_pixel: 4,
        ..POLE_SETTINGS
    };
    let prepared = prepare(&scene, &settings).unwrap();
    let one = common::render_on_threads(&prepared, &settings, 1);
    let eight = common::render_on_threads(&prepared, &settings, 8);
    assert!(one.pixels == eight.pixels, "1 and 8 threads differ");
}

#[test]
fn without_meshes_neither_pass_runs_and_the_image_is_the_sky_reflecting_waters() {
    let scene = scene_with(
        "no-mesh",
        &[],
        "[camera]\nposition_m = [0.0, 0.0, 3.0]\nlook_at_m = [0.0, 100.0, 0.0]\n",
    );
    let prepared = prepare(&scene, &POLE_SETTINGS).unwrap();
    assert!(prepared.mirrored.is_none() && prepared.shadow_sun.is_none());
    assert!(
        prepared
            .lighting
            .notes()
            .iter()
            .any(|n| n.contains("no reflection pass"))
    );
    // The render is the plain raster + shade of the pass, byte for byte.
    let image = render(&prepared, &POLE_SETTINGS, &|| {});
    let offset = sample_offsets(1)[0];
    let mut target = aquatint::raster::RasterTarget::new(200, 150);
    gbuffer_pass(&prepared, &POLE_SETTINGS, offset, &mut target, &|| {});
    let mut plain = vec![[0.0f32; 3]; 200 * 150];
    aquatint::shade::shade_into(
        &target.gbuffer,
        &prepared.camera,
        offset,
        &prepared.lighting,
        prepared.sun_on_water(),
        1.0,
        &mut plain,
    );
    assert!(image.pixels == plain);
}
