//! The Monte Carlo reference solver against exact answers (physics.md §8, hard case #34):
//! Chandrasekhar's H-function, the single-scattering integral, deterministic limits, and the
//! full-MC numbers of §8.4.
//!
//! Tolerances are set by the solver's own standard errors: a test asks for agreement within
//! a few σ *and* within the bound physics.md states, and the photon counts are chosen so that
//! the physics.md bound is at least 3.5σ (so a correct solver does not fail by bad luck, and
//! a biased one cannot hide behind a large σ). Run with `--nocapture` to see the numbers.

use aquatint::optics::phase::{Lobe, PhaseFunction};
use aquatint::reference::{
    BeamDirection, IsotropicHFunction, MIN_BATCHES, ReferenceError, SlabProblem, SlabSolution,
    SolverSettings, Surface, ViewDirection, solve,
};

fn beardsley_zaneveld() -> PhaseFunction {
    PhaseFunction::beardsley_zaneveld(0.9, 0.6).expect("valid B–Z parameters")
}

/// Moderately turbid, 4 m deep, Fresnel surface, oblique beam, three views.
fn base_problem() -> SlabProblem {
    SlabProblem {
        absorption: 0.1,
        scattering: 0.3,
        phase: beardsley_zaneveld(),
        depth_m: 4.0,
        bottom_albedo: 0.2,
        surface: Surface::Fresnel {
            refractive_index: 1.34,
        },
        source: BeamDirection::from_degrees(30.0, 0.0),
        views: vec![
            ViewDirection::nadir(),
            ViewDirection::from_degrees(40.0, 90.0),
            ViewDirection::from_degrees(20.0, 180.0),
        ],
        first_order_only: false,
    }
}

fn settings(photons: u64, seed: u64) -> SolverSettings {
    SolverSettings {
        photons,
        batches: 64,
        seed,
    }
}

fn run(problem: &SlabProblem, photons: u64) -> SlabSolution {
    solve(problem, &settings(photons, 2024)).expect("valid problem")
}

/// Every number a solution carries, as bits (all but the wall time).
fn fingerprint(solution: &SlabSolution) -> Vec<u64> {
    let mut estimates = vec![
        solution.irradiance_reflectance,
        solution.escaped_fraction,
        solution.downwelling_over_beam,
    ];
    for view in &solution.views {
        estimates.extend([view.total, view.column, view.bottom]);
    }
    let mut bits: Vec<u64> = estimates
        .iter()
        .flat_map(|e| [e.value.to_bits(), e.std_error.to_bits()])
        .collect();
    bits.extend([solution.photons, solution.truncated_photons]);
    bits
}

#[test]
fn isotropic_half_space_reproduces_chandrasekhars_plane_albedo() {
    // physics.md §8.2: A(μ0) = 1 − H(μ0)√(1 − ω0), no interface, semi-infinite.
    for (omega0, mu0, tabulated, photons) in [
        (0.5, 1.0, 0.11523, 1_200_000),
        (0.5, 0.5, 0.16014, 1_000_000),
        (0.9, 1.0, 0.41495, 400_000),
        (0.9, 0.5, 0.50794, 300_000),
        (0.99, 1.0, 0.75272, 100_000),
        (0.99, 0.5, 0.81514, 100_000),
    ] {
        let exact = IsotropicHFunction::new(omega0)
            .expect("ω0 < 1")
            .plane_albedo(mu0);
        assert!((exact - tabulated).abs() < 5e-6, "H-function: {exact}");

        let problem = SlabProblem {
            absorption: 1.0 - omega0,
            scattering: omega0,
            phase: PhaseFunction::single(Lobe::Isotropic),
            depth_m: f64::INFINITY,
            bottom_albedo: 0.0,
            surface: Surface::IndexMatched,
            source: BeamDirection {
                mu: mu0,
                azimuth_rad: 0.0,
            },
            views: Vec::new(),
            first_order_only: false,
        };
        let solution = run(&problem, photons);
        let albedo = solution.irradiance_reflectance;
        let relative = albedo.value / exact - 1.0;
        eprintln!(
            "ω0 = {omega0}, μ0 = {mu0}: MC {albedo} vs exact {exact:.6}: {:+.3} % = {:.2} σ \
             (σ = {:.3} %)",
            100.0 * relative,
            albedo.sigmas_from(exact),
            100.0 * albedo.relative_error()
        );
        assert!(
            albedo.relative_error() < 0.005 / 3.5,
            "too few photons for the bound"
        );
        assert!(relative.abs() < 0.005, "physics.md bound 0.5 %");
        assert!(albedo.sigmas_from(exact) < 4.0);
        assert_eq!(solution.truncated_photons, 0);
        // No interface: everything that comes up leaves, and E_d(0⁻) is the beam alone.
        assert_eq!(solution.escaped_fraction, albedo);
        assert_eq!(solution.downwelling_over_beam.value, 1.0);
    }
}

