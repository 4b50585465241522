//! The one renderer: draws a [`Scene`] into a [`Target`] it is given. What a device shares
//! (pipelines, meshes, textures: the [`GpuCache`]) is made once for every view; what one view
//! owns (its uniforms, a [`Renderer`]) is small. A change of lighting only rewrites uniforms.

mod gpu;
pub mod shaders;
mod target;
pub mod uniforms;

use std::collections::HashMap;
use std::path::Path;
use std::sync::{Arc, Mutex};

use wgpu::util::DeviceExt;

use crate::assets::{TextureError, TextureSource};
use crate::mesh::{self, MeshKey};
use crate::scene::{Material, NormalSource, Object, Scene};

pub use gpu::Gpu;
pub use target::{COLOR_FORMAT, DEPTH_FORMAT, Target, padded_row_bytes, read_pixels};
use uniforms::{FrameUniform, ObjectUniform};

/// The scene shader, built into the binary.
pub use shaders::SCENE_WGSL;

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
    #[error("objects[{object}].material.texture: {source}")]
    Texture { object: usize, source: TextureError },
    #[error(
        "objects[{object}].material.texture: {path} is {width}x{height}, larger than this device's {max}x{max}"
    )]
    TextureTooLarge {
        object: usize,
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
    #[error("the GPU failed: {0}")]
    Gpu(String),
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

struct GpuMesh {
    vertices: wgpu::Buffer,
    indices: wgpu::Buffer,
}

struct Pipelines {
    opaque: wgpu::RenderPipeline,
    transparent: wgpu::RenderPipeline,
}

/// A texture in the cache, and whether a view has used it yet (one made ahead of its first
/// use, by a scene being opened, is kept until then).
struct CachedTexture {
    view: Arc<wgpu::TextureView>,
    used: bool,
}

/// The scene shader's vertex entry point, and the one of the modes that light per vertex.
const VERTEX_ENTRY: &str = "vs_main";
const PER_VERTEX_ENTRY: &str = "vs_gouraud";

/// What a pair of scene pipelines is made for: the sample count, the number of lights that are
/// on (the shader's `LIGHT_COUNT`) and whether the mode lights per vertex.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
struct PipelineKey {
    msaa: u32,
    lights: u32,
    per_vertex: bool,
}

impl PipelineKey {
    fn of(scene: &Scene, msaa: u32) -> PipelineKey {
        PipelineKey {
            msaa,
            lights: uniforms::lights_on(scene),
            per_vertex: scene.shading.info().per_vertex,
        }
    }
}

/// What the cache holds that grows and shrinks with the scenes drawn.
#[derive(Default)]
struct Shared {
    /// By what they are made for.
    pipelines: HashMap<PipelineKey, Arc<Pipelines>>,
    meshes: HashMap<MeshKey, Arc<GpuMesh>>,
    textures: HashMap<TextureSource, CachedTexture>,
    counts: ResourceCounts,
}

/// What every view on one device shares, made once: the shader, the pipelines for each sample
/// count, meshes, textures and the sampler. Views ([`Renderer`]) hold it through an `Arc`; the
/// window's panes, its capture jobs and sweep workers all draw through one.
pub struct GpuCache {
    device: wgpu::Device,
    queue: wgpu::Queue,
    /// The scene shader: the built-in one, or a folder's ([`GpuCache::set_scene_shader`]).
    shader: std::sync::RwLock<SceneShader>,
    pipeline_layout: wgpu::PipelineLayout,
    frame_layout: wgpu::BindGroupLayout,
    object_layout: wgpu::BindGroupLayout,
    sampler: wgpu::Sampler,
    moving_sampler: wgpu::Sampler,
    repeat_sampler: wgpu::Sampler,
    moving_repeat_sampler: wgpu::Sampler,
    white: Arc<wgpu::TextureView>,
    /// The CPU meshes, shared with picking.
    cpu_meshes: mesh::Meshes,
    shared: Mutex<Shared>,
    /// The driver's compiled pipelines, kept between runs where the device can (Vulkan): a
    /// second start makes its pipelines faster than the first.
    pipeline_cache: Option<(wgpu::PipelineCache, std::path::PathBuf)>,
}

/// The scene shader in use and where it came from.
struct SceneShader {
    module: wgpu::ShaderModule,
    /// The vertex entry point of modes that light per vertex: `vs_gouraud`, or `vs_main` in a
    /// shader written before it (whose `vs_main` lights Gouraud's vertices itself).
    per_vertex_entry: &'static str,
    custom: Option<shaders::CustomShader>,
    /// Counts the changes: a view whose image was drawn with an older one draws again.
    generation: u64,
}

/// The folder lightbench keeps what it can make again in: `LIGHTBENCH_CACHE_DIR`, else
/// `$XDG_CACHE_HOME/lightbench`, else `~/.cache/lightbench`.
pub fn cache_dir() -> Option<std::path::PathBuf> {
    let var = |name| {
        std::env::var_os(name)
            .filter(|v| !v.is_empty())
            .map(std::path::PathBuf::from)
    };
    var("LIGHTBENCH_CACHE_DIR")
        .or_else(|| var("XDG_CACHE_HOME").map(|d| d.join("lightbench")))
        .or_else(|| var("HOME").map(|d| d.join(".cache/lightbench")))
}

/// The largest pipeline cache read back (lightbench's few pipelines take far less).
const MAX_PIPELINE_CACHE_BYTES: u64 = 64 << 20;

/// The device's pipeline cache, with what an earlier run saved for this adapter and driver.
fn open_pipeline_cache(device: &wgpu::Device) -> Option<(wgpu::PipelineCache, std::path::PathBuf)> {
    if !device.features().contains(wgpu::Features::PIPELINE_CACHE) {
        return None;
    }
    let key = wgpu::util::pipeline_cache_key(&device.adapter_info())?;
    let file = cache_dir()?.join(key);
    let data = crate::limits::read_file(&file, MAX_PIPELINE_CACHE_BYTES).ok();
    // SAFETY: the data is what `PipelineCache::get_data` returned in an earlier run, saved by
    // `save_pipeline_cache` under this adapter's cache key; wgpu checks its header (adapter,
    // driver, wgpu's format) and, with `fallback`, starts empty when it does not match.
    let cache = unsafe {
        device.create_pipeline_cache(&wgpu::PipelineCacheDescriptor {
            label: Some("lightbench pipelines"),
            data: data.as_deref(),
            fallback: true,
        })
    };
    Some((cache, file))
}

impl GpuCache {
    pub fn new(device: &wgpu::Device, queue: &wgpu::Queue) -> Arc<GpuCache> {
        GpuCache::with_meshes(device, queue, mesh::Meshes::default())
    }

    /// A cache whose CPU meshes are `meshes`: the ones read already are not read again.
    pub fn with_meshes(
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        meshes: mesh::Meshes,
    ) -> Arc<GpuCache> {
        let shader = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("scene.wgsl"),
            source: wgpu::ShaderSource::Wgsl(SCENE_WGSL.into()),
        });
        let shader = std::sync::RwLock::new(SceneShader {
            module: shader,
            per_vertex_entry: PER_VERTEX_ENTRY,
            custom: None,
            generation: 0,
        });
        let uniform_entry = |binding, size: usize| wgpu::BindGroupLayoutEntry {
            binding,
            visibility: wgpu::ShaderStages::VERTEX_FRAGMENT,
            ty: wgpu::BindingType::Buffer {
                ty: wgpu::BufferBindingType::Uniform,
                has_dynamic_offset: false,
                min_binding_size: wgpu::BufferSize::new(size as u64),
            },
            count: None,
        };
        let frame_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("frame"),
            entries: &[
                uniform_entry(0, size_of::<FrameUniform>()),
                sampler_entry(1),
                sampler_entry(2),
            ],
        });
        let object_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("object"),
            entries: &[
                uniform_entry(0, size_of::<ObjectUniform>()),
                texture_entry(1),
            ],
        });
        let pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("scene"),
            bind_group_layouts: &[Some(&frame_layout), Some(&object_layout)],
            immediate_size: 0,
        });
        let surface = wgpu::SamplerDescriptor {
            label: Some("surface"),
            // s wraps (the seam of sphere and torus), t stops at the poles.
            address_mode_u: wgpu::AddressMode::Repeat,
            address_mode_v: wgpu::AddressMode::ClampToEdge,
            mag_filter: wgpu::FilterMode::Linear,
            min_filter: wgpu::FilterMode::Linear,
            mipmap_filter: wgpu::MipmapFilterMode::Linear,
            anisotropy_clamp: 8,
            ..Default::default()
        };
        let sampler = device.create_sampler(&surface);
        // While the scene moves: the same, without the anisotropic taps (on a CPU rasteriser
        // they are a third of the frame where a floor is seen at a grazing angle).
        let moving = wgpu::SamplerDescriptor {
            label: Some("surface (moving)"),
            anisotropy_clamp: 1,
            ..surface.clone()
        };
        let moving_sampler = device.create_sampler(&moving);
        // A texture repeated wraps along t too.
        let repeat_sampler = device.create_sampler(&wgpu::SamplerDescriptor {
            label: Some("surface (repeated)"),
            address_mode_v: wgpu::AddressMode::Repeat,
            ..surface
        });
        let moving_repeat_sampler = device.create_sampler(&wgpu::SamplerDescriptor {
            label: Some("surface (repeated, moving)"),
            address_mode_v: wgpu::AddressMode::Repeat,
            ..moving
        });
        let white = upload_texture(
            device,
            queue,
            &image::RgbaImage::from_pixel(1, 1, image::Rgba([255; 4])),
        );
        Arc::new(GpuCache {
            device: device.clone(),
            queue: queue.clone(),
            shader,
            pipeline_layout,
            frame_layout,
            object_layout,
            sampler,
            moving_sampler,
            repeat_sampler,
            moving_repeat_sampler,
            white: Arc::new(white),
            cpu_meshes: meshes,
            shared: Mutex::new(Shared::default()),
            pipeline_cache: open_pipeline_cache(device),
        })
    }

    /// The pipeline cache, for other pipelines made on this device (the viewport's).
    pub fn pipeline_cache(&self) -> Option<&wgpu::PipelineCache> {
        self.pipeline_cache.as_ref().map(|(cache, _)| cache)
    }

    /// Writes the driver's compiled pipelines to the cache folder, for the next start; a
    /// failure only costs that start some time, so it is logged, not shown.
    pub fn save_pipeline_cache(&self) {
        let Some((cache, file)) = &self.pipeline_cache else {
            return;
        };
        let Some(data) = cache.get_data() else {
            return;
        };
        if std::fs::read(file).is_ok_and(|old| old == data) {
            return;
        }
        let written = file
            .parent()
            .map_or(Ok(()), std::fs::create_dir_all)
            .map_err(|e| e.to_string())
            .and_then(|()| crate::output::write_atomically(file, &data).map_err(|e| e.to_string()));
        if let Err(e) = written {
            log::warn!("cannot save the pipeline cache {}: {e}", file.display());
        }
    }

    pub fn device(&self) -> &wgpu::Device {
        &self.device
    }

    /// The meshes on the CPU, as picking and ray casts use them.
    pub fn queue(&self) -> &wgpu::Queue {
        &self.queue
    }

    pub fn meshes(&self) -> &mesh::Meshes {
        &self.cpu_meshes
    }

    fn shared(&self) -> std::sync::MutexGuard<'_, Shared> {
        self.shared.lock().unwrap_or_else(|p| p.into_inner())
    }

    /// What the cache has made so far (bind groups are the views' own: 0 here).
    pub fn counts(&self) -> ResourceCounts {
        self.shared().counts
    }

    /// The largest texture side this device takes.
    pub fn max_texture_side(&self) -> u32 {
        self.device.limits().max_texture_dimension_2d
    }

    /// Makes the pipelines for `msaa` samples and `scene`'s lights now, rather than at the
    /// first render.
    pub fn warm_up(&self, msaa: u32, scene: &Scene) {
        self.pipelines(PipelineKey::of(scene, msaa));
    }

    /// Whether the texture of `source` is on the device already.
    fn has_texture(&self, source: &TextureSource) -> bool {
        self.shared().textures.contains_key(source)
    }

    /// Puts a texture decoded elsewhere (a scene being opened checks its textures) on the
    /// device, replacing any it had for `source`, so drawing it decodes nothing again. Too
    /// large for the device: an error naming object `object`.
    pub fn add_texture(
        &self,
        object: usize,
        source: &TextureSource,
        image: &image::RgbaImage,
    ) -> Result<(), RenderError> {
        self.check_texture_size(object, source, image)?;
        // Replaces what was there: the file may have changed since; views bind the new one.
        self.keep_texture(source.clone(), image);
        Ok(())
    }

    /// Uploads `image` and keeps it as the texture of `source`.
    fn keep_texture(&self, source: TextureSource, image: &image::RgbaImage) {
        let view = Arc::new(upload_texture(&self.device, &self.queue, image));
        let mut shared = self.shared();
        shared.counts.textures += 1;
        shared
            .textures
            .insert(source, CachedTexture { view, used: false });
    }

    fn check_texture_size(
        &self,
        object: usize,
        source: &TextureSource,
        image: &image::RgbaImage,
    ) -> Result<(), RenderError> {
        let max = self.max_texture_side();
        if image.width() > max || image.height() > max {
            return Err(RenderError::TextureTooLarge {
                object,
                path: source.to_string(),
                width: image.width(),
                height: image.height(),
                max,
            });
        }
        Ok(())
    }

    /// The textures of `sources` (each with the object it is for), decoded and uploaded where
    /// they are new. Every new one is decoded before any is kept, so a bad one changes nothing.
    fn textures(
        &self,
        sources: &[(usize, Option<TextureSource>)],
    ) -> Result<Vec<Option<Arc<wgpu::TextureView>>>, RenderError> {
        let mut loaded: Vec<(TextureSource, image::RgbaImage)> = Vec::new();
        for (object, source) in sources {
            let (object, Some(source)) = (*object, source) else {
                continue;
            };
            if self.has_texture(source) || loaded.iter().any(|(s, _)| s == source) {
                continue;
            }
            // Decoded outside the lock: other views keep drawing meanwhile.
            let image = source
                .load()
                .map_err(|source| RenderError::Texture { object, source })?;
            self.check_texture_size(object, source, &image)?;
            loaded.push((source.clone(), image));
        }
        for (source, image) in loaded {
            self.keep_texture(source, &image);
        }
        let mut shared = self.shared();
        Ok(sources
            .iter()
            .map(|(_, source)| {
                let texture = shared.textures.get_mut(source.as_ref()?)?;
                texture.used = true;
                Some(texture.view.clone())
            })
            .collect())
    }

    /// The GPU mesh of `object` and its CPU model (for its parts), uploaded if it is new.
    fn mesh(
        &self,
        index: usize,
        object: &Object,
        normals: NormalSource,
        base_dir: &Path,
    ) -> Result<(Arc<GpuMesh>, Arc<mesh::Model>), RenderError> {
        let model = self
            .cpu_meshes
            .get(object, normals, base_dir)
            .map_err(|source| RenderError::Mesh {
                object: index,
                source,
            })?;
        let key = MeshKey::of(object, normals, base_dir);
        if let Some(mesh) = self.shared().meshes.get(&key) {
            return Ok((mesh.clone(), model));
        }
        let mesh = Arc::new(upload_mesh(&self.device, &model.mesh));
        let mut shared = self.shared();
        shared.counts.meshes += 1;
        Ok((shared.meshes.entry(key).or_insert(mesh).clone(), model))
    }

    /// Drops the meshes and textures no view holds any more.
    fn forget_unused(&self) {
        let mut shared = self.shared();
        shared.meshes.retain(|_, mesh| Arc::strong_count(mesh) > 1);
        shared
            .textures
            .retain(|_, t| !t.used || Arc::strong_count(&t.view) > 1);
    }

    /// The pipelines for `key`, made the first time they are asked for. The light count is a
    /// pipeline constant: the shader's light loop then has a fixed length, which a CPU
    /// rasteriser runs far faster than a loop of unknown length.
    fn pipelines(&self, key: PipelineKey) -> Arc<Pipelines> {
        if let Some(p) = self.shared().pipelines.get(&key) {
            return p.clone();
        }
        let shader = self.shader();
        let pipelines = Arc::new(self.make_pipelines(&shader.module, shader.per_vertex_entry, key));
        drop(shader);
        let mut shared = self.shared();
        // Two threads may have made them at once: the first kept wins, the count says so.
        if let Some(p) = shared.pipelines.get(&key) {
            return p.clone();
        }
        shared.counts.pipelines += 2;
        shared.pipelines.insert(key, pipelines.clone());
        pipelines
    }

    fn shader(&self) -> std::sync::RwLockReadGuard<'_, SceneShader> {
        self.shader.read().unwrap_or_else(|p| p.into_inner())
    }

    /// The scene shader drawn with, where it is not the built-in one.
    pub fn custom_shader(&self) -> Option<shaders::CustomShader> {
        self.shader().custom.clone()
    }

    /// Whether a scene shader other than the built-in one draws (no copy of its source).
    pub fn has_custom_shader(&self) -> bool {
        self.shader().custom.is_some()
    }

    /// How many times the scene shader has changed.
    pub fn shader_generation(&self) -> u64 {
        self.shader().generation
    }

    /// Draws with `custom`'s scene shader from now on (None: the built-in one). It is checked
    /// with naga and every pipeline in use is made with it first; on any error the shader in
    /// use stays, and the error says why. Made on the calling thread: call it off the UI's.
    pub fn set_scene_shader(
        &self,
        custom: Option<shaders::CustomShader>,
    ) -> Result<(), shaders::ShaderError> {
        let (file, source) = match &custom {
            Some(c) => (
                c.folder.join(shaders::SCENE_FILE).display().to_string(),
                c.source.as_str(),
            ),
            None => (shaders::SCENE_FILE.to_string(), SCENE_WGSL),
        };
        let checked = shaders::check(&file, source)?;
        let per_vertex_entry = if checked
            .entry_points
            .iter()
            .any(|e| e.name == PER_VERTEX_ENTRY)
        {
            PER_VERTEX_ENTRY
        } else {
            VERTEX_ENTRY
        };
        let keys: Vec<PipelineKey> = self.shared().pipelines.keys().copied().collect();
        let made = self.guarded(|| {
            let module = self
                .device
                .create_shader_module(wgpu::ShaderModuleDescriptor {
                    label: Some("scene.wgsl"),
                    source: wgpu::ShaderSource::Wgsl(source.into()),
                });
            let pipelines: HashMap<PipelineKey, Arc<Pipelines>> = keys
                .iter()
                .map(|&key| {
                    let made = self.make_pipelines(&module, per_vertex_entry, key);
                    (key, Arc::new(made))
                })
                .collect();
            (module, pipelines)
        });
        let (module, pipelines) = made.map_err(|message| shaders::ShaderError {
            file,
            at: None,
            message: format!("the GPU refuses it: {message}"),
        })?;
        let mut shader = self.shader.write().unwrap_or_else(|p| p.into_inner());
        let mut shared = self.shared();
        shared.counts.pipelines += 2 * pipelines.len() as u32;
        shared.pipelines = pipelines;
        shader.module = module;
        shader.per_vertex_entry = per_vertex_entry;
        shader.custom = custom;
        shader.generation += 1;
        Ok(())
    }

    /// The opaque and transparent pipelines of `module` for `key`; `per_vertex_entry` is its
    /// vertex entry point for modes that light per vertex.
    fn make_pipelines(
        &self,
        module: &wgpu::ShaderModule,
        per_vertex_entry: &'static str,
        key: PipelineKey,
    ) -> Pipelines {
        let PipelineKey {
            msaa,
            lights,
            per_vertex,
        } = key;
        let vertex_entry = if per_vertex {
            per_vertex_entry
        } else {
            VERTEX_ENTRY
        };
        let constants = [("LIGHT_COUNT", lights as f64)];
        let options = || wgpu::PipelineCompilationOptions {
            constants: &constants,
            ..Default::default()
        };
        let make = |label, blend, depth_write_enabled| {
            self.device
                .create_render_pipeline(&wgpu::RenderPipelineDescriptor {
                    label: Some(label),
                    layout: Some(&self.pipeline_layout),
                    vertex: wgpu::VertexState {
                        module,
                        entry_point: Some(vertex_entry),
                        compilation_options: options(),
                        buffers: &[Some(wgpu::VertexBufferLayout {
                            array_stride: size_of::<mesh::Vertex>() as u64,
                            step_mode: wgpu::VertexStepMode::Vertex,
                            attributes: &wgpu::vertex_attr_array![0 => Float32x3, 1 => Float32x3, 2 => Float32x2],
                        })],
                    },
                    primitive: wgpu::PrimitiveState {
                        front_face: wgpu::FrontFace::Ccw,
                        cull_mode: Some(wgpu::Face::Back),
                        ..Default::default()
                    },
                    depth_stencil: Some(wgpu::DepthStencilState {
                        format: DEPTH_FORMAT,
                        depth_write_enabled: Some(depth_write_enabled),
                        depth_compare: Some(wgpu::CompareFunction::Less),
                        stencil: Default::default(),
                        bias: Default::default(),
                    }),
                    multisample: wgpu::MultisampleState {
                        count: msaa,
                        ..Default::default()
                    },
                    fragment: Some(wgpu::FragmentState {
                        module,
                        entry_point: Some("fs_main"),
                        compilation_options: options(),
                        targets: &[Some(wgpu::ColorTargetState {
                            format: COLOR_FORMAT,
                            blend,
                            write_mask: wgpu::ColorWrites::ALL,
                        })],
                    }),
                    multiview_mask: None,
                    cache: self.pipeline_cache(),
                })
        };
        Pipelines {
            opaque: make("scene (opaque)", None, true),
            // Straight alpha "over": colour blends by alpha, coverage accumulates.
            transparent: make(
                "scene (transparent)",
                Some(wgpu::BlendState {
                    color: wgpu::BlendComponent {
                        src_factor: wgpu::BlendFactor::SrcAlpha,
                        dst_factor: wgpu::BlendFactor::OneMinusSrcAlpha,
                        operation: wgpu::BlendOperation::Add,
                    },
                    alpha: wgpu::BlendComponent {
                        src_factor: wgpu::BlendFactor::One,
                        dst_factor: wgpu::BlendFactor::OneMinusSrcAlpha,
                        operation: wgpu::BlendOperation::Add,
                    },
                }),
                false,
            ),
        }
    }

    /// Runs `work` with GPU out-of-memory and validation errors caught, as their message.
    fn guarded<T>(&self, work: impl FnOnce() -> T) -> Result<T, String> {
        let oom = self.device.push_error_scope(wgpu::ErrorFilter::OutOfMemory);
        let validation = self.device.push_error_scope(wgpu::ErrorFilter::Validation);
        let value = work();
        let validation = pollster::block_on(validation.pop());
        // Running out of memory comes first: validation errors follow from it.
        let errors = [pollster::block_on(oom.pop()), validation];
        match errors.into_iter().flatten().next() {
            Some(error) => Err(error_chain(&error)),
            None => Ok(value),
        }
    }
}

