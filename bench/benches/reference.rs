//! Monte Carlo reference throughput, photons per second on one core (docs/accuracy.md).
//!
//!   cargo bench -p aquatint-bench --bench reference

use aquatint::optics::phase::PhaseFunction;
use aquatint::reference::{
    BeamDirection, SlabProblem, SolverSettings, Surface, ViewDirection, solve,
};
use criterion::{Criterion, Throughput, criterion_group, criterion_main};

fn photons(c: &mut Criterion) {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap();
    let phase = PhaseFunction::beardsley_zaneveld(0.87, 0.45).unwrap();
    let mut group = c.benchmark_group("Monte Carlo, one core");
    group.sample_size(10);
    let photons = 20_000;
    group.throughput(Throughput::Elements(photons));
    for (name, a, b, depth) in [
        ("Table 1 (a) green, 8 m", 0.07353, 0.035, 8.0),
        ("Table 1 (d) green, deep", 0.07353, 0.175, f64::INFINITY),
        ("turbid X = 0.3, deep", 0.1, 2.29, f64::INFINITY),
    ] {
        let problem = SlabProblem {
            absorption: a,
            scattering: b,
            phase: phase.clone(),
            depth_m: depth,
            bottom_albedo: 0.1,
            surface: Surface::Fresnel {
                refractive_index: 1.333,
            },
            source: BeamDirection::from_degrees(30.0, 0.0),
            views: vec![ViewDirection::nadir()],
            first_order_only: false,
        };
        let settings = SolverSettings {
            photons,
            batches: 32,
            seed: 1,
        };
        group.bench_function(name, |bench| {
            bench.iter(|| pool.install(|| solve(&problem, &settings).unwrap()))
        });
    }
    group.finish();
}

criterion_group!(benches, photons);
criterion_main!(benches);
