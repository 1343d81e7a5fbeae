//! glTF 2.0 (`.gltf` with external or data-URI buffers, and binary `.glb`) via the `gltf`
//! crate, without its `import` feature.
//!
//! `import` would decode every image up front, panic on bad percent-encoding and follow any
//! URI, including `../` out of the model's folder. So this file reads the bytes itself,
//! checks `extensionsRequired` (to say *which* extension is missing and how to re-export),
//! resolves buffers and images itself inside the model's folder, and checks every accessor
//! it reads against its buffer before handing it to the crate's reader, whose range
//! arithmetic is unchecked (as is one index in gltf-json's own validation, checked here
//! first). The whole load still runs behind `catch_unwind`, as a guard for what the checks
//! miss.
//!
//! Node transforms are composed in f64: exporters put georeferenced offsets into node
//! translations, where f32 arithmetic would lose decimetres.

use super::geometry_budget::GeometryTotal;
use super::json_cost;
use super::paths::{self, Input, InputError, limits};
use super::texture::TextureDecoder;
use super::{LoadError, LoadOptions};
use crate::budget::MemoryBudget;
use crate::geometry::transform::site_from_gltf;
use crate::geometry::{Material, Mesh, Model, ModelStats, Texture, Wrap};
use base64::Engine as _;
use glam::{DMat4, DQuat, DVec3, Vec2, Vec3};
use gltf::accessor::{DataType, Dimensions};
use gltf::mesh::Mode;
use gltf::{Gltf, Semantic};
use std::borrow::Cow;
use std::collections::HashMap;
use std::panic::{self, AssertUnwindSafe};
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// Accessors without a bufferView (sparse ones over implicit zeros) are backed by no data,
/// so their `count` alone would size an allocation; refuse counts beyond this.
const MAX_UNBACKED_ELEMENTS: usize = 1 << 24;

/// Loads a `.gltf` or `.glb` file into site axes.
pub(crate) fn load_gltf(
    path: &Path,
    options: &LoadOptions,
    budget: &MemoryBudget,
) -> Result<Model, LoadError> {
    let bytes = paths::read_input(path, &Input::named("the file", limits::MESH), budget)
        .map_err(LoadError::Input)?;
    panic::catch_unwind(AssertUnwindSafe(|| {
        load_gltf_bytes(path, &bytes, options, budget)
    }))
    .unwrap_or_else(|payload| {
        Err(LoadError::Internal {
            path: path.to_path_buf(),
            message: super::panic_message(payload.as_ref()),
        })
    })
}

fn load_gltf_bytes(
    path: &Path,
    bytes: &[u8],
    options: &LoadOptions,
    budget: &MemoryBudget,
) -> Result<Model, LoadError> {
    // The JSON document in memory: serde's structs for every node, mesh and accessor are many
    // times their text (`"nodes":[{},{},…]` is 3 bytes a node). Held while the model loads.
    let json = if bytes.starts_with(b"glTF") && bytes.len() >= 20 {
        // GLB: the JSON chunk follows the 12-byte header and its own 8-byte chunk header.
        let length = u32::from_le_bytes([bytes[12], bytes[13], bytes[14], bytes[15]]) as usize;
        &bytes[20..20usize.saturating_add(length).min(bytes.len())]
    } else {
        bytes
    };
    let _document = budget
        .reserve(
            || "parsing the glTF JSON document".to_owned(),
            json_cost::parsed_bytes(json, json_cost::GLTF),
        )
        .map_err(|error| LoadError::Budget {
            path: path.to_path_buf(),
            error,
        })?;
    let gltf = parse(path, bytes)?;
    // Before a buffer is read or a vertex decoded: what the accessors declare, times the
    // nodes that draw them, must fit (reproducer 2 of issue #15: 610 bytes declaring 67
    // million vertices).
    declared_geometry(&gltf.document).charge(path, budget)?;
    let folder = super::obj::model_folder(path);
    let buffers = resolve_buffers(path, folder, &gltf, budget)?;
    let mut loader = SceneLoader {
        path,
        folder,
        document: &gltf.document,
        buffers: &buffers,
        budget,
        textures: TextureDecoder::new(options, budget),
        warnings: Vec::new(),
        materials: Vec::new(),
        material_slots: HashMap::new(),
        decoded_images: HashMap::new(),
        rewrapped_textures: HashMap::new(),
        primitive_meshes: HashMap::new(),
        skipped_primitives: 0,
    };
    let placed = loader.place_scene()?;
    let SceneLoader {
        mut warnings,
        materials,
        skipped_primitives,
        ..
    } = loader;
    if skipped_primitives > 0 {
        warnings.push(format!(
            "{}: {skipped_primitives} point or line primitive(s) skipped; only triangles are \
             drawn",
            path.display()
        ));
    }
    let triangles: usize = placed.meshes.iter().map(|m| m.triangles.len()).sum();
    if triangles == 0 {
        return Err(LoadError::NoTriangles {
            path: path.to_path_buf(),
            detail: if skipped_primitives > 0 {
                format!("; {skipped_primitives} point or line primitive(s) were skipped")
            } else {
                String::new()
            },
        });
    }
    let document = &gltf.document;
    let stats = ModelStats {
        meshes: document.meshes().len(),
        primitives: document.meshes().map(|m| m.primitives().len()).sum(),
        nodes: document.nodes().len(),
        vertices: document
            .meshes()
            .flat_map(|m| m.primitives())
            .filter_map(|p| p.get(&Semantic::Positions))
            .map(|a| a.count())
            .sum(),
        instances: placed.instances,
        triangles,
    };
    Ok(Model {
        source: path.to_path_buf(),
        meshes: placed.meshes,
        materials,
        stats,
        warnings,
        referenced_files: referenced_files(folder, document),
    })
}

// ---------------------------------------------------------------------------------------
// Parsing and validation
// ---------------------------------------------------------------------------------------

