//! Loader tests: the Khronos sample models, glTF and GLB files built here to known answers,
//! OBJ/MTL files, and bad input of every kind (which must give an error naming the file,
//! never a panic).

use aquatint::budget::MemoryBudget;
use aquatint::geometry::transform::UpAxis;
use aquatint::geometry::{Model, Wrap};
use aquatint::load::{LoadError, LoadOptions, load_model};
use base64::Engine as _;
use glam::DVec3;
use std::fs;
use std::path::{Path, PathBuf};

const KHRONOS: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/fixtures/gltf-khronos");

/// A fresh, empty directory for one test.
fn scratch_dir(test: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join("loaders")
        .join(format!("{test}-{}", std::process::id()));
    let _ = fs::remove_dir_all(&dir);
    fs::create_dir_all(&dir).expect("create scratch dir");
    dir
}

fn write(dir: &Path, name: &str, contents: impl AsRef<[u8]>) -> PathBuf {
    let path = dir.join(name);
    if let Some(parent) = path.parent() {
        fs::create_dir_all(parent).expect("create parent dir");
    }
    fs::write(&path, contents).expect("write test file");
    path
}

fn load(path: &Path) -> Result<Model, LoadError> {
    load_model(path, &LoadOptions::default(), &MemoryBudget::for_machine())
}

fn load_ok(path: &Path) -> Model {
    load(path).unwrap_or_else(|e| panic!("{} should load: {e}", path.display()))
}

/// Loading fails, with a message that names the file, and not through the panic guard.
fn load_err(path: &Path) -> LoadError {
    let err = match load(path) {
        Ok(_) => panic!("{} should not load", path.display()),
        Err(e) => e,
    };
    let text = err.to_string();
    let name = path.file_name().and_then(|n| n.to_str()).unwrap_or("");
    assert!(text.contains(name), "error does not name {name}: {text}");
    assert!(
        !matches!(err, LoadError::Internal { .. }),
        "a dependency panicked: {text}"
    );
    err
}

fn assert_near(actual: DVec3, expected: DVec3) {
    assert!(
        (actual - expected).length() < 1e-6,
        "{actual} is not {expected}"
    );
}

// ---------------------------------------------------------------------------------------
// glTF files built in the tests
// ---------------------------------------------------------------------------------------

fn little_endian_f32s(values: &[[f32; 3]]) -> Vec<u8> {
    values
        .iter()
        .flatten()
        .flat_map(|v| v.to_le_bytes())
        .collect()
}

fn data_uri(bytes: &[u8]) -> String {
    format!(
        "data:application/octet-stream;base64,{}",
        base64::engine::general_purpose::STANDARD.encode(bytes)
    )
}

/// A glTF with one buffer holding `positions`, one accessor over all of them, one mesh
/// whose primitive uses them (with `mode`), and the given nodes and scene JSON.
fn gltf_json(buffer: &str, positions: &[[f32; 3]], mode: u32, nodes: &str) -> String {
    let bytes = 12 * positions.len();
    format!(
        r#"{{
  "asset": {{"version": "2.0"}},
  "scene": 0,
  "scenes": [{{"nodes": [0]}}],
  "nodes": {nodes},
  "meshes": [{{"name": "tri", "primitives": [{{"attributes": {{"POSITION": 0}}, "mode": {mode}}}]}}],
  "accessors": [{{"bufferView": 0, "componentType": 5126, "count": {count}, "type": "VEC3",
                 "min": [-10, -10, -10], "max": [10, 10, 10]}}],
  "bufferViews": [{{"buffer": 0, "byteLength": {bytes}}}],
  "buffers": [{buffer}]
}}"#,
        count = positions.len()
    )
}

const ONE_TRIANGLE: [[f32; 3]; 3] = [[0.0, 0.0, 0.0], [0.5, 0.0, 0.0], [0.0, 0.5, 0.0]];
const SINGLE_NODE: &str = r#"[{"mesh": 0}]"#;

fn embedded_triangle(mode: u32, nodes: &str) -> String {
    let bytes = little_endian_f32s(&ONE_TRIANGLE);
    let buffer = format!(
        r#"{{"byteLength": {}, "uri": "{}"}}"#,
        bytes.len(),
        data_uri(&bytes)
    );
    gltf_json(&buffer, &ONE_TRIANGLE, mode, nodes)
}

/// GLB container: header, JSON chunk (space-padded), BIN chunk (zero-padded).
fn glb(json: &str, bin: &[u8]) -> Vec<u8> {
    let mut json = json.as_bytes().to_vec();
    json.resize(json.len().next_multiple_of(4), b' ');
    let mut bin = bin.to_vec();
    bin.resize(bin.len().next_multiple_of(4), 0);
    let total = 12 + 8 + json.len() + 8 + bin.len();
    let mut out = Vec::new();
    out.extend(b"glTF");
    out.extend(2u32.to_le_bytes());
    out.extend((total as u32).to_le_bytes());
    out.extend((json.len() as u32).to_le_bytes());
    out.extend(b"JSON");
    out.extend(&json);
    out.extend((bin.len() as u32).to_le_bytes());
    out.extend(b"BIN\0");
    out.extend(&bin);
    out
}

