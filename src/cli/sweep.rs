//! `lightbench sweep`: a contact sheet of cells that vary one field of the scene, or two.

use std::path::PathBuf;
use std::sync::atomic::AtomicBool;

use super::CliError;
use super::report::{Progress, Stages};
use super::values::{folder_of, open_picture, parse_msaa, parse_size, use_shader};
use crate::output::ImageFormat;
use crate::render::shaders::CustomShader;
use crate::render::{Gpu, GpuCache};
use crate::scene::Scene;

#[derive(clap::Args, Debug)]
pub struct SweepArgs {
    /// Scene file (JSON); without it, the course's scene.
    #[arg(long, value_name = "FILE.json", conflicts_with = "from")]
    pub scene: Option<PathBuf>,
    /// Render again the sweep and scene a lightbench sheet carries (--vary, --cell and --msaa
    /// given as well replace the stored ones).
    #[arg(long, value_name = "SHEET.png")]
    pub from: Option<PathBuf>,
    /// With --from: draw with the shader the picture carries, read the files its scene names
    /// outside its folder, and draw a capture of any cost (a picture may come from anyone:
    /// without this, the built-in shader draws, and the others are refused with what to do).
    #[arg(long, requires = "from")]
    pub trust_picture: bool,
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

/// The sweep a command asks for, with its base scene and folder, and the shader a sheet given
/// with --from carries where the user trusts it: flags first, then what the sheet stored,
/// then the defaults.
pub(super) fn sweep_spec(
    args: &SweepArgs,
) -> Result<
    (
        Scene,
        PathBuf,
        crate::sweep::SweepSpec,
        Option<CustomShader>,
    ),
    CliError,
> {
    use crate::sweep::{SweepSpec, Vary};
    if args.vary.len() > 2 {
        return Err(CliError::Usage(format!(
            "at most two --vary (across and down), got {}",
            args.vary.len()
        )));
    }
    let mut shader = None;
    let (scene, base_dir, stored) = match (&args.scene, &args.from) {
        (Some(path), _) => (Scene::load(path)?, folder_of(path), None),
        (None, Some(sheet)) => {
            // A sheet's cost is its cells', checked with the spec.
            let metadata = open_picture(sheet, args.trust_picture, true)?;
            let Some(spec) = metadata.sweep else {
                return Err(CliError::Usage(format!(
                    "{}: a capture, not a sweep sheet; render it with `lightbench render --from`",
                    sheet.display()
                )));
            };
            shader = metadata.shader;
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
    Ok((scene, base_dir, spec, shader))
}

pub(super) fn sweep(args: &SweepArgs) -> Result<(), CliError> {
    // Fail on a bad output name before any work is done.
    if ImageFormat::from_path(&args.out, 90)? != ImageFormat::Png {
        return Err(CliError::Usage(format!(
            "a sheet is written as PNG, which carries its sweep and scene; got {}",
            args.out.display()
        )));
    }
    let (scene, base_dir, spec, stored_shader) = sweep_spec(args)?;
    let mut stages = Stages::new();
    let gpu = Gpu::new()?;
    stages.done("device");

    let jobs = args
        .jobs
        .map_or_else(crate::sweep::default_jobs, |j| j as usize);
    let mut progress = Progress::on_terminal();
    let cache = GpuCache::new(&gpu.device, &gpu.queue);
    use_shader(&cache, None, stored_shader, spec.msaa, &scene)?;
    let sheet = crate::guard::at_once(crate::picture::write_sweep(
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
            pace: crate::guard::Pace::never(),
        },
    ));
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
