//! Words for keys and values: axis names ("spatial frequency xi"), legend entries ("xi = 0.6,
//! G = 1"), tick labels, and the order of values.

use std::cmp::Ordering;

use serde_json::Value;

use aquamilr_files::sweep_manifest::Setting;

/// What the scenario declares of the dotted key `key` (its symbol, quantity and unit), if it
/// is one of its keys.
fn info(key: &str) -> Option<&'static aquamilr_keys::KeyInfo> {
    aquamilr_keys::Key::parse(key).ok().and_then(|key| aquamilr_sim::keys::key_info(&key))
}

/// The axis name of a dotted key, with its unit, as the key declares them (`spatial frequency
/// xi`, `amplitude A (deg)`); the key itself when it declares no symbol or quantity.
pub fn axis_name(key: &str) -> String {
    info(key).map_or_else(|| key.to_string(), aquamilr_keys::KeyInfo::axis_name)
}

/// The paper's symbol of a key and the unit written after a value (" deg"; "" when unitless),
/// as the key declares them; the key itself, without a unit, when it has no symbol.
fn symbol_and_unit(key: &str) -> (String, String) {
    match info(key) {
        Some(info) if info.symbol.is_some() => {
            let unit = if info.unit.is_empty() { String::new() } else { format!(" {}", info.unit) };
            (info.symbol.clone().unwrap_or_default(), unit)
        }
        _ => (key.to_string(), String::new()),
    }
}

/// A number the short way: at most four decimals, no trailing zeros (`0.25`, `1`, `55`).
pub fn number_text(value: f64) -> String {
    if !value.is_finite() {
        return value.to_string();
    }
    let text = format!("{value:.4}");
    let text = text.trim_end_matches('0').trim_end_matches('.');
    if text == "-0" { "0".into() } else { text.into() }
}

/// A JSON value the short way (numbers by [`number_text`], arrays as `[1, 0.5]`).
pub fn value_text(value: &Value) -> String {
    match value {
        Value::Number(n) => n.as_f64().map_or_else(|| n.to_string(), number_text),
        Value::String(s) => s.clone(),
        Value::Array(items) => format!("[{}]", items.iter().map(value_text).collect::<Vec<_>>().join(", ")),
        Value::Null => "unset".into(),
        other => other.to_string(),
    }
}

/// One setting in words: `G = 0.25`, `A = 55 deg`, `feedback on`.
pub fn setting_text(setting: &Setting) -> String {
    if info(&setting.key).is_some_and(|info| info.kind == "boolean") {
        let name = axis_name(&setting.key);
        let short = name.strip_suffix(" controller").unwrap_or(&name);
        return match setting.value {
            Value::Bool(true) => format!("{short} on"),
            Value::Bool(false) => format!("{short} off"),
            ref other => format!("{short} = {}", value_text(other)),
        };
    }
    let (symbol, unit) = symbol_and_unit(&setting.key);
    let unit = if setting.value.is_number() { unit.as_str() } else { "" };
    format!("{symbol} = {}{unit}", value_text(&setting.value))
}

/// Settings in words, joined by commas; `fallback` when there are none.
pub fn settings_text(settings: &[Setting], fallback: &str) -> String {
    if settings.is_empty() {
        return fallback.into();
    }
    settings.iter().map(setting_text).collect::<Vec<_>>().join(", ")
}

/// Orders values: numbers by size (before everything else), then by their text.
pub fn compare_values(a: &Value, b: &Value) -> Ordering {
    match (a.as_f64(), b.as_f64()) {
        (Some(x), Some(y)) => x.total_cmp(&y),
        (Some(_), None) => Ordering::Less,
        (None, Some(_)) => Ordering::Greater,
        (None, None) => value_text(a).cmp(&value_text(b)),
    }
}

/// Orders lists of settings value by value.
pub fn compare_settings(a: &[Setting], b: &[Setting]) -> Ordering {
    a.iter()
        .zip(b)
        .map(|(x, y)| compare_values(&x.value, &y.value))
        .find(|o| o.is_ne())
        .unwrap_or(a.len().cmp(&b.len()))
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    fn setting(key: &str, value: Value) -> Setting {
        Setting { key: key.into(), value }
    }

    #[test]
    fn settings_read_as_the_paper_writes_them() {
        let both = [setting("gait.spatial_freq", json!(0.6)), setting("compliance.g", json!(1.0))];
        assert_eq!(settings_text(&both, "all"), "xi = 0.6, G = 1");
        assert_eq!(setting_text(&setting("gait.amplitude_deg", json!(55))), "A = 55 deg");
        assert_eq!(setting_text(&setting("gait.temporal_freq_hz", json!(0.05))), "omega = 0.05 Hz");
        assert_eq!(setting_text(&setting("compliance.feedback", json!(true))), "feedback on");
        assert_eq!(setting_text(&setting("compliance.g", json!([1, 0.5]))), "G = [1, 0.5]");
        assert_eq!(settings_text(&[], "all trials"), "all trials");
        // Axis names come from the keys' own declarations; a key without any reads as itself.
        assert_eq!(axis_name("gait.spatial_freq"), "spatial frequency xi");
        assert_eq!(axis_name("gait.amplitude_deg"), "amplitude A (deg)");
        assert_eq!(axis_name("gait.temporal_freq_hz"), "temporal frequency omega (Hz)");
        assert_eq!(axis_name("compliance.g"), "G");
        assert_eq!(axis_name("compliance.feedback"), "feedback controller");
        assert_eq!(axis_name("lattice.friction"), "lattice.friction");
        assert_eq!(setting_text(&setting("lattice.friction", json!(0.3))), "lattice.friction = 0.3");
    }

    #[test]
    fn numbers_lose_float_noise_and_trailing_zeros() {
        assert_eq!(number_text(0.30000000000000004), "0.3");
        assert_eq!(number_text(1.0), "1");
        assert_eq!(number_text(-0.00001), "0");
        assert_eq!(number_text(0.0625), "0.0625");
    }

    #[test]
    fn values_sort_numerically() {
        let mut values = vec![json!(10), json!(2), json!(true), json!(0.5)];
        values.sort_by(compare_values);
        assert_eq!(values, vec![json!(0.5), json!(2), json!(10), json!(true)]);
    }
}
