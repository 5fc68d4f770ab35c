//! `ares plot`: pictures of runs, drawn as SVG with plotters: the fitness curve (best and mean
//! per generation with the min-max band), the champion's trajectory in its arena, and the
//! validation plot (fitness against noise level, with confidence intervals).

use crate::Failure;
use crate::io_paths::IoPaths;
use crate::output::write_stdout;
use crate::plot_range::{axis, bounded};
use anyhow::{Context, anyhow};
use ares_evo::GenerationStats;
use ares_validate::{Validation, load_champion, replay};
use clap::Args;
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;
use std::path::{Path, PathBuf};

/// Arguments of `ares plot`.
#[derive(Debug, Args)]
pub struct PlotArgs {
    /// One or more run folders; several share one fitness-curve plot, one colour each.
    #[arg(required = true)]
    runs: Vec<PathBuf>,
    /// Folder for the pictures (made if missing). Default: the run folder for one run, the
    /// current folder for several.
    #[arg(short, long, value_name = "DIR")]
    out: Option<PathBuf>,
}

/// The colours of series, in order.
pub(crate) const COLOURS: [RGBColor; 6] = [
    RGBColor(31, 95, 191),
    RGBColor(208, 74, 2),
    RGBColor(46, 139, 87),
    RGBColor(142, 68, 173),
    RGBColor(192, 57, 43),
    RGBColor(90, 90, 90),
];

/// The label of category `x` of an axis whose categories sit at 0, 1, 2, ...: `labels[x]` at
/// whole numbers, nothing between them.
pub(crate) fn category_label(labels: &[String], x: f64) -> String {
    let i = x.round();
    if (x - i).abs() < 1e-6 && i >= 0.0 {
        labels.get(i as usize).cloned().unwrap_or_default()
    } else {
        String::new()
    }
}

pub(crate) fn plot_error<E: std::fmt::Display>(e: E) -> Failure {
    Failure::Other(anyhow!("drawing: {e}"))
}

/// A run's fitness curve, refused with a clear message if missing or empty: the fitness log
/// when there is one (current while the run goes, and after a kill), else `fitness.json`.
pub fn read_curve(run: &Path) -> Result<Vec<GenerationStats>, Failure> {
    let log = run.join(crate::run_folder::FITNESS_LOG_FILE);
    let path = run.join(crate::run_folder::FITNESS_FILE);
    let (path, curve) = if log.exists() {
        let curve = ares_evo::read_fitness_log(&log).map_err(Failure::bad_input)?;
        (log, curve)
    } else {
        let text = ares_rng::input::read_capped_text(&path, ares_rng::input::MAX_LOG_BYTES)
            .map_err(|e| {
                Failure::bad_input(format!(
                    "{}: no fitness curve ({e}); plot a run folder written by ares evolve",
                    path.display()
                ))
            })?;
        let curve: Vec<GenerationStats> = serde_json::from_str(&text).map_err(|e| {
            Failure::bad_input(format!("{}: not a fitness curve: {e}", path.display()))
        })?;
        (path, curve)
    };
    if curve.is_empty() {
        return Err(Failure::bad_input(format!(
            "{}: the fitness curve is empty: the run has no evaluated generation yet",
            path.display()
        )));
    }
    if curve
        .iter()
        .any(|g| ![g.best, g.mean, g.min].iter().all(|v| v.is_finite()))
    {
        return Err(Failure::bad_input(format!(
            "{}: the fitness curve holds non-finite values",
            path.display()
        )));
    }
    Ok(curve)
}

/// The last generation of any run, and the lowest minimum and highest best fitness of any.
fn curve_extent(runs: &[(String, Vec<GenerationStats>)]) -> (u64, f64, f64) {
    let last = runs
        .iter()
        .flat_map(|(_, c)| c.iter().map(|g| g.generation))
        .max()
        .unwrap_or(0);
    let (lo, hi) = runs
        .iter()
        .flat_map(|(_, c)| c.iter())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), g| {
            (lo.min(g.min), hi.max(g.best))
        });
    (last, lo, hi)
}