/// L_u(0⁻)/E_d(0⁻) of single scattering with full c (physics.md §1.4, §3.1 with c′ = c):
/// b·p(γ)/(c(μ0′ + μ))·[1 − e^{−cH(1/μ0′ + 1/μ)}].
fn single_scattering(problem: &SlabProblem, view: &ViewDirection) -> f64 {
    let c = problem.attenuation();
    let (mu0, mu) = (problem.source.mu, view.mu);
    let cos_gamma = problem.source.propagation().dot(view.propagation());
    let deep = problem.scattering * problem.phase.value(cos_gamma) / (c * (mu0 + mu));
    if problem.depth_m.is_infinite() {
        deep
    } else {
        deep * -(-c * problem.depth_m * (1.0 / mu0 + 1.0 / mu)).exp_m1()
    }
}

fn assert_first_order_matches(problem: &SlabProblem, photons: u64) {
    let solution = run(problem, photons);
    for view in &solution.views {
        let exact = single_scattering(problem, &view.view);
        let mc = view.total;
        let relative = mc.value / exact - 1.0;
        eprintln!(
            "a = {}, b = {}, H = {}, μ0′ = {:.4}, μ_v = {:.4}, φ_v − φ0 = {:.0}°: \
             MC {mc} vs {exact:.6e}: {:+.3} % = {:.2} σ",
            problem.absorption,
            problem.scattering,
            problem.depth_m,
            problem.source.mu,
            view.view.mu,
            (view.view.azimuth_rad - problem.source.azimuth_rad).to_degrees(),
            100.0 * relative,
            mc.sigmas_from(exact)
        );
        assert!(mc.relative_error() < 0.003 / 3.5, "too few photons");
        assert!(relative.abs() < 0.003, "physics.md bound 0.3 %");
        assert!(mc.sigmas_from(exact) < 4.0);
        assert_eq!(view.bottom.value, 0.0);
    }
}

fn first_order_problem(
    absorption: f64,
    scattering: f64,
    depth_m: f64,
    source: BeamDirection,
    views: Vec<ViewDirection>,
) -> SlabProblem {
    SlabProblem {
        absorption,
        scattering,
        phase: beardsley_zaneveld(),
        depth_m,
        bottom_albedo: 0.0,
        surface: Surface::IndexMatched,
        source,
        views,
        first_order_only: true,
    }
}

#[test]
fn first_order_monte_carlo_is_the_single_scattering_integral() {
    // physics.md §8.3: BZ(0.9, 0.6), no interface, in-plane (φ_v = φ0).
    for (a, b, depth, source_deg, view_deg) in [
        (0.1, 0.1, f64::INFINITY, 0.0, 0.0),
        (0.1, 0.1, f64::INFINITY, 0.0, 40.0),
        (0.05, 0.2, 3.0, 30.0, 20.0),
        (0.3, 0.05, 1.0, 45.0, 60.0),
    ] {
        let problem = first_order_problem(
            a,
            b,
            depth,
            BeamDirection::from_degrees(source_deg, 0.0),
            vec![ViewDirection::from_degrees(view_deg, 0.0)],
        );
        assert_first_order_matches(&problem, 3_000_000);
    }
}

