//! The sky reflected by the slopes a pixel does not resolve: the glint BRDF (`sky::glint`),
//! which already reflects the sun, integrated against the sky's radiance, so that the sky's
//! reflection is blurred by the same lobe (the geometry-to-BRDF hand-off of Bruneton et al.
//! 2010, for the sky as for the sun).
//!
//! R = ∫ L(l) f(l, o) μ_l dl over the hemisphere about the shading normal n, o toward the
//! camera. Written over the facets' slopes z = (z₁, z₂), Gaussian with variance σ²/2 per
//! axis (Beckmann), with l the mirror of o about the facet normal m (dl = 4 (m·o) dω_m and
//! D(m) (m·n) dω_m = p(z) d²z):
//!
//!   R = G1(o) ∫ p(z) a⁺(z) F(m·o) G1(l) L(l) d²z,   a(z) = (m·o)/((m·n) μ_o) = 1 − z₁ tan θ_o,
//!
//! with z₁ along the view's direction in the tangent plane: a is the facet's share of the
//! camera's view, and ∫ p a⁺ = 1/G1(o) (Smith's projected-area identity, tested in
//! `sky::glint`). So R is the mean, over the facets the camera sees, of F G1(l) L(l).
//! That mean is taken by a Gauss rule along the plane of incidence for the weight
//! p(z₁) a⁺(z₁) G1(l), and by Gauss–Hermite across it. Both of the weight's kinks, where the
//! facets turn away from the camera and (at half that tilt) where their reflected ray turns
//! below the surface, are then the rule's end points, not points inside it. A second rule,
//! for p a⁺ alone, gives the mean Fresnel of all the facets the camera sees, through which
//! the light from inside the water leaves. Both rules depend on s tan θ_o and s, s = σ/√2,
//! and are tabulated once per process.

use super::Sky;
use super::glint::smith_masking;
use crate::numeric::gauss_rule::gauss_rule;
use crate::numeric::quadrature::GaussLegendre;
use crate::optics::fresnel;
use crate::radiometry::Radiance;
use glam::DVec3;
use std::sync::OnceLock;

/// Nodes along the plane of incidence.
pub const NODES_ALONG: usize = 4;
/// The two Gauss–Hermite nodes across it, for the unit normal density, are ±this, each of
/// weight ½. The pair's facets, tilted either way across the plane of incidence, see the
/// camera (which lies in that plane) at the same angle: one Fresnel serves both.
const ACROSS_NODE: f64 = 1.0;
/// Steps of the tabulated rules over r = q/(1 + q), q = s tan θ_o, from 0 (seen from
/// straight above: the plain Gaussian) to 1 (grazing: only facets tilted toward the camera).
const TILT_STEPS: usize = 64;
/// Steps over the per-axis slope deviation s, from 0 to [`MAX_SLOPE_DEVIATION`] (beyond it
/// the last row's rule is used with the sample's own s).
const DEVIATION_STEPS: usize = 12;
/// s = σ/√2 for σ² = 0.54, beyond Cox–Munk's fit at the 100 m/s a scene may give.
pub const MAX_SLOPE_DEVIATION: f64 = 0.52;
/// The roughest lobe the rule is tested to within its bounds (5.4 % on the sky's
/// reflection, 2.0 % on the albedo): Cox–Munk's σ² at about 11 m/s. Rougher lobes are
/// further off (17 % and 9 % at σ² = 0.2), and a scene's wind beyond this gets a warning.
pub const TESTED_SLOPE_VARIANCE: f64 = 0.06;
/// The first row's s (the rules at s → 0 have a limit, but θ = atan(q/s) needs an s).
const MIN_SLOPE_DEVIATION: f64 = 1e-3;

/// What a rough surface reflects toward the camera, per unit of incident radiance.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RoughReflection {
    /// The sky's radiance reflected toward the camera, ∫ L f μ_l dl.
    pub sky: Radiance,
    /// The same for a unit radiance from every direction (the lobe's directional albedo):
    /// what a mesh seen in the reflection, standing in for the sky, is weighted by.
    pub albedo: f64,
    /// The mean Fresnel reflectance of the facets the camera sees (masked or not: a facet
    /// whose reflected ray meets the next wave still reflects the camera's ray); the rest of
    /// the camera's ray is transmitted, so the light from inside the water leaves with
    /// 1 − this.
    pub facet_reflectance: f64,
}

