//! TIN tests: a paraboloid lake against its analytic depth, constraint edges that survive,
//! a lake with an island, a watertight water surface, the exact ray–bottom intersection on
//! a slope against the analytic answer (and the flat-bottom approximation's known error),
//! the accelerator against brute force, and every bad input of the bathymetry issue.

use aquatint::bathymetry::{
    BathymetryError, BathymetryOptions, BottomIntersector, Polyline, Shoreline, Sounding,
    SoundingSet, Tin, ValueKind, build_tin, grid_covering, resample,
};
use aquatint::budget::MemoryBudget;
use glam::{DVec2, DVec3};
use rand::{RngExt, SeedableRng};
use rand_pcg::Pcg64Mcg;
use std::collections::{HashMap, HashSet};
use std::f64::consts::PI;
use std::path::PathBuf;

// ---------------------------------------------------------------------------------------
// Builders

/// A sounding set from (x, y, value), records = lines 1, 2, … as a text file would number.
fn soundings(points: &[(f64, f64, f64)]) -> SoundingSet {
    SoundingSet {
        source: PathBuf::from("survey.xyz"),
        points: points
            .iter()
            .enumerate()
            .map(|(i, &(x, y, value))| Sounding {
                position: DVec2::new(x, y),
                value,
                record: i + 1,
            })
            .collect(),
        records_read: points.len(),
        non_finite_dropped: 0,
        first_non_finite: Vec::new(),
        grid_width: None,
    }
}

fn ring(points: Vec<DVec2>, record: usize) -> Polyline {
    Polyline {
        points,
        closed: true,
        record,
    }
}

fn shoreline(lines: Vec<Polyline>) -> Shoreline {
    Shoreline {
        source: PathBuf::from("shore.csv"),
        lines,
        records_are_features: false,
    }
}

/// `n` vertices on the circle of radius `r` around `centre`, counter-clockwise.
fn circle(centre: DVec2, r: f64, n: usize) -> Vec<DVec2> {
    (0..n)
        .map(|i| {
            let a = 2.0 * PI * i as f64 / n as f64;
            centre + r * DVec2::new(a.cos(), a.sin())
        })
        .collect()
}

/// `n` pseudo-random points in the square [−half, half]² (fixed seed: deterministic).
fn scatter(seed: u64, n: usize, half: f64) -> Vec<DVec2> {
    let mut rng = Pcg64Mcg::seed_from_u64(seed);
    (0..n)
        .map(|_| DVec2::new(rng.random_range(-half..half), rng.random_range(-half..half)))
        .collect()
}

fn options() -> BathymetryOptions {
    BathymetryOptions::default()
}

// The paraboloid lake: depth D (1 − r²/R²) inside the circle r = R.
const LAKE_R: f64 = 100.0;
const LAKE_D: f64 = 10.0;

fn paraboloid(p: DVec2) -> f64 {
    LAKE_D * (1.0 - p.length_squared() / (LAKE_R * LAKE_R))
}

fn paraboloid_lake(ring_vertices: usize, soundings_inside: usize) -> Tin {
    let points: Vec<(f64, f64, f64)> = scatter(7, soundings_inside * 2, LAKE_R)
        .into_iter()
        .filter(|p| p.length() < 0.97 * LAKE_R)
        .take(soundings_inside)
        .map(|p| (p.x, p.y, paraboloid(p)))
        .collect();
    let shore = shoreline(vec![ring(circle(DVec2::ZERO, LAKE_R, ring_vertices), 1)]);
    build_tin(
        &soundings(&points),
        Some(&shore),
        &options(),
        &MemoryBudget::for_machine(),
    )
    .expect("lake builds")
}

fn corners(tin: &Tin, t: &[u32; 3]) -> [DVec2; 3] {
    t.map(|v| tin.positions[v as usize])
}

fn twice_area(c: [DVec2; 3]) -> f64 {
    (c[1] - c[0]).perp_dot(c[2] - c[0])
}

/// Radius of the smallest circle enclosing the triangle: the circumradius of an acute
/// triangle, half the longest edge of an obtuse (or right) one.
fn enclosing_radius(c: [DVec2; 3]) -> f64 {
    let l = [
        c[0].distance(c[1]),
        c[1].distance(c[2]),
        c[2].distance(c[0]),
    ];
    let longest = l[0].max(l[1]).max(l[2]);
    let others_2: f64 = l.iter().map(|x| x * x).sum::<f64>() - longest * longest;
    if longest * longest >= others_2 {
        longest / 2.0
    } else {
        l[0] * l[1] * l[2] / (2.0 * twice_area(c).abs())
    }
}

fn edge(a: u32, b: u32) -> [u32; 2] {
    [a.min(b), a.max(b)]
}

// ---------------------------------------------------------------------------------------
// Interpolation

