#!/usr/bin/env python3
"""Writes the seed corpus of the fuzz targets: fuzz/corpus/<target>/ (docs/fuzzing.md).

Two kinds of seeds:
- the project's own small valid files (scenes, the survey example, Khronos glTF samples under
  50 KB), copied, with the paths of the scenes pointed at the names the scene target writes;
- handwritten hostile inputs, one per reproducer of issue #15 that a target can express,
  named `repro-NN-...` after the reproducer's number, and other bad input (`bad-...`).

Binary files (PNG, JPEG, TIFF, EXR, GLB) are built here byte by byte, with the standard
library only, so every seed is reviewable as the code that made it. Multi-file inputs join
their files with the marker of fuzz/src/entry.rs (PART_MARKER), in the order of its
`part_names`: scene + camera.toml; OBJ + a.mtl + a.png; glTF + a.bin + a.png.

Run from anywhere: python3 fuzz/make_corpus.py. It rewrites fuzz/corpus/ entirely.
"""

import json
import re
import shutil
import struct
import zlib
from pathlib import Path

FUZZ = Path(__file__).resolve().parent
ROOT = FUZZ.parent
CORPUS = FUZZ / "corpus"
KHRONOS = ROOT / "tests" / "fixtures" / "gltf-khronos"
MARKER = b"\n--8<--\n"

# Khronos samples small enough for the corpus (< 50 KB each; OrientationTest is 67 KB).
KHRONOS_SAMPLES = [
    "AnimatedTriangle",
    "Box",
    "BoxTextured",
    "BoxVertexColors",
    "Cameras",
    "SimpleMeshes",
    "SimpleSparseAccessor",
    "TextureCoordinateTest",
    "Triangle",
    "TriangleWithoutIndices",
]


def parts(*files):
    return MARKER.join(f if isinstance(f, bytes) else f.encode() for f in files)


# ---- images -------------------------------------------------------------------------------


def png_chunk(kind, data):
    body = kind + data
    return struct.pack(">I", len(data)) + body + struct.pack(">I", zlib.crc32(body))


def png(width, height, colour_type=2, depth=8, rows=None, extra=b"", idat=None):
    """A PNG; `rows` gives the filtered scanlines (default: all zero), streamed through zlib
    so an 8192² image never sits in memory."""
    channels = {0: 1, 2: 3, 4: 2, 6: 4}[colour_type]
    row_bytes = (width * channels * depth + 7) // 8
    if idat is None:
        z = zlib.compressobj(9)
        out = []
        zero_row = b"\0" * (row_bytes + 1)
        for y in range(height):
            out.append(z.compress(rows(y) if rows else zero_row))
        out.append(z.flush())
        idat = b"".join(out)
    ihdr = struct.pack(">IIBBBBB", width, height, depth, colour_type, 0, 0, 0)
    return (
        b"\x89PNG\r\n\x1a\n"
        + png_chunk(b"IHDR", ihdr)
        + extra
        + png_chunk(b"IDAT", idat)
        + png_chunk(b"IEND", b"")
    )


def gradient_rows(width, channels, depth):
    def row(y):
        samples = []
        for x in range(width):
            for c in range(channels):
                v = (x * 37 + y * 11 + c * 80) % 256
                samples.append(v)
        if depth == 16:
            return b"\0" + b"".join(struct.pack(">H", v * 257) for v in samples)
        return b"\0" + bytes(samples)

    return row


def jpeg(width, height, scan=b"\x3f", components=1):
    """A baseline JPEG of grey 8 × 8 blocks, with one-code Huffman tables: the DC table codes
    only category 0 and the AC table only end-of-block, each as the 1-bit code `0`, so every
    block of a constant image is the two bits `00`. `scan` is the entropy-coded data."""
    seg = lambda marker, body: b"\xff" + marker + struct.pack(">H", len(body) + 2) + body
    dqt = seg(b"\xdb", b"\x00" + bytes([1] * 64))
    comps = b"".join(bytes([i + 1, 0x11, 0]) for i in range(components))
    sof = seg(b"\xc0", struct.pack(">BHHB", 8, height, width, components) + comps)
    one_code = bytes([1] + [0] * 15) + b"\x00"
    dht = seg(b"\xc4", b"\x00" + one_code + b"\x10" + one_code)
    sos_comps = b"".join(bytes([i + 1, 0x00]) for i in range(components))
    sos = seg(b"\xda", bytes([components]) + sos_comps + b"\x00\x3f\x00")
    return b"\xff\xd8" + dqt + sof + dht + sos + scan + b"\xff\xd9"


