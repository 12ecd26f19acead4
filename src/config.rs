//! The renderer's options and the TOML config file that sets them.
//!
//! The keys are the original shader's option names (`ANTIALIASING_ENABLED`,
//! `DEPTH`, …) with the original's values as defaults. Options arrive in
//! layers: the defaults, then a config file, then any number of
//! `--set KEY=VALUE` overrides. Every value is checked against the range in
//! [`OPTION_SPECS`] when it is read, and the field of view once more when all
//! layers are in, so a bad value is refused with a message that names the
//! file, line, key, value and the allowed range.

use std::collections::HashMap;
use std::fmt;
use std::path::Path;

/// The file read from the working directory when no `--config` is given.
pub const DEFAULT_CONFIG_FILE: &str = "spheres.toml";

/// What kind of value a key takes, with its allowed range.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ValueKind {
    Boolean,
    /// A whole number in `min..=max`.
    Integer {
        min: i64,
        max: i64,
    },
    /// A number (integer or float) in `min..=max`.
    Number {
        min: f64,
        max: f64,
    },
    /// One of a few strings.
    Choice(&'static [&'static str]),
}

/// One option: its key, kind, default and the line of help the example
/// config, `--help` and the README show for it.
#[derive(Debug, Clone, Copy)]
pub struct OptionSpec {
    pub key: &'static str,
    pub kind: ValueKind,
    /// The original shader's value, as TOML source text.
    pub default: &'static str,
    pub help: &'static str,
}

/// Every option: the original shader's top block, then the port's own.
pub const OPTION_SPECS: [OptionSpec; 12] = [
    OptionSpec {
        key: "ANTIALIASING_ENABLED",
        kind: ValueKind::Boolean,
        default: "true",
        help: "9 samples per pixel on a 3×3 grid 0.3 px apart instead of 1",
    },
    OptionSpec {
        key: "DEPTH",
        kind: ValueKind::Integer { min: 1, max: 16 },
        default: "3",
        help: "Rays per sample: the primary ray plus up to DEPTH − 1 reflections",
    },
    OptionSpec {
        key: "START_FOV",
        kind: ValueKind::Number { min: 1.0, max: 179.0 },
        default: "90.0",
        help: "Field of view in degrees, centre of its oscillation",
    },
    OptionSpec {
        key: "VARIANCE_FOV",
        kind: ValueKind::Number { min: 0.0, max: 89.0 },
        default: "20.0",
        help: "Amplitude of the field-of-view oscillation in degrees; START_FOV ± VARIANCE_FOV must stay within 1 to 179",
    },
    OptionSpec {
        key: "CAMERA_HEIGHT",
        kind: ValueKind::Number { min: 0.05, max: 4.95 },
        default: "2.0",
        help: "Camera height; the floor is at 0 and the ceiling at 5",
    },
    OptionSpec {
        key: "RADIUS_OF_CAMERA_ORBIT",
        kind: ValueKind::Number { min: 0.0, max: 5.0 },
        default: "5.0",
        help: "Radius of the camera's orbit around the room's y axis; the side walls are at x = ±5",
    },
    OptionSpec {
        key: "JUMP_HEIGHT",
        kind: ValueKind::Number { min: 0.0, max: 3.0 },
        default: "2.0",
        help: "Bounce amplitude of the four spheres; above 3 the big sphere would rise into the ceiling",
    },
    OptionSpec {
        key: "WALL_RADIUS",
        kind: ValueKind::Number { min: 100.0, max: 1e8 },
        default: "9000.0",
        help: "Radius of the six spheres that form the room; their surfaces stay where the seed puts them at any radius",
    },
    OptionSpec {
        key: "SAMPLE_GRID",
        kind: ValueKind::Integer { min: 0, max: 16 },
        default: "0",
        help: "Samples per pixel: 0 keeps the seed's (1, or 9 with ANTIALIASING_ENABLED); n from 1 to 16 takes n × n spread evenly over the pixel",
    },
    OptionSpec {
        key: "INTERSECTION",
        kind: ValueKind::Choice(&["robust", "textbook"]),
        default: "\"robust\"",
        help: "Ray-sphere intersection: \"robust\" stays exact in f32 at any WALL_RADIUS, \"textbook\" is the original's quadratic",
    },
    OptionSpec {
        key: "MOUSE_MODE",
        kind: ValueKind::Choice(&["continue", "original"]),
        default: "\"continue\"",
        help: "Window: \"continue\" starts a new drag where the last left the camera, \"original\" jumps to the cursor as the original page does",
    },
    OptionSpec {
        key: "PASS",
        kind: ValueKind::Choice(&["fragment", "compute"]),
        default: "\"fragment\"",
        help: "How frames are traced: \"fragment\" is the product's full-screen fragment pass, \"compute\" the same shader functions from a compute entry point, then copied to the target (faster on some GPUs, slower on lavapipe)",
    },
];

