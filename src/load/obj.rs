//! Wavefront OBJ (+ MTL) via `tobj`.
//!
//! `tobj` does the parsing; this file does what it does not: it resolves `mtllib` and
//! `map_Kd` paths, turns a missing material library into a warning, reports the line of a
//! syntax error (tobj's errors carry no position, so the reader counts the lines it hands
//! out), and checks beforehand the inputs on which tobj would index out of range or
//! overflow (relative face indices before the first vertex, `Kd` with fewer than three
//! numbers), so that no file can panic it.

use super::geometry_budget::GeometryTotal;
use super::paths::{self, Input, InputError, limits};
use super::reference::{inside_folder, inside_folder_from};
use super::texture::TextureDecoder;
use super::{LoadError, LoadOptions};
use crate::budget::MemoryBudget;
use crate::geometry::transform::UpAxis;
use crate::geometry::{Material, Mesh, Model, ModelStats, Texture, Wrap};
use glam::{DVec3, Vec2, Vec3};
use std::cell::RefCell;
use std::collections::HashMap;
use std::io::{self, BufRead, Read};
use std::panic::{self, AssertUnwindSafe};
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// Always these, never `tobj::LoadOptions::default()`, which sets every flag to false and
/// hands back quads as quads.
const TOBJ_OPTIONS: tobj::LoadOptions = tobj::LoadOptions {
    triangulate: true,
    single_index: true,
    ignore_points: true,
    ignore_lines: true,
};

/// Loads an OBJ file and the MTL libraries and textures it names, into site axes through
/// `options.obj_up_axis`. The libraries and textures must lie in the OBJ's folder, as a
/// glTF's buffers and images must lie in the glTF's (`load::reference`, `load::paths`).
pub(crate) fn load_obj(
    path: &Path,
    options: &LoadOptions,
    budget: &MemoryBudget,
) -> Result<Model, LoadError> {
    let bytes = paths::read_input(path, &Input::named("the file", limits::MESH), budget)
        .map_err(LoadError::Input)?;
    let counts = check_obj_text(path, &bytes)?;
    // tobj's own working memory, from the counts the text declares, before tobj runs: its
    // vertex arrays, the face list and the index map of `single_index`. The geometry that
    // stays is charged once tobj is done (below); this reservation ends with the load.
    let mut declared = GeometryTotal::default();
    declared.add(counts.vertices, counts.triangles, 1);
    declared.check_totals(path)?;
    let _parsing = budget
        .reserve(
            || {
                format!(
                    "parsing the OBJ ({} triangles, {} v/vt/vn lines)",
                    super::error::group(counts.triangles),
                    super::error::group(counts.vertices + counts.texcoords + counts.normals)
                )
            },
            counts.parse_bytes(),
        )
        .map_err(|source| LoadError::Budget {
            path: path.to_path_buf(),
            error: source,
        })?;

    let folder = model_folder(path);
    let warnings = RefCell::new(Vec::new());
    let libraries = RefCell::new(Vec::new());
    let mut reader = LineCountingReader::new(&bytes);
    let parsed = panic::catch_unwind(AssertUnwindSafe(|| {
        tobj::load_obj_buf(&mut reader, &TOBJ_OPTIONS, |mtl| {
            load_material_library(path, folder, mtl, budget, &libraries, &warnings)
        })
    }))
    .map_err(|payload| LoadError::Internal {
        path: path.to_path_buf(),
        message: super::panic_message(payload.as_ref()),
    })?;
    let (obj_models, obj_materials) = parsed.map_err(|e| LoadError::ObjSyntax {
        path: path.to_path_buf(),
        line: reader.current_line(),
        problem: describe_tobj_error(e),
    })?;
    // A failed library was already reported by the loader closure.
    let obj_materials = obj_materials.unwrap_or_default();

    // tobj's vertices and triangles are what the meshes will hold: charge them (and their
    // copies in the renderer) before converting anything.
    let mut geometry = GeometryTotal::default();
    for model in obj_models.iter().filter(|m| !m.mesh.indices.is_empty()) {
        geometry.instances += 1;
        geometry.add(
            (model.mesh.positions.len() / 3) as u64,
            (model.mesh.indices.len() / 3) as u64,
            1,
        );
    }
    geometry.charge(path, budget)?;

    let mut warnings = warnings.into_inner();
    let libraries = libraries.into_inner();
    let mut textures = TextureDecoder::new(options, budget);
    let mut materials = convert_materials(
        path,
        &obj_materials,
        &libraries,
        folder,
        budget,
        &mut textures,
        &mut warnings,
    );
    let mut referenced_files: Vec<PathBuf> = libraries.iter().map(|l| l.path.clone()).collect();
    for (m, library_folder) in obj_materials.iter().zip(
        libraries
            .iter()
            .flat_map(|l| std::iter::repeat_n(l.folder.as_str(), l.material_count)),
    ) {
        if let Some(name) = &m.diffuse_texture {
            let Ok(texture) = inside_folder_from(folder, library_folder, &texture_file_name(name))
            else {
                continue;
            };
            if texture.is_file() && !referenced_files.contains(&texture) {
                referenced_files.push(texture);
            }
        }
    }
    let mut default_material = None;
    let mut meshes = Vec::new();
    let mut vertices = 0;
    for model in &obj_models {
        let Some(mut mesh) = convert_mesh(path, model, &mut warnings)? else {
            continue;
        };
        mesh.material = match model.mesh.material_id {
            Some(i) if i < obj_materials.len() => i,
            _ => *default_material.get_or_insert_with(|| {
                materials.push(Material::default_grey());
                materials.len() - 1
            }),
        };
        if options.obj_up_axis != UpAxis::Z {
            mesh.transform(&options.obj_up_axis.site_from_source());
        }
        vertices += mesh.positions.len();
        meshes.push(mesh);
    }
    let triangles: usize = meshes.iter().map(|m| m.triangles.len()).sum();
    if triangles == 0 {
        return Err(LoadError::NoTriangles {
            path: path.to_path_buf(),
            detail: "; OBJ faces are `f` lines with three or more vertices".to_owned(),
        });
    }
    let stats = ModelStats {
        meshes: meshes.len(),
        primitives: meshes.len(),
        nodes: 0,
        vertices,
        instances: meshes.len(),
        triangles,
    };
    Ok(Model {
        source: path.to_path_buf(),
        meshes,
        materials,
        stats,
        warnings,
        referenced_files,
    })
}

