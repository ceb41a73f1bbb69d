//! `g_average_<index>` (the paper's Fig. 8D): the time-averaged G of each joint in trial 0 of
//! a feedback configuration, one bar per joint from head to tail, with the base G dashed.

use std::path::Path;

use plotters::element::DashedPathElement;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::canvas::{
    AXIS_NAME_PX, FONT, Figure, GRID_BOLD, GRID_LIGHT, TICK_PX, chart_on, draw_failure, framed_svg, tick_text,
};
use super::labels::number_text;
use super::legend::{LegendEntry, Swatch};
use crate::error::ReportError;

/// Half the width of a bar, in joints.
const HALF_BAR: f64 = 0.3;
/// Plot size, px.
const PLOT_PX: (u32, u32) = (640, 460);
/// Bar colour.
const BAR: RGBColor = RGBColor(0, 114, 178);

/// The tick label of a joint position: `1 (head)` ... `5 (tail)`, nothing between joints.
fn joint_tick(position: f64, count: usize) -> String {
    let joint = position.round();
    if (position - joint).abs() > 1e-6 || joint < 1.0 || joint > count as f64 {
        return String::new();
    }
    match joint as usize {
        1 => "1 (head)".into(),
        j if j == count => format!("{j} (tail)"),
        j => j.to_string(),
    }
}

/// The figure of configuration `index` from each joint's time-averaged G, or `None` when no
/// average is finite.
pub fn g_average_figure(
    title: &str,
    index: usize,
    averages: &[f64],
    base_g: &[f64],
    path_for_errors: &Path,
) -> Result<Option<Figure>, ReportError> {
    if !averages.iter().any(|g| g.is_finite()) {
        return Ok(None);
    }
    let fail = |e: &dyn std::fmt::Display| draw_failure(path_for_errors, e);
    let count = averages.len();
    let top = averages.iter().chain(base_g).copied().filter(|g| g.is_finite()).fold(0.0f64, f64::max);
    let top = if top > 0.0 { top * 1.2 } else { 1.0 };
    let legend = [
        LegendEntry::new("time-averaged G", Swatch::Box(BAR)),
        LegendEntry::new("base G", Swatch::Dashed(BLACK)),
        LegendEntry::new("trial 0 of the configuration", Swatch::Note),
    ];
    let tick = |position: &f64| joint_tick(*position, count);
    let svg = framed_svg(path_for_errors, title, PLOT_PX, &legend, |area| {
        let mut chart = chart_on(area, 0.4..count as f64 + 0.6, 0.0..top, path_for_errors)?;
        chart
            .configure_mesh()
            .x_desc("joint, head to tail")
            .y_desc("time-averaged G")
            .axis_desc_style((FONT, AXIS_NAME_PX))
            .label_style((FONT, TICK_PX))
            .x_labels(count + 1)
            .x_label_formatter(&tick)
            .y_label_formatter(&tick_text)
            .disable_x_mesh()
            .bold_line_style(GRID_BOLD)
            .light_line_style(GRID_LIGHT)
            .max_light_lines(1)
            .draw()
            .map_err(|e| fail(&e))?;
        let value_style = (FONT, 14).into_font().color(&BLACK).pos(Pos::new(HPos::Center, VPos::Bottom));
        for (joint, &g) in averages.iter().enumerate().filter(|(_, g)| g.is_finite()) {
            let x = joint as f64 + 1.0;
            chart
                .draw_series(std::iter::once(Rectangle::new(
                    [(x - HALF_BAR, 0.0), (x + HALF_BAR, g)],
                    BAR.filled(),
                )))
                .map_err(|e| fail(&e))?;
            let label = EmptyElement::at((x, g))
                + Text::new(number_text((g * 100.0).round() / 100.0), (0, -4), value_style.clone());
            chart.draw_series(std::iter::once(label)).map_err(|e| fail(&e))?;
        }
        for (joint, &base) in base_g.iter().enumerate().take(count).filter(|(_, g)| g.is_finite()) {
            let x = joint as f64 + 1.0;
            let reference = vec![(x - HALF_BAR - 0.08, base), (x + HALF_BAR + 0.08, base)];
            chart
                .draw_series(std::iter::once(DashedPathElement::new(reference, 6, 4, BLACK.stroke_width(2))))
                .map_err(|e| fail(&e))?;
        }
        Ok(())
    })?;
    Ok(Some(Figure { name: format!("g_average_{index}"), svg }))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ticks_name_only_whole_joints() {
        assert_eq!(joint_tick(1.0, 5), "1 (head)");
        assert_eq!(joint_tick(3.0, 5), "3");
        assert_eq!(joint_tick(5.0, 5), "5 (tail)");
        assert_eq!(joint_tick(2.5, 5), "");
        assert_eq!(joint_tick(0.0, 5), "");
    }
}
