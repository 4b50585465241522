//! The 3D viewport as egui paint callbacks, one per pane (one pane unless comparing). In
//! `prepare` the engine's renderer draws the pane's scene into the pane's own colour (+MSAA)
//! and depth target at its size in physical pixels; `paint` only copies that image into egui's
//! pass (which has no depth and one sample). Each pane is a view of its own (its uniforms are
//! written before the frame's commands run, so panes cannot share them), all drawing with the
//! one GPU cache of the window's device: one set of pipelines, meshes and textures.

use std::path::PathBuf;
use std::sync::{Arc, Mutex};

use crate::render::{GpuCache, Renderer, Target, sampler_entry, texture_entry};
use crate::scene::Scene;

const COMPOSITE_WGSL: &str = include_str!("../../shaders/composite.wgsl");

/// Long-lived GPU state of the viewport, kept in egui-wgpu's callback resources.
pub struct ViewportResources {
    cache: Arc<GpuCache>,
    /// Pane 0 is the single view's; the others are made when compare mode first needs them.
    panes: Vec<PaneResources>,
    pipeline: wgpu::RenderPipeline,
    layout: wgpu::BindGroupLayout,
    sampler: wgpu::Sampler,
}

/// One pane's renderer and image.
struct PaneResources {
    renderer: Renderer,
    target: Option<Target>,
    /// Reads `target`'s colour; made again only when the target is.
    bind_group: Option<wgpu::BindGroup>,
    /// How many times the target was (re)allocated: once per new size.
    target_allocations: u32,
    /// The last failure reported, so a lasting one is reported once.
    last_error: Option<String>,
    /// What the target holds: a frame that asks for the same (the pointer moved, a panel
    /// changed) only composites it again.
    drawn: Option<(Scene, [u32; 2], u32)>,
    /// Scenes rendered into the target.
    renders: u64,
}

impl ViewportResources {
    pub fn new(cache: &Arc<GpuCache>, surface_format: wgpu::TextureFormat) -> Self {
        let device = cache.device();
        let shader = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("composite.wgsl"),
            source: wgpu::ShaderSource::Wgsl(COMPOSITE_WGSL.into()),
        });
        let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("composite"),
            entries: &[texture_entry(0), sampler_entry(1)],
        });
        let pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("composite"),
            bind_group_layouts: &[Some(&layout)],
            immediate_size: 0,
        });
        let pipeline = device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
            label: Some("composite"),
            layout: Some(&pipeline_layout),
            vertex: wgpu::VertexState {
                module: &shader,
                entry_point: Some("vs_main"),
                compilation_options: Default::default(),
                buffers: &[],
            },
            primitive: Default::default(),
            depth_stencil: None,
            multisample: Default::default(),
            fragment: Some(wgpu::FragmentState {
                module: &shader,
                // The image holds encoded bytes; a surface that encodes itself gets them decoded.
                entry_point: Some(if surface_format.is_srgb() {
                    "fs_srgb_surface"
                } else {
                    "fs_main"
                }),
                compilation_options: Default::default(),
                targets: &[Some(wgpu::ColorTargetState {
                    format: surface_format,
                    blend: None,
                    write_mask: wgpu::ColorWrites::ALL,
                })],
            }),
            multiview_mask: None,
            cache: None,
        });
        let sampler = device.create_sampler(&wgpu::SamplerDescriptor {
            label: Some("composite"),
            // One texel a pixel: nearest keeps the bytes exactly as rendered.
            mag_filter: wgpu::FilterMode::Nearest,
            min_filter: wgpu::FilterMode::Nearest,
            ..Default::default()
        });
        let mut resources = ViewportResources {
            cache: cache.clone(),
            panes: Vec::new(),
            pipeline,
            layout,
            sampler,
        };
        resources.pane(0);
        resources
    }

    /// The single view's renderer (compare mode's first pane).
    pub fn renderer(&self) -> &Renderer {
        &self.panes[0].renderer
    }

    /// How many scenes all panes have rendered (a frame that changes nothing renders none).
    pub fn renders(&self) -> u64 {
        self.panes.iter().map(|p| p.renders).sum()
    }

    /// How many times any pane's target was (re)allocated.
    pub fn target_allocations(&self) -> u32 {
        self.panes.iter().map(|p| p.target_allocations).sum()
    }

    fn pane(&mut self, index: usize) -> &mut PaneResources {
        while self.panes.len() <= index {
            self.panes.push(PaneResources {
                renderer: Renderer::on(&self.cache),
                target: None,
                bind_group: None,
                target_allocations: 0,
                last_error: None,
                drawn: None,
                renders: 0,
            });
        }
        &mut self.panes[index]
    }

    /// Pane `index`'s target at this size and sample count, made anew only when they change.
    fn ensure_target(&mut self, index: usize, size: [u32; 2], msaa: u32) -> Result<(), String> {
        self.pane(index);
        // Disjoint fields: the pane mutably, the shared GPU objects by reference.
        let (pane, device, layout, sampler) = (
            &mut self.panes[index],
            self.cache.device(),
            &self.layout,
            &self.sampler,
        );
        let fits = pane
            .target
            .as_ref()
            .is_some_and(|t| [t.width, t.height] == size && t.msaa == msaa);
        if !fits {
            pane.target = None;
            pane.bind_group = None;
            let target = pane
                .renderer
                .new_target(size[0], size[1], msaa)
                .map_err(|e| e.to_string())?;
            pane.bind_group = Some(device.create_bind_group(&wgpu::BindGroupDescriptor {
                label: Some("composite"),
                layout,
                entries: &[
                    wgpu::BindGroupEntry {
                        binding: 0,
                        resource: wgpu::BindingResource::TextureView(&target.color_view),
                    },
                    wgpu::BindGroupEntry {
                        binding: 1,
                        resource: wgpu::BindingResource::Sampler(sampler),
                    },
                ],
            }));
            pane.target = Some(target);
            pane.target_allocations += 1;
        }
        Ok(())
    }
}

