//! `[photo]` and the mesh `role`: what a montage needs from the scene file. The photo and
//! its mask images are only named and checked to exist here; `load::photo` decodes them.

use super::file::{OutputTable, PhotoTable, RegionTable};
use super::{SceneError, Validator};
use crate::messages::{quote, short};
use std::path::PathBuf;

/// What a mesh is in a montage.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum MeshRole {
    /// New construction: its pixels are drawn over the photo. The default, so that a scene
    /// with one planned structure over a photo needs no extra key; a render without a photo
    /// draws every mesh whatever its role.
    #[default]
    Proposed,
    /// Already in the photo (terrain, existing buildings): rendered for what it hides and
    /// what it reflects, but its own pixels show the photo.
    Existing,
}

/// How the water region of the photo is re-rendered.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum WaterMode {
    /// The rendered water replaces the photo's: right where the render matches the site,
    /// and for a site photographed before it was flooded or dredged.
    #[default]
    Replace,
    /// Differential rendering (Debevec 1998): the photo's own water is kept and multiplied,
    /// per channel, by how much the proposed construction changes the rendered water — the
    /// render with it over the render without it, in exposed linear light. The photo's waves,
    /// colour and glitter stay; the structure's reflection, shadow and the water it hides
    /// are added. Two renders instead of one.
    Differential,
}

/// A region of the photo, in pixels of the oriented photo (origin at the top-left corner, u
/// right, v down; pixel (i, j) covers [i, i+1) × [j, j+1)).
#[derive(Clone, Debug, PartialEq)]
pub struct RegionSpec {
    /// `photo.water`, …, for messages.
    pub field: String,
    /// Rings of [u, v] vertices, closed implicitly, combined with the even-odd rule: a ring
    /// inside another cuts a hole.
    pub polygons: Vec<Vec<[f64; 2]>>,
    /// A mask image of the photo's size, white = inside; resolved against the scene file's
    /// folder. With polygons too, the region is their union.
    pub mask: Option<PathBuf>,
}

/// The site photo of a montage.
#[derive(Clone, Debug, PartialEq)]
pub struct PhotoSpec {
    /// Resolved against the scene file's folder.
    pub path: PathBuf,
    /// Re-rendered as water (the water samples of the render are used there).
    pub water: Option<RegionSpec>,
    /// How the water region is re-rendered.
    pub water_mode: WaterMode,
    /// Stands in front of the model: the photo is restored there, over everything.
    pub foreground: Option<RegionSpec>,
    /// Where one exposure scale is fitted between photo and render (a stretch of sky or
    /// water); without it, the scene's `[output] exposure_ev100` applies.
    pub exposure_match: Option<RegionSpec>,
    /// `[output] width` and `height` as written: the output takes the photo's size, and a
    /// size written there must agree with it (checked once the photo is decoded).
    pub output_width: Option<u32>,
    pub output_height: Option<u32>,
}

/// Largest number of vertices over all rings of one region: far more than anyone clicks,
/// small enough that a typo cannot make the mask rasteriser crawl.
const MAX_REGION_VERTICES: usize = 1_000_000;

/// Largest |u| or |v| of a polygon vertex: parts outside the photo are clipped, but the
/// rasteriser works in f32, so vertices stay where f32 keeps a hundredth of a pixel.
const MAX_COORDINATE_PX: f64 = 100_000.0;

