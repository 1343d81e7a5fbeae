//! Command-line interface: argument parsing (clap), progress bars, messages, exit codes.
//! No rendering logic lives here; it calls the library's stages in order.

mod calibrate;
mod depthmap;
mod diff;
mod radiance;
mod render;
mod render_outputs;
mod sun;
mod validate;

use clap::{Parser, Subcommand};
use std::process::ExitCode;

#[derive(Parser, Debug)]
#[command(
    name = "aquatint",
    version,
    about = "Shore scenes with physically coloured water (Kaneda et al. 1991, corrected)"
)]
pub struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Render a scene file to an image: PNG (display, or the montage over the scene's photo)
    /// or EXR (linear light with G-buffer channels), chosen by the output's extension, with a
    /// JSON sidecar beside it.
    Render(render::RenderArgs),
    /// Plan-view map of the water's colour over its depth (PNG), with legend, scale bar and
    /// north arrow; optionally the depth grid as a GeoTIFF. Each gets a JSON sidecar.
    Depthmap(Box<depthmap::DepthmapArgs>),
    /// Print the water model's radiance terms for one view, per channel.
    Radiance(Box<radiance::RadianceArgs>),
    /// Check the fast models against the Monte Carlo reference over a table of cases.
    Validate(validate::ValidateArgs),
    /// Compare two images (PNG or EXR): metrics, heat map, exit code 0 pass, 1 fail, 2 error.
    Diff(Box<diff::DiffArgs>),
    /// The camera of a photo from surveyed control points: residual report and a [camera]
    /// block for the scene.
    Calibrate(Box<calibrate::CalibrateArgs>),
    /// Where the sun is for a place and a local time (NREL's SPA), and the date's sunrise
    /// and sunset.
    Sun(Box<sun::SunArgs>),
}

/// The run's memory budget: `--memory-limit SIZE` when given, else half of the machine's
/// memory (`budget::MemoryBudget::for_machine`).
pub fn memory_budget(flag: Option<&str>) -> anyhow::Result<aquatint::budget::MemoryBudget> {
    match flag {
        None => Ok(aquatint::budget::MemoryBudget::for_machine()),
        Some(text) => aquatint::budget::parse_size(text)
            .map(aquatint::budget::MemoryBudget::new)
            .map_err(|e| anyhow::anyhow!("--memory-limit {e}")),
    }
}

/// Parses the command line, runs the command, and maps failure to exit code 1 (clap itself
/// exits with 2 on a usage error; `diff` uses 1 for "the images differ" and 2 for errors).
pub fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        // diff has three outcomes (pass, fail, error), so it makes its own exit code.
        Command::Diff(args) => return diff::run(*args),
        Command::Render(args) => render::run(args),
        Command::Depthmap(args) => depthmap::run(*args),
        Command::Radiance(args) => radiance::run(*args),
        Command::Validate(args) => validate::run_command(args),
        Command::Calibrate(args) => calibrate::run(*args),
        Command::Sun(args) => sun::run(*args),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(error) => {
            eprintln!("error: {error}");
            let mut source = error.source();
            while let Some(cause) = source {
                eprintln!("  caused by: {cause}");
                source = cause.source();
            }
            ExitCode::FAILURE
        }
    }
}
