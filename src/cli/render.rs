//! `aquatint render SCENE.toml -o OUT.png`.

use super::render_outputs::{
    FrameFormat, PhotoFrame, read_scene_photo, render_and_write_frame, write_page,
};
use aquatint::optics::model::WaterModel;
use aquatint::optics::sky_light::SkyLightMethod;
use aquatint::products::layers::LayersFilm;
use aquatint::products::montage::without_proposed;
use aquatint::render::film::HdrFilm;
use aquatint::render::frame::Tiling;
use aquatint::render::{
    PreparedScene, RenderOptions, RenderSettings, prepare_with_budget, water_census,
};
use aquatint::scene::{WaterMode, load_scene_with_budget};
use aquatint::waves::near_field::{COST_MODEL, NearFieldPlan};
use clap::Args;
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::io::IsTerminal;
use std::path::PathBuf;
use std::time::Instant;

#[derive(Args, Debug)]
pub struct RenderArgs {
    /// The scene file (TOML; see docs/scene-format.md).
    scene: PathBuf,
    /// Where to write the image: `.png` (sRGB, exposed and tone mapped; the montage over the
    /// photo when the scene has a [photo]) or `.exr` (linear light in cd m⁻², before
    /// exposure and tone mapping, with depth, normal and water channels). A JSON sidecar
    /// (OUT.json appended to the name) is written beside it.
    #[arg(short, long)]
    output: PathBuf,
    /// Also write a before/after page (HTML, no network) showing the photo and the montage
    /// with a slider; needs a scene with [photo], a PNG output and a single frame.
    #[arg(long, value_name = "PAGE.html")]
    html: Option<PathBuf>,
    /// Image width in pixels (overrides [output] width).
    #[arg(long)]
    width: Option<u32>,
    /// Image height in pixels (overrides [output] height).
    #[arg(long)]
    height: Option<u32>,
    /// Samples per pixel (overrides [output] samples_per_pixel).
    #[arg(long)]
    samples: Option<u32>,
    /// Worker threads (default: all cores). The image does not depend on it.
    #[arg(long)]
    threads: Option<usize>,
    /// Memory the run may use (e.g. 8GiB, 512M; default half of the machine's memory). Every
    /// input and the frame's buffers are charged before they are allocated; what would exceed
    /// it is refused with an error naming it.
    #[arg(long, value_name = "SIZE")]
    memory_limit: Option<String>,
    /// No progress bar, no summary, no warnings.
    #[arg(long)]
    quiet: bool,
    /// Report which terms of the model were skipped for this scene, and why.
    #[arg(long)]
    explain: bool,
    /// Bits per channel of a PNG output: 8, or 16 for finer steps (golden images, print).
    /// Default 8, or the photo's depth for a montage.
    #[arg(long, value_enum)]
    bits: Option<PngBits>,
    /// Water model, overriding the scene's [water] model: qss-ms, qss or paper.
    #[arg(long, value_name = "MODEL")]
    water_model: Option<WaterModel>,
    /// Sky light inside the water, overriding the scene's [water] sky_light.
    #[arg(long, value_enum, value_name = "METHOD")]
    sky_light: Option<SkyLight>,
    /// The waves' clock [s] (of frame 0 with --frames).
    #[arg(long, value_name = "SECONDS", default_value_t = 0.0)]
    time: f64,
    /// Render a sequence: frames START to END, both included, frame n at time
    /// --time + n/--fps. The output name's run of '#' becomes the zero-padded frame number
    /// (bay-####.png); without one, _NNNN goes before the extension.
    #[arg(long, value_name = "START..END")]
    frames: Option<String>,
    /// Frames per second of a sequence.
    #[arg(long, value_name = "F", default_value_t = 25.0)]
    fps: f64,
    /// Whether the near field's long waves may be baked into a β2-spline height grid per
    /// frame (auto: where that saves work; docs/waves.md §7), or always summed (off).
    #[arg(long, value_enum, value_name = "MODE", default_value = "auto")]
    wave_grid: WaveGrid,
    /// How wavy water reflects the sky: through the glint lobe of the slopes the pixel does
    /// not resolve, as the sun is (lobe), or along the mirror direction of each sample's
    /// bumped normal (mirror: brighter far water, up to 4.6 × too bright at grazing views;
    /// docs/waves.md §6).
    #[arg(long, value_enum, value_name = "MODE", default_value = "lobe")]
    sky_reflection: SkyReflection,
    /// Rows per tile of the frame (rounded up to a multiple of 16; default: about 128 k
    /// pixels a tile). The frame is rendered tile by tile, so memory grows with the tile, not
    /// the image; the image does not depend on it.
    #[arg(long, value_name = "ROWS")]
    tile_rows: Option<u32>,
}

/// What a product keeps of the whole frame (the rest is rendered tile by tile).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum FilmKeeps {
    Nothing,
    Layers,
    Warped,
}

