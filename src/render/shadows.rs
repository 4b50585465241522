//! One view's shadow maps: every shadowed light's layers in one depth array (a directional or
//! spot light one, a point light six: its cube's faces, drawn in six passes), the uniform that
//! says how each is read, and what each layer was last drawn from, so a layer is drawn again
//! only when something it sees has changed (a material slider redraws none; neither does the
//! camera: no map depends on it).

use std::hash::{Hash, Hasher};

use super::uniforms::{MAX_SHADOW_LAYERS, ShadowLightUniform, ShadowPassUniform, ShadowUniform};
use super::{GpuCache, RenderError, SHADOW_FORMAT, guarded};
use crate::scene::Scene;
use crate::shadow::{Bounds, LightView};

/// The dynamic offset between layers' pass uniforms (wgpu's least alignment for them).
const PASS_STRIDE: u64 = 256;

/// One visible object as the shadow pass draws it into each layer: its mesh buffers and its
/// parts' bind groups.
pub(super) struct Occluder<'a> {
    pub(super) vertices: &'a wgpu::Buffer,
    pub(super) indices: &'a wgpu::Buffer,
    pub(super) parts: Vec<(&'a wgpu::BindGroup, std::ops::Range<u32>)>,
}

/// A light's shadow map read back: each layer's depths, rows of `side` (the light's map is its
/// `map_size` of them, from the top left).
#[derive(Clone, Debug, PartialEq)]
pub struct ShadowMapDepths {
    pub side: u32,
    pub layers: Vec<Vec<f32>>,
}

impl ShadowMapDepths {
    /// The depth in texel (x, y) of layer `layer`.
    pub fn at(&self, layer: usize, x: u32, y: u32) -> f32 {
        self.layers
            .get(layer)
            .and_then(|l| l.get((y * self.side + x) as usize))
            .copied()
            .unwrap_or(1.0)
    }
}

/// One view's shadow maps.
pub(super) struct ShadowMaps {
    array_view: wgpu::TextureView,
    layer_views: Vec<wgpu::TextureView>,
    texture: wgpu::Texture,
    side: u32,
    /// What each layer was drawn from (a hash of the light's view and the scene's geometry).
    drawn: Vec<Option<u64>>,
    uniform: wgpu::Buffer,
    pass_uniform: wgpu::Buffer,
    pass_bind_group: wgpu::BindGroup,
    /// Each light that is on (by its place among them): its map's view, where it casts.
    views: Vec<Option<LightView>>,
    /// Layer passes drawn in all.
    passes: u64,
}

/// The shadowed lights' views: by the index of each light among those that are on.
pub fn light_views(scene: &Scene, bounds: Option<Bounds>) -> Vec<Option<LightView>> {
    scene
        .lights_drawn()
        .map(|(_, light)| {
            let bounds = bounds?;
            light.shadows.then(|| LightView::new(light, bounds))
        })
        .collect()
}

