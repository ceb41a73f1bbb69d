//! Every key of a settings type, read from its JSON schema: the doc comment, the default, the
//! allowed range and unit, and whether a calibration may free it. The settings declare these
//! once, on their fields:
//!
//! ```text
//! /// A, deg (paper: 55).
//! #[schemars(extend("x-range" = "(0, 80]", "x-unit" = "deg"))]
//! pub amplitude_deg: f64,
//! ```
//!
//! and on a whole section, `#[schemars(extend("x-never-free" = "why"))]`. The range is checked
//! by [`crate::check`], the catalogue is what `docs/scenario-keys.md` and calibration read.

use schemars::JsonSchema;
use serde_json::{Map, Value};

use crate::key::Key;
use crate::range::Range;

/// The schema keyword that holds a key's allowed values, in interval notation.
pub const RANGE: &str = "x-range";
/// The schema keyword that holds a key's unit.
pub const UNIT: &str = "x-unit";
/// The schema keyword that says why a key (or every key of a section) is never free in a
/// calibration.
pub const NEVER_FREE: &str = "x-never-free";
/// The schema keyword that holds the paper's symbol of a key (`G`, `xi`), for labels.
pub const SYMBOL: &str = "x-symbol";
/// The schema keyword that names the quantity a key holds (`spatial frequency`), for axes.
pub const QUANTITY: &str = "x-quantity";

/// The JSON schema of `T`, as a document.
pub fn schema_of<T: JsonSchema>() -> Value {
    schemars::SchemaGenerator::default().into_root_schema_for::<T>().to_value()
}

/// What the settings say of one key.
#[derive(Clone, Debug, PartialEq)]
pub struct KeyInfo {
    /// The key (a setting: no list index).
    pub key: Key,
    /// The doc comment of its field.
    pub description: String,
    /// Its default, as the settings' `Default` gives it.
    pub default: Option<Value>,
    /// What it holds, in words (`number`, `list of 6 numbers`, `one of: as_run, as_printed`).
    pub kind: String,
    /// The allowed values of its numbers, if declared.
    pub range: Option<Range>,
    /// The unit of its numbers, if declared.
    pub unit: String,
    /// Why a calibration may never free it, if it may not.
    pub never_free: Option<String>,
    /// Whether it holds one number (only such a key can be free).
    pub numeric: bool,
    /// The paper's symbol for it, if it has one (`G`, `xi`, `A`, `omega`).
    pub symbol: Option<String>,
    /// The quantity it holds, in words, if declared (`spatial frequency`).
    pub quantity: Option<String>,
}

impl KeyInfo {
    /// Whether a calibration may free this key: a single number with no reason against.
    pub fn freeable(&self) -> bool {
        self.numeric && self.never_free.is_none()
    }

    /// The allowed values with the unit, as errors print them.
    pub fn allowed(&self) -> Option<String> {
        self.range.map(|range| range.with_unit(&self.unit))
    }

    /// The key as an axis names it: the quantity, the symbol and the unit where declared
    /// (`spatial frequency xi`, `amplitude A (deg)`, `G`); else the key itself.
    pub fn axis_name(&self) -> String {
        let unit = if self.unit.is_empty() { String::new() } else { format!(" ({})", self.unit) };
        match (&self.quantity, &self.symbol) {
            (Some(quantity), Some(symbol)) => format!("{quantity} {symbol}{unit}"),
            (None, Some(symbol)) => format!("{symbol}{unit}"),
            (Some(quantity), None) => quantity.clone(),
            (None, None) => self.key.to_string(),
        }
    }
}

/// `schema` with its `$ref` resolved against `root`'s `$defs`, the referring schema's own
/// keywords (description, default) kept over the definition's.
pub(crate) fn resolved(root: &Value, schema: &Value) -> Map<String, Value> {
    let mut out = Map::new();
    if let Some(reference) = schema.get("$ref").and_then(Value::as_str) {
        let name = reference.trim_start_matches("#/$defs/");
        if let Some(definition) = root.get("$defs").and_then(|defs| defs.get(name)) {
            out.extend(resolved(root, definition));
        }
    }
    if let Some(object) = schema.as_object() {
        for (keyword, value) in object {
            if keyword != "$ref" {
                out.insert(keyword.clone(), value.clone());
            }
        }
    }
    out
}