def jpeg_blocks(width, height, components=1):
    """The scan of a constant image: 2 bits per block and component, padded with ones."""
    blocks = ((width + 7) // 8) * ((height + 7) // 8) * components
    bits = "00" * blocks
    bits += "1" * (-len(bits) % 8)
    data = bytes(int(bits[i : i + 8], 2) for i in range(0, len(bits), 8))
    return data.replace(b"\xff", b"\xff\x00")


def exif_app1(orientation):
    """An APP1 Exif segment holding only the Orientation tag (274)."""
    ifd = struct.pack("<H", 1) + struct.pack("<HHII", 274, 3, 1, orientation) + b"\0\0\0\0"
    tiff = b"II*\0" + struct.pack("<I", 8) + ifd
    body = b"Exif\0\0" + tiff
    return b"\xff\xe1" + struct.pack(">H", len(body) + 2) + body


TIFF_TYPES = {"B": 1, "A": 2, "H": 3, "I": 4, "d": 12}


def tiff(width, height, bits, samples, data, compression=1, sample_format=1, extra=()):
    """A little-endian TIFF with one strip; `extra` adds (tag, type, values) entries."""
    entries = [
        (256, "I", [width]),
        (257, "I", [height]),
        (258, "H", [bits] * samples),
        (259, "H", [compression]),
        (262, "H", [2 if samples >= 3 else 1]),
        (273, "I", [0]),  # strip offset, patched below
        (277, "H", [samples]),
        (278, "I", [height]),
        (279, "I", [len(data)]),
        (284, "H", [1]),
        (339, "H", [sample_format] * samples),
    ]
    entries += list(extra)
    entries.sort()
    header_len = 8
    ifd_len = 2 + 12 * len(entries) + 4
    blobs = b""
    blob_at = header_len + ifd_len
    encoded = []
    for tag, kind, values in entries:
        if kind == "A":
            raw = values.encode() + b"\0"
            count = len(raw)
        else:
            raw = b"".join(struct.pack("<" + kind, v) for v in values)
            count = len(values)
        encoded.append([tag, kind, count, raw])
    # Values over 4 bytes go after the IFD, then the strip.
    for e in encoded:
        if len(e[3]) > 4:
            e.append(blob_at + len(blobs))
            blobs += e[3] + b"\0" * (len(e[3]) % 2)
    strip_at = blob_at + len(blobs)
    ifd = struct.pack("<H", len(encoded))
    for e in encoded:
        tag, kind, count, raw = e[:4]
        if tag == 273:
            raw = struct.pack("<I", strip_at)
        if len(raw) > 4:
            field = struct.pack("<I", e[4])
        else:
            field = raw + b"\0" * (4 - len(raw))
        ifd += struct.pack("<HHI", tag, TIFF_TYPES[kind], count) + field
    ifd += b"\0\0\0\0"
    return b"II*\0" + struct.pack("<I", header_len) + ifd + blobs + data


def geotiff(width, height, values=None, compression=1, data=None, extra=()):
    """A float32 GeoTIFF, 1 m cells, its top-left corner at (1000, 2000)."""
    if data is None:
        data = b"".join(struct.pack("<f", v) for v in values)
        if compression == 8:
            data = zlib.compress(data, 9)
    geo = [
        (33550, "d", [1.0, 1.0, 0.0]),
        (33922, "d", [0.0, 0.0, 0.0, 1000.0, 2000.0, 0.0]),
    ]
    return tiff(width, height, 32, 1, data, compression, 3, geo + list(extra))


def exr(width, height, display=None, data_window=None, value=0.25):
    """A scanline OpenEXR, uncompressed, half-float B, G, R (channel names sorted)."""
    dw = data_window or (0, 0, width - 1, height - 1)
    dsp = display or dw
    attr = lambda name, kind, body: name + b"\0" + kind + b"\0" + struct.pack("<i", len(body)) + body
    chlist = b"".join(c + b"\0" + struct.pack("<iBBBBii", 1, 0, 0, 0, 0, 1, 1) for c in (b"B", b"G", b"R")) + b"\0"
    header = (
        struct.pack("<ii", 20000630, 2)
        + attr(b"channels", b"chlist", chlist)
        + attr(b"compression", b"compression", b"\0")
        + attr(b"dataWindow", b"box2i", struct.pack("<iiii", *dw))
        + attr(b"displayWindow", b"box2i", struct.pack("<iiii", *dsp))
        + attr(b"lineOrder", b"lineOrder", b"\0")
        + attr(b"pixelAspectRatio", b"float", struct.pack("<f", 1.0))
        + attr(b"screenWindowCenter", b"v2f", struct.pack("<ff", 0.0, 0.0))
        + attr(b"screenWindowWidth", b"float", struct.pack("<f", 1.0))
        + b"\0"
    )
    w = dw[2] - dw[0] + 1
    h = dw[3] - dw[1] + 1
    half = struct.pack("<e", value)
    line = half * (w * 3)
    table_at = len(header)
    first = table_at + 8 * h
    block = 8 + len(line)
    table = b"".join(struct.pack("<Q", first + y * block) for y in range(h))
    blocks = b"".join(struct.pack("<ii", dw[1] + y, len(line)) + line for y in range(h))
    return header + table + blocks


# ---- glTF ---------------------------------------------------------------------------------


def gltf(doc):
    return json.dumps(doc, separators=(",", ":")).encode()


def triangle_buffer():
    """Positions of one triangle (3 × VEC3 float) and its indices (3 × u16, padded)."""
    positions = struct.pack("<9f", 0, 0, 0, 1, 0, 0, 0, 1, 0)
    indices = struct.pack("<3H", 0, 1, 2) + b"\0\0"
    return positions + indices


def triangle_doc(uri="a.bin", extras=None, version="2.0"):
    doc = {
        "asset": {"version": version},
        "scene": 0,
        "scenes": [{"nodes": [0]}],
        "nodes": [{"mesh": 0}],
        "meshes": [{"primitives": [{"attributes": {"POSITION": 1}, "indices": 0}]}],
        "buffers": [{"byteLength": 44} | ({"uri": uri} if uri else {})],
        "bufferViews": [
            {"buffer": 0, "byteOffset": 36, "byteLength": 6},
            {"buffer": 0, "byteOffset": 0, "byteLength": 36},
        ],
        "accessors": [
            {"bufferView": 0, "componentType": 5123, "count": 3, "type": "SCALAR"},
            {
                "bufferView": 1,
                "componentType": 5126,
                "count": 3,
                "type": "VEC3",
                "min": [0, 0, 0],
                "max": [1, 1, 0],
            },
        ],
    }
    if extras is not None:
        doc["extras"] = extras
        doc["nodes"][0]["extras"] = extras
    return doc


def glb(doc, bin_chunk):
    js = gltf(doc)
    js += b" " * (-len(js) % 4)
    bin_chunk += b"\0" * (-len(bin_chunk) % 4)
    body = struct.pack("<I4s", len(js), b"JSON") + js + struct.pack("<I4s", len(bin_chunk), b"BIN\0") + bin_chunk
    return b"glTF" + struct.pack("<II", 2, 12 + len(body)) + body


def sparse_positions_doc(count, primitives=4, nodes=1, indices_count=None, index_value=None):
    """Reproducer 2: a sparse POSITION accessor without bufferView (all zeros but the sparse
    values), declaring `count` vertices, used by `primitives` primitives and `nodes` nodes."""
    sparse_n = 1
    index = count - 1 if index_value is None else index_value
    buf = struct.pack("<I", index) + struct.pack("<3f", 1, 2, 3)
    data = "data:application/octet-stream;base64," + __import__("base64").b64encode(buf).decode()
    return {
        "asset": {"version": "2.0"},
        "scene": 0,
        "scenes": [{"nodes": list(range(nodes))}],
        "nodes": [{"mesh": 0} for _ in range(nodes)],
        "meshes": [{"primitives": [{"attributes": {"POSITION": 0}}] * primitives}],
        "buffers": [{"byteLength": len(buf), "uri": data}],
        "bufferViews": [
            {"buffer": 0, "byteOffset": 0, "byteLength": 4},
            {"buffer": 0, "byteOffset": 4, "byteLength": 12},
        ],
        "accessors": [
            {
                "componentType": 5126,
                "count": count,
                "type": "VEC3",
                "min": [0, 0, 0],
                "max": [1, 2, 3],
                "sparse": {
                    "count": sparse_n,
                    "indices": {"bufferView": 0, "componentType": 5125},
                    "values": {"bufferView": 1},
                },
            }
        ],
    }


# ---- the corpus ---------------------------------------------------------------------------


def write(target, name, data, root=CORPUS):
    path = root / target / name
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_bytes(data if isinstance(data, bytes) else data.encode())


def scene_seed(path):
    """A scene of the project, its file paths pointed at the names the scene target writes."""
    text = path.read_text()
    text = re.sub(r'"[^"\n]*\.obj"', '"mesh.obj"', text)
    text = re.sub(r'"[^"\n]*\.gltf"', '"mesh.gltf"', text)
    text = re.sub(r'soundings = "[^"\n]*"', 'soundings = "soundings.xyz"', text)
    text = re.sub(r'shoreline = "[^"\n]*"', 'shoreline = "shoreline.csv"', text)
    return text


def scenes():
    for path in sorted((ROOT / "scenes").glob("*.toml")):
        write("scene", path.name, scene_seed(path))
    for folder in ("kodim16", "survey"):
        camera = (ROOT / "scenes" / folder / "camera.toml").read_text()
        montage = scene_seed(ROOT / "scenes" / folder / "montage.toml")
        write("scene", f"{folder}-montage.toml", parts(montage, camera))
    write("scene", "survey-existing.toml", scene_seed(ROOT / "scenes" / "survey" / "existing.toml"))
    lake = scene_seed(ROOT / "scenes" / "lake.toml")
    # Reproducer 11: 1e308 printed as 309 digits.
    write("scene", "repro-11-huge-number.toml", re.sub(r"fov_y_deg = [0-9.]+", "fov_y_deg = 1e308", lake))
    # Reproducer 11: a bad value echoed whole (10 MB in the issue; 100 KB here, to keep the
    # corpus small: enough to see it cut).
    write("scene", "repro-11-long-value.toml", re.sub(r'tone_map = "[a-z]+"', 'tone_map = "' + "x" * 100_000 + '"', lake))
    # Reproducer 11: a directory reported as "does not exist".
    montage = scene_seed(ROOT / "scenes" / "survey" / "montage.toml")
    write("scene", "repro-11-camera-is-directory.toml", montage.replace('file = "camera.toml"', 'file = "."'))
    # Reproducer 8: a device as a referenced file.
    write("scene", "repro-08-camera-dev-zero.toml", montage.replace('file = "camera.toml"', 'file = "/dev/zero"'))
    write("scene", "bad-empty.toml", "")
    write("scene", "bad-not-toml.toml", "[output\nwidth = = 3\n")
    write("scene", "bad-nan.toml", re.sub(r"fov_y_deg = [0-9.]+", "fov_y_deg = nan", lake))
    write("scene", "bad-camera-file-syntax.toml", parts(montage, "[camera]\nfocal_px = \n"))


CUBE_OBJ = """mtllib a.mtl
v 0 0 0
v 1 0 0
v 1 1 0
v 0 1 0
v 0 0 1
v 1 0 1
v 1 1 1
v 0 1 1
vt 0 0
vt 1 0
vt 1 1
vt 0 1
vn 0 0 -1
vn 0 0 1
usemtl tex
f 1/1/1 4/4/1 3/3/1 2/2/1
usemtl plain
f 5/1/2 6/2/2 7/3/2 8/4/2
f 1 2 6 5
f 2 3 7 6
f 3 4 8 7
f 4 1 5 8
"""

CUBE_MTL = """newmtl tex
Kd 1 1 1
map_Kd a.png

newmtl plain
Kd 0.5 0.4 0.3
"""


def objs():
    survey = ROOT / "scenes" / "survey"
    write("obj", "survey-targets.obj", parts((survey / "targets.obj").read_text().replace("targets.mtl", "a.mtl"), (survey / "targets.mtl").read_bytes()))
    small_png = png(4, 4, 2, 8, gradient_rows(4, 3, 8))
    write("obj", "cube-textured.obj", parts(CUBE_OBJ, CUBE_MTL, small_png))
    write("obj", "cube-no-mtl.obj", CUBE_OBJ.replace("mtllib a.mtl\n", ""))
    write("obj", "triangle.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n")
    # Reproducer 10: non-finite Kd accepted.
    write("obj", "repro-10-kd-nan.obj", parts(CUBE_OBJ, CUBE_MTL.replace("Kd 0.5 0.4 0.3", "Kd nan nan nan")))
    write("obj", "repro-10-kd-inf.obj", parts(CUBE_OBJ, CUBE_MTL.replace("Kd 0.5 0.4 0.3", "Kd 1 1 inf")))
    # Reproducer 10: `f 1//1` with no `vn`.
    write("obj", "repro-10-normal-index-without-vn.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1//1 2//1 3//1\n")
    # Reproducer 8: mtllib and map_Kd following ../ and absolute paths.
    write("obj", "repro-08-mtllib-parent.obj", CUBE_OBJ.replace("mtllib a.mtl", "mtllib ../a.mtl"))
    write("obj", "repro-08-mtllib-absolute.obj", CUBE_OBJ.replace("mtllib a.mtl", "mtllib /etc/passwd"))
    write("obj", "repro-08-map-kd-dev-zero.obj", parts(CUBE_OBJ, CUBE_MTL.replace("map_Kd a.png", "map_Kd /dev/zero")))
    # Reproducer 7: texture limits per image, not in total: three materials each decoding
    # one 8192² RGBA16 texture (within the per-image limit; 3.2 GB in all in the issue).
    big = png(8192, 8192, 6, 16)
    three = "".join(f"newmtl t{i}\nKd 1 1 1\nmap_Kd a.png\n\n" for i in range(3))
    faces = "".join(f"usemtl t{i}\nf 1/1 2/2 3/3\n" for i in range(3))
    write("obj", "repro-07-three-8192-textures.obj", parts("mtllib a.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 0 1\n" + faces, three, big))
    write("obj", "bad-index-past-end.obj", "v 0 0 0\nv 1 0 0\nf 1 2 9\n")
    write("obj", "bad-nan-vertex.obj", "v nan 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n")
    write("obj", "bad-texture-not-image.obj", parts(CUBE_OBJ, CUBE_MTL, b"not an image"))


def gltfs():
    for name in KHRONOS_SAMPLES:
        src = KHRONOS / name / f"{name}.gltf"
        assert src.stat().st_size < 50_000, src
        write("gltf", f"khronos-{name}.gltf", src.read_bytes())
    write("gltf", "pier.gltf", (ROOT / "meshes" / "pier.gltf").read_bytes())
    buf = triangle_buffer()
    write("gltf", "triangle-external-bin.gltf", parts(gltf(triangle_doc()), buf))
    write("gltf", "triangle.glb", glb(triangle_doc(uri=None), buf))
    textured = triangle_doc()
    textured["images"] = [{"uri": "a.png"}]
    textured["textures"] = [{"source": 0}]
    textured["materials"] = [{"pbrMetallicRoughness": {"baseColorTexture": {"index": 0}}}]
    textured["meshes"][0]["primitives"][0]["material"] = 0
    write("gltf", "triangle-texture.gltf", parts(gltf(textured), buf, png(2, 2, 6, 8, gradient_rows(2, 4, 8))))
    # Reproducer 2: a 610-byte sparse accessor of 16 777 215 vertices used by 4 primitives.
    write("gltf", "repro-02-sparse-16m-vertices.gltf", gltf(sparse_positions_doc(16_777_215)))
    # Reproducer 2: 1 000 nodes instancing one mesh.
    write("gltf", "repro-02-thousand-instances.gltf", gltf(sparse_positions_doc(1_000_000, primitives=1, nodes=1000)))
    # Reproducer 10: a sparse index past the accessor.
    write("gltf", "repro-10-sparse-index-past-end.gltf", gltf(sparse_positions_doc(3, primitives=1, index_value=7)))
    # Reproducer 10: asset.version "1.0" accepted.
    write("gltf", "repro-10-version-1.gltf", parts(gltf(triangle_doc(version="1.0")), buf))
    # Reproducer 10: extras of any JSON type refused.
    for kind, extras in (("array", [1, 2]), ("string", "note"), ("number", 42)):
        write("gltf", f"repro-10-extras-{kind}.gltf", parts(gltf(triangle_doc(extras=extras)), buf))
    # Reproducer 8: buffer URIs outside the folder.
    write("gltf", "repro-08-buffer-parent.gltf", gltf(triangle_doc(uri="../a.bin")))
    write("gltf", "repro-08-buffer-dev-zero.gltf", gltf(triangle_doc(uri="/dev/zero")))
    write("gltf", "bad-short-buffer.gltf", parts(gltf(triangle_doc()), buf[:20]))
    write("gltf", "bad-truncated.glb", glb(triangle_doc(uri=None), buf)[:40])
    write("gltf", "bad-not-json.gltf", b"{\"asset\": ")


def soundings():
    lines = (ROOT / "scenes" / "bay" / "survey.xyz").read_text().splitlines(keepends=True)
    write("soundings", "bay-survey-head.xyz", "".join(lines[:300]))
    write("soundings", "header.csv", "easting,northing,depth\n0,0,1.5\n10,0,2.0\n0,10,2.5\n10,10,3.0\n")
    write("soundings", "nan-dropped.xyz", "0 0 1\n1 0 nan\n0 1 2\n1 1 3\ninf 2 1\n")
    cells = [float((x * 7 + y * 3) % 11) for y in range(6) for x in range(5)]
    write("soundings", "grid.tif", geotiff(5, 6, cells))
    write("soundings", "grid-deflate-nodata.tif", geotiff(5, 6, cells[:-1] + [-9999.0], 8, extra=[(42113, "A", "-9999")]))
    # Reproducer 6: a 262 KB deflate GeoTIFF of 8192² cells.
    z = zlib.compressobj(9)
    row = struct.pack("<f", 2.0) * 8192
    data = b"".join(z.compress(row) for _ in range(8192)) + z.flush()
    write("soundings", "repro-06-deflate-8192x8192.tif", geotiff(8192, 8192, compression=8, data=data))
    # Reproducer 11: 1e308 (the soundings' own; the shoreline's is in that corpus).
    write("soundings", "repro-11-huge-value.xyz", "0 0 1e308\n1 0 1\n0 1 1\n")
    write("soundings", "bad-too-few.xyz", "0 0 1\n1 1 1\n")
    write("soundings", "bad-ragged.csv", "x,y,z\n0,0,1\n1,0\n0,1,1\n")
    write("soundings", "bad-truncated.tif", geotiff(5, 6, cells)[:60])


def shorelines():
    write("shoreline", "bay-shoreline.csv", (ROOT / "scenes" / "bay" / "shoreline.csv").read_bytes())
    write("shoreline", "two-rings.csv", "x,y\n0,0\n100,0\n100,100\n0,100\n\n40,40\n60,40\n50,60\n")
    polygon = {
        "type": "FeatureCollection",
        "features": [
            {
                "type": "Feature",
                "properties": {},
                "geometry": {
                    "type": "Polygon",
                    "coordinates": [
                        [[0, 0], [100, 0], [100, 100], [0, 100], [0, 0]],
                        [[40, 40], [60, 40], [50, 60], [40, 40]],
                    ],
                },
            },
            {"type": "Feature", "properties": {}, "geometry": {"type": "LineString", "coordinates": [[10, 10, 1], [20, 30, 2]]}},
            {
                "type": "Feature",
                "properties": {},
                "geometry": {"type": "GeometryCollection", "geometries": [{"type": "MultiLineString", "coordinates": [[[1, 1], [2, 2]]]}]},
            },
        ],
    }
    write("shoreline", "polygon-hole-breakline.geojson", json.dumps(polygon, indent=1))
    # Reproducer 10: a zero-area ring (accepted; the render then has no water faces).
    write("shoreline", "repro-10-zero-area-ring.csv", "x,y\n0,0\n10,0\n20,0\n")
    # Reproducer 11: a shoreline's 1e308 (blamed on the soundings by the triangulation).
    write("shoreline", "repro-11-huge-coordinate.csv", "x,y\n0,0\n1e308,0\n0,100\n")
    write("shoreline", "bad-two-points.csv", "0,0\n1,1\n")
    write("shoreline", "bad-geojson-type.geojson", '{"type": "Circle", "coordinates": [0, 0]}')
    write("shoreline", "bad-geojson-syntax.geojson", '{"type": "Feature", "geometry": ')


def control_points():
    write("control_points", "survey-control.csv", (ROOT / "scenes" / "survey" / "control.csv").read_bytes())
    header, *rows = (ROOT / "scenes" / "survey" / "control.csv").read_text().strip().splitlines()
    data_rows = [r for r in rows if r and not r.startswith("#")]
    # Reproducer 1: a control-point name of 65 536 bytes.
    long_name = "n" * 65_536
    first = data_rows[0].split(",", 1)
    write("control_points", "repro-01-name-65536-bytes.csv", "\n".join([header, long_name + "," + first[1]] + data_rows[1:]) + "\n")
    # Reproducer 9: calibration is quadratic (4 000 points over 20 s): points on a grid of
    # site positions, clicked where a fixed camera would see them. (It took 78 s in the debug
    # replay before the screening was made near-linear; well under a second now.)
    many = [header]
    for i in range(4000):
        x, y, z = (i % 20) * 2.0, 50.0 + (i // 20 % 20) * 2.0, (i // 400) * 0.5
        # A pinhole at the origin looking north (+y), focal 400 px, centre (640, 360): every
        # point inside the 1280 × 720 survey photo, so a calibration runs on all of them.
        u, v = 640 + 400 * x / y, 360 - 400 * z / y
        many.append(f"p{i},{x},{y},{z},{u:.4f},{v:.4f}")
    write("control_points", "repro-09-4000-points.csv", "\n".join(many) + "\n")
    write("control_points", "bad-nan.csv", header + "\n" + data_rows[0].rsplit(",", 1)[0] + ",nan\n")
    write("control_points", "bad-duplicate-name.csv", "\n".join([header, data_rows[0], data_rows[0]]) + "\n")
    write("control_points", "bad-missing-column.csv", "name,x,y,z,u\na,1,2,3,4\n")
    write("control_points", "few-points.csv", "\n".join([header] + data_rows[:3]) + "\n")


def images():
    write("image_header", "rgb8.png", png(8, 6, 2, 8, gradient_rows(8, 3, 8)))
    write("image_header", "rgb16.png", png(8, 6, 2, 16, gradient_rows(8, 3, 16)))
    write("image_header", "grey8.png", png(5, 3, 0, 8, gradient_rows(5, 1, 8)))
    write("image_header", "rgba8-transparent.png", png(4, 4, 6, 8, gradient_rows(4, 4, 8)))
    write("image_header", "grey.jpg", jpeg(16, 8, jpeg_blocks(16, 8)))
    write("image_header", "exif-rotated.jpg", jpeg(16, 8, jpeg_blocks(16, 8))[:2] + exif_app1(6) + jpeg(16, 8, jpeg_blocks(16, 8))[2:])
    rgb = bytes((x * 40 + c * 90) % 256 for y in range(4) for x in range(6) for c in range(3))
    write("image_header", "rgb8.tif", tiff(6, 4, 8, 3, rgb))
    write("image_header", "small.exr", exr(6, 4))
    # Reproducer 3: an EXR whose displayWindow is 16384² around a small data window.
    write("image_header", "repro-03-exr-display-16384.exr", exr(4, 4, display=(0, 0, 16383, 16383)))
    # The fuzzer's shape of the same cause: long and thin, within the old pixel limit (a 6 × 4
    # data window in a 6 × 33 619 972 display window; `read_picture` allocated 2.42 GB).
    write("image_header", "repro-03-exr-display-6x33619972.exr", exr(6, 4, display=(0, 0, 5, 33_619_971)))
    # Reproducer 4: a 633-byte JPEG whose header claims 16384 × 16384.
    write("image_header", "repro-04-jpeg-16384.jpg", jpeg(16384, 16384, b"\x00" * 500))
    # Reproducer 10: a truncated JPEG accepted without a warning.
    whole = jpeg(64, 64, jpeg_blocks(64, 64))
    write("image_header", "repro-10-truncated.jpg", whole[: len(whole) - 12])
    # Reproducer 11: 12 bits per sample reported as "12 samples per pixel".
    write("image_header", "repro-11-tiff-12-bits.tif", tiff(2, 2, 12, 1, b"\0" * 6))
    write("image_header", "bad-png-crc.png", png(4, 4, 2, 8)[:-5] + b"XXXXX")
    write("image_header", "bad-png-truncated.png", png(16, 16, 2, 8, gradient_rows(16, 3, 8))[:60])
    write("image_header", "bad-zero-width.png", png(0, 4, 2, 8, idat=zlib.compress(b"\0" * 4)))
    write("image_header", "bad-not-an-image.img", b"hello")


def main():
    if CORPUS.exists():
        shutil.rmtree(CORPUS)
    scenes()
    objs()
    gltfs()
    soundings()
    shorelines()
    control_points()
    images()
    total = sum(p.stat().st_size for p in CORPUS.rglob("*") if p.is_file())
    count = sum(1 for p in CORPUS.rglob("*") if p.is_file())
    print(f"{count} files, {total} bytes in {CORPUS}")


if __name__ == "__main__":
    main()