#[test]
fn first_order_monte_carlo_holds_for_any_view_azimuth() {
    // Out of the plane of incidence, with the beam's azimuth not at 0 so that only
    // φ_v − φ0 can matter; ±90° must agree with each other (hard case #20) and with the
    // integral, and 180° is the antisolar side.
    let source = BeamDirection::from_degrees(30.0, 25.0);
    let views = [90.0, -90.0, 180.0]
        .into_iter()
        .map(|relative| ViewDirection::from_degrees(40.0, 25.0 + relative))
        .collect();
    let problem = first_order_problem(0.05, 0.2, 3.0, source, views);
    assert_first_order_matches(&problem, 3_000_000);
}

#[test]
fn without_scattering_the_bottom_term_is_exact_and_noiseless() {
    // Hard case #15: b = 0 gives no column, and the bottom term is
    // R_b/π·e^{−aH(1/μ0′ + 1/μ_v)} for every photon, so the estimate has no noise.
    let problem = SlabProblem {
        absorption: 0.2,
        scattering: 0.0,
        depth_m: 3.0,
        bottom_albedo: 0.3,
        surface: Surface::IndexMatched,
        ..base_problem()
    };
    let solution = run(&problem, 50_000);
    let (a, h, mu0) = (problem.absorption, problem.depth_m, problem.source.mu);
    for view in &solution.views {
        let exact = problem.bottom_albedo / std::f64::consts::PI
            * (-a * h * (1.0 / mu0 + 1.0 / view.view.mu)).exp();
        eprintln!(
            "b = 0, μ_v = {:.4}: {} vs {exact:.15e}",
            view.view.mu, view.bottom
        );
        assert_eq!(view.column.value, 0.0);
        assert_eq!(view.column.std_error, 0.0);
        assert!((view.bottom.value / exact - 1.0).abs() < 1e-12);
        assert!(view.bottom.std_error < 1e-12 * exact);
        assert_eq!(view.total.value, view.bottom.value);
    }
    // The upward flux of the Lambertian bottom after the climb: E_u(0⁻) =
    // R_b·e^{−aH/μ0′}·2E3(aH), with 2E3(τ) = 2∫₀¹ μ e^{−τ/μ} dμ. This one is a random
    // count of bottom hits, so it is checked statistically.
    let tau = a * h;
    let rule = aquatint::numeric::quadrature::GaussLegendre::new(64);
    let two_e3 = 2.0 * rule.integrate(0.0, 1.0, |mu| mu * (-tau / mu).exp());
    let expected = problem.bottom_albedo * (-tau / mu0).exp() * two_e3;
    let reflectance = solution.irradiance_reflectance;
    eprintln!("b = 0: R(0⁻) {reflectance} vs {expected:.6e}");
    assert!(reflectance.sigmas_from(expected) < 4.0);
    assert_eq!(solution.downwelling_over_beam.value, 1.0);
}

#[test]
fn a_black_bottom_or_infinite_depth_gives_no_bottom_term() {
    for problem in [
        SlabProblem {
            bottom_albedo: 0.0,
            ..base_problem()
        },
        SlabProblem {
            depth_m: f64::INFINITY,
            bottom_albedo: 0.5,
            ..base_problem()
        },
    ] {
        let solution = run(&problem, 5_000);
        for view in &solution.views {
            assert_eq!(view.bottom.value, 0.0);
            assert_eq!(view.total, view.column);
            assert!(view.column.value > 0.0);
        }
    }
}

