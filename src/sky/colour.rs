//! The colour model for sky and sun: CIE D-series daylight chromaticities.
//!
//! The CIE distributions are luminance only (physics.md §5.4). We colour them with the CIE
//! daylight locus at a correlated colour temperature (CCT): the sky's CCT runs from
//! `zenith_cct_k` at the zenith to `horizon_cct_k` at the horizon, linear in reciprocal
//! temperature (mired) against 1 − cosθ; the sun disk has one CCT. This is our model, stated
//! as such: the paper does not say how its sky was coloured.

use crate::optics::spectral::colour::xyz_to_rgb;
use crate::optics::spectral::daylight::daylight_chromaticity;
use crate::radiometry::Rgb;

pub use crate::optics::spectral::daylight::CCT_RANGE_K;

/// Linear Rec. 709 RGB of unit luminance (Y = 1) for the daylight chromaticity at `cct_k`
/// (clamped to [`CCT_RANGE_K`]).
pub fn daylight_rgb(cct_k: f64) -> Rgb {
    let (x, y) = daylight_chromaticity(cct_k);
    xyz_to_rgb([x / y, 1.0, (1.0 - x - y) / y])
}

/// Nodes of the colour table over cosθ ∈ [0, 1].
const COLOUR_NODES: usize = 257;

/// The sky's colour gradient: unit-luminance RGB as a function of the zenith cosine,
/// tabulated once (the daylight polynomials and matrix would otherwise run per pixel).
#[derive(Clone, Debug, PartialEq)]
pub struct SkyColour {
    table: Vec<Rgb>,
}

impl SkyColour {
    pub fn new(zenith_cct_k: f64, horizon_cct_k: f64) -> SkyColour {
        SkyColour::from_fn(|cos_theta| {
            daylight_rgb(SkyColour::cct_at(zenith_cct_k, horizon_cct_k, cos_theta))
        })
    }

    /// Any colour gradient: `colour(cosθ)` tabulated on the same nodes (a spectral render
    /// passes the daylight spectrum's band values here).
    pub fn from_fn(colour: impl Fn(f64) -> Rgb) -> SkyColour {
        SkyColour {
            table: (0..COLOUR_NODES)
                .map(|k| colour(k as f64 / (COLOUR_NODES - 1) as f64))
                .collect(),
        }
    }

    /// The correlated colour temperature along the gradient from zenith to horizon (linear in
    /// mired against 1 − cosθ), the model `new` tabulates.
    pub fn cct_at(zenith_cct_k: f64, horizon_cct_k: f64, cos_theta: f64) -> f64 {
        let (zenith_mired, horizon_mired) = (1e6 / zenith_cct_k, 1e6 / horizon_cct_k);
        1e6 / (zenith_mired + (horizon_mired - zenith_mired) * (1.0 - cos_theta.clamp(0.0, 1.0)))
    }

    /// Unit-luminance RGB at zenith cosine `cos_theta` (clamped to the upper hemisphere),
    /// interpolated linearly between the nodes (the mired ramp is linear in cosθ, and the
    /// daylight locus is smooth: the table's error is below 1e-5).
    #[inline]
    pub fn at(&self, cos_theta: f64) -> Rgb {
        let x = cos_theta.clamp(0.0, 1.0) * (COLOUR_NODES - 1) as f64;
        let k = (x as usize).min(COLOUR_NODES - 2);
        let f = x - k as f64;
        self.table[k] * (1.0 - f) + self.table[k + 1] * f
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn d65_is_nearly_white_and_every_colour_has_unit_luminance() {
        let d65 = daylight_rgb(6504.0);
        for c in d65.0 {
            assert!((c - 1.0).abs() < 0.01, "{d65:?}");
        }
        for t in [4000.0, 5500.0, 9000.0, 15000.0, 25000.0] {
            let rgb = daylight_rgb(t);
            assert!((rgb.luminance() - 1.0).abs() < 1e-3, "{t} K: {rgb:?}");
        }
    }

    #[test]
    fn high_temperatures_are_blue_and_low_ones_warm() {
        let blue = daylight_rgb(20000.0);
        assert!(blue.0[2] > blue.0[1] && blue.0[1] > blue.0[0]);
        let warm = daylight_rgb(4500.0);
        assert!(warm.0[0] > warm.0[2]);
    }

    #[test]
    fn the_colour_table_matches_the_direct_evaluation() {
        let colour = SkyColour::new(20_000.0, 8_000.0);
        for i in 0..=1000 {
            let ct = i as f64 / 1000.0;
            let mired = 50.0 + (125.0 - 50.0) * (1.0 - ct);
            let direct = daylight_rgb(1e6 / mired);
            let tabulated = colour.at(ct);
            for c in 0..3 {
                assert!((direct.0[c] - tabulated.0[c]).abs() < 1e-5, "cosθ {ct}");
            }
        }
    }
}
