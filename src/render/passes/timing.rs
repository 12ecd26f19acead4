//! Timing frames of tracers, one by one and side by side: GPU timestamps
//! around a tracer's passes where the adapter has them and they can be
//! trusted, wall time from submit to completion otherwise. The benchmark
//! (`measure::bench`) and the choice of pass at start (`PASS = "auto"`,
//! `plan::pass_choice`) both time frames through it.

use std::time::Instant;

use super::texture::create_frame_view;
use super::tracer::{PassTimestamps, Recording, Tracer};
use crate::gpu::Gpu;
use crate::render::interface::formats::FRAME_FORMAT;
use crate::render::interface::frame::FrameInputs;

/// How the frame times were taken.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TimingSource {
    /// Timestamp queries at the beginning and end of the tracer's passes.
    GpuTimestamps,
    /// Wall time from submit until the device is idle: where the adapter
    /// has no timestamp queries, or is a CPU (lavapipe), whose timestamps
    /// were seen to read compute passes at half their wall time. Includes
    /// submission and synchronisation overhead, well under a millisecond.
    WallClock,
}

impl TimingSource {
    /// How the times were taken, in words.
    pub fn describe(self) -> &'static str {
        match self {
            TimingSource::GpuTimestamps => "GPU timestamps around the pass",
            TimingSource::WallClock => {
                "wall time from submit to idle (a CPU adapter, or one without timestamp queries)"
            }
        }
    }
}

/// Why a frame could not be timed.
#[derive(Debug, thiserror::Error)]
pub enum TimingError {
    #[error("waiting for the GPU failed: {0}")]
    Poll(#[from] wgpu::PollError),
    #[error("reading the GPU timestamps back failed: {0}")]
    Timestamps(String),
}

/// Times frames on one device, each on its own (submitted and waited for).
pub struct FrameTimer {
    timestamps: Option<Timestamps>,
}

impl FrameTimer {
    /// Timestamps where the adapter has them and is no CPU, else wall time.
    pub fn new(gpu: &Gpu) -> Self {
        let device = &gpu.device;
        let trusted = gpu.adapter.get_info().device_type != wgpu::DeviceType::Cpu;
        let timestamps =
            (trusted && device.features().contains(wgpu::Features::TIMESTAMP_QUERY)).then(|| Timestamps::new(device));
        Self { timestamps }
    }

    /// How this timer takes its times.
    pub fn source(&self) -> TimingSource {
        if self.timestamps.is_some() {
            TimingSource::GpuTimestamps
        } else {
            TimingSource::WallClock
        }
    }

