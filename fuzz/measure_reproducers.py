#!/usr/bin/env python3
"""Runs every reproducer of issue #15 through the real `aquatint` command, as a user would,
and measures what the issue's "done when" asks: the exit code (0 or 1/2 with a message, never
a signal), the wall time (at most 20 s), the peak memory (at most 2 GiB) and that no output
file is left behind.

The reproducers are the `repro-*` files of fuzz/corpus/<target>/ (split into their files on
the fuzz harness's part marker, as fuzz/src/entry.rs does) plus the cases a corpus file cannot
hold (symlinks to /dev/zero and out of a model's folder, a directory as the scene).

    cargo build --release
    python3 fuzz/measure_reproducers.py [--binary target/release/aquatint] [--markdown]

Standard library only. Exits 1 when any reproducer breaks a rule.
"""

import argparse
import os
import pathlib
import re
import subprocess
import sys
import tempfile
import threading
import time

ROOT = pathlib.Path(__file__).resolve().parent.parent
MARKER = b"\n--8<--\n"
MAX_PARTS = 3
PART_NAMES = {"obj": ["a.mtl", "a.png"], "gltf": ["a.bin", "a.png"]}
LIMIT_S = 20.0
LIMIT_KIB = 2 * 1024 * 1024


def split_parts(data):
    parts = []
    rest = data
    while len(parts) + 1 < MAX_PARTS:
        at = rest.find(MARKER)
        if at < 0:
            break
        parts.append(rest[:at])
        rest = rest[at + len(MARKER):]
    parts.append(rest)
    return parts


def main_name(target, main):
    if target == "scene":
        return "scene.toml"
    if target == "obj":
        return "model.obj"
    if target == "gltf":
        return "model.glb" if main.startswith(b"glTF") else "model.gltf"
    if target == "soundings":
        if main[:4] in (b"II*\0", b"MM\0*"):
            return "soundings.tif"
        return "soundings.csv" if b"," in main.split(b"\n")[0] else "soundings.xyz"
    if target == "shoreline":
        return "shoreline.geojson" if main.lstrip()[:1] in (b"{", b"[") else "shoreline.csv"
    if target == "control_points":
        return "control.csv"
    if main.startswith(b"\x89PNG"):
        return "image.png"
    if main.startswith(b"\xff\xd8"):
        return "image.jpg"
    if main[:4] in (b"II*\0", b"MM\0*"):
        return "image.tif"
    if main.startswith(b"\x76\x2f\x31\x01"):
        return "image.exr"
    return "image.img"


SMALL = ["--width", "64", "--height", "36", "--samples", "1", "--quiet"]


def scene_with(dir, table):
    """A tiny scene (the default lake's camera and light) with `table` added."""
    text = (ROOT / "scenes/lake.toml").read_text()
    # Keep the lake's camera, sun, sky and water; drop its meshes (relative paths).
    kept = []
    skip = False
    for line in text.splitlines():
        if line.startswith("[[mesh]]"):
            skip = True
        elif line.startswith("[") and not line.startswith("[[mesh"):
            skip = False
        if not skip:
            kept.append(line)
    path = dir / "wrapper.toml"
    path.write_text("\n".join(kept) + "\n" + table + "\n")
    return path


