//! Adaptive antialiasing in compute form: `cs_probe`, `cs_resolve_easy`,
//! which lists the pixels it cannot settle, and `cs_resolve_full` over
//! that list, dispatched indirectly.

// The compute form (PASS = "compute"): the probe into a storage texture, the
// cheap half of pass 2 for every pixel, writing the pixels it settles and
// listing the others, then the full path over that list alone, dispatched
// indirectly, so that every invocation of a warp traces eight samples.

/// The pixels that need the full path, and the indirect dispatch over them:
/// (x, y, z) workgroups for `cs_resolve_full`, in rows of x workgroups (no
/// dispatch may have more than 65535 in one direction) that the listing
/// adds as the list grows; the host sets x and resets the rest to (0, 1, 0)
/// before every frame. The listing writes it; the
/// full path reads it through `listed`, the same buffer bound read-only,
/// since wgpu lets a dispatch read its indirect arguments only from a buffer
/// it does not also write.
struct FullPathList {
    groups_x: u32,
    groups_y: atomic<u32>,
    groups_z: u32,
    count: atomic<u32>,
    pixels: array<u32>,
}

struct ListedPixels {
    groups_x: u32,
    groups_y: u32,
    groups_z: u32,
    count: u32,
    pixels: array<u32>,
}

/// Invocations per workgroup of `cs_resolve_full`.
const FULL_PATH_GROUP: u32 = 64u;

/// The compute pixel `id` (WGSL's rows) in Shadertoy's convention, jitter
/// included.
fn compute_coord(id: vec2<u32>) -> vec2<f32> {
    return vec2<f32>(f32(id.x) + 0.5, frame.resolution.y - (f32(id.y) + 0.5)) + frame.jitter;
}

@compute @workgroup_size(8, 8)
fn cs_probe(@builtin(global_invocation_id) id: vec3<u32>) {
    let size = vec2<u32>(frame.resolution);
    if id.x >= size.x || id.y >= size.y {
        return;
    }
    textureStore(probe_target, id.xy, probe_pixel(compute_coord(id.xy), frame_constants()));
}

@compute @workgroup_size(8, 8)
fn cs_resolve_easy(@builtin(global_invocation_id) id: vec3<u32>) {
    let size = vec2<u32>(frame.resolution);
    if id.x >= size.x || id.y >= size.y {
        return;
    }
    let easy = resolve_easy(probes_around(vec2<i32>(id.xy)));
    if easy.agrees {
        textureStore(compute_target, id.xy, vec4<f32>(easy.colour, 1.0));
        return;
    }
    let slot = atomicAdd(&full_path.count, 1u);
    if slot < arrayLength(&full_path.pixels) {
        full_path.pixels[slot] = (id.y << 16u) | id.x;
        atomicMax(&full_path.groups_y, slot / (FULL_PATH_GROUP * full_path.groups_x) + 1u);
    } else {
        // A list too long for the device's largest buffer: traced here.
        store_full_pixel(id.xy);
    }
}

@compute @workgroup_size(64)
fn cs_resolve_full(@builtin(global_invocation_id) id: vec3<u32>) {
    let index = id.y * FULL_PATH_GROUP * listed.groups_x + id.x;
    if index >= min(listed.count, arrayLength(&listed.pixels)) {
        return;
    }
    let packed = listed.pixels[index];
    store_full_pixel(vec2<u32>(packed & 0xffffu, packed >> 16u));
}

/// The full path of the compute pixel `pixel`, into the target.
fn store_full_pixel(pixel: vec2<u32>) {
    let centre = bitcast<vec3<f32>>(load_probe(vec2<i32>(pixel)).xyz);
    let own = quad_place(vec2<i32>(pixel)).position;
    textureStore(compute_target, pixel, vec4<f32>(resolve_full(compute_coord(pixel), own, centre, frame_constants()), 1.0));
}