/// The curve of run `k` (labelled `label`): best and mean per generation, and the min-max
/// band if `with_band` (when it is the only run).
fn draw_curve(
    chart: &mut Chart<'_, '_>,
    k: usize,
    label: &str,
    curve: &[GenerationStats],
    with_band: bool,
) -> Result<(), Failure> {
    let colour = COLOURS[k % COLOURS.len()];
    if with_band {
        let mut band: Vec<(f64, f64)> = curve
            .iter()
            .map(|g| (g.generation as f64, bounded(g.best)))
            .collect();
        band.extend(
            curve
                .iter()
                .rev()
                .map(|g| (g.generation as f64, bounded(g.min))),
        );
        chart
            .draw_series(std::iter::once(Polygon::new(
                band,
                colour.mix(0.15).filled(),
            )))
            .map_err(plot_error)?
            .label("min-max")
            .legend(move |(x, y)| {
                Rectangle::new([(x, y - 5), (x + 20, y + 5)], colour.mix(0.15).filled())
            });
    }
    let best = curve.iter().map(|g| (g.generation as f64, bounded(g.best)));
    chart
        .draw_series(LineSeries::new(best, colour.stroke_width(2)))
        .map_err(plot_error)?
        .label(format!("{label} best"))
        .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], colour.stroke_width(2)));
    let mean = curve.iter().map(|g| (g.generation as f64, bounded(g.mean)));
    let faint = colour.mix(0.6);
    chart
        .draw_series(LineSeries::new(mean, faint.stroke_width(1)))
        .map_err(plot_error)?
        .label(format!("{label} mean"))
        .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], faint.stroke_width(1)));
    Ok(())
}

/// The fitness curves of `runs` (label, curve) in one plot: best (solid) and mean (dashed-looking
/// thinner line) per generation, and for a single run the band between min and max.
pub fn fitness_svg(runs: &[(String, Vec<GenerationStats>)]) -> Result<String, Failure> {
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (800, 500)).into_drawing_area();
        root.fill(&WHITE).map_err(plot_error)?;
        let (last, lo, hi) = curve_extent(runs);
        let y_range = axis(lo, hi, 0.05, 1e-3);
        let title = if runs.len() == 1 {
            format!("{}: fitness per generation", runs[0].0)
        } else {
            "fitness per generation".to_string()
        };
        let mut chart = ChartBuilder::on(&root)
            .caption(title, ("sans-serif", 20))
            .margin(12)
            .x_label_area_size(40)
            .y_label_area_size(60)
            .build_cartesian_2d(0f64..(last.max(1)) as f64, y_range)
            .map_err(plot_error)?;
        chart
            .configure_mesh()
            .x_label_formatter(&|g| format!("{g:.0}"))
            .x_desc("generation")
            .y_desc("fitness")
            .draw()
            .map_err(plot_error)?;
        for (k, (label, curve)) in runs.iter().enumerate() {
            draw_curve(&mut chart, k, label, curve, runs.len() == 1)?;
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

/// The colour of robot `i` of a team: the palette of the team SVGs and the viewer.
fn robot_colour(i: usize) -> RGBColor {
    let hex = ares_sim::export::team_svg::colour(i).trim_start_matches('#');
    let byte = |k: usize| u8::from_str_radix(hex.get(k..k + 2).unwrap_or("00"), 16).unwrap_or(0);
    RGBColor(byte(0), byte(2), byte(4))
}

/// The chart every picture of this module draws on: metres against metres, or any two
/// real-valued axes.
pub(crate) type Chart<'a, 'b> =
    ChartContext<'a, SVGBackend<'b>, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

/// Each robot of a replay (the champion first) with its path's x and y columns.
type TeamPaths<'a> = Vec<(&'a ares_sim::World, Vec<f64>, Vec<f64>)>;

fn team_paths(r: &ares_validate::Replay) -> TeamPaths<'_> {
    std::iter::once((&r.world, &r.record))
        .chain(r.others.iter().map(|(w, rec)| (w, rec)))
        .map(|(w, rec)| {
            let xs = rec.column("x").unwrap_or_default();
            (w, xs, rec.column("y").unwrap_or_default())
        })
        .collect()
}

/// The square the trajectory picture shows: its centre (x, y) and side (m), holding the arena
/// and every robot's path.
fn view_square(arena: &ares_sim::Arena, radius: f64, team: &TeamPaths<'_>) -> (f64, f64, f64) {
    let (mut lo, mut hi) = arena.bounds().unwrap_or_default();
    for (_, xs, ys) in team {
        for (&x, &y) in xs.iter().zip(ys) {
            lo = ares_sim::Vec2::new(lo.x.min(x - radius), lo.y.min(y - radius));
            hi = ares_sim::Vec2::new(hi.x.max(x + radius), hi.y.max(y + radius));
        }
    }
    let (lo, hi) = (
        ares_sim::Vec2::new(bounded(lo.x), bounded(lo.y)),
        ares_sim::Vec2::new(bounded(hi.x), bounded(hi.y)),
    );
    let side =
        ((hi.x - lo.x).max(hi.y - lo.y).max(1e-3) * 1.04).min(4.0 * crate::plot_range::MAX_AXIS);
    let (cx, cy) = ((lo.x + hi.x) / 2.0, (lo.y + hi.y) / 2.0);
    (cx, cy, side)
}

