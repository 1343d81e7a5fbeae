//! `aquatint depthmap SCENE.toml -o map.png [--resolution-m R] [--raw depth.tif]`: the plan
//! view of the water's colour over its depth, with legend, scale bar, north arrow and
//! optional contours, and the depth grid as a float32 GeoTIFF with its world file. Each of
//! the map and the GeoTIFF gets a JSON sidecar beside it (`map.png.json`), as every output
//! of `render` does: the program, the SHA-256 of the scene and the survey files, the grid
//! and the map's settings.

use aquatint::map::{DEFAULT_LAND_RGB, MapSheet, compose_map};
use aquatint::output::geotiff::{world_file_path, write_depth_geotiff};
use aquatint::output::png::write_png;
use aquatint::output::sidecar::{Program, hash_file, sidecar_path, utc_timestamp};
use aquatint::output::write_atomically;
use aquatint::products::depthmap::{default_cell_m, default_contour_interval_m, plan_view};
use aquatint::render::{frame_lighting, load_bathymetry};
use aquatint::scene::{Scene, load_scene_with_budget};
use clap::Args;
use serde_json::json;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// Cells along the water's longer side when --resolution-m is not given.
const DEFAULT_CELLS: usize = 1600;

#[derive(Args, Debug)]
pub struct DepthmapArgs {
    /// The scene file; it needs a [bathymetry] block.
    scene: PathBuf,
    /// The map image (.png); its JSON sidecar (OUT.json appended to the name) is written
    /// beside it.
    #[arg(short, long)]
    output: PathBuf,
    /// Grid cell size [m] (default: a round size giving about 1600 cells along the water's
    /// longer side).
    #[arg(long, value_name = "R")]
    resolution_m: Option<f64>,
    /// Also write the interpolated depth grid here as a float32 GeoTIFF (metres, positive
    /// down, NaN on land), with a world file (.tfw) and a JSON sidecar beside it.
    #[arg(long, value_name = "DEPTH.tif")]
    raw: Option<PathBuf>,
    /// Depth contours every this many metres (0: none; default: a round interval giving
    /// about ten contours).
    #[arg(long, value_name = "M")]
    contours_m: Option<f64>,
    /// Title printed above the map (default: the scene file's name).
    #[arg(long)]
    title: Option<String>,
    /// Exposure of the plan view (overrides the scene's [output] exposure_ev100): water seen
    /// straight down is darker than the view across it.
    #[arg(long, value_name = "EV")]
    exposure_ev100: Option<f64>,
    /// No summary on stderr.
    #[arg(long)]
    quiet: bool,
    /// Memory the run may use (e.g. 4GiB; default half of the machine's memory).
    #[arg(long, value_name = "SIZE")]
    memory_limit: Option<String>,
}

