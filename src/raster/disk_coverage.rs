//! The exact area that an ellipse covers of each pixel's square, in closed form: the box
//! filter of a small, uniformly bright source (the sun's disk in the image) over the pixels.
//!
//! Why closed form: point samples of a disk a few pixels across (or smaller than one) put
//! its energy into the image by how many samples happen to fall inside it, which moves with
//! the resolution and the sample count; the exact overlap does not (physics.md §6.2).
//!
//! How: the ellipse is the image of the unit disk under an affine map, p = c + M·u. The map
//! is inverted for the pixel's square, which becomes a parallelogram (convex) in u, and the
//! area of the unit disk inside a convex polygon is the sum over its edges (a, b) of the
//! signed area of the disk inside the triangle (0, a, b) (the polygon's area by the
//! shoelace/Green decomposition, each triangle clipped by the disk). Each edge is cut where
//! it crosses the circle, |a + t(b − a)| = 1; a piece inside the circle contributes the
//! triangle a × b / 2, a piece outside the sector atan2(a × b, a · b) / 2 (the circle's chord
//! function integrated). The area in pixels is |det M| times the area in u.
//!
//! This module knows nothing of light.

use glam::{DMat2, DVec2};

/// The signed area of the unit disk (centre 0) inside the triangle (0, a, b): positive when
/// a → b turns counter-clockwise.
fn disk_in_triangle(a: DVec2, b: DVec2) -> f64 {
    let d = b - a;
    let dd = d.length_squared();
    if dd == 0.0 {
        return 0.0;
    }
    // |a + t d|² = 1: dd t² + 2 (a·d) t + |a|² − 1 = 0.
    let half_b = a.dot(d);
    let c = a.length_squared() - 1.0;
    let discriminant = half_b * half_b - dd * c;
    let mut cuts = [0.0, 1.0, 1.0, 1.0];
    let mut count = 1;
    if discriminant > 0.0 {
        let root = discriminant.sqrt();
        for t in [(-half_b - root) / dd, (-half_b + root) / dd] {
            if t > 0.0 && t < 1.0 {
                cuts[count] = t;
                count += 1;
            }
        }
    }
    cuts[count] = 1.0;
    let mut area = 0.0;
    for k in 0..count {
        let (p, q) = (a + d * cuts[k], a + d * cuts[k + 1]);
        let cross = p.perp_dot(q);
        // A piece lies wholly inside or wholly outside the circle; its midpoint says which.
        area += if ((p + q) * 0.5).length_squared() <= 1.0 {
            0.5 * cross
        } else {
            0.5 * cross.atan2(p.dot(q))
        };
    }
    area
}

/// The area of the unit disk inside the convex polygon `polygon` (vertices in order, either
/// orientation).
pub fn unit_disk_in_convex_polygon(polygon: &[DVec2]) -> f64 {
    let n = polygon.len();
    let signed: f64 = (0..n)
        .map(|k| disk_in_triangle(polygon[k], polygon[(k + 1) % n]))
        .sum();
    // Rounding can leave a few ulps outside [0, π].
    signed.abs().min(std::f64::consts::PI)
}

/// An ellipse in pixel coordinates: the points c + M·u for |u| ≤ 1.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Ellipse {
    centre: DVec2,
    axes: DMat2,
    inverse: DMat2,
    /// |det M|: the ellipse's area is π times it.
    det: f64,
}

impl Ellipse {
    /// The ellipse c + M·u, |u| ≤ 1, with M's columns `axes`; `None` when M is singular or
    /// not finite (the ellipse has no area to share out).
    pub fn new(centre: DVec2, axes: DMat2) -> Option<Ellipse> {
        let det = axes.determinant();
        let finite = centre.is_finite() && axes.is_finite();
        (finite && det.abs() > f64::MIN_POSITIVE.sqrt()).then(|| Ellipse {
            centre,
            axes,
            inverse: axes.inverse(),
            det: det.abs(),
        })
    }

    /// Its area [px²]: π |det M|.
    pub fn area(&self) -> f64 {
        std::f64::consts::PI * self.det
    }

    pub fn centre(&self) -> DVec2 {
        self.centre
    }

    /// The half-widths of its axis-aligned bounding box: the largest |(M u)_x| and |(M u)_y|
    /// over the unit circle, the norms of M's rows.
    pub fn half_extent(&self) -> DVec2 {
        DVec2::new(
            self.axes.row(0).length(), // x: |(M₀₀, M₀₁)|
            self.axes.row(1).length(),
        )
    }

