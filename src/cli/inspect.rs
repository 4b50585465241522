//! `lightbench inspect`: one pixel's colour taken apart, as JSON.

use std::path::PathBuf;

use super::CliError;
use super::values::{folder_of, open_picture, parse_msaa, parse_pixel, parse_size, use_shader};
use crate::render::{Gpu, Renderer};
use crate::scene::Scene;

#[derive(clap::Args, Debug)]
pub struct InspectArgs {
    /// Scene file (JSON); without it, the course's scene.
    #[arg(long, value_name = "FILE.json", conflicts_with = "from")]
    pub scene: Option<PathBuf>,
    /// The scene and size a lightbench PNG carries.
    #[arg(long, value_name = "CAPTURE.png")]
    pub from: Option<PathBuf>,
    /// With --from: draw with the shader the picture carries, read the files its scene names
    /// outside its folder, and draw a capture of any cost (a picture may come from anyone:
    /// without this, the built-in shader draws, and the others are refused with what to do).
    #[arg(long, requires = "from")]
    pub trust_picture: bool,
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

/// `lightbench inspect`: the inspection as JSON (the text to print).
pub(super) fn inspect(args: &InspectArgs) -> Result<String, CliError> {
    let (scene, base_dir, stored, stored_shader) = match (&args.scene, &args.from) {
        (Some(path), _) => (Scene::load(path)?, folder_of(path), None, None),
        (None, Some(capture)) => {
            let metadata = open_picture(capture, args.trust_picture, args.size.is_some())?;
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
    // A picture's size too: the one rule of --size.
    super::values::check_size(width.into(), height.into()).map_err(CliError::Usage)?;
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
    use_shader(
        renderer.cache(),
        args.shaders.as_deref(),
        stored_shader,
        msaa,
        &scene,
    )?;
    let (inspection, drawn) = crate::guard::at_once(crate::inspect::inspect_on_gpu(
        &mut renderer,
        &scene,
        &base_dir,
        [width, height],
        msaa,
        [x, y],
    ))?;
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
