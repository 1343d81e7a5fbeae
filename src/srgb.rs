//! The sRGB transfer function (IEC 61966-2-1), exact piecewise form, both ways. Decoding of
//! 8-bit texels goes through a 256-entry table built once.

use std::sync::OnceLock;

/// Encoded sRGB value in [0, 1] → linear light.
#[inline]
pub fn decode(encoded: f32) -> f32 {
    if encoded <= 0.04045 {
        encoded / 12.92
    } else {
        ((encoded + 0.055) / 1.055).powf(2.4)
    }
}

/// Linear light (clamped to [0, 1]) → encoded sRGB in [0, 1].
#[inline]
pub fn encode(linear: f32) -> f32 {
    let l = linear.clamp(0.0, 1.0);
    if l <= 0.003_130_8 {
        12.92 * l
    } else {
        1.055 * l.powf(1.0 / 2.4) - 0.055
    }
}

/// Linear value of an 8-bit encoded sample, from a table.
#[inline]
pub fn decode_u8(encoded: u8) -> f32 {
    static TABLE: OnceLock<[f32; 256]> = OnceLock::new();
    TABLE.get_or_init(|| std::array::from_fn(|i| decode(i as f32 / 255.0)))[encoded as usize]
}

/// Nearest 8-bit code for a linear value.
#[inline]
pub fn encode_u8(linear: f32) -> u8 {
    (encode(linear) * 255.0 + 0.5) as u8
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn eight_bit_codes_round_trip() {
        for code in 0..=255u8 {
            assert_eq!(encode_u8(decode_u8(code)), code);
        }
    }

    #[test]
    fn known_points_of_the_curve() {
        assert_eq!(decode(0.0), 0.0);
        assert!((decode(1.0) - 1.0).abs() < 1e-6);
        // Mid-grey: sRGB 0.5 is 21.4 % linear.
        assert!((decode(0.5) - 0.214_041).abs() < 1e-5);
        // The two pieces meet continuously.
        let power_piece = ((0.04045f32 + 0.055) / 1.055).powf(2.4);
        assert!((decode(0.04045) - power_piece).abs() < 1e-7);
        assert!(
            (encode(0.003_130_8) - (1.055 * 0.003_130_8f32.powf(1.0 / 2.4) - 0.055)).abs() < 1e-6
        );
        assert!(
            (encode(7.0) - 1.0).abs() < 1e-6,
            "HDR values clip only at encoding"
        );
        assert_eq!(encode_u8(7.0), 255);
    }
}
