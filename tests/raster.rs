//! Rasterizer invariants: exact coverage, clipping, thread-count independence.

use aquatint::camera::PinholeCamera;
use aquatint::geometry::Material;
use aquatint::raster::bands::{Fragment, bin, scan_convert};
use aquatint::raster::clip::ClipVertex;
use aquatint::raster::gbuffer::SurfaceKind;
use aquatint::raster::setup::TriangleSetup;
use aquatint::raster::{RasterScene, RasterTriangle, WaterPlane, render_gbuffer, sample_offsets};
use glam::{DVec2, DVec3, Vec2, Vec3};

const CENTRE: (i64, i64) = (128, 128);

fn screen_vertex(x: f64, y: f64) -> ClipVertex {
    ClipVertex {
        clip: DVec3::new(x, y, 1.0),
        source_bary: Vec3::X,
    }
}

/// Number of times each pixel is covered by `triangles` (given in pixel coordinates).
fn coverage(triangles: &[[(f64, f64); 3]], width: u32, height: u32) -> Vec<u32> {
    let setups: Vec<TriangleSetup> = triangles
        .iter()
        .enumerate()
        .filter_map(|(i, t)| {
            TriangleSetup::new(
                t.map(|(x, y)| screen_vertex(x, y)),
                i as u32,
                CENTRE,
                width,
                height,
            )
        })
        .collect();
    let bins = bin(&setups, 0, height);
    let mut cells: Vec<u32> = vec![0; (width * height) as usize];
    scan_convert(
        &setups,
        &bins,
        width,
        0,
        CENTRE,
        &mut cells,
        |c: &mut u32, _: &Fragment| *c += 1,
        &|| {},
    );
    cells
}

#[test]
fn a_quad_of_two_triangles_covers_each_interior_pixel_exactly_once() {
    // Corners on pixel centres, so the outline and the diagonal pass through sample points:
    // the top-left rule must give each of them to exactly one triangle.
    let (a, b, c, d) = ((2.5, 2.5), (12.5, 2.5), (12.5, 12.5), (2.5, 12.5));
    let cover = coverage(&[[a, b, c], [a, c, d]], 16, 16);
    for y in 0..16 {
        for x in 0..16 {
            let expected = u32::from((2..=11).contains(&x) && (2..=11).contains(&y));
            assert_eq!(cover[y * 16 + x], expected, "pixel ({x}, {y})");
        }
    }
}

#[test]
fn rotated_quads_never_cover_a_pixel_twice_and_leave_no_gaps() {
    // lyon-style invariant over a family: the same quad, rotated in small steps.
    let (w, h) = (64u32, 64u32);
    for step in 0..180 {
        let angle = step as f64 * 0.0349;
        let (s, c) = angle.sin_cos();
        let corner = |u: f64, v: f64| (32.0 + c * u - s * v, 32.0 + s * u + c * v);
        let q = [
            corner(-20.0, -13.0),
            corner(19.0, -15.0),
            corner(17.0, 21.0),
            corner(-18.0, 14.0),
        ];
        let cover = coverage(&[[q[0], q[1], q[2]], [q[0], q[2], q[3]]], w, h);
        for py in 0..h {
            for px in 0..w {
                let p = (px as f64 + 0.5, py as f64 + 0.5);
                let n = cover[(py * w + px) as usize];
                assert!(n <= 1, "step {step}: pixel ({px}, {py}) covered {n} times");
                // Signed distance to each edge of the convex quad (counter-clockwise here).
                let inside_margin = (0..4)
                    .map(|k| {
                        let (a, b) = (q[k], q[(k + 1) % 4]);
                        let (ex, ey) = (b.0 - a.0, b.1 - a.1);
                        (ex * (p.1 - a.1) - ey * (p.0 - a.0)) / (ex * ex + ey * ey).sqrt()
                    })
                    .fold(f64::INFINITY, f64::min);
                if inside_margin > 0.01 {
                    assert_eq!(n, 1, "step {step}: gap at ({px}, {py})");
                } else if inside_margin < -0.01 {
                    assert_eq!(n, 0, "step {step}: spill at ({px}, {py})");
                }
            }
        }
    }
}

fn one_material() -> Vec<Material> {
    vec![Material::default_grey()]
}

fn scene_of(triangles: &[[DVec3; 3]], camera: &PinholeCamera) -> RasterScene {
    let mut scene = RasterScene {
        materials: one_material(),
        ..Default::default()
    };
    for t in triangles {
        let base = scene.positions.len() as u32;
        for p in t {
            scene.positions.push(camera.render_from_site(*p));
            scene.normals.push(Vec3::ZERO);
            scene.uvs.push(Vec2::ZERO);
            scene.colours.push(Vec3::ONE);
            scene.water_depths.push(0.0);
        }
        scene.triangles.push(RasterTriangle {
            vertices: [base, base + 1, base + 2],
            material: 0,
            smooth: false,
            water: false,
        });
    }
    scene
}

/// Möller–Trumbore: the smallest barycentric margin of the ray's hit (negative = miss).
fn ray_margin(origin: DVec3, dir: DVec3, t: &[DVec3; 3]) -> f64 {
    let e1 = t[1] - t[0];
    let e2 = t[2] - t[0];
    let p = dir.cross(e2);
    let det = e1.dot(p);
    let s = origin - t[0];
    let u = s.dot(p) / det;
    let q = s.cross(e1);
    let v = dir.dot(q) / det;
    let dist = e2.dot(q) / det;
    if dist <= 0.0 {
        return -1.0;
    }
    u.min(v).min(1.0 - u - v)
}