/// One scene object as one view draws it: its mesh and its parts, kept by its index.
struct GpuObject {
    mesh: Arc<GpuMesh>,
    parts: Vec<GpuPart>,
}

/// A range of an object's triangles drawn with one material: its uniforms and bindings.
struct GpuPart {
    indices: std::ops::Range<u32>,
    uniform: wgpu::Buffer,
    bind_group: wgpu::BindGroup,
    /// The texture bound in `bind_group` (the white placeholder for none), held so the cache
    /// keeps it while this view draws it.
    texture: Arc<wgpu::TextureView>,
}

/// One view of a scene: its frame uniform (camera and light) and its objects' uniforms, drawn
/// with the device's shared [`GpuCache`]. Each pane, capture and sweep worker has its own.
pub struct Renderer {
    cache: Arc<GpuCache>,
    frame_uniform: wgpu::Buffer,
    /// The frame uniform with the anisotropic sampler, and with the plain one for a frame
    /// drawn while moving.
    frame_bind_group: wgpu::BindGroup,
    moving_bind_group: wgpu::BindGroup,
    /// Whether the next renders are drawn while the scene moves (see [`Renderer::set_moving`]).
    moving: bool,
    objects: Vec<GpuObject>,
    bind_groups: u32,
}

impl Renderer {
    /// A view with a cache of its own (the command line, tests).
    pub fn new(device: &wgpu::Device, queue: &wgpu::Queue) -> Renderer {
        Renderer::on(&GpuCache::new(device, queue))
    }