/// JSON or GLB → a validated document, refusing unsupported required extensions by name.
fn parse(path: &Path, bytes: &[u8]) -> Result<Gltf, LoadError> {
    let syntax = |problem: String| LoadError::GltfSyntax {
        path: path.to_path_buf(),
        problem,
    };
    if bytes.is_empty() {
        return Err(syntax("the file is empty".to_owned()));
    }
    if bytes.starts_with(b"glTF") {
        check_glb_header(bytes).map_err(syntax)?;
    } else {
        // A glTF 1.0 file would fail below with a confusing complaint about its layout.
        check_json_version(bytes).map_err(syntax)?;
    }
    let unvalidated =
        Gltf::from_slice_without_validation(bytes).map_err(|e| syntax(describe(e)))?;
    check_version(&unvalidated.as_json().asset.version).map_err(syntax)?;
    // Before validation, which would only say "Unsupported" at a JSON path.
    if let Some(extension) = unvalidated
        .extensions_required()
        .find(|e| !gltf::json::extensions::ENABLED_EXTENSIONS.contains(e))
    {
        return Err(LoadError::UnsupportedExtension {
            path: path.to_path_buf(),
            extension: extension.to_owned(),
        });
    }
    check_position_indices(unvalidated.as_json()).map_err(syntax)?;
    // `Document::validate` is private to the crate; `from_json` is the public way in, and
    // spares parsing the bytes a second time.
    let Gltf { document, blob } = unvalidated;
    let document =
        gltf::Document::from_json(document.into_json()).map_err(|e| syntax(describe(e)))?;
    Ok(Gltf { document, blob })
}

/// `asset.version` of a glTF JSON file, read before the document is parsed as glTF 2.0.
fn check_json_version(bytes: &[u8]) -> Result<(), String> {
    #[derive(serde::Deserialize)]
    struct Asset {
        version: Option<serde_json::Value>,
    }
    #[derive(serde::Deserialize)]
    struct Peek {
        asset: Option<Asset>,
    }
    // Unreadable JSON is the full parser's to report.
    let Ok(peek) = serde_json::from_slice::<Peek>(bytes) else {
        return Ok(());
    };
    match peek.asset.and_then(|a| a.version) {
        Some(serde_json::Value::String(version)) => check_version(&version),
        Some(other) => Err(format!(
            "asset.version is {}, not a version string such as \"2.0\"",
            crate::messages::quote(&other.to_string())
        )),
        None => Ok(()),
    }
}

/// glTF 1.0 is a different format (techniques and shaders, meshes keyed by name), not an
/// older glTF 2.0: refuse anything but major version 2.
fn check_version(version: &str) -> Result<(), String> {
    let major = version.split('.').next().unwrap_or("");
    if major == "2" {
        return Ok(());
    }
    Err(format!(
        "asset.version is {}; only glTF 2.0 is supported (glTF 1.0 is a different format: \
         convert the file to glTF 2.0 first, e.g. with the Khronos glTF-Pipeline or Blender)",
        crate::messages::quote(version)
    ))
}

/// The geometry the document declares after instancing: every primitive's POSITION and
/// index counts times the nodes of the scene that draw its mesh, walked like
/// [`SceneLoader::place_scene`] walks it (a node reached twice counts once; the walk that
/// places the meshes refuses it).
fn declared_geometry(document: &gltf::Document) -> GeometryTotal {
    let nodes: Vec<gltf::Node> = document.nodes().collect();
    let mut instances = vec![0u64; document.meshes().len()];
    let mut visited = vec![false; nodes.len()];
    let mut stack = scene_roots(document, &nodes);
    while let Some(index) = stack.pop() {
        if std::mem::replace(&mut visited[index], true) {
            continue;
        }
        if let Some(mesh) = nodes[index].mesh() {
            instances[mesh.index()] += 1;
        }
        stack.extend(nodes[index].children().map(|c| c.index()));
    }
    let mut total = GeometryTotal {
        instances: instances.iter().sum(),
        ..GeometryTotal::default()
    };
    for mesh in document.meshes() {
        let drawn = instances[mesh.index()];
        if drawn == 0 {
            continue;
        }
        for primitive in mesh.primitives() {
            let vertices = primitive
                .get(&Semantic::Positions)
                .map_or(0, |a| a.count() as u64);
            let corners = primitive.indices().map_or(vertices, |a| a.count() as u64);
            let triangles = match primitive.mode() {
                Mode::Triangles => corners / 3,
                Mode::TriangleStrip | Mode::TriangleFan => corners.saturating_sub(2),
                _ => continue,
            };
            total.add(vertices, triangles, drawn);
        }
    }
    total
}

/// The nodes the scene starts from: the default scene's, else the first scene's, else
/// every node that is no other's child.
fn scene_roots(document: &gltf::Document, nodes: &[gltf::Node]) -> Vec<usize> {
    match document
        .default_scene()
        .or_else(|| document.scenes().next())
    {
        Some(scene) => scene.nodes().map(|n| n.index()).collect(),
        None => {
            let mut is_child = vec![false; nodes.len()];
            for child in nodes.iter().flat_map(|n| n.children()) {
                is_child[child.index()] = true;
            }
            (0..nodes.len()).filter(|&i| !is_child[i]).collect()
        }
    }
}

/// gltf-json's validation reads the POSITION accessor of each primitive (for its min/max)
/// by indexing, before it checks that the index exists; check it first.
fn check_position_indices(root: &gltf::json::Root) -> Result<(), String> {
    let position = gltf::json::validation::Checked::Valid(gltf::json::mesh::Semantic::Positions);
    for (m, mesh) in root.meshes.iter().enumerate() {
        for (p, primitive) in mesh.primitives.iter().enumerate() {
            if let Some(accessor) = primitive.attributes.get(&position)
                && accessor.value() >= root.accessors.len()
            {
                return Err(format!(
                    "invalid glTF: meshes[{m}].primitives[{p}].attributes.POSITION refers to \
                     accessor {}, but the file has {}",
                    accessor.value(),
                    root.accessors.len()
                ));
            }
        }
    }
    Ok(())
}

