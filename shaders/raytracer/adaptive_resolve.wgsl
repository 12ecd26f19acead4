//! Adaptive antialiasing's pass 2 as fragment passes: the cheap half
//! (`fs_resolve_easy`), which settles the pixels the centre stands for
//! and marks the rest, and the full path (`fs_resolve_full`).

/// Pass 2's cheap half at `pixel` (WGSL's rows, origin top-left): whether
/// the centre sample stands for all the pixel's samples, and then the
/// pixel's colour.
struct EasyPixel {
    agrees: bool,
    colour: vec3<f32>,
}

/// A pixel whose cone met no edge sees one path in all its samples (the
/// cone's tests are conservative), so its samples' colours change smoothly,
/// and their mean is the centre plus `curvature_weight()` times the
/// Laplacian (0.03 for the seed's nine; exact for colours that change
/// quadratically, whatever their slope), each direction's second difference
/// taken only where both neighbours share the path. It stands for the grid
/// where the centres of the neighbours of the same path stay within
/// ANTIALIASING_THRESHOLD levels, or within twice that where, with all
/// eight on the path, the colour is nearly quadratic: its second
/// differences and their change from row to row and column to column,
/// scaled by the correction's weight, stay under a third of the threshold (smooth shading across a near
/// sphere changes by many levels, but not in that way). Steeper change
/// than that is left to the grid: in frames of a few dozen pixels the
/// estimate of a steep slope came out a level off in one pixel of a hundred.
/// Every other pixel needs the full grid.
fn resolve_easy(neighbourhood: Neighbourhood) -> EasyPixel {
    let threshold = frame.options.antialiasing_threshold;
    let probed = neighbourhood.carried;
    let centre = probed[4];
    let colour = carried_colour(centre);
    let path = carried_path(centre);
    var lowest = clamp(colour, vec3<f32>(0.0), vec3<f32>(1.0));
    var highest = lowest;
    // The 3×3 centres row by row (WGSL's rows, top first), and which of
    // them share the path (bit 3·row + column).
    var around: array<vec3<f32>, 9>;
    var sharing = 0u;
    for (var dy = -1; dy <= 1; dy++) {
        for (var dx = -1; dx <= 1; dx++) {
            let index = u32(3 * (dy + 1) + dx + 1);
            let neighbour = probed[index];
            let value = carried_colour(neighbour);
            let stored = clamp(value, vec3<f32>(0.0), vec3<f32>(1.0));
            let same_path = carried_path(neighbour) == path;
            lowest = select(lowest, min(lowest, stored), same_path);
            highest = select(highest, max(highest, stored), same_path);
            around[index] = value;
            sharing |= u32(same_path) << index;
        }
    }
    let along_x = around[3] + around[5] - 2.0 * colour;
    let along_y = around[1] + around[7] - 2.0 * colour;
    let range = (highest - lowest) * 255.0;
    let within_range = all(range <= vec3<f32>(threshold));
    let bend = abs(along_x) + abs(along_y)
             + abs(around[0] + around[2] - 2.0 * around[1] - along_x)
             + abs(around[6] + around[8] - 2.0 * around[7] - along_x)
             + abs(around[0] + around[6] - 2.0 * around[3] - along_y)
             + abs(around[2] + around[8] - 2.0 * around[5] - along_y);
    let nearly_quadratic = sharing == 0x1ffu && all(range <= vec3<f32>(2.0 * threshold))
                         && all(curvature_weight() * 255.0 * bend <= vec3<f32>(threshold / 3.0));
    let agrees = !carried_near_edge(centre) && (within_range || nearly_quadratic);
    let row_shares = (sharing & 0x28u) == 0x28u;
    let column_shares = (sharing & 0x82u) == 0x82u;
    let correction = select(vec3<f32>(0.0), along_x, row_shares) + select(vec3<f32>(0.0), along_y, column_shares);
    // The curvature from the carried colours (0 where they agree, as they
    // do in a flat patch), added to the pixel's own colour as it is.
    return EasyPixel(agrees, neighbourhood.colour + curvature_weight() * correction);
}

