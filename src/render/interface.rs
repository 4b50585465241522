//! The contract between lightbench and a scene shader, in one place: what it binds (the bind
//! group layouts are made from [`FRAME`] and [`OBJECT`]), the entry points it calls, the vertex
//! attributes it gives, the target it draws into and the pipeline constants it sets. A shader
//! from a folder or a picture is checked against it after naga's own validation, for every
//! constant lightbench may set, so a mismatch is one line in the file's terms (and never a
//! refusal deep in wgpu, which panics).

use wgpu::naga;

use super::shaders::ShaderError;
use super::uniforms::{FrameUniform, ObjectUniform, ShadowUniform};
use crate::scene::ShadowFilter;

/// The scene shader's entry points: the vertex stage, the one of modes that light per vertex
/// (optional: `vs_main` where a shader has none), the fragment stage.
pub const VERTEX_ENTRY: &str = "vs_main";
pub const PER_VERTEX_ENTRY: &str = "vs_gouraud";
pub const FRAGMENT_ENTRY: &str = "fs_main";

/// The pipeline constants: the light loop's length (required), and the ones a shader written
/// before them may lack (then it is not given them).
pub const LIGHT_COUNT: &str = "LIGHT_COUNT";
pub const RADIANCE: &str = "RADIANCE";
pub const SHADOW_TAPS: &str = "SHADOW_TAPS";
pub const SHADOW_DIAGNOSIS: &str = "SHADOW_DIAGNOSIS";
pub const RELIEF: &str = "RELIEF";
pub const OPTIONAL_CONSTANTS: [&str; 4] = [RADIANCE, SHADOW_TAPS, SHADOW_DIAGNOSIS, RELIEF];

/// The most bytes of private and function variables a shader may hold per invocation: a CPU
/// rasteriser keeps them for every pixel it shades at once (a 64 MiB private array crashed
/// llvmpipe); the built-in shader needs about 1 KiB.
pub const MAX_PRIVATE_BYTES: u64 = 64 << 10;

/// What lightbench binds at one place of a bind group.
#[derive(Clone, Copy, Debug)]
pub enum Resource {
    /// A uniform buffer of this many bytes.
    Uniform(usize),
    /// A filtering sampler.
    Sampler,
    /// A comparison sampler (the shadow maps').
    ComparisonSampler,
    /// A filterable `texture_2d<f32>`.
    Texture,
    /// The shadow maps: a `texture_depth_2d_array`.
    ShadowMaps,
}

/// A binding of a bind group and what is there.
pub struct Slot {
    pub binding: u32,
    pub resource: Resource,
}

/// Group 0, the frame's: the camera and lights, the surface samplers, the shadow maps.
pub const FRAME: [Slot; 6] = [
    Slot {
        binding: 0,
        resource: Resource::Uniform(size_of::<FrameUniform>()),
    },
    Slot {
        binding: 1,
        resource: Resource::Sampler,
    },
    Slot {
        binding: 2,
        resource: Resource::Sampler,
    },
    Slot {
        binding: 3,
        resource: Resource::Uniform(size_of::<ShadowUniform>()),
    },
    Slot {
        binding: 4,
        resource: Resource::ShadowMaps,
    },
    Slot {
        binding: 5,
        resource: Resource::ComparisonSampler,
    },
];

/// Group 1, an object's: its material, its texture, its relief map (half floats, read with
/// `textureLoad`), and its texture again for the repeat sampler (OpenGL, WebGL 2's too, pairs
/// each texture binding with one sampler).
pub const OBJECT: [Slot; 4] = [
    Slot {
        binding: 0,
        resource: Resource::Uniform(size_of::<ObjectUniform>()),
    },
    Slot {
        binding: 1,
        resource: Resource::Texture,
    },
    Slot {
        binding: 2,
        resource: Resource::Texture,
    },
    Slot {
        binding: 3,
        resource: Resource::Texture,
    },
];

/// The groups of a scene pipeline's layout, in order.
const GROUPS: [&[Slot]; 2] = [&FRAME, &OBJECT];

/// The vertex attributes given, by location: position, normal, uv, tangent (`mesh::Vertex`).
pub const VERTEX_ATTRIBUTES: [(&str, naga::VectorSize); 4] = [
    ("position", naga::VectorSize::Tri),
    ("normal", naga::VectorSize::Tri),
    ("uv", naga::VectorSize::Bi),
    ("tangent", naga::VectorSize::Quad),
];

