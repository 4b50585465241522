//! The scene shader and the pipelines made from it: one pair (opaque, transparent) for each
//! sample count, number of lights on and vertex stage, made the first time a view asks, kept
//! for every view of the device; and the driver's pipeline cache kept between runs.

use std::collections::HashMap;
use std::path::PathBuf;
use std::sync::{Arc, Mutex, RwLock};

use super::interface::{self, FRAGMENT_ENTRY, OPTIONAL_CONSTANTS, PER_VERTEX_ENTRY, VERTEX_ENTRY};
use super::shaders::{self, SCENE_WGSL};
use super::{DEPTH_FORMAT, Pixels, guarded_else, uniforms};
use crate::scene::Scene;

/// What a pair of scene pipelines is made for: the sample count, what the target's pixels
/// hold, and what the shader is given (the number of lights on, the vertex stage, the shadow
/// lookup's taps and the diagnostic view: [`interface::Variant`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct PipelineKey {
    msaa: u32,
    pixels: Pixels,
    variant: interface::Variant,
}

impl PipelineKey {
    /// `relief`: whether some part drawn has a relief map (a mesh file's own materials may).
    pub fn of(scene: &Scene, msaa: u32, pixels: Pixels, relief: bool) -> PipelineKey {
        PipelineKey {
            msaa,
            pixels,
            variant: interface::Variant {
                lights: uniforms::lights_on(scene),
                per_vertex: scene.shading.info().per_vertex,
                radiance: pixels == Pixels::Radiance,
                // Without a shadowed light the shader carries no shadow lookup at all: on a
                // CPU rasteriser the code alone, never run, took a frame from 150 to 440 ms;
                // with one, the taps' loop has the fixed length of the widest filter in use.
                shadow_taps: scene
                    .lights_drawn()
                    .filter(|(_, l)| l.shadows)
                    .map(|(_, l)| l.shadow.filter.taps().len() as u32)
                    .max()
                    .unwrap_or(0),
                diagnosis: scene.shadow_diagnostic,
                relief,
            },
        }
    }
}

/// The two pipelines one scene is drawn with.
pub struct Pipelines {
    pub opaque: wgpu::RenderPipeline,
    pub transparent: wgpu::RenderPipeline,
}

/// The scene shader in use and where it came from.
struct SceneShader {
    module: wgpu::ShaderModule,
    /// Its optional entry point and constants (a shader written before EXR captures has no
    /// `RADIANCE`, one before shadows no `SHADOW_TAPS`).
    fitted: interface::Fitted,
    custom: Option<shaders::CustomShader>,
    /// Counts the changes: a view whose image was drawn with an older one draws again.
    generation: u64,
}

/// The device's scene shader and every pipeline made from it.
pub struct ScenePipelines {
    device: wgpu::Device,
    layout: wgpu::PipelineLayout,
    shader: RwLock<SceneShader>,
    /// The built-in shader's module, kept to go back to.
    builtin: wgpu::ShaderModule,
    made: Mutex<Made>,
    /// Why a shader the checks passed was refused later by the GPU for a pipeline it had not
    /// made yet (the built-in one draws since): for the shader lab to show.
    failure: Mutex<Option<shaders::ShaderError>>,
    /// Refusals the browser's WebGPU said after the pipelines were taken, with the generation
    /// of the shader they refuse: when the shader lab next asks ([`ScenePipelines::take_failure`],
    /// each frame), the built-in shader draws and the lab is told why.
    late: Arc<Mutex<Vec<(u64, shaders::ShaderError)>>>,
    /// The driver's compiled pipelines, kept between runs where the device can (Vulkan): a
    /// second start makes its pipelines faster than the first.
    cache: Option<(wgpu::PipelineCache, PathBuf)>,
}

/// The pipelines made, by what they are made for, and how many have been made in all.
#[derive(Default)]
struct Made {
    pipelines: HashMap<PipelineKey, Arc<Pipelines>>,
    count: u32,
}

