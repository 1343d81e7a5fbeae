//! The photo montage: the render composited over the site photo, in linear light, with the
//! photo's own codes kept wherever nothing is re-rendered.
//!
//! Per pixel, with p the photo (display-linear: its sRGB curve undone), m the water region's
//! coverage, f the foreground's, and from the render's samples the share c_w that sees water
//! and c_m that sees proposed construction, with their summed radiance W and M:
//!
//! ```text
//! a   = m·c_w + c_m                      rendered share of the pixel
//! R   = display(s · (m·W + M) / a)       the rendered samples' mean, exposed and tone mapped
//! out = (1 − f)·a·R + (1 − (1 − f)·a)·p
//! ```
//!
//! Where (1 − f)·a = 0 the output *is* the photo: its codes are copied, not re-encoded, so
//! every pixel outside the water region and the model is bit-identical to the photo (also at
//! a different output depth, by the exact 8 ↔ 16-bit code maps). Rendered sky and existing
//! meshes never reach the montage: their samples count in neither c_w nor c_m, and the photo
//! fills their share.

use super::mask::Coverage;
use super::tone::{ToneMap, aces_filmic_inverse, display_linear};
use crate::srgb;
use rayon::prelude::*;

/// The render sorted for a montage: per pixel, the sums over the samples that see water and
/// over those that see proposed construction, each of weight × radiance, and each group's
/// share of the pixel's samples.
#[derive(Clone, Debug, PartialEq)]
pub struct MontageLayers {
    pub width: u32,
    pub height: u32,
    pub water_radiance: Vec<[f32; 3]>,
    pub water_cover: Vec<f32>,
    pub model_radiance: Vec<[f32; 3]>,
    pub model_cover: Vec<f32>,
}

impl MontageLayers {
    pub fn new(width: u32, height: u32) -> MontageLayers {
        let n = width as usize * height as usize;
        MontageLayers {
            width,
            height,
            water_radiance: vec![[0.0; 3]; n],
            water_cover: vec![0.0; n],
            model_radiance: vec![[0.0; 3]; n],
            model_cover: vec![0.0; n],
        }
    }
}

/// The photo as the compositor needs it.
pub struct PhotoPixels<'a> {
    pub width: u32,
    pub height: u32,
    /// 8 or 16.
    pub bits_per_channel: u32,
    /// RGB codes, row-major.
    pub codes: &'a [u16],
    /// Display-linear RGB (the sRGB curve undone), row-major.
    pub linear: &'a [[f32; 3]],
}

/// How rendered radiance becomes display-linear values: the exposure multiplier s and the
/// tone curve.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DisplayMapping {
    pub scale: f32,
    pub tone_map: ToneMap,
}

/// A montage's pixels at 8 or 16 bits per channel, RGB row-major.
#[derive(Clone, Debug, PartialEq)]
pub struct MontageImage {
    pub width: u32,
    pub height: u32,
    pub bits_per_channel: u32,
    pub codes: Vec<u16>,
}

impl MontageImage {
    pub fn to_display8(&self) -> super::DisplayImage {
        assert_eq!(self.bits_per_channel, 8);
        super::DisplayImage {
            width: self.width,
            height: self.height,
            rgb8: self.codes.iter().map(|&c| c as u8).collect(),
        }
    }

    pub fn to_display16(&self) -> super::DisplayImage16 {
        assert_eq!(self.bits_per_channel, 16);
        super::DisplayImage16 {
            width: self.width,
            height: self.height,
            rgb16: self.codes.clone(),
        }
    }
}

/// The code of `code` (at `from` bits) at `to` bits: exact both ways between 8 and 16 bits
/// (8 → 16 multiplies by 257, so 255 ↦ 65535; 16 → 8 rounds to the nearest).
pub fn convert_code(code: u16, from: u32, to: u32) -> u16 {
    match (from, to) {
        (8, 16) => code * 257,
        (16, 8) => ((u32::from(code) + 128) / 257) as u16,
        _ => code,
    }
}

