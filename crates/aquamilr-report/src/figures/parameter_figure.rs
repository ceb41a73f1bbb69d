//! `success_<key>` (the paper's Figs. 5 and 6A) and `speed_<key>` (Fig. 6B): a measure of each
//! configuration against one numeric varied key, with error bars, one series per value of the
//! other varied keys.

use std::path::Path;

use plotters::prelude::*;

use super::canvas::{Figure, PLOT_PX, chart_on, draw_failure, draw_mesh, framed_svg, padded_range};
use super::labels::{axis_name, compare_settings, settings_text};
use super::legend::{LegendEntry, Swatch};
use super::markers::draw_markers;
use super::palette::{colour, marker};
use super::sweep_tables::SummaryRow;
use crate::error::ReportError;
use aquamilr_files::sweep_manifest::{Setting, SweepManifest};

/// Half the width of an error bar's cap, px.
const CAP_HALF_PX: i32 = 5;

/// What is plotted against the key.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Measure {
    /// Fraction of trials that traversed, with the Wilson 95 % interval.
    Success,
    /// Mean speed, m/s, ± one standard deviation over trials.
    Speed,
}

impl Measure {
    /// The start of the figure's file name (`success`, `speed`).
    pub fn file_prefix(self) -> &'static str {
        match self {
            Self::Success => "success",
            Self::Speed => "speed",
        }
    }

    fn axis_name(self) -> &'static str {
        match self {
            Self::Success => "success rate (fraction traversed)",
            Self::Speed => "mean speed (m/s)",
        }
    }

    fn error_bar_note(self) -> &'static str {
        match self {
            Self::Success => "error bars: Wilson 95 % interval",
            Self::Speed => "error bars: ± 1 sd over trials",
        }
    }

    /// (low, value, high) of a row; missing bounds collapse onto the value.
    fn interval(self, row: &SummaryRow) -> (f64, f64, f64) {
        let or = |bound: f64, value: f64| if bound.is_finite() { bound } else { value };
        match self {
            Self::Success => {
                let value = row.success_rate;
                (or(row.success_low_95, value), value, or(row.success_high_95, value))
            }
            Self::Speed => {
                let (value, sd) = (row.mean_speed_m_s, row.sd_speed_m_s);
                let sd = if sd.is_finite() { sd } else { 0.0 };
                (value - sd, value, value + sd)
            }
        }
    }
}

/// The varied keys whose value is a number in every row, in the sweep's order.
pub fn numeric_keys(manifest: &SweepManifest, rows: &[SummaryRow]) -> Vec<String> {
    manifest
        .varied_keys
        .iter()
        .enumerate()
        .filter(|&(k, _)| !rows.is_empty() && rows.iter().all(|row| row.settings[k].value.as_f64().is_some()))
        .map(|(_, key)| key.clone())
        .collect()
}

/// One series: the other keys' values and the points `(x, low, value, high)`, sorted by x.
struct Series {
    others: Vec<Setting>,
    points: Vec<(f64, f64, f64, f64)>,
}

fn series_of(rows: &[SummaryRow], key: &str, measure: Measure) -> Vec<Series> {
    let mut series: Vec<Series> = Vec::new();
    for row in rows {
        let Some(x) = row.settings.iter().find(|s| s.key == key).and_then(|s| s.value.as_f64()) else {
            continue;
        };
        let (low, value, high) = measure.interval(row);
        if !(x.is_finite() && value.is_finite()) {
            continue;
        }
        let others: Vec<Setting> = row.settings.iter().filter(|s| s.key != key).cloned().collect();
        match series.iter_mut().find(|s| s.others == others) {
            Some(existing) => existing.points.push((x, low, value, high)),
            None => series.push(Series { others, points: vec![(x, low, value, high)] }),
        }
    }
    series.sort_by(|a, b| compare_settings(&a.others, &b.others));
    for s in &mut series {
        s.points.sort_by(|a, b| a.0.total_cmp(&b.0));
    }
    series
}