/// The checks `gltf`'s GLB reader does with unchecked arithmetic (a declared length below
/// the header size underflows).
fn check_glb_header(bytes: &[u8]) -> Result<(), String> {
    const HEADER: usize = 12;
    const CHUNK_HEADER: usize = 8;
    let word = |at: usize| {
        bytes
            .get(at..at + 4)
            .map(|w| u32::from_le_bytes([w[0], w[1], w[2], w[3]]) as usize)
    };
    let (Some(version), Some(length)) = (word(4), word(8)) else {
        return Err(format!(
            "truncated GLB: {} bytes, shorter than the 12-byte header",
            bytes.len()
        ));
    };
    if version != 2 {
        return Err(format!("GLB version {version}; only glTF 2.0 is supported"));
    }
    if length < HEADER + CHUNK_HEADER {
        return Err(format!(
            "GLB header declares a total length of {length} bytes, too short for a JSON chunk"
        ));
    }
    if length > bytes.len() {
        return Err(format!(
            "truncated GLB: the header declares {length} bytes but the file has {}",
            bytes.len()
        ));
    }
    Ok(())
}

/// A `gltf::Error` as one line of text.
fn describe(error: gltf::Error) -> String {
    match error {
        gltf::Error::Binary(e) => format!("not a valid GLB file: {e}"),
        gltf::Error::Deserialize(e) => format!("invalid glTF JSON: {e}"),
        gltf::Error::Io(e) => format!("read error: {e}"),
        gltf::Error::Validation(problems) => {
            const SHOWN: usize = 5;
            let mut text = problems
                .iter()
                .take(SHOWN)
                .map(|(at, problem)| format!("{at}: {problem}"))
                .collect::<Vec<_>>()
                .join("; ");
            if problems.len() > SHOWN {
                text.push_str(&format!("; and {} more", problems.len() - SHOWN));
            }
            format!("invalid glTF: {text}")
        }
        #[allow(unreachable_patterns)] // the variants of the `import` feature
        other => other.to_string(),
    }
}

// ---------------------------------------------------------------------------------------
// Buffers and URIs
// ---------------------------------------------------------------------------------------

/// Every buffer's bytes, from the GLB BIN chunk, a data URI or a file beside the model,
/// each at least as long as its declared byteLength.
fn resolve_buffers<'g>(
    path: &Path,
    folder: &Path,
    gltf: &'g Gltf,
    budget: &MemoryBudget,
) -> Result<Vec<Cow<'g, [u8]>>, LoadError> {
    gltf.document
        .buffers()
        .map(|buffer| {
            let index = buffer.index();
            let what = format!("buffer {index}");
            let data: Cow<[u8]> = match buffer.source() {
                gltf::buffer::Source::Bin => match gltf.blob.as_deref() {
                    Some(blob) => Cow::Borrowed(blob),
                    None => {
                        return Err(LoadError::GltfSyntax {
                            path: path.to_path_buf(),
                            problem: format!(
                                "{what} has no uri, and the file has no GLB BIN chunk"
                            ),
                        });
                    }
                },
                gltf::buffer::Source::Uri(uri) => Cow::Owned(
                    read_uri(folder, uri, &what, limits::MESH, budget)
                        .map_err(|e| e.into_error(path, what, uri))?,
                ),
            };
            if data.len() < buffer.length() {
                return Err(LoadError::BufferTooShort {
                    path: path.to_path_buf(),
                    buffer: index,
                    declared: buffer.length(),
                    actual: data.len(),
                });
            }
            Ok(data)
        })
        .collect()
}

/// Why the bytes behind a URI were not read.
enum UriError {
    /// Refused without touching the filesystem.
    Refused(String),
    /// A file the input policy refused or could not read (outside the folder through a
    /// symlink, not a regular file, too large, unreadable).
    Input(InputError),
}

impl UriError {
    fn into_error(self, path: &Path, what: String, uri: &str) -> LoadError {
        match self {
            UriError::Refused(reason) => LoadError::RefusedUri {
                path: path.to_path_buf(),
                what,
                uri: uri.to_owned(),
                reason,
            },
            UriError::Input(source) => LoadError::Referenced {
                path: path.to_path_buf(),
                source,
            },
        }
    }

    fn describe(&self, uri: &str) -> String {
        match self {
            UriError::Refused(reason) => {
                format!("URI {} is refused: {reason}", crate::messages::quote(uri))
            }
            UriError::Input(e) => e.to_string(),
        }
    }
}

/// The existing files that the document's buffer and image URIs name (not `data:` URIs),
/// each once, in document order.
fn referenced_files(folder: &Path, document: &gltf::Document) -> Vec<PathBuf> {
    let json = document.as_json();
    let uris = json
        .buffers
        .iter()
        .filter_map(|b| b.uri.as_deref())
        .chain(json.images.iter().filter_map(|i| i.uri.as_deref()));
    let mut files: Vec<PathBuf> = Vec::new();
    for uri in uris.filter(|u| !u.starts_with("data:")) {
        if let Ok(file) = resolve_relative_uri(folder, uri)
            && file.is_file()
            && !files.contains(&file)
        {
            files.push(file);
        }
    }
    files
}

/// The bytes of a `data:` URI or of a relative file URI resolved inside `folder` (by its
/// text here, then by the input policy, which also refuses a symlink out of the folder).
fn read_uri(
    folder: &Path,
    uri: &str,
    what: &str,
    max_bytes: u64,
    budget: &MemoryBudget,
) -> Result<Vec<u8>, UriError> {
    if let Some(data) = uri.strip_prefix("data:") {
        return decode_data_uri(data).map_err(UriError::Refused);
    }
    let file = resolve_relative_uri(folder, uri).map_err(UriError::Refused)?;
    paths::read_input(&file, &Input::referenced(what, folder, max_bytes), budget)
        .map_err(UriError::Input)
}