    /// The area [px²] of the ellipse inside the square [x, x + 1) × [y, y + 1) (pixel
    /// (x, y) of the image, whose centre is (x + ½, y + ½)).
    pub fn overlap_with_pixel(&self, x: f64, y: f64) -> f64 {
        let corners = [
            DVec2::new(x, y),
            DVec2::new(x + 1.0, y),
            DVec2::new(x + 1.0, y + 1.0),
            DVec2::new(x, y + 1.0),
        ]
        .map(|p| self.inverse * (p - self.centre));
        self.det * unit_disk_in_convex_polygon(&corners)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    /// The area of the ellipse inside the pixel by the midpoint rule on an n × n grid.
    fn numerical(e: &Ellipse, x: f64, y: f64, n: usize) -> f64 {
        let h = 1.0 / n as f64;
        let mut inside = 0usize;
        for i in 0..n {
            for j in 0..n {
                let p = DVec2::new(x + (i as f64 + 0.5) * h, y + (j as f64 + 0.5) * h);
                if (e.inverse * (p - e.centre)).length_squared() <= 1.0 {
                    inside += 1;
                }
            }
        }
        inside as f64 * h * h
    }

    fn circle(cx: f64, cy: f64, r: f64) -> Ellipse {
        Ellipse::new(DVec2::new(cx, cy), DMat2::from_diagonal(DVec2::splat(r))).unwrap()
    }

    fn check(e: &Ellipse, x: f64, y: f64) -> f64 {
        let exact = e.overlap_with_pixel(x, y);
        let n = 2000;
        let approx = numerical(e, x, y, n);
        // The midpoint rule miscounts only the cells the boundary crosses (about its length
        // in the pixel over h of them, each by less than h²), and those errors mostly
        // cancel: a few h^1.5 times the boundary's length.
        let perimeter = 2.0 * PI * e.half_extent().max_element();
        let tolerance = 3.0 * perimeter.min(4.0) / n as f64 * (1.0 / n as f64).sqrt();
        assert!(
            (exact - approx).abs() <= tolerance.max(1e-5),
            "pixel ({x}, {y}): {exact} exact vs {approx} numerical"
        );
        exact
    }

    #[test]
    fn a_disk_inside_one_pixel_is_wholly_counted() {
        let e = circle(3.4, 7.6, 0.3);
        let a = check(&e, 3.0, 7.0);
        assert!((a - PI * 0.09).abs() < 1e-14, "{a}");
        assert_eq!(e.overlap_with_pixel(4.0, 7.0), 0.0);
    }

    #[test]
    fn a_pixel_inside_the_disk_is_wholly_covered() {
        let e = circle(0.5, 0.5, 5.0);
        let a = check(&e, 1.0, 2.0);
        assert!((a - 1.0).abs() < 1e-14, "{a}");
    }

    #[test]
    fn a_disk_cut_by_a_pixel_edge_gives_each_side_its_segment() {
        // Centre 0.2 to the left of the edge x = 1: the part right of it is the circular
        // segment of height r − 0.2.
        let r = 0.4;
        let e = circle(0.8, 0.5, r);
        let right = check(&e, 1.0, 0.0);
        let h = r - 0.2;
        let segment = r * r * ((r - h) / r).acos() - (r - h) * (2.0 * r * h - h * h).sqrt();
        assert!((right - segment).abs() < 1e-13, "{right} vs {segment}");
        let left = check(&e, 0.0, 0.0);
        assert!((left + right - PI * r * r).abs() < 1e-13);
    }

    #[test]
    fn a_disk_on_a_pixel_corner_shares_itself_out_in_quarters() {
        let e = circle(2.0, 3.0, 0.45);
        let mut sum = 0.0;
        for (x, y) in [(1.0, 2.0), (2.0, 2.0), (1.0, 3.0), (2.0, 3.0)] {
            let a = check(&e, x, y);
            assert!((a - PI * 0.45 * 0.45 / 4.0).abs() < 1e-13, "{a}");
            sum += a;
        }
        assert!((sum - e.area()).abs() < 1e-13);
        // Off the corner: still the numerical integral, and still the whole disk in total.
        let e = circle(2.13, 2.71, 0.45);
        let sum: f64 = [(1.0, 2.0), (2.0, 2.0), (1.0, 3.0), (2.0, 3.0)]
            .iter()
            .map(|&(x, y)| check(&e, x, y))
            .sum();
        assert!((sum - e.area()).abs() < 1e-13);
    }

    #[test]
    fn a_tilted_ellipse_matches_the_numerical_integral_and_sums_to_its_area() {
        // Axes 2.3 and 0.9 px, turned by 0.6 rad, centred off the grid.
        let (c, s) = (0.6f64.cos(), 0.6f64.sin());
        let axes = DMat2::from_cols(DVec2::new(c, s) * 2.3, DVec2::new(-s, c) * 0.9);
        let e = Ellipse::new(DVec2::new(5.37, 4.81), axes).unwrap();
        let mut sum = 0.0;
        for y in 2..8 {
            for x in 2..9 {
                sum += check(&e, x as f64, y as f64);
            }
        }
        assert!((sum - e.area()).abs() < 1e-12, "{sum} vs {}", e.area());
    }

    #[test]
    fn a_degenerate_ellipse_is_refused() {
        assert!(Ellipse::new(DVec2::ZERO, DMat2::ZERO).is_none());
        assert!(Ellipse::new(DVec2::NAN, DMat2::IDENTITY).is_none());
    }
}