/// The figure of `measure` against `key`, or `None` when no row has a finite value for it.
pub fn parameter_figure(
    manifest: &SweepManifest,
    rows: &[SummaryRow],
    key: &str,
    measure: Measure,
    path_for_errors: &Path,
) -> Result<Option<Figure>, ReportError> {
    let series = series_of(rows, key, measure);
    if series.is_empty() {
        return Ok(None);
    }
    let fail = |e: &dyn std::fmt::Display| draw_failure(path_for_errors, e);
    let xs: Vec<f64> = series.iter().flat_map(|s| s.points.iter().map(|p| p.0)).collect();
    let lone_x = xs[0];
    let half_width = if lone_x == 0.0 { 0.5 } else { lone_x.abs() * 0.25 };
    let x_range = padded_range(xs.iter().copied(), 0.08, half_width, 0.0..1.0);
    let dodge = 0.012 * (x_range.end - x_range.start);
    let y_range = match measure {
        Measure::Success => -0.03..1.05,
        Measure::Speed => {
            let bounds = series.iter().flat_map(|s| s.points.iter().flat_map(|p| [p.1, p.3]));
            let span = padded_range(bounds.chain([0.0]), 0.0, 0.0, 0.0..0.1);
            let top = if span.end > 0.0 { span.end * 1.1 } else { 0.1 };
            span.start.min(0.0) * 1.1..top
        }
    };
    let mut legend: Vec<LegendEntry> = series
        .iter()
        .enumerate()
        .map(|(i, s)| {
            let label = settings_text(&s.others, measure.axis_name());
            LegendEntry::new(label, Swatch::Line(colour(i), Some(marker(i))))
        })
        .collect();
    legend.push(LegendEntry::new(measure.error_bar_note(), Swatch::Note));
    if manifest.trials > 0 {
        legend.push(LegendEntry::new(format!("{} trials per point", manifest.trials), Swatch::Note));
    }
    let x_name = axis_name(key);
    let title = format!("{}: {} against {}", manifest.name, measure.axis_name(), x_name);
    let svg = framed_svg(path_for_errors, &title, PLOT_PX, &legend, |area| {
        let mut chart = chart_on(area, x_range.clone(), y_range.clone(), path_for_errors)?;
        draw_mesh(&mut chart, &x_name, measure.axis_name(), path_for_errors)?;
        for (i, s) in series.iter().enumerate() {
            let shift = dodge * (i as f64 - (series.len() as f64 - 1.0) / 2.0);
            let points: Vec<(f64, f64)> = s.points.iter().map(|p| (p.0 + shift, p.2)).collect();
            let style = colour(i).stroke_width(2);
            chart
                .draw_series(std::iter::once(PathElement::new(points.clone(), style)))
                .map_err(|e| fail(&e))?;
            let bar_style = colour(i).stroke_width(1);
            let bars = s.points.iter().map(|&(x, low, _, high)| {
                PathElement::new(vec![(x + shift, low), (x + shift, high)], bar_style)
            });
            chart.draw_series(bars).map_err(|e| fail(&e))?;
            let caps =
                s.points.iter().flat_map(|&(x, low, _, high)| [(x + shift, low), (x + shift, high)]).map(
                    |end| {
                        EmptyElement::at(end)
                            + PathElement::new(vec![(-CAP_HALF_PX, 0), (CAP_HALF_PX, 0)], bar_style)
                    },
                );
            chart.draw_series(caps).map_err(|e| fail(&e))?;
            draw_markers(&mut chart, marker(i), &points, colour(i)).map_err(|e| fail(&e))?;
        }
        Ok(())
    })?;
    Ok(Some(Figure { name: format!("{}_{key}", measure.file_prefix()), svg }))
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    fn row(xi: f64, g: f64, rate: f64) -> SummaryRow {
        SummaryRow {
            settings: vec![
                Setting { key: "gait.spatial_freq".into(), value: json!(xi) },
                Setting { key: "compliance.g".into(), value: json!(g) },
            ],
            trials: 10.0,
            success_rate: rate,
            success_low_95: f64::NAN,
            success_high_95: 1.0,
            mean_speed_m_s: 0.02,
            sd_speed_m_s: f64::NAN,
        }
    }

    #[test]
    fn one_series_per_value_of_the_other_key_sorted() {
        let rows = [row(0.9, 1.0, 0.5), row(0.6, 1.0, 1.0), row(0.6, 0.0, 0.2), row(0.9, 0.0, 0.0)];
        let series = series_of(&rows, "gait.spatial_freq", Measure::Success);
        assert_eq!(series.len(), 2);
        assert_eq!(series[0].others[0].value, json!(0.0));
        assert_eq!(series[1].points, vec![(0.6, 1.0, 1.0, 1.0), (0.9, 0.5, 0.5, 1.0)]);
        let speeds = series_of(&rows, "compliance.g", Measure::Speed);
        assert_eq!(speeds[0].points[0], (0.0, 0.02, 0.02, 0.02));
    }
}
