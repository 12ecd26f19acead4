//! The host: the winit window, its surface and the device, and the cycle of
//! one frame (acquire the surface's texture, let the app draw into it,
//! present it). A 0×0, hidden or outdated window, a lost surface and a lost
//! device are normal events here: the host skips the frame, configures the
//! surface again, or builds new GPU parts and hands them to the app, which
//! never touches the surface.

use std::sync::Arc;
use std::time::{Duration, Instant};

use anyhow::Context as _;
use winit::dpi::LogicalSize;
use winit::event_loop::ActiveEventLoop;
use winit::window::{Fullscreen, Window};

use super::surface::GpuParts;
use crate::config::PresentMode;
use crate::gpu::Gpu;
use crate::render::Target;

/// A frame the host acquired, as the app draws into it.
pub struct Frame<'a> {
    pub window: &'a Window,
    pub gpu: &'a Gpu,
    /// The surface's texture and the view the renderer draws through.
    pub texture: &'a wgpu::Texture,
    pub view: &'a wgpu::TextureView,
    pub size: (u32, u32),
    /// The surface's own format (the view's may drop its sRGB suffix).
    pub surface_format: wgpu::TextureFormat,
    /// Whether the surface's texture takes copies.
    pub accepts_copies: bool,
    /// Milliseconds since the last frame was presented; `None` for the
    /// first frame and after a pause in drawing.
    pub interval_ms: Option<f64>,
}

/// What the app draws a frame with, and hears from the host.
pub trait App {
    /// Records the frame into `encoder`; the host submits and presents it.
    fn draw(&mut self, frame: &Frame<'_>, encoder: &mut wgpu::CommandEncoder);
    /// After the frame was presented.
    fn presented(&mut self, host: &mut Host);
    /// The device was lost and the host made new GPU parts: what lived on
    /// the old device is gone.
    fn gpu_replaced(&mut self, host: &Host);
    /// The window shows frames again after `hidden` without: the
    /// animation's clock leaves that time out.
    fn shown_again(&mut self, hidden: Duration);
}

pub struct Host {
    window: Arc<Window>,
    /// Surface, device and configuration: replaced as a whole after a lost
    /// device.
    parts: GpuParts,
    /// False while the window is minimized or fully covered.
    visible: bool,
    /// When the window stopped being visible, so that its clock can skip it.
    hidden_since: Option<Instant>,
    /// When the last frame was presented.
    last_present: Option<Instant>,
}

impl Host {
    /// Opens a window of `size` logical pixels, presenting as `present` says.
    pub fn new(event_loop: &ActiveEventLoop, size: (u32, u32), present: PresentMode) -> anyhow::Result<Self> {
        let attributes = Window::default_attributes()
            .with_title("Bouncing spheres")
            .with_inner_size(LogicalSize::new(size.0, size.1));
        let window = Arc::new(event_loop.create_window(attributes).context("cannot create the window")?);
        let parts = GpuParts::new(&window, present)?;
        let mut host = Self { window, parts, visible: true, hidden_since: None, last_present: None };
        let physical = host.window.inner_size();
        host.resize(physical.width, physical.height);
        Ok(host)
    }

    pub fn window(&self) -> &Window {
        &self.window
    }

    pub fn gpu(&self) -> &Gpu {
        &self.parts.gpu
    }

    /// What the renderer draws onto.
    pub fn target(&self) -> Target {
        self.parts.target
    }

    /// The format of the views the app draws through.
    pub fn view_format(&self) -> wgpu::TextureFormat {
        self.parts.view_format
    }

    /// The surface's size in pixels.
    pub fn size(&self) -> (u32, u32) {
        self.parts.size()
    }

    /// Whether the surface takes copies (the converging average is one).
    pub fn accepts_copies(&self) -> bool {
        self.parts.surface_accepts_copies
    }

    /// Whether frames are drawn (the window has an area and is not
    /// covered).
    pub fn visible(&self) -> bool {
        self.visible
    }

    /// Presents frames the way `wanted` says from the next frame on, or
    /// falls back to vsync; the note says so when the surface lacks it.
    pub fn set_present_mode(&mut self, wanted: PresentMode) -> Option<String> {
        let note = self.parts.set_present_mode(wanted);
        let (width, height) = self.parts.size();
        self.parts.configure(width, height);
        note
    }

    /// Reconfigures the surface; a 0×0 size (minimized) stops drawing until
    /// the window has an area again, since wgpu cannot configure 0×0.
    pub fn resize(&mut self, width: u32, height: u32) -> Option<Duration> {
        if width == 0 || height == 0 {
            return self.set_visible(false);
        }
        self.parts.configure(width, height);
        self.set_visible(true)
    }

    /// The window's own size again (a scale factor change, an outdated
    /// surface).
    pub fn fit_to_window(&mut self) -> Option<Duration> {
        let size = self.window.inner_size();
        self.resize(size.width, size.height)
    }

