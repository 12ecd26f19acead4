//! What the window needs from the GPU: the surface, its configuration, the
//! device and the renderer, built at start and built again as a whole after
//! a lost device.

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;

use anyhow::{anyhow, Context as _};
use winit::window::Window;

use crate::config::Options;
use crate::gpu::{self, Gpu};
use crate::render::{Renderer, WgslSource};

pub struct GpuParts {
    pub surface: wgpu::Surface<'static>,
    pub surface_config: wgpu::SurfaceConfiguration,
    /// The non-sRGB view format the renderer draws into.
    pub view_format: wgpu::TextureFormat,
    pub gpu: Gpu,
    pub renderer: Renderer,
    /// Set by wgpu's device-lost callback.
    device_lost: Arc<AtomicBool>,
    /// Whether the surface accepts copies, which showing the average needs.
    pub surface_accepts_copies: bool,
}

impl GpuParts {
    pub fn new(window: &Arc<Window>, options: &Options, shader: &WgslSource) -> anyhow::Result<Self> {
        let instance = gpu::new_instance();
        let surface =
            instance.create_surface(Arc::clone(window)).context("cannot create a drawing surface for the window")?;
        let gpu = Gpu::with_instance(instance, Some(&surface))?;
        let device_lost = Arc::new(AtomicBool::new(false));
        let flag = Arc::clone(&device_lost);
        gpu.device.set_device_lost_callback(move |reason, message| {
            log::error!("GPU device lost ({reason:?}): {message}");
            flag.store(true, Ordering::SeqCst);
        });
        let capabilities = surface.get_capabilities(&gpu.adapter);
        let (format, view_format) = choose_formats(&capabilities.formats).ok_or_else(|| {
            anyhow!("the window's surface offers no 8-bit RGBA or BGRA format: {:?}", capabilities.formats)
        })?;
        let physical = window.inner_size();
        // Copies into the surface show the converging average.
        let surface_accepts_copies = capabilities.usages.contains(wgpu::TextureUsages::COPY_DST);
        let usage = if surface_accepts_copies {
            wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_DST
        } else {
            wgpu::TextureUsages::RENDER_ATTACHMENT
        };
        let surface_config = wgpu::SurfaceConfiguration {
            usage,
            format,
            width: physical.width,
            height: physical.height,
            present_mode: wgpu::PresentMode::AutoVsync,
            desired_maximum_frame_latency: 2,
            alpha_mode: capabilities.alpha_modes.first().copied().unwrap_or(wgpu::CompositeAlphaMode::Auto),
            view_formats: if view_format == format { vec![] } else { vec![view_format] },
            ..surface
                .get_default_config(&gpu.adapter, physical.width.max(1), physical.height.max(1))
                .ok_or_else(|| anyhow!("the adapter cannot present to this window"))?
        };
        let renderer = Renderer::new(&gpu.device, view_format, options, shader);
        Ok(Self { surface, surface_config, view_format, gpu, renderer, device_lost, surface_accepts_copies })
    }

    /// Whether wgpu reported the device lost.
    pub fn device_lost(&self) -> bool {
        self.device_lost.load(Ordering::SeqCst)
    }

    /// The surface's size in pixels.
    pub fn size(&self) -> (u32, u32) {
        (self.surface_config.width, self.surface_config.height)
    }

    /// Configures the surface for `width` × `height` (both at least 1).
    pub fn configure(&mut self, width: u32, height: u32) {
        self.surface_config.width = width;
        self.surface_config.height = height;
        self.surface.configure(&self.gpu.device, &self.surface_config);
    }

    /// After a lost surface: a new surface on the same device.
    pub fn recreate_surface(&mut self, window: &Arc<Window>) -> anyhow::Result<()> {
        self.surface = self
            .gpu
            .instance
            .create_surface(Arc::clone(window))
            .context("cannot create a new drawing surface for the window")?;
        Ok(())
    }
}

/// The surface format and the view format to render through. The original's
/// colours need a non-sRGB view; when the surface offers only sRGB formats,
/// the non-sRGB view of the same texture is used instead.
fn choose_formats(formats: &[wgpu::TextureFormat]) -> Option<(wgpu::TextureFormat, wgpu::TextureFormat)> {
    use wgpu::TextureFormat::{Bgra8Unorm, Bgra8UnormSrgb, Rgba8Unorm, Rgba8UnormSrgb};
    let linear = formats.iter().copied().find(|format| matches!(format, Bgra8Unorm | Rgba8Unorm));
    if let Some(format) = linear {
        return Some((format, format));
    }
    formats
        .iter()
        .copied()
        .find(|format| matches!(format, Bgra8UnormSrgb | Rgba8UnormSrgb))
        .map(|format| (format, format.remove_srgb_suffix()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn prefers_a_linear_surface_format() {
        use wgpu::TextureFormat::{Bgra8Unorm, Bgra8UnormSrgb};
        assert_eq!(choose_formats(&[Bgra8UnormSrgb, Bgra8Unorm]), Some((Bgra8Unorm, Bgra8Unorm)));
    }

    #[test]
    fn renders_through_a_linear_view_of_an_srgb_surface() {
        use wgpu::TextureFormat::{Bgra8Unorm, Bgra8UnormSrgb, Rgba16Float};
        assert_eq!(choose_formats(&[Rgba16Float, Bgra8UnormSrgb]), Some((Bgra8UnormSrgb, Bgra8Unorm)));
        assert_eq!(choose_formats(&[Rgba16Float]), None);
    }
}
