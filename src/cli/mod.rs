//! The command line: `lightbench` opens the workbench window; `lightbench render`, `sweep` and
//! `inspect` work with no window and no display, `albedo` with no GPU either, one file a
//! command (`render.rs`, `sweep.rs`, `inspect.rs`, `albedo.rs`) on what they share (`values.rs`: sizes, choices, files;
//! `report.rs`: stage times and progress; `error.rs`: the one line a failure prints).

mod albedo;
mod error;
mod inspect;
mod render;
mod report;
mod sweep;
mod values;

use std::ffi::OsString;
use std::path::PathBuf;

use clap::{Parser, Subcommand};

use albedo::{AlbedoArgs, albedo};

pub use error::CliError;
use inspect::{InspectArgs, inspect};
use render::{RenderArgs, render};
use sweep::{SweepArgs, sweep};
use values::folder_of;
pub use values::parse_size;

use crate::render::RenderError;
use crate::scene::Scene;

#[derive(Parser, Debug)]
#[command(
    name = "lightbench",
    version,
    about = "A lighting workbench: the Phong model, live and headless"
)]
pub struct Cli {
    /// A scene file (.json) or a lightbench capture (.png, its scene) to open in the window.
    #[arg(value_name = "FILE", conflicts_with = "scene")]
    pub file: Option<PathBuf>,
    /// Open this scene file (or a capture's scene) in the workbench window, as FILE does.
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
    /// Print a specular model's directional albedo ρ_s at incidence angles, per channel, as
    /// JSON: the share of the arriving light its highlight sends back out (the albedo plot's
    /// function).
    Albedo(AlbedoArgs),
}

/// `--viewport-quality`, as the command line spells it.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum ViewportQualityArg {
    Adaptive,
    AlwaysFull,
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
        Some(Command::Albedo(args)) => albedo(&args).map(Some),
        None => {
            // A bad scene file stops here, with one line, before any window opens. The
            // meshes read to know go on to the window, which reads them no more.
            let meshes = crate::mesh::Meshes::default();
            let file = cli.file.or(cli.scene);
            if let Some(path) = &file {
                let (scene, asks) = window_scene(path)?;
                // Its meshes and textures too: a scene the window cannot show is no reason
                // to open it. Not a picture's files outside its folder: the window asks first.
                let objects = if asks.outside.is_empty() {
                    scene.objects.as_slice()
                } else {
                    &[]
                };
                for (object, o) in objects.iter().enumerate() {
                    if o.shape.mesh_file().is_some() {
                        meshes
                            .get(o, scene.normals, &folder_of(path))
                            .map_err(|source| RenderError::Mesh { object, source })?;
                    }
                    for (_, source, role) in o.material.pictures(&folder_of(path)) {
                        crate::render::decode(&source, role, None).map_err(|source| {
                            RenderError::Texture {
                                object,
                                field: role.field(),
                                source,
                            }
                        })?;
                    }
                }
            }
            // A folder whose shader cannot be used is said here, before any window opens.
            if let Some(folder) = &cli.shaders {
                crate::render::shaders::custom_from(folder)?;
            }
            open_window(file, cli.stats, cli.viewport_quality, cli.shaders, meshes).map(|()| None)
        }
    }
}

/// The scene the window is to open: a scene file's, or a capture's (as Open scene… takes
/// them), and what a capture asks for beyond it. A file that is not there, named like a
/// command, says which the commands are.
fn window_scene(path: &std::path::Path) -> Result<(Scene, crate::picture::Asks), CliError> {
    if crate::picture::is_picture_name(path) {
        let metadata = crate::picture::read_metadata(path)?;
        let asks = crate::picture::asks(&metadata, path);
        return Ok((metadata.scene, asks));
    }
    if path.extension().is_none() && !path.exists() {
        return Err(CliError::Usage(format!(
            "{} is not a command (render, sweep, inspect, albedo) nor a file to open",
            path.display()
        )));
    }
    Ok((Scene::load(path)?, Default::default()))
}

#[cfg(all(feature = "window", not(target_arch = "wasm32")))]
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

#[cfg(not(all(feature = "window", not(target_arch = "wasm32"))))]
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
