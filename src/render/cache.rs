//! What every view on one device shares, made once: the pipelines (from
//! [`ScenePipelines`]), meshes, textures, samplers and bind group layouts. Views
//! ([`super::Renderer`]) hold it through an `Arc`; the window's panes, its capture jobs and
//! sweep workers all draw through one.

use std::collections::HashMap;
use std::path::Path;
use std::sync::{Arc, Mutex};

use super::decode::{Decoded, decode};
use super::pipelines::{PipelineKey, Pipelines, ScenePipelines};
use super::uniforms::ShadowPassUniform;
use super::{RenderError, ResourceCounts, guarded, interface, shaders};
use crate::mesh::{self, MeshKey, Model};
use crate::relief::ReliefMap;
use crate::scene::{NormalSource, Object, Role, Scene, TextureSource};

pub(super) struct GpuMesh {
    pub(super) vertices: wgpu::Buffer,
    pub(super) indices: wgpu::Buffer,
}

/// A texture in the cache, and whether a view has used it yet (one made ahead of its first
/// use, by a scene being opened, is kept until then).
struct CachedTexture {
    view: Arc<wgpu::TextureView>,
    used: bool,
    /// A relief map's CPU copy, held while its texture is (the inspector reads the same one).
    _relief: Option<Arc<ReliefMap>>,
}

/// What the cache holds that grows and shrinks with the scenes drawn.
#[derive(Default)]
struct Shared {
    meshes: HashMap<MeshKey, Arc<GpuMesh>>,
    textures: HashMap<(TextureSource, Role), CachedTexture>,
    counts: ResourceCounts,
}

/// A texture a view draws: the object it is for, where it lives, what it is read as, and the
/// model of the mesh file whose material names it (an image inside that file is decoded from
/// the bytes the file was read with).
pub(super) struct TextureUse {
    pub(super) object: usize,
    pub(super) source: Option<TextureSource>,
    pub(super) role: Role,
    pub(super) file: Option<Arc<Model>>,
}

