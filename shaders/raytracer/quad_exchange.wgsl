//! Exchanges within a 2 × 2 quad of fragments through the fine
//! derivatives, exact to the bit: how the quad's pixels share probes and
//! samples.

// Exchanges within a 2 × 2 quad of fragments. The fine derivative of a
// value is the difference b − a between the two pixels of the row (or of
// the column), the same in both, so each gets the other's value back as
// a + (b − a) or b − (b − a). That is exact for two floats in [1, 2),
// whose difference is exact: so 32-bit words travel as two such floats
// with 16 of their bits in the mantissa.

/// Where a pixel sits in its 2 × 2 quad: `position` 0 top-left, 1
/// top-right, 2 bottom-left, 3 bottom-right (bit 0 `right`, bit 1
/// `lower`). The quad's pixels share the full path's samples
/// (`fs_resolve_full`): the one at position p traces the others p, p + 4,
/// … (`traced_share`) of every pixel of the quad that needs them.
struct QuadPlace {
    position: u32,
    right: bool,
    lower: bool,
}

/// The place in its quad of `pixel` (WGSL's rows).
fn quad_place(pixel: vec2<i32>) -> QuadPlace {
    let right = (pixel.x & 1) == 1;
    let lower = (pixel.y & 1) == 1;
    return QuadPlace(u32(right) | (u32(lower) << 1u), right, lower);
}

/// A vector of 32-bit words as two vectors of floats in [1, 2).
struct CarriedWords {
    high: vec4<f32>,
    low: vec4<f32>,
}

/// `words` split into their carried halves.
fn carried_words(words: vec4<u32>) -> CarriedWords {
    let one = vec4<u32>(0x3f800000u);
    return CarriedWords(bitcast<vec4<f32>>(one | ((words >> vec4<u32>(16u)) << vec4<u32>(7u))),
                        bitcast<vec4<f32>>(one | ((words & vec4<u32>(0xffffu)) << vec4<u32>(7u))));
}

/// The words whose carried halves are `high` and `low`.
fn words_carried(high: vec4<f32>, low: vec4<f32>) -> vec4<u32> {
    let mask = vec4<u32>(0xffffu);
    return (((bitcast<vec4<u32>>(high) >> vec4<u32>(7u)) & mask) << vec4<u32>(16u))
         | ((bitcast<vec4<u32>>(low) >> vec4<u32>(7u)) & mask);
}

/// The partner's values from this pixel's `own` and their derivatives
/// `difference` (second pixel's value less the first's); `is_second`: this
/// pixel is the right one of its row, or the lower one of its column.
fn partner_values(own: vec4<f32>, difference: vec4<f32>, is_second: bool) -> vec4<f32> {
    return select(own + difference, own - difference, is_second);
}

/// The values `own` of the other pixel in this pixel's row of its quad, to
/// the bit where all lie in [1, 2] (as `carried`'s do).
fn quad_partner_carried_x(own: vec4<f32>, is_right: bool) -> vec4<f32> {
    return partner_values(own, dpdxFine(own), is_right);
}

/// The same in this pixel's column.
fn quad_partner_carried_y(own: vec4<f32>, is_lower: bool) -> vec4<f32> {
    return partner_values(own, dpdyFine(own), is_lower);
}

/// The words `own` of the other pixel in this pixel's row of its quad.
fn quad_partner_x(own: vec4<u32>, is_right: bool) -> vec4<u32> {
    let carried = carried_words(own);
    return words_carried(partner_values(carried.high, dpdxFine(carried.high), is_right),
                         partner_values(carried.low, dpdxFine(carried.low), is_right));
}

/// The words `own` of the other pixel in this pixel's column of its quad.
fn quad_partner_y(own: vec4<u32>, is_lower: bool) -> vec4<u32> {
    let carried = carried_words(own);
    return words_carried(partner_values(carried.high, dpdyFine(carried.high), is_lower),
                         partner_values(carried.low, dpdyFine(carried.low), is_lower));
}

/// The row partner's two colours `first` and `second`, to the bit.
fn quad_partner_colours_x(first: vec3<f32>, second: vec3<f32>, is_right: bool) -> array<vec3<f32>, 2> {
    let words = quad_partner_x(vec4<u32>(bitcast<vec3<u32>>(first), bitcast<u32>(second.x)), is_right);
    let rest = quad_partner_x(vec4<u32>(bitcast<vec2<u32>>(second.yz), 0u, 0u), is_right);
    return array<vec3<f32>, 2>(bitcast<vec3<f32>>(words.xyz), bitcast<vec3<f32>>(vec3<u32>(words.w, rest.xy)));
}

/// The column partner's colour `own`, to the bit.
fn quad_partner_colour_y(own: vec3<f32>, is_lower: bool) -> vec3<f32> {
    return bitcast<vec3<f32>>(quad_partner_y(vec4<u32>(bitcast<vec3<u32>>(own), 0u), is_lower).xyz);
}
