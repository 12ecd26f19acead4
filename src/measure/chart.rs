//! A chart of time per frame against error, the Pareto front marked: the
//! sweep's picture of the trade, drawn from plain points.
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
    /// On the Pareto front: drawn red and joined by the front's line.
    pub on_front: bool,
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

/// The chart's size in pixels.
const CHART_SIZE: (u32, u32) = (1100, 700);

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
        .margin(20)
        .x_label_area_size(50)
        .y_label_area_size(70)
        .build_cartesian_2d(
            (min_time / 1.5..max_time * 1.5).log_scale(),
            (min_error / 1.5..max_error * 1.5).log_scale(),
        )?;
    chart
        .configure_mesh()
        .x_desc("median time per frame (ms)")
        .y_desc("FLIP mean against the converged reference")
        .label_style(("sans-serif", 14))
        .draw()?;

    let mut front: Vec<(f64, f64)> = points.iter().filter(|p| p.0.on_front).map(|p| (p.1, p.2)).collect();
    front.sort_by(|a, b| a.0.total_cmp(&b.0));
    chart
        .draw_series(LineSeries::new(front, ShapeStyle::from(&RED).stroke_width(2)))?
        .label("Pareto front")
        .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], RED.stroke_width(2)));
    for (index, (point, time, error)) in points.iter().enumerate() {
        let colour = if point.on_front { RED } else { BLUE };
        // A dot with its label beside it, offset in pixels; labels of points
        // that nearly coincide (the same error at close times) are stacked
        // upwards instead of printed over each other.
        let crowd = points[..index].iter().filter(|(_, t, e)| near(*t, *time, 0.5) && near(*e, *error, 0.03)).count();
        let label_y = -5 - 14 * crowd as i32;
        let marker = EmptyElement::at((*time, *error))
            + Circle::new((0, 0), 5, colour.filled())
            + Text::new(point.label.clone(), (8, label_y), ("sans-serif", 13).into_font().color(&BLACK));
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

/// Whether two positive values lie within `ratio` of each other on a log scale.
fn near(a: f64, b: f64, ratio: f64) -> bool {
    (a.ln() - b.ln()).abs() < ratio
}

fn bounds(values: impl Iterator<Item = f64>) -> (f64, f64) {
    values.fold((f64::INFINITY, f64::NEG_INFINITY), |(low, high), value| (low.min(value), high.max(value)))
}
