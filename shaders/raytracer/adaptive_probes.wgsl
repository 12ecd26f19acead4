//! Adaptive antialiasing's probes: what pass 1 writes (colour bits and the
//! carried path word), `fs_probe`, and how pass 2 reads a pixel's 3 × 3
//! neighbourhood of them.


/// A probe as pass 1 leaves it: the colour's bits in xyz, and in w those
/// of its path word carried as a float (`carried_path_word`). The cheap
/// half takes the probes around a pixel as four floats each in [1, 2]
/// (`carried`), which the fine derivatives pass on to the bit
/// (`quad_partner_carried_x`), and the pixel's own colour as it is.
///
/// The path word, 22 bits of the path's hash and the flag bit that the
/// cone may meet an edge, is carried as 1 + word · 2⁻²³, exactly: two paths
/// whose hashes agree in 22 bits pass for one with a chance of one in four
/// million.
fn carried_path_word(path: u32, near_edge: bool) -> f32 {
    let word = (path & (NEAR_EDGE_BIT - 1u)) | select(0u, NEAR_EDGE_BIT, near_edge);
    return 1.0 + f32(word) * PATH_WORD_STEP;
}

const NEAR_EDGE_BIT: u32 = 0x400000u;
const PATH_WORD_STEP: f32 = 1.0 / 8388608.0;
/// The carried word from which on the flag is set.
const CARRIED_NEAR_EDGE: f32 = 1.0 + f32(NEAR_EDGE_BIT) * PATH_WORD_STEP;

/// The colour is carried as 1 + c / CARRIED_COLOUR_SPAN, to within 2⁻²⁰ (a
/// millionth of a level), for the neighbours' range and curvature; colours
/// stay below 6 (BRIGHTEST_HIT a bounce, weighted by reflectiveness of
/// at most 0.5 but the mirror's, whose own colour is dark), and one beyond
/// the span would be carried as the span.
const CARRIED_COLOUR_SPAN: f32 = 8.0;

/// The probe `probe` as the cheap half carries it.
fn carried(probe: vec4<u32>) -> vec4<f32> {
    let colour = clamp(bitcast<vec3<f32>>(probe.xyz), vec3<f32>(0.0), vec3<f32>(CARRIED_COLOUR_SPAN));
    return vec4<f32>(1.0 + colour / CARRIED_COLOUR_SPAN, bitcast<f32>(probe.w));
}

/// The colour that `carried` carries (both steps back are exact).
fn carried_colour(carried: vec4<f32>) -> vec3<f32> {
    return (carried.xyz - 1.0) * CARRIED_COLOUR_SPAN;
}

/// Whether the probe's cone may meet an edge.
fn carried_near_edge(carried: vec4<f32>) -> bool {
    return carried.w >= CARRIED_NEAR_EDGE;
}

/// The carried path word without the flag: equal for equal hashes (the
/// subtraction is exact in [1, 2]).
fn carried_path(carried: vec4<f32>) -> f32 {
    return select(carried.w, carried.w - (CARRIED_NEAR_EDGE - 1.0), carried_near_edge(carried));
}

/// The 3 × 3 probes around a pixel (WGSL's rows, origin top-left), row by
/// row, carried, and the pixel's own colour.
struct Neighbourhood {
    carried: array<vec4<f32>, 9>,
    colour: vec3<f32>,
}

/// The frame's constants as the vertex stage hands them over.
fn vertex_constants(vertex: FullScreenVertex) -> FrameConstants {
    let camera = Camera(vertex.camera_position, mat3x3<f32>(vertex.rotation_x, vertex.rotation_y, vertex.rotation_z),
                        vertex.distance_to_plane);
    return FrameConstants(camera, vertex.bounce_heights);
}

/// Shadertoy's fragCoord of the fragment at WGSL's `position` (origin
/// top-left; Shadertoy's is bottom-left), with the frame's jitter.
fn shadertoy_coord(position: vec4<f32>) -> vec2<f32> {
    return vec2<f32>(position.x, frame.resolution.y - position.y) + frame.jitter;
}

/// Pass 1 of either form: the centre sample of the pixel at `frag_coord`
/// (Shadertoy's convention, jitter included), as the axis of its samples'
/// cone (see `carried_path_word`).
fn probe_pixel(frag_coord: vec2<f32>, constants: FrameConstants) -> vec4<u32> {
    let scene = build_scene(constants.bounce_heights);
    let camera = constants.camera;
    let direction = primary_ray_direction(frag_coord, frame.resolution, camera);
    // One pixel spans 1 / (distance · height) radians at the screen's centre
    // (the plane is 1 high) and less away from it.
    let pixel_angle = 1.0 / (camera.distance_to_plane * frame.resolution.y);
    let traced = trace_ray(scene, camera.position, direction, true, Cone(0.0, sample_cone_pixels() * pixel_angle));
    return bitcast<vec4<u32>>(vec4<f32>(traced.colour, carried_path_word(traced.path, traced.near_edge)));
}