impl Validator<'_> {
    pub(super) fn photo(
        &self,
        t: &PhotoTable,
        output: Option<&OutputTable>,
    ) -> Result<PhotoSpec, SceneError> {
        let path = self.existing_file(("photo", None, "path"), &t.path, "photo")?;
        let region = |name: &str, r: &Option<RegionTable>| {
            r.as_ref().map(|r| self.region(name, r)).transpose()
        };
        let water_mode = match t.water_mode.as_deref() {
            None | Some("replace") => WaterMode::Replace,
            Some("differential") => WaterMode::Differential,
            Some(other) => {
                return Err(self.error(
                    ("photo", None, "water_mode"),
                    format!("{}: must be \"replace\" or \"differential\"", quote(other)),
                ));
            }
        };
        Ok(PhotoSpec {
            path,
            water: region("water", &t.water)?,
            water_mode,
            foreground: region("foreground", &t.foreground)?,
            exposure_match: region("exposure_match", &t.exposure_match)?,
            output_width: output.and_then(|o| o.width),
            output_height: output.and_then(|o| o.height),
        })
    }

    fn region(&self, name: &str, t: &RegionTable) -> Result<RegionSpec, SceneError> {
        let table = format!("photo.{name}");
        let at = |key| (table.as_str(), None, key);
        if t.polygons.is_empty() && t.mask.is_none() {
            return Err(self.error(
                at("polygons"),
                "give polygons (rings of [u, v] photo pixels), a mask image, or both",
            ));
        }
        let mut vertices = 0;
        for (i, ring) in t.polygons.iter().enumerate() {
            if ring.len() < 3 {
                return Err(self.error(
                    at("polygons"),
                    format!(
                        "ring {i} has {} vertices; a ring needs at least 3",
                        ring.len()
                    ),
                ));
            }
            let outside = |p: &[f64; 2]| {
                !(p[0].abs() <= MAX_COORDINATE_PX && p[1].abs() <= MAX_COORDINATE_PX)
            };
            if let Some(j) = ring.iter().position(outside) {
                return Err(self.error(
                    at("polygons"),
                    format!(
                        "ring {i}, vertex {j}: coordinates must be finite numbers within \
                         ±{MAX_COORDINATE_PX} pixels, got [{}, {}]",
                        short(ring[j][0]),
                        short(ring[j][1])
                    ),
                ));
            }
            vertices += ring.len();
        }
        if vertices > MAX_REGION_VERTICES {
            return Err(self.error(
                at("polygons"),
                format!("{vertices} vertices in all; at most {MAX_REGION_VERTICES}"),
            ));
        }
        Ok(RegionSpec {
            field: table.clone(),
            polygons: t.polygons.clone(),
            mask: t
                .mask
                .as_deref()
                .map(|m| self.existing_file(at("mask"), m, "mask image"))
                .transpose()?,
        })
    }

    pub(super) fn mesh_role(&self, i: usize, role: Option<&str>) -> Result<MeshRole, SceneError> {
        match role {
            None | Some("proposed") => Ok(MeshRole::Proposed),
            Some("existing") => Ok(MeshRole::Existing),
            Some(other) => Err(self.error(
                ("mesh", Some(i), "role"),
                format!(
                    "expected \"proposed\" (new construction) or \"existing\", got {}",
                    quote(other)
                ),
            )),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::parse_scene;
    use std::path::Path;

    /// A scene folder in the system's temp directory, removed when dropped, so also when a
    /// test fails (the unwinding drops it).
    struct Folder(PathBuf);

    impl std::ops::Deref for Folder {
        type Target = Path;
        fn deref(&self) -> &Path {
            &self.0
        }
    }

    impl Drop for Folder {
        fn drop(&mut self) {
            let _ = std::fs::remove_dir_all(&self.0);
        }
    }

    /// A scene folder with a photo, a mask and a mesh file (the validator checks that they
    /// exist).
    fn folder(name: &str) -> Folder {
        let dir = std::env::temp_dir().join(format!(
            "aquatint-scene-photo-{name}-{}",
            std::process::id()
        ));
        std::fs::create_dir_all(&dir).unwrap();
        for f in ["site.jpg", "water.png", "pier.obj"] {
            std::fs::write(dir.join(f), b"x").unwrap();
        }
        Folder(dir)
    }

    const CAMERA: &str = "[camera]\nposition_m = [0, 0, 2]\nlook_at_m = [0, 10, 0]\n";

    fn parse(dir: &Path, text: &str) -> Result<crate::scene::Scene, SceneError> {
        parse_scene(&format!("{CAMERA}{text}"), &dir.join("scene.toml"))
    }

    #[test]
    fn a_photo_with_regions_is_read() {
        let dir = folder("ok");
        let scene = parse(
            &dir,
            "[output]\nwidth = 640\n[photo]\npath = \"site.jpg\"\n[photo.water]\npolygons = [[[0, 300], [640, 300], [640, 480]], [[1, 1], [2, 1], [2, 2]]]\nmask = \"water.png\"\n[photo.foreground]\nmask = \"water.png\"\n[[mesh]]\npath = \"pier.obj\"\nrole = \"existing\"\n",
        )
        .unwrap();
        let photo = scene.photo.unwrap();
        assert_eq!(photo.path, dir.join("site.jpg"));
        let water = photo.water.unwrap();
        assert_eq!(water.polygons.len(), 2);
        assert_eq!(water.polygons[0][1], [640.0, 300.0]);
        assert_eq!(water.mask, Some(dir.join("water.png")));
        assert!(photo.foreground.unwrap().polygons.is_empty());
        assert!(photo.exposure_match.is_none());
        assert_eq!((photo.output_width, photo.output_height), (Some(640), None));
        assert_eq!(scene.meshes[0].role, MeshRole::Existing);
    }

    #[test]
    fn a_mesh_is_proposed_unless_it_says_otherwise() {
        let dir = folder("role");
        let scene = parse(&dir, "[[mesh]]\npath = \"pier.obj\"\n").unwrap();
        assert_eq!(scene.meshes[0].role, MeshRole::Proposed);
        let err = parse(&dir, "[[mesh]]\npath = \"pier.obj\"\nrole = \"planned\"\n").unwrap_err();
        assert_eq!(err.field.as_deref(), Some("mesh[0].role"));
        assert_eq!(err.line, Some(6));
    }

    #[test]
    fn bad_regions_name_the_field_and_line() {
        let dir = folder("bad");
        let err = parse(
            &dir,
            "[photo]\npath = \"site.jpg\"\n[photo.water]\npolygons = [[[0, 0], [1, 0]]]\n",
        )
        .unwrap_err();
        assert_eq!(err.field.as_deref(), Some("photo.water.polygons"));
        assert_eq!(err.line, Some(7));
        assert!(err.message.contains("ring 0 has 2 vertices"), "{err}");
        let err = parse(
            &dir,
            "[photo]\npath = \"site.jpg\"\n[photo.water]\npolygons = [[[0, 0], [1e9, 0], [1, 1]]]\n",
        )
        .unwrap_err();
        assert!(err.message.contains("vertex 1"), "{err}");
        let err = parse(&dir, "[photo]\npath = \"site.jpg\"\n[photo.foreground]\n").unwrap_err();
        assert_eq!(err.field.as_deref(), Some("photo.foreground.polygons"));
        let err = parse(&dir, "[photo]\npath = \"missing.jpg\"\n").unwrap_err();
        assert_eq!(err.field.as_deref(), Some("photo.path"));
        assert!(err.message.contains("missing.jpg"), "{err}");
        let err = parse(
            &dir,
            "[photo]\npath = \"site.jpg\"\n[photo.water]\nmask = \"nope.png\"\n",
        )
        .unwrap_err();
        assert_eq!(err.field.as_deref(), Some("photo.water.mask"));
        let err = parse(
            &dir,
            "[photo]\npath = \"site.jpg\"\nwater_mask = \"x.png\"\n",
        )
        .unwrap_err();
        assert!(err.message.contains("water_mask"), "{err}");
    }
}
