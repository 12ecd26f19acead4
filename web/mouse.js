// Shadertoy's iMouse from pointer presses, moves and releases, as
// src/window/mouse.rs builds it from window events (the browser test feeds
// both the same events and compares every value): xy the drag position, z
// the click's x (negative once released), w the click's y (positive only in
// the click's frame). In "continue" mode a new drag starts where the last
// one left the camera instead of jumping to the cursor. Positions are in
// physical pixels with the origin bottom-left.
export class ShadertoyMouse {
  constructor(mode, initial) {
    this.mode = mode;
    this.offsetX = 0;
    this.drag = [initial[0], initial[1]];
    this.click = [initial[2], initial[3]];
    this.down = false;
    this.clickFrame = false;
  }

  // A new MOUSE_MODE, as the window's set_mode takes it: "original" drops
  // the offset a "continue" drag kept, so the camera follows the cursor.
  setMode(mode) {
    this.mode = mode;
    if (mode === 'original') {
      this.offsetX = 0;
    }
  }

  press(position) {
    if (this.mode === 'continue') {
      // The x the shader saw last, reached again from this position.
      this.offsetX = this.drag[0] + this.offsetX - position[0];
    }
    this.down = true;
    this.clickFrame = true;
    this.click = position;
    this.drag = position;
  }

  move(position) {
    if (this.down) {
      this.drag = position;
    }
  }

  release() {
    this.down = false;
  }

  uniform() {
    const clickX = this.click[0] + this.offsetX;
    return [
      this.drag[0] + this.offsetX,
      this.drag[1],
      this.down ? Math.abs(clickX) : -Math.abs(clickX),
      this.clickFrame ? Math.abs(this.click[1]) : -Math.abs(this.click[1]),
    ];
  }

  // After each drawn frame: the click frame is over.
  frameDrawn() {
    this.clickFrame = false;
  }
}
