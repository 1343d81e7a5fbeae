//! `aquatint validate`: the fast models against the Monte Carlo reference.

use aquatint::reference::validation::{Row, cases, run};
use clap::Args;
use serde_json::json;

#[derive(Args, Debug)]
pub struct ValidateArgs {
    /// A subset of the table with fewer photons, sized for CI.
    #[arg(long)]
    quick: bool,
    /// Photons per case for the Monte Carlo reference (default 1e6, or 1e5 with --quick).
    #[arg(long)]
    photons: Option<u64>,
    /// Random seed of the reference.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Print JSON instead of a table.
    #[arg(long)]
    json: bool,
}

pub fn run_command(args: ValidateArgs) -> anyhow::Result<()> {
    let table = cases(args.quick);
    let photons = args
        .photons
        .unwrap_or(if args.quick { 100_000 } else { 1_000_000 });
    anyhow::ensure!(photons >= 1_000, "--photons {photons}: at least 1000");
    let rows = run(&table, photons, args.seed)?;
    let failures: Vec<String> = rows
        .iter()
        .flat_map(|r| {
            r.models.iter().filter(|m| !m.passed).map(move |m| {
                format!(
                    "{} {}: {:+.1} % (bound {:.0} %)",
                    m.model,
                    r.case.name,
                    100.0 * m.relative_error,
                    100.0 * m.bound.unwrap_or(0.0)
                )
            })
        })
        .collect();
    if args.json {
        println!(
            "{}",
            serde_json::to_string_pretty(&to_json(&rows, photons, args.seed, args.quick))?
        );
    } else {
        print_table(&rows);
    }
    if failures.is_empty() {
        if !args.json {
            println!("all {} cases within their bounds", rows.len());
        }
        Ok(())
    } else {
        anyhow::bail!(
            "{} model results exceed their bounds:\n  {}",
            failures.len(),
            failures.join("\n  ")
        )
    }
}

fn print_table(rows: &[Row]) {
    let names: Vec<&str> = rows
        .first()
        .map(|r| r.models.iter().map(|m| m.model).collect())
        .unwrap_or_default();
    print!("{:<44} {:>7} {:>11} {:>7}", "case", "X", "MC r_rs", "±σ %");
    for n in &names {
        print!(" {:>18}", format!("{n} err %"));
    }
    println!();
    for r in rows {
        print!(
            "{:<44} {:>7.4} {:>11.4e} {:>7.2}",
            r.case.name,
            r.case.backscatter_albedo(),
            r.reference,
            100.0 * r.reference_std_error / r.reference
        );
        for m in &r.models {
            let flag = if m.passed { " " } else { "!" };
            print!(" {:>17.2}{flag}", 100.0 * m.relative_error);
        }
        println!();
    }
    let mean_time = |i: usize| {
        rows.iter().map(|r| r.models[i].nanoseconds).sum::<f64>() / rows.len().max(1) as f64
    };
    for (i, n) in names.iter().enumerate() {
        let worst = rows
            .iter()
            .map(|r| r.models[i].relative_error.abs())
            .fold(0.0, f64::max);
        println!(
            "{n}: worst |error| {:.1} %, {:.0} ns per evaluation (mean)",
            100.0 * worst,
            mean_time(i)
        );
    }
    let mc_seconds: f64 = rows.iter().map(|r| r.reference_seconds).sum();
    println!("Monte Carlo: {:.1} s for {} cases", mc_seconds, rows.len());
}

fn to_json(rows: &[Row], photons: u64, seed: u64, quick: bool) -> serde_json::Value {
    json!({
        "inputs": {"photons_per_case": photons, "seed": seed, "quick": quick},
        "units": {"r_rs": "sr^-1, r_rs(0-) = L_u(0-)/E_d(0-) of the transmitted beam", "relative_error": "model/MC - 1", "nanoseconds": "wall time per evaluation"},
        "cases": rows.iter().map(|r| json!({
            "name": r.case.name,
            "group": r.case.group,
            "absorption_per_m": r.case.absorption_per_m,
            "scattering_per_m": r.case.scattering_per_m,
            "backscatter_albedo_x": r.case.backscatter_albedo(),
            "depth_m": if r.case.depth_m.is_finite() { json!(r.case.depth_m) } else { json!("inf") },
            "bottom_albedo": r.case.bottom_albedo,
            "sun_zenith_deg": r.case.sun_zenith_deg,
            "view_zenith_deg": r.case.view_zenith_deg,
            "reference": {"r_rs": r.reference, "standard_error": r.reference_std_error, "photons": r.reference_photons, "seconds": r.reference_seconds},
            "models": r.models.iter().map(|m| json!({
                "model": m.model, "r_rs": m.value, "relative_error": m.relative_error,
                "bound": m.bound, "passed": m.passed, "nanoseconds": m.nanoseconds,
            })).collect::<Vec<_>>(),
        })).collect::<Vec<_>>(),
    })
}
