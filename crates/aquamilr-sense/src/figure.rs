//! The map as SVG: each cell shaded by its raised-G density (the share of the joint-ticks spent
//! there with G raised), cells too rarely visited to say left grey, the posts drawn over it.

use std::path::Path;

use plotters::prelude::*;

use crate::analysis::{GroupAnalysis, SenseOptions};
use crate::error::SenseError;

/// Plot area, px (the larger side).
const PLOT_PX: f64 = 640.0;
/// The colour bar's steps.
const BAR_STEPS: usize = 50;

/// The colour of raised-G density `fraction` in [0, 1]: white to dark red.
fn shade(fraction: f64) -> RGBColor {
    let f = fraction.clamp(0.0, 1.0).sqrt();
    let lerp = |a: f64, b: f64| (a + (b - a) * f).round() as u8;
    RGBColor(lerp(255.0, 165.0), lerp(255.0, 15.0), lerp(255.0, 21.0))
}

fn circle(centre: [f64; 2], radius: f64) -> Vec<(f64, f64)> {
    (0..=32)
        .map(|k| {
            let angle = std::f64::consts::TAU * k as f64 / 32.0;
            (centre[0] + radius * angle.cos(), centre[1] + radius * angle.sin())
        })
        .collect()
}

/// The map of `group` as SVG text; `path` names the file in errors.
pub fn map_svg(group: &GroupAnalysis, options: &SenseOptions, path: &Path) -> Result<String, SenseError> {
    let fail =
        |e: &dyn std::fmt::Display| SenseError::Draw { path: path.to_path_buf(), message: e.to_string() };
    let grid = &group.scene.grid;
    let (x0, y0) = (grid.origin_m[0], grid.origin_m[1]);
    let (x1, y1) = (x0 + grid.columns as f64 * grid.cell_m, y0 + grid.rows as f64 * grid.cell_m);
    let scale = PLOT_PX / (x1 - x0).max(y1 - y0);
    let width = ((x1 - x0) * scale) as u32 + 70 + 130;
    let height = ((y1 - y0) * scale) as u32 + 60 + 70;
    let top = group.cells.iter().map(|c| c.raised_fraction()).filter(|f| f.is_finite()).fold(0.0, f64::max);
    let top = if top > 0.0 { top } else { 1.0 };
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (width, height)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| fail(&e))?;
        let (plot, bar) = root.split_horizontally(width - 130);
        let caption = match &group.scores {
            Some(scores) => format!(
                "{}: {} trials, AUC {:.3} (r = {} m)",
                group.label, group.trials, scores.all.auc.value, options.radius_m
            ),
            None => format!("{}: {} trials (posts as planned, not scored)", group.label, group.trials),
        };
        let mut chart = ChartBuilder::on(&plot)
            .caption(caption, ("sans-serif", 15))
            .margin(10)
            .x_label_area_size(35)
            .y_label_area_size(45)
            .build_cartesian_2d(x0..x1, y0..y1)
            .map_err(|e| fail(&e))?;
        chart.configure_mesh().x_desc("x (m)").y_desc("y (m)").disable_mesh().draw().map_err(|e| fail(&e))?;
        let unvisited = RGBColor(225, 225, 225);
        chart
            .draw_series(group.cells.iter().enumerate().map(|(c, cell)| {
                let corner = grid.corner_m(c);
                let fill = if cell.joint_ticks >= options.min_joint_ticks {
                    shade(cell.raised_fraction() / top)
                } else {
                    unvisited
                };
                Rectangle::new(
                    [(corner[0], corner[1]), (corner[0] + grid.cell_m, corner[1] + grid.cell_m)],
                    fill.filled(),
                )
            }))
            .map_err(|e| fail(&e))?;
        let [w, h] = group.scene.region_m;
        chart
            .draw_series(std::iter::once(PathElement::new(
                vec![(0.0, 0.0), (w, 0.0), (w, h), (0.0, h), (0.0, 0.0)],
                BLACK.mix(0.5).stroke_width(1),
            )))
            .map_err(|e| fail(&e))?;
        let post_edge = RGBColor(40, 40, 40);
        chart
            .draw_series(
                group.scene.posts_m.iter().map(|&p| {
                    PathElement::new(circle(p, group.scene.post_radius_m), post_edge.stroke_width(1))
                }),
            )
            .map_err(|e| fail(&e))?;

        // The colour bar: raised-G density from 0 to the map's largest.
        let mut bar_chart = ChartBuilder::on(&bar)
            .margin_top(50)
            .margin_bottom(45)
            .margin_right(45)
            .y_label_area_size(60)
            .build_cartesian_2d(0.0..1.0, 0.0..top)
            .map_err(|e| fail(&e))?;
        bar_chart
            .configure_mesh()
            .disable_mesh()
            .disable_x_axis()
            .y_labels(6)
            .y_label_style(("sans-serif", 12))
            .axis_desc_style(("sans-serif", 13))
            .y_desc("share of joint-ticks with G raised")
            .draw()
            .map_err(|e| fail(&e))?;
        bar_chart
            .draw_series((0..BAR_STEPS).map(|k| {
                let (a, b) = (top * k as f64 / BAR_STEPS as f64, top * (k + 1) as f64 / BAR_STEPS as f64);
                Rectangle::new([(0.0, a), (1.0, b)], shade((a + b) / 2.0 / top).filled())
            }))
            .map_err(|e| fail(&e))?;
        root.draw(&Text::new(
            format!("grey: fewer than {} joint-ticks; circles: posts", options.min_joint_ticks),
            (60, (height - 18) as i32),
            ("sans-serif", 12),
        ))
        .map_err(|e| fail(&e))?;
        root.present().map_err(|e| fail(&e))?;
    }
    Ok(svg)
}
