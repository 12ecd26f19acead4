// Adaptive antialiasing's full path shared by a whole SIMD vector: appended
// to raytracer.wgsl, whose functions it uses, where the adapter runs
// fragments in subgroups of eight lanes and the device has subgroup
// operations (lavapipe on a CPU with 256-bit vectors; `FullPathSharing` in
// src/render/forms/adaptive.rs). Kept apart because a module that uses subgroup
// operations is refused where the device lacks them; the quad form in
// raytracer.wgsl (`fs_resolve_full`) serves everywhere else, and both draw
// the same pixels to the bit.

/// The full path in a fragment shader, for a vector of eight lanes (two
/// 2 × 2 quads on lavapipe) of which at least one pixel needs it. Turns of
/// eight samples for each such pixel: in turn t lane l traces its other
/// sample 8t + l (`other_sample_offset`; none where that is past the last),
/// and the pixel takes the eight values through broadcasts (one turn for
/// the seed's eight). The quad form takes as many turns of a quarter of the
/// samples as the busier of the vector's quads has pixels to settle; this
/// form an eighth a turn for each pixel of both, fewer samples in all
/// (docs/speed.md, "Figures behind the code"). Each position's share is
/// summed in the order `traced_share` sums it, and the shares as
/// `others_total` adds them, so the pixels are those of the quad and
/// compute forms.
///
/// It counts on what lavapipe does: every lane of a vector runs, also one
/// whose quad failed the depth test or lies past the frame's edge (the
/// WGSL subgroup rules leave a broadcast from such a lane undefined). The
/// host chooses this form on CPU adapters alone, and the tests draw it
/// beside the quad form.
@fragment
fn fs_resolve_full_vector(vertex: FullScreenVertex, @builtin(subgroup_invocation_id) lane: u32)
    -> @location(0) vec4<f32> {
    let pixel = vec2<i32>(vertex.position.xy);
    let own = quad_place(pixel).position;
    // A helper beyond the frame's edge traces but never owns a pixel.
    let inside = all(pixel < vec2<i32>(textureDimensions(marks)));
    let needs_full = ((quad_mark(pixel) >> own) & 1u) == 1u && inside;
    let constants = vertex_constants(vertex);
    let scene = build_scene(constants.bounce_heights);
    let coord = shadertoy_coord(vertex.position);
    let others_count = other_sample_count();
    let turns = (others_count + 7u) / 8u;
    // (A vector that passed the depth test has at least one such pixel, and
    // every pixel one turn or more; the tests come last, see `pixel_colour`.)
    var others = vec3<f32>(0.0);
    var left_to_trace = subgroupBallot(needs_full).x;
    loop {
        let owner = firstTrailingBit(left_to_trace);
        left_to_trace &= left_to_trace - 1u;
        let at = subgroupShuffle(coord, owner);
        // Position p's share: lanes p and p + 4 of every turn, in turn.
        var shares = array<vec3<f32>, 4>(vec3<f32>(0.0), vec3<f32>(0.0), vec3<f32>(0.0), vec3<f32>(0.0));
        var turn = 0u;
        loop {
            let other = 8u * turn + lane;
            let offset = other_sample_offset(min(other, others_count - 1u));
            let traced = trace(scene, constants.camera.position,
                               primary_ray_direction(at + offset, frame.resolution, constants.camera));
            let sample = select(vec3<f32>(0.0), traced, other < others_count);
            shares = array<vec3<f32>, 4>((shares[0] + subgroupBroadcast(sample, 0u)) + subgroupBroadcast(sample, 4u),
                                         (shares[1] + subgroupBroadcast(sample, 1u)) + subgroupBroadcast(sample, 5u),
                                         (shares[2] + subgroupBroadcast(sample, 2u)) + subgroupBroadcast(sample, 6u),
                                         (shares[3] + subgroupBroadcast(sample, 3u)) + subgroupBroadcast(sample, 7u));
            turn++;
            if turn >= turns {
                break;
            }
        }
        others = select(others, others_total(shares, own), lane == owner);
        if left_to_trace == 0u {
            break;
        }
    }
    let colour = full_path_colour(others, bitcast<vec3<f32>>(load_probe(pixel).xyz));
    if !needs_full {
        discard;
    }
    return vec4<f32>(colour, 1.0);
}
