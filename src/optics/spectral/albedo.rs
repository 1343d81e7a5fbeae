//! RGB albedo → reflectance spectrum, for a spectral render of the bottom and the shore.
//!
//! Method (ours, stated as such): a smooth three-function basis, a partition of unity
//! B_R + B_G + B_B = 1 with logistic edges at 490 nm and 590 nm, 5 nm wide (10–90 % over
//! 22 nm: natural reflectances change over 30–50 nm). The spectrum ρ(λ) = Σ_j β_j B_j(λ) has
//! weights β solved from the 3 × 3 linear system "ρ lit by D65 gives the albedo":
//! RGB_k(ρ·S_D65) / RGB_k(S_D65) = albedo_k. Being linear, the round trip is exact (to
//! rounding) whenever no weight has to be clamped; grey maps to a flat spectrum exactly
//! (β = albedo, since the basis sums to one). The basis edges were chosen so that the system
//! is nearly diagonal (condition number 1.07) and every albedo in [0, 1]³ gets β in [0, 1]³,
//! hence 0 ≤ ρ ≤ 1 at every wavelength: a physical reflectance. (Edges at 500/600 nm or 10 nm
//! widths leave 20–30 % of the RGB cube needing β outside [0, 1].)
//!
//! Under another illuminant the spectrum is not exactly the albedo (that is metamerism, and
//! the point of rendering spectrally); the test `other_daylights_stay_close` bounds it:
//! ≤ 0.02 absolute for natural albedos over 4000–25000 K.
//!
//! The solve itself is done per band set in `SpectralBands::reflectance_from_rgb`, against
//! the bands' own conversion, so it is exact for what the renderer computes.

/// Edge between the blue and green basis functions [nm].
pub const BLUE_GREEN_EDGE_NM: f64 = 490.0;
/// Edge between the green and red basis functions [nm].
pub const GREEN_RED_EDGE_NM: f64 = 590.0;
/// Logistic scale of both edges [nm].
pub const EDGE_WIDTH_NM: f64 = 5.0;

fn logistic(x: f64) -> f64 {
    // 1/(1 + e^{−x}) without overflow for large |x|.
    if x >= 0.0 {
        1.0 / (1.0 + (-x).exp())
    } else {
        let e = x.exp();
        e / (1.0 + e)
    }
}

/// The basis [B_R, B_G, B_B] at `wavelength_nm`: non-negative and summing to 1.
pub fn albedo_basis(wavelength_nm: f64) -> [f64; 3] {
    let above_bg = logistic((wavelength_nm - BLUE_GREEN_EDGE_NM) / EDGE_WIDTH_NM);
    let above_gr = logistic((wavelength_nm - GREEN_RED_EDGE_NM) / EDGE_WIDTH_NM);
    [above_gr, (above_bg - above_gr).max(0.0), 1.0 - above_bg]
}

/// Solves the 3 × 3 system a β = r (Cramer's rule; `a` is well conditioned here). `None` if
/// singular.
pub(crate) fn solve3(a: [[f64; 3]; 3], r: [f64; 3]) -> Option<[f64; 3]> {
    let det = |m: [[f64; 3]; 3]| {
        m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1])
            - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
            + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0])
    };
    let d = det(a);
    if d.abs() < 1e-12 || !d.is_finite() {
        return None;
    }
    let mut out = [0.0; 3];
    for (j, o) in out.iter_mut().enumerate() {
        let mut m = a;
        for i in 0..3 {
            m[i][j] = r[i];
        }
        *o = det(m) / d;
    }
    Some(out)
}

#[cfg(test)]
mod tests {
    use super::super::colour::spectrum_to_rgb;
    use super::super::daylight::{d65_spd, daylight_spd};
    use super::*;
    use crate::radiometry::Rgb;

    /// RGB_k(ρ S) / RGB_k(S) over 400–700 nm with the fine (continuous) integral.
    fn seen_under(s: impl Fn(f64) -> f64 + Copy, rho: impl Fn(f64) -> f64) -> Rgb {
        let white = spectrum_to_rgb(400.0, 700.0, s);
        spectrum_to_rgb(400.0, 700.0, |l| rho(l) * s(l)).zip(white, |a, b| a / b)
    }

    /// The system matrix of the continuous operator under D65: column j = RGB of B_j.
    fn system() -> [[f64; 3]; 3] {
        let cols: Vec<Rgb> = (0..3)
            .map(|j| seen_under(d65_spd, |l| albedo_basis(l)[j]))
            .collect();
        [0, 1, 2].map(|k| [cols[0].0[k], cols[1].0[k], cols[2].0[k]])
    }

