//! Heat maps of a per-pixel difference on the magma colour map (dark: no difference, light
//! yellow: the top of the scale), as NVIDIA's FLIP tool draws them.

use crate::composite::DisplayImage;

/// What value the top of the colour map stands for.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum HeatmapScale {
    /// The map is already in [0, 1] (FLIP).
    Unit,
    /// Values from 0 to this are spread over the colour map, larger ones saturate.
    UpTo(f32),
}

/// Draws `values` (one per pixel, row-major) as an 8-bit sRGB image.
pub fn heatmap(width: u32, height: u32, values: &[f32], scale: HeatmapScale) -> DisplayImage {
    let top = match scale {
        HeatmapScale::Unit => 1.0,
        HeatmapScale::UpTo(top) if top > 0.0 && top.is_finite() => top,
        // Nothing differs: every pixel is the bottom of the map.
        HeatmapScale::UpTo(_) => f32::INFINITY,
    };
    let rgb8 = values
        .iter()
        .flat_map(|&v| {
            let t = (v / top).clamp(0.0, 1.0);
            let index = (t * 255.0 + 0.5) as usize;
            flip_rs::MAGMA[index].map(|c| (c.clamp(0.0, 1.0) * 255.0 + 0.5) as u8)
        })
        .collect();
    DisplayImage {
        width,
        height,
        rgb8,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn zero_is_the_dark_end_and_the_top_is_the_light_end() {
        let map = heatmap(3, 1, &[0.0, 5.0, 50.0], HeatmapScale::UpTo(10.0));
        let brightness = |i: usize| {
            map.rgb8[3 * i..3 * i + 3]
                .iter()
                .map(|&c| c as u32)
                .sum::<u32>()
        };
        assert!(brightness(0) < 20, "magma starts near black");
        assert!(brightness(0) < brightness(1) && brightness(1) < brightness(2));
        assert_eq!(
            &map.rgb8[6..9],
            &heatmap(1, 1, &[10.0], HeatmapScale::UpTo(10.0)).rgb8[..]
        );
    }

    #[test]
    fn an_empty_scale_draws_everything_dark() {
        let map = heatmap(2, 1, &[0.0, 0.0], HeatmapScale::UpTo(0.0));
        assert_eq!(&map.rgb8[0..3], &map.rgb8[3..6]);
    }
}
