//! The direct linear transform: the 3×4 projection matrix P with x ≃ P X from six or more
//! point pairs (Hartley & Zisserman §7.1, Algorithm 7.1, normalised). Each pair gives two
//! rows of A p = 0,
//!
//! ```text
//! [ X̃ᵀ   0ᵀ  −u X̃ᵀ ]
//! [ 0ᵀ   X̃ᵀ  −v X̃ᵀ ] p = 0,
//! ```
//!
//! p the 12 entries of P̃ row by row; the solution is the unit eigenvector of AᵀA with the
//! smallest eigenvalue (A is 2n × 12, tall for n ≥ 6), and P = T⁻¹ P̃ U undoes the
//! normalisation.

use super::linalg::{Square, symmetric_eigen};
use super::normalise::{image_normaliser, space_normaliser};
use glam::{DMat3, DVec2, DVec3, DVec4};

/// A 3×4 projection matrix, as three rows.
pub type Projection = [DVec4; 3];

/// The DLT's P from ≥ 6 pairs of (centred) site points and pixels; `None` if the system has
/// no well-defined null vector (the two smallest eigenvalues equal, a degenerate layout).
pub fn dlt(site: &[DVec3], pixels: &[DVec2]) -> Option<Projection> {
    let t = image_normaliser(pixels);
    let u = space_normaliser(site);
    let rows: Vec<[f64; 12]> = site
        .iter()
        .zip(pixels)
        .flat_map(|(x, p)| {
            let xt = u * x.extend(1.0);
            let pt = t * p.extend(1.0);
            let (pu, pv) = (pt.x / pt.z, pt.y / pt.z);
            let x = xt.to_array();
            let mut r1 = [0.0; 12];
            let mut r2 = [0.0; 12];
            for k in 0..4 {
                r1[k] = x[k];
                r1[8 + k] = -pu * x[k];
                r2[4 + k] = x[k];
                r2[8 + k] = -pv * x[k];
            }
            [r1, r2]
        })
        .collect();
    let (values, vectors) = symmetric_eigen(&Square::gram(12, rows.iter().map(|r| r.as_slice())));
    // A unique null direction: the second-smallest eigenvalue clearly above the smallest.
    let separated = values[1] > 1e-10 * values[11].max(1e-300);
    if !separated {
        return None;
    }
    let p = &vectors[0];
    let normalised =
        [0, 1, 2].map(|r| DVec4::new(p[4 * r], p[4 * r + 1], p[4 * r + 2], p[4 * r + 3]));
    // P = T⁻¹ P̃ U: rows of T⁻¹ P̃ first, then each row times U.
    let t_inv = t.inverse();
    let rows_times_u = |row: DVec4| u.transpose() * row;
    let mut out = [DVec4::ZERO; 3];
    for (i, o) in out.iter_mut().enumerate() {
        let coefficients = t_inv.row(i);
        let combined = normalised[0] * coefficients.x
            + normalised[1] * coefficients.y
            + normalised[2] * coefficients.z;
        *o = rows_times_u(combined);
    }
    Some(out)
}

/// P's left 3×3 block M (P = [M | p₄]).
pub fn left_block(p: &Projection) -> DMat3 {
    DMat3::from_cols(p[0].truncate(), p[1].truncate(), p[2].truncate()).transpose()
}
