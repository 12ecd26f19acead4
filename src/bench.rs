//! Timing frames: GPU timestamps around the pass where the adapter has
//! them, wall time from submit to completion otherwise.
//!
//! A measurement renders warm-up frames first (pipeline compilation, caches,
//! clocks), then times each frame on its own and reports the median. The
//! animation advances by 1/60 s per frame, as in the window, so the median is
//! over a second or more of real motion rather than one still.

use std::time::Instant;

use crate::compute::{ComputeTracer, COMPUTE_FORMAT};
use crate::config::{Options, TracePass};
use crate::gpu::Gpu;
use crate::renderer::{FrameInputs, Renderer};
use crate::shader::WgslSource;
use crate::shadertoy_host::ShadertoyHost;

/// Which entry point traces the frame.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Entry {
    /// The product's full-screen fragment pass.
    Fragment,
    /// `PASS = "compute"`: the same functions from `cs_main` into a storage
    /// texture. Only that pass is timed, not the copy onto the target that
    /// follows it in the window and `render`: on lavapipe, timestamps around
    /// a compute pass that a render pass follows read far too little.
    Compute,
    /// Not the port: the original's algorithm in GLSL (`shaders/original.glsl`)
    /// through a Shadertoy-style host, the yardstick for the port's speed.
    Glsl,
}

/// How the frame times were taken.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TimingSource {
    /// Timestamp queries at the beginning and end of the pass.
    GpuTimestamps,
    /// Wall time from submit until the device is idle (no timestamp queries
    /// on this adapter): includes submission and synchronisation overhead.
    WallClock,
}

/// One measured configuration.
#[derive(Debug, Clone, PartialEq)]
pub struct Measurement {
    pub median_ms: f64,
    pub min_ms: f64,
    pub max_ms: f64,
    pub frames: usize,
    pub source: TimingSource,
}

/// Frames rendered and thrown away before timing starts.
pub const WARM_UP_FRAMES: usize = 5;

/// The time of the first measured frame, and the step between frames.
const START_TIME: f64 = 1.0;
const TIME_STEP: f64 = 1.0 / 60.0;

/// Times `frames` frames of `options` at `size` through `entry`.
pub fn measure(
    gpu: &Gpu,
    options: &Options,
    size: (u32, u32),
    frames: usize,
    entry: Entry,
) -> anyhow::Result<Measurement> {
    let mut measurements = measure_side_by_side(gpu, options, size, frames, &[entry], &WgslSource::embedded())?;
    Ok(measurements.remove(0))
}

/// Times several entries side by side: each frame time is rendered by every
/// entry in turn before the clock moves on, so that all of them see the same
/// frames under the same conditions (a CPU device's load, a GPU's clocks).
/// One measurement per entry, in the order given. The fragment and compute
/// entries take their WGSL from `source`, which must have passed
/// [`WgslSource::check`].
pub fn measure_side_by_side(
    gpu: &Gpu,
    options: &Options,
    size: (u32, u32),
    frames: usize,
    entries: &[Entry],
    source: &WgslSource,
) -> anyhow::Result<Vec<Measurement>> {
    anyhow::ensure!(frames >= 1, "--frames must be at least 1");
    anyhow::ensure!(!entries.is_empty(), "name at least one --entry");
    let max = gpu.max_texture_size();
    anyhow::ensure!(
        size.0 >= 1 && size.1 >= 1 && size.0 <= max && size.1 <= max,
        "a frame of {}×{} pixels is not possible: width and height must each be from 1 to {max} on this adapter",
        size.0,
        size.1
    );
    let device = &gpu.device;
    let texture = device.create_texture(&wgpu::TextureDescriptor {
        label: Some("bench target"),
        size: wgpu::Extent3d { width: size.0, height: size.1, depth_or_array_layers: 1 },
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format: COMPUTE_FORMAT,
        usage: wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::STORAGE_BINDING,
        view_formats: &[],
    });
    let view = texture.create_view(&wgpu::TextureViewDescriptor::default());
    let tracers: Vec<Tracer> = entries
        .iter()
        .map(|entry| match entry {
            Entry::Fragment => Tracer::Fragment(Box::new(Renderer::with_source(
                device,
                COMPUTE_FORMAT,
                &Options { pass: TracePass::Fragment, ..*options },
                source,
            ))),
            Entry::Compute => Tracer::Compute(ComputeTracer::new(device, options, &view, source)),
            Entry::Glsl => Tracer::Glsl(ShadertoyHost::original(device, COMPUTE_FORMAT, options)),
        })
        .collect();
    let timestamps = device.features().contains(wgpu::Features::TIMESTAMP_QUERY).then(|| Timestamps::new(device));
    let mut times = vec![Vec::with_capacity(frames); entries.len()];
    for index in 0..WARM_UP_FRAMES + frames {
        let inputs =
            FrameInputs { time: START_TIME + index as f64 * TIME_STEP, size, mouse: [0.0; 4], jitter: [0.0; 2] };
        for (tracer, times) in tracers.iter().zip(&mut times) {
            let frame_ms = time_frame(gpu, tracer, &view, &inputs, timestamps.as_ref())?;
            if index >= WARM_UP_FRAMES {
                times.push(frame_ms);
            }
        }
    }
    let errors = gpu.take_errors();
    anyhow::ensure!(errors.is_empty(), "wgpu reported errors while benchmarking: {}", errors.join("; "));
    let source = if timestamps.is_some() { TimingSource::GpuTimestamps } else { TimingSource::WallClock };
    Ok(times
        .into_iter()
        .map(|mut times| {
            times.sort_by(f64::total_cmp);
            Measurement { median_ms: median(&times), min_ms: times[0], max_ms: times[times.len() - 1], frames, source }
        })
        .collect())
}

