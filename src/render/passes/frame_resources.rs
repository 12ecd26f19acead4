//! The textures and buffers a tracer's passes share, at the traced size:
//! made for what its pass list names, with the usages its passes need of
//! them, and made again only when the size changes.

use super::texture::create_frame_view;
use crate::render::forms::pass::{DrawTarget, Pass, Work};
use crate::render::interface::bindings::{BindingKind, Resource, LIST_HEADER_BYTES};
use crate::render::interface::formats::{MARK_FORMAT, PROBE_FORMAT};

/// The traced size for a target of `size` at `scale`: each side rounded,
/// at least one pixel.
pub fn traced_size(size: (u32, u32), scale: f64) -> (u32, u32) {
    let side = |length: u32| ((f64::from(length) * scale).round() as u32).max(1);
    (side(size.0), side(size.1))
}

/// The usages `passes` need of the texture behind `resource`.
pub fn texture_usage(passes: &[Pass], resource: Resource) -> wgpu::TextureUsages {
    let mut usage = wgpu::TextureUsages::empty();
    for pass in passes {
        match pass.work {
            Work::Draw { onto: DrawTarget::Output, .. } if resource == Resource::Output => {
                usage |= wgpu::TextureUsages::RENDER_ATTACHMENT
            }
            Work::Draw { onto: DrawTarget::Probes, .. } if resource == Resource::Probes => {
                usage |= wgpu::TextureUsages::RENDER_ATTACHMENT
            }
            Work::Draw { marks: Some(_), .. } if resource == Resource::Marks => {
                usage |= wgpu::TextureUsages::RENDER_ATTACHMENT
            }
            _ => {}
        }
        for binding in pass.bindings.iter().filter(|binding| binding.resource == resource) {
            usage |= match binding.kind {
                BindingKind::StorageTexture { .. } => wgpu::TextureUsages::STORAGE_BINDING,
                BindingKind::Texture { .. } => wgpu::TextureUsages::TEXTURE_BINDING,
                BindingKind::Uniform { .. } | BindingKind::StorageBuffer { .. } => wgpu::TextureUsages::empty(),
            };
        }
    }
    usage
}

/// What the passes share at one traced size; `None` where no pass uses it.
pub struct FrameResources {
    pub size: (u32, u32),
    /// The tracer's own output, where it is copied onto the target.
    pub output: Option<wgpu::TextureView>,
    pub probes: Option<wgpu::TextureView>,
    pub marks: Option<wgpu::TextureView>,
    pub list: Option<wgpu::Buffer>,
}

impl FrameResources {
    /// What `passes` use at `size`; the output a texture of `own_output`'s
    /// format where given.
    pub fn new(
        device: &wgpu::Device,
        passes: &[Pass],
        size: (u32, u32),
        own_output: Option<wgpu::TextureFormat>,
    ) -> Self {
        let used = |resource: Resource| passes.iter().any(|pass| pass.uses(resource));
        let texture = |resource: Resource, label: &str, format: wgpu::TextureFormat| {
            used(resource).then(|| create_frame_view(device, label, size, format, texture_usage(passes, resource)))
        };
        Self {
            size,
            output: own_output.and_then(|format| texture(Resource::Output, "traced frame", format)),
            probes: texture(Resource::Probes, "adaptive probes", PROBE_FORMAT),
            marks: texture(Resource::Marks, "adaptive marks", MARK_FORMAT),
            list: used(Resource::FullPathList).then(|| create_list(device, size)),
        }
    }
}

/// The full-path list for a frame of `size`: room for every pixel where
/// the device allows it; the shader traces any pixel that finds the list
/// full where it stands.
fn create_list(device: &wgpu::Device, size: (u32, u32)) -> wgpu::Buffer {
    let limits = device.limits();
    let largest = limits.max_storage_buffer_binding_size.min(limits.max_buffer_size);
    let pixels = u64::from(size.0) * u64::from(size.1);
    device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("adaptive compute full-path list"),
        size: (LIST_HEADER_BYTES + 4 * pixels).min(largest / 4 * 4),
        usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::INDIRECT | wgpu::BufferUsages::COPY_DST,
        mapped_at_creation: false,
    })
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
