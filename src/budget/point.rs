//! A point of the speed/accuracy trade that the frame budget chooses from:
//! how the pixel is sampled, `DEPTH` and `RENDER_SCALE`, and how it turns
//! into options and `--set` arguments.

use crate::config::{AntialiasingMode, Options};

/// How each pixel is sampled.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Samples {
    /// One sample at the pixel's centre (`ANTIALIASING_ENABLED = false`).
    One,
    /// The seed's nine where they can change the pixel (adaptive mode).
    Adaptive,
    /// The seed's nine in every pixel (grid mode).
    Grid,
    /// `SAMPLE_GRID = n`: n × n spread evenly over the pixel.
    Even(u32),
    /// `SAMPLE_GRID = n` in adaptive mode: the n × n where they can change
    /// the pixel.
    AdaptiveEven(u32),
}

impl Samples {
    /// Every kind of sampling the budget chooses from, cheapest first
    /// within each family.
    pub const CHOICES: [Samples; 9] = [
        Samples::One,
        Samples::Adaptive,
        Samples::Grid,
        Samples::Even(2),
        Samples::Even(4),
        Samples::Even(8),
        Samples::AdaptiveEven(2),
        Samples::AdaptiveEven(4),
        Samples::AdaptiveEven(8),
    ];

    /// Its name in the error table and the title: `1`, `adaptive`, `grid`,
    /// `even2`, `adaptive4`.
    pub fn name(self) -> String {
        match self {
            Samples::One => "1".to_string(),
            Samples::Adaptive => "adaptive".to_string(),
            Samples::Grid => "grid".to_string(),
            Samples::Even(n) => format!("even{n}"),
            Samples::AdaptiveEven(n) => format!("adaptive{n}"),
        }
    }

    /// The sampling of [`Samples::name`].
    pub fn from_name(name: &str) -> Option<Self> {
        let (_, finest) = crate::config::integer_range("SAMPLE_GRID");
        let grid = |prefix: &str, least: i64| {
            let n: u32 = name.strip_prefix(prefix)?.parse().ok()?;
            (least..=finest).contains(&i64::from(n)).then_some(n)
        };
        match name {
            "1" => Some(Samples::One),
            "adaptive" => Some(Samples::Adaptive),
            "grid" => Some(Samples::Grid),
            _ => grid("even", 1).map(Samples::Even).or_else(|| grid("adaptive", 2).map(Samples::AdaptiveEven)),
        }
    }

    /// Samples traced per pixel at most.
    pub fn per_pixel(self) -> u32 {
        match self {
            Samples::One => 1,
            Samples::Adaptive | Samples::Grid => 9,
            Samples::Even(n) | Samples::AdaptiveEven(n) => n * n,
        }
    }

    /// Whether it adapts: the samples only where they can change the pixel.
    pub fn adapts(self) -> bool {
        matches!(self, Samples::Adaptive | Samples::AdaptiveEven(_))
    }

    /// The sampling `options` ask for.
    pub fn of(options: &Options) -> Self {
        match (options.sample_grid, options.antialiasing_enabled, options.antialiasing_mode) {
            (0, false, _) => Samples::One,
            (0, true, AntialiasingMode::Grid) => Samples::Grid,
            (0, true, AntialiasingMode::Adaptive) => Samples::Adaptive,
            (n, _, AntialiasingMode::Adaptive) if n >= 2 => Samples::AdaptiveEven(n),
            (n, _, _) => Samples::Even(n),
        }
    }
}

/// The discrete part of a point: what the pipelines are built for.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Config {
    pub samples: Samples,
    pub depth: u32,
}

impl Config {
    /// `DEPTH`s the budget chooses from: each one up to 4, then the ones
    /// whose error still falls measurably (the sweep: little change after 6).
    pub const DEPTHS: [u32; 8] = [1, 2, 3, 4, 6, 8, 12, 16];

    /// Every configuration the budget chooses from.
    pub fn choices() -> Vec<Config> {
        Samples::CHOICES
            .iter()
            .flat_map(|&samples| Self::DEPTHS.iter().map(move |&depth| Config { samples, depth }))
            .collect()
    }

