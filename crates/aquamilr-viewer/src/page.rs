//! The replay page: one HTML file with its style, its script and its data inline, so it opens
//! from a disk, a mail or a browser without a network.

use crate::replay::Replay;

const HEAD: &str = include_str!("head.html");
const TEMPLATE: &str = include_str!("replay.html");
const STYLE: &str = include_str!("replay.css");
const SCRIPT: &str = include_str!("replay.js");

/// Text for HTML content and attribute values.
pub fn escape_html(text: &str) -> String {
    let mut escaped = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '&' => escaped.push_str("&amp;"),
            '<' => escaped.push_str("&lt;"),
            '>' => escaped.push_str("&gt;"),
            '"' => escaped.push_str("&quot;"),
            '\'' => escaped.push_str("&#39;"),
            other => escaped.push(other),
        }
    }
    escaped
}

/// `template` with each `{{NAME}}` replaced by its value, in one pass: a value is never
/// searched for markers, so data that happens to contain `{{SCRIPT}}` stays data.
pub fn fill(template: &str, values: &[(&str, &str)]) -> String {
    let mut page = String::with_capacity(template.len() + values.iter().map(|(_, v)| v.len()).sum::<usize>());
    let mut rest = template;
    while let Some(open) = rest.find("{{") {
        let close = rest[open..].find("}}").map(|k| open + k);
        let value = close.and_then(|close| values.iter().find(|(name, _)| *name == &rest[open + 2..close]));
        match (close, value) {
            (Some(close), Some((_, value))) => {
                page.push_str(&rest[..open]);
                page.push_str(value);
                rest = &rest[close + 2..];
            }
            _ => {
                page.push_str(&rest[..open + 2]);
                rest = &rest[open + 2..];
            }
        }
    }
    page.push_str(rest);
    page
}

/// JSON for a `<script type="application/json">` element: `<` is written `\u003c`, so no
/// string in the data (a scenario's description, say) can close the element.
pub fn script_json(value: &impl serde::Serialize) -> String {
    serde_json::to_string(value).expect("plain data always serializes").replace('<', "\\u003c")
}

/// A whole page: the one `<head>` of every page the viewer writes (`title`, escaped here, and
/// `style` inlined), then `body` with its `{{MARKERS}}` filled from `values`.
pub fn html_page(title: &str, style: &str, body: &str, values: &[(&str, &str)]) -> String {
    let head = fill(
        HEAD,
        &[("VERSION", env!("CARGO_PKG_VERSION")), ("TITLE", &escape_html(title)), ("STYLE", style)],
    );
    head + &fill(body, values)
}

/// The whole page of `replay`.
pub fn replay_html(replay: &Replay) -> String {
    let title = format!("{}: replay", replay.header.title);
    html_page(&title, STYLE, TEMPLATE, &[("DATA", &script_json(replay)), ("SCRIPT", SCRIPT)])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn markers_inside_values_are_left_alone() {
        let page = fill("<a>{{A}}</a><b>{{B}}</b>{{C}}", &[("A", "{{B}}"), ("B", "x")]);
        assert_eq!(page, "<a>{{B}}</a><b>x</b>{{C}}");
    }

    #[test]
    fn data_cannot_close_its_script_element() {
        let json = script_json(&serde_json::json!({"description": "</script><script>alert(1)"}));
        assert!(!json.contains('<'), "{json}");
        let back: serde_json::Value = serde_json::from_str(&json).unwrap();
        assert_eq!(back["description"], "</script><script>alert(1)");
        assert_eq!(escape_html("a<b & \"c\""), "a&lt;b &amp; &quot;c&quot;");
    }
}
