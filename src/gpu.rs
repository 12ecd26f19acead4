//! Finding an adapter and opening a device, with errors a user can act on.
//!
//! Validation errors that wgpu raises outside an error scope are collected
//! instead of aborting the process, so that callers (the CLI, the tests) can
//! report them and fail cleanly.

use std::sync::{Arc, Mutex};

/// Why no device could be opened.
#[derive(Debug, thiserror::Error)]
pub enum GpuError {
    #[error(
        "no GPU adapter found ({0}). On Debian a software Vulkan driver (lavapipe) is in the \
         package mesa-vulkan-drivers: sudo apt-get install mesa-vulkan-drivers"
    )]
    NoAdapter(String),
    #[error("the adapter {adapter} refused to open a device: {reason}")]
    NoDevice { adapter: String, reason: String },
}

/// An open device and everything needed to describe it.
pub struct Gpu {
    pub instance: wgpu::Instance,
    pub adapter: wgpu::Adapter,
    pub device: wgpu::Device,
    pub queue: wgpu::Queue,
    errors: Arc<Mutex<Vec<String>>>,
}

/// A wgpu instance on the primary backends (Vulkan on Linux, where lavapipe
/// is the CPU fallback), or on those named by `WGPU_BACKEND` (for example
/// `WGPU_BACKEND=gl`). OpenGL is left out by default: the goldens and the
/// benchmarks are defined on Vulkan.
pub fn new_instance() -> wgpu::Instance {
    let mut descriptor = wgpu::InstanceDescriptor::new_without_display_handle_from_env();
    descriptor.backends = wgpu::Backends::from_env().unwrap_or(wgpu::Backends::PRIMARY);
    wgpu::Instance::new(descriptor)
}

impl Gpu {
    /// Opens a device on a new instance, for offscreen work.
    pub fn new() -> Result<Self, GpuError> {
        Self::with_instance(new_instance(), None)
    }

    /// Opens a device that can present to `surface` when one is given.
    pub fn with_instance(instance: wgpu::Instance, surface: Option<&wgpu::Surface<'_>>) -> Result<Self, GpuError> {
        let adapter = pollster::block_on(instance.request_adapter(&wgpu::RequestAdapterOptions {
            power_preference: wgpu::PowerPreference::HighPerformance,
            force_fallback_adapter: false,
            compatible_surface: surface,
            ..Default::default()
        }))
        .map_err(|error| GpuError::NoAdapter(error.to_string()))?;
        let adapter_limits = adapter.limits();
        // Large offscreen frames (4096 px and more) need the adapter's own
        // texture limits, not the conservative defaults.
        let mut required_limits = wgpu::Limits::downlevel_defaults().using_resolution(adapter_limits.clone());
        // And so do their readback buffers.
        required_limits.max_buffer_size = adapter_limits.max_buffer_size;
        // Timestamp queries let the benchmark time the GPU itself; subgroup
        // operations let lavapipe share adaptive antialiasing's full path
        // across a vector (`FullPathSharing`).
        let required_features = adapter.features() & (wgpu::Features::TIMESTAMP_QUERY | wgpu::Features::SUBGROUP);
        let (device, queue) = pollster::block_on(adapter.request_device(&wgpu::DeviceDescriptor {
            label: Some("spheres device"),
            required_features,
            required_limits,
            ..Default::default()
        }))
        .map_err(|error| GpuError::NoDevice { adapter: adapter.get_info().name, reason: error.to_string() })?;
        let errors = Arc::new(Mutex::new(Vec::new()));
        let sink = Arc::clone(&errors);
        device.on_uncaptured_error(Arc::new(move |error: wgpu::Error| {
            log::error!("wgpu: {error}");
            sink.lock().unwrap_or_else(|poisoned| poisoned.into_inner()).push(error.to_string());
        }));
        Ok(Self { instance, adapter, device, queue, errors })
    }

    /// Validation and other uncaptured errors since the last call.
    pub fn take_errors(&self) -> Vec<String> {
        std::mem::take(&mut *self.errors.lock().unwrap_or_else(|poisoned| poisoned.into_inner()))
    }

    /// "NAME (BACKEND, DRIVER DRIVER_INFO)", for messages and PNG metadata.
    pub fn adapter_description(&self) -> String {
        let info = self.adapter.get_info();
        format!("{} ({:?}, {} {})", info.name, info.backend, info.driver, info.driver_info)
            .replace("  ", " ")
            .replace(" )", ")")
    }

    /// Largest width or height of a texture this device accepts.
    pub fn max_texture_size(&self) -> u32 {
        self.device.limits().max_texture_dimension_2d
    }
}
