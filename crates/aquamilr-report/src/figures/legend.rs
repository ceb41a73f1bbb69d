//! The legend, drawn in its own panel right of the plot so it never covers data.

use plotters::coord::Shift;
use plotters::element::DashedPathElement;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::markers::draw_marker_px;
use super::palette::Marker;
use super::style::{FONT, draw_failure};
use crate::error::ReportError;

/// What is drawn left of a legend entry's text.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Swatch {
    /// A line, with a marker on it or without.
    Line(RGBColor, Option<Marker>),
    /// A translucent filled band.
    Band(RGBColor),
    /// A short vertical tick (censoring marks).
    Tick(RGBColor),
    /// A filled box (bars).
    Box(RGBColor),
    /// A dashed line (reference levels).
    Dashed(RGBColor),
    /// No swatch: a note in grey.
    Note,
}

/// One legend line.
#[derive(Clone, Debug, PartialEq)]
pub struct LegendEntry {
    /// The text.
    pub label: String,
    /// What stands for the series.
    pub swatch: Swatch,
}

impl LegendEntry {
    /// An entry.
    pub fn new(label: impl Into<String>, swatch: Swatch) -> Self {
        Self { label: label.into(), swatch }
    }
}

/// Legend text size, px.
const TEXT_PX: u32 = 14;
/// Height of one entry, px.
pub const ENTRY_PX: u32 = 24;
/// Width of the swatch column, px.
const SWATCH_PX: i32 = 30;
/// Padding around the entries, px.
const PADDING_PX: i32 = 12;

/// The panel width the entries need, px (text width estimated for a sans-serif font).
pub fn legend_width_px(entries: &[LegendEntry]) -> u32 {
    let characters = entries.iter().map(|e| e.label.chars().count()).max().unwrap_or(0) as f64;
    let text_px = characters * 0.55 * TEXT_PX as f64;
    (text_px as u32 + SWATCH_PX as u32 + 3 * PADDING_PX as u32).clamp(150, 520)
}

/// The panel height the entries need, px.
pub fn legend_height_px(entries: &[LegendEntry]) -> u32 {
    entries.len() as u32 * ENTRY_PX + 2 * PADDING_PX as u32
}

/// Draws the entries top-down into `area`, inside a light frame.
pub fn draw_legend(
    area: &DrawingArea<SVGBackend, Shift>,
    entries: &[LegendEntry],
    path_for_errors: &std::path::Path,
) -> Result<(), ReportError> {
    if entries.is_empty() {
        return Ok(());
    }
    let fail = |message: String| draw_failure(path_for_errors, message);
    let (width, _) = area.dim_in_pixel();
    let height = legend_height_px(entries) as i32;
    area.draw(&Rectangle::new([(2, 0), (width as i32 - 4, height)], RGBColor(190, 190, 190).stroke_width(1)))
        .map_err(|e| fail(e.to_string()))?;
    let text = (FONT, TEXT_PX).into_font().color(&BLACK).pos(Pos::new(HPos::Left, VPos::Center));
    let note =
        (FONT, TEXT_PX).into_font().color(&RGBColor(90, 90, 90)).pos(Pos::new(HPos::Left, VPos::Center));
    for (k, entry) in entries.iter().enumerate() {
        let y = PADDING_PX + ENTRY_PX as i32 * k as i32 + ENTRY_PX as i32 / 2;
        let (x0, x1) = (PADDING_PX, PADDING_PX + SWATCH_PX - 6);
        let drawn = match entry.swatch {
            Swatch::Line(colour, marker) => area
                .draw(&PathElement::new(vec![(x0, y), (x1, y)], colour.stroke_width(2)))
                .map_err(|e| e.to_string())
                .and_then(|_| marker.map_or(Ok(()), |m| draw_marker_px(area, m, ((x0 + x1) / 2, y), colour))),
            Swatch::Band(colour) => {
                { area.draw(&Rectangle::new([(x0, y - 6), (x1, y + 6)], colour.mix(0.25).filled())) }
                    .map_err(|e| e.to_string())
            }
            Swatch::Tick(colour) => area
                .draw(&PathElement::new(
                    vec![((x0 + x1) / 2, y - 6), ((x0 + x1) / 2, y + 6)],
                    colour.stroke_width(2),
                ))
                .map_err(|e| e.to_string()),
            Swatch::Box(colour) => area
                .draw(&Rectangle::new([(x0 + 2, y - 7), (x1 - 2, y + 7)], colour.filled()))
                .map_err(|e| e.to_string()),
            Swatch::Dashed(colour) => area
                .draw(&DashedPathElement::new(vec![(x0, y), (x1, y)], 4, 3, colour.stroke_width(2)))
                .map_err(|e| e.to_string()),
            Swatch::Note => Ok(()),
        };
        drawn.map_err(fail)?;
        let (x, style) = match entry.swatch {
            Swatch::Note => (PADDING_PX, &note),
            _ => (PADDING_PX + SWATCH_PX, &text),
        };
        area.draw(&Text::new(entry.label.clone(), (x, y), style)).map_err(|e| fail(e.to_string()))?;
    }
    Ok(())
}
