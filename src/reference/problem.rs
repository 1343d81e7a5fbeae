//! The plane-parallel slab problem that the reference solver answers (physics.md §8.1): one
//! channel of homogeneous water of depth H over a Lambertian bottom, lit by one collimated beam
//! just below a flat surface, seen from a list of upward in-water directions.
//!
//! Frame: x and y horizontal, z up, as in physics.md §3.1. Directions are directions of
//! propagation: the refracted beam travels along d_s = (sinθ0′ cosφ0, sinθ0′ sinφ0, −μ0′) and
//! the light reaching a viewer along d_v = (sinθ_v cosφ_v, sinθ_v sinφ_v, +μ_v). Both azimuths
//! are measured in the same frame, so only φ_v − φ0 matters.

use super::ReferenceError;
use crate::optics::phase::PhaseFunction;
use glam::DVec3;

/// Below this absorption an infinitely deep slab is rejected (physics.md §1.6): with
/// ω0 → 1 the random walk in a half-space returns to the surface only after a heavy-tailed,
/// effectively unbounded number of collisions.
pub const MIN_DEEP_ABSORPTION: f64 = 1e-6;

/// The water surface at z = 0.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Surface {
    /// A flat air–water interface: upward photons are reflected back with the exact Fresnel
    /// reflectance water → air at their cosine, and totally for angles past the critical angle.
    Fresnel { refractive_index: f64 },
    /// No interface (index-matched): every upward photon leaves. This is the boundary
    /// condition of the Chandrasekhar half-space problem (physics.md §8.2).
    IndexMatched,
}

/// The refracted (in-water) direction of the collimated source just below the surface.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BeamDirection {
    /// μ0′: cosine of the beam with the *downward* vertical, in (0, 1].
    pub mu: f64,
    /// φ0, in radians.
    pub azimuth_rad: f64,
}

impl BeamDirection {
    /// A beam travelling straight down (zenith sun).
    pub fn vertical() -> BeamDirection {
        BeamDirection {
            mu: 1.0,
            azimuth_rad: 0.0,
        }
    }

    /// From the in-water zenith angle θ0′ and azimuth φ0, in degrees.
    pub fn from_degrees(zenith_deg: f64, azimuth_deg: f64) -> BeamDirection {
        BeamDirection {
            mu: zenith_deg.to_radians().cos(),
            azimuth_rad: azimuth_deg.to_radians(),
        }
    }

    /// The unit direction of propagation, d_s (z up, so its z component is −μ0′).
    pub fn propagation(&self) -> DVec3 {
        let (sin_phi, cos_phi) = self.azimuth_rad.sin_cos();
        let sin_theta = (1.0 - self.mu * self.mu).max(0.0).sqrt();
        DVec3::new(sin_theta * cos_phi, sin_theta * sin_phi, -self.mu)
    }
}

/// An upward in-water direction in which the upwelling radiance L_u(0⁻) is estimated.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ViewDirection {
    /// μ_v: cosine with the *upward* vertical, in (0, 1].
    pub mu: f64,
    /// φ_v in radians, in the frame of the beam's azimuth.
    pub azimuth_rad: f64,
}

impl ViewDirection {
    /// Looking straight down from above: light travelling straight up.
    pub fn nadir() -> ViewDirection {
        ViewDirection {
            mu: 1.0,
            azimuth_rad: 0.0,
        }
    }

    /// From the in-water zenith angle θ_v and azimuth φ_v of the upward light, in degrees.
    pub fn from_degrees(zenith_deg: f64, azimuth_deg: f64) -> ViewDirection {
        ViewDirection {
            mu: zenith_deg.to_radians().cos(),
            azimuth_rad: azimuth_deg.to_radians(),
        }
    }

    /// The unit direction of propagation of the light that reaches the viewer, d_v.
    pub fn propagation(&self) -> DVec3 {
        let (sin_phi, cos_phi) = self.azimuth_rad.sin_cos();
        let sin_theta = (1.0 - self.mu * self.mu).max(0.0).sqrt();
        DVec3::new(sin_theta * cos_phi, sin_theta * sin_phi, self.mu)
    }
}

