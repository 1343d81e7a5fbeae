//! The memory a model's geometry will take, estimated from what the file *declares* (glTF
//! accessor counts times the node instances that draw them; OBJ's parsed counts) and charged
//! to the run's [`MemoryBudget`] before a vertex is decoded, plus a fixed total that no
//! budget raises. A 600-byte glTF can declare 16 million implicit vertices drawn by a
//! thousand nodes; the estimate refuses it before anything is allocated.
//!
//! The estimate covers what stays alive for the whole render, per placed (instanced)
//! vertex and triangle, so that the renderer need not charge its geometry again:
//!
//! | kept by | per vertex | per triangle |
//! |---|---|---|
//! | the loader's [`crate::geometry::Mesh`] (f64 position, normal, uv, colour) | 24 + 12 + 8 + 12 = 56 | 12 (`[u32; 3]`) |
//! | `raster::RasterScene` (f32 position, normal, uv, colour, water depth) | 12 + 12 + 8 + 12 + 4 = 48 | 20 (`RasterTriangle`) |
//! | the mirrored pass (`RasterScene::mirrored_about`): a triangle above the water clips to at most 2, each with 3 vertices of its own | — | 2 × (3 × 48 + 20) = 328 |
//!
//! so 104 bytes per placed vertex and 360 per placed triangle. The glTF loader also keeps
//! each distinct primitive once in mesh axes while it places the copies (56 per vertex, 12
//! per triangle). Spare capacity of growing vectors is not counted.

use super::LoadError;
use crate::budget::MemoryBudget;
use std::path::Path;

/// Bytes per placed vertex: the loader's mesh (56) and the raster scene (48).
pub(crate) const BYTES_PER_VERTEX: u64 = 56 + 48;
/// Bytes per placed triangle: the loader's (12), the raster scene's (20) and the mirrored
/// pass's at most two clipped copies with their own vertices (328).
pub(crate) const BYTES_PER_TRIANGLE: u64 = 12 + 20 + 2 * (3 * 48 + 20);
/// Bytes per vertex and per triangle of a distinct primitive held while instancing.
const BYTES_PER_DISTINCT_VERTEX: u64 = 56;
const BYTES_PER_DISTINCT_TRIANGLE: u64 = 12;

/// Most triangles one model places after instancing. The mirrored pass gives each up to 6
/// vertices of its own, and the renderer's vertex indices are `u32`: 6 × 2²⁶ < 2³².
pub(crate) const MAX_PLACED_TRIANGLES: u64 = 1 << 26;
/// Most vertices one model places after instancing (u32 indices, with room for the
/// bathymetry's water surface and terrain in the same raster scene).
pub(crate) const MAX_PLACED_VERTICES: u64 = 1 << 28;

/// Geometry counts of one model, from its declarations.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub(crate) struct GeometryTotal {
    /// Vertices and triangles placed, over all instances.
    pub placed_vertices: u64,
    pub placed_triangles: u64,
    /// Vertices and triangles of the distinct primitives, each counted once.
    pub distinct_vertices: u64,
    pub distinct_triangles: u64,
    /// Mesh instances (nodes drawing a mesh; for OBJ, its objects).
    pub instances: u64,
}

impl GeometryTotal {
    /// Adds one distinct primitive drawn `instances` times.
    pub fn add(&mut self, vertices: u64, triangles: u64, instances: u64) {
        self.distinct_vertices = self.distinct_vertices.saturating_add(vertices);
        self.distinct_triangles = self.distinct_triangles.saturating_add(triangles);
        self.placed_vertices = self
            .placed_vertices
            .saturating_add(vertices.saturating_mul(instances));
        self.placed_triangles = self
            .placed_triangles
            .saturating_add(triangles.saturating_mul(instances));
    }

    /// The estimated bytes (see the module's table).
    pub fn bytes(&self) -> u64 {
        self.placed_vertices
            .saturating_mul(BYTES_PER_VERTEX)
            .saturating_add(self.placed_triangles.saturating_mul(BYTES_PER_TRIANGLE))
            .saturating_add(
                self.distinct_vertices
                    .saturating_mul(BYTES_PER_DISTINCT_VERTEX),
            )
            .saturating_add(
                self.distinct_triangles
                    .saturating_mul(BYTES_PER_DISTINCT_TRIANGLE),
            )
    }

    fn detail(&self) -> String {
        use super::error::group;
        format!(
            "{} vertices and {} triangles defined, {} mesh instance(s)",
            group(self.distinct_vertices),
            group(self.distinct_triangles),
            group(self.instances)
        )
    }

    /// Refuses geometry over the fixed totals, then charges its bytes to `budget` for the
    /// run.
    pub fn charge(&self, path: &Path, budget: &MemoryBudget) -> Result<(), LoadError> {
        self.check_totals(path)?;
        budget
            .charge(
                || {
                    format!(
                        "the geometry after instancing ({} triangles, {} vertices)",
                        super::error::group(self.placed_triangles),
                        super::error::group(self.placed_vertices)
                    )
                },
                self.bytes(),
            )
            .map_err(|source| LoadError::Budget {
                path: path.to_path_buf(),
                error: source,
            })
    }

    /// Refuses geometry over the fixed totals, which no budget raises.
    pub fn check_totals(&self, path: &Path) -> Result<(), LoadError> {
        for (what, count, limit) in [
            ("triangles", self.placed_triangles, MAX_PLACED_TRIANGLES),
            ("vertices", self.placed_vertices, MAX_PLACED_VERTICES),
        ] {
            if count > limit {
                return Err(LoadError::TooMuchGeometry {
                    path: path.to_path_buf(),
                    what,
                    count,
                    limit,
                    detail: self.detail(),
                });
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::budget::GIB;

    #[test]
    fn instances_multiply_and_the_fixed_total_is_named() {
        let mut total = GeometryTotal::default();
        total.add(16_777_215, 5_592_405, 1000);
        assert_eq!(total.placed_triangles, 5_592_405_000);
        let err = total
            .charge(Path::new("a.gltf"), &MemoryBudget::new(1 << 50))
            .unwrap_err();
        let text = err.to_string();
        assert!(
            text.contains("5 592 405 000 triangles")
                && text.contains("67 108 864")
                && text.contains("--memory-limit"),
            "{text}"
        );
    }

    #[test]
    fn the_budget_is_charged_with_the_estimate() {
        let mut total = GeometryTotal::default();
        total.add(3, 1, 2);
        let budget = MemoryBudget::new(GIB);
        total.charge(Path::new("a.obj"), &budget).unwrap();
        assert_eq!(
            budget.used(),
            6 * BYTES_PER_VERTEX + 2 * BYTES_PER_TRIANGLE + 3 * 56 + 12
        );
        let err = total
            .charge(Path::new("a.obj"), &MemoryBudget::new(100))
            .unwrap_err();
        assert!(matches!(err, LoadError::Budget { .. }), "{err}");
        assert!(err.to_string().starts_with("a.obj: "), "{err}");
    }
}
