//! The error side of the trade: how far each point's frame lies from the
//! converged picture, measured once and shipped as `error_table.csv`.
//!
//! The errors are FLIP means against the f64 reference (many samples per
//! pixel, `DEPTH` 16) averaged over several instants, measured by `spheres
//! bench --error-table FILE` at the size its header names. They are shipped
//! rather than measured on first use because they belong to the shader's
//! arithmetic, not to the adapter (the GPU frames differ from lavapipe's by
//! a few 8-bit levels in a few pixels, `tests/suite/gpu_frames.rs`), and
//! measuring them takes minutes on a CPU adapter. The table's times are
//! that run's and only seed the relative cost of configurations the
//! controller has not drawn yet; the controller measures its own.
//!
//! The CSV: `#` lines say how it was made; then a header and one row per
//! point, `samples,depth,scale,flip_mean,median_ms,flip_t1,flip_t3.9,flip_t7.3`
//! ([`HEADER`]: the mean error, the time, and the error at each of
//! [`INSTANTS`], which lets a test measure one row again against a single
//! reference), `samples` as [`Samples::name`] writes it.

use std::collections::BTreeMap;
use std::sync::OnceLock;

use super::point::{Config, Samples, UNSCALED};

/// The shipped table, measured by the command in its header.
pub const SHIPPED_TABLE: &str = include_str!("error_table.csv");

/// The instants the errors are averaged over: the golden frames' (the
/// spheres low and high, near and far from the camera).
pub const INSTANTS: [f64; 3] = [1.0, 3.9, 7.3];

/// The CSV's header line (a unit test holds it to [`INSTANTS`]).
pub const HEADER: &str = "samples,depth,scale,flip_mean,median_ms,flip_t1,flip_t3.9,flip_t7.3";

/// Errors and times of points, by configuration and scale.
#[derive(Debug, Clone)]
pub struct ErrorTable {
    /// The `#` lines of the file, without the `#`.
    pub provenance: Vec<String>,
    /// The frame size the errors were measured at.
    pub size: (u32, u32),
    /// Per configuration, its rows by rising scale.
    rows: BTreeMap<Config, Vec<TableRow>>,
}

/// One row of the table.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TableRow {
    pub config: Config,
    pub scale: f64,
    pub flip_mean: f64,
    pub median_ms: f64,
    /// The error at each of [`INSTANTS`], whose mean `flip_mean` is.
    pub flip_at_instants: [f64; 3],
}

