//! Reading options: the TOML file, `--set KEY=VALUE` and the browser page's
//! URL parameters, each value checked against its key's kind and range, and
//! every refusal a [`ConfigError`] that says where the value came from.
//!
//! Options arrive in layers: the defaults, then a config file, then any
//! number of overrides. The field of view is checked once more when all
//! layers are in, since only the two keys together decide it.

use std::collections::HashMap;
use std::fmt;
use std::path::Path;

use super::{describe_kind, format_number, fov_limits, CheckedValue, OptionSpec, Options, ValueKind, OPTION_SPECS};

/// The file read from the working directory when no `--config` is given.
pub const DEFAULT_CONFIG_FILE: &str = "spheres.toml";

/// Where a value (or a refusal) came from.
#[derive(Debug, Clone, PartialEq)]
pub enum Location {
    /// The original shader's value.
    Default,
    /// A config file; `line` and `column` (1-based) where they are known.
    File { path: String, line: Option<usize>, column: Option<usize> },
    /// A `--set KEY=VALUE` argument, as given.
    Override(String),
    /// A `KEY=VALUE` parameter of the browser page's URL.
    UrlParameter(String),
    /// A change in the window's options panel.
    Panel(String),
}

impl fmt::Display for Location {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Location::Default => write!(f, "default"),
            Location::File { path, line: Some(line), column: Some(column) } => write!(f, "{path}:{line}:{column}"),
            Location::File { path, line: Some(line), column: None } => write!(f, "{path} line {line}"),
            Location::File { path, .. } => write!(f, "{path}"),
            Location::Override(argument) => write!(f, "--set {argument}"),
            Location::UrlParameter(argument) => write!(f, "URL parameter {argument}"),
            Location::Panel(argument) => write!(f, "options panel {argument}"),
        }
    }
}

/// What the config itself says of `KEY=VALUE` (a value out of range, of the
/// wrong type, an unknown key), without where it was written: the message
/// every layer that reads options (a file, `--set`, the page's URL, the
/// panel) puts its location before. `None` where the value is taken.
pub fn refusal_of(setting: &str) -> Option<String> {
    ConfigBuilder::new().apply_override(setting).err().map(|error| error.message)
}

/// A refused config: where, which key (when one is to blame) and why.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{location}: {message}")]
pub struct ConfigError {
    pub location: Location,
    pub key: Option<String>,
    pub message: String,
}

/// Options being assembled from layers, remembering where each value came
/// from so that a conflict between two keys can point at both.
#[derive(Debug, Clone)]
pub struct ConfigBuilder {
    options: Options,
    origins: HashMap<&'static str, Location>,
}

impl Default for ConfigBuilder {
    fn default() -> Self {
        Self::new()
    }
}

impl ConfigBuilder {
    /// Starts from the original shader's defaults.
    pub fn new() -> Self {
        Self::from_options(Options::default())
    }

    /// Starts from `options` (for example the window's current ones), as if
    /// each had been set from its default.
    pub fn from_options(options: Options) -> Self {
        Self { options, origins: HashMap::new() }
    }