#[test]
fn a_lossless_slab_over_a_white_bottom_returns_every_photon() {
    // Energy conservation (hard case #21): with a = 0 and R_b = 1 weight is lost only by
    // escaping, so with no interface every photon leaves with its full weight…
    let lossless = SlabProblem {
        absorption: 0.0,
        bottom_albedo: 1.0,
        surface: Surface::IndexMatched,
        ..base_problem()
    };
    let solution = run(&lossless, 5_000);
    assert_eq!(solution.escaped_fraction.value, 1.0);
    assert_eq!(solution.irradiance_reflectance.value, 1.0);
    // …and behind a Fresnel surface it still does, up to the (unbiased) roulette.
    let behind_glass = SlabProblem {
        absorption: 0.0,
        bottom_albedo: 1.0,
        ..base_problem()
    };
    let solution = run(&behind_glass, 20_000);
    let escaped = solution.escaped_fraction;
    eprintln!(
        "lossless behind Fresnel: escaped {escaped}, R(0⁻) {}, E_d/E_beam {}",
        solution.irradiance_reflectance, solution.downwelling_over_beam
    );
    assert!(escaped.sigmas_from(1.0) < 4.0);
    assert!(solution.downwelling_over_beam.value > 1.0);
    assert_eq!(solution.truncated_photons, 0);
}

#[test]
fn the_result_does_not_depend_on_the_thread_count() {
    let problem = base_problem();
    let reference = fingerprint(&run(&problem, 20_000));
    for threads in [1, 2, 8] {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .expect("thread pool");
        let solution = pool.install(|| run(&problem, 20_000));
        assert_eq!(fingerprint(&solution), reference, "{threads} threads");
    }
}

#[test]
fn a_seed_fixes_the_result_and_another_seed_changes_it() {
    let problem = base_problem();
    let once = solve(&problem, &settings(10_000, 5)).expect("valid");
    let again = solve(&problem, &settings(10_000, 5)).expect("valid");
    let other = solve(&problem, &settings(10_000, 6)).expect("valid");
    assert_eq!(fingerprint(&once), fingerprint(&again));
    assert_ne!(
        once.views[0].total.value.to_bits(),
        other.views[0].total.value.to_bits()
    );
    assert_ne!(
        once.irradiance_reflectance.value.to_bits(),
        other.irradiance_reflectance.value.to_bits()
    );
    // Different seeds agree within their errors.
    let difference = once.views[0].total.value - other.views[0].total.value;
    let sigma = once.views[0]
        .total
        .std_error
        .hypot(other.views[0].total.std_error);
    assert!(difference.abs() < 4.0 * sigma);
}

