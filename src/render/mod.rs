//! The one renderer: draws a [`Scene`](crate::scene::Scene) into a [`Target`] it is given.
//! What a device shares (pipelines, meshes, textures: the [`GpuCache`], in `cache.rs`, its
//! pipelines in `pipelines.rs`) is made once for every view; what one view owns (its uniforms,
//! a [`Renderer`], in `renderer.rs`) is small. A change of lighting only rewrites uniforms.

mod cache;
mod decode;
mod gpu;
pub mod interface;
mod pipelines;
mod renderer;
pub mod shaders;
mod shadows;
mod target;
pub mod uniforms;

use crate::assets::TextureError;
use crate::mesh;

pub use cache::GpuCache;
pub use decode::{
    Decoded, PICTURE_JOB, answer_picture, decode, decode_off_page, decode_texture, relief_map,
    unpack_picture,
};
pub use gpu::Gpu;
pub use pipelines::cache_dir;
pub use renderer::{Renderer, unpremultiply};
/// The scene shader, built into the binary.
pub use shaders::SCENE_WGSL;
pub use shadows::ShadowMapDepths;
pub use target::{
    COLOR_FORMAT, DEPTH_FORMAT, Pixels, Target, padded_row_bytes, read_pixels, read_radiance,
};

#[derive(Debug, thiserror::Error)]
pub enum RenderError {
    #[error("no GPU adapter found for backends {backends}; adapters seen: {seen}")]
    NoAdapter { backends: String, seen: String },
    #[error("cannot open the GPU device {0}")]
    Device(String),
    #[error("impossible size {width}x{height}: each side must be 1 to {max} on this device")]
    Size { width: u32, height: u32, max: u32 },
    #[error(
        "cannot allocate a {width}x{height} image with MSAA {msaa} on this device ({cause}); try --msaa 1 or a smaller size"
    )]
    Allocation {
        width: u32,
        height: u32,
        msaa: u32,
        cause: String,
    },
    #[error("MSAA must be 1 or 4, got {0}")]
    Msaa(u32),
    /// `field`: the material's field that names it (`texture`, `normal_map`, `bump_map`).
    #[error("objects[{object}].material.{field}: {source}")]
    Texture {
        object: usize,
        field: &'static str,
        source: TextureError,
    },
    #[error(
        "objects[{object}].material.{field}: {path} is {width}x{height}, larger than this device's {max}x{max}"
    )]
    TextureTooLarge {
        object: usize,
        field: &'static str,
        path: String,
        width: u32,
        height: u32,
        max: u32,
    },
    #[error("objects[{object}].path: {source}")]
    Mesh {
        object: usize,
        source: mesh::MeshFileError,
    },
    #[error(
        "the scene's objects have {triangles} triangles in all, more than the {max} allowed; remove or simplify some"
    )]
    TooManyTriangles { triangles: u64, max: u64 },
    #[error(
        "a light's shadow map_size is {size}, larger than this device's {max}: lower the light's shadow.map_size"
    )]
    ShadowMapTooLarge { size: u32, max: u32 },
    #[error("the GPU failed: {0}")]
    Gpu(String),
    #[error(
        "the GPU has no memory for {what} ({} MiB): lower its segments, use a smaller file or remove objects ({cause})",
        .bytes.div_ceil(1 << 20)
    )]
    GpuMemory {
        what: String,
        bytes: u64,
        cause: String,
    },
    #[error(
        "a draw took longer than {seconds} s and was abandoned (a shader that loops? a smaller --size or --tile draws less at once; LIGHTBENCH_DRAW_SECONDS allows more)"
    )]
    TooSlow { seconds: u64 },
}

/// Waits for the GPU's work so far, at most [`crate::limits::draw_seconds`].
fn wait(device: &wgpu::Device) -> Result<(), RenderError> {
    let seconds = crate::limits::draw_seconds();
    match device.poll(wgpu::PollType::Wait {
        submission_index: None,
        timeout: Some(std::time::Duration::from_secs(seconds)),
    }) {
        Ok(_) => Ok(()),
        Err(wgpu::PollError::Timeout) => Err(RenderError::TooSlow { seconds }),
        Err(e) => Err(RenderError::Gpu(e.to_string())),
    }
}

/// How many GPU resources have been made: by the device's shared cache (pipelines, meshes,
/// textures) and by one view (its bind groups). A change of lighting must leave every count as
/// it was; four panes on one cache make one set of pipelines, meshes and textures.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct ResourceCounts {
    pub pipelines: u32,
    pub meshes: u32,
    pub textures: u32,
    pub bind_groups: u32,
}

/// The format of the shadow maps: depth as a float, read with a comparison.
pub const SHADOW_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;

/// A mesh's vertices as the scene shader and the shadow pass read them (`mesh::Vertex`).
fn vertex_layout() -> wgpu::VertexBufferLayout<'static> {
    const ATTRIBUTES: [wgpu::VertexAttribute; 4] = wgpu::vertex_attr_array![
        0 => Float32x3, 1 => Float32x3, 2 => Float32x2, 3 => Float32x4
    ];
    wgpu::VertexBufferLayout {
        array_stride: size_of::<mesh::Vertex>() as u64,
        step_mode: wgpu::VertexStepMode::Vertex,
        attributes: &ATTRIBUTES,
    }
}

