//! The pictures of `ares compare`: the groups' fitness curves against evaluations (median and
//! interquartile band of their runs) and a box plot of their runs' fresh-trial fitness.

use crate::Failure;
use crate::plot::{COLOURS, Chart, category_label, plot_error};
use crate::plot_range::bounded;
use ares_evo::GenerationStats;
use ares_validate::Comparison;
use ares_validate::comparison::GroupReport;
use ares_validate::quantiles::Spread;
use plotters::prelude::*;

/// Points of the common grid of evaluations.
const GRID_POINTS: usize = 200;

/// The common grid: `GRID_POINTS` evaluation counts from 0 to the smallest final evaluation
/// count of all runs, so that every run is drawn over the same budget.
pub fn evaluation_grid(curves: &[&[GenerationStats]]) -> Vec<f64> {
    let end = curves
        .iter()
        .filter_map(|c| c.last())
        .map(|g| g.evaluations)
        .min()
        .unwrap_or(0) as f64;
    (0..GRID_POINTS)
        .map(|i| end * i as f64 / (GRID_POINTS - 1) as f64)
        .collect()
}

/// The best fitness of the run's last generation completed within `evaluations`; None before
/// its first generation.
pub fn best_at(curve: &[GenerationStats], evaluations: f64) -> Option<f64> {
    curve
        .iter()
        .take_while(|g| g.evaluations as f64 <= evaluations)
        .last()
        .map(|g| g.best)
}

/// A group's median and quartiles of its runs' best fitness at each grid point at which every
/// run has completed a generation.
fn group_band(runs: &[Vec<GenerationStats>], grid: &[f64]) -> Vec<(f64, Spread)> {
    grid.iter()
        .filter_map(|&e| {
            let values: Option<Vec<f64>> = runs.iter().map(|c| best_at(c, e)).collect();
            Some((e, Spread::of(&values?)?))
        })
        .collect()
}

/// The groups' fitness curves (name, the curves of its runs): per group the median of its
/// runs' per-generation best fitness against evaluations and the band between the quartiles.
pub fn curves_svg(groups: &[(String, Vec<Vec<GenerationStats>>)]) -> Result<String, Failure> {
    let all: Vec<&[GenerationStats]> = groups
        .iter()
        .flat_map(|(_, runs)| runs.iter().map(Vec::as_slice))
        .collect();
    let grid = evaluation_grid(&all);
    let bands: Vec<Vec<(f64, Spread)>> = groups.iter().map(|(_, r)| group_band(r, &grid)).collect();
    let (lo, hi) = bands
        .iter()
        .flatten()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), (_, s)| {
            (lo.min(s.q1), hi.max(s.q3))
        });
    let (lo, hi) = if lo <= hi { (lo, hi) } else { (0.0, 1.0) };
    let y_range = crate::plot_range::axis(lo, hi, 0.05, 1e-3);
    let end = grid.last().copied().unwrap_or(0.0).max(1.0);
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (800, 500)).into_drawing_area();
        root.fill(&WHITE).map_err(plot_error)?;
        let mut chart = ChartBuilder::on(&root)
            .caption(
                "best fitness per generation: median and IQR of the runs",
                ("sans-serif", 20),
            )
            .margin(12)
            .x_label_area_size(40)
            .y_label_area_size(60)
            .build_cartesian_2d(0f64..crate::plot_range::bounded(end), y_range)
            .map_err(plot_error)?;
        chart
            .configure_mesh()
            .x_label_formatter(&|e| format!("{e:.0}"))
            .x_desc("evaluations")
            .y_desc("best fitness")
            .draw()
            .map_err(plot_error)?;
        for (k, ((name, runs), band)) in groups.iter().zip(&bands).enumerate() {
            let colour = COLOURS[k % COLOURS.len()];
            if band.is_empty() {
                continue;
            }
            let mut area: Vec<(f64, f64)> = band.iter().map(|(e, s)| (*e, bounded(s.q3))).collect();
            area.extend(band.iter().rev().map(|(e, s)| (*e, bounded(s.q1))));
            chart
                .draw_series(std::iter::once(Polygon::new(
                    area,
                    colour.mix(0.2).filled(),
                )))
                .map_err(plot_error)?;
            chart
                .draw_series(LineSeries::new(
                    band.iter().map(|(e, s)| (*e, bounded(s.median))),
                    colour.stroke_width(2),
                ))
                .map_err(plot_error)?
                .label(format!("{name} ({} runs)", runs.len()))
                .legend(move |(x, y)| {
                    Rectangle::new([(x, y - 5), (x + 20, y + 5)], colour.filled())
                });
        }
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::LowerRight)
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .draw()
            .map_err(plot_error)?;
        root.present().map_err(plot_error)?;
    }
    Ok(svg)
}