    pub fn describe(self) -> String {
        let samples = match self.samples {
            Samples::One => "1 spp".to_string(),
            Samples::Adaptive => "9 spp adaptive".to_string(),
            Samples::Grid => "9 spp grid".to_string(),
            Samples::Even(n) => format!("{} spp", n * n),
            Samples::AdaptiveEven(n) => format!("{} spp adaptive", n * n),
        };
        format!("{samples}, DEPTH {}", self.depth)
    }
}

/// A point of the trade: a configuration at a render scale.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Point {
    pub config: Config,
    /// `RENDER_SCALE`, from 0.25 to 2.
    pub scale: f64,
}

/// The `RENDER_SCALE` traced straight onto the target: every other scale
/// has a texture of its own and a filter onto the target (the renderer's
/// `frame_target`), which blur its picture and cost a step in time.
pub const UNSCALED: f64 = 1.0;

/// The range of `RENDER_SCALE`, as the option table declares it.
pub static SCALE_LIMITS: std::sync::LazyLock<(f64, f64)> =
    std::sync::LazyLock::new(|| crate::config::number_range("RENDER_SCALE"));

impl Point {
    /// The point `options` draw.
    pub fn of(options: &Options) -> Self {
        Self { config: Config { samples: Samples::of(options), depth: options.depth }, scale: options.render_scale }
    }

    /// `options` with this point's sampling, `DEPTH` and `RENDER_SCALE`.
    pub fn apply(&self, options: &Options) -> Options {
        let mut options = Options { depth: self.config.depth, render_scale: self.scale, ..*options };
        let (enabled, grid, mode) = match self.config.samples {
            Samples::One => (false, 0, options.antialiasing_mode),
            Samples::Adaptive => (true, 0, AntialiasingMode::Adaptive),
            Samples::Grid => (true, 0, AntialiasingMode::Grid),
            Samples::Even(n) => (options.antialiasing_enabled, n, AntialiasingMode::Grid),
            Samples::AdaptiveEven(n) => (options.antialiasing_enabled, n, AntialiasingMode::Adaptive),
        };
        options.antialiasing_enabled = enabled;
        options.sample_grid = grid;
        options.antialiasing_mode = mode;
        // Adaptive antialiasing at its default threshold, whose frames the
        // sweep measured as the grid's to the digits shown (docs/tradeoff.md).
        if self.config.samples.adapts() {
            options.antialiasing_threshold = Options::default().antialiasing_threshold;
        }
        options
    }

    /// The point as the `--set KEY=VALUE` arguments that make `spheres
    /// render` (or the window) draw it.
    pub fn set_arguments(&self) -> Vec<String> {
        let options = self.apply(&Options::default());
        let mut keys = vec!["ANTIALIASING_ENABLED", "SAMPLE_GRID", "DEPTH", "RENDER_SCALE", "ANTIALIASING_MODE"];
        if self.config.samples.adapts() {
            keys.push("ANTIALIASING_THRESHOLD");
        }
        keys.iter()
            .map(|key| {
                let value = options.value_text(key).expect("a key of the option table");
                format!("--set {key}={}", value.trim_matches('"'))
            })
            .collect()
    }

    pub fn describe(&self) -> String {
        format!("{} at scale {:.2}", self.config.describe(), self.scale)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_point_reads_back_from_the_options_it_makes() {
        for config in Config::choices() {
            let point = Point { config, scale: 0.5 };
            assert_eq!(Point::of(&point.apply(&Options::default())), point, "{}", point.describe());
        }
        assert_eq!(Point::of(&Options::default()).config, Config { samples: Samples::Grid, depth: 3 });
    }

    #[test]
    fn names_read_back_and_bad_ones_are_refused() {
        for samples in Samples::CHOICES {
            assert_eq!(Samples::from_name(&samples.name()), Some(samples));
        }
        assert_eq!(Samples::from_name("even0"), None);
        assert_eq!(Samples::from_name("even17"), None);
        assert_eq!(Samples::from_name("nine"), None);
    }

    #[test]
    fn set_arguments_name_every_key_of_the_point() {
        let point = Point { config: Config { samples: Samples::Adaptive, depth: 6 }, scale: 0.75 };
        assert_eq!(
            point.set_arguments(),
            [
                "--set ANTIALIASING_ENABLED=true",
                "--set SAMPLE_GRID=0",
                "--set DEPTH=6",
                "--set RENDER_SCALE=0.75",
                "--set ANTIALIASING_MODE=adaptive",
                "--set ANTIALIASING_THRESHOLD=6.0"
            ]
        );
    }
}