/// A filterable 2D texture read by the fragment stage.
pub fn texture_entry(binding: u32) -> wgpu::BindGroupLayoutEntry {
    wgpu::BindGroupLayoutEntry {
        binding,
        visibility: wgpu::ShaderStages::FRAGMENT,
        ty: wgpu::BindingType::Texture {
            sample_type: wgpu::TextureSampleType::Float { filterable: true },
            view_dimension: wgpu::TextureViewDimension::D2,
            multisampled: false,
        },
        count: None,
    }
}

/// A filtering sampler for the fragment stage.
pub fn sampler_entry(binding: u32) -> wgpu::BindGroupLayoutEntry {
    wgpu::BindGroupLayoutEntry {
        binding,
        visibility: wgpu::ShaderStages::FRAGMENT,
        ty: wgpu::BindingType::Sampler(wgpu::SamplerBindingType::Filtering),
        count: None,
    }
}

/// wgpu's message on one line ("Validation Error Caused by: In ...").
fn error_chain(error: &wgpu::Error) -> String {
    error
        .to_string()
        .split_whitespace()
        .collect::<Vec<_>>()
        .join(" ")
}

/// GPU out-of-memory and validation errors, caught while they are open.
struct Scopes {
    oom: wgpu::ErrorScopeGuard,
    validation: wgpu::ErrorScopeGuard,
}

impl Scopes {
    fn push(device: &wgpu::Device) -> Scopes {
        Scopes {
            oom: device.push_error_scope(wgpu::ErrorFilter::OutOfMemory),
            validation: device.push_error_scope(wgpu::ErrorFilter::Validation),
        }
    }

    /// Closes the scopes now; what they caught comes once the GPU says (at once on wgpu's own
    /// backends, the desktop's and WebGL's; after the page yields on the browser's WebGPU).
    fn pop(self) -> impl std::future::Future<Output = Option<String>> {
        let validation = self.validation.pop();
        let oom = self.oom.pop();
        async move {
            let validation = validation.await;
            // Running out of memory comes first: validation errors follow from it.
            oom.await.or(validation).map(|e| error_chain(&e))
        }
    }
}

/// What `caught` says, where it is said at once. The browser's WebGPU says it only after the
/// page yields: the work goes on as if nothing was caught, and an error, if one comes, goes to
/// `late` then (for most work [`say_late`], the status line's).
fn now(
    caught: impl std::future::Future<Output = Option<String>> + 'static,
    late: impl FnOnce(String) + 'static,
) -> Option<String> {
    let late = |error: Option<String>| {
        if let Some(error) = error {
            late(error)
        }
    };
    crate::guard::now_or_later(caught, late).flatten()
}

/// GPU errors that came after the work that made them went on (the browser's WebGPU says them
/// only after the page yields; also those no scope caught there): the window shows them. The
/// desktop's wgpu says every error at once: there are none there.
static LATE: std::sync::Mutex<Vec<String>> = std::sync::Mutex::new(Vec::new());

/// Keeps `error` for the window to say ([`late_errors`]), and draws a frame to say it.
pub fn say_late(error: String) {
    log::warn!("the GPU said: {error}");
    LATE.lock().unwrap_or_else(|p| p.into_inner()).push(error);
    wake();
}

/// What draws the page's next frame, where a late error comes while it is still.
static WAKE: std::sync::OnceLock<Box<dyn Fn() + Send + Sync>> = std::sync::OnceLock::new();

fn wake() {
    if let Some(wake) = WAKE.get() {
        wake()
    }
}

/// Has the page say its late GPU errors: those no scope catches too (wgpu's own answer to them
/// ends the page), each with a frame drawn by `wake`.
#[cfg(target_arch = "wasm32")]
pub fn say_late_errors(device: &wgpu::Device, wake: impl Fn() + Send + Sync + 'static) {
    let _ = WAKE.set(Box::new(wake));
    device.on_uncaptured_error(std::sync::Arc::new(|error: wgpu::Error| {
        say_late(error_chain(&error))
    }));
}

/// The GPU errors said late since the last call, oldest first (see [`say_late`]).
pub fn late_errors() -> Vec<String> {
    std::mem::take(&mut *LATE.lock().unwrap_or_else(|p| p.into_inner()))
}

/// Runs `work` with GPU out-of-memory and validation errors caught, as their message (see
/// [`now`] for the browser's WebGPU: there an error comes in the status line, later).
pub fn guarded<T>(device: &wgpu::Device, work: impl FnOnce() -> T) -> Result<T, String> {
    guarded_else(device, work, say_late)
}

/// As [`guarded`], an error the browser's WebGPU says only later going to `late`.
fn guarded_else<T>(
    device: &wgpu::Device,
    work: impl FnOnce() -> T,
    late: impl FnOnce(String) + 'static,
) -> Result<T, String> {
    let scopes = Scopes::push(device);
    let value = work();
    match now(scopes.pop(), late) {
        Some(error) => Err(error),
        None => Ok(value),
    }
}
