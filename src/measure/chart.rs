//! A chart of time per frame against error, the Pareto front marked: the
//! sweep's picture of the trade, and the frame budget's chosen points
//! against its error table's front, drawn from plain points.
//!
//! Drawn with plotters into a buffer, its text in DejaVu Sans (see
//! [`crate::font`]), and written as a PNG by the `image` crate the rest of
//! the product uses (plotters' own encoder would build a second, older one).

use std::path::Path;
use std::sync::OnceLock;

use plotters::prelude::*;

/// One configuration on the chart.
#[derive(Debug, Clone, PartialEq)]
pub struct ChartPoint {
    pub label: String,
    /// Median time per frame in milliseconds.
    pub time_ms: f64,
    /// FLIP mean against the converged reference.
    pub error: f64,
    pub marker: Marker,
}

/// How a point is drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Marker {
    /// On the Pareto front: red, joined by the front's line.
    Front,
    /// Off the front: blue.
    Other,
    /// Chosen by the frame budget: a larger green dot.
    Chosen,
}

/// Why the chart could not be drawn.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum ChartError {
    #[error("the chart has no font: {0}")]
    NoFont(String),
    #[error("the chart's font file is not a usable TrueType font")]
    BadFont,
    #[error("no configuration with a measured error to draw")]
    NothingToDraw,
    #[error("plotters failed: {0}")]
    Drawing(String),
    #[error("cannot write the chart: {0}")]
    Write(String),
}

/// The chart's size in pixels, and the margin around its drawing.
const CHART_SIZE: (u32, u32) = (1100, 700);
const CHART_MARGIN: u32 = 20;

impl<E: std::error::Error + Send + Sync> From<DrawingAreaErrorKind<E>> for ChartError {
    fn from(error: DrawingAreaErrorKind<E>) -> Self {
        ChartError::Drawing(error.to_string())
    }
}

/// Registers DejaVu Sans as plotters' "sans-serif", once.
fn register_font() -> Result<(), ChartError> {
    static REGISTERED: OnceLock<Result<(), ChartError>> = OnceLock::new();
    REGISTERED
        .get_or_init(|| {
            let bytes = crate::font::dejavu_sans().map_err(|error| ChartError::NoFont(error.to_string()))?;
            // plotters keeps fonts for the life of the process.
            let bytes: &'static [u8] = Box::leak(bytes.into_boxed_slice());
            plotters::style::register_font("sans-serif", FontStyle::Normal, bytes).map_err(|_| ChartError::BadFont)
        })
        .clone()
}

/// Draws `points` into `path`, log-log, under the caption `title`.
pub fn draw(path: &Path, points: &[ChartPoint], title: &str) -> Result<(), ChartError> {
    register_font()?;
    // A FLIP of 0 has no place on a log scale.
    let points: Vec<(&ChartPoint, f64, f64)> = points.iter().map(|p| (p, p.time_ms, p.error.max(1e-5))).collect();
    if points.is_empty() {
        return Err(ChartError::NothingToDraw);
    }
    let (width, height) = CHART_SIZE;
    let mut pixels = vec![0u8; width as usize * height as usize * 3];
    draw_into(&mut pixels, &points, title)?;
    let image = image::RgbImage::from_raw(width, height, pixels).expect("the buffer holds the chart's pixels");
    image.save(path).map_err(|error| ChartError::Write(error.to_string()))
}

/// Draws the chart into `pixels`, RGB rows of [`CHART_SIZE`].
fn draw_into(pixels: &mut [u8], points: &[(&ChartPoint, f64, f64)], title: &str) -> Result<(), ChartError> {
    let (min_time, max_time) = bounds(points.iter().map(|p| p.1));
    let (min_error, max_error) = bounds(points.iter().map(|p| p.2));
    let root = BitMapBackend::with_buffer(pixels, CHART_SIZE).into_drawing_area();
    root.fill(&WHITE)?;
    let mut chart = ChartBuilder::on(&root)
        .caption(title, ("sans-serif", 20))
        .margin(CHART_MARGIN)
        .x_label_area_size(50)
        .y_label_area_size(70)
        .build_cartesian_2d(
            // Room on the right for the labels of the slowest points, which
            // are written to the right of them.
            (min_time / 1.5..max_time * 3.0).log_scale(),
            (min_error / 1.5..max_error * 1.5).log_scale(),
        )?;
    chart
        .configure_mesh()
        .x_desc("median time per frame (ms)")
        .y_desc("FLIP mean against the converged reference")
        .label_style(("sans-serif", 14))
        .draw()?;

    let mut front: Vec<(f64, f64)> =
        points.iter().filter(|p| p.0.marker == Marker::Front).map(|p| (p.1, p.2)).collect();
    front.sort_by(|a, b| a.0.total_cmp(&b.0));
    chart
        .draw_series(LineSeries::new(front, ShapeStyle::from(&RED).stroke_width(2)))?
        .label("Pareto front")
        .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], RED.stroke_width(2)));
    let anchors: Vec<(i32, i32, i32)> = points
        .iter()
        .map(|(point, time, error)| {
            let (x, y) = chart.backend_coord(&(*time, *error));
            (x, y, LABEL_CHAR_WIDTH * point.label.chars().count() as i32)
        })
        .collect();
    for ((point, time, error), (label_x, label_y)) in
        points.iter().zip(place_labels(&anchors, (CHART_SIZE.0 - CHART_MARGIN) as i32))
    {
        let (colour, radius) = match point.marker {
            Marker::Front => (RED, 5),
            Marker::Other => (BLUE, 5),
            Marker::Chosen => (RGBColor(0, 150, 60), DOT_RADIUS),
        };
        // A label moved up is tied to its dot by a thin line.
        let leader = if label_y < LABEL_BESIDE {
            let towards = if label_x < 0 { -6 } else { 6 };
            vec![(0, 0), (towards, label_y + LABEL_LINE / 2)]
        } else {
            vec![]
        };
        let marker = EmptyElement::at((*time, *error))
            + Circle::new((0, 0), radius, colour.filled())
            + PathElement::new(leader, colour.mix(0.5).stroke_width(1))
            + Text::new(point.label.clone(), (label_x, label_y), ("sans-serif", 13).into_font().color(&BLACK));
        chart.draw_series(std::iter::once(marker))?;
    }
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperRight)
        .border_style(BLACK)
        .background_style(WHITE)
        .draw()?;
    root.present()?;
    Ok(())
}

