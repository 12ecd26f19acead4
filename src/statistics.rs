//! The one median rule of the project: the benchmark, the pass choice and
//! the frame budget's controller all take a median of frame times by it.

/// The median of `sorted` values: the middle one, or the mean of the two in
/// the middle of an even count.
pub fn median(sorted: &[f64]) -> f64 {
    let middle = sorted.len() / 2;
    if sorted.len() % 2 == 1 {
        sorted[middle]
    } else {
        (sorted[middle - 1] + sorted[middle]) / 2.0
    }
}

/// The median of `values` in any order.
pub fn median_of(values: &[f64]) -> f64 {
    let mut sorted = values.to_vec();
    sorted.sort_by(f64::total_cmp);
    median(&sorted)
}