/// Error bound (stated here, derived for this f): for f = D (1 − |x|²/R²) the linear
/// interpolant on a triangle with circumcentre o and circumradius ρ is exactly
/// I f(x) − f(x) = −(D/R²)(ρ² − |x − o|²), since |x|² − (ρ² − |x − o|²) is linear and the two
/// agree at the vertices. Over the triangle ρ² − |x − o|² ≤ m², m the radius of its
/// smallest enclosing circle (ρ for an acute triangle, half the longest edge otherwise;
/// m ≤ h/√3 for the longest edge h, against the 1-D h²·|f''|/8 = h²·D/(4R²)). So the
/// interpolated depth is never deeper than the analytic one and at most D·m²/R² shallower.
/// The ring vertices lie on r = R where f = 0, the depth the shoreline gets.
#[test]
fn paraboloid_lake_resamples_within_the_linear_interpolation_bound() {
    let ring_vertices = 256;
    let tin = paraboloid_lake(ring_vertices, 3000);
    let m_max = tin
        .water_triangles
        .iter()
        .map(|t| enclosing_radius(corners(&tin, t)))
        .fold(0.0, f64::max);
    let bound = LAKE_D * m_max * m_max / (LAKE_R * LAKE_R);
    assert!(bound < 0.5, "a meaningful bound: {bound} m");
    // f32 storage: half an ulp of 10 m is 5e-7 m.
    let slack = 2e-6;

    let cell_m = 1.0;
    let (nw, w, h) = grid_covering(&tin, cell_m);
    assert!(w >= 200 && h >= 200 && w <= 202 && h <= 202, "{w} × {h}");
    let grid = resample(&tin, nw, cell_m, w, h).expect("grid");
    let inscribed = LAKE_R * (PI / ring_vertices as f64).cos();
    let (mut checked, mut worst) = (0, 0.0f64);
    for row in 0..h {
        for col in 0..w {
            let p = grid.cell_centre(col, row);
            let d = grid.at(col, row);
            if p.length() > LAKE_R {
                assert!(d.is_nan(), "land at {p}: {d}");
            } else if p.length() < inscribed - 1e-6 {
                assert!(d.is_finite(), "water at {p}");
            }
            if d.is_finite() {
                let error = d as f64 - paraboloid(p);
                assert!(error <= slack, "deeper than analytic at {p}: {error}");
                assert!(
                    error >= -bound - slack,
                    "beyond the bound at {p}: {error} vs {bound}"
                );
                worst = worst.max(-error);
                checked += 1;
            }
        }
    }
    assert!(checked > 30_000, "{checked} cells checked");
    eprintln!("paraboloid lake: worst error {worst:.4} m, bound {bound:.4} m over {checked} cells");
}

#[test]
fn resampling_is_deterministic_over_thread_counts_and_rebuilds() {
    let tin = paraboloid_lake(64, 500);
    let again = paraboloid_lake(64, 500);
    assert_eq!(tin, again, "same input, same TIN");
    let (nw, w, h) = grid_covering(&tin, 0.7);
    let run = |threads| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .expect("pool")
            .install(|| resample(&tin, nw, 0.7, w, h).expect("grid"))
    };
    let bits = |g: &aquatint::bathymetry::DepthGrid| {
        g.depth_m.iter().map(|d| d.to_bits()).collect::<Vec<_>>()
    };
    assert_eq!(bits(&run(1)), bits(&run(3)));
}

/// A cell centre exactly on a shared edge or vertex is written once and never missed: a
/// grid of unit squares, each cut into two triangles, sampled at the vertices and edges.
#[test]
fn cells_on_shared_edges_are_neither_missed_nor_doubled() {
    let mut points = Vec::new();
    for y in 0..=4 {
        for x in 0..=4 {
            points.push((x as f64, y as f64, 1.0 + x as f64));
        }
    }
    let tin = build_tin(
        &soundings(&points),
        None,
        &options(),
        &MemoryBudget::for_machine(),
    )
    .expect("tin");
    // Cells of 0.5 m whose centres land on every vertex, edge midpoint and face centre.
    let grid = resample(&tin, DVec2::new(-0.25, 4.25), 0.5, 9, 9).expect("grid");
    for row in 0..9 {
        for col in 0..9 {
            let p = grid.cell_centre(col, row);
            let d = grid.at(col, row) as f64;
            assert!((d - (1.0 + p.x)).abs() < 1e-6, "at {p}: {d}");
        }
    }
}

// ---------------------------------------------------------------------------------------
// Constraints, classes, watertightness

/// A star-shaped (concave) lake: most of its edges are not Delaunay edges of the points, so
/// they exist only because they are constraints.
fn star_lake() -> (Tin, Vec<DVec2>) {
    let star: Vec<DVec2> = (0..40)
        .map(|i| {
            let a = 2.0 * PI * i as f64 / 40.0;
            let r = if i % 2 == 0 { 100.0 } else { 45.0 };
            r * DVec2::new(a.cos(), a.sin())
        })
        .collect();
    let points: Vec<(f64, f64, f64)> = scatter(11, 3000, 110.0)
        .into_iter()
        .map(|p| (p.x, p.y, 5.0 - p.length() / 25.0))
        .collect();
    let shore = shoreline(vec![ring(star.clone(), 1)]);
    let tin = build_tin(
        &soundings(&points),
        Some(&shore),
        &options(),
        &MemoryBudget::for_machine(),
    )
    .expect("star lake");
    (tin, star)
}