/// The folder a model's references resolve in: its parent, `.` for a bare file name.
pub(super) fn model_folder(path: &Path) -> &Path {
    match path.parent() {
        Some(folder) if !folder.as_os_str().is_empty() => folder,
        _ => Path::new("."),
    }
}

/// A `BufRead` over bytes in memory that counts the newlines handed out, so that when tobj
/// fails on a line (it reads one line, parses it, and returns the error at once) the line
/// number is known.
struct LineCountingReader<'a> {
    bytes: &'a [u8],
    position: usize,
    newlines: usize,
}

impl<'a> LineCountingReader<'a> {
    fn new(bytes: &'a [u8]) -> Self {
        LineCountingReader {
            bytes,
            position: 0,
            newlines: 0,
        }
    }

    /// 1-based number of the line the last byte handed out belongs to.
    fn current_line(&self) -> usize {
        match self.position.checked_sub(1).map(|i| self.bytes[i]) {
            Some(b'\n') => self.newlines,
            _ => self.newlines + 1,
        }
    }
}

impl Read for LineCountingReader<'_> {
    fn read(&mut self, buf: &mut [u8]) -> io::Result<usize> {
        let available = self.fill_buf()?;
        let n = available.len().min(buf.len());
        buf[..n].copy_from_slice(&available[..n]);
        self.consume(n);
        Ok(n)
    }
}

impl BufRead for LineCountingReader<'_> {
    fn fill_buf(&mut self) -> io::Result<&[u8]> {
        Ok(&self.bytes[self.position..])
    }

    fn consume(&mut self, amount: usize) {
        let end = (self.position + amount).min(self.bytes.len());
        self.newlines += self.bytes[self.position..end]
            .iter()
            .filter(|&&b| b == b'\n')
            .count();
        self.position = end;
    }
}

/// Numbered lines of a text, split on `\n` (a trailing `\r` is whitespace to the parsers).
/// Lines that are not UTF-8 are skipped here; tobj reports them.
fn numbered_lines(bytes: &[u8]) -> impl Iterator<Item = (usize, &str)> {
    bytes
        .split(|&b| b == b'\n')
        .enumerate()
        .filter_map(|(i, line)| Some((i + 1, std::str::from_utf8(line).ok()?)))
}