fn triangle_glb() -> Vec<u8> {
    let bytes = little_endian_f32s(&ONE_TRIANGLE);
    let buffer = format!(r#"{{"byteLength": {}}}"#, bytes.len());
    glb(&gltf_json(&buffer, &ONE_TRIANGLE, 4, SINGLE_NODE), &bytes)
}

// ---------------------------------------------------------------------------------------
// 1. Khronos sample models
// ---------------------------------------------------------------------------------------

/// One row of the fixture README's table: model, meshes, primitives, nodes, vertices.
fn readme_table() -> Vec<(String, [usize; 4])> {
    let readme = fs::read_to_string(Path::new(KHRONOS).join("README.md")).expect("README");
    readme
        .lines()
        .filter_map(|line| {
            let cells: Vec<&str> = line.split('|').map(str::trim).collect();
            // | model | what | meshes | primitives | nodes | vertices | bytes | licence |
            let counts: Vec<usize> = cells
                .get(3..7)?
                .iter()
                .map(|c| c.parse().ok())
                .collect::<Option<_>>()?;
            Some((
                cells[1].to_owned(),
                [counts[0], counts[1], counts[2], counts[3]],
            ))
        })
        .collect()
}

fn khronos(model: &str) -> Model {
    load_ok(&Path::new(KHRONOS).join(model).join(format!("{model}.gltf")))
}

#[test]
fn every_khronos_sample_loads_with_the_readme_counts() {
    let table = readme_table();
    let folders = fs::read_dir(KHRONOS)
        .expect("fixture dir")
        .filter(|e| e.as_ref().is_ok_and(|e| e.path().is_dir()))
        .count();
    assert_eq!(table.len(), 11, "README table rows");
    assert_eq!(table.len(), folders, "one README row per model folder");
    for (name, [meshes, primitives, nodes, vertices]) in table {
        let model = khronos(&name);
        let s = model.stats;
        assert_eq!(
            [s.meshes, s.primitives, s.nodes, s.vertices],
            [meshes, primitives, nodes, vertices],
            "{name}: meshes, primitives, nodes, vertices"
        );
        assert!(s.triangles > 0, "{name} has triangles");
        assert_eq!(
            s.triangles,
            model
                .meshes
                .iter()
                .map(|m| m.triangles.len())
                .sum::<usize>()
        );
        for mesh in &model.meshes {
            assert!(
                mesh.material < model.materials.len(),
                "{name}: material index"
            );
            assert!(mesh.positions.iter().all(|p| p.is_finite()));
        }
    }
}

#[test]
fn simple_meshes_places_its_shared_mesh_twice() {
    let model = khronos("SimpleMeshes");
    assert_eq!(model.stats.instances, 2);
    assert_eq!(model.meshes.len(), 2);
    // The second node is translated by glTF (1, 0, 0), which is site (1, 0, 0).
    let offset = model.meshes[1].positions[0] - model.meshes[0].positions[0];
    assert_near(offset, DVec3::X);
}

#[test]
fn box_textured_decodes_its_texture() {
    let model = khronos("BoxTextured");
    let mesh = &model.meshes[0];
    assert!(mesh.uvs.as_ref().is_some_and(|uv| uv.len() == 24));
    let texture = model.materials[mesh.material]
        .base_colour_texture
        .as_ref()
        .expect("decoded base colour texture");
    assert!(texture.width > 0 && texture.height > 0);
    assert_eq!(texture.texels.len(), texture.width * texture.height);
    assert!(
        texture
            .texels
            .iter()
            .flatten()
            .all(|c| (0.0..=1.0).contains(c))
    );
    // The sampler says REPEAT (10497) both ways.
    assert_eq!(
        (texture.wrap_u, texture.wrap_v),
        (Wrap::Repeat, Wrap::Repeat)
    );
}

#[test]
fn box_vertex_colors_has_vertex_colours() {
    let model = khronos("BoxVertexColors");
    let colours = model.meshes[0].colours.as_ref().expect("COLOR_0");
    assert_eq!(colours.len(), model.meshes[0].positions.len());
    assert!(colours.iter().any(|c| c.max_element() > 0.0));
}

#[test]
fn sparse_accessor_displaces_its_vertices() {
    // Base vertex 8 is (1, 1, 0); the sparse values move it to glTF (1, 2, 0), site
    // (1, 0, 2). Vertex 7 is not displaced: glTF (0, 1, 0), site (0, 0, 1).
    let mesh = &khronos("SimpleSparseAccessor").meshes[0];
    assert_near(mesh.positions[8], DVec3::new(1.0, 0.0, 2.0));
    assert_near(mesh.positions[7], DVec3::new(0.0, 0.0, 1.0));
}

#[test]
fn box_node_matrix_is_applied() {
    // Box's root node matrix maps (x, y, z) → (x, z, −y): the model was Z-up and the matrix
    // makes it Y-up. site_from_gltf undoes exactly that, so in site axes each vertex is
    // back at its raw accessor value. Accessor vertex 0 is (−0.5, −0.5, 0.5); with only the
    // node matrix it would be (−0.5, 0.5, 0.5), with only site_from_gltf (−0.5, −0.5, −0.5).
    let model = khronos("Box");
    let mesh = &model.meshes[0];
    assert_near(mesh.positions[0], DVec3::new(-0.5, -0.5, 0.5));
    assert_near(mesh.positions[1], DVec3::new(0.5, -0.5, 0.5));
    let normals = mesh.normals.as_ref().expect("Box has normals");
    assert!(normals.iter().all(|n| (n.length() - 1.0).abs() < 1e-5));
}

// ---------------------------------------------------------------------------------------
// 2. Node transforms, GLB
// ---------------------------------------------------------------------------------------

#[test]
fn child_translation_then_parent_rotation_land_the_vertex() {
    // Parent: +90° about glTF +Y. Child: translated by (1, 0, 0), holding the triangle.
    // The origin vertex goes to (1, 0, 0), then to glTF (0, 0, −1) = site (0, 1, 0).
    let half = std::f32::consts::FRAC_1_SQRT_2;
    let nodes = format!(
        r#"[{{"rotation": [0, {half}, 0, {half}], "children": [1]}},
            {{"translation": [1, 0, 0], "mesh": 0}}]"#
    );
    let dir = scratch_dir("node-transforms");
    let model = load_ok(&write(&dir, "nested.gltf", embedded_triangle(4, &nodes)));
    assert_eq!(model.stats.nodes, 2);
    assert_eq!(model.stats.instances, 1);
    assert_near(model.meshes[0].positions[0], DVec3::new(0.0, 1.0, 0.0));
    // glTF +X (the second vertex, 0.5 along x) is rotated to glTF −Z, i.e. site +Y.
    assert_near(model.meshes[0].positions[1], DVec3::new(0.0, 1.5, 0.0));
}

#[test]
fn glb_built_here_loads() {
    let dir = scratch_dir("glb");
    let model = load_ok(&write(&dir, "triangle.GLB", triangle_glb()));
    assert_eq!(model.stats.triangles, 1);
    // glTF (0, 0.5, 0) is site (0, 0, 0.5).
    assert_near(model.meshes[0].positions[2], DVec3::new(0.0, 0.0, 0.5));
    // No material: the glTF default, base colour 1.
    assert_eq!(model.materials[model.meshes[0].material].base_colour.x, 1.0);
}

