//! Named transforms between frames (`target_from_source`, so products read left to right).
//!
//! The site frame is x east, y north, z up, in metres. glTF is +Y up, right-handed, with +Z
//! toward the viewer of its default camera: it enters the site frame once, at load, through
//! [`site_from_gltf`].

use glam::{DMat4, DVec3, DVec4};

/// glTF (x, y, z) → site (x, −z, y): +Y up becomes +Z up, glTF's −Z ("forward") faces north.
/// A proper rotation (+90° about x), so handedness and winding are kept.
pub fn site_from_gltf() -> DMat4 {
    DMat4::from_cols(
        DVec4::new(1.0, 0.0, 0.0, 0.0),
        DVec4::new(0.0, 0.0, 1.0, 0.0),
        DVec4::new(0.0, -1.0, 0.0, 0.0),
        DVec4::new(0.0, 0.0, 0.0, 1.0),
    )
}

/// Which axis of a source file points up. OBJ has no convention of its own.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum UpAxis {
    /// Already in site axes.
    #[default]
    Z,
    /// Y up, as glTF and most modelling tools export.
    Y,
}

impl UpAxis {
    pub fn site_from_source(self) -> DMat4 {
        match self {
            UpAxis::Z => DMat4::IDENTITY,
            UpAxis::Y => site_from_gltf(),
        }
    }
}

/// The scene's placement of a model: scale, then rotation about the site axes x, then y,
/// then z (counter-clockwise seen from the positive axis), then translation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Placement {
    pub translation_m: DVec3,
    pub rotation_deg: DVec3,
    pub scale: DVec3,
}

impl Default for Placement {
    fn default() -> Self {
        Placement {
            translation_m: DVec3::ZERO,
            rotation_deg: DVec3::ZERO,
            scale: DVec3::ONE,
        }
    }
}

impl Placement {
    pub fn site_from_model(&self) -> DMat4 {
        let r = self.rotation_deg;
        DMat4::from_translation(self.translation_m)
            * DMat4::from_rotation_z(r.z.to_radians())
            * DMat4::from_rotation_y(r.y.to_radians())
            * DMat4::from_rotation_x(r.x.to_radians())
            * DMat4::from_scale(self.scale)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gltf_up_becomes_site_up_and_forward_faces_north() {
        let m = site_from_gltf();
        assert_eq!(m.transform_vector3(DVec3::Y), DVec3::Z);
        assert_eq!(m.transform_vector3(DVec3::NEG_Z), DVec3::Y);
        assert_eq!(m.transform_vector3(DVec3::X), DVec3::X);
        assert!((m.determinant() - 1.0).abs() < 1e-15);
    }

    #[test]
    fn placement_scales_then_rotates_then_translates() {
        let p = Placement {
            translation_m: DVec3::new(10.0, 0.0, 0.0),
            rotation_deg: DVec3::new(0.0, 0.0, 90.0),
            scale: DVec3::splat(2.0),
        };
        let q = p.site_from_model().transform_point3(DVec3::X);
        assert!((q - DVec3::new(10.0, 2.0, 0.0)).length() < 1e-12);
    }
}
