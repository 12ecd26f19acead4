//! What the window's host needs from the GPU: the surface, its
//! configuration and the device, built at start and built again as a whole
//! after a lost device.

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;

use anyhow::{anyhow, Context as _};
use winit::window::Window;

use crate::config::PresentMode;
use crate::gpu::{self, Gpu};
use crate::render::{Target, FRAME_FORMAT};

pub struct GpuParts {
    pub surface: wgpu::Surface<'static>,
    pub surface_config: wgpu::SurfaceConfiguration,
    /// The non-sRGB view format the renderer draws into.
    pub view_format: wgpu::TextureFormat,
    /// What the renderer draws onto: the view format, and whether the
    /// surface is a storage texture the compute pass writes directly.
    pub target: Target,
    pub gpu: Gpu,
    /// Set by wgpu's device-lost callback.
    device_lost: Arc<AtomicBool>,
    /// Whether the surface accepts copies, which showing the average needs.
    pub surface_accepts_copies: bool,
    /// The present modes the surface offers.
    offered_present_modes: Vec<wgpu::PresentMode>,
    /// The present mode asked for (the surface's may be its fallback).
    wanted_present: PresentMode,
}

impl GpuParts {
    pub fn new(window: &Arc<Window>, present: PresentMode) -> anyhow::Result<Self> {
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
        // A surface that may be a storage texture is taken in the compute
        // pass's format where it offers that, so that the compute pass
        // writes it without the copy.
        let storage_usage = capabilities.usages.contains(wgpu::TextureUsages::STORAGE_BINDING);
        let (format, view_format) = choose_formats(&capabilities.formats, storage_usage).ok_or_else(|| {
            anyhow!("the window's surface offers no 8-bit RGBA or BGRA format: {:?}", capabilities.formats)
        })?;
        let target = if storage_usage && format == FRAME_FORMAT {
            Target::storage(format)
        } else {
            Target::attachment(view_format)
        };
        let physical = window.inner_size();
        // Copies into the surface show the converging average.
        let surface_accepts_copies = capabilities.usages.contains(wgpu::TextureUsages::COPY_DST);
        let mut usage = wgpu::TextureUsages::RENDER_ATTACHMENT;
        if surface_accepts_copies {
            usage |= wgpu::TextureUsages::COPY_DST;
        }
        let usage = target.usage(usage);
        let offered_present_modes = capabilities.present_modes.clone();
        let (present_mode, _) = choose_present_mode(present, &offered_present_modes);
        let surface_config = wgpu::SurfaceConfiguration {
            usage,
            format,
            width: physical.width,
            height: physical.height,
            present_mode,
            desired_maximum_frame_latency: 2,
            alpha_mode: capabilities.alpha_modes.first().copied().unwrap_or(wgpu::CompositeAlphaMode::Auto),
            view_formats: if view_format == format { vec![] } else { vec![view_format] },
            ..surface
                .get_default_config(&gpu.adapter, physical.width.max(1), physical.height.max(1))
                .ok_or_else(|| anyhow!("the adapter cannot present to this window"))?
        };
        Ok(Self {
            surface,
            surface_config,
            view_format,
            target,
            gpu,
            device_lost,
            surface_accepts_copies,
            offered_present_modes,
            wanted_present: present,
        })
    }

    /// Presents frames the way `wanted` says, or falls back to vsync; the
    /// note says so when the surface lacks the mode. Takes effect at the
    /// next `configure`.
    pub fn set_present_mode(&mut self, wanted: PresentMode) -> Option<String> {
        let (mode, note) = choose_present_mode(wanted, &self.offered_present_modes);
        self.surface_config.present_mode = mode;
        self.wanted_present = wanted;
        note
    }

