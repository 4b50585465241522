//! What each draw call costs the process's memory, apart from lightbench's renderer: a
//! one-triangle pipeline drawn N times a frame for 200 frames into a small target, waiting for
//! the GPU each frame, with one bind group for every draw or a bind group per draw, and the
//! RSS growth per draw printed for each, with a texture and sampler bound per draw, and indexed
//! with a vertex buffer. On lavapipe (Mesa 22.3) none of these grows the process: what grew
//! lightbench's draws by about 190 KB each was its vertex stage, the light loop behind a branch
//! on a uniform (found with `draw_memory` and `LIGHTBENCH_SHADERS`, taking the shader apart;
//! Gouraud has its own vertex entry point since).
//! `cargo run --release --example draw_calls_memory [DRAWS]`.

use lightbench::render::Gpu;

fn rss_kb() -> u64 {
    std::fs::read_to_string("/proc/self/status")
        .ok()
        .and_then(|s| {
            s.lines()
                .find(|l| l.starts_with("VmRSS:"))
                .and_then(|l| l[6..].trim().trim_end_matches(" kB").trim().parse().ok())
        })
        .unwrap_or(0)
}

const SHADER: &str = "
@group(0) @binding(0) var<uniform> offset: vec4<f32>;
@vertex fn vs(@builtin(vertex_index) i: u32) -> @builtin(position) vec4<f32> {
    let corner = vec2(f32(i & 1u), f32(i >> 1u)) * 0.1;
    return vec4(corner + offset.xy, 0.0, 1.0);
}
@vertex fn vs_buffer(@location(0) corner: vec2<f32>) -> @builtin(position) vec4<f32> {
    return vec4(corner * 0.1 + offset.xy, 0.0, 1.0);
}
@fragment fn fs() -> @location(0) vec4<f32> { return vec4(1.0, 0.5, 0.2, 1.0); }
@group(1) @binding(0) var image: texture_2d<f32>;
@group(1) @binding(1) var image_sampler: sampler;
@fragment fn fs_texture(@builtin(position) p: vec4<f32>) -> @location(0) vec4<f32> {
    return textureSample(image, image_sampler, p.xy / 48.0);
}
";

