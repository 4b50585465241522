//! One view of a scene: its frame uniform, its objects' uniforms and bind groups, drawn with the
//! device's shared [`GpuCache`]. Each pane, capture and sweep worker has its own.

use std::path::Path;
use std::sync::Arc;

use wgpu::util::DeviceExt;

use super::cache::{GpuMesh, TextureUse};
use super::pipelines::PipelineKey;
use super::shadows::{self, ShadowMapDepths, ShadowMaps};
use super::uniforms::{self, FrameUniform, ObjectUniform};
use super::{GpuCache, Pixels, RenderError, ResourceCounts, Target, read_pixels, read_radiance};
use crate::scene::Role;
use crate::scene::{Material, Scene};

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
    /// The texture and relief map bound in `bind_group` (the white and flat placeholders for
    /// none), held so the cache keeps them while this view draws them.
    texture: Arc<wgpu::TextureView>,
    relief: Arc<wgpu::TextureView>,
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
    shadows: ShadowMaps,
    /// The prepared scene's bounds (what a directional light's map is fitted to) and a hash of
    /// its geometry (what every map sees): a map is drawn again only when they or its light
    /// change.
    bounds: Option<crate::shadow::Bounds>,
    geometry: u64,
    /// Whether some part drawn has a relief map: its pipelines read maps.
    relief: bool,
}