#[test]
fn every_shoreline_segment_is_a_chain_of_tin_constraint_edges() {
    let (tin, star) = star_lake();
    let mut tin_edges = HashSet::new();
    for t in tin.water_triangles.iter().chain(&tin.land_triangles) {
        for k in 0..3 {
            tin_edges.insert(edge(t[k], t[(k + 1) % 3]));
        }
    }
    let constraints: HashSet<[u32; 2]> = tin.constraint_edges.iter().copied().collect();
    for k in 0..star.len() {
        let (a, b) = (star[k], star[(k + 1) % star.len()]);
        let length = a.distance(b);
        // TIN vertices on the segment, in order from a to b.
        let mut on: Vec<(f64, u32)> = tin
            .positions
            .iter()
            .enumerate()
            .filter_map(|(i, &p)| {
                let s = (p - a).dot(b - a) / (length * length);
                let off = (p - a).perp_dot(b - a).abs() / length;
                (off < 1e-9 * length && (-1e-12..=1.0 + 1e-12).contains(&s))
                    .then_some((s, i as u32))
            })
            .collect();
        on.sort_by(|x, y| x.0.total_cmp(&y.0));
        assert!(on.len() >= 2, "segment {k} has its end vertices");
        assert!(on[0].0.abs() < 1e-12 && (on[on.len() - 1].0 - 1.0).abs() < 1e-12);
        for pair in on.windows(2) {
            let e = edge(pair[0].1, pair[1].1);
            assert!(tin_edges.contains(&e), "segment {k}: edge {e:?} missing");
            assert!(
                constraints.contains(&e),
                "segment {k}: edge {e:?} not a constraint"
            );
        }
    }
    // The star's inner corners make concave water: land faces reach in between its arms.
    let grid = resample(&tin, DVec2::new(-100.0, 100.0), 1.0, 200, 200).expect("grid");
    let between_arms = DVec2::new(70.0 * (PI / 20.0).cos(), 70.0 * (PI / 20.0).sin());
    let col = ((between_arms.x + 100.0) / 1.0) as usize;
    let row = ((100.0 - between_arms.y) / 1.0) as usize;
    assert!(grid.at(col, row).is_nan(), "between two arms is land");
    assert!(grid.at(100, 100).is_finite(), "the centre is water");
}

/// Interior edges shared by exactly two water triangles, in opposite directions; edges of
/// one water triangle only (the boundary) are all shoreline constraint edges.
fn assert_watertight(tin: &Tin) {
    let constraints: HashSet<[u32; 2]> = tin.constraint_edges.iter().copied().collect();
    let mut uses: HashMap<[u32; 2], Vec<bool>> = HashMap::new();
    for t in &tin.water_triangles {
        assert!(twice_area(corners(tin, t)) > 0.0, "counter-clockwise {t:?}");
        for k in 0..3 {
            let (a, b) = (t[k], t[(k + 1) % 3]);
            uses.entry(edge(a, b)).or_default().push(a < b);
        }
    }
    let mut boundary = 0;
    for (e, directions) in &uses {
        match directions.as_slice() {
            [one, other] => assert_ne!(one, other, "edge {e:?} used twice the same way"),
            [_] => {
                boundary += 1;
                assert!(
                    constraints.contains(e),
                    "open edge {e:?} is no shoreline edge"
                );
            }
            more => panic!("edge {e:?} used by {} water triangles", more.len()),
        }
    }
    assert!(boundary > 0);
    let (positions, triangles) = tin.water_surface_mesh(3.5);
    assert_eq!(triangles.len(), tin.water_triangles.len());
    for (mesh_t, tin_t) in triangles.iter().zip(&tin.water_triangles) {
        for k in 0..3 {
            let p = positions[mesh_t[k] as usize];
            assert_eq!(p, tin.positions[tin_t[k] as usize].extend(3.5));
        }
    }
    let (bottom, all) = tin.bottom_mesh(3.5);
    assert_eq!(
        all.len(),
        tin.water_triangles.len() + tin.land_triangles.len()
    );
    for (v, p) in bottom.iter().enumerate() {
        assert_eq!(p.z, 3.5 - tin.depth_m[v]);
    }
}

#[test]
fn water_surfaces_are_watertight() {
    assert_watertight(&paraboloid_lake(128, 1500));
    assert_watertight(&star_lake().0);
    assert_watertight(&lake_with_island());
}

