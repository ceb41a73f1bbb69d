//! The key reference as Markdown, from the catalogue alone: one section per part of the
//! settings, each a table of its keys (kind, default, allowed values with the unit, whether a
//! calibration may free the key or why not, and the key's doc comment). `docs/scenario-keys.md`
//! is this page for the scenario.

use std::collections::BTreeMap;
use std::fmt::Write;

use serde_json::Value;

use crate::catalogue::KeyInfo;

/// The heading of the keys that belong to no section (`name`, `description`).
const TOP_LEVEL: &str = "Top level";

/// The reference page of `keys`: `title_intro` (the page's title and opening paragraphs, as
/// Markdown), a line of links to the sections, then the top-level keys and every section in
/// alphabetical order, each key a row sorted by key. A reason that holds every key of a section
/// against being freed is said once, under the section's heading.
pub fn key_reference(title_intro: &str, keys: &[KeyInfo]) -> String {
    let mut top_level: Vec<&KeyInfo> = Vec::new();
    let mut sections: BTreeMap<&str, Vec<&KeyInfo>> = BTreeMap::new();
    for info in keys {
        match info.key.section() {
            Some(section) if info.key.parts().len() > 1 => sections.entry(section).or_default().push(info),
            _ => top_level.push(info),
        }
    }
    let mut groups: Vec<(&str, Vec<&KeyInfo>)> = Vec::new();
    if !top_level.is_empty() {
        groups.push((TOP_LEVEL, top_level));
    }
    groups.extend(sections);
    for (_, group) in &mut groups {
        group.sort_by(|a, b| a.key.cmp(&b.key));
    }

    let mut page = title_intro.trim_end().to_string();
    page.push_str("\n\n");
    let links: Vec<String> = groups.iter().map(|(name, _)| format!("[{name}](#{})", anchor(name))).collect();
    let _ = writeln!(page, "Sections: {}.", links.join(", "));
    for (name, group) in &groups {
        let _ = write!(page, "\n## {name}\n\n");
        let shared = shared_reason(group);
        if let Some(reason) = shared {
            let _ =
                writeln!(page, "A calibration never frees a key of this section: {}.\n", sentence(reason));
        }
        page.push_str("| key | kind | default | allowed | calibration may free it | description |\n");
        page.push_str("| --- | --- | --- | --- | --- | --- |\n");
        for info in group {
            let _ = writeln!(
                page,
                "| `{}` | {} | {} | {} | {} | {} |",
                cell(&info.key.to_string()),
                cell(&info.kind),
                default_cell(info.default.as_ref()),
                cell(&allowed(info)),
                cell(&freedom(info, shared.is_some())),
                cell(&info.description),
            );
        }
    }
    page
}

/// The reason every key of `group` gives against being freed, if they all give the same one.
fn shared_reason<'a>(group: &[&'a KeyInfo]) -> Option<&'a str> {
    let first = group.first()?.never_free.as_deref()?;
    group.iter().all(|info| info.never_free.as_deref() == Some(first)).then_some(first)
}

/// The allowed values with their unit; the unit alone where no range is declared.
fn allowed(info: &KeyInfo) -> String {
    match (info.allowed(), info.unit.is_empty()) {
        (Some(range), _) => range,
        (None, false) => format!("in {}", info.unit),
        (None, true) => String::new(),
    }
}

/// Whether a calibration may free the key, or why not (`no, see above` when the section says).
fn freedom(info: &KeyInfo, said_above: bool) -> String {
    match &info.never_free {
        Some(_) if said_above => "no, see above".to_string(),
        Some(reason) => format!("no: {reason}"),
        None if info.numeric => "yes".to_string(),
        None => "no: not a single number".to_string(),
    }
}

/// The default as JSON in a code span; empty when the settings declare none.
fn default_cell(default: Option<&Value>) -> String {
    default.map_or_else(String::new, |value| format!("`{}`", cell(&value.to_string())))
}

/// `text` as one table cell: whitespace runs (line breaks of a doc comment) become one space,
/// and a `|` is escaped so that it does not end the cell.
fn cell(text: &str) -> String {
    text.split_whitespace().collect::<Vec<_>>().join(" ").replace('|', "\\|")
}

/// `text` without a full stop at its end, to end a sentence of the page's own.
fn sentence(text: &str) -> String {
    cell(text).trim_end_matches('.').to_string()
}