/// How the shader intersects rays with spheres.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Intersection {
    /// Relative to the surface point facing the room, with the stable root.
    Robust,
    /// The original's quadratic with the full centre.
    Textbook,
}

impl Intersection {
    pub fn name(self) -> &'static str {
        match self {
            Intersection::Robust => "robust",
            Intersection::Textbook => "textbook",
        }
    }
}

/// Which entry point of the shader traces the frame. Both run the same
/// functions and draw the same pixels.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TracePass {
    /// The full-screen fragment pass the product is defined by.
    Fragment,
    /// `cs_main` into a storage texture, then one copy pass to the target.
    Compute,
}

impl TracePass {
    pub fn name(self) -> &'static str {
        match self {
            TracePass::Fragment => "fragment",
            TracePass::Compute => "compute",
        }
    }
}

/// Smallest and largest field of view the oscillation may reach, in degrees.
/// At 0° the projection plane moves to infinity, at 180° onto the camera.
pub const FOV_LIMITS: (f64, f64) = (1.0, 179.0);

/// The options the renderer is built with.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Options {
    pub antialiasing_enabled: bool,
    pub depth: u32,
    pub start_fov: f64,
    pub variance_fov: f64,
    pub camera_height: f64,
    pub radius_of_camera_orbit: f64,
    pub jump_height: f64,
    pub wall_radius: f64,
    /// 0: the seed's samples; n ≥ 1: an n × n grid over the pixel.
    pub sample_grid: u32,
    pub intersection: Intersection,
    /// How a new drag in the window steers (host only, not a pipeline constant).
    pub mouse_mode: crate::mouse::MouseMode,
    /// Which entry point traces (host only, not a pipeline constant).
    pub pass: TracePass,
    /// Not a config key: makes shadow rays test the room spheres too, which
    /// cannot change the frame; the tests use it to prove exactly that.
    pub shadow_rays_test_walls: bool,
}

impl Default for Options {
    /// The original shader's values.
    fn default() -> Self {
        Self {
            antialiasing_enabled: true,
            depth: 3,
            start_fov: 90.0,
            variance_fov: 20.0,
            camera_height: 2.0,
            radius_of_camera_orbit: 5.0,
            jump_height: 2.0,
            wall_radius: 9000.0,
            sample_grid: 0,
            intersection: Intersection::Robust,
            mouse_mode: crate::mouse::MouseMode::Continue,
            pass: TracePass::Fragment,
            shadow_rays_test_walls: false,
        }
    }
}