/// Renders one frame through `tracer` and returns its time in milliseconds.
fn time_frame(
    gpu: &Gpu,
    tracer: &Tracer,
    view: &wgpu::TextureView,
    inputs: &FrameInputs,
    timestamps: Option<&Timestamps>,
) -> anyhow::Result<f64> {
    let render_pass_writes = || {
        timestamps.map(|t| wgpu::RenderPassTimestampWrites {
            query_set: &t.query_set,
            beginning_of_pass_write_index: Some(0),
            end_of_pass_write_index: Some(1),
        })
    };
    let mut encoder = gpu.device.create_command_encoder(&wgpu::CommandEncoderDescriptor { label: Some("bench frame") });
    match tracer {
        Tracer::Fragment(renderer) => renderer.render(&gpu.queue, &mut encoder, view, inputs, render_pass_writes()),
        Tracer::Glsl(host) => host.render(&gpu.queue, &mut encoder, view, inputs, render_pass_writes()),
        Tracer::Compute(compute) => compute.render(
            &gpu.queue,
            &mut encoder,
            inputs,
            timestamps.map(|t| wgpu::ComputePassTimestampWrites {
                query_set: &t.query_set,
                beginning_of_pass_write_index: Some(0),
                end_of_pass_write_index: Some(1),
            }),
        ),
    }
    if let Some(timestamps) = timestamps {
        timestamps.resolve(&mut encoder);
    }
    let submitted = Instant::now();
    gpu.queue.submit([encoder.finish()]);
    gpu.device.poll(wgpu::PollType::wait_indefinitely())?;
    let wall_ms = submitted.elapsed().as_secs_f64() * 1000.0;
    match timestamps {
        Some(timestamps) => timestamps.read_ms(gpu),
        None => Ok(wall_ms),
    }
}

/// Median of sorted values.
pub fn median(sorted: &[f64]) -> f64 {
    let middle = sorted.len() / 2;
    if sorted.len() % 2 == 1 {
        sorted[middle]
    } else {
        (sorted[middle - 1] + sorted[middle]) / 2.0
    }
}

enum Tracer {
    /// The fragment pass, whatever the options' `PASS`.
    /// Boxed: a renderer is several times the size of the other tracers.
    Fragment(Box<Renderer>),
    Compute(ComputeTracer),
    Glsl(ShadertoyHost),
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
            label: Some("bench timestamps"),
            ty: wgpu::QueryType::Timestamp,
            count: 2,
        });
        let size = 2 * std::mem::size_of::<u64>() as u64;
        let resolve = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("bench timestamps resolve"),
            size,
            usage: wgpu::BufferUsages::QUERY_RESOLVE | wgpu::BufferUsages::COPY_SRC,
            mapped_at_creation: false,
        });
        let readback = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("bench timestamps readback"),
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

    /// The pass's duration in milliseconds, once the frame has completed.
    fn read_ms(&self, gpu: &Gpu) -> anyhow::Result<f64> {
        let slice = self.readback.slice(..);
        slice.map_async(wgpu::MapMode::Read, |_| {});
        gpu.device.poll(wgpu::PollType::wait_indefinitely())?;
        let ticks: [u64; 2] = {
            let mapped = slice.get_mapped_range().map_err(|error| anyhow::anyhow!("{error}"))?;
            bytemuck::pod_read_unaligned(&mapped[..16])
        };
        self.readback.unmap();
        let nanoseconds = ticks[1].wrapping_sub(ticks[0]) as f64 * f64::from(gpu.queue.get_timestamp_period());
        Ok(nanoseconds / 1e6)
    }
}