/// Two rules along the plane of incidence, nodes in units of s and weights summing to 1: for
/// the visible facets whose reflected ray is not masked (weight p·a⁺·G1(l), for the sky and
/// the albedo), and for all visible facets (weight p·a⁺, for the transmitted share); and
/// the share of the visible facets' weight that the masking of the reflected ray leaves.
#[derive(Clone, Copy, Debug, Default)]
struct VisibleFacetRule {
    nodes: [f64; NODES_ALONG],
    weights: [f64; NODES_ALONG],
    visible_nodes: [f64; NODES_ALONG],
    visible_weights: [f64; NODES_ALONG],
    unmasked: f64,
}

impl VisibleFacetRule {
    fn blend(a: &Self, b: &Self, f: f64) -> VisibleFacetRule {
        VisibleFacetRule {
            nodes: std::array::from_fn(|i| a.nodes[i] + (b.nodes[i] - a.nodes[i]) * f),
            weights: std::array::from_fn(|i| a.weights[i] + (b.weights[i] - a.weights[i]) * f),
            visible_nodes: std::array::from_fn(|i| {
                a.visible_nodes[i] + (b.visible_nodes[i] - a.visible_nodes[i]) * f
            }),
            visible_weights: std::array::from_fn(|i| {
                a.visible_weights[i] + (b.visible_weights[i] - a.visible_weights[i]) * f
            }),
            unmasked: a.unmasked + (b.unmasked - a.unmasked) * f,
        }
    }
}

/// The rules per (deviation step, tilt step), row-major by deviation.
fn rules() -> &'static [VisibleFacetRule] {
    static RULES: OnceLock<Vec<VisibleFacetRule>> = OnceLock::new();
    RULES.get_or_init(|| {
        // Built on the calling thread: the first call comes from inside a rayon job, and a
        // parallel build there could run another job that waits on this same lock.
        (0..(DEVIATION_STEPS + 1) * (TILT_STEPS + 1))
            .map(|k| {
                let (j, i) = (k / (TILT_STEPS + 1), k % (TILT_STEPS + 1));
                visible_facet_rule(i as f64 / TILT_STEPS as f64, deviation_at(j))
            })
            .collect()
    })
}

fn deviation_at(step: usize) -> f64 {
    (MAX_SLOPE_DEVIATION * step as f64 / DEVIATION_STEPS as f64).max(MIN_SLOPE_DEVIATION)
}

/// The rule for the weight φ(t)·((1 − r) − r t)⁺·G1(μ_l(t)) along the plane of incidence
/// (φ the unit normal density, t = z₁/s): p(z₁)·a⁺ scaled by 1 − r so that r = 1 has a
/// limit, times the masking of the ray the facet reflects, which falls to zero where that
/// ray turns below the surface (at half the tilt where the facet turns from the camera):
/// inside the visible facets, so it belongs in the weight, not in the integrand.
fn visible_facet_rule(r: f64, s: f64) -> VisibleFacetRule {
    let q = r / (1.0 - r).max(1e-300);
    let tan_view = q / s;
    let (sin_view, cos_view) = tan_view.atan().sin_cos();
    let to_camera = DVec3::new(sin_view, 0.0, cos_view);
    let variance = 2.0 * s * s;
    // The weight ends where the reflected ray reaches the surface: the facet tilted away
    // from the camera by half the view's elevation, before a⁺ ends at the whole elevation.
    // Ending the measure there keeps the kink out of the panels.
    let elevation = std::f64::consts::FRAC_PI_2 - tan_view.atan();
    let hi = ((0.5 * elevation).tan() / s).min(10.0);
    let lo = -10.0;
    let line = GaussLegendre::new(8);
    let points = |hi: f64| -> Vec<(f64, f64)> {
        let panels = 40;
        let width = (hi - lo) / panels as f64;
        (0..panels)
            .flat_map(|i| {
                let a = lo + i as f64 * width;
                line.mapped(a, a + width).collect::<Vec<_>>()
            })
            .collect()
    };
    let visible_weight = |t: f64| (-0.5 * t * t).exp() * ((1.0 - r) - r * t).max(0.0);
    // All the facets the camera sees, up to where a⁺ ends.
    let visible_end = if r > 0.0 {
        ((1.0 - r) / r).min(10.0)
    } else {
        10.0
    };
    let visible_measure: Vec<(f64, f64)> = points(visible_end)
        .into_iter()
        .map(|(t, m)| (t, m * visible_weight(t)))
        .collect();
    let visible: f64 = visible_measure.iter().map(|p| p.1).sum();
    let measure: Vec<(f64, f64)> = points(hi)
        .into_iter()
        .map(|(t, m)| {
            let facet = DVec3::new(-s * t, 0.0, 1.0).normalize();
            let reflected = facet * (2.0 * facet.dot(to_camera)) - to_camera;
            (
                t,
                m * visible_weight(t) * smith_masking(reflected.z, variance),
            )
        })
        .collect();
    let unmasked: f64 = measure.iter().map(|p| p.1).sum::<f64>() / visible;
    // The weight is positive on an interval of several units: a rule always exists.
    let (nodes, weights) = gauss_rule(&measure, NODES_ALONG).expect("a positive weight");
    let (visible_nodes, visible_weights) =
        gauss_rule(&visible_measure, NODES_ALONG).expect("a positive weight");
    VisibleFacetRule {
        nodes: std::array::from_fn(|i| nodes[i]),
        weights: std::array::from_fn(|i| weights[i]),
        visible_nodes: std::array::from_fn(|i| visible_nodes[i]),
        visible_weights: std::array::from_fn(|i| visible_weights[i]),
        unmasked,
    }
}

