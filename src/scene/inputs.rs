//! Every file a scene makes the renderer read, named by the field that names it: the list
//! the render's sidecar hashes, so that a montage can be shown to come from these inputs.

use super::Scene;
use std::path::PathBuf;

/// One input file and the scene field that names it.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct InputFile {
    /// `mesh[0].path`, `photo.water.mask`, …
    pub field: String,
    pub path: PathBuf,
}

impl Scene {
    /// The files the scene names, in the order of the file's tables. Files a mesh refers to
    /// itself (an OBJ's MTL and textures, a glTF's buffers and images) are the loader's to
    /// list (`Model::referenced_files`); the bottom albedo map's world file is listed here,
    /// since the scene implies it.
    pub fn input_files(&self) -> Vec<InputFile> {
        let mut files = Vec::new();
        let mut push = |field: String, path: &PathBuf| {
            files.push(InputFile {
                field,
                path: path.clone(),
            })
        };
        for mesh in &self.meshes {
            push(format!("{}.path", mesh.field), &mesh.path);
        }
        if let Some(b) = &self.bathymetry {
            push("bathymetry.soundings".to_owned(), &b.soundings);
            if let Some(s) = &b.shoreline {
                push("bathymetry.shoreline".to_owned(), s);
            }
        }
        if let Some(map) = &self.bottom.albedo_map {
            push("bottom.albedo_map".to_owned(), map);
            let world = ["pgw", "pngw", "jgw", "jpgw", "wld"]
                .iter()
                .map(|e| map.with_extension(e))
                .find(|p| p.is_file());
            if let Some(world) = world {
                push("bottom.albedo_map (world file)".to_owned(), &world);
            }
        }
        if let Some(photo) = &self.photo {
            push("photo.path".to_owned(), &photo.path);
            for region in [&photo.water, &photo.foreground, &photo.exposure_match]
                .into_iter()
                .flatten()
            {
                if let Some(mask) = &region.mask {
                    push(format!("{}.mask", region.field), mask);
                }
            }
        }
        files
    }
}
