//! The 3D viewport as egui paint callbacks, one per pane (one pane unless comparing). In
//! `prepare` the engine's renderer draws the pane's scene into the pane's own colour (+MSAA)
//! and depth target at its size in physical pixels; `paint` only copies that image into egui's
//! pass (which has no depth and one sample). Each pane is a view of its own (its uniforms are
//! written before the frame's commands run, so panes cannot share them), all drawing with the
//! one GPU cache of the window's device: one set of pipelines, meshes and textures.

use std::path::PathBuf;
use std::sync::{Arc, Mutex};

use crate::render::{GpuCache, RenderError, Renderer, Target, sampler_entry, texture_entry};
use crate::scene::Scene;

use crate::render::shaders::{COMPOSITE_FILE, COMPOSITE_WGSL, ShaderError};

/// Long-lived GPU state of the viewport, kept in egui-wgpu's callback resources.
pub struct ViewportResources {
    cache: Arc<GpuCache>,
    /// Pane 0 is the single view's; the others are made when compare mode first needs them.
    panes: Vec<PaneResources>,
    pipeline: wgpu::RenderPipeline,
    layout: wgpu::BindGroupLayout,
    surface_format: wgpu::TextureFormat,
    /// One texel a pixel (full quality); and smooth, for an image drawn smaller while moving.
    nearest: wgpu::Sampler,
    linear: wgpu::Sampler,
    /// Whether the device can time the GPU's work (timestamp queries inside encoders).
    timestamps: bool,
    /// The GPU time of the renders, and the wall time of the callbacks' prepare (the
    /// renderer's prepare and the recording of its commands), for the quality governor and
    /// `--stats`.
    pub times: super::frame_stats::ViewportTimes,
}

/// One pane's image at one size and sample count, and the bind group that reads it.
struct PaneTarget {
    target: Target,
    bind_group: wgpu::BindGroup,
    /// Read with the smooth sampler: drawn smaller than the pane.
    smooth: bool,
}

/// One pane's renderer and images.
struct PaneResources {
    renderer: Renderer,
    /// The images kept, the one on screen first: the full-quality one and the one drawn while
    /// moving, so that moving and settling allocate nothing after the first time.
    targets: Vec<PaneTarget>,
    /// How many times a target was allocated: once per new size or sample count.
    target_allocations: u32,
    /// Times this pane's renders on the GPU, where the device can.
    timer: Option<GpuTimer>,
    /// The last failure reported, so a lasting one is reported once.
    last_error: Option<String>,
    /// What the image on screen holds: a frame that asks for the same (the pointer moved, a
    /// panel changed) only composites it again.
    drawn: Option<(Scene, [u32; 2], u32, bool, u64)>,
    /// Scenes rendered into the target.
    renders: u64,
}

impl ViewportResources {
    pub fn new(cache: &Arc<GpuCache>, surface_format: wgpu::TextureFormat) -> Self {
        let device = cache.device();
        let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("composite"),
            entries: &[texture_entry(0), sampler_entry(1)],
        });
        let pipeline = composite_pipeline(cache, &layout, surface_format, COMPOSITE_WGSL);
        let nearest = device.create_sampler(&wgpu::SamplerDescriptor {
            label: Some("composite"),
            // One texel a pixel: nearest keeps the bytes exactly as rendered.
            mag_filter: wgpu::FilterMode::Nearest,
            min_filter: wgpu::FilterMode::Nearest,
            ..Default::default()
        });
        let linear = device.create_sampler(&wgpu::SamplerDescriptor {
            label: Some("composite (smaller image)"),
            mag_filter: wgpu::FilterMode::Linear,
            min_filter: wgpu::FilterMode::Linear,
            ..Default::default()
        });
        let timestamps = device.features().contains(
            wgpu::Features::TIMESTAMP_QUERY | wgpu::Features::TIMESTAMP_QUERY_INSIDE_ENCODERS,
        );
        let mut resources = ViewportResources {
            cache: cache.clone(),
            panes: Vec::new(),
            pipeline,
            layout,
            surface_format,
            nearest,
            linear,
            timestamps,
            times: Default::default(),
        };
        resources.pane(0);
        resources
    }

    /// Composites with `source` (a folder's composite.wgsl; None: the built-in one), checked
    /// by naga first; on an error the one in use stays.
    pub fn set_composite(&mut self, source: Option<&str>) -> Result<(), ShaderError> {
        let source = source.unwrap_or(COMPOSITE_WGSL);
        crate::render::shaders::check(COMPOSITE_FILE, source)?;
        let pipeline = crate::render::guarded(self.cache.device(), || {
            composite_pipeline(&self.cache, &self.layout, self.surface_format, source)
        })
        .map_err(|error| ShaderError {
            file: COMPOSITE_FILE.into(),
            at: None,
            message: format!("the GPU refuses it: {error}"),
        })?;
        self.pipeline = pipeline;
        Ok(())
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

    /// The size and sample count of the image pane `index` shows now, if it has one.
    pub fn pane_image(&self, index: usize) -> Option<([u32; 2], u32)> {
        let target = &self.panes.get(index)?.targets.first()?.target;
        Some(([target.width, target.height], target.msaa))
    }

    fn pane(&mut self, index: usize) -> &mut PaneResources {
        while self.panes.len() <= index {
            let timer = self
                .timestamps
                .then(|| GpuTimer::new(self.cache.device(), self.cache.queue()));
            self.panes.push(PaneResources {
                renderer: Renderer::on(&self.cache),
                targets: Vec::new(),
                target_allocations: 0,
                timer,
                last_error: None,
                drawn: None,
                renders: 0,
            });
        }
        &mut self.panes[index]
    }

    /// Pane `index`'s image at this size and sample count (read smoothly when `smooth`), kept
    /// or made, and put on screen.
    fn ensure_target(
        &mut self,
        index: usize,
        size: [u32; 2],
        msaa: u32,
        smooth: bool,
    ) -> Result<(), RenderError> {
        self.pane(index);
        // Disjoint fields: the pane mutably, the shared GPU objects by reference.
        let (pane, device, layout) = (&mut self.panes[index], self.cache.device(), &self.layout);
        let sampler = if smooth { &self.linear } else { &self.nearest };
        let kept = pane.targets.iter().position(|t| {
            [t.target.width, t.target.height] == size && t.target.msaa == msaa && t.smooth == smooth
        });
        match kept {
            Some(i) => {
                let target = pane.targets.remove(i);
                pane.targets.insert(0, target);
            }
            None => {
                // The one on screen and one more are kept: full quality and moving.
                pane.targets.truncate(1);
                let target = pane.renderer.new_target(
                    size[0],
                    size[1],
                    msaa,
                    crate::render::Pixels::Display,
                )?;
                let bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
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
                });
                pane.targets.insert(
                    0,
                    PaneTarget {
                        target,
                        bind_group,
                        smooth,
                    },
                );
                pane.target_allocations += 1;
            }
        }
        Ok(())
    }
}