/// The section an optional field holds (`Option<Section>`: the section or null), resolved; `None`
/// for any other schema.
pub(crate) fn optional_section(root: &Value, schema: &Map<String, Value>) -> Option<Map<String, Value>> {
    let options = schema.get("anyOf").or_else(|| schema.get("oneOf"))?.as_array()?;
    let is_null = |option: &Value| option.get("type").and_then(Value::as_str) == Some("null");
    let [first, second] = options.as_slice() else { return None };
    let section = match (is_null(first), is_null(second)) {
        (false, true) => first,
        (true, false) => second,
        _ => return None,
    };
    let section = resolved(root, section);
    section.contains_key("properties").then_some(section)
}

/// The range a schema declares, if any (a malformed one is a bug in the settings: it panics in
/// the tests that list every key).
pub(crate) fn declared_range(schema: &Map<String, Value>) -> Option<Range> {
    let text = schema.get(RANGE)?.as_str()?;
    Some(Range::parse(text).unwrap_or_else(|error| panic!("a settings field declares {error}")))
}

fn words(values: &[Value]) -> String {
    values
        .iter()
        .map(|v| v.as_str().map_or_else(|| v.to_string(), str::to_string))
        .collect::<Vec<_>>()
        .join(", ")
}

/// `schema` in words, and whether it is a single number.
fn kind_of(root: &Value, schema: &Map<String, Value>) -> (String, bool) {
    if let Some(options) = schema.get("oneOf").or_else(|| schema.get("anyOf")).and_then(Value::as_array) {
        let consts: Vec<Value> =
            options.iter().filter_map(|option| resolved(root, option).get("const").cloned()).collect();
        if consts.len() == options.len() {
            return (format!("one of: {}", words(&consts)), false);
        }
        let kinds: Vec<String> = options.iter().map(|o| kind_of(root, &resolved(root, o)).0).collect();
        return (kinds.join(" or "), false);
    }
    if let Some(values) = schema.get("enum").and_then(Value::as_array) {
        return (format!("one of: {}", words(values)), false);
    }
    let types: Vec<&str> = match schema.get("type") {
        Some(Value::String(one)) => vec![one.as_str()],
        Some(Value::Array(many)) => many.iter().filter_map(Value::as_str).collect(),
        _ => Vec::new(),
    };
    let optional = types.contains(&"null");
    let main = types.iter().copied().find(|t| *t != "null").unwrap_or("value");
    let text = match main {
        "array" => {
            let items = schema.get("items").map(|items| resolved(root, items)).unwrap_or_default();
            let (item, _) = kind_of(root, &items);
            let plural =
                if item.ends_with('s') || item.starts_with("list") { item } else { format!("{item}s") };
            match (schema.get("minItems"), schema.get("maxItems")) {
                (Some(low), Some(high)) if low == high => format!("list of {low} {plural}"),
                _ => format!("list of {plural}"),
            }
        }
        "object" => "section".to_string(),
        other => other.to_string(),
    };
    let numeric = (main == "number" || main == "integer") && !optional;
    (if optional { format!("{text} (optional)") } else { text }, numeric)
}

/// Every key of the settings `root` (a JSON schema, [`schema_of`]), sorted by key (sections
/// walked into, optional ones too: their keys apply when the section is given).
pub fn catalogue(root: &Value) -> Vec<KeyInfo> {
    fn walk(
        root: &Value,
        object: &Map<String, Value>,
        key: Key,
        never: Option<String>,
        out: &mut Vec<KeyInfo>,
    ) {
        let Some(properties) = object.get("properties").and_then(Value::as_object) else { return };
        for (name, property) in properties {
            let schema = resolved(root, property);
            let here = key.field(name);
            let never_free =
                schema.get(NEVER_FREE).and_then(Value::as_str).map(str::to_string).or_else(|| never.clone());
            if schema.get("properties").is_some() {
                walk(root, &schema, here, never_free, out);
                continue;
            }
            if let Some(section) = optional_section(root, &schema) {
                walk(root, &section, here, never_free, out);
                continue;
            }
            let (kind, numeric) = kind_of(root, &schema);
            out.push(KeyInfo {
                key: here,
                description: schema.get("description").and_then(Value::as_str).unwrap_or("").to_string(),
                default: schema.get("default").cloned(),
                kind,
                range: declared_range(&schema),
                unit: schema.get(UNIT).and_then(Value::as_str).unwrap_or("").to_string(),
                never_free,
                numeric,
                symbol: schema.get(SYMBOL).and_then(Value::as_str).map(str::to_string),
                quantity: schema.get(QUANTITY).and_then(Value::as_str).map(str::to_string),
            });
        }
    }
    let mut out = Vec::new();
    if let Some(object) = root.as_object() {
        let never = object.get(NEVER_FREE).and_then(Value::as_str).map(str::to_string);
        walk(root, object, Key::root(), never, &mut out);
    }
    out.sort_by(|a, b| a.key.cmp(&b.key));
    out
}

