//! A sweep's written results read back, so that its chart can be drawn
//! again without measuring (`spheres bench --sweep --out DIR --chart-only`):
//! the points from `results.csv` and the device from `results.md`'s first
//! line, both as [`super::sweep::write_outputs`] writes them.

use std::path::{Path, PathBuf};

use super::bench::MeasureError;
use super::chart::{ChartPoint, Marker};
use super::sweep::{self, CSV_FILE, DEVICE_END, DEVICE_PREFIX, TABLE_FILE};

/// Draws `dir/tradeoff.png` again from `dir/results.csv` and
/// `dir/results.md`; returns the chart's path.
pub fn redraw_chart(dir: &Path) -> Result<PathBuf, MeasureError> {
    let (csv_path, markdown_path) = (dir.join(CSV_FILE), dir.join(TABLE_FILE));
    let (csv, markdown) = (read(&csv_path)?, read(&markdown_path)?);
    let points = chart_points(&csv).map_err(|reason| unreadable(&csv_path, reason))?;
    let device = device(&markdown).ok_or_else(|| {
        unreadable(&markdown_path, format!("its first line does not begin with \"{DEVICE_PREFIX}NAME{DEVICE_END}\""))
    })?;
    sweep::draw_chart(dir, &points, device)
}

fn read(path: &Path) -> Result<String, MeasureError> {
    std::fs::read_to_string(path)
        .map_err(|error| unreadable(path, format!("{error} (a sweep writes it: spheres bench --sweep --out DIR)")))
}

fn unreadable(path: &Path, reason: String) -> MeasureError {
    MeasureError::Read { path: path.display().to_string(), reason }
}

/// The device's name in `results.md`'s first line.
fn device(markdown: &str) -> Option<&str> {
    let line = markdown.lines().next()?.strip_prefix(DEVICE_PREFIX)?;
    line.find(DEVICE_END).map(|end| &line[..end])
}

/// The rows of `results.csv` with a measured error, as the chart draws
/// them; rows without one (the sizes the error is not measured at) are left
/// out, as the sweep's own chart leaves them.
fn chart_points(csv: &str) -> Result<Vec<ChartPoint>, String> {
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().ok_or("it is empty")?.split(',').collect();
    let column =
        |name: &str| header.iter().position(|&column| column == name).ok_or(format!("it has no column \"{name}\""));
    let (name, median, flip, pareto) = (column("name")?, column("median_ms")?, column("flip_mean")?, column("pareto")?);
    let mut points = Vec::new();
    for (index, line) in lines.enumerate().filter(|(_, line)| !line.is_empty()) {
        let row = index + 2;
        let fields = split_fields(line);
        if fields.len() != header.len() {
            return Err(format!("row {row} has {} fields, the header {}", fields.len(), header.len()));
        }
        if fields[flip].is_empty() {
            continue;
        }
        let number = |column: usize| {
            fields[column].parse::<f64>().map_err(|_| format!("row {row}: \"{}\" is no number", fields[column]))
        };
        let marker = match fields[pareto] {
            "true" => Marker::Front,
            "false" => Marker::Other,
            other => return Err(format!("row {row}: pareto is \"{other}\", not true or false")),
        };
        points.push(ChartPoint {
            label: fields[name].to_string(),
            time_ms: number(median)?,
            error: number(flip)?,
            marker,
        });
    }
    Ok(points)
}

/// The comma-separated fields of one line, a field in double quotes taken
/// whole (the names hold commas; none holds a quote).
fn split_fields(line: &str) -> Vec<&str> {
    let mut fields = Vec::new();
    let mut rest = line;
    loop {
        let (field, after) = match rest.strip_prefix('"') {
            Some(quoted) => {
                let end = quoted.find('"').unwrap_or(quoted.len());
                (&quoted[..end], quoted[end..].strip_prefix('"').unwrap_or(""))
            }
            None => {
                let end = rest.find(',').unwrap_or(rest.len());
                (&rest[..end], &rest[end..])
            }
        };
        fields.push(field);
        match after.strip_prefix(',') {
            Some(next) => rest = next,
            None => return fields,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::measure::sweep::tests::row;

    const CSV: &str = "group,name,median_ms,flip_mean,pareto\n\
                       samples per pixel,\"1 spp, DEPTH 3\",6.9777,0.036515106,true\n\
                       resolution,\"1 spp, DEPTH 3, 1280x720\",30.5,,false\n\
                       depth,\"9 spp, DEPTH 8\",80.1,0.0048,false\n";

    #[test]
    fn the_points_are_the_rows_with_an_error() {
        let points = chart_points(CSV).unwrap();
        assert_eq!(
            points,
            vec![
                ChartPoint {
                    label: "1 spp, DEPTH 3".to_string(),
                    time_ms: 6.9777,
                    error: 0.036515106,
                    marker: Marker::Front
                },
                ChartPoint { label: "9 spp, DEPTH 8".to_string(), time_ms: 80.1, error: 0.0048, marker: Marker::Other },
            ]
        );
    }

    #[test]
    fn a_broken_row_is_named() {
        let short = "group,name,median_ms,flip_mean,pareto\ndepth,\"9 spp, DEPTH 8\",80.1\n";
        assert_eq!(chart_points(short).unwrap_err(), "row 2 has 3 fields, the header 5");
        let word = "group,name,median_ms,flip_mean,pareto\ndepth,\"9 spp\",fast,0.1,true\n";
        assert_eq!(chart_points(word).unwrap_err(), "row 2: \"fast\" is no number");
        assert_eq!(chart_points("group,name\n").unwrap_err(), "it has no column \"median_ms\"");
    }

    #[test]
    fn the_device_is_read_from_the_first_line() {
        let markdown = "Device: llvmpipe (LLVM 15.0.6, 256 bits) (Vulkan, llvmpipe Mesa 22.3.6 (LLVM 15.0.6)). \
                        Median of 8 frames after 5 warm-up\n\n| trade |";
        assert_eq!(
            device(markdown),
            Some("llvmpipe (LLVM 15.0.6, 256 bits) (Vulkan, llvmpipe Mesa 22.3.6 (LLVM 15.0.6))")
        );
        assert_eq!(device("| trade |"), None);
    }

    /// What the sweep writes, read back, is what it drew: the same points.
    #[test]
    fn the_written_results_read_back_as_their_chart() {
        let mut rows = vec![
            row("1 spp, DEPTH 3", 6.977_71, Some(0.036_515_106)),
            row("1 spp, DEPTH 3, 1280x720", 30.5, None),
            row("9 spp (seed grid), DEPTH 8", 80.123_456, Some(0.004_8)),
        ];
        rows[0].pareto = true;
        let written = sweep::chart_points(&rows);
        let read = chart_points(&sweep::csv_text(&rows)).unwrap();
        assert_eq!(read.len(), 2);
        for (read, written) in read.iter().zip(&written) {
            assert_eq!((&read.label, read.marker), (&written.label, written.marker));
            // The CSV holds the time to 4 decimals and the error as f32.
            assert!((read.time_ms - written.time_ms).abs() < 1e-4, "{read:?} against {written:?}");
            assert!((read.error - written.error).abs() < 1e-9, "{read:?} against {written:?}");
        }
        let markdown = sweep::markdown_table(&rows, "Some GPU (Vulkan, 1.2.3)", 12);
        assert_eq!(device(&markdown), Some("Some GPU (Vulkan, 1.2.3)"));
    }
}
