//! What an 8-bit UNORM target stores for a linear colour: the rounding the
//! GPU applies, restated for frames made on the CPU (the f64 reference, the
//! average of accumulated frames).

/// Linear RGB colours, top row first, as an 8-bit UNORM target stores them
/// (see [`to_unorm8`]), with alpha 1.
pub fn linear_to_rgba8(size: (u32, u32), colours: impl Iterator<Item = [f64; 3]>) -> image::RgbaImage {
    let bytes: Vec<u8> = colours.flat_map(|[r, g, b]| [to_unorm8(r), to_unorm8(g), to_unorm8(b), 255]).collect();
    image::RgbaImage::from_raw(size.0, size.1, bytes).expect("one colour per pixel")
}

/// The 8-bit value a UNORM target stores for `value`; NaN stores 0.
pub fn to_unorm8(value: f64) -> u8 {
    if value.is_nan() {
        return 0;
    }
    (value.clamp(0.0, 1.0) * 255.0).round() as u8
}
