//! Adaptive antialiasing's samples: the seed's nine (`SAMPLE_GRID` 0) or
//! `SAMPLE_GRID`'s n × n, the cone around the centre ray that holds them,
//! how far their mean lies from the centre where the colour bends, and the
//! samples the full path traces.

/// The samples of a pixel: the seed's 9, or n².
fn adaptive_sample_count() -> u32 {
    return select(SAMPLE_GRID * SAMPLE_GRID, 9u, SAMPLE_GRID == 0u);
}

/// Whether the pixel's centre is one of its samples, which the probe then
/// traced already: the seed's sample 4, an odd n's middle cell.
fn centre_is_a_sample() -> bool {
    return SAMPLE_GRID == 0u || (SAMPLE_GRID & 1u) == 1u;
}

/// The samples the full path traces: every one but the centre where that
/// is a sample. A multiple of four (8 for the seed's, n² − 1 for an odd n,
/// n² for an even one), so that a quad's four pixels share them evenly.
fn other_sample_count() -> u32 {
    return adaptive_sample_count() - u32(centre_is_a_sample());
}

/// Offset in pixels from the pixel's centre of the full path's sample
/// `other` (0 to `other_sample_count()` − 1): the pixel's samples in their
/// order, the centre passed over.
fn other_sample_offset(other: u32) -> vec2<f32> {
    if SAMPLE_GRID == 0u {
        return grid_sample_offset(other + u32(other >= 4u));
    }
    let n = max(SAMPLE_GRID, 1u);
    // An odd n's middle cell is sample (n² − 1) / 2.
    let after_centre = centre_is_a_sample() && other >= n * n / 2u;
    return even_grid_offset(other + u32(after_centre), n);
}

/// The cone's radius at the screen, in pixels, that holds every sample
/// ray: the seed's [`CONE_PIXELS`], or the n × n grid's outermost samples'
/// distance, √2 (1/2 − 1/2n), with the margin the seed's leaves.
fn sample_cone_pixels() -> f32 {
    let n = f32(max(SAMPLE_GRID, 1u));
    let reach = 1.4142135 * (0.5 - 0.5 / n);
    return select(reach + (CONE_PIXELS - 0.3 * 1.4142135), CONE_PIXELS, SAMPLE_GRID == 0u);
}

/// For a colour that changes quadratically, how far the samples' mean lies
/// from the centre, per unit of the Laplacian: half their mean squared
/// offset along x (the same along y). The seed's samples lie 0.3 px apart,
/// 0.06 on average, so 0.03; an n × n grid's (n² − 1) / (12 n²), so
/// (n² − 1) / (24 n²).
fn curvature_weight() -> f32 {
    let n = f32(max(SAMPLE_GRID, 1u));
    return select((n * n - 1.0) / (24.0 * n * n), 0.03, SAMPLE_GRID == 0u);
}
