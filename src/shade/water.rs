//! The radiance leaving a water sample toward the camera: paper eq. 10, I = I_r + I_w, with
//! the corrections of physics.md applied term by term (or the printed equations, for the
//! `paper` model).

use super::frame::FrameLighting;
use super::reflection::ReflectedMesh;
use super::sky_lobes::SkyThroughLobe;
use crate::optics::model::WaterModel;
use crate::optics::{bottom, fresnel, paper, qss};
use crate::radiometry::{Radiance, Rgb};
use crate::sky::rough_reflection::{RoughReflection, rough_reflection};
use crate::transfer::correction::{Factors, ViewCell};
use crate::waves::slope_density::LobeDensity;
use glam::DVec3;

/// The terms of eq. 10 for one view of the water, kept apart for reports.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct WaterTerms {
    /// I_r from the sky (eq. 12, corrected).
    pub reflected_sky: Radiance,
    /// I_r from the sun disk.
    pub reflected_sun: Radiance,
    /// I_PQ just below the surface, L_u(0⁻) (eq. 8, corrected).
    pub column_below: Radiance,
    /// I′_Q just below the surface (eq. 15, corrected).
    pub bottom_below: Radiance,
    /// I_PQ and I′_Q after leaving the water toward the camera.
    pub column_leaving: Radiance,
    pub bottom_leaving: Radiance,
}

impl WaterTerms {
    pub fn water_leaving(&self) -> Radiance {
        self.column_leaving + self.bottom_leaving
    }

    pub fn total(&self) -> Radiance {
        self.reflected_sky + self.reflected_sun + self.column_leaving + self.bottom_leaving
    }
}

/// How the sun is reflected by the surface point.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub enum SunReflection {
    /// A flat mirror: the sun's disk, seen where the mirror direction falls in it.
    #[default]
    Mirror,
    /// A flat mirror, with the sun's reflection the pixel's mean instead of the sample's
    /// point value: the sun's mirror image covers the share `sun_covered` of the pixel
    /// (`shade::sun_pixels`), and the sample reflects Fresnel's R times L_sun times it. A
    /// mesh seen in the reflection hides it.
    MirrorCovered { sun_covered: f64 },
    /// A rough surface: facets whose slopes the pixel does not resolve, of total mean-square
    /// slope `slope_variance` about the shading normal, as a Cox–Munk/Beckmann glint lobe
    /// (`sky::glint`). The sun's disk joins the lobe as its own slope variance
    /// ([`sun_disk_slope_variance`]), so a lobe narrower than the disk still carries the
    /// disk's energy and no sample can miss the sun between pixels.
    Glint {
        slope_variance: f64,
        footprint_m: f64,
    },
    /// As `Glint`, and the sky (or a mesh seen in the reflection) reflected through the same
    /// lobe, without the sun's disk (`sky::rough_reflection`); the light from inside the
    /// water leaves through the facets the camera sees. `pixel_lobe`: the pixel's lobe, taken once
    /// at its centre (`shade::sky_lobes`); without it the sample evaluates its own.
    Lobe {
        slope_variance: f64,
        footprint_m: f64,
        pixel_lobe: Option<SkyThroughLobe>,
    },
}

/// The slope variance that spreads a mirror's reflection of the sun over the sun's disk, at
/// normal incidence: a facet tilted by β in the plane of incidence reflects a ray by 2β, so
/// the disk of angular radius α is reached by facet slopes in a disk of radius α/2, whose
/// mean-square slope (z_x² + z_y², uniform over the disk) is (α/2)²/2 = α²/8. Tilted across
/// the plane of incidence, a facet moves the ray by only 2β·cos θ_d (θ_d between the facet
/// and the view), so the slopes that see the disk fill an ellipse with half-axes α/2 and
/// α/(2 cos θ_d); the lobe, being isotropic, takes the larger: α²/(8 cos²θ_d)
/// (`sun_disk_slope_variance`), wider than the disk along the view and never narrower.
pub const SUN_DISK_SLOPE_VARIANCE: f64 =
    crate::sky::sun::SUN_ANGULAR_RADIUS_RAD * crate::sky::sun::SUN_ANGULAR_RADIUS_RAD / 8.0;

