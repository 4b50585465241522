//! The command line: `lightbench` opens the workbench window; `lightbench render` draws a scene
//! file to an image with no window.

use std::ffi::OsString;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use clap::{Parser, Subcommand};

use std::sync::atomic::AtomicBool;

use crate::capture::CaptureSettings;
use crate::output::{ImageFormat, OutputError};
use crate::render::{Gpu, GpuCache, RenderError, Renderer};
use crate::scene::{Scene, SceneError};

#[derive(Parser, Debug)]
#[command(
    name = "lightbench",
    version,
    about = "A lighting workbench: the Phong model, live and headless"
)]
pub struct Cli {
    /// Open this scene file in the workbench window.
    #[arg(long, value_name = "FILE.json")]
    pub scene: Option<PathBuf>,
    /// Print the window's frames per second, and the median time of each stage of its frames,
    /// once a second while it draws.
    #[arg(long)]
    pub stats: bool,
    /// The viewport's quality while something moves: adaptive (cheaper while moving, full once
    /// still) or always-full [default: the last session's, else adaptive].
    #[arg(long, value_enum, value_name = "QUALITY")]
    pub viewport_quality: Option<ViewportQualityArg>,
    /// Open the shader lab on this folder: the workbench draws with its scene.wgsl and
    /// composite.wgsl and reloads them on every save.
    #[arg(long, value_name = "DIR")]
    pub shaders: Option<PathBuf>,
    #[command(subcommand)]
    pub command: Option<Command>,
}

#[derive(Subcommand, Debug)]
pub enum Command {
    /// Render a scene to an image file, with no window and no display.
    Render(RenderArgs),
    /// Render a contact sheet: a grid of cells that vary one field of the scene, or two.
    Sweep(SweepArgs),
    /// Take one pixel's colour apart: the surface point, N, V, and per light L, R (or H), the
    /// factors and the three terms, the colour the formula predicts and the one the GPU drew,
    /// printed as JSON.
    Inspect(InspectArgs),
}

#[derive(clap::Args, Debug)]
pub struct InspectArgs {
    /// Scene file (JSON); without it, the course's scene.
    #[arg(long, value_name = "FILE.json", conflicts_with = "from")]
    pub scene: Option<PathBuf>,
    /// The scene and size a lightbench PNG carries.
    #[arg(long, value_name = "CAPTURE.png")]
    pub from: Option<PathBuf>,
    /// The image the pixel is of [default: 1280x720, or the capture's with --from].
    #[arg(long, value_name = "WxH", value_parser = parse_size)]
    pub size: Option<(u32, u32)>,
    /// The pixel, from the top left: X,Y.
    #[arg(long, value_name = "X,Y", value_parser = parse_pixel)]
    pub pixel: (u32, u32),
    /// Samples a pixel: 1 or 4 [default: 4, or the capture's with --from].
    #[arg(long, value_parser = parse_msaa)]
    pub msaa: Option<u32>,
    /// Draw with the scene shader (scene.wgsl) in this folder instead of the built-in one
    /// (the shader lab writes one to start from) [default: the built-in one, or the one a
    /// picture given with --from was drawn with].
    #[arg(long, value_name = "DIR")]
    pub shaders: Option<PathBuf>,
}