    /// The present mode asked for.
    pub fn present_mode(&self) -> PresentMode {
        self.wanted_present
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

/// The wgpu mode for `wanted` when the surface offers it; else vsync, with
/// a note that names what the surface offers.
fn choose_present_mode(wanted: PresentMode, offered: &[wgpu::PresentMode]) -> (wgpu::PresentMode, Option<String>) {
    let mode = match wanted {
        PresentMode::Vsync => return (wgpu::PresentMode::AutoVsync, None),
        PresentMode::Immediate => wgpu::PresentMode::Immediate,
        PresentMode::Mailbox => wgpu::PresentMode::Mailbox,
    };
    if offered.contains(&mode) {
        return (mode, None);
    }
    let names: Vec<String> = offered.iter().map(|mode| format!("{mode:?}")).collect();
    let note = format!(
        "PRESENT_MODE \"{}\" is not offered by this surface (it offers {}); presenting with vsync",
        wanted.name(),
        names.join(", ")
    );
    (wgpu::PresentMode::AutoVsync, Some(note))
}

/// The surface format and the view format to render through. The original's
/// colours need a non-sRGB view; when the surface offers only sRGB formats,
/// the non-sRGB view of the same texture is used instead. A surface that
/// may be a storage texture (`storage_usage`) is taken in the compute
/// pass's format where it offers it.
fn choose_formats(
    formats: &[wgpu::TextureFormat],
    storage_usage: bool,
) -> Option<(wgpu::TextureFormat, wgpu::TextureFormat)> {
    use wgpu::TextureFormat::{Bgra8Unorm, Bgra8UnormSrgb, Rgba8Unorm, Rgba8UnormSrgb};
    if storage_usage && formats.contains(&FRAME_FORMAT) {
        return Some((FRAME_FORMAT, FRAME_FORMAT));
    }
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
    fn a_present_mode_the_surface_lacks_falls_back_to_vsync_with_a_note() {
        let offered = [wgpu::PresentMode::Fifo, wgpu::PresentMode::Immediate];
        assert_eq!(choose_present_mode(PresentMode::Immediate, &offered), (wgpu::PresentMode::Immediate, None));
        let (mode, note) = choose_present_mode(PresentMode::Mailbox, &offered);
        assert_eq!(mode, wgpu::PresentMode::AutoVsync);
        let note = note.unwrap();
        assert!(note.contains("\"mailbox\" is not offered") && note.contains("Fifo, Immediate"), "{note}");
        assert_eq!(choose_present_mode(PresentMode::Vsync, &[]), (wgpu::PresentMode::AutoVsync, None));
    }

    #[test]
    fn prefers_a_linear_surface_format() {
        use wgpu::TextureFormat::{Bgra8Unorm, Bgra8UnormSrgb};
        assert_eq!(choose_formats(&[Bgra8UnormSrgb, Bgra8Unorm], false), Some((Bgra8Unorm, Bgra8Unorm)));
    }

    #[test]
    fn a_storage_capable_surface_is_taken_in_the_compute_format_where_offered() {
        use wgpu::TextureFormat::{Bgra8Unorm, Rgba8Unorm};
        assert_eq!(choose_formats(&[Bgra8Unorm, Rgba8Unorm], true), Some((Rgba8Unorm, Rgba8Unorm)));
        assert_eq!(choose_formats(&[Bgra8Unorm, Rgba8Unorm], false), Some((Bgra8Unorm, Bgra8Unorm)));
        assert_eq!(choose_formats(&[Bgra8Unorm], true), Some((Bgra8Unorm, Bgra8Unorm)), "BGRA: the copy");
    }

    #[test]
    fn renders_through_a_linear_view_of_an_srgb_surface() {
        use wgpu::TextureFormat::{Bgra8Unorm, Bgra8UnormSrgb, Rgba16Float};
        assert_eq!(choose_formats(&[Rgba16Float, Bgra8UnormSrgb], false), Some((Bgra8UnormSrgb, Bgra8Unorm)));
        assert_eq!(choose_formats(&[Rgba16Float], true), None);
    }
}