/// The sun disk's slope variance for a facet at cos θ_d to the view (clamped at 0.05, 87°).
#[inline]
pub fn sun_disk_slope_variance(cos_facet_view: f64) -> f64 {
    let c = cos_facet_view.clamp(0.05, 1.0);
    SUN_DISK_SLOPE_VARIANCE / (c * c)
}

/// `view` is the unit direction from the camera to the surface point, `normal` the unit
/// surface normal (up), `depth_m` the water depth below the point.
#[inline]
pub fn water_radiance(frame: &FrameLighting, view: DVec3, normal: DVec3, depth_m: f64) -> Radiance {
    water_terms(frame, view, normal, depth_m).total()
}

/// As [`water_radiance`], with the sun reflected as `sun` says and, when given, the
/// bottom's albedo at the point seen instead of the frame's.
#[inline]
pub fn water_radiance_with(
    frame: &FrameLighting,
    view: DVec3,
    normal: DVec3,
    depth_m: f64,
    sun: SunReflection,
    bottom_albedo: Option<Rgb>,
) -> Radiance {
    water_terms_with(frame, view, normal, depth_m, sun, bottom_albedo).total()
}

/// Every term of the water's radiance toward the camera, for a flat mirror.
pub fn water_terms(frame: &FrameLighting, view: DVec3, normal: DVec3, depth_m: f64) -> WaterTerms {
    water_terms_with(frame, view, normal, depth_m, SunReflection::Mirror, None)
}

/// Every term of the water's radiance toward the camera. The printed model knows only the
/// mirror.
pub fn water_terms_with(
    frame: &FrameLighting,
    view: DVec3,
    normal: DVec3,
    depth_m: f64,
    sun: SunReflection,
    bottom_albedo: Option<Rgb>,
) -> WaterTerms {
    water_terms_occluded(
        frame,
        view,
        normal,
        depth_m,
        sun,
        bottom_albedo,
        Occlusion::NONE,
    )
}

/// What the meshes do to a water sample's light, from the reflection and shadow passes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Occlusion {
    /// The share of the sun that reaches the surface point (1 lit, 0 in a mesh's shadow).
    /// It scales the direct-sun terms at and just below the surface: the sun's reflection
    /// (mirror or glint) and its single scattering in the column (whose sun light enters
    /// the water between the point and `sun_visibility_bottom`'s entry point; the point's
    /// share is taken for all of it). The sky's terms stay: a shadow is lit by the sky.
    pub sun_visibility: f64,
    /// The share of the sun that reaches the bottom point seen through the surface point:
    /// the surface's visibility where the refracted sun ray to that bottom point entered
    /// the water, z_d·tan θ₀′ toward the sun from it (θ₀′ the refracted sun's zenith
    /// angle). It scales the sun's light on the bottom, so the shadow of a structure on the
    /// bottom is displaced from its shadow on the surface as the refracted sun puts it.
    /// The printed model (`paper`) takes the surface's share for everything.
    pub sun_visibility_bottom: f64,
    /// A mesh seen along the reflected directions: its radiance replaces the sky's over its
    /// share of the reflection (Fresnel-weighted the same way: the mesh hides the sky, it
    /// does not add to it).
    pub reflected_mesh: Option<ReflectedMesh>,
}

impl Occlusion {
    /// Nothing in the way: the sun and the sky as they are.
    pub const NONE: Occlusion = Occlusion {
        sun_visibility: 1.0,
        sun_visibility_bottom: 1.0,
        reflected_mesh: None,
    };
}