/// What the built-in shader has: every optional part.
fn builtin_fitted() -> interface::Fitted {
    interface::Fitted {
        per_vertex_entry: PER_VERTEX_ENTRY,
        constants: OPTIONAL_CONSTANTS.to_vec(),
    }
}

/// The folder lightbench keeps what it can make again in: `LIGHTBENCH_CACHE_DIR`, else
/// `$XDG_CACHE_HOME/lightbench`, else `~/.cache/lightbench`.
pub fn cache_dir() -> Option<PathBuf> {
    let var = |name| {
        std::env::var_os(name)
            .filter(|v| !v.is_empty())
            .map(PathBuf::from)
    };
    var("LIGHTBENCH_CACHE_DIR")
        .or_else(|| var("XDG_CACHE_HOME").map(|d| d.join("lightbench")))
        .or_else(|| var("HOME").map(|d| d.join(".cache/lightbench")))
}

/// The largest pipeline cache read back (lightbench's few pipelines take far less).
const MAX_PIPELINE_CACHE_BYTES: u64 = 64 << 20;

/// The device's pipeline cache, with what an earlier run saved for this adapter and driver.
fn open_pipeline_cache(device: &wgpu::Device) -> Option<(wgpu::PipelineCache, PathBuf)> {
    if !device.features().contains(wgpu::Features::PIPELINE_CACHE) {
        return None;
    }
    let key = wgpu::util::pipeline_cache_key(&device.adapter_info())?;
    let file = cache_dir()?.join(key);
    let data = crate::limits::read_file(&file, MAX_PIPELINE_CACHE_BYTES).ok();
    // SAFETY: the data is what `PipelineCache::get_data` returned in an earlier run, saved by
    // `save_cache` under this adapter's cache key; wgpu checks its header (adapter, driver,
    // wgpu's format) and, with `fallback`, starts empty when it does not match.
    let cache = unsafe {
        device.create_pipeline_cache(&wgpu::PipelineCacheDescriptor {
            label: Some("lightbench pipelines"),
            data: data.as_deref(),
            fallback: true,
        })
    };
    Some((cache, file))
}

