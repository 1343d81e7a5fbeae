//! The water surface's height and slope as functions of (x, y, t): Stokes wave components
//! (paper eqs. 16–17, corrected), the dispersion relation, wind seas from the
//! Pierson–Moskowitz and JONSWAP spectra with directional spreading (`spectrum`), the split
//! of each pixel's slopes between the resolved normal and the glint BRDF (`footprint`,
//! `filter_bank`), and the near field's large waves baked into a β2-spline height grid per
//! frame (`spline`, `near_field`), read through `frame_waves`. Pure functions of position and
//! time; nothing here knows about light. docs/waves.md has the equations and conventions.

pub mod dispersion;
pub mod filter_bank;
pub mod footprint;
pub mod frame_waves;
pub mod near_field;
pub mod slope_density;
pub mod spectrum;
pub mod spline;
pub mod stokes;

use glam::{DVec2, DVec3};
use stokes::StokesWave;

/// A sum of Stokes components.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct WaveField {
    pub components: Vec<StokesWave>,
}

impl WaveField {
    /// Elevation above the mean water level [m].
    pub fn height(&self, position: DVec2, time_s: f64) -> f64 {
        self.components
            .iter()
            .map(|w| w.height(position, time_s))
            .sum()
    }

    /// ∇η, analytic.
    pub fn gradient(&self, position: DVec2, time_s: f64) -> DVec2 {
        self.components
            .iter()
            .map(|w| w.gradient(position, time_s))
            .sum()
    }

    /// The unit surface normal (−∂η/∂x, −∂η/∂y, 1)/‖·‖.
    pub fn normal(&self, position: DVec2, time_s: f64) -> DVec3 {
        let g = self.gradient(position, time_s);
        DVec3::new(-g.x, -g.y, 1.0).normalize()
    }
}

#[cfg(test)]
mod tests {
    use super::stokes::{StokesWave, StokesWaveSpec};
    use super::*;

    #[test]
    fn components_add_and_the_normal_tilts_against_the_slope() {
        let wave = |direction_deg, wavelength_m| {
            StokesWave::new(
                &StokesWaveSpec {
                    amplitude_m: 0.1,
                    wavelength_m,
                    direction_deg,
                    phase_deg: 10.0,
                    order: 3,
                },
                f64::INFINITY,
            )
            .unwrap()
            .0
        };
        let (a, b) = (wave(0.0, 10.0), wave(90.0, 7.0));
        let field = WaveField {
            components: vec![a, b],
        };
        let p = DVec2::new(1.3, -0.4);
        assert_eq!(field.height(p, 2.0), a.height(p, 2.0) + b.height(p, 2.0));
        let n = field.normal(p, 2.0);
        let g = field.gradient(p, 2.0);
        assert!((n.length() - 1.0).abs() < 1e-12);
        assert!(n.x * g.x <= 0.0 && n.y * g.y <= 0.0);
        assert_eq!(WaveField::default().normal(p, 0.0), DVec3::Z);
    }
}
