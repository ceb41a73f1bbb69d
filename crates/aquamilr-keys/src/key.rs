//! A dotted key (`gait.amplitude_deg`, `compliance.g[2]`): parsed once, then used to read and
//! write a scenario document and to name what is wrong in it.

use std::fmt;

use serde_json::Value;

use crate::error::KeyError;

/// One step of a key: a field of an object or an element of a list.
#[derive(Clone, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Part {
    /// `name` in `a.name`.
    Field(String),
    /// `k` in `a[k]`.
    Index(usize),
}

/// A path into a scenario document: fields joined by dots, list elements in brackets.
#[derive(Clone, Debug, Default, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct Key {
    parts: Vec<Part>,
}

impl Key {
    /// The document itself (the empty key).
    pub fn root() -> Self {
        Self::default()
    }

    /// Parses `text`: fields joined by dots, each optionally followed by `[k]` indices
    /// (`lattice.posts[3][0]`). An empty field or a malformed index is refused.
    pub fn parse(text: &str) -> Result<Self, KeyError> {
        let fail = |message: &str| KeyError::new(text, message);
        let mut parts = Vec::new();
        for field in text.split('.') {
            let (name, mut rest) = field.split_at(field.find('[').unwrap_or(field.len()));
            if name.is_empty() {
                return Err(fail("the key has an empty part; use a dotted path such as compliance.g"));
            }
            parts.push(Part::Field(name.to_string()));
            while !rest.is_empty() {
                let close = rest.find(']').ok_or_else(|| fail("an index has no closing ]"))?;
                let index = rest[1..close]
                    .parse::<usize>()
                    .map_err(|_| fail("an index must be a whole number, as in compliance.g[2]"))?;
                parts.push(Part::Index(index));
                rest = &rest[close + 1..];
                if !rest.is_empty() && !rest.starts_with('[') {
                    return Err(fail("an index must end its part, as in lattice.posts[3][0]"));
                }
            }
        }
        Ok(Self { parts })
    }

    /// The steps of the key.
    pub fn parts(&self) -> &[Part] {
        &self.parts
    }

    /// Whether this is the document itself.
    pub fn is_root(&self) -> bool {
        self.parts.is_empty()
    }

    /// This key followed by field `name`.
    pub fn field(&self, name: &str) -> Self {
        let mut parts = self.parts.clone();
        parts.push(Part::Field(name.to_string()));
        Self { parts }
    }

    /// This key followed by index `index`.
    pub fn index(&self, index: usize) -> Self {
        let mut parts = self.parts.clone();
        parts.push(Part::Index(index));
        Self { parts }
    }

    /// This key without its list indices (`compliance.g[2]` is `compliance.g`): the key of the
    /// setting an element belongs to.
    pub fn setting(&self) -> Self {
        Self { parts: self.parts.iter().filter(|part| matches!(part, Part::Field(_))).cloned().collect() }
    }

    /// Whether `prefix` is this key or a section that holds it (`gait` holds `gait.spatial_freq`).
    pub fn starts_with(&self, prefix: &Key) -> bool {
        self.parts.starts_with(&prefix.parts)
    }

    /// The first field: the section (`gait`, `lattice`, ...), if any.
    pub fn section(&self) -> Option<&str> {
        match self.parts.first() {
            Some(Part::Field(name)) => Some(name),
            _ => None,
        }
    }

    /// The last field's name (`amplitude_deg` of `gait.amplitude_deg`), if any.
    pub fn name(&self) -> Option<&str> {
        self.parts.iter().rev().find_map(|part| match part {
            Part::Field(name) => Some(name.as_str()),
            Part::Index(_) => None,
        })
    }

    /// The value at this key of `document`, if there is one.
    pub fn get<'a>(&self, document: &'a Value) -> Option<&'a Value> {
        self.parts.iter().try_fold(document, |node, part| match part {
            Part::Field(name) => node.get(name),
            Part::Index(index) => node.get(*index),
        })
    }

    /// The number at this key of `document`, if there is one.
    pub fn number(&self, document: &Value) -> Option<f64> {
        self.get(document)?.as_f64()
    }

    /// Sets `value` at this key of `document`, creating objects along the way (a list element
    /// must exist). A key whose owner is not an object (or not a list) is refused, naming it;
    /// a field the settings do not have is left for their parse to name.
    pub fn set(&self, document: &mut Value, value: Value) -> Result<(), KeyError> {
        let Some((last, path)) = self.parts.split_last() else {
            *document = value;
            return Ok(());
        };
        let mut node = document;
        let mut here = Key::root();
        for part in path {
            node = step_mut(node, part, &here, self)?;
            here.parts.push(part.clone());
        }
        match last {
            Part::Field(name) => {
                let object = node.as_object_mut().ok_or_else(|| not_an_object(&here, name, self))?;
                object.insert(name.clone(), value);
            }
            Part::Index(index) => {
                let length = node.as_array().map(Vec::len);
                let slot = node.get_mut(*index).ok_or_else(|| no_element(&here, *index, length, self))?;
                *slot = value;
            }
        }
        Ok(())
    }

    /// Every leaf of `document` (a value that is not an object) with its key, sorted by key.
    /// Lists are leaves: `compliance.g = [1, 1, 0.5, 1, 1]` is one.
    pub fn leaves(document: &Value) -> Vec<(Key, Value)> {
        fn walk(node: &Value, key: Key, out: &mut Vec<(Key, Value)>) {
            match node {
                Value::Object(object) => {
                    for (name, child) in object {
                        walk(child, key.field(name), out);
                    }
                }
                other => out.push((key, other.clone())),
            }
        }
        let mut out = Vec::new();
        if document.is_object() {
            walk(document, Key::root(), &mut out);
        }
        out.sort_by(|a, b| a.0.cmp(&b.0));
        out
    }
}

