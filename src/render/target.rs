//! What the renderer draws into: a colour texture (+ its multisampled twin) and a depth buffer,
//! and the readback of the colour: bytes into an `RgbaImage`, half floats into `f32`s.

use super::RenderError;

/// The colour format everywhere: the bytes hold sRGB-encoded values (the shader encodes), which
/// is what PNG files and egui want.
pub const COLOR_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8Unorm;
pub const DEPTH_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;

/// What a target's pixels hold.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum Pixels {
    /// What the screen and PNG files show: tone mapped, clamped and encoded, in bytes
    /// ([`COLOR_FORMAT`]).
    #[default]
    Display,
    /// The lit value after exposure and before tone mapping, unclamped, in the working colour
    /// space, as half floats (EXR captures). Half floats, not 32-bit: every GPU (and browser)
    /// can blend and multisample them.
    Radiance,
}

impl Pixels {
    pub fn format(self) -> wgpu::TextureFormat {
        match self {
            Pixels::Display => COLOR_FORMAT,
            Pixels::Radiance => wgpu::TextureFormat::Rgba16Float,
        }
    }

    /// Bytes of one pixel.
    pub fn bytes(self) -> u32 {
        match self {
            Pixels::Display => 4,
            Pixels::Radiance => 8,
        }
    }
}

/// A render target of a fixed size and sample count.
pub struct Target {
    pub width: u32,
    pub height: u32,
    /// Samples a pixel: 1 or 4.
    pub msaa: u32,
    pub pixels: Pixels,
    /// The single-sample result; the texture the image is read from.
    pub color: wgpu::Texture,
    pub color_view: wgpu::TextureView,
    /// With MSAA the pass draws here and resolves into `color`.
    msaa_view: Option<wgpu::TextureView>,
    depth_view: wgpu::TextureView,
}

impl Target {
    /// Checks the size against the device (no texture may be 0 wide or above its limit).
    pub fn check_size(device: &wgpu::Device, width: u32, height: u32) -> Result<(), RenderError> {
        let max = device.limits().max_texture_dimension_2d;
        if width == 0 || height == 0 || width > max || height > max {
            return Err(RenderError::Size { width, height, max });
        }
        Ok(())
    }

    pub fn new(
        device: &wgpu::Device,
        width: u32,
        height: u32,
        msaa: u32,
        pixels: Pixels,
    ) -> Result<Target, RenderError> {
        Target::check_size(device, width, height)?;
        if !matches!(msaa, 1 | 4) {
            return Err(RenderError::Msaa(msaa));
        }
        let size = wgpu::Extent3d {
            width,
            height,
            depth_or_array_layers: 1,
        };
        let texture = |label, format, samples, usage| {
            device.create_texture(&wgpu::TextureDescriptor {
                label: Some(label),
                size,
                mip_level_count: 1,
                sample_count: samples,
                dimension: wgpu::TextureDimension::D2,
                format,
                usage,
                view_formats: &[],
            })
        };
        let color = texture(
            "target colour",
            pixels.format(),
            1,
            wgpu::TextureUsages::RENDER_ATTACHMENT
                | wgpu::TextureUsages::COPY_SRC
                | wgpu::TextureUsages::TEXTURE_BINDING,
        );
        let msaa_view = (msaa > 1).then(|| {
            texture(
                "target colour (multisampled)",
                pixels.format(),
                msaa,
                wgpu::TextureUsages::RENDER_ATTACHMENT,
            )
            .create_view(&Default::default())
        });
        let depth_view = texture(
            "target depth",
            DEPTH_FORMAT,
            msaa,
            wgpu::TextureUsages::RENDER_ATTACHMENT,
        )
        .create_view(&Default::default());
        Ok(Target {
            width,
            height,
            msaa,
            pixels,
            color_view: color.create_view(&Default::default()),
            color,
            msaa_view,
            depth_view,
        })
    }

    pub fn aspect(&self) -> f32 {
        self.width as f32 / self.height as f32
    }

    /// The pass's attachments: draw into the multisampled texture and resolve, or draw directly.
    pub(super) fn attachments(
        &self,
        clear: wgpu::Color,
    ) -> (
        wgpu::RenderPassColorAttachment<'_>,
        wgpu::RenderPassDepthStencilAttachment<'_>,
    ) {
        let (view, resolve_target) = match &self.msaa_view {
            Some(msaa) => (msaa, Some(&self.color_view)),
            None => (&self.color_view, None),
        };
        (
            wgpu::RenderPassColorAttachment {
                view,
                depth_slice: None,
                resolve_target,
                ops: wgpu::Operations {
                    load: wgpu::LoadOp::Clear(clear),
                    // The multisampled samples are not needed once resolved.
                    store: if resolve_target.is_some() {
                        wgpu::StoreOp::Discard
                    } else {
                        wgpu::StoreOp::Store
                    },
                },
            },
            wgpu::RenderPassDepthStencilAttachment {
                view: &self.depth_view,
                depth_ops: Some(wgpu::Operations {
                    load: wgpu::LoadOp::Clear(1.0),
                    store: wgpu::StoreOp::Discard,
                }),
                stencil_ops: None,
            },
        )
    }
}