/// What every view on one device shares, made once: the shader's pipelines, meshes, textures
/// and the samplers.
pub struct GpuCache {
    pub(super) device: wgpu::Device,
    pub(super) queue: wgpu::Queue,
    pipelines: ScenePipelines,
    pub(super) frame_layout: wgpu::BindGroupLayout,
    pub(super) object_layout: wgpu::BindGroupLayout,
    pub(super) sampler: wgpu::Sampler,
    pub(super) moving_sampler: wgpu::Sampler,
    pub(super) repeat_sampler: wgpu::Sampler,
    pub(super) moving_repeat_sampler: wgpu::Sampler,
    pub(super) white: Arc<wgpu::TextureView>,
    /// The relief map of an object without one: it bends nothing.
    pub(super) flat: Arc<wgpu::TextureView>,
    /// Shadow maps: the comparison sampler that reads them, the layout of one layer's pass
    /// uniform, and the pipeline that draws them (made the first time a light casts shadows).
    pub(super) shadow_sampler: wgpu::Sampler,
    pub(super) shadow_pass_layout: wgpu::BindGroupLayout,
    shadow_pipeline: std::sync::OnceLock<wgpu::RenderPipeline>,
    /// The CPU meshes, shared with picking.
    pub(super) cpu_meshes: mesh::Meshes,
    shared: Mutex<Shared>,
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
        let frame_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("frame"),
            entries: &interface::layout_entries(&interface::FRAME),
        });
        let shadow_pass_layout =
            device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
                label: Some("shadow pass"),
                entries: &[wgpu::BindGroupLayoutEntry {
                    binding: 0,
                    visibility: wgpu::ShaderStages::VERTEX_FRAGMENT,
                    ty: wgpu::BindingType::Buffer {
                        ty: wgpu::BufferBindingType::Uniform,
                        has_dynamic_offset: true,
                        min_binding_size: wgpu::BufferSize::new(
                            size_of::<ShadowPassUniform>() as u64
                        ),
                    },
                    count: None,
                }],
            });
        let object_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("object"),
            entries: &interface::layout_entries(&interface::OBJECT),
        });
        let pipelines = ScenePipelines::new(device, [&frame_layout, &object_layout]);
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
        let shadow_sampler = device.create_sampler(&wgpu::SamplerDescriptor {
            label: Some("shadow maps"),
            compare: Some(wgpu::CompareFunction::LessEqual),
            ..Default::default()
        });
        let white = upload_texture(
            device,
            queue,
            &[image::RgbaImage::from_pixel(1, 1, image::Rgba([255; 4]))],
        );
        let flat = upload_relief(device, queue, &ReliefMap::flat());
        Arc::new(GpuCache {
            device: device.clone(),
            queue: queue.clone(),
            pipelines,
            frame_layout,
            object_layout,
            sampler,
            moving_sampler,
            repeat_sampler,
            moving_repeat_sampler,
            white: Arc::new(white),
            flat: Arc::new(flat),
            shadow_sampler,
            shadow_pass_layout,
            shadow_pipeline: std::sync::OnceLock::new(),
            cpu_meshes: meshes,
            shared: Mutex::new(Shared::default()),
        })
    }

    /// The pipeline cache, for other pipelines made on this device (the viewport's).
    pub fn pipeline_cache(&self) -> Option<&wgpu::PipelineCache> {
        self.pipelines.pipeline_cache()
    }

    /// Writes the driver's compiled pipelines to the cache folder, for the next start.
    pub fn save_pipeline_cache(&self) {
        self.pipelines.save_cache();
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
        ResourceCounts {
            pipelines: self.pipelines.count(),
            ..self.shared().counts
        }
    }

    /// The largest texture side this device takes.
    pub fn max_texture_side(&self) -> u32 {
        self.device.limits().max_texture_dimension_2d
    }

    /// Makes the pipelines for `msaa` samples and `scene`'s lights now, rather than at the
    /// first render.
    pub fn warm_up(&self, msaa: u32, scene: &Scene) {
        let relief = scene.objects.iter().any(|o| o.material.relief.is_some());
        self.pipelines
            .get(PipelineKey::of(scene, msaa, super::Pixels::Display, relief));
    }

    /// Whether the texture of `source` read as `role` is on the device already.
    fn has_texture(&self, source: &TextureSource, role: Role) -> bool {
        self.shared().textures.contains_key(&(source.clone(), role))
    }

    /// Puts a texture decoded elsewhere (a scene being opened checks its textures) on the
    /// device, replacing any it had for `source` read as `role`, so drawing it decodes nothing
    /// again. Too large for the device: an error naming object `object`.
    pub fn add_texture(
        &self,
        object: usize,
        source: &TextureSource,
        role: Role,
        decoded: &Decoded,
    ) -> Result<(), RenderError> {
        self.check_texture_size(object, source, role, decoded)?;
        // Replaces what was there: the file may have changed since; views bind the new one.
        self.keep_texture(object, source.clone(), role, decoded)
    }

    /// Uploads `decoded` and keeps it as the texture of `source` (object `object`'s): where
    /// the GPU has no memory for it, an error that says how much it needed.
    fn keep_texture(
        &self,
        object: usize,
        source: TextureSource,
        role: Role,
        decoded: &Decoded,
    ) -> Result<(), RenderError> {
        let view = self
            .guarded(|| match decoded {
                Decoded::Colour(levels) => upload_texture(&self.device, &self.queue, levels),
                Decoded::Relief(map) => upload_relief(&self.device, &self.queue, map),
            })
            .map_err(|cause| RenderError::GpuMemory {
                what: format!("objects[{object}].material.{} ({source})", role.field()),
                bytes: decoded.gpu_bytes(),
                cause,
            })?;
        let view = Arc::new(view);
        let mut shared = self.shared();
        shared.counts.textures += 1;
        shared.textures.insert(
            (source, role),
            CachedTexture {
                view,
                used: false,
                _relief: match decoded {
                    Decoded::Relief(map) => Some(map.clone()),
                    Decoded::Colour(_) => None,
                },
            },
        );
        Ok(())
    }

    fn check_texture_size(
        &self,
        object: usize,
        source: &TextureSource,
        role: Role,
        decoded: &Decoded,
    ) -> Result<(), RenderError> {
        let max = self.max_texture_side();
        let (width, height) = decoded.dimensions();
        if width > max || height > max {
            return Err(RenderError::TextureTooLarge {
                object,
                field: role.field(),
                path: source.to_string(),
                width,
                height,
                max,
            });
        }
        Ok(())
    }

    /// The textures of `sources` (each with the object it is for), decoded and uploaded where
    /// they are new. Every new one is decoded before any is kept, so a bad one changes nothing.
    pub(super) fn textures(
        &self,
        sources: &[TextureUse],
    ) -> Result<Vec<Option<Arc<wgpu::TextureView>>>, RenderError> {
        let mut loaded: Vec<(usize, TextureSource, Role, Decoded)> = Vec::new();
        for TextureUse {
            object,
            source,
            role,
            file,
        } in sources
        {
            let (object, role, Some(source)) = (*object, *role, source) else {
                continue;
            };
            if self.has_texture(source, role)
                || loaded.iter().any(|(_, s, r, _)| s == source && *r == role)
            {
                continue;
            }
            // Decoded outside the lock: other views keep drawing meanwhile.
            let decoded =
                decode(source, role, file.as_deref()).map_err(|source| RenderError::Texture {
                    object,
                    field: role.field(),
                    source,
                })?;
            self.check_texture_size(object, source, role, &decoded)?;
            loaded.push((object, source.clone(), role, decoded));
        }
        for (object, source, role, decoded) in loaded {
            self.keep_texture(object, source, role, &decoded)?;
        }
        let mut shared = self.shared();
        Ok(sources
            .iter()
            .map(|TextureUse { source, role, .. }| {
                let texture = shared.textures.get_mut(&(source.clone()?, *role))?;
                texture.used = true;
                Some(texture.view.clone())
            })
            .collect())
    }

    /// The GPU mesh of `object` and its CPU model (for its parts), uploaded if it is new.
    pub(super) fn mesh(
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
        let mesh = upload_mesh(&self.device, &self.queue, &model.mesh).map_err(|cause| {
            RenderError::GpuMemory {
                what: format!("objects[{index}]'s mesh"),
                bytes: model.mesh.gpu_bytes(),
                cause,
            }
        })?;
        let mesh = Arc::new(mesh);
        let mut shared = self.shared();
        shared.counts.meshes += 1;
        Ok((shared.meshes.entry(key).or_insert(mesh).clone(), model))
    }

    /// Drops the meshes and textures no view holds any more.
    pub(super) fn forget_unused(&self) {
        let mut shared = self.shared();
        shared.meshes.retain(|_, mesh| Arc::strong_count(mesh) > 1);
        shared
            .textures
            .retain(|_, t| !t.used || Arc::strong_count(&t.view) > 1);
    }

    /// The pipelines for `key`, made the first time a view asks.
    pub(super) fn pipelines(&self, key: PipelineKey) -> Arc<Pipelines> {
        self.pipelines.get(key)
    }

    /// The scene shader drawn with, where it is not the built-in one.
    pub fn custom_shader(&self) -> Option<shaders::CustomShader> {
        self.pipelines.custom_shader()
    }

    /// Whether the scene shader can draw [`super::Pixels::Radiance`] (EXR captures): the
    /// built-in one can; one from the shader lab written before EXR captures cannot.
    pub fn draws_radiance(&self) -> bool {
        self.pipelines.draws_radiance()
    }

    /// Whether a scene shader other than the built-in one draws (no copy of its source).
    pub fn has_custom_shader(&self) -> bool {
        self.pipelines.has_custom_shader()
    }

    /// How many times the scene shader has changed.
    pub fn shader_generation(&self) -> u64 {
        self.pipelines.generation()
    }

    /// Draws with `custom`'s scene shader from now on (None: the built-in one); see
    /// [`ScenePipelines::set_scene_shader`].
    pub fn set_scene_shader(
        &self,
        custom: Option<shaders::CustomShader>,
    ) -> Result<(), shaders::ShaderError> {
        self.pipelines.set_scene_shader(custom)
    }

    /// Why the GPU refused the scene shader in use for a pipeline made after it was set (the
    /// built-in one draws since), once.
    pub fn take_shader_failure(&self) -> Option<shaders::ShaderError> {
        self.pipelines.take_failure()
    }

    /// The pipeline that draws a layer of a shadow map: depth only, both faces, with the
    /// built-in shader's `vs_shadow` and `fs_shadow` (a scene shader of the shader lab draws
    /// the scene, not the maps).
    pub(super) fn shadow_pipeline(&self) -> &wgpu::RenderPipeline {
        self.shadow_pipeline.get_or_init(|| {
            let device = &self.device;
            let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
                label: Some("scene.wgsl (shadow maps)"),
                source: wgpu::ShaderSource::Wgsl(shaders::SCENE_WGSL.into()),
            });
            let layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
                label: Some("shadow pass"),
                bind_group_layouts: &[
                    None,
                    Some(&self.object_layout),
                    Some(&self.shadow_pass_layout),
                ],
                immediate_size: 0,
            });
            device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
                label: Some("shadow map"),
                layout: Some(&layout),
                vertex: wgpu::VertexState {
                    module: &module,
                    entry_point: Some("vs_shadow"),
                    compilation_options: Default::default(),
                    buffers: &[Some(super::vertex_layout())],
                },
                // Both faces: an open mesh (the teapot's lid, a plane) casts from either side.
                primitive: wgpu::PrimitiveState::default(),
                depth_stencil: Some(wgpu::DepthStencilState {
                    format: super::SHADOW_FORMAT,
                    depth_write_enabled: Some(true),
                    depth_compare: Some(wgpu::CompareFunction::Less),
                    stencil: Default::default(),
                    bias: Default::default(),
                }),
                multisample: Default::default(),
                fragment: Some(wgpu::FragmentState {
                    module: &module,
                    entry_point: Some("fs_shadow"),
                    compilation_options: Default::default(),
                    targets: &[],
                }),
                multiview_mask: None,
                cache: self.pipeline_cache(),
            })
        })
    }

    /// Runs `work` with GPU out-of-memory and validation errors caught, as their message.
    pub(super) fn guarded<T>(&self, work: impl FnOnce() -> T) -> Result<T, String> {
        guarded(&self.device, work)
    }
}