/// A label's line height and (an upper bound of) its characters' width in
/// pixels, in the 13-pixel sans-serif the labels use.
const LABEL_LINE: i32 = 14;
const LABEL_CHAR_WIDTH: i32 = 7;
/// A label's top beside its dot, in pixels from the dot's centre.
const LABEL_BESIDE: i32 = -5;
/// The gap in pixels between a dot's centre and its label's near end.
const LABEL_GAP: i32 = 8;
/// The radius of the largest dot drawn (a chosen point's), which no label
/// may cover.
const DOT_RADIUS: i32 = 8;

/// Where each label goes, as its top left corner's offset in pixels from
/// its dot, for dots at pixel `(x, y)` with labels `width` pixels wide:
/// beside the dot, to its right, or to its left where the right would run
/// past `right_edge`; where that would cover a label placed before or
/// another dot, as many lines up as it takes to be free.
fn place_labels(anchors: &[(i32, i32, i32)], right_edge: i32) -> Vec<(i32, i32)> {
    let dots: Vec<(i32, i32, i32, i32)> =
        anchors.iter().map(|&(x, y, _)| (x - DOT_RADIUS, y - DOT_RADIUS, x + DOT_RADIUS, y + DOT_RADIUS)).collect();
    let mut placed: Vec<(i32, i32, i32, i32)> = Vec::new();
    anchors
        .iter()
        .enumerate()
        .map(|(index, &(x, y, width))| {
            let dx = if x + LABEL_GAP + width > right_edge { -LABEL_GAP - width } else { LABEL_GAP };
            let left = x + dx;
            let meets = |&(l, t, r, b): &(i32, i32, i32, i32), top: i32| {
                left < r && left + width > l && top < b && top + LABEL_LINE > t
            };
            let covers = |top: i32| {
                placed.iter().any(|other| meets(other, top))
                    || dots.iter().enumerate().any(|(dot, other)| dot != index && meets(other, top))
            };
            let mut offset = LABEL_BESIDE;
            while covers(y + offset) && offset > -20 * LABEL_LINE {
                offset -= LABEL_LINE;
            }
            placed.push((left, y + offset, left + width, y + offset + LABEL_LINE));
            (dx, offset)
        })
        .collect()
}

/// Which of `points` (time, error) no other point beats on both: none is
/// as fast or faster and as exact or more, and better in one.
pub fn pareto_flags(points: &[(f64, f64)]) -> Vec<bool> {
    points
        .iter()
        .enumerate()
        .map(|(index, &(time, error))| {
            !points.iter().enumerate().any(|(other, &(other_time, other_error))| {
                other != index
                    && other_time <= time
                    && other_error <= error
                    && (other_time < time || other_error < error)
            })
        })
        .collect()
}

fn bounds(values: impl Iterator<Item = f64>) -> (f64, f64) {
    values.fold((f64::INFINITY, f64::NEG_INFINITY), |(low, high), value| (low.min(value), high.max(value)))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Dots that crowd each other (the sweep's adaptive points sit at the
    /// grid's error a few pixels apart) get labels that cover none of the
    /// other labels and dots; a lone dot keeps its label beside it, to its
    /// left at the chart's right edge.
    #[test]
    fn crowded_labels_do_not_cover_each_other() {
        let anchors =
            [(400, 300, 210), (404, 301, 190), (430, 299, 250), (700, 302, 120), (100, 100, 80), (1000, 500, 200)];
        let right_edge = 1100;
        let offsets = place_labels(&anchors, right_edge);
        let boxes: Vec<(i32, i32, i32, i32)> = anchors
            .iter()
            .zip(&offsets)
            .map(|(&(x, y, width), (dx, dy))| (x + dx, y + dy, x + dx + width, y + dy + LABEL_LINE))
            .collect();
        for (i, a) in boxes.iter().enumerate() {
            assert!(a.0 >= 0 && a.2 <= right_edge, "label {i} {a:?} leaves the chart");
            for b in &boxes[i + 1..] {
                let overlap = a.0 < b.2 && a.2 > b.0 && a.1 < b.3 && a.3 > b.1;
                assert!(!overlap, "{a:?} and {b:?} overlap (offsets {offsets:?})");
            }
            for (j, &(x, y, _)) in anchors.iter().enumerate().filter(|(j, _)| *j != i) {
                let covered =
                    a.0 < x + DOT_RADIUS && a.2 > x - DOT_RADIUS && a.1 < y + DOT_RADIUS && a.3 > y - DOT_RADIUS;
                assert!(!covered, "label {i} {a:?} covers dot {j} (offsets {offsets:?})");
            }
        }
        let beside = (LABEL_GAP, LABEL_BESIDE);
        assert_eq!((offsets[3], offsets[4]), (beside, beside), "the lone dots' labels stay beside");
        assert_eq!(offsets[5], (-LABEL_GAP - 200, LABEL_BESIDE), "a label at the right edge goes to the left");
        assert!(offsets[..3].iter().filter(|&&(_, dy)| dy < LABEL_BESIDE).count() >= 2, "{offsets:?}");
    }
}
