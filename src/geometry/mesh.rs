//! Triangle meshes in the site frame (x east, y north, z up, metres, f64).

use glam::{DMat3, DMat4, DVec3, Vec2, Vec3};
use std::path::PathBuf;

/// One triangle mesh with one material.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Mesh {
    pub name: String,
    /// Vertex positions [m], f64 so that georeferenced coordinates keep millimetres.
    pub positions: Vec<DVec3>,
    /// Unit vertex normals, when the file gives them; otherwise faces are shaded flat.
    pub normals: Option<Vec<Vec3>>,
    /// Texture coordinates (u right, v down, as glTF).
    pub uvs: Option<Vec<Vec2>>,
    /// Linear RGB vertex colours, multiplied with the material's base colour.
    pub colours: Option<Vec<Vec3>>,
    pub triangles: Vec<[u32; 3]>,
    /// Index into the owning [`Model`]'s materials.
    pub material: usize,
}

impl Mesh {
    /// Applies `target_from_mesh` to positions, and its inverse transpose to normals.
    pub fn transform(&mut self, target_from_mesh: &DMat4) {
        for p in &mut self.positions {
            *p = target_from_mesh.transform_point3(*p);
        }
        if let Some(normals) = &mut self.normals {
            let normal_matrix = DMat3::from_mat4(*target_from_mesh).inverse().transpose();
            for n in normals {
                *n = (normal_matrix * n.as_dvec3()).normalize_or_zero().as_vec3();
            }
        }
        // A mirroring transform reverses the winding; keep triangles counter-clockwise as
        // seen from their front (the rasterizer is two-sided, but normals must agree).
        if target_from_mesh.determinant() < 0.0 {
            for t in &mut self.triangles {
                t.swap(1, 2);
            }
        }
    }
}

/// What a loader counted in a file, for reports and tests.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct ModelStats {
    /// Meshes defined in the file (glTF `meshes`; OBJ objects/groups).
    pub meshes: usize,
    /// Primitives defined in the file (glTF), or meshes (OBJ).
    pub primitives: usize,
    /// Nodes in the file (glTF); 0 for OBJ.
    pub nodes: usize,
    /// Vertex positions defined, summed over primitives (not over instances).
    pub vertices: usize,
    /// Mesh instances placed in the scene (a glTF mesh used by two nodes counts twice).
    pub instances: usize,
    /// Triangles placed, over all instances.
    pub triangles: usize,
}

/// The meshes and materials of one file, already in site axes (z up), before the scene's
/// placement transform.
#[derive(Clone, Debug, Default)]
pub struct Model {
    pub source: PathBuf,
    pub meshes: Vec<Mesh>,
    pub materials: Vec<super::Material>,
    pub stats: ModelStats,
    /// Things the loader tolerated but the user should know (a missing MTL file, skipped
    /// line primitives, …), each naming the file.
    pub warnings: Vec<String>,
    /// The existing files the model file refers to (an OBJ's MTL libraries and diffuse
    /// textures, a glTF's buffer and image files), for the render's sidecar to hash.
    pub referenced_files: Vec<PathBuf>,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn mirroring_reverses_winding_and_keeps_normals_unit() {
        let mut m = Mesh {
            positions: vec![DVec3::ZERO, DVec3::X, DVec3::Y],
            normals: Some(vec![Vec3::Z; 3]),
            triangles: vec![[0, 1, 2]],
            ..Default::default()
        };
        m.transform(&DMat4::from_scale(DVec3::new(-2.0, 1.0, 1.0)));
        assert_eq!(m.triangles[0], [0, 2, 1]);
        assert_eq!(m.positions[1], DVec3::new(-2.0, 0.0, 0.0));
        let n = m.normals.as_ref().unwrap()[0];
        assert!((n.length() - 1.0).abs() < 1e-6 && (n.z - 1.0).abs() < 1e-6);
    }
}
