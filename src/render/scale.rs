//! `RENDER_SCALE`: the frame traced at a fraction (or a multiple) of the
//! target's pixels into a 32-bit float texture of its own ([`SCALED_FORMAT`]),
//! then filtered onto the target by the copy pass ([`CopyPass`],
//! `fs_supersampled` or `fs_stretched` in `shaders/copy.wgsl`). The
//! [`super::Renderer`] does it, so the window, `render`, `record` and
//! `bench` all draw a scaled frame the same way.

use super::copy_pass::{CopyPass, CopySource};
use super::interface::SCALED_FORMAT;
use super::texture::create_frame_view;

/// The traced size for a target of `size` at `scale`: each side rounded,
/// at least one pixel.
pub fn traced_size(size: (u32, u32), scale: f64) -> (u32, u32) {
    let side = |length: u32| ((f64::from(length) * scale).round() as u32).max(1);
    (side(size.0), side(size.1))
}

pub struct Scaler {
    device: wgpu::Device,
    copy: CopyPass,
    traced: Option<Traced>,
}

/// The texture the frame is traced into, and the copy's source that reads it.
struct Traced {
    view: wgpu::TextureView,
    source: CopySource,
}

impl Scaler {
    /// Traced frames filtered onto targets of `target_format`.
    pub fn new(device: &wgpu::Device, target_format: wgpu::TextureFormat) -> Self {
        Self { device: device.clone(), copy: CopyPass::new(device, target_format), traced: None }
    }

    /// The texture to trace a frame of `size` into (made again when the size
    /// changes).
    pub fn target(&mut self, size: (u32, u32)) -> &wgpu::TextureView {
        if self.traced.as_ref().is_none_or(|traced| traced.source.size != size) {
            // Drawn by the fragment pass or written by the compute pass.
            let usage = wgpu::TextureUsages::RENDER_ATTACHMENT
                | wgpu::TextureUsages::STORAGE_BINDING
                | wgpu::TextureUsages::TEXTURE_BINDING;
            let view = create_frame_view(&self.device, "traced at render scale", size, SCALED_FORMAT, usage);
            let source = self.copy.bind(&self.device, &view, size);
            self.traced = Some(Traced { view, source });
        }
        &self.traced.as_ref().expect("made above").view
    }

    /// Filters the traced frame onto `target`, a view of `target_size`.
    pub fn draw(
        &self,
        queue: &wgpu::Queue,
        encoder: &mut wgpu::CommandEncoder,
        target: &wgpu::TextureView,
        target_size: (u32, u32),
    ) {
        let Some(traced) = &self.traced else { return };
        self.copy.draw(queue, encoder, &traced.source, target, target_size, None);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_half_scale_traces_a_quarter_of_the_pixels() {
        assert_eq!(traced_size((1000, 563), 0.5), (500, 282));
        assert_eq!(traced_size((1000, 563), 1.0), (1000, 563));
        assert_eq!(traced_size((3, 1), 0.25), (1, 1), "never less than a pixel");
        assert_eq!(traced_size((640, 360), 2.0), (1280, 720));
    }
}
