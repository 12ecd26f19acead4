//! The panel's pixels kept in a layer: egui draws the panel into a
//! texture of the window's size only when what it shows changes, and every
//! frame the rectangles its windows cover are copied from that texture
//! onto the frame. The windows are square and cast no shadow (the panel's
//! style), so each is an opaque rectangle that a copy lays over the frame
//! exactly as drawing it would.
//!
//! Why: on lavapipe egui's drawing of the options panel costs about 26 ms
//! at 1000×563 (its fragments: each samples the font atlas and blends,
//! several deep where windows, rows and their shadows overlap), far more
//! than its layout, tessellation and upload (under 1 ms together) and more
//! than the cheapest frame; laid over the frame with egui's own pipeline
//! from a kept texture it still cost 6 ms, a copy of its rectangles well
//! under one (docs/window.md, "What the panel costs"). Where the surface
//! takes no copies, the kept drawing is drawn again over each frame.

use egui::epaint::{ClippedPrimitive, Primitive};
use egui::Rect;

use crate::render::passes::texture::create_frame_texture;

/// The kept layer and what lays it over the frame.
pub struct PanelLayer {
    /// egui's renderer: the panel's own textures (the font atlas) live here.
    pub painter: egui_wgpu::Renderer,
    format: wgpu::TextureFormat,
    layer: Option<(wgpu::Texture, wgpu::TextureView)>,
    /// The last drawing, kept for a surface that takes no copies.
    jobs: Vec<ClippedPrimitive>,
    screen: Option<egui_wgpu::ScreenDescriptor>,
    /// The rectangles the panel covers, in pixels: x, y, width, height.
    covered: Vec<[u32; 4]>,
}

impl PanelLayer {
    /// A layer for a window whose frames are drawn in `frame_format`.
    pub fn new(device: &wgpu::Device, frame_format: wgpu::TextureFormat) -> Self {
        Self {
            // No dithering: the panel has no gradients to band, and the
            // noise costs each fragment on a CPU adapter.
            painter: egui_wgpu::Renderer::new(
                device,
                frame_format,
                egui_wgpu::RendererOptions { dithering: false, ..Default::default() },
            ),
            format: frame_format,
            layer: None,
            jobs: Vec::new(),
            screen: None,
            covered: Vec::new(),
        }
    }

    /// Whether the layer already holds the drawing of `jobs` on `screen`.
    /// egui asks for one or two more passes after each change (a slider
    /// dragged: the pass that moves it, the one that shows the options
    /// applied, the one that settles), and most of them tessellate to the
    /// same triangles: on a CPU adapter, where drawing the panel costs more
    /// than the frame, those are not drawn again.
    pub fn shows(&self, jobs: &[ClippedPrimitive], screen: &egui_wgpu::ScreenDescriptor) -> bool {
        let same_screen = self.screen.is_some_and(|kept| {
            kept.size_in_pixels == screen.size_in_pixels && kept.pixels_per_point == screen.pixels_per_point
        });
        self.layer.is_some() && same_screen && same_drawing(&self.jobs, jobs)
    }

    /// Draws `jobs` (the panel, tessellated) into the layer, cleared first.
    pub fn paint(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        encoder: &mut wgpu::CommandEncoder,
        jobs: Vec<ClippedPrimitive>,
        screen: egui_wgpu::ScreenDescriptor,
    ) {
        log::debug!("panel layer drawn");
        let size = (screen.size_in_pixels[0].max(1), screen.size_in_pixels[1].max(1));
        let fits = self.layer.as_ref().is_some_and(|(texture, _)| (texture.width(), texture.height()) == size);
        if !fits {
            self.layer = Some(self.make_layer(device, size));
        }
        let extra = self.painter.update_buffers(device, queue, encoder, &jobs, &screen);
        queue.submit(extra);
        let (_, view) = self.layer.as_ref().expect("made above");
        self.render(encoder, view, wgpu::LoadOp::Clear(wgpu::Color::TRANSPARENT), &jobs, &screen);
        self.covered = covered_pixels(&jobs, &screen);
        self.jobs = jobs;
        self.screen = Some(screen);
    }

    fn make_layer(&self, device: &wgpu::Device, size: (u32, u32)) -> (wgpu::Texture, wgpu::TextureView) {
        let usage = wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC;
        let texture = create_frame_texture(device, "options panel layer", size, self.format, usage);
        let view = texture.create_view(&wgpu::TextureViewDescriptor::default());
        (texture, view)
    }

