//! The decisions the native app takes from the options, written out for
//! the page so that it restates none of them: which tracer a set of values
//! draws with, the number each boolean or choice is as a pipeline
//! constant, and the values the page refuses with the native message. Each
//! is computed by the native code itself, over every value the deciding
//! keys can take.

use crate::config::{ConfigBuilder, OptionSpec, Options, Reach, ValueKind, OPTION_SPECS};
use crate::render::plan::render_plan::{adapts, ADAPTS_BY};

use super::gpu_interface::PAGE_TRACERS;
use super::query::PageError;

/// Every value `spec` can take where there are few (booleans, choices,
/// whole numbers), as TOML values; `None` for a number.
fn every_value(spec: &OptionSpec) -> Option<Vec<toml::Value>> {
    match spec.kind {
        ValueKind::Boolean => Some(vec![toml::Value::Boolean(true), toml::Value::Boolean(false)]),
        ValueKind::Choice(choices) => {
            Some(choices.iter().map(|choice| toml::Value::String(choice.to_string())).collect())
        }
        ValueKind::Integer { min, max } => Some((min..=max).map(toml::Value::Integer).collect()),
        ValueKind::Number { .. } => None,
    }
}

fn spec(key: &str) -> &'static OptionSpec {
    OPTION_SPECS.iter().find(|spec| spec.key == key).expect("a key of the option table")
}

/// The default options with `values` set, as the panel sets them.
fn with_values(values: &[(&str, &toml::Value)]) -> Options {
    let mut builder = ConfigBuilder::new();
    for (key, value) in values {
        builder.apply_panel_value(key, (*value).clone()).expect("a value the key takes");
    }
    builder.finish().expect("the values together are valid")
}

/// The page's tracer for every combination of the keys that decide it, by
/// the JSON array of their values (`[true,"adaptive",0]`).
fn tracer_table() -> serde_json::Value {
    let mut combinations: Vec<Vec<toml::Value>> = vec![Vec::new()];
    for key in ADAPTS_BY {
        let values = every_value(spec(key)).expect("the keys that decide the tracer take few values");
        combinations = combinations
            .into_iter()
            .flat_map(|prefix| {
                values.iter().map(move |value| {
                    let mut combination = prefix.clone();
                    combination.push(value.clone());
                    combination
                })
            })
            .collect();
    }
    let (grid, adaptive) = (PAGE_TRACERS[0].0, PAGE_TRACERS[1].0);
    let by_values: serde_json::Map<String, serde_json::Value> = combinations
        .iter()
        .map(|combination| {
            let pairs: Vec<(&str, &toml::Value)> = ADAPTS_BY.iter().copied().zip(combination).collect();
            let tracer = if adapts(&with_values(&pairs)) { adaptive } else { grid };
            let json: Vec<serde_json::Value> =
                combination.iter().map(|value| serde_json::to_value(value).expect("a TOML scalar is JSON")).collect();
            (serde_json::Value::Array(json).to_string(), tracer.into())
        })
        .collect();
    serde_json::json!({ "keys": ADAPTS_BY, "byValues": by_values })
}

/// The number each value of a boolean or choice `spec` that reaches the
/// shader as a pipeline constant is there, by the value's text; `None` for
/// the rest (a number reaches it as it is).
pub fn constant_values(spec: &OptionSpec) -> Option<serde_json::Value> {
    if spec.reach != Reach::Constant || matches!(spec.kind, ValueKind::Integer { .. } | ValueKind::Number { .. }) {
        return None;
    }
    let values = every_value(spec)?;
    let numbers: serde_json::Map<String, serde_json::Value> = values
        .iter()
        .map(|value| {
            let constants = with_values(&[(spec.key, value)]).pipeline_constants();
            let number = constants.iter().find(|(name, _)| *name == spec.key).expect("its own constant").1;
            let text = match value {
                toml::Value::String(text) => text.clone(),
                other => other.to_string(),
            };
            (text, number.into())
        })
        .collect();
    Some(numbers.into())
}

/// Values the page refuses, by key and value, with the native message.
fn refusals() -> serde_json::Value {
    serde_json::json!({ "PASS": { "compute": PageError::ComputePass.to_string() } })
}

/// The decisions `site.json` carries.
pub fn decisions() -> serde_json::Value {
    serde_json::json!({ "tracer": tracer_table(), "refusals": refusals() })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_seeds_grid_in_adaptive_mode_draws_adaptive_and_everything_else_the_grid() {
        let table = tracer_table();
        assert_eq!(table["byValues"]["[true,\"adaptive\",0]"], "adaptive");
        assert_eq!(table["byValues"]["[false,\"adaptive\",0]"], "grid");
        assert_eq!(table["byValues"]["[true,\"grid\",0]"], "grid");
        assert_eq!(table["byValues"].as_object().unwrap().len(), 2 * 2 * 17);
    }

    #[test]
    fn booleans_and_choices_are_the_numbers_the_native_constants_are() {
        let mode = constant_values(spec("ANTIALIASING_MODE")).unwrap();
        assert_eq!(mode, serde_json::json!({ "grid": 0.0, "adaptive": 1.0 }));
        let enabled = constant_values(spec("ANTIALIASING_ENABLED")).unwrap();
        assert_eq!(enabled, serde_json::json!({ "true": 1.0, "false": 0.0 }));
        assert_eq!(constant_values(spec("DEPTH")), None, "a whole number reaches the shader as it is");
        assert_eq!(constant_values(spec("PASS")), None, "the host's own key is no constant");
    }
}