/// The payload of a base64 data URI (`data:<media type>;base64,<payload>`), whatever its
/// media type (`application/octet-stream`, `application/gltf-buffer`, `image/png`, …).
fn decode_data_uri(after_scheme: &str) -> Result<Vec<u8>, String> {
    let (header, payload) = after_scheme
        .split_once(',')
        .ok_or("a data URI needs a comma before its payload")?;
    if !header.ends_with(";base64") {
        return Err("only base64 data URIs are supported".to_owned());
    }
    // Some writers drop the trailing `=` padding; it carries no information.
    let engine = base64::engine::GeneralPurpose::new(
        &base64::alphabet::STANDARD,
        base64::engine::GeneralPurposeConfig::new()
            .with_decode_padding_mode(base64::engine::DecodePaddingMode::Indifferent),
    );
    engine
        .decode(payload)
        .map_err(|e| format!("bad base64 payload: {e}"))
}

/// A relative URI reference → a path inside `folder`. Refuses schemes (`http:`, `file:`),
/// absolute paths and `..` that climbs out of the folder, since a model from elsewhere
/// must not make the renderer read arbitrary files.
fn resolve_relative_uri(folder: &Path, uri: &str) -> Result<PathBuf, String> {
    if let Some((scheme, _)) = uri.split_once(':') {
        let looks_like_scheme = scheme
            .chars()
            .next()
            .is_some_and(|c| c.is_ascii_alphabetic())
            && scheme
                .chars()
                .all(|c| c.is_ascii_alphanumeric() || "+-.".contains(c));
        if looks_like_scheme {
            return Err(if scheme.len() == 1 {
                "absolute paths are not followed; use a path relative to the model".to_owned()
            } else {
                format!(
                    "{scheme}: URIs are not followed; only data: URIs and paths relative to \
                     the model are"
                )
            });
        }
    }
    let decoded = percent_decode(uri)?;
    super::reference::inside_folder(folder, &decoded)
}

/// `%XX` escapes → bytes → UTF-8, refusing malformed escapes (where the `import` feature
/// would panic).
fn percent_decode(uri: &str) -> Result<String, String> {
    let bytes = uri.as_bytes();
    let mut out = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        if bytes[i] == b'%' {
            let escape = bytes
                .get(i + 1..i + 3)
                .filter(|h| h.iter().all(u8::is_ascii_hexdigit))
                .ok_or_else(|| format!("bad percent-encoding at byte {i}"))?;
            let hex = |d: u8| (d as char).to_digit(16).unwrap_or(0) as u8;
            out.push(hex(escape[0]) * 16 + hex(escape[1]));
            i += 3;
        } else {
            out.push(bytes[i]);
            i += 1;
        }
    }
    String::from_utf8(out).map_err(|_| "percent-encoding does not decode to UTF-8".to_owned())
}

// ---------------------------------------------------------------------------------------
// Accessor checks
// ---------------------------------------------------------------------------------------

/// Checks that `gltf`'s reader can read `accessor` without panicking: an element type it
/// expects for this attribute, a count of at least one, and every byte it will touch
/// (base values and sparse indices and values) inside its bufferView and buffer.
fn check_accessor(
    accessor: &gltf::Accessor,
    buffers: &[Cow<[u8]>],
    allowed: fn(DataType, Dimensions) -> bool,
    expected: &str,
) -> Result<(), String> {
    let index = accessor.index();
    let (data_type, dimensions) = (accessor.data_type(), accessor.dimensions());
    if !allowed(data_type, dimensions) {
        return Err(format!(
            "accessor {index} holds {dimensions:?} of {data_type:?}, expected {expected}"
        ));
    }
    let count = accessor.count();
    if count == 0 {
        return Err(format!("accessor {index} has count 0"));
    }
    let element = accessor.size();
    match accessor.view() {
        Some(view) => {
            let stride = view.stride().unwrap_or(element);
            check_view_range(&view, accessor.offset(), stride, count, element, buffers)
                .map_err(|p| format!("accessor {index}: {p}"))?;
        }
        None if accessor.sparse().is_none() => {
            return Err(format!(
                "accessor {index} has neither a bufferView nor sparse values"
            ));
        }
        None if count > MAX_UNBACKED_ELEMENTS => {
            return Err(format!(
                "accessor {index} declares {count} implicit zero elements, more than the \
                 {MAX_UNBACKED_ELEMENTS} accepted"
            ));
        }
        None => {}
    }
    if let Some(sparse) = accessor.sparse() {
        let sparse_count = sparse.count();
        if sparse_count == 0 || sparse_count > count {
            return Err(format!(
                "accessor {index} has {sparse_count} sparse values for {count} elements"
            ));
        }
        let indices = sparse.indices();
        let index_size = indices.index_type().size();
        let view = indices.view();
        let stride = view.stride().unwrap_or(index_size);
        check_view_range(
            &view,
            indices.offset(),
            stride,
            sparse_count,
            index_size,
            buffers,
        )
        .map_err(|p| format!("accessor {index} sparse indices: {p}"))?;
        check_sparse_indices(
            &view,
            indices.offset(),
            stride,
            &indices,
            sparse_count,
            count,
            buffers,
        )
        .map_err(|p| format!("accessor {index}: {p}"))?;
        let values = sparse.values();
        let view = values.view();
        let stride = view.stride().unwrap_or(element);
        check_view_range(
            &view,
            values.offset(),
            stride,
            sparse_count,
            element,
            buffers,
        )
        .map_err(|p| format!("accessor {index} sparse values: {p}"))?;
    }
    Ok(())
}