    fn render(
        &self,
        encoder: &mut wgpu::CommandEncoder,
        view: &wgpu::TextureView,
        load: wgpu::LoadOp<wgpu::Color>,
        jobs: &[ClippedPrimitive],
        screen: &egui_wgpu::ScreenDescriptor,
    ) {
        let pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("options panel"),
            color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                view,
                depth_slice: None,
                resolve_target: None,
                ops: wgpu::Operations { load, store: wgpu::StoreOp::Store },
            })],
            depth_stencil_attachment: None,
            timestamp_writes: None,
            occlusion_query_set: None,
            multiview_mask: None,
        });
        self.painter.render(&mut pass.forget_lifetime(), jobs, screen);
    }

    /// Lays the panel over the frame of `size` drawn into `texture` (seen
    /// through `view`): its rectangles copied from the layer, or where
    /// `copies` is false the kept drawing drawn again.
    pub fn lay_over(
        &self,
        encoder: &mut wgpu::CommandEncoder,
        texture: &wgpu::Texture,
        view: &wgpu::TextureView,
        size: (u32, u32),
        copies: bool,
    ) {
        let (Some((layer, _)), Some(screen)) = (&self.layer, &self.screen) else { return };
        if (layer.width(), layer.height()) != size || (texture.width(), texture.height()) != size {
            return;
        }
        if !copies {
            self.render(encoder, view, wgpu::LoadOp::Load, &self.jobs, screen);
            return;
        }
        for &[x, y, width, height] in &self.covered {
            let at = |texture| wgpu::TexelCopyTextureInfo {
                texture,
                mip_level: 0,
                origin: wgpu::Origin3d { x, y, z: 0 },
                aspect: wgpu::TextureAspect::All,
            };
            encoder.copy_texture_to_texture(
                at(layer),
                at(texture),
                wgpu::Extent3d { width, height, depth_or_array_layers: 1 },
            );
        }
    }
}

/// Whether two tessellations draw the same: the same meshes in the same
/// clip rectangles, in the same order (a callback is never the same).
fn same_drawing(kept: &[ClippedPrimitive], jobs: &[ClippedPrimitive]) -> bool {
    let same_job = |kept: &ClippedPrimitive, job: &ClippedPrimitive| {
        kept.clip_rect == job.clip_rect
            && match (&kept.primitive, &job.primitive) {
                (Primitive::Mesh(kept), Primitive::Mesh(mesh)) => kept == mesh,
                (Primitive::Clear(kept), Primitive::Clear(rect)) => kept == rect,
                _ => false,
            }
    };
    kept.len() == jobs.len() && kept.iter().zip(jobs).all(|(kept, job)| same_job(kept, job))
}

/// The pixels each of `jobs` draws into (each an egui layer: a window, a
/// popup, a tooltip), as rectangles of whole pixels within the screen.
fn covered_pixels(jobs: &[ClippedPrimitive], screen: &egui_wgpu::ScreenDescriptor) -> Vec<[u32; 4]> {
    let [width, height] = screen.size_in_pixels;
    jobs.iter()
        .filter_map(|job| match &job.primitive {
            Primitive::Mesh(mesh) if !mesh.vertices.is_empty() => {
                let points: Vec<egui::Pos2> = mesh.vertices.iter().map(|vertex| vertex.pos).collect();
                let bounds = Rect::from_points(&points).intersect(job.clip_rect) * screen.pixels_per_point;
                let x0 = (bounds.min.x.floor().max(0.0) as u32).min(width);
                let y0 = (bounds.min.y.floor().max(0.0) as u32).min(height);
                let x1 = (bounds.max.x.ceil().max(0.0) as u32).min(width);
                let y1 = (bounds.max.y.ceil().max(0.0) as u32).min(height);
                (x1 > x0 && y1 > y0).then_some([x0, y0, x1 - x0, y1 - y0])
            }
            _ => None,
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn job(min: (f32, f32), max: (f32, f32)) -> ClippedPrimitive {
        let mut mesh = egui::epaint::Mesh::default();
        mesh.add_colored_rect(Rect::from_min_max(min.into(), max.into()), egui::Color32::WHITE);
        ClippedPrimitive { clip_rect: Rect::EVERYTHING, primitive: Primitive::Mesh(mesh) }
    }

    #[test]
    fn a_drawing_is_the_same_only_with_the_same_meshes_in_the_same_clips() {
        let drawing = [job((10.0, 10.0), (100.0, 100.0)), job((150.0, 120.0), (250.0, 200.0))];
        assert!(same_drawing(&drawing, &drawing.clone()));
        let moved = [job((10.0, 10.0), (100.0, 100.0)), job((151.0, 120.0), (250.0, 200.0))];
        assert!(!same_drawing(&drawing, &moved));
        assert!(!same_drawing(&drawing, &drawing[..1]));
        let mut clipped = drawing.clone();
        clipped[0].clip_rect = Rect::from_min_max((0.0, 0.0).into(), (50.0, 50.0).into());
        assert!(!same_drawing(&drawing, &clipped));
    }

    #[test]
    fn each_window_covers_its_whole_pixels_within_the_screen() {
        let screen = egui_wgpu::ScreenDescriptor { size_in_pixels: [400, 300], pixels_per_point: 2.0 };
        let jobs = [job((10.2, 10.0), (100.0, 100.6)), job((150.0, 120.0), (250.0, 200.0))];
        assert_eq!(covered_pixels(&jobs, &screen), [[20, 20, 180, 182], [300, 240, 100, 60]]);
    }
}