    /// A view drawing with `cache`: its pipelines, meshes and textures are shared.
    pub fn on(cache: &Arc<GpuCache>) -> Renderer {
        let device = &cache.device;
        let frame_uniform = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("frame uniform"),
            size: size_of::<FrameUniform>() as u64,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let frame = |sampler, repeat_sampler| {
            device.create_bind_group(&wgpu::BindGroupDescriptor {
                label: Some("frame"),
                layout: &cache.frame_layout,
                entries: &[
                    wgpu::BindGroupEntry {
                        binding: 0,
                        resource: frame_uniform.as_entire_binding(),
                    },
                    wgpu::BindGroupEntry {
                        binding: 1,
                        resource: wgpu::BindingResource::Sampler(sampler),
                    },
                    wgpu::BindGroupEntry {
                        binding: 2,
                        resource: wgpu::BindingResource::Sampler(repeat_sampler),
                    },
                ],
            })
        };
        let frame_bind_group = frame(&cache.sampler, &cache.repeat_sampler);
        let moving_bind_group = frame(&cache.moving_sampler, &cache.moving_repeat_sampler);
        Renderer {
            cache: cache.clone(),
            frame_uniform,
            frame_bind_group,
            moving_bind_group,
            moving: false,
            objects: Vec::new(),
            bind_groups: 0,
        }
    }