/// One channel of the slab problem of physics.md §8.1. Plain data: build it with a struct
/// literal, and [`crate::reference::solve`] validates it.
#[derive(Clone, Debug, PartialEq)]
pub struct SlabProblem {
    /// a [m⁻¹].
    pub absorption: f64,
    /// b [m⁻¹].
    pub scattering: f64,
    /// The normalised phase function p = β/b [sr⁻¹].
    pub phase: PhaseFunction,
    /// H in metres, ≥ 0, or `f64::INFINITY`.
    pub depth_m: f64,
    /// R_b of the Lambertian bottom, in [0, 1]. Ignored for infinite depth.
    pub bottom_albedo: f64,
    pub surface: Surface,
    pub source: BeamDirection,
    /// Directions of the upwelling radiance estimates; may be empty when only R(0⁻) is wanted.
    pub views: Vec<ViewDirection>,
    /// Stop every photon at its first interaction, so that only single scattering (and the
    /// once-reflected direct beam) contributes: the solution then is the exact
    /// single-scattering integral of physics.md §1.4/§3.1 with full c, up to noise.
    pub first_order_only: bool,
}

impl SlabProblem {
    /// c = a + b [m⁻¹].
    pub fn attenuation(&self) -> f64 {
        self.absorption + self.scattering
    }

    /// Checks every quantity; the solver relies on these ranges.
    pub fn validate(&self) -> Result<(), ReferenceError> {
        finite_non_negative("absorption a", self.absorption)?;
        finite_non_negative("scattering b", self.scattering)?;
        // H may be +∞ (semi-infinite water), but not NaN or negative.
        if self.depth_m.is_nan() {
            return Err(ReferenceError::NotFinite {
                quantity: "depth H",
            });
        }
        if self.depth_m < 0.0 {
            return Err(ReferenceError::Negative {
                quantity: "depth H",
                value: self.depth_m,
            });
        }
        if self.depth_m.is_infinite() && self.absorption < MIN_DEEP_ABSORPTION {
            return Err(ReferenceError::DeepWaterNeedsAbsorption {
                absorption: self.absorption,
                minimum: MIN_DEEP_ABSORPTION,
            });
        }
        if !(0.0..=1.0).contains(&self.bottom_albedo) {
            return Err(ReferenceError::AlbedoOutOfRange {
                value: self.bottom_albedo,
            });
        }
        if let Surface::Fresnel { refractive_index } = self.surface
            && !(refractive_index.is_finite() && refractive_index > 0.0)
        {
            return Err(ReferenceError::RefractiveIndex {
                value: refractive_index,
            });
        }
        if !is_cosine(self.source.mu) {
            return Err(ReferenceError::CosineOutOfRange {
                quantity: "source μ0′",
                value: self.source.mu,
            });
        }
        if !self.source.azimuth_rad.is_finite() {
            return Err(ReferenceError::NotFinite {
                quantity: "source azimuth φ0",
            });
        }
        for (index, view) in self.views.iter().enumerate() {
            if !is_cosine(view.mu) {
                return Err(ReferenceError::ViewCosineOutOfRange {
                    index,
                    value: view.mu,
                });
            }
            if !view.azimuth_rad.is_finite() {
                return Err(ReferenceError::ViewAzimuthNotFinite { index });
            }
        }
        Ok(())
    }
}

fn finite_non_negative(quantity: &'static str, value: f64) -> Result<(), ReferenceError> {
    if !value.is_finite() {
        return Err(ReferenceError::NotFinite { quantity });
    }
    if value < 0.0 {
        return Err(ReferenceError::Negative { quantity, value });
    }
    Ok(())
}

/// μ ∈ (0, 1]: a grazing direction (μ = 0) has no finite local estimate.
fn is_cosine(mu: f64) -> bool {
    mu > 0.0 && mu <= 1.0
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn directions_follow_the_physics_md_frame() {
        let beam = BeamDirection::from_degrees(30.0, 0.0).propagation();
        assert!((beam.z + 30f64.to_radians().cos()).abs() < 1e-15);
        assert!((beam.x - 0.5).abs() < 1e-15 && beam.y.abs() < 1e-15);
        let view = ViewDirection::from_degrees(40.0, 90.0).propagation();
        assert!((view.length() - 1.0).abs() < 1e-15);
        assert!(view.x.abs() < 1e-15 && view.y > 0.0 && view.z > 0.0);
        // Zenith sun, nadir view: γ = π.
        let cos_gamma = BeamDirection::vertical()
            .propagation()
            .dot(ViewDirection::nadir().propagation());
        assert_eq!(cos_gamma, -1.0);
    }
}