impl ScenePipelines {
    /// The built-in shader, no pipeline made yet; `layouts` are the frame's and an object's
    /// bind group layouts.
    pub fn new(device: &wgpu::Device, layouts: [&wgpu::BindGroupLayout; 2]) -> ScenePipelines {
        let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("scene.wgsl"),
            source: wgpu::ShaderSource::Wgsl(SCENE_WGSL.into()),
        });
        let layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("scene"),
            bind_group_layouts: &[Some(layouts[0]), Some(layouts[1])],
            immediate_size: 0,
        });
        ScenePipelines {
            device: device.clone(),
            layout,
            shader: RwLock::new(SceneShader {
                module: module.clone(),
                fitted: builtin_fitted(),
                custom: None,
                generation: 0,
            }),
            builtin: module,
            made: Mutex::default(),
            failure: Mutex::default(),
            late: Arc::default(),
            cache: open_pipeline_cache(device),
        }
    }

    /// The pipeline cache, for other pipelines made on this device (the viewport's).
    pub fn pipeline_cache(&self) -> Option<&wgpu::PipelineCache> {
        self.cache.as_ref().map(|(cache, _)| cache)
    }

    /// Writes the driver's compiled pipelines to the cache folder, for the next start; a
    /// failure only costs that start some time, so it is logged, not shown.
    pub fn save_cache(&self) {
        let Some((cache, file)) = &self.cache else {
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

    fn made(&self) -> std::sync::MutexGuard<'_, Made> {
        self.made.lock().unwrap_or_else(|p| p.into_inner())
    }

    fn shader(&self) -> std::sync::RwLockReadGuard<'_, SceneShader> {
        self.shader.read().unwrap_or_else(|p| p.into_inner())
    }

    /// How many pipelines have been made.
    pub fn count(&self) -> u32 {
        self.made().count
    }

    /// The pipelines for `key`, made the first time they are asked for. The light count is a
    /// pipeline constant: the shader's light loop then has a fixed length, which a CPU
    /// rasteriser runs far faster than a loop of unknown length. Where the GPU refuses a
    /// shader from a folder or a picture for this key, the built-in one draws from now on and
    /// [`ScenePipelines::take_failure`] says why.
    pub fn get(&self, key: PipelineKey) -> Arc<Pipelines> {
        if let Some(p) = self.made().pipelines.get(&key) {
            return p.clone();
        }
        let shader = self.shader();
        let refusal = |message: String| shaders::ShaderError {
            file: (shader.custom.as_ref())
                .map(|c| c.folder.join(shaders::SCENE_FILE).display().to_string())
                .unwrap_or_else(|| shaders::SCENE_FILE.into()),
            at: None,
            message: format!(
                "the GPU refuses it for {}: {message}",
                key.variant.describe()
            ),
        };
        let late = self.refused_later(shader.generation, refusal(String::new()));
        let made = guarded_else(
            &self.device,
            || self.make(&shader.module, &shader.fitted, key),
            late,
        );
        let pipelines = match (made, &shader.custom) {
            (Ok(pipelines), _) => Arc::new(pipelines),
            (Err(message), Some(_)) => {
                let failure = refusal(message);
                drop(shader);
                self.fall_back(failure);
                return self.get(key);
            }
            // The built-in shader is tested with every variant: this is a bug, said once.
            (Err(message), None) => {
                log::error!("the built-in shader fails for {key:?}: {message}");
                drop(shader);
                return Arc::new(self.make(&self.builtin, &builtin_fitted(), key));
            }
        };
        drop(shader);
        let mut made = self.made();
        // Two threads may have made them at once: the first kept wins, the count says so.
        if let Some(p) = made.pipelines.get(&key) {
            return p.clone();
        }
        made.count += 2;
        made.pipelines.insert(key, pipelines.clone());
        pipelines
    }

    /// The built-in shader from now on, for `failure`.
    fn fall_back(&self, failure: shaders::ShaderError) {
        log::info!("{failure}; the built-in shader draws");
        let mut shader = self.shader.write().unwrap_or_else(|p| p.into_inner());
        shader.module = self.builtin.clone();
        shader.fitted = builtin_fitted();
        shader.custom = None;
        shader.generation += 1;
        self.made().pipelines.clear();
        *self.failure.lock().unwrap_or_else(|p| p.into_inner()) = Some(failure);
    }

    /// Where the browser's WebGPU refuses a pipeline only later: `refusal` (its message
    /// without the GPU's words) for the shader of `generation`, kept for [`Self::take_late`].
    fn refused_later(
        &self,
        generation: u64,
        refusal: shaders::ShaderError,
    ) -> impl FnOnce(String) + 'static {
        let late = self.late.clone();
        move |message| {
            let failure = shaders::ShaderError {
                message: format!("{}{message}", refusal.message),
                ..refusal
            };
            late.lock()
                .unwrap_or_else(|p| p.into_inner())
                .push((generation, failure));
            super::wake();
        }
    }

    /// Takes up the refusals said later: a shader other than the built-in one that is still
    /// in use gives way to it.
    fn take_late(&self) {
        let late = std::mem::take(&mut *self.late.lock().unwrap_or_else(|p| p.into_inner()));
        for (generation, failure) in late {
            let shader = self.shader();
            let current = shader.generation == generation && shader.custom.is_some();
            drop(shader);
            if current {
                self.fall_back(failure);
            } else {
                log::warn!("{failure}");
            }
        }
    }

    /// Why the GPU refused the shader in use after it was set, once (the shader lab asks each
    /// frame: a refusal said later is taken up here too).
    pub fn take_failure(&self) -> Option<shaders::ShaderError> {
        self.take_late();
        self.failure
            .lock()
            .unwrap_or_else(|p| p.into_inner())
            .take()
    }

    /// The scene shader drawn with, where it is not the built-in one.
    pub fn custom_shader(&self) -> Option<shaders::CustomShader> {
        self.shader().custom.clone()
    }

    /// Whether the scene shader can draw [`Pixels::Radiance`] (has the `RADIANCE` constant).
    pub fn draws_radiance(&self) -> bool {
        self.shader()
            .fitted
            .constants
            .contains(&interface::RADIANCE)
    }

    /// Whether a scene shader other than the built-in one draws (no copy of its source).
    pub fn has_custom_shader(&self) -> bool {
        self.shader().custom.is_some()
    }

    /// How many times the scene shader has changed.
    pub fn generation(&self) -> u64 {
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
        let fitted = interface::check_scene(&file, source)?;
        let keys: Vec<PipelineKey> = self.made().pipelines.keys().copied().collect();
        // The generation it will have once it is taken.
        let late = self.refused_later(
            self.generation() + 1,
            shaders::ShaderError {
                file: file.clone(),
                at: None,
                message: "the GPU refuses it: ".into(),
            },
        );
        let made = guarded_else(
            &self.device,
            || {
                let module = self
                    .device
                    .create_shader_module(wgpu::ShaderModuleDescriptor {
                        label: Some("scene.wgsl"),
                        source: wgpu::ShaderSource::Wgsl(source.into()),
                    });
                let pipelines: HashMap<PipelineKey, Arc<Pipelines>> = keys
                    .iter()
                    .map(|&key| {
                        let made = self.make(&module, &fitted, key);
                        (key, Arc::new(made))
                    })
                    .collect();
                (module, pipelines)
            },
            late,
        );
        let (module, pipelines) = made.map_err(|message| shaders::ShaderError {
            file,
            at: None,
            message: format!("the GPU refuses it: {message}"),
        })?;
        let mut shader = self.shader.write().unwrap_or_else(|p| p.into_inner());
        let mut made = self.made();
        made.count += 2 * pipelines.len() as u32;
        made.pipelines = pipelines;
        shader.module = module;
        shader.fitted = fitted;
        shader.custom = custom;
        shader.generation += 1;
        *self.failure.lock().unwrap_or_else(|p| p.into_inner()) = None;
        Ok(())
    }

    /// The opaque and transparent pipelines of `module` for `key`; `fitted` is what it has of
    /// the optional entry point and constants (without `RADIANCE`, a radiance target gets what
    /// it writes for the screen: [`ScenePipelines::draws_radiance`] lets callers refuse that
    /// first; without `SHADOW_TAPS`, no shadows).
    fn make(
        &self,
        module: &wgpu::ShaderModule,
        fitted: &interface::Fitted,
        key: PipelineKey,
    ) -> Pipelines {
        let PipelineKey {
            msaa,
            pixels,
            variant,
        } = key;
        let vertex_entry = if variant.per_vertex {
            fitted.per_vertex_entry
        } else {
            VERTEX_ENTRY
        };
        let constants = variant.constants(&fitted.constants);
        let constants = constants.as_slice();
        let options = || wgpu::PipelineCompilationOptions {
            constants,
            ..Default::default()
        };
        let make = |label, blend, depth_write_enabled| {
            self.device
                .create_render_pipeline(&wgpu::RenderPipelineDescriptor {
                    label: Some(label),
                    layout: Some(&self.layout),
                    vertex: wgpu::VertexState {
                        module,
                        entry_point: Some(vertex_entry),
                        compilation_options: options(),
                        buffers: &[Some(super::vertex_layout())],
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
                        entry_point: Some(FRAGMENT_ENTRY),
                        compilation_options: options(),
                        targets: &[Some(wgpu::ColorTargetState {
                            format: pixels.format(),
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
}