#[derive(clap::Args, Debug)]
pub struct SweepArgs {
    /// Scene file (JSON); without it, the course's scene.
    #[arg(long, value_name = "FILE.json", conflicts_with = "from")]
    pub scene: Option<PathBuf>,
    /// Render again the sweep and scene a lightbench sheet carries (--vary, --cell and --msaa
    /// given as well replace the stored ones).
    #[arg(long, value_name = "SHEET.png")]
    pub from: Option<PathBuf>,
    /// FIELD=V1,V2,...: a field of the scene file and its values. The first --vary changes
    /// across each row, a second one down the rows. List fields take `;` between values:
    /// light.position=0,5,5;5,5,0. Fields of light and camera may drop the prefix (exponent).
    #[arg(long, value_name = "FIELD=VALUES", required_unless_present = "from")]
    pub vary: Vec<String>,
    /// Each cell's size in pixels [default: 320x240, or the sheet's with --from].
    #[arg(long, value_name = "WxH", value_parser = parse_size)]
    pub cell: Option<(u32, u32)>,
    /// Samples a pixel for antialiasing: 1 or 4 [default: 4, or the sheet's with --from].
    #[arg(long, value_parser = parse_msaa)]
    pub msaa: Option<u32>,
    /// With one --vary: its values in rows of N cells [default: one row, or the sheet's].
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u32).range(1..=64))]
    pub wrap: Option<u32>,
    /// Output PNG (it carries the sweep and the scene). Written whole or not at all.
    #[arg(long, value_name = "FILE.png", default_value = "sheet.png")]
    pub out: PathBuf,
    /// Cells rendered at once [default: the number of CPUs, at most 4].
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u32).range(1..=64))]
    pub jobs: Option<u32>,
    /// Print the time of each stage.
    #[arg(long)]
    pub stats: bool,
}

#[derive(clap::Args, Debug)]
pub struct RenderArgs {
    /// Scene file (JSON); without it, the course's scene.
    #[arg(long, value_name = "FILE.json", conflicts_with = "from")]
    pub scene: Option<PathBuf>,
    /// Render again the scene and settings a lightbench PNG carries (a compare picture: all its
    /// panes, with their labels).
    #[arg(long, value_name = "CAPTURE.png")]
    pub from: Option<PathBuf>,
    /// With --from a compare picture: only its scene, without the panes.
    #[arg(long)]
    pub single: bool,
    /// A compare pane, as JSON: what it sets instead of the scene's values, e.g.
    /// '{"preset": "gold", "exponent": 51.2}' (fields: exponent, shading, preset, ka, kd, ks,
    /// and the first light's ambient, diffuse, specular, position, attenuation). Give it 2 to 4
    /// times for a compare picture, the panes side by side and labelled.
    #[arg(long, value_name = "JSON", conflicts_with = "from")]
    pub pane: Vec<String>,
    /// With --pane: the object (objects.N, from 0) whose material the panes set [default:
    /// every object's].
    #[arg(long, value_name = "N", requires = "pane")]
    pub pane_object: Option<usize>,
    /// Image size in pixels, each side 1 to 65536 (beyond the GPU's limit it renders in tiles)
    /// [default: 1280x720, or the capture's with --from].
    #[arg(long, value_name = "WxH", value_parser = parse_size, allow_hyphen_values = true)]
    pub size: Option<(u32, u32)>,
    /// Samples a pixel for antialiasing: 1 or 4 [default: 4].
    #[arg(long, value_parser = parse_msaa)]
    pub msaa: Option<u32>,
    /// Render N times larger and filter down: 1, 2 or 4 [default: 1].
    #[arg(long, value_name = "N", value_parser = parse_supersample)]
    pub supersample: Option<u32>,
    /// Alpha 0 where no object is, instead of the background colour.
    #[arg(long)]
    pub transparent: bool,
    /// Output image: .png, .jpg or .jpeg. Written whole or not at all.
    #[arg(long, value_name = "FILE", default_value = "render.png")]
    pub out: PathBuf,
    /// JPEG quality, 1 to 100 (JPEG output only) [default: 90].
    #[arg(long, value_name = "Q")]
    pub jpeg_quality: Option<u8>,
    /// The side of a tile in rendered pixels, at least 16: smaller uses less GPU memory
    /// [default: 2048, or the capture's with --from].
    #[arg(long, value_name = "PIXELS", value_parser = parse_tile)]
    pub tile: Option<u32>,
    /// Draw with the scene shader (scene.wgsl) in this folder instead of the built-in one
    /// (the shader lab writes one to start from) [default: the built-in one, or the one a
    /// picture given with --from was drawn with].
    #[arg(long, value_name = "DIR")]
    pub shaders: Option<PathBuf>,
    /// Print the time of each stage.
    #[arg(long)]
    pub stats: bool,
}

/// `--viewport-quality`, as the command line spells it.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum ViewportQualityArg {
    Adaptive,
    AlwaysFull,
}

