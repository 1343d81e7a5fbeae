//! Diffuse sky light entering the water, by the effective-sun approximation of physics.md §3.2.
//!
//! The paper folds the sky into a zenith source with T(0,0) (eq. 14, erratum E5), which
//! overstates its transmission (0.98 against 0.93–0.95 for diffuse light) and ignores the
//! Snell cone. Here the sky is integrated once per frame over a Gauss–Legendre grid of sky
//! directions: each patch enters with its own Fresnel transmittance and refracted direction.
//! What the column and bottom terms then see is
//! - E_sky(0⁻) = ∫ T(θ) L_sky cosθ dω, the exact refracted sky irradiance;
//! - p̄(d_v), the phase function averaged over the refracted sky weighted by irradiance,
//!   exact for each view direction and tabulated over (μ_view, azimuth from the sun);
//! - one effective path cosine μ̄ (the irradiance-weighted mean cosine of the refracted sky
//!   light, 0.851 for a uniform sky) for the attenuation. This is the approximation: the
//!   exact QSS sky term would attenuate each patch along its own 1/μ0'.

use super::{fresnel, water::WaterOptics};
use crate::numeric::quadrature::GaussLegendre;
use crate::radiometry::{Irradiance, Radiance, Rgb};
use glam::DVec3;
use std::f64::consts::PI;

const VIEW_COSINE_NODES: usize = 33;
const AZIMUTH_NODES: usize = 33;
const SKY_ZENITH_NODES: usize = 16;
const SKY_AZIMUTH_NODES: usize = 32;

/// The refracted sky light of one frame, for the effective-sun approximation.
#[derive(Clone, Debug)]
pub struct RefractedSkyLight {
    irradiance_below: Irradiance,
    mean_cosine: Rgb,
    sun_azimuth: DVec3,
    /// p̄ per channel on a VIEW_COSINE_NODES × AZIMUTH_NODES grid over μ ∈ [0, 1] and
    /// |Δφ| ∈ [0, π] from the sun's azimuth.
    mean_phase: [Vec<f64>; 3],
}

impl RefractedSkyLight {
    /// Integrates `sky` (radiance arriving from each upward direction) over the hemisphere.
    /// `sun_direction` fixes the azimuth the table is measured from; the sky must be
    /// symmetric about the sun's vertical plane, which every CIE sky is.
    pub fn build(
        sky: &dyn Fn(DVec3) -> Radiance,
        water: &WaterOptics,
        sun_direction: DVec3,
    ) -> RefractedSkyLight {
        let n = water.refractive_index();
        let rule = GaussLegendre::new(SKY_ZENITH_NODES);
        let d_phi = 2.0 * PI / SKY_AZIMUTH_NODES as f64;
        // (refracted propagation direction, irradiance below on the horizontal plane)
        let mut patches: Vec<(DVec3, Rgb)> =
            Vec::with_capacity(SKY_ZENITH_NODES * SKY_AZIMUTH_NODES);
        for (cos_theta, weight) in rule.mapped(0.0, 1.0) {
            let sin_theta = (1.0 - cos_theta * cos_theta).max(0.0).sqrt();
            let cos_refracted = fresnel::refracted_cosine(cos_theta, n).unwrap_or(0.0);
            let sin_refracted = sin_theta / n;
            let transmittance = fresnel::transmittance(cos_theta, n);
            for k in 0..SKY_AZIMUTH_NODES {
                let phi = (k as f64 + 0.5) * d_phi;
                let toward_sky =
                    DVec3::new(sin_theta * phi.cos(), sin_theta * phi.sin(), cos_theta);
                let radiance = sky(toward_sky);
                let e_below =
                    radiance.over_solid_angle(cos_theta, weight * d_phi).0 * transmittance;
                let propagation = DVec3::new(
                    -sin_refracted * phi.cos(),
                    -sin_refracted * phi.sin(),
                    -cos_refracted,
                );
                patches.push((propagation, e_below));
            }
        }
        let total = patches.iter().fold(Rgb::ZERO, |acc, p| acc + p.1);
        let weighted_cosine = patches
            .iter()
            .fold(Rgb::ZERO, |acc, (d, e)| acc + *e * (-d.z));
        let mean_cosine = weighted_cosine.zip(total, |w, t| if t > 0.0 { w / t } else { 0.85 });

        let sun_azimuth = DVec3::new(sun_direction.x, sun_direction.y, 0.0)
            .try_normalize()
            .unwrap_or(DVec3::Y);
        let across = DVec3::new(-sun_azimuth.y, sun_azimuth.x, 0.0);
        let mean_phase = std::array::from_fn(|channel| {
            let phase = water.phase(channel);
            let mut table = Vec::with_capacity(VIEW_COSINE_NODES * AZIMUTH_NODES);
            for i in 0..VIEW_COSINE_NODES {
                let mu = i as f64 / (VIEW_COSINE_NODES - 1) as f64;
                let sin_v = (1.0 - mu * mu).max(0.0).sqrt();
                for j in 0..AZIMUTH_NODES {
                    let dphi = PI * j as f64 / (AZIMUTH_NODES - 1) as f64;
                    let horizontal = sun_azimuth * dphi.cos() + across * dphi.sin();
                    let view_up = horizontal * sin_v + DVec3::Z * mu;
                    let (sum, weight) = patches.iter().fold((0.0, 0.0), |(s, w), (d, e)| {
                        let e = e.0[channel];
                        (s + e * phase.value(d.dot(view_up)), w + e)
                    });
                    table.push(if weight > 0.0 {
                        sum / weight
                    } else {
                        phase.value(-mu)
                    });
                }
            }
            table
        });
        RefractedSkyLight {
            irradiance_below: Irradiance(total),
            mean_cosine,
            sun_azimuth,
            mean_phase,
        }
    }

