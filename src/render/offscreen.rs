//! Headless rendering: one frame into a texture, read back as an image.
//!
//! Used by `spheres render` and `record`, the window's screenshots, the
//! sweep's error measurement and the tests alike.

use super::interface::formats::{Target, FLOAT_FORMAT, FRAME_FORMAT};
use super::interface::frame::FrameInputs;
use super::passes::texture::create_frame_texture;
use super::passes::tracer::{Recording, Tracer};
use super::plan::pass_choice::{PassChoice, PassInForce};
use super::renderer::Renderer;
use super::shader::source::WgslSource;
use crate::config::Options;
use crate::gpu::Gpu;

/// Copies from a texture to a buffer need rows padded to this many bytes.
const ROW_ALIGNMENT: u32 = wgpu::COPY_BYTES_PER_ROW_ALIGNMENT;

/// Why a frame could not be rendered offscreen.
#[derive(Debug, thiserror::Error)]
pub enum OffscreenError {
    #[error("a frame of {width}×{height} pixels is not possible: width and height must each be from 1 to {max} on this adapter")]
    BadSize { width: u32, height: u32, max: u32 },
    #[error("a frame of {width}×{height} pixels needs {bytes} bytes to read back, more than this adapter's {max}: render a smaller frame")]
    TooLarge { width: u32, height: u32, bytes: u64, max: u64 },
    #[error("reading the frame back from the GPU failed: {0}")]
    Readback(String),
    #[error("wgpu reported an error while rendering: {0}")]
    Validation(String),
}

/// A renderer with a target texture of one size, reusable across frames.
pub struct OffscreenRenderer {
    renderer: Renderer,
    /// The pass "auto" chose, kept through changes of the options.
    pass: PassInForce,
    target: ReadbackTarget,
}

/// The texture a frame is drawn into and the buffer it is read back through.
struct ReadbackTarget {
    texture: wgpu::Texture,
    view: wgpu::TextureView,
    readback: wgpu::Buffer,
    size: (u32, u32),
    format: wgpu::TextureFormat,
    padded_row_bytes: u32,
}

impl OffscreenRenderer {
    /// The built-in shader into an 8-bit target, as the window and the PNGs
    /// see the frame.
    pub fn new(gpu: &Gpu, options: &Options, size: (u32, u32)) -> Result<Self, OffscreenError> {
        Self::with_shader(gpu, options, size, FRAME_FORMAT, &WgslSource::embedded())
    }

    /// The built-in shader into a target of `format`: [`FRAME_FORMAT`] or
    /// [`FLOAT_FORMAT`].
    pub fn with_format(
        gpu: &Gpu,
        options: &Options,
        size: (u32, u32),
        format: wgpu::TextureFormat,
    ) -> Result<Self, OffscreenError> {
        Self::with_shader(gpu, options, size, format, &WgslSource::embedded())
    }

    /// `source` into a target of `format`: [`FRAME_FORMAT`] or
    /// [`FLOAT_FORMAT`] (an attachment only, so it gets the fragment pass,
    /// which keeps the shader's values unrounded). `PASS = "auto"` is
    /// resolved for `gpu`.
    pub fn with_shader(
        gpu: &Gpu,
        options: &Options,
        size: (u32, u32),
        format: wgpu::TextureFormat,
        source: &WgslSource,
    ) -> Result<Self, OffscreenError> {
        let (width, height) = size;
        let max = gpu.max_texture_size();
        if width == 0 || height == 0 || width > max || height > max {
            return Err(OffscreenError::BadSize { width, height, max });
        }
        // The 8-bit target is the compute pass's format: it writes it directly.
        let target = if format == FRAME_FORMAT { Target::storage(format) } else { Target::attachment(format) };
        let (pass, drawn) = PassInForce::new(gpu, options, source);
        let renderer = Renderer::new(&gpu.device, target, &drawn, source);
        let usage = target.usage(wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC);
        let texture = create_frame_texture(&gpu.device, "offscreen frame", (width, height), format, usage);
        let view = texture.create_view(&wgpu::TextureViewDescriptor::default());
        let pixel_bytes = format.block_copy_size(None).expect("a colour format");
        let padded_row_bytes = (width * pixel_bytes).div_ceil(ROW_ALIGNMENT) * ROW_ALIGNMENT;
        let readback_bytes = u64::from(padded_row_bytes) * u64::from(height);
        let max_buffer = gpu.device.limits().max_buffer_size;
        if readback_bytes > max_buffer {
            return Err(OffscreenError::TooLarge { width, height, bytes: readback_bytes, max: max_buffer });
        }
        let readback = gpu.device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("offscreen readback"),
            size: u64::from(padded_row_bytes) * u64::from(height),
            usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
            mapped_at_creation: false,
        });
        Ok(Self { renderer, pass, target: ReadbackTarget { texture, view, readback, size, format, padded_row_bytes } })
    }

    pub fn size(&self) -> (u32, u32) {
        self.target.size
    }

    /// The options the frames are rendered with, their pass resolved.
    pub fn options(&self) -> &Options {
        self.renderer.drawn().options()
    }

    /// The pass the frames are traced by, and why.
    pub fn pass_choice(&self) -> &PassChoice {
        &self.pass.choice
    }

    /// Renders one frame at `time` with `mouse` into the 8-bit target and
    /// returns its pixels.
    pub fn render(&mut self, gpu: &Gpu, time: f64, mouse: [f32; 4]) -> Result<image::RgbaImage, OffscreenError> {
        let inputs = FrameInputs::new(time, self.target.size, mouse);
        let renderer = &mut self.renderer;
        self.target
            .render_bytes(gpu, |encoder, target| renderer.encode(recording(gpu, encoder, target, &inputs)))
            .map(|pixels| self.target.to_image(pixels))
    }

    /// Takes `options` for the next frames, building only what their plan
    /// changes (see [`Renderer::set_options`]).
    pub fn set_options(&mut self, gpu: &Gpu, options: &Options) {
        let drawn = self.pass.resolve(gpu, options, self.renderer.source());
        self.renderer.set_options(&drawn);
    }

    /// The renderer's tracer builds so far (see [`Renderer::builds`]).
    pub fn builds(&self) -> usize {
        self.renderer.builds()
    }

    /// Lets another tracer (the Shadertoy host, the compute entry point)
    /// draw `inputs` into the 8-bit target, and reads the frame back.
    pub fn render_tracer(
        &self,
        gpu: &Gpu,
        tracer: &mut dyn Tracer,
        inputs: &FrameInputs,
    ) -> Result<image::RgbaImage, OffscreenError> {
        self.target
            .render_bytes(gpu, |encoder, target| tracer.encode(recording(gpu, encoder, target, inputs)))
            .map(|pixels| self.target.to_image(pixels))
    }

    /// Renders one frame into the float target and returns RGBA values,
    /// top row first, exactly as the shader wrote them.
    pub fn render_linear(&mut self, gpu: &Gpu, time: f64, mouse: [f32; 4]) -> Result<Vec<[f32; 4]>, OffscreenError> {
        self.render_linear_jittered(gpu, time, mouse, [0.0; 2])
    }

    /// Like [`Self::render_linear`], with every sample shifted by `jitter` pixels.
    pub fn render_linear_jittered(
        &mut self,
        gpu: &Gpu,
        time: f64,
        mouse: [f32; 4],
        jitter: [f32; 2],
    ) -> Result<Vec<[f32; 4]>, OffscreenError> {
        assert_eq!(self.target.format, FLOAT_FORMAT, "render_linear() reads a float target");
        let inputs = FrameInputs { jitter, ..FrameInputs::new(time, self.target.size, mouse) };
        let renderer = &mut self.renderer;
        let bytes = self
            .target
            .render_bytes(gpu, |encoder, target| renderer.encode(recording(gpu, encoder, target, &inputs)))?;
        // The byte vector is not aligned for f32, so copy rather than cast.
        Ok(bytemuck::pod_collect_to_vec::<u8, [f32; 4]>(&bytes))
    }
}

