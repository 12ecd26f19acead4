//! What frames cost on this adapter, measured by drawing them: a frame's
//! fixed cost (on a CPU adapter the submission and the wait take
//! milliseconds whatever the pixels), what a frame traced at a scale other
//! than 1 costs beyond that (its own texture and the filter onto the
//! target), and each configuration's cost per traced pixel.
//!
//! The controller measures it when it starts (`calibrating`) and the
//! caller keeps it (`kept_costs`), so that the points the controller has
//! not drawn are predicted from this adapter's frames, not from the error
//! table's times, which another adapter made.
//!
//! A configuration's cost per traced pixel is measured at the scales the
//! budget draws it at, and interpolated between them: an adaptive frame's
//! pixels cost less the more of them there are, since fewer of them lie on
//! edges (on an H100 at 4K the sixteen samples adaptive cost a third less
//! a pixel at scale 2 than at 1: docs/tradeoff.md).
//!
//! Its text: `#` lines, then `width,height,what,depth,scale,value` rows,
//! `what` being `fixed` or `scaled` (ms a frame) or a sampling as
//! [`Samples::name`] writes it (ms per traced megapixel at that depth and
//! scale).

use std::collections::BTreeMap;

use super::point::{Config, Samples, UNSCALED};

/// This adapter's costs, measured at one frame size.
#[derive(Debug, Clone, PartialEq)]
pub struct Calibration {
    /// The frame size they were measured at, before `RENDER_SCALE`.
    pub size: (u32, u32),
    /// What a frame costs whatever its pixels, ms.
    pub fixed_ms: f64,
    /// What a frame traced at a scale other than 1 costs beyond that and
    /// its pixels, ms, at [`Self::size`] (it filters the whole target).
    pub scaled_ms: f64,
    /// Each configuration measured: ms per traced megapixel at each scale
    /// measured, by scale.
    pub per_megapixel: BTreeMap<Config, Vec<(f64, f64)>>,
}

/// The columns of the text.
const HEADER: &str = "width,height,what,depth,scale,value";

/// Two scales closer than this are one measurement.
const SAME_SCALE: f64 = 0.005;

impl Calibration {
    /// The scaled frame's extra for frames of `size`: its filter runs over
    /// the target, so it grows with the target's pixels.
    pub fn scaled_ms_at(&self, size: (u32, u32)) -> f64 {
        self.scaled_ms * pixels(size) / pixels(self.size).max(1.0)
    }

    /// The same costs for frames of `size` (what a traced pixel costs
    /// holds; the scaled frame's extra grows with the target).
    pub fn at_size(&self, size: (u32, u32)) -> Calibration {
        Calibration { size, scaled_ms: self.scaled_ms_at(size), ..self.clone() }
    }

    /// What a frame of `size` traced at `scale` costs beyond its pixels:
    /// the fixed cost, and the filter's extra where the scale is not 1.
    pub fn overhead_ms(&self, scale: f64, size: (u32, u32)) -> f64 {
        self.fixed_ms + if scale == UNSCALED { 0.0 } else { self.scaled_ms_at(size) }
    }

    /// Records that a traced megapixel of `config` cost `cost_ms` at
    /// `scale`, replacing a measurement at the same scale.
    pub fn measure(&mut self, config: Config, scale: f64, cost_ms: f64) {
        let costs = self.per_megapixel.entry(config).or_default();
        costs.retain(|(measured, _)| (measured - scale).abs() >= SAME_SCALE);
        costs.push((scale, cost_ms));
        costs.sort_by(|a, b| a.0.total_cmp(&b.0));
    }

