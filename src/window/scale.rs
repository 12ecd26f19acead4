//! `RENDER_SCALE`: the frame traced at a fraction (or a multiple) of the
//! window's pixels into a texture of its own, then filtered onto the window
//! by the copy pass (`render::CopyPass`, `fs_copy` in `shaders/copy.wgsl`).

use crate::render::{create_frame_view, CopyPass};

/// The traced size for a window of `size` at `scale`: each side rounded,
/// at least one pixel.
pub fn traced_size(size: (u32, u32), scale: f64) -> (u32, u32) {
    let side = |length: u32| ((f64::from(length) * scale).round() as u32).max(1);
    (side(size.0), side(size.1))
}

pub struct Scaler {
    device: wgpu::Device,
    format: wgpu::TextureFormat,
    copy: CopyPass,
    traced: Option<Traced>,
}

/// The texture the frame is traced into, and the bind group that reads it.
struct Traced {
    size: (u32, u32),
    view: wgpu::TextureView,
    bind_group: wgpu::BindGroup,
}

impl Scaler {
    /// Traced frames of `format` (the window's view format), filtered onto
    /// targets of the same format.
    pub fn new(device: &wgpu::Device, format: wgpu::TextureFormat) -> Self {
        Self { device: device.clone(), format, copy: CopyPass::new(device, format), traced: None }
    }

    /// The texture to trace a frame of `size` into (made again when the size
    /// changes).
    pub fn target(&mut self, size: (u32, u32)) -> &wgpu::TextureView {
        if self.traced.as_ref().is_none_or(|traced| traced.size != size) {
            let view = create_frame_view(
                &self.device,
                "traced at render scale",
                size,
                self.format,
                wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::TEXTURE_BINDING,
            );
            let bind_group = self.copy.bind(&self.device, &view);
            self.traced = Some(Traced { size, view, bind_group });
        }
        &self.traced.as_ref().expect("made above").view
    }

    /// Filters the traced frame onto `window`, a target of `window_size`.
    pub fn draw(
        &self,
        queue: &wgpu::Queue,
        encoder: &mut wgpu::CommandEncoder,
        window: &wgpu::TextureView,
        window_size: (u32, u32),
    ) {
        let Some(traced) = &self.traced else { return };
        self.copy.draw(queue, encoder, &traced.bind_group, window, window_size, None);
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