/// The rule for deviation `s` and view zenith tangent `tan_view`, bilinear in the table.
fn rule_for(s: f64, tan_view: f64) -> VisibleFacetRule {
    let q = s * tan_view;
    let x = q / (1.0 + q) * TILT_STEPS as f64;
    let i = (x as usize).min(TILT_STEPS - 1);
    let fx = x - i as f64;
    let y = (s / MAX_SLOPE_DEVIATION).min(1.0) * DEVIATION_STEPS as f64;
    let j = (y as usize).min(DEVIATION_STEPS - 1);
    let fy = y - j as f64;
    let rules = rules();
    let row = |j: usize| {
        let base = j * (TILT_STEPS + 1) + i;
        VisibleFacetRule::blend(&rules[base], &rules[base + 1], fx)
    };
    VisibleFacetRule::blend(&row(j), &row(j + 1), fy)
}

/// The lobe about one shading normal for one view: the plane of incidence (`along`, and
/// `across` it), the slope scale s = σ/√2 and the tabulated rule, shared by the sky's
/// reflection and the rays a mesh is looked up along.
struct LobeFrame {
    to_camera: DVec3,
    normal: DVec3,
    mu: f64,
    sin_view: f64,
    along: DVec3,
    across: DVec3,
    s: f64,
    across_tilt: f64,
    rule: VisibleFacetRule,
}

impl LobeFrame {
    fn new(view: DVec3, normal: DVec3, slope_variance: f64) -> LobeFrame {
        let to_camera = -view;
        let mu = to_camera.dot(normal).clamp(1e-6, 1.0);
        let in_plane = to_camera - normal * mu;
        let along = if in_plane.length_squared() > 1e-18 {
            in_plane.normalize()
        } else {
            normal.any_orthonormal_vector()
        };
        let s = (0.5 * slope_variance.max(0.0)).sqrt();
        let sin_view = (1.0 - mu * mu).sqrt();
        LobeFrame {
            to_camera,
            normal,
            mu,
            sin_view,
            along,
            across: normal.cross(along),
            s,
            // The facets of slopes (s t, ±s u): normals ∝ n − z₁ e₁ ∓ z₂ e₂, of one length,
            // and (e₂ ⟂ the camera's ray) at one angle to that ray, so of one Fresnel
            // reflectance.
            across_tilt: s * ACROSS_NODE,
            rule: rule_for(s, sin_view / mu),
        }
    }

    /// 1/|n − z₁ e₁ ∓ z₂ e₂| and the cosine to the camera's ray of the pair at t = z₁/s.
    fn pair(&self, t: f64) -> (f64, f64) {
        let s = self.s;
        let inverse_length =
            1.0 / (1.0 + (s * t).powi(2) + self.across_tilt * self.across_tilt).sqrt();
        let cos_facet = ((self.mu - s * t * self.sin_view) * inverse_length).max(0.0);
        (inverse_length, cos_facet)
    }

    /// The reflected direction of the pair's facet on side `sign` (±1) at t.
    fn reflected(&self, t: f64, sign: f64, inverse_length: f64, cos_facet: f64) -> DVec3 {
        let tilted = self.normal - self.along * (self.s * t);
        let facet = (tilted - self.across * (sign * self.across_tilt)) * inverse_length;
        facet * (2.0 * cos_facet) - self.to_camera
    }
}