    pub fn cache(&self) -> &Arc<GpuCache> {
        &self.cache
    }

    /// Whether the next renders are frames drawn while the scene moves: textures are then
    /// sampled without anisotropic filtering. Captures never are; the window's settled frame
    /// is not either.
    pub fn set_moving(&mut self, moving: bool) {
        self.moving = moving;
    }

    /// The shared cache's counts, with this view's bind groups.
    pub fn counts(&self) -> ResourceCounts {
        ResourceCounts {
            bind_groups: self.bind_groups,
            ..self.cache.counts()
        }
    }

    /// Whether [`Renderer::prepare`] of `scene` reads no mesh file: each is kept already (or
    /// known not to read). The window draws only such scenes, and reads files elsewhere.
    pub fn ready(&self, scene: &Scene, base_dir: &Path) -> bool {
        let meshes = &self.cache.cpu_meshes;
        scene
            .objects
            .iter()
            .all(|o| meshes.ready(o, scene.normals, base_dir))
    }

    /// Brings this view's GPU state in line with `scene`: meshes and textures that are new
    /// come from the cache (made there if no view has them), and every object's uniforms are
    /// written. Relative texture and mesh paths resolve against `base_dir`. On error the
    /// previous state stays as it was.
    pub fn prepare(&mut self, scene: &Scene, base_dir: &Path) -> Result<(), RenderError> {
        // Every mesh and texture first, so a bad one changes nothing.
        let mut meshes = Vec::with_capacity(scene.objects.len());
        let mut triangles = 0;
        for (i, object) in scene.objects.iter().enumerate() {
            let (gpu, model) = self.cache.mesh(i, object, scene.normals, base_dir)?;
            triangles += model.triangles();
            meshes.push((gpu, model));
        }
        let max = crate::limits::MAX_SCENE_TRIANGLES;
        if triangles > max {
            return Err(RenderError::TooManyTriangles { triangles, max });
        }
        // Each part's material: the file's over the object's where the object asks for it.
        let materials: Vec<Vec<Material>> = scene
            .objects
            .iter()
            .zip(&meshes)
            .map(|(object, (_, model))| {
                (0..model.parts.len())
                    .map(|part| model.part_material(part, object))
                    .collect()
            })
            .collect();
        let mut sources: Vec<(usize, Option<TextureSource>)> = Vec::new();
        for (i, parts) in materials.iter().enumerate() {
            for material in parts {
                sources.push((i, material.texture(base_dir)));
            }
        }
        let mut textures = self.cache.textures(&sources)?.into_iter();

        self.objects.truncate(scene.objects.len());
        for (i, ((object, (mesh, model)), parts)) in
            scene.objects.iter().zip(meshes).zip(materials).enumerate()
        {
            let mut old = match self.objects.get_mut(i) {
                Some(gpu) => std::mem::take(&mut gpu.parts),
                None => Vec::new(),
            };
            old.truncate(parts.len());
            let mut old = old.into_iter();
            let mut gpu_parts = Vec::with_capacity(parts.len());
            for (part, material) in model.parts.iter().zip(&parts) {
                let uniform = ObjectUniform::new(object, material, scene.color_space);
                let view = textures
                    .next()
                    .flatten()
                    .unwrap_or_else(|| self.cache.white.clone());
                // A texture replaced in the cache (opened again) is bound anew.
                match old.next() {
                    Some(mut kept) if Arc::ptr_eq(&kept.texture, &view) => {
                        self.cache.queue.write_buffer(
                            &kept.uniform,
                            0,
                            bytemuck::bytes_of(&uniform),
                        );
                        kept.indices = part.indices.clone();
                        gpu_parts.push(kept);
                    }
                    _ => gpu_parts.push(self.new_part(&uniform, view, part.indices.clone())),
                }
            }
            let gpu = GpuObject {
                mesh,
                parts: gpu_parts,
            };
            if i < self.objects.len() {
                self.objects[i] = gpu;
            } else {
                self.objects.push(gpu);
            }
        }
        self.cache.forget_unused();
        Ok(())
    }