/// As [`water_terms_with`], with the meshes' shadow and reflection.
pub fn water_terms_occluded(
    frame: &FrameLighting,
    view: DVec3,
    normal: DVec3,
    depth_m: f64,
    sun: SunReflection,
    bottom_albedo: Option<Rgb>,
    occlusion: Occlusion,
) -> WaterTerms {
    match frame.model {
        WaterModel::Qss | WaterModel::QssMultipleScattering => {
            corrected_terms(frame, view, normal, depth_m, sun, bottom_albedo, occlusion)
        }
        WaterModel::Paper => {
            printed_terms(frame, view, normal, depth_m, sun, bottom_albedo, occlusion)
        }
    }
}

/// The reflectance that weights the radiance of a mesh reflected toward the camera: the
/// glint lobe's albedo with `Lobe`, else Fresnel's for the corrected models, the
/// printed eq. 11 for `paper`.
pub fn reflected_weight(
    frame: &FrameLighting,
    view: DVec3,
    normal: DVec3,
    sun: SunReflection,
) -> f64 {
    let n = frame.water.refractive_index();
    let cos_incident = (-view.dot(normal)).clamp(0.0, 1.0);
    match frame.model {
        WaterModel::Qss | WaterModel::QssMultipleScattering => match sun {
            SunReflection::Lobe { slope_variance, .. }
                if slope_variance > MIRROR_SLOPE_VARIANCE =>
            {
                surface_reflection(frame, view, normal, sun).albedo
            }
            _ => fresnel::reflectance(cos_incident, n),
        },
        WaterModel::Paper => paper::eq11_reflectance(cos_incident.acos(), n),
    }
}

/// Below this unresolved mean-square slope the surface is a mirror: the lobe's reflection
/// differs from the mirror's by less than 10⁻⁴ (`sky::rough_reflection` tests).
pub const MIRROR_SLOPE_VARIANCE: f64 = 1e-10;

/// The reflection through the lobe of unresolved mean-square slope `slope_variance`, for a
/// pixel's samples to share (`shade::sky_lobes`); `None` for a mirror.
pub fn sky_through_lobe(
    frame: &FrameLighting,
    view: DVec3,
    normal: DVec3,
    slope_variance: f64,
) -> Option<SkyThroughLobe> {
    (slope_variance > MIRROR_SLOPE_VARIANCE).then(|| {
        let n = frame.water.refractive_index();
        let lobe = rough_reflection(&frame.sky, view, normal, slope_variance, n);
        SkyThroughLobe {
            sky: lobe.sky.rgb().to_f32(),
            albedo: lobe.albedo as f32,
            facet_reflectance: lobe.facet_reflectance as f32,
        }
    })
}

/// How the surface point reflects the sky for the corrected models: along the mirror
/// direction with Fresnel's reflectance, or, with unresolved slopes and `Lobe`, through the
/// glint lobe (`sky::rough_reflection`: the sky blurred by the lobe, its albedo for a mesh
/// standing in for the sky, and the mean Fresnel reflectance of the facets seen, whose
/// complement lets the light from inside the water out).
fn surface_reflection(
    frame: &FrameLighting,
    view: DVec3,
    normal: DVec3,
    sun: SunReflection,
) -> RoughReflection {
    let n = frame.water.refractive_index();
    match sun {
        SunReflection::Lobe {
            pixel_lobe: Some(lobe),
            ..
        } => RoughReflection {
            sky: Radiance(Rgb(lobe.sky.map(f64::from))),
            albedo: lobe.albedo as f64,
            facet_reflectance: lobe.facet_reflectance as f64,
        },
        SunReflection::Lobe { slope_variance, .. } if slope_variance > MIRROR_SLOPE_VARIANCE => {
            rough_reflection(&frame.sky, view, normal, slope_variance, n)
        }
        _ => {
            let reflectance = fresnel::reflectance((-view.dot(normal)).clamp(0.0, 1.0), n);
            let mirror = view - normal * (2.0 * view.dot(normal));
            RoughReflection {
                sky: frame.sky.radiance(mirror) * reflectance,
                albedo: reflectance,
                facet_reflectance: reflectance,
            }
        }
    }
}