fn lake_with_island() -> Tin {
    let island_centre = DVec2::new(40.0, 0.0);
    let points: Vec<(f64, f64, f64)> = scatter(3, 6000, 120.0)
        .into_iter()
        .filter_map(|p| {
            let to_island = p.distance(island_centre);
            let to_shore = (p.length() - LAKE_R).abs();
            // Keep clear of both rings (their polygons are inscribed in the circles).
            if (to_island - 20.0).abs() < 0.5 || to_shore < 0.5 {
                None
            } else if to_island < 20.0 {
                Some((p.x, p.y, -1.0)) // 1 m above the level: dry island
            } else {
                Some((p.x, p.y, paraboloid(p)))
            }
        })
        .collect();
    let shore = shoreline(vec![
        ring(circle(DVec2::ZERO, LAKE_R, 128), 1),
        ring(circle(island_centre, 20.0, 64), 130),
    ]);
    build_tin(
        &soundings(&points),
        Some(&shore),
        &options(),
        &MemoryBudget::for_machine(),
    )
    .expect("lake with island")
}

#[test]
fn lake_with_island_is_classified_by_even_odd() {
    let tin = lake_with_island();
    let r = &tin.report;
    assert_eq!(r.islands, 1);
    assert!(
        r.outside_shoreline > 100,
        "soundings beyond the shore and on the island"
    );
    assert_eq!(r.clamped_positive_land + r.clamped_negative_water, 0);
    let grid = resample(&tin, DVec2::new(-120.0, 120.0), 1.0, 240, 240).expect("grid");
    let (mut island, mut water, mut outside) = (0, 0, 0);
    for row in 0..240 {
        for col in 0..240 {
            let p = grid.cell_centre(col, row);
            let d = grid.at(col, row);
            let to_island = p.distance(DVec2::new(40.0, 0.0));
            if to_island < 19.5 {
                assert!(d.is_nan(), "island at {p}");
                island += 1;
            } else if to_island > 20.5 && p.length() < 99.5 {
                assert!(d.is_finite() && d >= 0.0, "water at {p}: {d}");
                water += 1;
            } else if p.length() > 100.5 {
                assert!(d.is_nan(), "beyond the shore at {p}");
                outside += 1;
            }
        }
    }
    assert!(island > 1000 && water > 20_000 && outside > 5_000);
    // Depth stays 0 along the shoreline: every constraint vertex has depth 0.
    for e in &tin.constraint_edges {
        for &v in e {
            assert_eq!(tin.depth_m[v as usize], 0.0);
        }
    }
}

// ---------------------------------------------------------------------------------------
// Ray–bottom intersection

/// A planar slope: depth s·x below the level, on scattered points (a linear function is
/// reproduced exactly by the TIN, so the intersection must match the analytic plane).
fn slope_tin(s: f64) -> Tin {
    let points: Vec<(f64, f64, f64)> = scatter(5, 4000, 100.0)
        .into_iter()
        .map(|p| (p.x + 110.0, p.y, s * (p.x + 110.0)))
        .collect();
    build_tin(
        &soundings(&points),
        None,
        &options(),
        &MemoryBudget::for_machine(),
    )
    .expect("slope")
}

/// Derivation of the flat-bottom error on a slope. Let the depth grow along +x as
/// z_d(x) = s·x, the bottom z = L − s·x under the level L. A refracted ray leaves P = (x₀, y₀, L)
/// with direction (sinθ cosφ, sinθ sinφ, −cosθ): θ from the downward vertical (μ = cosθ),
/// φ the azimuth from the direction of increasing depth. It meets the bottom where
/// L − t cosθ = L − s (x₀ + t sinθ cosφ), i.e. at
///     r = s x₀ / (cosθ − s sinθ cosφ) = (z_d / μ) / (1 − s tanθ cosφ),
/// with z_d = s x₀ the depth under P. The flat-bottom r = z_d/μ is thus off by the factor
/// 1 − s tanθ cosφ: too short looking down-slope (cosφ > 0), too long looking up-slope,
/// exact looking along the depth contours (cosφ = 0) or straight down (θ = 0), and the
/// exact ray never reaches the bottom when s tanθ cosφ ≥ 1.
#[test]
fn exact_intersection_on_a_slope_matches_the_plane_and_the_flat_bottom_factor() {
    let level = 2.0;
    let p0 = DVec2::new(110.0, 3.0);
    eprintln!("flat-bottom r = z_d/mu against the exact r on a planar slope (relative error):");
    eprintln!("  slope  theta  phi=0 (down-slope)  phi=90  phi=180 (up-slope)");
    for s in [0.05, 0.2] {
        let tin = slope_tin(s);
        let bottom = BottomIntersector::new(&tin, level);
        // z_d under P from the TIN itself (one cell centred on P).
        let under_p = resample(&tin, p0 + DVec2::new(-0.5, 0.5), 1.0, 1, 1).expect("cell");
        let z_d = under_p.depth_m[0] as f64;
        assert!((z_d - s * p0.x).abs() < 1e-5 * z_d);
        let z_d = s * p0.x; // exact, without the grid's f32 rounding
        for theta_deg in [0.0, 1e-7, 10.0, 30.0, 48.6, 70.0] {
            let mut row = Vec::new();
            for phi_deg in [0.0, 45.0, 90.0, 180.0, 250.0] {
                let (theta, phi) = (f64::to_radians(theta_deg), f64::to_radians(phi_deg));
                let d = DVec3::new(
                    theta.sin() * phi.cos(),
                    theta.sin() * phi.sin(),
                    -theta.cos(),
                );
                let factor = 1.0 - s * theta.tan() * phi.cos();
                let exact = s * p0.x / (theta.cos() - s * theta.sin() * phi.cos());
                let q = p0 + exact * DVec2::new(d.x, d.y);
                if !(q.x > 20.0 && q.x < 200.0 && q.y.abs() < 90.0) {
                    row.push(f64::NAN); // the bottom point lies beyond the survey
                    continue;
                }
                let t = bottom
                    .first_hit(p0.extend(level), d, 1e4)
                    .unwrap_or_else(|| panic!("no hit: s {s}, theta {theta_deg}, phi {phi_deg}"));
                assert!(
                    (t - exact).abs() <= 1e-9 * exact,
                    "s {s}, theta {theta_deg}, phi {phi_deg}: {t} vs {exact}"
                );
                let flat = z_d / theta.cos();
                assert!(
                    (flat / t - factor).abs() <= 1e-9,
                    "flat/exact {} vs 1 − s tanθ cosφ = {factor}",
                    flat / t
                );
                row.push(flat / t - 1.0);
            }
            eprintln!(
                "  {s:.2}  {theta_deg:5.1}°  {:+.4}  {:+.4}  {:+.4}  (factor 1 − s tanθ cosφ − 1)",
                row[0], row[2], row[3]
            );
        }
        // Beyond max_t: no hit; a ray pointing up: no hit.
        let down = DVec3::NEG_Z;
        assert_eq!(bottom.first_hit(p0.extend(level), down, 0.9 * z_d), None);
        assert_eq!(bottom.first_hit(p0.extend(level), DVec3::Z, 1e4), None);
    }
}

