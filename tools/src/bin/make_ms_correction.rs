//! Generates `src/optics/data/ms_correction.csv`: the multiple-scattering correction of the
//! QSS water model (src/optics/multiple_scattering.rs), as Monte Carlo / QSS ratios.
//!
//!   cargo run --release -p aquatint-tools --bin make_ms_correction > src/optics/data/ms_correction.csv
//!
//! For every node (X, s, μ0′) it runs the reference solver (src/reference) twice with the
//! same seed — black bottom, and bottom albedo 0.1 — and tabulates for each view node
//! (μ, cos Δφ):
//! - k_column = MC(black bottom) / QSS column;
//! - k_bottom = (MC(albedo 0.1) − MC(black bottom)) / (QSS bottom(albedo 0.1) · f_ir), where
//!   f_ir = 1/(1 − 0.1 ρ(X, τ′)) is the bottom's interreflection with the column and the
//!   surface (`optics::bottom_return`, ρ itself Monte Carlo, from `make_bottom_return`),
//!   which the renderer applies with the scene's own albedo, so that k_bottom holds only
//!   what is left. k_bottom does not depend on the sun's azimuth (the bottom is lit uniformly
//!   and re-emits Lambertian light), so the five azimuth nodes are pooled into one value
//!   (with the mean of their standard errors: they share photons, so they are correlated).
//!
//! Units are optical: c′ = a + b_b = 1 m⁻¹, so a = 1 − X, b = X/B and the depth is τ′ = c′z,
//! written as s = τ′/(1 + τ′). Same seed → same table, on any number of threads.
//!
//! Where the bottom is deep, k_bottom is a difference of two nearly equal Monte Carlo numbers
//! and mostly noise. Every k_bottom whose standard error exceeds 25 % of it is replaced by a
//! log-linear extrapolation along the depth axis from the last two well-measured shallower
//! nodes of the same (X, μ0′, μ, cos Δφ) (the ratio falls about exponentially with depth in
//! turbid water), and its standard error is written as −1 to mark it. Those nodes weigh
//! little: there the bottom term is a small part of the radiance.
//!
//!   cargo run --release -p aquatint-tools --bin make_ms_correction -- --regularise RAW.csv
//!
//! applies only that last step to a table written before it (a full run takes about 30
//! minutes on two cores).

use aquatint::optics::bottom::{attenuated_to_depth, bottom_radiance};
use aquatint::optics::bottom_return::bottom_interreflection;
use aquatint::optics::multiple_scattering::{
    BOTTOM_CALIBRATION_ALBEDO, CALIBRATED_E_B, CALIBRATED_E_F, CALIBRATED_REFRACTIVE_INDEX,
    COS_DPHI_NODES, DEPTH_NODES, MU_NODES, MU0_NODES, X_NODES, depth_of_node,
};
use aquatint::optics::phase::PhaseFunction;
use aquatint::optics::qss::column_radiance;
use aquatint::reference::{
    BeamDirection, SlabProblem, SolverSettings, Surface, ViewDirection, solve,
};

const PHOTONS: u64 = 250_000;
const SEED: u64 = 20261213;

/// A table row as written.
#[derive(Clone, Copy, Debug)]
struct Row {
    node: [f64; 5],
    k_column: (f64, f64),
    k_bottom: (f64, f64),
}

fn print_row(r: &Row) {
    let [x, s, mu0, mu, c] = r.node;
    println!(
        "{x},{s},{mu0},{mu},{c},{:.6},{:.6},{:.6},{:.6}",
        r.k_column.0, r.k_column.1, r.k_bottom.0, r.k_bottom.1
    );
}

/// Pools k_bottom over the azimuth nodes, divides out the interreflection, and replaces noisy
/// k_bottom by an extrapolation along the depth axis from the last two well-measured
/// shallower nodes of the same (X, μ0′, μ, cos Δφ) (see the module docs). Rows must be in
/// generation order: depth nodes of one X block ascending.
fn regularise_bottom(rows: &mut [Row]) {
    use std::collections::HashMap;
    pool_bottom_over_azimuth(rows);
    let mut good: HashMap<[u64; 4], Vec<(f64, f64)>> = HashMap::new();
    for r in rows.iter_mut() {
        let [x, s, mu0, mu, c] = r.node;
        let key = [x.to_bits(), mu0.to_bits(), mu.to_bits(), c.to_bits()];
        if s == 0.0 {
            // Zero depth: the analytic interreflection is the whole story.
            r.k_bottom = (1.0, 0.0);
            good.entry(key).or_default().push((s, 1.0));
            continue;
        }
        let f_ir = bottom_interreflection(BOTTOM_CALIBRATION_ALBEDO, x, depth_of_node(s));
        if r.k_bottom.1 > 0.0 {
            r.k_bottom = (r.k_bottom.0 / f_ir, r.k_bottom.1 / f_ir);
        }
        let (k, se) = r.k_bottom;
        let measured = se > 0.0 && k > 0.0 && se <= NOISE_LIMIT * k;
        let history = good.entry(key).or_default();
        if measured {
            history.push((s, k));
        } else if se != 0.0 || s < 1.0 {
            r.k_bottom = (extrapolate(history, s), -1.0);
        }
    }
}