    /// The scales `config` was measured at (none where it was not).
    pub fn measured_scales(&self, config: Config) -> impl Iterator<Item = f64> + '_ {
        self.per_megapixel.get(&config).into_iter().flatten().map(|(scale, _)| *scale)
    }

    /// Ms per traced megapixel of `config` at `scale`: between the measured
    /// scales around it on a straight line in 1/scale, which is exact where
    /// a frame's cost is part area (scale²) and part edges (scale, as the
    /// pixels on an edge grow with the side); the nearest one's beyond
    /// them.
    pub fn per_megapixel_at(&self, config: Config, scale: f64) -> Option<f64> {
        let costs = self.per_megapixel.get(&config).filter(|costs| !costs.is_empty())?;
        let above = costs.iter().position(|(measured, _)| *measured >= scale);
        Some(match above {
            None => costs[costs.len() - 1].1,
            Some(0) => costs[0].1,
            Some(index) => {
                let ((low, low_cost), (high, high_cost)) = (costs[index - 1], costs[index]);
                low_cost + (high_cost - low_cost) * (1.0 / scale - 1.0 / low) / (1.0 / high - 1.0 / low)
            }
        })
    }

    /// What a frame of `config` at `scale` costs, for frames of `size`,
    /// where `config` was measured.
    pub fn frame_ms(&self, config: Config, scale: f64, size: (u32, u32)) -> Option<f64> {
        let per_pixel = self.per_megapixel_at(config, scale)? / 1.0e6;
        Some(self.overhead_ms(scale, size) + per_pixel * pixels(size) * scale * scale)
    }

    /// The rows of the text, without the header.
    fn rows(&self) -> Vec<String> {
        let (width, height) = self.size;
        let mut rows = vec![
            format!("{width},{height},fixed,,,{:.5}", self.fixed_ms),
            format!("{width},{height},scaled,,,{:.5}", self.scaled_ms),
        ];
        rows.extend(self.per_megapixel.iter().flat_map(|(config, costs)| {
            costs.iter().map(|(scale, cost)| {
                format!("{width},{height},{},{},{scale:.2},{cost:.5}", config.samples.name(), config.depth)
            })
        }));
        rows
    }

    /// `calibrations` as one text, after the `#` lines of `provenance`.
    pub fn write_all(calibrations: &[Calibration], provenance: &[String]) -> String {
        let mut text: String = provenance.iter().map(|line| format!("# {line}\n")).collect();
        text.push_str(HEADER);
        text.push('\n');
        for row in calibrations.iter().flat_map(Calibration::rows) {
            text.push_str(&row);
            text.push('\n');
        }
        text
    }

    /// Reads the calibrations of a text written by [`Self::write_all`]; the
    /// error names the line.
    pub fn parse_all(text: &str) -> Result<Vec<Calibration>, String> {
        let mut by_size: BTreeMap<(u32, u32), Calibration> = BTreeMap::new();
        let mut header_seen = false;
        for (index, line) in text.lines().enumerate() {
            let line = line.trim();
            if line.is_empty() || line.starts_with('#') {
                continue;
            }
            if !header_seen {
                if line != HEADER {
                    return Err(format!("line {}: expected the header {HEADER:?}, found {line:?}", index + 1));
                }
                header_seen = true;
                continue;
            }
            let bad = || format!("line {}: not a row of {HEADER}: {line:?}", index + 1);
            let fields: Vec<&str> = line.split(',').collect();
            let [width, height, what, depth, scale, value] = fields[..] else { return Err(bad()) };
            let size = (width.parse().map_err(|_| bad())?, height.parse().map_err(|_| bad())?);
            let value: f64 = value.parse().ok().filter(|v: &f64| v.is_finite() && *v >= 0.0).ok_or_else(bad)?;
            let calibration = by_size.entry(size).or_insert_with(|| Calibration {
                size,
                fixed_ms: 0.0,
                scaled_ms: 0.0,
                per_megapixel: BTreeMap::new(),
            });
            match what {
                "fixed" => calibration.fixed_ms = value,
                "scaled" => calibration.scaled_ms = value,
                samples => {
                    let samples = Samples::from_name(samples).ok_or_else(bad)?;
                    let depth = depth.parse().map_err(|_| bad())?;
                    let scale: f64 = scale.parse().ok().filter(|s: &f64| s.is_finite() && *s > 0.0).ok_or_else(bad)?;
                    calibration.measure(Config { samples, depth }, scale, value);
                }
            }
        }
        Ok(by_size.into_values().filter(|calibration| !calibration.per_megapixel.is_empty()).collect())
    }
}

