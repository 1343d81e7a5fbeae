//! Clipping in homogeneous space, before the divide by w.
//!
//! A camera at the waterline has geometry right in front of and behind it. Clipping against
//! the near plane w ≥ NEAR_M before projecting means no vertex behind the camera is ever
//! divided by a negative or zero w (which would smear the triangle across the image). The
//! four guard-band planes keep the projected coordinates within ±GUARD viewports of the image,
//! so the fixed-point edge functions never overflow; they cut only outside the image and
//! therefore change no covered pixel.

use glam::{DVec3, Vec3};

/// Near-plane distance along the viewing direction [m].
pub const NEAR_M: f64 = 0.01;

/// A vertex in homogeneous pixel coordinates (x_c, y_c, w), carrying its barycentric
/// coordinates in the *source* triangle so attributes can be interpolated after clipping.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ClipVertex {
    pub clip: DVec3,
    pub source_bary: Vec3,
}

/// The five planes: w ≥ near, and the guard band x_lo·w ≤ x_c ≤ x_hi·w, y_lo·w ≤ y_c ≤ y_hi·w.
#[derive(Clone, Copy, Debug)]
pub struct ClipPlanes {
    pub x_lo: f64,
    pub x_hi: f64,
    pub y_lo: f64,
    pub y_hi: f64,
}

impl ClipPlanes {
    /// Guard band of one image size on each side.
    pub fn for_image(width: u32, height: u32) -> ClipPlanes {
        let guard = width.max(height) as f64;
        ClipPlanes {
            x_lo: -guard,
            x_hi: width as f64 + guard,
            y_lo: -guard,
            y_hi: height as f64 + guard,
        }
    }

    /// Signed distances (≥ 0 inside) of `c` to each plane.
    fn distances(&self, c: DVec3) -> [f64; 5] {
        [
            c.z - NEAR_M,
            c.x - self.x_lo * c.z,
            self.x_hi * c.z - c.x,
            c.y - self.y_lo * c.z,
            self.y_hi * c.z - c.y,
        ]
    }
}

/// Capacity of a clipped polygon: a triangle cut by five planes has at most 8 vertices in
/// exact arithmetic; rounding on nearly coplanar slivers could add a few, and anything past
/// the capacity is dropped rather than written out of bounds.
const MAX_VERTICES: usize = 16;

/// A clipped convex polygon.
#[derive(Clone, Copy, Debug)]
pub struct ClippedPolygon {
    pub vertices: [ClipVertex; MAX_VERTICES],
    pub len: usize,
}

impl ClippedPolygon {
    fn push(&mut self, v: ClipVertex) {
        if self.len < MAX_VERTICES {
            self.vertices[self.len] = v;
            self.len += 1;
        }
    }
}

impl ClippedPolygon {
    pub fn as_slice(&self) -> &[ClipVertex] {
        &self.vertices[..self.len]
    }
}

/// Sutherland–Hodgman clipping of one triangle against all five planes, without allocating.
pub fn clip_triangle(triangle: [ClipVertex; 3], planes: &ClipPlanes) -> ClippedPolygon {
    let empty = ClipVertex {
        clip: DVec3::ZERO,
        source_bary: Vec3::ZERO,
    };
    let mut poly = ClippedPolygon {
        vertices: [empty; MAX_VERTICES],
        len: 3,
    };
    poly.vertices[..3].copy_from_slice(&triangle);

    let all_inside = triangle
        .iter()
        .all(|v| planes.distances(v.clip).iter().all(|&d| d >= 0.0));
    if all_inside {
        return poly;
    }

    for plane in 0..5 {
        let mut out = ClippedPolygon {
            vertices: [empty; MAX_VERTICES],
            len: 0,
        };
        let n = poly.len;
        for i in 0..n {
            let a = poly.vertices[i];
            let b = poly.vertices[(i + 1) % n];
            let da = planes.distances(a.clip)[plane];
            let db = planes.distances(b.clip)[plane];
            if da >= 0.0 {
                out.push(a);
            }
            if (da >= 0.0) != (db >= 0.0) {
                let t = da / (da - db);
                out.push(ClipVertex {
                    clip: a.clip + (b.clip - a.clip) * t,
                    source_bary: a.source_bary + (b.source_bary - a.source_bary) * t as f32,
                });
            }
        }
        poly = out;
        if poly.len < 3 {
            poly.len = 0;
            return poly;
        }
    }
    poly
}

#[cfg(test)]
mod tests {
    use super::*;

    fn vertex(x: f64, y: f64, w: f64, i: usize) -> ClipVertex {
        let mut b = Vec3::ZERO;
        b[i] = 1.0;
        ClipVertex {
            clip: DVec3::new(x, y, w),
            source_bary: b,
        }
    }

    #[test]
    fn a_triangle_inside_is_untouched() {
        let planes = ClipPlanes::for_image(100, 100);
        let t = [
            vertex(10.0, 10.0, 1.0, 0),
            vertex(90.0, 10.0, 1.0, 1),
            vertex(50.0, 80.0, 1.0, 2),
        ];
        let p = clip_triangle(t, &planes);
        assert_eq!(p.as_slice(), &t);
    }

    #[test]
    fn a_vertex_behind_the_camera_is_cut_at_the_near_plane() {
        let planes = ClipPlanes::for_image(100, 100);
        let t = [
            vertex(50.0, 50.0, 1.0, 0),
            vertex(60.0, 50.0, 1.0, 1),
            vertex(0.0, 0.0, -1.0, 2),
        ];
        let p = clip_triangle(t, &planes);
        assert_eq!(p.len, 4);
        for v in p.as_slice() {
            assert!(v.clip.z >= NEAR_M - 1e-12);
            let sum = v.source_bary.x + v.source_bary.y + v.source_bary.z;
            assert!((sum - 1.0).abs() < 1e-6, "barycentrics stay affine");
        }
    }

    #[test]
    fn a_triangle_entirely_behind_vanishes() {
        let planes = ClipPlanes::for_image(100, 100);
        let t = [
            vertex(1.0, 1.0, -1.0, 0),
            vertex(2.0, 1.0, -2.0, 1),
            vertex(1.0, 2.0, -0.5, 2),
        ];
        assert_eq!(clip_triangle(t, &planes).len, 0);
    }
}
