//! The command line: `lightbench` opens the workbench window; `lightbench render` draws a scene
//! file to an image with no window.

use std::ffi::OsString;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use clap::{Parser, Subcommand};

use crate::output::{self, ImageFormat, OutputError};
use crate::render::{Gpu, RenderError, Renderer};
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
    /// Print the window's frames per second while it draws.
    #[arg(long)]
    pub stats: bool,
    #[command(subcommand)]
    pub command: Option<Command>,
}

#[derive(Subcommand, Debug)]
pub enum Command {
    /// Render a scene to an image file, with no window and no display.
    Render(RenderArgs),
}

#[derive(clap::Args, Debug)]
pub struct RenderArgs {
    /// Scene file (JSON); without it, the course's scene.
    #[arg(long, value_name = "FILE.json")]
    pub scene: Option<PathBuf>,
    /// Image size in pixels.
    #[arg(long, value_name = "WxH", default_value = "1280x720", value_parser = parse_size, allow_hyphen_values = true)]
    pub size: (u32, u32),
    /// Samples a pixel for antialiasing: 1 or 4.
    #[arg(long, default_value_t = 4, value_parser = parse_msaa)]
    pub msaa: u32,
    /// Output image: .png, .jpg or .jpeg. Written whole or not at all.
    #[arg(long, value_name = "FILE", default_value = "render.png")]
    pub out: PathBuf,
    /// JPEG quality, 1 to 100.
    #[arg(long, value_name = "Q", default_value_t = 90)]
    pub jpeg_quality: u8,
    /// Print the time of each stage.
    #[arg(long)]
    pub stats: bool,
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

fn parse_msaa(text: &str) -> Result<u32, String> {
    match text {
        "1" => Ok(1),
        "4" => Ok(4),
        _ => Err(format!("must be 1 or 4, got \"{text}\"")),
    }
}

/// Parses `args` and runs the command. `Ok(Some(text))` is help or version text to print.
pub fn run(args: impl IntoIterator<Item = OsString>) -> Result<Option<String>, CliError> {
    let cli = match Cli::try_parse_from(args) {
        Ok(cli) => cli,
        Err(e) if !e.use_stderr() => return Ok(Some(e.to_string())),
        Err(e) => {
            // clap explains over several lines; keep the line that says what is wrong.
            let text = e.to_string();
            let line = text.lines().next().unwrap_or("invalid arguments");
            return Err(CliError::Usage(
                line.trim_start_matches("error: ").to_string(),
            ));
        }
    };
    match cli.command {
        Some(Command::Render(args)) => render(&args).map(|()| None),
        None => {
            // A bad scene file stops here, with one line, before any window opens.
            if let Some(path) = &cli.scene {
                Scene::load(path)?;
            }
            crate::app::run(cli.scene, cli.stats).map_err(CliError::Window)?;
            Ok(None)
        }
    }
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
    fn print(&self) {
        for (stage, time) in &self.0 {
            println!("{stage:<9}{:>10.1} ms", time.as_secs_f64() * 1e3);
        }
        let total: Duration = self.0.iter().map(|(_, t)| *t).sum();
        println!("{:<9}{:>10.1} ms", "total", total.as_secs_f64() * 1e3);
    }
}

fn render(args: &RenderArgs) -> Result<(), CliError> {
    // Fail on a bad output name before any work is done.
    let format = ImageFormat::from_path(&args.out, args.jpeg_quality)?;
    let (scene, base_dir) = match &args.scene {
        Some(path) => (
            Scene::load(path)?,
            path.parent().unwrap_or(Path::new(".")).to_path_buf(),
        ),
        None => (Scene::default(), PathBuf::from(".")),
    };
    let (width, height) = args.size;
    let mut stages = Stages::new();

    let gpu = Gpu::new()?;
    crate::render::Target::check_size(&gpu.device, width, height)?;
    let mut renderer = Renderer::new(&gpu.device, &gpu.queue);
    renderer.warm_up(args.msaa);
    stages.done("device");

    renderer.prepare(&scene, &base_dir)?;
    let target = renderer.new_target(width, height, args.msaa)?;
    stages.done("scene");

    renderer.submit_render(&scene, &target)?;
    stages.done("render");

    let image = renderer.read(&target)?;
    stages.done("readback");

    let bytes = output::encode(&image, format).map_err(|message| OutputError::Encode {
        path: args.out.display().to_string(),
        message,
    })?;
    stages.done("encode");

    output::write_atomically(&args.out, &bytes)?;
    stages.done("write");

    if args.stats {
        println!(
            "{width}x{height}, MSAA {}x, on {}",
            args.msaa,
            gpu.describe()
        );
        stages.print();
    }
    Ok(())
}