/// A typed value, already checked against its key's kind and range.
#[derive(Debug, Clone, Copy, PartialEq)]
enum CheckedValue {
    Boolean(bool),
    Integer(i64),
    Number(f64),
    Choice(&'static str),
}

impl Options {
    /// The options as WGSL pipeline constants (`override` names and values).
    pub fn pipeline_constants(&self) -> Vec<(&'static str, f64)> {
        vec![
            ("ANTIALIASING_ENABLED", if self.antialiasing_enabled { 1.0 } else { 0.0 }),
            ("DEPTH", f64::from(self.depth)),
            ("START_FOV", self.start_fov),
            ("VARIANCE_FOV", self.variance_fov),
            ("CAMERA_HEIGHT", self.camera_height),
            ("RADIUS_OF_CAMERA_ORBIT", self.radius_of_camera_orbit),
            ("JUMP_HEIGHT", self.jump_height),
            ("WALL_RADIUS", self.wall_radius),
            ("SAMPLE_GRID", f64::from(self.sample_grid)),
            ("ROBUST_INTERSECTION", if self.intersection == Intersection::Robust { 1.0 } else { 0.0 }),
            ("SHADOW_RAYS_TEST_WALLS", if self.shadow_rays_test_walls { 1.0 } else { 0.0 }),
        ]
    }

    /// Every option as `KEY = value` pairs, in [`OPTION_SPECS`] order: for
    /// messages, the window title and PNG metadata.
    pub fn key_values(&self) -> Vec<(&'static str, String)> {
        vec![
            ("ANTIALIASING_ENABLED", self.antialiasing_enabled.to_string()),
            ("DEPTH", self.depth.to_string()),
            ("START_FOV", format_number(self.start_fov)),
            ("VARIANCE_FOV", format_number(self.variance_fov)),
            ("CAMERA_HEIGHT", format_number(self.camera_height)),
            ("RADIUS_OF_CAMERA_ORBIT", format_number(self.radius_of_camera_orbit)),
            ("JUMP_HEIGHT", format_number(self.jump_height)),
            ("WALL_RADIUS", format_number(self.wall_radius)),
            ("SAMPLE_GRID", self.sample_grid.to_string()),
            ("INTERSECTION", format!("\"{}\"", self.intersection.name())),
            ("MOUSE_MODE", format!("\"{}\"", self.mouse_mode.name())),
            ("PASS", format!("\"{}\"", self.pass.name())),
        ]
    }

    fn store(&mut self, key: &str, value: CheckedValue) {
        match (key, value) {
            ("ANTIALIASING_ENABLED", CheckedValue::Boolean(v)) => self.antialiasing_enabled = v,
            // The range check has already bounded the integer to 1..=16.
            ("DEPTH", CheckedValue::Integer(v)) => self.depth = v as u32,
            ("START_FOV", CheckedValue::Number(v)) => self.start_fov = v,
            ("VARIANCE_FOV", CheckedValue::Number(v)) => self.variance_fov = v,
            ("CAMERA_HEIGHT", CheckedValue::Number(v)) => self.camera_height = v,
            ("RADIUS_OF_CAMERA_ORBIT", CheckedValue::Number(v)) => self.radius_of_camera_orbit = v,
            ("JUMP_HEIGHT", CheckedValue::Number(v)) => self.jump_height = v,
            ("WALL_RADIUS", CheckedValue::Number(v)) => self.wall_radius = v,
            // The range check has already bounded the integer to 0..=16.
            ("SAMPLE_GRID", CheckedValue::Integer(v)) => self.sample_grid = v as u32,
            ("INTERSECTION", CheckedValue::Choice("robust")) => self.intersection = Intersection::Robust,
            ("INTERSECTION", CheckedValue::Choice(_)) => self.intersection = Intersection::Textbook,
            ("MOUSE_MODE", CheckedValue::Choice("continue")) => self.mouse_mode = crate::mouse::MouseMode::Continue,
            ("MOUSE_MODE", CheckedValue::Choice(_)) => self.mouse_mode = crate::mouse::MouseMode::Original,
            ("PASS", CheckedValue::Choice("fragment")) => self.pass = TracePass::Fragment,
            ("PASS", CheckedValue::Choice(_)) => self.pass = TracePass::Compute,
            _ => unreachable!("OPTION_SPECS and Options::store disagree about {key}"),
        }
    }
}

/// Shortest text that reads back as the same f64, always with a decimal point
/// so that it is a TOML float.
fn format_number(value: f64) -> String {
    let text = format!("{value}");
    if text.contains(['.', 'e', 'E', 'i', 'N']) {
        text
    } else {
        format!("{text}.0")
    }
}

/// Where a value came from, for messages.
#[derive(Debug, Clone, PartialEq)]
pub enum Origin {
    Default,
    /// A config file, with the 1-based line of the key.
    File {
        path: String,
        line: usize,
    },
    /// A `--set KEY=VALUE` argument, quoted as given.
    Override(String),
}

impl fmt::Display for Origin {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Origin::Default => write!(f, "default"),
            Origin::File { path, line } => write!(f, "{path} line {line}"),
            Origin::Override(argument) => write!(f, "--set {argument}"),
        }
    }
}

