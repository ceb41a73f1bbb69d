//! The frame every figure shares: a title across the top, the plot, a legend panel on the
//! right; plus the fonts, grid colours, tick labels and axis ranges all figures use.

use std::ops::Range;
use std::path::Path;

use plotters::coord::Shift;
use plotters::coord::ranged1d::AsRangedCoord;
use plotters::prelude::*;

use super::labels::number_text;
use super::legend::{LegendEntry, draw_legend, legend_height_px, legend_width_px};
pub use super::style::{Chart, ChartOver, FONT, draw_failure};
use crate::error::ReportError;

/// Size of the title, px.
pub const TITLE_PX: u32 = 20;
/// Size of axis names, px.
pub const AXIS_NAME_PX: u32 = 16;
/// Size of tick labels, px.
pub const TICK_PX: u32 = 13;
/// Default plot size (without the legend), px.
pub const PLOT_PX: (u32, u32) = (720, 520);
/// Height of the title band, px.
const TITLE_BAND_PX: u32 = 44;
/// Grid lines at labelled ticks.
pub const GRID_BOLD: RGBColor = RGBColor(215, 215, 215);
/// Grid lines between labelled ticks.
pub const GRID_LIGHT: RGBColor = RGBColor(240, 240, 240);

/// A figure drawn in memory: its file stem and its SVG text.
#[derive(Clone, Debug, PartialEq)]
pub struct Figure {
    /// File name without extension (`survival`, `success_compliance.g`, ...).
    pub name: String,
    /// The SVG document.
    pub svg: String,
}

/// A tick label: the value the short way.
pub fn tick_text(value: &f64) -> String {
    number_text(*value)
}

/// The range spanning `values` (finite ones) with `pad` of the span added on each side;
/// `fallback` when there is no finite value, widened by ±`min_half_width` when all are equal.
pub fn padded_range(
    values: impl IntoIterator<Item = f64>,
    pad: f64,
    min_half_width: f64,
    fallback: Range<f64>,
) -> Range<f64> {
    let (low, high) = values
        .into_iter()
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| (lo.min(v), hi.max(v)));
    if low > high {
        return fallback;
    }
    if high - low < 1e-12 {
        return low - min_half_width..high + min_half_width;
    }
    let margin = (high - low) * pad;
    low - margin..high + margin
}

/// Draws a figure: the title across the top, `draw_plot` into the plot area, and the legend
/// (if any entries) in a panel to the right, its height grown to fit them all; the plot is
/// widened when the title needs more room.
pub fn framed_svg(
    path_for_errors: &Path,
    title: &str,
    plot_px: (u32, u32),
    legend: &[LegendEntry],
    draw_plot: impl FnOnce(&DrawingArea<SVGBackend, Shift>) -> Result<(), ReportError>,
) -> Result<String, ReportError> {
    let fail = |e: &dyn std::fmt::Display| draw_failure(path_for_errors, e);
    let legend_px = if legend.is_empty() { 0 } else { legend_width_px(legend) };
    let title_px = (title.chars().count() as f64 * 0.6 * TITLE_PX as f64) as u32 + 40;
    let width = (plot_px.0 + legend_px).max(title_px);
    let height = TITLE_BAND_PX + plot_px.1.max(legend_height_px(legend) + 20);
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (width, height)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| fail(&e))?;
        let body = root.titled(title, (FONT, TITLE_PX).into_font().color(&BLACK)).map_err(|e| fail(&e))?;
        let (plot, side) = body.split_horizontally(width - legend_px);
        draw_plot(&plot)?;
        if !legend.is_empty() {
            draw_legend(&side.margin(16, 0, 0, 8), legend, path_for_errors)?;
        }
        root.present().map_err(|e| fail(&e))?;
    }
    Ok(svg)
}

/// A chart over `x` × `y` in `area`, with room for tick labels and axis names.
pub fn chart_on<'a, 'b>(
    area: &'a DrawingArea<SVGBackend<'b>, Shift>,
    x: Range<f64>,
    y: Range<f64>,
    path_for_errors: &Path,
) -> Result<Chart<'a, 'b>, ReportError> {
    chart_with(area, x, y, path_for_errors)
}

/// As [`chart_on`], for any coordinates (a log axis, say).
pub fn chart_with<'a, 'b, X: AsRangedCoord, Y: AsRangedCoord>(
    area: &'a DrawingArea<SVGBackend<'b>, Shift>,
    x: X,
    y: Y,
    path_for_errors: &Path,
) -> Result<ChartOver<'a, 'b, X::CoordDescType, Y::CoordDescType>, ReportError> {
    ChartBuilder::on(area)
        .margin_top(8)
        .margin_right(24)
        .margin_left(8)
        .margin_bottom(4)
        .x_label_area_size(52)
        .y_label_area_size(68)
        .build_cartesian_2d(x, y)
        .map_err(|e| draw_failure(path_for_errors, e))
}

/// Draws the grid, ticks and axis names of `chart`.
pub fn draw_mesh(
    chart: &mut Chart,
    x_name: &str,
    y_name: &str,
    path_for_errors: &Path,
) -> Result<(), ReportError> {
    chart
        .configure_mesh()
        .x_desc(x_name)
        .y_desc(y_name)
        .axis_desc_style((FONT, AXIS_NAME_PX))
        .label_style((FONT, TICK_PX))
        .x_label_formatter(&tick_text)
        .y_label_formatter(&tick_text)
        .bold_line_style(GRID_BOLD)
        .light_line_style(GRID_LIGHT)
        .max_light_lines(1)
        .draw()
        .map_err(|e| draw_failure(path_for_errors, e))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ranges_pad_the_data_and_never_collapse() {
        let range = padded_range([0.0, 2.0], 0.1, 0.5, 0.0..1.0);
        assert!((range.start + 0.2).abs() < 1e-12 && (range.end - 2.2).abs() < 1e-12);
        assert_eq!(padded_range([0.5, 0.5], 0.1, 0.25, 0.0..1.0), 0.25..0.75);
        assert_eq!(padded_range([f64::NAN], 0.1, 0.5, 0.0..1.0), 0.0..1.0);
    }
}
