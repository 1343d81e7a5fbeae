//! Coverage masks of photo regions: polygons rasterised anti-aliased by tiny-skia
//! (`Mask::fill_path`), and mask images turned into coverage. Coverage is the share of a
//! pixel inside the region, in [0, 1]; compositing uses it as a linear-light weight.

use tiny_skia::{FillRule, Mask, PathBuilder, Transform};

/// Per-pixel coverage of a region, row-major from the top-left pixel.
#[derive(Clone, Debug, PartialEq)]
pub struct Coverage {
    pub width: u32,
    pub height: u32,
    pub values: Vec<f32>,
}

impl Coverage {
    /// Nothing covered.
    pub fn empty(width: u32, height: u32) -> Coverage {
        Coverage {
            width,
            height,
            values: vec![0.0; width as usize * height as usize],
        }
    }

    /// The union with another coverage of the same size (the larger share per pixel).
    pub fn union_with(&mut self, other: &Coverage) {
        assert_eq!((self.width, self.height), (other.width, other.height));
        for (a, b) in self.values.iter_mut().zip(&other.values) {
            *a = a.max(*b);
        }
    }

    /// Coverage from a grey or colour mask image's codes (RGB triples, 0 ..= `max_code`):
    /// the mean of the three channels over the largest code, so white is inside and black
    /// outside, and grey edges of a painted mask keep their softness.
    pub fn from_codes(width: u32, height: u32, rgb_codes: &[u16], max_code: u16) -> Coverage {
        let scale = 1.0 / (3.0 * f32::from(max_code));
        Coverage {
            width,
            height,
            values: rgb_codes
                .chunks_exact(3)
                .map(|p| (f32::from(p[0]) + f32::from(p[1]) + f32::from(p[2])) * scale)
                .collect(),
        }
    }
}

/// Anti-aliased coverage of `rings` (pixel coordinates: origin at the top-left corner of
/// the image, x right, y down, so pixel (i, j) is the square [i, i+1) × [j, j+1)), filled
/// together with the even-odd rule: a ring inside another cuts a hole. Rings need not be
/// closed; each is closed implicitly. Parts outside the image are clipped.
pub fn polygon_coverage(width: u32, height: u32, rings: &[Vec<[f64; 2]>]) -> Coverage {
    let mut builder = PathBuilder::new();
    for ring in rings.iter().filter(|r| r.len() >= 3) {
        builder.move_to(ring[0][0] as f32, ring[0][1] as f32);
        for p in &ring[1..] {
            builder.line_to(p[0] as f32, p[1] as f32);
        }
        builder.close();
    }
    let mut coverage = Coverage::empty(width, height);
    // `finish` gives None for an empty or degenerate path (no area): nothing covered.
    let (Some(path), Some(mut mask)) = (builder.finish(), Mask::new(width, height)) else {
        return coverage;
    };
    mask.fill_path(&path, FillRule::EvenOdd, true, Transform::identity());
    for (c, &m) in coverage.values.iter_mut().zip(mask.data()) {
        *c = f32::from(m) / 255.0;
    }
    coverage
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sum(c: &Coverage) -> f64 {
        c.values.iter().map(|&v| f64::from(v)).sum()
    }

    #[test]
    fn an_axis_aligned_rectangle_on_pixel_edges_covers_whole_pixels() {
        let c = polygon_coverage(
            8,
            6,
            &[vec![[2.0, 1.0], [6.0, 1.0], [6.0, 4.0], [2.0, 4.0]]],
        );
        for y in 0..6 {
            for x in 0..8 {
                let inside = (2..6).contains(&x) && (1..4).contains(&y);
                assert_eq!(
                    c.values[y * 8 + x],
                    if inside { 1.0 } else { 0.0 },
                    "({x}, {y})"
                );
            }
        }
    }

    #[test]
    fn a_triangle_covers_its_area_and_its_edges_are_partial() {
        // Right triangle with legs of 40 px: area 800 px².
        let c = polygon_coverage(64, 64, &[vec![[10.0, 10.0], [50.0, 10.0], [10.0, 50.0]]]);
        let area = sum(&c);
        assert!((area - 800.0).abs() < 8.0, "area {area}");
        // A pixel cut by the hypotenuse through its centre is about half covered.
        let edge = c.values[(29 * 64 + 30) as usize];
        assert!(edge > 0.2 && edge < 0.8, "edge {edge}");
        assert_eq!(c.values[(15 * 64 + 15) as usize], 1.0);
        assert_eq!(c.values[(55 * 64 + 55) as usize], 0.0);
    }

    #[test]
    fn a_ring_inside_another_cuts_a_hole() {
        let outer = vec![[0.0, 0.0], [20.0, 0.0], [20.0, 20.0], [0.0, 20.0]];
        let inner = vec![[5.0, 5.0], [15.0, 5.0], [15.0, 15.0], [5.0, 15.0]];
        let c = polygon_coverage(20, 20, &[outer, inner]);
        assert_eq!(sum(&c), 400.0 - 100.0);
        assert_eq!(c.values[10 * 20 + 10], 0.0);
    }

    #[test]
    fn degenerate_and_outside_polygons_cover_nothing() {
        let flat = polygon_coverage(10, 10, &[vec![[1.0, 1.0], [5.0, 5.0], [9.0, 9.0]]]);
        assert_eq!(sum(&flat), 0.0);
        let away = polygon_coverage(10, 10, &[vec![[20.0, 20.0], [30.0, 20.0], [30.0, 30.0]]]);
        assert_eq!(sum(&away), 0.0);
    }

    #[test]
    fn mask_codes_become_coverage_and_unions_take_the_larger_share() {
        let mut a = Coverage::from_codes(3, 1, &[255, 255, 255, 0, 0, 0, 51, 51, 51], 255);
        assert_eq!(a.values, vec![1.0, 0.0, 0.2]);
        let b = Coverage {
            width: 3,
            height: 1,
            values: vec![0.5, 0.5, 0.1],
        };
        a.union_with(&b);
        assert_eq!(a.values, vec![1.0, 0.5, 0.2]);
    }
}
