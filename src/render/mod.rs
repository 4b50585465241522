//! The one renderer: draws a [`Scene`] into a [`Target`] it is given. Pipelines, meshes and
//! textures are made once and reused; a change of lighting only rewrites uniforms.

mod gpu;
mod target;
pub mod uniforms;

use std::collections::HashMap;
use std::path::Path;

use wgpu::util::DeviceExt;

use crate::assets::{TextureError, TextureSource};
use crate::mesh;
use crate::scene::{Material, NormalSource, Object, Scene, Shape};

pub use gpu::Gpu;
pub use target::{COLOR_FORMAT, DEPTH_FORMAT, Target, padded_row_bytes, read_pixels};
use uniforms::{FrameUniform, ObjectUniform};

/// The scene shader, built into the binary.
pub const SCENE_WGSL: &str = include_str!("../../shaders/scene.wgsl");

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
    #[error("the GPU failed: {0}")]
    Gpu(String),
}

/// How many GPU resources the renderer has made since it was created. A change of lighting must
/// leave every count as it was.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct ResourceCounts {
    pub pipelines: u32,
    pub meshes: u32,
    pub textures: u32,
    pub bind_groups: u32,
}

/// What identifies a mesh: two objects with equal keys share one vertex buffer.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
struct MeshKey {
    shape: [u32; 3],
    kind: u8,
    segments: [u32; 2],
    normals: NormalSource,
}

impl MeshKey {
    fn of(object: &Object, normals: NormalSource) -> MeshKey {
        let (kind, dims) = match object.shape {
            Shape::Plane { size } => (0, [size[0], size[1], 0.0]),
            Shape::Sphere { radius } => (1, [radius, 0.0, 0.0]),
            Shape::Torus {
                major_radius,
                minor_radius,
            } => (2, [major_radius, minor_radius, 0.0]),
        };
        MeshKey {
            shape: dims.map(f32::to_bits),
            kind,
            segments: object.segments,
            normals,
        }
    }
}

struct GpuMesh {
    vertices: wgpu::Buffer,
    indices: wgpu::Buffer,
    index_count: u32,
}

/// One scene object's uniforms and bindings, kept by its index in the scene.
struct GpuObject {
    uniform: wgpu::Buffer,
    bind_group: wgpu::BindGroup,
    /// The texture bound in `bind_group` (None: the white placeholder).
    texture: Option<TextureSource>,
    mesh: MeshKey,
}

struct Pipelines {
    opaque: wgpu::RenderPipeline,
    transparent: wgpu::RenderPipeline,
}

pub struct Renderer {
    device: wgpu::Device,
    queue: wgpu::Queue,
    shader: wgpu::ShaderModule,
    pipeline_layout: wgpu::PipelineLayout,
    object_layout: wgpu::BindGroupLayout,
    frame_uniform: wgpu::Buffer,
    frame_bind_group: wgpu::BindGroup,
    sampler: wgpu::Sampler,
    white: wgpu::TextureView,
    /// By sample count.
    pipelines: HashMap<u32, Pipelines>,
    meshes: HashMap<MeshKey, GpuMesh>,
    textures: HashMap<TextureSource, wgpu::TextureView>,
    objects: Vec<GpuObject>,
    counts: ResourceCounts,
}

