//! The light the water sends up: what lights the underside of a deck or a pier, which faces
//! the water and sees no sky (issue #18 item 3; docs/reflections.md).
//!
//! A surface of unit normal n above the water sees the sky over its upper view factor
//! (1 + n_z)/2 (`shade::surface`) and the water over the lower one, (1 − n_z)/2. The water
//! sends up two kinds of light:
//!
//! - **Diffuse**: the sky reflected by the surface (Fresnel's R(θ) × the sky's radiance along
//!   the mirror direction) and the light from inside the water leaving it (I_w of eq. 10,
//!   column and bottom), both as the renderer shades open flat water. Their irradiance on a
//!   horizontal plane facing down just above the water,
//!
//!   E_u = ∫ L_u(μ, φ) μ dμ dφ over the lower hemisphere,
//!
//!   is taken once per frame by a Gauss–Legendre rule in μ and the trapezoid rule in φ
//!   ([`UPWARD_NODES_MU`] × [`UPWARD_NODES_PHI`] views of the water), and spread over the
//!   lower view factor as the sky's is over the upper one: E = E_u (1 − n_z)/2.
//! - **The sun's mirror image**: a beam of irradiance R(μ₀) E⊥ on a plane normal to it,
//!   arriving from the sun's mirror direction (s_x, s_y, −s_z), so a plane of normal n gets
//!   R(μ₀) E⊥ max(0, −n·u) with u = (−s_x, −s_y, s_z) the beam's direction of travel. It is
//!   a beam, not spread: a deck's underside is lit by it only where the water point it comes
//!   from is in the sun (the caller's shadow test at [`WaterUpwardLight::sun_source`]).
//!
//! Limits: the water is taken as open and flat where it sends the light up (the waves'
//! spreading of the sun's image into glitter and the deck's own shadow on the diffuse part
//! are not modelled; the sun's image is shadowed); with a bathymetry (no single depth) the
//! water is taken as infinitely deep here; land under a surface is taken for water.

use super::frame::FrameLighting;
use super::water::water_terms;
use crate::numeric::quadrature::GaussLegendre;
use crate::optics::fresnel;
use crate::radiometry::{Irradiance, Radiance, Rgb};
use glam::DVec3;

/// Gauss–Legendre nodes in μ = cos θ over (0, 1] of the upward diffuse irradiance.
pub const UPWARD_NODES_MU: usize = 8;
/// Azimuths (evenly spaced, the trapezoid rule: exact for the low harmonics a sky and a
/// phase function have in φ) of the upward diffuse irradiance.
pub const UPWARD_NODES_PHI: usize = 16;

/// What the water sends up, per frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WaterUpwardLight {
    /// E_u: the diffuse upward irradiance on a horizontal plane facing down, just above the
    /// water (sky reflected and water-leaving light).
    pub diffuse: Irradiance,
    /// R(μ₀) E⊥: the sun's mirror image's beam irradiance on a plane normal to it (zero with
    /// the sun below the horizon).
    pub sun_beam: Irradiance,
    /// u: the unit direction the sun's mirror image travels (up, away from the sun).
    pub sun_travel: DVec3,
}

impl WaterUpwardLight {
    /// The water's upward light for `frame`, its flat open water at the frame's one bottom
    /// depth (infinitely deep without one).
    pub fn of(frame: &FrameLighting) -> WaterUpwardLight {
        let depth_m = frame
            .constant_depth
            .as_ref()
            .map_or(f64::INFINITY, |d| d.depth_m);
        let rule = GaussLegendre::new(UPWARD_NODES_MU);
        let d_phi = std::f64::consts::TAU / UPWARD_NODES_PHI as f64;
        let mut diffuse = Rgb::ZERO;
        for (mu, weight) in rule.mapped(0.0, 1.0) {
            let sin = (1.0 - mu * mu).max(0.0).sqrt();
            for k in 0..UPWARD_NODES_PHI {
                let phi = (k as f64 + 0.5) * d_phi;
                // The view toward the water: down at μ, so the light it sees travels up.
                let view = DVec3::new(sin * phi.cos(), sin * phi.sin(), -mu);
                let terms = water_terms(frame, view, DVec3::Z, depth_m);
                // The sun's mirror disk is the beam below, not part of the diffuse light.
                let up = terms.reflected_sky + terms.water_leaving();
                let up = if up.rgb().is_finite() {
                    up
                } else {
                    Radiance::ZERO
                };
                diffuse = diffuse + up.over_solid_angle(mu, weight * d_phi).rgb();
            }
        }
        let s = frame.sun.direction();
        let sun_beam = if frame.sun.is_above_horizon() {
            frame.sun.normal_irradiance()
                * fresnel::reflectance(s.z, frame.water.refractive_index())
        } else {
            Irradiance::ZERO
        };
        WaterUpwardLight {
            diffuse: Irradiance(diffuse.map(|v| v.max(0.0))),
            sun_beam,
            sun_travel: DVec3::new(-s.x, -s.y, s.z),
        }
    }