/// The sun reflected by a glint lobe of total mean-square slope `slope_variance` about
/// `normal`: L = E⊥ f(ω_sun, ω_view) μ_sun in the normal's frame.
fn glint_radiance(
    frame: &FrameLighting,
    view: DVec3,
    normal: DVec3,
    slope_variance: f64,
    footprint_m: f64,
) -> Radiance {
    let to_sun = frame.sun.direction();
    if !frame.sun.is_above_horizon() {
        return Radiance::ZERO;
    }
    // Most of the water is far from the glint: where the facet normal that would mirror the
    // sun (the half vector h) is tilted from the normal by tan²β > 60 σ², D < e⁻⁶⁰ of its
    // peak, and the BRDF is skipped before anything is built for it.
    let half = to_sun - view;
    let along = half.dot(normal);
    let cos_facet_view = (-view).dot(half) / half.length().max(1e-12);
    let disk = sun_disk_slope_variance(cos_facet_view);
    let variance = slope_variance.max(0.0) + disk;
    // The explicit waves' unresolved slopes have their own, bounded density; the rest (the
    // wind's, the disk's) stays Gaussian (waves::slope_density).
    let explicit = frame.explicit_slopes.as_deref().map(|table| {
        let own = table.unresolved_variance(footprint_m);
        (table, (slope_variance - own).max(0.0) + disk)
    });
    let reach2 = match explicit {
        Some((table, gaussian)) => (table.reach() + 6.0 * gaussian.sqrt()).powi(2),
        None => 0.0,
    };
    let tan2 = (half.length_squared() - along * along) / (along * along).max(1e-300);
    if along <= 0.0 || tan2 > (60.0 * variance).max(reach2) {
        return Radiance::ZERO;
    }
    let Ok(brdf) = crate::sky::glint::GlintBrdf::new(variance, frame.water.refractive_index())
    else {
        return Radiance::ZERO;
    };
    // An orthonormal frame about the normal (Duff et al. 2017).
    let sign = 1f64.copysign(normal.z);
    let a = -1.0 / (sign + normal.z);
    let b = normal.x * normal.y * a;
    let tangent = DVec3::new(
        1.0 + sign * normal.x * normal.x * a,
        sign * b,
        -sign * normal.x,
    );
    let bitangent = DVec3::new(b, sign + normal.y * normal.y * a, -normal.y);
    let local = |d: DVec3| DVec3::new(d.dot(tangent), d.dot(bitangent), d.dot(normal));
    let (incoming, outgoing) = (local(to_sun), local(-view));
    let value = match explicit {
        None => brdf.value(incoming, outgoing),
        Some((table, gaussian)) => brdf.value_with_slope_density(incoming, outgoing, |slope| {
            match table.lobe_density(footprint_m, gaussian, slope) {
                LobeDensity::Tabulated { density, .. } => density,
                LobeDensity::Gaussian { variance } => {
                    (-slope.length_squared() / variance).exp() / (std::f64::consts::PI * variance)
                }
            }
        }),
    } * incoming.z.max(0.0);
    Radiance(frame.sun.normal_irradiance().rgb()) * value
}