impl ShadowMaps {
    pub(super) fn new(cache: &GpuCache) -> ShadowMaps {
        let device = &cache.device;
        let uniform = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("shadow uniform"),
            size: size_of::<ShadowUniform>() as u64,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let pass_uniform = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("shadow pass uniform"),
            size: PASS_STRIDE * MAX_SHADOW_LAYERS as u64,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let pass_bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("shadow pass"),
            layout: &cache.shadow_pass_layout,
            entries: &[wgpu::BindGroupEntry {
                binding: 0,
                resource: wgpu::BindingResource::Buffer(wgpu::BufferBinding {
                    buffer: &pass_uniform,
                    offset: 0,
                    size: wgpu::BufferSize::new(size_of::<ShadowPassUniform>() as u64),
                }),
            }],
        });
        let (texture, array_view, layer_views) = make_array(device, 1, 1);
        ShadowMaps {
            array_view,
            layer_views,
            texture,
            side: 1,
            drawn: vec![None],
            uniform,
            pass_uniform,
            pass_bind_group,
            views: Vec::new(),
            passes: 0,
        }
    }

    /// The frame bind group's shadow entries: the uniform and the maps.
    pub(super) fn uniform(&self) -> &wgpu::Buffer {
        &self.uniform
    }

    pub(super) fn array_view(&self) -> &wgpu::TextureView {
        &self.array_view
    }

    /// Layer passes drawn since this view was made.
    pub(super) fn passes(&self) -> u64 {
        self.passes
    }

    /// The views the maps were last drawn from, by light among those on.
    pub(super) fn views(&self) -> &[Option<LightView>] {
        &self.views
    }

    /// The first layer of light `light`'s map (by its place among the lights on).
    pub(super) fn first_layer(&self, light: usize) -> Option<u32> {
        let mut layer = 0;
        for (i, view) in self.views.iter().enumerate() {
            let Some(view) = view else { continue };
            if i == light {
                return Some(layer);
            }
            layer += view.kind.shadow_layers();
        }
        None
    }

    /// Light `light`'s layers as last drawn (by its place among the lights drawn; with `only`,
    /// that layer alone, the others left empty); None where it casts no shadows.
    pub(super) async fn read(
        &self,
        cache: &GpuCache,
        light: usize,
        only: Option<usize>,
    ) -> Result<Option<ShadowMapDepths>, RenderError> {
        let (Some(first), Some(Some(view))) = (self.first_layer(light), self.views.get(light))
        else {
            return Ok(None);
        };
        let mut layers = Vec::new();
        for k in 0..view.clip_from_world.len() {
            layers.push(if only.is_some_and(|only| only != k) {
                Vec::new()
            } else {
                super::target::read_depth_layer(
                    &cache.device,
                    &cache.queue,
                    &self.texture,
                    first + k as u32,
                )
                .await?
            });
        }
        Ok(Some(ShadowMapDepths {
            side: self.side,
            layers,
        }))
    }

    /// Brings the maps in line with `scene` (objects within `bounds`, whose geometry hashes to
    /// `geometry`): writes the uniform, and records a pass for each layer whose light or
    /// geometry changed, drawing what `casters` gives (asked only then). True when the maps
    /// were made anew (the frame bind group must be too).
    pub(super) fn update<'c>(
        &mut self,
        cache: &GpuCache,
        scene: &Scene,
        bounds: Option<Bounds>,
        geometry: u64,
        casters: impl FnOnce() -> Vec<Occluder<'c>>,
        encoder: &mut wgpu::CommandEncoder,
    ) -> Result<bool, RenderError> {
        let views = light_views(scene, bounds);
        let shadowed: Vec<(usize, &LightView)> = views
            .iter()
            .enumerate()
            .filter_map(|(i, v)| v.as_ref().map(|v| (i, v)))
            .collect();
        let layers: u32 = shadowed.iter().map(|(_, v)| v.kind.shadow_layers()).sum();
        let side = shadowed.iter().map(|(_, v)| v.map_size).max().unwrap_or(1);
        let max = cache.max_texture_side();
        if side > max {
            return Err(RenderError::ShadowMapTooLarge { size: side, max });
        }
        let made_anew = (side, layers.max(1)) != (self.side, self.layer_views.len() as u32);
        if made_anew {
            let device = &cache.device;
            let (texture, array_view, layer_views) = guarded(device, || {
                make_array(device, side, layers.max(1))
            })
            .map_err(|cause| RenderError::Allocation {
                width: side,
                height: side,
                msaa: 1,
                cause: format!("the shadow maps, {} layers: {cause}", layers.max(1)),
            })?;
            self.texture = texture;
            self.array_view = array_view;
            self.layer_views = layer_views;
            self.side = side;
            self.drawn = vec![None; layers.max(1) as usize];
        }

        let on = scene.lights_drawn().map(|(_, l)| l);
        let mut uniform = ShadowUniform {
            lights: [bytemuck::Zeroable::zeroed(); crate::limits::MAX_LIGHTS],
            clip_from_world: [glam::Mat4::IDENTITY; MAX_SHADOW_LAYERS],
            taps: super::uniforms::tap_table(),
            array_side: side as f32,
            _pad: [0; 3],
        };
        let mut layer = 0usize;
        let mut to_draw = Vec::new();
        for ((i, view), light) in views.iter().enumerate().zip(on) {
            let Some(view) = view else { continue };
            let shadow = &light.shadow;
            let (first_tap, tap_count) = super::uniforms::taps_of(shadow.filter);
            uniform.lights[i] = ShadowLightUniform {
                layer: layer as u32,
                first_tap,
                on: 1,
                kind: view.kind.gpu_index(),
                bias: shadow.bias,
                slope_bias: shadow.slope_bias,
                normal_bias: shadow.normal_bias,
                range: view.range,
                texel: view.texel,
                map_size: view.map_size as f32,
                tap_count,
                _pad: 0.0,
                origin: view.origin.extend(0.0),
                direction: view.direction.extend(0.0),
            };
            for clip in &view.clip_from_world {
                uniform.clip_from_world[layer] = *clip;
                let mut hasher = std::collections::hash_map::DefaultHasher::new();
                (geometry, view.map_size, view.kind.gpu_index()).hash(&mut hasher);
                for x in clip
                    .to_cols_array()
                    .iter()
                    .chain(&[view.range])
                    .chain(&view.origin.to_array())
                    .chain(&view.direction.to_array())
                {
                    x.to_bits().hash(&mut hasher);
                }
                let key = hasher.finish();
                if self.drawn[layer] != Some(key) {
                    to_draw.push((layer, *clip, view));
                    self.drawn[layer] = Some(key);
                }
                layer += 1;
            }
        }
        cache
            .queue
            .write_buffer(&self.uniform, 0, bytemuck::bytes_of(&uniform));
        let casters = if to_draw.is_empty() {
            Vec::new()
        } else {
            casters()
        };
        for (layer, clip, view) in to_draw {
            let pass_values = ShadowPassUniform {
                clip_from_world: clip,
                origin: view.origin.to_array(),
                range: view.range,
                direction: view.direction.to_array(),
                kind: view.kind.gpu_index(),
            };
            let offset = layer as u64 * PASS_STRIDE;
            cache
                .queue
                .write_buffer(&self.pass_uniform, offset, bytemuck::bytes_of(&pass_values));
            let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
                label: Some("shadow map"),
                color_attachments: &[],
                depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                    view: &self.layer_views[layer],
                    depth_ops: Some(wgpu::Operations {
                        load: wgpu::LoadOp::Clear(1.0),
                        store: wgpu::StoreOp::Store,
                    }),
                    stencil_ops: None,
                }),
                timestamp_writes: None,
                occlusion_query_set: None,
                multiview_mask: None,
            });
            let size = view.map_size as f32;
            pass.set_viewport(0.0, 0.0, size, size, 0.0, 1.0);
            pass.set_scissor_rect(0, 0, view.map_size, view.map_size);
            pass.set_pipeline(cache.shadow_pipeline());
            pass.set_bind_group(2, &self.pass_bind_group, &[offset as u32]);
            for caster in &casters {
                pass.set_vertex_buffer(0, caster.vertices.slice(..));
                pass.set_index_buffer(caster.indices.slice(..), wgpu::IndexFormat::Uint32);
                for (bind_group, indices) in &caster.parts {
                    pass.set_bind_group(1, *bind_group, &[]);
                    pass.draw_indexed(indices.clone(), 0, 0..1);
                }
            }
            self.passes += 1;
        }
        self.views = views;
        Ok(made_anew)
    }
}