def command_for(target, main, dir):
    """The user's command that reads `main`, and the output it would write."""
    out = dir / "out.png"
    binary = ARGS.binary
    if target == "scene":
        return [binary, "render", str(main), "-o", str(out)] + SMALL, out
    if target in ("obj", "gltf"):
        scene = scene_with(dir, f'[[mesh]]\npath = "{main.name}"\n')
        return [binary, "render", str(scene), "-o", str(out)] + SMALL, out
    if target in ("soundings", "shoreline"):
        # The example bay, with the hostile file in place of its soundings or shoreline.
        text = (ROOT / "scenes/bay.toml").read_text()
        bay = ROOT / "scenes/bay"
        soundings = main.name if target == "soundings" else str(bay / "survey.xyz")
        shoreline = main.name if target == "shoreline" else str(bay / "shoreline.csv")
        text = text.replace('"bay/survey.xyz"', f'"{soundings}"')
        text = text.replace('"bay/shoreline.csv"', f'"{shoreline}"')
        scene = dir / "wrapper.toml"
        scene.write_text(text)
        return [binary, "render", str(scene), "-o", str(out)] + SMALL, out
    if target == "control_points":
        out = dir / "camera.toml"
        return [binary, "calibrate", "--photo", str(ROOT / "scenes/survey/photo.png"),
                "--points", str(main), "-o", str(out)], out
    # image_header: PNG and EXR are compared with themselves by diff (the picture reader);
    # JPEG and TIFF are a montage's photo (the photo reader: header, then pixels).
    if main.suffix in (".png", ".exr"):
        return [binary, "diff", str(main), str(main), "--metric", "rmse"], dir / "none"
    text = (ROOT / "scenes/lake.toml").read_text().split("[[mesh]]")[0]
    # A montage takes the photo's size: the scene's own size would conflict with it.
    text = "\n".join(l for l in text.splitlines()
                     if not l.startswith(("width", "height")))
    scene = dir / "wrapper.toml"
    scene.write_text(text + f'\n[photo]\npath = "{main.name}"\n')
    return [binary, "render", str(scene), "-o", str(out), "--samples", "1"], out


def run(name, cmd, out, dir):
    """Runs `cmd` in `dir`; peak memory from the child's own rusage (`os.wait4`), so no
    `/usr/bin/time` is needed."""
    t0 = time.monotonic()
    with tempfile.TemporaryFile() as stdout, tempfile.TemporaryFile() as stderr:
        proc = subprocess.Popen(cmd, stdout=stdout, stderr=stderr, cwd=dir)
        # A hang must not hang the check: killed after 6 × the time limit (then reported).
        watchdog = threading.Timer(6 * LIMIT_S, proc.kill)
        watchdog.start()
        try:
            _, wait_status, usage = os.wait4(proc.pid, 0)
        finally:
            watchdog.cancel()
        proc.returncode = os.waitstatus_to_exitcode(wait_status)
        seconds = time.monotonic() - t0
        stderr.seek(0)
        err_lines = stderr.read().decode(errors="replace").strip().splitlines()
    peak_kib = usage.ru_maxrss  # KiB on Linux
    message = next((l for l in err_lines if l.startswith("error:")), "")
    if not message:
        message = next((l for l in err_lines if l.startswith("warning:")), "")
    left = out.exists() and proc.returncode != 0
    temp_left = [p.name for p in dir.iterdir() if ".tmp" in p.name or p.name.startswith(".")]
    status = proc.returncode
    problems = []
    if status < 0 or status > 2 or "signal" in " ".join(err_lines[-2:]):
        problems.append(f"ended by a signal / status {status}")
    if any("panicked" in l for l in err_lines):
        problems.append("panicked")
    if seconds > LIMIT_S:
        problems.append(f"took {seconds:.1f} s")
    if peak_kib > LIMIT_KIB:
        problems.append(f"peak {peak_kib / 1024:.0f} MiB")
    if left or temp_left:
        problems.append(f"left output behind: {temp_left or out.name}")
    if status != 0 and not message.startswith("error:") and cmd[1] != "diff":
        problems.append("failed without an error message")
    return {
        "name": name, "status": status, "seconds": seconds, "peak_mib": peak_kib / 1024,
        "message": message[:200], "problems": problems,
    }


def corpus_cases():
    for target_dir in sorted(pathlib.Path(ARGS.corpus).iterdir()):
        for file in sorted(target_dir.glob("repro-*")):
            yield target_dir.name, file