    fn new_part(
        &mut self,
        uniform: &ObjectUniform,
        view: Arc<wgpu::TextureView>,
        indices: std::ops::Range<u32>,
    ) -> GpuPart {
        let cache = &self.cache;
        let buffer = cache
            .device
            .create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some("object uniform"),
                contents: bytemuck::bytes_of(uniform),
                usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            });
        let bind_group = cache.device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("object"),
            layout: &cache.object_layout,
            entries: &[
                wgpu::BindGroupEntry {
                    binding: 0,
                    resource: buffer.as_entire_binding(),
                },
                wgpu::BindGroupEntry {
                    binding: 1,
                    resource: wgpu::BindingResource::TextureView(&view),
                },
            ],
        });
        self.bind_groups += 1;
        GpuPart {
            indices,
            uniform: buffer,
            bind_group,
            texture: view,
        }
    }

    /// Records the drawing of `scene` into `target`. Call [`Renderer::prepare`] with the same
    /// scene first. Writes the frame uniform (camera and light) for this target's aspect.
    pub fn render(&mut self, scene: &Scene, target: &Target, encoder: &mut wgpu::CommandEncoder) {
        self.render_view(
            scene,
            target,
            &uniforms::View::whole(scene, target.width, target.height),
            encoder,
        );
    }

    /// As [`Renderer::render`] for a part of the view (a tile of a larger image).
    pub fn render_view(
        &mut self,
        scene: &Scene,
        target: &Target,
        view: &uniforms::View,
        encoder: &mut wgpu::CommandEncoder,
    ) {
        let frame = FrameUniform::new(scene, view);
        let pipelines = self.cache.pipelines(PipelineKey::of(scene, target.msaa));
        self.cache
            .queue
            .write_buffer(&self.frame_uniform, 0, bytemuck::bytes_of(&frame));

        // Cleared premultiplied, so "over" blending keeps the whole image premultiplied;
        // `read` turns it back into straight alpha.
        let [r, g, b, a] = scene.background.to_unit().map(f64::from);
        let (r, g, b) = (r * a, g * a, b * a);
        let (color, depth) = target.attachments(wgpu::Color { r, g, b, a });
        let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("scene"),
            color_attachments: &[Some(color)],
            depth_stencil_attachment: Some(depth),
            timestamp_writes: None,
            occlusion_query_set: None,
            multiview_mask: None,
        });
        let frame = if self.moving {
            &self.moving_bind_group
        } else {
            &self.frame_bind_group
        };
        pass.set_bind_group(0, frame, &[]);

        // Opaque objects first; then the transparent ones over them, far to near.
        let eye = scene.camera.eye;
        let mut transparent: Vec<(f32, usize)> = Vec::new();
        pass.set_pipeline(&pipelines.opaque);
        for (i, object) in scene.objects.iter().enumerate().filter(|(_, o)| o.visible) {
            if object.opacity < 1.0 {
                transparent.push((object.position.distance_squared(eye), i));
            } else {
                self.draw(&mut pass, i);
            }
        }
        transparent.sort_by(|a, b| b.0.total_cmp(&a.0));
        pass.set_pipeline(&pipelines.transparent);
        for (_, i) in transparent {
            self.draw(&mut pass, i);
        }
    }

    fn draw(&self, pass: &mut wgpu::RenderPass<'_>, index: usize) {
        let Some(object) = self.objects.get(index) else {
            log::warn!("object {index} was not prepared; skipped");
            return;
        };
        let mesh = &object.mesh;
        pass.set_vertex_buffer(0, mesh.vertices.slice(..));
        pass.set_index_buffer(mesh.indices.slice(..), wgpu::IndexFormat::Uint32);
        for part in &object.parts {
            pass.set_bind_group(1, &part.bind_group, &[]);
            pass.draw_indexed(part.indices.clone(), 0, 0..1);
        }
    }

    /// Renders `scene` at `width`×`height` and reads the image back: the whole headless path.
    pub fn render_image(
        &mut self,
        scene: &Scene,
        base_dir: &Path,
        width: u32,
        height: u32,
        msaa: u32,
    ) -> Result<image::RgbaImage, RenderError> {
        self.prepare(scene, base_dir)?;
        let target = self.new_target(width, height, msaa)?;
        self.submit_render(scene, &target)?;
        self.read(&target)
    }

    /// A target on this renderer's device; GPU out-of-memory is an error, not a panic.
    pub fn new_target(&self, width: u32, height: u32, msaa: u32) -> Result<Target, RenderError> {
        let device = &self.cache.device;
        Target::check_size(device, width, height)?;
        self.cache
            .guarded(|| Target::new(device, width, height, msaa))
            .map_err(|cause| RenderError::Allocation {
                width,
                height,
                msaa,
                cause,
            })?
    }

    /// The largest texture side this device takes.
    pub fn max_texture_side(&self) -> u32 {
        self.cache.max_texture_side()
    }

    /// Renders into `target` and waits for the GPU.
    pub fn submit_render(&mut self, scene: &Scene, target: &Target) -> Result<(), RenderError> {
        self.submit_render_view(
            scene,
            target,
            &uniforms::View::whole(scene, target.width, target.height),
        )
    }

    /// As [`Renderer::submit_render`] for a part of the view (a tile of a capture).
    pub fn submit_render_view(
        &mut self,
        scene: &Scene,
        target: &Target,
        view: &uniforms::View,
    ) -> Result<(), RenderError> {
        let device = self.cache.device.clone();
        let queue = self.cache.queue.clone();
        let scope = device.push_error_scope(wgpu::ErrorFilter::Validation);
        let mut encoder = device.create_command_encoder(&Default::default());
        self.render_view(scene, target, view, &mut encoder);
        queue.submit([encoder.finish()]);
        if let Some(error) = pollster::block_on(scope.pop()) {
            return Err(RenderError::Gpu(error_chain(&error)));
        }
        device
            .poll(wgpu::PollType::wait_indefinitely())
            .map_err(|e| RenderError::Gpu(e.to_string()))?;
        Ok(())
    }

    /// The target's image with straight alpha, as files want it.
    pub fn read(&self, target: &Target) -> Result<image::RgbaImage, RenderError> {
        let mut image = self.read_premultiplied(target)?;
        unpremultiply(&mut image);
        Ok(image)
    }

    /// The target's image as rendered: premultiplied alpha.
    pub fn read_premultiplied(&self, target: &Target) -> Result<image::RgbaImage, RenderError> {
        let cache = &self.cache;
        cache
            .guarded(|| read_pixels(&cache.device, &cache.queue, &target.color))
            .map_err(|e| RenderError::Gpu(format!("reading the image back: {e}")))?
    }
}