fn corrected_terms(
    frame: &FrameLighting,
    view: DVec3,
    normal: DVec3,
    depth_m: f64,
    sun: SunReflection,
    bottom_albedo: Option<Rgb>,
    occlusion: Occlusion,
) -> WaterTerms {
    let n = frame.water.refractive_index();
    let albedo = bottom_albedo.unwrap_or(frame.bottom_albedo);
    let sun_visibility = occlusion.sun_visibility;

    // I_r, eq. 12 corrected (E5): Fresnel-weighted sky radiance along the mirror direction,
    // plus the sun as a disk of radiance E⊥/Ω instead of δ(θi)·I0 — or, on a rough surface,
    // the sky and the sun through the glint lobe.
    let mirror = view - normal * (2.0 * view.dot(normal));
    let surface = surface_reflection(frame, view, normal, sun);
    let reflectance = surface.facet_reflectance;
    let mut terms = WaterTerms {
        reflected_sky: match occlusion.reflected_mesh {
            Some(mesh) => {
                surface.sky * (1.0 - mesh.share) + mesh.radiance * (surface.albedo * mesh.share)
            }
            None => surface.sky,
        },
        reflected_sun: match sun {
            SunReflection::Mirror => frame.sun.disk_radiance(mirror) * reflectance,
            SunReflection::MirrorCovered { sun_covered } => match occlusion.reflected_mesh {
                Some(_) => Radiance::ZERO,
                // Fresnel's R at the sun's own incidence, not the sample's: the pixel's mean is
                // ∫ R(view) L_sun [view in the image] over the pixel, and inside the image the
                // view's incidence is the sun's (to ±r); at the sample's, R would move with
                // where in a large pixel the sample lies (2.5 % at 1° pixels, 80°).
                None => {
                    let cos_sun = frame.sun.direction().dot(normal).clamp(0.0, 1.0);
                    frame.sun.covered_radiance(sun_covered) * fresnel::reflectance(cos_sun, n)
                }
            },
            SunReflection::Glint {
                slope_variance,
                footprint_m,
            }
            | SunReflection::Lobe {
                slope_variance,
                footprint_m,
                ..
            } => glint_radiance(frame, view, normal, slope_variance, footprint_m),
        } * sun_visibility,
        ..Default::default()
    };

    // The refracted view ray inside the water (Snell), reversed: the direction light travels
    // toward the camera, and μ its cosine with the upward vertical (the layer's axis).
    let Some(refracted) = fresnel::refract(view, normal, n) else {
        return terms;
    };
    let view_up = -refracted;
    let mu = view_up.z.max(0.0);
    let at = frame.sky_below.coordinates(view_up);

    // I_w = I′_Q + I_PQ (eq. 13): the QSS column from sun and sky (eq. 8 corrected, E2/E3)
    // and the Lambertian bottom (eqs. 14–15 corrected, E4), both below the surface.
    let ms = frame.multiple_scattering.as_ref();
    let collapsed = frame.sky_at_depth.as_ref().filter(|t| t.depth_m == depth_m);
    let (sky_column, sky_at_bottom) = match collapsed {
        Some(table) => (table.column_radiance(at), table.bottom_irradiance),
        None => {
            let factor = |c: usize, ring: usize, mu: f64, depth: f64| {
                ms.map_or(1.0, |m| {
                    m.sky_column_factor(&frame.water, c, ring, mu, depth)
                })
            };
            (
                frame.sky_below.column_radiance(
                    &frame.water,
                    at,
                    mu,
                    depth_m,
                    frame.sky_method,
                    Some(&factor),
                ),
                frame
                    .sky_below
                    .irradiance_at_depth(&frame.water, depth_m, frame.sky_method),
            )
        }
    };
    let cos_scatter_sun = frame.sun_refracted.dot(view_up);
    // In a mesh's shadow no direct sun enters the water near the point.
    let sun_below_open = frame.sun_irradiance_below.rgb();
    let sun_below = sun_below_open * sun_visibility;
    let b = frame.water.scattering();
    let c_prime = frame.water.qss_attenuation();
    let path_to_bottom = bottom::flat_bottom_path(depth_m, mu);
    let constant = frame
        .constant_depth
        .as_ref()
        .filter(|d| d.depth_m == depth_m);
    let sun_at_bottom = match constant {
        Some(d) => d.sun_at_bottom * occlusion.sun_visibility_bottom,
        None => Rgb(std::array::from_fn(|c| {
            occlusion.sun_visibility_bottom
                * bottom::attenuated_to_depth(
                    sun_below_open.0[c],
                    c_prime.0[c],
                    frame.mu_sun_refracted,
                    depth_m,
                )
        })),
    };
    // The relative azimuth of the refracted sun's and the view light's propagation, for the
    // multiple-scattering correction (−1: the sun behind the viewer).
    let cos_dphi = {
        let (s, v) = (frame.sun_refracted, view_up);
        let norm = (s.x * s.x + s.y * s.y).sqrt() * (v.x * v.x + v.y * v.y).sqrt();
        if norm > 1e-12 {
            ((s.x * v.x + s.y * v.y) / norm).clamp(-1.0, 1.0)
        } else {
            -1.0
        }
    };
    // The correction's tables at the frame's depth, with the view located once for every
    // channel (only for qss-ms: the lookup costs an acos).
    let at_depth = ms.and_then(|m| {
        m.at_constant_depth
            .as_ref()
            .filter(|d| d.depth_m == depth_m)
            .map(|d| {
                let sun_cell = ViewCell::new(mu, cos_dphi);
                (d, sun_cell, sun_cell.at_azimuth(0.0))
            })
    });
    let mut column = Rgb::ZERO;
    let mut from_bottom = Rgb::ZERO;
    for c in 0..3 {
        let tau = c_prime.0[c] * depth_m;
        // The multiple-scattering correction (model qss-ms): factors on the sun's column and
        // bottom terms, on the sky's bottom term, and the bottom–surface interreflection.
        let (sun_factors, sky_bottom_factor, interreflection) = match (ms, at_depth) {
            (None, _) => (Factors::NONE, 1.0, 1.0),
            (Some(_), Some((d, sun_cell, sky_cell))) => (
                d.sun[c].factors_in(sun_cell),
                d.sky[c].factors_in(sky_cell).bottom,
                match bottom_albedo {
                    None => d.interreflection.0[c],
                    Some(a) => ms.map_or(1.0, |m| m.interreflection(c, a.0[c], tau)),
                },
            ),
            (Some(m), None) => (
                m.sun[c].factors(tau, mu, cos_dphi),
                m.sky_effective[c].factors(tau, mu, 0.0).bottom,
                m.interreflection(c, albedo.0[c], tau),
            ),
        };
        let phase_sun = frame.water.phase(c).value(cos_scatter_sun);
        // The closed forms of `qss::column_radiance` and `bottom::bottom_radiance`, with their
        // depth-dependent factors from the frame's tables when the depth is the frame's.
        let (sun_column, sun_bottom, sky_bottom) = match constant {
            Some(d) => {
                let (path, attenuation) = d.at(c, mu);
                let lambert = albedo.0[c] * std::f64::consts::FRAC_1_PI * attenuation;
                (
                    b.0[c] * phase_sun * sun_below.0[c] * path,
                    lambert * sun_at_bottom.0[c],
                    lambert * sky_at_bottom.0[c],
                )
            }
            None => (
                qss::column_radiance(
                    b.0[c],
                    c_prime.0[c],
                    phase_sun,
                    sun_below.0[c],
                    frame.mu_sun_refracted,
                    mu,
                    depth_m,
                ),
                bottom::bottom_radiance(
                    albedo.0[c],
                    c_prime.0[c],
                    sun_at_bottom.0[c],
                    path_to_bottom,
                ),
                bottom::bottom_radiance(
                    albedo.0[c],
                    c_prime.0[c],
                    sky_at_bottom.0[c],
                    path_to_bottom,
                ),
            ),
        };
        column.0[c] = sun_column * sun_factors.column + sky_column.0[c];
        from_bottom.0[c] =
            (sun_bottom * sun_factors.bottom + sky_bottom * sky_bottom_factor) * interreflection;
    }
    terms.column_below = Radiance(column);
    terms.bottom_below = Radiance(from_bottom);
    // Exit through the surface: T/n² with T = 1 − R, the radiance law (E3/E4;
    // `interface::radiance_leaving_water`, with R already at hand).
    let exit = (1.0 - reflectance) / (n * n);
    terms.column_leaving = terms.column_below * exit;
    terms.bottom_leaving = terms.bottom_below * exit;
    terms
}