/// A depth array of `layers` layers, `side` texels a side: the whole (to read) and each layer
/// (to draw into).
fn make_array(
    device: &wgpu::Device,
    side: u32,
    layers: u32,
) -> (wgpu::Texture, wgpu::TextureView, Vec<wgpu::TextureView>) {
    // OpenGL (WebGL 2 in a browser) takes a texture of one layer for a plain 2D one, which the
    // array view then fails on: there the array has a spare layer.
    let allocated = if device.adapter_info().backend == wgpu::Backend::Gl {
        layers.max(2)
    } else {
        layers
    };
    let texture = device.create_texture(&wgpu::TextureDescriptor {
        label: Some("shadow maps"),
        size: wgpu::Extent3d {
            width: side,
            height: side,
            depth_or_array_layers: allocated,
        },
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format: SHADOW_FORMAT,
        usage: wgpu::TextureUsages::RENDER_ATTACHMENT
            | wgpu::TextureUsages::TEXTURE_BINDING
            | wgpu::TextureUsages::COPY_SRC,
        view_formats: &[],
    });
    let array_view = texture.create_view(&wgpu::TextureViewDescriptor {
        label: Some("shadow maps"),
        dimension: Some(wgpu::TextureViewDimension::D2Array),
        ..Default::default()
    });
    let layer_views = (0..layers)
        .map(|layer| {
            texture.create_view(&wgpu::TextureViewDescriptor {
                label: Some("shadow map layer"),
                dimension: Some(wgpu::TextureViewDimension::D2),
                base_array_layer: layer,
                array_layer_count: Some(1),
                ..Default::default()
            })
        })
        .collect();
    (texture, array_view, layer_views)
}