/// The renderer's images hold premultiplied colour (the background is cleared premultiplied and
/// blending is "over"); files want straight alpha.
pub fn unpremultiply(pixels: &mut [u8]) {
    for p in pixels.chunks_exact_mut(4) {
        let a = p[3] as u32;
        if a == 0 {
            p[..3].fill(0);
        } else if a < 255 {
            for c in &mut p[..3] {
                *c = ((*c as u32 * 255 + a / 2) / a).min(255) as u8;
            }
        }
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

fn upload_mesh(device: &wgpu::Device, mesh: &mesh::Mesh) -> GpuMesh {
    GpuMesh {
        vertices: device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("mesh vertices"),
            contents: bytemuck::cast_slice(&mesh.vertices),
            usage: wgpu::BufferUsages::VERTEX,
        }),
        indices: device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("mesh indices"),
            contents: bytemuck::cast_slice(&mesh.indices),
            usage: wgpu::BufferUsages::INDEX,
        }),
    }
}

/// Uploads an RGBA8 image with its full mip chain (filtered on the CPU) as stored bytes; the
/// shader decodes sRGB when the scene lights in linear.
fn upload_texture(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    image: &image::RgbaImage,
) -> wgpu::TextureView {
    let levels = 32 - image.width().max(image.height()).leading_zeros();
    let texture = device.create_texture(&wgpu::TextureDescriptor {
        label: Some("surface texture"),
        size: wgpu::Extent3d {
            width: image.width(),
            height: image.height(),
            depth_or_array_layers: 1,
        },
        mip_level_count: levels,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format: wgpu::TextureFormat::Rgba8Unorm,
        usage: wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_DST,
        view_formats: &[],
    });
    let mut level_image = std::borrow::Cow::Borrowed(image);
    for level in 0..levels {
        if level > 0 {
            let (w, h) = (
                (level_image.width() / 2).max(1),
                (level_image.height() / 2).max(1),
            );
            level_image = std::borrow::Cow::Owned(image::imageops::resize(
                level_image.as_ref(),
                w,
                h,
                image::imageops::FilterType::Triangle,
            ));
        }
        let (w, h) = level_image.dimensions();
        queue.write_texture(
            wgpu::TexelCopyTextureInfo {
                texture: &texture,
                mip_level: level,
                origin: wgpu::Origin3d::ZERO,
                aspect: wgpu::TextureAspect::All,
            },
            level_image.as_raw(),
            wgpu::TexelCopyBufferLayout {
                offset: 0,
                bytes_per_row: Some(4 * w),
                rows_per_image: Some(h),
            },
            wgpu::Extent3d {
                width: w,
                height: h,
                depth_or_array_layers: 1,
            },
        );
    }
    texture.create_view(&Default::default())
}
