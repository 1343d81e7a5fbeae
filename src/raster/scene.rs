//! The rasterizer's input: every triangle of every mesh in render coordinates, flattened.

use crate::camera::PinholeCamera;
use crate::geometry::{Material, Model};
use glam::{Vec2, Vec3};

/// One triangle: vertex indices into the shared arrays, its material, and whether its
/// vertices carry normals to interpolate (otherwise it is shaded flat).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RasterTriangle {
    pub vertices: [u32; 3],
    pub material: u32,
    pub smooth: bool,
}

/// All scene geometry in render coordinates (site axes, origin at the camera, f32).
#[derive(Clone, Debug, Default)]
pub struct RasterScene {
    pub positions: Vec<Vec3>,
    /// Per vertex; zero where the mesh has none.
    pub normals: Vec<Vec3>,
    /// Per vertex; zero where the mesh has none.
    pub uvs: Vec<Vec2>,
    /// Per vertex linear tint; one where the mesh has none.
    pub colours: Vec<Vec3>,
    pub triangles: Vec<RasterTriangle>,
    pub materials: Vec<Material>,
}

impl RasterScene {
    /// Flattens placed models (already in the site frame) into render coordinates.
    pub fn from_models<'a>(
        models: impl IntoIterator<Item = &'a Model>,
        camera: &PinholeCamera,
    ) -> RasterScene {
        let mut scene = RasterScene::default();
        for model in models {
            let material_base = scene.materials.len() as u32;
            scene.materials.extend(model.materials.iter().cloned());
            for mesh in &model.meshes {
                let base = scene.positions.len() as u32;
                let n = mesh.positions.len();
                scene
                    .positions
                    .extend(mesh.positions.iter().map(|p| camera.render_from_site(*p)));
                match &mesh.normals {
                    Some(normals) => scene.normals.extend_from_slice(normals),
                    None => scene.normals.extend(std::iter::repeat_n(Vec3::ZERO, n)),
                }
                match &mesh.uvs {
                    Some(uvs) => scene.uvs.extend_from_slice(uvs),
                    None => scene.uvs.extend(std::iter::repeat_n(Vec2::ZERO, n)),
                }
                match &mesh.colours {
                    Some(colours) => scene.colours.extend_from_slice(colours),
                    None => scene.colours.extend(std::iter::repeat_n(Vec3::ONE, n)),
                }
                let smooth = mesh.normals.is_some();
                scene
                    .triangles
                    .extend(mesh.triangles.iter().map(|t| RasterTriangle {
                        vertices: t.map(|i| base + i),
                        material: material_base + mesh.material as u32,
                        smooth,
                    }));
            }
        }
        scene
    }
}