/// Every sparse index (already range-checked in its view) names an element of the
/// accessor: the crate's reader skips one past the end without a word.
fn check_sparse_indices(
    view: &gltf::buffer::View,
    offset: usize,
    stride: usize,
    indices: &gltf::accessor::sparse::Indices,
    sparse_count: usize,
    count: usize,
    buffers: &[Cow<[u8]>],
) -> Result<(), String> {
    use gltf::accessor::sparse::IndexType;
    let Some(bytes) = buffers
        .get(view.buffer().index())
        .and_then(|b| b.get(view.offset() + offset..view.offset() + view.length()))
    else {
        return Err(format!("bufferView {} is out of range", view.index()));
    };
    for entry in 0..sparse_count {
        let at = entry * stride;
        let value = match indices.index_type() {
            IndexType::U8 => bytes.get(at).map(|&b| u64::from(b)),
            IndexType::U16 => bytes
                .get(at..at + 2)
                .map(|b| u64::from(u16::from_le_bytes([b[0], b[1]]))),
            IndexType::U32 => bytes
                .get(at..at + 4)
                .map(|b| u64::from(u32::from_le_bytes([b[0], b[1], b[2], b[3]]))),
        };
        match value {
            Some(v) if v < count as u64 => {}
            Some(v) => {
                return Err(format!(
                    "sparse index {v} (entry {entry}) is past the accessor's {count} elements"
                ));
            }
            None => return Err(format!("sparse index entry {entry} is out of range")),
        }
    }
    Ok(())
}

/// `count` elements of `element` bytes, `stride` apart from `offset`, fit in `view`, and
/// `view` fits in its buffer.
fn check_view_range(
    view: &gltf::buffer::View,
    offset: usize,
    stride: usize,
    count: usize,
    element: usize,
    buffers: &[Cow<[u8]>],
) -> Result<(), String> {
    if stride < element {
        return Err(format!(
            "bufferView {} has byteStride {stride}, less than an element ({element} bytes)",
            view.index()
        ));
    }
    let buffer_length = buffers.get(view.buffer().index()).map_or(0, |b| b.len());
    let view_end = view.offset().checked_add(view.length());
    if view_end.is_none_or(|end| end > buffer_length) {
        return Err(format!(
            "bufferView {} (byteOffset {}, byteLength {}) reaches past the end of buffer {} \
             ({buffer_length} bytes)",
            view.index(),
            view.offset(),
            view.length(),
            view.buffer().index()
        ));
    }
    let needed = (count - 1)
        .checked_mul(stride)
        .and_then(|n| n.checked_add(offset))
        .and_then(|n| n.checked_add(element));
    if needed.is_none_or(|n| n > view.length()) {
        return Err(format!(
            "{count} elements from byteOffset {offset} do not fit in bufferView {} \
             ({} bytes)",
            view.index(),
            view.length()
        ));
    }
    Ok(())
}

fn is_vec3_f32(t: DataType, d: Dimensions) -> bool {
    t == DataType::F32 && d == Dimensions::Vec3
}

fn is_index(t: DataType, d: Dimensions) -> bool {
    matches!(t, DataType::U8 | DataType::U16 | DataType::U32) && d == Dimensions::Scalar
}

fn is_tex_coord(t: DataType, d: Dimensions) -> bool {
    matches!(t, DataType::F32 | DataType::U8 | DataType::U16) && d == Dimensions::Vec2
}

fn is_colour(t: DataType, d: Dimensions) -> bool {
    matches!(t, DataType::F32 | DataType::U8 | DataType::U16)
        && matches!(d, Dimensions::Vec3 | Dimensions::Vec4)
}

// ---------------------------------------------------------------------------------------
// Scene, primitives, materials
// ---------------------------------------------------------------------------------------

/// The meshes placed by walking the scene.
struct Placed {
    meshes: Vec<Mesh>,
    instances: usize,
}

/// State of one load: caches so that a mesh used by many nodes is read once and an image
/// used by many materials is decoded once.
struct SceneLoader<'a> {
    path: &'a Path,
    folder: &'a Path,
    document: &'a gltf::Document,
    buffers: &'a [Cow<'a, [u8]>],
    budget: &'a MemoryBudget,
    textures: TextureDecoder<'a>,
    warnings: Vec<String>,
    materials: Vec<Material>,
    /// glTF material index (`None`: the spec's default material) → index in `materials`.
    material_slots: HashMap<Option<usize>, usize>,
    /// Image index → its texture as first decoded (`None`: failed, already warned).
    decoded_images: HashMap<usize, Option<Arc<Texture>>>,
    /// The same image under other wrap modes than its first use, keyed by image and wrap
    /// discriminants (`Wrap` has no `Hash`).
    rewrapped_textures: HashMap<(usize, u8, u8), Arc<Texture>>,
    /// (mesh, primitive) → the primitive in glTF axes (`None`: not triangles).
    primitive_meshes: HashMap<(usize, usize), Option<Mesh>>,
    skipped_primitives: usize,
}