#[test]
fn a_triangle_crossing_the_camera_plane_is_clipped_not_smeared() {
    let eye = DVec3::new(500.0, -200.0, 3.0);
    let camera = PinholeCamera::look_at(eye, eye + DVec3::Y, DVec3::Z, 60.0, 96, 64).unwrap();
    // One vertex far in front, two behind the camera (y < eye.y), spanning the view.
    let tris = [
        [
            eye + DVec3::new(0.0, 40.0, -1.0),
            eye + DVec3::new(-30.0, -10.0, -2.0),
            eye + DVec3::new(25.0, -5.0, 4.0),
        ],
        [
            eye + DVec3::new(-6.0, 10.0, 1.0),
            eye + DVec3::new(30.0, -3.0, 2.0),
            eye + DVec3::new(4.0, -8.0, -3.0),
        ],
    ];
    let scene = scene_of(&tris, &camera);
    let g = render_gbuffer(&scene, &camera, Vec2::splat(0.5), None, &|| {});
    let mut covered = 0;
    for y in 0..64 {
        for x in 0..96 {
            let dir = camera.ray_direction(DVec2::new(x as f64 + 0.5, y as f64 + 0.5));
            let margins: Vec<f64> = tris.iter().map(|t| ray_margin(eye, dir, t)).collect();
            let sample = g.at(x, y);
            if margins.iter().all(|m| *m < -1e-3) {
                assert_eq!(sample.kind, SurfaceKind::Sky, "smear at ({x}, {y})");
            } else if margins.iter().any(|m| *m > 1e-3) {
                assert_eq!(sample.kind, SurfaceKind::Opaque, "hole at ({x}, {y})");
                covered += 1;
            }
        }
    }
    assert!(
        covered > 500,
        "the test must exercise clipped coverage ({covered})"
    );
}

#[test]
fn one_two_and_eight_threads_give_identical_gbuffers() {
    let eye = DVec3::new(1000.0, 2000.0, 12.0);
    let camera = PinholeCamera::look_at(
        eye,
        eye + DVec3::new(0.3, 1.0, -0.2),
        DVec3::Z,
        55.0,
        160,
        90,
    )
    .unwrap();
    // Many overlapping, interpenetrating triangles, some crossing the near plane.
    let mut state = 0x9e37_79b9_7f4a_7c15_u64;
    let mut random = || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        (state >> 11) as f64 / (1u64 << 53) as f64
    };
    let tris: Vec<[DVec3; 3]> = (0..400)
        .map(|_| {
            let centre = eye
                + DVec3::new(
                    random() * 60.0 - 30.0,
                    random() * 80.0 - 5.0,
                    random() * 20.0 - 14.0,
                );
            std::array::from_fn(|_| {
                centre
                    + DVec3::new(
                        random() * 16.0 - 8.0,
                        random() * 16.0 - 8.0,
                        random() * 8.0 - 4.0,
                    )
            })
        })
        .collect();
    let scene = scene_of(&tris, &camera);
    let water = WaterPlane {
        level_m: 0.0,
        depth_m: 4.0,
    };
    let render = |threads: usize, offset: Vec2| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
            .install(|| render_gbuffer(&scene, &camera, offset, Some(&water), &|| {}))
    };
    for offset in sample_offsets(3) {
        let one = render(1, offset);
        assert!(one.samples.iter().any(|s| s.kind == SurfaceKind::Water));
        assert!(one.samples.iter().any(|s| s.kind == SurfaceKind::Opaque));
        assert_eq!(one, render(2, offset));
        assert_eq!(one, render(8, offset));
    }
}

#[test]
fn sample_offsets_stay_inside_the_pixel() {
    assert_eq!(sample_offsets(1), vec![Vec2::splat(0.5)]);
    let s = sample_offsets(64);
    assert_eq!(s.len(), 64);
    assert!(
        s.iter()
            .all(|o| (0.0..1.0).contains(&o.x) && (0.0..1.0).contains(&o.y))
    );
    // Stratified: every quadrant of the pixel gets about a quarter of the samples.
    for (qx, qy) in [(0, 0), (0, 1), (1, 0), (1, 1)] {
        let n = s
            .iter()
            .filter(|o| ((o.x >= 0.5) as i32, (o.y >= 0.5) as i32) == (qx, qy))
            .count();
        assert!((12..=20).contains(&n), "quadrant ({qx},{qy}) has {n}");
    }
}

/// Every sample count has its mean offset at the pixel centre, so changing the count never
/// shifts the image; and no two samples coincide.
#[test]
fn sample_offsets_are_centred_and_distinct_for_every_count() {
    for n in 1..=64u32 {
        let s = sample_offsets(n);
        assert_eq!(s.len(), n as usize);
        let mean = s.iter().copied().sum::<Vec2>() / n as f32;
        assert!(
            (mean - Vec2::splat(0.5)).length() < 1e-6,
            "n = {n}: mean {mean}"
        );
        for (i, a) in s.iter().enumerate() {
            assert!((0.0..1.0).contains(&a.x) && (0.0..1.0).contains(&a.y));
            assert!(
                s[..i].iter().all(|b| (*a - *b).length() > 1e-3),
                "n = {n}: repeat"
            );
        }
    }
}
