//! What every figure and its parts share: the font, the chart types drawn on SVG, and the error
//! of a figure that could not be drawn.

use std::path::Path;

use plotters::coord::cartesian::Cartesian2d;
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;

use crate::error::ReportError;

/// Font family of all text (resolved when rasterising).
pub const FONT: &str = "sans-serif";

/// The error of a figure that could not be drawn.
pub fn draw_failure(path: &Path, message: impl std::fmt::Display) -> ReportError {
    ReportError::Draw { path: path.to_path_buf(), message: message.to_string() }
}

/// A chart over coordinates `X` × `Y`, drawn on SVG.
pub type ChartOver<'a, 'b, X, Y> = ChartContext<'a, SVGBackend<'b>, Cartesian2d<X, Y>>;

/// A chart with numeric axes, drawn on SVG.
pub type Chart<'a, 'b> = ChartOver<'a, 'b, RangedCoordf64, RangedCoordf64>;