#[test]
fn invalid_inputs_are_typed_errors() {
    let ok = settings(1_000, 1);
    let check = |problem: SlabProblem, expected: fn(&ReferenceError) -> bool| {
        let error = solve(&problem, &ok).expect_err("invalid problem");
        assert!(expected(&error), "{error:?}");
        assert!(!error.to_string().is_empty());
    };
    check(
        SlabProblem {
            absorption: -0.1,
            ..base_problem()
        },
        |e| matches!(e, ReferenceError::Negative { .. }),
    );
    check(
        SlabProblem {
            scattering: f64::NAN,
            ..base_problem()
        },
        |e| matches!(e, ReferenceError::NotFinite { .. }),
    );
    check(
        SlabProblem {
            scattering: f64::INFINITY,
            ..base_problem()
        },
        |e| matches!(e, ReferenceError::NotFinite { .. }),
    );
    check(
        SlabProblem {
            depth_m: -1.0,
            ..base_problem()
        },
        |e| matches!(e, ReferenceError::Negative { .. }),
    );
    check(
        SlabProblem {
            depth_m: f64::NAN,
            ..base_problem()
        },
        |e| matches!(e, ReferenceError::NotFinite { .. }),
    );
    check(
        SlabProblem {
            absorption: 0.0,
            depth_m: f64::INFINITY,
            ..base_problem()
        },
        |e| matches!(e, ReferenceError::DeepWaterNeedsAbsorption { .. }),
    );
    for albedo in [-0.1, 1.5, f64::NAN] {
        check(
            SlabProblem {
                bottom_albedo: albedo,
                ..base_problem()
            },
            |e| matches!(e, ReferenceError::AlbedoOutOfRange { .. }),
        );
    }
    for n in [0.0, -1.3, f64::NAN, f64::INFINITY] {
        check(
            SlabProblem {
                surface: Surface::Fresnel {
                    refractive_index: n,
                },
                ..base_problem()
            },
            |e| matches!(e, ReferenceError::RefractiveIndex { .. }),
        );
    }
    for mu in [0.0, -0.5, 1.0 + 1e-12, f64::NAN] {
        check(
            SlabProblem {
                source: BeamDirection {
                    mu,
                    azimuth_rad: 0.0,
                },
                ..base_problem()
            },
            |e| matches!(e, ReferenceError::CosineOutOfRange { .. }),
        );
        let mut views = base_problem().views;
        views.push(ViewDirection {
            mu,
            azimuth_rad: 0.0,
        });
        check(
            SlabProblem {
                views,
                ..base_problem()
            },
            |e| matches!(e, ReferenceError::ViewCosineOutOfRange { index: 3, .. }),
        );
    }
    check(
        SlabProblem {
            views: vec![ViewDirection {
                mu: 0.5,
                azimuth_rad: f64::INFINITY,
            }],
            ..base_problem()
        },
        |e| matches!(e, ReferenceError::ViewAzimuthNotFinite { index: 0 }),
    );

    let problem = base_problem();
    let settings_error = |settings: SolverSettings| solve(&problem, &settings).expect_err("bad");
    assert_eq!(settings_error(settings(0, 1)), ReferenceError::NoPhotons);
    assert!(matches!(
        settings_error(SolverSettings {
            batches: MIN_BATCHES - 1,
            ..settings(1_000, 1)
        }),
        ReferenceError::TooFewBatches { .. }
    ));
    assert!(matches!(
        settings_error(settings(63, 1)),
        ReferenceError::FewerPhotonsThanBatches { .. }
    ));
    assert!(matches!(
        IsotropicHFunction::new(1.0),
        Err(ReferenceError::SingleScatteringAlbedo { .. })
    ));
}

#[test]
fn photon_counts_that_do_not_divide_into_batches_are_all_traced() {
    let solution = solve(&base_problem(), &settings(1_001, 3)).expect("valid");
    assert_eq!(solution.photons, 1_001);
    assert_eq!(solution.batches, 64);
}

#[test]
fn table_1_green_water_matches_the_physics_md_monte_carlo() {
    // physics.md §8.4: water (5a), green, BZ(0.9, 0.6), a = 0.07353, b = 0.035, R_b = 0.10,
    // zenith sun, flat Fresnel surface n = 1.34, black sky: r_rs(0⁻, nadir). Those are
    // MC-vs-MC numbers (mc.py, unknown photon count), so the tolerance is 3σ + 3 %.
    for (depth_m, published) in [(8.0, 0.01076), (f64::INFINITY, 0.00166)] {
        let problem = SlabProblem {
            absorption: 0.07353,
            scattering: 0.035,
            phase: beardsley_zaneveld(),
            depth_m,
            bottom_albedo: 0.10,
            surface: Surface::Fresnel {
                refractive_index: 1.34,
            },
            source: BeamDirection::vertical(),
            views: vec![ViewDirection::nadir()],
            first_order_only: false,
        };
        let solution = run(&problem, 100_000);
        let view = solution.views[0];
        let r_rs = view.total;
        eprintln!(
            "5a green, H = {depth_m}: r_rs(0⁻) {r_rs} (column {}, bottom {}) vs {published}: \
             {:+.2} %, R(0⁻) {}",
            view.column,
            view.bottom,
            100.0 * (r_rs.value / published - 1.0),
            solution.irradiance_reflectance
        );
        assert!((r_rs.value - published).abs() < 3.0 * r_rs.std_error + 0.03 * published);
        assert_eq!(solution.truncated_photons, 0);
    }
}