def special_cases(base):
    """Reproducer 8 and 11's cases that need the filesystem: symlinks and a directory."""
    cases = []
    d = base / "dev-zero-scene"
    d.mkdir()
    os.symlink("/dev/zero", d / "scene.toml")
    cases.append(("8: scene symlinked to /dev/zero", d,
                  [ARGS.binary, "render", str(d / "scene.toml"), "-o", str(d / "out.png")],
                  d / "out.png"))
    d = base / "dev-zero-mtl"
    d.mkdir()
    (d / "m.obj").write_text("mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl a\nf 1 2 3\n")
    os.symlink("/dev/zero", d / "m.mtl")
    scene = scene_with(d, '[[mesh]]\npath = "m.obj"\n')
    cases.append(("8: mtllib symlinked to /dev/zero", d,
                  [ARGS.binary, "render", str(scene), "-o", str(d / "out.png")] + SMALL,
                  d / "out.png"))
    d = base / "gltf-escape"
    (d / "model").mkdir(parents=True)
    (d / "secret.bin").write_bytes(b"\0" * 36)
    os.symlink(d / "secret.bin", d / "model" / "buffer.bin")
    (d / "model" / "m.gltf").write_text(
        '{"asset":{"version":"2.0"},"buffers":[{"uri":"buffer.bin","byteLength":36}],'
        '"bufferViews":[{"buffer":0,"byteLength":36}],'
        '"accessors":[{"bufferView":0,"componentType":5126,"count":3,"type":"VEC3",'
        '"min":[0,0,0],"max":[0,0,0]}],'
        '"meshes":[{"primitives":[{"attributes":{"POSITION":0}}]}],'
        '"nodes":[{"mesh":0}],"scenes":[{"nodes":[0]}]}')
    scene = scene_with(d, '[[mesh]]\npath = "model/m.gltf"\n')
    cases.append(("8: glTF buffer symlinked out of its folder", d,
                  [ARGS.binary, "render", str(scene), "-o", str(d / "out.png")] + SMALL,
                  d / "out.png"))
    d = base / "directory-scene"
    (d / "scene.toml").mkdir(parents=True)
    cases.append(("11: a directory as the scene", d,
                  [ARGS.binary, "render", str(d / "scene.toml"), "-o", str(d / "out.png")],
                  d / "out.png"))
    return cases


def main():
    results = []
    with tempfile.TemporaryDirectory(prefix="aquatint-repro-") as tmp:
        base = pathlib.Path(tmp)
        for i, (target, file) in enumerate(corpus_cases()):
            d = base / f"{i:03}"
            d.mkdir()
            parts = split_parts(file.read_bytes())
            main_path = d / main_name(target, parts[0])
            main_path.write_bytes(parts[0])
            for part_name, part in zip(PART_NAMES.get(target, []), parts[1:]):
                (d / part_name).write_bytes(part)
            cmd, out = command_for(target, main_path, d)
            results.append(run(f"{target}/{file.name}", cmd, out, d))
        for name, d, cmd, out in special_cases(base):
            results.append(run(name, cmd, out, d))
    bad = [r for r in results if r["problems"]]
    if ARGS.markdown:
        print("| reproducer | exit | time s | peak MiB | message |")
        print("|---|---|---|---|---|")
        for r in results:
            msg = r["message"].replace("|", "\\|")
            msg = re.sub(r"/tmp/aquatint-repro-[^/]*/[^/ ]*/", "", msg)
            msg = msg.replace(str(ROOT) + "/", "")
            print(f"| {r['name']} | {r['status']} | {r['seconds']:.2f} | {r['peak_mib']:.0f} "
                  f"| {msg} |")
    else:
        for r in results:
            flag = "BAD " if r["problems"] else "ok  "
            print(f"{flag}{r['name']}: exit {r['status']}, {r['seconds']:.2f} s, "
                  f"{r['peak_mib']:.0f} MiB {'; '.join(r['problems'])}")
            if r["message"]:
                print(f"      {r['message']}")
    print(f"reproducers: {len(results) - len(bad)} within the rules, {len(bad)} not")
    return 1 if bad else 0


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--binary", default=str(ROOT / "target/release/aquatint"))
    parser.add_argument("--markdown", action="store_true")
    parser.add_argument("--corpus", default=str(ROOT / "fuzz/corpus"))
    ARGS = parser.parse_args()
    sys.exit(main())