/// Möller–Trumbore against every triangle: the reference for the accelerator.
fn brute_force(positions: &[DVec3], triangles: &[[u32; 3]], o: DVec3, d: DVec3) -> Option<f64> {
    let mut best: Option<f64> = None;
    for t in triangles {
        let [a, b, c] = t.map(|v| positions[v as usize]);
        let (e1, e2) = (b - a, c - a);
        let p = d.cross(e2);
        let det = e1.dot(p);
        if det.abs() < 1e-14 {
            continue;
        }
        let s = o - a;
        let u = s.dot(p) / det;
        let q = s.cross(e1);
        let v = d.dot(q) / det;
        let t = e2.dot(q) / det;
        if u >= 0.0 && v >= 0.0 && u + v <= 1.0 && t >= 0.0 && best.is_none_or(|b| t < b) {
            best = Some(t);
        }
    }
    best
}

#[test]
fn accelerator_agrees_with_brute_force_over_water_and_land() {
    let tin = lake_with_island();
    let level = 0.0;
    let (positions, triangles) = tin.bottom_mesh(level);
    let bottom = BottomIntersector::new(&tin, level);
    let mut rng = Pcg64Mcg::seed_from_u64(99);
    let mut hits = 0;
    for _ in 0..300 {
        let o = DVec3::new(
            rng.random_range(-130.0..130.0),
            rng.random_range(-130.0..130.0),
            rng.random_range(0.0..3.0),
        );
        let theta = rng.random_range(0.0..1.45f64);
        let phi = rng.random_range(0.0..2.0 * PI);
        let d = DVec3::new(
            theta.sin() * phi.cos(),
            theta.sin() * phi.sin(),
            -theta.cos(),
        );
        let expected = brute_force(&positions, &triangles, o, d);
        let got = bottom.first_hit(o, d, 1e4);
        match (expected, got) {
            (Some(e), Some(g)) => {
                assert!((e - g).abs() <= 1e-9 * e.max(1.0), "{o} {d}: {g} vs {e}");
                hits += 1;
            }
            (None, None) => {}
            _ => panic!("{o} {d}: accelerator {got:?}, brute force {expected:?}"),
        }
    }
    assert!(hits > 100, "{hits} hits");
    fn is_sync<T: Sync>(_: &T) {}
    is_sync(&bottom);
}

// ---------------------------------------------------------------------------------------
// Bad input

fn square_with_centre() -> Vec<(f64, f64, f64)> {
    vec![
        (0.0, 0.0, 1.0),
        (10.0, 0.0, 2.0),
        (10.0, 10.0, 3.0),
        (0.0, 10.0, 4.0),
        (5.0, 5.0, 6.0),
    ]
}

