//! The grid's entry points: the full-screen vertex stage, `fs_main` and
//! `cs_main`, and the pixel colour they share (chapter 9's samples).


/// What every pixel of a frame shares and only time, mouse and resolution
/// change: the camera and the bouncing spheres' heights. Computing it takes
/// about 15 sines and cosines, a large share of a frame without
/// antialiasing on lavapipe where each pixel did it (docs/speed.md), so the
/// vertex stage computes it (three times a frame) and hands it to every
/// fragment unchanged.
struct FrameConstants {
    camera: Camera,
    bounce_heights: vec4<f32>,
}

fn frame_constants() -> FrameConstants {
    return FrameConstants(build_camera(frame.time, frame.mouse.x, frame.aspect), bounce_heights(frame.time));
}

/// A corner of the full-screen triangle with the frame's constants. Flat
/// interpolation passes the provoking vertex's values through as they are;
/// all three vertices compute the same ones.
struct FullScreenVertex {
    @builtin(position) position: vec4<f32>,
    @location(0) @interpolate(flat) camera_position: vec3<f32>,
    @location(1) @interpolate(flat) rotation_x: vec3<f32>,
    @location(2) @interpolate(flat) rotation_y: vec3<f32>,
    @location(3) @interpolate(flat) rotation_z: vec3<f32>,
    @location(4) @interpolate(flat) distance_to_plane: f32,
    @location(5) @interpolate(flat) bounce_heights: vec4<f32>,
}

/// One triangle that covers the whole target, generated from the vertex
/// index: no vertex buffer.
@vertex
fn vs_main(@builtin(vertex_index) vertex_index: u32) -> FullScreenVertex {
    let corner = vec2<f32>(f32((vertex_index << 1u) & 2u), f32(vertex_index & 2u));
    let constants = frame_constants();
    let camera = constants.camera;
    return FullScreenVertex(
        vec4<f32>(corner * 2.0 - 1.0, 0.0, 1.0),
        camera.position,
        camera.rotation[0],
        camera.rotation[1],
        camera.rotation[2],
        camera.distance_to_plane,
        constants.bounce_heights,
    );
}

/// Offset in pixels of the seed's antialiasing sample `index` (0 to 8) from
/// the pixel's centre: a 3 × 3 grid 0.3 px apart, x in the outer order
/// (−1, 0, 1) and y in the inner, as the original loops; 4 is the centre.
fn grid_sample_offset(index: u32) -> vec2<f32> {
    return vec2<f32>(f32(i32(index / 3u) - 1) * 0.3, f32(i32(index % 3u) - 1) * 0.3);
}

/// Offset in pixels of `SAMPLE_GRID`'s sample `index` (0 to n² − 1) from the
/// pixel's centre: the centre of cell (index / n, index % n) of an n × n
/// split of the pixel.
fn even_grid_offset(index: u32, n: u32) -> vec2<f32> {
    let cell = vec2<u32>(index / n, index % n);
    return (vec2<f32>(cell) + 0.5) / f32(n) - 0.5;
}

/// Colour of the pixel whose centre is at `frag_coord` (Shadertoy's
/// convention: origin bottom-left), shared by both entry points.
fn pixel_colour(pixel_centre: vec2<f32>, constants: FrameConstants) -> vec3<f32> {
    let resolution = frame.resolution;
    let frag_coord = pixel_centre + frame.jitter;
    let scene = build_scene(constants.bounce_heights);
    let camera = constants.camera;
    var colour = vec3<f32>(0.0);
    if SAMPLE_GRID > 0u {
        // n × n samples at the centres of an n × n split of the pixel.
        // One loop over the n² samples, testing for its end last (below).
        // (n is at least 1 here; the max keeps the division valid where the
        // pipeline constant makes it 0 and this code dead.)
        let n = max(SAMPLE_GRID, 1u);
        let cells = f32(n);
        var sample = 0u;
        loop {
            let direction = primary_ray_direction(frag_coord + even_grid_offset(sample, n), resolution, camera);
            colour += trace(scene, camera.position, direction);
            sample++;
            if sample >= n * n {
                break;
            }
        }
        colour /= cells * cells;
    } else if ANTIALIASING_ENABLED {
        // Chapter 9: nine samples 0.3 px apart, averaged with equal weight.
        // The loop tests for its end last: lavapipe runs a loop's body until
        // its end before it looks whether any lane is left, so a loop that
        // tests first runs its body once more with none, here a trace's
        // first bounce (docs/speed.md, "Loops test for their end last").
        var index = 0u;
        loop {
            let direction = primary_ray_direction(frag_coord + grid_sample_offset(index), resolution, camera);
            colour += trace(scene, camera.position, direction);
            index++;
            if index >= 9u {
                break;
            }
        }
        colour /= 9.0;
    } else {
        let direction = primary_ray_direction(frag_coord, resolution, camera);
        colour = trace(scene, camera.position, direction);
    }
    return colour;
}

/// The product's pass: one fragment per pixel of the full-screen triangle.
@fragment
fn fs_main(vertex: FullScreenVertex) -> @location(0) vec4<f32> {
    // WGSL's position has its origin top-left; Shadertoy's fragCoord bottom-left.
    let frag_coord = vec2<f32>(vertex.position.x, frame.resolution.y - vertex.position.y);
    // Linear values straight into the 8-bit target, as the original does.
    return vec4<f32>(pixel_colour(frag_coord, vertex_constants(vertex)), 1.0);
}

/// The same tracing from a compute entry point (`PASS = "compute"`), one
/// invocation per pixel in tiles of its workgroup, written into the frame
/// as a storage texture (`compute_target`, of the target's format): some
/// GPUs run fragment shaders far slower than compute.
@compute @workgroup_size(8, 8)
fn cs_main(@builtin(global_invocation_id) id: vec3<u32>) {
    let size = vec2<u32>(frame.resolution);
    if id.x >= size.x || id.y >= size.y {
        return;
    }
    let frag_coord = vec2<f32>(f32(id.x) + 0.5, frame.resolution.y - (f32(id.y) + 0.5));
    // Without a vertex stage, each invocation computes the frame's constants.
    textureStore(compute_target, id.xy, vec4<f32>(pixel_colour(frag_coord, frame_constants()), 1.0));
}