/// Anything that stops a command, shown as one line `error: ...`.
#[derive(Debug, thiserror::Error)]
pub enum CliError {
    #[error("{0}")]
    Usage(String),
    #[error(transparent)]
    Scene(#[from] SceneError),
    #[error(transparent)]
    Render(#[from] RenderError),
    #[error(transparent)]
    Output(#[from] OutputError),
    #[error(transparent)]
    Capture(#[from] crate::capture::CaptureError),
    #[error(transparent)]
    Sweep(#[from] crate::sweep::SweepError),
    #[error(transparent)]
    Picture(#[from] crate::picture::PictureError),
    #[error(transparent)]
    Shader(#[from] crate::render::shaders::ShaderError),
    #[error("{0}")]
    Window(String),
}

/// "1280x720" → (1280, 720).
pub fn parse_size(text: &str) -> Result<(u32, u32), String> {
    let parsed = text
        .split_once(['x', 'X'])
        .and_then(|(w, h)| Some((w.trim().parse::<u32>().ok()?, h.trim().parse::<u32>().ok()?)));
    match parsed {
        Some((0, _) | (_, 0)) => Err(format!("each side must be at least 1 pixel, got {text}")),
        Some(size) => Ok(size),
        None => Err(format!("expected WxH such as 1280x720, got \"{text}\"")),
    }
}

/// "120,80" → (120, 80).
fn parse_pixel(text: &str) -> Result<(u32, u32), String> {
    text.split_once(',')
        .and_then(|(x, y)| Some((x.trim().parse().ok()?, y.trim().parse().ok()?)))
        .ok_or_else(|| format!("expected X,Y such as 120,80 (from the top left), got \"{text}\""))
}

/// One of `allowed`, or an error that lists them ("must be 1, 2 or 4").
fn parse_choice(text: &str, allowed: &[u32]) -> Result<u32, String> {
    match text.parse::<u32>() {
        Ok(n) if allowed.contains(&n) => Ok(n),
        _ => {
            let names: Vec<String> = allowed.iter().map(u32::to_string).collect();
            let (last, rest) = names.split_last().expect("choices are given");
            let list = if rest.is_empty() {
                last.clone()
            } else {
                format!("{} or {last}", rest.join(", "))
            };
            Err(format!("must be {list}, got \"{text}\""))
        }
    }
}

/// A tile's side: 16 pixels or more.
fn parse_tile(text: &str) -> Result<u32, String> {
    match text.trim().parse::<u32>() {
        Ok(n) if n >= 16 => Ok(n),
        Ok(n) => Err(format!("the tile side must be 16 pixels or more, got {n}")),
        Err(_) => Err(format!(
            "expected a number of pixels, 16 or more, got \"{text}\""
        )),
    }
}

fn parse_supersample(text: &str) -> Result<u32, String> {
    parse_choice(text, &[1, 2, 4])
}

fn parse_msaa(text: &str) -> Result<u32, String> {
    parse_choice(text, &[1, 4])
}

/// Parses `args` and runs the command. `Ok(Some(text))` is help or version text to print.
pub fn run(args: impl IntoIterator<Item = OsString>) -> Result<Option<String>, CliError> {
    let cli = match Cli::try_parse_from(args) {
        Ok(cli) => cli,
        Err(e) if !e.use_stderr() => return Ok(Some(e.to_string())),
        Err(e) => {
            // clap explains over several lines; keep what says what is wrong (up to the first
            // blank line: "required arguments were not provided: --vary <FIELD=VALUES>").
            let text = e.to_string();
            let what: Vec<&str> = text
                .lines()
                .take_while(|l| !l.trim().is_empty())
                .map(str::trim)
                .collect();
            let line = what.join(" ");
            return Err(CliError::Usage(
                line.trim_start_matches("error: ").to_string(),
            ));
        }
    };
    match cli.command {
        Some(Command::Render(args)) => render(&args).map(|()| None),
        Some(Command::Sweep(args)) => sweep(&args).map(|()| None),
        Some(Command::Inspect(args)) => inspect(&args).map(Some),
        None => {
            // A bad scene file stops here, with one line, before any window opens. The
            // meshes read to know go on to the window, which reads them no more.
            let meshes = crate::mesh::Meshes::default();
            if let Some(path) = &cli.scene {
                let scene = Scene::load(path)?;
                // Its meshes and textures too: a scene the window cannot show is no reason
                // to open it.
                for (object, o) in scene.objects.iter().enumerate() {
                    if o.shape.mesh_file().is_some() {
                        meshes
                            .get(o, scene.normals, &folder_of(path))
                            .map_err(|source| RenderError::Mesh { object, source })?;
                    }
                    if let Some(texture) = o.texture(&folder_of(path)) {
                        crate::assets::load(&texture)
                            .map_err(|source| RenderError::Texture { object, source })?;
                    }
                }
            }
            // A folder whose shader cannot be used is said here, before any window opens.
            if let Some(folder) = &cli.shaders {
                crate::render::shaders::custom_from(folder)?;
            }
            open_window(
                cli.scene,
                cli.stats,
                cli.viewport_quality,
                cli.shaders,
                meshes,
            )
            .map(|()| None)
        }
    }
}

#[cfg(feature = "window")]
fn open_window(
    scene: Option<PathBuf>,
    stats: bool,
    quality: Option<ViewportQualityArg>,
    shaders: Option<PathBuf>,
    meshes: crate::mesh::Meshes,
) -> Result<(), CliError> {
    use crate::app::quality::ViewportQuality;
    let quality = quality.map(|q| match q {
        ViewportQualityArg::Adaptive => ViewportQuality::Adaptive,
        ViewportQualityArg::AlwaysFull => ViewportQuality::AlwaysFull,
    });
    crate::app::run(scene, stats, quality, shaders, meshes).map_err(CliError::Window)
}

#[cfg(not(feature = "window"))]
fn open_window(
    _scene: Option<PathBuf>,
    _stats: bool,
    _quality: Option<ViewportQualityArg>,
    _shaders: Option<PathBuf>,
    _meshes: crate::mesh::Meshes,
) -> Result<(), CliError> {
    Err(CliError::Window(
        "this lightbench was built without its window (the `window` feature)".into(),
    ))
}

/// Times each stage of a render for `--stats`.
struct Stages(Vec<(&'static str, Duration)>, Instant);

impl Stages {
    fn new() -> Stages {
        Stages(Vec::new(), Instant::now())
    }
    fn done(&mut self, stage: &'static str) {
        let now = Instant::now();
        self.0.push((stage, now - self.1));
        self.1 = now;
    }
    /// Printed to stdout; a closed pipe (`| head`) is not an error worth a word.
    fn print(&self, heading: &str) {
        use std::io::Write;
        let mut out = std::io::stdout().lock();
        let _ = writeln!(out, "{heading}");
        for (stage, time) in &self.0 {
            let _ = writeln!(out, "{stage:<9}{:>10.1} ms", time.as_secs_f64() * 1e3);
        }
        let total: Duration = self.0.iter().map(|(_, t)| *t).sum();
        let _ = writeln!(out, "{:<9}{:>10.1} ms", "total", total.as_secs_f64() * 1e3);
    }
}

/// The compare mode `--pane` and `--pane-object` ask for.
fn panes_of(
    panes: &[String],
    object: Option<usize>,
    scene: &Scene,
) -> Result<crate::compare::Compare, CliError> {
    let panes = panes
        .iter()
        .map(|text| {
            crate::scene::from_json_in_words::<crate::compare::Pane>(text)
                .map_err(|e| CliError::Usage(format!("--pane {text}: {e}")))
        })
        .collect::<Result<Vec<_>, _>>()?;
    // Three or four panes side by side are too narrow: the grid, as the window lays them out.
    let arrangement = if panes.len() > 2 {
        crate::compare::Arrangement::Grid
    } else {
        crate::compare::Arrangement::SideBySide
    };
    let compare = crate::compare::Compare {
        on: true,
        panes,
        object,
        arrangement,
        framing: crate::compare::Framing::KeepWidth,
    };
    compare
        .check(scene)
        .map_err(|e| CliError::Usage(format!("--pane: {e}")))?;
    Ok(compare)
}

fn render(args: &RenderArgs) -> Result<(), CliError> {
    // Fail on a bad output name before any work is done.
    let format = ImageFormat::from_path(&args.out, args.jpeg_quality.unwrap_or(90))?;
    if format == ImageFormat::Png && args.jpeg_quality.is_some() {
        return Err(CliError::Usage(format!(
            "--jpeg-quality applies to JPEG output only, and {} is a PNG",
            args.out.display()
        )));
    }
    if args.single && args.from.is_none() {
        return Err(CliError::Usage(
            "--single renders the scene alone of a compare picture given with --from".into(),
        ));
    }
    let mut stored_shader = None;
    let (scene, base_dir, stored, mut compare) = match (&args.scene, &args.from) {
        (Some(path), _) => (Scene::load(path)?, folder_of(path), None, None),
        (None, Some(capture)) => {
            let metadata = crate::picture::read_metadata(capture)?;
            let compare = metadata.compare.filter(|_| !args.single);
            stored_shader = metadata.shader;
            (
                metadata.scene,
                folder_of(capture),
                Some(metadata.capture),
                compare,
            )
        }
        (None, None) => (Scene::default(), PathBuf::from("."), None, None),
    };
    if !args.pane.is_empty() {
        compare = Some(panes_of(&args.pane, args.pane_object, &scene)?);
    }
    // Given flags win; then what the capture stored; then the defaults.
    let (width, height) = args
        .size
        .or(stored.as_ref().map(|s| (s.width, s.height)))
        .unwrap_or((1280, 720));
    let settings = CaptureSettings {
        width,
        height,
        supersample: args
            .supersample
            .or(stored.as_ref().map(|s| s.supersample))
            .unwrap_or(1),
        msaa: args.msaa.or(stored.as_ref().map(|s| s.msaa)).unwrap_or(4),
        transparent: args.transparent || stored.as_ref().is_some_and(|s| s.transparent),
        tile: args
            .tile
            .or(stored.as_ref().map(|s| s.tile))
            .unwrap_or(crate::capture::DEFAULT_TILE),
    };
    settings.check()?;
    let mut stages = Stages::new();

    let gpu = Gpu::new()?;
    let mut renderer = Renderer::new(&gpu.device, &gpu.queue);
    use_shader(renderer.cache(), args.shaders.as_deref(), stored_shader)?;
    renderer.cache().warm_up(settings.msaa, &scene);
    stages.done("device");

    renderer.prepare(&scene, &base_dir)?;
    stages.done("scene");

    let side = settings.width.max(settings.height) * settings.supersample;
    let mut progress = Progress::on_terminal(side > settings.tile);
    let cancel = AtomicBool::new(false);
    let mut show = |share| progress.show(share);
    let mut control = crate::capture::Control {
        cancel: &cancel,
        progress: &mut show,
        tap: &mut |_| {},
    };
    if let Some(compare) = compare {
        // A compare picture again: every pane, labelled, one image.
        let written = crate::picture::write_compare(
            &mut renderer,
            &scene,
            &base_dir,
            &compare,
            &settings,
            &args.out,
            format,
            &mut control,
        );
        progress.clear();
        written?;
        renderer.cache().save_pipeline_cache();
        stages.done("panes");
        if args.stats {
            stages.print(&format!(
                "{width}x{height}, {} panes, MSAA {}x, on {}",
                compare.panes.len(),
                settings.msaa,
                gpu.describe()
            ));
        }
        return Ok(());
    }
    let times = crate::picture::write_capture(
        &mut renderer,
        &scene,
        &base_dir,
        &settings,
        &args.out,
        format,
        &mut control,
    );
    progress.clear();
    let (times, _) = times?;
    // The pipelines compiled, for the next run (after the output: it is not in its way).
    renderer.cache().save_pipeline_cache();
    for (stage, seconds) in [
        ("render", times.render),
        ("readback", times.readback),
        ("encode", times.encode),
        ("write", times.write),
    ] {
        stages.0.push((stage, Duration::from_secs_f64(seconds)));
    }

    if args.stats {
        stages.print(&format!(
            "{width}x{height}, MSAA {}x, supersample {}x, {} tile{}, on {}",
            settings.msaa,
            settings.supersample,
            times.tiles,
            if times.tiles == 1 { "" } else { "s" },
            gpu.describe()
        ));
    }
    Ok(())
}

/// `lightbench inspect`: the inspection as JSON (the text to print).
fn inspect(args: &InspectArgs) -> Result<String, CliError> {
    let (scene, base_dir, stored, stored_shader) = match (&args.scene, &args.from) {
        (Some(path), _) => (Scene::load(path)?, folder_of(path), None, None),
        (None, Some(capture)) => {
            let metadata = crate::picture::read_metadata(capture)?;
            let capture_dir = folder_of(capture);
            (
                metadata.scene,
                capture_dir,
                Some(metadata.capture),
                metadata.shader,
            )
        }
        (None, None) => (Scene::default(), PathBuf::from("."), None, None),
    };
    let (width, height) = args
        .size
        .or(stored.as_ref().map(|s| (s.width, s.height)))
        .unwrap_or((1280, 720));
    let (x, y) = args.pixel;
    if x >= width || y >= height {
        return Err(CliError::Usage(format!(
            "--pixel {x},{y} is outside the {width}x{height} image (0,0 to {},{})",
            width - 1,
            height - 1
        )));
    }
    let msaa = args.msaa.or(stored.as_ref().map(|s| s.msaa)).unwrap_or(4);
    let gpu = Gpu::new()?;
    let mut renderer = Renderer::new(&gpu.device, &gpu.queue);
    use_shader(renderer.cache(), args.shaders.as_deref(), stored_shader)?;
    let (inspection, drawn) = crate::inspect::inspect_on_gpu(
        &mut renderer,
        &scene,
        &base_dir,
        [width, height],
        msaa,
        [x, y],
    )?;
    // In the order the struct has (the panel's order), not sorted.
    let text = match inspection {
        Some(inspection) => serde_json::to_string_pretty(&inspection),
        // The background: what the GPU drew, and no object.
        None => serde_json::to_string_pretty(&serde_json::json!({
            "pixel": [x, y],
            "size": [width, height],
            "object": null,
            "gpu": drawn,
        })),
    };
    Ok(text.map_err(|e| CliError::Usage(e.to_string()))? + "\n")
}

/// Draws with the scene shader of `folder`, else the one a picture was drawn with, else the
/// built-in one.
fn use_shader(
    cache: &GpuCache,
    folder: Option<&Path>,
    stored: Option<crate::render::shaders::CustomShader>,
) -> Result<(), CliError> {
    let custom = match folder {
        Some(folder) => Some(crate::render::shaders::custom_from(folder)?),
        None => stored,
    };
    if custom.is_some() {
        cache.set_scene_shader(custom)?;
    }
    Ok(())
}

fn folder_of(path: &Path) -> PathBuf {
    path.parent().unwrap_or(Path::new(".")).to_path_buf()
}

/// The sweep a command asks for, with its base scene and folder: flags first, then what a
/// sheet given with --from stored, then the defaults.
fn sweep_spec(args: &SweepArgs) -> Result<(Scene, PathBuf, crate::sweep::SweepSpec), CliError> {
    use crate::sweep::{SweepSpec, Vary};
    if args.vary.len() > 2 {
        return Err(CliError::Usage(format!(
            "at most two --vary (across and down), got {}",
            args.vary.len()
        )));
    }
    let (scene, base_dir, stored) = match (&args.scene, &args.from) {
        (Some(path), _) => (Scene::load(path)?, folder_of(path), None),
        (None, Some(sheet)) => {
            let metadata = crate::picture::read_metadata(sheet)?;
            let Some(spec) = metadata.sweep else {
                return Err(CliError::Usage(format!(
                    "{}: a capture, not a sweep sheet; render it with `lightbench render --from`",
                    sheet.display()
                )));
            };
            (metadata.scene, folder_of(sheet), Some(spec))
        }
        (None, None) => (Scene::default(), PathBuf::from("."), None),
    };
    let varied = match args.vary.as_slice() {
        [] => None,
        [across, down @ ..] => Some((
            Vary::parse(across, &scene)?,
            down.first().map(|d| Vary::parse(d, &scene)).transpose()?,
        )),
    };
    let (across, down) = match (varied, &stored) {
        (Some(v), _) => v,
        (None, Some(spec)) => (spec.across.clone(), spec.down.clone()),
        (None, None) => {
            return Err(CliError::Usage(
                "give --vary FIELD=VALUES, or --from SHEET.png".into(),
            ));
        }
    };
    let cell = args
        .cell
        .map(|(w, h)| [w, h])
        .or(stored.as_ref().map(|s| s.cell))
        .unwrap_or([320, 240]);
    let spec = SweepSpec {
        across,
        down,
        cell,
        msaa: args.msaa.or(stored.as_ref().map(|s| s.msaa)).unwrap_or(4),
        wrap: args.wrap.or(stored.as_ref().and_then(|s| s.wrap)),
        // A sheet rendered again keeps its title's layout (and so its pixels).
        title: stored.as_ref().map_or(Default::default(), |s| s.title),
    };
    spec.check()?;
    Ok((scene, base_dir, spec))
}

fn sweep(args: &SweepArgs) -> Result<(), CliError> {
    // Fail on a bad output name before any work is done.
    if ImageFormat::from_path(&args.out, 90)? != ImageFormat::Png {
        return Err(CliError::Usage(format!(
            "a sheet is written as PNG, which carries its sweep and scene; got {}",
            args.out.display()
        )));
    }
    let (scene, base_dir, spec) = sweep_spec(args)?;
    let stored_shader = match &args.from {
        Some(sheet) => crate::picture::read_metadata(sheet)?.shader,
        None => None,
    };
    let mut stages = Stages::new();
    let gpu = Gpu::new()?;
    stages.done("device");

    let jobs = args
        .jobs
        .map_or_else(crate::sweep::default_jobs, |j| j as usize);
    let mut progress = Progress::on_terminal(true);
    let cache = GpuCache::new(&gpu.device, &gpu.queue);
    use_shader(&cache, None, stored_shader)?;
    let sheet = crate::picture::write_sweep(
        &cache,
        &scene,
        &base_dir,
        &spec,
        jobs,
        &args.out,
        &mut crate::capture::Control {
            cancel: &AtomicBool::new(false),
            progress: &mut |share| progress.show(share),
            tap: &mut |_| {},
        },
    );
    progress.clear();
    let (sheet, times, _) = sheet?;
    cache.save_pipeline_cache();
    stages.done("sheet");
    if args.stats {
        let count = spec.columns() * spec.rows();
        stages.print(&format!(
            "{count} cells of {}x{}, sheet {}x{}, {} at once ({:.1} ms a cell), on {}",
            spec.cell[0],
            spec.cell[1],
            sheet.width(),
            sheet.height(),
            times.workers,
            times.cells * 1e3 / count as f64,
            gpu.describe()
        ));
    }
    Ok(())
}

/// A progress bar on a terminal for long work; silent when stderr is not one.
struct Progress {
    shown: bool,
    enabled: bool,
}

impl Progress {
    /// Shown when `wanted` (the work is long enough) and stderr is a terminal.
    fn on_terminal(wanted: bool) -> Progress {
        use std::io::IsTerminal;
        Progress {
            shown: false,
            enabled: wanted && std::io::stderr().is_terminal(),
        }
    }

    fn show(&mut self, share: f32) {
        if self.enabled {
            let filled = (share * 30.0).round() as usize;
            eprint!(
                "\rrendering [{}{}] {:3.0}%",
                "#".repeat(filled),
                " ".repeat(30 - filled),
                share * 100.0
            );
            self.shown = true;
        }
    }

    fn clear(&mut self) {
        if self.shown {
            eprint!("\r{}\r", " ".repeat(50));
        }
    }
}