/// The reflection of `sky` by a surface of shading normal `normal` (unit) whose unresolved
/// facets have total mean-square slope `slope_variance` (> 0), seen along `view` (unit,
/// from the camera), for relative refractive index `eta`.
pub fn rough_reflection(
    sky: &Sky,
    view: DVec3,
    normal: DVec3,
    slope_variance: f64,
    eta: f64,
) -> RoughReflection {
    let lobe = LobeFrame::new(view, normal, slope_variance);
    let rule = &lobe.rule;
    let mut sky_sum = Radiance::ZERO;
    let mut albedo = 0.0;
    for (&t, &w) in rule.nodes.iter().zip(&rule.weights) {
        let (inverse_length, cos_facet) = lobe.pair(t);
        let fresnel = fresnel::reflectance(cos_facet, eta);
        let incoming = |sign: f64| lobe.reflected(t, sign, inverse_length, cos_facet);
        albedo += fresnel * w;
        sky_sum +=
            (sky.radiance(incoming(1.0)) + sky.radiance(incoming(-1.0))) * (0.5 * fresnel * w);
    }
    let mut facet_reflectance = 0.0;
    for (&t, &w) in rule.visible_nodes.iter().zip(&rule.visible_weights) {
        facet_reflectance += fresnel::reflectance(lobe.pair(t).1, eta) * w;
    }
    RoughReflection {
        sky: sky_sum * rule.unmasked,
        albedo: albedo * rule.unmasked,
        facet_reflectance,
    }
}

