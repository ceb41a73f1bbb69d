//! The ranges the settings declare ([`crate::catalogue`]), checked against a settings value:
//! every number of every key with an `x-range`, list elements one by one, named by their key.

use schemars::JsonSchema;
use serde::Serialize;
use serde_json::{Map, Value};

use crate::catalogue::{UNIT, declared_range, optional_section, resolved, schema_of};
use crate::error::KeyError;
use crate::key::Key;
use crate::range::Range;

/// Checks every declared range of `settings` (whose keys sit under `prefix` in a scenario),
/// naming the first key out of range: `gait.spatial_freq: 7 is out of range: allowed (0, 5]`.
pub fn check<T: Serialize + JsonSchema>(settings: &T, prefix: &Key) -> Result<(), KeyError> {
    let value = serde_json::to_value(settings).expect("settings always serialize");
    check_value(&value, &schema_of::<T>(), prefix)
}

/// As [`check`], for a settings document and its schema.
pub fn check_value(value: &Value, root: &Value, prefix: &Key) -> Result<(), KeyError> {
    walk(root, &resolved(root, root), value, prefix)
}

fn walk(root: &Value, schema: &Map<String, Value>, value: &Value, key: &Key) -> Result<(), KeyError> {
    if let Some(range) = declared_range(schema) {
        let unit = schema.get(UNIT).and_then(Value::as_str).unwrap_or("");
        return numbers_within(value, key, &range, unit);
    }
    if let Some(section) = optional_section(root, schema) {
        // An optional section given: checked as any section (absent, it is null and has no keys).
        return walk(root, &section, value, key);
    }
    let Some(properties) = schema.get("properties").and_then(Value::as_object) else { return Ok(()) };
    for (name, property) in properties {
        if let Some(child) = value.get(name) {
            walk(root, &resolved(root, property), child, &key.field(name))?;
        }
    }
    Ok(())
}

/// Every number in `value` (a number, or lists of them) inside `range`.
fn numbers_within(value: &Value, key: &Key, range: &Range, unit: &str) -> Result<(), KeyError> {
    match value {
        Value::Array(items) => {
            for (index, item) in items.iter().enumerate() {
                numbers_within(item, &key.index(index), range, unit)?;
            }
            Ok(())
        }
        Value::Number(number) => {
            let number = number.as_f64().unwrap_or(f64::NAN);
            if range.contains(number) {
                Ok(())
            } else {
                Err(KeyError::new(
                    key.to_string(),
                    format!("{number} is out of range: allowed {}", range.with_unit(unit)),
                ))
            }
        }
        // A non-finite number serializes as null.
        Value::Null => Err(KeyError::new(
            key.to_string(),
            format!("not a finite number: allowed {}", range.with_unit(unit)),
        )),
        _ => Ok(()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde::Deserialize;

    #[derive(Default, Serialize, Deserialize, JsonSchema)]
    #[serde(default)]
    struct Body {
        /// Lengths, m.
        #[schemars(extend("x-range" = "(0, 1]", "x-unit" = "m"))]
        lengths_m: Vec<f64>,
        /// Width, m.
        #[schemars(extend("x-range" = "(0, inf)", "x-unit" = "m"))]
        width_m: f64,
    }

    #[derive(Default, Serialize, Deserialize, JsonSchema)]
    #[serde(default)]
    struct Settings {
        /// The body.
        body: Body,
        /// Steps.
        #[schemars(extend("x-range" = "[1, 64]"))]
        steps: u32,
        /// A tail, if any.
        tail: Option<Body>,
    }

    #[test]
    fn every_number_is_checked_and_named_by_its_key() {
        let good = Settings { body: Body { lengths_m: vec![0.1, 0.2], width_m: 0.05 }, steps: 4, tail: None };
        assert!(check(&good, &Key::root()).is_ok());
        let long = Settings { body: Body { lengths_m: vec![0.1, 2.0], width_m: 0.05 }, steps: 4, tail: None };
        let error = check(&long, &Key::root()).unwrap_err();
        assert_eq!(error.key, "body.lengths_m[1]");
        assert_eq!(error.message, "2 is out of range: allowed (0, 1] m");
        let flat = Settings { body: Body { lengths_m: vec![], width_m: 0.0 }, steps: 4, tail: None };
        assert_eq!(check(&flat, &Key::root()).unwrap_err().message, "0 is out of range: allowed > 0 m");
        let many = Settings { steps: 65, ..good };
        let error = check(&many, &Key::parse("sim").unwrap()).unwrap_err();
        assert_eq!(
            (error.key.as_str(), error.message.as_str()),
            ("sim.steps", "65 is out of range: allowed [1, 64]")
        );
        let nan = Settings { body: Body { lengths_m: vec![f64::NAN], width_m: 1.0 }, steps: 1, tail: None };
        assert!(check(&nan, &Key::root()).unwrap_err().message.contains("not a finite number"));
        // An optional section is checked when given.
        let body = Body { lengths_m: vec![0.1], width_m: 0.5 };
        let tail = Body { lengths_m: vec![0.1], width_m: 0.0 };
        let error = check(&Settings { body, steps: 4, tail: Some(tail) }, &Key::root()).unwrap_err();
        assert_eq!(
            (error.key.as_str(), error.message.as_str()),
            ("tail.width_m", "0 is out of range: allowed > 0 m")
        );
    }
}
