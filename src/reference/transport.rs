//! The random walk of one photon packet through the slab (physics.md §8.1).
//!
//! A packet starts at depth 0 (just below the surface) with weight 1 along the refracted beam.
//! Each step draws a free path s = −ln(u)/c with c = a + b and ends in one of three events:
//!
//! * **bottom** (depth H): the packet's weight becomes w·R_b and it is re-emitted upward,
//!   cosine-weighted (Lambertian);
//! * **surface** (depth 0, moving up): w is added to E_u(0⁻); the fraction 1 − R escapes, R
//!   (exact Fresnel water → air, 1 under total internal reflection) comes back down and adds
//!   to E_d(0⁻); with an index-matched surface everything escapes;
//! * **collision**: a local (next-event) estimate ΔL = w·ω0·p(cosγ)·e^{−c z/μ_v}/μ_v goes to
//!   every view, γ being the angle between the packet's direction before scattering and the
//!   view direction; then w ← w·ω0 (absorption as a weight, never as an event) and the packet
//!   turns by an angle drawn from p with the exact inverse-CDF sampler.
//!
//! Packets below w = 10⁻⁴ play Russian roulette (survive with p = 0.1, weight ×10), which
//! keeps the estimator unbiased. Escaping packets are never binned by angle: radiances come
//! only from local estimates, which have no angular-bin bias.
//!
//! **Departure from `mc.py`, bottom estimate.** `mc.py` adds the bottom's local estimate
//! w·R_b/π·e^{−cH/μ_v} when a packet actually hits the bottom. Here every downward flight
//! adds its *expected* bottom estimate instead, w·e^{−c(H − z)/|u_z|}·R_b/π·e^{−cH/μ_v}: the
//! hit probability times the same estimate. Each term is the conditional expectation of the
//! analog one given the flight's start, so the estimator stays unbiased, and the walk itself
//! is unchanged (a packet that hits the bottom is still reflected). The direct beam's bottom
//! term becomes exact: with b = 0 the bottom radiance is R_b/π·e^{−aH(1/μ0′ + 1/μ_v)} with no
//! noise at all. Measured at equal photon counts: σ of r_rs falls by a factor 2.4 for
//! absorbing water over a dark bottom (a = 0.3, b = 0.05, H = 2 m, R_b = 0.3) and by 1.2 for
//! Table-1 (5a) green at 8 m; for bright, strongly scattering shallow water (a = 0.05,
//! b = 0.5, H = 3 m, R_b = 0.9) the total is unchanged but σ of the bottom *part* alone
//! grows by about 2, because the analog count of bottom hits is anticorrelated with the
//! rest of the walk. The surface flux E_u is kept analog for that reason: there an expected
//! estimate doubled σ of R(0⁻) at ω0 = 0.99.

use super::direction::{cosine_weighted_upward, random_azimuth, scatter};
use super::problem::{SlabProblem, Surface};
use super::tally::Tally;
use crate::optics::fresnel;
use crate::optics::phase::PhaseSampler;
use glam::DVec3;
use rand::RngExt;
use std::f64::consts::PI;

/// Russian roulette starts below this weight (physics.md §8.1, step 5).
const ROULETTE_THRESHOLD: f64 = 1e-4;
/// Probability that a packet survives the roulette; its weight is divided by it.
const ROULETTE_SURVIVAL: f64 = 0.1;
/// A safety net against walks that never end. Ordinary water never gets near it: at
/// ω0 = 0.999 the roulette ends a walk after about 10⁴ events. An extreme problem can (a
/// lossless, optically very thick slab over a white bottom keeps a packet for ~τ²
/// collisions), and then the photon is counted as truncated, never dropped silently.
const MAX_EVENTS_PER_PHOTON: u32 = 1_000_000;

/// A view direction with what its local estimates need, computed once per solve.
#[derive(Clone, Copy, Debug)]
struct ViewGeometry {
    /// d_v, the direction of the light travelling to the viewer.
    direction: DVec3,
    /// 1/μ_v: the slant-path factor of the collision estimate.
    inverse_mu: f64,
    /// c/μ_v: attenuation per metre of depth along the view.
    attenuation_per_depth: f64,
    /// R_b/π·e^{−cH/μ_v}: the bottom's radiance at the surface per unit irradiance on it.
    bottom_radiance_factor: f64,
}

