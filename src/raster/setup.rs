//! Triangle setup in fixed point: vertices snapped to 1/256 pixel, integer edge functions
//! and the top-left rule.
//!
//! Exact integer edge functions make coverage a property of the snapped vertices alone: a
//! pixel centre on an edge shared by two triangles belongs to exactly one of them (the one
//! for which the edge is a top or left edge), whatever the thread count or the tile a
//! triangle is drawn in.

use super::clip::ClipVertex;
use glam::Vec3;

/// Sub-pixel precision of snapped vertices: 8 bits (1/256 pixel).
pub const SUBPIXEL_BITS: u32 = 8;
/// One pixel in fixed-point units.
pub const FIXED_ONE: i64 = 1 << SUBPIXEL_BITS;

/// A screen triangle ready for scan conversion, counter-clockwise in the edge-function sense
/// (positive area), with its pixel bounding box clipped to the image.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TriangleSetup {
    /// Index of the source triangle in the scene.
    pub source: u32,
    pub x: [i64; 3],
    pub y: [i64; 3],
    /// 1/w per vertex, for perspective-correct interpolation.
    pub inv_w: [f32; 3],
    /// Barycentrics of each vertex in the source triangle.
    pub source_bary: [Vec3; 3],
    /// Twice the signed area, > 0.
    pub area: i64,
    /// Inclusive pixel bounds whose sample points may be covered.
    pub px_min: i64,
    pub px_max: i64,
    pub py_min: i64,
    pub py_max: i64,
}

/// An edge function E(p) = A(p.x − a.x) + B(p.y − a.y) with its top-left bias.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Edge {
    pub a: i64,
    pub b: i64,
    pub origin_x: i64,
    pub origin_y: i64,
    /// 0 on top and left edges (a sample exactly on them is inside), −1 elsewhere.
    pub bias: i64,
}

impl Edge {
    fn new(from: (i64, i64), to: (i64, i64)) -> Edge {
        let a = to.1 - from.1;
        let b = -(to.0 - from.0);
        // With y pointing down and positive area, a "left" edge runs downward (dy > 0) and a
        // "top" edge is horizontal running toward −x (dy = 0, dx < 0).
        let top_left = a > 0 || (a == 0 && b > 0);
        Edge {
            a,
            b,
            origin_x: from.0,
            origin_y: from.1,
            bias: if top_left { 0 } else { -1 },
        }
    }

    #[inline]
    pub fn at(&self, x: i64, y: i64) -> i64 {
        self.a * (x - self.origin_x) + self.b * (y - self.origin_y)
    }
}

impl TriangleSetup {
    /// Snaps a projected triangle; `None` when it is degenerate or misses the image.
    /// `sample_offset` is the sample point's position inside each pixel, in fixed point.
    pub fn new(
        vertices: [ClipVertex; 3],
        source: u32,
        sample_offset: (i64, i64),
        width: u32,
        height: u32,
    ) -> Option<TriangleSetup> {
        let snap = |v: f64| (v * FIXED_ONE as f64).round() as i64;
        let mut x = [0; 3];
        let mut y = [0; 3];
        let mut inv_w = [0.0; 3];
        let mut source_bary = [Vec3::ZERO; 3];
        for (i, v) in vertices.iter().enumerate() {
            let w = v.clip.z;
            x[i] = snap(v.clip.x / w);
            y[i] = snap(v.clip.y / w);
            inv_w[i] = (1.0 / w) as f32;
            source_bary[i] = v.source_bary;
        }
        let mut area = Edge::new((x[0], y[0]), (x[1], y[1])).at(x[2], y[2]);
        if area == 0 {
            return None;
        }
        if area < 0 {
            x.swap(1, 2);
            y.swap(1, 2);
            inv_w.swap(1, 2);
            source_bary.swap(1, 2);
            area = -area;
        }
        let (ox, oy) = sample_offset;
        // Pixel p's sample sits at p·ONE + o: it can be covered only if min ≤ p·ONE + o ≤ max.
        let first = |lo: i64, o: i64| (lo - o + FIXED_ONE - 1).div_euclid(FIXED_ONE);
        let last = |hi: i64, o: i64| (hi - o).div_euclid(FIXED_ONE);
        let px_min = first(*x.iter().min()?, ox).max(0);
        let px_max = last(*x.iter().max()?, ox).min(width as i64 - 1);
        let py_min = first(*y.iter().min()?, oy).max(0);
        let py_max = last(*y.iter().max()?, oy).min(height as i64 - 1);
        if px_min > px_max || py_min > py_max {
            return None;
        }
        Some(TriangleSetup {
            source,
            x,
            y,
            inv_w,
            source_bary,
            area,
            px_min,
            px_max,
            py_min,
            py_max,
        })
    }

    /// The frame rows a triangle with these vertices can cover at *any* sample offset, or
    /// `None` where it covers none (zero area, or wholly above or below the image): the
    /// rows of [`TriangleSetup::new`] at the lowest and the highest offset, so that a frame
    /// can sort its triangles into tiles of rows once for all its sample passes.
    pub fn rows_at_any_offset(vertices: &[ClipVertex; 3], height: u32) -> Option<(i64, i64)> {
        let snap = |v: f64| (v * FIXED_ONE as f64).round() as i64;
        let (mut x, mut y) = ([0; 3], [0; 3]);
        for (i, v) in vertices.iter().enumerate() {
            x[i] = snap(v.clip.x / v.clip.z);
            y[i] = snap(v.clip.y / v.clip.z);
        }
        if Edge::new((x[0], y[0]), (x[1], y[1])).at(x[2], y[2]) == 0 {
            return None;
        }
        let first = (*y.iter().min()? - (FIXED_ONE - 1) + FIXED_ONE - 1).div_euclid(FIXED_ONE);
        let last = y.iter().max()?.div_euclid(FIXED_ONE);
        let (first, last) = (first.max(0), last.min(height as i64 - 1));
        (first <= last).then_some((first, last))
    }

    /// The edge opposite each vertex: edge i runs from vertex i+1 to vertex i+2, so its value
    /// divided by the area is vertex i's barycentric coordinate.
    pub fn edges(&self) -> [Edge; 3] {
        let v = |i: usize| (self.x[i], self.y[i]);
        [
            Edge::new(v(1), v(2)),
            Edge::new(v(2), v(0)),
            Edge::new(v(0), v(1)),
        ]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn top_and_left_edges_are_inclusive() {
        // a = (0,0), b = (0,10), c = (10,0) in pixels: a→b is a left edge, c→a a top edge,
        // b→c the bottom-right hypotenuse.
        let one = FIXED_ONE;
        let left = Edge::new((0, 0), (0, 10 * one));
        let top = Edge::new((10 * one, 0), (0, 0));
        let hypotenuse = Edge::new((0, 10 * one), (10 * one, 0));
        assert_eq!(left.bias, 0);
        assert_eq!(top.bias, 0);
        assert_eq!(hypotenuse.bias, -1);
        assert!(
            left.at(5 * one, 5 * one) > 0,
            "interior is on the positive side"
        );
    }
}