/// The frame bind group (its uniform, the samplers, the shadow maps) with the anisotropic
/// sampler, and with the plain one for frames drawn while moving.
fn frame_bind_groups(
    cache: &GpuCache,
    frame_uniform: &wgpu::Buffer,
    shadows: &ShadowMaps,
) -> [wgpu::BindGroup; 2] {
    let frame = |sampler, repeat_sampler| {
        cache.device.create_bind_group(&wgpu::BindGroupDescriptor {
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
                wgpu::BindGroupEntry {
                    binding: 3,
                    resource: shadows.uniform().as_entire_binding(),
                },
                wgpu::BindGroupEntry {
                    binding: 4,
                    resource: wgpu::BindingResource::TextureView(shadows.array_view()),
                },
                wgpu::BindGroupEntry {
                    binding: 5,
                    resource: wgpu::BindingResource::Sampler(&cache.shadow_sampler),
                },
            ],
        })
    };
    [
        frame(&cache.sampler, &cache.repeat_sampler),
        frame(&cache.moving_sampler, &cache.moving_repeat_sampler),
    ]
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
        let shadows = ShadowMaps::new(cache);
        let [frame_bind_group, moving_bind_group] =
            frame_bind_groups(cache, &frame_uniform, &shadows);
        Renderer {
            cache: cache.clone(),
            frame_uniform,
            frame_bind_group,
            moving_bind_group,
            moving: false,
            objects: Vec::new(),
            bind_groups: 0,
            shadows,
            bounds: None,
            geometry: 0,
            relief: false,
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
        let models: Vec<Option<Arc<crate::mesh::Model>>> =
            meshes.iter().map(|(_, m)| Some(m.clone())).collect();
        let bounds = crate::shadow::scene_bounds(scene, &models);
        let geometry = {
            use std::hash::{Hash, Hasher};
            let mut hasher = std::collections::hash_map::DefaultHasher::new();
            for (object, (gpu, _)) in scene.objects.iter().zip(&meshes) {
                (object.visible, Arc::as_ptr(gpu) as usize).hash(&mut hasher);
                for x in object.world_from_object().to_cols_array() {
                    x.to_bits().hash(&mut hasher);
                }
            }
            hasher.finish()
        };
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
        // Whether a part drawn has a relief map: then the pipelines read maps.
        let reads_relief = scene
            .objects
            .iter()
            .zip(&materials)
            .any(|(o, parts)| o.visible && parts.iter().any(|m| m.relief.is_some()));
        let mut sources: Vec<TextureUse> = Vec::new();
        for (i, ((object, (_, model)), parts)) in scene
            .objects
            .iter()
            .zip(&meshes)
            .zip(&materials)
            .enumerate()
        {
            for (part, material) in parts.iter().enumerate() {
                let file = model
                    .uses_file_material(part, object)
                    .then(|| model.clone());
                // Two a part: its colour texture and its relief map.
                sources.push(TextureUse {
                    object: i,
                    source: material.texture(base_dir),
                    role: Role::Colour,
                    file: file.clone(),
                });
                let relief = material.relief.as_ref();
                sources.push(TextureUse {
                    object: i,
                    source: relief.map(|r| r.source(base_dir)),
                    role: relief.map_or(Role::Colour, |r| r.kind.role()),
                    file,
                });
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
                let relief = textures
                    .next()
                    .flatten()
                    .unwrap_or_else(|| self.cache.flat.clone());
                // A texture replaced in the cache (opened again) is bound anew.
                match old.next() {
                    Some(mut kept)
                        if Arc::ptr_eq(&kept.texture, &view)
                            && Arc::ptr_eq(&kept.relief, &relief) =>
                    {
                        self.cache.queue.write_buffer(
                            &kept.uniform,
                            0,
                            bytemuck::bytes_of(&uniform),
                        );
                        kept.indices = part.indices.clone();
                        gpu_parts.push(kept);
                    }
                    _ => {
                        gpu_parts.push(self.new_part(&uniform, view, relief, part.indices.clone()))
                    }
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
        self.bounds = bounds;
        self.geometry = geometry;
        self.relief = reads_relief;
        self.cache.forget_unused();
        Ok(())
    }

    fn new_part(
        &mut self,
        uniform: &ObjectUniform,
        view: Arc<wgpu::TextureView>,
        relief: Arc<wgpu::TextureView>,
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
                wgpu::BindGroupEntry {
                    binding: 2,
                    resource: wgpu::BindingResource::TextureView(&relief),
                },
                wgpu::BindGroupEntry {
                    binding: 3,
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
            relief,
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
        self.draw_shadow_maps(scene, encoder);
        let frame = FrameUniform::new(scene, view);
        let pipelines = self.cache.pipelines(PipelineKey::of(
            scene,
            target.msaa,
            target.pixels,
            self.relief,
        ));
        self.cache
            .queue
            .write_buffer(&self.frame_uniform, 0, bytemuck::bytes_of(&frame));

        // Cleared premultiplied, so "over" blending keeps the whole image premultiplied;
        // `read` turns it back into straight alpha. Radiance holds working values: the
        // background as the shader reads a colour (not exposed: it is not lit).
        let [r, g, b, a] = match target.pixels {
            Pixels::Display => scene.background.to_unit(),
            Pixels::Radiance => {
                let [r, g, b, a] = scene.background.to_unit();
                let working = crate::shading::to_working(glam::vec3(r, g, b), scene.color_space);
                [working.x, working.y, working.z, a]
            }
        }
        .map(f64::from);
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

    /// Draws the layers of the shadow maps whose light or geometry changed since they were
    /// last drawn (none, mostly). A failure (the maps cannot be allocated) is logged and the
    /// scene drawn without new maps.
    fn draw_shadow_maps(&mut self, scene: &Scene, encoder: &mut wgpu::CommandEncoder) {
        let objects = &self.objects;
        // The visible objects' buffers and parts: gathered only when a layer is drawn.
        let casters = || {
            scene
                .objects
                .iter()
                .zip(objects)
                .filter(|(o, _)| o.visible)
                .map(|(_, gpu)| shadows::Occluder {
                    vertices: &gpu.mesh.vertices,
                    indices: &gpu.mesh.indices,
                    parts: gpu
                        .parts
                        .iter()
                        .map(|p| (&p.bind_group, p.indices.clone()))
                        .collect(),
                })
                .collect()
        };
        let updated = self.shadows.update(
            &self.cache,
            scene,
            self.bounds,
            self.geometry,
            casters,
            encoder,
        );
        match updated {
            Ok(true) => {
                [self.frame_bind_group, self.moving_bind_group] =
                    frame_bind_groups(&self.cache, &self.frame_uniform, &self.shadows);
            }
            Ok(false) => {}
            Err(e) => log::warn!("{e}"),
        }
    }

    /// The depths in the shadow map of light `light` (by its place among the lights that are
    /// on) as last drawn: each of its layers (a point light's six; with `only`, that one
    /// alone, the others left empty), a row of the array's side after another; None where it
    /// casts no shadows.
    pub async fn read_shadow_map(
        &self,
        light: usize,
        only: Option<usize>,
    ) -> Result<Option<ShadowMapDepths>, RenderError> {
        self.shadows.read(&self.cache, light, only).await
    }

    /// How many layer passes of shadow maps this view has drawn.
    pub fn shadow_passes(&self) -> u64 {
        self.shadows.passes()
    }

    /// Each light that is on (by its place among them): where its shadow map looks from, as
    /// last drawn; None where it casts no shadows.
    pub fn shadow_views(&self) -> &[Option<crate::shadow::LightView>] {
        self.shadows.views()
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

    /// Renders `scene` at `width`×`height` and reads the image back: the whole headless path
    /// (the command line's and the tests'; the page reads back only by awaiting).
    #[cfg(not(target_arch = "wasm32"))]
    pub fn render_image(
        &mut self,
        scene: &Scene,
        base_dir: &Path,
        width: u32,
        height: u32,
        msaa: u32,
    ) -> Result<image::RgbaImage, RenderError> {
        self.prepare(scene, base_dir)?;
        let target = self.new_target(width, height, msaa, Pixels::Display)?;
        self.submit_render(scene, &target)?;
        crate::guard::at_once(self.read(&target))
    }

    /// A target on this renderer's device; GPU out-of-memory is an error, not a panic.
    pub fn new_target(
        &self,
        width: u32,
        height: u32,
        msaa: u32,
        pixels: Pixels,
    ) -> Result<Target, RenderError> {
        let device = &self.cache.device;
        Target::check_size(device, width, height)?;
        self.cache
            .guarded(|| Target::new(device, width, height, msaa, pixels))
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
        super::guarded(&device, || {
            let mut encoder = device.create_command_encoder(&Default::default());
            self.render_view(scene, target, view, &mut encoder);
            queue.submit([encoder.finish()]);
        })
        .map_err(RenderError::Gpu)?;
        super::wait(&device)
    }

    /// The target's image with straight alpha, as files want it.
    pub async fn read(&self, target: &Target) -> Result<image::RgbaImage, RenderError> {
        let mut image = self.read_premultiplied(target).await?;
        unpremultiply(&mut image);
        Ok(image)
    }

    /// The target's image as rendered: premultiplied alpha.
    pub async fn read_premultiplied(
        &self,
        target: &Target,
    ) -> Result<image::RgbaImage, RenderError> {
        read_pixels(&self.cache.device, &self.cache.queue, &target.color).await
    }

    /// A [`Pixels::Radiance`] target's values as rendered (premultiplied alpha, as EXR files
    /// keep them): RGBA half floats, a row after another.
    pub async fn read_radiance(&self, target: &Target) -> Result<Vec<half::f16>, RenderError> {
        read_radiance(&self.cache.device, &self.cache.queue, &target.color).await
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