impl Resource {
    /// Its entry in a bind group layout.
    pub fn layout_entry(self, binding: u32) -> wgpu::BindGroupLayoutEntry {
        let ty = match self {
            Resource::Uniform(size) => wgpu::BindingType::Buffer {
                ty: wgpu::BufferBindingType::Uniform,
                has_dynamic_offset: false,
                min_binding_size: wgpu::BufferSize::new(size as u64),
            },
            Resource::Sampler => wgpu::BindingType::Sampler(wgpu::SamplerBindingType::Filtering),
            Resource::ComparisonSampler => {
                wgpu::BindingType::Sampler(wgpu::SamplerBindingType::Comparison)
            }
            Resource::Texture => wgpu::BindingType::Texture {
                sample_type: wgpu::TextureSampleType::Float { filterable: true },
                view_dimension: wgpu::TextureViewDimension::D2,
                multisampled: false,
            },
            Resource::ShadowMaps => wgpu::BindingType::Texture {
                sample_type: wgpu::TextureSampleType::Depth,
                view_dimension: wgpu::TextureViewDimension::D2Array,
                multisampled: false,
            },
        };
        wgpu::BindGroupLayoutEntry {
            binding,
            visibility: wgpu::ShaderStages::VERTEX_FRAGMENT,
            ty,
            count: None,
        }
    }

    /// As WGSL declares it.
    fn wgsl(self) -> String {
        match self {
            Resource::Uniform(size) => format!("a var<uniform> of at most {size} bytes"),
            Resource::Sampler => "a sampler".into(),
            Resource::ComparisonSampler => "a sampler_comparison".into(),
            Resource::Texture => "a texture_2d<f32>".into(),
            Resource::ShadowMaps => "a texture_depth_2d_array".into(),
        }
    }

    /// Whether `var` (of `module`, its types laid out by `layouter`) reads what is bound.
    fn takes(
        self,
        module: &naga::Module,
        layouter: &naga::proc::Layouter,
        var: &naga::GlobalVariable,
    ) -> bool {
        use naga::{ImageClass, ImageDimension, TypeInner};
        let inner = &module.types[var.ty].inner;
        match self {
            Resource::Uniform(size) => {
                var.space == naga::AddressSpace::Uniform && layouter[var.ty].size as usize <= size
            }
            Resource::Sampler => matches!(inner, TypeInner::Sampler { comparison: false }),
            Resource::ComparisonSampler => {
                matches!(inner, TypeInner::Sampler { comparison: true })
            }
            Resource::Texture => matches!(
                inner,
                TypeInner::Image {
                    dim: ImageDimension::D2,
                    arrayed: false,
                    class: ImageClass::Sampled {
                        kind: naga::ScalarKind::Float,
                        multi: false
                    },
                }
            ),
            Resource::ShadowMaps => matches!(
                inner,
                TypeInner::Image {
                    dim: ImageDimension::D2,
                    arrayed: true,
                    class: ImageClass::Depth { multi: false },
                }
            ),
        }
    }
}

/// Every place lightbench binds, as WGSL names them.
fn bound() -> String {
    GROUPS
        .iter()
        .enumerate()
        .map(|(group, slots)| {
            let last = slots.iter().map(|s| s.binding).max().unwrap_or(0);
            format!("@group({group}) @binding(0) to ({last})")
        })
        .collect::<Vec<_>>()
        .join(" and ")
}

/// The bind group layout entries of `slots`.
pub fn layout_entries(slots: &[Slot]) -> Vec<wgpu::BindGroupLayoutEntry> {
    slots
        .iter()
        .map(|s| s.resource.layout_entry(s.binding))
        .collect()
}

/// What a pipeline is made with, as far as the shader sees it: its constants' values and the
/// vertex entry point.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Variant {
    pub lights: u32,
    pub per_vertex: bool,
    pub radiance: bool,
    pub shadow_taps: u32,
    pub diagnosis: bool,
    /// Whether some part drawn has a relief map.
    pub relief: bool,
}

impl Variant {
    /// The pipeline constants given to a shader that declares the optional ones in `declared`
    /// (one written before a constant would be refused with it).
    pub fn constants(self, declared: &[&str]) -> Vec<(&'static str, f64)> {
        let flag = |on: bool| f64::from(u8::from(on));
        let optional = [
            (RADIANCE, flag(self.radiance)),
            (SHADOW_TAPS, f64::from(self.shadow_taps)),
            (SHADOW_DIAGNOSIS, flag(self.diagnosis)),
            (RELIEF, flag(self.relief)),
        ];
        std::iter::once((LIGHT_COUNT, f64::from(self.lights)))
            .chain(
                optional
                    .into_iter()
                    .filter(|(name, _)| declared.contains(name)),
            )
            .collect()
    }