/// Composites the render over the photo (see the module's equations). `water` and
/// `foreground` are the regions' coverages (`None`: empty); `out_bits` is 8 or 16.
///
/// With `baseline` (the same render without the proposed construction), the water samples
/// are used differentially: the photo's water, taken back to exposed linear light through the
/// tone curve, times the ratio of the water's mean radiance with and without the
/// construction (per channel), and tone mapped again. Where the construction changes nothing
/// the ratio is 1 and the photo's water comes back as it was; where a baseline pixel has no
/// water or no light, the rendered water is used as in the plain mode.
pub fn composite_montage(
    photo: &PhotoPixels,
    layers: &MontageLayers,
    baseline: Option<&MontageLayers>,
    water: Option<&Coverage>,
    foreground: Option<&Coverage>,
    mapping: DisplayMapping,
    out_bits: u32,
) -> MontageImage {
    assert_eq!((photo.width, photo.height), (layers.width, layers.height));
    if let Some(b) = baseline {
        assert_eq!((b.width, b.height), (layers.width, layers.height));
    }
    let max_out = ((1u32 << out_bits) - 1) as f32;
    let codes: Vec<u16> = (0..layers.water_cover.len())
        .into_par_iter()
        .flat_map_iter(|i| {
            let m = water.map_or(0.0, |c| c.values[i]);
            let f = foreground.map_or(0.0, |c| c.values[i]);
            let (c_w, c_m) = (layers.water_cover[i], layers.model_cover[i]);
            let a = m * c_w + c_m;
            let weight = (1.0 - f) * a;
            let kept = [0, 1, 2]
                .map(|c| convert_code(photo.codes[3 * i + c], photo.bits_per_channel, out_bits));
            if weight <= 0.0 {
                return kept;
            }
            let (w, mo) = (layers.water_radiance[i], layers.model_radiance[i]);
            let p = photo.linear[i];
            let base = baseline.map(|b| (b.water_radiance[i], b.water_cover[i]));
            // Differential water the construction leaves unchanged is the photo itself: its
            // codes are copied rather than taken through the tone curve and back.
            if let Some((w0, c_w0)) = base
                && c_m == 0.0
                && c_w == c_w0
                && w == w0
            {
                return kept;
            }
            [0, 1, 2].map(|c| {
                // The water's mean radiance: rendered, or (differentially) the photo's light
                // scaled by what the construction changes, both as radiance × exposure.
                let water_exposed = match base {
                    Some((w0, c_w0)) if c_w > 0.0 && c_w0 > 0.0 && w0[c] > 0.0 => {
                        let ratio = (w[c] / c_w) / (w0[c] / c_w0);
                        photo_exposed(p[c], mapping.tone_map).map(|e| e * ratio)
                    }
                    _ => None,
                };
                let rendered = match water_exposed {
                    Some(e) => {
                        let exposed = (m * c_w * e + mapping.scale * mo[c]) / a;
                        display_linear(exposed, 1.0, mapping.tone_map)
                    }
                    None => display_linear((m * w[c] + mo[c]) / a, mapping.scale, mapping.tone_map),
                };
                let out = weight * rendered + (1.0 - weight) * p[c];
                (srgb::encode(out) * max_out + 0.5) as u16
            })
        })
        .collect();
    MontageImage {
        width: layers.width,
        height: layers.height,
        bits_per_channel: out_bits,
        codes,
    }
}

/// The exposed linear light behind the photo's display-linear value `photo`: T⁻¹(p) for the
/// tone curve T. None where the curve has saturated (filmic at 1): such a value says nothing
/// about the light behind it, and the rendered water is used there instead.
fn photo_exposed(photo: f32, tone_map: ToneMap) -> Option<f32> {
    match tone_map {
        ToneMap::Clip => (photo < 1.0).then_some(photo),
        ToneMap::Filmic => aces_filmic_inverse(photo),
    }
}

/// One exposure scale fitted between photo and render.
#[derive(Clone, Debug, PartialEq)]
pub struct ExposureFit {
    /// The multiplier s from radiance to exposed values (replacing the scene's exposure).
    pub scale: f32,
    /// s as the ISO-100 exposure value it corresponds to: s = 1/(1.2·2^EV).
    pub exposure_ev100: f64,
    /// Pixels the fit used: wholly inside the region, no photo channel at its largest code.
    pub pixels: usize,
    /// Median luminance of the photo there, display-linear.
    pub photo_median_y: f64,
    /// Median luminance of the render there [cd m⁻²].
    pub render_median_y: f64,
}

