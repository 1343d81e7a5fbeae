//! Diffuse sky light entering the water (physics.md §3.2).
//!
//! The paper folds the sky into a zenith source with T(0,0) (eq. 14, erratum E5), which
//! overstates its transmission (0.98 against 0.93–0.95 for diffuse light) and ignores the
//! Snell cone. Here the sky is integrated once per frame over a Gauss–Legendre grid of sky
//! directions (RINGS zenith rings × AZIMUTHS azimuths, in air): every patch enters with its
//! own Fresnel transmittance and refracted direction and acts as a collimated source.
//!
//! Two ways to use it:
//! - **exact within QSS** (`SkyLightMethod::Table`): the column term is the sum over patches
//!   of the single-source QSS column (eq. 8 corrected). Grouped by zenith ring, the depth
//!   dependence of each ring is one closed form g(μ0′_r, μ, z_d); what depends on the view
//!   direction, T_r(v) = Σ_φ p(γ) dE, is tabulated per ring over the in-water view direction
//!   (μ, azimuth from the sun) and interpolated bilinearly. For a known depth the rings
//!   collapse into one table. The bottom gets Σ_r E_r e^{−c′z_d/μ0′_r}.
//! - **effective sun** (`SkyLightMethod::EffectiveSun`, faster, approximate): all sky light
//!   travels at one path cosine μ̄ (its irradiance-weighted mean, 0.851 for a uniform sky at
//!   n = 1.34), carrying E_sky(0⁻), with the exact irradiance-weighted mean phase function.

use super::{fresnel, qss, water::WaterOptics};
use crate::numeric::quadrature::GaussLegendre;
use crate::radiometry::{Irradiance, Radiance, Rgb};
use glam::DVec3;
use std::f64::consts::PI;

/// Zenith rings (Gauss–Legendre in cosθ_air) and azimuths of the sky quadrature.
pub const RINGS: usize = 16;
pub const AZIMUTHS: usize = 32;
/// Table nodes over the in-water view cosine μ ∈ [0, 1] and the cosine of the azimuth from
/// the sun, cos Δφ ∈ [1, −1], both evenly spaced. Everything tabulated is an even function of
/// Δφ, hence a smooth function of cos Δφ, and indexing by the cosine needs no acos per pixel.
pub const VIEW_COSINE_NODES: usize = 33;
pub const AZIMUTH_NODES: usize = 33;
const TABLE_LEN: usize = VIEW_COSINE_NODES * AZIMUTH_NODES;

/// A multiplier of each sky ring's column term: (channel, ring, μ_view, depth) → factor
/// (the multiple-scattering correction; `None` is 1).
pub type RingFactor<'a> = Option<&'a (dyn Fn(usize, usize, f64, f64) -> f64 + Sync)>;

/// A multiplier of each sky patch's column term for a view at one depth:
/// (channel, ring, μ_view, cos Δφ between the patch's and the view light's propagation) →
/// factor.
pub type PatchFactor<'a> = &'a (dyn Fn(usize, usize, f64, f64) -> f64 + Sync);

/// How sky light inside the water is computed.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum SkyLightMethod {
    /// Every sky patch as its own source (exact within QSS, up to the tables).
    #[default]
    Table,
    /// One effective source at the mean path cosine μ̄.
    EffectiveSun,
}

/// One zenith ring of sky patches, refracted.
#[derive(Clone, Debug)]
struct Ring {
    /// μ0′: cosine of the refracted propagation direction with the downward vertical.
    mu_refracted: f64,
    /// Irradiance below the surface from the whole ring, per channel.
    irradiance_below: Rgb,
    /// T_r(v) = Σ_φ p(γ) dE per channel on the view table.
    phase_weighted: [Vec<f64>; 3],
    /// The ring's patches: refracted propagation direction and irradiance below, for sums
    /// that weight each patch by its own azimuth (the multiple-scattering correction).
    patches: Vec<(DVec3, Rgb)>,
}

/// The refracted sky light of one frame.
#[derive(Clone, Debug)]
pub struct RefractedSkyLight {
    rings: Vec<Ring>,
    irradiance_below: Irradiance,
    mean_cosine: Rgb,
    sun_azimuth: DVec3,
    /// p̄ = Σ p dE / Σ dE per channel on the view table (effective sun).
    mean_phase: [Vec<f64>; 3],
}