    /// The irradiance from the water on a plane of unit normal `normal`: the diffuse part
    /// over the lower view factor, and the sun's image × `sun_visibility` (the share of the
    /// sun at the water point it comes from).
    pub fn irradiance_on(&self, normal: DVec3, sun_visibility: f64) -> Irradiance {
        let lower = 0.5 * (1.0 - normal.z.clamp(-1.0, 1.0));
        let beam = (-normal.dot(self.sun_travel)).max(0.0) * sun_visibility;
        self.diffuse * lower + self.sun_beam * beam
    }

    /// The water point, `level` high (same coordinates as `point`), that sends the sun's
    /// image to `point`: back along the beam to the water. `None` with no beam, or for a
    /// point at or below the water.
    pub fn sun_source(&self, point: DVec3, level: f64) -> Option<DVec3> {
        let height = point.z - level;
        if self.sun_beam == Irradiance::ZERO || height <= 0.0 || self.sun_travel.z <= 0.0 {
            return None;
        }
        Some(point - self.sun_travel * (height / self.sun_travel.z))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::parse_scene;

    fn frame() -> FrameLighting {
        let text = "[camera]\nposition_m = [0.0, 0.0, 2.0]\nlook_at_m = [0.0, 10.0, 0.0]\n\
                    [sun]\nzenith_deg = 60.0\nazimuth_deg = 180.0\n\
                    direct_normal_illuminance_lux = 80000.0\n\
                    [sky]\nmodel = \"cie-clear\"\nhorizontal_illuminance_lux = 15000.0\n\
                    [water]\npreset = \"kaneda-fine-day\"\n[bottom]\ndepth_m = 5.0\n";
        let scene = parse_scene(text, std::path::Path::new("upward.toml")).unwrap();
        FrameLighting::new(&scene)
    }

    /// The diffuse upward irradiance lies between the sky reflected alone (at least the
    /// Fresnel reflectance at normal incidence, 2 %, of the sky's irradiance: R ≥ R(0) at
    /// every angle) and the whole downwelling light (energy: the water cannot send up more
    /// than falls on it).
    #[test]
    fn the_upward_irradiance_lies_between_the_reflected_sky_and_the_downwelling_light() {
        let f = frame();
        let up = WaterUpwardLight::of(&f);
        let r0 = fresnel::reflectance(1.0, f.water.refractive_index());
        let sky = f.sky_horizontal_irradiance.rgb();
        let all = f.irradiance_above().rgb();
        for c in 0..3 {
            let e = up.diffuse.rgb().0[c];
            assert!(e >= r0 * sky.0[c], "channel {c}: {e} < {}", r0 * sky.0[c]);
            assert!(e <= all.0[c], "channel {c}: {e} > {}", all.0[c]);
        }
    }

    /// A deck's underside (normal down) gets the whole diffuse part; a roof (normal up)
    /// none of it; the sun's image only where the face turns to it.
    #[test]
    fn the_view_factor_and_the_suns_image() {
        let f = frame();
        let up = WaterUpwardLight::of(&f);
        assert_eq!(up.irradiance_on(DVec3::NEG_Z, 0.0), up.diffuse);
        assert_eq!(up.irradiance_on(DVec3::Z, 1.0), Irradiance::ZERO);
        let lit = up.irradiance_on(DVec3::NEG_Z, 1.0);
        let expected = up.diffuse + up.sun_beam * up.sun_travel.z;
        assert!((lit.rgb().0[1] - expected.rgb().0[1]).abs() <= 1e-9 * expected.rgb().0[1]);
        let source = up.sun_source(DVec3::new(0.0, 0.0, 2.0), 0.0).unwrap();
        assert!(source.z.abs() < 1e-12);
        // Toward the sun (south, −y) from the point.
        assert!(source.y < 0.0);
    }
}