/// Bytes of one row of `width` RGBA8 pixels, padded as texture-to-buffer copies need.
pub fn padded_row_bytes(width: u32) -> u32 {
    padded_row(width * 4)
}

/// `bytes` rounded up to the row alignment of texture-to-buffer copies.
fn padded_row(bytes: u32) -> u32 {
    let align = wgpu::COPY_BYTES_PER_ROW_ALIGNMENT;
    bytes.div_ceil(align) * align
}

/// Copies the whole colour texture of `target` (bytes) back to the CPU.
pub async fn read_pixels(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    texture: &wgpu::Texture,
) -> Result<image::RgbaImage, RenderError> {
    let (width, height) = (texture.width(), texture.height());
    let pixels = read_texture(device, queue, texture, 4, 0, "the image").await?;
    Ok(image::RgbaImage::from_raw(width, height, pixels).expect("the buffer holds every row"))
}

/// Copies the whole colour texture of a [`Pixels::Radiance`] target back to the CPU: RGBA
/// half floats, a row after another.
pub async fn read_radiance(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    texture: &wgpu::Texture,
) -> Result<Vec<half::f16>, RenderError> {
    let halves = read_texture(device, queue, texture, 8, 0, "the image").await?;
    Ok(halves
        .chunks_exact(2)
        .map(|h| half::f16::from_le_bytes([h[0], h[1]]))
        .collect())
}

/// Layer `layer` of a depth texture of floats (a shadow map), a row after another.
pub async fn read_depth_layer(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    texture: &wgpu::Texture,
    layer: u32,
) -> Result<Vec<f32>, RenderError> {
    let bytes = read_texture(device, queue, texture, 4, layer, "a shadow map").await?;
    Ok(bytemuck::pod_collect_to_vec(&bytes))
}

/// A readback's mapping: its result once the GPU has given it, and who waits for it.
#[derive(Default)]
struct Mapping {
    result: Option<Result<(), wgpu::BufferAsyncError>>,
    waker: Option<std::task::Waker>,
}

/// Layer `layer` of the texture's bytes, `pixel_bytes` a pixel, rows without padding; errors
/// say they happened reading `what` back. At once
/// on wgpu's own backends (the GPU is waited for here); on the browser's WebGPU the mapping
/// comes after the page yields, so the page draws meanwhile.
async fn read_texture(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    texture: &wgpu::Texture,
    pixel_bytes: u32,
    layer: u32,
    what: &str,
) -> Result<Vec<u8>, RenderError> {
    let (width, height) = (texture.width(), texture.height());
    let row_bytes = padded_row(width * pixel_bytes);
    let scopes = super::Scopes::push(device);
    let buffer = device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("readback"),
        size: row_bytes as u64 * height as u64,
        usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
        mapped_at_creation: false,
    });
    let mut encoder = device.create_command_encoder(&Default::default());
    encoder.copy_texture_to_buffer(
        wgpu::TexelCopyTextureInfo {
            origin: wgpu::Origin3d {
                x: 0,
                y: 0,
                z: layer,
            },
            ..texture.as_image_copy()
        },
        wgpu::TexelCopyBufferInfo {
            buffer: &buffer,
            layout: wgpu::TexelCopyBufferLayout {
                offset: 0,
                bytes_per_row: Some(row_bytes),
                rows_per_image: Some(height),
            },
        },
        wgpu::Extent3d {
            depth_or_array_layers: 1,
            ..texture.size()
        },
    );
    queue.submit([encoder.finish()]);
    let caught = scopes.pop();
    let slice = buffer.slice(..);
    let mapping = std::sync::Arc::new(std::sync::Mutex::new(Mapping::default()));
    let answer = mapping.clone();
    slice.map_async(wgpu::MapMode::Read, move |result| {
        let mut answer = answer.lock().unwrap_or_else(|p| p.into_inner());
        answer.result = Some(result);
        if let Some(waker) = answer.waker.take() {
            waker.wake();
        }
    });
    super::wait(device)?;
    if let Some(error) = caught.await {
        return Err(RenderError::Gpu(format!("reading {what} back: {error}")));
    }
    std::future::poll_fn(|context| {
        let mut mapping = mapping.lock().unwrap_or_else(|p| p.into_inner());
        match mapping.result.take() {
            Some(result) => std::task::Poll::Ready(result),
            None => {
                mapping.waker = Some(context.waker().clone());
                std::task::Poll::Pending
            }
        }
    })
    .await
    .map_err(|e| RenderError::Gpu(format!("mapping the readback: {e}")))?;
    let mapped = slice
        .get_mapped_range()
        .map_err(|e| RenderError::Gpu(format!("reading the readback: {e}")))?;
    let tight = (width * pixel_bytes) as usize;
    let mut pixels = Vec::with_capacity(tight * height as usize);
    for row in mapped.chunks_exact(row_bytes as usize) {
        pixels.extend_from_slice(&row[..tight]);
    }
    drop(mapped);
    buffer.unmap();
    Ok(pixels)
}