    /// Its constants as WGSL writes them, for a message.
    pub fn describe(self) -> String {
        let mut words: Vec<String> = self
            .constants(&OPTIONAL_CONSTANTS)
            .iter()
            .map(|(name, value)| format!("{name} = {value}"))
            .collect();
        if self.per_vertex {
            words.push(PER_VERTEX_ENTRY.into());
        }
        words.join(", ")
    }

    /// Every value each constant may take, one at a time from the simplest pipeline (the
    /// constants act apart in any shader that is not built to fail for one pair only): every
    /// light count, both vertex stages, both targets, each filter's taps, the diagnostic view,
    /// relief maps.
    fn each_value() -> Vec<Variant> {
        let base = Variant {
            lights: 1,
            per_vertex: false,
            radiance: false,
            shadow_taps: 0,
            diagnosis: false,
            relief: false,
        };
        let lights =
            (0..=crate::limits::MAX_LIGHTS as u32).map(|lights| Variant { lights, ..base });
        let taps = ShadowFilter::ALL.iter().map(|f| Variant {
            shadow_taps: f.taps().len() as u32,
            ..base
        });
        lights
            .chain(taps)
            .chain([
                Variant {
                    per_vertex: true,
                    ..base
                },
                Variant {
                    radiance: true,
                    ..base
                },
                Variant {
                    diagnosis: true,
                    ..base
                },
                Variant {
                    relief: true,
                    ..base
                },
            ])
            .collect()
    }
}

/// What a checked scene shader has of the optional parts.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Fitted {
    /// Its entry point for modes that light per vertex: `vs_gouraud`, or `vs_main` in a shader
    /// written before it (whose `vs_main` lights Gouraud's vertices itself).
    pub per_vertex_entry: &'static str,
    /// Which of [`OPTIONAL_CONSTANTS`] it declares.
    pub constants: Vec<&'static str>,
}

/// Checks `source` as a scene shader, as [`super::shaders::check`] does (its bounds, naga's
/// parse and validation) and then against what lightbench binds, calls and sets ([`check`]),
/// with no GPU: what it has of the optional parts where it can be drawn with.
pub fn check_scene(file: &str, source: &str) -> Result<Fitted, ShaderError> {
    let (module, info) = super::shaders::check(file, source)?;
    crate::guard::without_panic(|| check(file, source, &module, &info)).unwrap_or_else(|| {
        Err(ShaderError {
            file: file.to_string(),
            at: None,
            message: "its constants could not be checked; look for an unusual construct".into(),
        })
    })
}

