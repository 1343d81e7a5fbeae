//! TIN building, resampling and ray–bottom intersection at survey scale (docs/performance.md;
//! the target: 1 M soundings with a 10 k-vertex shoreline in ≤ 3 s on one core).
//!
//!   RAYON_NUM_THREADS=1 cargo bench -p aquatint-bench --bench bathymetry

use aquatint::bathymetry::{
    BathymetryOptions, BottomIntersector, Polyline, Shoreline, Sounding, SoundingSet, Tin,
    build_tin, resample,
};
use aquatint::budget::MemoryBudget;
use criterion::{Criterion, criterion_group, criterion_main};
use glam::{DVec2, DVec3};
use std::f64::consts::PI;
use std::hint::black_box;
use std::path::PathBuf;
use std::time::Duration;

/// splitmix64: a fixed, dependency-free stream of pseudo-random numbers in [0, 1).
struct Stream(u64);

impl Stream {
    fn next(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// A 1 km² bay at georeferenced coordinates: `n` soundings scattered over it, depth rising
/// to the shore; the shoreline a wavy ring of `ring_vertices` vertices.
fn survey(n: usize, ring_vertices: usize) -> (SoundingSet, Shoreline) {
    let centre = DVec2::new(500_000.0, 6_650_000.0);
    let mut s = Stream(1);
    let points = (0..n)
        .map(|i| {
            let p = DVec2::new(s.next() - 0.5, s.next() - 0.5) * 1000.0;
            Sounding {
                position: centre + p,
                value: 20.0 * (1.0 - p.length_squared() / 450.0f64.powi(2)) + 0.1 * s.next(),
                record: i + 1,
            }
        })
        .collect();
    let ring = (0..ring_vertices)
        .map(|i| {
            let a = 2.0 * PI * i as f64 / ring_vertices as f64;
            let r = 450.0 + 20.0 * (7.0 * a).sin() + 5.0 * (31.0 * a).cos();
            centre + r * DVec2::new(a.cos(), a.sin())
        })
        .collect();
    (
        SoundingSet {
            source: PathBuf::from("bench.xyz"),
            points,
            records_read: n,
            non_finite_dropped: 0,
            first_non_finite: Vec::new(),
            grid_width: None,
        },
        Shoreline {
            source: PathBuf::from("bench-shore.csv"),
            lines: vec![Polyline {
                points: ring,
                closed: true,
                record: 1,
            }],
            records_are_features: false,
        },
    )
}

fn build(c: &mut Criterion) {
    let (soundings, shore) = survey(1_000_000, 10_000);
    let options = BathymetryOptions::default();
    let tin = build_tin(
        &soundings,
        Some(&shore),
        &options,
        &MemoryBudget::for_machine(),
    )
    .unwrap();
    eprintln!("{}", tin.report);
    let mut group = c.benchmark_group("bathymetry");
    group
        .sample_size(10)
        .measurement_time(Duration::from_secs(30));
    group.bench_function("build_tin, 1 M soundings + 10 k-vertex shoreline", |b| {
        b.iter(|| {
            build_tin(
                black_box(&soundings),
                Some(&shore),
                &options,
                &MemoryBudget::for_machine(),
            )
            .unwrap()
        })
    });
    group.finish();
    use_tin(c, &tin);
}

fn use_tin(c: &mut Criterion, tin: &Tin) {
    let mut group = c.benchmark_group("bathymetry on the 1 M TIN");
    group.sample_size(10);
    // The bay's plan box, 1920 × 1080 cells.
    let west = tin
        .positions
        .iter()
        .map(|p| p.x)
        .fold(f64::INFINITY, f64::min);
    let north = tin
        .positions
        .iter()
        .map(|p| p.y)
        .fold(f64::NEG_INFINITY, f64::max);
    let cell = 1000.0 / 1920.0;
    group.bench_function("resample to 1920 x 1080", |b| {
        b.iter(|| resample(tin, DVec2::new(west, north), cell, 1920, 1080).unwrap())
    });
    group.bench_function("BottomIntersector::new", |b| {
        b.iter(|| BottomIntersector::new(tin, 0.0))
    });
    let bottom = BottomIntersector::new(tin, 0.0);
    let mut s = Stream(2);
    let rays: Vec<(DVec3, DVec3)> = (0..10_000)
        .map(|_| {
            let o = DVec3::new(
                500_000.0 + (s.next() - 0.5) * 800.0,
                6_650_000.0 + (s.next() - 0.5) * 800.0,
                0.0,
            );
            // Refracted rays stay within 48.6° of the vertical.
            let theta = s.next() * 48.6f64.to_radians();
            let phi = s.next() * 2.0 * PI;
            let d = DVec3::new(
                theta.sin() * phi.cos(),
                theta.sin() * phi.sin(),
                -theta.cos(),
            );
            (o, d)
        })
        .collect();
    group.bench_function("first_hit, 10 000 refracted rays", |b| {
        b.iter(|| {
            rays.iter()
                .filter_map(|&(o, d)| bottom.first_hit(o, d, 1e3))
                .sum::<f64>()
        })
    });
    group.finish();
}

criterion_group!(benches, build);
criterion_main!(benches);