/// The full path's samples of the pixel at `frag_coord` that quad position
/// `position` traces, summed in order: its other samples `position`,
/// `position` + 4, `position` + 8, … (`other_sample_offset`; the seed's
/// samples `position` and `position` + 5, since 4 is the probe's). Every
/// form sums a position's share so, starting from zero, so that their
/// pixels agree to the bit.
fn traced_share(frag_coord: vec2<f32>, position: u32, scene: Scene, camera: Camera) -> vec3<f32> {
    var share = vec3<f32>(0.0);
    // (At least one a position: four others or more; the test comes last,
    // see `pixel_colour`.)
    var other = position;
    loop {
        let direction = primary_ray_direction(frag_coord + other_sample_offset(other), frame.resolution, camera);
        share += trace(scene, camera.position, direction);
        other += 4u;
        if other >= other_sample_count() {
            break;
        }
    }
    return share;
}

/// The sum of the full path's samples of the pixel at quad position `own`
/// from their four shares, `pairs[p]` traced by quad position p. Every form
/// adds in this one order, so their pixels agree to the bit: the pixel's own
/// pair and its row partner's, then its column partner's and the diagonal
/// one's. (Picked by selects: an array indexed by a value that varies across
/// lavapipe's lanes goes through memory.)
fn others_total(pairs: array<vec3<f32>, 4>, own: u32) -> vec3<f32> {
    return (picked(pairs, own) + picked(pairs, own ^ 1u)) + (picked(pairs, own ^ 2u) + picked(pairs, own ^ 3u));
}

/// The full path's pixel: the mean of all its samples, the centre from the
/// probe where it is one (tinted for ANTIALIASING_DEBUG).
fn full_path_colour(others: vec3<f32>, centre: vec3<f32>) -> vec3<f32> {
    let total = select(others, others + centre, centre_is_a_sample());
    return tinted_for_debug(total / f32(adaptive_sample_count()));
}

/// `colour`, or with ANTIALIASING_DEBUG tinted magenta: it took the full path.
fn tinted_for_debug(colour: vec3<f32>) -> vec3<f32> {
    if ANTIALIASING_DEBUG {
        return mix(clamp(colour, vec3<f32>(0.0), vec3<f32>(1.0)), vec3<f32>(1.0, 0.0, 1.0), 0.5);
    }
    return colour;
}

/// Pass 2's full path in the compute form, for the pixel at `frag_coord`
/// (Shadertoy's convention) at quad position `own`: all four pairs traced
/// here, so that the sum is the fragment form's.
fn resolve_full(frag_coord: vec2<f32>, own: u32, centre: vec3<f32>, constants: FrameConstants) -> vec3<f32> {
    let scene = build_scene(constants.bounce_heights);
    var pairs: array<vec3<f32>, 4>;
    for (var position = 0u; position < 4u; position++) {
        pairs[position] = traced_share(frag_coord, position, scene, constants.camera);
    }
    return full_path_colour(others_total(pairs, own), centre);
}

/// Pass 2 as two passes of one draw each, so that lavapipe's 8-wide SIMD
/// shades the full path only in blocks that need it: code a fragment
/// shader holds costs there even where no lane takes it, but blocks that
/// fail the early depth test are skipped whole. The first settles every
/// pixel it can and marks each 2 × 2 quad with depth 0 where all four are
/// settled, else with which of them are not (`MARK_STEPS`); the second,
/// tested "less than" at depth 0, runs only on the marked quads, whole.
struct EasyFragment {
    @location(0) colour: vec4<f32>,
    @builtin(frag_depth) depth: f32,
}

/// A quad's mark: the bits of its pixels that need the full path (1 <<
/// their `QuadPlace::position`) as a depth of that many fifteenths, exact in 16 bits
/// (65535 = 15 · 4369); 0 where none does.
const MARK_STEPS: f32 = 15.0;

/// The bits of the pixels of `pixel`'s quad that need the full path, from
/// each pixel's own (`needs_full`): its row's, then its column's.
fn quad_needs_full(pixel: vec2<i32>, needs_full: bool) -> u32 {
    let place = quad_place(pixel);
    let own = vec4<u32>(select(0u, 1u << place.position, needs_full));
    let row = own | quad_partner_x(own, place.right);
    return (row | quad_partner_y(row, place.lower)).x;
}

