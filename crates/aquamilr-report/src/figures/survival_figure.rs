//! `survival` (the paper's Fig. 4A): Kaplan–Meier survival against distance travelled, one
//! step line per configuration with its translucent Greenwood 95 % band and ticks where trials
//! were censored.

use std::path::Path;

use plotters::element::DashedPathElement;
use plotters::prelude::*;

use super::canvas::{Figure, PLOT_PX, chart_on, draw_failure, draw_mesh, framed_svg, padded_range};
use super::labels::settings_text;
use super::legend::{LegendEntry, Swatch};
use super::palette::{COLOUR_COUNT, colour};
use super::sweep_tables::{SurvivalCurve, SurvivalPoint};
use crate::error::ReportError;
use aquamilr_files::sweep_manifest::SweepManifest;

/// Half the height of a censoring tick, px.
const TICK_HALF_PX: i32 = 5;

/// Whether curve `index` is dashed: every other time the colours run out, so that no two
/// curves of the first twenty look alike.
fn dashed(index: usize) -> bool {
    (index / COLOUR_COUNT) % 2 == 1
}

/// The staircase through `(distance_m, level(point))`: flat until the next distance, then
/// a vertical step.
fn staircase(points: &[SurvivalPoint], level: impl Fn(&SurvivalPoint) -> f64) -> Vec<(f64, f64)> {
    let mut path = Vec::with_capacity(2 * points.len());
    for (k, point) in points.iter().enumerate() {
        if k > 0 {
            path.push((point.distance_m, level(&points[k - 1])));
        }
        path.push((point.distance_m, level(point)));
    }
    path
}

/// Whether a curve's band has any width (it has none while every trial is censored).
fn has_band(curve: &SurvivalCurve) -> bool {
    curve
        .points
        .iter()
        .any(|p| bound(p.survival_high_95, p.survival) - bound(p.survival_low_95, p.survival) > 1e-9)
}

/// A band bound, the survival itself where the bound is missing.
fn bound(value: f64, survival: f64) -> f64 {
    if value.is_finite() { value.clamp(0.0, 1.0) } else { survival }
}

/// The figure, or `None` when there is no curve.
pub fn survival_figure(
    manifest: &SweepManifest,
    curves: &[SurvivalCurve],
    path_for_errors: &Path,
) -> Result<Option<Figure>, ReportError> {
    if curves.is_empty() {
        return Ok(None);
    }
    let fail = |e: &dyn std::fmt::Display| draw_failure(path_for_errors, e);
    let mut legend: Vec<LegendEntry> = curves
        .iter()
        .enumerate()
        .map(|(i, c)| {
            let swatch = if dashed(i) { Swatch::Dashed(colour(i)) } else { Swatch::Line(colour(i), None) };
            LegendEntry::new(settings_text(&c.settings, "all trials"), swatch)
        })
        .collect();
    let grey = RGBColor(110, 110, 110);
    legend.push(LegendEntry::new("Greenwood 95 % band", Swatch::Band(grey)));
    if curves.iter().any(|c| c.points.iter().any(|p| p.censored > 0.0)) {
        legend.push(LegendEntry::new("censored (traversed, timeout)", Swatch::Tick(grey)));
    }
    if manifest.trials > 0 {
        legend.push(LegendEntry::new(format!("{} trials per configuration", manifest.trials), Swatch::Note));
    }
    let longest_m =
        padded_range(curves.iter().flat_map(|c| c.points.iter().map(|p| p.distance_m)), 0.0, 0.0, 0.0..1.0)
            .end
            .max(0.05);
    let title = format!("{}: survival against distance travelled", manifest.name);
    let svg = framed_svg(path_for_errors, &title, PLOT_PX, &legend, |area| {
        let mut chart = chart_on(area, 0.0..longest_m * 1.04, 0.0..1.04, path_for_errors)?;
        draw_mesh(&mut chart, "distance travelled (m)", "survival probability", path_for_errors)?;
        // Overlapping bands add up: the more curves have a band, the fainter each.
        let banded = curves.iter().filter(|c| has_band(c)).count().max(1);
        let band_opacity = (0.36 / banded as f64).clamp(0.035, 0.18);
        for (i, curve) in curves.iter().enumerate() {
            let mut band = staircase(&curve.points, |p| bound(p.survival_high_95, p.survival));
            let mut lower = staircase(&curve.points, |p| bound(p.survival_low_95, p.survival));
            lower.reverse();
            band.extend(lower);
            chart
                .draw_series(std::iter::once(Polygon::new(band, colour(i).mix(band_opacity).filled())))
                .map_err(|e| fail(&e))?;
        }
        for (i, curve) in curves.iter().enumerate() {
            let line = staircase(&curve.points, |p| p.survival);
            let style = colour(i).stroke_width(2);
            if dashed(i) {
                chart
                    .draw_series(std::iter::once(DashedPathElement::new(line, 8, 4, style)))
                    .map_err(|e| fail(&e))?;
            } else {
                chart.draw_series(std::iter::once(PathElement::new(line, style))).map_err(|e| fail(&e))?;
            }
            let ticks = curve.points.iter().filter(|p| p.censored > 0.0).map(|p| {
                EmptyElement::at((p.distance_m, p.survival))
                    + PathElement::new(vec![(0, -TICK_HALF_PX), (0, TICK_HALF_PX)], colour(i).stroke_width(2))
            });
            chart.draw_series(ticks).map_err(|e| fail(&e))?;
        }
        Ok(())
    })?;
    Ok(Some(Figure { name: "survival".into(), svg }))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn point(distance_m: f64, survival: f64) -> SurvivalPoint {
        SurvivalPoint {
            distance_m,
            censored: 0.0,
            survival,
            survival_low_95: f64::NAN,
            survival_high_95: 1.0,
        }
    }

    #[test]
    fn staircase_holds_each_level_until_the_next_distance() {
        let points = [point(0.0, 1.0), point(0.5, 0.5), point(1.0, 0.25)];
        let path = staircase(&points, |p| p.survival);
        assert_eq!(path, vec![(0.0, 1.0), (0.5, 1.0), (0.5, 0.5), (1.0, 0.5), (1.0, 0.25)]);
        assert_eq!(bound(f64::NAN, 0.5), 0.5);
        assert_eq!(bound(1.2, 0.5), 1.0);
    }
}