/// Rec. 709 luminance.
fn luminance(c: [f32; 3]) -> f64 {
    0.2126 * f64::from(c[0]) + 0.7152 * f64::from(c[1]) + 0.0722 * f64::from(c[2])
}

fn median(values: &mut [f64]) -> f64 {
    values.sort_by(f64::total_cmp);
    let n = values.len();
    if n % 2 == 1 {
        values[n / 2]
    } else {
        0.5 * (values[n / 2 - 1] + values[n / 2])
    }
}

/// Fits the exposure scale s so that the render's median luminance over `region`, exposed
/// by s and tone mapped, equals the photo's median there: s = T⁻¹(median Y_photo) /
/// median Y_render, with T the tone curve. A ratio of medians is robust to the few pixels
/// where photo and render disagree in content (a boat, a glint); since T is monotone the
/// median passes through it exactly (for grey pixels; T acts per channel, so for coloured
/// ones under the filmic curve the fit on luminance is approximate). Only pixels wholly inside the region count, and none
/// whose photo is clipped (a channel at the largest code).
pub fn fit_exposure(
    photo: &PhotoPixels,
    render: &[[f32; 3]],
    region: &Coverage,
    tone_map: ToneMap,
) -> Result<ExposureFit, String> {
    let max_code = ((1u32 << photo.bits_per_channel) - 1) as u16;
    let (mut photo_y, mut render_y) = (Vec::new(), Vec::new());
    for (i, &c) in region.values.iter().enumerate() {
        let clipped = photo.codes[3 * i..3 * i + 3].contains(&max_code);
        if c >= 1.0 && !clipped {
            photo_y.push(luminance(photo.linear[i]));
            render_y.push(luminance(render[i]));
        }
    }
    let pixels = photo_y.len();
    if pixels == 0 {
        return Err(
            "the region holds no pixel wholly inside it with an unclipped photo".to_owned(),
        );
    }
    let photo_median_y = median(&mut photo_y);
    let render_median_y = median(&mut render_y);
    if !(render_median_y > 0.0 && render_median_y.is_finite()) {
        return Err(format!(
            "the render's median luminance there is {render_median_y}: nothing to scale"
        ));
    }
    let exposed = match tone_map {
        ToneMap::Clip => photo_median_y,
        ToneMap::Filmic => aces_filmic_inverse(photo_median_y as f32)
            .map(f64::from)
            .ok_or_else(|| {
                format!(
                    "the photo's median luminance there ({photo_median_y:.4}) is beyond the \
                     filmic curve's range; use tone_map = \"clip\" or another region"
                )
            })?,
    };
    if exposed.is_nan() || exposed <= 0.0 {
        return Err("the photo is black there: nothing to match".to_owned());
    }
    let scale = exposed / render_median_y;
    Ok(ExposureFit {
        scale: scale as f32,
        exposure_ev100: (1.0 / (1.2 * scale)).log2(),
        pixels,
        photo_median_y,
        render_median_y,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A 4 × 1 photo and layers: pixel 0 untouched, 1 full water in the region, 2 model,
    /// 3 half water at the region's edge.
    fn setup(bits: u32) -> (Vec<u16>, Vec<[f32; 3]>, MontageLayers, Coverage) {
        let max = ((1u32 << bits) - 1) as f32;
        let codes: Vec<u16> = [13u16, 200, 77, 90, 91, 92, 10, 20, 30, 1, 2, 3]
            .iter()
            .map(|&c| if bits == 16 { c * 251 + 7 } else { c })
            .collect();
        let linear = codes
            .chunks(3)
            .map(|p| [0, 1, 2].map(|c| srgb::decode(f32::from(p[c]) / max)))
            .collect();
        let mut layers = MontageLayers::new(4, 1);
        layers.water_radiance[1] = [0.4; 3];
        layers.water_cover[1] = 1.0;
        layers.model_radiance[2] = [0.8, 0.1, 0.1];
        layers.model_cover[2] = 1.0;
        layers.water_radiance[3] = [0.2; 3];
        layers.water_cover[3] = 0.5;
        let water = Coverage {
            width: 4,
            height: 1,
            values: vec![0.0, 1.0, 0.0, 1.0],
        };
        (codes, linear, layers, water)
    }

    const IDENTITY: DisplayMapping = DisplayMapping {
        scale: 1.0,
        tone_map: ToneMap::Clip,
    };

    #[test]
    fn untouched_pixels_keep_their_codes_and_rendered_ones_blend_in_linear_light() {
        for bits in [8, 16] {
            let (codes, linear, layers, water) = setup(bits);
            let photo = PhotoPixels {
                width: 4,
                height: 1,
                bits_per_channel: bits,
                codes: &codes,
                linear: &linear,
            };
            let out = composite_montage(&photo, &layers, None, Some(&water), None, IDENTITY, bits);
            assert_eq!(&out.codes[0..3], &codes[0..3], "{bits} bits: untouched");
            let max = ((1u32 << bits) - 1) as f32;
            let code = |v: f32| (srgb::encode(v) * max + 0.5) as u16;
            assert_eq!(out.codes[3], code(0.4), "water");
            assert_eq!(
                &out.codes[6..9],
                &[code(0.8), code(0.1), code(0.1)],
                "model"
            );
            // Half the samples see water (mean 0.4 over them), half keep the photo: the blend
            // is in linear light, not between codes.
            let expected = 0.5 * 0.4 + 0.5 * linear[3][0];
            assert_eq!(out.codes[9], code(expected), "edge");
        }
    }

    #[test]
    fn the_foreground_restores_the_photo_over_the_model() {
        let (codes, linear, layers, water) = setup(8);
        let photo = PhotoPixels {
            width: 4,
            height: 1,
            bits_per_channel: 8,
            codes: &codes,
            linear: &linear,
        };
        let foreground = Coverage {
            width: 4,
            height: 1,
            values: vec![0.0, 0.0, 1.0, 0.0],
        };
        let out = composite_montage(
            &photo,
            &layers,
            None,
            Some(&water),
            Some(&foreground),
            IDENTITY,
            8,
        );
        assert_eq!(&out.codes[6..9], &codes[6..9]);
        // Without a water region, the water samples are not used at all.
        let out = composite_montage(&photo, &layers, None, None, None, IDENTITY, 8);
        assert_eq!(&out.codes[3..6], &codes[3..6]);
        assert_ne!(&out.codes[6..9], &codes[6..9]);
    }

    #[test]
    fn kept_codes_convert_exactly_between_depths() {
        for c in 0..=255u16 {
            assert_eq!(convert_code(convert_code(c, 8, 16), 16, 8), c);
        }
        assert_eq!(convert_code(255, 8, 16), 65535);
        assert_eq!(convert_code(65535, 16, 8), 255);
        assert_eq!(convert_code(128, 16, 8), 0);
        assert_eq!(convert_code(129, 16, 8), 1);
    }

    #[test]
    fn the_exposure_fit_recovers_a_known_scale() {
        // A grey photo that is exactly the render × 0.01, tone mapped filmic: the fit must find
        // 0.01, skipping the clipped pixel and the half-covered one (an odd count, so that the
        // median is one pixel's and passes through the curve exactly).
        let render: Vec<[f32; 3]> = (0..51).map(|i| [1.0 + 2.0 * i as f32; 3]).collect();
        let linear: Vec<[f32; 3]> = render
            .iter()
            .map(|p| p.map(|v| display_linear(v, 0.01, ToneMap::Filmic)))
            .collect();
        let mut codes: Vec<u16> = linear
            .iter()
            .flat_map(|p| p.map(|v| (srgb::encode(v) * 65535.0 + 0.5) as u16))
            .collect();
        codes[0] = 65535;
        let mut region = Coverage {
            width: 51,
            height: 1,
            values: vec![1.0; 51],
        };
        region.values[1] = 0.5;
        let photo = PhotoPixels {
            width: 51,
            height: 1,
            bits_per_channel: 16,
            codes: &codes,
            linear: &linear,
        };
        let fit = fit_exposure(&photo, &render, &region, ToneMap::Filmic).unwrap();
        assert_eq!(fit.pixels, 49);
        assert!((fit.scale / 0.01 - 1.0).abs() < 1e-4, "{fit:?}");
        assert!((fit.exposure_ev100 - (1.0 / 0.012f64).log2()).abs() < 1e-3);
        let empty = Coverage {
            width: 51,
            height: 1,
            values: vec![0.0; 51],
        };
        assert!(fit_exposure(&photo, &render, &empty, ToneMap::Clip).is_err());
    }
}