/// The trajectory picture's caption: the experiment, who is drawn, and trial 0's outcome.
fn trajectory_caption(name: &str, team: usize, o: &ares_experiment::TrialOutcome) -> String {
    let who = match team {
        1 => "champion".to_string(),
        n => format!("champion's team of {n}"),
    };
    format!(
        "{name}: {who}, trial 0 (fitness {:.3}{})",
        o.fitness,
        if o.collided { ", collided" } else { "" }
    )
}

/// The arena's obstacles (grey) and lights (yellow).
fn draw_arena(chart: &mut Chart<'_, '_>, arena: &ares_sim::Arena) -> Result<(), Failure> {
    let grey = RGBColor(154, 154, 154);
    chart
        .draw_series(arena.polygons().iter().map(|poly| {
            Polygon::new(
                poly.iter().map(|p| (p.x, p.y)).collect::<Vec<_>>(),
                grey.filled(),
            )
        }))
        .map_err(plot_error)?;
    let light = RGBColor(245, 196, 0);
    chart
        .draw_series(
            arena
                .lights()
                .iter()
                .map(|l| Circle::new((l.x, l.y), 6, light.filled())),
        )
        .map_err(plot_error)?;
    Ok(())
}

/// One robot of the trajectory picture: its path, its body and nose at the end, and a dot
/// where it started; `r_px`: its body's radius in pixels.
fn draw_robot(
    chart: &mut Chart<'_, '_>,
    (world, xs, ys): &(&ares_sim::World, Vec<f64>, Vec<f64>),
    (path, body): (RGBColor, RGBColor),
    radius: f64,
    r_px: i32,
) -> Result<(), Failure> {
    chart
        .draw_series(LineSeries::new(
            xs.iter()
                .map(|&x| bounded(x))
                .zip(ys.iter().map(|&y| bounded(y))),
            path.stroke_width(2),
        ))
        .map_err(plot_error)?;
    let pose = world.state().pose;
    let nose = (
        pose.x + radius * pose.heading.cos(),
        pose.y + radius * pose.heading.sin(),
    );
    chart
        .draw_series(std::iter::once(Circle::new(
            (pose.x, pose.y),
            r_px,
            body.stroke_width(2),
        )))
        .map_err(plot_error)?;
    chart
        .draw_series(std::iter::once(PathElement::new(
            vec![(pose.x, pose.y), nose],
            body.stroke_width(2),
        )))
        .map_err(plot_error)?;
    if let (Some(&x0), Some(&y0)) = (xs.first(), ys.first()) {
        chart
            .draw_series(std::iter::once(Circle::new((x0, y0), 4, BLACK.filled())))
            .map_err(plot_error)?;
    }
    Ok(())
}

/// The champion's trial 0, as its evaluation ran it, drawn in its arena (every robot of a
/// team, each in its own colour).
pub fn trajectory_svg(run: &Path) -> Result<Option<String>, Failure> {
    let champion_path = run.join(crate::run_folder::CHAMPION_FILE);
    if !champion_path.exists() {
        return Ok(None);
    }
    let loaded = load_champion(&champion_path).map_err(Failure::bad_input)?;
    let r = replay(&loaded, 0, None).map_err(Failure::bad_input)?;
    if r.record.len() < 2 {
        return Err(Failure::bad_input(format!(
            "{}: the replay has no steps to draw",
            champion_path.display()
        )));
    }
    let arena = r.world.arena();
    let radius = r.world.robot().body.radius;
    let team = team_paths(&r);
    let (cx, cy, side) = view_square(arena, radius, &team);
    let px = 600.0;
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (640, 680)).into_drawing_area();
        root.fill(&WHITE).map_err(plot_error)?;
        let name = &loaded.experiment.config().name;
        let caption = trajectory_caption(name, team.len(), &r.outcome);
        let mut chart = ChartBuilder::on(&root)
            .caption(caption, ("sans-serif", 18))
            .margin(10)
            .x_label_area_size(30)
            .y_label_area_size(40)
            .build_cartesian_2d(
                (cx - side / 2.0)..(cx + side / 2.0),
                (cy - side / 2.0)..(cy + side / 2.0),
            )
            .map_err(plot_error)?;
        chart
            .configure_mesh()
            .disable_mesh()
            .x_desc("x (m)")
            .y_desc("y (m)")
            .draw()
            .map_err(plot_error)?;
        draw_arena(&mut chart, arena)?;
        let lone = team.len() == 1;
        for (i, robot) in team.iter().enumerate() {
            // A lone robot keeps the picture it always had: blue path, green body.
            let colours = if lone {
                (COLOURS[0], RGBColor(46, 139, 87))
            } else {
                (robot_colour(i), robot_colour(i))
            };
            let r_px = (radius / side * px).max(2.0) as i32;
            draw_robot(&mut chart, robot, colours, radius, r_px)?;
        }
        root.present().map_err(plot_error)?;
    }
    Ok(Some(svg))
}