/// Checks what tobj does not, or checks only after the object is finished (so that its
/// error could not name the line), or would panic on: non-finite numbers, face indices out
/// of range (tobj resolves relative indices with unchecked arithmetic), empty faces, and
/// vertex colours given for some vertices but not others.
/// What an OBJ's text declares, counted before tobj parses it.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
struct ObjCounts {
    vertices: u64,
    texcoords: u64,
    normals: u64,
    /// Triangles after fan triangulation: a face of n corners gives n − 2.
    triangles: u64,
}

impl ObjCounts {
    /// An upper bound of tobj's peak while it parses (tobj 4, `triangulate` and
    /// `single_index`, f64): per `v`/`vt`/`vn` line its own array (up to 48 bytes with a
    /// vertex colour); per triangle up to three new unified vertices (position, normal, uv
    /// and colour, 88 bytes each), its indices (12), its face record (about 72) and the
    /// unifying map's entries (about 96).
    fn parse_bytes(&self) -> u64 {
        const PER_LINE: u64 = 48;
        const PER_TRIANGLE: u64 = 3 * 88 + 12 + 72 + 96;
        (self.vertices + self.texcoords + self.normals)
            .saturating_mul(PER_LINE)
            .saturating_add(self.triangles.saturating_mul(PER_TRIANGLE))
    }
}

fn check_obj_text(path: &Path, bytes: &[u8]) -> Result<ObjCounts, LoadError> {
    let syntax = |line: usize, problem: String| LoadError::ObjSyntax {
        path: path.to_path_buf(),
        line,
        problem,
    };
    // Positive indices may refer forward (tobj resolves them when the object ends), so they
    // are checked against the totals; relative ones against the counts so far.
    let mut totals = [0usize; 3];
    for (_, line) in numbered_lines(bytes) {
        match line.split_whitespace().next() {
            Some("v") => totals[0] += 1,
            Some("vt") => totals[1] += 1,
            Some("vn") => totals[2] += 1,
            _ => {}
        }
    }
    let mut so_far = [0usize; 3];
    let mut triangles = 0u64;
    let mut first_vertex_has_colour = None;
    for (number, line) in numbered_lines(bytes) {
        let mut words = line.split_whitespace();
        let keyword = words.next();
        let kind = match keyword {
            Some("v") => 0,
            Some("vt") => 1,
            Some("vn") => 2,
            Some("f") => {
                let corners = check_face(words, &totals, &so_far).map_err(|p| syntax(number, p))?;
                triangles = triangles.saturating_add(corners.saturating_sub(2) as u64);
                continue;
            }
            _ => continue,
        };
        so_far[kind] += 1;
        let numbers: Vec<f64> = words.map_while(|w| w.parse().ok()).collect();
        if numbers.iter().any(|x| !x.is_finite()) {
            return Err(syntax(
                number,
                format!("non-finite number in `{}` line", keyword.unwrap_or("")),
            ));
        }
        if kind == 0 {
            let has_colour = numbers.len() >= 6;
            if *first_vertex_has_colour.get_or_insert(has_colour) != has_colour {
                return Err(syntax(
                    number,
                    "vertex colours (`v x y z r g b`) must be given for all vertices or none"
                        .to_owned(),
                ));
            }
        }
    }
    Ok(ObjCounts {
        vertices: totals[0] as u64,
        texcoords: totals[1] as u64,
        normals: totals[2] as u64,
        triangles,
    })
}

/// Checks the `v/vt/vn` references of one `f` line; returns its number of corners.
fn check_face<'a>(
    corners: impl Iterator<Item = &'a str>,
    totals: &[usize; 3],
    so_far: &[usize; 3],
) -> Result<usize, String> {
    const WHAT: [&str; 3] = ["vertex", "texture coordinate", "normal"];
    const PLURAL: [&str; 3] = ["vertices", "texture coordinates", "normals"];
    let mut count = 0;
    for corner in corners {
        count += 1;
        for (kind, field) in corner.split('/').enumerate().take(3) {
            // Unparsable fields are tobj's to report (as a face parse error).
            let Ok(index) = field.parse::<i64>() else {
                continue;
            };
            // tobj silently drops positive vt and vn references when the file has none of
            // them (`f 1//1` without any `vn`): refused like any other reference out of
            // range, since the file is not what its writer meant.
            let valid = if index > 0 {
                index.unsigned_abs() <= totals[kind] as u64
            } else {
                index < 0 && index.unsigned_abs() <= so_far[kind] as u64
            };
            if !valid {
                return Err(format!(
                    "face refers to {} {index}, but the file has {} {}{}",
                    WHAT[kind],
                    totals[kind],
                    PLURAL[kind],
                    if index < 0 {
                        format!(" ({} before this line)", so_far[kind])
                    } else {
                        String::new()
                    }
                ));
            }
        }
    }
    if count == 0 {
        return Err("face has no vertices".to_owned());
    }
    Ok(count)
}

