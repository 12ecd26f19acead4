//! Shadertoy's `iMouse`, built from window events.
//!
//! Semantics, as Shadertoy defines them, in pixels with the origin at the
//! bottom-left of the target:
//! - `xy`: the cursor position while the left button is held; after release,
//!   the last position of the drag;
//! - `z`: the x where the drag began, positive while the button is down and
//!   negated once it is released;
//! - `w`: the y where the drag began, positive only in the frame of the
//!   click itself and negated afterwards.
//!
//! Before any click everything is 0, which is what `spheres render` uses
//! unless `--mouse` says otherwise.

/// The mouse as the shader sees it, updated from window events.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct ShadertoyMouse {
    /// Last cursor position in Shadertoy pixels, if the cursor is over the window.
    cursor: Option<[f32; 2]>,
    /// `iMouse.xy`.
    drag_position: [f32; 2],
    /// Where the current or last drag began.
    click_position: [f32; 2],
    button_down: bool,
    /// True from the press until the end of the next frame.
    click_frame: bool,
}

impl ShadertoyMouse {
    /// Converts a window position (physical pixels, origin top-left) into
    /// Shadertoy's convention (origin bottom-left) for a target `height` high.
    pub fn to_shadertoy(x: f64, y: f64, height: u32) -> [f32; 2] {
        [x as f32, (f64::from(height) - y) as f32]
    }

    pub fn cursor_moved(&mut self, position: [f32; 2]) {
        self.cursor = Some(position);
        if self.button_down {
            self.drag_position = position;
        }
    }

    pub fn cursor_left(&mut self) {
        self.cursor = None;
    }

    pub fn button_pressed(&mut self) {
        if let Some(position) = self.cursor {
            self.button_down = true;
            self.click_frame = true;
            self.click_position = position;
            self.drag_position = position;
        }
    }

    pub fn button_released(&mut self) {
        self.button_down = false;
    }

    pub fn is_dragging(&self) -> bool {
        self.button_down
    }

    /// The `iMouse` value for the frame about to be drawn.
    pub fn uniform(&self) -> [f32; 4] {
        let [click_x, click_y] = self.click_position;
        [
            self.drag_position[0],
            self.drag_position[1],
            if self.button_down { click_x } else { -click_x },
            if self.click_frame { click_y } else { -click_y },
        ]
    }

    /// Call after each drawn frame: the click frame is over.
    pub fn frame_drawn(&mut self) {
        self.click_frame = false;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn follows_shadertoy_semantics_through_a_drag() {
        let mut mouse = ShadertoyMouse::default();
        assert_eq!(mouse.uniform(), [0.0, 0.0, 0.0, 0.0], "nothing before the first click");
        mouse.cursor_moved([10.0, 20.0]);
        assert_eq!(mouse.uniform(), [0.0, 0.0, 0.0, 0.0], "hovering does not move iMouse");
        mouse.button_pressed();
        assert_eq!(mouse.uniform(), [10.0, 20.0, 10.0, 20.0], "click frame: z and w positive");
        mouse.frame_drawn();
        mouse.cursor_moved([30.0, 40.0]);
        assert_eq!(mouse.uniform(), [30.0, 40.0, 10.0, -20.0], "dragging: z positive, w negative");
        mouse.button_released();
        mouse.cursor_moved([50.0, 60.0]);
        assert_eq!(mouse.uniform(), [30.0, 40.0, -10.0, -20.0], "released: xy stays, z negative");
    }

    #[test]
    fn flips_y_to_a_bottom_left_origin() {
        assert_eq!(ShadertoyMouse::to_shadertoy(5.0, 0.0, 563), [5.0, 563.0]);
        assert_eq!(ShadertoyMouse::to_shadertoy(5.0, 563.0, 563), [5.0, 0.0]);
    }
}
