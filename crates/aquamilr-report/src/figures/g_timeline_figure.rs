//! `g_timeline_<index>` (the paper's Fig. 8C): the G of each joint over time in trial 0 of a
//! feedback configuration, one panel per joint stacked from head (top) to tail (bottom) on a
//! shared time axis and a shared G scale.

use std::path::Path;

use plotters::element::DashedPathElement;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::canvas::{
    AXIS_NAME_PX, FONT, Figure, GRID_BOLD, GRID_LIGHT, TICK_PX, draw_failure, framed_svg, padded_range,
    tick_text,
};
use super::joint_g_record::JointGRecord;
use super::palette::colour;
use crate::error::ReportError;

/// Width of the plot, px.
const WIDTH_PX: u32 = 900;
/// Height of one joint's panel, px.
const PANEL_PX: u32 = 96;
/// Room under the last panel for the time axis, px.
const TIME_AXIS_PX: u32 = 52;
/// Room right of the panels for the joint's name, px.
const NAME_PX: u32 = 120;

/// The name of joint `joint` (0-based) of `count`, head and tail marked.
pub fn joint_name(joint: usize, count: usize) -> String {
    match joint {
        0 => "joint 1 (head)".into(),
        j if j + 1 == count => format!("joint {count} (tail)"),
        j => format!("joint {}", j + 1),
    }
}

/// The figure of configuration `index`, or `None` when the record has no tick.
pub fn g_timeline_figure(
    title: &str,
    index: usize,
    record: &JointGRecord,
    base_g: &[f64],
    path_for_errors: &Path,
) -> Result<Option<Figure>, ReportError> {
    if record.t_s.is_empty() || record.g.is_empty() {
        return Ok(None);
    }
    let fail = |e: &dyn std::fmt::Display| draw_failure(path_for_errors, e);
    let joints = record.g.len();
    let time_range = padded_range(record.t_s.iter().copied(), 0.0, 0.5, 0.0..1.0);
    let g_range =
        padded_range(record.g.iter().flatten().copied().chain(base_g.iter().copied()), 0.12, 0.25, 0.0..2.0);
    let height = PANEL_PX * joints as u32 + TIME_AXIS_PX;
    let svg = framed_svg(path_for_errors, title, (WIDTH_PX, height), &[], |area| {
        let (panels, names) = area.split_horizontally(area.dim_in_pixel().0 - NAME_PX);
        let breaks: Vec<u32> = (1..joints as u32).map(|k| k * PANEL_PX).collect();
        let rows = panels.split_by_breakpoints::<u32, u32, _, _>([], breaks.clone());
        let name_rows = names.split_by_breakpoints::<u32, u32, _, _>([], breaks);
        for (joint, (row, name_area)) in rows.iter().zip(&name_rows).enumerate() {
            let last = joint + 1 == joints;
            let mut chart = ChartBuilder::on(row)
                .margin_top(6)
                .margin_left(8)
                .margin_right(12)
                .x_label_area_size(if last { TIME_AXIS_PX } else { 0 })
                .y_label_area_size(68)
                .build_cartesian_2d(time_range.clone(), g_range.clone())
                .map_err(|e| fail(&e))?;
            chart
                .configure_mesh()
                .x_desc("time t (s)")
                .y_desc("G")
                .axis_desc_style((FONT, AXIS_NAME_PX))
                .label_style((FONT, TICK_PX))
                .x_label_formatter(&tick_text)
                .y_label_formatter(&tick_text)
                .y_labels(4)
                .bold_line_style(GRID_BOLD)
                .light_line_style(GRID_LIGHT)
                .max_light_lines(1)
                .draw()
                .map_err(|e| fail(&e))?;
            if let Some(&base) = base_g.get(joint) {
                let reference = vec![(time_range.start, base), (time_range.end, base)];
                chart
                    .draw_series(std::iter::once(DashedPathElement::new(reference, 5, 4, BLACK.mix(0.45))))
                    .map_err(|e| fail(&e))?;
            }
            let line: Vec<(f64, f64)> = record
                .t_s
                .iter()
                .zip(&record.g[joint])
                .filter(|(_, g)| g.is_finite())
                .map(|(&t, &g)| (t, g))
                .collect();
            chart
                .draw_series(std::iter::once(PathElement::new(line, colour(joint).stroke_width(2))))
                .map_err(|e| fail(&e))?;
            let (_, row_px) = row.dim_in_pixel();
            let plot_px = row_px as i32 - if last { TIME_AXIS_PX as i32 } else { 0 };
            let style = (FONT, 15).into_font().color(&colour(joint)).pos(Pos::new(HPos::Left, VPos::Center));
            name_area
                .draw(&Text::new(joint_name(joint, joints), (4, 3 + plot_px / 2), style))
                .map_err(|e| fail(&e))?;
        }
        let note =
            (FONT, 13).into_font().color(&RGBColor(90, 90, 90)).pos(Pos::new(HPos::Left, VPos::Center));
        let (_, names_px) = names.dim_in_pixel();
        names
            .draw(&Text::new("dashed: base G", (4, names_px as i32 - TIME_AXIS_PX as i32 / 2), note))
            .map_err(|e| fail(&e))?;
        Ok(())
    })?;
    Ok(Some(Figure { name: format!("g_timeline_{index}"), svg }))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn joints_are_named_from_head_to_tail() {
        let names: Vec<String> = (0..5).map(|j| joint_name(j, 5)).collect();
        assert_eq!(names, ["joint 1 (head)", "joint 2", "joint 3", "joint 4", "joint 5 (tail)"]);
    }
}
