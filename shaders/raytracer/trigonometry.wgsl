//! Sine, cosine and tangent with the same value on every device, for the
//! camera, the field of view and the bounces (the `portable_*` functions).

// WGSL leaves the precision of sin, cos and tan to the implementation, and
// they differ: SwiftShader's (Chromium's software WebGPU) moved the camera
// and the spheres enough to change many pixels by more than two levels,
// where lavapipe's matched the f64 reference (docs/speed.md, "Figures behind the code"). These
// use only +, − and ×, so every device computes the frame's camera and sphere
// positions to within an ulp or two. They run once per vertex of the
// full-screen triangle (see `FrameConstants`), not per pixel.

/// π/2 in three parts for the range reduction (Cody and Waite): the first
/// has 8 significant bits and the second 11, so that k times each is exact in
/// f32 for |k| < 2¹³, that is for |x| up to about 12 800; the third is the rest.
const HALF_PI_HIGH: f32 = 1.5703125;
const HALF_PI_MIDDLE: f32 = 4.837512969970703e-4;
const HALF_PI_LOW: f32 = 7.549790126404332e-8;
const TWO_OVER_PI: f32 = 0.63661975;

/// x = quarter_turns · π/2 + rest, with |rest| ≤ π/4.
struct QuarterTurns {
    rest: f32,
    /// quarter_turns modulo 4 (two's complement makes −1 & 3 = 3).
    quadrant: i32,
}

fn reduce_to_quarter_turns(x: f32) -> QuarterTurns {
    let turns = round(x * TWO_OVER_PI);
    let rest = ((x - turns * HALF_PI_HIGH) - turns * HALF_PI_MIDDLE) - turns * HALF_PI_LOW;
    return QuarterTurns(rest, i32(turns) & 3);
}

/// Taylor series to x⁹ and x¹⁰: on |x| ≤ π/4 the first term left out is
/// below 2·10⁻⁹, far under half an ulp of the result.
fn sin_near_zero(x: f32) -> f32 {
    let x2 = x * x;
    return x + x * x2 * (-1.0 / 6.0 + x2 * (1.0 / 120.0 + x2 * (-1.0 / 5040.0 + x2 * (1.0 / 362880.0))));
}

fn cos_near_zero(x: f32) -> f32 {
    let x2 = x * x;
    return 1.0 + x2 * (-0.5 + x2 * (1.0 / 24.0 + x2 * (-1.0 / 720.0 + x2 * (1.0 / 40320.0 + x2 * (-1.0 / 3628800.0)))));
}

fn portable_sin(x: f32) -> f32 {
    let reduced = reduce_to_quarter_turns(x);
    let odd_quadrant = (reduced.quadrant & 1) == 1;
    let value = select(sin_near_zero(reduced.rest), cos_near_zero(reduced.rest), odd_quadrant);
    return select(value, -value, reduced.quadrant >= 2);
}

fn portable_cos(x: f32) -> f32 {
    let reduced = reduce_to_quarter_turns(x);
    let odd_quadrant = (reduced.quadrant & 1) == 1;
    let value = select(cos_near_zero(reduced.rest), sin_near_zero(reduced.rest), odd_quadrant);
    return select(value, -value, reduced.quadrant == 1 || reduced.quadrant == 2);
}

fn portable_tan(x: f32) -> f32 {
    return portable_sin(x) / portable_cos(x);
}
