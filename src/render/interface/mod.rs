//! The GPU interface of the raytracer, named once: the bindings of group 0
//! and the formats between the passes, and what changes from frame to
//! frame (the uniform block). The ground floor of `render`: everything
//! else builds from these, and `tests/suite/shader_validation.rs` holds
//! them to naga's reflection of the shader.

pub mod bindings;
pub mod formats;
pub mod frame;