/// Checks a module naga has validated against what lightbench binds, calls and sets: one
/// error naming the declaration, in WGSL's words.
pub fn check(
    file: &str,
    source: &str,
    module: &naga::Module,
    info: &naga::valid::ModuleInfo,
) -> Result<Fitted, ShaderError> {
    let error = |span: naga::Span, message: String| {
        let at = span.location(source);
        let at = span
            .is_defined()
            .then(|| super::shaders::place(source, at.line_number, at.line_position));
        ShaderError {
            file: file.to_string(),
            at,
            message,
        }
    };
    let whole = |message: String| error(naga::Span::default(), message);
    let entry = |name: &str, stage: naga::ShaderStage| {
        module
            .entry_points
            .iter()
            .enumerate()
            .find(|(_, e)| e.name == name && e.stage == stage)
    };
    let stage_word = |stage| match stage {
        naga::ShaderStage::Vertex => "@vertex",
        _ => "@fragment",
    };
    let required = |name: &str, stage| {
        entry(name, stage).ok_or_else(|| {
            let other = module.entry_points.iter().find(|e| e.name == name);
            whole(match other {
                Some(_) => format!("{name} must be a {} entry point", stage_word(stage)),
                None => format!(
                    "there is no {} fn {name}: lightbench draws with {VERTEX_ENTRY} (and \
                     {PER_VERTEX_ENTRY} where there is one) and {FRAGMENT_ENTRY}",
                    stage_word(stage)
                ),
            })
        })
    };
    let vertex = required(VERTEX_ENTRY, naga::ShaderStage::Vertex)?;
    let fragment = required(FRAGMENT_ENTRY, naga::ShaderStage::Fragment)?;
    let per_vertex = entry(PER_VERTEX_ENTRY, naga::ShaderStage::Vertex);
    if per_vertex.is_none()
        && module
            .entry_points
            .iter()
            .any(|e| e.name == PER_VERTEX_ENTRY)
    {
        return Err(whole(format!(
            "{PER_VERTEX_ENTRY} must be a @vertex entry point"
        )));
    }
    let mut stages = vec![vertex, fragment];
    stages.extend(per_vertex);

    let mut layouter = naga::proc::Layouter::default();
    layouter
        .update(module.to_ctx())
        .map_err(|e| whole(format!("cannot lay out its types: {e}")))?;

    // Every resource a stage reads must be what lightbench binds there.
    for (handle, var) in module.global_variables.iter() {
        let used = stages
            .iter()
            .any(|(i, _)| !info.get_entry_point(*i)[handle].is_empty());
        let (Some(binding), true) = (&var.binding, used) else {
            continue;
        };
        let name = var.name.as_deref().unwrap_or("a variable");
        let span = module.global_variables.get_span(handle);
        let slot = GROUPS
            .get(binding.group as usize)
            .and_then(|slots| slots.iter().find(|s| s.binding == binding.binding));
        let Some(slot) = slot else {
            return Err(error(
                span,
                format!(
                    "{name} is at @group({}) @binding({}), where lightbench binds nothing \
                     (it binds {})",
                    binding.group,
                    binding.binding,
                    bound()
                ),
            ));
        };
        if !slot.resource.takes(module, &layouter, var) {
            return Err(error(
                span,
                format!(
                    "{name} at @group({}) @binding({}) must be {}, as lightbench binds there",
                    binding.group,
                    binding.binding,
                    slot.resource.wgsl()
                ),
            ));
        }
    }

    // The vertex stages read only the attributes given; the fragment stage writes a colour
    // and reads only what each vertex stage writes.
    for (_, ep) in stages
        .iter()
        .filter(|(_, e)| e.stage == naga::ShaderStage::Vertex)
    {
        for (Varying { location, ty, .. }, span) in locations(module, &ep.function.arguments) {
            let attribute = VERTEX_ATTRIBUTES.get(location as usize);
            let float = matches!(
                module.types[ty].inner,
                naga::TypeInner::Vector {
                    scalar: naga::Scalar::F32,
                    ..
                } | naga::TypeInner::Scalar(naga::Scalar::F32)
            );
            match attribute {
                Some(_) if float => {}
                Some((attribute, size)) => {
                    return Err(error(
                        span,
                        format!(
                            "{}'s @location({location}) is the {attribute}, a vec{}<f32>",
                            ep.name, *size as u8
                        ),
                    ));
                }
                None => {
                    return Err(error(
                        span,
                        format!(
                            "{} reads @location({location}); lightbench gives @location(0) \
                             position, (1) normal and (2) uv",
                            ep.name
                        ),
                    ));
                }
            }
        }
    }
    let fragment_ep = fragment.1;
    let colour = fragment_ep.function.result.as_ref().and_then(|r| {
        result_locations(module, r)
            .into_iter()
            .find(|v| v.location == 0)
    });
    let writes_colour = colour.is_some_and(|v| {
        matches!(
            module.types[v.ty].inner,
            naga::TypeInner::Vector {
                size: naga::VectorSize::Quad,
                scalar: naga::Scalar::F32,
            }
        )
    });
    if !writes_colour {
        return Err(whole(format!(
            "{FRAGMENT_ENTRY} must return a vec4<f32> at @location(0), the colour drawn"
        )));
    }
    let inputs = locations(module, &fragment_ep.function.arguments);
    for (_, vertex_ep) in stages
        .iter()
        .filter(|(_, e)| e.stage == naga::ShaderStage::Vertex)
    {
        let outputs = vertex_ep
            .function
            .result
            .as_ref()
            .map(|r| result_locations(module, r))
            .unwrap_or_default();
        for &(input, span) in &inputs {
            let location = input.location;
            let what = match outputs.iter().find(|v| v.location == location) {
                None => "does not write it",
                Some(v) if module.types[v.ty].inner != module.types[input.ty].inner => {
                    "writes another type there"
                }
                Some(v)
                    if (v.interpolation, v.sampling) != (input.interpolation, input.sampling) =>
                {
                    "interpolates it otherwise (@interpolate must be the same)"
                }
                Some(_) => continue,
            };
            return Err(error(
                span,
                format!(
                    "{FRAGMENT_ENTRY} reads @location({location}), and {} {what}",
                    vertex_ep.name
                ),
            ));
        }
    }

    // A CPU rasteriser holds every invocation's variables at once.
    let private: u64 = module
        .global_variables
        .iter()
        .filter(|(_, v)| {
            matches!(
                v.space,
                naga::AddressSpace::Private | naga::AddressSpace::WorkGroup
            )
        })
        .map(|(_, v)| u64::from(layouter[v.ty].size))
        .chain(
            module
                .functions
                .iter()
                .map(|(_, f)| f)
                .chain(module.entry_points.iter().map(|e| &e.function))
                .flat_map(|f| f.local_variables.iter())
                .map(|(_, v)| u64::from(layouter[v.ty].size)),
        )
        .sum();
    if private > MAX_PRIVATE_BYTES {
        return Err(whole(format!(
            "its private and function variables take {private} bytes, more than the {} KiB \
             allowed per pixel",
            MAX_PRIVATE_BYTES >> 10
        )));
    }

    // The constants: LIGHT_COUNT must be one lightbench can set, and every value it sets must
    // give a valid shader.
    let declared = |name: &str| {
        module
            .overrides
            .iter()
            .any(|(_, o)| o.name.as_deref() == Some(name))
    };
    if !declared(LIGHT_COUNT) {
        let constant = module
            .constants
            .iter()
            .find(|(_, c)| c.name.as_deref() == Some(LIGHT_COUNT));
        return Err(match constant {
            Some((handle, _)) => error(
                module.constants.get_span(handle),
                format!(
                    "{LIGHT_COUNT} must be an override (lightbench sets it to the number of \
                     lights on): override {LIGHT_COUNT}: u32 = 1u;"
                ),
            ),
            None => whole(format!(
                "it declares no override {LIGHT_COUNT} (the number of lights on, which \
                 lightbench sets): override {LIGHT_COUNT}: u32 = 1u;"
            )),
        });
    }
    let constants: Vec<&'static str> = OPTIONAL_CONSTANTS
        .into_iter()
        .filter(|name| declared(name))
        .collect();
    let per_vertex_entry = if per_vertex.is_some() {
        PER_VERTEX_ENTRY
    } else {
        VERTEX_ENTRY
    };
    for variant in Variant::each_value() {
        let mut values = naga::back::PipelineConstants::default();
        for (name, value) in variant.constants(&constants) {
            values.insert(name.to_string(), value);
        }
        let vertex_entry = if variant.per_vertex {
            per_vertex_entry
        } else {
            VERTEX_ENTRY
        };
        for (stage, name) in [
            (naga::ShaderStage::Vertex, vertex_entry),
            (naga::ShaderStage::Fragment, FRAGMENT_ENTRY),
        ] {
            naga::back::pipeline_constants::process_overrides(
                module,
                info,
                Some((stage, name)),
                &values,
            )
            .map_err(|e| {
                whole(format!(
                    "with {} it is not valid: {}",
                    variant.describe(),
                    super::shaders::error_chain(&e)
                ))
            })?;
        }
    }
    Ok(Fitted {
        per_vertex_entry,
        constants,
    })
}