/// The problem in the form the walk needs, shared read-only by all chunks.
pub(crate) struct Transport<'a> {
    attenuation: f64,
    single_scattering_albedo: f64,
    depth: f64,
    bottom_albedo: f64,
    /// η = 1/n for water → air, or `None` for an index-matched surface.
    surface_eta: Option<f64>,
    source: DVec3,
    views: Vec<ViewGeometry>,
    sampler: &'a PhaseSampler,
    first_order_only: bool,
}

/// Where a flight ends.
enum FlightEnd {
    Collision,
    Surface,
    Bottom,
    /// Straight down into infinitely deep water without a collision (only when c = 0).
    Lost,
}

impl<'a> Transport<'a> {
    /// Precomputes the constants of a *validated* problem.
    pub fn new(problem: &SlabProblem, sampler: &'a PhaseSampler) -> Transport<'a> {
        let attenuation = problem.attenuation();
        // ω0 = b/c, with no 0/0 in a vacuum (physics.md §1.6): there are no collisions then.
        let single_scattering_albedo = if attenuation > 0.0 {
            problem.scattering / attenuation
        } else {
            0.0
        };
        let bottom_albedo = if problem.depth_m.is_finite() {
            problem.bottom_albedo
        } else {
            0.0
        };
        let views = problem
            .views
            .iter()
            .map(|view| {
                let inverse_mu = 1.0 / view.mu;
                let bottom_radiance_factor = if bottom_albedo > 0.0 {
                    bottom_albedo / PI * (-attenuation * problem.depth_m * inverse_mu).exp()
                } else {
                    0.0
                };
                ViewGeometry {
                    direction: view.propagation(),
                    inverse_mu,
                    attenuation_per_depth: attenuation * inverse_mu,
                    bottom_radiance_factor,
                }
            })
            .collect();
        Transport {
            attenuation,
            single_scattering_albedo,
            depth: problem.depth_m,
            bottom_albedo,
            surface_eta: match problem.surface {
                Surface::Fresnel { refractive_index } => Some(1.0 / refractive_index),
                Surface::IndexMatched => None,
            },
            source: problem.source.propagation(),
            views,
            sampler,
            first_order_only: problem.first_order_only,
        }
    }

    pub fn views(&self) -> usize {
        self.views.len()
    }

    /// Follows one packet from the surface to the end of its walk, adding to `tally`.
    pub fn trace_photon(&self, rng: &mut impl RngExt, tally: &mut Tally) {
        tally.photons += 1;
        let mut depth = 0.0_f64;
        let mut direction = self.source;
        let mut weight = 1.0_f64;

        for _ in 0..MAX_EVENTS_PER_PHOTON {
            if direction.z < 0.0 && self.bottom_albedo > 0.0 {
                self.add_expected_bottom_estimate(depth, direction, weight, tally);
            }

            let free_path = self.sample_free_path(rng.random());
            let (end, distance) = self.flight_end(depth, direction, free_path);
            match end {
                FlightEnd::Lost => return,
                FlightEnd::Bottom => {
                    weight *= self.bottom_albedo;
                    depth = self.depth;
                    direction = cosine_weighted_upward(rng.random(), rng.random());
                }
                FlightEnd::Surface => {
                    tally.upwelling += weight;
                    let reflectance = self
                        .surface_eta
                        .map_or(0.0, |eta| fresnel::reflectance(direction.z, eta));
                    let reflected = weight * reflectance;
                    tally.escaped += weight - reflected;
                    tally.internally_reflected += reflected;
                    weight = reflected;
                    depth = 0.0;
                    direction.z = -direction.z;
                }
                FlightEnd::Collision => {
                    // Rounding can put the point a hair outside [0, H].
                    depth = (depth - distance * direction.z).clamp(0.0, self.depth);
                    weight *= self.single_scattering_albedo;
                    self.add_collision_estimates(depth, direction, weight, tally);
                    if self.first_order_only {
                        return;
                    }
                    let cos_theta = self.sampler.sample(rng.random());
                    direction = scatter(direction, cos_theta, random_azimuth(rng));
                }
            }
            if self.first_order_only || weight == 0.0 {
                return;
            }
            if weight < ROULETTE_THRESHOLD {
                if rng.random::<f64>() >= ROULETTE_SURVIVAL {
                    return;
                }
                weight /= ROULETTE_SURVIVAL;
            }
        }
        tally.truncated += 1;
    }

    /// s = −ln(1 − u)/c for u ∈ [0, 1): 1 − u ∈ (0, 1], so s is finite, and ∞ in a vacuum
    /// (where −ln(1)/0 would be 0/0).
    #[inline]
    fn sample_free_path(&self, u: f64) -> f64 {
        if self.attenuation > 0.0 {
            -(1.0 - u).ln() / self.attenuation
        } else {
            f64::INFINITY
        }
    }

    /// Follows one packet emitted upward by a Lambertian bottom and returns the weight that
    /// comes back down to the bottom — by scattering in the water or reflection at the
    /// surface, any number of times — before the walk ends. Its mean over packets is ρ, the
    /// fraction of the bottom's upward flux the slab returns: every re-emission is Lambertian
    /// and uniform again, so a bottom of albedo R_b sees its irradiance raised by exactly
    /// 1/(1 − R_b ρ) (the bottom–surface–column interreflection of the correction). `None`
    /// for a walk cut off at `MAX_EVENTS_PER_PHOTON` (the caller counts and reports it).
    pub fn trace_from_bottom(&self, rng: &mut impl RngExt) -> Option<f64> {
        let mut depth = self.depth;
        let mut direction = cosine_weighted_upward(rng.random(), rng.random());
        let mut weight = 1.0_f64;
        for _ in 0..MAX_EVENTS_PER_PHOTON {
            let free_path = self.sample_free_path(rng.random());
            let (end, distance) = self.flight_end(depth, direction, free_path);
            match end {
                FlightEnd::Lost => return Some(0.0),
                FlightEnd::Bottom => return Some(weight),
                FlightEnd::Surface => {
                    let reflectance = self
                        .surface_eta
                        .map_or(0.0, |eta| fresnel::reflectance(direction.z, eta));
                    weight *= reflectance;
                    depth = 0.0;
                    direction.z = -direction.z;
                }
                FlightEnd::Collision => {
                    depth = (depth - distance * direction.z).clamp(0.0, self.depth);
                    weight *= self.single_scattering_albedo;
                    let cos_theta = self.sampler.sample(rng.random());
                    direction = scatter(direction, cos_theta, random_azimuth(rng));
                }
            }
            if weight == 0.0 {
                return Some(0.0);
            }
            if weight < ROULETTE_THRESHOLD {
                if rng.random::<f64>() >= ROULETTE_SURVIVAL {
                    return Some(0.0);
                }
                weight /= ROULETTE_SURVIVAL;
            }
        }
        None
    }

    /// Which boundary, if any, a flight of length `free_path` from `depth` reaches first.
    #[inline]
    fn flight_end(&self, depth: f64, direction: DVec3, free_path: f64) -> (FlightEnd, f64) {
        let (boundary, distance) = if direction.z > 0.0 {
            (FlightEnd::Surface, depth / direction.z)
        } else if direction.z < 0.0 {
            (FlightEnd::Bottom, (self.depth - depth) / -direction.z)
        } else {
            (FlightEnd::Bottom, f64::INFINITY)
        };
        if free_path < distance {
            (FlightEnd::Collision, free_path)
        } else if distance.is_finite() {
            (boundary, distance)
        } else {
            (FlightEnd::Lost, distance)
        }
    }

    /// The next-event estimate of a collision at `depth`, with the post-collision weight
    /// w·ω0 already in `scattered_weight`: ΔL = w·ω0·p(cosγ)·e^{−c z/μ_v}/μ_v.
    #[inline]
    fn add_collision_estimates(
        &self,
        depth: f64,
        incident: DVec3,
        scattered_weight: f64,
        tally: &mut Tally,
    ) {
        if scattered_weight == 0.0 {
            return;
        }
        let phase = self.sampler.phase();
        for (view, column) in self.views.iter().zip(tally.column.iter_mut()) {
            let cos_gamma = incident.dot(view.direction);
            *column += scattered_weight
                * phase.value(cos_gamma)
                * (-depth * view.attenuation_per_depth).exp()
                * view.inverse_mu;
        }
    }

    /// The expected bottom estimate of a downward flight from `depth` (see the module docs):
    /// P(reach the bottom) = e^{−c(H − z)/|u_z|} times the bottom's local estimate.
    #[inline]
    fn add_expected_bottom_estimate(
        &self,
        depth: f64,
        direction: DVec3,
        weight: f64,
        tally: &mut Tally,
    ) {
        let reaching = weight * (-self.attenuation * (self.depth - depth) / -direction.z).exp();
        if reaching == 0.0 {
            return;
        }
        for (view, bottom) in self.views.iter().zip(tally.bottom.iter_mut()) {
            *bottom += reaching * view.bottom_radiance_factor;
        }
    }
}