/// Fitness against noise level: the mean and its 95% confidence interval at each level, the
/// matched level in red.
pub fn validation_svg(v: &Validation) -> Result<String, Failure> {
    let n = v.levels.len().max(1);
    let lo = v
        .levels
        .iter()
        .map(|l| l.summary.ci95[0])
        .fold(f64::INFINITY, f64::min);
    let hi = v
        .levels
        .iter()
        .map(|l| l.summary.ci95[1])
        .fold(f64::NEG_INFINITY, f64::max);
    let y_range = axis(lo, hi, 0.2, 0.01);
    let labels: Vec<String> = v
        .levels
        .iter()
        .map(|l| {
            if l.matched {
                format!("{} (matched)", l.label)
            } else {
                l.label.clone()
            }
        })
        .collect();
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (800, 480)).into_drawing_area();
        root.fill(&WHITE).map_err(plot_error)?;
        let mut chart = ChartBuilder::on(&root)
            .caption(
                format!(
                    "{}: fitness against noise ({} fresh trials per level)",
                    v.experiment, v.trials
                ),
                ("sans-serif", 18),
            )
            .margin(12)
            .x_label_area_size(45)
            .y_label_area_size(60)
            .build_cartesian_2d(-0.5f64..(n as f64 - 0.5), y_range)
            .map_err(plot_error)?;
        chart
            .configure_mesh()
            .disable_x_mesh()
            .x_labels(n)
            .x_label_formatter(&|x| category_label(&labels, *x))
            .x_desc("noise level (scale of the evolved noise, or per-source sigmas)")
            .y_desc("fitness: mean and 95% CI")
            .draw()
            .map_err(plot_error)?;
        let red = RGBColor(192, 57, 43);
        chart
            .draw_series(v.levels.iter().enumerate().map(|(i, l)| {
                let c = if l.matched { red } else { COLOURS[0] };
                ErrorBar::new_vertical(
                    i as f64,
                    bounded(l.summary.ci95[0]),
                    bounded(l.summary.mean),
                    bounded(l.summary.ci95[1]),
                    c.stroke_width(2),
                    12,
                )
            }))
            .map_err(plot_error)?;
        chart
            .draw_series(v.levels.iter().enumerate().map(|(i, l)| {
                let c = if l.matched { red } else { COLOURS[0] };
                Circle::new((i as f64, bounded(l.summary.mean)), 5, c.filled())
            }))
            .map_err(plot_error)?;
        root.present().map_err(plot_error)?;
    }
    Ok(svg)
}

/// The file names of a run's trajectory and validation pictures.
fn picture_names(prefix: &str) -> [String; 2] {
    [
        format!("{prefix}trajectory.svg"),
        format!("{prefix}validation.svg"),
    ]
}

/// The pictures of one run folder: file name and SVG text, in memory.
pub fn run_pictures(run: &Path, prefix: &str) -> Result<Vec<(String, String)>, Failure> {
    let mut pictures = Vec::new();
    let [trajectory, validation_picture] = picture_names(prefix);
    if let Some(svg) = trajectory_svg(run)? {
        pictures.push((trajectory, svg));
    }
    let validation = run.join(crate::run_folder::VALIDATION_FILE);
    if let Ok(text) =
        ares_rng::input::read_capped_text(&validation, ares_rng::input::MAX_RECORD_BYTES)
    {
        let v: Validation = serde_json::from_str(&text).map_err(|e| {
            Failure::bad_input(format!(
                "{}: not a validation file: {e}",
                validation.display()
            ))
        })?;
        pictures.push((validation_picture, validation_svg(&v)?));
    }
    Ok(pictures)
}

