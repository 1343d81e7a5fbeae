#!/usr/bin/env python3
"""Survey targets for the surveyed-montage example (scenes/survey/), with the Python standard
library only, deterministically:

  targets.obj + targets.mtl   magenta target boards on dark posts, site frame (x east, y north,
                              z up, metres), each board vertical and turned to face the
                              photographer's position
  targets.csv                 name,x,y,z of each board's centre: what a surveyor's total
                              station would record

The boards stand on the lake shore of the default scene (meshes/shore.obj) and on posts in its
water, from 19 m to 320 m from the camera and from 1.5 m to 12 m above the water, so that the
control points are neither collinear nor coplanar. A board's side is chosen to cover about
twelve pixels of the 1280 x 720 photo, so its centroid is found to a fraction of a pixel.

The names T01.. number the boards from left to right as seen from the photo position, as the
surveyor's sketch of the site would: `find_targets` pairs the boards it finds in the photo
with these names in that order.

Run from anywhere:  python3 scenes/survey/generate.py
"""

import math
import os

HERE = os.path.dirname(os.path.abspath(__file__))

# The photographer's position and the point the photo is centred on (scenes/survey/existing.toml).
CAMERA = (-30.0, 62.0, 3.6)
LOOK_AT = (340.0, 700.0, 0.0)
FOV_Y_DEG = 42.0
WIDTH, HEIGHT = 1280, 720

# Board centres (x, y, z) [m].
BOARDS = [
    (-24.0, 80.0, 1.5), (-12.0, 76.0, 3.0), (-8.0, 82.0, 1.8), (-28.0, 100.0, 2.5),
    (-5.0, 105.0, 5.0), (15.0, 95.0, 2.0), (-30.0, 150.0, 4.0), (20.0, 140.0, 7.0),
    (60.0, 150.0, 3.0), (-20.0, 230.0, 6.0), (90.0, 240.0, 9.0), (40.0, 300.0, 4.0),
    (280.0, 330.0, 12.0), (-10.0, 330.0, 10.0),
]
PIXELS_PER_BOARD = 12.0
POST_WIDTH_M = 0.12
POST_FOOT_Z_M = -3.0


def sub(a, b):
    return [a[i] - b[i] for i in range(3)]


def dot(a, b):
    return sum(a[i] * b[i] for i in range(3))


def cross(a, b):
    return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]


def unit(a):
    n = math.sqrt(dot(a, a))
    return [x / n for x in a]


def camera_axes():
    forward = unit(sub(LOOK_AT, CAMERA))
    right = unit(cross(forward, [0.0, 0.0, 1.0]))
    down = cross(forward, right)
    focal_px = 0.5 * HEIGHT / math.tan(math.radians(0.5 * FOV_Y_DEG))
    return forward, right, down, focal_px


def project(p):
    forward, right, down, focal_px = camera_axes()
    c = sub(p, CAMERA)
    depth = dot(c, forward)
    return (focal_px * dot(c, right) / depth + 0.5 * WIDTH,
            focal_px * dot(c, down) / depth + 0.5 * HEIGHT, depth)


def box(centre_xy, half_x, half_y, z0, z1, along, across):
    """The 8 corners of a box with axes `along` (horizontal, in the board's plane) and `across`."""
    cx, cy = centre_xy
    corners = []
    for sz in (z0, z1):
        for sa, sb in ((-1, -1), (1, -1), (1, 1), (-1, 1)):
            corners.append((cx + sa * half_x * along[0] + sb * half_y * across[0],
                            cy + sa * half_x * along[1] + sb * half_y * across[1], sz))
    return corners


BOX_FACES = [(0, 3, 2, 1), (4, 5, 6, 7), (0, 1, 5, 4), (1, 2, 6, 5), (2, 3, 7, 6), (3, 0, 4, 7)]


def main():
    _, _, _, focal_px = camera_axes()
    seen = sorted(BOARDS, key=lambda b: project(b)[0])
    for b in seen:
        u, v, depth = project(b)
        assert 0 < u < WIDTH and 0 < v < HEIGHT and depth > 0, f"board {b} is outside the photo"
    vertices, faces = [], []  # faces: (material, indices)

    def add_box(corners, material):
        base = len(vertices)
        vertices.extend(corners)
        for f in BOX_FACES:
            faces.append((material, [base + i + 1 for i in f]))

    rows = ["name,x,y,z"]
    for k, (x, y, z) in enumerate(seen):
        name = f"T{k + 1:02d}"
        rows.append(f"{name},{x:.3f},{y:.3f},{z:.3f}")
        _, _, depth = project((x, y, z))
        side = max(0.6, PIXELS_PER_BOARD * depth / focal_px)
        to_camera = unit([CAMERA[0] - x, CAMERA[1] - y, 0.0])
        along = [-to_camera[1], to_camera[0]]
        across = [to_camera[0], to_camera[1]]
        thickness = 0.04 * side
        add_box(box((x, y), 0.5 * side, 0.5 * thickness, z - 0.5 * side, z + 0.5 * side,
                    along, across), "board")
        # The post stands behind the board, so the board's face is all magenta.
        post_xy = (x - across[0] * (thickness + POST_WIDTH_M), y - across[1] * (thickness + POST_WIDTH_M))
        add_box(box(post_xy, 0.5 * POST_WIDTH_M, 0.5 * POST_WIDTH_M, POST_FOOT_Z_M, z + 0.5 * side,
                    along, across), "post")

    with open(os.path.join(HERE, "targets.mtl"), "w") as f:
        f.write("# survey boards: saturated magenta, found by find_targets; posts: dark timber\n")
        f.write("newmtl board\nKd 0.62 0.02 0.45\n\nnewmtl post\nKd 0.05 0.04 0.03\n")
    with open(os.path.join(HERE, "targets.obj"), "w") as f:
        f.write("# made by scenes/survey/generate.py: survey boards (site frame, z up, metres)\n")
        f.write("mtllib targets.mtl\n")
        for v in vertices:
            f.write(f"v {v[0]:.4f} {v[1]:.4f} {v[2]:.4f}\n")
        current = None
        for material, idx in faces:
            if material != current:
                f.write(f"usemtl {material}\n")
                current = material
            f.write("f " + " ".join(str(i) for i in idx) + "\n")
    with open(os.path.join(HERE, "targets.csv"), "w") as f:
        f.write("\n".join(rows) + "\n")
    print(f"targets.obj: {len(seen)} boards; targets.csv written")


if __name__ == "__main__":
    main()