    /// Stops or restarts drawing; returns how long drawing stopped when it
    /// restarts, for the clock to skip.
    pub fn set_visible(&mut self, visible: bool) -> Option<Duration> {
        let now = Instant::now();
        let hidden = if visible {
            self.window.request_redraw();
            self.hidden_since.take().map(|since| {
                self.last_present = None;
                now - since
            })
        } else {
            if self.visible || self.hidden_since.is_none() {
                self.hidden_since.get_or_insert(now);
            }
            None
        };
        self.visible = visible;
        hidden
    }

    /// A window event that covers or uncovers it.
    pub fn occluded(&mut self, occluded: bool) -> Option<Duration> {
        let has_area = self.parts.size().0 > 0;
        self.set_visible(!occluded && has_area)
    }

    /// When the next frame may be drawn under `max_fps` (None: at once).
    pub fn next_frame_due(&self, max_fps: f64) -> Option<Instant> {
        let last = self.last_present?;
        (max_fps > 0.0).then(|| last + Duration::from_secs_f64(1.0 / max_fps))
    }

    pub fn request_redraw(&self) {
        self.window.request_redraw();
    }

    /// Fills the screen, or goes back to a window; the compositor resizes
    /// the surface, which arrives as an ordinary resize.
    pub fn set_fullscreen(&self, fullscreen: bool) {
        if fullscreen != self.window.fullscreen().is_some() {
            self.window.set_fullscreen(fullscreen.then_some(Fullscreen::Borderless(None)));
        }
    }

    /// Destroys the device, as a driver reset would (a test key).
    pub fn lose_device(&self) {
        self.parts.gpu.device.destroy();
    }

    /// After a lost device: a new instance, adapter, device and surface for
    /// the same window, handed to `app`.
    fn recover_from_device_loss(&mut self, app: &mut dyn App) -> anyhow::Result<()> {
        let present = self.parts.present_mode();
        let parts = GpuParts::new(&self.window, present)?;
        let (width, height) = self.parts.size();
        // The old surface goes first (field order), before its instance.
        self.parts = parts;
        self.resize(width, height);
        app.gpu_replaced(self);
        Ok(())
    }

    /// Draws a frame through `app` and presents it, or skips it.
    pub fn draw(&mut self, app: &mut dyn App) -> anyhow::Result<()> {
        if self.parts.device_lost() {
            self.recover_from_device_loss(app)?;
        }
        if !self.visible {
            return Ok(());
        }
        let surface_texture = match self.parts.surface.get_current_texture() {
            wgpu::CurrentSurfaceTexture::Success(frame) => frame,
            wgpu::CurrentSurfaceTexture::Suboptimal(frame) => {
                // Draw this one, then match the surface again.
                self.present(frame, app);
                self.fit_to_window();
                return Ok(());
            }
            wgpu::CurrentSurfaceTexture::Timeout | wgpu::CurrentSurfaceTexture::Occluded => return Ok(()),
            wgpu::CurrentSurfaceTexture::Outdated => {
                self.fit_to_window();
                return Ok(());
            }
            wgpu::CurrentSurfaceTexture::Lost => {
                self.parts.recreate_surface(&self.window)?;
                self.fit_to_window();
                return Ok(());
            }
            wgpu::CurrentSurfaceTexture::Validation => {
                // A destroyed or lost device shows up here first; polling
                // lets wgpu run the device-lost callback.
                let _ = self.parts.gpu.device.poll(wgpu::PollType::Poll);
                let errors = self.parts.gpu.take_errors();
                if self.parts.device_lost() {
                    self.recover_from_device_loss(app)?;
                } else {
                    log::error!("the surface refused a frame: {}", errors.join("; "));
                }
                return Ok(());
            }
        };
        self.present(surface_texture, app);
        Ok(())
    }

    fn present(&mut self, surface_texture: wgpu::SurfaceTexture, app: &mut dyn App) {
        let view = surface_texture.texture.create_view(&wgpu::TextureViewDescriptor {
            label: Some("window frame"),
            format: Some(self.parts.view_format),
            ..Default::default()
        });
        let now = Instant::now();
        let frame = Frame {
            window: &self.window,
            gpu: &self.parts.gpu,
            texture: &surface_texture.texture,
            view: &view,
            size: self.parts.size(),
            surface_format: self.parts.surface_config.format,
            accepts_copies: self.parts.surface_accepts_copies,
            interval_ms: self.last_present.map(|last| (now - last).as_secs_f64() * 1000.0),
        };
        let gpu = &self.parts.gpu;
        let mut encoder =
            gpu.device.create_command_encoder(&wgpu::CommandEncoderDescriptor { label: Some("window frame") });
        app.draw(&frame, &mut encoder);
        gpu.queue.submit([encoder.finish()]);
        self.window.pre_present_notify();
        gpu.queue.present(surface_texture);
        self.last_present = Some(now);
        for error in gpu.take_errors() {
            log::error!("{error}");
        }
        app.presented(self);
    }
}