/// Where one MTL file's materials came from, so that `map_Kd` resolves against its folder.
struct MaterialLibrary {
    path: PathBuf,
    /// Its folder relative to the OBJ's, `/`-separated ("" for the OBJ's own folder).
    folder: String,
    material_count: usize,
}

/// The material loader handed to tobj: reads one `mtllib` (a path relative to the OBJ's
/// folder, and inside it), or warns and yields nothing.
fn load_material_library(
    obj_path: &Path,
    obj_folder: &Path,
    name: &Path,
    budget: &MemoryBudget,
    libraries: &RefCell<Vec<MaterialLibrary>>,
    warnings: &RefCell<Vec<String>>,
) -> tobj::MTLLoadResult {
    let warn = |text: String| warnings.borrow_mut().push(text);
    let name_text = name.to_string_lossy();
    let mtl_path = match inside_folder(obj_folder, &name_text) {
        Ok(p) => p,
        Err(reason) => {
            warn(format!(
                "{}: material library {} is refused: {reason}; its materials are drawn in the \
                 default grey",
                obj_path.display(),
                crate::messages::quote(&name_text)
            ));
            return Err(tobj::LoadError::OpenFileFailed);
        }
    };
    let mtl_path = mtl_path.as_path();
    let input = Input::referenced("material library", obj_folder, limits::TEXT);
    let bytes = match paths::read_input(mtl_path, &input, budget) {
        Ok(bytes) => bytes,
        Err(e) => {
            warn(format!(
                "{}: {}; its materials are drawn in the default grey",
                obj_path.display(),
                describe_input_error(&e)
            ));
            return Err(tobj::LoadError::OpenFileFailed);
        }
    };
    if let Some((line, problem)) = find_mtl_problem(&bytes) {
        warn(format!(
            "{}: material library {} line {line}: {problem}; its materials are drawn in the \
             default grey",
            obj_path.display(),
            mtl_path.display()
        ));
        return Err(tobj::LoadError::MaterialParseError);
    }
    let mut reader = LineCountingReader::new(&bytes);
    match tobj::load_mtl_buf(&mut reader) {
        Ok((materials, names)) => {
            libraries.borrow_mut().push(MaterialLibrary {
                path: mtl_path.to_path_buf(),
                folder: mtl_path
                    .parent()
                    .and_then(|p| p.strip_prefix(obj_folder).ok())
                    .map(|p| p.to_string_lossy().replace('\\', "/"))
                    .unwrap_or_default(),
                material_count: materials.len(),
            });
            Ok((materials, names))
        }
        Err(e) => {
            warn(format!(
                "{}: material library {} line {}: {}; its materials are drawn in the default \
                 grey",
                obj_path.display(),
                mtl_path.display(),
                reader.current_line(),
                describe_tobj_error(e)
            ));
            Err(e)
        }
    }
}

/// tobj unwraps when a colour statement has fewer than three numbers; find that first.
fn find_mtl_problem(bytes: &[u8]) -> Option<(usize, String)> {
    numbered_lines(bytes).find_map(|(number, line)| {
        let mut words = line.split_whitespace();
        let keyword = words.next()?;
        let colour = matches!(keyword, "Ka" | "Kd" | "Ks" | "Ke");
        (colour && words.count() < 3)
            .then(|| (number, format!("`{keyword}` needs three numbers (r g b)")))
    })
}

/// An input-policy refusal of a referenced file, for a warning (it starts with the file).
fn describe_input_error(e: &InputError) -> String {
    e.to_string()
}

fn describe_tobj_error(e: tobj::LoadError) -> String {
    match e {
        tobj::LoadError::ReadError => "cannot read the line (is the file UTF-8 text?)".to_owned(),
        other => other.to_string(),
    }
}