fn step_mut<'a>(node: &'a mut Value, part: &Part, here: &Key, key: &Key) -> Result<&'a mut Value, KeyError> {
    match part {
        Part::Field(name) => {
            let object = node.as_object_mut().ok_or_else(|| not_an_object(here, name, key))?;
            Ok(object.entry(name.clone()).or_insert_with(|| Value::Object(Default::default())))
        }
        Part::Index(index) => {
            let length = node.as_array().map(Vec::len);
            node.get_mut(*index).ok_or_else(|| no_element(here, *index, length, key))
        }
    }
}

fn not_an_object(here: &Key, name: &str, key: &Key) -> KeyError {
    let owner = if here.is_root() { "the scenario".to_string() } else { here.to_string() };
    KeyError::new(key.to_string(), format!("{owner} is not an object, so it has no key {name}"))
}

fn no_element(here: &Key, index: usize, length: Option<usize>, key: &Key) -> KeyError {
    let message = match length {
        Some(length) => format!("{here} has {length} elements, so it has no element [{index}]"),
        None => format!("{here} is not a list, so it has no element [{index}]"),
    };
    KeyError::new(key.to_string(), message)
}

impl fmt::Display for Key {
    fn fmt(&self, formatter: &mut fmt::Formatter<'_>) -> fmt::Result {
        for (k, part) in self.parts.iter().enumerate() {
            match part {
                Part::Field(name) if k == 0 => write!(formatter, "{name}")?,
                Part::Field(name) => write!(formatter, ".{name}")?,
                Part::Index(index) => write!(formatter, "[{index}]")?,
            }
        }
        Ok(())
    }
}

impl std::str::FromStr for Key {
    type Err = KeyError;

    fn from_str(text: &str) -> Result<Self, KeyError> {
        Key::parse(text)
    }
}

impl serde::Serialize for Key {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        serializer.collect_str(self)
    }
}

impl<'de> serde::Deserialize<'de> for Key {
    fn deserialize<D: serde::Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        let text = String::deserialize(deserializer)?;
        Key::parse(&text).map_err(serde::de::Error::custom)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    #[test]
    fn keys_parse_and_print_back() {
        for text in ["gait.amplitude_deg", "compliance.g[2]", "lattice.posts[3][0]", "name"] {
            assert_eq!(Key::parse(text).unwrap().to_string(), text);
        }
        let key = Key::parse("lattice.posts[3][0]").unwrap();
        assert_eq!(key.parts()[2], Part::Index(3));
        assert_eq!(key.setting().to_string(), "lattice.posts");
        assert_eq!(key.section(), Some("lattice"));
        assert_eq!(key.name(), Some("posts"));
        for bad in ["gait..x", "", ".a", "a[x]", "a[1", "a[1]b"] {
            assert!(Key::parse(bad).is_err(), "{bad}");
        }
    }

    #[test]
    fn set_creates_sections_and_names_a_non_object_owner() {
        let mut document = json!({"gait": {"amplitude_deg": 55}});
        Key::parse("gait.amplitude_deg").unwrap().set(&mut document, json!(40)).unwrap();
        Key::parse("lattice.layout").unwrap().set(&mut document, json!("none")).unwrap();
        assert_eq!(document, json!({"gait": {"amplitude_deg": 40}, "lattice": {"layout": "none"}}));
        let error = Key::parse("gait.amplitude_deg.x").unwrap().set(&mut document, json!(1)).unwrap_err();
        assert_eq!(error.key, "gait.amplitude_deg.x");
        assert!(error.message.contains("gait.amplitude_deg is not an object"), "{error}");
        let error = Key::parse("gait").unwrap().set(&mut json!([1]), json!(1)).unwrap_err();
        assert!(error.message.contains("the scenario is not an object"), "{error}");
        let mut listed = json!({"compliance": {"g": [1, 1, 1, 1, 1]}});
        Key::parse("compliance.g[2]").unwrap().set(&mut listed, json!(0.5)).unwrap();
        assert_eq!(listed["compliance"]["g"][2], 0.5);
        let error = Key::parse("compliance.g[7]").unwrap().set(&mut listed, json!(0.5)).unwrap_err();
        assert!(error.message.contains("5 elements"), "{error}");
    }

    #[test]
    fn get_and_leaves_read_what_set_wrote() {
        let document = json!({"b": {"y": 2, "x": [1, 2]}, "a": 1});
        assert_eq!(Key::parse("b.x[1]").unwrap().number(&document), Some(2.0));
        assert_eq!(Key::parse("b.z").unwrap().get(&document), None);
        let leaves: Vec<String> = Key::leaves(&document).iter().map(|(k, _)| k.to_string()).collect();
        assert_eq!(leaves, ["a", "b.x", "b.y"]);
    }
}
