//! Named water bodies.
//!
//! The paper's Table 1 gives the scattering b and attenuation c per RGB channel for its two
//! example waters; absorption is a = c − b. It gives neither the refractive index nor the
//! Beardsley–Zaneveld e_f, e_b (erratum E8: with the same a and b, the deep-water radiance
//! changes 11–19× across plausible lobes), so those are **ours**: n = 1.333 (fresh water; the
//! paper's scenes are lakes and bays) and the particle lobe (e_f, e_b) = (0.87, 0.45), chosen
//! in physics.md §2.1 to bracket the Gordon (1988) nadir reflectance with a Petzold-like
//! backscatter fraction.

/// A named set of water properties.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WaterPreset {
    pub name: &'static str,
    pub description: &'static str,
    pub refractive_index: f64,
    pub absorption_per_m: [f64; 3],
    pub scattering_per_m: [f64; 3],
    pub phase_e_f: f64,
    pub phase_e_b: f64,
}

/// The default particle lobe (physics.md §2.1).
pub const PARTICLE_E_F: f64 = 0.87;
pub const PARTICLE_E_B: f64 = 0.45;

/// Table 1 attenuation and scattering, Fig. 5(a) "fine day".
const FINE_DAY_C: [f64; 3] = [0.41135, 0.10853, 0.07463];
const FINE_DAY_B: [f64; 3] = [0.03399, 0.03500, 0.03719];
/// Table 1, Fig. 5(d) "muddy".
const MUDDY_C: [f64; 3] = [0.44535, 0.24853, 0.11821];
const MUDDY_B: [f64; 3] = [0.06798, 0.17500, 0.07438];

const fn minus(c: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [c[0] - b[0], c[1] - b[1], c[2] - b[2]]
}

pub const WATER_PRESETS: &[WaterPreset] = &[
    WaterPreset {
        name: "kaneda-fine-day",
        description: "Kaneda et al. 1991, Table 1, Fig. 5(a): clear lake water",
        refractive_index: 1.333,
        absorption_per_m: minus(FINE_DAY_C, FINE_DAY_B),
        scattering_per_m: FINE_DAY_B,
        phase_e_f: PARTICLE_E_F,
        phase_e_b: PARTICLE_E_B,
    },
    WaterPreset {
        name: "kaneda-muddy",
        description: "Kaneda et al. 1991, Table 1, Fig. 5(d): muddy water",
        refractive_index: 1.333,
        absorption_per_m: minus(MUDDY_C, MUDDY_B),
        scattering_per_m: MUDDY_B,
        phase_e_f: PARTICLE_E_F,
        phase_e_b: PARTICLE_E_B,
    },
];

pub fn water_preset(name: &str) -> Option<&'static WaterPreset> {
    WATER_PRESETS.iter().find(|p| p.name == name)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn table_1_absorption_is_attenuation_minus_scattering() {
        // physics.md §4.3: a = c − b.
        let fine = water_preset("kaneda-fine-day").unwrap();
        for (got, want) in fine
            .absorption_per_m
            .iter()
            .zip([0.37736, 0.07353, 0.03744])
        {
            assert!((got - want).abs() < 1e-5);
        }
        let muddy = water_preset("kaneda-muddy").unwrap();
        for (got, want) in muddy
            .absorption_per_m
            .iter()
            .zip([0.37737, 0.07353, 0.04383])
        {
            assert!((got - want).abs() < 1e-5);
        }
    }
}