impl ErrorTable {
    /// The table shipped with this build.
    pub fn shipped() -> &'static ErrorTable {
        static TABLE: OnceLock<ErrorTable> = OnceLock::new();
        TABLE.get_or_init(|| ErrorTable::parse(SHIPPED_TABLE).expect("the shipped error table parses (a unit test)"))
    }

    /// Reads a table in the format above; the error names the line.
    pub fn parse(text: &str) -> Result<Self, String> {
        let mut provenance = Vec::new();
        let mut size = None;
        let mut rows: BTreeMap<Config, Vec<TableRow>> = BTreeMap::new();
        let mut header_seen = false;
        for (index, line) in text.lines().enumerate() {
            let line_number = index + 1;
            if let Some(comment) = line.strip_prefix('#') {
                let comment = comment.trim();
                if let Some(value) = comment.strip_prefix("size:") {
                    size = parse_size(value.trim());
                }
                provenance.push(comment.to_string());
                continue;
            }
            if line.trim().is_empty() {
                continue;
            }
            if !header_seen {
                if line.trim() != HEADER {
                    return Err(format!("line {line_number}: expected the header {HEADER:?}, found {line:?}"));
                }
                header_seen = true;
                continue;
            }
            let row = parse_row(line).ok_or_else(|| format!("line {line_number}: not a row of {HEADER}: {line:?}"))?;
            rows.entry(row.config).or_default().push(row);
        }
        let size = size.ok_or("no `# size: WxH` line")?;
        if rows.is_empty() {
            return Err("no rows".to_string());
        }
        for points in rows.values_mut() {
            points.sort_by(|a, b| a.scale.total_cmp(&b.scale));
        }
        Ok(Self { provenance, size, rows })
    }

    /// The configurations the table holds.
    pub fn configs(&self) -> impl Iterator<Item = Config> + '_ {
        self.rows.keys().copied()
    }

    /// The scales measured for `config`, rising.
    pub fn scales(&self, config: Config) -> impl Iterator<Item = f64> + '_ {
        self.rows.get(&config).into_iter().flatten().map(|row| row.scale)
    }

    /// Every row, by configuration and rising scale.
    pub fn rows(&self) -> impl Iterator<Item = TableRow> + '_ {
        self.rows.values().flatten().copied()
    }

    /// The row of `config` at exactly `scale`, if measured.
    pub fn row(&self, config: Config, scale: f64) -> Option<TableRow> {
        self.rows.get(&config)?.iter().find(|row| row.scale == scale).copied()
    }

    /// The FLIP mean of `config` at `scale`: the measured one at a measured
    /// scale, else interpolated between the two measured on either side
    /// (held flat beyond the ends), except next to scale 1. Only 1 is drawn
    /// without a filter; every other scale's frame is filtered onto the
    /// target (stretched below 1, supersampled above) and blurred as its
    /// neighbour on its own side is, so between 1 and its neighbour the
    /// neighbour's error holds. On either side the error moves smoothly
    /// with the scale (interpolated errors against measured ones: docs/speed.md, "Figures behind the code"),
    /// and a step between two
    /// measured scales would make the controller's choice between two
    /// configurations hinge on a scale crossing it. `None` for a
    /// configuration the table lacks.
    pub fn error(&self, config: Config, scale: f64) -> Option<f64> {
        let points = self.rows.get(&config)?;
        Some(interpolated(points.iter().map(|row| (row.scale, row.flip_mean)), scale))
    }

    /// The table's time of `config` per traced pixel against the cheapest
    /// configuration's, or 1 where it is missing. The time per traced pixel
    /// is the slope of a straight line fitted through the configuration's
    /// times against the square of the scale: it leaves out a frame's fixed
    /// cost, and it rests on every scale measured, not on one short timing.
    pub fn relative_cost(&self, config: Config) -> f64 {
        let cheapest = self.rows.values().filter_map(|points| per_pixel_cost(points)).fold(f64::INFINITY, f64::min);
        match self.rows.get(&config).and_then(|points| per_pixel_cost(points)) {
            Some(cost) if cheapest.is_finite() => cost / cheapest,
            _ => 1.0,
        }
    }
}

/// The least-squares slope of a configuration's times against the square
/// of its scale; `None` for fewer than two scales or a slope that is not
/// positive.
fn per_pixel_cost(points: &[TableRow]) -> Option<f64> {
    let n = points.len() as f64;
    let squares = |row: &TableRow| row.scale * row.scale;
    let (mean_x, mean_y) = points.iter().fold((0.0, 0.0), |(x, y), row| (x + squares(row) / n, y + row.median_ms / n));
    let (covariance, variance) = points.iter().fold((0.0, 0.0), |(c, v), row| {
        let dx = squares(row) - mean_x;
        (c + dx * (row.median_ms - mean_y), v + dx * dx)
    });
    (variance > 0.0).then(|| covariance / variance).filter(|slope| *slope > 0.0)
}

/// At `x`: the value of the point there, else the straight line between
/// the points on either side of it, or the value of the nearest end
/// (`points` by rising x); next to a point at [`UNSCALED`] the other
/// point's value.
fn interpolated(points: impl Iterator<Item = (f64, f64)>, x: f64) -> f64 {
    let points: Vec<(f64, f64)> = points.collect();
    let below = points.iter().rev().find(|point| point.0 <= x);
    let above = points.iter().find(|point| point.0 >= x);
    match (below, above) {
        (Some(below), _) if below.0 == x => below.1,
        (Some(below), Some(above)) if below.0 == UNSCALED => above.1,
        (Some(below), Some(above)) if above.0 == UNSCALED => below.1,
        (Some(below), Some(above)) => below.1 + (above.1 - below.1) * (x - below.0) / (above.0 - below.0),
        (Some(end), None) | (None, Some(end)) => end.1,
        (None, None) => unreachable!("a configuration has at least one row"),
    }
}

fn parse_size(text: &str) -> Option<(u32, u32)> {
    let (width, height) = text.split_once('x')?;
    Some((width.trim().parse().ok()?, height.trim().parse().ok()?))
}

