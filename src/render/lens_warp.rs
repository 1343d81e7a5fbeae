//! Lens distortion as a resampling step. The rasterizer projects with a linear matrix, so a
//! camera with radial distortion k1 ≠ 0 is rendered through a linear camera of the same
//! pose, focal length and principal point whose image covers the distorted frame
//! ([`PinholeCamera::undistorted_cover`]); each output pixel then looks up where its centre
//! lies in that image (undistorting it, camera/distortion.rs) and interpolates bilinearly in
//! linear light.
//!
//! Bilinear interpolation low-passes a little (at most a quarter of the energy at the
//! Nyquist frequency, for a half-pixel offset); at the distortions of real lenses
//! (|k1| ≲ 0.2) the cover's pixels are within a few per cent of the output's size, so no
//! further prefilter is needed.

use crate::camera::PinholeCamera;
use crate::composite::HdrImage;
use glam::DVec2;
use rayon::prelude::*;

/// Pixels of the cover beyond the frame's undistorted border, so that the bilinear
/// footprint of every output pixel lies inside it.
pub const MARGIN_PX: u32 = 2;

/// The output image of `photo` (with k1) resampled from `rendered`, the image of its linear
/// `cover` camera. Rows are filled in parallel, each pixel by one thread, so the result does
/// not depend on the thread count.
pub fn distort(rendered: &HdrImage, cover: &PinholeCamera, photo: &PinholeCamera) -> HdrImage {
    let (w, h) = (photo.width(), photo.height());
    let mut out = HdrImage::new(w, h);
    let shift = cover.principal_point_px() - photo.principal_point_px();
    out.pixels
        .par_chunks_mut(w as usize)
        .enumerate()
        .for_each(|(y, row)| {
            for (x, pixel) in row.iter_mut().enumerate() {
                let centre = DVec2::new(x as f64 + 0.5, y as f64 + 0.5);
                // Inside the frame the lens is invertible (checked when the camera was
                // built); the fallback keeps the pixel's own place.
                let source = photo.undistorted_pixel(centre).unwrap_or(centre) + shift;
                *pixel = bilinear(rendered, source);
            }
        });
    out
}

/// The image at continuous pixel coordinates `p` (pixel (i, j)'s centre at (i + ½, j + ½)),
/// interpolated bilinearly between the four nearest centres; clamped at the border.
pub fn bilinear(image: &HdrImage, p: DVec2) -> [f32; 3] {
    let x = p.x - 0.5;
    let y = p.y - 0.5;
    let (x0, y0) = (x.floor(), y.floor());
    let (fx, fy) = ((x - x0) as f32, (y - y0) as f32);
    let clamp_x = |v: f64| v.clamp(0.0, image.width as f64 - 1.0) as u32;
    let clamp_y = |v: f64| v.clamp(0.0, image.height as f64 - 1.0) as u32;
    let (xa, xb) = (clamp_x(x0), clamp_x(x0 + 1.0));
    let (ya, yb) = (clamp_y(y0), clamp_y(y0 + 1.0));
    let (p00, p10, p01, p11) = (
        image.at(xa, ya),
        image.at(xb, ya),
        image.at(xa, yb),
        image.at(xb, yb),
    );
    std::array::from_fn(|c| {
        let top = p00[c] + (p10[c] - p00[c]) * fx;
        let bottom = p01[c] + (p11[c] - p01[c]) * fx;
        top + (bottom - top) * fy
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::camera::distortion::RadialK1;
    use crate::camera::{CameraParameters, YawPitchRoll};
    use glam::DVec3;

    #[test]
    fn bilinear_is_exact_on_a_linear_ramp_and_at_centres() {
        let mut image = HdrImage::new(8, 6);
        for y in 0..6 {
            for x in 0..8 {
                image.pixels[(y * 8 + x) as usize] = [x as f32 + 0.5, 2.0 * (y as f32 + 0.5), 1.0];
            }
        }
        let v = bilinear(&image, DVec2::new(3.25, 2.75));
        assert!((v[0] - 3.25).abs() < 1e-6 && (v[1] - 5.5).abs() < 1e-6 && v[2] == 1.0);
        assert_eq!(bilinear(&image, DVec2::new(4.5, 1.5)), image.at(4, 1));
    }

    #[test]
    fn a_ray_through_the_photo_pixel_lands_where_the_warp_reads() {
        // Render a synthetic "image" of the cover camera in which each pixel stores the
        // direction of its ray; after the warp each output pixel must hold (to interpolation
        // error) the ray of the photo camera through that pixel.
        let photo = PinholeCamera::from_parameters(&CameraParameters {
            position_m: DVec3::new(0.0, 0.0, 5.0),
            camera_from_site: YawPitchRoll {
                yaw_deg: 10.0,
                pitch_deg: -5.0,
                roll_deg: 0.0,
            }
            .camera_from_site(),
            focal_px: 90.0,
            principal_point_px: DVec2::new(62.0, 41.0),
            lens: RadialK1 { k1: -0.15 },
            width: 120,
            height: 80,
        })
        .unwrap();
        let cover = photo.undistorted_cover(MARGIN_PX).unwrap();
        let mut rendered = HdrImage::new(cover.width(), cover.height());
        for y in 0..cover.height() {
            for x in 0..cover.width() {
                let d = cover.ray_direction(DVec2::new(x as f64 + 0.5, y as f64 + 0.5));
                rendered.pixels[(y * cover.width() + x) as usize] = d.as_vec3().to_array();
            }
        }
        let out = distort(&rendered, &cover, &photo);
        let mut worst = 0.0f64;
        for y in 0..80 {
            for x in 0..120 {
                let want = photo.ray_direction(DVec2::new(x as f64 + 0.5, y as f64 + 0.5));
                let got = DVec3::from_array(out.at(x, y).map(f64::from));
                worst = worst.max((got - want).length());
            }
        }
        // Bilinear error on a smooth field: second derivative × h²/8, ≈ 1e-5 here.
        assert!(worst < 1e-4, "worst ray error {worst}");
    }
}