/// The pipeline that copies a pane's image into egui's pass, from `source` (composite.wgsl).
fn composite_pipeline(
    cache: &GpuCache,
    layout: &wgpu::BindGroupLayout,
    surface_format: wgpu::TextureFormat,
    source: &str,
) -> wgpu::RenderPipeline {
    let device = cache.device();
    let shader = device.create_shader_module(wgpu::ShaderModuleDescriptor {
        label: Some("composite.wgsl"),
        source: wgpu::ShaderSource::Wgsl(source.into()),
    });
    let pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
        label: Some("composite"),
        bind_group_layouts: &[Some(layout)],
        immediate_size: 0,
    });
    device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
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
        cache: cache.pipeline_cache(),
    })
}

/// Measures a pane's render on the GPU with two timestamps, read back a few frames later
/// (never waiting for the GPU): a ring of buffers, each copied to in one frame, mapped after
/// that frame is submitted and read once mapped.
struct GpuTimer {
    queries: wgpu::QuerySet,
    resolve: wgpu::Buffer,
    ring: Vec<TimerSlot>,
    next: usize,
    /// Nanoseconds a tick.
    period: f64,
}

struct TimerSlot {
    buffer: wgpu::Buffer,
    state: Arc<Mutex<SlotState>>,
}

#[derive(Clone, Copy, PartialEq)]
enum SlotState {
    Free,
    /// Its copy is recorded in a frame's commands, not yet submitted.
    Recorded,
    Mapping,
    Mapped,
}

impl GpuTimer {
    fn new(device: &wgpu::Device, queue: &wgpu::Queue) -> GpuTimer {
        let queries = device.create_query_set(&wgpu::QuerySetDescriptor {
            label: Some("viewport render time"),
            ty: wgpu::QueryType::Timestamp,
            count: 2,
        });
        let resolve = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("viewport render time"),
            size: 16,
            usage: wgpu::BufferUsages::QUERY_RESOLVE | wgpu::BufferUsages::COPY_SRC,
            mapped_at_creation: false,
        });
        let ring = (0..3)
            .map(|_| TimerSlot {
                buffer: device.create_buffer(&wgpu::BufferDescriptor {
                    label: Some("viewport render time, read back"),
                    size: 16,
                    usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
                    mapped_at_creation: false,
                }),
                state: Arc::new(Mutex::new(SlotState::Free)),
            })
            .collect();
        GpuTimer {
            queries,
            resolve,
            ring,
            next: 0,
            period: queue.get_timestamp_period() as f64,
        }
    }

    /// Reads what earlier frames measured (the newest, in seconds) and starts mapping what the
    /// last frame recorded (it has been submitted since).
    fn collect(&mut self) -> Option<f64> {
        let mut newest = None;
        for slot in &self.ring {
            let state = *slot.state.lock().unwrap_or_else(|p| p.into_inner());
            match state {
                SlotState::Mapped => {
                    if let Ok(bytes) = slot.buffer.slice(..).get_mapped_range() {
                        let t: [u64; 2] = bytemuck::pod_read_unaligned(&bytes[..16]);
                        if t[1] > t[0] {
                            newest = Some((t[1] - t[0]) as f64 * self.period * 1e-9);
                        }
                    }
                    slot.buffer.unmap();
                    *slot.state.lock().unwrap_or_else(|p| p.into_inner()) = SlotState::Free;
                }
                SlotState::Recorded => {
                    *slot.state.lock().unwrap_or_else(|p| p.into_inner()) = SlotState::Mapping;
                    let shared = slot.state.clone();
                    slot.buffer
                        .slice(..)
                        .map_async(wgpu::MapMode::Read, move |result| {
                            *shared.lock().unwrap_or_else(|p| p.into_inner()) = match result {
                                Ok(()) => SlotState::Mapped,
                                Err(_) => SlotState::Free,
                            };
                        });
                }
                SlotState::Free | SlotState::Mapping => {}
            }
        }
        newest
    }

    /// Times what `record` puts in `encoder`, if a slot is free to read it back into.
    fn time(
        &mut self,
        encoder: &mut wgpu::CommandEncoder,
        record: impl FnOnce(&mut wgpu::CommandEncoder),
    ) {
        let slot = &self.ring[self.next];
        let free = *slot.state.lock().unwrap_or_else(|p| p.into_inner()) == SlotState::Free;
        if !free {
            return record(encoder);
        }
        encoder.write_timestamp(&self.queries, 0);
        record(encoder);
        encoder.write_timestamp(&self.queries, 1);
        encoder.resolve_query_set(&self.queries, 0..2, &self.resolve, 0);
        encoder.copy_buffer_to_buffer(&self.resolve, 0, &slot.buffer, 0, 16);
        *slot.state.lock().unwrap_or_else(|p| p.into_inner()) = SlotState::Recorded;
        self.next = (self.next + 1) % self.ring.len();
    }
}