fn parse_row(line: &str) -> Option<TableRow> {
    let fields: Vec<&str> = line.split(',').map(str::trim).collect();
    let [samples, depth, scale, flip_mean, median_ms, at_1, at_2, at_3] = fields[..] else { return None };
    let (lowest, deepest) = crate::config::integer_range("DEPTH");
    let depth = depth.parse().ok().filter(|d| (lowest..=deepest).contains(&i64::from(*d)))?;
    let config = Config { samples: Samples::from_name(samples)?, depth };
    let number = |text: &str| text.parse::<f64>().ok().filter(|value| value.is_finite() && *value >= 0.0);
    Some(TableRow {
        config,
        scale: number(scale).filter(|scale| *scale > 0.0)?,
        flip_mean: number(flip_mean)?,
        median_ms: number(median_ms)?,
        flip_at_instants: [number(at_1)?, number(at_2)?, number(at_3)?],
    })
}

/// One row as the CSV writes it.
pub fn csv_row(row: &TableRow) -> String {
    let [at_1, at_2, at_3] = row.flip_at_instants;
    format!(
        "{},{},{},{:.6},{:.3},{at_1:.6},{at_2:.6},{at_3:.6}",
        row.config.samples.name(),
        row.config.depth,
        row.scale,
        row.flip_mean,
        row.median_ms
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    fn small() -> String {
        let rows = "1,3,0.5,0.20,1.0\n1,3,0.95,0.12,3.61\n1,3,1,0.10,4.0\n1,3,2,0.05,16.0\ngrid,3,0.5,0.08,6.0\ngrid,3,1,0.04,21.0\n";
        let rows: String = rows.lines().map(|row| format!("{row},0,0,0\n")).collect();
        format!("# made by hand for the tests\n# size: 320x180\n{HEADER}\n{rows}")
    }

    #[test]
    fn the_shipped_table_parses_and_covers_every_choice() {
        let table = ErrorTable::shipped();
        for config in Config::choices() {
            assert!(table.error(config, 1.0).is_some(), "{} missing from the shipped table", config.describe());
        }
        assert!(table.provenance.iter().any(|line| line.contains("spheres bench --error-table")));
    }

    #[test]
    fn errors_between_measured_scales_are_interpolated_except_next_to_1_and_hold_at_the_ends() {
        let table = ErrorTable::parse(&small()).unwrap();
        let one = Config { samples: Samples::One, depth: 3 };
        assert_eq!(table.size, (320, 180));
        assert_eq!(table.error(one, 1.0), Some(0.10));
        assert_eq!(table.error(one, 0.5), Some(0.20));
        let between = table.error(one, 0.725).unwrap();
        assert!((between - 0.16).abs() < 1e-12, "{between}: halfway between 0.5 (0.20) and 0.95 (0.12)");
        assert_eq!(table.error(one, 0.97), Some(0.12), "between 0.95 and 1: filtered as 0.95 is");
        assert_eq!(table.error(one, 1.5), Some(0.05), "between 1 and 2: filtered as 2 is");
        assert_eq!(table.error(one, 0.25), Some(0.20), "below the smallest scale: held");
        assert_eq!(table.error(one, 3.0), Some(0.05));
        assert_eq!(table.error(Config { samples: Samples::Grid, depth: 8 }, 1.0), None);
        let grid = Config { samples: Samples::Grid, depth: 3 };
        assert_eq!(table.relative_cost(one), 1.0, "the cheapest");
        assert!(
            (table.relative_cost(grid) - 5.0).abs() < 1e-12,
            "20 ms per unit of scale² against 4, the fixed 1 ms left out"
        );
    }

    #[test]
    fn the_header_names_every_instant() {
        let names: Vec<String> = INSTANTS.iter().map(|time| format!("flip_t{time}")).collect();
        assert!(HEADER.ends_with(&format!(",{}", names.join(","))), "{HEADER}");
    }

    #[test]
    fn broken_tables_are_refused_with_the_line() {
        let no_header = "# size: 4x4\n1,3,1,0.1,1,0.1,0.1,0.1\n";
        assert!(ErrorTable::parse(no_header).unwrap_err().contains("line 2"));
        let bad_row = format!("# size: 4x4\n{HEADER}\n1,99,1,0.1,1,0.1,0.1,0.1\n");
        assert!(ErrorTable::parse(&bad_row).unwrap_err().contains("line 3"));
        let short_row = format!("# size: 4x4\n{HEADER}\n1,3,1,0.1,1\n");
        assert!(ErrorTable::parse(&short_row).unwrap_err().contains("line 3"));
        assert!(ErrorTable::parse(&format!("{HEADER}\n1,3,1,0.1,1,0.1,0.1,0.1\n")).unwrap_err().contains("size"));
    }
}