/// Writes the fitness curve and the other pictures of a single run into its folder.
pub fn write_run_pictures(run: &Path) -> Result<Vec<PathBuf>, Failure> {
    let label = run
        .file_name()
        .map_or_else(|| "run".to_string(), |n| n.to_string_lossy().into_owned());
    let mut pictures = vec![(
        "fitness.svg".to_string(),
        fitness_svg(&[(label, read_curve(run)?)])?,
    )];
    pictures.extend(run_pictures(run, "")?);
    write_all(run, &pictures)
}

/// Writes the pictures into `dir`, all or nothing.
fn write_all(dir: &Path, pictures: &[(String, String)]) -> Result<Vec<PathBuf>, Failure> {
    let outputs: Vec<(PathBuf, String)> = pictures
        .iter()
        .map(|(name, svg)| (dir.join(name), svg.clone()))
        .collect();
    crate::staging::write_all(&outputs)?;
    Ok(outputs.into_iter().map(|(path, _)| path).collect())
}

/// Refuses, before any picture is drawn, two runs whose pictures would have one name (runs in
/// folders of the same name), and pictures that would overwrite a file read.
fn check_outputs(args: &PlotArgs, out: &Path, labels: &[String]) -> Result<(), Failure> {
    let single = labels.len() == 1;
    for (k, label) in labels.iter().enumerate() {
        if let Some(first) = labels[..k].iter().position(|l| l == label) {
            return Err(Failure::bad_input(format!(
                "{} and {}: both runs' pictures would be {}; give the runs folders of different names, or plot them one at a time",
                args.runs[first].display(),
                args.runs[k].display(),
                out.join(&picture_names(&format!("{label}-"))[0]).display()
            )));
        }
    }
    let mut paths = IoPaths::new();
    paths.output("--out", &out.join("fitness.svg"));
    for (run, label) in args.runs.iter().zip(labels) {
        paths
            .input(
                "a fitness curve",
                &run.join(crate::run_folder::FITNESS_FILE),
            )
            .input(
                "a champion file",
                &run.join(crate::run_folder::CHAMPION_FILE),
            )
            .input(
                "a validation file",
                &run.join(crate::run_folder::VALIDATION_FILE),
            );
        let prefix = if single {
            String::new()
        } else {
            format!("{label}-")
        };
        for name in picture_names(&prefix) {
            paths.output("--out", &out.join(name));
        }
    }
    paths.check()
}

/// Runs `ares plot`.
pub fn run(args: &PlotArgs) -> Result<(), Failure> {
    // The run folders are checked first: a missing one is the error, not the --out it implies.
    if let Some(run) = args.runs.iter().find(|r| !r.is_dir()) {
        return Err(Failure::bad_input(format!(
            "{}: no such run folder; give folders written by ares evolve",
            run.display()
        )));
    }
    let single = args.runs.len() == 1;
    let out = match (&args.out, single) {
        (Some(dir), _) => dir.clone(),
        (None, true) => args.runs[0].clone(),
        (None, false) => PathBuf::from("."),
    };
    if out.exists() && !out.is_dir() {
        return Err(Failure::bad_input(format!(
            "--out {}: not a folder; give a folder (it is made if missing)",
            out.display()
        )));
    }
    let labels: Vec<String> = args
        .runs
        .iter()
        .map(|run| {
            run.file_name().map_or_else(
                || run.display().to_string(),
                |n| n.to_string_lossy().into_owned(),
            )
        })
        .collect();
    check_outputs(args, &out, &labels)?;
    let mut curves = Vec::new();
    for (run, label) in args.runs.iter().zip(labels) {
        curves.push((label, read_curve(run)?));
    }
    let mut pictures = vec![("fitness.svg".to_string(), fitness_svg(&curves)?)];
    for (run, (label, _)) in args.runs.iter().zip(&curves) {
        let prefix = if single {
            String::new()
        } else {
            format!("{label}-")
        };
        pictures.extend(run_pictures(run, &prefix)?);
    }
    std::fs::create_dir_all(&out)
        .with_context(|| format!("--out {}: cannot make the folder", out.display()))?;
    let written = write_all(&out, &pictures)?;
    let list: Vec<String> = written.iter().map(|p| p.display().to_string()).collect();
    write_stdout(&format!("wrote {}\n", list.join(", ")))
}