/// Puts `mesh` on the device; where the GPU has no memory for it, wgpu's message (made and
/// filled apart: `create_buffer_init` panics on a buffer the device could not make).
fn upload_mesh(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    mesh: &mesh::Mesh,
) -> Result<GpuMesh, String> {
    let buffer = |label, contents: &[u8], usage| {
        let buffer = guarded(device, || {
            device.create_buffer(&wgpu::BufferDescriptor {
                label: Some(label),
                size: (contents.len() as u64).max(wgpu::COPY_BUFFER_ALIGNMENT),
                usage: usage | wgpu::BufferUsages::COPY_DST,
                mapped_at_creation: false,
            })
        })?;
        guarded(device, || queue.write_buffer(&buffer, 0, contents))?;
        Ok::<_, String>(buffer)
    };
    Ok(GpuMesh {
        vertices: buffer(
            "mesh vertices",
            bytemuck::cast_slice(&mesh.vertices),
            wgpu::BufferUsages::VERTEX,
        )?,
        indices: buffer(
            "mesh indices",
            bytemuck::cast_slice(&mesh.indices),
            wgpu::BufferUsages::INDEX,
        )?,
    })
}

/// Uploads a relief map: one level of half floats, read texel by texel by the shader.
fn upload_relief(device: &wgpu::Device, queue: &wgpu::Queue, map: &ReliefMap) -> wgpu::TextureView {
    let size = wgpu::Extent3d {
        width: map.width,
        height: map.height,
        depth_or_array_layers: 1,
    };
    let texture = device.create_texture(&wgpu::TextureDescriptor {
        label: Some("relief map"),
        size,
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format: wgpu::TextureFormat::Rgba16Float,
        usage: wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_DST,
        view_formats: &[],
    });
    queue.write_texture(
        wgpu::TexelCopyTextureInfo {
            texture: &texture,
            mip_level: 0,
            origin: wgpu::Origin3d::ZERO,
            aspect: wgpu::TextureAspect::All,
        },
        map.bytes(),
        wgpu::TexelCopyBufferLayout {
            offset: 0,
            bytes_per_row: Some(8 * map.width),
            rows_per_image: Some(map.height),
        },
        size,
    );
    texture.create_view(&Default::default())
}

/// Uploads an RGBA8 image's mip chain ([`super::decode::mip_chain`]: the image, then each
/// level below it) as stored bytes; the shader decodes sRGB when the scene lights in linear.
fn upload_texture(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    levels: &[image::RgbaImage],
) -> wgpu::TextureView {
    let (width, height) = levels.first().map_or((1, 1), |l| l.dimensions());
    let texture = device.create_texture(&wgpu::TextureDescriptor {
        label: Some("surface texture"),
        size: wgpu::Extent3d {
            width,
            height,
            depth_or_array_layers: 1,
        },
        mip_level_count: levels.len().max(1) as u32,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format: wgpu::TextureFormat::Rgba8Unorm,
        usage: wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_DST,
        view_formats: &[],
    });
    for (level, level_image) in levels.iter().enumerate() {
        let (w, h) = level_image.dimensions();
        queue.write_texture(
            wgpu::TexelCopyTextureInfo {
                texture: &texture,
                mip_level: level as u32,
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
