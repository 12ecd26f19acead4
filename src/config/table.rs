//! The machinery behind the option table: what kind of value a key takes,
//! how a checked value becomes a field, and the macros that turn one
//! declaration per option (in `options.rs`) into the `Options` struct, its
//! defaults, [`OPTION_SPECS`](super::OPTION_SPECS), the pipeline constants
//! and the text of every value.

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

/// Who reads an option, and so what a change of it costs.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Reach {
    /// The shader, as the pipeline constant (`override`) of the key's name:
    /// a change builds the tracer's pipelines again (the discrete keys,
    /// whose values let the compiler drop whole branches and loops).
    Constant,
    /// The shader, through the uniform block each frame (`LiveOptions` in
    /// the shader, [`crate::render::LiveUniforms`] here): a change costs no
    /// build, so a dragged slider steers the picture live.
    Uniform,
    /// Only the host (the window, the choice of pass).
    Host,
}

/// One option as the table declares it: for messages, `--help`, the example
/// config, the README's table and the window's panel.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OptionSpec {
    pub key: &'static str,
    pub kind: ValueKind,
    /// The original shader's value (or the port's), as TOML source text.
    pub default: &'static str,
    pub help: &'static str,
    pub reach: Reach,
}

/// A value already checked against its key's kind and range.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum CheckedValue {
    Boolean(bool),
    Integer(i64),
    Number(f64),
    Choice(&'static str),
}

/// A Rust type an option can have.
pub trait OptionValue: Copy + PartialEq {
    /// What the table writes as the default (a literal of this type, or the
    /// choice's name).
    type Literal;
    fn from_literal(literal: Self::Literal) -> Self;
    /// The field's value for a value checked against the key's kind. The
    /// table pairs each type with a kind it can hold; a test walks them all.
    fn from_checked(value: CheckedValue) -> Self;
    /// The value as TOML source text.
    fn text(&self) -> String;
    /// The value as a WGSL pipeline constant.
    fn constant(&self) -> f64;
}

impl OptionValue for bool {
    type Literal = bool;
    fn from_literal(literal: bool) -> Self {
        literal
    }
    fn from_checked(value: CheckedValue) -> Self {
        match value {
            CheckedValue::Boolean(value) => value,
            other => unreachable!("a boolean option got {other:?}"),
        }
    }
    fn text(&self) -> String {
        self.to_string()
    }
    fn constant(&self) -> f64 {
        f64::from(u8::from(*self))
    }
}

impl OptionValue for u32 {
    type Literal = u32;
    fn from_literal(literal: u32) -> Self {
        literal
    }
    fn from_checked(value: CheckedValue) -> Self {
        match value {
            // The range check has bounded it to the key's range, which the
            // table keeps within u32 (tested).
            CheckedValue::Integer(value) => value as u32,
            other => unreachable!("a whole-number option got {other:?}"),
        }
    }
    fn text(&self) -> String {
        self.to_string()
    }
    fn constant(&self) -> f64 {
        f64::from(*self)
    }
}

impl OptionValue for f64 {
    type Literal = f64;
    fn from_literal(literal: f64) -> Self {
        literal
    }
    fn from_checked(value: CheckedValue) -> Self {
        match value {
            CheckedValue::Number(value) => value,
            other => unreachable!("a number option got {other:?}"),
        }
    }
    fn text(&self) -> String {
        format_number(*self)
    }
    fn constant(&self) -> f64 {
        *self
    }
}

/// Shortest text that reads back as the same f64, always with a decimal point
/// so that it is a TOML float.
pub fn format_number(value: f64) -> String {
    let text = format!("{value}");
    if text.contains(['.', 'e', 'E', 'i', 'N']) {
        text
    } else {
        format!("{text}.0")
    }
}