/// The bottom's share of the radiance does not depend on the sun's azimuth: the bottom's
/// irradiance is uniform over the plane and it re-emits Lambertian light, so what reaches the
/// view from it depends on μ0′ and μ alone. The five azimuth nodes of each (X, s, μ0′, μ) are
/// five estimates of one k_bottom, pooled into their inverse-variance mean. They come from the
/// same photons (one run serves all views), so they are correlated and the pooled value is
/// given the mean of their standard errors, not the smaller error of independent estimates.
fn pool_bottom_over_azimuth(rows: &mut [Row]) {
    use std::collections::HashMap;
    // Per group: Σ w k, Σ w, Σ se, count.
    let mut sums: HashMap<[u64; 4], (f64, f64, f64, f64)> = HashMap::new();
    let key = |r: &Row| {
        let [x, s, mu0, mu, _] = r.node;
        [x.to_bits(), s.to_bits(), mu0.to_bits(), mu.to_bits()]
    };
    for r in rows.iter() {
        let (k, se) = r.k_bottom;
        if se > 0.0 {
            let w = 1.0 / (se * se);
            let entry = sums.entry(key(r)).or_default();
            entry.0 += w * k;
            entry.1 += w;
            entry.2 += se;
            entry.3 += 1.0;
        }
    }
    for r in rows.iter_mut() {
        if let (Some(&(weighted, total, se_sum, n)), true) = (sums.get(&key(r)), r.k_bottom.1 > 0.0)
        {
            r.k_bottom = (weighted / total, se_sum / n);
        }
    }
}

/// The relative standard error above which a k_bottom is replaced.
const NOISE_LIMIT: f64 = 0.25;

/// k at depth node `s` from the last two measured (s, k): log-linear in s (the bottom's
/// ratio falls roughly exponentially with depth), clamped to [0.02, 1.5].
fn extrapolate(history: &[(f64, f64)], s: f64) -> f64 {
    match history {
        [.., (s1, k1), (s2, k2)] if s2 > s1 => {
            let rate = (k2 / k1).ln() / (s2 - s1);
            (k2 * (rate * (s - s2)).exp()).clamp(0.02, 1.5)
        }
        [.., (_, k)] => *k,
        [] => 1.0,
    }
}

