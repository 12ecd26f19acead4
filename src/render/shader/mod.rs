//! Where the WGSL lives and how a module is made of it: the raytracer's
//! parts, and the checked source (built in or a `--shader` file) with the
//! bindings' declarations appended. The window, the offscreen path, the
//! browser page and the tests all take the shader from here, so there is
//! exactly one copy of it.

pub mod parts;
pub mod source;
