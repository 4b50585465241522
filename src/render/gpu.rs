//! Finding a GPU: any wgpu adapter will do (a real GPU, lavapipe or llvmpipe).

use super::RenderError;

/// An adapter with its device and queue.
pub struct Gpu {
    pub adapter: wgpu::Adapter,
    pub device: wgpu::Device,
    pub queue: wgpu::Queue,
}

impl Gpu {
    /// Opens the adapter `WGPU_BACKEND` (and `WGPU_POWER_PREF`, `WGPU_ADAPTER_NAME`) point to,
    /// or the best one there is. With none, the error lists every adapter that was seen.
    pub fn new() -> Result<Gpu, RenderError> {
        // Without WGPU_BACKEND, the native APIs first: probing GL (EGL) only when they offer
        // nothing keeps Mesa's start-up complaints off the terminal.
        let adapter = match wgpu::Backends::from_env() {
            Some(backends) => find_adapter(backends),
            None => {
                find_adapter(wgpu::Backends::PRIMARY).or_else(|| find_adapter(wgpu::Backends::GL))
            }
        };
        let Some(adapter) = adapter else {
            let instance = instance_for(wgpu::Backends::all());
            let seen: Vec<String> =
                pollster::block_on(instance.enumerate_adapters(wgpu::Backends::all()))
                    .iter()
                    .map(|a| describe(&a.get_info()))
                    .collect();
            return Err(RenderError::NoAdapter {
                backends: format!(
                    "{:?}",
                    wgpu::Backends::from_env().unwrap_or(wgpu::Backends::all())
                ),
                seen: if seen.is_empty() {
                    "none (install mesa-vulkan-drivers for lavapipe)".into()
                } else {
                    seen.join("; ")
                },
            });
        };
        let (device, queue) = pollster::block_on(adapter.request_device(&wgpu::DeviceDescriptor {
            label: Some("lightbench"),
            // The adapter's own limits: large captures need its full texture size.
            required_limits: adapter.limits(),
            // Compiled pipelines kept between runs, where the adapter can.
            required_features: adapter.features() & wgpu::Features::PIPELINE_CACHE,
            ..Default::default()
        }))
        .map_err(|e| RenderError::Device(format!("{}: {e}", describe(&adapter.get_info()))))?;
        log::info!("using {}", describe(&adapter.get_info()));
        Ok(Gpu {
            adapter,
            device,
            queue,
        })
    }

    /// "llvmpipe (LLVM 15.0.6, 256 bits) (Vulkan, Cpu)"
    pub fn describe(&self) -> String {
        describe(&self.adapter.get_info())
    }
}

fn instance_for(backends: wgpu::Backends) -> wgpu::Instance {
    let mut descriptor = wgpu::InstanceDescriptor::new_without_display_handle_from_env();
    descriptor.backends = backends;
    wgpu::Instance::new(descriptor)
}

/// The adapter `WGPU_ADAPTER_NAME` names (a part of its name), else the one wgpu prefers
/// (`WGPU_POWER_PREF`, high performance by default).
fn find_adapter(backends: wgpu::Backends) -> Option<wgpu::Adapter> {
    let instance = instance_for(backends);
    pollster::block_on(async {
        match std::env::var("WGPU_ADAPTER_NAME")
            .ok()
            .filter(|n| !n.is_empty())
        {
            Some(name) => {
                let wanted = name.to_lowercase();
                instance
                    .enumerate_adapters(backends)
                    .await
                    .into_iter()
                    .find(|a| a.get_info().name.to_lowercase().contains(&wanted))
            }
            None => instance
                .request_adapter(&wgpu::RequestAdapterOptions {
                    power_preference: wgpu::PowerPreference::from_env()
                        .unwrap_or(wgpu::PowerPreference::HighPerformance),
                    force_fallback_adapter: false,
                    compatible_surface: None,
                    apply_limit_buckets: false,
                })
                .await
                .ok(),
        }
    })
}

fn describe(info: &wgpu::AdapterInfo) -> String {
    format!("{} ({:?}, {:?})", info.name, info.backend, info.device_type)
}