@fragment
fn fs_resolve_easy(vertex: FullScreenVertex) -> EasyFragment {
    let pixel = vec2<i32>(vertex.position.xy);
    let easy = resolve_easy(probes_around_in_quad(pixel));
    let marks = quad_needs_full(pixel, !easy.agrees);
    return EasyFragment(vec4<f32>(easy.colour, 1.0), f32(marks) / MARK_STEPS);
}

/// `values[index]` by selects.
fn picked(values: array<vec3<f32>, 4>, index: u32) -> vec3<f32> {
    return select(select(values[0], values[1], index == 1u), select(values[2], values[3], index == 3u), index >= 2u);
}

/// The bits of the pixels of `pixel`'s quad that need the full path
/// (`quad_needs_full`): a quad's pixels share its mark, and one beyond the
/// frame's last column or row (a helper, where the size is odd) reads its
/// partner's.
fn quad_mark(pixel: vec2<i32>) -> u32 {
    let inside = min(pixel, vec2<i32>(textureDimensions(marks)) - 1);
    return u32(round(textureLoad(marks, inside, 0) * MARK_STEPS));
}

/// The full path in a fragment shader, for a quad of which at least one
/// pixel needs it. The quad's four pixels share the work: each traces a
/// quarter of the other samples (`traced_share`) of every pixel of the
/// quad that needs them, and the shares travel to their pixel through the
/// derivatives. A quad whose pixels all need the full path traces all of
/// them in each, as the grid would; one with a single such pixel a quarter.
/// On lavapipe, whose 8-wide vectors hold two quads and run as long as
/// their longest lane, most of the full path's samples are left
/// (docs/speed.md, "Figures behind the code"; there the whole vector
/// shares them instead: `full_path_vector.wgsl`). The pixels of the quad
/// that the cheap half settled keep its colour.
@fragment
fn fs_resolve_full(vertex: FullScreenVertex) -> @location(0) vec4<f32> {
    let pixel = vec2<i32>(vertex.position.xy);
    let place = quad_place(pixel);
    let own = place.position;
    let needing = quad_mark(pixel);
    let constants = vertex_constants(vertex);
    let scene = build_scene(constants.bounce_heights);
    // This pixel's pair of samples for each pixel of the quad (zero for
    // those that do not need them), one loop turn for each that does.
    let quad_corner = vertex.position - vec4<f32>(f32(own & 1u), f32(own >> 1u), 0.0, 0.0);
    // (A marked quad has at least one such pixel; the test comes last, see
    // `pixel_colour`.)
    var mine = array<vec3<f32>, 4>(vec3<f32>(0.0), vec3<f32>(0.0), vec3<f32>(0.0), vec3<f32>(0.0));
    var left_to_trace = needing;
    loop {
        let position = firstTrailingBit(left_to_trace);
        left_to_trace &= left_to_trace - 1u;
        let at = quad_corner + vec4<f32>(f32(position & 1u), f32(position >> 1u), 0.0, 0.0);
        let pair = traced_share(shadertoy_coord(at), own, scene, constants.camera);
        for (var slot = 0u; slot < 4u; slot++) {
            mine[slot] = select(mine[slot], pair, slot == position);
        }
        if left_to_trace == 0u {
            break;
        }
    }
    // The partners' pairs for this pixel: the row partner's directly; the
    // column partner's added to the diagonal one's, which the column
    // partner got from its own row partner in the same step. (Picked by
    // selects: an array indexed by a value that varies across lavapipe's
    // lanes goes through memory.)
    let row_partners = quad_partner_colours_x(picked(mine, own ^ 1u), picked(mine, own ^ 3u), place.right);
    let column_partners = quad_partner_colour_y(picked(mine, own ^ 2u) + row_partners[1], place.lower);
    // As `others_total` adds them, so that both forms agree to the bit.
    let others = (picked(mine, own) + row_partners[0]) + column_partners;
    let colour = full_path_colour(others, bitcast<vec3<f32>>(load_probe(pixel).xyz));
    if ((needing >> own) & 1u) == 0u {
        discard;
    }
    return vec4<f32>(colour, 1.0);
}
