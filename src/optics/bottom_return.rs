//! ρ(X, τ′): the fraction of a Lambertian bottom's upward flux that the water above it and
//! the underside of the surface return to it, for the calibrated water of the
//! multiple-scattering correction (BZ(0.87, 0.45), n = 1.333). A bottom of albedo R_b then
//! receives 1/(1 − R_b ρ) times the light QSS sends it. This is exact in a plane-parallel slab
//! for any albedo — every re-emission is Lambertian and uniform again — so, with ρ measured,
//! the correction's bottom ratio k_bottom (calibrated at one albedo) holds for all albedos.
//!
//! QSS alone knows only the surface's share, `bottom::surface_return_fraction` (no scattering:
//! ∫ 2μ R_wa(μ) e^{−2τ′/μ} dμ); in turbid water the column's own backscatter returns more
//! (at τ′ = 1.2: ρ ≈ 0.36 for X = 0.4 and 0.12 for X = 0.1, against 0.005 from the surface
//! alone). The table is Monte Carlo (`reference::bottom_return_fraction`, 2·10⁶ packets per
//! node, σ ≤ 3.3·10⁻⁴), made by
//! `cargo run --release -p aquatint-tools --bin make_bottom_return`.

use super::multiple_scattering::{DEPTH_NODES, X_NODES, locate, node_of_depth};
use std::sync::OnceLock;

const DATA: &str = include_str!("data/bottom_return.csv");

/// ρ on the (X, s) nodes, row-major (X outer).
#[derive(Debug)]
struct BottomReturnTable {
    rho: Vec<f64>,
}

fn parse(text: &str) -> Result<BottomReturnTable, String> {
    let mut rho = vec![f64::NAN; X_NODES.len() * DEPTH_NODES.len()];
    for (number, line) in text.lines().enumerate() {
        if line.starts_with('#') || line.starts_with("x,") || line.trim().is_empty() {
            continue;
        }
        let values: Vec<f64> = line
            .split(',')
            .map(|v| v.trim().parse::<f64>())
            .collect::<Result<_, _>>()
            .map_err(|e| format!("line {}: {e}", number + 1))?;
        let [x, s, r, _] = values[..] else {
            return Err(format!("line {}: expected x,s,rho,rho_se", number + 1));
        };
        let i = X_NODES.iter().position(|&n| n == x);
        let j = DEPTH_NODES.iter().position(|&n| n == s);
        let (Some(i), Some(j)) = (i, j) else {
            return Err(format!(
                "line {}: ({x}, {s}) is not a table node",
                number + 1
            ));
        };
        if !(0.0..1.0).contains(&r) {
            return Err(format!(
                "line {}: rho {r} is not a fraction below 1",
                number + 1
            ));
        }
        rho[i * DEPTH_NODES.len() + j] = r;
    }
    if let Some(missing) = rho.iter().position(|v| v.is_nan()) {
        return Err(format!("the table misses node {missing}"));
    }
    Ok(BottomReturnTable { rho })
}

fn shipped() -> &'static BottomReturnTable {
    static TABLE: OnceLock<BottomReturnTable> = OnceLock::new();
    TABLE.get_or_init(|| parse(DATA).expect("the shipped bottom-return table parses"))
}

/// ρ at QSS albedo `x` and optical depth τ′ = (a + b_b) z_d (bilinear in ln X and s; clamped
/// to the table).
pub fn bottom_return_fraction(x: f64, tau: f64) -> f64 {
    static LOG_X_NODES: OnceLock<[f64; X_NODES.len()]> = OnceLock::new();
    let log_nodes = LOG_X_NODES.get_or_init(|| std::array::from_fn(|i| X_NODES[i].ln()));
    let (i, fx) = locate(log_nodes, x.max(1e-12).ln());
    let (j, fs) = locate(DEPTH_NODES, node_of_depth(tau));
    let rho = &shipped().rho;
    let at = |i: usize, j: usize| rho[i * DEPTH_NODES.len() + j];
    (1.0 - fx) * ((1.0 - fs) * at(i, j) + fs * at(i, j + 1))
        + fx * ((1.0 - fs) * at(i + 1, j) + fs * at(i + 1, j + 1))
}

/// 1/(1 − R_b ρ(X, τ′)): how much the bottom's light grows by its interreflection with the
/// water column and the surface.
pub fn bottom_interreflection(albedo: f64, x: f64, tau: f64) -> f64 {
    1.0 / (1.0 - albedo * bottom_return_fraction(x, tau))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::optics::bottom::surface_return_fraction;

    #[test]
    fn the_shipped_table_parses_and_is_physical() {
        let t = parse(DATA).unwrap();
        assert!(t.rho.iter().all(|&r| (0.0..0.5).contains(&r)));
    }

    #[test]
    fn in_nearly_clear_water_it_is_the_surface_closed_form() {
        // X = 0.0003: the column returns almost nothing; the Monte Carlo table must agree with
        // ∫ 2μ R_wa(μ) e^{−2τ′/μ} dμ (the scattering adds X-sized amounts).
        for s in [0.0, 0.1, 0.25, 0.4] {
            let tau = s / (1.0 - s);
            let table = bottom_return_fraction(0.0003, tau);
            let exact = surface_return_fraction(1.333, tau);
            assert!(
                (table - exact).abs() < 2e-3,
                "s {s}: table {table} against {exact}"
            );
        }
    }

    #[test]
    fn turbid_water_returns_more_and_the_factor_is_one_for_a_black_bottom() {
        assert!(bottom_return_fraction(0.1, 1.0) > surface_return_fraction(1.333, 1.0) + 0.05);
        assert!(bottom_return_fraction(0.3, 1.0) > bottom_return_fraction(0.1, 1.0));
        assert_eq!(bottom_interreflection(0.0, 0.2, 1.0), 1.0);
        assert!(bottom_interreflection(0.9, 0.4, 5.0) < 1.5);
    }

    #[test]
    fn damaged_tables_are_refused() {
        assert!(parse("0.1,0.1,0.2").is_err());
        assert!(parse("0.123,0.1,0.2,0.0").is_err());
        assert!(parse("0.1,0.1,1.5,0.0").is_err());
        assert!(parse("0.1,0.1,0.2,0.0").unwrap_err().contains("misses"));
    }
}
