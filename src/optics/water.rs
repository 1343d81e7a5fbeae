//! Inherent optical properties of a water body per RGB channel, validated once.

use super::phase::{PhaseError, PhaseFunction};
use crate::radiometry::Rgb;

/// Smallest absorption accepted [m⁻¹]. Pure water never absorbs less than 0.0044 m⁻¹ in the
/// visible (Pope & Fry 1997); below 1e-6 the deep-water QSS radiance b p E/(c'(μ0'+μ))
/// diverges as c' → 0 (physics.md §1.6, hard case #16).
pub const MIN_ABSORPTION_PER_M: f64 = 1e-6;

/// Why a set of water properties was refused. `field` names the offending quantity.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum WaterError {
    #[error("{field}[{channel}] = {value}: must be finite and ≥ {minimum} 1/m")]
    Coefficient {
        field: &'static str,
        channel: usize,
        value: f64,
        minimum: f64,
    },
    #[error("refractive index {0} must be finite and in [1, 2]")]
    RefractiveIndex(f64),
    #[error("phase function: {0}")]
    Phase(#[from] PhaseError),
}

/// Absorption a, scattering b and the phase function of one water body.
#[derive(Clone, Debug, PartialEq)]
pub struct WaterOptics {
    refractive_index: f64,
    absorption: Rgb,
    scattering: Rgb,
    phase: [PhaseFunction; 3],
    qss_attenuation: Rgb,
}

impl WaterOptics {
    /// `absorption` and `scattering` in 1/m per channel; the phase function is the same
    /// Beardsley–Zaneveld lobe in every channel.
    pub fn new(
        refractive_index: f64,
        absorption: Rgb,
        scattering: Rgb,
        e_f: f64,
        e_b: f64,
    ) -> Result<Self, WaterError> {
        let lobe = PhaseFunction::beardsley_zaneveld(e_f, e_b)?;
        Self::with_phases(
            refractive_index,
            absorption,
            scattering,
            [lobe.clone(), lobe.clone(), lobe],
        )
    }

    /// Any phase function per channel (for example a molecular + particle mixture).
    pub fn with_phases(
        refractive_index: f64,
        absorption: Rgb,
        scattering: Rgb,
        phase: [PhaseFunction; 3],
    ) -> Result<Self, WaterError> {
        if !refractive_index.is_finite() || !(1.0..=2.0).contains(&refractive_index) {
            return Err(WaterError::RefractiveIndex(refractive_index));
        }
        for (field, values, minimum) in [
            ("absorption_per_m", absorption, MIN_ABSORPTION_PER_M),
            ("scattering_per_m", scattering, 0.0),
        ] {
            for (channel, &value) in values.0.iter().enumerate() {
                if !value.is_finite() || value < minimum {
                    return Err(WaterError::Coefficient {
                        field,
                        channel,
                        value,
                        minimum,
                    });
                }
            }
        }
        let qss_attenuation = Rgb(std::array::from_fn(|i| {
            absorption.0[i] + scattering.0[i] * phase[i].backscatter_fraction()
        }));
        Ok(WaterOptics {
            refractive_index,
            absorption,
            scattering,
            phase,
            qss_attenuation,
        })
    }

    pub fn refractive_index(&self) -> f64 {
        self.refractive_index
    }

    pub fn absorption(&self) -> Rgb {
        self.absorption
    }

    pub fn scattering(&self) -> Rgb {
        self.scattering
    }

    pub fn phase(&self, channel: usize) -> &PhaseFunction {
        &self.phase[channel]
    }

    /// c' = a + b_b = c(1 − ω0F), the QSS attenuation [m⁻¹].
    pub fn qss_attenuation(&self) -> Rgb {
        self.qss_attenuation
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn vanishing_absorption_is_refused() {
        // Hard case #16: a → 0 with b_b → 0 would make the deep column infinite.
        let err = WaterOptics::new(1.333, Rgb::splat(0.0), Rgb::splat(0.0), 0.9, 0.5);
        assert!(matches!(
            err,
            Err(WaterError::Coefficient {
                field: "absorption_per_m",
                ..
            })
        ));
    }

    #[test]
    fn negative_and_nan_coefficients_are_refused() {
        assert!(
            WaterOptics::new(1.333, Rgb::splat(0.1), Rgb::new(0.1, -0.1, 0.1), 0.9, 0.5).is_err()
        );
        assert!(
            WaterOptics::new(
                1.333,
                Rgb::new(f64::NAN, 0.1, 0.1),
                Rgb::splat(0.1),
                0.9,
                0.5
            )
            .is_err()
        );
        assert!(WaterOptics::new(0.9, Rgb::splat(0.1), Rgb::splat(0.1), 0.9, 0.5).is_err());
    }

    #[test]
    fn qss_attenuation_is_absorption_plus_backscattering() {
        let w = WaterOptics::new(1.34, Rgb::splat(0.1), Rgb::splat(0.2), 0.9, 0.6).unwrap();
        let bb = 0.2 * w.phase(0).backscatter_fraction();
        assert!((w.qss_attenuation().0[1] - (0.1 + bb)).abs() < 1e-15);
    }
}