/// A refused config: where, which key (when one is to blame) and why.
#[derive(Debug, Clone, PartialEq)]
pub struct ConfigError {
    /// `FILE:LINE:COLUMN`, `--set KEY=VALUE` or the file name alone.
    pub location: String,
    pub key: Option<String>,
    pub message: String,
}

impl fmt::Display for ConfigError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}: {}", self.location, self.message)
    }
}

impl std::error::Error for ConfigError {}

/// Options being assembled from layers, remembering where each value came
/// from so that a conflict between two keys can point at both.
#[derive(Debug, Clone)]
pub struct ConfigBuilder {
    options: Options,
    origins: HashMap<&'static str, Origin>,
}

impl Default for ConfigBuilder {
    fn default() -> Self {
        Self::new()
    }
}

impl ConfigBuilder {
    /// Starts from the original shader's defaults.
    pub fn new() -> Self {
        Self { options: Options::default(), origins: HashMap::new() }
    }

    /// Reads a config file; a file that does not exist is an error.
    pub fn apply_file(&mut self, path: &Path) -> Result<(), ConfigError> {
        let shown = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|error| ConfigError {
            location: shown.clone(),
            key: None,
            message: format!("cannot read the config file: {error}"),
        })?;
        self.apply_toml(&shown, &text)
    }

    /// Applies a TOML document; `name` is the file name used in messages.
    pub fn apply_toml(&mut self, name: &str, text: &str) -> Result<(), ConfigError> {
        let at = |offset: usize| {
            let (line, column) = line_and_column(text, offset);
            format!("{name}:{line}:{column}")
        };
        // Two parses of a tiny file: `DeTable` keeps every key's position,
        // `toml::Table` gives the typed values.
        let syntax_error = |span: Option<std::ops::Range<usize>>, message: &str| ConfigError {
            location: at(span.map_or(0, |span| span.start)),
            key: None,
            message: format!("not valid TOML: {}", message.trim_end()),
        };
        let spanned = toml::de::DeTable::parse(text).map_err(|error| syntax_error(error.span(), error.message()))?;
        let table: toml::Table =
            toml::from_str(text).map_err(|error: toml::de::Error| syntax_error(error.span(), error.message()))?;
        let mut entries: Vec<(usize, &String, &toml::Value)> = table
            .iter()
            .map(|(key, value)| {
                let offset = spanned
                    .get_ref()
                    .iter()
                    .find(|(spanned_key, _)| spanned_key.get_ref().as_ref() == key.as_str())
                    .map_or(0, |(spanned_key, _)| spanned_key.span().start);
                (offset, key, value)
            })
            .collect();
        // Report problems in file order, the first one first.
        entries.sort_by_key(|(offset, _, _)| *offset);
        for (offset, key, value) in entries {
            let (line, _) = line_and_column(text, offset);
            let origin = Origin::File { path: name.to_string(), line };
            self.apply_value(key, value, origin, &at(offset))?;
        }
        Ok(())
    }

    /// Applies one `KEY=VALUE` argument; the value is read as TOML, so
    /// `true`, `5` and `90.5` work as they would in the file.
    pub fn apply_override(&mut self, argument: &str) -> Result<(), ConfigError> {
        let location = format!("--set {argument}");
        let fail = |key: Option<String>, message: String| ConfigError { location: location.clone(), key, message };
        let Some((key, value_text)) = argument.split_once('=') else {
            return Err(fail(None, "expected KEY=VALUE, for example --set DEPTH=5".to_string()));
        };
        let key = key.trim();
        let value_text = value_text.trim();
        let document = format!("value = {value_text}");
        // A bare word (INTERSECTION=textbook) is taken as the string it names.
        let bare_word = !value_text.is_empty()
            && value_text.chars().all(|c| c.is_ascii_alphabetic() || c == '_')
            && !matches!(value_text, "true" | "false" | "inf" | "nan");
        let value = toml::from_str::<toml::Table>(&document)
            .ok()
            .and_then(|mut table| table.remove("value"))
            .or_else(|| bare_word.then(|| toml::Value::String(value_text.to_string())))
            .ok_or_else(|| {
                fail(
                    Some(key.to_string()),
                    format!(
                        "cannot read `{value_text}` as a value for {key}: write a number (5, 90.5) or a boolean (true, false)"
                    ),
                )
            })?;
        self.apply_value(key, &value, Origin::Override(argument.to_string()), &location)
    }

    fn apply_value(
        &mut self,
        key: &str,
        value: &toml::Value,
        origin: Origin,
        location: &str,
    ) -> Result<(), ConfigError> {
        let fail =
            |message: String| ConfigError { location: location.to_string(), key: Some(key.to_string()), message };
        let Some(spec) = OPTION_SPECS.iter().find(|spec| spec.key == key) else {
            return Err(fail(unknown_key_message(key)));
        };
        let checked = check_value(spec, value).map_err(fail)?;
        self.options.store(spec.key, checked);
        self.origins.insert(spec.key, origin);
        Ok(())
    }

    /// Checks what only the combination of keys decides, and returns the options.
    pub fn finish(self) -> Result<Options, ConfigError> {
        let options = self.options;
        let (lowest, highest) = FOV_LIMITS;
        let narrowest = options.start_fov - options.variance_fov;
        let widest = options.start_fov + options.variance_fov;
        if narrowest < lowest || widest > highest {
            let origin = |key| self.origins.get(key).cloned().unwrap_or(Origin::Default);
            let start_origin = origin("START_FOV");
            let variance_origin = origin("VARIANCE_FOV");
            // Blame the key that was set last, or START_FOV when both are defaults.
            let (key, location) = match (&start_origin, &variance_origin) {
                (_, Origin::Override(_)) | (Origin::Default, _) => ("VARIANCE_FOV", variance_origin.to_string()),
                _ => ("START_FOV", start_origin.to_string()),
            };
            return Err(ConfigError {
                location,
                key: Some(key.to_string()),
                message: format!(
                    "START_FOV = {} ({start_origin}) with VARIANCE_FOV = {} ({variance_origin}) lets the field of view swing from {}° to {}°; \
                     START_FOV − VARIANCE_FOV and START_FOV + VARIANCE_FOV must both lie within {lowest} to {highest} degrees",
                    format_number(options.start_fov),
                    format_number(options.variance_fov),
                    format_number(narrowest),
                    format_number(widest),
                ),
            });
        }
        Ok(options)
    }
}