impl SceneLoader<'_> {
    fn bad_geometry(&self, what: String, problem: String) -> LoadError {
        LoadError::BadGeometry {
            path: self.path.to_path_buf(),
            mesh: what,
            problem,
        }
    }

    fn warn(&mut self, text: String) {
        self.warnings
            .push(format!("{}: {text}", self.path.display()));
    }

    /// Walks the default scene (else the first; else every root node) depth-first with an
    /// explicit stack, so that a deep hierarchy cannot overflow the call stack, and places
    /// one copy of each primitive per node that holds a mesh.
    fn place_scene(&mut self) -> Result<Placed, LoadError> {
        let document = self.document;
        let nodes: Vec<gltf::Node> = document.nodes().collect();
        let roots = scene_roots(document, &nodes);
        let mut placed = Placed {
            meshes: Vec::new(),
            instances: 0,
        };
        let mut visited = vec![false; nodes.len()];
        let mut skinned = false;
        let mut stack: Vec<(usize, DMat4)> =
            roots.iter().rev().map(|&i| (i, site_from_gltf())).collect();
        while let Some((index, site_from_parent)) = stack.pop() {
            let node = &nodes[index];
            let node_name = || match node.name() {
                Some(name) => format!("node {index} ({name:?})"),
                None => format!("node {index}"),
            };
            if std::mem::replace(&mut visited[index], true) {
                return Err(self.bad_geometry(
                    node_name(),
                    "is reached twice from the scene; glTF node hierarchies must be trees \
                     (no cycles, no shared children)"
                        .to_owned(),
                ));
            }
            let site_from_node = site_from_parent
                * parent_from_node(node).map_err(|p| self.bad_geometry(node_name(), p))?;
            if !site_from_node.is_finite() {
                return Err(self.bad_geometry(
                    node_name(),
                    "its composed transform is not finite".to_owned(),
                ));
            }
            if let Some(mesh) = node.mesh() {
                placed.instances += 1;
                skinned |= node.skin().is_some();
                for primitive in mesh.primitives() {
                    if let Some(local) = self.primitive_mesh(&mesh, &primitive)? {
                        let mut instance = local.clone();
                        instance.transform(&site_from_node);
                        placed.meshes.push(instance);
                    }
                }
            }
            let children: Vec<usize> = node.children().map(|c| c.index()).collect();
            stack.extend(children.into_iter().rev().map(|c| (c, site_from_node)));
        }
        if skinned {
            self.warn(
                "skins are ignored: skinned meshes are drawn in their bind pose, placed by \
                 their node"
                    .to_owned(),
            );
        }
        Ok(placed)
    }

    /// The primitive in glTF (mesh-local) axes, read once per (mesh, primitive).
    fn primitive_mesh(
        &mut self,
        mesh: &gltf::Mesh,
        primitive: &gltf::Primitive,
    ) -> Result<Option<&Mesh>, LoadError> {
        let key = (mesh.index(), primitive.index());
        if !self.primitive_meshes.contains_key(&key) {
            let read = self.read_primitive(mesh, primitive)?;
            self.primitive_meshes.insert(key, read);
        }
        Ok(self.primitive_meshes.get(&key).and_then(Option::as_ref))
    }

    fn read_primitive(
        &mut self,
        mesh: &gltf::Mesh,
        primitive: &gltf::Primitive,
    ) -> Result<Option<Mesh>, LoadError> {
        let mesh_name = match mesh.name() {
            Some(name) => name.to_owned(),
            None => format!("mesh {}", mesh.index()),
        };
        let name = if mesh.primitives().len() > 1 {
            format!("{mesh_name}/primitive {}", primitive.index())
        } else {
            mesh_name.clone()
        };
        let what = format!(
            "mesh {} ({mesh_name:?}) primitive {}",
            mesh.index(),
            primitive.index()
        );
        let mode = primitive.mode();
        if !matches!(
            mode,
            Mode::Triangles | Mode::TriangleStrip | Mode::TriangleFan
        ) {
            self.skipped_primitives += 1;
            return Ok(None);
        }
        let buffers = self.buffers;
        let reader = primitive.reader(|b| buffers.get(b.index()).map(|d| &d[..]));

        let Some(position_accessor) = primitive.get(&Semantic::Positions) else {
            return Err(self.bad_geometry(what, "has no POSITION attribute".to_owned()));
        };
        check_accessor(&position_accessor, buffers, is_vec3_f32, "VEC3 of FLOAT")
            .map_err(|p| self.bad_geometry(what.clone(), format!("POSITION: {p}")))?;
        let positions: Vec<DVec3> = reader
            .read_positions()
            .ok_or_else(|| self.bad_geometry(what.clone(), "POSITION is unreadable".into()))?
            .map(|p| DVec3::from(p.map(f64::from)))
            .collect();
        if let Some(i) = positions.iter().position(|p| !p.is_finite()) {
            return Err(self.bad_geometry(what, format!("vertex {i} has a non-finite position")));
        }
        let vertex_count = positions.len();

        let indices: Vec<u32> = match primitive.indices() {
            Some(accessor) => {
                check_accessor(&accessor, buffers, is_index, "SCALAR of unsigned integers")
                    .map_err(|p| self.bad_geometry(what.clone(), format!("indices: {p}")))?;
                reader
                    .read_indices()
                    .ok_or_else(|| self.bad_geometry(what.clone(), "unreadable indices".into()))?
                    .into_u32()
                    .collect()
            }
            None => (0..vertex_count as u32).collect(),
        };
        if let Some(&i) = indices.iter().find(|&&i| i as usize >= vertex_count) {
            return Err(self.bad_geometry(
                what,
                format!("index {i} out of range ({vertex_count} vertices)"),
            ));
        }
        let triangles = match mode {
            Mode::TriangleStrip => strip_triangles(&indices),
            Mode::TriangleFan => fan_triangles(&indices),
            _ => {
                if !indices.len().is_multiple_of(3) {
                    self.warn(format!(
                        "{what}: {} indices are not whole triangles; the last {} are ignored",
                        indices.len(),
                        indices.len() % 3
                    ));
                }
                indices
                    .chunks_exact(3)
                    .map(|t| [t[0], t[1], t[2]])
                    .collect()
            }
        };

        let gltf_material = primitive.material();
        let tex_coord_set = gltf_material
            .pbr_metallic_roughness()
            .base_color_texture()
            .map_or(0, |info| info.tex_coord());
        let normals = self.optional_attribute(
            &what,
            "NORMAL",
            primitive.get(&Semantic::Normals),
            vertex_count,
            (is_vec3_f32, "VEC3 of FLOAT"),
            || {
                reader.read_normals().map(|n| {
                    n.map(|v| Vec3::from(v).normalize_or_zero())
                        .collect::<Vec<_>>()
                })
            },
        );
        let normals = match normals {
            Some(n) if !n.iter().all(|v| v.is_finite()) => {
                self.warn(format!("{what}: NORMAL ignored: non-finite values"));
                None
            }
            other => other,
        };
        let uvs = self.optional_attribute(
            &what,
            &format!("TEXCOORD_{tex_coord_set}"),
            primitive.get(&Semantic::TexCoords(tex_coord_set)),
            vertex_count,
            (is_tex_coord, "VEC2 of FLOAT or normalized integers"),
            || {
                reader
                    .read_tex_coords(tex_coord_set)
                    .map(|t| t.into_f32().map(Vec2::from).collect())
            },
        );
        let colours = self.optional_attribute(
            &what,
            "COLOR_0",
            primitive.get(&Semantic::Colors(0)),
            vertex_count,
            (is_colour, "VEC3 or VEC4 of FLOAT or normalized integers"),
            || {
                reader
                    .read_colors(0)
                    .map(|c| c.into_rgb_f32().map(Vec3::from).collect())
            },
        );
        let material = self.material_slot(&gltf_material);
        Ok(Some(Mesh {
            name,
            positions,
            normals,
            uvs,
            colours,
            triangles,
            material,
        }))
    }

    /// Reads a per-vertex attribute the renderer can do without: a broken one is dropped
    /// with a warning instead of failing the load.
    fn optional_attribute<T>(
        &mut self,
        what: &str,
        semantic: &str,
        accessor: Option<gltf::Accessor>,
        vertex_count: usize,
        (allowed, expected): (fn(DataType, Dimensions) -> bool, &str),
        read: impl FnOnce() -> Option<Vec<T>>,
    ) -> Option<Vec<T>> {
        let accessor = accessor?;
        let problem = match check_accessor(&accessor, self.buffers, allowed, expected) {
            Err(problem) => problem,
            Ok(()) if accessor.count() != vertex_count => {
                format!("{} values for {vertex_count} vertices", accessor.count())
            }
            Ok(()) => match read() {
                Some(values) => return Some(values),
                None => "unreadable".to_owned(),
            },
        };
        self.warn(format!("{what}: {semantic} ignored: {problem}"));
        None
    }

    /// Index in the model's materials for a glTF material, converting it on first use.
    fn material_slot(&mut self, material: &gltf::Material) -> usize {
        let key = material.index();
        if let Some(&slot) = self.material_slots.get(&key) {
            return slot;
        }
        let converted = match key {
            // The spec's default material: base colour factor (1, 1, 1).
            None => Material {
                name: "glTF default".to_owned(),
                base_colour: Vec3::ONE,
                base_colour_texture: None,
            },
            Some(index) => self.convert_material(index, material),
        };
        self.materials.push(converted);
        let slot = self.materials.len() - 1;
        self.material_slots.insert(key, slot);
        slot
    }

    fn convert_material(&mut self, index: usize, material: &gltf::Material) -> Material {
        let name = match material.name() {
            Some(name) => name.to_owned(),
            None => format!("material {index}"),
        };
        let pbr = material.pbr_metallic_roughness();
        let [r, g, b, _alpha] = pbr.base_color_factor();
        let mut base_colour = Vec3::new(r, g, b);
        if !base_colour.is_finite() {
            self.warn(format!(
                "material {name:?}: non-finite baseColorFactor replaced by 1"
            ));
            base_colour = Vec3::ONE;
        }
        let texture = pbr.base_color_texture().and_then(|info| {
            if info.texture_transform().is_some() {
                self.warn(format!(
                    "material {name:?}: KHR_texture_transform on the base colour texture is \
                     not applied"
                ));
            }
            self.texture(&info.texture(), &name)
        });
        Material {
            name,
            base_colour,
            base_colour_texture: texture,
        }
    }

    /// One `Arc<Texture>` per image (and per combination of wrap modes, when two samplers
    /// disagree); `None` when the image cannot be had (warned once).
    fn texture(&mut self, texture: &gltf::Texture, material: &str) -> Option<Arc<Texture>> {
        let image = texture.source().index();
        let sampler = texture.sampler();
        let (wrap_u, wrap_v) = (wrap(sampler.wrap_s()), wrap(sampler.wrap_t()));
        if !self.decoded_images.contains_key(&image) {
            let decoded = self.decode_image(image, material, wrap_u, wrap_v);
            self.decoded_images.insert(image, decoded.map(Arc::new));
        }
        let first = self.decoded_images.get(&image)?.as_ref()?;
        if (first.wrap_u, first.wrap_v) == (wrap_u, wrap_v) {
            return Some(Arc::clone(first));
        }
        let rewrapped = self
            .rewrapped_textures
            .entry((image, wrap_u as u8, wrap_v as u8))
            .or_insert_with(|| {
                Arc::new(Texture {
                    wrap_u,
                    wrap_v,
                    ..Texture::clone(first)
                })
            });
        Some(Arc::clone(rewrapped))
    }

    fn decode_image(
        &mut self,
        image: usize,
        material: &str,
        wrap_u: Wrap,
        wrap_v: Wrap,
    ) -> Option<Texture> {
        let json = self.document.as_json().images.get(image)?;
        let encoded: Result<Cow<[u8]>, String> = match (&json.buffer_view, &json.uri) {
            (Some(view), _) => {
                view_bytes(self.document, self.buffers, view.value()).map(Cow::Borrowed)
            }
            (None, Some(uri)) => read_uri(
                self.folder,
                uri,
                &format!("image {image}"),
                limits::IMAGE,
                self.budget,
            )
            .map(Cow::Owned)
            .map_err(|e| e.describe(uri)),
            (None, None) => Err("it has neither a uri nor a bufferView".to_owned()),
        };
        let textures = &mut self.textures;
        let decoded = encoded.and_then(|bytes| {
            textures
                .decode(&format!("image {image}"), &bytes, wrap_u, wrap_v)
                .map_err(|e| e.to_string())
        });
        for warning in self.textures.take_warnings() {
            self.warn(warning);
        }
        match decoded {
            Ok(texture) => Some(texture),
            Err(problem) => {
                self.warn(format!(
                    "image {image} (base colour of material {material:?}) is not used: \
                     {problem}"
                ));
                None
            }
        }
    }
}