fn main() {
    let draws: usize = std::env::args()
        .nth(1)
        .and_then(|a| a.parse().ok())
        .unwrap_or(100);
    let gpu = Gpu::new().unwrap_or_else(|e| panic!("{e}"));
    let device = &gpu.device;
    let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
        label: None,
        source: wgpu::ShaderSource::Wgsl(SHADER.into()),
    });
    let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
        label: None,
        entries: &[wgpu::BindGroupLayoutEntry {
            binding: 0,
            visibility: wgpu::ShaderStages::VERTEX,
            ty: wgpu::BindingType::Buffer {
                ty: wgpu::BufferBindingType::Uniform,
                has_dynamic_offset: false,
                min_binding_size: None,
            },
            count: None,
        }],
    });
    let pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
        label: None,
        bind_group_layouts: &[Some(&layout)],
        immediate_size: 0,
    });
    let texture_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
        label: None,
        entries: &[
            wgpu::BindGroupLayoutEntry {
                binding: 0,
                visibility: wgpu::ShaderStages::FRAGMENT,
                ty: wgpu::BindingType::Texture {
                    sample_type: wgpu::TextureSampleType::Float { filterable: true },
                    view_dimension: wgpu::TextureViewDimension::D2,
                    multisampled: false,
                },
                count: None,
            },
            wgpu::BindGroupLayoutEntry {
                binding: 1,
                visibility: wgpu::ShaderStages::FRAGMENT,
                ty: wgpu::BindingType::Sampler(wgpu::SamplerBindingType::Filtering),
                count: None,
            },
        ],
    });
    let textured_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
        label: None,
        bind_group_layouts: &[Some(&layout), Some(&texture_layout)],
        immediate_size: 0,
    });
    let image = device.create_texture(&wgpu::TextureDescriptor {
        label: None,
        size: wgpu::Extent3d {
            width: 64,
            height: 64,
            depth_or_array_layers: 1,
        },
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format: wgpu::TextureFormat::Rgba8Unorm,
        usage: wgpu::TextureUsages::TEXTURE_BINDING,
        view_formats: &[],
    });
    let image_view = image.create_view(&Default::default());
    let sampler = device.create_sampler(&Default::default());
    let texture_groups: Vec<wgpu::BindGroup> = (0..draws)
        .map(|_| {
            device.create_bind_group(&wgpu::BindGroupDescriptor {
                label: None,
                layout: &texture_layout,
                entries: &[
                    wgpu::BindGroupEntry {
                        binding: 0,
                        resource: wgpu::BindingResource::TextureView(&image_view),
                    },
                    wgpu::BindGroupEntry {
                        binding: 1,
                        resource: wgpu::BindingResource::Sampler(&sampler),
                    },
                ],
            })
        })
        .collect();
    let textured_pipeline = device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
        label: None,
        layout: Some(&textured_layout),
        vertex: wgpu::VertexState {
            module: &module,
            entry_point: Some("vs"),
            compilation_options: Default::default(),
            buffers: &[],
        },
        fragment: Some(wgpu::FragmentState {
            module: &module,
            entry_point: Some("fs_texture"),
            compilation_options: Default::default(),
            targets: &[Some(wgpu::TextureFormat::Rgba8Unorm.into())],
        }),
        primitive: wgpu::PrimitiveState {
            topology: wgpu::PrimitiveTopology::TriangleStrip,
            ..Default::default()
        },
        depth_stencil: None,
        multisample: Default::default(),
        multiview_mask: None,
        cache: None,
    });
    let format = wgpu::TextureFormat::Rgba8Unorm;
    let pipeline = device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
        label: None,
        layout: Some(&pipeline_layout),
        vertex: wgpu::VertexState {
            module: &module,
            entry_point: Some("vs"),
            compilation_options: Default::default(),
            buffers: &[],
        },
        fragment: Some(wgpu::FragmentState {
            module: &module,
            entry_point: Some("fs"),
            compilation_options: Default::default(),
            targets: &[Some(format.into())],
        }),
        primitive: wgpu::PrimitiveState {
            topology: wgpu::PrimitiveTopology::TriangleStrip,
            ..Default::default()
        },
        depth_stencil: None,
        multisample: Default::default(),
        multiview_mask: None,
        cache: None,
    });
    let mut buffers = Vec::new();
    let buffer_pipeline = device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
        label: None,
        layout: Some(&pipeline_layout),
        vertex: wgpu::VertexState {
            module: &module,
            entry_point: Some("vs_buffer"),
            compilation_options: Default::default(),
            buffers: &[Some(wgpu::VertexBufferLayout {
                array_stride: 8,
                step_mode: wgpu::VertexStepMode::Vertex,
                attributes: &wgpu::vertex_attr_array![0 => Float32x2],
            })],
        },
        fragment: Some(wgpu::FragmentState {
            module: &module,
            entry_point: Some("fs"),
            compilation_options: Default::default(),
            targets: &[Some(format.into())],
        }),
        primitive: Default::default(),
        depth_stencil: None,
        multisample: Default::default(),
        multiview_mask: None,
        cache: None,
    });
    let (vertices, indices) = {
        use wgpu::util::DeviceExt;
        let corners: [f32; 8] = [0.0, 0.0, 1.0, 0.0, 0.0, 1.0, 1.0, 1.0];
        let indices: [u32; 6] = [0, 1, 2, 2, 1, 3];
        (
            device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: None,
                contents: bytemuck::cast_slice(&corners),
                usage: wgpu::BufferUsages::VERTEX,
            }),
            device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: None,
                contents: bytemuck::cast_slice(&indices),
                usage: wgpu::BufferUsages::INDEX,
            }),
        )
    };
    let groups: Vec<wgpu::BindGroup> = (0..draws)
        .map(|k| {
            use wgpu::util::DeviceExt;
            let offset = [k as f32 / draws as f32 - 0.5, 0.0, 0.0, 0.0];
            let buffer = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: None,
                contents: bytemuck::cast_slice(&offset),
                usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            });
            buffers.push(buffer.clone());
            device.create_bind_group(&wgpu::BindGroupDescriptor {
                label: None,
                layout: &layout,
                entries: &[wgpu::BindGroupEntry {
                    binding: 0,
                    resource: buffer.as_entire_binding(),
                }],
            })
        })
        .collect();
    let target = device.create_texture(&wgpu::TextureDescriptor {
        label: None,
        size: wgpu::Extent3d {
            width: 48,
            height: 48,
            depth_or_array_layers: 1,
        },
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format,
        usage: wgpu::TextureUsages::RENDER_ATTACHMENT,
        view_formats: &[],
    });
    let view = target.create_view(&Default::default());
    let frame = |one_group: bool, write: bool, indexed: bool, textured: bool| {
        if write {
            for (k, buffer) in buffers.iter().enumerate() {
                let offset = [k as f32 / draws as f32 - 0.5, 0.0, 0.0, 0.0];
                gpu.queue
                    .write_buffer(buffer, 0, bytemuck::cast_slice(&offset));
            }
        }
        let mut encoder = device.create_command_encoder(&Default::default());
        {
            let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
                label: None,
                color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                    view: &view,
                    depth_slice: None,
                    resolve_target: None,
                    ops: wgpu::Operations {
                        load: wgpu::LoadOp::Clear(wgpu::Color::BLACK),
                        store: wgpu::StoreOp::Store,
                    },
                })],
                ..Default::default()
            });
            pass.set_pipeline(match (indexed, textured) {
                (true, _) => &buffer_pipeline,
                (false, true) => &textured_pipeline,
                (false, false) => &pipeline,
            });
            for (k, group) in groups.iter().enumerate() {
                if !one_group || k == 0 {
                    pass.set_bind_group(0, group, &[]);
                }
                if textured {
                    pass.set_bind_group(1, &texture_groups[k], &[]);
                }
                if indexed {
                    pass.set_vertex_buffer(0, vertices.slice(..));
                    pass.set_index_buffer(indices.slice(..), wgpu::IndexFormat::Uint32);
                    pass.draw_indexed(0..6, 0, 0..1);
                } else {
                    pass.draw(0..4, 0..1);
                }
            }
        }
        gpu.queue.submit([encoder.finish()]);
        let _ = device.poll(wgpu::PollType::wait_indefinitely());
    };
    for (name, one_group, write, indexed, textured) in [
        ("one bind group", true, false, false, false),
        ("a bind group per draw", false, false, false, false),
        (
            "a bind group per draw, its uniform written each frame",
            false,
            true,
            false,
            false,
        ),
        ("indexed, with a vertex buffer", false, false, true, false),
        (
            "a texture and sampler bound per draw",
            false,
            false,
            false,
            true,
        ),
    ] {
        for _ in 0..20 {
            frame(one_group, write, indexed, textured);
        }
        let before = rss_kb();
        for _ in 0..200 {
            frame(one_group, write, indexed, textured);
        }
        let grown = rss_kb().saturating_sub(before);
        println!(
            "{draws} draws a frame, {name}, on {}: RSS +{grown} KB over 200 frames ({:.2} KB a draw)",
            gpu.describe(),
            grown as f64 / (200 * draws) as f64
        );
    }
}
