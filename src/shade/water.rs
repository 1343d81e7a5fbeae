//! The radiance leaving a water sample toward the camera: paper eq. 10, I = I_r + I_w, with
//! the corrections of physics.md applied term by term.

use super::frame::FrameLighting;
use crate::optics::{bottom, fresnel, interface, qss};
use crate::radiometry::{Radiance, Rgb};
use glam::DVec3;

/// `view` is the unit direction from the camera to the surface point, `normal` the unit
/// surface normal (up), `depth_m` the water depth below the point.
#[inline]
pub fn water_radiance(frame: &FrameLighting, view: DVec3, normal: DVec3, depth_m: f64) -> Radiance {
    let n = frame.water.refractive_index();
    let cos_incident = (-view.dot(normal)).clamp(0.0, 1.0);

    // I_r, eq. 12 corrected (E5): Fresnel-weighted sky radiance along the mirror direction,
    // plus the sun as a disk of radiance E⊥/Ω instead of δ(θi)·I0.
    let reflected_direction = view - normal * (2.0 * view.dot(normal));
    let reflectance = fresnel::reflectance(cos_incident, n);
    let reflected = frame.environment(reflected_direction) * reflectance;

    // The refracted view ray inside the water (Snell), reversed: the direction light travels
    // toward the camera, and μ its cosine with the upward vertical (the layer's axis).
    let eta = 1.0 / n;
    let Some(cos_transmitted) = fresnel::refracted_cosine(cos_incident, n) else {
        return reflected;
    };
    let refracted = view * eta + normal * (eta * cos_incident - cos_transmitted);
    let view_up = -refracted;
    let mu = view_up.z.max(0.0);

    // I_w = I'_Q + I_PQ (eq. 13): QSS column from sun and sky (eq. 8 corrected, E2/E3) and
    // the Lambertian bottom (eqs. 14–15 corrected, E4), both below the surface.
    let cos_scatter_sun = frame.sun_refracted.dot(view_up);
    let sky_phase = frame.sky_below.mean_phase(view_up);
    let sun_below = frame.sun_irradiance_below.rgb();
    let sky_below = frame.sky_below.irradiance_below().rgb();
    let mu_sky = frame.sky_below.mean_cosine();
    let b = frame.water.scattering();
    let c_prime = frame.water.qss_attenuation();
    let path_to_bottom = bottom::flat_bottom_path(depth_m, mu);
    let below = Rgb(std::array::from_fn(|c| {
        let phase_sun = frame.water.phase(c).value(cos_scatter_sun);
        let column_sun = qss::column_radiance(
            b.0[c],
            c_prime.0[c],
            phase_sun,
            sun_below.0[c],
            frame.mu_sun_refracted,
            mu,
            depth_m,
        );
        let column_sky = qss::column_radiance(
            b.0[c],
            c_prime.0[c],
            sky_phase.0[c],
            sky_below.0[c],
            mu_sky.0[c],
            mu,
            depth_m,
        );
        let bottom = bottom::bottom_radiance(
            frame.bottom_albedo.0[c],
            c_prime.0[c],
            sun_below.0[c],
            frame.mu_sun_refracted,
            sky_below.0[c],
            mu_sky.0[c],
            depth_m,
            path_to_bottom,
        );
        column_sun + column_sky + bottom
    }));

    // Exit through the surface: T/n² (the radiance law), erratum E3/E4.
    reflected + interface::radiance_leaving_water(Radiance(below), cos_incident, n)
}