/// An enum whose variants are the choices of one option, each with the name
/// the config uses. It reaches the shader as the variant's index in the list.
macro_rules! choice_enum {
    (
        $(#[doc = $doc:literal])*
        pub enum $name:ident {
            $( $(#[doc = $variant_doc:literal])* $variant:ident = $text:literal, )+
        }
    ) => {
        $(#[doc = $doc])*
        #[derive(Debug, Clone, Copy, PartialEq, Eq)]
        pub enum $name {
            $( $(#[doc = $variant_doc])* $variant, )+
        }

        impl $name {
            /// Every choice's name, in order.
            pub const NAMES: &'static [&'static str] = &[$($text),+];
            /// The option's kind: one of [`Self::NAMES`].
            pub const KIND: $crate::config::ValueKind = $crate::config::ValueKind::Choice(Self::NAMES);
            const ALL: &'static [$name] = &[$($name::$variant),+];

            /// The name the config uses.
            pub fn name(self) -> &'static str {
                Self::NAMES[self as usize]
            }

            /// The choice of that name.
            pub fn from_name(name: &str) -> Option<Self> {
                Self::NAMES.iter().position(|candidate| *candidate == name).map(|index| Self::ALL[index])
            }
        }

        impl $crate::config::OptionValue for $name {
            type Literal = &'static str;
            fn from_literal(literal: &'static str) -> Self {
                Self::from_name(literal).unwrap_or_else(|| panic!("{literal} is not a {}", stringify!($name)))
            }
            fn from_checked(value: $crate::config::CheckedValue) -> Self {
                match value {
                    $crate::config::CheckedValue::Choice(name) => Self::from_literal(name),
                    other => unreachable!("a choice got {other:?}"),
                }
            }
            fn text(&self) -> String {
                format!("\"{}\"", self.name())
            }
            fn constant(&self) -> f64 {
                *self as usize as f64
            }
        }
    };
}
pub(crate) use choice_enum;

/// The option table: one entry per key, from which the `Options` struct,
/// its `Default`, `OPTION_SPECS`, the pipeline constants and each value's
/// text are made. `internal` fields are pipeline constants that are no
/// config key (the tests set them).
macro_rules! option_table {
    (
        keys {
            $(
                $key:ident {
                    field: $field:ident: $type:ty = $default:literal,
                    kind: $kind:expr,
                    reaches: $reach:ident,
                    help: $help:literal $(,)?
                }
            )*
        }
        internal {
            $( $(#[doc = $internal_doc:literal])* $internal:ident: $internal_type:ty = $internal_default:literal => $constant:ident, )*
        }
    ) => {
        /// The options the renderer and the window are built with; each
        /// field is the config key of the same name in upper case.
        #[derive(Debug, Clone, Copy, PartialEq)]
        pub struct Options {
            $( #[doc = $help] pub $field: $type, )*
            $( $(#[doc = $internal_doc])* pub $internal: $internal_type, )*
        }

        impl Default for Options {
            /// The original shader's values (and the port's for its own keys).
            fn default() -> Self {
                use $crate::config::OptionValue as _;
                Self {
                    $( $field: <$type>::from_literal($default), )*
                    $( $internal: <$internal_type>::from_literal($internal_default), )*
                }
            }
        }

        /// Every option, in the order the help and the example config list them.
        pub const OPTION_SPECS: &[$crate::config::OptionSpec] = &[
            $( $crate::config::OptionSpec {
                key: stringify!($key),
                kind: $kind,
                default: stringify!($default),
                help: $help,
                reach: $crate::config::Reach::$reach,
            }, )*
        ];

        impl Options {
            /// The options that are WGSL pipeline constants, with their
            /// `override` names and values ([`Reach::Constant`] keys and the
            /// internal fields).
            ///
            /// [`Reach::Constant`]: $crate::config::Reach::Constant
            pub fn pipeline_constants(&self) -> Vec<(&'static str, f64)> {
                use $crate::config::OptionValue as _;
                let mut constants = Vec::new();
                $(
                    if $crate::config::Reach::$reach == $crate::config::Reach::Constant {
                        constants.push((stringify!($key), self.$field.constant()));
                    }
                )*
                $( constants.push((stringify!($constant), self.$internal.constant())); )*
                constants
            }

            /// The value of `key` as TOML source text; None for an unknown key.
            pub fn value_text(&self, key: &str) -> Option<String> {
                use $crate::config::OptionValue as _;
                match key {
                    $( stringify!($key) => Some(self.$field.text()), )*
                    _ => None,
                }
            }

            /// Stores a value already checked against `key`'s kind.
            pub(crate) fn store(&mut self, key: &str, value: $crate::config::CheckedValue) {
                use $crate::config::OptionValue as _;
                match key {
                    $( stringify!($key) => self.$field = <$type>::from_checked(value), )*
                    _ => unreachable!("{key} is not in the option table"),
                }
            }
        }
    };
}
pub(crate) use option_table;