/// The anchor a Markdown renderer (GitHub's) gives the heading `text`: lower case, spaces as
/// `-`, other punctuation dropped.
fn anchor(text: &str) -> String {
    text.chars()
        .filter_map(|c| match c {
            ' ' => Some('-'),
            c if c.is_alphanumeric() || c == '-' || c == '_' => Some(c.to_ascii_lowercase()),
            _ => None,
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::key::Key;
    use crate::range::Range;

    fn info(key: &str, description: &str, default: Value) -> KeyInfo {
        KeyInfo {
            key: Key::parse(key).unwrap(),
            description: description.to_string(),
            default: Some(default),
            kind: "number".to_string(),
            range: None,
            unit: String::new(),
            never_free: None,
            numeric: true,
            symbol: None,
            quantity: None,
        }
    }

    /// A small catalogue, out of order: a top-level name, a section whose keys share a reason
    /// against freeing, and one whose keys differ (free, a reason of its own, a list).
    fn catalogue() -> Vec<KeyInfo> {
        let never = |mut key: KeyInfo, why: &str| {
            key.never_free = Some(why.to_string());
            key
        };
        let mut amplitude = info("gait.amplitude_deg", "A, deg\n(paper: 55).", serde_json::json!(55.0));
        amplitude.range = Some(Range::parse("(0, 80]").unwrap());
        amplitude.unit = "deg".to_string();
        let mut lengths = info("body.length_m", "Lengths | head first.", serde_json::json!([0.11, 0.11]));
        lengths.kind = "list of 2 numbers".to_string();
        lengths.numeric = false;
        lengths.unit = "m".to_string();
        let mut drag = info("fluid.drag", "Drag.", serde_json::json!(1.1));
        drag.range = Some(Range::parse("[0, inf)").unwrap());
        let mut name = info("name", "A name.", serde_json::json!(""));
        name.kind = "string".to_string();
        name.numeric = false;
        vec![
            never(amplitude, "the gait is what experiments vary."),
            never(
                info("gait.spatial_freq", "xi.", serde_json::json!(0.6)),
                "the gait is what experiments vary.",
            ),
            drag,
            never(info("fluid.density", "Water.", serde_json::json!(1000.0)), "water is water"),
            lengths,
            never(name, "a name is not a physical quantity"),
        ]
    }

    #[test]
    fn the_reference_has_a_table_per_section_with_shared_reasons_said_once() {
        let page = key_reference("# Keys\n\nEvery key.\n", &catalogue());
        let expected = "\
# Keys

Every key.

Sections: [Top level](#top-level), [body](#body), [fluid](#fluid), [gait](#gait).

## Top level

A calibration never frees a key of this section: a name is not a physical quantity.

| key | kind | default | allowed | calibration may free it | description |
| --- | --- | --- | --- | --- | --- |
| `name` | string | `\"\"` |  | no, see above | A name. |

## body

| key | kind | default | allowed | calibration may free it | description |
| --- | --- | --- | --- | --- | --- |
| `body.length_m` | list of 2 numbers | `[0.11,0.11]` | in m | no: not a single number | Lengths \\| head first. |

## fluid

| key | kind | default | allowed | calibration may free it | description |
| --- | --- | --- | --- | --- | --- |
| `fluid.density` | number | `1000.0` |  | no: water is water | Water. |
| `fluid.drag` | number | `1.1` | >= 0 | yes | Drag. |

## gait

A calibration never frees a key of this section: the gait is what experiments vary.

| key | kind | default | allowed | calibration may free it | description |
| --- | --- | --- | --- | --- | --- |
| `gait.amplitude_deg` | number | `55.0` | (0, 80] deg | no, see above | A, deg (paper: 55). |
| `gait.spatial_freq` | number | `0.6` |  | no, see above | xi. |
";
        assert_eq!(page, expected, "got:\n{page}");
    }

    #[test]
    fn cells_keep_one_line_and_escape_pipes() {
        assert_eq!(cell("a |b\n  c"), "a \\|b c");
        assert_eq!(sentence("why.  "), "why");
        assert_eq!(anchor("Top level"), "top-level");
        assert_eq!(default_cell(None), "");
        assert_eq!(default_cell(Some(&serde_json::json!("present_load"))), "`\"present_load\"`");
    }
}