    /// Reads a config file; a file that does not exist is an error.
    pub fn apply_file(&mut self, path: &Path) -> Result<(), ConfigError> {
        let shown = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|error| ConfigError {
            location: Location::File { path: shown.clone(), line: None, column: None },
            key: None,
            message: format!("cannot read the config file: {error}"),
        })?;
        self.apply_toml(&shown, &text)
    }

    /// Applies a TOML document; `name` is the file name used in messages.
    pub fn apply_toml(&mut self, name: &str, text: &str) -> Result<(), ConfigError> {
        let at = |offset: usize| {
            let (line, column) = line_and_column(text, offset);
            Location::File { path: name.to_string(), line: Some(line), column: Some(column) }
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
            let origin = Location::File { path: name.to_string(), line: Some(line), column: None };
            self.apply_value(key, value, origin, at(offset))?;
        }
        Ok(())
    }

    /// Applies one `--set KEY=VALUE` argument; the value is read as TOML, so
    /// `true`, `5` and `90.5` work as they would in the file, and a bare
    /// word (`INTERSECTION=textbook`) is the string it names.
    pub fn apply_override(&mut self, argument: &str) -> Result<(), ConfigError> {
        self.apply_argument(argument, Location::Override(argument.to_string()))
    }

    /// Applies one parameter of the browser page's URL, read as `--set` reads
    /// its argument.
    pub fn apply_url_parameter(&mut self, key: &str, value: &str) -> Result<(), ConfigError> {
        let argument = format!("{key}={value}");
        self.apply_argument(&argument, Location::UrlParameter(argument.clone()))
    }

    /// Applies one value set in the window's options panel, checked as any.
    pub fn apply_panel_value(&mut self, key: &str, value: toml::Value) -> Result<(), ConfigError> {
        let location = Location::Panel(format!("{key}={value}"));
        self.apply_value(key, &value, location.clone(), location)
    }

    fn apply_argument(&mut self, argument: &str, location: Location) -> Result<(), ConfigError> {
        let fail = |key: Option<String>, message: String| ConfigError { location: location.clone(), key, message };
        let Some((key, value_text)) = argument.split_once('=') else {
            return Err(fail(None, "expected KEY=VALUE, for example --set DEPTH=5".to_string()));
        };
        let key = key.trim();
        let value_text = value_text.trim();
        let spec = spec_of(key).map_err(|message| fail(Some(key.to_string()), message))?;
        let value = parse_argument_value(value_text).ok_or_else(|| {
            fail(
                Some(key.to_string()),
                format!("cannot read `{value_text}` as a value for {key}: write {}", describe_kind(spec.kind)),
            )
        })?;
        self.apply_checked(spec, &value, location.clone(), location)
    }

    fn apply_value(
        &mut self,
        key: &str,
        value: &toml::Value,
        origin: Location,
        location: Location,
    ) -> Result<(), ConfigError> {
        let spec = spec_of(key).map_err(|message| ConfigError {
            location: location.clone(),
            key: Some(key.to_string()),
            message,
        })?;
        self.apply_checked(spec, value, origin, location)
    }

    /// Checks `value` against `spec` and stores it; `origin` is where the
    /// value is remembered to come from, `location` where a refusal points.
    fn apply_checked(
        &mut self,
        spec: &'static OptionSpec,
        value: &toml::Value,
        origin: Location,
        location: Location,
    ) -> Result<(), ConfigError> {
        let checked = check_value(spec, value).map_err(|message| ConfigError {
            location,
            key: Some(spec.key.to_string()),
            message,
        })?;
        self.options.store(spec.key, checked);
        self.origins.insert(spec.key, origin);
        Ok(())
    }

    /// Checks what only the combination of keys decides, and returns the options.
    pub fn finish(self) -> Result<Options, ConfigError> {
        let options = self.options;
        let (lowest, highest) = fov_limits();
        let narrowest = options.start_fov - options.variance_fov;
        let widest = options.start_fov + options.variance_fov;
        if narrowest < lowest || widest > highest {
            let origin = |key| self.origins.get(key).cloned().unwrap_or(Location::Default);
            let start_origin = origin("START_FOV");
            let variance_origin = origin("VARIANCE_FOV");
            // Blame the key that was set last, or START_FOV when both are defaults.
            let (key, location) = match (&start_origin, &variance_origin) {
                (_, Location::Override(_) | Location::UrlParameter(_) | Location::Panel(_))
                | (Location::Default, _) => ("VARIANCE_FOV", variance_origin.clone()),
                _ => ("START_FOV", start_origin.clone()),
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

/// The value of a `KEY=VALUE` argument: one TOML scalar (a boolean, an
/// integer, a float or a string, optionally followed by a `#` comment) on
/// one line, or a bare word as the string it names. Arrays, tables and
/// dates are refused: no option takes one, and the browser page's checker
/// (`web/options.js`, tested against this one) reads exactly this grammar.
fn parse_argument_value(value_text: &str) -> Option<toml::Value> {
    if value_text.contains(['\n', '\r']) {
        return None;
    }
    let document = format!("value = {value_text}");
    let bare_word = !value_text.is_empty()
        && value_text.chars().all(|c| c.is_ascii_alphabetic() || c == '_')
        && !matches!(value_text, "true" | "false" | "inf" | "nan");
    let scalar = toml::from_str::<toml::Table>(&document)
        .ok()
        .filter(|table| table.len() == 1)
        .and_then(|mut table| table.remove("value"))
        .filter(|value| {
            matches!(
                value,
                toml::Value::Boolean(_) | toml::Value::Integer(_) | toml::Value::Float(_) | toml::Value::String(_)
            )
        });
    scalar.or_else(|| bare_word.then(|| toml::Value::String(value_text.to_string())))
}

/// A value as messages show it: TOML source text, with strings always in
/// double quotes (escaping `"`, `\\` and control characters), so that the
/// page's checker can write the same.
fn shown_value(value: &toml::Value) -> String {
    match value {
        toml::Value::String(text) => {
            let mut shown = String::from('"');
            for c in text.chars() {
                match c {
                    '"' => shown.push_str("\\\""),
                    '\\' => shown.push_str("\\\\"),
                    c if c < ' ' || c == '\u{7f}' => shown.push_str(&format!("\\u{:04X}", u32::from(c))),
                    c => shown.push(c),
                }
            }
            shown.push('"');
            shown
        }
        toml::Value::Float(number) => shown_float(*number),
        other => other.to_string(),
    }
}

/// A float as TOML writes it: `nan`, `inf`, `-0.0`, a whole number with `.0`,
/// else Rust's shortest text that reads back as the same value.
fn shown_float(number: f64) -> String {
    match number {
        _ if number.is_nan() => if number.is_sign_negative() { "-nan" } else { "nan" }.to_string(),
        _ if number.is_infinite() => if number < 0.0 { "-inf" } else { "inf" }.to_string(),
        _ if number % 1.0 == 0.0 => format!("{number}.0"),
        _ => format!("{number}"),
    }
}

/// Checks `value` against `spec`'s kind and range; the error names key,
/// value and what is allowed.
pub(crate) fn check_value(spec: &OptionSpec, value: &toml::Value) -> Result<CheckedValue, String> {
    let key = spec.key;
    let shown = shown_value(value);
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

/// The option table's entry for `key`, or the message that refuses it.
fn spec_of(key: &str) -> Result<&'static OptionSpec, String> {
    OPTION_SPECS.iter().find(|spec| spec.key == key).ok_or_else(|| unknown_key_message(key))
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
