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
//!
//! The camera follows `iMouse.x`, so on the original page a new drag makes
//! the camera jump to wherever the cursor is pressed. In
//! [`MouseMode::Continue`] (the default) x and z are shifted by an offset,
//! fixed for each drag, that makes the new drag start where the last one
//! left the camera; y and w, and everything in [`MouseMode::Original`], are
//! Shadertoy's values unchanged.

use crate::config::MouseMode;

/// The mouse as the shader sees it, updated from window events.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ShadertoyMouse {
    mode: MouseMode,
    /// Added to x and z in Continue mode; fixed during a drag.
    offset_x: f32,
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
    pub fn new(mode: MouseMode) -> Self {
        Self {
            mode,
            offset_x: 0.0,
            cursor: None,
            drag_position: [0.0; 2],
            click_position: [0.0; 2],
            button_down: false,
            click_frame: false,
        }
    }

    pub fn set_mode(&mut self, mode: MouseMode) {
        self.mode = mode;
        if mode == MouseMode::Original {
            self.offset_x = 0.0;
        }
    }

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
            if self.mode == MouseMode::Continue {
                // The x the shader saw last, reached again from this cursor.
                self.offset_x = (self.drag_position[0] + self.offset_x) - position[0];
            }
            self.button_down = true;
            self.click_frame = true;
            self.click_position = position;
            self.drag_position = position;
        }
    }

    pub fn button_released(&mut self) {
        self.button_down = false;
    }

    /// The `iMouse` value for the frame about to be drawn.
    pub fn uniform(&self) -> [f32; 4] {
        let [click_x, click_y] = self.click_position;
        let click_x = click_x + self.offset_x;
        [
            self.drag_position[0] + self.offset_x,
            self.drag_position[1],
            // The sign says whether the button is down, as in Shadertoy; the
            // magnitude is the (shifted) click position.
            if self.button_down { click_x.abs() } else { -click_x.abs() },
            if self.click_frame { click_y.abs() } else { -click_y.abs() },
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
        let mut mouse = ShadertoyMouse::new(MouseMode::Original);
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
    fn a_new_drag_continues_where_the_last_left_the_camera() {
        let mut mouse = ShadertoyMouse::new(MouseMode::Continue);
        mouse.cursor_moved([100.0, 50.0]);
        mouse.button_pressed();
        assert_eq!(mouse.uniform()[0], 0.0, "the first press does not move the camera");
        mouse.cursor_moved([160.0, 50.0]);
        assert_eq!(mouse.uniform()[0], 60.0, "dragging 60 px turns it by 60 px");
        mouse.button_released();
        mouse.cursor_moved([500.0, 20.0]);
        mouse.button_pressed();
        assert_eq!(mouse.uniform()[0], 60.0, "a press elsewhere keeps the camera where it was");
        mouse.frame_drawn();
        mouse.cursor_moved([470.0, 20.0]);
        let [x, y, z, w] = mouse.uniform();
        assert_eq!([x, y], [30.0, 20.0], "x continues, y is the cursor's");
        assert_eq!(x - z, 470.0 - 500.0, "x − z is the drag distance, as in Shadertoy");
        assert!(z > 0.0 && w < 0.0);
    }

    #[test]
    fn the_original_mode_jumps_to_the_cursor() {
        let mut mouse = ShadertoyMouse::new(MouseMode::Original);
        mouse.cursor_moved([100.0, 50.0]);
        mouse.button_pressed();
        assert_eq!(mouse.uniform()[0], 100.0);
    }

    #[test]
    fn flips_y_to_a_bottom_left_origin() {
        assert_eq!(ShadertoyMouse::to_shadertoy(5.0, 0.0, 563), [5.0, 563.0]);
        assert_eq!(ShadertoyMouse::to_shadertoy(5.0, 563.0, 563), [5.0, 0.0]);
    }
}