/// The bytes of a bufferView, range-checked.
fn view_bytes<'b>(
    document: &gltf::Document,
    buffers: &'b [Cow<'b, [u8]>],
    view: usize,
) -> Result<&'b [u8], String> {
    let view = document
        .views()
        .nth(view)
        .ok_or_else(|| format!("bufferView {view} does not exist"))?;
    let start = view.offset();
    let end = start.checked_add(view.length());
    buffers
        .get(view.buffer().index())
        .zip(end)
        .and_then(|(buffer, end)| buffer.get(start..end))
        .ok_or_else(|| {
            format!(
                "bufferView {} reaches past the end of buffer {}",
                view.index(),
                view.buffer().index()
            )
        })
}

/// A node's local transform in f64. TRS is composed here rather than by `gltf` (which
/// multiplies in f32); the quaternion is normalised, as exporters write it to few digits.
fn parent_from_node(node: &gltf::Node) -> Result<DMat4, String> {
    match node.transform() {
        gltf::scene::Transform::Matrix { matrix } => {
            Ok(DMat4::from_cols_array_2d(&matrix.map(|c| c.map(f64::from))))
        }
        gltf::scene::Transform::Decomposed {
            translation,
            rotation,
            scale,
        } => {
            let [x, y, z, w] = rotation.map(f64::from);
            let rotation = DQuat::from_xyzw(x, y, z, w);
            let length = rotation.length();
            if !(length.is_finite() && length > 0.0) {
                return Err(format!(
                    "rotation quaternion {:?} cannot be normalised",
                    [x, y, z, w]
                ));
            }
            Ok(DMat4::from_scale_rotation_translation(
                DVec3::from(scale.map(f64::from)),
                rotation / length,
                DVec3::from(translation.map(f64::from)),
            ))
        }
    }
}