/// Where a view direction falls in the tables: two indices and two weights.
#[derive(Clone, Copy, Debug)]
pub struct TableCoordinates {
    index: usize,
    fu: f64,
    fv: f64,
}

impl TableCoordinates {
    #[inline]
    fn lookup(&self, table: &[f64]) -> f64 {
        let i = self.index;
        let lo = table[i] * (1.0 - self.fv) + table[i + 1] * self.fv;
        let hi =
            table[i + AZIMUTH_NODES] * (1.0 - self.fv) + table[i + AZIMUTH_NODES + 1] * self.fv;
        lo * (1.0 - self.fu) + hi * self.fu
    }
}

impl RefractedSkyLight {
    /// Integrates `sky` (radiance arriving from each upward direction) over the hemisphere.
    /// `sun_direction` fixes the azimuth the tables are measured from; the sky must be
    /// symmetric about the sun's vertical plane, which every CIE sky is.
    pub fn build(
        sky: &dyn Fn(DVec3) -> Radiance,
        water: &WaterOptics,
        sun_direction: DVec3,
    ) -> RefractedSkyLight {
        let n = water.refractive_index();
        let sun_azimuth = DVec3::new(sun_direction.x, sun_direction.y, 0.0)
            .try_normalize()
            .unwrap_or(DVec3::Y);
        let view_directions = view_directions(sun_azimuth);

        let d_phi = 2.0 * PI / AZIMUTHS as f64;
        let rings: Vec<Ring> = GaussLegendre::new(RINGS)
            .mapped(0.0, 1.0)
            .map(|(cos_theta, weight)| {
                let sin_theta = (1.0 - cos_theta * cos_theta).max(0.0).sqrt();
                let mu_refracted = fresnel::refracted_cosine(cos_theta, n).unwrap_or(0.0);
                let sin_refracted = sin_theta / n;
                let transmittance = fresnel::transmittance(cos_theta, n);
                let patches: Vec<(DVec3, Rgb)> = (0..AZIMUTHS)
                    .map(|k| {
                        let phi = (k as f64 + 0.5) * d_phi;
                        let (s, c) = phi.sin_cos();
                        let toward_sky = DVec3::new(sin_theta * c, sin_theta * s, cos_theta);
                        let e_below = sky(toward_sky)
                            .over_solid_angle(cos_theta, weight * d_phi)
                            .0
                            * transmittance;
                        (
                            DVec3::new(-sin_refracted * c, -sin_refracted * s, -mu_refracted),
                            e_below,
                        )
                    })
                    .collect();
                let irradiance_below = patches.iter().fold(Rgb::ZERO, |acc, p| acc + p.1);
                let phase_weighted = std::array::from_fn(|channel| {
                    if irradiance_below.0[channel] == 0.0 {
                        // A black ring (a black sky): nothing to tabulate.
                        return vec![0.0; TABLE_LEN];
                    }
                    let phase = water.phase(channel);
                    view_directions
                        .iter()
                        .map(|v| {
                            patches
                                .iter()
                                .map(|(d, e)| e.0[channel] * phase.value(d.dot(*v)))
                                .sum()
                        })
                        .collect()
                });
                Ring {
                    mu_refracted,
                    irradiance_below,
                    phase_weighted,
                    patches,
                }
            })
            .collect();

        let total = rings
            .iter()
            .fold(Rgb::ZERO, |acc, r| acc + r.irradiance_below);
        let weighted_cosine = rings.iter().fold(Rgb::ZERO, |acc, r| {
            acc + r.irradiance_below * r.mu_refracted
        });
        let mean_cosine = weighted_cosine.zip(total, |w, t| if t > 0.0 { w / t } else { 0.85 });
        let mean_phase = std::array::from_fn(|channel| {
            let phase = water.phase(channel);
            (0..TABLE_LEN)
                .map(|k| {
                    let sum: f64 = rings.iter().map(|r| r.phase_weighted[channel][k]).sum();
                    let t = total.0[channel];
                    if t > 0.0 {
                        sum / t
                    } else {
                        phase.value(-view_directions[k].z)
                    }
                })
                .collect()
        });
        RefractedSkyLight {
            rings,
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

    /// μ0′ of each zenith ring, in ring order.
    pub fn ring_cosines(&self) -> Vec<f64> {
        self.rings.iter().map(|r| r.mu_refracted).collect()
    }

    /// Where the upward in-water view direction `view_up` (unit) falls in the tables.
    #[inline]
    pub fn coordinates(&self, view_up: DVec3) -> TableCoordinates {
        let mu = view_up.z.clamp(0.0, 1.0);
        let horizontal = DVec3::new(view_up.x, view_up.y, 0.0);
        let len = horizontal.length();
        let cos_dphi = if len > 1e-12 {
            (horizontal.dot(self.sun_azimuth) / len).clamp(-1.0, 1.0)
        } else {
            1.0
        };
        let u = mu * (VIEW_COSINE_NODES - 1) as f64;
        let v = 0.5 * (1.0 - cos_dphi) * (AZIMUTH_NODES - 1) as f64;
        let i0 = (u as usize).min(VIEW_COSINE_NODES - 2);
        let j0 = (v as usize).min(AZIMUTH_NODES - 2);
        TableCoordinates {
            index: i0 * AZIMUTH_NODES + j0,
            fu: u - i0 as f64,
            fv: v - j0 as f64,
        }
    }

    /// p̄(v) per channel (effective sun).
    pub fn mean_phase(&self, at: TableCoordinates) -> Rgb {
        Rgb(std::array::from_fn(|c| at.lookup(&self.mean_phase[c])))
    }

    /// The sky's QSS column term L_u(0⁻) for the in-water view cosine `mu_view`, depth
    /// `depth_m`, by `method`; each ring's part (or the effective sun's) times `factor`.
    pub fn column_radiance(
        &self,
        water: &WaterOptics,
        at: TableCoordinates,
        mu_view: f64,
        depth_m: f64,
        method: SkyLightMethod,
        factor: RingFactor,
    ) -> Rgb {
        let b = water.scattering();
        let c_prime = water.qss_attenuation();
        let scale = |c: usize, ring: usize| factor.map_or(1.0, |f| f(c, ring, mu_view, depth_m));
        Rgb(std::array::from_fn(|c| match method {
            SkyLightMethod::EffectiveSun => {
                qss::column_radiance(
                    b.0[c],
                    c_prime.0[c],
                    at.lookup(&self.mean_phase[c]),
                    self.irradiance_below.0.0[c],
                    self.mean_cosine.0[c],
                    mu_view,
                    depth_m,
                ) * scale(c, usize::MAX)
            }
            SkyLightMethod::Table => {
                self.sum_over_rings(water, c, mu_view, depth_m, factor, |_, r| {
                    at.lookup(&r.phase_weighted[c])
                })
            }
        }))
    }

    /// Σ_r b·T_r·g_r·factor_r for channel `c`: the column is linear in b·p·E, so each ring
    /// contributes b·T_r(v)·g_r with g_r = column_radiance(1, c′, 1, 1, μ0′_r, μ, z_d);
    /// `weighted` gives T_r(v) for the view at hand.
    fn sum_over_rings(
        &self,
        water: &WaterOptics,
        c: usize,
        mu_view: f64,
        depth_m: f64,
        factor: RingFactor,
        weighted: impl Fn(usize, &Ring) -> f64,
    ) -> f64 {
        let b = water.scattering().0[c];
        let c_prime = water.qss_attenuation().0[c];
        self.rings
            .iter()
            .enumerate()
            .map(|(i, r)| {
                let g =
                    qss::column_radiance(1.0, c_prime, 1.0, 1.0, r.mu_refracted, mu_view, depth_m);
                let scale = factor.map_or(1.0, |f| f(c, i, mu_view, depth_m));
                b * weighted(i, r) * g * scale
            })
            .sum()
    }

    /// Sky irradiance reaching a bottom at `depth_m`, attenuated by c′ along each ring's
    /// refracted path (or along μ̄ for the effective sun).
    pub fn irradiance_at_depth(
        &self,
        water: &WaterOptics,
        depth_m: f64,
        method: SkyLightMethod,
    ) -> Rgb {
        let c_prime = water.qss_attenuation();
        if depth_m.is_infinite() {
            return Rgb::ZERO;
        }
        Rgb(std::array::from_fn(|c| match method {
            SkyLightMethod::EffectiveSun => {
                let mu = self.mean_cosine.0[c].max(qss::MIN_PATH_COSINE);
                self.irradiance_below.0.0[c] * (-c_prime.0[c] * depth_m / mu).exp()
            }
            SkyLightMethod::Table => self
                .rings
                .iter()
                .map(|r| {
                    let mu = r.mu_refracted.max(qss::MIN_PATH_COSINE);
                    r.irradiance_below.0[c] * (-c_prime.0[c] * depth_m / mu).exp()
                })
                .sum(),
        }))
    }

    /// The rings collapsed for one depth: a single table per channel of the sky column
    /// radiance per view direction (each ring's part times `factor`), and the bottom
    /// irradiance.
    pub fn at_depth(
        &self,
        water: &WaterOptics,
        depth_m: f64,
        factor: RingFactor,
    ) -> SkyLightAtDepth {
        let column = std::array::from_fn(|c| {
            (0..TABLE_LEN)
                .map(|k| {
                    let mu = (k / AZIMUTH_NODES) as f64 / (VIEW_COSINE_NODES - 1) as f64;
                    self.sum_over_rings(water, c, mu, depth_m, factor, |_, r| {
                        r.phase_weighted[c][k]
                    })
                })
                .collect()
        });
        SkyLightAtDepth {
            depth_m,
            column,
            bottom_irradiance: self.irradiance_at_depth(water, depth_m, SkyLightMethod::Table),
        }
    }

    /// As [`Self::at_depth`], with every sky patch's part weighted by `factor` at its own
    /// azimuth relative to the view: the multiple-scattering correction depends on that
    /// azimuth, and a ring's patches come from all of them.
    pub fn at_depth_per_patch(
        &self,
        water: &WaterOptics,
        depth_m: f64,
        factor: PatchFactor,
    ) -> SkyLightAtDepth {
        let directions = view_directions(self.sun_azimuth);
        let column = std::array::from_fn(|c| {
            let phase = water.phase(c);
            directions
                .iter()
                .map(|v| {
                    let horizontal = (v.x * v.x + v.y * v.y).sqrt();
                    self.sum_over_rings(water, c, v.z, depth_m, None, |ring, r| {
                        r.patches
                            .iter()
                            .map(|(d, e)| {
                                let norm = horizontal * (d.x * d.x + d.y * d.y).sqrt();
                                let cos_dphi = if norm > 1e-12 {
                                    ((d.x * v.x + d.y * v.y) / norm).clamp(-1.0, 1.0)
                                } else {
                                    -1.0
                                };
                                e.0[c] * phase.value(d.dot(*v)) * factor(c, ring, v.z, cos_dphi)
                            })
                            .sum()
                    })
                })
                .collect()
        });
        SkyLightAtDepth {
            depth_m,
            column,
            bottom_irradiance: self.irradiance_at_depth(water, depth_m, SkyLightMethod::Table),
        }
    }
}

/// The tables' view directions (upward, unit), in table order, for the sun's azimuth.
fn view_directions(sun_azimuth: DVec3) -> Vec<DVec3> {
    let across = DVec3::new(-sun_azimuth.y, sun_azimuth.x, 0.0);
    (0..TABLE_LEN)
        .map(|k| {
            let mu = (k / AZIMUTH_NODES) as f64 / (VIEW_COSINE_NODES - 1) as f64;
            let cos_dphi = 1.0 - 2.0 * (k % AZIMUTH_NODES) as f64 / (AZIMUTH_NODES - 1) as f64;
            let sin_dphi = (1.0 - cos_dphi * cos_dphi).max(0.0).sqrt();
            let sin_v = (1.0 - mu * mu).max(0.0).sqrt();
            (sun_azimuth * cos_dphi + across * sin_dphi) * sin_v + DVec3::Z * mu
        })
        .collect()
}

/// The exact sky terms for one fixed depth, collapsed into one table (the frame's constant
/// depth): one bilinear lookup per channel instead of a sum over rings.
#[derive(Clone, Debug)]
pub struct SkyLightAtDepth {
    pub depth_m: f64,
    column: [Vec<f64>; 3],
    pub bottom_irradiance: Rgb,
}

impl SkyLightAtDepth {
    #[inline]
    pub fn column_radiance(&self, at: TableCoordinates) -> Rgb {
        Rgb(std::array::from_fn(|c| at.lookup(&self.column[c])))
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
        let at = light.coordinates(DVec3::new(0.2, 0.1, 0.97).normalize());
        let p = light.mean_phase(at);
        assert!((p.0[0] - 1.0 / (4.0 * PI)).abs() < 1e-12);
    }

    /// The exact QSS sky column by brute force: every patch of a finer grid as its own sun.
    fn brute_force_column(
        sky: &dyn Fn(DVec3) -> Radiance,
        water: &WaterOptics,
        view_up: DVec3,
        depth: f64,
    ) -> Rgb {
        let n = water.refractive_index();
        let rule = GaussLegendre::new(48);
        let azimuths = 96;
        let d_phi = 2.0 * PI / azimuths as f64;
        let mut total = Rgb::ZERO;
        for (ct, w) in rule.mapped(0.0, 1.0) {
            let st = (1.0 - ct * ct).sqrt();
            let mu0 = fresnel::refracted_cosine(ct, n).unwrap();
            for k in 0..azimuths {
                let phi = (k as f64 + 0.5) * d_phi;
                let toward = DVec3::new(st * phi.cos(), st * phi.sin(), ct);
                let e =
                    sky(toward).over_solid_angle(ct, w * d_phi).0 * fresnel::transmittance(ct, n);
                let d = DVec3::new(-st / n * phi.cos(), -st / n * phi.sin(), -mu0);
                total = total
                    + Rgb(std::array::from_fn(|c| {
                        qss::column_radiance(
                            water.scattering().0[c],
                            water.qss_attenuation().0[c],
                            water.phase(c).value(d.dot(view_up)),
                            e.0[c],
                            mu0,
                            view_up.z,
                            depth,
                        )
                    }));
            }
        }
        total
    }

    #[test]
    fn the_table_method_is_the_exact_qss_sum_over_the_sky() {
        let sun = DVec3::new(0.5, 0.3, 0.81).normalize();
        let sky = crate::sky::Sky::from_horizontal_illuminance(
            crate::sky::cie::CieDistribution::Clear,
            15_000.0,
            crate::sky::colour::SkyColour::new(20_000.0, 8_000.0),
            sun,
        );
        let radiance = |d: DVec3| sky.radiance(d);
        let water = WaterOptics::new(
            1.333,
            Rgb::new(0.38, 0.074, 0.037),
            Rgb::new(0.034, 0.035, 0.037),
            0.87,
            0.45,
        )
        .unwrap();
        let light = RefractedSkyLight::build(&radiance, &water, sun);
        for (view, depth) in [
            (DVec3::new(0.0, 0.0, 1.0), 8.0),
            (DVec3::new(0.4, -0.2, 0.89), 1.0),
            (DVec3::new(-0.6, 0.1, 0.79), f64::INFINITY),
            (DVec3::new(0.1, 0.7, 0.70), 3.0),
        ] {
            let view = view.normalize();
            let at = light.coordinates(view);
            let exact = brute_force_column(&radiance, &water, view, depth);
            let table =
                light.column_radiance(&water, at, view.z, depth, SkyLightMethod::Table, None);
            let collapsed = light.at_depth(&water, depth, None).column_radiance(at);
            for c in 0..3 {
                let rel = |x: f64| (x / exact.0[c] - 1.0).abs();
                assert!(
                    rel(table.0[c]) < 5e-3,
                    "{view} {depth} m ch{c}: table {} exact {}",
                    table.0[c],
                    exact.0[c]
                );
                assert!(rel(collapsed.0[c]) < 5e-3, "collapsed");
            }
        }
    }
}