/// Pass 1 as a fragment pass.
@fragment
fn fs_probe(vertex: FullScreenVertex) -> @location(0) vec4<u32> {
    return probe_pixel(shadertoy_coord(vertex.position), vertex_constants(vertex));
}

/// The probe at `pixel`, or at the frame's nearest pixel.
fn load_probe(pixel: vec2<i32>) -> vec4<u32> {
    let last = vec2<i32>(textureDimensions(probes)) - 1;
    return textureLoad(probes, clamp(pixel, vec2<i32>(0), last));
}

/// The neighbourhood of `pixel` by nine loads (the compute form).
fn probes_around(pixel: vec2<i32>) -> Neighbourhood {
    var probed: array<vec4<f32>, 9>;
    var colour = vec3<f32>(0.0);
    for (var row = 0; row < 3; row++) {
        for (var column = 0; column < 3; column++) {
            let probe = load_probe(pixel + vec2<i32>(column - 1, row - 1));
            probed[3 * row + column] = carried(probe);
            if row == 1 && column == 1 {
                colour = bitcast<vec3<f32>>(probe.xyz);
            }
        }
    }
    return Neighbourhood(probed, colour);
}

/// `probes_around` in a fragment shader, by four loads instead of nine. The
/// four pixels of a 2 × 2 quad need the 4 × 4 probes around it; each loads
/// the 2 × 2 of them on its own side of the quad (all in its own 3 × 3) and
/// takes the five more it needs from the other three, through the fine
/// derivatives, which subtract one pixel's value from its neighbour's in
/// the quad, exactly for the carried probes (`quad_partner_carried_x`). On
/// lavapipe a load costs a little more than passing one probe on
/// (docs/speed.md, "Figures behind the code").
fn probes_around_in_quad(pixel: vec2<i32>) -> Neighbourhood {
    let place = quad_place(pixel);
    let right = place.right;
    let lower = place.lower;
    // The loaded 2 × 2 starts one pixel up and left of the quad, or one
    // pixel into it, and its row and column towards the quad's middle
    // (`inner`) are what the partners across the middle need.
    let corner = pixel - vec2<i32>(select(1, 0, right), select(1, 0, lower));
    let top_left_probe = load_probe(corner);
    let top_right_probe = load_probe(corner + vec2<i32>(1, 0));
    let bottom_left_probe = load_probe(corner + vec2<i32>(0, 1));
    let bottom_right_probe = load_probe(corner + vec2<i32>(1, 1));
    // The pixel's own is the loaded 2 × 2's corner nearest the quad's middle.
    let own = select(select(bottom_right_probe, bottom_left_probe, right), select(top_right_probe, top_left_probe, right),
                     lower);
    let top_left = carried(top_left_probe);
    let top_right = carried(top_right_probe);
    let bottom_left = carried(bottom_left_probe);
    let bottom_right = carried(bottom_right_probe);
    let inner_of_top = select(top_right, top_left, right);
    let inner_of_bottom = select(bottom_right, bottom_left, right);
    let inner_of_left = select(bottom_left, top_left, lower);
    let inner_of_right = select(bottom_right, top_right, lower);
    // From the partner across the quad's middle column: its inner column;
    // across the middle row: its inner row; and from the diagonal one its
    // inner corner, which the row partner got from it in the first step.
    let across_top = quad_partner_carried_x(inner_of_top, right);
    let across_bottom = quad_partner_carried_x(inner_of_bottom, right);
    let across_left = quad_partner_carried_y(inner_of_left, lower);
    let across_right = quad_partner_carried_y(inner_of_right, lower);
    let across_corner = quad_partner_carried_y(select(across_bottom, across_top, lower), lower);
    // The 3 × 3: the loaded 2 × 2 and the partners' row and column, placed
    // on the side of the pixel that they lie on.
    let own_top = in_row_order(top_left, top_right, across_top, right);
    let own_bottom = in_row_order(bottom_left, bottom_right, across_bottom, right);
    let partners = in_row_order(across_left, across_right, across_corner, right);
    var probed: array<vec4<f32>, 9>;
    for (var column = 0u; column < 3u; column++) {
        probed[column] = select(own_top[column], partners[column], lower);
        probed[3u + column] = select(own_bottom[column], own_top[column], lower);
        probed[6u + column] = select(partners[column], own_bottom[column], lower);
    }
    return Neighbourhood(probed, bitcast<vec3<f32>>(own.xyz));
}

/// The three probes of a row of `probes_around_in_quad` from left to
/// right: the pixel's own two (`left`, `right`) and the partner's (`across`),
/// which lies to the right of them, or, where the pixel is the quad's
/// right one, to the left.
fn in_row_order(left: vec4<f32>, right: vec4<f32>, across: vec4<f32>, pixel_is_right: bool) -> array<vec4<f32>, 3> {
    return array<vec4<f32>, 3>(select(left, across, pixel_is_right), select(right, left, pixel_is_right),
                               select(across, right, pixel_is_right));
}