    /// E_sky(0⁻) on the horizontal plane just below the surface.
    pub fn irradiance_below(&self) -> Irradiance {
        self.irradiance_below
    }

    /// μ̄ per channel: the effective path cosine of refracted sky light.
    pub fn mean_cosine(&self) -> Rgb {
        self.mean_cosine
    }

    /// p̄ for the upward in-water view direction `view_up` (unit), per channel, by bilinear
    /// interpolation in the table.
    pub fn mean_phase(&self, view_up: DVec3) -> Rgb {
        let mu = view_up.z.clamp(0.0, 1.0);
        let horizontal = DVec3::new(view_up.x, view_up.y, 0.0);
        let len = horizontal.length();
        let cos_dphi = if len > 1e-12 {
            (horizontal.dot(self.sun_azimuth) / len).clamp(-1.0, 1.0)
        } else {
            1.0
        };
        let u = mu * (VIEW_COSINE_NODES - 1) as f64;
        let v = cos_dphi.acos() / PI * (AZIMUTH_NODES - 1) as f64;
        let i0 = (u.floor() as usize).min(VIEW_COSINE_NODES - 2);
        let j0 = (v.floor() as usize).min(AZIMUTH_NODES - 2);
        let fu = u - i0 as f64;
        let fv = v - j0 as f64;
        Rgb(std::array::from_fn(|c| {
            let t = &self.mean_phase[c];
            let at = |i: usize, j: usize| t[i * AZIMUTH_NODES + j];
            let lo = at(i0, j0) * (1.0 - fv) + at(i0, j0 + 1) * fv;
            let hi = at(i0 + 1, j0) * (1.0 - fv) + at(i0 + 1, j0 + 1) * fv;
            lo * (1.0 - fu) + hi * fu
        }))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn uniform_sky(_: DVec3) -> Radiance {
        Radiance(Rgb::splat(1000.0))
    }

    #[test]
    fn uniform_sky_matches_the_known_diffuse_integrals() {
        // physics.md §1.3 (n = 1.34): the transmittance of uniform sky radiance is 0.932 and
        // the irradiance-weighted mean cosine of the refracted light 0.851. For n = 1.333 the
        // transmittance is 1 − 0.0664 (the diffuse reflectance from air).
        for (n, transmittance, mean_cosine) in [(1.34, 0.9325, 0.8507), (1.333, 0.9336, 0.8489)] {
            let water = WaterOptics::new(n, Rgb::splat(0.1), Rgb::splat(0.1), 0.87, 0.45).unwrap();
            let sun = DVec3::new(0.3, 0.2, 0.9).normalize();
            let light = RefractedSkyLight::build(&uniform_sky, &water, sun);
            let t = light.irradiance_below().0.0[0] / (1000.0 * PI);
            assert!(
                (t - transmittance).abs() < 2e-4,
                "n = {n}: diffuse transmittance {t}"
            );
            let mu = light.mean_cosine().0[1];
            assert!((mu - mean_cosine).abs() < 2e-4, "n = {n}: mean cosine {mu}");
        }
    }

    #[test]
    fn isotropic_phase_averages_to_itself() {
        let water = WaterOptics::new(1.333, Rgb::splat(0.1), Rgb::splat(0.1), 0.0, 0.0).unwrap();
        let light = RefractedSkyLight::build(&uniform_sky, &water, DVec3::Z);
        let p = light.mean_phase(DVec3::new(0.2, 0.1, 0.97).normalize());
        assert!((p.0[0] - 1.0 / (4.0 * PI)).abs() < 1e-12);
    }
}