/// The directions the lobe of [`rough_reflection`] reflects toward the camera and their
/// weights, the rule's nodes themselves: Σ w_k L(l_k) is its sky and Σ w_k its albedo. What
/// stands in for the sky along some of them (a mesh seen in the water) is weighted the same
/// way, so that a mesh is blurred by the lobe as the sky is.
pub fn lobe_rays(
    view: DVec3,
    normal: DVec3,
    slope_variance: f64,
    eta: f64,
) -> [(DVec3, f64); 2 * NODES_ALONG] {
    let lobe = LobeFrame::new(view, normal, slope_variance);
    let rule = &lobe.rule;
    let mut rays = [(DVec3::Z, 0.0); 2 * NODES_ALONG];
    for (k, (&t, &w)) in rule.nodes.iter().zip(&rule.weights).enumerate() {
        let (inverse_length, cos_facet) = lobe.pair(t);
        let weight = 0.5 * fresnel::reflectance(cos_facet, eta) * w * rule.unmasked;
        for (j, sign) in [1.0, -1.0].into_iter().enumerate() {
            rays[2 * k + j] = (lobe.reflected(t, sign, inverse_length, cos_facet), weight);
        }
    }
    rays
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sky::cie::CieDistribution;
    use crate::sky::colour::SkyColour;
    use crate::sky::glint::GlintBrdf;
    use crate::sky::sun;

    const ETA: f64 = 1.333;

    fn clear_sky() -> Sky {
        Sky::from_horizontal_illuminance(
            CieDistribution::Clear,
            20_000.0,
            SkyColour::new(20_000.0, 8_000.0),
            sun::direction_from_angles(50f64.to_radians(), 225f64.to_radians()),
        )
    }

    /// A tilted shading normal, as a resolved wave gives.
    fn tilted(x: f64, y: f64) -> DVec3 {
        DVec3::new(-x, -y, 1.0).normalize()
    }

    /// The view from the camera at elevation `elevation_deg` below the horizontal, toward
    /// azimuth `azimuth_deg` (from +x toward +y).
    fn view(elevation_deg: f64, azimuth_deg: f64) -> DVec3 {
        let (e, a) = (elevation_deg.to_radians(), azimuth_deg.to_radians());
        DVec3::new(e.cos() * a.cos(), e.cos() * a.sin(), -e.sin())
    }

    /// ∫ L(l) f(l, o) μ_l dl by the glint BRDF itself (`GlintBrdf::value`, D, Smith's G and
    /// Fresnel), over a fine grid of half-vector slopes: l is o mirrored about h, dl =
    /// 4 (h·o) (h·n)³ d²z. Returns the sky's reflection, the albedo (L = 1), and the mean
    /// Fresnel reflectance of the visible facets, ∫ p a⁺ F / ∫ p a⁺ over the same grid
    /// (p the Gaussian slope density, a = (h·o)/((h·n) μ_o)).
    fn by_the_brdf(sky: &Sky, view: DVec3, normal: DVec3, variance: f64) -> (Radiance, f64, f64) {
        let brdf = GlintBrdf::new(variance, ETA).unwrap();
        let tangent = normal.any_orthonormal_vector();
        let bitangent = normal.cross(tangent);
        let local = |d: DVec3| DVec3::new(d.dot(tangent), d.dot(bitangent), d.dot(normal));
        let to_camera = -view;
        let outgoing = local(to_camera);
        let sigma = variance.sqrt();
        let (steps, extent) = (700, 6.0 * sigma);
        let dz = 2.0 * extent / steps as f64;
        let (mut sky_sum, mut albedo) = (Radiance::ZERO, 0.0);
        let (mut seen, mut seen_fresnel) = (0.0, 0.0);
        for i in 0..steps {
            for j in 0..steps {
                let zx = -extent + (i as f64 + 0.5) * dz;
                let zy = -extent + (j as f64 + 0.5) * dz;
                let h = (normal - tangent * zx - bitangent * zy).normalize();
                let cos_oh = h.dot(to_camera);
                if cos_oh <= 0.0 {
                    continue;
                }
                let hz = h.dot(normal);
                let density = (-(zx * zx + zy * zy) / variance).exp();
                let seen_share = density * cos_oh / (hz * outgoing.z);
                seen += seen_share;
                seen_fresnel += seen_share * fresnel::reflectance(cos_oh, ETA);
                let incoming = h * (2.0 * cos_oh) - to_camera;
                let li = local(incoming);
                if li.z <= 0.0 {
                    continue;
                }
                let weight =
                    brdf.value(li, outgoing) * li.z * 4.0 * cos_oh * hz * hz * hz * dz * dz;
                albedo += weight;
                sky_sum += sky.radiance(incoming) * weight;
            }
        }
        (sky_sum, albedo, seen_fresnel / seen)
    }

    /// The rule's reflection of a CIE clear sky against the BRDF's own integral, from
    /// straight down to grazing views, calm to a 100 m/s gale's σ² = 0.5, on flat and on
    /// tilted normals. Up to [`TESTED_SLOPE_VARIANCE`] the bounds (6 %, 2.5 %, 0.5 %) are
    /// the measured worst errors rounded up: sky 5.4 % (σ² = 0.06 looking down toward the
    /// sun's azimuth, where the circumsolar peak e^(−3γ) varies faster across the lobe than
    /// 4 × 2 nodes follow), albedo 2.0 % (σ² = 0.06 at 30° elevation: the masking of the
    /// reflected ray is taken in the plane of incidence only), the visible facets' mean
    /// Fresnel 0.09 %. Rougher, the errors grow (σ² = 0.2: 17 %, 9.3 %, 0.7 %; σ² = 0.5:
    /// 56 %, 25 %, 2.5 %): only energy is asserted there, and a scene's wind beyond the
    /// tested range is warned of. A mirror about the shading normal, as before this rule, is
    /// too bright by up to 4.6 × on the tested cases (σ² = 0.06 at 1.5° elevation; the
    /// printed `mirror` is the ratio less 1).
    #[test]
    fn the_rule_reflects_the_sky_as_the_glint_brdf_does() {
        let sky = clear_sky();
        let (mut worst, mut rough) = ([0.0f64; 4], [0.0f64; 3]);
        for variance in [0.002, 0.01, 0.0286, 0.06, 0.2, 0.5] {
            for elevation in [80.0, 30.0, 10.0, 4.0, 1.5] {
                for azimuth in [45.0, 135.0, 225.0] {
                    for normal in [DVec3::Z, tilted(0.1, -0.05)] {
                        let v = view(elevation, azimuth);
                        if (-v).dot(normal) <= 0.02 {
                            continue;
                        }
                        let rule = rough_reflection(&sky, v, normal, variance, ETA);
                        let (truth, albedo, seen_fresnel) = by_the_brdf(&sky, v, normal, variance);
                        let mirror = v - normal * (2.0 * v.dot(normal));
                        let mirrored = sky.radiance(mirror).0.luminance()
                            * fresnel::reflectance(-v.dot(normal), ETA);
                        let luminance = truth.0.luminance();
                        let errors = [
                            (rule.sky.0.luminance() / luminance - 1.0).abs(),
                            (rule.albedo / albedo - 1.0).abs(),
                            (rule.facet_reflectance / seen_fresnel - 1.0).abs(),
                            (mirrored / luminance - 1.0).abs(),
                        ];
                        let tested = variance <= TESTED_SLOPE_VARIANCE;
                        let into = if tested {
                            &mut worst[..]
                        } else {
                            &mut rough[..]
                        };
                        for (w, e) in into.iter_mut().zip(errors) {
                            *w = w.max(e);
                        }
                        println!(
                            "σ² {variance} elevation {elevation} azimuth {azimuth} n {normal:.2}: \
                             sky {:.4} albedo {:.4} facets {:.4} mirror {:.3}",
                            errors[0], errors[1], errors[2], errors[3]
                        );
                        // Energy: what the facets reflect, less what masking loses, plus
                        // what they transmit, is at most the incident.
                        assert!(rule.albedo <= rule.facet_reflectance + 1e-3);
                        assert!((0.0..=1.0).contains(&rule.facet_reflectance));
                    }
                }
            }
        }
        let [sky_error, albedo_error, facet_error, mirror_error] = worst;
        println!(
            "worst up to σ² {TESTED_SLOPE_VARIANCE}: sky {sky_error:.4}, albedo \
             {albedo_error:.4}, facets {facet_error:.4}, mirror {mirror_error:.3}; \
             rougher: sky {:.4}, albedo {:.4}, facets {:.4}",
            rough[0], rough[1], rough[2]
        );
        assert!(sky_error < 0.06, "{sky_error}");
        assert!(albedo_error < 0.025, "{albedo_error}");
        assert!(facet_error < 0.005, "{facet_error}");
        assert!(
            mirror_error > 1.0,
            "the mirror is far off at grazing views: {mirror_error}"
        );
    }

    /// As the lobe narrows, the reflection becomes the mirror's: Fresnel times the sky along
    /// the mirror direction, nothing lost to masking away from grazing.
    #[test]
    fn a_narrow_lobe_is_a_mirror() {
        let sky = clear_sky();
        for (elevation, azimuth) in [(60.0, 30.0), (20.0, 200.0), (5.0, 100.0)] {
            let v = view(elevation, azimuth);
            let normal = tilted(0.03, 0.02);
            let rule = rough_reflection(&sky, v, normal, 1e-10, ETA);
            let mirror = v - normal * (2.0 * v.dot(normal));
            let fresnel = fresnel::reflectance(-v.dot(normal), ETA);
            let expected = sky.radiance(mirror) * fresnel;
            for c in 0..3 {
                assert!(
                    (rule.sky.0.0[c] / expected.0.0[c] - 1.0).abs() < 1e-4,
                    "{elevation}°"
                );
            }
            assert!((rule.facet_reflectance / fresnel - 1.0).abs() < 1e-4);
            assert!((rule.albedo / fresnel - 1.0).abs() < 1e-4);
        }
    }

    /// Rougher water seen at a grazing angle reflects less: the facets the camera sees are
    /// tilted toward it (lower Fresnel), and what the others reflect is masked. Prints the
    /// figures docs/waves.md quotes for σ² = 0.0286 (5 m/s).
    #[test]
    fn roughness_darkens_the_grazing_reflection() {
        let sky = clear_sky();
        let v = view(2.0, 60.0);
        let mut previous = fresnel::reflectance(-v.z, ETA);
        for variance in [0.005, 0.02, 0.05, 0.1] {
            let albedo = rough_reflection(&sky, v, DVec3::Z, variance, ETA).albedo;
            assert!(
                albedo < previous,
                "σ² {variance}: {albedo} after {previous}"
            );
            previous = albedo;
        }
        for elevation in [0.5f64, 1.5, 4.0, 10.0, 30.0] {
            let v = view(elevation, 60.0);
            let lobe = rough_reflection(&sky, v, DVec3::Z, 0.0286, ETA);
            let e = elevation.to_radians();
            let unmasked = rule_for((0.5f64 * 0.0286).sqrt(), e.cos() / e.sin()).unmasked;
            println!(
                "σ² 0.0286, elevation {elevation}°: Fresnel {:.3}, visible facets {:.3}, \
                 albedo {:.3}, masked share {:.3}",
                fresnel::reflectance(e.sin(), ETA),
                lobe.facet_reflectance,
                lobe.albedo,
                1.0 - unmasked
            );
        }
    }
}
