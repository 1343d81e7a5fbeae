//! Surface materials of shore and construction meshes: a Lambertian albedo, optionally
//! textured.

use glam::{Vec2, Vec3};
use std::sync::Arc;

/// How texture coordinates outside [0, 1] are mapped back (glTF sampler wrap modes).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Wrap {
    #[default]
    Repeat,
    ClampToEdge,
    MirroredRepeat,
}

impl Wrap {
    /// Maps a texel coordinate (in texels, possibly outside the image) to an index.
    fn index(self, i: i64, size: usize) -> usize {
        let n = size as i64;
        let wrapped = match self {
            Wrap::Repeat => i.rem_euclid(n),
            Wrap::ClampToEdge => i.clamp(0, n - 1),
            Wrap::MirroredRepeat => {
                let period = i.rem_euclid(2 * n);
                if period < n {
                    period
                } else {
                    2 * n - 1 - period
                }
            }
        };
        wrapped as usize
    }
}

/// A texture in linear RGB (decoded from sRGB at load).
#[derive(Clone, Debug, PartialEq)]
pub struct Texture {
    pub width: usize,
    pub height: usize,
    /// Row-major, top row first (glTF's uv origin is the top-left corner).
    pub texels: Vec<[f32; 3]>,
    pub wrap_u: Wrap,
    pub wrap_v: Wrap,
}

impl Texture {
    /// Bilinear lookup at texture coordinate `uv` (u right, v down, texel centres at
    /// (i + ½)/width).
    pub fn sample(&self, uv: Vec2) -> Vec3 {
        let x = uv.x * self.width as f32 - 0.5;
        let y = uv.y * self.height as f32 - 0.5;
        if !x.is_finite() || !y.is_finite() {
            return Vec3::from(self.texels[0]);
        }
        // Far outside the image every wrap mode has long repeated (or clamped); keep the
        // integer texel coordinates well inside i64.
        let x0 = x.floor().clamp(-1e12, 1e12);
        let y0 = y.floor().clamp(-1e12, 1e12);
        let fx = (x - x0).clamp(0.0, 1.0);
        let fy = (y - y0).clamp(0.0, 1.0);
        let (x0, y0) = (x0 as i64, y0 as i64);
        let at = |dx: i64, dy: i64| {
            let i = self.wrap_u.index(x0 + dx, self.width);
            let j = self.wrap_v.index(y0 + dy, self.height);
            Vec3::from(self.texels[j * self.width + i])
        };
        let top = at(0, 0).lerp(at(1, 0), fx);
        let bottom = at(0, 1).lerp(at(1, 1), fx);
        top.lerp(bottom, fy)
    }
}

/// A Lambertian surface material.
#[derive(Clone, Debug, PartialEq)]
pub struct Material {
    pub name: String,
    /// Linear RGB albedo (glTF baseColorFactor, OBJ Kd), multiplied with the texture.
    pub base_colour: Vec3,
    pub base_colour_texture: Option<Arc<Texture>>,
}

impl Material {
    /// The grey used when a file names no material: albedo 0.5.
    pub fn default_grey() -> Material {
        Material {
            name: "default".to_owned(),
            base_colour: Vec3::splat(0.5),
            base_colour_texture: None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wrap_modes() {
        assert_eq!(Wrap::Repeat.index(-1, 4), 3);
        assert_eq!(Wrap::Repeat.index(5, 4), 1);
        assert_eq!(Wrap::ClampToEdge.index(-3, 4), 0);
        assert_eq!(Wrap::ClampToEdge.index(9, 4), 3);
        assert_eq!(Wrap::MirroredRepeat.index(4, 4), 3);
        assert_eq!(Wrap::MirroredRepeat.index(-1, 4), 0);
    }

    #[test]
    fn bilinear_sampling_hits_texel_centres() {
        let t = Texture {
            width: 2,
            height: 1,
            texels: vec![[0.0; 3], [1.0; 3]],
            wrap_u: Wrap::ClampToEdge,
            wrap_v: Wrap::ClampToEdge,
        };
        assert_eq!(t.sample(Vec2::new(0.25, 0.5)).x, 0.0);
        assert_eq!(t.sample(Vec2::new(0.75, 0.5)).x, 1.0);
        assert!((t.sample(Vec2::new(0.5, 0.5)).x - 0.5).abs() < 1e-6);
    }
}