#[test]
fn deep_particle_water_matches_the_physics_md_monte_carlo() {
    // physics.md §8.4, first table: BZ(0.9, 0.6), a = b = 0.1, deep, zenith sun, Fresnel
    // surface, black sky: R(0⁻) = 0.00676, r_rs(0⁻, nadir) = 0.00332 (MC vs MC: 3σ + 3 %).
    let problem = SlabProblem {
        absorption: 0.1,
        scattering: 0.1,
        phase: beardsley_zaneveld(),
        depth_m: f64::INFINITY,
        bottom_albedo: 0.0,
        surface: Surface::Fresnel {
            refractive_index: 1.34,
        },
        source: BeamDirection::vertical(),
        views: vec![ViewDirection::nadir()],
        first_order_only: false,
    };
    // Local estimates of a sharp forward lobe are skewed (rare photons travelling almost along
    // the view carry p(γ → 0) ≈ 1500× p(90°)): over 20 seeds of 10⁵ photons the spread of
    // r_rs was 1.2× the batch-means σ. Hence more photons than the §8.4 bound alone needs.
    let solution = run(&problem, 400_000);
    for (name, estimate, published) in [
        ("R(0⁻)", solution.irradiance_reflectance, 0.00676),
        ("r_rs(0⁻)", solution.views[0].total, 0.00332),
    ] {
        eprintln!(
            "a = b = 0.1 deep: {name} {estimate} vs {published}: {:+.2} %",
            100.0 * (estimate.value / published - 1.0)
        );
        assert!((estimate.value - published).abs() < 3.0 * estimate.std_error + 0.03 * published);
    }
}

#[test]
fn local_estimates_integrate_to_the_analog_upwelling_flux() {
    // Two independent estimators of the same light must agree: E_u(0⁻) = ∫ L_u(0⁻) μ dω
    // over the upward hemisphere, with L_u from the local estimates (collisions and bottom)
    // and E_u from counting packets that reach the surface. Strong multiple scattering with a
    // forward lobe, a Fresnel surface and a bright bottom, so every part of the walk counts.
    // Zenith beam: L_u depends on μ only, so one azimuth and Gauss–Legendre in μ suffice.
    let nodes: Vec<(f64, f64)> = aquatint::numeric::quadrature::GaussLegendre::new(24)
        .mapped(0.0, 1.0)
        .collect();
    let problem = SlabProblem {
        absorption: 0.05,
        scattering: 0.5,
        depth_m: 3.0,
        bottom_albedo: 0.5,
        source: BeamDirection::vertical(),
        views: nodes
            .iter()
            .map(|&(mu, _)| ViewDirection {
                mu,
                azimuth_rad: 0.0,
            })
            .collect(),
        ..base_problem()
    };
    let solution = run(&problem, 60_000);
    let two_pi = 2.0 * std::f64::consts::PI;
    let integral: f64 = solution
        .views
        .iter()
        .zip(&nodes)
        .map(|(view, &(mu, weight))| two_pi * weight * mu * view.total.value)
        .sum();
    // The views share photons, so their errors are correlated; summing the σ's bounds the
    // integral's σ from above (perfect correlation).
    let sigma_bound: f64 = solution
        .views
        .iter()
        .zip(&nodes)
        .map(|(view, &(mu, weight))| two_pi * weight * mu * view.total.std_error)
        .sum();
    let flux = solution.irradiance_reflectance;
    eprintln!(
        "∫ r_rs μ dω = {integral:.6e} (σ ≤ {sigma_bound:.1e}) vs R(0⁻) {flux}: {:+.2} %",
        100.0 * (integral / flux.value - 1.0)
    );
    assert!((integral - flux.value).abs() < 3.0 * (sigma_bound + flux.std_error));
}
