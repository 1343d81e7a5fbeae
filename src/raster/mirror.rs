//! The scene's opaque meshes mirrored about the water level, for the reflection pass.
//!
//! Looking at geometry mirrored about the plane z = level with the real camera is the same
//! image as looking at the real geometry with the camera reflected about that plane (position
//! z → 2·level − z, the camera frame mirrored, hence left-handed). Mirroring the geometry
//! instead of the camera keeps every camera model unchanged (principal point, distortion),
//! and puts the reflection of what a flat water sample at pixel p reflects exactly at pixel p
//! of the mirrored image: the camera ray through p meets the water at W and continues
//! straight to the mirror image of the point the reflected ray reaches. The mirror reverses
//! the winding of every triangle; the rasterizer accepts both windings and the G-buffer turns
//! the geometric normal toward the camera, so nothing else changes.
//!
//! Only what is above the water can be reflected: each triangle is clipped to z ≥ level
//! before the mirror, since a submerged part mirrored would rise above the water plane and
//! hide the reflection (the view of submerged geometry is the water model's, not a mirror's).

use super::scene::{RasterScene, RasterTriangle};
use glam::{Vec2, Vec3};

/// The mirror about the plane z = `level` (render coordinates): z → 2·level − z.
#[inline]
pub fn mirror_point(p: Vec3, level: f32) -> Vec3 {
    Vec3::new(p.x, p.y, 2.0 * level - p.z)
}

/// A direction (or normal) through the same mirror: z → −z.
#[inline]
pub fn mirror_direction(d: Vec3) -> Vec3 {
    Vec3::new(d.x, d.y, -d.z)
}

/// One vertex with every attribute the rasterizer interpolates, for clipping.
#[derive(Clone, Copy)]
struct Vertex {
    position: Vec3,
    normal: Vec3,
    uv: Vec2,
    colour: Vec3,
}

impl Vertex {
    fn lerp(&self, other: &Vertex, t: f32) -> Vertex {
        Vertex {
            position: self.position.lerp(other.position, t),
            normal: self.normal.lerp(other.normal, t),
            uv: self.uv.lerp(other.uv, t),
            colour: self.colour.lerp(other.colour, t),
        }
    }
}

impl RasterScene {
    /// Whether any opaque triangle has a vertex strictly above `level_render` (render
    /// coordinates): only then can a mesh be seen reflected in the water.
    pub fn has_opaque_above(&self, level_render: f32) -> bool {
        self.triangles.iter().any(|t| {
            !t.water
                && t.vertices
                    .iter()
                    .any(|&v| self.positions[v as usize].z > level_render)
        })
    }

    /// Whether the scene has any opaque (non-water) triangle: a caster of shadows.
    pub fn has_opaque(&self) -> bool {
        self.triangles.iter().any(|t| !t.water)
    }

    /// The opaque triangles' parts above `level_render`, mirrored about it (render
    /// coordinates), with their attributes; the water faces are left out. Triangle order
    /// follows the source's, so the depth ties resolve as in the direct view.
    pub fn mirrored_about(&self, level_render: f32) -> RasterScene {
        let mut out = RasterScene {
            materials: self.materials.clone(),
            ..Default::default()
        };
        for triangle in self.triangles.iter().filter(|t| !t.water) {
            let corners = triangle.vertices.map(|i| {
                let i = i as usize;
                Vertex {
                    position: self.positions[i],
                    normal: self.normals[i],
                    uv: self.uvs[i],
                    colour: self.colours[i],
                }
            });
            let (polygon, len) = clip_above(corners, level_render);
            for k in 1..len.saturating_sub(1) {
                let base = out.positions.len() as u32;
                for v in [polygon[0], polygon[k], polygon[k + 1]] {
                    out.positions.push(mirror_point(v.position, level_render));
                    out.normals.push(mirror_direction(v.normal));
                    out.uvs.push(v.uv);
                    out.colours.push(v.colour);
                    out.water_depths.push(0.0);
                }
                out.triangles.push(RasterTriangle {
                    vertices: [base, base + 1, base + 2],
                    ..*triangle
                });
            }
        }
        out
    }
}

/// Sutherland–Hodgman against the half-space z ≥ level: a triangle gives 0, 3 or 4 vertices.
fn clip_above(corners: [Vertex; 3], level: f32) -> ([Vertex; 4], usize) {
    let mut out = [corners[0]; 4];
    let mut len = 0;
    for k in 0..3 {
        let (a, b) = (corners[k], corners[(k + 1) % 3]);
        let (da, db) = (a.position.z - level, b.position.z - level);
        if da >= 0.0 {
            out[len] = a;
            len += 1;
        }
        if (da >= 0.0) != (db >= 0.0) {
            out[len] = a.lerp(&b, da / (da - db));
            len += 1;
        }
    }
    (out, len)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::Material;

    fn scene_of(points: [Vec3; 3]) -> RasterScene {
        RasterScene {
            positions: points.to_vec(),
            normals: vec![Vec3::Z; 3],
            uvs: vec![Vec2::ZERO; 3],
            colours: vec![Vec3::ONE; 3],
            water_depths: vec![0.0; 3],
            triangles: vec![RasterTriangle {
                vertices: [0, 1, 2],
                material: 0,
                smooth: true,
                water: false,
            }],
            materials: vec![Material::default_grey()],
        }
    }

    #[test]
    fn a_triangle_above_the_water_is_mirrored_whole() {
        let s = scene_of([
            Vec3::new(0.0, 0.0, 1.0),
            Vec3::new(1.0, 0.0, 2.0),
            Vec3::new(0.0, 1.0, 3.0),
        ]);
        let m = s.mirrored_about(-1.0);
        assert_eq!(m.triangles.len(), 1);
        let z: Vec<f32> = m.positions.iter().map(|p| p.z).collect();
        assert_eq!(z, vec![-3.0, -4.0, -5.0]);
        assert!(m.normals.iter().all(|n| *n == Vec3::NEG_Z));
    }

    #[test]
    fn a_straddling_triangle_keeps_its_part_above_the_water() {
        // One vertex below z = 0, two above: a quad of two triangles, every vertex at z ≥ 0
        // before the mirror (≤ 0 after), and the cut edge exactly at the level.
        let s = scene_of([
            Vec3::new(0.0, 0.0, -1.0),
            Vec3::new(2.0, 0.0, 1.0),
            Vec3::new(0.0, 2.0, 1.0),
        ]);
        let m = s.mirrored_about(0.0);
        assert_eq!(m.triangles.len(), 2);
        assert!(m.positions.iter().all(|p| p.z <= 0.0));
        let on_level = m.positions.iter().filter(|p| p.z == 0.0).count();
        assert!(on_level >= 2, "the cut vertices lie on the water");
        assert!(m.positions.contains(&Vec3::new(1.0, 0.0, 0.0)));
        // A triangle wholly below is gone, and so are water faces.
        let mut below = s.clone();
        below.positions.iter_mut().for_each(|p| p.z -= 5.0);
        assert!(below.mirrored_about(0.0).triangles.is_empty());
        assert!(!below.has_opaque_above(0.0));
        let mut water = s;
        water.triangles[0].water = true;
        assert!(water.mirrored_about(-10.0).triangles.is_empty());
    }
}