/// tobj materials → ours, in the same order, so tobj's `material_id` indexes both.
fn convert_materials(
    obj_path: &Path,
    obj_materials: &[tobj::Material],
    libraries: &[MaterialLibrary],
    obj_folder: &Path,
    budget: &MemoryBudget,
    decoder: &mut TextureDecoder,
    warnings: &mut Vec<String>,
) -> Vec<Material> {
    // tobj appends each library's materials in load order.
    let mut folders = libraries
        .iter()
        .flat_map(|l| std::iter::repeat_n(l.folder.as_str(), l.material_count));
    let mut textures: HashMap<PathBuf, Option<Arc<Texture>>> = HashMap::new();
    obj_materials
        .iter()
        .map(|m| {
            let folder = folders.next().unwrap_or("");
            let texture = m.diffuse_texture.as_deref().and_then(|name| {
                let name = texture_file_name(name);
                let texture_path = match inside_folder_from(obj_folder, folder, &name) {
                    Ok(p) => p,
                    Err(reason) => {
                        warnings.push(format!(
                            "{}: texture {} of material {} is refused: {reason}",
                            obj_path.display(),
                            crate::messages::quote(&name),
                            crate::messages::quote(&m.name)
                        ));
                        return None;
                    }
                };
                textures
                    .entry(texture_path.clone())
                    .or_insert_with(|| {
                        let file = TextureFile {
                            obj_path,
                            obj_folder,
                            material: &m.name,
                            path: &texture_path,
                        };
                        load_texture_file(&file, budget, decoder, warnings)
                    })
                    .clone()
            });
            // Without Kd, a textured material shows its texture as is; an untextured one
            // gets the default grey. A non-finite Kd (`nan`, `inf` parse as numbers) is
            // treated as absent, with a warning, as glTF's non-finite baseColorFactor is.
            let kd = m.diffuse.filter(|kd| {
                let finite = kd.iter().all(|c| (*c as f32).is_finite());
                if !finite {
                    warnings.push(format!(
                        "{}: material {}: non-finite Kd {} {} {} ignored",
                        obj_path.display(),
                        crate::messages::quote(&m.name),
                        crate::messages::short(kd[0]),
                        crate::messages::short(kd[1]),
                        crate::messages::short(kd[2])
                    ));
                }
                finite
            });
            let base_colour = match kd {
                Some(kd) => Vec3::new(kd[0] as f32, kd[1] as f32, kd[2] as f32),
                None if texture.is_some() => Vec3::ONE,
                None => Material::default_grey().base_colour,
            };
            Material {
                name: m.name.clone(),
                base_colour,
                base_colour_texture: texture,
            }
        })
        .collect()
}

/// The file name in a `map_Kd` statement: options such as `-s 1 1 1` come first and the
/// name last; Windows exporters write backslashes.
fn texture_file_name(statement: &str) -> String {
    let name = if statement.starts_with('-') {
        statement.split_whitespace().last().unwrap_or(statement)
    } else {
        statement
    };
    name.replace('\\', "/")
}

/// A `map_Kd` file to load, with what the messages name.
struct TextureFile<'a> {
    obj_path: &'a Path,
    obj_folder: &'a Path,
    material: &'a str,
    path: &'a Path,
}

fn load_texture_file(
    file: &TextureFile,
    budget: &MemoryBudget,
    decoder: &mut TextureDecoder,
    warnings: &mut Vec<String>,
) -> Option<Arc<Texture>> {
    let input = Input::referenced("texture", file.obj_folder, limits::IMAGE);
    let decoded = paths::read_input(file.path, &input, budget)
        .map_err(|e| e.to_string())
        .and_then(|bytes| {
            let name = format!("texture {}", file.path.display());
            decoder
                .decode(&name, &bytes, Wrap::Repeat, Wrap::Repeat)
                .map_err(|e| e.to_string())
        });
    for warning in decoder.take_warnings() {
        warnings.push(format!("{}: {warning}", file.obj_path.display()));
    }
    match decoded {
        Ok(texture) => Some(Arc::new(texture)),
        Err(e) => {
            warnings.push(format!(
                "{}: texture {} of material {} is not used: {e}",
                file.obj_path.display(),
                file.path.display(),
                crate::messages::quote(file.material)
            ));
            None
        }
    }
}

