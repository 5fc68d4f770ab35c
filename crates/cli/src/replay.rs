//! `ares replay`: one trial of a champion, with its full trace (every robot's, for a team:
//! see [`crate::replay_team`]).

use crate::Failure;
use crate::io_paths::IoPaths;
use crate::output::write_stdout;
use crate::staging::Staging;
use crate::trace::{TraceOutputs, TraceSink, check_output_path};
use anyhow::Context;
use ares_experiment::TrialOutcome;
use ares_sim::export::json::RECORD_SLOT;
use ares_sim::record::RowSink;
use ares_sim::{MotionRecord, RngKey, World};
use ares_validate::keys::replay_key;
use ares_validate::{LoadedChampion, load_champion, replay};
use clap::Args;
use serde_json::json;
use std::io::Write;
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
    /// Write a self-contained HTML page here that animates the trial (open it in a browser).
    #[arg(long, value_name = "FILE")]
    html: Option<PathBuf>,
    /// Outputs.
    #[command(flatten)]
    outputs: TraceOutputs,
}

/// What a replayed trial gave; its record went to the outputs as it was made.
struct Played {
    trial: u64,
    fresh_seed: Option<u64>,
    outcome: TrialOutcome,
    recorded: Option<TrialOutcome>,
    /// The world at the trial's end (each robot's, for a team).
    robots: Vec<World>,
}

/// The key of the trial `args` asks for: one of the champion's evaluation, or a fresh one.
fn trial_key(loaded: &LoadedChampion, args: &ReplayArgs) -> Result<RngKey, Failure> {
    let experiment = &loaded.experiment;
    let trials = experiment.config().task.trials;
    match args.seed {
        Some(seed) => Ok(replay_key(seed, args.trial)),
        None if args.trial < trials => {
            Ok(experiment.trial_key(loaded.champion.generation, args.trial))
        }
        None => Err(Failure::bad_input(format!(
            "--trial {}: the champion's evaluation had {trials} trials, numbered 0 to {}; give one of them, or --seed for a fresh trial",
            args.trial,
            trials - 1
        ))),
    }
}

/// What the champion's evaluation recorded for the trial `args` asks for (none for a fresh one).
fn recorded(loaded: &LoadedChampion, args: &ReplayArgs) -> Option<TrialOutcome> {
    args.seed
        .is_none()
        .then(|| loaded.champion.trials.get(args.trial as usize).copied())
        .flatten()
}

/// Replays the trial as [`ares_validate::replay`] does (the same key, world and network), but
/// with its record streaming to `outputs` (if any is asked for) instead of held in memory.
fn replay_streaming(
    loaded: &LoadedChampion,
    args: &ReplayArgs,
    staging: &mut Staging,
) -> Result<(Played, Option<TraceSink>), Failure> {
    let experiment = &loaded.experiment;
    let champion = &loaded.champion;
    let key = trial_key(loaded, args)?;
    let mut network = champion.network.clone();
    let mut world = experiment.world(&key);
    let mut record = None;
    if args.outputs.any() {
        let r = MotionRecord::with_brain(&world, 1, network.neuron_names());
        let sink = TraceSink::open(&args.outputs, staging, &world, r.columns())?;
        record = Some(r.streaming_to(Box::new(sink)));
    }
    let outcome = experiment.run_trial_in(&mut world, &mut network, &key, record.as_mut());
    let sink = match record {
        Some(r) => Some(
            *r.into_sink::<TraceSink>()
                .context("the motion record lost its outputs")?,
        ),
        None => None,
    };
    let played = Played {
        trial: args.trial,
        fresh_seed: args.seed,
        outcome,
        recorded: recorded(loaded, args),
        robots: vec![world],
    };
    Ok((played, sink))
}

/// Replays the trial with its record in memory, for the viewer page, and sends the record's
/// rows to `outputs` afterwards. Returns the page too.
fn replay_for_viewer(
    loaded: &LoadedChampion,
    args: &ReplayArgs,
    staging: &mut Staging,
) -> Result<(Played, Option<TraceSink>, String), Failure> {
    let r = replay(loaded, args.trial, args.seed).map_err(Failure::bad_input)?;
    let html = crate::viewer::replay_html(&r, &loaded.experiment.config().name)?;
    let mut sink = None;
    if args.outputs.any() {
        let mut s = TraceSink::open(&args.outputs, staging, &r.world, r.record.columns())?;
        r.record.rows().for_each(|row| s.row(row));
        sink = Some(s);
    }
    let played = Played {
        trial: r.trial,
        fresh_seed: r.fresh_seed,
        outcome: r.outcome,
        recorded: r.recorded,
        robots: vec![r.world],
    };
    Ok((played, sink, html))
}

/// Runs `ares replay`.
pub fn run(args: &ReplayArgs) -> Result<(), Failure> {
    let loaded = load_champion(&args.target).map_err(Failure::bad_input)?;
    args.outputs.check()?;
    let mut paths = IoPaths::new();
    paths.input("the champion file", &loaded.path);
    args.outputs.declare(&mut paths);
    if let Some(html) = &args.html {
        check_output_path(html)?;
        paths.output("--html", html);
    }
    paths.check()?;
    let mut staging = Staging::new();
    let (r, sink, html) = if loaded.experiment.team_size() > 1 {
        let key = trial_key(&loaded, args)?;
        let recorded = recorded(&loaded, args);
        let caption = (args.trial, args.seed, recorded);
        let t = crate::replay_team::replay_team(
            &loaded,
            &key,
            caption,
            &args.outputs,
            args.html.is_some(),
            &mut staging,
        )?;
        let played = Played {
            trial: args.trial,
            fresh_seed: args.seed,
            outcome: t.outcome,
            recorded,
            robots: t.robots,
        };
        (played, t.sink, args.html.as_ref().zip(t.html))
    } else {
        match &args.html {
            Some(path) => {
                let (played, sink, html) = replay_for_viewer(&loaded, args, &mut staging)?;
                (played, sink, Some((path, html)))
            }
            None => {
                let (played, sink) = replay_streaming(&loaded, args, &mut staging)?;
                (played, sink, None)
            }
        }
    };
    let mut to_stdout = false;
    if let Some(sink) = sink {
        to_stdout = sink.finish(&r.robots, &mut staging, || {
            let doc = json!({
                "ares_version": env!("CARGO_PKG_VERSION"),
                "champion": loaded.path.display().to_string(),
                "trial": r.trial,
                "fresh_seed": r.fresh_seed,
                "outcome": r.outcome,
                "recorded": r.recorded,
                "record": RECORD_SLOT,
            });
            let text = serde_json::to_string_pretty(&doc).context("encoding the JSON output")?;
            Ok(text + "\n")
        })?;
    }
    if let Some((path, html)) = html {
        if path == Path::new("-") {
            write_stdout(&html)?;
            to_stdout = true;
        } else {
            staging
                .create(path)?
                .write_all(html.as_bytes())
                .with_context(|| format!("{}: cannot write the file", path.display()))?;
        }
    }
    staging.commit()?;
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
        let which = match r.robots.len() {
            1 => which,
            n => format!("{which}, a team of {n} robots"),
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