#[test]
fn glb_image_in_a_buffer_view_is_decoded_once_with_its_sampler() {
    let mut png = Vec::new();
    image::DynamicImage::ImageRgb8(image::RgbImage::from_pixel(
        1,
        1,
        image::Rgb([255, 255, 255]),
    ))
    .write_to(&mut std::io::Cursor::new(&mut png), image::ImageFormat::Png)
    .expect("encode PNG");
    let mut bin = little_endian_f32s(&ONE_TRIANGLE);
    let uvs: Vec<u8> = [[0.0f32, 0.0], [1.0, 0.0], [0.0, 1.0]]
        .iter()
        .flatten()
        .flat_map(|v| v.to_le_bytes())
        .collect();
    bin.extend(&uvs);
    let png_offset = bin.len();
    bin.extend(&png);
    // Two primitives with two materials that share one texture; the sampler clamps in u
    // and mirrors in v.
    let primitive = |material: u32| {
        format!(r#"{{"attributes": {{"POSITION": 0, "TEXCOORD_0": 1}}, "material": {material}}}"#)
    };
    let json = format!(
        r#"{{
  "asset": {{"version": "2.0"}},
  "scenes": [{{"nodes": [0]}}],
  "nodes": [{{"mesh": 0}}],
  "meshes": [{{"primitives": [{}, {}]}}],
  "materials": [
    {{"name": "a", "pbrMetallicRoughness": {{"baseColorTexture": {{"index": 0}}}}}},
    {{"name": "b", "pbrMetallicRoughness": {{"baseColorFactor": [0.5, 0.5, 0.5, 1], "baseColorTexture": {{"index": 0}}}}}}
  ],
  "textures": [{{"source": 0, "sampler": 0}}],
  "samplers": [{{"wrapS": 33071, "wrapT": 33648}}],
  "images": [{{"bufferView": 2, "mimeType": "image/png"}}],
  "accessors": [
    {{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3", "min": [0, 0, 0], "max": [1, 1, 1]}},
    {{"bufferView": 1, "componentType": 5126, "count": 3, "type": "VEC2"}}
  ],
  "bufferViews": [
    {{"buffer": 0, "byteLength": 36}},
    {{"buffer": 0, "byteOffset": 36, "byteLength": 24}},
    {{"buffer": 0, "byteOffset": {png_offset}, "byteLength": {}}}
  ],
  "buffers": [{{"byteLength": {}}}]
}}"#,
        primitive(0),
        primitive(1),
        png.len(),
        bin.len()
    );
    let dir = scratch_dir("glb-image");
    let model = load_ok(&write(&dir, "textured.glb", glb(&json, &bin)));
    assert_eq!(model.stats.primitives, 2);
    assert!(model.warnings.is_empty(), "{:?}", model.warnings);
    let texture = |mesh: usize| {
        model.materials[model.meshes[mesh].material]
            .base_colour_texture
            .clone()
            .expect("texture")
    };
    assert!(
        std::sync::Arc::ptr_eq(&texture(0), &texture(1)),
        "one Arc per image"
    );
    assert_eq!(texture(0).texels, vec![[1.0; 3]]);
    assert_eq!(
        (texture(0).wrap_u, texture(0).wrap_v),
        (Wrap::ClampToEdge, Wrap::MirroredRepeat)
    );
    assert_eq!(model.materials[model.meshes[1].material].base_colour.x, 0.5);
}

#[test]
fn strips_and_fans_become_triangle_lists_and_lines_are_skipped() {
    let four = [
        [0.0, 0.0, 0.0],
        [1.0, 0.0, 0.0],
        [0.0, 1.0, 0.0],
        [1.0, 1.0, 0.0],
    ];
    let bytes = little_endian_f32s(&four);
    let buffer = format!(
        r#"{{"byteLength": {}, "uri": "{}"}}"#,
        bytes.len(),
        data_uri(&bytes)
    );
    let dir = scratch_dir("modes");
    let strip = load_ok(&write(
        &dir,
        "strip.gltf",
        gltf_json(&buffer, &four, 5, SINGLE_NODE),
    ));
    assert_eq!(strip.meshes[0].triangles, vec![[0, 1, 2], [2, 1, 3]]);
    let fan = load_ok(&write(
        &dir,
        "fan.gltf",
        gltf_json(&buffer, &four, 6, SINGLE_NODE),
    ));
    assert_eq!(fan.meshes[0].triangles, vec![[0, 1, 2], [0, 2, 3]]);
    // Only lines: nothing to draw, and the error says the lines were skipped.
    let lines = write(
        &dir,
        "lines.gltf",
        gltf_json(&buffer, &four, 1, SINGLE_NODE),
    );
    let err = load_err(&lines);
    assert!(matches!(err, LoadError::NoTriangles { .. }), "{err}");
    assert!(err.to_string().contains("line primitive"), "{err}");
}

// ---------------------------------------------------------------------------------------
// 3. Required extensions
// ---------------------------------------------------------------------------------------

#[test]
fn unsupported_required_extensions_are_named_with_advice() {
    let dir = scratch_dir("extensions");
    for (extension, advice) in [
        ("KHR_draco_mesh_compression", "without Draco compression"),
        ("EXT_meshopt_compression", "without meshopt compression"),
        ("KHR_mesh_quantization", "-noq"),
    ] {
        let json = embedded_triangle(4, SINGLE_NODE).replacen(
            "\"asset\"",
            &format!(
                r#""extensionsUsed": ["{extension}"], "extensionsRequired": ["{extension}"], "asset""#
            ),
            1,
        );
        let err = load_err(&write(&dir, &format!("{extension}.gltf"), json));
        let text = err.to_string();
        assert!(
            matches!(&err, LoadError::UnsupportedExtension { extension: e, .. } if e == extension),
            "{text}"
        );
        assert!(
            text.contains(extension) && text.contains("re-export"),
            "{text}"
        );
        assert!(text.contains(advice), "{text}");
    }
}

// ---------------------------------------------------------------------------------------
// 4. OBJ
// ---------------------------------------------------------------------------------------

const TRIANGLE_OBJ: &str = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";

#[test]
fn obj_quad_becomes_two_triangles() {
    let dir = scratch_dir("obj-quad");
    let obj = "o quad\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvn 0 0 2\nf 1//1 2//1 3//1 4//1\n";
    let model = load_ok(&write(&dir, "quad.obj", obj));
    assert_eq!(model.meshes.len(), 1);
    assert_eq!(model.meshes[0].name, "quad");
    assert_eq!(model.meshes[0].triangles.len(), 2);
    let normals = model.meshes[0].normals.as_ref().expect("normals");
    assert!(
        normals.iter().all(|n| (n.z - 1.0).abs() < 1e-6),
        "normalised"
    );
    let s = model.stats;
    assert_eq!(
        [
            s.meshes,
            s.primitives,
            s.nodes,
            s.vertices,
            s.instances,
            s.triangles
        ],
        [1, 1, 0, 4, 1, 2]
    );
}

#[test]
fn obj_missing_mtl_is_a_warning_and_faces_are_grey() {
    let dir = scratch_dir("obj-missing-mtl");
    let obj = format!("mtllib missing.mtl\nusemtl x\n{TRIANGLE_OBJ}");
    let model = load_ok(&write(&dir, "house.obj", obj));
    assert!(
        model
            .warnings
            .iter()
            .any(|w| w.contains("missing.mtl") && w.contains("house.obj")),
        "{:?}",
        model.warnings
    );
    let material = &model.materials[model.meshes[0].material];
    assert_eq!(material.base_colour.x, 0.5);
}

#[test]
fn obj_mtl_colour_and_texture_are_applied() {
    let dir = scratch_dir("obj-mtl");
    let mut png = Vec::new();
    image::DynamicImage::ImageRgb8(image::RgbImage::from_pixel(2, 1, image::Rgb([255, 0, 0])))
        .write_to(&mut std::io::Cursor::new(&mut png), image::ImageFormat::Png)
        .expect("encode PNG");
    write(&dir, "materials/textures/brick.png", &png);
    write(
        &dir,
        "materials/site.mtl",
        "newmtl red\nKd 0.8 0.1 0.1\n\nnewmtl brick\nKd 1 1 1\nmap_Kd textures/brick.png\n\n\
         newmtl lost\nmap_Kd textures/none.png\n",
    );
    let obj = "mtllib materials/site.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 0 1\n\
               usemtl red\nf 1 2 3\nusemtl brick\nf 1/1 2/2 3/3\nusemtl lost\nf 3 2 1\n";
    let model = load_ok(&write(&dir, "site.obj", obj));
    assert_eq!(model.meshes.len(), 3);
    let material = |i: usize| &model.materials[model.meshes[i].material];
    assert_eq!(material(0).name, "red");
    assert_eq!(material(0).base_colour.to_array(), [0.8, 0.1, 0.1]);
    let brick = material(1).base_colour_texture.as_ref().expect("texture");
    assert_eq!((brick.width, brick.height), (2, 1));
    assert_eq!(brick.texels[0], [1.0, 0.0, 0.0]);
    // OBJ's v points up; ours down.
    let uvs = model.meshes[1].uvs.as_ref().expect("uvs");
    assert_eq!(uvs[0].to_array(), [0.0, 1.0]);
    assert!(material(2).base_colour_texture.is_none());
    assert!(
        model.warnings.iter().any(|w| w.contains("none.png")),
        "{:?}",
        model.warnings
    );
}

#[test]
fn obj_vertex_colours_are_read() {
    let dir = scratch_dir("obj-colours");
    let obj = "v 0 0 0 1 0 0\nv 1 0 0 0 1 0\nv 0 1 0 0 0 1\nf 1 2 3\n";
    let model = load_ok(&write(&dir, "coloured.obj", obj));
    let colours = model.meshes[0].colours.as_ref().expect("colours");
    assert_eq!(colours[0].to_array(), [1.0, 0.0, 0.0]);
}

#[test]
fn obj_syntax_error_names_file_and_line() {
    let dir = scratch_dir("obj-syntax");
    let path = write(
        &dir,
        "broken.obj",
        "v 0 0 0\nv 1 0 0\nv 0 1 0\n# note\nf 1 2 x\n",
    );
    let err = load_err(&path);
    assert!(matches!(err, LoadError::ObjSyntax { line: 5, .. }), "{err}");
    assert!(err.to_string().contains("broken.obj line 5"), "{err}");
}

#[test]
fn obj_face_beyond_the_vertices_is_an_error() {
    let dir = scratch_dir("obj-range");
    for (name, face) in [
        ("far.obj", "f 1 2 99"),
        ("before.obj", "f -1 -2 -9"),
        ("zero.obj", "f 0 1 2"),
        // No vt in the file, but tobj would still compute 0 + i64::MIN.
        ("overflow.obj", "f 1/-9223372036854775808 2 3"),
    ] {
        let path = write(&dir, name, format!("v 0 0 0\nv 1 0 0\nv 0 1 0\n{face}\n"));
        let err = load_err(&path);
        assert!(matches!(err, LoadError::ObjSyntax { line: 4, .. }), "{err}");
    }
}

#[test]
fn obj_non_finite_coordinates_are_refused() {
    let dir = scratch_dir("obj-nan");
    for (name, vertex) in [("nan.obj", "v nan 0 0"), ("inf.obj", "v 0 inf 0")] {
        let path = write(&dir, name, format!("v 0 0 0\n{vertex}\nv 0 1 0\nf 1 2 3\n"));
        let err = load_err(&path);
        assert!(err.to_string().contains("line 2"), "{err}");
    }
}

#[test]
fn obj_y_up_option_maps_y_to_z() {
    let dir = scratch_dir("obj-up");
    let path = write(&dir, "yup.obj", TRIANGLE_OBJ);
    let options = LoadOptions {
        obj_up_axis: UpAxis::Y,
        ..LoadOptions::default()
    };
    let model = load_model(&path, &options, &MemoryBudget::for_machine()).expect("loads");
    assert_near(model.meshes[0].positions[2], DVec3::Z);
    let z_up = load_ok(&path);
    assert_near(z_up.meshes[0].positions[2], DVec3::Y);
}

#[test]
fn obj_mtl_with_short_colour_is_a_warning() {
    let dir = scratch_dir("obj-short-kd");
    write(&dir, "short.mtl", "newmtl a\nKd 0.5 0.5\n");
    let model = load_ok(&write(
        &dir,
        "short.obj",
        format!("mtllib short.mtl\nusemtl a\n{TRIANGLE_OBJ}"),
    ));
    assert!(
        model
            .warnings
            .iter()
            .any(|w| w.contains("short.mtl line 2")),
        "{:?}",
        model.warnings
    );
}

// ---------------------------------------------------------------------------------------
// 5. Bad input never panics
// ---------------------------------------------------------------------------------------

/// Deterministic noise (xorshift), so a failure can be replayed.
fn noise(len: usize, mut state: u64) -> Vec<u8> {
    (0..len)
        .map(|_| {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            state as u8
        })
        .collect()
}

#[test]
fn empty_and_random_files_are_errors() {
    let dir = scratch_dir("garbage");
    for name in ["empty.obj", "empty.gltf", "empty.glb"] {
        load_err(&write(&dir, name, b""));
    }
    for (i, name) in ["noise.obj", "noise.gltf", "noise.glb"].iter().enumerate() {
        load_err(&write(&dir, name, noise(2000, 0x9e37_79b9 + i as u64)));
    }
    let mut with_magic = b"glTF".to_vec();
    with_magic.extend(noise(500, 42));
    load_err(&write(&dir, "magic-noise.glb", with_magic));
    load_err(&write(&dir, "bare.gltf", "{}"));
}

#[test]
fn truncated_glb_is_an_error_at_every_length() {
    let dir = scratch_dir("truncated");
    let whole = triangle_glb();
    load_ok(&write(&dir, "whole.glb", &whole));
    for length in 0..whole.len() {
        // Cutting into the trailing padding still leaves a loadable file; anything else
        // must fail cleanly.
        let path = write(&dir, "cut.glb", &whole[..length]);
        if let Err(err) = load(&path) {
            assert!(err.to_string().contains("cut.glb"), "{err}");
            assert!(
                !matches!(err, LoadError::Internal { .. }),
                "panicked: {err}"
            );
        }
    }
    load_err(&write(&dir, "half.glb", &whole[..whole.len() / 2]));
}

#[test]
fn buffer_shorter_than_declared_is_an_error() {
    let dir = scratch_dir("short-buffer");
    let bytes = little_endian_f32s(&ONE_TRIANGLE);
    let buffer = format!(r#"{{"byteLength": 100, "uri": "{}"}}"#, data_uri(&bytes));
    let path = write(
        &dir,
        "short.gltf",
        gltf_json(&buffer, &ONE_TRIANGLE, 4, SINGLE_NODE),
    );
    let err = load_err(&path);
    assert!(
        matches!(
            err,
            LoadError::BufferTooShort {
                declared: 100,
                actual: 36,
                ..
            }
        ),
        "{err}"
    );
}

#[test]
fn buffer_uris_must_stay_in_the_model_folder() {
    let dir = scratch_dir("escape");
    let bytes = little_endian_f32s(&ONE_TRIANGLE);
    // A real file just outside the model's folder, to be sure it is refused, not missed.
    write(&dir, "outside.bin", &bytes);
    write(&dir, "model/inside.bin", &bytes);
    let with_uri = |uri: &str| {
        let buffer = format!(r#"{{"byteLength": {}, "uri": "{uri}"}}"#, bytes.len());
        gltf_json(&buffer, &ONE_TRIANGLE, 4, SINGLE_NODE)
    };
    let inside = load_ok(&write(
        &dir,
        "model/inside.gltf",
        with_uri("./sub/../inside.bin"),
    ));
    assert_eq!(inside.stats.triangles, 1);
    let outside = dir.join("outside.bin");
    for (name, uri) in [
        ("dotdot.gltf", "../outside.bin".to_owned()),
        ("encoded.gltf", "%2E%2E/outside.bin".to_owned()),
        ("absolute.gltf", outside.display().to_string()),
        ("file-scheme.gltf", format!("file://{}", outside.display())),
        ("bad-escape.gltf", "inside%G1.bin".to_owned()),
    ] {
        let err = load_err(&write(&dir, &format!("model/{name}"), with_uri(&uri)));
        assert!(matches!(err, LoadError::RefusedUri { .. }), "{uri}: {err}");
    }
    let err = load_err(&write(&dir, "model/missing.gltf", with_uri("nothing.bin")));
    assert!(err.to_string().contains("nothing.bin"), "{err}");
}

#[test]
fn broken_accessors_and_hierarchies_are_errors() {
    let dir = scratch_dir("bad-gltf");
    let good = embedded_triangle(4, SINGLE_NODE);
    let cases = [
        // Accessor reaching past its bufferView.
        (
            "long-accessor.gltf",
            good.replace("\"count\": 3", "\"count\": 4"),
        ),
        // Accessor of zero elements (the reader would underflow).
        (
            "zero-count.gltf",
            good.replace("\"count\": 3", "\"count\": 0"),
        ),
        // POSITION as VEC2: not what the reader expects.
        (
            "vec2.gltf",
            good.replace("\"type\": \"VEC3\"", "\"type\": \"VEC2\""),
        ),
        // A bufferView beyond its buffer.
        (
            "far-view.gltf",
            good.replace("\"buffer\": 0,", "\"buffer\": 0, \"byteOffset\": 1000,"),
        ),
        // POSITION naming a missing accessor: gltf-json's validation would index out of
        // bounds (found by the mutation test below).
        (
            "no-accessor.gltf",
            good.replace("\"POSITION\": 0", "\"POSITION\": 5"),
        ),
        // A node that is its own child.
        (
            "cycle.gltf",
            embedded_triangle(4, r#"[{"mesh": 0, "children": [0]}]"#),
        ),
        // Non-finite node transform.
        (
            "huge-scale.gltf",
            embedded_triangle(4, r#"[{"mesh": 0, "scale": [1e39, 1, 1]}]"#),
        ),
        // Not JSON at all past the first brace.
        ("cut.gltf", good[..good.len() / 2].to_owned()),
    ];
    for (name, json) in cases {
        load_err(&write(&dir, name, json));
    }
}

#[test]
fn missing_image_file_is_a_warning() {
    let dir = scratch_dir("missing-image");
    let json = embedded_triangle(4, SINGLE_NODE)
        .replace(
            "\"primitives\": [{\"attributes\": {\"POSITION\": 0}",
            "\"primitives\": [{\"material\": 0, \"attributes\": {\"POSITION\": 0}",
        )
        .replacen(
            "\"asset\"",
            r#""materials": [{"pbrMetallicRoughness": {"baseColorFactor": [0.2, 0.4, 0.6, 1], "baseColorTexture": {"index": 0}}}],
               "textures": [{"source": 0}],
               "images": [{"uri": "gone.png"}],
               "asset""#,
            1,
        );
    let model = load_ok(&write(&dir, "untextured.gltf", json));
    let material = &model.materials[model.meshes[0].material];
    assert!((material.base_colour.y - 0.4).abs() < 1e-6);
    assert!(material.base_colour_texture.is_none());
    assert!(
        model
            .warnings
            .iter()
            .any(|w| w.contains("gone.png") && w.contains("untextured.gltf")),
        "{:?}",
        model.warnings
    );
}

// ---------------------------------------------------------------------------------------
// Families of mutated files: none may reach the panic guard
// ---------------------------------------------------------------------------------------

/// Replaces a few randomly chosen spans of `text` with randomly chosen replacements.
fn mutate(
    text: &str,
    spans: &[(usize, usize)],
    replacements: &[&str],
    rng: &mut Xorshift,
) -> String {
    let count = 1 + rng.below(3);
    let mut chosen: Vec<(usize, usize)> =
        (0..count).map(|_| spans[rng.below(spans.len())]).collect();
    // Right to left, so earlier spans keep their offsets; overlapping ones are dropped.
    chosen.sort();
    chosen.dedup();
    let mut mutated = text.to_owned();
    let mut left_edge = usize::MAX;
    for (start, end) in chosen.into_iter().rev() {
        if end <= left_edge {
            mutated.replace_range(start..end, replacements[rng.below(replacements.len())]);
            left_edge = start;
        }
    }
    mutated
}

struct Xorshift(u64);

impl Xorshift {
    fn below(&mut self, n: usize) -> usize {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        (self.0 % n as u64) as usize
    }
}

/// Spans of the JSON values worth mutating: numbers, and short strings after a `:`
/// (types, URIs, names; not the long data URIs).
fn json_value_spans(text: &str) -> Vec<(usize, usize)> {
    let bytes = text.as_bytes();
    let mut spans = Vec::new();
    let mut i = 0;
    while i < bytes.len() {
        let start = i;
        if bytes[i] == b'"' {
            i += 1;
            while i < bytes.len() && bytes[i] != b'"' {
                i += 1;
            }
            i += 1;
            if i - start < 40 && text[..start].trim_end().ends_with(':') {
                spans.push((start, i.min(bytes.len())));
            }
        } else if bytes[i].is_ascii_digit() || bytes[i] == b'-' {
            while i < bytes.len() && (bytes[i].is_ascii_digit() || b".-eE+".contains(&bytes[i])) {
                i += 1;
            }
            spans.push((start, i));
        } else {
            i += 1;
        }
    }
    spans
}

/// Counts, offsets, indices, strides, types and URIs of the Khronos samples replaced by
/// hostile values. (An exploratory run of 36 000 such files found the one panic in
/// gltf-json's own validation that `check_position_indices` now prevents.)
#[test]
fn mutated_khronos_samples_never_panic() {
    const REPLACEMENTS: &[&str] = &[
        "0",
        "-1",
        "1",
        "2",
        "3",
        "4",
        "5",
        "6",
        "7",
        "13",
        "252",
        "0.5",
        "100000",
        "4294967295",
        "18446744073709551615",
        "1e39",
        "1e300",
        "5121",
        "5125",
        "5126",
        "34962",
        "\"VEC2\"",
        "\"MAT4\"",
        "null",
        "[]",
        "{}",
        "[0, 0]",
        "true",
        "\"../x.bin\"",
        "\"%zz\"",
        "\"data:,\"",
        "\"data:;base64,AAAA\"",
    ];
    let dir = scratch_dir("mutated-gltf");
    let mut rng = Xorshift(0x1234_5678_9abc_def0);
    let mut loaded = 0;
    for (model, _) in readme_table() {
        let original = Path::new(KHRONOS)
            .join(&model)
            .join(format!("{model}.gltf"));
        let text = fs::read_to_string(original).expect("fixture");
        let spans = json_value_spans(&text);
        for _ in 0..60 {
            let path = write(
                &dir,
                &format!("{model}.gltf"),
                mutate(&text, &spans, REPLACEMENTS, &mut rng),
            );
            match load(&path) {
                Ok(_) => loaded += 1,
                Err(LoadError::Internal { message, .. }) => panic!("{model}: {message}"),
                Err(_) => {}
            }
        }
    }
    assert!(
        loaded > 0,
        "some mutations are harmless and must still load"
    );
}

/// OBJ words replaced by hostile ones. tobj resolves relative indices with unchecked
/// arithmetic (`f 1/-9223372036854775808 2 3` overflows); the pre-check must catch all.
#[test]
fn mutated_obj_files_never_panic() {
    const REPLACEMENTS: &[&str] = &[
        "-5",
        "0",
        "1/-3",
        "nan",
        "f",
        "1//",
        "99999999999999999999",
        "-9223372036854775808",
        "1/-9223372036854775808",
        "1//-9223372036854775808",
        "-1/-1/-1",
        "v",
        "vt",
        "vn",
        "usemtl",
        "mtllib",
        "o",
        "",
        "1e400",
        "\u{ff}",
        "Kd",
        "/",
        "//",
        "1/1/1/1",
        "-4",
        "5",
    ];
    let dir = scratch_dir("mutated-obj");
    write(
        &dir,
        "m.mtl",
        "newmtl a\nKd 0.5 0.5 0.5\nmap_Kd t.png\nnewmtl b\nKd 1 0 0\n",
    );
    let text = "mtllib m.mtl\no one\nv 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nvt 0 0\nvt 1 0\n\
                vt 0 1\nvn 0 0 1\nusemtl a\nf 1/1/1 2/2/1 3/3/1\ng two\nusemtl b\nf 2 4 3\n\
                f -1 -2 -3 -4\nl 1 2\np 1\n";
    let mut spans = Vec::new();
    let mut start = 0;
    for (i, c) in text.char_indices() {
        if c == ' ' || c == '\n' {
            spans.push((start, i));
            start = i + 1;
        }
    }
    let mut rng = Xorshift(0xfeed_beef_1234_5678);
    for _ in 0..2000 {
        let mutated = mutate(text, &spans, REPLACEMENTS, &mut rng);
        let path = write(&dir, "mutated.obj", &mutated);
        if let Err(LoadError::Internal { message, .. }) = load(&path) {
            panic!("{message} on:\n{mutated}");
        }
    }
}

/// The files a model refers to are listed for the render's sidecar: an OBJ's MTL libraries
/// and diffuse textures, a glTF's external buffers (not its `data:` URIs).
#[test]
fn models_list_the_files_they_refer_to() {
    let dir = scratch_dir("referenced");
    let texture = image::RgbImage::from_pixel(2, 2, image::Rgb([200, 100, 50]));
    texture.save(dir.join("wood.png")).unwrap();
    write(
        &dir,
        "mats/a.mtl",
        "newmtl a\nKd 1 1 1\nmap_Kd ../wood.png\n",
    );
    write(&dir, "b.mtl", "newmtl b\nKd 0.5 0.5 0.5\n");
    let obj = write(
        &dir,
        "tri.obj",
        "mtllib mats/a.mtl\nmtllib b.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl a\nf 1 2 3\nusemtl b\nf 1 3 2\n",
    );
    let model = load_ok(&obj);
    assert!(model.warnings.is_empty(), "{:?}", model.warnings);
    assert_eq!(
        model.referenced_files,
        [
            dir.join("mats/a.mtl"),
            dir.join("b.mtl"),
            dir.join("wood.png")
        ]
    );

    // Box.gltf with its data-URI buffer moved into an external file.
    let text = fs::read_to_string(Path::new(KHRONOS).join("Box/Box.gltf")).unwrap();
    let mut json: serde_json::Value = serde_json::from_str(&text).unwrap();
    let uri = json["buffers"][0]["uri"].as_str().unwrap().to_owned();
    let data = uri.split_once(',').unwrap().1;
    let bytes = base64::engine::general_purpose::STANDARD
        .decode(data)
        .unwrap();
    write(&dir, "box.bin", bytes);
    json["buffers"][0]["uri"] = "box.bin".into();
    let gltf = write(&dir, "box.gltf", json.to_string());
    assert_eq!(load_ok(&gltf).referenced_files, [dir.join("box.bin")]);
    // Data URIs name no file.
    assert!(
        load_ok(&Path::new(KHRONOS).join("Box/Box.gltf"))
            .referenced_files
            .is_empty()
    );
}

// ---------------------------------------------------------------------------------------
// Issue #15: hostile inputs (reproducers 2, 7, 8 and 10 of the fuzz campaign)
// ---------------------------------------------------------------------------------------

/// A scratch directory removed again when the test ends, passed or failed.
struct Scratch(PathBuf);

impl Scratch {
    fn new(test: &str) -> Scratch {
        Scratch(scratch_dir(test))
    }
}

impl Drop for Scratch {
    fn drop(&mut self) {
        let _ = fs::remove_dir_all(&self.0);
    }
}

fn load_with(path: &Path, budget: &MemoryBudget) -> Result<Model, LoadError> {
    load_model(path, &LoadOptions::default(), budget)
}

/// Reproducer 2: 610 bytes, one sparse POSITION accessor without a bufferView declaring
/// 16 777 215 vertices, used by 4 primitives; it aborted at 7.3 GB. Now refused from the
/// declared counts before a vertex is decoded.
fn sparse_giant(primitives: usize, nodes: usize) -> String {
    // One sparse entry: index 0 (u32), value (1, 1, 1).
    let mut bytes = 0u32.to_le_bytes().to_vec();
    bytes.extend(little_endian_f32s(&[[1.0, 1.0, 1.0]]));
    let primitive = r#"{"attributes": {"POSITION": 0}}"#;
    let node_list: Vec<String> = (0..nodes).map(|_| r#"{"mesh": 0}"#.to_owned()).collect();
    format!(
        r#"{{
  "asset": {{"version": "2.0"}},
  "scene": 0,
  "scenes": [{{"nodes": [{roots}]}}],
  "nodes": [{node_list}],
  "meshes": [{{"primitives": [{primitives}]}}],
  "accessors": [{{"componentType": 5126, "count": 16777215, "type": "VEC3",
                 "min": [0, 0, 0], "max": [1, 1, 1],
                 "sparse": {{"count": 1, "indices": {{"bufferView": 0, "componentType": 5125}},
                             "values": {{"bufferView": 1}}}}}}],
  "bufferViews": [{{"buffer": 0, "byteLength": 4}}, {{"buffer": 0, "byteOffset": 4, "byteLength": 12}}],
  "buffers": [{{"byteLength": 16, "uri": "{uri}"}}]
}}"#,
        roots = (0..nodes)
            .map(|i| i.to_string())
            .collect::<Vec<_>>()
            .join(", "),
        node_list = node_list.join(", "),
        primitives = vec![primitive; primitives].join(", "),
        uri = data_uri(&bytes),
    )
}

#[test]
fn reproducer_2_giant_declared_geometry_is_refused_before_decoding() {
    let dir = Scratch::new("issue15-giant");
    // 4 primitives × 16 777 215 vertices: 22 369 620 triangles, about 19 GB estimated.
    let path = write(&dir.0, "giant.gltf", sparse_giant(4, 1));
    let budget = MemoryBudget::new(4 << 30);
    let err = load_with(&path, &budget).unwrap_err();
    let text = err.to_string();
    assert!(matches!(err, LoadError::Budget { .. }), "{text}");
    assert!(
        text.starts_with(&path.display().to_string())
            && text.contains("22 369 620 triangles")
            && text.contains("--memory-limit"),
        "{text}"
    );
    // Nothing stays charged: the geometry was refused before it was allocated, and the
    // file's bytes and the parsed document are not kept.
    assert_eq!(budget.used(), 0);

    // 1 000 nodes instancing it: over the fixed total, whatever the budget.
    let path = write(&dir.0, "instanced.gltf", sparse_giant(1, 1000));
    let err = load_with(&path, &MemoryBudget::new(u64::MAX)).unwrap_err();
    let text = err.to_string();
    assert!(matches!(err, LoadError::TooMuchGeometry { .. }), "{text}");
    assert!(
        text.contains("5 592 405 000 triangles") && text.contains("1 000 mesh instance"),
        "{text}"
    );
}

#[test]
fn instances_are_charged_to_the_budget() {
    let dir = Scratch::new("issue15-instances");
    let nodes: Vec<&str> = vec![r#"{"mesh": 0}"#; 1000];
    let json = embedded_triangle(4, &format!("[{}]", nodes.join(", "))).replace(
        r#""scenes": [{"nodes": [0]}]"#,
        &format!(
            r#""scenes": [{{"nodes": [{}]}}]"#,
            (0..1000)
                .map(|i| i.to_string())
                .collect::<Vec<_>>()
                .join(", ")
        ),
    );
    let path = write(&dir.0, "thousand.gltf", json);
    // 1 000 instances of 3 vertices and 1 triangle: about 670 KB in the renderer, beside the
    // parsed document's estimate (about 0.5 MB while loading): more than 1 MiB in all.
    let err = load_with(&path, &MemoryBudget::new(1 << 20)).unwrap_err();
    assert!(matches!(err, LoadError::Budget { .. }), "{err}");
    assert!(err.to_string().contains("1 000 triangles"), "{err}");
    let model = load_with(&path, &MemoryBudget::new(100 << 20)).expect("fits 100 MiB");
    assert_eq!(model.stats.instances, 1000);
    assert_eq!(model.stats.triangles, 1000);
}

#[test]
fn obj_geometry_is_charged_too() {
    let dir = Scratch::new("issue15-obj-budget");
    let path = write(&dir.0, "tri.obj", TRIANGLE_OBJ);
    let budget = MemoryBudget::new(1 << 20);
    load_with(&path, &budget).expect("loads");
    let file = fs::metadata(&path).unwrap().len();
    // At least the placed triangle's estimate stays charged.
    assert!(budget.used() >= 3 * 104 + 360, "{}", budget.used());
    let err = load_with(&path, &MemoryBudget::new(file + 100)).unwrap_err();
    assert!(matches!(err, LoadError::Budget { .. }), "{err}");
}

fn png_rgb16(width: u32, height: u32) -> Vec<u8> {
    let mut png = Vec::new();
    image::DynamicImage::ImageRgb16(image::ImageBuffer::from_pixel(
        width,
        height,
        image::Rgb([40000u16, 2000, 9]),
    ))
    .write_to(&mut std::io::Cursor::new(&mut png), image::ImageFormat::Png)
    .expect("encode PNG");
    png
}

/// Reproducer 7: three maximal `map_Kd` textures took 3.2 GB, the limit being per image.
/// Scaled down here: three 64² textures under a total of two.
#[test]
fn reproducer_7_textures_are_limited_in_total() {
    let dir = Scratch::new("issue15-textures");
    let mut mtl = String::new();
    let mut obj = String::from("mtllib site.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\n");
    for name in ["a", "b", "c"] {
        write(&dir.0, &format!("{name}.png"), png_rgb16(64, 64));
        mtl.push_str(&format!("newmtl {name}\nmap_Kd {name}.png\n"));
        obj.push_str(&format!("usemtl {name}\nf 1 2 3\n"));
    }
    write(&dir.0, "site.mtl", mtl);
    let path = write(&dir.0, "site.obj", obj);
    let options = LoadOptions {
        max_total_texture_pixels: 2 * 64 * 64,
        ..LoadOptions::default()
    };
    let model = load_model(&path, &options, &MemoryBudget::new(1 << 30)).expect("loads");
    let textured = model
        .materials
        .iter()
        .filter(|m| m.base_colour_texture.is_some())
        .count();
    assert_eq!(textured, 2);
    assert!(
        model
            .warnings
            .iter()
            .any(|w| w.contains("c.png") && w.contains("limit of 8 192 texels")),
        "{:?}",
        model.warnings
    );

    // The run's budget bounds them as well: room for the geometry and one texture only.
    let budget = MemoryBudget::new(100 << 10);
    let model = load_model(&path, &LoadOptions::default(), &budget).expect("loads");
    let textured = model
        .materials
        .iter()
        .filter(|m| m.base_colour_texture.is_some())
        .count();
    assert_eq!(textured, 1, "{:?}", model.warnings);
    assert!(
        model.warnings.iter().any(|w| w.contains("b.png")
            && w.contains("memory budget")
            && w.contains("--memory-limit")),
        "{:?}",
        model.warnings
    );
}

/// Reproducer 8: a symlink to /dev/zero as the model, mtllib, map_Kd, glTF buffer or image
/// was read to 4 GB; symlinks out of a glTF's folder were followed; OBJ followed `../` and
/// absolute paths that glTF refuses.
#[cfg(unix)]
#[test]
fn reproducer_8_every_read_goes_through_the_input_policy() {
    use std::os::unix::fs::symlink;
    let dir = Scratch::new("issue15-paths");
    let model_dir = dir.0.join("model");
    fs::create_dir_all(&model_dir).unwrap();
    let budget = MemoryBudget::new(1 << 30);

    // The model itself: a device behind a symlink, and a directory.
    for name in ["zero.obj", "zero.gltf"] {
        symlink("/dev/zero", model_dir.join(name)).unwrap();
        let err = load_with(&model_dir.join(name), &budget).unwrap_err();
        assert!(err.to_string().contains("a character device"), "{err}");
    }
    fs::create_dir_all(model_dir.join("folder.obj")).unwrap();
    let err = load_with(&model_dir.join("folder.obj"), &budget).unwrap_err();
    assert!(err.to_string().contains("is a directory"), "{err}");

    // OBJ: mtllib and map_Kd to /dev/zero, `../`, absolute; each a warning, geometry kept.
    write(&dir.0, "outside.mtl", "newmtl x\nKd 1 0 0\n");
    symlink("/dev/zero", model_dir.join("zero.mtl")).unwrap();
    symlink("/dev/zero", model_dir.join("zero.png")).unwrap();
    symlink(dir.0.join("outside.mtl"), model_dir.join("link.mtl")).unwrap();
    write(
        &model_dir,
        "tex.mtl",
        "newmtl t\nmap_Kd zero.png\nnewmtl u\nmap_Kd ../a.png\n",
    );
    write(&dir.0, "a.png", png_rgb16(2, 2));
    let outside = dir.0.join("outside.mtl");
    // A referenced file is first checked to lie inside the folder: /dev/zero does not.
    for (mtllib, expected) in [
        ("zero.mtl", "/dev/zero, outside"),
        ("../outside.mtl", "outside the model's folder"),
        (outside.to_str().unwrap(), "absolute paths are not followed"),
        ("link.mtl", "outside"),
    ] {
        let obj = format!("mtllib {mtllib}\nusemtl x\n{TRIANGLE_OBJ}");
        let model = load_with(&write(&model_dir, "refs.obj", obj), &budget).expect("loads");
        assert!(
            model.warnings.iter().any(|w| w.contains(expected)),
            "{mtllib}: {:?}",
            model.warnings
        );
        let material = &model.materials[model.meshes[0].material];
        assert_eq!(material.base_colour.x, 0.5, "{mtllib}: not the outside red");
    }
    let obj = format!("mtllib tex.mtl\nusemtl t\n{TRIANGLE_OBJ}usemtl u\nf 3 2 1\n");
    let model = load_with(&write(&model_dir, "tex.obj", obj), &budget).expect("loads");
    assert!(
        model
            .materials
            .iter()
            .all(|m| m.base_colour_texture.is_none())
    );
    for expected in ["/dev/zero, outside", "outside the model's folder"] {
        assert!(
            model.warnings.iter().any(|w| w.contains(expected)),
            "{expected}: {:?}",
            model.warnings
        );
    }

    // glTF: a buffer to /dev/zero, a buffer symlinked out of the folder (an error: no
    // geometry without it), an image to /dev/zero (a warning).
    let bytes = little_endian_f32s(&ONE_TRIANGLE);
    write(&dir.0, "outside.bin", &bytes);
    symlink("/dev/zero", model_dir.join("zero.bin")).unwrap();
    symlink(dir.0.join("outside.bin"), model_dir.join("escape.bin")).unwrap();
    let with_uri = |uri: &str| {
        let buffer = format!(r#"{{"byteLength": {}, "uri": "{uri}"}}"#, bytes.len());
        gltf_json(&buffer, &ONE_TRIANGLE, 4, SINGLE_NODE)
    };
    for (uri, expected) in [
        ("zero.bin", "/dev/zero, outside"),
        ("escape.bin", "outside.bin, outside"),
    ] {
        let path = write(&model_dir, "buffer.gltf", with_uri(uri));
        let err = load_with(&path, &budget).unwrap_err();
        let text = err.to_string();
        assert!(matches!(err, LoadError::Referenced { .. }), "{text}");
        assert!(
            text.starts_with(&path.display().to_string()) && text.contains(expected),
            "{text}"
        );
    }
    let json = embedded_triangle(4, SINGLE_NODE)
        .replace(
            "\"primitives\": [{\"attributes\": {\"POSITION\": 0}",
            "\"primitives\": [{\"material\": 0, \"attributes\": {\"POSITION\": 0}",
        )
        .replacen(
            "\"asset\"",
            r#""materials": [{"pbrMetallicRoughness": {"baseColorTexture": {"index": 0}}}],
               "textures": [{"source": 0}],
               "images": [{"uri": "zero.png"}],
               "asset""#,
            1,
        );
    let model = load_with(&write(&model_dir, "image.gltf", json), &budget).expect("loads");
    assert!(
        model
            .warnings
            .iter()
            .any(|w| w.contains("image 0") && w.contains("/dev/zero, outside")),
        "{:?}",
        model.warnings
    );
    // Nothing above read a device: the budget holds only small files.
    assert!(budget.used() < 10 << 20, "{}", budget.used());
}

/// Reproducer 10 (meshes): accepted though invalid, and refused though valid.
#[test]
fn reproducer_10_invalid_inputs_are_refused_and_valid_extras_accepted() {
    let dir = Scratch::new("issue15-invalid");
    // Non-finite Kd: warned, and the material falls back to the default grey.
    for kd in ["nan nan nan", "1 1 inf"] {
        write(&dir.0, "kd.mtl", format!("newmtl x\nKd {kd}\n"));
        let obj = format!("mtllib kd.mtl\nusemtl x\n{TRIANGLE_OBJ}");
        let model = load_ok(&write(&dir.0, "kd.obj", obj));
        let material = &model.materials[model.meshes[0].material];
        assert!(material.base_colour.is_finite(), "{kd}");
        assert_eq!(material.base_colour.x, 0.5, "{kd}");
        assert!(
            model
                .warnings
                .iter()
                .any(|w| w.contains("non-finite Kd") && w.contains("\"x\"")),
            "{kd}: {:?}",
            model.warnings
        );
    }

    // `f 1//1` with no `vn` in the file.
    let err = load_err(&write(
        &dir.0,
        "normals.obj",
        "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1//1 2//1 3//1\n",
    ));
    assert!(
        matches!(err, LoadError::ObjSyntax { line: 4, .. })
            && err.to_string().contains("0 normals"),
        "{err}"
    );

    // glTF 1.0.
    let json =
        embedded_triangle(4, SINGLE_NODE).replace(r#""version": "2.0""#, r#""version": "1.0""#);
    let err = load_err(&write(&dir.0, "one.gltf", json));
    let text = err.to_string();
    assert!(
        matches!(err, LoadError::GltfSyntax { .. })
            && text.contains("\"1.0\"")
            && text.contains("only glTF 2.0"),
        "{text}"
    );

    // A sparse index past the accessor's count (3 vertices, index 5).
    let mut bytes = little_endian_f32s(&ONE_TRIANGLE);
    bytes.extend(5u32.to_le_bytes());
    bytes.extend(little_endian_f32s(&[[0.1, 0.1, 0.0]]));
    let json = format!(
        r#"{{
  "asset": {{"version": "2.0"}},
  "scenes": [{{"nodes": [0]}}], "nodes": [{{"mesh": 0}}],
  "meshes": [{{"primitives": [{{"attributes": {{"POSITION": 0}}}}]}}],
  "accessors": [{{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3",
                 "min": [0, 0, 0], "max": [1, 1, 1],
                 "sparse": {{"count": 1, "indices": {{"bufferView": 1, "componentType": 5125}},
                             "values": {{"bufferView": 2}}}}}}],
  "bufferViews": [{{"buffer": 0, "byteLength": 36}}, {{"buffer": 0, "byteOffset": 36, "byteLength": 4}},
                  {{"buffer": 0, "byteOffset": 40, "byteLength": 12}}],
  "buffers": [{{"byteLength": 52, "uri": "{}"}}]
}}"#,
        data_uri(&bytes)
    );
    let err = load_err(&write(&dir.0, "sparse.gltf", &json));
    assert!(
        matches!(err, LoadError::BadGeometry { .. }) && err.to_string().contains("sparse index 5"),
        "{err}"
    );
    // The same with index 2 is fine.
    let json = json.replace(&data_uri(&bytes), &{
        let mut good = little_endian_f32s(&ONE_TRIANGLE);
        good.extend(2u32.to_le_bytes());
        good.extend(little_endian_f32s(&[[0.1, 0.1, 0.0]]));
        data_uri(&good)
    });
    load_ok(&write(&dir.0, "sparse-ok.gltf", json));

    // `extras` may be any JSON value.
    for extras in [r#"[1, 2]"#, r#""note""#, "42", "null", r#"{"a": 1}"#] {
        let json = embedded_triangle(4, SINGLE_NODE).replace(
            r#""asset": {"version": "2.0"}"#,
            &format!(r#""asset": {{"version": "2.0", "extras": {extras}}}"#),
        );
        let json = json.replace(
            r#"[{"mesh": 0}]"#,
            &format!(r#"[{{"mesh": 0, "extras": {extras}}}]"#),
        );
        load_ok(&write(&dir.0, "extras.gltf", json));
    }
}

/// Review of issue #15: an OBJ's triangles were charged only after tobj had parsed them,
/// and tobj keeps several times the text's size while it parses. The text's counts are now
/// charged before tobj runs.
#[test]
fn an_obj_is_charged_for_its_parse_before_tobj_runs() {
    let dir = scratch_dir("obj-parse-charge");
    let mut text = String::from("v 0 0 0\nv 1 0 0\nv 0 1 0\n");
    for _ in 0..100_000 {
        text += "f 1 2 3\n";
    }
    let path = write(&dir, "faces.obj", &text);
    let budget = MemoryBudget::new(16 << 20);
    let err = load_model(&path, &LoadOptions::default(), &budget).unwrap_err();
    let message = err.to_string();
    assert!(
        message.contains("parsing the OBJ") && message.contains("100 000 triangles"),
        "{message}"
    );
    // Nothing stays charged after the refusal, and with room the same file loads.
    assert_eq!(budget.used(), 0);
    let model = load_model(&path, &LoadOptions::default(), &MemoryBudget::new(1 << 30)).unwrap();
    assert_eq!(
        model
            .meshes
            .iter()
            .map(|m| m.triangles.len())
            .sum::<usize>(),
        100_000
    );
    let _ = fs::remove_dir_all(&dir);
}

/// Review of issue #15: a glTF of a million empty nodes (3 MB of `{},`) parses into structs
/// of hundreds of bytes each; the document's cost is charged from its text before the parse.
#[test]
fn a_gltf_of_empty_nodes_is_charged_before_it_is_parsed() {
    let dir = scratch_dir("gltf-empty-nodes");
    let nodes = vec!["{}"; 1_000_000].join(",");
    let json = format!("{{\"asset\":{{\"version\":\"2.0\"}},\"nodes\":[{nodes}]}}");
    let path = write(&dir, "nodes.gltf", &json);
    let budget = MemoryBudget::new(256 << 20);
    let err = load_model(&path, &LoadOptions::default(), &budget).unwrap_err();
    let message = err.to_string();
    assert!(
        message.contains("parsing the glTF JSON document"),
        "{message}"
    );
    assert!(message.contains("--memory-limit"), "{message}");
    let _ = fs::remove_dir_all(&dir);
}

/// Issue #15: a truncated image decodes silently with grey filling its missing part; a
/// texture cut short is now a warning of the model, as a photo cut short is.
#[test]
fn a_texture_cut_short_is_a_warning() {
    let dir = scratch_dir("texture-cut-short");
    let img = image::RgbImage::from_fn(64, 64, |x, y| {
        image::Rgb([(x * 4) as u8, (y * 4) as u8, 90])
    });
    let mut jpeg = Vec::new();
    image::DynamicImage::ImageRgb8(img)
        .write_to(
            &mut std::io::Cursor::new(&mut jpeg),
            image::ImageFormat::Jpeg,
        )
        .unwrap();
    jpeg.truncate(jpeg.len() * 2 / 3);
    write(&dir, "cut.jpg", &jpeg);
    write(&dir, "m.mtl", "newmtl tex\nKd 1 1 1\nmap_Kd cut.jpg\n");
    let path = write(
        &dir,
        "m.obj",
        "mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 0 1\nusemtl tex\nf 1/1 2/2 3/3\n",
    );
    let model = load_ok(&path);
    assert!(
        model
            .warnings
            .iter()
            .any(|w| w.contains("cut.jpg") && w.contains("cut short")),
        "{:?}",
        model.warnings
    );
    let _ = fs::remove_dir_all(&dir);
}