/// The printed equations: eq. 12 with δ·I0 (an irradiance, E5), eq. 8 with the VSF and a
/// zenith sun, eq. 9's transmittance, eqs. 14–15 without 1/π, all driven by the total
/// horizontal irradiance I_i = I_0 + I_s.
fn printed_terms(
    frame: &FrameLighting,
    view: DVec3,
    normal: DVec3,
    depth_m: f64,
    sun: SunReflection,
    bottom_albedo: Option<Rgb>,
    occlusion: Occlusion,
) -> WaterTerms {
    let n = frame.water.refractive_index();
    let albedo = bottom_albedo.unwrap_or(frame.bottom_albedo);
    let cos_i = (-view.dot(normal)).clamp(0.0, 1.0);
    let theta_i = cos_i.acos();
    let mirror = view - normal * (2.0 * view.dot(normal));
    let gamma = paper::eq11_reflectance(theta_i, n);
    // The share of the pixel (or of the sample, point-sampled) that mirrors the sun.
    let sun_in_mirror = match sun {
        SunReflection::MirrorCovered { sun_covered } if frame.sun.is_above_horizon() => {
            if occlusion.reflected_mesh.is_some() {
                0.0
            } else {
                sun_covered
            }
        }
        _ if frame.sun.disk_radiance(mirror) != Radiance::ZERO => 1.0,
        _ => 0.0,
    };
    // Eq. 11 at the sun's incidence for the pixel's mean (see `corrected_terms`).
    let gamma_sun = match sun {
        SunReflection::MirrorCovered { .. } if sun_in_mirror > 0.0 => {
            paper::eq11_reflectance(frame.sun.direction().dot(normal).clamp(0.0, 1.0).acos(), n)
        }
        _ => gamma,
    };
    let reflected_sun = Radiance(frame.sun.normal_irradiance().rgb())
        * (gamma_sun * occlusion.sun_visibility * sun_in_mirror);
    let cos_j = fresnel::refracted_cosine(cos_i, n).unwrap_or(1.0);
    let incident = (frame.sun.irradiance_on(DVec3::Z) * occlusion.sun_visibility
        + frame.sky_horizontal_irradiance)
        .rgb();
    let entry = paper::eq14_entry_transmittance(n);
    let exit = paper::eq8_exit_factor(theta_i, n);
    let a = frame.water.absorption();
    let b = frame.water.scattering();
    let mut column_below = Rgb::ZERO;
    let mut bottom_below = Rgb::ZERO;
    for c in 0..3 {
        let e_below = entry * incident.0[c];
        column_below.0[c] = e_below
            * paper::eq8_column_per_irradiance(
                a.0[c],
                b.0[c],
                frame.water.phase(c),
                cos_j,
                depth_m,
            );
        bottom_below.0[c] = e_below
            * paper::eq15_bottom_per_irradiance(albedo.0[c], a.0[c], b.0[c], cos_j, depth_m);
    }
    WaterTerms {
        reflected_sky: match occlusion.reflected_mesh {
            Some(mesh) => {
                frame.sky.radiance(mirror) * (1.0 - mesh.share) + mesh.radiance * mesh.share
            }
            None => frame.sky.radiance(mirror),
        } * gamma,
        reflected_sun,
        column_below: Radiance(column_below),
        bottom_below: Radiance(bottom_below),
        column_leaving: Radiance(column_below) * exit,
        // As printed, the bottom's "intensity" is added in air with no exit factor.
        bottom_leaving: Radiance(bottom_below),
    }
}
