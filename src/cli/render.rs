//! `lightbench render`: a scene (or a picture's scene, or compare panes) to an image file.

use std::path::PathBuf;
use std::sync::atomic::AtomicBool;
use std::time::Duration;

use super::CliError;
use super::report::{Progress, Stages};
use super::values::{
    folder_of, open_picture, parse_msaa, parse_size, parse_supersample, parse_tile, use_shader,
};
use crate::capture::CaptureSettings;
use crate::output::{ExrFloat, ImageFormat};
use crate::render::{Gpu, Renderer};
use crate::scene::Scene;

#[derive(clap::Args, Debug)]
pub struct RenderArgs {
    /// Scene file (JSON); without it, the course's scene.
    #[arg(long, value_name = "FILE.json", conflicts_with = "from")]
    pub scene: Option<PathBuf>,
    /// Render again the scene and settings a lightbench PNG or EXR carries (a compare picture:
    /// all its panes, with their labels).
    #[arg(long, value_name = "CAPTURE.png")]
    pub from: Option<PathBuf>,
    /// With --from: draw with the shader the picture carries, read the files its scene names
    /// outside its folder, and draw a capture of any cost (a picture may come from anyone:
    /// without this, the built-in shader draws, and the others are refused with what to do).
    #[arg(long, requires = "from")]
    pub trust_picture: bool,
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
    /// Output image: .png, .jpg or .jpeg, or .exr (linear light after exposure, before tone
    /// mapping). Written whole or not at all.
    #[arg(long, value_name = "FILE", default_value = "render.png")]
    pub out: PathBuf,
    /// JPEG quality, 1 to 100 (JPEG output only) [default: 90].
    #[arg(long, value_name = "Q")]
    pub jpeg_quality: Option<u8>,
    /// The floats of an EXR: 16 (half) or 32 bits (EXR output only) [default: 16].
    #[arg(long, value_name = "BITS", value_parser = parse_exr_float)]
    pub exr_float: Option<ExrFloat>,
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

/// "16" or "32": the floats of an EXR.
fn parse_exr_float(text: &str) -> Result<ExrFloat, String> {
    let bits = text
        .trim()
        .parse::<u32>()
        .map_err(|_| format!("expected 16 or 32 (bits), got \"{text}\""))?;
    ExrFloat::from_bits(bits)
}

/// The compare mode `--pane` and `--pane-object` ask for.
pub(super) fn panes_of(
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
        framing: crate::compare::Framing::Fit,
    };
    compare
        .check(scene)
        .map_err(|e| CliError::Usage(format!("--pane: {e}")))?;
    Ok(compare)
}

pub(super) fn render(args: &RenderArgs) -> Result<(), CliError> {
    // Fail on a bad output name before any work is done.
    let mut format = ImageFormat::from_path(&args.out, args.jpeg_quality.unwrap_or(90))?;
    let kind = match format {
        ImageFormat::Png => "a PNG",
        ImageFormat::Jpeg { .. } => "a JPEG",
        ImageFormat::Exr { .. } => "an EXR",
    };
    if args.jpeg_quality.is_some() && !matches!(format, ImageFormat::Jpeg { .. }) {
        return Err(CliError::Usage(format!(
            "--jpeg-quality applies to JPEG output only, and {} is {kind}",
            args.out.display()
        )));
    }
    if let Some(float) = args.exr_float {
        let ImageFormat::Exr { .. } = format else {
            return Err(CliError::Usage(format!(
                "--exr-float applies to EXR output only, and {} is {kind}",
                args.out.display()
            )));
        };
        format = ImageFormat::Exr { float };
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
            let metadata = open_picture(capture, args.trust_picture, args.size.is_some())?;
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
    if compare.is_some() && matches!(format, ImageFormat::Exr { .. }) {
        return Err(CliError::Usage(format!(
            "{}: an EXR holds a single capture's light, not compare panes (PNG or JPEG do; \
             with --from, --single renders the picture's scene alone)",
            args.out.display()
        )));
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
    use_shader(
        renderer.cache(),
        args.shaders.as_deref(),
        stored_shader,
        settings.msaa,
        &scene,
    )?;
    stages.done("device");

    renderer.prepare(&scene, &base_dir)?;
    stages.done("scene");

    let mut progress = Progress::on_terminal();
    let cancel = AtomicBool::new(false);
    let mut show = |share| progress.show(share);
    let mut control = crate::capture::Control {
        cancel: &cancel,
        progress: &mut show,
        tap: &mut |_| {},
        pace: crate::guard::Pace::never(),
    };
    if let Some(compare) = compare {
        // A compare picture again: every pane, labelled, one image.
        let written = crate::guard::at_once(crate::picture::write_compare(
            &mut renderer,
            &scene,
            &base_dir,
            &compare,
            &settings,
            &args.out,
            format,
            &mut control,
        ));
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
    let times = crate::guard::at_once(crate::picture::write_capture(
        &mut renderer,
        &scene,
        &base_dir,
        &settings,
        &args.out,
        format,
        &mut control,
    ));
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