/// The `@location`s of an entry point's arguments (or their structs' members), with type and
/// place.
fn locations(
    module: &naga::Module,
    arguments: &[naga::FunctionArgument],
) -> Vec<(Varying, naga::Span)> {
    arguments
        .iter()
        .flat_map(|a| {
            let span = module.types.get_span(a.ty);
            varyings(module, a.binding.as_ref(), a.ty)
                .into_iter()
                .map(move |v| (v, span))
        })
        .collect()
}

/// A value passed at a `@location`: where, its type, how it is interpolated.
#[derive(Clone, Copy)]
struct Varying {
    location: u32,
    ty: naga::Handle<naga::Type>,
    interpolation: Option<naga::Interpolation>,
    sampling: Option<naga::Sampling>,
}

/// The `@location`s of a value bound as `binding` (or, for a struct, of its members).
fn varyings(
    module: &naga::Module,
    binding: Option<&naga::Binding>,
    ty: naga::Handle<naga::Type>,
) -> Vec<Varying> {
    let one = |binding: Option<&naga::Binding>, ty| match binding {
        Some(&naga::Binding::Location {
            location,
            interpolation,
            sampling,
            ..
        }) => Some(Varying {
            location,
            ty,
            interpolation,
            sampling,
        }),
        _ => None,
    };
    match (binding, &module.types[ty].inner) {
        (None, naga::TypeInner::Struct { members, .. }) => members
            .iter()
            .filter_map(|m| one(m.binding.as_ref(), m.ty))
            .collect(),
        _ => one(binding, ty).into_iter().collect(),
    }
}

/// The `@location`s an entry point returns.
fn result_locations(module: &naga::Module, result: &naga::FunctionResult) -> Vec<Varying> {
    varyings(module, result.binding.as_ref(), result.ty)
}
