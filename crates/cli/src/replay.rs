//! `ares replay`: one trial of a champion, with its full trace.

use crate::Failure;
use crate::output::write_stdout;
use anyhow::Context;
use ares_sim::export::svg::{SvgOptions, to_svg};
use ares_sim::export::{csv::to_csv, write_atomic};
use ares_validate::{load_champion, replay};
use clap::Args;
use serde_json::json;
use std::path::{Path, PathBuf};

/// Arguments of `ares replay`.
#[derive(Debug, Args)]
pub struct ReplayArgs {
    /// A run folder, or a champion file.
    target: PathBuf,
    /// Which trial of the champion's evaluation (0-based); with --seed, the fresh trial's index.
    #[arg(long, default_value_t = 0)]
    trial: u64,
    /// Run a fresh trial drawn from this seed instead of one the evaluation used.
    #[arg(long)]
    seed: Option<u64>,
    /// Write the trace as CSV here ("-" for standard output).
    #[arg(long, value_name = "FILE")]
    csv: Option<PathBuf>,
    /// Write the trial's outcome and trace as JSON here ("-" for standard output).
    #[arg(long, value_name = "FILE")]
    json: Option<PathBuf>,
    /// Draw the trial as SVG here.
    #[arg(long, value_name = "FILE")]
    svg: Option<PathBuf>,
    /// Write a self-contained HTML page here that animates the trial (open it in a browser).
    #[arg(long, value_name = "FILE")]
    html: Option<PathBuf>,
    /// In the SVG, draw the IR rays at the final pose.
    #[arg(long)]
    rays: bool,
    /// In the SVG, draw the odometer's estimated path.
    #[arg(long)]
    ghost: bool,
}

/// Runs `ares replay`.
pub fn run(args: &ReplayArgs) -> Result<(), Failure> {
    let loaded = load_champion(&args.target).map_err(Failure::bad_input)?;
    for out in [&args.csv, &args.json, &args.svg, &args.html]
        .into_iter()
        .flatten()
    {
        crate::simulate::check_output_path(out)?;
    }
    let r = replay(&loaded, args.trial, args.seed).map_err(Failure::bad_input)?;
    let mut outputs: Vec<(&Path, String)> = Vec::new();
    if let Some(path) = &args.csv {
        outputs.push((path, to_csv(&r.record)));
    }
    if let Some(path) = &args.json {
        let doc = json!({
            "ares_version": env!("CARGO_PKG_VERSION"),
            "champion": loaded.path.display().to_string(),
            "trial": r.trial,
            "fresh_seed": r.fresh_seed,
            "outcome": r.outcome,
            "recorded": r.recorded,
            "record": r.record,
        });
        let text = serde_json::to_string_pretty(&doc).context("encoding the JSON output")?;
        outputs.push((path, text + "\n"));
    }
    if let Some(path) = &args.svg {
        let options = SvgOptions {
            sensor_rays: args.rays,
            odometric_ghost: args.ghost,
        };
        outputs.push((path, to_svg(&r.world, &r.record, options)));
    }
    if let Some(path) = &args.html {
        let title = &loaded.experiment.config().name;
        outputs.push((path, crate::viewer::replay_html(&r, title)?));
    }
    for (path, text) in &outputs {
        if *path == Path::new("-") {
            write_stdout(text)?;
        } else {
            write_atomic(path, text.as_bytes())
                .with_context(|| format!("{}: cannot write the file", path.display()))?;
        }
    }
    let to_stdout = outputs.iter().any(|(p, _)| *p == Path::new("-"));
    if !to_stdout {
        let o = &r.outcome;
        let which = match r.fresh_seed {
            Some(seed) => format!("fresh trial {} (seed {seed})", r.trial),
            None => format!(
                "trial {} of the evaluation in generation {}",
                r.trial, loaded.champion.generation
            ),
        };
        let recorded = match r.recorded {
            Some(rec) => format!(
                "; recorded fitness {} ({})",
                rec.fitness,
                if rec.fitness.to_bits() == o.fitness.to_bits() {
                    "identical"
                } else {
                    "DIFFERENT"
                }
            ),
            None => String::new(),
        };
        write_stdout(&format!(
            "{}: {which}\nfitness {} (success {:.3}, {} steps, {}){recorded}\n",
            loaded.path.display(),
            o.fitness,
            o.success,
            o.steps,
            if o.collided {
                "collided"
            } else {
                "no collision"
            }
        ))?;
    }
    Ok(())
}