#[test]
fn fewer_than_three_points_is_an_error_naming_the_file() {
    for points in [
        vec![],
        vec![(0.0, 0.0, 1.0)],
        vec![(0.0, 0.0, 1.0), (1.0, 0.0, 1.0)],
    ] {
        let n = points.len();
        let e = build_tin(
            &soundings(&points),
            None,
            &options(),
            &MemoryBudget::for_machine(),
        )
        .unwrap_err();
        assert!(matches!(e, BathymetryError::TooFewPoints { distinct, .. } if distinct == n));
        assert!(e.to_string().starts_with("survey.xyz: only"), "{e}");
    }
    // Three records, but two are the same point.
    let e = build_tin(
        &soundings(&[(0.0, 0.0, 1.0), (0.0, 0.0, 2.0), (1.0, 1.0, 1.0)]),
        None,
        &options(),
        &MemoryBudget::for_machine(),
    )
    .unwrap_err();
    assert!(
        matches!(
            e,
            BathymetryError::TooFewPoints {
                distinct: 2,
                points: 3,
                ..
            }
        ),
        "{e}"
    );
}

#[test]
fn collinear_points_are_an_error() {
    let transect: Vec<(f64, f64, f64)> = (0..20).map(|i| (i as f64, 2.0 * i as f64, 1.0)).collect();
    let e = build_tin(
        &soundings(&transect),
        None,
        &options(),
        &MemoryBudget::for_machine(),
    )
    .unwrap_err();
    assert!(
        matches!(e, BathymetryError::Collinear { distinct: 20, .. }),
        "{e}"
    );
    let text = e.to_string();
    assert!(
        text.contains("survey.xyz")
            && text.contains("(0.000, 0.000)")
            && text.contains("(19.000, 38.000)"),
        "{text}"
    );
}

#[test]
fn exact_duplicates_merge_to_the_mean_and_are_counted() {
    let mut points = square_with_centre();
    points.push((5.0, 5.0, 8.0));
    points.push((10.0, 0.0, 2.0));
    for tolerance in [0.0, 0.01] {
        let options = BathymetryOptions {
            merge_tolerance_m: tolerance,
            ..options()
        };
        let tin = build_tin(
            &soundings(&points),
            None,
            &options,
            &MemoryBudget::for_machine(),
        )
        .expect("tin");
        assert_eq!(tin.report.merged, 2);
        assert_eq!(tin.positions.len(), 5);
        let centre = tin
            .positions
            .iter()
            .position(|&p| p == DVec2::new(5.0, 5.0))
            .expect("centre");
        assert_eq!(tin.depth_m[centre], 7.0);
        assert_eq!(tin.water_triangles.len(), 4);
    }
}

#[test]
fn near_duplicates_merge_within_the_tolerance_and_the_report_says_so() {
    let mut points = square_with_centre();
    points.push((5.004, 5.003, 8.0)); // 5 mm from the centre
    points.push((5.03, 5.0, 8.0)); // 3 cm: a point of its own
    let tin = build_tin(
        &soundings(&points),
        None,
        &options(),
        &MemoryBudget::for_machine(),
    )
    .expect("tin");
    assert_eq!(tin.report.merged, 1);
    assert_eq!(tin.report.merge_tolerance_m, 0.01);
    assert_eq!(tin.positions.len(), 6);
    let text = tin.report.to_string();
    assert!(text.contains("1 merged (closer than 0.01 m)"), "{text}");
    let exact_only = BathymetryOptions {
        merge_tolerance_m: 0.0,
        ..options()
    };
    let tin = build_tin(
        &soundings(&points),
        None,
        &exact_only,
        &MemoryBudget::for_machine(),
    )
    .expect("tin");
    assert_eq!(tin.report.merged, 0);
    assert_eq!(tin.positions.len(), 7);
}

#[test]
fn self_crossing_shoreline_is_split_and_reported_without_panic() {
    let points: Vec<(f64, f64, f64)> = scatter(1, 400, 60.0)
        .into_iter()
        .map(|p| (p.x, p.y, 3.0))
        .collect();
    // A bow tie: the ring crosses itself at the origin.
    let bow_tie = [(-50.0, -50.0), (50.0, 50.0), (50.0, -50.0), (-50.0, 50.0)]
        .map(|(x, y)| DVec2::new(x, y))
        .to_vec();
    let shore = shoreline(vec![ring(bow_tie, 3)]);
    let tin = build_tin(
        &soundings(&points),
        Some(&shore),
        &options(),
        &MemoryBudget::for_machine(),
    )
    .expect("bow tie");
    assert!(tin.report.crossings_split >= 1, "{}", tin.report);
    assert_eq!(tin.report.crossing_polylines, vec!["line 3".to_owned()]);
    assert!(
        tin.report.to_string().contains("crossings split (line 3)"),
        "{}",
        tin.report
    );
    assert_watertight(&tin);
    // Both lobes of the bow tie are water, above and below them is land.
    let grid = resample(&tin, DVec2::new(-60.0, 60.0), 1.0, 120, 120).expect("grid");
    let at = |x: f64, y: f64| grid.at((x + 60.0) as usize, (60.0 - y) as usize);
    assert!(at(-30.5, 0.5).is_finite() && at(30.5, 0.5).is_finite());
    assert!(at(0.5, 30.5).is_nan() && at(0.5, -30.5).is_nan());

    // Two squares overlapping: their crossings are split, both records named, and the
    // overlap (inside two rings) is land by even-odd.
    let a =
        [(-40.0, -40.0), (10.0, -40.0), (10.0, 10.0), (-40.0, 10.0)].map(|(x, y)| DVec2::new(x, y));
    let b =
        [(-10.0, -10.0), (40.0, -10.0), (40.0, 40.0), (-10.0, 40.0)].map(|(x, y)| DVec2::new(x, y));
    let shore = shoreline(vec![ring(a.to_vec(), 1), ring(b.to_vec(), 7)]);
    let tin = build_tin(
        &soundings(&points),
        Some(&shore),
        &options(),
        &MemoryBudget::for_machine(),
    )
    .expect("overlap");
    assert_eq!(tin.report.crossings_split, 2, "{}", tin.report);
    assert_eq!(
        tin.report.crossing_polylines,
        vec!["line 1".to_owned(), "line 7".to_owned()]
    );
    let grid = resample(&tin, DVec2::new(-60.0, 60.0), 1.0, 120, 120).expect("grid");
    let at = |x: f64, y: f64| grid.at((x + 60.0) as usize, (60.0 - y) as usize);
    assert!(at(0.5, 0.5).is_nan(), "the overlap is land");
    assert!(at(-30.5, -30.5).is_finite() && at(30.5, 30.5).is_finite());
}