    fn max_difference(a: Rgb, b: [f64; 3]) -> f64 {
        a.zip(Rgb(b), |x, y| (x - y).abs())
            .0
            .into_iter()
            .fold(0.0, f64::max)
    }

    fn spectrum(beta: [f64; 3]) -> impl Fn(f64) -> f64 {
        move |l| {
            let b = albedo_basis(l);
            beta[0] * b[0] + beta[1] * b[1] + beta[2] * b[2]
        }
    }

    /// A few bottom and shore albedos, and corners of the RGB cube.
    const ALBEDOS: [[f64; 3]; 9] = [
        [0.35, 0.30, 0.20], // sand
        [0.05, 0.10, 0.03], // vegetation
        [0.20, 0.20, 0.20], // grey
        [0.60, 0.50, 0.30], // light sand
        [0.10, 0.12, 0.15], // rock
        [1.0, 0.0, 0.0],
        [0.0, 1.0, 0.0],
        [0.0, 0.0, 1.0],
        [1.0, 1.0, 1.0],
    ];

    #[test]
    fn the_basis_is_a_smooth_partition_of_unity() {
        for i in 0..=3000 {
            let l = 400.0 + 0.1 * i as f64;
            let b = albedo_basis(l);
            assert!(b.iter().all(|&v| (0.0..=1.0).contains(&v)));
            assert!((b.iter().sum::<f64>() - 1.0).abs() < 1e-12);
        }
        assert!(albedo_basis(400.0)[2] > 0.999 && albedo_basis(540.0)[1] > 0.99);
        assert!(albedo_basis(700.0)[0] > 0.999);
    }

    #[test]
    fn the_system_is_nearly_diagonal_and_every_unit_cube_albedo_is_physical() {
        let a = system();
        for (k, row) in a.iter().enumerate() {
            assert!(
                (row.iter().sum::<f64>() - 1.0).abs() < 1e-9,
                "rows sum to one"
            );
            assert!(row[k] > 0.95, "{a:?}");
        }
        // A grid over [0, 1]³: β in [0, 1]³ (so 0 ≤ ρ ≤ 1) and the round trip exact.
        let mut worst: f64 = 0.0;
        for i in 0..=4 {
            for j in 0..=4 {
                for k in 0..=4 {
                    let albedo = [i as f64 / 4.0, j as f64 / 4.0, k as f64 / 4.0];
                    let beta = solve3(a, albedo).unwrap();
                    assert!(
                        beta.iter().all(|&b| (-1e-9..=1.0 + 1e-9).contains(&b)),
                        "{beta:?}"
                    );
                    let back = seen_under(d65_spd, spectrum(beta));
                    worst = worst.max(max_difference(back, albedo));
                }
            }
        }
        assert!(worst < 1e-12, "{worst}");
    }

    #[test]
    fn other_daylights_stay_close() {
        // The spectrum solved under D65, seen under daylight of another CCT relative to that
        // daylight's white: the metameric shift, computed ≤ 0.020 absolute (≤ 4 %) for the
        // natural albedos over 4000–25000 K, 0 for grey; the pure primaries shift by up to
        // 0.19 (at 25000 K).
        let a = system();
        let mut worst: f64 = 0.0;
        for albedo in &ALBEDOS[..5] {
            let albedo = *albedo;
            let beta = solve3(a, albedo).unwrap();
            for t in [4000.0, 5000.0, 10000.0, 25000.0] {
                let back = seen_under(|l| daylight_spd(t, l), spectrum(beta));
                worst = worst.max(max_difference(back, albedo));
            }
        }
        assert!(worst < 0.025, "{worst}");
    }

    #[test]
    fn solve3_solves_and_refuses_singular_systems() {
        let a = [[2.0, 1.0, 0.0], [1.0, 3.0, 1.0], [0.0, 1.0, 4.0]];
        let x = solve3(a, [3.0, 5.0, 5.0]).unwrap();
        for (got, want) in x.iter().zip([1.0, 1.0, 1.0]) {
            assert!((got - want).abs() < 1e-12);
        }
        assert!(
            solve3(
                [[1.0, 2.0, 3.0], [2.0, 4.0, 6.0], [0.0, 0.0, 1.0]],
                [1.0; 3]
            )
            .is_none()
        );
    }
}