fn header() {
    println!("# aquatint multiple-scattering correction of QSS: Monte Carlo / QSS ratios");
    println!("# generated by: cargo run --release -p aquatint-tools --bin make_ms_correction");
    println!(
        "# lobe Beardsley-Zaneveld({CALIBRATED_E_F}, {CALIBRATED_E_B}), n = {CALIBRATED_REFRACTIVE_INDEX}, photons per run {PHOTONS}, seed {SEED}, bottom calibration albedo {BOTTOM_CALIBRATION_ALBEDO}"
    );
    println!(
        "# x = b_b/(a+b_b); s = tau'/(1+tau'), tau' = (a+b_b) z; mu0 = refracted sun cosine; mu = in-water view cosine;"
    );
    println!(
        "# cos_dphi = azimuth between the refracted sun's and the view light's propagation (-1: sun behind the viewer)"
    );
    println!(
        "# k_bottom_se = -1 marks a noisy k_bottom replaced by extrapolation along the depth axis"
    );
    println!("x,s,mu0,mu,cos_dphi,k_column,k_column_se,k_bottom,k_bottom_se");
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    if let [_, flag, raw] = &args[..] {
        assert_eq!(
            flag, "--regularise",
            "usage: make_ms_correction [--regularise RAW.csv]"
        );
        let text = std::fs::read_to_string(raw).expect("readable raw table");
        let mut rows: Vec<Row> = text
            .lines()
            .filter(|l| !l.starts_with('#') && !l.starts_with("x,") && !l.trim().is_empty())
            .map(|l| {
                let v: Vec<f64> = l.split(',').map(|x| x.parse().expect("a number")).collect();
                Row {
                    node: [v[0], v[1], v[2], v[3], v[4]],
                    k_column: (v[5], v[6]),
                    k_bottom: (v[7], v[8]),
                }
            })
            .collect();
        regularise_bottom(&mut rows);
        header();
        rows.iter().for_each(print_row);
        return;
    }
    let phase =
        PhaseFunction::beardsley_zaneveld(CALIBRATED_E_F, CALIBRATED_E_B).expect("valid lobe");
    let backscatter = phase.backscatter_fraction();
    let n = CALIBRATED_REFRACTIVE_INDEX;
    let mut rows: Vec<Row> = Vec::new();
    let mut run_index = 0u64;
    for &x in X_NODES {
        let absorption = 1.0 - x;
        let scattering = x / backscatter;
        for &s in DEPTH_NODES {
            let depth = depth_of_node(s);
            for &mu0 in MU0_NODES {
                let mut views = Vec::new();
                for &mu in MU_NODES {
                    for &cos_dphi in COS_DPHI_NODES {
                        views.push(ViewDirection {
                            mu,
                            azimuth_rad: cos_dphi.acos(),
                        });
                    }
                }
                let source = BeamDirection {
                    mu: mu0,
                    azimuth_rad: 0.0,
                };
                let sun = source.propagation();
                let qss_column: Vec<f64> = views
                    .iter()
                    .map(|v| {
                        let p = phase.value(sun.dot(v.propagation()));
                        column_radiance(scattering, 1.0, p, 1.0, mu0, v.mu, depth)
                    })
                    .collect();
                let qss_bottom: Vec<f64> = views
                    .iter()
                    .map(|v| {
                        let e = attenuated_to_depth(1.0, 1.0, mu0, depth);
                        bottom_radiance(BOTTOM_CALIBRATION_ALBEDO, 1.0, e, depth / v.mu)
                    })
                    .collect();
                let (column, bottom) = if s == 0.0 {
                    // A layer of zero depth: nothing to correct.
                    (vec![(1.0, 0.0); views.len()], vec![(1.0, 0.0); views.len()])
                } else {
                    run_index += 1;
                    let run = |albedo: f64| {
                        let problem = SlabProblem {
                            absorption,
                            scattering,
                            phase: phase.clone(),
                            depth_m: depth,
                            bottom_albedo: albedo,
                            surface: Surface::Fresnel {
                                refractive_index: n,
                            },
                            source,
                            views: views.clone(),
                            first_order_only: false,
                        };
                        let settings = SolverSettings {
                            photons: PHOTONS,
                            batches: 32,
                            seed: SEED + run_index,
                        };
                        let solution = solve(&problem, &settings).expect("valid problem");
                        let per_beam = solution.downwelling_over_beam.value;
                        solution
                            .views
                            .iter()
                            .map(|v| (v.total.value * per_beam, v.total.std_error * per_beam))
                            .collect::<Vec<_>>()
                    };
                    let black = run(0.0);
                    let column: Vec<(f64, f64)> = black
                        .iter()
                        .zip(&qss_column)
                        .map(|(m, q)| (m.0 / q, m.1 / q))
                        .collect();
                    // The bottom matters only where it can be seen; elsewhere it keeps k = 1.
                    let visible = depth.is_finite()
                        && (-depth * (1.0 / mu0 + 1.0 / MU_NODES[0])).exp() > 1e-4;
                    let bottom = if visible {
                        let lit = run(BOTTOM_CALIBRATION_ALBEDO);
                        lit.iter()
                            .zip(&black)
                            .zip(&qss_bottom)
                            .map(|((l, b), q)| ((l.0 - b.0) / q, l.1.hypot(b.1) / q))
                            .collect()
                    } else {
                        vec![(1.0, 0.0); views.len()]
                    };
                    eprintln!(
                        "x {x} s {s} mu0 {mu0}: k_column at nadir {:.4}",
                        column[column.len() - 1].0
                    );
                    (column, bottom)
                };
                for (k, v) in views.iter().enumerate() {
                    rows.push(Row {
                        node: [x, s, mu0, v.mu, COS_DPHI_NODES[k % COS_DPHI_NODES.len()]],
                        k_column: column[k],
                        k_bottom: bottom[k],
                    });
                }
            }
        }
    }
    regularise_bottom(&mut rows);
    header();
    rows.iter().for_each(print_row);
}