#[test]
fn shoreline_outside_the_soundings_is_an_error_naming_the_ring() {
    let points: Vec<(f64, f64, f64)> = scatter(2, 100, 10.0)
        .into_iter()
        .map(|p| (p.x, p.y, 2.0))
        .collect();
    let far = ring(circle(DVec2::new(200.0, 0.0), 20.0, 16), 7);
    let e = build_tin(
        &soundings(&points),
        Some(&shoreline(vec![far])),
        &options(),
        &MemoryBudget::for_machine(),
    )
    .unwrap_err();
    assert!(
        matches!(e, BathymetryError::WaterWithoutSoundings { .. }),
        "{e}"
    );
    let text = e.to_string();
    assert!(
        text.starts_with("shore.csv: line 7:") && text.contains("survey.xyz"),
        "{text}"
    );

    // Partly outside: the ring's vertices extend the hull at depth 0, and it is reported.
    let wide = ring(circle(DVec2::ZERO, 11.0, 32), 1);
    let tin = build_tin(
        &soundings(&points),
        Some(&shoreline(vec![wide])),
        &options(),
        &MemoryBudget::for_machine(),
    )
    .expect("tin");
    assert!(tin.report.shoreline_outside_hull > 10, "{}", tin.report);
    assert!(tin.report.shoreline_outside_hull < 32);
}

#[test]
fn contradictory_depths_are_clamped_and_reported_with_their_lines() {
    let mut points: Vec<(f64, f64, f64)> = scatter(4, 300, 60.0)
        .into_iter()
        .filter(|p| (p.length() - 40.0).abs() > 1.0)
        .map(|p| (p.x, p.y, if p.length() < 40.0 { 4.0 } else { -2.0 }))
        .collect();
    points.push((55.0, 0.0, 3.0)); // on land, "3 m deep"
    points.push((0.0, 5.0, -1.5)); // in the lake, "1.5 m above the level"
    let n = points.len();
    let shore = shoreline(vec![ring(circle(DVec2::ZERO, 40.0, 64), 1)]);
    let tin = build_tin(
        &soundings(&points),
        Some(&shore),
        &options(),
        &MemoryBudget::for_machine(),
    )
    .expect("tin");
    let r = &tin.report;
    assert_eq!(r.clamped_positive_land, 1, "{r}");
    assert_eq!(r.clamped_negative_water, 1, "{r}");
    assert_eq!(
        r.first_clamped,
        vec![format!("line {}", n - 1), format!("line {n}")]
    );
    assert!(r.to_string().contains(&format!("line {}", n - 1)), "{r}");
    for p in [DVec2::new(55.0, 0.0), DVec2::new(0.0, 5.0)] {
        let v = tin
            .positions
            .iter()
            .position(|&q| q == p)
            .expect("vertex kept");
        assert_eq!(tin.depth_m[v], 0.0);
    }
    assert!(r.outside_shoreline > 50);
}

#[test]
fn non_finite_values_are_refused_before_spade_sees_them() {
    for (bad, what) in [
        ((5.0, 5.0, f64::NAN), "value"),
        ((f64::INFINITY, 5.0, 1.0), "x coordinate"),
        ((5.0, f64::NEG_INFINITY, 1.0), "y coordinate"),
        ((5.0, 5.0, f64::MAX), "value"), // finite, but + the offset overflows
    ] {
        let mut points = square_with_centre();
        points.insert(2, bad);
        let options = BathymetryOptions {
            datum_offset_m: f64::MAX,
            ..options()
        };
        let options = if what == "value" && bad.2.is_nan() {
            self::options()
        } else {
            options
        };
        let e = build_tin(
            &soundings(&points),
            None,
            &options,
            &MemoryBudget::for_machine(),
        )
        .unwrap_err();
        let text = e.to_string();
        assert!(text.starts_with("survey.xyz: line 3: non-finite"), "{text}");
        assert!(text.contains(what), "{text}");
    }
    let mut lake = circle(DVec2::ZERO, 5.0, 8);
    lake[3].y = f64::NAN;
    let e = build_tin(
        &soundings(&square_with_centre()),
        Some(&shoreline(vec![ring(lake, 12)])),
        &options(),
        &MemoryBudget::for_machine(),
    )
    .unwrap_err();
    assert!(
        e.to_string()
            .starts_with("shore.csv: line 12: non-finite shoreline"),
        "{e}"
    );
}