/// One frame's request for one pane: what to draw and how big. Cheap to make: the scene is
/// small.
pub struct ViewportCallback {
    /// 0 for the single view; compare mode's panes are 0 to 3.
    pub pane: usize,
    pub scene: Scene,
    pub base_dir: PathBuf,
    /// In physical pixels, both at least 1.
    pub size: [u32; 2],
    pub msaa: u32,
    /// Where a failure is reported to the UI (shown on the next frame).
    pub errors: Arc<Mutex<Option<String>>>,
}

impl egui_wgpu::CallbackTrait for ViewportCallback {
    fn prepare(
        &self,
        _device: &wgpu::Device,
        _queue: &wgpu::Queue,
        _screen: &egui_wgpu::ScreenDescriptor,
        encoder: &mut wgpu::CommandEncoder,
        resources: &mut egui_wgpu::CallbackResources,
    ) -> Vec<wgpu::CommandBuffer> {
        let Some(viewport) = resources.get_mut::<ViewportResources>() else {
            return Vec::new();
        };
        let unchanged =
            viewport
                .pane(self.pane)
                .drawn
                .as_ref()
                .is_some_and(|(scene, size, msaa)| {
                    *scene == self.scene && *size == self.size && *msaa == self.msaa
                });
        // A mesh file still being read (on a thread of the window's): the last image stays.
        if unchanged
            || !viewport
                .pane(self.pane)
                .renderer
                .ready(&self.scene, &self.base_dir)
        {
            return Vec::new();
        }
        let result = viewport
            .pane(self.pane)
            .renderer
            .prepare(&self.scene, &self.base_dir)
            .map_err(|e| e.to_string())
            .and_then(|()| viewport.ensure_target(self.pane, self.size, self.msaa));
        let pane = viewport.pane(self.pane);
        match result {
            Ok(()) => {
                pane.last_error = None;
                let target = pane.target.as_ref().expect("ensured above");
                pane.renderer.render(&self.scene, target, encoder);
                pane.drawn = Some((self.scene.clone(), self.size, self.msaa));
                pane.renders += 1;
            }
            // The last good image stays on screen; the UI shows why it is not updated.
            Err(e) => {
                pane.drawn = None;
                // Once per new error, not once per frame.
                if pane.last_error.as_ref() != Some(&e) {
                    log::error!("viewport: {e}");
                    *self.errors.lock().unwrap_or_else(|p| p.into_inner()) = Some(e.clone());
                    pane.last_error = Some(e);
                }
            }
        }
        Vec::new()
    }

    fn paint(
        &self,
        _info: egui::PaintCallbackInfo,
        pass: &mut wgpu::RenderPass<'static>,
        resources: &egui_wgpu::CallbackResources,
    ) {
        let Some(viewport) = resources.get::<ViewportResources>() else {
            return;
        };
        if let Some(bind_group) = viewport
            .panes
            .get(self.pane)
            .and_then(|p| p.bind_group.as_ref())
        {
            pass.set_pipeline(&viewport.pipeline);
            pass.set_bind_group(0, bind_group, &[]);
            pass.draw(0..3, 0..1);
        }
    }
}

/// Registers the viewport's GPU state with egui's renderer.
pub fn install(render_state: &egui_wgpu::RenderState, cache: &Arc<GpuCache>) {
    let resources = ViewportResources::new(cache, render_state.target_format);
    render_state
        .renderer
        .write()
        .callback_resources
        .insert(resources);
}
