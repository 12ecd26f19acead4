//! The one kind of texture every pass here makes: a 2D frame of one mip
//! level and one sample, in one format, viewed as that format only.

/// A `width` × `height` frame texture of `format` with `usage`.
pub fn create_frame_texture(
    device: &wgpu::Device,
    label: &str,
    (width, height): (u32, u32),
    format: wgpu::TextureFormat,
    usage: wgpu::TextureUsages,
) -> wgpu::Texture {
    device.create_texture(&wgpu::TextureDescriptor {
        label: Some(label),
        size: wgpu::Extent3d { width, height, depth_or_array_layers: 1 },
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format,
        usage,
        view_formats: &[],
    })
}

/// A view of all of a new [`create_frame_texture`], for the many callers
/// that need only the view (it keeps its texture alive).
pub fn create_frame_view(
    device: &wgpu::Device,
    label: &str,
    size: (u32, u32),
    format: wgpu::TextureFormat,
    usage: wgpu::TextureUsages,
) -> wgpu::TextureView {
    create_frame_texture(device, label, size, format, usage).create_view(&wgpu::TextureViewDescriptor::default())
}