    /// Renders one frame of `inputs` through `tracer` into `view` and
    /// returns its time in milliseconds.
    pub fn time_frame(
        &self,
        gpu: &Gpu,
        tracer: &mut dyn Tracer,
        view: &wgpu::TextureView,
        inputs: &FrameInputs,
    ) -> Result<f64, TimingError> {
        let mut encoder =
            gpu.device.create_command_encoder(&wgpu::CommandEncoderDescriptor { label: Some("timed frame") });
        let writes = self.timestamps.as_ref().map(|t| PassTimestamps::around(&t.query_set, 0, 1));
        tracer.encode(Recording { queue: &gpu.queue, encoder: &mut encoder, target: view, inputs, timestamps: writes });
        if let Some(timestamps) = &self.timestamps {
            timestamps.resolve(&mut encoder);
        }
        let submitted = Instant::now();
        gpu.queue.submit([encoder.finish()]);
        gpu.device.poll(wgpu::PollType::wait_indefinitely())?;
        let wall_ms = submitted.elapsed().as_secs_f64() * 1000.0;
        match &self.timestamps {
            Some(timestamps) => timestamps.read_ms(gpu),
            None => Ok(wall_ms),
        }
    }
}

/// Frames rendered and thrown away before timing starts (pipeline
/// compilation, caches, clocks).
pub const WARM_UP_FRAMES: usize = 5;

/// The time of the first frame, and the step between frames: 1/60 s, as in
/// the window, so that a median is over real motion rather than one still.
const START_TIME: f64 = 1.0;
const TIME_STEP: f64 = 1.0 / 60.0;

/// The sorted times in milliseconds of `frames` frames of each of
/// `tracers` at `size`, after [`WARM_UP_FRAMES`], timed side by side: each
/// frame time is drawn by every tracer in turn before the clock moves on,
/// so that all of them see the same frames under the same conditions (a CPU
/// device's load, a GPU's clocks). Returns how the times were taken too.
pub fn time_side_by_side(
    gpu: &Gpu,
    size: (u32, u32),
    frames: usize,
    tracers: &mut [&mut dyn Tracer],
) -> Result<(Vec<Vec<f64>>, TimingSource), TimingError> {
    let view = timing_target(&gpu.device, size);
    let timer = FrameTimer::new(gpu);
    let mut times = vec![Vec::with_capacity(frames); tracers.len()];
    for index in 0..WARM_UP_FRAMES + frames {
        let inputs = timed_frame_inputs(index, size);
        for (tracer, times) in tracers.iter_mut().zip(&mut times) {
            let frame_ms = timer.time_frame(gpu, &mut **tracer, &view, &inputs)?;
            if index >= WARM_UP_FRAMES {
                times.push(frame_ms);
            }
        }
    }
    for times in &mut times {
        times.sort_by(f64::total_cmp);
    }
    Ok((times, timer.source()))
}

/// The inputs of the timed frame `index` (warm-up included) at `size`.
pub fn timed_frame_inputs(index: usize, size: (u32, u32)) -> FrameInputs {
    FrameInputs::new(START_TIME + index as f64 * TIME_STEP, size, [0.0; 4])
}

/// A [`FRAME_FORMAT`] target of `size` that every tracer can draw into:
/// the fragment passes as a render attachment, the compute entry points
/// as a storage texture.
pub fn timing_target(device: &wgpu::Device, size: (u32, u32)) -> wgpu::TextureView {
    let usage = wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::STORAGE_BINDING;
    create_frame_view(device, "timed frames", size, FRAME_FORMAT, usage)
}

/// Two timestamps per frame and the buffers to read them back.
struct Timestamps {
    query_set: wgpu::QuerySet,
    resolve: wgpu::Buffer,
    readback: wgpu::Buffer,
}

impl Timestamps {
    fn new(device: &wgpu::Device) -> Self {
        let query_set = device.create_query_set(&wgpu::QuerySetDescriptor {
            label: Some("frame timestamps"),
            ty: wgpu::QueryType::Timestamp,
            count: 2,
        });
        let size = 2 * std::mem::size_of::<u64>() as u64;
        let resolve = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("frame timestamps resolve"),
            size,
            usage: wgpu::BufferUsages::QUERY_RESOLVE | wgpu::BufferUsages::COPY_SRC,
            mapped_at_creation: false,
        });
        let readback = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("frame timestamps readback"),
            size,
            usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
            mapped_at_creation: false,
        });
        Self { query_set, resolve, readback }
    }

    fn resolve(&self, encoder: &mut wgpu::CommandEncoder) {
        encoder.resolve_query_set(&self.query_set, 0..2, &self.resolve, 0);
        encoder.copy_buffer_to_buffer(&self.resolve, 0, &self.readback, 0, self.resolve.size());
    }

    /// The passes' duration in milliseconds, once the frame has completed.
    fn read_ms(&self, gpu: &Gpu) -> Result<f64, TimingError> {
        let slice = self.readback.slice(..);
        slice.map_async(wgpu::MapMode::Read, |_| {});
        gpu.device.poll(wgpu::PollType::wait_indefinitely())?;
        let ticks: [u64; 2] = {
            let mapped = slice.get_mapped_range().map_err(|error| TimingError::Timestamps(error.to_string()))?;
            bytemuck::pod_read_unaligned(&mapped[..16])
        };
        self.readback.unmap();
        let nanoseconds = ticks[1].wrapping_sub(ticks[0]) as f64 * f64::from(gpu.queue.get_timestamp_period());
        Ok(nanoseconds / 1e6)
    }
}