/// One tobj model → one mesh (material not yet set), or `None` when it has no triangles.
fn convert_mesh(
    path: &Path,
    model: &tobj::Model,
    warnings: &mut Vec<String>,
) -> Result<Option<Mesh>, LoadError> {
    let m = &model.mesh;
    if m.indices.is_empty() {
        return Ok(None);
    }
    let bad = |problem: String| LoadError::BadGeometry {
        path: path.to_path_buf(),
        mesh: format!("object {:?}", model.name),
        problem,
    };
    let positions: Vec<DVec3> = m
        .positions
        .chunks_exact(3)
        .map(|p| DVec3::new(p[0], p[1], p[2]))
        .collect();
    if positions.iter().any(|p| !p.is_finite()) {
        return Err(bad("non-finite vertex position".to_owned()));
    }
    let n = positions.len();
    if !m.indices.len().is_multiple_of(3) {
        return Err(bad("face indices are not whole triangles".to_owned()));
    }
    if let Some(&i) = m.indices.iter().find(|&&i| i as usize >= n) {
        return Err(bad(format!("index {i} out of range ({n} vertices)")));
    }
    let triangles = m
        .indices
        .chunks_exact(3)
        .map(|t| [t[0], t[1], t[2]])
        .collect();

    let mut partial = |attribute: &str| {
        warnings.push(format!(
            "{}: object {:?} gives {attribute} for some vertices only; they are ignored",
            path.display(),
            model.name
        ));
    };
    let normals = match m.normals.len() {
        0 => None,
        len if len == 3 * n => Some(
            m.normals
                .chunks_exact(3)
                .map(|v| Vec3::new(v[0] as f32, v[1] as f32, v[2] as f32).normalize_or_zero())
                .collect(),
        ),
        _ => {
            partial("normals");
            None
        }
    };
    // OBJ puts v = 0 at the bottom of the image; ours (glTF's) at the top.
    let uvs = match m.texcoords.len() {
        0 => None,
        len if len == 2 * n => Some(
            m.texcoords
                .chunks_exact(2)
                .map(|t| Vec2::new(t[0] as f32, 1.0 - t[1] as f32))
                .collect(),
        ),
        _ => {
            partial("texture coordinates");
            None
        }
    };
    let colours = match m.vertex_color.len() {
        0 => None,
        len if len == 3 * n => Some(
            m.vertex_color
                .chunks_exact(3)
                .map(|c| Vec3::new(c[0] as f32, c[1] as f32, c[2] as f32))
                .collect(),
        ),
        _ => {
            partial("vertex colours");
            None
        }
    };
    Ok(Some(Mesh {
        name: model.name.clone(),
        positions,
        normals,
        uvs,
        colours,
        triangles,
        material: 0,
    }))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn line_counter_names_the_line_being_parsed() {
        let text = b"v 0 0 0\nv 1 0 0\nf 1 2 x\n";
        let mut r = LineCountingReader::new(text);
        let mut line = String::new();
        for expected in 1..=3 {
            line.clear();
            r.read_line(&mut line).expect("in memory");
            assert_eq!(r.current_line(), expected);
        }
        // Without a final newline the last line still counts.
        let mut r = LineCountingReader::new(b"a\nb");
        let mut s = String::new();
        r.read_to_string(&mut s).expect("in memory");
        assert_eq!(r.current_line(), 2);
    }

    #[test]
    fn relative_indices_before_the_first_vertex_are_caught() {
        let err = check_obj_text(
            Path::new("t.obj"),
            b"v 0 0 0\nf -1 -2 -3\nv 1 1 1\nv 2 2 2\n",
        )
        .expect_err("-2 precedes the file's vertices");
        assert!(matches!(err, LoadError::ObjSyntax { line: 2, .. }), "{err}");
    }

    #[test]
    fn texture_names_drop_options_and_backslashes() {
        assert_eq!(texture_file_name("-s 1 1 1 tex\\wood.png"), "tex/wood.png");
        assert_eq!(texture_file_name("my wood.png"), "my wood.png");
    }

    #[test]
    fn short_colour_statement_is_found_before_tobj_unwraps_it() {
        assert_eq!(
            find_mtl_problem(b"newmtl a\nKd 0.5 0.5\n").map(|p| p.0),
            Some(2)
        );
        assert_eq!(find_mtl_problem(b"newmtl a\nKd 0.5 0.5 0.5\n"), None);
    }
}