pub fn run(args: DepthmapArgs) -> anyhow::Result<()> {
    let start = Instant::now();
    let extension = args
        .output
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    anyhow::ensure!(
        extension.as_deref() == Some("png"),
        "-o {}: the map is written as a PNG; name it .png",
        args.output.display()
    );
    if let Some(raw) = &args.raw {
        let ext = raw
            .extension()
            .and_then(|e| e.to_str())
            .map(str::to_ascii_lowercase);
        anyhow::ensure!(
            matches!(ext.as_deref(), Some("tif" | "tiff")),
            "--raw {}: the depth grid is written as a GeoTIFF; name it .tif",
            raw.display()
        );
    }
    let budget = crate::cli::memory_budget(args.memory_limit.as_deref())?;
    let scene = load_scene_with_budget(&args.scene, &budget)?;
    let Some(spec) = &scene.bathymetry else {
        anyhow::bail!(
            "{}: depthmap needs measured depth: add a [bathymetry] block (docs/scene-format.md)",
            scene.source.display()
        );
    };
    let tin = load_bathymetry(spec, &budget)?;
    if !args.quiet {
        eprintln!("bathymetry: {}", tin.report);
    }
    let cell_m = args
        .resolution_m
        .unwrap_or_else(|| default_cell_m(&tin, DEFAULT_CELLS));
    let lighting = frame_lighting(&scene)?;
    let exposure = args.exposure_ev100.unwrap_or(scene.output.exposure_ev100);
    anyhow::ensure!(
        exposure.is_finite(),
        "--exposure-ev100 {exposure}: must be a finite number"
    );
    let plan = plan_view(
        &tin,
        &lighting,
        cell_m,
        exposure,
        scene.output.tone_map,
        &budget,
    )
    .map_err(|e| anyhow::anyhow!("{}: {e}", scene.source.display()))?;
    let contour_interval_m = match args.contours_m {
        Some(0.0) => None,
        Some(m) => Some(m),
        None => Some(default_contour_interval_m(plan.deepest_m)),
    };
    let title = args.title.clone().or_else(|| {
        scene
            .source
            .file_stem()
            .map(|s| format!("{}: water colour over depth", s.to_string_lossy()))
    });
    let sheet = MapSheet {
        plan_rgb: plan.plan_rgb,
        grid: plan.grid,
        land_rgb: DEFAULT_LAND_RGB,
        legend: plan.legend,
        contour_interval_m,
        title,
    };
    let map =
        compose_map(&sheet).map_err(|e| anyhow::anyhow!("{}: {e}", scene.source.display()))?;
    write_png(&args.output, &map.to_display_image())?;
    if let Some(raw) = &args.raw
        && let Err(error) = write_depth_geotiff(raw, &sheet.grid)
    {
        // The map without the grid asked for beside it is a run half done.
        let _ = std::fs::remove_file(&args.output);
        return Err(error.into());
    }
    let settings = json!({
        "cell_m": cell_m,
        "grid_cells": [sheet.grid.width, sheet.grid.height],
        "north_west_m": [sheet.grid.north_west_m.x, sheet.grid.north_west_m.y],
        "map_px": [map.width, map.height],
        "deepest_m": plan.deepest_m,
        "contour_interval_m": contour_interval_m,
        "exposure_ev100": exposure,
        "tone_map": format!("{:?}", scene.output.tone_map).to_lowercase(),
        "title": sheet.title,
    });
    let mut outputs = vec![&args.output];
    outputs.extend(&args.raw);
    for output in &outputs {
        if let Err(error) = write_sidecar(output, &outputs, &scene, &settings) {
            // Outputs without their sidecars are half made: remove them and what was written.
            for written in &outputs {
                let _ = std::fs::remove_file(written);
                let _ = std::fs::remove_file(sidecar_path(written));
            }
            return Err(error);
        }
    }
    if !args.quiet {
        eprintln!(
            "wrote {}: {}×{} map of a {}×{} grid at {} m, depth 0–{:.1} m, {:.2} s",
            args.output.display(),
            map.width,
            map.height,
            sheet.grid.width,
            sheet.grid.height,
            cell_m,
            plan.deepest_m,
            start.elapsed().as_secs_f64()
        );
        if let Some(raw) = &args.raw {
            eprintln!(
                "wrote {} and {}",
                raw.display(),
                world_file_path(raw).display()
            );
        }
    }
    Ok(())
}

/// Writes the sidecar of `output` (one of `outputs`, the files this run wrote), atomically.
fn write_sidecar(
    output: &Path,
    outputs: &[&PathBuf],
    scene: &Scene,
    settings: &serde_json::Value,
) -> anyhow::Result<()> {
    // Only the survey files shape a depth map; the scene's meshes and photo do not.
    let mut inputs = Vec::new();
    for file in scene.input_files() {
        if file.field.starts_with("bathymetry.") {
            inputs.push(hash_file(&file.field, &file.path)?);
        }
    }
    let name = |p: &Path| {
        p.file_name()
            .map(|f| f.to_string_lossy().into_owned())
            .unwrap_or_default()
    };
    let mut written: Vec<String> = outputs.iter().map(|p| name(p)).collect();
    if let Some(raw) = outputs.get(1) {
        written.push(name(&world_file_path(raw)));
    }
    let sidecar = json!({
        "program": Program::this(),
        "created_utc": utc_timestamp(std::time::SystemTime::now()),
        "output": name(output),
        "command": "depthmap",
        "outputs": written,
        "scene": hash_file("scene", &scene.source)?,
        "inputs": inputs,
        "settings": settings,
    });
    let text = serde_json::to_string_pretty(&sidecar)?;
    write_atomically(&sidecar_path(output), |w| {
        use std::io::Write;
        w.write_all(text.as_bytes())
            .and_then(|_| w.write_all(b"\n"))
            .map_err(|e| e.to_string())
    })?;
    Ok(())
}