#[test]
fn other_bad_input_gives_errors_not_panics() {
    // A ring of two distinct points.
    let two = ring(
        vec![
            DVec2::new(1.0, 1.0),
            DVec2::new(2.0, 2.0),
            DVec2::new(1.0, 1.0),
        ],
        4,
    );
    let e = build_tin(
        &soundings(&square_with_centre()),
        Some(&shoreline(vec![two])),
        &options(),
        &MemoryBudget::for_machine(),
    )
    .unwrap_err();
    assert!(
        matches!(e, BathymetryError::DegeneratePolyline { distinct: 2, .. }),
        "{e}"
    );
    assert!(
        e.to_string().starts_with("shore.csv: line 4: a ring"),
        "{e}"
    );
    // Options out of range.
    for tolerance in [-1.0, f64::NAN, f64::INFINITY] {
        let bad = BathymetryOptions {
            merge_tolerance_m: tolerance,
            ..options()
        };
        let e = build_tin(
            &soundings(&square_with_centre()),
            None,
            &bad,
            &MemoryBudget::for_machine(),
        )
        .unwrap_err();
        assert!(matches!(
            e,
            BathymetryError::InvalidOption {
                what: "merge_tolerance_m",
                ..
            }
        ));
    }
    // Coordinates beyond spade's range: refused before spade sees them, naming the record.
    let huge: Vec<(f64, f64, f64)> = square_with_centre()
        .into_iter()
        .map(|(x, y, d)| (x * 1e62, y * 1e62, d))
        .collect();
    let e = build_tin(
        &soundings(&huge),
        None,
        &options(),
        &MemoryBudget::for_machine(),
    )
    .unwrap_err();
    assert!(
        matches!(e, BathymetryError::CoordinateOutOfRange { .. }),
        "{e}"
    );
    assert!(e.to_string().contains("too large to triangulate"), "{e}");
    // Grids that cannot be made.
    let tin = build_tin(
        &soundings(&square_with_centre()),
        None,
        &options(),
        &MemoryBudget::for_machine(),
    )
    .expect("tin");
    for (cell, w, h) in [
        (0.0, 10, 10),
        (f64::NAN, 10, 10),
        (1.0, 0, 10),
        (1.0, 1 << 20, 1 << 20),
    ] {
        assert!(resample(&tin, DVec2::ZERO, cell, w, h).is_err());
    }
    assert_eq!(grid_covering(&tin, -1.0).1, 0);
    // A ray with NaN in it finds nothing.
    let bottom = BottomIntersector::new(&tin, 0.0);
    assert_eq!(
        bottom.first_hit(DVec3::new(5.0, 5.0, f64::NAN), DVec3::NEG_Z, 10.0),
        None
    );
    assert_eq!(
        bottom.first_hit(DVec3::new(5.0, 5.0, 0.0), DVec3::ZERO, 10.0),
        None
    );
}

#[test]
fn elevations_and_the_datum_offset_give_depth_below_the_level() {
    // Elevations −3 (3 m below the datum) with the level 1 m above the datum (offset −1)…
    let points: Vec<(f64, f64, f64)> = square_with_centre()
        .into_iter()
        .map(|(x, y, _)| (x, y, -3.0))
        .collect();
    let options = BathymetryOptions {
        value_kind: ValueKind::Elevation,
        datum_offset_m: -1.0,
        ..options()
    };
    let tin = build_tin(
        &soundings(&points),
        None,
        &options,
        &MemoryBudget::for_machine(),
    )
    .expect("tin");
    // …are 4 m below the level.
    assert!(tin.depth_m.iter().all(|&d| d == 4.0), "{:?}", tin.depth_m);
}

#[test]
fn a_shoreline_of_open_lines_only_is_refused_not_read_as_all_water() {
    let points = scatter(5, 200, 100.0);
    let survey: Vec<(f64, f64, f64)> = points.iter().map(|p| (p.x, p.y, 3.0)).collect();
    let mut coast = ring(
        vec![
            DVec2::new(-90.0, 0.0),
            DVec2::new(0.0, 10.0),
            DVec2::new(90.0, 0.0),
        ],
        4,
    );
    coast.closed = false;
    let e = build_tin(
        &soundings(&survey),
        Some(&shoreline(vec![coast])),
        &options(),
        &MemoryBudget::for_machine(),
    )
    .unwrap_err();
    let message = e.to_string();
    assert!(message.contains("no closed ring"), "{message}");
}