impl ReadbackTarget {
    fn to_image(&self, pixels: Vec<u8>) -> image::RgbaImage {
        assert_eq!(self.format, FRAME_FORMAT, "an 8-bit image is read from an 8-bit target");
        let (width, height) = self.size;
        image::RgbaImage::from_raw(width, height, pixels).expect("the readback holds exactly width × height pixels")
    }

    /// Lets `draw` record the frame, then reads back the target's bytes
    /// without row padding.
    fn render_bytes(
        &self,
        gpu: &Gpu,
        draw: impl FnOnce(&mut wgpu::CommandEncoder, &wgpu::TextureView),
    ) -> Result<Vec<u8>, OffscreenError> {
        let (width, height) = self.size;
        let row_bytes = (width * self.format.block_copy_size(None).expect("a colour format")) as usize;
        let mut encoder =
            gpu.device.create_command_encoder(&wgpu::CommandEncoderDescriptor { label: Some("offscreen frame") });
        draw(&mut encoder, &self.view);
        encoder.copy_texture_to_buffer(
            self.texture.as_image_copy(),
            wgpu::TexelCopyBufferInfo {
                buffer: &self.readback,
                layout: wgpu::TexelCopyBufferLayout {
                    offset: 0,
                    bytes_per_row: Some(self.padded_row_bytes),
                    rows_per_image: Some(height),
                },
            },
            wgpu::Extent3d { width, height, depth_or_array_layers: 1 },
        );
        gpu.queue.submit([encoder.finish()]);

        let slice = self.readback.slice(..);
        let (sender, receiver) = std::sync::mpsc::channel();
        slice.map_async(wgpu::MapMode::Read, move |result| {
            // The receiver only disappears if this function has returned early.
            let _ = sender.send(result);
        });
        gpu.device
            .poll(wgpu::PollType::wait_indefinitely())
            .map_err(|error| OffscreenError::Readback(error.to_string()))?;
        receiver
            .recv()
            .map_err(|error| OffscreenError::Readback(error.to_string()))?
            .map_err(|error| OffscreenError::Readback(error.to_string()))?;
        let mut pixels = Vec::with_capacity(row_bytes * height as usize);
        {
            let mapped = slice.get_mapped_range().map_err(|error| OffscreenError::Readback(error.to_string()))?;
            for row in mapped.chunks_exact(self.padded_row_bytes as usize) {
                pixels.extend_from_slice(&row[..row_bytes]);
            }
        }
        self.readback.unmap();
        let errors = gpu.take_errors();
        if !errors.is_empty() {
            return Err(OffscreenError::Validation(errors.join("; ")));
        }
        Ok(pixels)
    }
}

/// A frame of `inputs` into `target` through `encoder`, untimed.
fn recording<'a, 'encoder>(
    gpu: &'a Gpu,
    encoder: &'encoder mut wgpu::CommandEncoder,
    target: &'a wgpu::TextureView,
    inputs: &'a FrameInputs,
) -> Recording<'a, 'encoder> {
    Recording { queue: &gpu.queue, encoder, target, inputs, timestamps: None }
}

/// One frame of the built-in shader into an image, with a renderer made
/// for it alone: for one-off frames (the tests).
pub fn render_frame(
    gpu: &Gpu,
    options: &Options,
    size: (u32, u32),
    time: f64,
    mouse: [f32; 4],
) -> Result<image::RgbaImage, OffscreenError> {
    OffscreenRenderer::new(gpu, options, size)?.render(gpu, time, mouse)
}
