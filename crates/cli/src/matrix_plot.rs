//! The picture of a group reality-gap matrix: for each evolved level (one colour) the median
//! fitness of its champions at each tested level, with the interquartile range as error bars.

use crate::Failure;
use crate::plot::{COLOURS, category_label, plot_error};
use ares_validate::GroupMatrix;
use plotters::prelude::*;

/// The matrix as an SVG line chart: x the tested level, y fitness, one line per evolved level.
pub fn group_matrix_svg(m: &GroupMatrix) -> Result<String, Failure> {
    let n = m.groups.len();
    let cells = m.cells.iter().flatten();
    let lo = cells
        .clone()
        .map(|c| c.spread.q1)
        .fold(f64::INFINITY, f64::min);
    let hi = cells.map(|c| c.spread.q3).fold(f64::NEG_INFINITY, f64::max);
    let y_range = crate::plot_range::axis(lo, hi, 0.15, 0.01);
    let labels: Vec<String> = m.groups.iter().map(|g| g.label.clone()).collect();
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (800, 500)).into_drawing_area();
        root.fill(&WHITE).map_err(plot_error)?;
        let mut chart = ChartBuilder::on(&root)
            .caption(
                format!(
                    "reality gap: median fresh-trial fitness of {} champions per level (IQR bars)",
                    m.groups[0].champions.len()
                ),
                ("sans-serif", 17),
            )
            .margin(12)
            .x_label_area_size(45)
            .y_label_area_size(60)
            .build_cartesian_2d(-0.3f64..(n as f64 - 0.7), y_range)
            .map_err(plot_error)?;
        chart
            .configure_mesh()
            .disable_x_mesh()
            .x_labels(n)
            .x_label_formatter(&|x| category_label(&labels, *x))
            .x_desc("tested at (the evolved level of each group)")
            .y_desc("fitness on fresh trials")
            .draw()
            .map_err(plot_error)?;
        for (i, row) in m.cells.iter().enumerate() {
            let colour = COLOURS[i % COLOURS.len()];
            // Offset each evolved level a little so the bars do not hide each other.
            let dx = (i as f64 - (n as f64 - 1.0) / 2.0) * 0.06;
            chart
                .draw_series(LineSeries::new(
                    row.iter()
                        .enumerate()
                        .map(|(j, c)| (j as f64 + dx, c.spread.median)),
                    colour.stroke_width(2),
                ))
                .map_err(plot_error)?
                .label(format!("evolved at {}", m.groups[i].label))
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 20, y)], colour.stroke_width(2))
                });
            chart
                .draw_series(row.iter().enumerate().map(|(j, c)| {
                    ErrorBar::new_vertical(
                        j as f64 + dx,
                        c.spread.q1,
                        c.spread.median,
                        c.spread.q3,
                        colour.stroke_width(1),
                        8,
                    )
                }))
                .map_err(plot_error)?;
        }
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .draw()
            .map_err(plot_error)?;
        root.present().map_err(plot_error)?;
    }
    Ok(svg)
}