/// Reads the options as the binary does: the defaults, then `config` (or
/// `spheres.toml` in the working directory when it exists), then `overrides`.
pub fn load(config: Option<&Path>, overrides: &[String]) -> Result<Options, ConfigError> {
    let mut builder = ConfigBuilder::new();
    match config {
        Some(path) => builder.apply_file(path)?,
        None => {
            let default_path = Path::new(DEFAULT_CONFIG_FILE);
            if default_path.exists() {
                builder.apply_file(default_path)?;
            }
        }
    }
    for argument in overrides {
        builder.apply_override(argument)?;
    }
    builder.finish()
}

fn check_value(spec: &OptionSpec, value: &toml::Value) -> Result<CheckedValue, String> {
    let key = spec.key;
    let shown = value.to_string();
    let range = describe_kind(spec.kind);
    match (spec.kind, value) {
        (ValueKind::Boolean, toml::Value::Boolean(v)) => Ok(CheckedValue::Boolean(*v)),
        (ValueKind::Integer { min, max }, toml::Value::Integer(v)) => {
            if (min..=max).contains(v) {
                Ok(CheckedValue::Integer(*v))
            } else {
                Err(format!("{key} = {shown} is out of range: allowed is {range}"))
            }
        }
        (ValueKind::Number { min, max }, toml::Value::Integer(_) | toml::Value::Float(_)) => {
            let number = match value {
                toml::Value::Integer(v) => *v as f64,
                toml::Value::Float(v) => *v,
                _ => unreachable!(),
            };
            if number.is_finite() && number >= min && number <= max {
                Ok(CheckedValue::Number(number))
            } else {
                Err(format!("{key} = {shown} is out of range: allowed is {range}"))
            }
        }
        (ValueKind::Choice(choices), toml::Value::String(text)) => match choices.iter().find(|choice| **choice == text)
        {
            Some(choice) => Ok(CheckedValue::Choice(choice)),
            None => Err(format!("{key} = {shown} is not one of the choices: allowed is {range}")),
        },
        _ => Err(format!("{key} = {shown} has the wrong type ({}): {key} takes {range}", value.type_str())),
    }
}