/// Group `i`'s box: its quartiles, median and whiskers to the extremes, and a dot per run.
fn draw_box(chart: &mut Chart<'_, '_>, i: usize, g: &GroupReport) -> Result<(), Failure> {
    let colour = COLOURS[i % COLOURS.len()];
    let x = i as f64;
    let runs = g.fitnesses();
    let (min, max) = runs
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &v| {
            (lo.min(v), hi.max(v))
        });
    let s = &g.fitness;
    chart
        .draw_series(std::iter::once(Rectangle::new(
            [(x - 0.25, bounded(s.q1)), (x + 0.25, bounded(s.q3))],
            colour.mix(0.25).filled(),
        )))
        .map_err(plot_error)?
        .label(g.name.clone())
        .legend(move |(x, y)| Rectangle::new([(x, y - 5), (x + 20, y + 5)], colour.filled()));
    let stroke = colour.stroke_width(2);
    let lines = [
        vec![(x - 0.25, bounded(s.median)), (x + 0.25, bounded(s.median))],
        vec![(x, bounded(s.q3)), (x, bounded(max))],
        vec![(x, bounded(s.q1)), (x, bounded(min))],
        vec![(x - 0.1, bounded(max)), (x + 0.1, bounded(max))],
        vec![(x - 0.1, bounded(min)), (x + 0.1, bounded(min))],
    ];
    chart
        .draw_series(std::iter::once(Rectangle::new(
            [(x - 0.25, bounded(s.q1)), (x + 0.25, bounded(s.q3))],
            stroke,
        )))
        .map_err(plot_error)?;
    chart
        .draw_series(lines.into_iter().map(|l| PathElement::new(l, stroke)))
        .map_err(plot_error)?;
    let k = runs.len();
    chart
        .draw_series(runs.iter().enumerate().map(|(j, &v)| {
            let dx = if k > 1 {
                -0.15 + 0.3 * j as f64 / (k - 1) as f64
            } else {
                0.0
            };
            Circle::new((x + dx, bounded(v)), 4, colour.filled())
        }))
        .map_err(plot_error)?;
    Ok(())
}

/// The baseline's mean `b`, dashed across the `n` groups, with its label.
fn draw_baseline(chart: &mut Chart<'_, '_>, b: f64, n: usize) -> Result<(), Failure> {
    let grey = RGBColor(60, 60, 60);
    chart
        .draw_series(DashedLineSeries::new(
            [(-0.5, bounded(b)), (n as f64 - 0.5, bounded(b))],
            8,
            5,
            grey.stroke_width(2),
        ))
        .map_err(plot_error)?
        .label(format!("baseline ({b:.4})"))
        .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], grey.stroke_width(2)));
    chart
        .draw_series(std::iter::once(Text::new(
            "baseline",
            (-0.45, bounded(b)),
            ("sans-serif", 14).into_font().color(&grey),
        )))
        .map_err(plot_error)?;
    Ok(())
}

/// A box plot per group of its runs' fresh-trial mean fitness: the box spans the quartiles,
/// a line marks the median, whiskers reach the lowest and highest run, each run is a dot; the
/// baseline, if any, is a dashed horizontal line.
pub fn box_svg(c: &Comparison) -> Result<String, Failure> {
    let n = c.groups.len().max(1);
    let baseline = c.baseline.as_ref().map(|b| b.fresh.mean);
    let values = c.groups.iter().flat_map(|g| g.fitnesses()).chain(baseline);
    let (lo, hi) = values.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
        (lo.min(v), hi.max(v))
    });
    let (lo, hi) = if lo <= hi { (lo, hi) } else { (0.0, 1.0) };
    let y_range = crate::plot_range::axis(lo, hi, 0.1, 1e-3);
    let labels: Vec<String> = c
        .groups
        .iter()
        .map(|g| format!("{} (n = {})", g.name, g.n))
        .collect();
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (800, 500)).into_drawing_area();
        root.fill(&WHITE).map_err(plot_error)?;
        let mut chart = ChartBuilder::on(&root)
            .caption(
                format!(
                    "fresh-trial mean fitness of each run's champion ({} trials, seed {})",
                    c.trials, c.trials_seed
                ),
                ("sans-serif", 18),
            )
            .margin(12)
            .x_label_area_size(40)
            .y_label_area_size(60)
            .build_cartesian_2d(-0.5f64..(n as f64 - 0.5), y_range)
            .map_err(plot_error)?;
        chart
            .configure_mesh()
            .disable_x_mesh()
            .x_labels(n)
            .x_label_formatter(&|x| category_label(&labels, *x))
            .x_desc("group")
            .y_desc("fresh-trial mean fitness")
            .draw()
            .map_err(plot_error)?;
        for (i, g) in c.groups.iter().enumerate() {
            draw_box(&mut chart, i, g)?;
        }
        if let Some(b) = baseline {
            draw_baseline(&mut chart, b, n)?;
        }
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperRight)
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .draw()
            .map_err(plot_error)?;
        root.present().map_err(plot_error)?;
    }
    Ok(svg)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn generation(generation: u64, best: f64, evaluations: u64) -> GenerationStats {
        GenerationStats {
            generation,
            best,
            mean: best,
            median: best,
            min: best,
            std: 0.0,
            evaluations,
            seconds: 0.0,
            non_finite: 0,
            qd: None,
        }
    }

    #[test]
    fn runs_meet_on_a_common_grid_of_evaluations() {
        let small = vec![generation(0, 0.1, 10), generation(1, 0.3, 20)];
        let large = vec![generation(0, 0.2, 16), generation(1, 0.5, 32)];
        let grid = evaluation_grid(&[&small, &large]);
        assert_eq!(grid.len(), GRID_POINTS);
        assert_eq!((grid[0], grid[GRID_POINTS - 1]), (0.0, 20.0));
        assert_eq!(best_at(&small, 9.0), None);
        assert_eq!(best_at(&small, 10.0), Some(0.1));
        assert_eq!(best_at(&small, 19.5), Some(0.1));
        assert_eq!(best_at(&large, 20.0), Some(0.2));
        let band = group_band(&[small, large], &grid);
        // Drawn from 16 evaluations on, when both runs have a generation.
        assert!(band[0].0 >= 16.0 && band[0].0 < 16.2, "{}", band[0].0);
        assert_eq!(band.last().unwrap().1.median, 0.25);
    }
}