/// The pixels of a frame of `size`.
pub fn pixels(size: (u32, u32)) -> f64 {
    f64::from(size.0) * f64::from(size.1)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn calibration() -> Calibration {
        let mut calibration =
            Calibration { size: (1000, 500), fixed_ms: 2.5, scaled_ms: 1.0, per_megapixel: BTreeMap::new() };
        calibration.measure(Config { samples: Samples::One, depth: 1 }, 1.0, 0.5);
        calibration.measure(Config { samples: Samples::AdaptiveEven(4), depth: 6 }, 1.0, 3.25);
        calibration.measure(Config { samples: Samples::AdaptiveEven(4), depth: 6 }, 2.0, 2.25);
        calibration
    }

    #[test]
    fn the_text_reads_back() {
        let mut other = calibration();
        other.size = (640, 360);
        let text = Calibration::write_all(&[calibration(), other.clone()], &["adapter: test".to_string()]);
        let read = Calibration::parse_all(&text).unwrap();
        assert_eq!(read, [other, calibration()]);
    }

    #[test]
    fn a_frame_costs_its_overheads_and_its_pixels() {
        let one = Config { samples: Samples::One, depth: 1 };
        let calibration = calibration();
        assert_eq!(calibration.frame_ms(one, 1.0, (1000, 500)), Some(2.5 + 0.25));
        // Scaled: the filter's extra, which grows with the target.
        assert_eq!(calibration.frame_ms(one, 2.0, (2000, 1000)), Some(2.5 + 4.0 + 4.0));
        assert_eq!(calibration.frame_ms(Config { samples: Samples::Grid, depth: 1 }, 1.0, (1000, 500)), None);
    }

    #[test]
    fn a_cost_per_pixel_is_interpolated_between_the_scales_measured() {
        let adaptive = Config { samples: Samples::AdaptiveEven(4), depth: 6 };
        let calibration = calibration();
        let at = |scale: f64| calibration.per_megapixel_at(adaptive, scale).unwrap();
        assert_eq!((at(0.5), at(1.0), at(2.0), at(3.0)), (3.25, 3.25, 2.25, 2.25));
        // 1.5 lies two thirds of the way from 1 to 2 in 1/scale.
        assert!((at(1.5) - (3.25 - 2.0 / 3.0)).abs() < 1e-12, "{}", at(1.5));
        let mut again = calibration.clone();
        again.measure(adaptive, 1.001, 3.0);
        assert_eq!(again.measured_scales(adaptive).collect::<Vec<_>>(), [1.001, 2.0], "the same scale, measured again");
    }

    #[test]
    fn broken_texts_are_refused_with_the_line() {
        assert!(Calibration::parse_all("width\n").unwrap_err().contains("line 1"));
        let bad = format!("{HEADER}\n1000,500,fixed,,,1\n1000,500,nine,3,1,1\n");
        assert!(Calibration::parse_all(&bad).unwrap_err().contains("line 3"));
        let negative = format!("{HEADER}\n1000,500,1,3,1,-1\n");
        assert!(Calibration::parse_all(&negative).unwrap_err().contains("line 2"));
        let no_scale = format!("{HEADER}\n1000,500,1,3,0,1\n");
        assert!(Calibration::parse_all(&no_scale).unwrap_err().contains("line 2"));
        // The text of a build that kept one cost a configuration.
        assert!(Calibration::parse_all("width,height,what,depth,value\n").unwrap_err().contains("line 1"));
    }
}