/// The allowed values of a kind in words, for messages and help.
pub fn describe_kind(kind: ValueKind) -> String {
    match kind {
        ValueKind::Boolean => "true or false".to_string(),
        ValueKind::Integer { min, max } => format!("a whole number from {min} to {max}"),
        ValueKind::Number { min, max } => {
            format!("a number from {} to {}", format_number(min), format_number(max))
        }
        ValueKind::Choice(choices) => {
            let quoted: Vec<String> = choices.iter().map(|choice| format!("\"{choice}\"")).collect();
            format!("one of {}", quoted.join(", "))
        }
    }
}

fn unknown_key_message(key: &str) -> String {
    let known: Vec<&str> = OPTION_SPECS.iter().map(|spec| spec.key).collect();
    let closest = known
        .iter()
        .map(|candidate| (edit_distance(&key.to_uppercase(), candidate), *candidate))
        .min()
        .filter(|(distance, _)| *distance <= 3);
    let hint = match closest {
        Some((_, candidate)) => format!("did you mean {candidate}? "),
        None => String::new(),
    };
    format!("unknown key `{key}`: {hint}known keys are {}", known.join(", "))
}

/// Levenshtein distance, for the "did you mean" hint.
fn edit_distance(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut previous: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.chars().enumerate() {
        let mut current = vec![i + 1];
        for (j, cb) in b.iter().enumerate() {
            let substitution = previous[j] + usize::from(ca != *cb);
            current.push(substitution.min(previous[j + 1] + 1).min(current[j] + 1));
        }
        previous = current;
    }
    previous[b.len()]
}

/// 1-based line and column of a byte offset.
fn line_and_column(text: &str, offset: usize) -> (usize, usize) {
    let before = &text[..offset.min(text.len())];
    let line = before.matches('\n').count() + 1;
    let column = before.rfind('\n').map_or(before.chars().count(), |newline| before[newline + 1..].chars().count()) + 1;
    (line, column)
}

/// The commented example config shipped as `spheres.example.toml`: every key
/// with its default, its range and what it does.
pub fn example_config() -> String {
    let mut text = String::from(
        "# Bouncing spheres: example config.\n\
         # Copy it to spheres.toml in the working directory, or pass --config FILE.\n\
         # Every key is optional; the values below are the original shader's.\n\
         # A single value can also be set on the command line: --set DEPTH=5\n",
    );
    for spec in OPTION_SPECS {
        text.push_str(&format!(
            "\n# {}.\n# Allowed: {}.\n{} = {}\n",
            spec.help,
            describe_kind(spec.kind),
            spec.key,
            spec.default
        ));
    }
    text
}