/// An EXR's frame: the layers' film (68 B), the layers made of it (76 B), and the EXR
/// encoder's planes of the nine channels (36 B), rounded up.
const EXR_BYTES_PER_PIXEL: u64 = 192;
const _: () = assert!(LayersFilm::BYTES_PER_PIXEL + 76 + 36 <= EXR_BYTES_PER_PIXEL);
/// A lens with distortion: the undistorted cover's radiance and the warped image's (12 B
/// each), with its display codes (up to 6 B), rounded up; counted on both images.
const WARPED_BYTES_PER_PIXEL: u64 = 24;
const _: () = assert!(HdrFilm::BYTES_PER_PIXEL + 6 <= WARPED_BYTES_PER_PIXEL);

#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
enum SkyReflection {
    Mirror,
    Lobe,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
enum WaveGrid {
    Auto,
    Off,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
enum PngBits {
    #[value(name = "8")]
    Eight,
    #[value(name = "16")]
    Sixteen,
}

/// `--sky-light` values, as in the scene file.
#[derive(Clone, Copy, Debug, clap::ValueEnum)]
enum SkyLight {
    Table,
    EffectiveSun,
}

pub fn run(args: RenderArgs) -> anyhow::Result<()> {
    let start = Instant::now();
    let format = output_format(&args.output)?;
    if matches!(format, OutputFormat::Exr) && args.bits == Some(PngBits::Sixteen) {
        anyhow::bail!(
            "--bits 16 is for PNG output; {} is an EXR, which is always 32-bit float",
            args.output.display()
        );
    }
    let budget = crate::cli::memory_budget(args.memory_limit.as_deref())?;
    let mut scene = load_scene_with_budget(&args.scene, &budget)?;
    if let Some(model) = args.water_model {
        scene.water.model = model;
    }
    if let Some(method) = args.sky_light {
        scene.water.sky_light = match method {
            SkyLight::Table => SkyLightMethod::Table,
            SkyLight::EffectiveSun => SkyLightMethod::EffectiveSun,
        };
    }
    let mut settings = RenderSettings::from_scene(&scene);
    if let Some(w) = args.width {
        settings.width = check_side("--width", w)?;
    }
    if let Some(h) = args.height {
        settings.height = check_side("--height", h)?;
    }
    // A montage is rendered at the photo's size.
    let photo = read_scene_photo(&scene, args.width, args.height, &budget)?;
    if let Some(p) = &photo {
        (settings.width, settings.height) = (p.photo.width, p.photo.height);
    }
    if args.html.is_some() {
        anyhow::ensure!(
            photo.is_some() && matches!(format, OutputFormat::Png) && args.frames.is_none(),
            "--html needs a scene with [photo], a .png output and a single frame"
        );
    }
    if let Some(s) = args.samples {
        anyhow::ensure!(
            (1..=1024).contains(&s),
            "--samples {s}: must lie in [1, 1024]"
        );
        settings.samples_per_pixel = s;
    }
    // The waves' phases k·x − ωt are reduced in f64: beyond 10⁹ s they would lose the
    // precision a normal needs.
    const MAX_TIME_S: f64 = 1e9;
    anyhow::ensure!(
        args.time.is_finite() && args.time.abs() <= MAX_TIME_S,
        "--time {}: must be a number of seconds within ±{MAX_TIME_S:e}",
        args.time
    );
    settings.time_s = args.time;
    let frames = match &args.frames {
        None => None,
        Some(range) => {
            anyhow::ensure!(
                args.fps.is_finite() && args.fps > 0.0,
                "--fps {}: must be a number > 0",
                args.fps
            );
            let (first, last) = parse_frames(range)?;
            let end = args.time + f64::from(last) / args.fps;
            anyhow::ensure!(
                end.is_finite() && end.abs() <= MAX_TIME_S,
                "--frames {range} at --fps {}: frame {last} would be at {end} s, beyond ±{MAX_TIME_S:e} s",
                args.fps
            );
            Some((first, last))
        }
    };
    let mut pool = rayon::ThreadPoolBuilder::new();
    if let Some(t) = args.threads {
        anyhow::ensure!(t >= 1, "--threads must be at least 1");
        pool = pool.num_threads(t);
    }
    let pool = pool.build()?;

    if let Some(rows) = args.tile_rows {
        anyhow::ensure!(rows >= 1, "--tile-rows {rows}: must be at least 1");
    }
    let options = RenderOptions {
        near_field_grid: args.wave_grid == WaveGrid::Auto,
        sky_through_lobe: args.sky_reflection == SkyReflection::Lobe,
        tiling: Tiling {
            tile_rows: args.tile_rows,
            ..Tiling::default()
        },
    };
    let mut prepared =
        pool.install(|| prepare_with_budget(&scene, &settings, &options, &budget))?;
    // Differential water needs the site as it is: the same scene without the proposed meshes.
    let mut baseline = match scene.photo.as_ref().map(|p| p.water_mode) {
        Some(WaterMode::Differential) => {
            let site = pool.install(|| {
                prepare_with_budget(&without_proposed(&scene), &settings, &options, &budget)
            })?;
            // The two renders run one after the other and share one set of frame buffers'
            // worth of memory: the site's frame is not charged twice.
            budget.release_charge(site.frame_bytes);
            Some(site)
        }
        _ => None,
    };
    // Both renders of differential water bake the same near-field grid: the site's.
    if let Some(site) = &mut baseline
        && site.near_field_grid
    {
        let census = pool.install(|| water_census(site, &settings));
        site.wave_census = Some(census.clone());
        prepared.wave_census = Some(census);
    }
    if !args.quiet {
        for warning in photo.iter().flat_map(|p| &p.warnings) {
            eprintln!("warning: {warning}");
        }
        for warning in &prepared.warnings {
            eprintln!("warning: {warning}");
        }
        if let Some(warning) =
            pool.install(|| aquatint::render::view_check::view_warning(&prepared))
        {
            eprintln!("warning: {}: {warning}", scene.source.display());
        }
        if let Some(b) = &prepared.bathymetry {
            eprintln!("bathymetry: {}", b.tin.report);
        }
    }
    if args.explain {
        for note in prepared.lighting.notes() {
            eprintln!("note: {note}");
        }
        if prepared.lighting.notes().is_empty() {
            eprintln!("note: every term of the model is evaluated for this scene");
        }
        if !prepared.waves.is_empty() {
            eprintln!(
                "note: {}",
                pool.install(|| near_field_note(&prepared, &settings))
            );
        }
        eprintln!(
            "note: {}",
            aquatint::render::frame::describe(&prepared, pool.current_num_threads())
        );
    }

    // What the product keeps of the whole frame, beside the tiles' working memory: nothing
    // for a PNG streamed through a linear camera; the layers for an EXR; the frame and its
    // warped copy for a lens with distortion (a montage checked its own at the photo's size).
    let (cover, out) = (&prepared.camera, &prepared.photo_camera);
    let kept = match format {
        OutputFormat::Exr => FilmKeeps::Layers,
        OutputFormat::Png if photo.is_none() && !out.is_linear() => FilmKeeps::Warped,
        OutputFormat::Png => FilmKeeps::Nothing,
    };
    let pixels = |c: &aquatint::camera::PinholeCamera| u64::from(c.width()) * u64::from(c.height());
    let kept_bytes = match kept {
        FilmKeeps::Nothing => 0,
        FilmKeeps::Layers => pixels(cover) * EXR_BYTES_PER_PIXEL,
        FilmKeeps::Warped => (pixels(cover) + pixels(out)) * WARPED_BYTES_PER_PIXEL,
    };
    budget.charge(
        || {
            format!(
                "{}: the whole {} × {} frame a{} keeps",
                scene.source.display(),
                cover.width(),
                cover.height(),
                match kept {
                    FilmKeeps::Layers => "n EXR with its channels",
                    _ => " lens with distortion",
                }
            )
        },
        kept_bytes,
    )?;

    let frame_numbers: Vec<(u32, std::path::PathBuf)> = match frames {
        None => vec![(0, args.output.clone())],
        Some((first, last)) => (first..=last)
            .map(|n| (n, frame_path(&args.output, n)))
            .collect(),
    };
    let bar = if args.quiet || !std::io::stderr().is_terminal() {
        ProgressBar::hidden()
    } else {
        let bar = ProgressBar::with_draw_target(
            Some(prepared.progress_total(&settings) * frame_numbers.len() as u64),
            ProgressDrawTarget::stderr(),
        );
        bar.set_style(ProgressStyle::with_template(
            "rendering {bar:40} {percent:>3}% {elapsed_precise} eta {eta}",
        )?);
        bar
    };
    let render_start = Instant::now();
    for (n, output) in &frame_numbers {
        let frame_settings = RenderSettings {
            time_s: if frames.is_some() {
                args.time + f64::from(*n) / args.fps
            } else {
                args.time
            },
            ..settings
        };
        let frame_format = FrameFormat {
            exr: matches!(format, OutputFormat::Exr),
            png_bits: args.bits.map(|b| match b {
                PngBits::Eight => 8,
                PngBits::Sixteen => 16,
            }),
        };
        let notes = pool.install(|| {
            render_and_write_frame(
                &prepared,
                &frame_settings,
                &scene,
                photo.as_ref().map(|inputs| PhotoFrame {
                    inputs,
                    baseline: baseline.as_ref(),
                }),
                frame_format,
                output,
                &|| bar.inc(1),
            )
        })?;
        if !args.quiet {
            for note in &notes {
                // `println` on a hidden bar prints nothing; `suspend` prints either way.
                bar.suspend(|| eprintln!("{}: {note}", output.display()));
            }
        }
        if let (Some(page), Some(p)) = (&args.html, &photo) {
            write_page(page, output, p, &notes)?;
        }
        if frames.is_some() && !args.quiet {
            bar.println(format!(
                "wrote {} (t = {:.3} s)",
                output.display(),
                frame_settings.time_s
            ));
        }
    }
    bar.finish_and_clear();
    let render_time = render_start.elapsed();
    if !args.quiet {
        eprintln!(
            "wrote {}{}: {}×{}, {} sample{}/pixel, {} triangles, {} wave components, {:.2} s (load {:.2} s, render {:.2} s)",
            args.output.display(),
            if frame_numbers.len() > 1 {
                format!(" as {} frames", frame_numbers.len())
            } else {
                String::new()
            },
            settings.width,
            settings.height,
            settings.samples_per_pixel,
            if settings.samples_per_pixel == 1 {
                ""
            } else {
                "s"
            },
            prepared.geometry.triangles.len(),
            prepared.waves.len(),
            start.elapsed().as_secs_f64(),
            prepared.load_time.as_secs_f64(),
            render_time.as_secs_f64(),
        );
    }
    Ok(())
}

/// What the frames do with the near field's long waves (`waves::near_field`).
fn near_field_note(prepared: &PreparedScene, settings: &RenderSettings) -> String {
    if !prepared.near_field_grid {
        return "near-field wave grid off (--wave-grid off): every wave summed per pixel".into();
    }
    let census = match &prepared.wave_census {
        Some(census) => census.clone(),
        None => water_census(prepared, settings),
    };
    match NearFieldPlan::choose(&prepared.waves, &census, &COST_MODEL) {
        None => "near-field wave grid: none, it would save nothing here; every wave summed \
                 per pixel"
            .into(),
        Some(plan) => format!(
            "near-field wave grid: the {} longest of {} wave components baked on {} × {} \
             points {:.3} m apart, read by about {} pixels (footprint ≤ {:.3} m); the rest summed \
             per pixel",
            plan.baked_components,
            prepared.waves.len(),
            plan.nx,
            plan.ny,
            plan.spacing_m,
            plan.pixels,
            plan.max_footprint_m
        ),
    }
}

/// `START..END` with both ends included.
fn parse_frames(range: &str) -> anyhow::Result<(u32, u32)> {
    let parsed = range
        .split_once("..")
        .and_then(|(a, b)| Some((a.trim().parse::<u32>().ok()?, b.trim().parse::<u32>().ok()?)));
    match parsed {
        Some((first, last)) if first <= last && last - first < 100_000 => Ok((first, last)),
        Some((first, last)) if first > last => {
            anyhow::bail!("--frames {range}: START ({first}) is after END ({last})")
        }
        Some(_) => anyhow::bail!("--frames {range}: more than 100 000 frames"),
        None => anyhow::bail!(
            "--frames {range}: expected START..END with whole numbers ≥ 0, e.g. 0..49"
        ),
    }
}

/// The output path of frame `n`: the name's last run of '#' replaced by the zero-padded
/// number, or `_NNNN` inserted before the extension.
pub fn frame_path(output: &std::path::Path, n: u32) -> std::path::PathBuf {
    let name = output
        .file_name()
        .map(|f| f.to_string_lossy().into_owned())
        .unwrap_or_default();
    let framed = match name.rfind('#') {
        Some(end) => {
            let start = name[..=end].trim_end_matches('#').len();
            let width = end + 1 - start;
            format!("{}{n:0width$}{}", &name[..start], &name[end + 1..])
        }
        None => match name.rfind('.') {
            Some(dot) => format!("{}_{n:04}{}", &name[..dot], &name[dot..]),
            None => format!("{name}_{n:04}"),
        },
    };
    output.with_file_name(framed)
}

fn check_side(flag: &str, v: u32) -> anyhow::Result<u32> {
    anyhow::ensure!(
        (1..=aquatint::camera::MAX_IMAGE_SIDE).contains(&v),
        "{flag} {v}: must lie in [1, {}]",
        aquatint::camera::MAX_IMAGE_SIDE
    );
    Ok(v)
}

enum OutputFormat {
    Png,
    Exr,
}

/// The image format from the output file's extension, checked before any work is done.
fn output_format(path: &std::path::Path) -> anyhow::Result<OutputFormat> {
    let extension = path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    match extension.as_deref() {
        Some("png") => Ok(OutputFormat::Png),
        Some("exr") => Ok(OutputFormat::Exr),
        _ => anyhow::bail!(
            "-o {}: the output must end in .png (display image) or .exr (linear light)",
            path.display()
        ),
    }
}