/// The catalogue entry of `key` (list indices ignored), if the settings have it.
pub fn find<'a>(catalogue: &'a [KeyInfo], key: &Key) -> Option<&'a KeyInfo> {
    let setting = key.setting();
    catalogue.iter().find(|info| info.key == setting)
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde::{Deserialize, Serialize};

    /// A section.
    #[derive(Serialize, Deserialize, JsonSchema)]
    #[serde(default)]
    #[schemars(extend("x-never-free" = "the gait is what experiments vary"))]
    struct Gait {
        /// A, deg.
        #[schemars(extend("x-range" = "(0, 80]", "x-unit" = "deg", "x-symbol" = "A", "x-quantity" = "amplitude"))]
        amplitude_deg: f64,
        /// Which way.
        form: Form,
    }

    impl Default for Gait {
        fn default() -> Self {
            Self { amplitude_deg: 55.0, form: Form::AsRun }
        }
    }

    #[derive(Serialize, Deserialize, JsonSchema)]
    #[serde(rename_all = "snake_case")]
    enum Form {
        /// Run.
        AsRun,
        /// Printed.
        AsPrinted,
    }

    #[derive(Default, Serialize, Deserialize, JsonSchema)]
    #[serde(default)]
    struct Fluid {
        /// Drag.
        #[schemars(extend("x-range" = "[0, 10]"))]
        drag: f64,
        /// Lengths, m.
        lengths_m: [f64; 6],
        /// A file.
        file: Option<String>,
        /// Count.
        #[schemars(extend("x-never-free" = "a count"))]
        count: u32,
        /// Posts, if any.
        posts: Option<Posts>,
    }

    /// An optional section.
    #[derive(Default, Serialize, Deserialize, JsonSchema)]
    #[serde(default)]
    struct Posts {
        /// Spacing, m.
        #[schemars(extend("x-range" = "(0, 1]", "x-unit" = "m"))]
        spacing_m: f64,
    }

    #[derive(Default, Serialize, Deserialize, JsonSchema)]
    #[serde(default)]
    struct Settings {
        /// The gait.
        gait: Gait,
        /// The water.
        fluid: Fluid,
    }

    #[test]
    fn the_catalogue_reads_docs_defaults_ranges_and_free_reasons_from_the_schema() {
        let keys = catalogue(&schema_of::<Settings>());
        let names: Vec<String> = keys.iter().map(|k| k.key.to_string()).collect();
        assert_eq!(
            names,
            [
                "fluid.count",
                "fluid.drag",
                "fluid.file",
                "fluid.lengths_m",
                "fluid.posts.spacing_m",
                "gait.amplitude_deg",
                "gait.form"
            ]
        );
        let key = |name: &str| find(&keys, &Key::parse(name).unwrap()).unwrap();
        let amplitude = key("gait.amplitude_deg");
        assert_eq!(amplitude.description, "A, deg.");
        assert_eq!(amplitude.default, Some(serde_json::json!(55.0)));
        assert_eq!(amplitude.allowed().as_deref(), Some("(0, 80] deg"));
        assert_eq!(amplitude.never_free.as_deref(), Some("the gait is what experiments vary"));
        assert!(!amplitude.freeable());
        assert_eq!(amplitude.axis_name(), "amplitude A (deg)");
        assert_eq!(key("fluid.drag").axis_name(), "fluid.drag");
        assert_eq!(key("gait.form").kind, "one of: as_run, as_printed");
        assert!(key("fluid.drag").freeable() && key("fluid.drag").kind == "number");
        assert_eq!(key("fluid.lengths_m").kind, "list of 6 numbers");
        assert!(!key("fluid.lengths_m").freeable());
        assert_eq!(key("fluid.file").kind, "string (optional)");
        assert_eq!(key("fluid.count").kind, "integer");
        assert_eq!(key("fluid.count").never_free.as_deref(), Some("a count"));
        assert_eq!(key("fluid.lengths_m[2]").key.to_string(), "fluid.lengths_m");
        // An optional section's keys, as a present section's.
        assert_eq!(key("fluid.posts.spacing_m").allowed().as_deref(), Some("(0, 1] m"));
        assert!(key("fluid.posts.spacing_m").freeable());
    }
}