/// Strip → triangle list. Every other triangle is flipped so that all keep the strip's
/// winding (glTF: triangle i is (i, i+1, i+2) for even i, (i+1, i, i+2) for odd i).
/// Degenerate triangles, which strips use as joints, are dropped.
fn strip_triangles(indices: &[u32]) -> Vec<[u32; 3]> {
    indices
        .windows(3)
        .enumerate()
        .map(|(i, w)| {
            if i % 2 == 0 {
                [w[0], w[1], w[2]]
            } else {
                [w[1], w[0], w[2]]
            }
        })
        .filter(|t| !is_degenerate(t))
        .collect()
}

/// Fan → triangle list around the first vertex, keeping the fan's winding.
fn fan_triangles(indices: &[u32]) -> Vec<[u32; 3]> {
    let Some((&centre, rim)) = indices.split_first() else {
        return Vec::new();
    };
    rim.windows(2)
        .map(|w| [centre, w[0], w[1]])
        .filter(|t| !is_degenerate(t))
        .collect()
}

fn is_degenerate(t: &[u32; 3]) -> bool {
    t[0] == t[1] || t[1] == t[2] || t[0] == t[2]
}

fn wrap(mode: gltf::texture::WrappingMode) -> Wrap {
    match mode {
        gltf::texture::WrappingMode::ClampToEdge => Wrap::ClampToEdge,
        gltf::texture::WrappingMode::MirroredRepeat => Wrap::MirroredRepeat,
        gltf::texture::WrappingMode::Repeat => Wrap::Repeat,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn strips_alternate_winding_and_fans_keep_it() {
        assert_eq!(
            strip_triangles(&[0, 1, 2, 3, 4]),
            vec![[0, 1, 2], [2, 1, 3], [2, 3, 4]]
        );
        // A repeated index (a strip joint) gives degenerate triangles, which are dropped.
        assert_eq!(strip_triangles(&[0, 1, 2, 2, 3]), vec![[0, 1, 2]]);
        assert_eq!(fan_triangles(&[0, 1, 2, 3]), vec![[0, 1, 2], [0, 2, 3]]);
        assert!(fan_triangles(&[]).is_empty());
    }

    #[test]
    fn uris_stay_inside_the_model_folder() {
        let folder = Path::new("/site/models");
        assert_eq!(
            resolve_relative_uri(folder, "tex/../Box%200.bin"),
            Ok(PathBuf::from("/site/models/Box 0.bin"))
        );
        for refused in [
            "../secret.bin",
            "a/../../b.bin",
            "/etc/passwd",
            "\\\\server\\share\\x.bin",
            "C:\\x.bin",
            "file:///etc/passwd",
            "https://example.com/x.bin",
            "bad%zzescape.bin",
            "%2e%2e/escape.bin",
            "%ff.bin",
            ".",
        ] {
            assert!(
                resolve_relative_uri(folder, refused).is_err(),
                "{refused} must be refused"
            );
        }
    }

    #[test]
    fn data_uris_decode_with_or_without_padding() {
        assert_eq!(
            decode_data_uri("application/octet-stream;base64,AAEC").as_deref(),
            Ok(&[0u8, 1, 2][..])
        );
        assert_eq!(
            decode_data_uri("application/gltf-buffer;base64,AAE").as_deref(),
            Ok(&[0u8, 1][..])
        );
        assert!(decode_data_uri("text/plain,hello").is_err());
        assert!(decode_data_uri("application/octet-stream;base64,@@@@").is_err());
    }

    #[test]
    fn glb_headers_that_would_underflow_are_refused() {
        assert!(check_glb_header(b"glTF").is_err());
        let mut header = b"glTF".to_vec();
        header.extend(2u32.to_le_bytes());
        header.extend(4u32.to_le_bytes()); // shorter than the header itself
        assert!(check_glb_header(&header).is_err());
    }
}
