//! `ares replay`: one trial of a champion, with its full trace.

use crate::Failure;
use crate::output::write_stdout;
use crate::trace::{TraceOutputs, check_output_path, write_outputs};
use anyhow::Context;
use ares_validate::{load_champion, replay};
use clap::Args;
use serde_json::json;
use std::path::PathBuf;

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
    /// Write a self-contained HTML page here that animates the trial (open it in a browser).
    #[arg(long, value_name = "FILE")]
    html: Option<PathBuf>,
    /// Outputs.
    #[command(flatten)]
    outputs: TraceOutputs,
}

/// Runs `ares replay`.
pub fn run(args: &ReplayArgs) -> Result<(), Failure> {
    let loaded = load_champion(&args.target).map_err(Failure::bad_input)?;
    args.outputs.check()?;
    if let Some(html) = &args.html {
        check_output_path(html)?;
    }
    let r = replay(&loaded, args.trial, args.seed).map_err(Failure::bad_input)?;
    let mut outputs = args.outputs.render(&r.world, &r.record, || {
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
        Ok(text + "\n")
    })?;
    if let Some(path) = &args.html {
        let title = &loaded.experiment.config().name;
        outputs.push((path.clone(), crate::viewer::replay_html(&r, title)?));
    }
    let to_stdout = write_outputs(&outputs)?;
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