/// One frame's request for one pane: what to draw and how big. Cheap to make: the scene is
/// small.
pub struct ViewportCallback {
    /// 0 for the single view; compare mode's panes are 0 to 3.
    pub pane: usize,
    pub scene: Scene,
    pub base_dir: PathBuf,
    /// The image's size in physical pixels, both at least 1: the pane's, or smaller while the
    /// scene moves (then drawn smoothly over the pane).
    pub size: [u32; 2],
    pub msaa: u32,
    /// Whether `size` is smaller than the pane's.
    pub reduced: bool,
    /// A frame drawn while the scene moves (cheaper texture filtering).
    pub moving: bool,
    /// Where a failure is reported to the UI (shown on the next frame).
    pub errors: Arc<Mutex<Option<RenderError>>>,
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
        let started = web_time::Instant::now();
        if let Some(seconds) = viewport
            .pane(self.pane)
            .timer
            .as_mut()
            .and_then(GpuTimer::collect)
        {
            *viewport
                .times
                .render
                .lock()
                .unwrap_or_else(|p| p.into_inner()) = Some(seconds);
        }
        let generation = viewport.cache.shader_generation();
        let unchanged = viewport.pane(self.pane).drawn.as_ref().is_some_and(
            |(scene, size, msaa, moving, shader)| {
                *scene == self.scene
                    && *size == self.size
                    && *msaa == self.msaa
                    && *moving == self.moving
                    && *shader == generation
            },
        );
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
            .and_then(|()| viewport.ensure_target(self.pane, self.size, self.msaa, self.reduced));
        let pane = viewport.pane(self.pane);
        match result {
            Ok(()) => {
                pane.last_error = None;
                let target = &pane.targets[0].target;
                let (renderer, scene) = (&mut pane.renderer, &self.scene);
                renderer.set_moving(self.moving);
                match pane.timer.as_mut() {
                    Some(timer) => timer.time(encoder, |e| renderer.render(scene, target, e)),
                    None => renderer.render(scene, target, encoder),
                }
                pane.drawn = Some((
                    self.scene.clone(),
                    self.size,
                    self.msaa,
                    self.moving,
                    generation,
                ));
                pane.renders += 1;
            }
            // The last good image stays on screen; the UI shows why it is not updated.
            Err(e) => {
                pane.drawn = None;
                // Once per new error, not once per frame.
                let said = e.to_string();
                if pane.last_error.as_ref() != Some(&said) {
                    log::error!("viewport: {said}");
                    *self.errors.lock().unwrap_or_else(|p| p.into_inner()) = Some(e);
                    pane.last_error = Some(said);
                }
            }
        }
        *viewport
            .times
            .prepare
            .lock()
            .unwrap_or_else(|p| p.into_inner()) += started.elapsed().as_secs_f64();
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
            .and_then(|p| p.targets.first())
            .map(|t| &t.bind_group)
        {
            pass.set_pipeline(&viewport.pipeline);
            pass.set_bind_group(0, bind_group, &[]);
            pass.draw(0..3, 0..1);
        }
    }
}

/// Registers the viewport's GPU state with egui's renderer; what it measures is shared.
pub fn install(
    render_state: &egui_wgpu::RenderState,
    cache: &Arc<GpuCache>,
) -> super::frame_stats::ViewportTimes {
    let resources = ViewportResources::new(cache, render_state.target_format);
    let times = resources.times.clone();
    render_state
        .renderer
        .write()
        .callback_resources
        .insert(resources);
    times
}