impl Renderer {
    pub fn new(device: &wgpu::Device, queue: &wgpu::Queue) -> Renderer {
        let shader = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("scene.wgsl"),
            source: wgpu::ShaderSource::Wgsl(SCENE_WGSL.into()),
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
            entries: &[uniform_entry(0, size_of::<FrameUniform>())],
        });
        let object_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("object"),
            entries: &[
                uniform_entry(0, size_of::<ObjectUniform>()),
                texture_entry(1),
                sampler_entry(2),
            ],
        });
        let pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("scene"),
            bind_group_layouts: &[Some(&frame_layout), Some(&object_layout)],
            immediate_size: 0,
        });
        let frame_uniform = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("frame uniform"),
            size: size_of::<FrameUniform>() as u64,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let frame_bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("frame"),
            layout: &frame_layout,
            entries: &[wgpu::BindGroupEntry {
                binding: 0,
                resource: frame_uniform.as_entire_binding(),
            }],
        });
        let sampler = device.create_sampler(&wgpu::SamplerDescriptor {
            label: Some("surface"),
            // s wraps (the seam of sphere and torus), t stops at the poles.
            address_mode_u: wgpu::AddressMode::Repeat,
            address_mode_v: wgpu::AddressMode::ClampToEdge,
            mag_filter: wgpu::FilterMode::Linear,
            min_filter: wgpu::FilterMode::Linear,
            mipmap_filter: wgpu::MipmapFilterMode::Linear,
            anisotropy_clamp: 8,
            ..Default::default()
        });
        let white = upload_texture(
            device,
            queue,
            &image::RgbaImage::from_pixel(1, 1, image::Rgba([255; 4])),
        );
        Renderer {
            device: device.clone(),
            queue: queue.clone(),
            shader,
            pipeline_layout,
            object_layout,
            frame_uniform,
            frame_bind_group,
            sampler,
            white,
            pipelines: HashMap::new(),
            meshes: HashMap::new(),
            textures: HashMap::new(),
            objects: Vec::new(),
            counts: ResourceCounts::default(),
        }
    }

    pub fn counts(&self) -> ResourceCounts {
        self.counts
    }

    /// Brings the GPU resources in line with `scene`: loads textures and builds meshes that are
    /// new, drops those no longer used, and writes every object's uniforms. Relative texture
    /// paths resolve against `base_dir`. On error the previous resources stay as they were.
    pub fn prepare(&mut self, scene: &Scene, base_dir: &Path) -> Result<(), RenderError> {
        // Load every new texture first, so a bad one changes nothing.
        let sources: Vec<Option<TextureSource>> = scene
            .objects
            .iter()
            .map(|o| match &o.material {
                Material::Texture(spec) => Some(TextureSource::resolve(spec, base_dir)),
                _ => None,
            })
            .collect();
        let max = self.device.limits().max_texture_dimension_2d;
        let mut loaded = Vec::new();
        for (object, source) in sources.iter().enumerate() {
            let Some(source) = source else { continue };
            if self.textures.contains_key(source) || loaded.iter().any(|(s, _)| s == source) {
                continue;
            }
            let image = source
                .load()
                .map_err(|source| RenderError::Texture { object, source })?;
            if image.width() > max || image.height() > max {
                return Err(RenderError::TextureTooLarge {
                    object,
                    path: source.to_string(),
                    width: image.width(),
                    height: image.height(),
                    max,
                });
            }
            loaded.push((source.clone(), image));
        }
        for (source, image) in loaded {
            let view = upload_texture(&self.device, &self.queue, &image);
            self.counts.textures += 1;
            self.textures.insert(source, view);
        }
        self.textures
            .retain(|source, _| sources.iter().flatten().any(|s| s == source));

        let keys: Vec<MeshKey> = scene
            .objects
            .iter()
            .map(|o| MeshKey::of(o, scene.normals))
            .collect();
        for (object, key) in scene.objects.iter().zip(&keys) {
            if !self.meshes.contains_key(key) {
                let mesh = mesh::object_mesh(object, scene.normals);
                self.meshes.insert(*key, upload_mesh(&self.device, &mesh));
                self.counts.meshes += 1;
            }
        }
        self.meshes.retain(|key, _| keys.contains(key));

        self.objects.truncate(scene.objects.len());
        for (i, object) in scene.objects.iter().enumerate() {
            let uniform = ObjectUniform::new(object, scene.color_space);
            let texture = sources[i].clone();
            let stale = self.objects.get(i).is_none_or(|o| o.texture != texture);
            if stale {
                let gpu = self.new_object(&uniform, texture, keys[i]);
                if i < self.objects.len() {
                    self.objects[i] = gpu;
                } else {
                    self.objects.push(gpu);
                }
            } else {
                let gpu = &mut self.objects[i];
                gpu.mesh = keys[i];
                self.queue
                    .write_buffer(&gpu.uniform, 0, bytemuck::bytes_of(&uniform));
            }
        }
        Ok(())
    }

    fn new_object(
        &mut self,
        uniform: &ObjectUniform,
        texture: Option<TextureSource>,
        mesh: MeshKey,
    ) -> GpuObject {
        let buffer = self
            .device
            .create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some("object uniform"),
                contents: bytemuck::bytes_of(uniform),
                usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            });
        let view = texture.as_ref().map_or(&self.white, |t| &self.textures[t]);
        let bind_group = self.device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("object"),
            layout: &self.object_layout,
            entries: &[
                wgpu::BindGroupEntry {
                    binding: 0,
                    resource: buffer.as_entire_binding(),
                },
                wgpu::BindGroupEntry {
                    binding: 1,
                    resource: wgpu::BindingResource::TextureView(view),
                },
                wgpu::BindGroupEntry {
                    binding: 2,
                    resource: wgpu::BindingResource::Sampler(&self.sampler),
                },
            ],
        });
        self.counts.bind_groups += 1;
        GpuObject {
            uniform: buffer,
            bind_group,
            texture,
            mesh,
        }
    }

    /// Makes the pipelines for `msaa` samples now, rather than at the first render.
    pub fn warm_up(&mut self, msaa: u32) {
        self.ensure_pipelines(msaa);
    }

    /// Makes the pipelines for `msaa` samples if they are not there yet.
    fn ensure_pipelines(&mut self, msaa: u32) {
        if self.pipelines.contains_key(&msaa) {
            return;
        }
        let make = |label, blend, depth_write_enabled| {
            self.device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
                label: Some(label),
                layout: Some(&self.pipeline_layout),
                vertex: wgpu::VertexState {
                    module: &self.shader,
                    entry_point: Some("vs_main"),
                    compilation_options: Default::default(),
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
                    module: &self.shader,
                    entry_point: Some("fs_main"),
                    compilation_options: Default::default(),
                    targets: &[Some(wgpu::ColorTargetState {
                        format: COLOR_FORMAT,
                        blend,
                        write_mask: wgpu::ColorWrites::ALL,
                    })],
                }),
                multiview_mask: None,
                cache: None,
            })
        };
        let pipelines = Pipelines {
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
        };
        self.counts.pipelines += 2;
        self.pipelines.insert(msaa, pipelines);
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
        self.ensure_pipelines(target.msaa);
        let frame = FrameUniform::new(scene, view);
        self.queue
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
        pass.set_bind_group(0, &self.frame_bind_group, &[]);

        // Opaque objects first; then the transparent ones over them, far to near.
        let eye = scene.camera.eye;
        let mut transparent: Vec<(f32, usize)> = Vec::new();
        let pipelines = &self.pipelines[&target.msaa];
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
        let mesh = &self.meshes[&object.mesh];
        pass.set_bind_group(1, &object.bind_group, &[]);
        pass.set_vertex_buffer(0, mesh.vertices.slice(..));
        pass.set_index_buffer(mesh.indices.slice(..), wgpu::IndexFormat::Uint32);
        pass.draw_indexed(0..mesh.index_count, 0, 0..1);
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
        Target::check_size(&self.device, width, height)?;
        self.guarded(|| Target::new(&self.device, width, height, msaa))
            .map_err(|cause| RenderError::Allocation {
                width,
                height,
                msaa,
                cause,
            })?
    }

    /// The largest texture side this device takes.
    pub fn max_texture_side(&self) -> u32 {
        self.device.limits().max_texture_dimension_2d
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
        let device = self.device.clone();
        let queue = self.queue.clone();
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
        crate::capture::unpremultiply(&mut image);
        Ok(image)
    }

    /// The target's image as rendered: premultiplied alpha.
    pub fn read_premultiplied(&self, target: &Target) -> Result<image::RgbaImage, RenderError> {
        self.guarded(|| read_pixels(&self.device, &self.queue, &target.color))
            .map_err(|e| RenderError::Gpu(format!("reading the image back: {e}")))?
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
        index_count: mesh.indices.len() as u32,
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
